"""Run independent jobs in this process or on an existing Dask cluster.

Each job is a pure function of its input (a tile: window and parameters -> tile result), so
where it runs does not change its result.  :func:`run_jobs` runs them here, one after the other,
by default; given the address of a Dask scheduler (the ``DASK_SCHEDULER`` parameter, e.g.
``tcp://host:8786``) or a ``distributed.Client`` / ``LocalCluster``, it runs them on that cluster::

    results = run_jobs(match_tile, jobs, scheduler="tcp://10.0.0.5:8786", progress=progress)

dask and distributed are optional (``pip install "dask[distributed]"``); without them only the
in-process path works, and asking for a scheduler raises a
:class:`~.errors.DependencyError` with the command that installs them.

The workers import the job function by its module path, so every worker needs this plugin,
the same version, importable as ``sar_optical_stereo``: put the folder that holds the plugin
folder on the workers' ``PYTHONPATH`` (QGIS's plugins folder, or a copy of it)::

    dask scheduler                                   # prints tcp://<host>:8786
    PYTHONPATH=/path/to/plugins dask worker tcp://<host>:8786 --nthreads 1

:func:`run_jobs` checks this when it connects and raises a :class:`~.errors.ClusterError` that
names the workers that lack the plugin or run another version.  It never closes a cluster it was
given; it closes only the client it made itself.
"""

from __future__ import annotations

import functools
import inspect
import math
import os
import time
import uuid
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from . import about
from .dependencies import DEPENDENCIES, is_available, pip_command
from .errors import Cancelled, ClusterError, DependencyError, InputError
from .progress import Progress, SubProgress, check_cancelled, ensure_progress

__all__ = ["CONNECT_TIMEOUT", "POLL_INTERVAL", "check_workers", "run_jobs"]

#: seconds to wait for a scheduler to answer (and for a first worker to be there)
CONNECT_TIMEOUT = 10.0
#: seconds between two looks at the cancel flag while jobs run on a cluster
POLL_INTERVAL = 0.2

_START_HINT = ("Start a scheduler with `dask scheduler` and workers with `dask worker tcp://<host>:8786`, "
               "each worker with the folder that holds the sar_optical_stereo plugin on its PYTHONPATH.")


def run_jobs(
    func: Callable[..., Any],
    jobs: Sequence[Any],
    scheduler: Any = None,
    progress: Progress | None = None,
    weights: Sequence[float] | None = None,
    timeout: float = CONNECT_TIMEOUT,
    on_result: Callable[[int, Any], None] | None = None,
) -> list:
    """``[func(job) for job in jobs]``, here or on a Dask cluster; the results in job order.

    With ``on_result``, each result is handed to ``on_result(i, result)`` in job order as soon as it and those
    before it are done, and not kept (the list returned holds None): a caller streams them to files, with no
    more of them in memory than have come back out of order (on a cluster).

    Args:
        func: a pure function of one job, defined at the top level of an importable module
            (the workers import it by name).  In this process it is called as
            ``func(job, progress=...)`` with its share of ``progress`` where it takes a
            ``progress`` argument; on a cluster it is called as ``func(job)``.  Its result must
            not depend on which of the two happens.
        jobs: the inputs, one per call.
        scheduler: None or "" to run here; the address of a Dask scheduler
            (``"tcp://host:8786"``); or a ``distributed.Client`` or a cluster object
            (``LocalCluster``).
        progress: reports the weighted fraction of the jobs done; cancel is honoured between
            jobs here (and inside them through their progress), and every ``POLL_INTERVAL``
            seconds on a cluster, where outstanding jobs are then cancelled.
        weights: the relative cost of each job, for the progress (default: equal).
        timeout: seconds to wait for the scheduler to answer.
        on_result: see above; what it raises ends the run (outstanding jobs on a cluster are cancelled).

    Raises:
        Cancelled: the user cancelled.
        DependencyError: a scheduler was given but dask/distributed are not installed.
        ClusterError: the scheduler cannot be reached, has no workers, or a worker lacks the
            plugin (or has another version of it).
        Exception: whatever ``func`` raised, as it raised it (on a worker too).
    """
    jobs = list(jobs)
    progress = ensure_progress(progress)
    bounds = _bounds(len(jobs), weights)
    if scheduler is None or (isinstance(scheduler, str) and not scheduler.strip()):
        return _run_here(func, jobs, progress, bounds, on_result)
    return _run_on_cluster(func, jobs, scheduler, progress, bounds, timeout, on_result)


def _bounds(n: int, weights: Sequence[float] | None) -> list[float]:
    """The progress fraction before each job and after the last: n + 1 values from 0 to 1."""
    if weights is None:
        w = np.ones(n)
    else:
        w = np.asarray(list(weights), dtype=float)
        if w.shape != (n,):
            raise ValueError(f"{n} jobs but {w.size} weights")
        if not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError("weights must be finite and >= 0")
    total = float(w.sum())
    if n == 0:
        return [0.0]
    if total <= 0.0:
        w, total = np.ones(n), float(n)
    cum = np.concatenate([[0.0], np.cumsum(w) / total])
    out = [min(max(float(c), 0.0), 1.0) for c in cum]  # non-decreasing, as the cumulative sum is
    out[-1] = 1.0
    return out


def _takes_progress(func: Callable) -> bool:
    try:
        params = inspect.signature(func).parameters.values()
    except (TypeError, ValueError):
        return False
    return any((p.name == "progress" and p.kind is not p.POSITIONAL_ONLY) or p.kind is p.VAR_KEYWORD
               for p in params)


def _run_here(func, jobs, progress, bounds, on_result=None) -> list:
    with_progress = _takes_progress(func)
    results = []
    for i, job in enumerate(jobs):
        check_cancelled(progress)
        if with_progress:
            result = func(job, progress=SubProgress(progress, bounds[i], bounds[i + 1]))
        else:
            result = func(job)
        if on_result is not None:
            on_result(i, result)
            result = None
        results.append(result)
        progress(bounds[i + 1])
    return results


# --- Dask ----------------------------------------------------------------------------------------------
def _import_distributed():
    """``distributed``, or a DependencyError that says how to install it."""
    try:
        import dask  # noqa: F401
        import distributed
    except ImportError as err:
        missing = [DEPENDENCIES[m] for m in ("dask", "distributed") if not is_available(m)]
        missing = missing or [DEPENDENCIES["dask"], DEPENDENCIES["distributed"]]
        raise DependencyError(
            "Running tiles on a Dask cluster (DASK_SCHEDULER) needs the Python packages dask and "
            f"distributed, which this Python does not have ({err}).",
            f"Install them into QGIS's Python with: {pip_command(missing)}, or leave DASK_SCHEDULER "
            "empty to run in QGIS.",
        ) from err
    return distributed


def _describe(scheduler) -> str:
    if isinstance(scheduler, str):
        return scheduler.strip()
    for attr in ("scheduler_address", "scheduler"):
        value = getattr(scheduler, attr, None)
        if isinstance(value, str):
            return value
    return type(scheduler).__name__


def _connect(distributed, scheduler, timeout: float):
    """(client, made_here): the given Client, or a new one connected to an address or cluster."""
    if isinstance(scheduler, distributed.Client):
        return scheduler, False
    target = scheduler.strip() if isinstance(scheduler, str) else scheduler
    try:
        client = distributed.Client(target, timeout=timeout, set_as_default=False)
    except Exception as err:  # OSError (unreachable, timed out), ValueError (no port), TypeError
        # the half-made Client is garbage now; left to the collector, its __del__ closes it whenever a later
        # allocation triggers a collection -- possibly inside distributed's LoopRunner while it holds its lock,
        # which close() takes too: the next Client or cluster made in this process then hangs (seen in the test
        # suite). Collected here, it closes while no lock is held.
        import gc

        gc.collect()
        raise ClusterError(
            f"Cannot reach the Dask scheduler at {_describe(scheduler)}: {err}.",
            "Check the address (tcp://<host>:<port>, default port 8786) and that the scheduler runs. "
            + _START_HINT,
        ) from err
    return client, True


def _make_probe():
    """A function that tells which plugin version a worker imports.

    It is made inside this function so that it travels to the workers by value: a worker that lacks
    the plugin can still run it and say so, instead of failing to unpickle it.
    """

    def probe():
        import importlib
        import sys

        try:
            worker_about = importlib.import_module("sar_optical_stereo.core.about")
        except Exception as err:
            return {"ok": False, "error": f"{type(err).__name__}: {err}", "python": sys.executable}
        return {"ok": True, "version": worker_about.version(), "path": str(worker_about.PLUGIN_DIR),
                "python": sys.executable}

    return probe


def check_workers(client, timeout: float = CONNECT_TIMEOUT) -> dict[str, str]:
    """Check that every worker of ``client`` imports this plugin, in this version.

    Returns:
        {worker address: plugin folder on the worker}.

    Raises:
        ClusterError: no worker came within ``timeout`` s, or a worker lacks the plugin or has
            another version of it.
    """
    address = client.scheduler.address
    try:
        client.wait_for_workers(1, timeout=timeout)
    except Exception as err:
        raise ClusterError(f"The Dask scheduler at {address} has no workers (waited {timeout:g} s).",
                           _START_HINT) from err
    answers = client.run(_make_probe())
    version = about.version()
    lacking = {w: a["error"] for w, a in answers.items() if not a["ok"]}
    if lacking:
        listed = "; ".join(f"{w}: {e}" for w, e in sorted(lacking.items()))
        raise ClusterError(
            f"{len(lacking)} of {len(answers)} Dask workers at {address} cannot import the "
            f"sar_optical_stereo plugin ({listed}).",
            f"Start the workers with the folder that holds the plugin (version {version}) on their "
            "PYTHONPATH: PYTHONPATH=/path/to/plugins dask worker " + address,
        )
    other = {w: a["version"] for w, a in answers.items() if a["version"] != version}
    if other:
        listed = "; ".join(f"{w}: {v}" for w, v in sorted(other.items()))
        raise ClusterError(
            f"Dask workers at {address} run another version of the sar_optical_stereo plugin "
            f"({listed}) than this one ({version}).",
            "Give the workers the same version of the plugin and restart them.",
        )
    return {w: a["path"] for w, a in answers.items()}


def _run_on_cluster(func, jobs, scheduler, progress, bounds, timeout, on_result=None) -> list:
    distributed = _import_distributed()
    check_cancelled(progress)
    client, made_here = _connect(distributed, scheduler, timeout)
    try:
        workers = check_workers(client, timeout)
        progress.log(f"Running {len(jobs)} jobs on the Dask cluster at {client.scheduler.address} "
                     f"({len(workers)} workers).")
        if not jobs:
            return []
        run_id = uuid.uuid4().hex[:12]
        name = getattr(func, "__name__", "job")
        task = functools.partial(_on_worker, func, thread_budgets(client))
        futures = [client.submit(task, job, key=f"sarstereo-{name}-{run_id}-{i}", pure=False)
                   for i, job in enumerate(jobs)]
        index = {f.key: i for i, f in enumerate(futures)}
        results: list = [None] * len(jobs)
        pending = set(range(len(jobs)))
        done_weight = 0.0
        handed = 0  # results before this index went to on_result
        finished_in_order = distributed.as_completed(futures, loop=client.loop)
        try:
            while pending:
                if progress.cancelled():
                    raise Cancelled()
                finished = _next_finished(finished_in_order)
                for future in sorted(finished, key=lambda f: index[f.key]):
                    i = index[future.key]
                    results[i] = _result(distributed, future, client)
                    pending.discard(i)
                    done_weight += bounds[i + 1] - bounds[i]
                while on_result is not None and handed < len(jobs) and handed not in pending:
                    on_result(handed, results[handed])
                    results[handed] = None
                    handed += 1
                if finished:
                    progress(min(done_weight, 1.0) if pending else 1.0)
        finally:
            if pending:  # cancelled, or a job failed: the rest is not wanted
                client.cancel([futures[i] for i in sorted(pending)])
        return results
    finally:
        if made_here:
            client.close()


def thread_budgets(client) -> dict[str, int]:
    """{worker address: kernel threads per job}: a machine's cores shared among the job threads of all the
    workers on it (two single-thread workers on two cores: 1 each; one on eight: 8).  Without it every job
    would run its numba kernels on a thread per core, in every worker at once, and the workers of one machine
    would fight over its cores (measured: a 2-worker LocalCluster on 2 cores 1.26x the in-process time,
    0.91x with one kernel thread per job; benchmarks/bench_cluster.py)."""
    workers = client.scheduler_info().get("workers", {})
    cores = client.run(os.cpu_count)
    per_host: dict[str, int] = {}
    for address, info in workers.items():
        host = info.get("host", address)
        per_host[host] = per_host.get(host, 0) + max(1, int(info.get("nthreads", 1)))
    return {address: max(1, int(cores.get(address) or 1) // per_host[info.get("host", address)])
            for address, info in workers.items()}


def _on_worker(func, budgets: dict[str, int], job):
    """Run ``func(job)`` on a Dask worker with its share of the machine's cores for the numba kernels."""
    try:
        import distributed
        import numba

        address = distributed.get_worker().address
        numba.set_num_threads(max(1, min(budgets.get(address, 1), numba.config.NUMBA_NUM_THREADS)))
    except (ImportError, ValueError):  # no numba, or not on a worker: the kernels keep their threads
        pass
    return func(job)


def _next_finished(finished_in_order) -> list:
    """The futures that finish within ``POLL_INTERVAL`` s (maybe none), so that cancel is seen in time."""
    deadline = time.monotonic() + POLL_INTERVAL
    while True:
        batch = finished_in_order.next_batch(block=False)
        if batch or time.monotonic() >= deadline:
            return batch
        time.sleep(0.01)


def _result(distributed, future, client):
    """A finished future's result; a job's own exception as it was raised on the worker."""
    try:
        return future.result()
    except distributed.KilledWorker as err:  # the worker died (memory, crash) on every try
        raise ClusterError(f"Dask workers at {client.scheduler.address} died running a job: {err}.",
                           "Give the workers more memory, or run fewer threads per worker.") from err


def _probe_job(job: tuple[int, int], progress: Progress | None = None) -> dict[str, Any]:
    """A deterministic, numpy-heavy pure job (the tests run it here and on a cluster).

    ``job`` is (seed, size): a random field of ``size`` x ``size`` smoothed by FFT, its cumulative
    sums and its sorted values.  No BLAS: a multithreaded matrix product may round differently with
    another thread count, and workers run one thread.
    """
    seed, size = job
    if size < 1:
        raise InputError(f"The probe job needs a size of at least 1, got {size}.", "Give a positive size.")
    rng = np.random.default_rng(seed)
    field = rng.standard_normal((size, size))
    check_cancelled(progress)
    freq = np.fft.rfft2(field)
    ky = np.fft.fftfreq(size)[:, None]
    kx = np.fft.rfftfreq(size)[None, :]
    smooth = np.fft.irfft2(freq * np.exp(-(kx ** 2 + ky ** 2) * 200.0), s=field.shape)
    if progress is not None:
        progress(0.5)
    cums = np.cumsum(np.sin(smooth) * np.exp(-smooth ** 2), axis=1)
    return {"seed": seed, "smooth": smooth, "cumsum": cums, "sorted": np.sort(smooth, axis=None),
            "norm": math.fsum(np.abs(smooth).ravel())}


def _sleep_job(job: float) -> tuple[float, int]:
    """Sleep ``job`` seconds; return it and the process id (the tests see where it ran, and cancel it)."""
    time.sleep(job)
    return job, os.getpid()


def worker_environment(threads: int = 1) -> dict[str, str]:
    """Environment variables for Dask worker processes that each run ``threads`` jobs at once: the numba
    kernels, OpenMP and BLAS on that many threads (by default every one of them would start a thread per core
    in every worker, and the workers of one machine would fight over its cores)."""
    n = str(max(1, int(threads)))
    return {"NUMBA_NUM_THREADS": n, "OMP_NUM_THREADS": n, "OPENBLAS_NUM_THREADS": n, "MKL_NUM_THREADS": n}
