"""Tie points on disk: the GeoPackage table every change is written to at once, and CSV files.

The tie-point tool keeps its points in a GeoPackage table (:data:`TABLE`, no
geometry) with the fields ``sarstereo:blockadjustment`` reads -- id, enabled,
ref_col, ref_row, tgt_col, tgt_row (px, GDAL convention), h (m, ellipsoidal; NULL:
unknown, the adjustment takes the DEM's or the constant height) -- and three of its
own: score (the similarity of an accepted suggestion), placed (``suggestion``,
``hand``, ``file`` or ``edited``) and h_curve (the height where the point lies on
its epipolar curve, m ellipsoidal: information only, never a height of the
adjustment -- along the curve a bias and a height error look alike).  :class:`TiePointStore`
writes each added, changed or deleted point through QGIS's OGR provider in its
own transaction, so what the table shows survives a crash of QGIS.

Where the table lives (:func:`default_store_path`): next to the saved project
(``tiepoints_<reference>_<target>.gpkg``), else, for an unsaved project, in the
plugin's folder of the QGIS profile (:func:`profile_folder`), never next to the
user's rasters.  The dock may also choose another file ("Save as...").

:func:`read_tie_points` loads points from a GeoPackage (its ``tie_points``
table, else the first table with the four pixel fields) or a CSV file such as
the simulator's tiepoints.csv (id,ref_col,ref_row,tgt_col,tgt_row,h,lon,lat);
:func:`write_csv` exports them.
"""

from __future__ import annotations

import csv
import hashlib
import math
import re
from dataclasses import dataclass, fields, replace
from pathlib import Path

from qgis.core import (
    QgsApplication,
    QgsFeature,
    QgsProject,
    QgsVectorFileWriter,
    QgsVectorLayer,
)
from qgis.PyQt.QtCore import QCoreApplication, QVariant

from ...core.errors import InputError, OutputError
from ...core.io.outputs import atomic_output
from ...processing_provider.qgis_compat import new_field

_translate = QCoreApplication.translate  # pylupdate5 reads translate("TiePointStore", "text") calls

#: the GeoPackage table of the tie points
TABLE = "tie_points"
#: the table's fields, in order (the first seven are those sarstereo:blockadjustment reads)
FIELDS = (("id", QVariant.Type.Int), ("enabled", QVariant.Type.Bool), ("ref_col", QVariant.Type.Double),
          ("ref_row", QVariant.Type.Double), ("tgt_col", QVariant.Type.Double), ("tgt_row", QVariant.Type.Double),
          ("h", QVariant.Type.Double), ("score", QVariant.Type.Double), ("placed", QVariant.Type.String),
          ("h_curve", QVariant.Type.Double))
FIELD_NAMES = tuple(name for name, _ in FIELDS)
#: the fields a tie point file must have
REQUIRED = ("ref_col", "ref_row", "tgt_col", "tgt_row")
#: how a point's target pixel was found
PLACED = ("suggestion", "hand", "file", "edited", "auto")
_TRUE = {"1", "true", "yes", "y", "t", "on"}
_FALSE = {"0", "false", "no", "n", "f", "off"}


@dataclass(frozen=True, eq=False)
class TiePoint:
    """One tie point (pixels: GDAL convention, 0,0 the top-left corner of the image).

    Attributes:
        id: its number (1, 2...; never reused in a table).
        enabled: False: kept but not used by the adjustment.
        ref_col, ref_row: the pixel in the reference (source, SAR) image.
        tgt_col, tgt_row: the pixel in the target (optical) image.
        h: its height, m ellipsoidal, known from outside the image pair (typed in, or from a file); NaN:
            unknown (the adjustment takes the DEM's or the constant height).
        score: the similarity of the accepted suggestion (NaN for points placed by hand).
        placed: ``suggestion``, ``hand``, ``file``, ``edited`` or ``auto`` (found by ``sarstereo:tiepoints``'s
            finder, the dock's *Find automatically*).
        h_curve: the height where the target pixel lies on the point's epipolar curve (m ellipsoidal; NaN:
            not measured), information only: the adjustment never uses it.
    """

    id: int
    enabled: bool
    ref_col: float
    ref_row: float
    tgt_col: float
    tgt_row: float
    h: float = math.nan
    score: float = math.nan
    placed: str = "suggestion"
    h_curve: float = math.nan

    # Equal when every field is equal, NaN (unknown) equal to NaN: a point read back from its table equals the
    # point saved.  Python 3.13's dataclasses compare field by field (nan != nan), 3.11's compared tuples,
    # where the one shared math.nan object passed by identity; neither held for NaNs read from a file.
    def _key(self) -> tuple:
        return tuple(None if isinstance(v, float) and math.isnan(v) else v
                     for v in (getattr(self, f.name) for f in fields(self)))

    def __eq__(self, other):
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    def values(self) -> list:
        """The attribute values in :data:`FIELDS`' order (NaN as NULL)."""
        out = []
        for name, _ in FIELDS:
            value = getattr(self, name)
            if isinstance(value, float) and not math.isfinite(value):
                value = None
            out.append(value)
        return out


# -- where --------------------------------------------------------------------------------------
def profile_folder() -> Path:
    """Where the tables of unsaved projects go: ``<QGIS profile>/sar_optical_stereo/tie_points``."""
    return Path(QgsApplication.qgisSettingsDirPath()) / "sar_optical_stereo" / "tie_points"


def _stem(raster: str) -> str:
    name = raster.split(":")[-1] if raster.startswith("GPKG:") else raster
    return re.sub(r"[^0-9A-Za-z_-]+", "_", Path(name).stem).strip("_") or "image"


def pair_key(reference: str, target: str) -> str:
    """A short digest naming the image pair (the rasters holding the sensor models)."""
    return hashlib.sha1(f"{reference}\n{target}".encode()).hexdigest()[:10]


def default_store_path(reference: str, target: str, project: QgsProject | None = None) -> Path:
    """The GeoPackage of an image pair's tie points: in the saved project's folder, else in the profile's
    :func:`profile_folder` (with a digest of the two rasters' full names, so that two pairs of images of the
    same names in other folders get two tables)."""
    project = project or QgsProject.instance()
    name = f"tiepoints_{_stem(reference)}_{_stem(target)}"
    if project.fileName() and project.absolutePath():
        return Path(project.absolutePath()) / f"{name}.gpkg"
    return profile_folder() / f"{name}_{pair_key(reference, target)}.gpkg"


# -- the table ------------------------------------------------------------------------------------
def _memory_layer(points) -> QgsVectorLayer:
    layer = QgsVectorLayer("None", TABLE, "memory")
    layer.dataProvider().addAttributes([new_field(name, kind) for name, kind in FIELDS])
    layer.updateFields()
    features = []
    for point in points:
        feature = QgsFeature(layer.fields())
        feature.setAttributes(point.values())
        features.append(feature)
    layer.dataProvider().addFeatures(features)
    return layer


def _write_table(points, path: Path, new_file: bool) -> None:
    options = QgsVectorFileWriter.SaveVectorOptions()
    options.driverName = "GPKG"
    options.layerName = TABLE
    options.fileEncoding = "UTF-8"
    options.actionOnExistingFile = (QgsVectorFileWriter.ActionOnExistingFile.CreateOrOverwriteFile if new_file
                                    else QgsVectorFileWriter.ActionOnExistingFile.CreateOrOverwriteLayer)
    error, message, _, _ = QgsVectorFileWriter.writeAsVectorFormatV3(
        _memory_layer(points), str(path), QgsProject.instance().transformContext(), options)
    if error != QgsVectorFileWriter.WriterError.NoError:
        text = _translate("TiePointStore", "Cannot write the tie points to {path}: {message}")
        raise OutputError(text.format(path=path, message=message))


def _has_table(path: Path) -> bool:
    if not path.exists():
        return False
    layer = QgsVectorLayer(f"{path}|layername={TABLE}", TABLE, "ogr")
    return layer.isValid() and all(layer.fields().indexOf(name) >= 0 for name in REQUIRED)


class TiePointStore:
    """The GeoPackage table the tool's points are written to, one transaction per change.

    Open with :meth:`open`: an existing table is read (its points are :attr:`points` then), a missing one
    is created (a missing file too).
    """

    def __init__(self, path: Path, layer: QgsVectorLayer, points: list[TiePoint]):
        self.path = Path(path)
        self._layer = layer
        self._fid: dict[int, int] = {}
        self.points = points

    @classmethod
    def open(cls, path) -> TiePointStore:
        """Open (or create) the table :data:`TABLE` of the GeoPackage ``path``.

        Raises:
            OutputError: the file cannot be created or written; InputError: its table lacks the fields.
        """
        path = Path(path)
        if not _has_table(path):
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as err:
                raise OutputError(_translate("TiePointStore", "Cannot create the folder {folder}: {error}").format(
                    folder=path.parent, error=err.strerror or err)) from None
            _write_table([], path, new_file=not path.exists())
        layer = QgsVectorLayer(f"{path}|layername={TABLE}", TABLE, "ogr")
        if not layer.isValid():
            text = _translate("TiePointStore", "QGIS cannot open the tie point table of {path}.")
            raise OutputError(text.format(path=path))
        store = cls(path, layer, [])
        store._add_missing_fields()
        store.points = store._read()
        return store

    @property
    def uri(self) -> str:
        """The table as QGIS (and Processing) opens it: ``<path>|layername=tie_points``."""
        return f"{self.path}|layername={TABLE}"

    def _add_missing_fields(self) -> None:
        provider = self._layer.dataProvider()
        missing = [new_field(name, kind) for name, kind in FIELDS if self._layer.fields().indexOf(name) < 0]
        if missing:
            if not provider.addAttributes(missing):
                text = _translate("TiePointStore", "Cannot add the fields {names} to the tie point table of {path}.")
                raise OutputError(text.format(names=", ".join(f.name() for f in missing), path=self.path))
            self._layer.updateFields()

    def _read(self) -> list[TiePoint]:
        points, self._fid = [], {}
        used = set()
        next_id = 1 + max([_int_or(f["id"], 0) for f in self._layer.getFeatures()] + [0])
        for n, feature in enumerate(self._layer.getFeatures(), 1):
            values = {name: _plain(feature[name]) for name in FIELD_NAMES
                      if self._layer.fields().indexOf(name) >= 0}
            point = point_from_values(values, n, str(self.path), default_placed="file")
            if point.id in used or point.id <= 0:
                point = replace(point, id=next_id)
                next_id += 1
                self._layer.dataProvider().changeAttributeValues(
                    {feature.id(): {self._layer.fields().indexOf("id"): point.id}})
            used.add(point.id)
            self._fid[point.id] = feature.id()
            points.append(point)
        return points

    # -- changes, each written at once --------------------------------------------------------------
    def add(self, point: TiePoint) -> None:
        feature = QgsFeature(self._layer.fields())
        feature.setAttributes(self._values(point))
        ok, added = self._layer.dataProvider().addFeatures([feature])
        if not ok or not added:
            raise OutputError(self._failed(_translate("TiePointStore", "add tie point {id}").format(id=point.id)))
        self._fid[point.id] = added[0].id()
        self.points.append(point)

    def update(self, point: TiePoint) -> None:
        fid = self._fid[point.id]
        fields = self._layer.fields()
        values = {fields.indexOf(name): value for name, value in zip(FIELD_NAMES, point.values())}
        if not self._layer.dataProvider().changeAttributeValues({fid: values}):
            raise OutputError(self._failed(_translate("TiePointStore", "change tie point {id}").format(id=point.id)))
        self.points = [point if p.id == point.id else p for p in self.points]

    def delete(self, ids) -> None:
        ids = [i for i in ids if i in self._fid]
        if ids and not self._layer.dataProvider().deleteFeatures([self._fid[i] for i in ids]):
            text = _translate("TiePointStore", "delete tie points {ids}")
            raise OutputError(self._failed(text.format(ids=", ".join(map(str, ids)))))
        for i in ids:
            del self._fid[i]
        self.points = [p for p in self.points if p.id not in ids]

    def replace_all(self, points: list[TiePoint]) -> None:
        """Put ``points`` in the place of every point of the table (Load)."""
        self.delete([p.id for p in self.points])
        features = []
        for point in points:
            feature = QgsFeature(self._layer.fields())
            feature.setAttributes(self._values(point))
            features.append(feature)
        ok, added = self._layer.dataProvider().addFeatures(features)
        if not ok:
            raise OutputError(self._failed(_translate("TiePointStore", "write the loaded tie points")))
        self._fid = {p.id: f.id() for p, f in zip(points, added)}
        self.points = list(points)

    def copy_to(self, path) -> TiePointStore:
        """Write the points to another GeoPackage (made whole, then renamed into place) and open it."""
        final = Path(path)
        if final.suffix.lower() != ".gpkg":
            final = final.with_name(final.name + ".gpkg")
        if final.exists() and final.resolve() == self.path.resolve():
            return self
        final.parent.mkdir(parents=True, exist_ok=True)
        with atomic_output(final) as tmp:
            _write_table(self.points, Path(tmp), new_file=True)
        return TiePointStore.open(final)

    def next_id(self) -> int:
        return 1 + max([p.id for p in self.points] + [0])

    def _values(self, point: TiePoint) -> list:
        index = {name: self._layer.fields().indexOf(name) for name in FIELD_NAMES}
        values = [None] * self._layer.fields().count()
        for name, value in zip(FIELD_NAMES, point.values()):
            values[index[name]] = value
        return values

    def _failed(self, what: str) -> str:
        errors = "; ".join(self._layer.dataProvider().errors()[-3:])
        return _translate("TiePointStore", "Cannot {what} in {path}{errors}.").format(what=what, path=self.path,
                                                               errors=f": {errors}" if errors else "")


# -- reading and writing files -----------------------------------------------------------------------
def _int_or(value, default: int) -> int:
    try:
        return int(float(value))
    except (TypeError, ValueError):
        return default


def _number(value, row: int, field: str, where: str, required: bool) -> float:
    text = "" if value is None else str(value).strip()
    if text in ("", "NULL", "null", "nan", "NaN"):
        if required:
            text = _translate("TiePointStore", "Row {row} of {where} has no {field}.")
            raise InputError(text.format(row=row, where=where, field=field))
        return math.nan
    try:
        number = float(text)
    except ValueError:
        text = _translate("TiePointStore", "Row {row} of {where}: {field} = {value!r} is not a number.")
        raise InputError(text.format(row=row, where=where, field=field, value=value)) from None
    if required and not math.isfinite(number):
        raise InputError(_translate("TiePointStore", "Row {row} of {where}: {field} is not a finite number.").format(
            row=row, where=where, field=field))
    return number


def point_from_values(values: dict, row: int, where: str, default_placed: str = "file") -> TiePoint:
    """A tie point from a record's values (names lower case); ``row`` and ``where`` name it in messages.

    Raises:
        InputError: a pixel is missing or not a number, enabled is not yes/no.
    """
    raw = values.get("enabled")
    text = "" if raw is None else str(raw).strip().lower()
    if text in ("", "null") or text in _TRUE:
        enabled = True
    elif text in _FALSE:
        enabled = False
    else:
        text = _translate("TiePointStore", "Row {row} of {where}: enabled = {value!r} is neither yes nor no.")
        raise InputError(text.format(row=row, where=where, value=raw))
    placed = str(values.get("placed") or "").strip()
    return TiePoint(
        id=_int_or(values.get("id"), 0), enabled=enabled,
        **{name: _number(values.get(name), row, name, where, True) for name in REQUIRED},
        h=_number(values.get("h"), row, "h", where, False),
        score=_number(values.get("score"), row, "score", where, False),
        placed=placed if placed in PLACED else default_placed,
        h_curve=_number(values.get("h_curve"), row, "h_curve", where, False))


def _numbered(points: list[TiePoint]) -> list[TiePoint]:
    """The points with ids 1, 2... where theirs are missing or repeated."""
    out, used = [], set()
    next_id = 1 + max([p.id for p in points] + [0])
    for point in points:
        if point.id <= 0 or point.id in used:
            point = replace(point, id=next_id)
            next_id += 1
        used.add(point.id)
        out.append(point)
    return out


def read_tie_points(path) -> list[TiePoint]:
    """Tie points from a GeoPackage or a CSV file (see the module's text).

    Raises:
        InputError: the file cannot be read, has no table with the fields, or a bad value.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(_translate("TiePointStore", "The tie point file {path} does not exist.").format(path=path))
    if path.suffix.lower() == ".csv":
        return _numbered(_read_csv(path))
    return _numbered(_read_gpkg(path))


def _read_csv(path: Path) -> list[TiePoint]:
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            sample = fh.read(4096)
            fh.seek(0)
            try:
                dialect = csv.Sniffer().sniff(sample, delimiters=",;\t")
            except csv.Error:
                dialect = csv.excel
            reader = csv.DictReader(fh, dialect=dialect)
            names = {n.strip().lower(): n for n in reader.fieldnames or []}
            missing = [n for n in REQUIRED if n not in names]
            if missing:
                text = _translate("TiePointStore", "The CSV file {path} lacks the field(s) {fields}; tie points need "
                                  "ref_col, ref_row, tgt_col and tgt_row (id, enabled and h are optional).")
                raise InputError(text.format(path=path, fields=", ".join(missing)))
            return [point_from_values({k: record.get(v) for k, v in names.items()}, n, path.name)
                    for n, record in enumerate(reader, 1)]
    except (OSError, UnicodeDecodeError) as err:
        text = _translate("TiePointStore", "Cannot read {path}: {error}")
        raise InputError(text.format(path=path, error=err)) from None


def _read_gpkg(path: Path) -> list[TiePoint]:
    from osgeo import ogr

    ds = ogr.Open(str(path))
    if ds is None:
        text = _translate("TiePointStore", "GDAL cannot open {path} as a GeoPackage or vector file.")
        raise InputError(text.format(path=path))
    names = [ds.GetLayer(i).GetName() for i in range(ds.GetLayerCount())]
    ds = None
    for name in sorted(names, key=lambda n: (n != TABLE, names.index(n))):
        layer = QgsVectorLayer(f"{path}|layername={name}", name, "ogr")
        fields = {f.name().lower(): f.name() for f in layer.fields()} if layer.isValid() else {}
        if not all(n in fields for n in REQUIRED):
            continue
        return [point_from_values({k: _plain(feature[v]) for k, v in fields.items()}, n, f"{path.name} ({name})")
                for n, feature in enumerate(layer.getFeatures(), 1)]
    text = _translate("TiePointStore", "{path} has no table with the fields ref_col, ref_row, tgt_col and tgt_row.")
    raise InputError(text.format(path=path))


def _plain(value):
    """A feature value with QGIS's NULL as None."""
    if value is None or (hasattr(value, "isNull") and value.isNull()):
        return None
    return value


#: the fields of an exported CSV, in order (the simulator's tiepoints.csv has the same, without enabled)
CSV_FIELDS = ("id", "enabled", "ref_col", "ref_row", "tgt_col", "tgt_row", "h", "lon", "lat", "score", "placed",
              "h_curve")


def write_csv(points: list[TiePoint], path, lonlat=None) -> Path:
    """Write the points to a CSV file (atomically); ``lonlat`` gives (lon, lat) arrays of their ground points
    (degrees; NaN where unknown), else those columns stay empty."""
    final = Path(path)
    if final.suffix.lower() != ".csv":
        final = final.with_name(final.name + ".csv")

    def text(value, digits: int) -> str:
        return "" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"

    try:
        with atomic_output(final) as tmp, open(tmp, "w", newline="", encoding="utf-8") as fh:
            writer = csv.writer(fh)
            writer.writerow(CSV_FIELDS)
            for k, p in enumerate(points):
                lon, lat = (lonlat[0][k], lonlat[1][k]) if lonlat is not None else (math.nan, math.nan)
                writer.writerow([p.id, "yes" if p.enabled else "no", text(p.ref_col, 4), text(p.ref_row, 4),
                                 text(p.tgt_col, 4), text(p.tgt_row, 4), text(p.h, 3), text(lon, 9), text(lat, 9),
                                 text(p.score, 4), p.placed, text(p.h_curve, 3)])
    except OSError as err:
        text = _translate("TiePointStore", "Cannot write {path}: {error}")
        raise OutputError(text.format(path=final, error=err.strerror or err)) from None
    return final
