"""Parse XML metadata safely.

Vendor metadata never needs a DOCTYPE, so documents that declare one (entity
expansion, external entities) are refused before parsing: nothing is expanded
and nothing is fetched.  Truncated or malformed documents raise
:class:`~..errors.MetadataError` naming the file and the position.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from ..errors import MetadataError

__all__ = ["find_float", "find_text", "parse_xml", "parse_xml_bytes", "strip_namespaces"]

_DOCTYPE = re.compile(rb"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)


def parse_xml_bytes(data: bytes, name: str = "<memory>") -> ET.Element:
    """Parse XML from bytes; returns the root element with namespaces stripped."""
    if _DOCTYPE.search(data[:65536]) or _DOCTYPE.search(data):
        raise MetadataError(
            f"{name} declares a DOCTYPE or entities, which metadata files never need; "
            "it was not parsed (entity expansion and external entities are refused).",
            "Use the product's original metadata file.",
        )
    try:
        root = ET.fromstring(data)
    except ET.ParseError as err:
        line, col = getattr(err, "position", (0, 0))
        raise MetadataError(
            f"{name} is not well-formed XML (line {line}, column {col}): {err}.",
            "The file may be truncated or damaged; use the product's original metadata.",
        ) from err
    strip_namespaces(root)
    return root


def parse_xml(path: str | os.PathLike) -> ET.Element:
    """Parse an XML file safely (see the module's doc)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as err:
        raise MetadataError(f"Cannot read {path}: {err.strerror}.") from err
    return parse_xml_bytes(data, str(path))


def strip_namespaces(root: ET.Element) -> ET.Element:
    """Remove ``{namespace}`` prefixes from tags and attributes, in place."""
    for element in root.iter():
        if isinstance(element.tag, str) and element.tag.startswith("{"):
            element.tag = element.tag.split("}", 1)[1]
        for key in list(element.attrib):
            if key.startswith("{"):
                element.attrib[key.split("}", 1)[1]] = element.attrib.pop(key)
    return root


def find_text(element: ET.Element, path: str, source: str, required: bool = True) -> str | None:
    """The text at ``path`` below ``element``; a clear error names it when missing."""
    node = element.find(path)
    if node is None or node.text is None or not node.text.strip():
        if required:
            raise MetadataError(f"{source}: the element {path} is missing or empty.",
                                "The metadata file is incomplete; use the product's original metadata.")
        return None
    return node.text.strip()


def find_float(element: ET.Element, path: str, source: str) -> float:
    """The number at ``path`` below ``element``; a clear error when it is missing or not a number."""
    text = find_text(element, path, source)
    try:
        return float(text)
    except ValueError as err:
        raise MetadataError(f"{source}: the element {path} is not a number ({text!r}).") from err
