"""Orbit interpolation: analytic orbits, leave-one-out on the real Sentinel-1 orbits, time handling."""

import json

import numpy as np
import pytest

from sar_optical_stereo.core.errors import InputError, MetadataError, ValidityError
from sar_optical_stereo.core.io.xmlsafe import parse_xml
from sar_optical_stereo.core.sar.orbit import Orbit, format_utc, parse_utc, seconds_between
from sar_optical_stereo.core.sar.synthetic import CircularOrbitModel

S1_PRODUCTS = ["S1A_S3_SLC__1SDV_20210401T152855_20210401T152914_037258_04638E_6001.SAFE",
               "S1B_IW_GRDH_1SDV_20210401T052623_20210401T052648_026269_032297_ECC8.SAFE"]


# --- time ---------------------------------------------------------------------------------
def test_parse_utc_keeps_nanoseconds_and_accepts_utc_suffixes():
    assert parse_utc("2021-04-01T15:28:55.111501") == np.datetime64("2021-04-01T15:28:55.111501000", "ns")
    assert parse_utc("2021-04-01T15:28:55.111501Z") == parse_utc("2021-04-01 15:28:55.111501+00:00")
    assert parse_utc("2021-04-01T15:28:55.123456789Z") - parse_utc("2021-04-01T15:28:55Z") == np.timedelta64(
        123456789, "ns")
    # more than 9 digits: rounded to the nanosecond
    assert parse_utc("2021-04-01T00:00:00.0000000015").astype(np.int64) % 10 == 2
    assert parse_utc("2021-04-01T00:00:00.0000000014").astype(np.int64) % 10 == 1
    assert parse_utc("2021-04-01T00:00:07") == np.datetime64("2021-04-01T00:00:07", "ns")


@pytest.mark.parametrize("bad", ["2021-04-01", "yesterday", "2021-04-01T12:00:00+02:00", "2021-13-01T00:00:00"])
def test_parse_utc_refuses_what_is_not_a_utc_time(bad):
    with pytest.raises(MetadataError):
        parse_utc(bad)


def test_seconds_between_is_exact_to_the_nanosecond_and_format_round_trips():
    assert seconds_between("2021-04-01T00:00:10.000000001Z", "2021-04-01T00:00:00Z") == 10.000000001
    t = parse_utc("2021-04-01T15:28:55.111501123Z")
    assert parse_utc(format_utc(t)) == t
    assert format_utc(t) == "2021-04-01T15:28:55.111501123Z"


# --- analytic orbit -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def circular():
    return CircularOrbitModel("2021-04-01T12:00:00Z", altitude_m=700e3, node_lon_deg=10.0, arg_latitude_deg=40.0)


# Hermite (degree 7 over 30 s): its error here is round-off, the bounds are derived: positions of 6.9e6 m
# (ulp 9.3e-10 m) through np.linalg.solve and Horner, a generous 32 ulp = 3e-8 m; the velocity, their derivative,
# ~10 ulp / 10 s = 1e-9 m/s.  Measured 4.7e-9 m, 2.2e-10 m/s here; 2.8e-9 m, 3.1e-10 m/s generic.
# Lagrange (degree 5 over 50 s): a method error, the same on both passes: 1.9e-7 m, 1.7e-10 m/s
@pytest.mark.parametrize("method, pos_tol_m, vel_tol_m_s", [("hermite", 5e-8, 2e-9), ("lagrange", 5e-7, 5e-10)])
def test_interpolation_reproduces_an_analytic_orbit_between_vectors(circular, method, pos_tol_m, vel_tol_m_s):
    orbit = circular.orbit(-60, 60, 10.0, method=method)
    t = np.linspace(-55, 55, 2001)
    pos, vel, acc = orbit.interpolate(t)
    p_true, v_true = circular.state(t)
    assert np.abs(pos - p_true).max() < pos_tol_m
    assert np.abs(vel - v_true).max() < vel_tol_m_s
    # acceleration against a central difference of the exact velocity (m/s^2)
    step = 1e-3
    a_true = (circular.state(t + step)[1] - circular.state(t - step)[1]) / (2 * step)
    # m/s^2: the central difference's own round-off, a few ulp of 7.6e3 m/s (9.1e-13) each side over 2e-3 s:
    # <= 4 ulp -> 3.6e-9; measured 1.8e-9 here, 1.7e-9 generic
    assert np.abs(acc - a_true).max() < 1e-8


def test_hermite_leave_one_out_on_an_analytic_orbit_is_sub_millimetre(circular):
    """Removing one vector doubles the gap to 20 s; positions stay within 5e-8 m, velocities 3e-9 m/s."""
    orbit = circular.orbit(-60, 60, 10.0)
    worst_p, worst_v = 0.0, 0.0
    for k in range(1, len(orbit.t) - 1):
        keep = np.ones(len(orbit.t), bool)
        keep[k] = False
        p, v, _ = orbit.subset(keep).interpolate(orbit.t[k])
        worst_p = max(worst_p, float(np.linalg.norm(p - orbit.positions[k])))
        worst_v = max(worst_v, float(np.linalg.norm(v - orbit.velocities[k])))
    # m: round-off, as above (3e-8 m); measured 4.0e-9 here, 4.8e-9 generic.  m/s: 1e-9 m/s of round-off plus
    # the method's 6e-10 over a 20 s gap; measured 6.1e-10 here, 5.6e-10 generic
    assert worst_p < 5e-8 and worst_v < 3e-9, (worst_p, worst_v)


# --- the real Sentinel-1 orbits ------------------------------------------------------------
def _s1_orbit_vectors(shared_data, product):
    ann = sorted((shared_data / "s1_annotation" / product / "annotation").glob("s1*.xml"))[0]
    root = parse_xml(ann)
    vecs = root.findall("generalAnnotation/orbitList/orbit")
    times = [v.findtext("time") for v in vecs]
    pos = [[float(v.findtext(f"position/{a}")) for a in "xyz"] for v in vecs]
    vel = [[float(v.findtext(f"velocity/{a}")) for a in "xyz"] for v in vecs]
    return times, np.array(pos), np.array(vel)


@pytest.mark.shared_data
@pytest.mark.parametrize("product", S1_PRODUCTS)
def test_leave_one_out_on_real_sentinel1_orbits(shared_data, product, record_property, artifacts):
    """Interpolate each removed vector from the others (20 s gap), as the Sentinel-1 reader does.

    Tolerances: position 2 mm (interior vectors) / 5 mm (next to the ends), velocity 0.01 mm/s.
    Measured (2021 products): position <= 1.0 mm interior, <= 3.4 mm at the ends; velocity <= 0.005 mm/s.
    """
    times, pos, vel = _s1_orbit_vectors(shared_data, product)
    orbit = Orbit(times, pos, vel, method="lagrange", n_points=6)
    err_p, err_v = [], []
    for k in range(1, len(times) - 1):
        keep = np.ones(len(times), bool)
        keep[k] = False
        p, v, _ = orbit.subset(keep).interpolate(orbit.t[k])
        err_p.append(1e3 * float(np.linalg.norm(p - pos[k])))   # mm
        err_v.append(1e3 * float(np.linalg.norm(v - vel[k])))   # mm/s
    record_property("loo_position_mm_max", max(err_p))
    record_property("loo_velocity_mm_s_max", max(err_v))
    (artifacts / f"s1_orbit_loo_{product[:3]}.json").write_text(json.dumps(
        {"position_mm": err_p, "velocity_mm_s": err_v}, indent=1))
    assert max(err_p[2:-2]) < 2.0, err_p
    assert max(err_p) < 5.0, err_p
    assert max(err_v) < 0.01, err_v


@pytest.mark.shared_data
@pytest.mark.parametrize("product", S1_PRODUCTS)
def test_real_sentinel1_velocities_are_not_the_derivative_of_the_positions(shared_data, product):
    """The data fact behind the Sentinel-1 azimuth offset (core/sar/sentinel1.py, point 1).

    Derivative of the interpolated positions vs the annotated velocity: 9-14 mm/s on
    both products (asserted 5..25 mm/s), far above the interpolation error (< 0.01 mm/s).
    A Hermite fit, which forces both, then misses left-out positions by millimetres (measured 5.8 and
    7.1 mm; asserted > 2 mm, twice what the separate interpolation misses by in the interior).
    """
    times, pos, vel = _s1_orbit_vectors(shared_data, product)
    orbit = Orbit(times, pos, vel, method="lagrange", n_points=6)
    t = orbit.t[2:-2]
    step = 1e-2
    dpos = (orbit.interpolate(t + step)[0] - orbit.interpolate(t - step)[0]) / (2 * step)
    diff_mm_s = 1e3 * np.linalg.norm(dpos - vel[2:-2], axis=-1)
    assert 5.0 < diff_mm_s.min() and diff_mm_s.max() < 25.0, diff_mm_s
    hermite = Orbit(times, pos, vel, method="hermite")
    keep = np.ones(len(times), bool)
    keep[len(times) // 2] = False
    p, _, _ = hermite.subset(keep).interpolate(hermite.t[len(times) // 2])
    assert np.linalg.norm(p - pos[len(times) // 2]) > 2e-3  # m: worse than the separate interpolation


# --- validity and input checks ---------------------------------------------------------------
def test_times_outside_the_span_raise_a_clear_validity_error(circular):
    orbit = circular.orbit(-30, 30, 10.0, margin_s=1.0)
    orbit.interpolate([-30.9, 30.9])  # inside the 1 s margin: fine
    with pytest.raises(ValidityError, match="outside the orbit's state vectors"):
        orbit.interpolate(31.5)
    with pytest.raises(ValidityError):
        orbit.position(np.array([0.0, -40.0]))
    assert np.all(np.isfinite(orbit.interpolate(45.0, check=False)[0]))


def test_input_validation_sorting_and_duplicates(circular):
    orbit = circular.orbit(-20, 20, 10.0)
    with pytest.raises(InputError):
        Orbit(orbit.times_utc, orbit.positions[:, :2], orbit.velocities)
    with pytest.raises(InputError):
        Orbit(orbit.times_utc[:1], orbit.positions[:1], orbit.velocities[:1])
    with pytest.raises(InputError, match="interpolation"):
        Orbit(orbit.times_utc, orbit.positions, orbit.velocities, method="spline")
    # shuffled input is sorted; an exact duplicate is dropped
    order = np.array([3, 0, 4, 1, 2, 2])
    o2 = Orbit(orbit.times_utc[order], orbit.positions[order], orbit.velocities[order], epoch=orbit.epoch)
    assert np.array_equal(o2.t, orbit.t)
    assert np.array_equal(o2.interpolate(3.3)[0], orbit.interpolate(3.3)[0])
    # two different vectors at one time are refused
    pos = orbit.positions.copy()
    pos[1] += 5.0
    with pytest.raises(InputError, match="two different state vectors"):
        Orbit(np.r_[orbit.times_utc, orbit.times_utc[1:2]], np.r_[orbit.positions, pos[1:2]],
              np.r_[orbit.velocities, orbit.velocities[1:2]])


def test_seconds_and_utc_conversions(circular):
    orbit = circular.orbit(-20, 20, 10.0)
    assert orbit.epoch == parse_utc("2021-04-01T12:00:00Z")  # from_seconds keeps the model's epoch
    assert orbit.span == (-20.0, 20.0)
    assert orbit.seconds("2021-04-01T12:00:00.5Z") == 0.5
    assert orbit.utc(-19.5) == parse_utc("2021-04-01T11:59:40.5Z")
    assert np.array_equal(orbit.seconds(orbit.times_utc), orbit.t)
    assert orbit.interpolate(np.zeros((2, 3)))[0].shape == (2, 3, 3)
    assert "4 state vectors" not in repr(orbit) and "5 state vectors" in repr(orbit)
