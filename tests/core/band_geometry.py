"""Geometries and a sampler for the tests of the sweep's banded level (tests/core/test_band.py,
test_structure.py): affine lattices with dyadic coefficients, so that every position and bilinear weight is exact
in floating point."""

from __future__ import annotations

import numpy as np


class AffineGeometry:
    """What match_band reads of a SweepGeometry: a lattice of target (col, row) every ``g`` grid pixels and
    ``m`` hypotheses, here target = (a_c + j b_cj + i b_ci + k b_ck, a_r + ...) at grid pixel (i, j),
    hypothesis k (the pixel's centre j + 0.5 in corner-based coordinates is folded into a_c, a_r)."""

    def __init__(self, shape, n, coef_c, coef_r, g=4, m=2):
        rows, cols = shape
        ni = -(-(rows - 1) // g) + 1
        nj = -(-(cols - 1) // g) + 1
        nk = -(-(n - 1) // m) + 1
        k, i, j = np.meshgrid(np.arange(nk) * m, np.arange(ni) * g, np.arange(nj) * g, indexing="ij")
        tc = coef_c[0] + coef_c[1] * j + coef_c[2] * i + coef_c[3] * k
        tr = coef_r[0] + coef_r[1] * j + coef_r[2] * i + coef_r[3] * k
        self.lattice = np.stack([tc, tr], axis=-1).astype(np.float64)
        self._g, self._m = g, float(m)
        self.coef_c, self.coef_r = coef_c, coef_r

    def at(self, i, j, k):
        c, r = self.coef_c, self.coef_r
        return c[0] + c[1] * j + c[2] * i + c[3] * k, r[0] + r[1] * j + r[2] * i + r[3] * k


class Window:
    def __init__(self, data):
        self.data, self.x0, self.y0, self.factor = np.asarray(data, np.float32), 0, 0, 1


def _bilinear(image, tc, tr):
    """The kernel's sample in numpy: corner-based positions, NaN outside or beside an invalid pixel (a neighbour
    of weight 0 is not needed: a sample on the last column or row)."""
    x, y = np.asarray(tc, np.float64) - 0.5, np.asarray(tr, np.float64) - 0.5
    finite = np.isfinite(x) & np.isfinite(y)
    x, y = np.where(finite, x, -10.0), np.where(finite, y, -10.0)  # NaN: outside (no cast of NaN to int)
    ix, iy = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = (x - ix).astype(np.float32), (y - iy).astype(np.float32)
    ix1, iy1 = np.where(fx > 0, ix + 1, ix), np.where(fy > 0, iy + 1, iy)
    out = np.full(np.shape(tc), np.nan, np.float32)
    ok = (ix >= 0) & (iy >= 0) & (ix1 < image.shape[1]) & (iy1 < image.shape[0])
    one = np.float32(1.0)
    for idx in zip(*np.nonzero(ok)):
        a, b = image[iy[idx], ix[idx]], image[iy[idx], ix1[idx]]
        c, d = image[iy1[idx], ix[idx]], image[iy1[idx], ix1[idx]]
        top = a if fx[idx] == 0 else (one - fx[idx]) * a + fx[idx] * b
        bottom = c if fx[idx] == 0 else (one - fx[idx]) * c + fx[idx] * d
        out[idx] = top if fy[idx] == 0 else (one - fy[idx]) * top + fy[idx] * bottom
    return out


def row_geometry(shape, n):
    """Hypothesis k pairs grid pixel (i, j) with target pixel (i, j - k): a rectified pair's disparity k."""
    return AffineGeometry(shape, n, (0.5, 1.0, 0.0, -1.0), (0.5, 0.0, 1.0, 0.0))
