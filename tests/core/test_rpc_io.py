"""RPC readers and writers (core/rpc/io.py): every real format, content dispatch, clear errors, GDAL round trips."""

from __future__ import annotations

import hashlib
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from osgeo import gdal

from sar_optical_stereo.core.errors import InputError, MetadataError, OutputError, RpcError
from sar_optical_stereo.core.rpc import writers as rpc_writers
from sar_optical_stereo.core.rpc.io import (
    KNOWN_FORMATS,
    read_dimap_rpc,
    read_maxar_xml,
    read_raster_rpc,
    read_rpb,
    read_rpc,
    read_rpc_json,
    read_rpc_txt,
    rpc_txt_sidecar_path,
    write_rpc_raster,
    write_rpc_txt,
    write_rpc_vrt,
)
from sar_optical_stereo.core.rpc.model import Rpc

SKYSAT = "20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT"
TEXT_FILES = ["rpc_IKONOS.txt", "rpc_PLANET_L1A.txt", "rpc_PLANET_L1B.txt", SKYSAT, "md_dg.RPB", "rpc_WV1.xml",
              "rpc_WV2.xml", "rpc_PLEIADES.xml", "rpc_SPOT6.xml", "JAX_068_001_RGB.json"]
SCALARS = ("line_off", "samp_off", "lat_off", "lon_off", "height_off", "line_scale", "samp_scale", "lat_scale",
           "lon_scale", "height_scale", "err_bias", "err_rand", "min_lon", "min_lat", "max_lon", "max_lat")


@pytest.fixture(scope="module")
def rpc_dir(shared_data) -> Path:
    return shared_data / "rpc_files"


@pytest.fixture(scope="module")
def pair(shared_data) -> Path:
    return shared_data / "s2p_pleiades_pair"


def assert_same_rpc(a: Rpc, b: Rpc) -> None:
    for name in SCALARS:
        assert getattr(a, name) == getattr(b, name), name
    for name in ("line_num", "line_den", "samp_num", "samp_den"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert (a.inverse is None) == (b.inverse is None)
    if a.inverse is not None:
        for k in a.inverse:
            np.testing.assert_array_equal(a.inverse[k], b.inverse[k], err_msg=k)


def make_raster(path: Path, w=40, h=30, bands=1, dtype=gdal.GDT_UInt16, nodata=None, fill=None) -> Path:
    ds = gdal.GetDriverByName("GTiff").Create(str(path), w, h, bands, dtype)
    rng = np.random.default_rng(3)
    for b in range(1, bands + 1):
        band = ds.GetRasterBand(b)
        data = rng.integers(1, 200, (h, w)) if fill is None else np.full((h, w), fill)
        band.WriteArray(data)
        if nodata is not None:
            band.SetNoDataValue(nodata)
    ds = None
    return path


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


# -- every real file ---------------------------------------------------------------------
# Expected values typed from the files themselves (the independent truth).
EXPECTED = {
    "rpc_IKONOS.txt": ("(RPC text)", dict(line_off=5124.0, samp_off=6334.0, lat_off=-34.903, lon_off=-56.1722,
                                          height_off=28.0, height_scale=82.0, err_bias=3.31, err_rand=0.5),
                       ("line_num", 0, -1.490910093701323e-03)),
    "rpc_PLANET_L1A.txt": ("(RPC text)", dict(line_off=540.400296515938, lat_scale=-0.0234, height_scale=2511.0,
                                              err_bias=None), ("samp_den", 19, -5.877782791461196e-08)),
    "rpc_PLANET_L1B.txt": ("(RPC text)", dict(line_off=675.0, samp_off=1600.0), ("line_num", 0, 4.199125259137495)),
    SKYSAT: ("(RPC text)", dict(lat_scale=1.0, lon_scale=1.0, height_scale=9718.0321, line_off=539.48675),
             ("line_num", 2, -224.986041763083)),
    "md_dg.RPB": ("(Maxar RPB)", dict(line_off=812.0, samp_off=850.0, lat_scale=0.015, err_bias=1.49, err_rand=0.58),
                  ("line_num", 19, -9.876127e-08)),
    "rpc_WV1.xml": ("(Maxar XML)", dict(line_off=13413.0, samp_off=17589.0, lat_off=50.9491, err_bias=3.29,
                                        err_rand=0.26), ("samp_num", 1, 1.023805)),
    "rpc_WV2.xml": ("(Maxar XML)", dict(line_off=10108.0, samp_scale=14264.0, err_bias=26.68),
                    ("line_den", 2, 7.83977e-04)),
    # DIMAP: LINE_OFF/SAMP_OFF are 1-based in the file (18088.5, 20000.5)
    "rpc_PLEIADES.xml": ("(DIMAP v2.0 RPC XML)", dict(line_off=18087.5, samp_off=19999.5, height_off=70.0,
                                                      min_lon=-56.28888075471173, max_lat=-34.77387315319408),
                         ("line_num", 2, -1.027459999277219)),
    # SPOT6: FIRST_LON/FIRST_LAT swapped in the file; the reader corrects them
    "rpc_SPOT6.xml": ("(DIMAP v2.0 RPC XML)", dict(line_off=12387.5, samp_off=10975.5, lon_off=-72.26895693,
                                                   min_lon=-72.4395036093, max_lon=-72.0984267043,
                                                   min_lat=18.3932164171, max_lat=18.7570975666), None),
    "JAX_068_001_RGB.json": ("(JSON rpc)", dict(line_off=405.51806724276, samp_off=371.692595898949,
                                                height_off=-21.0, lat_scale=0.002730730517),
                             ("line_num", 1, 1.515268776621)),
}


@pytest.mark.shared_data
@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_read_every_real_file(rpc_dir, name):
    fmt, values, coeff = EXPECTED[name]
    rpc = read_rpc(rpc_dir / name)
    assert rpc.source == f"{name} {fmt}"
    for key, value in values.items():
        assert getattr(rpc, key) == value, key
    if coeff:
        assert getattr(rpc, coeff[0])[coeff[1]] == coeff[2]
    assert (rpc.inverse is not None) == ("DIMAP" in fmt)


@pytest.mark.shared_data
def test_spot6_swapped_bounds_are_noted(rpc_dir):
    rpc = read_rpc(rpc_dir / "rpc_SPOT6.xml")
    assert "swapped" in rpc.extra["bounds_note"]
    assert rpc.min_lon <= rpc.lon_off <= rpc.max_lon and rpc.min_lat <= rpc.lat_off <= rpc.max_lat
    assert "bounds_note" not in read_rpc(rpc_dir / "rpc_PLEIADES.xml").extra


@pytest.mark.shared_data
@pytest.mark.parametrize("name", ["img_01.tif", "img_02.tif"])
def test_read_geotiff_rpc(pair, name):
    rpc = read_rpc(pair / name)
    assert rpc.source == f"{name} (GDAL GTiff RPC metadata)"
    assert rpc.err_bias is None and rpc.samp_off == 19999.5 and rpc.height_off == 1295.0
    assert_same_rpc(rpc, read_raster_rpc(pair / name))


@pytest.mark.shared_data
def test_specific_readers_equal_dispatch(rpc_dir):
    assert_same_rpc(read_rpc_txt(rpc_dir / "rpc_IKONOS.txt"), read_rpc(rpc_dir / "rpc_IKONOS.txt"))
    assert_same_rpc(read_rpb(rpc_dir / "md_dg.RPB"), read_rpc(rpc_dir / "md_dg.RPB"))
    assert_same_rpc(read_maxar_xml(rpc_dir / "rpc_WV1.xml"), read_rpc(rpc_dir / "rpc_WV1.xml"))
    assert_same_rpc(read_dimap_rpc(rpc_dir / "rpc_PLEIADES.xml"), read_rpc(rpc_dir / "rpc_PLEIADES.xml"))
    assert_same_rpc(read_rpc_json(rpc_dir / "JAX_068_001_RGB.json"), read_rpc(rpc_dir / "JAX_068_001_RGB.json"))


@pytest.mark.shared_data
@pytest.mark.parametrize("name,alias", [("md_dg.RPB", "rpc.xml"), ("rpc_PLEIADES.xml", "model.txt"),
                                        ("JAX_068_001_RGB.json", "x.RPB"), ("rpc_IKONOS.txt", "meta.json"),
                                        ("rpc_WV2.xml", "noext"), (SKYSAT, "sky.dat")])
def test_dispatch_on_content_not_extension(rpc_dir, tmp_path, name, alias):
    shutil.copy(rpc_dir / name, tmp_path / alias)
    assert_same_rpc(read_rpc(tmp_path / alias), read_rpc(rpc_dir / name))


@pytest.mark.shared_data
def test_dispatch_raster_without_extension(pair, tmp_path):
    shutil.copy(pair / "img_01.tif", tmp_path / "image.bin")
    assert_same_rpc(read_rpc(tmp_path / "image.bin"), read_rpc(pair / "img_01.tif"))


def test_crlf_and_gdal_style_single_line_coefficients(tmp_path):
    rpc = synthetic_rpc(err_bias=None, err_rand=None)
    md = rpc.to_gdal_metadata()
    lines = [f"{k}: {md[k]}" for k in ("LINE_OFF", "SAMP_OFF", "LAT_OFF", "LONG_OFF", "HEIGHT_OFF", "LINE_SCALE",
                                       "SAMP_SCALE", "LAT_SCALE", "LONG_SCALE", "HEIGHT_SCALE", "LINE_NUM_COEFF",
                                       "LINE_DEN_COEFF", "SAMP_NUM_COEFF", "SAMP_DEN_COEFF")]
    (tmp_path / "a_RPC.TXT").write_bytes(("\r\n".join(lines) + "\r\n").encode())
    assert_same_rpc(read_rpc(tmp_path / "a_RPC.TXT"), rpc)


def test_json_with_gdal_keys_and_inverse(tmp_path):
    import json

    rpc = synthetic_rpc(min_lon=2.3, min_lat=45.1, max_lon=2.37, max_lat=45.15)
    md = rpc.to_gdal_metadata()  # strings, coefficients space-separated
    (tmp_path / "gdal.json").write_text(json.dumps({"rpc": md}))
    assert_same_rpc(read_rpc(tmp_path / "gdal.json"), rpc)
    lists = {k: ([float(x) for x in v.split()] if "COEFF" in k else float(v)) for k, v in md.items()}
    (tmp_path / "bare.json").write_text(json.dumps(lists))  # the rpc object itself, numbers and lists
    assert_same_rpc(read_rpc(tmp_path / "bare.json"), rpc)
    inv = {"lon_num": list(range(20)), "lon_den": [1.0] + [0.0] * 19, "lat_num": [0.5] * 20,
           "lat_den": [1.0] + [0.0] * 19}
    (tmp_path / "inv.json").write_text(json.dumps({"rpc": {**md, **inv}}))
    got = read_rpc(tmp_path / "inv.json")
    np.testing.assert_array_equal(got.inverse["lon_num"], np.arange(20.0))
    np.testing.assert_array_equal(got.inverse["lat_num"], np.full(20, 0.5))
    del inv["lat_den"]
    (tmp_path / "inv2.json").write_text(json.dumps({"rpc": {**md, **inv}}))
    with pytest.raises(RpcError, match="incomplete image-to-ground model"):
        read_rpc(tmp_path / "inv2.json")


# -- errors ------------------------------------------------------------------------------
def test_unknown_format_lists_the_known_formats(tmp_path, shared_data):
    (tmp_path / "notes.txt").write_text("hello\nthis is not an RPC\n")
    (tmp_path / "blob.bin").write_bytes(bytes(range(256)) * 4)
    (tmp_path / "other.xml").write_text("<root><a>1</a></root>")
    for path in (tmp_path / "notes.txt", tmp_path / "blob.bin", tmp_path / "other.xml",
                 shared_data / "rpc_files" / "aoi.geojson"):
        with pytest.raises(RpcError) as err:
            read_rpc(path)
        text = str(err.value)
        assert str(path) in text and "Known formats" in text
        assert all(f in text for f in KNOWN_FORMATS)
    with pytest.raises(RpcError, match=r"root element is <root>"):
        read_rpc(tmp_path / "other.xml")


def test_raster_without_rpc_says_how_to_fix(tmp_path):
    raster = make_raster(tmp_path / "plain.tif")
    for reader in (read_rpc, read_raster_rpc):
        with pytest.raises(RpcError) as err:
            reader(raster)
        assert "plain.tif carries no RPC" in str(err.value)
        assert "sarstereo:attachrpc" in err.value.hint


def test_missing_empty_and_folder_inputs(tmp_path):
    with pytest.raises(RpcError, match="does not exist"):
        read_rpc(tmp_path / "nope_RPC.TXT")
    with pytest.raises(RpcError, match="is a folder"):
        read_rpc(tmp_path)
    (tmp_path / "empty.txt").write_text("  \n")
    with pytest.raises(RpcError, match="empty.txt is empty"):
        read_rpc(tmp_path / "empty.txt")


def _edited(src: Path, dst: Path, old: str, new: str) -> Path:
    data = src.read_bytes()  # bytes: keep CRLF line ends as they are
    assert old.encode() in data
    dst.write_bytes(data.replace(old.encode(), new.encode()))
    return dst


@pytest.mark.shared_data
@pytest.mark.parametrize("src,old,new,error,pattern", [
    ("rpc_IKONOS.txt", "SAMP_DEN_COEFF_7: -5.401831691937361E-05\r\n", "", RpcError,
     r"bad\.txt \(RPC text\) lacks SAMP_DEN_COEFF_7"),
    ("rpc_IKONOS.txt", "LINE_OFF: +005124.00 pixels", "LINE_OFF: abc pixels", RpcError,
     r"bad\.txt: LINE_OFF is 'abc pixels', not a number"),
    ("rpc_IKONOS.txt", "HEIGHT_OFF: +0028.000 meters\r\n", "", RpcError, r"bad\.txt \(RPC text\) lacks HEIGHT_OFF"),
    (SKYSAT, "LINE_SCALE: 540.27695", "LINE_SCALE: 0", RpcError, r"bad\.txt: The RPC's LINE_SCALE is zero"),
    ("md_dg.RPB", "\t\t\t+0.000000E+00);\nEND_GROUP", "\t\t\t);\nEND_GROUP", RpcError,
     r"bad\.txt: SAMP_DEN_COEFF has 19 values; RPC00B needs 20"),
    ("md_dg.RPB", "\tsampScale = 1152;\n", "", RpcError, r"bad\.txt \(Maxar \.RPB\) lacks IMAGE\.sampScale"),
    ("md_dg.RPB", 'SpecId = "RPC00B"', 'SpecId = "RPC00A"', RpcError, "RPC00A model; only RPC00B"),
    ("md_dg.RPB", "\tlatOffset =   41.8791;", "\tlatOffset =   41,8791;", RpcError,
     r"LAT_OFF has 2 values|LAT_OFF is"),
    ("rpc_PLEIADES.xml", "<LINE_NUM_COEFF_7>-2.648907183125757e-06</LINE_NUM_COEFF_7>", "", MetadataError,
     r"bad\.txt: the element Inverse_Model/LINE_NUM_COEFF_7 is missing"),
    ("rpc_PLEIADES.xml", "<SAMP_SCALE>19999.5</SAMP_SCALE>", "<SAMP_SCALE>1e</SAMP_SCALE>", RpcError,
     r"SAMP_SCALE is '1e', not a number"),
    ("rpc_PLEIADES.xml", '<?xml version="1.0" encoding="UTF-8" standalone="no"?>',
     '<?xml version="1.0"?><!DOCTYPE d [<!ENTITY e "x">]>', MetadataError, "DOCTYPE or entities"),
    ("rpc_WV2.xml", "<LATSCALE>4.570000000000000e-02</LATSCALE>", "", MetadataError,
     r"the element RPB/IMAGE/LATSCALE is missing"),
    ("rpc_WV2.xml", "RPB>", "RPX>", RpcError, "without an RPB section"),
    ("JAX_068_001_RGB.json", '"row_den"', '"row_dex"', RpcError, r"bad\.txt \(JSON rpc\) lacks LINE_DEN_COEFF"),
    ("JAX_068_001_RGB.json", '"row_offset": 405.51806724276', '"row_offset": "abc"', RpcError,
     "LINE_OFF is 'abc', not a number"),
    ("JAX_068_001_RGB.json", '"rpc": {', '"rpc": {{', RpcError, r"bad\.txt is not valid JSON \(line"),
])
def test_malformed_files_raise_clear_errors(rpc_dir, tmp_path, src, old, new, error, pattern):
    bad = _edited(rpc_dir / src, tmp_path / "bad.txt", old, new)
    with pytest.raises(error, match=pattern):
        read_rpc(bad)


@pytest.mark.shared_data
@pytest.mark.parametrize("name", TEXT_FILES)
@pytest.mark.parametrize("fraction", [0.02, 0.2, 0.45, 0.7, 0.9])
def test_truncated_files_raise_clear_errors(rpc_dir, tmp_path, name, fraction):
    data = (rpc_dir / name).read_bytes()
    cut = tmp_path / f"cut_{name}"
    cut.write_bytes(data[: int(len(data) * fraction)])
    with pytest.raises((RpcError, MetadataError)) as err:  # never ValueError/KeyError/IndexError
        read_rpc(cut)
    assert cut.name in str(err.value)


@pytest.mark.shared_data
@pytest.mark.parametrize("fraction", [0.001, 0.3])
def test_truncated_geotiff_raises_or_reads(pair, tmp_path, fraction):
    data = (pair / "img_01.tif").read_bytes()
    cut = tmp_path / "cut.tif"
    cut.write_bytes(data[: int(len(data) * fraction)])
    try:
        rpc = read_rpc(cut)
    except InputError as err:
        assert "cut.tif" in str(err)
    else:  # the RPC tag sits in the header: a truncated image may still hold the whole RPC
        assert_same_rpc(rpc, read_rpc(pair / "img_01.tif"))


# -- DIMAP variants ----------------------------------------------------------------------
def _dimap_v3(v2_text: str, first: str) -> str:
    """The Pleiades v2 file rewritten with DIMAP v3 (Pleiades Neo) element names."""
    s = v2_text.replace("Direct_Model_Validity_Domain", "ImagetoGround_Validity_Domain")
    s = s.replace("Inverse_Model_Validity_Domain", "GroundtoImage_Validity_Domain")
    s = s.replace("Inverse_Model>", "GroundtoImage_Values>")
    d0, d1 = s.index("<Direct_Model>"), s.index("</Direct_Model>") + len("</Direct_Model>")
    direct = s[d0:d1].replace("Direct_Model>", "ImagetoGround_Values>")
    for a, b in (("SAMP_NUM", "LON_NUM"), ("SAMP_DEN", "LON_DEN"), ("LINE_NUM", "LAT_NUM"), ("LINE_DEN", "LAT_DEN")):
        direct = direct.replace(a, b)
    s = s[:d0] + direct + s[d1:]
    s = s.replace('<METADATA_FORMAT version="2.0">', '<METADATA_FORMAT version="3.0">')
    return s.replace("<FIRST_ROW>1</FIRST_ROW>", f"<FIRST_ROW>{first}</FIRST_ROW>").replace(
        "<FIRST_COL>1</FIRST_COL>", f"<FIRST_COL>{first}</FIRST_COL>")


#: GDAL from 3.7.1 on takes DIMAP's origin from the sensor profile (its PR #7653), as we do; 3.5 to 3.7.0 took
#: it from v3's ImagetoGround_Validity_Domain FIRST_COL/FIRST_ROW
GDAL_DIMAP_ORIGIN_BY_PROFILE = int(gdal.VersionInfo("VERSION_NUM")) >= 3070100


@pytest.mark.shared_data
@pytest.mark.parametrize(("profile", "first", "origin"), [
    ("PHR_SENSOR", "1", 1.0), ("PHR_SENSOR", "0", 1.0),  # Pleiades 1A/1B: the first pixel is 1, whatever FIRST_COL
    ("PNEO_SENSOR", "0", 0.0), ("PNEO_SENSOR", "1", 0.0),  # Pleiades Neo: 0
    ("OTHER_SENSOR", "0", 0.0), ("OTHER_SENSOR", "1", 1.0),  # no known profile: FIRST_COL
])
def test_dimap_v3_first_pixel_as_gdal(rpc_dir, tmp_path, profile, first, origin):
    v2 = read_rpc(rpc_dir / "rpc_PLEIADES.xml")
    text = _dimap_v3((rpc_dir / "rpc_PLEIADES.xml").read_text(), first)
    (tmp_path / "RPC_PNEO_T.XML").write_text(text.replace("<METADATA_PROFILE>PHR_SENSOR<",
                                                          f"<METADATA_PROFILE>{profile}<"))
    v3 = read_rpc(tmp_path / "RPC_PNEO_T.XML")
    assert v3.source == "RPC_PNEO_T.XML (DIMAP v3.0 RPC XML)"
    assert v3.line_off == 18088.5 - origin  # LINE_OFF 18088.5 in the file, DIMAP's origin taken off
    assert v3.samp_off == 20000.5 - origin
    np.testing.assert_array_equal(v3.samp_num, v2.samp_num)
    for k in ("lon_num", "lon_den", "lat_num", "lat_den"):
        np.testing.assert_array_equal(v3.inverse[k], v2.inverse[k])
    # GDAL agrees where its rule and ours coincide: from 3.7.1 on for the known profiles; before, where FIRST_COL
    # is the profile's origin
    if profile != "OTHER_SENSOR" and (GDAL_DIMAP_ORIGIN_BY_PROFILE or float(first) == origin):
        make_raster(tmp_path / "IMG_PNEO_T_R1C1.tif", 8, 8)
        md = gdal.Open(str(tmp_path / "IMG_PNEO_T_R1C1.tif")).GetMetadata("RPC")
        assert (v3.line_off, v3.samp_off) == (float(md["LINE_OFF"]), float(md["SAMP_OFF"]))


@pytest.mark.shared_data
def test_dimap_product_file_leads_to_its_rpc(rpc_dir, tmp_path):
    shutil.copy(rpc_dir / "rpc_PLEIADES.xml", tmp_path / "RPC_PHR1A_P_X.XML")
    (tmp_path / "DIM_PHR1A_P_X.XML").write_text(
        '<?xml version="1.0"?><Dimap_Document><Metadata_Identification><METADATA_FORMAT version="2.0">DIMAP'
        "</METADATA_FORMAT></Metadata_Identification><Geoposition><Geoposition_Models><Rational_Function_Model>"
        '<Component><COMPONENT_TITLE>RPC Model</COMPONENT_TITLE><COMPONENT_PATH href="RPC_PHR1A_P_X.XML" '
        'type="XML"/></Component></Rational_Function_Model></Geoposition_Models></Geoposition></Dimap_Document>')
    assert_same_rpc(read_rpc(tmp_path / "DIM_PHR1A_P_X.XML"), read_rpc(rpc_dir / "rpc_PLEIADES.xml"))


# -- _RPC.TXT writer ---------------------------------------------------------------------
def synthetic_rpc(**changes) -> Rpc:
    rng = np.random.default_rng(11)
    num = rng.normal(0, 1e-3, (4, 20))
    num[0, 2], num[2, 1] = -1.0, 1.0
    num[1, 0] = num[3, 0] = 1.0
    fields = dict(line_off=1000.25, samp_off=2000.75, lat_off=45.123456789012345, lon_off=7.0 / 3.0,
                  height_off=500.0, line_scale=1000.5, samp_scale=2000.5, lat_scale=0.05, lon_scale=0.07,
                  height_scale=600.0, line_num=num[0], line_den=num[1], samp_num=num[2], samp_den=num[3],
                  err_bias=1.5, err_rand=0.25, source="synthetic")
    fields.update(changes)
    return Rpc(**fields)


@pytest.mark.shared_data
@pytest.mark.parametrize("name", ["rpc_IKONOS.txt", "rpc_PLEIADES.xml", "JAX_068_001_RGB.json", None])
def test_write_rpc_txt_gdal_reads_it_exactly(rpc_dir, tmp_path, name, find_leftovers):
    rpc = synthetic_rpc() if name is None else read_rpc(rpc_dir / name)
    raster = make_raster(tmp_path / "scene.tif")
    side = rpc_txt_sidecar_path(raster)
    assert side == tmp_path / "scene_RPC.TXT"
    assert write_rpc_txt(rpc, side) == side
    text = side.read_bytes().decode("ascii")
    assert "\r" not in text
    lines = text.splitlines()
    assert all(re.fullmatch(r"[A-Z_0-9]+: \S+", line) for line in lines)
    assert len(lines) == 90 + (rpc.err_bias is not None) + (rpc.err_rand is not None)
    ds = gdal.Open(str(raster))
    assert str(side) in ds.GetFileList()  # GDAL picked the sidecar up
    md = ds.GetMetadata("RPC")
    ours = rpc.to_gdal_metadata()
    for key in ("LINE_OFF", "SAMP_OFF", "LAT_OFF", "LONG_OFF", "HEIGHT_OFF", "LINE_SCALE", "SAMP_SCALE",
                "LAT_SCALE", "LONG_SCALE", "HEIGHT_SCALE") + (("ERR_BIAS",) if rpc.err_bias is not None else ()):
        assert md[key] == ours[key], key  # the very same digits
    for key in ("LINE_NUM_COEFF", "LINE_DEN_COEFF", "SAMP_NUM_COEFF", "SAMP_DEN_COEFF"):
        assert md[key].split() == ours[key].split(), key
    back = read_rpc(side)
    for attr in SCALARS[:12]:
        assert getattr(back, attr) == getattr(rpc, attr), attr
    np.testing.assert_array_equal(back.samp_den, rpc.samp_den)
    assert find_leftovers(tmp_path) == []


def test_write_rpc_txt_failure_leaves_nothing(tmp_path, monkeypatch, find_leftovers):
    target = tmp_path / "x_RPC.TXT"
    target.write_text("old content")

    def broken_write(self, text, *args, **kwargs):
        with open(self, "w") as f:
            f.write(text[:100])
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_text", broken_write)
    with pytest.raises(OSError, match="No space left"):
        write_rpc_txt(synthetic_rpc(), target)
    monkeypatch.undo()
    assert target.read_text() == "old content"
    assert find_leftovers(tmp_path) == []
    (tmp_path / "folder_RPC.TXT").mkdir()
    with pytest.raises(OutputError, match="is an existing folder"):
        write_rpc_txt(synthetic_rpc(), tmp_path / "folder_RPC.TXT")


# -- VRT writer --------------------------------------------------------------------------
def gdal_project(ds, lon, lat, h):
    tr = gdal.Transformer(ds, None, ["METHOD=RPC"])
    pts, ok = tr.TransformPoints(1, np.column_stack([lon, lat, h]).tolist())
    pts = np.array(pts)
    assert all(ok)
    return pts[:, 0], pts[:, 1]


@pytest.mark.shared_data
def test_vrt_carries_exactly_our_rpc(pair, tmp_path, find_leftovers):
    src = pair / "img_01.tif"
    before, listing = digest(src), sorted(p.name for p in pair.iterdir())
    rpc = read_rpc(src)
    rpc = rpc.copy(samp_off=rpc.samp_off + 0.3, line_off=rpc.line_off - 1.0 / 3.0, min_lon=55.6, min_lat=-21.3,
                   max_lon=55.7, max_lat=-21.2, err_bias=0.1 + 0.2)  # differs from the file's own RPC tag
    vrt_path = write_rpc_vrt(src, rpc, tmp_path / "out" / "img_01_rpc.vrt")
    assert vrt_path == tmp_path / "out" / "img_01_rpc.vrt"
    vrt = gdal.Open(str(vrt_path))
    assert vrt.GetMetadata("RPC") == rpc.to_gdal_metadata()  # every digit
    back = Rpc.from_gdal_metadata(vrt.GetMetadata("RPC"))
    assert back.line_off == rpc.line_off and back.err_bias == rpc.err_bias and back.max_lat == -21.2
    orig = gdal.Open(str(src))
    assert (vrt.RasterXSize, vrt.RasterYSize, vrt.RasterCount) == (orig.RasterXSize, orig.RasterYSize, 1)
    assert vrt.GetRasterBand(1).DataType == orig.GetRasterBand(1).DataType == gdal.GDT_UInt16
    np.testing.assert_array_equal(vrt.ReadAsArray(), orig.ReadAsArray())
    # GDAL's RPC transformer on the VRT agrees with Rpc.project
    rng = np.random.default_rng(8)
    col, row, h = rng.uniform(0, 1024, 2000), rng.uniform(0, 1024, 2000), rng.uniform(2200, 2400, 2000)
    lon, lat = rpc.localise(col, row, h)
    c_ours, r_ours = rpc.project(lon, lat, h)
    c_gdal, r_gdal = gdal_project(vrt, lon, lat, h)
    # px; measured 2.0e-11.  GDAL's transformer is another implementation of the formula, with its own round-off
    # (and GDAL version): 1e-6 px is physically negligible and holds for any correct double implementation
    assert np.max(np.hypot(c_ours - c_gdal, r_ours - r_gdal)) <= 1e-6
    xml = vrt_path.read_text()
    assert f'<SourceFilename relativeToVRT="0">{src.absolute()}</SourceFilename>' in xml  # another folder
    again = read_rpc(vrt_path)  # our reader on the VRT (dispatch: XML that is a raster)
    assert_same_rpc(again, rpc)
    assert again.source == "img_01_rpc.vrt (GDAL VRT RPC metadata)"
    assert digest(src) == before and sorted(p.name for p in pair.iterdir()) == listing  # input untouched
    assert find_leftovers(tmp_path) == []


def test_vrt_next_to_raster_is_relative_and_opens_from_elsewhere(tmp_path, monkeypatch):
    data = tmp_path / "data"
    data.mkdir()
    src = make_raster(data / "src.tif", 50, 20, bands=2, dtype=gdal.GDT_Int16, nodata=-9999)
    ds = gdal.Open(str(src), gdal.GA_Update)
    ds.GetRasterBand(2).SetNoDataValue(-32768)
    ds.GetRasterBand(1).SetOffset(100.0)
    ds.GetRasterBand(1).SetScale(0.5)
    ds = None
    before = digest(src)
    rpc = synthetic_rpc()
    vrt_path = write_rpc_vrt(src, rpc, data / "src_rpc.vrt")
    xml = vrt_path.read_text()
    assert '<SourceFilename relativeToVRT="1">src.tif</SourceFilename>' in xml
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    vrt = gdal.Open(str(vrt_path))
    orig = gdal.Open(str(src))
    np.testing.assert_array_equal(vrt.ReadAsArray(), orig.ReadAsArray())
    for b in (1, 2):
        vb, ob = vrt.GetRasterBand(b), orig.GetRasterBand(b)
        assert vb.DataType == ob.DataType == gdal.GDT_Int16
        assert vb.GetNoDataValue() == ob.GetNoDataValue()
    assert vrt.GetRasterBand(1).GetScale() == 0.5 and vrt.GetRasterBand(1).GetOffset() == 100.0
    assert vrt.GetMetadata("RPC") == rpc.to_gdal_metadata()
    assert digest(src) == before


@pytest.mark.shared_data
def test_gdalwarp_rpc_uses_the_vrt(pair, tmp_path):
    src = pair / "img_01.tif"
    rpc = read_rpc(src)
    vrt_path = write_rpc_vrt(src, rpc, tmp_path / "img_rpc.vrt")
    out = tmp_path / "ortho.tif"
    ds = gdal.Warp(str(out), str(vrt_path), rpc=True, dstSRS="EPSG:4326", transformerOptions=["RPC_HEIGHT=2300"],
                   dstNodata=0)
    assert ds is not None
    data = ds.GetRasterBand(1).ReadAsArray()
    assert (data > 0).mean() > 0.9  # the image footprint fills its bounding box; measured 0.989
    gt = ds.GetGeoTransform()
    lon_c, lat_c = rpc.localise(512.0, 512.0, 2300.0)
    assert gt[0] < lon_c < gt[0] + gt[1] * ds.RasterXSize
    assert gt[3] + gt[5] * ds.RasterYSize < lat_c < gt[3]
    # the centre pixel of the image lands where the RPC says it does
    j = int((float(lon_c) - gt[0]) / gt[1])
    i = int((float(lat_c) - gt[3]) / gt[5])
    assert data[i, j] > 0


def test_vrt_refuses_to_overwrite_its_input(tmp_path):
    src = make_raster(tmp_path / "a.tif")
    vrt = write_rpc_vrt(src, synthetic_rpc(), tmp_path / "a.vrt")
    before = vrt.read_bytes()
    with pytest.raises(OutputError, match="would overwrite the raster"):
        write_rpc_vrt(vrt, synthetic_rpc(line_off=5.0), vrt)
    with pytest.raises(OutputError, match="would overwrite"):
        write_rpc_raster(src, synthetic_rpc(), src)
    assert vrt.read_bytes() == before


def test_vrt_failure_leaves_nothing(tmp_path, monkeypatch, find_leftovers):
    src = make_raster(tmp_path / "a.tif")

    def broken_check(*args):
        raise OutputError("simulated read-back failure")

    monkeypatch.setattr(rpc_writers, "_check_vrt", broken_check)
    with pytest.raises(OutputError, match="simulated"):
        write_rpc_vrt(src, synthetic_rpc(), tmp_path / "a_rpc.vrt")
    assert not (tmp_path / "a_rpc.vrt").exists()
    assert find_leftovers(tmp_path) == []


def test_vrt_of_unreadable_raster(tmp_path):
    (tmp_path / "junk.tif").write_bytes(b"not a tiff at all")
    with pytest.raises(InputError, match="GDAL cannot open"):
        write_rpc_vrt(tmp_path / "junk.tif", synthetic_rpc(), tmp_path / "junk.vrt")
    with pytest.raises(InputError, match="does not exist"):
        write_rpc_vrt(tmp_path / "missing.tif", synthetic_rpc(), tmp_path / "m.vrt")
    assert not (tmp_path / "junk.vrt").exists()


def test_write_rpc_raster_geotiff_and_vrt(tmp_path, find_leftovers):
    src = make_raster(tmp_path / "a.tif", 33, 21, dtype=gdal.GDT_Float32, nodata=-1.0)
    rpc = synthetic_rpc()
    tif = write_rpc_raster(src, rpc, tmp_path / "out" / "a_rpc.tif")
    ds = gdal.Open(str(tif))
    md = ds.GetMetadata("RPC")
    ours = rpc.to_gdal_metadata()
    for key in ("LINE_OFF", "LAT_OFF", "LONG_OFF", "LAT_SCALE"):
        # GeoTIFF tag: GDAL prints %.15g, a rounding of up to 5e-15 relative; measured 1.5e-15
        assert float(md[key]) == pytest.approx(float(ours[key]), rel=1e-14, abs=0)
    np.testing.assert_allclose(np.array(md["SAMP_NUM_COEFF"].split(), float), rpc.samp_num, rtol=1e-14,
                               atol=0)  # measured 3.7e-15
    np.testing.assert_array_equal(ds.ReadAsArray(), gdal.Open(str(src)).ReadAsArray())
    assert ds.GetRasterBand(1).GetNoDataValue() == -1.0
    vrt = write_rpc_raster(src, rpc, tmp_path / "a_rpc.vrt")
    assert gdal.Open(str(vrt)).GetMetadata("RPC") == ours
    with pytest.raises(OutputError, match="must end in .vrt or .tif"):
        write_rpc_raster(src, rpc, tmp_path / "a_rpc.img")
    assert find_leftovers(tmp_path) == []


def test_vrt_of_a_window(tmp_path, find_leftovers):
    """write_rpc_vrt/write_rpc_raster with a window: the window's pixels, its own grid (geotransform moved, the
    RPC given in it), the mask windowed, the window and the source recorded; GDAL is the truth for the pixels."""
    from sar_optical_stereo.core.rpc.io import WINDOW_KEY, WINDOW_SOURCE_KEY, pixel_grid_note, read_raster_window

    src = make_raster(tmp_path / "a.tif", 60, 45, bands=2, nodata=7)
    ds = gdal.Open(str(src), gdal.GA_Update)
    ds.SetGeoTransform((500000.0, 2.0, 0.5, 4000000.0, 0.25, -2.0))
    ds.CreateMaskBand(gdal.GMF_PER_DATASET)
    mask = (np.arange(60 * 45).reshape(45, 60) % 3 != 0).astype(np.uint8) * 255
    ds.GetRasterBand(1).GetMaskBand().WriteArray(mask)
    ds = None
    rpc = synthetic_rpc()
    window = (11, 7, 30, 20)
    local = rpc.in_window(11, 7, 30, 20)
    lon, lat = rpc.localise(np.array([15.2, 38.9]), np.array([9.1, 25.7]), np.array([100.0, 200.0]))
    col, row = local.project(lon, lat, np.array([100.0, 200.0]))
    np.testing.assert_allclose(col, [15.2 - 11, 38.9 - 11], rtol=0, atol=1e-9)  # px: the same model, moved
    np.testing.assert_allclose(row, [9.1 - 7, 25.7 - 7], rtol=0, atol=1e-9)
    assert local.image_size == (30, 20) and local.samp_off == rpc.samp_off - 11
    for out in (tmp_path / "w.vrt", tmp_path / "w.tif"):
        write_rpc_raster(src, local, out, window=window)
        got, orig = gdal.Open(str(out)), gdal.Open(str(src))
        assert (got.RasterXSize, got.RasterYSize, got.RasterCount) == (30, 20, 2)
        np.testing.assert_array_equal(got.ReadAsArray(), orig.ReadAsArray(11, 7, 30, 20))
        np.testing.assert_array_equal(got.GetRasterBand(1).GetMaskBand().ReadAsArray(), mask[7:27, 11:41])
        assert got.GetRasterBand(2).GetNoDataValue() == 7
        # the geotransform: the window's pixel (0, 0) lies where the source's (11, 7) does
        gt = got.GetGeoTransform()
        assert gt == pytest.approx((500000.0 + 11 * 2.0 + 7 * 0.5, 2.0, 0.5, 4000000.0 + 11 * 0.25 - 7 * 2.0,
                                    0.25, -2.0), rel=0, abs=1e-9)  # m
        assert got.GetMetadataItem(WINDOW_KEY) == "11,7,30,20"
        assert Path(got.GetMetadataItem(WINDOW_SOURCE_KEY)) == src.absolute()
        assert read_raster_window(out) == (window, str(src.absolute()))
        assert "pixel (0, 0) is pixel (11, 7) there" in pixel_grid_note(out, "reference")
    assert gdal.Open(str(tmp_path / "w.vrt")).GetMetadata("RPC") == local.to_gdal_metadata()  # every digit
    assert read_raster_window(src) is None and pixel_grid_note(src) == ""
    for bad, message in (((11.5, 7, 30, 20), "whole numbers"), ((40, 7, 30, 20), "leaves the raster"),
                         ((0, 0, 0, 5), "empty"), ((1, 2, 3), "whole numbers")):
        with pytest.raises(InputError, match=message):
            write_rpc_vrt(src, local, tmp_path / "bad.vrt", window=bad)
    with pytest.raises(RpcError, match="whole pixels"):
        rpc.in_window(0.5, 0)
    assert find_leftovers(tmp_path) == []


def test_whole_pixel_window():
    from sar_optical_stereo.core.rpc.fit import whole_pixel_window

    assert whole_pixel_window(None, (100, 80)) is None
    assert whole_pixel_window((10, 20, 30, 40), (100, 80)) == (10, 20, 30, 40)
    assert whole_pixel_window((10.4, 20.0000000001, 30.2, 40), (100, 80)) == (10, 20, 31, 40)  # widened
    assert whole_pixel_window((90.5, 0, 9.5, 80), (100, 80)) == (90, 0, 10, 80)
    with pytest.raises(InputError, match="leaves the image"):
        whole_pixel_window((90, 0, 20, 10), (100, 80))
