"""The renderer's numba kernels against plain numpy references (random 8 x 9 images)."""

import numpy as np
import pytest

from sar_optical_stereo.core.simulation import _kernels
from sar_optical_stereo.core.simulation.localpoly import LocalPolynomial

RNG = np.random.default_rng(7)


def _points(n=200, shape=(8, 9)):
    rows, cols = shape
    return RNG.uniform(-1.0, cols + 1.0, n), RNG.uniform(-1.0, rows + 1.0, n), RNG.uniform(0, 5, n)


def test_splat_bilinear_matches_numpy_and_keeps_the_centroid():
    col, row, w = _points()
    out = np.zeros((8, 9))
    _kernels.splat_bilinear(col, row, w, out)
    ref = np.zeros((8, 9))
    x, y = col - 0.5, row - 0.5
    j, i = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - j, y - i
    for di, dj, ww in ((0, 0, (1 - fx) * (1 - fy)), (0, 1, fx * (1 - fy)), (1, 0, (1 - fx) * fy), (1, 1, fx * fy)):
        ii, jj = i + di, j + dj
        ok = (ii >= 0) & (ii < 8) & (jj >= 0) & (jj < 9)
        np.add.at(ref, (ii[ok], jj[ok]), (w * ww)[ok])
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12)
    # one sample well inside: the energy centroid (pixel centres at +0.5) is the sample position
    one = np.zeros((8, 9))
    _kernels.splat_bilinear(np.array([4.37]), np.array([3.81]), np.array([2.0]), one)
    ii, jj = np.mgrid[0:8, 0:9]
    assert (one * (jj + 0.5)).sum() / one.sum() == pytest.approx(4.37, abs=1e-12)  # px
    assert (one * (ii + 0.5)).sum() / one.sum() == pytest.approx(3.81, abs=1e-12)


def test_zbuffer_and_visible_splat_match_numpy():
    col, row, depth = _points(400)
    zbuf = np.full((8, 9), np.inf)
    _kernels.zbuffer_min(col, row, depth, zbuf)
    ref = np.full((8, 9), np.inf)
    j, i = np.floor(col).astype(int), np.floor(row).astype(int)
    ok = (i >= 0) & (i < 8) & (j >= 0) & (j < 9)
    np.minimum.at(ref, (i[ok], j[ok]), depth[ok])
    np.testing.assert_array_equal(zbuf, ref)
    values = RNG.uniform(0, 1, col.size)
    s, w = np.zeros((8, 9)), np.zeros((8, 9))
    vis = np.zeros(col.size, np.uint8)
    _kernels.splat_visible(col, row, depth, values, zbuf, 0.3, s, w, vis)
    expect = ok.copy()
    expect[ok] = depth[ok] <= zbuf[i[ok], j[ok]] + 0.3
    np.testing.assert_array_equal(vis.astype(bool), expect)
    s_ref = np.zeros((8, 9))
    _kernels.splat_bilinear(col[expect], row[expect], values[expect], s_ref)
    np.testing.assert_allclose(s, s_ref, atol=1e-12)


def test_minmax_per_pixel_matches_numpy():
    col, row, v = _points(300)
    lo, hi = np.full((8, 9), np.inf), np.full((8, 9), -np.inf)
    _kernels.minmax_per_pixel(col, row, v, lo, hi)
    j, i = np.floor(col).astype(int), np.floor(row).astype(int)
    ok = (i >= 0) & (i < 8) & (j >= 0) & (j < 9)
    rlo, rhi = np.full((8, 9), np.inf), np.full((8, 9), -np.inf)
    np.minimum.at(rlo, (i[ok], j[ok]), v[ok])
    np.maximum.at(rhi, (i[ok], j[ok]), v[ok])
    np.testing.assert_array_equal(lo, rlo)
    np.testing.assert_array_equal(hi, rhi)


def test_local_polynomial_kernel_matches_numpy_and_is_exact_on_polynomials():
    def cubic(e, n, h):
        x, y, z = (e - 100.0) / 50.0, (n - 2000.0) / 80.0, (h - 10.0) / 5.0
        return [1 + 2 * x - 3 * y * z + 0.5 * x ** 3, x * y * z - z ** 2 + 7]

    poly = LocalPolynomial(cubic, (50, 150, 1920, 2080, 5, 15), degree=3)
    assert np.max(poly.max_error) < 1e-9  # exact: the function is a cubic
    e, n, h = RNG.uniform(50, 150, 500), RNG.uniform(1920, 2080, 500), RNG.uniform(5, 15, 500)
    np.testing.assert_allclose(poly(e, n, h), poly.evaluate_numpy(e, n, h), rtol=0, atol=1e-10)
    np.testing.assert_allclose(poly(e, n, h), np.array(cubic(e, n, h)), rtol=0, atol=1e-9)
