"""Matching costs on a volume indexed by pixel and hypothesis, uint8 in 0..COST_MAX.

* **Census** (Zabih & Woodfill): each pixel's bit string says which neighbours of its window are
  darker than it; the cost of a hypothesis is the Hamming distance of the reference's string and
  the target's, scaled to 0..COST_MAX.  It is invariant to any monotonic radiometric change, so
  it copes with a non-linear transfer between the images (not with an inverted contrast).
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

__all__ = ["census", "census_cost_rectified", "combine_costs"]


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
        codes, valid, number of bits.
    """
    wr, wc = _window(window)
    img = np.ascontiguousarray(image, np.float32)
    if img.ndim != 2:
        raise InputError(f"Census needs a 2-D image, not {img.shape}.")
    ok = np.isfinite(img) if valid is None else (np.asarray(valid, bool) & np.isfinite(img))
    codes = np.empty(img.shape, np.uint64)
    with PARALLEL_LOCK:
        _kernels.census_transform(np.where(ok, img, 0.0).astype(np.float32), wr // 2, wc // 2, codes)
    # valid: the whole window inside the image and valid
    out_valid = ndimage.minimum_filter(ok.astype(np.uint8), size=(wr, wc), mode="constant", cval=0).astype(bool)
    return codes, out_valid, wr * wc - 1


def census_cost_rectified(reference: np.ndarray, target: np.ndarray, d_min: int, n_hyp: int, window=(7, 7),
                          out: np.ndarray | None = None) -> np.ndarray:
    """(rows, cols, n_hyp) uint8 Census costs of a rectified pair, hypothesis k = disparity d_min + k."""
    if reference.shape != target.shape:
        raise InputError(f"The images differ in size: {reference.shape} and {target.shape}.")
    rc, rv, bits = census(reference, window)
    tc, tv, _ = census(target, window)
    if out is None:
        out = np.empty(reference.shape + (int(n_hyp),), np.uint8)
    tgt_bad_rev = np.ascontiguousarray(np.where(tv, 0, COST_MAX).astype(np.uint8)[:, ::-1])
    with PARALLEL_LOCK:
        _kernels.census_cost_rectified(rc, rv, np.ascontiguousarray(tc[:, ::-1]), tgt_bad_rev, int(d_min),
                                       int(round(COST_MAX / bits * 65536)), COST_MAX, out)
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
