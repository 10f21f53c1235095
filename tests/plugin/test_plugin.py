"""The plugin class in QGIS (pytest-qgis iface): load, toolbar/menu, dependency message, unload."""

import sys

from qgis.core import Qgis
from qgis.PyQt.QtWidgets import QToolBar

import sar_optical_stereo


def _load(iface):
    plugin = sar_optical_stereo.classFactory(iface)
    plugin.initGui()
    return plugin


def test_load_registers_provider_menu_and_toolbar(qgis_iface, without_sarstereo_provider):
    registry = without_sarstereo_provider
    plugin = _load(qgis_iface)
    try:
        assert registry.providerById("sarstereo") is plugin.provider
        toolbar = qgis_iface.mainWindow().findChild(QToolBar, "SarOpticalStereoToolbar")
        assert toolbar is plugin.toolbar
        assert [a.text() for a in toolbar.actions()] == ["Processing algorithms", "Check installation…",
                                                         "Epipolar curves and tie points"]
        menu_texts = [a.text() for a in plugin.menu.actions() if not a.isSeparator()]
        assert menu_texts == ["Processing algorithms", "Check installation…", "Epipolar curves and tie points", "Help"]
        assert all(not a.icon().isNull() for a in plugin.actions)
    finally:
        plugin.unload()


def test_unload_leaves_nothing_behind(qgis_iface, without_sarstereo_provider):
    registry = without_sarstereo_provider
    plugin = _load(qgis_iface)
    actions = list(plugin.actions)
    plugin.unload()
    assert registry.providerById("sarstereo") is None
    assert plugin.actions == [] and plugin.menu is None and plugin.toolbar is None
    assert plugin.provider is None and plugin.translator is None
    from qgis.PyQt.QtCore import QCoreApplication, QEvent

    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    toolbars = qgis_iface.mainWindow().findChildren(QToolBar, "SarOpticalStereoToolbar")
    assert toolbars == []
    for action in actions:
        try:
            action.text()
            alive = True
        except RuntimeError:  # the C++ object was deleted
            alive = False
        assert not alive
    # a second load after unload works (plugin reloader)
    plugin = _load(qgis_iface)
    assert registry.providerById("sarstereo") is plugin.provider
    plugin.unload()


def test_missing_packages_show_message_and_plugin_still_loads(qgis_iface, without_sarstereo_provider,
                                                              monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)
    monkeypatch.setitem(sys.modules, "laspy", None)
    bar = qgis_iface.messageBar()
    bar.clear_messages()
    plugin = _load(qgis_iface)
    try:
        warnings = bar.get_messages(Qgis.MessageLevel.Warning)
        assert len(warnings) == 1
        assert "numba" in warnings[0] and "laspy[lazrs]" in warnings[0]
        assert "-m pip install" in warnings[0]
        assert "opencv" not in warnings[0]
        assert plugin.provider is not None and plugin.toolbar is not None
    finally:
        plugin.unload()
        bar.clear_messages()


def test_no_message_when_everything_is_installed(qgis_iface, without_sarstereo_provider):
    bar = qgis_iface.messageBar()
    bar.clear_messages()
    plugin = _load(qgis_iface)
    plugin.unload()
    assert bar.get_messages(Qgis.MessageLevel.Warning) == []
