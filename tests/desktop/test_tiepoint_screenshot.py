"""The tie-point tool in the real QGIS desktop (xvfb-run) on the default sample scene: a screenshot.

The in-QGIS script is desktop_tiepoint_check.py: six truth tie points near the SAR image's centre are clicked
with real mouse events, four placed by hand in the optical view with their truth heights typed into the table,
one accepted with Enter (its height from the scene's DEM, chosen in the panel), the sixth left pending with its
suggestion.  The picture goes to the artifacts folder as tiepoint_tool.png; docs/images/ holds a copy
for the README.
"""

import shutil
from pathlib import Path

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.desktop]

USED_RGB = (0, 150, 255)  # plugin/tiepoints/canvas_items.py STATE_COLOURS["used"]
SUGGESTION_RGB = (0, 220, 90)  # SUGGESTION_COLOUR
PENDING_RGB = (235, 40, 110)  # plugin/epipolar/canvas_items.py KEPT_COLOUR: the pending point and its curve


@pytest.fixture(scope="module")
def scene(default_scene_folder, tmp_path_factory):
    folder = tmp_path_factory.mktemp("tiepoint-desktop") / "scene"
    shutil.copytree(default_scene_folder, folder)
    return folder


@pytest.fixture(scope="module")
def desktop_state(scene, run_desktop_check):
    return run_desktop_check("tiepoint", "desktop_tiepoint_check.py", "tiepoint_tool.png",
                             env={"SARSTEREO_TIEPOINT_SCENE": str(scene)})


def test_tool_state_in_the_desktop(desktop_state):
    s = desktop_state
    assert "error" not in s, s["error"]
    assert s["dock_visible"] is True and s["tool_active"] is True and s["dock_width"] > 600
    assert s["source_layer"] == "sar_rpc (pixel space)" and s["target_layer"] == "optical (pixel space)"
    assert s["points"] == 5 and s["placed"] == ["hand"] * 4 + ["suggestion"]  # Enter reached the map tool
    assert all(c["suggested"] for c in s["clicks"])  # every click got its suggestion ...
    # ... in well under 2 s (measured ~0.1 s); the first may compile the matching kernels (numba, ~2 s cold)
    assert all(c["suggestion_ms"] < 2000 for c in s["clicks"][1:]) and s["clicks"][0]["suggestion_ms"] < 30000
    # the suggestion runs on a worker thread: the click itself returns at once, even the first (which compiles
    # the kernels); measured a few ms (a curve and the canvas items), bound 500 ms for a loaded machine
    assert all(c["click_ms"] < 500 for c in s["clicks"]), [c["click_ms"] for c in s["clicks"]]
    assert s["pending"] is True and s["suggestion_visible"] is True and "Enter" in s["suggestion_text"]
    assert s["arrows_target"] == s["arrows_source"] == 5 and s["legend_target"].startswith("residuals ×")
    assert s["table_rows"] == 5 and s["headers"][0] == "ID" and s["headers"][-1] == "State"
    assert s["summary"].startswith("shift: RMS ") and s["on_disk"] == 5
    assert Path(s["store"]).name in s["path_label"].replace("\n", "")
    assert "Enter accepts" in s["status"] and s["status_error"] is False
    # the heights of the points without h: the scene's DEM, else the constant height (the middle of the heights)
    assert s["dem_used"] is True and s["dem_combo"] == "dem" and s["constant_height"] > 0
    assert s["height_sources"] == ["tie point"] * 4 + ["DEM"]
    h_column = s["headers"].index("h (m)")
    assert all(row[h_column] for row in s["table"][:4]) and s["table"][4][h_column] == ""  # no h of its own
    assert "heights: 4 own, 1 DEM" in s["summary"]
    # four points with their true heights, clicked to the screen's pixel: about the simulator's bias (3.2, -2.1
    # px; the curve's heights gave -0.05, -1.67 here); the fifth, a roof corner, takes the DEM's height, metres
    # below the roof (the DEM is best for points on the ground): its residual is the largest.  The budget: a
    # click lands within half a screen pixel of the truth point in each view, so the bias found is off by at
    # most half a screen pixel of both views together (all clicks rounded the same way; the views show 0.75
    # and 1.75 image px per screen px on QGIS 3.22: 1.25 px).  Measured off by 0.27, -0.075 px on QGIS 3.22,
    # 0.24 px in rows on 3.40 (its window lays the views out at other zooms); not round-off (the generic pass
    # gives the same).
    limit = 0.5 * sum(s["px_per_screen_px"])
    assert 0.0 < limit < 2.0, s["px_per_screen_px"]  # the views are zoomed in on the points as the script asks
    assert abs(s["bias_at_centre"][0] - s["truth_bias"][0]) < limit
    assert abs(s["bias_at_centre"][1] - s["truth_bias"][1]) < limit
    res = [float(row[s["headers"].index("Res (px)")]) for row in s["table"]]
    assert res[4] == max(res)


def _image(path):
    from qgis.PyQt.QtGui import QImage

    image = QImage(str(path))
    assert image.width() == 1600 and image.height() == 1000
    return image


def _count(image, rgb, rect, step=1):
    from qgis.PyQt.QtGui import QColor

    x0, y0, w, h = rect
    hits = 0
    for x in range(x0, x0 + w, step):
        for y in range(y0, y0 + h, step):
            c = QColor(image.pixel(x, y))
            hits += abs(c.red() - rgb[0]) + abs(c.green() - rgb[1]) + abs(c.blue() - rgb[2]) < 60
    return hits


def test_screenshot_shows_points_arrows_suggestion_and_table(desktop_state):
    s = desktop_state
    assert s["screenshot"] is True
    image = _image(s["_png"])
    main, target = s["main_canvas_rect"], s["target_canvas_rect"]
    assert _count(image, USED_RGB, main, 2) > 40 and _count(image, USED_RGB, target, 2) > 40  # markers, arrows
    assert _count(image, SUGGESTION_RGB, target, 1) > 40  # the suggestion's circle and cross
    assert _count(image, PENDING_RGB, main, 1) > 15 and _count(image, PENDING_RGB, target, 1) > 40
    x, y, w, h = s["table_rect"]
    assert h >= 5 * 18  # the five rows are on the screen
    for rect in (s["heights_rect"], s["dem_rect"]):  # the heights' controls are inside the window, not squeezed
        assert rect[2] >= 40 and rect[3] >= 15 and rect[0] + rect[2] <= 1600 and rect[1] + rect[3] <= 1000
