"""Matching costs on a volume indexed by pixel and hypothesis, uint8 in 0..COST_MAX.

* **Census** (Zabih & Woodfill): each pixel's bit string says which neighbours of its window are
  darker than it; the cost of a hypothesis is the Hamming distance of the reference's string and
  the target's, the 8 nearest neighbours' bits weighted :data:`CENSUS_CENTRE_WEIGHT` times (against
  edge fattening), scaled to 0..COST_MAX; beyond the image's edge its edge pixels repeat.  It is
  invariant to any monotonic radiometric change, so it copes with a non-linear transfer between the
  images (not with an inverted contrast).
* **Mutual information** (Hirschmueller 2008): see :mod:`.mi`.
* their **weighted sum** ``alpha * MI + (1 - alpha) * Census`` (both on 0..COST_MAX).

Here the target of a rectified pair (hypothesis k = disparity d_min + k, target column
``col - d``: :func:`census_cost_rectified`); the height sweep along epipolar curves samples the
target along each pixel's curve and computes the same costs in its bands (:mod:`.band`).
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from .._jit import PARALLEL_LOCK
from ..errors import InputError
from . import _kernels
from .sgm import COST_MAX

__all__ = ["CENSUS_CENTRE_WEIGHT", "census", "census_cost_rectified", "census_weighting", "combine_costs"]

#: the weight of a Census bit of the 8 nearest neighbours (against 1 for the rest of the window) in the Hamming
#: distance.  A plain 7 x 7 window lets its outer rings decide at a depth edge, so the nearer surface spreads
#: over the farther one (edge fattening); 3 x for the nearest neighbours (8 x 3 + 40 = 64) keeps the window's
#: robustness on texture and puts more of the edges where they are.  Measured on the synthetic pairs (bad %,
#: 16 paths + LR, with the image's edge pixels repeated beyond it; ``tests/core/test_matching.py``), weights
#: 1 / 3 / 7: city, same radiometry 3.04 / 2.63 / 2.49; smooth, non-linear 0.53 / 0.68 / 0.99; steps 1.22 /
#: 1.11 / 1.05; the smooth pair 0.13 / 0.20 / 0.30.
CENSUS_CENTRE_WEIGHT = 3


def _window(window) -> tuple[int, int]:
    try:
        rows, cols = (int(v) for v in window)
    except (TypeError, ValueError) as err:
        raise InputError(f"The Census window must be (rows, cols), not {window!r}.") from err
    if rows < 1 or cols < 1 or rows % 2 == 0 or cols % 2 == 0 or rows * cols - 1 > 64:
        raise InputError(f"The Census window {rows} x {cols} must have odd sides and at most 65 pixels "
                         "(64 bits), e.g. 7 x 7 or 9 x 7.")
    return rows, cols


def census(image: np.ndarray, window=(7, 7), valid: np.ndarray | None = None):
    """Census codes (uint64, (rows, cols)) and their validity (bool) of an image (NaN: invalid).

    Args:
        window: (rows, cols) of the window, odd, at most 65 pixels.
    Returns:
        codes, valid, number of bits.  Beyond the image's edge the edge pixels repeat (a window that leaves the
        image stays valid); a window that holds an invalid pixel is invalid.
    """
    wr, wc = _window(window)
    img = np.ascontiguousarray(image, np.float32)
    if img.ndim != 2:
        raise InputError(f"Census needs a 2-D image, not {img.shape}.")
    ok = np.isfinite(img) if valid is None else (np.asarray(valid, bool) & np.isfinite(img))
    hr, hc = wr // 2, wc // 2
    # beyond the image's edge its edge pixels repeat (as OpenCV's matchers do): a window that leaves the image
    # compares the centre with the nearest pixels inside it, instead of making the pixel invalid
    padded = np.pad(np.where(ok, img, 0.0).astype(np.float32), ((hr, hr), (hc, hc)), mode="edge")
    codes = np.empty(padded.shape, np.uint64)
    with PARALLEL_LOCK:
        _kernels.census_transform(padded, hr, hc, codes)
    codes = np.ascontiguousarray(codes[hr:hr + img.shape[0], hc:hc + img.shape[1]])
    # valid: the whole window valid (an invalid pixel inside the image makes every window holding it invalid)
    out_valid = ndimage.minimum_filter(ok.astype(np.uint8), size=(wr, wc), mode="nearest").astype(bool)
    return codes, out_valid, wr * wc - 1


def census_weighting(window, centre_weight: int = CENSUS_CENTRE_WEIGHT) -> tuple[int, int, int]:
    """(mask of the code's bits of the 8 nearest neighbours, their extra weight, the distance's maximum) of the
    Census window: the weighted Hamming distance is ``popcount(x) + extra * popcount(x & mask)`` (bit order of
    :func:`census`: the window row by row, the centre left out)."""
    wr, wc = _window(window)
    mask, bit = 0, 0
    for dr in range(-(wr // 2), wr // 2 + 1):
        for dc in range(-(wc // 2), wc // 2 + 1):
            if dr == 0 and dc == 0:
                continue
            if abs(dr) <= 1 and abs(dc) <= 1:
                mask |= 1 << bit
            bit += 1
    extra = int(centre_weight) - 1
    if extra < 0:
        raise InputError(f"The Census centre weight {centre_weight} must be at least 1.")
    return mask, extra, bit + extra * bin(mask).count("1")


def census_scale16(total: int) -> int:
    """The factor (1/65536) that maps a distance of 0..total onto 0..COST_MAX."""
    return int(round(COST_MAX / total * 65536))


def census_cost_rectified(reference: np.ndarray, target: np.ndarray, d_min: int, n_hyp: int, window=(7, 7),
                          out: np.ndarray | None = None) -> np.ndarray:
    """(rows, cols, n_hyp) uint8 Census costs of a rectified pair, hypothesis k = disparity d_min + k."""
    if reference.shape != target.shape:
        raise InputError(f"The images differ in size: {reference.shape} and {target.shape}.")
    rc, rv, _ = census(reference, window)
    tc, tv, _ = census(target, window)
    mask, extra, total = census_weighting(window)
    if out is None:
        out = np.empty(reference.shape + (int(n_hyp),), np.uint8)
    tgt_bad_rev = np.ascontiguousarray(np.where(tv, 0, COST_MAX).astype(np.uint8)[:, ::-1])
    with PARALLEL_LOCK:
        _kernels.census_cost_rectified(rc, rv, np.ascontiguousarray(tc[:, ::-1]), tgt_bad_rev, int(d_min),
                                       np.uint64(mask), int(extra), census_scale16(total), COST_MAX, out)
    return out


def combine_costs(mi_cost: np.ndarray, census_cost: np.ndarray, alpha: float, out: np.ndarray | None = None
                  ) -> np.ndarray:
    """``alpha * MI + (1 - alpha) * Census``, both on 0..COST_MAX, in integers (alpha in 1/256 steps, rounded);
    ``out`` may be either input."""
    if not 0.0 <= alpha <= 1.0:
        raise InputError(f"The weight alpha = {alpha} must lie in 0..1.")
    if mi_cost.shape != census_cost.shape:
        raise InputError(f"The cost volumes differ in shape: {mi_cost.shape} and {census_cost.shape}.")
    if out is None:
        out = np.empty(mi_cost.shape, np.uint8)
    with PARALLEL_LOCK:
        _kernels.blend_costs(mi_cost, census_cost, int(round(alpha * 256)), out)
    return out
