"""How QGIS displays a raster, and pixel <-> display coordinate conversions that reproduce it.

QGIS opens rasters through GDAL:

* a raster with a geotransform shows in its CRS through that geotransform;
* a raster with an RPC but no geotransform is opened through an auto-warped
  VRT (QGIS's ``QgsGdalUtils::rpcAwareAutoCreateWarpedVrt``): it appears roughly
  orthorectified in EPSG:4326, each display point (lon, lat) showing the raw
  pixel the RPC projects it to at the RPC's HEIGHT_OFF (QGIS passes it as
  RPC_HEIGHT; plain GDAL would use 0 m).  The warped grid has its own cells, so
  the pixel QGIS paints at a point is the one of the cell's centre, and GDAL's
  approximate transformer stays within 1/8 px of the exact projection;
* a raster with GCPs and no geotransform (a real Sentinel-1 measurement
  GeoTIFF carries its geolocation grid so) is opened through an auto-warped VRT
  too, in the GCPs' CRS; GDAL's default transformer takes the GCPs before any
  RPC the raster also has, so such a raster shows through GDAL's GCP polynomial
  (order chosen by GDAL from the number of GCPs), whatever sensor model it
  carries.  The mapping uses GDAL's own transformer with the options QGIS passes,
  so it is the same polynomial;
* a raster with neither shows in pixel space: x = col, y = -row.

A SICD's pixels are stored with rows along range and columns along azimuth, the transpose of every other
SAR product's (lines along azimuth); a raster that says so (metadata item :data:`PIXEL_ORDER_KEY` =
:data:`SICD_ORDER`, which ``sarstereo:sarrpc`` and the simulator write) gets a display copy whose geotransform
swaps the axes, x = row, y = -col: range across, azimuth time down, as the other SAR images show.

:class:`DisplayMapping` converts between a raster's display coordinates and its
GDAL pixel coordinates for these four cases; :func:`write_pixel_space_vrt` makes
a display copy of a raster that shows in pixel space (for side-by-side work in
raw geometry), without touching the raster.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from osgeo import gdal

from ..errors import InputError, RpcError
from .outputs import atomic_output
from .raster import is_gdal_connection, open_raster

__all__ = ["PIXEL_ORDER_KEY", "SICD_ORDER", "DisplayMapping", "is_sicd_order", "sensor_raster",
           "write_pixel_space_vrt"]

#: metadata item of a display copy naming the raster whose RPC is its sensor model
SENSOR_RASTER_KEY = "SARSTEREO_SENSOR_RASTER"
#: metadata item saying how a SAR raster's pixels are ordered; :data:`SICD_ORDER` for a SICD's
PIXEL_ORDER_KEY = "SARSTEREO_PIXEL_ORDER"
SICD_ORDER = "SICD: rows are range, columns azimuth"
_PIXEL_GT = (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)        # x = col, y = -row
_TRANSPOSED_GT = (0.0, 0.0, 1.0, 0.0, -1.0, 0.0)   # x = row, y = -col


def is_sicd_order(raster_path) -> bool:
    """True for a raster whose metadata says its pixels are in SICD order (rows along range)."""
    name = str(raster_path)
    if name.startswith("DERIVED_SUBDATASET:"):
        name = name.split(":", 2)[2]
    gdal.PushErrorHandler("CPLQuietErrorHandler")
    try:
        ds = gdal.Open(name)
        return ds is not None and (ds.GetMetadataItem(PIXEL_ORDER_KEY) or "") == SICD_ORDER
    except RuntimeError:
        return False
    finally:
        gdal.PopErrorHandler()



@dataclass
class DisplayMapping:
    """Pixel <-> display coordinates of one raster as QGIS shows it.

    Attributes:
        kind: ``"geotransform"``, ``"gcp"``, ``"rpc"`` or ``"pixel"``.
        crs: the display CRS as QGIS reports it ("EPSG:4326" for RPC rasters, the
            raster's (or its GCPs') WKT for georeferenced ones, "" in pixel space).
        width, height: raster size in pixels, read from the file.
    """

    kind: str
    crs: str
    width: int
    height: int
    geotransform: tuple | None = None
    rpc: object | None = None
    source: str = ""
    transformer: object | None = None

    @classmethod
    def for_raster(cls, path: str | os.PathLike) -> DisplayMapping:
        from ..rpc.io import read_raster_rpc

        ds = open_raster(path)
        gt = ds.GetGeoTransform(can_return_null=True)
        size = (ds.RasterXSize, ds.RasterYSize)
        if gt is not None:
            return cls("geotransform", ds.GetProjection(), *size, geotransform=tuple(gt), source=str(path))
        if ds.GetGCPCount() > 0:
            wkt = ds.GetGCPProjection() or ""
            # what QgsGdalUtils::rpcAwareAutoCreateWarpedVrt hands GDAL: the source's own SRS as destination
            # (plus RPC_HEIGHT, which the GCP transformer ignores)
            options = [f"DST_SRS={wkt}"] if wkt else []
            gdal.PushErrorHandler("CPLQuietErrorHandler")
            try:
                transformer = gdal.Transformer(ds, None, options)
            except RuntimeError:
                transformer = None
            finally:
                gdal.PopErrorHandler()
            if transformer is None:
                raise InputError(f"GDAL cannot build a transformation from the {ds.GetGCPCount()} GCPs of {path}.",
                                 "Check the GCPs (gdalinfo), or use a display copy in pixel space.")
            return cls("gcp", wkt, *size, source=str(path), transformer=transformer)
        try:
            rpc = read_raster_rpc(path)
        except RpcError:
            return cls("pixel", "", *size, source=str(path))
        return cls("rpc", "EPSG:4326", *size, rpc=rpc, source=str(path))

    @property
    def display_height(self) -> float:
        """The height (m) at which QGIS draws an RPC raster: its HEIGHT_OFF."""
        return float(self.rpc.height_off) if self.rpc is not None else 0.0

    def _gcp_transform(self, a, b, to_pixel: bool):
        pts = np.column_stack([a.ravel(), b.ravel()])
        out = np.full(pts.shape, np.nan)
        ok = np.all(np.isfinite(pts), axis=1)
        if ok.any():
            res, success = self.transformer.TransformPoints(1 if to_pixel else 0, pts[ok].tolist())
            res = np.asarray(res, np.float64)[:, :2]
            res[~np.asarray(success, bool)] = np.nan
            out[ok] = res
        return out[:, 0].reshape(a.shape), out[:, 1].reshape(a.shape)

    def to_pixel(self, x, y):
        """Display coordinates -> GDAL pixel coordinates (col, row)."""
        x, y = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(y, np.float64))
        if self.kind == "pixel":
            return x.copy(), -y
        if self.kind == "rpc":
            return self.rpc.project(x, y, np.full(x.shape, self.display_height))
        if self.kind == "gcp":
            return self._gcp_transform(x, y, to_pixel=True)
        g = self.geotransform
        det = g[1] * g[5] - g[2] * g[4]
        dx, dy = x - g[0], y - g[3]
        return (g[5] * dx - g[2] * dy) / det, (-g[4] * dx + g[1] * dy) / det

    def to_display(self, col, row):
        """GDAL pixel coordinates -> display coordinates (x, y); NaN where there is none."""
        col, row = np.broadcast_arrays(np.asarray(col, np.float64), np.asarray(row, np.float64))
        if self.kind == "pixel":
            return col.copy(), -row
        if self.kind == "rpc":
            return self.rpc.localise(col, row, np.full(col.shape, self.display_height), on_failure="nan")
        if self.kind == "gcp":
            return self._gcp_transform(col, row, to_pixel=False)
        g = self.geotransform
        return g[0] + g[1] * col + g[2] * row, g[3] + g[4] * col + g[5] * row

    def describe(self) -> str:
        return {"geotransform": "georeferenced by its geotransform",
                "gcp": "shown by QGIS through a polynomial warp of its GCPs",
                "rpc": f"shown by QGIS through its RPC-warped view (EPSG:4326, height {self.display_height:g} m)",
                "pixel": "shown in pixel space (x = column, y = -row)"}[self.kind]


def write_pixel_space_vrt(raster_path: str | os.PathLike, vrt_path: str | os.PathLike,
                          transpose: bool | None = None) -> Path:
    """A VRT of the raster that QGIS shows in pixel space (x = col, y = -row), without RPC or CRS.

    ``transpose``: show it with the axes swapped (x = row, y = -col); None: where the raster is in SICD order
    (:func:`is_sicd_order`), so that range runs across and azimuth down as for every other SAR image.
    """
    src = Path(raster_path).resolve() if not is_gdal_connection(raster_path) else raster_path
    if transpose is None:
        transpose = is_sicd_order(raster_path)
    gt = _TRANSPOSED_GT if transpose else _PIXEL_GT
    ds = open_raster(src)
    out = Path(vrt_path)
    with atomic_output(out) as tmp:
        vrt = gdal.Translate(str(tmp), ds, format="VRT")
        vrt.SetGCPs([], "")  # GCPs would make GDAL and QGIS warp the copy
        vrt.SetGeoTransform(gt)
        vrt.SetMetadata({}, "RPC")
        vrt.SetMetadataItem("SARSTEREO_DISPLAY", "pixel space, transposed (SICD order): x = row, y = -column"
                            if transpose else "pixel space: x = column, y = -row")
        vrt.SetMetadataItem(SENSOR_RASTER_KEY, str(src))
        vrt = None
    check = gdal.Open(str(out))
    if check is None or check.GetMetadata("RPC") or check.GetGCPCount() or check.GetGeoTransform() != gt:
        raise InputError(f"GDAL did not write a pixel-space copy of {raster_path} as asked.")
    return out


def sensor_raster(path: str | os.PathLike) -> str:
    """The raster holding the sensor model (RPC) of ``path``: the original raster of a display copy
    written by :func:`write_pixel_space_vrt`, else ``path`` itself."""
    try:
        ds = gdal.Open(str(path))
    except RuntimeError:
        return str(path)
    value = ds.GetMetadataItem(SENSOR_RASTER_KEY) if ds is not None else None
    return value if value and Path(value).exists() else str(path)
