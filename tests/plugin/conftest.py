"""Fixtures of the GUI tests: tie point tables go to a temporary folder, never into the test profile."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def tie_point_folder(tmp_path_factory, monkeypatch):
    """The folder of the tie point tables of unsaved projects (the QGIS profile's in the desktop), a temporary one
    here; the project forgets which table each image pair used."""
    from qgis.core import QgsProject

    from sar_optical_stereo.plugin.tiepoints import controller, store

    folder = tmp_path_factory.mktemp("profile") / "sar_optical_stereo" / "tie_points"
    monkeypatch.setattr(store, "profile_folder", lambda: folder)
    yield folder
    project = QgsProject.instance()
    for key in project.entryList(controller.PROJECT_SCOPE, controller.PROJECT_KEY.rstrip("/")):
        project.removeEntry(controller.PROJECT_SCOPE, controller.PROJECT_KEY + key)


@pytest.fixture(autouse=True)
def dock_settings():
    """The dock's settings (click mode, folders last used) as they were before each test."""
    from qgis.core import QgsSettings

    from sar_optical_stereo.plugin.epipolar import dock

    keys = (dock.MODE_SETTING, dock.TIEPOINTS_FOLDER_SETTING, dock.CURVES_FOLDER_SETTING)
    settings = QgsSettings()
    before = {key: settings.value(key, None) for key in keys}
    yield
    for key, value in before.items():
        if value is None:
            settings.remove(key)
        else:
            settings.setValue(key, value)


@pytest.fixture(autouse=True)
def project_layers_as_before():
    """The layers a test (or a dock it opens: a DEM beside the images is loaded by default) adds to the project
    are removed after it, so that no later test finds them (a stale "dem" layer would be taken as the next
    dock's DEM).  Layers of module-scoped fixtures were added before and stay."""
    from qgis.core import QgsProject

    project = QgsProject.instance()
    before = set(project.mapLayers())
    yield
    added = [layer_id for layer_id in project.mapLayers() if layer_id not in before]
    if added:
        project.removeMapLayers(added)
