"""The plugin class QGIS instantiates through ``classFactory``."""

from __future__ import annotations

from qgis.core import Qgis, QgsApplication, QgsMessageLog
from qgis.PyQt.QtCore import QCoreApplication, Qt, QUrl
from qgis.PyQt.QtGui import QDesktopServices, QIcon
from qgis.PyQt.QtWidgets import QAction, QDockWidget, QMenu

from ..core import about
from ..core.dependencies import find_missing, pip_command
from ..processing_provider.algorithms.base import ICON_DIR
from ..processing_provider.provider import SarStereoProvider
from . import i18n

TOOLBAR_OBJECT_NAME = "SarOpticalStereoToolbar"
MENU_OBJECT_NAME = "SarOpticalStereoMenu"
LOG_TAG = "SAR-Optical Stereo"


class SarOpticalStereoPlugin:
    """Registers the Processing provider and the GUI tools.

    Args:
        iface: the ``QgisInterface`` (None under ``qgis_process``).
    """

    def __init__(self, iface):
        self.iface = iface
        self.translator = i18n.install_translator()
        self.provider: SarStereoProvider | None = None
        self.menu: QMenu | None = None
        self.toolbar = None
        self.actions: list[QAction] = []
        self.docks: list[QDockWidget] = []
        self.map_tools: list = []
        self.missing = []
        self.epipolar_action: QAction | None = None
        self.epipolar_dock = None

    def tr(self, text: str) -> str:
        return QCoreApplication.translate("SarOpticalStereoPlugin", text)

    # -- Processing ------------------------------------------------------------------
    def initProcessing(self):  # noqa: N802
        """Register the provider (also called alone by qgis_process)."""
        if self.provider is None:
            self.provider = SarStereoProvider()
            QgsApplication.processingRegistry().addProvider(self.provider)
        if self.iface is None:  # qgis_process: drop GDAL's expected pixel-space message, keep the real ones
            from ..core.io.gdal_messages import install_filtered_handler

            install_filtered_handler()
        self._check_dependencies()

    def _check_dependencies(self) -> None:
        self.missing = find_missing()
        if not self.missing:
            return
        names = ", ".join(d.requirement for d in self.missing)
        text = self.tr(
            "Missing Python packages: {names}. The algorithms that need them are "
            "disabled. Install them into QGIS's Python with: {command}"
        ).format(names=names, command=pip_command(self.missing))
        QgsMessageLog.logMessage(text, LOG_TAG, Qgis.MessageLevel.Warning)
        if self.iface is not None:
            self.iface.messageBar().pushMessage(self.tr("SAR-Optical Stereo"), text, Qgis.MessageLevel.Warning, 0)

    # -- GUI ---------------------------------------------------------------------------
    def initGui(self):  # noqa: N802
        self.initProcessing()
        self.menu = QMenu(self.tr("SAR-Optical Stereo"), self.iface.mainWindow())
        self.menu.setObjectName(MENU_OBJECT_NAME)
        self.menu.setIcon(QIcon(str(ICON_DIR / "sarstereo.svg")))
        self.toolbar = self.iface.addToolBar(self.tr("SAR-Optical Stereo"))
        self.toolbar.setObjectName(TOOLBAR_OBJECT_NAME)

        self.add_action(
            "sarstereo.svg", self.tr("Processing algorithms"), self.show_toolbox,
            self.tr("Show the SAR-Optical Stereo algorithms in the Processing toolbox"),
        )
        self.add_action(
            "check.svg", self.tr("Check installation…"), self.run_check_installation,
            self.tr("Check that numpy, GDAL, PROJ, numba, OpenCV and laspy work in QGIS's Python"),
        )
        self.epipolar_action = self.add_action(
            "epipolar.svg", self.tr("Epipolar curves and tie points"), self.toggle_epipolar,
            self.tr("Show the epipolar curve of the point under the mouse in the other image, and measure tie "
                    "points along it (suggested conjugates, their table and block adjustment)"),
            checkable=True,
        )
        self.menu.addSeparator()
        self.add_action(
            "help.svg", self.tr("Help"), self.show_help, self.tr("Open the user guide"), toolbar=False
        )
        raster_menu = self.iface.rasterMenu()
        if raster_menu is not None and hasattr(raster_menu, "addMenu"):
            raster_menu.addMenu(self.menu)

    def add_action(self, icon: str, text: str, callback, tip: str = "", toolbar: bool = True,
                   checkable: bool = False) -> QAction:
        """Add an action to the plugin's menu (and toolbar); removed again on unload."""
        action = QAction(QIcon(str(ICON_DIR / icon)), text, self.iface.mainWindow())
        action.setObjectName("sarstereo_" + icon.rsplit(".", 1)[0])
        action.setToolTip(tip or text)
        action.setStatusTip(tip or text)
        action.setCheckable(checkable)
        action.triggered.connect(callback)
        self.menu.addAction(action)
        if toolbar:
            self.toolbar.addAction(action)
        self.actions.append(action)
        return action

    def show_toolbox(self):
        dock = self.iface.mainWindow().findChild(QDockWidget, "ProcessingToolbox")
        if dock is not None:
            dock.setVisible(True)
            dock.raise_()

    def run_check_installation(self):
        import processing  # QGIS's own Processing plugin, present in the desktop

        processing.execAlgorithmDialog("sarstereo:checkinstallation", {})

    def show_help(self):
        QDesktopServices.openUrl(QUrl(about.help_url()))

    # -- epipolar curves -----------------------------------------------------------------
    def toggle_epipolar(self, checked: bool) -> None:
        """The action's click: show the dock and use its map tool, or put both away."""
        if checked:
            self._epipolar_dock().bring_up()
        elif self.epipolar_dock is not None:
            self.epipolar_dock.put_away()

    def _epipolar_dock(self):
        """The dock, made on first use (it holds a second map canvas)."""
        if self.epipolar_dock is None:
            from .epipolar.dock import EpipolarDock

            dock = EpipolarDock(self.iface, self.iface.mainWindow())
            dock.source_tool.setAction(self.epipolar_action)
            dock.closed.connect(self._epipolar_closed)
            self.iface.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
            self.docks.append(dock)
            self.map_tools.append(dock.source_tool)
            self.epipolar_dock = dock
        return self.epipolar_dock

    def _epipolar_closed(self) -> None:
        if self.epipolar_action is not None:
            self.epipolar_action.setChecked(False)

    # -- teardown ----------------------------------------------------------------------
    def unload(self):
        canvas = self.iface.mapCanvas() if self.iface is not None else None
        for tool in self.map_tools:
            if canvas is not None and canvas.mapTool() is tool:
                canvas.unsetMapTool(tool)
            if hasattr(tool, "cleanup"):
                tool.cleanup()
        self.map_tools.clear()
        for dock in self.docks:
            if hasattr(dock, "cleanup"):
                dock.cleanup()
            self.iface.removeDockWidget(dock)
            dock.deleteLater()
        self.docks.clear()
        self.epipolar_dock = None
        self.epipolar_action = None
        for action in self.actions:
            if self.toolbar is not None:
                self.toolbar.removeAction(action)
            action.deleteLater()
        self.actions.clear()
        if self.menu is not None:
            raster_menu = self.iface.rasterMenu()
            if raster_menu is not None and hasattr(raster_menu, "removeAction"):
                raster_menu.removeAction(self.menu.menuAction())
            self.menu.deleteLater()
            self.menu = None
        if self.toolbar is not None:
            main_window = self.iface.mainWindow()
            if hasattr(main_window, "removeToolBar"):
                main_window.removeToolBar(self.toolbar)
            self.toolbar.deleteLater()
            self.toolbar = None
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
        i18n.remove_translator(self.translator)
        self.translator = None
