"""The README's picture of the banded height sweep: what each pixel of the finest level matches, on the sample
scene (SAR reference, MI, 3 levels).

Usage: .venv/bin/python tools/sweep_bands_figure.py [--demo demo-output] [--row 400]
Writes docs/images/sweep_bands.png (needs ``make demo`` first) and prints the band figures quoted in the README.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))
from plugin_link import put_plugin_on_path  # noqa: E402

put_plugin_on_path("sarstereo-figure-")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--demo", type=Path, default=REPO / "demo-output")
    p.add_argument("--row", type=int, default=400, help="grid row of the first tile to draw")
    a = p.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from sar_optical_stereo.core.matching import sweep
    from sar_optical_stereo.core.matching.tiles import plan_sweep

    ref, tgt = a.demo / "sar_rpc.vrt", a.demo / "optical_adjusted.vrt"
    if not ref.is_file():
        print(f"{a.demo} lacks sar_rpc.vrt: run `make demo` first.")
        return 1
    seen = []
    original = sweep._match_level

    def spy(ref_img, geom, window, heights, params, k_low, k_high, prior, progress, quantisers=None,
            histogram=None):
        match = original(ref_img, geom, window, heights, params, k_low, k_high, prior, progress, quantisers,
                         histogram)
        seen.append((geom.grid, heights, k_low, k_high, match, quantisers is not None or histogram is not None))
        return match

    sweep._match_level = spy
    plan = plan_sweep(str(ref), str(tgt), h_min=535.0, h_max=628.0,
                      params=sweep.SweepParams(cost="mi", levels=3, lr_check=True))
    sweep.match_tile(plan.jobs[0])
    sweep._match_level = original
    forward = [s for s in seen if not s[5]]
    grid, heights, lo, hi, match, _ = forward[-1]
    n = heights.n
    width = hi - lo + 1
    print(f"finest level: {grid.width} x {grid.height} px, {n} hypotheses of {heights.step:.3f} m; per-pixel band "
          f"mean {width.mean():.1f}, median {np.median(width):.0f}, 90 % {np.percentile(width, 90):.0f}, widest "
          f"{width.max()} hypotheses: {width.mean() / n:.1%} of the full volume's cells")
    for g, h, lo_, hi_, m, back in seen:
        cells = g.width * g.height * (h.n if lo_ is None else float(np.mean(np.maximum(hi_ - lo_ + 1, 1))))
        print(f"  {'back ' if back else 'forward'} grid {g.width} x {g.height} step {g.step:g}: {h.n} hypotheses, "
              f"mean band {m.mean_width:.1f}, {cells / 1e6:.1f} M cells")
    row = min(a.row, grid.height - 1)
    cols = np.arange(grid.width)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.6), gridspec_kw={"width_ratios": [2.2, 1]})
    ax.fill_between(cols, heights.at(lo[row]), heights.at(hi[row]), step="mid", color="#9ecae1",
                    label="each pixel's band (coarser level +- 8 steps)")
    ax.axhspan(heights.at(0), heights.at(n - 1), color="#f0f0f0", zorder=-1, label="the full range (one volume)")
    h = heights.at(match.hypothesis[row])
    truth = next((t for t in (a.demo / "sample_scene" / "truth_dsm.tif", a.demo / "truth_dsm.tif") if t.is_file()),
                 None)
    if truth is not None:  # where each pixel's line of sight meets the simulator's truth DSM
        from sar_optical_stereo.core.io.dem import Dem
        from sar_optical_stereo.core.rpc.model import Rpc

        model = Rpc.from_gdal_metadata(plan.jobs[0].reference_rpc)
        _, _, true_h = model.localise_on_dem(grid.cols(), np.full(grid.width, grid.rows(row)),
                                             Dem.open(truth, vertical_datum="ellipsoid"), on_failure="nan")
        ax.plot(cols, true_h, "-", lw=0.8, color="#e6550d", label="truth (line of sight on the truth DSM)")
    ax.plot(cols, h, ".", ms=2.5, color="#08306b", label="matched height (before the left-right check)")
    ax.set_xlim(0, grid.width - 1)
    ax.set_xlabel("SAR range column of the tile (px)")
    ax.set_ylabel("ellipsoidal height (m)")
    ax.set_title(f"Finest level, grid row {row}: only the band is costed and aggregated")
    ax.legend(loc="upper right", fontsize=8)
    bx.hist(width.ravel(), bins=np.arange(0, n + 8, 8), color="#3182bd")
    bx.axvline(n, color="k", ls="--", lw=1)
    bx.text(n, bx.get_ylim()[1] * 0.9, f" full range\n {n} hypotheses", fontsize=8, va="top", ha="right")
    bx.set_xlabel("hypotheses per pixel")
    bx.set_ylabel("pixels")
    bx.set_title(f"Band widths: mean {width.mean():.0f} of {n} ({width.mean() / n:.0%})")
    fig.tight_layout()
    out = REPO / "docs" / "images" / "sweep_bands.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
