"""The tie-point tool's suggestions, off the GUI thread.

A click asks :class:`Suggester` for the conjugate of a source pixel; it runs
``core.matching.conjugate.suggest_conjugate`` on one worker thread (windows read
with GDAL by :class:`ImageWindows`, opened in that thread) and delivers the answer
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

import numpy as np
from qgis.PyQt.QtCore import QCoreApplication, QObject, pyqtSignal

from ...core.errors import Cancelled, InputError, SarStereoError
from ...core.io.raster import open_raster
from ...core.matching.conjugate import suggest_conjugate

__all__ = ["Answer", "Finder", "ImageWindows", "Suggester"]


class ImageWindows:
    """Reads windows of a raster with GDAL for ``suggest_conjugate`` (``read(col_off, row_off, width, height)``).

    Complex pixels give their modulus; three bands or more their mean (of the first three); the no-data value
    becomes NaN.  A context manager: the raster is open only inside ``with`` (no GDAL handle outlives a
    suggestion, nor QGIS's GDAL teardown at exit), and only in the thread that opened it.
    """

    def __init__(self, path: str):
        self.path = path
        self.size = None
        self._ds = None
        self._bands = []

    def __enter__(self) -> ImageWindows:
        self._ds = open_raster(self.path, "image")
        self.size = (int(self._ds.RasterXSize), int(self._ds.RasterYSize))
        count = self._ds.RasterCount
        if count < 1:
            self.close()
            raise InputError(QCoreApplication.translate("TiePointController", "The raster {path} has no band.").format(
                path=self.path))
        self._bands = [self._ds.GetRasterBand(i) for i in range(1, min(count, 3) + 1)] if count >= 3 \
            else [self._ds.GetRasterBand(1)]
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        self._bands = []
        self._ds = None

    def read(self, col_off: int, row_off: int, width: int, height: int) -> np.ndarray:
        out = None
        for band in self._bands:
            data = band.ReadAsArray(int(col_off), int(row_off), int(width), int(height))
            if data is None:
                text = QCoreApplication.translate("TiePointController", "GDAL cannot read the window ({col}, {row}, "
                                                  "{width} x {height} px) of {path}.")
                raise InputError(text.format(col=col_off, row=row_off, width=width, height=height, path=self.path))
            data = np.abs(data).astype(np.float64) if np.iscomplexobj(data) else data.astype(np.float64)
            nodata = band.GetNoDataValue()
            if nodata is not None and math.isfinite(nodata):
                data[data == nodata] = np.nan
            out = data if out is None else out + data
        return out / len(self._bands)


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


def run_request(request: Request, progress=None) -> tuple[object, str]:
    """``(suggestion, "")`` or ``(None, problem)``: the core call, on whichever thread calls it."""
    try:
        with ImageWindows(request.source_path) as ref, ImageWindows(request.target_path) as tgt:
            return suggest_conjugate(ref.read, tgt.read, request.source_model, request.target_model, request.col,
                                     request.row, request.h_min, request.h_max, window=request.window,
                                     margin_px=request.margin_px, method=request.method, ref_size=ref.size,
                                     tgt_size=tgt.size, keep_surface=False, progress=progress), ""
    except Cancelled:
        raise
    except SarStereoError as err:
        return None, str(err)


class Suggester(QObject):
    """One worker thread for the suggestions; ``finished(Answer)`` arrives on the GUI thread.

    ``request`` returns a token; an answer carries the token of its request, and only the last request's answer
    is delivered (an earlier one is cancelled, and dropped if it still finishes).  ``wait`` blocks until the
    last request is answered and delivers its answer at once (the Enter key on a point still being suggested).
    """

    finished = pyqtSignal(object)
    _arrived = pyqtSignal(object)

    def __init__(self, parent=None):
        super().__init__(parent)
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="sarstereo-suggestion")
        self._token = 0
        self._future: Future | None = None
        self._cancel: _Cancel | None = None
        self._delivered: set[int] = set()
        self._arrived.connect(self._deliver)  # queued: emitted in the worker, run here

    @property
    def busy(self) -> bool:
        return self._future is not None and self._token not in self._delivered

    def request(self, request: Request) -> int:
        self.cancel()
        self._token += 1
        token, cancel = self._token, _Cancel()
        self._cancel = cancel

        def work() -> Answer:
            started = time.perf_counter()
            try:
                suggestion, problem = run_request(request, cancel)
            except Cancelled:
                return Answer(token, cancelled=True)
            return Answer(token, suggestion, problem, 1000.0 * (time.perf_counter() - started))

        self._future = self._executor.submit(work)
        self._future.add_done_callback(lambda f: self._arrived.emit(_answer_of(f, token)))
        return token

    def cancel(self) -> None:
        """Cancel the running request (its answer is dropped)."""
        if self._cancel is not None:
            self._cancel.flag.set()
        self._delivered.add(self._token)

    def wait(self, timeout_s: float | None = None) -> Answer | None:
        """Block until the last request is answered, deliver it now and return it (None: nothing pending)."""
        if self._future is None or self._token in self._delivered:
            return None
        answer = _answer_of_waited(self._future, self._token, timeout_s)
        self._deliver(answer)
        return answer

    def shutdown(self) -> None:
        self.cancel()
        self._executor.shutdown(wait=True)

    def _deliver(self, answer: Answer) -> None:
        if answer.token != self._token or answer.token in self._delivered or answer.cancelled:
            return
        self._delivered.add(answer.token)
        self.finished.emit(answer)


def _answer_of(future: Future, token: int) -> Answer:
    try:
        return future.result()
    except Exception as err:  # a bug in the worker: reported as the suggestion's problem, not lost in the thread
        return Answer(token, problem=f"{type(err).__name__}: {err}")


def _answer_of_waited(future: Future, token: int, timeout_s: float | None) -> Answer:
    try:
        return future.result(timeout=timeout_s)
    except Exception as err:
        return Answer(token, problem=f"{type(err).__name__}: {err}")


class Finder(QObject):
    """Runs one long job at a time (``core.matching.tiepoint_job.find_tie_points`` for the dock) on its own worker
    thread; ``finished(Answer)`` arrives on the GUI thread with the job's result in ``suggestion`` (or ``problem``).
    ``cancel`` stops the running job at its next check (its answer is dropped)."""

    finished = pyqtSignal(object)
    _arrived = pyqtSignal(object)

    def __init__(self, parent=None):
        super().__init__(parent)
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="sarstereo-tiepoints")
        self._cancel: _Cancel | None = None
        self._future: Future | None = None
        self._arrived.connect(self._deliver)

    @property
    def busy(self) -> bool:
        return self._future is not None and not self._future.done()

    def start(self, job) -> bool:
        """Run ``job(progress)``; False (nothing started) while another runs."""
        if self.busy:
            return False
        cancel = _Cancel()
        self._cancel = cancel

        def work() -> Answer:
            started = time.perf_counter()
            try:
                return Answer(0, job(cancel), "", 1000.0 * (time.perf_counter() - started))
            except Cancelled:
                return Answer(0, cancelled=True)
            except SarStereoError as err:
                return Answer(0, problem=str(err), ms=1000.0 * (time.perf_counter() - started))

        self._future = self._executor.submit(work)
        self._future.add_done_callback(lambda f: self._arrived.emit(_answer_of(f, 0)))
        return True

    def cancel(self) -> None:
        if self._cancel is not None:
            self._cancel.flag.set()

    def shutdown(self) -> None:
        self.cancel()
        self._executor.shutdown(wait=True)

    def _deliver(self, answer: Answer) -> None:
        if not answer.cancelled:
            self.finished.emit(answer)
