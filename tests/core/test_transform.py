"""core.transform.transform_arrays: pyproj's array results, in the inputs' shape, for one point too."""

import warnings

import numpy as np
import pyproj
import pytest

from sar_optical_stereo.core.transform import transform_arrays

LON = np.array([11.0, 11.5, 12.25, 10.75])
LAT = np.array([48.0, 48.2, 47.9, 48.6])


@pytest.fixture(scope="module")
def to_utm():
    return pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32632", always_xy=True)


def test_the_arrays_pyproj_gives_in_their_shape(to_utm):
    ex, ey = to_utm.transform(LON, LAT)  # pyproj on four points: its array path, the reference
    x, y = transform_arrays(to_utm, LON.reshape(2, 2), LAT.reshape(2, 2))
    assert x.shape == y.shape == (2, 2) and x.dtype == np.float64
    # the same PROJ computation on the same values: equal to 1e-9 m (far below any use)
    np.testing.assert_allclose(x.ravel(), ex, rtol=0, atol=1e-9)
    np.testing.assert_allclose(y.ravel(), ey, rtol=0, atol=1e-9)


@pytest.mark.parametrize("shape", [(1,), (), (1, 1)])
def test_one_point_keeps_its_shape_and_warns_nothing(to_utm, shape):
    ex, ey = to_utm.transform(LON, LAT)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's "Conversion of an array with ndim > 0 to a scalar"
        x, y = transform_arrays(to_utm, np.full(shape, LON[2]), np.full(shape, LAT[2]))
    assert x.shape == y.shape == shape
    assert abs(float(x.ravel()[0]) - ex[2]) < 1e-9 and abs(float(y.ravel()[0]) - ey[2]) < 1e-9


def test_with_heights_and_broadcast_scalars(to_utm):
    to_ecef = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
    ex, ey, ez = to_ecef.transform(LON, LAT, np.full(4, 500.0))
    x, y, z = transform_arrays(to_ecef, LON, LAT, 500.0)  # a scalar height for every point
    assert x.shape == (4,)
    for got, expected in ((x, ex), (y, ey), (z, ez)):
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-6)  # m: the same computation
