"""qgis_process on a throw-away profile with the plugin enabled (as users script it)."""

import json

import pytest
import qgis_env

pytestmark = pytest.mark.slow


def _gdal_message_left(line: str) -> bool:
    """A GDAL message on stderr that the plugin's filter should have dropped or that says something is wrong.

    QGIS 3.40 (not 3.22) pushes its own GDAL error handler around the transformer it tries for a raster
    without geotransform, and that handler prints "GDAL ERROR 1: Unable to compute a transformation ..." with
    std::cerr: a handler pushed for one call comes before the process-wide one a plugin can set, so no plugin
    can drop it.  That line, from QGIS itself, is the one allowed; GDAL's own "ERROR n:" lines (what the
    plugin's filter prints for every real message) are not."""
    from qgis.core import Qgis

    if line.startswith("GDAL ERROR 1: Unable to compute a transformation") and Qgis.QGIS_VERSION_INT >= 34000:
        return False
    return "ERROR 1" in line or "Unable to compute a transformation" in line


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


def test_names_not_indexes_and_no_stray_gdal_errors(qgis_profile, tmp_path):
    """What the README documents, as a user types it: PRESET=small, ORDER=3, DEM_DATUM=auto.  And the GDAL
    message "ERROR 1: Unable to compute a transformation..." that every successful sarrpc/attachrpc run printed
    (QGIS loading a pixel-space raster as a layer) is gone."""
    scene = tmp_path / "scene"
    sim = qgis_env.qgis_process(["--json", "run", "sarstereo:simulatescene", "--", "PRESET=small",
                                 "SAR_PASS=ascending", "SAR_LOOK=left", f"OUTPUT_FOLDER={scene}"], qgis_profile)
    assert sim.returncode == 0, sim.stdout + sim.stderr
    assert json.loads(sim.stdout[sim.stdout.find("{"):])["results"]["N_TIE_POINTS"] == 16
    truth = json.loads((scene / "truth.json").read_text())
    assert truth["parameters"]["sar_pass"] == "ascending" and truth["parameters"]["sar_look"] == "left"
    rpc = qgis_env.qgis_process(["run", "sarstereo:sarrpc", "--", f"SAR_METADATA={scene / 'sar.json'}",
                                 f"SAR_RASTER={scene / 'sar.tif'}", f"DEM={scene / 'dem.tif'}", "DEM_DATUM=auto",
                                 f"OUTPUT_RPC={tmp_path / 'sar_RPC.TXT'}", f"OUTPUT_RASTER={tmp_path / 'sar.vrt'}"],
                                qgis_profile)
    assert rpc.returncode == 0, rpc.stdout + rpc.stderr
    attach = qgis_env.qgis_process(["run", "sarstereo:attachrpc", "--", f"RASTER={scene / 'sar.tif'}",
                                    f"RPC_FILE={tmp_path / 'sar_RPC.TXT'}", f"OUTPUT_RASTER={tmp_path / 'a.vrt'}"],
                                   qgis_profile)
    assert attach.returncode == 0, attach.stdout + attach.stderr
    for proc in (sim, rpc, attach):
        assert [line for line in proc.stderr.splitlines() if _gdal_message_left(line)] == [], proc.stderr
    bad = qgis_env.qgis_process(["run", "sarstereo:simulatescene", "--", "PRESET=1", f"OUTPUT_FOLDER={scene}2"],
                                qgis_profile)
    assert bad.returncode != 0 and "PRESET" in bad.stdout + bad.stderr  # an index is no name
