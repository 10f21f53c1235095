"""Numba kernels of the SGM engine; plain numpy references are in tests/core/test_matching_kernels.py.

Layouts (C order): images ``(rows, cols)``; cost volumes ``(rows, cols, n_hyp)`` uint8 with
costs 0..COST_MAX; aggregated costs ``(rows, cols, n_hyp)`` uint16.  Every kernel fills
arrays its wrapper allocated.
"""

from __future__ import annotations

import numpy as np

from .._jit import jit, prange

__all__ = ["aggregate_two_sweeps", "blend_costs", "census_cost_rectified", "census_transform", "hamming_cost_slice",
           "hamming_cost_stack", "restrict_range", "right_disparity", "select_disparity", "table_cost_levels",
           "table_cost_rectified", "table_cost_stack"]

_M1 = np.uint64(0x5555555555555555)
_M2 = np.uint64(0x3333333333333333)
_M4 = np.uint64(0x0F0F0F0F0F0F0F0F)
_H01 = np.uint64(0x0101010101010101)


@jit(cache=True)
def _popcount64(x):
    x = x - ((x >> np.uint64(1)) & _M1)
    x = (x & _M2) + ((x >> np.uint64(2)) & _M2)
    x = (x + (x >> np.uint64(4))) & _M4
    return (x * _H01) >> np.uint64(56)


@jit(parallel=True, cache=True)
def census_transform(image, half_rows, half_cols, out):
    """Census of ``image``: bit b set where the b-th neighbour of the window is darker than the centre.

    Neighbours are taken row by row over the (2 half_rows + 1) x (2 half_cols + 1) window, the centre left out;
    pixels whose window leaves the image get 0 (the wrapper marks them invalid, with those whose window holds an
    invalid pixel).  The column loop is innermost, with unsigned indices, so it runs on vectors.
    """
    n_rows, n_cols = image.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            out[r, c] = np.uint64(0)
        if r < half_rows or r >= n_rows - half_rows:
            continue
        bit = np.uint64(0)
        for dr in range(-half_rows, half_rows + 1):
            rr = r + dr
            for dc in range(-half_cols, half_cols + 1):
                if dr == 0 and dc == 0:
                    continue
                for c in range(half_cols, n_cols - half_cols):
                    cu = np.uint64(c)
                    darker = image[rr, np.uint64(c + dc)] < image[r, cu]
                    out[r, cu] |= np.uint64(darker) << bit
                bit += np.uint64(1)


@jit(parallel=True, cache=True)
def census_cost_rectified(ref_code, ref_valid, tgt_code_rev, tgt_bad_rev, d_min, scale16, cost_max, out):
    """Hamming costs of a rectified pair: out[r, c, k] for disparity d = d_min + k (target column c - d).

    The target comes with its columns reversed (``tgt_code_rev[r, j]`` is column n_cols - 1 - j), so that the
    hypothesis loop reads it forwards, with unsigned indices (numba checks signed ones for wrap-around at every
    access, which keeps LLVM from vectorising the loop); ``tgt_bad_rev`` (uint8) is cost_max where the target's
    code is invalid, else 0.  ``scale16`` maps the bit count to 0..cost_max in 1/65536 steps; invalid pairs cost
    cost_max.  The hypothesis loop has no branch, so it runs on vectors (with the CPU's popcount where it has one).
    """
    n_rows, n_cols, n_hyp = out.shape
    cmax = np.uint8(cost_max)
    for r in prange(n_rows):
        for c in range(n_cols):
            k_lo = max(0, c - d_min - (n_cols - 1))
            k_hi = min(n_hyp - 1, c - d_min)
            if not ref_valid[r, c]:
                k_lo = n_hyp
            for k in range(0, min(k_lo, n_hyp)):
                out[r, c, k] = cmax
            a = ref_code[r, c]
            j0 = n_cols - 1 - c + d_min
            for k in range(k_lo, k_hi + 1):
                j = np.uint64(j0 + k)
                bits = _popcount64(a ^ tgt_code_rev[r, j])
                v = np.uint8(min((bits * np.uint64(scale16) + np.uint64(32768)) >> np.uint64(16), np.uint64(cmax)))
                out[r, c, np.uint64(k)] = max(v, tgt_bad_rev[r, j])
            for k in range(max(k_hi + 1, k_lo), n_hyp):
                out[r, c, k] = cmax


@jit(parallel=True, cache=True)
def hamming_cost_stack(ref_code, ref_valid, tgt_codes, tgt_valid, scale, cost_max, out):
    """Hamming costs against a target resampled per hypothesis: tgt_codes (n_hyp, rows, cols)."""
    n_rows, n_cols, n_hyp = out.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            rv = ref_valid[r, c]
            a = ref_code[r, c]
            for k in range(n_hyp):
                if rv and tgt_valid[k, r, c]:
                    v = int(_popcount64(a ^ tgt_codes[k, r, c]) * scale + 0.5)
                    out[r, c, k] = min(v, cost_max)
                else:
                    out[r, c, k] = cost_max


@jit(parallel=True, cache=True)
def hamming_cost_slice(ref_code, ref_valid, slice_code, slice_valid, k, scale16, cost_max, out):
    """Hamming costs of hypothesis k against one slice of a target resampled into the reference geometry:
    out[r, c, k] (cost_max where either code is invalid); the scaling as census_cost_rectified's."""
    n_rows, n_cols, _ = out.shape
    cmax = np.uint8(cost_max)
    for r in prange(n_rows):
        for c in range(n_cols):
            if ref_valid[r, c] and slice_valid[r, c]:
                bits = _popcount64(ref_code[r, c] ^ slice_code[r, c])
                out[r, c, k] = np.uint8(min((bits * np.uint64(scale16) + np.uint64(32768)) >> np.uint64(16),
                                            np.uint64(cmax)))
            else:
                out[r, c, k] = cmax


@jit(parallel=True, cache=True)
def table_cost_levels(ref_levels, level_stack, table, invalid, cost_max, out):
    """Costs from a table of grey-level pairs against a stack of slice levels (n_hyp, rows, cols) of uint8,
    ``invalid`` marking a slice pixel without target: out[r, c, k] = table[ref(r, c), stack[k, r, c]]."""
    n_rows, n_cols, n_hyp = out.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            a = ref_levels[r, c]
            for k in range(n_hyp):
                b = level_stack[k, r, c]
                out[r, c, k] = table[a, b] if a >= 0 and b != invalid else cost_max


@jit(parallel=True, cache=True)
def table_cost_rectified(ref_levels, tgt_levels, table, d_min, cost_max, out):
    """Costs read from a table of grey-level pairs (MI): out[r, c, k] = table[ref(r, c), tgt(r, c - d_min - k)];
    cost_max where either level is -1 or the target column falls outside."""
    n_rows, n_cols, n_hyp = out.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            a = ref_levels[r, c]
            for k in range(n_hyp):
                ct = c - (d_min + k)
                v = cost_max
                if a >= 0 and ct >= 0 and ct < n_cols:
                    b = tgt_levels[r, ct]
                    if b >= 0:
                        v = table[a, b]
                out[r, c, k] = v


@jit(parallel=True, cache=True)
def table_cost_stack(ref_levels, tgt_stack, table, cost_max, out):
    """Costs read from a table against a target resampled per hypothesis: tgt_stack (n_hyp, rows, cols)."""
    n_rows, n_cols, n_hyp = out.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            a = ref_levels[r, c]
            for k in range(n_hyp):
                b = tgt_stack[k, r, c]
                out[r, c, k] = table[a, b] if a >= 0 and b >= 0 else cost_max


@jit(parallel=True, cache=True)
def blend_costs(a, b, weight256, out):
    """out = (w a + (256 - w) b + 128) >> 8 with w = weight256 in 0..256: a weighted mean of two cost volumes
    in integers (out may be a or b)."""
    n_rows, n_cols, n_hyp = out.shape
    wa = np.uint16(weight256)
    wb = np.uint16(256 - weight256)
    for r in prange(n_rows):
        for c in range(n_cols):
            for k in range(n_hyp):
                v = np.uint16(np.uint16(a[r, c, k]) * wa + np.uint16(b[r, c, k]) * wb + np.uint16(128))
                out[r, c, k] = np.uint8(v >> np.uint16(8))


@jit(parallel=True, cache=True)
def restrict_range(cost, k_low, k_high, cost_max):
    """Set the costs of hypotheses outside k_low[r, c]..k_high[r, c] to cost_max (in place)."""
    n_rows, n_cols, n_hyp = cost.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            lo = k_low[r, c]
            hi = k_high[r, c]
            for k in range(n_hyp):
                if k < lo or k > hi:
                    cost[r, c, k] = cost_max


@jit(cache=True)
def _sweep(cost, guide, total, lbuf, lmin, pen, pass_index, r_start, r_stop, step, dir_dy, dir_dx, p1, p2, p2_gamma,
           add):
    """One pass of the path aggregation over rows r_start, r_start + step, ... (not r_stop), columns in the
    same direction; the predecessor of (r, c) along path j is (r + step dy_j, c + step dx_j).

    lbuf[pass, j, r % 3, c, 1:n+1] holds L_j(r, c, :) (uint8, padded with 255 at 0 and n + 1),
    lmin[pass, j, r % 3, c] its minimum, pen[pass, j, c] the current row's adaptive P2
    (``P2 / (1 + |dI| / gamma)``, at least P1 + 1, truncated); ``total`` gets the sum over the paths (stored,
    or added when ``add``).

    Path costs fit in 8 bits: min_k L(p, k) <= COST_MAX (at the predecessor's best hypothesis the recursion adds
    nothing), so every L(p, k) lies in C(p, k) + 0..P2 <= COST_MAX + P2 <= 255; ``L + P1`` saturates at 255,
    which never undercuts the true minimum.  Speed: every operation of the hypothesis loop is cast back to
    8 bits (numba widens small integers to 64 bits; with the casts LLVM runs 32 lanes per 256-bit vector), and
    arrays are indexed in full rather than sliced into views, whose shared reference counts both threads would
    touch at every pixel.
    """
    n_rows, n_cols, n_hyp = cost.shape
    n_dirs = dir_dy.shape[0]
    c_first = 0 if step > 0 else n_cols - 1
    c_stop = n_cols if step > 0 else -1
    q1 = np.uint8(p1)
    sat = np.uint8(255 - p1)
    scale = np.float32(p2 * p2_gamma)
    gamma = np.float32(p2_gamma)
    floor2 = np.float32(p1 + 1)
    r = r_start
    while r != r_stop:
        slot = r % 3
        if p2_gamma > 0.0:
            # this row's adaptive P2 per path and column, in one vector loop per path (a division per pixel and
            # path inside the hypothesis recursion would stall it)
            for j in range(n_dirs):
                pr = r + step * dir_dy[j]
                if pr < 0 or pr >= n_rows:
                    continue
                sx = step * dir_dx[j]
                for c in range(max(0, -sx), min(n_cols, n_cols - sx)):
                    cu = np.uint64(c)
                    diff = abs(guide[r, cu] - guide[pr, np.uint64(c + sx)])
                    pen[pass_index, j, cu] = np.uint8(max(floor2, scale / (gamma + diff)))
        c = c_first
        while c != c_stop:
            for j in range(n_dirs):
                pr = r + step * dir_dy[j]
                pc = c + step * dir_dx[j]
                best = np.uint8(255)
                if pr >= 0 and pr < n_rows and pc >= 0 and pc < n_cols:
                    ps = pr % 3
                    mprev = lmin[pass_index, j, ps, pc]
                    pen2 = pen[pass_index, j, c] if p2_gamma > 0.0 else p2
                    jump = np.uint8(mprev + pen2)
                    for k in range(n_hyp):
                        a = lbuf[pass_index, j, ps, pc, k]
                        b = lbuf[pass_index, j, ps, pc, k + 2]
                        v = np.uint8(min(np.uint8(min(a, b)), sat) + q1)
                        v = np.uint8(min(v, lbuf[pass_index, j, ps, pc, k + 1]))
                        v = np.uint8(min(v, jump))
                        lr = np.uint8(cost[r, c, k] + np.uint8(v - mprev))
                        lbuf[pass_index, j, slot, c, k + 1] = lr
                        best = min(lr, best)
                else:
                    for k in range(n_hyp):
                        lr = cost[r, c, k]
                        lbuf[pass_index, j, slot, c, k + 1] = lr
                        best = min(lr, best)
                lmin[pass_index, j, slot, c] = best
                if j == 0 and not add:
                    for k in range(n_hyp):
                        total[r, c, k] = np.uint16(lbuf[pass_index, j, slot, c, k + 1])
                else:
                    for k in range(n_hyp):
                        total[r, c, k] = np.uint16(total[r, c, k] + np.uint16(lbuf[pass_index, j, slot, c, k + 1]))
            c += step
        r += step


@jit(parallel=True, cache=True)
def aggregate_two_sweeps(cost, guide, total, lbuf, lmin, pen, dir_dy, dir_dx, p1, p2, p2_gamma, start0, stop0,
                         start1, stop1, add):
    """Semi-global aggregation along 2 x len(dir_dy) paths over a band of rows, one pass per core.

    Pass 0 runs top-down (left to right) over rows start0..stop0-1, pass 1 bottom-up (right to left, the
    mirrored paths) over rows start1 down to stop1+1, at once; both store their path sums into ``total``, or add
    them where ``add``.  The wrapper hands the bands so that the two passes never write the same row at the same
    time (pass 0 stores the upper half while pass 1 stores the lower one, then each adds into the other half),
    so one aggregated volume (uint16) serves both, with no barrier per row; the path state (lbuf, lmin) carries
    from one band to the next.
    """
    for t in prange(2):
        if t == 0:
            _sweep(cost, guide, total, lbuf, lmin, pen, 0, start0, stop0, 1, dir_dy, dir_dx, p1, p2, p2_gamma, add)
        else:
            _sweep(cost, guide, total, lbuf, lmin, pen, 1, start1, stop1, -1, dir_dy, dir_dx, p1, p2, p2_gamma, add)


@jit(parallel=True, cache=True)
def select_disparity(total, method, out, best_index):
    """Winner-take-all over the hypotheses (the first of equal minima), refined through the neighbours' sums
    a, b (the minimum), c: ``method`` 1 a parabola, 0.5 (a - c) / (a - 2b + c); 2 two lines of opposite
    slopes (equiangular), 0.5 (a - c) / (max(a, c) - b); 0 none.  out gets the fractional hypothesis index,
    best_index the integer one.  The minimum is found first (a vector reduction), then its index."""
    n_rows, n_cols, n_hyp = total.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            bv = total[r, c, 0]
            for k in range(1, n_hyp):
                bv = min(bv, total[r, c, k])
            best = 0
            while total[r, c, best] != bv:
                best += 1
            best_index[r, c] = best
            frac = 0.0
            if method > 0 and best > 0 and best < n_hyp - 1:
                a = np.float64(total[r, c, best - 1])
                b = np.float64(bv)
                cc = np.float64(total[r, c, best + 1])
                den = a - 2.0 * b + cc if method == 1 else max(a, cc) - b
                if den > 0.0:
                    frac = 0.5 * (a - cc) / den
            out[r, c] = best + frac


@jit(parallel=True, cache=True)
def right_disparity(total, d_min, work, out_rev):
    """Hypothesis index seen from the target of a rectified pair: for target pixel (r, x), the k minimising
    total[r, x + d_min + k, k] (the same aggregated costs read along the other image's rows; the first of equal
    minima), -1 where no hypothesis reaches x.

    Written with the target's columns reversed (``out_rev[r, n_cols - 1 - x]``; ``work``, (rows, cols) uint16,
    holds the running minima the same way): the reference's columns are read in order and each one's
    hypotheses update consecutive target entries forwards, a loop without dependencies that runs on vectors.
    """
    n_rows, n_cols, n_hyp = total.shape
    for r in prange(n_rows):
        for x in range(n_cols):
            work[r, x] = np.uint16(65535)
            out_rev[r, x] = -1
        for c in range(n_cols):
            k_lo = max(0, c - d_min - (n_cols - 1))
            k_hi = min(n_hyp - 1, c - d_min)
            j0 = n_cols - 1 - c + d_min
            for k in range(k_lo, k_hi + 1):
                j = np.uint64(j0 + k)
                v = total[r, c, np.uint64(k)]
                w = work[r, j]
                work[r, j] = min(v, w)
                out_rev[r, j] = np.int32(k) if v < w else out_rev[r, j]
