"""Conjugate suggestion of the tie-point tool: kernels against numpy, analytic scenes, errors, the simulator.

The analytic scenes use two toy sensors (affine ground -> pixel maps with a height parallax, so
the epipolar curves are straight and exact) and a target image that is an exact warp of the
reference texture at one height, under a monotonic radiometric change: the suggestion must
land on the known position.  The simulator's small scene measures what the method achieves on
SAR-optical imagery (figures of benchmarks/bench_conjugate.py for the small preset).
"""

import math

import numpy as np
import pytest
from scipy import ndimage

from sar_optical_stereo.core.errors import Cancelled, InputError, InsufficientDataError, NoOverlapError, ValidityError
from sar_optical_stereo.core.matching import _conjugate_kernels as _kernels
from sar_optical_stereo.core.matching.conjugate import METHODS, _RankQuantiser, cfog_descriptor, suggest_conjugate
from sar_optical_stereo.core.progress import CallbackProgress

RNG = np.random.default_rng(11)


# -- kernels against numpy references -------------------------------------------------------------
def _mi_reference(a, b, bins):
    """Mutual information (nats) of the tent-weighted joint histogram, with np.add.at (pairs with a negative value
    left out)."""
    ok = (a >= 0) & (b >= 0)
    a, b = a[ok], b[ok]
    ia, ib = np.minimum(a.astype(int), bins - 2), np.minimum(b.astype(int), bins - 2)
    fa, fb = a - ia, b - ib
    joint = np.zeros((bins, bins))
    for da, wa in ((0, 1 - fa), (1, fa)):
        for db, wb in ((0, 1 - fb), (1, fb)):
            np.add.at(joint, (ia + da, ib + db), wa * wb)
    p = joint / a.size
    pa, pb = p.sum(1), p.sum(0)
    nz = p > 0
    return float(np.sum(p[nz] * np.log(p[nz] / np.outer(pa, pb)[nz])))


def test_mi_kernel_matches_a_numpy_reference():
    bins = 6
    ref = RNG.uniform(0, bins - 1, (5, 4))
    tgt = RNG.uniform(0, bins - 1, (9, 8))
    ref[1, 2] = -1.0  # invalid pairs are left out
    tgt[4, 3] = -1.0
    ref[0, 0], tgt[2, 2] = bins - 1, 0.0  # the histogram's edges
    top = np.array([0, 2, 4, 1], np.int64)
    left = np.array([0, 1, 4, 3], np.int64)
    out = np.empty(4)
    _kernels.mi_scores(ref, tgt, top, left, bins, 10, out)
    expect = [_mi_reference(ref, tgt[t:t + 5, c:c + 4], bins) for t, c in zip(top, left)]
    # round-off of both routes: each cell's probability carries <= 20 roundings (its tent weights), each term
    # p log(p / (pa pb)) then ~20 eps (|log| + 1) p with sum(p) = 1 and |log| <= log 36, plus 36 eps |MI| for the
    # sum: <= 20 x 2.2e-16 x 4.6 + 36 x 2.2e-16 x 2 ~ 3.6e-14; 1e-12 leaves 25x.  Measured 1.1e-15 (both passes)
    np.testing.assert_allclose(out, expect, rtol=0, atol=1e-12)
    # the serial one: mi_scores runs mi_one itself on the same inputs (the same code), so bit for bit
    assert [_kernels.mi_one(ref, tgt, t, c, bins, 10) for t, c in zip(top, left)] == list(out)
    # identical windows: MI = the entropy of the histogram; too few valid pairs: NaN
    same = np.empty(1)
    _kernels.mi_scores(ref, np.pad(ref, ((0, 4), (0, 4))), np.zeros(1, np.int64), np.zeros(1, np.int64), bins, 10,
                       same)
    assert same[0] == pytest.approx(_mi_reference(ref, ref, bins), abs=1e-12)  # as above; measured 8.9e-16
    _kernels.mi_scores(ref, tgt, top[:1], left[:1], bins, 21, same)
    assert np.isnan(same[0])


def test_ncc_kernel_matches_numpy_corrcoef():
    ref = RNG.normal(size=(3, 5, 4))
    tgt = RNG.normal(size=(3, 9, 8))
    ref[:, 1, 1] = np.nan
    tgt[:, 5, 5] = np.nan
    top = np.array([0, 3, 4], np.int64)
    left = np.array([0, 2, 4], np.int64)
    out = np.empty(3)
    _kernels.ncc_scores(ref, tgt, top, left, 5, out)
    expect = []
    for t, c in zip(top, left):
        win = tgt[:, t:t + 5, c:c + 4]
        ok = ~(np.isnan(ref[0]) | np.isnan(win[0]))
        expect.append(np.corrcoef(ref[:, ok].ravel(), win[:, ok].ravel())[0, 1])
    # a correlation of n <= 60 values: its round-off is at most ~n eps (Cauchy-Schwarz bounds every partial
    # sum by the norms), 60 x 2.2e-16 = 1.3e-14; 1e-12 leaves 75x.  Measured 4.9e-17 (both passes)
    np.testing.assert_allclose(out, expect, rtol=0, atol=1e-12)
    assert [_kernels.ncc_one(ref, tgt, t, c, 5) for t, c in zip(top, left)] == list(out)  # the serial one: same code
    flat = np.empty(1)
    _kernels.ncc_scores(ref, np.ones((3, 5, 4)), np.zeros(1, np.int64), np.zeros(1, np.int64), 5, flat)
    assert np.isnan(flat[0])  # a constant window has no correlation


def test_rank_quantiser_and_descriptor():
    v = np.array([3.0, 1.0, 1.0, np.nan, 7.0, 5.0])
    q = _RankQuantiser(v, 5)
    # ranks 2, 0.5, 0.5, -, 4, 3 of 5 valid values -> bins * rank / 4; NaN -> -1
    np.testing.assert_allclose(q.fitted, [2.0, 0.5, 0.5, -1.0, 4.0, 3.0])
    np.testing.assert_allclose(q(np.array([1.0, 4.0, 7.0, np.nan])), [0.5, 2.5, 4.0, -1.0])
    # the descriptor is unit-norm per pixel without a floor, invariant to contrast reversal, NaN stays NaN
    img = ndimage.gaussian_filter(RNG.normal(size=(30, 30)), 2.0)
    d = cfog_descriptor(img, floor=0.0)
    # round-off of a norm of 9 channels and 9 divisions: ~12 eps = 2.7e-15; 1e-12 leaves 370x; measured 3.3e-16
    # (both passes).  With eps=0.0 the norm would be n / (n + 1e-12): 1 - 6.1e-11 at this texture's weakest
    # gradient, a floor rather than round-off
    np.testing.assert_allclose(np.sqrt(np.sum(d ** 2, axis=0)), 1.0, rtol=0, atol=1e-12)
    # -img: every step (Gaussian, gradient, projection, absolute value) commutes with the sign in IEEE arithmetic,
    # so the two are equal (measured 0); 1e-12 is far below anything that matters for a unit-norm descriptor
    np.testing.assert_allclose(cfog_descriptor(-img), cfog_descriptor(img), rtol=0, atol=1e-12)
    img[10, 10] = np.nan
    assert np.isnan(cfog_descriptor(img)[:, 9:12, 9:12]).all() and np.isfinite(cfog_descriptor(img)[:, 20, 20]).all()


# -- analytic scenes ------------------------------------------------------------------------------
_D = 1e-5  # degrees per ground unit
_LON0, _LAT0 = 11.0, 48.0


class ToySensor:
    """Ground -> pixel: (col, row) = M g + t + parallax * h, g = ((lon - lon0) / D, (lat - lat0) / D)."""

    def __init__(self, m, t, parallax, size, heights=(-50.0, 200.0)):
        self.m, self.t, self.par = (np.asarray(v, float) for v in (m, t, parallax))
        self.minv = np.linalg.inv(self.m)
        self._size, self._heights = tuple(size), tuple(heights)

    @property
    def image_size(self):
        return self._size

    @property
    def height_range(self):
        return self._heights

    def project(self, lon, lat, h):
        lon, lat, h = np.broadcast_arrays(*(np.asarray(v, float) for v in (lon, lat, h)))
        gx, gy = (lon - _LON0) / _D, (lat - _LAT0) / _D
        return (self.m[0, 0] * gx + self.m[0, 1] * gy + self.t[0] + self.par[0] * h,
                self.m[1, 0] * gx + self.m[1, 1] * gy + self.t[1] + self.par[1] * h)

    def localise(self, col, row, h, on_failure="raise"):
        col, row, h = np.broadcast_arrays(*(np.asarray(v, float) for v in (col, row, h)))
        dc, dr = col - self.t[0] - self.par[0] * h, row - self.t[1] - self.par[1] * h
        return (_LON0 + _D * (self.minv[0, 0] * dc + self.minv[0, 1] * dr),
                _LAT0 + _D * (self.minv[1, 0] * dc + self.minv[1, 1] * dr))

    def ground_valid(self, lon, lat, h):
        return np.ones(np.broadcast(lon, lat, h).shape, bool)

    def shifted(self, dcol, drow):
        return ToySensor(self.m, self.t + [dcol, drow], self.par, self._size, self._heights)


#: a SAR-like reference (height moves a pixel along its columns) and a rotated, mirrored, finer target
REF = ToySensor([[1.0, 0.05], [0.0, 1.0]], [100.0, 100.0], [-0.9, 0.0], (200, 200))
TGT = ToySensor([[-1.2, 0.5], [0.4, 1.1]], [150.0, 150.0], [0.2, 0.35], (300, 300))
H0 = 40.0  # the height of the flat analytic scene (m)


def _texture(shape=(200, 200), sigma=2.5, seed=3):
    field = ndimage.gaussian_filter(np.random.default_rng(seed).normal(size=shape), sigma)
    return np.exp(field / field.std()).astype(np.float32)  # positive, skewed: amplitude-like


def _warp(ref_img, ref=REF, tgt=TGT, h0=H0):
    """The target image of a flat scene at h0: every target pixel takes the reference's value at its ground point,
    under a decreasing radiometric map (contrast reversal)."""
    w, h = tgt.image_size
    cc, rr = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    sc, sr = ref.project(*tgt.localise(cc, rr, h0), h0)
    vals = ndimage.map_coordinates(ref_img.astype(float), [sr - 0.5, sc - 0.5], order=3, mode="nearest")
    return (2000.0 - 400.0 * np.log(np.maximum(vals, 1e-3))).astype(np.float32)


@pytest.fixture(scope="module")
def flat_scene():
    ref_img = _texture()
    return ref_img, _warp(ref_img)


def _truth(col, row, ref=REF, tgt=TGT, h0=H0):
    c, r = tgt.project(*ref.localise(col, row, h0), h0)
    return float(c), float(r)


@pytest.mark.parametrize("method", METHODS)
def test_exact_warp_lands_on_the_known_position(flat_scene, method):
    ref_img, tgt_img = flat_scene
    for col, row in ((100.3, 95.7), (80.0, 120.5), (121.7, 70.2)):
        s = suggest_conjugate(ref_img, tgt_img, REF, TGT, col, row, 0.0, 100.0, method=method)
        tc, tr = _truth(col, row)
        # measured over these clicks: at most 0.054 px (mi), 0.005 px (cfog), 0.053 px (mi+cfog), both passes
        assert math.hypot(s.col - tc, s.row - tr) < 0.1
        assert s.h == pytest.approx(H0, abs=0.05)  # m; the curve moves 1.13 px per m; measured within 0.018 m
        assert abs(s.across_px) < 0.1  # px; the target model is exact; measured at most 0.054
        # a clear peak: measured 0.82..0.87 (cfog), 0.93..0.96 (mi, mi+cfog), both passes
        assert s.refined and s.distinctness > 0.4
        assert s.n_candidates > 800  # ~113 px of curve x 13 px of band, 1.5 target px per reference px (903)
        # affine sensors: one Jacobian for every height, up to round-off.  That round-off is not tiny: the toy
        # sensors pass through lon/lat, and half an ulp of 48 deg (3.6e-15 deg) is 3.6e-10 ground units, so the
        # fitted Jacobians' corners can move by ~1e-9 px in a worst case (measured 7.5e-11, both passes);
        # 1e-6 px is physically negligible
        assert s.affine_change_px < 1e-6
        assert s.peaks[0].score == pytest.approx(s.score)


def test_biased_target_model_gives_the_truth_and_the_bias_across(flat_scene):
    """The target model carries a bias (the delivered RPC's +3.2, -2.1 px, nearly along this curve; then one mostly
    across it): the suggestion is the image's truth, its offset from the biased curve the bias' component across it."""
    ref_img, tgt_img = flat_scene
    for bias, method in ((np.array([3.2, -2.1]), "mi"), (np.array([3.2, -2.1]), "cfog"),
                         (np.array([2.5, 3.0]), "mi"), (np.array([2.5, 3.0]), "cfog")):
        s = suggest_conjugate(ref_img, tgt_img, REF, TGT.shifted(*bias), 100.3, 95.7, 0.0, 100.0, method=method)
        tc, tr = _truth(100.3, 95.7)
        assert math.hypot(s.col - tc, s.row - tr) < 0.1  # px; measured at most 0.045 (mi), 0.003 (cfog)
        e = np.array([s.curve_col[-1] - s.curve_col[0], s.curve_row[-1] - s.curve_row[0]])
        e /= np.linalg.norm(e)
        normal = np.array([-e[1], e[0]])
        # px: 0.375 and 3.90 px across; measured within 0.034 (mi), 0.002 (cfog)
        assert s.across_px == pytest.approx(float(-bias @ normal), abs=0.05)
        # the foot on the biased curve lies (bias along the curve) / (1.13 px per m) away from H0
        rate = np.hypot(*np.diff(np.c_[s.curve_col[[0, -1]], s.curve_row[[0, -1]]], axis=0)[0]) / 100.0
        assert s.h == pytest.approx(H0 - float(bias @ e) / rate, abs=0.05)  # m; measured within 0.026


def test_sub_images_and_window_readers_give_the_same_suggestion(flat_scene):
    ref_img, tgt_img = flat_scene
    full = suggest_conjugate(ref_img, tgt_img, REF, TGT, 100.3, 95.7, 0.0, 100.0)
    sub = suggest_conjugate(ref_img[60:140, 50:150], tgt_img[40:290, 10:290], REF, TGT, 100.3, 95.7, 0.0, 100.0,
                            ref_offset=(50, 60), tgt_offset=(10, 40))
    # the anti-aliasing blur of the target sees the sub-image's border: measured 2.7e-5 px, 2.4e-5 m (both passes)
    assert (sub.col, sub.row, sub.h) == pytest.approx((full.col, full.row, full.h), abs=8e-5)
    calls = []

    def reader(img, name):
        def read(col_off, row_off, width, height):
            calls.append((name, width, height))
            return img[row_off:row_off + height, col_off:col_off + width]
        return read

    read = suggest_conjugate(reader(ref_img, "ref"), reader(tgt_img, "tgt"), REF, TGT, 100.3, 95.7, 0.0, 100.0)
    # the same windows as the whole images give: measured equal; 1e-9 px (m) is physically negligible
    assert (read.col, read.row, read.h) == pytest.approx((full.col, full.row, full.h), abs=1e-9)
    # only windows are read: the reference window with its pad, the target around the band
    assert [c[0] for c in calls] == ["ref", "tgt"]
    assert calls[0][1:] == (41 + 2 * 7, 41 + 2 * 7) and calls[1][1] * calls[1][2] < 0.6 * tgt_img.size


def test_surface_and_peaks_describe_the_band(flat_scene):
    ref_img, tgt_img = flat_scene
    s = suggest_conjugate(ref_img, tgt_img, REF, TGT, 100.3, 95.7, 0.0, 100.0, margin_px=3.0)
    sf = s.surface
    assert sf.allowed.sum() == s.n_candidates
    assert np.all(np.abs(sf.across_px[sf.allowed]) <= 3.0 + 1e-9)
    assert sf.h[sf.allowed].min() >= -1.0 and sf.h[sf.allowed].max() <= 101.0  # m, half a pixel of slack
    k = np.nanargmax(np.where(sf.allowed, sf.score, np.nan))
    assert sf.score[k] == pytest.approx(s.score)
    assert math.hypot(sf.col[k] - s.col, sf.row[k] - s.row) < 1.5  # px: the refinement stays within a lattice step
    assert len(s.peaks) >= 2 and all(p.score <= s.score for p in s.peaks)
    assert s.second_score < s.score and s.ratio == pytest.approx(s.second_score / s.score)
    assert suggest_conjugate(ref_img, tgt_img, REF, TGT, 100.3, 95.7, 0.0, 100.0, keep_surface=False).surface is None


def test_constant_windows(flat_scene):
    ref_img, tgt_img = flat_scene
    flat_ref = ref_img.copy()
    flat_ref[60:140, 60:140] = 1.0
    with pytest.raises(InsufficientDataError, match="constant"):
        suggest_conjugate(flat_ref, tgt_img, REF, TGT, 100.3, 95.7, 0.0, 100.0)
    # a constant target: mutual information is zero everywhere, a flat surface without distinctness
    s = suggest_conjugate(ref_img, np.full_like(tgt_img, 7.0), REF, TGT, 100.3, 95.7, 0.0, 100.0, method="mi")
    assert abs(s.score) < 1e-12 and s.distinctness == 0.0  # p(a, b) = p(a) exactly: log(1) = 0; measured 0
    with pytest.raises(InsufficientDataError, match="constant along the search band"):  # no gradients
        suggest_conjugate(ref_img, np.full_like(tgt_img, 7.0), REF, TGT, 100.3, 95.7, 0.0, 100.0, method="cfog")


def test_clear_errors(flat_scene):
    ref_img, tgt_img = flat_scene
    args = (REF, TGT)
    with pytest.raises(ValidityError, match="too close to the border of the reference image"):
        suggest_conjugate(ref_img, tgt_img, *args, 15.0, 100.0, 0.0, 100.0)
    with pytest.raises(ValidityError, match="too close to the border of the reference sub-image given"):
        suggest_conjugate(ref_img[80:120, 80:120], tgt_img, *args, 100.3, 95.7, 0.0, 100.0, ref_offset=(80, 80))
    with pytest.raises(ValidityError, match="outside the reference image"):
        suggest_conjugate(ref_img, tgt_img, *args, 230.0, 95.7, 0.0, 100.0)
    with pytest.raises(NoOverlapError, match="does not reach the target image"):
        suggest_conjugate(ref_img, tgt_img, REF, TGT.shifted(5000.0, 0.0), 100.3, 95.7, 0.0, 100.0)
    with pytest.raises(NoOverlapError, match="sub-image given"):
        suggest_conjugate(ref_img, tgt_img[:40, :40], *args, 100.3, 95.7, 0.0, 100.0)
    holed = ref_img.copy()
    holed[70:130, 70:130] = np.nan
    with pytest.raises(InsufficientDataError, match="only NaN"):
        suggest_conjugate(holed, tgt_img, *args, 100.3, 95.7, 0.0, 100.0)
    holed = ref_img.copy()
    holed[70:100, 70:130] = np.nan
    with pytest.raises(InsufficientDataError, match="holds data in only"):
        suggest_conjugate(holed, tgt_img, *args, 100.3, 95.7, 0.0, 100.0)
    with pytest.raises(InsufficientDataError, match="no target data"):
        suggest_conjugate(ref_img, np.full_like(tgt_img, np.nan), *args, 100.3, 95.7, 0.0, 100.0)
    with pytest.raises(ValidityError, match="outside the validity"):
        suggest_conjugate(ref_img, tgt_img, *args, 100.3, 95.7, 0.0, 500.0)
    for kwargs, match in (({"method": "census"}, "Unknown similarity"), ({"window": 40}, "odd"),
                          ({"window": 5}, "odd"), ({"margin_px": -1.0}, "negative"), ({"bins": 2}, "bins"),
                          ({"ref_offset": (1,)}, "offset")):
        with pytest.raises(InputError, match=match):
            suggest_conjugate(ref_img, tgt_img, *args, 100.3, 95.7, 0.0, 100.0, **kwargs)
    with pytest.raises(InputError, match="empty"):
        suggest_conjugate(ref_img, tgt_img, *args, 100.3, 95.7, 50.0, 10.0)
    with pytest.raises(InputError, match="finite"):
        suggest_conjugate(ref_img, tgt_img, *args, float("nan"), 95.7, 0.0, 100.0)
    with pytest.raises(InputError, match="2-D"):
        suggest_conjugate(ref_img[None], tgt_img, *args, 100.3, 95.7, 0.0, 100.0)
    with pytest.raises(Cancelled):
        suggest_conjugate(ref_img, tgt_img, *args, 100.3, 95.7, 0.0, 100.0,
                          progress=CallbackProgress(is_cancelled=lambda: True))


# -- the simulator's small scene ------------------------------------------------------------------
def _ground_check_points(sim, n=40, flat_radius_cells=40, edge_px=30.0, seed=5):
    """Open ground (no building or tree within 20 m) visible in both images, spread out (as the benchmark)."""
    sc = sim.scene
    flat = ndimage.maximum_filter(sc.dsm - sc.terrain, size=2 * flat_radius_cells + 1) < 0.3
    ee, nn = sc.cell_centres()
    e0, e1, n0, n1 = sim.inner_en
    cells = sc.dsm.size
    vis = (sim.sar_render.visible[:cells] & sim.optical_render.visible[:cells]).reshape(sc.dsm.shape)
    cand = np.argwhere(flat & vis & (ee > e0) & (ee < e1) & (nn > n0) & (nn < n1))
    cand = cand[np.random.default_rng(seed).permutation(len(cand))[:5000]]
    e, nth, h = ee[cand[:, 0], cand[:, 1]], nn[cand[:, 0], cand[:, 1]], sc.dsm[cand[:, 0], cand[:, 1]]
    lon, lat = (np.asarray(v) for v in sim.to_lonlat(e, nth))
    scol, srow = sim.sar.project(lon, lat, h)
    ocol, orow = sim.camera.project(lon, lat, h)
    (ws, hs), (wo, ho) = sim.sar.image_size, sim.camera.image_size
    idx = np.nonzero((scol > edge_px) & (scol < ws - edge_px) & (srow > edge_px) & (srow < hs - edge_px)
                     & (ocol > edge_px) & (ocol < wo - edge_px) & (orow > edge_px) & (orow < ho - edge_px))[0]
    chosen = [int(idx[0])]
    dist = np.hypot(e[idx] - e[idx[0]], nth[idx] - nth[idx[0]])
    while len(chosen) < min(n, idx.size):
        k = int(idx[np.argmax(dist)])
        chosen.append(k)
        dist = np.minimum(dist, np.hypot(e[idx] - e[k], nth[idx] - nth[k]))
    return [{"sar_col": scol[k], "sar_row": srow[k], "opt_col": ocol[k], "opt_row": orow[k], "h": h[k]}
            for k in chosen]


@pytest.fixture(scope="module")
def small_scene(small_simulation):
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model

    sim = small_simulation
    sar_rpc, _ = fit_rpc_to_model(sim.sar, float(sim.scene.dsm.min()) - 20.0, float(sim.scene.dsm.max()) + 20.0)
    return sim, sar_rpc, _ground_check_points(sim)


def _run(sim, sar_rpc, points, method):
    lo, hi = sar_rpc.height_range
    err, dh = [], []
    for p in points:
        s = suggest_conjugate(sim.sar_amplitude, sim.optical_render.image, sar_rpc, sim.optical_rpc_delivered,
                              p["sar_col"], p["sar_row"], lo, hi, method=method, ref_size=sim.sar.image_size,
                              tgt_size=sim.camera.image_size)
        assert abs(s.across_px) <= 6.0 + 1e-9 and lo - 1.0 <= s.h <= hi + 1.0  # inside the band searched
        err.append(math.hypot(s.col - p["opt_col"], s.row - p["opt_row"]))
        dh.append(s.h - p["h"])
    err = np.asarray(err)
    return float(np.mean(err < 1.0)), float(np.mean(err < 2.0)), float(np.median(dh))


#: the delivered optical RPC's bias along the curve, in height: at every ground check point the delivered curve
#: passes closest to the true optical position 1.766..1.775 m above the true height (measured, both passes), so a
#: suggestion on the right match reads that much too high; the median height error's goal is this value
_BIAS_ALONG_M = 1.77

#: goals on the 40 open-ground points of the small scene (delivered optical RPC, SAR RPC, heights 527.6..613.2 m,
#: window 41, margin 6 px): at least this many within 1 px and within 2 px of the truth, and a ceiling (m) on the
#: median height error's distance from _BIAS_ALONG_M.  Measured (both passes the same): mi 4 and 12 of 40,
#: median error +1.51 m (0.26 m off); cfog 2 and 7, +0.12 m (1.65 m off); mi+cfog 8 and 16, +1.39 m (0.38 m off).
#: The counts leave two points of slack (one where that would be under half the measured count), the ceilings
#: 2-2.3x the measured distance.
_GROUND_GOALS = {"mi": (2, 10, 0.6), "cfog": (1, 5, 3.5), "mi+cfog": (6, 14, 0.8)}


@pytest.mark.parametrize("method", METHODS)
def test_accuracy_on_the_small_simulated_scene(small_scene, method):
    sim, sar_rpc, ground = small_scene
    sar_rpc.image_size = sim.sar.image_size
    assert len(ground) == 40 and len(sim.tie_points) == 16
    # open ground (40 points): the suggestion lies on the ground's match; one point is 0.025 of the set
    f1, f2, dh = _run(sim, sar_rpc, ground, method)
    n1, n2, dh_ceiling = _GROUND_GOALS[method]
    assert f1 >= n1 / len(ground) - 1e-9
    assert f2 >= n2 / len(ground) - 1e-9
    # the bias' component along the curve is +1.77 m of height at the truth: good matches carry it
    assert abs(dh - _BIAS_ALONG_M) <= dh_ceiling
    # The scene's tie points (roof corners) are a known miss, measured by benchmarks/bench_conjugate.py and not
    # asserted here: none of the 16 within 2 px, median height error -12.6 m (mi), -17.3 m (cfog), -17.5 m
    # (mi+cfog); the 41 px window is dominated by the ground around the building, so the suggestion is the
    # ground's match, 13..17 m below the roof.


def test_exact_warp_with_the_scene_models(small_scene):
    """The small scene's SAR RPC and optical RPCs (not affine): a texture in the SAR geometry, warped into the optical
    one at 570 m with the true RPC, searched with the delivered (biased) one, lands on the truth."""
    sim, sar_rpc, _ = small_scene
    sar_rpc.image_size = sim.sar.image_size
    true, delivered = sim.optical_rpc_true.copy(), sim.optical_rpc_delivered.copy()
    true.image_size = delivered.image_size = sim.camera.image_size
    w, h = sim.sar.image_size
    ref_img = _texture((h, w), seed=4)
    tgt_img = _warp(ref_img, sar_rpc, true, 570.0)
    lo, hi = sar_rpc.height_range
    for method in METHODS:
        for col, row in ((60.3, 80.7), (120.5, 150.2)):
            s = suggest_conjugate(ref_img, tgt_img, sar_rpc, delivered, col, row, lo, hi, method=method)
            tc, tr = _truth(col, row, sar_rpc, true, 570.0)
            # px; measured at most 0.028 (mi, mi+cfog), 0.018 (cfog), both passes
            assert math.hypot(s.col - tc, s.row - tr) < 0.07
            # px: the bias across the curve; measured -2.020..-1.989 (both passes)
            assert s.across_px == pytest.approx(-2.0, abs=0.05)
            assert s.affine_change_px < 0.02  # px over 86 m of heights; measured 0.0071 (both passes)


def test_threads_share_the_kernels(flat_scene):
    from concurrent.futures import ThreadPoolExecutor

    ref_img, tgt_img = flat_scene
    clicks = [(100.3, 95.7), (80.0, 120.5), (121.7, 70.2), (95.0, 100.0)]
    alone = [suggest_conjugate(ref_img, tgt_img, REF, TGT, c, r, 0.0, 100.0, method="mi+cfog") for c, r in clicks]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(lambda cr: suggest_conjugate(ref_img, tgt_img, REF, TGT, *cr, 0.0, 100.0,
                                                              method="mi+cfog"), clicks))
    assert [(s.col, s.row) for s in together] == [(s.col, s.row) for s in alone]
