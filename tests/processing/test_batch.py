"""Every algorithm runs in the Processing batch interface: flags, parameter types, string values, threads.

The batch dialog fills each row's parameters with values its widgets can make (numbers, strings, enum names,
files, layers, extents, CRSs, destinations) and runs the rows as background tasks
(``QgsProcessingAlgRunnerTask`` in the task manager), several at a time.  So: no ``iface`` or GUI in the
algorithms, no ``QgsProject.instance()`` (the context's project), no FlagNoThreading, only parameter types the
batch panel has widgets for, and concurrent runs that give what sequential runs give, bit for bit.
(The model over two scenes is covered where the model is: tests/processing/test_model.py.)
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import numpy as np
import processing
import pytest
from osgeo import gdal

from sar_optical_stereo.processing_provider.qgis_compat import FLAG_ADVANCED, FLAG_OPTIONAL

ALGORITHMS = Path(__file__).resolve().parents[2] / "processing_provider"

#: parameter types the 3.22 batch panel has a widget for (C++ wrappers or processing/gui/wrappers.py)
BATCH_TYPES = {
    "boolean", "crs", "enum", "extent", "field", "file", "fileDestination", "folderDestination", "number",
    "raster", "rasterDestination", "sink", "source", "string", "vectorDestination", "vector", "multilayer",
    "band", "distance", "expression", "point",
}

#: algorithms that must run in the main thread, each with the reason (none: the core is thread-safe; GDAL
#: datasets are opened per call, numba's parallel kernels are serialised by core._jit.PARALLEL_LOCK)
NO_THREADING: dict[str, str] = {}

SGM_WINDOWS = ("300,300,96,96", "500,500,96,96")


def _algorithms(provider):
    """The provider's Python algorithms (its models are QgsProcessingModelAlgorithm, whose flags QGIS sets:
    3.22 runs every model in the main thread, FlagNoThreading; they are tested in test_model.py)."""
    from qgis.core import QgsProcessingModelAlgorithm

    algs = [a for a in provider.algorithms() if not isinstance(a, QgsProcessingModelAlgorithm)]
    return sorted(algs, key=lambda a: a.id())


def test_no_iface_gui_or_global_project_in_the_algorithms():
    """What runs in a worker thread (and in qgis_process) touches no GUI and no QgsProject.instance()."""
    banned = re.compile(r"\biface\b|QgsProject\.instance|qgis\.gui|QtWidgets|QMessageBox|QgsMessageBar")
    files = sorted((ALGORITHMS / "algorithms").glob("*.py")) + [ALGORITHMS / "layers.py",
                                                              ALGORITHMS / "feedback.py"]
    offending = [f"{path.name}:{n}: {line.strip()}" for path in files
                 for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1) if banned.search(line)]
    assert offending == []


def test_flags_allow_batch_background_and_cancel(sarstereo_provider):
    from qgis.core import QgsProcessingAlgorithm as Alg

    algorithms = _algorithms(sarstereo_provider)
    assert len(algorithms) >= 11
    for alg in algorithms:
        flags = alg.flags()
        assert flags & Alg.FlagSupportsBatch, alg.id()
        assert flags & Alg.FlagCanCancel, alg.id()
        assert not flags & Alg.FlagRequiresProject, alg.id()
        assert not flags & Alg.FlagNotAvailableInStandaloneTool, alg.id()
        assert bool(flags & Alg.FlagNoThreading) == (alg.name() in NO_THREADING), alg.id()


def test_every_parameter_is_a_type_the_batch_panel_fills(sarstereo_provider):
    from qgis.core import QgsProcessingDestinationParameter, QgsProcessingParameterDefinition

    for alg in _algorithms(sarstereo_provider):
        for param in alg.parameterDefinitions():
            where = f"{alg.id()} {param.name()}"
            assert param.type() in BATCH_TYPES, where
            copy = param.clone()  # the batch panel clones every definition per row
            assert type(copy) is type(param) and copy.type() == param.type(), where
            assert copy.name() == param.name() and copy.description() == param.description(), where
            assert int(copy.flags()) == int(param.flags()), where
            assert copy.defaultValue() == param.defaultValue(), where
            if isinstance(param, QgsProcessingDestinationParameter):
                assert copy.createByDefault() == param.createByDefault(), where
                assert copy.defaultFileExtension() == param.defaultFileExtension(), where
            if type(param).__module__.split(".")[0] != "qgis":  # our own subclasses: standard types only
                assert isinstance(param, QgsProcessingParameterDefinition), where
                assert param.type() == "rasterDestination", where


def test_vrt_destination_clones_as_a_raster_destination():
    from qgis.core import QgsProcessingParameterRasterDestination

    from sar_optical_stereo.processing_provider.algorithms.params import VrtDestination

    param = VrtDestination("OUT", "Out", None, True, False)
    param.setHelp("help text")
    param.setFlags(param.flags() | FLAG_ADVANCED)
    copy = param.clone()
    assert isinstance(copy, VrtDestination) and isinstance(copy, QgsProcessingParameterRasterDestination)
    assert copy.type() == "rasterDestination" == QgsProcessingParameterRasterDestination.typeName()
    assert copy.defaultFileExtension() == "vrt" and not copy.createByDefault()
    assert copy.flags() & FLAG_OPTIONAL
    assert copy.flags() & FLAG_ADVANCED
    assert copy.help() == "help text"


def test_batch_string_forms_are_read(sarstereo_provider, shared_data):
    """The values as a batch file or qgis_process carries them: enum names, 'true', numbers as text."""
    from qgis.core import QgsApplication, QgsProcessingContext, QgsProject

    alg = QgsApplication.processingRegistry().createAlgorithmById("sarstereo:sgmpointcloud")
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    params = {"COST": "mi", "PATHS": "8", "LR_CHECK": "false", "HEIGHT_MIN": "2280.5", "LEVELS": "3",
              "OUTPUT_CRS": "EPSG:32740", "AOI": "55.1,55.2,-21.2,-21.1 [EPSG:4326]", "WINDOW": "1,2,3,4"}
    assert alg.parameterAsEnumString(params, "COST", context) == "mi"
    assert alg.parameterAsEnumString(params, "PATHS", context) == "8"
    assert alg.parameterAsBool(params, "LR_CHECK", context) is False
    assert alg.parameterAsBool({"LR_CHECK": "true"}, "LR_CHECK", context) is True
    assert alg.parameterAsDouble(params, "HEIGHT_MIN", context) == 2280.5
    assert alg.parameterAsInt(params, "LEVELS", context) == 3
    assert alg.parameterAsCrs(params, "OUTPUT_CRS", context).authid() == "EPSG:32740"
    extent = alg.parameterAsExtent(params, "AOI", context)
    assert (extent.xMinimum(), extent.yMaximum()) == pytest.approx((55.1, -21.1))
    assert alg.parameterAsString(params, "WINDOW", context) == "1,2,3,4"
    pair = shared_data / "s2p_pleiades_pair"
    ok, message = alg.checkParameterValues({**params, "REFERENCE_RASTER": str(pair / "img_01.tif"),
                                            "TARGET_RASTER": str(pair / "img_02.tif")}, context)
    assert ok, message
    cost = alg.parameterDefinition("COST")
    assert cost.checkValueIsAcceptable("mi") and not cost.checkValueIsAcceptable("nosuchcost")
    for alg in _algorithms(sarstereo_provider):  # every default survives as its Python string (batch files)
        for param in alg.parameterDefinitions():
            if param.defaultValue() is not None:
                assert param.valueAsPythonString(param.defaultValue(), context), f"{alg.id()} {param.name()}"


# --- real batches -------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def scenes(sarstereo_registered, small_scene_folder, tmp_path_factory):
    """Two small scenes: the session's (seed 42) and one made by sarstereo:simulatescene with seed 7."""
    second = tmp_path_factory.mktemp("batch-scene") / "seed7"
    processing.run("sarstereo:simulatescene", {"PRESET": "small", "SEED": 7, "OUTPUT_FOLDER": str(second)})
    return [Path(small_scene_folder), second]


def _sarrpc_params(scene: Path, out: Path, as_text: bool) -> dict:
    params = {"SAR_METADATA": str(scene / "sar.json"), "SAR_RASTER": str(scene / "sar.tif"),
              "DEM": str(scene / "dem.tif"), "DEM_DATUM": "auto", "GRID_SIZE": 12, "HEIGHT_LAYERS": 6,
              "OUTPUT_RPC": str(out / "sar_RPC.TXT"), "OUTPUT_RASTER": str(out / "sar.vrt"),
              "OUTPUT_REPORT": str(out / "fit.html")}
    if as_text:
        params.update(GRID_SIZE="12", HEIGHT_LAYERS="6", DEM_MARGIN="50")
    return params


def _sgm_params(shared_data, window: str, out: Path, as_text: bool) -> dict:
    src = shared_data / "s2p_pleiades_pair"
    params = {"REFERENCE_RASTER": str(src / "img_01.tif"), "TARGET_RASTER": str(src / "img_02.tif"),
              "HEIGHT_MIN": 2280, "HEIGHT_MAX": 2360, "WINDOW": window, "COST": "census", "LR_CHECK": True,
              "OUTPUT_LAS": str(out / "pc.las"), "OUTPUT_DSM": str(out / "dsm.tif"),
              "OUTPUT_HEIGHT": str(out / "height.tif")}
    if as_text:
        params.update(HEIGHT_MIN="2280", HEIGHT_MAX="2360", LR_CHECK="true", PATHS="16")
    return params


def run_as_batch(jobs, at_a_time: int = 2, timeout: float = 180.0):
    """Run ``[(algorithm id, parameters), ...]`` as the batch dialog does: background tasks in the task manager,
    ``at_a_time`` of them concurrently, each with its own context (the project's) and feedback.

    Returns (one (ok, results, log) per job, in order; the most tasks seen running at once).
    """
    from qgis.core import (
        QgsApplication,
        QgsProcessingAlgRunnerTask,
        QgsProcessingContext,
        QgsProcessingFeedback,
        QgsProject,
    )
    from qgis.PyQt.QtCore import QCoreApplication

    class Log(QgsProcessingFeedback):
        def __init__(self):
            super().__init__()
            self.lines = []

        def reportError(self, error, fatalError=False):
            self.lines.append(error)

        def pushInfo(self, info):
            self.lines.append(info)

    registry, manager = QgsApplication.processingRegistry(), QgsApplication.taskManager()
    out = [None] * len(jobs)
    keep = []  # QGIS keeps no Python references to these
    most = 0
    for start in range(0, len(jobs), at_a_time):
        batch = range(start, min(start + at_a_time, len(jobs)))
        for i in batch:
            alg_id, params = jobs[i]
            context = QgsProcessingContext()
            context.setProject(QgsProject.instance())
            feedback = Log()
            task = QgsProcessingAlgRunnerTask(registry.createAlgorithmById(alg_id), params, context, feedback)
            task.executed.connect(lambda ok, results, i=i, fb=feedback: out.__setitem__(i, (ok, results, fb.lines)))
            keep.append((context, feedback, task))
            manager.addTask(task)
        deadline = time.monotonic() + timeout
        while any(out[i] is None for i in batch):
            assert time.monotonic() < deadline, f"batch rows {list(batch)} did not finish in {timeout} s"
            most = max(most, manager.countActiveTasks())
            QCoreApplication.processEvents()
            time.sleep(0.01)
    return out, most


def _las_points(path):
    import laspy

    return laspy.read(path).points.array


def _rpc_normalisation(path):
    return [line for line in Path(path).read_text().splitlines() if re.match(r"\w+_(OFF|SCALE):", line)]


def _raster(path):
    return gdal.Open(str(path)).ReadAsArray()


@pytest.mark.slow
def test_sarrpc_and_sgm_batch_in_background_tasks(scenes, shared_data, tmp_path, find_leftovers):
    """Four sarrpc and sgmpointcloud rows, two at a time in worker threads, values as the batch's text: every
    output is there and the same as a sequential processing.run of the same row (SGM: bit for bit)."""
    jobs, sequential = [], []
    for n, scene in enumerate(scenes):
        seq, bat = tmp_path / f"seq-rpc{n}", tmp_path / f"batch-rpc{n}"
        seq.mkdir(), bat.mkdir()
        sequential.append(("sarstereo:sarrpc", processing.run("sarstereo:sarrpc", _sarrpc_params(scene, seq, False)),
                           seq))
        jobs.append(("sarstereo:sarrpc", _sarrpc_params(scene, bat, True)))
    for n, window in enumerate(SGM_WINDOWS):
        seq, bat = tmp_path / f"seq-sgm{n}", tmp_path / f"batch-sgm{n}"
        seq.mkdir(), bat.mkdir()
        sequential.append(("sarstereo:sgmpointcloud",
                           processing.run("sarstereo:sgmpointcloud", _sgm_params(shared_data, window, seq, False)),
                           seq))
        jobs.append(("sarstereo:sgmpointcloud", _sgm_params(shared_data, window, bat, True)))
    # interleaved, so that an RPC fit and a dense matching run at the same time as well as two matchings
    order = [0, 2, 1, 3]
    batch, most = run_as_batch([jobs[i] for i in order])
    assert most == 2  # rows really ran concurrently
    results = [None] * len(jobs)
    for i, row in zip(order, batch):
        results[i] = row
    for (alg_id, expected, seq), (ok, got, log) in zip(sequential, results):
        assert ok, f"{alg_id}: " + "\n".join(log)
        bat = Path(next(iter(v for k, v in got.items() if k.startswith("OUTPUT_")))).parent
        assert find_leftovers(bat) == []
        numbers = {k: v for k, v in expected.items() if not k.startswith("OUTPUT_")}
        if alg_id == "sarstereo:sarrpc":
            # the least-squares fit goes through multi-threaded BLAS, which sums in another order when it
            # runs beside another row (OpenBLAS falls back to fewer threads): residuals of ~1e-8 px then
            # agree to round-off, not bit for bit; the normalisation and the height range are exact
            assert {k: got[k] for k in numbers} == pytest.approx(numbers, abs=1e-6), alg_id
            for name in ("sar_RPC.TXT", "sar.vrt", "fit.html"):
                assert (bat / name).is_file(), name
            assert _rpc_normalisation(bat / "sar_RPC.TXT") == _rpc_normalisation(seq / "sar_RPC.TXT")
            assert (got["HEIGHT_MIN_USED"], got["HEIGHT_MAX_USED"]) == (numbers["HEIGHT_MIN_USED"],
                                                                       numbers["HEIGHT_MAX_USED"])
        else:  # the matching is bit-identical however it is scheduled
            assert {k: got[k] for k in numbers} == numbers, alg_id
            for name in ("pc.las", "dsm.tif", "height.tif"):
                assert (bat / name).is_file(), name
            a, b = _las_points(seq / "pc.las"), _las_points(bat / "pc.las")
            assert a.dtype == b.dtype and a.size == b.size > 0 and a.tobytes() == b.tobytes()
            np.testing.assert_array_equal(_raster(seq / "height.tif"), _raster(bat / "height.tif"))
            np.testing.assert_array_equal(_raster(seq / "dsm.tif"), _raster(bat / "dsm.tif"))
    # the two scenes and the two windows differ: the rows did not share state
    rpc0, rpc1 = (tmp_path / f"batch-rpc{n}" / "sar_RPC.TXT" for n in (0, 1))
    assert rpc0.read_text() != rpc1.read_text()
    assert results[2][1]["N_POINTS"] != results[3][1]["N_POINTS"] or not np.array_equal(
        _raster(tmp_path / "batch-sgm0" / "height.tif"), _raster(tmp_path / "batch-sgm1" / "height.tif"))


@pytest.mark.slow
def test_sarrpc_on_two_scenes_through_qgis_process(scenes, qgis_profile, tmp_path):
    """qgis_process (3.22 has no batch mode, and no JSON parameters on stdin): one invocation per row in a loop,
    the parameters as text; each gives what processing.run gives."""
    import qgis_env

    for n, scene in enumerate(scenes):
        seq, cli = tmp_path / f"seq{n}", tmp_path / f"cli{n}"
        seq.mkdir(), cli.mkdir()
        expected = processing.run("sarstereo:sarrpc", _sarrpc_params(scene, seq, False))
        got = qgis_env.run_algorithm("sarstereo:sarrpc", _sarrpc_params(scene, cli, True), qgis_profile)["results"]
        # another process: the least-squares fit may sum in another order (BLAS threads), so the residuals
        # (~1e-7 px) agree to round-off only; the normalisation (offsets, scales) is exact
        for key in ("CHECK_MAX_PX", "CHECK_RMS_ROW_PX", "CHECK_RMS_COL_PX", "FIT_MAX_PX"):
            assert got[key] == pytest.approx(expected[key], abs=1e-5), key
        assert (got["HEIGHT_MIN_USED"], got["HEIGHT_MAX_USED"]) == (expected["HEIGHT_MIN_USED"],
                                                                   expected["HEIGHT_MAX_USED"])
        assert _rpc_normalisation(cli / "sar_RPC.TXT") == _rpc_normalisation(seq / "sar_RPC.TXT")
        assert (cli / "sar.vrt").is_file() and (cli / "fit.html").is_file()
