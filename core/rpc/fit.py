"""Fit RPCs: terrain-independent (virtual control points from a rigorous model) and from GCPs.

Terrain-independent fit, as in the paper (Bagheri et al. 2018, Section "RPCs
for SAR Imagery", after Tao & Hu 2001):

1. a grid of image points (default 20 x 20) over the image or a window of it,
   localised through the rigorous sensor model at ``layers`` heights (default
   10) over [h_min, h_max]: a cube of virtual ground control points;
2. offsets and scales normalise ground and image coordinates to [-1, 1];
3. for each image coordinate the 39 unknowns (20 numerator, 19 denominator
   coefficients; 78 for both) are estimated by linearised least squares,
   ``N(x) - s (D(x) - 1) = s``, iteratively reweighted by ``1 / D(x)^2`` so the
   weighted residual is the real one, with Tikhonov regularisation whose weight
   is chosen by generalised cross-validation (GCV) or the L-curve;
4. the RPC is checked on a separate check grid, offset by half a cell in image
   space and half a layer in height, never used in the fit.

The fit from control points (what OTB's GenerateRPCSensorModel does) uses the
same solver on the user's points, with a 1st, 2nd or 3rd order model.

Residuals are reported like the paper's table: RMS, STD and maximum of the
column and row residuals (RPC minus rigorous model) on the fit and the check
points, in pixels and in metres on the ground.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import AccuracyError, InputError, InsufficientDataError
from ..progress import Progress, check_cancelled, ensure_progress
from .model import Rpc, monomials

__all__ = ["FitReport", "FitSet", "check_fit_accuracy", "fit_rpc_to_model", "fit_rpc_to_points",
           "height_range_warning", "min_points", "n_terms", "parse_window_text", "residual_stats",
           "whole_pixel_window"]

#: how far (m) a fitted height range may reach beyond the terrain the metadata reports before a warning
TERRAIN_SLACK_M = 1000.0

#: number of monomials of each order, in RPC00B order (the first n_terms(d) terms are of degree <= d)
_N_TERMS = {1: 4, 2: 10, 3: 20}


def n_terms(degree: int) -> int:
    """Monomials of an RPC of the given order (1, 2 or 3)."""
    if degree not in _N_TERMS:
        raise InputError(f"The RPC order must be 1, 2 or 3, not {degree}.")
    return _N_TERMS[degree]


def min_points(degree: int) -> int:
    """Fewest points that determine an RPC of that order (numerator + denominator unknowns)."""
    return 2 * n_terms(degree) - 1


@dataclass
class FitSet:
    """Residuals (RPC minus reference) of one point set."""

    name: str
    dcol_px: np.ndarray
    drow_px: np.ndarray
    col_m_per_px: np.ndarray | float = 1.0
    row_m_per_px: np.ndarray | float = 1.0
    col: np.ndarray | None = None
    row: np.ndarray | None = None
    h: np.ndarray | None = None

    @property
    def n(self) -> int:
        return int(self.dcol_px.size)

    def stats(self) -> dict[str, float]:
        return residual_stats(self.dcol_px, self.drow_px, self.col_m_per_px, self.row_m_per_px)


def residual_stats(dcol, drow, col_m_per_px=1.0, row_m_per_px=1.0) -> dict[str, float]:
    """RMS, STD, mean and max of column/row residuals in px and m, and the max norm."""
    dcol = np.asarray(dcol, np.float64)
    drow = np.asarray(drow, np.float64)
    dcol_m = dcol * col_m_per_px
    drow_m = drow * row_m_per_px
    out = {}
    for key, v in (("col_px", dcol), ("row_px", drow), ("col_m", dcol_m), ("row_m", drow_m)):
        out[f"rms_{key}"] = float(np.sqrt(np.mean(v * v))) if v.size else math.nan
        out[f"std_{key}"] = float(np.std(v)) if v.size else math.nan
        out[f"mean_{key}"] = float(np.mean(v)) if v.size else math.nan
        out[f"max_{key}"] = float(np.max(np.abs(v))) if v.size else math.nan
    out["max_px"] = float(np.max(np.hypot(dcol, drow))) if dcol.size else math.nan
    out["max_m"] = float(np.max(np.hypot(dcol_m, drow_m))) if dcol.size else math.nan
    return out


@dataclass
class FitReport:
    """What a fit did and how well the RPC reproduces its reference."""

    degree: int
    regularisation: str
    weight_col: float
    weight_row: float
    iterations: int
    n_unknowns: int
    fit: FitSet
    check: FitSet | None
    h_min: float
    h_max: float
    seconds: float
    grid_size: int | None = None
    height_layers: int | None = None
    window: tuple[float, float, float, float] | None = None
    notes: list[str] = field(default_factory=list)

    def table_rows(self) -> list[list[object]]:
        """Rows for the paper-style table: set, n, RMS/STD/max of row and column (px and m)."""
        rows = []
        for fs in (self.fit, self.check):
            if fs is None:
                continue
            s = fs.stats()
            rows.append([fs.name, fs.n, s["rms_row_px"], s["std_row_px"], s["max_row_px"], s["rms_col_px"],
                         s["std_col_px"], s["max_col_px"], s["rms_row_m"], s["std_row_m"], s["rms_col_m"],
                         s["std_col_m"]])
        return rows

    TABLE_HEADERS = ["points", "n", "RMS row (px)", "STD row (px)", "max row (px)", "RMS col (px)",
                     "STD col (px)", "max col (px)", "RMS row (m)", "STD row (m)", "RMS col (m)", "STD col (m)"]


# -- the least-squares core ---------------------------------------------------------------
def _design(m: np.ndarray, target: np.ndarray, nt: int) -> np.ndarray:
    """Linearised design matrix for target = N/D with D's constant fixed to 1.

    ``m``: monomials (20, n); returns (n, 2 nt - 1): [m_0..m_{nt-1}, -t m_1 .. -t m_{nt-1}].
    """
    mt = m[:nt].T
    return np.hstack([mt, -target[:, None] * mt[:, 1:]])


def _tikhonov_solve(a: np.ndarray, b: np.ndarray, method, rng_log=(-16.0, 0.0)):
    """Solve min |a c - b|^2 + lam |c|^2 with lam chosen by GCV or the L-curve.

    Returns (c, lam).  ``method`` is "gcv", "lcurve", "none" or a float weight.
    Weights are relative to the largest squared singular value of ``a``.
    """
    u, s, vt = np.linalg.svd(a, full_matrices=False)
    beta = u.T @ b
    # |b|^2 outside a's column space, from the residual vector itself: b @ b - beta @ beta cancels
    # catastrophically on (near-)exact data (it came out as +-1 ulp of b @ b, of either sign, so GCV's
    # choice of weight on an exactly representable model followed the processor's round-off)
    resid_perp = float(np.sum((b - u @ beta) ** 2))
    s2 = s * s
    smax2 = float(s2[0]) if s2.size else 1.0
    n = a.shape[0]

    def solve(lam):
        f = s2 / (s2 + lam)
        coef = vt.T @ (f * beta / s)
        rnorm2 = float(np.sum(((1.0 - f) * beta) ** 2) + max(resid_perp, 0.0))
        return coef, rnorm2, f

    if method == "none":
        return solve(0.0)[0], 0.0
    if isinstance(method, (int, float)) and not isinstance(method, bool):
        lam = float(method) * smax2
        return solve(lam)[0], float(method)
    grid = 10.0 ** np.arange(rng_log[0], rng_log[1] + 1e-9, 0.25)
    if method == "gcv":
        scores = []
        for g in grid:
            _, r2, f = solve(g * smax2)
            dof = n - float(np.sum(f))
            scores.append(r2 / (dof * dof) if dof > 0 else np.inf)
        best = int(np.argmin(scores))
    elif method == "lcurve":
        rho, eta = [], []
        for g in grid:
            coef, r2, _ = solve(g * smax2)
            rho.append(0.5 * math.log(max(r2, 1e-300)))
            eta.append(math.log(max(float(np.linalg.norm(coef)), 1e-300)))
        rho, eta = np.array(rho), np.array(eta)
        t = np.log(grid)
        d1r, d1e = np.gradient(rho, t), np.gradient(eta, t)
        d2r, d2e = np.gradient(d1r, t), np.gradient(d1e, t)
        curvature = (d1r * d2e - d2r * d1e) / np.maximum((d1r ** 2 + d1e ** 2) ** 1.5, 1e-300)
        best = int(np.argmax(curvature[1:-1]) + 1) if grid.size > 2 else 0
    else:
        raise InputError(f"Unknown regularisation {method!r}; use 'gcv', 'lcurve', 'none' or a number.")
    lam_rel = float(grid[best])
    return solve(lam_rel * smax2)[0], lam_rel


def _fit_ratio(m: np.ndarray, target: np.ndarray, nt: int, method, n_iter: int = 8, tol: float = 1e-14):
    """Fit target = N(m)/D(m); returns (num (20,), den (20,), lam, iterations)."""
    weights = np.ones(target.size)
    num = np.zeros(20)
    den = np.zeros(20)
    den[0] = 1.0
    lam = 0.0
    prev = None
    it = 0
    for it in range(1, n_iter + 1):  # noqa: B007  (it is returned)
        a = _design(m, target, nt) * weights[:, None]
        coef, lam = _tikhonov_solve(a, target * weights, method)
        num[:] = 0.0
        den[:] = 0.0
        num[:nt] = coef[:nt]
        den[0] = 1.0
        den[1:nt] = coef[nt:]
        d = den @ m
        if np.any(d == 0) or not np.all(np.isfinite(d)):
            break
        weights = 1.0 / np.abs(d)
        if prev is not None and np.max(np.abs(coef - prev)) < tol * max(1.0, float(np.max(np.abs(coef)))):
            break
        prev = coef
    return num, den, lam, it


@dataclass
class _Normalisation:
    lon_off: float
    lat_off: float
    h_off: float
    lon_scale: float
    lat_scale: float
    h_scale: float
    samp_off: float
    line_off: float
    samp_scale: float
    line_scale: float


def _half_range(values: np.ndarray) -> tuple[float, float]:
    lo, hi = float(np.min(values)), float(np.max(values))
    off = 0.5 * (lo + hi)
    scale = 0.5 * (hi - lo)
    return off, scale if scale > 0 else 1.0


def _normalisation(lon, lat, h, samp, line, h_range=None) -> _Normalisation:
    lon_off, lon_scale = _half_range(lon)
    lat_off, lat_scale = _half_range(lat)
    h_off, h_scale = _half_range(np.asarray(h_range) if h_range is not None else h)
    samp_off, samp_scale = _half_range(samp)
    line_off, line_scale = _half_range(line)
    return _Normalisation(lon_off, lat_off, h_off, lon_scale, lat_scale, h_scale,
                          samp_off, line_off, samp_scale, line_scale)


def _solve_rpc(lon, lat, h, col, row, degree, regularisation, h_range=None, source=""):
    """Fit both image coordinates; returns (Rpc, weight_col, weight_row, iterations)."""
    samp, line = col - 0.5, row - 0.5  # GDAL corner-based -> RPC pixel-centre coordinates
    nrm = _normalisation(lon, lat, h, samp, line, h_range)
    x = (lon - nrm.lon_off) / nrm.lon_scale
    y = (lat - nrm.lat_off) / nrm.lat_scale
    z = (h - nrm.h_off) / nrm.h_scale
    m = monomials(x, y, z)
    nt = n_terms(degree)
    sn, sd, lam_s, it_s = _fit_ratio(m, (samp - nrm.samp_off) / nrm.samp_scale, nt, regularisation)
    ln, ld, lam_l, it_l = _fit_ratio(m, (line - nrm.line_off) / nrm.line_scale, nt, regularisation)
    rpc = Rpc(
        line_off=nrm.line_off, samp_off=nrm.samp_off, lat_off=nrm.lat_off, lon_off=nrm.lon_off,
        height_off=nrm.h_off, line_scale=nrm.line_scale, samp_scale=nrm.samp_scale, lat_scale=nrm.lat_scale,
        lon_scale=nrm.lon_scale, height_scale=nrm.h_scale, line_num=ln, line_den=ld, samp_num=sn, samp_den=sd,
        min_lon=float(np.min(lon)), max_lon=float(np.max(lon)), min_lat=float(np.min(lat)),
        max_lat=float(np.max(lat)), source=source,
    )
    return rpc, lam_s, lam_l, max(it_s, it_l)


def _metres_per_pixel(model, col, row, h):
    """Ground distance (m) of one column and one row step at each point (finite differences)."""
    from ..geodesy import geodetic_to_ecef

    lon0, lat0 = model.localise(col, row, h)
    lon_c, lat_c = model.localise(col + 0.5, row, h)
    lon_r, lat_r = model.localise(col, row + 0.5, h)
    p0 = np.stack(geodetic_to_ecef(lon0, lat0, h))
    pc = np.stack(geodetic_to_ecef(lon_c, lat_c, h))
    pr = np.stack(geodetic_to_ecef(lon_r, lat_r, h))
    return 2.0 * np.linalg.norm(pc - p0, axis=0), 2.0 * np.linalg.norm(pr - p0, axis=0)


def parse_window_text(text: str | None) -> tuple[float, float, float, float] | None:
    """Parse ``"col_off,row_off,width,height"`` (pixels); empty text means the whole image."""
    if text is None or not str(text).strip():
        return None
    parts = [p for p in str(text).replace(";", ",").split(",") if p.strip()]
    try:
        values = tuple(float(p) for p in parts)
    except ValueError as err:
        raise InputError(f"The window {text!r} is not four numbers.",
                         "Write it as col_off,row_off,width,height in pixels, e.g. 0,0,2000,1500.") from err
    if len(values) != 4:
        raise InputError(f"The window {text!r} has {len(values)} numbers, not four.",
                         "Write it as col_off,row_off,width,height in pixels, e.g. 0,0,2000,1500.")
    return values  # type: ignore[return-value]


def whole_pixel_window(window, image_size) -> tuple[int, int, int, int] | None:
    """``window`` (col_off, row_off, width, height; None: the whole image) widened to whole pixels (offsets
    floored, far edges ceiled, to 1e-6 px of a whole number kept as they are) and checked against the image of
    ``image_size`` (width, height); None stays None.

    Raises:
        InputError: empty, or leaving the image.
    """
    if window is None:
        return None
    col_off, row_off, w, h = _parse_window(window, image_size)

    def snap(v, rounding):
        return int(round(v)) if abs(v - round(v)) <= 1e-6 else int(rounding(v))

    c0, r0 = snap(col_off, math.floor), snap(row_off, math.floor)
    c1 = min(snap(col_off + w, math.ceil), int(image_size[0]))
    r1 = min(snap(row_off + h, math.ceil), int(image_size[1]))
    return c0, r0, c1 - c0, r1 - r0


def _parse_window(window, image_size):
    width, height = image_size
    if window is None:
        return 0.0, 0.0, float(width), float(height)
    col_off, row_off, w, h = (float(v) for v in window)
    if w <= 0 or h <= 0:
        raise InputError(f"The window {window} is empty.", "Give col_off,row_off,width,height with width, height > 0.")
    if col_off < 0 or row_off < 0 or col_off + w > width + 1e-9 or row_off + h > height + 1e-9:
        raise InputError(
            f"The window {col_off:g},{row_off:g},{w:g},{h:g} leaves the image of {width} x {height} pixels.",
            "Give a window inside the image.",
        )
    return col_off, row_off, w, h


def fit_rpc_to_model(
    model,
    h_min: float,
    h_max: float,
    grid_size: int = 20,
    height_layers: int = 10,
    window=None,
    degree: int = 3,
    regularisation="gcv",
    image_size=None,
    progress: Progress | None = None,
) -> tuple[Rpc, FitReport]:
    """Terrain-independent RPC fit to a rigorous sensor model.

    Args:
        model: any sensor model with ``localise(col, row, h)`` and ``project(lon, lat, h)``
            (GDAL pixel coordinates) and, unless ``image_size`` is given, ``image_size``
            (width, height in pixels).
        h_min, h_max: the height range (m, ellipsoidal) the RPC must cover.
        grid_size: image grid nodes per axis of the fit grid (the check grid has one less).
        height_layers: height layers of the fit cube (the check cube has one less).
        window: optional (col_off, row_off, width, height) in full-image pixels; the RPC
            keeps the full image's pixel coordinates.
        degree: polynomial order (3: the 78-coefficient RPC).
        regularisation: "gcv" (default), "lcurve", "none" or a fixed relative weight.
    Returns:
        the RPC and a :class:`FitReport`.
    """
    progress = ensure_progress(progress)
    start = time.perf_counter()
    if not (math.isfinite(h_min) and math.isfinite(h_max)) or h_max <= h_min:
        raise InputError(f"The height range {h_min:g}..{h_max:g} m is empty.", "Give HEIGHT_MIN < HEIGHT_MAX.")
    if grid_size < 4 or height_layers < 2:
        raise InputError("The fit grid needs at least 4 x 4 nodes and 2 height layers.")
    size = image_size if image_size is not None else model.image_size
    col_off, row_off, w, h = _parse_window(window, size)

    def cube(n_xy, n_h, half_cell):
        cols = np.linspace(col_off, col_off + w, n_xy)
        rows = np.linspace(row_off, row_off + h, n_xy)
        hs = np.linspace(h_min, h_max, n_h)
        if half_cell:
            cols = 0.5 * (cols[1:] + cols[:-1])
            rows = 0.5 * (rows[1:] + rows[:-1])
            hs = 0.5 * (hs[1:] + hs[:-1])
        cc, rr, hh = np.meshgrid(cols, rows, hs, indexing="ij")
        return cc.ravel(), rr.ravel(), hh.ravel()

    c_fit, r_fit, h_fit = cube(grid_size, height_layers, False)
    check_cancelled(progress)
    lon_fit, lat_fit = model.localise(c_fit, r_fit, h_fit)
    progress(0.3)
    c_chk, r_chk, h_chk = cube(grid_size, height_layers, True)
    lon_chk, lat_chk = model.localise(c_chk, r_chk, h_chk)
    progress(0.5)
    check_cancelled(progress)
    rpc, lam_c, lam_r, iters = _solve_rpc(lon_fit, lat_fit, h_fit, c_fit, r_fit, degree, regularisation,
                                          h_range=(h_min, h_max), source="fitted to a rigorous model")
    progress(0.8)
    sets = []
    for name, lon, lat, hh, cc, rr in (("virtual GCPs (fit grid)", lon_fit, lat_fit, h_fit, c_fit, r_fit),
                                        ("check points (offset grid)", lon_chk, lat_chk, h_chk, c_chk, r_chk)):
        pc, pr = rpc.project(lon, lat, hh)
        mc, mr = _metres_per_pixel(model, cc, rr, hh)
        sets.append(FitSet(name, pc - cc, pr - rr, mc, mr, cc, rr, hh))
    report = FitReport(
        degree=degree, regularisation=str(regularisation), weight_col=lam_c, weight_row=lam_r,
        iterations=iters, n_unknowns=2 * (2 * n_terms(degree) - 1), fit=sets[0], check=sets[1],
        h_min=float(h_min), h_max=float(h_max), seconds=time.perf_counter() - start,
        grid_size=grid_size, height_layers=height_layers, window=(col_off, row_off, w, h),
    )
    progress(1.0)
    return rpc, report


def fit_rpc_to_points(
    lon, lat, h, col, row,
    degree: int = 3,
    regularisation="gcv",
    check=None,
    progress: Progress | None = None,
) -> tuple[Rpc, FitReport]:
    """Terrain-dependent RPC fit to ground control points.

    Args:
        lon, lat, h: ground coordinates of the GCPs (degrees, m ellipsoidal).
        col, row: their image coordinates (GDAL pixel convention).
        degree: 1, 2 or 3 (3 needs at least 39 points, 2 needs 19, 1 needs 7).
        check: optional independent check points, a tuple (lon, lat, h, col, row).
    """
    progress = ensure_progress(progress)
    start = time.perf_counter()
    arrays = [np.asarray(v, np.float64).ravel() for v in (lon, lat, h, col, row)]
    n = arrays[0].size
    if any(a.size != n for a in arrays):
        raise InputError("The GCP columns lon, lat, h, col, row have different lengths.")
    if not all(np.all(np.isfinite(a)) for a in arrays):
        raise InputError("Some GCPs have missing or non-numeric coordinates.", "Remove or fix those rows.")
    need = min_points(degree)
    if n < need:
        raise InsufficientDataError(
            f"{n} GCPs cannot determine an RPC of order {degree}: it needs at least {need}.",
            "Add control points, or choose a lower order (order 1 needs 7 points, order 2 needs 19).",
        )
    lon, lat, h, col, row = arrays
    for name, v in (("longitude", lon), ("latitude", lat), ("column", col), ("row", row)):
        if np.ptp(v) == 0:
            raise InsufficientDataError(f"All GCPs have the same {name}; they do not span the image.")
    for where, (a, b) in (("image", (col, row)), ("ground", (lon, lat))):
        centred = np.stack([(a - a.mean()) / np.ptp(a), (b - b.mean()) / np.ptp(b)])
        singular = np.linalg.svd(centred, compute_uv=False)
        if singular[1] <= 1e-9 * singular[0]:
            raise InsufficientDataError(
                f"The {n} GCPs lie on a line in the {where}: an RPC is not determined by them.",
                "Add control points off that line, spread over the whole image.")
    check_cancelled(progress)
    h_range = (float(np.min(h)), float(np.max(h))) if np.ptp(h) > 0 else (float(h[0]) - 1.0, float(h[0]) + 1.0)
    rpc, lam_c, lam_r, iters = _solve_rpc(lon, lat, h, col, row, degree, regularisation, h_range=h_range,
                                          source=f"fitted to {n} GCPs")
    progress(0.8)
    pc, pr = rpc.project(lon, lat, h)
    fit_set = FitSet("GCPs (fit)", pc - col, pr - row, col=col, row=row, h=h)
    check_set = None
    if check is not None:
        c_arrays = [np.asarray(v, np.float64).ravel() for v in check]
        pc, pr = rpc.project(c_arrays[0], c_arrays[1], c_arrays[2])
        check_set = FitSet("check points", pc - c_arrays[3], pr - c_arrays[4], col=c_arrays[3], row=c_arrays[4],
                           h=c_arrays[2])
    report = FitReport(
        degree=degree, regularisation=str(regularisation), weight_col=lam_c, weight_row=lam_r,
        iterations=iters, n_unknowns=2 * (2 * n_terms(degree) - 1), fit=fit_set, check=check_set,
        h_min=h_range[0], h_max=h_range[1], seconds=time.perf_counter() - start,
    )
    if np.ptp(h) == 0:
        report.notes.append("All GCPs have the same height: the RPC's height terms are not determined by them.")
    progress(1.0)
    return rpc, report


def scene_height_range(model, dem, window=None, margin_m: float = 50.0, image_size=None, samples: int = 200):
    """Heights (m, ellipsoidal) of a DEM under an image (or a window), widened by a margin.

    The DEM is sampled on a ``samples`` x ``samples`` lon/lat grid over the bounding box of
    the window's footprint (its corners localised at the DEM's lowest and highest heights);
    a sample counts when the ground point it describes -- (lon, lat, DEM height) -- projects
    into the window, i.e. only terrain the image sees sets the range, not the rest of the box.

    Returns:
        (h_min, h_max, covered): the range and the fraction of a 25 x 25 grid of window pixels
        whose line of sight (at the DEM's mid height) meets a valid DEM cell.
    Raises:
        NoOverlapError when the DEM does not cover the footprint at all.
    """
    from ..errors import NoOverlapError

    size = image_size if image_size is not None else model.image_size
    col_off, row_off, w, h = _parse_window(window, size)
    lo, hi = dem.height_range
    cc, rr = np.meshgrid(np.linspace(col_off, col_off + w, 25), np.linspace(row_off, row_off + h, 25))
    lons, lats = [], []
    for height in (lo, hi):
        lon, lat = model.localise(cc, rr, np.full(cc.shape, float(height)), on_failure="nan")
        lons.append(lon.ravel())
        lats.append(lat.ravel())
    lon_all, lat_all = np.concatenate(lons), np.concatenate(lats)
    lon_mid, lat_mid = model.localise(cc, rr, np.full(cc.shape, 0.5 * (lo + hi)), on_failure="nan")
    at_mid = dem.height(lon_mid, lat_mid)
    covered = float(np.mean(np.isfinite(at_mid)))
    box = (np.nanmin(lon_all), np.nanmax(lon_all), np.nanmin(lat_all), np.nanmax(lat_all))
    glon, glat = np.meshgrid(np.linspace(box[0], box[1], samples), np.linspace(box[2], box[3], samples))
    heights = dem.height(glon, glat)
    valid = np.isfinite(heights)
    seen = np.zeros(heights.shape, bool)
    if valid.any():
        col, row = model.project(glon[valid], glat[valid], heights[valid])
        with np.errstate(invalid="ignore"):
            seen[valid] = (col >= col_off) & (col <= col_off + w) & (row >= row_off) & (row <= row_off + h)
    found = np.concatenate([heights[seen], at_mid[np.isfinite(at_mid)].ravel()])
    if found.size == 0:
        raise NoOverlapError(
            "The DEM does not cover the SAR image's footprint "
            f"(lon {box[0]:.4f}..{box[1]:.4f}, lat {box[2]:.4f}..{box[3]:.4f}).",
            "Use a DEM of the scene's area, or give HEIGHT_MIN and HEIGHT_MAX instead.",
        )
    return float(np.min(found)) - margin_m, float(np.max(found)) + margin_m, covered


def check_fit_accuracy(report: FitReport, max_check_px: float, model=None) -> None:
    """Raise AccuracyError when the check grid's largest residual exceeds ``max_check_px`` (px).

    Where ``model`` is a SAR geometry with discontinuities (ground-range products switching
    polynomial sets), the message names the continuous row spans and the window of the longest.
    """
    if report.check is None:
        return
    stats = report.check.stats()
    if not stats["max_px"] > max_check_px:
        return
    message = (f"The fitted RPC misses the rigorous model by up to {stats['max_px']:.3g} px on the check grid "
               f"(RMS column {stats['rms_col_px']:.3g} px, row {stats['rms_row_px']:.3g} px), more than the limit "
               f"of {max_check_px:g} px; it was not written.")
    jumps = model.discontinuities(report.window) if hasattr(model, "discontinuities") else []
    if jumps:
        spans = model.continuous_spans()
        window = model.longest_span_window(report.window)
        listed = ", ".join(f"{a:.0f}..{b:.0f}" for a, b in spans[:8]) + (" ..." if len(spans) > 8 else "")
        hint = (f"The SAR model jumps by up to {max(j['jump_px'] for j in jumps):.3g} px at {len(jumps)} row(s) "
                f"inside the fitted area, where the product switches ground-range polynomial sets (continuous "
                f"row spans {listed}); one RPC cannot follow that. Fit a window inside one span, e.g. "
                f"WINDOW={','.join(f'{v:.0f}' for v in window)} (the longest).")
    else:
        hint = "Fit a smaller WINDOW or a narrower height range, or raise the limit if this accuracy is enough."
    raise AccuracyError(message, hint)


def height_range_warning(model, h_min: float, h_max: float) -> str | None:
    """A warning when [h_min, h_max] reaches far beyond the terrain heights the product's metadata reports
    (``model.info["terrain_heights_m"]``): RPC accuracy is spent on heights nobody needs."""
    info = getattr(model, "info", None) or {}
    terrain = info.get("terrain_heights_m")
    if not terrain:
        return None
    lo, hi = float(terrain[0]), float(terrain[1])
    if h_min >= lo - TERRAIN_SLACK_M and h_max <= hi + TERRAIN_SLACK_M:
        return None
    source = info.get("terrain_heights_source", "the product's metadata")
    return (f"The height range {h_min:g}..{h_max:g} m reaches far beyond the terrain, {lo:.0f}..{hi:.0f} m "
            f"according to {source}: the RPC spends its accuracy on heights that do not occur. Give a range "
            f"around the terrain (with a margin for buildings), e.g. {lo - 100:.0f}..{hi + 500:.0f} m, or a DEM.")
