"""Read RPCs from every vendor format we meet, and write them where GDAL finds them.

This module is the public entry: :func:`read_rpc` recognises a file's format and
dispatches; the readers themselves live in :mod:`.readers` (one section per
format), the writers in :mod:`.writers`, what they share in :mod:`._common`;
every name below is importable from here.

Readers (all return a :class:`~.model.Rpc` in GDAL's RPC-domain semantics):

* :func:`read_rpc` -- any file; the format is recognised from the *content*,
  not the extension, and dispatched to one of the readers below;
* :func:`read_raster_rpc` -- the RPC GDAL finds for a raster (GeoTIFF RPC tag,
  NITF RPC00B, ``<name>_RPC.TXT`` / ``<name>_rpc.txt`` / ``<name>.RPB`` /
  vendor XML sidecars, a VRT's ``RPC`` metadata domain);
* :func:`read_rpc_txt` -- ``KEY: value [unit]`` text: GDAL's ``_RPC.TXT``,
  IKONOS/GeoEye ``_rpc.txt``, SkySat/Planet RPC text (CRLF or LF);
* :func:`read_rpb` -- Maxar/DigitalGlobe ``.RPB`` (RPC00B keyword file);
* :func:`read_dimap_rpc` -- Airbus DIMAP v2 (Pleiades, SPOT 6/7) and v3
  (Pleiades Neo) RPC XML: the ground -> image model becomes the RPC, the
  image -> ground model ``Rpc.inverse``;
* :func:`read_maxar_xml` -- Maxar/DigitalGlobe XML (``isd/RPB/IMAGE``, short or
  full product XML);
* :func:`read_rpc_json` -- JSON holding an ``rpc`` object with rpcm/IARPA keys
  (``row_offset``, ``col_num``, ...) or GDAL keys (``LINE_OFF``, ...).

Offsets follow GDAL everywhere: sample/line are pixel-centre coordinates with
(0, 0) the centre of the first pixel.  DIMAP files count from their sensor
profile's origin (1 for Pleiades 1A/1B and SPOT 6/7, 0 for Pleiades Neo); the
reader subtracts it as GDAL >= 3.7.1 does, so both agree (GDAL 3.5-3.7.0 read
v3's ``ImagetoGround_Validity_Domain/FIRST_COL`` instead: the same wherever a
product's FIRST_COL is its profile's origin).

Validity bounds (``min_lon`` ...) are checked against the offsets before they
are kept: files with longitude and latitude swapped (real SPOT 6 RPCs) are
corrected, implausible bounds dropped; ``Rpc.extra["bounds_note"]`` says which.

Writers (atomic: nothing is left behind on failure; the input is never touched):

* :func:`write_rpc_txt` -- GDAL's ``_RPC.TXT`` sidecar format;
* :func:`write_rpc_vrt` -- a VRT that wraps an unmodified raster and carries
  the RPC in its ``RPC`` metadata domain;
* :func:`write_rpc_raster` -- that VRT, or for a ``.tif`` name a GeoTIFF copy
  with the RPC in its RPC tag.

Every number is written with ``repr`` precision, so GDAL reads back exactly the
doubles we hold.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

from ..errors import RpcError
from ..io.xmlsafe import parse_xml
from ._common import _SNIFF_BYTES, KNOWN_FORMATS, _existing_file, _open_raster, _unknown_format
from .model import Rpc
from .readers import (
    _dimap_from_root,
    _maxar_from_root,
    read_dimap_rpc,
    read_maxar_xml,
    read_raster_rpc,
    read_rpb,
    read_rpc_json,
    read_rpc_txt,
)
from .writers import (
    GCPS_DROPPED_KEY,
    WINDOW_KEY,
    WINDOW_SOURCE_KEY,
    check_window,
    rpc_txt_sidecar_path,
    rpc_txt_text,
    write_rpc_raster,
    write_rpc_txt,
    write_rpc_vrt,
)

__all__ = [
    "GCPS_DROPPED_KEY",
    "KNOWN_FORMATS",
    "WINDOW_KEY",
    "WINDOW_SOURCE_KEY",
    "check_window",
    "pixel_grid_note",
    "read_raster_window",
    "read_dimap_rpc",
    "read_maxar_xml",
    "read_raster_rpc",
    "read_rpb",
    "read_rpc",
    "read_rpc_json",
    "read_rpc_txt",
    "rpc_txt_sidecar_path",
    "rpc_txt_text",
    "write_rpc_raster",
    "write_rpc_txt",
    "write_rpc_vrt",
]


def read_raster_window(path: str | os.PathLike) -> tuple[tuple[int, int, int, int], str] | None:
    """``((col_off, row_off, width, height), source)`` where the raster is a window of another one (a VRT of
    ``sarstereo:sarrpc`` with WINDOW, see :func:`write_rpc_vrt`): its pixel (0, 0) is the source's
    (col_off, row_off).  None for any other raster, or one GDAL cannot open."""
    ds, _ = _open_raster(str(path))
    if ds is None:
        return None
    text = ds.GetMetadataItem(WINDOW_KEY) or ""
    source = ds.GetMetadataItem(WINDOW_SOURCE_KEY) or ""
    try:
        values = tuple(int(v) for v in text.split(","))
    except ValueError:
        return None
    return (values, source) if len(values) == 4 else None


def pixel_grid_note(path: str | os.PathLike, role: str = "") -> str:
    """A sentence saying which pixel grid the raster's pixel coordinates are in, where it is a window of another
    raster (see :func:`read_raster_window`); "" otherwise."""
    found = read_raster_window(path)
    if found is None:
        return ""
    (c0, r0, w, h), source = found
    who = f"the {role} image {Path(path).name}" if role else Path(path).name
    return (f"Pixel coordinates of {who} are in its own grid, a {w} x {h} px window of "
            f"{Path(source).name or 'its source raster'}: its pixel (0, 0) is pixel ({c0}, {r0}) there "
            "(add the offsets for the source's pixel coordinates).")


# ---------------------------------------------------------------------------------------
# dispatch
# ---------------------------------------------------------------------------------------
_RASTER_MAGIC = (b"II*\x00", b"MM\x00*", b"II+\x00", b"MM\x00+", b"NITF", b"NSIF", b"\x00\x00\x00\x0cjP  ",
                 b"\xff\x4f\xff\x51", b"\x89PNG", b"\xff\xd8\xff")
_TXT_KEY = re.compile(r"^\s*(LINE|SAMP|LAT|LONG|HEIGHT)_(OFF|SCALE|NUM_COEFF|DEN_COEFF)\w*\s*[:=]",
                      re.MULTILINE | re.IGNORECASE)
_RPB_KEY = re.compile(r"^\s*(BEGIN_GROUP\s*=\s*IMAGE|lineOffset\s*=)", re.MULTILINE | re.IGNORECASE)


def read_rpc(path: str | os.PathLike) -> Rpc:
    """Read an RPC from any supported file; the format is recognised from its content.

    Args:
        path: an RPC file in one of :data:`KNOWN_FORMATS`, or a raster GDAL
            opens that carries an RPC.
    Returns:
        the :class:`~.model.Rpc`; ``rpc.source`` names the file and the format.
    Raises:
        RpcError: unknown format (the message lists the known ones), a raster
            without RPC, or an incomplete/malformed RPC (naming what is wrong).
        MetadataError: malformed XML (naming the file and the position).
    """
    p = _existing_file(path)
    try:
        with p.open("rb") as f:
            head = f.read(_SNIFF_BYTES)
    except OSError as err:
        raise RpcError(f"Cannot read {p}: {err.strerror}.") from err
    if not head.strip():
        raise RpcError(f"{p} is empty.", "Give the product's original RPC file.")
    if head.startswith(_RASTER_MAGIC) or b"\x00" in head:
        if not head.startswith(_RASTER_MAGIC) and _open_raster(str(p))[0] is None:
            raise _unknown_format(p, " (binary content that GDAL does not open as a raster)")
        return read_raster_rpc(p)  # a damaged raster of a known kind gets GDAL's own message
    text_head = head.lstrip(b"\xef\xbb\xbf \t\r\n").decode("utf-8", errors="replace")
    if text_head.startswith("<"):
        return _read_xml_any(p)
    if text_head.startswith(("{", "[")):
        return read_rpc_json(p)
    if _RPB_KEY.search(text_head):
        return read_rpb(p)
    if _TXT_KEY.search(text_head):
        return read_rpc_txt(p)
    ds, _ = _open_raster(str(p))
    if ds is not None:
        return read_raster_rpc(p)
    raise _unknown_format(p)


def _read_xml_any(p: Path) -> Rpc:
    root = parse_xml(p)
    if root.find(".//Global_RFM") is not None or any(
            rfm.find(t) is not None for rfm in root.iter("Rational_Function_Model")
            for t in ("Inverse_Model", "GroundtoImage_Values")):
        return _dimap_from_root(root, p)
    if root.tag == "Dimap_Document":
        # a DIMAP product file (DIM_*.XML): follow its reference to the RPC file
        for comp in root.iter("Rational_Function_Model"):
            node = comp.find("Component/COMPONENT_PATH")
            href = node.get("href") if node is not None else None
            if href and (p.parent / href).is_file() and (p.parent / href).resolve() != p.resolve():
                return read_dimap_rpc(p.parent / href)
    if root.tag in ("isd", "RPB") or root.find(".//RPB/IMAGE") is not None:
        return _maxar_from_root(root, p)
    ds, _ = _open_raster(str(p))
    if ds is not None:
        return read_raster_rpc(p)
    raise _unknown_format(p, f" (an XML document whose root element is <{root.tag}>)")


