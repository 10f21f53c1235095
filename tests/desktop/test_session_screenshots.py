"""A first session in the real QGIS desktop (xvfb-run, a 1600 x 1000 screen), as issue 19 went, in pictures.

The in-QGIS script is desktop_session_check.py: the simulator's sar.tif without an RPC (the dock's advice and
its offer of SAR RPC generation), the tie-point table with five points without h (the DEM beside the images,
then the constant height: the "h used" column and the warnings, the summary clear of the rows), the window on
a 1000 px screen (the dock scrolls), and the model's dialog.  The pictures go to the artifacts folder;
docs/images/ holds copies for the README.
"""

import shutil

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.desktop]

PICTURES = ("session_sar_rpc_offer.png", "session_heights_dem.png", "session_heights_constant.png",
            "session_model_dialog.png", "session_sarrpc_dialog.png")


@pytest.fixture(scope="module")
def desktop_state(small_scene_folder, run_desktop_check, tmp_path_factory):
    scene = tmp_path_factory.mktemp("session") / "scene"
    scene.mkdir()
    for name in ("sar.tif", "sar.json", "dem.tif", "optical.tif", "tiepoints.csv", "truth.json"):
        shutil.copy(small_scene_folder / name, scene / name)
    state = run_desktop_check("session", "desktop_session_check.py", "session_sar_rpc_offer.png",
                              env={"SARSTEREO_SESSION_SCENE": str(scene)},
                              more={name: name for name in PICTURES})
    state["_scene"] = scene
    return state


def _inside_screen(rect):
    x, y, w, h = rect
    return x >= 0 and y >= 0 and x + w <= 1600 and y + h <= 1000


def test_the_dock_offers_sar_rpc_generation_for_sar_tif(desktop_state):
    s = desktop_state
    assert "error" not in s, s["error"]
    offer = s["offer"]
    assert "sar.tif carries no RPC" in offer["status"] and "SAR RPC generation" in offer["status"]
    assert "attachrpc" not in offer["status"].lower()
    assert offer["button_visible"] and offer["button"] == "Generate its RPC…"
    assert _inside_screen(offer["button_rect"]) and _inside_screen(offer["status_rect"])
    scene = s["_scene"]
    assert offer["parameters"]["SAR_METADATA"] == str(scene / "sar.json")
    assert offer["parameters"]["DEM"] == str(scene / "dem.tif")
    assert s["sar_rpc_layer"] == str(scene / "sar_rpc.vrt") and s["has_pair"] is True
    assert s["pair"] == ["SAR image with the RPC (VRT)", "optical"]  # the layer as the algorithm's dialog names it


def test_the_window_fits_a_1000_px_screen(desktop_state):
    """With the dock and the Processing toolbox open, the window stays on the screen with its status bar."""
    for stage in ("offer", "dem", "constant"):
        s = desktop_state[stage]
        assert s["window"][3] <= 1000 and s["window"][2] <= 1600, (stage, s["window"])
        assert s["status_bar_visible"] and _inside_screen(s["status_bar"]), (stage, s["status_bar"])
    assert desktop_state["offer"]["toolbox_visible"]


def test_the_table_shows_which_height_each_point_uses(desktop_state):
    dem, constant = desktop_state["dem"], desktop_state["constant"]
    used = dem["header"].index("h used (m)")
    assert [row[used].split()[-1] for row in dem["rows"]] == ["DEM"] * 5
    assert dem["warning_visible"] and "ground heights of the DEM dem" in dem["warning"]
    assert dem["dem_combo"] == "dem"
    assert [row[used].split()[-1] for row in constant["rows"]] == ["own"] + ["constant"] * 4
    assert constant["rows"][0][used] == "566.0 own"
    assert constant["warning_visible"] and constant["warning"].startswith("4 of the points take the constant")
    assert "heights: 1 own, 4 constant" in constant["summary"]
    assert dem["h_used_fits"] and constant["h_used_fits"]  # "557.2 constant" whole, not elided
    for stage in (dem, constant):  # the summary lies below the table; every h cell (scrolled to) lies above it
        x, y, w, h = stage["table_rect"]
        assert y + h <= stage["summary_rect"][1]
        assert _inside_screen(stage["summary_rect"]) and _inside_screen(stage["warning_rect"])


def test_the_model_dialog(desktop_state):
    m = desktop_state["model"]
    assert m["screenshot"] is True
    assert "SAR-optical stereo: point cloud from a SAR and an optical image" in m["title"]
    labels = m["labels"]
    first = [i for i, text in enumerate(labels) if text.startswith(("SAR image", "SAR product metadata",
                                                                     "Optical image", "Lowest height",
                                                                     "Highest height", "DEM (height range"))]
    order = [labels[i].split(" (")[0] for i in first]
    assert order.index("SAR image") < order.index("Optical image") < order.index("Lowest height") \
        < order.index("Highest height") < order.index("DEM"), order


def test_the_sarrpc_dialog_help_ends_with_the_parameter_table(desktop_state):
    s = desktop_state["sarrpc"]
    assert s["screenshot"] is True and s["help"].endswith("</table>")


def test_the_pictures_are_written(desktop_state, artifacts):
    for name in PICTURES:
        assert (artifacts / name).is_file(), name
