"""Adapt ``QgsProcessingFeedback`` to the core progress protocol."""

from __future__ import annotations

from qgis.core import QgsProcessingFeedback


class FeedbackProgress:
    """A :class:`core.progress.Progress` that reports to a Processing feedback.

    Args:
        feedback: the algorithm's feedback (may be None).
    """

    def __init__(self, feedback: QgsProcessingFeedback | None):
        self._feedback = feedback

    def __call__(self, fraction: float) -> None:
        if self._feedback is not None:
            self._feedback.setProgress(100.0 * min(max(float(fraction), 0.0), 1.0))

    def cancelled(self) -> bool:
        return self._feedback is not None and self._feedback.isCanceled()

    def log(self, message: str) -> None:
        if self._feedback is not None:
            self._feedback.pushInfo(message)
