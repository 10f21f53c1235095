"""The scene simulator against its own geometric truth, independent readers and measurements on the images."""

import json

import numpy as np
import pytest

from sar_optical_stereo.core.errors import Cancelled, InputError
from sar_optical_stereo.core.progress import CallbackProgress
from sar_optical_stereo.core.simulation.render import Samples, render_optical, render_sar, surface_samples
from sar_optical_stereo.core.simulation.simulate import (
    SimulationParameters,
    camera_from_truth,
    simulate,
    write_simulation,
)


@pytest.fixture(scope="module")
def sim(small_simulation):
    return small_simulation  # seed 42; test_small_preset_sizes_and_determinism builds it again


@pytest.fixture(scope="module")
def folder(sim, tmp_path_factory):
    out = tmp_path_factory.mktemp("scene")
    write_simulation(sim, out)
    return out


def _truth(sim, blunders=False):
    tps = [p for p in sim.tie_points if blunders or not p["blunder"]]
    return {k: np.array([p[k] for p in tps]) for k in tps[0]}


def test_small_preset_sizes_and_determinism(sim):
    assert max(sim.sar.image_size) <= 300 and max(sim.camera.image_size) <= 300  # the "small" preset
    again = simulate(SimulationParameters(preset="small", seed=42))
    np.testing.assert_array_equal(again.sar_amplitude, sim.sar_amplitude)
    np.testing.assert_array_equal(again.optical_render.image, sim.optical_render.image)
    assert [p["id"] for p in again.tie_points] == [p["id"] for p in sim.tie_points]
    for key in ("sar_col", "sar_row", "opt_col", "opt_row", "measured_opt_col", "measured_opt_row"):
        # px: BLAS summation order (another machine's thread count) and vectorised sums may round the last Newton
        # steps differently: 32 ulp of ECEF coordinates (3e-8 m) on each side, in 1 m pixels 6e-8 px; measured 0
        # here and generic
        np.testing.assert_allclose([p[key] for p in again.tie_points], [p[key] for p in sim.tie_points],
                                   rtol=0, atol=1e-7)
    other = simulate(SimulationParameters(preset="small", seed=43))
    assert not np.array_equal(other.scene.dsm, sim.scene.dsm)


def test_scene_has_what_a_city_has(sim):
    heights = np.array([b.roof_m - b.base_m for b in sim.scene.buildings])
    assert heights.min() >= 5.0 - 1e-9 and heights.max() <= 60.0 + 1e-9  # m
    from sar_optical_stereo.core.simulation.scene import MATERIALS

    counts = np.bincount(sim.scene.material.ravel(), minlength=5)
    assert all(counts[MATERIALS[m]] > 0 for m in ("ground", "road", "roof", "tree"))
    default = simulate.__globals__["generate_scene"](1000, 1500, 0.5, seed=42)
    assert any(b.gable for b in default.buildings) and len(default.buildings) > 100


def test_truth_points_through_every_model(sim, folder):
    from osgeo import gdal

    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.sar import read_sar_metadata

    t = _truth(sim, blunders=True)
    assert t["lon"].size >= 8
    # rigorous SAR model, rebuilt from the written generic JSON (independent of the in-memory object).  The truth
    # was projected in one batch with all the candidate points, these alone: the Newton solves may take other
    # iteration counts, so the two agree to round-off, not bit for bit: 32 ulp of ECEF coordinates (3e-8 m) on
    # each side, in 1 m pixels: 6e-8 px.  Measured 0 here and generic
    sar = read_sar_metadata(folder / "sar.json")
    col, row = sar.project(t["lon"], t["lat"], t["h"])
    assert np.max(np.hypot(col - t["sar_col"], row - t["sar_row"])) < 1e-7  # px
    # the SAR RPC fitted to it (issue 3's fitter), over the scene's heights: a cubic RPC over a 300-px scene
    # reproduces the model to the fit's round-off (its least-squares conditioning and GCV weight follow the
    # arithmetic): measured 4.8e-8 here, 6.4e-8 generic; the bound is physically negligible (1e-6 px)
    rpc, _ = fit_rpc_to_model(sar, float(sim.scene.dsm.min()) - 20, float(sim.scene.dsm.max()) + 20)
    col, row = rpc.project(t["lon"], t["lat"], t["h"])
    assert np.max(np.hypot(col - t["sar_col"], row - t["sar_row"])) < 1e-6  # px (issue: <= 0.01)
    # the true optical model (from truth.json; the same round-off as the SAR model's above, measured 0) and the
    # true RPC (fitted to it, as above) through GDAL's transformer
    doc = json.loads((folder / "truth.json").read_text())
    cam = camera_from_truth(doc)
    col, row = cam.project(t["lon"], t["lat"], t["h"])
    assert np.max(np.hypot(col - t["opt_col"], row - t["opt_row"])) < 1e-7  # px
    pts = np.column_stack([t["lon"], t["lat"], t["h"]]).tolist()
    vrt = gdal.Open(str(folder / "optical_true.vrt"))
    pix = np.array(gdal.Transformer(vrt, None, ["METHOD=RPC"]).TransformPoints(1, pts)[0])
    # px; the fit's round-off: measured 1.9e-9 here, 1.8e-8 generic, 3.2e-8 on an AMD EPYC; physically
    # negligible bound
    assert np.max(np.hypot(pix[:, 0] - t["opt_col"], pix[:, 1] - t["opt_row"])) < 1e-6
    # the delivered RPC misses by exactly the injected bias, up to the same fit round-off (measured 3.8e-9, 2.3e-9
    # px here, 2.3e-9, 6.6e-9 generic)
    tif = gdal.Open(str(folder / "optical.tif"))
    pix = np.array(gdal.Transformer(tif, None, ["METHOD=RPC"]).TransformPoints(1, pts)[0])
    np.testing.assert_allclose(pix[:, 0] - t["opt_col"], doc["bias"]["col_px"], rtol=0, atol=1e-6)  # px
    np.testing.assert_allclose(pix[:, 1] - t["opt_row"], doc["bias"]["row_px"], rtol=0, atol=1e-6)  # px


def test_sar_image_with_its_rpc(sim, folder):
    """sar_rpc.vrt: sar.tif unchanged, with the RPC fitted to the rigorous SAR model, through GDAL's transformer."""
    from osgeo import gdal

    from sar_optical_stereo.core.io.stretch import sar_evidence

    t = _truth(sim, blunders=True)
    vrt = gdal.Open(str(folder / "sar_rpc.vrt"))
    tif = gdal.Open(str(folder / "sar.tif"))
    assert (vrt.RasterXSize, vrt.RasterYSize) == (tif.RasterXSize, tif.RasterYSize) == tuple(sim.sar.image_size)
    np.testing.assert_array_equal(vrt.ReadAsArray(), tif.ReadAsArray())  # the same pixels
    assert not tif.GetMetadata("RPC")  # sar.tif itself stays without an RPC (sar.json is its sensor model)
    pts = np.column_stack([t["lon"], t["lat"], t["h"]]).tolist()
    pix = np.array(gdal.Transformer(vrt, None, ["METHOD=RPC"]).TransformPoints(1, pts)[0])
    # px: the cubic RPC over the scene's heights +- 50 m reproduces the rigorous model to the fit's round-off, as
    # test_truth_points_through_every_model's fit (measured 4.8e-8 there); physically negligible bound
    assert np.max(np.hypot(pix[:, 0] - t["sar_col"], pix[:, 1] - t["sar_row"])) < 1e-6
    assert sim.sar_fit.check.stats()["max_px"] < 1e-6  # px, the same budget on the fit's own check grid
    assert vrt.GetMetadataItem("SARSTEREO_RPC").startswith("sarstereo:sarrpc")
    assert sar_evidence(str(folder / "sar_rpc.vrt"))  # the dock takes it as the SAR image


def test_tie_point_table_has_noise_and_blunders(sim, folder):
    import csv

    rows = list(csv.DictReader(open(folder / "tiepoints.csv")))
    assert list(rows[0]) == ["id", "ref_col", "ref_row", "tgt_col", "tgt_row", "h", "lon", "lat"]
    t = _truth(sim, blunders=True)
    tgt = np.array([[float(r["tgt_col"]), float(r["tgt_row"])] for r in rows])
    err = np.hypot(tgt[:, 0] - t["opt_col"], tgt[:, 1] - t["opt_row"])
    assert np.sum(t["blunder"]) == 2 and np.all(err[t["blunder"]] > 7.9)  # px
    # px: 0.3 px noise per axis, so the distance is Rayleigh: 5 sigma (1.5 px) has odds of 4e-6 a point; measured
    # 0.70 at most
    assert np.all(err[~t["blunder"]] < 5 * 0.3)
    np.testing.assert_allclose([float(r["ref_col"]) for r in rows], t["sar_col"], rtol=0,
                               atol=6e-5)  # px: the CSV prints 4 decimals, a rounding of up to 5e-5; measured 4.5e-5


def _roof_mask(model, corners_lonlat, h, r0, c0, shape, supersample=4):
    """Anti-aliased mask of the projected roof polygon in a window of ``shape`` at (r0, c0)."""
    import cv2

    lon, lat = corners_lonlat
    col, row = model.project(lon, lat, np.full(len(lon), h))
    # OpenCV puts integer coordinates at pixel centres, GDAL at corners: shift by half a (fine) pixel
    pts = np.round((np.column_stack([(col - c0), (row - r0)]) * supersample - 0.5) * 16).astype(np.int32)
    big = np.zeros((shape[0] * supersample, shape[1] * supersample), np.uint8)
    cv2.fillPoly(big, [pts], 255, lineType=cv2.LINE_8, shift=4)
    return cv2.resize(big.astype(np.float64), (shape[1], shape[0]), interpolation=cv2.INTER_AREA)


def _roof_offset(image, model, corners_lonlat, h, margin=4, search=3):
    """Sub-pixel (dcol, drow) by which the image's roof is displaced from the projected roof, and the NCC."""
    lon, lat = corners_lonlat
    col, row = model.project(lon, lat, np.full(len(lon), h))
    r0, c0 = int(np.floor(row.min())) - margin, int(np.floor(col.min())) - margin
    r1, c1 = int(np.ceil(row.max())) + margin, int(np.ceil(col.max())) + margin
    if r0 - search < 0 or c0 - search < 0 or r1 + search > image.shape[0] or c1 + search > image.shape[1]:
        return None, None
    mask = _roof_mask(model, corners_lonlat, h, r0, c0, (r1 - r0, c1 - c0))
    scores = np.full((2 * search + 1, 2 * search + 1), -2.0)
    b = mask - mask.mean()
    for dr in range(-search, search + 1):
        for dc in range(-search, search + 1):
            win = image[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
            a = win - win.mean()
            scores[dr + search, dc + search] = (a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum() + 1e-30)
    if abs(scores.min()) > abs(scores.max()):  # an inverted radiometry (SAR vs albedo) correlates negatively
        scores = -scores
    i, j = np.unravel_index(np.argmax(scores), scores.shape)

    def parabola(m, z, p):
        d = m - 2 * z + p
        return 0.0 if d == 0 else 0.5 * (m - p) / d

    sub_r = parabola(scores[i - 1, j], scores[i, j], scores[i + 1, j]) if 0 < i < 2 * search else 0.0
    sub_c = parabola(scores[i, j - 1], scores[i, j], scores[i, j + 1]) if 0 < j < 2 * search else 0.0
    return (j - search + sub_c, i - search + sub_r), float(scores[i, j])


def test_renderers_put_a_ground_patch_where_the_models_project_it(sim):
    """Flat terrain with one bright rectangle: its image matches the projected rectangle to a few hundredths of a px."""
    import copy

    flat = copy.copy(sim.scene)
    h0 = float(np.median(sim.scene.terrain))
    flat.dsm = np.full(sim.scene.dsm.shape, h0)
    flat.material = np.zeros_like(sim.scene.material)
    ee, nn = flat.cell_centres()
    ce, cn = flat.centre_en
    flat.albedo = np.where((np.abs(ee - ce) < 20) & (np.abs(nn - cn) < 15), 0.9, 0.2).astype(np.float32)
    corners = sim.to_lonlat(np.array([ce - 20, ce + 20, ce + 20, ce - 20]),
                            np.array([cn - 15, cn - 15, cn + 15, cn + 15]))
    samples = surface_samples(flat)
    optical = render_optical(flat, samples, sim.camera, sim.to_lonlat, noise_dn=0).radiance
    sar = np.sqrt(render_sar(flat, samples, sim.sar, sim.to_lonlat, looks=0).intensity)
    # px: the renderer's pixel convention is GDAL's; measured 0.024 (optical), 0.0049 (SAR), here and generic
    for name, model, image, tol_px in (("optical", sim.camera, optical, 0.06), ("sar", sim.sar, sar, 0.015)):
        shift, ncc = _roof_offset(image, model, corners, h0)
        assert ncc > 0.99, name  # measured 0.998, 0.995
        assert np.hypot(*shift) < tol_px, (name, shift)


@pytest.mark.slow
def test_tie_points_agree_with_the_images(sim):
    """Around every tie point the building's roof correlates best where the rigorous models put it.

    In the full images a roof shares its pixels with walls, the ground in front of it (SAR layover)
    and sun shadows, so each tie point's roof is rendered alone (no speckle, no noise) and its
    projected outline correlated with it; roofs are rasterised on the 0.5 m DSM grid, so the peak
    may move by a few tenths of a pixel.  The renderer's own geometry is checked exactly by
    test_renderers_put_a_ground_patch_where_the_models_project_it.
    """
    building_of = {}
    for b in sim.scene.buildings:
        for e, n in b.corners_en:
            building_of[(round(e, 6), round(n, 6))] = b
    checked = {"optical": 0, "sar": 0}
    samples = surface_samples(sim.scene)
    sar_alone = {}
    for p in sim.tie_points:
        e, n = sim.to_en(p["lon"], p["lat"])
        b = building_of[(round(float(e), 6), round(float(n), 6))]
        lonlat = sim.to_lonlat(b.corners_en[:, 0], b.corners_en[:, 1])
        if id(b) not in sar_alone:  # the roof alone: in the full images it shares pixels with walls, shadows
            roof = np.nonzero((np.isclose(sim.scene.dsm, b.roof_m) & _footprint_mask(sim.scene, b)).ravel())[0]
            on_roof = np.isin(samples.cell, roof)
            alone = Samples(**{f: getattr(samples, f) for f in samples.__dataclass_fields__})
            alone.area = np.where(on_roof, samples.area, 0.0).astype(np.float32)
            sar_img = np.sqrt(render_sar(sim.scene, alone, sim.sar, sim.to_lonlat, looks=0,
                                         double_bounce=0.0).intensity)
            alone.area = samples.area
            alone.albedo = np.where(on_roof, samples.albedo, 0.0).astype(np.float32)
            opt_img = render_optical(sim.scene, alone, sim.camera, sim.to_lonlat, noise_dn=0,
                                     sun_elevation_deg=89.0).radiance
            sar_alone[id(b)] = (sar_img, opt_img)
        for name, model, image in (("optical", sim.camera, sar_alone[id(b)][1]),
                                   ("sar", sim.sar, sar_alone[id(b)][0])):
            shift, ncc = _roof_offset(image, model, lonlat, b.roof_m)
            if shift is None or ncc < 0.5:  # at the image edge, or the roof is partly hidden
                continue
            assert round(shift[0]) == 0 and round(shift[1]) == 0, (name, p["id"], shift, ncc)
            # px: the roof is rasterised on the 0.5 m DSM grid (see above); measured 0.008 .. 0.15
            assert np.hypot(*shift) < 0.3, (name, p["id"], shift, ncc)
            checked[name] += 1
    assert checked["optical"] >= 14 and checked["sar"] >= 14, checked  # of 16; measured 16 and 16


def _flatten_tallest(sim):
    """The tallest flat-roofed building inside the imaged area, and the scene flattened to its terrain."""
    import copy

    e0, e1, n0, n1 = sim.inner_en
    inside = [b for b in sim.scene.buildings if not b.gable and e0 + 30 < b.corners_en[:, 0].min()
              and b.corners_en[:, 0].max() < e1 - 30 and n0 + 30 < b.corners_en[:, 1].min()
              and b.corners_en[:, 1].max() < n1 - 30]
    b = max(inside, key=lambda x: x.roof_m - x.base_m)
    flat = copy.copy(sim.scene)
    roof = np.isclose(sim.scene.dsm, b.roof_m) & _footprint_mask(sim.scene, b)
    flat.dsm = sim.scene.terrain.copy()  # every building and tree flattened: nothing shadows the roof
    flat.dsm[roof] = b.base_m
    return b, flat, roof


def _footprint_mask(scene, b):
    from matplotlib.path import Path as MplPath

    ee, nn = scene.cell_centres()
    return MplPath(b.corners_en).contains_points(np.column_stack([ee.ravel(), nn.ravel()])).reshape(ee.shape)


def _measured_shift(img_a, img_b, centre_a, centre_b, half=8, search=12):
    """Sub-pixel (dcol, drow) of the patch of img_a at centre_a, found in img_b near centre_b."""
    import cv2

    ca, ra = (int(round(v)) for v in centre_a)
    cb, rb = (int(round(v)) for v in centre_b)
    tpl = img_a[ra - half:ra + half + 1, ca - half:ca + half + 1].astype(np.float32)
    win = img_b[rb - half - search:rb + half + search + 1, cb - half - search:cb + half + search + 1].astype(
        np.float32)
    res = cv2.matchTemplate(win, tpl, cv2.TM_CCOEFF_NORMED)
    r, c = np.unravel_index(np.argmax(res), res.shape)

    def parabola(m, p, z):
        d = m - 2 * z + p
        return 0.0 if d == 0 else 0.5 * (m - p) / d

    dr = parabola(res[r - 1, c], res[r + 1, c], res[r, c]) if 0 < r < res.shape[0] - 1 else 0.0
    dc = parabola(res[r, c - 1], res[r, c + 1], res[r, c]) if 0 < c < res.shape[1] - 1 else 0.0
    found_c = cb - search + c + dc
    found_r = rb - search + r + dr
    return (ca - found_c, ra - found_r), float(res[r, c])


def test_layover_and_relief_displacement_measured_on_the_images(sim):
    """A roof appears displaced toward the SAR sensor (near range) and away from the optical sensor.

    The tallest building is rendered as it is and flattened to its base height, both with the same
    strongly textured roof; the roof patch of the first image is found in the second by normalised
    cross-correlation.  In SAR everything but the roof is left out of this measurement (in the real
    image the roof shares its pixels with the wall and the ground in front of it: layover), so that
    the roof alone is tracked.
    """
    import copy

    b, flat, roof = _flatten_tallest(sim)
    height = b.roof_m - b.base_m
    assert height > 10.0
    scene = copy.copy(sim.scene)
    texture = np.random.default_rng(5).uniform(0.05, 0.95, int(roof.sum())).astype(np.float32)
    for s in (scene, flat):
        s.albedo = sim.scene.albedo.copy()
        s.albedo[roof] = texture
    centre_e, centre_n = b.corners_en.mean(axis=0)
    lon, lat = (float(v) for v in sim.to_lonlat(centre_e, centre_n))
    to_ll = sim.to_lonlat
    results = {}
    # px, measured - predicted: SAR 0.0063 (col), 0.011 (row); optical 0.0007, 0.055 (here and generic)
    for name, model, tol_px, min_score in (("sar", sim.sar, 0.03, 0.98), ("optical", sim.camera, 0.15, 0.8)):
        up = np.array(model.project(lon, lat, b.roof_m))
        down = np.array(model.project(lon, lat, b.base_m))
        samples_a, samples_f = surface_samples(scene), surface_samples(flat)
        if name == "sar":
            roof_cells = np.nonzero(roof.ravel())[0]
            for smp in (samples_a, samples_f):
                smp.area[~np.isin(smp.cell, roof_cells)] = 0.0
            a = render_sar(scene, samples_a, model, to_ll, looks=0, double_bounce=0.0).intensity
            f = render_sar(flat, samples_f, model, to_ll, looks=0, double_bounce=0.0).intensity
        else:
            # a high sun, so that neighbours' shadows do not fall on the flattened roof
            a = render_optical(scene, samples_a, model, to_ll, noise_dn=0, sun_elevation_deg=89.0).radiance
            f = render_optical(flat, samples_f, model, to_ll, noise_dn=0, sun_elevation_deg=89.0).radiance
        (dcol, drow), score = _measured_shift(a, f, up, down)
        predicted = up - down
        results[name] = (dcol, drow, predicted, score)
        assert score > min_score, (name, score)  # measured 0.994 (SAR), 0.826 (optical)
        assert abs(dcol - predicted[0]) < tol_px and abs(drow - predicted[1]) < tol_px, (name, dcol, drow, predicted)
    # SAR: the roof moves to nearer range (smaller column) by about h cos(incidence) / pixel
    dcol, drow, pred, _ = results["sar"]
    # measured rel 6.6e-4 (here and generic)
    assert dcol < 0 and abs(dcol) == pytest.approx(height * np.cos(np.radians(35.0)), rel=2e-3)
    # optical: the displacement points away from the sensor (its azimuth is 100 deg: roughly east)
    dcol, drow, pred, _ = results["optical"]
    east_c, east_r = np.array(sim.camera.project(lon + 1e-4, lat, b.base_m)) - np.array(
        sim.camera.project(lon, lat, b.base_m))
    assert dcol * east_c + drow * east_r < 0  # the image shift has a westward (away from the sensor) component
    assert np.hypot(dcol, drow) == pytest.approx(height * np.tan(np.radians(22.58)), rel=1.5e-3)  # measured 4.8e-4


def test_shadow_is_dark_and_speckle_has_the_chosen_looks(sim):
    n_cols, n_rows = sim.sar.image_size
    render = sim.sar_render
    samples = surface_samples(sim.scene)
    cells = ~samples.wall
    shadow = cells & ~render.visible
    c = np.clip(np.floor(render.col[shadow]).astype(int), 0, n_cols - 1)
    r = np.clip(np.floor(render.row[shadow]).astype(int), 0, n_rows - 1)
    lit_any = np.zeros((n_rows, n_cols), bool)
    lit = cells & render.visible
    lit_any[np.clip(np.floor(render.row[lit]).astype(int), 0, n_rows - 1),
            np.clip(np.floor(render.col[lit]).astype(int), 0, n_cols - 1)] = True
    only_shadow = ~lit_any[r, c]
    dark = render.intensity[r[only_shadow], c[only_shadow]]
    assert dark.size > 100
    assert np.median(dark) < 0.012 * np.median(render.intensity)  # shadow: only the noise floor; measured 0.0047
    for looks in (1.0, 4.0):
        rr = render_sar(sim.scene, samples, sim.sar, sim.to_lonlat, looks=looks, seed=3)
        ratio = (rr.amplitude.astype(np.float64) ** 2 / rr.intensity).ravel()
        n = ratio.size  # 47311 independent gamma(L) / L values: the bounds are 4 sigma of the sampling errors
        # unbiased speckle: the mean has sigma 1 / sqrt(L n) (0.0046, 0.0023); measured 0.0016, 0.0026
        assert ratio.mean() == pytest.approx(1.0, abs=4 / np.sqrt(looks * n))
        # ENL of gamma(L) speckle: a variance estimate has relative sigma sqrt((2 + 6 / L) / n) (0.013, 0.0086);
        # measured 0.0054, 0.0017
        assert ratio.mean() ** 2 / ratio.var() == pytest.approx(looks, rel=4 * np.sqrt((2 + 6 / looks) / n))


def test_written_outputs(sim, folder):
    import laspy
    import pyproj

    from sar_optical_stereo.core.io.dem import Dem

    names = {p.name for p in folder.iterdir()}
    assert {"sar.tif", "sar.json", "sar_rpc.vrt", "optical.tif", "optical_true.vrt", "truth_dsm.tif", "dem.tif",
            "reference.las", "tiepoints.csv", "truth.json", "report.html", "sar_quicklook.png", "optical_quicklook.png",
            "dsm_quicklook.png"} <= names
    assert not any("partial" in n for n in names)
    las = laspy.read(folder / "reference.las")
    assert las.header.version.minor == 4
    assert pyproj.CRS(las.header.parse_crs()).to_epsg() == sim.scene.epsg
    x0, x1, y0, y1 = sim.lidar["bounds"]
    # points: the count is int(6 x area), 86400 for 120 m x 120 m (whole metres: exact); measured 86400
    area = (x1 - x0) * (y1 - y0)
    assert 6.0 * area - 1.0 < las.header.point_count <= 6.0 * area
    dem = Dem.open(folder / "dem.tif", vertical_datum="egm96")
    lon, lat = sim.to_lonlat(*sim.scene.centre_en)
    # m; measured 2.9 (here and generic): the DEM is the surface smoothed over ~30 m (buildings partly in it)
    # plus 2 m noise
    assert abs(float(dem.height(lon, lat)) - float(np.median(sim.scene.terrain))) < 8.0
    html = (folder / "report.html").read_text(encoding="utf-8")
    for text in ("intersection angle", "height precision", "visible to both sensors", "data:image/png"):
        assert text in html
    doc = json.loads((folder / "truth.json").read_text())
    assert doc["geometry"]["joint_visibility_fraction"] == sim.figures["joint_visibility_fraction"]
    assert {"lon", "lat", "h", "sar_col", "sar_row", "opt_col", "opt_row", "blunder"} <= set(doc["tie_points"][0])


def test_cancel_leaves_no_output(tmp_path):
    calls = {"n": 0}

    def cancelled():
        calls["n"] += 1
        return calls["n"] > 3

    with pytest.raises(Cancelled):
        sim = simulate(SimulationParameters(preset="small"), CallbackProgress(is_cancelled=cancelled))
        write_simulation(sim, tmp_path / "out")
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


def test_bad_parameters():
    with pytest.raises(InputError, match="preset"):
        simulate(SimulationParameters(preset="huge"))
    with pytest.raises(InputError, match="incidence"):
        simulate(SimulationParameters(preset="small", sar_incidence_deg=85.0))


def test_user_dsm_instead_of_the_generated_city(folder, tmp_path):
    from osgeo import gdal

    sim2 = simulate(SimulationParameters(preset="small", dsm_path=str(folder / "truth_dsm.tif"), n_blunders=0))
    assert sim2.optical_render.image.std() > 10 and float(np.std(sim2.sar_amplitude)) > 0
    assert sim2.figures["joint_visibility_fraction"] > 0.75  # measured 0.889
    geographic = tmp_path / "geo.tif"
    gdal.Translate(str(geographic), str(folder / "dem.tif")).FlushCache()
    with pytest.raises(InputError, match="projected CRS"):
        simulate(SimulationParameters(preset="small", dsm_path=str(geographic)))


def test_visibility_flags_say_what_each_cell_is(sim, folder):
    from osgeo import gdal

    from sar_optical_stereo.core.simulation import simulate as simmod

    ds = gdal.Open(str(folder / "visibility.tif"))
    flags = ds.ReadAsArray()
    np.testing.assert_array_equal(flags, sim.visibility)
    assert ds.GetGeoTransform() == pytest.approx(sim.scene.geotransform, abs=1e-9)
    truth = gdal.Open(str(folder / "truth_dsm.tif")).ReadAsArray().astype(np.float64)
    # roofs: 3 m or more above the terrain, from the truth DSM written beside it (float32: 1e-4 m at 600 m)
    above = truth - sim.scene.terrain
    clear = np.abs(above - simmod.ROOF_MIN_M) > 1e-3
    np.testing.assert_array_equal(((flags & simmod.VISIBILITY_ROOF) > 0)[clear], (above >= simmod.ROOF_MIN_M)[clear])
    # the imaged area: the preset's 200 m x 200 m on 0.5 m cells (its edges: one cell row or column)
    inner = (flags & simmod.VISIBILITY_INNER) > 0
    assert abs(int(inner.sum()) - 400 * 400) <= 2 * 401
    # every cell on the ground far from buildings is seen by both sensors (no shadow, no occlusion): the ground of
    # the imaged area without the 30 m around any roof (buildings up to ~25 m high, 35 deg incidence: shadows reach
    # 18-36 m).  Layover may be there: terrain slopes facing the SAR (seed 42: a strip of 352 of 7388 cells)
    from scipy import ndimage

    roof = (flags & simmod.VISIBILITY_ROOF) > 0
    open_ground = inner & ~ndimage.binary_dilation(roof, iterations=60)
    if open_ground.sum() > 100:
        both = simmod.VISIBILITY_SAR | simmod.VISIBILITY_OPTICAL
        assert ((flags[open_ground] & both) == both).mean() > 0.99  # measured 1.0 (seeds 19, 42)
    doc = json.loads((folder / "truth.json").read_text())
    joint = inner & ((flags & 3) == 3) & ((flags & 4) == 0)
    # both a count of cells over a count (exact integers below 2^53 in any summation order), through JSON's
    # shortest round-trip repr: equal; 1e-12 allows only for a division done in another precision
    assert doc["geometry"]["joint_visibility_fraction"] == pytest.approx(joint[inner].mean(), abs=1e-12)
