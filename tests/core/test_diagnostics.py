import sys

from sar_optical_stereo.core import diagnostics


def test_every_check_passes_here():
    result = diagnostics.check_installation()
    names = [c.name for c in result.checks]
    assert names == ["numpy", "scipy", "GDAL", "pyproj / PROJ", "numba", "OpenCV (cv2)", "laspy"]
    assert result.failed == [], [(c.name, c.detail) for c in result.failed]
    assert result.pip == ""


def test_a_failing_check_is_reported_not_raised(monkeypatch):
    def broken():
        raise RuntimeError("simulated breakage")

    monkeypatch.setattr(diagnostics, "_CHECKS", [("numpy", diagnostics._check_numpy), ("GDAL", broken)])
    result = diagnostics.check_installation()
    assert [c.ok for c in result.checks] == [True, False]
    assert "simulated breakage" in result.checks[1].detail
    html = diagnostics.installation_report(result).to_html()
    assert "FAILED" in html


def test_dask_is_reported_as_optional_not_as_missing(monkeypatch):
    monkeypatch.setattr(diagnostics, "_CHECKS", [("numpy", diagnostics._check_numpy)])
    html = diagnostics.installation_report(diagnostics.check_installation()).to_html()
    assert html.count("optional, only for DASK_SCHEDULER") == 2  # dask and distributed, installed here
    assert "Not installed, optional" not in html

    monkeypatch.setitem(sys.modules, "dask", None)  # what `import dask` sees where it is not installed
    monkeypatch.setitem(sys.modules, "distributed", None)
    result = diagnostics.check_installation()
    assert result.failed == [] and result.pip == ""  # no algorithm is disabled for want of dask
    assert '"dask==2026.11.0" "distributed==2026.11.0"' in result.optional_pip
    html = diagnostics.installation_report(result).to_html()
    assert "Missing packages" not in html
    assert "Not installed, optional: dask, distributed, needed only for DASK_SCHEDULER" in html
