"""Speckle filters (``sarstereo:despeckle``): what each does to a homogeneous field and to a step edge, and
its time, with OpenCV's 7 x 7 box filter (``cv2.blur``) as the peer in the same run.

Printed per method (Lee, refined Lee, non-local means; window 7), on simulated Gamma intensity speckle:

* a homogeneous field, 1000 x 1000 px, 1 and 4 looks: the ENL after filtering (a 7 x 7 box mean reaches ~49 L)
  and the mean intensity's bias (nlmeans keeps it to about +2 % single-look: the README's stated weakness);
* a vertical 1 -> 10 intensity step, single-look, 2000 rows: the 10-90 % width of the row-averaged profile
  (columns) and the largest relative bias within 3 px of the edge (Lee blurs it over ~5 columns);
* the time per megapixel (median of 3), against cv2.blur's.

Run: make bench, or .venv/bin/python benchmarks/bench_despeckle.py
"""

from __future__ import annotations

import os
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

from sar_optical_stereo.core.sar import speckle as sp  # noqa: E402

METHODS = ("lee", "refined_lee", "nlmeans")


def _median_time(func, runs=3):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def main() -> int:
    import cv2

    print(f"cores={os.cpu_count()} cpu={platform.processor() or platform.machine()}")
    rng = np.random.default_rng(7)
    for looks in (1, 4):
        intensity = 3.0 * rng.gamma(looks, 1.0 / looks, (1000, 1000))
        inner = (slice(3, -3), slice(3, -3))
        box = cv2.blur(intensity, (7, 7), borderType=cv2.BORDER_REFLECT)[inner]
        print(f"-- homogeneous field, {looks} look(s): ENL {sp.equivalent_number_of_looks(intensity):.2f} before, "
              f"7 x 7 box mean {sp.equivalent_number_of_looks(box):.1f}")
        for method in METHODS:
            out = sp.despeckle(np.sqrt(intensity), method, 7, looks).astype(np.float64)[inner] ** 2
            bias = out.mean() / intensity[inner].mean() - 1.0
            print(f"   {method:12s} ENL {sp.equivalent_number_of_looks(out):7.1f}  mean bias {100 * bias:+.2f} %")
    truth = np.where(np.arange(40) < 20, 1.0, 10.0)[None, :] * np.ones((2000, 1))
    amp = np.sqrt(truth * np.random.default_rng(7).gamma(1, 1.0, truth.shape))  # the test's realisation
    print("-- 1 -> 10 step edge, single-look (10-90 % width of the row-averaged profile; bias within 3 px)")
    for method in METHODS:
        profile = (sp.despeckle(amp, method, 7, 1).astype(np.float64) ** 2).mean(axis=0)
        width = int(np.sum((profile > 1.9) & (profile < 9.1)))
        bias = float(np.max(np.abs(profile[17:23] - truth[0, 17:23]) / truth[0, 17:23]))
        print(f"   {method:12s} width {width} columns  largest relative bias {bias:.2f}")
    image = np.sqrt(3.0 * rng.gamma(1, 1.0, (1000, 1000))).astype(np.float32)
    sp.despeckle(image[:64, :64], "lee", 7, 1)  # load the kernels before timing
    sp.despeckle(image[:64, :64], "refined_lee", 7, 1)
    t_box = _median_time(lambda: cv2.blur(image, (7, 7)))
    print(f"-- time per Mpx (1000 x 1000 float32): cv2.blur 7 x 7 {1e3 * t_box:.1f} ms")
    for method in METHODS:
        t = _median_time(lambda m=method: sp.despeckle(image, m, 7, 1))
        print(f"   {method:12s} {1e3 * t:8.1f} ms  ratio_vs_cv2_blur={t / t_box:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
