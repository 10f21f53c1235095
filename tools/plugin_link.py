"""The plugin reached by its installed name from a checkout: a temporary folder holding ``sar_optical_stereo`` ->
this checkout, for the development scripts (figures, the model generator, benchmarks) that import it."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def plugin_link(prefix: str = "sarstereo-") -> Path:
    """A new temporary folder with ``sar_optical_stereo`` linked to this checkout (not yet on ``sys.path``)."""
    root = Path(tempfile.mkdtemp(prefix=prefix))
    (root / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
    return root


def put_plugin_on_path(prefix: str = "sarstereo-") -> Path:
    """:func:`plugin_link`, put first on ``sys.path``; returns the folder."""
    root = plugin_link(prefix)
    sys.path.insert(0, str(root))
    return root
