"""RPC readers, one section per format (the formats :data:`core.rpc.io.KNOWN_FORMATS` lists).

Each returns a :class:`~.model.Rpc` in GDAL's RPC-domain semantics; :func:`core.rpc.io.read_rpc`
recognises the format from a file's content and calls the right one.
"""

from __future__ import annotations

import json
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from ..errors import MetadataError, RpcError
from ..io.raster import is_gdal_connection
from ..io.xmlsafe import find_text, parse_xml
from ._common import (
    _ATTACH_HINT,
    _BOUNDS,
    _COEFFS,
    _CORRUPT_HINT,
    _INVERSE,
    _SCALARS,
    _existing_file,
    _make_rpc,
    _number,
    _open_raster,
    _QuietGdal,
    _read_text,
    _unknown_format,
)
from .model import Rpc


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
    if not p.exists() and not is_gdal_connection(path):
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
    rpc = _make_rpc(p, fmt, scalars, coeffs, err_bias=md.get("ERR_BIAS"), err_rand=md.get("ERR_RAND"),
                    bounds=bounds or None)
    rpc.image_size = (int(ds.RasterXSize), int(ds.RasterYSize))  # the raster's own size (not a QGIS view's)
    return rpc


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
    LINE_OFF and SAMP_OFF are converted from DIMAP's first-pixel convention to
    GDAL's (0 at the centre of the first pixel).  DIMAP's origin follows the
    sensor profile (``METADATA_PROFILE``): 1 for Pleiades 1A/1B and SPOT 6/7
    (``PHR_SENSOR``, ``S6_SENSOR``, ``S7_SENSOR``), 0 for Pleiades Neo
    (``PNEO_SENSOR``; Airbus's answer in GDAL issue #5716).  That is what GDAL
    >= 3.7.1 does (its PR #7653); GDAL 3.5 to 3.7.0 (Debian 12's 3.6.2) read
    the origin from v3's ``ImagetoGround_Validity_Domain`` FIRST_COL/FIRST_ROW
    instead, which gives the same answer wherever a product's FIRST_COL is its
    profile's origin.  Without a known profile: FIRST_COL/FIRST_ROW in v3, 1 in
    v2.
    """
    p = _existing_file(path)
    return _dimap_from_root(parse_xml(p), p)


#: DIMAP's first-pixel index by sensor profile (the centre of the first pixel), as GDAL >= 3.7.1 reads it
_DIMAP_PROFILE_ORIGIN = {"PHR_SENSOR": 1.0, "S6_SENSOR": 1.0, "S7_SENSOR": 1.0, "PNEO_SENSOR": 0.0}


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
    profile = find_text(root, "Metadata_Identification/METADATA_PROFILE", source, required=False)
    if profile in _DIMAP_PROFILE_ORIGIN:
        first_col = first_row = _DIMAP_PROFILE_ORIGIN[profile]
        dom = f"{val}/GroundtoImage_Validity_Domain" if v3 else f"{val}/Inverse_Model_Validity_Domain"
    elif v3:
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
    extra = {"first_col": repr(float(first_col)), "first_row": repr(float(first_row))}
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


