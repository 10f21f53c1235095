"""Numba kernels of the renderer (splatting, z-buffer); numpy references in the tests.

Each kernel fills arrays its wrapper allocated; image coordinates are GDAL's
(pixel (i, j) covers columns j..j+1, rows i..i+1; its centre is j + 0.5, i + 0.5).
"""

from __future__ import annotations

import numpy as np

from .._jit import jit, prange

__all__ = ["eval_poly3d", "minmax_per_pixel", "splat_bilinear", "splat_visible", "zbuffer_min"]


@jit(cache=True)
def _splat_one(out, col, row, w):
    """Add ``w`` to the four pixels around (col, row), bilinearly (pixel centres at +0.5)."""
    n_rows, n_cols = out.shape
    x = col - 0.5
    y = row - 0.5
    j = int(np.floor(x))
    i = int(np.floor(y))
    fx = x - j
    fy = y - i
    if i >= 0 and i < n_rows and j >= 0 and j < n_cols:
        out[i, j] += w * (1.0 - fx) * (1.0 - fy)
    if i >= 0 and i < n_rows and j + 1 >= 0 and j + 1 < n_cols:
        out[i, j + 1] += w * fx * (1.0 - fy)
    if i + 1 >= 0 and i + 1 < n_rows and j >= 0 and j < n_cols:
        out[i + 1, j] += w * (1.0 - fx) * fy
    if i + 1 >= 0 and i + 1 < n_rows and j + 1 >= 0 and j + 1 < n_cols:
        out[i + 1, j + 1] += w * fx * fy


@jit(cache=True)
def splat_bilinear(cols, rows, weights, out):
    """Add each weight to the four pixels around (col, row), bilinearly (pixel centres at +0.5)."""
    for k in range(cols.shape[0]):
        _splat_one(out, cols[k], rows[k], weights[k])


@jit(cache=True)
def zbuffer_min(cols, rows, depth, zbuf):
    """Smallest depth of the samples falling into each pixel (zbuf starts at +inf)."""
    n_rows, n_cols = zbuf.shape
    for k in range(cols.shape[0]):
        j = int(np.floor(cols[k]))
        i = int(np.floor(rows[k]))
        if i >= 0 and i < n_rows and j >= 0 and j < n_cols and depth[k] < zbuf[i, j]:
            zbuf[i, j] = depth[k]


@jit(cache=True)
def splat_visible(cols, rows, depth, values, zbuf, tol, out_sum, out_w, visible):
    """Splat ``values`` bilinearly for the samples no deeper than their pixel's z-buffer + tol.

    ``visible[k]`` is set to 1 for the samples that pass.
    """
    n_rows, n_cols = zbuf.shape
    for k in range(cols.shape[0]):
        j0 = int(np.floor(cols[k]))
        i0 = int(np.floor(rows[k]))
        if i0 < 0 or i0 >= n_rows or j0 < 0 or j0 >= n_cols:
            continue
        if depth[k] > zbuf[i0, j0] + tol:
            continue
        visible[k] = 1
        _splat_one(out_sum, cols[k], rows[k], values[k])
        _splat_one(out_w, cols[k], rows[k], 1.0)


@jit(cache=True)
def minmax_per_pixel(cols, rows, values, vmin, vmax):
    """Smallest and largest value of the samples falling into each pixel (start: +inf, -inf)."""
    n_rows, n_cols = vmin.shape
    for k in range(cols.shape[0]):
        j = int(np.floor(cols[k]))
        i = int(np.floor(rows[k]))
        if i >= 0 and i < n_rows and j >= 0 and j < n_cols:
            if values[k] < vmin[i, j]:
                vmin[i, j] = values[k]
            if values[k] > vmax[i, j]:
                vmax[i, j] = values[k]


@jit(parallel=True, cache=True)
def eval_poly3d(x, y, z, exps, coeffs, out):
    """out[k, i] = sum_t coeffs[t, k] * x_i^a_t * y_i^b_t * z_i^c_t (exps[t] = (a, b, c))."""
    n_terms = exps.shape[0]
    n_out = coeffs.shape[1]
    max_deg = 0
    for t in range(n_terms):
        for a in range(3):
            if exps[t, a] > max_deg:
                max_deg = exps[t, a]
    for i in prange(x.shape[0]):
        px = np.empty(max_deg + 1)
        py = np.empty(max_deg + 1)
        pz = np.empty(max_deg + 1)
        px[0] = 1.0
        py[0] = 1.0
        pz[0] = 1.0
        for d in range(1, max_deg + 1):
            px[d] = px[d - 1] * x[i]
            py[d] = py[d - 1] * y[i]
            pz[d] = pz[d - 1] * z[i]
        for k in range(n_out):
            out[k, i] = 0.0
        for t in range(n_terms):
            m = px[exps[t, 0]] * py[exps[t, 1]] * pz[exps[t, 2]]
            for k in range(n_out):
                out[k, i] += coeffs[t, k] * m
