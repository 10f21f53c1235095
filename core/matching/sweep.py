"""Matching along implicit epipolar curves: a height sweep in the reference image's geometry.

No normal (epipolar-resampled) images: every reference pixel p is matched over height
hypotheses h_k = h_0 + k dh, shared by a tile's pixels; hypothesis k pairs p with the target
position ``target.project(reference.localise(p, h_k), h_k)``, a point of p's epipolar curve.  The
target is sampled at those positions for the hypotheses of each pixel's own band, and the SGM engine
aggregates over them as over disparities (:func:`.band.match_band`); each pixel's winner is its height.

* **Geometry** (:class:`SweepGeometry`): the RPC chain is evaluated exactly on a lattice every
  ``node_px`` grid pixels and every ``node_hyp`` hypotheses, and interpolated (bilinear in the
  image, linear in height) for every pixel and hypothesis; the lattice is refined until the
  interpolation misses the exact chain by at most ``tolerance_px`` (0.02 px) on random check
  points, and the miss is reported.
* **Height step** (:func:`height_step`): consecutive hypotheses move the target position by one
  target pixel along the curve, at the tile's centre.
* **Range**: a constant height range, or a DEM +- margin: each pixel's band (only its hypotheses are
  costed and aggregated).
* **Grid** (:class:`Grid`): the reference pixels matched: the image's own, or a coarser grid of
  any spacing (the paper resampled both images to 1 m); heights and points stay exact in the
  original geometry, since the grid's nodes are positions in it.
* **Left-right check**: the same sweep with the roles swapped, on a grid over the target at the
  grid's ground spacing, with the same hypotheses, bands from the forward heights and the forward MI
  table; a reference pixel keeps its height where the target pixel its match lands on chose a height
  within ``lr_threshold`` steps.
* **Hierarchy**: coarser grids (factor 2 per level) with doubled steps; each level's heights
  narrow the next level's per-pixel bands (:func:`band_bounds`), and MI's table comes from them.

One tile (:func:`match_tile`) is a pure function of a picklable :class:`TileJob` (file names,
RPCs or sensor models, grid, heights, parameters), so that tiles run in this process or on a Dask cluster
(:mod:`.tiles`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from osgeo import gdal
from scipy import ndimage

from .._jit import PARALLEL_LOCK, jit, prange
from ..errors import InputError, NoOverlapError, ValidityError
from ..io.raster import amplitude
from ..progress import SubProgress, check_cancelled, ensure_progress
from .band import curve_positions, curve_samples, match_band
from .filters import remove_small_regions
from .hierarchy import RANGE_WINDOW

__all__ = ["Grid", "Heights", "SweepGeometry", "SweepParams", "TileJob", "TileResult", "height_step", "match_tile"]

gdal.UseExceptions()


# --- grids and heights ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Grid:
    """Reference pixels to match: node (i, j) lies at reference image coordinates
    (col0 + (j + 0.5) step, row0 + (i + 0.5) step) (GDAL's corner-based pixel coordinates).  step 1 and an
    integer origin: the image's own pixels."""

    col0: float
    row0: float
    step: float
    width: int
    height: int

    @property
    def shape(self) -> tuple[int, int]:
        return self.height, self.width

    def cols(self, j=None) -> np.ndarray:
        j = np.arange(self.width) if j is None else np.asarray(j, np.float64)
        return self.col0 + (j + 0.5) * self.step

    def rows(self, i=None) -> np.ndarray:
        i = np.arange(self.height) if i is None else np.asarray(i, np.float64)
        return self.row0 + (i + 0.5) * self.step

    def sub(self, i0: int, j0: int, height: int, width: int) -> Grid:
        return Grid(self.col0 + j0 * self.step, self.row0 + i0 * self.step, self.step, int(width), int(height))

    def coarser(self, factor: int = 2) -> Grid:
        return Grid(self.col0, self.row0, self.step * factor, -(-self.width // factor), -(-self.height // factor))

    def index_of(self, col, row):
        """Fractional node indices (j, i) of image coordinates."""
        return (np.asarray(col) - self.col0) / self.step - 0.5, (np.asarray(row) - self.row0) / self.step - 0.5


@dataclass(frozen=True)
class Heights:
    """Hypotheses h_k = h0 + k step, k = 0..n-1 (metres, ellipsoidal)."""

    h0: float
    step: float
    n: int

    def values(self) -> np.ndarray:
        return self.h0 + np.arange(self.n) * self.step

    def at(self, k):
        return self.h0 + np.asarray(k, np.float64) * self.step

    def index(self, h):
        return (np.asarray(h, np.float64) - self.h0) / self.step

    @classmethod
    def spanning(cls, h_min: float, h_max: float, step: float) -> Heights:
        n = int(math.floor((h_max - h_min) / step + 1e-9)) + 1
        return cls(float(h_min), float(step), max(n, 1))


# --- the geometry lattice -----------------------------------------------------------------------------------


@jit(parallel=True, cache=True)
def _bilinear_nodes(nodes, spacing, out):
    """out[i, j] = bilinear interpolation of ``nodes`` (lattice every ``spacing`` grid pixels) at (i, j)."""
    n_rows, n_cols = out.shape
    inv = 1.0 / spacing
    for i in prange(n_rows):
        v = i * inv
        a = min(int(v), nodes.shape[0] - 2)
        t = v - a
        for j in range(n_cols):
            u = j * inv
            b = min(int(u), nodes.shape[1] - 2)
            s = u - b
            out[i, j] = ((1.0 - t) * ((1.0 - s) * nodes[a, b] + s * nodes[a, b + 1])
                         + t * ((1.0 - s) * nodes[a + 1, b] + s * nodes[a + 1, b + 1]))


class SweepGeometry:
    """Target positions of every grid pixel and hypothesis, from the RPC chain on a refined lattice.

    Args:
        reference, target: sensor models (``localise`` and ``project``).
        grid: the reference pixels.
        heights: the hypotheses.
        node_px, node_hyp: the first lattice spacing (grid pixels, hypotheses); halved until the interpolation
            error on check points is at most ``tolerance_px``.
    Attributes:
        error_px: the largest miss of the interpolation against the exact chain on the check points (px).
        lattice: (n_h, n_i, n_j, 2) target (col, row) at the lattice nodes (NaN where the chain fails).
    """

    def __init__(self, reference, target, grid: Grid, heights: Heights, node_px: int = 32, node_hyp: int = 8,
                 tolerance_px: float = 0.02, n_check: int = 400, seed: int = 0):
        self.reference, self.target, self.grid, self.heights = reference, target, grid, heights
        self.tolerance_px = float(tolerance_px)
        rng = np.random.default_rng(seed)
        ci = rng.uniform(0, max(grid.height - 1, 0), n_check)
        cj = rng.uniform(0, max(grid.width - 1, 0), n_check)
        ck = rng.uniform(0, max(heights.n - 1, 0), n_check)
        exact = np.column_stack(self.exact(grid.cols(cj), grid.rows(ci), heights.at(ck)))
        g, m = max(1, int(node_px)), max(1, int(node_hyp))
        while True:
            self._build(g, m)
            approx = np.column_stack(self._interpolate_points(ci, cj, ck))
            ok = np.isfinite(exact).all(axis=1) & np.isfinite(approx).all(axis=1)
            self.error_px = float(np.max(np.hypot(*(approx[ok] - exact[ok]).T))) if ok.any() else 0.0
            if self.error_px <= self.tolerance_px or (g == 1 and m == 1):
                break
            g, m = max(1, g // 2), max(1, m // 2)
        self.node_px, self.node_hyp = g, m
        self.check_points = int(ok.sum())

    def exact(self, col, row, h):
        """Target (col, row) of reference image coordinates at heights h, through the two models (NaN: fails)."""
        col, row, h = np.broadcast_arrays(np.asarray(col, np.float64), np.asarray(row, np.float64),
                                          np.asarray(h, np.float64))
        lon, lat = self.reference.localise(col.ravel(), row.ravel(), h.ravel(), on_failure="nan")
        ok = np.isfinite(lon) & np.isfinite(lat)
        tc = np.full(lon.shape, np.nan)
        tr = np.full(lon.shape, np.nan)
        if ok.any():
            c, r = self.target.project(lon[ok], lat[ok], h.ravel()[ok])
            tc[ok], tr[ok] = c, r
        return tc.reshape(col.shape), tr.reshape(col.shape)

    def _build(self, g: int, m: int) -> None:
        grid, heights = self.grid, self.heights
        ni = -(-(grid.height - 1) // g) + 1 if grid.height > 1 else 2
        nj = -(-(grid.width - 1) // g) + 1 if grid.width > 1 else 2
        i = np.arange(ni) * g
        j = np.arange(nj) * g
        # the hypothesis nodes end exactly on the last hypothesis (spacing (n - 1) / (nk - 1) <= m): a node past
        # it would sit above the height range, where an RPC valid up to the range's top gives no position, and
        # the NaN would spread to every hypothesis of the last lattice interval
        if heights.n > 1:
            nk = -(-(heights.n - 1) // m) + 1
            spacing = (heights.n - 1) / (nk - 1)
            k = np.arange(nk) * spacing
            k[-1] = heights.n - 1
        else:
            spacing, k = 1.0, np.zeros(2)  # one hypothesis: the same node twice
        kk, ii, jj = np.meshgrid(k, i, j, indexing="ij")
        tc, tr = self.exact(grid.cols(jj), grid.rows(ii), heights.at(kk))
        self.lattice = np.stack([tc, tr], axis=-1)
        self._g, self._m = g, spacing

    def _interpolate_points(self, i, j, k):
        g, m, lat = self._g, self._m, self.lattice
        v, u, w = np.asarray(i) / g, np.asarray(j) / g, np.asarray(k) / m
        a = np.minimum(v.astype(int), lat.shape[1] - 2)
        b = np.minimum(u.astype(int), lat.shape[2] - 2)
        c = np.minimum(w.astype(int), lat.shape[0] - 2)
        t, s, q = (v - a)[:, None], (u - b)[:, None], (w - c)[:, None]
        out = 0.0
        for dc, wq in ((0, 1 - q), (1, q)):
            for da, wt in ((0, 1 - t), (1, t)):
                for db, ws in ((0, 1 - s), (1, s)):
                    out = out + wq * wt * ws * lat[c + dc, a + da, b + db]
        return out[:, 0], out[:, 1]

    def positions(self, k: float) -> tuple[np.ndarray, np.ndarray]:
        """Target (col, row) (float32, the grid's shape) of every grid pixel at hypothesis k (may be fractional)."""
        w = float(k) / self._m
        c = min(int(w), self.lattice.shape[0] - 2)
        q = w - c
        slab = ((1.0 - q) * self.lattice[c] + q * self.lattice[c + 1]).astype(np.float64)
        out_c = np.empty(self.grid.shape, np.float32)
        out_r = np.empty(self.grid.shape, np.float32)
        with PARALLEL_LOCK:
            _bilinear_nodes(np.ascontiguousarray(slab[..., 0]), float(self._g), out_c)
            _bilinear_nodes(np.ascontiguousarray(slab[..., 1]), float(self._g), out_r)
        return out_c, out_r

    def target_bounds(self, margin: float = 4.0):
        """(col_min, row_min, col_max, row_max) of the target positions over all hypotheses, widened."""
        tc, tr = self.lattice[..., 0], self.lattice[..., 1]
        if not np.isfinite(tc).any():
            return None
        return (float(np.nanmin(tc)) - margin, float(np.nanmin(tr)) - margin,
                float(np.nanmax(tc)) + margin, float(np.nanmax(tr)) + margin)

    def scale(self) -> float:
        """Target pixels per grid pixel (square root of the area ratio) at the lattice's centre."""
        lat = self.lattice[self.lattice.shape[0] // 2]
        a, b = lat.shape[0] // 2, lat.shape[1] // 2
        a, b = min(a, lat.shape[0] - 2), min(b, lat.shape[1] - 2)
        du = (lat[a, b + 1] - lat[a, b]) / self._g
        dv = (lat[a + 1, b] - lat[a, b]) / self._g
        det = abs(du[0] * dv[1] - du[1] * dv[0])
        return float(math.sqrt(det)) if np.isfinite(det) and det > 0 else 1.0


def height_step(reference, target, col: float, row: float, h: float, pixels: float = 1.0, dh: float = 1.0) -> float:
    """The height step (m) that moves the target position of reference pixel (col, row) by ``pixels`` target
    pixels along its epipolar curve at height h."""
    hs = np.array([h - dh / 2, h + dh / 2])
    lon, lat = reference.localise(np.full(2, col), np.full(2, row), hs, on_failure="nan")
    if not (np.isfinite(lon).all() and np.isfinite(lat).all()):
        raise ValidityError(f"The reference pixel ({col:.1f}, {row:.1f}) cannot be localised at {h:.1f} m.",
                            "Check the height range against the reference RPC's validity.")
    tc, tr = target.project(lon, lat, hs)
    rate = math.hypot(tc[1] - tc[0], tr[1] - tr[0]) / dh
    if not rate > 1e-9:
        raise ValidityError("The target position does not move with the height: the two images see the ground "
                            "from the same direction (no stereo parallax).", "Use a pair with an intersection angle.")
    return pixels / rate


# --- reading images -----------------------------------------------------------------------------------------


def read_grid_image(path: str, band: int, grid: Grid) -> np.ndarray:
    """The raster's band on a grid (float32, NaN for no-data and outside): its pixels where the grid is the
    image's own, else the mean over each grid cell (GDAL's average resampling)."""
    ds = gdal.Open(str(path))
    b = ds.GetRasterBand(int(band))
    nodata = b.GetNoDataValue()
    x0 = int(math.floor(grid.col0))
    y0 = int(math.floor(grid.row0))
    xs = int(round(grid.width * grid.step))
    ys = int(round(grid.height * grid.step))
    out = np.full(grid.shape, np.nan, np.float32)
    # the part of the window inside the image, in grid cells
    gx0 = max(0, int(math.ceil((0 - x0) / grid.step)))
    gy0 = max(0, int(math.ceil((0 - y0) / grid.step)))
    gx1 = min(grid.width, int(math.floor((ds.RasterXSize - x0) / grid.step)))
    gy1 = min(grid.height, int(math.floor((ds.RasterYSize - y0) / grid.step)))
    if gx1 <= gx0 or gy1 <= gy0:
        return out
    rx0 = x0 + int(round(gx0 * grid.step))
    ry0 = y0 + int(round(gy0 * grid.step))
    rxs = min(int(round((gx1 - gx0) * grid.step)), ds.RasterXSize - rx0)
    rys = min(int(round((gy1 - gy0) * grid.step)), ds.RasterYSize - ry0)
    del xs, ys
    data = b.ReadAsArray(rx0, ry0, rxs, rys, buf_xsize=gx1 - gx0, buf_ysize=gy1 - gy0,
                         resample_alg=gdal.GRIORA_Average if grid.step != 1 else gdal.GRIORA_NearestNeighbour)
    if data is None:
        raise InputError(f"GDAL could not read {path}.")
    out[gy0:gy1, gx0:gx1] = amplitude(data, nodata)
    return out


class TargetWindow:
    """A window of the target image read once (at a pyramid level), sampled at target positions."""

    def __init__(self, path: str, band: int, bounds, level: int = 0):
        ds = gdal.Open(str(path))
        b = ds.GetRasterBand(int(band))
        nodata = b.GetNoDataValue()
        f = 2 ** int(level)
        x0 = max(0, int(math.floor(bounds[0] / f)) * f)
        y0 = max(0, int(math.floor(bounds[1] / f)) * f)
        x1 = min(ds.RasterXSize, int(math.ceil(bounds[2] / f)) * f)
        y1 = min(ds.RasterYSize, int(math.ceil(bounds[3] / f)) * f)
        self.level, self.x0, self.y0, self.factor = int(level), x0, y0, f
        if x1 <= x0 or y1 <= y0:
            self.data = np.full((1, 1), np.nan, np.float32)
            return
        data = b.ReadAsArray(x0, y0, x1 - x0, y1 - y0, buf_xsize=max(1, (x1 - x0) // f),
                             buf_ysize=max(1, (y1 - y0) // f),
                             resample_alg=gdal.GRIORA_Average if f > 1 else gdal.GRIORA_NearestNeighbour)
        self.data = amplitude(data, nodata)


# --- one tile ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SweepParams:
    """Matching parameters of the sweep (the engine's, plus the sweep's own)."""

    cost: str = "census"
    census_window: tuple[int, int] = (7, 7)
    alpha: float = 0.5
    paths: int = 16
    p1: int | None = None
    p2: int | None = None
    p2_gamma: float | None = None
    lr_check: bool = True
    lr_threshold: float | None = 1.0  # None: as the cost "auto" chooses (:func:`.tiles.plan_sweep`), else 1
    subpixel: bool | str = True
    levels: int | None = 1  # None: as the cost "auto" chooses, else 1
    min_region_size: int = 0
    mi_iterations: int = 3
    range_margin: int = 8
    tolerance_px: float = 0.02
    #: the structure costs' gradient of the reference and of the target ("ratio": SAR, "difference": optical);
    #: None: :func:`.tiles.plan_sweep` takes them from the images (a SAR RPC or model: "ratio")
    gradients: tuple[str, str] | None = None
    #: the structure descriptors' parameters (:class:`.structure.StructureParams`), None: the defaults
    structure: object | None = None


@dataclass(frozen=True)
class TileJob:
    """Everything one tile needs, picklable: the rasters by name, their RPCs as GDAL metadata (or the sensor
    models themselves), the grid (with its overlap), the hypotheses, per-pixel height bounds (or None) and the
    parameters."""

    reference_path: str
    target_path: str
    reference_rpc: dict
    target_rpc: dict
    grid: Grid
    heights: Heights
    params: SweepParams = field(default_factory=SweepParams)
    reference_band: int = 1
    target_band: int = 1
    h_low: np.ndarray | None = None  # (grid rows, cols) lowest height of each pixel (m), or None
    h_high: np.ndarray | None = None
    inner: tuple[int, int, int, int] | None = None  # (i0, j0, height, width) of the tile's own part
    #: sensor models (core.sensor.SensorModel) to match with instead of the RPCs, or None
    reference_model: object | None = None
    target_model: object | None = None


@dataclass
class TileResult:
    """A tile's own part (the overlap cut off): heights (m, NaN invalid), the winner's aggregated cost, the
    reference and target grey values, and what the tile measured."""

    inner: tuple[int, int, int, int]
    height: np.ndarray
    cost: np.ndarray
    reference: np.ndarray
    target: np.ndarray
    stats: dict


def _models(job: TileJob):
    """The job's two sensor models: those it carries, else its RPCs."""
    from ..rpc.model import Rpc

    ref = job.reference_model if job.reference_model is not None else Rpc.from_gdal_metadata(job.reference_rpc)
    tgt = job.target_model if job.target_model is not None else Rpc.from_gdal_metadata(job.target_rpc)
    return ref, tgt


def _level_heights(heights: Heights, factor: int) -> Heights:
    """The coarser level's hypotheses: about ``factor`` x fewer, spanning exactly the same first and last
    height (never past the range's top, which may be the RPCs' validity limit)."""
    if factor <= 1 or heights.n <= 2:
        return heights
    n = -(-(heights.n - 1) // factor) + 1
    return Heights(heights.h0, heights.step * (heights.n - 1) / (n - 1), n)


def _open_window(geom: SweepGeometry, path: str, band: int, role: str) -> TargetWindow:
    """The other image's window that every curve of the geometry stays in, at the pyramid level of its scale."""
    bounds = geom.target_bounds()
    if bounds is None:
        raise NoOverlapError(f"No pixel of the {role} tile projects into the other image at any height.",
                             "Check the window, the height range and that the images overlap.")
    scale = geom.scale()
    level = max(0, int(math.floor(math.log2(scale)))) if scale >= 2.0 else 0
    return TargetWindow(path, band, bounds, level)


def _match_level(ref_img, geom, window, heights, params, k_low, k_high, prior, progress, quantisers=None,
                 histogram=None, swapped=False):
    gradients = tuple(params.gradients or ("ratio", "difference"))
    gradients = gradients[::-1] if swapped else gradients
    return match_band(ref_img, geom, window, heights.n, cost=params.cost, census_window=params.census_window,
                      alpha=params.alpha, paths=params.paths, p1=params.p1, p2=params.p2, p2_gamma=params.p2_gamma,
                      subpixel=params.subpixel, k_low=k_low, k_high=k_high, prior=prior,
                      mi_iterations=params.mi_iterations, quantisers=quantisers, histogram=histogram,
                      gradients=gradients, structure=params.structure, progress=progress)


def band_bounds(prior: np.ndarray, n: int, margin: int, window: int = RANGE_WINDOW):
    """Each pixel's hypothesis bounds (int32 low, high) from a prior hypothesis map (NaN unknown): the lowest
    and highest prior within ``window`` pixels, widened by ``margin``, clipped to 0..n-1.  Unknown priors are
    skipped; a pixel with none in its window takes the nearest known ones (windows of 2, 4, ... times the
    size), or the whole range where the map holds none.  (The rectified hierarchy's :func:`.hierarchy.pixel_ranges`
    gives such pixels the whole range: here that would widen every block's band to all hypotheses.)"""
    finite = np.isfinite(prior)
    low = np.zeros(prior.shape, np.int64)
    high = np.full(prior.shape, n - 1, np.int64)
    if not finite.any():
        return low.astype(np.int32), high.astype(np.int32)
    todo = np.ones(prior.shape, bool)
    size = int(window)
    while todo.any():
        lo = ndimage.minimum_filter(np.where(finite, prior, np.inf), size=size, mode="nearest")
        hi = ndimage.maximum_filter(np.where(finite, prior, -np.inf), size=size, mode="nearest")
        known = todo & np.isfinite(lo)
        low[known] = np.floor(lo[known]) - margin
        high[known] = np.ceil(hi[known]) + margin
        todo &= ~known
        if size > 2 * max(prior.shape):
            break
        size *= 2
    return np.clip(low, 0, n - 1).astype(np.int32), np.clip(high, 0, n - 1).astype(np.int32)


def _index_bounds(heights: Heights, h_low, h_high, shape):
    if h_low is None:
        return None, None
    lo = np.floor(heights.index(h_low)).astype(np.int64)
    hi = np.ceil(heights.index(h_high)).astype(np.int64)
    lo = np.clip(np.where(np.isfinite(h_low), lo, 0), 0, heights.n - 1).astype(np.int32)
    hi = np.clip(np.where(np.isfinite(h_high), hi, heights.n - 1), 0, heights.n - 1).astype(np.int32)
    return lo.reshape(shape), hi.reshape(shape)


#: the ends of a pixel's height range: this share of its span at each end (at least one hypothesis step)
END_BAND = 0.05


def range_end_counts(h: np.ndarray, heights: Heights, h_low=None, h_high=None) -> tuple[int, float]:
    """How many valid heights lie within one hypothesis step of an end of their pixel's range (the run's
    range, or the DEM's +- margin per pixel where ``h_low``/``h_high`` are given), and how many would lie
    there if the heights were spread evenly over each pixel's range (2 steps of its span).

    The ends are the outer 5 % of the span (at least one step).  Where the terrain lies inside the range, they
    hold far fewer heights than an even spread would put there; where the range misses part of the terrain,
    the matching piles up at the end nearest to it (figures: ``tiles.RANGE_PILE_UP``).
    """
    ok = np.isfinite(h)
    if not ok.any():
        return 0, 0.0
    top = float(heights.at(heights.n - 1))
    lo = np.full(h.shape, heights.h0, np.float64)
    hi = np.full(h.shape, top, np.float64)
    if h_low is not None:
        lo = np.clip(np.where(np.isfinite(h_low), h_low, heights.h0), heights.h0, top)
        hi = np.clip(np.where(np.isfinite(h_high), h_high, top), heights.h0, top)
    lo, hi, hv = lo[ok], hi[ok], h[ok].astype(np.float64)
    step = float(heights.step) if heights.n > 1 else 1.0
    span = hi - lo
    band = np.maximum(step, END_BAND * span)
    near = (hv - lo <= band) | (hi - hv <= band)
    expected = np.where(span > 2.0 * band, 2.0 * band / np.maximum(span, 1e-12), 1.0)
    return int(near.sum()), float(expected.sum())


def _resize_nearest(a: np.ndarray, shape) -> np.ndarray:
    rows = np.minimum((np.arange(shape[0]) * a.shape[0]) // shape[0], a.shape[0] - 1)
    cols = np.minimum((np.arange(shape[1]) * a.shape[1]) // shape[1], a.shape[1] - 1)
    return a[rows[:, None], cols[None, :]]


def match_tile(job: TileJob, progress=None) -> TileResult:
    """Heights of one tile's grid pixels by the sweep (the pure function the tiling runs)."""
    progress = ensure_progress(progress)
    params = job.params
    ref_model, tgt_model = _models(job)
    stats: dict = {"band_width": []}
    n_levels = max(1, int(params.levels))
    while n_levels > 1 and min(job.grid.coarser(2 ** (n_levels - 1)).shape) < 16:
        n_levels -= 1
    lr_share = 0.4 if params.lr_check else 0.0
    prior_h = None  # heights (m) of the coarser level on this level's grid
    result = None
    weights = np.array([4.0 ** -lvl for lvl in range(n_levels - 1, -1, -1)])
    bounds = np.concatenate([[0.0], np.cumsum(weights) / weights.sum()])
    for step_i, lvl in enumerate(range(n_levels - 1, -1, -1)):
        check_cancelled(progress)
        sub = SubProgress(progress, bounds[step_i], bounds[step_i + 1])
        factor = 2 ** lvl
        grid = job.grid.coarser(factor) if factor > 1 else job.grid
        heights = _level_heights(job.heights, factor)
        ref_img = read_grid_image(job.reference_path, job.reference_band, grid)
        if not np.isfinite(ref_img).any():
            raise InputError("The tile holds no valid reference pixel.", "Check the window and the no-data value.")
        h_low = h_high = None
        if job.h_low is not None:
            h_low = _resize_nearest(job.h_low, grid.shape)
            h_high = _resize_nearest(job.h_high, grid.shape)
        k_low, k_high = _index_bounds(heights, h_low, h_high, grid.shape)
        prior = None
        if prior_h is not None:
            prior = heights.index(prior_h).astype(np.float32)
            lo, hi = band_bounds(prior, heights.n, params.range_margin)
            k_low = lo if k_low is None else np.maximum(k_low, lo)
            k_high = hi if k_high is None else np.minimum(k_high, hi)
            k_high = np.maximum(k_high, k_low)
        geom = SweepGeometry(ref_model, tgt_model, grid, heights, tolerance_px=params.tolerance_px)
        stats.setdefault("interpolation_error_px", []).append(geom.error_px)
        window = _open_window(geom, job.target_path, job.target_band, "reference")
        last = lvl == 0
        check = params.lr_check or not last
        match = _match_level(ref_img, geom, window, heights, params, k_low, k_high,
                             prior if params.cost not in ("census", "structure") else None,
                             SubProgress(sub, 0.0, 1.0 - lr_share) if check else sub)
        stats["band_width"].append(match.mean_width)
        h = heights.at(match.hypothesis).astype(np.float32)
        if check:
            keep = _lr_keep(job, params, ref_model, tgt_model, geom, heights, match,
                            SubProgress(sub, 1.0 - lr_share, 1.0))
            finite = np.isfinite(h)
            stats.setdefault("lr_rejected", []).append(float((finite & ~keep).sum() / max(finite.sum(), 1)))
            h[~keep] = np.nan
        if last:
            result = (grid, heights, geom, window, match, h, ref_img)
        else:
            finer = job.grid.coarser(factor // 2) if factor > 2 else job.grid
            prior_h = _resize_nearest(h, finer.shape)
    grid, heights, geom, window, match, h, ref_img = result
    if params.min_region_size > 0:
        # regions connected within one hypothesis step
        idx = heights.index(h).astype(np.float32)
        h[~np.isfinite(remove_small_regions(idx, int(params.min_region_size)))] = np.nan
    # the target's grey value at each pixel's height
    tgt_val = curve_samples(geom, window, np.where(np.isfinite(h), heights.index(h), np.nan).astype(np.float32))
    tgt_val[~np.isfinite(h)] = np.nan
    i0, j0, hh, ww = job.inner if job.inner is not None else (0, 0, grid.height, grid.width)
    cut = (slice(i0, i0 + hh), slice(j0, j0 + ww))
    stats["valid_fraction"] = float(np.isfinite(h[cut]).mean())
    h_low = h_high = None
    if job.h_low is not None:
        h_low, h_high = _resize_nearest(job.h_low, grid.shape)[cut], _resize_nearest(job.h_high, grid.shape)[cut]
    stats["range_end_count"], stats["range_end_expected"] = range_end_counts(h[cut], heights, h_low, h_high)
    stats["hypotheses"] = heights.n
    stats["height_step_m"] = heights.step
    stats["cells"] = int(round(grid.width * grid.height * match.mean_width))
    return TileResult(job.inner or (0, 0, grid.height, grid.width), h[cut].copy(),
                      match.cost[cut].copy(), ref_img[cut].copy(), tgt_val[cut].astype(np.float32), stats)


def _lr_keep(job, params, ref_model, tgt_model, geom, heights, fwd, progress) -> np.ndarray:
    """The left-right check: the sweep with the roles swapped on a grid over the target, same hypotheses,
    each target pixel's band from the forward heights that land within ``RANGE_WINDOW`` of it (+- the range
    margin), the forward match's MI quantisers and table (transposed).  A reference pixel keeps its height
    where the target pixel it lands on chose a height within ``lr_threshold`` steps."""
    hyp = fwd.hypothesis
    keep = np.zeros(hyp.shape, bool)
    finite = np.isfinite(hyp)
    bounds = geom.target_bounds(margin=2.0)
    ds = gdal.Open(job.target_path)
    x0 = max(0, int(math.floor(bounds[0])))
    y0 = max(0, int(math.floor(bounds[1])))
    x1 = min(ds.RasterXSize, int(math.ceil(bounds[2])))
    y1 = min(ds.RasterYSize, int(math.ceil(bounds[3])))
    if x1 <= x0 or y1 <= y0 or not finite.any():
        return keep
    # about the grid's ground spacing: geom.scale() is target pixels per grid pixel
    step = max(1.0, float(geom.scale()))
    tgrid = Grid(float(x0), float(y0), float(step), max(1, int((x1 - x0) / step)), max(1, int((y1 - y0) / step)))
    timg = read_grid_image(job.target_path, job.target_band, tgrid)
    if not np.isfinite(timg).any():
        return keep
    tc, tr = curve_positions(geom, hyp)
    tj, ti = tgrid.index_of(tc, tr)
    inside = finite & (tj > -0.5) & (ti > -0.5) & (tj < tgrid.width - 0.5) & (ti < tgrid.height - 0.5)
    tj = np.clip(np.rint(np.where(inside, tj, 0)).astype(np.int64), 0, tgrid.width - 1)
    ti = np.clip(np.rint(np.where(inside, ti, 0)).astype(np.int64), 0, tgrid.height - 1)
    lo = np.full(tgrid.shape, np.inf)
    hi = np.full(tgrid.shape, -np.inf)
    np.minimum.at(lo, (ti[inside], tj[inside]), np.floor(hyp[inside]))
    np.maximum.at(hi, (ti[inside], tj[inside]), np.ceil(hyp[inside]))
    lo_w = ndimage.minimum_filter(lo, size=RANGE_WINDOW, mode="nearest")
    hi_w = ndimage.maximum_filter(hi, size=RANGE_WINDOW, mode="nearest")
    near = np.isfinite(lo_w)
    k_low = np.where(near, lo_w - params.range_margin, 1)  # no forward height near: an empty range
    k_high = np.where(near, hi_w + params.range_margin, 0)
    k_low = np.clip(k_low, 0, heights.n - 1).astype(np.int32)
    k_high = np.clip(k_high, -1, heights.n - 1).astype(np.int32)
    try:
        bgeom = SweepGeometry(tgt_model, ref_model, tgrid, heights, tolerance_px=params.tolerance_px)
        bwindow = _open_window(bgeom, job.reference_path, job.reference_band, "target")
        quantisers = (fwd.quantisers[1], fwd.quantisers[0]) if fwd.quantisers is not None else None
        histogram = fwd.histogram.T.copy() if fwd.histogram is not None else None
        back = _match_level(timg, bgeom, bwindow, heights, params, k_low, k_high, None, progress, quantisers,
                            histogram, swapped=True)
    except (InputError, NoOverlapError):  # the target's pixels see no valid reference pixel: nothing is confirmed
        return keep
    other = back.hypothesis[ti, tj]
    return inside & np.isfinite(other) & (np.abs(other - hyp) <= params.lr_threshold)
