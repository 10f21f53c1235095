"""One sensor-model interface (core/sensor.py): validity volumes, failures that say what they are, overlap.

Truth: the real Pleiades pair (its RPCs and raster sizes), GDAL's RPC transformer for what GDAL would
answer, and the simulator's rigorous SAR and pushbroom models.
"""

from __future__ import annotations

import numpy as np
import pytest
from osgeo import gdal

from sar_optical_stereo.core.epipolar import compute_epipolar_curves
from sar_optical_stereo.core.errors import ConvergenceError, InputError, NoOverlapError, ValidityError
from sar_optical_stereo.core.rpc.io import read_raster_rpc, read_rpc
from sar_optical_stereo.core.sensor import (
    SensorModel,
    common_height_range,
    footprint_overlap,
    in_image,
    require_overlap,
)


@pytest.fixture(scope="module")
def pair(shared_data):
    folder = shared_data / "s2p_pleiades_pair"
    return read_raster_rpc(folder / "img_01.tif"), read_raster_rpc(folder / "img_02.tif")


@pytest.fixture(scope="module")
def small_sim(small_simulation):
    return small_simulation


def test_every_model_implements_the_protocol(pair, small_sim):
    for model in (pair[0], small_sim.sar, small_sim.camera):
        assert isinstance(model, SensorModel)
        w, h = model.image_size
        lon, lat = model.localise(np.array([0.25 * w, 0.75 * w]), np.array([0.5 * h, 0.25 * h]),
                                  np.full(2, 2300.0 if model is pair[0] else 550.0))
        assert model.ground_valid(lon, lat, np.full(2, 2300.0 if model is pair[0] else 550.0)).all()


def test_rpc_read_from_a_raster_knows_the_raster_size(pair, shared_data):
    a, b = pair
    assert a.image_size == (1024, 1024) and b.image_size == (1031, 1102)  # gdalinfo of the two crops
    assert read_rpc(shared_data / "rpc_files" / "rpc_IKONOS.txt").image_size is None  # no raster: unknown


def test_localise_refuses_heights_pixels_and_ground_outside_the_validity(pair):
    a, _ = pair  # HEIGHT_OFF +- HEIGHT_SCALE = -20..2610 m
    assert a.height_range == (-20.0, 2610.0)
    with pytest.raises(ValidityError, match=r"height outside its validity, -20..2610 m \(first: col 500.000"):
        a.localise(500.0, 500.0, 20000.0)
    with pytest.raises(ValidityError, match="outside the image of 1024 x 1024 px"):
        a.localise(1e6, 1e6, 2300.0)
    # without the raster's size the ground point tells: it lands far outside the RPC's ground domain
    with pytest.raises(ValidityError, match="outside its ground validity"):
        a.copy(image_size=None).localise(1e6, 1e6, 2300.0)
    with pytest.raises(InputError, match="not a number") as err:
        a.localise(np.nan, 5.0, 2300.0)
    assert not isinstance(err.value, ConvergenceError)
    lon, lat = a.localise(np.array([500.0, 500.0, np.nan]), np.array([500.0, 500.0, 5.0]),
                          np.array([2300.0, 20000.0, 2300.0]), on_failure="nan")
    assert np.isfinite(lon[0]) and np.isnan(lon[1:]).all() and np.isnan(lat[1:]).all()


def test_the_accepted_point_agrees_with_gdal(pair, shared_data):
    a, _ = pair
    ds = gdal.Open(str(shared_data / "s2p_pleiades_pair" / "img_01.tif"))
    tr = gdal.Transformer(ds, None, ["METHOD=RPC", "RPC_HEIGHT=2300", "RPC_PIXEL_ERROR_THRESHOLD=1e-9",
                                     "RPC_MAX_ITERATIONS=100"])
    ok, (x, y, _) = tr.TransformPoint(0, 500.0, 500.0, 0.0)
    lon, lat = a.localise(500.0, 500.0, 2300.0)
    # degrees; measured 0.0 (both iterate to the same doubles); 1e-12 deg is 0.1 um on the ground
    assert ok and abs(float(lon) - x) <= 1e-12 and abs(float(lat) - y) <= 1e-12


def test_rigorous_models_refuse_pixels_far_outside_their_image(small_sim):
    w, h = small_sim.sar.image_size
    with pytest.raises(ValidityError, match=f"outside the image of {w} x {h} px"):
        small_sim.sar.localise(w * 2.0, h / 2, 550.0)
    with pytest.raises(ValidityError, match="outside the image"):
        small_sim.camera.localise(-1e5, 10.0, 550.0)
    lon, _ = small_sim.sar.localise(np.array([-0.05 * w, 2 * w]), np.array([h / 2, h / 2]), 550.0, on_failure="nan")
    assert np.isfinite(lon[0]) and np.isnan(lon[1])  # within the 10 % margin, and far outside


def test_in_image_margin():
    ok = in_image((100, 50), np.array([-10.0, -10.5, 110.0, 50.0, np.nan]), np.array([0.0, 0.0, 55.0, 56.0, 1.0]))
    assert ok.tolist() == [True, False, True, False, False]  # 10 % of 100 x 50 px: 10 px and 5 px
    assert in_image(None, np.array([1e9]), np.array([-1e9])).all()  # unknown size: finite counts as inside


def test_common_height_range_and_overlap(pair):
    a, b = pair
    assert common_height_range(a, b) == (-20.0, 2610.0)
    far = b.copy(lon_off=b.lon_off + 90.0, height_off=5000.0, height_scale=100.0)
    with pytest.raises(NoOverlapError, match="no height in common"):
        common_height_range(a, far)
    assert footprint_overlap(a, b, 2270.0, 2380.0) > 0.9  # the crops overlap almost wholly; measured 0.979
    moved = b.copy(lon_off=b.lon_off + 90.0)  # the same RPC 9,000 km away
    assert footprint_overlap(a, moved, 2270.0, 2380.0) == 0.0
    with pytest.raises(NoOverlapError, match="do not overlap over the heights 2270..2380 m"):
        require_overlap(a, moved, 2270.0, 2380.0)


def test_curves_into_a_far_away_rpc_are_reported_not_returned(pair):
    """Before: curves at col 2,568,134 / row -1,405,694 with no warning. Now: skipped with the reason, and no
    curve at all means the images do not overlap."""
    a, b = pair
    moved = b.copy(lon_off=b.lon_off + 90.0)
    c = compute_epipolar_curves(a, moved, [200.5, 700.5], [300.5, 800.5], 2270.0, 2380.0, 10.0)
    assert all("outside the target model's validity" in p for p in c.problems)
    with pytest.raises(NoOverlapError, match="None of the 2 epipolar curve"):
        c.require_overlap()


def test_vertices_outside_the_target_image_are_flagged(pair):
    a, b = pair
    c = compute_epipolar_curves(a, b, [512.0, 20.0], [512.0, 1000.0], 2200.0, 2400.0, 10.0)
    assert c.problems == ["", ""] and c.inside[0].all()
    c.require_overlap()  # does not raise
    # a target of 1/10 the size: the same vertices now mostly lie outside, and are flagged
    small = b.copy(image_size=(103, 110))
    d = compute_epipolar_curves(a, small, [512.0, 20.0], [512.0, 1000.0], 2200.0, 2400.0, 10.0)
    np.testing.assert_array_equal(d.col, c.col)  # flagged, not moved
    expected = (d.col >= -10.3) & (d.col <= 113.3) & (d.row >= -11.0) & (d.row <= 121.0)
    np.testing.assert_array_equal(d.inside, expected)
    assert all("outside the target image (103 x 110 px)" in p for p, e in zip(d.problems, expected) if not e.any())


def test_no_overlap_names_an_rpc_box_inside_a_larger_raster(pair):
    """An RPC normalised over a small box of a large raster (fitted over a window, attached to the whole image):
    the no-overlap error names the box.  Crop RPCs (the Pleiades pair: their box lies far outside the 1024 px
    crops) and RPCs whose box is their raster say nothing more."""
    from sar_optical_stereo.core.sensor import domain_note

    a, b = pair
    assert domain_note(a, "source") == "" and domain_note(b, "target") == ""  # crops: the box is elsewhere
    whole = a.copy(samp_off=1999.5, line_off=2999.5, samp_scale=500.0, line_scale=250.0, image_size=(10000, 8000))
    note = domain_note(whole, "source")
    assert "columns 1500..2500, rows 2750..3250" in note and "of its 10000 x 8000 px raster" in note
    assert domain_note(whole.copy(samp_off=4999.5, samp_scale=5000.0, line_off=3999.5, line_scale=4000.0),
                       "source") == ""  # the box is the raster
    moved = b.copy(lon_off=b.lon_off + 90.0)
    with pytest.raises(NoOverlapError, match="The source image's RPC is normalised over columns 1500..2500"):
        require_overlap(whole, moved, 2270.0, 2380.0)
