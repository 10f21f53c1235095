"""The controller of the epipolar tool: points in, curves (computed by ``core``) drawn out.

The map tools hand it points in their canvas's map coordinates.  For a point on
the source canvas it

1. transforms the point into the source layer's CRS (QgsCoordinateTransform with
   the project's transform context; a layer without CRS -- pixel space -- takes
   canvas coordinates as they are),
2. converts it to a source pixel with ``core.io.display.DisplayMapping.to_pixel``,
3. computes the epipolar curve with ``core.epipolar.compute_epipolar_curves``
   (source RPC -> target RPC over the chosen heights),
4. converts the curve's target pixels with ``DisplayMapping.to_display`` and
   transforms them into the target canvas's CRS, and draws them (rubber band,
   height ticks with labels).

Shift-clicks on the target canvas run the same chain the other way round.  Where the
tie-point tool has adjusted the target's model (:meth:`EpipolarController.set_target_model`,
a ``core.adjustment.CorrectedModel``), every curve -- live, kept, and those the tie-point
tool draws through :meth:`~EpipolarController.curve_of_pixel` -- runs through that
corrected model instead of the target's RPC.  The
sensor models, display mappings and coordinate transforms are cached per layer
pair, so a mouse move costs one curve computation.  Errors of ``core``
(:class:`SarStereoError`) become status messages, never tracebacks.

Kept curves are numbered 1, 2...; the number is painted at the clicked point's
marker and at the curve.  :meth:`EpipolarController.write_curves` writes them to a
GeoPackage (atomically), in the coordinates of the raster they lie in: for a
pixel-space display copy that is the original raster (its CRS and display), so
the saved lines overlay that raster in QGIS.  Each line is a LineStringZ whose
vertices carry their height (Z, m); a vertex table keeps every vertex with its
height, its pixel and whether it lies in the image (also those without a display
point).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsFeature,
    QgsGeometry,
    QgsLineString,
    QgsPoint,
    QgsPointXY,
    QgsProcessingException,
    QgsProject,
    QgsVectorFileWriter,
    QgsVectorLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QCoreApplication, QObject, QVariant, pyqtSignal

from ...core.epipolar import compute_epipolar_curves, height_samples, straightness
from ...core.errors import InputError, OutputError, RpcError, SarStereoError
from ...core.io.display import DisplayMapping, sensor_raster
from ...core.io.outputs import atomic_output
from ...core.rpc.io import read_raster_rpc
from ...core.sar.readers import find_sar_metadata
from ...core.sensor import common_height_range
from ...processing_provider.layers import gdal_source
from ...processing_provider.qgis_compat import new_field
from .canvas_items import (
    KEPT_COLOUR,
    LIVE_COLOUR,
    HeightTicksItem,
    NumberLabelItem,
    Tick,
    make_marker,
    make_rubber_band,
)
from .map_tool import Role

#: layer custom property naming the raster that holds a display copy's sensor model (RPC)
SENSOR_PROPERTY = "sarstereo/sensor_raster"
#: the fields of the saved curve layers, in order
CURVE_FIELDS = ("src_id", "src_col", "src_row", "h_min", "h_max", "h_step",
                "lin_rms_px", "lin_max_px", "quad_max_px", "length_px", "n_outside")
#: the fields of the saved vertex tables, in order (h: m; col, row: the vertex's pixel in the image it lies in)
VERTEX_FIELDS = ("src_id", "vertex", "h", "col", "row", "inside")
_FIELD_TYPES = {"src_id": QVariant.Type.Int, "n_outside": QVariant.Type.Int, "vertex": QVariant.Type.Int,
                "inside": QVariant.Type.Bool}
#: candidate height ticks per curve (the tick item draws those that fit the screen)
TICK_CANDIDATES = 50
_NICE_STEPS = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000)


def layer_source(layer) -> str:
    """The name GDAL opens for a raster layer (``processing_provider.layers.gdal_source``), errors as core's."""
    try:
        return gdal_source(layer)
    except QgsProcessingException as err:
        raise InputError(str(err)) from None


def sensor_path(layer) -> str:
    """The raster whose RPC is the layer's sensor model (the original raster for a display copy)."""
    value = layer.customProperty(SENSOR_PROPERTY)
    return str(value) if value else sensor_raster(layer_source(layer))


def nice_step(span: float, max_count: float) -> float:
    """The smallest step of 1/2/5 x 10^k that cuts ``span`` into at most ``max_count`` pieces."""
    for step in _NICE_STEPS:
        if span / step <= max_count + 1e-9:
            return float(step)
    return float(_NICE_STEPS[-1])


def table_name(prefix: str, name: str) -> str:
    """A GeoPackage table name: ``prefix`` and the layer name, letters, digits and _ only."""
    text = re.sub(r"[^0-9A-Za-z_]+", "_", name).strip("_").lower() or "image"
    return f"{prefix}_{text}"[:60]


class SarRpcNeededError(SarStereoError):
    """A SAR raster without an RPC whose product metadata lies beside it: sarstereo:sarrpc generates its RPC.

    Attributes:
        raster: the raster's path; metadata: its product metadata (what sarrpc's SAR_METADATA takes);
        existing: a VRT of the raster with an RPC already beside it (``<stem>_rpc.vrt``), or None.
    """

    def __init__(self, message: str, raster: str, metadata: Path, existing: Path | None = None):
        super().__init__(message)
        self.raster = raster
        self.metadata = metadata
        self.existing = existing


def _rpc_vrt_beside(raster: Path) -> Path | None:
    """``<stem>_rpc.vrt`` beside the raster where it exists and carries an RPC (the simulator's sar_rpc.vrt)."""
    candidate = raster.with_name(f"{raster.stem}_rpc.vrt")
    if candidate == raster or not candidate.is_file():
        return None
    try:
        read_raster_rpc(candidate)
    except SarStereoError:
        return None
    return candidate


def read_sensor_rpc(sensor: str):
    """The RPC of the raster holding a layer's sensor model.

    Raises:
        SarRpcNeededError: the raster carries no RPC but SAR product metadata lies beside it (the advice is to
            generate its RPC with SAR RPC generation, not to attach one).
        SarStereoError: any other reason it has no usable RPC.
    """
    try:
        return read_raster_rpc(sensor)
    except RpcError as err:
        metadata = find_sar_metadata(sensor)
        if metadata is None:
            raise
        raster = Path(sensor)
        existing = _rpc_vrt_beside(raster)
        if existing is not None:
            text = QCoreApplication.translate("EpipolarController", (
                "{name} carries no RPC: it is a SAR image with its product metadata beside it ({meta}), and "
                "{vrt} beside it is the image with its RPC: choose {vrt} (the button \"Use {vrt}\")."))
        else:
            text = QCoreApplication.translate("EpipolarController", (
                "{name} carries no RPC: it is a SAR image with its product metadata beside it ({meta}). Generate "
                "its RPC with SAR RPC generation: the button \"Generate its RPC…\" opens SAR RPC from product "
                "metadata (sarstereo:sarrpc) filled in; the SAR image with the RPC it writes then takes its place."))
        raise SarRpcNeededError(text.format(name=raster.name, meta=metadata.name,
                                       vrt=existing.name if existing else ""),
                           sensor, metadata, existing) from err


class NoCurve(Exception):  # noqa: N818  (a state: no curve for this point)
    """The point has no curve (outside the source image...); the text says why."""


@dataclass
class ImageModel:
    """What the tool needs of one raster layer, read once per layer pair."""

    layer_id: str
    name: str
    path: str
    sensor: str
    rpc: object
    display: DisplayMapping
    crs: QgsCoordinateReferenceSystem
    _sensor_display: DisplayMapping | None = None

    @classmethod
    def for_layer(cls, layer) -> ImageModel:
        path = layer_source(layer)
        sensor = sensor_path(layer)
        rpc = read_sensor_rpc(sensor)
        display = DisplayMapping.for_raster(path)
        return cls(layer.id(), layer.name(), path, sensor, rpc, display, QgsCoordinateReferenceSystem(layer.crs()))

    @property
    def sensor_display(self) -> DisplayMapping:
        """How QGIS shows the raster holding the sensor model (the original of a display copy)."""
        if self._sensor_display is None:
            self._sensor_display = self.display if self.sensor == self.path else DisplayMapping.for_raster(self.sensor)
        return self._sensor_display

    @property
    def is_copy(self) -> bool:
        return self.sensor != self.path


@dataclass
class Curve:
    """One epipolar curve as drawn.

    Attributes:
        curve_id: 1, 2, ... for kept curves (0 for the live one).
        role: the canvas of the point (SOURCE: the curve lies in the target image).
        point: the point, map coordinates of its canvas.
        col, row: its pixel in its own image (GDAL convention).
        heights: (m,) the curve's heights, m.
        curve_col, curve_row: (m,) the curve's pixels in the other image.
        x, y: (m,) the curve in the other layer's display CRS (NaN where it has no display point).
        canvas_points: the drawn vertices, map coordinates of the other canvas.
        ticks: the height marks drawn across it.
        crs: the other layer's CRS.
        inside: (m,) True where the vertex lies in the other image.
        image: the other image (where the curve lies).
    """

    curve_id: int
    role: Role
    point: QgsPointXY
    col: float
    row: float
    heights: np.ndarray
    curve_col: np.ndarray
    curve_row: np.ndarray
    x: np.ndarray
    y: np.ndarray
    canvas_points: list[QgsPointXY]
    h_min: float
    h_max: float
    h_step: float
    crs: QgsCoordinateReferenceSystem
    layer_name: str
    inside: np.ndarray | None = None
    image: ImageModel | None = None
    ticks: list[Tick] = field(default_factory=list)

    def canvas_geometry(self) -> QgsGeometry:
        return QgsGeometry.fromPolylineXY(self.canvas_points)

    def straightness(self) -> dict | None:
        try:
            return straightness(self.curve_col, self.curve_row)
        except SarStereoError:
            return None


@dataclass
class _Kept:
    curve: Curve
    band: object
    ticks: HeightTicksItem
    marker: object
    marker_number: NumberLabelItem
    curve_number: NumberLabelItem

    def items(self) -> list:
        return [self.band, self.ticks, self.marker, self.marker_number, self.curve_number]


@dataclass
class SavedCurves:
    """One table of curves written by :meth:`EpipolarController.write_curves`.

    Attributes:
        table, vertex_table: the GeoPackage tables (lines; vertices).
        name: the layer name to show.
        role: the canvas the curves' points were on (SOURCE: the curves lie in the target image).
        raster: the raster the curves lie in (GDAL name), whose coordinates they are in.
        layer_id: the layer the curves were drawn on (a display copy, or that raster's layer).
        crs: the lines' CRS (invalid for pixel space).
        count: the number of curves.
    """

    table: str
    vertex_table: str
    name: str
    role: Role
    raster: str
    layer_id: str
    crs: QgsCoordinateReferenceSystem
    count: int
    path: str = ""


class EpipolarController(QObject):
    """Computes and draws epipolar curves between a source and a target canvas.

    Signals:
        statusChanged(str, bool): a status text and whether it reports an error.
        curvesChanged(int): the number of kept curves.
    """

    statusChanged = pyqtSignal(str, bool)  # noqa: N815
    curvesChanged = pyqtSignal(int)  # noqa: N815

    def __init__(self, source_canvas, target_canvas, parent=None):
        super().__init__(parent)
        self.canvases = {Role.SOURCE: source_canvas, Role.TARGET: target_canvas}
        self.source_layer = None
        self.target_layer = None
        self.h_min, self.h_max, self.h_step = 0.0, 100.0, 1.0
        self._models: tuple[ImageModel, ImageModel] | None = None
        self._model_error: str | None = None
        #: the last pair's failure where it is a SAR raster sarstereo:sarrpc can give an RPC (else None)
        self.sar_rpc_needed: SarRpcNeededError | None = None
        self._transforms: dict = {}
        self._last_hover: dict[Role, QgsPointXY] = {}
        self._kept: list[_Kept] = []
        self._next_id = 1
        #: the target's sensor model used for the curves instead of its RPC (the tie points' corrected model)
        self._target_model = None
        # live curves: the curve of a source point lies on the target canvas and vice versa
        self._live = {}
        for role in Role:
            canvas = self._other_canvas(role)
            band = make_rubber_band(canvas, LIVE_COLOUR, width=2)
            ticks = HeightTicksItem(canvas, LIVE_COLOUR)
            ticks.setVisible(False)
            self._live[role] = (band, ticks)
        for canvas in self.canvases.values():
            canvas.destinationCrsChanged.connect(self._forget_transforms)
        QgsProject.instance().transformContextChanged.connect(self._forget_transforms)

    def tr(self, text: str) -> str:
        return QCoreApplication.translate("EpipolarController", text)

    # -- configuration ------------------------------------------------------------
    def set_layers(self, source_layer, target_layer) -> bool:
        """Use these raster layers; reads their models now. Returns whether they are usable."""
        self.source_layer = source_layer
        self.target_layer = target_layer
        self._models = None
        self._model_error = None
        self.sar_rpc_needed = None
        self._target_model = None
        self._transforms.clear()
        self._last_hover.clear()
        self.reset_live()
        try:
            self._pair()
        except SarStereoError as err:
            self._status(str(err), error=True)
            return False
        self._status(self.ready_text(), error=False)
        return True

    def set_heights(self, h_min: float, h_max: float, h_step: float) -> bool:
        """Heights of the curves' vertices (m, ellipsoidal); the live curves follow at once."""
        try:
            height_samples(h_min, h_max, h_step)
        except SarStereoError as err:
            self._status(str(err), error=True)
            return False
        self.h_min, self.h_max, self.h_step = float(h_min), float(h_max), float(h_step)
        for role, point in list(self._last_hover.items()):
            self.preview(point, role)
        return True

    def default_heights(self) -> tuple[float, float, float]:
        """The heights both sensor models are valid for, and a step giving about 100 vertices.

        Raises:
            SarStereoError: a layer has no usable RPC, or the two models have no height in common
                (``core.sensor.common_height_range``'s NoOverlapError).
        """
        source, target = self._pair()
        lo, hi = common_height_range(source.rpc, target.rpc)
        lo_r, hi_r = math.ceil(lo), math.floor(hi)
        if hi_r > lo_r:
            lo, hi = float(lo_r), float(hi_r)
        return lo, hi, nice_step(hi - lo, 100)

    @property
    def has_pair(self) -> bool:
        """Whether the current layers are a usable pair (their models are read)."""
        return self._models is not None

    def ready_text(self) -> str:
        return self.tr("Hover over the source image on the map to see its epipolar curve in the target view; "
                       "click to keep it. Shift-click in the target view for the curve back in the source image. "
                       "Esc clears the curves.")

    # -- conversions and the target's model (the tie-point tool uses them) ----------------
    def pair(self) -> tuple[ImageModel, ImageModel]:
        """The (source, target) images' models.

        Raises:
            SarStereoError: no usable pair (the message says why).
        """
        return self._pair()

    def pixel_of(self, point: QgsPointXY, role: Role) -> tuple[float, float]:
        """The pixel (col, row; GDAL convention) of the ``role`` image under ``point`` (map coordinates of the
        ``role`` canvas).

        Raises:
            SarStereoError: no usable pair; QgsCsException: the point cannot be transformed.
        """
        here = self._image(role)
        x, y = self._to_layer(here, self.canvases[role], point)
        col, row = here.display.to_pixel(x, y)
        return float(col), float(row)

    def pixels_to_canvas(self, role: Role, col, row) -> tuple[np.ndarray, np.ndarray]:
        """Map coordinates on the ``role`` canvas of pixels of the ``role`` image (NaN where they have none)."""
        here = self._image(role)
        x, y = here.display.to_display(np.asarray(col, np.float64), np.asarray(row, np.float64))
        return self._to_canvas(here, self.canvases[role], x, y)

    def pixel_to_canvas(self, role: Role, col: float, row: float) -> QgsPointXY | None:
        """:meth:`pixels_to_canvas` of one pixel, as a point (None where it has no display point)."""
        cx, cy = self.pixels_to_canvas(role, [col], [row])
        if not (math.isfinite(cx[0]) and math.isfinite(cy[0])):
            return None
        return QgsPointXY(float(cx[0]), float(cy[0]))

    def curve_of_pixel(self, col: float, row: float, role: Role = Role.SOURCE) -> Curve:
        """The curve of a pixel of the ``role`` image in the other image (not drawn).

        Raises:
            NoCurve: the pixel has none (the text says why); SarStereoError: from core.
        """
        point = self.pixel_to_canvas(role, col, row) or QgsPointXY(math.nan, math.nan)
        return self._curve_of_pixel(float(col), float(row), role, 0, point)

    @property
    def target_model(self):
        """The target's sensor model the curves are computed with: the corrected model set with
        :meth:`set_target_model`, else the target's RPC (None without a usable pair)."""
        if self._target_model is not None:
            return self._target_model
        return self._models[1].rpc if self._models is not None else None

    def set_target_model(self, model) -> None:
        """Compute the curves with this sensor model of the target image (None: its RPC again), e.g. the
        ``core.adjustment.CorrectedModel`` of the tie points' adjustment; the kept and live curves follow."""
        if model is self._target_model:
            return
        self._target_model = model
        self.refresh_curves()

    def refresh_curves(self) -> None:
        """Compute the kept curves and the live ones again (heights or the target's model changed)."""
        for kept in self._kept:
            old = kept.curve
            try:
                curve = self._curve_of_pixel(old.col, old.row, old.role, old.curve_id, old.point)
            except (NoCurve, SarStereoError, QgsCsException):
                continue
            kept.curve = curve
            kept.band.setToGeometry(curve.canvas_geometry())
            kept.ticks.set_ticks(curve.ticks)
            end, outward = self._curve_end(curve)
            kept.curve_number.set_anchor(end, outward)
        for role, point in list(self._last_hover.items()):
            if not self._live or not self._live[role][0].isVisible():
                continue
            band, ticks = self._live[role]
            try:
                curve = self._curve(point, role, 0)
            except (NoCurve, SarStereoError, QgsCsException):
                continue
            band.setToGeometry(curve.canvas_geometry())
            ticks.set_ticks(curve.ticks)

    def _image(self, role: Role) -> ImageModel:
        source, target = self._pair()
        return source if role is Role.SOURCE else target

    # -- the tool's points -------------------------------------------------------------
    def preview(self, point: QgsPointXY, role: Role = Role.SOURCE) -> Curve | None:
        """Draw the live curve of ``point`` (map coordinates of the ``role`` canvas)."""
        if not self._live:  # cleaned up (plugin unloaded)
            return None
        self._last_hover[role] = QgsPointXY(point)
        curve = self._curve_or_status(point, role, 0)
        band, ticks = self._live[role]
        if curve is None:
            band.reset(QgsWkbTypes.GeometryType.LineGeometry)
            band.hide()
            ticks.clear()
            return None
        band.setToGeometry(curve.canvas_geometry())
        band.show()
        ticks.set_ticks(curve.ticks)
        self._status(self._describe(curve), error=False)
        return curve

    def keep(self, point: QgsPointXY, role: Role = Role.SOURCE) -> Curve | None:
        """Compute, draw and keep the curve of ``point``; marks the point."""
        curve = self._curve_or_status(point, role, self._next_id) if self._live else None
        if curve is None:
            return None
        self._next_id += 1
        canvas = self._other_canvas(role)
        band = make_rubber_band(canvas, KEPT_COLOUR, width=3)
        band.setToGeometry(curve.canvas_geometry())
        ticks = HeightTicksItem(canvas, KEPT_COLOUR, rank=curve.curve_id)
        ticks.set_ticks(curve.ticks)
        marker = make_marker(self.canvases[role], curve.point, KEPT_COLOUR)
        number = str(curve.curve_id)
        marker_number = NumberLabelItem(self.canvases[role], KEPT_COLOUR, number, curve.point)
        end, outward = self._curve_end(curve)
        curve_number = NumberLabelItem(canvas, KEPT_COLOUR, number, end, outward)
        self._kept.append(_Kept(curve, band, ticks, marker, marker_number, curve_number))
        self._status(self.tr("Kept curve {id}: {text}").format(id=curve.curve_id, text=self._describe(curve)),
                     error=False)
        self.curvesChanged.emit(len(self._kept))
        return curve

    def clear(self) -> None:
        """Remove every curve, tick, label and marker (Esc)."""
        for kept in self._kept:
            self._remove(*kept.items())
        had = bool(self._kept)
        self._kept.clear()
        self._next_id = 1
        self._last_hover.clear()
        self.reset_live()
        if had:
            self.curvesChanged.emit(0)

    def reset_live(self) -> None:
        """Hide the live curves (the tool was deactivated, the layers changed)."""
        for band, ticks in self._live.values():
            band.reset(QgsWkbTypes.GeometryType.LineGeometry)
            band.hide()
            ticks.clear()

    def set_graphics_visible(self, visible: bool) -> None:
        """Show or hide the kept curves and markers (the dock was put away); hides the live curves."""
        for kept in self._kept:
            kept.band.setVisible(visible)
            kept.ticks.setVisible(visible and bool(kept.ticks.ticks))
            for item in (kept.marker, kept.marker_number, kept.curve_number):
                item.setVisible(visible)
        if not visible:
            self.reset_live()

    @property
    def kept_curves(self) -> list[Curve]:
        return [k.curve for k in self._kept]

    def live_band(self, role: Role = Role.SOURCE):
        """The rubber band of the live curve of a ``role`` point (on the other canvas)."""
        return self._live[role][0]

    def live_ticks(self, role: Role = Role.SOURCE) -> HeightTicksItem:
        return self._live[role][1]

    def kept_graphics(self) -> list[tuple]:
        """(band, ticks item, marker) of each kept curve."""
        return [(k.band, k.ticks, k.marker) for k in self._kept]

    def kept_numbers(self) -> list[tuple[NumberLabelItem, NumberLabelItem]]:
        """(number at the marker, number at the curve) of each kept curve."""
        return [(k.marker_number, k.curve_number) for k in self._kept]

    def canvas_items(self) -> list:
        """Every item this controller put on a canvas scene."""
        items = [item for pair in self._live.values() for item in pair]
        for kept in self._kept:
            items += kept.items()
        return items

    # -- output -------------------------------------------------------------------------
    def write_curves(self, path) -> list[SavedCurves]:
        """Write the kept curves to the GeoPackage ``path`` (replacing it), atomically.

        One line table per image the curves lie in (curves of source points lie in the
        target image, Shift-clicked ones in the source image) and one vertex table beside
        it.  Coordinates: the display of the raster the curves lie in -- for a display copy
        its original raster -- with Z = the vertex's height (m, ellipsoidal).  Nothing is
        written when anything fails.

        Raises:
            SarStereoError: no kept curve, or the file cannot be written (OutputError).
        """
        groups: dict[Role, list[Curve]] = {}
        for curve in self.kept_curves:
            groups.setdefault(curve.role, []).append(curve)
        if not groups:
            raise InputError(self.tr("There are no kept curves to save: click on the source image to keep one."))
        final = Path(path)
        if final.suffix.lower() != ".gpkg":
            final = final.with_name(final.name + ".gpkg")
        saved, used = [], set()
        with atomic_output(final) as tmp:
            for role in (Role.SOURCE, Role.TARGET):
                curves = groups.get(role)
                if not curves:
                    continue
                image = curves[0].image
                mapping = image.sensor_display
                crs = QgsCoordinateReferenceSystem(mapping.crs) if mapping.crs else QgsCoordinateReferenceSystem()
                base = Path(image.sensor).stem if image.is_copy else image.name
                suffix = "" if table_name("curves_in", base) not in used else "_back"  # two images of one name
                item = SavedCurves(table_name("curves_in", base) + suffix, table_name("vertices_in", base) + suffix,
                                   self.tr("Epipolar curves in {name}").format(name=base), role, image.sensor,
                                   image.layer_id, crs, len(curves))
                used.add(item.table)
                lines, vertices = self._curve_tables(curves, mapping, crs, item.name)
                for layer, table in ((lines, item.table), (vertices, item.vertex_table)):
                    self._write_table(layer, tmp, table, first=not saved and table == item.table)
                saved.append(item)
        for item in saved:
            item.path = str(final)
        return saved

    def _curve_tables(self, curves, mapping, crs, name):
        """Memory layers of the curves (LineStringZ) and of their vertices (PointZ) in ``mapping``'s display."""
        authid = f"?crs={crs.authid()}" if crs.isValid() and crs.authid() else ""
        lines = QgsVectorLayer(f"LineStringZ{authid}", name, "memory")
        vertices = QgsVectorLayer(f"PointZ{authid}", name, "memory")
        for layer in (lines, vertices):
            if crs.isValid() and not authid:
                layer.setCrs(crs)
        for layer, names in ((lines, CURVE_FIELDS), (vertices, VERTEX_FIELDS)):
            layer.dataProvider().addAttributes([new_field(n, _FIELD_TYPES.get(n, QVariant.Type.Double)) for n in names])
            layer.updateFields()
        line_features, vertex_features = [], []
        for curve in curves:
            x, y = mapping.to_display(curve.curve_col, curve.curve_row)
            inside = curve.inside if curve.inside is not None else np.ones(curve.heights.shape, bool)
            ok = np.isfinite(x) & np.isfinite(y)
            stats = curve.straightness() or {}
            feature = QgsFeature(lines.fields())
            feature.setGeometry(QgsGeometry(QgsLineString(
                [QgsPoint(float(a), float(b), float(h)) for a, b, h in zip(x[ok], y[ok], curve.heights[ok])])))
            values = [curve.curve_id, curve.col, curve.row, curve.h_min, curve.h_max, curve.h_step]
            values += [stats.get(k) for k in ("lin_rms_px", "lin_max_px", "quad_max_px", "length_px")]
            values = [v if v is None or isinstance(v, int) else float(v) for v in values]
            feature.setAttributes(values + [int(np.sum(~inside))])
            line_features.append(feature)
            for k, h in enumerate(curve.heights):
                vertex = QgsFeature(vertices.fields())
                if ok[k]:
                    vertex.setGeometry(QgsGeometry(QgsPoint(float(x[k]), float(y[k]), float(h))))
                vertex.setAttributes([curve.curve_id, k, float(h), float(curve.curve_col[k]),
                                      float(curve.curve_row[k]), bool(inside[k])])
                vertex_features.append(vertex)
        lines.dataProvider().addFeatures(line_features)
        vertices.dataProvider().addFeatures(vertex_features)
        return lines, vertices

    def _write_table(self, layer, path, table: str, first: bool) -> None:
        options = QgsVectorFileWriter.SaveVectorOptions()
        options.driverName = "GPKG"
        options.layerName = table
        options.fileEncoding = "UTF-8"
        options.actionOnExistingFile = (QgsVectorFileWriter.ActionOnExistingFile.CreateOrOverwriteFile if first
                                        else QgsVectorFileWriter.ActionOnExistingFile.CreateOrOverwriteLayer)
        error, message, _, _ = QgsVectorFileWriter.writeAsVectorFormatV3(
            layer, str(path), QgsProject.instance().transformContext(), options)
        if error != QgsVectorFileWriter.WriterError.NoError:
            raise OutputError(self.tr("Cannot write the table {table} to {path}: {message}").format(
                table=table, path=path, message=message))

    def cleanup(self) -> None:
        """Take everything off the canvases (plugin unload)."""
        self.clear()
        for band, ticks in self._live.values():
            self._remove(band, ticks)
        self._live = {}
        for canvas in self.canvases.values():
            try:
                canvas.destinationCrsChanged.disconnect(self._forget_transforms)
            except (TypeError, RuntimeError):
                pass
        try:
            QgsProject.instance().transformContextChanged.disconnect(self._forget_transforms)
        except (TypeError, RuntimeError):
            pass

    # -- computation ------------------------------------------------------------------
    def _pair(self) -> tuple[ImageModel, ImageModel]:
        """The two images' models (cached; a failure is cached too, as its message)."""
        if self._models is not None:
            return self._models
        if self._model_error is not None:
            raise SarStereoError(self._model_error)
        try:
            if self.source_layer is None or self.target_layer is None:
                raise SarStereoError(self.tr("Choose a source and a target raster layer."))
            if self.source_layer.id() == self.target_layer.id():
                raise SarStereoError(self.tr("The source and the target are the same layer; choose two images."))
            self._models = (ImageModel.for_layer(self.source_layer), ImageModel.for_layer(self.target_layer))
        except SarStereoError as err:
            self._model_error = str(err)
            self.sar_rpc_needed = err if isinstance(err, SarRpcNeededError) else None
            raise
        return self._models

    def _curve_or_status(self, point, role: Role, curve_id: int) -> Curve | None:
        try:
            return self._curve(point, role, curve_id)
        except NoCurve as problem:
            self._status(self.tr("No curve: {detail}").format(detail=str(problem)), error=True)
        except QgsCsException:
            self._status(self.tr("The point cannot be transformed into the layer's coordinate reference system."),
                         error=True)
        except SarStereoError as err:
            self._status(str(err), error=True)
        return None

    def _curve(self, point: QgsPointXY, role: Role, curve_id: int) -> Curve:
        col, row = self.pixel_of(point, role)
        return self._curve_of_pixel(col, row, role, curve_id, QgsPointXY(point))

    def _curve_of_pixel(self, col: float, row: float, role: Role, curve_id: int, point: QgsPointXY) -> Curve:
        source, target = self._pair()
        here, there = (source, target) if role is Role.SOURCE else (target, source)
        here_model, there_model = self._sensor(here), self._sensor(there)
        canvas = self._other_canvas(role)
        curves = compute_epipolar_curves(here_model, there_model, [col], [row], self.h_min, self.h_max, self.h_step,
                                         source_size=(here.display.width, here.display.height))
        if curves.problems[0]:
            raise NoCurve(curves.problems[0])
        ccol, crow = curves.col[0], curves.row[0]
        dx, dy = there.display.to_display(ccol, crow)
        cx, cy = self._to_canvas(there, canvas, dx, dy)
        ok = np.isfinite(cx) & np.isfinite(cy)
        if ok.sum() < 2:
            raise NoCurve(self.tr("the curve does not reach the target image's display"))
        points = [QgsPointXY(float(a), float(b)) for a, b in zip(cx[ok], cy[ok])]
        curve = Curve(curve_id, role, QgsPointXY(point), col, row, curves.heights, ccol, crow, dx, dy, points,
                      self.h_min, self.h_max, self.h_step, QgsCoordinateReferenceSystem(there.crs), there.name,
                      inside=curves.inside[0].copy(), image=there)
        curve.ticks = self._ticks(here_model, there_model, there, canvas, col, row, curves.heights, cx, cy)
        return curve

    def _sensor(self, image: ImageModel):
        """The sensor model of a pair's image: the target's corrected model where one is set."""
        if self._target_model is not None and self._models is not None and image is self._models[1]:
            return self._target_model
        return image.rpc

    def _ticks(self, here_model, there_model, there, canvas, col, row, heights, cx, cy) -> list[Tick]:
        """Candidate marks at round heights (about TICK_CANDIDATES along the curve), each with its label text;
        the ticks item draws those that fit the screen."""
        span = self.h_max - self.h_min
        step = nice_step(span, TICK_CANDIDATES)
        first = math.ceil(self.h_min / step - 1e-9) * step
        count = int(math.floor((self.h_max - first) / step + 1e-9)) + 1
        if count < 1:
            return []
        marks = compute_epipolar_curves(here_model, there_model, [col], [row], first,
                                        first + step * max(count - 1, 1), step, check_validity=False)
        tick_h = marks.heights[:count]
        tx, ty = there.display.to_display(marks.col[0][:count], marks.row[0][:count])
        tx, ty = self._to_canvas(there, canvas, tx, ty)
        good = np.isfinite(cx) & np.isfinite(cy)
        chord = (0.0, 0.0)
        if good.sum() >= 2:
            idx = np.nonzero(good)[0]
            chord = (float(cx[idx[-1]] - cx[idx[0]]), float(cy[idx[-1]] - cy[idx[0]]))
        ticks = []
        for h, px, py in zip(tick_h, tx, ty):
            if not (math.isfinite(px) and math.isfinite(py)):
                continue
            i1 = int(np.clip(np.searchsorted(heights, h, side="right"), 1, heights.size - 1))
            direction = (float(cx[i1] - cx[i1 - 1]), float(cy[i1] - cy[i1 - 1]))
            if not all(math.isfinite(v) for v in direction) or direction == (0.0, 0.0):
                direction = chord
            h = round(float(h), 6)
            ticks.append(Tick(QgsPointXY(float(px), float(py)), direction, f"{h:g} m", h))
        return ticks

    # -- coordinates --------------------------------------------------------------------
    def _transform(self, model: ImageModel, canvas, to_canvas: bool):
        """The layer <-> canvas transform, or None where coordinates pass unchanged."""
        key = (id(canvas), model.layer_id, to_canvas)
        if key not in self._transforms:
            canvas_crs = canvas.mapSettings().destinationCrs()
            transform = None
            if model.crs.isValid() and canvas_crs.isValid():
                src, dst = (model.crs, canvas_crs) if to_canvas else (canvas_crs, model.crs)
                transform = QgsCoordinateTransform(src, dst, QgsProject.instance().transformContext())
                if transform.isShortCircuited():
                    transform = None
            self._transforms[key] = transform
        return self._transforms[key]

    def _to_layer(self, model: ImageModel, canvas, point: QgsPointXY) -> tuple[float, float]:
        transform = self._transform(model, canvas, to_canvas=False)
        if transform is None:
            return point.x(), point.y()
        p = transform.transform(point)
        return p.x(), p.y()

    def _to_canvas(self, model: ImageModel, canvas, x, y) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x, np.float64)
        y = np.asarray(y, np.float64)
        transform = self._transform(model, canvas, to_canvas=True)
        if transform is None:
            return x.copy(), y.copy()
        out_x = np.full(x.shape, np.nan)
        out_y = np.full(y.shape, np.nan)
        for i in np.nonzero(np.isfinite(x) & np.isfinite(y))[0]:
            try:
                p = transform.transform(QgsPointXY(float(x[i]), float(y[i])))
            except QgsCsException:
                continue
            out_x[i], out_y[i] = p.x(), p.y()
        return out_x, out_y

    def _forget_transforms(self, *args) -> None:
        self._transforms.clear()

    # -- helpers ----------------------------------------------------------------------
    @staticmethod
    def _curve_end(curve: Curve) -> tuple[QgsPointXY, tuple[float, float]]:
        """The curve's low-height end (canvas coordinates) and the direction pointing away from the curve."""
        pts = curve.canvas_points
        a, b = pts[0], pts[min(len(pts) - 1, max(1, len(pts) // 10))]
        return QgsPointXY(a), (a.x() - b.x(), a.y() - b.y())

    def _other_canvas(self, role: Role):
        return self.canvases[Role.TARGET if role is Role.SOURCE else Role.SOURCE]

    def _describe(self, curve: Curve) -> str:
        values = {"col": f"{curve.col:.2f}", "row": f"{curve.row:.2f}", "n": curve.heights.size,
                  "h_min": f"{curve.h_min:g}", "h_max": f"{curve.h_max:g}"}
        if curve.role is Role.SOURCE:
            return self.tr("source pixel ({col}, {row}): curve in the target image at {n} heights, "
                           "{h_min}..{h_max} m.").format(**values)
        return self.tr("target pixel ({col}, {row}): curve back in the source image at {n} heights, "
                       "{h_min}..{h_max} m.").format(**values)

    def _status(self, text: str, error: bool) -> None:
        self.statusChanged.emit(text, error)

    @staticmethod
    def _remove(*items) -> None:
        for item in items:
            if item is None:
                continue
            try:
                scene = item.scene()
                if scene is not None:
                    scene.removeItem(item)
            except RuntimeError:  # already deleted with its canvas
                pass
