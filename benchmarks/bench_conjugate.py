"""Conjugate suggestion (tie-point tool): accuracy against the simulator's truth, and time per click.

For each scene (the default preset, then the small one) the SAR amplitude is the reference,
with the SAR RPC fitted to the rigorous model over the DSM's heights ± 20 m; the optical image
is the target, with the DELIVERED RPC (biased by +3.2, -2.1 px), as a user has them before the
block adjustment.  Heights: the SAR RPC's range.  Window 41 x 41, margin 6 px.

Two point sets, each compared with its truth optical pixel:

* the scene's tie points (roof corners of flat roofs, the issue's "Done when");
* ground check points: open ground cells (no building or tree within 20 m), visible in both
  images, spread over the imaged area (farthest-point selection), at their DSM height.

Printed per method: the fraction of suggestions within 1 px and 2 px of the truth, the median
error, the median height error (suggested minus true), the median distinctness; then the time
per call (median, 95th percentile, max; the first call, which loads the numba kernels, apart)
and the curve length.  Figures from a loaded machine vary; quote ``cores=``/``cpu=`` with them.

The scenes are simulated once into build/bench-conjugate/ (about 40 s) and reused.
Run: make bench, or .venv/bin/python benchmarks/bench_conjugate.py [--preset small|default|both]
"""

from __future__ import annotations

import argparse
import os
import pickle
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
_link = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
(_link / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
sys.path.insert(0, str(_link))
os.environ.setdefault("PROJ_DATA", "/usr/share/proj")

METHODS = ("mi", "cfog", "mi+cfog")
WINDOW = 41
MARGIN_PX = 6.0
N_GROUND = {"default": 120, "small": 40}
_CACHE_VERSION = 2


def ground_check_points(sim, n: int, flat_radius_cells: int = 40, edge_px: float = 30.0, seed: int = 5) -> list[dict]:
    """Open-ground cells (DSM = terrain within ``flat_radius_cells``), visible in both images, spread out."""
    from scipy import ndimage

    sc = sim.scene
    flat = ndimage.maximum_filter(sc.dsm - sc.terrain, size=2 * flat_radius_cells + 1) < 0.3
    ee, nn = sc.cell_centres()
    e0, e1, n0, n1 = sim.inner_en
    inner = (ee > e0) & (ee < e1) & (nn > n0) & (nn < n1)
    cells = sc.dsm.size  # the cell samples come first in the renders' visibility arrays
    vis = (sim.sar_render.visible[:cells] & sim.optical_render.visible[:cells]).reshape(sc.dsm.shape)
    cand = np.argwhere(flat & inner & vis)
    if cand.size == 0:
        return []
    rng = np.random.default_rng(seed)
    cand = cand[rng.permutation(len(cand))[:5000]]
    e, nth = ee[cand[:, 0], cand[:, 1]], nn[cand[:, 0], cand[:, 1]]
    h = sc.dsm[cand[:, 0], cand[:, 1]]
    lon, lat = (np.asarray(v) for v in sim.to_lonlat(e, nth))
    scol, srow = sim.sar.project(lon, lat, h)
    ocol, orow = sim.camera.project(lon, lat, h)
    (ws, hs), (wo, ho) = sim.sar.image_size, sim.camera.image_size
    ok = (scol > edge_px) & (scol < ws - edge_px) & (srow > edge_px) & (srow < hs - edge_px) \
        & (ocol > edge_px) & (ocol < wo - edge_px) & (orow > edge_px) & (orow < ho - edge_px)
    idx = np.nonzero(ok)[0]
    if idx.size == 0:
        return []
    chosen = [int(idx[0])]
    dist = np.hypot(e[idx] - e[idx[0]], nth[idx] - nth[idx[0]])
    while len(chosen) < min(n, idx.size):
        k = int(idx[np.argmax(dist)])
        chosen.append(k)
        dist = np.minimum(dist, np.hypot(e[idx] - e[k], nth[idx] - nth[k]))
    return [{"id": i + 1, "sar_col": float(scol[k]), "sar_row": float(srow[k]), "opt_col": float(ocol[k]),
             "opt_row": float(orow[k]), "h": float(h[k])} for i, k in enumerate(chosen)]


def load_scene(preset: str) -> dict:
    """The images, models and point sets of a simulated scene (simulated once, then read from the cache)."""
    path = REPO / "build" / "bench-conjugate" / f"{preset}-v{_CACHE_VERSION}.pkl"
    if path.exists():
        with open(path, "rb") as f:
            return pickle.load(f)
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate

    print(f"simulating the {preset} scene into {path} (once)...", flush=True)
    sim = simulate(SimulationParameters(preset=preset))
    lo, hi = float(sim.scene.dsm.min()) - 20.0, float(sim.scene.dsm.max()) + 20.0
    sar_rpc, _ = fit_rpc_to_model(sim.sar, lo, hi)
    wide_rpc, _ = fit_rpc_to_model(sim.sar, lo - 25.0, hi + 25.0)  # for the timing on longer curves
    scene = {"sar_img": np.asarray(sim.sar_amplitude, np.float32), "opt_img": sim.optical_render.image,
             "sar_rpc": sar_rpc, "sar_rpc_wide": wide_rpc, "opt_rpc": sim.optical_rpc_delivered,
             "sar_size": sim.sar.image_size, "opt_size": sim.camera.image_size, "tie_points": sim.tie_points,
             "ground_points": ground_check_points(sim, N_GROUND[preset]),
             "bias_px": (sim.params.bias_col_px, sim.params.bias_row_px)}
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        pickle.dump(scene, f)
    return scene


def evaluate(scene: dict, points: list[dict], method: str) -> dict:
    from sar_optical_stereo.core.errors import SarStereoError
    from sar_optical_stereo.core.matching.conjugate import suggest_conjugate

    sar_rpc, opt_rpc = scene["sar_rpc"], scene["opt_rpc"]
    lo, hi = sar_rpc.height_range
    errors, dh, distinct, times, lengths, failures = [], [], [], [], [], 0
    for p in points:
        t0 = time.perf_counter()
        try:
            s = suggest_conjugate(scene["sar_img"], scene["opt_img"], sar_rpc, opt_rpc, p["sar_col"], p["sar_row"],
                                  lo, hi, window=WINDOW, margin_px=MARGIN_PX, method=method,
                                  ref_size=scene["sar_size"], tgt_size=scene["opt_size"])
        except SarStereoError as exc:  # a typed refusal counts as a failure
            failures += 1
            print(f"  point {p['id']}: {type(exc).__name__}: {exc}")
            errors.append(np.inf)
            continue
        times.append(time.perf_counter() - t0)
        errors.append(float(np.hypot(s.col - p["opt_col"], s.row - p["opt_row"])))
        dh.append(s.h - p["h"])
        distinct.append(s.distinctness)
        lengths.append(float(np.sum(np.hypot(np.diff(s.curve_col), np.diff(s.curve_row)))))
    err = np.asarray(errors)
    return {"n": len(points), "within_1px": float(np.mean(err < 1.0)), "within_2px": float(np.mean(err < 2.0)),
            "median_px": float(np.median(err)), "median_dh_m": float(np.median(dh)) if dh else float("nan"),
            "median_distinctness": float(np.median(distinct)) if distinct else float("nan"),
            "times": np.asarray(times), "curve_px": lengths,
            "failures": failures}


def time_long_curve(scene: dict, target_px: float = 300.0) -> None:
    """Time per call on curves of about ``target_px``: a SAR RPC fitted over 25 m more on either side, and the
    height range widened to give such curves (inside both RPCs' validity)."""
    from sar_optical_stereo.core.matching.conjugate import suggest_conjugate

    wide = scene["sar_rpc_wide"]
    lo, hi = scene["sar_rpc"].height_range
    points = scene["tie_points"][:20]

    def call(p, h_lo, h_hi, method="mi"):
        return suggest_conjugate(scene["sar_img"], scene["opt_img"], wide, scene["opt_rpc"], p["sar_col"],
                                 p["sar_row"], h_lo, h_hi, window=WINDOW, margin_px=MARGIN_PX, method=method,
                                 ref_size=scene["sar_size"], tgt_size=scene["opt_size"])

    probe = call(points[0], lo, hi)
    rate = float(np.sum(np.hypot(np.diff(probe.curve_col), np.diff(probe.curve_row)))) / (hi - lo)  # px per m
    extra = 0.5 * max(0.0, target_px / rate - (hi - lo))
    w_lo, w_hi = wide.height_range
    t_lo, t_hi = scene["opt_rpc"].height_range
    lo, hi = max(lo - extra, w_lo, t_lo), min(hi + extra, w_hi, t_hi)
    for method in METHODS:
        times, lengths = [], []
        for p in points:
            t0 = time.perf_counter()
            s = call(p, lo, hi, method)
            times.append(time.perf_counter() - t0)
            lengths.append(float(np.sum(np.hypot(np.diff(s.curve_col), np.diff(s.curve_row)))))
        ms = np.asarray(times) * 1e3
        print(f"-- {method:8s} curves of {np.median(lengths):.0f} px (heights {lo:.0f}..{hi:.0f} m), "
              f"{len(points)} calls: median {np.median(ms):.0f} ms, max {ms.max():.0f} ms")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", choices=("default", "small", "both"), default="both")
    args = parser.parse_args()
    presets = ("default", "small") if args.preset == "both" else (args.preset,)
    cpu = platform.processor()
    if Path("/proc/cpuinfo").exists():
        cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo")
                    if line.startswith("model name")), cpu)
    print(f"cores={os.cpu_count()} cpu={cpu}")
    print(f"window={WINDOW} margin_px={MARGIN_PX}; reference: SAR amplitude + fitted SAR RPC; target: optical + "
          "delivered (biased) RPC")
    for preset in presets:
        scene = load_scene(preset)
        print(f"== {preset} scene: SAR {scene['sar_size'][0]} x {scene['sar_size'][1]} px, optical "
              f"{scene['opt_size'][0]} x {scene['opt_size'][1]} px, heights {scene['sar_rpc'].height_range[0]:.1f}.."
              f"{scene['sar_rpc'].height_range[1]:.1f} m, RPC bias {scene['bias_px']}")
        all_times, lengths = [], []
        for label, points in (("tie points (roof corners)", scene["tie_points"]),
                              ("ground check points", scene["ground_points"])):
            print(f"-- {label}: {len(points)}")
            for method in METHODS:
                r = evaluate(scene, points, method)
                all_times.append(r["times"])
                lengths += r["curve_px"]
                print(f"  {method:8s} within_1px={r['within_1px']:.2f} within_2px={r['within_2px']:.2f} "
                      f"median_err={r['median_px']:.2f} px median_dh={r['median_dh_m']:+.1f} m "
                      f"median_distinctness={r['median_distinctness']:.2f} failures={r['failures']} "
                      f"time_median={np.median(r['times'][1:]) * 1e3 if r['times'].size > 1 else float('nan'):.0f} ms")
        times = np.concatenate([t[1:] for t in all_times if t.size > 1]) * 1e3
        first = all_times[0][0] * 1e3 if all_times and all_times[0].size else float("nan")
        print(f"-- time per call ({preset}, all methods, {times.size} calls): median {np.median(times):.0f} ms, "
              f"p95 {np.percentile(times, 95):.0f} ms, max {times.max():.0f} ms; first call {first:.0f} ms; "
              f"curve length median {np.median(lengths):.0f} px, max {np.max(lengths):.0f} px")
        print(f"time_per_call_ms_median_{preset}={np.median(times):.1f}")
        if preset == "default":
            time_long_curve(scene)
    return 0


if __name__ == "__main__":
    sys.exit(main())
