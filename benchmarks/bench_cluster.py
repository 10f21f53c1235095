"""The sweep's tiles in this process and on a Dask LocalCluster of 1 and 2 single-thread worker processes.

Prints, for the default sample scene cut into small tiles (``MEMORY_LIMIT_MB`` 400: 32 tiles, the case where
a cluster's overheads show): the wall time and the tiles per second in-process and with each cluster, the
ratio cluster / in-process, and whether the heights are bit-identical.  Each worker runs its numba kernels on
one thread (``NUMBA_NUM_THREADS=1`` in the workers' environment: ``core.parallel.worker_environment``), as
the cluster's own threads are its parallelism; the first job of each worker loads the kernels from the numba
cache (measured separately: the warm-up column).

Usage: .venv/bin/python benchmarks/bench_cluster.py [--scene demo-output] [--cost mi] [--memory 400]
       [--workers 1 2] [--worker-threads 1]
(``make demo`` writes demo-output/.)
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _link() -> str:
    root = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
    (root / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
    return str(root)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", type=Path, default=REPO / "demo-output")
    p.add_argument("--cost", default="mi")
    p.add_argument("--memory", type=float, default=400.0)
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    p.add_argument("--worker-threads", type=int, default=1,
                   help="NUMBA_NUM_THREADS (and OpenMP/BLAS threads) in each worker; 0: numba's default (a thread "
                        "per core in every worker)")
    a = p.parse_args(argv)
    ref, tgt = a.scene / "sar_rpc.vrt", a.scene / "optical_adjusted.vrt"
    if not ref.is_file() or not tgt.is_file():
        print(f"{a.scene} lacks sar_rpc.vrt / optical_adjusted.vrt: run `make demo` first.")
        return 1
    link = _link()
    sys.path.insert(0, link)
    os.environ["PYTHONPATH"] = os.pathsep.join(x for x in (link, os.environ.get("PYTHONPATH")) if x)
    os.environ.setdefault("PROJ_DATA", "/usr/share/proj")
    import distributed
    import numpy as np

    from sar_optical_stereo.core.matching.sweep import SweepParams
    from sar_optical_stereo.core.matching.tiles import plan_sweep, run_sweep
    from sar_optical_stereo.core.parallel import worker_environment

    levels = 1 if a.cost == "census" else 3
    plan = plan_sweep(str(ref), str(tgt), h_min=535.0, h_max=628.0, memory_limit_mb=a.memory,
                      params=SweepParams(cost=a.cost, levels=levels))
    run_sweep(plan)  # numba kernels compiled or loaded here
    t0 = time.perf_counter()
    here = run_sweep(plan)
    t_here = time.perf_counter() - t0
    print(f"scene={a.scene.name} cost={a.cost} tiles={plan.n_tiles} tile_size={plan.tile_size} "
          f"memory_limit_mb={a.memory:g} worker_numba_threads={a.worker_threads or 'default'} cores={os.cpu_count()}")
    print(f"in_process_s={t_here:.2f} tiles_per_s={plan.n_tiles / t_here:.3f}")
    for n in a.workers:
        cluster = distributed.LocalCluster(n_workers=n, processes=True, threads_per_worker=1, dashboard_address=None,
                                           scheduler_kwargs={"dashboard_address": ":0"}, silence_logs=logging.ERROR,
                                           env=worker_environment(threads=a.worker_threads) if a.worker_threads else {})
        try:
            with distributed.Client(cluster) as client:
                t0 = time.perf_counter()
                run_sweep(plan, scheduler=client)  # first run: each worker loads the kernels
                t_first = time.perf_counter() - t0
                t0 = time.perf_counter()
                there = run_sweep(plan, scheduler=client)
                t_there = time.perf_counter() - t0
        finally:
            cluster.close()
        same = np.array_equal(here.height, there.height, equal_nan=True)
        print(f"workers={n} cluster_s={t_there:.2f} (first run {t_first:.2f}) tiles_per_s={plan.n_tiles / t_there:.3f} "
              f"ratio_cluster_vs_in_process={t_there / t_here:.2f} bit_identical={same}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
