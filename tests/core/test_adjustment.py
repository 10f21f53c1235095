"""Block adjustment (core/adjustment): analytic cases, the real Pleiades pair through GDAL, the simulator's truth.

Independent truths: corrections known by construction (the target observations are made from the truth with
the correction applied), GDAL's RPC transformer (tie points of the Pleiades pair are made with GDAL, not with
our model), and the simulator's rigorous cameras and injected bias.
"""

from __future__ import annotations

import numpy as np
import pytest
from osgeo import gdal

from sar_optical_stereo.core.adjustment import (
    BiasCorrection,
    CorrectedModel,
    TiePoints,
    adjust,
    corrected_rpc,
)
from sar_optical_stereo.core.errors import InputError, InsufficientDataError, NoOverlapError, ValidityError
from sar_optical_stereo.core.rpc.io import read_raster_rpc, write_rpc_vrt
from sar_optical_stereo.core.rpc.model import Rpc

EXACT = ["METHOD=RPC", "RPC_PIXEL_ERROR_THRESHOLD=1e-9", "RPC_MAX_ITERATIONS=100"]
#: px, our RPC projection against GDAL's RPC transformer: two implementations of one formula whose round-off
#: differs (evaluation order, GDAL version); 1e-6 px is physically negligible and holds for any correct double
#: implementation (measured 4.5e-13 .. 2.6e-11 on these RPCs)
GDAL_TOL_PX = 1e-6


def test_correction_apply_and_remove_are_inverse():
    corr = BiasCorrection.from_parameters("affine", [1.5, 2e-3, -1e-3, -0.7, 5e-4, 3e-3])
    col, row = np.array([10.0, 500.0, 999.0]), np.array([20.0, 300.0, 10.0])
    c, r = corr.apply(*corr.remove(col, row))
    # px: round-off on values < 1024 px (half an ulp: 5.7e-14): remove rounds once, apply's 2 x 2 solve (its
    # matrix within 0.3 % of the identity) about 5 times, its determinant to 2e-16 relative (2e-13 px): <= 5e-13;
    # measured 5.7e-14
    np.testing.assert_allclose(c, col, atol=1e-12)  # px
    np.testing.assert_allclose(r, row, atol=1e-12)
    # definition: true = projection + delta(true)
    pc, pr = corr.remove(col, row)
    dx, dy = corr.delta(col, row)
    # px: remove and delta apply the same affine to values < 1024 px; a few roundings (half an ulp 5.7e-14 each,
    # as above): <= 3e-13 px; 1e-12 px leaves 3x for FMA or not
    np.testing.assert_allclose(col - pc, dx, atol=1e-12)
    np.testing.assert_allclose(row - pr, dy, atol=1e-12)
    assert corr.bias_at(0.0, 0.0) == (-1.5, 0.7)


def _linear_rpc(lon_off, lat_off, samp_scale=1000.0, line_scale=800.0, size=(2000, 1600), **kw):
    num_s, num_l, den = np.zeros(20), np.zeros(20), np.zeros(20)
    num_s[1], num_s[3] = 1.0, 0.05  # sample ~ lon, a little height parallax
    num_l[2] = -1.0                  # line ~ -lat
    den[0] = 1.0
    return Rpc(line_off=800.0, samp_off=1000.0, lat_off=lat_off, lon_off=lon_off, height_off=500.0,
               line_scale=line_scale, samp_scale=samp_scale, lat_scale=0.02, lon_scale=0.03, height_scale=500.0,
               line_num=num_l, line_den=den, samp_num=num_s, samp_den=den, source=kw.get("name", "linear"),
               image_size=size)


def _tie_points(ref, tgt, correction, n=30, seed=0, noise=0.0, blunders=()):
    rng = np.random.default_rng(seed)
    col, row = rng.uniform(200, 1800, n), rng.uniform(200, 1400, n)
    h = rng.uniform(200, 800, n)
    lon, lat = ref.localise(col, row, h)
    tc, tr = correction.apply(*tgt.project(lon, lat, h))  # what the target image really shows
    tc, tr = tc + rng.normal(0, noise, n) * (noise > 0), tr + rng.normal(0, noise, n) * (noise > 0)
    for i in blunders:
        tc[i] += 12.0
        tr[i] -= 9.0
    return TiePoints(np.arange(1, n + 1), col, row, tc, tr, h)


@pytest.mark.parametrize("model, params", [("shift", [2.5, -1.25]), ("shift_drift", [2.5, 1e-3, -1.25, -2e-3]),
                                           ("affine", [2.5, 1e-3, -2e-3, -1.25, 3e-3, 1e-3])])
def test_known_corrections_come_back_exactly(model, params):
    ref, tgt = _linear_rpc(11.0, 48.0, name="ref"), _linear_rpc(11.0002, 48.0002, samp_scale=1050.0, name="tgt")
    truth = BiasCorrection.from_parameters(model, params)
    tp = _tie_points(ref, tgt, truth)
    result = adjust(ref, tgt, tp, model=model)
    # Exact up to round-off: the observations carry a few roundings of ~2000 px (1e-13 px each), and the normal
    # equations, ill-conditioned only by the columns' scales (kappa(A) = 4.5e3, kappa(A D)^2 = 44 with the columns
    # scaled), keep that near 1e-11 px.  1e-6 px is physically negligible (2 um on this RPC's 2 m pixels).
    # The correction over the whole target image: measured 0, 2.5e-14, 1.2e-13 px (parameters to 6.4e-14)
    cc, rr = np.meshgrid(np.linspace(0, 2000, 9), np.linspace(0, 1600, 9))
    (ex, ey), (tx, ty) = result.correction.delta(cc, rr), truth.delta(cc, rr)
    assert np.hypot(ex - tx, ey - ty).max() <= 1e-6
    assert result.n_rejected == 0 and result.stats()["max"] < 1e-6  # px; measured 0, 2.2e-13, 2.4e-13
    assert result.sigma0_px < 1e-6  # px; measured 0, 6.7e-14, 8.7e-14
    # the corrected model is the truth: target pixels back to the ground land on the reference pixels, to
    # localise's tolerance (1e-9 target px, <= 1e-9 reference px here) plus lon, lat rounded to doubles (an ulp
    # of 11 and 48 deg at 3.3e4 and 4e4 px/deg: 6e-11 + 2.8e-10 px): <= 1.4e-9 px; measured 1.4e-10
    assert np.max(np.hypot(result.ref_dcol, result.ref_drow)) < 2e-9


def test_blunders_are_rejected_and_noise_is_reported():
    ref, tgt = _linear_rpc(11.0, 48.0), _linear_rpc(11.0002, 48.0002)
    truth = BiasCorrection.from_parameters("shift", [3.0, -2.0])
    tp = _tie_points(ref, tgt, truth, n=40, seed=3, noise=0.3, blunders=(4, 17))
    result = adjust(ref, tgt, tp, model="shift")
    assert sorted(tp.ids[result.rejected].tolist()) == ["18", "5"]
    # 38 points with 0.3 px noise per component: the shift to 0.3 / sqrt(38) = 0.049 px (1 sigma)
    np.testing.assert_allclose(result.correction.parameters, [3.0, -2.0], atol=0.15)  # px, 3 sigma
    assert 0.22 < result.sigma0_px < 0.38  # px: sigma 0.3 within its sampling error (n = 76 components)
    assert np.all(result.parameter_std < 0.07) and np.all(result.parameter_std > 0.035)  # px; expected 0.049


def test_bad_inputs_are_clear_errors():
    ref, tgt = _linear_rpc(11.0, 48.0), _linear_rpc(11.0002, 48.0002)
    ok = _tie_points(ref, tgt, BiasCorrection(), n=5)
    with pytest.raises(InsufficientDataError, match="2 tie point.*the affine correction: it needs at least 3"):
        adjust(ref, tgt, TiePoints(None, ok.ref_col[:2], ok.ref_row[:2], ok.tgt_col[:2], ok.tgt_row[:2],
                                   ok.h[:2]), model="affine")
    line = TiePoints(None, [100, 200, 300, 400], [100, 200, 300, 400], [100, 200, 300, 400], [100, 200, 300, 400],
                     [500] * 4)
    with pytest.raises(InsufficientDataError, match="lie on a line"):
        adjust(ref, tgt, line, model="affine")
    outside = TiePoints(["a", "b"], [100, 5000], [100, 100], [100, 100], [100, 100], [500, 500])
    with pytest.raises(ValidityError, match="Tie point.*b lie outside the reference image"):
        adjust(ref, tgt, outside)
    no_h = TiePoints(None, ok.ref_col, ok.ref_row, ok.tgt_col, ok.tgt_row)
    with pytest.raises(InputError, match="have no height"):
        adjust(ref, tgt, no_h)
    assert adjust(ref, tgt, no_h, height=500.0).height_sources.tolist() == ["constant"] * 5
    far = _linear_rpc(50.0, 10.0)
    with pytest.raises(NoOverlapError, match="do not overlap"):
        adjust(ref, far, ok)
    with pytest.raises(InsufficientDataError, match="no \\(enabled\\) tie points"):
        adjust(ref, tgt, TiePoints(None, ok.ref_col, ok.ref_row, ok.tgt_col, ok.tgt_row, ok.h,
                                   enabled=np.zeros(5, bool)))


@pytest.fixture(scope="module")
def pleiades(shared_data):
    folder = shared_data / "s2p_pleiades_pair"
    return folder / "img_01.tif", folder / "img_02.tif"


def _gdal_tie_points(pleiades, correction, n=60, seed=1):
    """Tie points made with GDAL's RPC transformer from img_01 into img_02, then the known correction applied."""
    src, tgt = pleiades
    rng = np.random.default_rng(seed)
    col, row, h = rng.uniform(50, 974, n), rng.uniform(50, 974, n), rng.uniform(2270, 2380, n)
    t_src = gdal.Transformer(gdal.Open(str(src)), None, EXACT)
    t_tgt = gdal.Transformer(gdal.Open(str(tgt)), None, EXACT)
    ground, ok1 = t_src.TransformPoints(0, np.column_stack([col, row, h]).tolist())
    pix, ok2 = t_tgt.TransformPoints(1, [[g[0], g[1], z] for g, z in zip(ground, h)])
    assert all(ok1) and all(ok2)
    pix = np.asarray(pix)
    tc, tr = correction.apply(pix[:, 0], pix[:, 1])
    return TiePoints(np.arange(1, n + 1), col, row, tc, tr, h)


@pytest.mark.parametrize("model, params", [("shift", [4.2, -3.1]),
                                           ("affine", [4.2, 2e-3, -1.5e-3, -3.1, 1e-3, 2.5e-3])])
def test_pleiades_pair_known_distortions_come_back(pleiades, model, params):
    """The issue's check: a known shift and a known affine distortion, recovered to <= 0.05 px."""
    truth = BiasCorrection.from_parameters(model, params)
    tp = _gdal_tie_points(pleiades, truth)
    ref, tgt = read_raster_rpc(pleiades[0]), read_raster_rpc(pleiades[1])
    result = adjust(ref, tgt, tp, model=model)
    cc, rr = np.meshgrid(np.linspace(0, 1031, 9), np.linspace(0, 1102, 9))
    dx_est, dy_est = result.correction.delta(cc, rr)
    dx, dy = truth.delta(cc, rr)
    err = np.hypot(dx_est - dx, dy_est - dy).max()
    # px; the issue asks for 0.05.  The tie points are GDAL's: its inverse stops at 1e-9 px, and its projection
    # differs from ours by up to GDAL_TOL_PX at either image (our localise: <= 1e-8 px), so each observation is
    # off by <= 2 GDAL_TOL_PX + 1e-8; the affine fit carries that into the image's corners, and into its
    # residuals, at most 2.8 / 2.9 times (sums of |weights| of the least-squares operator for these points)
    bound = 3 * (2 * GDAL_TOL_PX + 1e-8)
    assert err <= bound  # px over the whole target image; measured 2.0e-10 (shift), 5.6e-10 (affine)
    assert result.n_rejected == 0 and result.stats()["max"] < bound  # px; measured 1.4e-9, 1.5e-9


def test_corrected_rpc_is_what_gdal_uses(pleiades, tmp_path):
    """The shift is folded into the offsets exactly; the affine is refitted to <= 1e-3 px; GDAL, reading the
    written VRT, projects as the corrected model does."""
    tgt = read_raster_rpc(pleiades[1])
    rng = np.random.default_rng(7)  # ground points the crop sees (the RPC's ground domain is the whole scene's)
    h = rng.uniform(2270, 2380, 200)
    lon, lat = tgt.localise(rng.uniform(0, 1031, 200), rng.uniform(0, 1102, 200), h)
    for corr in (BiasCorrection.from_parameters("shift", [4.2, -3.1]),
                 BiasCorrection.from_parameters("affine", [4.2, 2e-3, -1.5e-3, -3.1, 1e-3, 2.5e-3])):
        rpc, report = corrected_rpc(tgt, corr)
        want_c, want_r = CorrectedModel(tgt, corr).project(lon, lat, h)
        got_c, got_r = rpc.project(lon, lat, h)
        err = np.hypot(got_c - want_c, got_r - want_r)
        if corr.is_shift:
            # px: exact up to round-off: m0 is added to SAMP_OFF (half an ulp of 2e4: 1.8e-12 px) instead of to
            # the projection (half-ulps of ~1e3 px: 5.7e-14 each), the same for the line: <= 2.6e-12 px; measured
            # 1.7e-12
            assert report is None and err.max() <= 1e-11
        else:
            # px; the limit is 1e-3 px; measured 2.7e-9 on the check grid and 2.2e-9 here, in both passes:
            # the fit's own error (img_02's two denominators differ, so the corrected model is not exactly an RPC)
            # plus its round-off (~1e-9 px, an exact refit's figure in test_rpc_fit.py); 3.1e-7 px on GDAL 3.10's
            # machine while GCV's weight followed round-off.  Bound: the method figure and 5x that round-off
            assert report.check.stats()["max_px"] <= 1e-3 and err.max() <= 1e-8
        vrt = write_rpc_vrt(pleiades[1], rpc, tmp_path / f"{corr.model}.vrt")
        pix, ok = gdal.Transformer(gdal.Open(str(vrt)), None, ["METHOD=RPC"]).TransformPoints(
            1, np.column_stack([lon, lat, h]).tolist())
        pix = np.asarray(pix)
        # px, GDAL agrees; measured 1.9e-11 (shift), 4.5e-13 (affine)
        assert all(ok) and np.max(np.hypot(pix[:, 0] - got_c, pix[:, 1] - got_r)) <= GDAL_TOL_PX
