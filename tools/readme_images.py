"""Build the README's pictures from a sample-scene folder (``make demo`` writes one).

Usage: .venv/bin/python tools/readme_images.py demo-output/sample_scene docs/images
"""

from __future__ import annotations

import sys
from pathlib import Path

import cv2
import numpy as np


def side_by_side(paths, height=560, gap=12):
    pics = []
    for p in paths:
        img = cv2.imread(str(p))
        if img is None:
            raise SystemExit(f"cannot read {p}")
        scale = height / img.shape[0]
        pics.append(cv2.resize(img, (int(img.shape[1] * scale), height), interpolation=cv2.INTER_AREA))
    white = np.full((height, gap, 3), 255, np.uint8)
    row = [pics[0]]
    for pic in pics[1:]:
        row += [white, pic]
    return np.hstack(row)


def main(argv=None) -> int:
    argv = argv or sys.argv[1:]
    scene, out = Path(argv[0]), Path(argv[1])
    out.mkdir(parents=True, exist_ok=True)
    pic = side_by_side([scene / "sar_quicklook.png", scene / "optical_quicklook.png", scene / "dsm_quicklook.png"])
    cv2.imwrite(str(out / "sample_scene.png"), pic, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    print(out / "sample_scene.png", pic.shape)
    return 0


if __name__ == "__main__":
    sys.exit(main())
