"""Run inside the real QGIS desktop (qgis --code): the epipolar tool on the sample scene, and two screenshots.

Loads the scene's optical image and its SAR image (RPC VRTs, named after their files as
QGIS names dropped files; the layer lists sort them, optical_true before sar_rpc),
opens the plugin's "Epipolar curves and tie points" dock in its curves mode and leaves its
layer choice alone, makes the pixel-space display copies, zooms the main map to a truth tie point, hovers and clicks
there and at a second tie point with real mouse events sent to the map canvas, zooms
the dock's canvas to the kept curves, saves them to a GeoPackage, then writes
$SARSTEREO_DESKTOP_OUT/epipolar.json (what it saw), epipolar.png (that view) and
epipolar_full.png (both canvases at full-image zoom), 1600 x 1000 each, and quits
QGIS.  $SARSTEREO_EPIPOLAR_SCENE is the scene folder; $SARSTEREO_EPIPOLAR_DISPLAY is
"pixel" (pixel-space display copies, the default) or "rpc" (QGIS's RPC-warped view).
"""

import json
import math
import os
import traceback
from pathlib import Path

from qgis.core import QgsApplication, QgsCoordinateTransform, QgsPointXY, QgsProject, QgsRectangle
from qgis.PyQt.QtCore import QEvent, QPoint, Qt, QTimer
from qgis.PyQt.QtGui import QMouseEvent
from qgis.PyQt.QtWidgets import QAction, QApplication, QDockWidget
from qgis.utils import iface, plugins

OUT = Path(os.environ["SARSTEREO_DESKTOP_OUT"])
SCENE = Path(os.environ["SARSTEREO_EPIPOLAR_SCENE"])
DISPLAY = os.environ.get("SARSTEREO_EPIPOLAR_DISPLAY", "pixel")
state = {"display": DISPLAY}
ctx = {}


def guarded(func):
    def run():
        try:
            func()
        except Exception:
            state["error"] = state.get("error", "") + traceback.format_exc()
            finish()
    return run


def _rect(widget) -> list[int]:
    """The widget's rectangle in the main window (= screenshot) coordinates: x, y, width, height."""
    top_left = widget.mapTo(iface.mainWindow(), QPoint(0, 0))
    return [top_left.x(), top_left.y(), widget.width(), widget.height()]


@guarded
def set_up():
    from sar_optical_stereo.plugin.epipolar.sar_display import STRETCH_PROPERTY

    win = iface.mainWindow()
    win.resize(1600, 1000)
    win.move(0, 0)
    for dock in win.findChildren(QDockWidget):  # room for the two images
        if dock.objectName() not in ("Layers", "SarStereoEpipolarDock") and dock.isVisible():
            dock.hide()
    # named as QGIS names dropped files (the layer lists sort them: optical_true before sar_rpc)
    optical = iface.addRasterLayer(str(SCENE / "optical_true.vrt"), "optical_true")
    sar = iface.addRasterLayer(str(SCENE / "sar_rpc.vrt"), "sar_rpc")
    state["sar_renderer_before"] = [sar.renderer().contrastEnhancement().minimumValue(),
                                    sar.renderer().contrastEnhancement().maximumValue()]
    action = win.findChild(QAction, "sarstereo_epipolar")
    action.trigger()
    dock = plugins["sar_optical_stereo"].epipolar_dock
    dock.set_mode("curves")  # clicks keep curves (the tie points are desktop_tiepoint_check.py's)
    state["default_source"] = dock.source_combo.currentLayer().name()
    state["default_target"] = dock.target_combo.currentLayer().name()
    state["sar_stretch"] = sar.customProperty(STRETCH_PROPERTY)
    state["optical_stretch"] = optical.customProperty(STRETCH_PROPERTY)
    state["sar_renderer_after"] = [sar.renderer().contrastEnhancement().minimumValue(),
                                   sar.renderer().contrastEnhancement().maximumValue()]
    root = QgsProject.instance().layerTreeRoot()
    if DISPLAY == "pixel":
        copies = dock.make_display_copies()
        state["copies"] = [c.source() for c in copies]
        state["copies_stretch"] = [c.customProperty(STRETCH_PROPERTY) for c in copies]
        for layer in (sar, optical):
            root.findLayer(layer.id()).setItemVisibilityChecked(False)
    else:  # the main map shows the source only
        root.findLayer(optical.id()).setItemVisibilityChecked(False)
    state["profile"] = QgsApplication.qgisSettingsDirPath()
    state["scene_files"] = sorted(p.name for p in SCENE.iterdir())
    layers_dock = win.findChild(QDockWidget, "Layers")
    win.resizeDocks([dock], [780], Qt.Orientation.Horizontal)
    if layers_dock is not None:
        win.resizeDocks([layers_dock], [290], Qt.Orientation.Horizontal)
    # the curves' view as tall as the tie-point panel's minimum leaves it (this check is about the curves; the
    # panel's word-wrapped lines take the height they need since they no longer lie over the table)
    dock.splitter.setSizes([10000, 1])
    ctx.update(win=win, dock=dock, action=action, sar=sar, optical=optical)
    QTimer.singleShot(1500, zoom_to_tie_point)


def _tie_points():
    """The good tie point nearest the SAR image's centre, and a second one about 30 px from it."""
    truth = json.loads((SCENE / "truth.json").read_text())
    size = truth["sar"]["image_size"]
    good = [p for p in truth["tie_points"] if not p["blunder"]]
    first = min(good, key=lambda p: (p["sar_col"] / size[0] - 0.5) ** 2 + (p["sar_row"] / size[1] - 0.5) ** 2)
    second = min((p for p in good if p is not first),
                 key=lambda p: abs(math.hypot(p["sar_col"] - first["sar_col"], p["sar_row"] - first["sar_row"]) - 30))
    return first, second


def _display_point(layer, col, row):
    from sar_optical_stereo.core.io.display import DisplayMapping
    from sar_optical_stereo.processing_provider.layers import gdal_source

    canvas = iface.mapCanvas()
    x, y = DisplayMapping.for_raster(gdal_source(layer)).to_display(col, row)
    point = QgsPointXY(float(x), float(y))
    if layer.crs().isValid() and canvas.mapSettings().destinationCrs().isValid():
        point = QgsCoordinateTransform(layer.crs(), canvas.mapSettings().destinationCrs(),
                                       QgsProject.instance()).transform(point)
    return point


@guarded
def zoom_to_tie_point():
    dock, canvas = ctx["dock"], iface.mapCanvas()
    first, second = _tie_points()
    layer = dock.source_combo.currentLayer()
    points = [_display_point(layer, tp["sar_col"], tp["sar_row"]) for tp in (first, second)]
    extent = layer.extent()  # a window of about a third of the image around the first point
    if layer.crs().isValid() and canvas.mapSettings().destinationCrs().isValid():
        extent = QgsCoordinateTransform(layer.crs(), canvas.mapSettings().destinationCrs(),
                                        QgsProject.instance()).transformBoundingBox(extent)
    half = 0.2 * max(extent.width(), extent.height())
    mid = QgsPointXY(0.5 * (points[0].x() + points[1].x()), 0.5 * (points[0].y() + points[1].y()))
    canvas.setExtent(QgsRectangle(mid.x() - half, mid.y() - half, mid.x() + half, mid.y() + half))
    canvas.refresh()
    ctx.update(points=points, tie_points=[first, second])
    QTimer.singleShot(1500, hover_and_click)


def _send(widget, kind, pos, button, buttons):
    QApplication.sendEvent(widget, QMouseEvent(kind, pos, button, buttons, Qt.KeyboardModifier.NoModifier))


def _screen(canvas, point) -> QPoint:
    p = canvas.getCoordinateTransform().transform(point)
    return QPoint(round(p.x()), round(p.y()))


@guarded
def hover_and_click():
    dock, canvas = ctx["dock"], iface.mapCanvas()
    viewport = canvas.viewport()
    for i, point in enumerate(ctx["points"]):
        pos = _screen(canvas, point)
        _send(viewport, QEvent.Type.MouseMove, pos, Qt.MouseButton.NoButton, Qt.MouseButton.NoButton)
        if i == 0:
            state["live_vertices_after_hover"] = dock.controller.live_band().numberOfVertices()
        _send(viewport, QEvent.Type.MouseButtonPress, pos, Qt.MouseButton.LeftButton, Qt.MouseButton.LeftButton)
        _send(viewport, QEvent.Type.MouseButtonRelease, pos, Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton)
    # the mouse moves on: the live curve follows, the kept ones stay
    _send(viewport, QEvent.Type.MouseMove, _screen(canvas, ctx["points"][0]) + QPoint(-70, 110),
          Qt.MouseButton.NoButton,
          Qt.MouseButton.NoButton)
    kept = dock.controller.kept_curves
    if kept:  # the dock's canvas zoomed to the kept curves
        box = QgsRectangle()
        box.setMinimal()
        for curve in kept:
            for p in curve.canvas_points:
                box.combineExtentWith(p.x(), p.y())
        dock.canvas.setExtent(box.buffered(0.08 * max(box.width(), box.height())))
        dock.canvas.refresh()
    QTimer.singleShot(2000, shot_detail)


def _save():
    dock = ctx["dock"]
    layers = dock.save_curves(str(OUT / "curves.gpkg"))
    root = QgsProject.instance().layerTreeRoot()
    saved = []
    for layer in layers:
        node = root.findLayer(layer.id())
        siblings = node.parent().children()
        below = siblings[siblings.index(node) + 1] if siblings.index(node) + 1 < len(siblings) else None
        saved.append({"name": layer.name(), "crs": layer.crs().authid(), "features": layer.featureCount(),
                      "wkb": int(layer.wkbType()), "source": layer.source(),
                      "in_group": node.parent().name() if node.parent() is not root else "",
                      "above": below.name() if below is not None else None})
    state["saved"] = saved
    state["status_after_save"] = dock.status_text()


def _labels(dock):
    """Per kept curve: its number items' texts, and the drawn height labels with their screen gaps (px)."""
    out = []
    for (_band, ticks, marker), (at_marker, at_curve) in zip(dock.controller.kept_graphics(),
                                                            dock.controller.kept_numbers()):
        shown = ticks.shown_labels()
        gaps = [math.hypot(b.x() - a.x(), b.y() - a.y()) for (_, a), (_, b) in zip(shown, shown[1:])]
        out.append({"labels": [t for t, _ in shown], "gaps_px": gaps, "numbers": [at_marker.text(), at_curve.text()],
                    "number_on_main": at_marker.scene() is iface.mapCanvas().scene(),
                    "marker_on_main": marker.scene() is iface.mapCanvas().scene()})
    return out


@guarded
def shot_detail():
    dock, canvas = ctx["dock"], iface.mapCanvas()
    kept = dock.controller.kept_curves
    graphics = dock.controller.kept_graphics()
    state.update({
        "dock_visible": dock.isVisible(),
        "dock_width": dock.width(),
        "main_canvas_rect": _rect(canvas),
        "target_canvas_rect": _rect(dock.canvas),
        "tool_active": canvas.mapTool() is dock.source_tool,
        "action_checked": ctx["action"].isChecked(),
        "source_layer": dock.source_combo.currentLayer().name(),
        "target_layer": dock.target_combo.currentLayer().name(),
        "heights": [dock.h_min_spin.value(), dock.h_max_spin.value(), dock.h_step_spin.value()],
        "kept_curves": len(kept),
        "kept_vertices": graphics[0][0].numberOfVertices() if graphics else 0,
        "heights_per_curve": int(kept[0].heights.size) if kept else 0,
        "ticks": len(graphics[0][1].shown_ticks()) if graphics else 0,
        "labels": graphics[0][1].labels() if graphics else [],
        "detail": _labels(dock),
        "live_vertices": dock.controller.live_band().numberOfVertices(),
        "status": dock.status_text(),
        "status_error": bool(dock.status_label.property("error")),
        "tie_points": ctx.get("tie_points"),
        "marker_canvas_is_main": bool(graphics) and graphics[0][2].scene() is canvas.scene(),
    })
    state["screenshot"] = _grab("epipolar.png")
    _save()
    # the whole images on both canvases: the labels thin out to what fits
    canvas.setExtent(dock.source_combo.currentLayer().extent())
    canvas.refresh()
    dock.canvas.setExtent(dock.target_combo.currentLayer().extent())
    dock.canvas.refresh()
    QTimer.singleShot(2000, shot_full)


@guarded
def shot_full():
    state["full"] = _labels(ctx["dock"])
    state["screenshot_full"] = _grab("epipolar_full.png")
    finish()


def _grab(name: str) -> bool:
    screen = QApplication.primaryScreen()
    return screen.grabWindow(0, 0, 0, 1600, 1000).save(str(OUT / name))


def finish():
    with open(OUT / "epipolar.json", "w", encoding="utf-8") as fh:
        json.dump(state, fh, indent=1)
    QApplication.instance().quit()


QTimer.singleShot(2500, set_up)
