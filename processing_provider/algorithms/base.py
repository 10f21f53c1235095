"""What every ``sarstereo`` algorithm shares: translation, icon, help, errors.

Subclasses set ``NAME``, ``GROUP_ID`` and (optionally) ``REQUIRES``, implement
``displayName``, ``shortHelpString``, ``initAlgorithm`` and ``compute`` and call
core functions from ``compute`` only.  ``processAlgorithm`` turns core errors into
``QgsProcessingException`` with the core's message, and a cancel into a clear
"nothing was written" message.

Cancel: ``compute`` computes everything first, writes its files under temporary
names (``core.io.outputs.OutputSet``), checks for a cancel once more and only
then commits them (renames) and fills its feature sinks.  A cancel at any point
before that check leaves no output at all; the commit itself is a rename and the
sinks are written uninterrupted, so a run writes all its outputs or none.
"""

from __future__ import annotations

import traceback
from pathlib import Path

from qgis.core import QgsProcessingAlgorithm, QgsProcessingException
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon

from ...core import about
from ...core.dependencies import find_missing, pip_command
from ...core.errors import Cancelled, SarStereoError
from ...core.pyproj_threads import hold_thread_context
from ..feedback import FeedbackProgress

ICON_DIR = Path(__file__).resolve().parents[2] / "resources" / "icons"

def group_name(group_id: str) -> str:
    """The translated display name of a group."""
    translate = QCoreApplication.translate
    names = {
        "sensormodels": translate("SarStereoAlgorithm", "Sensor models"),
        "matching": translate("SarStereoAlgorithm", "Dense matching"),
        "accuracy": translate("SarStereoAlgorithm", "Accuracy assessment"),
        "simulation": translate("SarStereoAlgorithm", "Simulation"),
        "stereo": translate("SarStereoAlgorithm", "Stereo geometry"),
        "utilities": translate("SarStereoAlgorithm", "Utilities"),
    }
    return names[group_id]


class SarStereoAlgorithm(QgsProcessingAlgorithm):
    """Base class of the provider's algorithms (not itself registered)."""

    NAME = ""
    GROUP_ID = "utilities"
    ICON = "sarstereo.svg"
    #: import names of optional packages this algorithm needs (see core.dependencies)
    REQUIRES: tuple[str, ...] = ()

    # -- identity -------------------------------------------------------------------
    def name(self):
        return self.NAME

    def group(self):
        return group_name(self.GROUP_ID)

    def groupId(self):  # noqa: N802
        return self.GROUP_ID

    def icon(self):
        return QIcon(str(ICON_DIR / self.ICON))

    def createInstance(self):  # noqa: N802
        return type(self)()

    def tr(self, text: str) -> str:
        return QCoreApplication.translate(type(self).__name__, text)

    def helpUrl(self):  # noqa: N802
        return about.help_page_url(self.NAME)

    def __init_subclass__(cls, **kwargs):
        """Each algorithm's help text (shortHelpString, the dialog's help panel) ends with its parameter table from
        the guide (parameters, meaning and units; resources/help, built by tools/make_help.py)."""
        super().__init_subclass__(**kwargs)
        own = cls.__dict__.get("shortHelpString")
        if own is None or getattr(own, "with_table", False):
            return

        def shortHelpString(self):  # noqa: N802
            text = own(self)
            table = about.parameter_table(self.NAME)
            return f"{text}\n{table}" if table else text

        shortHelpString.with_table = True
        cls.shortHelpString = shortHelpString

    # -- dependencies ---------------------------------------------------------------
    def missing_dependencies(self):
        return find_missing(self.REQUIRES) if self.REQUIRES else []

    def canExecute(self):  # noqa: N802
        missing = self.missing_dependencies()
        if not missing:
            return True, ""
        names = ", ".join(d.requirement for d in missing)
        return False, QCoreApplication.translate(
            "SarStereoAlgorithm",
            "This algorithm needs the Python package(s) {names}, which QGIS's Python "
            "does not have. Install them with: {command} and restart QGIS."
        ).format(names=names, command=pip_command(missing))

    # -- running ---------------------------------------------------------------------
    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        hold_thread_context()  # a task thread's pyproj context must outlive this run (core/pyproj_threads.py)
        ok, message = self.canExecute()
        if not ok:
            raise QgsProcessingException(message)
        progress = FeedbackProgress(feedback)
        try:
            return self.compute(parameters, context, feedback, progress)
        except Cancelled as err:
            raise QgsProcessingException(
                QCoreApplication.translate("SarStereoAlgorithm", "Cancelled: no output was written.")
            ) from err
        except SarStereoError as err:
            raise QgsProcessingException(str(err)) from err
        except QgsProcessingException:
            raise
        except Exception as err:  # a bug: say so plainly, keep the traceback in the log for the report
            feedback.pushDebugInfo(traceback.format_exc())
            raise QgsProcessingException(QCoreApplication.translate(
                "SarStereoAlgorithm",
                "Unexpected error ({kind}: {message}). This is a bug; please report it with the algorithm's log."
            ).format(kind=type(err).__name__, message=err)) from err

    def compute(self, parameters, context, feedback, progress):
        """Map parameters to a core call and its results to outputs (subclasses)."""
        raise NotImplementedError
