"""SICD Volume 3's projection (core/sar/sicd_model.py) against NGA's sarkit (tools/sarkit_truth.py, its own venv),
on the shared SICDs (versions 1.1.0-1.5, polar format, monostatic and bistatic), on variants of one of them for the
other grid types (PLANE, XRGYCR, XCTYAT, RGAZIM with RGAZCOMP) and on the simulator's RGZERO SICD; and the RPC
fitted to each against sarkit.

The truth: sarkit localises image points at heights (its image-to-constant-HAE projection, run to 1e-9 m) and
projects our ground points back (its scene-to-image, to 1e-9 m).  Measured: 1e-9 .. 4e-9 px between the two
projections on every file, 1e-9 .. 3e-9 m between the ground points; the RPC fits 1e-9 .. 4e-5 px.
"""

from __future__ import annotations

import numpy as np
import pytest

from sar_optical_stereo.core.errors import MetadataError
from sar_optical_stereo.core.geodesy import ecef_to_geodetic, geodetic_to_ecef
from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
from sar_optical_stereo.core.sar.sicd_model import read_sicd

VERSIONS = ("1.1.0", "1.2.1", "1.3.0", "1.4.0", "1.5")
#: two implementations of the same equations, each solved to 1e-9 m: they meet at the round-off of ECF
#: coordinates (6.4e6 m x 2.2e-16 = 1.4e-9 m) amplified by the Newton's last step; measured 1e-9 .. 4e-9 px and
#: 3e-9 m. 1e-6 px / 1e-6 m hold with or without FMA and at any SIMD width.
ROUND_OFF_PX = 1e-6
ROUND_OFF_M = 1e-6
#: the issue's goal for an RPC against sarkit's scene-to-image (px)
RPC_GOAL_PX = 0.01
H_MIN, H_MAX = -100.0, 500.0


def _path(shared_data, version):
    return shared_data / "sicd" / f"example-sicd-{version}.xml"


def _variant(shared_data, tmp_path, grid: str):
    """The 1.3.0 file with another grid type (its image plane stays; for RGAZCOMP an azimuth scale factor)."""
    text = _path(shared_data, "1.3.0").read_text(encoding="utf-8")
    if grid == "RGAZCOMP":
        text = text.replace("<ImageFormAlgo>PFA</ImageFormAlgo>", "<ImageFormAlgo>RGAZCOMP</ImageFormAlgo>")
        text = text.replace("</SICD>", "<RgAzComp><AzSF>-6.1e-7</AzSF></RgAzComp></SICD>")
    else:
        text = text.replace("<Type>RGAZIM</Type>", f"<Type>{grid}</Type>")
    path = tmp_path / f"sicd-{grid}.xml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def simulated_sicd(tmp_path_factory):
    """The simulator's SAR geometry written as a RGZERO SICD (XML only) and that geometry."""
    from sar_optical_stereo.core.sar.sicd_writer import sicd_xml_from_geometry
    from sar_optical_stereo.core.simulation.sensors import build_sar_geometry

    lon0, lat0, h0 = 11.58, 48.14, 520.0
    d = 0.004
    bounds = (np.array([lon0 - d, lon0 + d, lon0 + d, lon0 - d] * 2),
              np.array([lat0 - d, lat0 - d, lat0 + d, lat0 + d] * 2), np.array([h0 - 50] * 4 + [h0 + 150] * 4))
    geometry = build_sar_geometry((lon0, lat0, h0), bounds, pixel_m=1.0)
    text, figures = sicd_xml_from_geometry(geometry, scp_height=h0)
    path = tmp_path_factory.mktemp("sicd-sim") / "sar_sicd.xml"
    path.write_text(text, encoding="utf-8")
    return path, geometry, figures


def _compare_with_sarkit(sarkit, path, n=60, seed=0):
    """(rigorous px, ground m, RPC px): our projection and the RPC fitted to our model against sarkit's."""
    model = read_sicd(path)
    w, h = model.image_size
    rng = np.random.default_rng(seed)
    col, row = rng.uniform(0, w, n), rng.uniform(0, h, n)
    hh = rng.uniform(H_MIN, H_MAX, n)
    xrow, ycol = model.grid_from_pixel(col, row)
    answer = sarkit({"xml": str(path), "image_grid": np.stack([xrow, ycol], -1).tolist(), "hae": hh.tolist()})
    truth = np.array(answer["ground_ecf"])
    lon_t, lat_t, h_t = ecef_to_geodetic(truth[:, 0], truth[:, 1], truth[:, 2])
    assert np.max(np.abs(h_t - hh)) < 1e-6  # sarkit's points lie on the heights asked (m)
    # scene to image: sarkit's ground points projected by us land on the pixels sarkit started from
    pc, pr = model.project(lon_t, lat_t, hh)
    rigorous_px = float(np.max(np.hypot(pc - col, pr - row)))
    # image to scene: our ground points against sarkit's
    lon, lat = model.localise(col, row, hh)
    ours = np.stack(geodetic_to_ecef(lon, lat, hh), -1)
    ground_m = float(np.max(np.linalg.norm(ours - truth, axis=-1)))
    # and sarkit's scene-to-image of our ground points
    back = np.array(sarkit({"xml": str(path), "scene_ecf": ours.tolist()})["image_grid"])
    bc, br = model.pixel_from_grid(back[:, 0], back[:, 1])
    rigorous_px = max(rigorous_px, float(np.max(np.hypot(bc - col, br - row))))
    rpc, report = fit_rpc_to_model(model, H_MIN, H_MAX, grid_size=15, height_layers=6)
    rc, rr = rpc.project(lon_t, lat_t, hh)
    rpc_px = float(np.max(np.hypot(rc - col, rr - row)))
    return rigorous_px, ground_m, rpc_px, report


@pytest.mark.parametrize("version", VERSIONS)
def test_shared_sicds_project_as_sarkit_does(shared_data, sarkit, version):
    rigorous_px, ground_m, rpc_px, report = _compare_with_sarkit(sarkit, _path(shared_data, version))
    assert rigorous_px <= ROUND_OFF_PX and ground_m <= ROUND_OFF_M
    assert rpc_px <= RPC_GOAL_PX and report.check.stats()["max_px"] <= RPC_GOAL_PX


@pytest.mark.parametrize("grid", ("PLANE", "XRGYCR", "XCTYAT", "RGAZCOMP"))
def test_other_grid_types_project_as_sarkit_does(shared_data, sarkit, tmp_path, grid):
    model = read_sicd(_variant(shared_data, tmp_path, grid))
    assert model.meta.grid_type == ("RGAZIM" if grid == "RGAZCOMP" else grid)
    rigorous_px, ground_m, rpc_px, _ = _compare_with_sarkit(sarkit, _variant(shared_data, tmp_path, grid))
    assert rigorous_px <= ROUND_OFF_PX and ground_m <= ROUND_OFF_M and rpc_px <= RPC_GOAL_PX


def test_simulated_rgzero_sicd_projects_as_sarkit_and_as_its_geometry(sarkit, simulated_sicd):
    path, geometry, figures = simulated_sicd
    assert "np.float64" not in path.read_text(encoding="utf-8")  # plain numbers whatever numpy's scalar repr
    model = read_sicd(path)
    assert model.meta.grid_type == "RGZERO" and model.meta.inca
    # the SICD's ARP polynomial follows the orbit's Hermite interpolation: measured 9e-9 m, 5.9e-8 m/s
    assert figures["arp_fit_max_m"] < 3e-8 and figures["arp_velocity_fit_max_m_s"] < 2e-7
    rigorous_px, ground_m, rpc_px, _ = _compare_with_sarkit(sarkit, path)
    assert rigorous_px <= ROUND_OFF_PX and ground_m <= ROUND_OFF_M and rpc_px <= RPC_GOAL_PX
    # the SICD is the geometry transposed: SICD GDAL (col, row) = the geometry's (row, col). Its only approximation
    # is the ARP polynomial against the orbit's interpolation: its velocity error (5.9e-8 m/s) shifts the
    # zero-Doppler time by 0.5 ns = 3.4e-6 lines (measured 3.4e-6 px along azimuth, 7.7e-9 px in range); 1e-5 px
    w, h = geometry.image_size
    rng = np.random.default_rng(3)
    col, row, hh = rng.uniform(0, w, 200), rng.uniform(0, h, 200), rng.uniform(400, 700, 200)
    lon, lat = geometry.localise(col, row, hh)
    sc, sr = model.project(lon, lat, hh)
    assert np.max(np.abs(sc - row)) < 1e-5 and np.max(np.abs(sr - col)) < 1e-5


def test_localise_refuses_and_nan(shared_data):
    model = read_sicd(_path(shared_data, "1.3.0"))
    w, h = model.image_size
    lon, lat = model.localise(np.array([0.5 * w, 5.0 * w, np.nan]), np.array([0.5 * h, 0.5 * h, 1.0]),
                              np.array([0.0, 0.0, 0.0]), on_failure="nan")
    assert np.isfinite(lon[0]) and np.isnan(lon[1:]).all()
    from sar_optical_stereo.core.errors import ValidityError

    with pytest.raises(ValidityError):
        model.localise(5.0 * w, 0.5 * h, 0.0)
    with pytest.raises(ValidityError):
        model.localise(0.5 * w, 0.5 * h, 20000.0)


def test_pixel_grid_conventions(shared_data):
    """GDAL (col, row) -> SICD (row, col) index = (row - 0.5, col - 0.5) -> grid metres from the SCP pixel."""
    model = read_sicd(_path(shared_data, "1.3.0"))
    m = model.meta
    x, y = model.grid_from_pixel(m.scp_col + 0.5, m.scp_row + 0.5)
    assert x == 0.0 and y == 0.0
    x, y = model.grid_from_pixel(m.scp_col + 1.5, m.scp_row + 0.5)  # one GDAL column = one SICD column
    # whole and half numbers below 2^52 add and subtract exactly, so the index difference is exactly 1 and y is
    # col_ss times 1: equal bit for bit on any processor (rel 1e-12 only tolerates a rewritten formula)
    assert x == 0.0 and y == pytest.approx(m.col_ss, rel=1e-12)
    # the SCP pixel lands on the SCP (its ECF is the file's), at its height
    lon, lat = model.localise(m.scp_col + 0.5, m.scp_row + 0.5, m.scp_llh[2])
    p = np.array(geodetic_to_ecef(float(lon), float(lat), m.scp_llh[2]))
    assert np.linalg.norm(p - m.scp_ecf) < 1e-3  # m: the SCP is on its own contour (the file's rounding)


def test_bistatic_without_its_polynomials_is_refused(shared_data, tmp_path):
    text = _path(shared_data, "1.4.0").read_text(encoding="utf-8")
    path = tmp_path / "bad.xml"
    path.write_text(text.replace("<TxAPCPoly>", "<TxAPCPolyX>").replace("</TxAPCPoly>", "</TxAPCPolyX>"),
                    encoding="utf-8")
    with pytest.raises(MetadataError, match=r"bistatic collection \(CollectionInfo/CollectType\) without "
                                            r"Position/TxAPCPoly"):
        read_sicd(path)
    path.write_text(text.replace("</SICD>", "<ErrorStatistics><AdjustableParameterOffsets/></ErrorStatistics>"
                                 "</SICD>"), encoding="utf-8")
    with pytest.raises(MetadataError, match="ErrorStatistics/AdjustableParameterOffsets"):
        read_sicd(path)


def test_sicd_nitf_written_by_sarkit_is_read_through_gdal(sarkit, simulated_sicd, tmp_path):
    """A SICD NITF (sarkit's NitfWriter: the XML in a XML_DATA_CONTENT DES, RE32F_IM32F pixels as I and Q bands):
    its XML comes out of GDAL's DES metadata, its model equals the XML's, and the VRT with an RPC shows one
    complex band equal to the pixels written."""
    from osgeo import gdal

    from sar_optical_stereo.core.rpc.writers import write_rpc_vrt
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.sar.readers import find_sar_metadata

    xml, _, _ = simulated_sicd
    ref = read_sicd(xml)
    w, h = ref.image_size
    rng = np.random.default_rng(5)
    pixels = (rng.normal(size=(h, w)) + 1j * rng.normal(size=(h, w))).astype(np.complex64)
    np.save(tmp_path / "pixels.npy", pixels)
    nitf = tmp_path / "scene.nitf"
    answer = sarkit({"xml": str(xml), "nitf": str(nitf), "pixels_npy": str(tmp_path / "pixels.npy")})
    assert answer["schema_problems"] == []  # the simulator's SICD XML is valid against SICD 1.3.0's schema
    model = read_sar_metadata(nitf)
    assert find_sar_metadata(nitf) == nitf
    assert model.image_size == (w, h) and model.meta.grid_type == "RGZERO"
    lon, lat = ref.localise(np.array([3.0, w - 4.0]), np.array([2.0, h - 3.0]), np.array([500.0, 600.0]))
    lon2, lat2 = model.localise(np.array([3.0, w - 4.0]), np.array([2.0, h - 3.0]), np.array([500.0, 600.0]))
    np.testing.assert_array_equal(lon, lon2)
    np.testing.assert_array_equal(lat, lat2)
    rpc, _ = fit_rpc_to_model(model, 400.0, 700.0, grid_size=10, height_layers=4)
    vrt = write_rpc_vrt(nitf, rpc, tmp_path / "scene_rpc.vrt")
    ds = gdal.Open(str(vrt))
    assert ds.RasterCount == 1 and ds.GetRasterBand(1).DataType == gdal.GDT_CFloat32
    np.testing.assert_array_equal(ds.ReadAsArray(), pixels)
    assert ds.GetMetadata("RPC")["LINE_OFF"] == rpc.to_gdal_metadata()["LINE_OFF"]


def test_a_nitf_without_sicd_is_refused(tmp_path):
    from osgeo import gdal

    from sar_optical_stereo.core.sar import read_sar_metadata

    path = tmp_path / "plain.ntf"
    gdal.GetDriverByName("NITF").Create(str(path), 8, 8, 1, gdal.GDT_Byte).FlushCache()
    with pytest.raises(MetadataError, match="carries no SICD XML"):
        read_sar_metadata(path)


def test_a_sicd_model_is_a_sensor_model_of_a_sar_image(shared_data):
    from sar_optical_stereo.core.matching.tiles import is_sar_image
    from sar_optical_stereo.core.sensor import SensorModel, model_name

    model = read_sicd(_path(shared_data, "1.3.0"))
    assert isinstance(model, SensorModel) and is_sar_image("any.tif", model)
    assert model_name(model) == "the SICD model (example-sicd-1.3.0.xml)"
