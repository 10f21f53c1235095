"""Suggest the conjugate of a reference (SAR) pixel in the target (optical) image.

The tie-point tool calls :func:`suggest_conjugate` when the user clicks a pixel of the
reference image.  The search follows the epipolar curve of that pixel (paper, "Epipolarity
Constraint for SAR-Optical Image Matching"): the pixel is localised with the reference model
at heights h_min..h_max and projected with the target model.  The target model may still
carry the bias the block adjustment is to remove, so the search also covers a band of
``margin_px`` target pixels on either side of the curve.

How a candidate is scored:

1. The local map reference pixel -> ground at height h -> target pixel is affine,
   ``q = p(h) + A (x - c)`` around the clicked pixel c: p(h) is the curve (exact: one
   localisation and projection per height, two vertices per target pixel), A the Jacobian,
   fitted to a 3 x 3 grid of exact points spanning the window at the middle height (how far
   the Jacobians of h_min and h_max would move the window's corners is reported as
   ``Suggestion.affine_change_px``: 0.007 px on the simulated SAR-optical pair).
2. The target is resampled ONCE into the reference geometry over the whole band (bilinear,
   after an anti-aliasing blur where the target is the finer image):
   ``R(x) = target(p(h_mid) + A (x - c))``, so rotation and scale differences between the
   sensors are absorbed.  A candidate is an integer shift s of the reference window in R,
   i.e. the target point ``p(h_mid) + A s``: every shift whose target point lies on the curve
   (between h_min and h_max) or within ``margin_px`` of it.
3. Similarity of the reference window and each shifted window of R:

   * ``"mi"``: mutual information (nats) of the joint histogram of rank-equalised values
     (``bins`` levels; first-order Parzen window: each pair is spread over the four nearest
     bins); invariant to any monotonic radiometric relation.  The reference is smoothed by a
     Gaussian of ``ref_smooth`` px first (single-look speckle).
   * ``"cfog"``: NCC of dense descriptors of oriented gradients (CFOG-like, after Ye et al.
     2019): |directional derivative| in ``n_orient`` unsigned orientations (contrast reversal
     between SAR and optical does not matter), smoothed in space and across orientations,
     normalised per pixel; the reference is taken in log (multiplicative speckle becomes
     additive).
   * ``"mi+cfog"``: the mean of both surfaces in robust z-scores (median, MAD).

4. The best allowed shift is refined to sub-pixel: the score is evaluated half a pixel on
   either side along each lattice axis, then a quarter of a pixel on either side of the new
   estimate (the target resampled afresh each time), with a parabola per axis each time; the
   shift stays within half a pixel of the best candidate.  Its target point is the
   suggestion; its foot on the curve gives the height h and the signed across-curve offset.

Images are numpy arrays in their own pixel geometry (GDAL convention: element (i, j) covers
columns j..j+1, rows i..i+1; its centre is (j + 0.5, i + 0.5)).  For big images pass a
sub-image and its offset (``ref_offset=(col_off, row_off)``: element (0, 0) is the full
image's pixel (col_off, row_off)), or a reader ``read(col_off, row_off, width, height) ->
array`` that returns that window of the full image (GDAL's ``band.ReadAsArray`` has this
signature); then only the windows needed are read.  Pixel coordinates in and out are always
the full images' (those of the sensor models).

Limits (measured on the simulator's scenes with ``benchmarks/bench_conjugate.py``): the window
is mapped at ONE height, so only the part of the scene at that height lines up.  Around a roof
corner the ground dominates a 41 px window (and in the SAR image the roof lies over ground in
layover): the best match is the ground's, 15 m below the roof in the median, tens of pixels
along the curve, and the roof corner is usually not even a local maximum of the score.  On open
ground (single-look speckle) about half of the suggestions lie within 2 px of the truth (``"mi"``:
55 % on the default scene), and the across-curve offset of the good ones estimates the target's
bias.  ``distinctness`` tells how clear the peak is; ``peaks`` lists the alternatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from .._jit import PARALLEL_LOCK
from ..errors import InputError, InsufficientDataError, NoOverlapError, ValidityError
from ..progress import check_cancelled, ensure_progress
from ..sensor import check_height_range, model_name, transfer
from . import _conjugate_kernels as _kernels

__all__ = ["METHODS", "Peak", "ScoreSurface", "Suggestion", "cfog_descriptor", "suggest_conjugate"]

#: the similarity measures of :func:`suggest_conjugate`
METHODS = ("mi", "cfog", "mi+cfog")
#: heights of the coarse curve (first pass); the curve is then resampled to two vertices per target pixel
_COARSE_HEIGHTS = 33
_MAX_HEIGHTS = 4001
#: most candidates one call scores (a band this large means a height range far wider than a scene's)
_MAX_CANDIDATES = 200_000
#: fraction of a window's pixels that must be valid (not NaN, inside the target) for a candidate to count
_MIN_VALID_FRACTION = 0.6
#: lattice pixels around a peak within which no other peak is counted (second best, runner-up peaks)
_PEAK_EXCLUSION = 2.5
#: runner-up peaks reported
_N_PEAKS = 5
#: sample spacings (reference px) of the successive sub-pixel parabolas
_SUBPIXEL_SPACINGS = (0.5, 0.25)
#: CFOG settings: Gaussian (px) before the gradients of the reference / target, of the channels; norm floor
_CFOG_PRE_REF = 1.0
_CFOG_PRE_TGT = 1.0
_CFOG_SIGMA = 1.5
_CFOG_EPS = 0.05
#: pixels around the resampled target and the reference window for the descriptors' filters
_PAD = int(math.ceil(3.0 * max(_CFOG_SIGMA, _CFOG_PRE_REF))) + 2


@dataclass
class ScoreSurface:
    """The scores of every candidate scored (1-D arrays, one element per candidate).

    Attributes:
        shift_col, shift_row: the candidate's shift in the reference lattice (px).
        col, row: its target pixel (full image, GDAL convention).
        h: height (m) of its foot on the epipolar curve.
        across_px: its signed distance from the curve (target px).
        score: the method's score (NaN: too few valid pixels).
        allowed: True inside the search band (the others are neighbours scored for the sub-pixel fit).
    """

    shift_col: np.ndarray
    shift_row: np.ndarray
    col: np.ndarray
    row: np.ndarray
    h: np.ndarray
    across_px: np.ndarray
    score: np.ndarray
    allowed: np.ndarray


@dataclass
class Peak:
    """A local maximum of the score surface (integer lattice position, not refined)."""

    col: float
    row: float
    h: float
    across_px: float
    score: float


@dataclass
class Suggestion:
    """The suggested conjugate of a reference pixel.

    Attributes:
        col, row: target pixel (full image, GDAL convention: pixel centres at +0.5).
        h: height (m) at which the suggestion's foot lies on the epipolar curve.
        across_px: signed distance (target px) of the suggestion from the curve, positive towards the
            normal (-d_row, d_col) of the curve's direction (d_col, d_row) of increasing height; with a
            biased target model it estimates the bias across the curve.
        score: similarity at the suggestion (``"mi"``: nats; ``"cfog"``: NCC in [-1, 1]; ``"mi+cfog"``:
            mean robust z-score), higher is better.
        second_score: the score of the second-best peak (local maximum of the surface, farther than 2.5 lattice
            pixels from a better one; NaN if there is none).
        ratio: second_score / score (where score > 0): near 1 means an ambiguous match.
        distinctness: (score - second_score) / (score - median score), in [0, 1]: 0 means another peak as
            good, 1 a unique peak.
        method: the similarity measure used.
        ref_col, ref_row: the reference pixel asked for.
        n_candidates: candidates scored inside the band.
        refined: whether the sub-pixel parabola was applied along both lattice axes.
        scores: every measure's score at the best candidate (``"mi+cfog"`` gives both).
        peaks: the best local maxima of the surface (at most 5, none within 2.5 lattice pixels of a better one),
            best first: the first is the suggestion's candidate before refinement, the others are alternatives.
        affine: (2, 3) the local map reference pixel -> target pixel at the middle height
            (``[A | p(h_mid) - A c]``).
        affine_change_px: how far (target px) the window's corners move when the Jacobian of h_min or
            h_max replaces that of the middle height (the approximation of step 2).
        curve_col, curve_row, curve_h: the epipolar curve searched (vertices inside the models' validity).
        surface: all candidates' scores (None where ``keep_surface`` is False).
    """

    col: float
    row: float
    h: float
    across_px: float
    score: float
    second_score: float
    ratio: float
    distinctness: float
    method: str
    ref_col: float
    ref_row: float
    n_candidates: int
    refined: bool
    scores: dict = field(default_factory=dict)
    peaks: list = field(default_factory=list)
    affine: np.ndarray | None = None
    affine_change_px: float = 0.0
    curve_col: np.ndarray | None = None
    curve_row: np.ndarray | None = None
    curve_h: np.ndarray | None = None
    surface: ScoreSurface | None = None


# -- image access ----------------------------------------------------------------------------------
class _Image:
    """An image given as an array with its offset, or as a window reader of the full image."""

    def __init__(self, image, offset, size, role: str):
        self.role = role
        self.size = tuple(int(v) for v in size) if size is not None else None
        if callable(image) and not isinstance(image, np.ndarray):
            if self.size is None:
                raise InputError(f"The size of the {role} image is unknown: a window reader needs it.",
                                 f"Pass {'ref' if role == 'reference' else 'tgt'}_size=(width, height), or a "
                                 "model that knows its image's size.")
            self.reader, self.array = image, None
            self.col_off = self.row_off = 0
            return
        arr = np.asarray(image)
        if arr.ndim != 2:
            raise InputError(f"The {role} image must be a 2-D array (one band), not of shape {arr.shape}.")
        if arr.size == 0:
            raise InputError(f"The {role} image is empty.")
        if not (np.issubdtype(arr.dtype, np.number) and not np.iscomplexobj(arr)):
            raise InputError(f"The {role} image must hold real numbers, not {arr.dtype}.")
        self.reader, self.array = None, arr
        try:
            self.col_off, self.row_off = (int(v) for v in offset)
        except (TypeError, ValueError) as exc:
            raise InputError(f"The {role} offset must be two integers (col_off, row_off), not {offset!r}.") from exc

    @property
    def is_sub_image(self) -> bool:
        return self.array is not None and (self.size is None or self.bounds() != (0, 0) + self.size)

    def bounds(self) -> tuple[int, int, int, int]:
        """(col0, row0, col1, row1) of what can be read, full-image pixel indices (ends exclusive)."""
        if self.array is not None:
            return (self.col_off, self.row_off, self.col_off + self.array.shape[1],
                    self.row_off + self.array.shape[0])
        return 0, 0, self.size[0], self.size[1]

    def read(self, col0: int, row0: int, col1: int, row1: int) -> tuple[np.ndarray, int, int]:
        """The window [col0, col1) x [row0, row1) clipped to what exists: (float64 array, col_off, row_off)."""
        b = self.bounds()
        c0, r0 = max(col0, b[0]), max(row0, b[1])
        c1, r1 = min(col1, b[2]), min(row1, b[3])
        if c1 <= c0 or r1 <= r0:
            return np.full((0, 0), np.nan), c0, r0
        if self.array is not None:
            sub = self.array[r0 - self.row_off:r1 - self.row_off, c0 - self.col_off:c1 - self.col_off]
        else:
            sub = np.asarray(self.reader(int(c0), int(r0), int(c1 - c0), int(r1 - r0)))
            if sub.shape != (r1 - r0, c1 - c0):
                raise InputError(f"The {self.role} image reader returned an array of shape {sub.shape} for a "
                                 f"window of {c1 - c0} x {r1 - r0} px.")
        return np.asarray(sub, np.float64), c0, r0


# -- descriptors -----------------------------------------------------------------------------------
def _smooth_nan(img: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian smoothing that ignores NaN (normalised convolution); NaN stays NaN."""
    if sigma <= 0:
        return img
    ok = np.isfinite(img)
    if ok.all():
        return ndimage.gaussian_filter(img, sigma, mode="nearest")
    num = ndimage.gaussian_filter(np.where(ok, img, 0.0), sigma, mode="nearest")
    den = ndimage.gaussian_filter(ok.astype(np.float64), sigma, mode="nearest")
    with np.errstate(invalid="ignore", divide="ignore"):
        out = num / den
    out[~ok] = np.nan
    return out


def _log(img: np.ndarray) -> np.ndarray:
    """log of an amplitude image, floored at 1e-6 of its largest value (zeros of no-data borders)."""
    top = np.nanmax(np.abs(img)) if np.isfinite(img).any() else 1.0
    with np.errstate(invalid="ignore"):
        return np.log(np.maximum(img, 1e-6 * top + 1e-30))


def _cfog_channels(img: np.ndarray, n_orient: int, pre_sigma: float, sigma: float):
    """The smoothed orientation channels (unnormalised) and the NaN mask of an image."""
    img = np.asarray(img, np.float64)
    bad = ~np.isfinite(img)
    filled = np.where(bad, np.nanmean(img) if not bad.all() else 0.0, img) if bad.any() else img
    sm = ndimage.gaussian_filter(filled, pre_sigma, mode="nearest") if pre_sigma > 0 else filled
    gy, gx = np.gradient(sm)
    theta = np.arange(n_orient) * (math.pi / n_orient)
    ch = np.abs(np.cos(theta)[:, None, None] * gx + np.sin(theta)[:, None, None] * gy)
    if sigma > 0:
        ch = ndimage.gaussian_filter(ch, (0.0, sigma, sigma), mode="nearest")
    ch = 0.5 * ch + 0.25 * (np.roll(ch, 1, axis=0) + np.roll(ch, -1, axis=0))
    return ch, bad


def _cfog_normalise(ch: np.ndarray, bad: np.ndarray, floor: float) -> np.ndarray:
    ch = ch / (np.sqrt(np.sum(ch * ch, axis=0)) + floor)
    if bad.any():
        ch[:, ndimage.binary_dilation(bad, iterations=2)] = np.nan
    return ch


def cfog_descriptor(img: np.ndarray, n_orient: int = 9, pre_sigma: float = 1.0, sigma: float = 1.5,
                    eps: float = 0.05, floor: float | None = None) -> np.ndarray:
    """Dense descriptor of oriented gradients (CFOG-like) of an image: (n_orient, rows, cols).

    Gradients (central differences after a Gaussian of ``pre_sigma`` px) are projected on
    ``n_orient`` unsigned orientations k * pi / n_orient (absolute values: contrast reversal
    does not matter), smoothed by a Gaussian of ``sigma`` px and by [1, 2, 1] / 4 across
    neighbouring orientations (circular), then divided per pixel by their L2 norm plus a floor,
    ``eps`` times the median norm unless ``floor`` is given (flat areas stay small instead of
    amplifying noise).  NaN pixels (and their neighbours) give NaN descriptors.
    """
    ch, bad = _cfog_channels(img, n_orient, pre_sigma, sigma)
    if floor is None:
        floor = _cfog_floor(ch, bad, eps)
    return _cfog_normalise(ch, bad, floor)


def _cfog_floor(ch: np.ndarray, bad: np.ndarray, eps: float) -> float:
    norm = np.sqrt(np.sum(ch * ch, axis=0))
    good = norm[~bad] if (~bad).any() else norm
    return eps * float(np.median(good)) + 1e-12


class _RankQuantiser:
    """Continuous bin coordinates in [0, bins - 1] by rank among reference values (ties share their mean
    rank); NaN -> -1.  New values are placed by linear interpolation between the reference values."""

    def __init__(self, values: np.ndarray, bins: int):
        self.bins = bins
        ok = np.isfinite(values)
        v = _snap(values[ok])
        self.levels, inverse, counts = np.unique(v, return_inverse=True, return_counts=True)
        ends = np.cumsum(counts)
        mean_rank = ends - 0.5 * (counts + 1)  # mean of the ranks start..end-1 of each run
        self.coords = mean_rank * ((bins - 1) / max(v.size - 1, 1))
        self._fitted = np.full(values.shape, -1.0)
        self._fitted[ok] = self.coords[inverse.ravel()]

    @property
    def fitted(self) -> np.ndarray:
        return self._fitted

    def __call__(self, values: np.ndarray) -> np.ndarray:
        out = np.full(values.shape, -1.0)
        ok = np.isfinite(values)
        if self.levels.size == 1:
            out[ok] = self.coords[0]
        elif ok.any():
            out[ok] = np.interp(_snap(values[ok], self.levels), self.levels, self.coords)
        return out


def _is_constant(v: np.ndarray) -> bool:
    """True where finite values differ by no more than round-off (1e-12 of their magnitude)."""
    return v.size == 0 or float(np.ptp(v)) <= 1e-12 * max(float(np.max(np.abs(v))), 1e-300)


def _snap(v: np.ndarray, like: np.ndarray | None = None) -> np.ndarray:
    """Values rounded to 1e-9 of their range (of ``like``'s range where given), so that round-off (a blur of a
    constant area) does not make distinct ranks; values that are constant up to round-off become one value."""
    ref = v if like is None else like
    if ref.size == 0:
        return v
    if _is_constant(ref):
        return np.full(v.shape, float(ref.flat[0])) if like is None else v
    step = 1e-9 * float(np.ptp(ref))
    return np.round(v / step) * step


def _robust_stats(s: np.ndarray) -> tuple[float, float]:
    ok = np.isfinite(s)
    if not ok.any():
        return 0.0, 1.0
    med = float(np.median(s[ok]))
    mad = 1.4826 * float(np.median(np.abs(s[ok] - med)))
    if not mad > 0:
        mad = float(np.std(s[ok])) or 1.0
    return med, mad


# -- geometry --------------------------------------------------------------------------------------
def _curve(ref_model, tgt_model, col, row, heights):
    """Target pixels of the reference pixel (col, row) at the heights; NaN where a model cannot answer."""
    return transfer(ref_model, tgt_model, col, row, np.asarray(heights, np.float64))


def _local_affine(ref_model, tgt_model, col, row, h, half):
    """The Jacobian (2, 2) of the map reference pixel -> target pixel at height h, fitted to a 3 x 3 grid
    spanning the window; None where the models cannot answer there."""
    d = np.array([-half, 0.0, half])
    dc, dr = (v.ravel() for v in np.meshgrid(d, d))
    hh = np.full(dc.shape, float(h))
    lon, lat = ref_model.localise(col + dc, row + dr, hh, on_failure="nan")
    lon, lat = np.asarray(lon, np.float64), np.asarray(lat, np.float64)
    if not (np.all(np.isfinite(lon)) and np.all(np.isfinite(lat))):
        return None
    tc, tr = tgt_model.project(lon, lat, hh)
    design = np.column_stack([dc, dr, np.ones_like(dc)])
    coef, *_ = np.linalg.lstsq(design, np.column_stack([tc, tr]), rcond=None)
    if not np.all(np.isfinite(coef)):
        return None
    return coef[:2].T.copy()  # [[dcol/dx, dcol/dy], [drow/dx, drow/dy]]


class _Band:
    """The curve in its chord frame (along a, monotonic; across b), for locating target points on it."""

    def __init__(self, tc, tr, heights):
        self.origin = np.array([tc[0], tr[0]])
        chord = np.array([tc[-1] - tc[0], tr[-1] - tr[0]])
        self.degenerate = float(np.hypot(*chord)) < 0.5
        self.e = chord / np.hypot(*chord) if not self.degenerate else np.array([1.0, 0.0])
        self.n = np.array([-self.e[1], self.e[0]])
        a, b = self._frame(tc, tr)
        if self.degenerate:
            self.a, self.b, self.h = a[:1], b[:1], np.array([float(np.median(heights))])
        else:
            keep = np.r_[True, np.diff(np.maximum.accumulate(a)) > 0]
            self.a, self.b, self.h = a[keep], b[keep], np.asarray(heights)[keep]

    def _frame(self, qc, qr):
        dc, dr = np.asarray(qc) - self.origin[0], np.asarray(qr) - self.origin[1]
        return dc * self.e[0] + dr * self.e[1], dc * self.n[0] + dr * self.n[1]

    def locate(self, qc, qr):
        """(h, across_px, along_ok) of target points: the height of their foot on the curve, their signed
        distance from it, and whether the foot lies between the curve's ends (half a pixel of slack)."""
        a, b = self._frame(qc, qr)
        if self.degenerate:
            return np.full(np.shape(a), self.h[0]), np.hypot(a - self.a[0], b - self.b[0]), np.ones(np.shape(a), bool)
        across = b - np.interp(a, self.a, self.b)
        along_ok = (a >= self.a[0] - 0.5) & (a <= self.a[-1] + 0.5)
        return np.interp(a, self.a, self.h), across, along_ok


# -- scoring ---------------------------------------------------------------------------------------
class _Scorer:
    """The reference window's data and the target, resampled into the reference geometry on demand."""

    def __init__(self, method, ref_patch, wi0, wj0, window, tgt_patch, tgt_off, p_mid, jac, click, win_origin,
                 bins, n_orient, log_reference, ref_smooth):
        self.method, self.window, self.bins, self.n_orient = method, window, bins, n_orient
        self.tgt_patch, self.tgt_off = tgt_patch, tgt_off
        self.p_mid, self.jac, self.click, self.win_origin = p_mid, jac, click, win_origin
        self.min_valid = int(math.ceil(_MIN_VALID_FRACTION * window * window))
        sl = (slice(wi0, wi0 + window), slice(wj0, wj0 + window))
        if method in ("mi", "mi+cfog"):
            self.ref_mi = (_smooth_nan(ref_patch, ref_smooth) if ref_smooth > 0 else ref_patch)[sl]
        if method in ("cfog", "mi+cfog"):
            rp = _log(ref_patch) if log_reference else ref_patch
            self.ref_desc = np.ascontiguousarray(
                cfog_descriptor(rp, n_orient, _CFOG_PRE_REF, _CFOG_SIGMA, _CFOG_EPS)[:, sl[0], sl[1]])
        self.stats = {}

    def sample(self, x0: float, y0: float, nx: int, ny: int) -> np.ndarray:
        """The target at the reference-frame pixel centres (x0 + j + 0.5, y0 + i + 0.5), i < ny, j < nx."""
        gx, gy = np.meshgrid(x0 + np.arange(nx) + 0.5 - self.click[0], y0 + np.arange(ny) + 0.5 - self.click[1])
        mc = self.p_mid[0] + self.jac[0, 0] * gx + self.jac[0, 1] * gy
        mr = self.p_mid[1] + self.jac[1, 0] * gx + self.jac[1, 1] * gy
        return ndimage.map_coordinates(self.tgt_patch, [mr - 0.5 - self.tgt_off[1], mc - 0.5 - self.tgt_off[0]],
                                       order=1, mode="constant", cval=np.nan, prefilter=False)

    def prepare(self, x0: int, y0: int, nx: int, ny: int, covered: np.ndarray) -> None:
        """Resample the target over the lattice box and set up the measures' target side; ``covered`` marks the
        elements some scored window covers (the histogram equalisation and the descriptor's floor use those)."""
        rect = self.sample(x0, y0, nx, ny)
        used = covered & np.isfinite(rect)
        if not used.any():
            raise InsufficientDataError("The search band holds no target data (only NaN or outside the image).",
                                        "The curve runs outside the target image or over its no-data areas.")
        if self.method in ("mi", "mi+cfog"):
            self.quant = _RankQuantiser(np.where(used, rect, np.nan), self.bins)
            self.ref_q = np.ascontiguousarray(_RankQuantiser(self.ref_mi, self.bins).fitted)
            self.rect_q = np.ascontiguousarray(self.quant(np.where(covered, rect, np.nan)))
        if self.method in ("cfog", "mi+cfog"):
            if _is_constant(rect[used]):
                raise InsufficientDataError("The target image is constant along the search band: it has no gradients "
                                            "to match.", "Check the target image, or use the method \"mi\".")
            ch, bad = _cfog_channels(rect, self.n_orient, _CFOG_PRE_TGT, _CFOG_SIGMA)
            self.floor = _cfog_floor(ch, bad | ~covered, _CFOG_EPS)
            self.rect_desc = np.ascontiguousarray(_cfog_normalise(ch, bad, self.floor))

    def grid_scores(self, top: np.ndarray, left: np.ndarray) -> dict:
        """Every measure's scores of the windows at (top, left) of the resampled target."""
        shape = self.rect_q.shape if hasattr(self, "rect_q") else self.rect_desc.shape[1:]
        if top.size and (top.min() < 0 or left.min() < 0 or top.max() + self.window > shape[0]
                         or left.max() + self.window > shape[1]):  # the kernels do not check their indices
            raise RuntimeError("A candidate window leaves the resampled target array.")
        out = {}
        if self.method in ("mi", "mi+cfog"):
            s = np.empty(top.size)
            with PARALLEL_LOCK:
                _kernels.mi_scores(self.ref_q, self.rect_q, top, left, int(self.bins), self.min_valid, s)
            out["mi"] = s
        if self.method in ("cfog", "mi+cfog"):
            s = np.empty(top.size)
            with PARALLEL_LOCK:
                _kernels.ncc_scores(self.ref_desc, self.rect_desc, top, left, self.min_valid, s)
            out["cfog"] = s
        if self.method == "mi+cfog":
            self.stats = {k: _robust_stats(v) for k, v in out.items()}
        return out

    def combine(self, surfaces: dict) -> np.ndarray:
        if self.method != "mi+cfog":
            return surfaces[self.method]
        return 0.5 * sum((surfaces[k] - self.stats[k][0]) / self.stats[k][1] for k in ("mi", "cfog"))

    def score_at(self, su: float, sv: float) -> float:
        """The combined score of the window shifted by (su, sv) reference px (sub-pixel: resampled afresh)."""
        w, pad = self.window, _PAD
        x0, y0 = self.win_origin[0] + su - pad, self.win_origin[1] + sv - pad
        patch = self.sample(x0, y0, w + 2 * pad, w + 2 * pad)
        out = {}
        if self.method in ("mi", "mi+cfog"):
            q = np.ascontiguousarray(self.quant(patch[pad:pad + w, pad:pad + w]))
            out["mi"] = np.array([_kernels.mi_one(self.ref_q, q, 0, 0, int(self.bins), self.min_valid)])
        if self.method in ("cfog", "mi+cfog"):
            ch, bad = _cfog_channels(patch, self.n_orient, _CFOG_PRE_TGT, _CFOG_SIGMA)
            d = np.ascontiguousarray(_cfog_normalise(ch, bad, self.floor)[:, pad:pad + w, pad:pad + w])
            out["cfog"] = np.array([_kernels.ncc_one(self.ref_desc, d, 0, 0, self.min_valid)])
        return float(self.combine(out)[0])


def _parabola(fm: float, f0: float, fp: float) -> float | None:
    """Vertex offset in [-1, 1] (units of the spacing) of the parabola through (-1, fm), (0, f0), (1, fp);
    None where the three do not make a peak."""
    if not (math.isfinite(fm) and math.isfinite(f0) and math.isfinite(fp)):
        return None
    curv = fm - 2.0 * f0 + fp
    if curv >= 0.0:
        return None
    return float(min(1.0, max(-1.0, 0.5 * (fm - fp) / curv)))


def _check_inputs(ref_col, ref_row, h_min, h_max, window, margin_px, method, bins, n_orient, ref_smooth):
    for name, v in (("ref_col", ref_col), ("ref_row", ref_row), ("h_min", h_min), ("h_max", h_max),
                    ("margin_px", margin_px), ("ref_smooth", ref_smooth)):
        if isinstance(v, bool) or not (isinstance(v, (int, float, np.integer, np.floating)) and math.isfinite(v)):
            raise InputError(f"{name} must be a finite number, not {v!r}.")
    if not h_max > h_min:
        raise InputError(f"The height range {h_min:g}..{h_max:g} m is empty.", "Give h_min < h_max.")
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 7 or window % 2 == 0:
        raise InputError(f"The window must be an odd number of pixels, at least 7, not {window!r}.")
    if margin_px < 0:
        raise InputError(f"The margin across the epipolar curve must not be negative ({margin_px:g} px).")
    if method not in METHODS:
        raise InputError(f"Unknown similarity method {method!r}.", f"Use one of {', '.join(METHODS)}.")
    if not isinstance(bins, (int, np.integer)) or not 4 <= bins <= 256:
        raise InputError(f"The number of histogram bins must be an integer in 4..256, not {bins!r}.")
    if not isinstance(n_orient, (int, np.integer)) or not 2 <= n_orient <= 36:
        raise InputError(f"The number of orientations must be an integer in 2..36, not {n_orient!r}.")
    if ref_smooth < 0:
        raise InputError(f"The reference smoothing must not be negative ({ref_smooth:g} px).")


# -- the search ------------------------------------------------------------------------------------
def suggest_conjugate(ref_image, tgt_image, ref_model, tgt_model, ref_col: float, ref_row: float,
                      h_min: float, h_max: float, *, window: int = 41, margin_px: float = 6.0, method: str = "mi",
                      progress=None, ref_offset=(0, 0), tgt_offset=(0, 0), ref_size=None, tgt_size=None,
                      bins: int = 16, n_orient: int = 9, ref_smooth: float = 1.0, log_reference: bool = True,
                      log_target: bool = False, check_heights: bool = True,
                      keep_surface: bool = True) -> Suggestion:
    """Suggest the target pixel conjugate to the reference pixel (ref_col, ref_row); see the module's text.

    Args:
        ref_image, tgt_image: 2-D arrays (any real dtype; NaN = no data) of the reference (SAR amplitude)
            and target (optical) images, whole or a part (see ``ref_offset``), or readers
            ``read(col_off, row_off, width, height) -> array`` of the full images.
        ref_model, tgt_model: sensor models (:class:`core.sensor.SensorModel`); the target's may be biased.
        ref_col, ref_row: the clicked reference pixel (full image, GDAL convention).
        h_min, h_max: heights (m, ellipsoidal) the epipolar curve spans.
        window: side (px, odd) of the reference window.
        margin_px: how far (target px) on either side of the curve to search.
        method: ``"mi"``, ``"cfog"`` or ``"mi+cfog"``.
        progress: a :class:`core.progress.Progress` (fractions and cancellation).
        ref_offset, tgt_offset: (col_off, row_off) of an array's element (0, 0) in its full image.
        ref_size, tgt_size: (width, height) of the full images where the models do not know them (an RPC
            read without its raster); needed with a reader, and to keep the candidates inside the image.
        bins: histogram levels of the mutual information.
        n_orient: orientations of the gradient descriptor.
        ref_smooth: Gaussian (px) applied to the reference before the mutual information (speckle).
        log_reference, log_target: take the log of that image before its gradients (SAR amplitude: yes).
        check_heights: refuse heights outside the models' height ranges.
        keep_surface: return every candidate's score in ``Suggestion.surface``.

    Raises:
        InputError: malformed arguments.
        ValidityError: the reference pixel lies outside its image or too close to the border (of the
            image, or of the sub-image given) for the window; heights outside a model's validity; a pixel
            the models cannot carry into the target at any height.
        NoOverlapError: the epipolar curve, with its band, does not reach the target image (or sub-image).
        InsufficientDataError: the reference window is NaN (or mostly) or constant; no candidate window
            has enough valid target pixels.
        Cancelled: the progress object was cancelled.
    """
    _check_inputs(ref_col, ref_row, h_min, h_max, window, margin_px, method, bins, n_orient, ref_smooth)
    ref_col, ref_row, h_min, h_max = float(ref_col), float(ref_row), float(h_min), float(h_max)
    window, margin_px, half = int(window), float(margin_px), int(window) // 2
    progress = ensure_progress(progress)
    if check_heights:
        check_height_range(ref_model, h_min, h_max, "reference")
        check_height_range(tgt_model, h_min, h_max, "target")
    ref = _Image(ref_image, ref_offset, ref_size if ref_size is not None else ref_model.image_size, "reference")
    tgt = _Image(tgt_image, tgt_offset, tgt_size if tgt_size is not None else tgt_model.image_size, "target")
    where = f"({ref_col:.2f}, {ref_row:.2f})"

    # the reference window: the pixels around the clicked one, none interpolated
    jc, ic = math.floor(ref_col), math.floor(ref_row)
    if ref.size is not None and not (0 <= ref_col <= ref.size[0] and 0 <= ref_row <= ref.size[1]):
        raise ValidityError(f"The reference pixel {where} lies outside the reference image ({ref.size[0]} x "
                            f"{ref.size[1]} px).", "Click inside the image.")
    b = ref.bounds()
    if jc - half < b[0] or ic - half < b[1] or jc + half >= b[2] or ic + half >= b[3]:
        what = "sub-image given" if ref.is_sub_image else "image"
        raise ValidityError(
            f"The reference pixel {where} lies too close to the border of the reference {what} (columns "
            f"{b[0]}..{b[2]}, rows {b[1]}..{b[3]}) for a window of {window} x {window} px.",
            "Click at least half a window away from the border, or choose a smaller window"
            + (", or pass a larger sub-image." if ref.is_sub_image else "."))
    ref_patch, pc0, pr0 = ref.read(jc - half - _PAD, ic - half - _PAD, jc + half + 1 + _PAD, ic + half + 1 + _PAD)
    wi0, wj0 = ic - half - pr0, jc - half - pc0
    ref_win = ref_patch[wi0:wi0 + window, wj0:wj0 + window]
    ok_ref = np.isfinite(ref_win)
    if not ok_ref.any():
        raise InsufficientDataError(f"The reference window around {where} holds no data (only NaN).",
                                    "Click where the image has data.")
    if ok_ref.sum() < _MIN_VALID_FRACTION * ref_win.size:
        raise InsufficientDataError(f"The reference window around {where} holds data in only {ok_ref.mean():.0%} "
                                    "of its pixels.", "Click farther from the image's no-data areas.")
    if _is_constant(ref_win[ok_ref]):
        raise InsufficientDataError(f"The reference window around {where} is constant: it has no texture to match.",
                                    "Click on a structure (an edge, a corner), or choose a larger window.")
    progress(0.05)
    check_cancelled(progress)

    # the epipolar curve: coarse, then two vertices per target pixel
    heights = np.linspace(h_min, h_max, _COARSE_HEIGHTS)
    tc, tr = _curve(ref_model, tgt_model, ref_col, ref_row, heights)
    good = np.isfinite(tc) & np.isfinite(tr)
    if not good.any():
        raise ValidityError(f"The reference pixel {where} cannot be carried into the target image (localised "
                            f"with {model_name(ref_model)}, projected with {model_name(tgt_model)}) at any height "
                            f"in {h_min:g}..{h_max:g} m.", "Check the models and the height range.")
    length = float(np.sum(np.hypot(np.diff(tc[good]), np.diff(tr[good]))))
    n_dense = int(min(_MAX_HEIGHTS, max(_COARSE_HEIGHTS, math.ceil(2.0 * length) + 1)))
    if n_dense > _COARSE_HEIGHTS:
        heights = np.linspace(h_min, h_max, n_dense)
        tc, tr = _curve(ref_model, tgt_model, ref_col, ref_row, heights)
        good = np.isfinite(tc) & np.isfinite(tr)
    heights, tc, tr = heights[good], tc[good], tr[good]
    k_mid = int(np.argmin(np.abs(heights - 0.5 * (h_min + h_max))))
    h_mid = float(heights[k_mid])
    p_mid = np.array([tc[k_mid], tr[k_mid]])
    jac = _local_affine(ref_model, tgt_model, ref_col, ref_row, h_mid, half)
    if jac is None or not abs(np.linalg.det(jac)) > 1e-9:
        raise ValidityError(f"The map of the reference window around {where} into the target image at {h_mid:.1f} m "
                            "is degenerate or cannot be computed.", "Check the models.")
    corners = np.array([[-half, half, -half, half], [-half, -half, half, half]], float)
    change = 0.0
    for h_end in (heights[0], heights[-1]):
        j_end = _local_affine(ref_model, tgt_model, ref_col, ref_row, float(h_end), half)
        if j_end is not None:
            change = max(change, float(np.max(np.hypot(*((j_end - jac) @ corners)))))
    jac_inv = np.linalg.inv(jac)
    band = _Band(tc, tr, heights)
    progress(0.15)
    check_cancelled(progress)

    # candidate shifts: the lattice box around the band, mapped into the target
    e, nrm, m = band.e, band.n, margin_px
    band_c = np.r_[tc + m * nrm[0], tc - m * nrm[0], tc[0] - m * e[0], tc[-1] + m * e[0]]
    band_r = np.r_[tr + m * nrm[1], tr - m * nrm[1], tr[0] - m * e[1], tr[-1] + m * e[1]]
    s_band = jac_inv @ np.vstack([band_c - p_mid[0], band_r - p_mid[1]])
    su0, sv0 = (math.floor(v) - 1 for v in s_band.min(axis=1))
    su1, sv1 = (math.ceil(v) + 1 for v in s_band.max(axis=1))
    n_box = (su1 - su0 + 1) * (sv1 - sv0 + 1)
    if n_box > _MAX_CANDIDATES:
        raise InputError(f"The search band holds {n_box} candidates, too many for one click.",
                         "Narrow the height range or the margin.")
    su, sv = np.meshgrid(np.arange(su0, su1 + 1), np.arange(sv0, sv1 + 1))
    qc = p_mid[0] + jac[0, 0] * su + jac[0, 1] * sv
    qr = p_mid[1] + jac[1, 0] * su + jac[1, 1] * sv
    h_q, across, along_ok = band.locate(qc, qr)
    allowed = along_ok & (np.abs(across) <= margin_px + 1e-9)
    tb = tgt.bounds()
    inside = (qc >= tb[0]) & (qc <= tb[2]) & (qr >= tb[1]) & (qr <= tb[3])
    if tgt.size is not None:
        inside &= (qc >= 0) & (qc <= tgt.size[0]) & (qr >= 0) & (qr <= tgt.size[1])
    allowed &= inside
    if not allowed.any():
        raise NoOverlapError(
            f"The epipolar curve of {where} over {h_min:g}..{h_max:g} m, with its band of ±{margin_px:g} px, does "
            f"not reach the target {'sub-image given' if tgt.is_sub_image else 'image'} (columns {tb[0]}..{tb[2]}, "
            f"rows {tb[1]}..{tb[3]}): it runs from ({tc[0]:.1f}, {tr[0]:.1f}) to ({tc[-1]:.1f}, {tr[-1]:.1f}).",
            "Check the height range, the target model and that the two images show the same area.")
    scored = ndimage.binary_dilation(allowed)  # the band and its 4-neighbours, for the sub-pixel fit
    iv, iu = np.nonzero(scored)

    # the target, resampled into the reference geometry over every scored window (plus a pad)
    x0, y0 = jc - half + su0 - _PAD, ic - half + sv0 - _PAD  # reference-frame pixel of the array's (0, 0)
    nx, ny = (su1 - su0) + window + 2 * _PAD, (sv1 - sv0) + window + 2 * _PAD
    scale = float(np.linalg.svd(jac, compute_uv=False)[0])  # target px per reference px, at most
    blur = 0.45 * math.sqrt(scale * scale - 1.0) if scale > 1.2 else 0.0
    grow = int(math.ceil(3 * blur)) + 2
    cx = np.array([x0, x0 + nx, x0, x0 + nx]) - ref_col
    cy = np.array([y0, y0, y0 + ny, y0 + ny]) - ref_row
    mc, mr = p_mid[0] + jac[0, 0] * cx + jac[0, 1] * cy, p_mid[1] + jac[1, 0] * cx + jac[1, 1] * cy
    tgt_patch, tc0, tr0 = tgt.read(math.floor(mc.min()) - grow, math.floor(mr.min()) - grow,
                                   math.ceil(mc.max()) + grow + 1, math.ceil(mr.max()) + grow + 1)
    if tgt_patch.size == 0:
        raise NoOverlapError(f"The search band of {where} does not reach the target image's data.")
    if log_target:
        tgt_patch = _log(tgt_patch)
    if blur > 0:
        tgt_patch = _smooth_nan(tgt_patch, blur)
    scorer = _Scorer(method, ref_patch, wi0, wj0, window, tgt_patch, (tc0, tr0), p_mid, jac, (ref_col, ref_row),
                     (jc - half, ic - half), int(bins), int(n_orient), log_reference, float(ref_smooth))
    covered = np.zeros((ny, nx), bool)
    covered[iv + _PAD, iu + _PAD] = True  # top-left corners of the scored windows, then every element they cover
    covered = ndimage.maximum_filter(covered, size=window, origin=window // 2)
    scorer.prepare(x0, y0, nx, ny, covered)
    progress(0.35)
    check_cancelled(progress)
    top = (iv + _PAD).astype(np.int64)
    left = (iu + _PAD).astype(np.int64)
    surfaces = scorer.grid_scores(top, left)
    score = scorer.combine(surfaces)
    progress(0.85)
    check_cancelled(progress)

    # the best allowed candidate, the runner-up peaks, the sub-pixel refinement
    grid = np.full(su.shape, np.nan)
    grid[iv, iu] = score
    in_band = allowed[iv, iu] & np.isfinite(score)
    if not in_band.any():
        raise InsufficientDataError(
            f"No candidate window along the epipolar curve of {where} has data in {_MIN_VALID_FRACTION:.0%} of its "
            "pixels in the target image.", "The curve runs outside the target image or over its no-data areas.")
    cand = np.nonzero(in_band)[0]
    best = int(cand[np.argmax(score[cand])])
    bi, bj = int(iv[best]), int(iu[best])
    f0 = float(grid[bi, bj])
    # local maxima of the band's surface (3 x 3), best first, none within _PEAK_EXCLUSION of a better one
    band_grid = np.where(allowed & np.isfinite(grid), grid, -np.inf)
    local = cand[band_grid[iv[cand], iu[cand]] >= ndimage.maximum_filter(band_grid, size=3)[iv[cand], iu[cand]]]
    maxima = []
    for k in local[np.argsort(-score[local], kind="stable")]:
        if all(math.hypot(iu[k] - iu[m], iv[k] - iv[m]) > _PEAK_EXCLUSION for m in maxima):
            maxima.append(int(k))
    if best not in maxima:  # a tie broken the other way
        maxima.insert(0, best)
    second = float(score[maxima[1]]) if len(maxima) > 1 else float("nan")
    med = float(np.median(score[cand]))
    ratio = second / f0 if f0 > 0 and math.isfinite(second) else float("nan")
    distinct = (f0 - second) / (f0 - med) if f0 > med and math.isfinite(second) else (1.0 if f0 > med else 0.0)
    peaks = [Peak(col=float(qc[iv[k], iu[k]]), row=float(qr[iv[k], iu[k]]), h=float(h_q[iv[k], iu[k]]),
                  across_px=float(across[iv[k], iu[k]]), score=float(score[k])) for k in maxima[:_N_PEAKS]]

    s_best = np.array([su[bi, bj], sv[bi, bj]], float)
    s_int = s_best.copy()
    refined = True
    for spacing in _SUBPIXEL_SPACINGS:  # parabolas through ever closer samples around the current estimate
        for axis in (0, 1):
            f_c = f0 if np.array_equal(s_best, s_int) else scorer.score_at(*s_best)
            step = np.eye(2)[axis] * spacing
            o = _parabola(scorer.score_at(*(s_best - step)), f_c, scorer.score_at(*(s_best + step)))
            if o is None:
                refined = False
                continue
            s_best[axis] = min(s_int[axis] + 0.5, max(s_int[axis] - 0.5, s_best[axis] + spacing * o))
    q_best = p_mid + jac @ s_best
    h_best, across_best, _ = band.locate(np.array([q_best[0]]), np.array([q_best[1]]))
    surface = None
    if keep_surface:
        surface = ScoreSurface(shift_col=su[iv, iu], shift_row=sv[iv, iu], col=qc[iv, iu], row=qr[iv, iu],
                               h=h_q[iv, iu], across_px=across[iv, iu], score=score, allowed=allowed[iv, iu])
    progress(1.0)
    return Suggestion(
        col=float(q_best[0]), row=float(q_best[1]), h=float(h_best[0]), across_px=float(across_best[0]),
        score=f0, second_score=second, ratio=float(ratio),
        distinctness=float(min(1.0, max(0.0, distinct))), method=method, ref_col=ref_col, ref_row=ref_row,
        n_candidates=int(cand.size), refined=refined, scores={k: float(v[best]) for k, v in surfaces.items()},
        peaks=peaks, affine=np.column_stack([jac, p_mid - jac @ np.array([ref_col, ref_row])]),
        affine_change_px=change, curve_col=tc, curve_row=tr, curve_h=heights, surface=surface)
