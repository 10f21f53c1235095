"""Point cloud accuracy assessment (core/accuracy): point-to-plane distances against analytic planes,
statistics against exact values and sampling theory, readers/writers against the arrays written, the DEM
filter against outliers placed on purpose, and the simulator's LiDAR against its truth DSM."""

from __future__ import annotations

import math

import numpy as np
import pyproj
import pytest

from sar_optical_stereo.core.accuracy import (
    Cloud,
    accuracy_statistics,
    assess,
    dem_outlier_filter,
    dem_outlier_mask,
    plane_distances,
    read_cloud,
    read_cloud_with_notes,
    reproject,
    write_cloud,
)
from sar_optical_stereo.core.accuracy.distance import fit_planes
from sar_optical_stereo.core.errors import Cancelled, InputError, InsufficientDataError, NoOverlapError
from sar_optical_stereo.core.io.dem import Dem
from sar_optical_stereo.core.progress import CallbackProgress

# a tilted plane z = A x + B y + C in UTM 32N coordinates near Munich (local origin X0, Y0)
A, B, C = 0.3, -0.2, 520.0
X0, Y0 = 691_000.0, 5_334_000.0
NORMAL = np.array([-A, -B, 1.0]) / math.sqrt(A * A + B * B + 1.0)  # upward unit normal


def _plane_z(x, y):
    return A * (x - X0) + B * (y - Y0) + C


def _reference(n=40_000, size=200.0, seed=1):
    rng = np.random.default_rng(seed)
    x = X0 + rng.uniform(0, size, n)
    y = Y0 + rng.uniform(0, size, n)
    return np.column_stack([x, y, _plane_z(x, y)])


def _on_plane(n, seed, lo=20.0, hi=180.0):
    rng = np.random.default_rng(seed)
    x = X0 + rng.uniform(lo, hi, n)
    y = Y0 + rng.uniform(lo, hi, n)
    return np.column_stack([x, y, _plane_z(x, y)])


# -- distances and statistics -------------------------------------------------------------------------
def test_constant_perpendicular_offset_is_recovered_exactly():
    ref = _reference()
    d = 0.75
    q = _on_plane(5000, 2) + d * NORMAL
    dist = plane_distances(q, ref, k=6)
    assert dist.used.all()
    # measured: worst error 2.8e-11 m.  Round-off of UTM coordinates: the reference points and the points on the
    # plane lie on it to round-off of z (their z is computed from their rounded x, y), but adding d * NORMAL
    # rounds the query's y by up to half an ulp of 5.3e6 m (4.7e-10 m) and x by 5.8e-11 m, which the normal
    # (0.28, 0.19, 0.94) turns into <= 1.0e-10 m; the planes are fitted after the shift to the reference's centre
    # (exact).  3e-10 m allowed
    np.testing.assert_allclose(dist.distance, d, rtol=0, atol=3e-10)
    for comp, n_i in zip((dist.dx, dist.dy, dist.dz), NORMAL):
        np.testing.assert_allclose(comp, d * n_i, rtol=0, atol=3e-10)
    np.testing.assert_allclose(dist.normal, np.broadcast_to(NORMAL, dist.normal.shape), rtol=0, atol=3e-10)
    s = accuracy_statistics(dist)
    assert (s.n_evaluated, s.n_excluded, s.excluded_by_reason) == (5000, 0, {})
    for i in range(3):  # the statistics of those distances: the same 3e-10 m budget as above
        assert s.mean[i] == pytest.approx(d * NORMAL[i], abs=3e-10)
        assert s.rmse[i] == pytest.approx(abs(d * NORMAL[i]), abs=3e-10)
        assert s.std[i] == pytest.approx(0.0, abs=3e-10)
    for v in (s.q25, s.q50, s.q75, s.mean_distance):
        assert v == pytest.approx(d, abs=3e-10)
    # below the plane: negative distance, downward components
    below = plane_distances(_on_plane(100, 3) - d * NORMAL, ref)
    np.testing.assert_allclose(below.distance, -d, rtol=0, atol=3e-10)
    np.testing.assert_allclose(below.dz, -d * NORMAL[2], rtol=0, atol=3e-10)


def test_gaussian_perpendicular_errors_match_sampling_theory():
    sigma, n = 0.5, 20_000
    rng = np.random.default_rng(7)
    e = rng.normal(0.0, sigma, n)
    q = _on_plane(n, 8) + e[:, None] * NORMAL
    dist = plane_distances(q, _reference(), k=6)
    # each recovered: the same round-off as above, <= 1.0e-10 m (measured 9.7e-11 m)
    np.testing.assert_allclose(dist.distance, e, rtol=0, atol=1e-9)
    s = accuracy_statistics(dist)
    se_std = sigma / math.sqrt(2 * n)  # 0.0025 m: standard error of a normal sample's STD
    se_mean = sigma / math.sqrt(n)  # 0.0035 m
    for i in range(3):
        assert s.std[i] == pytest.approx(sigma * abs(NORMAL[i]), abs=4 * se_std * abs(NORMAL[i]))
        assert s.mean[i] == pytest.approx(0.0, abs=4 * se_mean * abs(NORMAL[i]))
        # population STD: rmse^2 = mean^2 + std^2 exactly in real arithmetic; each side is a sum of positive
        # terms over the sample (pairwise: log2(n) eps ~ 4e-15 relative, any order or SIMD width): rel 1e-12
        assert s.rmse[i] ** 2 == pytest.approx(s.mean[i] ** 2 + s.std[i] ** 2, rel=1e-12)
    # |e| is half-normal: mean sigma sqrt(2/pi), quantiles sigma * Phi^-1((1 + p) / 2)
    assert s.mean_distance == pytest.approx(sigma * math.sqrt(2 / math.pi), abs=4 * sigma * 0.6 / math.sqrt(n))
    for q_, p in ((s.q25, 0.25), (s.q50, 0.5), (s.q75, 0.75)):
        from scipy.stats import norm

        truth = sigma * norm.ppf((1 + p) / 2)
        density = 2 * norm.pdf(truth / sigma) / sigma
        se = math.sqrt(p * (1 - p) / n) / density  # standard error of a sample quantile, ~0.003 m
        assert q_ == pytest.approx(truth, abs=4 * se)


def test_fit_planes_matches_an_svd_per_neighbourhood():
    rng = np.random.default_rng(3)
    nb = rng.normal(size=(50, 6, 3)) * np.array([3.0, 2.0, 0.2])
    centroid, normal, w = fit_planes(nb)
    for m in range(50):
        c = nb[m].mean(axis=0)
        _, sv, vt = np.linalg.svd(nb[m] - c)
        n_ref = vt[-1] * np.sign(vt[-1][2])
        # centroids of 6 points of size <= ~10: a sum of 6 and a division, <= 7 u x 10 = 8e-15 each; normals and
        # eigenvalues from an eigen-decomposition against an SVD: their error is u x the condition (spread 3 : 0.2,
        # (3 / 0.2)^2 = 225: ~2.5e-14), LAPACK's order varying with the BLAS; 3e-10 and rtol 1e-9 leave 1e4x
        np.testing.assert_allclose(centroid[m], c, atol=1e-12)
        np.testing.assert_allclose(normal[m], n_ref, atol=3e-10)
        np.testing.assert_allclose(w[m], (sv[::-1] ** 2) / 6, rtol=1e-9, atol=1e-12)


def test_exclusions_far_degenerate_and_not_finite():
    ref = _reference(n=10_000, size=100.0)
    q = np.vstack([_on_plane(10, 4, 10, 90), [[X0 + 500.0, Y0 + 50.0, C]], [[np.nan, Y0, C]]])
    dist = plane_distances(q, ref, k=6, max_distance=5.0)
    assert dist.reason.tolist() == [0] * 10 + [1, 3]
    assert np.isnan(dist.distance[10:]).all() and np.isnan(dist.dz[10:]).all()
    s = accuracy_statistics(dist)
    assert (s.n_evaluated, s.n_excluded, s.excluded_by_reason) == (10, 2, {1: 1, 3: 1})
    # a reference that is one straight line spans no plane
    t = np.linspace(0.0, 100.0, 1000)
    line = np.column_stack([X0 + t, Y0 + 2 * t, C + 0.5 * t])
    dline = plane_distances(line[::50] + [1.0, 0.0, 0.0], line, k=6)
    assert (dline.reason == 2).all()
    # coincident points: no plane either
    same = np.repeat([[X0, Y0, C]], 10, axis=0)
    assert (plane_distances([[X0, Y0, C + 1]], same).reason == 2).all()
    with pytest.raises(InsufficientDataError):
        accuracy_statistics(dline)
    with pytest.raises(InsufficientDataError):
        plane_distances(q, ref[:5], k=6)
    with pytest.raises(InputError):
        plane_distances(q, ref, k=2)


def test_progress_and_cancel():
    seen = []
    plane_distances(_on_plane(1000, 5), _reference(5000), chunk=300, progress=CallbackProgress(seen.append))
    assert seen[-1] == 1.0 and len(seen) >= 5 and seen == sorted(seen)
    with pytest.raises(Cancelled):
        plane_distances(_on_plane(1000, 5), _reference(5000), progress=CallbackProgress(is_cancelled=lambda: True))


# -- assess: CRS handling, overlap, DEM ------------------------------------------------------------------
def _clouds(d=0.4, n=3000):
    ref = _reference(n=20_000)
    q = _on_plane(n, 9) + d * NORMAL
    return Cloud(q[:, 0], q[:, 1], q[:, 2], "EPSG:32632"), Cloud(ref[:, 0], ref[:, 1], ref[:, 2], "EPSG:32632")


@pytest.mark.parametrize("other", ["EPSG:3857", "EPSG:4326", "EPSG:25832"])
def test_a_cloud_in_another_crs_is_reprojected_and_gives_the_same_figures(other):
    cloud, ref = _clouds()
    direct = assess(cloud, ref)
    tr = pyproj.Transformer.from_crs("EPSG:32632", other, always_xy=True)
    x, y = tr.transform(cloud.x, cloud.y)
    moved = assess(Cloud(x, y, cloud.z, other), ref)
    assert any("reprojected" in n for n in moved.notes)
    # measured: per-point distances differ by <= 7.3e-10 m (the round trip through the other CRS, i.e. PROJ's
    # projection formulas and the libm under them, at ulps of 5e-10 m), the figures by <= 1.2e-10 m and the
    # median from 0.4 m by 2.1e-10 m; ETRS89 and WGS84 are one datum to PROJ (no shift).  1e-6 m is physically
    # negligible and holds for any PROJ and libm that compute the projections correctly to a few ulps.
    np.testing.assert_allclose(moved.distances.distance, direct.distances.distance, rtol=0, atol=1e-6)
    for a, b in ((direct.before.mean, moved.before.mean), (direct.before.rmse, moved.before.rmse)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-6)
    assert moved.before.q50 == pytest.approx(0.4, abs=1e-6)


def test_geographic_reference_and_target_are_refused():
    cloud, ref = _clouds()
    lon, lat = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True).transform(ref.x, ref.y)
    with pytest.raises(InputError, match="projected CRS in metres"):
        assess(cloud, Cloud(lon, lat, ref.z, "EPSG:4326"))
    with pytest.raises(InputError, match="projected CRS in metres"):
        reproject(cloud, "EPSG:4326")


def test_clouds_that_do_not_overlap_are_refused():
    cloud, ref = _clouds()
    far = Cloud(cloud.x + 10_000, cloud.y, cloud.z, cloud.crs)
    with pytest.raises(NoOverlapError, match="do not overlap"):
        assess(far, ref)
    # extents overlap (the reference has two corner patches) but no point has neighbours within 2 m
    patches = np.vstack([_reference(2000, 20.0, 1), _reference(2000, 20.0, 2) + [180.0, 180.0, 0.0]])
    middle = _on_plane(200, 3, 80, 120)
    with pytest.raises(NoOverlapError, match="do not overlap"):
        assess(Cloud(*middle.T, "EPSG:32632"), Cloud(*patches.T, "EPSG:32632"), max_distance=2.0)


def _plane_dem(crs="EPSG:32632"):
    """A DEM of the test plane, 2 m cells over [X0, X0 + 200] x [Y0, Y0 + 200] (bilinear is exact on it)."""
    res = 2.0
    cols = rows = 100
    xc = X0 + (np.arange(cols) + 0.5) * res
    yc = Y0 + 200.0 - (np.arange(rows) + 0.5) * res
    gx, gy = np.meshgrid(xc, yc)
    return Dem.from_array(_plane_z(gx, gy), (X0, res, 0.0, Y0 + 200.0, 0.0, -res), crs, "ellipsoid")


def test_dem_filter_removes_exactly_the_outliers():
    rng = np.random.default_rng(11)
    pts = _on_plane(1000, 12)
    z = pts[:, 2] + rng.uniform(-1.0, 1.0, 1000)
    bad = rng.choice(1000, 40, replace=False)
    z[bad] += rng.choice([-1.0, 1.0], 40) * rng.uniform(5.2, 30.0, 40)
    z[bad[:2]] = pts[bad[:2], 2] + [5.01, -5.01]  # just beyond the threshold
    near = np.setdiff1d(np.arange(1000), bad)[:2]
    z[near] = pts[near, 2] + [4.99, -4.99]  # just within
    x = np.append(pts[:, 0], X0 - 50.0)  # one point outside the DEM (its height is unknown)
    y = np.append(pts[:, 1], Y0 + 50.0)
    z = np.append(z, 1000.0)
    cloud = Cloud(x, y, z, "EPSG:32632")
    keep, info = dem_outlier_filter(cloud, _plane_dem(), 5.0)
    expected = np.ones(1001, bool)
    expected[bad] = False
    np.testing.assert_array_equal(keep, expected)
    assert (info["n_in"], info["n_removed"], info["n_outside_dem"]) == (1000, 40, 1)
    # the same through assess: 'after' covers exactly the kept points, which are then marked
    ref = Cloud(*_reference(20_000).T, "EPSG:32632")
    # (the point outside the DEM also lies 50 m outside the reference's area: left out with reason 5)
    result = assess(cloud, ref, dem=_plane_dem(), dem_threshold=5.0)
    np.testing.assert_array_equal(result.keep, expected)
    assert result.after.n_evaluated == 960 and result.after.excluded_by_reason == {4: 40, 5: 1}
    assert result.before.n_evaluated == 1000 and result.before.excluded_by_reason == {5: 1}
    assert (result.distances.reason == 4).sum() == 40
    kept_all = assess(cloud, ref, dem=_plane_dem(), dem_threshold=5.0, footprint_radius=None)
    assert kept_all.before.n_evaluated == 1001 and kept_all.after.excluded_by_reason == {4: 40}
    # a DEM in another CRS (ETRS89 / UTM 32N: the same coordinates to PROJ) and the cloud in lon/lat judge alike
    lon, lat = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True).transform(x, y)
    keep_ll, _ = dem_outlier_filter(Cloud(lon, lat, z, "EPSG:4326"), _plane_dem("EPSG:25832"), 5.0)
    np.testing.assert_array_equal(keep_ll, expected)


def test_dem_filter_converts_geoid_heights_of_the_cloud():
    pts = _on_plane(200, 13)
    lon, lat = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True).transform(pts[:, 0], pts[:, 1])
    to_geoid = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4326+5773", always_xy=True)
    _, _, h_geoid = to_geoid.transform(lon, lat, pts[:, 2])
    assert np.all(np.abs(pts[:, 2] - h_geoid) > 40)  # N ~ 47 m near Munich
    cloud = Cloud(pts[:, 0], pts[:, 1], h_geoid, "EPSG:32632")
    keep, info = dem_outlier_filter(cloud, _plane_dem(), 5.0, cloud_vertical="egm96")
    assert keep.all() and info["n_removed"] == 0
    assert not dem_outlier_mask(cloud, _plane_dem(), 5.0).any()  # taken as ellipsoidal: all 47 m off


def _egm96(x, y, h):
    """EGM96 heights of ellipsoidal heights h at UTM 32N x, y (PROJ's egm96_15 grid, applied here directly)."""
    lon, lat = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True).transform(x, y)
    _, _, geoid = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4326+5773", always_xy=True).transform(lon, lat, h)
    return np.asarray(geoid)


@pytest.mark.parametrize("geoid_side", ["reference", "cloud"])
def test_clouds_in_different_vertical_datums_are_compared_in_one(geoid_side):
    """The issue's case: the same plane in EGM96 heights (compound CRS EPSG:32632+5773) and in ellipsoidal heights
    (2-D CRS: taken as ellipsoidal).  Without the conversion MEAN_Z is the geoid undulation (~ +-47 m here)."""
    ref = _reference(n=20_000)
    q = _on_plane(3000, 9)
    if geoid_side == "reference":
        reference = Cloud(ref[:, 0], ref[:, 1], _egm96(ref[:, 0], ref[:, 1], ref[:, 2]), "EPSG:32632+5773")
        cloud = Cloud(q[:, 0], q[:, 1], q[:, 2], "EPSG:32632")
    else:
        reference = Cloud(ref[:, 0], ref[:, 1], ref[:, 2], "EPSG:32632")
        cloud = Cloud(q[:, 0], q[:, 1], _egm96(q[:, 0], q[:, 1], q[:, 2]), "EPSG:32632+5773")
    assert reference.vertical_datum == ("egm96" if geoid_side == "reference" else "ellipsoid")
    assert abs(float(np.mean(reference.z)) - float(np.mean(ref[:, 2]))) > 40 or geoid_side == "cloud"
    result = assess(cloud, reference)
    # the bound is 1 cm.  Measured |MEAN_Z| 5e-12 m, RMSE_Z 6e-11 m (without the conversion 40.3 m: the
    # 45.5 m undulation along the plane's normal): the cloud lies on the plane and N is interpolated alike at each
    # point, the grid's bilinear curvature over a 1.5 m neighbourhood is ~1e-9 m; 1e-6 m holds on any CPU
    assert abs(result.before.mean[2]) <= 0.01 and abs(result.before.mean[2]) <= 1e-6
    assert result.before.rmse[2] <= 1e-6
    assert result.cloud.vertical_datum == reference.vertical_datum
    assert any("Heights compared in" in n and "converted through PROJ's geoid grid" in n for n in result.notes)
    # stated instead of declared: the cloud's heights taken as what the caller says (here wrongly: 47 m off)
    wrong = "egm96" if geoid_side == "reference" else "ellipsoid"
    off = assess(Cloud(cloud.x, cloud.y, cloud.z, cloud.crs, vertical_datum=wrong), reference)
    assert abs(off.before.mean[2]) > 40


def test_the_vertical_datum_is_read_from_the_crs_or_stated(tmp_path):
    c = _sample_cloud()
    crs3d = pyproj.CRS("EPSG:32632").to_3d()
    for crs, datum in (("EPSG:32632", "ellipsoid"), (crs3d, "ellipsoid"), ("EPSG:32632+5773", "egm96"),
                       ("EPSG:32632+3855", "egm2008")):
        path = write_cloud(tmp_path / f"c{datum}{len(tmp_path.name)}.las",
                           Cloud(c.x, c.y, c.z, crs, vertical_datum=datum))
        back, notes = read_cloud_with_notes(path)
        assert back.vertical_datum == datum and pyproj.CRS(crs).equals(back.crs)
        declared = "declares no vertical datum" if crs == "EPSG:32632" else "declares"
        assert any(declared in n for n in notes), notes
        path.unlink()
    path = write_cloud(tmp_path / "g.las", Cloud(c.x, c.y, c.z, "EPSG:32632+5773"))
    over, notes = read_cloud_with_notes(path, vertical_datum="ellipsoid")
    assert over.vertical_datum == "ellipsoid" and len(over.crs.axis_info) == 3 and not over.crs.is_compound
    assert any("declares EGM96 geoid heights; the vertical datum given" in n for n in notes)
    np.testing.assert_array_equal(over.z, read_cloud(path).z)  # stated, not converted
    navd = write_cloud(tmp_path / "navd.las", Cloud(c.x, c.y, c.z, "EPSG:26915+5703", vertical_datum="ellipsoid"))
    with pytest.raises(InputError, match="North American Vertical Datum 1988.*does not convert"):
        read_cloud(navd)
    assert read_cloud(navd, vertical_datum="egm96").vertical_datum == "egm96"  # stated: taken so
    with pytest.raises(InputError, match="Unknown vertical datum 'navd88'"):
        read_cloud(path, vertical_datum="navd88")


def test_heights_between_datums_follow_the_geoid():
    from sar_optical_stereo.core.vertical import convert_heights

    lon, lat = np.array([9.0, 11.5, -70.0]), np.array([48.0, 48.1, -20.0])
    h = np.array([500.0, 520.0, 3000.0])
    _, _, truth = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4326+5773", always_xy=True).transform(lon, lat, h)
    got = convert_heights(lon, lat, h, "ellipsoid", "egm96")
    # the same grid through another PROJ pipeline object: round-off only (measured 0); 1e-9 m
    np.testing.assert_allclose(got, truth, rtol=0, atol=1e-9)
    back = convert_heights(lon, lat, got, "egm96", "ellipsoid")
    np.testing.assert_allclose(back, h, rtol=0, atol=1e-9)  # h = H + N exactly reversed (measured 0)
    assert np.all(np.abs(got - h) > 20)  # N is tens of metres at these points


# -- readers and writers ------------------------------------------------------------------------------------
def _sample_cloud(n=500, seed=21):
    rng = np.random.default_rng(seed)
    x = X0 + rng.uniform(0, 100, n)
    y = Y0 + rng.uniform(0, 100, n)
    z = 500 + rng.uniform(0, 30, n)
    return Cloud(x, y, z, "EPSG:32632", {"intensity": rng.integers(0, 60000, n).astype(np.uint16)})


@pytest.mark.parametrize("ext", [".las", ".laz"])
def test_las_round_trip(tmp_path, ext, find_leftovers):
    c = _sample_cloud()
    path = write_cloud(tmp_path / f"c{ext}", c)
    back = read_cloud(path)
    for a, b in ((back.x, c.x), (back.y, c.y), (back.z, c.z)):
        # the 1 mm LAS scale rounds to 0.5 mm (measured 0.4997 mm), and reading adds the offset back: half an ulp
        # of 5.3e6 m, 4.7e-10 m
        np.testing.assert_allclose(a, b, rtol=0, atol=0.0005 + 1e-9)
    np.testing.assert_array_equal(back.attributes["intensity"], c.attributes["intensity"])
    assert back.crs.to_epsg() == 32632
    assert not find_leftovers(tmp_path)
    # a CRS given overrides the file's, and says so
    over, notes = read_cloud_with_notes(path, crs="EPSG:25832")
    assert over.crs.to_epsg() == 25832 and "overrides" in notes[0]


def test_write_cloud_las_returns_rgb_and_extra_dimensions(tmp_path):
    """write_cloud's LAS goes through the one LAS writer (core.io.las): return 1 of 1 on every point unless the
    cloud carries its returns (a LiDAR cloud read from a LAS keeps them), red/green/blue as point format 7, other
    attributes as float64 extra bytes (exact)."""
    import laspy

    c = _sample_cloud()
    las = laspy.read(str(write_cloud(tmp_path / "plain.las", c)))
    assert las.header.point_format.id == 6
    assert np.all(np.asarray(las.return_number) == 1) and np.all(np.asarray(las.number_of_returns) == 1)
    n = len(c)
    returns = np.where(np.arange(n) % 2 == 0, 1, 2).astype(np.uint8)
    rgb = {k: (np.arange(n) * (i + 7) % 65536).astype(np.uint16) for i, k in enumerate(("red", "green", "blue"))}
    fine = np.linspace(0.0, 1.0, n) * (1 + 1e-12)  # not representable in float32
    lidar = Cloud(c.x, c.y, c.z, c.crs, {"return_number": returns, "number_of_returns": np.full(n, 2, np.uint8),
                                         "fine": fine, **rgb})
    path = write_cloud(tmp_path / "lidar.laz", lidar)
    with laspy.open(str(path)) as reader:
        assert reader.header.are_points_compressed
    las = laspy.read(str(path))
    assert las.header.point_format.id == 7
    np.testing.assert_array_equal(np.asarray(las.return_number), returns)
    np.testing.assert_array_equal(np.asarray(las.number_of_returns), 2)
    for k, v in rgb.items():
        np.testing.assert_array_equal(np.asarray(las[k]), v)
    np.testing.assert_array_equal(np.asarray(las["fine"]), fine)


def test_ply_round_trips(tmp_path):
    c = _sample_cloud()
    path = write_cloud(tmp_path / "c.ply", c)
    back = read_cloud(path)  # binary little endian, with 'comment crs'
    np.testing.assert_array_equal(back.xyz, c.xyz)
    np.testing.assert_array_equal(back.attributes["intensity"], c.attributes["intensity"])
    assert back.crs.to_epsg() == 32632
    # binary big endian, float x y z, another element before the vertices
    big = tmp_path / "big.ply"
    rec = np.zeros(len(c), [("x", ">f8"), ("y", ">f8"), ("z", ">f4"), ("red", "u1")])
    rec["x"], rec["y"], rec["z"] = c.x, c.y, c.z
    head = ("ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty float px\nproperty uchar id\n"
            f"element vertex {len(c)}\nproperty double x\nproperty double y\nproperty float z\nproperty uchar red\n"
            "element face 0\nproperty list uchar int vertex_indices\nend_header\n")
    with open(big, "wb") as fh:
        fh.write(head.encode())
        fh.write(np.array([(1.5, 7)], [("px", ">f4"), ("id", "u1")]).tobytes())
        fh.write(rec.tobytes())
    back = read_cloud(big, crs="EPSG:32632")
    np.testing.assert_array_equal(back.x, c.x)
    np.testing.assert_array_equal(back.z, c.z.astype(np.float32).astype(np.float64))
    # ASCII
    asc = tmp_path / "a.ply"
    lines = [f"{x!r} {y!r} {z!r} 3" for x, y, z in c.xyz.tolist()]
    asc.write_text(f"ply\nformat ascii 1.0\ncomment made by hand\nelement vertex {len(c)}\nproperty double x\n"
                   "property double y\nproperty double z\nproperty int flag\nend_header\n" + "\n".join(lines) + "\n")
    back = read_cloud(asc, crs="EPSG:32632")
    np.testing.assert_array_equal(back.xyz, c.xyz)
    assert (back.attributes["flag"] == 3).all()
    with pytest.raises(InputError, match="CRS"):
        read_cloud(asc)


def test_text_round_trips(tmp_path):
    c = _sample_cloud()
    path = write_cloud(tmp_path / "c.csv", c)
    assert path.read_text().splitlines()[0].startswith("x,y,z")
    back = read_cloud(path, crs="EPSG:32632")
    np.testing.assert_array_equal(back.xyz, c.xyz)
    with pytest.raises(InputError, match="CRS"):
        read_cloud(path)
    # no header, semicolons; white space with a comment line; a header of other names and order
    (tmp_path / "semi.csv").write_text("\n".join(f"{x!r};{y!r};{z!r}" for x, y, z in c.xyz.tolist()))
    (tmp_path / "ws.xyz").write_text("# x y z\n" + "\n".join(f"{x!r}  {y!r}\t{z!r} 1" for x, y, z in c.xyz.tolist()))
    (tmp_path / "enh.txt").write_text("h,E,N\n" + "\n".join(f"{z!r},{x!r},{y!r}" for x, y, z in c.xyz.tolist()))
    for name in ("semi.csv", "ws.xyz", "enh.txt"):
        np.testing.assert_array_equal(read_cloud(tmp_path / name, crs=32632).xyz, c.xyz)


def test_gpkg_round_trip(tmp_path):
    c = _sample_cloud(200)
    c.attributes["distance"] = np.where(np.arange(200) % 7 == 0, np.nan, np.linspace(-1, 1, 200))
    path = write_cloud(tmp_path / "c.gpkg", c)  # the plugin's one GeoPackage writer (core.io.gpkg)
    back = read_cloud(path)
    np.testing.assert_array_equal(back.xyz, c.xyz)
    np.testing.assert_array_equal(back.attributes["intensity"], c.attributes["intensity"])
    np.testing.assert_array_equal(back.attributes["distance"], c.attributes["distance"])  # NaN -> NULL -> NaN
    assert back.crs.to_epsg() == 32632
    from osgeo import ogr

    ds = ogr.Open(str(path))
    sql = ds.ExecuteSQL("SELECT HasSpatialIndex('points', 'geom')")
    assert sql.GetNextFeature().GetField(0) == 1
    ds.ReleaseResultSet(sql)
    ds = None


def test_unreadable_inputs(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        read_cloud(tmp_path / "none.las")
    (tmp_path / "two.csv").write_text("1,2\n3,4\n")
    with pytest.raises(InputError, match="three"):
        read_cloud(tmp_path / "two.csv", crs=32632)
    (tmp_path / "bad.ply").write_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n")
    with pytest.raises(InputError, match="x, y, z"):
        read_cloud(tmp_path / "bad.ply", crs=32632)


# -- the simulator's LiDAR against its truth DSM ----------------------------------------------------------
@pytest.mark.slow
def test_simulated_lidar_agrees_with_the_truth_dsm(small_scene_folder):
    """reference.las samples the truth DSM (nearest 0.5 m cell) with N(0, 5 cm) noise at ~6 points per m^2;
    the DSM's cell centres as the evaluated cloud must sit on it within a few centimetres where the surface
    is smooth; building edges (steps of metres between cells) make the tail."""
    from osgeo import gdal

    ref = read_cloud(small_scene_folder / "reference.las")
    assert ref.crs.to_epsg() == 32632
    ds = gdal.Open(str(small_scene_folder / "truth_dsm.tif"))
    gt = ds.GetGeoTransform()
    z = ds.GetRasterBand(1).ReadAsArray().astype(np.float64)
    jj, ii = np.meshgrid(np.arange(z.shape[1]) + 0.5, np.arange(z.shape[0]) + 0.5)
    x, y = gt[0] + jj * gt[1], gt[3] + ii * gt[5]
    inside = ((x > ref.x.min() + 2) & (x < ref.x.max() - 2) & (y > ref.y.min() + 2) & (y < ref.y.max() - 2))
    cloud = Cloud(x[inside], y[inside], z[inside], "EPSG:32632")
    result = assess(cloud, ref, k=6, max_distance=2.0)
    s = result.before
    print(f"simulated LiDAR vs truth DSM: {s.n_evaluated} points, q25/q50/q75 {s.q25:.4f}/{s.q50:.4f}/"
          f"{s.q75:.4f} m, mean |d| {s.mean_distance:.4f} m, mean XYZ {s.mean}, STD XYZ {s.std}")
    # isolated one-cell spikes (tree tops) with no 6 LiDAR points within 2 m in 3-D: measured 32 of 53,824
    assert s.excluded_by_reason.keys() <= {1} and s.n_excluded < 0.002 * (s.n_evaluated + s.n_excluded)
    # a plane through 6 points with 5 cm noise predicts a point with ~sqrt(1/6 + leverage) * 5 cm ~ 3 cm
    # (measured STD Z 3.3 cm): the median |d| ~ 0.67 * 3 cm ~ 2 cm (measured 1.85 cm), unbiased (measured
    # mean Z 0.6 mm; noise and DSM agree in the mean)
    assert 0.012 < s.q50 < 0.03
    assert 0.02 < s.std[2] < 0.05
    assert abs(s.mean[2]) < 0.002  # m; measured 6.5e-4


def test_points_outside_the_reference_area_are_left_out():
    """A cloud larger than the reference (the sample scene's case: LiDAR over 300 x 300 m of a 2 km scene):
    points with no reference point within 5 spacings in plan view get reason 5, the rest are measured."""
    from sar_optical_stereo.core.accuracy.assess import reference_spacing

    rng = np.random.default_rng(3)
    rx, ry = rng.uniform(0, 100, 40_000), rng.uniform(0, 100, 40_000)  # 4 points / m^2: spacing ~0.25 m
    ref = Cloud(rx, ry, 0.1 * rx, "EPSG:32632")
    spacing = reference_spacing(ref)
    assert 0.2 < spacing < 0.35  # m: median nearest-neighbour distance of a Poisson field, 0.5 / sqrt(4) = 0.25
    cx, cy = rng.uniform(-100, 200, 9000), rng.uniform(-100, 200, 9000)
    cloud = Cloud(cx, cy, 0.1 * cx + 0.3, "EPSG:32632")
    result = assess(cloud, ref)
    radius = 5 * spacing
    # the occupancy-grid test may keep points up to 1.5 sqrt(2) = 2.13 radii from the nearest reference point
    inside = (cx > -2.2 * radius) & (cx < 100 + 2.2 * radius) & (cy > -2.2 * radius) & (cy < 100 + 2.2 * radius)
    core = (cx > radius) & (cx < 100 - radius) & (cy > radius) & (cy < 100 - radius)
    out = result.distances.reason == 5
    assert not (out & core).any() and out[~inside].all()  # only a band along the edge is uncertain
    from scipy.spatial import cKDTree

    nearest, _ = cKDTree(np.column_stack([rx, ry])).query(np.column_stack([cx, cy]))
    assert np.all(nearest[out] > radius)  # never left out with a reference point within the radius
    assert np.all(~out[nearest < radius])
    assert np.all(out[nearest > 2.13 * radius])  # and always beyond 2.13 radii (the grid's bound)
    used = result.distances.reason == 0
    # the offset 0.3 m along z on the plane z = 0.1 x: perpendicular distance 0.3 / sqrt(1.01)
    assert np.allclose(result.distances.distance[used], 0.3 / np.sqrt(1.01), atol=1e-9)
    assert any("outside the reference's area" in note for note in result.notes)


def _set_las_point_count(path, count):
    """Write another point count into a LAS 1.4 header (64-bit count at offset 247 and the count of first
    returns at 255; the legacy fields stay 0, as for point format 6)."""
    import struct

    with open(path, "r+b") as fh:
        fh.seek(247)
        fh.write(struct.pack("<Q", count))
        fh.seek(255)
        fh.write(struct.pack("<Q", count))


@pytest.mark.parametrize("ext", [".las", ".laz"])
@pytest.mark.parametrize("claim", [2_000_000_000, "one more"])
def test_a_las_header_that_claims_more_points_than_the_file_holds(tmp_path, ext, claim):
    """Before: laspy allocated what the header said (2e9 points: a MemoryError, "This is a bug").  Now the
    claim is checked against the file (uncompressed: its size; LAZ: the points decompressed chunk by chunk,
    memory bounded by what is really there) and refused with the numbers."""
    c = _sample_cloud()
    path = write_cloud(tmp_path / f"c{ext}", c)
    count = len(c) + 1 if claim == "one more" else claim
    _set_las_point_count(path, count)
    with pytest.raises(InputError, match=f"announces {count} points"):
        read_cloud(path)


def test_a_ply_header_that_claims_more_vertices_than_the_file_holds(tmp_path):
    """The issue's file: an ASCII PLY whose header claims 2,000,000,000 vertices and holds one (before:
    "Unexpected error (MemoryError: Unable to allocate 44.7 GiB ...)").  A binary one was already checked."""
    path = tmp_path / "liar.ply"
    path.write_text("ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\n"
                    "property double z\nend_header\n690000.0 5335000.0 500.0\n")
    with pytest.raises(InputError, match="announces 2000000000 lines of data"):
        read_cloud(path, crs="EPSG:32632")
    path.write_text("ply\nformat ascii 1.0\nelement vertex -5\nproperty double x\nend_header\n")
    with pytest.raises(InputError, match="count '-5'"):
        read_cloud(path, crs="EPSG:32632")
