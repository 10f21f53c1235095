"""tools/scene_truth.coverage, the measure of the matching benchmarks and the demo, on a scene whose figures
are known by construction: a flat truth DSM, flags per cell, and points placed with chosen height errors."""

from __future__ import annotations

import numpy as np
import pytest
from osgeo import gdal, osr
from scene_truth import coverage

from sar_optical_stereo.core.io.las import write_las


def _raster(path, array, gdal_type):
    rows, cols = array.shape
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, gdal_type)
    ds.SetGeoTransform((500000.0, 0.5, 0.0, 5300000.0, 0.0, -0.5))  # 0.5 m cells, as the simulator's truth
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32632)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(array)
    ds = None


def test_coverage_counts_cells_and_points(tmp_path):
    rows, cols = 40, 60  # 20 m x 30 m: 20 x 30 cells of 1 m
    _raster(tmp_path / "truth_dsm.tif", np.full((rows, cols), 100.0), gdal.GDT_Float32)
    flags = np.full((rows, cols), 16 | 1 | 2, np.uint8)  # imaged, seen by both
    flags[:, :20] |= 4  # the western 10 m in SAR layover: not jointly visible
    flags[20:, 40:] |= 8  # a 10 m x 10 m roof in the south-east
    _raster(tmp_path / "visibility.tif", flags, gdal.GDT_Byte)
    # one point per 1 m cell at its centre: dz 0.5 m on the eastern 20 m, 3 m on the western 10 m; 10 of the
    # roof's 100 cells get dz 8 m (outliers) instead
    e0, n0 = 500000.0, 5300000.0
    jj, ii = np.meshgrid(np.arange(30), np.arange(20))
    x = e0 + jj.ravel() + 0.5
    y = n0 - ii.ravel() - 0.5
    dz = np.where(jj.ravel() < 10, 3.0, 0.5)
    outlier = (ii.ravel() >= 10) & (jj.ravel() >= 20) & (jj.ravel() < 21)
    dz[outlier] = 8.0
    write_las(tmp_path / "pc.las", x, y, 100.0 + dz, "EPSG:32632")
    r = coverage(tmp_path / "pc.las", tmp_path, px_per_m=0.5)
    n = 600
    assert r["points"] == n and r["cell_m"] == 1.0
    assert r["area"] == pytest.approx((400 - 10) / 600)  # the eastern 400 cells within 1 m, less the outliers
    assert r["joint"] == pytest.approx(390 / 400)
    assert r["roof"] == pytest.approx(90 / 100)
    assert r["joint_of_area"] == pytest.approx(400 / 600) and r["roof_of_area"] == pytest.approx(100 / 600)
    assert r["median_abs_dz_m"] == pytest.approx(0.5, abs=1e-3)  # LAS coordinates kept to 1 mm
    assert r["outliers"] == pytest.approx(10 / n)
    rms = np.sqrt((200 * 9.0 + 390 * 0.25) / 590)
    assert r["rmse_inliers_m"] == pytest.approx(rms, abs=2e-3)
    # 0.5 px per metre: 0.5 m is 0.25 px, 3 m is 1.5 px, 8 m is 4 px
    assert r["within_1px"] == pytest.approx(390 / n) and r["within_2px"] == pytest.approx(590 / n)
