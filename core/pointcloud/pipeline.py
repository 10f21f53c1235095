"""From a planned height sweep to files: the run behind ``sarstereo:sgmpointcloud``.

:func:`sgm_point_cloud` runs the tiles of a :class:`core.matching.tiles.SweepPlan`, turns every valid grid
pixel with its height into a point (through the reference RPC, exact in the original geometry also on a
resampled grid), and writes what was asked: LAS 1.4, a DSM GeoTIFF, the height map in reference geometry, a
GeoPackage PointZ layer.  Everything is computed before the first file is written; each file is written
under a temporary name and renamed when complete, so a cancelled or failed run leaves no half-written file.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..progress import SubProgress, check_cancelled, ensure_progress
from .export import (
    point_cloud_summary,
    points_from_heights,
    rasterise_dsm,
    write_dsm,
    write_height_map,
    write_las,
    write_points_gpkg,
)

__all__ = ["PointCloudOutputs", "PointCloudRun", "ground_sampling", "sgm_point_cloud"]


@dataclass
class PointCloudOutputs:
    """Where to write (None: not written)."""

    las: str | None = None
    dsm: str | None = None
    height: str | None = None
    points: str | None = None


@dataclass
class PointCloudRun:
    """What a run made: the sweep's mosaic, the points, the DSM, the files and plain figures."""

    sweep: object
    points: object
    dsm: object | None
    files: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)


def ground_sampling(model, grid, h: float, crs) -> float:
    """Ground distance (CRS units) between neighbouring grid pixels at the grid's centre and height h
    (the larger of the column and row spacing)."""
    import pyproj

    c = grid.cols(grid.width / 2 - 0.5)
    r = grid.rows(grid.height / 2 - 0.5)
    cols = np.array([c, c + grid.step, c])
    rows = np.array([r, r, r + grid.step])
    lon, lat = model.localise(cols, rows, np.full(3, h))
    x, y = pyproj.Transformer.from_crs("EPSG:4326", crs, always_xy=True).transform(lon, lat)
    return float(max(math.hypot(x[1] - x[0], y[1] - y[0]), math.hypot(x[2] - x[0], y[2] - y[0])))


def sgm_point_cloud(plan, outputs: PointCloudOutputs, *, crs=None, dsm_resolution: float | None = None,
                    fill_holes: int = 0, scheduler=None, progress=None,
                    vertical_datum: str = "ellipsoid") -> PointCloudRun:
    """Match, make the points, write the outputs.

    Args:
        plan: a :class:`core.matching.tiles.SweepPlan` (:func:`core.matching.tiles.plan_sweep`).
        outputs: the files to write.
        crs: the points' CRS (anything pyproj takes); None: the scene's UTM zone.
        dsm_resolution: DSM cell size in the CRS's units; None: the ground sampling of the matching grid
            (rounded up to 0.1 m).
        fill_holes: DSM holes of at most this many cells are filled (0: none).
        scheduler: a Dask scheduler address or client for the tiles (None: in this process).
        vertical_datum: the heights of the LAS, the DSM and the GeoPackage: "ellipsoid" (default, WGS84
            ellipsoidal, what the matching gives), "egm96" or "egm2008" (geoid heights through PROJ's grid; the
            files' CRSs say so).  The height map in reference geometry stays ellipsoidal (its RPC's heights).
    """
    from ..vertical import check_datum, geoid_transformer

    vertical_datum = check_datum(vertical_datum, "the outputs")
    geoid_transformer(vertical_datum, False, "from ellipsoidal heights")  # a missing grid: before the matching
    from ..matching.tiles import run_sweep
    from ..rpc.model import Rpc

    progress = ensure_progress(progress)
    t0 = time.perf_counter()
    sweep = run_sweep(plan, SubProgress(progress, 0.0, 0.9), scheduler=scheduler)
    t_match = time.perf_counter() - t0
    check_cancelled(progress)
    job = plan.jobs[0]
    ref = job.reference_model if job.reference_model is not None else \
        Rpc.from_gdal_metadata(job.reference_rpc, source=job.reference_path)
    if not np.isfinite(sweep.height).any():
        for name, values in (("reference", sweep.reference), ("target", sweep.target)):
            if values is not None and not np.isfinite(np.asarray(values, np.float64)).any():
                raise InputError(f"The {name} image has no valid pixel over the window: every pixel there is no-data "
                                 "or NaN, so nothing could be matched.",
                                 "Give an image with data there (check its no-data value), or choose a window or "
                                 "area that the image covers.")
        raise InputError("The matching found no valid height in the window.",
                         "Check that the two images show the same area over the height range; try another cost "
                         "(COST=mi for very different radiometry), LR_THRESHOLD or a larger window.")
    cols, rows = sweep.pixel_positions()
    attrs = {"cost": sweep.cost, "reference_intensity": sweep.reference, "target_intensity": sweep.target}
    points = points_from_heights(ref, sweep.height, crs=crs, attributes=attrs, pixel_cols=cols, pixel_rows=rows,
                                 on_failure="drop", vertical=vertical_datum)
    progress(0.93)
    check_cancelled(progress)
    dsm = None
    if outputs.dsm:
        if dsm_resolution is None:
            gsd = ground_sampling(ref, plan.grid, float(np.nanmedian(sweep.height)), points.crs)
            dsm_resolution = max(0.1, math.ceil(gsd * 10.0) / 10.0)
        dsm = rasterise_dsm(points, float(dsm_resolution), fill_holes=int(fill_holes))
    progress(0.96)
    check_cancelled(progress)
    files = {}
    meta = {"SARSTEREO_REFERENCE": plan.jobs[0].reference_path, "SARSTEREO_TARGET": plan.jobs[0].target_path,
            "SARSTEREO_COST": plan.params.cost}
    if outputs.las:
        files["las"] = str(write_las(outputs.las, points, intensity="reference_intensity",
                                     extra=["cost", "target_intensity"]))
    if outputs.dsm:
        files["dsm"] = str(write_dsm(outputs.dsm, dsm, metadata=meta))
    if outputs.height:
        files["height"] = str(write_height_map(outputs.height, sweep.height, window=(plan.grid.col0, plan.grid.row0),
                                               reference_rpc=ref if isinstance(ref, Rpc) else None, metadata=meta,
                                               step=plan.grid.step))
    if outputs.points:
        files["points"] = str(write_points_gpkg(outputs.points, points))
    progress(1.0)
    summary = point_cloud_summary(points)
    summary.update({
        "valid_fraction": sweep.valid_fraction,
        "range_end_fraction": sweep.range_ends()[0], "range_end_expected": sweep.range_ends()[1],
        "range_missed": sweep.range_missed(),
        "grid": (plan.grid.width, plan.grid.height, plan.grid.step),
        "hypotheses": plan.heights.n, "height_step_m": plan.heights.step,
        "height_range_m": (plan.height_range.h_min, plan.height_range.h_max),
        "tiles": plan.n_tiles, "tile_size": plan.tile_size, "overlap": plan.overlap,
        "memory_estimate_mb": plan.memory_mb, "match_seconds": t_match,
        "total_seconds": time.perf_counter() - t0,
        "interpolation_error_px": max((max(s.get("interpolation_error_px", [0.0])) for s in sweep.tile_stats),
                                      default=0.0),
        "dsm_resolution": None if dsm is None else dsm.resolution,
        "dsm_filled_fraction": None if dsm is None else float(np.isfinite(dsm.array).mean()),
    })
    return PointCloudRun(sweep, points, dsm, files, summary)
