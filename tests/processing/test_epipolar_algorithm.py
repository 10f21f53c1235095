"""sarstereo:epipolarcurves: agreement with GDAL on the real Pleiades pair, display coordinates, truth, errors."""

import csv
import json

import numpy as np
import processing
import pytest
from osgeo import gdal
from qgis.core import QgsFeature, QgsGeometry, QgsPointXY, QgsProcessingException, QgsVectorLayer

from sar_optical_stereo.core.io.display import DisplayMapping
from sar_optical_stereo.core.rpc.io import read_raster_rpc

EXACT = ["METHOD=RPC", "RPC_PIXEL_ERROR_THRESHOLD=1e-9"]  # GDAL's inverse to 1e-9 px (its default stops at 0.1 px)


@pytest.fixture(scope="module")
def pair(shared_data):
    folder = shared_data / "s2p_pleiades_pair"
    return folder / "img_01.tif", folder / "img_02.tif"


def _csv(path, rows, header=("id", "col", "row")):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return str(path)


def _features(layer):
    return list(layer.getFeatures()) if isinstance(layer, QgsVectorLayer) else list(
        QgsVectorLayer(layer, "x", "ogr").getFeatures())


def test_vertices_agree_with_a_chain_of_gdal_transformers(sarstereo_provider, pair, tmp_path):
    src, tgt = pair
    pts = [(1, 210.5, 300.25), (2, 640.0, 505.5), (3, 880.75, 820.5)]
    result = processing.run("sarstereo:epipolarcurves", {
        "SOURCE_RASTER": str(src), "TARGET_RASTER": str(tgt), "POINTS": _csv(tmp_path / "p.csv", pts),
        "HEIGHT_MIN": 2200, "HEIGHT_MAX": 2450, "HEIGHT_STEP": 25, "OUTPUT": "memory:", "OUTPUT_POINTS": "memory:"})
    assert result["N_CURVES"] == 3 and result["N_SKIPPED"] == 0
    t_src = gdal.Transformer(gdal.Open(str(src)), None, EXACT)
    t_tgt = gdal.Transformer(gdal.Open(str(tgt)), None, EXACT)
    vertices = _features(result["OUTPUT_POINTS"])
    assert len(vertices) == 3 * 11
    worst = 0.0
    for f in vertices:
        _, (lon, lat, _) = t_src.TransformPoint(0, f["src_col"], f["src_row"], f["h"])
        _, (col, row, _) = t_tgt.TransformPoint(1, lon, lat, f["h"])
        worst = max(worst, abs(col - f["col"]), abs(row - f["row"]))
    # px (issue: <= 1e-3 px): the same RPCs by two routes, ours and GDAL's inverse iterated to 1e-9 px; measured
    # 1.5e-9 in both passes; allowed 1e-6 px, physically negligible
    assert worst <= 1e-6
    lines = _features(result["OUTPUT"])
    assert [f["src_id"] for f in lines] == ["1", "2", "3"]
    assert all(f["lin_max_px"] >= f["quad_max_px"] >= 0 and f["length_px"] > 10 for f in lines)
    # the line is in the target's display coordinates: EPSG:4326 at HEIGHT_OFF, as QGIS shows the raster
    mapping = DisplayMapping.for_raster(tgt)
    assert mapping.kind == "rpc"
    first = [v for v in vertices if v["src_id"] == "1"][0]
    x, y = mapping.to_display(first["col"], first["row"])
    line0 = lines[0].geometry().asPolyline()[0]
    # the same mapping of the same vertex, stored as doubles in the GeoPackage: equal but for the order of a few
    # operations (ulp of 50 deg: 7e-15 deg); 1e-10 deg (1 cm) is a bound no processor reaches and negligible
    assert abs(line0.x() - x) < 1e-10 and abs(line0.y() - y) < 1e-10  # degrees


def test_points_from_geometries_in_display_coordinates(sarstereo_provider, pair):
    src, tgt = pair
    rpc = read_raster_rpc(src)
    layer = QgsVectorLayer("Point?crs=EPSG:4326&field=id:integer", "pts", "memory")
    expected = [(400.5, 220.5), (700.25, 610.75)]
    feats = []
    for i, (c, r) in enumerate(expected):
        lon, lat = rpc.localise(c, r, rpc.height_off)  # where QGIS shows that pixel (RPC-warped, HEIGHT_OFF)
        f = QgsFeature(layer.fields())
        f.setAttributes([i + 1])
        f.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(float(lon), float(lat))))
        feats.append(f)
    layer.dataProvider().addFeatures(feats)
    result = processing.run("sarstereo:epipolarcurves", {
        "SOURCE_RASTER": str(src), "TARGET_RASTER": str(tgt), "POINTS": layer, "HEIGHT_MIN": 2250,
        "HEIGHT_MAX": 2350, "HEIGHT_STEP": 50, "OUTPUT": "memory:"})
    got = [(f["src_col"], f["src_row"]) for f in _features(result["OUTPUT"])]
    np.testing.assert_allclose(got, expected, atol=1e-6)  # px


def test_errors_and_skipped_points(sarstereo_provider, pair, tmp_path):
    src, tgt = pair
    points = _csv(tmp_path / "p.csv", [(1, 100.5, 100.5), (2, -50.0, 10.0)])
    result = processing.run("sarstereo:epipolarcurves", {
        "SOURCE_RASTER": str(src), "TARGET_RASTER": str(tgt), "POINTS": points, "HEIGHT_MIN": 2200,
        "HEIGHT_MAX": 2400, "HEIGHT_STEP": 50, "OUTPUT": "memory:"})
    assert result["N_CURVES"] == 1 and result["N_SKIPPED"] == 1
    with pytest.raises(QgsProcessingException, match="outside the validity of the source image's model"):
        processing.run("sarstereo:epipolarcurves", {
            "SOURCE_RASTER": str(src), "TARGET_RASTER": str(tgt), "POINTS": points, "HEIGHT_MIN": 0,
            "HEIGHT_MAX": 9000, "HEIGHT_STEP": 50, "OUTPUT": "memory:"})
    plain = tmp_path / "plain.tif"
    gdal.GetDriverByName("GTiff").Create(str(plain), 10, 10, 1).FlushCache()
    with pytest.raises(QgsProcessingException, match="(?i)no RPC"):
        processing.run("sarstereo:epipolarcurves", {
            "SOURCE_RASTER": str(plain), "TARGET_RASTER": str(tgt), "POINTS": points, "HEIGHT_STEP": 50,
            "OUTPUT": "memory:"})


@pytest.fixture(scope="module")
def scene(sarstereo_registered, tmp_path_factory):
    out = tmp_path_factory.mktemp("epi-scene")
    processing.run("sarstereo:simulatescene", {"PRESET": "small", "OUTPUT_FOLDER": str(out)})
    truth = json.loads((out / "truth.json").read_text())
    h = [p["h"] for p in truth["tie_points"]]
    processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(out / "sar.json"), "SAR_RASTER": str(out / "sar.tif"), "HEIGHT_MIN": min(h) - 60,
        "HEIGHT_MAX": max(h) + 40, "OUTPUT_RPC": str(out / "sar_RPC.TXT"), "OUTPUT_RASTER": str(out / "sar_rpc.vrt")})
    return out, truth


@pytest.mark.parametrize("target, offset", [("optical_true.vrt", False), ("optical.tif", True)])
def test_curve_passes_through_the_truth_conjugate(scene, tmp_path, target, offset):
    out, truth = scene
    worst = 0.0
    for p in truth["tie_points"][:6]:
        result = processing.run("sarstereo:epipolarcurves", {
            "SOURCE_RASTER": str(out / "sar_rpc.vrt"), "TARGET_RASTER": str(out / target),
            "POINTS": _csv(tmp_path / f"t{p['id']}.csv", [(p["id"], p["sar_col"], p["sar_row"])]),
            "HEIGHT_MIN": p["h"] - 20.0, "HEIGHT_MAX": p["h"] + 20.0, "HEIGHT_STEP": 20.0,
            "OUTPUT": "memory:", "OUTPUT_POINTS": "memory:"})
        v = [f for f in _features(result["OUTPUT_POINTS"]) if abs(f["h"] - p["h"]) < 1e-6][0]
        dcol, drow = v["col"] - p["opt_col"], v["row"] - p["opt_row"]
        if offset:  # the delivered RPC misses by the injected bias, which block adjustment removes
            dcol -= truth["bias"]["col_px"]
            drow -= truth["bias"]["row_px"]
        worst = max(worst, float(np.hypot(dcol, drow)))
    # px (issue: <= 0.01 px with the unbiased RPC): the two RPC fits' round-off-level residuals, measured 4.2e-9
    # here, 6.6e-9 in the generic pass; allowed 1e-6 px, physically negligible
    assert worst <= 1e-6


def test_pixel_space_display_copies_work_as_inputs(sarstereo_provider, pair, tmp_path):
    from sar_optical_stereo.core.io.display import sensor_raster, write_pixel_space_vrt

    src, tgt = pair
    src_copy = write_pixel_space_vrt(src, tmp_path / "src_px.vrt")
    tgt_copy = write_pixel_space_vrt(tgt, tmp_path / "tgt_px.vrt")
    assert sensor_raster(src_copy) == str(src.resolve()) and sensor_raster(src) == str(src)
    points = _csv(tmp_path / "p.csv", [(1, 300.5, 400.5)])
    common = {"POINTS": points, "HEIGHT_MIN": 2250, "HEIGHT_MAX": 2350, "HEIGHT_STEP": 50, "OUTPUT": "memory:",
              "OUTPUT_POINTS": "memory:"}
    raw = processing.run("sarstereo:epipolarcurves", {"SOURCE_RASTER": str(src), "TARGET_RASTER": str(tgt), **common})
    copy = processing.run("sarstereo:epipolarcurves", {"SOURCE_RASTER": str(src_copy),
                                                       "TARGET_RASTER": str(tgt_copy), **common})
    a = [(f["col"], f["row"]) for f in _features(raw["OUTPUT_POINTS"])]
    b = [(f["col"], f["row"]) for f in _features(copy["OUTPUT_POINTS"])]
    # the same computation on byte-identical RPCs: equal on any processor (measured 0); 1e-12 px (10 ulp of
    # 1000 px) only allows the rounding of the points' text form in the GeoPackage
    np.testing.assert_allclose(a, b, atol=1e-12)  # px: the copies use the originals' RPCs
    line = _features(copy["OUTPUT"])[0].geometry().asPolyline()
    np.testing.assert_allclose([(p.x(), -p.y()) for p in line], b, atol=1e-9)  # pixel space: x = col, y = -row


def test_heights_below_an_rpcs_floor_are_refused(sarstereo_provider, scene, tmp_path):
    """Before: HEIGHT_MIN below the optical RPC's floor (485 m under 492 m) was accepted silently (10 % of
    HEIGHT_SCALE were tolerated). Now heights outside HEIGHT_OFF ± HEIGHT_SCALE are refused, as documented."""
    out, truth = scene
    rpc = read_raster_rpc(out / "optical.tif")
    lo, hi = rpc.height_range
    sar_lo, sar_hi = read_raster_rpc(out / "sar_rpc.vrt").height_range
    assert sar_lo < lo - 0.5 and hi > sar_hi  # so the optical (target) floor is the one crossed
    p = truth["tie_points"][0]
    with pytest.raises(QgsProcessingException, match=f"validity of the target image's model, {lo:g}..{hi:g} m"):
        processing.run("sarstereo:epipolarcurves", {
            "SOURCE_RASTER": str(out / "sar_rpc.vrt"), "TARGET_RASTER": str(out / "optical.tif"),
            "POINTS": _csv(tmp_path / "p.csv", [(1, p["sar_col"], p["sar_row"])]), "HEIGHT_MIN": lo - 0.5,
            "HEIGHT_MAX": sar_hi, "HEIGHT_STEP": 10.0, "OUTPUT": "memory:"})


def test_the_simulators_tie_point_file_works_as_it_is(sarstereo_provider, scene, tmp_path):
    """Before: 'Point 1 has neither col/row fields...'. Now ref_col/ref_row are found, or named by COL_FIELD."""
    out, truth = scene
    common = {"SOURCE_RASTER": str(out / "sar_rpc.vrt"), "TARGET_RASTER": str(out / "optical_true.vrt"),
              "POINTS": str(out / "tiepoints.csv"), "HEIGHT_STEP": 5.0, "OUTPUT": "memory:",
              "OUTPUT_POINTS": "memory:"}
    result = processing.run("sarstereo:epipolarcurves", common)
    assert result["N_CURVES"] == len(truth["tie_points"]) and result["N_SKIPPED"] == 0
    named = processing.run("sarstereo:epipolarcurves", {**common, "COL_FIELD": "ref_col", "ROW_FIELD": "ref_row"})
    a = [(f["col"], f["row"]) for f in _features(result["OUTPUT_POINTS"])]
    b = [(f["col"], f["row"]) for f in _features(named["OUTPUT_POINTS"])]
    assert a == b
    with pytest.raises(QgsProcessingException, match="the points have the fields id, ref_col, ref_row, tgt_col"):
        processing.run("sarstereo:epipolarcurves", {**common, "COL_FIELD": "tgt_col"})
    table = tmp_path / "other.csv"
    table.write_text("id,x_px,y_px\n1,10,20\n")
    with pytest.raises(QgsProcessingException, match="no pixel fields .*they have id, x_px, y_px"):
        processing.run("sarstereo:epipolarcurves", {**common, "POINTS": str(table)})


def test_images_that_do_not_overlap_are_a_clear_error(sarstereo_provider, pair, tmp_path):
    """Before: curves 10,000 km away came back with N_SKIPPED 0. Now: the images do not overlap."""
    from sar_optical_stereo.core.rpc.io import write_rpc_vrt

    src, tgt = pair
    far = read_raster_rpc(tgt)
    far = far.copy(lon_off=far.lon_off + 90.0)
    moved = write_rpc_vrt(tgt, far, tmp_path / "far.vrt")
    with pytest.raises(QgsProcessingException, match="the images do not overlap"):
        processing.run("sarstereo:epipolarcurves", {
            "SOURCE_RASTER": str(src), "TARGET_RASTER": str(moved),
            "POINTS": _csv(tmp_path / "p.csv", [(1, 300.5, 400.5), (2, 600.5, 200.5)]), "HEIGHT_MIN": 2250,
            "HEIGHT_MAX": 2350, "HEIGHT_STEP": 50, "OUTPUT": str(tmp_path / "curves.gpkg")})
    assert not (tmp_path / "curves.gpkg").exists()


def test_points_offer_point_layers_and_tables_not_lines(qgis_processing):
    from qgis.core import QgsApplication, QgsProject
    from qgis.gui import QgsProcessingMapLayerComboBox
    from qgis.PyQt.QtWidgets import QComboBox

    alg = QgsApplication.processingRegistry().algorithmById("sarstereo:epipolarcurves")
    param = alg.parameterDefinition("POINTS")
    layers = {}
    for geom, name in (("Point", "pts"), ("LineString", "saved curves"), ("None", "table")):
        layers[name] = QgsVectorLayer(f"{geom}?field=col:double&field=row:double", name, "memory")
        QgsProject.instance().addMapLayer(layers[name])
    try:
        combo = QgsProcessingMapLayerComboBox(param)
        shown = [c.itemText(i) for c in combo.findChildren(QComboBox) for i in range(c.count())]
        assert any(t.startswith("pts") for t in shown) and not any(t.startswith("saved curves") for t in shown)
        # a table is accepted wherever a value is typed or passed (qgis_process, batch, models, the file button)
        assert param.checkValueIsAcceptable(layers["table"]) and param.checkValueIsAcceptable("/data/tiepoints.csv")
    finally:
        for layer in layers.values():
            QgsProject.instance().removeMapLayer(layer.id())
