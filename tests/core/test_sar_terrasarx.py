"""TerraSAR-X level-1b reader on synthetic samples built from the format specification.

No real TerraSAR-X product is available to the tests: ``tests/data/sar/tsx_*_synthetic.xml``
were built from the TerraSAR-X Level 1b Product Format Specification (TX-GS-DD-3307)
by ``tests/data/sar/make_terrasarx_samples.py``, which simulates the acquisition
independently of the plugin (analytic orbit, PROJ, scipy root finders) and lists
ground points with their exact image coordinates in ``tsx_synthetic_truth.json``.
The reader must therefore put each ground point on its known pixel.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from sar_optical_stereo.core.errors import MetadataError
from sar_optical_stereo.core.geodesy import SPEED_OF_LIGHT, geodetic_to_ecef
from sar_optical_stereo.core.sar import read_sar_metadata, read_terrasarx

DATA = Path(__file__).resolve().parents[1] / "data" / "sar"
SSC = DATA / "tsx_ssc_synthetic.xml"
MGD = DATA / "tsx_mgd_synthetic.xml"
#: image coordinates of the truth points, px: the truth's root finders stop at 1e-13 s (3e-10 line); round-off of
#: ECEF coordinates (a generous 32 ulp of 9.3e-10 m, 3e-8 m) on both sides, in pixels of >= 1.36 m: 4.4e-8 px.
#: Measured 5.3e-10 .. 1.1e-9 px here, 5.9e-10 .. 1.4e-9 generic
TRUTH_TOL_PX = 1e-7


@pytest.fixture(scope="module")
def truth():
    return json.loads((DATA / "tsx_synthetic_truth.json").read_text())["products"]


@pytest.mark.parametrize("path", [SSC, MGD], ids=["SSC", "MGD"])
def test_known_ground_points_project_to_their_known_pixels(path, truth):
    geometry = read_sar_metadata(path)
    pts = truth[path.name]
    lon = np.array([p["lon"] for p in pts])
    lat = np.array([p["lat"] for p in pts])
    h = np.array([p["h"] for p in pts])
    col_true = np.array([p["col"] for p in pts])
    row_true = np.array([p["row"] for p in pts])
    col, row = geometry.project(lon, lat, h)
    assert np.abs(col - col_true).max() < TRUTH_TOL_PX
    assert np.abs(row - row_true).max() < TRUTH_TOL_PX
    lon2, lat2 = geometry.localise(col_true, row_true, h)
    err_m = np.linalg.norm(np.stack(geodetic_to_ecef(lon2, lat2, h)) - np.stack(geodetic_to_ecef(lon, lat, h)),
                           axis=0)
    assert err_m.max() < 1e-7  # m; the same round-off, 6e-8 m; measured 3.3e-9 here, 4.7e-9 generic


def test_ssc_fields_are_read_with_their_units():
    g = read_terrasarx(SSC)
    assert g.kind == "slant" and g.look_side == "right" and g.image_size == (12000, 15000)
    assert g.line_interval == float(repr(1.0 / 3012.5))           # columnSpacing, s
    assert g.range_sampling_rate == 1.0 / float(repr(1.0 / 109.8876e6))  # 1 / rowSpacing
    assert g.near_range_time == float(repr(2.0 * 610e3 / SPEED_OF_LIGHT))
    assert abs(g.wavelength - SPEED_OF_LIGHT / 9.65e9) < 1e-17  # m; measured 0 (ulp 3.5e-18)
    assert str(g.first_line_time) == "2021-06-15T05:30:12.345678000"
    assert g.is_zero_doppler  # ZERODOPPLER: the annotated data Doppler is not the geometry's
    assert g.info["mission"] == "TSX-1" and g.info["product_variant"] == "SSC"
    assert len(g.orbit.t) == 14 and g.orbit.method == "hermite"  # the file's 14 stateVec


def test_mgd_ground_range_and_line_interval():
    g = read_terrasarx(MGD)
    assert g.kind == "ground" and g.ground_range_spacing == 2.75
    assert g.line_interval == 6.25e-4  # (stop - start) / (rows - 1): columnSpacing is in metres
    conv = g.ground_range_conversions[0]
    # the first column's slant range maps to ground range 0
    assert abs(float(conv.ground_range(g.near_slant_range))) < 1e-9  # m; measured 0


def test_raw_doppler_products_use_the_annotated_doppler_polynomial(tmp_path):
    text = SSC.read_text().replace("<imageCoordinateType>ZERODOPPLER</imageCoordinateType>",
                                   "<imageCoordinateType>RAWDOPPLER</imageCoordinateType>")
    raw = tmp_path / "raw.xml"
    raw.write_text(text)
    g = read_terrasarx(raw)
    zero = read_terrasarx(SSC)
    assert len(g.doppler_centroids) == 1
    dc = g.doppler_centroids[0]
    assert dc.coefficients == (35.0, -2500000.0)
    # at the reference range time the Doppler is the constant term.  Error budget: the range 0.5 c t0 and back
    # (2 r / c) round twice, so tau - t0 may be up to 2 ulp(t0) (t0 ~ 5 ms: 1.7e-18 s), times the slope 2.5e6 Hz/s
    # is 4.3e-12 Hz, plus ulp(35 Hz) = 7e-15: bound 1e-11 Hz (measured 0)
    assert abs(float(g.doppler_centroid(0.0, 0.5 * SPEED_OF_LIGHT * dc.t0)) - 35.0) < 1e-11
    lon, lat = zero.localise(6000.0, 7500.0, 0.0)
    row0 = zero.project(lon, lat, 0.0)[1]
    row1 = g.project(lon, lat, 0.0)[1]
    # a 35 Hz squint moves the point along the track by about f / Doppler rate, 2 V^2 / (lambda R) with the
    # satellite's speed V: 17.2 lines; measured 18.7 (the effective speed on a curved Earth is lower)
    t, r = zero.geo2rdr(lon, lat, 0.0)
    _, vel, _ = zero.orbit.interpolate(np.atleast_1d(t))
    rate_per_line = 2 * float(vel[0] @ vel[0]) / (g.wavelength * float(r)) * g.line_interval
    assert abs(row1 - row0) == pytest.approx(35.0 / rate_per_line, rel=0.2)


def test_polarisation_check_and_folder_input(tmp_path):
    assert read_terrasarx(SSC, polarisation="hh").info["polarisations"] == ["HH"]
    with pytest.raises(MetadataError, match="no VV layer"):
        read_terrasarx(SSC, polarisation="VV")
    folder = tmp_path / "TSX1_SAR__SSC______SM_S_SRA_20210615T053012_20210615T053017"
    folder.mkdir()
    (folder / f"{folder.name}.xml").write_text(SSC.read_text())
    assert read_sar_metadata(folder).image_size == (12000, 15000)


@pytest.mark.parametrize("variant", ["GEC", "EEC"])
def test_geocoded_variants_are_refused(tmp_path, variant):
    path = tmp_path / "geocoded.xml"
    path.write_text(MGD.read_text().replace("<productVariant>MGD</productVariant>",
                                            f"<productVariant>{variant}</productVariant>"))
    with pytest.raises(MetadataError, match="geocoded"):
        read_terrasarx(path)


@pytest.mark.parametrize("element", ["firstPixel", "posX", "centerFrequency", "lookDirection"])
def test_missing_elements_are_named(tmp_path, element):
    text = SSC.read_text()
    start = text.index(f"<{element}>")
    end = text.index(f"</{element}>") + len(f"</{element}>")
    path = tmp_path / "incomplete.xml"
    path.write_text(text[:start] + text[end:])
    with pytest.raises(MetadataError, match=f"{element} is missing"):
        read_terrasarx(path)


def test_truncated_xml_is_a_metadata_error(tmp_path):
    path = tmp_path / "truncated.xml"
    text = SSC.read_text()
    path.write_text(text[: len(text) // 3])
    with pytest.raises(MetadataError, match="not well-formed"):
        read_sar_metadata(path)
