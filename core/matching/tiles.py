"""Tiled height sweeps over a window of the reference image: planning, memory cap, running, mosaic.

:func:`plan_sweep` checks everything a run needs before any matching (both RPCs, the window or area, the
height range against both RPCs' validity, that the images overlap over it, that a tile fits the memory
cap) and cuts the grid into tiles with an overlap; every tile is a picklable :class:`~.sweep.TileJob`.
:func:`run_sweep` runs the tiles (in this process, or on a Dask cluster through :mod:`core.parallel`) and
puts their own parts together into one height map.

Memory: a tile of ``w x h`` grid pixels and ``n`` hypotheses holds the cost volume (uint8) and the
aggregated costs (uint16) of ``(w + 2 overlap) (h + 2 overlap) n`` cells and, for MI, the grey-level
stack (uint8); the left-right sweep runs after the reference sweep has freed its volume.  The estimate
(:func:`tile_memory_mb`) is ``BYTES_PER_CELL`` bytes per cell plus ``BASE_MB``; ``benchmarks/bench_sweep.py``
measures the real peak against it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from osgeo import gdal

from ..errors import InputError, NoOverlapError, ValidityError
from ..progress import SubProgress, check_cancelled, ensure_progress
from ..sensor import domain_note
from .sgm import Workspace
from .sweep import Grid, Heights, SweepParams, TileJob, height_step, match_tile

__all__ = ["AUTO_SETTINGS", "BASE_MB", "BYTES_PER_CELL", "DEFAULT_MEMORY_MB", "GRID_IMAGES", "HeightRange",
           "SweepPlan", "SweepResult", "grid_step_for_spacing", "is_sar_image", "lonlat_of_window", "pixel_spacing",
           "plan_sweep", "resolve_auto", "run_sweep", "tile_memory_mb", "window_from_lonlat", "with_params"]

gdal.UseExceptions()

#: default memory cap of one tile (MB)
DEFAULT_MEMORY_MB = 2048
#: bytes per (pixel x hypothesis) cell of a tile, measured with the left-right check (peak RSS over the
#: interpreter's, 300-600 px tiles of the sample scene, 172 hypotheses: 7.1-9.0 census, 11.2 MI, 13.6 weighted;
#: the whole default scene in 2 census tiles peaked at 1317 MB against an estimate of 1198 MB with 8)
BYTES_PER_CELL = {"census": 9.0, "mi": 12.0, "weighted": 14.0}
#: memory of a tile besides its cells (interpreter, GDAL caches, the target window), MB
BASE_MB = 250.0
#: smallest tile side (grid pixels) worth matching
MIN_TILE = 32
#: largest tile side (grid pixels): beyond it tiles only cost memory
MAX_TILE = 1024


@dataclass(frozen=True)
class HeightRange:
    """Height hypotheses of a run: a constant range, or per pixel a DEM height +- a margin.

    Attributes:
        h_min, h_max: the range every pixel's hypotheses lie in (m, ellipsoidal).
        dem_nodes: with a DEM: its heights (m, ellipsoidal) on a lattice every ``dem_spacing`` grid pixels
            (NaN where the line of sight misses the DEM), else None.
        margin: the +- margin around the DEM height (m).
    """

    h_min: float
    h_max: float
    dem_nodes: np.ndarray | None = None
    dem_spacing: int = 16
    margin: float = 0.0

    def bounds_on(self, grid_shape, i0: int, j0: int) -> tuple[np.ndarray, np.ndarray] | tuple[None, None]:
        """Per-pixel (low, high) heights of the sub-grid at (i0, j0) of the run's grid, or (None, None)."""
        if self.dem_nodes is None:
            return None, None
        rows, cols = grid_shape
        v = (i0 + np.arange(rows)) / self.dem_spacing
        u = (j0 + np.arange(cols)) / self.dem_spacing
        nodes = self.dem_nodes
        a = np.clip(np.floor(v).astype(int), 0, nodes.shape[0] - 2)
        b = np.clip(np.floor(u).astype(int), 0, nodes.shape[1] - 2)
        # the lowest and highest of the four surrounding nodes, so that a DEM slope is not cut off
        corners = np.stack([nodes[a][:, b], nodes[a][:, b + 1], nodes[a + 1][:, b], nodes[a + 1][:, b + 1]])
        with np.errstate(all="ignore"):
            lo = np.nanmin(corners, axis=0) - self.margin
            hi = np.nanmax(corners, axis=0) + self.margin
        missing = ~np.isfinite(lo)
        lo[missing], hi[missing] = self.h_min, self.h_max
        return (np.clip(lo, self.h_min, self.h_max).astype(np.float32),
                np.clip(hi, self.h_min, self.h_max).astype(np.float32))


@dataclass
class SweepPlan:
    """What :func:`run_sweep` runs: the grid over the window, the hypotheses, the tiles."""

    grid: Grid
    heights: Heights
    height_range: HeightRange
    params: SweepParams
    jobs: list[TileJob]
    tile_size: int
    overlap: int
    memory_mb: float
    reference_size: tuple[int, int]
    notes: list[str] = field(default_factory=list)

    @property
    def n_tiles(self) -> int:
        return len(self.jobs)


#: a height range that misses the terrain (:meth:`SweepResult.range_missed`), from the share of the heights in
#: the outer 5 % of their pixel's range at each end, against the share an even spread would put there (10 %).
#: Measured (ratios): terrain inside the range 0.00-0.35 (0.73 for census on a SAR-optical pair over a range
#: three times the relief: its many wrong heights spread evenly); range over part of the terrain 1.3-6.6 (the
#: matching piles up at the near end); range beside all of it 0.96-1.05 with 19-44 % of the pixels valid
#: (heights as noise, most of them rejected by the left-right check), against 100 % with the right range.
RANGE_PILE_UP, RANGE_NOISE, RANGE_NOISE_VALID, RANGE_END_FLOOR = 1.25, 0.9, 0.5, 0.02


@dataclass
class SweepResult:
    """The mosaic of the tiles' own parts on the run's grid: heights (m, NaN invalid), the winner's
    aggregated cost, the reference and target grey values (all None where the tiles went to a writer,
    :func:`run_sweep`'s ``on_tile``), and per-tile statistics (``seen``: pixels with a reference value,
    ``valid``: those of them with a height, ``found``: heights, ``target_seen``: pixels with a target value)."""

    grid: Grid
    height: np.ndarray | None
    cost: np.ndarray | None
    reference: np.ndarray | None
    target: np.ndarray | None
    tile_stats: list[dict]

    def _total(self, key: str) -> int:
        return int(sum(s.get(key, 0) for s in self.tile_stats))

    @property
    def n_heights(self) -> int:
        """Grid pixels with a height."""
        return self._total("found")

    @property
    def valid_fraction(self) -> float:
        """The share of the grid pixels with a reference value that got a height."""
        seen = self._total("seen")
        return self._total("valid") / seen if seen else 0.0

    def range_ends(self) -> tuple[float, float]:
        """(share of the heights within one step of an end of their pixel's range, the share an even spread
        over each range would put there): see :func:`.sweep.range_end_counts`."""
        n = self.n_heights
        if n == 0:
            return 0.0, 0.0
        near = sum(s.get("range_end_count", 0) for s in self.tile_stats)
        expected = sum(s.get("range_end_expected", 0.0) for s in self.tile_stats)
        return near / n, expected / n

    def range_missed(self) -> bool:
        """True where the heights say that the range misses the terrain: they pile up at the ends of their
        ranges (more than 1.25 x an even spread's share there), or they spread over the range as evenly as
        noise (0.9 x or more) while fewer than half of the pixels kept a height; and more than 2 % of them lie
        at the ends.  See RANGE_PILE_UP for the measured figures."""
        share, even = self.range_ends()
        if share <= RANGE_END_FLOOR or even <= 0.0:
            return False
        return share > RANGE_PILE_UP * even or (share >= RANGE_NOISE * even
                                                and self.valid_fraction < RANGE_NOISE_VALID)

    def pixel_positions(self) -> tuple[np.ndarray, np.ndarray]:
        """Reference image (col, row) of every grid pixel (GDAL pixel coordinates)."""
        cols = np.broadcast_to(self.grid.cols()[None, :], self.grid.shape)
        rows = np.broadcast_to(self.grid.rows()[:, None], self.grid.shape)
        return np.ascontiguousarray(cols), np.ascontiguousarray(rows)


def tile_memory_mb(width: int, height: int, n_hyp: int, cost: str = "census") -> float:
    """Estimated peak memory (MB) of matching one tile of width x height grid pixels (overlap included)."""
    return BASE_MB + BYTES_PER_CELL.get(cost, 14.0) * width * height * n_hyp / 2 ** 20


def _open_model(path: str, role: str, model=None):
    """(sensor model, RPC metadata or {}, raster size): the given model, or the raster's RPC."""
    if model is None:
        return open_rpc(path, role)
    from ..sensor import SensorModel

    if not isinstance(model, SensorModel):
        raise InputError(f"The {role} model {type(model).__name__} is not a sensor model (project, localise, "
                         "localise_on_dem, height_range, image_size, ground_valid).")
    ds = _open_raster(path, role)
    return model, dict(ds.GetMetadata("RPC") or {}), (ds.RasterXSize, ds.RasterYSize)


def _open_raster(path: str, role: str):
    try:
        return gdal.Open(str(path))
    except RuntimeError as exc:
        raise InputError(f"The {role} raster {path} cannot be opened: {exc}") from None


def open_rpc(path: str, role: str):
    """(RPC with the raster's image size, its RPC metadata dict, (width, height)) of a raster; InputError naming
    the ``role`` ("reference", "target") where it cannot be opened or carries no RPC."""
    from ..rpc.model import Rpc

    ds = _open_raster(path, role)
    md = ds.GetMetadata("RPC") or {}
    if not md:
        raise InputError(f"The {role} raster {path} carries no RPC.",
                         "Use the RPC VRT written by sarstereo:sarrpc or sarstereo:blockadjustment, or attach "
                         "an RPC with sarstereo:attachrpc.")
    rpc = Rpc.from_gdal_metadata(md, source=str(path))
    rpc = rpc.copy(image_size=(ds.RasterXSize, ds.RasterYSize))
    return rpc, dict(md), (ds.RasterXSize, ds.RasterYSize)


def window_from_lonlat(model, lon_min: float, lat_min: float, lon_max: float, lat_max: float, h_min: float,
                       h_max: float, n: int = 11) -> tuple[int, int, int, int]:
    """The reference window (col_off, row_off, width, height) that covers a lon/lat box at every height of
    [h_min, h_max] (its edges projected through the model), clipped to the image."""
    if not (lon_max > lon_min and lat_max > lat_min):
        raise InputError("The area of interest is empty.", "Give an extent with a positive width and height.")
    t = np.linspace(0.0, 1.0, n)
    lon = np.concatenate([lon_min + (lon_max - lon_min) * t, np.full(n, lon_max),
                          lon_min + (lon_max - lon_min) * t, np.full(n, lon_min)])
    lat = np.concatenate([np.full(n, lat_min), lat_min + (lat_max - lat_min) * t, np.full(n, lat_max),
                          lat_min + (lat_max - lat_min) * t])
    cols, rows = [], []
    for h in (h_min, h_max):
        c, r = model.project(lon, lat, np.full(lon.size, float(h)))
        cols.append(c)
        rows.append(r)
    cols, rows = np.concatenate(cols), np.concatenate(rows)
    w, hgt = model.image_size
    c0, c1 = max(0, math.floor(np.nanmin(cols))), min(w, math.ceil(np.nanmax(cols)))
    r0, r1 = max(0, math.floor(np.nanmin(rows))), min(hgt, math.ceil(np.nanmax(rows)))
    if c1 <= c0 or r1 <= r0:
        raise NoOverlapError(f"The area of interest ({lon_min:.5f}..{lon_max:.5f} E, {lat_min:.5f}..{lat_max:.5f} "
                             "N) lies outside the reference image.", "Choose an extent inside the image.")
    return int(c0), int(r0), int(c1 - c0), int(r1 - r0)


def lonlat_of_window(model, window, h: float, n: int = 11) -> tuple[float, float, float, float]:
    """(lon_min, lat_min, lon_max, lat_max) of a window's edges localised at height h."""
    c0, r0, ww, hh = window
    t = np.linspace(0.0, 1.0, n)
    cols = np.concatenate([c0 + ww * t, np.full(n, c0 + ww), c0 + ww * t, np.full(n, c0)])
    rows = np.concatenate([np.full(n, r0), r0 + hh * t, np.full(n, r0 + hh), r0 + hh * t])
    lon, lat = model.localise(cols, rows, np.full(cols.size, float(h)), on_failure="nan")
    if not (np.isfinite(lon).any() and np.isfinite(lat).any()):
        raise NoOverlapError("The window cannot be localised on the ground.", "Check the window and the heights.")
    return float(np.nanmin(lon)), float(np.nanmin(lat)), float(np.nanmax(lon)), float(np.nanmax(lat))


def pixel_spacing(model, col: float, row: float, h: float) -> tuple[float, float]:
    """Ground distance (m) between the pixel (col, row) and its right and lower neighbours at height h."""
    from ..geodesy import geodetic_to_ecef

    lon, lat = model.localise(np.array([col, col + 1.0, col]), np.array([row, row, row + 1.0]), np.full(3, h))
    xyz = np.column_stack(geodetic_to_ecef(lon, lat, np.full(3, h)))
    return float(np.linalg.norm(xyz[1] - xyz[0])), float(np.linalg.norm(xyz[2] - xyz[0]))


def grid_step_for_spacing(model, window, spacing_m: float, h: float) -> float:
    """Reference pixels per grid pixel for a matching grid of about ``spacing_m`` metres on the ground (the
    geometric mean of the reference's column and row spacing at the window's centre and height h).

    Raises:
        InputError: the spacing is finer than the reference's own pixels.
    """
    c0, r0, w, hh = window
    dc, dr = pixel_spacing(model, c0 + w / 2.0, r0 + hh / 2.0, h)
    own = math.sqrt(dc * dr)
    if not (math.isfinite(spacing_m) and spacing_m > 0):
        raise InputError(f"The grid spacing {spacing_m} m is not positive.", "Give the spacing in metres, or 0.")
    if spacing_m < own * 0.999:
        raise InputError(f"The grid spacing {spacing_m:g} m is finer than the reference's pixels ({dc:.2f} x "
                         f"{dr:.2f} m on the ground).", "Give 0 to match on the image's own pixels, or a coarser "
                         "spacing.")
    return spacing_m / own


def _check_window(window, size) -> tuple[int, int, int, int]:
    w, h = size
    if window is None:
        return 0, 0, int(w), int(h)
    try:
        c0, r0, ww, hh = (int(round(float(v))) for v in window)
    except (TypeError, ValueError):
        raise InputError(f"The window {window!r} is not col_off,row_off,width,height.",
                         "Give four numbers in reference pixels, e.g. 100,200,512,512.") from None
    if ww <= 0 or hh <= 0:
        raise InputError(f"The window {c0},{r0},{ww},{hh} is empty.", "Give a positive width and height.")
    x0, y0 = max(0, c0), max(0, r0)
    x1, y1 = min(w, c0 + ww), min(h, r0 + hh)
    if x1 <= x0 or y1 <= y0:
        raise NoOverlapError(f"The window {c0},{r0},{ww},{hh} lies outside the reference image of {w} x {h} px.",
                             "Give a window inside the image.")
    return x0, y0, x1 - x0, y1 - y0


def _overlap_fraction(ref, tgt, grid: Grid, h_min: float, h_max: float, n: int = 15) -> float:
    cj = np.linspace(0, grid.width - 1, n)
    ci = np.linspace(0, grid.height - 1, n)
    jj, ii = np.meshgrid(cj, ci)
    cols, rows = grid.cols(jj.ravel()), grid.rows(ii.ravel())
    w, h = tgt.image_size
    inside = np.zeros(cols.size, bool)
    for height in (h_min, 0.5 * (h_min + h_max), h_max):
        hh = np.full(cols.size, height)
        lon, lat = ref.localise(cols, rows, hh, on_failure="nan")
        ok = np.isfinite(lon) & np.isfinite(lat)
        if ok.any():
            tc, tr = tgt.project(lon[ok], lat[ok], hh[ok])
            ins = np.zeros(cols.size, bool)
            ins[ok] = (tc >= 0) & (tc <= w) & (tr >= 0) & (tr <= h)
            inside |= ins
    return float(inside.mean())


def _dem_range(ref, grid: Grid, dem, margin: float, spacing: int) -> HeightRange:
    ni = -(-grid.height // spacing) + 1
    nj = -(-grid.width // spacing) + 1
    jj, ii = np.meshgrid(np.minimum(np.arange(nj) * spacing, grid.width), np.minimum(np.arange(ni) * spacing,
                                                                                     grid.height))
    cols = grid.col0 + jj * grid.step
    rows = grid.row0 + ii * grid.step
    _, _, h = ref.localise_on_dem(cols.ravel(), rows.ravel(), dem, on_failure="nan")
    nodes = np.asarray(h, np.float64).reshape(ni, nj)
    if not np.isfinite(nodes).any():
        raise NoOverlapError("The DEM does not cover the reference window: no line of sight meets it.",
                             "Use a DEM of the image's area, or give HEIGHT_MIN and HEIGHT_MAX instead.")
    lo = float(np.nanmin(nodes)) - margin
    hi = float(np.nanmax(nodes)) + margin
    return HeightRange(lo, hi, nodes, spacing, float(margin))


#: whose pixels the sweep matches (:func:`plan_sweep`)
GRID_IMAGES = ("reference", "target", "auto")
#: what the cost "auto" chooses, where the parameters leave it open (None): for a pair with a SAR image, and for
#: others.  Measured on the simulated default scenes (seeds 19 and 42, 1 and 4 looks; on the optical image's
#: pixels, benchmarks/bench_costs.py) and the Pleiades pair: README, "Which cost when"
AUTO_SETTINGS = {
    "sar": {"cost": "mi", "levels": 3, "p1": 30, "p2": 192, "lr_threshold": 1.0},
    "optical": {"cost": "census", "levels": 1, "lr_threshold": 1.0},
}


def resolve_auto(params: SweepParams, sar_pair: bool) -> tuple[SweepParams, str | None]:
    """The parameters with the cost "auto" and the open (None) levels and left-right threshold filled in (see
    :data:`AUTO_SETTINGS`; P1 and P2 too where "auto" chose MI and they are open), and a note of what was chosen
    (None where nothing was)."""
    if params.cost != "auto":
        return replace(params, levels=1 if params.levels is None else params.levels,
                       lr_threshold=1.0 if params.lr_threshold is None else params.lr_threshold), None
    kind = "sar" if sar_pair else "optical"
    chosen = {k: v for k, v in AUTO_SETTINGS[kind].items() if k == "cost" or getattr(params, k) is None}
    params = replace(params, **chosen)
    return params, ("COST=auto, a pair with a SAR image: " if sar_pair else "COST=auto, an optical pair: ") + \
        ", ".join(f"{k} {v}" for k, v in chosen.items())


def is_sar_image(path: str, model=None) -> bool:
    """True for a SAR image: a rigorous SAR model given for it, or a raster that :func:`core.io.stretch.sar_evidence`
    takes for SAR (an RPC fitted by ``sarstereo:sarrpc``, complex pixels, SAR metadata or file names)."""
    if model is not None:
        from ..sar.geometry import SarGeometry
        from ..sar.sicd_model import SicdModel

        return isinstance(model, (SarGeometry, SicdModel))
    from ..io.stretch import sar_evidence

    try:
        return bool(sar_evidence(path))
    except InputError:
        return False


def plan_sweep(reference_path: str, target_path: str, *, h_min: float | None = None, h_max: float | None = None,
               dem=None, dem_margin: float = 20.0, window=None, lonlat_box=None, grid_step: float = 1.0,
               params: SweepParams | None = None, memory_limit_mb: float = DEFAULT_MEMORY_MB,
               tile_size: int | None = None, overlap: int | None = None, reference_band: int = 1,
               target_band: int = 1, hypothesis_px: float = 1.0, grid_spacing_m: float | None = None,
               reference_model=None, target_model=None, grid_image: str = "reference") -> SweepPlan:
    """Check a run and cut it into tiles; nothing is matched yet.

    Args:
        reference_path, target_path: rasters carrying RPCs (GDAL's RPC domain).
        h_min, h_max: the constant height range (m, ellipsoidal); or
        dem: a :class:`core.io.dem.Dem` (heights made ellipsoidal) and ``dem_margin`` (m): each pixel's range is
            the DEM height where its line of sight meets the DEM +- the margin.
        window: (col_off, row_off, width, height) in reference pixels, or None (the whole image).
        lonlat_box: (lon_min, lat_min, lon_max, lat_max) degrees WGS84: the window that covers it (AOI).
        grid_step: reference pixels per grid pixel (1: the image's own pixels; e.g. 2 on a 0.5 m image
            matches on a 1 m grid).
        memory_limit_mb: the cap of one tile's estimated peak memory (MB).
        tile_size, overlap: grid pixels; None: the largest tile under the cap (at most ``MAX_TILE``) and
            an overlap of 32 grid pixels (more with a hierarchy).
        hypothesis_px: target pixels between consecutive hypotheses, at the window's centre.
        grid_spacing_m: instead of ``grid_step``: the matching grid's spacing on the ground (m)
            (:func:`grid_step_for_spacing`).
        reference_model, target_model: any :class:`core.sensor.SensorModel` (picklable: the tiles carry it) to
            match with instead of the raster's RPC, e.g. the rigorous SAR model an RPC was fitted to; the
            raster then needs no RPC (the height map gets the raster's RPC only where it has one).
        grid_image: whose pixels are matched: "reference", "target" (the roles swap: the target's pixels over
            the window's ground, the window (or the whole reference) taken to lon/lat at the range's middle), or
            "auto" (the optical image of a SAR-optical pair, :func:`is_sar_image`; else the reference).  On the
            sample scene the optical image's grid finds 2.5-2.8 x the points within 1 m of the SAR's (README).
    Raises:
        InputError, ValidityError, NoOverlapError: before any work, saying what is wrong and how to fix it.
    """
    params = params or SweepParams()
    ref, ref_md, ref_size = _open_model(reference_path, "reference", reference_model)
    tgt, tgt_md, _ = _open_model(target_path, "target", target_model)
    ref_sar, tgt_sar = is_sar_image(reference_path, reference_model), is_sar_image(target_path, target_model)
    params, auto_note = resolve_auto(params, ref_sar or tgt_sar)
    if params.gradients is None:  # the structure costs' gradients: a log ratio on SAR images, differences else
        params = replace(params, gradients=("ratio" if ref_sar else "difference",
                                             "ratio" if tgt_sar else "difference"))
    if not (math.isfinite(grid_step) and grid_step > 0):
        raise InputError(f"The grid step {grid_step} is not a positive number of reference pixels.")
    if not (math.isfinite(memory_limit_mb) and memory_limit_mb > 0):
        raise InputError(f"The memory limit {memory_limit_mb} MB is not positive.")
    notes: list[str] = [auto_note] if auto_note else []
    # heights first (the AOI's window depends on them)
    if dem is None:
        if h_min is None or h_max is None:
            raise InputError("No height range: give HEIGHT_MIN and HEIGHT_MAX, or a DEM.",
                             "The range should span the scene's lowest ground to its highest roof.")
        if not (math.isfinite(h_min) and math.isfinite(h_max) and h_max > h_min):
            raise InputError(f"The height range {h_min}..{h_max} m is empty.", "Give HEIGHT_MIN < HEIGHT_MAX.")
        guess_lo, guess_hi = float(h_min), float(h_max)
    else:
        if not (math.isfinite(dem_margin) and dem_margin > 0):
            raise InputError(f"The DEM margin {dem_margin} m is not positive.",
                             "Give the +- range around the DEM height, e.g. 20 m.")
        guess_lo, guess_hi = dem.height_range[0] - dem_margin, dem.height_range[1] + dem_margin
    if grid_image not in GRID_IMAGES:
        raise InputError(f"Unknown grid image {grid_image!r}.", f"Use one of {', '.join(GRID_IMAGES)}.")
    if grid_image == "auto":
        grid_image = "target" if ref_sar and not tgt_sar else "reference"
    if grid_image == "target" and window is not None and lonlat_box is not None:
        raise InputError("Both a window and an area of interest were given.", "Give one of them.")
    box = lonlat_box
    if grid_image == "target" and box is None:  # the reference's window (or all of it) on the ground, mid-range
        h_mid = 0.5 * (max(guess_lo, ref.height_range[0]) + min(guess_hi, ref.height_range[1]))
        try:
            box = lonlat_of_window(ref, _check_window(window, ref_size), h_mid)
        except NoOverlapError:  # not on the ground: the reference's own checks below say why
            grid_image = "reference"
    if grid_image == "target":
        # the roles swap, and with them the gradients given for (reference, target)
        plan = plan_sweep(target_path, reference_path, h_min=h_min, h_max=h_max, dem=dem, dem_margin=dem_margin,
                          lonlat_box=box, grid_step=grid_step, params=replace(params, gradients=params.gradients[::-1]),
                          memory_limit_mb=memory_limit_mb, tile_size=tile_size, overlap=overlap,
                          reference_band=target_band, target_band=reference_band, hypothesis_px=hypothesis_px,
                          grid_spacing_m=grid_spacing_m, reference_model=target_model, target_model=reference_model)
        plan.notes.insert(0, f"matched on the pixels of {target_path} (the given target; the other image is "
                             "sampled along their curves)")
        if auto_note:
            plan.notes.insert(0, auto_note)
        return plan
    for model, role in ((ref, "reference"), (tgt, "target")):
        lo, hi = model.height_range
        if dem is None and (guess_lo < lo - 1e-6 or guess_hi > hi + 1e-6):
            raise ValidityError(f"The height range {guess_lo:g}..{guess_hi:g} m reaches beyond the {role} RPC's "
                                f"validity, {lo:g}..{hi:g} m.",
                                "Narrow HEIGHT_MIN/HEIGHT_MAX, or refit that RPC over a wider range.")
    if lonlat_box is not None:
        if window is not None:
            raise InputError("Both a window and an area of interest were given.", "Give one of them.")
        lo = max(guess_lo, ref.height_range[0])
        hi = min(guess_hi, ref.height_range[1])
        window = window_from_lonlat(ref, *lonlat_box, lo, hi)
    c0, r0, ww, hh = _check_window(window, ref_size)
    if grid_spacing_m:
        h_mid = 0.5 * (max(guess_lo, ref.height_range[0]) + min(guess_hi, ref.height_range[1]))
        grid_step = grid_step_for_spacing(ref, (c0, r0, ww, hh), float(grid_spacing_m), h_mid)
        notes.append(f"matching grid of {grid_spacing_m:g} m: {grid_step:.3f} reference pixels per grid pixel")
    grid = Grid(float(c0), float(r0), float(grid_step), max(1, int(ww // grid_step)), max(1, int(hh // grid_step)))
    if min(grid.shape) < 8:
        raise InputError(f"The window of {ww} x {hh} px gives a grid of only {grid.width} x {grid.height} pixels.",
                         "Give a larger window (at least 8 grid pixels a side).")
    if dem is None:
        hr = HeightRange(float(h_min), float(h_max))
    else:
        hr = _dem_range(ref, grid, dem, float(dem_margin), spacing=16)
        for model, role in ((ref, "reference"), (tgt, "target")):
            lo, hi = model.height_range
            if hr.h_min < lo - 1e-6 or hr.h_max > hi + 1e-6:
                raise ValidityError(f"The DEM heights +- {dem_margin:g} m ({hr.h_min:.1f}..{hr.h_max:.1f} m) reach "
                                    f"beyond the {role} RPC's validity, {lo:g}..{hi:g} m.",
                                    "Use a smaller DEM_MARGIN, or refit that RPC over a wider range.")
        notes.append(f"DEM heights {np.nanmin(hr.dem_nodes):.1f}..{np.nanmax(hr.dem_nodes):.1f} m over the window; "
                     f"hypotheses {hr.h_min:.1f}..{hr.h_max:.1f} m (+- {dem_margin:g} m per pixel)")
    frac = _overlap_fraction(ref, tgt, grid, hr.h_min, hr.h_max)
    if frac == 0.0:
        raise NoOverlapError(f"No pixel of the reference window projects into the target image at heights "
                             f"{hr.h_min:.1f}..{hr.h_max:.1f} m: the images do not overlap there."
                             + domain_note(ref, "reference") + domain_note(tgt, "target"),
                             "Check the window or area, the height range and that the two images show the same "
                             "area.")
    if frac < 0.999:
        notes.append(f"{100 * (1 - frac):.1f} % of the window projects outside the target image (no heights there)")
    mid_c, mid_r = grid.cols(grid.width / 2 - 0.5), grid.rows(grid.height / 2 - 0.5)
    step = height_step(ref, tgt, float(mid_c), float(mid_r), 0.5 * (hr.h_min + hr.h_max), pixels=hypothesis_px)
    heights = Heights.spanning(hr.h_min, hr.h_max, step)
    if heights.n < 2:
        raise InputError(f"The height range {hr.h_min:.1f}..{hr.h_max:.1f} m holds fewer than 2 hypotheses of "
                         f"{step:.3f} m.", "Widen the height range.")
    if heights.n > 4096:
        raise InputError(f"The height range {hr.h_min:.1f}..{hr.h_max:.1f} m needs {heights.n} hypotheses of "
                         f"{step:.3f} m (at most 4096).", "Narrow the height range or use a DEM with a margin.")
    levels = max(1, int(params.levels))
    if overlap is None:
        overlap = max(32, 8 * 2 ** (levels - 1))
    overlap = int(overlap)
    if tile_size is None:
        tile_size = _largest_tile(memory_limit_mb, heights.n, overlap, params.cost, grid)
        if tile_size < MIN_TILE:
            need = tile_memory_mb(MIN_TILE + 2 * overlap, MIN_TILE + 2 * overlap, heights.n, params.cost)
            raise InputError(f"A tile does not fit the memory limit of {memory_limit_mb:g} MB: {heights.n} height "
                             f"hypotheses need about {need:.0f} MB for the smallest tile ({MIN_TILE} px + "
                             f"{overlap} px overlap).",
                             "Raise MEMORY_LIMIT_MB, narrow the height range (or use a DEM with a margin), or "
                             "match on a coarser grid.")
    tile_size = int(tile_size)
    jobs = []
    tw = min(tile_size, grid.width)
    th = min(tile_size, grid.height)
    nti, ntj = -(-grid.height // th), -(-grid.width // tw)
    # even out the tiles
    th, tw = -(-grid.height // nti), -(-grid.width // ntj)
    for ti in range(nti):
        for tj in range(ntj):
            i0, j0 = ti * th, tj * tw
            i1, j1 = min(grid.height, i0 + th), min(grid.width, j0 + tw)
            a0, b0 = max(0, i0 - overlap), max(0, j0 - overlap)
            a1, b1 = min(grid.height, i1 + overlap), min(grid.width, j1 + overlap)
            sub = grid.sub(a0, b0, a1 - a0, b1 - b0)
            lo, hi = hr.bounds_on(sub.shape, a0, b0)
            jobs.append(TileJob(str(reference_path), str(target_path), ref_md, tgt_md, sub, heights, params,
                                int(reference_band), int(target_band), lo, hi,
                                inner=(i0 - a0, j0 - b0, i1 - i0, j1 - j0), reference_model=reference_model,
                                target_model=target_model))
    biggest = max(j.grid.width * j.grid.height for j in jobs)
    memory = BASE_MB + BYTES_PER_CELL.get(params.cost, 14.0) * biggest * heights.n / 2 ** 20
    return SweepPlan(grid, heights, hr, params, jobs, tile_size, overlap, memory, ref_size, notes)


def _largest_tile(limit_mb: float, n_hyp: int, overlap: int, cost: str, grid: Grid) -> int:
    budget = (limit_mb - BASE_MB) * 2 ** 20 / (BYTES_PER_CELL.get(cost, 14.0) * n_hyp)
    if budget <= 0:
        return 0
    side = int(math.floor(math.sqrt(budget))) - 2 * overlap
    # a window smaller than the tile fits as one tile if its cells fit
    if grid.width * grid.height <= budget and grid.width <= MAX_TILE and grid.height <= MAX_TILE:
        return max(grid.width, grid.height)
    return min(side, MAX_TILE)


def _tile_origin(plan: SweepPlan, job: TileJob) -> tuple[int, int]:
    gi = int(round((job.grid.row0 - plan.grid.row0) / plan.grid.step))
    gj = int(round((job.grid.col0 - plan.grid.col0) / plan.grid.step))
    return gi + job.inner[0], gj + job.inner[1]


def run_sweep(plan: SweepPlan, progress=None, scheduler=None, on_tile=None) -> SweepResult:
    """Run every tile of a plan and mosaic their own parts, or hand each to ``on_tile``.

    Args:
        scheduler: None or "": tiles in this process, one after the other (each parallel inside); a Dask
            scheduler address ("tcp://host:8786") or a ``distributed.Client``: tiles on that cluster.
        on_tile: None: the result holds the mosaics; else ``on_tile(job, result, (gi, gj))`` gets each tile's
            :class:`.sweep.TileResult` with its own part's origin on the run's grid, in tile order as they come
            (a writer that streams them to files), and the result holds only the tiles' statistics (its arrays
            None): memory for the tiles, not for the scene.
    """
    from ..parallel import run_jobs

    progress = ensure_progress(progress)
    check_cancelled(progress)
    weights = [j.grid.width * j.grid.height for j in plan.jobs]
    shape = plan.grid.shape
    mosaics = None if on_tile is not None else [np.full(shape, np.nan, np.float32) for _ in range(4)]
    stats = []

    def take(index: int, res) -> None:
        job = plan.jobs[index]
        gi, gj = _tile_origin(plan, job)
        hh, ww = res.height.shape
        seen = np.isfinite(res.reference)
        found = np.isfinite(res.height)
        stats.append(dict(res.stats, origin=(gi, gj), shape=(hh, ww), seen=int(seen.sum()),
                          valid=int((found & seen).sum()), found=int(found.sum()),
                          target_seen=int(np.isfinite(res.target).sum())))
        if mosaics is None:
            on_tile(job, res, (gi, gj))
            return
        cut = (slice(gi, gi + hh), slice(gj, gj + ww))
        for mosaic, part in zip(mosaics, (res.height, res.cost, res.reference, res.target)):
            mosaic[cut] = part

    try:
        run_jobs(match_tile, plan.jobs, scheduler=scheduler, progress=SubProgress(progress, 0.0, 1.0),
                 weights=weights, on_result=take)
    finally:
        # the tiles' work buffers (cost volumes, path costs) stay with the thread between tiles, not after the run:
        # in QGIS the thread is Processing's worker, which lives on
        Workspace.get().release()
    height, cost, reference, target = mosaics if mosaics is not None else (None,) * 4
    return SweepResult(plan.grid, height, cost, reference, target, stats)


def with_params(plan: SweepPlan, **changes) -> SweepPlan:
    """The plan with some matching parameters changed (same tiles)."""
    params = replace(plan.params, **changes)
    return replace(plan, params=params, jobs=[replace(j, params=params) for j in plan.jobs])
