"""qgis_process on a throw-away profile with the plugin enabled (as users script it)."""

import json

import pytest
import qgis_env

pytestmark = pytest.mark.slow


def test_list_shows_provider_and_algorithms(qgis_profile):
    proc = qgis_env.qgis_process(["--json", "list"], qgis_profile)
    assert proc.returncode == 0, proc.stderr
    listing = json.loads(proc.stdout[proc.stdout.find("{"):])
    providers = listing["providers"]
    assert "sarstereo" in providers, sorted(providers)
    ours = providers["sarstereo"]
    assert ours["name"] == "SAR-Optical Stereo"
    assert "sarstereo:checkinstallation" in ours["algorithms"]


def test_run_an_algorithm(qgis_profile, tmp_path):
    out = tmp_path / "check.html"
    result = qgis_env.run_algorithm("sarstereo:checkinstallation", {"OUTPUT_REPORT": out}, qgis_profile)
    assert result["results"]["N_FAILED"] == 0
    assert out.is_file()


def test_help_describes_parameters(qgis_profile):
    proc = qgis_env.qgis_process(["help", "sarstereo:checkinstallation"], qgis_profile)
    assert proc.returncode == 0
    assert "OUTPUT_REPORT" in proc.stdout and "Checks that every library" in proc.stdout
