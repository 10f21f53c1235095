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
    cmd = deps.pip_command(missing, platform="linux")
    assert "-m pip install --user" in cmd
    assert '"numba"' in cmd and '"laspy[lazrs]"' in cmd
    assert f'"numpy=={np.__version__}"' in cmd
    win = deps.pip_command(missing, platform="win32")
    assert win.startswith("python -m pip install") and "OSGeo4W" in win
    assert deps.pip_command([]) == ""
