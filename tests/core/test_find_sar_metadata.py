"""core.sar.readers.find_sar_metadata: the SAR product metadata beside a raster (what sarrpc reads)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sar_optical_stereo.core.sar.generic import FORMAT_ID
from sar_optical_stereo.core.sar.readers import find_sar_metadata, read_sar_metadata


def _generic_json(path: Path) -> Path:
    path.write_text(f'{{"format": "{FORMAT_ID}", "version": 1}}', encoding="utf-8")
    return path


def test_simulator_json_beside_the_raster(tmp_path):
    (tmp_path / "sar.tif").write_bytes(b"")
    meta = _generic_json(tmp_path / "sar.json")
    (tmp_path / "truth.json").write_text('{"format": "sarstereo-simulation-truth"}', encoding="utf-8")
    assert find_sar_metadata(tmp_path / "sar.tif") == meta
    # the only generic JSON of the folder serves a raster of another name too (a VRT of sar.tif)
    assert find_sar_metadata(tmp_path / "sar_amplitude.vrt") == meta


def test_optical_raster_alone_has_none(tmp_path, shared_data):
    (tmp_path / "optical.tif").write_bytes(b"")
    (tmp_path / "config.json").write_text('{"roi": 1}', encoding="utf-8")
    assert find_sar_metadata(tmp_path / "optical.tif") is None
    assert find_sar_metadata(shared_data / "s2p_pleiades_pair" / "img_01.tif") is None


def test_two_generic_jsons_and_none_named_like_the_raster_is_ambiguous(tmp_path):
    _generic_json(tmp_path / "a.json")
    _generic_json(tmp_path / "b.json")
    assert find_sar_metadata(tmp_path / "image.tif") is None
    assert find_sar_metadata(tmp_path / "b.tif") == tmp_path / "b.json"


def test_sentinel1_measurement_raster_in_its_safe(tmp_path, shared_data):
    real = next((shared_data / "s1_annotation").glob("S1A_S3_SLC*.SAFE"))
    safe = tmp_path / real.name
    safe.mkdir()
    (safe / "manifest.safe").symlink_to(real / "manifest.safe")
    (safe / "annotation").symlink_to(real / "annotation")
    (safe / "measurement").mkdir()
    raster = safe / "measurement" / "s1a-s3-slc-vh-20210401t152855-20210401t152914-037258-04638e-001.tiff"
    raster.write_bytes(b"")
    assert find_sar_metadata(raster) == safe
    assert read_sar_metadata(find_sar_metadata(raster), "VH").image_size == (18998, 36895)  # px, MANIFEST.md
    # a raster beside the SAFE folder (unzipped next to it) finds it too
    assert find_sar_metadata(tmp_path / "amplitude.tif") == safe


def test_terrasarx_image_in_its_product_folder(tmp_path):
    product = tmp_path / "TSX1_SAR__SSC"
    (product / "IMAGEDATA").mkdir(parents=True)
    main = product / "TSX1_SAR__SSC.xml"
    main.write_text('<?xml version="1.0"?>\n<level1Product></level1Product>\n', encoding="utf-8")
    (product / "other.xml").write_text('<?xml version="1.0"?>\n<other/>\n', encoding="utf-8")
    assert find_sar_metadata(product / "IMAGEDATA" / "IMAGE_HH_SRA_strip_011.cos") == main


@pytest.mark.parametrize("missing", ["no/such/folder/sar.tif"])
def test_missing_folder(tmp_path, missing):
    assert find_sar_metadata(tmp_path / missing) is None
