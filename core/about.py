"""The plugin's identity, read from ``metadata.txt`` (the one place it is written)."""

from __future__ import annotations

import configparser
import functools
from pathlib import Path

__all__ = ["HELP_DIR", "PLUGIN_DIR", "README", "help_page_url", "help_url", "homepage", "metadata",
           "parameter_table", "version"]

#: the plugin folder (the repository root; installed as ``sar_optical_stereo``)
PLUGIN_DIR = Path(__file__).resolve().parents[1]
#: the user guide shipped with the plugin
README = PLUGIN_DIR / "README.md"
#: the HTML help pages built from the guide (tools/make_help.py: ``make help-pages``, ``make setup``, the package)
HELP_DIR = PLUGIN_DIR / "resources" / "help"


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


def help_url(anchor: str = "") -> str:
    """A file URL of the shipped user guide (README.md), at ``anchor`` (an ``<a id=...>`` in it) if given.

    The guide travels with the plugin, so the link works offline and before the project is published.
    """
    url = README.as_uri()
    return f"{url}#{anchor}" if anchor else url


def help_page_url(name: str) -> str:
    """A file URL of the HTML help page of algorithm (or model) ``name``; the guide at its section where the
    pages are not built (a checkout before ``make help-pages``)."""
    page = HELP_DIR / f"{name}.html"
    return page.as_uri() if page.is_file() else help_url(f"sarstereo-{name}")


@functools.lru_cache(maxsize=64)
def parameter_table(name: str) -> str:
    """The parameter table of algorithm ``name`` from the guide, as one line of HTML ("" where none is built)."""
    try:
        return (HELP_DIR / f"{name}.table.html").read_text(encoding="utf-8").strip()
    except OSError:
        return ""
