"""``make qgis``: the desktop with this checkout's profile (the plugin linked and enabled) and the venv's packages."""

from __future__ import annotations

import configparser
import importlib.util
import os
import subprocess
from pathlib import Path

import qgis_env

REPO = Path(__file__).resolve().parents[2]


def test_the_desktop_command_sees_the_plugin_and_the_venvs_packages(tmp_path, monkeypatch):
    monkeypatch.delenv("QT_QPA_PLATFORM", raising=False)
    cmd, env = qgis_env.desktop_command(tmp_path / "profiles", ["--nologo"])
    assert cmd == ["qgis", "--profiles-path", str((tmp_path / "profiles").resolve()), "--nologo"]
    link = tmp_path / "profiles" / "profiles" / "default" / "python" / "plugins" / "sar_optical_stereo"
    assert link.is_symlink() and link.resolve() == REPO.resolve()
    ini = configparser.RawConfigParser()
    ini.optionxform = str
    ini.read(tmp_path / "profiles" / "profiles" / "default" / "QGIS" / "QGIS3.ini")
    assert ini.get("PythonPlugins", "sar_optical_stereo") == "true"
    # the packages plain qgis lacks (the issue: numba, opencv-python-headless and laspy "missing") are on its path
    paths = env["PYTHONPATH"].split(os.pathsep)
    for module in ("numba", "cv2", "laspy"):
        origin = Path(importlib.util.find_spec(module).origin).resolve()
        assert any(origin.is_relative_to(Path(p).resolve()) for p in paths), module
    assert "QT_QPA_PLATFORM" not in env  # the real screen, not the headless platform of the tests
    assert env["PROJ_DATA"]


def test_make_qgis_runs_it():
    out = subprocess.run(["make", "-n", "qgis"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    assert "tools/qgis_env.py desktop" in out
    help_text = subprocess.run(["make", "help"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    assert "make qgis" in help_text


def test_make_help_pages_builds_the_html_help():
    out = subprocess.run(["make", "-n", "help-pages"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    assert "tools/make_help.py" in out
    warnings = subprocess.run(["make", "-n", "help"], cwd=REPO, capture_output=True, text=True, check=True).stderr
    assert "overriding recipe" not in warnings  # `make help` stays the list of targets
