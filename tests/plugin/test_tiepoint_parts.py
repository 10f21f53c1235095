"""The tie-point tool's parts alone, without the dock: the adjustment state (plugin/tiepoints/adjustment.py) against
core's adjust, and the worker-thread suggester (plugin/tiepoints/suggestion.py) against core's suggest_conjugate
on the whole images."""

from __future__ import annotations

import csv
import math
import time

import numpy as np
import pytest
from qgis.PyQt.QtWidgets import QApplication

from sar_optical_stereo.core.adjustment import TiePoints, adjust
from sar_optical_stereo.core.io.raster import read_raster
from sar_optical_stereo.core.matching.conjugate import suggest_conjugate
from sar_optical_stereo.core.rpc.readers import read_raster_rpc
from sar_optical_stereo.plugin.tiepoints.adjustment import AdjustmentState
from sar_optical_stereo.plugin.tiepoints.store import TiePoint
from sar_optical_stereo.plugin.tiepoints.suggestion import Request, Suggester


@pytest.fixture(scope="module")
def scene(small_scene_folder):
    folder = small_scene_folder
    with open(folder / "tiepoints.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    points = [TiePoint(int(r["id"]), True, float(r["ref_col"]), float(r["ref_row"]), float(r["tgt_col"]),
                       float(r["tgt_row"]), math.nan, math.nan, "hand", math.nan) for r in rows]
    return folder, points, read_raster_rpc(folder / "sar_rpc.vrt"), read_raster_rpc(folder / "optical.tif")


def test_adjustment_state_is_core_adjust_with_the_tools_heights(scene):
    folder, points, sar, optical = scene
    state = AdjustmentState()
    state.height = 560.0
    assert state.run([], sar, optical) is None and state.result is None and state.error == ""
    corrected = state.run(points, sar, optical)
    direct = adjust(sar, optical, TiePoints(np.array([str(p.id) for p in points], object),
                                            [p.ref_col for p in points], [p.ref_row for p in points],
                                            [p.tgt_col for p in points], [p.tgt_row for p in points]),
                    model="shift", height=560.0)
    assert corrected is state.result.corrected_model
    # the same computation twice: the same numbers, bit for bit
    assert state.result.bias_at_centre() == direct.bias_at_centre()
    s = state.summary(len(points))
    assert s["n_used"] == direct.n_used and s["heights"] == {"constant": len(points)}
    assert state.height_used(points[0].id) == (560.0, "constant")
    dcol, drow, length, status = state.residuals(points[0].id, True)
    assert (dcol, drow) == (direct.dcol[0], direct.drow[0]) and status in ("used", "rejected")
    assert state.residuals(999, None)[3] == "" and math.isnan(state.height_used(999)[0])
    # a refusal is kept as the error, not raised
    state.model = "affine"
    assert state.run(points[:2], sar, optical) is None and "affine" in state.error


def _wait(suggester, timeout_s=60.0):
    started = time.perf_counter()
    while suggester.busy:
        assert time.perf_counter() - started < timeout_s
        QApplication.processEvents()
        time.sleep(0.002)


def test_suggester_answers_on_the_gui_thread_as_core_does(qgis_app, scene):
    folder, points, sar, optical = scene
    answers = []
    suggester = Suggester()
    suggester.finished.connect(answers.append)
    try:
        lo, hi = sar.height_range
        p = points[0]
        request = Request(str(folder / "sar_rpc.vrt"), str(folder / "optical.tif"), sar, optical, p.ref_col,
                          p.ref_row, lo, hi, 41, 6.0, "mi")
        token = suggester.request(request)
        assert suggester.busy and answers == []  # delivered through the event loop only
        _wait(suggester)
        (answer,) = answers
        assert answer.token == token and answer.problem == "" and answer.ms > 0
        ref, _, _ = read_raster(folder / "sar_rpc.vrt")
        tgt, _, _ = read_raster(folder / "optical.tif")
        direct = suggest_conjugate(np.asarray(ref, np.float64), np.asarray(tgt, np.float64), sar, optical,
                                   p.ref_col, p.ref_row, lo, hi, window=41, margin_px=6.0, method="mi")
        # px: windows read by GDAL and the whole arrays give the same windows; round-off of one pipeline
        np.testing.assert_allclose([answer.suggestion.col, answer.suggestion.row], [direct.col, direct.row],
                                   atol=1e-6)
        # a request superseded before its answer: only the last is delivered; wait() delivers at once
        suggester.request(request)
        last = suggester.request(request)
        waited = suggester.wait()
        assert waited.token == last and [a.token for a in answers[1:]] == [last]
        _wait(suggester)
        QApplication.processEvents()
        assert [a.token for a in answers[1:]] == [last]  # the queued copy of the same answer is not delivered again
        # a pixel outside the image: the problem, as text
        bad = Request(request.source_path, request.target_path, sar, optical, -50.0, -50.0, lo, hi, 41, 6.0, "mi")
        suggester.request(bad)
        _wait(suggester)
        assert answers[-1].suggestion is None and "outside" in answers[-1].problem
    finally:
        suggester.shutdown()


def test_point_marks_carry_states_and_residual_tips(scene):
    """The marks of the drawing (plugin/tiepoints/drawing.py) with a plain pixel -> canvas map (x = col,
    y = -row): each used or rejected point's tip is its pixel moved by its own residual, a switched-off one has
    none, and without a result every point is 'unadjusted'."""
    from dataclasses import replace

    from sar_optical_stereo.plugin.epipolar.map_tool import Role
    from sar_optical_stereo.plugin.tiepoints.drawing import point_marks

    folder, points, sar, optical = scene
    points = [replace(p, enabled=(k != 2)) for k, p in enumerate(points)]
    state = AdjustmentState()
    state.height = 560.0
    state.run(points, sar, optical)
    r = state.result

    def to_canvas(role, cols, rows):
        return np.asarray(cols, float), -np.asarray(rows, float)

    marks = point_marks(points, r, to_canvas, selected=points[0].id)
    assert len(marks[Role.SOURCE]) == len(marks[Role.TARGET]) == len(points)
    for k, (p, m) in enumerate(zip(points, marks[Role.TARGET])):
        if k == 2:
            assert m.state == "off" and m.tip is None
            continue
        assert m.state == ("rejected" if r.rejected[k] else "used")
        # exact: the same additions the drawing makes
        assert (m.tip.x(), m.tip.y()) == (p.tgt_col + r.dcol[k], -(p.tgt_row + r.drow[k]))
    assert marks[Role.TARGET][0].selected and not marks[Role.TARGET][1].selected
    assert {m.state for m in point_marks(points, None, to_canvas)[Role.SOURCE]} == {"off", "unadjusted"}
    assert point_marks([], r, to_canvas) == {Role.SOURCE: [], Role.TARGET: []}
