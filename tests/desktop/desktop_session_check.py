"""Run inside the real QGIS desktop (qgis --code): a first session with the sample scene, in pictures.

$SARSTEREO_SESSION_SCENE is a folder with the small scene's sar.tif, sar.json, dem.tif, optical.tif and
tiepoints.csv (no sar_rpc.vrt).  On a 1600 x 1000 screen with the Processing toolbox open, the script

1. loads sar.tif (no RPC) and optical.tif and opens the "Epipolar curves and tie points" dock: the dock's advice
   and its "Generate its RPC…" button (session_sar_rpc_offer.png);
2. runs SAR RPC generation as the button fills it in (processing.runAndLoadResults, the dialog's way), loads five
   tie points without h: the DEM beside the images gives their heights, the "h used" column says so, and the
   warning about ground heights (session_heights_dem.png);
3. types the first point's h and chooses no DEM: the constant height and its warning (session_heights_constant.png);
4. opens the model's dialog (session_model_dialog.png) and the SAR RPC generation dialog as the dock's button
   fills it in, its help panel ending with the parameter table (session_sarrpc_dialog.png).

It writes $SARSTEREO_DESKTOP_OUT/session.json (what it saw) and quits QGIS.
"""

import json
import os
import traceback
from pathlib import Path

from qgis.core import QgsProject
from qgis.PyQt.QtCore import QPoint, Qt, QTimer
from qgis.PyQt.QtWidgets import QAction, QApplication, QDockWidget, QLabel
from qgis.utils import iface, plugins

OUT = Path(os.environ["SARSTEREO_DESKTOP_OUT"])
SCENE = Path(os.environ["SARSTEREO_SESSION_SCENE"])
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
    """The widget's rectangle on the screen (x, y, width, height)."""
    top_left = widget.mapToGlobal(QPoint(0, 0))
    return [top_left.x(), top_left.y(), widget.width(), widget.height()]


def _grab(name: str) -> bool:
    return QApplication.primaryScreen().grabWindow(0, 0, 0, 1600, 1000).save(str(OUT / name))


def _window() -> dict:
    win = iface.mainWindow()
    frame = win.frameGeometry()
    bar = win.statusBar()
    return {"window": [frame.x(), frame.y(), frame.width(), frame.height()], "status_bar": _rect(bar),
            "status_bar_visible": bar.isVisible()}


@guarded
def set_up():
    win = iface.mainWindow()
    win.resize(1600, 1000)  # the screen's size (no window manager under xvfb to maximise it)
    win.move(0, 0)
    toolbox = win.findChild(QDockWidget, "ProcessingToolbox")
    if toolbox is not None:
        toolbox.show()
    iface.addRasterLayer(str(SCENE / "optical.tif"), "optical")
    iface.addRasterLayer(str(SCENE / "sar.tif"), "sar")
    win.findChild(QAction, "sarstereo_epipolar").trigger()
    dock = plugins["sar_optical_stereo"].epipolar_dock
    dock.set_mode("tiepoints")
    win.resizeDocks([dock], [820], Qt.Orientation.Horizontal)
    ctx.update(win=win, dock=dock)
    QTimer.singleShot(2000, offer)


@guarded
def offer():
    dock = ctx["dock"]
    state["offer"] = {"status": dock.status_text(), "status_error": bool(dock.status_label.property("error")),
                      "button": dock.sar_rpc_button.text(), "button_visible": dock.sar_rpc_button.isVisible(),
                      "button_rect": _rect(dock.sar_rpc_button), "status_rect": _rect(dock.status_label),
                      "parameters": dock.sar_rpc_parameters(), "toolbox_visible": bool(
                          ctx["win"].findChild(QDockWidget, "ProcessingToolbox")
                          and ctx["win"].findChild(QDockWidget, "ProcessingToolbox").isVisible()),
                      "dock_min_height": dock.minimumSizeHint().height(), **_window()}
    state["offer"]["screenshot"] = _grab("session_sar_rpc_offer.png")
    layer = dock.open_sar_rpc(dialog=False)  # what the button's dialog runs, with the same parameters
    state["sar_rpc_layer"] = layer.source() if layer is not None else None
    toolbox = ctx["win"].findChild(QDockWidget, "ProcessingToolbox")
    if toolbox is not None:  # room for the table now
        toolbox.hide()
    ctx["win"].resizeDocks([dock], [900], Qt.Orientation.Vertical)
    dock.splitter.setSizes([300, 420])
    QTimer.singleShot(1500, heights)


def _table(dock) -> dict:
    panel, table = dock.panel, dock.panel.table
    header = [table.horizontalHeaderItem(c).text() for c in range(table.columnCount())]
    rows = [[table.item(r, c).text() if table.item(r, c) else "" for c in range(table.columnCount())]
            for r in range(table.rowCount())]
    viewport = table.viewport()
    cells = []
    for r in range(table.rowCount()):
        rect = table.visualItemRect(table.item(r, header.index("h (m)")))
        top_left = viewport.mapToGlobal(rect.topLeft())
        cells.append([top_left.x(), top_left.y(), rect.width(), rect.height()])
    used = header.index("h used (m)")
    metrics = table.fontMetrics()
    fits = all(metrics.horizontalAdvance(row[used]) < table.columnWidth(used) for row in rows)
    return {"header": header, "rows": rows, "h_used_fits": fits, "h_cells": cells, "table_rect": _rect(table),
            "viewport_rect": _rect(viewport), "summary": panel.summary_label.text(),
            "summary_rect": _rect(panel.summary_label), "warning": panel.heights_warning.text(),
            "warning_visible": panel.heights_warning.isVisible(), "warning_rect": _rect(panel.heights_warning),
            "dem_combo": panel.dem_combo.currentText(), "status": dock.status_text()}


@guarded
def heights():
    dock = ctx["dock"]
    state["pair"] = [dock.source_combo.currentLayer().name(), dock.target_combo.currentLayer().name()]
    state["has_pair"] = dock.controller.has_pair
    rows = (SCENE / "tiepoints.csv").read_text().splitlines()[1:6]
    path = OUT / "five_without_h.csv"
    path.write_text("id,ref_col,ref_row,tgt_col,tgt_row\n" + "\n".join(",".join(r.split(",")[:5]) for r in rows)
                    + "\n")
    dock.load_tie_points(str(path), confirm=False)
    QTimer.singleShot(1500, shoot_dem)


@guarded
def shoot_dem():
    dock = ctx["dock"]
    state["dem"] = {**_table(dock), **_window()}
    state["dem"]["screenshot"] = _grab("session_heights_dem.png")
    table = dock.panel.table
    header = [table.horizontalHeaderItem(c).text() for c in range(table.columnCount())]
    table.item(0, header.index("h (m)")).setText("566.0")  # as typed into the cell
    dock.set_dem_layer(None)
    QTimer.singleShot(1500, shoot_constant)


@guarded
def shoot_constant():
    dock = ctx["dock"]
    state["constant"] = {**_table(dock), **_window()}
    state["constant"]["screenshot"] = _grab("session_heights_constant.png")
    import processing

    dialog = processing.createAlgorithmDialog("sarstereo:sar_optical_stereo", {})
    dialog.show()
    ctx["dialog"] = dialog
    QTimer.singleShot(2000, shoot_model)


@guarded
def shoot_model():
    dialog = ctx["dialog"]
    labels = [w.text() for w in dialog.findChildren(QLabel) if w.isVisible() and w.text()]
    state["model"] = {"title": dialog.windowTitle(), "labels": labels,
                      "screenshot": dialog.grab().save(str(OUT / "session_model_dialog.png"))}
    wrappers = getattr(dialog.mainWidget(), "wrappers", {})
    values = {}
    for name, wrapper in wrappers.items():
        try:
            value = wrapper.parameterValue() if hasattr(wrapper, "parameterValue") else wrapper.value()
        except Exception as err:
            value = f"<{err}>"
        values[name] = str(value) if value is not None else None
    state["model"]["values"] = values
    dialog.close()
    import processing

    # the dialog "Generate its RPC…" opens, with the parameters it filled in for sar.tif
    sarrpc = processing.createAlgorithmDialog("sarstereo:sarrpc", state["offer"]["parameters"])
    sarrpc.resize(1100, 700)
    sarrpc.show()
    ctx["sarrpc"] = sarrpc
    QTimer.singleShot(2000, shoot_sarrpc)


@guarded
def shoot_sarrpc():
    dialog = ctx["sarrpc"]
    state["sarrpc"] = {"title": dialog.windowTitle(), "help": dialog.algorithm().shortHelpString()[-300:],
                       "screenshot": dialog.grab().save(str(OUT / "session_sarrpc_dialog.png"))}
    dialog.close()
    finish()


def finish():
    state["layers"] = [layer.name() for layer in QgsProject.instance().mapLayers().values()]
    with open(OUT / "session.json", "w", encoding="utf-8") as fh:
        json.dump(state, fh, indent=1, default=str)
    QApplication.instance().quit()


QTimer.singleShot(2500, set_up)
