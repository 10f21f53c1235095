"""core.parallel: jobs in this process, or on a Dask cluster with the same results to the last bit."""

from __future__ import annotations

import inspect
import os
import pickle
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from sar_optical_stereo.core import about, errors, parallel
from sar_optical_stereo.core.dependencies import find_missing
from sar_optical_stereo.core.progress import CallbackProgress, check_cancelled

# --- in this process -------------------------------------------------------------------------------------


def _recorder(cancel_after: int | None = None):
    seen: list[float] = []
    progress = CallbackProgress(on_progress=seen.append,
                                is_cancelled=lambda: cancel_after is not None and len(seen) >= cancel_after)
    return progress, seen


def test_results_come_in_job_order_and_progress_is_weighted():
    progress, seen = _recorder()
    jobs = [(3, 8), (1, 8)]
    results = parallel.run_jobs(parallel._probe_job, jobs, progress=progress, weights=[1, 3])
    assert [r["seed"] for r in results] == [3, 1]
    # job 0 owns [0, 1/4] and reports half way inside, job 1 owns [1/4, 1]
    assert seen == [0.125, 0.25, 0.625, 1.0]
    # the same as calling the function directly
    direct = parallel._probe_job((1, 8))
    assert np.array_equal(results[1]["smooth"], direct["smooth"])


def test_a_function_without_progress_gets_the_job_only():
    calls = []

    def square(job):
        calls.append(job)
        return job * job

    progress, seen = _recorder()
    assert parallel.run_jobs(square, [3, 1, 2], progress=progress) == [9, 1, 4]
    assert calls == [3, 1, 2]
    assert seen == pytest.approx([1 / 3, 2 / 3, 1.0])
    assert parallel.run_jobs(square, []) == []
    assert parallel.run_jobs(square, [5], scheduler="  ") == [25]  # blank address: here


def test_cancel_is_honoured_between_jobs_and_inside_them():
    ran = []

    def job(x):
        ran.append(x)
        return x

    progress, _ = _recorder(cancel_after=2)  # cancelled once two jobs reported
    with pytest.raises(errors.Cancelled):
        parallel.run_jobs(job, [1, 2, 3, 4], progress=progress)
    assert ran == [1, 2]

    def inner(x, progress=None):
        ran.append(x)
        progress(0.5)
        check_cancelled(progress)
        return x

    ran.clear()
    progress, _ = _recorder(cancel_after=1)  # the first report inside job 0 cancels
    with pytest.raises(errors.Cancelled):
        parallel.run_jobs(inner, [7, 8], progress=progress)
    assert ran == [7]


def test_bad_weights_are_refused():
    with pytest.raises(ValueError, match="2 jobs but 3 weights"):
        parallel.run_jobs(abs, [1, 2], weights=[1, 2, 3])
    with pytest.raises(ValueError):
        parallel.run_jobs(abs, [1, 2], weights=[1, -1])
    progress, seen = _recorder()
    parallel.run_jobs(abs, [1, 2], progress=progress, weights=[0, 0])  # no weight at all: equal
    assert seen == [0.5, 1.0]


# --- errors travel -----------------------------------------------------------------------------------------


def test_every_typed_error_survives_pickling_with_message_and_hint():
    classes = [c for _, c in inspect.getmembers(errors, inspect.isclass)
               if issubclass(c, errors.SarStereoError)]
    assert errors.ClusterError in classes and errors.RpcError in classes and len(classes) >= 12
    for cls in classes:
        err = cls(f"{cls.__name__} happened.", "Do this.")
        back = pickle.loads(pickle.dumps(err))
        assert type(back) is cls
        assert (back.message, back.hint, str(back)) == (err.message, "Do this.", f"{cls.__name__} happened. Do this.")
    back = pickle.loads(pickle.dumps(errors.Cancelled()))
    assert type(back) is errors.Cancelled and str(back) == str(errors.Cancelled())


# --- without dask, and without a scheduler -------------------------------------------------------------


def test_without_dask_a_scheduler_gives_the_install_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "distributed", None)
    assert parallel.run_jobs(abs, [-1, 2]) == [1, 2]  # in-process needs neither
    with pytest.raises(errors.DependencyError) as info:
        parallel.run_jobs(abs, [-1], scheduler="tcp://127.0.0.1:8786")
    err = info.value
    assert "DASK_SCHEDULER" in err.message and "dask" in err.message
    assert '-m pip install' in err.hint and '"dask==' in err.hint and '"distributed==' in err.hint
    assert f'"numpy=={np.__version__}"' in err.hint
    # they are optional for that one feature: the plugin does not report them missing at load
    assert find_missing() == []
    assert [d.requirement for d in find_missing(["dask", "distributed"])] == ["dask", "distributed"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_gives_a_clear_error_quickly():
    address = f"tcp://127.0.0.1:{_free_port()}"  # nothing listens there
    start = time.perf_counter()
    with pytest.raises(errors.ClusterError) as info:
        parallel.run_jobs(abs, [1], scheduler=address, timeout=2.0)
    elapsed = time.perf_counter() - start
    assert elapsed < 6.0, elapsed
    assert address in info.value.message
    assert "dask scheduler" in info.value.hint and "dask worker tcp://" in info.value.hint
    with pytest.raises(errors.ClusterError, match="Cannot reach the Dask scheduler at nonsense"):
        parallel.run_jobs(abs, [1], scheduler="nonsense", timeout=2.0)


def test_the_worker_probe_travels_by_value_and_tells_a_missing_plugin(tmp_path):
    import cloudpickle

    blob = tmp_path / "probe.pkl"
    blob.write_bytes(cloudpickle.dumps(parallel._make_probe()))
    code = f"import pickle; print(pickle.load(open({str(blob)!r}, 'rb'))())"
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp")}  # no PYTHONPATH: no plugin
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         cwd=tmp_path, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "'ok': False" in out.stdout and "No module named 'sar_optical_stereo'" in out.stdout


class _FakeClient:
    """What check_workers uses of a Client, answering with given probe results."""

    def __init__(self, answers):
        self.answers = answers
        self.scheduler = type("S", (), {"address": "tcp://10.0.0.5:8786"})()

    def wait_for_workers(self, n, timeout):
        if not self.answers:
            raise TimeoutError("no workers")

    def run(self, func):
        return self.answers


def test_workers_without_the_plugin_or_with_another_version_are_named():
    ok = {"ok": True, "version": about.version(), "path": "/p"}
    lacking = {"ok": False, "error": "ModuleNotFoundError: No module named 'sar_optical_stereo'"}
    with pytest.raises(errors.ClusterError) as info:
        parallel.check_workers(_FakeClient({"tcp://w1:1": ok, "tcp://w2:2": lacking}))
    assert "1 of 2 Dask workers" in info.value.message and "tcp://w2:2" in info.value.message
    assert "PYTHONPATH" in info.value.hint and "dask worker tcp://10.0.0.5:8786" in info.value.hint
    with pytest.raises(errors.ClusterError, match=r"another version .*tcp://w2:2: 0\.0\.0-old"):
        parallel.check_workers(_FakeClient({"tcp://w1:1": ok, "tcp://w2:2": dict(ok, version="0.0.0-old")}))
    with pytest.raises(errors.ClusterError, match="has no workers"):
        parallel.check_workers(_FakeClient({}), timeout=0.1)
    assert parallel.check_workers(_FakeClient({"tcp://w1:1": ok})) == {"tcp://w1:1": "/p"}


# --- on a LocalCluster of two worker processes -------------------------------------------------------------


def test_a_local_cluster_gives_the_in_process_results_to_the_last_bit(local_cluster):
    jobs = [(seed, 96) for seed in (11, 5, 42, 7, 3, 19)]
    here = parallel.run_jobs(parallel._probe_job, jobs)
    progress, seen = _recorder()
    start = time.perf_counter()
    there = parallel.run_jobs(parallel._probe_job, jobs, scheduler=local_cluster.scheduler_address,
                              progress=progress)
    print(f"LocalCluster startup {local_cluster.sarstereo_startup_s:.2f} s; "
          f"{len(jobs)} jobs with connect and worker check {time.perf_counter() - start:.2f} s")
    assert [r["seed"] for r in there] == [seed for seed, _ in jobs]
    for a, b in zip(here, there):
        assert a.keys() == b.keys()
        for key in ("smooth", "cumsum", "sorted"):
            assert a[key].dtype == b[key].dtype == np.float64 and a[key].shape == b[key].shape
            assert np.array_equal(a[key], b[key]) and a[key].tobytes() == b[key].tobytes()
        assert a["norm"] == b["norm"]
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) >= 1


def test_jobs_really_run_in_the_worker_processes_and_a_given_cluster_stays_up(local_cluster):
    import distributed

    with distributed.Client(local_cluster, set_as_default=False) as client:
        worker_pids = set(client.run(os.getpid).values())
        assert len(worker_pids) == 2
        # worker_environment(threads=1): the kernels run on the worker's one thread, not a thread per core each
        assert set(client.run(lambda: __import__("numba").get_num_threads()).values()) == {1}
        paths = parallel.check_workers(client)
        assert set(paths.values()) == {str(about.PLUGIN_DIR)}
        results = parallel.run_jobs(parallel._sleep_job, [0.2] * 6, scheduler=client)
        assert [r[0] for r in results] == [0.2] * 6
        pids = {r[1] for r in results}
        assert pids <= worker_pids and os.getpid() not in pids
        assert client.status == "running"  # run_jobs did not close a client it was given
    # nor a cluster it was given
    assert parallel.run_jobs(abs, [-3, 4], scheduler=local_cluster) == [3, 4]
    assert local_cluster.status.name == "running"


@pytest.mark.parametrize("where", ["here", "cluster"])
def test_on_result_gets_each_result_in_job_order_as_it_comes(where, request):
    """Streamed results: in job order even where they finish out of order (a long first job on a cluster), none
    kept in the list returned."""
    scheduler = request.getfixturevalue("local_cluster") if where == "cluster" else None
    jobs = [0.6, 0.05, 0.05, 0.05, 0.3]
    got = []
    out = parallel.run_jobs(parallel._sleep_job, jobs, scheduler=scheduler,
                            on_result=lambda i, result: got.append((i, result[0])))
    assert got == list(enumerate(jobs))
    assert out == [None] * len(jobs)


def test_an_error_in_on_result_ends_the_run():
    def take(i, result):
        if i == 1:
            raise errors.OutputError("disk full")

    with pytest.raises(errors.OutputError):
        parallel.run_jobs(abs, [1, 2, 3], on_result=take)


def test_worker_environment_sets_every_thread_pool():
    env = parallel.worker_environment(threads=3)
    assert env == {"NUMBA_NUM_THREADS": "3", "OMP_NUM_THREADS": "3", "OPENBLAS_NUM_THREADS": "3",
                   "MKL_NUM_THREADS": "3"}
    assert parallel.worker_environment(threads=0)["NUMBA_NUM_THREADS"] == "1"


def test_a_job_error_on_a_worker_comes_back_as_raised(local_cluster):
    with pytest.raises(errors.InputError) as info:
        parallel.run_jobs(parallel._probe_job, [(1, 8), (2, 0)], scheduler=local_cluster.scheduler_address)
    assert type(info.value) is errors.InputError
    assert info.value.message == "The probe job needs a size of at least 1, got 0."
    assert info.value.hint == "Give a positive size."


def test_cancel_on_a_cluster_stops_quickly_and_cancels_the_outstanding_jobs(local_cluster):
    import distributed

    start = time.perf_counter()
    progress = CallbackProgress(is_cancelled=lambda: time.perf_counter() - start > 0.5)
    with pytest.raises(errors.Cancelled):
        parallel.run_jobs(parallel._sleep_job, [1.0] * 8, scheduler=local_cluster, progress=progress)
    assert time.perf_counter() - start < 2.0  # 8 s of work on 2 workers would take 4 s

    with distributed.Client(local_cluster, set_as_default=False) as client:
        def ours(dask_scheduler):
            return [k for k in dask_scheduler.tasks if str(k).startswith("sarstereo-")]

        deadline = time.perf_counter() + 5.0
        while client.run_on_scheduler(ours) and time.perf_counter() < deadline:
            time.sleep(0.1)
        assert client.run_on_scheduler(ours) == []
