"""After the winner-take-all: the left-right check and sub-pixel refinement of a rectified pair's volume,
and the filter of small disparity regions (shared by the rectified engine, its hierarchy and the sweep)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from . import sgm

__all__ = ["finish", "remove_small_regions"]


def finish(total, d_min, lr_check, lr_threshold, subpixel, min_region_size, ref=None, tgt=None) -> np.ndarray:
    """WTA, subpixel, left-right check, region filter and NaN for invalid pixels."""
    frac, best = sgm.select(total, subpixel)
    disparity = frac + np.float32(d_min)
    invalid = np.zeros(best.shape, bool)
    if ref is not None:
        invalid |= ~np.isfinite(ref)
    if lr_check:
        invalid |= ~sgm.lr_consistent(total, frac, d_min, lr_threshold)
    disparity[invalid] = np.nan
    if min_region_size > 0:
        disparity = remove_small_regions(disparity, int(min_region_size))
    return disparity


_INT16_SPAN = 32766  # the fixed-point values 0..32766 (OpenCV's filterSpeckles works on int16; -32768 = none)


def remove_small_regions(disparity: np.ndarray, min_size: int, max_diff: float = 1.0) -> np.ndarray:
    """Invalidate connected regions (4-neighbours within ``max_diff``) of fewer than ``min_size`` pixels.

    OpenCV's filterSpeckles on a fixed-point int16 copy: the values less their minimum, at 1/16 (OpenCV's
    own disparity scale) where their span fits in int16, else at the finest scale that fits (a span of
    more than 2047, e.g. a hypothesis index over 2,100 heights: before, index x 16 overflowed int16 and
    regions merged or split at random).  The neighbour test then holds to 1/scale of a unit.
    """
    import cv2

    finite = np.isfinite(disparity)
    out = disparity.copy()
    if not finite.any():
        return out
    low = float(disparity[finite].min())
    span = float(disparity[finite].max()) - low
    if span > _INT16_SPAN:
        raise InputError(f"The small-region filter takes at most {_INT16_SPAN} disparities or height hypotheses; "
                         f"these span {span:g}.", "Use fewer hypotheses (a larger height step or a narrower range), "
                         "or switch the filter off (MIN_REGION_SIZE = 0).")
    scale = 16.0 if span * 16.0 <= _INT16_SPAN else math.floor(_INT16_SPAN / max(span, 1.0))
    fixed = np.full(disparity.shape, -32768, np.int16)
    fixed[finite] = np.rint((disparity[finite] - low) * scale).astype(np.int16)
    cv2.filterSpeckles(fixed, -32768, int(min_size), int(math.ceil(max_diff * scale)))
    out[fixed == -32768] = np.nan
    return out
