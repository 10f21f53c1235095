"""The SGM engine's numba kernels against plain numpy references on small random volumes.

Every reference here is written from the definitions (Census bit strings, the path recurrence of
Hirschmueller 2008 in int64, argmin and parabola), not from the kernels, and compared exactly:
the kernels work in integers, so any difference is a bug.  The two float steps are written with
the kernels' own IEEE operations, so they too hold on any processor: the adaptive P2 (a float32
sum and division, each correctly rounded, then truncated) and the sub-pixel fraction (one float64
division of integers, stored in float32: compared within half a float32 ulp).
"""

from __future__ import annotations

import numpy as np
import pytest

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.matching import _kernels, costs, hierarchy, mi, sgm
from sar_optical_stereo.core.matching.sgm import COST_MAX, MAX_P2, PATHS


def census_reference(image, wr, wc):
    """Census codes and validity by the definition, pixel by pixel: a neighbour beyond the image's edge is the
    nearest pixel inside it (index clamped); a window holding an invalid pixel is invalid."""
    rows, cols = image.shape
    hr, hc = wr // 2, wc // 2
    codes = np.zeros((rows, cols), np.uint64)
    valid = np.zeros((rows, cols), bool)
    ok = np.isfinite(image)
    for r in range(rows):
        for c in range(cols):
            rr = np.clip(np.arange(r - hr, r + hr + 1), 0, rows - 1)
            cc = np.clip(np.arange(c - hc, c + hc + 1), 0, cols - 1)
            win = image[np.ix_(rr, cc)]
            valid[r, c] = bool(ok[np.ix_(rr, cc)].all())
            bits = [win.flat[i] < image[r, c] for i in range(wr * wc) if i != (wr * wc) // 2]
            codes[r, c] = np.uint64(sum(1 << b for b, on in enumerate(bits) if on)) if valid[r, c] else 0
    return codes, valid


def weighted_hamming(x: int, window, weight: int = costs.CENSUS_CENTRE_WEIGHT) -> tuple[int, int]:
    """(distance, its maximum) by the definition: the bits of the 8 nearest neighbours (|dr|, |dc| <= 1) count
    ``weight`` times, the others once."""
    wr, wc = window
    total = dist = bit = 0
    for dr in range(-(wr // 2), wr // 2 + 1):
        for dc in range(-(wc // 2), wc // 2 + 1):
            if dr == 0 and dc == 0:
                continue
            w = weight if abs(dr) <= 1 and abs(dc) <= 1 else 1
            dist += w * ((int(x) >> bit) & 1)
            total += w
            bit += 1
    return dist, total


def sgm_reference(cost, guide, dirs, p1, p2, gamma, offset=None, width=None):
    """Sum of the path costs L_r over the top-down directions ``dirs`` and their mirrors, in int64.

    ``offset``, ``width``: each pixel's band (hypothesis k < width[p] of pixel p is offset[p] + k of the whole
    range; the cells beyond are ignored); the predecessor's path costs are taken at the same hypothesis of the
    whole range, infinite outside its band."""
    rows, cols, n = cost.shape
    if offset is None:
        offset = np.zeros((rows, cols), np.int64)
    if width is None:
        width = np.full((rows, cols), n, np.int64)
    c64 = cost.astype(np.int64)
    total = np.zeros((rows, cols, n), np.int64)
    for sign in (1, -1):
        order_r = range(rows) if sign > 0 else range(rows - 1, -1, -1)
        order_c = list(range(cols)) if sign > 0 else list(range(cols - 1, -1, -1))
        for dy, dx in dirs:
            dy, dx = sign * dy, sign * dx
            path = np.zeros((rows, cols, n), np.int64)
            for r in order_r:
                for c in order_c:
                    w = int(width[r, c])
                    pr, pc = r + dy, c + dx
                    if not (0 <= pr < rows and 0 <= pc < cols):
                        path[r, c, :w] = c64[r, c, :w]
                        continue
                    wp = int(width[pr, pc])
                    own = path[pr, pc, :wp]
                    m = own.min()
                    shift = int(offset[r, c]) - int(offset[pr, pc])
                    # the predecessor at hypotheses -1..w of this pixel's band (the ends feed up and down)
                    ext = np.full(w + 2, 10**9, np.int64)
                    for k in range(-1, w + 1):
                        if 0 <= k + shift < wp:
                            ext[k + 1] = own[k + shift]
                    prev, up, down = ext[1:-1], ext[2:] + p1, ext[:-2] + p1
                    pen2 = p2
                    if gamma > 0:  # P2 / (1 + |dI| / gamma), in float32 as the kernel computes it, truncated
                        diff = np.abs(np.float32(guide[r, c]) - np.float32(guide[pr, pc]))
                        pen2 = int(max(np.float32(p1 + 1), np.float32(p2 * gamma) / (np.float32(gamma) + diff)))
                    best = np.minimum(np.minimum(prev, up), np.minimum(down, m + pen2))
                    path[r, c, :w] = c64[r, c, :w] + best - m
            total += path
    return total


def relative_grey_reference(image):
    low, high = np.percentile(image[np.isfinite(image)], (2, 98))
    return np.where(np.isfinite(image), (image - low) / (high - low), 0.0).astype(np.float32)


@pytest.fixture
def rng():
    return np.random.default_rng(20261215)


@pytest.mark.parametrize("window", [(3, 3), (5, 5), (7, 7), (9, 7), (3, 9)])
def test_census_transform_matches_definition(rng, window):
    image = rng.random((17, 23)).astype(np.float32)
    image[5, 7] = np.nan
    codes, valid, bits = costs.census(image, window)
    ref_codes, ref_valid = census_reference(image, *window)
    assert bits == window[0] * window[1] - 1
    np.testing.assert_array_equal(valid, ref_valid)
    np.testing.assert_array_equal(codes[valid], ref_codes[valid])


def test_census_cost_rectified_matches_hamming_definition(rng):
    ref = rng.random((12, 30)).astype(np.float32)
    tgt = rng.random((12, 30)).astype(np.float32)
    tgt[3, 4] = np.nan
    d_min, n = -3, 9
    out = costs.census_cost_rectified(ref, tgt, d_min, n, (5, 5))
    rc, rv, _ = costs.census(ref, (5, 5))
    tc, tv, _ = costs.census(tgt, (5, 5))
    expect = np.full(out.shape, COST_MAX, np.int64)
    for r in range(12):
        for c in range(30):
            for k in range(n):
                ct = c - (d_min + k)
                if rv[r, c] and 0 <= ct < 30 and tv[r, ct]:
                    h, total = weighted_hamming(rc[r, c] ^ tc[r, ct], (5, 5))
                    # the kernel's 1/65536 fixed point: at most half a unit of COST_MAX off the exact rounding
                    expect[r, c, k] = min((h * int(round(COST_MAX / total * 65536)) + 32768) >> 16, COST_MAX)
    np.testing.assert_array_equal(out, expect)
    assert (out[:, 8:, 0] < COST_MAX).mean() > 0.5  # the borders too: the edge pixels repeat beyond the image


def test_census_weighting_counts_the_nearest_neighbours_three_times():
    for window in ((3, 3), (5, 5), (7, 7), (9, 7), (3, 9)):
        mask, extra, total = costs.census_weighting(window)
        bits = window[0] * window[1] - 1
        assert bin(mask).count("1") == 8 and extra == costs.CENSUS_CENTRE_WEIGHT - 1
        assert total == bits + 8 * extra == weighted_hamming((1 << bits) - 1, window)[1]
        for b in range(bits):  # each bit's weight against the definition
            assert weighted_hamming(1 << b, window)[0] == 1 + extra * ((mask >> b) & 1)
    assert costs.census_weighting((7, 7))[2] == 64  # 40 + 8 x 3: the 7 x 7 code's distance still fits 0..64
    with pytest.raises(InputError):
        costs.census_weighting((7, 7), centre_weight=0)


def test_table_costs_match_fancy_indexing(rng):
    bins = 8
    table = rng.integers(0, COST_MAX + 1, (bins, bins)).astype(np.uint8)
    lref = rng.integers(-1, bins, (7, 15)).astype(np.int16)
    ltgt = rng.integers(-1, bins, (7, 15)).astype(np.int16)
    t = mi.MITable(table, np.zeros((bins, bins)), 1)
    out = mi.mi_cost_rectified(lref, ltgt, 1, 5, t)
    for k in range(5):
        for c in range(15):
            ct = c - 1 - k
            expect = np.full(7, COST_MAX)
            if 0 <= ct < 15:
                okk = (lref[:, c] >= 0) & (ltgt[:, ct] >= 0)
                expect = np.where(okk, table[np.maximum(lref[:, c], 0), np.maximum(ltgt[:, ct], 0)], COST_MAX)
            np.testing.assert_array_equal(out[:, c, k], expect)


def test_restrict_range(rng):
    vol = rng.integers(0, 60, (5, 6, 9)).astype(np.uint8)
    lo = rng.integers(0, 5, (5, 6)).astype(np.int32)
    hi = lo + rng.integers(0, 5, (5, 6)).astype(np.int32)
    expect = vol.copy()
    k = np.arange(9)[None, None, :]
    expect[(k < lo[..., None]) | (k > hi[..., None])] = COST_MAX
    _kernels.restrict_range(vol, lo, hi, COST_MAX)
    np.testing.assert_array_equal(vol, expect)


@pytest.mark.parametrize("paths", [8, 16])
@pytest.mark.parametrize("gamma", [0.0, 0.3])
@pytest.mark.parametrize("shape", [(9, 11, 6), (4, 13, 1), (12, 5, 7)])
def test_aggregation_matches_path_recurrence(rng, paths, gamma, shape):
    cost = rng.integers(0, COST_MAX + 1, shape).astype(np.uint8)
    guide = rng.random(shape[:2]).astype(np.float32)
    got = sgm.aggregate(cost, guide, paths=paths, p1=9, p2=70, p2_gamma=gamma).astype(np.int64)
    expect = sgm_reference(cost, relative_grey_reference(guide), PATHS[paths], 9, 70, gamma)
    np.testing.assert_array_equal(got, expect)


@pytest.mark.parametrize("paths", [8, 16])
@pytest.mark.parametrize("spread", [3, 12])
def test_ragged_aggregation_matches_path_recurrence(rng, paths, spread):
    # per-pixel bands of 1..6 hypotheses from offsets 0..spread: neighbours overlap partly (3) or often not at all
    shape = (9, 11)
    low = rng.integers(0, spread + 1, shape)
    width = rng.integers(1, 7, shape)
    bands = sgm.Bands.of(low, low + width - 1)
    flat = rng.integers(0, COST_MAX + 1, bands.size).astype(np.uint8)
    guide = rng.random(shape).astype(np.float32)
    got = sgm.aggregate_bands(flat, bands, guide, paths=paths, p1=9, p2=70, p2_gamma=0.3).astype(np.int64)
    # the reference on a dense volume whose cells beyond each band cost "infinity"
    big = 10**6
    dense = np.full(shape + (6,), big, np.int64)
    for (r, c), st in np.ndenumerate(bands.start):
        dense[r, c, : width[r, c]] = flat[st: st + width[r, c]]
    expect = sgm_reference(dense, relative_grey_reference(guide), PATHS[paths], 9, 70, 0.3, low, width)
    for (r, c), st in np.ndenumerate(bands.start):
        np.testing.assert_array_equal(got[st: st + width[r, c]], expect[r, c, : width[r, c]])
    hyp, best = sgm.select_bands(got.astype(np.uint16), bands, subpixel=False)
    for (r, c), st in np.ndenumerate(bands.start):
        assert best[r, c] == low[r, c] + int(np.argmin(got[st: st + width[r, c]]))
    # one band for all: the dense aggregation
    cost = rng.integers(0, COST_MAX + 1, shape + (6,)).astype(np.uint8)
    same = sgm.Bands.of(np.full(shape, 4), np.full(shape, 9))
    np.testing.assert_array_equal(
        sgm.aggregate_bands(cost.ravel(), same, guide, paths=paths, p1=9, p2=70, p2_gamma=0.3).reshape(cost.shape),
        sgm.aggregate(cost, guide, paths=paths, p1=9, p2=70, p2_gamma=0.3))


def test_aggregation_at_the_largest_penalties_does_not_overflow(rng):
    # worst case for the 8-bit path costs: every cost at COST_MAX next to zeros, P2 at its bound
    cost = np.where(rng.random((10, 12, 8)) < 0.5, COST_MAX, 0).astype(np.uint8)
    guide = np.zeros((10, 12), np.float32)
    got = sgm.aggregate(cost, guide, paths=16, p1=MAX_P2, p2=MAX_P2).astype(np.int64)
    expect = sgm_reference(cost, guide, PATHS[16], MAX_P2, MAX_P2, 0.0)
    np.testing.assert_array_equal(got, expect)
    assert expect.max() <= 16 * 255


def test_aggregation_bands_give_the_same_sums(rng, monkeypatch):
    cost = rng.integers(0, COST_MAX + 1, (23, 9, 5)).astype(np.uint8)
    guide = rng.random((23, 9)).astype(np.float32)
    whole = sgm.aggregate(cost, guide, paths=16, p1=5, p2=40).copy()
    monkeypatch.setattr(sgm, "BAND_CELLS", 1)  # one row per call
    banded = sgm.aggregate(cost, guide, paths=16, p1=5, p2=40)
    np.testing.assert_array_equal(banded, whole)


def test_select_matches_argmin_and_parabola(rng):
    total = rng.integers(0, 4000, (6, 7, 10)).astype(np.uint16)
    total[0, 0, :] = 5  # ties: the first index wins
    frac, best = sgm.select(total, subpixel=True)
    expect_best = np.argmin(total, axis=2)
    np.testing.assert_array_equal(best, expect_best)
    t = total.astype(np.float64)
    # the kernel divides integers in float64 (one IEEE division, as here) and stores b + f in float32: the bound is
    # half a float32 ulp of b + f < 9.5, 2**-21 = 4.8e-7 (measured 3.7e-7 parabola, 2.3e-7 equiangular, both passes)
    for r in range(6):
        for c in range(7):
            b = expect_best[r, c]
            f = 0.0
            if 0 < b < 9:
                a, m, z = t[r, c, b - 1], t[r, c, b], t[r, c, b + 1]
                if a - 2 * m + z > 0:
                    f = 0.5 * (a - z) / (a - 2 * m + z)
            assert frac[r, c] == pytest.approx(b + f, abs=1e-6)
    eq, _ = sgm.select(total, subpixel="equiangular")
    for r in range(6):
        for c in range(7):
            b = expect_best[r, c]
            f = 0.0
            if 0 < b < 9:
                a, m, z = t[r, c, b - 1], t[r, c, b], t[r, c, b + 1]
                if max(a, z) - m > 0:
                    f = 0.5 * (a - z) / (max(a, z) - m)
            assert eq[r, c] == pytest.approx(b + f, abs=1e-6)
    frac0, _ = sgm.select(total, subpixel=False)
    np.testing.assert_array_equal(frac0, expect_best.astype(np.float32))


def test_right_disparity_and_lr_check_match_definition(rng):
    rows, cols, n, d_min = 5, 14, 6, -1
    total = rng.integers(0, 300, (rows, cols, n)).astype(np.uint16)
    right = np.empty((rows, cols), np.int32)
    _kernels.right_disparity(total, d_min, np.empty((rows, cols), np.uint16), right)
    right = right[:, ::-1]
    for r in range(rows):
        for x in range(cols):
            cand = [(int(total[r, x + d_min + k, k]), k) for k in range(n) if 0 <= x + d_min + k < cols]
            assert right[r, x] == (min(cand)[1] if cand else -1)
    hyp = rng.random((rows, cols)).astype(np.float32) * (n - 1)
    ok = sgm.lr_consistent(total, hyp, d_min, 1.0)
    for r in range(rows):
        for c in range(cols):
            agree = False
            for k in {int(np.floor(hyp[r, c])), int(np.ceil(hyp[r, c]))}:
                x = c - (d_min + k)
                if 0 <= x < cols and right[r, x] >= 0 and abs(right[r, x] - k) <= 1.0:
                    agree = True
            assert ok[r, c] == agree


def test_downsample_and_pixel_ranges():
    img = np.arange(30, dtype=np.float32).reshape(5, 6)
    img[0, 0] = np.nan
    half = hierarchy.downsample(img)
    assert half.shape == (3, 3)
    assert half[0, 0] == pytest.approx((1 + 6 + 7) / 3)
    assert half[2, 1] == pytest.approx((26 + 27) / 2)  # the odd last row: its one valid row
    prior = np.full((7, 7), 10.0, np.float32)
    prior[3, 3] = 14.0
    prior[0, 6] = np.nan
    lo, hi, low, high = hierarchy.pixel_ranges(prior, 0, 40, margin=2, window=3)
    assert low[3, 3] == 8 and high[3, 3] == 16
    assert low[6, 0] == 8 and high[6, 0] == 12
    assert low[0, 6] == 0 and high[0, 6] == 40  # unknown prior nearby: the whole range
    assert (lo, hi) == (0, 40)


def test_kernel_inputs_are_checked():
    with pytest.raises(InputError, match="odd"):
        costs.census(np.zeros((9, 9), np.float32), (4, 5))
    with pytest.raises(InputError, match="64 bits"):
        costs.census(np.zeros((20, 20), np.float32), (9, 9))
    with pytest.raises(InputError, match="overflow"):
        sgm.aggregate(np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4)), p1=5, p2=MAX_P2 + 1)
    with pytest.raises(InputError, match="0..63"):
        sgm.aggregate(np.full((4, 4, 3), 64, np.uint8), np.zeros((4, 4)))
    with pytest.raises(InputError, match="8 or 16"):
        sgm.aggregate(np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4)), paths=4)
