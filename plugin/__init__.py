"""The QGIS desktop side: plugin class, docks, map tools (no numerics here)."""
