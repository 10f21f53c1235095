"""The install hint names QGIS's own Python, not whatever sys.executable is (a pyenv shim, a venv)."""

import os
import shlex
import subprocess
import sys

import pytest

from sar_optical_stereo.core.dependencies import DEPENDENCIES, pip_command, qgis_python


def test_the_hint_names_the_interpreter_that_owns_this_python(monkeypatch):
    monkeypatch.setattr(sys, "executable", "/root/.pyenv/shims/python3")  # what the review saw printed
    command = pip_command([DEPENDENCIES["numba"]], platform="linux")
    exe = qgis_python()
    assert command.startswith(f'"{exe}" -m pip install --user ') and '"numba==' in command and "pyenv" not in command
    assert os.path.realpath(exe).startswith(os.path.realpath(sys.base_exec_prefix))
    # and it is the same Python: same version, same standard library
    out = subprocess.run([exe, "-c", "import sys, os; print(sys.version_info[:2], os.__file__)"],
                         capture_output=True, text=True, check=True).stdout
    assert str(tuple(sys.version_info[:2])) in out and os.path.dirname(os.__file__) in out


def test_pep_668_is_read_from_the_standard_library_of_this_python():
    """Debian 12's /usr/lib/python3.11 and Debian 13's /usr/lib/python3.13 carry EXTERNALLY-MANAGED."""
    from sar_optical_stereo.core.dependencies import externally_managed

    marker = os.path.join(sys.base_prefix, "lib", f"python{sys.version_info.major}.{sys.version_info.minor}",
                          "EXTERNALLY-MANAGED")
    assert externally_managed() == os.path.isfile(marker)


@pytest.mark.slow
def test_the_hint_installs_on_this_system(tmp_path):
    """The command the plugin prints, run as printed with pip's --dry-run into an empty user base: pip accepts
    it (PEP 668 included) and would install the three packages at the tested versions beside QGIS's numpy,
    never another numpy."""
    missing = [DEPENDENCIES[m] for m in ("numba", "cv2", "laspy")]
    args = shlex.split(pip_command(missing))
    env = dict(os.environ, PYTHONUSERBASE=str(tmp_path / "userbase"), PIP_DISABLE_PIP_VERSION_CHECK="1")
    proc = subprocess.run(args[:4] + ["--dry-run"] + args[4:], capture_output=True, text=True, env=env,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (would,) = [line for line in proc.stdout.splitlines() if line.startswith("Would install")]
    names = {item.rpartition("-")[0].lower() for item in would.split()[2:]}
    assert {"numba", "opencv-python-headless", "laspy"} <= names and "numpy" not in names, would
    for dep in missing:
        assert f"{dep.requirement.split('[')[0]}-{dep.tested}" in would
    assert not (tmp_path / "userbase").exists()  # a dry run wrote nothing
