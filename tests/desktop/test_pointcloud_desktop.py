"""sarstereo:sgmpointcloud in the real QGIS desktop: the DSM and (without PDAL) the points' GeoPackage are
added to the map; a screenshot for people to look at."""

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.desktop]


@pytest.fixture(scope="module")
def desktop_state(run_desktop_check, shared_data):
    return run_desktop_check("pointcloud", "desktop_pointcloud_check.py", "desktop_pointcloud.png",
                             env={"SARSTEREO_PAIR": str(shared_data / "s2p_pleiades_pair")})


def test_outputs_are_loaded_into_the_project(desktop_state):
    from qgis.core import QgsMapLayerType

    assert "error" not in desktop_state, desktop_state["error"]
    # 472,004 measured on s2p's ROI (473,086 before the banded sweep)
    assert desktop_state["results"]["N_POINTS"] > 400_000
    layers = {source.rsplit("/", 1)[-1]: kind for _, kind, source in desktop_state["layers"]}
    assert layers["dsm.tif"] == QgsMapLayerType.RasterLayer
    assert layers["height.tif"] == QgsMapLayerType.RasterLayer
    # Debian's QGIS 3.22 has no PDAL provider: the points come as a GeoPackage layer next to the LAS
    assert layers["pc_points.gpkg"] == QgsMapLayerType.VectorLayer
    assert (desktop_state["_out"] / "pc.las").is_file()
    assert desktop_state["renderers"]["pc_points.gpkg"] == "graduatedSymbol"  # coloured by height


def test_screenshot_shows_the_dsm(desktop_state):
    from qgis.PyQt.QtGui import QImage

    assert desktop_state["screenshot"] is True
    image = QImage(str(desktop_state["_png"]))
    colours = {image.pixel(x, y) for x in range(300, 1300, 20) for y in range(150, 850, 20)}
    assert len(colours) > 50  # a shaded DSM and points, not an empty canvas
