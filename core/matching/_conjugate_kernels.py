"""Numba kernels of the conjugate-point search (similarity surfaces); numpy references in the tests.

Both kernels score one reference window against many windows of one target array (the target
resampled into the reference geometry): candidate k's window has the reference window's shape
and its top-left element at ``(top[k], left[k])`` of the target array.  Invalid elements are
negative (quantised values) or NaN (descriptors) and are left out, pair by pair.  The wrappers
in :mod:`core.matching.conjugate` allocate the outputs, check the indices and hold
``core._jit.PARALLEL_LOCK`` while the parallel ones run; ``mi_one`` and ``ncc_one`` score one
window serially (no thread start: the sub-pixel refinement scores a few windows one at a time).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit, prange

__all__ = ["mi_one", "mi_scores", "ncc_one", "ncc_scores"]


@jit(cache=True)
def mi_one(ref_q, tgt_q, t0, l0, bins, min_valid):
    """Mutual information (nats) of the joint histogram of ``ref_q`` and the window of ``tgt_q`` at (t0, l0).

    Values are continuous bin coordinates in [0, bins - 1] (negative: invalid); each pair is
    spread over the four nearest bins with tent (linear) weights -- a first-order Parzen
    window.  NaN where fewer than ``min_valid`` pairs are valid.
    """
    wr, wc = ref_q.shape
    joint = np.zeros((bins, bins))
    n = 0
    for i in range(wr):
        for j in range(wc):
            a = ref_q[i, j]
            b = tgt_q[t0 + i, l0 + j]
            if a < 0.0 or b < 0.0:
                continue
            ia = min(int(a), bins - 2)
            ib = min(int(b), bins - 2)
            fa = a - ia
            fb = b - ib
            joint[ia, ib] += (1.0 - fa) * (1.0 - fb)
            joint[ia + 1, ib] += fa * (1.0 - fb)
            joint[ia, ib + 1] += (1.0 - fa) * fb
            joint[ia + 1, ib + 1] += fa * fb
            n += 1
    if n < min_valid or n == 0:
        return np.nan
    inv = 1.0 / n
    pa = np.zeros(bins)
    pb = np.zeros(bins)
    h_ab = 0.0
    for u in range(bins):
        for v in range(bins):
            p = joint[u, v] * inv
            pa[u] += p
            pb[v] += p
            if p > 0.0:
                h_ab -= p * math.log(p)
    h_a = 0.0
    h_b = 0.0
    for u in range(bins):
        if pa[u] > 0.0:
            h_a -= pa[u] * math.log(pa[u])
        if pb[u] > 0.0:
            h_b -= pb[u] * math.log(pb[u])
    return h_a + h_b - h_ab


@jit(parallel=True, cache=True)
def mi_scores(ref_q, tgt_q, top, left, bins, min_valid, out):
    """``out[k] = mi_one(ref_q, tgt_q, top[k], left[k], bins, min_valid)`` for every candidate k."""
    for k in prange(top.shape[0]):
        out[k] = mi_one(ref_q, tgt_q, top[k], left[k], bins, min_valid)


@jit(cache=True)
def ncc_one(ref_d, tgt_d, t0, l0, min_valid):
    """Normalised cross-correlation of the descriptor ``ref_d`` (channels, rows, cols) and the window of ``tgt_d``
    (channels, rows, cols) at (t0, l0), over the pixels valid in both (not NaN in channel 0).

    NaN where fewer than ``min_valid`` pixels are valid or either window is constant.
    """
    nch, wr, wc = ref_d.shape
    n = 0
    sa = 0.0
    sb = 0.0
    saa = 0.0
    sbb = 0.0
    sab = 0.0
    for i in range(wr):
        for j in range(wc):
            if math.isnan(ref_d[0, i, j]) or math.isnan(tgt_d[0, t0 + i, l0 + j]):
                continue
            n += 1
            for c in range(nch):
                a = ref_d[c, i, j]
                b = tgt_d[c, t0 + i, l0 + j]
                sa += a
                sb += b
                saa += a * a
                sbb += b * b
                sab += a * b
    if n < min_valid or n == 0:
        return np.nan
    m = n * nch
    va = saa - sa * sa / m
    vb = sbb - sb * sb / m
    if va <= 1e-12 * saa or vb <= 1e-12 * sbb or va <= 0.0 or vb <= 0.0:
        return np.nan
    return (sab - sa * sb / m) / math.sqrt(va * vb)


@jit(parallel=True, cache=True)
def ncc_scores(ref_d, tgt_d, top, left, min_valid, out):
    """``out[k] = ncc_one(ref_d, tgt_d, top[k], left[k], min_valid)`` for every candidate k."""
    for k in prange(top.shape[0]):
        out[k] = ncc_one(ref_d, tgt_d, top[k], left[k], min_valid)
