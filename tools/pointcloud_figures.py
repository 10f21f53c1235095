"""The README's pictures of sarstereo:sgmpointcloud: the real Pleiades pair (s2p's ROI) and the sample scene.

Usage: .venv/bin/python tools/pointcloud_figures.py [--demo demo-output] [--data ../shared/data]
Writes docs/images/pointcloud_pleiades.png and docs/images/pointcloud_sample_scene.png (the sample scene needs
``make demo`` first: its SAR RPC VRT and the adjusted optical VRT) and prints the figures quoted in the README.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))
from plugin_link import put_plugin_on_path  # noqa: E402

put_plugin_on_path("sarstereo-figure-")


def _run(ref, tgt, out: Path, **plan_args):
    from sar_optical_stereo.core.matching.tiles import plan_sweep
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    dsm_resolution = plan_args.pop("dsm_resolution", None)
    plan = plan_sweep(str(ref), str(tgt), **plan_args)
    run = sgm_point_cloud(plan, PointCloudOutputs(str(out / "pc.las"), str(out / "dsm.tif"), str(out / "h.tif")),
                          dsm_resolution=dsm_resolution)
    return plan, run


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--demo", type=Path, default=REPO / "demo-output")
    p.add_argument("--data", type=Path, default=REPO.parent / "shared" / "data")
    a = p.parse_args(argv)

    import numpy as np

    from sar_optical_stereo.core.matching.sweep import SweepParams, read_grid_image
    from sar_optical_stereo.core.pointcloud.quicklook import point_cloud_figure

    images = REPO / "docs" / "images"
    work = Path(tempfile.mkdtemp(prefix="sarstereo-pc-"))
    pair = a.data / "s2p_pleiades_pair"
    out = work / "pleiades"
    out.mkdir()
    plan, run = _run(pair / "img_01.tif", pair / "img_02.tif", out, h_min=2260.0, h_max=2390.0,
                     window=(150, 150, 700, 700), params=SweepParams(cost="census"), dsm_resolution=1.0)
    s = run.summary
    print(f"pleiades: {s['count']} points, valid {s['valid_fraction']:.4f}, DSM {s['dsm_resolution']} m "
          f"{s['dsm_filled_fraction']:.4f} filled, matching {s['match_seconds']:.1f} s")
    ref_img = read_grid_image(str(pair / "img_01.tif"), 1, plan.grid)
    point_cloud_figure(out / "dsm.tif", images / "pointcloud_pleiades.png", las_path=out / "pc.las",
                       reference_image=ref_img,
                       title="Pleiades pair (s2p's ROI, 700 x 700 px of img_01): Census 7x7, 16 paths, LR check")
    sar, opt = a.demo / "sar_rpc.vrt", a.demo / "optical_adjusted.vrt"
    if not (sar.is_file() and opt.is_file()):
        print(f"{a.demo} lacks sar_rpc.vrt / optical_adjusted.vrt: run `make demo` for the sample scene's picture")
        return 0
    out = work / "scene"
    out.mkdir()
    plan, run = _run(sar, opt, out, h_min=535.0, h_max=628.0,
                     params=SweepParams(cost="mi", levels=3, p1=30, p2=192))
    s = run.summary
    print(f"sample scene: {s['count']} points, valid {s['valid_fraction']:.4f}, matching {s['match_seconds']:.1f} s")
    ref_img = read_grid_image(str(sar), 1, plan.grid)
    point_cloud_figure(out / "dsm.tif", images / "pointcloud_sample_scene.png", las_path=out / "pc.las",
                       truth_dsm=a.demo / "sample_scene" / "truth_dsm.tif", reference_image=np.sqrt(ref_img),
                       title="Sample scene, SAR reference + adjusted optical: MI, 3 levels, P1 30, P2 192, 16 paths, "
                             "LR check")
    return 0


if __name__ == "__main__":
    sys.exit(main())
