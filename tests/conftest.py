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
from contextlib import contextmanager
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
if os.environ.get("PYTEST_XDIST_WORKER_COUNT"):
    # each pytest-xdist worker gets its share of the cores for numba's parallel kernels (and the qgis_process
    # runs it starts): n workers with all the cores' threads each oversubscribe the machine.  Before numba is
    # imported; NUMBA_NUM_THREADS set by the caller wins.
    _cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    os.environ.setdefault("NUMBA_NUM_THREADS",
                          str(max(1, _cores // int(os.environ["PYTEST_XDIST_WORKER_COUNT"]))))

#: where the real test data lives (read-only); override with SARSTEREO_SHARED_DATA.  Tests reach it only
#: through the ``shared_data`` fixture.  Where it is absent and any collected test needs it, the run fails
#: before it starts (an independent comparison must not be skipped away unnoticed); SARSTEREO_OFFLINE=1 is
#: the explicit opt-out that skips those tests instead.
SHARED_DATA = Path(os.environ.get("SARSTEREO_SHARED_DATA", REPO.parent / "shared" / "data"))
SHARED_DATA_ITEMS = ("s2p_pleiades_pair", "s1_annotation", "rpc_files")
OFFLINE = os.environ.get("SARSTEREO_OFFLINE", "") not in ("", "0")
#: where tests leave pictures and reports for people to look at
ARTIFACTS = Path(os.environ.get("SARSTEREO_TEST_ARTIFACTS", REPO / "build" / "test-artifacts"))


def _shared_data_problem() -> str | None:
    """Why the shared data cannot be used (None where it can)."""
    if not SHARED_DATA.is_dir():
        return f"the real test data folder {SHARED_DATA} does not exist"
    missing = [name for name in SHARED_DATA_ITEMS if not (SHARED_DATA / name).is_dir()]
    if missing:
        return f"the real test data folder {SHARED_DATA} lacks {', '.join(missing)}"
    return None


def _shared_data_message(problem: str, needing: int) -> str:
    return (f"{problem}; {needing} collected test(s) compare against it.  Provide it (README, 'Test data'; "
            "SARSTEREO_SHARED_DATA=/path/to/data names another place), or set SARSTEREO_OFFLINE=1 to skip "
            "those tests explicitly.")


@pytest.hookimpl(tryfirst=True)  # before -m selects on the marker
def pytest_collection_modifyitems(config, items):
    for item in items:  # every test that uses the data carries the marker: -m "not shared_data" selects the rest
        if "shared_data" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.shared_data)
        if "run_desktop_check" in getattr(item, "fixturenames", ()):
            # one pytest-xdist worker starts the desktops (--dist loadgroup): concurrent `xvfb-run -a` may pick
            # the same display, and two QGIS desktops on 2 cores gain nothing
            item.add_marker(pytest.mark.xdist_group("desktop"))
    # the slow tests first (a stable sort: collection order otherwise), so that pytest-xdist hands the long ones
    # out while the short ones can still fill the other workers and the run does not end on one worker's long
    # tail; among them those on the default scene first, so that one worker builds it (~40 s) while another
    # starts the desktop checks (pytest-xdist hands out its largest group first), which need it last
    def on_the_default_scene_first(item):
        names = getattr(item, "fixturenames", ())
        return "default_scene_folder" in names and "run_desktop_check" not in names

    items.sort(key=lambda item: (item.get_closest_marker("slow") is None, not on_the_default_scene_first(item)))


def pytest_collection_finish(session):
    """Fail the run, naming the folder, where collected tests need shared data that is not there."""
    if OFFLINE or session.config.option.collectonly:
        return
    needing = sum("shared_data" in getattr(item, "fixturenames", ()) for item in session.items)
    problem = _shared_data_problem() if needing else None
    if problem:
        raise pytest.UsageError(_shared_data_message(problem, needing))


def pytest_report_header(config):
    """The arithmetic the numerical tests run with (CI runs them twice: host, then tools/another_processor.py)."""
    import numpy as np
    from another_processor import numpy_features_beyond_baseline

    simd = numpy_features_beyond_baseline()
    try:
        import numba

        target = numba.config.CPU_NAME or "host"
        cpu = f"numba {numba.__version__} target {target}"
    except ImportError:
        cpu = "numba absent (kernels run as Python)"
    return [f"arithmetic: {cpu}; numpy {np.__version__} SIMD beyond baseline {' '.join(simd) or 'none'}; "
            f"numba cache {os.environ['SARSTEREO_NUMBA_CACHE_DIR']}"]


def pytest_sessionfinish(session, exitstatus):
    shutil.rmtree(_LINK_ROOT, ignore_errors=True)


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The shared real data folder.  Absent, the session fails (pytest_collection_finish) unless
    SARSTEREO_OFFLINE=1 asks to skip the tests that need it."""
    problem = _shared_data_problem()
    if problem:
        if OFFLINE:
            pytest.skip(f"SARSTEREO_OFFLINE=1: {problem}")
        pytest.fail(_shared_data_message(problem, 1), pytrace=False)
    return SHARED_DATA


@pytest.fixture(scope="session")
def artifacts() -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


def leftovers(folder: Path) -> list[Path]:
    """Temporary output files left in ``folder`` (there must be none)."""
    return [p for p in Path(folder).rglob("*") if ".partial-" in p.name or p.name.startswith("partial-")]


#: the Python that has NGA's sarkit (numpy 2; ``make sarkit-venv``): the SICD projection's independent truth,
#: run as a subprocess (tools/sarkit_truth.py) because QGIS 3.22's numpy 1.24 cannot import it
SARKIT_PYTHON = Path(os.environ.get("SARSTEREO_SARKIT_PYTHON", REPO / "build" / "sarkit-venv" / "bin" / "python"))


@pytest.fixture(scope="session")
def sarkit():
    """``sarkit(request_dict) -> answer_dict``: tools/sarkit_truth.py under sarkit's Python.  Where that Python is
    missing the test fails naming ``make sarkit-venv``; SARSTEREO_OFFLINE=1 skips instead."""
    import json
    import subprocess

    if not SARKIT_PYTHON.exists():
        message = (f"sarkit's Python {SARKIT_PYTHON} does not exist: the SICD projection is compared with NGA's "
                   "sarkit. Run `make sarkit-venv` (make test does), set SARSTEREO_SARKIT_PYTHON to a Python that "
                   "has sarkit 1.8, or SARSTEREO_OFFLINE=1 to skip.")
        if OFFLINE:
            pytest.skip(message)
        pytest.fail(message, pytrace=False)

    def run(request: dict) -> dict:
        done = subprocess.run([str(SARKIT_PYTHON), str(REPO / "tools" / "sarkit_truth.py")], input=json.dumps(request),
                              capture_output=True, text=True, timeout=600)
        if done.returncode != 0:
            pytest.fail(f"tools/sarkit_truth.py failed: {done.stderr[-3000:]}", pytrace=False)
        return json.loads(done.stdout)

    return run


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

    def run(code: str, timeout: float = 120, env: dict | None = None):
        base = {"PYTHONPATH": str(_LINK_ROOT), "PATH": "/usr/bin:/bin", "PROJ_DATA": "/usr/share/proj",
                "HOME": os.environ.get("HOME", "/tmp"),
                "SARSTEREO_NUMBA_CACHE_DIR": os.environ["SARSTEREO_NUMBA_CACHE_DIR"]}
        env = {**base, **(env or {})}
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              env=env, timeout=timeout)

    return run


# --- QGIS fixtures (used by tests/processing and tests/plugin; imports stay lazy so
# that `make test-core` runs without QGIS) ----------------------------------------------
_SESSION_PROVIDER = {}


def _registered_provider():
    """Our provider as the registry holds it now, registered where it is not."""
    from qgis.core import QgsApplication

    from sar_optical_stereo.processing_provider.provider import SarStereoProvider

    registry = QgsApplication.processingRegistry()
    if registry.providerById("sarstereo") is None:
        provider = SarStereoProvider()
        assert registry.addProvider(provider)
        _SESSION_PROVIDER["provider"] = provider  # keep a Python reference (ENVIRONMENT.md)
    return registry.providerById("sarstereo")


@pytest.fixture
def sarstereo_provider(qgis_processing):
    """Our provider, registered (as processing-r's conftest does) and looked up for each test: the plugin tests
    (``without_sarstereo_provider``) replace it, and the registry deletes the one it drops, so a provider kept
    from an earlier test may be gone."""
    return _registered_provider()


@pytest.fixture
def results_loaded_without_a_layer_tree(monkeypatch):
    """processing.runAndLoadResults (what the dialog does) adds the results to the project without the
    layer tree view: pytest-qgis's interface returns a MagicMock for iface.layerTreeView(), which QGIS >= 3.40
    passes to QgsProcessingGuiUtils.addResultLayers (a TypeError there).  Every QGIS guards for no iface."""
    from processing.gui import Postprocessing

    monkeypatch.setattr(Postprocessing, "iface", None, raising=False)  # QGIS 3.22 does not use it there


@pytest.fixture(scope="module")
def sarstereo_registered(qgis_processing):
    """Our provider registered when a module's fixture runs algorithms (tests take ``sarstereo_provider``)."""
    _registered_provider()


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


@contextmanager
def _shared_across_workers(tmp_path_factory, name: str):
    """``(folder, is_new)``: a folder shared by every pytest-xdist worker of this run (or the one process),
    held under an exclusive lock while the caller fills it, so that one worker builds what the others reuse."""
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent  # the run's base folder, shared by its workers
    folder = root / "shared" / name
    folder.parent.mkdir(parents=True, exist_ok=True)
    with open(folder.parent / f"{name}.lock", "w") as lock:
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows: no xdist sharing there, each build is private
            fcntl = None
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        done = folder / ".complete"
        yield folder, not done.exists()
        done.touch()


#: the simulations built in this process, by parameters (the simulator is deterministic)
_SIMULATIONS: dict = {}


def simulation(preset: str, **changes):
    """``simulate(SimulationParameters(preset=preset, **changes))``, built once per process and shared
    (read-only: tests must copy what they change)."""
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate

    key = (preset, tuple(sorted(changes.items())))
    if key not in _SIMULATIONS:
        _SIMULATIONS[key] = simulate(SimulationParameters(preset=preset, **changes))
    return _SIMULATIONS[key]


@pytest.fixture(scope="session")
def small_simulation():
    """The small simulated scene (seed 42), in memory; once per process, shared read-only."""
    return simulation("small")


def _scene_folder(tmp_path_factory, preset: str) -> Path:
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.rpc.io import write_rpc_vrt
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.simulation.simulate import write_simulation

    with _shared_across_workers(tmp_path_factory, f"{preset}-scene") as (root, new):
        folder = root / "scene"
        if new:
            shutil.rmtree(root, ignore_errors=True)  # what an interrupted build left
            root.mkdir(parents=True)
            sim = simulation(preset)
            write_simulation(sim, folder)
            sar = read_sar_metadata(folder / "sar.json")
            rpc, _ = fit_rpc_to_model(sar, float(sim.scene.dsm.min()) - 20, float(sim.scene.dsm.max()) + 20)
            rpc.source = "sarstereo:sarrpc (test fixture)"
            write_rpc_vrt(folder / "sar.tif", rpc, folder / "sar_rpc.vrt", metadata={"SARSTEREO_RPC": rpc.source})
    return folder


@pytest.fixture(scope="session")
def small_scene_folder(tmp_path_factory):
    """The small simulated scene written to a folder, with its SAR RPC (fitted to the rigorous model) in
    ``sar_rpc.vrt``; built once per run (one pytest-xdist worker builds it, the others wait and reuse it) and
    shared by the GUI tests (read-only)."""
    return _scene_folder(tmp_path_factory, "small")


@pytest.fixture(scope="session")
def default_scene_folder(tmp_path_factory):
    """The default simulated scene (~40 s), with ``sar_rpc.vrt`` as for the small one; once per run."""
    return _scene_folder(tmp_path_factory, "default")


def _errors_against_truth(las_path, truth_path):
    """|h - truth DSM at the point's position| (m) of every point of a LAS (the truth on a 0.5 m UTM grid)."""
    from scene_truth import height_errors

    dz, inside = height_errors(las_path, truth_path)
    assert inside > 0.99, f"{1 - inside:.1%} of the points lie outside the truth DSM"
    return dz


@pytest.fixture(scope="session")
def errors_against_truth():
    """``errors_against_truth(las_path, truth_dsm_path)``: the absolute height error (m) of every point of a LAS
    against a simulated scene's truth DSM, sampled at the cell each point falls in."""
    return _errors_against_truth


# --- Sentinel-1 measurement rasters made the way real products are ------------------------------------
def write_s1_measurement(safe_folder, path) -> Path:
    """A stand-in for a Sentinel-1 measurement GeoTIFF: the product's full size, its data type (CInt16 for
    SLC, UInt16 for GRD) and the annotation's geolocation grid as GCPs (pixel/line as annotated, ground
    lon/lat/height in EPSG:4326), as the real files carry them.  Sparse: the pixels are not written, so
    a 2.8 GB product costs a few kB."""
    from osgeo import gdal, osr

    from sar_optical_stereo.core.sar import read_sentinel1_product

    product = read_sentinel1_product(safe_folder)
    width, height = product.geometry.image_size
    dtype = gdal.GDT_CInt16 if product.product_type == "SLC" else gdal.GDT_UInt16
    ds = gdal.GetDriverByName("GTiff").Create(str(path), width, height, 1, dtype,
                                              ["SPARSE_OK=TRUE", "TILED=YES", "COMPRESS=DEFLATE"])
    g = product.grid
    gcps = [gdal.GCP(float(lon), float(lat), float(h), float(px), float(ln))
            for lon, lat, h, px, ln in zip(g.longitude, g.latitude, g.height, g.pixel, g.line)]
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(4326)
    ds.SetGCPs(gcps, srs.ExportToWkt())
    ds = None
    return Path(path)


@pytest.fixture(scope="session")
def s1_measurement(shared_data, tmp_path_factory):
    """``s1_measurement("SLC" | "GRD")``: the product's SAFE folder and a measurement raster made for it."""
    folder = tmp_path_factory.mktemp("s1-measurement")
    made = {}

    def make(kind: str):
        if kind not in made:
            pattern = "S1A_S3_SLC*.SAFE" if kind == "SLC" else "S1B_IW_GRDH*.SAFE"
            safe = next((shared_data / "s1_annotation").glob(pattern))
            made[kind] = (safe, write_s1_measurement(safe, folder / f"s1-{kind.lower()}-vv.tiff"))
        return made[kind]

    return make
