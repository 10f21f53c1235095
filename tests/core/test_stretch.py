"""core.io.stretch: percentiles of a SAR amplitude from a decimated GDAL read, and which rasters are SAR."""

from __future__ import annotations

import numpy as np
import pytest
from osgeo import gdal, osr

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.io.raster import write_geotiff
from sar_optical_stereo.core.io.stretch import amplitude_stretch, sar_evidence
from sar_optical_stereo.core.rpc.io import write_rpc_vrt


def speckle(shape, seed=1) -> np.ndarray:
    """Rayleigh-distributed amplitude with a few bright point targets (what makes min/max dark)."""
    rng = np.random.default_rng(seed)
    amp = rng.rayleigh(0.1, shape).astype(np.float32)
    amp.flat[rng.choice(amp.size, 20, replace=False)] = 50.0  # 500 x the typical amplitude
    return amp


def complex_raster(path, z, dtype=gdal.GDT_CInt16, metadata=None):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), z.shape[1], z.shape[0], 1, dtype)
    ds.GetRasterBand(1).WriteArray(z)
    if metadata:
        ds.SetMetadata(metadata)
    ds = None
    return path


def test_percentiles_of_a_small_raster_are_numpys(tmp_path):
    amp = speckle((90, 70))
    write_geotiff(tmp_path / "a.tif", amp)
    s = amplitude_stretch(tmp_path / "a.tif")
    # np.percentile of the same float32 values read back losslessly: the same linear interpolation between two
    # order statistics, in float64 both times (the weight is a float64 array), a few roundings (~3 u = 3.3e-16
    # relative) at most; rtol 1e-12 leaves 3000x
    np.testing.assert_allclose([s.low, s.high], np.percentile(amp, [2, 98]), rtol=1e-12)  # every pixel read
    assert s.samples == amp.size and not s.complex_data
    assert s.high < 0.05 * amp.max()  # min/max would put 98 % of the pixels in the lowest 5 % of the grey levels
    assert "2-98 %" in s.describe()


def test_a_large_raster_is_read_decimated(tmp_path):
    amp = speckle((3000, 2000), seed=2)
    write_geotiff(tmp_path / "big.tif", amp)
    s = amplitude_stretch(tmp_path / "big.tif", max_side=500)
    assert s.samples == 500 * 333
    # a sample of speckle: measured rel 2.0e-3 (low), 3.2e-4 (high), here and generic
    np.testing.assert_allclose([s.low, s.high], np.percentile(amp, [2, 98]), rtol=6e-3)


def test_no_data_zeros_and_nan_are_left_out(tmp_path):
    amp = speckle((60, 60))
    amp[:, :20] = 0.0  # outside the swath
    amp[:5] = -9999.0  # declared no-data
    amp[10, 30] = np.nan
    write_geotiff(tmp_path / "n.tif", amp, nodata=-9999.0)
    s = amplitude_stretch(tmp_path / "n.tif")
    valid = amp[5:, 20:][np.isfinite(amp[5:, 20:])]
    # the same np.percentile over the same values (the order statistics are exact; the interpolation between
    # two of them is one multiply-add, a few ulp with or without FMA): 1e-12 relative, far above that
    np.testing.assert_allclose([s.low, s.high], np.percentile(valid, [2, 98]), rtol=1e-12)
    assert s.samples == valid.size
    with_zeros = amplitude_stretch(tmp_path / "n.tif", ignore_zero=False)
    assert with_zeros.low == 0.0 and with_zeros.samples > s.samples


def test_complex_pixels_give_their_modulus(tmp_path):
    rng = np.random.default_rng(3)
    z = (rng.normal(0, 300, (50, 40)) + 1j * rng.normal(0, 300, (50, 40))).round()
    path = complex_raster(tmp_path / "slc.tif", z)
    s = amplitude_stretch(path, low_percent=5, high_percent=95)
    # the modulus of CInt16 pixels is taken in float32 (1 or 2 float32 roundings, <= 1.2e-7 relative) against
    # numpy's float64: measured 5.5e-8 here, 2.3e-8 generic
    np.testing.assert_allclose([s.low, s.high], np.percentile(np.abs(z[np.abs(z) > 0]), [5, 95]), rtol=1e-6)
    assert s.complex_data and "modulus" in s.describe()


def test_nothing_to_stretch_and_bad_arguments(tmp_path):
    write_geotiff(tmp_path / "zero.tif", np.zeros((10, 10), np.float32))
    with pytest.raises(InputError, match="no pixel other than no-data and 0"):
        amplitude_stretch(tmp_path / "zero.tif")
    with pytest.raises(InputError, match="no band 2"):
        amplitude_stretch(tmp_path / "zero.tif", band=2)
    with pytest.raises(InputError, match="percentiles"):
        amplitude_stretch(tmp_path / "zero.tif", low_percent=98, high_percent=2)
    with pytest.raises(InputError, match="does not exist"):
        amplitude_stretch(tmp_path / "missing.tif")


# --- which rasters are SAR ----------------------------------------------------------------------------------
def test_simulator_sar_and_its_vrts_are_sar_the_optical_is_not(small_scene):
    folder = small_scene
    assert "SARSTEREO_CONTENT=simulated SAR amplitude" in sar_evidence(folder / "sar.tif")
    assert sar_evidence(folder / "sar_rpc.vrt")  # the VRT keeps the raster's metadata
    assert sar_evidence(folder / "optical.tif") == "" and sar_evidence(folder / "optical_true.vrt") == ""


@pytest.fixture(scope="module")
def small_scene(tmp_path_factory, small_simulation):
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.simulation.simulate import write_simulation

    folder = tmp_path_factory.mktemp("stretch-scene")
    write_simulation(small_simulation, folder)
    rpc, _ = fit_rpc_to_model(read_sar_metadata(folder / "sar.json"), 500.0, 650.0)
    write_rpc_vrt(folder / "sar.tif", rpc, folder / "sar_rpc.vrt")
    return folder


def test_complex_metadata_and_sentinel1_names_are_sar(tmp_path):
    z = np.ones((8, 8)) * (3 + 4j)
    assert "complex (CInt16)" in sar_evidence(complex_raster(tmp_path / "anything.tif", z))
    assert "complex (CFloat32)" in sar_evidence(complex_raster(tmp_path / "x.tif", z, gdal.GDT_CFloat32))
    ds = gdal.GetDriverByName("GTiff").Create(str(tmp_path / "grd.tif"), 8, 8, 1, gdal.GDT_UInt16)
    ds.SetMetadata({"TIFFTAG_IMAGEDESCRIPTION": "Sentinel-1B IW GRD HR L1",
                    "TIFFTAG_SOFTWARE": "Sentinel-1 IPF 003.31"})
    ds = None
    assert "TIFFTAG_IMAGEDESCRIPTION=Sentinel-1B IW GRD HR L1" in sar_evidence(tmp_path / "grd.tif")
    for name in ("s1b-iw-grd-vv-20210401t052623-20210401t052648-026269-032297-001.tiff", "s1-grd-vv.tiff",
                 "s1a-s3-slc-vh-20210401t152855-20210401t152914-037258-04638e-001.tiff"):
        plain = tmp_path / name
        gdal.GetDriverByName("GTiff").Create(str(plain), 8, 8, 1, gdal.GDT_UInt16).FlushCache()
        assert "named as a Sentinel-1 measurement raster" in sar_evidence(plain), name
    safe = tmp_path / "S1B_IW_GRDH_1SDV_X.SAFE" / "measurement"
    safe.mkdir(parents=True)
    gdal.GetDriverByName("GTiff").Create(str(safe / "image.tiff"), 8, 8, 1, gdal.GDT_UInt16).FlushCache()
    assert sar_evidence(safe / "image.tiff")
    # a VRT over a Sentinel-1-named raster (sarstereo:sarrpc's output) is SAR through the file it reads
    gdal.Translate(str(tmp_path / "grd_rpc.vrt"), str(tmp_path / "s1-grd-vv.tiff"), format="VRT")
    assert "s1-grd-vv.tiff" in sar_evidence(tmp_path / "grd_rpc.vrt")
    # an RPC fitted by sarstereo:sarrpc (in memory)
    assert "sarstereo:sarrpc" in sar_evidence(tmp_path / "x.tif", rpc_source="sarstereo:sarrpc from s1.xml")


def test_optical_rasters_are_not_sar(tmp_path, shared_data):
    pleiades = shared_data / "s2p_pleiades_pair" / "img_01.tif"  # uint16 with an RPC
    assert sar_evidence(pleiades) == ""
    ds = gdal.GetDriverByName("GTiff").Create(str(tmp_path / "l1.tif"), 8, 8, 1, gdal.GDT_UInt16)
    wgs84 = osr.SpatialReference()
    wgs84.ImportFromEPSG(4326)
    ds.SetGCPs([gdal.GCP(11.0 + i, 48.0 + j, 0.0, 8.0 * i, 8.0 * j) for i in (0, 1) for j in (0, 1)],
               wgs84.ExportToWkt())
    ds.SetMetadata({"TIFFTAG_IMAGEDESCRIPTION": "PLEIADES 1B PRIMARY", "SARSTEREO_CONTENT": "sarsaparilla"})
    ds = None
    assert gdal.Open(str(tmp_path / "l1.tif")).GetGCPCount() == 4
    assert sar_evidence(tmp_path / "l1.tif") == ""  # 16 bits and GCPs alone say nothing
    assert sar_evidence(tmp_path / "l1.tif", rpc_source="fitted to 12 GCPs") == ""


def test_a_vrt_written_by_sarrpc_says_it_is_sar(tmp_path):
    """A SAR image of any name and type: the VRT sarstereo:sarrpc writes records the RPC's origin."""
    from sar_optical_stereo.core.rpc.model import Rpc

    raster = tmp_path / "IMAGE_HH_SRA_strip_007.tif"  # a TerraSAR-X-like name, UInt16: no other rule applies
    gdal.GetDriverByName("GTiff").Create(str(raster), 20, 10, 1, gdal.GDT_UInt16).FlushCache()
    num, den = np.zeros(20), np.zeros(20)
    num[1], den[0] = 1.0, 1.0
    rpc = Rpc(line_off=5.0, samp_off=10.0, lat_off=48.0, lon_off=11.0, height_off=500.0, line_scale=5.0,
              samp_scale=10.0, lat_scale=0.01, lon_scale=0.01, height_scale=100.0, line_num=num, line_den=den,
              samp_num=num, samp_den=den)
    plain = write_rpc_vrt(raster, rpc, tmp_path / "plain.vrt")
    assert sar_evidence(plain) == ""
    marked = write_rpc_vrt(raster, rpc, tmp_path / "sar.vrt", metadata={"SARSTEREO_RPC": "sarstereo:sarrpc from x"})
    assert "fitted by sarstereo:sarrpc from x" in sar_evidence(marked)
