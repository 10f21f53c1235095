"""The RPC model (core/rpc/model.py) against GDAL, on every real RPC file we have.

Independent truths: GDAL's RPC transformer (``gdal.Transformer(ds, None,
["METHOD=RPC"])``) for projection and reprojection, GDAL's own readers of the
vendor formats (sidecars next to a raster) for the parsed metadata, and
analytic RPCs for the conventions.  Measured numbers are written to
``build/test-artifacts/rpc_gdal_agreement.json``.
"""

from __future__ import annotations

import json
import shutil
import zlib

import numpy as np
import pytest
from osgeo import gdal

from sar_optical_stereo.core.errors import ConvergenceError, RpcError, ValidityError
from sar_optical_stereo.core.rpc.io import read_raster_rpc, read_rpc
from sar_optical_stereo.core.rpc.model import Rpc

SKYSAT = "20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT"
RPC_FILES = ["rpc_IKONOS.txt", "rpc_PLANET_L1A.txt", "rpc_PLANET_L1B.txt", SKYSAT, "md_dg.RPB", "rpc_WV1.xml",
             "rpc_WV2.xml", "rpc_PLEIADES.xml", "rpc_SPOT6.xml", "JAX_068_001_RGB.json"]
GEOTIFFS = ["img_01.tif", "img_02.tif"]
#: how GDAL finds each vendor file next to a raster: (raster name, sidecar name)
SIDECARS = {
    "rpc_IKONOS.txt": ("ik.tif", "ik_rpc.txt"),
    "rpc_PLANET_L1A.txt": ("pl1a.tif", "pl1a_rpc.txt"),
    "rpc_PLANET_L1B.txt": ("pl1b.tif", "pl1b_RPC.TXT"),
    SKYSAT: ("sky.tif", "sky_RPC.TXT"),
    "md_dg.RPB": ("dg.tif", "dg.RPB"),
    "rpc_WV1.xml": ("wv1.tif", "wv1.XML"),
    "rpc_WV2.xml": ("wv2.tif", "wv2.XML"),
    "rpc_PLEIADES.xml": ("IMG_PHR1A_TEST_R1C1.tif", "RPC_PHR1A_TEST.XML"),  # GDAL's DIMAP naming rule
    "rpc_SPOT6.xml": ("IMG_SPOT6_TEST_R1C1.tif", "RPC_SPOT6_TEST.XML"),
}
N_POINTS = 3000
#: px, our projection against GDAL's transformer: two implementations of the same formula, whose round-off
#: differs with their evaluation order (and GDAL's version); measured 9e-13 .. 2.6e-11, SkySat 4.7e-10
#: (build/test-artifacts).  1e-6 px (the brief's figure, well under a micrometre on the ground) is physically
#: negligible and holds for any correct double implementation; a wrong term or convention is off by far more.
PROJECT_TOL_PX = 1e-6
#: px, reprojection through our model of what localise found: localise stops at tol_px = 1e-9 px, and its
#: normalised solution is then rounded to lon, lat doubles, up to an ulp each, which moves the pixel by
#: ulp(lon) |d pix / d lon| + ulp(lat) |d pix / d lat|: at most 5.3e-9 px on these files (JAX, 3.2e5 px/deg at
#: |lon| = 81.7), 5.9e-10 .. 4.7e-9 on the others; 1e-9 + 5.3e-9 + ulp(col) < 1e-8.  Measured 5.5e-10 .. 2.4e-9.
LOCALISE_TOL_PX = 1e-8
MEASURED: dict[str, dict[str, float]] = {}


@pytest.fixture(scope="module", autouse=True)
def _write_measurements(artifacts):
    yield
    (artifacts / "rpc_gdal_agreement.json").write_text(json.dumps(MEASURED, indent=2, sort_keys=True))


def _measure(name: str, **values: float) -> None:
    MEASURED.setdefault(name, {}).update({k: float(v) for k, v in values.items()})


def mem_dataset(rpc: Rpc, width: int = 16, height: int = 16):
    ds = gdal.GetDriverByName("MEM").Create("", width, height, 1, gdal.GDT_Byte)
    ds.SetMetadata(rpc.to_gdal_metadata(), "RPC")
    return ds


def gdal_transform(ds, inverse: int, x, y, z, options=("METHOD=RPC",)):
    """GDAL's RPC transformer: inverse=1 ground -> pixel, inverse=0 pixel -> ground."""
    tr = gdal.Transformer(ds, None, list(options))
    pts, ok = tr.TransformPoints(inverse, np.column_stack([x, y, z]).tolist())
    pts = np.array(pts, dtype=np.float64)
    return pts[:, 0], pts[:, 1], np.array(ok, bool)


def _case(shared_data, name, rng):
    """(rpc, GDAL dataset carrying it, ground sampler, pixel sampler) for one real file."""
    if name in GEOTIFFS:
        path = shared_data / "s2p_pleiades_pair" / name
        rpc = read_rpc(path)
        ds = gdal.Open(str(path))
        w, h = ds.RasterXSize, ds.RasterYSize
        h_lo, h_hi = rpc.height_range

        def pixels(n):
            return rng.uniform(0, w, n), rng.uniform(0, h, n), rng.uniform(h_lo, h_hi, n)

        def ground(n):
            # crop RPC: ground points whose projections fall inside the raster, from GDAL's own inverse
            c, r, hh = pixels(n)
            lon, lat, ok = gdal_transform(ds, 0, c, r, hh)
            assert ok.mean() > 0.99
            return lon[ok], lat[ok], hh[ok]

        return rpc, ds, ground, pixels
    rpc = read_rpc(shared_data / "rpc_files" / name)

    def ground(n):
        big_l, big_p, big_h = rng.uniform(-1, 1, (3, n))  # the validity volume, normalised
        return (big_l * rpc.lon_scale + rpc.lon_off, big_p * rpc.lat_scale + rpc.lat_off,
                big_h * rpc.height_scale + rpc.height_off)

    def pixels(n):
        s, li, hh = rng.uniform(-1, 1, (3, n))
        return (s * rpc.samp_scale + rpc.samp_off + 0.5, li * rpc.line_scale + rpc.line_off + 0.5,
                hh * rpc.height_scale + rpc.height_off)

    return rpc, mem_dataset(rpc), ground, pixels


@pytest.mark.shared_data
@pytest.mark.parametrize("name", RPC_FILES + GEOTIFFS)
def test_project_agrees_with_gdal_transformer(shared_data, name):
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    rpc, ds, ground, _ = _case(shared_data, name, rng)
    lon, lat, h = ground(N_POINTS)
    col, row = rpc.project(lon, lat, h)
    g_col, g_row, ok = gdal_transform(ds, 1, lon, lat, h)
    assert ok.all()
    diff = np.hypot(col - g_col, row - g_row)
    _measure(name, project_max_diff_px=diff.max())
    assert diff.max() <= PROJECT_TOL_PX  # px


@pytest.mark.shared_data
@pytest.mark.parametrize("name", RPC_FILES + GEOTIFFS)
def test_localise_reprojects_through_ours_and_gdal(shared_data, name):
    rng = np.random.default_rng(zlib.crc32(name.encode()) + 1)
    rpc, ds, _, pixels = _case(shared_data, name, rng)
    col, row, h = pixels(N_POINTS)
    lon, lat = rpc.localise(col, row, h)  # raises if any point fails to converge
    c1, r1 = rpc.project(lon, lat, h)
    c2, r2, ok = gdal_transform(ds, 1, lon, lat, h)
    assert ok.all()
    e_ours, e_gdal = np.hypot(c1 - col, r1 - row), np.hypot(c2 - col, r2 - row)
    _measure(name, localise_reproj_ours_px=e_ours.max(), localise_reproj_gdal_px=e_gdal.max())
    assert e_ours.max() <= LOCALISE_TOL_PX  # px
    assert e_gdal.max() <= LOCALISE_TOL_PX + PROJECT_TOL_PX  # px: through GDAL's projection (measured as ours)


def _coeffs(text: str) -> np.ndarray:
    return np.array(text.replace(",", " ").split(), dtype=np.float64)


@pytest.mark.shared_data
@pytest.mark.parametrize("name", sorted(SIDECARS))
def test_reader_matches_gdal_reading_the_same_file(shared_data, tmp_path, name):
    raster, sidecar = SIDECARS[name]
    shutil.copy(shared_data / "rpc_files" / name, tmp_path / sidecar)
    ds = gdal.GetDriverByName("GTiff").Create(str(tmp_path / raster), 8, 8, 1, gdal.GDT_Byte)
    ds = None
    ds = gdal.Open(str(tmp_path / raster))
    assert sidecar in [p.split("/")[-1] for p in ds.GetFileList()]  # GDAL really read the vendor file
    md = ds.GetMetadata("RPC")
    ours = read_rpc(shared_data / "rpc_files" / name)
    fields = {"LINE_OFF": "line_off", "SAMP_OFF": "samp_off", "LAT_OFF": "lat_off", "LONG_OFF": "lon_off",
              "HEIGHT_OFF": "height_off", "LINE_SCALE": "line_scale", "SAMP_SCALE": "samp_scale",
              "LAT_SCALE": "lat_scale", "LONG_SCALE": "lon_scale", "HEIGHT_SCALE": "height_scale",
              "ERR_BIAS": "err_bias", "ERR_RAND": "err_rand"}
    for key, attr in fields.items():
        if key not in md:
            assert key.startswith("ERR_")
            continue
        gdal_value = float(md[key].split()[0])
        # measured 0; the bound allows GDAL to re-print the file's digits with %.15g
        assert getattr(ours, attr) == pytest.approx(gdal_value, rel=1e-14, abs=0), key
    for key, attr in (("LINE_NUM_COEFF", "line_num"), ("LINE_DEN_COEFF", "line_den"),
                      ("SAMP_NUM_COEFF", "samp_num"), ("SAMP_DEN_COEFF", "samp_den")):
        np.testing.assert_array_equal(getattr(ours, attr), _coeffs(md[key]), err_msg=key)  # exactly
    # and reading the raster gives the same model
    via_raster = read_raster_rpc(tmp_path / raster)
    assert via_raster.to_gdal_metadata() == {k: v for k, v in ours.to_gdal_metadata().items()
                                             if k not in ("MIN_LONG", "MIN_LAT", "MAX_LONG", "MAX_LAT")}
    assert sidecar in via_raster.source


@pytest.mark.shared_data
@pytest.mark.parametrize("name", GEOTIFFS)
def test_geotiff_rpc_tag_read_as_gdal_reads_it(shared_data, name):
    path = shared_data / "s2p_pleiades_pair" / name
    md = gdal.Open(str(path)).GetMetadata("RPC")
    ours = read_rpc(path)
    assert ours.line_off == float(md["LINE_OFF"]) and ours.samp_off == float(md["SAMP_OFF"])
    assert ours.lon_scale == float(md["LONG_SCALE"]) and ours.height_scale == float(md["HEIGHT_SCALE"])
    np.testing.assert_array_equal(ours.line_num, _coeffs(md["LINE_NUM_COEFF"]))
    np.testing.assert_array_equal(ours.samp_den, _coeffs(md["SAMP_DEN_COEFF"]))
    assert md["ERR_BIAS"] == "-1" and ours.err_bias is None  # -1 means unknown in RPC00B
    # crop RPC: normalised image coordinates near -37 inside the raster
    assert abs((0.5 - ours.line_off) / ours.line_scale) > 30


@pytest.mark.shared_data
@pytest.mark.parametrize("h", [70.0, 90.0])
@pytest.mark.parametrize("pixel", [(0.0, 0.0), (0.5, 0.5)], ids=["corner-0-0", "centre-of-first-pixel"])
def test_skysat_corner_localisation_converges(shared_data, h, pixel):
    """The known hard case: the SkySat RPC at pixel (0, 0), h = 70 m and 90 m."""
    rpc = read_rpc(shared_data / "rpc_files" / SKYSAT)
    ds = mem_dataset(rpc)
    col, row = np.array([pixel[0]]), np.array([pixel[1]])
    lon, lat = rpc.localise(col, row, h)
    c1, r1 = rpc.project(lon, lat, h)
    c2, r2, ok = gdal_transform(ds, 1, lon, lat, [h])
    assert ok.all()
    assert np.hypot(c1 - col, r1 - row)[0] <= LOCALISE_TOL_PX  # px; measured 1.0e-10 .. 3.6e-10
    assert np.hypot(c2 - col, r2 - row)[0] <= LOCALISE_TOL_PX + PROJECT_TOL_PX  # px; measured 9.9e-11 .. 3.6e-10
    # how far GDAL's own iterative inverse lands (recorded for the report; GDAL's default threshold is 0.1 px)
    for label, options in (("default", ["METHOD=RPC"]),
                           ("strict", ["METHOD=RPC", "RPC_PIXEL_ERROR_THRESHOLD=1e-9", "RPC_MAX_ITERATIONS=200"])):
        g_lon, g_lat, g_ok = gdal_transform(ds, 0, col, row, [h], options)
        gc, gr = rpc.project(g_lon, g_lat, h)
        _measure(f"{SKYSAT} at ({pixel[0]}, {pixel[1]}) h={h:g}",
                 **{f"gdal_inverse_{label}_error_px": np.hypot(gc - col, gr - row)[0],
                    f"gdal_inverse_{label}_success": float(g_ok[0])},
                 ours_error_px=np.hypot(c1 - col, r1 - row)[0])


def synthetic_rpc(**changes) -> Rpc:
    """sample_n = L, line_n = -P: a linear RPC with known offsets."""
    samp_num = np.zeros(20)
    samp_num[1] = 1.0
    line_num = np.zeros(20)
    line_num[2] = -1.0
    den = np.zeros(20)
    den[0] = 1.0
    fields = dict(line_off=1000.0, samp_off=2000.0, lat_off=45.0, lon_off=7.0, height_off=500.0,
                  line_scale=1000.0, samp_scale=2000.0, lat_scale=0.05, lon_scale=0.07, height_scale=600.0,
                  line_num=line_num, line_den=den, samp_num=samp_num, samp_den=den, source="synthetic")
    fields.update(changes)
    return Rpc(**fields)


def test_half_pixel_convention():
    rpc = synthetic_rpc()
    col, row = rpc.project(7.0, 45.0, 500.0)  # the ground centre: sample = SAMP_OFF, line = LINE_OFF
    assert (float(col), float(row)) == (2000.5, 1000.5)  # GDAL pixel coordinates: + 0.5, exactly
    g_col, g_row, ok = gdal_transform(mem_dataset(rpc), 1, [7.0], [45.0], [500.0])
    # px, GDAL agrees; measured 0 (ulp 4.5e-13), but GDAL is another implementation (see PROJECT_TOL_PX)
    assert ok.all() and abs(g_col[0] - 2000.5) <= PROJECT_TOL_PX and abs(g_row[0] - 1000.5) <= PROJECT_TOL_PX
    lon, lat = rpc.localise(2000.5, 1000.5, 500.0)
    assert abs(float(lon) - 7.0) <= 1e-13 and abs(float(lat) - 45.0) <= 1e-13  # degrees; measured 0
    # one scale unit away: sample = SAMP_OFF + SAMP_SCALE
    col, _ = rpc.project(7.07, 45.0, 500.0)
    # px; measured 8.2e-12: 7.07 and 0.07 are not doubles: half an ulp of 7.07 (4.4e-16 deg) / LONG_SCALE 0.07 *
    # SAMP_SCALE 2000 = 1.3e-11 px, plus ~4 roundings of relative 1.1e-16 on values <= 4000.5 (4.4e-13 each)
    assert float(col) == pytest.approx(4000.5, abs=5e-11)


def test_gdal_metadata_round_trip_is_exact():
    rpc = synthetic_rpc(line_off=1000.123456789012345, lat_scale=0.1 / 3, err_bias=1.25, min_lon=6.93,
                        min_lat=44.95, max_lon=7.07, max_lat=45.05)
    back = Rpc.from_gdal_metadata(rpc.to_gdal_metadata())
    assert back.to_gdal_metadata() == rpc.to_gdal_metadata()
    assert back.line_off == rpc.line_off and back.lat_scale == rpc.lat_scale and back.max_lat == 45.05


def test_check_heights_messages():
    rpc = synthetic_rpc()  # valid for 500 +- 600 m, i.e. -100 .. 1100 m
    rpc.check_heights(-100.0, 1100.0)
    with pytest.raises(ValidityError, match="-101..1100 m"):  # the rule is exact: not even 1 m below
        rpc.check_heights(-101.0, 1100.0)
    with pytest.raises(ValidityError) as err:
        rpc.check_heights(1000.0, 1200.0)
    text = str(err.value)
    assert "Heights 1000..1200 m lie outside the validity of the RPC (synthetic), -100..1100 m" in text
    assert "HEIGHT_OFF ± HEIGHT_SCALE" in text
    assert err.value.hint and "heights you need" in err.value.hint


@pytest.mark.parametrize("field", ["line_scale", "samp_scale", "lat_scale", "lon_scale", "height_scale"])
def test_degenerate_rpc_raises(field):
    with pytest.raises(RpcError, match=f"{field.upper()} is zero"):
        synthetic_rpc(**{field: 0.0})


def test_malformed_rpc_values_raise():
    with pytest.raises(RpcError, match="LINE_OFF is not a finite number"):
        synthetic_rpc(line_off=float("nan"))
    with pytest.raises(RpcError, match="SAMP_NUM has 19 coefficients; RPC00B needs 20"):
        synthetic_rpc(samp_num=np.ones(19))
    with pytest.raises(RpcError, match="lacks LINE_DEN_COEFF"):
        Rpc.from_gdal_metadata({k: v for k, v in synthetic_rpc().to_gdal_metadata().items()
                                if k != "LINE_DEN_COEFF"})


def test_on_failure_nan_and_raise():
    # sample_n = L^2 has no solution for a sample left of SAMP_OFF: localisation must fail there
    samp_num = np.zeros(20)
    samp_num[7] = 1.0  # the LL term
    rpc = synthetic_rpc(samp_num=samp_num)
    col = np.array([2000.5 + 0.25 * 2000, 2000.5 - 0.5 * 2000])  # sample_n = +0.25 (solvable), -0.5 (not)
    row = np.array([1000.5, 1000.5])
    lon, lat = rpc.localise(col, row, 500.0, on_failure="nan")
    assert np.isfinite(lon[0]) and np.isnan(lon[1]) and np.isnan(lat[1])
    c, _ = rpc.project(lon[0], lat[0], 500.0)
    # px: the solver's tol_px (1e-9) plus lon rounded to a double (an ulp of 7 deg, 8.9e-16, at 2.9e4 px/deg:
    # 2.5e-11 px); measured 4.1e-12
    assert abs(float(c) - col[0]) <= 2e-9
    with pytest.raises(ConvergenceError, match=r"did not converge for 1 of 2 points \(first: col 1000.500"):
        rpc.localise(col, row, 500.0)


@pytest.mark.shared_data
@pytest.mark.parametrize("name, tol_px", [("rpc_PLEIADES.xml", 5e-3), ("rpc_SPOT6.xml", 0.05)])
def test_dimap_direct_model_is_a_close_inverse(shared_data, name, tol_px):
    """The vendor's image -> ground model (sample in the longitude slot) lands within 5e-3 / 0.05 px."""
    rpc = read_rpc(shared_data / "rpc_files" / name)
    assert rpc.inverse is not None
    rng = np.random.default_rng(5)
    s, li, z = rng.uniform(-1, 1, (3, 2000))
    x, y = rpc._inverse_guess(s, li, z)
    col, row = rpc.project(x * rpc.lon_scale + rpc.lon_off, y * rpc.lat_scale + rpc.lat_off,
                           z * rpc.height_scale + rpc.height_off)
    err = np.hypot(col - (s * rpc.samp_scale + rpc.samp_off + 0.5), row - (li * rpc.line_scale + rpc.line_off + 0.5))
    _measure(name, direct_model_seed_max_px=err.max())
    assert err.max() < tol_px  # px, measured 1.8e-3 and 0.019 (swapped slots would be off by thousands)
    # seeded or not, Newton finds the same point
    col, row = s * rpc.samp_scale + rpc.samp_off + 0.5, li * rpc.line_scale + rpc.line_off + 0.5
    h = z * rpc.height_scale + rpc.height_off
    lon1, lat1 = rpc.localise(col, row, h)
    lon2, lat2 = rpc.copy(inverse=None).localise(col, row, h)
    # degrees; measured 1.4e-14, 7.1e-15: both solutions reproject to <= 1e-9 px (the solver's tolerance), so
    # they differ by <= 2e-9 px / sigma_min(d pix / d lonlat) (1.7e5 and 6.4e4 px/deg: 1.2e-14, 3.1e-14 deg)
    # plus an ulp of lon (7.1e-15, 1.4e-14 deg): <= 4.6e-14 deg
    assert np.max(np.abs(lon1 - lon2)) <= 1e-13 and np.max(np.abs(lat1 - lat2)) <= 1e-13
