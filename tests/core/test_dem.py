"""The DEM reader (core/io/dem.py) and Rpc.localise_on_dem on synthetic DEMs with a real RPC.

Independent truths: analytic planes (bilinear interpolation reproduces them
exactly), pyproj's own transformations, the published EGM96 undulation at
(0, 0), and the RPC's forward model (reprojection).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from osgeo import gdal, osr
from pyproj import Transformer
from pyproj.transformer import TransformerGroup

from sar_optical_stereo.core.errors import DependencyError, InputError, ValidityError
from sar_optical_stereo.core.io.dem import Dem
from sar_optical_stereo.core.rpc.io import read_rpc

GT = (10.0, 0.01, 0.0, 46.0, 0.0, -0.01)  # 0.01 deg cells, top-left corner at (10 E, 46 N)

# Round-off of a bilinear height (m), for the bounds below: a longitude or latitude computed in degrees (a cell
# centre here or in the DEM, a query point) is off by up to half an ulp per rounding -- 8.9e-16 deg at 10 deg,
# 3.6e-15 deg at 46 deg, i.e. 8.9e-14 and 3.6e-13 of a 0.01 deg cell -- which the surface's slope turns into
# metres; the interpolation itself adds ~10 roundings of the heights (half an ulp each: 1.1e-13 m at 1.5e3 m).
# None of this depends on the processor (elementwise IEEE operations), but the bounds are the worst cases.


def plane(lon, lat):
    return 1234.5 + 300.0 * (lon - 10.0) - 700.0 * (lat - 46.0)


def centres(gt, rows, cols):
    jj, ii = np.meshgrid(np.arange(cols) + 0.5, np.arange(rows) + 0.5)
    return gt[0] + jj * gt[1] + ii * gt[2], gt[3] + jj * gt[4] + ii * gt[5]


def plane_dem(gt=GT, rows=40, cols=50, **kw) -> Dem:
    x, y = centres(gt, rows, cols)
    return Dem.from_array(plane(x, y), gt, **kw)


def test_bilinear_reproduces_a_plane_exactly():
    dem = plane_dem()
    rng = np.random.default_rng(1)
    lon = rng.uniform(10.005, 10.495, 5000)  # inside the lattice of cell centres
    lat = rng.uniform(45.605, 45.995, 5000)
    # m; measured 3.0e-12: the DEM's centre latitudes, one rounding at 46 deg (3.6e-15 deg) on the 700 m/deg
    # slope, 2.5e-12 m, longitudes 2.7e-13 m, and ~13 roundings of 1.5e3 m heights (1.5e-12): <= 4.3e-12 m
    assert np.max(np.abs(dem.height(lon, lat) - plane(lon, lat))) <= 2e-11


def test_rotated_geotransform_plane():
    gt = (10.0, 0.01, 0.002, 46.0, 0.001, -0.01)  # sheared/rotated grid
    dem = plane_dem(gt)
    x, y = centres(gt, 40, 50)
    rng = np.random.default_rng(2)
    i, j = rng.uniform(0, 39, 2000), rng.uniform(0, 49, 2000)  # fractional centre-lattice indices
    lon = gt[0] + (j + 0.5) * gt[1] + (i + 0.5) * gt[2]
    lat = gt[3] + (j + 0.5) * gt[4] + (i + 0.5) * gt[5]
    # m; measured 4.6e-12: as above with two roundings of each centre coordinate (gt[2], gt[4] != 0): <= 7e-12 m
    assert np.max(np.abs(dem.height(lon, lat) - plane(lon, lat))) <= 2e-11


def test_cell_centre_convention_and_outside():
    z = np.arange(12.0).reshape(3, 4)
    dem = Dem.from_array(z, GT)
    # cell (i, j) is centred at (gt0 + (j + 0.5) gt1, gt3 + (i + 0.5) gt5), GDAL's convention
    # (m; measured 2.6e-13, 8.2e-13, 5.7e-13: the query latitude rounds by up to 3.6e-15 deg, 3.6e-13 of a row,
    # 1.4e-12 m on this grid's 4 m per row, its longitude by 8.9e-14 m: <= 1.5e-12 m)
    assert dem.height(10.0 + 2.5 * 0.01, 46.0 - 1.5 * 0.01) == pytest.approx(z[1, 2], abs=3e-12)
    assert dem.height(10.0 + 1.0 * 0.01, 46.0 - 1.0 * 0.01) == pytest.approx(np.mean(z[0:2, 0:2]), abs=5e-12)
    assert dem.height(np.array([10.0 + 0.5 * 0.01, 10.0 + 3.5 * 0.01]), 46.0 - 2.5 * 0.01) == pytest.approx(
        [8.0, 11.0], abs=3e-12)  # the outermost centres are inside
    # outside the lattice of centres (the outer half cell included), far away, and NaN input: NaN
    out = dem.height([10.004, 10.036, 9.0, np.nan, 10.02], [45.98, 45.98, 45.98, 45.98, 45.9749])
    assert np.isnan(out).all()
    assert dem.height(10.02, 45.98).shape == ()
    assert dem.height(np.full((2, 3), 10.02), 45.98).shape == (2, 3)


def test_nodata_cells_give_nan_only_where_they_contribute():
    z = np.arange(30.0).reshape(5, 6)
    z[2, 3] = -9999.0
    dem = Dem.from_array(z, GT, nodata=-9999.0)
    lon_c, lat_c = 10.0 + 3.5 * 0.01, 46.0 - 2.5 * 0.01  # centre of the nodata cell
    for dlon, dlat in ((0.004, 0.004), (-0.004, 0.004), (0.004, -0.004), (-0.004, -0.004), (0, 0)):
        assert np.isnan(dem.height(lon_c + dlon, lat_c + dlat))
    # (m; measured 8.5e-13, 8.5e-13, 1.4e-12; 6 m per row: a latitude rounding of 3.6e-15 deg is 2.1e-12 m, so
    # <= 2.3e-12, 4.5e-12 (two roundings) and 2.2e-12 m)
    assert dem.height(lon_c + 0.01, lat_c) == pytest.approx(z[2, 4], abs=5e-12)  # the valid neighbour's centre
    assert dem.height(lon_c + 0.005, lat_c - 0.01) == pytest.approx(0.5 * (z[3, 3] + z[3, 4]), abs=1e-11)  # edge
    assert dem.height(10.0 + 0.8 * 0.01, 46.0 - 0.7 * 0.01) == pytest.approx(
        0.7 * 0.8 * z[0, 0] + 0.3 * 0.8 * z[0, 1] + 0.7 * 0.2 * z[1, 0] + 0.3 * 0.2 * z[1, 1], abs=1e-11)
    assert dem.height_range == (0.0, 29.0)


def test_projected_utm_dem(tmp_path):
    # UTM 40S (La Reunion), 30 m cells; the plane is analytic in easting/northing
    gt = (330000.0, 30.0, 0.0, 7660000.0, 0.0, -30.0)
    e, n = centres(gt, 60, 80)

    def utm_plane(e, n):
        return 2000.0 + 0.05 * (e - 330000.0) - 0.02 * (n - 7660000.0)

    dem = Dem.from_array(utm_plane(e, n), gt, crs="EPSG:32740")
    to_utm = Transformer.from_crs("EPSG:4326", "EPSG:32740", always_xy=True)
    to_ll = Transformer.from_crs("EPSG:32740", "EPSG:4326", always_xy=True)
    rng = np.random.default_rng(4)
    lon, lat = to_ll.transform(rng.uniform(330020, 332370, 3000), rng.uniform(7658230, 7659980, 3000))
    e_q, n_q = to_utm.transform(lon, lat)
    # m; measured 9.1e-13: the DEM and the test convert lon/lat with the same PROJ operation, and the centres'
    # coordinates are exact (multiples of 15 m); ~13 roundings of ~2.1e3 m heights (2.3e-13 m each): <= 3e-12 m
    assert np.max(np.abs(dem.height(lon, lat) - utm_plane(np.asarray(e_q), np.asarray(n_q)))) <= 5e-12
    # the same grid read back from a GeoTIFF with nodata
    path = tmp_path / "utm.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), 80, 60, 1, gdal.GDT_Float64)
    ds.SetGeoTransform(gt)
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32740)
    ds.SetProjection(srs.ExportToWkt())
    z = utm_plane(e, n)
    z[10, 10] = -32768.0
    ds.GetRasterBand(1).WriteArray(z)
    ds.GetRasterBand(1).SetNoDataValue(-32768.0)
    ds = None
    dem2 = Dem.open(path, vertical_datum="ellipsoid")
    assert dem2.crs.to_epsg() == 32740 and dem2.vertical_datum == "ellipsoid" and dem2.source == str(path)
    ok = np.isfinite(dem2.height(lon, lat))
    assert 0.99 < ok.mean() < 1.0  # only around the nodata cell
    assert np.max(np.abs(dem2.height(lon, lat)[ok] - utm_plane(np.asarray(e_q), np.asarray(n_q))[ok])) <= 5e-12
    # derived properties: 30 m is about 2.71e-4 deg of latitude at 21 S (1 deg of latitude = 110.7 km there)
    # measured 6.3e-5: 110.72 km is rounded (the meridian degree is 110.7186 km at 21.2 S: 1.3e-5) and 30 m of
    # UTM grid are 30.0015 m on the ground here (scale factor 0.99995 at 169 km from the central meridian: 5e-5)
    assert dem.cell_size_deg == pytest.approx(30.0 / 110_720.0, rel=2e-4)
    lo_lon, lo_lat, hi_lon, hi_lat = dem.bounds_lonlat
    assert lo_lon < lon.min() and hi_lon > lon.max() and lo_lat < lat.min() and hi_lat > lat.max()
    assert dem.height_range == (float(utm_plane(e, n).min()), float(utm_plane(e, n).max()))
    assert dem2.height_range == (float(np.min(z[z > -32768.0])), float(np.max(z)))  # nodata excluded


def test_open_applies_scale_offset_and_mask(tmp_path):
    path = tmp_path / "scaled.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), 4, 3, 1, gdal.GDT_Int16)
    ds.SetGeoTransform(GT)
    ds.SetProjection(osr.SRS_WKT_WGS84_LAT_LONG)
    ds.GetRasterBand(1).WriteArray(np.arange(12).reshape(3, 4))
    ds.GetRasterBand(1).SetScale(0.5)
    ds.GetRasterBand(1).SetOffset(100.0)
    ds = None
    dem = Dem.open(path, vertical_datum="ellipsoid")
    # m; measured 1.3e-13: the query's rounding (see above) on 2 m per row and 0.5 m per column: <= 7.7e-13 m
    assert dem.height(10.0 + 2.5 * 0.01, 46.0 - 1.5 * 0.01) == pytest.approx(100.0 + 0.5 * 6, abs=2e-12)
    assert dem.height_range == (100.0, 105.5)
    # measured 2.0e-13: two centre latitudes, each rounded at 46 deg (3.6e-15 deg), are 7.1e-13 of the 0.01 deg step
    assert dem.cell_size_deg == pytest.approx(0.01, rel=1e-12)
    assert dem.bounds_lonlat == pytest.approx((10.005, 45.975, 10.035, 45.995), abs=1e-13)  # deg; measured 0


def test_egm96_heights_are_converted_to_ellipsoidal():
    gt = (-0.5, 0.25, 0.0, 0.5, 0.0, -0.25)
    dem = Dem.from_array(np.full((4, 4), 100.0), gt, vertical_datum="egm96")
    assert dem.vertical_datum == "egm96" and "EGM96" in dem.description
    lon = np.array([0.0, -0.3, 0.2, 0.31])
    lat = np.array([0.0, 0.1, -0.3, 0.05])
    geoid_to_ellipsoid = Transformer.from_crs("EPSG:4326+5773", "EPSG:4979", always_xy=True)
    _, _, expected = geoid_to_ellipsoid.transform(lon, lat, np.full(4, 100.0))
    # m, against pyproj directly; measured 1.4e-14: the same undulation N, added to H = 100 m here and inside PROJ
    # there, each rounding to half an ulp of 117 m (7.1e-15): <= 1.4e-14 m
    assert np.max(np.abs(dem.height(lon, lat) - expected)) <= 1e-13
    # and against the published EGM96 undulation at (0, 0): N = +17.16 m, so h = H + N
    assert float(dem.height(0.0, 0.0)) == pytest.approx(100.0 + 17.16, abs=0.01)  # m; measured 1.6e-3 (N printed to cm)
    lo, hi = dem.height_range
    x, y = centres(gt, 4, 4)
    _, _, h_cells = geoid_to_ellipsoid.transform(x.ravel(), y.ravel(), np.full(16, 100.0))
    # m: the same PROJ transformation of the same cell centres (centres differing by an ulp, 1e-15 deg, move the
    # geoid by < 1e-13 m); heights ~117 m have an ulp of 1.4e-14 m: bound 1e-12 m (measured 0)
    assert (lo, hi) == pytest.approx((h_cells.min(), h_cells.max()), abs=1e-12)


def test_egm2008_needs_its_grid():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pyproj warns about a missing grid while we look it up
        group = TransformerGroup("EPSG:4326+3855", "EPSG:4979", always_xy=True)
    if group.best_available:  # the grid is installed here: then the conversion must match pyproj
        dem = Dem.from_array(np.full((2, 2), 10.0), GT, vertical_datum="egm2008")
        _, _, expected = group.transformers[0].transform(10.01, 45.99, 10.0)
        assert float(dem.height(10.01, 45.99)) == pytest.approx(expected, abs=1e-6)  # m (grid not installed here)
        assert abs(expected - 10.0) > 1.0  # a real geoid correction, not PROJ's zero "ballpark"
        return
    with pytest.raises(DependencyError) as err:
        Dem.from_array(np.full((2, 2), 10.0), GT, vertical_datum="egm2008")
    assert "us_nga_egm08_25.tif" in str(err.value) and "cdn.proj.org" in err.value.hint


def test_compound_crs_must_match_the_datum():
    z = np.full((3, 3), 50.0)
    with pytest.raises(InputError, match="declares EGM96 geoid heights in its CRS, but WGS84 ellipsoidal heights"):
        Dem.from_array(z, GT, crs="EPSG:4326+5773")
    dem = Dem.from_array(z, GT, crs="EPSG:4326+5773", vertical_datum="EGM96")
    assert dem.crs.to_epsg() == 4326 and dem.vertical_datum == "egm96"


def test_declared_and_undeclared_datums_when_opened(tmp_path):
    """A DEM that declares its datum is read in it; one that declares none is taken as EGM96 (SRTM's), and the
    note says so.  Truth: PROJ's own EGM96 undulation at the cell."""
    import pyproj

    gt = (44.0, 0.01, 0.0, -11.5, 0.0, -0.01)
    z = np.full((4, 4), 100.0, np.float32)
    paths = {}
    for name, crs in (("declared.tif", "EPSG:4326+5773"), ("plain.tif", "EPSG:4326"), ("ellips.tif", "EPSG:4979")):
        ds = gdal.GetDriverByName("GTiff").Create(str(tmp_path / name), 4, 4, 1, gdal.GDT_Float32)
        ds.SetGeoTransform(gt)
        srs = osr.SpatialReference()
        srs.SetFromUserInput(crs)
        ds.SetSpatialRef(srs)
        ds.GetRasterBand(1).WriteArray(z)
        ds = None
        paths[name] = tmp_path / name
    lon, lat = 44.015, -11.515
    _, _, n = pyproj.Transformer.from_crs("EPSG:4326+5773", "EPSG:4979", always_xy=True).transform(lon, lat, 0.0)
    declared = Dem.open(paths["declared.tif"])
    assert declared.vertical_datum == "egm96" and "declares EGM96" in declared.datum_note
    assert abs(float(declared.height(lon, lat)) - (100.0 + n)) <= 1e-9  # m: H + N; measured 0 (same PROJ call)
    plain = Dem.open(paths["plain.tif"])
    assert plain.vertical_datum == "egm96" and "declares no vertical datum; EGM96" in plain.datum_note
    assert abs(float(plain.height(lon, lat)) - (100.0 + n)) <= 1e-9  # m; measured 0
    ellips = Dem.open(paths["ellips.tif"])
    # m: bilinear weights of a constant 100 m grid sum to 1 within 4 eps, so 100 m within 1e-13 m (measured 0)
    assert ellips.vertical_datum == "ellipsoid" and abs(float(ellips.height(lon, lat)) - 100.0) <= 1e-12
    assert Dem.open(paths["plain.tif"], vertical_datum="ellipsoid").vertical_datum == "ellipsoid"
    with pytest.raises(InputError, match="Leave the DEM's vertical datum to auto"):
        Dem.open(paths["declared.tif"], vertical_datum="egm2008")


def test_bad_inputs_are_named(tmp_path):
    with pytest.raises(InputError, match="Unknown vertical datum 'navd88'"):
        Dem.from_array(np.zeros((3, 3)), GT, vertical_datum="navd88")
    with pytest.raises(InputError, match="at least 2 x 2 cells"):
        Dem.from_array(np.zeros((1, 5)), GT)
    with pytest.raises(InputError, match="unusable geotransform"):
        Dem.from_array(np.zeros((3, 3)), (0, 0, 0, 0, 0, 0))
    with pytest.raises(InputError, match="no valid height"):
        Dem.from_array(np.full((3, 3), np.nan), GT)
    with pytest.raises(InputError, match="does not exist"):
        Dem.open(tmp_path / "missing.tif")
    (tmp_path / "junk.tif").write_bytes(b"junk")
    with pytest.raises(InputError, match="GDAL cannot open the DEM"):
        Dem.open(tmp_path / "junk.tif")
    path = tmp_path / "nocrs.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), 3, 3, 1, gdal.GDT_Float32)
    ds.SetGeoTransform(GT)
    ds = None
    with pytest.raises(InputError, match="no coordinate reference system"):
        Dem.open(path)
    with pytest.raises(InputError, match="band 2 does not exist"):
        Dem.open(path, band=2)


# -- Rpc.localise_on_dem ------------------------------------------------------------------
@pytest.fixture(scope="module")
def pleiades(shared_data):
    return read_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")


def _footprint_dem(rpc, surface, cell=1e-4, n=90):
    lon0, lat0 = (float(v) for v in rpc.localise(512.0, 512.0, 2300.0))
    gt = (lon0 - n / 2 * cell, cell, 0.0, lat0 + n / 2 * cell, 0.0, -cell)
    x, y = centres(gt, n, n)
    return Dem.from_array(surface(x, y, lon0, lat0), gt), lon0, lat0


def _pixels(n=1500, seed=7):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, 1024, n), rng.uniform(0, 1024, n)


@pytest.mark.shared_data
@pytest.mark.parametrize("tol_m", [1e-3, 1e-6])
def test_localise_on_dem_tilted_plane(pleiades, tol_m):
    def tilted(x, y, lon0, lat0):
        return 2300.0 + 3000.0 * (x - lon0) - 5000.0 * (y - lat0)  # slopes of about 0.03 and 0.05

    dem, lon0, lat0 = _footprint_dem(pleiades, tilted)
    col, row = _pixels()
    lon, lat, h = pleiades.localise_on_dem(col, row, dem, tol_m=tol_m)
    # m, on the analytic surface: the convergence tolerance asked for, on the DEM (measured 9.986e-7, 9.996e-4:
    # it stops there), plus the DEM's departure from the analytic plane, round-off: its centres' coordinates
    # round by half an ulp at 55.7 E and 21.2 S (3.6e-15, 1.8e-15 deg) on slopes of 3000 and 5000 m/deg, 2e-11 m
    # (measured 6.8e-12 m)
    assert np.max(np.abs(h - tilted(lon, lat, lon0, lat0))) <= tol_m + 1e-10
    c, r = pleiades.project(lon, lat, h)
    # px; measured 8.2e-10: localise's tol_px (1e-9) plus lon, lat rounded to doubles (an ulp each, 2.2e-9 px
    # on this RPC, see test_rpc_model.py): <= 3.3e-9 px
    assert np.max(np.hypot(c - col, r - row)) <= 5e-9


@pytest.mark.shared_data
def test_localise_on_dem_step(pleiades):
    def step(x, y, lon0, lat0):  # a 150 m cliff across the scene (smeared over one cell by bilinear)
        return 2300.0 + 1000.0 * (x - lon0) + np.where(x > lon0 + 3e-5, 150.0, 0.0)

    dem, lon0, lat0 = _footprint_dem(pleiades, step)
    col, row = _pixels(3000)
    lon, lat, h = pleiades.localise_on_dem(col, row, dem)
    assert np.max(np.abs(h - dem.height(lon, lat))) <= 1e-3  # m, on the DEM surface: the default tol_m (1.0e-3)
    c, r = pleiades.project(lon, lat, h)
    assert np.max(np.hypot(c - col, r - row)) <= 5e-9  # px; measured 8.3e-10 (derivation above)
    low = lon < lon0 - 2e-4
    high = lon > lon0 + 2e-4
    assert low.sum() > 100 and high.sum() > 100
    # m, the plateaus: tol_m on the DEM, plus the DEM's round-off against the analytic plateau (<= 1e-11 m on
    # 1000 m/deg, as above); measured 9.997e-4, 9.96e-4
    assert np.max(np.abs(h[low] - step(lon[low], lat[low], lon0, lat0))) <= 1e-3 + 1e-10
    assert np.max(np.abs(h[high] - step(lon[high], lat[high], lon0, lat0))) <= 1e-3 + 1e-10


@pytest.mark.shared_data
def test_localise_on_dem_outside_coverage(pleiades):
    dem, _, _ = _footprint_dem(pleiades, lambda x, y, lon0, lat0: np.full_like(x, 2300.0), n=30)
    col = np.array([512.0, 5.0])  # the centre is covered, the left edge is not
    row = np.array([512.0, 5.0])
    lon, lat, h = pleiades.localise_on_dem(col, row, dem, on_failure="nan")
    # m: tol_m on the DEM, whose constant 2300 m it reproduces to an ulp or two (4.5e-13 m each); measured 9.8e-4
    assert abs(h[0] - 2300.0) <= 1e-3 + 1e-10 and np.isnan(h[1]) and np.isnan(lon[1])
    with pytest.raises(ValidityError, match=r"1 pixel\(s\) \(first: col 5.00, row 5.00\) does not meet the DEM"):
        pleiades.localise_on_dem(col, row, dem)
    empty = pleiades.localise_on_dem(np.array([]), np.array([]), dem)
    assert all(a.shape == (0,) for a in empty)
