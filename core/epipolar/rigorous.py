"""The paper's rigorous SAR-optical epipolar model (equations colli1 to epif).

For an optical pixel (x_l = 0, y_l) imaged by the pushbroom camera at time tau,
the line of sight is X = X_o + s d (collinearity, equation colli2).  With the
SAR sensor moving linearly, X_s(x_r) = X_s0 + V k x_r (equations position/time;
x_r the SAR line, k the line interval), the zero-Doppler condition
V . (X - X_s) = 0 (equation dopEx1) makes s, hence X, linear in x_r (equations
Z1-XY2), and the range equation (range3) gives

    Gamma y_r = sqrt(F2 x_r^2 + F1 x_r + F0) - R0                      (epif)

with Gamma the slant-range pixel spacing and R0 the range of the first sample.
The paper writes the line of sight with Z as its parameter; ``s`` (distance
along the ray) is the same line, parametrised without the division by d_z.

:func:`epif_coefficients` evaluates F0, F1, F2, Gamma, R0 from the simulator's
true camera and SAR geometry; :func:`epif_sar_curve` samples the curve, and
:func:`compare_with_curve` measures how far a curve computed another way (the
RPC chain) lies from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geodesy import SPEED_OF_LIGHT

__all__ = ["EpifModel", "compare_with_curve", "epif_coefficients", "linearised_sar_geometry"]


@dataclass
class EpifModel:
    """Equation epif for one optical pixel: SAR sample y_r (0-based) as a function of SAR line x_r (0-based)."""

    f0: float
    f1: float
    f2: float
    gamma: float
    r0: float
    t_ref: float  # s since the SAR orbit epoch: where the linear motion is tangent to the orbit
    line_interval: float
    t0: float  # time of SAR line 0

    def sample(self, x_r):
        """y_r at lines x_r (arrays)."""
        x = np.asarray(x_r, np.float64)
        return (np.sqrt(self.f2 * x * x + self.f1 * x + self.f0) - self.r0) / self.gamma

    def curve_gdal(self, rows):
        """(col, row) in GDAL coordinates at GDAL rows ``rows``."""
        rows = np.asarray(rows, np.float64)
        return self.sample(rows - 0.5) + 0.5, rows

    def lines_for_sample(self, y_r):
        """The lines x_r whose curve reaches sample y_r: both roots of the quadratic (NaN if none)."""
        rhs = (self.r0 + self.gamma * np.asarray(y_r, np.float64)) ** 2
        a, b, c = self.f2, self.f1, self.f0 - rhs
        disc = b * b - 4 * a * c
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        return (-b - sq) / (2 * a), (-b + sq) / (2 * a)


def epif_coefficients(camera, sar, opt_col: float, opt_row: float, h_ref: float = 0.0,
                      t_ref: float | None = None) -> EpifModel:
    """Equation epif's coefficients for an optical pixel.

    The SAR motion is linearised (position and velocity of the orbit at ``t_ref``), as
    the paper assumes; the curve is exact where its points are imaged at ``t_ref`` and
    departs from the rigorous one as the orbit's velocity turns away from ``V`` (the
    zero-Doppler plane rotates at the orbit's angular rate).

    Args:
        camera: the simulator's :class:`core.simulation.pushbroom.PushbroomCamera`.
        sar: the simulator's SAR geometry (:class:`core.sar.geometry.SarGeometry`, zero Doppler, slant range).
        opt_col, opt_row: the optical pixel (GDAL coordinates).
        h_ref: height (m) of the ray point whose zero-Doppler time is ``t_ref`` (used when
            ``t_ref`` is not given).
        t_ref: time (s since the SAR orbit epoch) about which the SAR motion is linearised.
    """
    origin, d = camera.ray(np.array([opt_col]), np.array([opt_row]))
    x_o, d = origin[0], d[0]
    if t_ref is None:
        lon, lat = camera.localise(np.array([opt_col]), np.array([opt_row]), np.array([h_ref]))
        t_ref, _ = sar.geo2rdr(lon, lat, np.array([h_ref]))
        t_ref = float(np.asarray(t_ref).ravel()[0])
    s0, v, _ = sar.orbit.interpolate(np.atleast_1d(t_ref))
    s0, v = s0[0], v[0]
    k = sar.line_interval
    t0 = sar.row_to_line_time(0.5)  # time of line index 0 (GDAL row 0.5)
    vv = float(v @ v)
    vd = float(v @ d)
    # s(x) = alpha + beta x  from  V . (X_o + s d - S0 - V (t0 + k x - t_ref)) = 0
    alpha = (vv * (t0 - t_ref) - float(v @ (x_o - s0))) / vd
    beta = vv * k / vd
    # P(x) - X_s(x) = A0 + A1 x
    a0 = (x_o - s0) + alpha * d - v * (t0 - t_ref)
    a1 = beta * d - v * k
    gamma = SPEED_OF_LIGHT / (2.0 * sar.range_sampling_rate)
    r0 = 0.5 * SPEED_OF_LIGHT * sar.near_range_time
    return EpifModel(f0=float(a0 @ a0), f1=float(2.0 * a0 @ a1), f2=float(a1 @ a1), gamma=gamma, r0=r0,
                     t_ref=t_ref, line_interval=k, t0=t0)


def compare_with_curve(model: EpifModel, col, row) -> dict[str, object]:
    """Distances (px) from the vertices (col, row) of another curve to the epif curve.

    The SAR epipolar curve of an optical pixel can run nearly along range, so the
    distance to the nearest point of the curve is used, not a difference at equal
    rows: a coarse search over the lines, refined by golden-section search.
    """
    col = np.asarray(col, np.float64)
    row = np.asarray(row, np.float64)
    lo, hi = float(np.nanmin(row)) - 5.0, float(np.nanmax(row)) + 5.0
    lines = np.linspace(lo, hi, 4001)
    ec, er = model.curve_gdal(lines)

    def dist2(x):
        c, r = model.curve_gdal(x)
        return (c - col) ** 2 + (r - row) ** 2

    k = np.argmin((col[:, None] - ec[None, :]) ** 2 + (row[:, None] - er[None, :]) ** 2, axis=1)
    step = lines[1] - lines[0]
    a, b = lines[k] - step, lines[k] + step
    g = (np.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):  # golden-section search, vectorised over the vertices
        x1, x2 = b - g * (b - a), a + g * (b - a)
        left = dist2(x1) < dist2(x2)
        b = np.where(left, x2, b)
        a = np.where(left, a, x1)
    dist = np.sqrt(dist2(0.5 * (a + b)))
    return {"max_px": float(np.max(dist)), "rms_px": float(np.sqrt(np.mean(dist ** 2))), "distances_px": dist}


def linearised_sar_geometry(sar, t_ref: float):
    """The SAR geometry with its orbit replaced by the straight line tangent at ``t_ref``.

    With it, the rigorous chain (pushbroom localisation, range-Doppler projection)
    must reproduce equation epif exactly: a check of the derivation and of both
    implementations; the difference between this geometry's curves and the true
    orbit's is the cost of the paper's linear-motion assumption.
    """
    import dataclasses

    from ..sar.orbit import Orbit

    pos, vel, _ = sar.orbit.interpolate(np.atleast_1d(t_ref))
    p0, v0 = pos[0], vel[0]
    t = sar.orbit.t
    orbit = Orbit(sar.orbit.times_utc, p0[None, :] + v0[None, :] * (t - t_ref)[:, None],
                  np.repeat(v0[None, :], t.size, axis=0), epoch=sar.orbit.epoch)
    return dataclasses.replace(sar, orbit=orbit, name=(sar.name or "SAR") + " (linear motion)")
