"""The tie-point tool's suggestions, off the GUI thread.

A click asks :class:`Suggester` for the conjugate of a source pixel; it runs
``core.matching.conjugate.suggest_conjugate`` on one worker thread (windows read
with GDAL by ``core.io.raster.RasterWindows``, opened in that thread) and delivers the answer
on the GUI thread with the signal ``finished``.  A new request cancels the one
still running (``core.progress``'s protocol), and its answer is dropped, so only
the last click's suggestion arrives.  The first suggestion of a session compiles
the numba kernels (seconds); the window stays responsive meanwhile.
"""

from __future__ import annotations

import math
import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

from qgis.PyQt.QtCore import QObject, pyqtSignal

from ...core.errors import Cancelled, SarStereoError
from ...core.io.raster import RasterWindows
from ...core.matching.conjugate import suggest_conjugate

__all__ = ["Answer", "Finder", "Suggester"]


@dataclass
class Request:
    """What one suggestion needs: the rasters, the models, the pixel and the search's settings."""

    source_path: str
    target_path: str
    source_model: object
    target_model: object
    col: float
    row: float
    h_min: float
    h_max: float
    window: int
    margin_px: float
    method: str


@dataclass
class Answer:
    """A suggestion's outcome: ``suggestion`` (a ``core.matching.conjugate.Suggestion``) or ``problem``."""

    token: int
    suggestion: object = None
    problem: str = ""
    ms: float = math.nan
    cancelled: bool = False


class _Cancel:
    """``core.progress``'s protocol: no fractions shown, cancelled when the flag is set."""

    def __init__(self):
        self.flag = threading.Event()

    def __call__(self, fraction: float) -> None:
        pass

    def cancelled(self) -> bool:
        return self.flag.is_set()

    def log(self, message: str) -> None:
        pass


def run_request(request: Request, progress=None):
    """The suggestion (a ``core.matching.conjugate.Suggestion``) for a request, on whichever thread calls it."""
    with RasterWindows(request.source_path) as ref, RasterWindows(request.target_path) as tgt:
        return suggest_conjugate(ref.read, tgt.read, request.source_model, request.target_model, request.col,
                                 request.row, request.h_min, request.h_max, window=request.window,
                                 margin_px=request.margin_px, method=request.method, ref_size=ref.size,
                                 tgt_size=tgt.size, keep_surface=False, progress=progress)


class _Worker(QObject):
    """One worker thread whose answers (:class:`Answer`) arrive on the GUI thread (``_deliver``, queued)."""

    _arrived = pyqtSignal(object)

    def __init__(self, name: str, parent=None):
        super().__init__(parent)
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix=name)
        self._future: Future | None = None
        self._cancel: _Cancel | None = None
        self._arrived.connect(self._deliver)  # queued: emitted in the worker, run here

    def _submit(self, job, token: int) -> None:
        """Run ``job(progress)`` on the worker: its result, or a core error's text, or a cancel, as an Answer."""
        cancel = _Cancel()
        self._cancel = cancel

        def work() -> Answer:
            started = time.perf_counter()
            try:
                result, problem = job(cancel), ""
            except Cancelled:
                return Answer(token, cancelled=True)
            except SarStereoError as err:
                result, problem = None, str(err)
            return Answer(token, result, problem, 1000.0 * (time.perf_counter() - started))

        self._future = self._executor.submit(work)
        self._future.add_done_callback(lambda f: self._arrived.emit(_answer_of(f, token)))

    def cancel(self) -> None:
        """Cancel the running job at its next check (its answer is dropped)."""
        if self._cancel is not None:
            self._cancel.flag.set()

    def shutdown(self) -> None:
        self.cancel()
        self._executor.shutdown(wait=True)

    def _deliver(self, answer: Answer) -> None:
        raise NotImplementedError


class Suggester(_Worker):
    """One worker thread for the suggestions; ``finished(Answer)`` arrives on the GUI thread.

    ``request`` returns a token; an answer carries the token of its request, and only the last request's answer
    is delivered (an earlier one is cancelled, and dropped if it still finishes).  ``wait`` blocks until the
    last request is answered and delivers its answer at once (the Enter key on a point still being suggested).
    """

    finished = pyqtSignal(object)

    def __init__(self, parent=None):
        super().__init__("sarstereo-suggestion", parent)
        self._token = 0
        self._delivered: set[int] = set()

    @property
    def busy(self) -> bool:
        return self._future is not None and self._token not in self._delivered

    def request(self, request: Request) -> int:
        self.cancel()
        self._token += 1
        self._submit(lambda progress: run_request(request, progress), self._token)
        return self._token

    def cancel(self) -> None:
        """Cancel the running request (its answer is dropped)."""
        super().cancel()
        self._delivered.add(self._token)

    def wait(self, timeout_s: float | None = None) -> Answer | None:
        """Block until the last request is answered, deliver it now and return it (None: nothing pending)."""
        if self._future is None or self._token in self._delivered:
            return None
        answer = _answer_of(self._future, self._token, timeout_s)
        self._deliver(answer)
        return answer

    def _deliver(self, answer: Answer) -> None:
        if answer.token != self._token or answer.token in self._delivered or answer.cancelled:
            return
        self._delivered.add(answer.token)
        self.finished.emit(answer)


class Finder(_Worker):
    """Runs one long job at a time (``core.matching.tiepoint_job.find_tie_points`` for the dock) on its own worker
    thread; ``finished(Answer)`` arrives on the GUI thread with the job's result in ``suggestion`` (or ``problem``).
    ``cancel`` stops the running job at its next check (its answer is dropped)."""

    finished = pyqtSignal(object)

    def __init__(self, parent=None):
        super().__init__("sarstereo-tiepoints", parent)

    @property
    def busy(self) -> bool:
        return self._future is not None and not self._future.done()

    def start(self, job) -> bool:
        """Run ``job(progress)``; False (nothing started) while another runs."""
        if self.busy:
            return False
        self._submit(job, 0)
        return True

    def _deliver(self, answer: Answer) -> None:
        if not answer.cancelled:
            self.finished.emit(answer)


def _answer_of(future: Future, token: int, timeout_s: float | None = None) -> Answer:
    try:
        return future.result(timeout=timeout_s)
    except Exception as err:  # a bug in the worker: reported as the answer's problem, not lost in the thread
        return Answer(token, problem=f"{type(err).__name__}: {err}")
