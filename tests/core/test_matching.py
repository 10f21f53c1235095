"""The SGM engine's public entries: match_rectified, mutual information, the hierarchy.

Truth: analytic cases (a constant shift, identical and independent images for MI) and the
synthetic pairs of core.matching.synthetic, whose disparity is exact (tests in
test_matching_synthetic.py); OpenCV's StereoSGBM is the peer on the same pairs.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from sar_optical_stereo.core.errors import Cancelled, InputError
from sar_optical_stereo.core.matching import match_rectified, mi
from sar_optical_stereo.core.matching.evaluate import disparity_errors
from sar_optical_stereo.core.matching.opencv_baseline import opencv_sgbm
from sar_optical_stereo.core.matching.synthetic import rectified_pair
from sar_optical_stereo.core.progress import CallbackProgress

D_RANGE = (0, 48)
SHAPE = (240, 320)


def _shifted(shift=11, shape=(80, 120), seed=3):
    rng = np.random.default_rng(seed)
    ref = ndimage.gaussian_filter(rng.random(shape), 1.0).astype(np.float32)
    tgt = np.roll(ref, -shift, axis=1)
    return ref, tgt


@pytest.fixture(scope="module")
def pairs():
    return {(kind, rad): rectified_pair(kind, shape=SHAPE, d_range=D_RANGE, radiometry=rad, seed=0)
            for kind in ("smooth", "steps", "city") for rad in ("same", "nonlinear", "inverted")}


def _bad(disparity, pair):
    return disparity_errors(disparity, pair.disparity, pair.occluded, d_range=D_RANGE)


# --- analytic cases -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("cost,levels", [("census", 1), ("census", 3), ("mi", 3), ("weighted", 2)])
def test_constant_shift_is_found_exactly(cost, levels):
    ref, tgt = _shifted()
    d = match_rectified(ref, tgt, 0, 31, cost=cost, levels=levels)
    inner = d[5:-5, 40:-5]  # columns >= 31 + 5 have every hypothesis inside the target
    assert np.isfinite(inner).mean() > 0.999  # measured 100 % (5250 pixels), both passes
    # every pixel on the whole-pixel shift; the parabola through neighbours whose costs are not symmetric (other
    # texture on either side) moves off it by a little: measured max 0.21-0.32 px, median 0.034-0.047 px (both
    # passes the same)
    err = np.abs(inner - 11)
    assert np.nanmax(err) < 0.45
    assert np.nanmedian(err) < 0.07


def test_negative_disparities_and_no_subpixel():
    ref, tgt = _shifted(shift=-7)
    d = match_rectified(ref, tgt, -12, 4, paths=8, subpixel=False, lr_check=False)
    inner = d[5:-5, 5:-20]
    assert np.all(inner == -7)


def test_invalid_reference_pixels_stay_invalid():
    ref, tgt = _shifted()
    ref[30:40, 60:70] = np.nan
    d = match_rectified(ref, tgt, 0, 31)
    assert np.isnan(d[30:40, 60:70]).all()
    assert np.isfinite(d[50:70, 60:100]).mean() > 0.995  # measured 100 % (800 pixels), both passes


def test_min_region_size_removes_small_islands():
    ref, tgt = _shifted()
    tgt[20:24, 50:54] = np.random.default_rng(9).random((4, 4))  # a small patch that matches nothing
    a = match_rectified(ref, tgt, 0, 31, lr_check=False, p1=2, p2=6, p2_gamma=0)
    b = match_rectified(ref, tgt, 0, 31, lr_check=False, p1=2, p2=6, p2_gamma=0, min_region_size=40)
    islands = (np.isfinite(a) & ~np.isfinite(b))[5:-5, 40:-5]  # where every hypothesis lies inside the target
    inner = a[5:-5, 40:-5]
    assert islands.sum() > 0
    # the small wrong regions around the corrupted patch (reference columns 61-65) go; a right pixel among them
    # is an island too (measured: 8 of 9 removed pixels wrong, both passes)
    assert np.mean(np.abs(inner[islands] - 11) > 1) >= 0.8
    assert np.isfinite(b[5:-5, 40:-5]).mean() > 0.995  # measured 99.83 % (0.17 % removed), both passes


def test_bad_arguments_are_refused_with_a_reason():
    ref, tgt = _shifted()
    with pytest.raises(InputError, match="Unknown cost"):
        match_rectified(ref, tgt, 0, 10, cost="sad")
    with pytest.raises(InputError, match="empty"):
        match_rectified(ref, tgt, 5, 4)
    with pytest.raises(InputError, match="one size"):
        match_rectified(ref, tgt[:, :-1], 0, 10)
    with pytest.raises(InputError, match="levels"):
        match_rectified(ref, tgt, 0, 10, levels=0)
    with pytest.raises(InputError, match="no valid pixel"):
        match_rectified(np.full_like(ref, np.nan), tgt, 0, 10)
    with pytest.raises(InputError, match="8 or 16"):
        match_rectified(ref, tgt, 0, 10, paths=4)


def test_progress_rises_and_cancel_stops_without_harm():
    ref, tgt = _shifted(shape=(200, 150))
    seen = []
    match_rectified(ref, tgt, 0, 31, levels=2, progress=CallbackProgress(on_progress=seen.append))
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) > 4

    calls = []

    def cancelled():
        calls.append(1)
        return len(calls) > 3  # after a few checks, i.e. inside the aggregation

    with pytest.raises(Cancelled):
        match_rectified(ref, tgt, 0, 31, progress=CallbackProgress(is_cancelled=cancelled))
    d = match_rectified(ref, tgt, 0, 31)  # the reused buffers are sound after a cancel
    assert np.nanmedian(d[5:-5, 40:-5]) == pytest.approx(11, abs=0.07)  # one right value; measured 11.0


# --- mutual information ------------------------------------------------------------------------------------


def test_mi_table_of_identical_images_is_the_diagonal():
    bins = 16
    hist = np.eye(bins) * 100.0
    table = mi.mi_table(hist, sigma=0.0)
    # mi(i, i) = h1 + h2 - h12 = log B (analytic, no Parzen window)
    # round-off: three entropies of 16 terms, each ~16 eps |log p| <= 16 x 2.2e-16 x 2.8 = 1e-14, i.e. a relative
    # 1e-14 / log 16 ~ 4e-15 each; 1e-12 leaves 80x (measured exact, both passes)
    np.testing.assert_allclose(np.diag(table.mi), np.log(bins), rtol=1e-12)
    assert np.all(np.diag(table.cost) == 0)
    off = ~np.eye(bins, dtype=bool)
    assert np.all(table.cost[off] == 63)


def test_mi_table_of_independent_images_is_flat():
    p1 = np.random.default_rng(2).random(12)
    p2 = np.random.default_rng(3).random(12)
    table = mi.mi_table(np.outer(p1, p2) * 1e6, sigma=0.0)
    # log p(a, b) - log p(a) - log p(b) of an exact product: the round-off of the normalising sums (144 terms,
    # ~144 eps = 3e-14) and of three logs; 1e-9 nats is far below the 1/63 of the range a cost level spans
    # (measured 1.8e-15, both passes)
    np.testing.assert_allclose(table.mi, 0.0, atol=1e-9)


def test_quantiser_and_joint_histogram():
    q = mi.Quantiser(0.0, 1.0, bins=4)
    np.testing.assert_array_equal(q(np.array([-1.0, 0.1, 0.3, 0.74, 0.99, 5.0, np.nan])), [0, 0, 1, 2, 3, 3, -1])
    a = np.array([0, 1, 1, 3, -1])
    b = np.array([2, 2, 2, 0, 1])
    h = mi.joint_histogram(a, b, bins=4)
    expect, _, _ = np.histogram2d(a[:4], b[:4], bins=4, range=[[0, 4], [0, 4]])
    np.testing.assert_array_equal(h, expect)


def test_mi_copes_with_inverted_radiometry_where_census_cannot(pairs):
    for kind in ("steps", "city"):
        pair = pairs[(kind, "inverted")]
        census = _bad(match_rectified(pair.left, pair.right, *D_RANGE, cost="census"), pair)
        mutual = _bad(match_rectified(pair.left, pair.right, *D_RANGE, cost="mi", levels=4), pair)
        # measured (both passes): census 100 % bad on both (an inversion flips every Census bit: by definition,
        # not a weakness to fix); MI 0.65 % (steps) and 1.15 % (city)
        assert census["bad"] > 0.9
        assert mutual["bad"] < 0.02
        assert mutual["median_abs"] < 0.3  # px; measured 0.24 (steps), 0.14 (city)


# --- accuracy next to OpenCV -----------------------------------------------------------------------------------

# bad-pixel rates (error > 1 px, invalid counted bad, occlusions and the left strip without every hypothesis
# excluded) measured on these pairs: (ours census 16 paths + LR, OpenCV HH default penalties, OpenCV HH with ours)
MEASURED = {
    ("smooth", "same"): (0.0020, 0.0072, 0.0059),
    ("smooth", "nonlinear"): (0.0068, 0.0174, 0.0079),
    ("steps", "same"): (0.0111, 0.0197, 0.0213),
    ("steps", "nonlinear"): (0.0129, 0.0900, 0.0440),
    ("city", "same"): (0.0263, 0.0255, 0.0315),
    ("city", "nonlinear"): (0.0299, 0.3466, 0.0580),
}
# (before the nearest neighbours' Census bits counted 3 times and the images' edge pixels repeated beyond them:
# ours 0.92, 1.36, 1.76, 1.92, 4.42, 4.73 %)


@pytest.mark.parametrize("key", sorted(MEASURED))
def test_census_16_paths_next_to_opencv_hh(pairs, key):
    from sar_optical_stereo.core.matching.rectified import DEFAULT_PENALTIES

    pair = pairs[key]
    ours = _bad(match_rectified(pair.left, pair.right, *D_RANGE, cost="census", paths=16, lr_check=True,
                                lr_threshold=1.0), pair)
    p1, p2, _ = DEFAULT_PENALTIES["census"]
    cv_default = _bad(opencv_sgbm(pair.left, pair.right, *D_RANGE, mode="hh", lr_threshold=1), pair)
    cv_same = _bad(opencv_sgbm(pair.left, pair.right, *D_RANGE, p1=p1, p2=p2, mode="hh", lr_threshold=1), pair)
    m_ours, m_cv, m_cv_same = MEASURED[key]
    # ceilings at the measured figures (+20 % relative, +0.2 points; the same figures in both passes): ours must not
    # get worse, and the OpenCV peer must not be broken (a failing peer would make the comparisons below empty);
    # either getting better is fine
    for got, want in ((ours["bad"], m_ours), (cv_default["bad"], m_cv), (cv_same["bad"], m_cv_same)):
        assert got < 1.2 * want + 0.002
    best_cv = min(cv_default["bad"], cv_same["bad"])
    # the goal: fewer bad pixels than OpenCV HH with the same penalties and LR threshold, on every pair
    assert ours["bad"] < cv_same["bad"]
    if key == ("city", "same"):
        # OpenCV's own penalties keep its pixel-wise cost 0.08 points ahead at the city's many roof edges
        assert ours["bad"] < best_cv + 0.003
    else:
        assert ours["bad"] < best_cv


def test_weighted_cost_sits_between(pairs):
    pair = pairs[("steps", "nonlinear")]
    w = _bad(match_rectified(pair.left, pair.right, *D_RANGE, cost="weighted", levels=4), pair)
    assert w["bad"] < 0.012  # measured 0.83 % (both passes)


def _small_regions_reference(values, min_size, max_diff=1.0):
    """A plain breadth-first flood fill: 4-neighbours whose values differ by at most max_diff are connected;
    regions of fewer than min_size pixels become NaN."""
    from collections import deque

    out = values.astype(np.float64).copy()
    seen = ~np.isfinite(values)
    rows, cols = values.shape
    for r0 in range(rows):
        for c0 in range(cols):
            if seen[r0, c0]:
                continue
            region, todo = [], deque([(r0, c0)])
            seen[r0, c0] = True
            while todo:
                r, c = todo.popleft()
                region.append((r, c))
                for rr, cc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                    if 0 <= rr < rows and 0 <= cc < cols and not seen[rr, cc] \
                            and abs(values[rr, cc] - values[r, c]) <= max_diff:
                        seen[rr, cc] = True
                        todo.append((rr, cc))
            if len(region) < min_size:
                for r, c in region:
                    out[r, c] = np.nan
    return out


@pytest.mark.parametrize("offset, spread", [(0.0, 40), (2030.0, 40), (2100.0, 40), (0.0, 3000)])
def test_small_regions_are_removed_whatever_the_values(offset, spread):
    """Hypothesis indices across and above 2047 (offset) and spans beyond int16 at 1/16 (3,000: spread)
    filter as small ones do.  Before, index x 16 overflowed int16 (2100 x 16 -> -31936)."""
    from sar_optical_stereo.core.matching.filters import remove_small_regions

    rng = np.random.default_rng(5)
    values = offset + np.repeat(np.repeat(rng.integers(0, spread, (8, 8)), 5, axis=0), 5, axis=1).astype(np.float32)
    values[rng.random(values.shape) < 0.08] = np.nan  # invalid pixels
    speckles = rng.random(values.shape) < 0.05
    values[speckles] = offset + spread + 500 + rng.integers(0, 3, speckles.sum())  # far off: small regions
    got = remove_small_regions(values, 10)
    expected = _small_regions_reference(values, 10)
    np.testing.assert_array_equal(np.isnan(got), np.isnan(expected))
    np.testing.assert_array_equal(got[np.isfinite(got)], values[np.isfinite(got)])  # kept values unchanged
    assert np.isnan(got[speckles & np.isfinite(values)]).mean() > 0.9  # the speckles went


def test_small_regions_refuse_a_span_int16_cannot_hold():
    from sar_optical_stereo.core.errors import InputError
    from sar_optical_stereo.core.matching.filters import remove_small_regions

    with pytest.raises(InputError, match="at most 32766"):
        remove_small_regions(np.array([[0.0, 40000.0]], np.float32), 2)
