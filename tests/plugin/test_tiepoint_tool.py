"""The tie-point tool of the epipolar dock in QGIS, on the simulator's small scene.

Clicks and keys are synthesised as in test_epipolar_tool.py (segment-reshape's way: map-tool events with
``mapPoint`` overridden; keys through ``QTest`` into the canvases and the table).  Every suggestion is compared
with ``core.matching.conjugate.suggest_conjugate`` called directly on the whole images, every adjustment with
``core.adjustment.adjust`` on the same points, and the GeoPackage is read back with sqlite3 (a connection of its
own, as after a crash of QGIS) after every change.

The scene: sar_rpc.vrt (the SAR image with the RPC fitted to its rigorous model, the reference) and optical.tif
(the optical image with the delivered RPC, biased by truth.json's bias: 3.2, -2.1 px), both in QGIS's RPC-warped
view on an EPSG:4326 map.

Accepted and hand-placed points have no height (h NaN, NULL on disk) but their curve height as h_curve: the
adjustment takes a point's own h (typed into the table, or loaded), else the DEM chosen in the panel (the scene's
dem.tif, EGM96), else the panel's constant height.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import sqlite3
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from qgis.core import QgsCoordinateReferenceSystem, QgsPointXY, QgsProject, QgsRasterLayer
from qgis.gui import QgsMapMouseEvent
from qgis.PyQt.QtCore import QCoreApplication, QEvent, QPoint, Qt
from qgis.PyQt.QtTest import QTest
from qgis.PyQt.QtWidgets import QApplication

from sar_optical_stereo.core.adjustment import TiePoints, adjust
from sar_optical_stereo.core.epipolar import compute_epipolar_curves
from sar_optical_stereo.core.io.dem import Dem
from sar_optical_stereo.core.io.display import DisplayMapping
from sar_optical_stereo.core.io.raster import read_raster
from sar_optical_stereo.core.matching.conjugate import suggest_conjugate
from sar_optical_stereo.core.rpc.io import read_raster_rpc
from sar_optical_stereo.plugin.epipolar import dock as dock_module
from sar_optical_stereo.plugin.epipolar.dock import EpipolarDock
from sar_optical_stereo.plugin.epipolar.map_tool import Role
from sar_optical_stereo.plugin.tiepoints.canvas_items import STATE_COLOURS
from sar_optical_stereo.plugin.tiepoints.controller import height_on_curve
from sar_optical_stereo.plugin.tiepoints.panel import COLUMN, HEIGHT_SOURCE_ROLE
from sar_optical_stereo.plugin.tiepoints.store import read_tie_points

WGS84 = "EPSG:4326"
DEG_TOL = 1e-9  # degrees: curve vertices on the EPSG:4326 canvases
PX_TOL = 1e-6  # px: the GUI's numbers against core's


# --- the scene ------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def scene(small_scene_folder, tmp_path_factory):
    folder = tmp_path_factory.mktemp("tiepoints") / "scene"
    shutil.copytree(small_scene_folder, folder)
    truth = json.loads((folder / "truth.json").read_text())
    return SimpleNamespace(folder=folder, sar=folder / "sar_rpc.vrt", optical=folder / "optical.tif",
                           csv=folder / "tiepoints.csv", dem=folder / "dem.tif", truth=truth, bias=truth["bias"],
                           good=[p for p in truth["tie_points"] if not p["blunder"]],
                           blunders=[p for p in truth["tie_points"] if p["blunder"]])


@pytest.fixture(scope="module")
def images(scene):
    """The two images as arrays and their sensor models (for the direct core calls)."""
    sar, _, _ = read_raster(scene.sar)
    optical, _, _ = read_raster(scene.optical)
    return SimpleNamespace(sar=np.asarray(sar, np.float64), optical=np.asarray(optical, np.float64),
                           sar_rpc=read_raster_rpc(scene.sar), optical_rpc=read_raster_rpc(scene.optical))


@pytest.fixture(scope="module")
def layers(scene, qgis_app):
    made = SimpleNamespace(sar=QgsRasterLayer(str(scene.sar), "sar_rpc"),
                           optical=QgsRasterLayer(str(scene.optical), "optical"))
    assert made.sar.isValid() and made.optical.isValid()
    QgsProject.instance().addMapLayers([made.sar, made.optical])
    yield made
    ids = [made.sar.id(), made.optical.id()]
    QgsProject.instance().removeMapLayers([i for i in ids if QgsProject.instance().mapLayer(i) is not None])


#: the file names of a DEM beside the images the dock takes by default (before no_default_dem empties them)
DEFAULT_DEM_STEMS = dock_module._DEM_STEMS


@pytest.fixture(autouse=True)
def no_default_dem(monkeypatch):
    """These tests choose the heights of the points without h themselves: no dem.tif beside the images is taken
    by default (test_a_dem_beside_the_images_is_taken_by_default is the default's)."""
    monkeypatch.setattr(dock_module, "_DEM_STEMS", ())


def make_dock(qgis_iface, qgis_canvas, layers):
    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem(WGS84))
    qgis_canvas.setExtent(layers.sar.extent())
    dock = EpipolarDock(qgis_iface)
    dock.set_mode(dock_module.MODE_TIE_POINTS)
    dock.source_combo.setLayer(layers.sar)
    dock.target_combo.setLayer(layers.optical)
    dock.canvas.setExtent(layers.optical.extent())
    dock.activate_tool()
    return dock


def close_dock(dock):
    dock.cleanup()
    dock.deleteLater()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)


@pytest.fixture
def dock(qgis_iface, qgis_canvas, layers):
    made = make_dock(qgis_iface, qgis_canvas, layers)
    yield made
    close_dock(made)


# --- helpers -----------------------------------------------------------------------------------------
def mouse(canvas, kind, point, button=Qt.MouseButton.LeftButton, buttons=Qt.MouseButton.NoButton,
          modifiers=Qt.KeyboardModifier.NoModifier):
    event = QgsMapMouseEvent(canvas, kind, QPoint(0, 0), button, buttons, modifiers)
    event.mapPoint = lambda: QgsPointXY(point)
    return event


def click_source(dock, point, wait=True):
    """A click in the SAR image on the main map; then (``wait``) the event loop runs until the suggestion, made
    on the worker thread, has arrived."""
    dock.source_tool.canvasPressEvent(mouse(dock.main_canvas, QEvent.Type.MouseButtonPress, point))
    dock.source_tool.canvasReleaseEvent(mouse(dock.main_canvas, QEvent.Type.MouseButtonRelease, point))
    if wait:
        wait_for_suggestion(dock)


def wait_for_suggestion(dock, timeout_s: float = 60.0):
    import time

    started = time.perf_counter()
    while dock.tiepoints.suggester.busy:
        assert time.perf_counter() - started < timeout_s, "no suggestion within the timeout"
        QApplication.processEvents()
        time.sleep(0.002)


def click_target(dock, point, modifiers=Qt.KeyboardModifier.NoModifier):
    """A click in the optical image in the dock's view."""
    tool, canvas = dock.target_tool, dock.canvas
    tool.canvasPressEvent(mouse(canvas, QEvent.Type.MouseButtonPress, point, modifiers=modifiers))
    tool.canvasReleaseEvent(mouse(canvas, QEvent.Type.MouseButtonRelease, point, modifiers=modifiers))


def key(widget, which):
    QTest.keyClick(widget, which)


def sar_point(scene, col, row) -> QgsPointXY:
    x, y = DisplayMapping.for_raster(scene.sar).to_display(col, row)
    return QgsPointXY(float(x), float(y))


def optical_point(scene, col, row) -> QgsPointXY:
    x, y = DisplayMapping.for_raster(scene.optical).to_display(col, row)
    return QgsPointXY(float(x), float(y))


def measure(dock, scene, tp) -> None:
    """Click the truth tie point's SAR pixel and accept the suggestion with Enter."""
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
    key(dock.main_canvas, Qt.Key.Key_Return)


def on_disk(path) -> list[tuple]:
    """The GeoPackage's tie points as another program sees them: (id, enabled, ref_col, ref_row, tgt_col,
    tgt_row, h, h_curve), by id."""
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        return db.execute("SELECT id, enabled, ref_col, ref_row, tgt_col, tgt_row, h, h_curve FROM tie_points "
                          "ORDER BY id").fetchall()


def table_rows(dock) -> list[dict]:
    table = dock.panel.table
    rows = []
    for r in range(table.rowCount()):
        row = {key: table.item(r, c).text() for key, c in COLUMN.items()}
        row["checked"] = table.item(r, COLUMN["enabled"]).checkState() == Qt.CheckState.Checked
        rows.append(row)
    return rows


def shown(value: float, decimals: int) -> str:
    """How the table shows a number (no "-0.00")."""
    return f"{round(value, decimals) + 0.0:.{decimals}f}"


def core_adjustment(images, points, model="shift", dem=None, height=None):
    tp = TiePoints(np.array([str(p.id) for p in points], dtype=object), [p.ref_col for p in points],
                   [p.ref_row for p in points], [p.tgt_col for p in points], [p.tgt_row for p in points],
                   [p.h for p in points], [p.enabled for p in points])
    return adjust(images.sar_rpc, images.optical_rpc, tp, model=model, dem=dem, height=height)


def assert_same_adjustment(gui, direct):
    np.testing.assert_allclose(gui.correction.parameters, direct.correction.parameters, rtol=0, atol=1e-9)
    np.testing.assert_allclose(gui.heights, direct.heights, rtol=0, atol=1e-9)
    assert list(gui.height_sources) == list(direct.height_sources)
    np.testing.assert_array_equal(gui.rejected, direct.rejected)
    np.testing.assert_allclose(gui.dcol, direct.dcol, atol=1e-9)
    np.testing.assert_allclose(gui.drow, direct.drow, atol=1e-9)


def heights_of(dock):
    return dock.h_min_spin.value(), dock.h_max_spin.value(), dock.h_step_spin.value()


def band_vertices(band) -> np.ndarray:
    return np.array([[p.x(), p.y()] for p in band.asGeometry().asPolyline()])


# --- a click, its suggestion, Enter -------------------------------------------------------------------
def test_a_click_suggests_the_conjugate_and_enter_accepts_it(dock, scene, images, artifacts):
    tp = scene.good[0]
    assert dock.tiepoints.store is not None and dock.tiepoints.points == []
    assert "Enter accepts" in dock.status_text()  # the keys are in the status line
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
    pending = dock.tiepoints.pending
    assert pending is not None and pending.id == 1
    np.testing.assert_allclose([pending.ref_col, pending.ref_row], [tp["sar_col"], tp["sar_row"]], atol=1e-6)
    s = pending.suggestion
    assert s is not None, dock.status_text()
    # the same as core on the whole images (the GUI reads windows with GDAL)
    h_min, h_max, _ = heights_of(dock)
    direct = suggest_conjugate(images.sar, images.optical, images.sar_rpc, images.optical_rpc, pending.ref_col,
                               pending.ref_row, h_min, h_max, window=41, margin_px=6.0, method="mi")
    np.testing.assert_allclose([s.col, s.row, s.h, s.score], [direct.col, direct.row, direct.h, direct.score],
                               rtol=0, atol=PX_TOL)
    # its marker with the score, on the optical view; the curve drawn through the (uncorrected) target model
    item = dock.tiepoints.suggestion_item()
    assert item.isVisible() and item.scene() is dock.canvas.scene()
    expected = optical_point(scene, s.col, s.row)
    assert abs(item.point().x() - expected.x()) < DEG_TOL and abs(item.point().y() - expected.y()) < DEG_TOL
    assert f"{s.score:.2f}" in item.text() and "Enter" in item.text()
    curves = compute_epipolar_curves(images.sar_rpc, images.optical_rpc, [pending.ref_col], [pending.ref_row],
                                     *heights_of(dock))
    x, y = DisplayMapping.for_raster(scene.optical).to_display(curves.col[0], curves.row[0])
    np.testing.assert_allclose(band_vertices(dock.tiepoints.curve_band()), np.column_stack([x, y]), atol=DEG_TOL)
    assert dock.tiepoints.pending_marker().scene() is dock.main_canvas.scene()
    assert not dock.controller.live_band().isVisible()  # the hover curve gives way to the pending one
    assert "suggested conjugate" in dock.status_text() and dock.status_label.property("error") is False
    assert dock.panel.accept_button.isEnabled()
    # Enter on the main map accepts it: the table, the file and the adjustment
    key(dock.main_canvas, Qt.Key.Key_Return)
    assert dock.tiepoints.pending is None and not item.isVisible()
    (point,) = dock.tiepoints.points
    assert (point.id, point.placed, point.enabled) == (1, "suggestion", True)
    np.testing.assert_allclose([point.tgt_col, point.tgt_row, point.h_curve, point.score],
                               [s.col, s.row, s.h, s.score], atol=0)
    assert math.isnan(point.h)  # no height of its own: the curve's would absorb the bias along the curve
    (row,) = table_rows(dock)
    assert row["id"] == "1" and row["checked"] and row["tgt_col"] == shown(s.col, 2) and row["h"] == ""
    assert row["state"] == "used"
    # on disk: h NULL, the curve's height in h_curve
    assert on_disk(dock.tiepoints.store.path) == [(1, 1, point.ref_col, point.ref_row, s.col, s.row, None, s.h)]
    # the status says where it lies on the curve and which height the adjustment took: the constant one, by
    # default the middle of the dock's heights
    constant = dock.panel.height_spin.value()
    assert constant == pytest.approx(0.5 * (h_min + h_max), abs=0.05) and dock.tiepoints.height == constant
    assert f"on the curve at {s.h:.1f} m" in dock.status_text()
    assert f"the constant height, {constant:.1f} m" in dock.status_text()
    result = dock.tiepoints.result
    assert result is not None and result.n_used == 1
    assert list(result.height_sources) == ["constant"] and result.heights[0] == constant
    assert "RMS" in dock.panel.summary_label.text() and "heights: 1 constant" in dock.panel.summary_label.text()
    tip = dock.panel.table.item(0, COLUMN["h"]).toolTip()
    assert "constant height" in tip and f"{s.h:.2f}" in tip


def test_the_click_returns_before_the_suggestion_which_only_the_last_click_gets(dock, scene):
    """The suggestion is made on a worker thread (plugin/tiepoints/suggestion.py): right after the click the point
    is pending without it (its answer can only arrive through the event loop), the status says so; a second
    click before the answer cancels the first's; Enter before the answer waits for it and accepts it."""
    first, second = scene.good[0], scene.good[1]
    finished = []
    dock.tiepoints.suggester.finished.connect(finished.append)
    try:
        click_source(dock, sar_point(scene, first["sar_col"], first["sar_row"]), wait=False)
        pending = dock.tiepoints.pending
        assert pending.suggesting and pending.suggestion is None
        assert "suggesting its conjugate" in dock.status_text() and dock.status_label.property("error") is False
        first_token = pending.token
        click_source(dock, sar_point(scene, second["sar_col"], second["sar_row"]), wait=False)
        pending = dock.tiepoints.pending
        assert pending.token == first_token + 1 and pending.suggesting
        wait_for_suggestion(dock)
        assert [a.token for a in finished] == [pending.token]  # the first click's answer was dropped
        assert pending.suggestion is not None and not pending.suggesting
        np.testing.assert_allclose([pending.ref_col, pending.ref_row], [second["sar_col"], second["sar_row"]],
                                   atol=1e-6)
        # Enter at once after a click: it waits for the worker's answer and accepts that
        click_source(dock, sar_point(scene, first["sar_col"], first["sar_row"]), wait=False)
        pending = dock.tiepoints.pending
        key(dock.main_canvas, Qt.Key.Key_Return)
        assert dock.tiepoints.pending is None
        (point,) = [p for p in dock.tiepoints.points if p.id == pending.id]
        assert point.placed == "suggestion"
        assert (point.tgt_col, point.tgt_row) == (pending.suggestion.col, pending.suggestion.row)
    finally:
        dock.tiepoints.suggester.finished.disconnect(finished.append)


def test_find_automatically_adds_the_finders_points(dock, scene, images):
    """The panel's *Find automatically*: sarstereo:tiepoints's finder over the whole pair on a worker thread; its
    points join the table (placed "auto", no h of their own) and the adjustment; their across-curve offsets are the
    delivered optical RPC's, as the simulator's truth gives them."""
    import time

    from sar_optical_stereo.core.matching.tiepoint_job import find_tie_points
    from sar_optical_stereo.core.matching.tiepoints import intersect_on_curves
    from sar_optical_stereo.core.rpc.model import Rpc

    dock.panel.find_button.click()
    assert dock.tiepoints.finder.busy or dock.tiepoints.points  # started (or, on a fast machine, done already)
    assert "Finding tie points automatically" in dock.status_text()
    started = time.perf_counter()
    while dock.tiepoints.finder.busy or not dock.tiepoints.points:
        assert time.perf_counter() - started < 120, dock.status_text()
        QApplication.processEvents()
        time.sleep(0.01)
    QApplication.processEvents()
    points = dock.tiepoints.points
    h_min, h_max, _ = heights_of(dock)
    direct = find_tie_points(str(scene.sar), str(scene.optical), h_min=h_min, h_max=h_max, keep_quicklooks=False)
    assert len(points) == len(direct.points) >= 5 and {p.placed for p in points} == {"auto"}
    assert all(math.isnan(p.h) for p in points)
    # the same points as the finder called directly (the worker reads the same files)
    np.testing.assert_allclose([p.tgt_col for p in points], direct.points.tgt_col, atol=PX_TOL)
    # against the truth: each lies near its true epipolar curve (the true optical RPC), across the curve
    true = Rpc.from_gdal_metadata(scene.truth["optical"]["true_rpc"])
    _, across, _ = intersect_on_curves(images.sar_rpc, true, [p.ref_col for p in points], [p.ref_row for p in points],
                                       [p.tgt_col for p in points], [p.tgt_row for p in points], h_min, h_max)
    assert np.median(np.abs(across)) < 1.0  # px: the structure matches' noise (robust sigma ~0.6 px)
    assert "found automatically" in dock.status_text() and dock.tiepoints.result is not None
    assert (row["state"] in ("used", "rejected") for row in table_rows(dock))


def test_suggestions_at_the_small_scenes_tie_points(dock, scene, images, artifacts):
    """Every good truth tie point clicked and accepted: the adjustment of the GUI is core's on the same points;
    how many suggestions lie within 2 px of the truth is written to the artifacts (a figure of the matcher)."""
    found = []
    for tp in scene.good:
        measure(dock, scene, tp)
    points = dock.tiepoints.points
    times = list(dock.tiepoints.suggestion_times_ms)
    assert len(points) == len(scene.good) == len(times)
    for tp, p in zip(scene.good, points):
        found.append(math.hypot(p.tgt_col - tp["opt_col"], p.tgt_row - tp["opt_row"]))
    assert all(math.isnan(p.h) and math.isfinite(p.h_curve) for p in points)
    gui, direct = dock.tiepoints.result, core_adjustment(images, points, height=dock.tiepoints.height)
    assert_same_adjustment(gui, direct)
    # the table shows those residuals and marks the rejected points
    rows = table_rows(dock)
    for row, dcol, drow, rejected in zip(rows, direct.dcol, direct.drow, direct.rejected):
        assert row["res_col"] == shown(dcol, 2) and row["res_row"] == shown(drow, 2)
        assert ("rejected" in row["state"]) == bool(rejected)
    figures = {"within_2px": int(sum(d <= 2.0 for d in found)), "n": len(found),
               "distance_px": [round(d, 2) for d in found], "suggestion_ms": [round(t, 1) for t in times],
               "median_ms_after_first": float(np.median(times[1:])), "first_ms": times[0],
               "bias_at_centre_px": list(gui.bias_at_centre()), "truth_bias_px": [scene.bias["col_px"],
                                                                                    scene.bias["row_px"]]}
    (artifacts / "tiepoint_tool_suggestions.json").write_text(json.dumps(figures, indent=1))
    print("tie-point suggestions:", json.dumps(figures))
    assert figures["median_ms_after_first"] < 2000  # ms per click (measured about 50 ms)


# --- hand placement, the residual-free case ---------------------------------------------------------
def test_a_click_in_the_target_view_places_the_point_by_hand(dock, scene, images):
    tp = scene.good[2]
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
    curve = dock.tiepoints.pending.curve
    click_target(dock, optical_point(scene, tp["opt_col"], tp["opt_row"]))
    (point,) = dock.tiepoints.points
    col, row = DisplayMapping.for_raster(scene.optical).to_pixel(
        *[float(v) for v in DisplayMapping.for_raster(scene.optical).to_display(tp["opt_col"], tp["opt_row"])])
    np.testing.assert_allclose([point.tgt_col, point.tgt_row], [col, row], atol=PX_TOL)
    assert abs(point.tgt_col - tp["opt_col"]) < 1e-6 and point.placed == "hand" and math.isnan(point.score)
    # no height of its own; the curve's nearest point as information (the curve runs through the biased model,
    # so not the truth's height)
    h, dist = height_on_curve(curve.curve_col, curve.curve_row, curve.heights, point.tgt_col, point.tgt_row)
    assert math.isnan(point.h) and point.h_curve == pytest.approx(h, abs=1e-9) and dist < 5.0
    assert on_disk(dock.tiepoints.store.path)[0][6:] == (None, pytest.approx(h, abs=1e-9))
    assert "placed by hand" in dock.status_text() and f"on the curve at {h:.1f} m" in dock.status_text()
    # a click in the view with nothing pending and nothing selected only says what to do
    click_target(dock, optical_point(scene, 10.0, 10.0))
    assert len(dock.tiepoints.points) == 1 and "first" in dock.status_text()


def test_the_residual_free_case_recovers_the_simulators_bias(dock, scene, images):
    """The truth's pixels placed by hand and their heights typed into the table: no residuals, and the bias of
    the delivered RPC is the simulator's (3.2, -2.1 px), as core.adjust finds on the same points."""
    for tp in scene.good[:6]:
        click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
        click_target(dock, optical_point(scene, tp["opt_col"], tp["opt_row"]))
    assert all(math.isnan(p.h) for p in dock.tiepoints.points)  # no heights yet: the constant one is used
    assert set(dock.tiepoints.result.height_sources) == {"constant"}
    table = dock.panel.table
    for r, tp in enumerate(scene.good[:6]):
        table.item(r, COLUMN["h"]).setText(f"{tp['h']:.6f}")  # as typed into the cell
    points = dock.tiepoints.points
    np.testing.assert_allclose([p.h for p in points], [round(tp["h"], 6) for tp in scene.good[:6]], atol=1e-9)
    assert [r[6] for r in on_disk(dock.tiepoints.store.path)] == [round(tp["h"], 6) for tp in scene.good[:6]]
    assert all(math.isfinite(p.h_curve) for p in points)  # the curve's heights stay, as information
    result = dock.tiepoints.result
    assert set(result.height_sources) == {"tie point"}
    assert "heights: 6 own" in dock.panel.summary_label.text()
    bias = result.bias_at_centre()
    # px: the truth's pixels are exact and its heights typed to 6 decimals (<= 5e-7 m, ~5e-7 px); measured off by
    # 3.9e-7, -1.0e-8, RMS 2.0e-7 in both passes; allowed 1e-5 px, physically negligible
    assert bias[0] == pytest.approx(scene.bias["col_px"], abs=1e-5)
    assert bias[1] == pytest.approx(scene.bias["row_px"], abs=1e-5)
    assert result.stats()["rms"] < 1e-5 and result.n_rejected == 0
    direct = core_adjustment(images, points)
    np.testing.assert_allclose(bias, direct.bias_at_centre(), rtol=0, atol=1e-9)
    assert all(p.placed == "hand" for p in points)
    # the curves now run through the corrected model: the next click's curve passes through the truth
    tp = scene.good[7]
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
    curve = dock.tiepoints.pending.curve
    h, dist = height_on_curve(curve.curve_col, curve.curve_row, curve.heights, tp["opt_col"], tp["opt_row"])
    # px, m: measured 4.3e-9 px, 2.7e-8 m in both passes; allowed 1e-5 px (as the bias above), 1e-4 m: negligible
    assert dist < 1e-5 and h == pytest.approx(tp["h"], abs=1e-4)
    corrected = compute_epipolar_curves(images.sar_rpc, result.corrected_model, [tp["sar_col"]], [tp["sar_row"]],
                                        *heights_of(dock))
    np.testing.assert_allclose(curve.curve_col, corrected.col[0], atol=1e-6)


# --- the heights of the points without h: a constant height, a DEM ---------------------------------------
def test_points_without_h_take_the_constant_height(dock, scene, images):
    """The constant height follows the middle of the dock's heights until the user sets it; the GUI's adjustment
    is core's with that height."""
    for tp in scene.good[:5]:
        measure(dock, scene, tp)
    points = dock.tiepoints.points
    assert_same_adjustment(dock.tiepoints.result, core_adjustment(images, points, height=dock.tiepoints.height))
    dock.set_heights(500.0, 640.0, 1.0)  # the range changes: the constant height follows
    assert dock.panel.height_spin.value() == 570.0 and dock.tiepoints.height == 570.0
    dock.panel.height_spin.setValue(575.5)  # the user's
    assert dock.tiepoints.height == 575.5
    assert "constant height 575.5 m" in dock.status_text() and "look alike" in dock.status_text()
    result = dock.tiepoints.result
    assert set(result.height_sources) == {"constant"} and np.all(result.heights == 575.5)
    assert_same_adjustment(result, core_adjustment(images, points, height=575.5))
    dock.set_heights(520.0, 620.0, 1.0)  # ... and now it stays
    assert dock.panel.height_spin.value() == 575.5 and dock.tiepoints.height == 575.5
    # a point with its own h keeps it; the others take the constant one
    dock.panel.table.item(1, COLUMN["h"]).setText("580.25")
    result = dock.tiepoints.result
    assert list(result.height_sources) == ["constant", "tie point", "constant", "constant", "constant"]
    assert result.heights[1] == 580.25
    assert_same_adjustment(result, core_adjustment(images, dock.tiepoints.points, height=575.5))
    assert "heights: 1 own, 4 constant" in dock.panel.summary_label.text()
    # without any height core says so, in the summary and the status line
    dock.tiepoints.set_constant_height(None)
    assert dock.tiepoints.result is None and "no height" in dock.panel.summary_label.text()
    assert dock.status_label.property("error") is True and "no height" in dock.status_text()


def test_points_without_h_take_the_dems_height(dock, scene, images):
    """The scene's dem.tif (EGM96) chosen as the DEM: the GUI's adjustment is core's with Dem.open(dem.tif); the
    status line says the DEM's vertical datum; the Processing algorithm gets the same DEM and constant height."""
    layer = QgsRasterLayer(str(scene.dem), "dem")
    assert layer.isValid()
    QgsProject.instance().addMapLayer(layer)
    try:
        assert dock.panel.dem_combo.currentLayer() is layer  # a DEM loaded is taken by default...
        dock.set_dem_layer(None)  # ... until the user chooses none
        for tp in scene.good[:5]:
            measure(dock, scene, tp)
        assert dock.panel.dem_combo.currentLayer() is None
        assert dock.panel.dem_combo.findText("sar_rpc") < 0 and dock.panel.dem_combo.findText("optical") < 0
        dock.panel.dem_combo.setLayer(layer)  # as the user picks it
        dem = Dem.open(scene.dem)
        assert dock.tiepoints.dem is not None and dock.tiepoints.dem_source == str(scene.dem)
        assert dem.datum_note and dem.datum_note in dock.status_text()  # "... declares EGM96 geoid heights."
        assert dock.status_label.property("error") is False and "look alike" in dock.status_text()
        points = dock.tiepoints.points
        result = dock.tiepoints.result
        assert set(result.height_sources) == {"DEM"}
        assert_same_adjustment(result, core_adjustment(images, points, dem=dem, height=dock.tiepoints.height))
        assert "heights: 5 DEM" in dock.panel.summary_label.text()
        h, source = dock.tiepoints.height_used(points[0].id)
        assert source == "DEM" and f"the DEM's, {h:.2f} m" in dock.panel.table.item(0, COLUMN["h"]).toolTip()
        # the next accepted point says so
        measure(dock, scene, scene.good[5])
        h, source = dock.tiepoints.height_used(6)
        assert source == "DEM" and f"the DEM's, {h:.1f} m" in dock.status_text()
        params = dock.tiepoints.adjustment_parameters()
        assert params["DEM"] == str(scene.dem) and params["HEIGHT"] == dock.tiepoints.height
        # no DEM again: the constant height
        dock.panel.dem_combo.setLayer(None)
        assert dock.tiepoints.dem is None and set(dock.tiepoints.result.height_sources) == {"constant"}
        assert "no DEM" in dock.status_text()
        assert dock.tiepoints.adjustment_parameters()["DEM"] is None
    finally:
        QgsProject.instance().removeMapLayer(layer.id())
    assert dock.panel.dem_combo.currentLayer() is None


def points_without_h(scene, tmp_path, n=5, name="tp.csv") -> Path:
    """The first ``n`` tie points of the scene's table without their h (as measured in the dock)."""
    rows = list(csv.DictReader(open(scene.csv)))[:n]
    path = tmp_path / name
    with open(path, "w") as f:
        f.write("id,ref_col,ref_row,tgt_col,tgt_row\n")
        for r in rows:
            f.write(f"{r['id']},{r['ref_col']},{r['ref_row']},{r['tgt_col']},{r['tgt_row']}\n")
    return path


def h_used(dock) -> list[tuple[str, str]]:
    """The "h used" column: (text, source) per row."""
    table = dock.panel.table
    return [(table.item(r, COLUMN["h_used"]).text(), table.item(r, COLUMN["h_used"]).data(HEIGHT_SOURCE_ROLE))
            for r in range(table.rowCount())]


def test_a_dem_beside_the_images_is_taken_by_default(qgis_iface, qgis_canvas, layers, scene, images, tmp_path,
                                                     monkeypatch):
    """dem.tif beside the images is loaded (unchecked) and used for the points without h; the table says per point
    which height it takes (own, DEM, constant), and a constant height on this SAR-optical pair is warned about."""
    monkeypatch.setattr(dock_module, "_DEM_STEMS", DEFAULT_DEM_STEMS)
    project = QgsProject.instance()
    before = set(project.mapLayers())
    dock = make_dock(qgis_iface, qgis_canvas, layers)
    try:
        dem_layer = dock.panel.dem_combo.currentLayer()
        assert dem_layer is not None and Path(dem_layer.source()) == scene.dem
        assert set(project.mapLayers()) - before == {dem_layer.id()}
        assert not project.layerTreeRoot().findLayer(dem_layer.id()).itemVisibilityChecked()
        assert dock.tiepoints.dem_source == str(scene.dem)
        assert "Enter accepts" in dock.status_text() and "from the DEM dem" in dock.status_text()
        assert dock.is_sar_optical_pair()
        dock.load_tie_points(str(points_without_h(scene, tmp_path)), confirm=False)
        dem = Dem.open(scene.dem)
        result = dock.tiepoints.result
        assert list(result.height_sources) == ["DEM"] * 5
        assert_same_adjustment(result, core_adjustment(images, dock.tiepoints.points, dem=dem,
                                                       height=dock.tiepoints.height))
        assert [source for _, source in h_used(dock)] == ["DEM"] * 5
        assert [text for text, _ in h_used(dock)] == [f"{shown(h, 1)} DEM" for h in result.heights]
        warning = dock.panel.heights_warning
        assert warning.isVisibleTo(dock) and warning.text().startswith("5 of the points take the ground heights of "
                                                                       "the DEM dem: a point on a roof")
        # a typed h is the point's own; no DEM (the user's choice): the others take the constant height, warned
        dock.panel.table.item(0, COLUMN["h"]).setText("600.5")
        dock.set_dem_layer(None)
        assert [source for _, source in h_used(dock)] == ["tie point"] + ["constant"] * 4
        assert h_used(dock)[0][0] == "600.5 own"
        assert h_used(dock)[1][0] == f"{shown(dock.tiepoints.height, 1)} constant"
        assert warning.isVisibleTo(dock) and warning.text().startswith("4 of the points take the constant height")
        assert "ground heights" not in warning.text()
        assert "SAR-optical pair" in warning.text() and "Choose a DEM" in warning.text()
        close_dock(dock)
        # a DEM layer in the project is taken by the next dock (no second copy of it is loaded)
        dock = make_dock(qgis_iface, qgis_canvas, layers)
        assert dock.panel.dem_combo.currentLayer() is dem_layer
        assert set(project.mapLayers()) - before == {dem_layer.id()}
    finally:
        close_dock(dock)
        project.removeMapLayers(list(set(project.mapLayers()) - before))


def test_the_summary_never_covers_the_table(dock, scene, tmp_path):
    """Five points (the summary wraps onto two or more lines): the summary lies below the table at any width,
    and every row's h cell can be scrolled into the table's viewport, clear of the summary."""
    dock.load_tie_points(str(points_without_h(scene, tmp_path)), confirm=False)
    panel, table = dock.panel, dock.panel.table
    assert "bias at the image centre" in panel.summary_label.text()
    dock.show()
    for width in (900, 560, 420):
        dock.resize(width, 800)
        QCoreApplication.processEvents()
        label = panel.summary_label.geometry()
        assert table.geometry().bottom() < label.top(), width
        assert panel.summary_label.heightForWidth(label.width()) <= label.height(), width  # all its lines shown
        viewport = table.viewport()
        for r in range(table.rowCount()):
            table.scrollToItem(table.item(r, COLUMN["h"]))
            QCoreApplication.processEvents()
            rect = table.visualItemRect(table.item(r, COLUMN["h"]))
            assert viewport.rect().contains(rect.center()), (width, r)
            top_left = viewport.mapTo(panel, rect.topLeft())
            assert top_left.y() + rect.height() <= label.top(), (width, r)
    dock.hide()


def test_the_dock_scrolls_instead_of_growing_the_window(dock):
    """The dock's body is in a scroll area: the dock asks for little height (a 1000 px screen keeps the main
    window's status bar), and the body keeps its own minimum, scrolled."""
    body = dock.scroll_area.widget()
    assert dock.scroll_area.parentWidget() is dock.widget() and body.findChild(type(dock.panel)) is dock.panel
    # the status line and its button stay in view under the scrolled body
    assert not body.isAncestorOf(dock.status_label) and not body.isAncestorOf(dock.sar_rpc_button)
    assert dock.minimumSizeHint().height() < 200  # px: the scroll area's own minimum, not the body's
    assert body.minimumSizeHint().height() > 400  # px: canvas, table, buttons; scrolled where the dock is lower
    dock.show()
    dock.resize(500, 400)
    QCoreApplication.processEvents()
    assert dock.height() <= 400 and dock.scroll_area.verticalScrollBar().maximum() > 0
    dock.hide()


def test_a_dem_that_cannot_be_read_is_a_message(dock, scene, tmp_path):
    measure(dock, scene, scene.good[0])
    assert not dock.tiepoints.set_dem(str(tmp_path / "missing.tif"))
    assert dock.tiepoints.dem is None and dock.status_label.property("error") is True
    assert "The DEM is not used" in dock.status_text() and "does not exist" in dock.status_text()
    assert dock.tiepoints.result is not None  # the constant height instead


# --- Esc, disable, delete, select ------------------------------------------------------------------------
def test_esc_drops_the_pending_point_and_shift_click_still_draws_the_curve_back(dock, scene):
    tp = scene.good[0]
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
    assert dock.tiepoints.pending is not None
    key(dock.canvas, Qt.Key.Key_Escape)  # Esc in either view
    assert dock.tiepoints.pending is None and dock.tiepoints.points == []
    assert not dock.tiepoints.suggestion_item().isVisible() and dock.tiepoints.pending_marker() is None
    assert not dock.tiepoints.curve_band().isVisible() and "dropped" in dock.status_text()
    key(dock.main_canvas, Qt.Key.Key_Return)  # nothing to accept: a message, no point
    assert dock.tiepoints.points == [] and dock.status_label.property("error") is True
    click_target(dock, optical_point(scene, tp["opt_col"], tp["opt_row"]), modifiers=Qt.KeyboardModifier.ShiftModifier)
    (kept,) = dock.controller.kept_curves  # Shift-click: the curve back in the SAR image, as before
    assert kept.role is Role.TARGET and dock.tiepoints.points == []
    key(dock.main_canvas, Qt.Key.Key_Escape)  # nothing pending: Esc clears the kept curves
    assert dock.controller.kept_curves == []


def test_disable_delete_and_move_rerun_the_adjustment_and_are_written_at_once(dock, scene, images):
    for tp in scene.good[:5]:
        measure(dock, scene, tp)
    store = dock.tiepoints.store.path
    assert [r[0] for r in on_disk(store)] == [1, 2, 3, 4, 5]
    table = dock.panel.table
    # switch point 2 off: the box in the table
    table.item(1, COLUMN["enabled"]).setCheckState(Qt.CheckState.Unchecked)
    assert [r[1] for r in on_disk(store)] == [1, 0, 1, 1, 1]
    result = dock.tiepoints.result
    assert not result.used[1] and result.tie_points.enabled.tolist() == [True, False, True, True, True]
    assert_same_adjustment(result, core_adjustment(images, dock.tiepoints.points, height=dock.tiepoints.height))
    assert table_rows(dock)[1]["state"] == "off"
    marks = {m.label: m for m in dock.tiepoints.points_item(Role.TARGET).marks}
    assert marks["2"].state == "off" and marks["2"].tip is None
    # delete point 4: select its row, Del in the table
    table.selectRow(3)
    assert dock.tiepoints.selected == 4 and dock.tiepoints.curve_band().isVisible()  # its curve is drawn
    key(table, Qt.Key.Key_Delete)
    assert [p.id for p in dock.tiepoints.points] == [1, 2, 3, 5] and [r[0] for r in on_disk(store)] == [1, 2, 3, 5]
    assert len(dock.tiepoints.result.tie_points) == 4 and dock.panel.table.rowCount() == 4
    # move point 5's target pixel: select it, click in the view
    table.selectRow(3)
    assert dock.tiepoints.selected == 5
    tp = scene.good[4]
    before = dock.tiepoints.point(5)
    click_target(dock, optical_point(scene, tp["opt_col"], tp["opt_row"]))
    moved = dock.tiepoints.point(5)
    assert moved.placed == "edited" and abs(moved.tgt_col - tp["opt_col"]) < 1e-6
    assert math.isnan(moved.h) and math.isfinite(moved.h_curve) and moved.h_curve != before.h_curve
    assert on_disk(store)[-1][4] == pytest.approx(moved.tgt_col, abs=1e-9)
    assert on_disk(store)[-1][6:] == (None, pytest.approx(moved.h_curve, abs=1e-9))
    assert_same_adjustment(dock.tiepoints.result,
                           core_adjustment(images, dock.tiepoints.points, height=dock.tiepoints.height))
    # a typed pixel moves it too
    table.item(dock.panel.row_of(5), COLUMN["tgt_row"]).setText("100.5")
    assert dock.tiepoints.point(5).tgt_row == 100.5 and on_disk(store)[-1][5] == 100.5
    # Esc ends the selection; Del on the map with the row selected deletes it as well
    key(dock.main_canvas, Qt.Key.Key_Escape)
    assert dock.tiepoints.selected is None and not dock.tiepoints.curve_band().isVisible()
    table.selectRow(0)
    key(dock.main_canvas, Qt.Key.Key_Delete)
    assert [r[0] for r in on_disk(store)] == [2, 3, 5]
    # the ids go on from the highest ever given in this table
    measure(dock, scene, scene.good[6])
    assert dock.tiepoints.points[-1].id == 6


def test_residual_arrows_on_both_canvases_and_rejected_points_in_red(dock, scene, images):
    """The simulator's tiepoints.csv (with its two blunders) loaded: arrows on both canvases, exaggerated by the
    legend's factor, in the direction of each residual; the blunders rejected and red."""
    assert dock.load_tie_points(str(scene.csv), confirm=False) == len(scene.truth["tie_points"])
    result = dock.tiepoints.result
    blunder_ids = sorted(str(p["id"]) for p in scene.blunders)
    assert sorted(result.tie_points.ids[result.rejected]) == blunder_ids
    for role, dcol, drow in ((Role.TARGET, result.dcol, result.drow), (Role.SOURCE, result.ref_dcol, result.ref_drow)):
        item = dock.tiepoints.points_item(role)
        assert item.scene() is dock.controller.canvases[role].scene() and item.isVisible()
        arrows = {label: (a, b, state, cut) for label, a, b, state, cut in item.arrows()}
        assert len(arrows) == len(result.tie_points)
        scale = item.scale()
        assert scale >= 20 and item.legend_text().endswith(f"×{scale}")  # sub-pixel residuals, made visible
        for k, point_id in enumerate(result.tie_points.ids):
            a, b, state, cut = arrows[point_id]
            assert state == ("rejected" if result.rejected[k] else "used")
            length = math.hypot(b.x() - a.x(), b.y() - a.y())
            expected = math.hypot(dcol[k], drow[k]) * scale
            assert length == pytest.approx(min(expected, 150.0), rel=1e-6)
            if state == "used":
                assert length <= 60.0 + 1e-6
        # the arrow points the way of the residual (target view: +col to the east, +row to the south)
        k = int(np.argmax(np.where(result.used, np.hypot(dcol, drow), 0)))
        a, b, _, _ = arrows[result.tie_points.ids[k]]
        if role is Role.TARGET and abs(dcol[k]) > 0.3 * math.hypot(dcol[k], drow[k]):
            assert np.sign(b.x() - a.x()) == np.sign(dcol[k])
    assert STATE_COLOURS["rejected"].red() > 200 and STATE_COLOURS["rejected"].blue() < 60
    rows = {r["id"]: r for r in table_rows(dock)}
    assert all("rejected" in rows[i]["state"] for i in blunder_ids)
    assert dock.panel.table.item(dock.panel.row_of(int(blunder_ids[0])), COLUMN["res"]).foreground().color().red() \
        > 150
    text = dock.panel.summary_label.text()
    assert "2 rejected" in text and all(i in text for i in blunder_ids)
    # the truth heights of the simulator's points: the bias is recovered (the processing test's figure)
    # px: measured off by -0.084, -0.017 in both passes (noisy tie points, 0.3 px; test_model.py's seed-42 figure)
    assert result.bias_at_centre()[0] == pytest.approx(scene.bias["col_px"], abs=0.2)
    assert result.bias_at_centre()[1] == pytest.approx(scene.bias["row_px"], abs=0.2)


def test_model_choice_and_errors_are_status_messages(dock, scene):
    measure(dock, scene, scene.good[0])
    dock.panel.model_combo.setCurrentIndex(dock.panel.model_combo.findData("affine"))
    assert dock.tiepoints.model == "affine" and dock.tiepoints.result is None
    assert "needs at least 3" in dock.panel.summary_label.text()  # core's InsufficientDataError, as a message
    assert "color: #b00020" in dock.panel.summary_label.styleSheet()
    assert dock.controller.target_model is dock.controller.pair()[1].rpc  # no correction: the RPC again
    for tp in scene.good[1:4]:
        measure(dock, scene, tp)
    assert dock.tiepoints.result is not None and dock.tiepoints.result.model == "affine"
    assert dock.controller.target_model is dock.tiepoints.result.corrected_model
    dock.panel.model_combo.setCurrentIndex(dock.panel.model_combo.findData("shift"))
    assert dock.tiepoints.result.model == "shift"


# --- files -------------------------------------------------------------------------------------------------
def test_points_come_back_when_the_tool_opens_again_on_the_pair(qgis_iface, qgis_canvas, layers, scene,
                                                                tie_point_folder):
    first = make_dock(qgis_iface, qgis_canvas, layers)
    try:
        for tp in scene.good[:3]:
            measure(first, scene, tp)
        path = first.tiepoints.store.path
        assert path.parent == tie_point_folder and path.name.startswith("tiepoints_sar_rpc_optical_")
        assert path.name in first.panel.path_label.text() or str(path) in first.panel.path_label.text()
        before = first.tiepoints.points
    finally:
        close_dock(first)  # as if QGIS had stopped here
    again = make_dock(qgis_iface, qgis_canvas, layers)
    try:
        assert again.tiepoints.store.path == path and again.tiepoints.points == before
        assert again.panel.table.rowCount() == 3 and again.tiepoints.result is not None
    finally:
        close_dock(again)


def test_load_export_and_save_as_round_trip(dock, scene, tmp_path):
    assert dock.load_tie_points(str(scene.csv), confirm=False) == len(scene.truth["tie_points"])
    loaded = dock.tiepoints.points
    with open(scene.csv, newline="") as fh:
        source = list(csv.DictReader(fh))
    assert [p.id for p in loaded] == [int(r["id"]) for r in source]
    np.testing.assert_allclose([p.tgt_col for p in loaded], [float(r["tgt_col"]) for r in source], atol=0)
    assert all(p.placed == "file" and p.enabled for p in loaded)
    # a file's points keep their h (the simulator's: the true heights); they have no curve height
    np.testing.assert_allclose([p.h for p in loaded], [float(r["h"]) for r in source], atol=0)
    assert all(math.isnan(p.h_curve) for p in loaded)
    assert set(dock.tiepoints.result.height_sources) == {"tie point"}
    assert len(on_disk(dock.tiepoints.store.path)) == len(loaded)  # written to the tool's table
    dock.panel.table.item(0, COLUMN["enabled"]).setCheckState(Qt.CheckState.Unchecked)
    exported = dock.export_tie_points(str(tmp_path / "out.csv"))
    with open(exported, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["id", "enabled", "ref_col", "ref_row", "tgt_col", "tgt_row", "h", "lon", "lat", "score",
                             "placed", "h_curve"]
    assert rows[0]["enabled"] == "no" and rows[1]["enabled"] == "yes"
    # lon, lat: the reference model at the point's height (the simulator's own columns)
    np.testing.assert_allclose([float(r["lon"]) for r in rows], [float(r["lon"]) for r in source], atol=1e-8)
    back = read_tie_points(exported)
    assert [(p.id, p.enabled) for p in back] == [(p.id, p.enabled) for p in dock.tiepoints.points]
    np.testing.assert_allclose([p.h for p in back], [p.h for p in dock.tiepoints.points], atol=1e-3)
    # Save as: the points go to another GeoPackage, and the next changes there
    target = tmp_path / "mine.gpkg"
    old = dock.tiepoints.store.path
    assert dock.save_tie_points_as(str(target))
    assert dock.tiepoints.store.path == target and dock.panel.path_label.toolTip() == str(target)
    assert target.name in dock.panel.path_label.text()  # one line, elided at the start where too long
    assert len(on_disk(target)) == len(loaded)
    dock.panel.table.selectRow(0)
    dock.delete_selected()
    assert len(on_disk(target)) == len(loaded) - 1 and len(on_disk(old)) == len(loaded)
    # and that GeoPackage loads back as it is
    again = read_tie_points(target)
    assert [p.id for p in again] == [p.id for p in dock.tiepoints.points]
    # an accepted point: no h, its curve height, in the GeoPackage and the CSV file; its ground point (lon, lat)
    # at the height the adjustment took
    measure(dock, scene, scene.good[0])
    new = dock.tiepoints.points[-1]
    exported = dock.export_tie_points(str(tmp_path / "two.csv"))
    for back in (read_tie_points(target)[-1], read_tie_points(exported)[-1]):
        assert back.id == new.id and math.isnan(back.h) and back.h_curve == pytest.approx(new.h_curve, abs=1e-3)
    with open(exported, newline="") as fh:
        last = list(csv.DictReader(fh))[-1]
    assert last["h"] == "" and last["lon"] != "" and last["h_curve"] != ""
    # a bad file is a message, not a traceback
    bad = tmp_path / "bad.csv"
    bad.write_text("id,ref_col,ref_row,tgt_col\n1,2,3,4\n")
    assert dock.load_tie_points(str(bad), confirm=False) == 0
    assert "tgt_row" in dock.status_text() and dock.status_label.property("error") is True
    assert len(dock.tiepoints.points) == len(loaded)


# (before any test that uses the session's sarstereo_provider: unloading the plugin takes a provider away)
def test_hidden_with_the_dock_and_gone_when_the_plugin_unloads(qgis_iface, qgis_canvas, without_sarstereo_provider,
                                                               layers, scene):
    import sar_optical_stereo

    qgis_canvas.setDestinationCrs(QgsCoordinateReferenceSystem(WGS84))
    plugin = sar_optical_stereo.classFactory(qgis_iface)
    plugin.initGui()
    plugin.epipolar_action.trigger()
    dock = plugin.epipolar_dock
    dock.set_mode(dock_module.MODE_TIE_POINTS)
    dock.source_combo.setLayer(layers.sar)
    dock.target_combo.setLayer(layers.optical)
    measure(dock, scene, scene.good[0])
    tp = scene.good[1]
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))  # pending, with its suggestion
    items = dock.tiepoints.canvas_items()
    marks = dock.tiepoints.points_item(Role.TARGET)
    assert marks.isVisible() and dock.tiepoints.suggestion_item().isVisible()
    plugin.epipolar_action.trigger()  # off: the dock, the points and the suggestion hide
    assert dock.isHidden() and not marks.isVisible() and not dock.tiepoints.suggestion_item().isVisible()
    plugin.epipolar_action.trigger()
    assert marks.isVisible() and dock.tiepoints.suggestion_item().isVisible()
    plugin.unload()
    assert all(item.scene() is None for item in items)
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)


def test_run_adjustment_hands_the_points_to_the_processing_algorithm(dock, scene, sarstereo_provider, tmp_path,
                                                                     monkeypatch, request):
    """The images, the table, the model and the heights of the points without h (DEM, HEIGHT): the algorithm
    finds the GUI's adjustment."""
    import processing

    assert dock.run_adjustment(dialog=False) is None and "no tie points" in dock.status_text()
    for tp in scene.good[:6]:
        measure(dock, scene, tp)
    dock.panel.model_combo.setCurrentIndex(dock.panel.model_combo.findData("shift_drift"))
    dem = QgsRasterLayer(str(scene.dem), "dem")
    QgsProject.instance().addMapLayer(dem)
    request.addfinalizer(lambda: QgsProject.instance().removeMapLayer(dem.id()))
    assert dock.set_dem_layer(dem)
    dock.panel.height_spin.setValue(565.0)
    params = dock.tiepoints.adjustment_parameters()
    assert params == {"REFERENCE_RASTER": str(scene.sar), "TARGET_RASTER": str(scene.optical),
                      "TIE_POINTS": f"{dock.tiepoints.store.path}|layername=tie_points", "MODEL": "shift_drift",
                      "DEM": str(scene.dem), "HEIGHT": 565.0}
    opened = []
    monkeypatch.setattr(processing, "execAlgorithmDialog", lambda alg, p: opened.append((alg, p)))
    dock.panel.run_button.click()  # the desktop: the algorithm's dialog, filled in
    assert opened == [("sarstereo:blockadjustment", params)]
    out = dock.run_adjustment(dialog=False, OUTPUT_RASTER=str(tmp_path / "adjusted.vrt"),
                              OUTPUT_RPC=str(tmp_path / "adjusted_RPC.TXT"),
                              OUTPUT_RESIDUALS=str(tmp_path / "residuals.gpkg"),
                              OUTPUT_REPORT=str(tmp_path / "report.html"))
    gui = dock.tiepoints.result
    assert out["N_USED"] == gui.n_used and out["N_REJECTED"] == gui.n_rejected
    np.testing.assert_allclose([out["BIAS_COL_PX"], out["BIAS_ROW_PX"]], gui.bias_at_centre(), atol=1e-9)
    assert out["RMS_PX"] == pytest.approx(gui.stats()["rms"], abs=1e-9)
    assert set(gui.height_sources) == {"DEM"}
    assert Path(out["OUTPUT_RASTER"]).exists()


def test_curves_mode_keeps_curves_and_the_table_stays(dock, scene):
    measure(dock, scene, scene.good[0])
    dock.set_mode(dock_module.MODE_CURVES)
    tp = scene.good[1]
    click_source(dock, sar_point(scene, tp["sar_col"], tp["sar_row"]))
    assert len(dock.controller.kept_curves) == 1 and dock.tiepoints.pending is None
    assert len(dock.tiepoints.points) == 1
    # the kept curve runs through the current correction (a one-point shift)
    kept = dock.controller.kept_curves[0]
    result = dock.tiepoints.result
    corrected = compute_epipolar_curves(dock.controller.pair()[0].rpc, result.corrected_model, [kept.col],
                                        [kept.row], *heights_of(dock))
    np.testing.assert_allclose(kept.curve_col, corrected.col[0], atol=1e-9)
    dock.set_mode(dock_module.MODE_TIE_POINTS)


def test_the_table_lies_next_to_a_saved_project(scene, tmp_path, tie_point_folder):
    from sar_optical_stereo.plugin.tiepoints.store import default_store_path

    project = QgsProject.instance()
    unsaved = default_store_path(str(scene.sar), str(scene.optical))
    assert unsaved.parent == tie_point_folder and unsaved.suffix == ".gpkg"
    assert default_store_path(str(scene.sar), "/elsewhere/optical.tif") != unsaved  # another pair, another table
    old = project.fileName()
    project.setFileName(str(tmp_path / "work.qgz"))
    try:
        assert default_store_path(str(scene.sar), str(scene.optical)) == tmp_path / "tiepoints_sar_rpc_optical.gpkg"
    finally:
        project.setFileName(old)


def test_a_tie_point_with_unknown_values_equals_itself_read_back():
    """NaN fields (unknown height, no score) compare equal: a point read back from its table (new NaN
    objects) is the point saved, on Python 3.11 and 3.13 (whose dataclasses compare field by field)."""
    from sar_optical_stereo.plugin.tiepoints.store import TiePoint

    saved = TiePoint(1, True, 10.5, 20.25, 11.0, 21.0)  # h, score, h_curve: NaN
    read = TiePoint(1, True, 10.5, 20.25, 11.0, 21.0, float("nan"), float("nan"), "suggestion", float("nan"))
    assert read == saved and hash(read) == hash(saved) and len({saved, read}) == 1
    assert TiePoint(1, True, 10.5, 20.25, 11.0, 21.0, h=500.0) != saved  # a known height is another point
    assert TiePoint(2, True, 10.5, 20.25, 11.0, 21.0) != saved


