"""Display <-> pixel conversions reproduce exactly what QGIS displays (four cases, index rasters).

Each raster holds its own pixel index (value = row * width + col), so sampling the QGIS layer at a
display point tells which raw pixel QGIS shows there.
"""

import numpy as np
import pytest
from osgeo import gdal, osr
from qgis.core import QgsPointXY, QgsRasterLayer

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.io.display import DisplayMapping, write_pixel_space_vrt
from sar_optical_stereo.core.rpc.io import read_raster_rpc


def _index_raster(path, width, height, rpc=None, geotransform=None, epsg=None, gcps=None):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), width, height, 1, gdal.GDT_Float32)
    ds.GetRasterBand(1).WriteArray(np.arange(width * height, dtype=np.float32).reshape(height, width))
    if rpc is not None:
        ds.SetMetadata(rpc.to_gdal_metadata(), "RPC")
    if gcps is not None:
        srs = osr.SpatialReference()
        srs.ImportFromEPSG(4326)
        ds.SetGCPs(gcps, srs.ExportToWkt())
    if geotransform is not None:
        ds.SetGeoTransform(geotransform)
        srs = osr.SpatialReference()
        srs.ImportFromEPSG(epsg)
        ds.SetSpatialRef(srs)
    ds = None
    return path


def _shown(layer, x, y, width):
    value, ok = layer.dataProvider().sample(QgsPointXY(float(x), float(y)), 1)
    assert ok
    return int(value) % width, int(value) // width


def _pixel_centres(width, height, n=25, seed=0):
    rng = np.random.default_rng(seed)
    return rng.integers(2, width - 2, n), rng.integers(2, height - 2, n)


def _check_warped_view(layer, mapping, width, height, min_matched=50):
    """QGIS paints, in each cell of its warped view, the raw pixel the mapping gives for the cell's centre."""
    ext, nx, ny = layer.extent(), layer.width(), layer.height()
    dx, dy = ext.width() / nx, ext.height() / ny
    cols, rows = _pixel_centres(width, height, n=120)
    x, y = mapping.to_display(cols + 0.5, rows + 0.5)
    matched = 0
    for a, b in zip(x, y):
        # the centre of the warped cell holding (a, b), and the raw pixel the exact mapping gives for it
        xc = ext.xMinimum() + (np.floor((a - ext.xMinimum()) / dx) + 0.5) * dx
        yc = ext.yMaximum() - (np.floor((ext.yMaximum() - b) / dy) + 0.5) * dy
        c, r = mapping.to_pixel(xc, yc)
        shown = _shown(layer, a, b, width)
        near_edge = min(abs(c - np.round(c)), abs(r - np.round(r))) < 0.13  # GDAL's 1/8 px approximation
        if not near_edge:
            assert shown == (int(np.floor(c)), int(np.floor(r)))
            matched += 1
    assert matched >= min_matched  # the others lie within GDAL's approximation of a pixel edge
    return x, y, cols, rows


def test_rpc_raster_is_shown_through_the_rpc_at_its_height_offset(shared_data, tmp_path, qgis_processing):
    rpc = read_raster_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    path = _index_raster(tmp_path / "rpc_index.tif", 300, 200, rpc=rpc)
    mapping = DisplayMapping.for_raster(path)
    layer = QgsRasterLayer(str(path), "idx")
    assert mapping.kind == "rpc" and layer.crs().authid() == mapping.crs == "EPSG:4326"
    assert mapping.display_height == rpc.height_off  # QGIS uses HEIGHT_OFF as RPC_HEIGHT (GDAL alone: 0 m)
    x, y, cols, rows = _check_warped_view(layer, mapping, 300, 200)
    np.testing.assert_allclose(mapping.to_pixel(x, y), [cols + 0.5, rows + 0.5], atol=1e-6)  # px, round trip


def _gcp_grid(rpc, width, height, n=8, h=None):
    """GCPs of a raster as a Sentinel-1 measurement raster has them: a regular grid of image points (pixel-centre
    indices, as the annotation's grid) with their ground coordinates and height."""
    h = rpc.height_off if h is None else h
    gcps = []
    for j in np.linspace(0, height - 1, n):
        for i in np.linspace(0, width - 1, n):
            lon, lat = rpc.localise(i + 0.5, j + 0.5, h)
            gcps.append(gdal.GCP(float(lon), float(lat), float(h), float(i), float(j)))
    return gcps


def test_raster_with_gcps_and_rpc_is_shown_through_its_gcps(shared_data, tmp_path, qgis_processing):
    """GDAL's default transformer (and so QGIS) takes GCPs before an RPC: such a raster shows through the GCPs'
    polynomial, and the mapping is that polynomial (GDAL's own transformer)."""
    rpc = read_raster_rpc(shared_data / "s2p_pleiades_pair" / "img_01.tif")
    shifted = rpc.copy(samp_off=rpc.samp_off + 40.0)  # an RPC that disagrees with the GCPs by 40 px
    path = _index_raster(tmp_path / "gcp_index.tif", 300, 200, rpc=shifted, gcps=_gcp_grid(rpc, 300, 200))
    mapping = DisplayMapping.for_raster(path)
    layer = QgsRasterLayer(str(path), "idx")
    assert mapping.kind == "gcp" and layer.crs().authid() == "EPSG:4326"
    x, y, cols, rows = _check_warped_view(layer, mapping, 300, 200)
    # the GCP polynomial follows the grid's RPC, not the shifted one -- half a pixel off: GDAL reads GCP pixel/line
    # as corner-based coordinates, while this grid (like a Sentinel-1 annotation's) gives pixel-centre indices.
    # That is how QGIS shows real S1 measurement rasters; the plugin's geometry comes from the RPC instead.
    c, r = rpc.project(x, y, np.full(x.shape, rpc.height_off))
    # px: GDAL's polynomial fit residual (a method error, GDAL's own arithmetic), measured 1.8e-7 (columns) and
    # 4.6e-7 (rows) in both passes; allowed 1e-6 (2.2x, and physically negligible)
    np.testing.assert_allclose(c - (cols + 0.5), 0.5, atol=1e-6)
    np.testing.assert_allclose(r - (rows + 0.5), 0.5, atol=1e-6)


def test_plain_raster_and_pixel_space_copy_are_shown_in_pixel_space(tmp_path, qgis_processing):
    path = _index_raster(tmp_path / "plain_index.tif", 120, 90)
    for raster in (path, write_pixel_space_vrt(path, tmp_path / "copy.vrt")):
        mapping = DisplayMapping.for_raster(raster)
        layer = QgsRasterLayer(str(raster), "idx")
        ext = layer.extent()
        assert (ext.xMinimum(), ext.xMaximum(), ext.yMinimum(), ext.yMaximum()) == (0.0, 120.0, -90.0, 0.0)
        cols, rows = _pixel_centres(120, 90)
        x, y = mapping.to_display(cols + 0.5, rows + 0.5)
        assert [_shown(layer, a, b, 120) for a, b in zip(x, y)] == list(zip(cols.tolist(), rows.tolist()))
        # an index raster's mapping is an exact affine (scale 1, offset 0): at most one rounding each way of values
        # < 120 (1.4e-14); 1e-12 px leaves 70x
        np.testing.assert_allclose(mapping.to_pixel(x, y), [cols + 0.5, rows + 0.5], atol=1e-12)


def test_a_sicd_order_raster_gets_a_transposed_pixel_space_copy(tmp_path, qgis_processing):
    """A raster in SICD order (rows along range) is shown by its display copy with the axes swapped: x = row,
    y = -column, so range runs across and azimuth down as in every other SAR image; what QGIS samples at a display
    point is the pixel the mapping says."""
    from sar_optical_stereo.core.io.display import PIXEL_ORDER_KEY, SICD_ORDER

    path = _index_raster(tmp_path / "sicd_index.tif", 120, 90)
    ds = gdal.Open(str(path), gdal.GA_Update)
    ds.SetMetadataItem(PIXEL_ORDER_KEY, SICD_ORDER)
    ds = None
    copy = write_pixel_space_vrt(path, tmp_path / "copy.vrt")
    assert gdal.Open(str(copy)).GetGeoTransform() == (0.0, 0.0, 1.0, 0.0, -1.0, 0.0)
    mapping = DisplayMapping.for_raster(copy)
    layer = QgsRasterLayer(str(copy), "idx")
    ext = layer.extent()
    assert (ext.xMinimum(), ext.xMaximum(), ext.yMinimum(), ext.yMaximum()) == (0.0, 90.0, -120.0, 0.0)
    cols, rows = _pixel_centres(120, 90)
    x, y = mapping.to_display(cols + 0.5, rows + 0.5)
    np.testing.assert_array_equal(x, rows + 0.5)
    np.testing.assert_array_equal(y, -(cols + 0.5))
    assert [_shown(layer, a, b, 120) for a, b in zip(x, y)] == list(zip(cols.tolist(), rows.tolist()))
    np.testing.assert_allclose(mapping.to_pixel(x, y), [cols + 0.5, rows + 0.5], atol=1e-12)  # as above
    # asked explicitly, the plain order stays
    plain = write_pixel_space_vrt(path, tmp_path / "plain.vrt", transpose=False)
    assert gdal.Open(str(plain)).GetGeoTransform() == (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)


def test_georeferenced_raster_is_shown_through_its_geotransform(tmp_path, qgis_processing):
    gt = (690000.0, 0.5, 0.0, 5336000.0, 0.0, -0.5)
    path = _index_raster(tmp_path / "geo_index.tif", 80, 60, geotransform=gt, epsg=32632)
    mapping = DisplayMapping.for_raster(path)
    layer = QgsRasterLayer(str(path), "idx")
    assert mapping.kind == "geotransform" and layer.crs().authid() == "EPSG:32632"
    cols, rows = _pixel_centres(80, 60)
    x, y = mapping.to_display(cols + 0.5, rows + 0.5)
    assert [_shown(layer, a, b, 80) for a, b in zip(x, y)] == list(zip(cols.tolist(), rows.tolist()))


def test_a_pixel_space_copy_keeps_the_raster_untouched(shared_data, tmp_path):
    src = shared_data / "s2p_pleiades_pair" / "img_01.tif"
    before = src.stat().st_mtime_ns
    out = write_pixel_space_vrt(src, tmp_path / "img_01_pixels.vrt")
    ds = gdal.Open(str(out))
    assert ds.GetMetadata("RPC") == {} and ds.GetGeoTransform() == (0.0, 1.0, 0.0, 0.0, 0.0, -1.0)
    assert src.stat().st_mtime_ns == before
    with pytest.raises(InputError, match="does not exist"):
        DisplayMapping.for_raster(tmp_path / "missing.tif")
