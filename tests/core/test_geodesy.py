"""WGS84 geodesy checked against PROJ (EPSG:4979 <-> EPSG:4978) and against definitions."""

import numpy as np
import pyproj
import pytest
import scipy.constants

from sar_optical_stereo.core import geodesy
from sar_optical_stereo.core.geodesy import ecef_to_geodetic, enu_basis, geodetic_to_ecef

TO_ECEF = pyproj.Transformer.from_crs(4979, 4978, always_xy=True)
TO_GEO = pyproj.Transformer.from_crs(4978, 4979, always_xy=True)


def _random_points(n, h_low, h_high, seed=1):
    rng = np.random.default_rng(seed)
    lon = rng.uniform(-180, 180, n)
    lat = rng.uniform(-90, 90, n)
    lat[:8] = [90.0, -90.0, 89.9999999, -89.99999, 0.0, 1e-9, 45.0, -60.0]
    h = rng.uniform(h_low, h_high, n)
    return lon, lat, h


def _horizontal_m(lon1, lat1, lon2, lat2):
    """Small horizontal distance in metres between two geodetic positions."""
    dlon = (lon1 - lon2 + 180.0) % 360.0 - 180.0
    return np.hypot(np.radians(lat1 - lat2) * 6.4e6, np.radians(dlon) * 6.4e6 * np.cos(np.radians(lat1)))


def test_constants_match_their_definitions():
    # against other sources of the definitions: scipy's CODATA constants and PROJ's WGS84 ellipsoid
    assert geodesy.SPEED_OF_LIGHT == scipy.constants.c  # m/s, exact by definition of the metre
    ellipsoid = pyproj.CRS.from_epsg(4979).ellipsoid
    assert geodesy.WGS84_A == ellipsoid.semi_major_metre
    assert 1.0 / geodesy.WGS84_F == pytest.approx(ellipsoid.inverse_flattening, rel=1e-15)  # measured 0
    # the semi-minor axis as Sentinel-1 annotations print it (ellipsoidSemiMinorAxis, rounded to 1e-6 m)
    assert abs(geodesy.WGS84_B - 6.356752314245000e06) < 1e-6  # m; measured 1.8e-7, the print's rounding
    assert abs(ellipsoid.semi_minor_metre - geodesy.WGS84_B) < 1e-8  # m; measured 0 (ulp 9e-10)


def test_geodetic_to_ecef_matches_proj_to_a_micrometre():
    lon, lat, h = _random_points(100_000, -1000.0, 2.0e7)  # ground to GNSS altitude
    x, y, z = geodetic_to_ecef(lon, lat, h)
    xp, yp, zp = TO_ECEF.transform(lon, lat, h)
    err = np.sqrt((x - xp) ** 2 + (y - yp) ** 2 + (z - zp) ** 2)
    # m: two implementations of a few operations on coordinates up to 2.6e7 m (ulp 3.7e-9 m): the sines and
    # cosines (numpy's SIMD loops allow up to 4 ulp) and ~6 products and sums, <= 10 ulp a coordinate on each
    # side, sqrt(3) x 20 ulp = 1.3e-7 m of distance; measured 1.6e-8 (4 ulp) here, 0 generic (numpy's baseline
    # loops round as PROJ does)
    assert err.max() < 2e-7, err.max()


def test_ecef_to_geodetic_matches_proj_near_the_surface():
    # PROJ's own inverse is exact to < 1e-7 m only near the surface; compare there
    lon, lat, h = _random_points(100_000, -1000.0, 5000.0, seed=2)
    x, y, z = TO_ECEF.transform(lon, lat, h)
    lon2, lat2, h2 = ecef_to_geodetic(x, y, z)
    lonp, latp, hp = TO_GEO.transform(x, y, z)
    # m; PROJ's iterative inverse misses by a method error: measured 2.7e-7 (height), 2.2e-7 (horizontal), here
    # and generic
    assert np.abs(h2 - hp).max() < 6e-7
    assert _horizontal_m(lon2, lat2, lonp, latp).max() < 5e-7


@pytest.mark.parametrize("h_low, h_high", [(-1000.0, 9000.0), (2.0e5, 1.0e6), (1.0e6, 2.2e7)])
def test_ecef_to_geodetic_inverts_the_exact_forward_transform(h_low, h_high):
    """Truth: the inputs of PROJ's closed-form (exact up to round-off) forward transform."""
    lon, lat, h = _random_points(100_000, h_low, h_high, seed=3)
    x, y, z = TO_ECEF.transform(lon, lat, h)
    lon2, lat2, h2 = ecef_to_geodetic(x, y, z)
    # m: round-off of ECEF coordinates up to a + h_high, a generous 32 ulp of that magnitude for PROJ's forward
    # and 32 for our inverse (6.0e-8 m up to 8.4e6 m, 2.4e-7 m up to 2.9e7 m); the horizontal error is the same
    # relative to |x|: 64 x 2.2e-16 x 6.4e6 m = 9e-8 m.  Measured 4.1e-9, 5.1e-9, 1.5e-8 (height) and
    # 4.1e-9 .. 4.7e-9 (horizontal) here; 3.3e-9, 3.3e-9, 1.1e-8 and 3.2e-9 generic
    assert np.abs(h2 - h).max() < 64 * np.spacing(geodesy.WGS84_A + h_high)
    assert _horizontal_m(lon2, lat2, lon, lat).max() < 1e-7


def test_shapes_broadcast_and_scalars_work():
    x, y, z = geodetic_to_ecef(np.zeros((2, 3)), 45.0, np.array([0.0, 10.0, 20.0]))
    assert x.shape == y.shape == z.shape == (2, 3)
    lon, lat, h = ecef_to_geodetic(6378137.0, 0.0, 0.0)
    # z = 0 gives atan2(0, x > 0) = 0 exactly (IEEE); h: a metre-scale difference of 6.4e6 m values, ulp 9e-10 m
    assert float(lon) == 0.0 and abs(float(lat)) < 1e-15 and abs(float(h)) < 1e-8  # deg, m; measured 0, 0
    # the poles: an input's ulp (9e-10 m) over 6.4e6 m is 1.4e-16 rad = 8e-15 deg, so 1e-13 deg; h as above
    _, lat_n, h_n = ecef_to_geodetic(0.0, 0.0, geodesy.WGS84_B + 100.0)
    assert abs(float(lat_n) - 90.0) < 1e-13 and abs(float(h_n) - 100.0) < 1e-8  # deg, m; measured 0, 0


def test_enu_basis_is_orthonormal_right_handed_and_matches_derivatives():
    lon, lat, _ = _random_points(2000, 0, 0, seed=4)
    lat = np.clip(lat, -89.9, 89.9)
    east, north, up = enu_basis(lon, lat)
    # components of sines and cosines (numpy's SIMD loops allow up to 4 ulp each) and a product: <= 2e-15
    # relative each, so norms and dot products within ~4e-15, the cross product within ~6e-15.  Measured
    # 3.3e-16 .. 4.4e-16 (norms), 1.1e-16 (dot), 6.7e-16 (cross) here; 2.2e-16, 1.1e-16, 2.2e-16 generic
    for v in (east, north, up):
        assert np.abs(np.linalg.norm(v, axis=-1) - 1).max() < 5e-15
    assert np.abs(np.einsum("...i,...i", east, north)).max() < 5e-15
    assert np.abs(np.cross(east, north) - up).max() < 1e-14
    # up is the ellipsoid normal: the direction in which the height grows (via PROJ).  ECEF is linear in the
    # height along the normal, so points 100 km apart give it to round-off over 1e5 m: a few ulp of 6.4e6 m
    # (9.3e-10 m), <= 8 ulp / 1e5 m = 7.4e-14 (over 1 m one ulp alone is 9.3e-10); measured 1.7e-14
    x0 = np.array(TO_ECEF.transform(lon, lat, np.zeros_like(lon))).T
    x1 = np.array(TO_ECEF.transform(lon, lat, np.full_like(lon, 1e5))).T
    assert np.abs((x1 - x0) / 1e5 - up).max() < 1e-12
    # north: the direction of growing latitude.  A forward difference over 1e-6 deg (0.11 m): the chord tilts
    # by half its angle (8.7e-9 rad) and PROJ's round-off, <= 4 ulp a coordinate, is 2 x 4 x 2.2e-16 / 1.75e-8
    # = 1.0e-7 of the chord; east the same (the chord of a parallel, N cos(lat) x 1.75e-8, against the ulp of
    # N cos(lat)): <= 1.1e-7.  Measured 3.0e-8 (north), 2.3e-8 (east), here and generic
    xn = np.array(TO_ECEF.transform(lon, lat + 1e-6, np.zeros_like(lon))).T
    dn = (xn - x0) / np.linalg.norm(xn - x0, axis=-1)[:, None]
    assert np.abs(dn - north).max() < 2e-7
    xe = np.array(TO_ECEF.transform(lon + 1e-6, lat, np.zeros_like(lon))).T
    de = (xe - x0) / np.linalg.norm(xe - x0, axis=-1)[:, None]
    assert np.abs(de - east).max() < 2e-7
