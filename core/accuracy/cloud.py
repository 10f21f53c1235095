"""Read, reproject and write the point clouds of the accuracy assessment.

Formats (chosen by the file's extension):

- LAS / LAZ (laspy; LAZ through lazrs): the CRS from the header (WKT or GeoTIFF keys); intensity,
  classification and the other standard per-point values become :attr:`Cloud.attributes`.
- PLY (ASCII, binary little and big endian; a small parser of our own): the ``vertex`` element's ``x y z``
  (any scalar type), its other scalar properties as attributes.  PLY has no CRS; a header line
  ``comment crs <EPSG:nnnn or WKT>`` (which :func:`write_cloud` writes) is read as one.
- CSV / XYZ / TXT: x, y, z columns separated by commas, semicolons or white space, an optional header row
  naming them (``x,y,z``, ``X,Y,Z``, ``e,n,h``, ``easting,northing,height`` ...; without a header the first
  three columns); ``#`` starts a comment.  Text has no CRS: give it.
- GeoPackage and the other vector formats OGR reads: a point layer with Z; the CRS from the layer.

A cloud whose file declares no CRS needs ``crs``; a ``crs`` given for a file that declares another overrides
it (that is what an override is for); :func:`read_cloud_with_notes` returns a note saying so, for the log.

Heights are left as the file holds them, in the vertical datum its CRS declares (a compound CRS such as
EPSG:32632+5773 for EGM96 heights, a 3-D CRS for ellipsoidal heights; :mod:`core.vertical`), else in WGS84
ellipsoidal heights (what the plugin's point clouds hold), or in the datum stated (``vertical_datum``);
:attr:`Cloud.vertical_datum` says which, and :func:`in_datum` converts them through PROJ's geoid grids.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pyproj
from pyproj.exceptions import CRSError

from ..errors import DependencyError, InputError, OutputError
from ..io.gpkg import write_gpkg_points
from ..io.las import _laspy, write_las
from ..io.outputs import atomic_output
from ..transform import transform_arrays
from ..vertical import (
    DATUM_NAMES,
    VERTICAL_DATUMS,
    check_datum,
    convert_heights,
    crs_with_datum,
    declared_datum,
    horizontal_crs,
)
from .types import Cloud

__all__ = ["CLOUD_EXTENSIONS", "VERTICAL_DATUM_CHOICES", "in_datum", "is_projected_metres", "read_cloud",
           "read_cloud_with_notes", "reproject", "write_cloud"]

LAS_EXTENSIONS = (".las", ".laz")
PLY_EXTENSIONS = (".ply",)
TEXT_EXTENSIONS = (".csv", ".xyz", ".txt")
#: extensions read_cloud knows without asking OGR (other OGR vector formats work too)
CLOUD_EXTENSIONS = LAS_EXTENSIONS + PLY_EXTENSIONS + TEXT_EXTENSIONS + (".gpkg", ".shp", ".geojson")

_LAS_ATTRIBUTES = ("intensity", "classification", "return_number", "number_of_returns", "gps_time",
                   "point_source_id", "user_data", "scan_angle", "red", "green", "blue")
_X_NAMES = ("x", "e", "east", "easting", "lon", "longitude")
_Y_NAMES = ("y", "n", "north", "northing", "lat", "latitude")
_Z_NAMES = ("z", "h", "height", "elevation", "elev", "alt", "altitude")


# -- CRS helpers ------------------------------------------------------------------------------------------
def _parse_crs(value, what: str) -> pyproj.CRS:
    try:
        return pyproj.CRS.from_user_input(value)
    except (CRSError, TypeError, ValueError) as err:
        raise InputError(f"The CRS {value!r} of {what} is not understood: {err}.",
                         "Give it as EPSG:nnnn, a WKT string or a PROJ string.") from err


def _crs_label(crs: pyproj.CRS) -> str:
    auth = crs.to_authority(min_confidence=90)
    return f"{auth[0]}:{auth[1]}" if auth else crs.name


def _horizontal(crs: pyproj.CRS) -> pyproj.CRS:
    return horizontal_crs(crs)


def is_projected_metres(crs: pyproj.CRS) -> bool:
    """True for a projected CRS whose horizontal axes are in metres (distances can be measured in it)."""
    h = _horizontal(pyproj.CRS.from_user_input(crs))
    if not h.is_projected:
        return False
    units = {(a.unit_name or "").lower() for a in h.axis_info[:2]}
    return units <= {"metre", "meter", "m"}


def _same_crs(a: pyproj.CRS, b: pyproj.CRS) -> bool:
    try:
        return a == b or a.equals(b, ignore_axis_order=True)
    except TypeError:  # old pyproj without ignore_axis_order
        return a == b


# -- reading ----------------------------------------------------------------------------------------------
def read_cloud(path: str | os.PathLike, crs=None, layer: str | None = None, vertical_datum: str = "auto",
               crs_default=None) -> Cloud:
    """Read a point cloud (LAS/LAZ, PLY, CSV/XYZ text, GeoPackage/OGR point layer with Z).

    Args:
        path: the file.
        crs: its CRS (anything pyproj takes: "EPSG:32632", WKT); needed where the file declares none
            (text, most PLY); where the file declares one, ``crs`` overrides it (noted in ``cloud.source``).
        layer: the layer of a multi-layer vector file (default: the first).
        vertical_datum: the datum of the heights (:data:`VERTICAL_DATUM_CHOICES`): ``"auto"`` (default) takes
            the one the CRS declares (compound or 3-D), else WGS84 ellipsoidal heights; ``"ellipsoid"``,
            ``"egm96"``, ``"egm2008"`` state it (overriding what the file declares; the cloud's CRS then says
            the datum given).
        crs_default: the CRS of a file that declares none (unlike ``crs``, it never overrides the file's).

    Raises:
        InputError: unreadable file, no x/y/z, no CRS known, a vertical datum the plugin does not convert.
        DependencyError: LAZ without the lazrs/laszip backend, LAS without laspy.
    """
    return read_cloud_with_notes(path, crs, layer, vertical_datum, crs_default)[0]


#: the values of ``vertical_datum`` in :func:`read_cloud`
VERTICAL_DATUM_CHOICES = ("auto",) + tuple(VERTICAL_DATUMS)


def read_cloud_with_notes(path: str | os.PathLike, crs=None, layer: str | None = None,
                          vertical_datum: str = "auto", crs_default=None) -> tuple[Cloud, list[str]]:
    """:func:`read_cloud`, also returning notes for the log (a CRS override, the vertical datum taken)."""
    p = Path(path)
    datum = check_datum(vertical_datum, f"the point cloud {p.name}", auto=True)
    if not p.exists():
        raise InputError(f"The point cloud {p} does not exist.", "Check the path.")
    ext = p.suffix.lower()
    notes: list[str] = []
    if ext in LAS_EXTENSIONS:
        x, y, z, attrs, file_crs = _read_las(p)
    elif ext in PLY_EXTENSIONS:
        x, y, z, attrs, file_crs = _read_ply(p)
    elif ext in TEXT_EXTENSIONS:
        x, y, z, attrs, file_crs = _read_text(p)
    else:
        x, y, z, attrs, file_crs = _read_ogr(p, layer)
    user_crs = _parse_crs(crs, str(p)) if crs not in (None, "") else None
    if user_crs is None and file_crs is None and crs_default not in (None, ""):
        user_crs = _parse_crs(crs_default, str(p))
    if user_crs is None and file_crs is None:
        raise InputError(f"The point cloud {p.name} does not say which CRS its coordinates are in.",
                         "State its CRS (the CRS parameter, e.g. EPSG:32632).")
    if user_crs is not None and file_crs is not None and not _same_crs(user_crs, file_crs):
        notes.append(f"{p.name} declares the CRS {_crs_label(file_crs)}; the CRS given, {_crs_label(user_crs)}, "
                     "overrides it.")
    use = user_crs if user_crs is not None else file_crs
    datum, use, note = _resolve_datum(p.name, use, datum)
    notes.append(note)
    cloud = Cloud(x, y, z, use, attrs, str(p), datum)
    return cloud, notes


def _resolve_datum(name: str, crs: pyproj.CRS, datum: str) -> tuple[str, pyproj.CRS, str]:
    """(datum, CRS, note): the vertical datum of a cloud's heights from what its CRS declares and what was
    asked; the CRS says the datum taken where it declared another."""
    try:
        declared, unsupported = declared_datum(crs, f"the point cloud {name}"), None
    except InputError as err:
        declared, unsupported = None, err
    if datum == "auto":
        if unsupported is not None:
            raise unsupported
        if declared is None:
            return "ellipsoid", crs, (f"{name} declares no vertical datum (a 2-D CRS or none); its heights are taken "
                                      f"as {DATUM_NAMES['ellipsoid']} (what the plugin's clouds hold; state the "
                                      "vertical datum if they are geoid heights).")
        return declared, crs, f"{name} declares {DATUM_NAMES[declared]} ({_crs_label(crs)}); they are taken as such."
    if unsupported is not None or (declared is not None and declared != datum):
        what = DATUM_NAMES[declared] if declared else f"another vertical datum ({_crs_label(crs)})"
        return datum, crs_with_datum(crs, datum), (f"{name} declares {what}; the vertical datum given, "
                                                   f"{DATUM_NAMES[datum]}, is used instead.")
    return datum, crs, f"The heights of {name} are taken as {DATUM_NAMES[datum]}, as given."


def _read_las(p: Path):
    try:
        import laspy
    except ImportError as err:  # pragma: no cover - laspy is a requirement of the accuracy tools
        raise DependencyError("Reading LAS/LAZ files needs the Python package laspy.",
                              'Install it with pip install "laspy[lazrs]".') from err
    try:
        las = _read_las_bounded(laspy, p)
    except laspy.errors.LaspyException as err:
        msg = str(err)
        if "laz" in msg.lower() and "backend" in msg.lower():
            raise DependencyError(f"Reading the LAZ file {p.name} needs a LAZ backend: {msg}.",
                                  'Install it with pip install "laspy[lazrs]".') from err
        raise InputError(f"laspy cannot read {p.name}: {msg}.", "Give a valid LAS 1.0-1.4 or LAZ file.") from err
    except (OSError, ValueError) as err:
        raise InputError(f"laspy cannot read {p.name}: {err}.", "Give a valid LAS 1.0-1.4 or LAZ file.") from err
    file_crs = None
    try:
        file_crs = las.header.parse_crs()
    except Exception:  # a broken CRS record is the same as none: the user states the CRS
        file_crs = None
    names = set(las.point_format.dimension_names)
    attrs = {name: np.asarray(las[name]) for name in _LAS_ATTRIBUTES if name in names}
    for name in las.point_format.extra_dimension_names:
        attrs[name] = np.asarray(las[name])
    return np.asarray(las.x), np.asarray(las.y), np.asarray(las.z), attrs, file_crs


_LAS_CHUNK = 1_000_000  # points per chunk when a LAZ file is read


def _read_las_bounded(laspy, p: Path):
    """laspy's LasData of the file, with the header's point count checked against the file first: an
    uncompressed file must hold count x record length bytes after its point offset; a LAZ file is read chunk
    by chunk (memory grows with the points really there, not with what the header claims) and must hold as
    many points as its header says."""
    size = p.stat().st_size
    with laspy.open(str(p)) as reader:
        header = reader.header
        count = int(header.point_count)
        if not header.are_points_compressed:
            need = int(header.offset_to_point_data) + count * int(header.point_format.size)
            if need > size:
                raise InputError(f"The LAS header of {p.name} announces {count} points, which need {need} bytes; "
                                 f"the file has {size}.", "The file is truncated or its header is wrong; export "
                                 "it again.")
            return reader.read()
        chunks, got = [], 0
        try:
            for chunk in reader.chunk_iterator(_LAS_CHUNK):
                got += len(chunk)
                if got > count:
                    break
                chunks.append(chunk)
        except Exception as err:  # lazrs: "failed to fill whole buffer" where the points run out
            raise InputError(f"The LAZ header of {p.name} announces {count} points; decompressing stopped "
                             f"after at most {got} ({err}).", "The file is truncated or its header is wrong; "
                             "export it again.") from err
    if got != count:
        raise InputError(f"The LAZ header of {p.name} announces {count} points; the file holds "
                         f"{'more' if got > count else got}.", "The file is truncated or its header is wrong; "
                         "export it again.")
    las = laspy.LasData(header=header)
    if chunks:
        las.points = laspy.ScaleAwarePointRecord(np.concatenate([c.array for c in chunks]), header.point_format,
                                                 header.scales, header.offsets)
    return las


_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
    "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def _read_ply(p: Path):
    with open(p, "rb") as fh:
        if fh.readline().strip() != b"ply":
            raise InputError(f"{p.name} is not a PLY file (it does not start with 'ply').")
        fmt = None
        elements: list[dict] = []
        comments: list[str] = []
        while True:
            raw = fh.readline()
            if not raw:
                raise InputError(f"The PLY header of {p.name} has no end_header line.")
            line = raw.decode("ascii", "replace").strip()
            if not line:
                continue
            words = line.split()
            if words[0] == "end_header":
                break
            if words[0] == "format":
                fmt = words[1] if len(words) > 1 else ""
            elif words[0] in ("comment", "obj_info"):
                comments.append(line.split(None, 1)[1] if len(words) > 1 else "")
            elif words[0] == "element" and len(words) == 3:
                try:
                    count = int(words[2])
                except ValueError:
                    count = -1
                if count < 0:
                    raise InputError(f"The PLY header of {p.name} gives the element {words[1]!r} the count "
                                     f"{words[2]!r}.", "Give a PLY file whose element counts are whole numbers.")
                elements.append({"name": words[1], "count": count, "props": [], "list": False})
            elif words[0] == "property" and elements:
                if words[1] == "list":
                    elements[-1]["list"] = True
                    elements[-1]["props"].append((words[-1], None))
                else:
                    if words[1] not in _PLY_TYPES:
                        raise InputError(f"The PLY file {p.name} has a property of unknown type {words[1]!r}.")
                    elements[-1]["props"].append((words[2], _PLY_TYPES[words[1]]))
        data_start = fh.tell()
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise InputError(f"The PLY file {p.name} has the unknown format {fmt!r}.",
                         "Give an ASCII or binary (little or big endian) PLY file.")
    file_crs = None
    for c in comments:
        m = re.match(r"crs\s+(.+)$", c, re.IGNORECASE)
        if m:
            file_crs = _parse_crs(m.group(1).strip(), p.name)
    vertex_index = next((i for i, e in enumerate(elements) if e["name"] == "vertex"), None)
    if vertex_index is None:
        raise InputError(f"The PLY file {p.name} has no vertex element.", "Give a PLY point cloud.")
    vertex = elements[vertex_index]
    names = [n for n, _ in vertex["props"]]
    if not {"x", "y", "z"} <= set(names):
        raise InputError(f"The vertices of the PLY file {p.name} have no x, y, z properties (they have "
                         f"{', '.join(names) or 'none'}).")
    before = elements[:vertex_index]
    n = vertex["count"]
    if fmt == "ascii":
        skip = sum(e["count"] for e in before)
        if vertex["list"]:
            raise InputError(f"The PLY vertices of {p.name} carry list properties, which are not supported.")
        # a vertex line holds at least one character and one separator per property: a header that claims
        # more lines than the rest of the file can hold is refused before anything is allocated for them
        room = p.stat().st_size - data_start
        most = room // (2 * len(names))
        if n + skip > most:
            raise InputError(f"The PLY header of {p.name} announces {n + skip} lines of data, but the "
                             f"{room} bytes after it hold at most {most}.", "The file is truncated or its "
                             "header is wrong; export it again.")
        with open(p, "rb") as fh:
            fh.seek(data_start)
            try:
                table = np.loadtxt(fh, dtype=np.float64, skiprows=skip, max_rows=n, ndmin=2,
                                   usecols=range(len(names)))
            except ValueError as err:
                raise InputError(f"The ASCII vertex data of the PLY file {p.name} are unreadable: {err}.") from err
        if table.shape[0] != n:
            raise InputError(f"The PLY file {p.name} announces {n} vertices but holds {table.shape[0]}.")
        cols = {name: table[:, i] for i, name in enumerate(names)}
    else:
        if vertex["list"] or any(e["list"] for e in before):
            raise InputError(f"The binary PLY file {p.name} has list properties before or in its vertices, "
                             "which are not supported.", "Export the points alone (x, y, z and scalars).")
        order = "<" if fmt == "binary_little_endian" else ">"
        offset = data_start
        for e in before:
            offset += e["count"] * np.dtype([(nm, order + t) for nm, t in e["props"]]).itemsize
        dtype = np.dtype([(nm, order + t) for nm, t in vertex["props"]])
        need = offset + n * dtype.itemsize
        if p.stat().st_size < need:
            raise InputError(f"The PLY file {p.name} is truncated: {n} vertices need {need} bytes, it has "
                             f"{p.stat().st_size}.")
        rec = np.fromfile(p, dtype=dtype, count=n, offset=offset)
        cols = {name: rec[name].astype(rec[name].dtype.newbyteorder("=")) for name in names}
    attrs = {k: v for k, v in cols.items() if k not in ("x", "y", "z")}
    return cols["x"], cols["y"], cols["z"], attrs, file_crs


def _is_number(token: str) -> bool:
    try:
        float(token)
        return True
    except ValueError:
        return False


def _read_text(p: Path):
    first = None
    header_rows = 0
    with open(p, encoding="utf-8-sig", errors="replace") as fh:
        for line in fh:
            header_rows += 1
            s = line.strip()
            if s and not s.startswith("#"):
                first = s
                break
    if first is None:
        raise InputError(f"The text point cloud {p.name} is empty.")
    delimiter = "," if "," in first else ";" if ";" in first else None
    tokens = [t.strip().strip('"').strip("'") for t in (first.split(delimiter) if delimiter else first.split())]
    has_header = not all(_is_number(t) for t in tokens if t)
    if has_header:
        lower = [t.lower() for t in tokens]

        def find(names, what):
            for name in names:
                if name in lower:
                    return lower.index(name)
            raise InputError(f"The header of {p.name} ({', '.join(tokens)}) names no {what} column.",
                             "Name the columns x, y, z (or X, Y, Z, or e, n, h).")

        usecols = [find(_X_NAMES, "x"), find(_Y_NAMES, "y"), find(_Z_NAMES, "z")]
        skip = header_rows
    else:
        if len(tokens) < 3:
            raise InputError(f"The text point cloud {p.name} has {len(tokens)} column(s); x, y, z need three.")
        usecols = [0, 1, 2]
        skip = header_rows - 1
    try:
        table = np.loadtxt(p, dtype=np.float64, delimiter=delimiter, skiprows=skip, usecols=usecols, ndmin=2,
                           comments="#", encoding="utf-8-sig")
    except ValueError as err:
        raise InputError(f"The text point cloud {p.name} is unreadable: {err}.",
                         "Give numbers in x, y, z columns separated by commas, semicolons or spaces.") from err
    return table[:, 0], table[:, 1], table[:, 2], {}, None


def _read_ogr(p: Path, layer_name: str | None):
    from osgeo import gdal, ogr

    gdal.PushErrorHandler("CPLQuietErrorHandler")
    try:
        ds = ogr.Open(str(p))
    except RuntimeError:
        ds = None
    finally:
        gdal.PopErrorHandler()
    if ds is None:
        raise InputError(f"{p.name} is not a point cloud the plugin reads (LAS/LAZ, PLY, CSV/XYZ) nor a vector "
                         "file OGR opens.", "Give a LAS, LAZ, PLY, CSV or GeoPackage point file.")
    lyr = ds.GetLayerByName(layer_name) if layer_name else ds.GetLayer(0)
    if lyr is None:
        names = [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]
        raise InputError(f"{p.name} has no layer {layer_name!r}" if layer_name else f"{p.name} has no layer",
                         f"Its layers: {', '.join(names) or 'none'}.")
    gtype = lyr.GetGeomType()
    flat = ogr.GT_Flatten(gtype)
    if flat not in (ogr.wkbPoint, ogr.wkbMultiPoint) or not ogr.GT_HasZ(gtype):
        raise InputError(f"The layer {lyr.GetName()} of {p.name} is not a point layer with Z "
                         f"({ogr.GeometryTypeToName(gtype)}).", "Give a PointZ layer (3-D points).")
    srs = lyr.GetSpatialRef()
    file_crs = None
    if srs is not None:
        file_crs = pyproj.CRS.from_wkt(srs.ExportToWkt(["FORMAT=WKT2_2018"]))
    defn = lyr.GetLayerDefn()
    numeric = {}
    for i in range(defn.GetFieldCount()):
        fd = defn.GetFieldDefn(i)
        if fd.GetType() in (ogr.OFTInteger, ogr.OFTInteger64, ogr.OFTReal):
            numeric[fd.GetName()] = fd.GetType()
    xs, ys, zs = [], [], []
    fields: dict[str, list] = {name: [] for name in numeric}
    lyr.ResetReading()
    for feat in lyr:
        g = feat.GetGeometryRef()
        if g is None:
            continue
        parts = [g.GetGeometryRef(i) for i in range(g.GetGeometryCount())] if g.GetGeometryCount() else [g]
        for part in parts:
            xs.append(part.GetX())
            ys.append(part.GetY())
            zs.append(part.GetZ())
            for name in numeric:
                v = feat.GetField(name)
                fields[name].append(np.nan if v is None else v)
    attrs = {}
    for name, values in fields.items():
        arr = np.asarray(values, np.float64)
        if numeric[name] != ogr.OFTReal and np.isfinite(arr).all():
            arr = arr.astype(np.int64)
        attrs[name] = arr
    return np.asarray(xs, np.float64), np.asarray(ys, np.float64), np.asarray(zs, np.float64), attrs, file_crs


# -- reprojection -----------------------------------------------------------------------------------------
def reproject(cloud: Cloud, crs) -> Cloud:
    """The cloud in another CRS (pyproj, ``always_xy``; horizontal only: z is unchanged).

    Raises:
        InputError: ``crs`` is not a projected CRS in metres (distances are measured in it), or the
            transformation fails for every point.
    """
    target = _parse_crs(crs, "the target")
    if not is_projected_metres(target):
        raise InputError(f"The accuracy assessment needs a projected CRS in metres; {_crs_label(target)} is "
                         f"{'geographic (degrees)' if _horizontal(target).is_geographic else 'not in metres'}.",
                         "Give the reference cloud in a projected CRS such as UTM (e.g. EPSG:32632).")
    try:
        keeps_datum = declared_datum(target) in (None, cloud.vertical_datum)
    except InputError:
        keeps_datum = False
    if not keeps_datum:  # the heights stay in the cloud's datum: the CRS must say so
        target = crs_with_datum(target, cloud.vertical_datum)
    if _same_crs(_horizontal(cloud.crs), _horizontal(target)):
        return Cloud(cloud.x, cloud.y, cloud.z, target, dict(cloud.attributes), cloud.source, cloud.vertical_datum)
    tr = pyproj.Transformer.from_crs(_horizontal(cloud.crs), _horizontal(target), always_xy=True)
    x, y = transform_arrays(tr, cloud.x, cloud.y)
    bad = ~(np.isfinite(x) & np.isfinite(y))
    x[bad] = np.nan
    y[bad] = np.nan
    if len(cloud) and bad.all() and np.isfinite(cloud.x).any():
        raise InputError(f"No point of {cloud.source or 'the cloud'} can be transformed from "
                         f"{_crs_label(cloud.crs)} to {_crs_label(target)}.", "Check the CRS of the cloud.")
    return Cloud(x, y, cloud.z, target, dict(cloud.attributes), cloud.source, cloud.vertical_datum)


def in_datum(cloud: Cloud, datum: str) -> Cloud:
    """The cloud with its heights in another vertical datum (PROJ's geoid grids, point by point at each
    point's lon/lat: ``h = H + N``); its CRS then says the new datum (:func:`core.vertical.crs_with_datum`).
    The same datum: the cloud itself.

    Raises:
        DependencyError: the geoid grid PROJ needs is not installed (named, with where to get it).
    """
    datum = check_datum(datum, "the target heights")
    if datum == cloud.vertical_datum:
        return cloud
    z = cloud.z
    if len(cloud):
        to_ll = pyproj.Transformer.from_crs(_horizontal(cloud.crs), "EPSG:4326", always_xy=True)
        lon, lat = transform_arrays(to_ll, cloud.x, cloud.y)
        z = convert_heights(lon, lat, cloud.z, cloud.vertical_datum, datum)
    return Cloud(cloud.x, cloud.y, z, crs_with_datum(cloud.crs, datum), dict(cloud.attributes), cloud.source, datum)


# -- writing ----------------------------------------------------------------------------------------------
def write_cloud(path: str | os.PathLike, cloud: Cloud, template: str | os.PathLike | None = None) -> Path:
    """Write a cloud atomically; the format from the extension.

    - ``.las`` / ``.laz``: LAS 1.4, point format 6 (7 with red/green/blue attributes), the CRS as WKT;
      standard attributes (intensity, classification, ...) are written to their dimensions, other numeric
      attributes as float64 extra bytes.  ``template``: a LAS/LAZ whose coordinate scales are kept (the
      cloud's attributes already carry its intensity etc. when it was read with :func:`read_cloud`);
      default 1 mm.
    - ``.ply``: binary little endian, double x y z and the numeric attributes, ``comment crs``.
    - ``.csv`` / ``.xyz`` / ``.txt``: a header ``x,y,z[,attributes]``, values exact (17 significant digits).
    - ``.gpkg``: a PointZ layer with the CRS and the attributes as fields.
    """
    p = Path(path)
    ext = p.suffix.lower()
    writers = {".las": _write_las, ".laz": _write_las, ".ply": _write_ply, ".csv": _write_text,
               ".xyz": _write_text, ".txt": _write_text, ".gpkg": _write_gpkg}
    if ext not in writers:
        raise OutputError(f"Cannot write a point cloud as {p.name}: unknown extension {ext or '(none)'}.",
                          "Use .las, .laz, .ply, .csv, .xyz or .gpkg.")
    if ext in LAS_EXTENSIONS:
        _write_las(p, cloud, template)  # atomic itself
        return p
    if ext == ".gpkg":
        _write_gpkg(p, cloud)  # atomic itself
        return p
    with atomic_output(p) as tmp:
        writers[ext](tmp, cloud)
    return p


def _numeric_attributes(cloud: Cloud) -> dict[str, np.ndarray]:
    out = {}
    for name, values in cloud.attributes.items():
        arr = np.asarray(values)
        if arr.shape == (len(cloud),) and (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool):
            out[name] = arr
    return out


def _write_las(path: Path, cloud: Cloud, template) -> None:
    """LAS/LAZ through the plugin's one writer (:func:`core.io.las.write_las`): standard attributes to their
    dimensions (format 7 with red/green/blue), the other numeric ones as float64 extra bytes."""
    laspy = _laspy()
    attrs = _numeric_attributes(cloud)
    rgb = all(c in attrs for c in ("red", "green", "blue"))
    standard = set(laspy.PointFormat(7 if rgb else 6).dimension_names) - {"X", "Y", "Z", "x", "y", "z"}
    write_las(path, cloud.x, cloud.y, cloud.z, cloud.crs,
              dimensions={k: v for k, v in attrs.items() if k in standard},
              extra={k: v for k, v in attrs.items() if k not in standard}, extra_dtype=np.float64,
              template=template)


def _ply_crs_comment(crs: pyproj.CRS) -> str:
    auth = crs.to_authority(min_confidence=100)
    return f"{auth[0]}:{auth[1]}" if auth else crs.to_wkt()  # single-line WKT


def _write_ply(tmp: Path, cloud: Cloud) -> None:
    attrs = _numeric_attributes(cloud)
    names = ["x", "y", "z"] + [n for n in attrs if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n)]
    dtype = np.dtype([(n, "<f8") for n in names])
    rec = np.empty(len(cloud), dtype)
    rec["x"], rec["y"], rec["z"] = cloud.x, cloud.y, cloud.z
    for n in names[3:]:
        rec[n] = attrs[n]
    header = ["ply", "format binary_little_endian 1.0", f"comment crs {_ply_crs_comment(cloud.crs)}",
              f"element vertex {len(cloud)}"] + [f"property double {n}" for n in names] + ["end_header"]
    with open(tmp, "wb") as fh:
        fh.write(("\n".join(header) + "\n").encode("ascii"))
        rec.tofile(fh)


def _write_text(tmp: Path, cloud: Cloud) -> None:
    attrs = _numeric_attributes(cloud)
    names = ["x", "y", "z"] + [n for n in attrs if "," not in n]
    table = np.column_stack([cloud.x, cloud.y, cloud.z] + [attrs[n].astype(np.float64) for n in names[3:]])
    np.savetxt(tmp, table, fmt="%.17g", delimiter=",", header=",".join(names), comments="")


def _write_gpkg(path: Path, cloud: Cloud) -> None:
    """A PointZ layer "points" through the plugin's one GeoPackage writer (:func:`core.io.gpkg.write_gpkg_points`:
    no Python code per point), the numeric attributes as fields."""
    write_gpkg_points(path, cloud.x, cloud.y, cloud.z, cloud.crs, _numeric_attributes(cloud), "points")
