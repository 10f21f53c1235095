"""The "Epipolar curves and tie points" dock: layers, heights, the target view, the tie points, status.

The main map canvas shows the source image and the dock's own canvas the target
image, side by side.  The dock owns the two map tools (one per canvas), the
:class:`~.controller.EpipolarController` (curves) and the
:class:`~..tiepoints.controller.TiePointController` (tie points, their table,
file and adjustment); it only wires widgets to them.

What a click in the source image does is the dock's *click mode*
(:data:`MODE_TIE_POINTS`: start a tie point, its curve and suggested conjugate;
:data:`MODE_CURVES`: keep the point's epipolar curve), remembered in the settings.
The tie-point panel also chooses the heights of the points without h (a DEM layer, else a
constant height that follows the middle of the dock's heights until the user sets it for the
image pair): along the epipolar curve a bias and a height error look alike, so the
adjustment takes no height from the curve.
The keys, on either map: Enter accepts the suggestion, Esc drops the pending point
(or ends the selection, or else clears the kept curves), Del deletes the selected
tie points; a plain click in the target view places the pending point (or moves
the selected one), a Shift-click there draws the curve back in the source image.

It opens with the SAR image (a layer with a SAR sensor model, see
``core.io.stretch.sar_evidence``) as the source and an optical image as the
target, gives the SAR layers it shows a 2-98 % amplitude stretch
(:mod:`.sar_display`), writes pixel-space display copies into the plugin's cache
folder of the QGIS profile (:func:`display_copy_folder`), never next to the
user's rasters, and saves kept curves to a GeoPackage the user picks, added
above the raster they lie in.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from qgis.core import (
    Qgis,
    QgsApplication,
    QgsCoordinateReferenceSystem,
    QgsLineSymbol,
    QgsPalLayerSettings,
    QgsProject,
    QgsRasterLayer,
    QgsSettings,
    QgsTextBufferSettings,
    QgsTextFormat,
    QgsVectorLayer,
    QgsVectorLayerSimpleLabeling,
)
from qgis.gui import QgsDockWidget, QgsDoubleSpinBox, QgsMapCanvas, QgsMapLayerComboBox
from qgis.PyQt.QtCore import QCoreApplication, Qt
from qgis.PyQt.QtGui import QColor, QFont
from qgis.PyQt.QtWidgets import (
    QComboBox,
    QFileDialog,
    QFormLayout,
    QFrame,
    QHBoxLayout,
    QLabel,
    QMessageBox,
    QPushButton,
    QScrollArea,
    QSizePolicy,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from ...core.errors import SarStereoError
from ...core.io.display import write_pixel_space_vrt
from ...processing_provider.qgis_compat import LABEL_PLACEMENT_LINE, LAYER_FILTER_RASTER
from ..tiepoints.controller import TiePointController
from ..tiepoints.panel import TiePointPanel
from .canvas_items import KEPT_COLOUR
from .controller import (
    SENSOR_PROPERTY,
    EpipolarController,
    SarRpcNeededError,
    SavedCurves,
    layer_source,
    read_sensor_rpc,
    sensor_path,
)
from .map_tool import EpipolarMapTool, Role
from .sar_display import apply_sar_stretch, has_sensor_model, is_complex_layer, is_sar_layer

DOCK_OBJECT_NAME = "SarStereoEpipolarDock"
TARGET_CANVAS_OBJECT_NAME = "SarStereoEpipolarTargetCanvas"
_ERROR_STYLE = "QLabel { color: #b00020; }"
#: QgsSettings key of the folder the curves were last saved to
CURVES_FOLDER_SETTING = "sar_optical_stereo/epipolar/curves_folder"
#: QgsSettings keys of the click mode and of the folder of tie point files last used
MODE_SETTING = "sar_optical_stereo/epipolar/click_mode"
TIEPOINTS_FOLDER_SETTING = "sar_optical_stereo/epipolar/tiepoints_folder"
#: the click modes: a click in the source image starts a tie point, or keeps its curve
MODE_TIE_POINTS = "tiepoints"
MODE_CURVES = "curves"
#: the Processing algorithm "Run adjustment" opens
ADJUSTMENT_ALGORITHM = "sarstereo:blockadjustment"
#: the Processing algorithm "Generate its RPC…" opens for a SAR raster without an RPC
SAR_RPC_ALGORITHM = "sarstereo:sarrpc"
_POLARISATION = re.compile(r"[-_](vv|vh|hh|hv)[-_.]", re.IGNORECASE)
#: names of layers (or files) taken for a DEM by default: the heights of the tie points without h
_DEM_NAME = re.compile(r"(^|[^a-z])(dem|dsm|dtm|srtm|elevation|heights?)([^a-z]|$)", re.IGNORECASE)
_DSM_NAME = re.compile(r"(^|[^a-z])dsms?([^a-z]|$)", re.IGNORECASE)
#: the names of height rasters beside the images taken by default (the simulator writes dem.tif)
_DEM_STEMS = ("dsm", "dem", "dtm")
_DEM_SUFFIXES = (".tif", ".tiff", ".vrt")


def display_copy_folder() -> Path:
    """Where display copies are written: ``<QGIS profile>/sar_optical_stereo/display_copies``.

    In the profile (``QgsApplication.qgisSettingsDirPath()``), not in the user's data folders (a
    copy is a view, not data) and not in QGIS's temporary folder, which is deleted when QGIS exits:
    a project saved with display copies still opens with them next time.  Each copy is a small VRT
    that reads the original raster by its absolute path.
    """
    return Path(QgsApplication.qgisSettingsDirPath()) / "sar_optical_stereo" / "display_copies"


def display_copy_name(raster: str, amplitude: bool = False) -> str:
    """The copy's file name: the raster's name and a digest of its full name (two ``image.tif`` in two
    folders get two copies; the same raster always gets the same one)."""
    stem = Path(raster.split(":")[-1] if raster.startswith("GPKG:") else raster).stem or "raster"
    digest = hashlib.sha1(raster.encode("utf-8")).hexdigest()[:10]
    return f"{stem}_{digest}{'_amplitude' if amplitude else ''}_pixelspace.vrt"


class EpipolarDock(QgsDockWidget):
    """The dock; ``source_tool`` is the map tool of the main canvas (the plugin's action sets it)."""

    def __init__(self, iface, parent=None):
        super().__init__(parent)
        self.iface = iface
        self.main_canvas = iface.mapCanvas()
        self.setObjectName(DOCK_OBJECT_NAME)
        self.setWindowTitle(self.tr("Epipolar curves and tie points"))
        self._last_pushed = ""
        self._user_picked = False
        self._making_copies = False
        self._complex_noted: set[str] = set()
        self._cleaned_up = False
        self._height_pair = None  # the image pair the user set the constant height for (None: it follows)
        self._dem_picked = False  # the user chose the DEM (or none): no default DEM any more
        self._build_widgets()

        self.controller = EpipolarController(self.main_canvas, self.canvas, self)
        self.tiepoints = TiePointController(self.controller, self)
        self.panel.height_spin.setValue(self._middle_height())
        self.tiepoints.set_constant_height(self.panel.height_spin.value(), adjust_now=False)
        self.source_tool = EpipolarMapTool(self.main_canvas, Role.SOURCE)
        self.target_tool = EpipolarMapTool(self.canvas, Role.TARGET)
        self.canvas.setMapTool(self.target_tool)

        self.source_tool.hovered.connect(self._source_hovered)
        self.source_tool.clicked.connect(self._source_clicked)
        self.target_tool.hovered.connect(lambda p: self.controller.preview(p, Role.TARGET))
        self.target_tool.clicked.connect(lambda p: self.controller.keep(p, Role.TARGET))
        self.target_tool.placed.connect(self._target_placed)
        for tool in (self.source_tool, self.target_tool):
            tool.escaped.connect(self.clear)
            tool.accepted.connect(self.accept_suggestion)
            tool.deleted.connect(self.delete_selected)
        self.source_tool.deactivated.connect(self.controller.reset_live)
        self.controller.statusChanged.connect(self.show_status)
        self.controller.curvesChanged.connect(self._curves_changed)
        self.tiepoints.statusChanged.connect(self.show_status)
        self.tiepoints.pointsChanged.connect(self._points_changed)
        self.tiepoints.pendingChanged.connect(self._pending_changed)
        self.tiepoints.storeChanged.connect(self.panel.show_path)
        self.panel.enabledToggled.connect(self.tiepoints.set_enabled)
        self.panel.valueEdited.connect(self.tiepoints.edit)
        self.panel.deleteRequested.connect(self.tiepoints.delete)
        self.panel.currentChanged.connect(self.tiepoints.select)
        self.panel.model_combo.currentIndexChanged.connect(
            lambda *_: self.tiepoints.set_model(self.panel.model_combo.currentData()))
        self.panel.method_combo.currentIndexChanged.connect(
            lambda *_: self.tiepoints.set_matching(method=self.panel.method_combo.currentData()))
        self.panel.window_spin.valueChanged.connect(self._window_changed)
        self.panel.dem_combo.layerChanged.connect(self._dem_changed)
        self.panel.dem_combo.activated.connect(self._dem_picked_by_user)
        self.panel.height_spin.valueChanged.connect(self._constant_height_changed)
        self.panel.accept_button.clicked.connect(self.accept_suggestion)
        self.panel.load_button.clicked.connect(lambda: self.load_tie_points())
        self.panel.find_button.clicked.connect(lambda: self.tiepoints.find_automatic())
        self.panel.save_as_button.clicked.connect(lambda: self.save_tie_points_as())
        self.panel.export_button.clicked.connect(lambda: self.export_tie_points())
        self.panel.run_button.clicked.connect(lambda: self.run_adjustment())
        self.mode_combo.currentIndexChanged.connect(self._mode_changed)
        self.target_tool.zoom_on_double_click = self.mode != MODE_TIE_POINTS

        self.source_combo.layerChanged.connect(self._layers_changed)
        self.target_combo.layerChanged.connect(self._layers_changed)
        self.source_combo.activated.connect(self._picked_by_user)
        self.target_combo.activated.connect(self._picked_by_user)
        QgsProject.instance().layersAdded.connect(self._project_layers_added)
        for spin in (self.h_min_spin, self.h_max_spin, self.h_step_spin):
            spin.valueChanged.connect(self._heights_changed)
        self.rpc_range_button.clicked.connect(self.use_rpc_heights)
        self.copies_button.clicked.connect(self.make_display_copies)
        self.save_button.clicked.connect(lambda: self.save_curves())
        self.clear_button.clicked.connect(self.clear)
        self.closed.connect(self._dock_closed)

        self._pick_default_layers()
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
        self.source_combo.setFilters(LAYER_FILTER_RASTER)
        self.source_combo.setToolTip(self.tr("The image shown on the main map: hover over it to see curves"))
        self.target_combo = QgsMapLayerComboBox(body)
        self.target_combo.setFilters(LAYER_FILTER_RASTER)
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
        self.mode_combo = QComboBox(body)
        self.mode_combo.addItem(self.tr("measures a tie point (suggests its conjugate)"), MODE_TIE_POINTS)
        self.mode_combo.addItem(self.tr("keeps its epipolar curve"), MODE_CURVES)
        self.mode_combo.setToolTip(self.tr("What a click in the source image on the main map does"))
        saved = QgsSettings().value(MODE_SETTING, MODE_TIE_POINTS)
        self.mode_combo.setCurrentIndex(max(0, self.mode_combo.findData(saved)))
        form.addRow(self.tr("A click in the source image"), self.mode_combo)
        layout.addLayout(form)

        self.splitter = QSplitter(Qt.Orientation.Vertical, body)
        self.canvas = QgsMapCanvas(self.splitter)
        self.canvas.setObjectName(TARGET_CANVAS_OBJECT_NAME)
        self.canvas.setCanvasColor(QColor(255, 255, 255))
        self.canvas.setMinimumSize(240, 200)
        self.canvas.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.canvas.setToolTip(self.tr("Target image. Drag to pan, wheel to zoom. A click places the pending tie "
                                       "point (or moves the selected one), Shift-click draws the curve back in "
                                       "the source image."))
        self.panel = TiePointPanel(self.splitter)
        self.splitter.addWidget(self.canvas)
        self.splitter.addWidget(self.panel)
        self.splitter.setStretchFactor(0, 3)
        self.splitter.setStretchFactor(1, 1)
        self.splitter.setChildrenCollapsible(False)
        self.splitter.setSizes([680, 320])  # the view first: about two thirds (scaled to the dock's height)
        layout.addWidget(self.splitter, 1)

        buttons = QHBoxLayout()
        self.copies_button = QPushButton(self.tr("Display copies in pixel space"), body)
        self.copies_button.setToolTip(self.tr("Write pixel-space copies (VRT) of both images, load them and use "
                                              "them: both images in their raw geometry, side by side"))
        self.save_button = QPushButton(self.tr("Save curves…"), body)
        self.save_button.setToolTip(self.tr("Save the kept curves to a GeoPackage (lines with their heights as Z, "
                                            "their straightness, and every vertex), in the coordinates of the "
                                            "image they lie in, and add them above that image"))
        self.clear_button = QPushButton(self.tr("Clear"), body)
        self.clear_button.setToolTip(self.tr("Remove every curve (Esc on a canvas does the same)"))
        for button in (self.copies_button, self.save_button, self.clear_button):
            buttons.addWidget(button)
        layout.addLayout(buttons)

        # on a small screen the dock's body scrolls instead of pushing the main window's status bar off the
        # screen; the status line and its button stay under it, always in view
        self.scroll_area = QScrollArea(self)
        self.scroll_area.setWidgetResizable(True)
        self.scroll_area.setFrameShape(QFrame.Shape.NoFrame)
        self.scroll_area.setWidget(body)
        outer = QWidget(self)
        outer_layout = QVBoxLayout(outer)
        outer_layout.setContentsMargins(0, 0, 0, 0)
        outer_layout.setSpacing(2)
        outer_layout.addWidget(self.scroll_area, 1)
        status = QHBoxLayout()
        status.setContentsMargins(4, 0, 4, 4)
        self.status_label = QLabel(outer)
        self.status_label.setWordWrap(True)
        self.status_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.status_label.setMinimumHeight(36)
        self.status_label.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Minimum)
        status.addWidget(self.status_label, 1)
        self.sar_rpc_button = QPushButton(self.tr("Generate its RPC…"), outer)
        self.sar_rpc_button.setToolTip(self.tr("Open SAR RPC from product metadata (sarstereo:sarrpc) with this SAR "
                                               "image, its product metadata and a height range filled in; the SAR "
                                               "image with the RPC it writes is then chosen here"))
        self.sar_rpc_button.setVisible(False)
        self.sar_rpc_button.clicked.connect(lambda: self.open_sar_rpc())
        status.addWidget(self.sar_rpc_button, 0, Qt.AlignmentFlag.AlignTop)
        outer_layout.addLayout(status)
        self.setWidget(outer)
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
        """Show the dock, its curves and tie points, and use its map tool on the main map."""
        self.show()
        self.raise_()
        self.controller.set_graphics_visible(True)
        self.tiepoints.set_graphics_visible(True)
        self.activate_tool()

    def put_away(self) -> None:
        """Hide the dock and its curves and points (kept for the next open), and give the main map its tool
        back."""
        self.deactivate_tool()
        self.controller.set_graphics_visible(False)
        self.tiepoints.set_graphics_visible(False)
        self.hide()

    # -- status -------------------------------------------------------------------------
    def show_status(self, text: str, error: bool = False) -> None:
        self.status_label.setText(text)
        self.status_label.setStyleSheet(_ERROR_STYLE if error else "")
        self.status_label.setProperty("error", bool(error))

    def status_text(self) -> str:
        return self.status_label.text()

    def _push(self, text: str, level=Qgis.MessageLevel.Warning) -> None:
        bar = self.iface.messageBar() if self.iface is not None else None
        if bar is not None:
            bar.pushMessage(self.tr("Epipolar curves"), text, level, 8)

    # -- reactions ------------------------------------------------------------------------
    def _pick_default_layers(self) -> bool:
        """Source: the first SAR image with a sensor model in the Layers panel (else the first SAR image);
        target: the first other image with a sensor model, an optical one first.  Returns whether it changed."""
        root = QgsProject.instance().layerTreeRoot()
        rasters = [node.layer() for node in root.findLayers() if isinstance(node.layer(), QgsRasterLayer)]
        rasters += [layer for layer in QgsProject.instance().mapLayers().values()
                    if isinstance(layer, QgsRasterLayer) and layer not in rasters]
        if not rasters:
            return False
        kinds = {layer.id(): (is_sar_layer(layer), has_sensor_model(layer)) for layer in rasters}

        def first(wanted, exclude=None):
            return next((layer for layer in rasters if (exclude is None or layer.id() != exclude.id())
                         and wanted(*kinds[layer.id()])), None)

        source = (first(lambda sar, model: sar and model) or first(lambda sar, model: sar)
                  or first(lambda sar, model: model) or rasters[0])
        target = (first(lambda sar, model: model and not sar, source) or first(lambda sar, model: model, source)
                  or first(lambda sar, model: True, source))
        changed = False
        for combo, layer in ((self.source_combo, source), (self.target_combo, target)):
            if layer is not None and combo.currentLayer() is not layer:
                combo.blockSignals(True)
                combo.setLayer(layer)
                combo.blockSignals(False)
                changed = True
        return changed

    def _picked_by_user(self, *args) -> None:
        self._user_picked = True

    def _project_layers_added(self, layers) -> None:
        """New rasters: choose the default pair again while the user has not chosen and the pair is unusable; with
        a usable pair, a DEM among them serves the points without h (unless the user chose the DEM)."""
        if self._cleaned_up or self._making_copies or not any(isinstance(x, QgsRasterLayer) for x in layers):
            return
        if self.controller.has_pair:
            self._choose_default_dem()
            return
        if self._user_picked:
            return
        if self._pick_default_layers():
            self._layers_changed()

    def _layers_changed(self, *args) -> None:
        if self._cleaned_up:  # unloaded: the combo boxes may still report the project's layers going
            return
        source, target = self.source_combo.currentLayer(), self.target_combo.currentLayer()
        for layer in (source, target):
            self._show_as_sar(layer)
        self._show_target(target)
        self.panel.dem_combo.setExceptedLayerList([x for x in (source, target) if x is not None])
        ok = self.controller.set_layers(source, target)
        self._show_sar_rpc_offer()
        if ok:
            self._last_pushed = ""
            self.use_rpc_heights()
        self.tiepoints.set_pair()
        if ok:
            self._choose_default_dem()
        if not ok and source is not None and target is not None and source.id() != target.id():
            text = self.status_text()
            if text != self._last_pushed:  # once per distinct problem, not on every signal
                self._push(text)
                self._last_pushed = text

    def _show_sar_rpc_offer(self) -> None:
        """The button under the status for a SAR raster without RPC: use the VRT with its RPC beside it, or open
        sarstereo:sarrpc filled in."""
        need = self.controller.sar_rpc_needed
        self.sar_rpc_button.setVisible(need is not None)
        if need is not None:
            self.sar_rpc_button.setText(self.tr("Use {name}").format(name=need.existing.name) if need.existing
                                        else self.tr("Generate its RPC…"))

    def sar_rpc_parameters(self) -> dict:
        """The parameters "Generate its RPC…" fills in sarstereo:sarrpc for the SAR raster without RPC: its
        product metadata and the raster, the VRT with the RPC and the RPC text beside the raster, and the
        heights: ``dem.tif`` beside the raster, else the tie points' DEM, else the other image's RPC's range."""
        need = self.controller.sar_rpc_needed
        if need is None:
            return {}
        raster = Path(need.raster)
        params = {"SAR_METADATA": str(need.metadata), "SAR_RASTER": str(raster),
                  "OUTPUT_RPC": str(raster.with_name(f"{raster.stem}_sarrpc.txt")),
                  "OUTPUT_RASTER": str(raster.with_name(f"{raster.stem}_rpc.vrt"))}
        match = _POLARISATION.search(raster.name)
        if match and need.metadata.is_dir():  # a SAFE folder: its annotation of the raster's polarisation
            params["POLARISATION"] = match.group(1).upper()
        dem = self.panel.dem_combo.currentLayer()
        beside = raster.with_name("dem.tif")
        if beside.is_file():
            params["DEM"] = str(beside)
        elif dem is not None:
            params["DEM"] = layer_source(dem)
        else:
            other = (self.target_combo if self._combo_of(need) is self.source_combo
                     else self.source_combo).currentLayer()
            try:
                rpc = read_sensor_rpc(sensor_path(other)) if other is not None else None
            except SarStereoError:
                rpc = None
            if rpc is not None:
                params["HEIGHT_MIN"] = float(rpc.height_off - rpc.height_scale)
                params["HEIGHT_MAX"] = float(rpc.height_off + rpc.height_scale)
        return params

    def _combo_of(self, need: SarRpcNeededError):
        """The layer combo box (source or target) showing the SAR raster without RPC."""
        layer = self.source_combo.currentLayer()
        if layer is not None and _same_file(sensor_path(layer), need.raster):
            return self.source_combo
        return self.target_combo

    def open_sar_rpc(self, dialog: bool = True):
        """The button under the status: load the VRT with the RPC beside the SAR raster, or open sarstereo:sarrpc
        filled in (``dialog``; else ``processing.run``); the SAR image with the RPC then takes the raster's place
        in the dock.  Returns the layer chosen (None: none)."""
        need = self.controller.sar_rpc_needed
        if need is None:
            return None
        role_combo = self._combo_of(need)
        if need.existing is not None:
            path = str(need.existing)
        else:
            import processing  # QGIS's Processing plugin

            params = self.sar_rpc_parameters()
            if dialog:
                results = processing.execAlgorithmDialog(SAR_RPC_ALGORITHM, params) or {}
            else:
                results = processing.runAndLoadResults(SAR_RPC_ALGORITHM, params) or {}
            path = results.get("OUTPUT_RASTER") or ""
            if not path or not Path(path).is_file():
                return None  # cancelled or failed: the dialog said why
        layer = next((x for x in QgsProject.instance().mapLayers().values() if isinstance(x, QgsRasterLayer)
                      and _same_file(layer_source(x), path)), None)
        if layer is None:
            layer = QgsRasterLayer(path, Path(path).stem)
            if not layer.isValid():
                self.show_status(self.tr("QGIS cannot open {path}.").format(path=path), error=True)
                return None
            QgsProject.instance().addMapLayer(layer)
        role_combo.setLayer(layer)
        self._user_picked = True
        return layer

    def _show_as_sar(self, layer) -> None:
        """A SAR layer gets its amplitude stretch (once); a complex one a word on how to see it."""
        if not isinstance(layer, QgsRasterLayer):
            return
        apply_sar_stretch(layer)
        if is_complex_layer(layer) and layer.id() not in self._complex_noted and not layer.customProperty(
                SENSOR_PROPERTY):
            self._complex_noted.add(layer.id())
            self._push(self.tr("QGIS does not draw the complex pixels of {name}; \"Display copies in pixel space\" "
                               "shows their amplitude.").format(name=layer.name()), Qgis.MessageLevel.Info)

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
        self.show_status(self.ready_text())
        return True

    def set_heights(self, h_min: float, h_max: float, h_step: float) -> bool:
        for spin, value in ((self.h_min_spin, h_min), (self.h_max_spin, h_max), (self.h_step_spin, h_step)):
            spin.blockSignals(True)
            spin.setValue(value)
            spin.blockSignals(False)
        return self._heights_changed()

    def _heights_changed(self, *args) -> bool:
        ok = self.controller.set_heights(self.h_min_spin.value(), self.h_max_spin.value(),
                                         self.h_step_spin.value())
        if ok:
            self.tiepoints.heights_changed()
            if self._height_pair is None or self._height_pair != self._pair_sensors():
                self._height_pair = None  # not set by the user for this pair: the middle of the heights
                spin = self.panel.height_spin
                spin.blockSignals(True)
                spin.setValue(self._middle_height())
                spin.blockSignals(False)
                self.tiepoints.set_constant_height(spin.value(), report=False)
        return ok

    def _middle_height(self) -> float:
        return 0.5 * (self.h_min_spin.value() + self.h_max_spin.value())

    def _pair_sensors(self):
        """(reference, target) rasters of the sensor models, or None without a usable pair."""
        try:
            source, target = self.controller.pair()
        except SarStereoError:
            return None
        return source.sensor, target.sensor

    def _constant_height_changed(self, value: float) -> None:
        """The user set the constant height: it stays for this image pair (no longer the middle of the heights)."""
        self._height_pair = self._pair_sensors()
        self.tiepoints.set_constant_height(value)

    def _dem_changed(self, layer) -> None:
        """The DEM of the points without h: the layer's GDAL name to the controller (None: no DEM)."""
        if self._cleaned_up:
            return
        source = None
        if layer is not None:
            try:
                source = layer_source(layer)
            except SarStereoError as err:
                self._clear_dem_combo()
                self.tiepoints.set_dem(None)
                self.show_status(self.tr("The DEM is not used: {problem}").format(problem=str(err)), error=True)
                return
        if not self.tiepoints.set_dem(source) and source:
            self._clear_dem_combo()  # the combo shows what is used: no DEM (the status says why)

    def _dem_picked_by_user(self, *args) -> None:
        self._dem_picked = True

    def default_dem_layer(self):
        """The height surface the tie points without h take by default, or None.

        Candidates: single-band, georeferenced raster layers named like a height model (dem, dsm, dtm, srtm...)
        without a sensor model, in the Layers panel's order, then rasters beside one of the images named like
        one (``dsm``, ``dem``, ``dtm``; .tif, .tiff, .vrt), loaded (unchecked) when taken.
        A surface model (a name with "dsm") comes before a terrain model: tie points lie on roofs and trees as
        often as on the ground, and a DEM's ground heights put those too low (the dock warns of it)."""
        pair = [x for x in (self.source_combo.currentLayer(), self.target_combo.currentLayer()) if x is not None]
        excluded = {x.id() for x in pair}
        project = QgsProject.instance()
        candidates = []  # (surface model first, found order, layer or path)
        ordered = [node.layer() for node in project.layerTreeRoot().findLayers()]
        ordered += [x for x in project.mapLayers().values() if x not in ordered]  # not in the tree yet
        for layer in ordered:
            if not isinstance(layer, QgsRasterLayer) or layer.id() in excluded or layer.bandCount() != 1 \
                    or not layer.crs().isValid():
                continue
            try:
                names = f"{layer.name()} {Path(layer_source(layer)).stem}"
            except SarStereoError:
                continue
            if _DEM_NAME.search(names) and not has_sensor_model(layer):
                candidates.append((not _DSM_NAME.search(names), len(candidates), layer))
        for image in pair:
            try:
                folder = Path(sensor_path(image)).parent
            except SarStereoError:
                continue
            for stem in _DEM_STEMS:
                for suffix in _DEM_SUFFIXES:
                    path = folder / f"{stem}{suffix}"
                    if path.is_file():
                        candidates.append((stem != "dsm", len(candidates), path))
        for _, _, found in sorted(candidates, key=lambda c: c[:2]):
            if isinstance(found, QgsRasterLayer):
                return found
            known = next((x for x in project.mapLayers().values() if isinstance(x, QgsRasterLayer)
                          and x.id() not in excluded and _same_file(x.source(), str(found))), None)
            if known is not None:
                return known
            layer = QgsRasterLayer(str(found), found.stem)
            if not layer.isValid() or layer.bandCount() != 1 or not layer.crs().isValid():
                continue
            self._making_copies = True  # no new choice of the image pair for this layer
            try:
                project.addMapLayer(layer, False)
                project.layerTreeRoot().addLayer(layer).setItemVisibilityChecked(False)
            finally:
                self._making_copies = False
            return layer
        return None

    def _choose_default_dem(self) -> None:
        """A DEM for the tie points without h where the user has not chosen one (nor chosen none)."""
        if self._dem_picked or self.panel.dem_combo.currentLayer() is not None:
            return
        layer = self.default_dem_layer()
        if layer is not None:
            self.panel.dem_combo.setLayer(layer)  # _dem_changed hands it to the tie points
            if self.tiepoints.dem is not None:  # what to do first, then which heights are taken
                self.show_status(self.tr("{ready} Points without h take their heights from the DEM {name}.").format(
                    ready=self.ready_text(), name=layer.name()))

    def is_sar_optical_pair(self) -> bool:
        """Whether one image of the pair is SAR and the other not."""
        layers = [self.source_combo.currentLayer(), self.target_combo.currentLayer()]
        if any(x is None for x in layers):
            return False
        return is_sar_layer(layers[0]) != is_sar_layer(layers[1])

    def _heights_warning(self, summary: dict) -> str:
        """The warning under the heights' choice on a SAR-optical pair: points that take the constant height, or
        a terrain model's ground heights ("" where none)."""
        counts = summary.get("heights", {})
        if not self.is_sar_optical_pair():
            return ""
        parts = []
        if counts.get("constant"):
            height = self.tiepoints.height
            parts.append(self.tr("{n} of the points take the constant height ({h} m) on a SAR-optical pair: along "
                                 "the epipolar curve a height error looks like a bias, so those points bias the "
                                 "adjustment. Choose a DEM, or type their h (double-click the h cell).").format(
                n=counts["constant"], h="–" if height is None else f"{height:.1f}"))
        dem = self.panel.dem_combo.currentLayer()
        if counts.get("DEM") and dem is not None and not _DSM_NAME.search(f"{dem.name()} {Path(dem.source()).stem}"):
            parts.append(self.tr("{n} of the points take the ground heights of the DEM {name}: a point on a roof or "
                                 "a tree gets a height too low by the object's height, which biases the adjustment "
                                 "as much; type the h of such points, or choose a surface model (DSM).").format(
                n=counts["DEM"], name=dem.name()))
        return " ".join(parts)

    def _clear_dem_combo(self) -> None:
        combo = self.panel.dem_combo
        combo.blockSignals(True)
        combo.setLayer(None)
        combo.blockSignals(False)

    def set_dem_layer(self, layer) -> bool:
        """Choose the DEM of the points without h (None: none), as the panel's combo box does; returns whether
        it is used."""
        self._dem_picked = True
        self.panel.dem_combo.setLayer(layer)
        return self.tiepoints.dem is not None

    def _curves_changed(self, count: int) -> None:
        self.save_button.setEnabled(count > 0)

    def _dock_closed(self) -> None:
        self.deactivate_tool()
        self.controller.set_graphics_visible(False)
        self.tiepoints.set_graphics_visible(False)

    # -- the click mode and the tie points -------------------------------------------------------
    @property
    def mode(self) -> str:
        return self.mode_combo.currentData()

    def set_mode(self, mode: str) -> None:
        """What a click in the source image does: MODE_TIE_POINTS or MODE_CURVES."""
        self.mode_combo.setCurrentIndex(max(0, self.mode_combo.findData(mode)))

    def _mode_changed(self, *args) -> None:
        QgsSettings().setValue(MODE_SETTING, self.mode)
        if self.mode != MODE_TIE_POINTS:
            self.tiepoints.cancel()
        self.target_tool.zoom_on_double_click = self.mode != MODE_TIE_POINTS
        self.show_status(self.ready_text())

    def ready_text(self) -> str:
        return self.tiepoints.ready_text() if self.mode == MODE_TIE_POINTS else self.controller.ready_text()

    def _source_hovered(self, point) -> None:
        if self.mode == MODE_TIE_POINTS and self.tiepoints.pending is not None:
            return  # the pending point's curve and suggestion stay alone, and so does their status text
        self.controller.preview(point, Role.SOURCE)

    def _source_clicked(self, point) -> None:
        if self.mode == MODE_TIE_POINTS:
            self.controller.reset_live()
            self.panel.select_id(None)
            self.tiepoints.start(point)
        else:
            self.controller.keep(point, Role.SOURCE)

    def _target_placed(self, point) -> None:
        if self.mode == MODE_TIE_POINTS or self.tiepoints.pending is not None or self.tiepoints.selected is not None:
            self.tiepoints.place(point)

    def accept_suggestion(self):
        """Enter or the Accept button: the pending point's suggestion becomes a tie point."""
        return self.tiepoints.accept()

    def delete_selected(self) -> int:
        """Del: delete the tie points selected in the table."""
        return self.tiepoints.delete(self.panel.selected_ids())

    def _window_changed(self, value: int) -> None:
        if value % 2 == 0:  # odd sizes only
            self.panel.window_spin.setValue(value + 1)
            return
        self.tiepoints.set_matching(window=value)

    def _points_changed(self) -> None:
        self.panel.show_points(self.tiepoints.points, self.tiepoints.residuals, self.tiepoints.height_used)
        summary = self.tiepoints.summary()
        self.panel.show_summary(summary)
        self.panel.show_heights_warning(self._heights_warning(summary))
        self.panel.select_id(self.tiepoints.selected)

    def _pending_changed(self) -> None:
        pending = self.tiepoints.pending
        self.panel.accept_button.setEnabled(pending is not None and pending.suggestion is not None)
        if pending is None:
            self.panel.select_id(self.tiepoints.selected)

    def load_tie_points(self, path: str | None = None, confirm: bool = True) -> int:
        """Load tie points (a GeoPackage or CSV file; asked for when ``path`` is None) in the place of the
        table's; returns how many."""
        if path is None:
            folder = QgsSettings().value(TIEPOINTS_FOLDER_SETTING, "") or str(Path.home())
            path, _ = QFileDialog.getOpenFileName(self, self.tr("Load tie points"), folder,
                                                  self.tr("Tie points (*.gpkg *.csv);;GeoPackage (*.gpkg);;"
                                                          "CSV (*.csv)"))
            if not path:
                return 0
        if confirm and self.tiepoints.points and QMessageBox.question(
                self, self.tr("Load tie points"),
                self.tr("The {n} tie points of the table are replaced by those of {path}. Go on?").format(
                    n=len(self.tiepoints.points), path=path)) != QMessageBox.StandardButton.Yes:
            return 0
        QgsSettings().setValue(TIEPOINTS_FOLDER_SETTING, str(Path(path).parent))
        return self.tiepoints.load(path)

    def save_tie_points_as(self, path: str | None = None) -> bool:
        """Write the tie points to another GeoPackage (asked for when ``path`` is None) and go on there."""
        if path is None:
            folder = QgsSettings().value(TIEPOINTS_FOLDER_SETTING, "") or str(Path.home())
            path, _ = QFileDialog.getSaveFileName(self, self.tr("Save tie points as"),
                                                  str(Path(folder) / "tiepoints.gpkg"),
                                                  self.tr("GeoPackage (*.gpkg)"))
            if not path:
                return False
        QgsSettings().setValue(TIEPOINTS_FOLDER_SETTING, str(Path(path).parent))
        return self.tiepoints.save_as(path)

    def export_tie_points(self, path: str | None = None):
        """Export the tie points to a CSV file (asked for when ``path`` is None); returns its path."""
        if path is None:
            folder = QgsSettings().value(TIEPOINTS_FOLDER_SETTING, "") or str(Path.home())
            path, _ = QFileDialog.getSaveFileName(self, self.tr("Export tie points"),
                                                  str(Path(folder) / "tiepoints.csv"), self.tr("CSV (*.csv)"))
            if not path:
                return None
        QgsSettings().setValue(TIEPOINTS_FOLDER_SETTING, str(Path(path).parent))
        return self.tiepoints.export_csv(path)

    def run_adjustment(self, dialog: bool = True, **outputs):
        """Hand the points to ``sarstereo:blockadjustment``: its dialog with the images, the tie point table, the
        model and the heights of the points without h (DEM, HEIGHT) filled in (``dialog``), else
        ``processing.run`` with ``outputs`` added (returns its results)."""
        if not self.tiepoints.points:
            self.show_status(self.tr("There are no tie points to adjust: click a point of the source image "
                                     "first."), error=True)
            return None
        try:
            params = self.tiepoints.adjustment_parameters(**outputs)
        except SarStereoError as err:
            self.show_status(str(err), error=True)
            return None
        import processing  # QGIS's Processing plugin

        if dialog:
            processing.execAlgorithmDialog(ADJUSTMENT_ALGORITHM, params)
            return params
        return processing.run(ADJUSTMENT_ALGORITHM, params)

    # -- buttons -------------------------------------------------------------------------
    def clear(self) -> None:
        """Esc: drop the pending tie point (or end the selection); with neither, clear the kept curves."""
        if self.tiepoints.cancel():
            self.panel.select_id(self.tiepoints.selected)
            return
        self.controller.clear()
        self.show_status(self.ready_text())

    def save_curves(self, path: str | None = None) -> list:
        """Save the kept curves to a GeoPackage (asked for with a file dialog when ``path`` is None) and add
        them to the project, each table above the raster its curves lie in; returns the layers added."""
        if not self.controller.kept_curves:
            self.show_status(self.tr("There are no kept curves to save: click on the source image to keep one."),
                             error=True)
            return []
        if path is None:
            path = self._ask_curves_path()
            if not path:
                return []
        try:
            saved = self.controller.write_curves(path)
            path = saved[0].path
            project = QgsProject.instance()
            stale = [layer.id() for layer in project.mapLayers().values()  # the file was replaced
                     if isinstance(layer, QgsVectorLayer) and layer.providerType() == "ogr"
                     and _same_file(layer.source().split("|")[0], path)]
            if stale:
                project.removeMapLayers(stale)
            layers = [self._add_curve_layer(path, item) for item in saved]
        except SarStereoError as err:
            self.show_status(str(err), error=True)
            self._push(str(err))
            return []
        QgsSettings().setValue(CURVES_FOLDER_SETTING, str(Path(path).parent))
        names = ", ".join(layer.name() for layer in layers)
        text = self.tr("Saved {n} curves to {path} ({names}), in the coordinates of the image they lie in.").format(
            n=sum(item.count for item in saved), path=path, names=names)
        self.show_status(text)
        self._push(text, Qgis.MessageLevel.Success)
        return layers

    def _ask_curves_path(self) -> str:
        folder = QgsSettings().value(CURVES_FOLDER_SETTING, "") or str(Path.home())
        path, _ = QFileDialog.getSaveFileName(self, self.tr("Save epipolar curves"),
                                              str(Path(folder) / "epipolar_curves.gpkg"),
                                              self.tr("GeoPackage (*.gpkg)"))
        return path

    def _add_curve_layer(self, path: str, item: SavedCurves) -> QgsVectorLayer:
        layer = QgsVectorLayer(f"{path}|layername={item.table}", item.name, "ogr")
        if not layer.isValid():
            raise SarStereoError(self.tr("QGIS cannot open the table {table} of {path}.").format(
                table=item.table, path=path))
        _style_curve_layer(layer)
        project = QgsProject.instance()
        anchor = self._raster_node(item)
        if anchor is not None and anchor.layer() is not None and anchor.layer().id() != item.layer_id:
            layer.setName(self.tr("Epipolar curves in {name}").format(name=anchor.layer().name()))
        project.addMapLayer(layer, False)
        if anchor is not None:
            parent = anchor.parent()
            node = parent.insertLayer(parent.children().index(anchor), layer)
            node.setItemVisibilityChecked(anchor.itemVisibilityChecked())
        else:
            project.layerTreeRoot().insertLayer(0, layer)
        return layer

    def _raster_node(self, item: SavedCurves):
        """The Layers-panel node of the raster the curves lie in (not a display copy), else of the layer they
        were drawn on where that is outside the display copies' group, else None."""
        project = QgsProject.instance()
        root = project.layerTreeRoot()
        drawn_on = project.mapLayer(item.layer_id)
        candidates = [drawn_on] + [layer for layer in project.mapLayers().values() if layer is not drawn_on]
        for layer in candidates:
            if not isinstance(layer, QgsRasterLayer) or layer.customProperty(SENSOR_PROPERTY):
                continue
            try:
                same = _same_file(layer_source(layer), item.raster)
            except SarStereoError:
                continue
            node = root.findLayer(layer.id()) if same else None
            if node is not None:
                return node
        group = root.findGroup(self._copies_group_name())
        node = root.findLayer(item.layer_id)
        if node is not None and (group is None or group.findLayer(item.layer_id) is None):
            return node
        return None

    def _copies_group_name(self) -> str:
        return self.tr("Display copies (pixel space)")

    def make_display_copies(self) -> list:
        """Write pixel-space copies of both rasters, load them and use them; returns the two layers."""
        source, target = self.source_combo.currentLayer(), self.target_combo.currentLayer()
        if source is None or target is None:
            self.show_status(self.tr("Choose a source and a target raster layer first."), error=True)
            return []
        self._making_copies = True
        try:
            copies = [self._display_copy(source, visible=True), self._display_copy(target, visible=False)]
        except SarStereoError as err:
            self.show_status(str(err), error=True)
            self._push(str(err))
            return []
        finally:
            self._making_copies = False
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
        read_sensor_rpc(sensor)  # no copy of a raster without RPC: say so now
        raster = layer_source(layer)
        amplitude = is_complex_layer(layer)  # QGIS does not draw complex pixels: the copy shows their modulus
        out = display_copy_folder() / display_copy_name(raster, amplitude)
        project = QgsProject.instance()
        for existing in project.mapLayers().values():
            if (isinstance(existing, QgsRasterLayer) and existing.customProperty(SENSOR_PROPERTY) == sensor
                    and _same_file(layer_source(existing), str(out))):
                return existing  # made before: reuse it
        write_pixel_space_vrt(f"DERIVED_SUBDATASET:AMPLITUDE:{raster}" if amplitude else raster, out)
        copy = QgsRasterLayer(str(out), self.tr("{name} (pixel space)").format(name=layer.name()))
        if not copy.isValid():
            raise SarStereoError(self.tr("QGIS cannot open the display copy {path}.").format(path=out))
        copy.setCustomProperty(SENSOR_PROPERTY, sensor)
        if is_sar_layer(layer):
            apply_sar_stretch(copy, force=True)
        elif layer.renderer() is not None:
            copy.setRenderer(layer.renderer().clone())
        root = project.layerTreeRoot()
        group_name = self._copies_group_name()
        group = root.findGroup(group_name) or root.insertGroup(0, group_name)
        project.addMapLayer(copy, False)
        node = group.addLayer(copy)
        node.setItemVisibilityChecked(visible)
        return copy

    # -- teardown ---------------------------------------------------------------------------
    def cleanup(self) -> None:
        """Unset both tools and take every curve and tie point off the canvases (plugin unload)."""
        self._cleaned_up = True
        self.deactivate_tool()
        self.canvas.unsetMapTool(self.target_tool)
        self.tiepoints.cleanup()
        self.controller.cleanup()
        self.canvas.setLayers([])
        try:
            QgsProject.instance().layersAdded.disconnect(self._project_layers_added)
        except (TypeError, RuntimeError):
            pass


def _same_file(a: str, b: str) -> bool:
    """Whether two GDAL names are the same file (plain paths compared resolved, other names as text)."""
    if a == b:
        return True
    try:
        return os.path.realpath(a) == os.path.realpath(b) and os.path.exists(a)
    except (TypeError, ValueError):
        return False


def _style_curve_layer(layer: QgsVectorLayer) -> None:
    """The kept curves' colour and their numbers as labels, as on the canvases."""
    symbol = QgsLineSymbol.createSimple({"line_color": ",".join(str(v) for v in KEPT_COLOUR.getRgb()[:3]),
                                         "line_width": "0.7", "line_width_unit": "MM"})
    layer.renderer().setSymbol(symbol)
    settings = QgsPalLayerSettings()
    settings.fieldName = "src_id"
    settings.placement = LABEL_PLACEMENT_LINE
    text = QgsTextFormat()
    font = QFont()
    font.setBold(True)
    text.setFont(font)
    text.setSize(10)
    text.setColor(KEPT_COLOUR)
    buffer = QgsTextBufferSettings()
    buffer.setEnabled(True)
    buffer.setSize(1.0)
    buffer.setColor(QColor(255, 255, 255))
    text.setBuffer(buffer)
    settings.setFormat(text)
    layer.setLabeling(QgsVectorLayerSimpleLabeling(settings))
    layer.setLabelsEnabled(True)
