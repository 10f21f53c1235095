"""Generic SAR geometry JSON: exact round trips, the documented example, errors, and the dispatcher."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from sar_optical_stereo.core.errors import MetadataError
from sar_optical_stereo.core.geodesy import SPEED_OF_LIGHT
from sar_optical_stereo.core.sar import KNOWN_FORMATS, read_generic_json, read_sar_metadata, write_generic_json
from sar_optical_stereo.core.sar.generic import FORMAT_ID, geometry_to_dict
from sar_optical_stereo.core.sar.geometry import DopplerCentroid, GroundRangeConversion, SarGeometry
from sar_optical_stereo.core.sar.synthetic import CircularOrbitModel, stripmap_geometry

REPO = Path(__file__).resolve().parents[2]


def _orbit(**kwargs):
    model = CircularOrbitModel("2021-04-01T12:00:00.123456789Z", altitude_m=620e3, node_lon_deg=-40.0,
                               arg_latitude_deg=20.0)
    return model.orbit(-60, 60, 10.0, **kwargs)


def _geometries():
    orbit = _orbit()
    slant = stripmap_geometry(orbit, first_line_s=-3.333333333, line_interval=1 / 1924.956266475204,
                              near_range_m=812345.678901, range_spacing_m=2.3297, name="slant")
    ground = SarGeometry(
        orbit=_orbit(method="lagrange"), first_line_time=orbit.utc(-4.0), line_interval=1.498376640333055e-3,
        near_range_time=2 * 800e3 / SPEED_OF_LIGHT, range_sampling_rate=64.34523812571428e6, n_lines=5000,
        n_samples=8000, wavelength=0.05546576, look_side="left", kind="ground", ground_range_spacing=10.0,
        ground_range_conversions=(
            GroundRangeConversion(orbit.utc(-2.0), "ground_to_slant", 0.0, (8.009428521087262e5, 0.5098893508614948,
                                                                            5.292700001703655e-07, -3.39e-13)),
            GroundRangeConversion(orbit.utc(2.0), "ground_to_slant", 0.0, (8.0094285e5, 0.50989, 5.2927e-07))),
        doppler_centroids=(DopplerCentroid(orbit.utc(0.0), 5.35e-3, (-4.81129, -1649.799, 850700.4)),),
        bistatic_reference_time=5.873808466e-3, name="ground", info={"mission": "SIM", "pols": ["HH", "HV"]})
    return {"slant": slant, "ground": ground}


def _sample(geometry, n=3000):
    rng = np.random.default_rng(11)
    w, hgt = geometry.image_size
    return rng.uniform(0, w, n), rng.uniform(0, hgt, n), rng.uniform(-500, 9000, n)


def _assert_identical(a, b):
    col, row, h = _sample(a)
    lon_a, lat_a = a.localise(col, row, h)
    lon_b, lat_b = b.localise(col, row, h)
    # write -> read gives the same numbers, so the same results; measured 0 alone, 2.8e-14 deg (3 nm) in the full
    # suite, where the last Newton step rounds differently (vectorised sums), hence bounds of round-off size:
    # 32 ulp of ECEF coordinates (9.3e-10 m each, 3e-8 m) on each side, 6e-8 m = 5.4e-13 deg of latitude and
    # 7.9e-13 deg of longitude at the IW product's 47 deg; in pixels of >= 1 m 6e-8 px
    assert np.abs(lon_a - lon_b).max() <= 2e-12 and np.abs(lat_a - lat_b).max() <= 2e-12  # degrees
    ca, ra = a.project(lon_a, lat_a, h)
    cb, rb = b.project(lon_a, lat_a, h)
    assert max(np.abs(ca - cb).max(), np.abs(ra - rb).max()) <= 1e-7  # px; measured 0


@pytest.mark.parametrize("name", ["slant", "ground"])
def test_write_read_round_trip_is_exact(tmp_path, name):
    geometry = _geometries()[name]
    path = write_generic_json(geometry, tmp_path / f"{name}.json")
    back = read_generic_json(path)
    _assert_identical(geometry, back)
    assert geometry_to_dict(back) == geometry_to_dict(geometry)
    assert back.first_line_time == geometry.first_line_time and back.orbit.epoch == geometry.orbit.epoch
    assert not list(tmp_path.glob("*partial*"))


@pytest.mark.shared_data
def test_real_sentinel1_geometry_round_trips_exactly(shared_data, tmp_path):
    safe = shared_data / "s1_annotation" / "S1B_IW_GRDH_1SDV_20210401T052623_20210401T052648_026269_032297_ECC8.SAFE"
    geometry = read_sar_metadata(safe)
    back = read_sar_metadata(write_generic_json(geometry, tmp_path / "s1.json"))
    _assert_identical(geometry, back)


def test_alternative_keys_give_the_same_geometry(tmp_path):
    geometry = _geometries()["slant"]
    doc = geometry_to_dict(geometry)
    doc["near_slant_range"] = 0.5 * SPEED_OF_LIGHT * doc.pop("near_range_time")
    doc["slant_range_spacing"] = SPEED_OF_LIGHT / (2 * doc.pop("range_sampling_rate"))
    doc["radar_frequency"] = SPEED_OF_LIGHT / doc.pop("wavelength")
    path = tmp_path / "alt.json"
    path.write_text(json.dumps(doc))
    back = read_generic_json(path)
    assert abs(back.near_range_time - geometry.near_range_time) < 1e-18  # s: one ulp (8.7e-19); measured 0
    assert abs(back.range_sampling_rate / geometry.range_sampling_rate - 1) < 1e-15  # a few ulp; measured 0
    col, row, h = _sample(geometry, 200)
    lon, lat = geometry.localise(col, row, h)
    c2, r2 = back.project(lon, lat, h)
    # px; a round trip (the round-off above, 6e-8 px) through values off by an ulp or so (5.6e-11 px); measured
    # 9.5e-10 here and generic
    assert max(np.abs(c2 - col).max(), np.abs(r2 - row).max()) < 1e-7


def test_the_documented_example_reads_and_works(tmp_path):
    text = (REPO / "docs" / "generic_sar_json.md").read_text()
    example = re.search(r"```json\n(\{.*?\})\n```", text, re.S).group(1)
    path = tmp_path / "example.json"
    path.write_text(example)
    geometry = read_sar_metadata(path)
    assert geometry.image_size == (2000, 1500) and geometry.name == "simulated-scene-001"
    # m: read from the JSON's decimal text (exact), or derived by one division (<= 1 ulp: 4.4e-16 m at 2 m,
    # 1.2e-10 m at 800 km); measured 0, 0
    assert abs(geometry.slant_range_spacing - 2.0) < 1e-14 and abs(geometry.near_slant_range - 800e3) < 1e-9
    lon, lat = geometry.footprint(0.0)
    col, row = geometry.project(lon, lat, 0.0)
    # px; a round trip, round-off 6e-8 px as above; measured 6.1e-10, 3.9e-10 here, 6.9e-10, 3.1e-10 generic
    assert np.abs(col - [0, 2000, 2000, 0]).max() < 1e-7 and np.abs(row - [0, 0, 1500, 1500]).max() < 1e-7
    # every key of the keys table is known to the writer or documented as an alternative
    for key in geometry_to_dict(_geometries()["ground"]):
        assert f"`{key}`" in text, key


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.pop("line_interval"), "the key line_interval is missing"),
    (lambda d: d.pop("near_range_time"), "near_range_time \\(or near_slant_range\\) is missing"),
    (lambda d: d["orbit"]["state_vectors"][1].pop("velocity"), r"orbit.state_vectors\[1\].velocity is missing"),
    (lambda d: d.update(format="something/else"), "is not 'sar_optical_stereo/sar-geometry'"),
    (lambda d: d.update(version=2), "unsupported format version 2"),
    (lambda d: d.update(n_lines=0), "n_lines must be a positive integer"),
    (lambda d: d.update(look_side="up"), "look side 'up'"),
    (lambda d: d["orbit"].update(interpolation="spline"), "Unknown orbit interpolation"),
    (lambda d: d.update(first_line_time="noon"), "first_line_time"),
    (lambda d: d["orbit"]["state_vectors"][0].update(position=[1.0, 2.0]), "must hold 3 numbers"),
    (lambda d: d.update(line_interval=float("nan")), "must be a finite number"),
])
def test_invalid_documents_name_the_problem(tmp_path, mutate, message):
    doc = geometry_to_dict(_geometries()["slant"])
    mutate(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(MetadataError, match=message):
        read_generic_json(path)


def test_invalid_json_and_the_dispatcher(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "' + FORMAT_ID + '", "version": ')
    with pytest.raises(MetadataError, match="not valid JSON"):
        read_sar_metadata(broken)
    other = tmp_path / "other.json"
    other.write_text('{"type": "FeatureCollection"}')
    with pytest.raises(MetadataError, match="Known formats: Sentinel-1 SAFE"):
        read_sar_metadata(other)
    xml = tmp_path / "dimap.xml"
    xml.write_text("<Dimap_Document><Metadata_Identification/></Dimap_Document>")
    with pytest.raises(MetadataError, match="root element is 'Dimap_Document'") as err:
        read_sar_metadata(xml)
    assert all(fmt in str(err.value) for fmt in KNOWN_FORMATS)
    with pytest.raises(MetadataError, match="does not exist"):
        read_sar_metadata(tmp_path / "nothing.xml")
    tif = tmp_path / "image.tif"
    tif.write_bytes(b"II*\x00")
    with pytest.raises(MetadataError, match="neither XML, JSON"):
        read_sar_metadata(tif)
    with pytest.raises(MetadataError, match="folder holds neither"):
        read_sar_metadata(tmp_path)
    evil = tmp_path / "evil.xml"
    evil.write_text('<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "b">]><product>&a;</product>')
    with pytest.raises(MetadataError, match="DOCTYPE"):
        read_sar_metadata(evil)
