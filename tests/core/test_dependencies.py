import sys

import numpy as np

from sar_optical_stereo.core import dependencies as deps


def test_is_available_for_present_and_absent_modules(monkeypatch):
    assert deps.is_available("numpy")
    assert not deps.is_available("no_such_module_sarstereo")
    monkeypatch.setitem(sys.modules, "laspy", None)  # what `import laspy` sees as missing
    assert not deps.is_available("laspy")


def test_find_missing_names_packages(monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)
    monkeypatch.setitem(sys.modules, "cv2", None)
    missing = deps.find_missing()
    assert [d.requirement for d in missing] == ["numba", "opencv-python-headless"]
    assert deps.find_missing(["laspy"]) == []


def test_pip_command_pins_numpy_and_lists_packages():
    missing = [deps.DEPENDENCIES["numba"], deps.DEPENDENCIES["laspy"]]
    cmd = deps.pip_command(missing, platform="linux", managed=False)
    assert "-m pip install --user " in cmd and "--break-system-packages" not in cmd
    assert '"numba==0.68.1"' in cmd and '"laspy[lazrs]==2.7.0"' in cmd
    assert f'"numpy=={np.__version__}"' in cmd
    # PEP 668 (Debian 12 and 13): pip refuses --user into the system Python without the flag
    managed = deps.pip_command(missing, platform="linux", managed=True)
    assert "-m pip install --user --break-system-packages " in managed
    win = deps.pip_command(missing, platform="win32")
    assert win.startswith("python -m pip install") and "OSGeo4W" in win and "--break" not in win
    assert deps.pip_command([]) == ""


def test_the_tested_versions_are_what_the_requirements_pin(repo):
    """The hint asks for the versions the suite runs with: those of requirements*.txt."""
    pins = {}
    for name in ("requirements.txt", "requirements-optional.txt"):
        for line in (repo / name).read_text().splitlines():
            line = line.split("#")[0].strip()
            if "==" in line:
                req, version = line.split("==")
                pins[req.split("[")[0]] = version
    for dep in deps.DEPENDENCIES.values():
        assert pins[dep.requirement.split("[")[0]] == dep.tested, dep
