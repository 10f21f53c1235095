"""Structure descriptors for SAR-optical matching: oriented-gradient channels that do not depend on how the two
sensors' grey values relate.

SAR and optical images of a city share where their edges are and which way they run (roof outlines, streets,
walls), not their grey values: a roof may be bright in one and dark in the other, and the SAR image carries
multiplicative speckle.  The descriptor of a pixel says how strongly the image changes in each of
``orientations`` directions around it:

* **Gradients.**  Optical (and any image with additive noise): differences of the image smoothed by a
  Gaussian.  SAR: the ratio of exponentially weighted averages on either side of the pixel (ROEWA, Fjortoft,
  Lopes, Marthon & Cubero-Castan, "An optimal multiedge detector for SAR image segmentation", IEEE TGRS 36(3),
  1998), as a log ratio (SAR-SIFT, Dellinger, Delon, Gousseau, Michel & Tupin, IEEE TGRS 53(1), 2015): the same
  for any speckle level and any gain, where a difference grows with the brightness.
* **Channels.**  The absolute directional derivative along each direction (orientation, not sign: the
  contrast may be reversed between the sensors), smoothed by a Gaussian in space and by (1, 2, 1) across
  neighbouring orientations, then zero-mean and unit length over the channels per pixel (the channel features of
  oriented gradients, CFOG: Ye, Bruzzone, Shan, Bovolo & Zhu, "Fast and robust matching for multimodal remote
  sensing image registration", IEEE TGRS 57(11), 2019).
* **Cost.**  ``COST_MAX * (1 - rho) / 2`` with rho the correlation of the two descriptors (their dot product
  here), on the engine's 0..COST_MAX scale; a pixel without structure (all channels equal) gets the middle.

The directions are the reference grid's.  The target's channels are computed in the target's own pixels along
the reference directions mapped there (the local Jacobian of the curves' lattice: a derivative along the
reference's direction u is the target's gradient dotted with J u), so that the target need not be resampled and
its channels are sampled along the curves like grey values.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from ..errors import InputError

__all__ = ["GRADIENTS", "StructureParams", "descriptors", "difference_gradient", "ratio_gradient"]

#: the gradient kinds: "ratio" (ROEWA log ratio, SAR), "difference" (optical)
GRADIENTS = ("ratio", "difference")


class StructureParams:
    """The descriptor's parameters (grid pixels): orientations in 0..180 degrees, the ROEWA decay ``alpha``,
    the optical gradient's smoothing ``sigma_gradient`` and the channels' spatial smoothing ``sigma_space``."""

    __slots__ = ("orientations", "alpha", "sigma_gradient", "sigma_space")

    def __init__(self, orientations: int = 8, alpha: float = 2.0, sigma_gradient: float = 1.0,
                 sigma_space: float = 3.0):
        if not 3 <= int(orientations) <= 16:
            raise InputError(f"{orientations} orientations: use 3..16.")
        for name, v in (("alpha", alpha), ("sigma_gradient", sigma_gradient), ("sigma_space", sigma_space)):
            if not (math.isfinite(v) and 0.0 <= v <= 16.0):
                raise InputError(f"The structure descriptor's {name} = {v} must lie in 0..16 pixels.")
        self.orientations = int(orientations)
        self.alpha = float(alpha)
        self.sigma_gradient = float(sigma_gradient)
        self.sigma_space = float(sigma_space)

    def __repr__(self) -> str:
        return (f"StructureParams(orientations={self.orientations}, alpha={self.alpha}, "
                f"sigma_gradient={self.sigma_gradient}, sigma_space={self.sigma_space})")

    def __eq__(self, other) -> bool:
        return isinstance(other, StructureParams) and all(getattr(self, s) == getattr(other, s)
                                                          for s in self.__slots__)

    def __hash__(self) -> int:
        return hash(tuple(getattr(self, s) for s in self.__slots__))

    def __getstate__(self):
        return tuple(getattr(self, s) for s in self.__slots__)

    def __setstate__(self, state):
        for s, v in zip(self.__slots__, state):
            setattr(self, s, v)


def _filled(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    img = np.asarray(image, np.float64)
    ok = np.isfinite(img)
    if not ok.any():
        return np.zeros(img.shape), ok
    return np.where(ok, img, np.median(img[ok])), ok


def difference_gradient(image: np.ndarray, sigma: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(d/dcol, d/drow) of the image smoothed by a Gaussian of ``sigma`` pixels (central differences; NaN filled
    with the median first; the edge repeated beyond the image)."""
    img, _ = _filled(image)
    if sigma > 0:
        img = ndimage.gaussian_filter(img, sigma, mode="nearest")
    gx = ndimage.correlate1d(img, [-0.5, 0.0, 0.5], axis=1, mode="nearest")
    gy = ndimage.correlate1d(img, [-0.5, 0.0, 0.5], axis=0, mode="nearest")
    return gx, gy


def _one_sided(alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """The exponential weights exp(-|u| / alpha) for u = 1..R (one side) and u = -R..R (both), R = 4 alpha."""
    r = max(1, int(math.ceil(4.0 * alpha)))
    u = np.arange(1, r + 1, dtype=np.float64)
    side = np.exp(-u / alpha)
    both = np.exp(-np.abs(np.arange(-r, r + 1, dtype=np.float64)) / alpha)
    return side, both


def ratio_gradient(image: np.ndarray, alpha: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """(d/dcol, d/drow) as ROEWA log ratios: ``log(M+ / M-)`` of the exponentially weighted means (decay
    ``alpha`` pixels) of the half-planes after and before the pixel along each axis (NaN filled with the median
    first; the edge repeated beyond the image)."""
    img, _ = _filled(image)
    tiny = max(float(np.percentile(img, 1)) * 1e-3, 1e-12) if img.size else 1e-12
    img = np.maximum(img, tiny)
    side, both = _one_sided(alpha)
    r = side.size
    after = np.concatenate([np.zeros(r + 1), side])  # weights of u = -r..r applied as correlate: x + u
    before = after[::-1].copy()
    out = []
    for axis in (1, 0):
        other = 0 if axis == 1 else 1
        smooth = ndimage.correlate1d(img, both / both.sum(), axis=other, mode="nearest")
        m_plus = ndimage.correlate1d(smooth, after / after.sum(), axis=axis, mode="nearest")
        m_minus = ndimage.correlate1d(smooth, before / before.sum(), axis=axis, mode="nearest")
        out.append(np.log(m_plus / m_minus))
    return out[0], out[1]


def directions(orientations: int) -> np.ndarray:
    """(orientations, 2) unit vectors (col, row) at angles k 180 / orientations degrees."""
    a = np.arange(orientations) * math.pi / orientations
    return np.stack([np.cos(a), np.sin(a)], axis=1)


def descriptors(image: np.ndarray, gradient: str = "difference", params: StructureParams | None = None,
                jacobian: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The image's descriptors: float32 (rows, cols, orientations), zero-mean and unit length per pixel (zeros
    where the pixel has no structure), and their validity (bool (rows, cols): the pixel and its neighbours within
    the smoothing valid).

    Args:
        gradient: "ratio" (SAR) or "difference" (optical).
        jacobian: (2, 2) d(this image's col, row) / d(the reference grid's col, row): the channels are derivatives
            along the reference grid's directions (None: this image is the reference).
    """
    if gradient not in GRADIENTS:
        raise InputError(f"Unknown gradient {gradient!r}.", f"Use one of {', '.join(GRADIENTS)}.")
    params = params or StructureParams()
    img = np.asarray(image)
    if img.ndim != 2:
        raise InputError(f"Structure descriptors need a 2-D image, not {img.shape}.")
    if gradient == "ratio":
        gx, gy = ratio_gradient(img, params.alpha)
    else:
        gx, gy = difference_gradient(img, params.sigma_gradient)
    dirs = directions(params.orientations)
    if jacobian is not None:
        dirs = dirs @ np.asarray(jacobian, np.float64).T  # J u for every direction u
    n_o = params.orientations
    chan = np.empty((n_o,) + img.shape, np.float64)
    for o in range(n_o):
        chan[o] = np.abs(gx * dirs[o, 0] + gy * dirs[o, 1])
        if params.sigma_space > 0:
            chan[o] = ndimage.gaussian_filter(chan[o], params.sigma_space, mode="nearest")
    chan = 0.25 * np.roll(chan, 1, axis=0) + 0.5 * chan + 0.25 * np.roll(chan, -1, axis=0)
    chan -= chan.mean(axis=0)
    norm = np.sqrt((chan * chan).sum(axis=0))
    scale = np.where(norm > 1e-12 * max(float(norm.max()), 1e-300), 1.0 / np.maximum(norm, 1e-300), 0.0)
    desc = np.ascontiguousarray(np.moveaxis(chan * scale, 0, -1), np.float32)
    ok = np.isfinite(np.asarray(img, np.float64))
    reach = int(math.ceil(3 * max(params.sigma_space, params.sigma_gradient if gradient == "difference" else
                                  params.alpha))) + 1
    valid = ndimage.minimum_filter(ok.astype(np.uint8), size=2 * reach + 1, mode="nearest").astype(bool)
    desc[~valid] = 0.0
    return desc, valid


def descriptor_cost(a: np.ndarray, b: np.ndarray, cost_max: int) -> np.ndarray:
    """The cost (float64) of descriptor pairs (..., orientations): ``cost_max (1 - a.b) / 2`` (numpy, the
    reference of the kernels)."""
    rho = np.clip((np.asarray(a, np.float64) * np.asarray(b, np.float64)).sum(axis=-1), -1.0, 1.0)
    return cost_max * (1.0 - rho) / 2.0
