"""SICD metadata (NGA's Sensor Independent Complex Data, versions 1.1-1.5): the XML read into arrays and checked.

What is read is what SICD Volume 3's projection needs: the image's size and its scene centre point (SCP: its
pixel, ECF and geodetic position), the grid (type, image plane, row and column unit vectors and sample
spacings, ``TimeCOAPoly``), the aperture reference point's polynomial (``Position/ARPPoly``), the SCP's centre
of aperture (``SCPCOA``) and the image formation's parameters (``PFA`` for the polar format, ``RMA/INCA`` for
range migration).  Every version's namespace is accepted (``urn:SICD:1.1.0`` ... ``urn:SICD:1.5``); elements
are found by their local names.

Conventions (stated here, relied on by the projection): SICD rows are the image's first axis (GDAL lines) and
columns its second (GDAL pixels); SICD indices count pixel centres, so SICD ``(row, col)`` is GDAL's
``(col + 0.5, row + 0.5)`` (``pixel``, ``line``) -- see :func:`gdal_from_sicd`.  Grid coordinates are metres
from the SCP: ``xrow = (row - SCPPixel.Row) * Row.SS``, ``ycol = (col - SCPPixel.Col) * Col.SS``.

Errors are :class:`core.errors.MetadataError` naming the element that is missing or unsupported.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import MetadataError
from ..io.xmlsafe import parse_xml_bytes

__all__ = ["GRID_TYPES", "NITF_SUFFIXES", "Poly1D", "Poly2D", "SicdMetadata", "XyzPoly", "gdal_from_sicd",
           "is_nitf", "is_sicd_nitf", "is_sicd_xml", "read_sicd_file", "read_sicd_xml", "sicd_from_gdal",
           "sicd_xml_of_nitf"]

#: the file name endings of NITF files
NITF_SUFFIXES = (".nitf", ".ntf", ".nsf")

#: the grid types SICD defines (Grid/Type)
GRID_TYPES = ("RGAZIM", "RGZERO", "XRGYCR", "XCTYAT", "PLANE")
#: the SICD versions whose namespaces are read
VERSIONS = ("1.1.0", "1.2.0", "1.2.1", "1.3.0", "1.4.0", "1.5")


@dataclass(frozen=True)
class Poly1D:
    """A polynomial in one variable: ``sum_k c[k] x**k``."""

    coefs: np.ndarray

    def __call__(self, x):
        return np.polynomial.polynomial.polyval(np.asarray(x, np.float64), self.coefs)

    def deriv(self) -> Poly1D:
        return Poly1D(np.polynomial.polynomial.polyder(self.coefs) if self.coefs.size > 1 else np.zeros(1))


@dataclass(frozen=True)
class Poly2D:
    """A polynomial in two variables: ``sum_jk c[j, k] x**j y**k``."""

    coefs: np.ndarray

    def __call__(self, x, y):
        return np.polynomial.polynomial.polyval2d(np.asarray(x, np.float64), np.asarray(y, np.float64), self.coefs)


@dataclass(frozen=True)
class XyzPoly:
    """Three polynomials of time: a position (ECF, m) as a function of t (s)."""

    x: Poly1D
    y: Poly1D
    z: Poly1D

    def __call__(self, t) -> np.ndarray:
        return np.stack([self.x(t), self.y(t), self.z(t)], axis=-1)

    def deriv(self) -> XyzPoly:
        return XyzPoly(self.x.deriv(), self.y.deriv(), self.z.deriv())


@dataclass
class SicdMetadata:
    """The SICD elements the projection needs (see the module's text)."""

    source: str
    version: str
    collector: str
    collect_type: str
    mode: str
    pixel_type: str
    num_rows: int
    num_cols: int
    first_row: int
    first_col: int
    scp_row: float
    scp_col: float
    scp_ecf: np.ndarray
    scp_llh: tuple[float, float, float]
    grid_type: str
    image_plane: str
    row_uvect: np.ndarray
    col_uvect: np.ndarray
    row_ss: float
    col_ss: float
    row_sgn: int
    col_sgn: int
    time_coa: Poly2D
    arp_poly: XyzPoly
    scp_time: float
    arp_pos: np.ndarray
    arp_vel: np.ndarray
    side_of_track: str
    image_form_algo: str
    pfa: dict = field(default_factory=dict)
    inca: dict = field(default_factory=dict)
    #: RGAZCOMP's azimuth spatial frequency scale factor (RgAzComp/AzSF), else None
    az_sf: float | None = None
    #: bistatic collections: ``tx_poly`` (Position/TxAPCPoly), ``rcv_poly`` (the mean of the processed channels'
    #: Position/RcvAPC/RcvAPCPoly), ``grp_poly`` (Position/GRPPoly); empty for monostatic ones
    bistatic: dict = field(default_factory=dict)

    @property
    def is_bistatic(self) -> bool:
        return self.collect_type == "BISTATIC"

    @property
    def look(self) -> int:
        """+1 for a left-looking collection (SCPCOA/SideOfTrack L), -1 for a right-looking one."""
        return 1 if self.side_of_track == "L" else -1

    @property
    def image_size(self) -> tuple[int, int]:
        """(width, height) as GDAL counts them: (columns, rows)."""
        return self.num_cols, self.num_rows


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


class _Doc:
    """Finds elements by local-name paths (``"Grid/Row/SS"``) and turns them into numbers, naming what is
    missing."""

    def __init__(self, root, source: str):
        self.root, self.source = root, source

    def find(self, path: str, base=None):
        node = self.root if base is None else base
        for part in path.split("/"):
            node = next((c for c in node if _local(c.tag) == part), None)
            if node is None:
                return None
        return node

    def need(self, path: str, base=None):
        node = self.find(path, base)
        if node is None:
            raise MetadataError(f"The SICD {self.source} has no {path} element.",
                                "It is required for the projection; check that the file is a complete SICD.")
        return node

    def text(self, path: str, base=None) -> str:
        return (self.need(path, base).text or "").strip()

    def number(self, path: str, base=None) -> float:
        raw = self.text(path, base)
        try:
            value = float(raw)
        except ValueError:
            raise MetadataError(f"The SICD {self.source}: {path} = {raw!r} is not a number.") from None
        if not math.isfinite(value):
            raise MetadataError(f"The SICD {self.source}: {path} = {raw!r} is not finite.")
        return value

    def xyz(self, path: str, base=None) -> np.ndarray:
        node = self.need(path, base)
        return np.array([self.number(k, node) for k in ("X", "Y", "Z")])

    def _coefs(self, path: str, base, dims: int) -> np.ndarray:
        """The ``Coef`` children of a polynomial element (``exponent1`` [, ``exponent2``]) as a dense array."""
        node = self.need(path, base)
        names = ("exponent1", "exponent2")[:dims]
        coefs = {}
        for c in node:
            if _local(c.tag) != "Coef":
                continue
            try:
                coefs[tuple(int(c.get(n)) for n in names)] = float(c.text)
            except (TypeError, ValueError):
                raise MetadataError(f"The SICD {self.source}: a coefficient of {path} is malformed.") from None
        if not coefs:
            raise MetadataError(f"The SICD {self.source}: {path} has no coefficients.")
        out = np.zeros(tuple(max(k[d] for k in coefs) + 1 for d in range(dims)))
        for k, v in coefs.items():
            out[k] = v
        return out

    def poly1(self, path: str, base=None) -> Poly1D:
        return Poly1D(self._coefs(path, base, 1))

    def poly2(self, path: str, base=None) -> Poly2D:
        return Poly2D(self._coefs(path, base, 2))

    def xyz_poly(self, path: str, base=None) -> XyzPoly:
        node = self.need(path, base)
        return XyzPoly(*(self.poly1(k, node) for k in ("X", "Y", "Z")))


def _version(root, text: str, source: str) -> str:
    """The version of the root's namespace (``urn:SICD:1.x``); the parser strips namespaces, so it is read from
    the text's root tag."""
    m = re.search(r"<(?:\w+:)?SICD\b[^>]*xmlns(?::\w+)?=[\"']urn:SICD:([0-9.]+)[\"']", text[:4096])
    if _local(root.tag) != "SICD" or m is None:
        raise MetadataError(f"{source} is not a SICD XML (its root is {_local(root.tag)!r}, not a SICD element in "
                            "the urn:SICD:1.x namespace).")
    return m.group(1)


def is_sicd_xml(path) -> bool:
    """True for an XML file whose root element is a SICD (any version)."""
    p = Path(path)
    if not p.is_file() or p.suffix.lower() != ".xml":
        return False
    try:
        with open(p, "rb") as fh:
            head = fh.read(4096)
    except OSError:
        return False
    return b"urn:SICD:" in head and b"<SICD" in head


def _des_text(des) -> str | None:
    """The content of one ``<des>`` of GDAL's ``xml:DES`` metadata: base64 in a ``value`` attribute of the
    ``DESDATA`` field (GDAL < 3.9) or the XML inline in it (GDAL >= 3.9)."""
    import base64
    import xml.etree.ElementTree as ET

    field_ = next((f for f in des.iter("field") if f.get("name") == "DESDATA"), None)
    if field_ is None:
        return None
    if field_.get("value"):
        try:
            return base64.b64decode(field_.get("value")).decode("utf-8", errors="replace")
        except ValueError:
            return None
    inner = next(iter(field_), None)
    if inner is None:
        return field_.text
    body = next(iter(inner), None) if _local(inner.tag) != "SICD" else inner
    return ET.tostring(body if body is not None else inner, encoding="unicode")


def sicd_xml_of_nitf(path) -> str | None:
    """The SICD XML in a NITF's data extension segments (``XML_DATA_CONTENT``), through GDAL's NITF driver; None
    for a NITF without one.

    Raises:
        MetadataError: GDAL cannot open the file, or the NITF holds several image segments (a SICD too large for
            one, which this reader does not join).
    """
    import xml.etree.ElementTree as ET

    from osgeo import gdal

    from ..rpc._common import _QuietGdal

    with _QuietGdal():
        ds = gdal.OpenEx(str(path), gdal.OF_RASTER, allowed_drivers=["NITF"])
    if ds is None:
        raise MetadataError(f"GDAL's NITF driver cannot open {path}: {gdal.GetLastErrorMsg().strip() or 'not a NITF'}.",
                            "Check that the file is a complete NITF (a SICD product).")
    subs = [name for name, _ in (ds.GetSubDatasets() or []) if name.upper().startswith("NITF_IM:")]
    segments = (ds.GetMetadata("xml:DES") or [])
    ds = None
    for doc in segments:
        try:
            root = ET.fromstring(doc)
        except ET.ParseError:
            continue
        for des in root.iter("des"):
            if (des.get("name") or "").strip() not in ("XML_DATA_CONTENT", "SICD_XML"):
                continue
            text = _des_text(des)
            if text and "urn:SICD:" in text[:4096]:
                if len(subs) > 1:
                    raise MetadataError(
                        f"The SICD NITF {path} holds its image in {len(subs)} image segments; only single-segment "
                        "SICD NITFs are read so far.", "Use a product with one image segment (up to 10 GB), or "
                        "a SICD XML with its image as one raster.")
                return text
    return None


def is_nitf(path) -> bool:
    """True for a file that starts as a NITF (or NSIF) does."""
    try:
        with open(path, "rb") as fh:
            return fh.read(4) in (b"NITF", b"NSIF")
    except OSError:
        return False


def is_sicd_nitf(path) -> bool:
    """True for a NITF file (by its first bytes) that carries a SICD XML."""
    if not is_nitf(path):
        return False
    try:
        return sicd_xml_of_nitf(path) is not None
    except MetadataError:
        return False


def read_sicd_file(path) -> SicdMetadata:
    """The SICD metadata of a SICD XML file or of a SICD NITF (its XML data extension segment)."""
    p = Path(path)
    if not p.is_file():
        raise MetadataError(f"The SICD file {p} does not exist.", "Check the path.")
    if is_nitf(p):
        text = sicd_xml_of_nitf(p)
        if text is None:
            raise MetadataError(f"The NITF {p} carries no SICD XML (no XML_DATA_CONTENT data extension segment in "
                                "the urn:SICD namespace).", "Give a SICD NITF or its SICD XML.")
        return read_sicd_xml(text, source=str(p))
    return read_sicd_xml(p)


def read_sicd_xml(path_or_text, source: str | None = None) -> SicdMetadata:
    """Read a SICD XML (a file's path, or its text) into :class:`SicdMetadata`.

    Raises:
        MetadataError: not a SICD, or a required element missing or malformed; an unknown collection or grid
            type; a bistatic collection without its transmit/receive polynomials; adjustable parameter offsets.
    """
    if isinstance(path_or_text, (str, Path)) and not str(path_or_text).lstrip().startswith("<"):
        p = Path(path_or_text)
        if not p.is_file():
            raise MetadataError(f"The SICD file {p} does not exist.", "Check the path.")
        text, source = p.read_text(encoding="utf-8", errors="replace"), source or str(p)
    else:
        text, source = str(path_or_text), source or "<SICD XML>"
    try:
        root = parse_xml_bytes(text.encode("utf-8"), source)
    except MetadataError:
        raise
    except Exception as err:
        raise MetadataError(f"The SICD {source} is not well-formed XML: {str(err)[:200]}") from None
    version = _version(root, text, source)
    doc = _Doc(root, source)
    collect_type = doc.text("CollectionInfo/CollectType") if doc.find("CollectionInfo/CollectType") is not None \
        else "MONOSTATIC"
    if collect_type not in ("MONOSTATIC", "BISTATIC"):
        raise MetadataError(f"The SICD {source} has the unknown collection type {collect_type!r} "
                            "(CollectionInfo/CollectType).", "SICD defines MONOSTATIC and BISTATIC.")
    if doc.find("Position/ARPPoly") is None:
        raise MetadataError(f"The SICD {source} has no Position/ARPPoly element (the aperture reference point's "
                            "polynomial), which the projection needs.", "The file is incomplete.")
    if doc.find("ErrorStatistics/AdjustableParameterOffsets") is not None:
        raise MetadataError(
            f"The SICD {source} carries adjustable parameter offsets (ErrorStatistics/AdjustableParameterOffsets), "
            "which correct the sensor's position and timing; applying them is not supported yet, and ignoring them "
            "would misplace the image.", "Use the product without the offsets, or one whose geometry is final.")
    bistatic = {}
    if collect_type == "BISTATIC":
        for element in ("Position/TxAPCPoly", "Position/GRPPoly", "ImageFormation/RcvChanProc/ChanIndex"):
            if doc.find(element) is None:
                raise MetadataError(f"The SICD {source} is a bistatic collection (CollectionInfo/CollectType) "
                                    f"without {element}, which its projection needs.", "The file is incomplete.")
        bistatic = {"tx_poly": doc.xyz_poly("Position/TxAPCPoly"), "grp_poly": doc.xyz_poly("Position/GRPPoly"),
                    "rcv_poly": _receive_polynomial(doc)}
    grid_type = doc.text("Grid/Type")
    if grid_type not in GRID_TYPES:
        raise MetadataError(f"The SICD {source} has the unknown grid type {grid_type!r} (Grid/Type).",
                            f"SICD defines {', '.join(GRID_TYPES)}.")
    row_u, col_u = doc.xyz("Grid/Row/UVectECF"), doc.xyz("Grid/Col/UVectECF")
    for name, u in (("Grid/Row/UVectECF", row_u), ("Grid/Col/UVectECF", col_u)):
        if not abs(float(np.linalg.norm(u)) - 1.0) < 1e-6:
            raise MetadataError(f"The SICD {source}: {name} has length {np.linalg.norm(u):.9f}, not 1.")
    algo = doc.text("ImageFormation/ImageFormAlgo") if doc.find("ImageFormation/ImageFormAlgo") is not None \
        else "OTHER"
    meta = SicdMetadata(
        source=source, version=version,
        collector=doc.text("CollectionInfo/CollectorName") if doc.find("CollectionInfo/CollectorName") is not None
        else "",
        collect_type=collect_type,
        mode=doc.text("CollectionInfo/RadarMode/ModeType") if doc.find("CollectionInfo/RadarMode/ModeType")
        is not None else "",
        pixel_type=doc.text("ImageData/PixelType"),
        num_rows=int(doc.number("ImageData/NumRows")), num_cols=int(doc.number("ImageData/NumCols")),
        first_row=int(doc.number("ImageData/FirstRow")), first_col=int(doc.number("ImageData/FirstCol")),
        scp_row=doc.number("ImageData/SCPPixel/Row"), scp_col=doc.number("ImageData/SCPPixel/Col"),
        scp_ecf=doc.xyz("GeoData/SCP/ECF"),
        scp_llh=(doc.number("GeoData/SCP/LLH/Lat"), doc.number("GeoData/SCP/LLH/Lon"),
                 doc.number("GeoData/SCP/LLH/HAE")),
        grid_type=grid_type, image_plane=doc.text("Grid/ImagePlane"), row_uvect=row_u, col_uvect=col_u,
        row_ss=doc.number("Grid/Row/SS"), col_ss=doc.number("Grid/Col/SS"),
        row_sgn=int(doc.number("Grid/Row/Sgn")), col_sgn=int(doc.number("Grid/Col/Sgn")),
        time_coa=doc.poly2("Grid/TimeCOAPoly"), arp_poly=doc.xyz_poly("Position/ARPPoly"),
        scp_time=doc.number("SCPCOA/SCPTime"), arp_pos=doc.xyz("SCPCOA/ARPPos"), arp_vel=doc.xyz("SCPCOA/ARPVel"),
        side_of_track=doc.text("SCPCOA/SideOfTrack"), image_form_algo=algo, bistatic=bistatic)
    if meta.side_of_track not in ("L", "R"):
        raise MetadataError(f"The SICD {source}: SCPCOA/SideOfTrack is {meta.side_of_track!r}, not L or R.")
    if meta.num_rows < 1 or meta.num_cols < 1:
        raise MetadataError(f"The SICD {source} has an empty image ({meta.num_rows} x {meta.num_cols}).")
    if not (meta.row_ss > 0 and meta.col_ss > 0):
        raise MetadataError(f"The SICD {source}: the sample spacings (Grid/Row/SS, Grid/Col/SS) must be positive.")
    if algo == "PFA":
        meta.pfa = {"polar_ang_poly": doc.poly1("PFA/PolarAngPoly"),
                    "spatial_freq_sf_poly": doc.poly1("PFA/SpatialFreqSFPoly"),
                    "fpn": doc.xyz("PFA/FPN"), "ipn": doc.xyz("PFA/IPN"),
                    "polar_ang_ref_time": doc.number("PFA/PolarAngRefTime")}
    inca = doc.find("RMA/INCA")
    if inca is not None:
        meta.inca = {"time_ca_poly": doc.poly1("TimeCAPoly", inca), "r_ca_scp": doc.number("R_CA_SCP", inca),
                     "freq_zero": doc.number("FreqZero", inca), "drate_sf_poly": doc.poly2("DRateSFPoly", inca)}
    if grid_type == "RGZERO" and not meta.inca:
        raise MetadataError(f"The SICD {source} has the grid type RGZERO but no RMA/INCA element, which defines "
                            "its range and azimuth.", "The file is incomplete.")
    if algo == "RGAZCOMP":
        meta.az_sf = doc.number("RgAzComp/AzSF")
    if grid_type == "RGAZIM" and algo not in ("PFA", "RGAZCOMP"):
        raise MetadataError(f"The SICD {source} has the grid type RGAZIM with the image formation {algo!r} "
                            "(ImageFormation/ImageFormAlgo); SICD defines RGAZIM grids for PFA and RGAZCOMP only.")
    if grid_type == "RGAZIM" and algo == "RGAZCOMP" and meta.is_bistatic:
        raise MetadataError(f"The SICD {source}: a bistatic collection (CollectionInfo/CollectType) with a "
                            "RGAZCOMP image formation (ImageFormation/ImageFormAlgo), which SICD does not define.")
    if grid_type == "RGZERO" and meta.is_bistatic:
        raise MetadataError(f"The SICD {source}: a bistatic collection (CollectionInfo/CollectType) with the grid "
                            "type RGZERO (Grid/Type), which SICD Volume 3 defines for monostatic collections only.")
    return meta


def _receive_polynomial(doc: _Doc) -> XyzPoly:
    """The receive APC polynomial of a bistatic SICD: the mean of the polynomials of the channels processed
    (ImageFormation/RcvChanProc/ChanIndex -> RadarCollection/RcvChannels/ChanParameters/RcvAPCIndex ->
    Position/RcvAPC/RcvAPCPoly), as SICD Volume 3's metadata parameter list says for several receive APCs."""
    def indexed(path: str, index: str):
        parent, name = path.rsplit("/", 1)
        node = doc.find(parent)
        return next((c for c in (node if node is not None else ()) if _local(c.tag) == name
                     and (c.get("index") or "").strip() == index), None)

    channels = [(c.text or "").strip() for c in doc.need("ImageFormation/RcvChanProc") if _local(c.tag) == "ChanIndex"]
    polys = []
    for chan in channels:
        params = indexed("RadarCollection/RcvChannels/ChanParameters", chan)
        apc = doc.find("RcvAPCIndex", params) if params is not None else None
        if apc is None:
            continue
        node = indexed("Position/RcvAPC/RcvAPCPoly", (apc.text or "").strip())
        if node is not None:
            polys.append(XyzPoly(*(doc.poly1(k, node) for k in "XYZ")))
    if not polys:
        raise MetadataError(f"The SICD {doc.source} is a bistatic collection without a receive APC polynomial for "
                            "its processed channels (Position/RcvAPC/RcvAPCPoly).", "The file is incomplete.")

    def mean(axis: str) -> Poly1D:
        arrays = [getattr(p, axis).coefs for p in polys]
        out = np.zeros(max(a.size for a in arrays))
        for a in arrays:
            out[:a.size] += a
        return Poly1D(out / len(arrays))

    return XyzPoly(mean("x"), mean("y"), mean("z"))


def gdal_from_sicd(row, col):
    """SICD (row, col) indices (pixel centres, full-image) -> GDAL (col, row) coordinates (corner origin):
    ``(col + 0.5, row + 0.5)``."""
    return np.asarray(col, np.float64) + 0.5, np.asarray(row, np.float64) + 0.5


def sicd_from_gdal(col, row):
    """GDAL (col, row) coordinates -> SICD (row, col) indices: ``(row - 0.5, col - 0.5)``."""
    return np.asarray(row, np.float64) - 0.5, np.asarray(col, np.float64) - 0.5
