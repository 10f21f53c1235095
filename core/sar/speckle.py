"""Speckle filtering of SAR amplitude images.

Filters (all take linear amplitude and return amplitude, float32; NaN pixels are
left out of every local statistic and stay NaN):

* :func:`despeckle_lee` -- Lee's (1980) local-statistics MMSE filter on intensity
  ``I = A**2``: in a square window, with the local mean ``m`` and variance ``v`` of
  the intensity and the speckle's coefficient of variation ``Cu = 1 / sqrt(L)``
  (L-look intensity), the signal variance is ``vx = (v - m**2 Cu**2) / (1 + Cu**2)``
  and the estimate ``m + k (I - m)`` with the weight ``k = vx / v`` clipped to [0, 1]:
  0 in homogeneous areas (the local mean), 1 where the scene varies more than
  speckle explains (the pixel kept);
* :func:`despeckle_refined_lee` -- Lee's (1981) refined filter: the 7 x 7 window is
  split into 3 x 3 overlapping sub-windows; the four gradient masks on their means
  give the edge direction, the sub-window mean closer to the centre's gives the
  side, and the MMSE estimate above is made in that one of 8 edge-aligned
  half-windows (a 7 x 4 rectangle or a triangle, both including the centre line),
  so that edges and lines are not blurred across;
* :func:`despeckle_nlmeans` -- non-local means on the log-amplitude (where speckle
  becomes additive and of constant variance), the kind of non-local filter the
  paper applied before matching (needs OpenCV).

:func:`despeckle` dispatches by name; :func:`despeckle_raster` filters a raster
file strip by strip into a float32 GeoTIFF of the same geometry (RPC, GCPs,
geotransform), so that every algorithm takes the output like the input.

Windows are truncated at the image border (only the pixels inside count).  The
Lee filters run as numba kernels; without numba the same arithmetic runs as
vectorised numpy (:func:`_lee_rows_numpy`, :func:`_refined_lee_rows_numpy`; the
tests check both agree).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._jit import HAVE_NUMBA, PARALLEL_LOCK, jit, prange
from ..errors import DependencyError, InputError, OutputError
from ..progress import check_cancelled, ensure_progress

__all__ = [
    "METHODS",
    "DespeckleResult",
    "despeckle",
    "despeckle_lee",
    "despeckle_nlmeans",
    "despeckle_raster",
    "despeckle_refined_lee",
    "enl_of_most_homogeneous_block",
    "equivalent_number_of_looks",
    "refined_lee_geometry",
]

#: the filters :func:`despeckle` knows, by name (the first is the default)
METHODS = ("refined_lee", "lee", "nlmeans")
#: side of the square blocks searched for the most homogeneous one (ENL estimates)
ENL_BLOCK = 32
#: about this many pixels per strip (memory: a few float64 arrays of a strip)
_STRIP_PIXELS = 2_000_000
_COMPLEX_HINT = ("Convert it to amplitude (the modulus |SLC|) first, e.g. gdal_calc.py -A slc.tif "
                 "--calc=\"absolute(A)\" --type=Float32 --outfile=amplitude.tif, or a VRT with the pixel function "
                 "'mod', and filter that.")


def equivalent_number_of_looks(intensity: np.ndarray) -> float:
    """ENL = mean^2 / variance of an intensity sample of a homogeneous area (NaN ignored)."""
    v = np.asarray(intensity, np.float64).ravel()
    v = v[np.isfinite(v)]
    var = float(np.var(v))
    return float(np.mean(v) ** 2 / var) if var > 0 else float("inf")


# ---------------------------------------------------------------------------------------
# checks and geometry
# ---------------------------------------------------------------------------------------
def _check_window(window) -> int:
    if isinstance(window, (bool, np.bool_)) or not float(window).is_integer() or int(window) < 3 \
            or int(window) % 2 == 0:
        raise InputError(f"The filter window must be an odd whole number of pixels, at least 3; got {window}.",
                         "Use 3, 5, 7 (the default), 9, ...")
    return int(window)


def _speckle_cu2(looks: float) -> float:
    """Cu**2 = 1 / L, the squared coefficient of variation of L-look intensity speckle (0 for L = inf)."""
    looks = float(looks)
    if not looks > 0:
        raise InputError(f"The equivalent number of looks must be positive; got {looks:g}.",
                         "Give the looks of the input (1 for single-look data).")
    return 0.0 if math.isinf(looks) else 1.0 / looks


def _amplitude_array(amplitude) -> np.ndarray:
    arr = np.asarray(amplitude)
    if np.iscomplexobj(arr):
        raise InputError("The SAR image holds complex values (single-look complex data); the speckle filters "
                         "need amplitude.", _COMPLEX_HINT)
    if arr.ndim != 2:
        raise InputError(f"The SAR amplitude must be a 2-D image; got an array of shape {arr.shape}.")
    return arr.astype(np.float64)


def _check_not_negative(amp: np.ndarray, what: str = "SAR image") -> None:
    with np.errstate(invalid="ignore"):
        negative = amp < 0
    if negative.any():
        raise InputError(f"The {what} has {int(negative.sum())} negative value(s) (down to "
                         f"{float(np.nanmin(amp)):g}); the speckle filters take linear amplitude (>= 0).",
                         "Convert dB to amplitude first (A = 10^(dB / 20)); give amplitude, not the real or "
                         "imaginary part of complex data.")


def refined_lee_geometry(window: int) -> tuple[int, int, np.ndarray]:
    """(sub-window size, sub-window step, the 8 directional masks (8, n, n) uint8) of a refined Lee window.

    Three sub-windows of size ``s`` at steps ``t`` cover the window (``s + 2 t = n``): for Lee's 7 x 7
    window 3 x 3 sub-windows at steps of 2; other sizes take ``t = round((n - 1) / 3)``.  Mask order
    (rows r, columns c of the window, centre h): 0 left (c <= h), 1 right (c >= h), 2 top (r <= h),
    3 bottom (r >= h), 4 lower-left (r >= c), 5 upper-right (r <= c), 6 upper-left (r + c <= n - 1),
    7 lower-right (r + c >= n - 1); each includes the centre line.
    """
    n = _check_window(window)
    step = max(1, int(round((n - 1) / 3)))
    sub = n - 2 * step
    h = n // 2
    r, c = np.mgrid[0:n, 0:n]
    masks = np.stack([c <= h, c >= h, r <= h, r >= h, r >= c, r <= c, r + c <= n - 1, r + c >= n - 1])
    return sub, step, masks.astype(np.uint8)


# ---------------------------------------------------------------------------------------
# numba kernels (rows row_lo..row_hi of an intensity image, NaN = no data)
# ---------------------------------------------------------------------------------------
@jit()
def _mmse(value, mean, var, cu2):
    """Lee's MMSE estimate of one pixel from the statistics of its window."""
    if cu2 == 0.0:
        return value  # no speckle: the weight is 1
    if var <= 0.0:
        return mean
    k = (var - mean * mean * cu2) / (1.0 + cu2) / var
    if k <= 0.0:
        return mean
    if k >= 1.0:
        return value
    return mean + k * (value - mean)


@jit(parallel=True)
def _lee_kernel(intensity, row_lo, row_hi, n, cu2, out):
    height, width = intensity.shape
    h = n // 2
    for r in prange(row_lo, row_hi):
        i0, i1 = max(r - h, 0), min(r + h + 1, height)
        for c in range(width):
            v = intensity[r, c]
            if not v == v:
                out[r - row_lo, c] = np.nan
                continue
            j0, j1 = max(c - h, 0), min(c + h + 1, width)
            s = 0.0
            k = 0
            for i in range(i0, i1):
                for j in range(j0, j1):
                    x = intensity[i, j]
                    if x == x:
                        s += x
                        k += 1
            m = s / k
            q = 0.0
            for i in range(i0, i1):
                for j in range(j0, j1):
                    x = intensity[i, j]
                    if x == x:
                        d = x - m
                        q += d * d
            out[r - row_lo, c] = _mmse(v, m, q / k, cu2)


@jit(parallel=True)
def _refined_lee_kernel(intensity, row_lo, row_hi, masks, sub, step, cu2, out):
    height, width = intensity.shape
    n = masks.shape[1]
    h = n // 2
    for r in prange(row_lo, row_hi):
        means = np.empty(9)
        for c in range(width):
            v = intensity[r, c]
            if not v == v:
                out[r - row_lo, c] = np.nan
                continue
            # the 3 x 3 sub-window means (a sub-window without data takes the centre's mean)
            for a in range(3):
                for b in range(3):
                    s = 0.0
                    k = 0
                    for i in range(max(r - h + a * step, 0), min(r - h + a * step + sub, height)):
                        for j in range(max(c - h + b * step, 0), min(c - h + b * step + sub, width)):
                            x = intensity[i, j]
                            if x == x:
                                s += x
                                k += 1
                    means[3 * a + b] = s / k if k > 0 else np.nan
            centre = means[4]
            for q in range(9):
                if not means[q] == means[q]:
                    means[q] = centre
            d = _direction(means[0], means[1], means[2], means[3], means[4], means[5], means[6], means[7],
                           means[8])
            i0, i1 = max(r - h, 0), min(r + h + 1, height)
            j0, j1 = max(c - h, 0), min(c + h + 1, width)
            s = 0.0
            k = 0
            for i in range(i0, i1):
                for j in range(j0, j1):
                    x = intensity[i, j]
                    if x == x and masks[d, i - r + h, j - c + h]:
                        s += x
                        k += 1
            m = s / k
            q2 = 0.0
            for i in range(i0, i1):
                for j in range(j0, j1):
                    x = intensity[i, j]
                    if x == x and masks[d, i - r + h, j - c + h]:
                        e = x - m
                        q2 += e * e
            out[r - row_lo, c] = _mmse(v, m, q2 / k, cu2)


@jit()
def _direction(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """The directional mask (0..7, see :func:`refined_lee_geometry`) from the 3 x 3 sub-window means."""
    g0 = abs((m02 + m12 + m22) - (m00 + m10 + m20))  # left-right gradient: a vertical edge
    g1 = abs((m00 + m01 + m02) - (m20 + m21 + m22))  # top-bottom gradient: a horizontal edge
    g2 = abs((m01 + m02 + m12) - (m10 + m20 + m21))  # lower-left to upper-right: an edge along r = c
    g3 = abs((m00 + m01 + m10) - (m12 + m21 + m22))  # upper-left to lower-right: an edge along r + c = n - 1
    best = 0
    g = g0
    if g1 > g:
        best, g = 1, g1
    if g2 > g:
        best, g = 2, g2
    if g3 > g:
        best = 3
    if best == 0:
        return 0 if abs(m10 - m11) <= abs(m12 - m11) else 1
    if best == 1:
        return 2 if abs(m01 - m11) <= abs(m21 - m11) else 3
    if best == 2:
        return 4 if abs(m20 - m11) <= abs(m02 - m11) else 5
    return 6 if abs(m00 - m11) <= abs(m22 - m11) else 7


# ---------------------------------------------------------------------------------------
# the same arithmetic in numpy (without numba; the tests' reference for the kernels)
# ---------------------------------------------------------------------------------------
def _padded(intensity, h):
    return np.pad(np.asarray(intensity, np.float64), h, mode="constant", constant_values=np.nan)


def _masked_stats(pad, row_lo, row_hi, width, n, weight):
    """Two-pass mean and variance over the n x n window of rows row_lo..row_hi; weight(i, j) -> bool array."""
    s = np.zeros((row_hi - row_lo, width))
    k = np.zeros((row_hi - row_lo, width))
    use = {}
    for i in range(n):
        for j in range(n):
            x = pad[row_lo + i:row_hi + i, j:j + width]
            ok = (x == x) & weight(i, j)
            use[i, j] = ok
            s += np.where(ok, x, 0.0)
            k += ok
    with np.errstate(invalid="ignore", divide="ignore"):
        m = s / k
        q = np.zeros_like(s)
        for i in range(n):
            for j in range(n):
                x = pad[row_lo + i:row_hi + i, j:j + width]
                e = x - m
                q += np.where(use[i, j], e * e, 0.0)
        return m, q / k


def _mmse_numpy(value, mean, var, cu2):
    if cu2 == 0.0:
        return value.copy()
    with np.errstate(invalid="ignore", divide="ignore"):
        k = (var - mean * mean * cu2) / (1.0 + cu2) / var
        out = mean + k * (value - mean)
    out = np.where(k >= 1.0, value, out)
    out = np.where((k <= 0.0) | (var <= 0.0), mean, out)
    return np.where(np.isnan(value), np.nan, out)


def _lee_rows_numpy(intensity, row_lo, row_hi, n, cu2):
    height, width = intensity.shape
    pad = _padded(intensity, n // 2)
    m, var = _masked_stats(pad, row_lo, row_hi, width, n, lambda i, j: True)
    return _mmse_numpy(np.asarray(intensity, np.float64)[row_lo:row_hi], m, var, cu2)


def _refined_lee_rows_numpy(intensity, row_lo, row_hi, masks, sub, step, cu2):
    height, width = intensity.shape
    n = masks.shape[1]
    pad = _padded(intensity, n // 2)
    means = []
    with np.errstate(invalid="ignore", divide="ignore"):
        for a in range(3):
            for b in range(3):
                s = np.zeros((row_hi - row_lo, width))
                k = np.zeros((row_hi - row_lo, width))
                for i in range(sub):
                    for j in range(sub):
                        x = pad[row_lo + a * step + i:row_hi + a * step + i, b * step + j:b * step + j + width]
                        ok = x == x
                        s += np.where(ok, x, 0.0)
                        k += ok
                means.append(np.where(k > 0, s / k, np.nan))
    centre = means[4]
    m = [np.where(np.isnan(q), centre, q) for q in means]
    g = np.stack([np.abs((m[2] + m[5] + m[8]) - (m[0] + m[3] + m[6])),
                  np.abs((m[0] + m[1] + m[2]) - (m[6] + m[7] + m[8])),
                  np.abs((m[1] + m[2] + m[5]) - (m[3] + m[6] + m[7])),
                  np.abs((m[0] + m[1] + m[3]) - (m[5] + m[7] + m[8]))])
    best = np.argmax(g, axis=0)  # the first of equal gradients, as the kernel
    c = m[4]
    side = np.choose(best, [np.abs(m[3] - c) <= np.abs(m[5] - c), np.abs(m[1] - c) <= np.abs(m[7] - c),
                            np.abs(m[6] - c) <= np.abs(m[2] - c), np.abs(m[0] - c) <= np.abs(m[8] - c)])
    d = 2 * best + np.where(side, 0, 1)
    mean, var = _masked_stats(pad, row_lo, row_hi, width, n, lambda i, j: masks[:, i, j][d].astype(bool))
    return _mmse_numpy(np.asarray(intensity, np.float64)[row_lo:row_hi], mean, var, cu2)


# ---------------------------------------------------------------------------------------
# rows of the filters (kernel or numpy)
# ---------------------------------------------------------------------------------------
def _lee_rows(intensity, row_lo, row_hi, window, cu2, use_numba=HAVE_NUMBA):
    if not use_numba:
        return _lee_rows_numpy(intensity, row_lo, row_hi, window, cu2)
    out = np.empty((row_hi - row_lo, intensity.shape[1]))
    with PARALLEL_LOCK:
        _lee_kernel(np.ascontiguousarray(intensity, np.float64), int(row_lo), int(row_hi), int(window),
                    float(cu2), out)
    return out


def _refined_lee_rows(intensity, row_lo, row_hi, window, cu2, use_numba=HAVE_NUMBA):
    sub, step, masks = refined_lee_geometry(window)
    if not use_numba:
        return _refined_lee_rows_numpy(intensity, row_lo, row_hi, masks, sub, step, cu2)
    out = np.empty((row_hi - row_lo, intensity.shape[1]))
    with PARALLEL_LOCK:
        _refined_lee_kernel(np.ascontiguousarray(intensity, np.float64), int(row_lo), int(row_hi), masks,
                            int(sub), int(step), float(cu2), out)
    return out


def _strip_rows(height: int, width: int) -> int:
    """Rows per strip: a multiple of the ENL block side, about _STRIP_PIXELS pixels."""
    rows = max(ENL_BLOCK, (_STRIP_PIXELS // max(width, 1)) // ENL_BLOCK * ENL_BLOCK)
    return min(rows, max(height, 1))


def _local_filter(amplitude, window, looks, rows_fn, progress):
    amp = _amplitude_array(amplitude)
    _check_not_negative(amp)
    n = _check_window(window)
    cu2 = _speckle_cu2(looks)
    progress = ensure_progress(progress)
    intensity = np.where(np.isfinite(amp), amp * amp, np.nan)
    height, width = intensity.shape
    out = np.empty((height, width), np.float32)
    step = _strip_rows(height, width)
    for r0 in range(0, height, step):
        check_cancelled(progress)
        r1 = min(r0 + step, height)
        out[r0:r1] = np.sqrt(rows_fn(intensity, r0, r1, n, cu2))
        progress(r1 / height)
    return out


def despeckle_lee(amplitude: np.ndarray, window: int = 7, looks: float = 1.0, progress=None) -> np.ndarray:
    """Lee's (1980) MMSE filter on intensity (see the module); returns the filtered amplitude (float32).

    Args:
        amplitude: linear SAR amplitude (>= 0); NaN pixels are left out of the statistics and stay NaN.
        window: side of the square window (odd, >= 3, pixels).
        looks: equivalent number of looks of the input (intensity speckle Cu = 1 / sqrt(looks));
            ``inf``: no speckle, the image is returned unchanged.
        progress: a :class:`core.progress.Progress` (fraction done, cancel).
    """
    return _local_filter(amplitude, window, looks, _lee_rows, progress)


def despeckle_refined_lee(amplitude: np.ndarray, window: int = 7, looks: float = 1.0,
                          progress=None) -> np.ndarray:
    """Lee's (1981) refined filter (edge-aligned windows, see the module); returns amplitude (float32).

    Args: as :func:`despeckle_lee`; ``window`` 7 is Lee's (3 x 3 sub-windows of 3 x 3 pixels).
    """
    return _local_filter(amplitude, window, looks, _refined_lee_rows, progress)


def despeckle_nlmeans(amplitude: np.ndarray, strength: float = 1.0, patch: int = 7, search: int = 21,
                      looks: float = 1.0, log_range: tuple[float, float] | None = None) -> np.ndarray:
    """Non-local means on the log-amplitude; returns the filtered amplitude (float32).

    Averaging logarithms underestimates the mean: for L-look intensity
    E[ln I] = ln mu + psi(L) - ln L, so the result is rescaled by exp((ln L - psi(L)) / 2)
    to keep the mean intensity.

    Args:
        amplitude: SAR amplitude (linear), any non-negative floats; NaN allowed (kept).
        strength: filter strength relative to the speckle level of single-look data.
        patch, search: patch and search window sizes (odd, pixels).
        looks: equivalent number of looks of the input (for the mean correction).
        log_range: the range of ln(amplitude) mapped to the 16-bit levels OpenCV filters (default: the
            0.1 and 99.9 percentiles of the image; a strip of a larger image gives the whole image's).
    """
    from scipy.special import digamma

    try:
        import cv2
    except ImportError as err:  # pragma: no cover
        raise DependencyError("The nlmeans speckle filter needs OpenCV (the Python package cv2).",
                              "Install opencv-python-headless (sarstereo:checkinstallation shows the command), "
                              "or use the refined_lee or lee filter.") from err
    if patch % 2 == 0 or search % 2 == 0:
        raise InputError("The patch and search window sizes must be odd.")
    amp = np.asarray(amplitude, np.float64)
    valid = np.isfinite(amp) & (amp > 0)
    if not valid.any():
        raise InputError("The SAR image has no valid (positive) pixel to filter.")
    log = np.zeros_like(amp)
    log[valid] = np.log(amp[valid])
    lo, hi = np.percentile(log[valid], [0.1, 99.9]) if log_range is None else log_range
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


def _check_method(method: str) -> str:
    if method not in METHODS:
        raise InputError(f"Unknown speckle filter {method!r}.", f"Choose one of {', '.join(METHODS)}.")
    return method


def _check_strength(strength: float) -> float:
    if not float(strength) > 0:
        raise InputError(f"The non-local means strength must be positive; got {strength:g}.",
                         "1 is the speckle level of the given looks; larger smooths more.")
    return float(strength)


def _nlmeans_args(strength: float, looks: float) -> tuple[float, float]:
    """(strength relative to single-look speckle, looks) for :func:`despeckle_nlmeans` from a strength relative
    to the speckle of ``looks`` looks: the standard deviation of L-look log-amplitude speckle is
    sqrt(psi'(L)) / 2 (psi' the trigamma function), 0.64 for L = 1."""
    from scipy.special import polygamma

    looks = min(float(looks), 1e12)  # L = inf: no speckle, h ~ 0
    return _check_strength(strength) * math.sqrt(float(polygamma(1, looks)) / float(polygamma(1, 1.0))), looks


def despeckle(amplitude: np.ndarray, method: str = "refined_lee", window: int = 7, looks: float = 1.0,
              strength: float = 1.0, progress=None) -> np.ndarray:
    """Filter speckle with the named filter; returns amplitude (float32) of the input's shape.

    Args:
        amplitude: linear SAR amplitude (>= 0), NaN for no data.
        method: ``refined_lee`` (default), ``lee`` or ``nlmeans``.
        window: the Lee filters' window (odd, >= 3, px); for ``nlmeans`` the patch size, with a search
            window 3 times as large.
        looks: equivalent number of looks of the input.
        strength: ``nlmeans`` only: filter strength (1: the speckle level of ``looks``).
    Raises:
        InputError: an unknown method, a bad window, non-positive looks, negative or complex input.
    """
    _check_method(method)
    n = _check_window(window)
    _speckle_cu2(looks)
    if method == "lee":
        return despeckle_lee(amplitude, n, looks, progress)
    if method == "refined_lee":
        return despeckle_refined_lee(amplitude, n, looks, progress)
    amp = _amplitude_array(amplitude)
    _check_not_negative(amp)
    check_cancelled(progress)
    rel, nl_looks = _nlmeans_args(strength, looks)
    out = despeckle_nlmeans(amp, strength=rel, patch=n, search=3 * n, looks=nl_looks)
    ensure_progress(progress)(1.0)
    return out


# ---------------------------------------------------------------------------------------
# ENL of the most homogeneous block
# ---------------------------------------------------------------------------------------
def _block_stats(before: np.ndarray, after: np.ndarray, row0: int, size: tuple[int, int]):
    """Per complete, fully valid block of ``size`` (rows, cols) of two intensity strips starting at row ``row0``:
    (coefficient of variation before, ENL before, ENL after, block row, block col) arrays."""
    bh, bw = size
    nr, nc = before.shape[0] // bh, before.shape[1] // bw
    empty = np.zeros(0)
    if nr == 0 or nc == 0:
        return empty, empty, empty, empty.astype(int), empty.astype(int)

    def blocks(a):
        return a[:nr * bh, :nc * bw].reshape(nr, bh, nc, bw).transpose(0, 2, 1, 3).reshape(nr, nc, bh * bw)

    b, a = blocks(before), blocks(after)
    ok = np.isfinite(b).all(axis=2) & np.isfinite(a).all(axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        mb, vb = b.mean(axis=2), b.var(axis=2)
        ma, va = a.mean(axis=2), a.var(axis=2)
        ok &= (mb > 0) & (vb > 0)  # constant blocks (fill, no speckle) say nothing of the speckle
        cv = np.sqrt(vb) / mb
        enl_b = mb * mb / vb
        enl_a = np.where(va > 0, ma * ma / np.where(va > 0, va, 1.0), np.inf)
    rows, cols = np.nonzero(ok)
    return cv[ok], enl_b[ok], enl_a[ok], row0 + rows * bh, cols * bw


def _block_size(height: int, width: int) -> tuple[int, int]:
    return min(ENL_BLOCK, height), min(ENL_BLOCK, width)


def enl_of_most_homogeneous_block(before: np.ndarray, after: np.ndarray, size: int = ENL_BLOCK):
    """(ENL before, ENL after, (row, col) of the block) on the ``size`` x ``size`` block of the lowest
    coefficient of variation of the input intensity; (nan, nan, None) without a fully valid block.

    Both arguments are amplitudes of the same shape.  The block is one of a grid from (0, 0); the choice of
    the least varying block biases the ENL before up a little (by about two standard deviations of the
    estimate, ~0.25 for single-look data and 32 x 32 blocks).
    """
    b = np.asarray(before, np.float64) ** 2
    a = np.asarray(after, np.float64) ** 2
    cv, enl_b, enl_a, rows, cols = _block_stats(b, a, 0, (min(size, b.shape[0]), min(size, b.shape[1])))
    if cv.size == 0:
        return float("nan"), float("nan"), None
    i = int(np.argmin(cv))
    return float(enl_b[i]), float(enl_a[i]), (int(rows[i]), int(cols[i]))


# ---------------------------------------------------------------------------------------
# rasters
# ---------------------------------------------------------------------------------------
@dataclass
class DespeckleResult:
    """What :func:`despeckle_raster` wrote and measured."""

    path: Path
    method: str
    window: int
    looks: float
    size: tuple[int, int]  #: (width, height), px
    valid_pixels: int
    #: ENL of the input and the output intensity on the most homogeneous block (nan: no such block)
    enl_before: float
    enl_after: float
    #: (col_off, row_off, width, height) of that block, px
    enl_block: tuple[int, int, int, int] | None
    rpc_copied: bool
    georeferencing: str  #: "gcps", "geotransform" or "none"


def _read_strip(band, width, row0, rows, nodata):
    raw = band.ReadAsArray(0, int(row0), int(width), int(rows))
    if raw is None:
        raise InputError(f"GDAL could not read rows {row0}..{row0 + rows} of the SAR image.",
                         "Check that the file is complete and readable.")
    amp = raw.astype(np.float64)
    if nodata is not None:
        amp[raw == nodata] = np.nan
    return amp


def _nlmeans_log_range(band, width, height, nodata):
    """The 0.1 and 99.9 percentiles of ln(amplitude) on a decimated read (<= 1024 px a side)."""
    f = max(1, int(math.ceil(max(width, height) / 1024)))
    bw, bh = max(1, width // f), max(1, height // f)
    raw = band.ReadAsArray(0, 0, width, height, buf_xsize=bw, buf_ysize=bh)
    amp = raw.astype(np.float64)
    if nodata is not None:
        amp[raw == nodata] = np.nan
    ok = np.isfinite(amp) & (amp > 0)
    if not ok.any():
        return None
    return tuple(float(v) for v in np.percentile(np.log(amp[ok]), [0.1, 99.9]))


def _output_nodata(nodata):
    """The output's no-data value: the input's where float32 holds it exactly, else NaN."""
    if nodata is None or not np.isfinite(nodata) or float(np.float32(nodata)) != float(nodata):
        return float("nan")
    return float(nodata)


def despeckle_raster(source: str | os.PathLike, destination: str | os.PathLike, band: int = 1,
                     method: str = "refined_lee", window: int = 7, looks: float = 1.0, strength: float = 1.0,
                     progress=None) -> DespeckleResult:
    """Filter one band of a SAR amplitude raster into a float32 GeoTIFF of the same geometry (atomic).

    The output has the input's size, its GCPs and GCP projection (if any), else its geotransform and
    projection (if any), its default-domain metadata (plus ``SARSTEREO_DESPECKLE`` saying what was done)
    and its RPC metadata domain, string for string: the RPC is stored in the GeoTIFF's PAM sidecar
    (``<name>.tif.aux.xml``), as GDAL's RPC tag would round the coefficients to 15 digits and drop the
    validity bounds.  No-data is the input's (where float32 holds it) or NaN; no-data pixels are left out of
    the filters and stay no-data.  The raster is read and filtered in strips (bounded memory).

    Raises:
        InputError: unreadable raster, missing band, complex (SLC) pixels, negative values, a raster without
            valid pixels, bad parameters.
        OutputError: ``destination`` not a .tif, or not writable.
        Cancelled: the progress was cancelled (nothing is left behind).
    """
    from osgeo import gdal

    from ..io.outputs import atomic_output
    from ..io.raster import open_raster

    _check_method(method)
    n = _check_window(window)
    cu2 = _speckle_cu2(looks)
    if method == "nlmeans":
        _check_strength(strength)
    final = Path(destination).absolute()
    if final.suffix.lower() not in (".tif", ".tiff"):
        raise OutputError(f"The despeckled image is written as a GeoTIFF; {final.name} does not end in .tif.",
                          "Name the output .tif.")
    progress = ensure_progress(progress)
    ds = open_raster(source, "SAR image")
    name = Path(str(source)).name
    if not 1 <= int(band) <= ds.RasterCount:
        raise InputError(f"The SAR image {name} has {ds.RasterCount} band(s); band {band} does not exist.",
                         "Choose a band from 1 to the number of bands.")
    src_band = ds.GetRasterBand(int(band))
    if gdal.DataTypeIsComplex(src_band.DataType):
        raise InputError(f"The SAR image {name} holds complex pixels ({gdal.GetDataTypeName(src_band.DataType)}):"
                         f" single-look complex (SLC) data, whose speckle filters need amplitude.", _COMPLEX_HINT)
    width, height = int(ds.RasterXSize), int(ds.RasterYSize)
    nodata = src_band.GetNoDataValue()
    out_nodata = _output_nodata(nodata)
    rpc_md = dict(ds.GetMetadata("RPC") or {})
    gcps, gcp_wkt = ds.GetGCPs() or (), ds.GetGCPProjection() or ""
    geotransform, wkt = ds.GetGeoTransform(can_return_null=True), ds.GetProjection() or ""
    metadata = dict(ds.GetMetadata() or {})
    description = f"{method}, window {n} px, {looks:g} look(s)" + (
        f", strength {strength:g}" if method == "nlmeans" else "")
    metadata["SARSTEREO_DESPECKLE"] = f"{description}; from {name} band {band}"

    halo = n // 2 if method != "nlmeans" else n // 2 + (3 * n) // 2
    log_range = _nlmeans_log_range(src_band, width, height, nodata) if method == "nlmeans" else None
    step = _strip_rows(height, width)
    size = _block_size(height, width)
    stats = []
    valid = 0
    options = ["COMPRESS=DEFLATE", "PREDICTOR=3", "TILED=YES", "BIGTIFF=IF_SAFER"]
    with atomic_output(final) as tmp:
        out = gdal.GetDriverByName("GTiff").Create(str(tmp), width, height, 1, gdal.GDT_Float32, options)
        if out is None:
            raise OutputError(f"GDAL could not create {final}.", "Check the free disk space and the folder.")
        if gcps:
            out.SetGCPs(gcps, gcp_wkt)
        elif geotransform is not None:
            out.SetGeoTransform(geotransform)
            if wkt:
                out.SetProjection(wkt)
        out.SetMetadata(metadata)
        dst_band = out.GetRasterBand(1)
        dst_band.SetNoDataValue(out_nodata)
        dst_band.SetDescription(f"despeckled amplitude ({description})")
        for r0 in range(0, height, step):
            check_cancelled(progress)
            r1 = min(r0 + step, height)
            b0, b1 = max(r0 - halo, 0), min(r1 + halo, height)
            amp = _read_strip(src_band, width, b0, b1 - b0, nodata)
            _check_not_negative(amp, f"SAR image {name}")
            inner = amp[r0 - b0:r1 - b0]
            ok = np.isfinite(inner)
            valid += int(ok.sum())
            if not ok.any():
                filtered = np.full(inner.shape, np.nan)
            elif method == "nlmeans":
                nl_ok = np.isfinite(amp) & (amp > 0)
                rel, nl_looks = _nlmeans_args(strength, looks)
                filtered = inner.copy() if not nl_ok.any() else despeckle_nlmeans(
                    amp, strength=rel, patch=n, search=3 * n, looks=nl_looks,
                    log_range=log_range)[r0 - b0:r1 - b0].astype(np.float64)
            else:
                rows_fn = _lee_rows if method == "lee" else _refined_lee_rows
                intensity = amp * amp
                filtered = np.sqrt(rows_fn(intensity, r0 - b0, r1 - b0, n, cu2))
            stats.append(_block_stats(inner * inner, filtered * filtered, r0, size))
            block = filtered.astype(np.float32)
            if not math.isnan(out_nodata):
                block[~np.isfinite(block)] = out_nodata
            dst_band.WriteArray(block, 0, r0)
            progress(0.98 * r1 / height)
        if valid == 0:
            raise InputError(f"The SAR image {name} has no valid pixel in band {band}: every pixel is no-data"
                             f"{f' ({nodata:g})' if nodata is not None else ''} or NaN.",
                             "Give a raster with data, or check its no-data value.")
        if out.FlushCache() not in (None, 0):
            raise OutputError(f"GDAL could not write {final.name}.", "Check the free disk space.")
        out = dst_band = None
        rpc_copied = _copy_rpc(tmp, rpc_md) if rpc_md else False
        check_cancelled(progress)
    progress(1.0)
    cv = np.concatenate([s[0] for s in stats]) if stats else np.zeros(0)
    if cv.size:
        i = int(np.argmin(cv))
        enl_b = float(np.concatenate([s[1] for s in stats])[i])
        enl_a = float(np.concatenate([s[2] for s in stats])[i])
        row = int(np.concatenate([s[3] for s in stats])[i])
        col = int(np.concatenate([s[4] for s in stats])[i])
        block_box = (col, row, size[1], size[0])
    else:
        enl_b = enl_a = float("nan")
        block_box = None
    return DespeckleResult(final, method, n, float(looks), (width, height), valid, enl_b, enl_a, block_box,
                           rpc_copied, "gcps" if gcps else ("geotransform" if geotransform is not None else "none"))


def _copy_rpc(path: Path, rpc_md: dict) -> bool:
    """Give the written GeoTIFF the RPC metadata ``rpc_md`` (in its PAM sidecar; the RPC tag where PAM is off)."""
    from osgeo import gdal

    ro = gdal.Open(str(path))
    ro.SetMetadata(rpc_md, "RPC")
    ro = None
    back = dict(gdal.Open(str(path)).GetMetadata("RPC") or {})
    if back == rpc_md:
        return True
    upd = gdal.Open(str(path), gdal.GA_Update)  # GDAL_PAM_ENABLED=NO: the TIFF tag (15 significant digits)
    upd.SetMetadata(rpc_md, "RPC")
    upd = None
    back = dict(gdal.Open(str(path)).GetMetadata("RPC") or {})
    keys = [k for k in rpc_md if k.endswith(("_OFF", "_SCALE", "_COEFF"))]
    try:
        same = all(np.allclose(np.array(back[k].split(), float), np.array(rpc_md[k].split(), float),
                               rtol=1e-14, atol=0) for k in keys)
    except (KeyError, ValueError):
        same = False
    if not same:
        raise OutputError("The RPC of the despeckled image could not be written.",
                          "This is a bug: please report it with the input's gdalinfo.")
    return True
