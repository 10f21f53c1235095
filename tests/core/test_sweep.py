"""The height sweep along implicit epipolar curves (core.matching.sweep, .tiles, .draped) and the point
cloud run (core.pointcloud.pipeline).

Truths: GDAL's RPC transformer for the geometry; for the heights, a target rendered from the real Pleiades
reference's texture draped on a known smooth surface through the real target RPC (``core.matching.draped``,
itself checked against the exact line-of-sight chain), so that every reference pixel's true height is where
its line of sight meets that surface.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from osgeo import gdal

from sar_optical_stereo.core.errors import InputError, NoOverlapError, ValidityError
from sar_optical_stereo.core.io.dem import Dem
from sar_optical_stereo.core.matching.draped import drape_target
from sar_optical_stereo.core.matching.sgm import Workspace
from sar_optical_stereo.core.matching.sweep import Grid, Heights, SweepGeometry, SweepParams, height_step
from sar_optical_stereo.core.matching.tiles import (
    plan_sweep,
    run_sweep,
    tile_memory_mb,
    window_from_lonlat,
)
from sar_optical_stereo.core.progress import CallbackProgress
from sar_optical_stereo.core.rpc.model import Rpc
from sar_optical_stereo.core.vertical import declared_datum, horizontal_crs

WINDOW = (300, 300, 256, 256)  # reference pixels of img_01 (inside s2p's ROI)
H_MIN, H_MAX = 2280.0, 2360.0


def _models(pair):
    d1, d2 = gdal.Open(str(pair / "img_01.tif")), gdal.Open(str(pair / "img_02.tif"))
    ref = Rpc.from_gdal_metadata(d1.GetMetadata("RPC")).copy(image_size=(d1.RasterXSize, d1.RasterYSize))
    tgt = Rpc.from_gdal_metadata(d2.GetMetadata("RPC")).copy(image_size=(d2.RasterXSize, d2.RasterYSize))
    return d1, d2, ref, tgt


def _surface(ref, offset_m: float = 0.0) -> Dem:
    """A smooth known surface over the scene: 2320 m +- 12 m of waves (180 m x 140 m) and a 5 % slope
    (``offset_m`` higher: a DEM in the wrong datum)."""
    lon, lat = ref.localise(np.array([0.0, 1024, 0, 1024]), np.array([0.0, 0, 1024, 1024]), np.full(4, 2320.0))
    lo0, lo1 = lon.min() - 0.002, lon.max() + 0.002
    la0, la1 = lat.min() - 0.002, lat.max() + 0.002
    n = 400
    xx, yy = np.meshgrid(np.arange(n) + 0.5, np.arange(n) + 0.5)
    mx = xx * (lo1 - lo0) / n * 103_000.0
    my = yy * (la1 - la0) / n * 111_000.0
    z = offset_m + 2320 + 12 * np.sin(2 * np.pi * mx / 180) * np.cos(2 * np.pi * my / 140) + 0.05 * (mx - mx.mean())
    return Dem.from_array(z, (lo0, (lo1 - lo0) / n, 0, la1, 0, -(la1 - la0) / n), "EPSG:4326", "ellipsoid")


@pytest.fixture(scope="module")
def draped(shared_data, tmp_path_factory):
    """(reference path, draped target, surface, reference RPC) for WINDOW."""
    pair = shared_data / "s2p_pleiades_pair"
    _, d2, ref, _ = _models(pair)
    dem = _surface(ref)
    out = tmp_path_factory.mktemp("draped") / "target.tif"
    target = drape_target(str(pair / "img_01.tif"), d2.GetMetadata("RPC"), (d2.RasterXSize, d2.RasterYSize), dem,
                          WINDOW, str(out))
    return str(pair / "img_01.tif"), target, dem, ref


def _errors(result, dem, ref, n=3000):
    """|matched - true| (m) at n random grid pixels with a height, and the fraction of them valid."""
    cols, rows = result.pixel_positions()
    idx = np.random.default_rng(0).choice(cols.size, n, replace=False)
    _, _, truth = ref.localise_on_dem(cols.ravel()[idx], rows.ravel()[idx], dem)
    h = result.height.ravel()[idx]
    ok = np.isfinite(h)
    return np.abs(h[ok] - truth[ok]), float(ok.mean())


# --- geometry ---------------------------------------------------------------------------------------------


def test_sweep_positions_agree_with_gdal_rpc_chain(shared_data):
    d1, d2, ref, tgt = _models(shared_data / "s2p_pleiades_pair")
    grid = Grid(300.0, 300.0, 1.0, 200, 200)
    heights = Heights.spanning(H_MIN, H_MAX, 1.9)
    geom = SweepGeometry(ref, tgt, grid, heights)
    # the sweep's own check against the exact chain (it refines below 0.02 px): an interpolation error, measured
    # 1.93e-5 px (both passes)
    assert geom.error_px <= 5e-5
    rng = np.random.default_rng(1)
    worst = 0.0
    for k in (0, 7, 20, 33, 42):
        h = heights.at(k)
        opts = ["METHOD=RPC", f"RPC_HEIGHT={h}", "RPC_PIXEL_ERROR_THRESHOLD=1e-8", "RPC_MAX_ITERATIONS=50"]
        t1, t2 = gdal.Transformer(d1, None, opts), gdal.Transformer(d2, None, opts)
        tc, tr = geom.positions(k)
        for i, j in rng.integers(0, 200, (40, 2)):
            ok, (lon, lat, _) = t1.TransformPoint(0, float(grid.cols(j)), float(grid.rows(i)))
            ok2, (c, r, _) = t2.TransformPoint(1, lon, lat)
            assert ok and ok2
            worst = max(worst, math.hypot(c - tc[i, j], r - tr[i, j]))
    # px: the float32 positions (coordinates < 1024 px: half an ulp is 3.05e-5 px, 4.3e-5 px over both axes), the
    # lattice's interpolation error (above; 2-3x its 1.9e-5 px) and GDAL's inverse (1e-8 px): measured 4.66e-5
    # (both passes)
    assert worst < 1e-4


def test_numba_interpolation_equals_numpy_reference(shared_data):
    _, _, ref, tgt = _models(shared_data / "s2p_pleiades_pair")
    grid = Grid(300.0, 300.0, 1.0, 150, 130)
    geom = SweepGeometry(ref, tgt, grid, Heights.spanning(H_MIN, H_MAX, 1.9), node_px=16)
    ii, jj = np.meshgrid(np.arange(130.0), np.arange(150.0), indexing="ij")
    for k in (0.0, 7.0, 12.5):
        a, b = geom._interpolate_points(ii.ravel(), jj.ravel(), np.full(ii.size, k))
        tc, tr = geom.positions(k)
        # the kernel stores float32: half an ulp, 2**-24 of the value, at most; the two float64 routes (a trilinear
        # formula here, bilinear kernel there) differ by ~1e-13 px, for which 1e-9 px is physically negligible.
        # Measured 1.53e-5 px at coordinates of 450-490 px, 5.0e-8 relative (both passes)
        assert np.all(np.abs(tc.ravel() - a) <= 2.0**-24 * np.abs(a) + 1e-9)
        assert np.all(np.abs(tr.ravel() - b) <= 2.0**-24 * np.abs(b) + 1e-9)


def test_a_range_that_ends_at_the_rpc_validity_keeps_its_top_hypotheses(shared_data):
    """HEIGHT_MAX at the RPCs' validity limit (a user's natural choice): the lattice's last hypothesis node used
    to sit up to 7 steps above the range, where the RPC gives no position, and every hypothesis of the last
    lattice interval came out NaN (here hypotheses 16..19 of 20: the top 7.6 m never matched)."""
    d1, d2, ref, tgt = _models(shared_data / "s2p_pleiades_pair")
    md1, md2 = d1.GetMetadata("RPC"), d2.GetMetadata("RPC")
    top = min(float(m["HEIGHT_OFF"]) + float(m["HEIGHT_SCALE"]) for m in (md1, md2))
    grid = Grid(300.0, 300.0, 1.0, 64, 64)
    for n in (20, 7, 2, 1):  # 7: a coarse hierarchy level; 1: a range of one hypothesis
        heights = Heights(top - (n - 1) * 1.9, 1.9, n)
        geom = SweepGeometry(ref, tgt, grid, heights)
        opts = ["METHOD=RPC", f"RPC_HEIGHT={heights.at(n - 1)}", "RPC_PIXEL_ERROR_THRESHOLD=1e-8",
                "RPC_MAX_ITERATIONS=50"]
        t1, t2 = gdal.Transformer(d1, None, opts), gdal.Transformer(d2, None, opts)
        tc, tr = geom.positions(n - 1)
        assert np.isfinite(tc).all() and np.isfinite(tr).all(), f"n={n}: positions at the top height are NaN"
        worst = 0.0
        for i, j in np.random.default_rng(2).integers(0, 64, (20, 2)):
            ok, (lon, lat, _) = t1.TransformPoint(0, float(grid.cols(j)), float(grid.rows(i)))
            ok2, (c, r, _) = t2.TransformPoint(1, lon, lat)
            assert ok and ok2
            worst = max(worst, math.hypot(c - tc[i, j], r - tr[i, j]))
        # px: the same budget as test_sweep_positions_agree_with_gdal_rpc_chain (float32 positions, the lattice's
        # interpolation, GDAL's inverse); measured 2.2e-5 px
        assert worst < 1e-4, f"n={n}: {worst:.2e} px from GDAL's chain"


def test_coarser_levels_span_the_same_heights():
    from sar_optical_stereo.core.matching.sweep import _level_heights

    for n, factor in ((22, 4), (21, 4), (2, 2), (1, 4), (100, 8), (9, 2)):
        fine = Heights(600.0, 0.542, n)
        coarse = _level_heights(fine, factor)
        # the same first and last height (round-off of a product of two doubles: 1e-9 m), never above the top
        assert coarse.h0 == fine.h0
        assert abs(coarse.at(coarse.n - 1) - fine.at(n - 1)) <= 1e-9
        # about factor x fewer hypotheses, never coarser than factor steps
        assert coarse.n == (n if n <= 2 else -(-(n - 1) // factor) + 1)
        assert coarse.step <= fine.step * factor + 1e-12


def test_height_step_moves_the_target_position_by_one_pixel(shared_data):
    _, _, ref, tgt = _models(shared_data / "s2p_pleiades_pair")
    step = height_step(ref, tgt, 400.0, 400.0, 2320.0)
    lon, lat = ref.localise(np.full(2, 400.0), np.full(2, 400.0), np.array([2320.0, 2320.0 + step]))
    c, r = tgt.project(lon, lat, np.array([2320.0, 2320.0 + step]))
    # px: the secant over h +- 0.5 m used over 1.9 m (the curve's curvature); measured 2.55e-7 (both passes)
    assert abs(math.hypot(c[1] - c[0], r[1] - r[0]) - 1.0) < 7.5e-7
    assert 1.8 < step < 2.0  # m per target pixel for this pair (measured 1.909)


def test_draped_target_matches_the_exact_chain(draped):
    _, target, _, _ = draped
    assert target.interpolation_error_px < 0.035  # reference px; measured 0.0141 (4 px lattice), both passes


# --- heights against the draped truth ------------------------------------------------------------------


@pytest.mark.parametrize("cost, levels, median_m, q90_m, over_1m, valid", [
    # measured (median / 90 % / over 1 m / valid on the grid, valid of the 3000 samples), the banded sweep:
    # census 0.177 / 0.464 / 1.47 % / 99.930 %, 100 %; mi (3 levels) 0.262 / 0.654 / 1.47 % / 99.477 %, 99.667 %;
    # weighted 0.188 / 0.481 / 0.37 % / 99.876 %, 100 %.  (The full volume per slice before it: 0.174, 0.264,
    # 0.183 m, valid 99.957, 99.736, 99.982 %: its left-right grid was the target's own pixels, now the
    # reference grid's ground spacing, which rejects a few more here and fewer wrong heights on SAR-optical.)
    # Height step 1.909 m: a median of 0.09-0.14 step.  Ceilings 2-2.4x the errors; the floors leave 2.3-3x the
    # invalid fraction.
    ("census", 1, 0.35, 0.9, 0.03, 0.998),
    ("mi", 3, 0.5, 1.3, 0.04, 0.985),
    ("weighted", 3, 0.35, 0.95, 0.01, 0.997),
])
def test_sweep_recovers_the_draped_surface(draped, cost, levels, median_m, q90_m, over_1m, valid):
    ref_path, target, dem, ref = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW,
                      params=SweepParams(cost=cost, levels=levels))
    result = run_sweep(plan)
    err, ok = _errors(result, dem, ref)
    assert result.valid_fraction >= valid
    assert ok >= valid
    assert np.median(err) <= median_m
    assert np.percentile(err, 90) <= q90_m
    assert np.mean(err > 1.0) <= over_1m


@pytest.mark.parametrize("h_min, h_max, dem_offset, missed", [
    (H_MIN, H_MAX, None, False),      # the surface (2283-2357 m over the window) inside the range
    (2330.0, 2400.0, None, True),     # its upper part only
    (2370.0, 2420.0, None, True),     # above all of it
    (None, None, 0.0, False),         # the DEM +- 8 m
    (None, None, 25.0, True),         # a DEM 25 m too high (a geoid left in): every pixel's range misses
])
def test_a_height_range_that_misses_the_terrain_is_flagged(draped, h_min, h_max, dem_offset, missed):
    """Measured (census; share of the heights in the outer 5 % of their range at each end / an even spread's
    10 %): inside 0.000 (range), 0.000 (DEM); upper part 0.377 (3.8 x); above 0.106 (1.05 x) with 44 % of the
    pixels valid; the DEM 25 m off 0.193 / 0.201 (0.96 x) with 19 % valid, against 100 % valid with the right
    range or DEM.  Flagged: more than 1.25 x, or 0.9 x and under half valid (core.matching.tiles)."""
    ref_path, target, dem, ref = draped
    kw = dict(h_min=h_min, h_max=h_max) if dem_offset is None else dict(dem=_surface(ref, dem_offset),
                                                                         dem_margin=8.0)
    plan = plan_sweep(ref_path, str(target.path), window=WINDOW, **kw)
    result = run_sweep(plan)
    share, even = result.range_ends()
    assert result.range_missed() is missed, (share, even, result.valid_fraction)


def test_dem_range_narrows_each_pixel_and_keeps_the_truth(draped):
    ref_path, target, dem, ref = draped
    plan = plan_sweep(ref_path, str(target.path), dem=dem, dem_margin=6.0, window=WINDOW)
    # the hypotheses span the DEM over the window +- 6 m, not 2280..2360
    assert plan.height_range.h_min > 2280 and plan.height_range.h_max < 2360
    job = plan.jobs[0]
    cols = np.broadcast_to(job.grid.cols()[None, :], job.grid.shape)
    rows = np.broadcast_to(job.grid.rows()[:, None], job.grid.shape)
    _, _, truth = ref.localise_on_dem(cols[::16, ::16].ravel(), rows[::16, ::16].ravel(), dem)
    lo, hi = job.h_low[::16, ::16].ravel(), job.h_high[::16, ::16].ravel()
    assert np.all(lo <= truth) and np.all(truth <= hi)
    # m: twice the margin plus the relief between lattice nodes 16 px (8 m) apart (measured median 15.2 m)
    assert np.median(hi - lo) < 2 * 6.0 + 5.0
    err, _ = _errors(run_sweep(plan), dem, ref)
    assert np.median(err) <= 0.35  # m, as with the full range; measured 0.176


def test_tiles_agree_with_one_tile(draped):
    ref_path, target, dem, ref = draped
    one = run_sweep(plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW))
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW, tile_size=100)
    assert plan.n_tiles == 9
    fractions = []
    tiled = run_sweep(plan, CallbackProgress(on_progress=fractions.append))
    assert Workspace.get()._arrays == {}  # the tiles' buffers are released after the run
    # progress never goes back: fractions are sums of tile shares in [0, 1], so round-off is a few ulp of 1
    # (2e-16 each); -1e-12 allows that on any processor and still catches a real step back
    assert fractions[-1] == pytest.approx(1.0) and np.all(np.diff(fractions) >= -1e-12)
    both = np.isfinite(one.height) & np.isfinite(tiled.height)
    assert both.mean() > 0.998  # measured 99.930 %
    diff = np.abs(one.height - tiled.height)[both]
    assert np.mean(diff <= plan.heights.step) > 0.999  # measured 100 % within one step (both passes)
    err, _ = _errors(tiled, dem, ref)
    assert np.median(err) <= 0.35  # m; measured 0.177


def test_grid_spacing_gives_exact_points_on_a_coarser_grid(draped):
    ref_path, target, dem, ref = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW, grid_spacing_m=1.0)
    assert plan.grid.step == pytest.approx(1.0 / 0.5, rel=0.15)  # Pleiades: about 0.5 m pixels
    assert plan.grid.width == pytest.approx(WINDOW[2] / plan.grid.step, abs=1)
    err, valid = _errors(run_sweep(plan), dem, ref, n=1500)
    # measured (both passes): 99.2 % valid, median 0.32 m (the same 1.9 m height step, on 2 x 2 averaged pixels)
    assert valid > 0.98
    assert np.median(err) <= 0.6


def test_tiles_on_a_local_dask_cluster_are_bit_identical(draped, local_cluster):
    ref_path, target, _, _ = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=(300, 300, 160, 120),
                      tile_size=64)
    assert plan.n_tiles == 6
    here = run_sweep(plan)
    there = run_sweep(plan, scheduler=local_cluster)
    for name in ("height", "cost", "reference", "target"):
        a, b = getattr(here, name), getattr(there, name)
        assert a.tobytes() == b.tobytes(), name


def test_a_cloud_streamed_from_a_dask_cluster_is_the_in_process_one_byte_for_byte(draped, local_cluster, tmp_path):
    """The tiles come back out of order from two workers; the writer gets them in tile order: the same files."""
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    ref_path, target, _, _ = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=(300, 300, 160, 120),
                      tile_size=64)
    files = {}
    for where, scheduler in (("here", None), ("there", local_cluster)):
        (tmp_path / where).mkdir()
        sgm_point_cloud(plan, PointCloudOutputs(str(tmp_path / where / "pc.las"), str(tmp_path / where / "dsm.tif")),
                        scheduler=scheduler)
        files[where] = [(tmp_path / where / name).read_bytes() for name in ("pc.las", "dsm.tif")]
    assert files["here"][0] == files["there"][0]
    here, there = (gdal.Open(str(tmp_path / w / "dsm.tif")).ReadAsArray() for w in ("here", "there"))
    assert here.tobytes() == there.tobytes()


# --- checks before any work -----------------------------------------------------------------------------


def test_plan_refuses_bad_requests_before_matching(shared_data, tmp_path):
    pair = shared_data / "s2p_pleiades_pair"
    ref, tgt = str(pair / "img_01.tif"), str(pair / "img_02.tif")
    with pytest.raises(ValidityError, match="validity"):
        plan_sweep(ref, tgt, h_min=-5000, h_max=9000)
    with pytest.raises(InputError, match="No height range"):
        plan_sweep(ref, tgt)
    with pytest.raises(InputError, match="empty"):
        plan_sweep(ref, tgt, h_min=2300, h_max=2300)
    with pytest.raises(NoOverlapError, match="outside the reference image"):
        plan_sweep(ref, tgt, h_min=H_MIN, h_max=H_MAX, window=(5000, 5000, 100, 100))
    with pytest.raises(InputError, match="empty"):
        plan_sweep(ref, tgt, h_min=H_MIN, h_max=H_MAX, window=(10, 10, 0, 100))
    with pytest.raises(InputError, match="memory limit of 100 MB"):
        plan_sweep(ref, tgt, h_min=H_MIN, h_max=H_MAX, memory_limit_mb=100)
    # an RPC one degree away: the images do not overlap
    d2 = gdal.Open(tgt)
    md = dict(d2.GetMetadata("RPC"))
    md["LONG_OFF"] = str(float(md["LONG_OFF"]) + 1.0)
    far = tmp_path / "far.tif"
    out = gdal.GetDriverByName("GTiff").Create(str(far), d2.RasterXSize, d2.RasterYSize, 1, gdal.GDT_Byte)
    out.SetMetadata(md, "RPC")
    out = None
    with pytest.raises(NoOverlapError, match="do not overlap"):
        plan_sweep(ref, str(far), h_min=H_MIN, h_max=H_MAX)
    plain = tmp_path / "plain.tif"
    gdal.GetDriverByName("GTiff").Create(str(plain), 10, 10, 1, gdal.GDT_Byte)
    with pytest.raises(InputError, match="carries no RPC"):
        plan_sweep(ref, str(plain), h_min=H_MIN, h_max=H_MAX)
    with pytest.raises(InputError, match="finer than"):
        plan_sweep(ref, tgt, h_min=H_MIN, h_max=H_MAX, grid_spacing_m=0.1)


def test_memory_cap_bounds_every_tile(shared_data):
    pair = shared_data / "s2p_pleiades_pair"
    plan = plan_sweep(str(pair / "img_01.tif"), str(pair / "img_02.tif"), h_min=H_MIN, h_max=H_MAX,
                      memory_limit_mb=300)
    assert plan.n_tiles > 1
    for job in plan.jobs:
        assert tile_memory_mb(job.grid.width, job.grid.height, plan.heights.n) <= 300
    covered = sum(job.inner[2] * job.inner[3] for job in plan.jobs)
    assert covered == plan.grid.width * plan.grid.height  # every grid pixel in exactly one tile's own part


def test_area_of_interest_maps_to_the_window_it_came_from(shared_data):
    _, _, ref, _ = _models(shared_data / "s2p_pleiades_pair")
    c0, r0, w, h = WINDOW
    lon, lat = ref.localise(np.array([c0, c0 + w, c0, c0 + w], float), np.array([r0, r0, r0 + h, r0 + h], float),
                            np.full(4, 2320.0))
    win = window_from_lonlat(ref, lon.min(), lat.min(), lon.max(), lat.max(), 2320.0, 2320.0)
    # the lon/lat box of a window's corners covers that window (and a little more: the box is axis-aligned)
    assert win[0] <= c0 + 1 and win[1] <= r0 + 1
    assert win[0] + win[2] >= c0 + w - 1 and win[1] + win[3] >= r0 + h - 1
    assert win[2] < 1.5 * w and win[3] < 1.5 * h


# --- the point cloud run ---------------------------------------------------------------------------------


def _gdal_lonlat(path, col, row, h):
    ds = gdal.Open(str(path))
    t = gdal.Transformer(ds, None, ["METHOD=RPC", f"RPC_HEIGHT={h}", "RPC_PIXEL_ERROR_THRESHOLD=1e-8"])
    ok, (lon, lat, _) = t.TransformPoint(0, float(col), float(row))
    assert ok
    return lon, lat


def _whole_cloud(plan, ref, crs):
    """The points of the plan's mosaic (run_sweep without a writer) made all at once: the whole-cloud path."""
    from sar_optical_stereo.core.pointcloud.export import points_from_heights

    mosaic = run_sweep(plan)
    cols, rows = mosaic.pixel_positions()
    attrs = {"cost": mosaic.cost, "reference_intensity": mosaic.reference, "target_intensity": mosaic.target}
    return mosaic, points_from_heights(ref, mosaic.height, crs=crs, attributes=attrs, pixel_cols=cols,
                                       pixel_rows=rows, on_failure="drop")


@pytest.mark.parametrize("spacing", [None, 1.0])
def test_point_cloud_run_writes_consistent_outputs(draped, tmp_path, spacing):
    import laspy
    import pyproj

    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    ref_path, target, dem, ref = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW, grid_spacing_m=spacing)
    outs = PointCloudOutputs(str(tmp_path / "pc.las"), str(tmp_path / "dsm.tif"), str(tmp_path / "height.tif"),
                             str(tmp_path / "points.gpkg"))
    run = sgm_point_cloud(plan, outs)
    n = run.summary["count"]
    mosaic, points = _whole_cloud(plan, ref, run.summary["epsg"])
    assert n == int(np.isfinite(mosaic.height).sum()) == len(points) == run.sweep.n_heights
    las = laspy.read(tmp_path / "pc.las")
    assert (las.header.version.major, las.header.version.minor) == (1, 4)
    assert len(las.points) == n
    las_crs = las.header.parse_crs()
    # UTM 40 S (La Reunion) with its ellipsoidal height axis: a 3-D CRS that says what z is
    assert horizontal_crs(las_crs).to_epsg() == 32740 and len(las_crs.axis_info) == 3
    assert declared_datum(las_crs) == "ellipsoid"
    assert {"cost", "target_intensity"} <= set(las.point_format.extra_dimension_names)
    # m: LAS stores 1 mm integers, half a millimetre off at most, plus 1 um (physically negligible) for the
    # round-off of the scaling (measured 0.5 mm + 1e-13 m, both passes); one tile: the same order
    np.testing.assert_allclose(np.asarray(las.z), points.z, rtol=0, atol=0.5e-3 + 1e-6)
    # the DSM against the surface at its cell centres
    ds = gdal.Open(str(tmp_path / "dsm.tif"))
    dsm = ds.GetRasterBand(1).ReadAsArray()
    nodata = ds.GetRasterBand(1).GetNoDataValue()
    gt = ds.GetGeoTransform()
    rows, cols = np.nonzero(dsm != nodata)
    x, y = gt[0] + (cols + 0.5) * gt[1], gt[3] + (rows + 0.5) * gt[5]
    lon, lat = pyproj.Transformer.from_crs(32740, 4326, always_xy=True).transform(x, y)
    err = np.abs(dsm[rows, cols] - dem.height(lon, lat))
    # m: the heights' error plus the surface's slope in a cell; measured 0.166 (native grid), 0.314 (1 m grid),
    # both passes
    assert np.median(err) < 0.6
    # cells with points: measured 98.3 % (native grid), 96.4 % (1 m grid), both passes
    assert (dsm != nodata).mean() > (0.96 if spacing is None else 0.92)
    # the height map is georeferenced by its RPC: GDAL puts its pixels where the points are
    hmap = gdal.Open(str(tmp_path / "height.tif")).ReadAsArray()
    assert hmap.shape == plan.grid.shape
    for k in np.random.default_rng(2).choice(n, 5, replace=False):
        j = int(round((points.col[k] - plan.grid.col0) / plan.grid.step - 0.5))
        i = int(round((points.row[k] - plan.grid.row0) / plan.grid.step - 0.5))
        # m: float32 storage (half an ulp at 2320 m: 1.2e-4 m); measured 0
        assert hmap[i, j] == pytest.approx(points.h[k], abs=1e-3)
        lon, lat = _gdal_lonlat(tmp_path / "height.tif", j + 0.5, i + 0.5, points.h[k])
        # deg: 1e-9 deg (~0.1 mm) is physically negligible; measured 3.6e-14 (both passes)
        assert abs(lon - points.lon[k]) < 1e-9 and abs(lat - points.lat[k]) < 1e-9
    from osgeo import ogr

    gpkg = ogr.Open(str(tmp_path / "points.gpkg"))  # kept: a layer dies with its data source
    assert gpkg.GetLayer(0).GetFeatureCount() == n


@pytest.mark.parametrize(("fill", "suffix"), [(0, ".las"), (4, ".laz")])
def test_outputs_streamed_tile_by_tile_equal_the_whole_cloud(draped, tmp_path, fill, suffix):
    """Nine tiles written as they come: the LAS a complete, growing cloud after every tile (read while the run
    goes on), and in the end the same points, DSM (medians per cell, holes filled alike), height map and
    GeoPackage as the whole-cloud writers make from the run's mosaic."""
    import laspy
    from osgeo import ogr

    from sar_optical_stereo.core.io.outputs import partial_marker
    from sar_optical_stereo.core.pointcloud.export import rasterise_dsm
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    ref_path, target, _, ref = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW, tile_size=90)
    assert plan.n_tiles >= 4
    seen = []

    def look(_fraction):
        partial = [p for p in tmp_path.iterdir() if partial_marker() in p.name and p.suffix == suffix]
        if partial:
            seen.append(len(laspy.read(partial[0]).points))

    outs = PointCloudOutputs(str(tmp_path / f"pc{suffix}"), str(tmp_path / "dsm.tif"), str(tmp_path / "height.tif"),
                             str(tmp_path / "points.gpkg"))
    run = sgm_point_cloud(plan, outs, dsm_resolution=0.7, fill_holes=fill,
                          progress=CallbackProgress(on_progress=look))
    mosaic, points = _whole_cloud(plan, ref, run.summary["epsg"])
    n = len(points)
    las = laspy.read(tmp_path / f"pc{suffix}")
    assert len(las.points) == run.summary["count"] == n
    # the file grew tile by tile and was a readable cloud each time
    assert len(set(seen)) >= plan.n_tiles - 1 and seen == sorted(seen) and max(seen) == n
    # the same points (another order: tile by tile); m: 1 mm LAS integers, as above
    for got, want in ((las.x, points.x), (las.y, points.y), (las.z, points.z)):
        np.testing.assert_allclose(np.sort(np.asarray(got)), np.sort(want), rtol=0, atol=0.5e-3 + 1e-6)
    # the header's bounds are the points' (not widened from an empty file's zeros); m, as above
    np.testing.assert_allclose(las.header.mins, [points.x.min(), points.y.min(), points.z.min()], atol=0.5e-3 + 1e-6)
    np.testing.assert_allclose(las.header.maxs, [points.x.max(), points.y.max(), points.z.max()], atol=0.5e-3 + 1e-6)
    # the DSM: exactly the whole cloud's (float32 medians of the same values, the same cells)
    want = rasterise_dsm(points, 0.7, fill_holes=fill)
    ds = gdal.Open(str(tmp_path / "dsm.tif"))
    got = ds.GetRasterBand(1).ReadAsArray()
    assert ds.GetGeoTransform() == pytest.approx(want.geotransform, abs=1e-9)
    np.testing.assert_array_equal(got, want.with_nodata())
    # a count of cells over their number on both sides (exact integers, any order): 1e-12 guards one division
    assert run.summary["dsm_filled_fraction"] == pytest.approx(float(np.isfinite(want.array).mean()), abs=1e-12)
    # the height map: the mosaic, pixel for pixel
    hmap = gdal.Open(str(tmp_path / "height.tif")).ReadAsArray()
    np.testing.assert_array_equal(hmap, np.where(np.isfinite(mosaic.height), mosaic.height, np.float32(-9999.0)))
    gpkg = ogr.Open(str(tmp_path / "points.gpkg"))
    assert gpkg.GetLayer(0).GetFeatureCount() == n
    # the summary's quantiles from a 1 cm histogram: within one bin of numpy's (m)
    for q in (1, 50, 99):
        assert run.summary["z_quantiles"][f"p{q}"] == pytest.approx(float(np.percentile(points.z, q)), abs=0.011)
    assert run.summary["bounds"] == pytest.approx((points.x.min(), points.y.min(), points.x.max(), points.y.max()),
                                                  abs=1e-9)
    assert [p.name for p in tmp_path.iterdir() if partial_marker() in p.name] == []


def test_cancelled_point_cloud_run_leaves_no_file(draped, tmp_path):
    from sar_optical_stereo.core.errors import Cancelled
    from sar_optical_stereo.core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud

    ref_path, target, _, _ = draped
    plan = plan_sweep(ref_path, str(target.path), h_min=H_MIN, h_max=H_MAX, window=WINDOW, tile_size=100)
    calls = []
    progress = CallbackProgress(on_progress=calls.append, is_cancelled=lambda: len(calls) > 3)
    with pytest.raises(Cancelled):
        sgm_point_cloud(plan, PointCloudOutputs(str(tmp_path / "pc.las"), str(tmp_path / "dsm.tif")),
                        progress=progress)
    assert list(tmp_path.iterdir()) == []


def test_the_sweep_takes_any_sensor_model(small_scene_folder):
    """The rigorous range-Doppler model in place of the RPC fitted to it (to 1e-9 px): the same heights, but
    for the last bits of a few samples; a model that is not one is refused before any work."""
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.sensor import SensorModel

    folder = small_scene_folder
    sar = read_sar_metadata(folder / "sar.json")
    assert isinstance(sar, SensorModel) and hasattr(sar, "localise_on_dem")
    kw = dict(h_min=550.0, h_max=590.0, params=SweepParams(cost="mi", levels=2))
    with_rpc = run_sweep(plan_sweep(str(folder / "sar_rpc.vrt"), str(folder / "optical_true.vrt"), **kw))
    plan = plan_sweep(str(folder / "sar_rpc.vrt"), str(folder / "optical_true.vrt"), reference_model=sar, **kw)
    assert plan.jobs[0].reference_model is sar
    with_model = run_sweep(plan)
    both = np.isfinite(with_rpc.height) & np.isfinite(with_model.height)
    either = np.isfinite(with_rpc.height) | np.isfinite(with_model.height)
    # positions differ by the RPC's fit error, 1e-9 px: a bilinear sample's last bits, rarely a Census bit or an
    # MI level, and then a height.  Measured: all 7,973 pixels with a height in one have it in both, at most
    # 6.1e-5 m apart (float32 heights near 570 m: half an ulp is 3.1e-5 m)
    assert both.sum() >= 0.99 * either.sum()
    assert np.mean(np.abs(with_rpc.height[both] - with_model.height[both]) <= 1e-3) >= 0.99  # m
    with pytest.raises(InputError, match="not a sensor model"):
        plan_sweep(str(folder / "sar_rpc.vrt"), str(folder / "optical_true.vrt"), reference_model=object(), **kw)
