"""Point clouds from height maps, and the files they are written to (LAS, GeoPackage, GeoTIFF DSM).

A height map is what the matcher gives for a window of the reference image: a
float32 array of ellipsoidal heights (m), NaN where no height was found, whose
pixel ``(i, j)`` is the reference pixel ``(col_off + j, row_off + i)``.  Image
coordinates follow GDAL: ``(0, 0)`` is the top-left *corner* of the first
pixel, so the centre of pixel ``(i, j)`` of the window is at
``(col, row) = (col_off + j + 0.5, row_off + i + 0.5)`` (what
:meth:`core.rpc.model.Rpc.project` and ``localise`` use).

* :func:`points_from_heights` localises every finite height through the
  reference sensor model (``localise(col, row, h) -> lon, lat``) and
  transforms lon/lat (WGS84 degrees) to a projected CRS, by default the UTM
  zone of the median point (:func:`utm_crs`).  ``z`` is the *ellipsoidal*
  height (WGS84, m), or the EGM96 / EGM2008 geoid height where asked
  (``vertical``: PROJ's geoid grid, :mod:`core.vertical`); ``h`` always stays
  the ellipsoidal height.
* :func:`write_las` (LAS 1.4; its CRS says what z is: 3-D for ellipsoidal
  heights, compound for geoid heights), :func:`write_points_gpkg` (GeoPackage PointZ)
  write a :class:`PointSet`; :func:`rasterise_dsm` grids it into a
  :class:`Dsm` (median height per cell), :func:`write_dsm` writes that;
  :func:`write_height_map` writes the height map itself in image geometry,
  with the reference RPC shifted to the window so that GDAL georeferences it.

Every file is written atomically (:mod:`core.io.outputs`): on an error
nothing half-written is left and an existing file is untouched.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyproj

from ..errors import InputError
from ..io import las as _las
from ..io.gpkg import write_gpkg_points
from ..io.raster import write_geotiff
from ..transform import transform_arrays
from ..vertical import DATUM_NAMES, check_datum, convert_heights, crs_with_datum

__all__ = [
    "DSM_NODATA",
    "Dsm",
    "PointSet",
    "point_cloud_summary",
    "points_from_heights",
    "rasterise_dsm",
    "stretch_between",
    "stretch_to_uint16",
    "utm_crs",
    "write_dsm",
    "write_height_map",
    "write_las",
    "write_points_gpkg",
]

#: the no-data value written into DSM and height-map GeoTIFFs (m); in memory, empty cells are NaN
DSM_NODATA = -9999.0
#: percentiles (%) between which :func:`stretch_to_uint16` maps values linearly onto 0 .. 65535
INTENSITY_PERCENTILES = (0.5, 99.5)
#: points localised per call of the sensor model (bounds the memory of the Newton solve: ~1 kB a point)
_LOCALISE_CHUNK = 500_000
#: a DSM grid may have this many cells at most (float32 + int32 counts: ~3.2 GB)
MAX_DSM_CELLS = 400_000_000
#: the vertical datums z may be in: WGS84 ellipsoidal heights, EGM96 or EGM2008 geoid heights
VERTICAL = ("ellipsoid", "egm96", "egm2008")
_WGS84 = pyproj.CRS.from_epsg(4326)


# --- CRS ------------------------------------------------------------------------------------------------
def utm_crs(lon: float, lat: float) -> pyproj.CRS:
    """The WGS84 UTM zone of a point: EPSG:326zz north of the equator (lat >= 0), EPSG:327zz south of it.

    Zone ``zz = floor((lon + 180) / 6) + 1`` with lon wrapped into [-180, 180), 1 .. 60 (lon 180 is zone 1's
    west edge again).  The regular 6-degree zones of the EPSG definitions are used, without the Norway
    (32V) and Svalbard (31X-37X) exceptions of the military grid; beyond 84 N / 80 S, where UPS would be the
    usual choice, the UTM zone is still returned.

    Args:
        lon, lat: degrees WGS84.
    """
    lon, lat = float(lon), float(lat)
    if not (math.isfinite(lon) and math.isfinite(lat)) or abs(lat) > 90.0:
        raise InputError(f"({lon}, {lat}) is no longitude/latitude in degrees.",
                         "Give a longitude and a latitude (-90 .. 90) in degrees.")
    wrapped = (lon + 180.0) % 360.0 - 180.0
    zone = min(int(math.floor((wrapped + 180.0) / 6.0)) + 1, 60)
    return pyproj.CRS.from_epsg((32600 if lat >= 0.0 else 32700) + zone)


def _as_crs(crs) -> pyproj.CRS:
    try:
        return crs if isinstance(crs, pyproj.CRS) else pyproj.CRS(crs)
    except pyproj.exceptions.CRSError as err:
        raise InputError(f"{crs!r} is no coordinate reference system PROJ knows: {err}.",
                         'Give an EPSG code ("EPSG:32632"), a WKT or a pyproj CRS.') from err


def _check_vertical(vertical: str, crs: pyproj.CRS) -> str:
    vertical = check_datum(vertical, "the points")
    if crs.is_vertical or crs.is_compound or len(crs.axis_info) > 2:
        raise InputError(f"The CRS {crs.name} has a vertical datum of its own; here that is the heights' datum.",
                         "Give a horizontal CRS (e.g. the UTM zone, EPSG:326xx) and the vertical datum apart "
                         "(ellipsoid, egm96 or egm2008).")
    return vertical


# --- points -----------------------------------------------------------------------------------------------
@dataclass(eq=False)
class PointSet:
    """Points with their ground coordinates in two systems and the reference pixel they came from.

    Attributes:
        x, y: horizontal coordinates in ``crs`` (metres for a projected CRS), float64.
        z: the height (m) in ``vertical_datum``, float64 (equal to ``h`` for ellipsoidal heights).
        lon, lat: WGS84 degrees; h: ellipsoidal height (m).
        col, row: the reference image position (GDAL pixel coordinates: pixel centres at ``j + 0.5``).
        crs: the CRS of x, y (horizontal).
        attributes: per-point arrays (e.g. "cost", "reference_intensity", "target_intensity").
        vertical_datum: the datum of z: "ellipsoid" (default), "egm96" or "egm2008".
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    lon: np.ndarray
    lat: np.ndarray
    h: np.ndarray
    col: np.ndarray
    row: np.ndarray
    crs: pyproj.CRS
    attributes: dict[str, np.ndarray] = field(default_factory=dict)
    vertical_datum: str = "ellipsoid"

    def __post_init__(self):
        self.vertical_datum = check_datum(self.vertical_datum, "the points")
        for name in ("x", "y", "z", "lon", "lat", "h", "col", "row"):
            setattr(self, name, np.asarray(getattr(self, name), np.float64).ravel())
        n = self.x.size
        bad = [name for name in ("y", "z", "lon", "lat", "h", "col", "row") if getattr(self, name).size != n]
        self.attributes = {str(k): np.asarray(v).ravel() for k, v in (self.attributes or {}).items()}
        bad += [k for k, v in self.attributes.items() if v.size != n]
        if bad:
            raise InputError(f"The point arrays {', '.join(bad)} do not have the {n} points of x.")
        self.crs = _as_crs(self.crs)

    def __len__(self) -> int:
        return int(self.x.size)

    def select(self, which) -> PointSet:
        """The points a boolean mask or an index array selects (attributes too)."""
        return PointSet(self.x[which], self.y[which], self.z[which], self.lon[which], self.lat[which],
                        self.h[which], self.col[which], self.row[which], self.crs,
                        {k: v[which] for k, v in self.attributes.items()}, self.vertical_datum)

    @property
    def crs_with_heights(self) -> pyproj.CRS:
        """The CRS that says what z is: ``crs`` made 3-D (ellipsoidal heights) or compound with the geoid's
        vertical CRS (:func:`core.vertical.crs_with_datum`)."""
        return crs_with_datum(self.crs, self.vertical_datum)


def _median_lonlat(lon: np.ndarray, lat: np.ndarray) -> tuple[float, float]:
    """Median lon/lat, degrees; lon unwrapped around the first point so that a cloud across 180 E works."""
    rel = (lon - lon[0] + 180.0) % 360.0 - 180.0
    return float(np.median(rel) + lon[0]), float(np.median(lat))


def _no_points(crs, attrs: Mapping, vertical: str) -> PointSet:
    target = _as_crs(crs)
    vertical = _check_vertical(vertical, target)
    e = [np.zeros(0) for _ in range(8)]
    return PointSet(*e, target, {k: np.asarray(v).ravel()[:0] for k, v in attrs.items()}, vertical)


def points_from_heights(model, height_map, window=(0, 0), crs=None, attributes: Mapping | None = None,
                        pixel_cols=None, pixel_rows=None, vertical: str = "ellipsoid",
                        on_failure: str = "raise", allow_empty: bool = False) -> PointSet:
    """Localise every finite height of a height map into a point.

    Pixel ``(i, j)`` of ``height_map`` is the reference pixel centred at
    ``(col, row) = (col_off + j + 0.5, row_off + i + 0.5)`` (GDAL pixel coordinates of the whole reference
    image); ``model.localise(col, row, h)`` gives lon/lat (WGS84 degrees), which pyproj (``always_xy``)
    transforms to ``crs``.

    Args:
        model: the reference image's sensor model (:class:`core.sensor.SensorModel`).
        height_map: 2-D WGS84 ellipsoidal heights (m), NaN (or inf) where there is none.
        window: (col_off, row_off) of the height map in the reference image, pixels.
        crs: the CRS of x, y; default the UTM zone (:func:`utm_crs`) of the median point.
        attributes: per-pixel arrays of ``height_map``'s shape (matching cost, intensities, ...), kept for
            the points.
        pixel_cols, pixel_rows: arrays of ``height_map``'s shape giving each pixel's reference position in
            GDAL pixel coordinates of the whole image (the window offset is *not* added): for a height map on
            a resampled grid.  Pixels where they are not finite are skipped.
        vertical: the datum of z: "ellipsoid" (default: the WGS84 ellipsoidal height, as given), "egm96" or
            "egm2008" (geoid heights, ``z = h - N`` through PROJ's geoid grid; DependencyError naming the grid
            where it is missing).  ``h`` stays the ellipsoidal height.
        on_failure: "raise": a pixel the model cannot localise raises its typed error (see
            :mod:`core.sensor`); "drop": such pixels are left out.
        allow_empty: False: no point to make raises InputError; True: an empty PointSet (one tile of many;
            ``crs`` must then be given).
    Returns:
        the points in row-major order of the height map.
    """
    heights = np.asarray(height_map, np.float64)
    if heights.ndim != 2:
        raise InputError(f"The height map must be a 2-D array, not {heights.ndim}-D.")
    if on_failure not in ("raise", "drop"):
        raise InputError(f"on_failure={on_failure!r}: use 'raise' or 'drop'.")
    col_off, row_off = (float(v) for v in window)
    keep = np.isfinite(heights)
    if (pixel_cols is None) != (pixel_rows is None):
        raise InputError("Give both pixel_cols and pixel_rows, or neither.")
    if pixel_cols is not None:
        pc, pr = np.asarray(pixel_cols, np.float64), np.asarray(pixel_rows, np.float64)
        if pc.shape != heights.shape or pr.shape != heights.shape:
            raise InputError(f"pixel_cols/pixel_rows have shapes {pc.shape}/{pr.shape}, the height map "
                             f"{heights.shape}.")
        keep &= np.isfinite(pc) & np.isfinite(pr)
    attrs = {}
    for name, values in (attributes or {}).items():
        values = np.asarray(values)
        if values.shape != heights.shape:
            raise InputError(f"The attribute {name!r} has shape {values.shape}, the height map {heights.shape}.",
                             "Give per-pixel arrays of the height map's shape.")
        attrs[str(name)] = values
    rows_i, cols_j = np.nonzero(keep)
    if rows_i.size == 0 and allow_empty and crs is not None:
        return _no_points(crs, attrs, vertical)
    if rows_i.size == 0:
        raise InputError("The height map has no valid height: no point to make.",
                         "Check the matching result (every pixel is NaN) and the window.")
    if pixel_cols is None:
        col, row = col_off + cols_j + 0.5, row_off + rows_i + 0.5
    else:
        col, row = pc[rows_i, cols_j], pr[rows_i, cols_j]
    h = heights[rows_i, cols_j]
    lon, lat = np.empty_like(h), np.empty_like(h)
    for s in range(0, h.size, _LOCALISE_CHUNK):
        part = slice(s, s + _LOCALISE_CHUNK)
        lon[part], lat[part] = model.localise(col[part], row[part], h[part],
                                              on_failure="raise" if on_failure == "raise" else "nan")
    ok = np.isfinite(lon) & np.isfinite(lat)
    if not ok.all():
        rows_i, cols_j, col, row, h, lon, lat = (a[ok] for a in (rows_i, cols_j, col, row, h, lon, lat))
        if h.size == 0 and allow_empty and crs is not None:
            return _no_points(crs, attrs, vertical)
        if h.size == 0:
            raise InputError("No valid height of the height map could be localised by the sensor model.",
                             "Check that the heights lie in the model's height range and the window in its image.")
    target = utm_crs(*_median_lonlat(lon, lat)) if crs is None else _as_crs(crs)
    vertical = _check_vertical(vertical, target)
    x, y = transform_arrays(pyproj.Transformer.from_crs(_WGS84, target, always_xy=True), lon, lat)
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise InputError(f"Some points lie outside the domain of the CRS {target.name}.",
                         "Choose a CRS that covers the area (the default UTM zone does).")
    z = convert_heights(lon, lat, h, "ellipsoid", vertical)
    return PointSet(x, y, z, lon, lat, h, col, row, target,
                    {k: v[rows_i, cols_j] for k, v in attrs.items()}, vertical)


# --- LAS --------------------------------------------------------------------------------------------------
def stretch_to_uint16(values, percentiles: tuple[float, float] = INTENSITY_PERCENTILES) -> np.ndarray:
    """Values mapped linearly onto 0 .. 65535 between two of their percentiles (robust to outliers).

    ``lo, hi`` = the 0.5 % and 99.5 % percentiles of the finite values (by default): ``lo`` -> 0, ``hi`` ->
    65535, values beyond clip, non-finite values -> 0.  All finite values equal (or none): all 0.
    """
    v = np.asarray(values, np.float64)
    finite = np.isfinite(v)
    if not finite.any():
        return np.zeros(v.shape, np.uint16)
    lo, hi = np.percentile(v[finite], percentiles)
    return stretch_between(v, lo, hi)


def stretch_between(values, lo: float, hi: float) -> np.ndarray:
    """Values mapped linearly onto 0 .. 65535 from ``lo`` to ``hi`` (beyond: clipped; non-finite: 0; all 0 where
    ``hi <= lo``): :func:`stretch_to_uint16` with its percentiles given (a cloud written tile by tile)."""
    v = np.asarray(values, np.float64)
    out = np.zeros(v.shape, np.uint16)
    finite = np.isfinite(v)
    if not (finite.any() and hi > lo):
        return out
    scaled = np.clip((v[finite] - lo) * (65535.0 / (hi - lo)), 0.0, 65535.0)
    out[finite] = np.rint(scaled).astype(np.uint16)
    return out


def write_las(path: str | os.PathLike, points: PointSet, intensity=None,
              extra: Sequence[str] | Mapping[str, np.ndarray] | None = None, classification=None) -> Path:
    """Write points to a LAS 1.4 file (point format 6, coordinates to 1 mm, the CRS as a WKT VLR), LAZ where
    ``path`` ends in ``.laz``.  The CRS says what z is (:attr:`PointSet.crs_with_heights`): the points' CRS with
    an ellipsoidal height axis (3-D), or compound with EGM96 height (EPSG:5773) / EGM2008 height (EPSG:3855).

    Args:
        points: points in a projected CRS (LAS stores x, y, z as integers of 1 mm here); z in m of
            ``points.vertical_datum``.
        intensity: per-point values, or the name of one of ``points.attributes``, stored as LAS intensity
            after :func:`stretch_to_uint16` (0.5-99.5 percentile stretch onto 0 .. 65535); None: no intensity.
        extra: extra dimensions (float32): names of ``points.attributes``, or name -> per-point array.
            None: every attribute (except one given as ``intensity`` by name).
        classification: optional per-point ASPRS classes (uint8).
    """
    if not isinstance(points, PointSet):
        raise InputError("write_las takes a PointSet (see points_from_heights).")
    if not points.crs.is_projected:
        raise InputError(f"The points are in {points.crs.name}, not a projected CRS; LAS coordinates are stored "
                         "to 1 mm here.", "Make the points in a projected CRS (the default UTM zone).")
    n = len(points)
    if isinstance(intensity, str):
        if intensity not in points.attributes:
            raise InputError(f"The points have no attribute {intensity!r} for the intensity.",
                             f"Use one of: {', '.join(points.attributes) or 'none'}.")
        intensity_name, intensity = intensity, points.attributes[intensity]
    else:
        intensity_name = None
    if extra is None:
        extra = {k: v for k, v in points.attributes.items() if k != intensity_name}
    elif not isinstance(extra, Mapping):
        missing = [k for k in extra if k not in points.attributes]
        if missing:
            raise InputError(f"The points have no attribute {', '.join(map(repr, missing))}.",
                             f"Use some of: {', '.join(points.attributes) or 'none'}.")
        extra = {k: points.attributes[k] for k in extra}
    standard = {"x", "y", "z", "intensity", "return_number", "number_of_returns", "synthetic", "key_point",
                "withheld", "overlap", "scanner_channel", "scan_direction_flag", "edge_of_flight_line",
                "classification", "user_data", "scan_angle", "point_source_id", "gps_time"}
    dims = {}
    for name, values in extra.items():
        values = np.asarray(values).ravel()
        if values.size != n:
            raise InputError(f"The extra dimension {name!r} has {values.size} values for {n} points.")
        if name.lower() in standard or not 0 < len(name.encode()) <= 32:
            raise InputError(f"{name!r} cannot name a LAS extra dimension.",
                             "Use a name of 1 to 32 characters that is no standard LAS dimension.")
        dims[name] = values
    if intensity is not None:
        intensity = np.asarray(intensity).ravel()
        if intensity.size != n:
            raise InputError(f"The intensity has {intensity.size} values for {n} points.")
        intensity = stretch_to_uint16(intensity)
    return _las.write_las(path, points.x, points.y, points.z, points.crs_with_heights, classification=classification,
                          intensity=intensity, extra=dims)


# --- DSM --------------------------------------------------------------------------------------------------
@dataclass(eq=False)
class Dsm:
    """A north-up grid of heights (pixel-is-area), cells aligned to multiples of the resolution.

    Attributes:
        array: float32 heights (m, in ``vertical_datum``), NaN in empty cells (``nodata`` in files).
        count: int32 number of points in each cell (0 also in cells filled by ``fill_holes``).
        geotransform: GDAL geotransform ``(x0, res, 0, y_top, 0, -res)`` in ``crs`` units.
        crs: the points' CRS.
        nodata: the value :func:`write_dsm` writes into empty cells.
        vertical_datum: the datum of the heights ("ellipsoid", "egm96", "egm2008"; the points').
    """

    array: np.ndarray
    count: np.ndarray
    geotransform: tuple[float, float, float, float, float, float]
    crs: pyproj.CRS
    nodata: float = DSM_NODATA
    vertical_datum: str = "ellipsoid"

    @property
    def resolution(self) -> float:
        return float(self.geotransform[1])

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the grid's outer edges, ``crs`` units."""
        x0, res, _, top, _, _ = self.geotransform
        rows, cols = self.array.shape
        return float(x0), float(top - rows * res), float(x0 + cols * res), float(top)

    def with_nodata(self) -> np.ndarray:
        """The heights with ``nodata`` instead of NaN (float32)."""
        return np.where(np.isfinite(self.array), self.array, np.float32(self.nodata)).astype(np.float32)


def _grid_median(cell: np.ndarray, z: np.ndarray, ncells: int) -> tuple[np.ndarray, np.ndarray]:
    """Median of z per cell index (mean of the two middle values for even counts); NaN, 0 where empty."""
    order = np.lexsort((z, cell))
    cs, zs = cell[order], z[order]
    starts = np.flatnonzero(np.r_[True, cs[1:] != cs[:-1]])
    counts = np.diff(np.r_[starts, cs.size])
    med = 0.5 * (zs[starts + (counts - 1) // 2] + zs[starts + counts // 2])
    out = np.full(ncells, np.nan)
    out[cs[starts]] = med
    cnt = np.zeros(ncells, np.int64)
    cnt[cs[starts]] = counts
    return out, cnt


def _fill_small_holes(array: np.ndarray, max_cells: int) -> np.ndarray:
    """Fill the empty (NaN) regions of at most ``max_cells`` cells (8-connected) from the outside in.

    Each pass gives the hole cells that touch valid cells the mean of their valid 8 neighbours (cells filled
    in earlier passes count as valid), so a one-cell hole gets the mean of its 8 neighbours.  Bigger empty
    regions stay NaN.
    """
    from scipy import ndimage

    out = array.astype(np.float64)
    valid = np.isfinite(out)
    labels, n = ndimage.label(~valid, structure=np.ones((3, 3), bool))
    if n == 0:
        return array
    sizes = np.bincount(labels.ravel())
    small = sizes <= max_cells
    small[0] = False
    todo = small[labels]
    kernel = np.ones((3, 3))
    while todo.any():
        # only the bounding box of what is left (plus a cell) needs the neighbour sums
        rr, cc = np.nonzero(todo)
        r0, r1 = max(rr.min() - 1, 0), rr.max() + 2
        c0, c1 = max(cc.min() - 1, 0), cc.max() + 2
        v, ok, t = out[r0:r1, c0:c1], valid[r0:r1, c0:c1], todo[r0:r1, c0:c1]
        total = ndimage.convolve(np.where(ok, v, 0.0), kernel, mode="constant", cval=0.0)
        n_ok = ndimage.convolve(ok.astype(np.float64), kernel, mode="constant", cval=0.0)
        ready = t & (n_ok > 0)
        if not ready.any():  # pragma: no cover - a small hole always borders valid cells unless all is empty
            break
        v[ready] = total[ready] / n_ok[ready]
        ok |= ready
        t &= ~ready
    return out.astype(np.float32)


def rasterise_dsm(points: PointSet, resolution: float, bounds=None, fill_holes: int = 0) -> Dsm:
    """Grid points into a DSM: each cell the median z of the points that fall into it.

    Cells are aligned to multiples of ``resolution``: cell ``(r, c)`` covers
    ``x0 + c * res <= x < x0 + (c + 1) * res`` and ``top - (r + 1) * res <= y < top - r * res`` with ``x0`` and
    ``top`` multiples of ``res`` (north-up, pixel-is-area), so DSMs of neighbouring tiles line up.

    Args:
        points: the points (x, y in their CRS; z the WGS84 ellipsoidal height, m).
        resolution: cell size in the CRS's units (m for UTM).
        bounds: (xmin, ymin, xmax, ymax) of the grid, widened outwards to multiples of ``resolution``; points
            outside are left out.  None: the points' extent.
        fill_holes: empty regions of at most this many cells (8-connected) are filled with the mean of their
            neighbours (from the outside in); 0 (default): no filling.  Filled cells keep ``count`` 0.
    """
    res = float(resolution)
    if not (math.isfinite(res) and res > 0):
        raise InputError(f"The DSM resolution {resolution} is not a positive number.",
                         "Give the cell size in the points' CRS units (m for UTM).")
    if int(fill_holes) < 0:
        raise InputError(f"fill_holes={fill_holes} is negative.", "Give 0 (no filling) or a hole size in cells.")
    ok = np.isfinite(points.x) & np.isfinite(points.y) & np.isfinite(points.z)
    x, y, z = points.x[ok], points.y[ok], points.z[ok]
    if bounds is None:
        if x.size == 0:
            raise InputError("There is no point to grid into a DSM.", "Check the matching result.")
        cx0, cx1 = math.floor(x.min() / res), math.floor(x.max() / res) + 1
        cy0, cy1 = math.floor(y.min() / res), math.floor(y.max() / res) + 1
    else:
        xmin, ymin, xmax, ymax = (float(v) for v in bounds)
        if not (xmax > xmin and ymax > ymin):
            raise InputError(f"The DSM bounds {tuple(bounds)} are empty.", "Give (xmin, ymin, xmax, ymax).")
        cx0, cx1 = math.floor(xmin / res), math.ceil(xmax / res)
        cy0, cy1 = math.floor(ymin / res), math.ceil(ymax / res)
    cols, rows = cx1 - cx0, cy1 - cy0
    if cols * rows > MAX_DSM_CELLS:
        raise InputError(f"A DSM of {cols} x {rows} cells at {res} is too large.",
                         "Choose a coarser resolution or smaller bounds.")
    c = np.floor(x / res).astype(np.int64) - cx0
    r = (cy1 - 1) - np.floor(y / res).astype(np.int64)
    inside = (c >= 0) & (c < cols) & (r >= 0) & (r < rows)
    med, cnt = _grid_median(r[inside] * cols + c[inside], z[inside], rows * cols)
    array = med.reshape(rows, cols).astype(np.float32)
    if fill_holes:
        array = _fill_small_holes(array, int(fill_holes))
    geotransform = (cx0 * res, res, 0.0, cy1 * res, 0.0, -res)
    return Dsm(array, cnt.reshape(rows, cols).astype(np.int32), geotransform, points.crs,
               vertical_datum=points.vertical_datum)


def _raster_crs(crs: pyproj.CRS, datum: str) -> pyproj.CRS:
    """The CRS a GeoTIFF or GeoPackage gets: compound with the geoid's vertical CRS for geoid heights; the
    horizontal CRS for ellipsoidal heights (QGIS 3.22 takes a 3-D projected CRS for a custom one without its
    EPSG code; the metadata say the heights are ellipsoidal)."""
    return crs if datum == "ellipsoid" else crs_with_datum(crs, datum)


def _vertical_label(datum: str) -> str:
    return {"ellipsoid": "WGS84 ellipsoid", "egm96": "EGM96 geoid (EPSG:5773)",
            "egm2008": "EGM2008 geoid (EPSG:3855)"}[datum]


def dsm_metadata(datum: str, metadata: Mapping[str, str] | None = None) -> dict:
    """The metadata a DSM GeoTIFF carries: what it holds and its vertical datum (and ``metadata``)."""
    md = {"SARSTEREO_CONTENT": f"DSM, median height per cell (m, {DATUM_NAMES[datum]})",
          "SARSTEREO_VERTICAL": _vertical_label(datum)}
    md.update(metadata or {})
    return md


def write_dsm(path: str | os.PathLike, dsm: Dsm, metadata: Mapping[str, str] | None = None) -> Path:
    """Write a DSM as a float32 GeoTIFF (no-data ``dsm.nodata`` in empty cells, its CRS), atomically.  Geoid
    heights get the compound CRS (horizontal + EGM96 / EGM2008 height); ``SARSTEREO_VERTICAL`` says the datum."""
    datum = check_datum(dsm.vertical_datum, "the DSM")
    md = dsm_metadata(datum, metadata)
    return write_geotiff(path, dsm.with_nodata(), geotransform=dsm.geotransform,
                         crs=_raster_crs(dsm.crs, datum).to_wkt(),
                         nodata=dsm.nodata, metadata=md, description="height")


# --- height map in image geometry -----------------------------------------------------------------------
def height_map_georeference(shape, window=(0, 0), reference_rpc=None, step: float = 1.0,
                            metadata: Mapping[str, str] | None = None):
    """(RPC or None, metadata) of a height map of ``shape`` (rows, cols) at ``window`` on a grid of ``step``: see
    :func:`write_height_map` (also what the tile-by-tile writer gives its height map)."""
    step = float(step)
    if not (math.isfinite(step) and step > 0):
        raise InputError(f"The grid step {step} is not positive.")
    col_off, row_off = (float(v) for v in window)
    rpc = None
    if reference_rpc is not None:
        rows, cols = (int(v) for v in shape)
        # RPC image coordinates are pixel-centre based (corner-based col = sample + 0.5, see Rpc.project), and
        # corner-based file x = (corner-based image col - col_off) / step
        rpc = reference_rpc.copy(samp_off=(reference_rpc.samp_off + 0.5 - col_off) / step - 0.5,
                                 line_off=(reference_rpc.line_off + 0.5 - row_off) / step - 0.5,
                                 samp_scale=reference_rpc.samp_scale / step,
                                 line_scale=reference_rpc.line_scale / step, image_size=(cols, rows))
    md = {"SARSTEREO_CONTENT": "height map in reference image geometry (m, WGS84 ellipsoidal)",
          "SARSTEREO_WINDOW": f"{col_off:g} {row_off:g}", "SARSTEREO_VERTICAL": "WGS84 ellipsoid"}
    if step != 1.0:
        md["SARSTEREO_GRID_STEP"] = f"{step:g}"
    md.update(metadata or {})
    return rpc, md


def write_height_map(path: str | os.PathLike, height_map, window=(0, 0), reference_rpc=None,
                     nodata: float = DSM_NODATA, metadata: Mapping[str, str] | None = None,
                     step: float = 1.0) -> Path:
    """Write a height map (m, WGS84 ellipsoidal) as a float32 GeoTIFF in the reference image's geometry.

    NaN is written as ``nodata``.  With ``reference_rpc`` (a :class:`core.rpc.model.Rpc` of the whole
    reference image) the file carries that RPC shifted to the window (``SAMP_OFF - col_off``,
    ``LINE_OFF - row_off``; on a grid of ``step`` also scaled, about GDAL's pixel-centre RPC origin), so that
    GDAL's RPC transformer gives for file pixel ``(j, i)`` the ground of reference pixel
    ``(col_off + j step, row_off + i step)``.

    Args:
        window: (col_off, row_off) of the height map in the reference image, pixels.
        step: reference pixels per height-map pixel (a resampled grid: file pixel ``(j, i)`` covers reference
            columns ``col_off + j step .. col_off + (j + 1) step``); the RPC's offsets and scales are divided
            by it accordingly.
    """
    heights = np.asarray(height_map, np.float32)
    if heights.ndim != 2:
        raise InputError(f"The height map must be a 2-D array, not {heights.ndim}-D.")
    rpc, md = height_map_georeference(heights.shape, window, reference_rpc, step, metadata)
    out = np.where(np.isfinite(heights), heights, np.float32(nodata)).astype(np.float32)
    return write_geotiff(path, out, nodata=nodata, metadata=md, rpc=rpc, description="height")


# --- GeoPackage -----------------------------------------------------------------------------------------
def write_points_gpkg(path: str | os.PathLike, points: PointSet, layer: str = "points",
                      fields: Sequence[str] | None = None) -> Path:
    """Write points as a GeoPackage PointZ layer (x, y in the points' CRS, z in m of ``points.vertical_datum``:
    geoid heights get the compound CRS, ellipsoidal heights the horizontal one), with its R-tree index.

    Every feature carries ``col`` and ``row`` (its reference pixel position) and the chosen attributes (NaN
    is written as NULL).  Written by :func:`core.io.gpkg.write_gpkg_points`: no Python code per feature
    (1 million points: ``benchmarks/bench_gpkg.py``).

    Args:
        layer: the layer's name.
        fields: names of ``points.attributes`` to write; None: all of them.
    """
    names = list(points.attributes) if fields is None else list(fields)
    missing = [k for k in names if k not in points.attributes]
    if missing:
        raise InputError(f"The points have no attribute {', '.join(map(repr, missing))}.",
                         f"Use some of: {', '.join(points.attributes) or 'none'}.")
    columns = {"col": points.col, "row": points.row}
    for name in names:
        if name.lower() in ("col", "row", "fid", "geom"):
            raise InputError(f"The attribute name {name!r} is taken in the GeoPackage layer.",
                             "Rename the attribute.")
        columns[name] = points.attributes[name]
    return write_gpkg_points(path, points.x, points.y, points.z, _raster_crs(points.crs, points.vertical_datum),
                             columns, layer)


# --- summary --------------------------------------------------------------------------------------------
#: the z quantiles (%) :func:`point_cloud_summary` reports
SUMMARY_QUANTILES = (1, 5, 25, 50, 75, 95, 99)


def point_cloud_summary(points: PointSet) -> dict:
    """Plain numbers about a point cloud, for reports (JSON-ready).

    Keys: ``count``; ``crs`` (its name) and ``epsg`` (or None); ``vertical_datum`` (of z); ``bounds`` (xmin, ymin,
    xmax, ymax) in the CRS; ``lonlat_bounds`` (degrees); ``z_min``, ``z_max``, ``z_mean`` (m); ``z_quantiles``
    {"p1": ..., "p50": ..., "p99": ...} (m); ``attributes`` (names).  Empty clouds: None for the numbers.
    """
    n = len(points)
    out = {"count": n, "crs": points.crs.name, "epsg": points.crs.to_epsg(), "attributes": list(points.attributes),
           "vertical_datum": points.vertical_datum,
           "bounds": None, "lonlat_bounds": None, "z_min": None, "z_max": None, "z_mean": None,
           "z_quantiles": {f"p{q}": None for q in SUMMARY_QUANTILES}}
    if n == 0:
        return out
    out["bounds"] = tuple(float(v) for v in (points.x.min(), points.y.min(), points.x.max(), points.y.max()))
    out["lonlat_bounds"] = tuple(float(v) for v in (points.lon.min(), points.lat.min(),
                                                    points.lon.max(), points.lat.max()))
    out["z_min"], out["z_max"], out["z_mean"] = float(points.z.min()), float(points.z.max()), float(points.z.mean())
    qs = np.percentile(points.z, SUMMARY_QUANTILES)
    out["z_quantiles"] = {f"p{q}": float(v) for q, v in zip(SUMMARY_QUANTILES, qs)}
    return out
