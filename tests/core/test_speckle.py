"""core.sar.speckle: Lee and refined Lee (numba kernels and their numpy twins), non-local means, and
despeckle_raster, which keeps the image geometry and the RPC."""

from __future__ import annotations

import numpy as np
import pytest
from osgeo import gdal, osr

from sar_optical_stereo.core.errors import Cancelled, InputError, OutputError
from sar_optical_stereo.core.io.raster import write_geotiff
from sar_optical_stereo.core.rpc.model import Rpc
from sar_optical_stereo.core.rpc.writers import write_rpc_vrt
from sar_optical_stereo.core.sar import speckle as sp

gdal.UseExceptions()


# ---------------------------------------------------------------------------------------
# independent per-pixel references (plain Python over one window, straight from Lee's papers)
# ---------------------------------------------------------------------------------------
def _mmse(value, mean, var, cu2):
    if var <= 0:
        return mean
    k = min(max((var - mean * mean * cu2) / (1 + cu2) / var, 0.0), 1.0)
    return mean + k * (value - mean)


def lee_pixel(intensity, r, c, n, cu2):
    h = n // 2
    win = intensity[max(r - h, 0):r + h + 1, max(c - h, 0):c + h + 1]
    return _mmse(intensity[r, c], np.nanmean(win), np.nanvar(win), cu2)


def refined_lee_pixel(intensity, r, c, cu2):
    """Lee (1981) for the 7 x 7 window: 3 x 3 sub-windows at steps of 2, four gradients, the closer side."""
    height, width = intensity.shape
    m = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            i0, j0 = r - 3 + 2 * a, c - 3 + 2 * b
            win = intensity[max(i0, 0):max(i0 + 3, 0), max(j0, 0):max(j0 + 3, 0)]
            m[a, b] = np.nanmean(win) if np.isfinite(win).any() else np.nan
    m[~np.isfinite(m)] = m[1, 1]
    grads = [abs(m[:, 2].sum() - m[:, 0].sum()), abs(m[0].sum() - m[2].sum()),
             abs((m[0, 1] + m[0, 2] + m[1, 2]) - (m[1, 0] + m[2, 0] + m[2, 1])),
             abs((m[0, 0] + m[0, 1] + m[1, 0]) - (m[1, 2] + m[2, 1] + m[2, 2]))]
    best = int(np.argmax(grads))
    centre = m[1, 1]
    pairs = [(m[1, 0], m[1, 2]), (m[0, 1], m[2, 1]), (m[2, 0], m[0, 2]), (m[0, 0], m[2, 2])]
    first = abs(pairs[best][0] - centre) <= abs(pairs[best][1] - centre)
    rr, cc = np.mgrid[-3:4, -3:4]
    half = [[cc <= 0, cc >= 0], [rr <= 0, rr >= 0], [rr >= cc, rr <= cc], [rr + cc <= 0, rr + cc >= 0]]
    mask = half[best][0 if first else 1]
    values = [intensity[r + i, c + j] for i, j in zip(rr[mask], cc[mask])
              if 0 <= r + i < height and 0 <= c + j < width and np.isfinite(intensity[r + i, c + j])]
    return _mmse(intensity[r, c], np.mean(values), np.var(values), cu2)


def gamma_intensity(shape, looks, mean=3.0, seed=7):
    return mean * np.random.default_rng(seed).gamma(looks, 1.0 / looks, shape)


# ---------------------------------------------------------------------------------------
# the filters on arrays
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("window", [3, 5, 7, 9])
def test_numba_kernels_equal_their_numpy_twins(window):
    intensity = gamma_intensity((61, 47), 1)
    intensity[5, 5] = np.nan
    intensity[20:24, 30:33] = np.nan
    intensity[0, :] = np.nan  # a whole row of no data at the border
    for rows in (sp._lee_rows, sp._refined_lee_rows):
        kernel = rows(intensity, 0, 61, window, 1.0, use_numba=True)
        twin = rows(intensity, 0, 61, window, 1.0, use_numba=False)
        np.testing.assert_array_equal(np.isnan(kernel), np.isnan(intensity))
        # the same arithmetic in another order of summation: window sums of <= 81 positive values are good to
        # 81 u = 9e-15 relative, the speckle's variance ~ mean^2 cancels nothing much: a few 1e-14; measured 0
        # here and generic; allowed 1e-12 relative
        np.testing.assert_allclose(kernel, twin, rtol=1e-12, atol=0)


def test_filters_equal_a_per_pixel_reference_with_no_data():
    intensity = gamma_intensity((23, 19), 1, seed=3)
    intensity[:, 9:] *= 8.0  # a vertical step edge
    intensity[11, 4] = intensity[2, 15] = np.nan
    intensity[15:18, 12:14] = np.nan
    amp = np.sqrt(intensity)
    lee = sp.despeckle_lee(amp, 5, looks=1).astype(np.float64) ** 2
    refined = sp.despeckle_refined_lee(amp, 7, looks=1).astype(np.float64) ** 2
    for r in range(intensity.shape[0]):
        for c in range(intensity.shape[1]):
            if np.isnan(intensity[r, c]):
                assert np.isnan(lee[r, c]) and np.isnan(refined[r, c])
                continue
            # float32 output: rounding of amplitude to 6e-8 relative, squared: 1.2e-7; allowed 3e-7
            assert lee[r, c] == pytest.approx(lee_pixel(intensity, r, c, 5, 1.0), rel=3e-7)
            assert refined[r, c] == pytest.approx(refined_lee_pixel(intensity, r, c, 1.0), rel=3e-7)


@pytest.mark.parametrize("method", sp.METHODS)
def test_a_constant_image_is_unchanged(method):
    amp = np.full((40, 50), 2.5, np.float32)
    # no speckle (looks = inf): every filter returns the image; measured 0 difference
    np.testing.assert_array_equal(sp.despeckle(amp, method, looks=float("inf")), 2.5)
    expected = 2.5
    if method == "nlmeans":
        # said to be single-look, the log average is corrected by exp((ln L - psi(L)) / 2) = exp(gamma / 2)
        # (psi(1) = -gamma, Euler's constant): what the mean of ln A of single-look speckle lacks
        expected = 2.5 * np.exp(0.5772156649015329 / 2)
    # Lee: zero local variance gives the local mean; nlmeans: 16-bit log levels, float32: measured 3e-8
    np.testing.assert_allclose(sp.despeckle(amp, method, looks=1), expected, rtol=1e-6, atol=0)


def test_nan_stays_nan_and_is_left_out_of_the_statistics():
    amp = np.full((30, 30), 4.0)
    amp[10:13, 10:13] = np.nan
    amp[0, 0] = np.nan
    for method in ("lee", "refined_lee"):
        out = sp.despeckle(amp, method)
        np.testing.assert_array_equal(np.isnan(out), np.isnan(amp))
        # a NaN counted as 0 would pull its neighbours below 4; left out, they stay 4 exactly
        np.testing.assert_array_equal(out[np.isfinite(amp)], 4.0)


@pytest.mark.parametrize("looks", [1, 4])
def test_lee_raises_the_enl_of_a_homogeneous_field_toward_the_window_mean(looks):
    """Gamma(L) intensity speckle, 600 x 600 px, window 7: the box mean of 49 independent pixels has ENL 49 L
    (the bound of any 7 x 7 average); Lee's weight k > 0 where the local variance exceeds the speckle's
    keeps part of each pixel, so it stays below.  Measured (seed 7): ENL in 1.002 / 4.004; box mean
    49.75 / 196.2; Lee 38.21 / 127.9; refined Lee 17.84 / 61.88 (a half-window of 28 px whose side is
    chosen by the data); mean intensity kept to 1.0e-4 / 4.9e-5 (Lee) and 1.5 % / 0.4 % low (refined Lee).
    The filters' ENL must reach 90 % of these (a floor: more smoothing is no failure) and stay below the
    bounds of their windows."""
    intensity = gamma_intensity((600, 600), looks)
    inner = (slice(3, -3), slice(3, -3))
    box = np.lib.stride_tricks.sliding_window_view(intensity, (7, 7)).mean(axis=(2, 3))
    enl_in = sp.equivalent_number_of_looks(intensity)
    enl_box = sp.equivalent_number_of_looks(box)
    assert enl_in == pytest.approx(looks, rel=0.02)  # sampling: relative sigma sqrt((2 + 6 / L) / n) ~ 0.5 %
    assert enl_box == pytest.approx(49 * looks, rel=0.05)
    lee = sp.despeckle_lee(np.sqrt(intensity), 7, looks).astype(np.float64)[inner] ** 2
    refined = sp.despeckle_refined_lee(np.sqrt(intensity), 7, looks).astype(np.float64)[inner] ** 2
    enl_lee, enl_refined = sp.equivalent_number_of_looks(lee), sp.equivalent_number_of_looks(refined)
    measured = {1: (38.21, 17.84), 4: (127.9, 61.88)}[looks]
    assert 0.9 * measured[0] < enl_lee < enl_box
    assert 0.9 * measured[1] < enl_refined < 28 * looks
    assert lee.mean() / intensity[inner].mean() == pytest.approx(1.0, abs=3e-4)  # measured 1.0e-4, 4.9e-5
    assert refined.mean() / intensity[inner].mean() == pytest.approx(1.0, abs=0.03)  # measured 0.015, 0.004


def test_refined_lee_keeps_a_step_edge_sharper_than_lee():
    """A vertical step 1 -> 10 in intensity at column 20, single-look, 2000 rows: the row-averaged profile's
    10-90 % transition is 5 columns wide for Lee (it averages across the edge) and 2 for refined Lee
    (measured); the largest relative bias of the profile within 3 px of the edge 2.73 and 0.99 (here and
    generic).  The goals: refined Lee sharper and less biased than Lee, its own figures within 2 columns and
    2x its bias."""
    rng = np.random.default_rng(7)
    truth = np.where(np.arange(40) < 20, 1.0, 10.0)[None, :] * np.ones((2000, 1))
    amp = np.sqrt(truth * rng.gamma(1, 1.0, truth.shape))
    result = {}
    for method in ("lee", "refined_lee"):
        profile = (sp.despeckle(amp, method, 7, 1).astype(np.float64) ** 2).mean(axis=0)
        width = int(np.sum((profile > 1.9) & (profile < 9.1)))
        bias = float(np.max(np.abs(profile[17:23] - truth[0, 17:23]) / truth[0, 17:23]))
        result[method] = width, bias
    assert result["refined_lee"][0] <= 2 and result["refined_lee"][0] < result["lee"][0]
    assert result["refined_lee"][1] < 2.0 and result["refined_lee"][1] < result["lee"][1]


def test_nlmeans_smooths_a_homogeneous_field_and_keeps_its_mean():
    """Non-local means on the log amplitude, patch 7, search 21, 300 x 300 px.  Measured (seed 7, here and
    generic): ENL 1.014 -> 191.6 (1 look), 4.018 -> 976.9 (4 looks); mean intensity 2.1 % / 0.46 % high after
    the log-mean correction (the weights favour patches like the centre's, so the average is not all in log).
    The goals: an ENL of at least 80 % of these, a mean bias of at most 2.5 times these."""
    for looks, enl, bias in ((1, 191.6, 0.021), (4, 976.9, 0.0046)):
        intensity = gamma_intensity((300, 300), looks)
        out = sp.despeckle(np.sqrt(intensity), "nlmeans", 7, looks).astype(np.float64) ** 2
        assert sp.equivalent_number_of_looks(out) > 0.8 * enl
        assert abs(out.mean() / intensity.mean() - 1) < 2.5 * bias


def test_refined_lee_geometry():
    sub, step, masks = sp.refined_lee_geometry(7)
    assert (sub, step) == (3, 2)  # Lee's 3 x 3 sub-windows covering 7 x 7
    assert masks.shape == (8, 7, 7)
    np.testing.assert_array_equal(masks.sum(axis=(1, 2)), 28)  # a 7 x 4 rectangle or a 28-pixel triangle
    assert masks[:, 3, 3].all()  # each holds the centre


@pytest.mark.parametrize("window", [0, 1, 2, 4, 6.0, 7.5, True, -3])
def test_a_bad_window_is_refused(window):
    with pytest.raises(InputError, match="odd whole number of pixels"):
        sp.despeckle(np.ones((10, 10)), "lee", window)


def test_bad_arrays_and_parameters_are_refused():
    with pytest.raises(InputError, match="complex values"):
        sp.despeckle(np.ones((10, 10), np.complex64), "refined_lee")
    with pytest.raises(InputError, match="negative value"):
        sp.despeckle(-np.ones((10, 10)), "lee")
    with pytest.raises(InputError, match="2-D"):
        sp.despeckle(np.ones((2, 10, 10)), "lee")
    with pytest.raises(InputError, match="looks must be positive"):
        sp.despeckle(np.ones((10, 10)), "lee", looks=0)
    with pytest.raises(InputError, match="Unknown speckle filter"):
        sp.despeckle(np.ones((10, 10)), "frost")
    with pytest.raises(InputError, match="strength must be positive"):
        sp.despeckle(np.ones((10, 10)), "nlmeans", strength=0)


def test_enl_of_most_homogeneous_block_is_mean2_over_var_of_the_least_varying_block():
    rng = np.random.default_rng(1)
    intensity = 5.0 * rng.gamma(1, 1.0, (64, 96))
    intensity[:, 32:64] = 5.0 * rng.gamma(16, 1 / 16, (64, 32))  # a 16-look strip: the most homogeneous
    before = np.sqrt(intensity)
    after = 0.5 * before
    enl_b, enl_a, (row, col) = sp.enl_of_most_homogeneous_block(before, after)
    assert col == 32
    block = intensity[row:row + 32, col:col + 32]
    # two numpy routes (block axes against a contiguous copy): pairwise sums of 1024 values, 10 u relative,
    # a two-pass variance: ~1e-14; measured 0
    assert enl_b == pytest.approx(block.mean() ** 2 / block.var(), rel=1e-12)
    # a scaled image has the same ENL: a factor 1/2 in amplitude (1/4 in intensity) is exact, measured 0
    assert enl_a == pytest.approx(enl_b, rel=1e-12)


# ---------------------------------------------------------------------------------------
# rasters
# ---------------------------------------------------------------------------------------
def _rpc() -> Rpc:
    rng = np.random.default_rng(5)
    line_num, samp_num = np.zeros(20), np.zeros(20)
    line_num[:4] = [0.01, -0.31, -1.02, 0.004]
    samp_num[:4] = [-0.002, 1.01, 0.17, -0.06]
    line_num[4:] = rng.normal(0, 1e-5, 16)
    samp_num[4:] = rng.normal(0, 1e-5, 16)
    den = np.r_[1.0, rng.normal(0, 1e-6, 19)]
    return Rpc(line_off=100.0, samp_off=80.0, lat_off=48.137154, lon_off=11.576124, height_off=520.0,
               line_scale=100.5, samp_scale=80.5, lat_scale=0.0123456789, lon_scale=0.0198765432,
               height_scale=300.0, line_num=line_num, line_den=den, samp_num=samp_num, samp_den=den.copy(),
               min_lon=11.55, min_lat=48.12, max_lon=11.60, max_lat=48.15)


@pytest.fixture
def sar_vrt(tmp_path):
    """A 160 x 201 px single-look SAR amplitude (float32) in a VRT with an RPC, as sarstereo:sarrpc writes it."""
    intensity = gamma_intensity((201, 160), 1, seed=11)
    intensity[:, 100:] *= 10
    write_geotiff(tmp_path / "sar.tif", np.sqrt(intensity).astype(np.float32))
    write_rpc_vrt(tmp_path / "sar.tif", _rpc(), tmp_path / "sar.vrt", metadata={"SARSTEREO_RPC": "test"})
    return tmp_path / "sar.vrt"


def _rpc_pixels(path, lon, lat, h):
    """Ground -> pixel with GDAL's own RPC transformer (columns, rows)."""
    tr = gdal.Transformer(gdal.Open(str(path)), None, ["METHOD=RPC", f"RPC_HEIGHT={h}"])
    pts, ok = tr.TransformPoints(1, list(zip(lon, lat, np.zeros_like(lon))))
    assert all(ok)
    return np.array(pts)[:, :2]


@pytest.mark.parametrize("method", sp.METHODS)
def test_despeckle_raster_keeps_size_rpc_and_pixels_of_the_array_filter(sar_vrt, tmp_path, method, monkeypatch,
                                                                        find_leftovers):
    monkeypatch.setattr(sp, "_STRIP_PIXELS", 5000)  # strips of 32 rows: the halo must make them seamless
    out = tmp_path / f"{method}.tif"
    result = sp.despeckle_raster(sar_vrt, out, method=method, window=7, looks=1)
    src, dst = gdal.Open(str(sar_vrt)), gdal.Open(str(out))
    assert (dst.RasterXSize, dst.RasterYSize, dst.RasterCount) == (160, 201, 1) == (*result.size, 1)
    assert dst.GetRasterBand(1).DataType == gdal.GDT_Float32
    assert dst.GetMetadata("RPC") == src.GetMetadata("RPC")  # string for string, bounds included
    assert dst.GetGeoTransform(can_return_null=True) is None and dst.GetGCPCount() == 0  # pixel space, as input
    assert "SARSTEREO_DESPECKLE" in dst.GetMetadata() and dst.GetMetadataItem("SARSTEREO_RPC") == "test"
    rng = np.random.default_rng(2)
    lon, lat = rng.uniform(11.56, 11.59, 50), rng.uniform(48.13, 48.145, 50)
    for h in (300.0, 800.0):
        np.testing.assert_allclose(_rpc_pixels(out, lon, lat, h), _rpc_pixels(sar_vrt, lon, lat, h), rtol=0,
                                   atol=1e-9)  # px; the same strings: measured 0
    # the strips (halo) give what the whole array gives: measured 0 difference
    whole = sp.despeckle(src.ReadAsArray().astype(np.float64), method, 7, 1)
    np.testing.assert_allclose(dst.ReadAsArray(), whole, rtol=1e-6 if method != "nlmeans" else 0, atol=0)
    assert find_leftovers(tmp_path) == []
    assert result.rpc_copied and result.georeferencing == "none" and result.valid_pixels == 160 * 201
    enl_b, enl_a, (row, col) = sp.enl_of_most_homogeneous_block(src.ReadAsArray(), dst.ReadAsArray())
    # the result is measured before the float32 rounding of the file (<= 2^-24 = 6e-8 per pixel, <= 2.4e-7 on
    # mean^2 / variance): measured 3.3e-8 relative
    assert (result.enl_before, result.enl_after) == pytest.approx((enl_b, enl_a), rel=1e-6)
    assert result.enl_block == (col, row, 32, 32)
    # the ENL gain on that block: measured 12 (refined Lee), 34 (Lee), 304 (nlmeans); at least half of it
    assert result.enl_after > {"refined_lee": 6, "lee": 17, "nlmeans": 150}[method] * result.enl_before


def test_despeckle_raster_keeps_a_geotransform_gcps_and_no_data(tmp_path):
    amp = np.sqrt(gamma_intensity((70, 90), 1)).astype(np.float32)
    amp[10:14, 20:25] = -9999.0
    gt = (691000.0, 2.5, 0.0, 5336000.0, 0.0, -2.5)
    write_geotiff(tmp_path / "geo.tif", amp, geotransform=gt, crs="EPSG:32632", nodata=-9999.0)
    res = sp.despeckle_raster(tmp_path / "geo.tif", tmp_path / "geo_f.tif", method="lee", window=5)
    ds = gdal.Open(str(tmp_path / "geo_f.tif"))
    assert ds.GetGeoTransform() == gt and osr.SpatialReference(ds.GetProjection()).GetAuthorityCode(None) == "32632"
    band = ds.GetRasterBand(1)
    assert band.GetNoDataValue() == -9999.0
    out = band.ReadAsArray()
    np.testing.assert_array_equal(out == -9999.0, amp == -9999.0)
    assert not res.rpc_copied and res.georeferencing == "geotransform" and res.valid_pixels == 70 * 90 - 20

    # GCPs (as Sentinel-1 measurement rasters carry them) are copied with their projection
    src = gdal.GetDriverByName("GTiff").Create(str(tmp_path / "gcp.tif"), 90, 70, 1, gdal.GDT_UInt16)
    src.GetRasterBand(1).WriteArray((amp.clip(0) * 100).astype(np.uint16))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(4326)
    gcps = [gdal.GCP(11.5 + 0.01 * i, 48.1 + 0.01 * j, 500.0, 30.0 * i, 25.0 * j) for i in range(3) for j in range(3)]
    src.SetGCPs(gcps, srs.ExportToWkt())
    src = None
    res = sp.despeckle_raster(tmp_path / "gcp.tif", tmp_path / "gcp_f.tif")
    back = gdal.Open(str(tmp_path / "gcp_f.tif"))
    assert res.georeferencing == "gcps" and back.GetGCPCount() == 9
    assert [(g.GCPX, g.GCPY, g.GCPZ, g.GCPPixel, g.GCPLine) for g in back.GetGCPs()] == \
        [(g.GCPX, g.GCPY, g.GCPZ, g.GCPPixel, g.GCPLine) for g in gcps]


def test_despeckle_raster_refuses_bad_inputs(tmp_path, find_leftovers):
    z = (np.ones((40, 40)) + 1j).astype(np.complex64)
    ds = gdal.GetDriverByName("GTiff").Create(str(tmp_path / "slc.tif"), 40, 40, 1, gdal.GDT_CFloat32)
    ds.GetRasterBand(1).WriteArray(z)
    ds = None
    with pytest.raises(InputError, match=r"complex pixels \(CFloat32\).*modulus"):
        sp.despeckle_raster(tmp_path / "slc.tif", tmp_path / "o.tif")
    write_geotiff(tmp_path / "db.tif", np.full((40, 40), -12.0, np.float32))
    with pytest.raises(InputError, match="negative value.*10\\^\\(dB / 20\\)"):
        sp.despeckle_raster(tmp_path / "db.tif", tmp_path / "o.tif")
    write_geotiff(tmp_path / "a.tif", np.ones((40, 40), np.float32))
    with pytest.raises(InputError, match="odd whole number"):
        sp.despeckle_raster(tmp_path / "a.tif", tmp_path / "o.tif", window=6)
    with pytest.raises(InputError, match="band 2 does not exist"):
        sp.despeckle_raster(tmp_path / "a.tif", tmp_path / "o.tif", band=2)
    with pytest.raises(OutputError, match="does not end in .tif"):
        sp.despeckle_raster(tmp_path / "a.tif", tmp_path / "o.png")
    with pytest.raises(InputError, match="does not exist"):
        sp.despeckle_raster(tmp_path / "missing.tif", tmp_path / "o.tif")
    write_geotiff(tmp_path / "nodata.tif", np.zeros((40, 40), np.float32), nodata=0.0)
    with pytest.raises(InputError, match="no valid pixel"):
        sp.despeckle_raster(tmp_path / "nodata.tif", tmp_path / "o.tif")
    assert not (tmp_path / "o.tif").exists() and find_leftovers(tmp_path) == []


class _CancelAfter:
    def __init__(self, n):
        self.n, self.calls = n, 0

    def __call__(self, fraction):
        self.calls += 1

    def cancelled(self):
        return self.calls >= self.n

    def log(self, message):
        pass


@pytest.mark.parametrize("after", [0, 1, 3, 7])
def test_a_cancel_leaves_nothing(sar_vrt, tmp_path, monkeypatch, after):
    monkeypatch.setattr(sp, "_STRIP_PIXELS", 5000)  # 7 strips: cancels between them
    out = tmp_path / "c.tif"
    with pytest.raises(Cancelled):
        sp.despeckle_raster(sar_vrt, out, progress=_CancelAfter(after))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sar.tif", "sar.vrt"]
