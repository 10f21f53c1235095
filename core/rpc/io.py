"""Read RPCs from every vendor format we meet, and write them where GDAL finds them.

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
(0, 0) the centre of the first pixel.  DIMAP files count from 1 (v2) or from
``ImagetoGround_Validity_Domain/FIRST_COL`` (v3); the reader subtracts that,
exactly as GDAL's DIMAP reader does, so both agree.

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

import json
import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from osgeo import gdal

from ..errors import InputError, MetadataError, OutputError, RpcError
from ..io.outputs import atomic_output
from ..io.xmlsafe import find_text, parse_xml, parse_xml_bytes
from .model import Rpc

__all__ = [
    "KNOWN_FORMATS",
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

#: the formats :func:`read_rpc` recognises (quoted in its error messages)
KNOWN_FORMATS = (
    "a raster GDAL opens that carries an RPC (GeoTIFF RPC tag, NITF RPC00B, a VRT with an RPC "
    "metadata domain, or a raster with a <name>_RPC.TXT, <name>.RPB or vendor XML sidecar)",
    "RPC text 'KEY: value' (GDAL _RPC.TXT, IKONOS/GeoEye _rpc.txt, SkySat/Planet RPC text)",
    "Maxar/DigitalGlobe .RPB (RPC00B keyword file)",
    "Maxar/DigitalGlobe XML (isd/RPB/IMAGE)",
    "Airbus DIMAP v2/v3 RPC XML (Pleiades, SPOT 6/7, Pleiades Neo)",
    "JSON with an 'rpc' object (rpcm/IARPA keys such as row_offset, or GDAL keys such as LINE_OFF)",
)

_SCALARS = ("LINE_OFF", "SAMP_OFF", "LAT_OFF", "LONG_OFF", "HEIGHT_OFF",
            "LINE_SCALE", "SAMP_SCALE", "LAT_SCALE", "LONG_SCALE", "HEIGHT_SCALE")
_COEFFS = ("LINE_NUM_COEFF", "LINE_DEN_COEFF", "SAMP_NUM_COEFF", "SAMP_DEN_COEFF")
_INVERSE = ("LON_NUM_COEFF", "LON_DEN_COEFF", "LAT_NUM_COEFF", "LAT_DEN_COEFF")
_BOUNDS = ("MIN_LONG", "MIN_LAT", "MAX_LONG", "MAX_LAT")
_FIELD = {"LINE_OFF": "line_off", "SAMP_OFF": "samp_off", "LAT_OFF": "lat_off", "LONG_OFF": "lon_off",
          "HEIGHT_OFF": "height_off", "LINE_SCALE": "line_scale", "SAMP_SCALE": "samp_scale",
          "LAT_SCALE": "lat_scale", "LONG_SCALE": "lon_scale", "HEIGHT_SCALE": "height_scale",
          "LINE_NUM_COEFF": "line_num", "LINE_DEN_COEFF": "line_den", "SAMP_NUM_COEFF": "samp_num",
          "SAMP_DEN_COEFF": "samp_den"}
_ATTACH_HINT = ("Attach an RPC to the raster with the sarstereo:attachrpc algorithm (from the vendor's RPC file), "
                "or put the vendor's <name>_RPC.TXT or <name>.RPB next to it.")
_CORRUPT_HINT = "The RPC file is incomplete or damaged; use the product's original RPC file."
_MAX_TEXT_BYTES = 64 * 1024 * 1024
_SNIFF_BYTES = 65536


# ---------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------
def _number(text, what: str, source: str) -> float:
    """``text`` as a float (the first token, so ``+005124.00 pixels`` reads 5124)."""
    if isinstance(text, bool):
        raise RpcError(f"{source}: {what} is {text!r}, not a number.", _CORRUPT_HINT)
    if isinstance(text, (int, float)):
        return float(text)
    tokens = str(text).split()
    try:
        return float(tokens[0])
    except (IndexError, ValueError):
        raise RpcError(f"{source}: {what} is {str(text).strip()!r}, not a number.", _CORRUPT_HINT) from None


def _numbers(values, what: str, source: str, count: int = 20) -> list[float]:
    """A list of exactly ``count`` numbers from a list or a space/comma separated text."""
    if isinstance(values, str):
        items = values.replace(",", " ").replace("(", " ").replace(")", " ").split()
    elif isinstance(values, Sequence):
        items = list(values)
    else:
        raise RpcError(f"{source}: {what} is not a list of numbers.", _CORRUPT_HINT)
    if len(items) != count:
        raise RpcError(f"{source}: {what} has {len(items)} values; RPC00B needs {count}.", _CORRUPT_HINT)
    return [_number(v, f"{what} value {i + 1}", source) for i, v in enumerate(items)]


def _plausible(lo: float, hi: float, off: float, scale: float) -> bool:
    """Do the bounds [lo, hi] fit a model centred on ``off`` with half-width ``scale``?"""
    s = abs(scale)
    margin = 0.25 * s + 1e-9
    return (lo - margin <= off <= hi + margin) and (hi - lo) <= 4.0 * s + 1e-9


def _checked_bounds(values: Mapping[str, float | None], lon_off: float, lon_scale: float,
                    lat_off: float, lat_scale: float) -> tuple[dict[str, float | None], str]:
    """Validity bounds made safe: swapped lon/lat corrected, implausible ones dropped."""
    none = {"min_lon": None, "min_lat": None, "max_lon": None, "max_lat": None}
    got = [values.get(k) for k in ("min_lon", "min_lat", "max_lon", "max_lat")]
    if all(v is None for v in got):
        return none, ""
    if any(v is None or not math.isfinite(v) for v in got):
        return none, "incomplete validity bounds in the file were ignored"
    min_lon, max_lon = sorted((got[0], got[2]))
    min_lat, max_lat = sorted((got[1], got[3]))
    if _plausible(min_lon, max_lon, lon_off, lon_scale) and _plausible(min_lat, max_lat, lat_off, lat_scale):
        return {"min_lon": min_lon, "min_lat": min_lat, "max_lon": max_lon, "max_lat": max_lat}, ""
    if _plausible(min_lat, max_lat, lon_off, lon_scale) and _plausible(min_lon, max_lon, lat_off, lat_scale):
        return ({"min_lon": min_lat, "min_lat": min_lon, "max_lon": max_lat, "max_lat": max_lon},
                "the file's validity bounds had longitude and latitude swapped; corrected")
    return none, "the file's validity bounds do not match LONG_OFF/LAT_OFF and were ignored"


def _make_rpc(path: Path, fmt: str, scalars: Mapping[str, object], coeffs: Mapping[str, object], *,
              err_bias=None, err_rand=None, bounds: Mapping[str, object] | None = None,
              inverse: Mapping[str, object] | None = None, extra: Mapping[str, str] | None = None) -> Rpc:
    """Build the Rpc from GDAL-keyed values, with errors that name the file."""
    name = path.name
    source = str(path)
    missing = [k for k in _SCALARS if scalars.get(k) is None] + [k for k in _COEFFS if coeffs.get(k) is None]
    if missing:
        raise RpcError(f"{source} ({fmt}) lacks {', '.join(missing)}.", _CORRUPT_HINT)
    kwargs = {_FIELD[k]: _number(scalars[k], k, source) for k in _SCALARS}
    kwargs.update({_FIELD[k]: _numbers(coeffs[k], k, source) for k in _COEFFS})
    for key, value in (("err_bias", err_bias), ("err_rand", err_rand)):
        v = None if value is None else _number(value, key.upper(), source)
        kwargs[key] = None if v is None or v < 0 or not math.isfinite(v) else v
    note = ""
    if bounds:
        raw = {k: None if bounds.get(g) is None else _number(bounds[g], g, source)
               for k, g in zip(("min_lon", "min_lat", "max_lon", "max_lat"), _BOUNDS)}
        checked, note = _checked_bounds(raw, kwargs["lon_off"], kwargs["lon_scale"],
                                        kwargs["lat_off"], kwargs["lat_scale"])
        kwargs.update(checked)
    if inverse is not None:
        kwargs["inverse"] = {k.split("_COEFF")[0].lower(): np.array(_numbers(inverse[k], k, source))
                             for k in _INVERSE}
    extra = dict(extra or {})
    extra["format"] = fmt
    if note:
        extra["bounds_note"] = note
    try:
        return Rpc(**kwargs, source=f"{name} ({fmt})", extra=extra)
    except RpcError as err:
        raise RpcError(f"{source}: {err.message}", err.hint or _CORRUPT_HINT) from None


class _QuietGdal:
    """Silence GDAL's error printing for a block; works with and without gdal.UseExceptions()."""

    def __enter__(self):
        gdal.PushErrorHandler("CPLQuietErrorHandler")
        gdal.ErrorReset()
        return self

    def __exit__(self, *exc):
        gdal.PopErrorHandler()
        return False


def _open_raster(path: str):
    """Open a raster read-only with GDAL; returns (dataset or None, GDAL's error message)."""
    with _QuietGdal():
        try:
            ds = gdal.OpenEx(path, gdal.OF_RASTER | gdal.OF_READONLY)
        except RuntimeError as err:
            return None, str(err)
        return ds, (gdal.GetLastErrorMsg() if ds is None else "")


def _existing_file(path) -> Path:
    p = Path(path)
    if not p.exists():
        raise RpcError(f"The RPC file {p} does not exist.", "Check the path.")
    if p.is_dir():
        raise RpcError(f"{p} is a folder, not an RPC file or a raster.",
                       "Give the RPC file itself (or the raster that carries the RPC).")
    return p


def _read_text(path: Path) -> str:
    try:
        size = path.stat().st_size
        if size > _MAX_TEXT_BYTES:
            raise RpcError(f"{path} is {size / 1e6:.0f} MB, far too large for an RPC text file.",
                           "Give the RPC file itself.")
        data = path.read_bytes()
    except OSError as err:
        raise RpcError(f"Cannot read {path}: {err.strerror}.") from err
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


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


def _unknown_format(p: Path, what: str = "") -> RpcError:
    listed = "; ".join(f"({i + 1}) {f}" for i, f in enumerate(KNOWN_FORMATS))
    return RpcError(f"{p} is not an RPC in a format we know{what}. Known formats: {listed}.",
                    "Give the vendor's RPC file or a raster that carries the RPC.")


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


# ---------------------------------------------------------------------------------------
# GDAL rasters
# ---------------------------------------------------------------------------------------
def read_raster_rpc(path: str | os.PathLike) -> Rpc:
    """The RPC GDAL reads for a raster (``ds.GetMetadata("RPC")``).

    GDAL looks in the file (GeoTIFF RPC tag, NITF RPC00B TRE, a VRT's RPC
    domain) and in sidecars (``<name>_RPC.TXT``, ``<name>_rpc.txt``,
    ``<name>.RPB``, Maxar ``<name>.XML``, Airbus ``RPC_*.XML``, ``.aux.xml``).

    Raises:
        RpcError: GDAL cannot open the raster, or finds no RPC for it.
    """
    p = Path(path)
    if not p.exists() and not str(path).startswith("/vsi"):
        raise RpcError(f"The raster {p} does not exist.", "Check the path.")
    ds, msg = _open_raster(str(path))
    if ds is None:
        raise RpcError(f"GDAL cannot open {p} as a raster{': ' + msg.strip() if msg.strip() else ''}.",
                       "Give a raster GDAL reads, or the vendor's RPC file itself.")
    with _QuietGdal():
        md = ds.GetMetadata("RPC") or {}
        driver = ds.GetDriver().ShortName
        files = ds.GetFileList() or []
    if not md:
        raise RpcError(f"The raster {p} carries no RPC: GDAL ({driver}) finds none in the file or its sidecars.",
                       _ATTACH_HINT)
    sidecars = [Path(f).name for f in files[1:]
                if re.search(r"(_rpc\.txt|\.rpb|\.xml)$", f, re.IGNORECASE) and not f.lower().endswith(".aux.xml")]
    fmt = f"GDAL {driver} RPC metadata" + (f" via {', '.join(sidecars)}" if sidecars else "")
    scalars = {k: md.get(k) for k in _SCALARS}
    coeffs = {k: md.get(k) for k in _COEFFS}
    bounds = {k: md[k] for k in _BOUNDS if k in md}
    missing = [k for k in _SCALARS + _COEFFS if md.get(k) is None]
    if missing:
        raise RpcError(f"The RPC metadata GDAL reads for {p} lacks {', '.join(missing)}.", _ATTACH_HINT)
    return _make_rpc(p, fmt, scalars, coeffs, err_bias=md.get("ERR_BIAS"), err_rand=md.get("ERR_RAND"),
                     bounds=bounds or None)


# ---------------------------------------------------------------------------------------
# KEY: value text (_RPC.TXT, _rpc.txt, SkySat/Planet)
# ---------------------------------------------------------------------------------------
_LINE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*[:=]\s*(.*?)\s*$")


def read_rpc_txt(path: str | os.PathLike) -> Rpc:
    """Read ``KEY: value [unit]`` RPC text (GDAL ``_RPC.TXT``, IKONOS ``_rpc.txt``, SkySat/Planet).

    Coefficients are ``LINE_NUM_COEFF_1`` ... ``_20`` lines (or one line with
    all 20 values); units after the number (``pixels``, ``degrees``,
    ``meters``) are ignored; CRLF and LF both work.  Optional ``ERR_BIAS``,
    ``ERR_RAND``, ``MIN_LONG`` ... and an image -> ground model in
    ``LON_NUM_COEFF_i`` ... (rpcm's extended form) are read too.
    """
    p = _existing_file(path)
    values: dict[str, str] = {}
    for raw in _read_text(p).splitlines():
        m = _LINE.match(raw)
        if m:
            values.setdefault(m.group(1).upper(), m.group(2))  # the first wins, as in GDAL

    def coeff_list(key):
        items = [values.get(f"{key}_{i}") for i in range(1, 21)]
        if all(v is None for v in items):
            return values.get(key)
        absent = [f"{key}_{i}" for i, v in enumerate(items, 1) if v is None]
        if absent:
            raise RpcError(f"{p} (RPC text) lacks {', '.join(absent)}.", _CORRUPT_HINT)
        return [v.split()[0] if v.split() else v for v in items]

    fmt = "RPC text"
    inverse = None
    if any(f"{k}_1" in values or k in values for k in _INVERSE):
        inverse = {k: coeff_list(k) for k in _INVERSE}
        if any(v is None for v in inverse.values()):
            raise RpcError(f"{p} (RPC text) has an incomplete image-to-ground model "
                           f"(needs {', '.join(_INVERSE)}).", _CORRUPT_HINT)
    return _make_rpc(p, fmt, {k: values.get(k) for k in _SCALARS}, {k: coeff_list(k) for k in _COEFFS},
                     err_bias=values.get("ERR_BIAS"), err_rand=values.get("ERR_RAND"),
                     bounds={k: values[k] for k in _BOUNDS if k in values} or None, inverse=inverse)


# ---------------------------------------------------------------------------------------
# Maxar .RPB
# ---------------------------------------------------------------------------------------
_RPB_MAP = {"lineoffset": "LINE_OFF", "sampoffset": "SAMP_OFF", "latoffset": "LAT_OFF", "longoffset": "LONG_OFF",
            "heightoffset": "HEIGHT_OFF", "linescale": "LINE_SCALE", "sampscale": "SAMP_SCALE",
            "latscale": "LAT_SCALE", "longscale": "LONG_SCALE", "heightscale": "HEIGHT_SCALE",
            "linenumcoef": "LINE_NUM_COEFF", "linedencoef": "LINE_DEN_COEFF", "sampnumcoef": "SAMP_NUM_COEFF",
            "sampdencoef": "SAMP_DEN_COEFF"}
_RPB_NAMES = {k.lower(): f"IMAGE.{k}" for k in (
    "lineOffset", "sampOffset", "latOffset", "longOffset", "heightOffset", "lineScale", "sampScale", "latScale",
    "longScale", "heightScale", "lineNumCoef", "lineDenCoef", "sampNumCoef", "sampDenCoef")}


def _parse_keywords(text: str, source: str) -> dict[str, str]:
    """Parse an ODL-like keyword file (``key = value;``, groups, ``( a, b, ... )`` lists).

    Keys are returned lower-case and prefixed with their group (``image.lineoffset``).
    """
    out: dict[str, str] = {}
    groups: list[str] = []
    pos, n = 0, len(text)
    token = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_.]*)\s*(=)?\s*", re.S)
    while pos < n:
        m = token.match(text, pos)
        if not m or not m.group(1):
            rest = text[pos:].strip()
            if not rest:
                break
            raise RpcError(f"{source}: cannot parse the .RPB text near {rest[:40]!r}.", _CORRUPT_HINT)
        key = m.group(1)
        pos = m.end()
        if key.upper() == "END" and not m.group(2):
            break
        if not m.group(2):
            raise RpcError(f"{source}: '{key}' has no '= value' in the .RPB text.", _CORRUPT_HINT)
        if pos < n and text[pos] == "(":
            close = text.find(")", pos)
            if close < 0:
                raise RpcError(f"{source}: the list of {key} is not closed with ')'; the file is truncated.",
                               _CORRUPT_HINT)
            value = text[pos + 1:close]
            pos = close + 1
        elif pos < n and text[pos] == '"':
            close = text.find('"', pos + 1)
            if close < 0:
                raise RpcError(f"{source}: the text value of {key} is not closed; the file is truncated.",
                               _CORRUPT_HINT)
            value = text[pos + 1:close]
            pos = close + 1
        else:
            m2 = re.compile(r"[^;\r\n]*").match(text, pos)
            value = m2.group(0).strip()
            pos = m2.end()
        semi = re.compile(r"\s*;?").match(text, pos)
        pos = semi.end()
        ukey = key.upper()
        if ukey == "BEGIN_GROUP" or ukey == "BEGIN_OBJECT":
            groups.append(value.strip().lower())
            continue
        if ukey == "END_GROUP" or ukey == "END_OBJECT":
            if groups:
                groups.pop()
            continue
        full = ".".join(groups + [key.lower()])
        out.setdefault(full, value.strip())
    return out


def read_rpb(path: str | os.PathLike) -> Rpc:
    """Read a Maxar/DigitalGlobe ``.RPB`` file (RPC00B, ``BEGIN_GROUP = IMAGE``)."""
    p = _existing_file(path)
    kw = _parse_keywords(_read_text(p), str(p))
    spec = kw.get("specid", "RPC00B").strip('"').upper()
    if spec != "RPC00B":
        raise RpcError(f"{p} holds an {spec} model; only RPC00B (the term order GDAL uses) is supported.",
                       "Ask the vendor for the RPC00B version of the RPC.")
    scalars, coeffs = {}, {}
    for rpb_key, gdal_key in _RPB_MAP.items():
        value = kw.get(f"image.{rpb_key}")
        (coeffs if gdal_key in _COEFFS else scalars)[gdal_key] = value
    missing = [_RPB_NAMES[k] for k, g in _RPB_MAP.items()
               if (coeffs if g in _COEFFS else scalars).get(g) is None]
    if missing:
        raise RpcError(f"{p} (Maxar .RPB) lacks {', '.join(missing)}.", _CORRUPT_HINT)
    extra = {k: kw[k].strip('"') for k in ("satid", "bandid") if k in kw}
    return _make_rpc(p, "Maxar RPB", scalars, coeffs, err_bias=kw.get("image.errbias"),
                     err_rand=kw.get("image.errrand"), extra=extra)


# ---------------------------------------------------------------------------------------
# Maxar XML
# ---------------------------------------------------------------------------------------
def read_maxar_xml(path: str | os.PathLike) -> Rpc:
    """Read the RPB section of a Maxar/DigitalGlobe XML (``isd/RPB/IMAGE``), short or full product XML."""
    p = _existing_file(path)
    return _maxar_from_root(parse_xml(p), p)


def _maxar_from_root(root: ET.Element, p: Path) -> Rpc:
    source = str(p)
    if root.tag == "RPB":
        base, prefix = root, "IMAGE/"
    elif root.find("RPB") is not None:
        base, prefix = root, "RPB/IMAGE/"
    else:
        base, prefix = root.find(".//RPB"), "IMAGE/"
    if base is None:
        raise RpcError(f"{p} is a Maxar XML without an RPB section; it holds no RPC.",
                       "Use the product XML that includes <RPB>, or the .RPB file.")
    rpb = base if prefix == "IMAGE/" else base.find("RPB")
    spec = (find_text(rpb, "SPECID", source, required=False) or "RPC00B").upper()
    if spec != "RPC00B":
        raise RpcError(f"{p} holds an {spec} model; only RPC00B is supported.",
                       "Ask the vendor for the RPC00B version of the RPC.")
    tags = {"LINE_OFF": "LINEOFFSET", "SAMP_OFF": "SAMPOFFSET", "LAT_OFF": "LATOFFSET", "LONG_OFF": "LONGOFFSET",
            "HEIGHT_OFF": "HEIGHTOFFSET", "LINE_SCALE": "LINESCALE", "SAMP_SCALE": "SAMPSCALE",
            "LAT_SCALE": "LATSCALE", "LONG_SCALE": "LONGSCALE", "HEIGHT_SCALE": "HEIGHTSCALE"}
    scalars = {k: find_text(base, prefix + t, source) for k, t in tags.items()}
    coeffs = {key: find_text(base, f"{prefix}{tag}List/{tag}", source)
              for key, tag in (("LINE_NUM_COEFF", "LINENUMCOEF"), ("LINE_DEN_COEFF", "LINEDENCOEF"),
                               ("SAMP_NUM_COEFF", "SAMPNUMCOEF"), ("SAMP_DEN_COEFF", "SAMPDENCOEF"))}
    extra = {}
    sat = find_text(rpb, "SATID", source, required=False)
    if sat:
        extra["satid"] = sat
    return _make_rpc(p, "Maxar XML", scalars, coeffs,
                     err_bias=find_text(base, prefix + "ERRBIAS", source, required=False),
                     err_rand=find_text(base, prefix + "ERRRAND", source, required=False), extra=extra)


# ---------------------------------------------------------------------------------------
# Airbus DIMAP
# ---------------------------------------------------------------------------------------
def read_dimap_rpc(path: str | os.PathLike) -> Rpc:
    """Read an Airbus DIMAP RPC XML (``RPC_*.XML`` of Pleiades, SPOT 6/7, Pleiades Neo).

    The ground -> image model (DIMAP v2 ``Inverse_Model``, v3
    ``GroundtoImage_Values``) becomes the RPC; the image -> ground model (v2
    ``Direct_Model``, v3 ``ImagetoGround_Values``) becomes ``Rpc.inverse``.
    LINE_OFF and SAMP_OFF are converted from DIMAP's first-pixel convention (1
    in v2; ``ImagetoGround_Validity_Domain`` FIRST_ROW/FIRST_COL in v3) to
    GDAL's (0), as GDAL's own DIMAP reader does.
    """
    p = _existing_file(path)
    return _dimap_from_root(parse_xml(p), p)


def _dimap_from_root(root: ET.Element, p: Path) -> Rpc:
    source = str(p)
    grfm = root.find(".//Global_RFM")
    if grfm is None:
        grfm = root.find(".//Rational_Function_Model")
    if grfm is None:
        raise MetadataError(f"{source}: the element Rational_Function_Model/Global_RFM is missing.", _CORRUPT_HINT)
    v3 = grfm.find("GroundtoImage_Values") is not None
    g2i, i2g = ("GroundtoImage_Values", "ImagetoGround_Values") if v3 else ("Inverse_Model", "Direct_Model")
    if grfm.find(g2i) is None:
        raise MetadataError(f"{source}: the element Global_RFM/{g2i} (the ground-to-image model) is missing.",
                            _CORRUPT_HINT)
    val = "RFM_Validity"
    scalars = {k: find_text(grfm, f"{val}/{k}", source) for k in _SCALARS}
    coeffs = {k: [find_text(grfm, f"{g2i}/{k}_{i}", source) for i in range(1, 21)] for k in _COEFFS}
    if v3:
        first_col = find_text(grfm, f"{val}/ImagetoGround_Validity_Domain/FIRST_COL", source, required=False)
        first_row = find_text(grfm, f"{val}/ImagetoGround_Validity_Domain/FIRST_ROW", source, required=False)
        first_col = 1.0 if first_col is None else _number(first_col, "FIRST_COL", source)
        first_row = first_col if first_row is None else _number(first_row, "FIRST_ROW", source)
        dom = f"{val}/GroundtoImage_Validity_Domain"
    else:
        first_col = first_row = 1.0
        dom = f"{val}/Inverse_Model_Validity_Domain"
    scalars["LINE_OFF"] = _number(scalars["LINE_OFF"], "LINE_OFF", source) - first_row
    scalars["SAMP_OFF"] = _number(scalars["SAMP_OFF"], "SAMP_OFF", source) - first_col
    bounds = {g: find_text(grfm, f"{dom}/{t}", source, required=False)
              for g, t in zip(_BOUNDS, ("FIRST_LON", "FIRST_LAT", "LAST_LON", "LAST_LAT"))}
    inverse = None
    if grfm.find(i2g) is not None:
        names = dict(zip(_INVERSE, _INVERSE if v3 else ("SAMP_NUM_COEFF", "SAMP_DEN_COEFF",
                                                         "LINE_NUM_COEFF", "LINE_DEN_COEFF")))
        inverse = {k: [find_text(grfm, f"{i2g}/{tag}_{i}", source) for i in range(1, 21)]
                   for k, tag in names.items()}
    version = "3" if v3 else "2"
    fmt_node = root.find("Metadata_Identification/METADATA_FORMAT")
    if fmt_node is not None and fmt_node.get("version"):
        version = fmt_node.get("version")
    extra = {"first_col": repr(first_col), "first_row": repr(first_row)}
    profile = find_text(root, "Metadata_Identification/METADATA_PROFILE", source, required=False)
    if profile:
        extra["profile"] = profile
    for tag in ("ERR_BIAS_ROW", "ERR_BIAS_COL"):
        text = find_text(grfm, f"{g2i}/{tag}", source, required=False)
        if text:
            extra[tag.lower() + "_px"] = text
    return _make_rpc(p, f"DIMAP v{version} RPC XML", scalars, coeffs,
                     bounds={k: v for k, v in bounds.items() if v is not None} or None,
                     inverse=inverse, extra=extra)


# ---------------------------------------------------------------------------------------
# JSON
# ---------------------------------------------------------------------------------------
_JSON_MAP = {"row_offset": "LINE_OFF", "col_offset": "SAMP_OFF", "lat_offset": "LAT_OFF",
             "lon_offset": "LONG_OFF", "alt_offset": "HEIGHT_OFF", "row_scale": "LINE_SCALE",
             "col_scale": "SAMP_SCALE", "lat_scale": "LAT_SCALE", "lon_scale": "LONG_SCALE",
             "alt_scale": "HEIGHT_SCALE", "row_num": "LINE_NUM_COEFF", "row_den": "LINE_DEN_COEFF",
             "col_num": "SAMP_NUM_COEFF", "col_den": "SAMP_DEN_COEFF", "lon_num": "LON_NUM_COEFF",
             "lon_den": "LON_DEN_COEFF", "lat_num": "LAT_NUM_COEFF", "lat_den": "LAT_DEN_COEFF"}


def read_rpc_json(path: str | os.PathLike) -> Rpc:
    """Read JSON holding an ``rpc`` object (or being one).

    Keys: rpcm/IARPA style (``row_offset``, ``col_scale``, ``row_num`` ...,
    optionally ``lon_num`` ... for an image -> ground model) or GDAL style
    (``LINE_OFF`` ..., coefficients as lists or space-separated text).
    """
    p = _existing_file(path)
    try:
        doc = json.loads(_read_text(p))
    except json.JSONDecodeError as err:
        raise RpcError(f"{p} is not valid JSON (line {err.lineno}, column {err.colno}): {err.msg}.",
                       "The file may be truncated or damaged; use the original metadata.") from None
    obj = doc.get("rpc") if isinstance(doc, dict) and isinstance(doc.get("rpc"), dict) else doc
    if not isinstance(obj, dict):
        raise _unknown_format(p, " (JSON without an 'rpc' object)")
    values: dict[str, object] = {}
    for key, value in obj.items():
        k = str(key)
        gdal_key = _JSON_MAP.get(k.lower(), k.upper())
        values.setdefault(gdal_key, value)
    if not any(k in values for k in _SCALARS + _COEFFS):
        raise _unknown_format(p, " (JSON without an 'rpc' object)")
    inverse = None
    if any(k in values for k in _INVERSE):
        inverse = {k: values.get(k) for k in _INVERSE}
        if any(v is None for v in inverse.values()):
            raise RpcError(f"{p} (JSON rpc) has an incomplete image-to-ground model (needs lon_num, lon_den, "
                           "lat_num, lat_den).", _CORRUPT_HINT)
    extra = {}
    if isinstance(doc, dict):
        for k in ("min_alt", "max_alt"):
            if isinstance(doc.get(k), (int, float)) and not isinstance(doc.get(k), bool):
                extra[k] = repr(float(doc[k]))
    return _make_rpc(p, "JSON rpc", {k: values.get(k) for k in _SCALARS}, {k: values.get(k) for k in _COEFFS},
                     err_bias=values.get("ERR_BIAS"), err_rand=values.get("ERR_RAND"),
                     bounds={k: values[k] for k in _BOUNDS if k in values} or None, inverse=inverse, extra=extra)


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


def _source_element(parent: ET.Element, tag: str, filename: str, relative: bool, band: str, ds, block) -> None:
    src = ET.SubElement(parent, tag)
    ET.SubElement(src, "SourceFilename", relativeToVRT="1" if relative else "0").text = filename
    ET.SubElement(src, "SourceBand").text = band
    w, h = str(ds.RasterXSize), str(ds.RasterYSize)
    ET.SubElement(src, "SourceProperties", RasterXSize=w, RasterYSize=h, DataType=block[0],
                  BlockXSize=str(block[1]), BlockYSize=str(block[2]))
    ET.SubElement(src, "SrcRect", xOff="0", yOff="0", xSize=w, ySize=h)
    ET.SubElement(src, "DstRect", xOff="0", yOff="0", xSize=w, ySize=h)


def _vrt_xml(ds, filename: str, relative: bool, rpc: Rpc) -> bytes:
    """The VRT document wrapping ``ds`` (referenced as ``filename``) with ``rpc`` in its RPC domain."""
    root = ET.Element("VRTDataset", rasterXSize=str(ds.RasterXSize), rasterYSize=str(ds.RasterYSize))
    srs = ds.GetSpatialRef()
    if srs is not None:
        mapping = ",".join(str(v) for v in srs.GetDataAxisToSRSAxisMapping())
        ET.SubElement(root, "SRS", dataAxisToSRSAxisMapping=mapping).text = srs.ExportToWkt()
    gt = ds.GetGeoTransform(can_return_null=True)
    if gt is not None:
        ET.SubElement(root, "GeoTransform").text = ", ".join(_fmt(v) for v in gt)
    if ds.GetGCPCount() > 0:
        gcp_srs = ds.GetGCPSpatialRef()
        gcps = ET.SubElement(root, "GCPList", Projection=gcp_srs.ExportToWkt() if gcp_srs is not None else "")
        for g in ds.GetGCPs():
            ET.SubElement(gcps, "GCP", Id=g.Id or "", Info=g.Info or "", Pixel=_fmt(g.GCPPixel),
                          Line=_fmt(g.GCPLine), X=_fmt(g.GCPX), Y=_fmt(g.GCPY), Z=_fmt(g.GCPZ))
    default_md = ds.GetMetadata() or {}
    if default_md:
        md_el = ET.SubElement(root, "Metadata")
        for k, v in default_md.items():
            ET.SubElement(md_el, "MDI", key=k).text = v
    md_el = ET.SubElement(root, "Metadata", domain="RPC")
    for k, v in rpc.to_gdal_metadata().items():
        ET.SubElement(md_el, "MDI", key=k).text = v
    first_band = ds.GetRasterBand(1) if ds.RasterCount else None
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
        _source_element(el, "SimpleSource", filename, relative, str(i), ds, (gdal.GetDataTypeName(dt), bx, by))
    if first_band is not None and first_band.GetMaskFlags() == gdal.GMF_PER_DATASET:
        mask = first_band.GetMaskBand()
        mb = ET.SubElement(ET.SubElement(root, "MaskBand"), "VRTRasterBand", dataType="Byte")
        bx, by = mask.GetBlockSize()
        _source_element(mb, "SimpleSource", filename, relative, "mask,1", ds, ("Byte", bx, by))
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="utf-8") + b"\n"


def _check_vrt(tmp: Path, ds, rpc: Rpc) -> None:
    """Open the written VRT with GDAL and confirm it shows the raster and exactly our RPC."""
    vrt, msg = _open_raster(str(tmp))
    if vrt is None:
        raise OutputError(f"GDAL cannot read back the VRT it was given: {msg.strip()}.",
                          "This is a bug: please report it with the raster's gdalinfo.")
    try:
        with _QuietGdal():
            same = (vrt.RasterXSize, vrt.RasterYSize, vrt.RasterCount) == (ds.RasterXSize, ds.RasterYSize,
                                                                         ds.RasterCount)
            md = vrt.GetMetadata("RPC") or {}
        if not same or md != rpc.to_gdal_metadata():
            raise OutputError("The VRT GDAL reads back differs from the one written (size, bands or RPC).",
                              "This is a bug: please report it with the raster's gdalinfo.")
    finally:
        vrt = None


def _open_source(raster_path) -> tuple[Path, bool, object]:
    src = Path(raster_path)
    is_file = src.exists()
    if not is_file and not str(raster_path).startswith("/vsi"):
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


def write_rpc_vrt(raster_path: str | os.PathLike, rpc: Rpc, vrt_path: str | os.PathLike) -> Path:
    """Write a VRT that shows ``raster_path`` unchanged and carries ``rpc`` in its RPC domain.

    The VRT keeps the raster's size, bands, data types, nodata values, colour
    interpretation (and tables), scale/offset, georeferencing and per-dataset
    mask; any RPC the raster has is replaced by ``rpc`` in the VRT (the raster
    is never modified).  The raster is referenced relative to the VRT when both
    are in the same folder, by absolute path otherwise, so the VRT opens from
    any working directory.  GDAL re-reads the VRT before it is committed.

    Raises:
        InputError: GDAL cannot open the raster.
        OutputError: ``vrt_path`` is the raster (or one of its files), or cannot be written.
    Returns:
        the path written.
    """
    src_abs, is_file, ds = _open_source(raster_path)
    final = Path(vrt_path).absolute()
    _refuse_overwrite(ds, src_abs, final)
    relative = is_file and os.path.realpath(src_abs.parent) == os.path.realpath(final.parent)
    filename = src_abs.name if relative else str(src_abs)
    data = _vrt_xml(ds, filename, relative, rpc)
    parse_xml_bytes(data, str(final))  # our own document must parse safely too
    with atomic_output(final) as tmp:
        tmp.write_bytes(data)
        _check_vrt(tmp, ds, rpc)
    return final


def write_rpc_raster(raster_path: str | os.PathLike, rpc: Rpc, out_path: str | os.PathLike) -> Path:
    """Make ``rpc`` the RPC of a raster for GDAL, QGIS and gdalwarp, never touching the input.

    ``out_path`` ending in ``.vrt``: :func:`write_rpc_vrt` (light, exact to the
    last digit).  Ending in ``.tif``/``.tiff``: a GeoTIFF copy of the raster
    with ``rpc`` in its RPC tag (GDAL reads that tag back with 15 significant
    digits, i.e. to about 1e-15 relative).  The write is atomic.

    Raises:
        OutputError: another extension, or ``out_path`` is the input.
    """
    final = Path(out_path).absolute()
    suffix = final.suffix.lower()
    if suffix == ".vrt":
        return write_rpc_vrt(raster_path, rpc, final)
    if suffix not in (".tif", ".tiff"):
        raise OutputError(f"Cannot write a raster with RPC as {final.name}: the name must end in .vrt or .tif.",
                          "Use .vrt (a light wrapper of the raster) or .tif (a GeoTIFF copy).")
    src_abs, _, ds = _open_source(raster_path)
    _refuse_overwrite(ds, src_abs, final)
    mem = f"/vsimem/sarstereo_rpc_{os.getpid()}_{id(rpc)}.vrt"
    gdal.FileFromMemBuffer(mem, _vrt_xml(ds, str(src_abs), False, rpc))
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
            _check_geotiff(tmp, ds, rpc)
    finally:
        gdal.Unlink(mem)
    return final


def _check_geotiff(tmp: Path, ds, rpc: Rpc) -> None:
    back, msg = _open_raster(str(tmp))
    if back is None:
        raise OutputError(f"GDAL cannot read back the GeoTIFF it wrote: {msg.strip()}.")
    try:
        with _QuietGdal():
            md = back.GetMetadata("RPC") or {}
            same = (back.RasterXSize, back.RasterYSize, back.RasterCount) == (ds.RasterXSize, ds.RasterYSize,
                                                                           ds.RasterCount)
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
