"""sarstereo:simulatescene through processing.run, chained with sarstereo:sarrpc."""

import json
import sys
from pathlib import Path

import numpy as np
import processing
import pytest
import qgis_env
from osgeo import gdal


@pytest.fixture(scope="module")
def scene(sarstereo_registered, tmp_path_factory):
    out = tmp_path_factory.mktemp("sim")
    result = processing.run("sarstereo:simulatescene", {"PRESET": "small", "SEED": 7, "OUTPUT_FOLDER": str(out),
                                                        "BIAS_COL_PX": 2.5, "BIAS_ROW_PX": -1.5})
    return out, result


def test_outputs_and_figures(scene):
    out, result = scene
    for key in ("SAR_IMAGE", "SAR_METADATA", "SAR_IMAGE_RPC", "OPTICAL_IMAGE", "OPTICAL_TRUE", "TRUTH_DSM", "DEM",
                "REFERENCE_CLOUD", "TIE_POINTS", "TRUTH", "REPORT"):
        value = result[key]
        path = value.source() if hasattr(value, "source") else value
        assert str(path).startswith(str(out)), key
    assert 5.0 < result["INTERSECTION_ANGLE_DEG"] < 40.0  # deg, plausibility; measured 12.5
    # px/m, 1 m pixels: cos(incidence), the incidence of 35 deg holding at the scene centre; measured rel 2.9e-4
    # in both passes (the geometry's departure from the flat-earth relation)
    assert result["SAR_PARALLAX_PX_PER_M"] == pytest.approx(np.cos(np.radians(35.0)), rel=8e-4)
    assert 0.3 < result["JOINT_VISIBILITY"] < 1.0  # plausibility; measured 0.675
    assert result["N_TIE_POINTS"] >= 8
    truth = json.loads((out / "truth.json").read_text())
    assert truth["bias"] == {"col_px": 2.5, "row_px": -1.5,
                             "meaning": "delivered optical RPC projection minus true projection, pixels"}
    # and the delivered RPC really misses by that bias: GDAL's RPC transformer on optical.tif
    tps = truth["tie_points"]
    tif = gdal.Open(str(out / "optical.tif"))
    pix = np.array(gdal.Transformer(tif, None, ["METHOD=RPC"]).TransformPoints(
        1, [[p["lon"], p["lat"], p["h"]] for p in tps])[0])
    # px: the RPC fit's round-off-level residual, measured 4.3e-9, 1.1e-9 here, 3.3e-9, 4.9e-9 in the generic
    # pass; allowed 1e-6 px, physically negligible
    np.testing.assert_allclose(pix[:, 0] - [p["opt_col"] for p in tps], 2.5, rtol=0, atol=1e-6)
    np.testing.assert_allclose(pix[:, 1] - [p["opt_row"] for p in tps], -1.5, rtol=0, atol=1e-6)


def test_sar_rpc_of_the_simulated_scene(scene, tmp_path):
    out, _ = scene
    truth = json.loads((out / "truth.json").read_text())
    tps = truth["tie_points"]
    h = [p["h"] for p in tps]
    result = processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(out / "sar.json"), "SAR_RASTER": str(out / "sar.tif"),
        "HEIGHT_MIN": min(h) - 60.0, "HEIGHT_MAX": max(h) + 30.0,
        "OUTPUT_RPC": str(tmp_path / "sar_RPC.TXT"), "OUTPUT_RASTER": str(tmp_path / "sar_rpc.vrt")})
    # px: round-off level (measured 2.7e-9 here, 2.3e-9 in the generic pass); allowed 1e-6, physically negligible
    assert result["CHECK_MAX_PX"] < 1e-6
    ds = gdal.Open(str(tmp_path / "sar_rpc.vrt"))
    pix = np.array(gdal.Transformer(ds, None, ["METHOD=RPC"]).TransformPoints(
        1, [[p["lon"], p["lat"], p["h"]] for p in tps])[0])
    assert np.max(np.hypot(pix[:, 0] - [p["sar_col"] for p in tps],
                           pix[:, 1] - [p["sar_row"] for p in tps])) < 1e-6  # px; 1.5e-9 (generic 1.4e-9)


def test_needs_laspy_numba_opencv(sarstereo_provider, monkeypatch):
    from sar_optical_stereo.processing_provider.algorithms.simulate_scene import SimulateSceneAlgorithm

    monkeypatch.setitem(sys.modules, "laspy", None)
    ok, message = SimulateSceneAlgorithm().canExecute()
    assert not ok and "laspy" in message


@pytest.mark.slow
def test_simulatescene_from_qgis_process(qgis_profile, tmp_path):
    result = qgis_env.run_algorithm("sarstereo:simulatescene", {"PRESET": "small", "SAR_RADIOMETRY": "vhr",
                                                                 "OUTPUT_FOLDER": tmp_path / "s"}, qgis_profile)
    assert result["results"]["N_TIE_POINTS"] >= 8
    assert (tmp_path / "s" / "optical.tif").is_file()
    truth = json.loads((tmp_path / "s" / "truth.json").read_text())
    assert truth["sar"]["radiometry"] == "vhr" and truth["sar"]["point_scatterers"] > 50


def test_temporary_output_folder(sarstereo_provider, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a wrongly resolved TEMPORARY_OUTPUT would land here
    result = processing.run("sarstereo:simulatescene", {"PRESET": "small", "OUTPUT_FOLDER": "TEMPORARY_OUTPUT"})
    assert "TEMPORARY_OUTPUT" not in result["OUTPUT_FOLDER"]
    assert (Path(result["OUTPUT_FOLDER"]) / "truth.json").is_file()
    assert list(tmp_path.iterdir()) == []


def test_sar_image_with_its_rpc_and_the_layers_the_dialog_loads(sarstereo_registered, tmp_path,
                                                               results_loaded_without_a_layer_tree):
    """sar_rpc.vrt is an output; run as the dialog runs it (runAndLoadResults), the SAR image with its RPC, the
    optical image and the DEM come into the project; processing.run adds nothing."""
    from qgis.core import QgsProject

    project = QgsProject.instance()
    before = set(project.mapLayers())
    result = processing.run("sarstereo:simulatescene", {"PRESET": "small", "OUTPUT_FOLDER": str(tmp_path / "a")})
    assert set(project.mapLayers()) == before
    ds = gdal.Open(result["SAR_IMAGE_RPC"])
    assert Path(result["SAR_IMAGE_RPC"]) == tmp_path / "a" / "sar_rpc.vrt" and ds.GetMetadata("RPC")
    ds = None
    processing.runAndLoadResults("sarstereo:simulatescene", {"PRESET": "small", "OUTPUT_FOLDER": str(tmp_path / "b")})
    added = [project.mapLayer(i) for i in set(project.mapLayers()) - before]
    try:
        assert sorted((layer.name(), Path(layer.source()).name) for layer in added) == [
            ("dem", "dem.tif"), ("optical", "optical.tif"), ("sar_rpc", "sar_rpc.vrt")]
        assert all(layer.isValid() and Path(layer.source()).parent == tmp_path / "b" for layer in added)
    finally:
        project.removeMapLayers([layer.id() for layer in added])
