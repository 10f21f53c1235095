"""Run inside the real QGIS desktop (qgis --code): sarstereo:sgmpointcloud as the toolbox runs it, its outputs
loaded into the project; a screenshot of the map.

Needs SARSTEREO_PAIR (the s2p Pleiades pair folder).  Writes $SARSTEREO_DESKTOP_OUT/pointcloud.json and
pointcloud.png, then quits QGIS.
"""

import json
import os
import traceback

from qgis.core import QgsProject
from qgis.PyQt.QtCore import QTimer
from qgis.PyQt.QtWidgets import QApplication
from qgis.utils import iface

OUT = os.environ["SARSTEREO_DESKTOP_OUT"]
PAIR = os.environ["SARSTEREO_PAIR"]
state = {}


def run():
    try:
        import processing
        from processing.core.Processing import Processing

        Processing.initialize()
        win = iface.mainWindow()
        win.resize(1600, 1000)
        win.move(0, 0)
        params = {"REFERENCE_RASTER": os.path.join(PAIR, "img_01.tif"),
                  "TARGET_RASTER": os.path.join(PAIR, "img_02.tif"),
                  "HEIGHT_MIN": 2260, "HEIGHT_MAX": 2390, "WINDOW": "150,150,700,700", "COST": "census",
                  "DSM_RESOLUTION": 1, "OUTPUT_LAS": os.path.join(OUT, "pc.las"),
                  "OUTPUT_DSM": os.path.join(OUT, "dsm.tif"), "OUTPUT_HEIGHT": os.path.join(OUT, "height.tif")}
        result = processing.runAndLoadResults("sarstereo:sgmpointcloud", params)
        state["results"] = {k: (v if isinstance(v, (int, float, str)) else str(v)) for k, v in result.items()}
        layers = QgsProject.instance().mapLayers().values()
        state["layers"] = sorted([layer.name(), layer.type(), layer.source().split("|")[0]] for layer in layers)
        state["renderers"] = {layer.source().split("|")[0].rsplit("/", 1)[-1]: layer.renderer().type()
                              for layer in layers if layer.type() == 0}
        dsm = next((la for la in layers if la.source() == params["OUTPUT_DSM"]), None)
        if dsm is not None:
            iface.setActiveLayer(dsm)
            iface.mapCanvas().setExtent(dsm.extent())
        for layer in layers:  # the height map is in image geometry (through its RPC): keep the view on the DSM
            if layer.source() == params["OUTPUT_HEIGHT"]:
                QgsProject.instance().layerTreeRoot().findLayer(layer.id()).setItemVisibilityChecked(False)
        iface.mapCanvas().refreshAllLayers()
    except Exception:
        state["error"] = traceback.format_exc()
    QTimer.singleShot(4000, finish)


def finish():
    try:
        screen = QApplication.primaryScreen()
        state["screenshot"] = screen.grabWindow(0, 0, 0, 1600, 1000).save(os.path.join(OUT, "pointcloud.png"))
    except Exception:
        state["error"] = state.get("error", "") + traceback.format_exc()
    with open(os.path.join(OUT, "pointcloud.json"), "w", encoding="utf-8") as fh:
        json.dump(state, fh, indent=1)
    QApplication.instance().quit()


QTimer.singleShot(2500, run)
