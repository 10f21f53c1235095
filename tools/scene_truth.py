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


def coverage(las_path: Path | str, scene_folder: Path | str, cell_m: float = 1.0, tolerance_m: float = 1.0,
             px_per_m: float | None = None, outlier_m: float = 5.0) -> dict:
    """How much of the imaged area a point cloud reconstructs, from the scene's ``truth_dsm.tif`` and
    ``visibility.tif`` (the simulator's flags: 1 seen by the SAR, 2 by the optical camera, 4 SAR layover, 8 roof,
    16 imaged area).

    On cells of ``cell_m`` (blocks of the truth grid; a block takes a flag that most of its truth cells have): the
    share of the imaged area's cells with a point within ``tolerance_m`` of the truth (the truth cell under the
    point), of all of them (``area``), of those both sensors see (seen by both, not in layover: ``joint``) and of
    the roof cells (``roof``), and the median abs(dz) of the points inside the imaged area.  Of those points:
    the share more than ``outlier_m`` off the truth (``outliers``), the RMS of dz over the others
    (``rmse_inliers_m``), and with ``px_per_m`` (the disparity per metre of height along the matched curves) the
    shares within 1 and 2 disparity pixels (``within_1px``, ``within_2px``)."""
    import laspy
    import numpy as np
    from osgeo import gdal

    folder = Path(scene_folder)
    tds = gdal.Open(str(folder / "truth_dsm.tif"))
    truth = tds.ReadAsArray().astype(np.float64)
    gt = tds.GetGeoTransform()
    flags = gdal.Open(str(folder / "visibility.tif")).ReadAsArray().astype(np.uint8)
    f = max(1, int(round(cell_m / gt[1])))
    rows, cols = truth.shape[0] // f, truth.shape[1] // f

    def block_majority(mask):
        m = mask[:rows * f, :cols * f].reshape(rows, f, cols, f).sum(axis=(1, 3))
        return 2 * m > f * f

    inner = block_majority((flags & 16) > 0)
    joint = inner & block_majority(((flags & 1) > 0) & ((flags & 2) > 0) & ((flags & 4) == 0))
    roof = inner & block_majority((flags & 8) > 0)
    las = laspy.read(str(las_path))
    j = np.floor((np.asarray(las.x) - gt[0]) / gt[1]).astype(np.int64)
    i = np.floor((np.asarray(las.y) - gt[3]) / gt[5]).astype(np.int64)
    ok = (i >= 0) & (j >= 0) & (i < rows * f) & (j < cols * f)
    i, j = i[ok], j[ok]
    dz = np.abs(np.asarray(las.z)[ok] - truth[i, j])
    bi, bj = i // f, j // f
    in_area = inner[bi, bj]
    good = np.zeros((rows, cols), bool)
    good[bi[dz <= tolerance_m], bj[dz <= tolerance_m]] = True
    good &= inner

    def share(mask):
        return float(good[mask].sum() / max(int(mask.sum()), 1))

    dz_in = dz[in_area]
    n_in = max(dz_in.size, 1)
    inliers = dz_in[dz_in <= outlier_m]
    extra = {"outliers": float((dz_in > outlier_m).sum() / n_in),
             "rmse_inliers_m": float(np.sqrt(np.mean(inliers ** 2))) if inliers.size else float("nan")}
    if px_per_m:
        extra["within_1px"] = float((dz_in * px_per_m <= 1.0).sum() / n_in)
        extra["within_2px"] = float((dz_in * px_per_m <= 2.0).sum() / n_in)

    return {"points": int(in_area.sum()), "median_abs_dz_m": float(np.median(dz[in_area])) if in_area.any() else
            float("nan"), "area": share(inner), "joint": share(joint), "roof": share(roof),
            "joint_of_area": float(joint.sum() / max(int(inner.sum()), 1)),
            "roof_of_area": float(roof.sum() / max(int(inner.sum()), 1)), "cell_m": f * gt[1], **extra}
