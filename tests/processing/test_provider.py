"""The provider as QGIS sees it: registration, identity, models, running an algorithm."""

from pathlib import Path

import processing
import pytest
from qgis.core import (
    QgsApplication,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingFeedback,
    QgsProcessingModelAlgorithm,
    QgsProcessingModelChildAlgorithm,
    QgsProcessingModelOutput,
)
from qgis.PyQt.QtCore import QUrl

from sar_optical_stereo.processing_provider.algorithms import algorithm_classes
from sar_optical_stereo.processing_provider.algorithms.check_installation import (
    CheckInstallationAlgorithm,
)
from sar_optical_stereo.processing_provider.provider import SarStereoProvider


def test_provider_identity(sarstereo_provider):
    assert sarstereo_provider.id() == "sarstereo"
    assert sarstereo_provider.name() == "SAR-Optical Stereo"
    assert not sarstereo_provider.icon().isNull()
    assert Path(sarstereo_provider.svgIconPath()).is_file()
    ids = {a.id() for a in sarstereo_provider.algorithms()}
    assert "sarstereo:checkinstallation" in ids
    assert len(ids) >= len(algorithm_classes())


def test_every_algorithm_is_complete(sarstereo_provider):
    for alg in sarstereo_provider.algorithms():
        if isinstance(alg, QgsProcessingModelAlgorithm):
            continue
        assert alg.name() == alg.name().lower() and " " not in alg.name()
        assert alg.displayName() and alg.group() and alg.groupId()
        assert len(alg.shortHelpString()) > 80, alg.id()
        assert not alg.icon().isNull(), alg.id()
        # help leads to the plugin's own guide, shipped with it: its HTML page (tests/processing/test_help.py), or
        # before the pages are built (make help-pages) the README's section
        url = QUrl(alg.helpUrl())
        assert url.isLocalFile() and Path(url.toLocalFile()).is_file(), alg.helpUrl()
        if url.fragment():
            assert f'<a id="{url.fragment()}"></a>' in Path(url.toLocalFile()).read_text(encoding="utf-8"), alg.id()
        else:
            assert Path(url.toLocalFile()).name == f"{alg.name()}.html", alg.id()
        for param in alg.parameterDefinitions():
            assert param.description(), (alg.id(), param.name())
            assert param.name() == param.name().upper(), (alg.id(), param.name())
            # the dialog adds "[optional]" itself: descriptions must not say it again
            assert "optional" not in param.description().lower(), (alg.id(), param.name(), param.description())
        assert alg.createInstance().name() == alg.name()


def test_enum_parameters_take_their_documented_names(sarstereo_provider):
    """qgis_process, batch and models pass enum values by name (PRESET=small), and the help lists the names."""
    from qgis.core import QgsProcessingParameterEnum

    seen = 0
    for alg in sarstereo_provider.algorithms():
        if isinstance(alg, QgsProcessingModelAlgorithm):
            continue
        for param in alg.parameterDefinitions():
            if not isinstance(param, QgsProcessingParameterEnum):
                continue
            seen += 1
            assert param.usesStaticStrings(), (alg.id(), param.name())
            assert param.defaultValue() in param.options(), (alg.id(), param.name())
            assert param.checkValueIsAcceptable(param.options()[-1]), (alg.id(), param.name())
            text = alg.shortHelpString() + param.description()
            assert all(option in text for option in param.options()), (alg.id(), param.name(), param.options())
    assert seen >= 6  # DEM_DATUM, ORDER, REGULARISATION, PRESET, SAR_PASS, SAR_LOOK


def test_run_check_installation(sarstereo_provider, tmp_path):
    report = tmp_path / "check.html"
    result = processing.run("sarstereo:checkinstallation", {"OUTPUT_REPORT": str(report)})
    assert result["N_FAILED"] == 0
    assert result["N_CHECKS"] == 7
    html = report.read_text(encoding="utf-8")
    assert "GDAL" in html and "RPC transformer verified" in html
    assert [p.name for p in tmp_path.iterdir()] == ["check.html"]


class _NeedsNumba(CheckInstallationAlgorithm):
    REQUIRES = ("numba", "laspy")

    def name(self):
        return "needsnumba"


def test_missing_dependency_disables_algorithm_with_pip_hint(monkeypatch, tmp_path):
    alg = _NeedsNumba()
    alg.initAlgorithm()
    assert alg.canExecute() == (True, "")
    import sys

    monkeypatch.setitem(sys.modules, "numba", None)
    ok, message = alg.canExecute()
    assert not ok
    assert "numba" in message and "pip install" in message and "numpy==" in message
    context, feedback = QgsProcessingContext(), QgsProcessingFeedback()
    with pytest.raises(QgsProcessingException, match="numba"):
        alg.processAlgorithm({"OUTPUT_REPORT": str(tmp_path / "r.html")}, context, feedback)
    assert list(tmp_path.iterdir()) == []


class _TestProvider(SarStereoProvider):
    def id(self):
        return "sarstereotest"


def _write_model(path: Path):
    model = QgsProcessingModelAlgorithm("shipped_check", "sarstereotest")
    child = QgsProcessingModelChildAlgorithm("sarstereo:checkinstallation")
    child.setChildId("check")
    out = QgsProcessingModelOutput("report", "report")
    out.setChildId("check")
    out.setChildOutputName("OUTPUT_REPORT")
    child.setModelOutputs({"report": out})
    model.addChildAlgorithm(child)
    assert model.toFile(str(path))


def test_provider_loads_shipped_models(sarstereo_provider, tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    _write_model(models / "shipped_check.model3")
    (models / "broken.model3").write_text("<not a model")
    provider = _TestProvider(models_dir=models)
    registry = QgsApplication.processingRegistry()
    assert registry.addProvider(provider)
    try:
        ids = {a.id() for a in provider.algorithms()}
        assert "sarstereotest:shipped_check" in ids
        assert "sarstereotest:checkinstallation" in ids
        assert len(provider.model_errors) == 1 and "broken.model3" in provider.model_errors[0]
        report = tmp_path / "model_report.html"
        # the model output's parameter: "check:report" as QGIS 3.22 names it, "report" in a model QGIS 3.40
        # writes itself (its internal_version Version2; test_model.py)
        (name,) = [p.name() for p in registry.algorithmById("sarstereotest:shipped_check")
                   .destinationParameterDefinitions()]
        assert name in ("check:report", "report")
        result = processing.run("sarstereotest:shipped_check", {name: str(report)})
        assert Path(result[name]) == report and report.is_file()
    finally:
        registry.removeProvider(provider)


class _Buggy(CheckInstallationAlgorithm):
    def name(self):
        return "buggy"

    def compute(self, parameters, context, feedback, progress):
        raise ZeroDivisionError("division by zero")


def test_an_unexpected_error_becomes_a_clear_processing_error(tmp_path):
    alg = _Buggy()
    alg.initAlgorithm()
    with pytest.raises(QgsProcessingException, match=r"Unexpected error \(ZeroDivisionError: division by zero\)"):
        alg.processAlgorithm({}, QgsProcessingContext(), QgsProcessingFeedback())


def test_provider_loads_every_algorithm_without_the_optional_packages(run_python):
    """A QGIS whose Python lacks numba, OpenCV, laspy and dask still offers every algorithm (they say what to
    install when run): nothing imports those at module level."""
    code = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('cv2', 'numba', 'laspy', 'lazrs', 'dask', 'distributed'):
            raise ImportError('blocked ' + name)
sys.meta_path.insert(0, Block())
from qgis.core import QgsApplication
app = QgsApplication([], False)
app.initQgis()
from sar_optical_stereo.processing_provider.provider import SarStereoProvider
provider = SarStereoProvider()
provider.loadAlgorithms()
blocked = sorted(m for m in sys.modules if m.split('.')[0] in ('cv2', 'numba', 'laspy', 'dask', 'distributed'))
print('ALGS', ' '.join(sorted(a.name() for a in provider.algorithms())), 'BLOCKED', blocked)
"""
    proc = run_python(code, env={"QT_QPA_PLATFORM": "offscreen"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("ALGS"))
    for name in ("sgmpointcloud", "despeckle", "sarrpc", "blockadjustment", "epipolarcurves"):
        assert name in line.split(), line
    assert line.endswith("BLOCKED []"), line
