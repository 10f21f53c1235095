"""Satellite orbits from state vectors, and UTC time handling.

An :class:`Orbit` holds ECEF state vectors (time, position in m, velocity in
m/s; EPSG:4978, Earth-fixed) and interpolates position, velocity and
acceleration at any time inside its span.

Time
----
Absolute times are ``numpy.datetime64[ns]`` (UTC).  Computations use float64
seconds relative to the orbit's reference epoch :attr:`Orbit.epoch` (by default
its first state vector's time), so that a 2-minute orbit keeps a resolution of
about 3e-14 s.  ISO 8601 strings are parsed exactly to the nanosecond by
:func:`parse_utc` (no round trip through float seconds since 1970, which would
lose about 0.1 microsecond).

Interpolation
-------------
Two methods, both local: the ``n_points`` state vectors nearest in time form a
window (chosen so that the query lies in its middle interval).

``"hermite"`` (default, 4 vectors -> degree 7 per axis)
    one polynomial that matches positions AND velocities; velocity and
    acceleration are its derivatives, so position and velocity are exactly
    consistent.  Right for orbits whose velocities are the time derivative of
    their positions (precise orbit files, simulated orbits).

``"lagrange"`` (6 vectors -> degree 5 per axis)
    positions and velocities interpolated *separately* (acceleration is the
    derivative of the velocity polynomial).  Right for orbits whose annotated
    velocities are not the derivative of the annotated positions.  This is the
    case of the Sentinel-1 annotation orbits (``orbitSource = Downlink``: the
    on-board navigation solution): on the two real products in the shared data
    the annotated velocities differ from the derivative of the (smooth, mm-level)
    positions by 9-14 mm/s, while each series on its own is smooth to ~1 mm and
    < 0.01 mm/s.  The Sentinel-1 processor uses the annotated
    velocity in the Doppler equation, so a geometry that must reproduce its
    products has to do the same (see :mod:`.sentinel1`); a Hermite fit instead
    bends the trajectory by ~1 cm between vectors to honour both.

Leave-one-out accuracy on the real Sentinel-1 orbits (10 s apart, one vector
removed so the gap is 20 s) is reported by ``tests/core/test_sar_orbit.py``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np

from ..errors import InputError, MetadataError, ValidityError

__all__ = ["Orbit", "format_utc", "parse_utc", "seconds_between"]

_ISO = re.compile(
    r"^\s*(\d{4})-(\d{2})-(\d{2})[T ](\d{2}):(\d{2}):(\d{2})(?:[.,](\d+))?\s*(Z|[+-]00:?00|UTC)?\s*$",
    re.IGNORECASE,
)


def parse_utc(value) -> np.datetime64:
    """An ISO 8601 UTC time (or a datetime64) as ``numpy.datetime64[ns]``.

    Accepts ``YYYY-MM-DDTHH:MM:SS[.fraction][Z|+00:00]``; fractions with more
    than 9 digits are rounded to the nanosecond.  Times with a non-zero UTC
    offset are refused (SAR metadata is always UTC).

    Raises:
        MetadataError: the text is not such a time.
    """
    if isinstance(value, np.datetime64):
        return value.astype("datetime64[ns]")
    if isinstance(value, bytes):
        value = value.decode("ascii", "replace")
    text = str(value)
    match = _ISO.match(text)
    if match is None:
        raise MetadataError(f"{text!r} is not an ISO 8601 UTC time such as 2021-04-01T15:28:55.111501Z.")
    year, month, day, hour, minute, second, fraction, _zone = match.groups()
    try:
        base = np.datetime64(f"{year}-{month}-{day}T{hour}:{minute}:{second}", "ns")
    except ValueError as err:
        raise MetadataError(f"{text!r} is not a valid date and time: {err}.") from err
    ns = 0
    if fraction:
        digits = (fraction + "0" * 10)[:10]
        ns = (int(digits) + 5) // 10  # round half up at the 10th digit
    return base + np.timedelta64(ns, "ns")


def format_utc(value: np.datetime64) -> str:
    """``numpy.datetime64`` as ISO 8601 UTC with nanoseconds, e.g. ``2021-04-01T15:28:55.111501000Z``."""
    return str(np.datetime64(value, "ns")) + "Z"


def seconds_between(later, earlier) -> float:
    """``later - earlier`` in float64 seconds (both datetime64 or ISO strings), exact to the nanosecond."""
    delta = parse_utc(later) - parse_utc(earlier)
    return float(delta.astype(np.int64)) * 1e-9


def _as_utc_array(times) -> np.ndarray:
    if isinstance(times, np.ndarray) and np.issubdtype(times.dtype, np.datetime64):
        return times.astype("datetime64[ns]")
    return np.array([parse_utc(t) for t in times], dtype="datetime64[ns]")


class Orbit:
    """ECEF state vectors with local Hermite or Lagrange interpolation (see the module doc).

    Args:
        times: ``N`` UTC times (datetime64 or ISO strings), strictly increasing
            after sorting; exact duplicates are dropped.
        positions: ``(N, 3)`` ECEF positions, m.
        velocities: ``(N, 3)`` ECEF velocities, m/s.
        epoch: reference time of the float seconds (default: the first vector's time).
        n_points: state vectors used per interpolation (2..10; default 4 for
            ``"hermite"`` (degree 7), 6 for ``"lagrange"`` (degree 5)).
        method: ``"hermite"`` (positions and velocities in one polynomial) or
            ``"lagrange"`` (positions and velocities interpolated separately).
        margin_s: how far outside the vectors' span, in s, interpolation is still
            allowed (extrapolation; default 1 s).

    Raises:
        InputError: fewer than 2 vectors, wrong shapes, or two different vectors at one time.
    """

    def __init__(self, times, positions, velocities, *, epoch=None, n_points: int | None = None,
                 method: str = "hermite", margin_s: float = 1.0):
        utc = _as_utc_array(times)
        pos = np.asarray(positions, dtype=np.float64)
        vel = np.asarray(velocities, dtype=np.float64)
        if pos.ndim != 2 or pos.shape[1] != 3 or vel.shape != pos.shape or utc.shape != (pos.shape[0],):
            raise InputError(
                f"An orbit needs N times with (N, 3) positions and (N, 3) velocities; got {utc.shape}, "
                f"{pos.shape} and {vel.shape}."
            )
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel))):
            raise InputError("The orbit state vectors contain NaN or infinite values.")
        order = np.argsort(utc, kind="stable")
        utc, pos, vel = utc[order], pos[order], vel[order]
        keep = np.ones(len(utc), dtype=bool)
        same = utc[1:] == utc[:-1]
        if np.any(same):
            i = np.nonzero(same)[0]
            if not (np.allclose(pos[i], pos[i + 1], atol=1e-3) and np.allclose(vel[i], vel[i + 1], atol=1e-6)):
                raise InputError(
                    f"The orbit has two different state vectors at {format_utc(utc[i[0]])}.",
                    "Check the orbit's state vector list.",
                )
            keep[i + 1] = False
            utc, pos, vel = utc[keep], pos[keep], vel[keep]
        if len(utc) < 2:
            raise InputError("An orbit needs at least 2 state vectors.", "Use the product's full orbit list.")
        if method not in ("hermite", "lagrange"):
            raise InputError(f"Unknown orbit interpolation {method!r}.", "Use 'hermite' or 'lagrange'.")
        if n_points is None:
            n_points = 4 if method == "hermite" else 6
        if not 2 <= int(n_points) <= 10:
            raise InputError(f"n_points must be 2..10, got {n_points}.")
        self.method = method
        self.epoch = utc[0] if epoch is None else parse_utc(epoch)
        self.times_utc = utc
        self.t = (utc - self.epoch).astype(np.int64).astype(np.float64) * 1e-9
        self.positions = pos
        self.velocities = vel
        self.n_points = min(int(n_points), len(utc))
        self.margin_s = float(margin_s)
        self._prepare()

    # --- construction helpers -------------------------------------------------------
    @classmethod
    def from_seconds(cls, epoch, seconds: Sequence[float], positions, velocities, **kwargs) -> Orbit:
        """An orbit from float seconds relative to ``epoch`` (held to the nanosecond)."""
        epoch = parse_utc(epoch)
        ns = np.round(np.asarray(seconds, dtype=np.float64) * 1e9).astype(np.int64)
        return cls(epoch + ns.astype("timedelta64[ns]"), positions, velocities, epoch=epoch, **kwargs)

    def with_method(self, method: str, n_points: int | None = None) -> Orbit:
        """The same state vectors with another interpolation method."""
        return Orbit(self.times_utc, self.positions, self.velocities, epoch=self.epoch, n_points=n_points,
                     method=method, margin_s=self.margin_s)

    def __repr__(self) -> str:
        return (f"Orbit({len(self.t)} state vectors, {format_utc(self.times_utc[0])} .. "
                f"{format_utc(self.times_utc[-1])}, {self.method}, n_points={self.n_points})")

    # --- time ---------------------------------------------------------------------
    @property
    def span(self) -> tuple[float, float]:
        """First and last state vector times, s since :attr:`epoch`."""
        return float(self.t[0]), float(self.t[-1])

    def seconds(self, utc) -> np.ndarray | float:
        """UTC time(s) (datetime64 or ISO) as float seconds since :attr:`epoch`."""
        if isinstance(utc, (str, bytes, np.datetime64)):
            return seconds_between(utc, self.epoch)
        arr = _as_utc_array(np.atleast_1d(utc))
        return (arr - self.epoch).astype(np.int64).astype(np.float64) * 1e-9

    def utc(self, seconds) -> np.ndarray:
        """Float seconds since :attr:`epoch` as ``datetime64[ns]`` (rounded to the ns)."""
        ns = np.round(np.asarray(seconds, dtype=np.float64) * 1e9).astype(np.int64)
        return self.epoch + ns.astype("timedelta64[ns]")

    def check_times(self, t, what: str = "time") -> None:
        """Raise ValidityError where a time (s since epoch) lies outside the span plus margin."""
        t = np.asarray(t, dtype=np.float64)
        t0, t1 = self.span
        lo, hi = t0 - self.margin_s, t1 + self.margin_s
        finite = t[np.isfinite(t)]
        if finite.size == 0:
            return
        tmin, tmax = float(finite.min()), float(finite.max())
        if tmin < lo or tmax > hi:
            bad = tmin if tmin < lo else tmax
            raise ValidityError(
                f"The {what} {format_utc(self.utc(bad))} lies outside the orbit's state vectors "
                f"({format_utc(self.times_utc[0])} .. {format_utc(self.times_utc[-1])}, "
                f"margin {self.margin_s:g} s).",
                "The point is not seen by this image, or the product's orbit list is too short; "
                "check the area and the input metadata.",
            )

    # --- interpolation --------------------------------------------------------------
    def _prepare(self) -> None:
        """Polynomial coefficients of every window of n_points consecutive vectors.

        Time inside a window is normalised, tau = (t - centre) / scale with tau in
        [-1, 1], which keeps the small confluent Vandermonde systems well conditioned.
        """
        n = self.n_points
        n_windows = len(self.t) - n + 1
        self._centre = np.empty(n_windows)
        self._scale = np.empty(n_windows)
        deg = 2 * n if self.method == "hermite" else n
        self._coef = np.empty((n_windows, deg, 3))
        self._vcoef = np.empty((n_windows, n, 3)) if self.method == "lagrange" else None
        k = np.arange(deg)
        for w in range(n_windows):
            tw = self.t[w:w + n]
            c = 0.5 * (tw[0] + tw[-1])
            s = max(0.5 * (tw[-1] - tw[0]), 1e-9)
            tau = (tw - c) / s
            self._centre[w] = c
            self._scale[w] = s
            if self.method == "hermite":
                m = np.zeros((deg, deg))
                m[:n] = tau[:, None] ** k
                m[n:, 1:] = k[1:] * tau[:, None] ** (k[1:] - 1)
                rhs = np.concatenate([self.positions[w:w + n], self.velocities[w:w + n] * s])
                self._coef[w] = np.linalg.solve(m, rhs)
            else:
                m = tau[:, None] ** k
                self._coef[w] = np.linalg.solve(m, self.positions[w:w + n])
                self._vcoef[w] = np.linalg.solve(m, self.velocities[w:w + n])

    def _window(self, t: np.ndarray) -> np.ndarray:
        n = self.n_points
        k = np.searchsorted(self.t, t, side="right")
        return np.clip(k - n // 2, 0, len(self.t) - n)

    @staticmethod
    def _horner(coef: np.ndarray, tau: np.ndarray, derivatives: int):
        """Value and first ``derivatives`` derivatives (w.r.t. tau) of one window's polynomial.

        coef: ``(deg, 3)``; tau: ``(M,)``; returns three ``(3, M)`` arrays (in-place Horner).
        """
        deg = coef.shape[0]
        m = tau.shape[0]
        p = np.empty((3, m))
        p[:] = coef[deg - 1][:, None]
        dp = np.zeros((3, m)) if derivatives >= 1 else None
        ddp = np.zeros((3, m)) if derivatives >= 2 else None
        for j in range(deg - 2, -1, -1):
            if ddp is not None:
                ddp *= tau
                ddp += dp
                ddp += dp
            if dp is not None:
                dp *= tau
                dp += p
            p *= tau
            p += coef[j][:, None]
        return p, dp, ddp

    def interpolate(self, t, check: bool = True):
        """Position, velocity and acceleration at times ``t`` (s since :attr:`epoch`).

        Args:
            t: array of any shape ``S``.
            check: raise ValidityError for times outside the span plus margin.

        Returns:
            ``(position, velocity, acceleration)``: arrays of shape ``S + (3,)``,
            in m, m/s and m/s^2 (ECEF).  With ``method="lagrange"`` the velocity is
            the interpolated annotated velocity (not the position's derivative).
        """
        t = np.asarray(t, dtype=np.float64)
        if check:
            self.check_times(t)
        shape = t.shape
        tf = t.reshape(-1)
        w = self._window(np.where(np.isfinite(tf), tf, self.t[0]))
        pos = np.empty((3, tf.size))
        vel = np.empty((3, tf.size))
        acc = np.empty((3, tf.size))
        if tf.size:
            for k in range(int(w.min()), int(w.max()) + 1):
                m = w == k
                if tf.size > 1 and not m.any():
                    continue
                sel = slice(None) if m.all() else m
                s = self._scale[k]
                tau = (tf[sel] - self._centre[k]) / s
                if self.method == "hermite":
                    p, dp, ddp = self._horner(self._coef[k], tau, 2)
                    pos[:, sel], vel[:, sel], acc[:, sel] = p, dp / s, ddp / (s * s)
                else:
                    p, _, _ = self._horner(self._coef[k], tau, 0)
                    v, dv, _ = self._horner(self._vcoef[k], tau, 1)
                    pos[:, sel], vel[:, sel], acc[:, sel] = p, v, dv / s
        pos, vel, acc = pos.T, vel.T, acc.T
        return pos.reshape(shape + (3,)), vel.reshape(shape + (3,)), acc.reshape(shape + (3,))

    def position(self, t, check: bool = True) -> np.ndarray:
        """ECEF position (m) at times ``t`` (s since epoch); shape ``t.shape + (3,)``."""
        return self.interpolate(t, check)[0]

    def velocity(self, t, check: bool = True) -> np.ndarray:
        """ECEF velocity (m/s) at times ``t`` (s since epoch); shape ``t.shape + (3,)``."""
        return self.interpolate(t, check)[1]

    def subset(self, keep) -> Orbit:
        """A new orbit from the state vectors selected by ``keep`` (index or mask), same epoch."""
        return Orbit(self.times_utc[keep], self.positions[keep], self.velocities[keep], epoch=self.epoch,
                     n_points=self.n_points, method=self.method, margin_s=self.margin_s)

    def state_vectors(self) -> list[tuple[str, list[float], list[float]]]:
        """The state vectors as ``(ISO UTC, [x, y, z], [vx, vy, vz])`` tuples."""
        return [(format_utc(u), p.tolist(), v.tolist())
                for u, p, v in zip(self.times_utc, self.positions, self.velocities)]
