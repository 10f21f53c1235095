"""SAR-Optical Stereo: SAR-optical stereogrammetry for QGIS.

QGIS imports this module when it loads the plugin; it must stay free of
imports so that ``core`` can be used (and tested) without QGIS.
"""


def classFactory(iface):
    """Return the plugin instance QGIS asks for."""
    from .plugin.main import SarOpticalStereoPlugin

    return SarOpticalStereoPlugin(iface)
