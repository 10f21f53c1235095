"""`make package` builds a zip QGIS installs: plugin files only, translations compiled."""

import zipfile

import package
import pytest
import qgis_env

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def plugin_zip(tmp_path_factory, repo):
    import shutil

    if shutil.which("lrelease") is None:
        pytest.skip("lrelease (qttools5-dev-tools) is not installed; make test installs it")
    return package.build(tmp_path_factory.mktemp("dist"))


def test_zip_holds_plugin_files_only(plugin_zip):
    with zipfile.ZipFile(plugin_zip) as zf:
        names = zf.namelist()
    assert plugin_zip.name == f"sar_optical_stereo-{package.plugin_version()}.zip"
    assert all(n.startswith("sar_optical_stereo/") for n in names)
    rel = [n.split("/", 1)[1] for n in names]
    for required in ("metadata.txt", "__init__.py", "icon.png", "LICENSE",
                     "plugin/main.py", "processing_provider/provider.py", "core/progress.py",
                     "i18n/sar_optical_stereo_de.qm", "resources/icons/sarstereo.svg"):
        assert required in rel, required
    top = {r.split("/")[0] for r in rel}
    assert top.isdisjoint({"tests", "benchmarks", "tools", ".git", ".venv", ".ci", "build", "dist"})
    assert not any("__pycache__" in r or r.endswith(".pyc") for r in rel)


def test_zip_installs_and_loads_in_qgis_process(plugin_zip, tmp_path):
    config = tmp_path / "config"
    plugins = config / "profiles" / "default" / "python" / "plugins"
    plugins.mkdir(parents=True)
    with zipfile.ZipFile(plugin_zip) as zf:  # what QGIS's "Install from ZIP" does
        zf.extractall(plugins)
    qgis_env.make_profile(config, plugins / "sar_optical_stereo", link=False)
    proc = qgis_env.qgis_process(["list"], config)
    assert proc.returncode == 0, proc.stderr
    assert "sarstereo:checkinstallation" in proc.stdout
    result = qgis_env.run_algorithm("sarstereo:checkinstallation",
                                    {"OUTPUT_REPORT": tmp_path / "r.html"}, config)
    assert result["results"]["N_FAILED"] == 0


def test_metadata_declares_the_qgis_this_suite_runs_on(repo):
    """qgisMinimumVersion..qgisMaximumVersion covers the QGIS this suite passes on (3.22, 3.40 and 3.44 are
    run: make test, test-debian13, test-debian-testing); a newer QGIS fails here until it is run and added."""
    import configparser

    from qgis.core import Qgis

    meta = configparser.ConfigParser()
    meta.read(repo / "metadata.txt", encoding="utf-8")
    version = (Qgis.QGIS_VERSION_INT // 10000, Qgis.QGIS_VERSION_INT // 100 % 100)
    low = tuple(int(p) for p in meta["general"]["qgisMinimumVersion"].split("."))
    high = tuple(int(p) for p in meta["general"]["qgisMaximumVersion"].split("."))
    assert (low, high) == ((3, 22), (3, 44))
    assert low <= version <= high, version
