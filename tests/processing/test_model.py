"""The shipped graphical model sarstereo:sar_optical_stereo: loaded, valid, reproducible, run end to end."""

from __future__ import annotations

import csv
import json

import laspy
import numpy as np
import processing
import pytest
from qgis.core import QgsApplication, QgsProcessingModelAlgorithm

MODEL_ID = "sarstereo:sar_optical_stereo"
OUTPUTS = {"sarrpc:sar_rpc": "sar_RPC.TXT", "sarrpc:sar_with_rpc": "sar_rpc.vrt", "sarrpc:rpc_report": "sar_rpc.html",
           "tiepoints:tie_points": "tie_points.csv", "tiepoints:tie_point_report": "tie_points.html",
           "blockadjustment:corrected_optical": "optical_adjusted.vrt",
           "blockadjustment:corrected_rpc": "optical_adjusted_RPC.TXT",
           "blockadjustment:adjustment_report": "block_adjustment.html",
           "sgm:point_cloud": "point_cloud.las", "sgm:dsm": "dsm.tif", "sgm:height_map": "height_map.tif",
           "accuracy:accuracy_report": "accuracy.html", "accuracy:accuracy_table": "accuracy.csv",
           "demfilter:filtered_cloud": "point_cloud_filtered.las"}


def _inputs(scene, **extra):
    return {"SAR_METADATA": str(scene / "sar.json"), "SAR_RASTER": str(scene / "sar.tif"),
            "OPTICAL_RASTER": str(scene / "optical.tif"), "TIE_POINTS": str(scene / "tiepoints.csv"),
            "HEIGHT_MIN": 530, "HEIGHT_MAX": 640, **extra}


def _height_range(scene):
    from osgeo import gdal

    ds = gdal.Open(str(scene / "truth_dsm.tif"))
    lo, hi = ds.GetRasterBand(1).ComputeRasterMinMax(False)
    return round(lo) - 4, round(hi) + 4


def _check_outputs(folder, results):
    for key, name in OUTPUTS.items():
        assert (folder / name).is_file(), key
        assert str(results[key]) == str(folder / name)
    n_points = laspy.read(str(folder / "point_cloud.las")).header.point_count
    with open(folder / "accuracy.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows)
    n_filtered = laspy.read(str(folder / "point_cloud_filtered.las")).header.point_count
    assert 0 < n_filtered <= n_points
    return n_points, rows


def test_the_model_is_shipped_loaded_and_valid(sarstereo_provider):
    alg = QgsApplication.processingRegistry().algorithmById(MODEL_ID)
    assert isinstance(alg, QgsProcessingModelAlgorithm)
    assert alg.provider().id() == "sarstereo"
    # the provider loads its models before the registry knows the provider, so the registered instance's
    # children are attached when an instance is made: as for a run, or the Graphical Modeler opening the file
    alg = alg.create()
    ok, issues = alg.validate()  # what the Graphical Modeler's "Validate model" reports
    assert ok and issues == [], issues
    for child_id in alg.childAlgorithms():
        ok, issues = alg.validateChildAlgorithm(child_id)
        assert ok and issues == [], child_id
    names = {p.name() for p in alg.parameterDefinitions()}
    assert {"SAR_METADATA", "SAR_RASTER", "OPTICAL_RASTER", "TIE_POINTS", "HEIGHT_MIN", "HEIGHT_MAX", "DEM",
            "DEM_DATUM", "REFERENCE_CLOUD", "WINDOW", "COST", "LEVELS", "P1", "P2"} <= names
    assert set(OUTPUTS) <= names
    defaults = {p.name(): p.defaultValue() for p in alg.parameterDefinitions()}
    assert (defaults["COST"], defaults["LEVELS"], defaults["P1"], defaults["P2"]) == ("auto", 3, 30, 192)


def test_the_dialog_shows_a_readable_name_the_images_first_and_the_heights_in_order(sarstereo_provider):
    alg = QgsApplication.processingRegistry().algorithmById(MODEL_ID)
    made = alg.create()
    for model in (alg, made):
        assert model.id() == MODEL_ID
        assert model.displayName() == "SAR-optical stereo: point cloud from a SAR and an optical image"
    names = [p.name() for p in made.parameterDefinitions() if not p.isDestination()]
    assert names[:4] == ["SAR_RASTER", "SAR_METADATA", "OPTICAL_RASTER", "TIE_POINTS"]
    assert names.index("HEIGHT_MIN") == names.index("HEIGHT_MAX") - 1 < names.index("DEM")
    assert set(names) == {"SAR_RASTER", "SAR_METADATA", "OPTICAL_RASTER", "TIE_POINTS", "HEIGHT_MIN", "HEIGHT_MAX",
                          "DEM", "DEM_DATUM", "REFERENCE_CLOUD", "REFERENCE_VERTICAL_DATUM", "WINDOW",
                          "OUTPUT_VERTICAL_DATUM", "COST", "LEVELS", "P1", "P2", "DEM_THRESHOLD"}


def _canonical_model(path, tmp_path) -> str:
    """The model file canonicalised (Qt writes an element's attributes in a different order in each
    process), without ``internal_version``: on QGIS 3.22 the file itself, on 3.40 and later the file as that
    QGIS reads and writes it back.  QGIS 3.40 writes more elements (outputGroup, outputOrder, ...) and
    ``internal_version`` = Version2, which makes it name an output's parameter "report" instead of
    "child:report".  A file without it -- what QGIS 3.22 writes -- keeps the "child:output" names on 3.40 too
    (measured), so the shipped model is written on 3.22 and its parameter names are the same on every QGIS."""
    import re
    from xml.etree.ElementTree import canonicalize

    from qgis.core import Qgis, QgsProcessingModelAlgorithm

    if Qgis.QGIS_VERSION_INT >= 34000:  # written back by this QGIS (it also refreshes outputs from children)
        model = QgsProcessingModelAlgorithm()
        assert model.fromFile(str(path)), path
        again = tmp_path / f"again-{path.name}"
        assert model.toFile(str(again))
        path = again
    text = canonicalize(from_file=str(path))
    return re.sub(r'\s*<Option name="internal_version" type="QString" value="Version\d+"></Option>', "", text)


def test_the_shipped_file_is_what_the_generator_writes(sarstereo_provider, repo, tmp_path):
    import make_model

    fresh = tmp_path / "fresh.model3"
    assert make_model.build_model().toFile(str(fresh))
    make_model.keep_output_names(fresh)  # as tools/make_model.py writes the file (a no-op on QGIS 3.22)
    shipped = repo / "processing_provider/models/sar_optical_stereo.model3"
    assert "internal_version" not in shipped.read_text(encoding="utf-8")  # the names every QGIS keeps
    assert _canonical_model(fresh, tmp_path) == _canonical_model(shipped, tmp_path), \
        "run python tools/make_model.py on QGIS 3.22"


@pytest.mark.slow
def test_the_optional_steps_are_skipped_without_their_inputs(sarstereo_provider, small_scene_folder, tmp_path):
    """No reference cloud, no DEM: the accuracy and filter children do not run, and the model succeeds."""
    lo, hi = _height_range(small_scene_folder)
    results = processing.run(MODEL_ID, {**_inputs(small_scene_folder, HEIGHT_MIN=lo, HEIGHT_MAX=hi),
                                        "WINDOW": "40,40,60,60",
                                        **{key: str(tmp_path / name) for key, name in OUTPUTS.items()}})
    assert (tmp_path / "point_cloud.las").is_file()
    assert laspy.read(str(tmp_path / "point_cloud.las")).header.point_count > 3_000  # measured 7,936 (838 on SAR px)
    assert not (tmp_path / "accuracy.csv").exists() and not (tmp_path / "point_cloud_filtered.las").exists()
    assert "accuracy:accuracy_table" not in results or not results["accuracy:accuracy_table"]


@pytest.mark.slow
def test_the_model_through_processing_run(sarstereo_provider, default_scene_folder, errors_against_truth, tmp_path):
    """The whole default scene with the model's defaults (mutual information, LEVELS=3, P1=30, P2=192): the
    bias the block adjustment finds, and the cloud against the simulator's truth DSM."""
    scene = default_scene_folder
    lo, hi = _height_range(scene)
    params = _inputs(scene, HEIGHT_MIN=lo, HEIGHT_MAX=hi, DEM=str(scene / "dem.tif"),
                     REFERENCE_CLOUD=str(scene / "reference.las"))
    params.update({key: str(tmp_path / name) for key, name in OUTPUTS.items()})
    results = processing.run(MODEL_ID, params)
    n_points, rows = _check_outputs(tmp_path, results)
    assert n_points > 100_000
    truth = json.loads((scene / "truth.json").read_text())["bias"]
    ba = results["CHILD_RESULTS"]["blockadjustment"]
    # px: the bias from noisy tie points (0.3 px), measured off by -0.046, -0.057 (test_block_adjustment.py's)
    assert ba["BIAS_COL_PX"] == pytest.approx(truth["col_px"], abs=0.15)
    assert ba["BIAS_ROW_PX"] == pytest.approx(truth["row_px"], abs=0.15)
    # the cloud (mutual information, the model's default) against the truth: goals near the measured figures
    err = errors_against_truth(tmp_path / "point_cloud.las", scene / "truth_dsm.tif")
    # (measured on the optical image's pixels, MATCH_GRID auto: 703,175 points, median 0.97 m, q25 0.39 m, 51.0 %
    # within 1 m, valid 0.301; on the SAR's pixels 283,035 points, 1.08 m, 0.42 m, 47.8 %, 0.203)
    assert n_points > 400_000
    assert np.median(err) < 1.1  # m (measured 0.97)
    assert np.percentile(err, 25) < 0.45  # m (measured 0.39)
    assert np.mean(err <= 1.0) > 0.47  # (measured 0.510)
    assert results["CHILD_RESULTS"]["sgm"]["VALID_FRACTION"] > 0.2  # of the optical pixels (measured 0.301)


@pytest.mark.slow
def test_the_model_through_qgis_process(qgis_profile, default_scene_folder, tmp_path):
    """As a user types it, on a window of the scene over its LiDAR area (SAR columns ~300..550, rows ~670..1020;
    the full scene runs in processing.run above)."""
    import qgis_env

    scene = default_scene_folder
    lo, hi = _height_range(scene)
    args = [f"{k}={v}" for k, v in _inputs(scene, HEIGHT_MIN=lo, HEIGHT_MAX=hi, DEM=scene / "dem.tif",
                                            REFERENCE_CLOUD=scene / "reference.las", COST="mi",
                                            WINDOW="330,700,200,200").items()]  # over the LiDAR area
    args += [f"{key}={tmp_path / name}" for key, name in OUTPUTS.items()]
    proc = qgis_env.qgis_process(["--json", "run", MODEL_ID, "--", *args], qgis_profile)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    results = json.loads(proc.stdout[proc.stdout.find("{"):])["results"]
    n_points, rows = _check_outputs(tmp_path, results)
    assert n_points > 25_000  # measured 66,846 on the optical pixels (10,270 on the SAR grid; README)


@pytest.mark.slow
def test_the_model_over_two_scenes(sarstereo_provider, small_scene_folder, tmp_path):
    """A batch of the model over two scenes (the session's small scene, seed 42, and one simulated with seed 7),
    row after row as QGIS's batch dialog runs a model: both complete, each with its own outputs and bias."""
    second = tmp_path / "seed7"
    processing.run("sarstereo:simulatescene", {"PRESET": "small", "SEED": 7, "OUTPUT_FOLDER": str(second)})
    found = []
    for k, scene in enumerate((small_scene_folder, second)):
        out = tmp_path / f"row{k}"
        out.mkdir()
        lo, hi = _height_range(scene)
        results = processing.run(MODEL_ID, {**_inputs(scene, HEIGHT_MIN=lo, HEIGHT_MAX=hi, DEM=str(scene / "dem.tif"),
                                                      REFERENCE_CLOUD=str(scene / "reference.las")),
                                            **{key: str(out / name) for key, name in OUTPUTS.items()}})
        n_points, _ = _check_outputs(out, results)
        truth = json.loads((scene / "truth.json").read_text())["bias"]
        ba = results["CHILD_RESULTS"]["blockadjustment"]
        # px: the bias from noisy tie points, measured off by -0.084, -0.017 (seed 42) and 0.007, 0.001 (seed 7)
        assert ba["BIAS_COL_PX"] == pytest.approx(truth["col_px"], abs=0.2)
        assert ba["BIAS_ROW_PX"] == pytest.approx(truth["row_px"], abs=0.2)
        found.append((n_points, truth["col_px"]))
    assert found[0] != found[1]  # two different scenes, not one twice


@pytest.mark.slow
def test_the_model_without_tie_points_finds_them(sarstereo_provider, default_scene_folder, tmp_path):
    """No TIE_POINTS: sarstereo:tiepoints finds them (structure method, DEM heights) and the chain completes.  The
    bias across the epipolar curves comes out as with the scene's measured tie points; the part along them rests
    on the DEM's heights (README: this SRTM-like DEM sits above the ground the windows match)."""
    scene = default_scene_folder
    lo, hi = _height_range(scene)
    params = _inputs(scene, HEIGHT_MIN=lo, HEIGHT_MAX=hi, DEM=str(scene / "dem.tif"), WINDOW="330,700,200,200",
                     REFERENCE_CLOUD=str(scene / "reference.las"))
    params.pop("TIE_POINTS")
    params.update({key: str(tmp_path / name) for key, name in OUTPUTS.items()})
    results = processing.run(MODEL_ID, params)
    _check_outputs(tmp_path, results)
    with open(tmp_path / "tie_points.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) >= 20 and {r["method"] for r in rows} == {"structure"}
    children = results["CHILD_RESULTS"]
    assert children["tiepoints"]["N_POINTS"] == len(rows)
    # the truth's across part, from the scene's own measured tie points (0.3 px noise; the adjustment with them is
    # within 0.1 px of the injected bias, test_block_adjustment.py)
    given = processing.run("sarstereo:blockadjustment", {
        "REFERENCE_RASTER": str(tmp_path / "sar_rpc.vrt"), "TARGET_RASTER": str(scene / "optical.tif"),
        "TIE_POINTS": str(scene / "tiepoints.csv"), "MODEL": "shift"})
    # px: measured +2.135 automatic (129 points) against +2.056 given; the issue's goal 0.3 px
    assert children["blockadjustment"]["BIAS_ACROSS_PX"] == pytest.approx(given["BIAS_ACROSS_PX"], abs=0.3)


@pytest.mark.slow
def test_the_model_on_the_simulators_sicd_equals_the_model_on_its_json(sarstereo_provider, small_scene_folder,
                                                                       errors_against_truth, tmp_path):
    """The simulator's SAR image as a SICD (sar_sicd.xml + sar_sicd.tif: RGZERO, rows are range) through the
    whole model gives what the generic JSON gives: the SICD RPC meets the truth points to 0.01 px, and the bias
    and the cloud agree (measured on the small scene, seed 42: truth points 1.1e-9 px (JSON) and 9.9e-7 px (SICD:
    its ARP polynomial), bias 8e-9 px apart, the same 22,766 points with the same median error 0.889 m: the
    matching runs on the optical image's pixels, so the transposed SAR image changes nothing but round-off)."""
    from osgeo import gdal

    from sar_optical_stereo.core.rpc.model import Rpc

    scene = small_scene_folder
    lo, hi = _height_range(scene)
    truth = json.loads((scene / "truth.json").read_text())
    runs = {}
    for kind, meta, raster, tie in (("json", "sar.json", "sar.tif", scene / "tiepoints.csv"),
                                    ("sicd", "sar_sicd.xml", "sar_sicd.tif", scene / "tiepoints_sicd.csv")):
        out = tmp_path / kind
        out.mkdir()
        results = processing.run(MODEL_ID, {**_inputs(scene, HEIGHT_MIN=lo, HEIGHT_MAX=hi, DEM=str(scene / "dem.tif"),
                                                      REFERENCE_CLOUD=str(scene / "reference.las"),
                                                      SAR_METADATA=str(scene / meta), SAR_RASTER=str(scene / raster),
                                                      TIE_POINTS=str(tie)),
                                            **{key: str(out / name) for key, name in OUTPUTS.items()}})
        _check_outputs(out, results)
        rpc = Rpc.from_gdal_metadata(gdal.Open(str(out / "sar_rpc.vrt")).GetMetadata("RPC"))
        pts = truth["tie_points"]
        c, r = rpc.project(np.array([p["lon"] for p in pts]), np.array([p["lat"] for p in pts]),
                           np.array([p["h"] for p in pts]))
        sar_c, sar_r = np.array([p["sar_col"] for p in pts]), np.array([p["sar_row"] for p in pts])
        if kind == "sicd":
            sar_c, sar_r = sar_r, sar_c
        runs[kind] = {"truth_px": float(np.max(np.hypot(c - sar_c, r - sar_r))),
                      "ba": results["CHILD_RESULTS"]["blockadjustment"],
                      "err": errors_against_truth(out / "point_cloud.las", scene / "truth_dsm.tif")}
    for kind in runs:
        assert runs[kind]["truth_px"] <= 0.01, kind  # the issue's goal
    a, b = runs["json"], runs["sicd"]
    # the same tie points measure the same bias (px; the SICD's RPC differs from the JSON's by 1e-6 px)
    assert b["ba"]["BIAS_COL_PX"] == pytest.approx(a["ba"]["BIAS_COL_PX"], abs=1e-4)
    assert b["ba"]["BIAS_ROW_PX"] == pytest.approx(a["ba"]["BIAS_ROW_PX"], abs=1e-4)
    # the cloud: a height whose matching cost ties could fall either way with a 1e-6 px different RPC; 1 % of
    # the points and 0.02 m of the median leave room for such ties (measured: none)
    assert b["err"].size == pytest.approx(a["err"].size, rel=0.01)
    assert np.median(b["err"]) == pytest.approx(np.median(a["err"]), abs=0.02)  # m
