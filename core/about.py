"""The plugin's identity, read from ``metadata.txt`` (the one place it is written)."""

from __future__ import annotations

import configparser
import functools
from pathlib import Path

__all__ = ["PLUGIN_DIR", "homepage", "metadata", "version"]

#: the plugin folder (the repository root; installed as ``sar_optical_stereo``)
PLUGIN_DIR = Path(__file__).resolve().parents[1]


@functools.lru_cache(maxsize=1)
def metadata() -> dict[str, str]:
    """The ``[general]`` section of metadata.txt."""
    parser = configparser.ConfigParser(interpolation=None)
    parser.read(PLUGIN_DIR / "metadata.txt", encoding="utf-8")
    return dict(parser["general"]) if parser.has_section("general") else {}


def version() -> str:
    return metadata().get("version", "unknown")


def homepage() -> str:
    return metadata().get("homepage", "")
