"""Progress and cancellation: the small protocol every long ``core`` loop uses.

A progress object is called with the fraction done (0..1), is asked whether the
user cancelled, and may take log lines::

    def work(items, progress=None):
        progress = ensure_progress(progress)
        for i, item in enumerate(items):
            check_cancelled(progress)
            ...
            progress((i + 1) / len(items))

The Processing provider adapts ``QgsProcessingFeedback`` to it
(``processing_provider/feedback.py``); docks adapt a progress bar.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import Protocol, TypeVar, runtime_checkable

from .errors import Cancelled

T = TypeVar("T")

__all__ = [
    "Cancelled",
    "CallbackProgress",
    "NullProgress",
    "Progress",
    "SubProgress",
    "check_cancelled",
    "ensure_progress",
    "track",
]


@runtime_checkable
class Progress(Protocol):
    """What ``core`` needs from a progress reporter."""

    def __call__(self, fraction: float) -> None:
        """Report the fraction of the work done, 0 <= fraction <= 1."""

    def cancelled(self) -> bool:
        """True once the user asked to stop."""

    def log(self, message: str) -> None:
        """Record one line of information for the user."""


class NullProgress:
    """Progress that goes nowhere and is never cancelled."""

    def __call__(self, fraction: float) -> None:
        pass

    def cancelled(self) -> bool:
        return False

    def log(self, message: str) -> None:
        pass


class CallbackProgress:
    """Progress built from plain callables (scripts, tests, notebooks).

    Args:
        on_progress: called with the fraction done.
        is_cancelled: called to ask whether to stop.
        on_log: called with each log line.
    """

    def __init__(
        self,
        on_progress: Callable[[float], None] | None = None,
        is_cancelled: Callable[[], bool] | None = None,
        on_log: Callable[[str], None] | None = None,
    ):
        self._on_progress = on_progress
        self._is_cancelled = is_cancelled
        self._on_log = on_log

    def __call__(self, fraction: float) -> None:
        if self._on_progress is not None:
            self._on_progress(min(max(float(fraction), 0.0), 1.0))

    def cancelled(self) -> bool:
        return bool(self._is_cancelled()) if self._is_cancelled is not None else False

    def log(self, message: str) -> None:
        if self._on_log is not None:
            self._on_log(message)


class SubProgress:
    """The part [start, end] of a parent's progress, as a progress of its own.

    ``SubProgress(p, 0.2, 0.6)(0.5)`` reports 0.4 to ``p``.
    """

    def __init__(self, parent: Progress | None, start: float, end: float):
        if not 0.0 <= start <= end <= 1.0:
            raise ValueError(f"need 0 <= start <= end <= 1, got {start}, {end}")
        self._parent = ensure_progress(parent)
        self._start = start
        self._span = end - start

    def __call__(self, fraction: float) -> None:
        fraction = min(max(float(fraction), 0.0), 1.0)
        self._parent(self._start + self._span * fraction)

    def cancelled(self) -> bool:
        return self._parent.cancelled()

    def log(self, message: str) -> None:
        self._parent.log(message)


def ensure_progress(progress: Progress | None) -> Progress:
    """Return ``progress``, or a :class:`NullProgress` where it is None."""
    return NullProgress() if progress is None else progress


def check_cancelled(progress: Progress | None) -> None:
    """Raise :class:`~.errors.Cancelled` if the user asked to stop."""
    if progress is not None and progress.cancelled():
        raise Cancelled()


def track(items: Iterable[T], progress: Progress | None, total: int | None = None) -> Iterator[T]:
    """Iterate over ``items``, checking for cancel before and reporting after each.

    Args:
        items: what to iterate over.
        progress: the progress to report to (may be None).
        total: the number of items, where ``len(items)`` does not work.
    """
    progress = ensure_progress(progress)
    if total is None:
        total = len(items)  # type: ignore[arg-type]
    for i, item in enumerate(items):
        check_cancelled(progress)
        yield item
        progress((i + 1) / total if total else 1.0)
