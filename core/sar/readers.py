"""One entry point for SAR metadata: :func:`read_sar_metadata` dispatches on what the path is."""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import MetadataError
from ..io.xmlsafe import parse_xml
from .generic import FORMAT_ID, is_generic_json, read_generic_json
from .geometry import SarGeometry
from .sentinel1 import is_sentinel1, read_sentinel1
from .sicd import NITF_SUFFIXES, is_nitf, is_sicd_nitf, is_sicd_xml
from .sicd_model import SicdModel, read_sicd
from .terrasarx import find_terrasarx_xml, read_terrasarx

__all__ = ["KNOWN_FORMATS", "find_sar_metadata", "read_sar_metadata"]

#: what :func:`read_sar_metadata` can read, for messages and documentation
KNOWN_FORMATS = (
    "Sentinel-1 SAFE (folder, manifest.safe or annotation/s1?-*.xml; SM SLC and SM/IW/EW GRD)",
    "TerraSAR-X / TanDEM-X / PAZ level-1b main XML (level1Product; SSC and MGD) or its folder",
    f"generic SAR geometry JSON (format {FORMAT_ID!r}, docs/generic_sar_json.md)",
    "SICD 1.1-1.5 (Umbra, Capella, ICEYE, ...): the NITF, or the SICD XML beside its image",
)


def _unknown(path: Path, what: str) -> MetadataError:
    known = "; ".join(KNOWN_FORMATS)
    return MetadataError(f"{path}: {what}, so it is not SAR metadata this plugin knows. Known formats: {known}.",
                         "Give the product's metadata file or folder.")


def read_sar_metadata(path, polarisation: str | None = None) -> SarGeometry | SicdModel:
    """Read the rigorous SAR geometry of a product, whatever its supported format.

    Args:
        path: a Sentinel-1 SAFE folder / manifest.safe / annotation XML, a TerraSAR-X
            level1Product XML or folder, a generic SAR geometry JSON file, or a SICD NITF or XML
            (its model is a :class:`~.sicd_model.SicdModel`, SICD Volume 3's projection).
        polarisation: the polarisation to use where the product has several (Sentinel-1
            annotations differ per polarisation; TerraSAR-X layers share one geometry).

    Raises:
        MetadataError: the path is missing, of an unknown format (the message lists the
            known ones), or its metadata is unreadable or incomplete.
    """
    path = Path(os.fspath(path))
    if not path.exists():
        raise MetadataError(f"{path} does not exist.", "Check the path of the SAR metadata.")
    if path.is_dir():
        if is_sentinel1(path):
            return read_sentinel1(path, polarisation)
        if find_terrasarx_xml(path) is not None:
            return read_terrasarx(path, polarisation)
        raise _unknown(path, "the folder holds neither a SAFE manifest/annotation nor a level1Product XML")
    name = path.name.lower()
    if name == "manifest.safe":
        return read_sentinel1(path, polarisation)
    if name.endswith(".json"):
        if is_generic_json(path):
            return read_generic_json(path)
        raise _unknown(path, f"the JSON file does not declare the format {FORMAT_ID!r}")
    if name.endswith(".xml"):
        root = parse_xml(path)
        if root.tag == "product" and root.find("adsHeader") is not None:
            return read_sentinel1(path, polarisation)
        if root.tag == "level1Product":
            return read_terrasarx(path, polarisation)
        if root.tag == "SICD":
            return read_sicd(path)  # an incomplete or unsupported SICD is refused naming the element
        raise _unknown(path, f"the XML root element is {root.tag!r}")
    if name.endswith(NITF_SUFFIXES) or is_nitf(path):
        return read_sicd(path)
    raise _unknown(path, "the file is neither XML, JSON nor manifest.safe")


#: how many folders above a raster :func:`find_sar_metadata` looks for a product folder
#: (a SAFE's ``measurement/x.tiff``: 1; a TerraSAR-X ``IMAGEDATA/x.tif``: 1; one more for safety)
_PRODUCT_DEPTH = 2


def find_sar_metadata(raster_path) -> Path | None:
    """The SAR product metadata lying beside a raster, which :func:`read_sar_metadata` reads, or None.

    Looked for, in this order: a generic SAR JSON ``<stem>.json`` beside the raster (the
    simulator's ``sar.tif`` and ``sar.json``); a SICD NITF raster itself, or a SICD XML ``<stem>.xml``
    beside the raster; else the only generic SAR JSON in its folder;
    a Sentinel-1 SAFE folder holding the raster (``<x>.SAFE/measurement/<raster>``) or beside it;
    a TerraSAR-X level-1b folder holding the raster (``<product>/IMAGEDATA/<raster>``) or the
    raster's own folder.  Only names and the first bytes of candidate files are read.
    """
    path = Path(os.fspath(raster_path))
    folder = path.parent
    if not folder.is_dir():
        return None
    own = folder / f"{path.stem}.json"
    if is_generic_json(own):
        return own
    if path.suffix.lower() in NITF_SUFFIXES and is_sicd_nitf(path):  # a SICD NITF carries its own metadata
        return path
    sicd = folder / f"{path.stem}.xml"
    if is_sicd_xml(sicd):
        return sicd
    jsons = [p for p in sorted(folder.glob("*.json")) if is_generic_json(p)]
    if len(jsons) == 1:
        return jsons[0]
    above = [folder] + list(folder.parents)[:_PRODUCT_DEPTH]
    for candidate in above:
        if candidate.suffix.upper() == ".SAFE" and is_sentinel1(candidate):
            return candidate
    for candidate in sorted(folder.glob("*.SAFE")) + sorted(folder.glob("*.safe")):
        if candidate.is_dir() and is_sentinel1(candidate):
            return candidate
    for candidate in above:
        found = find_terrasarx_xml(candidate)
        if found is not None:
            return found
    return None
