"""sarstereo:pointcloudaccuracy and sarstereo:demoutlierfilter through processing.run and qgis_process.

The analytic case: a reference on the tilted plane z = 500 + 0.1 (x - X0) + 0.05 (y - Y0) (a 1 m grid, UTM 32N,
LAS with 1 µm scales) and an evaluated cloud of points placed at a known perpendicular distance from it
(+0.5 m for one half, -0.3 m for the other), plus a known set of outliers 8 m above the plane (the DEM
filter's). Every figure is then known: the components are d * n with n the plane's unit normal.
"""

from __future__ import annotations

import csv
import json
import math
import re

import numpy as np
import processing
import pytest
from osgeo import gdal, osr
from qgis.core import QgsProcessingException

X0, Y0, Z0 = 690000.0, 5335000.0, 500.0
SLOPE_X, SLOPE_Y = 0.1, 0.05
NORMAL = np.array([-SLOPE_X, -SLOPE_Y, 1.0]) / math.sqrt(SLOPE_X ** 2 + SLOPE_Y ** 2 + 1.0)
N_GOOD, N_OUT = 2000, 50
D_ABOVE, D_BELOW, OUTLIER_DZ = 0.5, -0.3, 8.0


def plane(x, y):
    return Z0 + SLOPE_X * (x - X0) + SLOPE_Y * (y - Y0)


def write_las(path, x, y, z, scale=1e-6, crs="EPSG:32632"):
    import laspy
    from pyproj import CRS

    header = laspy.LasHeader(point_format=6, version="1.4")
    header.scales = np.array([scale, scale, scale])
    header.offsets = np.array([X0, Y0, Z0])
    header.add_crs(CRS.from_user_input(crs))
    las = laspy.LasData(header)
    las.x, las.y, las.z = x, y, z
    las.write(str(path))
    return path


def write_dem(path):
    """The plane as an ellipsoidal DEM (UTM 32N, 1 m cells, a margin around the clouds)."""
    cols, rows = 121, 121
    x = X0 - 10.0 + (np.arange(cols) + 0.5)
    y = Y0 + 110.0 - (np.arange(rows) + 0.5)
    z = plane(x[None, :], y[:, None])
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, gdal.GDT_Float64)
    ds.SetGeoTransform((X0 - 10.0, 1.0, 0.0, Y0 + 110.0, 0.0, -1.0))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32632)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(z)
    ds = None
    return path


def signed_distances():
    return np.where(np.arange(N_GOOD) < N_GOOD // 2, D_ABOVE, D_BELOW)


@pytest.fixture(scope="module")
def clouds(tmp_path_factory):
    folder = tmp_path_factory.mktemp("accuracy")
    gx, gy = np.meshgrid(np.arange(101.0), np.arange(101.0))
    gx, gy = X0 + gx.ravel(), Y0 + gy.ravel()
    write_las(folder / "reference.las", gx, gy, plane(gx, gy))
    rng = np.random.default_rng(7)
    fx, fy = X0 + rng.uniform(10, 90, N_GOOD), Y0 + rng.uniform(10, 90, N_GOOD)
    d = signed_distances()
    x, y, z = (fx + d * NORMAL[0], fy + d * NORMAL[1], plane(fx, fy) + d * NORMAL[2])
    write_las(folder / "cloud.las", x, y, z)
    ox, oy = X0 + rng.uniform(20, 80, N_OUT), Y0 + rng.uniform(20, 80, N_OUT)
    write_las(folder / "with_outliers.las", np.r_[x, ox], np.r_[y, oy], np.r_[z, plane(ox, oy) + OUTLIER_DZ])
    write_dem(folder / "dem.tif")
    with open(folder / "cloud.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["x", "y", "z"])
        w.writerows(zip(map(repr, x.tolist()), map(repr, y.tolist()), map(repr, z.tolist())))  # Python floats
    return folder


def expected():
    d = signed_distances()
    a = np.abs(d)
    return {"MEAN_X": d.mean() * NORMAL[0], "MEAN_Y": d.mean() * NORMAL[1], "MEAN_Z": d.mean() * NORMAL[2],
            "STD_X": d.std() * abs(NORMAL[0]), "STD_Y": d.std() * abs(NORMAL[1]), "STD_Z": d.std() * NORMAL[2],
            "RMSE_X": math.sqrt(np.mean(d * d)) * abs(NORMAL[0]), "RMSE_Y": math.sqrt(np.mean(d * d)) * abs(NORMAL[1]),
            "RMSE_Z": math.sqrt(np.mean(d * d)) * NORMAL[2], "Q25": float(np.quantile(a, 0.25)),
            "Q50": float(np.quantile(a, 0.5)), "Q75": float(np.quantile(a, 0.75)), "MEAN_DIST": float(a.mean())}


def _check_exact(results, suffix=""):
    for key, value in expected().items():
        # LAS at 1 µm: measured errors ~1e-7 m; allowed 1e-5 m
        assert results[key + suffix] == pytest.approx(value, abs=1e-5), key + suffix


def test_analytic_cloud_gives_exact_figures(sarstereo_provider, clouds, tmp_path, find_leftovers):
    report, table, points = tmp_path / "acc.html", tmp_path / "acc.csv", tmp_path / "points.gpkg"
    result = processing.run("sarstereo:pointcloudaccuracy", {
        "POINT_CLOUD": str(clouds / "cloud.las"), "REFERENCE": str(clouds / "reference.las"),
        "OUTPUT_REPORT": str(report), "OUTPUT_TABLE": str(table), "OUTPUT_POINTS": str(points)})
    _check_exact(result)
    assert result["N_EVALUATED"] == N_GOOD and result["N_EXCLUDED"] == 0 and result["N_REMOVED"] == 0
    assert math.isnan(result["Q50_FILTERED"])
    # as in _check_exact: LAS at 1 µm, measured errors <= 4.5e-8 m in both passes; allowed 1e-5 m
    assert result["Q25"] == pytest.approx(0.3, abs=1e-5) and result["Q50"] == pytest.approx(0.4, abs=1e-5)
    assert result["Q75"] == pytest.approx(0.5, abs=1e-5)
    with open(table, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["set"] for r in rows] == ["all"]
    assert float(rows[0]["RMSE_Z"]) == pytest.approx(result["RMSE_Z"]) and int(rows[0]["N_EVALUATED"]) == N_GOOD
    html = report.read_text(encoding="utf-8")
    assert "Accuracy assessment of reconstructed point clouds" in html
    assert len(re.findall(r'<img src="data:image/png;base64,', html)) == 2
    # the paper's rows, quoted as the paper has them (Munich mean X, RMSE Z; Berlin RMSE Z; quantiles)
    for text in ("-0.003", "2.653", "3.103", "0.77", "3.58", "2.65"):
        assert f">{text}<" in html, text
    from osgeo import ogr

    ds = ogr.Open(str(points))  # kept: the layer dies with its data source
    layer = ds.GetLayer(0)
    assert layer.GetFeatureCount() == N_GOOD
    feature = layer.GetNextFeature()
    assert abs(feature.GetField("distance")) in (pytest.approx(0.5, abs=1e-5), pytest.approx(0.3, abs=1e-5))
    assert feature.GetField("reason") == 0
    feature = layer = ds = None
    assert find_leftovers(tmp_path) == []


def test_dem_filter_removes_the_known_outliers(sarstereo_provider, clouds, tmp_path):
    table = tmp_path / "acc.csv"
    result = processing.run("sarstereo:pointcloudaccuracy", {
        "POINT_CLOUD": str(clouds / "with_outliers.las"), "REFERENCE": str(clouds / "reference.las"),
        "DEM": str(clouds / "dem.tif"), "DEM_DATUM": "ellipsoid", "DEM_THRESHOLD": 5.0,
        "OUTPUT_REPORT": str(tmp_path / "acc.html"), "OUTPUT_TABLE": str(table)})
    assert result["N_REMOVED"] == N_OUT
    assert result["N_EVALUATED"] == N_GOOD + N_OUT and result["N_EVALUATED_FILTERED"] == N_GOOD
    assert result["N_EXCLUDED_FILTERED"] == N_OUT
    _check_exact(result, "_FILTERED")
    assert result["MEAN_DIST"] > result["MEAN_DIST_FILTERED"] + 0.1  # the outliers count before
    with open(table, newline="") as fh:
        rows = {r["set"]: r for r in csv.DictReader(fh)}
    assert set(rows) == {"all", "dem_filtered"} and int(rows["dem_filtered"]["EXCLUDED_4"]) == N_OUT
    html = (tmp_path / "acc.html").read_text(encoding="utf-8")
    assert "after DEM-based outlier removal" in html and f"{N_OUT} points removed" in html

    out = tmp_path / "clean.las"
    result = processing.run("sarstereo:demoutlierfilter", {
        "POINT_CLOUD": str(clouds / "with_outliers.las"), "DEM": str(clouds / "dem.tif"), "DEM_DATUM": "ellipsoid",
        "THRESHOLD": 5.0, "OUTPUT": str(out)})
    assert result["N_IN"] == N_GOOD + N_OUT and result["N_REMOVED"] == N_OUT and result["OUTPUT"] == str(out)
    import laspy

    las = laspy.read(str(out))
    assert len(las.x) == N_GOOD
    assert np.abs(np.asarray(las.z) - plane(np.asarray(las.x), np.asarray(las.y))).max() < 1.0
    assert las.header.parse_crs().to_epsg() == 32632


class _Log(__import__("qgis.core", fromlist=["QgsProcessingFeedback"]).QgsProcessingFeedback):
    def __init__(self):
        super().__init__()
        self.lines = []

    def pushInfo(self, info):
        self.lines.append(info)

    def pushWarning(self, info):
        self.lines.append(info)


def _egm96(x, y, h):
    """EGM96 heights of ellipsoidal heights h at UTM 32N x, y (PROJ's egm96_15 grid, applied here directly)."""
    from pyproj import Transformer

    lon, lat = Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True).transform(x, y)
    return np.asarray(Transformer.from_crs("EPSG:4979", "EPSG:4326+5773", always_xy=True).transform(lon, lat, h)[2])


def test_a_reference_in_geoid_heights_is_compared_in_one_datum(sarstereo_provider, clouds, tmp_path):
    """The issue's case: a reference LAS in EGM96 heights (EPSG:32632+5773) against the same surface in ellipsoidal
    heights gave MEAN_Z +45.541 m (the geoid)."""
    gx, gy = np.meshgrid(np.arange(101.0), np.arange(101.0))
    gx, gy = X0 + gx.ravel(), Y0 + gy.ravel()
    ref = write_las(tmp_path / "ref_egm96.las", gx, gy, _egm96(gx, gy, plane(gx, gy)), crs="EPSG:32632+5773")
    rng = np.random.default_rng(11)
    fx, fy = X0 + rng.uniform(10, 90, N_GOOD), Y0 + rng.uniform(10, 90, N_GOOD)
    cloud = write_las(tmp_path / "on_plane.las", fx, fy, plane(fx, fy))  # 2-D CRS: ellipsoidal, as ours
    log = _Log()
    params = {"POINT_CLOUD": str(cloud), "REFERENCE": str(ref), "OUTPUT_TABLE": str(tmp_path / "t.csv"),
              "OUTPUT_REPORT": str(tmp_path / "r.html")}
    result = processing.run("sarstereo:pointcloudaccuracy", params, feedback=log)
    # the bound, 1 cm (before: MEAN_Z +44.989 m, the 45.5 m undulation along this plane's normal).
    # Measured MEAN_Z 1.7e-8 m, RMSE_Z 3.4e-7 m: LAS at 1 um rounds both clouds' coordinates by up to 0.5 um;
    # 1e-5 m as in _check_exact
    assert abs(result["MEAN_Z"]) <= 0.01 and abs(result["MEAN_Z"]) <= 1e-5 and result["RMSE_Z"] <= 1e-5
    text = "\n".join(log.lines)
    assert "on_plane.las declares no vertical datum" in text and "taken as WGS84 ellipsoidal heights" in text
    assert "ref_egm96.las declares EGM96 geoid heights" in text
    assert "Heights compared in EGM96 geoid heights (the reference's)" in text
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "EGM96 geoid heights (the reference&#x27;s)" in html or "EGM96 geoid heights (the reference's)" in html
    # a datum chosen overrides the file's, and the log says so: the reference taken as ellipsoidal is 45 m off
    log = _Log()
    wrong = processing.run("sarstereo:pointcloudaccuracy", dict(params, REFERENCE_VERTICAL_DATUM="ellipsoid",
                                                                OUTPUT_TABLE=str(tmp_path / "t2.csv"),
                                                                OUTPUT_REPORT=str(tmp_path / "r2.html")), feedback=log)
    assert abs(wrong["MEAN_Z"]) > 40
    assert any("declares EGM96 geoid heights; the vertical datum given, WGS84 ellipsoidal heights, is used instead"
               in line for line in log.lines)
    # the cloud stated in EGM96 too: both in one datum, nothing converted, the plane 45 m apart again
    both = processing.run("sarstereo:pointcloudaccuracy", dict(params, CLOUD_VERTICAL_DATUM="egm96",
                                                               OUTPUT_TABLE=str(tmp_path / "t3.csv"),
                                                               OUTPUT_REPORT=str(tmp_path / "r3.html")))
    assert abs(both["MEAN_Z"]) > 40

    # demoutlierfilter: the reference cloud (EGM96, declared) against the ellipsoidal DEM of the plane: all kept;
    # stated ellipsoidal, every point is 45 m off the DEM
    out = tmp_path / "clean.las"
    kept = processing.run("sarstereo:demoutlierfilter", {"POINT_CLOUD": str(ref), "DEM": str(clouds / "dem.tif"),
                                                         "DEM_DATUM": "ellipsoid", "OUTPUT": str(out)})
    assert kept["N_REMOVED"] == 0 and kept["N_IN"] == gx.size
    import laspy

    assert laspy.read(str(out)).header.parse_crs().is_compound  # the heights stay EGM96, and the file says so
    gone = processing.run("sarstereo:demoutlierfilter", {
        "POINT_CLOUD": str(ref), "DEM": str(clouds / "dem.tif"), "DEM_DATUM": "ellipsoid",
        "CLOUD_VERTICAL_DATUM": "ellipsoid", "OUTPUT": str(tmp_path / "clean2.las")})
    assert gone["N_REMOVED"] == gx.size


def test_a_cloud_without_crs_needs_the_crs_parameter(sarstereo_provider, clouds, tmp_path):
    params = {"POINT_CLOUD": str(clouds / "cloud.csv"), "REFERENCE": str(clouds / "reference.las"),
              "OUTPUT_REPORT": str(tmp_path / "a.html"), "OUTPUT_TABLE": str(tmp_path / "a.csv")}
    with pytest.raises(QgsProcessingException, match="does not say which CRS"):
        processing.run("sarstereo:pointcloudaccuracy", params)
    assert list(tmp_path.iterdir()) == []
    result = processing.run("sarstereo:pointcloudaccuracy", dict(params, CRS="EPSG:32632"))
    _check_exact(result)


@pytest.mark.parametrize("case, match", [
    ("missing", "does not exist"),
    ("unknown", "is not a point cloud the plugin reads"),
    ("apart", "do not overlap"),
    ("k2", "K_NEIGHBOURS"),
])
def test_bad_inputs_say_what_is_wrong(sarstereo_provider, clouds, tmp_path, case, match):
    params = {"POINT_CLOUD": str(clouds / "cloud.las"), "REFERENCE": str(clouds / "reference.las"),
              "OUTPUT_REPORT": str(tmp_path / "out" / "a.html"), "OUTPUT_TABLE": str(tmp_path / "out" / "a.csv")}
    if case == "missing":
        params["POINT_CLOUD"] = str(tmp_path / "nothing.las")
    elif case == "unknown":
        (tmp_path / "cloud.foo").write_text("not a cloud\n")
        params["POINT_CLOUD"] = str(tmp_path / "cloud.foo")
    elif case == "apart":
        gx, gy = np.meshgrid(np.arange(20.0), np.arange(20.0))
        gx, gy = X0 + 10_000 + gx.ravel(), Y0 + gy.ravel()
        params["POINT_CLOUD"] = str(write_las(tmp_path / "apart.las", gx, gy, plane(gx, gy), scale=1e-3))
    else:
        params["K_NEIGHBOURS"] = 2
    with pytest.raises(QgsProcessingException, match=match):
        processing.run("sarstereo:pointcloudaccuracy", params)
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


def test_demoutlierfilter_refuses_an_unknown_output_format(sarstereo_provider, clouds, tmp_path):
    with pytest.raises(QgsProcessingException, match="give a file ending in"):
        processing.run("sarstereo:demoutlierfilter", {
            "POINT_CLOUD": str(clouds / "cloud.las"), "DEM": str(clouds / "dem.tif"), "DEM_DATUM": "ellipsoid",
            "OUTPUT": str(tmp_path / "clean.shpx")})
    assert list(tmp_path.iterdir()) == []


def test_through_qgis_process(qgis_profile, clouds, tmp_path):
    """As a user types it, by names; the JSON results; a refused k exits non-zero, saying which parameter."""
    import qgis_env

    proc = qgis_env.qgis_process(["--json", "run", "sarstereo:pointcloudaccuracy", "--",
                                  f"POINT_CLOUD={clouds / 'with_outliers.las'}",
                                  f"REFERENCE={clouds / 'reference.las'}", f"DEM={clouds / 'dem.tif'}",
                                  "DEM_DATUM=ellipsoid", "DEM_THRESHOLD=5", "K_NEIGHBOURS=6",
                                  f"OUTPUT_REPORT={tmp_path / 'r.html'}", f"OUTPUT_TABLE={tmp_path / 't.csv'}"],
                                 qgis_profile)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = json.loads(proc.stdout[proc.stdout.find("{"):])["results"]
    assert results["N_REMOVED"] == N_OUT
    _check_exact(results, "_FILTERED")
    assert (tmp_path / "r.html").is_file() and (tmp_path / "t.csv").is_file()
    bad = qgis_env.qgis_process(["run", "sarstereo:pointcloudaccuracy", "--",
                                 f"POINT_CLOUD={clouds / 'cloud.las'}", f"REFERENCE={clouds / 'reference.las'}",
                                 "K_NEIGHBOURS=2", f"OUTPUT_REPORT={tmp_path / 'bad.html'}"], qgis_profile)
    assert bad.returncode != 0 and "K_NEIGHBOURS" in bad.stdout + bad.stderr
    assert not (tmp_path / "bad.html").exists()


def _in_background_task(alg_id, params, timeout=120.0):
    """Run one algorithm as the Processing toolbox does in the desktop: a QgsProcessingAlgRunnerTask in one
    of the task manager's pool threads (threads that Python did not start)."""
    import time

    from qgis.core import (
        QgsApplication,
        QgsProcessingAlgRunnerTask,
        QgsProcessingContext,
        QgsProcessingFeedback,
        QgsProject,
    )
    from qgis.PyQt.QtCore import QCoreApplication

    context, feedback = QgsProcessingContext(), QgsProcessingFeedback()
    context.setProject(QgsProject.instance())
    done = []
    task = QgsProcessingAlgRunnerTask(QgsApplication.processingRegistry().createAlgorithmById(alg_id), params,
                                      context, feedback)
    task.executed.connect(lambda ok, results: done.append((ok, results)))
    QgsApplication.taskManager().addTask(task)
    deadline = time.monotonic() + timeout
    while not done:
        assert time.monotonic() < deadline, f"{alg_id} did not finish in {timeout} s"
        QCoreApplication.processEvents()
        time.sleep(0.01)
    return done[0]


def test_runs_one_after_another_in_the_task_threads(sarstereo_provider, clouds, tmp_path):
    """The DEM filter (pyproj reads the DEM's and the cloud's CRS) four times as background tasks, one after the
    other, so that the task manager's pool threads run it again: with pyproj 3.7's per-thread contexts (Debian
    13) the second run in a thread crashed QGIS before core/pyproj_threads.py; each run gives the known answer."""
    for n in range(4):
        out = tmp_path / f"clean{n}.las"
        ok, result = _in_background_task("sarstereo:demoutlierfilter", {
            "POINT_CLOUD": str(clouds / "with_outliers.las"), "DEM": str(clouds / "dem.tif"),
            "DEM_DATUM": "ellipsoid", "THRESHOLD": 5.0, "OUTPUT": str(out)})
        assert ok and result["N_REMOVED"] == N_OUT and out.is_file(), n
