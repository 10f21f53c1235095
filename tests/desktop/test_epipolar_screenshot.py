"""The epipolar tool in the real QGIS desktop (xvfb-run): hover and click at a tie point, screenshot.

The in-QGIS script is desktop_epipolar_check.py; the picture goes to the artifacts
folder as epipolar_tool.png.
"""

import shutil

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.desktop]

KEPT_RGB = (235, 40, 110)  # plugin/epipolar/canvas_items.py KEPT_COLOUR
LIVE_RGB = (255, 196, 0)  # LIVE_COLOUR


@pytest.fixture(scope="module")
def scene(small_scene_folder, tmp_path_factory):
    """A private copy of the shared small scene (the QGIS session writes display copies next to it)."""
    folder = tmp_path_factory.mktemp("epipolar-desktop") / "scene"
    shutil.copytree(small_scene_folder, folder)
    return folder


@pytest.fixture(scope="module")
def desktop_state(scene, run_desktop_check):
    return run_desktop_check("epipolar", "desktop_epipolar_check.py", "epipolar_tool.png",
                             env={"SARSTEREO_EPIPOLAR_SCENE": str(scene)})


def test_tool_state_in_the_desktop(desktop_state):
    s = desktop_state
    assert "error" not in s, s["error"]
    assert s["dock_visible"] is True and s["dock_width"] > 500
    assert s["tool_active"] is True and s["action_checked"] is True
    assert s["source_layer"] == "SAR (RPC) (pixel space)" and s["target_layer"] == "optical (true RPC) (pixel space)"
    h_min, h_max, h_step = s["heights"]
    assert 500 < h_min < h_max < 700 and h_step == 1.0
    assert s["live_vertices_after_hover"] == s["heights_per_curve"] > 50  # the hover drew the whole curve
    assert s["kept_curves"] == 1 and s["kept_vertices"] == s["heights_per_curve"]
    assert s["live_vertices"] == s["heights_per_curve"]  # the live curve followed the mouse
    assert s["ticks"] >= 5 and len(s["labels"]) >= 3 and all(t.endswith(" m") for t in s["labels"])
    assert s["marker_canvas_is_main"] is True
    assert s["status_error"] is False and s["status"].startswith("source pixel (")  # the last hover


def test_screenshot_shows_both_images_and_the_curves(desktop_state):
    from qgis.PyQt.QtGui import QColor, QImage

    assert desktop_state["screenshot"] is True
    image = QImage(str(desktop_state["_png"]))
    assert image.width() == 1600 and image.height() == 1000
    colours = {image.pixel(x, y) for x in range(0, 1600, 40) for y in range(0, 1000, 40)}
    assert len(colours) > 20  # a real picture, not a blank window

    def count(rgb, x0, x1):
        hits = 0
        for x in range(x0, x1, 2):
            for y in range(0, 1000, 2):
                c = QColor(image.pixel(x, y))
                hits += abs(c.red() - rgb[0]) + abs(c.green() - rgb[1]) + abs(c.blue() - rgb[2]) < 60
        return hits

    right = 1600 - desktop_state["dock_width"]
    assert count(KEPT_RGB, right, 1600) > 40  # the kept curve in the dock's target view
    assert count(LIVE_RGB, right, 1600) > 20  # the live curve next to it
    assert count(KEPT_RGB, 0, right) > 5  # the marker of the clicked point on the main map
