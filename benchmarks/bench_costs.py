"""Matching costs side by side on simulated SAR-optical scenes with known truth: how much of the city each one
reconstructs.

For each scene (the default preset, seeds and SAR looks as given; simulated once into ``--cache``) and each
cost, the height sweep (`sgm_point_cloud`, the SAR RPC as reference, the optical image with its true RPC, the
scene's DEM +- 20 m, 16 paths, LR check) is run and its cloud compared with the scene's truth
(``tools/scene_truth.coverage``, 1 m cells): the points, their median abs(dz) inside the imaged area, and the
share of the imaged area's cells (``area``), of the cells both sensors see (``joint``) and of the roof cells
(``roof``) that hold a point within 1 m of the truth; the run's wall time.

Usage: .venv/bin/python benchmarks/bench_costs.py [--seeds 19 42] [--looks 1 4] [--costs census mi ...]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from _children import REPO, link, runner

#: the settings compared: name -> (cost, levels, SweepParams keywords[, whose pixels are matched]); all but the
#: last on the SAR image's pixels
SETTINGS = {
    "census": ("census", 1, {}),
    "mi": ("mi", 3, {"p1": 30, "p2": 192}),
    "weighted": ("weighted", 3, {"p1": 30, "p2": 192}),
    "structure": ("structure", 3, {"p1": 30, "p2": 192, "p2_gamma": 0.0}),
    "structure+mi": ("structure+mi", 3, {"p1": 30, "p2": 192, "alpha": 0.7}),
    "mi, optical grid": ("mi", 3, {"p1": 30, "p2": 192}, "auto"),
}


def simulate_child(folder: Path, seed: int, looks: float) -> dict:
    sys.path.insert(0, link())
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate, write_simulation

    t0 = time.perf_counter()
    sim = simulate(SimulationParameters(preset="default", seed=seed, sar_looks=looks))
    write_simulation(sim, folder)
    return {"s": time.perf_counter() - t0, "joint": sim.figures["joint_visibility_fraction"]}


def match_child(folder: Path, setting: str) -> dict:
    sys.path.insert(0, link())
    sys.path.insert(0, str(REPO / "tools"))
    from scene_truth import coverage

    from sar_optical_stereo.core.io.dem import Dem
    from sar_optical_stereo.core.matching.sweep import SweepParams
    from sar_optical_stereo.core.matching.tiles import plan_sweep
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    cost, levels, extra, *grid = SETTINGS[setting]
    out = Path(tempfile.mkdtemp(prefix="sarstereo-bench-costs-"))
    t0 = time.perf_counter()
    plan = plan_sweep(str(folder / "sar_rpc.vrt"), str(folder / "optical_true.vrt"),
                      dem=Dem.open(str(folder / "dem.tif")), dem_margin=20.0,
                      params=SweepParams(cost=cost, levels=levels, **extra), grid_image=(grid or ["reference"])[0])
    sgm_point_cloud(plan, PointCloudOutputs(las=str(out / "pc.las")))
    return {"s": time.perf_counter() - t0, **coverage(out / "pc.las", folder)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[19, 42])
    p.add_argument("--looks", type=float, nargs="+", default=[1.0, 4.0])
    p.add_argument("--costs", nargs="+", default=list(SETTINGS), choices=list(SETTINGS))
    p.add_argument("--cache", type=Path, default=REPO / "build" / "bench-scenes")
    p.add_argument("--child", choices=["simulate", "match"])
    p.add_argument("--folder", type=Path)
    p.add_argument("--seed", type=int)
    p.add_argument("--look", type=float)
    p.add_argument("--setting")
    a = p.parse_args(argv)
    if a.child == "simulate":
        print(json.dumps(simulate_child(a.folder, a.seed, a.look)))
        return 0
    if a.child == "match":
        print(json.dumps(match_child(a.folder, a.setting)))
        return 0
    run = runner(__file__)

    print("scene                 cost              points   median_m  area   joint  roof   time_s")
    for seed in a.seeds:
        for looks in a.looks:
            folder = a.cache / f"default-seed{seed}-looks{looks:g}"
            if not (folder / "visibility.tif").is_file():
                sim = run("--child", "simulate", "--folder", str(folder), "--seed", str(seed), "--look", str(looks))
                print(f"# simulated {folder.name} in {sim['s']:.0f} s; both sensors see {sim['joint']:.0%}")
            for setting in a.costs:
                r = run("--child", "match", "--folder", str(folder), "--setting", setting)
                print(f"{folder.name:21s} {setting:16s} {r['points']:8d} {r['median_abs_dz_m']:8.2f} "
                      f"{r['area']:6.1%} {r['joint']:6.1%} {r['roof']:6.1%} {r['s']:7.1f}")
    print("(shares: 1 m cells of the imaged area / of those both sensors see / of the roofs, with a point within "
          "1 m of the truth; the optical image's true RPC)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
