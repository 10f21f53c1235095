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


def _bounds(half_deg=0.002, h=(540.0, 600.0)):
    lon = CENTRE[0] + np.array([-1, 1, 1, -1] * 2) * half_deg
    lat = CENTRE[1] + np.array([1, 1, -1, -1] * 2) * half_deg
    return lon, lat, np.r_[np.full(4, h[0]), np.full(4, h[1])]


@pytest.fixture(scope="module")
def camera():
    return build_pushbroom(CENTRE, _bounds(), off_nadir_deg=20.0, azimuth_deg=100.0, gsd_m=0.8)


def test_sun_synchronous_inclination_matches_known_orbits():
    assert sun_synchronous_inclination(514e3) == pytest.approx(97.44, abs=0.05)  # TerraSAR-X: 97.44 deg
    assert sun_synchronous_inclination(770e3) == pytest.approx(98.5, abs=0.1)  # WorldView-2: ~98.5 deg
    assert 180 < track_heading(48.0, 97.44, "descending") < 200
    assert -20 < track_heading(48.0, 97.44, "ascending") - 360 < 0


def test_pushbroom_round_trip_and_collinearity(camera):
    rng = np.random.default_rng(0)
    w, h = camera.image_size
    col, row = rng.uniform(0, w, 500), rng.uniform(0, h, 500)
    hh = rng.uniform(540, 600, 500)
    lon, lat = camera.localise(col, row, hh)
    c2, r2 = camera.project(lon, lat, hh)
    assert np.max(np.hypot(c2 - col, r2 - row)) < 1e-6  # px
    # independent check: at its imaging time the point lies in the scan plane (x_cam = 0) and on the ray
    xyz = np.stack(geodetic_to_ecef(lon, lat, hh), -1)
    t = camera.line_time(row)
    cam = camera.camera_vector(t, xyz)
    assert np.max(np.abs(cam[:, 0] / cam[:, 2])) < 1e-9  # rad: in the scan plane
    np.testing.assert_allclose(camera.col_centre - camera.focal_px * cam[:, 1] / cam[:, 2], col, atol=1e-6)


def test_pushbroom_views_from_the_requested_direction_at_the_requested_gsd(camera):
    lon0, lat0, h0 = CENTRE
    col, row = camera.project(lon0, lat0, h0)
    pos = camera.position(camera.line_time(row))
    p = np.array(geodetic_to_ecef(lon0, lat0, h0))
    los = (pos - p) / np.linalg.norm(pos - p)
    e, n, u = (np.asarray(v) for v in enu_basis(lon0, lat0))
    assert math.degrees(math.atan2(los @ e, los @ n)) % 360 == pytest.approx(100.0, abs=0.01)  # deg
    nadir = -pos / np.linalg.norm(pos)
    assert math.degrees(math.acos(-los @ nadir)) == pytest.approx(20.0, abs=0.05)  # deg, off-nadir (geocentric)
    lo, la = camera.localise(np.array([col, col + 1.0, col]), np.array([row, row, row + 1.0]), h0)
    q = np.stack(geodetic_to_ecef(lo, la, h0), -1)
    across, along = np.linalg.norm(q[1] - q[0]), np.linalg.norm(q[2] - q[0])
    assert across == pytest.approx(0.8, rel=1e-3)  # m
    assert along == pytest.approx(0.8, rel=1e-3)  # m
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
    assert float(sar.incidence_angle(lon0, lat0, h0)) == pytest.approx(35.0, abs=0.1)  # deg
    pos, vel, _ = sar.orbit.interpolate(np.atleast_1d(t))
    assert np.linalg.norm(pos[0]) - 6378137.0 == pytest.approx(514e3, abs=1e3)  # m altitude (equatorial radius)
    assert 7000 < np.linalg.norm(vel[0]) < 7700  # m/s, Earth-fixed speed of a 514 km orbit
    assert np.allclose(np.diff(sar.orbit.t), 10.0)  # state vectors 10 s apart
    heading = sar.heading_deg()
    assert (180 < heading < 200) if passage == "descending" else (340 < heading < 360)
    w, h = sar.image_size
    col, row = sar.project(*_bounds())
    assert np.all((col > 0) & (col < w) & (row > 0) & (row < h))  # the scene is inside the image
    assert (sar.range_sampling_rate * 2 / 299792458.0) == pytest.approx(1.0)  # 1 m slant-range pixels
