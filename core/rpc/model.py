"""The RPC sensor model, exactly as GDAL's ``RPC`` metadata domain defines it.

An RPC (RPC00B, the form GDAL, NITF and the vendors use) maps a ground point
(longitude, latitude, ellipsoidal height) to an image point through ratios of
cubic polynomials in normalised coordinates::

    L = (lon - LONG_OFF) / LONG_SCALE,  P = (lat - LAT_OFF) / LAT_SCALE,
    H = (h - HEIGHT_OFF) / HEIGHT_SCALE
    sample = SAMP_OFF + SAMP_SCALE * SAMP_NUM(L, P, H) / SAMP_DEN(L, P, H)
    line   = LINE_OFF + LINE_SCALE * LINE_NUM(L, P, H) / LINE_DEN(L, P, H)

with the 20 monomials in RPC00B order (see :data:`TERMS`).  RPC sample/line
are pixel-*centre* coordinates (0, 0 is the centre of the first pixel); GDAL's
pixel coordinates, which ``core`` uses everywhere, are corner based, so
``col = sample + 0.5`` and ``row = line + 0.5`` -- exactly what GDAL's RPC
transformer returns.  The conversion happens in :meth:`Rpc.project` and
:meth:`Rpc.localise` and nowhere else.

Localisation (image -> ground at a given height) is solved by Newton's method
on the forward model with an analytic Jacobian and a backtracking line search,
starting from the vendor's inverse model where the file has one.  This
converges where GDAL's fixed-Jacobian iteration does not (a real SkySat RPC at
pixel (0, 0), h = 70 m, is the test case).  Crop RPCs with normalised image
coordinates far outside [-1, 1] are handled: everything is float64 and nothing
assumes |normalised| <= 1.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import RpcError
from ..sensor import (
    GROUND_MARGIN,
    Failure,
    check_height_range,
    check_on_failure,
    localise_on_dem,
    screen_pixels,
    settle_failures,
)

__all__ = ["GDAL_KEYS", "TERMS", "Rpc", "monomials", "monomials_and_derivatives"]

#: the RPC00B monomials in their order; L = longitude, P = latitude, H = height
TERMS = ("1", "L", "P", "H", "LP", "LH", "PH", "LL", "PP", "HH",
         "PLH", "LLL", "LPP", "LHH", "LLP", "PPP", "PHH", "LLH", "PPH", "HHH")

#: the scalar keys of GDAL's RPC metadata domain
GDAL_KEYS = ("LINE_OFF", "SAMP_OFF", "LAT_OFF", "LONG_OFF", "HEIGHT_OFF",
             "LINE_SCALE", "SAMP_SCALE", "LAT_SCALE", "LONG_SCALE", "HEIGHT_SCALE")
_COEFF_KEYS = ("LINE_NUM_COEFF", "LINE_DEN_COEFF", "SAMP_NUM_COEFF", "SAMP_DEN_COEFF")
_OPTIONAL_KEYS = ("MIN_LONG", "MIN_LAT", "MAX_LONG", "MAX_LAT", "ERR_BIAS", "ERR_RAND")


def monomials(x, y, z):
    """The 20 RPC00B monomials of (x=L, y=P, z=H), stacked on a new first axis."""
    xx, yy, zz = x * x, y * y, z * z
    return np.stack([
        np.ones_like(x), x, y, z, x * y, x * z, y * z, xx, yy, zz,
        x * y * z, xx * x, x * yy, x * zz, xx * y, yy * y, y * zz, xx * z, yy * z, zz * z,
    ])


def monomials_and_derivatives(x, y):
    """The monomials and their derivatives with respect to x and y (z fixed).

    Returns a function of z so that the z-dependent part is computed once per call.
    """
    one, zero = np.ones_like(x), np.zeros_like(x)
    xx, yy = x * x, y * y

    def at(z):
        zz = z * z
        m = np.stack([one, x, y, z * one, x * y, x * z, y * z, xx, yy, zz * one,
                      x * y * z, xx * x, x * yy, x * zz, xx * y, yy * y, y * zz, xx * z, yy * z, zz * z * one])
        dx = np.stack([zero, one, zero, zero, y, z * one, zero, 2 * x, zero, zero,
                       y * z, 3 * xx, yy, zz * one, 2 * x * y, zero, zero, 2 * x * z, zero, zero])
        dy = np.stack([zero, zero, one, zero, x, zero, z * one, zero, 2 * y, zero,
                       x * z, zero, 2 * x * y, zero, xx, 3 * yy, zz * one, zero, 2 * y * z, zero])
        return m, dx, dy

    return at


def _coeffs(values, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=np.float64).reshape(-1)
    if arr.shape != (20,):
        raise RpcError(f"The RPC's {name} has {arr.size} coefficients; RPC00B needs 20.")
    if not np.all(np.isfinite(arr)):
        raise RpcError(f"The RPC's {name} holds a value that is not a finite number.")
    return arr


def _fmt(value: float) -> str:
    return repr(float(value))


@dataclass
class Rpc:
    """An RPC00B sensor model (ground -> image), optionally with a vendor inverse.

    Offsets and scales are in GDAL's units: pixels (pixel-centre convention),
    degrees and metres.  ``inverse`` is an optional image -> ground model
    (``lon_num``, ``lon_den``, ``lat_num``, ``lat_den``: polynomials of the
    normalised sample, line and height, as DIMAP's Direct_Model); it only seeds
    the Newton solve of :meth:`localise`, so the result always agrees with the
    forward model.
    """

    line_off: float
    samp_off: float
    lat_off: float
    lon_off: float
    height_off: float
    line_scale: float
    samp_scale: float
    lat_scale: float
    lon_scale: float
    height_scale: float
    line_num: np.ndarray
    line_den: np.ndarray
    samp_num: np.ndarray
    samp_den: np.ndarray
    min_lon: float | None = None
    min_lat: float | None = None
    max_lon: float | None = None
    max_lat: float | None = None
    err_bias: float | None = None
    err_rand: float | None = None
    inverse: dict[str, np.ndarray] | None = None
    source: str = ""
    extra: dict[str, str] = field(default_factory=dict)
    image_size: tuple[int, int] | None = None

    def __post_init__(self):
        for name in ("line_num", "line_den", "samp_num", "samp_den"):
            setattr(self, name, _coeffs(getattr(self, name), name.upper()))
        for name in ("line_off", "samp_off", "lat_off", "lon_off", "height_off",
                     "line_scale", "samp_scale", "lat_scale", "lon_scale", "height_scale"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise RpcError(f"The RPC's {name.upper()} is not a finite number.")
            setattr(self, name, value)
        for name in ("line_scale", "samp_scale", "lat_scale", "lon_scale", "height_scale"):
            if getattr(self, name) == 0.0:
                raise RpcError(f"The RPC's {name.upper()} is zero; the model is unusable.")
        if self.inverse is not None:
            self.inverse = {k: _coeffs(self.inverse[k], k) for k in ("lon_num", "lon_den", "lat_num", "lat_den")}
        if self.image_size is not None:
            self.image_size = (int(self.image_size[0]), int(self.image_size[1]))

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_gdal_metadata(cls, md: Mapping[str, str], source: str = "") -> Rpc:
        """Build from GDAL's RPC metadata domain (``ds.GetMetadata("RPC")``)."""
        missing = [k for k in GDAL_KEYS + _COEFF_KEYS if k not in md]
        if missing:
            raise RpcError(f"The RPC metadata of {source or 'the raster'} lacks {', '.join(missing)}.",
                           "Attach a complete RPC with sarstereo:attachrpc.")

        def num(key):
            text = str(md[key]).split()[0] if str(md[key]).split() else ""
            try:
                return float(text)
            except ValueError as err:
                raise RpcError(f"The RPC value {key}={md[key]!r} of {source or 'the raster'} is not a number.") \
                    from err

        def coeffs(key):
            try:
                return [float(v) for v in str(md[key]).replace(",", " ").split()]
            except ValueError as err:
                raise RpcError(f"The RPC coefficients {key} of {source or 'the raster'} are not numbers.") from err

        optional = {}
        for key in _OPTIONAL_KEYS:
            if key in md and str(md[key]).strip():
                try:
                    optional[key] = float(str(md[key]).split()[0])
                except ValueError:
                    pass
        err_bias = optional.get("ERR_BIAS")
        err_rand = optional.get("ERR_RAND")
        return cls(
            line_off=num("LINE_OFF"), samp_off=num("SAMP_OFF"), lat_off=num("LAT_OFF"),
            lon_off=num("LONG_OFF"), height_off=num("HEIGHT_OFF"), line_scale=num("LINE_SCALE"),
            samp_scale=num("SAMP_SCALE"), lat_scale=num("LAT_SCALE"), lon_scale=num("LONG_SCALE"),
            height_scale=num("HEIGHT_SCALE"),
            line_num=coeffs("LINE_NUM_COEFF"), line_den=coeffs("LINE_DEN_COEFF"),
            samp_num=coeffs("SAMP_NUM_COEFF"), samp_den=coeffs("SAMP_DEN_COEFF"),
            min_lon=optional.get("MIN_LONG"), min_lat=optional.get("MIN_LAT"),
            max_lon=optional.get("MAX_LONG"), max_lat=optional.get("MAX_LAT"),
            err_bias=None if err_bias is None or err_bias < 0 else err_bias,
            err_rand=None if err_rand is None or err_rand < 0 else err_rand,
            source=source,
        )

    def to_gdal_metadata(self) -> dict[str, str]:
        """GDAL's RPC metadata domain (``ds.SetMetadata(rpc.to_gdal_metadata(), "RPC")``)."""
        md = {
            "LINE_OFF": _fmt(self.line_off), "SAMP_OFF": _fmt(self.samp_off),
            "LAT_OFF": _fmt(self.lat_off), "LONG_OFF": _fmt(self.lon_off),
            "HEIGHT_OFF": _fmt(self.height_off), "LINE_SCALE": _fmt(self.line_scale),
            "SAMP_SCALE": _fmt(self.samp_scale), "LAT_SCALE": _fmt(self.lat_scale),
            "LONG_SCALE": _fmt(self.lon_scale), "HEIGHT_SCALE": _fmt(self.height_scale),
            "LINE_NUM_COEFF": " ".join(_fmt(v) for v in self.line_num),
            "LINE_DEN_COEFF": " ".join(_fmt(v) for v in self.line_den),
            "SAMP_NUM_COEFF": " ".join(_fmt(v) for v in self.samp_num),
            "SAMP_DEN_COEFF": " ".join(_fmt(v) for v in self.samp_den),
        }
        for key, value in (("MIN_LONG", self.min_lon), ("MIN_LAT", self.min_lat),
                           ("MAX_LONG", self.max_lon), ("MAX_LAT", self.max_lat),
                           ("ERR_BIAS", self.err_bias), ("ERR_RAND", self.err_rand)):
            if value is not None:
                md[key] = _fmt(value)
        return md

    def copy(self, **changes) -> Rpc:
        """A copy with some fields changed (e.g. ``rpc.copy(samp_off=rpc.samp_off + 2)``)."""
        return dataclasses.replace(self, **changes)

    def in_window(self, col_off: int, row_off: int, width: int | None = None, height: int | None = None) -> Rpc:
        """The same model in the pixel grid of a window of its image whose top-left corner is pixel
        (``col_off``, ``row_off``): LINE_OFF and SAMP_OFF move by the offsets, nothing else changes, so
        ``in_window(...).project(...)`` is ``project(...)`` minus the offsets to the last bit of a pixel count
        (the offsets are whole pixels)."""
        if int(col_off) != col_off or int(row_off) != row_off:
            raise RpcError(f"A window's offsets are whole pixels, not {col_off:g}, {row_off:g}.")
        size = (int(width), int(height)) if width is not None and height is not None else None
        return self.copy(samp_off=self.samp_off - int(col_off), line_off=self.line_off - int(row_off),
                         image_size=size)

    def domain_box(self) -> tuple[float, float, float, float]:
        """(col_min, row_min, col_max, row_max): the image box the RPC is normalised over, SAMP_OFF ± SAMP_SCALE
        and LINE_OFF ± LINE_SCALE, in GDAL pixel coordinates (corner based).  A fitted RPC is valid about there;
        nothing in GDAL's RPC metadata says more."""
        sx, sy = abs(self.samp_scale), abs(self.line_scale)
        return (self.samp_off - sx + 0.5, self.line_off - sy + 0.5, self.samp_off + sx + 0.5,
                self.line_off + sy + 0.5)

    # -- validity ------------------------------------------------------------------------
    @property
    def height_range(self) -> tuple[float, float]:
        """Heights (m) the RPC is defined for: HEIGHT_OFF -/+ |HEIGHT_SCALE|."""
        s = abs(self.height_scale)
        return self.height_off - s, self.height_off + s

    @property
    def ground_bounds(self) -> tuple[float, float, float, float]:
        """(min_lon, min_lat, max_lon, max_lat) of the RPC's ground validity, degrees, before the margin.

        The file's validity bounds where it has them, else LONG_OFF ± LONG_SCALE, LAT_OFF ± LAT_SCALE.
        """
        if None not in (self.min_lon, self.min_lat, self.max_lon, self.max_lat):
            return float(self.min_lon), float(self.min_lat), float(self.max_lon), float(self.max_lat)
        sx, sy = abs(self.lon_scale), abs(self.lat_scale)
        return self.lon_off - sx, self.lat_off - sy, self.lon_off + sx, self.lat_off + sy

    def ground_valid(self, lon, lat, h) -> np.ndarray:
        """True where (lon, lat, h) lies in the RPC's validity volume.

        Heights: exactly :attr:`height_range`; ground: :attr:`ground_bounds` widened by
        ``core.sensor.GROUND_MARGIN`` of the scales (RPCs are fitted a little beyond their image).
        """
        lon, lat, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (lon, lat, h)))
        x0, y0, x1, y1 = self.ground_bounds
        mx, my = GROUND_MARGIN * abs(self.lon_scale), GROUND_MARGIN * abs(self.lat_scale)
        lo, hi = self.height_range
        with np.errstate(invalid="ignore"):
            return ((lon >= x0 - mx) & (lon <= x1 + mx) & (lat >= y0 - my) & (lat <= y1 + my)
                    & (h >= lo - 1e-6) & (h <= hi + 1e-6))

    def check_heights(self, h_min: float, h_max: float) -> None:
        """Raise ValidityError when [h_min, h_max] leaves the RPC's height range (HEIGHT_OFF ± HEIGHT_SCALE)."""
        check_height_range(self, h_min, h_max)

    def _name(self) -> str:
        return f", {self.source}" if self.source else ""

    # -- evaluation ----------------------------------------------------------------------
    def _normalise_ground(self, lon, lat, h):
        return ((np.asarray(lon, np.float64) - self.lon_off) / self.lon_scale,
                (np.asarray(lat, np.float64) - self.lat_off) / self.lat_scale,
                (np.asarray(h, np.float64) - self.height_off) / self.height_scale)

    def project_normalised(self, x, y, z):
        """(L, P, H) normalised -> (sample, line) normalised."""
        m = monomials(x, y, z)
        samp = np.tensordot(self.samp_num, m, 1) / np.tensordot(self.samp_den, m, 1)
        line = np.tensordot(self.line_num, m, 1) / np.tensordot(self.line_den, m, 1)
        return samp, line

    def project(self, lon, lat, h):
        """Ground (lon, lat degrees, h metres) -> image (col, row) in GDAL pixel coordinates.

        Arrays broadcast against each other; the result has their common shape.
        """
        lon, lat, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (lon, lat, h)))
        x, y, z = self._normalise_ground(lon, lat, h)
        samp, line = self.project_normalised(x, y, z)
        return samp * self.samp_scale + self.samp_off + 0.5, line * self.line_scale + self.line_off + 0.5

    def _inverse_guess(self, samp_n, line_n, z):
        """Initial normalised (L, P) for localisation: the vendor inverse, else the offsets."""
        if self.inverse is None:
            return np.zeros_like(samp_n), np.zeros_like(samp_n)
        m = monomials(samp_n, line_n, z)
        inv = self.inverse
        with np.errstate(all="ignore"):  # normalised lon/lat, de-normalised here
            lon = np.tensordot(inv["lon_num"], m, 1) / np.tensordot(inv["lon_den"], m, 1) * self.lon_scale \
                + self.lon_off
            lat = np.tensordot(inv["lat_num"], m, 1) / np.tensordot(inv["lat_den"], m, 1) * self.lat_scale \
                + self.lat_off
        # DIMAP's inverse uses the forward model's normalisation for its outputs.
        x = (lon - self.lon_off) / self.lon_scale
        y = (lat - self.lat_off) / self.lat_scale
        bad = ~(np.isfinite(x) & np.isfinite(y))
        x[bad] = 0.0
        y[bad] = 0.0
        return x, y

    def localise(self, col, row, h, on_failure: str = "raise", tol_px: float = 1e-9, max_iter: int = 60):
        """Image (col, row, GDAL pixel coordinates) at height h (m) -> ground (lon, lat) degrees.

        Args:
            on_failure: ``"raise"``: a typed error naming the first point that has no answer (a pixel
                or height that is not a number, a pixel outside the image, a height outside
                :attr:`height_range`, a ground point outside :meth:`ground_valid`, a solve that did not
                converge: see :mod:`core.sensor`); ``"nan"``: NaN at those points.
            tol_px: convergence threshold on the reprojection error, in pixels.
            max_iter: Newton iterations at most.
        Returns:
            lon, lat with the broadcast shape of the inputs.
        """
        check_on_failure(on_failure)
        col, row, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (col, row, h)))
        shape = col.shape
        codes = screen_pixels(self, col, row, h)
        c, r, hh = col.ravel(), row.ravel(), h.ravel()
        lon = np.full(c.size, np.nan)
        lat = np.full(c.size, np.nan)
        err = np.full(c.size, np.nan)
        todo = np.nonzero(codes == Failure.OK)[0]
        if todo.size:
            lon[todo], lat[todo], err[todo] = self._solve(c[todo], r[todo], hh[todo], tol_px, max_iter)
            failed = todo[~(err[todo] <= tol_px)]
            codes[failed] = Failure.NO_CONVERGENCE
            done = todo[err[todo] <= tol_px]
            codes[done[~self.ground_valid(lon[done], lat[done], hh[done])]] = Failure.OUTSIDE_GROUND
        lon, lat = settle_failures(self, codes, c, r, hh, lon, lat, on_failure, detail=err)
        return lon.reshape(shape), lat.reshape(shape)

    def _solve(self, col, row, h, tol_px, max_iter):
        """Newton localisation of flat arrays; returns lon, lat and the reprojection error (px)."""
        samp_n = ((col - 0.5) - self.samp_off) / self.samp_scale
        line_n = ((row - 0.5) - self.line_off) / self.line_scale
        z = (h - self.height_off) / self.height_scale
        x, y = self._inverse_guess(samp_n, line_n, z)
        x, y, err = self._newton(x, y, z, samp_n, line_n, tol_px, max_iter)
        failed = ~(err <= tol_px)
        if np.any(failed):
            # Restart the stubborn points from a grid of starting positions.
            idx = np.nonzero(failed)[0]
            best_x, best_y, best_err = x[idx], y[idx], err[idx]
            for sx in (-0.8, 0.0, 0.8):
                for sy in (-0.8, 0.0, 0.8):
                    tx, ty, te = self._newton(np.full(idx.size, sx), np.full(idx.size, sy), z[idx],
                                              samp_n[idx], line_n[idx], tol_px, max_iter)
                    better = te < best_err
                    best_x[better], best_y[better], best_err[better] = tx[better], ty[better], te[better]
            x[idx], y[idx], err[idx] = best_x, best_y, best_err
        return x * self.lon_scale + self.lon_off, y * self.lat_scale + self.lat_off, err

    def _newton(self, x, y, z, samp_t, line_t, tol_px, max_iter):
        """Damped Newton on the normalised forward model; returns x, y and the error in px."""
        x = x.astype(np.float64, copy=True)
        y = y.astype(np.float64, copy=True)
        ss, ls = abs(self.samp_scale), abs(self.line_scale)

        def residual(xv, yv, zv, st, lt):
            s, line = self.project_normalised(xv, yv, zv)
            return s - st, line - lt

        fs, fl = residual(x, y, z, samp_t, line_t)
        err = np.hypot(fs * ss, fl * ls)
        err[~np.isfinite(err)] = np.inf
        active = np.nonzero(err > tol_px)[0]
        for _ in range(max_iter):
            if active.size == 0:
                break
            xa, ya, za = x[active], y[active], z[active]
            m, dmx, dmy = monomials_and_derivatives(xa, ya)(za)
            ns, ds = self.samp_num @ m, self.samp_den @ m
            nl, dl = self.line_num @ m, self.line_den @ m
            j11 = (self.samp_num @ dmx * ds - ns * (self.samp_den @ dmx)) / (ds * ds)
            j12 = (self.samp_num @ dmy * ds - ns * (self.samp_den @ dmy)) / (ds * ds)
            j21 = (self.line_num @ dmx * dl - nl * (self.line_den @ dmx)) / (dl * dl)
            j22 = (self.line_num @ dmy * dl - nl * (self.line_den @ dmy)) / (dl * dl)
            rs, rl = ns / ds - samp_t[active], nl / dl - line_t[active]
            det = j11 * j22 - j12 * j21
            with np.errstate(all="ignore"):
                dx = -(j22 * rs - j12 * rl) / det
                dy = -(-j21 * rs + j11 * rl) / det
            old = err[active]
            step = np.ones_like(dx)
            new_err = np.full_like(old, np.inf)
            nx, ny = xa, ya
            todo = np.ones(active.size, bool) & np.isfinite(dx) & np.isfinite(dy)
            for _ in range(30):  # backtracking: halve the step until the error drops
                if not todo.any():
                    break
                tx = np.where(todo, xa + step * dx, nx)
                ty = np.where(todo, ya + step * dy, ny)
                with np.errstate(all="ignore"):
                    s2, l2 = residual(tx, ty, za, samp_t[active], line_t[active])
                    e2 = np.hypot(s2 * ss, l2 * ls)
                e2[~np.isfinite(e2)] = np.inf
                accept = todo & (e2 < old)
                nx = np.where(accept, tx, nx)
                ny = np.where(accept, ty, ny)
                new_err = np.where(accept, e2, new_err)
                todo &= ~accept
                step = np.where(todo, step * 0.5, step)
            stalled = ~np.isfinite(new_err)
            new_err[stalled] = old[stalled]
            x[active], y[active], err[active] = nx, ny, new_err
            keep = (new_err > tol_px) & ~stalled
            active = active[keep]
        return x, y, err

    def localise_on_dem(self, col, row, dem, tol_m: float = 1e-3, max_iter: int = 60, on_failure: str = "raise"):
        """Intersect the lines of sight of (col, row) with a DEM; returns lon, lat, h
        (:func:`core.sensor.localise_on_dem`)."""
        return localise_on_dem(self, col, row, dem, tol_m=tol_m, max_iter=max_iter, on_failure=on_failure)
