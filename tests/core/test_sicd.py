"""SICD metadata (core/sar/sicd.py) on the shared SICD XMLs (sarkit's examples, versions 1.1.0-1.5): what is read
agrees with the file's own redundant elements, the conventions are stated, and what the projection cannot take
is refused naming the element."""

from __future__ import annotations

import numpy as np
import pytest

from sar_optical_stereo.core.errors import MetadataError
from sar_optical_stereo.core.geodesy import ecef_to_geodetic
from sar_optical_stereo.core.sar.sicd import gdal_from_sicd, is_sicd_xml, read_sicd_xml, sicd_from_gdal

MONOSTATIC = ("1.1.0", "1.2.1", "1.3.0")
BISTATIC = ("1.4.0", "1.5")


def _path(shared_data, version):
    return shared_data / "sicd" / f"example-sicd-{version}.xml"


@pytest.mark.parametrize("version", MONOSTATIC)
def test_monostatic_sicds_are_read_consistently(shared_data, version):
    path = _path(shared_data, version)
    assert is_sicd_xml(path)
    m = read_sicd_xml(path)
    assert m.version == version and m.collect_type == "MONOSTATIC" and m.grid_type == "RGAZIM"
    assert m.image_form_algo == "PFA" and m.image_plane == "SLANT" and m.side_of_track in ("L", "R")
    assert m.image_size == (m.num_cols, m.num_rows) and 0 < m.scp_row < m.num_rows and 0 < m.scp_col < m.num_cols
    # the SCP's ECF and its LLH are given both: they agree through our WGS84 conversion (round-off of a metre-scale
    # ECF: 1e-9 deg, 1e-6 m)
    lon, lat, h = ecef_to_geodetic(*m.scp_ecf)
    np.testing.assert_allclose([float(lat), float(lon)], m.scp_llh[:2], atol=1e-9)
    assert float(h) == pytest.approx(m.scp_llh[2], abs=1e-6)
    # the ARP polynomial at the SCP's COA time gives SCPCOA's ARP position and velocity (the file states both;
    # a polynomial of order <= 5 over seconds evaluated in float64: 1e-6 m, 1e-6 m/s)
    np.testing.assert_allclose(m.arp_poly(m.scp_time), m.arp_pos, atol=1e-6)
    np.testing.assert_allclose(m.arp_poly.deriv()(m.scp_time), m.arp_vel, atol=1e-6)
    # TimeCOAPoly at the SCP (grid coordinates 0, 0) is SCPCOA's SCPTime
    assert float(m.time_coa(0.0, 0.0)) == pytest.approx(m.scp_time, abs=1e-9)
    # the grid's unit vectors: unit length (checked on reading) and, in a slant plane, orthogonal
    assert abs(float(m.row_uvect @ m.col_uvect)) < 1e-6
    assert m.pfa and m.pfa["fpn"].shape == (3,) and m.pfa["polar_ang_poly"].coefs.size >= 1


@pytest.mark.parametrize("version", BISTATIC)
def test_bistatic_sicds_are_read_with_their_transmit_and_receive_polynomials(shared_data, version):
    """The transmit and receive APCs at the SCP's COA, through the light time to the GRP (SICD Volume 3), are where
    and when the file's SCPCOA/Bistatic says (the file states both; 1e-6 s, 1e-3 m: the file's own rounding)."""
    from sar_optical_stereo.core.geodesy import SPEED_OF_LIGHT
    from sar_optical_stereo.core.io.xmlsafe import parse_xml

    m = read_sicd_xml(_path(shared_data, version))
    assert m.is_bistatic and set(m.bistatic) == {"tx_poly", "rcv_poly", "grp_poly"}
    root = parse_xml(_path(shared_data, version))
    t = m.scp_time
    grp = m.bistatic["grp_poly"](t)
    for key, platform, sign in (("tx_poly", "TxPlatform", -1), ("rcv_poly", "RcvPlatform", 1)):
        poly = m.bistatic[key]
        t_apc = t + sign * np.linalg.norm(poly(t) - grp) / SPEED_OF_LIGHT
        node = root.find(f"SCPCOA/Bistatic/{platform}")
        assert t_apc == pytest.approx(float(node.findtext("Time")), abs=1e-6)
        pos = np.array([float(node.findtext(f"Pos/{k}")) for k in "XYZ"])
        assert np.linalg.norm(poly(t_apc) - pos) < 1e-3


def test_incomplete_or_unknown_sicds_are_refused_naming_the_element(shared_data, tmp_path):
    text = _path(shared_data, "1.3.0").read_text(encoding="utf-8")
    cases = {
        "Position/ARPPoly": text.replace("<ARPPoly>", "<ARPPolyX>").replace("</ARPPoly>", "</ARPPolyX>"),
        r"unknown grid type 'FANCY' \(Grid/Type\)": text.replace("<Type>RGAZIM</Type>", "<Type>FANCY</Type>"),
        "Grid/Row/SS": text.replace("<SS>", "<SSX>", 1).replace("</SS>", "</SSX>", 1),
        "not a SICD": text.replace("urn:SICD:1.3.0", "urn:OTHER:1.3.0"),
    }
    for message, changed in cases.items():
        with pytest.raises(MetadataError, match=message):
            read_sicd_xml(changed, source="changed.xml")
    assert not is_sicd_xml(tmp_path / "missing.xml")


def test_pixel_conventions_round_trip():
    """SICD indices count pixel centres, GDAL coordinates pixel corners: SICD (row 0, col 0) is GDAL (0.5, 0.5)."""
    col, row = gdal_from_sicd(np.array([0.0, 10.0]), np.array([0.0, 3.0]))
    np.testing.assert_array_equal(col, [0.5, 3.5])
    np.testing.assert_array_equal(row, [0.5, 10.5])
    r, c = sicd_from_gdal(col, row)
    np.testing.assert_array_equal(r, [0.0, 10.0])
    np.testing.assert_array_equal(c, [0.0, 3.0])


def test_sar_metadata_reader_takes_every_shared_sicd(shared_data):
    """The reader every algorithm uses returns SICD Volume 3's model for a SICD XML of any version."""
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.sar.sicd_model import SicdModel

    for version in MONOSTATIC + BISTATIC:
        model = read_sar_metadata(_path(shared_data, version))
        assert isinstance(model, SicdModel) and f"SICD {version}" in model.describe()
