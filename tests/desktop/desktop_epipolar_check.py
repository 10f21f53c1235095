"""Run inside the real QGIS desktop (qgis --code): the epipolar tool on the sample scene, and a screenshot.

Loads the scene's SAR (RPC VRT) and optical image, opens the plugin's "Epipolar curves"
dock, zooms the main map to a truth tie point, hovers and clicks there with real mouse
events sent to the map canvas, zooms the dock's canvas to the kept curve, then writes
$SARSTEREO_DESKTOP_OUT/epipolar.json (what it saw) and epipolar.png (1600 x 1000) and
quits QGIS.  $SARSTEREO_EPIPOLAR_SCENE is the scene folder; $SARSTEREO_EPIPOLAR_DISPLAY
is "pixel" (pixel-space display copies, the default) or "rpc" (QGIS's RPC-warped view).
"""

import json
import os
import traceback
from pathlib import Path

from qgis.core import (
    QgsContrastEnhancement,
    QgsCoordinateTransform,
    QgsPointXY,
    QgsProject,
    QgsRasterMinMaxOrigin,
    QgsRectangle,
)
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


@guarded
def set_up():
    win = iface.mainWindow()
    win.resize(1600, 1000)
    win.move(0, 0)
    for dock in win.findChildren(QDockWidget):  # room for the two images
        if dock.objectName() not in ("Layers", "SarStereoEpipolarDock") and dock.isVisible():
            dock.hide()
    sar = iface.addRasterLayer(str(SCENE / "sar_rpc.vrt"), "SAR (RPC)")
    optical = iface.addRasterLayer(str(SCENE / "optical_true.vrt"), "optical (true RPC)")
    for layer in (sar, optical):  # a 2-98 % stretch: speckled SAR amplitude is dark with min/max
        layer.setContrastEnhancement(QgsContrastEnhancement.StretchToMinimumMaximum,
                                     QgsRasterMinMaxOrigin.CumulativeCut)
    action = win.findChild(QAction, "sarstereo_epipolar")
    action.trigger()
    dock = plugins["sar_optical_stereo"].epipolar_dock
    dock.source_combo.setLayer(sar)
    dock.target_combo.setLayer(optical)
    root = QgsProject.instance().layerTreeRoot()
    if DISPLAY == "pixel":
        dock.make_display_copies()
        for layer in (sar, optical):
            root.findLayer(layer.id()).setItemVisibilityChecked(False)
    else:  # the main map shows the source only
        root.findLayer(optical.id()).setItemVisibilityChecked(False)
    layers_dock = win.findChild(QDockWidget, "Layers")
    win.resizeDocks([dock], [800], Qt.Horizontal)
    if layers_dock is not None:
        win.resizeDocks([layers_dock], [200], Qt.Horizontal)
    ctx.update(win=win, dock=dock, action=action)
    QTimer.singleShot(1500, zoom_to_tie_point)


def _tie_point():
    truth = json.loads((SCENE / "truth.json").read_text())
    size = truth["sar"]["image_size"]
    good = [p for p in truth["tie_points"] if not p["blunder"]]
    return min(good, key=lambda p: (p["sar_col"] / size[0] - 0.5) ** 2 + (p["sar_row"] / size[1] - 0.5) ** 2)


@guarded
def zoom_to_tie_point():
    from sar_optical_stereo.core.io.display import DisplayMapping
    from sar_optical_stereo.plugin.epipolar.controller import layer_path

    dock, canvas = ctx["dock"], iface.mapCanvas()
    tp = _tie_point()
    layer = dock.source_combo.currentLayer()
    x, y = DisplayMapping.for_raster(layer_path(layer)).to_display(tp["sar_col"], tp["sar_row"])
    point = QgsPointXY(float(x), float(y))
    if layer.crs().isValid() and canvas.mapSettings().destinationCrs().isValid():
        point = QgsCoordinateTransform(layer.crs(), canvas.mapSettings().destinationCrs(),
                                       QgsProject.instance()).transform(point)
    extent = layer.extent()  # a window of about a third of the image around the point
    if layer.crs().isValid() and canvas.mapSettings().destinationCrs().isValid():
        extent = QgsCoordinateTransform(layer.crs(), canvas.mapSettings().destinationCrs(),
                                        QgsProject.instance()).transformBoundingBox(extent)
    half = 0.17 * max(extent.width(), extent.height())
    canvas.setExtent(QgsRectangle(point.x() - half, point.y() - half, point.x() + half, point.y() + half))
    canvas.refresh()
    ctx.update(point=point, tie_point=tp)
    QTimer.singleShot(1500, hover_and_click)


def _send(widget, kind, pos, button, buttons):
    QApplication.sendEvent(widget, QMouseEvent(kind, pos, button, buttons, Qt.NoModifier))


@guarded
def hover_and_click():
    dock, canvas = ctx["dock"], iface.mapCanvas()
    centre = canvas.getCoordinateTransform().transform(ctx["point"])
    pos = QPoint(round(centre.x()), round(centre.y()))
    viewport = canvas.viewport()
    _send(viewport, QEvent.MouseMove, pos, Qt.NoButton, Qt.NoButton)
    state["live_vertices_after_hover"] = dock.controller.live_band().numberOfVertices()
    _send(viewport, QEvent.MouseButtonPress, pos, Qt.LeftButton, Qt.LeftButton)
    _send(viewport, QEvent.MouseButtonRelease, pos, Qt.LeftButton, Qt.NoButton)
    # the mouse moves on: the live curve follows, the kept one stays
    _send(viewport, QEvent.MouseMove, pos + QPoint(-60, 150), Qt.NoButton, Qt.NoButton)
    kept = dock.controller.kept_curves
    if kept:
        box = QgsRectangle()
        box.setMinimal()
        for p in kept[-1].canvas_points + dock.controller.live_band().asGeometry().asPolyline():
            box.combineExtentWith(p.x(), p.y())
        margin = 0.25 * max(box.width(), box.height())
        dock.canvas.setExtent(box.buffered(margin))
        dock.canvas.refresh()
    QTimer.singleShot(2000, finish)


def finish():
    try:
        dock, canvas = ctx.get("dock"), iface.mapCanvas()
        if dock is not None:
            kept = dock.controller.kept_curves
            graphics = dock.controller.kept_graphics()
            state.update({
                "dock_visible": dock.isVisible(),
                "dock_width": dock.width(),
                "tool_active": canvas.mapTool() is dock.source_tool,
                "action_checked": ctx["action"].isChecked(),
                "source_layer": dock.source_combo.currentLayer().name(),
                "target_layer": dock.target_combo.currentLayer().name(),
                "heights": [dock.h_min_spin.value(), dock.h_max_spin.value(), dock.h_step_spin.value()],
                "kept_curves": len(kept),
                "kept_vertices": graphics[0][0].numberOfVertices() if graphics else 0,
                "heights_per_curve": int(kept[0].heights.size) if kept else 0,
                "ticks": len(graphics[0][1].ticks) if graphics else 0,
                "labels": graphics[0][1].labels() if graphics else [],
                "live_vertices": dock.controller.live_band().numberOfVertices(),
                "status": dock.status_text(),
                "status_error": bool(dock.status_label.property("error")),
                "tie_point": ctx.get("tie_point"),
                "marker_canvas_is_main": bool(graphics) and graphics[0][2].scene() is canvas.scene(),
            })
        screen = QApplication.primaryScreen()
        pixmap = screen.grabWindow(0, 0, 0, 1600, 1000)
        state["screenshot"] = pixmap.save(str(OUT / "epipolar.png"))
    except Exception:
        state["error"] = state.get("error", "") + traceback.format_exc()
    with open(OUT / "epipolar.json", "w", encoding="utf-8") as fh:
        json.dump(state, fh, indent=1)
    QApplication.instance().quit()


QTimer.singleShot(2500, set_up)
