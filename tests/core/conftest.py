"""Fixtures shared by the core tests."""

from __future__ import annotations

import gc
import logging
import os
import sys
import time
from pathlib import Path

import pytest

# helpers of several test modules (band_geometry) are imported by name
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(scope="session")
def local_cluster():
    """A ``distributed.LocalCluster`` of two worker processes, one thread each, made once per session.

    Its workers import the plugin as ``sar_optical_stereo`` (the folder holding the symlink is put on
    their PYTHONPATH, which the spawned processes inherit), as real workers must.  Pass the cluster or
    ``local_cluster.scheduler_address`` to ``core.parallel.run_jobs(..., scheduler=...)``.  Yields the
    cluster; ``local_cluster.sarstereo_startup_s`` is how long it took to start.
    """
    import distributed  # an optional dependency of the plugin, but the test environment has it

    import sar_optical_stereo
    from sar_optical_stereo.core.parallel import worker_environment

    link_root = str(Path(sar_optical_stereo.__file__).parent.parent)  # not resolved: the symlink's folder
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("PYTHONPATH", os.pathsep.join(p for p in (link_root, os.environ.get("PYTHONPATH")) if p))
        start = time.perf_counter()
        # no dashboard; the scheduler's HTTP server (health, metrics) on a free port: pytest-xdist workers each
        # start a cluster, and the second would find 8787 taken
        # no garbage collection while the cluster starts: a stray Client's __del__ run inside distributed's
        # LoopRunner start (which holds the lock its close() takes) hangs the session (seen once in CI)
        gc.collect()
        gc.disable()
        try:
            cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                               dashboard_address=None, scheduler_kwargs={"dashboard_address": ":0"},
                                               silence_logs=logging.ERROR, env=worker_environment(threads=1))
        finally:
            gc.enable()
        cluster.sarstereo_startup_s = time.perf_counter() - start
        try:
            yield cluster
        finally:
            cluster.close()
