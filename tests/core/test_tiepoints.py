"""Automatic tie points (core/matching/tiepoints.py): the curve intersection against GDAL's RPC transformer, the
robust across-curve model on constructed offsets, the spread, and SIFT tie points on the real Pleiades pair."""

from __future__ import annotations

import numpy as np
import pytest
from osgeo import gdal

from sar_optical_stereo.core.adjustment.block import TiePoints, adjust
from sar_optical_stereo.core.errors import InputError, InsufficientDataError
from sar_optical_stereo.core.matching.tiepoints import (
    _spread,
    across_model,
    feature_tie_points,
    given_tie_points,
    intersect_on_curves,
    stretch_to_uint8,
    structure_candidates,
)
from sar_optical_stereo.core.rpc.readers import read_raster_rpc

EXACT = ["METHOD=RPC", "RPC_PIXEL_ERROR_THRESHOLD=1e-9", "RPC_MAX_ITERATIONS=100"]
H_RANGE = (2200.0, 2450.0)  # the Pleiades scene's heights are 2270-2380 m (MANIFEST)


@pytest.fixture(scope="module")
def pair(shared_data):
    folder = shared_data / "s2p_pleiades_pair"
    paths = folder / "img_01.tif", folder / "img_02.tif"
    return paths, read_raster_rpc(paths[0]), read_raster_rpc(paths[1])


def _gdal_pixels(paths, col, row, h):
    """img_01 pixels at heights h -> img_02 pixels, by GDAL's RPC transformer (the independent chain)."""
    t_src = gdal.Transformer(gdal.Open(str(paths[0])), None, EXACT)
    t_tgt = gdal.Transformer(gdal.Open(str(paths[1])), None, EXACT)
    ground, ok1 = t_src.TransformPoints(0, np.column_stack([col, row, h]).tolist())
    pix, ok2 = t_tgt.TransformPoints(1, [[g[0], g[1], z] for g, z in zip(ground, h)])
    assert all(ok1) and all(ok2)
    return np.asarray(pix)[:, 0], np.asarray(pix)[:, 1]


def test_intersection_finds_height_and_offset_of_gdal_made_pairs(pair):
    paths, ra, rb = pair
    rng = np.random.default_rng(3)
    n = 40
    col, row, h = rng.uniform(50, 974, n), rng.uniform(50, 974, n), rng.uniform(2270, 2380, n)
    tc, tr = _gdal_pixels(paths, col, row, h)
    # the direction of the curve at each point, from GDAL too, and a known offset across it
    tc1, tr1 = _gdal_pixels(paths, col, row, h + 1.0)
    u = np.column_stack([tc1 - tc, tr1 - tr])
    u /= np.linalg.norm(u, axis=1)[:, None]
    normal = np.column_stack([-u[:, 1], u[:, 0]])  # right of the direction of rising height, rows down
    offset = rng.uniform(-3.0, 3.0, n)
    hh, across, along = intersect_on_curves(ra, rb, col, row, tc + offset * normal[:, 0], tr + offset * normal[:, 1],
                                            *H_RANGE)
    # GDAL's transformer and ours agree to its 1e-9 px threshold; the curve bends by ~1e-4 px per metre, so the
    # tangent's error over a 3 px offset moves the foot by < 1e-3 px: 2e-3 m at 0.6 px/m, < 1e-3 px across
    np.testing.assert_allclose(hh, h, atol=5e-3)
    np.testing.assert_allclose(across, offset, atol=1e-3)
    np.testing.assert_allclose(along, 0.0, atol=1e-3)
    # outside the range: the height is clipped and the distance past its end is reported along the curve
    hh, _, along = intersect_on_curves(ra, rb, col[:3], row[:3], tc[:3], tr[:3], 2390.0, 2450.0)
    assert np.all(hh == 2390.0) and np.all(np.abs(along) > 1.0)


def test_across_model_recovers_an_affine_offset_and_rejects_blunders():
    rng = np.random.default_rng(5)
    n = 300
    col, row = rng.uniform(0, 2000, n), rng.uniform(0, 3000, n)
    truth = -0.7 + 0.2 * (col - col.mean()) / 3000 - 0.1 * (row - row.mean()) / 3000
    noise = rng.normal(0, 0.15, n)
    across = truth + noise
    bad = rng.choice(n, 30, replace=False)
    across[bad] += rng.choice([-1, 1], 30) * rng.uniform(2, 20, 30)
    model, kept, sigma = across_model(col, row, across)
    assert not kept[bad].any()
    assert kept.sum() >= 0.97 * (n - 30)  # a 3-sigma cut keeps 99.7 % of Gaussian noise; measured 270 of 270
    # least squares on 270 points with sigma 0.15 px: the constant's sigma 0.009 px (measured error 0.008), the
    # column slope's 0.05 (measured 0.136 for 0.2); about 3 sigma
    assert model["c0"] == pytest.approx(-0.7, abs=0.04)
    assert model["c_col"] * 3000 / model["scale"] == pytest.approx(0.2, abs=0.15)
    assert sigma == pytest.approx(0.15, rel=0.2)  # the MAD estimate of 270 values: relative sigma ~6 %; measured 0.143
    # few points: a constant, the median
    model, kept, _ = across_model(col[:5], row[:5], np.array([1.0, 1.1, 0.9, 1.05, 7.0]))
    assert model["c0"] == pytest.approx(1.025) and kept.tolist() == [True, True, True, True, False]


def test_spread_takes_cells_in_turn():
    rng = np.random.default_rng(2)
    col = np.concatenate([rng.uniform(0, 10, 500), rng.uniform(90, 100, 5)])  # a crowded cell and a sparse one
    row = rng.uniform(0, 10, col.size)
    distinct = rng.uniform(0, 1, col.size)
    pick = _spread(col, row, distinct, (0.0, 0.0, 100.0, 100.0), 10, 10)
    assert pick.size == 10
    assert np.sum(col[pick] > 50) == 5  # the sparse cell gives all its points before the crowded one its 6th
    crowded = pick[col[pick] < 50]
    best = np.argsort(-distinct[:500])[:5]
    assert set(crowded.tolist()) == set(best.tolist())  # the most distinct of the crowded cell


def test_stretch_and_bad_inputs():
    img = np.arange(100.0).reshape(10, 10)
    img[0, 0] = np.nan
    u8, mask = stretch_to_uint8(img)
    assert u8.dtype == np.uint8 and mask[0, 0] == 0 and mask[5, 5] == 255 and u8.max() == 255
    with pytest.raises(InsufficientDataError, match="constant"):
        stretch_to_uint8(np.ones((20, 20)))
    with pytest.raises(InputError, match="height range"):
        feature_tie_points(img, img, None, None, 10.0, 5.0)


def test_pleiades_pair_offset_found_and_removed_by_a_shift(pair):
    """The real pair's target sits about -0.72 px across the curves (the issue's measurement: SIFT matches through
    GDAL's RPC transformer); automatic tie points find it, and a shift fitted to half of them leaves the other
    half within 0.1 px (the issue's goal)."""
    paths, ra, rb = pair
    a = gdal.Open(str(paths[0])).ReadAsArray().astype(np.float32)
    b = gdal.Open(str(paths[1])).ReadAsArray().astype(np.float32)
    tp = feature_tie_points(a, b, ra, rb, *H_RANGE, max_points=400)
    s = tp.summary
    assert len(tp) == 400 and s["consistent"] > 2000  # measured 4453 of 4684 mutual matches
    assert s["across_median_px"] == pytest.approx(-0.72, abs=0.1)  # measured -0.714
    assert np.all((tp.h > 2250) & (tp.h < 2400))  # the scene's heights, 2270-2380 m
    assert s["across_sigma_px"] < 0.6  # measured 0.32 px
    # the across offsets agree with GDAL's chain at the points' own heights
    gc, gr = _gdal_pixels(paths, tp.ref_col[:20], tp.ref_row[:20], tp.h[:20])
    np.testing.assert_allclose(np.hypot(tp.tgt_col[:20] - gc, tp.tgt_row[:20] - gr), np.abs(tp.across_px[:20]),
                               atol=2e-3)
    fit = np.arange(len(tp)) % 2 == 0
    tps = tp.to_tie_points()
    half = TiePoints(tps.ids[fit], tps.ref_col[fit], tps.ref_row[fit], tps.tgt_col[fit], tps.tgt_row[fit],
                     h=tps.h[fit])
    corrected = adjust(ra, rb, half, model="shift").corrected_model
    _, across, _ = intersect_on_curves(ra, corrected, tp.ref_col[~fit], tp.ref_row[~fit], tp.tgt_col[~fit],
                                       tp.tgt_row[~fit], *H_RANGE)
    assert abs(np.median(across)) <= 0.1  # measured 0.040 px
    assert set(tp.rows()[0]) == {"id", "ref_col", "ref_row", "tgt_col", "tgt_row", "h", "score", "distinctness",
                                 "method", "enabled"}
    # cosine similarities of 128-element float32 descriptors computed in float64: <= 1 up to ~128 eps (3e-14)
    # in any summation order; distinctness > 1 - ratio (0.8) up to one division's round-off: bounds 1e-12
    assert np.all((tp.score > 0.5) & (tp.score <= 1.0 + 1e-12)) and np.all(tp.distinctness > 0.2 - 1e-12)


def test_structure_candidates_fall_on_corners_not_on_edges_or_flat_ground():
    """A bright rectangle on a uniform background: in the cells that hold one of its corners the candidate lies
    on that corner (the structure tensor's smaller eigenvalue peaks there; on an edge it is ~0)."""
    img = np.full((200, 200), 10.0)
    img[50:150, 50:150] = 100.0  # corners at (50, 50), (150, 50), (50, 150), (150, 150) (col, row)
    col, row, strength = structure_candidates(img, grid=2, border=10)
    assert col.size == 4
    corners = np.array([[50, 50], [150, 50], [50, 150], [150, 150]], float)
    d = np.hypot(col[:, None] - corners[None, :, 0], row[:, None] - corners[None, :, 1]).min(axis=1)
    # px: the tensor integrated over an 8 px Gaussian peaks inside the corner, on its diagonal, at a fraction of
    # that scale (measured 4.5 px along each axis, 6.4 px away); the bound is the integration scale itself
    assert np.all(d <= 8.0)
    inside = (col > 50) & (col < 150) & (row > 50) & (row < 150)
    assert inside.all()  # on the bright side of each corner, on its diagonal
    np.testing.assert_allclose(np.abs(col - 100.0), np.abs(row - 100.0), atol=1.0)
    assert structure_candidates(img, grid=20, border=80)[0].size == 25  # 40 px left: 5 x 5 cells of 8 px
    with pytest.raises(InsufficientDataError, match="too small"):
        structure_candidates(img, grid=20, border=97)


@pytest.fixture(scope="module")
def scene(default_scene_folder):
    import json

    from sar_optical_stereo.core.io.dem import Dem
    from sar_optical_stereo.core.rpc.model import Rpc

    folder = default_scene_folder
    truth = json.loads((folder / "truth.json").read_text())
    return {"folder": folder, "truth": truth, "sar": read_raster_rpc(folder / "sar_rpc.vrt"),
            "optical": read_raster_rpc(folder / "optical.tif"),
            "true": Rpc.from_gdal_metadata(truth["optical"]["true_rpc"]), "dem": Dem.open(folder / "dem.tif")}


def _across_of_bias(scene, col, row, h):
    """The across-curve part of the injected bias at reference pixels: the delivered RPC's curve minus the true
    one, across the curve (the bias the tie points alone can tell)."""
    tc, tr = (np.asarray(v) for v in _transfer(scene["sar"], scene["true"], col, row, h))
    _, across, _ = intersect_on_curves(scene["sar"], scene["optical"], col, row, tc, tr, *scene["sar"].height_range)
    return across


def _transfer(a, b, col, row, h):
    from sar_optical_stereo.core.sensor import transfer

    return transfer(a, b, col, row, h)


def test_given_tie_points_are_passed_on_unchanged_with_their_across_offsets(scene):
    """The simulator's tie points (roof corners, 0.3 px noise, 2 blunders) checked against the delivered RPC:
    nothing changes, and their across-curve offsets are the injected bias's across part."""
    import csv

    tps = scene["truth"]["tie_points"]
    with open(scene["folder"] / "tiepoints.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))  # the measured target pixels (noise and blunders), as a user has them
    assert [r["id"] for r in rows] == [str(p["id"]) for p in tps]
    tp = TiePoints(np.array([r["id"] for r in rows], object), *(np.array([float(r[k]) for r in rows])
                                                                 for k in ("ref_col", "ref_row", "tgt_col", "tgt_row")),
                   h=[p["h"] for p in tps])
    tp.h[:3] = np.nan  # an unknown height stays unknown
    out = given_tie_points(tp, scene["sar"], scene["optical"], *scene["sar"].height_range)
    assert out.method == "given" and len(out) == len(tps)
    np.testing.assert_array_equal(out.tgt_col, tp.tgt_col)
    assert np.isnan(out.h[:3]).all() and np.array_equal(out.h[3:], tp.h[3:])
    expected = _across_of_bias(scene, tp.ref_col, tp.ref_row, np.array([p["h"] for p in tps]))
    good = ~np.array([p["blunder"] for p in tps])
    # px: the measured pixels' noise (0.3 px per component) over 38 points; the median within 0.15 px
    assert abs(np.median(out.across_px[good] - expected[good])) <= 0.15


@pytest.mark.slow
def test_structure_tie_points_find_the_bias_across_the_curves_on_the_sample_scene(scene):
    """SAR-optical tie points without a tie-point file (the default scene, DEM heights): >= 20 points whose
    across-curve offsets give the injected bias's across part within 0.3 px (the issue's goal for that part;
    the along part needs heights, see the README)."""
    from sar_optical_stereo.core.matching.tiepoint_job import find_tie_points

    folder = scene["folder"]
    job = find_tie_points(str(folder / "sar_rpc.vrt"), str(folder / "optical.tif"), dem=scene["dem"])
    pts = job.points
    assert job.method == "structure" and len(pts) >= 20  # measured 127 of 144 candidates
    assert np.isnan(pts.h).all() and np.isfinite(pts.summary["h_dem"]).all()  # h left to the DEM
    expected = _across_of_bias(scene, pts.ref_col, pts.ref_row, pts.summary["h_dem"])
    # px: the matching's systematic across error on this scene (buildings' layover and shadows) measured 0.17 px
    assert abs(np.median(pts.across_px - expected)) <= 0.3
    # each point against the true RPC: the match lies on its true curve to within the matching noise (measured
    # robust sigma 0.63 px)
    _, across_true, _ = intersect_on_curves(scene["sar"], scene["true"], pts.ref_col, pts.ref_row, pts.tgt_col,
                                            pts.tgt_row, *scene["sar"].height_range)
    assert np.mean(np.abs(across_true) <= 1.5) >= 0.8
    assert pts.summary["heights_from"].startswith("DEM")


def test_find_tie_points_refuses_bad_requests(scene, shared_data):
    from sar_optical_stereo.core.matching.tiepoint_job import find_tie_points

    folder = scene["folder"]
    with pytest.raises(InputError, match="Unknown tie point method"):
        find_tie_points(str(folder / "sar_rpc.vrt"), str(folder / "optical.tif"), method="sift")
    with pytest.raises(InputError, match="chooses its own points"):
        find_tie_points(str(folder / "sar_rpc.vrt"), str(folder / "optical.tif"), method="features",
                        points=np.array([[100.0, 100.0]]))
    with pytest.raises(InputError, match="no RPC"):
        find_tie_points(str(folder / "sar.tif"), str(folder / "optical.tif"))


def test_block_adjustment_splits_the_bias_along_and_across_the_curves(scene):
    """The simulator's tie points with their true heights: the bias the adjustment finds, split at the points'
    centre, against the injected bias split by the curve's direction there (the simulator's parallax rate gives
    the px per metre)."""
    import csv

    with open(scene["folder"] / "tiepoints.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    tp = TiePoints(np.array([r["id"] for r in rows], object),
                   *(np.array([float(r[k]) for r in rows]) for k in ("ref_col", "ref_row", "tgt_col", "tgt_row", "h")))
    res = adjust(scene["sar"], scene["optical"], tp, model="shift")
    sp = res.split
    geometry = scene["truth"]["geometry"]
    # px per m: the simulator's epipolar parallax at the scene centre; the points' centre lies elsewhere (2 %)
    assert sp["px_per_m"] == pytest.approx(geometry["epipolar_parallax_optical_px_per_m"], rel=0.02)
    t = np.array(sp["direction"])
    b = np.array([scene["truth"]["bias"]["col_px"], scene["truth"]["bias"]["row_px"]])
    # px: the shift from 38 points with 0.3 px noise is within 0.1 px of the injected one (test_block_adjustment)
    assert sp["along_px"] == pytest.approx(b @ t, abs=0.1)
    assert sp["across_px"] == pytest.approx(b @ np.array([-t[1], t[0]]), abs=0.1)
    # along_m is computed as this very quotient of the same two doubles: equal bit for bit (rel 1e-12 allows
    # the dot product b.t to be formed once more in another order: <= 2 eps)
    assert sp["along_m"] == pytest.approx(sp["along_px"] / sp["px_per_m"], rel=1e-12)
    # the standard deviations: sigma0 (~0.3 px) over sqrt(38 points)
    assert 0.02 < sp["across_std_px"] < 0.1 and 0.02 < sp["along_std_px"] < 0.1


def _scene_tie_points(scene, own_h: int | None = None):
    import csv

    with open(scene["folder"] / "tiepoints.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    v = {k: np.array([float(r[k]) for r in rows]) for k in ("ref_col", "ref_row", "tgt_col", "tgt_row", "h")}
    h = None
    if own_h is not None:
        h = np.full(len(rows), np.nan)
        h[:own_h] = v["h"][:own_h]
    return TiePoints(np.array([r["id"] for r in rows], object), v["ref_col"], v["ref_row"], v["tgt_col"],
                     v["tgt_row"], h=h), v["h"]


def test_heights_as_unknowns_let_accurate_heights_decide_the_along_part(scene):
    """The scene's roof-corner tie points, 5 with their true heights (LiDAR-like) and the rest with only the DEM's
    (15 m too low on the roofs): held fixed, the DEM heights drag the bias along the curves by ~20 px; estimated
    with the bias (Grodecki & Dial with ground points), the 5 accurate heights decide it and the DEM points'
    heights move up to their roofs."""
    tp, h_true = _scene_tie_points(scene, own_h=5)
    truth = np.array([scene["truth"]["bias"]["col_px"], scene["truth"]["bias"]["row_px"]])
    fixed = adjust(scene["sar"], scene["optical"], tp, model="shift", dem=scene["dem"])
    assert np.hypot(*(np.array(fixed.bias_at_centre()) - truth)) > 10.0  # px: measured 22 (seed 19)
    est = adjust(scene["sar"], scene["optical"], tp, model="shift", dem=scene["dem"],
                 height_sigma={"tie point": 0.3, "DEM": 20.0})
    # px: the 5 heights' 0.3 m at 1.84 px/m over sqrt(5), the points' 0.3 px noise: measured 0.02 px (seed 19)
    np.testing.assert_allclose(est.bias_at_centre(), truth, atol=0.3)
    good = est.used & (est.height_sources == "DEM")
    # m: each roof height from its two image residuals with the bias known: 0.3 px / 1.84 px/m (measured 0.16)
    assert np.median(np.abs(est.heights[good] - h_true[good])) < 0.5
    assert np.all(est.heights[:5] == pytest.approx(h_true[:5], abs=0.05))  # m: held by their 0.3 m
    with pytest.raises(InputError, match="positive number of metres"):
        adjust(scene["sar"], scene["optical"], tp, dem=scene["dem"], height_sigma={"DEM": -1.0})


def test_standardised_residuals_of_a_shift_take_out_each_points_leverage(scene):
    """A shift from k points: each used point's leverage is 1/k in both components (the design is a column of
    ones), so its standardised residual is |v| / (sigma0 sqrt(1 - 1/k))."""
    tp, h_true = _scene_tie_points(scene)
    tp.h = h_true
    res = adjust(scene["sar"], scene["optical"], tp, model="shift")
    k = res.n_used
    expected = res.norm / (res.sigma0_px * np.sqrt(1.0 - 1.0 / k))
    # round-off: a few operations on numbers of order 1 (bound 1e-9 relative)
    np.testing.assert_allclose(res.standardised[res.used], expected[res.used], rtol=1e-9)
    # rejected points are not in the fit: no leverage to take out
    np.testing.assert_allclose(res.standardised[res.rejected], res.norm[res.rejected] / res.sigma0_px, rtol=1e-9)


def test_transfer_and_curve_tangent_take_scalars_and_arrays_alike(pair):
    """core.sensor.transfer on scalars gives the array call's numbers (the localisation's Newton iteration stops
    within its 1e-9 px threshold; measured 7e-12 px apart, as a batch may take one more step), and
    curve_tangent's slope is the chord over +-1 m of GDAL's own chain on the Pleiades pair (a smooth RPC: the
    central difference's error is ~1e-9 px/m, GDAL's iterative inverse 1e-9 px: bound 1e-6 px/m)."""
    from sar_optical_stereo.core.sensor import curve_tangent, transfer

    paths, ra, rb = pair
    cols, rows, hs = np.array([100.5, 700.25]), np.array([200.5, 650.75]), np.array([2300.0, 2350.0])
    tc, tr = transfer(ra, rb, cols, rows, hs)
    for k in range(2):
        c, r = transfer(ra, rb, float(cols[k]), float(rows[k]), float(hs[k]))
        assert np.shape(c) == ()
        np.testing.assert_allclose([float(c), float(r)], [tc[k], tr[k]], atol=2e-9)  # px: two thresholds
    c0, r0, uc, ur = curve_tangent(ra, rb, cols, rows, hs)
    assert np.array_equal(c0, tc) and np.array_equal(r0, tr)
    gp = _gdal_pixels(paths, cols, rows, hs + 1.0)
    gm = _gdal_pixels(paths, cols, rows, hs - 1.0)
    np.testing.assert_allclose(uc, (gp[0] - gm[0]) / 2.0, atol=1e-6)
    np.testing.assert_allclose(ur, (gp[1] - gm[1]) / 2.0, atol=1e-6)
