"""The science of SAR-Optical Stereo: sensor models, fitting, matching, reports.

Nothing under ``core`` imports QGIS or Qt.  It takes numpy arrays, paths and
dataclasses, reports progress through :mod:`.progress` and raises the typed
errors of :mod:`.errors`.
"""

__all__ = ["errors", "progress"]
