"""Speed of the GeoPackage point writer (core/pointcloud/export.py ``write_points_gpkg``).

One million points (UTM 32N, ellipsoidal z, ``col``/``row`` and two attributes as ``sgmpointcloud`` writes them),
written by ``write_points_gpkg`` (OGR makes the tables, SQLite takes the rows in one transaction, the geometry
blobs built by numpy; then OGR's R-tree) and, as the peer, through OGR feature by feature in one transaction
(``ogr.Feature`` + ``CreateFeature`` per point, with the R-tree: how the writer worked before).  Both files are
read back with OGR (feature count, and the first and last point's coordinates compared).

Usage: .venv/bin/python benchmarks/bench_gpkg.py [--points 1000000] [--no-peer]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def _link() -> str:
    root = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
    (root / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
    return str(root)


def ogr_feature_by_feature(path, points, layer="points"):
    """The peer: every point an ogr.Feature, in one transaction (the writer before the SQLite path)."""
    from osgeo import ogr, osr

    srs = osr.SpatialReference()
    srs.ImportFromWkt(points.crs.to_wkt())
    srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    lyr = ds.CreateLayer(layer, srs, ogr.wkbPoint25D, ["SPATIAL_INDEX=YES"])
    columns = {"col": points.col, "row": points.row, **points.attributes}
    lists = []
    for name, values in columns.items():
        real = values.dtype.kind == "f"
        lyr.CreateField(ogr.FieldDefn(name, ogr.OFTReal if real else ogr.OFTInteger64))
        lists.append((lyr.GetLayerDefn().GetFieldIndex(name), values.astype(np.float64 if real else np.int64).tolist(),
                      real))
    defn = lyr.GetLayerDefn()
    xs, ys, zs = points.x.tolist(), points.y.tolist(), points.z.tolist()
    lyr.StartTransaction()
    for i in range(len(points)):
        feat = ogr.Feature(defn)
        geom = ogr.Geometry(ogr.wkbPoint25D)
        geom.AddPoint(xs[i], ys[i], zs[i])
        feat.SetGeometryDirectly(geom)
        for idx, values, real in lists:
            value = values[i]
            if real and not math.isfinite(value):
                feat.SetFieldNull(idx)
            else:
                feat.SetField(idx, value)
        lyr.CreateFeature(feat)
    lyr.CommitTransaction()
    ds = None


def check(path, points):
    from osgeo import ogr

    ds = ogr.Open(str(path))
    lyr = ds.GetLayer(0)
    n = lyr.GetFeatureCount()
    f_first, f_last = lyr.GetFeature(1), lyr.GetFeature(len(points))  # kept: a geometry dies with its feature
    first, last = f_first.GetGeometryRef(), f_last.GetGeometryRef()
    ok = (n == len(points) and (first.GetX(), first.GetY(), first.GetZ()) == (points.x[0], points.y[0], points.z[0])
          and (last.GetX(), last.GetY(), last.GetZ()) == (points.x[-1], points.y[-1], points.z[-1]))
    first = last = f_first = f_last = lyr = ds = None
    return n, ok


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--no-peer", action="store_true", help="skip the feature-by-feature OGR peer")
    args = ap.parse_args(argv)
    sys.path.insert(0, _link())
    from osgeo import gdal

    from sar_optical_stereo.core.pointcloud.export import PointSet, write_points_gpkg

    rng = np.random.default_rng(3)
    n = args.points
    x = 690_000.0 + rng.uniform(0, 1000, n)
    y = 5_334_000.0 + rng.uniform(0, 1000, n)
    z = 500.0 + rng.normal(0, 10, n)
    cost = rng.integers(0, 5000, n).astype(np.uint16)
    ti = rng.gamma(2.0, 50.0, n).astype(np.float32)
    ti[::1000] = np.nan
    pts = PointSet(x, y, z, x, y, z, rng.uniform(0, 5000, n), rng.uniform(0, 5000, n), "EPSG:32632",
                   {"cost": cost, "target_intensity": ti})
    print(f"GDAL {gdal.__version__}, {os.cpu_count()} CPU(s), {n:,} points")
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        write_points_gpkg(Path(tmp) / "new.gpkg", pts)
        t_new = time.perf_counter() - t0
        count, ok = check(Path(tmp) / "new.gpkg", pts)
        size = (Path(tmp) / "new.gpkg").stat().st_size / 1e6
        print(f"write_points_gpkg (SQLite rows, numpy blobs, R-tree): {t_new:.2f} s, {size:.1f} MB, "
              f"read back {count:,} points, first/last equal: {ok}")
        if not args.no_peer:
            t0 = time.perf_counter()
            ogr_feature_by_feature(Path(tmp) / "peer.gpkg", pts)
            t_peer = time.perf_counter() - t0
            count, ok = check(Path(tmp) / "peer.gpkg", pts)
            size = (Path(tmp) / "peer.gpkg").stat().st_size / 1e6
            print(f"OGR feature by feature (the writer before):           {t_peer:.2f} s, {size:.1f} MB, "
                  f"read back {count:,} points, first/last equal: {ok}")
            print(f"speed-up: {t_peer / t_new:.1f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
