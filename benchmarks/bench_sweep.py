"""Speed and memory of the height sweep (``sarstereo:sgmpointcloud``'s core) on the sample scene, with
OpenCV's StereoSGBM on a rectified pair of the same size and number of hypotheses as the peer.

Prints, for the default sample scene (SAR reference 823 x 1691 px, the adjusted optical target, heights
535..628 m, 172 hypotheses): the whole run (tiles, points, LAS, DSM, height map) warm; the first run in a
fresh process with the numba cache warm; the share of the RPC-chain geometry (lattice) in it; the peak memory
against the plan's estimate; the points' accuracy against the simulator's truth DSM (the README's miss:
Census on this SAR-optical pair, median abs(dz) 14 m); OpenCV SGBM (HH, 16 paths) on a 823 x 1691 pair with
176 disparities.

Usage: .venv/bin/python benchmarks/bench_sweep.py [--scene demo-output] [--cost census]
(``make demo`` writes demo-output/.)  Each configuration runs in its own process.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import tempfile
import time
from pathlib import Path

from _children import REPO, link, runner


def child(scene: Path, cost: str, runs: int) -> dict:
    sys.path.insert(0, link())
    from sar_optical_stereo.core.matching.sweep import SweepGeometry, SweepParams
    from sar_optical_stereo.core.matching.tiles import open_rpc, plan_sweep
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    ref, tgt = str(scene / "sar_rpc.vrt"), str(scene / "optical_adjusted.vrt")
    params = SweepParams(cost=cost, levels=1 if cost == "census" else 3)
    times = []
    out = Path(tempfile.mkdtemp(prefix="sarstereo-bench-out-"))
    summary = None
    for _ in range(runs):
        t0 = time.perf_counter()
        plan = plan_sweep(ref, tgt, h_min=535.0, h_max=628.0, params=params)
        run = sgm_point_cloud(plan, PointCloudOutputs(str(out / "pc.las"), str(out / "dsm.tif"),
                                                      str(out / "h.tif")))
        times.append(time.perf_counter() - t0)
        summary = run.summary
    # the geometry's share: the lattice of the biggest tile, alone
    rmodel, _, _ = open_rpc(ref, "reference")
    tmodel, _, _ = open_rpc(tgt, "target")
    job = max(plan.jobs, key=lambda j: j.grid.width * j.grid.height)
    t0 = time.perf_counter()
    geom = SweepGeometry(rmodel, tmodel, job.grid, job.heights)
    for k in range(job.heights.n):
        geom.positions(k)
    t_geom = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    truth = next((p for p in (scene / "truth_dsm.tif", scene / "sample_scene" / "truth_dsm.tif") if p.is_file()),
                 scene / "truth_dsm.tif")  # make demo keeps the scene in sample_scene/
    accuracy = _against_truth(out / "pc.las", truth)
    return {"accuracy": accuracy,
            "first": times[0], "warm": min(times[1:]) if len(times) > 1 else None, "points": summary["count"],
            "valid": summary["valid_fraction"], "tiles": plan.n_tiles, "hyps": plan.heights.n,
            "estimate_mb": plan.memory_mb, "peak_mb": peak, "geometry_s": t_geom, "geometry_error_px":
            geom.error_px, "match_s": summary["match_seconds"]}


def _against_truth(las_path: Path, truth_path: Path) -> dict | None:
    """Each point's height minus the simulator's truth DSM at its position: median and 25 % quantile of
    abs(dz) (m), the fraction within 1 m (None without a truth DSM)."""
    if not truth_path.is_file():
        return None
    import numpy as np

    sys.path.insert(0, str(REPO / "tools"))
    from scene_truth import height_errors

    dz, _ = height_errors(las_path, truth_path)
    return {"median_m": float(np.median(dz)), "q25_m": float(np.percentile(dz, 25)),
            "within_1m": float(np.mean(dz <= 1.0))}


def opencv_child() -> dict:
    import cv2
    import numpy as np

    rng = np.random.default_rng(0)
    left = (rng.random((1691, 823 + 176)) * 255).astype(np.uint8)
    left = cv2.GaussianBlur(left, (0, 0), 1.0)
    right = np.roll(left, -20, axis=1)
    sgbm = cv2.StereoSGBM_create(minDisparity=0, numDisparities=176, blockSize=1, P1=8, P2=32,
                                 mode=cv2.STEREO_SGBM_MODE_HH)
    sgbm.compute(left, right)
    t0 = time.perf_counter()
    sgbm.compute(left, right)
    return {"opencv_hh_s": time.perf_counter() - t0}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", type=Path, default=REPO / "demo-output")
    p.add_argument("--cost", default="census")
    p.add_argument("--child", choices=["sweep", "opencv"])
    p.add_argument("--runs", type=int, default=2)
    a = p.parse_args(argv)
    if a.child == "sweep":
        print(json.dumps(child(a.scene, a.cost, a.runs)))
        return 0
    if a.child == "opencv":
        print(json.dumps(opencv_child()))
        return 0
    if not (a.scene / "sar_rpc.vrt").is_file() or not (a.scene / "optical_adjusted.vrt").is_file():
        print(f"{a.scene} lacks sar_rpc.vrt / optical_adjusted.vrt: run `make demo` first.")
        return 1
    run = runner(__file__)

    cv = run("--child", "opencv")
    r = run("--child", "sweep", "--scene", str(a.scene), "--cost", a.cost, "--runs", str(a.runs))
    print(f"scene={a.scene.name} cost={a.cost} tiles={r['tiles']} hypotheses={r['hyps']} points={r['points']} "
          f"valid={r['valid']:.3f}")
    print(f"first_run_s={r['first']:.2f} (numba cache warm, fresh process) warm_s={r['warm']:.2f} "
          f"match_s={r['match_s']:.2f}")
    print(f"geometry_s={r['geometry_s']:.2f} (lattice + {r['hyps']} slices of the biggest tile; "
          f"interpolation within {r['geometry_error_px']:.4f} px)")
    print(f"peak_mb={r['peak_mb']:.0f} estimate_mb={r['estimate_mb']:.0f}")
    acc = r["accuracy"]
    if acc is not None:  # the README's goal for SAR-optical matching: median <= 1 m, q25 <= 0.3 m
        print(f"accuracy against the truth DSM: median_abs_dz_m={acc['median_m']:.2f} q25_m={acc['q25_m']:.2f} "
              f"within_1m={acc['within_1m']:.3f} (goal: median <= 1 m, q25 <= 0.3 m, points on >= 50 % of "
              f"the area both sensors see)")
    print(f"opencv_hh_s={cv['opencv_hh_s']:.2f} (StereoSGBM HH on 823 x 1691 x 176; the same SGM work on a "
          "rectified pair, without geometry, LR check, sub-pixel or outputs)")
    print(f"ratio_warm_vs_opencv_hh={r['warm'] / cv['opencv_hh_s']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
