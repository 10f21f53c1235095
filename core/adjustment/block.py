"""SAR-optical block adjustment: the target (optical) model corrected to the reference (SAR) one.

The paper's formulation (Section "SAR-Optical Multi-Sensor Block Adjustment",
equations BA, iRPCa/b, RPCa1/b1, ba.a-ba.b2): each tie point's reference pixel is
localised with the reference model at its height (its own ``h``, else the DEM
under the reference line of sight, else a constant height: eq. iRPCa/b), the
ground point is projected with the target model (eq. RPCa1/b1) to ``(c_ou,
r_ou)``, and the observed target pixel ``(x_o, y_o)`` gives two equations

    x_o = c_ou + dx(x_o, y_o) + v_x,    y_o = r_ou + dy(x_o, y_o) + v_y

linear in the correction's coefficients (:mod:`.bias`).  They are solved by least
squares; tie points whose residual exceeds a threshold (``sigmas`` times a robust
sigma, 1.4826 x the median absolute residual, but at least ``floor_px``) are
rejected one at a time -- the worst first -- and the adjustment repeated; rejected
points whose residual falls back under the threshold are taken in again, until
the set of points is stable (the iterative least squares of Grodecki & Dial).
The reference is not changed (the SAR image's geolocation is the accurate one).

Results as the paper reports them (tables "Block adjustment results" and
"Residuals of the control points for block adjustment validation"): the
coefficients with their standard deviations, per-point residuals, STD, MAD, min,
max and RMS of the residual lengths, the a-posteriori sigma, the points used and
rejected, in the target's pixels and in metres; the reverse residuals in the
reference image (target pixel -> ground with the corrected model -> reference);
and, on independent check points with known heights (eq. BAverify), the residuals
in the reference image before and after the correction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, InsufficientDataError, ValidityError
from ..geodesy import geodetic_to_ecef
from ..progress import Progress, check_cancelled, ensure_progress
from ..sensor import curve_tangent, in_image, localise_on_dem, model_name, require_overlap
from .bias import MODELS, BiasCorrection, CorrectedModel, parameter_names

__all__ = ["AdjustmentResult", "CheckResult", "TiePoints", "adjust", "check_points_residuals", "curve_split",
           "residual_stats"]

#: the fewest tie points each model needs (equations = 2 per point >= unknowns)
MIN_POINTS = {"shift": 1, "shift_drift": 2, "affine": 3}


@dataclass
class TiePoints:
    """Tie points: the same feature in the reference and the target image (GDAL pixel coordinates).

    Attributes:
        ids: (n,) identifiers (strings).
        ref_col, ref_row: (n,) reference (SAR) pixels.
        tgt_col, tgt_row: (n,) target (optical) pixels.
        h: (n,) heights, m ellipsoidal (NaN where unknown: the DEM or a constant height is used).
        enabled: (n,) False for points the user switched off (kept, not used).
    """

    ids: np.ndarray
    ref_col: np.ndarray
    ref_row: np.ndarray
    tgt_col: np.ndarray
    tgt_row: np.ndarray
    h: np.ndarray | None = None
    enabled: np.ndarray | None = None

    def __post_init__(self):
        self.ref_col, self.ref_row, self.tgt_col, self.tgt_row = (
            np.atleast_1d(np.asarray(v, np.float64)).ravel() for v in (self.ref_col, self.ref_row, self.tgt_col,
                                                                        self.tgt_row))
        n = self.ref_col.size
        self.ids = np.array([str(i) for i in (np.arange(1, n + 1) if self.ids is None else self.ids)], dtype=object)
        self.h = np.full(n, np.nan) if self.h is None else np.atleast_1d(np.asarray(self.h, np.float64)).ravel()
        self.enabled = np.ones(n, bool) if self.enabled is None else np.atleast_1d(np.asarray(self.enabled, bool))
        sizes = {a.size for a in (self.ids, self.ref_row, self.tgt_col, self.tgt_row, self.h, self.enabled)}
        if sizes != {n}:
            raise InputError("The tie point columns have different lengths.")
        bad = ~(np.isfinite(self.ref_col) & np.isfinite(self.ref_row) & np.isfinite(self.tgt_col)
                & np.isfinite(self.tgt_row))
        if bad.any():
            raise InputError(f"Tie point(s) {', '.join(self.ids[bad][:10])} have a pixel that is not a number.",
                             "Fill in ref_col, ref_row, tgt_col and tgt_row for every point.")

    def __len__(self) -> int:
        return int(self.ref_col.size)


def residual_stats(dcol, drow) -> dict[str, float]:
    """Statistics of residual vectors (px or m): mean, STD, MAD, min, max, RMS of their lengths, and the RMS
    of each component.  MAD is the median absolute deviation of the lengths from their median."""
    dcol = np.asarray(dcol, np.float64)
    drow = np.asarray(drow, np.float64)
    norm = np.hypot(dcol, drow)
    if norm.size == 0:
        nan = math.nan
        return {"n": 0, "mean": nan, "std": nan, "mad": nan, "min": nan, "max": nan, "rms": nan,
                "rms_col": nan, "rms_row": nan, "mean_col": nan, "mean_row": nan}
    med = float(np.median(norm))
    return {"n": int(norm.size), "mean": float(norm.mean()), "std": float(norm.std()),
            "mad": float(np.median(np.abs(norm - med))), "min": float(norm.min()), "max": float(norm.max()),
            "rms": float(np.sqrt(np.mean(norm ** 2))), "rms_col": float(np.sqrt(np.mean(dcol ** 2))),
            "rms_row": float(np.sqrt(np.mean(drow ** 2))), "mean_col": float(dcol.mean()),
            "mean_row": float(drow.mean())}


@dataclass
class CheckResult:
    """Residuals of independent check points in the reference image (paper eq. BAverify), before and after."""

    ids: np.ndarray
    before_col: np.ndarray
    before_row: np.ndarray
    after_col: np.ndarray
    after_row: np.ndarray
    m_per_px: np.ndarray

    def stats(self, which: str = "after", metres: bool = False) -> dict[str, float]:
        dcol, drow = (self.after_col, self.after_row) if which == "after" else (self.before_col, self.before_row)
        scale = self.m_per_px if metres else 1.0
        return residual_stats(dcol * scale, drow * scale)


@dataclass
class AdjustmentResult:
    """What :func:`adjust` found; residuals are observed minus adjusted, px of the target image."""

    model: str
    correction: BiasCorrection
    parameter_std: np.ndarray
    sigma0_px: float
    tie_points: TiePoints
    heights: np.ndarray
    height_sources: np.ndarray
    dcol: np.ndarray
    drow: np.ndarray
    used: np.ndarray
    rejected: np.ndarray
    threshold_px: float
    iterations: int
    tgt_m_per_px: np.ndarray
    ref_dcol: np.ndarray
    ref_drow: np.ndarray
    ref_m_per_px: np.ndarray
    before_dcol: np.ndarray
    before_drow: np.ndarray
    corrected_model: object = None
    ref_image_size: tuple[int, int] | None = None
    check: CheckResult | None = None
    notes: list[str] = field(default_factory=list)
    #: the bias at the used points' centre split along and across the epipolar curve there (:func:`curve_split`)
    split: dict | None = None
    #: each point's residual length with its leverage taken out, in units of sigma0 (a used point's
    #: observations enter its own fit: its plain residual understates its error by sqrt(1 - leverage))
    standardised: np.ndarray | None = None
    #: the heights the points started from (own h, DEM, constant); ``heights`` are the estimated ones where
    #: ``height_sigma`` (m, each prior's accuracy; NaN: that height held fixed) is set, else the same
    height_prior: np.ndarray | None = None
    height_sigma: np.ndarray | None = None

    @property
    def norm(self) -> np.ndarray:
        return np.hypot(self.dcol, self.drow)

    @property
    def n_used(self) -> int:
        return int(self.used.sum())

    @property
    def n_rejected(self) -> int:
        return int(self.rejected.sum())

    def bias_at_centre(self) -> tuple[float, float]:
        """The target model's bias at the image centre (its projection minus the true position), px."""
        size = self.corrected_model.image_size if self.corrected_model is not None else None
        if size is None:
            return self.correction.bias_at(float(np.mean(self.tie_points.tgt_col)),
                                           float(np.mean(self.tie_points.tgt_row)))
        return self.correction.bias_at(0.5 * size[0], 0.5 * size[1])

    def stats(self, space: str = "target", metres: bool = False, used_only: bool = True) -> dict[str, float]:
        """Residual statistics of the used points: in the target image (the adjustment's own residuals) or
        back in the reference image (target pixel -> ground with the corrected model -> reference)."""
        sel = self.used if used_only else self.tie_points.enabled
        if space == "target":
            dcol, drow, scale = self.dcol, self.drow, self.tgt_m_per_px
        else:
            dcol, drow, scale = self.ref_dcol, self.ref_drow, self.ref_m_per_px
        s = scale[sel] if metres else 1.0
        return residual_stats(dcol[sel] * s, drow[sel] * s)

    def parameters_table(self) -> list[tuple[str, float, float]]:
        """(name, value px, standard deviation px) of the estimated coefficients."""
        return list(zip(parameter_names(self.model), self.correction.parameters, self.parameter_std))


def _metres_per_px(model, col, row, h) -> np.ndarray:
    """Ground distance (m) of a one-pixel step in the image at each point (mean of column and row steps)."""
    lon0, lat0 = model.localise(col, row, h, on_failure="nan")
    lon_c, lat_c = model.localise(col + 1.0, row, h, on_failure="nan")
    lon_r, lat_r = model.localise(col, row + 1.0, h, on_failure="nan")
    p0 = np.stack(geodetic_to_ecef(lon0, lat0, h))
    dc = np.linalg.norm(np.stack(geodetic_to_ecef(lon_c, lat_c, h)) - p0, axis=0)
    dr = np.linalg.norm(np.stack(geodetic_to_ecef(lon_r, lat_r, h)) - p0, axis=0)
    return 0.5 * (dc + dr)


def _design(model: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(2n, u) design matrix of the correction's coefficients at target positions (x, y); rows [dx..., dy...]."""
    n = x.size
    full = np.zeros((2 * n, 6))
    one = np.ones(n)
    full[:n, 0], full[:n, 1], full[:n, 2] = one, x, y
    full[n:, 3], full[n:, 4], full[n:, 5] = one, x, y
    return full[:, list(MODELS[model])]


def _tie_point_heights(tp: TiePoints, ref_model, dem, height):
    """Height of each point: its own h, else the DEM under the reference line of sight, else ``height``."""
    h = tp.h.copy()
    source = np.where(np.isfinite(h), "tie point", "").astype(object)
    todo = ~np.isfinite(h)
    if todo.any() and dem is not None:
        _, _, h_dem = localise_on_dem(ref_model, tp.ref_col[todo], tp.ref_row[todo], dem, on_failure="nan")
        idx = np.nonzero(todo)[0]
        ok = np.isfinite(h_dem)
        h[idx[ok]] = h_dem[ok]
        source[idx[ok]] = "DEM"
        todo = ~np.isfinite(h)
    if todo.any() and height is not None and math.isfinite(float(height)):
        h[todo] = float(height)
        source[todo] = "constant"
        todo = ~np.isfinite(h)
    if todo.any():
        ids = ", ".join(tp.ids[todo][:10])
        raise InputError(f"Tie point(s) {ids} have no height: no h field value, "
                         f"{'the DEM does not cover them' if dem is not None else 'no DEM'}, and no constant height.",
                         "Give a height (HEIGHT, m ellipsoidal) or a DEM, or an h for every tie point.")
    return h, source


def _check_inside(tp: TiePoints, ref_model, tgt_model) -> None:
    for name, model, col, row in (("reference", ref_model, tp.ref_col, tp.ref_row),
                                  ("target", tgt_model, tp.tgt_col, tp.tgt_row)):
        if model.image_size is None:
            continue
        out = ~in_image(model, col, row, margin=0.0)
        if out.any():
            w, h = model.image_size
            raise ValidityError(
                f"Tie point(s) {', '.join(tp.ids[out][:10])} lie outside the {name} image ({w} x {h} px).",
                "Check the tie points' pixel coordinates (GDAL convention: 0,0 is the image's top-left corner) "
                "and that reference and target are not swapped.")


def _solve(a: np.ndarray, obs: np.ndarray):
    """Least squares a p = obs; returns p, residuals (observed minus adjusted: obs - a p), and (a^T a)^-1."""
    ata = a.T @ a
    try:
        q = np.linalg.inv(ata)
    except np.linalg.LinAlgError:
        q = np.linalg.pinv(ata)
    p = q @ (a.T @ obs)
    return p, obs - a @ p, q


def _require_geometry(model: str, tp_x: np.ndarray, tp_y: np.ndarray, ids) -> None:
    """Enough, and well-spread, points for the model (affine: not collinear; drift: not all on one row)."""
    n = tp_x.size
    need = MIN_POINTS[model]
    if n < need:
        raise InsufficientDataError(
            f"{n} tie point(s) cannot determine the {model} correction: it needs at least {need}.",
            "Add tie points, or choose a simpler model (shift needs 1).")
    if model == "affine":
        pts = np.column_stack([tp_x, tp_y])
        spread = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
        if spread.size < 2 or spread[1] < 1e-3 * max(spread[0], 1e-9) or spread[1] < 1.0:
            raise InsufficientDataError(
                f"The {n} tie points used lie on a line in the target image: an affine correction is not "
                "determined by them.", "Add tie points off that line, or choose shift or shift_drift.")
    if model == "shift_drift" and np.ptp(tp_y) < 1.0:
        raise InsufficientDataError("The tie points used all lie on one row: a drift along the rows is not "
                                    "determined by them.", "Add tie points on other rows, or choose shift.")


def curve_split(ref_model, tgt_model, correction: BiasCorrection, cov: np.ndarray | None, model: str,
                ref_col: float, ref_row: float, tgt_col: float, tgt_row: float, h: float) -> dict | None:
    """The correction's bias at a target position split along the reference pixel's epipolar curve there (the
    direction of rising height) and across it.

    Tie points alone determine the across part: an error of their heights moves a point along its curve only.
    The along part rests on the heights: ``px_per_m`` target pixels per metre of height error (the curve's
    slope); ``along_m`` is the along part in metres of height.  ``cov``: the (u, u) covariance of the
    correction's parameters (px^2), propagated to the two parts' standard deviations.  None where the curve has
    no direction (the models cannot carry the pixel).
    """
    _, _, uc, ur = curve_tangent(ref_model, tgt_model, ref_col, ref_row, h)
    d = np.array([float(uc), float(ur)])
    rate = float(np.hypot(*d))
    if not (math.isfinite(rate) and rate > 0):
        return None
    t = d / rate
    normal = np.array([-t[1], t[0]])  # the convention of core.matching.tiepoints: right of rising height
    b = np.array(correction.bias_at(tgt_col, tgt_row))
    out = {"direction": (float(t[0]), float(t[1])), "px_per_m": rate, "across_px": float(b @ normal),
           "along_px": float(b @ t), "along_m": float(b @ t) / rate, "across_std_px": math.nan,
           "along_std_px": math.nan}
    if cov is not None and np.all(np.isfinite(cov)):
        rows = _design(model, np.array([tgt_col]), np.array([tgt_row]))  # (2, u): dx and dy at the point
        cb = rows @ cov @ rows.T
        out["across_std_px"] = float(math.sqrt(max(normal @ cb @ normal, 0.0)))
        out["along_std_px"] = float(math.sqrt(max(t @ cb @ t, 0.0)))
    return out


#: the standard deviation (m) that holds a height fixed when the others are estimated
_FIXED_SIGMA_M = 1e-4


def _height_sigmas(height_sigma, sources) -> np.ndarray | None:
    """Each point's height sigma (m) from ``height_sigma``: None (every height fixed), a number (all), or a dict
    by height source (``"tie point"``, ``"DEM"``, ``"constant"``; a source left out, or None, stays fixed)."""
    if height_sigma is None:
        return None
    if isinstance(height_sigma, dict):
        known = {"tie point", "DEM", "constant"}
        if set(height_sigma) - known:
            raise InputError(f"Unknown height source(s) {sorted(set(height_sigma) - known)}.",
                             "Use 'tie point', 'DEM' and 'constant'.")
        values = {k: v for k, v in height_sigma.items() if v is not None}
        if not values:
            return None
        out = np.array([float(values.get(str(s), np.nan)) for s in sources])
    else:
        out = np.full(len(sources), float(height_sigma))
    bad = np.isfinite(out) & ~(out > 0)
    if bad.any() or np.isinf(out).any():
        raise InputError("A height sigma must be a positive number of metres.",
                         "Give the accuracy of the heights (e.g. 5 m for SRTM), or leave it empty to hold them fixed.")
    return out


def _raw_from_centred(model: str, xm: float, ym: float, scale: float) -> np.ndarray:
    """(u, u) map of the coefficients on centred, scaled positions ((x - xm) / scale) to the raw ones
    (dx = m0 + m1 x + m2 y): m0 = a0 - a1 xm / s - a2 ym / s, m1 = a1 / s, m2 = a2 / s (the same for n)."""
    b = np.array([[1.0, -xm / scale, -ym / scale], [0.0, 1.0 / scale, 0.0], [0.0, 0.0, 1.0 / scale]])
    full = np.zeros((6, 6))
    full[:3, :3], full[3:, 3:] = b, b
    idx = list(MODELS[model])
    return full[np.ix_(idx, idx)]


def adjust(ref_model, tgt_model, tie_points: TiePoints, model: str = "shift", dem=None, height: float | None = None,
           sigmas: float = 3.0, floor_px: float = 1.0, check: TiePoints | None = None, max_iterations: int = 100,
           height_sigma: float | None = None, progress: Progress | None = None) -> AdjustmentResult:
    """Adjust the target model to the reference one with tie points (see the module's text).

    Args:
        ref_model, tgt_model: sensor models (``core.sensor.SensorModel``), e.g. the SAR RPC and the
            optical RPC; their image sizes are used to check the points.
        tie_points: the points; ``enabled`` False ones are carried but not used.
        model: ``"shift"``, ``"shift_drift"`` or ``"affine"``.
        dem: a ``core.io.dem.Dem`` for points without their own height, or None.
        height: a constant height (m, ellipsoidal) for points with neither.
        sigmas, floor_px: the rejection threshold, ``max(sigmas * robust sigma, floor_px)`` on the
            residual length (px).
        check: independent check points with known heights (their ``h`` is required).
        height_sigma: None (default): the points' heights are fixed.  A positive number (m), or a dict of them
            by height source (``"tie point"``, ``"DEM"``, ``"constant"``): each point's height is an unknown too
            (its ground point moves along the reference line of sight), tied to its starting height with that
            standard deviation against 1 px in the images (Grodecki & Dial's formulation with ground points);
            a source without a sigma stays fixed.  The bias along the curves then follows the accurate heights
            (a LiDAR h with 0.3 m outweighs a DEM with 5 m), and the points with only a coarse height give
            mostly the part across the curves.
    Raises:
        InputError/ValidityError: points without height, outside an image; NoOverlapError: the images
        do not overlap over the points' heights; InsufficientDataError: too few or collinear points.
    """
    progress = ensure_progress(progress)
    if model not in MODELS:
        raise InputError(f"Unknown bias model {model!r}.", f"Use one of {', '.join(MODELS)}.")
    tp = tie_points
    if len(tp) == 0 or not tp.enabled.any():
        raise InsufficientDataError("There are no (enabled) tie points.", "Add tie points, or enable some.")
    _check_inside(tp, ref_model, tgt_model)
    h, h_source = _tie_point_heights(tp, ref_model, dem, height)
    enabled_h = h[tp.enabled]
    require_overlap(ref_model, tgt_model, float(enabled_h.min()), float(max(enabled_h.max(), enabled_h.min() + 1.0)),
                    names=("reference", "target"))
    check_cancelled(progress)
    x, y = tp.tgt_col, tp.tgt_row
    n = len(tp)
    sigma_h = _height_sigmas(height_sigma, h_source)
    estimate = sigma_h is not None
    # the priors' weights against 1 px in the images; a height given no sigma stays (all but) fixed
    weight = 1.0 / np.where(np.isfinite(sigma_h), sigma_h, _FIXED_SIGMA_M) ** 2 if estimate else np.zeros(n)
    h_prior = h.copy()
    # the design on centred and scaled target positions (well conditioned for any image size); the raw
    # coefficients (dx = m0 + m1 x + m2 y) and their covariance follow by a linear map
    xm, ym = float(np.mean(x[tp.enabled])), float(np.mean(y[tp.enabled]))
    scale = max(float(np.ptp(x[tp.enabled])), float(np.ptp(y[tp.enabled])), 1.0)
    to_raw = _raw_from_centred(model, xm, ym, scale)

    def design(idx):
        return _design(model, (x[idx] - xm) / scale, (y[idx] - ym) / scale)

    def carry(hh):
        """Reference pixels at heights hh -> target pixels (paper eq. iRPCa/b then RPCa1/b1); NaN where the
        reference cannot localise."""
        lon_, lat_ = ref_model.localise(tp.ref_col, tp.ref_row, hh, on_failure="nan")
        c, r = np.full(n, np.nan), np.full(n, np.nan)
        fine = np.isfinite(lon_) & np.isfinite(lat_)
        if fine.any():
            c[fine], r[fine] = tgt_model.project(lon_[fine], lat_[fine], hh[fine])
        return c, r

    def curve(hh):
        """Projections at heights hh and the curve's tangent there (px per m), for the estimated heights."""
        c, r = carry(hh)
        cp, rp = carry(hh + 0.5)
        cm, rm = carry(hh - 0.5)
        return c, r, cp - cm, rp - rm

    c0, r0 = carry(h_prior)  # at the starting heights: the fixed heights' projections, computed once
    lost = tp.enabled & ~np.isfinite(c0)
    if lost.any():
        raise ValidityError(f"Tie point(s) {', '.join(tp.ids[lost][:10])} cannot be localised with "
                            f"{model_name(ref_model)} at their heights.",
                            "Check their heights against the reference model's height range.")
    progress(0.3)
    before = np.concatenate([x - c0, y - r0])
    all_idx = np.arange(n)

    def fit(sel):
        """Least squares on the points ``sel``: centred parameters, their (u, u) cofactors, residuals of every
        point (at its own estimated height), the heights, and each residual component's redundancy share."""
        idx = np.nonzero(sel)[0]
        k = idx.size
        hh = h_prior.copy()
        for _ in range(6 if estimate else 1):
            c, r, uc, ur = curve(hh) if estimate else (c0, r0, None, None)
            lx, ly = x - c, y - r
            a = design(idx)
            obs = np.concatenate([lx[idx], ly[idx]])
            if estimate:
                m = np.zeros((3 * k, a.shape[1] + k))
                m[:2 * k, :a.shape[1]] = a
                m[np.arange(k), a.shape[1] + np.arange(k)] = uc[idx]
                m[k + np.arange(k), a.shape[1] + np.arange(k)] = ur[idx]
                m[2 * k + np.arange(k), a.shape[1] + np.arange(k)] = np.sqrt(weight[idx])
                obs = np.concatenate([obs, np.sqrt(weight[idx]) * (h_prior[idx] - hh[idx])])
            else:
                m = a
            sol, _, qq = _solve(m, obs)
            pc = sol[:a.shape[1]]
            if not estimate:
                break
            a_all = design(all_idx)
            vx0, vy0 = lx - a_all[:n] @ pc, ly - a_all[n:] @ pc
            dh = (uc * vx0 + ur * vy0 + weight * (h_prior - hh)) / (uc * uc + ur * ur + weight)
            hh = hh + dh
            if np.nanmax(np.abs(dh)) < 1e-4:  # m: the curves bend by far less than a pixel over that
                break
        c, r = carry(hh) if estimate else (c0, r0)
        a_all = design(all_idx)
        vx, vy = x - c - a_all[:n] @ pc, y - r - a_all[n:] @ pc
        # redundancy shares of the used points' image residuals (1 - leverage); unused points: 1
        lev = np.einsum("ij,jk,ik->i", m[:2 * k], qq, m[:2 * k])
        rx, ry = np.ones(n), np.ones(n)
        rx[idx], ry[idx] = np.clip(1.0 - lev[:k], 0.05, 1.0), np.clip(1.0 - lev[k:2 * k], 0.05, 1.0)
        return pc, qq[:a.shape[1], :a.shape[1]], vx, vy, hh, rx, ry

    used = tp.enabled.copy()
    _require_geometry(model, x[used], y[used], tp.ids)
    iterations = 0
    threshold = floor_px
    seen = {used.tobytes()}
    while True:
        check_cancelled(progress)
        iterations += 1
        p, q, vx, vy, hh, rx, ry = fit(used)
        wx, wy = vx / np.sqrt(rx), vy / np.sqrt(ry)  # standardised (up to sigma): leverage taken out
        norm = np.hypot(wx, wy)
        comps = np.concatenate([wx[used], wy[used]])
        sigma_robust = 1.4826 * float(np.median(np.abs(comps))) if comps.size else 0.0
        threshold = max(sigmas * sigma_robust, floor_px)
        over = used & (norm > threshold)
        if over.any() and used.sum() > MIN_POINTS[model]:
            worst = int(np.argmax(np.where(over, norm, -1.0)))
            candidate = used.copy()
            candidate[worst] = False
            try:
                _require_geometry(model, x[candidate], y[candidate], tp.ids)
            except InsufficientDataError:
                break
            used = candidate
            seen.add(used.tobytes())
            if iterations >= max_iterations:
                break
            continue
        else:
            back = tp.enabled & ~used & (norm <= threshold)
            if not back.any():
                break
            used = used | back
        if used.tobytes() in seen or iterations >= max_iterations:  # stable, or back to a set tried before
            break
        seen.add(used.tobytes())
    pc, qc, vx, vy, hh, rx, ry = fit(used)
    progress(0.6)
    p = to_raw @ pc
    q = to_raw @ qc @ to_raw.T
    u = p.size
    redundancy = 2 * int(used.sum()) - u
    v_used = np.concatenate([vx[used], vy[used]])
    h_res = h_prior - hh
    ssq = float(v_used @ v_used) + float(np.sum(weight[used] * h_res[used] ** 2))
    sigma0 = float(np.sqrt(ssq / redundancy)) if redundancy > 0 else math.nan
    p_std = np.sqrt(np.diag(q)) * sigma0 if redundancy > 0 else np.full(u, math.nan)
    h = hh
    correction = BiasCorrection.from_parameters(model, p)
    corrected = CorrectedModel(tgt_model, correction)
    tgt_mpp = _metres_per_px(tgt_model, x, y, h)
    ref_mpp = _metres_per_px(ref_model, tp.ref_col, tp.ref_row, h)
    # reverse residuals: the target pixel through the corrected model to the ground and into the reference
    lon_b, lat_b = corrected.localise(x, y, h, on_failure="nan")
    rc, rr = ref_model.project(lon_b, lat_b, h)
    notes = []
    if redundancy <= 0:
        notes.append(f"{int(used.sum())} tie point(s) for {u} unknowns: no redundancy, so no a-posteriori sigma "
                     "and no check of the points against each other; add tie points.")
    rejected = tp.enabled & ~used
    progress(0.8)
    result = AdjustmentResult(
        model=model, correction=correction, parameter_std=p_std, sigma0_px=sigma0, tie_points=tp, heights=h,
        height_sources=h_source, dcol=vx, drow=vy, used=used, rejected=rejected, threshold_px=float(threshold),
        iterations=iterations, tgt_m_per_px=tgt_mpp, ref_dcol=rc - tp.ref_col, ref_drow=rr - tp.ref_row,
        ref_m_per_px=ref_mpp, before_dcol=before[:n], before_drow=before[n:], corrected_model=corrected,
        ref_image_size=ref_model.image_size, notes=notes,
        standardised=np.hypot(vx / np.sqrt(rx), vy / np.sqrt(ry)) / (sigma0 if sigma0 > 0 else math.nan),
        height_prior=h_prior, height_sigma=sigma_h)
    centre = used if used.any() else tp.enabled
    cov = q * sigma0 ** 2 if redundancy > 0 else None
    result.split = curve_split(ref_model, tgt_model, correction, cov, model, float(np.mean(tp.ref_col[centre])),
                               float(np.mean(tp.ref_row[centre])), float(np.mean(x[centre])),
                               float(np.mean(y[centre])), float(np.mean(h[centre])))
    if result.split is not None and np.any(h_source[used] != "tie point"):
        sp = result.split
        notes.append(f"The bias across the epipolar curves ({sp['across_px']:+.3f} px) is what the tie points "
                     f"alone determine; the part along them ({sp['along_px']:+.3f} px, {sp['along_m']:+.2f} m of "
                     f"height) rests on the points' heights (DEM or constant): each metre they are off moves it by "
                     f"{sp['px_per_m']:.2f} px and the point cloud by that metre.")
    if check is not None:
        result.check = check_points_residuals(ref_model, tgt_model, corrected, check)
    progress(1.0)
    return result


def check_points_residuals(ref_model, tgt_model, corrected_model, check: TiePoints) -> CheckResult:
    """Paper eq. BAverify: each check point's target pixel -> ground at its known height (target model before,
    corrected model after) -> reference image, minus its measured reference pixel."""
    if len(check) == 0:
        raise InsufficientDataError("The check point table is empty.")
    if not np.all(np.isfinite(check.h)):
        bad = ", ".join(check.ids[~np.isfinite(check.h)][:10])
        raise InputError(f"Check point(s) {bad} have no height; check points need their known height h.",
                         "Give every check point its height (field h, m ellipsoidal), e.g. from LiDAR.")
    _check_inside(check, ref_model, tgt_model)
    out = []
    for model in (tgt_model, corrected_model):
        lon, lat = model.localise(check.tgt_col, check.tgt_row, check.h, on_failure="nan")
        c, r = ref_model.project(lon, lat, check.h)
        out.append((c - check.ref_col, r - check.ref_row))
    mpp = _metres_per_px(ref_model, check.ref_col, check.ref_row, check.h)
    return CheckResult(check.ids, out[0][0], out[0][1], out[1][0], out[1][1], mpp)
