"""Open rasters by any name GDAL takes; write rasters (GeoTIFF) atomically, with georeferencing, RPC or neither.

A raster is named by what GDAL opens: a file path, a ``/vsi...`` path or a
driver-prefixed connection string such as ``GPKG:/data/tiles.gpkg:dem`` (what the
plugin's QGIS side makes of a layer, see ``processing_provider/layers.py``).
Image sizes always come from the file, never from a QGIS layer: QGIS shows rasters
with GCPs or an RPC through a warped view of another size.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
from osgeo import gdal, osr

from ..errors import InputError, OutputError
from .outputs import atomic_output

__all__ = ["RasterWindows", "amplitude", "create_geotiff", "is_gdal_connection", "open_raster", "raster_size",
           "read_raster", "write_geotiff"]

_CONNECTION = re.compile(r"^(/vsi[a-z0-9_]+/|[A-Za-z][A-Za-z0-9_]+:)")


def is_gdal_connection(name: str | os.PathLike) -> bool:
    """True for ``/vsi...`` paths and driver-prefixed names (``GPKG:file.gpkg:table``), which are no plain files.

    (A Windows drive letter, ``C:\\data`` or ``C:/data``, is a plain path.)
    """
    text = str(name)
    return bool(_CONNECTION.match(text)) and not re.match(r"^[A-Za-z]:[\\/]", text)


def open_raster(name: str | os.PathLike, what: str = "raster"):
    """Open a raster read-only with GDAL (quietly); raises InputError naming the problem."""
    text = str(name)
    if not is_gdal_connection(text) and not Path(text).exists():
        raise InputError(f"The {what} {text} does not exist.", "Check the path.")
    gdal.PushErrorHandler("CPLQuietErrorHandler")
    gdal.ErrorReset()
    try:
        try:
            ds = gdal.OpenEx(text, gdal.OF_RASTER | gdal.OF_READONLY)
        except RuntimeError:
            ds = None
        message = gdal.GetLastErrorMsg().strip()
    finally:
        gdal.PopErrorHandler()
    if ds is None:
        raise InputError(f"GDAL cannot open the {what} {text}{': ' + message if message else ''}.",
                         "Give a raster GDAL reads (GeoTIFF, VRT, ...).")
    return ds


def amplitude(data: np.ndarray, nodata=None, dtype=np.float32) -> np.ndarray:
    """A band's pixels as real values for matching and display: complex pixels as their modulus, the no-data
    value and non-finite pixels as NaN, in ``dtype``."""
    out = np.abs(data) if np.iscomplexobj(data) else data
    out = np.array(out, dtype=dtype)
    if nodata is not None and not np.isnan(nodata):
        out[out == nodata] = np.nan
    out[~np.isfinite(out)] = np.nan
    return out


class RasterWindows:
    """Windows of a raster read with GDAL: ``read(col_off, row_off, width, height)`` (the signature of GDAL's
    ``band.ReadAsArray``) as float64 :func:`amplitude`; with three bands or more the mean of the first three.

    A context manager: the raster is open only inside ``with`` (no GDAL handle outlives the work, nor GDAL's
    teardown at exit) and used only by the thread that opened it.
    """

    def __init__(self, path, what: str = "image"):
        self.path, self.what = str(path), what
        self.size = None
        self._ds = None
        self._bands = []

    def __enter__(self) -> RasterWindows:
        self._ds = open_raster(self.path, self.what)
        self.size = (int(self._ds.RasterXSize), int(self._ds.RasterYSize))
        count = self._ds.RasterCount
        if count < 1:
            self.close()
            raise InputError(f"The raster {self.path} has no band.")
        self._bands = [self._ds.GetRasterBand(i) for i in range(1, min(count, 3) + 1)] if count >= 3 \
            else [self._ds.GetRasterBand(1)]
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        self._bands = []
        self._ds = None

    def read(self, col_off: int, row_off: int, width: int, height: int) -> np.ndarray:
        out = None
        for band in self._bands:
            data = band.ReadAsArray(int(col_off), int(row_off), int(width), int(height))
            if data is None:
                raise InputError(f"GDAL cannot read the window ({col_off}, {row_off}, {width} x {height} px) of "
                                 f"{self.path}.")
            data = amplitude(data, band.GetNoDataValue(), np.float64)
            out = data if out is None else out + data
        return out / len(self._bands)


def raster_size(name: str | os.PathLike) -> tuple[int, int]:
    """(width, height) in pixels of the raster itself, as GDAL reads it from the file."""
    ds = open_raster(name)
    return int(ds.RasterXSize), int(ds.RasterYSize)

_GDAL_TYPES = {
    np.dtype(np.uint8): gdal.GDT_Byte,
    np.dtype(np.uint16): gdal.GDT_UInt16,
    np.dtype(np.int16): gdal.GDT_Int16,
    np.dtype(np.int32): gdal.GDT_Int32,
    np.dtype(np.float32): gdal.GDT_Float32,
    np.dtype(np.float64): gdal.GDT_Float64,
    np.dtype(np.complex64): gdal.GDT_CFloat32,
}


def create_geotiff(path: str | os.PathLike, width: int, height: int, dtype=np.float32, bands: int = 1,
                   geotransform=None, crs=None, nodata=None, metadata: dict[str, str] | None = None, rpc=None,
                   description: str = "", compress: str = "DEFLATE"):
    """A new tiled, compressed GeoTIFF opened for writing (GDAL dataset), written where it is told (no
    temporary name: see :func:`write_geotiff`, or the caller's :class:`core.io.outputs.OutputSet`).  Blocks
    never written read as ``nodata``.  Arguments as :func:`write_geotiff`."""
    dtype = np.dtype(dtype)
    if dtype not in _GDAL_TYPES:
        raise OutputError(f"Cannot write a raster of type {dtype}.")
    predictor = "3" if dtype.kind == "f" else "2"
    options = [f"COMPRESS={compress}", f"PREDICTOR={predictor}", "TILED=YES", "BIGTIFF=IF_SAFER"]
    ds = gdal.GetDriverByName("GTiff").Create(str(path), int(width), int(height), int(bands), _GDAL_TYPES[dtype],
                                              options)
    if ds is None:
        raise OutputError(f"GDAL could not create {path}.")
    if geotransform is not None:
        ds.SetGeoTransform(tuple(float(v) for v in geotransform))
    if crs is not None:
        srs = osr.SpatialReference()
        srs.SetFromUserInput(str(crs))
        ds.SetSpatialRef(srs)
    if metadata:
        ds.SetMetadata({str(k): str(v) for k, v in metadata.items()})
    if description:
        ds.SetDescription(description)
    if rpc is not None:
        ds.SetMetadata(rpc.to_gdal_metadata(), "RPC")
    if nodata is not None:
        for i in range(int(bands)):
            ds.GetRasterBand(i + 1).SetNoDataValue(float(nodata))
    return ds


def write_geotiff(path: str | os.PathLike, array: np.ndarray, geotransform=None, crs=None, nodata=None,
                  metadata: dict[str, str] | None = None, rpc=None, description: str = "",
                  compress: str = "DEFLATE") -> Path:
    """Write a single- or multi-band GeoTIFF (bands first for 3-D arrays), atomically.

    Args:
        geotransform: GDAL geotransform, or None for an image in pixel space.
        crs: anything ``osr.SpatialReference.SetFromUserInput`` takes (e.g. "EPSG:32632"), or None.
        nodata: the no-data value, or None.
        rpc: an :class:`core.rpc.model.Rpc` to store in the GeoTIFF RPC tag, or None.
    """
    arr = np.asarray(array)
    if arr.dtype not in _GDAL_TYPES:
        raise OutputError(f"Cannot write a raster of type {arr.dtype}.")
    bands = arr[None] if arr.ndim == 2 else arr
    with atomic_output(path) as tmp:
        ds = create_geotiff(tmp, bands.shape[2], bands.shape[1], arr.dtype, bands.shape[0], geotransform, crs,
                            nodata, metadata, rpc, description, compress)
        for i in range(bands.shape[0]):
            ds.GetRasterBand(i + 1).WriteArray(bands[i])
        ds.FlushCache()
        ds = None
    return Path(path)


def read_raster(path: str | os.PathLike, band: int = 1):
    """(array, geotransform or None, WKT or "") of one band of a raster."""
    ds = gdal.Open(str(path))
    if ds is None:
        raise OutputError(f"GDAL cannot open {path}.")
    gt = ds.GetGeoTransform(can_return_null=True)
    return ds.GetRasterBand(band).ReadAsArray(), gt, ds.GetProjection()
