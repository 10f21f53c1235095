"""From a planned height sweep to files: the run behind ``sarstereo:sgmpointcloud``.

:func:`sgm_point_cloud` runs the tiles of a :class:`core.matching.tiles.SweepPlan` and hands each, as it
comes, to a :class:`.stream.TileWriter`, which turns every valid grid pixel with its height into a point
(through the reference sensor model, exact in the original geometry also on a resampled grid) and writes what
was asked tile by tile: LAS 1.4 (or LAZ), a DSM GeoTIFF, the height map in reference geometry, a GeoPackage
PointZ layer.  No array of the whole scene is held: memory follows the tile.  Each file is written under a
temporary name and renamed when the run is complete, so a cancelled or failed run leaves no half-written file.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from ..errors import InputError
from ..progress import SubProgress, check_cancelled, ensure_progress
from .stream import TileWriter, ground_sampling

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
    """What a run made: the sweep's per-tile statistics (:class:`core.matching.tiles.SweepResult` without its
    mosaics), the files and plain figures."""

    sweep: object
    files: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)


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
    from ..matching.tiles import run_sweep
    from ..rpc.model import Rpc
    from ..vertical import check_datum, geoid_transformer

    vertical_datum = check_datum(vertical_datum, "the outputs")
    geoid_transformer(vertical_datum, False, "from ellipsoidal heights")  # a missing grid: before the matching
    progress = ensure_progress(progress)
    t0 = time.perf_counter()
    job = plan.jobs[0]
    ref = job.reference_model if job.reference_model is not None else \
        Rpc.from_gdal_metadata(job.reference_rpc, source=job.reference_path)
    meta = {"SARSTEREO_REFERENCE": job.reference_path, "SARSTEREO_TARGET": job.target_path,
            "SARSTEREO_COST": plan.params.cost}
    writer = TileWriter(plan, outputs, ref, crs=crs, vertical=vertical_datum, dsm_resolution=dsm_resolution,
                        fill_holes=fill_holes, metadata=meta)
    try:
        sweep = run_sweep(plan, SubProgress(progress, 0.0, 0.97), scheduler=scheduler, on_tile=writer.add)
        check_cancelled(progress)
        if writer.count == 0:
            _nothing_matched(sweep)
        files = writer.close()
    except BaseException:
        writer.abort()
        raise
    progress(1.0)
    t_total = time.perf_counter() - t0
    summary = writer.summary()
    summary.update({
        "valid_fraction": sweep.valid_fraction,
        "range_end_fraction": sweep.range_ends()[0], "range_end_expected": sweep.range_ends()[1],
        "range_missed": sweep.range_missed(),
        "grid": (plan.grid.width, plan.grid.height, plan.grid.step),
        "hypotheses": plan.heights.n, "height_step_m": plan.heights.step,
        "height_range_m": (plan.height_range.h_min, plan.height_range.h_max),
        "tiles": plan.n_tiles, "tile_size": plan.tile_size, "overlap": plan.overlap,
        "memory_estimate_mb": plan.memory_mb, "match_seconds": t_total - writer.seconds,
        "write_seconds": writer.seconds, "total_seconds": t_total,
        "interpolation_error_px": max((max(s.get("interpolation_error_px", [0.0])) for s in sweep.tile_stats),
                                      default=0.0),
        "dsm_resolution": files.pop("dsm_resolution", None),
        "dsm_filled_fraction": files.pop("dsm_filled_fraction", None),
    })
    return PointCloudRun(sweep, files, summary)


def _nothing_matched(sweep) -> None:
    """The InputError of a run without a single point: which image had no data, or that nothing matched."""
    for name, key in (("reference", "seen"), ("target", "target_seen")):
        if sweep.tile_stats and sum(s.get(key, 0) for s in sweep.tile_stats) == 0:
            raise InputError(f"The {name} image has no valid pixel over the window: every pixel there is no-data "
                             "or NaN, so nothing could be matched.",
                             "Give an image with data there (check its no-data value), or choose a window or "
                             "area that the image covers.")
    raise InputError("The matching found no valid height in the window.",
                     "Check that the two images show the same area over the height range; try another cost "
                     "(COST=mi for very different radiometry), LR_THRESHOLD or a larger window.")
