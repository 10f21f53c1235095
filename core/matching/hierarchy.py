"""Coarse-to-fine matching of a rectified pair: hierarchical mutual information, narrowed ranges.

Hirschmueller (2008), as the paper uses it: the images are halved ``levels - 1`` times; the
coarsest level is matched over the whole (scaled) range -- with MI, first from a random disparity
field, re-estimating the MI table from each result ``mi_iterations`` times -- and every finer
level then takes from the coarser result, doubled and enlarged:

* the MI table (joint histogram of the pixels it pairs), and
* each pixel's hypothesis range: the minimum and maximum of the coarser disparities in its
  neighbourhood (``RANGE_WINDOW`` pixels), widened by ``range_margin``; hypotheses outside cost
  COST_MAX, and the volume spans only the envelope of all pixels' ranges.  Where the coarser
  level left an invalid disparity nearby, the pixel keeps the whole range.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from .._jit import PARALLEL_LOCK
from ..errors import InputError
from ..progress import SubProgress, check_cancelled, ensure_progress
from . import _kernels, sgm
from .costs import census_cost_rectified, combine_costs
from .filters import finish
from .mi import Quantiser, joint_histogram, mi_cost_rectified, mi_table, random_correspondences, rectified_pairs
from .sgm import COST_MAX, Workspace

__all__ = ["RANGE_WINDOW", "downsample", "match_hierarchical", "pixel_ranges"]

#: side (pixels of the finer level) of the neighbourhood whose coarser disparities bound a pixel's range
RANGE_WINDOW = 15


def downsample(image: np.ndarray) -> np.ndarray:
    """Half the size (rounded up): the mean of the valid pixels of each 2 x 2 block (NaN where none)."""
    img = np.asarray(image, np.float32)
    rows, cols = img.shape
    pad = np.full((rows + rows % 2, cols + cols % 2), np.nan, np.float32)
    pad[:rows, :cols] = img
    blocks = pad.reshape(pad.shape[0] // 2, 2, pad.shape[1] // 2, 2)
    ok = np.isfinite(blocks)
    count = ok.sum(axis=(1, 3))
    total = np.where(ok, blocks, 0.0).sum(axis=(1, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan).astype(np.float32)


def upsample_disparity(disparity: np.ndarray, shape) -> np.ndarray:
    """A coarser level's disparity at the finer level: doubled, each value repeated over its 2 x 2 block."""
    up = np.repeat(np.repeat(disparity * 2.0, 2, axis=0), 2, axis=1)
    return np.ascontiguousarray(up[: shape[0], : shape[1]], np.float32)


def pixel_ranges(prior: np.ndarray, d_min: int, d_max: int, margin: int, window: int = RANGE_WINDOW):
    """Each pixel's hypothesis range from a prior disparity field (NaN: unknown).

    Returns (env_min, env_max, low, high): the envelope of all ranges, clipped to d_min..d_max, and the per-pixel
    bounds (int32 disparities); pixels with an unknown prior anywhere in their window (occlusions, mismatches the
    left-right check caught) get the whole d_min..d_max.
    """
    finite = np.isfinite(prior)
    lo = ndimage.minimum_filter(np.where(finite, prior, -np.inf), size=window, mode="nearest")
    hi = ndimage.maximum_filter(np.where(finite, prior, np.inf), size=window, mode="nearest")
    known = np.isfinite(lo) & np.isfinite(hi)
    low = np.where(known, np.floor(lo) - margin, d_min)
    high = np.where(known, np.ceil(hi) + margin, d_max)
    low = np.clip(low, d_min, d_max).astype(np.int32)
    high = np.clip(high, d_min, d_max).astype(np.int32)
    return int(low.min()), int(high.max()), low, high


def _level_cost(ref, tgt, qref, qtgt, d_lo, n_hyp, cost, census_window, alpha, correspondences, ws):
    volume = ws.array("cost", ref.shape + (n_hyp,), np.uint8)
    if cost == "census":
        return census_cost_rectified(ref, tgt, d_lo, n_hyp, census_window, out=volume), None
    lref, ltgt = qref(ref), qtgt(tgt)
    table = mi_table(joint_histogram(*rectified_pairs(lref, ltgt, correspondences), bins=qref.bins))
    if cost == "mi":
        return mi_cost_rectified(lref, ltgt, d_lo, n_hyp, table, out=volume), table
    mi = mi_cost_rectified(lref, ltgt, d_lo, n_hyp, table, out=ws.array("cost2", volume.shape, np.uint8))
    cen = census_cost_rectified(ref, tgt, d_lo, n_hyp, census_window, out=volume)
    return combine_costs(mi, cen, alpha, out=volume), table


def match_hierarchical(ref, tgt, d_min: int, d_max: int, *, cost: str, census_window, alpha: float, paths: int,
                       p1: int, p2: int, p2_gamma: float, lr_check: bool, lr_threshold: float, subpixel,
                       levels: int, min_region_size: int, mi_iterations: int = 3, range_margin: int = 8,
                       range_window: int = RANGE_WINDOW, seed: int = 0, progress=None,
                       diagnostics: list | None = None) -> np.ndarray:
    """The hierarchical match behind :func:`.rectified.match_rectified` (same arguments; see the module).

    ``diagnostics``, where given, gets one dict per matched level and iteration (level, scale, range, hypotheses,
    valid fraction, MI sample size).
    """
    progress = ensure_progress(progress)
    if mi_iterations < 1:
        raise InputError(f"mi_iterations = {mi_iterations}: use at least 1.")
    pyramid = [(ref, tgt)]
    for _ in range(levels - 1):
        a, b = pyramid[-1]
        if min(a.shape) < 16:
            break
        pyramid.append((downsample(a), downsample(b)))
    n_levels = len(pyramid)
    qref = Quantiser.of(ref) if cost != "census" else None
    qtgt = Quantiser.of(tgt) if cost != "census" else None
    # work of each level ~ pixels x hypotheses: 8^-level of the finest; the coarsest runs mi_iterations times
    runs = [(lvl, it) for lvl in range(n_levels - 1, -1, -1)
            for it in range(mi_iterations if (lvl == n_levels - 1 and cost != "census") else 1)]
    weights = np.array([8.0 ** -lvl for lvl, _ in runs])
    bounds = np.concatenate([[0.0], np.cumsum(weights) / weights.sum()])
    ws = Workspace.get()
    prior = None  # the coarser level's disparity at this level: bounds each pixel's range
    pairs = None  # the disparity the MI table is estimated from
    disparity = None
    for i, (lvl, it) in enumerate(runs):
        check_cancelled(progress)
        sub = SubProgress(progress, bounds[i], bounds[i + 1])
        a, b = pyramid[lvl]
        scale = 2 ** lvl
        lo_l, hi_l = math.floor(d_min / scale), math.ceil(d_max / scale)
        last = i == len(runs) - 1
        if prior is None:
            env_lo, env_hi, low, high = lo_l, hi_l, None, None
        else:
            env_lo, env_hi, low, high = pixel_ranges(prior, lo_l, hi_l, range_margin, range_window)
        if cost != "census" and pairs is None:
            pairs = random_correspondences(a.shape, lo_l, hi_l, seed)
        n_hyp = env_hi - env_lo + 1
        volume, table = _level_cost(a, b, qref, qtgt, env_lo, n_hyp, cost, census_window, alpha, pairs, ws)
        if low is not None:
            with PARALLEL_LOCK:
                _kernels.restrict_range(volume, (low - env_lo).astype(np.int32), (high - env_lo).astype(np.int32),
                                        COST_MAX)
        sub(0.2)
        total = sgm.aggregate(volume, a, paths=paths, p1=p1, p2=p2, p2_gamma=p2_gamma, workspace=ws,
                              progress=SubProgress(sub, 0.2, 0.9))
        check_cancelled(progress)
        # intermediate results always pass the left-right check: they feed the MI table and the ranges
        disparity = finish(total, env_lo, lr_check or not last, lr_threshold, subpixel if last else False,
                           min_region_size if last else 0, a, b)
        if diagnostics is not None:
            diagnostics.append({"level": lvl, "iteration": it, "scale": scale, "d_range": (env_lo, env_hi),
                                "hypotheses": n_hyp, "valid": float(np.isfinite(disparity).mean()),
                                "mi_pairs": None if table is None else table.n_pairs})
        sub(1.0)
        if not last:
            nxt = runs[i + 1][0]
            if nxt == lvl:  # another MI iteration on this level: same ranges, new table
                pairs = disparity
            else:
                prior = upsample_disparity(disparity, pyramid[nxt][0].shape)
                pairs = prior
    progress(1.0)
    return disparity
