"""Speckle filtering of SAR amplitude images.

:func:`despeckle_nlmeans` is a non-local means filter applied to the
log-amplitude (where speckle becomes additive and of constant variance), the
kind of non-local filter the paper applied before matching.
"""

from __future__ import annotations

import numpy as np

from ..errors import DependencyError, InputError

__all__ = ["despeckle_nlmeans", "equivalent_number_of_looks"]


def equivalent_number_of_looks(intensity: np.ndarray) -> float:
    """ENL = mean^2 / variance of an intensity sample of a homogeneous area."""
    v = np.asarray(intensity, np.float64).ravel()
    var = float(np.var(v))
    return float(np.mean(v) ** 2 / var) if var > 0 else float("inf")


def despeckle_nlmeans(amplitude: np.ndarray, strength: float = 1.0, patch: int = 7, search: int = 21,
                      looks: float = 1.0) -> np.ndarray:
    """Non-local means on the log-amplitude; returns the filtered amplitude (float32).

    Averaging logarithms underestimates the mean: for L-look intensity
    E[ln I] = ln mu + psi(L) - ln L, so the result is rescaled by exp((ln L - psi(L)) / 2)
    to keep the mean intensity.

    Args:
        amplitude: SAR amplitude (linear), any non-negative floats; NaN allowed (kept).
        strength: filter strength relative to the speckle level of single-look data.
        patch, search: patch and search window sizes (odd, pixels).
        looks: equivalent number of looks of the input (for the mean correction).
    """
    from scipy.special import digamma

    try:
        import cv2
    except ImportError as err:  # pragma: no cover
        raise DependencyError("Speckle filtering needs OpenCV.", "Install opencv-python-headless.") from err
    if patch % 2 == 0 or search % 2 == 0:
        raise InputError("The patch and search window sizes must be odd.")
    amp = np.asarray(amplitude, np.float64)
    valid = np.isfinite(amp) & (amp > 0)
    if not valid.any():
        raise InputError("The SAR image has no valid (positive) pixel to filter.")
    log = np.zeros_like(amp)
    log[valid] = np.log(amp[valid])
    lo, hi = np.percentile(log[valid], [0.1, 99.9])
    scale = 65535.0 / max(hi - lo, 1e-9)
    q = np.clip((log - lo) * scale, 0, 65535).astype(np.uint16)
    q[~valid] = 0
    # the standard deviation of single-look log-amplitude speckle is pi / sqrt(24) ~ 0.64
    h = float(strength * 0.64 * scale)
    out = cv2.fastNlMeansDenoising(q, h=[h], templateWindowSize=patch, searchWindowSize=search,
                                   normType=cv2.NORM_L1)
    bias = 0.5 * (float(digamma(looks)) - np.log(looks))
    result = np.exp(out.astype(np.float64) / scale + lo - bias).astype(np.float32)
    result[~valid] = amp[~valid]
    return result
