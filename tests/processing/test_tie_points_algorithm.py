"""sarstereo:tiepoints: through qgis_process on the real Pleiades pair (features), through processing.run on the
default sample scene (given tables, given reference points), and its refusals.

Truth: the Pleiades pair's across-curve offset measured with GDAL's RPC transformer (the issue: -0.72 px), the
simulator's injected bias and tie points.
"""

from __future__ import annotations

import csv
import json

import numpy as np
import processing
import pytest
from qgis.core import QgsProcessingException


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_pleiades_pair_through_qgis_process_then_blockadjustment(qgis_profile, shared_data, tmp_path):
    """As a user types it: the table tiepoints writes is the one blockadjustment reads, and the bias it finds across
    the curves is the pair's -0.72 px."""
    import qgis_env

    folder = shared_data / "s2p_pleiades_pair"
    out = tmp_path / "tie_points.csv"
    proc = qgis_env.qgis_process(["--json", "run", "sarstereo:tiepoints", "--",
                                  f"REFERENCE_RASTER={folder / 'img_01.tif'}",
                                  f"TARGET_RASTER={folder / 'img_02.tif'}", "HEIGHT_MIN=2200", "HEIGHT_MAX=2450",
                                  "METHOD=auto", "MAX_POINTS=100", f"OUTPUT={out}",
                                  f"OUTPUT_REPORT={tmp_path / 'tie_points.html'}"], qgis_profile)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    results = json.loads(proc.stdout[proc.stdout.find("{"):])["results"]
    assert results["N_POINTS"] == 100
    assert results["ACROSS_MEDIAN_PX"] == pytest.approx(-0.72, abs=0.1)  # px; measured -0.71
    rows = _rows(out)
    assert len(rows) == 100 and {r["method"] for r in rows} == {"features"}
    assert list(rows[0])[:9] == ["id", "ref_col", "ref_row", "tgt_col", "tgt_row", "h", "score", "distinctness",
                                 "method"]
    html = (tmp_path / "tie_points.html").read_text(encoding="utf-8")
    assert "data:image/png;base64" in html and "features (two optical images)" in html
    ba = processing.run("sarstereo:blockadjustment", {
        "REFERENCE_RASTER": str(folder / "img_01.tif"), "TARGET_RASTER": str(folder / "img_02.tif"),
        "TIE_POINTS": str(out), "MODEL": "shift", "OUTPUT_RPC": str(tmp_path / "img_02_RPC.TXT"),
        "OUTPUT_RASTER": str(tmp_path / "img_02.vrt"), "OUTPUT_REPORT": str(tmp_path / "ba.html")})
    # the points' own heights (where they meet the curves): the along part is zero by construction; the across
    # part is the pair's offset with the bias's sign (the RPC's projection minus the image: +0.72 px for matches
    # -0.72 px across; measured +0.64, a mean of 100 points, robust sigma 0.32 px, where the median is 0.71)
    assert ba["BIAS_ACROSS_PX"] == pytest.approx(0.72, abs=0.12)
    assert abs(ba["BIAS_ALONG_PX"]) < 0.05


@pytest.fixture(scope="module")
def scene(default_scene_folder):
    return default_scene_folder, json.loads((default_scene_folder / "truth.json").read_text())


def test_given_tie_points_pass_through_unchanged(sarstereo_provider, scene, tmp_path):
    folder, _ = scene
    res = processing.run("sarstereo:tiepoints", {
        "REFERENCE_RASTER": str(folder / "sar_rpc.vrt"), "TARGET_RASTER": str(folder / "optical.tif"),
        "DEM": str(folder / "dem.tif"), "TIE_POINTS": str(folder / "tiepoints.csv"),
        "OUTPUT": str(tmp_path / "tp.csv"), "OUTPUT_REPORT": str(tmp_path / "tp.html")})
    given, out = _rows(folder / "tiepoints.csv"), _rows(tmp_path / "tp.csv")
    assert res["N_POINTS"] == len(given) == len(out)
    for a, b in zip(given, out):
        assert a["id"] == b["id"] and b["method"] == "given"
        for k in ("ref_col", "ref_row", "tgt_col", "tgt_row", "h"):
            assert float(a[k]) == float(b[k])  # written and read back as decimal text: the same numbers
    # the across offsets of the measured points: the injected bias's across part (-2.0 px at the scene centre)
    assert res["ACROSS_MEDIAN_PX"] == pytest.approx(-2.0, abs=0.2)


def test_conjugates_of_given_reference_points_keep_their_ids(sarstereo_provider, scene, tmp_path):
    """POINTS: SAR pixels (here on open ground near the scene's edge, ids given) matched by the structure method;
    every conjugate found lies within 2 px of its true position at the DEM height's ground."""
    folder, truth = scene
    pts = tmp_path / "points.csv"
    with open(pts, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["id", "ref_col", "ref_row"])
        w.writerows([("p1", 120.5, 240.5), ("p2", 700.5, 1400.5), ("p3", 150.5, 1350.5), ("p4", 680.5, 150.5)])
    res = processing.run("sarstereo:tiepoints", {
        "REFERENCE_RASTER": str(folder / "sar_rpc.vrt"), "TARGET_RASTER": str(folder / "optical.tif"),
        "DEM": str(folder / "dem.tif"), "POINTS": str(pts), "OUTPUT": str(tmp_path / "tp.csv")})
    rows = _rows(tmp_path / "tp.csv")
    assert res["N_POINTS"] == len(rows) >= 3 and {r["id"] for r in rows} <= {"p1", "p2", "p3", "p4"}
    assert {r["method"] for r in rows} == {"structure"}
    # each found conjugate against the truth: the true optical RPC at the point's matched height lands on it, up
    # to the matching's noise across the curve (measured robust sigma 0.63 px); the delivered RPC is 3.8 px off
    from sar_optical_stereo.core.matching.tiepoints import intersect_on_curves
    from sar_optical_stereo.core.rpc.model import Rpc
    from sar_optical_stereo.core.rpc.readers import read_raster_rpc

    sar = read_raster_rpc(folder / "sar_rpc.vrt")
    true = Rpc.from_gdal_metadata(truth["optical"]["true_rpc"])
    v = {k: np.array([float(r[k]) for r in rows]) for k in ("ref_col", "ref_row", "tgt_col", "tgt_row")}
    _, across, _ = intersect_on_curves(sar, true, v["ref_col"], v["ref_row"], v["tgt_col"], v["tgt_row"],
                                       *sar.height_range)
    assert np.all(np.abs(across) <= 2.0)


@pytest.mark.parametrize("extra, message", [
    ({"HEIGHT_MIN": 500}, "both HEIGHT_MIN and HEIGHT_MAX"),
    ({"WINDOW": "1,2,3"}, "is not col_off,row_off,width,height"),
    ({"METHOD": "features", "POINTS": "points"}, "chooses its own points"),
    ({"TIE_POINTS": "tiepoints", "POINTS": "points"}, "not both"),
])
def test_bad_requests_are_refused_with_what_to_do(sarstereo_provider, scene, tmp_path, extra, message):
    folder, _ = scene
    pts = tmp_path / "points.csv"
    pts.write_text("id,ref_col,ref_row\na,100,100\n")
    names = {"points": str(pts), "tiepoints": str(folder / "tiepoints.csv")}
    params = {"REFERENCE_RASTER": str(folder / "sar_rpc.vrt"), "TARGET_RASTER": str(folder / "optical.tif"),
              "HEIGHT_MIN": 530, "HEIGHT_MAX": 640, "OUTPUT": str(tmp_path / "tp.csv")}
    params.update({k: names.get(v, v) for k, v in extra.items()})
    if "HEIGHT_MIN" in extra and "HEIGHT_MAX" not in extra:
        params.pop("HEIGHT_MAX")
    with pytest.raises(QgsProcessingException, match=message):
        processing.run("sarstereo:tiepoints", params)
    assert not (tmp_path / "tp.csv").exists()


def test_an_image_without_rpc_is_refused(sarstereo_provider, scene, tmp_path):
    folder, _ = scene
    with pytest.raises(QgsProcessingException, match="carries no RPC"):
        processing.run("sarstereo:tiepoints", {
            "REFERENCE_RASTER": str(folder / "sar.tif"), "TARGET_RASTER": str(folder / "optical.tif"),
            "HEIGHT_MIN": 530, "HEIGHT_MAX": 640, "OUTPUT": str(tmp_path / "tp.csv")})
