"""Mutual information as a matching cost (Hirschmueller 2008, in the form of Kim et al. 2003).

The images are quantised to ``bins`` grey levels (a robust stretch of each image: the 0.5 and
99.5 percentiles of its valid pixels map to the first and the last level).  From pixel
correspondences -- the previous level's disparities, or a random field at the start -- the joint
histogram P(i, k) of reference level i and target level k gives the cost table

    h12(i, k) = -log(P * g)(i, k) * g,   h1(i) = -log(P1 * g)(i) * g,   h2(k) likewise,
    mi(i, k) = h1(i) + h2(k) - h12(i, k),

with ``* g`` a Gaussian (Parzen) smoothing over the grey levels and P1, P2 the marginals.  A pair
of grey levels that co-occurs more often than independence predicts has mi > 0; the cost of a
hypothesis is then ``-mi`` of the two pixels it pairs, read from the table.  The table is mapped
onto the engine's 0..COST_MAX: the best mi to 0, ``mi <= -MI_SPAN_FACTOR * max(mi)`` to COST_MAX,
linear between.  Since MI only asks which grey levels go together, it copes with any one-to-one
radiometric relation, an inverted contrast included, which Census cannot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .._jit import PARALLEL_LOCK
from ..errors import InputError
from . import _kernels
from .sgm import COST_MAX

__all__ = ["MI_BINS", "MITable", "Quantiser", "joint_histogram", "mi_cost_rectified",
           "mi_table", "random_correspondences"]

#: grey levels of the quantised images
MI_BINS = 64
#: Parzen window: Gaussian sigma in grey levels
PARZEN_SIGMA = 1.0
#: mi values from max(mi) down to -MI_SPAN_FACTOR * max(mi) span the costs 0..COST_MAX
MI_SPAN_FACTOR = 1.0
_EPS = 1e-7


@dataclass(frozen=True)
class Quantiser:
    """A linear map of grey values onto levels 0..bins-1 (invalid pixels: -1)."""

    low: float
    high: float
    bins: int = MI_BINS

    @classmethod
    def of(cls, image: np.ndarray, bins: int = MI_BINS, percentiles=(0.5, 99.5)) -> Quantiser:
        values = np.asarray(image, np.float64)
        values = values[np.isfinite(values)]
        if values.size == 0:
            raise InputError("The image holds no valid pixel to quantise for mutual information.")
        low, high = np.percentile(values, percentiles)
        if not high > low:
            low, high = float(values.min()), float(values.max())
        if not high > low:
            high = low + 1.0
        return cls(float(low), float(high), int(bins))

    def __call__(self, image: np.ndarray) -> np.ndarray:
        img = np.asarray(image, np.float64)
        q = np.floor((img - self.low) / (self.high - self.low) * self.bins)
        q = np.clip(np.nan_to_num(q, nan=-1.0), 0, self.bins - 1)
        return np.where(np.isfinite(img), q, -1).astype(np.int16)


def joint_histogram(ref_levels: np.ndarray, tgt_levels: np.ndarray, bins: int = MI_BINS) -> np.ndarray:
    """Counts (float64, bins x bins) of the level pairs of corresponding pixels (-1 in either: skipped)."""
    a = np.asarray(ref_levels).ravel().astype(np.int64)
    b = np.asarray(tgt_levels).ravel().astype(np.int64)
    ok = (a >= 0) & (b >= 0) & (a < bins) & (b < bins)
    return np.bincount(a[ok] * bins + b[ok], minlength=bins * bins).astype(np.float64).reshape(bins, bins)


@dataclass(frozen=True)
class MITable:
    """The cost table (uint8, bins x bins, 0..COST_MAX) with the mi it was made from and its sample size."""

    cost: np.ndarray
    mi: np.ndarray
    n_pairs: int

    @property
    def bins(self) -> int:
        return self.cost.shape[0]


def mi_table(histogram: np.ndarray, sigma: float = PARZEN_SIGMA, span_factor: float = MI_SPAN_FACTOR) -> MITable:
    """The MI cost table of a joint histogram (counts)."""
    hist = np.asarray(histogram, np.float64)
    n = float(hist.sum())
    if n <= 0:
        raise InputError("No valid pixel correspondence to estimate mutual information from.",
                         "Check that the images overlap within the hypothesis range.")
    p12 = hist / n

    def entropy(p, axes):
        smooth = ndimage.gaussian_filter(p, sigma, mode="constant") if sigma > 0 else p
        h = -np.log(np.maximum(smooth, _EPS))
        return ndimage.gaussian_filter(h, sigma, mode="nearest") if sigma > 0 else h

    h12 = entropy(p12, None)
    h1 = entropy(p12.sum(axis=1), None)
    h2 = entropy(p12.sum(axis=0), None)
    mi = h1[:, None] + h2[None, :] - h12
    top = float(mi.max())
    span = max(top * (1.0 + span_factor), 1e-9)
    cost = np.clip((top - mi) / span * COST_MAX, 0, COST_MAX)
    return MITable(np.rint(cost).astype(np.uint8), mi, int(n))


def random_correspondences(shape, d_min: int, d_max: int, seed: int = 0) -> np.ndarray:
    """A random disparity field in d_min..d_max: Hirschmueller's start of the MI iteration."""
    return np.random.default_rng(seed).integers(d_min, d_max + 1, size=shape).astype(np.float32)


def rectified_pairs(ref_levels: np.ndarray, tgt_levels: np.ndarray, disparity: np.ndarray):
    """Level pairs (reference, target) of a rectified pair under a disparity field (NaN: no pair)."""
    n_rows, n_cols = ref_levels.shape
    rows, cols = np.nonzero(np.isfinite(disparity))
    tc = cols - np.rint(disparity[rows, cols]).astype(np.int64)
    inside = (tc >= 0) & (tc < n_cols)
    rows, cols, tc = rows[inside], cols[inside], tc[inside]
    return ref_levels[rows, cols], tgt_levels[rows, tc]


def mi_cost_rectified(ref_levels: np.ndarray, tgt_levels: np.ndarray, d_min: int, n_hyp: int, table: MITable,
                      out: np.ndarray | None = None) -> np.ndarray:
    """(rows, cols, n_hyp) uint8 MI costs of a rectified pair from quantised images, hypothesis k = d_min + k."""
    if ref_levels.shape != tgt_levels.shape:
        raise InputError(f"The images differ in size: {ref_levels.shape} and {tgt_levels.shape}.")
    if out is None:
        out = np.empty(ref_levels.shape + (int(n_hyp),), np.uint8)
    with PARALLEL_LOCK:
        _kernels.table_cost_rectified(np.ascontiguousarray(ref_levels, np.int16),
                                      np.ascontiguousarray(tgt_levels, np.int16),
                                      np.ascontiguousarray(table.cost), int(d_min), COST_MAX, out)
    return out
