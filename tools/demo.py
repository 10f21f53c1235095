"""The main job (``make demo``): run the shipped model on the sample scene through qgis_process.

Each step is one ``qgis_process run`` on a throw-away profile with the plugin
enabled, exactly as a user's batch script would call it: the installation
check, the sample scene, the shipped model ``sarstereo:sar_optical_stereo``
(SAR RPC -> block adjustment -> SGM point cloud -> accuracy against the
reference cloud -> DEM outlier filter) and the epipolar curves before and
after the adjustment; the summary prints what each step produced and how long
it (and each of the model's steps) took.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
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


MODEL = "sarstereo:sar_optical_stereo"


def model_step(timings: list, config: Path, params: dict) -> dict:
    """One qgis_process run of the shipped model; its log's per-child times go into ``timings``."""
    print(f"-> the shipped model: qgis_process run {MODEL}", flush=True)
    start = time.perf_counter()
    proc = qgis_env.qgis_process(["--json", "run", MODEL, "--"] + [f"{k}={v}" for k, v in params.items()], config)
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"qgis_process {MODEL} failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n"
                           f"{proc.stderr[-4000:]}")
    current = None
    for line in (proc.stderr + "\n" + proc.stdout).splitlines():
        running = re.match(r"\s*Running (.+?) \[\d+/\d+\]", line)
        took = re.search(r"Execution took ([0-9.]+) seconds?", line)
        if running:
            current = running.group(1)
        elif took and current:
            timings.append((f"  model: {current}", float(took.group(1))))
            current = None
    timings.append(("model (whole qgis_process run)", seconds))
    return json.loads(proc.stdout[proc.stdout.find("{"):])["results"]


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
    parser.add_argument("--scene", type=Path, default=None,
                        help="a scene folder simulatescene wrote (e.g. on another machine) instead of simulating "
                             "one: the same inputs, to compare the matching alone across QGIS versions")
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
    if args.scene is None:
        sim = step("sample scene", "sarstereo:simulatescene", {"PRESET": "default", "OUTPUT_FOLDER": scene},
                   config, timings)
    else:
        import shutil

        shutil.rmtree(scene, ignore_errors=True)
        shutil.copytree(args.scene, scene)
        print(f"== sample scene: {args.scene} (given)")
        sim = {}
    truth = json.loads((scene / "truth.json").read_text())
    g = truth["geometry"]
    print(f"   SAR {g['sar_image_size'][0]} x {g['sar_image_size'][1]} px "
          f"(incidence {g['sar_incidence_deg']:.1f} deg), "
          f"optical {g['optical_image_size'][0]} x {g['optical_image_size'][1]} px "
          f"(off-nadir {g['optical_off_nadir_deg']:.0f} deg)")
    if sim:
        print(f"   intersection angle {sim['INTERSECTION_ANGLE_DEG']:.1f} deg; parallax "
              f"{sim['SAR_PARALLAX_PX_PER_M']:.3f} SAR px/m, {sim['OPTICAL_PARALLAX_PX_PER_M']:.3f} optical px/m; "
              f"height precision {sim['HEIGHT_PRECISION_M']:.2f} m for 0.5 px; both sensors see "
              f"{100 * sim['JOINT_VISIBILITY']:.0f} % of the scene; {sim['N_TIE_POINTS']} tie points")
    print(f"   injected optical RPC bias: {truth['bias']['col_px']:+.2f} px (columns), "
          f"{truth['bias']['row_px']:+.2f} px (rows); report {scene / 'report.html'}")

    from osgeo import gdal

    truth_ds = gdal.Open(str(scene / "truth_dsm.tif"))  # kept: a band dies with its dataset
    dsm_lo, dsm_hi = (round(v) for v in truth_ds.GetRasterBand(1).ComputeRasterMinMax(False))
    outputs = {"sarrpc:sar_rpc": out / "sar_RPC.TXT", "sarrpc:sar_with_rpc": out / "sar_rpc.vrt",
               "sarrpc:rpc_report": out / "sar_rpc.html",
               "tiepoints:tie_points": out / "tie_points.csv", "tiepoints:tie_point_report": out / "tie_points.html",
               "blockadjustment:corrected_optical": out / "optical_adjusted.vrt",
               "blockadjustment:corrected_rpc": out / "optical_adjusted_RPC.TXT",
               "blockadjustment:adjustment_report": out / "block_adjustment.html",
               "sgm:point_cloud": out / "point_cloud.las", "sgm:dsm": out / "dsm.tif",
               "sgm:height_map": out / "height_map.tif", "accuracy:accuracy_report": out / "accuracy.html",
               "accuracy:accuracy_table": out / "accuracy.csv",
               "demfilter:filtered_cloud": out / "point_cloud_filtered.las"}
    res = model_step(timings, config, {
        "SAR_METADATA": scene / "sar.json", "SAR_RASTER": scene / "sar.tif", "OPTICAL_RASTER": scene / "optical.tif",
        "TIE_POINTS": scene / "tiepoints.csv",  # the simulator's file as it is
        "HEIGHT_MIN": dsm_lo - 4, "HEIGHT_MAX": dsm_hi + 4,  # the scene's heights (its truth DSM) +- 4 m
        "DEM": scene / "dem.tif", "REFERENCE_CLOUD": scene / "reference.las",
        # COST mi, LEVELS 3, P1 30, P2 192: the model's defaults, the settings that suit SAR-optical (README)
        **outputs})
    child = res.get("CHILD_RESULTS", {})
    rpc = child.get("sarrpc", {})
    if "CHECK_MAX_PX" in rpc:
        print(f"   SAR RPC check grid: RMS row {rpc['CHECK_RMS_ROW_PX']:.2e} px, RMS column "
              f"{rpc['CHECK_RMS_COL_PX']:.2e} px, max {rpc['CHECK_MAX_PX']:.2e} px; fit grid max "
              f"{rpc['FIT_MAX_PX']:.2e} px")
    else:  # qgis_process reports no child results: read them from the report the model wrote
        check = rpc_check_from_report(outputs["sarrpc:rpc_report"])
        print(f"   SAR RPC check grid ({check['n']} points): RMS row {check['RMS row (px)']} px, RMS column "
              f"{check['RMS col (px)']} px, max row {check['max row (px)']} px, max column {check['max col (px)']} px "
              f"(from {outputs['sarrpc:rpc_report'].name})")
    tps = truth["tie_points"]
    blunders = sorted(str(p["id"]) for p in tps if p["blunder"])
    ba = child.get("blockadjustment", {})
    if "BIAS_COL_PX" in ba:
        print(f"   block adjustment: bias found {ba['BIAS_COL_PX']:+.3f}, {ba['BIAS_ROW_PX']:+.3f} px (columns, rows) "
              f"vs injected {truth['bias']['col_px']:+.2f}, {truth['bias']['row_px']:+.2f} px; {ba['N_USED']} tie "
              f"points used, {ba['N_REJECTED']} rejected (the simulator's blunders: {', '.join(blunders)}); "
              f"RMS {ba['RMS_PX']:.3f} px")
    else:  # the bias the corrected RPC removes, at the optical image's centre (GDAL's RPC transformers)
        bc, br = bias_at_centre(scene / "optical.tif", outputs["blockadjustment:corrected_optical"],
                                0.5 * (dsm_lo + dsm_hi))
        print(f"   block adjustment: bias found {bc:+.3f}, {br:+.3f} px (columns, rows) vs injected "
              f"{truth['bias']['col_px']:+.2f}, {truth['bias']['row_px']:+.2f} px (the simulator's blunders: "
              f"{', '.join(blunders)}; which were rejected: {outputs['blockadjustment:adjustment_report'].name})")
    import laspy

    n_points = laspy.read(str(outputs["sgm:point_cloud"])).header.point_count
    n_kept = laspy.read(str(outputs["demfilter:filtered_cloud"])).header.point_count
    print(f"   point cloud: {n_points} points; {n_points - n_kept} removed by the DEM outlier filter "
          f"({n_kept} kept); {point_cloud_accuracy(outputs['sgm:point_cloud'], scene / 'truth_dsm.tif')}")
    print(f"   accuracy against the reference cloud ({outputs['accuracy:accuracy_table'].name}):")
    with open(outputs["accuracy:accuracy_table"], newline="") as fh:
        for row in csv.reader(fh):
            print("     " + "  ".join(f"{cell:>12s}" for cell in row))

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

    sicd_chain(scene, out, config, timings, truth, outputs, dsm_lo, dsm_hi)

    print("\nSummary")
    for name, seconds in timings:
        print(f"   {name:<28s} {seconds:6.1f} s")
    print(f"   {'total':<28s} {time.perf_counter() - t0:6.1f} s")
    print(f"Outputs are in {out}")
    return 0


def sicd_chain(scene: Path, out: Path, config: Path, timings: list, truth: dict, json_outputs: dict, dsm_lo: float,
               dsm_hi: float) -> None:
    """The same scene from its SICD (sar_sicd.xml + sar_sicd.tif: RGZERO, rows along range): the model over the
    LiDAR area, its SAR RPC against the truth points, and its cloud against the truth beside the JSON run's."""
    import numpy as np
    from osgeo import gdal

    sicd_out = out / "sicd"
    sicd_out.mkdir(exist_ok=True)
    outputs = {key: sicd_out / path.name for key, path in json_outputs.items()}
    model_step(timings, config, {
        "SAR_METADATA": scene / "sar_sicd.xml", "SAR_RASTER": scene / "sar_sicd.tif",
        "OPTICAL_RASTER": scene / "optical.tif", "TIE_POINTS": scene / "tiepoints_sicd.csv", "HEIGHT_MIN": dsm_lo - 4,
        "HEIGHT_MAX": dsm_hi + 4, "DEM": scene / "dem.tif", "REFERENCE_CLOUD": scene / "reference.las",
        "WINDOW": "700,330,200,200",  # SICD pixels (rows along range): the LiDAR area, SAR columns 330..530
        **outputs})
    tps = truth["tie_points"]
    lon, lat, h = (np.array([p[k] for p in tps]) for k in ("lon", "lat", "h"))
    misses = {}
    for name, vrt, swap in (("JSON", json_outputs["sarrpc:sar_with_rpc"], False),
                            ("SICD", outputs["sarrpc:sar_with_rpc"], True)):
        transformer = gdal.Transformer(gdal.Open(str(vrt)), None, ["METHOD=RPC"])  # GDAL's RPC: ground -> pixel
        pts, _ = transformer.TransformPoints(1, np.column_stack([lon, lat, h]).tolist())
        c, r = np.array(pts)[:, 0], np.array(pts)[:, 1]
        tc, tr = np.array([p["sar_col"] for p in tps]), np.array([p["sar_row"] for p in tps])
        if swap:
            tc, tr = tr, tc
        misses[name] = float(np.max(np.hypot(c - tc, r - tr)))
    print(f"   SICD (RGZERO, rows along range): SAR RPC against the {len(tps)} truth points max "
          f"{misses['SICD']:.1e} px (JSON {misses['JSON']:.1e} px); over the LiDAR window "
          f"{point_cloud_accuracy(outputs['sgm:point_cloud'], scene / 'truth_dsm.tif')}")


def rpc_check_from_report(report: Path) -> dict[str, str]:
    """The check-point row of the sarrpc report's residual table, by column name."""
    import html
    import re

    text = report.read_text(encoding="utf-8")
    for table in re.findall(r"<table>(.*?)</table>", text, re.S):
        if "check points" not in table:
            continue
        header = [html.unescape(re.sub("<.*?>", "", c)) for c in re.findall(r"<th[^>]*>(.*?)</th>", table, re.S)]
        for row in re.findall(r"<tr>(.*?)</tr>", table, re.S):
            cells = [html.unescape(re.sub("<.*?>", "", c)) for c in re.findall(r"<td[^>]*>(.*?)</td>", row, re.S)]
            if cells and cells[0].startswith("check points"):
                return dict(zip(header, cells))
    return {k: "?" for k in ("n", "RMS row (px)", "RMS col (px)", "max row (px)", "max col (px)")}


def bias_at_centre(original: Path, corrected: Path, height: float) -> tuple[float, float]:
    """(columns, rows) px: where the original RPC puts the ground point the corrected RPC sees at the image's
    centre, minus the centre (the bias the block adjustment found, in its sign convention)."""
    from osgeo import gdal

    opts = ["METHOD=RPC", f"RPC_HEIGHT={height}", "RPC_PIXEL_ERROR_THRESHOLD=1e-8"]
    ds_c, ds_o = gdal.Open(str(corrected)), gdal.Open(str(original))  # kept open while the transformers live
    col, row = ds_c.RasterXSize / 2.0, ds_c.RasterYSize / 2.0
    ok, (lon, lat, _) = gdal.Transformer(ds_c, None, opts).TransformPoint(0, col, row)
    ok2, (c, r, _) = gdal.Transformer(ds_o, None, opts).TransformPoint(1, lon, lat)
    return (c - col, r - row) if ok and ok2 else (float("nan"), float("nan"))


def point_cloud_accuracy(las_path: Path, truth_path: Path) -> str:
    """One line: the points' heights against the simulator's truth DSM at their positions."""
    import numpy as np
    from scene_truth import height_errors

    dz, _ = height_errors(las_path, truth_path)
    return (f"against the truth DSM: median |dz| {np.median(dz):.2f} m, 25 % quantile {np.percentile(dz, 25):.2f} m, "
            f"{100 * np.mean(dz <= 1.0):.0f} % within 1 m")


if __name__ == "__main__":
    sys.exit(main())
