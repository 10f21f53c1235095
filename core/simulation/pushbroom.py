"""A rigorous linear-array pushbroom camera: the optical sensor of the simulator.

The collinearity model of the paper (equation colli1, after Kratky 1988)::

    (0, y_l, f)^T = lambda * R(t) * (X - X_o(t))

with the platform position ``X_o(t)`` and the attitude ``R(t)`` as
time-dependent polynomials.  Here ``R(t)`` maps ECEF vectors into the camera
frame (x along the scan direction, y along the CCD line, z the boresight):
``R(t) = R_pert(t) C O(t)``, where ``O(t)`` is the orbital frame of the
position polynomial at t (rows: along-track, cross-track, nadir), ``C`` a
fixed pointing rotation (off-nadir and azimuth of the view) and ``R_pert(t)``
small roll/pitch/yaw polynomials (attitude drift).

Image coordinates are GDAL's: the centre of image line ``i`` is imaged at
``t0 + i * line_interval`` and lies at row ``i + 0.5``; the CCD element ``j``
has its centre at column ``j + 0.5``, and the column of a ray with camera
direction (0, y, z) is ``col_centre - focal_px * y / z``: columns grow towards
-y, so that with x along the flight direction and z towards the ground the
image is seen as from above, not mirrored.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ConvergenceError
from ..geodesy import ecef_to_geodetic, geodetic_to_ecef
from ..sensor import EARTH_HEIGHTS, Failure, check_on_failure, on_earth, screen_pixels, settle_failures

__all__ = ["PushbroomCamera", "rotation_rpy"]


def rotation_rpy(roll, pitch, yaw):
    """Rotation matrices (..., 3, 3) for small roll (about x), pitch (about y), yaw (about z), rad."""
    roll, pitch, yaw = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (roll, pitch, yaw)))
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    one, zero = np.ones_like(roll), np.zeros_like(roll)
    rx = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, cr, -sr], -1), np.stack([zero, sr, cr], -1)], -2)
    ry = np.stack([np.stack([cp, zero, sp], -1), np.stack([zero, one, zero], -1), np.stack([-sp, zero, cp], -1)], -2)
    rz = np.stack([np.stack([cy, -sy, zero], -1), np.stack([sy, cy, zero], -1), np.stack([zero, zero, one], -1)], -2)
    return rz @ ry @ rx


def _poly(coeffs: np.ndarray, t):
    """Evaluate polynomials with coefficients (m, k) (ascending powers) at t: (..., m)."""
    t = np.asarray(t, np.float64)
    powers = t[..., None] ** np.arange(coeffs.shape[1])
    return powers @ coeffs.T


def _poly_derivative(coeffs: np.ndarray) -> np.ndarray:
    k = coeffs.shape[1]
    if k == 1:
        return np.zeros_like(coeffs)
    return coeffs[:, 1:] * np.arange(1, k)


@dataclass
class PushbroomCamera:
    """A pushbroom camera on a platform moving along a position polynomial.

    Args:
        position_coeffs: (3, k) ECEF position polynomial in t (s), ascending powers, m.
        pointing: (3, 3) fixed rotation ``C`` from the orbital frame to the camera frame.
        attitude_coeffs: (3, k) roll, pitch, yaw polynomials in t (rad) of ``R_pert``.
        t0_s: imaging time of the centre of line 0, s (same time origin as the polynomials).
        line_interval_s: time between lines, s.
        focal_px: focal length in pixels (focal length / detector pitch).
        col_centre: column of the principal point (GDAL pixel coordinates).
        n_cols, n_rows: image size in pixels.
        epoch: the UTC time t = 0 refers to (for metadata only).
    """

    position_coeffs: np.ndarray
    pointing: np.ndarray
    attitude_coeffs: np.ndarray
    t0_s: float
    line_interval_s: float
    focal_px: float
    col_centre: float
    n_cols: int
    n_rows: int
    epoch: str = "2021-06-01T10:30:00Z"
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        self.position_coeffs = np.asarray(self.position_coeffs, np.float64)
        self.attitude_coeffs = np.asarray(self.attitude_coeffs, np.float64)
        self.pointing = np.asarray(self.pointing, np.float64)
        self._vel_coeffs = _poly_derivative(self.position_coeffs)

    @property
    def image_size(self) -> tuple[int, int]:
        return int(self.n_cols), int(self.n_rows)

    # -- platform -------------------------------------------------------------------------
    def position(self, t):
        """Platform position (..., 3) ECEF m at time(s) t."""
        return _poly(self.position_coeffs, t)

    def velocity(self, t):
        return _poly(self._vel_coeffs, t)

    def rotation(self, t):
        """ECEF -> camera rotation matrices (..., 3, 3) at time(s) t."""
        t = np.asarray(t, np.float64)
        p = self.position(t)
        v = self.velocity(t)
        nadir = -p / np.linalg.norm(p, axis=-1, keepdims=True)
        cross = np.cross(nadir, v)
        cross /= np.linalg.norm(cross, axis=-1, keepdims=True)
        along = np.cross(cross, nadir)
        orbital = np.stack([along, cross, nadir], axis=-2)  # rows: orbital axes in ECEF
        rpy = _poly(self.attitude_coeffs, t)
        pert = rotation_rpy(rpy[..., 0], rpy[..., 1], rpy[..., 2])
        return pert @ self.pointing @ orbital

    def camera_vector(self, t, xyz):
        """Camera-frame coordinates (..., 3) of ECEF points xyz (..., 3) at time(s) t."""
        return np.einsum("...ij,...j->...i", self.rotation(t), xyz - self.position(t))

    def line_time(self, row):
        """Imaging time (s) of a (fractional) row in GDAL coordinates."""
        return self.t0_s + (np.asarray(row, np.float64) - 0.5) * self.line_interval_s

    # -- the two verbs --------------------------------------------------------------------
    def project(self, lon, lat, h, tol_s: float = 1e-10, max_iter: int = 30):
        """Ground (lon, lat degrees, h m) -> image (col, row), GDAL pixel coordinates."""
        lon, lat, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (lon, lat, h)))
        shape = lon.shape
        xyz = np.stack(geodetic_to_ecef(lon.ravel(), lat.ravel(), h.ravel()), axis=-1)
        t = np.full(xyz.shape[0], self.t0_s + 0.5 * self.n_rows * self.line_interval_s)
        dt = 1e-3
        for _ in range(max_iter):
            f = self.camera_vector(t, xyz)[:, 0]
            df = (self.camera_vector(t + dt, xyz)[:, 0] - self.camera_vector(t - dt, xyz)[:, 0]) / (2 * dt)
            step = f / df
            t = t - step
            if np.all(np.abs(step) < tol_s):
                break
        else:
            raise ConvergenceError("The pushbroom projection did not converge (a point behind the scan line?).")
        cam = self.camera_vector(t, xyz)
        col = self.col_centre - self.focal_px * cam[:, 1] / cam[:, 2]
        row = (t - self.t0_s) / self.line_interval_s + 0.5
        return col.reshape(shape), row.reshape(shape)

    def ray(self, col, row):
        """Origin (..., 3) and unit direction (..., 3), ECEF, of the line of sight of (col, row)."""
        col, row = np.broadcast_arrays(np.asarray(col, np.float64), np.asarray(row, np.float64))
        t = self.line_time(row)
        d_cam = np.stack([np.zeros_like(col), -(col - self.col_centre) / self.focal_px, np.ones_like(col)], -1)
        d = np.einsum("...ji,...j->...i", self.rotation(t), d_cam)  # R^T d_cam
        d /= np.linalg.norm(d, axis=-1, keepdims=True)
        return self.position(t), d

    # -- validity (core.sensor.SensorModel) ----------------------------------------------
    @property
    def height_range(self) -> tuple[float, float]:
        """Heights (m) the rigorous camera is used at: anywhere on Earth."""
        return EARTH_HEIGHTS

    def ground_valid(self, lon, lat, h) -> np.ndarray:
        return on_earth(lon, lat, h)

    def localise_on_dem(self, col, row, dem, tol_m: float = 1e-3, max_iter: int = 60, on_failure: str = "raise"):
        """Intersect the lines of sight of (col, row) with a DEM; returns lon, lat, h
        (:func:`core.sensor.localise_on_dem`)."""
        from ..sensor import localise_on_dem

        return localise_on_dem(self, col, row, dem, tol_m=tol_m, max_iter=max_iter, on_failure=on_failure)

    def localise(self, col, row, h, on_failure: str = "raise", tol_m: float = 1e-6, max_iter: int = 30):
        """Image (col, row) at height h (m) -> ground (lon, lat) degrees (``on_failure`` as in core.sensor)."""
        check_on_failure(on_failure)
        col, row, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (col, row, h)))
        codes = screen_pixels(self, col, row, h)
        ok = (codes == Failure.OK).reshape(col.shape)
        lon, lat = self._localise(np.where(ok, col, 0.0), np.where(ok, row, 0.0), np.where(ok, h, 0.0), tol_m,
                                  max_iter)
        lon, lat = settle_failures(self, codes, col.ravel(), row.ravel(), h.ravel(), lon.ravel(), lat.ravel(),
                                   on_failure)
        return lon.reshape(col.shape), lat.reshape(col.shape)

    def _localise(self, col, row, h, tol_m, max_iter):
        origin, d = self.ray(col, row)
        # start from the intersection with a sphere of the local geocentric radius plus h
        r_o = np.linalg.norm(origin, axis=-1)
        radius = 6371000.0 + h
        b = np.einsum("...i,...i->...", origin, d)
        c = r_o * r_o - radius * radius
        s = -b - np.sqrt(np.maximum(b * b - c, 0.0))
        for _ in range(max_iter):
            p = origin + s[..., None] * d
            lon, lat, hh = ecef_to_geodetic(p[..., 0], p[..., 1], p[..., 2])
            # d(height)/ds is the component of d along the local vertical (negative: the ray goes down)
            up = np.stack([np.cos(np.radians(lat)) * np.cos(np.radians(lon)),
                           np.cos(np.radians(lat)) * np.sin(np.radians(lon)), np.sin(np.radians(lat))], -1)
            dh_ds = np.einsum("...i,...i->...", d, up)
            step = (hh - h) / dh_ds
            s = s - step
            if np.all(np.abs(step) < tol_m):
                break
        p = origin + s[..., None] * d
        lon, lat, _ = ecef_to_geodetic(p[..., 0], p[..., 1], p[..., 2])
        return lon, lat
