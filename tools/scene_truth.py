"""A point cloud against a simulated scene's truth DSM (``truth_dsm.tif``, a 0.5 m UTM grid): the absolute
height error of each point at the cell it falls in.  Used by ``make demo``, ``benchmarks/bench_sweep.py`` and
the tests; it reads the files with laspy and GDAL only, independent of the plugin's own accuracy code."""

from __future__ import annotations

from pathlib import Path


def height_errors(las_path: Path | str, truth_path: Path | str):
    """``(abs_dz, inside)``: abs(z - truth DSM) (m) of every point inside the DSM, and the fraction of the
    cloud's points that are inside."""
    import laspy
    import numpy as np
    from osgeo import gdal

    las = laspy.read(str(las_path))
    ds = gdal.Open(str(truth_path))
    truth = ds.ReadAsArray().astype(np.float64)
    gt = ds.GetGeoTransform()
    j = np.floor((np.asarray(las.x) - gt[0]) / gt[1]).astype(int)
    i = np.floor((np.asarray(las.y) - gt[3]) / gt[5]).astype(int)
    ok = (i >= 0) & (j >= 0) & (i < truth.shape[0]) & (j < truth.shape[1])
    dz = np.abs(np.asarray(las.z)[ok] - truth[i[ok], j[ok]])
    return dz, (float(ok.mean()) if ok.size else 0.0)
