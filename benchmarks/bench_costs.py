"""Matching costs side by side on simulated SAR-optical scenes with known truth: how much of the city each one
reconstructs, and how accurately.

For each scene (the default preset, seeds, SAR looks and SAR radiometries as given; simulated once into
``--cache``) and each setting, the height sweep (`sgm_point_cloud`, the SAR RPC as reference, the optical image
with its true RPC, the scene's DEM +- 20 m, 16 paths, LR check) is run and its cloud compared with the scene's
truth (``tools/scene_truth.coverage``, 1 m cells): the points, their median abs(dz) inside the imaged area, the
share of the imaged area's cells (``area``), of the cells both sensors see (``joint``) and of the roof cells
(``roof``) that hold a point within 1 m of the truth; the shares of the points within 1 and 2 disparity pixels
(the scene's parallax along the matched curves: the optical image's on the SAR's pixels, the SAR's on the
optical's); the accuracy against the scene's LiDAR cloud as ``pointcloudaccuracy`` gives it (RMSE of the Z
component, all points and after the DEM filter, 5 m); the run's wall time.

``--alpha`` instead draws the paper's figure "Performance of MI, Census, and weighted sum" for one scene: the
weighted cost ``alpha MI + (1 - alpha) Census`` for alpha from 0 (Census) to 1 (MI), the RMSE of the heights
(points within 5 m of the truth) and the share of outliers (more than 5 m off), with the other costs as marks;
the PNG goes to ``--figure`` (``build/bench-costs-alpha.png``; the README's is ``docs/images/bench_costs_alpha.png``).

Usage: .venv/bin/python benchmarks/bench_costs.py [--seeds 19 42] [--looks 1 4] [--radiometry basic vhr]
       [--costs census mi ...] | --alpha [--seeds 19] [--looks 1]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from _children import REPO, link, runner

#: the settings compared: name -> (cost, levels, SweepParams keywords[, whose pixels are matched]); without a
#: grid, on the SAR image's pixels
SETTINGS = {
    "census": ("census", 1, {}),
    "mi": ("mi", 3, {"p1": 30, "p2": 192}),
    "weighted": ("weighted", 3, {"p1": 30, "p2": 192}),
    "structure": ("structure", 3, {"p1": 30, "p2": 192, "p2_gamma": 0.0}),
    "structure+mi": ("structure+mi", 3, {"p1": 30, "p2": 192, "alpha": 0.7}),
    "mi, optical grid": ("mi", 3, {"p1": 30, "p2": 192}, "auto"),
    "weighted, optical grid": ("weighted", 3, {"p1": 30, "p2": 192}, "auto"),
    "structure+mi, optical grid": ("structure+mi", 3, {"p1": 30, "p2": 192, "alpha": 0.7}, "auto"),
}
DEFAULT_SETTINGS = ["census", "mi", "weighted", "structure+mi", "mi, optical grid", "weighted, optical grid"]
ALPHAS = (0.0, 0.25, 0.5, 0.75, 1.0)


def simulate_child(folder: Path, seed: int, looks: float, radiometry: str) -> dict:
    sys.path.insert(0, link())
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate, write_simulation

    t0 = time.perf_counter()
    sim = simulate(SimulationParameters(preset="default", seed=seed, sar_looks=looks, sar_radiometry=radiometry))
    write_simulation(sim, folder)
    return {"s": time.perf_counter() - t0, "joint": sim.figures["joint_visibility_fraction"]}


def setting_of(name: str):
    """(cost, levels, keywords, grid) of a setting name, ``weighted a=0.25`` included (on the optical grid)."""
    if name.startswith("weighted a="):
        return "weighted", 3, {"p1": 30, "p2": 192, "alpha": float(name.split("=")[1])}, "auto"
    cost, levels, extra, *grid = SETTINGS[name]
    return cost, levels, extra, (grid or ["reference"])[0]


def lidar_accuracy(las: Path, folder: Path) -> dict:
    """RMSE Z against the scene's LiDAR (k = 6 planes), all points and after the 5 m DEM filter."""
    from sar_optical_stereo.core.accuracy.assess import assess
    from sar_optical_stereo.core.accuracy.cloud import read_cloud
    from sar_optical_stereo.core.io.dem import Dem

    result = assess(read_cloud(str(las)), read_cloud(str(folder / "reference.las")),
                    dem=Dem.open(str(folder / "dem.tif")), dem_threshold=5.0)
    return {"lidar_rmse_z_m": result.before.rmse[2], "lidar_n": result.before.n_evaluated,
            "lidar_rmse_z_filtered_m": result.after.rmse[2], "lidar_n_filtered": result.after.n_evaluated,
            "lidar_q50_m": result.before.q50}


def match_child(folder: Path, setting: str) -> dict:
    sys.path.insert(0, link())
    sys.path.insert(0, str(REPO / "tools"))
    from scene_truth import coverage

    from sar_optical_stereo.core.io.dem import Dem
    from sar_optical_stereo.core.matching.sweep import SweepParams
    from sar_optical_stereo.core.matching.tiles import plan_sweep
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    cost, levels, extra, grid = setting_of(setting)
    out = Path(tempfile.mkdtemp(prefix="sarstereo-bench-costs-"))
    t0 = time.perf_counter()
    plan = plan_sweep(str(folder / "sar_rpc.vrt"), str(folder / "optical_true.vrt"),
                      dem=Dem.open(str(folder / "dem.tif")), dem_margin=20.0,
                      params=SweepParams(cost=cost, levels=levels, **extra), grid_image=grid)
    sgm_point_cloud(plan, PointCloudOutputs(las=str(out / "pc.las")))
    seconds = time.perf_counter() - t0
    geometry = json.loads((folder / "truth.json").read_text())["geometry"]
    # the parallax along the matched curves: in the optical image on the SAR's pixels, in the SAR's on the optical's
    # (the reference is the SAR image: "auto" matches on the optical image's pixels)
    px_per_m = geometry["epipolar_parallax_optical_px_per_m" if grid == "reference" else
                        "epipolar_parallax_sar_px_per_m"]
    las = out / "pc.las"
    return {"s": seconds, **coverage(las, folder, px_per_m=px_per_m), **lidar_accuracy(las, folder)}


def scene_folder(cache: Path, seed: int, looks: float, radiometry: str) -> Path:
    return cache / (f"default-seed{seed}-looks{looks:g}" + ("" if radiometry == "basic" else f"-{radiometry}"))


def alpha_figure(rows: list[dict], marks: list[dict], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.2))
    a = [r["alpha"] for r in rows]
    ax.plot(a, [r["rmse_inliers_m"] for r in rows], "o-", color="tab:blue", label="RMSE of the heights (|dz| <= 5 m)")
    ax.set_xlabel("alpha (weighted = alpha MI + (1 - alpha) Census)")
    ax.set_ylabel("RMSE (m)", color="tab:blue")
    ax2 = ax.twinx()
    ax2.plot(a, [100 * r["outliers"] for r in rows], "s--", color="tab:red", label="outliers (|dz| > 5 m)")
    ax2.set_ylabel("outliers (% of the points)", color="tab:red")
    for m in marks:
        ax.plot([m["x"]], [m["rmse_inliers_m"]], "^", color="tab:blue", ms=9)
        ax2.plot([m["x"]], [100 * m["outliers"]], "v", color="tab:red", ms=9)
        ax.annotate(m["name"], (m["x"], m["rmse_inliers_m"]), textcoords="offset points", xytext=(4, 6), fontsize=8)
    for r in rows:
        ax2.annotate(f"{r['points'] / 1000:.0f}k pts", (r["alpha"], 100 * r["outliers"]), textcoords="offset points",
                     xytext=(-12, -14), fontsize=7, color="tab:red")
    lines = ax.get_lines()[:1] + ax2.get_lines()[:1]
    ax.legend(lines, [ln.get_label() for ln in lines], loc="upper center", fontsize=8)
    ax.set_xticks(list(ALPHAS) + [m["x"] for m in marks])
    ax.set_xticklabels([f"{x:g}" for x in ALPHAS] + [m["name"] for m in marks], fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[19, 42])
    p.add_argument("--looks", type=float, nargs="+", default=[1.0, 4.0])
    p.add_argument("--radiometry", nargs="+", default=["basic", "vhr"], choices=["basic", "vhr"])
    p.add_argument("--costs", nargs="+", default=DEFAULT_SETTINGS, choices=list(SETTINGS))
    p.add_argument("--alpha", action="store_true", help="the paper's figure: weighted cost over alpha, one scene")
    p.add_argument("--figure", type=Path, default=REPO / "build" / "bench-costs-alpha.png")
    p.add_argument("--cache", type=Path, default=REPO / "build" / "bench-scenes")
    p.add_argument("--child", choices=["simulate", "match"])
    p.add_argument("--folder", type=Path)
    p.add_argument("--seed", type=int)
    p.add_argument("--look", type=float)
    p.add_argument("--radio", default="basic")
    p.add_argument("--setting")
    a = p.parse_args(argv)
    if a.child == "simulate":
        print(json.dumps(simulate_child(a.folder, a.seed, a.look, a.radio)))
        return 0
    if a.child == "match":
        print(json.dumps(match_child(a.folder, a.setting)))
        return 0
    run = runner(__file__)

    def scene(seed, looks, radiometry):
        folder = scene_folder(a.cache, seed, looks, radiometry)
        if not (folder / "visibility.tif").is_file():
            sim = run("--child", "simulate", "--folder", str(folder), "--seed", str(seed), "--look", str(looks),
                      "--radio", radiometry)
            print(f"# simulated {folder.name} in {sim['s']:.0f} s; both sensors see {sim['joint']:.0%}", flush=True)
        return folder

    if a.alpha:
        folder = scene(a.seeds[0], a.looks[0], a.radiometry[0])
        print("alpha  points   median_m  rmse_m  outliers  joint  roof   lidar_rmse_z  time_s")
        rows = []
        for alpha in ALPHAS:
            r = run("--child", "match", "--folder", str(folder), "--setting", f"weighted a={alpha:g}")
            rows.append({"alpha": alpha, **r})
            print(f"{alpha:5.2f} {r['points']:8d} {r['median_abs_dz_m']:8.2f} {r['rmse_inliers_m']:7.2f} "
                  f"{r['outliers']:8.1%} {r['joint']:6.1%} {r['roof']:6.1%} {r['lidar_rmse_z_m']:10.2f} "
                  f"{r['s']:8.1f}", flush=True)
        marks = []
        for x, name in ((1.25, "structure+mi, optical grid"),):
            r = run("--child", "match", "--folder", str(folder), "--setting", name)
            marks.append({"x": x, "name": "structure+mi", **r})
            print(f"{name}: {r['points']} points, median {r['median_abs_dz_m']:.2f} m, RMSE {r['rmse_inliers_m']:.2f} "
                  f"m, outliers {r['outliers']:.1%}", flush=True)
        path = a.figure
        alpha_figure(rows, marks, path, f"{folder.name}: the weighted cost on the optical image's pixels "
                                        f"(3 levels, P1 30, P2 192, LR check)")
        print(f"figure: {path}")
        return 0

    print("scene                       cost                        points median_m area   joint  roof   "
          "1px    2px    rmseZ  rmseZf time_s")
    for seed in a.seeds:
        for looks in a.looks:
            for radiometry in a.radiometry:
                folder = scene(seed, looks, radiometry)
                for setting in a.costs:
                    r = run("--child", "match", "--folder", str(folder), "--setting", setting)
                    print(f"{folder.name:27s} {setting:26s} {r['points']:8d} {r['median_abs_dz_m']:6.2f} "
                          f"{r['area']:6.1%} {r['joint']:6.1%} {r['roof']:6.1%} {r['within_1px']:6.1%} "
                          f"{r['within_2px']:6.1%} {r['lidar_rmse_z_m']:6.2f} {r['lidar_rmse_z_filtered_m']:6.2f} "
                          f"{r['s']:6.1f}", flush=True)
    print("(area/joint/roof: 1 m cells of the imaged area / of those both sensors see / of the roofs, with a point "
          "within 1 m of the truth; 1px/2px: the points within 1 and 2 disparity pixels; rmseZ/rmseZf: RMSE of Z "
          "against the scene's LiDAR, all points / after the 5 m DEM filter; the optical image's true RPC)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
