"""Dense matching of a rectified pair: the public entry of the SGM engine for rectified images."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..progress import Progress, SubProgress, check_cancelled, ensure_progress
from . import sgm
from .costs import census_cost_rectified
from .filters import finish
from .hierarchy import match_hierarchical
from .sgm import COSTS, DEFAULT_PENALTIES, Workspace

__all__ = ["DEFAULT_PENALTIES", "match_rectified"]



def _check_images(reference, target):
    ref = np.asarray(reference, np.float32)
    tgt = np.asarray(target, np.float32)
    if ref.ndim != 2 or ref.shape != tgt.shape:
        raise InputError(f"match_rectified needs two 2-D images of one size, not {ref.shape} and {tgt.shape}.")
    if not np.isfinite(ref).any() or not np.isfinite(tgt).any():
        raise InputError("An image holds no valid pixel (all NaN).")
    return ref, tgt


def match_rectified(reference, target, d_min: int, d_max: int, *, cost: str = "census", census_window=(7, 7),
                    alpha: float = 0.5, paths: int = 16, p1: int | None = None, p2: int | None = None,
                    p2_gamma: float | None = None, lr_check: bool = True, lr_threshold: float = 1.0,
                    subpixel: bool | str = True, levels: int = 1, min_region_size: int = 0, mi_iterations: int = 3,
                    range_margin: int = 8, progress: Progress | None = None) -> np.ndarray:
    """Disparity of a rectified pair by semi-global matching (float32, NaN where invalid).

    Disparity d pairs reference pixel (col, row) with target pixel (col - d, row) (OpenCV's convention);
    d_min..d_max inclusive.

    Args:
        cost: "census", "mi" (hierarchical mutual information) or "weighted" (alpha MI + (1 - alpha) Census).
        census_window: (rows, cols), odd, at most 65 pixels.
        paths: 8 or 16.
        p1, p2: penalties on the cost scale 0..COST_MAX (default: :data:`DEFAULT_PENALTIES` of the cost).
        p2_gamma: scale of the adaptive P2, a fraction of the reference's robust grey range (0: constant P2;
            default: that of the cost).
        lr_check, lr_threshold: keep pixels whose left and right disparities agree within the threshold (steps).
        subpixel: True or "parabola", "equiangular" (two lines; suits Census), False or "none".
        levels: the hierarchy (coarse to fine, factor 2 each); the MI table and each pixel's range come from
            the coarser level (:mod:`.hierarchy`).
        min_region_size: disparity regions (connected within 1 px) smaller than this are set invalid (0: off).
        mi_iterations: MI rounds on the coarsest level, the first from a random disparity field.
        range_margin: disparities added on either side of the range a coarser level gives a pixel.
    """
    progress = ensure_progress(progress)
    if cost not in COSTS:
        raise InputError(f"Unknown cost {cost!r}.", f"Use one of {', '.join(COSTS)}.")
    d_min, d_max = int(d_min), int(d_max)
    if d_max < d_min:
        raise InputError(f"The disparity range {d_min}..{d_max} is empty.")
    if levels < 1 or levels > 6:
        raise InputError(f"levels = {levels}: use 1 (no hierarchy) to 6.")
    subpixel = sgm.subpixel_method(subpixel)
    ref, tgt = _check_images(reference, target)
    dp1, dp2, dgamma = DEFAULT_PENALTIES[cost]
    p1 = dp1 if p1 is None else int(p1)
    p2 = dp2 if p2 is None else int(p2)
    p2_gamma = dgamma if p2_gamma is None else float(p2_gamma)
    if levels > 1 or cost != "census":
        return match_hierarchical(ref, tgt, d_min, d_max, cost=cost, census_window=census_window, alpha=alpha,
                                  paths=paths, p1=p1, p2=p2, p2_gamma=p2_gamma, lr_check=lr_check,
                                  lr_threshold=lr_threshold, subpixel=subpixel, levels=levels,
                                  min_region_size=min_region_size, mi_iterations=mi_iterations,
                                  range_margin=range_margin, progress=progress)
    n_hyp = d_max - d_min + 1
    ws = Workspace.get()
    volume = ws.array("cost", ref.shape + (n_hyp,), np.uint8)
    census_cost_rectified(ref, tgt, d_min, n_hyp, census_window, out=volume)
    progress(0.2)
    check_cancelled(progress)
    total = sgm.aggregate(volume, ref, paths=paths, p1=p1, p2=p2, p2_gamma=p2_gamma, workspace=ws,
                          progress=SubProgress(progress, 0.2, 0.9))
    check_cancelled(progress)
    return finish(total, d_min, lr_check, lr_threshold, subpixel, min_region_size, ref, tgt)
