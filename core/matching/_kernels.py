"""Numba kernels of the SGM engine; plain numpy references are in tests/core/test_matching_kernels.py.

Layouts (C order): images ``(rows, cols)``; cost volumes ``(rows, cols, n_hyp)`` uint8 with
costs 0..COST_MAX; aggregated costs ``(rows, cols, n_hyp)`` uint16.  Every kernel fills
arrays its wrapper allocated.
"""

from __future__ import annotations

import numpy as np

from .._jit import jit, prange

__all__ = ["aggregate_two_sweeps", "band_costs", "blend_costs", "census_cost_rectified", "census_transform",
           "curve_points", "restrict_range", "right_disparity", "select_disparity", "select_ragged",
           "table_cost_rectified"]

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
def census_cost_rectified(ref_code, ref_valid, tgt_code_rev, tgt_bad_rev, d_min, inner_mask, extra, scale16, cost_max,
                          out):
    """Hamming costs of a rectified pair: out[r, c, k] for disparity d = d_min + k (target column c - d).

    The target comes with its columns reversed (``tgt_code_rev[r, j]`` is column n_cols - 1 - j), so that the
    hypothesis loop reads it forwards, with unsigned indices (numba checks signed ones for wrap-around at every
    access, which keeps LLVM from vectorising the loop); ``tgt_bad_rev`` (uint8) is cost_max where the target's
    code is invalid, else 0.  The distance counts the bits of ``inner_mask`` (the nearest neighbours)
    1 + ``extra`` times; ``scale16`` maps it to 0..cost_max in 1/65536 steps; invalid pairs cost cost_max.
    The hypothesis loop has no branch, so it runs on vectors (with the CPU's popcount where it has one).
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
                x = a ^ tgt_code_rev[r, j]
                bits = _popcount64(x) + np.uint64(extra) * _popcount64(x & np.uint64(inner_mask))
                v = np.uint8(min((bits * np.uint64(scale16) + np.uint64(32768)) >> np.uint64(16), np.uint64(cmax)))
                out[r, c, np.uint64(k)] = max(v, tgt_bad_rev[r, j])
            for k in range(max(k_hi + 1, k_lo), n_hyp):
                out[r, c, k] = cmax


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
def _sweep(cost, start, width, offset, guide, total, lbuf, lmin, lwidth, pen, pad, pass_index, r_start, r_stop,
           step, dir_dy, dir_dx, p1, p2, p2_gamma, add):
    """One pass of the path aggregation over rows r_start, r_start + step, ... (not r_stop), columns in the
    same direction; the predecessor of (r, c) along path j is (r + step dy_j, c + step dx_j).

    Ragged volumes: pixel (r, c) holds ``width[r, c]`` (>= 1) hypotheses, its costs at ``cost[start[r, c] + k]``
    (``total`` likewise), band index k meaning hypothesis ``offset[r, c] + k`` of the whole range (a dense
    volume: every width n, offsets 0, starts (r n_cols + c) n).  The predecessor's path costs are read at the
    same hypothesis of the whole range, ``s = offset[r, c] - offset[pred]`` further along its band; outside its
    band they count as 255 (only the jump from its minimum, + P2, reaches there).

    lbuf[pass, j, r % 3, c, pad:pad+w] holds L_j(r, c, :) (uint8), ``pad`` cells of 255 before it and at least
    pad after the widest band W: pad = 1 for dense volumes (s = 0), W + 2 for ragged ones (s clamped to
    +-(pad - 1): beyond, only 255 is read).  The cells after a pixel's band are kept at 255 (``lwidth`` holds
    how many the slot's last pixel wrote).  lmin[pass, j, r % 3, c] is its minimum, pen[pass, j, c] the current
    row's adaptive P2 (``P2 / (1 + |dI| / gamma)``, at least P1 + 1, truncated); ``total`` gets the sum over
    the paths (stored, or added when ``add``).

    Path costs fit in 8 bits: min_k L(p, k) <= COST_MAX (at the predecessor's best hypothesis the recursion adds
    nothing), so every L(p, k) lies in C(p, k) + 0..P2 <= COST_MAX + P2 <= 255; ``L + P1`` saturates at 255,
    which never undercuts the true minimum.  Speed: every operation of the hypothesis loop is cast back to
    8 bits (numba widens small integers to 64 bits; with the casts LLVM runs 32 lanes per 256-bit vector), and
    arrays are indexed in full rather than sliced into views, whose shared reference counts both threads would
    touch at every pixel.
    """
    n_rows, n_cols = start.shape
    n_dirs = dir_dy.shape[0]
    smax = pad - 1
    padu = np.uint64(pad)
    ragged = pad > 1  # dense volumes (pad 1): every band the same, no shifts, nothing to refill
    c_first = 0 if step > 0 else n_cols - 1
    c_stop = n_cols if step > 0 else -1
    q1 = np.uint8(p1)
    sat = np.uint8(255 - p1)
    scale = np.float32(p2 * p2_gamma)
    gamma = np.float32(p2_gamma)
    floor2 = np.float32(p1 + 1)
    fill = np.uint8(255)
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
            st = np.uint64(start[r, c])
            n_hyp = width[r, c]
            off_rc = offset[r, c]
            for j in range(n_dirs):
                pr = r + step * dir_dy[j]
                pc = c + step * dir_dx[j]
                best = np.uint8(255)
                if pr >= 0 and pr < n_rows and pc >= 0 and pc < n_cols:
                    ps = pr % 3
                    mprev = lmin[pass_index, j, ps, pc]
                    pen2 = pen[pass_index, j, c] if p2_gamma > 0.0 else p2
                    jump = np.uint8(mprev + pen2)
                    sh = min(max(off_rc - offset[pr, pc], -smax), smax) if ragged else 0
                    base = np.uint64(pad + sh - 1)  # >= 0: |sh| <= pad - 1
                    for k in range(n_hyp):
                        ku = np.uint64(k)
                        a = lbuf[pass_index, j, ps, pc, base + ku]
                        b = lbuf[pass_index, j, ps, pc, base + ku + np.uint64(2)]
                        v = np.uint8(min(np.uint8(min(a, b)), sat) + q1)
                        v = np.uint8(min(v, lbuf[pass_index, j, ps, pc, base + ku + np.uint64(1)]))
                        v = np.uint8(min(v, jump))
                        lr = np.uint8(cost[st + ku] + np.uint8(v - mprev))
                        lbuf[pass_index, j, slot, c, padu + ku] = lr
                        best = min(lr, best)
                else:
                    for k in range(n_hyp):
                        ku = np.uint64(k)
                        lr = cost[st + ku]
                        lbuf[pass_index, j, slot, c, padu + ku] = lr
                        best = min(lr, best)
                if ragged:
                    for k in range(n_hyp, lwidth[pass_index, j, slot, c]):
                        lbuf[pass_index, j, slot, c, pad + k] = fill
                    lwidth[pass_index, j, slot, c] = n_hyp
                lmin[pass_index, j, slot, c] = best
                if j == 0 and not add:
                    for k in range(n_hyp):
                        ku = np.uint64(k)
                        total[st + ku] = np.uint16(lbuf[pass_index, j, slot, c, padu + ku])
                else:
                    for k in range(n_hyp):
                        ku = np.uint64(k)
                        total[st + ku] = np.uint16(total[st + ku] + np.uint16(lbuf[pass_index, j, slot, c, padu + ku]))
            c += step
        r += step


@jit(parallel=True, cache=True)
def aggregate_two_sweeps(cost, start, width, offset, guide, total, lbuf, lmin, lwidth, pen, pad, dir_dy, dir_dx, p1,
                         p2, p2_gamma, start0, stop0, start1, stop1, add):
    """Semi-global aggregation along 2 x len(dir_dy) paths over a band of rows, one pass per core.

    Pass 0 runs top-down (left to right) over rows start0..stop0-1, pass 1 bottom-up (right to left, the
    mirrored paths) over rows start1 down to stop1+1, at once; both store their path sums into ``total``, or add
    them where ``add``.  The wrapper hands the bands so that the two passes never write the same row at the same
    time (pass 0 stores the upper half while pass 1 stores the lower one, then each adds into the other half),
    so one aggregated volume (uint16) serves both, with no barrier per row; the path state (lbuf, lmin, lwidth)
    carries from one band to the next.  The volumes are ragged (see ``_sweep``).
    """
    for t in prange(2):
        if t == 0:
            _sweep(cost, start, width, offset, guide, total, lbuf, lmin, lwidth, pen, pad, 0, start0, stop0, 1,
                   dir_dy, dir_dx, p1, p2, p2_gamma, add)
        else:
            _sweep(cost, start, width, offset, guide, total, lbuf, lmin, lwidth, pen, pad, 1, start1, stop1, -1,
                   dir_dy, dir_dx, p1, p2, p2_gamma, add)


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
def select_ragged(total, start, width, method, out, best_index):
    """``select_disparity`` on a ragged volume (see ``_sweep``): band indices of each pixel's own band."""
    n_rows, n_cols = start.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            st = start[r, c]
            n_hyp = width[r, c]
            bv = total[st]
            for k in range(1, n_hyp):
                bv = min(bv, total[st + k])
            best = 0
            while total[st + best] != bv:
                best += 1
            best_index[r, c] = best
            frac = 0.0
            if method > 0 and best > 0 and best < n_hyp - 1:
                a = np.float64(total[st + best - 1])
                b = np.float64(bv)
                cc = np.float64(total[st + best + 1])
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


@jit(cache=True)
def _curve_nodes(lat_c, lat_r, inv_g, i, j, node_c, node_r):
    """Target (col, row) of grid pixel (i, j) at every hypothesis node of the lattice (bilinear in the image)."""
    n_k, n_i, n_j = lat_c.shape
    v = i * inv_g
    a = min(int(v), n_i - 2)
    t = v - a
    u = j * inv_g
    b = min(int(u), n_j - 2)
    s = u - b
    w00 = (1.0 - t) * (1.0 - s)
    w01 = (1.0 - t) * s
    w10 = t * (1.0 - s)
    w11 = t * s
    for n in range(n_k):
        node_c[n] = (w00 * lat_c[n, a, b] + w01 * lat_c[n, a, b + 1]
                     + w10 * lat_c[n, a + 1, b] + w11 * lat_c[n, a + 1, b + 1])
        node_r[n] = (w00 * lat_r[n, a, b] + w01 * lat_r[n, a, b + 1]
                     + w10 * lat_r[n, a + 1, b] + w11 * lat_r[n, a + 1, b + 1])


@jit(cache=True)
def _curve_position(node_c, node_r, inv_m, k, x0, y0, inv_f):
    """Image (x, y) of fractional hypothesis k of a curve given at the lattice's hypothesis nodes (linear in k
    between them), on a window at (x0, y0) read at the pyramid level of 1 / inv_f: (col - x0) inv_f - 0.5."""
    w = k * inv_m
    n = min(int(w), node_c.shape[0] - 2)
    q = w - n
    x = ((1.0 - q) * node_c[n] + q * node_c[n + 1] - x0) * inv_f - 0.5
    y = ((1.0 - q) * node_r[n] + q * node_r[n + 1] - y0) * inv_f - 0.5
    return x, y


@jit(cache=True)
def _bilinear_cell(x, y, n_rows, n_cols):
    """(inside, ix, iy, ix1, iy1, fx, fy) of a bilinear sample at image (x, y) (pixel centres at integers):
    the cell's corners and float32 weights; the next pixel only where its weight is not 0 (a sample on the last
    column or row); inside False for a NaN position or a cell not wholly in the image."""
    if not (np.isfinite(x) and np.isfinite(y)):
        return False, 0, 0, 0, 0, np.float32(0.0), np.float32(0.0)
    ix = int(np.floor(x))
    iy = int(np.floor(y))
    fx = np.float32(x - ix)
    fy = np.float32(y - iy)
    ix1 = ix + 1 if fx > 0 else ix
    iy1 = iy + 1 if fy > 0 else iy
    inside = ix >= 0 and iy >= 0 and ix1 < n_cols and iy1 < n_rows
    return inside, ix, iy, ix1, iy1, fx, fy


@jit(cache=True)
def _sample_curve(node_c, node_r, inv_m, k, image, x0, y0, inv_f):
    """The image's bilinear sample (NaN outside or next to an invalid pixel of weight > 0) at fractional
    hypothesis k of a curve given at the lattice's hypothesis nodes; image coordinates (col - x0) inv_f - 0.5
    (corner-based level-0 positions on a window read at a pyramid level)."""
    x, y = _curve_position(node_c, node_r, inv_m, k, x0, y0, inv_f)
    inside, ix, iy, ix1, iy1, fx, fy = _bilinear_cell(x, y, image.shape[0], image.shape[1])
    if not inside:
        return np.float32(np.nan)
    top = image[iy, ix] if fx == 0 else (np.float32(1.0) - fx) * image[iy, ix] + fx * image[iy, ix1]
    bottom = image[iy1, ix] if fx == 0 else (np.float32(1.0) - fx) * image[iy1, ix] + fx * image[iy1, ix1]
    return top if fy == 0 else (np.float32(1.0) - fy) * top + fy * bottom


@jit(parallel=True, cache=True)
def band_costs(ref_code, ref_valid, ref_levels, image, x0, y0, inv_f, lat_c, lat_r, inv_g, inv_m, start, width,
               offset, block, half_r, half_c, inner_mask, extra, scale16, q_low, q_span, bins, table, cost_max,
               census_out, table_out, seen):
    """Matching costs of a height sweep into a ragged volume (see ``_sweep``), the target sampled along each
    pixel's epipolar curve.

    Blocks of ``block`` x ``block`` grid pixels run in parallel: for each hypothesis k some pixel of the block
    holds, the target is sampled (``_sample_curve``) at k over the block and a margin of the Census
    half-window; for every pixel whose band holds k, the samples' Census code (bit order, validity and scaling
    as ``census_transform``, the nearest neighbours' bits weighted as ``census_cost_rectified``: the window
    inside the grid and all of it sampled) against ``ref_code`` goes to ``census_out`` (where it is not empty),
    and the table cost
    ``table[ref_levels, level(sample)]`` (level ``floor((v - q_low) / q_span bins)`` clipped to 0..bins-1, as
    ``mi.Quantiser``) to ``table_out`` (where it is not empty); cost_max where either side is invalid.
    ``seen[r, c]`` is set where some hypothesis sampled the target at the pixel itself.
    """
    n_rows, n_cols = ref_valid.shape
    want_census = census_out.shape[0] > 0
    want_table = table_out.shape[0] > 0
    nbi = (n_rows + block - 1) // block
    nbj = (n_cols + block - 1) // block
    n_k = lat_c.shape[0]
    cmax = np.uint8(cost_max)
    hr = half_r if want_census else 0
    hc = half_c if want_census else 0
    for bid in prange(nbi * nbj):
        bi = bid // nbj
        bj = bid % nbj
        r0 = bi * block
        c0 = bj * block
        r1 = min(r0 + block, n_rows)
        c1 = min(c0 + block, n_cols)
        k_first = offset[r0, c0]
        k_last = offset[r0, c0] + width[r0, c0]
        for r in range(r0, r1):
            for c in range(c0, c1):
                k_first = min(k_first, offset[r, c])
                k_last = max(k_last, offset[r, c] + width[r, c])
        pr0 = max(r0 - hr, 0)
        pc0 = max(c0 - hc, 0)
        pr1 = min(r1 + hr, n_rows)
        pc1 = min(c1 + hc, n_cols)
        ph = pr1 - pr0
        pw = pc1 - pc0
        nodes_c = np.empty((ph, pw, n_k))
        nodes_r = np.empty((ph, pw, n_k))
        for pi in range(ph):
            for pj in range(pw):
                _curve_nodes(lat_c, lat_r, inv_g, pr0 + pi, pc0 + pj, nodes_c[pi, pj], nodes_r[pi, pj])
        patch = np.empty((ph, pw), np.float32)
        codes = np.empty((r1 - r0, c1 - c0), np.uint64)
        ok = np.empty((r1 - r0, c1 - c0), np.bool_)
        holes = np.zeros((ph + 1, pw + 1), np.int32)
        for k in range(k_first, k_last):
            for pi in range(ph):
                for pj in range(pw):
                    patch[pi, pj] = _sample_curve(nodes_c[pi, pj], nodes_r[pi, pj], inv_m, np.float64(k), image,
                                                  x0, y0, inv_f)
            for r in range(r0, r1):
                for c in range(c0, c1):
                    if np.isfinite(patch[r - pr0, c - pc0]):
                        seen[r, c] = True
            if want_census:
                # validity: the whole window inside the grid and sampled (a box sum of the unsampled cells)
                for pi in range(ph):
                    run = 0
                    for pj in range(pw):
                        run += 0 if np.isfinite(patch[pi, pj]) else 1
                        holes[pi + 1, pj + 1] = holes[pi, pj + 1] + run
                for r in range(r0, r1):
                    for c in range(c0, c1):
                        codes[r - r0, c - c0] = np.uint64(0)
                        inside = r >= half_r and r < n_rows - half_r and c >= half_c and c < n_cols - half_c
                        if inside and ref_valid[r, c]:
                            a0 = r - half_r - pr0
                            a1 = r + half_r + 1 - pr0
                            b0 = c - half_c - pc0
                            b1 = c + half_c + 1 - pc0
                            ok[r - r0, c - c0] = (holes[a1, b1] - holes[a0, b1] - holes[a1, b0] + holes[a0, b0]) == 0
                        else:
                            ok[r - r0, c - c0] = False
                # codes: one vector loop over the columns per window cell, as census_transform
                bit = np.uint64(0)
                for dr in range(-half_r, half_r + 1):
                    for dc in range(-half_c, half_c + 1):
                        if dr == 0 and dc == 0:
                            continue
                        for r in range(max(r0, pr0 - dr), min(r1, pr1 - dr)):
                            rr = np.uint64(r + dr - pr0)
                            rc_ = np.uint64(r - pr0)
                            ro = np.uint64(r - r0)
                            for c in range(max(c0, pc0 - dc), min(c1, pc1 - dc)):
                                darker = patch[rr, np.uint64(c + dc - pc0)] < patch[rc_, np.uint64(c - pc0)]
                                codes[ro, np.uint64(c - c0)] |= np.uint64(darker) << bit
                        bit += np.uint64(1)
            for r in range(r0, r1):
                for c in range(c0, c1):
                    b = k - offset[r, c]
                    if b < 0 or b >= width[r, c]:
                        continue
                    at = start[r, c] + b
                    if want_census:
                        if ok[r - r0, c - c0]:
                            x = ref_code[r, c] ^ codes[r - r0, c - c0]
                            bits = _popcount64(x) + np.uint64(extra) * _popcount64(x & np.uint64(inner_mask))
                            census_out[at] = np.uint8(min((bits * np.uint64(scale16) + np.uint64(32768))
                                                          >> np.uint64(16), np.uint64(cmax)))
                        else:
                            census_out[at] = cmax
                    if want_table:
                        v = patch[r - pr0, c - pc0]
                        a = ref_levels[r, c]
                        if a >= 0 and np.isfinite(v):
                            q = np.floor((np.float64(v) - q_low) / q_span * bins)
                            q = min(max(q, 0.0), bins - 1.0)
                            table_out[at] = table[a, int(q)]
                        else:
                            table_out[at] = cmax


@jit(parallel=True, cache=True)
def curve_points(lat_c, lat_r, inv_g, inv_m, hypothesis, image, x0, y0, inv_f, out_c, out_r, out_v):
    """Every grid pixel's curve at its own fractional hypothesis (NaN where it is NaN), from the lattice as
    ``SweepGeometry.positions`` interpolates it: target (col, row) into ``out_c``, ``out_r`` and, where
    ``out_v`` is not empty, the image's sample there (``_sample_curve``)."""
    n_rows, n_cols = hypothesis.shape
    n_k = lat_c.shape[0]
    want_values = out_v.size > 0
    for i in prange(n_rows):
        node_c = np.empty(n_k)
        node_r = np.empty(n_k)
        for j in range(n_cols):
            k = hypothesis[i, j]
            if not np.isfinite(k):
                out_c[i, j] = np.nan
                out_r[i, j] = np.nan
                if want_values:
                    out_v[i, j] = np.nan
                continue
            _curve_nodes(lat_c, lat_r, inv_g, i, j, node_c, node_r)
            w = np.float64(k) * inv_m
            n = min(int(w), n_k - 2)
            q = w - n
            out_c[i, j] = (1.0 - q) * node_c[n] + q * node_c[n + 1]
            out_r[i, j] = (1.0 - q) * node_r[n] + q * node_r[n + 1]
            if want_values:
                out_v[i, j] = _sample_curve(node_c, node_r, inv_m, np.float64(k), image, x0, y0, inv_f)


@jit(cache=True)
def _sample_vector(node_c, node_r, inv_m, k, image, x0, y0, inv_f, out):
    """As ``_sample_curve``, for an image of vectors (rows, cols, n): the bilinear sample into ``out``; False
    (``out`` undefined) outside or next to an invalid (NaN) vector of weight > 0."""
    x, y = _curve_position(node_c, node_r, inv_m, k, x0, y0, inv_f)
    inside, ix, iy, ix1, iy1, fx, fy = _bilinear_cell(x, y, image.shape[0], image.shape[1])
    if not inside:
        return False
    w00 = (np.float32(1.0) - fx) * (np.float32(1.0) - fy)
    w01 = fx * (np.float32(1.0) - fy)
    w10 = (np.float32(1.0) - fx) * fy
    w11 = fx * fy
    for o in range(out.shape[0]):
        v = w00 * image[iy, ix, o]
        if w01 > 0:
            v += w01 * image[iy, ix1, o]
        if w10 > 0:
            v += w10 * image[iy1, ix, o]
        if w11 > 0:
            v += w11 * image[iy1, ix1, o]
        if not np.isfinite(v):
            return False
        out[o] = v
    return True


@jit(parallel=True, cache=True)
def band_descriptor_costs(ref_desc, ref_valid, image, x0, y0, inv_f, lat_c, lat_r, inv_g, inv_m, start, width,
                          offset, cost_max, out, seen):
    """Structure costs of a height sweep into a ragged volume: for every grid pixel and hypothesis of its band,
    the target's descriptor (``image``: (rows, cols, n) float32, NaN invalid) sampled bilinearly along the
    pixel's curve, and ``cost_max (1 - rho) / 2`` rounded, rho the dot product of the reference's unit
    descriptor with the sample over its length (the middle where the sample has no length); cost_max where
    either side is invalid.  ``seen`` as ``band_costs``."""
    n_rows, n_cols = ref_valid.shape
    n_k = lat_c.shape[0]
    n_o = ref_desc.shape[2]
    cmax = np.uint8(cost_max)
    half = np.float32(0.5) * np.float32(cost_max)
    for r in prange(n_rows):
        node_c = np.empty(n_k)
        node_r = np.empty(n_k)
        b = np.empty(n_o, np.float32)
        for c in range(n_cols):
            _curve_nodes(lat_c, lat_r, inv_g, r, c, node_c, node_r)
            s0 = start[r, c]
            k0 = offset[r, c]
            for q in range(width[r, c]):
                if not _sample_vector(node_c, node_r, inv_m, np.float64(k0 + q), image, x0, y0, inv_f, b):
                    out[s0 + q] = cmax
                    continue
                seen[r, c] = True
                if not ref_valid[r, c]:
                    out[s0 + q] = cmax
                    continue
                dot = np.float32(0.0)
                nn = np.float32(0.0)
                for o in range(n_o):
                    dot += ref_desc[r, c, o] * b[o]
                    nn += b[o] * b[o]
                if nn <= np.float32(1e-12):
                    out[s0 + q] = np.uint8(int(half + np.float32(0.5)))
                    continue
                rho = dot / np.sqrt(nn)
                rho = min(max(rho, np.float32(-1.0)), np.float32(1.0))
                out[s0 + q] = np.uint8(int(half * (np.float32(1.0) - rho) + np.float32(0.5)))
