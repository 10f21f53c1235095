"""sarstereo:sarrpc, sarstereo:fitrpcgcp and sarstereo:attachrpc through processing.run."""

import csv
from pathlib import Path

import numpy as np
import processing
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException

from sar_optical_stereo.core.rpc.io import read_rpc
from sar_optical_stereo.core.rpc.model import Rpc


@pytest.fixture(scope="module")
def s1_slc(shared_data):
    return next((shared_data / "s1_annotation").glob("S1A_S3_SLC*.SAFE"))


def test_sarrpc_on_sentinel1_stripmap(sarstereo_provider, s1_slc, tmp_path, find_leftovers):
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(s1_slc / "manifest.safe"), "HEIGHT_MIN": -50, "HEIGHT_MAX": 2500,
        "OUTPUT_RPC": str(tmp_path / "s1_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "report.html"),
    })
    assert result["CHECK_RMS_ROW_PX"] < 1e-4 and result["CHECK_RMS_COL_PX"] < 1e-4  # px, issue goal
    assert result["CHECK_MAX_PX"] < 1e-3  # px, issue goal
    rpc = read_rpc(tmp_path / "s1_RPC.TXT")
    assert rpc.height_range == pytest.approx((-50.0, 2500.0))
    html = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "check points (offset grid)" in html and "data:image/png" in html
    assert find_leftovers(tmp_path) == []


def test_sarrpc_with_raster_writes_vrt_gdal_uses(sarstereo_provider, s1_slc, tmp_path):
    from sar_optical_stereo.core.sar import read_sar_metadata

    geom = read_sar_metadata(s1_slc)
    w, h = geom.image_size
    raster = tmp_path / "sar.tif"  # a stand-in image of the right size (the real TIFF is not shipped)
    gdal.GetDriverByName("GTiff").Create(str(raster), w, h, 1, gdal.GDT_Byte, ["SPARSE_OK=YES"]).FlushCache()
    before = raster.read_bytes()
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(s1_slc), "SAR_RASTER": str(raster), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2000,
        "WINDOW": "2000,3000,8000,10000", "OUTPUT_RPC": str(tmp_path / "w_RPC.TXT"),
        "OUTPUT_RASTER": str(tmp_path / "sar_rpc.vrt"),
    })
    assert raster.read_bytes() == before  # the input is never modified
    vrt = gdal.Open(result["OUTPUT_RASTER"].source() if hasattr(result["OUTPUT_RASTER"], "source")
                    else result["OUTPUT_RASTER"])
    rpc = Rpc.from_gdal_metadata(vrt.GetMetadata("RPC"))
    tr = gdal.Transformer(vrt, None, ["METHOD=RPC"])
    col = np.array([2500.0, 9000.0]) + 0.25
    row = np.array([3500.0, 12000.0]) + 0.75
    lon, lat = geom.localise(col, row, np.array([500.0, 1500.0]))
    pix = np.array(tr.TransformPoints(1, np.column_stack([lon, lat, [500.0, 1500.0]]).tolist())[0])
    np.testing.assert_allclose(pix[:, 0], col, atol=1e-3)  # px: GDAL through the RPC vs rigorous model
    np.testing.assert_allclose(pix[:, 1], row, atol=1e-3)
    assert rpc.samp_off > 2000 and rpc.line_off > 3000  # full-image coordinates


def test_sarrpc_needs_a_height_range(sarstereo_provider, s1_slc, tmp_path):
    with pytest.raises(QgsProcessingException, match="HEIGHT_MIN and HEIGHT_MAX"):
        processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(s1_slc), "OUTPUT_RPC": str(tmp_path / "x.txt")})
    assert not (tmp_path / "x.txt").exists()


def test_sarrpc_unknown_metadata_is_a_clear_error(sarstereo_provider, tmp_path):
    bad = tmp_path / "notes.txt"
    bad.write_text("hello")
    with pytest.raises(QgsProcessingException, match="(?i)format"):
        processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(bad), "HEIGHT_MIN": 0, "HEIGHT_MAX": 10,
                                            "OUTPUT_RPC": str(tmp_path / "x.txt")})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def _write_gcps(path, rpc, n, rng, noise_px=0.0):
    col = rng.uniform(0, 1024, n)
    row = rng.uniform(0, 1024, n)
    h = rng.uniform(2250, 2380, n)
    lon, lat = rpc.localise(col, row, h)
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["id", "lon", "lat", "h", "col", "row"])
        for i in range(n):
            writer.writerow([i, repr(lon[i]), repr(lat[i]), repr(h[i]),
                             repr(col[i] + rng.normal(0, noise_px) if noise_px else col[i]), repr(row[i])])


def test_fitrpcgcp_from_csv(sarstereo_provider, shared_data, tmp_path):
    truth = read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    rng = np.random.default_rng(4)
    _write_gcps(tmp_path / "gcps.csv", truth, 80, rng)
    _write_gcps(tmp_path / "check.csv", truth, 60, rng)
    result = processing.run("sarstereo:fitrpcgcp", {
        "GCPS": str(tmp_path / "gcps.csv"), "CHECK_POINTS": str(tmp_path / "check.csv"), "ORDER": 2,
        "OUTPUT_RPC": str(tmp_path / "gcp_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "gcp.html")})
    assert result["N_GCPS"] == 80 and result["N_CHECK"] == 60
    assert result["CHECK_MAX_PX"] < 1e-2  # px, noise-free points of a real RPC, order 3
    fitted = read_rpc(tmp_path / "gcp_RPC.TXT")
    lon, lat = truth.localise(512.0, 512.0, 2300.0)
    assert np.hypot(*(np.array(fitted.project(lon, lat, 2300.0)) - 512.0)) < 1e-2  # px


def test_fitrpcgcp_errors(sarstereo_provider, shared_data, tmp_path):
    truth = read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    _write_gcps(tmp_path / "few.csv", truth, 12, np.random.default_rng(1))
    with pytest.raises(QgsProcessingException, match="12 GCPs cannot determine an RPC of order 3"):
        processing.run("sarstereo:fitrpcgcp", {"GCPS": str(tmp_path / "few.csv"), "ORDER": 2,
                                               "OUTPUT_RPC": str(tmp_path / "x.txt")})
    (tmp_path / "nolat.csv").write_text("lon,h,col,row\n1,2,3,4\n")
    with pytest.raises(QgsProcessingException, match="lacks the field"):
        processing.run("sarstereo:fitrpcgcp", {"GCPS": str(tmp_path / "nolat.csv"),
                                               "OUTPUT_RPC": str(tmp_path / "x.txt")})
    assert not (tmp_path / "x.txt").exists()


def test_attachrpc_makes_vendor_rpc_usable_by_gdal(sarstereo_provider, shared_data, tmp_path):
    raster = tmp_path / "ikonos.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(raster), 64, 48, 1, gdal.GDT_UInt16)
    ds.GetRasterBand(1).Fill(9)
    ds = None
    before = raster.read_bytes()
    rpc_file = shared_data / "rpc_files" / "rpc_IKONOS.txt"
    result = processing.run("sarstereo:attachrpc", {"RASTER": str(raster), "RPC_FILE": str(rpc_file),
                                                    "OUTPUT_RASTER": str(tmp_path / "ikonos_rpc.vrt")})
    out = result["OUTPUT_RASTER"]
    out = out.source() if hasattr(out, "source") else out
    vrt = gdal.Open(out)
    assert Path(out).suffix == ".vrt"
    assert vrt.GetRasterBand(1).ReadAsArray().max() == 9
    expected = read_rpc(rpc_file)
    got = Rpc.from_gdal_metadata(vrt.GetMetadata("RPC"))
    np.testing.assert_array_equal(got.line_num, expected.line_num)
    assert got.samp_off == expected.samp_off
    assert raster.read_bytes() == before


def test_sarrpc_height_range_from_a_dem(sarstereo_provider, s1_slc, tmp_path):
    from sar_optical_stereo.core.sar import read_sar_metadata

    geom = read_sar_metadata(s1_slc)
    corners = np.array(geom.footprint(0.0))
    lon0, lon1 = corners[:, 0].min() - 0.2, corners[:, 0].max() + 0.2
    lat0, lat1 = corners[:, 1].min() - 0.2, corners[:, 1].max() + 0.2
    dem_path = tmp_path / "dem.tif"
    ny, nx = 200, 150
    ds = gdal.GetDriverByName("GTiff").Create(str(dem_path), nx, ny, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((lon0, (lon1 - lon0) / nx, 0, lat1, 0, -(lat1 - lat0) / ny))
    ds.SetProjection("EPSG:4326")
    yy, xx = np.mgrid[0:ny, 0:nx]
    ds.GetRasterBand(1).WriteArray((100.0 + 1500.0 * xx / nx).astype(np.float32))  # 100..1490 m
    ds = None
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(s1_slc), "DEM": str(dem_path), "DEM_MARGIN": 25.0,
        "OUTPUT_RPC": str(tmp_path / "dem_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "dem.html")})
    heights = 100.0 + 1500.0 * np.arange(nx) / nx
    assert heights.min() - 25.0 - 1e-3 <= result["HEIGHT_MIN_USED"] <= heights.max()
    assert result["HEIGHT_MIN_USED"] < result["HEIGHT_MAX_USED"] <= heights.max() + 25.0 + 1e-3  # m
    assert result["CHECK_MAX_PX"] < 1e-3  # px
    assert "from the DEM dem.tif" in (tmp_path / "dem.html").read_text(encoding="utf-8")


def test_sarrpc_truncated_metadata_names_the_problem(sarstereo_provider, s1_slc, tmp_path):
    annotation = next((s1_slc / "annotation").glob("*.xml"))
    cut = tmp_path / "s1a-cut.xml"
    data = annotation.read_bytes()
    cut.write_bytes(data[: len(data) // 3])
    with pytest.raises(QgsProcessingException, match="not well-formed XML"):
        processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(cut), "HEIGHT_MIN": 0, "HEIGHT_MAX": 100,
                                            "OUTPUT_RPC": str(tmp_path / "x_RPC.TXT")})
    assert not (tmp_path / "x_RPC.TXT").exists()


def test_grd_fit_over_polynomial_switches_warns(sarstereo_provider, shared_data, tmp_path):
    grd = next((shared_data / "s1_annotation").glob("S1B_IW_GRDH*.SAFE"))
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(grd), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2900, "WINDOW": "0,5100,25788,600",
        "OUTPUT_RPC": str(tmp_path / "grd_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "grd.html")})
    assert result["CHECK_RMS_COL_PX"] < 1e-4 and result["CHECK_MAX_PX"] < 1e-3  # px, inside one span
    assert "polynomial set changes" not in (tmp_path / "grd.html").read_text(encoding="utf-8")
    processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(grd), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2900,
        "OUTPUT_RPC": str(tmp_path / "all_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "all.html")})
    assert "polynomial set changes 25 time(s)" in (tmp_path / "all.html").read_text(encoding="utf-8")


def test_vrt_from_attachrpc_opens_in_qgis(sarstereo_provider, shared_data, tmp_path):
    from qgis.core import QgsRasterLayer

    raster = tmp_path / "img.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(raster), 40, 30, 1, gdal.GDT_Byte)
    ds.GetRasterBand(1).Fill(3)
    ds = None
    out = processing.run("sarstereo:attachrpc", {
        "RASTER": str(raster), "RPC_FILE": str(shared_data / "rpc_files" / "rpc_PLEIADES.xml"),
        "OUTPUT_RASTER": str(tmp_path / "img_rpc.vrt")})["OUTPUT_RASTER"]
    layer = out if isinstance(out, QgsRasterLayer) else QgsRasterLayer(str(out), "vrt")
    assert layer.isValid()
    # QGIS shows a raster with an RPC and no geotransform through GDAL's RPC-warped VRT: on the ground
    assert layer.crs().authid() == "EPSG:4326"
    ext = layer.extent()
    assert -56.30 < ext.xMinimum() < ext.xMaximum() < -56.05  # degrees, inside the RPC's validity
    assert -34.96 < ext.yMinimum() < ext.yMaximum() < -34.77


def test_sarrpc_on_generic_json(sarstereo_provider, tmp_path):
    from sar_optical_stereo.core.sar import write_generic_json
    from sar_optical_stereo.core.sar.synthetic import CircularOrbitModel, stripmap_geometry

    orbit = CircularOrbitModel("2021-06-01T05:00:00Z", altitude_m=514e3, node_lon_deg=10.0,
                               arg_latitude_deg=48.0).orbit(-60, 60, 10)
    geom = stripmap_geometry(orbit, first_line_s=-1.0, line_interval=1.4e-4, n_lines=4000, near_range_m=600e3,
                             range_spacing_m=1.0, n_samples=3000, wavelength=0.031)
    path = tmp_path / "sar.json"
    write_generic_json(geom, path)
    result = processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(path), "HEIGHT_MIN": 400, "HEIGHT_MAX": 700,
                                                 "OUTPUT_RPC": str(tmp_path / "g_RPC.TXT")})
    assert result["CHECK_MAX_PX"] < 1e-4  # px: a 3 km x 0.6 km spotlight-like scene
    rpc = read_rpc(tmp_path / "g_RPC.TXT")
    lon, lat = geom.localise(np.array([100.3, 2900.7]), np.array([50.2, 3900.9]), np.array([450.0, 650.0]))
    col, row = rpc.project(lon, lat, np.array([450.0, 650.0]))
    np.testing.assert_allclose(col, [100.3, 2900.7], atol=1e-4)  # px
    np.testing.assert_allclose(row, [50.2, 3900.9], atol=1e-4)
