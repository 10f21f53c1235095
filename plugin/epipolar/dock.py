"""The "Epipolar curves" dock: layer and height choices, the target view, buttons, status.

The main map canvas shows the source image and the dock's own canvas the target
image, side by side.  The dock owns the two map tools (one per canvas) and the
:class:`~.controller.EpipolarController`; it only wires widgets to them.
"""

from __future__ import annotations

import os
from pathlib import Path

from qgis.core import (
    Qgis,
    QgsCoordinateReferenceSystem,
    QgsMapLayerProxyModel,
    QgsProcessingUtils,
    QgsProject,
    QgsRasterLayer,
)
from qgis.gui import QgsDockWidget, QgsDoubleSpinBox, QgsMapCanvas, QgsMapLayerComboBox
from qgis.PyQt.QtCore import QCoreApplication, Qt
from qgis.PyQt.QtGui import QColor
from qgis.PyQt.QtWidgets import (
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from ...core.errors import OutputError, SarStereoError
from ...core.io.display import write_pixel_space_vrt
from ...core.rpc.io import read_raster_rpc
from .controller import SENSOR_PROPERTY, EpipolarController, layer_path, sensor_path
from .map_tool import EpipolarMapTool, Role

DOCK_OBJECT_NAME = "SarStereoEpipolarDock"
TARGET_CANVAS_OBJECT_NAME = "SarStereoEpipolarTargetCanvas"
_ERROR_STYLE = "QLabel { color: #b00020; }"


class EpipolarDock(QgsDockWidget):
    """The dock; ``source_tool`` is the map tool of the main canvas (the plugin's action sets it)."""

    def __init__(self, iface, parent=None):
        super().__init__(parent)
        self.iface = iface
        self.main_canvas = iface.mapCanvas()
        self.setObjectName(DOCK_OBJECT_NAME)
        self.setWindowTitle(self.tr("Epipolar curves"))
        self._last_pushed = ""
        self._build_widgets()

        self.controller = EpipolarController(self.main_canvas, self.canvas, self)
        self.source_tool = EpipolarMapTool(self.main_canvas, Role.SOURCE)
        self.target_tool = EpipolarMapTool(self.canvas, Role.TARGET)
        self.canvas.setMapTool(self.target_tool)

        self.source_tool.hovered.connect(lambda p: self.controller.preview(p, Role.SOURCE))
        self.source_tool.clicked.connect(lambda p: self.controller.keep(p, Role.SOURCE))
        self.target_tool.hovered.connect(lambda p: self.controller.preview(p, Role.TARGET))
        self.target_tool.clicked.connect(lambda p: self.controller.keep(p, Role.TARGET))
        self.source_tool.escaped.connect(self.clear)
        self.target_tool.escaped.connect(self.clear)
        self.source_tool.deactivated.connect(self.controller.reset_live)
        self.controller.statusChanged.connect(self.show_status)
        self.controller.curvesChanged.connect(self._curves_changed)

        self.source_combo.layerChanged.connect(self._layers_changed)
        self.target_combo.layerChanged.connect(self._layers_changed)
        for spin in (self.h_min_spin, self.h_max_spin, self.h_step_spin):
            spin.valueChanged.connect(self._heights_changed)
        self.rpc_range_button.clicked.connect(self.use_rpc_heights)
        self.copies_button.clicked.connect(self.make_display_copies)
        self.save_button.clicked.connect(self.save_curves)
        self.clear_button.clicked.connect(self.clear)
        self.closed.connect(self._dock_closed)

        self._pick_distinct_target()
        self._layers_changed()

    def tr(self, text: str) -> str:
        return QCoreApplication.translate("EpipolarDock", text)

    # -- widgets ------------------------------------------------------------------
    def _build_widgets(self) -> None:
        body = QWidget(self)
        layout = QVBoxLayout(body)
        layout.setContentsMargins(4, 4, 4, 4)
        form = QFormLayout()
        self.source_combo = QgsMapLayerComboBox(body)
        self.source_combo.setFilters(QgsMapLayerProxyModel.RasterLayer)
        self.source_combo.setToolTip(self.tr("The image shown on the main map: hover over it to see curves"))
        self.target_combo = QgsMapLayerComboBox(body)
        self.target_combo.setFilters(QgsMapLayerProxyModel.RasterLayer)
        self.target_combo.setToolTip(self.tr("The image shown in the view below, where the curves are drawn"))
        form.addRow(self.tr("Source image (main map)"), self.source_combo)
        form.addRow(self.tr("Target image (view below)"), self.target_combo)

        heights = QHBoxLayout()
        self.h_min_spin = self._height_spin(body, self.tr("Lowest height of the curves, m above the WGS84 ellipsoid"))
        self.h_max_spin = self._height_spin(body, self.tr("Highest height of the curves, m above the WGS84 ellipsoid"))
        self.h_step_spin = self._height_spin(body, self.tr("Height step between the curves' vertices, m"))
        self.h_step_spin.setRange(0.01, 10000.0)
        self.h_min_spin.setValue(0.0)
        self.h_max_spin.setValue(100.0)
        self.h_step_spin.setValue(1.0)
        for label, spin in ((self.tr("min"), self.h_min_spin), (self.tr("max"), self.h_max_spin),
                            (self.tr("step"), self.h_step_spin)):
            heights.addWidget(QLabel(label, body))
            heights.addWidget(spin, 1)
        self.rpc_range_button = QPushButton(self.tr("RPC range"), body)
        self.rpc_range_button.setToolTip(self.tr("Use the heights both RPCs are valid for"))
        heights.addWidget(self.rpc_range_button)
        form.addRow(self.tr("Heights (m, ellipsoidal)"), heights)
        layout.addLayout(form)

        self.canvas = QgsMapCanvas(body)
        self.canvas.setObjectName(TARGET_CANVAS_OBJECT_NAME)
        self.canvas.setCanvasColor(QColor(255, 255, 255))
        self.canvas.setMinimumSize(240, 200)
        self.canvas.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Expanding)
        self.canvas.setToolTip(self.tr("Target image. Drag to pan, wheel to zoom, Shift-click for the curve "
                                       "back in the source image."))
        layout.addWidget(self.canvas, 1)

        buttons = QHBoxLayout()
        self.copies_button = QPushButton(self.tr("Display copies in pixel space"), body)
        self.copies_button.setToolTip(self.tr("Write pixel-space copies (VRT) of both images, load them and use "
                                              "them: both images in their raw geometry, side by side"))
        self.save_button = QPushButton(self.tr("Save curves to layer"), body)
        self.save_button.setToolTip(self.tr("Add the kept curves as a line layer, with their straightness"))
        self.clear_button = QPushButton(self.tr("Clear"), body)
        self.clear_button.setToolTip(self.tr("Remove every curve (Esc on a canvas does the same)"))
        for button in (self.copies_button, self.save_button, self.clear_button):
            buttons.addWidget(button)
        layout.addLayout(buttons)

        self.status_label = QLabel(body)
        self.status_label.setWordWrap(True)
        self.status_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.status_label.setMinimumHeight(36)
        layout.addWidget(self.status_label)
        self.setWidget(body)
        self.save_button.setEnabled(False)

    @staticmethod
    def _height_spin(parent, tip: str) -> QgsDoubleSpinBox:
        spin = QgsDoubleSpinBox(parent)
        spin.setRange(-1000.0, 10000.0)
        spin.setDecimals(2)
        spin.setSingleStep(1.0)
        spin.setShowClearButton(False)
        spin.setToolTip(tip)
        return spin

    # -- the map tool ------------------------------------------------------------------
    def activate_tool(self) -> None:
        self.main_canvas.setMapTool(self.source_tool)

    def deactivate_tool(self) -> None:
        if self.main_canvas.mapTool() is self.source_tool:
            self.main_canvas.unsetMapTool(self.source_tool)

    def bring_up(self) -> None:
        """Show the dock and its curves, and use its map tool on the main map."""
        self.show()
        self.raise_()
        self.controller.set_graphics_visible(True)
        self.activate_tool()

    def put_away(self) -> None:
        """Hide the dock and its curves (kept for the next open), and give the main map its tool back."""
        self.deactivate_tool()
        self.controller.set_graphics_visible(False)
        self.hide()

    # -- status -------------------------------------------------------------------------
    def show_status(self, text: str, error: bool = False) -> None:
        self.status_label.setText(text)
        self.status_label.setStyleSheet(_ERROR_STYLE if error else "")
        self.status_label.setProperty("error", bool(error))

    def status_text(self) -> str:
        return self.status_label.text()

    def _push(self, text: str, level=Qgis.Warning) -> None:
        bar = self.iface.messageBar() if self.iface is not None else None
        if bar is not None:
            bar.pushMessage(self.tr("Epipolar curves"), text, level, 8)

    # -- reactions ------------------------------------------------------------------------
    def _pick_distinct_target(self) -> None:
        source, target = self.source_combo.currentLayer(), self.target_combo.currentLayer()
        if source is None or target is None or source.id() != target.id():
            return
        for layer in QgsProject.instance().mapLayers().values():
            if isinstance(layer, QgsRasterLayer) and layer.id() != source.id():
                self.target_combo.setLayer(layer)
                return

    def _layers_changed(self, *args) -> None:
        source, target = self.source_combo.currentLayer(), self.target_combo.currentLayer()
        self._show_target(target)
        ok = self.controller.set_layers(source, target)
        if ok:
            self._last_pushed = ""
            self.use_rpc_heights()
        elif source is not None and target is not None and source.id() != target.id():
            text = self.status_text()
            if text != self._last_pushed:  # once per distinct problem, not on every signal
                self._push(text)
                self._last_pushed = text

    def _show_target(self, layer) -> None:
        self.canvas.setLayers([layer] if layer is not None else [])
        if layer is None:
            self.canvas.refresh()
            return
        self.canvas.setDestinationCrs(layer.crs() if layer.crs().isValid() else QgsCoordinateReferenceSystem())
        self.canvas.setExtent(layer.extent())
        self.canvas.refresh()

    def use_rpc_heights(self) -> bool:
        """Set the heights to the range both RPCs are valid for (with a step giving ~100 vertices)."""
        try:
            h_min, h_max, h_step = self.controller.default_heights()
        except (SarStereoError, ValueError) as err:
            self.show_status(str(err), error=True)
            return False
        self.set_heights(h_min, h_max, h_step)
        self.show_status(self.controller.ready_text())
        return True

    def set_heights(self, h_min: float, h_max: float, h_step: float) -> bool:
        for spin, value in ((self.h_min_spin, h_min), (self.h_max_spin, h_max), (self.h_step_spin, h_step)):
            spin.blockSignals(True)
            spin.setValue(value)
            spin.blockSignals(False)
        return self._heights_changed()

    def _heights_changed(self, *args) -> bool:
        return self.controller.set_heights(self.h_min_spin.value(), self.h_max_spin.value(),
                                           self.h_step_spin.value())

    def _curves_changed(self, count: int) -> None:
        self.save_button.setEnabled(count > 0)

    def _dock_closed(self) -> None:
        self.deactivate_tool()
        self.controller.set_graphics_visible(False)

    # -- buttons -------------------------------------------------------------------------
    def clear(self) -> None:
        self.controller.clear()
        self.show_status(self.controller.ready_text())

    def save_curves(self) -> list:
        """Add the kept curves to the project as line layers; returns the layers."""
        layers = self.controller.curve_layers()
        if not layers:
            self.show_status(self.tr("There are no kept curves to save: click on the source image to keep one."),
                             error=True)
            return []
        for layer in layers:
            QgsProject.instance().addMapLayer(layer)
        names = ", ".join(layer.name() for layer in layers)
        text = self.tr("Saved {n} curves to {names}.").format(n=len(self.controller.kept_curves), names=names)
        self.show_status(text)
        self._push(text, Qgis.Success)
        return layers

    def make_display_copies(self) -> list:
        """Write pixel-space copies of both rasters, load them and use them; returns the two layers."""
        source, target = self.source_combo.currentLayer(), self.target_combo.currentLayer()
        if source is None or target is None:
            self.show_status(self.tr("Choose a source and a target raster layer first."), error=True)
            return []
        try:
            copies = [self._display_copy(source, visible=True), self._display_copy(target, visible=False)]
        except SarStereoError as err:
            self.show_status(str(err), error=True)
            self._push(str(err))
            return []
        for combo, layer in zip((self.source_combo, self.target_combo), copies):
            combo.blockSignals(True)
            combo.setLayer(layer)
            combo.blockSignals(False)
        self._layers_changed()
        self.main_canvas.setExtent(copies[0].extent())
        self.main_canvas.refresh()
        return copies

    def _display_copy(self, layer, visible: bool):
        if layer.customProperty(SENSOR_PROPERTY):
            return layer  # already a display copy
        sensor = sensor_path(layer)
        read_raster_rpc(sensor)  # no copy of a raster without RPC: say so now
        raster = layer_path(layer)
        out = self._write_copy(raster)
        project = QgsProject.instance()
        for existing in project.mapLayers().values():
            if (isinstance(existing, QgsRasterLayer) and existing.customProperty(SENSOR_PROPERTY) == sensor
                    and os.path.realpath(layer_path(existing)) == os.path.realpath(out)):
                return existing
        copy = QgsRasterLayer(str(out), self.tr("{name} (pixel space)").format(name=layer.name()))
        if not copy.isValid():
            raise SarStereoError(self.tr("QGIS cannot open the display copy {path}.").format(path=out))
        copy.setCustomProperty(SENSOR_PROPERTY, sensor)
        if layer.renderer() is not None:
            copy.setRenderer(layer.renderer().clone())
        root = project.layerTreeRoot()
        group_name = self.tr("Display copies (pixel space)")
        group = root.findGroup(group_name) or root.insertGroup(0, group_name)
        project.addMapLayer(copy, False)
        node = group.addLayer(copy)
        node.setItemVisibilityChecked(visible)
        return copy

    @staticmethod
    def _write_copy(raster: str) -> Path:
        """Next to the raster where its folder is writable, else in the user's QGIS temporary folder."""
        name = Path(raster).stem + "_pixelspace.vrt"
        beside = Path(raster).resolve().parent / name
        if os.access(beside.parent, os.W_OK):
            try:
                return write_pixel_space_vrt(raster, beside)
            except (OutputError, OSError):
                pass
        return write_pixel_space_vrt(raster, Path(QgsProcessingUtils.tempFolder()) / name)

    # -- teardown ---------------------------------------------------------------------------
    def cleanup(self) -> None:
        """Unset both tools and take every curve off the canvases (plugin unload)."""
        self.deactivate_tool()
        self.canvas.unsetMapTool(self.target_tool)
        self.controller.cleanup()
        self.canvas.setLayers([])
