"""The rigorous range-Doppler SAR sensor model.

A target ``T`` (ECEF) is imaged at the azimuth time ``t`` where the Doppler
equation holds and at the slant range ``R = |T - P(t)|``::

    f_dc(tau) = 2 / (lambda R) * V(t) . (T - P(t))        (zero Doppler: f_dc = 0)
    R = c tau / 2                                          (tau: two-way range time)

(``P``, ``V``: satellite position and velocity from the :class:`~.orbit.Orbit`;
paper eqs. for the range sphere and the Doppler cone.)  Image coordinates
follow from the product's sampling:

* azimuth: the image (line) time of a target is ``t_line = t - (tau - tau_ref) / 2``
  when the product carries a bistatic residual (Sentinel-1, see
  :mod:`.sentinel1`; ``tau_ref = bistatic_reference_time``), else ``t_line = t``;
  ``row = (t_line - t_first_line) / line_interval + 0.5``;
* range, slant products: ``col = (tau - tau_first_pixel) * range_sampling_rate + 0.5``;
* range, ground products: ``col = ground_range(R) / ground_range_spacing + 0.5``,
  through the product's slant/ground range polynomial nearest in azimuth time.

``+ 0.5`` is GDAL's corner-based convention: the centre of the pixel with
0-based index ``i`` is at ``i + 0.5``.  Ground coordinates are WGS84 lon, lat in
degrees and ellipsoidal height h in metres.

Both solves are vectorised Newton iterations over numpy arrays of any
(broadcastable) shape:

* :meth:`SarGeometry.geo2rdr`: 1-D Newton on the Doppler equation in time;
* :meth:`SarGeometry.rdr2geo`: a closed-form start on a sphere through the
  target height, then 2-D Newton in (east, north) on the exact WGS84 ellipsoid
  raised by h (range sphere and Doppler cone satisfied to < 1e-8 m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConvergenceError, InputError, ValidityError
from ..geodesy import SPEED_OF_LIGHT, WGS84_E2, ecef_to_geodetic, enu_basis, geodetic_to_ecef
from ..sensor import EARTH_HEIGHTS, Failure, check_on_failure, on_earth, screen_pixels, settle_failures
from .orbit import Orbit, format_utc, parse_utc

__all__ = ["DopplerCentroid", "GroundRangeConversion", "SarGeometry"]

_GEO2RDR_TOL_S = 1e-11     # Newton step below which the azimuth time is converged, s
_RDR2GEO_TOL_M = 1e-8      # Newton step below which the ground point is converged, m
_MAX_ITER = 40


def _polyval(coefficients: Sequence[float], x):
    """sum_i c_i x**i (Horner)."""
    result = np.zeros_like(x, dtype=np.float64)
    for c in reversed(coefficients):
        result = result * x + c
    return result


def _polyder_val(coefficients: Sequence[float], x):
    """d/dx sum_i c_i x**i."""
    result = np.zeros_like(x, dtype=np.float64)
    n = len(coefficients)
    for i in range(n - 1, 0, -1):
        result = result * x + i * coefficients[i]
    return result


@dataclass(frozen=True)
class GroundRangeConversion:
    """One slant-range / ground-range polynomial, valid around ``azimuth_time``.

    ``direction="ground_to_slant"``: slant range (m) = sum_i c_i (gr - origin)^i
    with gr the ground range in m (Sentinel-1 ``grsrCoefficients``, origin ``gr0``).

    ``direction="slant_to_ground"``: ground range (m) = sum_i c_i (R - origin)^i
    with R the slant range in m (Sentinel-1 ``srgrCoefficients`` / ``sr0``; the
    TerraSAR-X ``slantToGroundRangeProjection`` after its range-time variable is
    converted to metres).

    The other direction is computed by Newton iteration on the same polynomial,
    so the two directions are exact inverses of each other.
    """

    azimuth_time: np.datetime64
    direction: str
    origin: float
    coefficients: tuple[float, ...]

    def __post_init__(self):
        object.__setattr__(self, "azimuth_time", parse_utc(self.azimuth_time))
        object.__setattr__(self, "coefficients", tuple(float(c) for c in self.coefficients))
        object.__setattr__(self, "origin", float(self.origin))
        if self.direction not in ("ground_to_slant", "slant_to_ground"):
            raise InputError(f"Unknown ground range conversion direction {self.direction!r}.",
                             "Use 'ground_to_slant' or 'slant_to_ground'.")
        if len(self.coefficients) < 2 or self.coefficients[1] == 0.0:
            raise InputError("A ground range polynomial needs at least a non-zero linear coefficient.")

    def _forward(self, x):
        return _polyval(self.coefficients, x - self.origin)

    def _inverse(self, y):
        """x such that forward(x) = y, by Newton from the linear solution."""
        c = self.coefficients
        x = self.origin + (y - c[0]) / c[1]
        for _ in range(_MAX_ITER):
            f = self._forward(x) - y
            step = f / _polyder_val(c, x - self.origin)
            x = x - step
            if not np.any(np.abs(step) > 1e-9):  # m; a few float64 ulps of 1e5..1e6 m
                break
        return x

    def slant_range(self, ground_range):
        """Slant range (m) of a ground range (m)."""
        g = np.asarray(ground_range, dtype=np.float64)
        return self._forward(g) if self.direction == "ground_to_slant" else self._inverse(g)

    def ground_range(self, slant_range):
        """Ground range (m) of a slant range (m)."""
        r = np.asarray(slant_range, dtype=np.float64)
        return self._inverse(r) if self.direction == "ground_to_slant" else self._forward(r)


@dataclass(frozen=True)
class DopplerCentroid:
    """Doppler centroid (Hz) as a polynomial of two-way slant range time, valid around ``azimuth_time``.

    f_dc = sum_i c_i (tau - t0)^i, tau and t0 in s.
    """

    azimuth_time: np.datetime64
    t0: float
    coefficients: tuple[float, ...]

    def __post_init__(self):
        object.__setattr__(self, "azimuth_time", parse_utc(self.azimuth_time))
        object.__setattr__(self, "coefficients", tuple(float(c) for c in self.coefficients))
        object.__setattr__(self, "t0", float(self.t0))

    def __call__(self, tau):
        return _polyval(self.coefficients, np.asarray(tau, dtype=np.float64) - self.t0)


def _nearest(times: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Index of the nearest of the sorted ``times`` for each of ``t``."""
    if len(times) == 1:
        return np.zeros(np.shape(t), dtype=np.intp)
    k = np.clip(np.searchsorted(times, t), 1, len(times) - 1)
    left = times[k - 1]
    right = times[k]
    return np.where(np.abs(t - left) <= np.abs(right - t), k - 1, k)


@dataclass(frozen=True, eq=False)
class SarGeometry:
    """Rigorous range-Doppler geometry of one SAR image.

    Attributes:
        orbit: the satellite orbit (ECEF).
        first_line_time: UTC (datetime64[ns]) of the first line (row index 0).
        line_interval: time between lines, s.
        near_range_time: two-way slant range time of the first pixel (column index 0), s.
        range_sampling_rate: range sampling rate, Hz (slant products; column spacing = 1/rate in
            two-way time, i.e. c / (2 rate) metres of slant range).
        n_lines: number of lines (rows).
        n_samples: number of samples (columns).
        wavelength: radar wavelength, m.
        look_side: ``"right"`` or ``"left"``.
        kind: ``"slant"`` (slant range columns) or ``"ground"`` (ground range columns).
        ground_range_spacing: ground range pixel spacing, m (ground products).
        ground_range_conversions: slant/ground range polynomials (ground products); the one
            nearest in azimuth (line) time applies.
        doppler_centroids: Doppler centroid polynomials of the image geometry (empty: zero
            Doppler); interpolated linearly in azimuth time between estimates.
        bistatic_reference_time: ``tau_ref`` (s) of a bistatic residual: the image time of a
            target is its Doppler time minus ``(tau - tau_ref) / 2`` (None: no residual).
        name: a short label (file or product name).
        info: free metadata (mission, polarisation, product type, ...); not used in computations.
    """

    orbit: Orbit
    first_line_time: np.datetime64
    line_interval: float
    near_range_time: float
    range_sampling_rate: float
    n_lines: int
    n_samples: int
    wavelength: float
    look_side: str = "right"
    kind: str = "slant"
    ground_range_spacing: float | None = None
    ground_range_conversions: tuple[GroundRangeConversion, ...] = ()
    doppler_centroids: tuple[DopplerCentroid, ...] = ()
    bistatic_reference_time: float | None = None
    name: str = ""
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "first_line_time", parse_utc(self.first_line_time))
        for key in ("line_interval", "near_range_time", "range_sampling_rate", "wavelength"):
            set_(self, key, float(getattr(self, key)))
        set_(self, "n_lines", int(self.n_lines))
        set_(self, "n_samples", int(self.n_samples))
        set_(self, "look_side", str(self.look_side).lower())
        set_(self, "kind", str(self.kind).lower())
        if not isinstance(self.orbit, Orbit):
            raise InputError(f"A SAR geometry needs an Orbit, not {type(self.orbit).__name__}.")
        problems = []
        if not self.line_interval > 0:
            problems.append(f"line interval {self.line_interval} s")
        if not self.range_sampling_rate > 0:
            problems.append(f"range sampling rate {self.range_sampling_rate} Hz")
        if not self.near_range_time > 0:
            problems.append(f"near range time {self.near_range_time} s")
        if not self.wavelength > 0:
            problems.append(f"wavelength {self.wavelength} m")
        if self.n_lines < 1 or self.n_samples < 1:
            problems.append(f"image size {self.n_samples} x {self.n_lines}")
        if self.look_side not in ("right", "left"):
            problems.append(f"look side {self.look_side!r} (right or left)")
        if self.kind not in ("slant", "ground"):
            problems.append(f"product kind {self.kind!r} (slant or ground)")
        if self.kind == "ground":
            if not (self.ground_range_spacing and self.ground_range_spacing > 0):
                problems.append("ground range spacing (needed by a ground range product)")
            if not self.ground_range_conversions:
                problems.append("ground range polynomials (needed by a ground range product)")
        if problems:
            raise InputError("Invalid SAR geometry: " + "; ".join(problems) + ".",
                             "Check the product's metadata.")
        convs = tuple(sorted(self.ground_range_conversions, key=lambda c: c.azimuth_time))
        dcs = tuple(sorted(self.doppler_centroids, key=lambda d: d.azimuth_time))
        set_(self, "ground_range_conversions", convs)
        set_(self, "doppler_centroids", dcs)
        if self.ground_range_spacing is not None:
            set_(self, "ground_range_spacing", float(self.ground_range_spacing))
        if self.bistatic_reference_time is not None:
            set_(self, "bistatic_reference_time", float(self.bistatic_reference_time))
        set_(self, "info", dict(self.info or {}))
        set_(self, "_t0", float(self.orbit.seconds(self.first_line_time)))
        lo, hi = self.orbit.span
        t_last = self._t0 + (self.n_lines - 1) * self.line_interval
        if self._t0 < lo - self.orbit.margin_s or t_last > hi + self.orbit.margin_s:
            raise InputError(
                f"The orbit ({format_utc(self.orbit.times_utc[0])} .. {format_utc(self.orbit.times_utc[-1])}) "
                f"does not cover the image lines ({format_utc(self.first_line_time)} .. "
                f"{format_utc(self.orbit.utc(t_last))}).",
                "Use an orbit (state vector list) that spans the whole acquisition.")
        set_(self, "_conv_t", np.array([self.orbit.seconds(c.azimuth_time) for c in convs], dtype=np.float64))
        set_(self, "_dc_t", np.array([self.orbit.seconds(d.azimuth_time) for d in dcs], dtype=np.float64))

    # --- basic properties ------------------------------------------------------------
    @property
    def image_size(self) -> tuple[int, int]:
        """``(n_samples, n_lines)``: image width and height in pixels."""
        return self.n_samples, self.n_lines

    @property
    def first_line_seconds(self) -> float:
        """First line time in s since the orbit epoch."""
        return self._t0

    @property
    def slant_range_spacing(self) -> float:
        """Slant range sample spacing, m (c / (2 range_sampling_rate))."""
        return SPEED_OF_LIGHT / (2.0 * self.range_sampling_rate)

    @property
    def near_slant_range(self) -> float:
        """Slant range of the first pixel, m."""
        return 0.5 * SPEED_OF_LIGHT * self.near_range_time

    @property
    def is_zero_doppler(self) -> bool:
        return not self.doppler_centroids

    def describe(self) -> str:
        """One line for logs and reports: source, kind, size, look side, first line, orbit."""
        info = self.info or {}
        source = " ".join(str(info[k]) for k in ("format", "mission", "mode", "product_type", "product_variant",
                                                 "polarisation") if info.get(k))
        label = f"{source} ({self.name})" if source and self.name else (source or self.name or "SAR geometry")
        doppler = "zero Doppler" if self.is_zero_doppler else f"{len(self.doppler_centroids)} Doppler estimate(s)"
        return (f"{label}: {self.kind} range, {self.n_samples} x {self.n_lines} px, {self.look_side}-looking, "
                f"{doppler}, first line {format_utc(self.first_line_time)}, line interval {self.line_interval:.6g} s, "
                f"{len(self.orbit.t)} state vectors ({self.orbit.method})")

    def __repr__(self) -> str:
        return (f"SarGeometry({self.name or 'unnamed'}: {self.kind} range, {self.n_samples} x {self.n_lines} px, "
                f"{self.look_side}-looking, first line {format_utc(self.first_line_time)})")

    # --- image <-> radar coordinates -----------------------------------------------
    def row_to_line_time(self, row):
        """Image (line) time, s since the orbit epoch, of row coordinates (GDAL convention)."""
        return self._t0 + (np.asarray(row, dtype=np.float64) - 0.5) * self.line_interval

    def line_time_to_row(self, t_line):
        """Row coordinate (GDAL convention) of an image (line) time, s since the orbit epoch."""
        return (np.asarray(t_line, dtype=np.float64) - self._t0) / self.line_interval + 0.5

    def _conversion_index(self, t_line) -> np.ndarray:
        return _nearest(self._conv_t, np.asarray(t_line, dtype=np.float64))

    def _apply_conversion(self, values, t_line, to_slant: bool):
        """Ground <-> slant range with the polynomial nearest in time, vectorised over sets."""
        values, t_line = np.broadcast_arrays(np.asarray(values, dtype=np.float64),
                                             np.asarray(t_line, dtype=np.float64))
        idx = self._conversion_index(t_line)
        out = np.empty(values.shape)
        for k in np.unique(idx):
            m = idx == k
            conv = self.ground_range_conversions[k]
            out[m] = conv.slant_range(values[m]) if to_slant else conv.ground_range(values[m])
        return out

    def col_to_slant_range(self, col, t_line):
        """Slant range (m) of column coordinates (GDAL convention) at image times ``t_line``."""
        col = np.asarray(col, dtype=np.float64)
        if self.kind == "slant":
            tau = self.near_range_time + (col - 0.5) / self.range_sampling_rate
            return 0.5 * SPEED_OF_LIGHT * np.broadcast_to(tau, np.broadcast_shapes(col.shape, np.shape(t_line)))
        return self._apply_conversion((col - 0.5) * self.ground_range_spacing, t_line, to_slant=True)

    def slant_range_to_col(self, slant_range, t_line):
        """Column coordinate (GDAL convention) of a slant range (m) at image times ``t_line``."""
        r = np.asarray(slant_range, dtype=np.float64)
        if self.kind == "slant":
            tau = 2.0 * r / SPEED_OF_LIGHT
            col = (tau - self.near_range_time) * self.range_sampling_rate + 0.5
            return np.broadcast_to(col, np.broadcast_shapes(r.shape, np.shape(t_line)))
        return self._apply_conversion(r, t_line, to_slant=False) / self.ground_range_spacing + 0.5

    def _bistatic_shift(self, slant_range):
        """Doppler time minus image (line) time, s."""
        if self.bistatic_reference_time is None:
            return 0.0
        return 0.5 * (2.0 * np.asarray(slant_range, dtype=np.float64) / SPEED_OF_LIGHT
                      - self.bistatic_reference_time)

    def radar_to_image(self, azimuth_time, slant_range):
        """``(col, row)`` of radar coordinates (Doppler time s since the orbit epoch, slant range m)."""
        t_line = np.asarray(azimuth_time, dtype=np.float64) - self._bistatic_shift(slant_range)
        return self.slant_range_to_col(slant_range, t_line), self.line_time_to_row(t_line)

    def image_to_radar(self, col, row):
        """Radar coordinates ``(azimuth_time, slant_range)`` of image coordinates (GDAL convention)."""
        col, row = np.broadcast_arrays(np.asarray(col, dtype=np.float64), np.asarray(row, dtype=np.float64))
        t_line = self.row_to_line_time(row)
        r = self.col_to_slant_range(col, t_line)
        return t_line + self._bistatic_shift(r), r

    # --- Doppler ------------------------------------------------------------------------
    def doppler_centroid(self, azimuth_time, slant_range):
        """Doppler centroid (Hz) of the geometry at (azimuth time s, slant range m); 0 for zero Doppler.

        Between two estimates the polynomials' values are interpolated linearly in
        azimuth time (constant beyond the first and last), so that the Doppler
        equation stays continuous in time and its solution unique.
        """
        if not self.doppler_centroids:
            return np.zeros(np.broadcast_shapes(np.shape(azimuth_time), np.shape(slant_range)))
        t, r = np.broadcast_arrays(np.asarray(azimuth_time, dtype=np.float64),
                                   np.asarray(slant_range, dtype=np.float64))
        tau = 2.0 * r / SPEED_OF_LIGHT
        times = self._dc_t
        if len(times) == 1:
            return self.doppler_centroids[0](tau)
        k = np.clip(np.searchsorted(times, t) - 1, 0, len(times) - 2)
        w = np.clip((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0)
        out = np.zeros(t.shape)
        for j in np.unique(k):
            m = k == j
            out[m] = ((1.0 - w[m]) * self.doppler_centroids[j](tau[m])
                      + w[m] * self.doppler_centroids[j + 1](tau[m]))
        return out

    # --- the two solves ------------------------------------------------------------------
    def geo2rdr(self, lon, lat, h):
        """Radar coordinates of ground points: Newton solve of the Doppler equation.

        Args:
            lon, lat: degrees (WGS84); h: ellipsoidal height, m; broadcastable arrays.

        Returns:
            ``(azimuth_time, slant_range)``: the Doppler (zero-Doppler, or Doppler centroid)
            time in s since ``orbit.epoch`` and the slant range in m; arrays of the
            broadcast shape (NaN where an input is NaN).

        Raises:
            ValidityError: a point reaches its Doppler condition only outside the orbit's span.
            ConvergenceError: the iteration did not converge (should not happen for Earth points).
        """
        x, y, z = geodetic_to_ecef(lon, lat, h)
        target = np.stack([x, y, z], axis=-1)
        shape = x.shape
        target = target.reshape(-1, 3)
        finite = np.all(np.isfinite(target), axis=-1)
        tgt = target[finite]
        t = np.full(len(tgt), self._t0 + 0.5 * self.n_lines * self.line_interval)
        orbit = self.orbit
        lo = orbit.span[0] - orbit.margin_s
        hi = orbit.span[1] + orbit.margin_s
        half_lambda = 0.5 * self.wavelength
        converged = False
        for _ in range(_MAX_ITER):
            p, v, a = orbit.interpolate(t, check=False)
            d = tgt - p
            r = np.sqrt(np.einsum("ij,ij->i", d, d))
            vd = np.einsum("ij,ij->i", v, d)
            f = vd
            fp = np.einsum("ij,ij->i", a, d) - np.einsum("ij,ij->i", v, v)
            if self.doppler_centroids:
                fdc = self.doppler_centroid(t, r)
                f = vd - half_lambda * fdc * r
                fp = fp + half_lambda * fdc * vd / r
            step = f / fp
            t_new = np.clip(t - step, lo - 1.0, hi + 1.0)
            # points pushed against the clip bound are outside the orbit: stop iterating them
            active = (np.abs(step) > _GEO2RDR_TOL_S) & (t_new > lo - 1.0) & (t_new < hi + 1.0)
            t = t_new
            if not np.any(active):
                converged = True
                break
        if not converged:
            bad = int(np.sum(active))
            raise ConvergenceError(f"The Doppler equation did not converge for {bad} of {len(tgt)} points.",
                                   "Check that the points are on Earth and seen by this image.")
        outside = (t < lo) | (t > hi)
        if np.any(outside):
            i = int(np.nonzero(outside)[0][0])
            lon_b, lat_b, h_b = ecef_to_geodetic(*tgt[i])
            raise ValidityError(
                f"{int(outside.sum())} of {len(tgt)} points never reach zero Doppler within the orbit's span "
                f"({format_utc(orbit.times_utc[0])} .. {format_utc(orbit.times_utc[-1])}); the first is at "
                f"lon {float(lon_b):.5f}, lat {float(lat_b):.5f}, h {float(h_b):.1f} m.",
                "The points lie far before or after the image along the track; use points inside its footprint.",
            )
        # r is the range at the last iterate; the final step (< 1e-11 s) changes it by far less than 1 um
        t_out = np.full(len(target), np.nan)
        r_out = np.full(len(target), np.nan)
        t_out[finite] = t
        r_out[finite] = r
        return t_out.reshape(shape), r_out.reshape(shape)

    def rdr2geo(self, azimuth_time, slant_range, h):
        """Ground points of radar coordinates on the WGS84 ellipsoid raised by ``h``.

        Args:
            azimuth_time: Doppler time, s since ``orbit.epoch``; slant_range: m;
            h: ellipsoidal height, m; broadcastable arrays.

        Returns:
            ``(lon, lat)`` in degrees, of the broadcast shape (NaN where an input is NaN); the
            point lies on the geometry's look side, satisfies the range and Doppler equations to
            < 1e-8 m and has geodetic height ``h`` exactly (to round-off).

        Raises:
            ValidityError: times outside the orbit, or a range that does not reach the
                surface at that height (shorter than the satellite's altitude above it,
                or beyond the horizon).
            ConvergenceError: the iteration did not converge.
        """
        t, r, hh = np.broadcast_arrays(np.asarray(azimuth_time, dtype=np.float64),
                                       np.asarray(slant_range, dtype=np.float64),
                                       np.asarray(h, dtype=np.float64))
        shape = t.shape
        t, r, hh = t.reshape(-1), r.reshape(-1), hh.reshape(-1)
        finite = np.isfinite(t) & np.isfinite(r) & np.isfinite(hh)
        self.orbit.check_times(t[finite], "azimuth time")
        lon, lat, unreached, unconverged = self._rdr2geo(t, r, hh, finite)
        if unreached.any():
            raise ValidityError(
                f"{int(unreached.sum())} of {int(finite.sum())} slant ranges do not reach the Earth's surface at the "
                "given heights (shorter than the satellite's altitude, or beyond the horizon).",
                "Check the image coordinates and heights.",
            )
        if unconverged.any():
            raise ConvergenceError(f"Localisation on the ellipsoid did not converge for {int(unconverged.sum())} "
                                   f"of {int(finite.sum())} points.", "Check the heights and the image coordinates.")
        return lon.reshape(shape), lat.reshape(shape)

    def _rdr2geo(self, t, r, hh, todo):
        """rdr2geo of flat arrays at the points ``todo``; returns lon, lat (NaN elsewhere) and the masks of the
        points whose range does not reach the surface and of those where the iteration did not converge."""
        lon_out = np.full(t.shape, np.nan)
        lat_out = np.full(t.shape, np.nan)
        unreached = np.zeros(t.shape, bool)
        unconverged = np.zeros(t.shape, bool)
        idx = np.nonzero(todo)[0]
        if idx.size == 0:
            return lon_out, lat_out, unreached, unconverged
        t, r, hh = t[idx], r[idx], hh[idx]
        p, v, _ = self.orbit.interpolate(t, check=False)
        fdc = self.doppler_centroid(t, r)
        # Doppler equation: v.(T-P) = (lambda/2) fdc R
        vd_target = 0.5 * self.wavelength * fdc * r
        lon, lat = self._sphere_start(p, v, r, hh, vd_target)
        reach = np.isfinite(lon)
        unreached[idx[~reach]] = True
        if not reach.any():
            return lon_out, lat_out, unreached, unconverged
        idx, t, r, hh, p, v, vd_target = idx[reach], t[reach], r[reach], hh[reach], p[reach], v[reach], \
            vd_target[reach]
        lon, lat = lon[reach], lat[reach]
        side = 1.0 if self.look_side == "right" else -1.0
        for _ in range(_MAX_ITER):
            x, y, z = geodetic_to_ecef(lon, lat, hh)
            d = np.stack([x, y, z], axis=-1) - p
            rr = np.sqrt(np.einsum("ij,ij->i", d, d))
            f1 = rr - r
            f2 = np.einsum("ij,ij->i", v, d) - vd_target
            east, north, _up = enu_basis(lon, lat)
            u = d / rr[:, None]
            # Jacobian with respect to metric steps (de, dn) on the raised ellipsoid
            j11 = np.einsum("ij,ij->i", u, east)
            j12 = np.einsum("ij,ij->i", u, north)
            j21 = np.einsum("ij,ij->i", v, east)
            j22 = np.einsum("ij,ij->i", v, north)
            det = j11 * j22 - j12 * j21
            de = (f1 * j22 - f2 * j12) / det
            dn = (j11 * f2 - j21 * f1) / det
            sl = np.sin(np.radians(lat))
            w = np.sqrt(1.0 - WGS84_E2 * sl * sl)
            n_rad = 6378137.0 / w
            m_rad = 6378137.0 * (1.0 - WGS84_E2) / w**3
            lat = lat - np.degrees(dn / (m_rad + hh))
            lon = lon - np.degrees(de / ((n_rad + hh) * np.cos(np.radians(lat))))
            step = np.hypot(de, dn)
            if not np.any(step > _RDR2GEO_TOL_M):
                break
        unconverged[idx[~(step <= _RDR2GEO_TOL_M)]] = True
        # the solution must be on the look side (it is, from the start; checked for safety)
        x, y, z = geodetic_to_ecef(lon, lat, hh)
        d = np.stack([x, y, z], axis=-1) - p
        if np.any(side * np.einsum("ij,ij->i", np.cross(v, p), d) <= 0):
            raise ConvergenceError("Localisation converged to the wrong side of the track.",
                                   "Check the look direction in the metadata.")
        lon_out[idx] = (lon + 180.0) % 360.0 - 180.0
        lat_out[idx] = lat
        return lon_out, lat_out, unreached, unconverged

    def _sphere_start(self, p, v, r, h, vd_target):
        """Start of rdr2geo: intersection with a sphere through the target height.

        The sphere's radius is the ellipsoid's radius along the current guess's
        direction plus h (refined twice from the sub-satellite direction); the
        start is within metres of the solution, which Newton then makes exact.
        """
        speed = np.linalg.norm(v, axis=-1)
        xh = v / speed[:, None]
        yh = np.cross(v, p)
        yh /= np.linalg.norm(yh, axis=-1)[:, None]
        zh = np.cross(xh, yh)
        px = np.einsum("ij,ij->i", p, xh)
        pz = np.einsum("ij,ij->i", p, zh)
        p2 = np.einsum("ij,ij->i", p, p)
        a_comp = vd_target / speed
        side = 1.0 if self.look_side == "right" else -1.0
        a2 = 6378137.0**2
        b2_ell = a2 * (1.0 - WGS84_E2)
        direction = p / np.sqrt(p2)[:, None]
        for _ in range(3):
            rxy2 = direction[:, 0] ** 2 + direction[:, 1] ** 2
            rho = 1.0 / np.sqrt(rxy2 / a2 + direction[:, 2] ** 2 / b2_ell) + h
            c_comp = (0.5 * (rho * rho - p2 - r * r) - a_comp * px) / pz
            b2 = r * r - a_comp * a_comp - c_comp * c_comp
            b2 = np.where(b2 < 0, np.nan, b2)  # the range does not reach the surface: NaN (the caller says so)
            tgt = p + a_comp[:, None] * xh + (side * np.sqrt(b2))[:, None] * yh + c_comp[:, None] * zh
            direction = tgt / np.linalg.norm(tgt, axis=-1)[:, None]
        lon, lat, _ = ecef_to_geodetic(tgt[:, 0], tgt[:, 1], tgt[:, 2])
        return lon, lat

    # --- the sensor model verbs ----------------------------------------------------------
    def project(self, lon, lat, h):
        """Image coordinates of ground points.

        Args:
            lon, lat: degrees (WGS84); h: ellipsoidal height, m; broadcastable arrays.

        Returns:
            ``(col, row)`` in GDAL's pixel convention (pixel centres at i + 0.5), float64
            arrays of the broadcast shape.  Points outside the image get coordinates
            outside ``[0, n_samples] x [0, n_lines]``; no error.
        """
        t, r = self.geo2rdr(lon, lat, h)
        return self.radar_to_image(t, r)

    def localise_on_dem(self, col, row, dem, tol_m: float = 1e-3, max_iter: int = 60, on_failure: str = "raise"):
        """Intersect the lines of sight of (col, row) with a DEM; returns lon, lat, h
        (:func:`core.sensor.localise_on_dem`)."""
        from ..sensor import localise_on_dem

        return localise_on_dem(self, col, row, dem, tol_m=tol_m, max_iter=max_iter, on_failure=on_failure)

    def localise(self, col, row, h, on_failure: str = "raise"):
        """Ground points ``(lon, lat)`` (degrees) of image coordinates at ellipsoidal heights ``h`` (m).

        Args:
            on_failure: ``"raise"``: a typed error naming the first point without an answer (a pixel or
                height that is not a number, a pixel outside the image by more than
                ``core.sensor.IMAGE_MARGIN``, a height outside :attr:`height_range`, a line outside the
                orbit, a range that does not reach the surface); ``"nan"``: NaN at those points.
        """
        check_on_failure(on_failure)
        col, row, h = np.broadcast_arrays(np.asarray(col, dtype=np.float64), np.asarray(row, dtype=np.float64),
                                          np.asarray(h, dtype=np.float64))
        shape = col.shape
        codes = screen_pixels(self, col, row, h)
        c, r, hh = col.ravel(), row.ravel(), h.ravel()
        t, rng = self.image_to_radar(c, r)
        lo, hi = self.orbit.span[0] - self.orbit.margin_s, self.orbit.span[1] + self.orbit.margin_s
        with np.errstate(invalid="ignore"):
            codes[(codes == Failure.OK) & ~((t >= lo) & (t <= hi))] = Failure.OUTSIDE_IMAGE
        lon, lat, unreached, unconverged = self._rdr2geo(t, rng, hh, codes == Failure.OK)
        codes[unreached] = Failure.OUTSIDE_GROUND
        codes[unconverged] = Failure.NO_CONVERGENCE
        lon, lat = settle_failures(self, codes, c, r, hh, lon, lat, on_failure)
        return lon.reshape(shape), lat.reshape(shape)

    # --- validity (core.sensor.SensorModel) ----------------------------------------
    @property
    def height_range(self) -> tuple[float, float]:
        """Heights (m) the rigorous model is used at: anywhere on Earth (``core.sensor.EARTH_HEIGHTS``)."""
        return EARTH_HEIGHTS

    def ground_valid(self, lon, lat, h) -> np.ndarray:
        """True where the height is an Earth height (:func:`core.sensor.on_earth`)."""
        return on_earth(lon, lat, h)

    # --- helpers -----------------------------------------------------------------------
    def footprint(self, h=0.0):
        """lon, lat (degrees) of the image's four outer corners at height ``h``.

        Corners in the order (0, 0), (n_samples, 0), (n_samples, n_lines), (0, n_lines)
        of (col, row): first line near range, first line far range, last line far range,
        last line near range.
        """
        w, hgt = self.image_size
        return self.localise(np.array([0.0, w, w, 0.0]), np.array([0.0, 0.0, hgt, hgt]), h)

    def incidence_angle(self, lon, lat, h):
        """Incidence angle (degrees) at ground points: between the ellipsoid normal and the line of sight."""
        t, _ = self.geo2rdr(lon, lat, h)
        p, _, _ = self.orbit.interpolate(t, check=False)
        x, y, z = geodetic_to_ecef(lon, lat, h)
        los = p - np.stack([x, y, z], axis=-1)
        los /= np.linalg.norm(los, axis=-1)[..., None]
        _, _, up = enu_basis(lon, lat)
        return np.degrees(np.arccos(np.clip(np.einsum("...i,...i->...", los, up), -1.0, 1.0)))

    def mean_incidence_deg(self, h=0.0) -> float:
        """Incidence angle (degrees) at the image centre at height ``h``."""
        w, hgt = self.image_size
        lon, lat = self.localise(0.5 * w, 0.5 * hgt, h)
        return float(self.incidence_angle(lon, lat, h))

    def centre(self, h=0.0) -> tuple[float, float]:
        """lon, lat (degrees) of the image centre at height ``h``."""
        w, hgt = self.image_size
        lon, lat = self.localise(0.5 * w, 0.5 * hgt, h)
        return float(lon), float(lat)

    def heading_deg(self) -> float:
        """Azimuth of the ground track at the image centre, degrees clockwise from north."""
        t = self._t0 + 0.5 * self.n_lines * self.line_interval
        p, v, _ = self.orbit.interpolate(t)
        lon, lat, _ = ecef_to_geodetic(*p)
        east, north, _ = enu_basis(lon, lat)
        return float(math.degrees(math.atan2(float(v @ east), float(v @ north))) % 360.0)

    # --- discontinuities of the model ---------------------------------------------
    def discontinuities(self, window=None) -> list[dict[str, float]]:
        """Where the model jumps inside ``window`` (col_off, row_off, width, height; default all).

        Ground-range products switch from one slant/ground-range polynomial set to the
        next half-way between their azimuth times (the set nearest in time is used, see
        below); the sets differ, so the column of a given slant range jumps there (up to
        19.3 px between consecutive sets of the IW GRD in ../shared/data).

        Which set applies at a given time is not stated by anything this module could
        consult: neither the annotation nor the product specification we had.  The
        evidence is the annotation's geolocation grid (``tests/processing/
        test_sensor_model_algorithms.py::test_grd_polynomial_set_rule_evidence``):
        with the set *before* a grid line's time its columns miss the grid by 16.8 px,
        with a linear interpolation between the two sets around it (what xarray-sentinel
        does) by 1.5 px, with the *nearest* set by 3.5e-6 px.  But every line of that
        grid lies 0.080-0.091 s before a set's epoch, where the nearest set is also the
        *next* one, so the grid cannot tell "nearest" (switch half-way) from "next"
        (switch at each epoch).  "Nearest" is used because a set is annotated with one
        azimuth time, the natural reading being that it describes the product around
        that time, symmetric in both directions; a product whose grid has lines in the
        half second after an epoch would decide it.  Should the rule be "next", the model
        is off by the jump between two sets in the half second before each epoch, and so
        is an RPC fitted there: the spans of :meth:`continuous_spans` (and the windows the
        RPC fit suggests) avoid the switches of the rule used here only.

        Returns one entry per switch:
        ``row`` (GDAL row of the switch), ``jump_px`` (largest column jump over the
        window's columns) and ``first_row``/``last_row`` of the span that follows.
        """
        if self.kind != "ground" or len(self.ground_range_conversions) < 2:
            return []
        w, h = self.image_size
        col_off, row_off, width, height = (0.0, 0.0, float(w), float(h)) if window is None else window
        times = self._conv_t
        mids = 0.5 * (times[1:] + times[:-1])
        rows = self.line_time_to_row(mids)
        cols = np.linspace(col_off, col_off + width, 33)
        out = []
        for k, row in enumerate(rows):
            if not row_off < row < row_off + height:
                continue
            r = self.col_to_slant_range(cols, np.full(cols.shape, times[k]))
            before = self.ground_range_conversions[k].ground_range(r)
            after = self.ground_range_conversions[k + 1].ground_range(r)
            jump = float(np.max(np.abs(after - before)) / self.ground_range_spacing)
            out.append({"row": float(row), "jump_px": jump})
        return out

    def continuous_spans(self) -> list[tuple[float, float]]:
        """Row ranges (first, last; GDAL rows) over which the model has no discontinuity."""
        w, h = self.image_size
        cuts = [d["row"] for d in self.discontinuities((0.0, 0.0, float(w), float(h)))]
        edges = [0.0] + cuts + [float(h)]
        return [(edges[i], edges[i + 1]) for i in range(len(edges) - 1)]

    def longest_span_window(self, window=None) -> tuple[float, float, float, float]:
        """(col_off, row_off, width, height) of the longest continuous row span inside ``window``."""
        w, h = self.image_size
        col_off, row_off, width, height = (0.0, 0.0, float(w), float(h)) if window is None else window
        best = (row_off, row_off)
        for a, b in self.continuous_spans():
            a, b = max(a, row_off), min(b, row_off + height)
            if b - a > best[1] - best[0]:
                best = (a, b)
        first, last = math.ceil(best[0]), math.floor(best[1])
        return float(col_off), float(first), float(width), float(last - first)

    @property
    def terrain_heights(self) -> tuple[float, float] | None:
        """(min, max) terrain height (m, ellipsoidal) the metadata reports (geolocation grid), or None."""
        value = (self.info or {}).get("terrain_heights_m")
        return (float(value[0]), float(value[1])) if value else None

    def fit_notes(self, window=None) -> list[str]:
        """Warnings for an RPC fit over ``window``: the model's discontinuities inside it."""
        jumps = self.discontinuities(window)
        if not jumps:
            return []
        worst = max(j["jump_px"] for j in jumps)
        spans = ", ".join(f"{a:.0f}..{b:.0f}" for a, b in self.continuous_spans()[:6])
        rows = ", ".join(f"{j['row']:.0f}" for j in jumps[:8])
        return [
            f"The ground-range polynomial set changes {len(jumps)} time(s) inside the fitted rows "
            f"(rows {rows}{' ...' if len(jumps) > 8 else ''}); "
            f"the rigorous model jumps by up to {worst:.3f} px in columns there, which one RPC cannot "
            f"follow. For full accuracy fit a WINDOW inside one span (rows {spans}{' ...' if len(jumps) > 5 else ''})."
        ]
