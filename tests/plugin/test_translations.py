"""Every user-visible string is translatable, translated into German, and loaded."""

import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest
from qgis.PyQt.QtCore import QCoreApplication

TS = "i18n/sar_optical_stereo_de.ts"
#: German words that are spelled as in English
SAME_IN_GERMAN = {"Simulation", "Raster"}


def _messages(ts_path):
    root = ET.parse(ts_path).getroot()
    for ctx in root.iter("context"):
        name = ctx.find("name").text
        for msg in ctx.iter("message"):
            tr = msg.find("translation")
            yield name, msg.find("source").text, tr.text, tr.get("type")


def _sources(repo):
    files = sorted(list((repo / "plugin").rglob("*.py")) + list((repo / "processing_provider").rglob("*.py")))
    return [str(f) for f in files if "__pycache__" not in f.parts]


@pytest.fixture(scope="module")
def compiled_qm(tmp_path_factory, repo):
    if shutil.which("lrelease") is None:
        pytest.skip("lrelease (qttools5-dev-tools) is not installed; make test installs it")
    out = tmp_path_factory.mktemp("qm") / "sar_optical_stereo_de.qm"
    subprocess.run(["lrelease", "-silent", str(repo / TS), "-qm", str(out)], check=True)
    return out


def test_ts_file_is_up_to_date_with_the_sources(repo, tmp_path):
    if shutil.which("pylupdate5") is None:
        pytest.skip("pylupdate5 (pyqt5-dev-tools) is not installed; make test installs it")
    fresh = tmp_path / "fresh.ts"
    subprocess.run(["pylupdate5", "-noobsolete", *_sources(repo), "-ts", str(fresh)],
                   check=True, capture_output=True)
    in_sources = {(c, s) for c, s, _, _ in _messages(fresh)}
    in_ts = {(c, s) for c, s, _, _ in _messages(repo / TS)}
    assert in_sources - in_ts == set(), "run `make translations` and translate the new strings"
    assert in_ts - in_sources == set(), "the .ts holds strings the sources no longer have"
    assert len(in_sources) >= 20


def test_every_string_has_a_real_german_translation(repo):
    messages = list(_messages(repo / TS))
    unfinished = [(c, s) for c, s, t, kind in messages if kind in ("unfinished", "obsolete") or not t]
    assert unfinished == []
    copies = [s for c, s, t, _ in messages if t == s and s not in SAME_IN_GERMAN]
    assert copies == []
    for _, source, translation, _ in messages:  # placeholders survive translation
        for token in ("{names}", "{command}", "{path}", "{version}", "{name}", "{detail}", "{}"):
            assert source.count(token) == translation.count(token), (source, translation)


def test_translator_loads_for_german_locale(compiled_qm, monkeypatch):
    from sar_optical_stereo.plugin import i18n

    monkeypatch.setattr(i18n, "I18N_DIR", compiled_qm.parent)
    assert i18n.translation_file("de_DE") == compiled_qm
    assert i18n.translation_file("fr_FR") is None
    translator = i18n.install_translator("de_DE")
    try:
        assert QCoreApplication.translate("CheckInstallationAlgorithm", "Check installation") \
            == "Installation prüfen"
        from sar_optical_stereo.processing_provider.algorithms.check_installation import (
            CheckInstallationAlgorithm,
        )

        alg = CheckInstallationAlgorithm()
        assert alg.displayName() == "Installation prüfen"
        assert alg.group() == "Werkzeuge"
    finally:
        i18n.remove_translator(translator)
    assert QCoreApplication.translate("CheckInstallationAlgorithm", "Check installation") \
        == "Check installation"

