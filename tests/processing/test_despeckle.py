"""sarstereo:despeckle through processing.run and qgis_process, on the simulator's SAR VRT with its RPC."""

from __future__ import annotations

import json

import numpy as np
import processing
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException

#: ENL on the small sample scene's most homogeneous 32 x 32 block (columns 32..64, rows 32..64), window 7,
#: 1 look; measured: before 1.110 (the least varying block of single-look speckle: biased up from 1 by the
#: choice), after refined_lee 17.21, lee 42.86, nlmeans 168.2
MEASURED_ENL = {"before": 1.110, "refined_lee": 17.21, "lee": 42.86, "nlmeans": 168.2}


def _ground_to_pixel(path, lon, lat, h):
    """GDAL's RPC transformer, ground -> pixel (columns, rows)."""
    tr = gdal.Transformer(gdal.Open(str(path)), None, ["METHOD=RPC", f"RPC_HEIGHT={h}"])
    pts, ok = tr.TransformPoints(1, [(float(x), float(y), 0.0) for x, y in zip(lon, lat)])
    assert all(ok)
    return np.array(pts)[:, :2]


def _pixel_to_ground(path, col, row, h):
    tr = gdal.Transformer(gdal.Open(str(path)), None, ["METHOD=RPC", f"RPC_HEIGHT={h}"])
    pts, ok = tr.TransformPoints(0, [(float(c), float(r), 0.0) for c, r in zip(col, row)])
    assert all(ok)
    return np.array(pts)[:, :2]


def _enl_of_least_varying_block(before, after, size=32):
    """Plain numpy: ENL (mean^2 / var of intensity) before and after on the grid block whose input intensity has
    the lowest coefficient of variation."""
    best = None
    for r in range(0, before.shape[0] - size + 1, size):
        for c in range(0, before.shape[1] - size + 1, size):
            b = before[r:r + size, c:c + size].astype(np.float64) ** 2
            a = after[r:r + size, c:c + size].astype(np.float64) ** 2
            cv = b.std() / b.mean()
            if best is None or cv < best[0]:
                best = (cv, b.mean() ** 2 / b.var(), a.mean() ** 2 / a.var())
    return best[1], best[2]


@pytest.mark.parametrize("method", ["refined_lee", "lee", "nlmeans"])
def test_despeckle_keeps_the_rpc_and_measures_the_enl(sarstereo_provider, small_scene_folder, tmp_path, method,
                                                      find_leftovers):
    src = small_scene_folder / "sar_rpc.vrt"
    out = tmp_path / f"{method}.tif"
    result = processing.run("sarstereo:despeckle", {"INPUT": str(src), "METHOD": method, "WINDOW": 7,
                                                    "LOOKS": 1, "OUTPUT": str(out)})
    assert result["OUTPUT"] == str(out) and out.is_file() and find_leftovers(tmp_path) == []
    a, b = gdal.Open(str(src)), gdal.Open(str(out))
    assert (b.RasterXSize, b.RasterYSize) == (a.RasterXSize, a.RasterYSize)
    assert b.GetMetadata("RPC") == a.GetMetadata("RPC")
    # GDAL's RPC transformer on the output is the input's: measured 0 px; allowed 1e-9 px
    w, h = a.RasterXSize, a.RasterYSize
    rng = np.random.default_rng(4)
    col, row = rng.uniform(0, w, 40), rng.uniform(0, h, 40)
    for height in (550.0, 600.0):
        lonlat = _pixel_to_ground(src, col, row, height)
        # degrees: GDAL's transformer on identical RPC metadata (asserted above) repeats the same computation bit
        # for bit; 1e-12 deg (0.1 um) only allows its iteration to stop one step apart
        np.testing.assert_allclose(_pixel_to_ground(out, col, row, height), lonlat, rtol=0, atol=1e-12)
        np.testing.assert_allclose(_ground_to_pixel(out, lonlat[:, 0], lonlat[:, 1], height),
                                   _ground_to_pixel(src, lonlat[:, 0], lonlat[:, 1], height), rtol=0, atol=1e-9)
    # the results are the ENL a plain numpy search of the least varying block finds (float32 output: 1e-6)
    before, after = _enl_of_least_varying_block(a.ReadAsArray(), b.ReadAsArray())
    assert result["ENL_BEFORE"] == pytest.approx(before, rel=1e-6)
    assert result["ENL_AFTER"] == pytest.approx(after, rel=1e-6)
    assert result["ENL_BEFORE"] == pytest.approx(MEASURED_ENL["before"], rel=0.01)
    assert result["ENL_AFTER"] == pytest.approx(MEASURED_ENL[method], rel=0.05)


def _complex_raster(path):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), 64, 64, 1, gdal.GDT_CInt16)
    ds.GetRasterBand(1).WriteArray(np.full((64, 64), 3 + 4j, np.complex64))
    ds = None
    return path


def test_bad_inputs_are_refused_with_clear_messages(sarstereo_provider, small_scene_folder, tmp_path,
                                                    find_leftovers):
    src = str(small_scene_folder / "sar_rpc.vrt")
    out = str(tmp_path / "o.tif")
    with pytest.raises(QgsProcessingException, match=r"complex pixels \(CInt16\).*modulus"):
        processing.run("sarstereo:despeckle", {"INPUT": str(_complex_raster(tmp_path / "slc.tif")), "OUTPUT": out})
    with pytest.raises(QgsProcessingException, match=r"odd whole number of pixels, at least 3; got 6\. Use 3, 5, 7"):
        processing.run("sarstereo:despeckle", {"INPUT": src, "WINDOW": 6, "OUTPUT": out})
    with pytest.raises(QgsProcessingException, match="looks must be positive; got 0"):
        processing.run("sarstereo:despeckle", {"INPUT": src, "LOOKS": 0, "OUTPUT": out})
    with pytest.raises(QgsProcessingException, match="METHOD"):
        processing.run("sarstereo:despeckle", {"INPUT": src, "METHOD": "frost", "OUTPUT": out})
    with pytest.raises(QgsProcessingException, match="is an input of this run"):
        processing.run("sarstereo:despeckle", {"INPUT": str(small_scene_folder / "sar.tif"),
                                               "OUTPUT": str(small_scene_folder / "sar.tif")})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slc.tif"] and find_leftovers(small_scene_folder) == []


@pytest.mark.slow
def test_despeckle_through_qgis_process(qgis_profile, small_scene_folder, tmp_path):
    """As a user types it: METHOD by name; the JSON results; a refused even window exits non-zero, saying so."""
    import qgis_env

    out = tmp_path / "lee.tif"
    proc = qgis_env.qgis_process(["--json", "run", "sarstereo:despeckle", "--",
                                  f"INPUT={small_scene_folder / 'sar_rpc.vrt'}", "METHOD=lee", "WINDOW=7", "LOOKS=1",
                                  f"OUTPUT={out}"], qgis_profile)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = json.loads(proc.stdout[proc.stdout.find("{"):])["results"]
    assert results["ENL_AFTER"] == pytest.approx(MEASURED_ENL["lee"], rel=0.05)
    assert gdal.Open(str(out)).GetMetadata("RPC") == gdal.Open(str(small_scene_folder / "sar_rpc.vrt")).GetMetadata(
        "RPC")
    assert "ERROR 1" not in proc.stderr, proc.stderr
    bad = qgis_env.qgis_process(["run", "sarstereo:despeckle", "--", f"INPUT={small_scene_folder / 'sar_rpc.vrt'}",
                                 "WINDOW=6", f"OUTPUT={tmp_path / 'even.tif'}"], qgis_profile)
    assert bad.returncode != 0 and "odd whole number of pixels" in bad.stdout + bad.stderr
    assert not (tmp_path / "even.tif").exists()
    index = qgis_env.qgis_process(["run", "sarstereo:despeckle", "--", f"INPUT={small_scene_folder / 'sar_rpc.vrt'}",
                                   "METHOD=1", f"OUTPUT={tmp_path / 'index.tif'}"], qgis_profile)
    assert index.returncode != 0 and "METHOD" in index.stdout + index.stderr  # an index is no name
