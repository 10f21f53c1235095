"""GeoPackage point layers written fast: OGR makes the file, SQLite takes the rows and the R-tree in bulk.

:func:`write_gpkg_points` is the plugin's one GeoPackage point writer (``sgmpointcloud``'s points through
:func:`core.pointcloud.export.write_points_gpkg`, the accuracy tools' clouds through
:func:`core.accuracy.cloud.write_cloud`).  It works alike on GDAL 3.6 and 3.10+ (GDAL's ``WriteArrow`` exists
only from 3.8): the GeoPackage's tables, the layer, its SRS, fields, R-tree and triggers are OGR's own; only the
rows (GeoPackage binary geometry blobs built with numpy) and the R-tree's nodes (packed with numpy) go in
through Python's sqlite3, in one transaction.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import InputError, OutputError
from .outputs import atomic_output

__all__ = ["write_gpkg_points"]


def _ogr_type(dtype: np.dtype):
    from osgeo import ogr

    if dtype.kind == "b":
        return ogr.OFTInteger, ogr.OFSTBoolean
    if dtype.kind in "iu":
        return (ogr.OFTInteger if dtype.itemsize < 4 or (dtype.kind == "i" and dtype.itemsize == 4)
                else ogr.OFTInteger64), None
    if dtype.kind == "f":
        return ogr.OFTReal, (ogr.OFSTFloat32 if dtype.itemsize == 4 else None)
    raise InputError(f"Attributes of type {dtype} cannot go into a GeoPackage.", "Give numeric attributes.")


def write_gpkg_points(path: str | os.PathLike, x, y, z, crs, columns: Mapping[str, np.ndarray] | None = None,
                      layer: str = "points") -> Path:
    """Write points as a GeoPackage PointZ layer with its R-tree index, atomically.

    OGR makes the GeoPackage: its tables, the layer, its fields, the R-tree and its triggers.  The rows then go
    in through SQLite in one transaction, with no Python code per feature: each geometry a GeoPackage binary
    blob (``GP``, version 0, little endian, no envelope, the SRS id, then ISO WKB Point Z) built for all points
    at once with numpy, the R-tree bulk-loaded alike (:func:`_fill_rtree`) while OGR's triggers (which call
    OGR's SQL functions) are set aside; they are put back afterwards as OGR wrote them, so that later edits keep
    the index and the feature count.

    Args:
        x, y, z: coordinates in ``crs`` (float64 as given).
        crs: a pyproj CRS or anything pyproj takes (compound for geoid heights).
        columns: numeric per-point fields, name -> array (bool, integers, floats; NaN and inf written as NULL).
        layer: the layer's name.
    """
    import pyproj
    from osgeo import ogr, osr

    if not isinstance(layer, str) or not layer:
        raise InputError("The GeoPackage layer needs a name.")
    x, y, z = (np.asarray(v, np.float64).ravel() for v in (x, y, z))
    n = x.size
    columns = {str(k): np.asarray(v).ravel() for k, v in (columns or {}).items()}
    bad = [k for k, v in columns.items() if v.size != n] + (["y or z"] if y.size != n or z.size != n else [])
    if bad:
        raise InputError(f"The fields {', '.join(bad)} do not have the {n} points of x.")
    crs = crs if isinstance(crs, pyproj.CRS) else pyproj.CRS.from_user_input(crs)
    srs = osr.SpatialReference()
    srs.ImportFromWkt(crs.to_wkt())
    srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    with atomic_output(path) as tmp:
        ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(tmp))
        if ds is None:
            raise OutputError(f"GDAL could not create the GeoPackage {path}.")
        lyr = ds.CreateLayer(layer, srs, ogr.wkbPoint25D, ["SPATIAL_INDEX=YES", "GEOMETRY_NAME=geom", "FID=fid"])
        if lyr is None:
            raise OutputError(f"GDAL could not create the layer {layer!r} in {path}.")
        kinds = []
        for name, values in columns.items():
            ftype, subtype = _ogr_type(values.dtype)
            fdefn = ogr.FieldDefn(name, ftype)
            if subtype is not None:
                fdefn.SetSubType(subtype)
            if lyr.CreateField(fdefn) != 0:
                raise OutputError(f"GDAL could not create the field {name!r} in {path}.")
            kinds.append(ftype == ogr.OFTReal)
        ds = lyr = None  # closes the file: the tables, the R-tree and its triggers exist, with no row
        _insert_points_sqlite(tmp, layer, x, y, z, columns, kinds)
        ds = ogr.Open(str(tmp))
        count = -1 if ds is None or ds.GetLayerByName(layer) is None else ds.GetLayerByName(layer).GetFeatureCount()
        ds = None
        if count != n:
            raise OutputError(f"The GeoPackage {path} holds {count} points instead of {n}.")
    return Path(path)


def _gpkg_point_blobs(x, y, z, srs_id: int) -> list:
    """GeoPackage binary Point Z geometries, one ``bytes`` per point, built with numpy for all points at once:
    "GP", version 0, flags 0x01 (little endian, no envelope), the SRS id (int32), then the WKB (little endian,
    type 1001 = ISO Point Z, x, y, z as float64)."""
    rec = np.empty(len(x), np.dtype([("magic", "S2"), ("version", "u1"), ("flags", "u1"), ("srs", "<i4"),
                                     ("order", "u1"), ("type", "<u4"), ("x", "<f8"), ("y", "<f8"),
                                     ("z", "<f8")]))
    rec["magic"], rec["version"], rec["flags"], rec["srs"] = b"GP", 0, 1, srs_id
    rec["order"], rec["type"] = 1, 1001
    rec["x"], rec["y"], rec["z"] = x, y, z
    return rec.view(np.dtype((np.void, rec.dtype.itemsize))).tolist()  # bytes objects (voids keep NULs)


def _quoted(name: str) -> str:
    return '"' + name.replace('"', '""') + '"'


def _f32_outwards(v: np.ndarray, down: bool) -> np.ndarray:
    """float64 values as float32 rounded down (or up), as SQLite's R-tree stores box edges: never inside."""
    f = np.asarray(v, np.float64).astype(np.float32)
    if down:
        return np.where(f.astype(np.float64) > v, np.nextafter(f, np.float32(-np.inf)), f)
    return np.where(f.astype(np.float64) < v, np.nextafter(f, np.float32(np.inf)), f)


def _str_order(boxes: np.ndarray, per_node: int) -> np.ndarray:
    """Sort-Tile-Recursive order of boxes (k, 4: minx, maxx, miny, maxy): slabs of whole nodes by x centre,
    each slab by y centre; consecutive runs of ``per_node`` then make compact nodes."""
    k = boxes.shape[0]
    nodes = -(-k // per_node)
    slab = max(int(math.ceil(math.sqrt(nodes))), 1) * per_node
    cx = boxes[:, 0].astype(np.float64) + boxes[:, 1]
    cy = boxes[:, 2].astype(np.float64) + boxes[:, 3]
    by_x = np.argsort(cx, kind="stable")
    rank = np.empty(k, np.int64)
    rank[by_x] = np.arange(k)
    return np.lexsort((cy, rank // slab))


#: cells per R-tree node (SQLite's RTREE_MAXCELLS) and the node's bytes for 2-D boxes: 4 + 51 x 24
_RTREE_CELLS, _RTREE_NODE = 51, 1228
_RTREE_CELL = np.dtype([("id", ">i8"), ("box", ">f4", (4,))])
_RTREE_NODE_DTYPE = np.dtype([("depth", ">u2"), ("count", ">u2"), ("cells", _RTREE_CELL, (_RTREE_CELLS,))])


def _fill_rtree(con, name: str, ids: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """Bulk-load SQLite's R-tree ``name`` (2-D, empty, as OGR made it) with point boxes: the tree packed with
    numpy (Sort-Tile-Recursive, full nodes of 51 cells) and written straight into its shadow tables
    (``_node``: big-endian node blobs, root node 1 holding the depth; ``_parent``; ``_rowid``).  SQLite inserting
    one box at a time costs ~40 s for a million points; this, about a second.  ``rtreecheck`` accepts it (test)."""
    (size,) = con.execute(f"SELECT length(data) FROM {_quoted(name + '_node')} WHERE nodeno = 1").fetchone()
    if int(size) != _RTREE_NODE:
        raise OutputError(f"The R-tree {name} has nodes of {size} bytes, not the {_RTREE_NODE} expected.")
    boxes = np.column_stack([_f32_outwards(x, True), _f32_outwards(x, False), _f32_outwards(y, True),
                             _f32_outwards(y, False)])
    levels = []  # bottom-up: (item ids, item boxes, node index of each item, number of nodes)
    items = np.asarray(ids, np.int64)
    while True:
        order = _str_order(boxes, _RTREE_CELLS)
        items, boxes = items[order], boxes[order]
        node = np.arange(items.size) // _RTREE_CELLS
        count = int(node[-1]) + 1 if items.size else 1
        levels.append((items, boxes, node, count))
        if count == 1:
            break
        starts = np.arange(0, items.size, _RTREE_CELLS)
        boxes = np.column_stack([np.minimum.reduceat(boxes[:, 0], starts), np.maximum.reduceat(boxes[:, 1], starts),
                                 np.minimum.reduceat(boxes[:, 2], starts), np.maximum.reduceat(boxes[:, 3], starts)])
        items = np.arange(count, dtype=np.int64)  # nodes of the level below, numbered below
    # node numbers: the root 1, then level by level downwards
    numbers, nxt = [None] * len(levels), 1
    for j in range(len(levels) - 1, -1, -1):
        numbers[j] = np.arange(nxt, nxt + levels[j][3], dtype=np.int64)
        nxt += levels[j][3]
    node_rows, parent_rows = [], []
    for j, (items, boxes, node, count) in enumerate(levels):
        blob = np.zeros(count, _RTREE_NODE_DTYPE)
        slot = np.arange(items.size) % _RTREE_CELLS
        blob["cells"]["id"][node, slot] = items if j == 0 else numbers[j - 1][items]
        blob["cells"]["box"][node, slot] = boxes
        blob["count"] = np.bincount(node, minlength=count) if items.size else 0
        if j == len(levels) - 1:
            blob["depth"][0] = len(levels) - 1
        node_rows += zip(numbers[j].tolist(), blob.view(np.dtype((np.void, _RTREE_NODE))).tolist())
        if j > 0:  # the nodes of level j - 1 are the items here: their parent is the node holding them
            parent_rows += zip(numbers[j - 1][items].tolist(), numbers[j][node].tolist())
    con.executemany(f"INSERT OR REPLACE INTO {_quoted(name + '_node')} (nodeno, data) VALUES (?, ?)", node_rows)
    con.executemany(f"INSERT INTO {_quoted(name + '_parent')} (nodeno, parentnode) VALUES (?, ?)", parent_rows)
    leaves = levels[0]
    by_id = np.argsort(leaves[0], kind="stable")  # appended in rowid order: SQLite's B-tree grows at its end
    con.executemany(f"INSERT INTO {_quoted(name + '_rowid')} (rowid, nodeno) VALUES (?, ?)",
                    zip(leaves[0][by_id].tolist(), numbers[0][leaves[2][by_id]].tolist()))


def _insert_points_sqlite(path, layer: str, x, y, z, columns: Mapping[str, np.ndarray], kinds) -> None:
    """The rows of an empty GeoPackage point layer (made by OGR) and its R-tree's boxes, inserted through SQLite
    in one transaction; the layer's extent and feature count set alike; OGR's triggers on the layer dropped for
    the inserts and created again as they were."""
    import sqlite3

    n = x.size
    fid = np.arange(1, n + 1, dtype=np.int64).tolist()
    values = [fid]
    for column, real in zip(columns.values(), kinds):
        if real:
            column = np.asarray(column, np.float64)
            values.append(np.where(np.isfinite(column), column, np.nan).tolist())  # NaN is bound as NULL
        else:
            values.append(np.asarray(column).astype(np.int64).tolist())
    table = _quoted(layer)
    names = ", ".join(_quoted(c) for c in ["fid", "geom", *columns])
    marks = ", ".join("?" * (len(columns) + 2))
    con = sqlite3.connect(str(path), isolation_level=None)
    try:
        found = con.execute("SELECT srs_id, column_name FROM gpkg_geometry_columns WHERE table_name = ?",
                            (layer,)).fetchone()
        if found is None:
            raise OutputError(f"The GeoPackage {path} has no layer {layer!r} after OGR made it.")
        srs_id, geom = int(found[0]), str(found[1])
        values.insert(1, _gpkg_point_blobs(x, y, z, srs_id))
        triggers = con.execute("SELECT name, sql FROM sqlite_master WHERE type = 'trigger' AND tbl_name = ?",
                               (layer,)).fetchall()
        con.execute("BEGIN")
        try:
            for name, _ in triggers:
                con.execute(f"DROP TRIGGER {_quoted(name)}")
            con.executemany(f"INSERT INTO {table} ({names}) VALUES ({marks})", zip(*values))
            _fill_rtree(con, f"rtree_{layer}_{geom}", np.arange(1, n + 1, dtype=np.int64), x, y)
            if n:
                con.execute("UPDATE gpkg_contents SET min_x = ?, min_y = ?, max_x = ?, max_y = ? "
                            "WHERE table_name = ?", (float(x.min()), float(y.min()), float(x.max()), float(y.max()),
                                                     layer))
            if con.execute("SELECT 1 FROM sqlite_master WHERE name = 'gpkg_ogr_contents'").fetchone():
                con.execute("UPDATE gpkg_ogr_contents SET feature_count = ? WHERE lower(table_name) = lower(?)",
                            (n, layer))
            for _, sql in triggers:
                con.execute(sql)
            con.execute("COMMIT")
        except BaseException:
            con.execute("ROLLBACK")
            raise
    except sqlite3.Error as err:
        raise OutputError(f"SQLite could not write the points to {path}: {err}.") from err
    finally:
        con.close()
