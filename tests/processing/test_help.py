"""The HTML help pages (tools/make_help.py, from README.md): one per algorithm and one for the model, each
mentioning every parameter; helpUrl opens them from the plugin folder; the dialog's help panel ends with the
parameter table; the package carries them."""

from __future__ import annotations

import html
import re
from pathlib import Path
from urllib.parse import unquote, urlparse

import make_help
import pytest
from qgis.core import QgsApplication

from sar_optical_stereo.core import about


@pytest.fixture(scope="module")
def pages():
    """The pages as make setup builds them (into the plugin's resources/help)."""
    make_help.build()
    return about.HELP_DIR


def _algorithms():
    provider = QgsApplication.processingRegistry().providerById("sarstereo")
    return [alg for alg in provider.algorithms()]


def _text(path: Path) -> str:
    return html.unescape(re.sub(r"<[^>]+>", " ", path.read_text(encoding="utf-8")))


def test_every_algorithm_has_a_page_naming_each_of_its_parameters(sarstereo_provider, pages):
    algorithms = _algorithms()
    assert len(algorithms) >= 12  # eleven algorithms and the model
    for alg in algorithms:
        page = pages / f"{alg.name()}.html"
        assert page.is_file(), alg.name()
        text = _text(page)
        missing = [p.name() for p in alg.parameterDefinitions()
                   if p.name() not in text and not (alg.name() == "sar_optical_stereo" and p.isDestination())]
        assert missing == [], (alg.name(), missing)
        # the Help button: the local page (a file URL that exists), not the raw README
        url = alg.helpUrl()
        assert url.startswith("file://") and Path(unquote(urlparse(url).path)) == page, (alg.name(), url)


def test_the_dialogs_help_panel_ends_with_the_parameter_table(sarstereo_provider, pages):
    alg = QgsApplication.processingRegistry().algorithmById("sarstereo:sarrpc")
    text = alg.shortHelpString()
    last = text.split("\n")[-1]  # QGIS makes a paragraph of each line: the table is one
    assert last.startswith("<table>") and last.endswith("</table>")
    assert "<code>MAX_CHECK_ERROR_PX</code>" in last and "(px, default 0.1)" in last  # names and units
    assert text.startswith("Builds the rigorous range-Doppler model")  # the algorithm's own text first


def test_the_converter_on_the_readmes_subset():
    md = ("### `sarstereo:x` — X\n\nSome *words* with **bold**, `code | pipe` and [a link](https://e.org).\n\n"
          "| parameter | meaning (unit) |\n|---|---|\n| `A` | first (m) |\n| `B` | a `x|y` cell |\n\n"
          "- one\n- two\n  continued\n\n```\na < b\n```\n")
    out = make_help.to_html(md)
    assert "<h3><code>sarstereo:x</code> — X</h3>" in out
    assert "<em>words</em>" in out and "<strong>bold</strong>" in out and "<code>code | pipe</code>" in out
    assert '<a href="https://e.org">a link</a>' in out
    assert ("<table><thead><tr><th>parameter</th><th>meaning (unit)</th></tr></thead><tbody><tr><td><code>A</code>"
            "</td><td>first (m)</td></tr><tr><td><code>B</code></td><td>a <code>x|y</code> cell</td></tr></tbody>"
            "</table>") in out
    assert "<ul><li>one</li><li>two continued</li></ul>" in out
    assert "<pre><code>a &lt; b</code></pre>" in out


def test_the_package_carries_the_pages(sarstereo_provider, pages):
    import package

    files = {p.as_posix() for p in package.package_files()}
    for alg in _algorithms():
        assert f"resources/help/{alg.name()}.html" in files, alg.name()
