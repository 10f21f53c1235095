"""Run inside the real QGIS desktop (qgis --code): the tie-point tool on the sample scene, and a screenshot.

Loads the scene's SAR image (sar_rpc.vrt, the reference) and its optical image with the delivered, biased RPC
(optical.tif), opens the plugin's "Epipolar curves and tie points" dock in its tie-point mode, makes the
pixel-space display copies (both images in their raw geometry, side by side), chooses the scene's dem.tif
(loaded as a layer off the Layers panel) as the DEM of the points without h, zooms the main map to six truth
tie points near the SAR image's centre and measures them with real mouse and key events sent to the two map
canvases: four placed by hand in the optical view at their truth pixels after the suggestion appeared, each
with its truth height typed into the table's h cell (as from LiDAR), one accepted as suggested with Enter (no
h: the DEM's height), and the sixth left pending with its suggestion on the screen.  Then it writes
$SARSTEREO_DESKTOP_OUT/tiepoint.json (what it saw) and tiepoint.png (the window, 1600 x 1000), and quits
QGIS.  $SARSTEREO_TIEPOINT_SCENE is the scene folder.
"""

import json
import math
import os
import time
import traceback
from pathlib import Path

from qgis.core import QgsPointXY, QgsProject, QgsRasterLayer, QgsRectangle
from qgis.PyQt.QtCore import QEvent, QPoint, Qt, QTimer
from qgis.PyQt.QtGui import QKeyEvent, QMouseEvent
from qgis.PyQt.QtWidgets import QAction, QApplication, QDockWidget
from qgis.utils import iface, plugins

OUT = Path(os.environ["SARSTEREO_DESKTOP_OUT"])
SCENE = Path(os.environ["SARSTEREO_TIEPOINT_SCENE"])
state = {}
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
    top_left = widget.mapTo(iface.mainWindow(), QPoint(0, 0))
    return [top_left.x(), top_left.y(), widget.width(), widget.height()]


@guarded
def set_up():
    win = iface.mainWindow()
    win.resize(1600, 1000)
    win.move(0, 0)
    for dock in win.findChildren(QDockWidget):  # room for the two images and the table
        if dock.objectName() != "SarStereoEpipolarDock" and dock.isVisible():
            dock.hide()
    optical = iface.addRasterLayer(str(SCENE / "optical.tif"), "optical")
    sar = iface.addRasterLayer(str(SCENE / "sar_rpc.vrt"), "sar_rpc")
    action = win.findChild(QAction, "sarstereo_epipolar")
    action.trigger()
    dock = plugins["sar_optical_stereo"].epipolar_dock
    dock.set_mode("tiepoints")
    copies = dock.make_display_copies()
    root = QgsProject.instance().layerTreeRoot()
    for layer in (sar, optical):
        root.findLayer(layer.id()).setItemVisibilityChecked(False)
    dem = QgsRasterLayer(str(SCENE / "dem.tif"), "dem")
    QgsProject.instance().addMapLayer(dem, False)  # a layer of the project, not drawn on the maps
    state["dem_used"] = dock.set_dem_layer(dem)
    win.resizeDocks([dock], [900], Qt.Orientation.Horizontal)
    dock.splitter.setSizes([340, 360])  # the table: five rows, its summary and the heights of points without h
    state.update(source_layer=dock.source_combo.currentLayer().name(),
                 target_layer=dock.target_combo.currentLayer().name(), copies=[c.source() for c in copies],
                 store=str(dock.tiepoints.store.path) if dock.tiepoints.store else None)
    ctx.update(win=win, dock=dock, action=action)
    QTimer.singleShot(1500, zoom)


def _tie_points():
    """Six good truth tie points: the one nearest the SAR image's centre and its five nearest neighbours."""
    truth = json.loads((SCENE / "truth.json").read_text())
    width, height = truth["sar"]["image_size"]
    good = [p for p in truth["tie_points"] if not p["blunder"]]
    centre = min(good, key=lambda p: math.hypot(p["sar_col"] - 0.5 * width, p["sar_row"] - 0.5 * height))
    return sorted(good, key=lambda p: math.hypot(p["sar_col"] - centre["sar_col"],
                                                 p["sar_row"] - centre["sar_row"]))[:6]


def _display(layer, col, row) -> QgsPointXY:
    from sar_optical_stereo.core.io.display import DisplayMapping
    from sar_optical_stereo.processing_provider.layers import gdal_source

    x, y = DisplayMapping.for_raster(gdal_source(layer)).to_display(col, row)
    return QgsPointXY(float(x), float(y))  # display copies: pixel space, the canvases' coordinates


def _box(points, margin):
    box = QgsRectangle()
    box.setMinimal()
    for p in points:
        box.combineExtentWith(p.x(), p.y())
    return box.buffered(margin * max(box.width(), box.height()))


@guarded
def zoom():
    dock = ctx["dock"]
    points = _tie_points()
    src, tgt = dock.source_combo.currentLayer(), dock.target_combo.currentLayer()
    sar_points = [_display(src, p["sar_col"], p["sar_row"]) for p in points]
    optical_points = [_display(tgt, p["opt_col"], p["opt_row"]) for p in points]
    iface.mapCanvas().setExtent(_box(sar_points, 0.25))
    iface.mapCanvas().refresh()
    dock.canvas.setExtent(_box(optical_points, 0.2))
    dock.canvas.refresh()
    ctx.update(points=points, sar_points=sar_points, optical_points=optical_points)
    QTimer.singleShot(1500, measure)


def _click(canvas, point):
    p = canvas.getCoordinateTransform().transform(point)
    pos = QPoint(round(p.x()), round(p.y()))
    viewport = canvas.viewport()
    QApplication.sendEvent(viewport, QMouseEvent(QEvent.Type.MouseMove, pos, Qt.MouseButton.NoButton,
                                                 Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier))
    QApplication.sendEvent(viewport, QMouseEvent(QEvent.Type.MouseButtonPress, pos, Qt.MouseButton.LeftButton,
                                                 Qt.MouseButton.LeftButton,
                                                 Qt.KeyboardModifier.NoModifier))
    QApplication.sendEvent(viewport, QMouseEvent(QEvent.Type.MouseButtonRelease, pos, Qt.MouseButton.LeftButton,
                                                 Qt.MouseButton.NoButton,
                                                 Qt.KeyboardModifier.NoModifier))


def _key(canvas, which):
    canvas.setFocus()
    QApplication.sendEvent(canvas, QKeyEvent(QEvent.Type.KeyPress, which, Qt.KeyboardModifier.NoModifier))
    QApplication.sendEvent(canvas, QKeyEvent(QEvent.Type.KeyRelease, which, Qt.KeyboardModifier.NoModifier))


@guarded
def measure():
    dock, canvas = ctx["dock"], iface.mapCanvas()
    tp = dock.tiepoints
    clicks = []
    for i, (sar_point, optical_point) in enumerate(zip(ctx["sar_points"], ctx["optical_points"])):
        started = time.perf_counter()
        _click(canvas, sar_point)
        click_ms = 1000.0 * (time.perf_counter() - started)  # how long the click held the GUI thread
        while tp.suggester.busy and time.perf_counter() - started < 60:  # the answer comes from the worker
            QApplication.processEvents()
            time.sleep(0.005)
        clicks.append({"click_ms": click_ms,
                       "answer_ms": 1000.0 * (time.perf_counter() - started),
                       "suggestion_ms": tp.pending.suggestion_ms if tp.pending is not None else None,
                       "suggested": tp.pending is not None and tp.pending.suggestion is not None})
        if i < 4:  # the suggestion is off: the user clicks the right pixel in the optical view ...
            _click(dock.canvas, optical_point)
            _type_height(dock, i, ctx["points"][i]["h"])  # ... and types its known height
        elif i == 4:  # accepted as suggested
            _key(canvas, Qt.Key.Key_Return)
        # the sixth stays pending, its suggestion on the screen
    s = tp.pending.suggestion if tp.pending is not None else None
    state.update(clicks=clicks, points=len(tp.points), placed=[p.placed for p in tp.points],
                 pending=tp.pending is not None, suggestion=[s.col, s.row, s.score] if s is not None else None)
    QTimer.singleShot(2500, shot)


def _type_height(dock, row, h):
    from sar_optical_stereo.plugin.tiepoints.panel import COLUMN

    dock.panel.table.item(row, COLUMN["h"]).setText(f"{h:.2f}")  # what the cell's editor commits


@guarded
def shot():
    from sar_optical_stereo.plugin.epipolar.map_tool import Role

    dock, canvas = ctx["dock"], iface.mapCanvas()
    tp = dock.tiepoints
    table = dock.panel.table
    state.update({
        "dock_visible": dock.isVisible(), "dock_width": dock.width(),
        "main_canvas_rect": _rect(canvas), "target_canvas_rect": _rect(dock.canvas),
        "table_rect": _rect(table), "summary_rect": _rect(dock.panel.summary_label),
        "tool_active": canvas.mapTool() is dock.source_tool,
        "table_rows": table.rowCount(),
        "table": [[table.item(r, c).text() if table.item(r, c) else "" for c in range(table.columnCount())]
                  for r in range(table.rowCount())],
        "headers": [table.horizontalHeaderItem(c).text() for c in range(table.columnCount())],
        "summary": dock.panel.summary_label.text(),
        "path_label": dock.panel.path_label.text(),
        "status": dock.status_text(), "status_error": bool(dock.status_label.property("error")),
        "arrows_target": len(tp.points_item(Role.TARGET).arrows()),
        "arrows_source": len(tp.points_item(Role.SOURCE).arrows()),
        "legend_target": tp.points_item(Role.TARGET).legend_text(),
        "suggestion_visible": tp.suggestion_item().isVisible(), "suggestion_text": tp.suggestion_item().text(),
        "rejected": tp.summary().get("rejected"), "model": tp.model,
        "dem_combo": dock.panel.dem_combo.currentText(), "constant_height": dock.panel.height_spin.value(),
        "heights_rect": _rect(dock.panel.heights_label), "dem_rect": _rect(dock.panel.dem_combo),
        "height_sources": [str(x) for x in tp.result.height_sources] if tp.result is not None else None,
        "bias_at_centre": list(tp.result.bias_at_centre()) if tp.result is not None else None,
        "truth_bias": [json.loads((SCENE / "truth.json").read_text())["bias"][k] for k in ("col_px", "row_px")],
        "on_disk": _rows_on_disk(tp.store.path) if tp.store else None,
        # image pixels per screen pixel of the two views (both layers in pixel space): a click's resolution
        "px_per_screen_px": [iface.mapCanvas().mapUnitsPerPixel(), dock.canvas.mapUnitsPerPixel()],
    })
    state["screenshot"] = _grab("tiepoint.png")
    finish()


def _rows_on_disk(path) -> int:
    import sqlite3

    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        return db.execute("SELECT count(*) FROM tie_points").fetchone()[0]


def _grab(name: str) -> bool:
    return QApplication.primaryScreen().grabWindow(0, 0, 0, 1600, 1000).save(str(OUT / name))


def finish():
    with open(OUT / "tiepoint.json", "w", encoding="utf-8") as fh:
        json.dump(state, fh, indent=1)
    QApplication.instance().quit()


QTimer.singleShot(2500, set_up)
