"""Digital elevation models: read with GDAL, sample bilinearly, always in ellipsoidal heights.

A :class:`Dem` holds one band in memory, in any CRS GDAL and PROJ know.
:meth:`Dem.height` takes WGS84 longitude/latitude (degrees), transforms them to
the DEM's CRS with pyproj (``always_xy``), interpolates bilinearly between the
four surrounding cell centres (GDAL's convention: cell ``(i, j)`` is centred at
``geotransform`` applied to ``(j + 0.5, i + 0.5)``) and returns *ellipsoidal*
heights in metres (WGS84, EPSG:4979).

DEMs of geoid heights (``vertical_datum="egm96"`` or ``"egm2008"``) are
converted point by point with PROJ's vertical transformation
(``EPSG:4326+5773`` or ``EPSG:4326+3855`` -> ``EPSG:4979``: h = H + N).  When the
geoid grid PROJ needs is not installed, :class:`~..errors.DependencyError`
names the grid -- PROJ would otherwise silently apply a zero "ballpark" shift.

NaN is returned outside the lattice of cell centres and where any cell that
contributes to the interpolation is nodata (or masked); a point on the centre
or edge of valid cells next to nodata keeps its value.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from osgeo import gdal
from pyproj import CRS, Transformer
from pyproj.exceptions import CRSError

from .. import vertical as _vertical
from ..errors import InputError
from ..transform import transform_arrays
from .raster import is_gdal_connection

__all__ = ["VERTICAL_DATUMS", "Dem"]

#: vertical datums a DEM may be in, and the compound CRS of its geoid heights (None: ellipsoidal)
VERTICAL_DATUMS = _vertical.VERTICAL_DATUMS
_DATUM_NAMES = _vertical.DATUM_NAMES
_WGS84 = CRS.from_epsg(4326)
_EXACT_RANGE_CELLS = 4_000_000
_NEGLIGIBLE_WEIGHT = 1e-9  # bilinear weights below this are round-off (points on a cell centre or edge)
_LOSSLESS_FLOAT32 = (gdal.GDT_Byte, gdal.GDT_Int16, gdal.GDT_UInt16, gdal.GDT_Float32)


def _geoid_transformer(vertical_datum: str) -> Transformer | None:
    """The geoid-height -> ellipsoidal-height transformer, or a clear error naming the missing grid."""
    return _vertical.geoid_transformer(vertical_datum)


def _declared_datum(crs: CRS, source: str) -> str | None:
    """The vertical datum a CRS declares (:func:`core.vertical.declared_datum`): "egm96"/"egm2008" (compound
    CRS with that geoid), "ellipsoid" (a 3-D geographic or projected CRS), or None where it declares none."""
    return _vertical.declared_datum(crs, f"the DEM {source}")


class Dem:
    """A DEM in memory: bilinear ellipsoidal heights at WGS84 lon/lat.

    Attributes:
        vertical_datum: ``"ellipsoid"``, ``"egm96"`` or ``"egm2008"`` -- the
            datum of the stored heights (:meth:`height` always returns
            ellipsoidal heights); reports quote it.
        datum_note: how the datum was found (declared by the file, or assumed), for the log.
        crs: the horizontal CRS of the grid (pyproj CRS).
        geotransform: GDAL geotransform of the grid (corner-based).
        shape: (rows, cols).
        source: the file the DEM was read from, or ``"array"``.
    """

    def __init__(self, array, geotransform, crs="EPSG:4326", vertical_datum: str = "ellipsoid",
                 nodata: float | None = None, source: str = "array", band: int = 1):
        datum = str(vertical_datum).strip().lower()
        if datum not in VERTICAL_DATUMS and datum != "auto":
            raise InputError(f"Unknown vertical datum {vertical_datum!r} for the DEM {source}.",
                             f"Use auto (read from the file) or one of {', '.join(VERTICAL_DATUMS)}.")
        z = np.asarray(array)
        if z.ndim != 2 or z.shape[0] < 2 or z.shape[1] < 2:
            raise InputError(f"The DEM {source} must be a 2-D grid of at least 2 x 2 cells; it has shape {z.shape}.")
        # one private copy; float32 is kept where it holds the heights exactly (evaluation is float64)
        z = np.array(z, dtype=np.float32 if z.dtype == np.float32 else np.float64, copy=True)
        if nodata is not None and not math.isnan(float(nodata)):
            z[z == nodata] = np.nan
        z[~np.isfinite(z)] = np.nan
        gt = tuple(float(v) for v in geotransform)
        det = gt[1] * gt[5] - gt[2] * gt[4] if len(gt) == 6 else 0.0
        if not all(math.isfinite(v) for v in gt) or not math.isfinite(det) or det == 0.0:
            raise InputError(f"The DEM {source} has an unusable geotransform {gt}.",
                             "Give a georeferenced DEM (GeoTIFF with a geotransform).")
        try:
            full_crs = crs if isinstance(crs, CRS) else CRS.from_user_input(crs)
        except CRSError as err:
            raise InputError(f"The CRS {crs!r} of the DEM {source} is not understood: {err}.") from err
        declared = _declared_datum(full_crs, source)
        self.datum_note = ""
        if datum == "auto":
            if declared is None:
                datum = "egm96"
                self.datum_note = (f"The DEM {Path(source).name} declares no vertical datum; EGM96 geoid heights "
                                   "are assumed (SRTM's datum; the Copernicus DEM uses EGM2008: say so if it is one).")
            else:
                datum = declared
                self.datum_note = f"The DEM {Path(source).name} declares {_DATUM_NAMES[datum]}."
        elif declared is not None and declared != datum:
            raise InputError(
                f"The DEM {source} declares {_DATUM_NAMES[declared]} in its CRS, but {_DATUM_NAMES[datum]} "
                "were asked for.",
                f"Leave the DEM's vertical datum to auto (read from the file), or choose {declared}.")
        horizontal = _vertical.horizontal_crs(full_crs)
        if not (horizontal.is_geographic or horizontal.is_projected):
            raise InputError(f"The CRS of the DEM {source} ({horizontal.name}) is neither geographic nor projected.")

        self._z = z
        self.geotransform = gt
        self._inv = (gt[5] / det, -gt[2] / det, -gt[4] / det, gt[1] / det)
        self.crs = horizontal
        self.vertical_datum = datum
        self.source = source
        self.band = band
        self.shape = z.shape
        self._identity = horizontal.equals(_WGS84, ignore_axis_order=True)
        self._to_dem = None if self._identity else Transformer.from_crs(_WGS84, horizontal, always_xy=True)
        self._to_wgs84 = None if self._identity else Transformer.from_crs(horizontal, _WGS84, always_xy=True)
        self._geoid = _geoid_transformer(datum)
        if not np.isfinite(z).any():
            raise InputError(f"The DEM {source} holds no valid height (every cell is nodata).")
        self.height_range = self._compute_height_range()
        self.cell_size_deg = self._compute_cell_size_deg()
        self.bounds_lonlat = self._compute_bounds()

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def from_array(cls, array, geotransform, crs="EPSG:4326", vertical_datum: str = "ellipsoid",
                   nodata: float | None = None) -> Dem:
        """A DEM from a 2-D array (row 0 at the top) and a GDAL geotransform (units of ``crs``).

        Heights are metres in ``vertical_datum``; ``nodata`` cells and NaN are invalid.
        """
        return cls(np.asarray(array, dtype=np.float64), geotransform, crs, vertical_datum, nodata, "array")

    @classmethod
    def open(cls, path: str | os.PathLike, band: int = 1, vertical_datum: str = "auto") -> Dem:
        """Read band ``band`` of a raster GDAL opens (GeoTIFF, VRT, ...) into memory.

        Nodata, masked cells and non-finite values become NaN; band scale/offset
        are applied.  The raster must have a CRS and a geotransform.

        Args:
            vertical_datum: ``"auto"`` (default): the datum the file's CRS declares (ellipsoidal also where
                its ``SARSTEREO_VERTICAL`` metadata says so: the plugin's DSMs), else EGM96
                (SRTM's datum), with :attr:`datum_note` saying which; or ``"ellipsoid"``,
                ``"egm96"``, ``"egm2008"`` (an error where the file declares another).
        """
        p = Path(path)
        if not p.exists() and not is_gdal_connection(path):
            raise InputError(f"The DEM {p} does not exist.", "Check the path.")
        gdal.PushErrorHandler("CPLQuietErrorHandler")
        try:
            try:
                ds = gdal.OpenEx(str(path), gdal.OF_RASTER | gdal.OF_READONLY)
            except RuntimeError:
                ds = None
            if ds is None:
                raise InputError(f"GDAL cannot open the DEM {p}: {gdal.GetLastErrorMsg().strip() or 'unknown format'}.",
                                 "Give a raster GDAL reads (GeoTIFF, VRT, ...).")
            if not 1 <= band <= ds.RasterCount:
                raise InputError(f"The DEM {p} has {ds.RasterCount} band(s); band {band} does not exist.")
            gt = ds.GetGeoTransform(can_return_null=True)
            if gt is None:
                raise InputError(f"The DEM {p} has no geotransform.", "Give a georeferenced DEM.")
            srs = ds.GetSpatialRef()
            if srs is None:
                raise InputError(f"The DEM {p} has no coordinate reference system.",
                                 "Assign its CRS (e.g. with gdal_edit.py -a_srs) and try again.")
            crs = CRS.from_wkt(srs.ExportToWkt(["FORMAT=WKT2_2018"]))
            if (ds.GetMetadataItem("SARSTEREO_VERTICAL") == "WGS84 ellipsoid" and not crs.is_compound
                    and len(crs.axis_info) == 2):
                # the plugin's own DSMs and height maps: ellipsoidal heights, said in their metadata (their CRS
                # stays 2-D, which QGIS 3.22 shows as its EPSG code)
                crs = _vertical.crs_with_datum(crs, "ellipsoid")
            b = ds.GetRasterBand(band)
            raw = b.ReadAsArray()
            if raw is None:
                raise InputError(f"GDAL cannot read band {band} of the DEM {p}: {gdal.GetLastErrorMsg().strip()}.")
            scale, offset = b.GetScale(), b.GetOffset()
            scaled = scale not in (None, 1.0) or offset not in (None, 0.0)
            lossless32 = b.DataType in _LOSSLESS_FLOAT32 and not scaled
            z = raw.astype(np.float32 if lossless32 else np.float64)
            if scaled:
                z = z * (1.0 if scale is None else scale) + (0.0 if offset is None else offset)
            nodata = b.GetNoDataValue()
            if nodata is not None:
                z[raw == nodata] = np.nan
            if b.GetMaskFlags() & ~gdal.GMF_NODATA and not b.GetMaskFlags() & gdal.GMF_ALL_VALID:
                mask = b.GetMaskBand().ReadAsArray()
                z[mask == 0] = np.nan
        finally:
            gdal.PopErrorHandler()
        return cls(z, gt, crs, vertical_datum, None, str(p), band)

    # -- queries --------------------------------------------------------------------------
    @property
    def description(self) -> str:
        """One line for reports: file, CRS and vertical datum."""
        epsg = self.crs.to_epsg()
        crs = f"EPSG:{epsg}" if epsg else self.crs.name
        conv = "" if self.vertical_datum == "ellipsoid" else ", converted to ellipsoidal heights"
        return f"DEM {Path(self.source).name} ({crs}, {_DATUM_NAMES[self.vertical_datum]}{conv})"

    def _grid_xy(self, lon, lat):
        if self._identity:
            return lon, lat
        x, y = transform_arrays(self._to_dem, lon, lat)
        y = np.asarray(y, np.float64)
        bad = ~(np.isfinite(x) & np.isfinite(y))
        x[bad] = np.nan
        y[bad] = np.nan
        return x, y

    def _bilinear(self, x, y):
        """Bilinear on the cell-centre lattice of the stored grid; x, y in the DEM CRS."""
        gt, (a, b, c, d) = self.geotransform, self._inv
        dx, dy = x - gt[0], y - gt[3]
        u = a * dx + b * dy - 0.5  # fractional column of the cell-centre lattice
        v = c * dx + d * dy - 0.5
        rows, cols = self.shape
        eps = _NEGLIGIBLE_WEIGHT  # a point on the outermost centres is inside despite round-off
        inside = (u >= -eps) & (u <= cols - 1 + eps) & (v >= -eps) & (v <= rows - 1 + eps)
        out = np.full(u.shape, np.nan)
        if not inside.any():
            return out
        u = np.clip(u[inside], 0.0, cols - 1)
        v = np.clip(v[inside], 0.0, rows - 1)
        j0 = np.minimum(np.floor(u).astype(np.intp), cols - 2)
        i0 = np.minimum(np.floor(v).astype(np.intp), rows - 2)
        fu, fv = u - j0, v - i0
        z = self._z
        total = np.zeros(u.shape)
        weight = np.zeros(u.shape)
        bad = np.zeros(u.shape, bool)
        for di, dj, w in ((0, 0, (1 - fu) * (1 - fv)), (0, 1, fu * (1 - fv)),
                          (1, 0, (1 - fu) * fv), (1, 1, fu * fv)):
            zk = z[i0 + di, j0 + dj].astype(np.float64)
            nan = np.isnan(zk)
            # A nodata cell spoils the point only if it really contributes: a weight of round-off
            # size (a point on a valid cell's centre or edge) is dropped and the rest renormalised.
            bad |= nan & (w > _NEGLIGIBLE_WEIGHT)
            total += np.where(nan, 0.0, w * np.where(nan, 0.0, zk))
            weight += np.where(nan, 0.0, w)
        with np.errstate(invalid="ignore", divide="ignore"):
            total = np.where(weight == 1.0, total, total / weight)
        total[bad] = np.nan
        out[inside] = total
        return out

    def _undulation(self, lon, lat):
        """Geoid undulation N (m) at lon/lat; 0 for an ellipsoidal DEM."""
        if self._geoid is None:
            return np.zeros_like(lon)
        _, _, h = transform_arrays(self._geoid, lon, lat, np.zeros_like(lon))
        h[~np.isfinite(h)] = np.nan
        return h

    def height(self, lon, lat):
        """Ellipsoidal height (m, WGS84) at ``lon``, ``lat`` (degrees WGS84), bilinear.

        Arrays broadcast; NaN outside the DEM's cell-centre lattice or where a
        contributing cell is nodata.
        """
        lon, lat = np.broadcast_arrays(np.asarray(lon, np.float64), np.asarray(lat, np.float64))
        shape = lon.shape
        lon, lat = lon.ravel(), lat.ravel()
        h = np.full(lon.shape, np.nan)
        ok = np.isfinite(lon) & np.isfinite(lat)
        if ok.any():
            x, y = self._grid_xy(lon[ok], lat[ok])
            h_ok = self._bilinear(x, y)
            valid = np.isfinite(h_ok)
            if valid.any() and self._geoid is not None:
                idx = np.nonzero(ok)[0][valid]
                h_ok[valid] += self._undulation(lon[idx], lat[idx])
            h[ok] = h_ok
        return h.reshape(shape)

    # -- derived properties ---------------------------------------------------------------
    def _cell_centres_lonlat(self, rows, cols):
        gt = self.geotransform
        jj, ii = np.meshgrid(np.asarray(cols, np.float64) + 0.5, np.asarray(rows, np.float64) + 0.5)
        x = gt[0] + jj * gt[1] + ii * gt[2]
        y = gt[3] + jj * gt[4] + ii * gt[5]
        if self._identity:
            return x, y
        return transform_arrays(self._to_wgs84, x, y)

    def _compute_height_range(self) -> tuple[float, float]:
        """(min, max) ellipsoidal height over the valid cells, metres.

        Exact for ellipsoidal DEMs and for geoid DEMs of up to 4 million valid
        cells; above that N is taken on a 1001 x 1001 sub-grid of cells and the
        range is the bracket [min H + min N, max H + max N].
        """
        z = self._z
        if self._geoid is None:
            return float(np.nanmin(z)), float(np.nanmax(z))
        rows, cols = self.shape
        valid = np.isfinite(z)
        if valid.sum() <= _EXACT_RANGE_CELLS:
            ii, jj = np.nonzero(valid)
            gt = self.geotransform
            x = gt[0] + (jj + 0.5) * gt[1] + (ii + 0.5) * gt[2]
            y = gt[3] + (jj + 0.5) * gt[4] + (ii + 0.5) * gt[5]
            if self._identity:
                lon, lat = x, y
            else:
                lon, lat = transform_arrays(self._to_wgs84, x, y)
            h = z[ii, jj].astype(np.float64) + self._undulation(lon, lat)
            return float(np.nanmin(h)), float(np.nanmax(h))
        lon, lat = self._cell_centres_lonlat(np.unique(np.linspace(0, rows - 1, 1001).astype(int)),
                                             np.unique(np.linspace(0, cols - 1, 1001).astype(int)))
        n = self._undulation(lon.ravel(), lat.ravel())
        return float(np.nanmin(z) + np.nanmin(n)), float(np.nanmax(z) + np.nanmax(n))

    def _compute_cell_size_deg(self) -> float:
        """The smaller of one column step and one row step, in degrees, at the DEM's centre."""
        rows, cols = self.shape
        r0, c0 = (rows - 1) // 2, (cols - 1) // 2
        lon, lat = self._cell_centres_lonlat([r0, r0 + 1], [c0, c0 + 1])
        step_col = math.hypot(lon[0, 1] - lon[0, 0], lat[0, 1] - lat[0, 0])
        step_row = math.hypot(lon[1, 0] - lon[0, 0], lat[1, 0] - lat[0, 0])
        return float(min(step_col, step_row))

    def _compute_bounds(self) -> tuple[float, float, float, float]:
        """(min_lon, min_lat, max_lon, max_lat) of the cell-centre lattice (where heights exist), degrees."""
        rows, cols = self.shape
        edge_r = np.linspace(0, rows - 1, 21)
        edge_c = np.linspace(0, cols - 1, 21)
        lons, lats = [], []
        for r_idx, c_idx in ((edge_r[:1], edge_c), (edge_r[-1:], edge_c), (edge_r, edge_c[:1]), (edge_r, edge_c[-1:])):
            lon, lat = self._cell_centres_lonlat(r_idx, c_idx)
            lons.append(lon.ravel())
            lats.append(lat.ravel())
        lon, lat = np.concatenate(lons), np.concatenate(lats)
        return float(np.nanmin(lon)), float(np.nanmin(lat)), float(np.nanmax(lon)), float(np.nanmax(lat))

    def __repr__(self) -> str:
        return f"<{self.description}, {self.shape[0]} x {self.shape[1]} cells>"
