"""The simulator's pushbroom camera and SAR geometry builders against geometric truths."""

import math

import numpy as np
import pytest

from sar_optical_stereo.core.geodesy import enu_basis, geodetic_to_ecef
from sar_optical_stereo.core.simulation.sensors import (
    build_pushbroom,
    build_sar_geometry,
    sun_synchronous_inclination,
    track_heading,
)

CENTRE = (11.57, 48.14, 560.0)
GM_WGS84 = 3.986004418e14  # m^3/s^2, the WGS84 defining constant
OMEGA_WGS84 = 7.292115e-5  # rad/s
#: Round-off of an ECEF coordinate (|x| < 2^23 m: ulp 2^-30 m = 9.3e-10 m) through the orbit or position
#: polynomial, the rotations, geodetic_to_ecef and a Newton solve: a generous 32 ulp = 3.0e-8 m on any
#: IEEE-754 double arithmetic (with or without FMA, any SIMD width, any libm); the bounds below derive from it
ECEF_ROUNDOFF_M = 32 * 2.0**-30


def _bounds(half_deg=0.002, h=(540.0, 600.0)):
    lon = CENTRE[0] + np.array([-1, 1, 1, -1] * 2) * half_deg
    lat = CENTRE[1] + np.array([1, 1, -1, -1] * 2) * half_deg
    return lon, lat, np.r_[np.full(4, h[0]), np.full(4, h[1])]


@pytest.fixture(scope="module")
def camera():
    return build_pushbroom(CENTRE, _bounds(), off_nadir_deg=20.0, azimuth_deg=100.0, gsd_m=0.8)


def _circle_heading(lat_deg, incl_deg, passage):
    """Heading of an inclined great circle where it crosses ``lat_deg``, from its position and velocity."""
    i, phi = math.radians(incl_deg), math.radians(lat_deg)
    u = math.asin(math.sin(phi) / math.sin(i))  # argument of latitude, ascending node on the x axis
    if passage == "descending":
        u = math.pi - u
    r = np.array([math.cos(u), math.sin(u) * math.cos(i), math.sin(u) * math.sin(i)])
    v = np.array([-math.sin(u), math.cos(u) * math.cos(i), math.cos(u) * math.sin(i)])
    lam = math.atan2(r[1], r[0])
    east = np.array([-math.sin(lam), math.cos(lam), 0.0])
    north = np.array([-math.sin(phi) * math.cos(lam), -math.sin(phi) * math.sin(lam), math.cos(phi)])
    return math.degrees(math.atan2(v @ east, v @ north)) % 360.0


def test_sun_synchronous_inclination_matches_known_orbits():
    # deg; measured 0.015 and 0.023 against published figures rounded to 0.01 and 0.1 deg
    assert sun_synchronous_inclination(514e3) == pytest.approx(97.44, abs=0.05)  # TerraSAR-X: 97.44 deg
    assert sun_synchronous_inclination(770e3) == pytest.approx(98.5, abs=0.1)  # WorldView-2: ~98.5 deg
    for lat, incl, passage in [(48.0, 97.44, "descending"), (48.0, 97.44, "ascending"), (-30.0, 60.0, "ascending"),
                               (10.0, 45.0, "descending")]:
        expected = _circle_heading(lat, incl, passage)  # 191.16 and 348.84 deg for the first two
        # deg; round-off: two routes through a few libm calls (1 ulp, ~1e-16 rad each, ~1e-15 rad in all) and the
        # rounding of results near 360 deg (ulp 5.7e-14): < 3e-13 deg; measured 2.8e-14 here and generic
        assert track_heading(lat, incl, passage) == pytest.approx(expected, abs=1e-12)


def test_pushbroom_round_trip_and_collinearity(camera):
    rng = np.random.default_rng(0)
    w, h = camera.image_size
    col, row = rng.uniform(0, w, 500), rng.uniform(0, h, 500)
    hh = rng.uniform(540, 600, 500)
    lon, lat = camera.localise(col, row, hh)
    c2, r2 = camera.project(lon, lat, hh)
    # px; round-off: two solves, 2 x ECEF_ROUNDOFF_M, over 0.8 m pixels: 7.5e-8 px (the Newton solves stop at
    # steps < 1e-6 m and 1e-10 s and converge quadratically); measured 3.4e-9 here, 2.9e-9 generic
    assert np.max(np.hypot(c2 - col, r2 - row)) < 2e-7
    # independent check: at its imaging time the point lies in the scan plane (x_cam = 0) and on the ray
    xyz = np.stack(geodetic_to_ecef(lon, lat, hh), -1)
    t = camera.line_time(row)
    cam = camera.camera_vector(t, xyz)
    # rad: in the scan plane, to the round-off of the point and the camera position, 2 x ECEF_ROUNDOFF_M over
    # the 8.3e5 m range: 7e-14 rad; measured 2.4e-15 here and generic
    assert np.max(np.abs(cam[:, 0] / cam[:, 2])) < 2e-13
    # px: the same 7e-14 rad times the focal length, 8.3e5 m / 0.8 m = 1.04e6 px: 7.5e-8 px; measured 1.9e-9
    # here, 1.5e-9 generic
    np.testing.assert_allclose(camera.col_centre - camera.focal_px * cam[:, 1] / cam[:, 2], col,
                               rtol=0, atol=2e-7)


def test_pushbroom_views_from_the_requested_direction_at_the_requested_gsd(camera):
    lon0, lat0, h0 = CENTRE
    col, row = camera.project(lon0, lat0, h0)
    pos = camera.position(camera.line_time(row))
    p = np.array(geodetic_to_ecef(lon0, lat0, h0))
    los = (pos - p) / np.linalg.norm(pos - p)
    e, n, u = (np.asarray(v) for v in enu_basis(lon0, lat0))
    # deg: physically negligible (1.7e-12 rad, 1.4 um at 830 km); round-off: 2 x ECEF_ROUNDOFF_M over 8.3e5 m,
    # 7e-14 rad = 4e-12 deg; measured 9.9e-14 here, 1.4e-14 generic
    assert math.degrees(math.atan2(los @ e, los @ n)) % 360 == pytest.approx(100.0, abs=1e-10)
    nadir = -pos / np.linalg.norm(pos)
    # deg, off-nadir; measured 0.028: the builder aims with the geodetic vertical, this nadir is geocentric
    assert math.degrees(math.acos(-los @ nadir)) == pytest.approx(20.0, abs=0.05)
    lo, la = camera.localise(np.array([col, col + 1.0, col]), np.array([row, row, row + 1.0]), h0)
    q = np.stack(geodetic_to_ecef(lo, la, h0), -1)
    across, along = np.linalg.norm(q[1] - q[0]), np.linalg.norm(q[2] - q[0])
    # m; a difference over one pixel is not the derivative the builder sets (the image scale changes over it):
    # measured rel 3.9e-7 (across) and 5.0e-7 (along), here and generic; round-off adds <= 2 x ECEF_ROUNDOFF_M /
    # 0.8 m = 7.5e-8
    assert across == pytest.approx(0.8, rel=1e-6)
    assert along == pytest.approx(0.8, rel=1e-6)
    # the image is not mirrored: ground east and north map to a positive-determinant image frame
    c_e, r_e = camera.project(lon0 + 1e-4, lat0, h0)
    c_n, r_n = camera.project(lon0, lat0 + 1e-4, h0)
    jac = np.array([[c_e - col, c_n - col], [r_e - row, r_n - row]])
    assert np.linalg.det(jac) < 0  # like a north-up map (row grows southwards): det(east, north) < 0


@pytest.mark.parametrize("passage, look", [("descending", "right"), ("ascending", "left")])
def test_sar_geometry_sees_the_centre_at_the_incidence(passage, look):
    sar = build_sar_geometry(CENTRE, _bounds(), passage=passage, look_side=look, incidence_deg=35.0, pixel_m=1.0)
    lon0, lat0, h0 = CENTRE
    t, r = sar.geo2rdr(lon0, lat0, h0)
    # deg; measured 0.023 and 0.027 (the builder aims at t = 0, the zero-Doppler time of the centre is 2.3 and
    # 1.8 s off it)
    assert float(sar.incidence_angle(lon0, lat0, h0)) == pytest.approx(35.0, abs=0.07)
    pos, vel, _ = sar.orbit.interpolate(np.atleast_1d(t))
    # m altitude above the equatorial radius (a circular orbit), at 2 s from a state vector: the Hermite
    # position error (< 5e-9 m, test_sar_orbit) and ECEF_ROUNDOFF_M: 3.5e-8 m; measured 1.9e-9 (2 ulp) here,
    # 9.3e-10 generic
    assert np.linalg.norm(pos[0]) - 6378137.0 == pytest.approx(514e3, abs=1e-7)
    # a circular Kepler orbit: the inertial speed (Earth-fixed velocity + omega x r) is sqrt(GM / r)
    v_inertial = vel[0] + np.cross([0.0, 0.0, OMEGA_WGS84], pos[0])
    # rel; the Hermite velocity is the derivative of a degree-7 fit to positions of 6.9e6 m: round-off ~10 ulp
    # (9.3e-10 m) / 10 s = 1e-9 m/s, 1.3e-13 of 7.6 km/s; measured 5.0e-15 here, 3.8e-15 generic
    assert np.linalg.norm(v_inertial) == pytest.approx(math.sqrt(GM_WGS84 / np.linalg.norm(pos[0])), rel=1e-12)
    # s apart: the vector times are whole ns times 1e-9 (one correctly rounded product each, 0.5 ulp of <= 60 s),
    # so their differences are off by <= 1 ulp(60) = 7.1e-15 on any IEEE arithmetic; measured 7.1e-15
    np.testing.assert_allclose(np.diff(sar.orbit.t), 10.0, rtol=0, atol=5e-14)
    # plausibility only (measured 196.9 and 349.6 deg): the track turns with the satellite's own latitude,
    # some 3 deg of longitude from the scene, so no exact figure is at hand
    heading = sar.heading_deg()
    assert (180 < heading < 200) if passage == "descending" else (340 < heading < 360)
    # the image is the scene plus margin_px (24) on each side: first pixel centres at 24.5, and the
    # last ones less than a pixel inside the far margin (image sizes are rounded up)
    w, h = sar.image_size
    col, row = sar.project(*_bounds())
    # px (1 m of slant range): the builder's probe geometry and this one solve geo2rdr from different starts, so
    # their ranges differ by the orbit's round-off at slightly different times (ECEF_ROUNDOFF_M, 3e-8 m) and a few
    # ulp of 6.2e5 m in the range / range-time conversions: < 4e-8 px; measured 4.7e-12 here, 1.3e-10 generic,
    # 5.2e-10 on an AMD EPYC
    assert col.min() == pytest.approx(24.5, abs=1e-7)
    # px; measured 3.4e-6, 3.1e-6: the first line time is rounded to the ns, 0.5 ns / 141 us = 3.5e-6 line (plus
    # round-off, 3e-8 m / 7 km/s / 141 us = 3e-11 line)
    assert row.min() == pytest.approx(24.5, abs=5e-6)
    assert -0.5 <= w - 24 - col.max() < 0.5 and -0.5 <= h - 24 - row.max() < 0.5  # measured 0.18, 0.19
    # 1 m pixels: c / (2 x 1.0) is exact, and so is the way back; measured 0
    assert (sar.range_sampling_rate * 2 / 299792458.0) == pytest.approx(1.0, rel=1e-15)
