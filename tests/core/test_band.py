"""The sweep's banded level (core.matching.band): its cost kernel against a per-slice numpy reference, and the
whole level against the rectified engine where the curves are rows.

The geometries here are affine maps with dyadic coefficients and the images hold small integers, so that every
position, bilinear weight and sample is exact in floating point: the kernel and the references agree bit for bit
on any processor (FMA or not), and any difference is a bug.
"""

from __future__ import annotations

import numpy as np
import pytest
from band_geometry import AffineGeometry, Window, _bilinear, row_geometry
from scipy import ndimage

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.matching import _kernels, costs, mi
from sar_optical_stereo.core.matching.band import curve_positions, curve_samples, match_band
from sar_optical_stereo.core.matching.evaluate import disparity_errors
from sar_optical_stereo.core.matching.rectified import match_rectified
from sar_optical_stereo.core.matching.sgm import COST_MAX, Bands
from sar_optical_stereo.core.matching.synthetic import rectified_pair


@pytest.mark.parametrize("window", [(3, 3), (5, 7)])
def test_band_costs_match_the_per_slice_definition(window):
    rng = np.random.default_rng(20261224)
    shape, n = (37, 45), 23
    # target moves 1.25 columns and 0.5 rows per hypothesis, the grid is sheared and scaled into it
    geom = AffineGeometry(shape, n, (6.5, 1.5, 0.25, 1.25), (3.75, 0.25, 1.0, 0.5))
    image = rng.integers(0, 200, (90, 120)).astype(np.float32)
    image[40:43, 60:62] = np.nan
    ref = rng.integers(0, 200, shape).astype(np.float32)
    ref[5, 9] = np.nan
    low = rng.integers(0, n - 6, shape)
    width = rng.integers(1, 7, shape)
    bands = Bands.of(low, low + width - 1)
    rc, rv, _ = costs.census(ref, window)
    mask, extra, total = costs.census_weighting(window)
    q_ref = mi.Quantiser.of(ref, bins=16)
    q_tgt = mi.Quantiser.of(image, bins=16)
    ref_levels = q_ref(ref).astype(np.int16)
    table = rng.integers(0, COST_MAX + 1, (16, 16)).astype(np.uint8)
    census_out = np.full(bands.size, 255, np.uint8)
    table_out = np.full(bands.size, 255, np.uint8)
    seen = np.zeros(shape, bool)
    lat_c = np.ascontiguousarray(geom.lattice[..., 0])
    lat_r = np.ascontiguousarray(geom.lattice[..., 1])
    scale16 = int(round(COST_MAX / total * 65536))
    _kernels.band_costs(rc, rv, ref_levels, image, 0.0, 0.0, 1.0, lat_c, lat_r, 1 / geom._g, 1 / geom._m,
                        bands.start, bands.width, bands.offset, 8, window[0] // 2, window[1] // 2, np.uint64(mask),
                        extra, scale16,
                        q_tgt.low, q_tgt.high - q_tgt.low, 16, table, COST_MAX, census_out, table_out, seen)
    ii, jj = np.meshgrid(np.arange(shape[0]), np.arange(shape[1]), indexing="ij")
    expect_census = np.full(bands.size, 255, np.int64)
    expect_table = np.full(bands.size, 255, np.int64)
    expect_seen = np.zeros(shape, bool)
    for k in range(n):
        holds = (low <= k) & (k < low + width)
        sl = _bilinear(image, *geom.at(ii, jj, k))
        expect_seen |= holds & np.isfinite(sl)  # the kernel samples a block's whole span: compare where held
        sc, sv, _ = costs.census(sl, window)
        # the samples' windows: inside the grid (the sweep samples no target beyond it; the reference's edge
        # pixels repeat)
        inside = np.zeros(shape, bool)
        inside[window[0] // 2:shape[0] - window[0] // 2, window[1] // 2:shape[1] - window[1] // 2] = True
        sv = sv & inside
        x = rc ^ sc
        ham = np.array([bin(int(v)).count("1") + extra * bin(int(v) & mask).count("1") for v in x.ravel()]
                       ).reshape(shape)
        cen = np.where(rv & sv, np.minimum((ham * scale16 + 32768) >> 16, COST_MAX), COST_MAX)
        lv = q_tgt(sl)
        tab = np.where((ref_levels >= 0) & (lv >= 0), table[np.maximum(ref_levels, 0), np.maximum(lv, 0)], COST_MAX)
        at = (bands.start + (k - low))[holds]
        expect_census[at] = cen[holds]
        expect_table[at] = tab[holds]
    np.testing.assert_array_equal(census_out, expect_census)
    np.testing.assert_array_equal(table_out, expect_table)
    assert np.all(seen[expect_seen])


def test_curve_positions_and_samples_follow_the_lattice():
    geom = AffineGeometry((20, 30), 15, (2.5, 1.5, 0.25, 1.25), (1.75, 0.25, 1.0, 0.5))
    hyp = np.random.default_rng(1).integers(0, 57, (20, 30)).astype(np.float32) / 4  # quarter steps, 0..14
    hyp[3, 4] = np.nan
    tc, tr = curve_positions(geom, hyp)
    ii, jj = np.meshgrid(np.arange(20), np.arange(30), indexing="ij")
    ec, er = geom.at(ii, jj, hyp.astype(np.float64))
    np.testing.assert_array_equal(tc, ec)
    np.testing.assert_array_equal(tr, er)
    image = np.random.default_rng(2).integers(0, 200, (40, 60)).astype(np.float32)
    values = curve_samples(geom, Window(image), hyp)
    np.testing.assert_array_equal(values, _bilinear(image, ec, er))


D_RANGE = (0, 48)


def test_match_band_equals_the_rectified_match_where_the_curves_are_rows():
    pair = rectified_pair("steps", shape=(240, 320), d_range=D_RANGE, radiometry="same", seed=0)
    n = D_RANGE[1] + 1
    # a frame of no-data around both images, where the two engines' edge rules differ: the rectified one repeats
    # an image's edge pixels beyond it, the sweep samples no target beyond its grid
    left, right = (np.pad(v[3:-3, 3:-3], 3, constant_values=np.nan) for v in (pair.left, pair.right))
    band = match_band(left, row_geometry(left.shape, n), Window(right), n, cost="census")
    rect = match_rectified(left, right, *D_RANGE, cost="census", lr_check=False)
    both = np.isfinite(band.hypothesis) & np.isfinite(rect)
    assert both.mean() > 0.95  # measured 95.7 % (no left-right check here; the frame and its windows: 4.3 %)
    # the same integer cost volume, then the same aggregation and selection: equal bit for bit on any processor
    np.testing.assert_array_equal(band.hypothesis[both], rect[both])
    mi_run = match_band(pair.left, row_geometry(pair.left.shape, n), Window(pair.right), n, cost="mi")
    bad = disparity_errors(mi_run.hypothesis, pair.disparity, pair.occluded, d_range=D_RANGE)["bad"]
    assert bad < 0.015  # measured 0.62 % (MI from a random start, 3 rounds on one level)


def test_match_band_bounds_and_validity():
    rng = np.random.default_rng(3)
    ref = ndimage.gaussian_filter(rng.random((80, 120)), 1.0).astype(np.float32)
    tgt = np.roll(ref, -14, axis=1)
    ref[:10] = np.nan
    n = 32
    geom = row_geometry(ref.shape, n)
    lo = np.full(ref.shape, 12, np.int32)
    res = match_band(ref, geom, Window(tgt), n, k_low=lo, k_high=lo + 5, subpixel=False)
    assert np.isnan(res.hypothesis[:10]).all() and (res.best[:10] == -1).all()
    inner = res.hypothesis[15:-5, 20:-5]  # columns 0..17 see no target at 12..17
    assert inner.min() >= 12 and inner.max() <= 17
    assert res.mean_width == 6 and res.widest == 6
    assert np.mean(inner == 14) > 0.99  # the shift, where the band holds it
    # an empty range (high < low) leaves the pixel without a height
    res = match_band(ref, geom, Window(tgt), n, k_low=lo, k_high=np.where(np.arange(120) < 60, lo + 5, lo - 1))
    assert np.isnan(res.hypothesis[:, 60:]).all() and np.isfinite(res.hypothesis[15:-5, 20:50]).all()
    with pytest.raises(InputError, match="no valid pixel"):
        match_band(np.full((8, 8), np.nan, np.float32), geom, Window(tgt), n)
    with pytest.raises(InputError, match="Unknown cost"):
        match_band(ref, geom, Window(tgt), n, cost="ssd")
