"""Structure descriptors (core.matching.structure) and their banded cost kernel.

The descriptors are checked on analytic cases (a step edge's ratio, gain and contrast invariance, a rotation
undone by the Jacobian); the kernel against a numpy evaluation of its definition on an affine geometry whose
positions are exact in floating point (tests/core/test_band.py), the costs within round-off of float32 sums.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from band_geometry import AffineGeometry, Window, row_geometry
from scipy import ndimage

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.matching import _kernels, structure
from sar_optical_stereo.core.matching.band import match_band, window_jacobian
from sar_optical_stereo.core.matching.evaluate import disparity_errors
from sar_optical_stereo.core.matching.sgm import COST_MAX, Bands
from sar_optical_stereo.core.matching.synthetic import rectified_pair


def test_ratio_gradient_of_a_step_is_its_log_ratio():
    img = np.full((40, 60), 2.0)
    img[:, 30:] = 10.0  # a vertical edge between columns 29 and 30
    gx, gy = structure.ratio_gradient(img, alpha=2.0)
    # error budget: each weighted mean is v times a sum of at most 17 normalised weights (1 +- 17 eps relative,
    # whatever the order, exp's last bit or FMA), so a log ratio is off by at most ~4e-15; the bounds are 1e-12
    # (measured 2.2e-16, 4.4e-16, 0 here, 4.0e-16 below)
    # column 29: everything after it is bright, everything before dark: log(10 / 2)
    np.testing.assert_allclose(gx[:, 29], math.log(5.0), rtol=1e-12)
    assert np.abs(gy).max() < 1e-12  # no change along the rows
    assert np.abs(gx[:, :20]).max() < 1e-12  # constant beyond the weights' reach (4 alpha = 8 px)
    # multiplicative: any gain gives the same ratio gradient (a difference would grow 5-fold)
    gx5, _ = structure.ratio_gradient(5.0 * img, alpha=2.0)
    np.testing.assert_allclose(gx5, gx, atol=1e-12)


def _textured(shape=(64, 80), seed=0):
    rng = np.random.default_rng(seed)
    return ndimage.gaussian_filter(rng.random(shape), 2.0) * 100 + 50


def test_descriptors_are_unit_zero_mean_and_see_orientation():
    img = np.zeros((50, 50))
    img[:, 25:] = 1.0  # a vertical edge: the derivative along the columns (orientation 0) is largest
    desc, valid = structure.descriptors(img, "difference")
    d = desc[25, 24]
    assert np.argmax(d) == 0
    np.testing.assert_allclose(np.linalg.norm(desc[valid & (np.abs(desc).sum(-1) > 0)], axis=-1), 1.0, atol=1e-5)
    np.testing.assert_allclose(desc.sum(-1), 0.0, atol=1e-5)
    # a flat image has no structure: zero descriptors (the cost's middle)
    flat, _ = structure.descriptors(np.ones((20, 20)), "difference")
    assert not flat.any()


def test_descriptors_ignore_contrast_reversal_and_gain():
    img = _textured()
    a, _ = structure.descriptors(img, "difference")
    b, _ = structure.descriptors(1000.0 - 3.0 * img, "difference")  # reversed and scaled
    np.testing.assert_allclose(a, b, atol=1e-5)  # float32 descriptors of the same float64 channels
    r1, _ = structure.descriptors(img, "ratio")
    r2, _ = structure.descriptors(7.0 * img, "ratio")
    np.testing.assert_allclose(r1, r2, atol=1e-5)


def test_the_jacobian_maps_the_reference_directions():
    """An image rotated by 90 degrees, its descriptors taken along the original's directions mapped into it, is
    the original's descriptor at the same scene point."""
    img = _textured((60, 60), seed=1)
    rot = np.rot90(img).copy()  # rot[r, c] = img[c, W - 1 - r]: original (col, row) -> rotated (row, W-1-col)
    # d(rotated col, row) / d(original col, row) = [[0, 1], [-1, 0]]
    jac = np.array([[0.0, 1.0], [-1.0, 0.0]])
    a, _ = structure.descriptors(img, "difference")
    b, _ = structure.descriptors(rot, "difference", jacobian=jac)
    r, c = np.mgrid[10:50, 10:50]
    np.testing.assert_allclose(b[59 - c, r], a[r, c], atol=1e-5)


def test_bad_parameters_are_refused():
    with pytest.raises(InputError, match="orientations"):
        structure.StructureParams(orientations=2)
    with pytest.raises(InputError, match="sigma_space"):
        structure.StructureParams(sigma_space=-1.0)
    with pytest.raises(InputError, match="Unknown gradient"):
        structure.descriptors(np.ones((5, 5)), "sobel")


def _bilinear_vectors(image, tc, tr):
    """The kernel's vector sample in float64 numpy (NaN outside or beside an invalid vector of weight > 0)."""
    x, y = tc - 0.5, tr - 0.5
    ix, iy = int(math.floor(x)), int(math.floor(y))
    fx, fy = x - ix, y - iy
    ix1, iy1 = (ix + 1 if fx > 0 else ix), (iy + 1 if fy > 0 else iy)
    if ix < 0 or iy < 0 or ix1 >= image.shape[1] or iy1 >= image.shape[0]:
        return None
    out = np.zeros(image.shape[2])
    for w, (yy, xx) in (((1 - fx) * (1 - fy), (iy, ix)), (fx * (1 - fy), (iy, ix1)), ((1 - fx) * fy, (iy1, ix)),
                        (fx * fy, (iy1, ix1))):
        if w > 0:
            out += w * image[yy, xx].astype(np.float64)
    return None if not np.isfinite(out).all() else out


def test_band_descriptor_costs_match_their_definition():
    rng = np.random.default_rng(20261224)
    shape, n = (19, 23), 13
    geom = AffineGeometry(shape, n, (6.5, 1.5, 0.25, 1.25), (3.75, 0.25, 1.0, 0.5))
    ref = rng.normal(size=shape + (8,)).astype(np.float32)
    ref /= np.linalg.norm(ref, axis=-1, keepdims=True)
    ref[2, 3] = 0.0
    ref_valid = np.ones(shape, bool)
    ref_valid[5, 6] = False
    image = rng.normal(size=(60, 80, 8)).astype(np.float32)
    image[30, 40] = np.nan
    image[10, 10] = 0.0  # a sample there may have no length: the middle cost
    low = rng.integers(0, n - 4, shape)
    bands = Bands.of(low, low + rng.integers(0, 4, shape))
    out = np.empty(bands.size, np.uint8)
    seen = np.zeros(shape, bool)
    lat = geom.lattice
    _kernels.band_descriptor_costs(ref, ref_valid, image, 0.0, 0.0, 1.0, np.ascontiguousarray(lat[..., 0]),
                                   np.ascontiguousarray(lat[..., 1]), 1.0 / geom._g, 1.0 / geom._m, bands.start,
                                   bands.width, bands.offset, COST_MAX, out, seen)
    worst = 0.0
    for i in range(shape[0]):
        for j in range(shape[1]):
            any_seen = False
            for q in range(bands.width[i, j]):
                k = bands.offset[i, j] + q
                got = int(out[bands.start[i, j] + q])
                v = _bilinear_vectors(image, *geom.at(i, j, float(k)))
                any_seen |= v is not None
                if v is None or not ref_valid[i, j]:
                    assert got == COST_MAX
                    continue
                norm = np.linalg.norm(v)
                want = 0.5 * COST_MAX if norm < 1e-6 else COST_MAX * (1 - np.clip(ref[i, j] @ v / norm, -1, 1)) / 2
                worst = max(worst, abs(got - want))
            assert seen[i, j] == any_seen
    # rounding to the nearest integer, plus float32 sums against float64 (relative 1e-6 of 63)
    assert worst <= 0.5 + 1e-3


def test_window_jacobian_of_an_affine_lattice():
    # dyadic coefficients, node spacing 4: every difference and quotient is exact (the bound only guards the
    # median's averaging of two equal values)
    geom = AffineGeometry((30, 40), 9, (6.5, 1.5, 0.25, 1.25), (3.75, 0.25, 1.0, 0.5))
    win = Window(np.zeros((10, 10)))
    np.testing.assert_allclose(window_jacobian(geom, win), [[1.5, 0.25], [0.25, 1.0]], atol=1e-12)
    win.factor = 2  # a window read at pyramid level 1 has half the pixels
    np.testing.assert_allclose(window_jacobian(geom, win), [[0.75, 0.125], [0.125, 0.5]], atol=1e-12)


D_RANGE = (0, 48)


def test_structure_cost_matches_a_reversed_contrast_where_census_cannot():
    pair = rectified_pair("steps", shape=(240, 320), d_range=D_RANGE, radiometry="inverted", seed=0)
    n = D_RANGE[1] + 1
    geom = row_geometry(pair.left.shape, n)
    fine = structure.StructureParams(sigma_space=1.5)  # this pair's texture is fine; the sample scene's coarser
    res = match_band(pair.left, geom, Window(pair.right), n, cost="structure", gradients=("difference", "difference"),
                     structure=fine)
    bad = disparity_errors(res.hypothesis, pair.disparity, pair.occluded, d_range=D_RANGE)["bad"]
    assert bad < 0.14  # measured 6.9 % (13.9 % with the default sigma_space 3; Census on this pair: 100 %)
    res = match_band(pair.left, geom, Window(pair.right), n, cost="structure+mi", alpha=0.5,
                     gradients=("difference", "difference"))
    bad = disparity_errors(res.hypothesis, pair.disparity, pair.occluded, d_range=D_RANGE)["bad"]
    assert bad < 0.08  # measured 3.7 % (MI alone 0.7 %: the README's table of costs)
