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

Shift-clicks on the target canvas run the same chain the other way round.  The
sensor models, display mappings and coordinate transforms are cached per layer
pair, so a mouse move costs one curve computation.  Errors of ``core``
(:class:`SarStereoError`) become status messages, never tracebacks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsFeature,
    QgsField,
    QgsGeometry,
    QgsPointXY,
    QgsProject,
    QgsProviderRegistry,
    QgsVectorLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QCoreApplication, QObject, QVariant, pyqtSignal

from ...core.epipolar import compute_epipolar_curves, height_samples, straightness
from ...core.errors import SarStereoError
from ...core.io.display import DisplayMapping, sensor_raster
from ...core.rpc.io import read_raster_rpc
from .canvas_items import KEPT_COLOUR, LIVE_COLOUR, HeightTicksItem, Tick, make_marker, make_rubber_band
from .map_tool import Role

#: layer custom property naming the raster that holds a display copy's sensor model (RPC)
SENSOR_PROPERTY = "sarstereo/sensor_raster"
#: the fields of the saved curve layers, in order
CURVE_FIELDS = ("src_id", "src_col", "src_row", "h_min", "h_max", "h_step",
                "lin_rms_px", "lin_max_px", "quad_max_px", "length_px")
_NICE_STEPS = (0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000)


def layer_path(layer) -> str:
    """The file a raster layer reads (its URI's path, without provider options)."""
    parts = QgsProviderRegistry.instance().decodeUri(layer.providerType(), layer.source())
    return str(parts.get("path") or layer.source())


def sensor_path(layer) -> str:
    """The raster whose RPC is the layer's sensor model (the original raster for a display copy)."""
    value = layer.customProperty(SENSOR_PROPERTY)
    return str(value) if value else sensor_raster(layer_path(layer))


def nice_step(span: float, max_count: float) -> float:
    """The smallest step of 1/2/5 x 10^k that cuts ``span`` into at most ``max_count`` pieces."""
    for step in _NICE_STEPS:
        if span / step <= max_count + 1e-9:
            return float(step)
    return float(_NICE_STEPS[-1])


def label_step(span: float, tick_step: float, max_count: float = 5) -> float:
    """Labels on every k-th tick (k = 1, 2, 5, 10...), at most about ``max_count`` of them."""
    for k in (1, 2, 5, 10, 20, 50, 100):
        if span / (k * tick_step) <= max_count + 1e-9:
            return k * tick_step
    return 100 * tick_step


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

    @classmethod
    def for_layer(cls, layer) -> ImageModel:
        path = layer_path(layer)
        sensor = sensor_path(layer)
        rpc = read_raster_rpc(sensor)
        display = DisplayMapping.for_raster(path)
        return cls(layer.id(), layer.name(), path, sensor, rpc, display, QgsCoordinateReferenceSystem(layer.crs()))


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
        crs: the other layer's CRS (the curve layer's CRS when saved).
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
    ticks: list[Tick] = field(default_factory=list)

    def canvas_geometry(self) -> QgsGeometry:
        return QgsGeometry.fromPolylineXY(self.canvas_points)

    def display_geometry(self) -> QgsGeometry:
        ok = np.isfinite(self.x) & np.isfinite(self.y)
        return QgsGeometry.fromPolylineXY([QgsPointXY(float(a), float(b)) for a, b in zip(self.x[ok], self.y[ok])])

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
        self._transforms: dict = {}
        self._last_hover: dict[Role, QgsPointXY] = {}
        self._kept: list[_Kept] = []
        self._next_id = 1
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
        """The heights both RPCs are valid for, and a step giving about 100 vertices.

        Raises:
            SarStereoError: a layer has no usable RPC.
            ValueError: the RPCs' height ranges do not overlap (the message says so).
        """
        source, target = self._pair()
        lo = max(source.rpc.height_range[0], target.rpc.height_range[0])
        hi = min(source.rpc.height_range[1], target.rpc.height_range[1])
        if not hi > lo:
            raise ValueError(self.tr(
                "The height ranges of the two RPCs do not overlap ({a} and {b}); "
                "the curves can only be computed where both are valid."
            ).format(a="{:g}..{:g} m".format(*source.rpc.height_range),
                     b="{:g}..{:g} m".format(*target.rpc.height_range)))
        lo_r, hi_r = math.ceil(lo), math.floor(hi)
        if hi_r > lo_r:
            lo, hi = float(lo_r), float(hi_r)
        return lo, hi, nice_step(hi - lo, 100)

    def ready_text(self) -> str:
        return self.tr("Hover over the source image on the map to see its epipolar curve in the target view; "
                       "click to keep it. Shift-click in the target view for the curve back in the source image. "
                       "Esc clears the curves.")

    # -- the tool's points -------------------------------------------------------------
    def preview(self, point: QgsPointXY, role: Role = Role.SOURCE) -> Curve | None:
        """Draw the live curve of ``point`` (map coordinates of the ``role`` canvas)."""
        if not self._live:  # cleaned up (plugin unloaded)
            return None
        self._last_hover[role] = QgsPointXY(point)
        curve = self._curve_or_status(point, role, 0)
        band, ticks = self._live[role]
        if curve is None:
            band.reset(QgsWkbTypes.LineGeometry)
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
        ticks = HeightTicksItem(canvas, KEPT_COLOUR)
        ticks.set_ticks(curve.ticks)
        marker = make_marker(self.canvases[role], curve.point, KEPT_COLOUR)
        self._kept.append(_Kept(curve, band, ticks, marker))
        self._status(self.tr("Kept curve {id}: {text}").format(id=curve.curve_id, text=self._describe(curve)),
                     error=False)
        self.curvesChanged.emit(len(self._kept))
        return curve

    def clear(self) -> None:
        """Remove every curve, tick, label and marker (Esc)."""
        for kept in self._kept:
            self._remove(kept.band, kept.ticks, kept.marker)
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
            band.reset(QgsWkbTypes.LineGeometry)
            band.hide()
            ticks.clear()

    def set_graphics_visible(self, visible: bool) -> None:
        """Show or hide the kept curves and markers (the dock was put away); hides the live curves."""
        for kept in self._kept:
            kept.band.setVisible(visible)
            kept.ticks.setVisible(visible and bool(kept.ticks.ticks))
            kept.marker.setVisible(visible)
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

    def canvas_items(self) -> list:
        """Every item this controller put on a canvas scene."""
        items = [item for pair in self._live.values() for item in pair]
        for kept in self._kept:
            items += [kept.band, kept.ticks, kept.marker]
        return items

    # -- output -------------------------------------------------------------------------
    def curve_layers(self) -> list[QgsVectorLayer]:
        """The kept curves as line memory layers (one per image they lie in), with straightness fields.

        Not added to the project; the caller does that.
        """
        groups: dict[Role, list[Curve]] = {}
        for curve in self.kept_curves:
            groups.setdefault(curve.role, []).append(curve)
        layers = []
        for role in (Role.SOURCE, Role.TARGET):
            curves = groups.get(role)
            if not curves:
                continue
            name = self.tr("Epipolar curves in {name}").format(name=curves[0].layer_name)
            layer = QgsVectorLayer("LineString", name, "memory")
            layer.setCrs(curves[0].crs)
            provider = layer.dataProvider()
            provider.addAttributes([QgsField("src_id", QVariant.Int)]
                                   + [QgsField(n, QVariant.Double) for n in CURVE_FIELDS[1:]])
            layer.updateFields()
            features = []
            for curve in curves:
                stats = curve.straightness() or {}
                feature = QgsFeature(layer.fields())
                feature.setGeometry(curve.display_geometry())
                values = [curve.curve_id, curve.col, curve.row, curve.h_min, curve.h_max, curve.h_step]
                values += [stats.get(k) for k in ("lin_rms_px", "lin_max_px", "quad_max_px", "length_px")]
                feature.setAttributes([v if v is None or isinstance(v, int) else float(v) for v in values])
                features.append(feature)
            provider.addFeatures(features)
            layer.updateExtents()
            layers.append(layer)
        return layers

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
        source, target = self._pair()
        here, there = (source, target) if role is Role.SOURCE else (target, source)
        canvas = self._other_canvas(role)
        x, y = self._to_layer(here, self.canvases[role], point)
        col, row = here.display.to_pixel(x, y)
        col, row = float(col), float(row)
        curves = compute_epipolar_curves(here.rpc, there.rpc, [col], [row], self.h_min, self.h_max, self.h_step,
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
                      self.h_min, self.h_max, self.h_step, QgsCoordinateReferenceSystem(there.crs), there.name)
        curve.ticks = self._ticks(here, there, canvas, col, row, curves.heights, cx, cy)
        return curve

    def _ticks(self, here, there, canvas, col, row, heights, cx, cy) -> list[Tick]:
        """Marks at round heights (about 10 along the curve), labels at about 5 of them."""
        span = self.h_max - self.h_min
        step = nice_step(span, 10)
        every = label_step(span, step)
        first = math.ceil(self.h_min / step - 1e-9) * step
        count = int(math.floor((self.h_max - first) / step + 1e-9)) + 1
        if count < 1:
            return []
        marks = compute_epipolar_curves(here.rpc, there.rpc, [col], [row], first, first + step * max(count - 1, 1),
                                        step, check_validity=False)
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
            ratio = h / every
            label = f"{h:g} m" if abs(ratio - round(ratio)) < 1e-6 else ""
            ticks.append(Tick(QgsPointXY(float(px), float(py)), direction, label, float(h)))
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
