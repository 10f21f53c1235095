"""Time and peak memory of the point-cloud run against scene size: the simulator's small, default and large
scenes (200 m x 200 m, 1 km x 1.5 km, 4 km x 4 km).

Each scene is simulated once into ``build/scenes/<preset>`` (the large one in about 1.5 min on 2 cores) with its
SAR RPC fitted to the rigorous model; then, in a fresh process per scene, ``sgm_point_cloud`` (the core of
``sarstereo:sgmpointcloud``) runs with the scene's SRTM-like DEM +- 20 m, MI with 3 levels, P1 30, P2 192,
``MEMORY_LIMIT_MB`` 1500, writing the LAS, the DSM and the height map.  Prints per scene: SAR pixels, tiles,
the run's wall time, the process's peak RSS, points and their accuracy against the truth DSM; writes
docs/images/scale.png (time and peak memory against the SAR pixels).

Usage: .venv/bin/python benchmarks/bench_scale.py [--presets small default large]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SCENES = REPO / "build" / "scenes"


def _link() -> str:
    root = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
    (root / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
    return str(root)


def make_scene(preset: str) -> tuple[Path, float]:
    """The scene's folder (simulated now if missing) and the simulation's time (s; 0 if it was there)."""
    folder = SCENES / preset
    if (folder / "sar_rpc.vrt").is_file():
        return folder, 0.0
    sys.path.insert(0, _link())
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.rpc.io import write_rpc_vrt
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate, write_simulation

    t0 = time.perf_counter()
    sim = simulate(SimulationParameters(preset=preset))
    write_simulation(sim, folder)
    rpc, _ = fit_rpc_to_model(read_sar_metadata(folder / "sar.json"), float(sim.scene.dsm.min()) - 40,
                              float(sim.scene.dsm.max()) + 40)
    rpc.source = "benchmarks/bench_scale.py"
    write_rpc_vrt(folder / "sar.tif", rpc, folder / "sar_rpc.vrt", metadata={"SARSTEREO_RPC": rpc.source})
    return folder, time.perf_counter() - t0


def _peak_mb() -> float:
    """This process's peak resident memory (MB): VmHWM, which starts afresh at exec (ru_maxrss would carry the
    parent's peak over fork and exec, e.g. the simulation's)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return float(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def child(folder: Path) -> dict:
    sys.path.insert(0, _link())
    import numpy as np
    from osgeo import gdal

    from sar_optical_stereo.core.io.dem import Dem
    from sar_optical_stereo.core.matching.sweep import SweepParams
    from sar_optical_stereo.core.matching.tiles import plan_sweep
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    sys.path.insert(0, str(REPO / "tools"))
    from scene_truth import height_errors

    out = Path(tempfile.mkdtemp(prefix="sarstereo-scale-"))
    t0 = time.perf_counter()
    plan = plan_sweep(str(folder / "sar_rpc.vrt"), str(folder / "optical_true.vrt"),
                      dem=Dem.open(folder / "dem.tif", vertical_datum="auto"), dem_margin=20.0,
                      memory_limit_mb=1500.0, params=SweepParams(cost="mi", levels=3, p1=30, p2=192))
    run = sgm_point_cloud(plan, PointCloudOutputs(str(out / "pc.las"), str(out / "dsm.tif"), str(out / "h.tif")))
    wall = time.perf_counter() - t0
    peak = _peak_mb()  # the run's, not the check's below
    dz, _ = height_errors(out / "pc.las", folder / "truth_dsm.tif")
    ds = gdal.Open(str(folder / "sar.tif"))
    return {"sar_px": ds.RasterXSize * ds.RasterYSize, "sar_size": [ds.RasterXSize, ds.RasterYSize],
            "tiles": plan.n_tiles, "hyps": plan.heights.n, "wall_s": wall, "match_s": run.summary["match_seconds"],
            "peak_mb": peak, "points": run.summary["count"],
            "valid": run.summary["valid_fraction"], "median_m": float(np.median(dz)),
            "within_1m": float(np.mean(dz <= 1.0))}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--presets", nargs="+", default=["small", "default", "large"])
    p.add_argument("--child", type=Path)
    a = p.parse_args(argv)
    if a.child is not None:
        print(json.dumps(child(a.child)))
        return 0
    env = dict(os.environ)
    env.setdefault("PROJ_DATA", "/usr/share/proj")
    env.setdefault("SARSTEREO_NUMBA_CACHE_DIR", str(REPO / "build" / "numba-cache"))
    rows = []
    for preset in a.presets:
        folder, t_sim = make_scene(preset)
        proc = subprocess.run([sys.executable, __file__, "--child", str(folder)], capture_output=True, text=True,
                              env=env)
        if proc.returncode != 0:
            raise SystemExit(proc.stdout + proc.stderr)
        r = json.loads(proc.stdout.strip().splitlines()[-1])
        r["preset"], r["simulated_s"] = preset, t_sim
        rows.append(r)
        print(f"preset={preset} sar={r['sar_size'][0]}x{r['sar_size'][1]} ({r['sar_px'] / 1e6:.2f} Mpx) "
              f"tiles={r['tiles']} hypotheses={r['hyps']} wall_s={r['wall_s']:.1f} match_s={r['match_s']:.1f} "
              f"peak_rss_mb={r['peak_mb']:.0f} points={r['points']} valid={r['valid']:.3f} "
              f"median_abs_dz_m={r['median_m']:.2f} within_1m={r['within_1m']:.3f}"
              + (f" simulated_s={t_sim:.0f}" if t_sim else ""))
    if len(rows) > 1:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        px = [r["sar_px"] / 1e6 for r in rows]
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        ax.plot(px, [r["wall_s"] for r in rows], "o-", color="#3182bd", label="wall time (s)")
        ax.set_xlabel("SAR reference (Mpx)")
        ax.set_ylabel("wall time (s)", color="#3182bd")
        bx = ax.twinx()
        bx.plot(px, [r["peak_mb"] for r in rows], "s--", color="#e6550d", label="peak RSS (MB)")
        bx.set_ylabel("peak RSS (MB)", color="#e6550d")
        for r, x in zip(rows, px):
            ax.annotate(r["preset"], (x, r["wall_s"]), textcoords="offset points", xytext=(4, 6), fontsize=8)
        ax.set_title("sgm_point_cloud, MI 3 levels, DEM +- 20 m, MEMORY_LIMIT_MB 1500 (2 cores)", fontsize=9)
        fig.tight_layout()
        fig.savefig(REPO / "docs" / "images" / "scale.png", dpi=110)
        print(f"wrote {REPO / 'docs' / 'images' / 'scale.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
