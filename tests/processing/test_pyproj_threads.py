"""core/pyproj_threads.py: a pyproj context per task thread that outlives Python's thread state there."""

from __future__ import annotations

import threading
import time

import pytest
from qgis.core import QgsApplication, QgsTask
from qgis.PyQt.QtCore import QCoreApplication

from sar_optical_stereo.core import pyproj_threads

WKT_EPSG = 32631


def _run_tasks(function, n, timeout=60.0):
    """n QGIS tasks, one after the other, each calling function(); their results in order."""
    results = []
    for _ in range(n):
        out = []
        task = QgsTask.fromFunction("pyproj in a task thread", lambda task, out=out: out.append(function()) or True)
        QgsApplication.taskManager().addTask(task)
        deadline = time.monotonic() + timeout
        while not out:
            assert time.monotonic() < deadline, "the task did not finish"
            QCoreApplication.processEvents()
            time.sleep(0.005)
        results.append(out[0])
        del task
    return results


def _crs_in_a_task():
    from pyproj import CRS

    pyproj_threads.hold_thread_context()
    wkt = CRS.from_epsg(WKT_EPSG).to_wkt()
    return threading.get_ident(), CRS.from_wkt(wkt).to_epsg()


def test_pyproj_in_task_threads_again_and_again(qgis_app):
    """Eight tasks through the pool threads, each building CRSs with pyproj: every one gives the EPSG code
    (without the held context, pyproj 3.7 crashed the process in the second task of a thread)."""
    results = _run_tasks(_crs_in_a_task, 8)
    assert [epsg for _, epsg in results] == [WKT_EPSG] * 8
    import importlib.util

    # pyproj with per-thread contexts: one held per pool thread
    if importlib.util.find_spec("pyproj._context") is not None:
        assert {ident for ident, _ in results} <= pyproj_threads.held_threads()


def test_nothing_is_held_in_threads_python_started():
    got = []
    thread = threading.Thread(target=lambda: got.append(pyproj_threads.hold_thread_context()))
    thread.start()
    thread.join()
    assert got == [False]
    assert pyproj_threads.hold_thread_context() is False  # the main thread


@pytest.mark.parametrize("missing", ["get_context_manager", "get_user_data_dir"])
def test_a_pyproj_without_per_thread_contexts_is_left_alone(monkeypatch, missing):
    """pyproj 3.4 (Debian 12) has no pyproj._context; a later one might lose the two functions used."""
    import importlib

    monkeypatch.setattr(pyproj_threads, "_is_foreign_thread", lambda: True)
    try:
        _context = importlib.import_module("pyproj._context")
    except ImportError:  # this pyproj has no per-thread contexts at all
        assert pyproj_threads.hold_thread_context() is False
        return
    monkeypatch.delattr(_context, missing)
    assert pyproj_threads.hold_thread_context() is False
