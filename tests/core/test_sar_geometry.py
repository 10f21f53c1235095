"""The range-Doppler model against analytic truths: straight-line and circular orbits, round trips."""

import math

import numpy as np
import pyproj
import pytest
from scipy.optimize import brentq

from sar_optical_stereo.core.errors import InputError, ValidityError
from sar_optical_stereo.core.geodesy import SPEED_OF_LIGHT, geodetic_to_ecef
from sar_optical_stereo.core.sar.geometry import DopplerCentroid, GroundRangeConversion, SarGeometry
from sar_optical_stereo.core.sar.synthetic import CircularOrbitModel, LinearOrbitModel, stripmap_geometry
from sar_optical_stereo.core.transform import transform_arrays

TO_ECEF = pyproj.Transformer.from_crs(4979, 4978, always_xy=True)
TO_GEO = pyproj.Transformer.from_crs(4978, 4979, always_xy=True)
EPOCH = "2021-04-01T12:00:00Z"
#: Round-off of an ECEF coordinate (|x| < 2^23 m = 8.4e6 m: ulp 2^-30 m = 9.3e-10 m) through the orbit
#: interpolation, geodetic_to_ecef and a Newton solve: a generous 32 ulp = 3.0e-8 m on any IEEE-754 double
#: arithmetic (with or without FMA, any SIMD width, any libm); the bounds below are derived from it.
ECEF_ROUNDOFF_M = 32 * 2.0**-30
#: Round-off of the Hermite orbit's velocity, the derivative of a degree-7 fit (np.linalg.solve) to positions of
#: 6.9e6 m over a 30 s window: ~10 ulp(6.9e6 m) / 10 s = 1e-9 m/s (measured 2.5e-10 here, 9e-11 generic, at the
#: broadside times below; test_sar_orbit bounds it by 2e-9)
VELOCITY_ROUNDOFF_M_S = 1e-9
#: localise then project: two solves, 2 x 3.0e-8 m, in pixels of at least 1 m (2 m slant range, 10 m ground
#: range, >= 3.5 m along the track) is 6e-8 px; measured 4.8e-10 .. 1.5e-9 here, 4.2e-10 .. 1.4e-9 generic
ROUND_TRIP_TOL_PX = 1e-7


@pytest.fixture(scope="module")
def circular():
    return CircularOrbitModel(EPOCH, altitude_m=700e3, node_lon_deg=10.0, arg_latitude_deg=40.0)


@pytest.fixture(scope="module")
def slant(circular):
    return stripmap_geometry(circular.orbit(-60, 60, 10.0), first_line_s=-5.0, line_interval=5e-4, n_lines=20000,
                             near_range_m=800e3, range_spacing_m=2.0, n_samples=20000, wavelength=0.031)


def _image_samples(geometry, n, seed=0):
    rng = np.random.default_rng(seed)
    w, hgt = geometry.image_size
    col = np.r_[[0.0, w, 0.0, w, 0.5 * w], rng.uniform(0, w, n)]
    row = np.r_[[0.0, 0.0, hgt, hgt, 0.5 * hgt], rng.uniform(0, hgt, n)]
    h = np.r_[[-500.0, 9000.0, 9000.0, -500.0, 0.0], rng.uniform(-500.0, 9000.0, n)]
    return col, row, h


def _ecef(lon, lat, h):
    return np.stack(TO_ECEF.transform(lon, lat, h), axis=-1)


# --- analytic: straight-line orbit -----------------------------------------------------------
def test_geo2rdr_matches_the_closed_form_of_a_straight_line_orbit():
    """For P(t) = P0 + V t the zero-Doppler time is V.(T - P0)/|V|^2 exactly (tolerances 1e-11 s, 1e-7 m)."""
    p0 = np.array(TO_ECEF.transform(10.0, 45.0, 700e3))
    east = np.array([-math.sin(math.radians(10)), math.cos(math.radians(10)), 0.0])
    model = LinearOrbitModel(EPOCH, p0, 7500.0 * east)
    geom = stripmap_geometry(model.orbit(-30, 30, 10.0), first_line_s=-2.0, n_lines=8000, n_samples=10000,
                             near_range_m=780e3)
    rng = np.random.default_rng(5)
    lon = rng.uniform(9.0, 11.0, 500)
    lat = rng.uniform(38.0, 40.0, 500)  # south of the track: the right side when flying east
    h = rng.uniform(-500, 9000, 500)
    t, r = geom.geo2rdr(lon, lat, h)
    t_true, r_true = model.zero_doppler(_ecef(lon, lat, h))
    # s; round-off: 2 x ECEF_ROUNDOFF_M along the track / 7500 m/s = 8e-12 s; measured 1.2e-13, 1.4e-13 generic
    assert np.abs(t - t_true).max() < 1e-11
    # m; round-off: 2 x ECEF_ROUNDOFF_M (target and orbit) = 6e-8 m; measured 1.3e-9 here, 3.5e-10 generic
    assert np.abs(r - r_true).max() < 1e-7


def test_rdr2geo_satisfies_range_doppler_and_height_on_the_look_side():
    p0 = np.array(TO_ECEF.transform(-60.0, -20.0, 650e3))
    north = np.array([math.sin(math.radians(20)) * math.cos(math.radians(-60)),
                      math.sin(math.radians(20)) * math.sin(math.radians(-60)), math.cos(math.radians(20))])
    model = LinearOrbitModel(EPOCH, p0, 7400.0 * north)
    orbit = model.orbit(-30, 30, 10.0)
    rng = np.random.default_rng(6)
    t = rng.uniform(-20, 20, 400)
    r = rng.uniform(700e3, 950e3, 400)
    h = rng.uniform(-500, 9000, 400)
    for side, sign in (("right", 1.0), ("left", -1.0)):
        geom = stripmap_geometry(orbit, look_side=side)
        lon, lat = geom.rdr2geo(t, r, h)
        target = _ecef(lon, lat, h)                                # PROJ, not our geodesy
        pos, vel = model.state(t)
        d = target - pos
        # m; round-off: the longitude's wrap to -180..180 rounds by up to 0.5 ulp(360 deg) = 3.2e-9 m, then
        # 2 x ECEF_ROUNDOFF_M (target and orbit) = 6e-8 m; the Newton solve's residual after a step < 1e-8 m is
        # quadratic, nil.  Measured 2.7e-9 (range sphere), 3.2e-9 (zero-Doppler plane); generic 2.8e-9, 2.7e-9
        assert np.abs(np.linalg.norm(d, axis=-1) - r).max() < 1e-7          # range sphere
        assert np.abs(np.einsum("ij,ij->i", d, vel) / 7400.0).max() < 1e-7  # zero-Doppler plane
        # look side: flying north, right is east
        assert np.all(sign * np.einsum("ij,ij->i", np.cross(vel, pos), d) > 0)


# --- analytic: circular orbit, broadside target ------------------------------------------------
def test_broadside_target_of_a_circular_equatorial_orbit():
    """Orbit P(t) = r (cos nt, sin nt, 0) fixed in the Earth frame, flying east.

    A target at longitude lambda (any latitude, height) is broadside, i.e. at zero
    Doppler, exactly when n t = lambda; its range is |T - P(t)|.  Right-looking
    from an eastward track sees the southern side.  Tolerances 5e-11 s and 1e-7 m.
    """
    model = CircularOrbitModel(EPOCH, altitude_m=690e3, inclination_deg=0.0, earth_rotation=False)
    geom = stripmap_geometry(model.orbit(-60, 60, 10.0), first_line_s=-10.0, n_lines=40000, near_range_m=760e3)
    lon = np.array([-1.5, -0.3, 0.0, 0.7, 1.9])
    lat = np.array([-3.0, -4.5, -5.2, -3.8, -6.0])
    h = np.array([0.0, 8000.0, -400.0, 1500.0, 300.0])
    t, r = geom.geo2rdr(lon, lat, h)
    t_true = np.radians(lon) / model.mean_motion
    p_true, _ = model.state(t_true)
    r_true = np.linalg.norm(_ecef(lon, lat, h) - p_true, axis=-1)
    # s; the orbit's velocity error (VELOCITY_ROUNDOFF_M_S) tilts the zero-Doppler plane:
    # 1e-9 x 7.6e5 m / (7.5e3 m/s)^2 = 1.4e-11 s, plus 2 x ECEF_ROUNDOFF_M / 7.5e3 m/s = 8e-12 s;
    # measured 3.5e-12 here, 1.2e-12 generic
    assert np.abs(t - t_true).max() < 5e-11
    # m; the Hermite position error (< 5e-9 m) plus round-off 2 x ECEF_ROUNDOFF_M = 6e-8 m; measured 2.4e-9
    # here, 1.0e-9 generic
    assert np.abs(r - r_true).max() < 1e-7
    # and back: the broadside point on the south side at that time and range.  deg; the tilted plane moves it
    # 1e-9 / 7.5e3 x 7.6e5 m = 1e-7 m (9e-13 deg) along the track, plus 2 x ECEF_ROUNDOFF_M (5.4e-13 deg);
    # measured 2.1e-13 (lon), 2.8e-14 (lat) here, 8.5e-14, 2.1e-14 generic
    lon2, lat2 = geom.rdr2geo(t_true, r_true, h)
    assert np.abs(lon2 - lon).max() < 5e-12 and np.abs(lat2 - lat).max() < 5e-12


# --- round trips over the whole image and height range -----------------------------------------
def _assert_round_trip(geom, n=20000):
    col, row, h = _image_samples(geom, n)
    lon, lat = geom.localise(col, row, h)
    col2, row2 = geom.project(lon, lat, h)
    err = max(np.abs(col2 - col).max(), np.abs(row2 - row).max())
    assert err < ROUND_TRIP_TOL_PX, err
    return lon, lat, h


@pytest.mark.parametrize("side", ["right", "left"])
def test_round_trip_slant_range_whole_image_and_heights(circular, side):
    geom = stripmap_geometry(circular.orbit(-60, 60, 10.0), look_side=side)
    _assert_round_trip(geom)


def test_round_trip_ground_range_with_two_polynomial_sets(circular):
    """Two ground range sets; each line uses the one nearest in time (checked by hand below)."""
    orbit = circular.orbit(-60, 60, 10.0)
    first = orbit.utc(-5.0)
    sets = (GroundRangeConversion(first, "ground_to_slant", 0.0, (800e3, 0.55, 3.0e-7, -1.0e-13)),
            GroundRangeConversion(orbit.utc(5.0), "ground_to_slant", 0.0, (800e3 + 5.0, 0.551, 3.0e-7, -1.0e-13)))
    geom = SarGeometry(orbit=orbit, first_line_time=first, line_interval=1e-3, near_range_time=2 * 800e3 / 3e8,
                       range_sampling_rate=64e6, n_lines=10000, n_samples=9000, wavelength=0.0555, kind="ground",
                       ground_range_spacing=10.0, ground_range_conversions=sets)
    lon, lat, h = _assert_round_trip(geom)
    # by hand: column of a point from its slant range through the nearest set
    t, r = geom.geo2rdr(lon, lat, h)
    col, row = geom.project(lon, lat, h)
    use_second = np.abs(t - 5.0) < np.abs(t - (-5.0))
    for k, conv in enumerate(sets):
        m = np.nonzero(use_second if k else ~use_second)[0][:50]
        assert len(m) > 10
        poly = np.polynomial.Polynomial(conv.coefficients)
        g = np.array([brentq(lambda x, ri=ri, poly=poly: poly(x) - ri, -1e4, 2e5, xtol=1e-9) for ri in r[m]])
        # px: brentq's xtol (1e-9 m: 1e-10 px) plus, on each side, the round-off of the polynomial near 8.5e5 m
        # (a few ulp, 1.2e-10 m each: <= 1e-9 m of slant range, 1.8e-9 m of ground range at 0.55 m/m, 1.8e-10 px);
        # measured 1.8e-11 here, 1.9e-11 generic
        assert np.abs(col[m] - (g / 10.0 + 0.5)).max() < 1e-9


def test_round_trip_slant_to_ground_direction(circular):
    orbit = circular.orbit(-60, 60, 10.0)
    conv = GroundRangeConversion(orbit.utc(0.0), "slant_to_ground", 800e3, (0.0, 1.8, -1.0e-6, 2.0e-13))
    # m: the slant range (8.07e5 m) the Newton inverse returns is good to a few ulp (1.2e-10 m each), times the
    # slope 1.8 m/m: <= 1e-9 m; measured 4.9e-11 here and generic
    assert abs(float(conv.ground_range(conv.slant_range(12345.678))) - 12345.678) < 2e-9
    geom = SarGeometry(orbit=orbit, first_line_time=orbit.utc(-5.0), line_interval=1e-3,
                       near_range_time=2 * 800e3 / 3e8, range_sampling_rate=64e6, n_lines=10000, n_samples=9000,
                       wavelength=0.0555, kind="ground", ground_range_spacing=10.0, ground_range_conversions=(conv,))
    _assert_round_trip(geom)


def test_doppler_centroid_geometry_solves_the_doppler_equation(circular):
    """Squinted geometry: the solution satisfies f_dc = 2/(lambda R) V.(T - P) of the exact orbit (3e-7 Hz)."""
    orbit = circular.orbit(-60, 60, 10.0)
    tau_mid = 2 * 820e3 / SPEED_OF_LIGHT
    dc = (DopplerCentroid(orbit.utc(-3.0), tau_mid, (350.0, -2.0e6)),
          DopplerCentroid(orbit.utc(3.0), tau_mid, (300.0, -2.0e6, 1.0e9)))
    geom = stripmap_geometry(orbit, doppler_centroids=dc)
    lon, lat, h = _assert_round_trip(geom)
    t, r = geom.geo2rdr(lon, lat, h)
    pos, vel = circular.state(t)
    d = _ecef(lon, lat, h) - pos
    f_geom = 2.0 / (geom.wavelength * r) * np.einsum("ij,ij->i", vel, d)
    # Hz; 2 / (lambda R) = 7.9e-5 /m/s times V.(T - P)'s errors: VELOCITY_ROUNDOFF_M_S x 8.2e5 m (6.5e-8 Hz) and
    # 7.5e3 m/s x 2 x ECEF_ROUNDOFF_M (3.6e-8 Hz); measured 1.0e-8 here and generic
    assert np.abs(f_geom - geom.doppler_centroid(t, r)).max() < 3e-7
    # and the zero-Doppler geometry puts the same points on other lines (by about f_dc / Doppler rate, which
    # is only an estimate with squint and Earth rotation: a plausibility bound; measured 25.9 lines at least)
    zero = stripmap_geometry(orbit)
    _, row0 = zero.project(lon, lat, h)
    _, row1 = geom.project(lon, lat, h)
    assert np.abs(row1 - row0).min() > 10


def test_bistatic_residual_moves_lines_by_half_the_range_time_difference(circular):
    orbit = circular.orbit(-60, 60, 10.0)
    tau_ref = 2 * 820e3 / SPEED_OF_LIGHT
    plain = stripmap_geometry(orbit)
    shifted = stripmap_geometry(orbit, bistatic_reference_time=tau_ref)
    lon, lat, h = _assert_round_trip(shifted)
    t, r = plain.geo2rdr(lon, lat, h)
    col0, row0 = plain.project(lon, lat, h)
    col1, row1 = shifted.project(lon, lat, h)
    expected = -(2 * r / SPEED_OF_LIGHT - tau_ref) / 2 / shifted.line_interval
    # lines: both geometries solve the same geo2rdr (same t, r); the rows then differ by a handful of roundings
    # of numbers up to 2e4 lines (ulp 3.6e-12): <= 6 ulp = 2.2e-11; measured 7.7e-12 here, 7.2e-12 generic
    assert np.abs((row1 - row0) - expected).max() < 5e-11
    assert np.abs(col1 - col0).max() < 2e-11  # px: the same range, the same code: measured 0 (ulp at 2e4: 3.6e-12)


# --- helpers ---------------------------------------------------------------------------------
def test_footprint_incidence_and_centre(slant, circular):
    lon, lat = slant.footprint(0.0)
    w, hgt = slant.image_size
    lon2, lat2 = slant.localise(np.array([0, w, w, 0.0]), np.array([0, 0, hgt, hgt]), 0.0)
    assert np.array_equal(lon, lon2) and np.array_equal(lat, lat2)
    # incidence at the centre, independently: PROJ geodetic normal and the exact orbit state.  ECEF is linear in
    # the height along the normal, so PROJ's points 100 km apart give it to round-off over 1e5 m (1e-14 rad;
    # over 1 m, one ulp of 6.4e6 m is already 9.3e-10 rad = 5e-8 deg)
    clon, clat = slant.centre(0.0)
    t, _ = slant.geo2rdr(clon, clat, 0.0)
    pos, _ = circular.state(t)
    x = np.array(TO_ECEF.transform(clon, clat, 0.0))
    up = np.array(TO_ECEF.transform(clon, clat, 1e5)) - x
    up /= np.linalg.norm(up)
    los = (pos - x) / np.linalg.norm(pos - x)
    # deg: physically negligible (1.7e-11 rad, 14 um at 800 km); both sides' round-off and the Hermite orbit's
    # 5e-9 m, over 8e5 m of range: 2 x ECEF_ROUNDOFF_M / 8e5 m = 7.5e-14 rad = 4e-12 deg; measured 7e-14 here
    # and generic
    assert abs(slant.mean_incidence_deg(0.0) - math.degrees(math.acos(float(los @ up)))) < 1e-9
    # heading, independently: the exact orbit's velocity at the middle line (first line -5 s + 10000 x 0.5 ms)
    # against PROJ's east and north directions under the satellite, central differences over +- 0.01 deg (the
    # chord of a parallel is parallel to its tangent; a meridian's tilts only towards the vertical, to
    # O(step^2)); round-off: ulp(6.4e6 m) over 1.7 km, 6e-13 rad
    pos, vel = (v[0] for v in circular.state(np.atleast_1d(-5.0 + 0.5 * 20000 * 5e-4)))
    sub_lon, sub_lat, _ = TO_GEO.transform(*pos)
    east, north = (np.array(TO_ECEF.transform(sub_lon + dlon, sub_lat + dlat, 0.0))
                   - np.array(TO_ECEF.transform(sub_lon - dlon, sub_lat - dlat, 0.0))
                   for dlon, dlat in ((0.01, 0.0), (0.0, 0.01)))
    heading = math.degrees(math.atan2(vel @ east / np.linalg.norm(east), vel @ north / np.linalg.norm(north)))
    # deg (347.4): physically negligible (a point 10 km along the track moves 0.2 um); the references' error is
    # < 1e-10 deg; measured 1.7e-11 here and generic (a forward difference over 1e-6 deg missed by 4.7e-7)
    assert slant.heading_deg() == pytest.approx(heading % 360.0, abs=1e-9)
    text = slant.describe()
    assert "slant range, 20000 x 20000 px, right-looking, zero Doppler" in text and "11 state vectors" not in text


def test_shapes_broadcast_and_nan_propagates(slant):
    col = np.full((3, 4), 1000.0)
    row = np.linspace(100, 19000, 4)
    lon, lat = slant.localise(col, row, 250.0)
    assert lon.shape == lat.shape == (3, 4)
    c, r = slant.project(lon, lat, 250.0)
    assert c.shape == (3, 4) and np.abs(c - 1000.0).max() < ROUND_TRIP_TOL_PX  # px; measured 5.0e-10, 6.9e-10
    lon[0, 0] = np.nan
    c, r = slant.project(lon, lat, 250.0)
    assert np.isnan(c[0, 0]) and np.isnan(r[0, 0]) and np.isfinite(c[1:]).all()
    lon, lat = slant.localise(np.array([np.nan, 10.0]), np.array([5.0, 5.0]), 0.0, on_failure="nan")
    assert np.isnan(lon[0]) and np.isfinite(lon[1])
    with pytest.raises(InputError, match="1 of 2 points have a pixel or height that is not a number"):
        slant.localise(np.array([np.nan, 10.0]), np.array([5.0, 5.0]), 0.0)
    c, r = slant.project(np.array(lon[1]), np.array(lat[1]), 0.0)
    assert np.shape(c) == ()


def test_clear_errors_outside_the_validity_domain(slant, circular):
    # a range shorter than the satellite's altitude cannot reach the ground
    with pytest.raises(ValidityError, match="do not reach the Earth's surface"):
        slant.rdr2geo(0.0, 500e3, 0.0)
    # a point far along the track reaches zero Doppler only outside the orbit's 120 s
    p, v = circular.state(300.0)
    lon, lat, _ = TO_GEO.transform(*p)
    with pytest.raises(ValidityError, match="never reach zero Doppler"):
        slant.project(lon, lat, 0.0)
    # lines far beyond the image (and the orbit)
    with pytest.raises(ValidityError, match="the point lies outside the image of 20000 x 20000 px"):
        slant.localise(100.0, 1e7, 0.0)
    with pytest.raises(ValidityError, match="outside the orbit"):
        slant.rdr2geo(1e7 * slant.line_interval, 900e3, 0.0)
    with pytest.raises(InputError, match="look side"):
        stripmap_geometry(circular.orbit(), look_side="up")
    with pytest.raises(InputError, match="ground range"):
        stripmap_geometry(circular.orbit(), kind="ground")
    with pytest.raises(InputError, match="does not cover the image lines"):
        stripmap_geometry(circular.orbit(-10, 10, 10.0), first_line_s=-5.0, n_lines=40000)


def test_geodetic_helpers_agree_with_proj_for_targets(slant):
    lon, lat = slant.localise(np.array([5000.0]), np.array([5000.0]), 1234.5)
    x = np.stack(geodetic_to_ecef(lon, lat, 1234.5), axis=-1)
    _, _, h = transform_arrays(TO_GEO, x[:, 0], x[:, 1], x[:, 2])  # one point: pyproj's array path
    assert abs(h[0] - 1234.5) < 1e-7  # m; measured 1.0e-8
