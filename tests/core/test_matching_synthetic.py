"""Synthetic rectified pairs (core/matching/synthetic), their evaluation and the OpenCV baseline.

The generator is checked independently of its own machinery: the target is re-rendered from the
reference image, the truth disparity and the occlusion mask alone (interpolating the reference at
the position ``s`` with ``s - d(s) = col``), and the occlusion mask is compared with brute-force
z-buffers over the truth disparity map.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.lib.stride_tricks import sliding_window_view
from scipy import ndimage

from sar_optical_stereo.core.matching.evaluate import disparity_errors, evaluation_mask
from sar_optical_stereo.core.matching.opencv_baseline import _range_layout, block_penalties, opencv_sgbm, to_uint8
from sar_optical_stereo.core.matching.synthetic import (
    KINDS,
    Scene,
    Texture,
    nearest_crossings,
    rectified_pair,
    render_pair,
)

# ------------------------------------------------------------------------------------------------
# independent re-rendering of the target from the reference


def _lagrange(t, taps):
    """Lagrange interpolation weights at ``t`` in [0, 1) on the nodes ``-(taps/2 - 1) .. taps/2``."""
    nodes = np.arange(-(taps // 2 - 1), taps // 2 + 1)
    weights = []
    for k in nodes:
        w = np.ones_like(t)
        for q in nodes:
            if q != k:
                w = w * (t - q) / (k - q)
        weights.append(w)
    return nodes, weights


def _rerender_target(left, disparity, occluded, taps=6):
    """The target predicted from the reference: ``(value, disparity)`` per target pixel, NaN where unknown.

    Target pixel ``c`` of a row is predicted where two neighbouring visible reference pixels
    ``j, j + 1`` of one smooth surface (jump < 0.5 px, no crease: second difference < 0.05 px over
    the interpolator's support) straddle it (``j - d_j <= c < j + 1 - d_{j+1}``): the reference is
    interpolated (6-point Lagrange) at ``s = j + (c - j + d_j) / (1 - d_{j+1} + d_j)``.
    """
    rows, cols = left.shape
    d = disparity.astype(np.float64)
    img = left.astype(np.float64)
    pair = ~occluded[:, :-1] & ~occluded[:, 1:] & (np.abs(np.diff(d, axis=1)) < 0.5)
    pair[:, 1:] &= np.abs(np.diff(d, 2, axis=1)) < 0.05
    half = taps // 2
    good = np.zeros_like(pair)
    window = sliding_window_view(pair, 2 * half - 1, axis=1).all(axis=-1)  # pairs j - half + 1 .. j + half - 1
    good[:, half - 1:half - 1 + window.shape[1]] = window
    r, j = np.nonzero(good)
    t0 = j - d[r, j]
    t1 = j + 1 - d[r, j + 1]
    value = np.full((rows, cols), np.nan)
    disp = np.full((rows, cols), np.nan)
    claims = np.zeros((rows, cols), np.int64)
    for extra in (0, 1):  # t1 - t0 < 1.5: at most two target pixels per pair
        c = np.ceil(t0).astype(np.int64) + extra
        keep = (c >= 0) & (c < cols) & (c < t1)
        rr, jj, cc = r[keep], j[keep], c[keep]
        frac = (cc - t0[keep]) / (t1[keep] - t0[keep])
        nodes, weights = _lagrange(frac, taps)
        value[rr, cc] = sum(w * img[rr, jj + k] for k, w in zip(nodes, weights))
        disp[rr, cc] = d[rr, jj] + frac * (d[rr, jj + 1] - d[rr, jj])
        np.add.at(claims, (rr, cc), 1)
    value[claims > 1] = np.nan
    return value, disp


@pytest.mark.parametrize(("kind", "tilt"), [(k, 0.0) for k in KINDS] + [("city", -0.5)])
def test_target_rerendered_from_reference_agrees(kind, tilt):
    pair = rectified_pair(kind, noise=0.0, radiometry="same", tilt=tilt)
    value, disp = _rerender_target(pair.left, pair.disparity, pair.occluded)
    known = np.isfinite(value)
    # the target's own truth agrees with the disparity interpolated from the reference: the same
    # surface point; the few exceptions are slivers of another surface seen between two reference samples
    same_point = known & (np.abs(disp - pair.right_disparity) < 5e-3)
    # measured (both passes): no exception but 1 of 58 758 pixels (slanted); 1e-4 leaves ~6 pixels
    assert same_point.sum() >= 0.9999 * known.sum()
    assert same_point.sum() >= 0.75 * (~pair.right_occluded).sum()  # most of the visible target is checked
    err = value[same_point] - pair.right[same_point]
    # measured (240 x 320, d 0..48, seed 0; both passes the same): RMS 0.0018-0.0038, max 0.022-0.032
    # (6-point Lagrange on a texture with 1 px detail; intensities in [0, 1], surface contrast 0.45-0.8);
    # 85-98 % of the visible target pixels are checked
    assert np.sqrt(np.mean(err**2)) < 0.005
    assert np.abs(err).max() < 0.045
    # and the test is sharp: the truth off by 0.05 px gives an RMS of 0.0050 (0.0019 right)
    if kind == "steps":
        shifted, _ = _rerender_target(pair.left, pair.disparity + 0.05, pair.occluded)
        off = shifted[same_point] - pair.right[same_point]
        assert np.sqrt(np.nanmean(off**2)) > 2 * np.sqrt(np.mean(err**2))


# ------------------------------------------------------------------------------------------------
# occlusions against brute-force z-buffers over the truth disparity


def _brute_layers(disp, jump=0.5):
    """Floating layers: the reference surface, linear between the centres of neighbouring pixels that
    differ by less than ``jump`` and extended by half a pixel at a constant disparity at every jump,
    is projected into the target; j is hidden when a piece nearer by more than ``jump`` covers its
    target position ``j + 0.5 - d_j``."""
    rows, cols = disp.shape
    d = disp.astype(np.float64)
    k = np.arange(cols)
    out = np.zeros(disp.shape, bool)
    for r in range(rows):
        dr = d[r]
        joined = np.abs(np.diff(dr)) < jump
        # pieces (x0, d0) -> (x1, d1): between joined centres, and half pixels at the ends of runs
        left_end = np.r_[True, ~joined]
        right_end = np.r_[~joined, True]
        x0 = np.concatenate([k[:-1][joined] + 0.5, k[left_end] + 0.0, k[right_end] + 0.5])
        x1 = np.concatenate([k[:-1][joined] + 1.5, k[left_end] + 0.5, k[right_end] + 1.0])
        d0 = np.concatenate([dr[:-1][joined], dr[left_end], dr[right_end]])
        d1 = np.concatenate([dr[1:][joined], dr[left_end], dr[right_end]])
        p0, p1 = x0 - d0, x1 - d1
        p = k + 0.5 - dr
        t = (p[:, None] - p0[None, :]) / (p1 - p0)[None, :]
        inside = (t >= 0) & (t <= 1)
        d_at = d0[None, :] + t * (d1 - d0)[None, :]
        out[r] = (inside & (d_at > dr[:, None] + jump)).any(axis=1)
    return out | (k - d < 0) | (k - d > cols - 1)


def _brute_solid(disp, jump=1.0):
    """Solid under the reference surface (linear between pixel centres, vertical walls at jumps of at
    least ``jump``): j is hidden when the target ray from its point (``x - d`` constant, d rising with
    x) passes below that surface to its right."""
    rows, cols = disp.shape
    d = disp.astype(np.float64)
    k = np.arange(cols)
    out = np.zeros(disp.shape, bool)
    for r in range(rows):
        dr = d[r]
        ahead = k[None, :] > k[:, None]
        ray = dr[:, None] + (k[None, :] - k[:, None])  # ray height at centres k + 0.5
        hidden = (ahead & (dr[None, :] > ray + 1e-6)).any(axis=1)
        top = np.maximum(dr[:-1], dr[1:])  # wall between k and k + 1, at x = k + 1
        wall = np.abs(np.diff(dr)) >= jump
        kb = k[:-1]
        ray_b = dr[:, None] + (kb[None, :] + 0.5 - k[:, None])
        hidden |= ((kb[None, :] >= k[:, None]) & wall[None, :] & (top[None, :] > ray_b + 1e-6)).any(axis=1)
        out[r] = hidden
    return out | (k - d < 0) | (k - d > cols - 1)


def _near_edges(mask, disp):
    """Within 1 px (along rows) of an edge of ``mask`` or of a disparity jump over 0.5 px."""
    edge = np.zeros(mask.shape, bool)
    edge[:, 1:] |= mask[:, 1:] != mask[:, :-1]
    edge[:, :-1] |= mask[:, 1:] != mask[:, :-1]
    jump = np.abs(np.diff(disp, axis=1)) > 0.5
    edge[:, 1:] |= jump
    edge[:, :-1] |= jump
    return ndimage.binary_dilation(edge, np.ones((1, 3), bool))


@pytest.mark.parametrize("kind", KINDS)
def test_occlusions_match_brute_force_zbuffer(kind):
    d_max = 32
    mismatched = near = checked = 0
    for seed in (0, 1):
        pair = rectified_pair(kind, shape=(40, 96), d_range=(0, d_max), noise=0.0, seed=seed)
        brute = _brute_solid(pair.disparity) if kind == "city" else _brute_layers(pair.disparity)
        # a surface outside the reference image (x > cols) can hide a pixel whose target ray reaches it
        cols = pair.shape[1]
        reach_in = np.arange(cols)[None, :] + (d_max - pair.disparity) < cols - 1
        wrong = (brute != pair.occluded) & reach_in
        mismatched += int(wrong.sum())
        near += int((wrong & _near_edges(pair.occluded, pair.disparity)).sum())
        checked += int(reach_in.sum())
        assert pair.occluded.any()
    # measured (both passes): 0 (smooth, city), 5 of 5455 (slanted), 11 of 5240 (steps: 0.21 %) checked
    # pixels over the two pairs, all at an edge (the brute force puts edges at half pixels, the scene at
    # sub-pixel positions: ellipses, slanted patches)
    assert mismatched <= 0.005 * checked
    assert near == mismatched


def test_hand_made_scene_is_exact():
    rows, cols = 4, 40
    scene = Scene((rows, cols))
    r = np.arange(rows)
    # background d = 2 everywhere, a fronto-parallel patch d = 7 over x in [20, 30) in every row
    scene.add(r, -20.0, 2.0, 80.0, 2.0, 0.0, 100.0, 0.5, 0.2, 0)
    scene.add(r, 20.0, 7.0, 30.0, 7.0, 300.0, 310.0, 0.5, 0.2, 9)
    texture = Texture(16, 512, "random", np.random.default_rng(3))
    left, right, disp, occ, rdisp, rocc = render_pair(scene, texture)
    expected = np.full(cols, 2.0)
    expected[20:30] = 7.0
    assert np.all(disp == expected[None, :])
    # hidden: cols 0, 1 (col - 2 < 0) and the background whose target position falls under the patch,
    # x + 0.5 - 2 in [13, 23] -> cols 15..19
    hidden = np.zeros(cols, bool)
    hidden[[0, 1, 15, 16, 17, 18, 19]] = True
    assert np.array_equal(occ, np.broadcast_to(hidden, occ.shape))
    # integer disparities: the target is the reference shifted, exactly
    j = np.flatnonzero(~hidden)
    d = expected[j].astype(int)
    np.testing.assert_allclose(right[:, j - d], left[:, j], rtol=0, atol=1e-12)
    # the target sees the patch over x - 7 in [13, 23) -> cols 13..22; background cols 38, 39 (x + 2 > 40)
    # and the part the patch hides in the reference (x in [20, 30) at d = 2 -> cols 18..27 minus the patch)
    target = np.full(cols, 2.0)
    target[13:23] = 7.0
    assert np.all(rdisp == target[None, :])
    assert np.array_equal(np.flatnonzero(rocc[0]), [23, 24, 25, 26, 27, 38, 39])


def test_nearest_crossings_takes_the_largest_disparity():
    # two segments in row 0 crossing the same rays; the nearer (d = 5) wins where both are seen
    seg = Scene((1, 10))
    seg.add(0, 0.0, 1.0, 10.0, 1.0, 0.0, 10.0, 1.0, 0.0)
    seg.add(0, 5.0, 5.0, 9.0, 5.0, 0.0, 4.0, 1.0, 0.0)
    s = seg.segments()
    index, t = nearest_crossings(s, 1.0, np.zeros(4, int), np.array([0.5, 1.5, 3.5, 8.5]))
    # target positions x - d: far segment covers [-1, 9], near one [0, 4]
    assert index.tolist() == [1, 1, 1, 0]
    np.testing.assert_allclose(t, [0.125, 0.375, 0.875, 0.95])


def test_pair_contents_and_determinism():
    a = rectified_pair("city", shape=(60, 80), d_range=(3, 20), seed=5)
    b = rectified_pair("city", shape=(60, 80), d_range=(3, 20), seed=5)
    c = rectified_pair("city", shape=(60, 80), d_range=(3, 20), seed=6)
    for arr in (a.left, a.right, a.disparity):
        assert arr.dtype == np.float32 and arr.shape == (60, 80)
    assert a.left.min() >= 0 and a.left.max() <= 1 and a.right.min() >= 0 and a.right.max() <= 1
    assert a.disparity.min() >= 3 and a.disparity.max() <= 20
    assert np.array_equal(a.valid, ~a.occluded)
    assert np.array_equal(a.left, b.left) and np.array_equal(a.disparity, b.disparity)
    assert not np.array_equal(a.left, c.left)
    with pytest.raises(ValueError):
        rectified_pair("unknown")


@pytest.mark.parametrize("radiometry", ["same", "nonlinear", "inverted"])
def test_target_radiometry(radiometry):
    pair = rectified_pair("steps", shape=(40, 64), d_range=(0, 16), radiometry=radiometry, noise=0.0)
    clean = pair.right_clean.astype(np.float64)
    expected = {"same": clean, "nonlinear": 0.1 + 0.8 * np.sqrt(clean), "inverted": 0.9 - 0.8 * np.sqrt(clean)}
    # float32 images in [0, 1]: a few float32 roundings of 6e-8 each (measured 4.4e-8, both passes); 1e-6 is 17 ulp
    np.testing.assert_allclose(pair.right, expected[radiometry], rtol=0, atol=1e-6)
    np.testing.assert_array_equal(pair.left, pair.left_clean)


# ------------------------------------------------------------------------------------------------
# evaluate.py on hand-made cases


def test_disparity_errors_counts():
    truth = np.array([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])
    occluded = np.array([[False, True, False, False], [False, False, False, True]])
    estimate = np.array([[1.5, 9.0, np.nan, 6.0], [5.0, 4.0, 7.25, np.nan]])
    s = disparity_errors(estimate, truth, occluded, threshold=1.0)
    # evaluated: 6 pixels; invalid: (0, 2); finite errors 0.5, 2.0, 0.0, -2.0, 0.25 -> bad 2 + 1 invalid
    assert (s["n_region"], s["n_occluded"], s["n_evaluated"]) == (8, 2, 6)
    assert (s["n_finite"], s["n_invalid"], s["n_bad"], s["n_occluded_finite"]) == (5, 1, 3, 1)
    assert s["bad"] == pytest.approx(3 / 6) and s["invalid"] == pytest.approx(1 / 6)
    assert s["bad_finite"] == pytest.approx(2 / 5)
    assert s["median_abs"] == pytest.approx(0.5)
    assert s["mean_abs"] == pytest.approx(4.75 / 5)
    assert s["rms"] == pytest.approx(np.sqrt((0.25 + 4 + 0 + 4 + 0.0625) / 5))
    assert s["bias"] == pytest.approx(0.75 / 5)
    assert s["max_abs"] == pytest.approx(2.0)
    # an error equal to the threshold is not bad
    assert disparity_errors(truth + 1.0, truth, np.zeros_like(occluded))["n_bad"] == 0


def test_disparity_errors_region():
    shape = (5, 10)
    m = evaluation_mask(shape, margin=1)
    assert m.sum() == 3 * 8 and not m[0].any() and not m[:, -1].any()
    # d in 2..4 over 10 columns: col - 4 >= 0 and col - 2 <= 9 -> cols 4..9
    m = evaluation_mask(shape, d_range=(2, 4))
    assert np.flatnonzero(m[0]).tolist() == [4, 5, 6, 7, 8, 9]
    m = evaluation_mask(shape, d_range=(-3, 1))
    assert np.flatnonzero(m[0]).tolist() == [1, 2, 3, 4, 5, 6]
    truth = np.zeros(shape)
    s = disparity_errors(np.full(shape, np.nan), truth, np.ones(shape, bool))
    assert s["n_evaluated"] == 0 and np.isnan(s["bad"]) and np.isnan(s["median_abs"])


# ------------------------------------------------------------------------------------------------
# the OpenCV baseline


def test_range_layout():
    assert _range_layout(0, 48) == (0, 64, 15)  # 49 hypotheses -> 64, 15 above (images padded)
    assert _range_layout(20, 48) == (17, 32, 0)  # 29 -> 32, 3 below
    assert _range_layout(2, 40) == (0, 48, 7)  # 39 -> 48, 2 below, 7 above
    assert _range_layout(-5, 10) == (-5, 16, 0)
    assert _range_layout(-5, 20) == (-5, 32, 6)
    assert block_penalties(8, 32, 3) == (72, 288)
    np.testing.assert_array_equal(to_uint8(np.array([-1.0, 0.0, 0.5, 1.0, 2.0, np.nan])), [0, 0, 128, 255, 255, 0])


def test_opencv_sgbm_on_steps():
    cv2 = pytest.importorskip("cv2")
    pair = rectified_pair("steps", shape=(120, 160), d_range=(0, 24), seed=0)
    d = opencv_sgbm(pair.left, pair.right, 0, 24, None, None, mode="hh", block_size=1)
    assert d.dtype == np.float32 and d.shape == pair.shape
    # OpenCV leaves the columns where the range leaves the target invalid: col < d_max + 1
    assert np.isnan(d[:, :25]).all() and not np.isnan(d[:, 25:]).all()
    finite = d[np.isfinite(d)]
    assert finite.min() >= -0.5 and finite.max() <= 24.5
    s = disparity_errors(d, pair.disparity, pair.occluded, 1.0, d_range=(0, 24))
    # measured (OpenCV 4.11, both passes): 2.3 % bad (> 1 px, invalid counted), 0.8 % invalid, median |error|
    # 0.079 px: ceilings that catch a broken baseline
    assert s["bad"] < 0.03
    assert s["invalid"] < 0.012
    assert s["median_abs"] < 0.1
    # NaN exactly where OpenCV says invalid (a range of 32 = 2 x 16: nothing padded)
    d32 = opencv_sgbm(pair.left, pair.right, 0, 31, 8, 32, mode="sgbm", block_size=3)
    raw = cv2.StereoSGBM_create(0, 32, 3, 8, 32, 1, 63, 0, 0, 2, cv2.STEREO_SGBM_MODE_SGBM).compute(
        to_uint8(pair.left), to_uint8(pair.right))
    np.testing.assert_array_equal(np.isnan(d32), raw == -16)
    np.testing.assert_array_equal(d32[raw != -16], raw[raw != -16] / 16.0)
    # no left-right check: fewer invalid pixels, only the left strip
    d_free = opencv_sgbm(pair.left, pair.right, 0, 31, 8, 32, mode="sgbm", block_size=3, lr_threshold=None)
    assert np.isnan(d_free).sum() == 32 * pair.shape[0] < np.isnan(d32).sum()
