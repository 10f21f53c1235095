"""The interactive epipolar tool (dock, map tools, controller) in QGIS, on the simulator's small scene.

Mouse events are built as segment-reshape's tests do (``event.mapPoint`` overridden);
every drawn curve is compared vertex by vertex with the curve ``core`` computes and
``DisplayMapping`` converts, independently of the controller.
"""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pyproj
import pytest
from qgis.core import Qgis, QgsCoordinateReferenceSystem, QgsPointXY, QgsProject, QgsRasterLayer
from qgis.gui import QgsMapMouseEvent
from qgis.PyQt.QtCore import QCoreApplication, QEvent, QPoint, Qt
from qgis.PyQt.QtGui import QKeyEvent

from sar_optical_stereo.core.epipolar import compute_epipolar_curves, straightness
from sar_optical_stereo.core.io.display import DisplayMapping
from sar_optical_stereo.core.io.raster import read_raster, write_geotiff
from sar_optical_stereo.core.rpc.io import read_raster_rpc, write_rpc_vrt
from sar_optical_stereo.plugin.epipolar.controller import CURVE_FIELDS, SENSOR_PROPERTY
from sar_optical_stereo.plugin.epipolar.dock import EpipolarDock
from sar_optical_stereo.plugin.epipolar.map_tool import Role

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
    dock.activate_tool()
    yield dock
    dock.cleanup()
    dock.deleteLater()
    QCoreApplication.sendPostedEvents(None, QEvent.DeferredDelete)


# --- helpers -------------------------------------------------------------------------------
def mouse(canvas, kind, point, button=Qt.LeftButton, buttons=Qt.NoButton, modifiers=Qt.NoModifier, pos=None):
    event = QgsMapMouseEvent(canvas, kind, pos or QPoint(0, 0), button, buttons, modifiers)
    event.mapPoint = lambda: QgsPointXY(point)
    return event


def hover(dock, point):
    dock.source_tool.canvasMoveEvent(mouse(dock.main_canvas, QEvent.MouseMove, point, Qt.NoButton))


def click(dock, point):
    dock.source_tool.canvasPressEvent(mouse(dock.main_canvas, QEvent.MouseButtonPress, point))
    dock.source_tool.canvasReleaseEvent(mouse(dock.main_canvas, QEvent.MouseButtonRelease, point))


def shift_click(dock, point):
    tool, canvas = dock.target_tool, dock.canvas
    tool.canvasPressEvent(mouse(canvas, QEvent.MouseButtonPress, point, modifiers=Qt.ShiftModifier))
    tool.canvasReleaseEvent(mouse(canvas, QEvent.MouseButtonRelease, point, modifiers=Qt.ShiftModifier))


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
    # ticks at round heights lie on the curve (they are curve vertices here: 1 m step), labels on some
    ticks = dock.controller.live_ticks(Role.SOURCE).ticks
    tick_heights = [t.height_m for t in ticks]
    assert tick_heights == [h for h in range(int(np.ceil(h_min / 10)) * 10, int(h_max) + 1, 10)]
    for tick in ticks:
        i = int(np.argmin(np.abs(curves.heights - tick.height_m)))
        np.testing.assert_allclose([tick.point.x(), tick.point.y()], expected[i], rtol=0, atol=DEG_TOL)
    labels = dock.controller.live_ticks(Role.SOURCE).labels()
    assert 3 <= len(labels) <= 6 and all(text.endswith(" m") for text in labels)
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


def test_pixel_space_display_copies(dock, scene, qgis_canvas):
    copies = dock.make_display_copies()
    assert [c.name() for c in copies] == ["sar_rpc (pixel space)", "optical_true (pixel space)"]
    assert dock.source_combo.currentLayer() is copies[0] and dock.target_combo.currentLayer() is copies[1]
    src_copy, tgt_copy = (scene.folder / "sar_rpc_pixelspace.vrt", scene.folder / "optical_true_pixelspace.vrt")
    assert src_copy.exists() and tgt_copy.exists()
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
    np.testing.assert_allclose(expected, np.column_stack([curves.col[0], -curves.row[0]]), atol=1e-12)
    np.testing.assert_allclose(vertices(dock.controller.live_band()), expected, rtol=0, atol=PX_TOL)  # px
    # a second press reuses the copies instead of stacking new layers
    count = len(QgsProject.instance().mapLayers())
    assert dock.make_display_copies() == copies and len(QgsProject.instance().mapLayers()) == count
    QgsProject.instance().removeMapLayers([c.id() for c in copies])
    QgsProject.instance().layerTreeRoot().removeChildNode(group)


def test_display_copies_go_to_the_qgis_temp_folder_when_the_raster_folder_is_read_only(dock, scene, monkeypatch):
    import os

    from qgis.core import QgsProcessingUtils

    from sar_optical_stereo.plugin.epipolar.controller import layer_path

    access = os.access
    read_only = str(scene.folder.resolve())
    monkeypatch.setattr(os, "access", lambda path, mode, **kw: not str(path).startswith(read_only)
                        and access(path, mode, **kw))
    copies = dock.make_display_copies()
    try:
        assert len(copies) == 2
        temp = QgsProcessingUtils.tempFolder()
        assert all(layer_path(c).startswith(temp) and layer_path(c).endswith("_pixelspace.vrt") for c in copies)
        assert dock.controller.set_layers(*copies)  # usable: the RPCs come from the originals
    finally:
        QgsProject.instance().removeMapLayers([c.id() for c in copies])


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
    assert max(errors) < 0.01, errors  # px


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
    dock.source_tool.keyPressEvent(QKeyEvent(QEvent.KeyPress, Qt.Key_Escape, Qt.NoModifier))
    assert dock.controller.kept_curves == [] and dock.controller.kept_graphics() == []
    live = dock.controller.live_band()
    assert live.asGeometry().isEmpty() and not live.isVisible()
    assert not dock.controller.live_ticks().isVisible()
    removed = [i for i in items if i is not live and i is not dock.controller.live_ticks()
               and i is not dock.controller.live_band(Role.TARGET) and i is not dock.controller.live_ticks(Role.TARGET)]
    assert len(removed) == 6 and all(item.scene() is None for item in removed)
    assert kept_signal == [1, 2, 0] and not dock.save_button.isEnabled()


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


@pytest.mark.parametrize("span, ticks, labels", [(86.0, 10.0, 20.0), (125.0, 20.0, 40.0), (8.0, 1.0, 2.0),
                                                 (300.0, 50.0, 100.0), (2550.0, 500.0, 1000.0), (0.5, 0.1, 0.1)])
def test_round_tick_and_label_steps(span, ticks, labels):
    from sar_optical_stereo.plugin.epipolar.controller import label_step, nice_step

    assert nice_step(span, 10) == ticks and label_step(span, ticks) == pytest.approx(labels)


def test_drag_pans_instead_of_keeping(dock, scene, qgis_canvas):
    a = display_point(scene.sar, scene.tie_points[0]["sar_col"], scene.tie_points[0]["sar_row"])
    tool = dock.source_tool
    tool.canvasPressEvent(mouse(qgis_canvas, QEvent.MouseButtonPress, a, pos=QPoint(100, 100)))
    tool.canvasMoveEvent(mouse(qgis_canvas, QEvent.MouseMove, a, Qt.NoButton, Qt.LeftButton, pos=QPoint(160, 130)))
    tool.canvasReleaseEvent(mouse(qgis_canvas, QEvent.MouseButtonRelease, a, pos=QPoint(160, 130)))
    assert dock.controller.kept_curves == []
    # a shaky click (1 px) is still a click
    tool.canvasPressEvent(mouse(qgis_canvas, QEvent.MouseButtonPress, a, pos=QPoint(100, 100)))
    tool.canvasMoveEvent(mouse(qgis_canvas, QEvent.MouseMove, a, Qt.NoButton, Qt.LeftButton, pos=QPoint(101, 100)))
    tool.canvasReleaseEvent(mouse(qgis_canvas, QEvent.MouseButtonRelease, a, pos=QPoint(101, 100)))
    assert len(dock.controller.kept_curves) == 1


def test_shift_click_on_the_target_draws_the_curve_back_on_the_source(dock, scene, qgis_canvas):
    tp = scene.tie_points[4]
    q = display_point(scene.optical, tp["opt_col"], tp["opt_row"])
    dock.target_tool.canvasReleaseEvent(mouse(dock.canvas, QEvent.MouseButtonRelease, q))  # no Shift: nothing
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
    assert np.hypot(col - tp["sar_col"], row - tp["sar_row"]) < 0.01  # px: back through the SAR truth pixel
    # Shift + move previews the back curve live on the source canvas
    dock.target_tool.canvasMoveEvent(mouse(dock.canvas, QEvent.MouseMove, q, Qt.NoButton,
                                           modifiers=Qt.ShiftModifier))
    np.testing.assert_allclose(vertices(dock.controller.live_band(Role.TARGET)), expected, rtol=0, atol=DEG_TOL)
    dock.target_tool.keyPressEvent(QKeyEvent(QEvent.KeyPress, Qt.Key_Escape, Qt.NoModifier))
    assert dock.controller.kept_curves == [] and band.scene() is None


def test_save_curves_to_layer(dock, scene):
    assert dock.save_curves() == [] and dock.status_label.property("error") is True
    points = [display_point(scene.sar, tp["sar_col"], tp["sar_row"]) for tp in scene.tie_points[:2]]
    for p in points:
        click(dock, p)
    tp = scene.tie_points[5]
    shift_click(dock, display_point(scene.optical, tp["opt_col"], tp["opt_row"]))
    layers = dock.save_curves()
    try:
        assert [layer.name() for layer in layers] == ["Epipolar curves in optical_true", "Epipolar curves in sar_rpc"]
        forward, backward = layers
        assert all(QgsProject.instance().mapLayer(layer.id()) is layer for layer in layers)
        assert forward.crs().authid() == WGS84 and forward.geometryType() == 1  # line
        assert [f.name() for f in forward.fields()] == list(CURVE_FIELDS)
        features = list(forward.getFeatures())
        assert [f["src_id"] for f in features] == [1, 2] and backward.featureCount() == 1
        assert next(backward.getFeatures())["src_id"] == 3
        h_min, h_max, h_step = heights_of(dock)
        source = DisplayMapping.for_raster(scene.sar)
        for feature, p in zip(features, points):
            col, row = source.to_pixel(p.x(), p.y())
            assert feature["src_col"] == pytest.approx(float(col), abs=1e-9)  # px
            assert feature["src_row"] == pytest.approx(float(row), abs=1e-9)
            assert (feature["h_min"], feature["h_max"], feature["h_step"]) == (h_min, h_max, h_step)
            expected, curves = core_curve(scene.sar, scene.optical, p, (h_min, h_max, h_step))
            geometry = np.array([[q.x(), q.y()] for q in feature.geometry().asPolyline()])
            np.testing.assert_allclose(geometry, expected, rtol=0, atol=DEG_TOL)  # the target's display CRS
            stats = straightness(curves.col[0], curves.row[0])
            for key in ("lin_rms_px", "lin_max_px", "quad_max_px", "length_px"):
                assert feature[key] == pytest.approx(stats[key], rel=1e-9, abs=1e-12), key
            assert feature["length_px"] > 50
    finally:
        QgsProject.instance().removeMapLayers([layer.id() for layer in layers])


# --- errors in plain words ---------------------------------------------------------------------------
def test_raster_without_rpc_gives_a_clear_message(dock, scene, layers, qgis_iface):
    bar = qgis_iface.messageBar()
    bar.clear_messages()
    dock.source_combo.setLayer(layers.plain_sar)
    assert dock.status_label.property("error") is True
    assert "carries no RPC" in dock.status_text() and "sar.tif" in dock.status_text()
    assert any("carries no RPC" in m for m in bar.get_messages(Qgis.Warning))
    hover(dock, QgsPointXY(50, -50))  # no crash, no curve
    click(dock, QgsPointXY(50, -50))
    assert dock.controller.kept_curves == [] and dock.controller.live_band().asGeometry().isEmpty()
    assert "carries no RPC" in dock.status_text()
    assert dock.make_display_copies() == [] and "carries no RPC" in dock.status_text()
    assert not (scene.folder / "sar_pixelspace.vrt").exists()
    bar.clear_messages()


def test_heights_outside_validity_and_points_outside_the_image(dock, scene):
    tp = scene.tie_points[0]
    inside = display_point(scene.sar, tp["sar_col"], tp["sar_row"])
    dock.set_heights(0.0, 100.0, 1.0)
    hover(dock, inside)
    assert dock.status_label.property("error") is True
    assert "outside the RPC's validity" in dock.status_text()
    assert dock.controller.live_band().asGeometry().isEmpty()
    assert dock.use_rpc_heights() and heights_of(dock)[0] > 500
    hover(dock, inside)
    assert not dock.controller.live_band().asGeometry().isEmpty()
    far = display_point(scene.sar, -400.0, 50.0)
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
    assert action.text() == "Epipolar curves" and action.isCheckable() and not action.icon().isNull()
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
    assert len(items) == 7  # 2 live bands, 2 live tick items, a kept band, its ticks, its marker
    plugin.unload()
    assert qgis_canvas.mapTool() is None
    assert all(item.scene() is None for item in items)
    assert plugin.docks == [] and plugin.map_tools == [] and plugin.epipolar_dock is None
    QCoreApplication.sendPostedEvents(None, QEvent.DeferredDelete)
    for obj in (dock, action):
        with pytest.raises(RuntimeError):  # the C++ objects were deleted
            obj.objectName()
