"""Point clouds from height maps (core/pointcloud): checked against direct model calls, independent pyproj
calls, plain numpy loops and what laspy, OGR and GDAL read back from the files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyproj
import pytest
from osgeo import gdal, ogr, osr

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.pointcloud import (
    DSM_NODATA,
    PointSet,
    point_cloud_summary,
    points_from_heights,
    rasterise_dsm,
    stretch_to_uint16,
    utm_crs,
    write_dsm,
    write_height_map,
    write_las,
    write_points_gpkg,
)
from sar_optical_stereo.core.rpc.model import Rpc


def _linear_rpc(lon_off=11.57, lat_off=48.14, size=(400, 300)):
    """An affine-like camera: sample ~ lon (+ a little height parallax), line ~ -lat; ~1 m pixels at 48 N."""
    num_s, num_l, den = np.zeros(20), np.zeros(20), np.zeros(20)
    num_s[1], num_s[3] = 1.0, 0.05
    num_l[2], num_l[3] = -1.0, 0.02
    den[0] = 1.0
    return Rpc(line_off=150.0, samp_off=200.0, lat_off=lat_off, lon_off=lon_off, height_off=500.0,
               line_scale=150.0, samp_scale=200.0, lat_scale=0.0015, lon_scale=0.0027, height_scale=500.0,
               line_num=num_l, line_den=den, samp_num=num_s, samp_den=den, source="linear test camera",
               image_size=size)


def _height_map(shape=(12, 17), seed=0):
    rng = np.random.default_rng(seed)
    h = rng.uniform(300.0, 700.0, shape).astype(np.float32)
    h[rng.random(shape) < 0.2] = np.nan
    return h


def _point_set(n=500, seed=1, crs="EPSG:32632"):
    rng = np.random.default_rng(seed)
    x = 690_000.0 + rng.uniform(0, 300, n)
    y = 5_334_000.0 + rng.uniform(0, 200, n)
    z = rng.uniform(400, 600, n)
    lon, lat = pyproj.Transformer.from_crs(crs, "EPSG:4326", always_xy=True).transform(x, y)
    attrs = {"cost": rng.integers(0, 5000, n).astype(np.uint16),
             "target_intensity": rng.gamma(2.0, 50.0, n).astype(np.float32)}
    return PointSet(x, y, z, lon, lat, z, rng.uniform(0, 100, n), rng.uniform(0, 100, n), pyproj.CRS(crs), attrs)


# --- utm_crs ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("lon, lat, epsg", [(11.57, 48.14, 32632),     # Munich
                                            (55.5, -21.0, 32740),      # La Reunion
                                            (-74.0, 40.7, 32618),      # New York
                                            (151.2, -33.9, 32756),     # Sydney
                                            (-0.1, 51.5, 32630),       # London, just west of Greenwich
                                            (0.1, 51.5, 32631),
                                            (179.9, -17.8, 32760),     # Fiji
                                            (-180.0, 10.0, 32601), (180.0, 10.0, 32601),
                                            (11.0, 0.0, 32632), (11.0, -1e-9, 32732)])
def test_utm_zone_of_known_places(lon, lat, epsg):
    assert utm_crs(lon, lat).to_epsg() == epsg


def test_utm_zone_agrees_with_the_epsg_areas_of_use():
    """Independent: PROJ's database lists the WGS84 UTM CRS whose area of use holds a point."""
    from pyproj.aoi import AreaOfInterest
    from pyproj.database import query_utm_crs_info

    rng = np.random.default_rng(3)
    for lon, lat in zip(rng.uniform(-179, 179, 40), rng.uniform(-79, 83, 40)):
        if abs((lon + 180) % 6) < 1e-3 or abs(lat) < 1e-3:  # on a zone edge two CRSs hold the point
            continue
        found = query_utm_crs_info(datum_name="WGS 84", area_of_interest=AreaOfInterest(lon, lat, lon, lat))
        codes = {int(c.code) for c in found if c.code.startswith(("326", "327"))}
        assert codes == {utm_crs(lon, lat).to_epsg()}, (lon, lat)


def test_utm_crs_refuses_what_is_no_lonlat():
    for lon, lat in ((np.nan, 0.0), (0.0, 95.0)):
        with pytest.raises(InputError):
            utm_crs(lon, lat)


# --- points_from_heights ------------------------------------------------------------------------------------
def test_points_come_from_the_model_and_pyproj_directly():
    rpc = _linear_rpc()
    heights = _height_map()
    rng = np.random.default_rng(5)
    cost = rng.integers(0, 60000, heights.shape).astype(np.uint16)
    ref = rng.random(heights.shape).astype(np.float32)
    col_off, row_off = 123, 45
    pts = points_from_heights(rpc, heights, (col_off, row_off), attributes={"cost": cost, "ref": ref})

    ii, jj = np.nonzero(np.isfinite(heights))
    assert len(pts) == ii.size == np.isfinite(heights).sum()
    np.testing.assert_array_equal(pts.col, col_off + jj + 0.5)  # pixel centres, GDAL's convention
    np.testing.assert_array_equal(pts.row, row_off + ii + 0.5)
    np.testing.assert_array_equal(pts.h, heights[ii, jj].astype(np.float64))
    np.testing.assert_array_equal(pts.z, pts.h)  # z is the ellipsoidal height
    lon, lat = rpc.localise(col_off + jj + 0.5, row_off + ii + 0.5, heights[ii, jj].astype(np.float64))
    np.testing.assert_array_equal(pts.lon, lon)
    np.testing.assert_array_equal(pts.lat, lat)
    assert pts.crs.to_epsg() == 32632  # Munich
    x, y = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32632", always_xy=True).transform(lon, lat)
    np.testing.assert_array_equal(pts.x, x)  # m: the same PROJ operation, bit for bit
    np.testing.assert_array_equal(pts.y, y)
    np.testing.assert_array_equal(pts.attributes["cost"], cost[ii, jj])
    assert pts.attributes["cost"].dtype == np.uint16
    np.testing.assert_array_equal(pts.attributes["ref"], ref[ii, jj])
    # the points project back onto their pixels: Newton stops below 1e-9 px (guaranteed, else localise raises);
    # then lon, lat are rounded to doubles: half an ulp of 48.14 deg (3.6e-15 deg) is 3.6e-10 px of lines here
    # (1.5e-3 deg over 150 lines), of 11.57 deg 6.6e-11 px of samples; the evaluation's own round-off is ~1e-13 px.
    # Bound 1e-9 + 3.6e-10 + margin.  Measured 6.6e-11 (samples), 3.5e-10 (lines): the rounding of lon, lat itself
    c, r = rpc.project(pts.lon, pts.lat, pts.h)
    np.testing.assert_allclose(c, pts.col, rtol=0, atol=1.5e-9)
    np.testing.assert_allclose(r, pts.row, rtol=0, atol=1.5e-9)


def test_points_on_a_resampled_grid_and_in_a_given_crs():
    rpc = _linear_rpc()
    heights = _height_map((6, 8), seed=2)
    jj, ii = np.meshgrid(np.arange(8), np.arange(6))
    pc, pr = 50.25 + 1.5 * jj, 80.75 + 1.5 * ii  # a grid of 1.5 reference pixels
    pc[0, 0] = np.nan
    pts = points_from_heights(rpc, heights, (999, 999), crs="EPSG:3857", pixel_cols=pc, pixel_rows=pr)
    keep = np.isfinite(heights) & np.isfinite(pc)
    assert len(pts) == keep.sum()
    np.testing.assert_array_equal(pts.col, pc[keep])  # the window offset is not added to given positions
    np.testing.assert_array_equal(pts.row, pr[keep])
    lon, lat = rpc.localise(pc[keep], pr[keep], heights[keep].astype(np.float64))
    x, y = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:3857", always_xy=True).transform(lon, lat)
    np.testing.assert_array_equal(pts.x, x)
    assert pts.crs == pyproj.CRS("EPSG:3857")


def test_real_pleiades_rpc_over_la_reunion_gives_utm_40_south(shared_data):
    path = shared_data / "s2p_pleiades_pair" / "img_01.tif"
    rpc = Rpc.from_gdal_metadata(gdal.Open(str(path)).GetMetadata("RPC"), source=str(path))
    heights = np.full((5, 7), rpc.height_off, np.float32)
    heights[2, 3] = np.nan
    pts = points_from_heights(rpc, heights, (500, 400))
    assert pts.crs.to_epsg() == 32740
    lon, lat = rpc.localise(pts.col, pts.row, pts.h)
    x, y = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32740", always_xy=True).transform(lon, lat)
    np.testing.assert_array_equal(pts.x, x)
    np.testing.assert_array_equal(pts.y, y)
    # neighbouring pixels of a 0.5 m Pleiades image lie about 0.5 m apart on the ground (measured 0.507 m)
    step = np.hypot(pts.x[1] - pts.x[0], pts.y[1] - pts.y[0])
    assert 0.45 < step < 0.6, step


def test_no_valid_height_is_a_clear_error():
    with pytest.raises(InputError, match="no valid height"):
        points_from_heights(_linear_rpc(), np.full((3, 4), np.nan, np.float32))


def test_heights_the_model_refuses_raise_or_are_dropped():
    rpc = _linear_rpc()  # heights 0 .. 1000 m
    heights = np.full((2, 3), 500.0)
    heights[0, 1] = 5000.0
    with pytest.raises(InputError):
        points_from_heights(rpc, heights, (10, 10))
    pts = points_from_heights(rpc, heights, (10, 10), on_failure="drop")
    assert len(pts) == 5 and np.all(pts.h == 500.0)


def test_bad_inputs_are_refused():
    rpc = _linear_rpc()
    heights = _height_map((3, 4))
    with pytest.raises(InputError, match="attribute"):
        points_from_heights(rpc, heights, attributes={"cost": np.zeros((4, 3))})
    with pytest.raises(InputError, match="vertical datum"):
        points_from_heights(rpc, heights, crs="EPSG:32632+5773")
    with pytest.raises(InputError, match="Unknown vertical datum 'navd88'"):
        points_from_heights(rpc, heights, vertical="navd88")
    with pytest.raises(InputError, match="both"):
        points_from_heights(rpc, heights, pixel_cols=np.zeros((3, 4)))


# --- LAS ---------------------------------------------------------------------------------------------------
def test_las_reads_back_with_laspy(tmp_path, find_leftovers):
    import laspy

    pts = _point_set()
    path = write_las(tmp_path / "cloud.las", pts, intensity="target_intensity", extra=["cost", "target_intensity"])
    las = laspy.read(str(path))
    assert las.header.version.major == 1 and las.header.version.minor == 4
    assert len(las.points) == len(pts)
    # coordinates are stored as integers of 1 mm: off by 0.5 mm at most, plus 1 um (physically negligible) for the
    # round-off of scaling coordinates of 5.3e6 m (an ulp there is 9.3e-10 m); measured at most 0.5 mm - 2e-8 m
    for got, want in ((las.x, pts.x), (las.y, pts.y), (las.z, pts.z)):
        assert np.max(np.abs(np.asarray(got) - want)) <= 0.5e-3 + 1e-6
    # the CRS says what z is: WGS 84 / UTM 32N with an ellipsoidal height axis (before: the 2-D EPSG:32632)
    crs = las.header.parse_crs()
    assert crs == pts.crs.to_3d() and len(crs.axis_info) == 3 and not crs.is_compound
    assert crs.axis_info[2].name == "Ellipsoidal height" and crs.axis_info[2].unit_name == "metre"
    srs = osr.SpatialReference()
    assert srs.ImportFromWkt(crs.to_wkt()) == 0 and srs.GetAxesCount() == 3  # GDAL reads it too
    assert srs.GetAuthorityCode("PROJCS") in (None, "32632")
    np.testing.assert_array_equal(np.asarray(las["cost"]), pts.attributes["cost"].astype(np.float32))
    np.testing.assert_array_equal(np.asarray(las["target_intensity"]), pts.attributes["target_intensity"])
    np.testing.assert_array_equal(np.asarray(las.intensity), stretch_to_uint16(pts.attributes["target_intensity"]))
    assert find_leftovers(tmp_path) == []


def _las_header_fields(path):
    """The public header block's point counts as the LAS 1.4 specification lays them out (our reading of
    the bytes, not laspy's): legacy count (offset 107), legacy counts by return (111, 5 x uint32), the
    64-bit count (247) and the 64-bit counts by return (255, 15 x uint64)."""
    import struct

    raw = Path(path).read_bytes()[:375]
    assert raw[:4] == b"LASF" and raw[24:26] == bytes([1, 4])  # signature, version 1.4
    legacy = struct.unpack_from("<I", raw, 107)[0]
    legacy_by_return = struct.unpack_from("<5I", raw, 111)
    count = struct.unpack_from("<Q", raw, 247)[0]
    by_return = struct.unpack_from("<15Q", raw, 255)
    return legacy, legacy_by_return, count, by_return


@pytest.mark.parametrize("suffix", [".las", ".laz"])
def test_every_point_is_return_one_of_one_and_laz_is_compressed(tmp_path, suffix, find_leftovers):
    """LAS 1.4: a point alone in its pulse has return number 1 of 1 (before: 0 of 0, which readers count
    as no return at all); a .laz name gives a compressed file (before: refused) with the same points."""
    import laspy

    pts = _point_set()
    path = write_las(tmp_path / f"cloud{suffix}", pts, intensity="target_intensity")
    las = laspy.read(str(path))
    n = len(pts)
    assert np.all(np.asarray(las.return_number) == 1) and np.all(np.asarray(las.number_of_returns) == 1)
    legacy, legacy_by_return, count, by_return = _las_header_fields(path)
    assert count == n and by_return[0] == n and sum(by_return[1:]) == 0
    assert legacy == 0 and legacy_by_return == (0,) * 5  # LAS 1.4: zero for point formats 6-10
    compressed = any(v.record_id == 22204 for v in las.vlrs) or las.header.are_points_compressed
    assert compressed == (suffix == ".laz")
    if suffix == ".laz":
        plain = laspy.read(str(write_las(tmp_path / "plain.las", pts, intensity="target_intensity")))
        assert las.points.array.tobytes() == plain.points.array.tobytes()
        assert path.stat().st_size < (tmp_path / "plain.las").stat().st_size
    assert find_leftovers(tmp_path) == []


def _parse_las14(path):
    """The LAS 1.4 (R15) public header block, its VLRs and point records, parsed here with struct (not laspy):
    the reader the writer is checked against.  Offsets and types from the specification's Table 3 (header),
    Table 4/5 (VLR header, 54 bytes) and Table 15 (point data record format 6, 30 bytes)."""
    import struct

    raw = Path(path).read_bytes()
    h = {}
    assert raw[:4] == b"LASF"
    h["global_encoding"] = struct.unpack_from("<H", raw, 6)[0]
    h["version"] = (raw[24], raw[25])
    h["header_size"] = struct.unpack_from("<H", raw, 94)[0]
    h["offset_to_points"] = struct.unpack_from("<I", raw, 96)[0]
    h["n_vlrs"] = struct.unpack_from("<I", raw, 100)[0]
    h["format"] = raw[104]
    h["record_length"] = struct.unpack_from("<H", raw, 105)[0]
    h["legacy_count"] = struct.unpack_from("<I", raw, 107)[0]
    h["legacy_by_return"] = struct.unpack_from("<5I", raw, 111)
    h["scales"] = struct.unpack_from("<3d", raw, 131)
    h["offsets"] = struct.unpack_from("<3d", raw, 155)
    max_x, min_x, max_y, min_y, max_z, min_z = struct.unpack_from("<6d", raw, 179)
    h["bounds"] = (min_x, max_x, min_y, max_y, min_z, max_z)
    h["count"] = struct.unpack_from("<Q", raw, 247)[0]
    h["by_return"] = struct.unpack_from("<15Q", raw, 255)
    assert h["header_size"] == 375  # LAS 1.4
    vlrs, pos = [], h["header_size"]
    for _ in range(h["n_vlrs"]):
        user_id = raw[pos + 2:pos + 18].rstrip(b"\0").decode("ascii")
        record_id, length = struct.unpack_from("<HH", raw, pos + 18)
        vlrs.append((user_id, record_id, raw[pos + 54:pos + 54 + length]))
        pos += 54 + length
    h["vlrs"] = vlrs
    h["points_raw"] = raw[h["offset_to_points"]:]
    return h


@pytest.mark.parametrize("datum", ["ellipsoid", "egm96"])
def test_the_las_header_agrees_with_the_points_by_the_specification(tmp_path, datum):
    """LAS 1.4 R15, read with our own struct parser: version 1.4, point data format 6 with its 30-byte record
    plus the extra bytes, point counts (64-bit and by return; the legacy ones zero for format 6), the bounds
    equal to the extremes of the stored points, scales and offsets that give the points back, the CRS as an
    OGC WKT VLR (LASF_Projection, record 2112) with the global-encoding WKT bit (bit 4) set and that WKT the
    CRS that says what z is: 3-D for ellipsoidal heights, compound with EGM96 height for geoid heights."""
    pts = _point_set(777)
    if datum != "ellipsoid":
        pts = PointSet(pts.x, pts.y, pts.z - 47.0, pts.lon, pts.lat, pts.h, pts.col, pts.row, pts.crs,
                       pts.attributes, datum)
    path = write_las(tmp_path / "cloud.las", pts, intensity="target_intensity", extra=["cost"])
    h = _parse_las14(path)
    n = len(pts)
    assert h["version"] == (1, 4) and h["format"] == 6
    assert h["record_length"] == 30 + 4  # format 6 is 30 bytes; one float32 extra dimension
    assert h["global_encoding"] & (1 << 4)  # WKT, as format 6 requires
    assert h["count"] == n and h["by_return"][0] == n and sum(h["by_return"][1:]) == 0
    assert h["legacy_count"] == 0 and h["legacy_by_return"] == (0,) * 5
    assert h["scales"] == (0.001, 0.001, 0.001)
    assert h["offsets"] == tuple(float(np.floor(v.min())) for v in (pts.x, pts.y, pts.z))
    rec = np.frombuffer(h["points_raw"], np.dtype([("X", "<i4"), ("Y", "<i4"), ("Z", "<i4"), ("intensity", "<u2"),
                                                    ("returns", "u1"), ("flags", "u1"), ("classification", "u1"),
                                                    ("user_data", "u1"), ("scan_angle", "<i2"),
                                                    ("point_source_id", "<u2"), ("gps_time", "<f8"),
                                                    ("cost", "<f4")]), count=n)
    assert len(h["points_raw"]) == n * h["record_length"]
    xyz = [rec[k] * s + o for k, s, o in zip("XYZ", h["scales"], h["offsets"])]
    for got, want in zip(xyz, (pts.x, pts.y, pts.z)):
        # integers of 1 mm: at most half of it off, plus 1e-6 m for the round-off at 5.3e6 m (an ulp: 9.3e-10 m)
        assert np.max(np.abs(got - want)) <= 0.5e-3 + 1e-6
    # the header's bounds are the extremes of the stored points (the same scaling; exact to an ulp of 5.3e6 m)
    stored = (xyz[0].min(), xyz[0].max(), xyz[1].min(), xyz[1].max(), xyz[2].min(), xyz[2].max())
    np.testing.assert_allclose(h["bounds"], stored, rtol=0, atol=1e-9)
    assert np.all(rec["returns"] & 0x0F == 1) and np.all(rec["returns"] >> 4 == 1)  # return 1 of 1
    np.testing.assert_array_equal(rec["intensity"], stretch_to_uint16(pts.attributes["target_intensity"]))
    np.testing.assert_array_equal(rec["cost"], pts.attributes["cost"].astype(np.float32))
    wkt = [data for user, rid, data in h["vlrs"] if user == "LASF_Projection" and rid == 2112]
    assert len(wkt) == 1 and not any(user == "LASF_Projection" and rid in (34735, 34736, 34737)
                                     for user, rid, _ in h["vlrs"])  # no GeoTIFF keys beside the WKT
    crs = pyproj.CRS.from_wkt(wkt[0].rstrip(b"\0").decode("utf-8"))
    horizontal = crs.sub_crs_list[0] if crs.is_compound else crs
    assert horizontal.name == "WGS 84 / UTM zone 32N"
    if datum == "ellipsoid":
        assert not crs.is_compound and crs.axis_info[2].name == "Ellipsoidal height"
    else:
        assert crs.is_compound and crs.sub_crs_list[1].to_epsg() == 5773
        assert pyproj.CRS("EPSG:32632+5773").equals(crs)
    srs = osr.SpatialReference()  # GDAL (what QGIS reads CRSs with) takes the WKT as well
    assert srs.ImportFromWkt(wkt[0].rstrip(b"\0").decode("utf-8")) == 0 and srs.GetAxesCount() == 3
    assert bool(srs.IsCompound()) == (datum != "ellipsoid")


def test_our_dsm_is_read_back_as_a_dem_in_its_datum(tmp_path):
    """A DSM of ellipsoidal heights keeps its 2-D CRS (QGIS 3.22 shows it as the EPSG code) and says the datum in
    its metadata; read back as a DEM with the datum on auto it is taken as ellipsoidal (before: as EGM96, SRTM's
    default, 40+ m off).  Geoid heights: the compound CRS says it."""
    from sar_optical_stereo.core.io.dem import Dem

    pts = _point_set(400)
    path = write_dsm(tmp_path / "e.tif", rasterise_dsm(pts, 5.0))
    assert pyproj.CRS(gdal.Open(str(path)).GetProjection()).to_epsg() == 32632
    dem = Dem.open(path)
    assert dem.vertical_datum == "ellipsoid" and "declares WGS84 ellipsoidal heights" in dem.datum_note
    geo = PointSet(pts.x, pts.y, pts.z - 47.0, pts.lon, pts.lat, pts.h, pts.col, pts.row, pts.crs, {}, "egm96")
    assert Dem.open(write_dsm(tmp_path / "g.tif", rasterise_dsm(geo, 5.0))).vertical_datum == "egm96"


def test_geoid_heights_are_converted_and_follow_into_every_output(tmp_path):
    """vertical="egm96": z = h - N (PROJ's egm96_15 grid, applied here directly as the truth); the LAS says
    EGM96 height (compound CRS), the DSM too (GeoTIFF, its metadata) and the GeoPackage's z and CRS alike."""
    rpc = _linear_rpc()
    heights = _height_map((6, 8))
    ell = points_from_heights(rpc, heights, (10, 10))
    geo = points_from_heights(rpc, heights, (10, 10), vertical="egm96")
    assert geo.vertical_datum == "egm96" and ell.vertical_datum == "ellipsoid"
    _, _, truth = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4326+5773", always_xy=True).transform(
        ell.lon, ell.lat, ell.h)
    # the same grid through another pipeline object: round-off only (measured 0); 1e-9 m
    np.testing.assert_allclose(geo.z, truth, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(geo.h, ell.h)
    assert np.all(np.abs(geo.z - geo.h) > 20)  # N is tens of metres there
    las = write_las(tmp_path / "g.las", geo)
    from sar_optical_stereo.core.accuracy import read_cloud

    back = read_cloud(las)  # our reader takes the compound CRS's datum
    assert back.vertical_datum == "egm96"
    dsm_path = write_dsm(tmp_path / "g.tif", rasterise_dsm(geo, 1.0))
    ds = gdal.Open(str(dsm_path))
    crs = pyproj.CRS(ds.GetProjection())
    assert crs.is_compound and crs.sub_crs_list[1].to_epsg() == 5773
    assert "EGM96" in ds.GetMetadata()["SARSTEREO_VERTICAL"]
    ds = None
    gpkg = write_points_gpkg(tmp_path / "g.gpkg", geo)
    ds = ogr.Open(str(gpkg))
    lyr = ds.GetLayer(0)
    assert pyproj.CRS(lyr.GetSpatialRef().ExportToWkt(["FORMAT=WKT2_2018"])).is_compound
    zs = np.array([f.GetGeometryRef().GetZ() for f in lyr])
    np.testing.assert_array_equal(zs, geo.z)
    lyr = ds = None


def test_intensity_stretch_is_a_robust_percentile_stretch():
    rng = np.random.default_rng(7)
    v = rng.normal(100.0, 10.0, 10_001)
    v[:5] = [1e6, -1e6, np.nan, np.inf, 1e5]  # outliers and non-finite values
    out = stretch_to_uint16(v)
    finite = v[np.isfinite(v)]
    lo, hi = np.percentile(finite, 0.5), np.percentile(finite, 99.5)
    assert out.dtype == np.uint16
    assert out[2] == 0 and out[3] == 0  # non-finite -> 0
    assert np.all(out[np.isfinite(v) & (v <= lo)] == 0) and np.all(out[np.isfinite(v) & (v >= hi)] == 65535)
    mid = np.isfinite(v) & (v > lo) & (v < hi)
    expected = (v[mid] - lo) / (hi - lo) * 65535.0  # linear in between, rounded to the nearest level
    # half a level, plus 1e-6 of a level for another order of the same operations (a few ulp of 65535: 1e-11)
    assert np.max(np.abs(out[mid] - expected)) <= 0.5 + 1e-6
    assert np.all(stretch_to_uint16(np.full(4, 3.0)) == 0)


def test_las_needs_a_projected_crs_and_valid_names(tmp_path):
    pts = _point_set(20)
    geo = PointSet(pts.lon, pts.lat, pts.z, pts.lon, pts.lat, pts.h, pts.col, pts.row, pyproj.CRS("EPSG:4326"))
    with pytest.raises(InputError, match="projected"):
        write_las(tmp_path / "geo.las", geo)
    with pytest.raises(InputError, match="extra dimension"):
        write_las(tmp_path / "bad.las", pts, extra={"intensity": pts.z})
    with pytest.raises(InputError, match="no attribute"):
        write_las(tmp_path / "bad.las", pts, extra=["nope"])
    assert list(tmp_path.iterdir()) == []


# --- DSM ---------------------------------------------------------------------------------------------------
def _median_per_cell_loop(x, y, z, gt, shape):
    """The reference: for each cell, np.median of the points inside its edges (plain loop)."""
    x0, res, _, top, _, _ = gt
    out = np.full(shape, np.nan, np.float32)
    for r in range(shape[0]):
        for c in range(shape[1]):
            inside = ((x >= x0 + c * res) & (x < x0 + (c + 1) * res)
                      & (y < top - r * res) & (y >= top - (r + 1) * res))
            if inside.any():
                out[r, c] = np.float32(np.median(z[inside]))
    return out


def test_dsm_cell_is_the_median_of_its_points():
    rng = np.random.default_rng(11)
    n = 3000
    x = 500_003.3 + rng.uniform(0, 20, n)
    y = 4_200_001.7 + rng.uniform(0, 15, n)
    z = rng.normal(100, 5, n)
    z[::7] = z[1::7][: z[::7].size]  # ties
    crs = pyproj.CRS("EPSG:32633")
    pts = PointSet(x, y, z, x, y, z, x, y, crs)
    dsm = rasterise_dsm(pts, 2.0)
    x0, res, rot1, top, rot2, nres = dsm.geotransform
    assert (res, rot1, rot2, nres) == (2.0, 0.0, 0.0, -2.0)
    assert x0 % 2.0 == 0 and top % 2.0 == 0  # aligned to multiples of the resolution
    assert x0 <= x.min() < x0 + res and top - res < y.max() <= top
    ref = _median_per_cell_loop(x, y, z, dsm.geotransform, dsm.array.shape)
    # exact, even counts included: both take the middle value, or fl(a + b) / 2 of the two middle ones
    np.testing.assert_array_equal(dsm.array, ref)
    assert dsm.array.dtype == np.float32
    counts = dsm.count
    assert counts.sum() == n and (counts % 2 == 0).any() and (counts % 2 == 1).any()
    assert np.array_equal(np.isnan(dsm.array), counts == 0)


def test_dsm_bounds_snap_outwards_and_empty_cells_are_nodata():
    x = np.array([10.2, 10.4, 13.9, 19.99])
    y = np.array([20.1, 20.2, 25.0, 29.5])
    z = np.array([1.0, 3.0, 5.0, 7.0])
    pts = PointSet(x, y, z, x, y, z, x, y, pyproj.CRS("EPSG:32632"))
    dsm = rasterise_dsm(pts, 1.0, bounds=(9.5, 18.2, 21.3, 30.0))
    assert dsm.geotransform == (9.0, 1.0, 0.0, 30.0, 0.0, -1.0)
    assert dsm.array.shape == (12, 13) and dsm.bounds == (9.0, 18.0, 22.0, 30.0)
    # cell of (10.2, 20.1) and (10.4, 20.2): column 1, row 30 - 21 = 9 -> median of 1 and 3
    assert dsm.array[9, 1] == 2.0 and dsm.count[9, 1] == 2
    assert dsm.array[4, 4] == 5.0 and dsm.array[0, 10] == 7.0
    assert np.isnan(dsm.array).sum() == dsm.array.size - 3
    np.testing.assert_array_equal(dsm.with_nodata()[np.isnan(dsm.array)], DSM_NODATA)
    inner = rasterise_dsm(pts, 1.0, bounds=(10.0, 20.0, 14.0, 26.0))  # the last point lies outside
    assert inner.count.sum() == 3


def test_hole_filling_fills_small_holes_only():
    res = 1.0
    jj, ii = np.meshgrid(np.arange(12), np.arange(10))
    rng = np.random.default_rng(2)
    z = rng.uniform(0, 10, ii.shape)
    keep = np.ones(ii.shape, bool)
    keep[3, 3] = False            # a one-cell hole
    keep[5:8, 6:10] = False       # a 12-cell hole
    x, y = jj[keep] + 0.5, 9.5 - ii[keep]
    pts = PointSet(x, y, z[keep], x, y, z[keep], x, y, pyproj.CRS("EPSG:32632"))
    plain = rasterise_dsm(pts, res)
    assert np.isnan(plain.array[3, 3]) and np.isnan(plain.array[5:8, 6:10]).all()
    filled = rasterise_dsm(pts, res, fill_holes=1)
    neighbours = np.r_[z[2, 2:5], z[3, 2], z[3, 4], z[4, 2:5]].astype(np.float32)
    # mean in float64, stored float32; exact in any order: eight float32 values in [1, 9] sum exactly in float64
    # (they span fewer than 53 bits) and / 8 is exact
    assert filled.array[3, 3] == np.float32(neighbours.astype(np.float64).mean())
    assert filled.count[3, 3] == 0
    assert np.isnan(filled.array[5:8, 6:10]).all()
    np.testing.assert_array_equal(filled.array[keep], plain.array[keep])
    big = rasterise_dsm(pts, res, fill_holes=12)
    assert np.isfinite(big.array).all()
    block = big.array[5:8, 6:10]
    assert block.min() >= z.min() - 1e-6 and block.max() <= z.max() + 1e-6  # means of neighbours


def test_dsm_geotiff_reads_back_with_gdal(tmp_path, find_leftovers):
    pts = _point_set(800)
    dsm = rasterise_dsm(pts, 5.0)
    path = write_dsm(tmp_path / "dsm.tif", dsm)
    ds = gdal.Open(str(path))
    band = ds.GetRasterBand(1)
    assert band.DataType == gdal.GDT_Float32 and band.GetNoDataValue() == DSM_NODATA
    np.testing.assert_array_equal(band.ReadAsArray(), dsm.with_nodata())
    assert ds.GetGeoTransform() == pytest.approx(dsm.geotransform, abs=0)
    assert pyproj.CRS(ds.GetProjection()).to_epsg() == 32632
    assert find_leftovers(tmp_path) == []


def test_bad_dsm_parameters_are_refused():
    pts = _point_set(10)
    for res in (0.0, -1.0, np.nan):
        with pytest.raises(InputError, match="resolution"):
            rasterise_dsm(pts, res)
    with pytest.raises(InputError, match="too large"):
        rasterise_dsm(pts, 1e-4)


# --- height map in image geometry ---------------------------------------------------------------------------
def _gdal_ground(path, cols, rows, height):
    """GDAL's own RPC transformer: pixel -> (lon, lat) at a height."""
    ds = gdal.Open(str(path))
    tr = gdal.Transformer(ds, None, ["METHOD=RPC", f"RPC_HEIGHT={height}"])
    out, ok = tr.TransformPoints(0, list(zip(cols.tolist(), rows.tolist())))
    assert all(ok)
    return np.array(out)[:, :2]


def _check_height_map_georeferencing(tmp_path, reference, rpc, window, shape, height):
    heights = np.full(shape, height, np.float32)
    heights[1, 2] = np.nan
    path = write_height_map(tmp_path / "heights.tif", heights, window, reference_rpc=rpc)
    ds = gdal.Open(str(path))
    assert (ds.RasterXSize, ds.RasterYSize) == (shape[1], shape[0])
    band = ds.GetRasterBand(1)
    assert band.DataType == gdal.GDT_Float32 and band.GetNoDataValue() == -9999.0
    stored = band.ReadAsArray()
    assert stored[1, 2] == -9999.0 and np.all(stored[np.isfinite(heights)] == height)
    jj, ii = np.meshgrid(np.arange(shape[1]) + 0.5, np.arange(shape[0]) + 0.5)
    jj, ii = jj.ravel(), ii.ravel()
    on_map = _gdal_ground(path, jj, ii, height)
    on_ref = _gdal_ground(reference, jj + window[0], ii + window[1], height)
    return np.max(np.abs(on_map - on_ref))


def test_height_map_rpc_is_shifted_to_the_window(tmp_path):
    rpc = _linear_rpc()
    reference = tmp_path / "reference.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(reference), 400, 300, 1, gdal.GDT_Byte)
    ds.SetMetadata(rpc.to_gdal_metadata(), "RPC")
    ds = None
    err = _check_height_map_georeferencing(tmp_path, reference, rpc, (137, 61), (9, 14), 650.0)
    # degrees: GDAL inverts both RPCs from the same normalised coordinates (the window shift is an integer, the
    # offsets stay exact), so only a few ulp of 11.57 deg (1.8e-15 deg each) can differ; 1e-12 deg (0.1 um) leaves
    # 500x.  Measured 1.8e-15 (both passes)
    assert err < 1e-12, err


def test_height_map_georeferenced_like_the_real_reference(tmp_path, shared_data):
    reference = shared_data / "s2p_pleiades_pair" / "img_01.tif"
    rpc = Rpc.from_gdal_metadata(gdal.Open(str(reference)).GetMetadata("RPC"), source=str(reference))
    err = _check_height_map_georeferencing(tmp_path, reference, rpc, (300, 200), (8, 11), rpc.height_off + 40)
    assert err < 1e-12, err  # degrees (1e-12 deg ~ 0.1 um), as above; measured 0 (both passes)


def test_height_map_without_rpc_has_no_georeferencing(tmp_path):
    path = write_height_map(tmp_path / "h.tif", _height_map((4, 5)), (3, 4))
    ds = gdal.Open(str(path))
    assert ds.GetMetadata("RPC") == {} and ds.GetGeoTransform(can_return_null=True) is None
    assert ds.GetMetadataItem("SARSTEREO_WINDOW") == "3 4"


# --- GeoPackage --------------------------------------------------------------------------------------------
def test_geopackage_reads_back_with_ogr(tmp_path, find_leftovers):
    pts = _point_set(300)
    pts.attributes["target_intensity"][5] = np.nan
    path = write_points_gpkg(tmp_path / "points.gpkg", pts, layer="matches")
    ds = ogr.Open(str(path))
    lyr = ds.GetLayerByName("matches")
    assert lyr.GetFeatureCount() == len(pts)
    assert lyr.GetGeomType() in (ogr.wkbPoint25D, ogr.wkbPointZM, ogr.wkbPoint | ogr.wkb25DBit)
    srs = lyr.GetSpatialRef()
    expected = osr.SpatialReference()
    expected.ImportFromEPSG(32632)
    assert srs.IsSame(expected)
    got = {k: [] for k in ("x", "y", "z", "col", "row", "cost", "target_intensity")}
    for feat in lyr:
        g = feat.GetGeometryRef()
        got["x"].append(g.GetX())
        got["y"].append(g.GetY())
        got["z"].append(g.GetZ())
        for k in ("col", "row", "cost", "target_intensity"):
            got[k].append(feat.GetField(k))
    np.testing.assert_array_equal(got["x"], pts.x)  # doubles stored as they are
    np.testing.assert_array_equal(got["y"], pts.y)
    np.testing.assert_array_equal(got["z"], pts.z)
    np.testing.assert_array_equal(got["col"], pts.col)
    np.testing.assert_array_equal(got["row"], pts.row)
    np.testing.assert_array_equal(got["cost"], pts.attributes["cost"].astype(int))
    ti = pts.attributes["target_intensity"]
    assert got["target_intensity"][5] is None  # NaN -> NULL
    keep = np.isfinite(ti)
    np.testing.assert_array_equal(np.array(got["target_intensity"], dtype=object)[keep].astype(np.float64),
                                  ti[keep].astype(np.float64))
    ds = None
    assert find_leftovers(tmp_path) == []


def test_geopackage_index_extent_and_types_are_what_ogr_expects(tmp_path):
    """The rows go in through SQLite (GeoPackage blobs built by numpy): OGR must find the R-tree index, the
    layer's extent, each geometry a Point Z, bool and integer fields, and a spatial filter must select exactly
    the points a numpy comparison selects."""
    pts = _point_set(2000, seed=4)
    pts.attributes["flag"] = np.arange(len(pts)) % 3 == 0
    pts.attributes["big"] = (np.arange(len(pts), dtype=np.int64) * 3_000_000_000)
    path = write_points_gpkg(tmp_path / "p.gpkg", pts)
    ds = ogr.Open(str(path))
    lyr = ds.GetLayer(0)
    sql = ds.ExecuteSQL(f"SELECT HasSpatialIndex('{lyr.GetName()}', 'geom')")
    assert sql.GetNextFeature().GetField(0) == 1
    ds.ReleaseResultSet(sql)
    import sqlite3

    con = sqlite3.connect(str(path))  # SQLite's own check of the bulk-loaded R-tree, and its boxes
    try:
        assert con.execute("SELECT rtreecheck('rtree_points_geom')").fetchone()[0] == "ok"
        boxes = np.array(con.execute("SELECT id, minx, maxx, miny, maxy FROM rtree_points_geom ORDER BY id").fetchall())
        triggers = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'trigger'")}
    finally:
        con.close()
    np.testing.assert_array_equal(boxes[:, 0], np.arange(1, len(pts) + 1))
    # float32 edges rounded outwards: each box holds its point, at most an ulp of float32 wider (0.5 m at 5.3e6 m)
    assert np.all(boxes[:, 1] <= pts.x) and np.all(boxes[:, 2] >= pts.x)
    assert np.all(boxes[:, 3] <= pts.y) and np.all(boxes[:, 4] >= pts.y)
    assert np.all(pts.x - boxes[:, 1] <= np.spacing(np.float32(pts.x))) and np.all(
        boxes[:, 4] - pts.y <= np.spacing(np.float32(pts.y)))
    assert {"rtree_points_geom_insert", "rtree_points_geom_delete", "trigger_insert_feature_count_points"} <= triggers
    # the extent as written to gpkg_contents: measured 2e-10 m off (OGR reads it back through text); 1e-6 m
    np.testing.assert_allclose(lyr.GetExtent(), (pts.x.min(), pts.x.max(), pts.y.min(), pts.y.max()), rtol=0,
                               atol=1e-6)
    box = (690_100.0, 5_334_050.0, 690_180.0, 5_334_120.0)
    lyr.SetSpatialFilterRect(*box)
    inside = (pts.x >= box[0]) & (pts.x <= box[2]) & (pts.y >= box[1]) & (pts.y <= box[3])
    fids = sorted(f.GetFID() for f in lyr)
    assert fids == (np.flatnonzero(inside) + 1).tolist() and len(fids) > 10
    lyr.SetSpatialFilter(None)
    flags, bigs = [], []
    for feat in lyr:
        g = feat.GetGeometryRef()
        assert g.GetGeometryType() in (ogr.wkbPoint25D, ogr.wkbPointZM, ogr.wkbPoint | ogr.wkb25DBit)
        flags.append(feat.GetField("flag"))
        bigs.append(feat.GetField("big"))
    defn = lyr.GetLayerDefn()
    assert defn.GetFieldDefn(defn.GetFieldIndex("flag")).GetSubType() == ogr.OFSTBoolean
    np.testing.assert_array_equal(np.array(flags, np.int64), pts.attributes["flag"].astype(np.int64))
    np.testing.assert_array_equal(np.array(bigs, np.int64), pts.attributes["big"])
    lyr = ds = None
    ds = ogr.Open(str(path), 1)  # OGR's triggers are back: an edit (as in QGIS) reaches the index and count
    lyr = ds.GetLayer(0)
    feat = ogr.Feature(lyr.GetLayerDefn())
    feat.SetGeometry(ogr.CreateGeometryFromWkt("POINT Z (690400 5334100 10)"))
    assert lyr.CreateFeature(feat) == 0
    feat = lyr = ds = None
    ds = ogr.Open(str(path))
    lyr = ds.GetLayer(0)
    assert lyr.GetFeatureCount() == len(pts) + 1
    lyr.SetSpatialFilterRect(690399.0, 5334099.0, 690401.0, 5334101.0)
    assert [f.GetFID() for f in lyr] == [len(pts) + 1]
    lyr = ds = None


def test_geopackage_field_selection_and_errors(tmp_path):
    pts = _point_set(10)
    path = write_points_gpkg(tmp_path / "p.gpkg", pts, fields=["cost"])
    ds = ogr.Open(str(path))  # kept: a layer must not outlive its data source
    defn = ds.GetLayer(0).GetLayerDefn()
    assert [defn.GetFieldDefn(i).GetName() for i in range(defn.GetFieldCount())] == ["col", "row", "cost"]
    ds = None
    with pytest.raises(InputError, match="no attribute"):
        write_points_gpkg(tmp_path / "q.gpkg", pts, fields=["nope"])
    assert not (tmp_path / "q.gpkg").exists()


# --- summary ----------------------------------------------------------------------------------------------
def test_summary_numbers():
    pts = _point_set(1000)
    s = point_cloud_summary(pts)
    assert s["count"] == 1000 and s["epsg"] == 32632 and s["attributes"] == ["cost", "target_intensity"]
    assert s["bounds"] == (pts.x.min(), pts.y.min(), pts.x.max(), pts.y.max())
    # percentile's interpolation against median's (a + b) / 2: an ulp or two of 500 m (1e-13 m); measured 0;
    # 1e-9 m is physically negligible
    assert s["z_quantiles"]["p50"] == pytest.approx(float(np.median(pts.z)), abs=1e-9)
    assert s["z_min"] == pts.z.min() and s["z_max"] == pts.z.max()
    assert s["z_quantiles"]["p1"] <= s["z_quantiles"]["p5"] <= s["z_quantiles"]["p99"]
    empty = point_cloud_summary(pts.select(np.zeros(1000, bool)))
    assert empty["count"] == 0 and empty["bounds"] is None


def test_hillshade_against_lambert(tmp_path):
    import math

    from sar_optical_stereo.core.pointcloud.quicklook import hillshade

    flat = np.zeros((20, 20))
    # a few libm calls (each within an ulp, 1.1e-16 here) of exact gradients: measured 1.1e-16 (host), 0 (generic)
    np.testing.assert_allclose(hillshade(flat, 1.0), math.sin(math.radians(45.0)), rtol=0, atol=1e-12)
    # a plane rising to the east (slope 45 deg) faces west: lit from the west (azimuth 270 deg) it is lit
    # head-on at altitude 45 deg -> cos(0) = 1; from the east it is dark (0); measured exact (both passes)
    ramp = np.tile(np.arange(20.0), (20, 1))
    np.testing.assert_allclose(hillshade(ramp, 1.0, azimuth_deg=270.0)[5:15, 5:15], 1.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(hillshade(ramp, 1.0, azimuth_deg=90.0)[5:15, 5:15], 0.0, rtol=0, atol=1e-9)
    holes = flat.copy()
    holes[3, 4] = np.nan
    assert np.isnan(hillshade(holes, 1.0)[3, 4])


def test_point_cloud_figure_writes_a_png(tmp_path):
    from osgeo import gdal

    from sar_optical_stereo.core.pointcloud.export import Dsm, write_dsm
    from sar_optical_stereo.core.pointcloud.quicklook import point_cloud_figure

    z = np.add.outer(np.arange(30.0), np.arange(40.0)).astype(np.float32)
    z[5:8, 5:8] = np.nan
    dsm = Dsm(z, np.ones(z.shape, np.int32), (500000.0, 1.0, 0.0, 5000030.0, 0.0, -1.0), utm_crs(9.0, 45.0))
    write_dsm(tmp_path / "dsm.tif", dsm)
    out = point_cloud_figure(tmp_path / "dsm.tif", tmp_path / "q.png", truth_dsm=tmp_path / "dsm.tif",
                             title="test")
    ds = gdal.Open(str(out))
    assert ds.RasterXSize > 500 and ds.RasterYSize > 300
    assert not list(tmp_path.glob("*partial*"))
