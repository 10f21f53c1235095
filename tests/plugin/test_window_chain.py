"""A window of a real Sentinel-1 IW GRD through the whole chain: sarrpc WINDOW -> blockadjustment -> sgmpointcloud
-> the live epipolar tool.

The product is the shared Alps IW GRD (its annotation: orbit, timing, the slant/ground-range polynomial sets);
the measurement raster is made full size and sparse (25788 x 16685 UInt16, only the window's tiles written,
the annotation's geolocation grid as GCPs, as the real files carry it).  The scene under the window is the
simulator's (core/simulation): a user-like DSM of smooth hills on a UTM grid, its SAR image rendered through
the real GRD's own range-Doppler model (the window of it), its optical image through a rigorous pushbroom camera
whose RPC is fitted over the window's footprint, with a known bias injected.  Truth: the rigorous SAR model,
the camera, the injected bias and the DSM.
"""

from __future__ import annotations

import csv
import html
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from osgeo import gdal, osr

WINDOW = (12000, 560, 640, 325)  # col_off, row_off, width, height (px) of the product; inside one polynomial span
H_LO, H_HI = 560.0, 860.0  # m, ellipsoidal: the heights the RPCs are fitted over (the DSM's 600..815 m inside)
BIAS = (2.7, -1.9)  # px (columns, rows): injected into the optical RPC (its projection minus the truth)
EPSG = 32632


class _WindowOf:
    """The rigorous model of a product seen through a window: pixel (0, 0) is the window's corner."""

    def __init__(self, geometry, window):
        self.geometry, (self.c0, self.r0, w, h) = geometry, window
        self.image_size = (int(w), int(h))
        self.orbit = geometry.orbit

    def geo2rdr(self, lon, lat, h):
        return self.geometry.geo2rdr(lon, lat, h)

    def project(self, lon, lat, h):
        col, row = self.geometry.project(lon, lat, h)
        return col - self.c0, row - self.r0

    def localise(self, col, row, h, on_failure="raise"):
        return self.geometry.localise(np.asarray(col) + self.c0, np.asarray(row) + self.r0, h, on_failure=on_failure)


def _hills(shape, res, rng):
    """Smooth hills (m): three sinusoids and band-limited noise, 600..815 m."""
    from scipy.ndimage import gaussian_filter

    rows, cols = shape
    y, x = np.mgrid[0:rows, 0:cols] * res
    z = 700 + 45 * np.sin(2 * np.pi * x / 2300.0) * np.cos(2 * np.pi * y / 1700.0) + 25 * np.sin(
        2 * np.pi * (x + 0.6 * y) / 900.0)
    noise = gaussian_filter(rng.standard_normal(shape), 200.0 / res)
    return z + 15 * noise / noise.std()


def _write_tif(path, array, gt, epsg, dtype):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), array.shape[1], array.shape[0], 1, dtype)
    ds.SetGeoTransform(gt)
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(array)
    ds = None


@pytest.fixture(scope="module")
def chain_scene(shared_data, tmp_path_factory):
    import pyproj
    from scipy.ndimage import gaussian_filter

    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.sar import read_sentinel1_product
    from sar_optical_stereo.core.simulation.render import render_optical, render_sar, surface_samples
    from sar_optical_stereo.core.simulation.scene import Scene
    from sar_optical_stereo.core.simulation.sensors import build_pushbroom

    folder = tmp_path_factory.mktemp("s1-window-chain")
    safe = next((shared_data / "s1_annotation").glob("S1B_IW_GRDH*.SAFE"))
    product = read_sentinel1_product(safe)
    geometry = product.geometry
    sar = _WindowOf(geometry, WINDOW)
    to_ll = pyproj.Transformer.from_crs(f"EPSG:{EPSG}", "EPSG:4326", always_xy=True)
    to_en = pyproj.Transformer.from_crs("EPSG:4326", f"EPSG:{EPSG}", always_xy=True)
    # the DSM covers the window's footprint at every height, with 400 m around it
    w, h = WINDOW[2], WINDOW[3]
    cc, rr = np.array([0.0, w, 0, w]), np.array([0.0, 0, h, h])
    corners = [sar.localise(cc, rr, np.full(4, z)) for z in (H_LO, H_HI)]
    e, n = to_en.transform(np.concatenate([c[0] for c in corners]), np.concatenate([c[1] for c in corners]))
    res = 5.0
    x0, y1 = np.floor(e.min() / res) * res - 400, np.ceil(n.max() / res) * res + 400
    cols, rows = int((e.max() + 400 - x0) / res) + 1, int((y1 - n.min() + 400) / res) + 1
    rng = np.random.default_rng(19)
    dsm = _hills((rows, cols), res, rng)
    albedo = gaussian_filter(rng.standard_normal((rows, cols)), 25.0 / res)
    albedo = np.clip(0.5 + 0.3 * albedo / albedo.std(), 0.05, 0.95).astype(np.float32)
    scene = Scene(dsm=dsm, terrain=dsm.copy(), material=np.zeros(dsm.shape, np.uint8), albedo=albedo, x0=x0,
                  y0=y1, res=res, epsg=EPSG, description="hills")
    samples = surface_samples(scene, min_step_m=1e6)  # terrain only: no wall samples on the hillsides
    sar_render = render_sar(scene, samples, sar, to_ll.transform, looks=0.0, seed=1)
    amp = sar_render.amplitude
    dn = np.clip(np.round(amp / np.median(amp[amp > 0]) * 400.0), 1, 65535).astype(np.uint16)
    # the measurement raster: full size, sparse, the window's tiles only; the annotation's grid as GCPs
    raster = folder / "s1b-iw-grd-vv.tiff"
    full_w, full_h = geometry.image_size
    ds = gdal.GetDriverByName("GTiff").Create(str(raster), full_w, full_h, 1, gdal.GDT_UInt16,
                                              ["SPARSE_OK=TRUE", "TILED=YES", "COMPRESS=DEFLATE"])
    ds.GetRasterBand(1).WriteArray(dn, WINDOW[0], WINDOW[1])
    g = product.grid
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(4326)
    ds.SetGCPs([gdal.GCP(float(lo), float(la), float(z), float(px), float(ln))
                for lo, la, z, px, ln in zip(g.longitude, g.latitude, g.height, g.pixel, g.line)], srs.ExportToWkt())
    ds = None
    # the optical camera over the window's footprint, its RPC fitted over it, and the bias injected
    lon_b = np.concatenate([c[0] for c in corners])
    lat_b = np.concatenate([c[1] for c in corners])
    bounds = (lon_b, lat_b, np.repeat([H_LO, H_HI], 4))
    camera = build_pushbroom((float(lon_b.mean()), float(lat_b.mean()), 700.0), bounds, off_nadir_deg=20.0,
                             azimuth_deg=100.0, gsd_m=10.0)
    opt_render = render_optical(scene, samples, camera, to_ll.transform, seed=2)
    rpc_true, fit = fit_rpc_to_model(camera, H_LO, H_HI)
    optical = folder / "optical.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(optical), *camera.image_size, 1, gdal.GDT_UInt16)
    ds.GetRasterBand(1).WriteArray(opt_render.image)
    ds.SetMetadata(rpc_true.copy(samp_off=rpc_true.samp_off + BIAS[0], line_off=rpc_true.line_off + BIAS[1])
                   .to_gdal_metadata(), "RPC")
    ds = None
    _write_tif(folder / "truth_dsm.tif", dsm, scene.geotransform, EPSG, gdal.GDT_Float32)
    # tie points: ground points of the DSM well inside both images, their true pixels in each
    ee, nn = np.meshgrid(np.linspace(e.min() + 900, e.max() - 900, 5), np.linspace(n.min() + 700, n.max() - 700, 4))
    ee, nn = ee.ravel(), nn.ravel()
    zz = scene.height_at(ee, nn)
    lon, lat = to_ll.transform(ee, nn)
    ref_c, ref_r = sar.project(lon, lat, zz)
    tgt_c, tgt_r = camera.project(lon, lat, zz)
    inside = (ref_c > 5) & (ref_c < w - 5) & (ref_r > 5) & (ref_r < h - 5)
    tie_points = folder / "tiepoints.csv"
    with open(tie_points, "w", newline="") as fh:
        out = csv.writer(fh)
        out.writerow(("id", "ref_col", "ref_row", "tgt_col", "tgt_row", "h"))
        for i in np.nonzero(inside)[0]:
            out.writerow((f"t{i}", repr(float(ref_c[i])), repr(float(ref_r[i])), repr(float(tgt_c[i])),
                          repr(float(tgt_r[i])), repr(float(zz[i]))))
    return SimpleNamespace(folder=folder, safe=safe, geometry=geometry, sar=sar, camera=camera, scene=scene,
                           raster=raster, optical=optical, tie_points=tie_points, n_tie_points=int(inside.sum()),
                           sar_model_error_px=sar_render.model_error_px, optical_fit=fit)


def _sarrpc(folder: Path, scene, **extra):
    import processing

    return processing.run("sarstereo:sarrpc", {
        "SAR_METADATA": str(scene.safe), "SAR_RASTER": str(scene.raster), "HEIGHT_MIN": H_LO, "HEIGHT_MAX": H_HI,
        "WINDOW": ",".join(str(v) for v in WINDOW), "OUTPUT_RPC": str(folder / "sar_RPC.TXT"),
        "OUTPUT_RASTER": str(folder / "sar_rpc.vrt"), "OUTPUT_REPORT": str(folder / "sar_rpc.html"), **extra})


@pytest.fixture(scope="module")
def chain_run(sarstereo_registered, chain_scene, tmp_path_factory):
    """sarrpc (WINDOW) -> blockadjustment -> sgmpointcloud through processing.run; their results and folder."""
    import processing

    s, folder = chain_scene, tmp_path_factory.mktemp("chain-run")
    rpc = _sarrpc(folder, s)
    ba = processing.run("sarstereo:blockadjustment", {
        "REFERENCE_RASTER": str(folder / "sar_rpc.vrt"), "TARGET_RASTER": str(s.optical),
        "TIE_POINTS": str(s.tie_points), "MODEL": "shift", "OUTPUT_RASTER": str(folder / "optical_adj.vrt"),
        "OUTPUT_RPC": str(folder / "optical_adj_RPC.TXT"), "OUTPUT_RESIDUALS": str(folder / "residuals.csv"),
        "OUTPUT_REPORT": str(folder / "ba.html")})
    pc = processing.run("sarstereo:sgmpointcloud", {
        "REFERENCE_RASTER": str(folder / "sar_rpc.vrt"), "TARGET_RASTER": str(folder / "optical_adj.vrt"),
        "HEIGHT_MIN": 580, "HEIGHT_MAX": 840, "COST": "mi", "OUTPUT_LAS": str(folder / "cloud.las")})
    return SimpleNamespace(folder=folder, sarrpc=rpc, ba=ba, pc=pc, sar=folder / "sar_rpc.vrt",
                           optical=folder / "optical_adj.vrt")


def test_sarrpc_writes_the_window_as_the_image(chain_scene, chain_run):
    """Before: sarrpc wrote a VRT of the whole 25788 x 16685 raster whose RPC held in the window only, and
    blockadjustment on it refused: 'The reference and target images do not overlap over the heights
    641.29..761.552 m: no pixel of the reference image, localised at those heights, projects into the target
    image.'  Now the VRT is the window, its RPC in the window's pixel grid."""
    from sar_optical_stereo.core.rpc.io import WINDOW_KEY, WINDOW_SOURCE_KEY, read_raster_rpc, read_rpc

    s, run = chain_scene, chain_run
    c0, r0, w, h = WINDOW
    assert s.sar_model_error_px < 0.01  # px: the renderer's local polynomial of the real GRD model
    # px, the fit's check grid against the rigorous model: measured 6.8e-10 (a 6 x 3 km window of one polynomial
    # set: round-off level); bounded at 1e-6 px (physically nothing: 10 µm)
    assert run.sarrpc["CHECK_MAX_PX"] < 1e-6
    assert (run.sarrpc["WINDOW_COL_OFF"], run.sarrpc["WINDOW_ROW_OFF"]) == (c0, r0)
    vrt = gdal.Open(str(run.sar))
    assert (vrt.RasterXSize, vrt.RasterYSize) == (w, h) and vrt.GetGCPCount() == 0
    assert vrt.GetMetadataItem(WINDOW_KEY) == "12000,560,640,325"
    assert Path(vrt.GetMetadataItem(WINDOW_SOURCE_KEY)) == s.raster
    src = gdal.Open(str(s.raster))
    assert np.array_equal(vrt.ReadAsArray(), src.ReadAsArray(c0, r0, w, h))  # the window's pixels, unchanged
    # the RPC file and the VRT carry one RPC, in the window's grid (centred on the window)
    rpc = read_raster_rpc(run.sar)
    txt, md = read_rpc(run.folder / "sar_RPC.TXT").to_gdal_metadata(), rpc.to_gdal_metadata()
    assert {k: v for k, v in md.items() if not k.startswith(("MIN_", "MAX_"))} == txt  # the file has no bounds
    assert abs(rpc.samp_off - (0.5 * w - 0.5)) < 1e-9 and abs(rpc.line_off - (0.5 * h - 0.5)) < 1e-9  # px
    assert "the window's: its pixel (0, 0) is the product's pixel (12000, 560)" in html.unescape(
        (run.folder / "sar_rpc.html").read_text(encoding="utf-8"))
    # GDAL's RPC transformer on the VRT against the rigorous model, at independent window pixels and heights
    rng = np.random.default_rng(7)
    col, row, hh = rng.uniform(0, w, 200), rng.uniform(0, h, 200), rng.uniform(H_LO, H_HI, 200)
    lon, lat = s.geometry.localise(col + c0, row + r0, hh)
    pix, ok = gdal.Transformer(vrt, None, ["METHOD=RPC"]).TransformPoints(1, np.column_stack([lon, lat, hh]).tolist())
    pix = np.asarray(pix)
    # px: measured 3.7e-10, the fit's own error (its check grid: 6.8e-10); bounded as above
    assert all(ok) and np.max(np.hypot(pix[:, 0] - col, pix[:, 1] - row)) < 1e-6


def test_block_adjustment_and_point_cloud_on_the_window(chain_scene, chain_run):
    from scene_truth import height_errors

    s, run = chain_scene, chain_run
    # the injected bias, recovered from exact tie points; measured 1.6e-10, 4.7e-10 px (round-off of the two RPC
    # fits, 1e-9 px); bounded at 1e-6 px
    assert abs(run.ba["BIAS_COL_PX"] - BIAS[0]) < 1e-6 and abs(run.ba["BIAS_ROW_PX"] - BIAS[1]) < 1e-6
    assert run.ba["N_USED"] == s.n_tie_points >= 12 and run.ba["RMS_PX"] < 1e-6  # px
    # the residual table reports the tie points in the window's grid, as given
    with open(run.folder / "residuals.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    with open(s.tie_points, newline="") as fh:
        given = list(csv.DictReader(fh))
    np.testing.assert_allclose([float(r["ref_col"]) for r in rows], [float(g["ref_col"]) for g in given],
                               rtol=0, atol=1e-9)  # px: the table's 15 significant digits
    note = "its pixel (0, 0) is pixel (12000, 560) there"
    assert note in html.unescape((run.folder / "ba.html").read_text(encoding="utf-8"))
    # the cloud against the DSM's truth: mutual information on 10 m SAR against 10 m optical over hills; measured
    # median |dz| 6.50 m, q25 3.04 m (about a pixel of disparity: 5.7 m), points on 49.6 % of the window (before
    # the banded sweep 5.86 m, 2.59 m, 22.8 %)
    dz, inside = height_errors(run.folder / "cloud.las", s.folder / "truth_dsm.tif")
    assert inside > 0.99
    assert np.median(dz) < 15.0 and np.percentile(dz, 25) < 6.5  # m
    assert run.pc["VALID_FRACTION"] > 0.1


def _open_dock(qgis_iface, qgis_canvas, sar_path, optical_path, mode):
    from qgis.core import QgsCoordinateReferenceSystem, QgsProject, QgsRasterLayer

    from sar_optical_stereo.plugin.epipolar.dock import EpipolarDock

    sar, optical = QgsRasterLayer(str(sar_path), "sar_window"), QgsRasterLayer(str(optical_path), "optical")
    assert sar.isValid() and optical.isValid()
    QgsProject.instance().addMapLayers([sar, optical])
    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem("EPSG:4326"))
    qgis_canvas.setExtent(sar.extent())
    dock = EpipolarDock(qgis_iface)
    dock.set_mode(mode)
    dock.source_combo.setLayer(sar)
    dock.target_combo.setLayer(optical)
    dock.canvas.setExtent(optical.extent())
    dock.activate_tool()
    return dock, [sar.id(), optical.id()]


def _close_dock(dock, ids):
    from qgis.core import QgsProject
    from qgis.PyQt.QtCore import QCoreApplication, QEvent

    dock.cleanup()
    dock.deleteLater()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    QgsProject.instance().removeMapLayers(ids)


def _mouse(canvas, kind, x, y, button):
    from qgis.core import QgsPointXY
    from qgis.gui import QgsMapMouseEvent
    from qgis.PyQt.QtCore import QPoint, Qt

    event = QgsMapMouseEvent(canvas, kind, QPoint(0, 0), button, Qt.MouseButton.NoButton,
                             Qt.KeyboardModifier.NoModifier)
    event.mapPoint = lambda p=QgsPointXY(float(x), float(y)): p
    return event


def _tie_points(scene):
    with open(scene.tie_points, newline="") as fh:
        return [{k: (v if k == "id" else float(v)) for k, v in row.items()} for row in csv.DictReader(fh)]


def test_epipolar_curves_on_the_window(chain_scene, chain_run, tmp_path):
    """sarstereo:epipolarcurves from the window VRT: the vertex at each tie point's height is its true optical
    pixel, and the log says which pixel grid the source's coordinates are in."""
    import processing
    from qgis.core import QgsProcessingFeedback

    class Log(QgsProcessingFeedback):
        def __init__(self):
            super().__init__()
            self.infos = []

        def pushInfo(self, info):
            self.infos.append(info)

    points = _tie_points(chain_scene)
    with open(tmp_path / "p.csv", "w", newline="") as fh:
        csv.writer(fh).writerows([("id", "col", "row")] + [(i + 1, repr(tp["ref_col"]), repr(tp["ref_row"]))
                                                           for i, tp in enumerate(points)])
    log = Log()
    result = processing.run("sarstereo:epipolarcurves", {
        "SOURCE_RASTER": str(chain_run.sar), "TARGET_RASTER": str(chain_run.optical), "POINTS": str(tmp_path / "p.csv"),
        "HEIGHT_MIN": 580, "HEIGHT_MAX": 840, "HEIGHT_STEP": 65, "OUTPUT": "memory:", "OUTPUT_POINTS": "memory:"},
        feedback=log)
    assert result["N_CURVES"] == len(points) and result["N_SKIPPED"] == 0
    assert any("a 640 x 325 px window of s1b-iw-grd-vv.tiff: its pixel (0, 0) is pixel (12000, 560) there" in text
               for text in log.infos), log.infos
    worst = 0.0
    for f in result["OUTPUT_POINTS"].getFeatures():  # truth: the rigorous SAR model and the camera
        lon, lat = chain_scene.sar.localise(np.array([f["src_col"]]), np.array([f["src_row"]]), np.array([f["h"]]))
        c, r = chain_scene.camera.project(lon, lat, np.array([f["h"]]))
        worst = max(worst, float(np.hypot(c[0] - f["col"], r[0] - f["row"])))
    # px: the two RPC fits and the bias correction, all at round-off level: measured 9.8e-10; bounded at 1e-6 px
    assert worst < 1e-6


@pytest.fixture
def window_dock(qgis_iface, qgis_canvas, chain_run, qgis_app):
    from sar_optical_stereo.plugin.epipolar import dock as dock_module

    dock, ids = _open_dock(qgis_iface, qgis_canvas, chain_run.sar, chain_run.optical, dock_module.MODE_CURVES)
    yield dock
    _close_dock(dock, ids)


def test_live_epipolar_tool_on_the_window(window_dock, chain_scene, chain_run):
    """The live tool with the window VRT as the source: for every tie point the curve's vertex at the point's
    height is its true optical pixel (the corrected RPC)."""
    from qgis.PyQt.QtCore import QEvent, Qt

    from sar_optical_stereo.core.io.display import DisplayMapping

    dock = window_dock
    source, target = DisplayMapping.for_raster(chain_run.sar), DisplayMapping.for_raster(chain_run.optical)
    assert source.kind == target.kind == "rpc"
    errors = []
    for tp in _tie_points(chain_scene):
        dock.set_heights(tp["h"] - 20.0, tp["h"] + 20.0, 0.5)  # the point's height is vertex 40
        x, y = source.to_display(tp["ref_col"], tp["ref_row"])
        dock.source_tool.canvasMoveEvent(_mouse(dock.main_canvas, QEvent.Type.MouseMove, x, y,
                                                Qt.MouseButton.NoButton))
        got = np.array([[p.x(), p.y()] for p in dock.controller.live_band().asGeometry().asPolyline()])
        assert got.shape == (81, 2)
        col, row = target.to_pixel(got[40, 0], got[40, 1])
        errors.append(float(np.hypot(col - tp["tgt_col"], row - tp["tgt_row"])))
    assert len(errors) == chain_scene.n_tie_points
    # px: measured 7.9e-4 (the dock's heights have 2 decimals: up to 0.005 m off the point's height, and the
    # display mapping's round trip through the RPC-warped canvas)
    assert max(errors) < 2e-3, errors


def test_tie_point_dock_on_the_window(qgis_iface, qgis_canvas, qgis_app, chain_scene, chain_run):
    """The tie-point dock on the window VRT and the delivered (biased) optical image: points placed by hand at
    the truth's pixels, their heights typed, give the injected bias; the table keeps the window's pixels."""
    from qgis.PyQt.QtCore import QEvent, Qt

    from sar_optical_stereo.core.io.display import DisplayMapping
    from sar_optical_stereo.plugin.epipolar import dock as dock_module
    from sar_optical_stereo.plugin.tiepoints.panel import COLUMN

    dock, ids = _open_dock(qgis_iface, qgis_canvas, chain_run.sar, chain_scene.optical, dock_module.MODE_TIE_POINTS)
    try:
        source, target = DisplayMapping.for_raster(chain_run.sar), DisplayMapping.for_raster(chain_scene.optical)
        points = _tie_points(chain_scene)[:6]
        for tp in points:
            x, y = source.to_display(tp["ref_col"], tp["ref_row"])
            for kind in (QEvent.Type.MouseButtonPress, QEvent.Type.MouseButtonRelease):
                getattr(dock.source_tool, "canvasPressEvent" if kind == QEvent.Type.MouseButtonPress else
                        "canvasReleaseEvent")(_mouse(dock.main_canvas, kind, x, y, Qt.MouseButton.LeftButton))
            x, y = target.to_display(tp["tgt_col"], tp["tgt_row"])
            for kind in (QEvent.Type.MouseButtonPress, QEvent.Type.MouseButtonRelease):
                getattr(dock.target_tool, "canvasPressEvent" if kind == QEvent.Type.MouseButtonPress else
                        "canvasReleaseEvent")(_mouse(dock.canvas, kind, x, y, Qt.MouseButton.LeftButton))
        table = dock.panel.table
        assert table.rowCount() == 6
        for r, tp in enumerate(points):
            table.item(r, COLUMN["h"]).setText(f"{tp['h']:.6f}")
        got = dock.tiepoints.points
        # px: the window's pixels, through the display mapping and back; measured 2.7e-10 px (the RPC's Newton
        # solve, tolerance 1e-9 px); bounded at 1e-6 px
        np.testing.assert_allclose([p.ref_col for p in got], [tp["ref_col"] for tp in points], rtol=0, atol=1e-6)
        np.testing.assert_allclose([p.ref_row for p in got], [tp["ref_row"] for tp in points], rtol=0, atol=1e-6)
        bias = dock.tiepoints.result.bias_at_centre()
        # px: heights typed to 6 decimals (5e-7 m); measured off by 6.0e-9, 1.0e-9 px; bounded at 1e-6 px
        assert abs(bias[0] - BIAS[0]) < 1e-6 and abs(bias[1] - BIAS[1]) < 1e-6, bias
    finally:
        _close_dock(dock, ids)


def test_an_rpc_valid_in_part_of_its_raster_is_named(sarstereo_provider, chain_scene, tmp_path):
    """The layout sarrpc wrote before (the whole raster, the window's RPC in the product's grid; a user's own
    RPC can look so too): blockadjustment still finds no overlap, but the message now names the RPC's box (before:
    only 'no pixel of the reference image, localised at those heights, projects into the target image')."""
    import processing
    from qgis.core import QgsProcessingException

    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.rpc.io import write_rpc_vrt

    s = chain_scene
    rpc, _ = fit_rpc_to_model(s.geometry, H_LO, H_HI, window=WINDOW)
    write_rpc_vrt(s.raster, rpc, tmp_path / "whole.vrt")
    with pytest.raises(QgsProcessingException) as err:
        processing.run("sarstereo:blockadjustment", {
            "REFERENCE_RASTER": str(tmp_path / "whole.vrt"), "TARGET_RASTER": str(s.optical),
            "TIE_POINTS": str(s.tie_points), "OUTPUT_RASTER": str(tmp_path / "o.vrt")})
    text = str(err.value)
    assert "no pixel of the reference image, localised at those heights, projects into the target image" in text
    assert ("The reference image's RPC is normalised over columns 12000..12640, rows 560..885 (SAMP_OFF ± "
            "SAMP_SCALE, LINE_OFF ± LINE_SCALE) of its 25788 x 16685 px raster") in text
    assert "sarstereo:sarrpc with WINDOW" in text and not (tmp_path / "o.vrt").exists()
    with pytest.raises(QgsProcessingException) as err:  # the point cloud on a part of the raster outside the box
        processing.run("sarstereo:sgmpointcloud", {
            "REFERENCE_RASTER": str(tmp_path / "whole.vrt"), "TARGET_RASTER": str(s.optical), "HEIGHT_MIN": 600,
            "HEIGHT_MAX": 800, "WINDOW": "1000,1000,200,200", "OUTPUT_LAS": str(tmp_path / "c.las")})
    assert "No pixel of the reference window projects into the target image" in str(err.value)
    assert "The reference image's RPC is normalised over columns 12000..12640, rows 560..885" in str(err.value)
    assert not (tmp_path / "c.las").exists()
