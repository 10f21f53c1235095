"""The main job (``make demo``): run the plugin's algorithms through qgis_process.

Each step is one ``qgis_process run`` on a throw-away profile with the plugin
enabled, exactly as a user's batch script would call it; the summary prints
what each step produced and how long it took.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import qgis_env


def step(name: str, alg: str, params: dict, config: Path, log: list) -> dict:
    print(f"-> {name}: qgis_process run {alg}", flush=True)
    start = time.perf_counter()
    result = qgis_env.run_algorithm(alg, params, config)
    seconds = time.perf_counter() - start
    log.append((name, seconds))
    return result["results"]


def epipolar_summary(curves_path: Path, vertices_path: Path, tie_points: list[dict]):
    """Largest linear-fit residual of the curves, and their mean miss of the truth conjugate points."""
    import numpy as np
    from osgeo import ogr

    curves_ds = ogr.Open(str(curves_path))  # keep the datasets alive while their layers are read
    lin = max(f.GetField("lin_max_px") for f in curves_ds.GetLayer())
    by_id = {str(p["id"]): p for p in tie_points}
    misses = []
    vertices = {}
    vertices_ds = ogr.Open(str(vertices_path))
    for f in vertices_ds.GetLayer():
        vertices.setdefault(f.GetField("src_id"), []).append((f.GetField("h"), f.GetField("col"), f.GetField("row")))
    for ident, verts in vertices.items():
        p = by_id[ident]
        verts.sort()
        h = [v[0] for v in verts]
        col = float(np.interp(p["h"], h, [v[1] for v in verts]))
        row = float(np.interp(p["h"], h, [v[2] for v in verts]))
        misses.append((col - p["opt_col"], row - p["opt_row"]))
    return lin, tuple(np.mean(misses, axis=0))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=Path("demo-output"))
    args = parser.parse_args(argv)
    out = args.output.resolve()
    out.mkdir(parents=True, exist_ok=True)
    config = out / "qgis-profile"
    qgis_env.make_profile(config)
    timings: list[tuple[str, float]] = []
    t0 = time.perf_counter()

    listing = qgis_env.qgis_process(["list"], config)
    ours = [line.strip() for line in listing.stdout.splitlines() if line.strip().startswith("sarstereo:")]
    print(f"Provider sarstereo offers {len(ours)} algorithm(s):")
    for line in ours:
        print("   ", line.replace("\t", "  "))
    if not ours:
        print(listing.stdout[-2000:], listing.stderr[-2000:], file=sys.stderr)
        return 1

    res = step("installation check", "sarstereo:checkinstallation",
               {"OUTPUT_REPORT": out / "installation.html"}, config, timings)
    print(f"   {res['N_CHECKS']} checks, {res['N_FAILED']} failed; report {res['OUTPUT_REPORT']}")
    if res["N_FAILED"]:
        return 1

    scene = out / "sample_scene"
    sim = step("sample scene", "sarstereo:simulatescene", {"PRESET": "default", "OUTPUT_FOLDER": scene}, config,
               timings)
    truth = json.loads((scene / "truth.json").read_text())
    g = truth["geometry"]
    print(f"   SAR {g['sar_image_size'][0]} x {g['sar_image_size'][1]} px "
          f"(incidence {g['sar_incidence_deg']:.1f} deg), "
          f"optical {g['optical_image_size'][0]} x {g['optical_image_size'][1]} px "
          f"(off-nadir {g['optical_off_nadir_deg']:.0f} deg)")
    print(f"   intersection angle {sim['INTERSECTION_ANGLE_DEG']:.1f} deg; parallax "
          f"{sim['SAR_PARALLAX_PX_PER_M']:.3f} SAR px/m, {sim['OPTICAL_PARALLAX_PX_PER_M']:.3f} optical px/m; "
          f"height precision {sim['HEIGHT_PRECISION_M']:.2f} m for 0.5 px; both sensors see "
          f"{100 * sim['JOINT_VISIBILITY']:.0f} % of the scene; {sim['N_TIE_POINTS']} tie points")
    print(f"   injected optical RPC bias: {truth['bias']['col_px']:+.2f} px (columns), "
          f"{truth['bias']['row_px']:+.2f} px (rows); report {scene / 'report.html'}")

    heights = [p["h"] for p in truth["tie_points"]]
    rpc = step("SAR RPC", "sarstereo:sarrpc", {
        "SAR_METADATA": scene / "sar.json", "SAR_RASTER": scene / "sar.tif",
        "HEIGHT_MIN": round(min(heights) - 80.0), "HEIGHT_MAX": round(max(heights) + 40.0),
        "OUTPUT_RPC": out / "sar_RPC.TXT", "OUTPUT_RASTER": out / "sar_rpc.vrt",
        "OUTPUT_REPORT": out / "sar_rpc.html"}, config, timings)
    print(f"   check grid: RMS row {rpc['CHECK_RMS_ROW_PX']:.2e} px, RMS column {rpc['CHECK_RMS_COL_PX']:.2e} px, "
          f"max {rpc['CHECK_MAX_PX']:.2e} px; fit grid max {rpc['FIT_MAX_PX']:.2e} px")

    tps = truth["tie_points"]
    blunders = sorted(str(p["id"]) for p in tps if p["blunder"])
    ba = step("block adjustment", "sarstereo:blockadjustment", {
        "REFERENCE_RASTER": out / "sar_rpc.vrt", "TARGET_RASTER": scene / "optical.tif",
        "TIE_POINTS": scene / "tiepoints.csv", "MODEL": "shift", "OUTPUT_RASTER": out / "optical_adjusted.vrt",
        "OUTPUT_RPC": out / "optical_adjusted_RPC.TXT", "OUTPUT_RESIDUALS": out / "tiepoint_residuals.gpkg",
        "OUTPUT_REPORT": out / "block_adjustment.html"}, config, timings)
    print(f"   bias found {ba['BIAS_COL_PX']:+.3f}, {ba['BIAS_ROW_PX']:+.3f} px (columns, rows) vs injected "
          f"{truth['bias']['col_px']:+.2f}, {truth['bias']['row_px']:+.2f} px; {ba['N_USED']} tie points used, "
          f"{ba['N_REJECTED']} rejected (the simulator's blunders: {', '.join(blunders)}); RMS {ba['RMS_PX']:.3f} px")
    for name, target in (("delivered", scene / "optical.tif"), ("adjusted", out / "optical_adjusted.vrt")):
        epi = step(f"epipolar curves ({name})", "sarstereo:epipolarcurves", {
            "SOURCE_RASTER": out / "sar_rpc.vrt", "TARGET_RASTER": target,
            "POINTS": scene / "tiepoints.csv",  # the simulator's file as it is (its ref_col/ref_row: SAR pixels)
            "HEIGHT_STEP": 1.0, "OUTPUT": out / f"epipolar_curves_{name}.gpkg",
            "OUTPUT_POINTS": out / f"epipolar_vertices_{name}.gpkg",
            "OUTPUT_REPORT": out / f"epipolar_{name}.html"}, config, timings)
        lin, miss = epipolar_summary(out / f"epipolar_curves_{name}.gpkg", out / f"epipolar_vertices_{name}.gpkg",
                                     tps)
        print(f"   {epi['N_CURVES']} curves into the {name} optical image; largest departure from a straight line "
              f"{lin:.2e} px; at the truth heights they miss the truth optical points by {miss[0]:+.2f}, "
              f"{miss[1]:+.2f} px (columns, rows)")

    from osgeo import gdal

    truth_ds = gdal.Open(str(scene / "truth_dsm.tif"))  # kept: a band dies with its dataset
    dsm_lo, dsm_hi = (round(v) for v in truth_ds.GetRasterBand(1).ComputeRasterMinMax(False))
    pc = step("SGM point cloud", "sarstereo:sgmpointcloud", {
        "REFERENCE_RASTER": out / "sar_rpc.vrt", "TARGET_RASTER": out / "optical_adjusted.vrt",
        "HEIGHT_MIN": dsm_lo - 4, "HEIGHT_MAX": dsm_hi + 4,  # the scene's heights (its truth DSM) +- 4 m
        "COST": "mi", "LEVELS": 3, "P1": 30, "P2": 192,  # the settings that suit SAR-optical (README)
        "OUTPUT_LAS": out / "point_cloud.las", "OUTPUT_DSM": out / "dsm.tif",
        "OUTPUT_HEIGHT": out / "height_map.tif"}, config, timings)
    print(f"   {pc['N_POINTS']} points ({100 * pc['VALID_FRACTION']:.1f} % of the SAR pixels); "
          f"{point_cloud_accuracy(out / 'point_cloud.las', scene / 'truth_dsm.tif')}")

    print("\nSummary")
    for name, seconds in timings:
        print(f"   {name:<28s} {seconds:6.1f} s")
    print(f"   {'total':<28s} {time.perf_counter() - t0:6.1f} s")
    print(f"Outputs are in {out}")
    return 0


def point_cloud_accuracy(las_path: Path, truth_path: Path) -> str:
    """One line: the points' heights against the simulator's truth DSM at their positions."""
    import laspy
    import numpy as np
    from osgeo import gdal

    las = laspy.read(str(las_path))
    t = gdal.Open(str(truth_path))
    truth = t.ReadAsArray().astype(np.float64)
    gt = t.GetGeoTransform()
    j = np.floor((np.asarray(las.x) - gt[0]) / gt[1]).astype(int)
    i = np.floor((np.asarray(las.y) - gt[3]) / gt[5]).astype(int)
    ok = (i >= 0) & (j >= 0) & (i < truth.shape[0]) & (j < truth.shape[1])
    dz = np.abs(np.asarray(las.z)[ok] - truth[i[ok], j[ok]])
    return (f"against the truth DSM: median |dz| {np.median(dz):.2f} m, 25 % quantile {np.percentile(dz, 25):.2f} m, "
            f"{100 * np.mean(dz <= 1.0):.0f} % within 1 m")


if __name__ == "__main__":
    sys.exit(main())
