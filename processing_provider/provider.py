"""The Processing provider ``sarstereo``: our algorithms plus the shipped models."""

from __future__ import annotations

from pathlib import Path

from qgis.core import Qgis, QgsMessageLog, QgsProcessingModelAlgorithm, QgsProcessingProvider
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon

from ..core import about
from .algorithms import algorithm_classes
from .algorithms.base import ICON_DIR

MODELS_DIR = Path(__file__).resolve().parent / "models"


def model_title(name: str) -> str:
    """The name the toolbox and the dialog show for a shipped model (its id keeps the file's model_name)."""
    titles = {"sar_optical_stereo": QCoreApplication.translate(
        "SarStereoProvider", "SAR-optical stereo: point cloud from a SAR and an optical image")}
    return titles.get(name, name)


class ShippedModel(QgsProcessingModelAlgorithm):
    """A model file of the plugin, shown under a readable name; its id (``sarstereo:<model_name>``) is the
    file's, so scripts and the README keep working."""

    def __init__(self, path: str | Path | None = None):
        super().__init__()
        self._path = str(path) if path else ""
        self.loaded = bool(self._path) and self.fromFile(self._path)

    def displayName(self):  # noqa: N802
        return model_title(self.name())

    def createInstance(self):  # noqa: N802
        return ShippedModel(self._path)

    def helpUrl(self):  # noqa: N802
        return about.help_page_url(self.name())


class SarStereoProvider(QgsProcessingProvider):
    """Provider ``sarstereo``.

    Args:
        models_dir: folder of ``*.model3`` graphical models to offer as algorithms
            (default: ``processing_provider/models``).
    """

    def __init__(self, models_dir: str | Path | None = None):
        super().__init__()
        self._models_dir = Path(models_dir) if models_dir else MODELS_DIR
        self.model_errors: list[str] = []

    def id(self):
        return "sarstereo"

    def name(self):
        return QCoreApplication.translate("SarStereoProvider", "SAR-Optical Stereo")

    def longName(self):  # noqa: N802
        return QCoreApplication.translate(
            "SarStereoProvider", "SAR-Optical Stereo {version}"
        ).format(version=about.version())

    def icon(self):
        return QIcon(str(ICON_DIR / "sarstereo.svg"))

    def svgIconPath(self):  # noqa: N802
        return str(ICON_DIR / "sarstereo.svg")

    def loadAlgorithms(self):  # noqa: N802
        for cls in algorithm_classes():
            self.addAlgorithm(cls())
        self.model_errors = []
        for path in sorted(self._models_dir.glob("*.model3")):
            model = ShippedModel(path)
            if not model.loaded:
                message = QCoreApplication.translate(
                    "SarStereoProvider", "Could not load the model {path}"
                ).format(path=path)
                self.model_errors.append(message)
                QgsMessageLog.logMessage(message, "SAR-Optical Stereo", Qgis.MessageLevel.Warning)
                continue
            self.addAlgorithm(model)
