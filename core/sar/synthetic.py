"""Synthetic orbits and geometries with exactly known truth (tests, simulators).

:class:`CircularOrbitModel` is a circular Keplerian orbit in an inertial frame,
seen from the rotating Earth: position and velocity are analytic at any time
(the ECEF velocity is the exact time derivative of the ECEF position), so
interpolation and geolocation can be checked against them.
:class:`LinearOrbitModel` moves on a straight line at constant ECEF velocity,
for which the zero-Doppler time of any point is known in closed form.
"""

from __future__ import annotations

import math

import numpy as np

from ..geodesy import SPEED_OF_LIGHT, WGS84_A, WGS84_OMEGA
from .geometry import SarGeometry
from .orbit import Orbit, parse_utc

__all__ = ["GM_EARTH", "CircularOrbitModel", "LinearOrbitModel", "stripmap_geometry"]

#: Earth's gravitational parameter (WGS84), m^3/s^2
GM_EARTH = 3.986004418e14


class CircularOrbitModel:
    """A circular orbit; times in s since ``epoch``.

    Args:
        epoch: UTC reference time (datetime64 or ISO).
        altitude_m: height above the equatorial radius, m.
        inclination_deg: orbit inclination (97.4 is sun-synchronous at ~700 km).
        node_lon_deg: Earth-fixed longitude of the ascending node at the epoch.
        arg_latitude_deg: argument of latitude at the epoch (0: at the ascending node).
        earth_rotation: False gives an orbit fixed in the Earth frame (a test case
            where the zero-Doppler geometry is exactly planar).
    """

    def __init__(self, epoch, altitude_m=700e3, inclination_deg=97.4, node_lon_deg=0.0, arg_latitude_deg=0.0,
                 earth_rotation=True):
        self.epoch = parse_utc(epoch)
        self.radius = WGS84_A + float(altitude_m)
        self.mean_motion = math.sqrt(GM_EARTH / self.radius**3)
        self.inclination = math.radians(inclination_deg)
        self.node = math.radians(node_lon_deg)
        self.u0 = math.radians(arg_latitude_deg)
        self.omega = WGS84_OMEGA if earth_rotation else 0.0

    def state(self, t):
        """Exact ECEF position (m) and velocity (m/s) at times ``t`` (s); shapes ``t.shape + (3,)``."""
        t = np.asarray(t, dtype=np.float64)
        u = self.u0 + self.mean_motion * t
        ci, si = math.cos(self.inclination), math.sin(self.inclination)
        cn, sn = math.cos(self.node), math.sin(self.node)
        p_hat = np.array([cn, sn, 0.0])
        q_hat = np.array([-ci * sn, ci * cn, si])
        cu, su = np.cos(u)[..., None], np.sin(u)[..., None]
        r_in = self.radius * (cu * p_hat + su * q_hat)
        v_in = self.radius * self.mean_motion * (-su * p_hat + cu * q_hat)
        theta = self.omega * t
        c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]

        def rot(vec):  # rotation by -theta about z
            return np.stack([c[..., 0] * vec[..., 0] + s[..., 0] * vec[..., 1],
                             -s[..., 0] * vec[..., 0] + c[..., 0] * vec[..., 1],
                             vec[..., 2]], axis=-1)

        r_e = rot(r_in)
        v_e = rot(v_in) - np.cross(np.array([0.0, 0.0, self.omega]), r_e)
        return r_e, v_e

    def orbit(self, t_start=-60.0, t_stop=60.0, interval=10.0, **kwargs) -> Orbit:
        """State vectors every ``interval`` s from ``t_start`` to ``t_stop`` (s since epoch)."""
        t = np.arange(t_start, t_stop + 0.5 * interval, interval)
        pos, vel = self.state(t)
        return Orbit.from_seconds(self.epoch, t, pos, vel, **kwargs)


class LinearOrbitModel:
    """A satellite moving on a straight line at constant ECEF velocity (times in s since ``epoch``)."""

    def __init__(self, epoch, position0, velocity):
        self.epoch = parse_utc(epoch)
        self.p0 = np.asarray(position0, dtype=np.float64)
        self.v = np.asarray(velocity, dtype=np.float64)

    def state(self, t):
        t = np.asarray(t, dtype=np.float64)[..., None]
        return self.p0 + t * self.v, np.broadcast_to(self.v, t.shape[:-1] + (3,)).copy()

    def zero_doppler(self, target):
        """Exact zero-Doppler time (s) and slant range (m) of ECEF targets ``(..., 3)``."""
        target = np.asarray(target, dtype=np.float64)
        t = np.einsum("...i,i->...", target - self.p0, self.v) / float(self.v @ self.v)
        p, _ = self.state(t)
        return t, np.linalg.norm(target - p, axis=-1)

    def orbit(self, t_start=-60.0, t_stop=60.0, interval=10.0, **kwargs) -> Orbit:
        t = np.arange(t_start, t_stop + 0.5 * interval, interval)
        pos, vel = self.state(t)
        return Orbit.from_seconds(self.epoch, t, pos, vel, **kwargs)


def stripmap_geometry(orbit: Orbit, *, first_line_s=-5.0, line_interval=5e-4, n_lines=20000,
                      near_range_m=800e3, range_spacing_m=2.0, n_samples=20000, wavelength=0.031,
                      look_side="right", **kwargs) -> SarGeometry:
    """A zero-Doppler slant range geometry on ``orbit`` (first line at ``first_line_s`` s since its epoch)."""
    first = orbit.epoch + np.timedelta64(int(round(first_line_s * 1e9)), "ns")
    return SarGeometry(
        orbit=orbit,
        first_line_time=first,
        line_interval=line_interval,
        near_range_time=2.0 * near_range_m / SPEED_OF_LIGHT,
        range_sampling_rate=SPEED_OF_LIGHT / (2.0 * range_spacing_m),
        n_lines=n_lines,
        n_samples=n_samples,
        wavelength=wavelength,
        look_side=look_side,
        **kwargs,
    )
