"""Run inside the real QGIS desktop (qgis --code): inspect the plugin, take a screenshot.

Writes $SARSTEREO_DESKTOP_OUT/plugin.json and plugin.png, then quits QGIS.
"""

import json
import os
import traceback

from qgis.core import QgsApplication
from qgis.PyQt.QtCore import QTimer
from qgis.PyQt.QtWidgets import QApplication, QDockWidget, QMenu, QToolBar
from qgis.utils import active_plugins, iface

OUT = os.environ["SARSTEREO_DESKTOP_OUT"]
state = {}


def inspect():
    try:
        win = iface.mainWindow()
        win.resize(1600, 1000)
        win.move(0, 0)
        toolbar = win.findChild(QToolBar, "SarOpticalStereoToolbar")
        menu = win.findChild(QMenu, "SarOpticalStereoMenu")
        raster_titles = [a.text() for a in iface.rasterMenu().actions()]
        provider = QgsApplication.processingRegistry().providerById("sarstereo")
        state.update({
            "active_plugins": list(active_plugins),
            "toolbar": toolbar is not None and toolbar.isVisible(),
            "toolbar_actions": [a.text() for a in toolbar.actions()] if toolbar else [],
            "menu_in_raster_menu": menu is not None and menu.menuAction().text() in raster_titles,
            "menu_actions": [a.text() for a in menu.actions() if not a.isSeparator()] if menu else [],
            "provider": provider.name() if provider else None,
            "algorithms": sorted(a.id() for a in provider.algorithms()) if provider else [],
        })
        toolbox = win.findChild(QDockWidget, "ProcessingToolbox")
        if toolbox is not None:
            toolbox.setVisible(True)
        bar = win.menuBar()
        corner = bar.actionGeometry(iface.rasterMenu().menuAction()).bottomLeft()
        iface.rasterMenu().popup(bar.mapToGlobal(corner))
        QTimer.singleShot(500, open_submenu)
    except Exception:
        state["error"] = traceback.format_exc()
        finish()


def open_submenu():
    try:
        raster = iface.rasterMenu()
        menu = iface.mainWindow().findChild(QMenu, "SarOpticalStereoMenu")
        if menu is not None:
            raster.setActiveAction(menu.menuAction())
            menu.popup(raster.mapToGlobal(raster.actionGeometry(menu.menuAction()).topRight()))
    except Exception:
        state["error"] = traceback.format_exc()
    QTimer.singleShot(700, finish)


def finish():
    try:
        screen = QApplication.primaryScreen()
        pixmap = screen.grabWindow(0, 0, 0, 1600, 1000)
        state["screenshot"] = pixmap.save(os.path.join(OUT, "plugin.png"))
    except Exception:
        state["error"] = state.get("error", "") + traceback.format_exc()
    with open(os.path.join(OUT, "plugin.json"), "w", encoding="utf-8") as fh:
        json.dump(state, fh, indent=1)
    QApplication.instance().quit()


QTimer.singleShot(2500, inspect)
