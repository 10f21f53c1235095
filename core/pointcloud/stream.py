"""The point cloud's files written tile by tile, as the tiles of a sweep come: memory for a tile, not the scene.

:class:`TileWriter` takes each tile's heights (:func:`core.matching.tiles.run_sweep`'s ``on_tile``) and

* appends its points to the LAS / LAZ (after every tile the file is a complete cloud of the points so far,
  which a reader opens while the run goes on: :class:`core.io.las.LasStream`);
* writes its part of the height map in reference geometry into a GeoTIFF by a GDAL window;
* appends its points to the GeoPackage layer (:class:`core.io.gpkg.GpkgPointStream`; only a float32 box per
  point is kept, for the R-tree built at the end);
* spills each point's DSM cell and height to a scratch file per band of DSM rows, from which :meth:`close`
  writes the DSM band by band (median per cell, exactly what :func:`.export.rasterise_dsm` gives for the whole
  cloud, holes filled band by band with a margin that makes it exact too);
* keeps the summary's figures as it goes (counts, bounds, a 1 cm histogram of z for its quantiles).

Every file is written under a temporary name (:class:`core.io.outputs.OutputSet`) and renamed by
:meth:`close`; :meth:`abort` (a cancel, an error) removes them and the scratch folder.

Two things are fixed before the first tile, where the whole-cloud writer took them from all points: the CRS
(the UTM zone of the window's centre, where none is given: the same zone as the median point's but for a scene
across a zone border) and the LAS intensity stretch (the 0.5-99.5 % percentiles of the reference grey values
over the window, sampled on at most a million grid pixels, where the whole-cloud writer used the matched
points' values).  The DSM's default cell size is the grid's ground sampling at the middle of the height range
(rounded up to 0.1 m), where the whole-cloud writer took the median height.
"""

from __future__ import annotations

import math
import shutil
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..io.gpkg import GpkgPointStream
from ..io.las import LasStream
from ..io.outputs import OutputSet, partial_marker
from ..io.raster import create_geotiff
from ..vertical import check_datum
from .export import (
    DSM_NODATA,
    INTENSITY_PERCENTILES,
    MAX_DSM_CELLS,
    SUMMARY_QUANTILES,
    _fill_small_holes,
    _grid_median,
    _raster_crs,
    dsm_metadata,
    height_map_georeference,
    points_from_heights,
    stretch_between,
    utm_crs,
)

__all__ = ["DSM_BAND_ROWS", "TileWriter", "intensity_range", "scene_crs"]

#: DSM rows per scratch band: the DSM is made band by band (its memory: a band's points and cells)
DSM_BAND_ROWS = 256
#: grid pixels sampled for the LAS intensity stretch (every k-th row and column)
INTENSITY_SAMPLES = 1_000_000
#: bin width (m) of the z histogram behind the summary's quantiles
QUANTILE_BIN_M = 0.01
#: the geoid's undulation stays within this (m) of the ellipsoid: the z histogram's margin beyond the heights
_GEOID_MARGIN_M = 150.0
_CELL = np.dtype([("c", "<i8"), ("r", "<i8"), ("z", "<f8")])
_ATTRIBUTES = ("cost", "reference_intensity", "target_intensity")


def _centre(plan) -> tuple[float, float, float]:
    g = plan.grid
    return float(g.cols(g.width / 2 - 0.5)), float(g.rows(g.height / 2 - 0.5)), \
        0.5 * (plan.height_range.h_min + plan.height_range.h_max)


def scene_crs(model, plan):
    """The UTM zone of the window's centre at the middle of the height range."""
    c, r, h = _centre(plan)
    lon, lat = model.localise(np.array([c]), np.array([r]), np.array([h]))
    return utm_crs(float(lon[0]), float(lat[0]))


def intensity_range(plan, percentiles: tuple[float, float] = INTENSITY_PERCENTILES) -> tuple[float, float]:
    """The percentiles (0.5 %, 99.5 % by default) of the reference's grey values on the run's grid, from every
    k-th row and column (at most :data:`INTENSITY_SAMPLES` pixels), read in strips of about 256 rows; (0, 0)
    where none."""
    from ..matching.sweep import read_grid_image

    g = plan.grid
    job = plan.jobs[0]
    k = max(1, int(math.ceil(math.sqrt(g.width * g.height / INTENSITY_SAMPLES))))
    strip = k * max(1, 256 // k)
    parts = [read_grid_image(job.reference_path, job.reference_band,
                             g.sub(i, 0, min(strip, g.height - i), g.width))[::k, ::k].ravel()
             for i in range(0, g.height, strip)]
    values = np.concatenate(parts) if parts else np.zeros(0, np.float32)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return 0.0, 0.0
    lo, hi = np.percentile(values.astype(np.float64), percentiles)
    return float(lo), float(hi)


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


class _DsmCells:
    """Each point's DSM cell (column, row of the cell grid aligned to multiples of the resolution) and z, spilled
    to one scratch file per band of :data:`DSM_BAND_ROWS` cell rows."""

    def __init__(self, folder: Path, resolution: float):
        self.folder, self.res = folder, float(resolution)
        self.bands: set[int] = set()
        self.c_lo = self.r_lo = np.iinfo(np.int64).max
        self.c_hi = self.r_hi = np.iinfo(np.int64).min

    def add(self, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> None:
        ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
        if not ok.any():
            return
        rec = np.empty(int(ok.sum()), _CELL)
        rec["c"] = np.floor(x[ok] / self.res).astype(np.int64)
        rec["r"] = np.floor(y[ok] / self.res).astype(np.int64)
        rec["z"] = z[ok]
        self.c_lo, self.c_hi = min(self.c_lo, int(rec["c"].min())), max(self.c_hi, int(rec["c"].max()))
        self.r_lo, self.r_hi = min(self.r_lo, int(rec["r"].min())), max(self.r_hi, int(rec["r"].max()))
        band = rec["r"] // DSM_BAND_ROWS
        order = np.argsort(band, kind="stable")
        rec, band = rec[order], band[order]
        starts = np.flatnonzero(np.r_[True, band[1:] != band[:-1]])
        ends = np.r_[starts[1:], band.size]
        for a, b in zip(starts, ends):
            k = int(band[a])
            with open(self.folder / f"band_{k}.cells", "ab") as f:
                rec[a:b].tofile(f)
            self.bands.add(k)

    @property
    def empty(self) -> bool:
        return not self.bands

    def shape(self) -> tuple[int, int]:
        return self.r_hi - self.r_lo + 1, self.c_hi - self.c_lo + 1

    def geotransform(self) -> tuple:
        return (self.c_lo * self.res, self.res, 0.0, (self.r_hi + 1) * self.res, 0.0, -self.res)

    def medians(self):
        """(first DSM row, float32 rows of medians, NaN where empty) band by band, from the top (north) down."""
        rows, cols = self.shape()
        top = self.r_hi + 1  # exclusive upper cell row
        for k in range(self.r_hi // DSM_BAND_ROWS, self.r_lo // DSM_BAND_ROWS - 1, -1):
            lo, hi = max(k * DSM_BAND_ROWS, self.r_lo), min((k + 1) * DSM_BAND_ROWS, top)
            n = hi - lo
            path = self.folder / f"band_{k}.cells"
            if k in self.bands:
                rec = np.fromfile(path, _CELL)
                cell = (hi - 1 - rec["r"]) * cols + (rec["c"] - self.c_lo)
                med, _ = _grid_median(cell, rec["z"], n * cols)
                del rec, cell
                path.unlink()
                yield top - hi, med.reshape(n, cols).astype(np.float32)
            else:
                yield top - hi, np.full((n, cols), np.nan, np.float32)


class TileWriter:
    """The outputs of a sweep written tile by tile (see the module's text).

    Args:
        plan: the :class:`core.matching.tiles.SweepPlan` whose tiles come.
        outputs: a :class:`.pipeline.PointCloudOutputs`: the files to write (None: not written).
        model: the reference sensor model (localises the grid pixels).
        crs: the points' CRS; None: :func:`scene_crs`.
        vertical: the datum of z in the LAS, DSM and GeoPackage ("ellipsoid", "egm96", "egm2008").
        dsm_resolution: DSM cell size (CRS units); None: the grid's ground sampling (see the module's text).
        fill_holes: DSM holes of at most this many cells are filled (0: none).
        metadata: extra metadata of the rasters (``SARSTEREO_...``).
    """

    def __init__(self, plan, outputs, model, *, crs=None, vertical: str = "ellipsoid", dsm_resolution=None,
                 fill_holes: int = 0, metadata: Mapping[str, str] | None = None):
        from ..rpc.model import Rpc

        self.plan, self.model = plan, model
        self.vertical = check_datum(vertical, "the outputs")
        self.crs = scene_crs(model, plan) if crs is None else crs
        self.metadata = dict(metadata or {})
        self.fill_holes = int(fill_holes)
        if self.fill_holes < 0:
            raise InputError(f"fill_holes={fill_holes} is negative.", "Give 0 (no filling) or a hole size in cells.")
        self.seconds = 0.0
        self.count = 0
        self._files: dict[str, str] = {}
        self._outs = OutputSet()
        self._las = self._gpkg = self._height = self._cells = None
        self._scratch = None
        h0, step, nh = plan.heights.h0, plan.heights.step, plan.heights.n
        self._z0 = h0 - step - _GEOID_MARGIN_M
        self._hist = np.zeros(int(math.ceil(((nh + 1) * step + 2 * _GEOID_MARGIN_M) / QUANTILE_BIN_M)) + 2, np.int64)
        self._z_min, self._z_max, self._z_sum = math.inf, -math.inf, 0.0
        self._xy = [math.inf, math.inf, -math.inf, -math.inf]
        self._lonlat = [math.inf, math.inf, -math.inf, -math.inf]
        try:
            probe = points_from_heights(model, np.full((1, 1), np.nan), crs=self.crs, vertical=self.vertical,
                                        allow_empty=True)
            self.crs = probe.crs
            self.crs_with_heights = probe.crs_with_heights
            if outputs.las:
                if not self.crs.is_projected:
                    raise InputError(f"The points are in {self.crs.name}, not a projected CRS; LAS coordinates "
                                     "are stored to 1 mm here.", "Make the points in a projected CRS (the default "
                                     "UTM zone).")
                self._lo_hi = intensity_range(plan)
                x0, y0 = self._centre_xy()
                tmp = self._add(outputs.las, "las")
                self._las = LasStream(tmp, self.crs_with_heights,
                                      (math.floor(x0), math.floor(y0), math.floor(plan.height_range.h_min)),
                                      extra=("cost", "target_intensity"))
            if outputs.points:
                tmp = self._add(outputs.points, "points")
                columns = {"col": np.float64, "row": np.float64, **{a: np.float32 for a in _ATTRIBUTES}}
                self._gpkg = GpkgPointStream(tmp, _raster_crs(self.crs, self.vertical), columns)
            if outputs.height:
                tmp = self._add(outputs.height, "height")
                g = plan.grid
                rpc, md = height_map_georeference(g.shape, (g.col0, g.row0), model if isinstance(model, Rpc) else
                                                  None, g.step, self.metadata)
                self._height = create_geotiff(tmp, g.width, g.height, np.float32, nodata=DSM_NODATA, metadata=md,
                                              rpc=rpc, description="height")
            if outputs.dsm:
                self._dsm_path = self._add(outputs.dsm, "dsm")
                if dsm_resolution is None:
                    gsd = ground_sampling(model, plan.grid, _centre(plan)[2], self.crs)
                    dsm_resolution = max(0.1, math.ceil(gsd * 10.0) / 10.0)
                res = float(dsm_resolution)
                if not (math.isfinite(res) and res > 0):
                    raise InputError(f"The DSM resolution {dsm_resolution} is not a positive number.",
                                     "Give the cell size in the points' CRS units (m for UTM).")
                # beside the DSM (the same disk), under a name that is no sidecar of it
                self._scratch = Path(tempfile.mkdtemp(prefix="sarstereo" + partial_marker() + "dsm-cells-",
                                                      dir=Path(self._dsm_path).parent))
                self._cells = _DsmCells(self._scratch, res)
        except BaseException:
            self.abort()
            raise

    def _add(self, path: str, key: str) -> str:
        tmp = str(self._outs.add(path))
        self._files[key] = str(path)
        return tmp

    def _centre_xy(self) -> tuple[float, float]:
        import pyproj

        c, r, h = _centre(self.plan)
        lon, lat = self.model.localise(np.array([c]), np.array([r]), np.array([h]))
        x, y = pyproj.Transformer.from_crs("EPSG:4326", self.crs, always_xy=True).transform(lon[0], lat[0])
        return float(x), float(y)

    # --- per tile ------------------------------------------------------------------------------------------
    def add(self, job, result, origin: tuple[int, int]) -> None:
        """Write one tile's own part: ``result`` a :class:`core.matching.sweep.TileResult`, ``origin`` (gi, gj)
        of its part on the run's grid."""
        t0 = time.perf_counter()
        gi, gj = (int(v) for v in origin)
        hh, ww = result.height.shape
        if self._height is not None:
            out = np.where(np.isfinite(result.height), result.height, np.float32(DSM_NODATA)).astype(np.float32)
            self._height.GetRasterBand(1).WriteArray(out, gj, gi)
        sub = self.plan.grid.sub(gi, gj, hh, ww)
        cols = np.broadcast_to(sub.cols()[None, :], (hh, ww))
        rows = np.broadcast_to(sub.rows()[:, None], (hh, ww))
        attrs = dict(zip(_ATTRIBUTES, (result.cost, result.reference, result.target)))
        pts = points_from_heights(self.model, result.height, crs=self.crs, attributes=attrs, pixel_cols=cols,
                                  pixel_rows=rows, on_failure="drop", vertical=self.vertical, allow_empty=True)
        if len(pts):
            self._take(pts)
        self.seconds += time.perf_counter() - t0

    def _take(self, pts) -> None:
        if self._las is not None:
            self._las.append(pts.x, pts.y, pts.z, stretch_between(pts.attributes["reference_intensity"],
                                                                  *self._lo_hi),
                             {k: pts.attributes[k] for k in ("cost", "target_intensity")})
        if self._gpkg is not None:
            self._gpkg.append(pts.x, pts.y, pts.z, {"col": pts.col, "row": pts.row, **pts.attributes})
        if self._cells is not None:
            self._cells.add(pts.x, pts.y, pts.z)
        self.count += len(pts)
        z = pts.z
        self._z_min, self._z_max = min(self._z_min, float(z.min())), max(self._z_max, float(z.max()))
        self._z_sum += float(z.sum())
        k = np.clip(np.floor((z - self._z0) / QUANTILE_BIN_M).astype(np.int64), 0, self._hist.size - 1)
        self._hist += np.bincount(k, minlength=self._hist.size)
        for box, (a, b) in ((self._xy, (pts.x, pts.y)), (self._lonlat, (pts.lon, pts.lat))):
            box[:] = [min(box[0], float(a.min())), min(box[1], float(b.min())), max(box[2], float(a.max())),
                      max(box[3], float(b.max()))]

    # --- the end ---------------------------------------------------------------------------------------------
    def _quantiles(self) -> dict:
        """The z quantiles (m, to half a histogram bin: 5 mm) at the ranks numpy's percentile interpolates."""
        cum = np.cumsum(self._hist)
        out = {}
        for q in SUMMARY_QUANTILES:
            rank = q / 100.0 * (self.count - 1)
            k = int(np.searchsorted(cum, math.floor(rank) + 1))
            value = self._z0 + (k + 0.5) * QUANTILE_BIN_M
            out[f"p{q}"] = float(min(max(value, self._z_min), self._z_max))
        return out

    def summary(self) -> dict:
        """Plain numbers about the cloud written (the keys of :func:`.export.point_cloud_summary`)."""
        n = self.count
        out = {"count": n, "crs": self.crs.name, "epsg": self.crs.to_epsg(), "attributes": list(_ATTRIBUTES),
               "vertical_datum": self.vertical, "bounds": None, "lonlat_bounds": None, "z_min": None, "z_max": None,
               "z_mean": None, "z_quantiles": {f"p{q}": None for q in SUMMARY_QUANTILES}}
        if n:
            out.update(bounds=tuple(self._xy), lonlat_bounds=tuple(self._lonlat), z_min=self._z_min,
                       z_max=self._z_max, z_mean=self._z_sum / n, z_quantiles=self._quantiles())
        return out

    def close(self) -> dict:
        """Finish every file (the DSM made here, band by band) and give them their names.

        Returns:
            {"las" / "dsm" / "height" / "points": path written} and, with a DSM, "dsm_resolution" and
            "dsm_filled_fraction".
        """
        t0 = time.perf_counter()
        info: dict = {}
        try:
            if self._height is not None:
                self._height.FlushCache()
                self._height = None
            if self._gpkg is not None:
                self._gpkg.close()
                self._gpkg = None
            if self._cells is not None:
                info.update(self._write_dsm())
            self._remove_scratch()
            self._outs.commit()
        except BaseException:
            self.abort()
            raise
        self.seconds += time.perf_counter() - t0
        return {**self._files, **info}

    def _write_dsm(self) -> dict:
        cells = self._cells
        if cells.empty:
            raise InputError("There is no point to grid into a DSM.", "Check the matching result.")
        rows, cols = cells.shape()
        if rows * cols > MAX_DSM_CELLS:
            raise InputError(f"A DSM of {cols} x {rows} cells at {cells.res} is too large.",
                             "Choose a coarser resolution or smaller bounds.")
        md = dsm_metadata(self.vertical, self.metadata)
        crs = _raster_crs(self.crs, self.vertical).to_wkt()
        ds = create_geotiff(self._dsm_path, cols, rows, np.float32, geotransform=cells.geotransform(), crs=crs,
                            nodata=DSM_NODATA, metadata=md, description="height")
        filled = 0
        if self.fill_holes:
            # the medians into a scratch raster first; then each band filled with a margin of fill_holes + 1 rows,
            # which holds every hole of at most fill_holes cells that touches the band, and its neighbours
            scratch = create_geotiff(self._scratch / "medians.tif", cols, rows, np.float32, compress="NONE")
            for r0, block in cells.medians():
                scratch.GetRasterBand(1).WriteArray(block, 0, r0)
            margin = self.fill_holes + 1
            for r0 in range(0, rows, DSM_BAND_ROWS):
                r1 = min(r0 + DSM_BAND_ROWS, rows)
                a, b = max(0, r0 - margin), min(rows, r1 + margin)
                window = scratch.GetRasterBand(1).ReadAsArray(0, a, cols, b - a)
                block = _fill_small_holes(window, self.fill_holes)[r0 - a:r1 - a]
                filled += int(np.isfinite(block).sum())
                ds.GetRasterBand(1).WriteArray(np.where(np.isfinite(block), block, np.float32(DSM_NODATA)), 0, r0)
            scratch = None
        else:
            for r0, block in cells.medians():
                filled += int(np.isfinite(block).sum())
                ds.GetRasterBand(1).WriteArray(np.where(np.isfinite(block), block, np.float32(DSM_NODATA)), 0, r0)
        ds.FlushCache()
        ds = None
        return {"dsm_resolution": cells.res, "dsm_filled_fraction": filled / float(rows * cols)}

    def _remove_scratch(self) -> None:
        if self._scratch is not None:
            shutil.rmtree(self._scratch, ignore_errors=True)
            self._scratch = None

    def abort(self) -> None:
        """Remove every file begun (a cancel or an error)."""
        if self._gpkg is not None:
            self._gpkg.abort()
            self._gpkg = None
        self._height = None
        self._las = None
        self._remove_scratch()
        self._outs.discard()
