"""Automatic tie points between two images with sensor models: optical-optical by SIFT features.

What :func:`feature_tie_points` does:

1. **Features**: SIFT keypoints and descriptors (Lowe 2004, OpenCV's implementation) in both images, on 8-bit
   copies stretched between the 0.5 and 99.5 % quantiles of their valid pixels (no-data masked).
2. **Matches**: each reference descriptor's two nearest target descriptors (L2); a match is kept when the
   nearest is clearly nearer than the second (Lowe's ratio test, ``ratio``) and when the target descriptor's own
   nearest reference descriptor is the same one (mutual).  ``distinctness = 1 - d1 / d2``; ``score`` is the
   cosine similarity of the two descriptors.
3. **The RPC chain**: every reference pixel has its epipolar curve in the target (localise at a height,
   project into the target).  The height where the curve passes nearest the matched target pixel is the
   point's height (:func:`intersect_on_curves`, the intersection of the two lines of sight in image space), and
   the signed distance there is its **across-curve offset**.  A target model with a bias shifts every match
   across the curves by about the same amount (the along-curve part of the bias goes into the height), so the
   offsets are modelled as an affine function of the reference position, fitted by least squares with the
   matches more than ``sigmas`` robust sigmas (1.4826 x MAD, at least ``floor_px``) off rejected, until the set
   is stable; matches whose height falls outside the search range are rejected too.
4. **Spread**: the reference window is cut into ``grid`` x ``grid`` cells and the points taken round-robin, the
   most distinct of each cell first, up to ``max_points``.

Pixel coordinates in and out are GDAL's of the whole images (an OpenCV keypoint at ``(x, y)`` is the pixel
``(x + 0.5, y + 0.5)``); heights are ellipsoidal metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from ..adjustment.block import TiePoints
from ..errors import InputError, InsufficientDataError, SarStereoError
from ..progress import Progress, check_cancelled, ensure_progress
from ..sensor import curve_tangent, localise_on_dem
from .conjugate import suggest_conjugate

__all__ = ["AutoTiePoints", "across_model", "feature_tie_points", "given_tie_points", "intersect_on_curves",
           "structure_candidates",
           "structure_tie_points", "stretch_to_uint8"]

#: quantiles of the valid pixels the 8-bit copies for SIFT are stretched between
STRETCH_QUANTILES = (0.5, 99.5)


@dataclass
class AutoTiePoints:
    """Tie points found automatically: the table ``blockadjustment`` reads, and how they were found.

    ``across_px`` is each point's signed offset from its reference pixel's epipolar curve in the target
    (positive to the right of the curve's direction of rising height, columns right and rows down);
    ``summary`` has the counts of each step and the across-curve model.
    """

    ids: np.ndarray
    ref_col: np.ndarray
    ref_row: np.ndarray
    tgt_col: np.ndarray
    tgt_row: np.ndarray
    h: np.ndarray
    score: np.ndarray
    distinctness: np.ndarray
    across_px: np.ndarray
    method: str = "features"
    summary: dict = field(default_factory=dict)
    enabled: np.ndarray | None = None

    def __post_init__(self):
        if self.enabled is None:
            self.enabled = np.ones(self.ref_col.size, bool)

    def __len__(self) -> int:
        return int(self.ref_col.size)

    def to_tie_points(self):
        """The points as :class:`core.adjustment.block.TiePoints` (their heights included)."""
        return TiePoints(self.ids, self.ref_col, self.ref_row, self.tgt_col, self.tgt_row, h=self.h,
                         enabled=self.enabled)

    def rows(self) -> list[dict]:
        """One dict per point: ``id, ref_col, ref_row, tgt_col, tgt_row, h, score, distinctness, method, enabled``."""
        return [{"id": str(self.ids[k]), "enabled": bool(self.enabled[k]), "ref_col": float(self.ref_col[k]),
                 "ref_row": float(self.ref_row[k]),
                 "tgt_col": float(self.tgt_col[k]), "tgt_row": float(self.tgt_row[k]), "h": float(self.h[k]),
                 "score": float(self.score[k]), "distinctness": float(self.distinctness[k]), "method": self.method}
                for k in range(len(self))]


def stretch_to_uint8(image: np.ndarray, quantiles=STRETCH_QUANTILES) -> tuple[np.ndarray, np.ndarray]:
    """(8-bit copy, mask of valid pixels as 0/255): linear between the quantiles of the finite pixels."""
    img = np.asarray(image, np.float64)
    valid = np.isfinite(img)
    if valid.sum() < 16:
        raise InsufficientDataError("An image has (almost) no valid pixel to find features in.")
    lo, hi = np.percentile(img[valid], quantiles)
    if not hi > lo:
        raise InsufficientDataError("An image is constant: it has no features to match.",
                                    "Check its no-data value and that the window shows the scene.")
    out = np.zeros(img.shape, np.uint8)
    out[valid] = np.round(255.0 * np.clip((img[valid] - lo) / (hi - lo), 0.0, 1.0)).astype(np.uint8)
    return out, (valid * 255).astype(np.uint8)


def intersect_on_curves(ref_model, tgt_model, ref_col, ref_row, tgt_col, tgt_row, h_min: float, h_max: float,
                        iterations: int = 4):
    """``(h, across_px, along_px)`` of each pair: the height where the reference pixel's epipolar curve passes
    nearest the target pixel, the signed across-curve distance there (positive to the right of the direction
    of rising height) and the remaining along-curve distance (0 where the height is inside the range; else the
    distance past the range's end, the height clipped to it).

    Newton steps on the curve's tangent (central differences of 1 m), from the middle of the range; RPC curves
    bend by under a pixel over a scene's heights, so 4 steps reach round-off.  NaN where a model cannot answer.
    """
    rc, rr, tc, tr = (np.asarray(v, np.float64).ravel() for v in (ref_col, ref_row, tgt_col, tgt_row))
    h = np.full(rc.shape, 0.5 * (h_min + h_max))
    for _ in range(iterations):
        c0, r0, uc, ur = curve_tangent(ref_model, tgt_model, rc, rr, h)
        norm2 = uc * uc + ur * ur
        step = ((tc - c0) * uc + (tr - r0) * ur) / np.where(norm2 > 0, norm2, np.nan)
        h = np.clip(h + step, h_min, h_max)
    c0, r0, uc, ur = curve_tangent(ref_model, tgt_model, rc, rr, h)
    norm = np.hypot(uc, ur)
    uc, ur = uc / norm, ur / norm
    dc, dr = tc - c0, tr - r0
    across = dc * (-ur) + dr * uc  # the right-hand normal of (uc, ur) with rows pointing down
    along = dc * uc + dr * ur
    return h, across, along


def across_model(ref_col, ref_row, across, sigmas: float = 3.0, floor_px: float = 0.5, max_rounds: int = 20):
    """Robust affine model of the across-curve offsets over the reference image: ``(coefficients, kept,
    sigma_px)``, ``offset = c0 + c1 (col - col_mean) / scale + c2 (row - row_mean) / scale``.

    Least squares on the kept points; a point is kept when its residual is within ``sigmas`` x
    max(1.4826 x MAD of the residuals, ``floor_px`` / ``sigmas``); repeated until the kept set is stable.
    Fewer than 6 points: a constant offset (the median) instead of the affine.
    """
    x = np.asarray(ref_col, np.float64)
    y = np.asarray(ref_row, np.float64)
    a = np.asarray(across, np.float64)
    n = a.size
    xm, ym = float(np.mean(x)), float(np.mean(y))
    scale = max(float(np.ptp(x)), float(np.ptp(y)), 1.0)
    design = np.column_stack([np.ones(n), (x - xm) / scale, (y - ym) / scale])
    if n < 6:
        design = design[:, :1]
    kept = np.ones(n, bool)
    coef = np.zeros(design.shape[1])
    sigma = float("nan")
    for _ in range(max_rounds):
        if kept.sum() < design.shape[1]:
            break
        if design.shape[1] == 1:
            coef = np.array([np.median(a[kept])])
        else:
            coef, *_ = np.linalg.lstsq(design[kept], a[kept], rcond=None)
        res = a - design @ coef
        sigma = 1.4826 * float(np.median(np.abs(res[kept] - np.median(res[kept]))))
        limit = sigmas * max(sigma, floor_px / sigmas)
        new = np.abs(res) <= limit
        if np.array_equal(new, kept):
            break
        kept = new
    full = np.zeros(3)
    full[:coef.size] = coef
    return {"c0": full[0], "c_col": full[1], "c_row": full[2], "col_mean": xm, "row_mean": ym, "scale": scale}, \
        kept, sigma


def _sift(image, mask, max_features):
    import cv2

    sift = cv2.SIFT_create(nfeatures=int(max_features))
    kp, desc = sift.detectAndCompute(image, mask)
    if desc is None or len(kp) == 0:
        return np.empty((0, 2)), np.empty((0, 128), np.float32)
    return np.array([k.pt for k in kp], np.float64), desc.astype(np.float32)


def _mutual_ratio_matches(d_ref, d_tgt, ratio):
    import cv2

    matcher = cv2.BFMatcher(cv2.NORM_L2)
    fwd = matcher.knnMatch(d_ref, d_tgt, k=2)
    back = matcher.match(d_tgt, d_ref)
    back_best = np.full(len(d_tgt), -1, np.int64)
    for m in back:
        back_best[m.queryIdx] = m.trainIdx
    out = []
    for pair in fwd:
        if len(pair) < 2:
            continue
        m1, m2 = pair
        if m2.distance <= 0 or m1.distance >= ratio * m2.distance:
            continue
        if back_best[m1.trainIdx] != m1.queryIdx:
            continue
        out.append((m1.queryIdx, m1.trainIdx, m1.distance, m2.distance))
    return np.array(out, np.float64).reshape(-1, 4)


def _spread(ref_col, ref_row, distinctness, bounds, grid, max_points):
    """Indices of at most ``max_points`` points, round-robin over ``grid`` x ``grid`` cells, most distinct first."""
    c0, r0, c1, r1 = bounds
    gi = np.clip(((ref_row - r0) / max(r1 - r0, 1e-9) * grid).astype(np.int64), 0, grid - 1)
    gj = np.clip(((ref_col - c0) / max(c1 - c0, 1e-9) * grid).astype(np.int64), 0, grid - 1)
    cell = gi * grid + gj
    order = np.lexsort((-distinctness, cell))
    cells_sorted = cell[order]
    starts = np.searchsorted(cells_sorted, np.arange(grid * grid))
    rank = np.arange(order.size) - starts[cells_sorted]
    by_round = order[np.lexsort((-distinctness[order], rank))]
    return np.sort(by_round[:max_points])


def feature_tie_points(ref_image, tgt_image, ref_model, tgt_model, h_min: float, h_max: float, *,
                       ref_offset=(0, 0), tgt_offset=(0, 0), max_points: int = 200, grid: int = 10,
                       ratio: float = 0.8, sigmas: float = 3.0, floor_px: float = 0.5, max_features: int = 20000,
                       progress: Progress | None = None) -> AutoTiePoints:
    """Tie points of two optical images by SIFT features filtered through the RPC chain (module docstring).

    Args:
        ref_image, tgt_image: 2-D arrays (NaN: no data), windows of the images whose element (0, 0) is the
            whole image's pixel ``ref_offset`` / ``tgt_offset`` (col, row).
        ref_model, tgt_model: sensor models of the whole images (RPCs).
        h_min, h_max: the heights the points may have (m, ellipsoidal).
    Raises:
        InputError: bad arguments.  InsufficientDataError: too few features or matches (says which step).
    """
    progress = ensure_progress(progress)
    if not (math.isfinite(h_min) and math.isfinite(h_max) and h_max > h_min):
        raise InputError(f"The height range {h_min}..{h_max} m is empty.", "Give HEIGHT_MIN < HEIGHT_MAX.")
    if max_points < 1 or grid < 1 or not 0 < ratio < 1:
        raise InputError("MAX_POINTS and the grid must be positive and the ratio between 0 and 1.")
    ref8, ref_mask = stretch_to_uint8(ref_image)
    tgt8, tgt_mask = stretch_to_uint8(tgt_image)
    check_cancelled(progress)
    p_ref, d_ref = _sift(ref8, ref_mask, max_features)
    progress(0.3)
    check_cancelled(progress)
    p_tgt, d_tgt = _sift(tgt8, tgt_mask, max_features)
    progress(0.6)
    summary = {"features_reference": int(len(p_ref)), "features_target": int(len(p_tgt))}
    if len(p_ref) < 3 or len(p_tgt) < 3:
        raise InsufficientDataError(f"Too few features: {len(p_ref)} in the reference, {len(p_tgt)} in the target.",
                                    "Give windows that show the same textured scene (at least a few hundred "
                                    "pixels across).")
    m = _mutual_ratio_matches(d_ref, d_tgt, ratio)
    summary["matches"] = int(len(m))
    check_cancelled(progress)
    if len(m) < 3:
        raise InsufficientDataError(f"Only {len(m)} features match between the images (ratio test {ratio}, mutual).",
                                    "Check that the images overlap and show the same scene; raise the ratio.")
    qi, ti = m[:, 0].astype(np.int64), m[:, 1].astype(np.int64)
    ref_col = p_ref[qi, 0] + 0.5 + ref_offset[0]
    ref_row = p_ref[qi, 1] + 0.5 + ref_offset[1]
    tgt_col = p_tgt[ti, 0] + 0.5 + tgt_offset[0]
    tgt_row = p_tgt[ti, 1] + 0.5 + tgt_offset[1]
    distinct = 1.0 - m[:, 2] / m[:, 3]
    dq, dt = d_ref[qi].astype(np.float64), d_tgt[ti].astype(np.float64)
    score = np.sum(dq * dt, axis=1) / np.maximum(np.linalg.norm(dq, axis=1) * np.linalg.norm(dt, axis=1), 1e-12)
    h, across, along = intersect_on_curves(ref_model, tgt_model, ref_col, ref_row, tgt_col, tgt_row, h_min, h_max)
    progress(0.8)
    ok = np.isfinite(h) & np.isfinite(across) & (np.abs(along) <= max(floor_px, 1.0))
    summary["inside_height_range"] = int(ok.sum())
    if ok.sum() < 3:
        raise InsufficientDataError(f"Of {len(m)} matches only {int(ok.sum())} lie on the epipolar curves within the "
                                    f"height range {h_min:g}..{h_max:g} m.",
                                    "Widen the height range, or check that the images carry their own RPCs.")
    idx = np.nonzero(ok)[0]
    model, kept, sigma = across_model(ref_col[idx], ref_row[idx], across[idx], sigmas=sigmas, floor_px=floor_px)
    idx = idx[kept]
    summary.update({"consistent": int(idx.size), "across_model": model, "across_sigma_px": sigma,
                    "across_median_px": float(np.median(across[idx])) if idx.size else float("nan")})
    if idx.size < 3:
        raise InsufficientDataError(f"Only {idx.size} matches agree on one across-curve offset.",
                                    "The images may not overlap, or the RPCs are off by more than the matches "
                                    "can tell.")
    bounds = (float(ref_col[idx].min()), float(ref_row[idx].min()), float(ref_col[idx].max()),
              float(ref_row[idx].max()))
    pick = idx[_spread(ref_col[idx], ref_row[idx], distinct[idx], bounds, grid, max_points)]
    summary["points"] = int(pick.size)
    progress(1.0)
    return AutoTiePoints(ids=np.array([f"A{k + 1}" for k in range(pick.size)], dtype=object),
                         ref_col=ref_col[pick], ref_row=ref_row[pick], tgt_col=tgt_col[pick], tgt_row=tgt_row[pick],
                         h=h[pick], score=score[pick], distinctness=distinct[pick], across_px=across[pick],
                         summary=summary)


# -- SAR-optical: windows matched with the oriented-gradient structure cost ---------------------------------------

#: the longest side of the copy of the reference the candidates are chosen on (bigger images are block-averaged)
CANDIDATE_MAX_SIDE = 2048


def structure_candidates(image, grid: int, border: int, offset=(0, 0), smooth_px: float = 1.5,
                         integrate_px: float = 8.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reference pixels ``(col, row, strength)`` where the image shows strong two-dimensional structure: in each
    of ``grid`` x ``grid`` cells of the image (less ``border`` px on each side; fewer cells where the image is too
    small for cells of 8 px) the maximum of the smaller
    eigenvalue of the structure tensor (Shi & Tomasi) of the log image (smoothed by ``smooth_px``, the tensor
    integrated over ``integrate_px``), a corner or line crossing rather than an edge or speckle.

    Images with a side over :data:`CANDIDATE_MAX_SIDE` are block-averaged first (the candidates then fall on
    the centres of the blocks).  Cells without a valid pixel give no candidate.
    """
    img = np.asarray(image, np.float64)
    f = max(1, int(math.ceil(max(img.shape) / CANDIDATE_MAX_SIDE)))
    if f > 1:
        rows, cols = img.shape[0] // f * f, img.shape[1] // f * f
        img = img[:rows, :cols].reshape(rows // f, f, cols // f, f).mean(axis=(1, 3))
    valid = np.isfinite(img) & (img > 0)
    if valid.sum() < 16:
        raise InsufficientDataError("The reference window has (almost) no valid pixel to choose tie points in.")
    log = np.where(valid, np.log(np.where(valid, img, 1.0)), np.median(np.log(img[valid])))
    log = ndimage.gaussian_filter(log, smooth_px / f)
    gx, gy = ndimage.sobel(log, 1), ndimage.sobel(log, 0)
    s = max(integrate_px / f, 1.0)
    jxx, jyy, jxy = (ndimage.gaussian_filter(v, s) for v in (gx * gx, gy * gy, gx * gy))
    lam = 0.5 * (jxx + jyy) - np.sqrt(0.25 * (jxx - jyy) ** 2 + jxy ** 2)
    lam[~(ndimage.minimum_filter(valid.astype(np.uint8), size=3) > 0)] = -np.inf
    b = int(math.ceil(border / f))
    h, w = lam.shape
    # a small window: fewer cells (each at least 8 px), down to one
    grid = min(int(grid), max(0, min(h - 2 * b, w - 2 * b) // max(1, int(math.ceil(8 / f)))))
    if grid < 1:
        raise InsufficientDataError(f"The reference window ({w * f} x {h * f} px) is too small for tie points with "
                                    f"a border of {border} px (half the matching window).",
                                    "Give a larger window, or a smaller matching window.")
    out = []
    r_edges = np.linspace(b, h - b, grid + 1).astype(int)
    c_edges = np.linspace(b, w - b, grid + 1).astype(int)
    for i in range(grid):
        for j in range(grid):
            sub = lam[r_edges[i]:r_edges[i + 1], c_edges[j]:c_edges[j + 1]]
            if sub.size == 0 or not np.isfinite(sub).any():
                continue
            k = int(np.argmax(sub))
            ii, jj = divmod(k, sub.shape[1])
            out.append(((c_edges[j] + jj + 0.5) * f + offset[0], (r_edges[i] + ii + 0.5) * f + offset[1], sub[ii, jj]))
    arr = np.array(out, np.float64).reshape(-1, 3)
    return arr[:, 0], arr[:, 1], arr[:, 2]


def structure_tie_points(ref_image, tgt_image, ref_model, tgt_model, *, h_min: float, h_max: float, dem=None,
                         dem_margin: float = 10.0, points=None, ids=None, ref_offset=(0, 0), tgt_offset=(0, 0),
                         ref_size=None, tgt_size=None, max_points: int = 200, grid: int = 12, window: int = 121,
                         margin_px: float = 8.0, method: str = "cfog", min_distinctness: float = 0.2,
                         sigmas: float = 3.0, floor_px: float = 0.5,
                         progress: Progress | None = None) -> AutoTiePoints:
    """Tie points of a SAR (reference) and an optical (target) image: windows matched over a height sweep.

    Each reference point (``points``, an (n, 2) array of reference pixels, or chosen by
    :func:`structure_candidates` on a ``grid`` x ``grid`` grid) is matched by
    :func:`core.matching.conjugate.suggest_conjugate`: a ``window`` x ``window`` reference window mapped into
    the target at one height and shifted over its epipolar curve and ``margin_px`` across it, scored by the
    oriented-gradient structure cost (``method="cfog"``; ``"mi"`` and ``"mi+cfog"`` too).  Shifts along the curve
    are the height sweep: the heights searched are the DEM's under the reference line of sight
    +- ``dem_margin`` (inside ``h_min``..``h_max``), or ``h_min``..``h_max`` without a DEM.  A large window
    mapped at one height matches the ground (buildings' layover, shadows and parallax differ between the
    sensors and average out): the conjugate is the ground's.  With a DEM its height is the DEM's, so ``h`` is
    left NaN (the block adjustment takes the DEM's height, ``summary["h_dem"]``); without, ``h`` is where the
    match meets the curve.  That height on the curves is ``summary["h_matched"]`` either way.

    Kept: matches whose peak is distinct (``distinctness >= min_distinctness``) and whose across-curve offsets
    agree (:func:`across_model`, as for :func:`feature_tie_points`).
    """

    progress = ensure_progress(progress)
    if not (math.isfinite(h_min) and math.isfinite(h_max) and h_max > h_min):
        raise InputError(f"The height range {h_min}..{h_max} m is empty.", "Give HEIGHT_MIN < HEIGHT_MAX or a DEM.")
    if max_points < 1 or grid < 1 or window < 9 or margin_px < 0:
        raise InputError("MAX_POINTS, the grid and the margin must be positive and the window at least 9 px.")
    window = int(window) | 1
    summary: dict = {"method": method, "window_px": window, "margin_px": float(margin_px)}
    if points is None:
        arr = ref_image if not callable(ref_image) else None
        if arr is None:
            raise InputError("Without POINTS the reference image must be given as an array.")
        col, row, _ = structure_candidates(arr, grid, window // 2 + 2, offset=ref_offset)
        pid = np.array([f"S{k + 1}" for k in range(col.size)], dtype=object)
    else:
        pts = np.asarray(points, np.float64).reshape(-1, 2)
        col, row = pts[:, 0].copy(), pts[:, 1].copy()
        pid = np.asarray(ids, dtype=object) if ids is not None else \
            np.array([str(k + 1) for k in range(col.size)], dtype=object)
    summary["candidates"] = int(col.size)
    if col.size == 0:
        raise InsufficientDataError("No reference point to match.")
    lo_r, hi_r = ref_model.height_range
    lo_t, hi_t = tgt_model.height_range
    lo_all, hi_all = max(h_min, lo_r, lo_t), min(h_max, hi_r, hi_t)
    if dem is not None:
        _, _, h_dem = localise_on_dem(ref_model, col, row, dem, on_failure="nan")
    else:
        h_dem = np.full(col.size, np.nan)
    found = np.full((col.size, 5), np.nan)  # col, row, h on the curve, score, distinctness
    failures: dict[str, int] = {}
    for k in range(col.size):
        check_cancelled(progress)
        if math.isfinite(h_dem[k]):
            lo, hi = max(lo_all, h_dem[k] - dem_margin), min(hi_all, h_dem[k] + dem_margin)
        else:
            lo, hi = lo_all, hi_all
        if not hi > lo:
            failures["height outside the models' range"] = failures.get("height outside the models' range", 0) + 1
            continue
        try:
            s = suggest_conjugate(ref_image, tgt_image, ref_model, tgt_model, col[k], row[k], lo, hi, window=window,
                                  margin_px=margin_px, method=method, ref_offset=ref_offset, tgt_offset=tgt_offset,
                                  ref_size=ref_size, tgt_size=tgt_size, keep_surface=False, check_heights=False)
        except SarStereoError as exc:
            failures[type(exc).__name__] = failures.get(type(exc).__name__, 0) + 1
            continue
        found[k] = (s.col, s.row, s.h, s.score, s.distinctness)
        progress(0.9 * (k + 1) / col.size)
    summary["matched"] = int(np.isfinite(found[:, 0]).sum())
    summary["failures"] = failures
    ok = np.isfinite(found[:, 0]) & (found[:, 4] >= min_distinctness)
    summary["distinct"] = int(ok.sum())
    if ok.sum() < 3:
        raise InsufficientDataError(
            f"Of {col.size} reference points only {int(ok.sum())} found a distinct match in the target.",
            "Check that the images overlap over the heights given (or the DEM), widen MARGIN, or give a larger "
            "window.")
    idx = np.nonzero(ok)[0]
    h_m, across, _ = intersect_on_curves(ref_model, tgt_model, col[idx], row[idx], found[idx, 0], found[idx, 1],
                                         lo_all, hi_all)
    fin = np.isfinite(across)
    idx, h_m, across = idx[fin], h_m[fin], across[fin]
    model, kept, sigma = across_model(col[idx], row[idx], across, sigmas=sigmas, floor_px=floor_px)
    idx, h_m, across = idx[kept], h_m[kept], across[kept]
    summary.update({"consistent": int(idx.size), "across_model": model, "across_sigma_px": sigma,
                    "across_median_px": float(np.median(across)) if idx.size else float("nan")})
    if idx.size < 3:
        raise InsufficientDataError(f"Only {idx.size} matches agree on one across-curve offset.",
                                    "The images may not overlap, or the target's RPC is off by more than MARGIN.")
    if idx.size > max_points:
        bounds = (float(col[idx].min()), float(row[idx].min()), float(col[idx].max()), float(row[idx].max()))
        sel = _spread(col[idx], row[idx], found[idx, 4], bounds, grid, max_points)
        idx, h_m, across = idx[sel], h_m[sel], across[sel]
    # with a DEM the windows matched the ground at the DEM's height: h is left to the DEM (blockadjustment takes
    # it there, as a "DEM" height whose accuracy it may be given); without, h is where the match meets the curve
    h = np.where(np.isfinite(h_dem[idx]), np.nan, h_m)
    summary["points"] = int(idx.size)
    summary["h_matched"] = h_m
    summary["h_dem"] = h_dem[idx]
    summary["heights_from"] = "DEM (h left empty)" if dem is not None else "matching"
    progress(1.0)
    return AutoTiePoints(ids=pid[idx], ref_col=col[idx], ref_row=row[idx], tgt_col=found[idx, 0],
                         tgt_row=found[idx, 1], h=h, score=found[idx, 3], distinctness=found[idx, 4],
                         across_px=across, method="structure", summary=summary)


def given_tie_points(tie_points, ref_model, tgt_model, h_min: float, h_max: float) -> AutoTiePoints:
    """Tie points measured elsewhere (a :class:`core.adjustment.block.TiePoints`), checked against the RPC chain:
    each point's height on the curves and across-curve offset (``summary["h_matched"]``, ``across_px``) and the
    robust across model, as for the automatic points; the points themselves (ids, pixels, heights -- NaN stays
    NaN --, enabled flags) are passed on unchanged, ``score`` and ``distinctness`` NaN, method ``given``."""
    tp = tie_points
    if len(tp) == 0:
        raise InsufficientDataError("The given tie point table is empty.")
    h_m, across, _ = intersect_on_curves(ref_model, tgt_model, tp.ref_col, tp.ref_row, tp.tgt_col, tp.tgt_row,
                                         h_min, h_max)
    summary = {"given": len(tp), "h_matched": h_m}
    ok = np.isfinite(across) & tp.enabled
    if ok.sum() >= 1:
        model, kept, sigma = across_model(tp.ref_col[ok], tp.ref_row[ok], across[ok])
        summary.update({"consistent": int(kept.sum()), "across_model": model, "across_sigma_px": sigma,
                        "across_median_px": float(np.median(across[ok]))})
    nan = np.full(len(tp), np.nan)
    return AutoTiePoints(ids=tp.ids.copy(), ref_col=tp.ref_col.copy(), ref_row=tp.ref_row.copy(),
                         tgt_col=tp.tgt_col.copy(), tgt_row=tp.tgt_row.copy(), h=tp.h.copy(), score=nan,
                         distinctness=nan.copy(), across_px=across, method="given", summary=summary,
                         enabled=tp.enabled.copy())
