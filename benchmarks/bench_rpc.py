"""RPC throughput against GDAL's RPC transformer (same run), the default fit's time, and the rigorous
SAR model's vectorised solves against the RPC fitted to it.

Prints one line per figure; the real Pleiades RPC (img_01.tif of the shared data)
is the model.  Run: make bench, or .venv/bin/python benchmarks/bench_rpc.py
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
_link = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
(_link / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
sys.path.insert(0, str(_link))

from osgeo import gdal  # noqa: E402

from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model  # noqa: E402
from sar_optical_stereo.core.rpc.model import Rpc  # noqa: E402

DATA = Path(os.environ.get("SARSTEREO_SHARED_DATA", REPO.parent / "shared" / "data"))


def best_of(func, runs=5):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times), float(np.median(times))


def main() -> int:
    gdal.UseExceptions()
    path = DATA / "s2p_pleiades_pair" / "img_01.tif"
    if not path.exists():
        print(f"skipped: {path} not found")
        return 0
    ds = gdal.Open(str(path))
    rpc = Rpc.from_gdal_metadata(ds.GetMetadata("RPC"))
    tr = gdal.Transformer(ds, None, ["METHOD=RPC"])
    rng = np.random.default_rng(0)
    n = 200_000
    col = rng.uniform(0, ds.RasterXSize, n)
    row = rng.uniform(0, ds.RasterYSize, n)
    h = rng.uniform(2200, 2400, n)
    lon, lat = rpc.localise(col, row, h)
    pts = np.column_stack([lon, lat, h])
    pix = np.column_stack([col, row, h])

    ours_p = best_of(lambda: rpc.project(lon, lat, h))
    gdal_p = best_of(lambda: tr.TransformPoints(1, pts))
    ours_l = best_of(lambda: rpc.localise(col, row, h), runs=3)
    gdal_l = best_of(lambda: tr.TransformPoints(0, pix), runs=3)
    print(f"points={n}")
    print(f"project   ours  {n / ours_p[1] / 1e6:7.2f} Mpts/s (median {ours_p[1]*1e3:.1f} ms)")
    print(f"project   GDAL  {n / gdal_p[1] / 1e6:7.2f} Mpts/s (median {gdal_p[1]*1e3:.1f} ms)")
    print(f"localise  ours  {n / ours_l[1] / 1e6:7.2f} Mpts/s (median {ours_l[1]*1e3:.1f} ms)")
    print(f"localise  GDAL  {n / gdal_l[1] / 1e6:7.2f} Mpts/s (median {gdal_l[1]*1e3:.1f} ms)")
    print(f"ratio_project_ours_vs_gdal_time={ours_p[1] / gdal_p[1]:.3f}")
    print(f"ratio_localise_ours_vs_gdal_time={ours_l[1] / gdal_l[1]:.3f}")

    class Model:
        image_size = (ds.RasterXSize, ds.RasterYSize)
        project = rpc.project
        localise = rpc.localise

    fit_t = best_of(lambda: fit_rpc_to_model(Model(), 2200, 2400), runs=3)
    print(f"fit 20x20x10 grid (to an RPC reference): median {fit_t[1]:.3f} s")
    sar = DATA / "s1_annotation"
    safe = next(sar.glob("S1A_S3_SLC*.SAFE"), None) if sar.is_dir() else None
    if safe is not None:
        from sar_optical_stereo.core.sar import read_sar_metadata

        geom = read_sar_metadata(safe)
        sar_t = best_of(lambda: fit_rpc_to_model(geom, -50, 2500), runs=3)
        print(f"fit 20x20x10 grid (Sentinel-1 SM SLC range-Doppler): median {sar_t[1]:.3f} s")
        # the rigorous range-Doppler model's vectorised solves against the RPC fitted to it (the same points)
        sar_rpc, _ = fit_rpc_to_model(geom, -50, 2500)
        w, hgt = geom.image_size
        scol, srow = rng.uniform(0, w, n), rng.uniform(0, hgt, n)
        sh = rng.uniform(-50, 2500, n)
        slon, slat = geom.localise(scol, srow, sh)
        rd_l = best_of(lambda: geom.localise(scol, srow, sh), runs=3)
        rd_p = best_of(lambda: geom.project(slon, slat, sh), runs=3)
        rpc_l = best_of(lambda: sar_rpc.localise(scol, srow, sh), runs=3)
        rpc_p = best_of(lambda: sar_rpc.project(slon, slat, sh))
        print(f"range-Doppler localise {n / rd_l[1] / 1e6:7.2f} Mpts/s (median {rd_l[1]*1e3:.1f} ms); its RPC "
              f"{n / rpc_l[1] / 1e6:7.2f} Mpts/s")
        print(f"range-Doppler project  {n / rd_p[1] / 1e6:7.2f} Mpts/s (median {rd_p[1]*1e3:.1f} ms); its RPC "
              f"{n / rpc_p[1] / 1e6:7.2f} Mpts/s")
    print(f"cores={os.cpu_count()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
