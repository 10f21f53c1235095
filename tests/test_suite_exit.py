"""The runner's exit code is pytest's: no segfault at the end of a session that still holds GDAL datasets.

pytest-qgis ended each session with ``QgsApplication.exitQgis()``, which destroys GDAL's driver manager; a
dataset still referenced then (by a failed test's traceback, or a module global) was closed during the
interpreter's shutdown, GDALClose crashed and the process exited 139 after pytest's summary.  The project's
pytest configuration (``qgis_disable_exit``) keeps QGIS alive until the process ends.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

INNER = '''
from osgeo import gdal

KEEP = []


def test_passes_holding_a_dataset(tmp_path):
    KEEP.append(gdal.GetDriverByName("GTiff").Create(str(tmp_path / "kept.tif"), 8, 8, 1))


def test_fails_holding_a_dataset(tmp_path):
    ds = gdal.GetDriverByName("GTiff").Create(str(tmp_path / "local.tif"), 8, 8, 1)
    assert ds.RasterXSize == 9
'''


@pytest.mark.slow
def test_a_failing_session_that_holds_datasets_exits_with_pytests_code(repo, tmp_path):
    (tmp_path / "test_inner.py").write_text(INNER)
    proc = subprocess.run([sys.executable, "-m", "pytest", "-c", str(repo / "pyproject.toml"), "--rootdir",
                           str(tmp_path), "-p", "no:cacheprovider", "-p", "no:xdist", "-q", "-o", "addopts=",
                           str(tmp_path / "test_inner.py")],
                          capture_output=True, text=True, timeout=120, cwd=tmp_path)
    out = proc.stdout + proc.stderr
    assert "1 failed, 1 passed" in out, out
    assert proc.returncode == 1, f"exit code {proc.returncode} (-11: the segfault at exit)\n{out}"
