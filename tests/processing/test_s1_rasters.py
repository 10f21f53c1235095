"""Real Sentinel-1 rasters carry their geolocation grid as GCPs: every algorithm takes them.

The measurement rasters are made as the real products are (full size, CInt16 / UInt16, the annotation's
grid as GCPs; see ``write_s1_measurement`` in tests/conftest.py).  Truth: the annotation's own grid and the
rigorous range-Doppler model it was checked against (tests/core/test_sar_sentinel1.py), GDAL's RPC
transformer, and a rigorous pushbroom camera (the simulator's) placed over the same scene.
"""

from __future__ import annotations

import csv

import numpy as np
import processing
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException, QgsRasterLayer, QgsVectorLayer

from sar_optical_stereo.core.io.display import DisplayMapping
from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
from sar_optical_stereo.core.rpc.io import GCPS_DROPPED_KEY, WINDOW_KEY, read_raster_rpc, write_rpc_txt
from sar_optical_stereo.core.sar import read_sentinel1_product
from sar_optical_stereo.core.simulation.sensors import build_pushbroom


def test_sarrpc_takes_the_measurement_raster_as_qgis_opens_it(sarstereo_provider, s1_measurement, tmp_path):
    """Before: 'The SAR image is 29332 x 39204 pixels but the metadata describes 18998 x 36895' (the size of
    QGIS's warped view). Now the size comes from the file, and the VRT written is shown through its RPC."""
    safe, raster = s1_measurement("SLC")
    layer = QgsRasterLayer(str(raster), "measurement")
    assert layer.isValid() and (layer.width(), layer.height()) != (18998, 36895)  # QGIS's warped view
    before = raster.read_bytes()
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(safe), "SAR_RASTER": layer, "HEIGHT_MIN": -50, "HEIGHT_MAX": 2500,
        "OUTPUT_RPC": str(tmp_path / "slc_RPC.TXT"), "OUTPUT_RASTER": str(tmp_path / "slc_rpc.vrt")})
    assert raster.read_bytes() == before
    assert result["CHECK_MAX_PX"] < 1.5e-4  # px; measured 5.9e-5 in both passes (issue 3's goal: < 1e-3)
    vrt = gdal.Open(str(tmp_path / "slc_rpc.vrt"))
    assert (vrt.RasterXSize, vrt.RasterYSize) == (18998, 36895)
    assert vrt.GetRasterBand(1).DataType == gdal.GDT_CInt16
    assert vrt.GetGCPCount() == 0 and "945 GCPs" in vrt.GetMetadataItem(GCPS_DROPPED_KEY)
    # QGIS shows the VRT through its RPC (EPSG:4326, the scene's footprint), and so does the display mapping
    shown = QgsRasterLayer(str(tmp_path / "slc_rpc.vrt"), "vrt")
    mapping = DisplayMapping.for_raster(tmp_path / "slc_rpc.vrt")
    assert shown.crs().authid() == "EPSG:4326" and mapping.kind == "rpc"
    grid = read_sentinel1_product(safe).grid
    ext = shown.extent()
    assert ext.xMinimum() < grid.longitude.min() + 0.05 and ext.xMaximum() > grid.longitude.max() - 0.05
    # the annotation's grid points, through GDAL's RPC transformer on the VRT (the geometry GDAL and QGIS use)
    tr = gdal.Transformer(vrt, None, ["METHOD=RPC"])
    pix, ok = tr.TransformPoints(1, np.column_stack([grid.longitude, grid.latitude, grid.height]).tolist())
    pix = np.asarray(pix)
    assert all(ok)
    err = np.hypot(pix[:, 0] - (grid.pixel + 0.5), pix[:, 1] - (grid.line + 0.5))
    assert err.max() < 0.01  # px; measured 0.0031 (the rigorous model vs the annotation: 0.0030, issue 3)


def test_grd_measurement_raster_with_a_window(sarstereo_provider, s1_measurement, tmp_path):
    safe, raster = s1_measurement("GRD")
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(safe), "SAR_RASTER": str(raster), "HEIGHT_MIN": 0, "HEIGHT_MAX": 2900,
        "WINDOW": "0,5100,25788,600", "OUTPUT_RPC": str(tmp_path / "grd_RPC.TXT"),
        "OUTPUT_RASTER": str(tmp_path / "grd_rpc.vrt")})
    assert result["CHECK_MAX_PX"] < 3e-4  # px; measured 1.35e-4 in both passes (issue goal: < 1e-3)
    vrt = gdal.Open(str(tmp_path / "grd_rpc.vrt"))
    assert vrt.GetRasterBand(1).DataType == gdal.GDT_UInt16 and vrt.GetGCPCount() == 0
    # before: the VRT was the whole 25788 x 16685 raster with an RPC valid in the window only; now it is the
    # window, its RPC in the window's grid (tests/plugin/test_window_chain.py runs the whole chain on one)
    assert (vrt.RasterXSize, vrt.RasterYSize) == (25788, 600)
    assert vrt.GetMetadataItem(WINDOW_KEY) == "0,5100,25788,600"
    assert (result["WINDOW_COL_OFF"], result["WINDOW_ROW_OFF"]) == (0, 5100)
    rpc = read_raster_rpc(tmp_path / "grd_rpc.vrt")
    assert abs(rpc.line_off - 299.5) < 1e-9  # px: the window's centre row, in the window's grid
    # GDAL's RPC transformer on the VRT against the rigorous model at independent pixels of the window
    geom = read_sentinel1_product(safe).geometry
    rng = np.random.default_rng(5)
    col, row, h = rng.uniform(0, 25788, 300), rng.uniform(0, 600, 300), rng.uniform(0, 2900, 300)
    lon, lat = geom.localise(col, row + 5100, h)
    pix, ok = gdal.Transformer(vrt, None, ["METHOD=RPC"]).TransformPoints(1, np.column_stack([lon, lat, h]).tolist())
    miss = np.hypot(np.asarray(pix)[:, 0] - col, np.asarray(pix)[:, 1] - row)
    # px: measured 1.74e-4, the fit's own error (its check grid's largest residual is 1.35e-4; these points reach
    # the window's edges, which the check grid, half a cell inside, does not)
    assert all(ok) and miss.max() < 4e-4


def test_a_raster_of_another_size_is_refused(sarstereo_provider, s1_measurement, tmp_path):
    safe, _ = s1_measurement("SLC")
    wrong = tmp_path / "wrong.tif"
    gdal.GetDriverByName("GTiff").Create(str(wrong), 1000, 900, 1, gdal.GDT_CInt16, ["SPARSE_OK=TRUE"]).FlushCache()
    with pytest.raises(QgsProcessingException, match="is 1000 x 900 pixels but the metadata describes 18998 x 36895"):
        processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(safe), "SAR_RASTER": str(wrong), "HEIGHT_MIN": 0,
                                            "HEIGHT_MAX": 100, "OUTPUT_RPC": str(tmp_path / "x_RPC.TXT")})


@pytest.fixture(scope="module")
def optical_over_s1(s1_measurement, tmp_path_factory):
    """An optical image (sparse raster with an RPC fitted to a rigorous pushbroom camera) over the SLC scene."""
    safe, _ = s1_measurement("SLC")
    geom = read_sentinel1_product(safe).geometry
    w, h = geom.image_size
    lon, lat = geom.localise(np.array([0.45 * w, 0.55 * w]), np.array([0.45 * h, 0.55 * h]), 300.0)
    bounds = (np.array([lon.min(), lon.max(), lon.min(), lon.max()]),
              np.array([lat.min(), lat.min(), lat.max(), lat.max()]), np.full(4, 300.0))
    camera = build_pushbroom((float(lon.mean()), float(lat.mean()), 300.0), bounds, gsd_m=4.0)
    rpc, report = fit_rpc_to_model(camera, -50.0, 2500.0)
    # px: round-off level, measured 2.0e-9 in both passes (6.7e-7 on this machine before core/rpc/fit.py took
    # GCV's residual from the residual vector); allowed 1e-6 px, physically negligible (4 µm)
    assert report.check.stats()["max_px"] < 1e-6
    folder = tmp_path_factory.mktemp("optical-s1")
    path = folder / "optical.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), *camera.image_size, 1, gdal.GDT_UInt16, ["SPARSE_OK=TRUE"])
    ds.SetMetadata(rpc.to_gdal_metadata(), "RPC")
    ds = None
    return path, camera


def test_epipolar_curves_from_a_raster_with_gcps_and_an_rpc(sarstereo_provider, s1_measurement, optical_over_s1,
                                                           tmp_path):
    """Before: 'georeferenced by GCPs, which this plugin does not convert'. Now a raster that carries GCPs and an
    RPC (here the RPC of sarrpc as a _RPC.TXT sidecar) is a source like any other; its point geometries are read
    in the display QGIS gives it (through the GCPs)."""
    safe, raster = s1_measurement("SLC")
    geom = read_sentinel1_product(safe).geometry
    rpc, _ = fit_rpc_to_model(geom, -50.0, 2500.0)
    sar = tmp_path / raster.name
    sar.symlink_to(raster)
    write_rpc_txt(rpc, tmp_path / (sar.stem + "_RPC.TXT"))
    assert read_raster_rpc(sar).image_size == (18998, 36895) and gdal.Open(str(sar)).GetGCPCount() == 945
    optical, camera = optical_over_s1
    w, h = geom.image_size
    cols, rows = np.array([0.48 * w, 0.52 * w]), np.array([0.5 * h, 0.47 * h])
    with open(tmp_path / "p.csv", "w", newline="") as fh:
        csv.writer(fh).writerows([("id", "col", "row")] + [(i + 1, c, r) for i, (c, r) in enumerate(zip(cols, rows))])
    result = processing.run("sarstereo:epipolarcurves", {
        "SOURCE_RASTER": str(sar), "TARGET_RASTER": str(optical), "POINTS": str(tmp_path / "p.csv"),
        "HEIGHT_MIN": 0, "HEIGHT_MAX": 1000, "HEIGHT_STEP": 100, "OUTPUT": "memory:", "OUTPUT_POINTS": "memory:"})
    assert result["N_CURVES"] == 2 and result["N_SKIPPED"] == 0
    vertices = list(result["OUTPUT_POINTS"].getFeatures())
    # truth: the rigorous SAR model localises the pixel, the rigorous camera projects it
    worst = 0.0
    for f in vertices:
        lon, lat = geom.localise(f["src_col"], f["src_row"], f["h"])
        c, r = camera.project(lon, lat, f["h"])
        worst = max(worst, float(np.hypot(c - f["col"], r - f["row"])))
    assert worst < 7e-5  # px; the two RPC fits (the SAR one's 5.9e-5 px at most); measured 2.7e-5 in both passes
    # the same pixels given as points where QGIS shows them: through the raster's GCPs
    display = DisplayMapping.for_raster(sar)
    assert display.kind == "gcp"
    x, y = display.to_display(cols, rows)
    layer = QgsVectorLayer("Point?crs=EPSG:4326&field=id:integer", "pts", "memory")
    from qgis.core import QgsFeature, QgsGeometry, QgsPointXY

    feats = []
    for i, (a, b) in enumerate(zip(x, y)):
        feat = QgsFeature(layer.fields())
        feat.setAttributes([i + 1])
        feat.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(float(a), float(b))))
        feats.append(feat)
    layer.dataProvider().addFeatures(feats)
    by_geom = processing.run("sarstereo:epipolarcurves", {
        "SOURCE_RASTER": str(sar), "TARGET_RASTER": str(optical), "POINTS": layer, "HEIGHT_MIN": 0,
        "HEIGHT_MAX": 1000, "HEIGHT_STEP": 100, "OUTPUT": "memory:"})
    got = np.array([(f["src_col"], f["src_row"]) for f in by_geom["OUTPUT"].getFeatures()])
    # each point is read as the pixel QGIS shows there (GDAL's geo -> pixel polynomial, checked pixel by pixel
    # with index rasters in test_display_mapping.py) ...
    np.testing.assert_allclose(got, np.column_stack(display.to_pixel(x, y)), atol=1e-9)  # px
    # ... which over a whole S1 scene is not the exact inverse of GDAL's pixel -> geo polynomial: QGIS's own
    # display of such a raster is that far off (measured 1.75 px here); the RPC is the geometry, not the display
    assert np.max(np.abs(got - np.column_stack([cols, rows]))) < 3.0  # px


def test_attachrpc_on_a_measurement_raster_with_gcps(sarstereo_provider, s1_measurement, tmp_path):
    """The VRT attachrpc writes for a raster with GCPs is shown by QGIS through the RPC it carries."""
    safe, raster = s1_measurement("GRD")
    geom = read_sentinel1_product(safe).geometry
    rpc, _ = fit_rpc_to_model(geom, 0.0, 2900.0, window=(0, 5100, 25788, 600))
    write_rpc_txt(rpc, tmp_path / "grd_RPC.TXT")
    out = processing.run("sarstereo:attachrpc", {"RASTER": str(raster), "RPC_FILE": str(tmp_path / "grd_RPC.TXT"),
                                                 "OUTPUT_RASTER": str(tmp_path / "grd_rpc.vrt")})["OUTPUT_RASTER"]
    vrt = gdal.Open(str(out))
    assert vrt.GetGCPCount() == 0 and "210 GCPs" in vrt.GetMetadataItem(GCPS_DROPPED_KEY)
    assert DisplayMapping.for_raster(out).kind == "rpc"
    assert QgsRasterLayer(str(out), "vrt").crs().authid() == "EPSG:4326"
