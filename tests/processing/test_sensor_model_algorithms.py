"""sarstereo:sarrpc, sarstereo:fitrpcgcp and sarstereo:attachrpc through processing.run."""

import csv
from pathlib import Path

import numpy as np
import processing
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException, QgsProcessingFeedback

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
    # px; the goal: RMS < 1e-4, max < 1e-3. Measured in both passes: RMS row 3.2e-7 (allowed 1e-6,
    # physically negligible), RMS column 1.25e-5, max 5.8e-5
    assert result["CHECK_RMS_ROW_PX"] < 1e-6 and result["CHECK_RMS_COL_PX"] < 3e-5
    assert result["CHECK_MAX_PX"] < 1.5e-4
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
    # px: GDAL through the RPC vs rigorous model, the fit's error: measured 2.5e-7 (columns), 1.0e-9 (rows) in
    # both passes (the fit's check-grid maximum 1.1e-6); allowed 1e-6 px, physically negligible
    # the VRT is the window (before: the whole image), its RPC in the window's grid: pixel (0, 0) is the
    # image's (2000, 3000)
    assert (vrt.RasterXSize, vrt.RasterYSize) == (8000, 10000)
    np.testing.assert_allclose(pix[:, 0], col - 2000, atol=1e-6)
    np.testing.assert_allclose(pix[:, 1], row - 3000, atol=1e-6)
    assert abs(rpc.samp_off - 3999.5) < 1e-9 and abs(rpc.line_off - 4999.5) < 1e-9  # px: the window's centre
    assert Rpc.from_gdal_metadata(gdal.Open(str(tmp_path / "sar_rpc.vrt")).GetMetadata("RPC")).to_gdal_metadata(
    ) == read_rpc(tmp_path / "w_RPC.TXT").copy(min_lon=rpc.min_lon, min_lat=rpc.min_lat, max_lon=rpc.max_lon,
                                               max_lat=rpc.max_lat).to_gdal_metadata()  # the file: the same RPC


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
            # repr of a Python float: the shortest text that reads back exactly (numpy 2's repr of its own
            # scalars is "np.float64(...)")
            writer.writerow([i, repr(float(lon[i])), repr(float(lat[i])), repr(float(h[i])),
                             repr(float(col[i] + rng.normal(0, noise_px) if noise_px else col[i])),
                             repr(float(row[i]))])


def test_fitrpcgcp_from_csv(sarstereo_provider, shared_data, tmp_path):
    truth = read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    rng = np.random.default_rng(4)
    _write_gcps(tmp_path / "gcps.csv", truth, 80, rng)
    _write_gcps(tmp_path / "check.csv", truth, 60, rng)
    result = processing.run("sarstereo:fitrpcgcp", {
        "GCPS": str(tmp_path / "gcps.csv"), "CHECK_POINTS": str(tmp_path / "check.csv"), "ORDER": "3",
        "OUTPUT_RPC": str(tmp_path / "gcp_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "gcp.html")})
    assert result["N_GCPS"] == 80 and result["N_CHECK"] == 60
    # px, noise-free points of a real RPC, order 3: a refit of an exact model, measured 3.1e-9 in both passes;
    # allowed 1e-6 px, physically negligible
    assert result["CHECK_MAX_PX"] < 1e-6
    fitted = read_rpc(tmp_path / "gcp_RPC.TXT")
    lon, lat = truth.localise(512.0, 512.0, 2300.0)
    assert np.hypot(*(np.array(fitted.project(lon, lat, 2300.0)) - 512.0)) < 1e-6  # px; measured 8.4e-11


@pytest.mark.parametrize("order, terms", [("1", 4), ("2", 10), ("3", 20)])
def test_fitrpcgcp_order_by_name(sarstereo_provider, shared_data, tmp_path, order, terms):
    """Before: ORDER=3 was refused and ORDER=1 silently fitted order 2 (an index). Now the name is the order."""
    truth = read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    _write_gcps(tmp_path / "gcps.csv", truth, 60, np.random.default_rng(2))
    processing.run("sarstereo:fitrpcgcp", {"GCPS": str(tmp_path / "gcps.csv"), "ORDER": order,
                                           "OUTPUT_RPC": str(tmp_path / "o_RPC.TXT")})
    fitted = read_rpc(tmp_path / "o_RPC.TXT")
    for coeffs in (fitted.samp_num, fitted.line_num):
        assert np.all(coeffs[terms:] == 0.0) and np.any(coeffs[terms - 1:terms] != 0.0), order


def test_fitrpcgcp_errors(sarstereo_provider, shared_data, tmp_path):
    truth = read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    _write_gcps(tmp_path / "few.csv", truth, 12, np.random.default_rng(1))
    with pytest.raises(QgsProcessingException, match="12 GCPs cannot determine an RPC of order 3"):
        processing.run("sarstereo:fitrpcgcp", {"GCPS": str(tmp_path / "few.csv"), "ORDER": "3",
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
    assert result["CHECK_MAX_PX"] < 5e-5  # px; measured 2.0e-5 in both passes (issue goal: < 1e-3)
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


def test_grd_fit_over_polynomial_switches_is_refused(sarstereo_provider, shared_data, tmp_path):
    """Before: an RPC of the whole IW GRD missing the model by hundreds of pixels was written with a warning.
    Now it is not written; the error names the continuous spans and a WINDOW that fits, and that one does."""
    grd = next((shared_data / "s1_annotation").glob("S1B_IW_GRDH*.SAFE"))
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(grd), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2900, "WINDOW": "0,5100,25788,600",
        "OUTPUT_RPC": str(tmp_path / "grd_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "grd.html")})
    # px, inside one span; measured RMS column 4.7e-5, max 1.35e-4 in both passes (issue goal: 1e-4, 1e-3)
    assert result["CHECK_RMS_COL_PX"] < 1e-4 and result["CHECK_MAX_PX"] < 3e-4
    assert "polynomial set changes" not in (tmp_path / "grd.html").read_text(encoding="utf-8")
    with pytest.raises(QgsProcessingException) as err:
        processing.run("sarstereo:sarrpc", {
            "SAR_METADATA": str(grd), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2900,
            "OUTPUT_RPC": str(tmp_path / "all_RPC.TXT"), "OUTPUT_REPORT": str(tmp_path / "all.html")})
    text = str(err.value)
    # measured: 722 px (RMS column 13.3 px) over the 25 switches, the largest jump 19.3 px
    assert "misses the rigorous model by up to 722 px" in text and "limit of 0.1 px; it was not written" in text
    assert "at 25 row(s)" in text and "continuous row spans 0..394, 394..1062" in text
    assert not (tmp_path / "all_RPC.TXT").exists() and not (tmp_path / "all.html").exists()
    window = text.split("WINDOW=")[1].split(" ")[0]
    ok = processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(grd), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2900,
                                             "WINDOW": window, "OUTPUT_RPC": str(tmp_path / "span_RPC.TXT")})
    assert ok["CHECK_MAX_PX"] < 3e-4  # px: the suggested window lies inside one span; measured 1.3e-4


def test_grd_polynomial_set_rule_evidence(shared_data):
    """What the IW GRD's geolocation grid says about which slant/ground-range set applies (see
    core/sar/geometry.py): it rejects 'the set before' and linear interpolation between sets, and cannot
    tell 'nearest' from 'next', because all its lines lie 0.080-0.091 s before a set's epoch."""
    from sar_optical_stereo.core.sar import read_sentinel1_product
    from sar_optical_stereo.core.sar.sentinel1 import pixel_to_col

    p = read_sentinel1_product(next((shared_data / "s1_annotation").glob("S1B_IW_GRDH*.SAFE")))
    g, grid = p.geometry, p.grid
    t, r = g.geo2rdr(grid.longitude, grid.latitude, grid.height)
    t_line = t - g._bistatic_shift(r)
    epochs = g._conv_t
    nxt = np.searchsorted(epochs, t_line)
    before_epoch = epochs[nxt] - t_line
    assert 0.079 < before_epoch.min() and before_epoch.max() < 0.092  # s
    nearest = np.argmin(np.abs(epochs[None, :] - t_line[:, None]), axis=1)
    assert np.array_equal(nearest, nxt)

    def col_of(index):
        convs = g.ground_range_conversions
        return np.array([convs[k].ground_range(x) for k, x in zip(index, r)]) / g.ground_range_spacing + 0.5

    truth = pixel_to_col(grid.pixel)
    assert np.max(np.abs(col_of(nxt) - truth)) < 1e-5  # px; measured 3.5e-6
    assert np.max(np.abs(col_of(nxt - 1) - truth)) > 10.0  # px; measured 16.8: the set before is wrong
    w = (t_line - epochs[nxt - 1]) / (epochs[nxt] - epochs[nxt - 1])
    interp = (1 - w) * col_of(nxt - 1) + w * col_of(nxt)
    assert np.max(np.abs(interp - truth)) > 1.0  # px; measured 1.5: interpolating between sets is wrong too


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
    # px: a 3 km x 0.6 km spotlight-like scene; measured 5.7e-9 in both passes: allowed 1e-6 px, physically
    # negligible (a bound of a few times that figure would be a round-off-level one)
    assert result["CHECK_MAX_PX"] < 1e-6
    rpc = read_rpc(tmp_path / "g_RPC.TXT")
    lon, lat = geom.localise(np.array([100.3, 2900.7]), np.array([50.2, 3900.9]), np.array([450.0, 650.0]))
    col, row = rpc.project(lon, lat, np.array([450.0, 650.0]))
    np.testing.assert_allclose(col, [100.3, 2900.7], atol=1e-6)  # px; measured 4.7e-9
    np.testing.assert_allclose(row, [50.2, 3900.9], atol=1e-6)  # px; measured 1.0e-9


class _Log(QgsProcessingFeedback):
    """A feedback that keeps what the algorithm says."""

    def __init__(self):
        super().__init__()
        self.infos, self.warnings = [], []

    def pushInfo(self, info):
        self.infos.append(info)
        super().pushInfo(info)

    def pushWarning(self, warning):
        self.warnings.append(warning)
        super().pushWarning(warning)


def test_sarrpc_height_range_from_the_footprint_not_its_bounding_box(sarstereo_provider, s1_slc, tmp_path):
    """A 5000 m tower in a corner of the footprint's lon/lat box, outside the footprint, no longer sets the range."""
    from sar_optical_stereo.core.sar import read_sar_metadata

    geom = read_sar_metadata(s1_slc)
    corners = np.array(geom.footprint(0.0))  # (2, 4) lon, lat of the image corners
    lon0, lon1, lat0, lat1 = corners[0].min(), corners[0].max(), corners[1].min(), corners[1].max()
    nx, ny = 300, 400
    dem_path = tmp_path / "dem.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(dem_path), nx, ny, 1, gdal.GDT_Float32)
    gt = (lon0 - 0.05, (lon1 - lon0 + 0.1) / nx, 0, lat1 + 0.05, 0, -(lat1 - lat0 + 0.1) / ny)
    ds.SetGeoTransform(gt)
    ds.SetProjection("EPSG:4326")
    z = np.full((ny, nx), 200.0, np.float32)
    z[:40, :30] = 5000.0  # the box's north-west corner
    ds.GetRasterBand(1).WriteArray(z)
    ds = None
    lon_c, lat_c = gt[0] + 15 * gt[1], gt[3] + 20 * gt[5]
    col, row = geom.project(lon_c, lat_c, 5000.0)
    w, h = geom.image_size
    assert not (0 <= col <= w and 0 <= row <= h)  # the tower is not in the image
    log = _Log()
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(s1_slc), "DEM": str(dem_path), "DEM_DATUM": "ellipsoid", "DEM_MARGIN": 10.0,
        "OUTPUT_RPC": str(tmp_path / "f_RPC.TXT")}, feedback=log)
    # m: 200 ± 10, the tower left out (before: 5010 m)
    assert result["HEIGHT_MIN_USED"] == pytest.approx(190.0, abs=1e-9)
    assert result["HEIGHT_MAX_USED"] == pytest.approx(210.0, abs=1e-9)


def test_sarrpc_reads_the_datum_a_dem_declares(sarstereo_provider, tmp_path):
    """Before: DEM=dem.tif (the simulator's, declaring EGM96) failed asking for vertical_datum='egm96'."""
    scene = tmp_path / "scene"
    processing.run("sarstereo:simulatescene", {"PRESET": "small", "OUTPUT_FOLDER": str(scene)})
    log = _Log()
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(scene / "sar.json"), "DEM": str(scene / "dem.tif"),
        "OUTPUT_RPC": str(tmp_path / "d_RPC.TXT")}, feedback=log)
    assert any("declares EGM96 geoid heights" in line for line in log.infos)
    from sar_optical_stereo.core.io.dem import Dem

    dem = Dem.open(scene / "dem.tif")  # ellipsoidal heights: H + N
    assert dem.height_range[0] - 50.0 - 1e-6 <= result["HEIGHT_MIN_USED"]  # m, within the DEM's range + margin
    assert result["HEIGHT_MAX_USED"] <= dem.height_range[1] + 50.0 + 1e-6
    with pytest.raises(QgsProcessingException, match="declares EGM96 geoid heights in its CRS, but EGM2008"):
        processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(scene / "sar.json"), "DEM": str(scene / "dem.tif"),
                                            "DEM_DATUM": "egm2008", "OUTPUT_RPC": str(tmp_path / "e_RPC.TXT")})
    # a DEM that declares nothing is taken as EGM96 (SRTM's datum), and the log says so
    plain = tmp_path / "plain.tif"
    gdal.Translate(str(plain), str(scene / "dem.tif"), outputSRS="EPSG:4326")
    log = _Log()
    processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(scene / "sar.json"), "DEM": str(plain),
                                        "OUTPUT_RPC": str(tmp_path / "p_RPC.TXT")}, feedback=log)
    assert any("declares no vertical datum; EGM96 geoid heights are assumed" in line for line in log.infos)


def test_sarrpc_warns_of_absurd_height_ranges(sarstereo_provider, s1_slc, tmp_path):
    log = _Log()
    processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(s1_slc), "HEIGHT_MIN": -1000, "HEIGHT_MAX": 9000,
                                        "OUTPUT_RPC": str(tmp_path / "a_RPC.TXT")}, feedback=log)
    # the annotation's geolocation grid: heights 0..x m (the terrain range found)
    from sar_optical_stereo.core.sar import read_sentinel1_product

    grid = read_sentinel1_product(s1_slc).grid
    expected = f"reaches far beyond the terrain, {grid.height.min():.0f}..{grid.height.max():.0f} m"
    assert any(expected in w and "geolocation grid" in w for w in log.warnings), log.warnings
    log = _Log()
    processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(s1_slc), "HEIGHT_MIN": -50, "HEIGHT_MAX": 2500,
                                        "OUTPUT_RPC": str(tmp_path / "b_RPC.TXT")}, feedback=log)
    assert not any("far beyond the terrain" in w for w in log.warnings)


@pytest.mark.parametrize("version", ("1.1.0", "1.2.1", "1.3.0", "1.4.0", "1.5"))
def test_sarrpc_on_every_shared_sicd_passes_its_check_points(sarstereo_provider, shared_data, tmp_path, version):
    """The issue's "done when": sarrpc on each SICD of ../shared/data/sicd (monostatic and bistatic polar format)
    passes its check points (measured 1.5e-9 .. 4.4e-5 px; the default limit is far above)."""
    src = shared_data / "sicd" / f"example-sicd-{version}.xml"
    result = processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(src), "HEIGHT_MIN": -100, "HEIGHT_MAX": 500,
                                                 "OUTPUT_RPC": str(tmp_path / "rpc.txt")})
    assert result["CHECK_MAX_PX"] < 1e-3 and result["FIT_MAX_PX"] < 1e-3  # px (measured <= 9.4e-5)
    from sar_optical_stereo.core.sar.sicd import read_sicd_xml

    meta = read_sicd_xml(src)
    rpc = read_rpc(tmp_path / "rpc.txt")
    assert rpc.height_off == pytest.approx(200.0)  # the middle of the heights fitted
    # the SCP's pixel (SICD index + 0.5 = GDAL) at the SCP's height through the RPC: the SCP's position (the file
    # states both; 1e-6 deg = 0.1 m, the RPC's error there is 1e-9 px)
    lon, lat = rpc.localise(meta.scp_col + 0.5, meta.scp_row + 0.5, meta.scp_llh[2])
    assert float(lat) == pytest.approx(meta.scp_llh[0], abs=1e-6) and float(lon) == pytest.approx(meta.scp_llh[1],
                                                                                                  abs=1e-6)


@pytest.mark.parametrize("change, message", [
    (("<ARPPoly>", "<ARPPolyX>", "</ARPPoly>", "</ARPPolyX>"), r"Position/ARPPoly"),
    (("<Type>RGAZIM</Type>", "<Type>FANCY</Type>"), r"unknown grid type 'FANCY' \(Grid/Type\)"),
    (("<CollectType>MONOSTATIC</CollectType>", "<CollectType>MULTISTATIC</CollectType>"),
     r"unknown collection type 'MULTISTATIC' \(CollectionInfo/CollectType\)"),
])
def test_sarrpc_refuses_a_bad_sicd_naming_the_element(sarstereo_provider, shared_data, tmp_path, change, message):
    text = (shared_data / "sicd" / "example-sicd-1.3.0.xml").read_text(encoding="utf-8")
    for old, new in zip(change[::2], change[1::2]):
        text = text.replace(old, new)
    bad = tmp_path / "bad.xml"
    bad.write_text(text, encoding="utf-8")
    with pytest.raises(QgsProcessingException, match=message):
        processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(bad), "HEIGHT_MIN": 0, "HEIGHT_MAX": 100,
                                            "OUTPUT_RPC": str(tmp_path / "x.txt")})
    assert not (tmp_path / "x.txt").exists()
