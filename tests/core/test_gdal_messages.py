"""GDAL's expected pixel-space message is dropped in headless runs; every other message still shows."""

import pytest
from osgeo import gdal

from sar_optical_stereo.core.io.gdal_messages import (
    install_filtered_handler,
    is_expected,
    uninstall_filtered_handler,
)


@pytest.fixture(params=["exceptions", "no exceptions"])
def exceptions_mode(request):
    """QGIS's Python session has gdal.UseExceptions() on; scripts may have it off."""
    before = gdal.GetUseExceptions()
    if request.param == "exceptions":
        gdal.UseExceptions()
    else:
        gdal.DontUseExceptions()
    yield request.param
    if before:
        gdal.UseExceptions()
    else:
        gdal.DontUseExceptions()


def test_only_the_expected_message_is_dropped(tmp_path, capfd, exceptions_mode):
    path = tmp_path / "pixels.tif"
    gdal.GetDriverByName("GTiff").Create(str(path), 4, 4, 1).FlushCache()
    raised = []
    assert install_filtered_handler()
    try:
        assert not install_filtered_handler()  # once
        ds = gdal.Open(str(path))
        try:
            gdal.Transformer(ds, None, [])  # GDAL: "Unable to compute a transformation ... no GCPs"
        except RuntimeError:
            pass
        assert is_expected(gdal.GetLastErrorMsg())
        try:  # a real error
            gdal.Open(str(tmp_path / "missing.tif"))
        except RuntimeError as err:
            raised.append(str(err))
        gdal.Error(gdal.CE_Warning, 1, "a real warning")
    finally:
        uninstall_filtered_handler()
    err = capfd.readouterr().err  # file descriptor 2: GDAL 3.10 prints a warning under UseExceptions itself
    assert "Unable to compute a transformation" not in err
    assert "Warning 1: a real warning" in err
    if exceptions_mode == "exceptions":
        # the failure reaches the caller as the exception; GDAL 3.6's bindings print it as well ("ERROR 4: ..."),
        # 3.10's do not (a failure under UseExceptions goes to the exception only)
        assert len(raised) == 1 and "missing.tif" in raised[0]
        assert "ERROR 4: " not in err or "missing.tif" in err
    else:  # no exception: GDAL's message on stderr is all the user gets, and it is there
        assert raised == [] and "ERROR 4: " in err and "missing.tif" in err
