"""pyproj in threads that Python did not create (QGIS's task threads).

pyproj 3.7 keeps one PROJ context per thread: the raw pointer in C thread-specific
storage, and the object that destroys it in a ``threading.local``.  In a thread
that Python did not start -- a ``QThreadPool`` thread that runs a QGIS task,
i.e. every Processing algorithm run in the background -- Python's thread state
lives only while Python code runs there: when the task returns, the state goes,
the ``threading.local`` goes with it and the context is destroyed, but the
pointer stays.  The next task in the same pool thread then hands PROJ a
destroyed context and the whole process (QGIS) crashes in
``projCppContext::getDatabaseContext``.  That is pyproj issue #1509 (fixed by its
pull request #1539); Debian 13's pyproj 3.7.1, with QGIS 3.40, has it.  pyproj
3.4 (Debian 12) creates a context per object and is not affected.

:func:`hold_thread_context` is called where each algorithm starts: in a
foreign thread it makes sure that the thread has its pyproj context and keeps the
object that owns it alive for as long as the thread may run Python again, so
that the pointer pyproj keeps never dangles.  One context per pool thread is
held (a pool has as many threads as cores); a thread id that comes back (a new
thread) replaces the context held for the old one, which no thread uses any more.
"""

from __future__ import annotations

import threading

__all__ = ["held_threads", "hold_thread_context"]

_HELD: dict[int, object] = {}
_LOCK = threading.Lock()


def _is_foreign_thread() -> bool:
    """True in a thread that Python did not start (threading sees it as a "dummy" thread)."""
    return isinstance(threading.current_thread(), getattr(threading, "_DummyThread", ()))


def hold_thread_context() -> bool:
    """Keep this thread's pyproj context alive after Python's thread state is gone; returns whether a
    context was (newly) held.  Does nothing in threads Python started and with pyproj versions that have
    no per-thread context."""
    try:
        from pyproj import _context
    except ImportError:  # pyproj < 3.5: a context per object, nothing dangles
        return False
    manager_of, create = getattr(_context, "get_context_manager", None), getattr(_context, "get_user_data_dir", None)
    if manager_of is None or create is None or not _is_foreign_thread():
        return False
    create(False)  # pyproj creates this thread's context if the thread has none (the directory is not created)
    manager = manager_of()
    if manager is None:  # the context was made in an earlier thread state of this thread: already held
        return False
    with _LOCK:
        _HELD[threading.get_ident()] = manager
    return True


def held_threads() -> set[int]:
    """The ids of the threads whose contexts are held (for tests)."""
    with _LOCK:
        return set(_HELD)
