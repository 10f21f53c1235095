"""Speed and memory of the accuracy assessment (core/accuracy: k = 6 point-to-plane distances + statistics).

A synthetic town: rolling terrain with box buildings (5-30 m) and their vertical walls, 1.4 x 1.4 km; the
reference (LiDAR-like) samples it with N(0, 5 cm) noise at ~5 points per m^2 (10 million points), the
evaluated cloud (2 million points) with N(0, 50 cm) noise.  Prints the time of the k-d tree, of the whole
``plane_distances`` and of ``accuracy_statistics``, the peak memory (``ru_maxrss``; the clouds themselves are
~300 MB of it), and as the floor the bare scipy ``cKDTree`` build + k = 6 query of the same points (what any
kNN-based method pays; Open3D / PDAL are not in the environment to compare with).

Goal: <= 60 s and <= 4 GB on 2 cores.

Usage: .venv/bin/python benchmarks/bench_accuracy.py [--reference 10000000] [--evaluated 2000000]
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def _link() -> str:
    root = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
    (root / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
    return str(root)


def surface(x, y, rng_seed=5, size=1400.0):
    """Terrain (tens of metres of relief) plus box buildings on a 40 m grid (cells that hold one)."""
    z = 520.0 + 15.0 * np.sin(x / 210.0) * np.cos(y / 170.0) + 0.01 * x
    rng = np.random.default_rng(rng_seed)
    cells = int(size // 40) + 1
    has = rng.random((cells, cells)) < 0.5
    height = rng.uniform(5.0, 30.0, (cells, cells))
    ci = np.clip((x // 40).astype(np.int64), 0, cells - 1)
    cj = np.clip((y // 40).astype(np.int64), 0, cells - 1)
    fx, fy = x - ci * 40.0, y - cj * 40.0
    inside = has[ci, cj] & (fx > 8) & (fx < 32) & (fy > 8) & (fy < 32)
    return z + np.where(inside, height[ci, cj], 0.0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--reference", type=int, default=10_000_000)
    ap.add_argument("--evaluated", type=int, default=2_000_000)
    ap.add_argument("--size", type=float, default=1400.0)
    args = ap.parse_args()
    sys.path.insert(0, _link())
    from sar_optical_stereo.core.accuracy import accuracy_statistics, plane_distances
    from sar_optical_stereo.core.progress import CallbackProgress

    rng = np.random.default_rng(1)
    x0, y0 = 691_000.0, 5_334_000.0
    ref = np.empty((args.reference, 3))
    ref[:, 0] = rng.uniform(0, args.size, args.reference)
    ref[:, 1] = rng.uniform(0, args.size, args.reference)
    ref[:, 2] = surface(ref[:, 0], ref[:, 1], size=args.size) + rng.normal(0, 0.05, args.reference)
    q = np.empty((args.evaluated, 3))
    q[:, 0] = rng.uniform(0, args.size, args.evaluated)
    q[:, 1] = rng.uniform(0, args.size, args.evaluated)
    q[:, 2] = surface(q[:, 0], q[:, 1], size=args.size) + rng.normal(0, 0.5, args.evaluated)
    ref[:, 0] += x0
    ref[:, 1] += y0
    q[:, 0] += x0
    q[:, 1] += y0
    rss_data = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    marks = {}
    t0 = time.perf_counter()

    def on_progress(f):
        if f >= 0.05 and "tree" not in marks:
            marks["tree"] = time.perf_counter() - t0

    dist = plane_distances(q, ref, k=6, progress=CallbackProgress(on_progress))
    t_dist = time.perf_counter() - t0
    t1 = time.perf_counter()
    stats = accuracy_statistics(dist)
    t_stats = time.perf_counter() - t1
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    from sar_optical_stereo.core.accuracy import Cloud, assess

    t3 = time.perf_counter()
    result = assess(Cloud(q[:, 0], q[:, 1], q[:, 2], "EPSG:32632"),
                    Cloud(ref[:, 0], ref[:, 1], ref[:, 2], "EPSG:32632"))
    t_assess = time.perf_counter() - t3
    rss_assess = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    from scipy.spatial import cKDTree

    t2 = time.perf_counter()
    tree = cKDTree(ref - ref.mean(axis=0), leafsize=16, balanced_tree=False, compact_nodes=False)
    t_build = time.perf_counter() - t2
    tree.query(q - ref.mean(axis=0), k=6, workers=-1)
    t_floor = time.perf_counter() - t2

    print(f"cores: {len(os.sched_getaffinity(0))}; {args.reference:,} reference, {args.evaluated:,} evaluated points")
    print(f"plane_distances: {t_dist:.1f} s (k-d tree {marks.get('tree', float('nan')):.1f} s), "
          f"accuracy_statistics: {t_stats:.2f} s, total {t_dist + t_stats:.1f} s (goal <= 60 s)")
    print(f"peak memory {rss:.0f} MB (the clouds alone: {rss_data:.0f} MB; goal <= 4096 MB)")
    print(f"assess (footprint test + distances + statistics): {t_assess:.1f} s, peak {rss_assess:.0f} MB, "
          f"{result.before.n_evaluated:,} used")
    print(f"floor, scipy cKDTree build + k=6 query alone: {t_floor:.1f} s (build {t_build:.1f} s)")
    print(f"figures: used {stats.n_evaluated:,}, excluded {stats.excluded_by_reason}, STD XYZ "
          f"{tuple(round(v, 3) for v in stats.std)} m, q50 |d| {stats.q50:.3f} m (noise 0.5 m: 0.337 m on flat ground)")


if __name__ == "__main__":
    main()
