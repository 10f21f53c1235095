"""RPC writers: GDAL's ``_RPC.TXT``, a VRT carrying the RPC, a GeoTIFF copy with the RPC tag.

Atomic (nothing is left behind on failure; the input is never touched); every number is written
with ``repr`` precision, so GDAL reads back exactly the doubles we hold.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from osgeo import gdal

from ..errors import InputError, OutputError
from ..io.outputs import atomic_output
from ..io.raster import is_gdal_connection
from ..io.xmlsafe import parse_xml_bytes
from ._common import _COEFFS, _FIELD, _SCALARS, _open_raster, _QuietGdal
from .model import Rpc

#: default-domain metadata item of a VRT written by write_rpc_vrt from a raster with GCPs
GCPS_DROPPED_KEY = "SARSTEREO_GCPS_DROPPED"
#: default-domain metadata items of a VRT of a window of a raster: ``col_off,row_off,width,height`` (px of the
#: source raster) and the source raster's path; the VRT's pixel (0, 0) is the source's (col_off, row_off)
WINDOW_KEY = "SARSTEREO_WINDOW"
WINDOW_SOURCE_KEY = "SARSTEREO_WINDOW_SOURCE"

# ---------------------------------------------------------------------------------------
# writers
# ---------------------------------------------------------------------------------------
def rpc_txt_sidecar_path(raster_path: str | os.PathLike) -> Path:
    """Where GDAL looks for a raster's ``_RPC.TXT`` sidecar: ``<folder>/<stem>_RPC.TXT``."""
    p = Path(raster_path)
    return p.with_name(f"{p.stem}_RPC.TXT")


def _fmt(value: float) -> str:
    return repr(float(value))


def rpc_txt_text(rpc: Rpc) -> str:
    """The ``_RPC.TXT`` text of ``rpc``: GDAL's keys and order, ``repr`` precision, LF line ends."""
    lines = []
    if rpc.err_bias is not None:
        lines.append(f"ERR_BIAS: {_fmt(rpc.err_bias)}")
    if rpc.err_rand is not None:
        lines.append(f"ERR_RAND: {_fmt(rpc.err_rand)}")
    for key in _SCALARS:
        lines.append(f"{key}: {_fmt(getattr(rpc, _FIELD[key]))}")
    for key in _COEFFS:
        for i, v in enumerate(getattr(rpc, _FIELD[key]), 1):
            lines.append(f"{key}_{i}: {_fmt(v)}")
    return "\n".join(lines) + "\n"


def write_rpc_txt(rpc: Rpc, path: str | os.PathLike) -> Path:
    """Write ``rpc`` as GDAL's ``_RPC.TXT`` (``LINE_OFF: ...``, ``LINE_NUM_COEFF_1: ...``).

    GDAL reads the file as the RPC of ``<stem>.<ext>`` when it is named
    ``<stem>_RPC.TXT`` next to it (see :func:`rpc_txt_sidecar_path`).  Only
    GDAL's keys are written (ERR_BIAS/ERR_RAND when known, the offsets and
    scales, the 80 coefficients); validity bounds and a vendor inverse model
    have no place in this format -- :func:`write_rpc_vrt` keeps the bounds.
    The write is atomic.

    Returns:
        the path written.
    """
    final = Path(path)
    text = rpc_txt_text(rpc)
    with atomic_output(final) as tmp:
        tmp.write_text(text, encoding="ascii", newline="\n")
    return final


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _gdal_number(value: float, data_type: int) -> str:
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if value.is_integer() and data_type not in (gdal.GDT_Float32, gdal.GDT_Float64):
        return str(int(value))
    return repr(float(value))


def _source_element(parent: ET.Element, tag: str, filename: str, relative: bool, band: str, ds, block,
                    window) -> None:
    src = ET.SubElement(parent, tag)
    ET.SubElement(src, "SourceFilename", relativeToVRT="1" if relative else "0").text = filename
    ET.SubElement(src, "SourceBand").text = band
    ET.SubElement(src, "SourceProperties", RasterXSize=str(ds.RasterXSize), RasterYSize=str(ds.RasterYSize),
                  DataType=block[0], BlockXSize=str(block[1]), BlockYSize=str(block[2]))
    x0, y0, w, h = (str(v) for v in window)
    ET.SubElement(src, "SrcRect", xOff=x0, yOff=y0, xSize=w, ySize=h)
    ET.SubElement(src, "DstRect", xOff="0", yOff="0", xSize=w, ySize=h)


def iq_bands(ds) -> bool:
    """True for a raster whose two bands are the in-phase and quadrature parts of complex pixels (a SICD NITF:
    image subcategories ``I`` and ``Q``)."""
    if ds is None or ds.RasterCount != 2:
        return False
    cats = [(ds.GetRasterBand(i).GetMetadataItem("NITF_ISUBCAT") or "").strip().upper() for i in (1, 2)]
    return cats == ["I", "Q"]


def check_window(window, size: tuple[int, int]) -> tuple[int, int, int, int]:
    """``window`` (col_off, row_off, width, height) as whole pixels inside a raster of ``size`` (width, height).

    Raises:
        InputError: not four whole numbers, empty, or leaving the raster.
    """
    try:
        values = [float(v) for v in window]
    except (TypeError, ValueError) as err:
        raise InputError(f"The window {window!r} is not four numbers.", "Give col_off,row_off,width,height.") \
            from err
    if len(values) != 4 or not all(math.isfinite(v) and v == int(v) for v in values):
        raise InputError(f"The window {window!r} is not four whole numbers of pixels.",
                         "Give col_off,row_off,width,height in whole pixels.")
    c0, r0, w, h = (int(v) for v in values)
    if w <= 0 or h <= 0 or c0 < 0 or r0 < 0 or c0 + w > size[0] or r0 + h > size[1]:
        raise InputError(f"The window {c0},{r0},{w},{h} is empty or leaves the raster of {size[0]} x {size[1]} "
                         "pixels.", "Give a window inside the raster.")
    return c0, r0, w, h


def _window_geotransform(gt, c0: int, r0: int):
    return (gt[0] + c0 * gt[1] + r0 * gt[2], gt[1], gt[2], gt[3] + c0 * gt[4] + r0 * gt[5], gt[4], gt[5])


def _vrt_xml(ds, filename: str, relative: bool, rpc: Rpc, metadata: dict[str, str] | None = None,
             window=None) -> bytes:
    """The VRT document wrapping ``ds`` (referenced as ``filename``), or the ``window`` (whole pixels) of it,
    with ``rpc`` in its RPC domain."""
    window = (0, 0, ds.RasterXSize, ds.RasterYSize) if window is None else window
    root = ET.Element("VRTDataset", rasterXSize=str(window[2]), rasterYSize=str(window[3]))
    srs = ds.GetSpatialRef()
    if srs is not None:
        mapping = ",".join(str(v) for v in srs.GetDataAxisToSRSAxisMapping())
        ET.SubElement(root, "SRS", dataAxisToSRSAxisMapping=mapping).text = srs.ExportToWkt()
    gt = ds.GetGeoTransform(can_return_null=True)
    if gt is not None:
        ET.SubElement(root, "GeoTransform").text = ", ".join(_fmt(v) for v in _window_geotransform(gt, *window[:2]))
    # GCPs (a Sentinel-1 measurement raster carries its geolocation grid so) are not copied: GDAL's default
    # transformer, and with it QGIS's display and gdalwarp without -rpc, takes GCPs before an RPC, so a VRT
    # with both would be shown through the GCPs' polynomial instead of the RPC it was written to carry.  The
    # grid stays in the product (and its annotation); the VRT says how many were left out.
    default_md = dict(ds.GetMetadata() or {})
    if ds.GetGCPCount() > 0:
        default_md[GCPS_DROPPED_KEY] = (f"{ds.GetGCPCount()} GCPs of the source raster are not copied, so that "
                                        "GDAL and QGIS use the RPC")
    default_md.update({str(k): str(v) for k, v in (metadata or {}).items()})
    if default_md:
        md_el = ET.SubElement(root, "Metadata")
        for k, v in default_md.items():
            ET.SubElement(md_el, "MDI", key=k).text = v
    md_el = ET.SubElement(root, "Metadata", domain="RPC")
    for k, v in rpc.to_gdal_metadata().items():
        ET.SubElement(md_el, "MDI", key=k).text = v
    first_band = ds.GetRasterBand(1) if ds.RasterCount else None
    if iq_bands(ds):
        # a SICD NITF's complex pixels, which GDAL reads as two real bands (I and Q): one complex band, as every
        # other SLC raster has, through GDAL's "complex" pixel function
        el = ET.SubElement(root, "VRTRasterBand", dataType="CFloat32", band="1", subClass="VRTDerivedRasterBand")
        ET.SubElement(el, "Description").text = "complex (I + jQ of the NITF's bands 1 and 2)"
        ET.SubElement(el, "PixelFunctionType").text = "complex"
        for i in (1, 2):
            bx, by = ds.GetRasterBand(i).GetBlockSize()
            _source_element(el, "SimpleSource", filename, relative, str(i), ds,
                            (gdal.GetDataTypeName(ds.GetRasterBand(i).DataType), bx, by), window)
        ET.indent(root, space="  ")
        return ET.tostring(root, encoding="utf-8") + b"\n"
    for i in range(1, ds.RasterCount + 1):
        band = ds.GetRasterBand(i)
        dt = band.DataType
        el = ET.SubElement(root, "VRTRasterBand", dataType=gdal.GetDataTypeName(dt), band=str(i))
        if band.GetDescription():
            ET.SubElement(el, "Description").text = band.GetDescription()
        nodata = band.GetNoDataValue()
        if nodata is not None:
            ET.SubElement(el, "NoDataValue").text = _gdal_number(float(nodata), dt)
        ET.SubElement(el, "ColorInterp").text = gdal.GetColorInterpretationName(band.GetColorInterpretation())
        ct = band.GetColorTable()
        if ct is not None:
            ct_el = ET.SubElement(el, "ColorTable")
            for j in range(ct.GetCount()):
                c = ct.GetColorEntry(j)
                ET.SubElement(ct_el, "Entry", c1=str(c[0]), c2=str(c[1]), c3=str(c[2]), c4=str(c[3]))
        if band.GetOffset() not in (None, 0.0):
            ET.SubElement(el, "Offset").text = _fmt(band.GetOffset())
        if band.GetScale() not in (None, 1.0):
            ET.SubElement(el, "Scale").text = _fmt(band.GetScale())
        if band.GetUnitType():
            ET.SubElement(el, "UnitType").text = band.GetUnitType()
        bx, by = band.GetBlockSize()
        _source_element(el, "SimpleSource", filename, relative, str(i), ds, (gdal.GetDataTypeName(dt), bx, by),
                        window)
    if first_band is not None and first_band.GetMaskFlags() == gdal.GMF_PER_DATASET:
        mask = first_band.GetMaskBand()
        mb = ET.SubElement(ET.SubElement(root, "MaskBand"), "VRTRasterBand", dataType="Byte")
        bx, by = mask.GetBlockSize()
        _source_element(mb, "SimpleSource", filename, relative, "mask,1", ds, ("Byte", bx, by), window)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="utf-8") + b"\n"


def _check_vrt(tmp: Path, ds, rpc: Rpc, size: tuple[int, int]) -> None:
    """Open the written VRT with GDAL and confirm it shows the raster (or its window, of ``size``) and exactly
    our RPC."""
    vrt, msg = _open_raster(str(tmp))
    if vrt is None:
        raise OutputError(f"GDAL cannot read back the VRT it was given: {msg.strip()}.",
                          "This is a bug: please report it with the raster's gdalinfo.")
    try:
        with _QuietGdal():
            bands = 1 if iq_bands(ds) else ds.RasterCount
            same = (vrt.RasterXSize, vrt.RasterYSize, vrt.RasterCount) == (*size, bands)
            md = vrt.GetMetadata("RPC") or {}
            same = same and vrt.GetGCPCount() == 0
        if not same or md != rpc.to_gdal_metadata():
            raise OutputError("The VRT GDAL reads back differs from the one written (size, bands or RPC).",
                              "This is a bug: please report it with the raster's gdalinfo.")
    finally:
        vrt = None


def _open_source(raster_path) -> tuple[Path, bool, object]:
    src = Path(raster_path)
    is_file = src.exists()
    if not is_file and not is_gdal_connection(raster_path):
        raise InputError(f"The raster {src} does not exist.", "Check the path.")
    src_abs = src.absolute() if is_file else src
    ds, msg = _open_raster(str(src_abs))
    if ds is None:
        raise InputError(f"GDAL cannot open {src} as a raster{': ' + msg.strip() if msg.strip() else ''}.",
                         "Give a raster GDAL reads.")
    return src_abs, is_file, ds


def _refuse_overwrite(ds, src: Path, final: Path) -> None:
    with _QuietGdal():
        own_files = [Path(f) for f in (ds.GetFileList() or [])]
    if any(f == final or _same_file(f, final) for f in own_files + [src]):
        raise OutputError(f"The output {final} would overwrite the raster {src.name} (or one of its files).",
                          "Choose another output name; the input is never modified.")


def _window_metadata(window, src, metadata):
    if window is None:
        return metadata
    out = dict(metadata or {})
    out[WINDOW_KEY] = ",".join(str(v) for v in window)
    out[WINDOW_SOURCE_KEY] = str(src)
    return out


def write_rpc_vrt(raster_path: str | os.PathLike, rpc: Rpc, vrt_path: str | os.PathLike,
                  metadata: dict[str, str] | None = None, window=None) -> Path:
    """Write a VRT that shows ``raster_path`` unchanged and carries ``rpc`` in its RPC domain.

    With ``window`` (col_off, row_off, width, height; whole pixels inside the raster) the VRT shows that
    window only: it is width x height pixels, its pixel (0, 0) is the raster's (col_off, row_off), its
    geotransform (if any) is moved accordingly, and its default-domain metadata records the window
    (:data:`WINDOW_KEY`) and the raster's path (:data:`WINDOW_SOURCE_KEY`).  ``rpc`` must then be in the
    window's pixel grid (:meth:`Rpc.in_window`).

    The VRT keeps the raster's size, bands, data types, nodata values, colour
    interpretation (and tables), scale/offset, geotransform, default-domain
    metadata (plus ``metadata``, where given) and per-dataset mask; any RPC the
    raster has is replaced by ``rpc`` in the VRT, and its GCPs are left out (GDAL
    and QGIS would take them before the RPC); the raster is never modified.
    The raster is referenced relative to the VRT when both are in the same
    folder, by absolute path otherwise, so the VRT opens from any working
    directory.  GDAL re-reads the VRT before it is committed.

    Raises:
        InputError: GDAL cannot open the raster.
        OutputError: ``vrt_path`` is the raster (or one of its files), or cannot be written.
    Returns:
        the path written.
    """
    src_abs, is_file, ds = _open_source(raster_path)
    final = Path(vrt_path).absolute()
    _refuse_overwrite(ds, src_abs, final)
    if window is not None:
        window = check_window(window, (ds.RasterXSize, ds.RasterYSize))
    relative = is_file and os.path.realpath(src_abs.parent) == os.path.realpath(final.parent)
    filename = src_abs.name if relative else str(src_abs)
    data = _vrt_xml(ds, filename, relative, rpc, _window_metadata(window, src_abs, metadata), window)
    parse_xml_bytes(data, str(final))  # our own document must parse safely too
    with atomic_output(final) as tmp:
        tmp.write_bytes(data)
        _check_vrt(tmp, ds, rpc, (ds.RasterXSize, ds.RasterYSize) if window is None else window[2:])
    return final


def write_rpc_raster(raster_path: str | os.PathLike, rpc: Rpc, out_path: str | os.PathLike,
                     metadata: dict[str, str] | None = None, window=None) -> Path:
    """Make ``rpc`` the RPC of a raster for GDAL, QGIS and gdalwarp, never touching the input.

    ``out_path`` ending in ``.vrt``: :func:`write_rpc_vrt` (light, exact to the
    last digit).  Ending in ``.tif``/``.tiff``: a GeoTIFF copy of the raster
    with ``rpc`` in its RPC tag (GDAL reads that tag back with 15 significant
    digits, i.e. to about 1e-15 relative).  ``window``: that window of the raster only, ``rpc`` in its
    pixel grid (see :func:`write_rpc_vrt`).  The write is atomic.

    Raises:
        OutputError: another extension, or ``out_path`` is the input.
    """
    final = Path(out_path).absolute()
    suffix = final.suffix.lower()
    if suffix == ".vrt":
        return write_rpc_vrt(raster_path, rpc, final, metadata, window)
    if suffix not in (".tif", ".tiff"):
        raise OutputError(f"Cannot write a raster with RPC as {final.name}: the name must end in .vrt or .tif.",
                          "Use .vrt (a light wrapper of the raster) or .tif (a GeoTIFF copy).")
    src_abs, _, ds = _open_source(raster_path)
    _refuse_overwrite(ds, src_abs, final)
    if window is not None:
        window = check_window(window, (ds.RasterXSize, ds.RasterYSize))
    mem = f"/vsimem/sarstereo_rpc_{os.getpid()}_{id(rpc)}.vrt"
    gdal.FileFromMemBuffer(mem, _vrt_xml(ds, str(src_abs), False, rpc, _window_metadata(window, src_abs, metadata),
                                         window))
    try:
        with atomic_output(final) as tmp:
            with _QuietGdal():
                vrt = gdal.Open(mem)
                out = None if vrt is None else gdal.GetDriverByName("GTiff").CreateCopy(
                    str(tmp), vrt, options=["TILED=YES", "BIGTIFF=IF_SAFER", "COMPRESS=DEFLATE"])
                ok = out is not None and out.FlushCache() in (None, 0)
                err = gdal.GetLastErrorMsg()
                out = vrt = None
            if not ok:
                raise OutputError(f"GDAL could not write the GeoTIFF {final.name}: {err.strip() or 'unknown error'}.",
                                  "Check the free disk space and the folder's permissions.")
            _check_geotiff(tmp, ds, rpc, (ds.RasterXSize, ds.RasterYSize) if window is None else window[2:])
    finally:
        gdal.Unlink(mem)
    return final


def _check_geotiff(tmp: Path, ds, rpc: Rpc, size: tuple[int, int]) -> None:
    back, msg = _open_raster(str(tmp))
    if back is None:
        raise OutputError(f"GDAL cannot read back the GeoTIFF it wrote: {msg.strip()}.")
    try:
        with _QuietGdal():
            md = back.GetMetadata("RPC") or {}
            bands = 1 if iq_bands(ds) else ds.RasterCount
            same = (back.RasterXSize, back.RasterYSize, back.RasterCount) == (*size, bands)
        ours = rpc.to_gdal_metadata()
        good = same and all(k in md for k in _SCALARS + _COEFFS)
        for k in _SCALARS + _COEFFS if good else ():
            a = np.array(md[k].split(), float)
            b = np.array(ours[k].split(), float)
            good &= a.shape == b.shape and bool(np.all(np.abs(a - b) <= 1e-13 * np.maximum(np.abs(b), 1e-300)))
        if not good:
            raise OutputError("The GeoTIFF GDAL reads back differs from the one written (size, bands or RPC).",
                              "This is a bug: please report it with the raster's gdalinfo.")
    finally:
        back = None

