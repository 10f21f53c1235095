"""The interactive epipolar tool (dock, map tools, controller) in QGIS, on the simulator's small scene.

Mouse events are built as segment-reshape's tests do (``event.mapPoint`` overridden);
every drawn curve is compared vertex by vertex with the curve ``core`` computes and
``DisplayMapping`` converts, independently of the controller.  Display copies go to a
temporary folder standing in for the QGIS profile (``display_copy_folder``).
"""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pyproj
import pytest
from qgis.core import Qgis, QgsCoordinateReferenceSystem, QgsPointXY, QgsProject, QgsRasterLayer, QgsWkbTypes
from qgis.gui import QgsMapMouseEvent
from qgis.PyQt.QtCore import QCoreApplication, QEvent, QPoint, Qt
from qgis.PyQt.QtGui import QKeyEvent

from sar_optical_stereo.core.epipolar import compute_epipolar_curves, straightness
from sar_optical_stereo.core.io.display import DisplayMapping
from sar_optical_stereo.core.io.raster import read_raster, write_geotiff
from sar_optical_stereo.core.io.stretch import amplitude_stretch
from sar_optical_stereo.core.rpc.io import read_raster_rpc, write_rpc_vrt
from sar_optical_stereo.plugin.epipolar import dock as dock_module
from sar_optical_stereo.plugin.epipolar.canvas_items import LABEL_SPACING_PX, TICK_SPACING_PX
from sar_optical_stereo.plugin.epipolar.controller import CURVE_FIELDS, SENSOR_PROPERTY, TICK_CANDIDATES, nice_step
from sar_optical_stereo.plugin.epipolar.dock import EpipolarDock, display_copy_name
from sar_optical_stereo.plugin.epipolar.map_tool import Role
from sar_optical_stereo.plugin.epipolar.sar_display import STRETCH_PROPERTY
from sar_optical_stereo.processing_provider.layers import gdal_source

REAL_COPY_FOLDER = dock_module.display_copy_folder
DEG_TOL = 1e-9  # degrees: curve vertices on an EPSG:4326 canvas
PX_TOL = 1e-6  # pixel-space display units (= px)
M_TOL = 1e-6  # metres: curve vertices on a projected canvas
WGS84 = "EPSG:4326"


# --- the scene ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def scene(small_scene_folder, tmp_path_factory):
    """A private copy of the small simulated scene (with sar_rpc.vrt) and a georeferenced optical copy."""
    import shutil

    folder = tmp_path_factory.mktemp("epipolar") / "scene"
    shutil.copytree(small_scene_folder, folder)
    truth = json.loads((folder / "truth.json").read_text())
    # a georeferenced (geotransform, UTM 32N) copy of the optical image that carries the true RPC
    image, _, _ = read_raster(folder / "optical.tif")
    write_geotiff(folder / "optical_utm.tif", image, geotransform=(691000.0, 1.0, 0.0, 5335300.0, 0.0, -1.0),
                  crs="EPSG:32632")
    write_rpc_vrt(folder / "optical_utm.tif", read_raster_rpc(folder / "optical_true.vrt"),
                  folder / "optical_utm_rpc.vrt")
    return SimpleNamespace(folder=folder, sar=folder / "sar_rpc.vrt", optical=folder / "optical_true.vrt",
                           plain_sar=folder / "sar.tif", optical_utm=folder / "optical_utm_rpc.vrt",
                           tie_points=[p for p in truth["tie_points"] if not p["blunder"]])


@pytest.fixture(autouse=True)
def curves_mode(dock_settings):
    """These tests are about the curves: a click in the source image keeps its curve (the dock's other mode,
    tie points, is tests/plugin/test_tiepoint_tool.py's); conftest's dock_settings puts the setting back."""
    from qgis.core import QgsSettings

    QgsSettings().setValue(dock_module.MODE_SETTING, dock_module.MODE_CURVES)


@pytest.fixture(autouse=True)
def copy_folder(tmp_path_factory, monkeypatch):
    """The display copies' folder (the QGIS profile's in the desktop), a temporary one here."""
    folder = tmp_path_factory.mktemp("profile") / "sar_optical_stereo" / "display_copies"
    monkeypatch.setattr(dock_module, "display_copy_folder", lambda: folder)
    return folder


@pytest.fixture(scope="module")
def layers(scene, qgis_app):
    made = SimpleNamespace(sar=QgsRasterLayer(str(scene.sar), "sar_rpc"),
                           optical=QgsRasterLayer(str(scene.optical), "optical_true"),
                           plain_sar=QgsRasterLayer(str(scene.plain_sar), "sar_without_rpc"),
                           optical_utm=QgsRasterLayer(str(scene.optical_utm), "optical_utm"))
    all_layers = list(vars(made).values())
    assert all(layer.isValid() for layer in all_layers)
    QgsProject.instance().addMapLayers(all_layers)
    yield made
    ids = [layer.id() for layer in all_layers]
    QgsProject.instance().removeMapLayers([i for i in ids if QgsProject.instance().mapLayer(i) is not None])


@pytest.fixture
def dock(qgis_iface, qgis_canvas, layers):
    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem(WGS84))
    qgis_canvas.setExtent(layers.sar.extent())
    dock = EpipolarDock(qgis_iface)
    dock.source_combo.setLayer(layers.sar)
    dock.target_combo.setLayer(layers.optical)
    dock.canvas.setExtent(layers.optical.extent())
    dock.activate_tool()
    yield dock
    dock.cleanup()
    dock.deleteLater()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)


# --- helpers -------------------------------------------------------------------------------
def mouse(canvas, kind, point, button=Qt.MouseButton.LeftButton, buttons=Qt.MouseButton.NoButton,
          modifiers=Qt.KeyboardModifier.NoModifier, pos=None):
    event = QgsMapMouseEvent(canvas, kind, pos or QPoint(0, 0), button, buttons, modifiers)
    event.mapPoint = lambda: QgsPointXY(point)
    return event


def hover(dock, point):
    dock.source_tool.canvasMoveEvent(mouse(dock.main_canvas, QEvent.Type.MouseMove, point, Qt.MouseButton.NoButton))


def click(dock, point):
    dock.source_tool.canvasPressEvent(mouse(dock.main_canvas, QEvent.Type.MouseButtonPress, point))
    dock.source_tool.canvasReleaseEvent(mouse(dock.main_canvas, QEvent.Type.MouseButtonRelease, point))


def shift_click(dock, point):
    tool, canvas = dock.target_tool, dock.canvas
    shift = Qt.KeyboardModifier.ShiftModifier
    tool.canvasPressEvent(mouse(canvas, QEvent.Type.MouseButtonPress, point, modifiers=shift))
    tool.canvasReleaseEvent(mouse(canvas, QEvent.Type.MouseButtonRelease, point, modifiers=shift))


def vertices(band) -> np.ndarray:
    return np.array([[p.x(), p.y()] for p in band.asGeometry().asPolyline()])


def display_point(path, col, row) -> QgsPointXY:
    x, y = DisplayMapping.for_raster(path).to_display(col, row)
    return QgsPointXY(float(x), float(y))


def core_curve(src_display, tgt_display, point, heights, src_sensor=None, tgt_sensor=None):
    """The expected curve, straight from core: (m, 2) display coordinates of the target, and the curves."""
    ds, dt = DisplayMapping.for_raster(src_display), DisplayMapping.for_raster(tgt_display)
    col, row = ds.to_pixel(point.x(), point.y())
    curves = compute_epipolar_curves(read_raster_rpc(src_sensor or src_display),
                                     read_raster_rpc(tgt_sensor or tgt_display), [col], [row], *heights)
    x, y = dt.to_display(curves.col[0], curves.row[0])
    return np.column_stack([x, y]), curves


def heights_of(dock):
    return dock.h_min_spin.value(), dock.h_max_spin.value(), dock.h_step_spin.value()


def screen_gaps(points) -> list[float]:
    """Distances (px) between successive screen points."""
    return [math.hypot(b.x() - a.x(), b.y() - a.y()) for a, b in zip(points, points[1:])]


def remove_layers(layers):
    project = QgsProject.instance()
    ids = []
    for layer in layers:
        try:
            ids.append(layer.id())
        except RuntimeError:  # already deleted
            continue
    project.removeMapLayers([i for i in ids if project.mapLayer(i) is not None])


# --- the three display cases -----------------------------------------------------------------
def test_hover_draws_the_core_curve_on_rpc_warped_layers(dock, scene):
    h_min, h_max, h_step = heights_of(dock)  # the RPCs' common range, from the dock's defaults
    sar_range = read_raster_rpc(scene.sar).height_range
    opt_range = read_raster_rpc(scene.optical).height_range
    assert h_min >= max(sar_range[0], opt_range[0]) and h_max <= min(sar_range[1], opt_range[1])
    assert h_max - h_min > 50 and h_step == 1.0
    tp = scene.tie_points[0]
    point = display_point(scene.sar, tp["sar_col"], tp["sar_row"])
    hover(dock, point)
    band = dock.controller.live_band(Role.SOURCE)
    assert band.isVisible() and band.scene() is dock.canvas.scene()  # drawn on the target canvas
    expected, curves = core_curve(scene.sar, scene.optical, point, (h_min, h_max, h_step))
    got = vertices(band)
    assert got.shape == expected.shape == (curves.heights.size, 2)
    np.testing.assert_allclose(got, expected, rtol=0, atol=DEG_TOL)  # degrees, vertex by vertex
    # candidate ticks at round heights lie on the curve (they are curve vertices here: 1 m step)
    ticks = dock.controller.live_ticks(Role.SOURCE).ticks
    step = nice_step(h_max - h_min, TICK_CANDIDATES)
    assert step == 2.0 and [t.height_m for t in ticks] == list(np.arange(np.ceil(h_min / step) * step, h_max + 1e-9,
                                                                           step))
    for tick in ticks:
        i = int(np.argmin(np.abs(curves.heights - tick.height_m)))
        np.testing.assert_allclose([tick.point.x(), tick.point.y()], expected[i], rtol=0, atol=DEG_TOL)
    labels = dock.controller.live_ticks(Role.SOURCE).labels()
    assert labels and all(text.endswith(" m") for text in labels)
    assert dock.status_label.property("error") is False and "source pixel" in dock.status_text()


def test_hover_through_projected_canvases(dock, scene, layers, qgis_canvas):
    """Canvas CRSs differing from the layers' CRSs: points and curves go through transforms."""
    dock.target_combo.setLayer(layers.optical_utm)  # geotransform display, EPSG:32632
    dock.canvas.setDestinationCrs(QgsCoordinateReferenceSystem("EPSG:3857"))
    tp = scene.tie_points[1]
    lonlat = display_point(scene.sar, tp["sar_col"], tp["sar_row"])
    hover(dock, lonlat)  # transforms cached for EPSG:4326 ...
    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem("EPSG:32632"))  # ... and forgotten here
    to_utm = pyproj.Transformer.from_crs(WGS84, "EPSG:32632", always_xy=True)
    e, n = to_utm.transform(lonlat.x(), lonlat.y())
    hover(dock, QgsPointXY(e, n))
    assert DisplayMapping.for_raster(scene.optical_utm).kind == "geotransform"
    expected, _ = core_curve(scene.sar, scene.optical_utm, lonlat, heights_of(dock), tgt_sensor=scene.optical)
    to_merc = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:3857", always_xy=True)
    mx, my = to_merc.transform(expected[:, 0], expected[:, 1])
    np.testing.assert_allclose(vertices(dock.controller.live_band()), np.column_stack([mx, my]),
                               rtol=0, atol=M_TOL)  # metres (PROJ in both)
    assert np.ptp(mx) > 10  # a real curve, not a point


def test_pixel_space_display_copies(dock, scene, qgis_canvas, copy_folder):
    copies = dock.make_display_copies()
    assert [c.name() for c in copies] == ["sar_rpc (pixel space)", "optical_true (pixel space)"]
    assert dock.source_combo.currentLayer() is copies[0] and dock.target_combo.currentLayer() is copies[1]
    src_copy, tgt_copy = (Path(gdal_source(c)) for c in copies)
    assert src_copy.parent == tgt_copy.parent == copy_folder
    assert src_copy.name.startswith("sar_rpc_") and tgt_copy.name.startswith("optical_true_")
    assert [c.customProperty(SENSOR_PROPERTY) for c in copies] == [str(scene.sar), str(scene.optical)]
    assert all(not c.crs().isValid() for c in copies)
    group = QgsProject.instance().layerTreeRoot().findGroup("Display copies (pixel space)")
    assert group is not None
    assert [group.findLayer(c.id()).itemVisibilityChecked() for c in copies] == [True, False]
    assert dock.canvas.layers() == [copies[1]]
    extent = qgis_canvas.extent()  # the main map zoomed to the source copy (x = col, y = -row)
    full = copies[0].extent()
    assert extent.contains(full) and min(extent.width() / full.width(), extent.height() / full.height()) < 1.5
    tp = scene.tie_points[2]
    point = QgsPointXY(tp["sar_col"], -tp["sar_row"])  # pixel space: x = col, y = -row
    hover(dock, point)
    expected, curves = core_curve(src_copy, tgt_copy, point, heights_of(dock), scene.sar, scene.optical)
    # the tool and core_curve run the same core code on the same RPCs and heights; only the sign flip of the
    # pixel-space y differs, which is exact: 1e-12 px (10 ulp of 1000 px) allows nothing but a reordering
    np.testing.assert_allclose(expected, np.column_stack([curves.col[0], -curves.row[0]]), atol=1e-12)
    np.testing.assert_allclose(vertices(dock.controller.live_band()), expected, rtol=0, atol=PX_TOL)  # px
    # a second press reuses the copies instead of stacking new layers
    count = len(QgsProject.instance().mapLayers())
    assert dock.make_display_copies() == copies and len(QgsProject.instance().mapLayers()) == count
    QgsProject.instance().removeMapLayers([c.id() for c in copies])
    QgsProject.instance().layerTreeRoot().removeChildNode(group)


def test_display_copies_go_to_the_plugin_cache_never_next_to_the_data(dock, scene, copy_folder):
    """Before: sar_rpc_pixelspace.vrt and optical_true_pixelspace.vrt were written into the scene's folder."""
    from qgis.core import QgsApplication

    before = sorted(p.name for p in scene.folder.iterdir())
    copies = dock.make_display_copies()
    try:
        assert len(copies) == 2 and sorted(p.name for p in scene.folder.iterdir()) == before
        assert all(Path(gdal_source(c)).parent == copy_folder for c in copies)
        assert dock.controller.set_layers(*copies)  # usable: the RPCs come from the originals
    finally:
        remove_layers(copies)
    # the real folder is the QGIS profile's (kept across sessions, unlike QGIS's temporary folder)
    assert REAL_COPY_FOLDER() == Path(QgsApplication.qgisSettingsDirPath()) / "sar_optical_stereo" / "display_copies"
    # two rasters of the same name in two folders get two copies; one raster always the same one
    assert display_copy_name("/a/image.tif") != display_copy_name("/b/image.tif")
    assert display_copy_name("/a/image.tif") == display_copy_name("/a/image.tif")
    assert display_copy_name("/a/slc.tif", amplitude=True).endswith("_amplitude_pixelspace.vrt")


def test_curve_passes_through_the_simulator_truth(dock, scene):
    """For every truth tie point: the curve's vertex at the truth height is the true optical pixel."""
    target = DisplayMapping.for_raster(scene.optical)
    errors = []
    for tp in scene.tie_points:
        dock.set_heights(tp["h"] - 20.0, tp["h"] + 20.0, 0.5)  # the truth height is vertex 40
        hover(dock, display_point(scene.sar, tp["sar_col"], tp["sar_row"]))
        got = vertices(dock.controller.live_band())
        assert got.shape == (81, 2)
        col, row = target.to_pixel(got[40, 0], got[40, 1])
        errors.append(float(np.hypot(col - tp["opt_col"], row - tp["opt_row"])))
    assert len(errors) >= 10
    # px: the dock's heights have 2 decimals, so vertex 40 lies up to 0.005 m off the truth height (about 1.1 optical
    # px per m); measured 0.0054 in both passes
    assert max(errors) < 0.01, errors


# --- clicks, keys, the other direction ----------------------------------------------------------
def test_click_keeps_curves_and_esc_clears(dock, scene, qgis_canvas):
    kept_signal = []
    dock.controller.curvesChanged.connect(kept_signal.append)
    a = display_point(scene.sar, scene.tie_points[0]["sar_col"], scene.tie_points[0]["sar_row"])
    b = display_point(scene.sar, scene.tie_points[3]["sar_col"], scene.tie_points[3]["sar_row"])
    hover(dock, a)
    click(dock, a)
    assert len(dock.controller.kept_curves) == 1 and dock.save_button.isEnabled()
    band, ticks, marker = dock.controller.kept_graphics()[0]
    np.testing.assert_allclose(vertices(band), vertices(dock.controller.live_band()), rtol=0, atol=0)
    assert marker.scene() is qgis_canvas.scene() and marker.center() == a  # the clicked source point
    assert band.scene() is dock.canvas.scene() and ticks.labels()
    hover(dock, b)  # the live curve follows the mouse, the kept one stays
    expected_b, _ = core_curve(scene.sar, scene.optical, b, heights_of(dock))
    np.testing.assert_allclose(vertices(dock.controller.live_band()), expected_b, rtol=0, atol=DEG_TOL)
    expected_a, _ = core_curve(scene.sar, scene.optical, a, heights_of(dock))
    np.testing.assert_allclose(vertices(band), expected_a, rtol=0, atol=DEG_TOL)
    click(dock, b)
    assert [c.curve_id for c in dock.controller.kept_curves] == [1, 2]
    items = dock.controller.canvas_items()
    dock.source_tool.keyPressEvent(QKeyEvent(QEvent.Type.KeyPress, Qt.Key.Key_Escape, Qt.KeyboardModifier.NoModifier))
    assert dock.controller.kept_curves == [] and dock.controller.kept_graphics() == []
    live = dock.controller.live_band()
    assert live.asGeometry().isEmpty() and not live.isVisible()
    assert not dock.controller.live_ticks().isVisible()
    removed = [i for i in items if i is not live and i is not dock.controller.live_ticks()
               and i is not dock.controller.live_band(Role.TARGET) and i is not dock.controller.live_ticks(Role.TARGET)]
    assert len(removed) == 10 and all(item.scene() is None for item in removed)  # 5 per kept curve
    assert kept_signal == [1, 2, 0] and not dock.save_button.isEnabled()


def test_kept_curves_and_their_markers_carry_matching_numbers(dock, scene, qgis_canvas):
    """Before: two kept curves and two markers, with nothing saying which marker belongs to which curve."""
    points = [display_point(scene.sar, tp["sar_col"], tp["sar_row"]) for tp in scene.tie_points[:2]]
    for p in points:
        click(dock, p)
    tp = scene.tie_points[4]
    shift_click(dock, display_point(scene.optical, tp["opt_col"], tp["opt_row"]))  # a curve back in the SAR image
    numbers = dock.controller.kept_numbers()
    assert [(m.text(), c.text()) for m, c in numbers] == [("1", "1"), ("2", "2"), ("3", "3")]
    for (at_marker, at_curve), (band, _, marker), curve in zip(numbers, dock.controller.kept_graphics(),
                                                              dock.controller.kept_curves):
        assert at_marker.scene() is marker.scene() and at_marker.point() == marker.center()
        assert at_curve.scene() is band.scene() and at_curve.scene() is not marker.scene()
        assert at_curve.point() == curve.canvas_points[0]  # at the curve's low end
        for item, anchor, gap_px in ((at_marker, marker.center(), 16.0),
                                     (at_curve, curve.canvas_points[0], math.hypot(16.0, 10.0))):
            screen = item.toCanvasCoordinates(anchor)
            gap = math.hypot(item.screen_centre().x() - screen.x(), item.screen_centre().y() - screen.y())
            assert gap == pytest.approx(gap_px)  # px: beside its anchor, not on it
        assert at_marker.isVisible() and at_curve.isVisible()
    assert [c.role for c in dock.controller.kept_curves] == [Role.SOURCE, Role.SOURCE, Role.TARGET]
    assert numbers[2][0].scene() is dock.canvas.scene() and numbers[2][1].scene() is qgis_canvas.scene()
    dock.controller.set_graphics_visible(False)
    assert not any(item.isVisible() for pair in numbers for item in pair)
    dock.controller.set_graphics_visible(True)
    dock.clear()
    assert all(item.scene() is None for pair in numbers for item in pair)
    click(dock, points[0])  # numbering starts again after Esc
    assert dock.controller.kept_numbers()[0][0].text() == "1"


def test_another_map_tool_hides_the_live_curve(dock, scene, qgis_canvas, qgis_iface):
    from qgis.gui import QgsMapToolPan

    tp = scene.tie_points[0]
    point = display_point(scene.sar, tp["sar_col"], tp["sar_row"])
    hover(dock, point)
    click(dock, point)
    assert dock.controller.live_band().isVisible()
    pan = QgsMapToolPan(qgis_canvas)
    qgis_canvas.setMapTool(pan)  # deactivates ours: the live curve goes, the kept one stays
    live = dock.controller.live_band()
    assert live.asGeometry().isEmpty() and not live.isVisible()
    assert not dock.controller.live_ticks().isVisible()
    assert len(dock.controller.kept_curves) == 1 and dock.controller.kept_graphics()[0][0].isVisible()
    qgis_canvas.unsetMapTool(pan)


@pytest.mark.parametrize("span, count, step", [(86.0, 10, 10.0), (125.0, 10, 20.0), (8.0, 10, 1.0),
                                               (300.0, 10, 50.0), (2550.0, 10, 500.0), (0.5, 10, 0.05),
                                               (86.0, 50, 2.0), (2550.0, 50, 100.0), (0.5, 50, 0.01)])
def test_round_tick_steps(span, count, step):
    assert nice_step(span, count) == step


def test_height_labels_are_spaced_by_screen_distance(dock, scene):
    """Before: five labels 20 m apart at every zoom: at full-image zoom of a large image (here: the small
    scene's 275 px optical image zoomed out 16 times, as a 4400 px image at full zoom in the same view) the
    whole curve is about 24 px long and the five labels lay on top of each other.  Now the labels drawn follow
    the canvas's scale: at least LABEL_SPACING_PX apart (and not overlapping), more of them when zoomed in."""
    dock.resize(820, 900)
    dock.show()  # a real size for the dock's canvas (about 800 x 600 px)
    QCoreApplication.processEvents()
    canvas = dock.canvas
    assert canvas.mapSettings().outputSize().width() > 700
    tp = scene.tie_points[0]
    click(dock, display_point(scene.sar, tp["sar_col"], tp["sar_row"]))
    band, ticks, _ = dock.controller.kept_graphics()[0]
    canvas.setExtent(dock.target_combo.currentLayer().extent())  # the whole target image
    full_upp = canvas.mapUnitsPerPixel()
    centre = band.asGeometry().boundingBox().center()
    seen = {}
    zooms = (1 / 16, 1 / 4, 1.0, 4.0)
    for zoom in zooms:
        zoom_to(canvas, centre, full_upp / zoom)
        ticks.updatePosition()  # what the canvas does on an extent change
        shown = ticks.shown_labels()
        gaps = screen_gaps([pos for _, pos in shown])
        drawn = ticks.shown_ticks()
        seen[zoom] = {"labels": [text for text, _ in shown], "gaps": gaps,
                      "length_px": sum(screen_gaps([ticks.toCanvasCoordinates(t.point) for t in ticks.ticks]))}
        assert shown, zoom
        assert all(g >= LABEL_SPACING_PX for g in gaps), (zoom, gaps)  # px
        tick_gaps = screen_gaps([ticks.toCanvasCoordinates(t.point) for t in drawn])
        assert all(g >= TICK_SPACING_PX - 1e-9 for g in tick_gaps), (zoom, tick_gaps)
        assert set(seen[zoom]["labels"]) <= {t.label for t in drawn}  # labels sit on drawn ticks
        values = [float(text.split()[0]) for text in seen[zoom]["labels"]]
        if len(values) > 1:  # round heights: every label a multiple of the labels' step
            step = values[1] - values[0]
            assert all(abs(v / step - round(v / step)) < 1e-6 for v in values), values
    print({z: (v["labels"], [round(g) for g in v["gaps"]], round(v["length_px"])) for z, v in seen.items()})
    assert seen[4.0]["length_px"] == pytest.approx(16 * seen[1 / 4]["length_px"], rel=0.02)
    assert seen[1 / 16]["length_px"] < 30 and len(seen[1 / 16]["labels"]) == 1  # was 5 labels in < 30 px
    counts = [len(seen[z]["labels"]) for z in zooms]
    assert counts == sorted(counts) and counts[-1] > 5, counts
    dock.hide()


def test_labels_of_close_curves_do_not_cover_each_other(dock, scene):
    """Two kept curves a few pixels apart and the live curve beside them: no label covers another curve's label
    or a number disc (the later curve's labels give way, the live curve's to all)."""
    from sar_optical_stereo.plugin.epipolar.canvas_items import LABEL_PADDING_PX

    dock.resize(820, 900)
    dock.show()
    QCoreApplication.processEvents()
    tp = scene.tie_points[0]
    for dc in (0.0, 2.0):
        click(dock, display_point(scene.sar, tp["sar_col"] + dc, tp["sar_row"]))
    hover(dock, display_point(scene.sar, tp["sar_col"] + 1.0, tp["sar_row"]))
    items = [ticks for _, ticks, _ in dock.controller.kept_graphics()] + [dock.controller.live_ticks()]
    for zoom_box in (dock.target_combo.currentLayer().extent(), dock.controller.kept_graphics()[0][0].asGeometry()
                     .boundingBox().buffered(1e-4)):
        dock.canvas.setExtent(zoom_box)
        for item in items:
            item.updatePosition()
        boxes = [item.label_boxes() for item in items]
        discs = [number.screen_box() for pair in dock.controller.kept_numbers() for number in pair
                 if number.scene() is dock.canvas.scene()]
        assert boxes[0] and len(discs) == 2, "the first kept curve keeps its labels"
        for i in range(len(items)):
            for j in range(i):
                for a in boxes[i]:
                    pad = LABEL_PADDING_PX
                    assert not any(a.adjusted(-pad, -pad, pad, pad).intersects(b) for b in boxes[j]), (i, j)
            for a in boxes[i]:
                assert not any(a.intersects(d) for d in discs)
    dock.hide()


def zoom_to(canvas, centre, map_units_per_pixel):
    from qgis.core import QgsRectangle

    size = canvas.mapSettings().outputSize()
    half_w, half_h = size.width() * map_units_per_pixel / 2, size.height() * map_units_per_pixel / 2
    canvas.setExtent(QgsRectangle(centre.x() - half_w, centre.y() - half_h, centre.x() + half_w, centre.y() + half_h))


def test_drag_pans_instead_of_keeping(dock, scene, qgis_canvas):
    a = display_point(scene.sar, scene.tie_points[0]["sar_col"], scene.tie_points[0]["sar_row"])
    tool = dock.source_tool
    tool.canvasPressEvent(mouse(qgis_canvas, QEvent.Type.MouseButtonPress, a, pos=QPoint(100, 100)))
    tool.canvasMoveEvent(mouse(qgis_canvas, QEvent.Type.MouseMove, a, Qt.MouseButton.NoButton,
                               Qt.MouseButton.LeftButton,
                               pos=QPoint(160, 130)))
    tool.canvasReleaseEvent(mouse(qgis_canvas, QEvent.Type.MouseButtonRelease, a, pos=QPoint(160, 130)))
    assert dock.controller.kept_curves == []
    # a shaky click (1 px) is still a click
    tool.canvasPressEvent(mouse(qgis_canvas, QEvent.Type.MouseButtonPress, a, pos=QPoint(100, 100)))
    tool.canvasMoveEvent(mouse(qgis_canvas, QEvent.Type.MouseMove, a, Qt.MouseButton.NoButton,
                               Qt.MouseButton.LeftButton,
                               pos=QPoint(101, 100)))
    tool.canvasReleaseEvent(mouse(qgis_canvas, QEvent.Type.MouseButtonRelease, a, pos=QPoint(101, 100)))
    assert len(dock.controller.kept_curves) == 1


def test_shift_click_on_the_target_draws_the_curve_back_on_the_source(dock, scene, qgis_canvas):
    tp = scene.tie_points[4]
    q = display_point(scene.optical, tp["opt_col"], tp["opt_row"])
    dock.target_tool.canvasReleaseEvent(mouse(dock.canvas, QEvent.Type.MouseButtonRelease, q))  # no Shift: nothing
    assert dock.controller.kept_curves == []
    dock.set_heights(tp["h"] - 10.0, tp["h"] + 10.0, 0.25)  # the truth height is vertex 40
    shift_click(dock, q)
    (curve,) = dock.controller.kept_curves
    assert curve.role is Role.TARGET
    band, _, marker = dock.controller.kept_graphics()[0]
    assert band.scene() is qgis_canvas.scene() and marker.scene() is dock.canvas.scene()
    expected, _ = core_curve(scene.optical, scene.sar, q, heights_of(dock))
    got = vertices(band)
    np.testing.assert_allclose(got, expected, rtol=0, atol=DEG_TOL)  # degrees
    col, row = DisplayMapping.for_raster(scene.sar).to_pixel(got[40, 0], got[40, 1])
    # px: back through the SAR truth pixel, up to the dock's 2-decimal heights (<= 0.005 m, 0.82 SAR px per m,
    # whatever the truth height's decimals); measured 9.1e-5 for this point
    assert np.hypot(col - tp["sar_col"], row - tp["sar_row"]) < 0.01
    # Shift + move previews the back curve live on the source canvas
    dock.target_tool.canvasMoveEvent(mouse(dock.canvas, QEvent.Type.MouseMove, q, Qt.MouseButton.NoButton,
                                           modifiers=Qt.KeyboardModifier.ShiftModifier))
    np.testing.assert_allclose(vertices(dock.controller.live_band(Role.TARGET)), expected, rtol=0, atol=DEG_TOL)
    dock.target_tool.keyPressEvent(QKeyEvent(QEvent.Type.KeyPress, Qt.Key.Key_Escape, Qt.KeyboardModifier.NoModifier))
    assert dock.controller.kept_curves == [] and band.scene() is None


def read_gpkg_table(path, table):
    from osgeo import ogr

    ds = ogr.Open(str(path))
    layer = ds.GetLayerByName(table)
    assert layer is not None, table
    rows = []
    for f in layer:
        g = f.GetGeometryRef()
        rows.append({**f.items(), "_geometry": None if g is None or g.IsEmpty() else np.array(g.GetPoints())})
    return rows, ogr.GeometryTypeToName(layer.GetGeomType())


def test_save_curves_to_a_geopackage(dock, scene, tmp_path, find_leftovers):
    """Before: memory layers (lost on exit) without heights, added at the top of the Layers panel in the
    target's display space.  Now: a GeoPackage the user picks, LineStringZ with Z = height plus a vertex
    table, above the raster the curves lie in."""
    assert dock.save_curves(str(tmp_path / "none.gpkg")) == [] and dock.status_label.property("error") is True
    assert not (tmp_path / "none.gpkg").exists()
    points = [display_point(scene.sar, tp["sar_col"], tp["sar_row"]) for tp in scene.tie_points[:2]]
    for p in points:
        click(dock, p)
    tp = scene.tie_points[5]
    shift_click(dock, display_point(scene.optical, tp["opt_col"], tp["opt_row"]))
    path = tmp_path / "curves.gpkg"
    layers = dock.save_curves(str(path))
    try:
        assert path.exists() and find_leftovers(tmp_path) == []
        assert [layer.name() for layer in layers] == ["Epipolar curves in optical_true", "Epipolar curves in sar_rpc"]
        forward, backward = layers
        assert all(layer.providerType() == "ogr" and layer.source().startswith(str(path)) for layer in layers)
        assert forward.crs().authid() == WGS84 and QgsWkbTypes.hasZ(forward.wkbType())
        assert forward.geometryType() == QgsWkbTypes.GeometryType.LineGeometry
        # in the Layers panel: right above the raster the curves lie in (the target for clicked source points)
        root = QgsProject.instance().layerTreeRoot()
        pairs = ((forward, dock.target_combo.currentLayer()), (backward, dock.source_combo.currentLayer()))
        for layer, raster in pairs:
            node, anchor = root.findLayer(layer.id()), root.findLayer(raster.id())
            siblings = node.parent().children()
            assert node.parent() is anchor.parent() and siblings.index(node) == siblings.index(anchor) - 1
            assert node.itemVisibilityChecked() == anchor.itemVisibilityChecked()
        h_min, h_max, h_step = heights_of(dock)
        lines, kind = read_gpkg_table(path, "curves_in_optical_true")
        assert kind == "3D Line String" and [r["src_id"] for r in lines] == [1, 2]
        assert [f.name() for f in forward.fields()][1:] == list(CURVE_FIELDS)  # after the GeoPackage's fid
        source = DisplayMapping.for_raster(scene.sar)
        for row, p in zip(lines, points):
            col, rw = source.to_pixel(p.x(), p.y())
            assert row["src_col"] == pytest.approx(float(col), abs=1e-9)  # px
            assert row["src_row"] == pytest.approx(float(rw), abs=1e-9)
            assert (row["h_min"], row["h_max"], row["h_step"]) == (h_min, h_max, h_step)
            expected, curves = core_curve(scene.sar, scene.optical, p, (h_min, h_max, h_step))
            np.testing.assert_allclose(row["_geometry"][:, :2], expected, rtol=0, atol=DEG_TOL)  # the target's CRS
            np.testing.assert_allclose(row["_geometry"][:, 2], curves.heights, rtol=0, atol=1e-9)  # Z = height, m
            stats = straightness(curves.col[0], curves.row[0])
            for key in ("lin_rms_px", "lin_max_px", "quad_max_px", "length_px"):
                # the same fit on the same curve in another process and stored as float64: equal up to the
                # fit's summation order (~1e-15 relative); abs 1e-12 px only for a straight curve's zero residual
                assert row[key] == pytest.approx(stats[key], rel=1e-9, abs=1e-12), key
            assert row["n_outside"] == int(np.sum(~curves.inside[0]))
        vertices_rows, kind = read_gpkg_table(path, "vertices_in_optical_true")
        assert kind == "3D Point" and len(vertices_rows) == 2 * curves.heights.size
        first = [r for r in vertices_rows if r["src_id"] == 2]
        _, curves = core_curve(scene.sar, scene.optical, points[1], (h_min, h_max, h_step))
        np.testing.assert_allclose([r["col"] for r in first], curves.col[0], rtol=0, atol=1e-9)  # px
        np.testing.assert_allclose([r["h"] for r in first], curves.heights, rtol=0, atol=1e-9)
        assert [r["vertex"] for r in first] == list(range(curves.heights.size))
        back, _ = read_gpkg_table(path, "curves_in_sar_rpc")
        assert [r["src_id"] for r in back] == [3]
        # saving again replaces the file and the layers read from it
        click(dock, points[0])
        ids = [layer.id() for layer in layers]
        again = dock.save_curves(str(path))
        layers = again
        assert all(QgsProject.instance().mapLayer(i) is None for i in ids)
        assert next(again[0].getFeatures())["src_id"] == 1 and again[0].featureCount() == 3
        assert find_leftovers(tmp_path) == []
    finally:
        remove_layers(layers)


def test_curves_of_display_copies_are_saved_in_the_original_rasters_coordinates(dock, scene, tmp_path):
    """Before: optical pixel-space curves were added to the SAR pixel-space map (no CRS), where they ran past
    the SAR image.  Now they are in the optical raster's own display (EPSG:4326), above that raster's layer,
    outside the display copies' group."""
    copies = dock.make_display_copies()
    tp = scene.tie_points[2]
    click(dock, QgsPointXY(tp["sar_col"], -tp["sar_row"]))
    layers = dock.save_curves(str(tmp_path / "copies"))  # the .gpkg extension is added
    try:
        (layer,) = layers
        assert layer.source().startswith(str(tmp_path / "copies.gpkg")) and layer.crs().authid() == WGS84
        root = QgsProject.instance().layerTreeRoot()
        group = root.findGroup("Display copies (pixel space)")
        assert group.findLayer(layer.id()) is None
        original = next(x for x in QgsProject.instance().mapLayers().values() if x.name() == "optical_true")
        node, anchor = root.findLayer(layer.id()), root.findLayer(original.id())
        assert node.parent() is anchor.parent()
        assert node.parent().children().index(node) == node.parent().children().index(anchor) - 1
        (row,), _ = read_gpkg_table(tmp_path / "copies.gpkg", "curves_in_optical_true")
        expected, _ = core_curve(scene.sar, scene.optical, display_point(scene.sar, tp["sar_col"], tp["sar_row"]),
                                 heights_of(dock))
        ok = np.isfinite(expected[:, 0])  # the optical image's RPC-warped display has no point for some vertices
        np.testing.assert_allclose(row["_geometry"][:, :2], expected[ok], rtol=0, atol=1e-7)  # degrees
        assert original.extent().contains(layer.extent())  # on the optical image, not past the SAR one
        vertices_rows, _ = read_gpkg_table(tmp_path / "copies.gpkg", "vertices_in_optical_true")
        assert len(vertices_rows) == ok.size  # every vertex kept, those without a display point without geometry
        assert [r["_geometry"] is None for r in vertices_rows] == list(~ok)
    finally:
        remove_layers(layers + copies)
        root = QgsProject.instance().layerTreeRoot()
        root.removeChildNode(root.findGroup("Display copies (pixel space)"))


def test_save_asks_for_a_file(dock, scene, tmp_path, monkeypatch):
    from qgis.PyQt.QtWidgets import QFileDialog

    asked = []
    answer = str(tmp_path / "picked.gpkg")
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (asked.append(a) or answer, "GeoPackage"))
    tp = scene.tie_points[0]
    click(dock, display_point(scene.sar, tp["sar_col"], tp["sar_row"]))
    dock.save_button.click()
    assert len(asked) == 1 and (tmp_path / "picked.gpkg").exists()
    saved = [x for x in QgsProject.instance().mapLayers().values() if x.source().startswith(answer)]
    assert len(saved) == 1 and "picked.gpkg" in dock.status_text()
    remove_layers(saved)
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: ("", ""))  # cancelled: nothing happens
    assert dock.save_curves() == []


# --- errors in plain words ---------------------------------------------------------------------------
def test_raster_without_rpc_gives_a_clear_message(dock, scene, layers, qgis_iface):
    bar = qgis_iface.messageBar()
    bar.clear_messages()
    dock.source_combo.setLayer(layers.plain_sar)
    assert dock.status_label.property("error") is True
    assert "carries no RPC" in dock.status_text() and "sar.tif" in dock.status_text()
    assert any("carries no RPC" in m for m in bar.get_messages(Qgis.MessageLevel.Warning))
    hover(dock, QgsPointXY(50, -50))  # no crash, no curve
    click(dock, QgsPointXY(50, -50))
    assert dock.controller.kept_curves == [] and dock.controller.live_band().asGeometry().isEmpty()
    assert "carries no RPC" in dock.status_text()
    assert dock.make_display_copies() == [] and "carries no RPC" in dock.status_text()
    assert not (scene.folder / "sar_pixelspace.vrt").exists()
    bar.clear_messages()


def test_a_sar_raster_with_its_rpc_vrt_beside_it_offers_that_vrt(dock, scene, layers, qgis_iface):
    """sar.tif (no RPC) beside sar.json and sar_rpc.vrt: the advice is the VRT beside it, not sarstereo:attachrpc;
    the button chooses it and the pair works."""
    dock.source_combo.setLayer(layers.plain_sar)
    text = dock.status_text()
    assert "sar.tif carries no RPC" in text and "sar.json" in text and "sar_rpc.vrt" in text
    assert "attachrpc" not in text.lower() and "Attach an RPC" not in text
    assert dock.sar_rpc_button.isVisibleTo(dock) and dock.sar_rpc_button.text() == "Use sar_rpc.vrt"
    layer = dock.open_sar_rpc()
    assert layer is layers.sar and dock.source_combo.currentLayer() is layers.sar
    assert dock.controller.has_pair and not dock.sar_rpc_button.isVisibleTo(dock)
    qgis_iface.messageBar().clear_messages()


def test_a_sar_raster_without_rpc_offers_sar_rpc_generation_filled_in(qgis_iface, qgis_canvas, scene, layers,
                                                                      sarstereo_provider, tmp_path,
                                                                      results_loaded_without_a_layer_tree):
    """The simulator's sar.tif without sar_rpc.vrt beside it: the advice is SAR RPC generation (sarstereo:sarrpc)
    with sar.json, sar.tif and dem.tif filled in; run, its VRT becomes the dock's source and curves work."""
    import shutil

    for name in ("sar.tif", "sar.json", "dem.tif", "optical.tif", "optical_true.vrt"):
        shutil.copy(scene.folder / name, tmp_path / name)
    sar = QgsRasterLayer(str(tmp_path / "sar.tif"), "sar")
    optical = QgsRasterLayer(str(tmp_path / "optical_true.vrt"), "optical")
    QgsProject.instance().addMapLayers([sar, optical])
    made = EpipolarDock(qgis_iface)
    try:
        made.source_combo.setLayer(sar)
        made.target_combo.setLayer(optical)
        text = made.status_text()
        assert made.status_label.property("error") is True
        assert "sar.tif carries no RPC" in text and "sar.json" in text and "SAR RPC generation" in text
        assert "attachrpc" not in text.lower()
        assert made.sar_rpc_button.isVisibleTo(made) and made.sar_rpc_button.text() == "Generate its RPC…"
        assert made.sar_rpc_parameters() == {
            "SAR_METADATA": str(tmp_path / "sar.json"), "SAR_RASTER": str(tmp_path / "sar.tif"),
            "OUTPUT_RPC": str(tmp_path / "sar_sarrpc.txt"), "OUTPUT_RASTER": str(tmp_path / "sar_rpc.vrt"),
            "DEM": str(tmp_path / "dem.tif")}
        layer = made.open_sar_rpc(dialog=False)  # processing.runAndLoadResults with those parameters
        assert layer is not None and Path(layer.source()) == tmp_path / "sar_rpc.vrt"
        assert made.source_combo.currentLayer() is layer and made.controller.has_pair
        assert not made.sar_rpc_button.isVisibleTo(made)
        # the VRT's RPC is the rigorous model's (GDAL's transformer at the simulator's truth tie points)
        from osgeo import gdal

        ds = gdal.Open(str(tmp_path / "sar_rpc.vrt"))
        pts = [[p["lon"], p["lat"], p["h"]] for p in scene.tie_points]
        pix = np.array(gdal.Transformer(ds, None, ["METHOD=RPC"]).TransformPoints(1, pts)[0])
        err = np.hypot(pix[:, 0] - [p["sar_col"] for p in scene.tie_points],
                       pix[:, 1] - [p["sar_row"] for p in scene.tie_points])
        # px: the fit's round-off, as tests/processing/test_simulate_scene.py's sarrpc run (measured 1.5e-9 here);
        # physically negligible bound
        assert err.max() < 1e-6
        ds = None
        assert "sar.tif" not in made.status_text()
    finally:
        made.cleanup()
        made.deleteLater()
        QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
        QgsProject.instance().removeMapLayers([x.id() for x in QgsProject.instance().mapLayers().values()
                                               if Path(x.source()).parent == tmp_path])
        qgis_iface.messageBar().clear_messages()


def test_heights_outside_validity_and_points_outside_the_image(dock, scene):
    tp = scene.tie_points[0]
    inside = display_point(scene.sar, tp["sar_col"], tp["sar_row"])
    dock.set_heights(0.0, 100.0, 1.0)
    hover(dock, inside)
    assert dock.status_label.property("error") is True
    assert "outside the validity of the source image's model" in dock.status_text()
    assert dock.controller.live_band().asGeometry().isEmpty()
    assert dock.use_rpc_heights() and heights_of(dock)[0] > 500
    hover(dock, inside)
    assert not dock.controller.live_band().asGeometry().isEmpty()
    far = display_point(scene.sar, -15.0, 50.0)  # outside the image, inside the RPC's 10 % margin
    hover(dock, far)
    assert dock.status_text().startswith("No curve: pixel (") and "outside the source image" in dock.status_text()
    assert dock.controller.live_band().asGeometry().isEmpty() and not dock.controller.live_band().isVisible()
    dock.h_step_spin.setValue(0.01)
    dock.h_min_spin.setValue(dock.h_max_spin.value() + 5.0)  # an empty range: the message, no exception
    assert "is empty" in dock.status_text() and dock.status_label.property("error") is True


def test_same_layer_twice_is_refused(dock, layers):
    dock.target_combo.setLayer(layers.sar)
    assert "same layer" in dock.status_text()
    hover(dock, QgsPointXY(layers.sar.extent().center()))
    assert dock.controller.live_band().asGeometry().isEmpty()


# --- the plugin --------------------------------------------------------------------------------------------
def test_plugin_action_dock_tool_and_unload(qgis_iface, qgis_canvas, without_sarstereo_provider, layers, scene):
    from qgis.gui import QgsMapToolPan

    import sar_optical_stereo

    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem(WGS84))
    plugin = sar_optical_stereo.classFactory(qgis_iface)
    plugin.initGui()
    action = plugin.epipolar_action
    assert action.text() == "Epipolar curves and tie points" and action.isCheckable() and not action.icon().isNull()
    assert action in plugin.toolbar.actions()
    assert plugin.epipolar_dock is None  # made on first use
    action.trigger()
    dock = plugin.epipolar_dock
    assert action.isChecked() and dock in plugin.docks and dock.source_tool in plugin.map_tools
    assert qgis_canvas.mapTool() is dock.source_tool and not dock.isHidden()
    dock.source_combo.setLayer(layers.sar)
    dock.target_combo.setLayer(layers.optical)
    tp = scene.tie_points[0]
    click(dock, display_point(scene.sar, tp["sar_col"], tp["sar_row"]))
    assert len(dock.controller.kept_curves) == 1
    kept_band, kept_ticks, marker = dock.controller.kept_graphics()[0]
    action.trigger()  # off: the tool goes, the dock and its curves hide
    assert not action.isChecked() and qgis_canvas.mapTool() is not dock.source_tool and dock.isHidden()
    assert not (kept_band.isVisible() or kept_ticks.isVisible() or marker.isVisible())
    action.trigger()  # on again: the kept curve is back
    assert qgis_canvas.mapTool() is dock.source_tool and not dock.isHidden()
    assert kept_band.isVisible() and kept_ticks.isVisible() and marker.isVisible()
    other = QgsMapToolPan(qgis_canvas)
    qgis_canvas.setMapTool(other)  # another tool: the action unchecks, the dock stays
    assert not action.isChecked() and not dock.isHidden()
    action.trigger()
    assert action.isChecked() and qgis_canvas.mapTool() is dock.source_tool
    dock.close()  # the dock's own close button: like the action's off
    assert not action.isChecked() and qgis_canvas.mapTool() is not dock.source_tool and not kept_band.isVisible()
    action.trigger()
    assert action.isChecked() and qgis_canvas.mapTool() is dock.source_tool and kept_band.isVisible()
    items = dock.controller.canvas_items()
    assert len(items) == 9  # 2 live bands, 2 live tick items, a kept band, its ticks, its marker, 2 numbers
    plugin.unload()
    assert qgis_canvas.mapTool() is None
    assert all(item.scene() is None for item in items)
    assert plugin.docks == [] and plugin.map_tools == [] and plugin.epipolar_dock is None
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    for obj in (dock, action):
        with pytest.raises(RuntimeError):  # the C++ objects were deleted
            obj.objectName()


# --- the dock's defaults: the SAR image is the source ------------------------------------------------------
def test_the_dock_opens_with_the_sar_image_as_source(qgis_iface, layers):
    """Before: the combo boxes' first layers (alphabetical: optical_true as source, optical_utm as target)."""
    dock = EpipolarDock(qgis_iface)
    try:
        assert dock.source_combo.currentLayer() is layers.sar  # SAR with a sensor model, not sar_without_rpc
        assert dock.target_combo.currentLayer() in (layers.optical, layers.optical_utm)
        assert dock.controller.has_pair and dock.status_label.property("error") is False
    finally:
        dock.cleanup()


def test_layers_added_later_fill_in_the_default_pair(qgis_iface, layers, scene):
    dock = EpipolarDock(qgis_iface)
    extra = []
    try:
        for combo in (dock.source_combo, dock.target_combo):  # an unusable pair, as with a single raster
            combo.setLayer(layers.plain_sar)
        assert not dock.controller.has_pair
        extra.append(QgsRasterLayer(str(scene.sar), "sar_added_later"))
        QgsProject.instance().addMapLayer(extra[-1])
        assert dock.controller.has_pair and dock.source_combo.currentLayer() in (layers.sar, extra[0])
        assert dock.target_combo.currentLayer() in (layers.optical, layers.optical_utm)
        dock.source_combo.activated.emit(0)  # the user chooses: later layers change nothing
        dock.source_combo.setLayer(layers.plain_sar)
        extra.append(QgsRasterLayer(str(scene.optical), "optical_added_later"))
        QgsProject.instance().addMapLayer(extra[-1])
        assert dock.source_combo.currentLayer() is layers.plain_sar
    finally:
        dock.cleanup()
        remove_layers(extra)


# --- SAR amplitude shown with a percentile stretch ------------------------------------------------------------
def render(layer, size=200) -> list:
    """The layer rendered alone over a red background: the colours of every other pixel."""
    from qgis.core import QgsMapRendererSequentialJob, QgsMapSettings
    from qgis.PyQt.QtCore import QSize
    from qgis.PyQt.QtGui import QColor

    settings = QgsMapSettings()
    settings.setLayers([layer])
    settings.setDestinationCrs(layer.crs())
    settings.setExtent(layer.extent())
    settings.setOutputSize(QSize(size, size))
    settings.setBackgroundColor(QColor(255, 0, 0))
    job = QgsMapRendererSequentialJob(settings)
    job.start()
    job.waitForFinished()
    image = job.renderedImage()
    return [QColor(image.pixel(x, y)) for x in range(0, size, 2) for y in range(0, size, 2)]


def render_grey(layer) -> np.ndarray:
    """Grey levels 0..255 of the layer's rendered pixels, without the background (red) and without pure black
    (where QGIS's warped view around an RPC raster's footprint shows 0 as black)."""
    return np.array([c.green() for c in render(layer) if not (c.red() == 255 and c.green() == 0)
                     and c.rgb() != 0xFF000000])


def background_share(layer) -> float:
    """The share of a rendering of the layer where the (red) background shows through."""
    colours = render(layer)
    return sum(c.red() == 255 and c.green() == 0 for c in colours) / len(colours)


def test_sar_layers_the_dock_shows_get_a_percentile_stretch(qgis_iface, scene, layers, copy_folder):
    """Before: QGIS's min/max stretch of the linear amplitude (median grey 16 of 255: nearly black).
    Now the 2-98 % stretch of core.io.stretch (median grey 74); the optical image keeps its style."""
    from qgis.core import QgsRasterMinMaxOrigin

    sar = QgsRasterLayer(str(scene.sar), "sar_fresh")
    optical = QgsRasterLayer(str(scene.optical), "optical_fresh")
    QgsProject.instance().addMapLayers([sar, optical])
    optical_style = (optical.renderer().contrastEnhancement().minimumValue(),
                     optical.renderer().contrastEnhancement().maximumValue())
    before = float(np.median(render_grey(sar)))
    before_background = background_share(sar)
    dock = EpipolarDock(qgis_iface)
    copies = []
    try:
        dock.source_combo.setLayer(sar)
        dock.target_combo.setLayer(optical)
        expected = amplitude_stretch(scene.sar, low_percent=2, high_percent=98)
        enhancement = sar.renderer().contrastEnhancement()
        assert (enhancement.minimumValue(), enhancement.maximumValue()) == pytest.approx((expected.low, expected.high),
                                                                                         rel=1e-6)
        assert sar.renderer().minMaxOrigin().limits() == QgsRasterMinMaxOrigin.Limits.None_  # kept, not recomputed
        assert "2-98 %" in sar.customProperty(STRETCH_PROPERTY)
        after = float(np.median(render_grey(sar)))
        print(f"median grey of the SAR image: QGIS min/max {before:.0f}, 2-98 % stretch {after:.0f}")
        assert before < 30 and after > 60
        # 0 (no echo: QGIS's warped view fills around the footprint with it) is transparent, no longer black
        assert [(r.min(), r.max()) for r in sar.dataProvider().userNoDataValues(1)] == [(0.0, 0.0)]
        # the background shows through 0.62 of the rendering (QGIS 3.22 and 3.40); a fresh layer showed it through
        # 0.43 on 3.22 (the fill around the footprint black) and 0.61 on 3.40 (GDAL 3.10's warped view already
        # leaves it transparent)
        after_background = background_share(sar)
        assert after_background >= before_background and after_background > 0.55
        assert optical.customProperty(STRETCH_PROPERTY) is None
        assert (optical.renderer().contrastEnhancement().minimumValue(),
                optical.renderer().contrastEnhancement().maximumValue()) == optical_style
        # the display copy of the SAR image is stretched too, the optical one keeps the original's style
        copies = dock.make_display_copies()
        copy_min = copies[0].renderer().contrastEnhancement().minimumValue()
        assert copy_min == pytest.approx(expected.low, rel=1e-6) and copies[0].customProperty(STRETCH_PROPERTY)
        assert copies[1].customProperty(STRETCH_PROPERTY) is None
        # set once: a style the user chooses afterwards stays
        enhancement = sar.renderer().contrastEnhancement()
        enhancement.setMaximumValue(123.0)
        dock.source_combo.setLayer(sar)
        dock.target_combo.setLayer(layers.optical)
        assert sar.renderer().contrastEnhancement().maximumValue() == 123.0
    finally:
        dock.cleanup()
        remove_layers([sar, optical] + copies)


@pytest.fixture(scope="module")
def complex_sar(scene):
    """The simulator's SAR amplitude as complex (CFloat32) pixels with a random phase, with its RPC (a VRT)."""
    from osgeo import gdal

    amp, _, _ = read_raster(scene.plain_sar)
    phase = np.random.default_rng(5).uniform(-np.pi, np.pi, amp.shape)
    path = scene.folder / "sar_slc.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), amp.shape[1], amp.shape[0], 1, gdal.GDT_CFloat32)
    ds.GetRasterBand(1).WriteArray((amp * np.exp(1j * phase)).astype(np.complex64))
    ds = None
    return write_rpc_vrt(path, read_raster_rpc(scene.sar), scene.folder / "sar_slc_rpc.vrt")


def test_complex_sar_display_copies_show_the_amplitude(qgis_iface, scene, layers, complex_sar, copy_folder):
    """QGIS 3.22 draws no pixel of a complex raster; its display copy reads the amplitude (GDAL's derived
    AMPLITUDE band), stretched, and gives the same curves."""
    slc = QgsRasterLayer(str(complex_sar), "slc")
    QgsProject.instance().addMapLayer(slc)
    qgis_iface.messageBar().clear_messages()
    dock = EpipolarDock(qgis_iface)
    copies = []
    try:
        dock.source_combo.setLayer(slc)
        dock.target_combo.setLayer(layers.optical)
        assert render_grey(slc).size == 0  # nothing drawn
        assert any("complex pixels" in m for m in qgis_iface.messageBar().get_messages(Qgis.MessageLevel.Info))
        copies = dock.make_display_copies()
        assert Path(gdal_source(copies[0])).name.endswith("_amplitude_pixelspace.vrt")
        # real: the modulus
        assert copies[0].dataProvider().dataType(1) in (Qgis.DataType.Float32, Qgis.DataType.Float64)
        expected = amplitude_stretch(scene.plain_sar)
        assert copies[0].renderer().contrastEnhancement().maximumValue() == pytest.approx(expected.high, rel=1e-5)
        assert float(np.median(render_grey(copies[0]))) > 60
        tp = scene.tie_points[2]
        hover(dock, QgsPointXY(tp["sar_col"], -tp["sar_row"]))
        expected_curve, _ = core_curve(scene.sar, scene.optical, display_point(scene.sar, tp["sar_col"],
                                                                                 tp["sar_row"]), heights_of(dock))
        got = vertices(dock.controller.live_band())
        col, row = DisplayMapping.for_raster(gdal_source(copies[1])).to_pixel(got[:, 0], got[:, 1])
        ok = np.isfinite(expected_curve[:, 0])
        x, y = DisplayMapping.for_raster(scene.optical).to_display(col, row)
        np.testing.assert_allclose(np.column_stack([x, y])[ok], expected_curve[ok], rtol=0, atol=1e-7)  # degrees
    finally:
        dock.cleanup()
        remove_layers([slc] + copies)
        root = QgsProject.instance().layerTreeRoot()
        group = root.findGroup("Display copies (pixel space)")
        if group is not None:
            root.removeChildNode(group)


# --- one sensor-model interface: any raster GDAL opens, the common height range from core ------------------------
def test_a_raster_inside_a_zip_is_read_through_its_vsi_name(dock, scene):
    """Before: the layer's path lost its /vsizip/ prefix, and GDAL could not open the zip as a raster."""
    archive = scene.folder / "optical.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.write(scene.folder / "optical.tif", "optical.tif")
        zf.write(scene.optical, "optical_true.vrt")
    zipped = QgsRasterLayer(f"/vsizip/{archive}/optical_true.vrt", "optical_zipped")
    assert zipped.isValid()
    QgsProject.instance().addMapLayer(zipped)
    try:
        assert gdal_source(zipped) == f"/vsizip/{archive}/optical_true.vrt"
        dock.target_combo.setLayer(zipped)
        assert dock.controller.has_pair, dock.status_text()
        tp = scene.tie_points[0]
        point = display_point(scene.sar, tp["sar_col"], tp["sar_row"])
        hover(dock, point)
        expected, _ = core_curve(scene.sar, scene.optical, point, heights_of(dock))
        np.testing.assert_allclose(vertices(dock.controller.live_band()), expected, rtol=0, atol=DEG_TOL)
    finally:
        remove_layers([zipped])


def test_models_without_a_common_height_say_so(dock, scene):
    """The common height range is core.sensor.common_height_range's (one rule for the tool and the algorithm)."""
    rpc = read_raster_rpc(scene.optical)
    far = write_rpc_vrt(scene.folder / "optical.tif", rpc.copy(height_off=rpc.height_off + 5000.0),
                        scene.folder / "optical_high.vrt")
    layer = QgsRasterLayer(str(far), "optical_high")
    QgsProject.instance().addMapLayer(layer)
    try:
        dock.target_combo.setLayer(layer)
        assert dock.status_label.property("error") is True
        assert "have no height in common" in dock.status_text(), dock.status_text()
    finally:
        remove_layers([layer])


@pytest.fixture(scope="module")
def s1_pair(s1_measurement, tmp_path_factory):
    """A Sentinel-1 SLC measurement raster as real products are (full size, CInt16, the annotation's grid as
    GCPs) with the RPC of its rigorous model as a _RPC.TXT sidecar, and an optical image over it (sparse,
    with an RPC fitted to a rigorous pushbroom camera), as in tests/processing/test_s1_rasters.py."""
    from osgeo import gdal

    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.rpc.io import write_rpc_txt
    from sar_optical_stereo.core.sar import read_sentinel1_product
    from sar_optical_stereo.core.simulation.sensors import build_pushbroom

    safe, raster = s1_measurement("SLC")
    geom = read_sentinel1_product(safe).geometry
    folder = tmp_path_factory.mktemp("s1-live")
    sar = folder / raster.name
    sar.symlink_to(raster)
    write_rpc_txt(fit_rpc_to_model(geom, -50.0, 2500.0)[0], folder / (sar.stem + "_RPC.TXT"))
    w, h = geom.image_size
    lon, lat = geom.localise(np.array([0.45 * w, 0.55 * w]), np.array([0.45 * h, 0.55 * h]), 300.0)
    bounds = (np.array([lon.min(), lon.max(), lon.min(), lon.max()]),
              np.array([lat.min(), lat.min(), lat.max(), lat.max()]), np.full(4, 300.0))
    camera = build_pushbroom((float(lon.mean()), float(lat.mean()), 300.0), bounds, gsd_m=4.0)
    optical = folder / "optical.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(optical), *camera.image_size, 1, gdal.GDT_UInt16, ["SPARSE_OK=TRUE"])
    ds.SetMetadata(fit_rpc_to_model(camera, -50.0, 2500.0)[0].to_gdal_metadata(), "RPC")
    ds = None
    return SimpleNamespace(sar=sar, optical=optical, size=(w, h))


def test_a_sentinel1_raster_with_gcps_and_an_rpc_works_in_the_live_tool(qgis_iface, qgis_canvas, s1_pair):
    """QGIS shows the measurement raster through its GCPs (EPSG:4326 warped view); the tool reads the file's
    own size and RPC and converts points through the same GCP polynomial: hover and click give the core curve."""
    from osgeo import gdal

    sar = QgsRasterLayer(str(s1_pair.sar), "s1_slc")
    optical = QgsRasterLayer(str(s1_pair.optical), "optical_over_s1")
    assert sar.isValid() and optical.isValid() and gdal.Open(str(s1_pair.sar)).GetGCPCount() == 945
    assert DisplayMapping.for_raster(s1_pair.sar).kind == "gcp" and sar.crs().authid() == WGS84
    QgsProject.instance().addMapLayers([sar, optical])
    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem(WGS84))
    dock = EpipolarDock(qgis_iface)
    try:
        # complex pixels: the SAR image is the default source
        assert dock.source_combo.currentLayer() is sar and dock.target_combo.currentLayer() is optical
        assert dock.controller.has_pair, dock.status_text()
        h_min, h_max, h_step = heights_of(dock)
        assert (h_min, h_max) == (-50.0, 2500.0)  # core.sensor.common_height_range of the two RPCs
        dock.activate_tool()
        w, h = s1_pair.size
        point = display_point(s1_pair.sar, 0.5 * w, 0.5 * h)
        hover(dock, point)
        assert dock.status_label.property("error") is False, dock.status_text()
        expected, curves = core_curve(s1_pair.sar, s1_pair.optical, point, (h_min, h_max, h_step))
        np.testing.assert_allclose(vertices(dock.controller.live_band()), expected, rtol=0, atol=DEG_TOL)  # degrees
        col, row = DisplayMapping.for_raster(s1_pair.sar).to_pixel(point.x(), point.y())
        # px: GDAL's GCP polynomials (pixel -> ground and back are fitted apart) agree to a pixel, measured 0.77 px
        assert np.hypot(col - 0.5 * w, row - 0.5 * h) < 1.5
        assert curves.inside[0].all() and np.ptp(curves.col[0]) > 50  # a real curve inside the optical image
        click(dock, point)
        (kept,) = dock.controller.kept_curves
        assert kept.col == pytest.approx(float(col), abs=1e-9) and kept.heights.size == curves.heights.size
    finally:
        dock.cleanup()
        remove_layers([sar, optical])
