"""The README's picture of the SGM engine on a synthetic pair, next to OpenCV's StereoSGBM.

Usage: .venv/bin/python tools/matching_figure.py docs/images/sgm_synthetic.png [--radiometry nonlinear]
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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", type=Path)
    parser.add_argument("--kind", default="city")
    parser.add_argument("--radiometry", default="nonlinear")
    args = parser.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from sar_optical_stereo.core.matching import match_rectified
    from sar_optical_stereo.core.matching.evaluate import disparity_errors, evaluation_mask
    from sar_optical_stereo.core.matching.opencv_baseline import opencv_sgbm
    from sar_optical_stereo.core.matching.synthetic import rectified_pair

    d_range = (0, 63)
    pair = rectified_pair(args.kind, shape=(360, 480), d_range=d_range, radiometry=args.radiometry, seed=1)
    runs = {
        "Census 7x7, 16 paths, LR": match_rectified(pair.left, pair.right, *d_range, cost="census"),
        "MI, 4 levels, 16 paths, LR": match_rectified(pair.left, pair.right, *d_range, cost="mi", levels=4),
        "OpenCV StereoSGBM HH, LR": opencv_sgbm(pair.left, pair.right, *d_range, mode="hh", lr_threshold=1),
    }
    fig, axes = plt.subplots(2, 3, figsize=(13.5, 7.2), constrained_layout=True)
    axes[0, 0].imshow(pair.left, cmap="gray", vmin=0, vmax=1)
    axes[0, 0].set_title("reference")
    axes[0, 1].imshow(pair.right, cmap="gray", vmin=0, vmax=1)
    axes[0, 1].set_title(f"target ({args.radiometry} radiometry)")
    truth = np.where(pair.occluded, np.nan, pair.disparity)
    im = axes[0, 2].imshow(truth, cmap="viridis", vmin=d_range[0], vmax=d_range[1])
    axes[0, 2].set_title("true disparity (occlusions blank)")
    for ax, (name, disp) in zip(axes[1], runs.items()):
        err = disparity_errors(disp, pair.disparity, pair.occluded, d_range=d_range)
        ax.imshow(disp, cmap="viridis", vmin=d_range[0], vmax=d_range[1])
        bad = ~(np.abs(disp - pair.disparity) <= 1.0) & ~pair.occluded & evaluation_mask(pair.shape, d_range=d_range)
        overlay = np.zeros(bad.shape + (4,))
        overlay[bad] = (1.0, 0.0, 0.3, 0.85)
        ax.imshow(overlay)
        ax.set_title(f"{name}\nbad {100 * err['bad']:.1f} % (magenta), median {err['median_abs']:.2f} px",
                     fontsize=10)
    for ax in axes.flat:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.colorbar(im, ax=axes[:, 2], shrink=0.6, label="disparity (px)")
    fig.suptitle(f"Synthetic '{args.kind}' pair, 360 x 480 px, disparities {d_range[0]}..{d_range[1]}; "
                 "bad: error > 1 px or invalid, occlusions and the left strip without every hypothesis excluded",
                 fontsize=11)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output, dpi=80)
    print(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
