"""The renderer's numba kernels against independent references (random 8 x 9 images).

Not the kernels' loops written again in numpy: bilinear splatting is checked against its
definition as tent weights, summed by brute force over every (sample, pixel) pair; the
per-pixel reductions against a pixel-by-pixel search with comparisons (no floor()); the
polynomial evaluation against numpy's polyval3d and against a cubic it must reproduce.
"""

import numpy as np
import pytest

from sar_optical_stereo.core.simulation import _kernels
from sar_optical_stereo.core.simulation.localpoly import LocalPolynomial

RNG = np.random.default_rng(7)
# The bounds below are (roundings) x u x (magnitude), u = 2^-53 = 1.1e-16 the unit round-off of float64: they
# hold for any IEEE-754 double arithmetic (numba's kernels with or without FMA, any SIMD width, einsum's order).


def _points(n=200, shape=(8, 9)):
    rows, cols = shape
    return RNG.uniform(-1.0, cols + 1.0, n), RNG.uniform(-1.0, rows + 1.0, n), RNG.uniform(0, 5, n)


def _tent_splat(col, row, w, shape=(8, 9)):
    """Brute force: pixel (i, j) receives w * hat(col - (j + 0.5)) * hat(row - (i + 0.5)), hat(d) = max(0, 1 - |d|)."""
    ii, jj = np.mgrid[0:shape[0], 0:shape[1]]

    def hat(d):
        return np.clip(1.0 - np.abs(d), 0.0, None)

    return np.einsum("k,kij->ij", w, hat(col[:, None, None] - (jj + 0.5)) * hat(row[:, None, None] - (ii + 0.5)))


def _per_pixel(col, row, values, reduce, empty, shape=(8, 9)):
    """Brute force: ``reduce`` of the values of the samples inside each pixel, j <= col < j + 1, i <= row < i + 1."""
    out = np.full(shape, empty)
    for i in range(shape[0]):
        for j in range(shape[1]):
            inside = (j <= col) & (col < j + 1) & (i <= row) & (row < i + 1)
            if inside.any():
                out[i, j] = reduce(values[inside])
    return out


def test_splat_bilinear_is_the_tent_weighting_and_keeps_the_centroid():
    col, row, w = _points()
    out = np.zeros((8, 9))
    _kernels.splat_bilinear(col, row, w, out)
    # each pixel sums <= 15 positive terms of ~6 roundings each on both sides, up to 13.5: 2 x 21 u x 13.5 =
    # 6.3e-14; measured 1.8e-15 here and generic
    np.testing.assert_allclose(out, _tent_splat(col, row, w), rtol=0, atol=1e-13)
    # one sample well inside: all its energy stays, and its centroid (pixel centres at +0.5) is the sample
    one = np.zeros((8, 9))
    _kernels.splat_bilinear(np.array([4.37]), np.array([3.81]), np.array([2.0]), one)
    ii, jj = np.mgrid[0:8, 0:9]
    # the four weights, 2 (1 - fx)(1 - fy) ..., are exact to 2 roundings each and their sum to 3 more: 5 u x 2 =
    # 1.1e-15; the centroid, a ratio of two such sums, to ~10 u: 4.9e-15 px at 4.37.  Measured 0, 0 and 4.4e-16
    assert one.sum() == pytest.approx(2.0, abs=4e-15)
    assert (one * (jj + 0.5)).sum() / one.sum() == pytest.approx(4.37, abs=2e-14)  # px
    assert (one * (ii + 0.5)).sum() / one.sum() == pytest.approx(3.81, abs=2e-14)  # px


def test_zbuffer_and_visible_splat_match_brute_force():
    col, row, depth = _points(400)
    zbuf = np.full((8, 9), np.inf)
    _kernels.zbuffer_min(col, row, depth, zbuf)
    np.testing.assert_array_equal(zbuf, _per_pixel(col, row, depth, np.min, np.inf))
    values = RNG.uniform(0, 1, col.size)
    s, w = np.zeros((8, 9)), np.zeros((8, 9))
    vis = np.zeros(col.size, np.uint8)
    _kernels.splat_visible(col, row, depth, values, zbuf, 0.3, s, w, vis)
    # visible: inside a pixel and no more than 0.3 deeper than the nearest sample of that pixel
    expect = np.zeros(col.size, bool)
    for i in range(8):
        for j in range(9):
            inside = (j <= col) & (col < j + 1) & (i <= row) & (row < i + 1)
            expect |= inside & (depth <= depth[inside].min(initial=np.inf) + 0.3)
    in_image = (0 <= col) & (col < 9) & (0 <= row) & (row < 8)
    assert 0 < expect.sum() < in_image.sum()  # the test discriminates: some pass, some are hidden (85 pass here)
    np.testing.assert_array_equal(vis.astype(bool), expect)
    # as above, sums up to 2.3: 2 x 21 u x 2.3 = 1.1e-14; measured 2.2e-16 and 0 (the weights' image)
    np.testing.assert_allclose(s, _tent_splat(col[expect], row[expect], values[expect]), rtol=0, atol=2e-14)
    np.testing.assert_allclose(w, _tent_splat(col[expect], row[expect], np.ones(expect.sum())), rtol=0,
                               atol=2e-14)


def test_minmax_per_pixel_matches_brute_force():
    col, row, v = _points(300)
    lo, hi = np.full((8, 9), np.inf), np.full((8, 9), -np.inf)
    _kernels.minmax_per_pixel(col, row, v, lo, hi)
    np.testing.assert_array_equal(lo, _per_pixel(col, row, v, np.min, np.inf))
    np.testing.assert_array_equal(hi, _per_pixel(col, row, v, np.max, -np.inf))


def test_local_polynomial_kernel_is_exact_on_polynomials():
    def cubic(e, n, h):
        x, y, z = (e - 100.0) / 50.0, (n - 2000.0) / 80.0, (h - 10.0) / 5.0
        return [1 + 2 * x - 3 * y * z + 0.5 * x ** 3, x * y * z - z ** 2 + 7]

    poly = LocalPolynomial(cubic, (50, 150, 1920, 2080, 5, 15), degree=3)
    # exact, the function is a cubic, up to the least-squares round-off: condition 8.7 x 20 terms x u x the
    # coefficients' sum 9 = 1.7e-13 (LAPACK's order varies with the BLAS); physically negligible (1e-12 of a
    # pixel or metre).  Measured 1.2e-14 (check grid) and 1.4e-14 (random points), here and generic
    assert np.max(poly.max_error) < 1e-12
    e, n, h = RNG.uniform(50, 150, 500), RNG.uniform(1920, 2080, 500), RNG.uniform(5, 15, 500)
    np.testing.assert_allclose(poly(e, n, h), np.array(cubic(e, n, h)), rtol=0, atol=1e-12)


@pytest.mark.parametrize("degree", [3, 5])
def test_local_polynomial_kernel_matches_numpy_polyval3d(degree):
    """A function no polynomial reproduces: the kernel evaluates the fitted coefficients as polyval3d does."""
    def smooth(e, n, h):
        return [np.sin(e / 40.0) * np.cos(n / 60.0) + 0.01 * h, np.exp((h - 10) / 20.0) * np.hypot(e, n) / 2000.0]

    poly = LocalPolynomial(smooth, (50, 150, 1920, 2080, 5, 15), degree=degree)
    e, n, h = RNG.uniform(50, 150, 500), RNG.uniform(1920, 2080, 500), RNG.uniform(5, 15, 500)
    x, y, z = ((v - c) / s for v, c, s in zip((e, n, h), poly.centre, poly.half))
    expected = []
    for k in range(poly.coeffs.shape[1]):
        cube = np.zeros((degree + 1,) * 3)  # cube[a, b, c]: the coefficient of x^a y^b z^c
        for (a, b, c), coefficient in zip(poly.exps, poly.coeffs[:, k]):
            cube[a, b, c] = coefficient
        expected.append(np.polynomial.polynomial.polyval3d(x, y, z, cube))
    # two evaluation orders of the same coefficients (|x|, |y|, |z| <= 1, sum of |c| <= 4.9): <= (56 terms + 15
    # roundings per term) u x 4.9 = 3.9e-14; measured 8.9e-16 (degree 3), 1.3e-15 (degree 5), generic 1.6e-15
    np.testing.assert_allclose(poly(e, n, h), np.array(expected), rtol=0, atol=1e-13)
