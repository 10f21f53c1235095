"""Every algorithm, cancelled at any point, writes nothing; not cancelled, it writes all its outputs.

The feedback cancels at its k-th progress report, for every k the run makes (a sample of them for the
scene simulator); each run must then either stop with "Cancelled: no output was written." and leave its
output folder empty, or (a cancel after the last check) have written every output whole.
"""

from __future__ import annotations

import csv

import numpy as np
import processing
import pytest
from qgis.core import QgsProcessingException, QgsProcessingFeedback

from sar_optical_stereo.core.rpc.io import read_rpc


class CancelAt(QgsProcessingFeedback):
    """Cancels at its k-th progress report (never for k = 0); counts the reports."""

    def __init__(self, k: int):
        super().__init__()
        self.k = k
        self.reports = 0

    def setProgress(self, progress):
        self.reports += 1
        if self.reports == self.k:
            self.cancel()
        super().setProgress(progress)


def _files(folder):
    return sorted(p.name for p in folder.rglob("*") if p.is_file())


def _input_hashes(folder) -> dict:
    """The input files and their SHA-256.  GDAL's statistics sidecars (``*.aux.xml``) are left out: QGIS writes one
    next to a raster whenever it loads it as a layer and computes its statistics (Processing does so while it
    checks the parameters, before the algorithm runs); the inputs themselves must stay byte for byte."""
    import hashlib

    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.rglob("*"))
            if p.is_file() and not p.name.endswith(".aux.xml")}


def _sweep(alg, make_params, tmp_path, inputs_folder=None, ks=None):
    """Run ``alg`` cancelling at each k; returns (number of cancelled runs, files of a complete run)."""
    full = tmp_path / "full"
    full.mkdir()
    probe = CancelAt(0)
    processing.run(alg, make_params(full), feedback=probe)
    complete = _files(full)
    assert complete, alg
    cancelled = 0
    for k in ks if ks is not None else range(1, probe.reports + 1):
        out = tmp_path / f"k{k}"
        out.mkdir()
        before = _input_hashes(inputs_folder) if inputs_folder else None
        try:
            processing.run(alg, make_params(out), feedback=CancelAt(k))
        except QgsProcessingException as err:
            assert "Cancelled: no output was written." in str(err), (alg, k, str(err))
            assert _files(out) == [], (alg, k, _files(out))
            cancelled += 1
        else:
            assert _files(out) == complete, (alg, k)
        if inputs_folder:
            assert _input_hashes(inputs_folder) == before
    return cancelled, complete


@pytest.fixture(scope="module")
def small_scene(sarstereo_registered, tmp_path_factory):
    folder = tmp_path_factory.mktemp("cancel-scene") / "scene"
    processing.run("sarstereo:simulatescene", {"PRESET": "small", "OUTPUT_FOLDER": str(folder)})
    return folder


def test_sarrpc(sarstereo_provider, small_scene, tmp_path):
    def params(out):
        return {"SAR_METADATA": str(small_scene / "sar.json"), "SAR_RASTER": str(small_scene / "sar.tif"),
                "HEIGHT_MIN": 480, "HEIGHT_MAX": 660, "OUTPUT_RPC": str(out / "s_RPC.TXT"),
                "OUTPUT_RASTER": str(out / "s.vrt"), "OUTPUT_REPORT": str(out / "s.html")}

    cancelled, complete = _sweep("sarstereo:sarrpc", params, tmp_path, inputs_folder=small_scene)
    assert cancelled >= 3 and complete == ["s.html", "s.vrt", "s_RPC.TXT"]


def test_fitrpcgcp(sarstereo_provider, shared_data, tmp_path):
    truth = read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    rng = np.random.default_rng(3)
    col, row, h = rng.uniform(0, 1024, 50), rng.uniform(0, 1024, 50), rng.uniform(2250, 2380, 50)
    lon, lat = truth.localise(col, row, h)
    gcps = tmp_path / "gcps.csv"
    with open(gcps, "w", newline="") as fh:
        csv.writer(fh).writerows([("lon", "lat", "h", "col", "row")] + list(zip(lon, lat, h, col, row)))

    def params(out):
        return {"GCPS": str(gcps), "ORDER": "3", "OUTPUT_RPC": str(out / "g_RPC.TXT"),
                "OUTPUT_REPORT": str(out / "g.html")}

    cancelled, complete = _sweep("sarstereo:fitrpcgcp", params, tmp_path)
    assert cancelled >= 2 and complete == ["g.html", "g_RPC.TXT"]


def test_attachrpc(sarstereo_provider, shared_data, small_scene, tmp_path):
    def params(out):
        return {"RASTER": str(small_scene / "sar.tif"), "RPC_FILE": str(shared_data / "rpc_files" / "rpc_IKONOS.txt"),
                "OUTPUT_RASTER": str(out / "a.vrt")}

    cancelled, complete = _sweep("sarstereo:attachrpc", params, tmp_path, inputs_folder=small_scene)
    assert cancelled >= 1 and complete == ["a.vrt"]


def test_epipolarcurves(sarstereo_provider, small_scene, tmp_path):
    """Before: a cancel returned the curves computed so far."""
    processing.run("sarstereo:sarrpc", {"SAR_METADATA": str(small_scene / "sar.json"),
                                        "SAR_RASTER": str(small_scene / "sar.tif"), "HEIGHT_MIN": 480,
                                        "HEIGHT_MAX": 660, "OUTPUT_RPC": str(tmp_path / "sar_RPC.TXT"),
                                        "OUTPUT_RASTER": str(tmp_path / "sar.vrt")})

    def params(out):
        return {"SOURCE_RASTER": str(tmp_path / "sar.vrt"), "TARGET_RASTER": str(small_scene / "optical.tif"),
                "POINTS": str(small_scene / "tiepoints.csv"), "HEIGHT_STEP": 10.0, "OUTPUT": str(out / "c.gpkg"),
                "OUTPUT_POINTS": str(out / "v.gpkg"), "OUTPUT_REPORT": str(out / "c.html")}

    cancelled, complete = _sweep("sarstereo:epipolarcurves", params, tmp_path, inputs_folder=small_scene)
    assert cancelled >= 10 and complete == ["c.gpkg", "c.html", "v.gpkg"]


@pytest.mark.slow
def test_simulatescene(sarstereo_provider, tmp_path):
    def params(out):
        return {"PRESET": "small", "OUTPUT_FOLDER": str(out / "scene")}

    probe = CancelAt(0)
    processing.run("sarstereo:simulatescene", params(tmp_path / "probe"), feedback=probe)
    n = probe.reports
    ks = sorted({1, 2, n // 4, n // 2, (3 * n) // 4, n - 1, n})
    cancelled, complete = _sweep("sarstereo:simulatescene", params, tmp_path, ks=ks)
    assert cancelled == len(ks) and "truth.json" in complete and "sar.tif" in complete


def test_checkinstallation(sarstereo_provider, tmp_path):
    def params(out):
        return {"OUTPUT_REPORT": str(out / "check.html")}

    cancelled, complete = _sweep("sarstereo:checkinstallation", params, tmp_path)
    assert cancelled >= 5 and complete == ["check.html"]


def test_blockadjustment(sarstereo_provider, small_scene_folder, tmp_path):
    folder = small_scene_folder

    def params(out):
        return {"REFERENCE_RASTER": str(folder / "sar_rpc.vrt"), "TARGET_RASTER": str(folder / "optical.tif"),
                "TIE_POINTS": str(folder / "tiepoints.csv"), "MODEL": "affine",
                "OUTPUT_RASTER": str(out / "t.vrt"), "OUTPUT_RPC": str(out / "t_RPC.TXT"),
                "OUTPUT_RESIDUALS": str(out / "r.gpkg"), "OUTPUT_REPORT": str(out / "b.html")}

    cancelled, complete = _sweep("sarstereo:blockadjustment", params, tmp_path, inputs_folder=folder)
    assert cancelled >= 5 and complete == ["b.html", "r.gpkg", "t.vrt", "t_RPC.TXT"]


@pytest.mark.parametrize("method", ["refined_lee", "nlmeans"])
def test_despeckle(sarstereo_provider, small_scene_folder, tmp_path, monkeypatch, method):
    from sar_optical_stereo.core.sar import speckle

    monkeypatch.setattr(speckle, "_STRIP_PIXELS", 6000)  # 8 strips of 32 rows: a cancel between any two
    folder = small_scene_folder

    def params(out):
        return {"INPUT": str(folder / "sar_rpc.vrt"), "METHOD": method, "OUTPUT": str(out / "d.tif")}

    cancelled, complete = _sweep("sarstereo:despeckle", params, tmp_path, inputs_folder=folder)
    assert cancelled >= 8 and complete == ["d.tif", "d.tif.aux.xml"]


@pytest.mark.slow
def test_sgmpointcloud(sarstereo_provider, shared_data, tmp_path):
    """Real Pleiades pair, a small window in 9 tiles (memory cap): a cancel at a sample of the progress reports
    (during the tiles, between them, in the point cloud and before the writes) leaves nothing."""
    pair = shared_data / "s2p_pleiades_pair"

    def params(out):
        return {"REFERENCE_RASTER": str(pair / "img_01.tif"), "TARGET_RASTER": str(pair / "img_02.tif"),
                "HEIGHT_MIN": 2280, "HEIGHT_MAX": 2360, "WINDOW": "300,300,120,120", "MEMORY_LIMIT_MB": 254,
                "OUTPUT_LAS": str(out / "pc.las"), "OUTPUT_DSM": str(out / "dsm.tif"),
                "OUTPUT_HEIGHT": str(out / "h.tif"), "OUTPUT_POINTS": str(out / "p.gpkg")}

    probe = CancelAt(0)
    probe_dir = tmp_path / "probe"
    probe_dir.mkdir()
    processing.run("sarstereo:sgmpointcloud", params(probe_dir), feedback=probe)
    n = probe.reports
    ks = sorted({1, 2, n // 4, n // 2, (3 * n) // 4, n - 2, n - 1, n})
    cancelled, complete = _sweep("sarstereo:sgmpointcloud", params, tmp_path, inputs_folder=None, ks=ks)
    assert cancelled >= len(ks) - 2
    assert {"pc.las", "dsm.tif", "h.tif", "p.gpkg"} <= set(complete)


def _accuracy_inputs(folder):
    """A reference on a tilted plane (1 m grid), a cloud 0.5 m above it with 20 points 8 m above, the plane as an
    ellipsoidal DEM (UTM 32N)."""
    import laspy
    from osgeo import gdal, osr
    from pyproj import CRS

    def plane(x, y):
        return 500.0 + 0.1 * (x - 690000.0) + 0.05 * (y - 5335000.0)

    def las(path, x, y, z):
        header = laspy.LasHeader(point_format=6, version="1.4")
        header.scales, header.offsets = np.array([1e-4] * 3), np.array([690000.0, 5335000.0, 500.0])
        header.add_crs(CRS.from_epsg(32632))
        data = laspy.LasData(header)
        data.x, data.y, data.z = x, y, z
        data.write(str(path))

    folder.mkdir()
    gx, gy = np.meshgrid(690000.0 + np.arange(81.0), 5335000.0 + np.arange(81.0))
    las(folder / "ref.las", gx.ravel(), gy.ravel(), plane(gx.ravel(), gy.ravel()))
    rng = np.random.default_rng(1)
    x, y = 690000.0 + rng.uniform(10, 70, 1000), 5335000.0 + rng.uniform(10, 70, 1000)
    z = plane(x, y) + 0.5 + np.where(np.arange(1000) < 20, 8.0, 0.0)
    las(folder / "cloud.las", x, y, z)
    cx = 690000.0 - 5.0 + np.arange(91) + 0.5
    cy = 5335000.0 + 85.0 - np.arange(91) - 0.5
    ds = gdal.GetDriverByName("GTiff").Create(str(folder / "dem.tif"), 91, 91, 1, gdal.GDT_Float64)
    ds.SetGeoTransform((690000.0 - 5.0, 1.0, 0.0, 5335000.0 + 85.0, 0.0, -1.0))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32632)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(plane(cx[None, :], cy[:, None]))
    ds = None
    return folder


def test_pointcloudaccuracy(sarstereo_provider, tmp_path):
    inputs = _accuracy_inputs(tmp_path / "inputs")

    def params(out):
        return {"POINT_CLOUD": str(inputs / "cloud.las"), "REFERENCE": str(inputs / "ref.las"),
                "DEM": str(inputs / "dem.tif"), "DEM_DATUM": "ellipsoid", "OUTPUT_REPORT": str(out / "a.html"),
                "OUTPUT_TABLE": str(out / "a.csv"), "OUTPUT_POINTS": str(out / "p.gpkg")}

    cancelled, complete = _sweep("sarstereo:pointcloudaccuracy", params, tmp_path, inputs_folder=inputs)
    assert cancelled >= 4 and complete == ["a.csv", "a.html", "p.gpkg"]


def test_demoutlierfilter(sarstereo_provider, tmp_path):
    inputs = _accuracy_inputs(tmp_path / "inputs")

    def params(out):
        return {"POINT_CLOUD": str(inputs / "cloud.las"), "DEM": str(inputs / "dem.tif"), "DEM_DATUM": "ellipsoid",
                "OUTPUT": str(out / "clean.las")}

    cancelled, complete = _sweep("sarstereo:demoutlierfilter", params, tmp_path, inputs_folder=inputs)
    assert cancelled >= 2 and complete == ["clean.las"]
