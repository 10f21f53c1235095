"""GeoPackage point layers written fast: OGR makes the file, SQLite takes the rows and the R-tree in bulk.

:func:`write_gpkg_points` is the plugin's one GeoPackage point writer (``sgmpointcloud``'s points through
:func:`core.pointcloud.export.write_points_gpkg`, the accuracy tools' clouds through
:func:`core.accuracy.cloud.write_cloud`).  It works alike on GDAL 3.6 and 3.10+ (GDAL's ``WriteArrow`` exists
only from 3.8): the GeoPackage's tables, the layer, its SRS, fields, R-tree and triggers are OGR's own; only the
rows (GeoPackage binary geometry blobs built with numpy) and the R-tree's nodes (packed with numpy) go in
through Python's sqlite3: all at once, or part by part (:class:`GpkgPointStream`, a point cloud written tile by
tile).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import InputError, OutputError
from .outputs import atomic_output

__all__ = ["GpkgPointStream", "write_gpkg_points"]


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
    """Write points as a GeoPackage PointZ layer with its R-tree index, atomically (one part of a
    :class:`GpkgPointStream`).

    Args:
        x, y, z: coordinates in ``crs`` (float64 as given).
        crs: a pyproj CRS or anything pyproj takes (compound for geoid heights).
        columns: numeric per-point fields, name -> array (bool, integers, floats; NaN and inf written as NULL).
        layer: the layer's name.
    """
    columns = {str(k): np.asarray(v).ravel() for k, v in (columns or {}).items()}
    with atomic_output(path) as tmp:
        stream = GpkgPointStream(tmp, crs, {k: v.dtype for k, v in columns.items()}, layer)
        try:
            stream.append(x, y, z, columns)
        except BaseException:
            stream.abort()
            raise
        stream.close()
    return Path(path)


class GpkgPointStream:
    """A GeoPackage PointZ layer written in parts, with its R-tree index, fast.

    OGR makes the GeoPackage: its tables, the layer, its fields, the R-tree and its triggers.  The rows then go
    in through SQLite, one transaction a part, with no Python code per feature: each geometry a GeoPackage
    binary blob (``GP``, version 0, little endian, no envelope, the SRS id, then ISO WKB Point Z) built for all
    points of the part at once with numpy.  OGR's triggers (which call OGR's SQL functions) are set aside while
    the parts come; :meth:`close` bulk-loads the R-tree (:func:`_fill_rtree`) from the points' boxes (float32,
    16 bytes a point, the only thing kept of them), sets the layer's extent and count and puts the triggers back
    as OGR wrote them, so that later edits keep the index and the feature count.  Writes where it is told (the
    caller gives a temporary name, :class:`core.io.outputs.OutputSet`).

    Args:
        path: the file to make.
        crs: a pyproj CRS or anything pyproj takes (compound for geoid heights).
        columns: field name -> numpy dtype (bool, integers, floats).
        layer: the layer's name.
    """

    def __init__(self, path: str | os.PathLike, crs, columns: Mapping[str, np.dtype] | None = None,
                 layer: str = "points"):
        import sqlite3

        import pyproj
        from osgeo import ogr, osr

        if not isinstance(layer, str) or not layer:
            raise InputError("The GeoPackage layer needs a name.")
        self.path, self.layer = str(path), layer
        self.columns = {str(k): np.dtype(v) for k, v in (columns or {}).items()}
        crs = crs if isinstance(crs, pyproj.CRS) else pyproj.CRS.from_user_input(crs)
        srs = osr.SpatialReference()
        srs.ImportFromWkt(crs.to_wkt())
        srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
        ds = ogr.GetDriverByName("GPKG").CreateDataSource(self.path)
        if ds is None:
            raise OutputError(f"GDAL could not create the GeoPackage {path}.")
        lyr = ds.CreateLayer(layer, srs, ogr.wkbPoint25D, ["SPATIAL_INDEX=YES", "GEOMETRY_NAME=geom", "FID=fid"])
        if lyr is None:
            raise OutputError(f"GDAL could not create the layer {layer!r} in {path}.")
        self.kinds = []
        for name, dtype in self.columns.items():
            ftype, subtype = _ogr_type(dtype)
            fdefn = ogr.FieldDefn(name, ftype)
            if subtype is not None:
                fdefn.SetSubType(subtype)
            if lyr.CreateField(fdefn) != 0:
                raise OutputError(f"GDAL could not create the field {name!r} in {path}.")
            self.kinds.append(ftype == ogr.OFTReal)
        ds = lyr = None  # closes the file: the tables, the R-tree and its triggers exist, with no row
        self.count = 0
        self.boxes: list[np.ndarray] = []
        self.extent = [np.inf, np.inf, -np.inf, -np.inf]
        self.con = sqlite3.connect(self.path, isolation_level=None)
        try:
            found = self.con.execute("SELECT srs_id, column_name FROM gpkg_geometry_columns WHERE table_name = ?",
                                     (layer,)).fetchone()
            if found is None:
                raise OutputError(f"The GeoPackage {path} has no layer {layer!r} after OGR made it.")
            self.srs_id, self.geom = int(found[0]), str(found[1])
            self.triggers = self.con.execute("SELECT name, sql FROM sqlite_master WHERE type = 'trigger' AND "
                                             "tbl_name = ?", (layer,)).fetchall()
            self._transaction(lambda: [self.con.execute(f"DROP TRIGGER {_quoted(name)}")
                                       for name, _ in self.triggers])
        except BaseException:
            self.abort()
            raise

    def _transaction(self, work) -> None:
        import sqlite3

        try:
            self.con.execute("BEGIN")
            try:
                work()
                self.con.execute("COMMIT")
            except BaseException:
                self.con.execute("ROLLBACK")
                raise
        except sqlite3.Error as err:
            raise OutputError(f"SQLite could not write the points to {self.path}: {err}.") from err

    def append(self, x, y, z, columns: Mapping[str, np.ndarray] | None = None) -> None:
        """Append points: x, y, z in the layer's CRS, and a value of every field for each."""
        x, y, z = (np.asarray(v, np.float64).ravel() for v in (x, y, z))
        n = x.size
        columns = {str(k): np.asarray(v).ravel() for k, v in (columns or {}).items()}
        bad = [k for k in self.columns if k not in columns or columns[k].size != n]
        bad += ["y or z"] if y.size != n or z.size != n else []
        if bad:
            raise InputError(f"The fields {', '.join(bad)} do not have the {n} points of x.")
        if n == 0:
            return
        values = [np.arange(self.count + 1, self.count + n + 1, dtype=np.int64).tolist(),
                  _gpkg_point_blobs(x, y, z, self.srs_id)]
        for name, real in zip(self.columns, self.kinds):
            column = columns[name]
            if real:
                column = np.asarray(column, np.float64)
                values.append(np.where(np.isfinite(column), column, np.nan).tolist())  # NaN is bound as NULL
            else:
                values.append(np.asarray(column).astype(np.int64).tolist())
        names = ", ".join(_quoted(c) for c in ["fid", self.geom, *self.columns])
        marks = ", ".join("?" * (len(self.columns) + 2))
        self._transaction(lambda: self.con.executemany(
            f"INSERT INTO {_quoted(self.layer)} ({names}) VALUES ({marks})", zip(*values)))
        self.boxes.append(_point_boxes(x, y))
        self.extent = [min(self.extent[0], float(x.min())), min(self.extent[1], float(y.min())),
                       max(self.extent[2], float(x.max())), max(self.extent[3], float(y.max()))]
        self.count += n

    def close(self) -> None:
        """The R-tree, the extent, the count and the triggers; then the file is a complete GeoPackage."""
        from osgeo import ogr

        n = self.count
        boxes = np.concatenate(self.boxes) if self.boxes else np.zeros((0, 4), np.float32)
        self.boxes = []

        def finish():
            _fill_rtree(self.con, f"rtree_{self.layer}_{self.geom}", np.arange(1, n + 1, dtype=np.int64), boxes)
            if n:
                self.con.execute("UPDATE gpkg_contents SET min_x = ?, min_y = ?, max_x = ?, max_y = ? "
                                 "WHERE table_name = ?", (*self.extent, self.layer))
            if self.con.execute("SELECT 1 FROM sqlite_master WHERE name = 'gpkg_ogr_contents'").fetchone():
                self.con.execute("UPDATE gpkg_ogr_contents SET feature_count = ? WHERE lower(table_name) = lower(?)",
                                 (n, self.layer))
            for _, sql in self.triggers:
                self.con.execute(sql)

        try:
            self._transaction(finish)
        finally:
            self.abort()
        ds = ogr.Open(self.path)
        count = -1 if ds is None or ds.GetLayerByName(self.layer) is None else \
            ds.GetLayerByName(self.layer).GetFeatureCount()
        ds = None
        if count != n:
            raise OutputError(f"The GeoPackage {self.path} holds {count} points instead of {n}.")

    def abort(self) -> None:
        """Close the file without finishing it (the caller removes it)."""
        if self.con is not None:
            self.con.close()
            self.con = None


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


def _point_boxes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(k, 4) float32 R-tree boxes of points (minx, maxx, miny, maxy), rounded outwards."""
    return np.column_stack([_f32_outwards(x, True), _f32_outwards(x, False), _f32_outwards(y, True),
                            _f32_outwards(y, False)])


def _fill_rtree(con, name: str, ids: np.ndarray, boxes: np.ndarray) -> None:
    """Bulk-load SQLite's R-tree ``name`` (2-D, empty, as OGR made it) with point boxes: the tree packed with
    numpy (Sort-Tile-Recursive, full nodes of 51 cells) and written straight into its shadow tables
    (``_node``: big-endian node blobs, root node 1 holding the depth; ``_parent``; ``_rowid``).  SQLite inserting
    one box at a time costs ~40 s for a million points; this, about a second.  ``rtreecheck`` accepts it (test)."""
    (size,) = con.execute(f"SELECT length(data) FROM {_quoted(name + '_node')} WHERE nodeno = 1").fetchone()
    if int(size) != _RTREE_NODE:
        raise OutputError(f"The R-tree {name} has nodes of {size} bytes, not the {_RTREE_NODE} expected.")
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
