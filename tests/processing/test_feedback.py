from qgis.core import QgsProcessingFeedback

from sar_optical_stereo.core.progress import Progress, SubProgress
from sar_optical_stereo.processing_provider.feedback import FeedbackProgress


def test_feedback_progress_maps_fraction_cancel_and_log():
    feedback = QgsProcessingFeedback()
    logged = []
    feedback.progressChanged.connect(lambda v: logged.append(round(v, 6)))
    progress = FeedbackProgress(feedback)
    assert isinstance(progress, Progress)
    progress(0.25)
    SubProgress(progress, 0.5, 1.0)(0.5)
    assert logged == [25.0, 75.0]
    assert not progress.cancelled()
    feedback.cancel()
    assert progress.cancelled()


def test_none_feedback_is_harmless():
    progress = FeedbackProgress(None)
    progress(0.5)
    progress.log("x")
    assert not progress.cancelled()
