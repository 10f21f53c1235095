import os
from pathlib import Path

import pytest

from sar_optical_stereo.core.errors import Cancelled, OutputError
from sar_optical_stereo.core.io.outputs import OutputSet, atomic_folder, atomic_output


def test_success_renames_file_and_sidecars(tmp_path):
    final = tmp_path / "dsm.tif"
    with atomic_output(final) as tmp:
        assert tmp.parent == tmp_path
        assert tmp.suffix == ".tif" and tmp.name != final.name
        tmp.write_bytes(b"main")
        Path(str(tmp) + ".aux.xml").write_text("<aux/>")
        assert not final.exists()
    assert final.read_bytes() == b"main"
    assert (tmp_path / "dsm.tif.aux.xml").read_text() == "<aux/>"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dsm.tif", "dsm.tif.aux.xml"]


def test_error_leaves_nothing_and_keeps_existing_file(tmp_path, find_leftovers):
    final = tmp_path / "out.txt"
    final.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_output(final) as tmp:
            tmp.write_text("half")
            raise RuntimeError("writer failed")
    assert final.read_text() == "old"
    assert find_leftovers(tmp_path) == []


def test_cancel_leaves_nothing(tmp_path, find_leftovers):
    with pytest.raises(Cancelled):
        with atomic_output(tmp_path / "x.las") as tmp:
            tmp.write_bytes(b"12")
            raise Cancelled()
    assert list(tmp_path.iterdir()) == []
    assert find_leftovers(tmp_path) == []


def test_writer_that_writes_nothing_is_an_error(tmp_path):
    with pytest.raises(OutputError, match="did not create"):
        with atomic_output(tmp_path / "x.txt"):
            pass


def test_output_set_commits_together(tmp_path, find_leftovers):
    with OutputSet() as outs:
        a = outs.add(tmp_path / "scene_RPC.TXT")
        b = outs.add(tmp_path / "scene.vrt")
        a.write_text("rpc")
        b.write_text("vrt")
    assert (tmp_path / "scene_RPC.TXT").read_text() == "rpc"
    assert (tmp_path / "scene.vrt").read_text() == "vrt"
    with pytest.raises(ValueError):
        with OutputSet() as outs:
            outs.add(tmp_path / "new.vrt").write_text("x")
            raise ValueError
    assert not (tmp_path / "new.vrt").exists()
    assert find_leftovers(tmp_path) == []


def test_gdal_writes_through_temporary_name(tmp_path):
    from osgeo import gdal

    final = tmp_path / "img.tif"
    with atomic_output(final) as tmp:
        ds = gdal.GetDriverByName("GTiff").Create(str(tmp), 4, 3, 1, gdal.GDT_Byte)
        ds.GetRasterBand(1).Fill(7)
        ds.GetRasterBand(1).ComputeStatistics(False)  # makes GDAL write .aux.xml
        ds = None
    ds = gdal.Open(str(final))
    assert ds.RasterXSize == 4 and ds.GetRasterBand(1).ReadAsArray().max() == 7
    assert sorted(p.name for p in tmp_path.iterdir()) in (["img.tif"], ["img.tif", "img.tif.aux.xml"])


def test_unwritable_folder_is_a_clear_error(tmp_path):
    if os.geteuid() == 0:
        target = Path("/proc/sarstereo-test/out.txt")  # not creatable even for root
    else:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        target = locked / "out.txt"
    with pytest.raises(OutputError, match="folder"):
        with atomic_output(target):
            pass


def test_existing_folder_as_output_is_refused(tmp_path):
    (tmp_path / "d").mkdir()
    with pytest.raises(OutputError, match="existing folder"):
        with atomic_output(tmp_path / "d"):
            pass


def test_atomic_folder(tmp_path, find_leftovers):
    folder = tmp_path / "scene"
    with atomic_folder(folder) as work:
        (work / "a.tif").write_text("a")
        (work / "sub").mkdir()
        (work / "sub" / "b.png").write_text("b")
        assert not (folder / "a.tif").exists()
    assert (folder / "a.tif").read_text() == "a"
    assert (folder / "sub" / "b.png").read_text() == "b"
    with pytest.raises(Cancelled):
        with atomic_folder(folder) as work:
            (work / "a.tif").write_text("new")
            raise Cancelled()
    assert (folder / "a.tif").read_text() == "a"
    assert find_leftovers(folder) == []
