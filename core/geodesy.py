"""WGS84 geodesy: geodetic <-> Earth-centred Earth-fixed (ECEF) coordinates, local frames.

Conventions used throughout ``core``:

* geodetic coordinates are ``lon``, ``lat`` in degrees on WGS84 and ``h`` the
  ellipsoidal height in metres (EPSG:4979);
* ECEF coordinates are ``x``, ``y``, ``z`` in metres (EPSG:4978, the frame of
  Sentinel-1 and TerraSAR-X orbit state vectors).

Every function is vectorised: arguments are numpy arrays (or scalars) of any
broadcastable shape; results have the broadcast shape and are float64.

The inverse transformation is Vermeille's closed form (H. Vermeille, "Direct
transformation from geocentric coordinates to geodetic coordinates", Journal of
Geodesy 76, 451-454, 2002), followed by one Newton correction of the latitude
that removes the last round-off; it is exact to well below a micrometre for
every point farther than about 50 km from the Earth's centre (the surface,
aircraft, satellites), which the tests check against PROJ.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "SPEED_OF_LIGHT",
    "WGS84_A",
    "WGS84_B",
    "WGS84_E2",
    "WGS84_F",
    "WGS84_OMEGA",
    "ecef_to_geodetic",
    "enu_basis",
    "geocentric_radius",
    "geodetic_to_ecef",
]

#: speed of light in vacuum, m/s (exact, SI definition)
SPEED_OF_LIGHT = 299792458.0
#: WGS84 semi-major axis, m
WGS84_A = 6378137.0
#: WGS84 flattening
WGS84_F = 1.0 / 298.257223563
#: WGS84 semi-minor axis, m
WGS84_B = WGS84_A * (1.0 - WGS84_F)
#: WGS84 first eccentricity squared
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
#: WGS84 mean angular velocity of the Earth, rad/s
WGS84_OMEGA = 7.292115e-5


def _f64(*arrays):
    return np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in arrays))


def geodetic_to_ecef(lon_deg, lat_deg, h_m):
    """Geodetic WGS84 (lon, lat in degrees, h in m) to ECEF (x, y, z in m).

    Args:
        lon_deg, lat_deg, h_m: arrays of any broadcastable shape.

    Returns:
        ``(x, y, z)``: three float64 arrays of the broadcast shape, metres.
    """
    lon_deg, lat_deg, h_m = _f64(lon_deg, lat_deg, h_m)
    lon = np.radians(lon_deg)
    lat = np.radians(lat_deg)
    sin_lat = np.sin(lat)
    cos_lat = np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * sin_lat * sin_lat)
    x = (n + h_m) * cos_lat * np.cos(lon)
    y = (n + h_m) * cos_lat * np.sin(lon)
    z = (n * (1.0 - WGS84_E2) + h_m) * sin_lat
    return x, y, z


def ecef_to_geodetic(x, y, z):
    """ECEF (x, y, z in m) to geodetic WGS84 (lon, lat in degrees, h in m).

    Closed form (Vermeille 2002) plus one Newton step on the latitude; exact to
    < 1e-6 m for points more than ~50 km from the Earth's centre.

    Args:
        x, y, z: arrays of any broadcastable shape, metres.

    Returns:
        ``(lon_deg, lat_deg, h_m)``: float64 arrays of the broadcast shape.
    """
    x, y, z = _f64(x, y, z)
    a2 = WGS84_A * WGS84_A
    e2 = WGS84_E2
    e4 = e2 * e2
    rho2 = x * x + y * y
    rho = np.sqrt(rho2)
    p = rho2 / a2
    q = (1.0 - e2) / a2 * z * z
    r = (p + q - e4) / 6.0
    s = e4 * p * q / (4.0 * r * r * r)
    t = np.cbrt(1.0 + s + np.sqrt(s * (2.0 + s)))
    u = r * (1.0 + t + 1.0 / t)
    v = np.sqrt(u * u + e4 * q)
    w = e2 * (u + v - q) / (2.0 * v)
    k = np.sqrt(u + v + w * w) - w
    d = k * rho / (k + e2)
    lat = 2.0 * np.arctan2(z, d + np.hypot(d, z))
    # one Newton step on f(lat) = rho*sin(lat) - z*cos(lat) - a*e2*sin(lat)*cos(lat)/W = 0
    # (W = sqrt(1 - e2 sin^2 lat)); it removes the closed form's round-off near the poles
    sl, cl = np.sin(lat), np.cos(lat)
    wf = np.sqrt(1.0 - e2 * sl * sl)
    f = rho * sl - z * cl - WGS84_A * e2 * sl * cl / wf
    df = rho * cl + z * sl - WGS84_A * e2 * ((cl * cl - sl * sl) / wf + e2 * sl * sl * cl * cl / wf**3)
    lat = lat - f / df
    sl, cl = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - e2 * sl * sl)
    # height: the projection of (rho, z) - foot point on the normal, stable at all latitudes
    h = rho * cl + z * sl - n * (1.0 - e2 * sl * sl)
    lon = np.arctan2(y, x)
    return np.degrees(lon), np.degrees(lat), h


def enu_basis(lon_deg, lat_deg):
    """Local east, north, up unit vectors (in ECEF) at geodetic lon, lat.

    Args:
        lon_deg, lat_deg: arrays of any broadcastable shape ``S``, degrees.

    Returns:
        ``(east, north, up)``: three float64 arrays of shape ``S + (3,)``.
    """
    lon_deg, lat_deg = _f64(lon_deg, lat_deg)
    lon = np.radians(lon_deg)
    lat = np.radians(lat_deg)
    sl, cl = np.sin(lon), np.cos(lon)
    sp, cp = np.sin(lat), np.cos(lat)
    zero = np.zeros_like(lon)
    east = np.stack([-sl, cl, zero], axis=-1)
    north = np.stack([-sp * cl, -sp * sl, cp], axis=-1)
    up = np.stack([cp * cl, cp * sl, sp], axis=-1)
    return east, north, up


def geocentric_radius(lat_deg):
    """Distance from the Earth's centre to the WGS84 ellipsoid at geodetic latitude, m."""
    lat = np.radians(np.asarray(lat_deg, dtype=np.float64))
    x, _, z = geodetic_to_ecef(0.0, np.degrees(lat), 0.0)
    return np.hypot(x, z)
