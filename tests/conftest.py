"""Shared test set-up: the plugin is imported as ``sar_optical_stereo``.

The checkout's own folder name is not a package name we control, so the
repository is exposed under its installed name through a symlink in a
temporary folder put first on ``sys.path`` (as QGIS's plugins folder would).
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PLUGIN_NAME = "sar_optical_stereo"

_LINK_ROOT = Path(tempfile.mkdtemp(prefix="sarstereo-import-"))
(_LINK_ROOT / PLUGIN_NAME).symlink_to(REPO, target_is_directory=True)
sys.path.insert(0, str(_LINK_ROOT))
sys.path.insert(0, str(REPO / "tools"))  # qgis_env, package: development tools

os.environ.setdefault("PROJ_DATA", "/usr/share/proj")
os.environ.setdefault("SARSTEREO_NUMBA_CACHE_DIR", str(REPO / "build" / "numba-cache"))

#: where the real test data lives (read-only); override with SARSTEREO_SHARED_DATA
SHARED_DATA = Path(os.environ.get("SARSTEREO_SHARED_DATA", REPO.parent / "shared" / "data"))
#: where tests leave pictures and reports for people to look at
ARTIFACTS = Path(os.environ.get("SARSTEREO_TEST_ARTIFACTS", REPO / "build" / "test-artifacts"))


def pytest_sessionfinish(session, exitstatus):
    shutil.rmtree(_LINK_ROOT, ignore_errors=True)


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The shared real data folder; tests that need it skip where it is absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"real test data not found at {SHARED_DATA} (set SARSTEREO_SHARED_DATA)")
    return SHARED_DATA


@pytest.fixture(scope="session")
def artifacts() -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


def leftovers(folder: Path) -> list[Path]:
    """Temporary output files left in ``folder`` (there must be none)."""
    return [p for p in Path(folder).rglob("*") if ".partial-" in p.name or p.name.startswith("partial-")]


@pytest.fixture
def find_leftovers():
    """``find_leftovers(folder)`` lists temporary output files left behind."""
    return leftovers


@pytest.fixture(scope="session")
def run_python():
    """``run_python(code)`` runs code in a fresh interpreter that sees the plugin only.

    Returns the CompletedProcess; the plugin is importable as ``sar_optical_stereo``.
    """
    import subprocess

    def run(code: str, timeout: float = 120):
        env = {"PYTHONPATH": str(_LINK_ROOT), "PATH": "/usr/bin:/bin", "PROJ_DATA": "/usr/share/proj",
               "HOME": os.environ.get("HOME", "/tmp"),
               "SARSTEREO_NUMBA_CACHE_DIR": os.environ["SARSTEREO_NUMBA_CACHE_DIR"]}
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              env=env, timeout=timeout)

    return run


# --- QGIS fixtures (used by tests/processing and tests/plugin; imports stay lazy so
# that `make test-core` runs without QGIS) ----------------------------------------------
_SESSION_PROVIDER = {}


@pytest.fixture(scope="session")
def sarstereo_provider(qgis_processing):
    """Our provider, registered once for the session (as processing-r's conftest does)."""
    from qgis.core import QgsApplication

    from sar_optical_stereo.processing_provider.provider import SarStereoProvider

    registry = QgsApplication.processingRegistry()
    if registry.providerById("sarstereo") is None:
        provider = SarStereoProvider()
        assert registry.addProvider(provider)
        _SESSION_PROVIDER["provider"] = provider  # keep a Python reference (ENVIRONMENT.md)
    yield registry.providerById("sarstereo")


@pytest.fixture
def without_sarstereo_provider(qgis_processing):
    """Take our provider out of the registry for one test (plugin load/unload tests)."""
    from qgis.core import QgsApplication

    from sar_optical_stereo.processing_provider.provider import SarStereoProvider

    registry = QgsApplication.processingRegistry()
    had = registry.providerById("sarstereo") is not None
    if had:
        registry.removeProvider("sarstereo")
        _SESSION_PROVIDER.pop("provider", None)
    yield registry
    if registry.providerById("sarstereo") is not None:
        registry.removeProvider("sarstereo")
    if had:
        provider = SarStereoProvider()
        registry.addProvider(provider)
        _SESSION_PROVIDER["provider"] = provider


@pytest.fixture(scope="session")
def qgis_profile(tmp_path_factory):
    """A throw-away QGIS profile with the plugin linked in and enabled (for qgis_process)."""
    import qgis_env

    config = tmp_path_factory.mktemp("qgis-config")
    qgis_env.make_profile(config)
    return config


@pytest.fixture(scope="session")
def small_scene_folder(tmp_path_factory):
    """The small simulated scene written to a folder, with its SAR RPC (fitted to the rigorous model) in
    ``sar_rpc.vrt``; built once per session and shared by the GUI tests (read-only)."""
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.rpc.io import write_rpc_vrt
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate, write_simulation

    folder = tmp_path_factory.mktemp("small-scene") / "scene"
    sim = simulate(SimulationParameters(preset="small"))
    write_simulation(sim, folder)
    sar = read_sar_metadata(folder / "sar.json")
    rpc, _ = fit_rpc_to_model(sar, float(sim.scene.dsm.min()) - 20, float(sim.scene.dsm.max()) + 20)
    write_rpc_vrt(folder / "sar.tif", rpc, folder / "sar_rpc.vrt")
    return folder
