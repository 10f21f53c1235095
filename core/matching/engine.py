"""The engine's entry for a target resampled into the reference geometry per hypothesis.

Where the images are not rectified -- the height sweep along RPC epipolar curves (issue 9's
``core/matching/sweep``) -- hypothesis k of reference pixel p is a ground height, and the target
is resampled at the image position that height projects to: one slice per hypothesis.  This
module turns such slices (a stack, or a callable yielding them one by one so that the stack is
never held) into a cost volume and runs the same aggregation as the rectified pairs:

    result = match_stack(reference, lambda k: slice_k, n_hyp, cost="census")
    result.hypothesis   # float32 (rows, cols): fractional hypothesis index, NaN where invalid

Costs: Census against each slice's Census (the slices absorb rotation and scale between the
sensors), MI from a table (the joint histogram of reference and slice grey levels at a prior
hypothesis map -- the coarser level's -- or, without one, ``mi_iterations`` rounds from a random
map), or their weighted sum.  Per-pixel hypothesis bounds (``k_low``, ``k_high``) restrict the
search as the hierarchy does.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._jit import PARALLEL_LOCK
from ..errors import InputError
from ..progress import SubProgress, check_cancelled, ensure_progress
from . import _kernels, sgm
from .costs import census, combine_costs
from .mi import Quantiser, joint_histogram, mi_table, random_correspondences
from .sgm import COST_MAX, Workspace

__all__ = ["StackMatch", "match_stack"]


@dataclass
class StackMatch:
    """The result of :func:`match_stack`."""

    hypothesis: np.ndarray  #: float32 (rows, cols), fractional hypothesis index, NaN where invalid
    best: np.ndarray  #: int32 (rows, cols), the winning hypothesis index (-1 where invalid)
    cost: np.ndarray  #: uint16 (rows, cols), the winner's aggregated cost


#: the slice level that marks "no target here" in the uint8 level stack
NO_LEVEL = 255


class _Slices:
    """The target slices, read once: Census costs written into a volume as each slice arrives (no stack of
    codes is kept), and for MI the slices' grey levels (uint8, one byte per cell)."""

    def __init__(self, reference, ref_code, ref_valid, bits, target_slices, n_hyp, census_window, census_out,
                 want_levels, target_quantiser, progress):
        if callable(target_slices):
            if n_hyp is None:
                raise InputError("Give n_hyp with a callable of target slices.")
            get: Callable = target_slices
        else:
            stack = np.asarray(target_slices)
            if stack.ndim != 3:
                raise InputError(f"The target stack must be (hypotheses, rows, cols), not {stack.shape}.")
            n_hyp = stack.shape[0]

            def get(k):
                return stack[k]

        self.n_hyp = n = int(n_hyp)
        shape = reference.shape
        self.levels = np.empty((n,) + shape, np.uint8) if want_levels else None
        self.any_target = np.zeros(shape, bool)
        self.quantiser = target_quantiser
        pending = []  # slices seen before the quantiser is known
        scale16 = int(round(COST_MAX / bits * 65536)) if census_out is not None else 0
        for k in range(n):
            if k % 8 == 0:
                check_cancelled(progress)
            sl = np.asarray(get(k), np.float32)
            if sl.shape != shape:
                raise InputError(f"Target slice {k} is {sl.shape}, the reference {shape}.")
            finite = np.isfinite(sl)
            self.any_target |= finite
            if census_out is not None:
                code, ok, _ = census(sl, census_window)
                with PARALLEL_LOCK:
                    _kernels.hamming_cost_slice(ref_code, ref_valid, code, ok, k, scale16, COST_MAX, census_out)
            if want_levels:
                if self.quantiser is None and finite.any():
                    self.quantiser = Quantiser.of(sl)
                    for kk, old in pending:
                        self._store_levels(kk, old)
                    pending = []
                if self.quantiser is None:
                    pending.append((k, sl))
                else:
                    self._store_levels(k, sl)
            progress((k + 1) / n)
        if want_levels and self.quantiser is None:
            raise InputError("No target slice holds a valid pixel.")

    def _store_levels(self, k, sl):
        q = self.quantiser(sl)
        self.levels[k] = np.where(q < 0, NO_LEVEL, q).astype(np.uint8)


def match_stack(reference: np.ndarray, target_slices, n_hyp: int | None = None, *, valid: np.ndarray | None = None,
                cost: str = "census", census_window=(7, 7), alpha: float = 0.5, paths: int = 16,
                p1: int | None = None, p2: int | None = None, p2_gamma: float | None = None,
                subpixel: bool | str = True,
                k_low: np.ndarray | None = None, k_high: np.ndarray | None = None, prior: np.ndarray | None = None,
                mi_iterations: int = 3, target_quantiser: Quantiser | None = None, seed: int = 0,
                progress=None) -> StackMatch:
    """Semi-global matching against a target resampled per hypothesis.

    Args:
        reference: (rows, cols) float image (NaN: invalid).
        target_slices: (n_hyp, rows, cols) array, or a callable ``k -> (rows, cols)`` with ``n_hyp`` given; NaN
            where the target has no pixel for that hypothesis.
        valid: (rows, cols) bool: reference pixels to match (default: its finite pixels).
        cost, census_window, alpha, paths, p1, p2, p2_gamma, subpixel: as :func:`.rectified.match_rectified`.
        k_low, k_high: per-pixel bounds of the hypothesis index (inclusive); outside, hypotheses cost COST_MAX.
        prior: (rows, cols) hypothesis index map (NaN: unknown) the MI table is estimated from; without one MI
            starts from a random map and iterates ``mi_iterations`` times.
        target_quantiser: the grey-level map of the target for MI (default: from the first valid slice).
    """
    from .rectified import COSTS, DEFAULT_PENALTIES

    progress = ensure_progress(progress)
    if cost not in COSTS:
        raise InputError(f"Unknown cost {cost!r}.", f"Use one of {', '.join(COSTS)}.")
    ref = np.asarray(reference, np.float32)
    if ref.ndim != 2:
        raise InputError(f"The reference must be a 2-D image, not {ref.shape}.")
    ok = np.isfinite(ref) if valid is None else (np.asarray(valid, bool) & np.isfinite(ref))
    if not ok.any():
        raise InputError("The reference holds no valid pixel to match.")
    ref = np.where(ok, ref, np.nan).astype(np.float32)
    dp1, dp2, dgamma = DEFAULT_PENALTIES[cost]
    p1 = dp1 if p1 is None else int(p1)
    p2 = dp2 if p2 is None else int(p2)
    p2_gamma = dgamma if p2_gamma is None else float(p2_gamma)
    sgm.check_penalties(p1, p2, p2_gamma)
    want_census = cost in ("census", "weighted")
    want_mi = cost in ("mi", "weighted")
    ws = Workspace.get()
    shape = ref.shape
    if callable(target_slices):
        if n_hyp is None:
            raise InputError("Give n_hyp with a callable of target slices.")
        n = int(n_hyp)
    else:
        target_slices = np.asarray(target_slices)
        if target_slices.ndim != 3:
            raise InputError(f"The target stack must be (hypotheses, rows, cols), not {target_slices.shape}.")
        n = target_slices.shape[0]
    if n < 1:
        raise InputError("No height hypothesis to match.")
    cen = None
    rc = rv = None
    bits = 1
    if want_census:
        rc, rv, bits = census(ref, census_window)
        cen = ws.array("cost" if not want_mi else "cost_census", shape + (n,), np.uint8)
    slices = _Slices(ref, rc, rv, bits, target_slices, n, census_window, cen, want_mi, target_quantiser,
                     SubProgress(progress, 0.0, 0.4))
    check_cancelled(progress)
    ref_levels = Quantiser.of(ref)(ref) if want_mi else None
    rounds = 1 if not want_mi or prior is not None else int(mi_iterations)
    if rounds < 1:
        raise InputError(f"mi_iterations = {mi_iterations}: use at least 1.")
    pairs_map = prior if prior is not None else (random_correspondences(shape, 0, n - 1, seed) if want_mi else None)
    result = None
    for it in range(rounds):
        sub = SubProgress(progress, 0.4 + 0.6 * it / rounds, 0.4 + 0.6 * (it + 1) / rounds)
        if want_mi:
            volume = ws.array("cost", shape + (n,), np.uint8)
            table = mi_table(joint_histogram(*_stack_pairs(ref_levels, slices.levels, pairs_map),
                                             bins=slices.quantiser.bins))
            with PARALLEL_LOCK:
                _kernels.table_cost_levels(ref_levels, slices.levels, np.ascontiguousarray(table.cost), NO_LEVEL,
                                           COST_MAX, volume)
            if cen is not None:
                combine_costs(volume, cen, alpha, out=volume)
        else:
            volume = cen
        if k_low is not None or k_high is not None:
            lo = np.zeros(shape, np.int32) if k_low is None else np.asarray(k_low, np.int32)
            hi = np.full(shape, n - 1, np.int32) if k_high is None else np.asarray(k_high, np.int32)
            with PARALLEL_LOCK:
                _kernels.restrict_range(volume, np.ascontiguousarray(lo), np.ascontiguousarray(hi), COST_MAX)
        total = sgm.aggregate(volume, ref, paths=paths, p1=p1, p2=p2, p2_gamma=p2_gamma, workspace=ws,
                              progress=SubProgress(sub, 0.0, 0.9))
        check_cancelled(progress)
        frac, best = sgm.select(total, subpixel)
        winner = np.take_along_axis(total, best[..., None].astype(np.intp), axis=2)[..., 0]
        invalid = ~ok | ~slices.any_target  # a pixel no hypothesis gives a target for
        hyp = frac.copy()
        hyp[invalid] = np.nan
        best = np.where(invalid, -1, best).astype(np.int32)
        result = StackMatch(hyp, best, winner.astype(np.uint16))
        pairs_map = hyp
        sub(1.0)
    progress(1.0)
    return result


def _stack_pairs(ref_levels, stack_levels, hypothesis):
    """Grey-level pairs (reference, slice at the pixel's hypothesis) where the hypothesis is known."""
    rows, cols = np.nonzero(np.isfinite(hypothesis))
    k = np.clip(np.rint(hypothesis[rows, cols]).astype(np.int64), 0, stack_levels.shape[0] - 1)
    b = stack_levels[k, rows, cols].astype(np.int16)
    return ref_levels[rows, cols], np.where(b == NO_LEVEL, -1, b)
