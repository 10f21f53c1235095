"""One interface for every sensor model, and what the algorithms ask of two of them.

Four models implement :class:`SensorModel`: the RPC (:class:`core.rpc.model.Rpc`),
the rigorous range-Doppler SAR model (:class:`core.sar.geometry.SarGeometry`), SICD Volume 3's
projection (:class:`core.sar.sicd_model.SicdModel`) and the simulator's pushbroom camera
(:class:`core.simulation.pushbroom.PushbroomCamera`).
Epipolar curves, the block adjustment and matching take any of them, so tests can
swap an RPC for the rigorous model it was fitted to.

The two verbs, vectorised over broadcastable numpy arrays:

* ``project(lon, lat, h) -> (col, row)``: ground (degrees WGS84, ellipsoidal metres)
  to GDAL pixel coordinates.  It never fails; points outside the image get
  coordinates outside it, points outside the model's validity volume get what the
  model extrapolates -- ask :meth:`SensorModel.ground_valid` and :func:`in_image`.
* ``localise(col, row, h, on_failure="raise") -> (lon, lat)``: image to ground at
  given heights.  It refuses what it cannot answer honestly: a pixel that is not a
  number (:class:`~.errors.InputError`), a pixel outside the image by more than
  :data:`IMAGE_MARGIN` of its size, a height outside :attr:`SensorModel.height_range`
  or a ground point outside the model's validity volume
  (:class:`~.errors.ValidityError`), a solve that does not converge
  (:class:`~.errors.ConvergenceError`).  ``on_failure="nan"`` returns NaN for those
  points instead of raising.

The validity volume of each model:

* RPC: heights HEIGHT_OFF ± HEIGHT_SCALE (exactly: an RPC says nothing beyond the
  heights it was fitted over); ground within the RPC's validity bounds (MIN_LONG ...
  where the file has them, else LONG_OFF ± LONG_SCALE, LAT_OFF ± LAT_SCALE), widened
  by :data:`GROUND_MARGIN` of the scales; image ``[0, width] x [0, height]`` where the
  raster's size is known (crop RPCs have normalised image coordinates far outside
  [-1, 1], so the offsets and scales do not say where the image is).
* rigorous SAR and pushbroom models: heights :data:`EARTH_HEIGHTS` (the physics
  holds anywhere on Earth), the image's extent.
"""

from __future__ import annotations

from enum import IntEnum
from typing import Protocol, runtime_checkable

import numpy as np

from .errors import ConvergenceError, InputError, NoOverlapError, ValidityError

__all__ = [
    "EARTH_HEIGHTS",
    "GROUND_MARGIN",
    "IMAGE_MARGIN",
    "ON_FAILURE",
    "Failure",
    "SensorModel",
    "check_height_range",
    "check_on_failure",
    "common_height_range",
    "domain_note",
    "footprint_overlap",
    "in_image",
    "localise_on_dem",
    "model_name",
    "on_earth",
    "require_overlap",
    "screen_pixels",
    "settle_failures",
    "transfer",
]

#: what ``localise(..., on_failure=...)`` accepts
ON_FAILURE = ("raise", "nan")
#: how far (fraction of the image's width/height) a pixel may lie outside the image and still count as in it
IMAGE_MARGIN = 0.1
#: how far (fraction of LONG_SCALE/LAT_SCALE) a ground point may lie outside an RPC's bounds: the corners
#: of real RPCs' image domains, localised at their lowest and highest heights, reach 0.15 of LAT_SCALE beyond
#: LAT_OFF ± LAT_SCALE (WorldView-2 file of ../shared/data), so half a scale
GROUND_MARGIN = 0.5
#: heights (m, ellipsoidal) at which a rigorous model is used: the Earth's surface and a margin
EARTH_HEIGHTS = (-1000.0, 10000.0)
#: heights this close (m) outside a height range still count as inside (round-off of HEIGHT_OFF ± HEIGHT_SCALE)
_HEIGHT_SLACK_M = 1e-6


@runtime_checkable
class SensorModel(Protocol):
    """What every sensor model offers (see the module's text for the semantics)."""

    @property
    def image_size(self) -> tuple[int, int] | None:
        """(width, height) of the image in pixels, or None where unknown (an RPC read without its raster)."""

    @property
    def height_range(self) -> tuple[float, float]:
        """Heights (m, ellipsoidal) the model is valid for."""

    def project(self, lon, lat, h):
        """Ground -> image (col, row), GDAL pixel coordinates."""

    def localise(self, col, row, h, on_failure: str = "raise"):
        """Image (col, row) at heights h -> ground (lon, lat), degrees."""

    def ground_valid(self, lon, lat, h) -> np.ndarray:
        """True where a ground point lies inside the model's validity volume."""

    def localise_on_dem(self, col, row, dem, tol_m: float = 1e-3, max_iter: int = 60, on_failure: str = "raise"):
        """Image (col, row) -> the ground point (lon, lat, h) where its line of sight meets a DEM
        (:func:`localise_on_dem`, which every model's method calls)."""


class Failure(IntEnum):
    """Why a point has no answer (codes of :func:`screen_pixels` and :func:`settle_failures`)."""

    OK = 0
    NOT_A_NUMBER = 1
    OUTSIDE_IMAGE = 2
    OUTSIDE_HEIGHTS = 3
    OUTSIDE_GROUND = 4
    NO_CONVERGENCE = 5


def on_earth(lon, lat, h) -> np.ndarray:
    """The ground validity of a rigorous model: finite lon, lat and an Earth height (:data:`EARTH_HEIGHTS`);
    where a ground point lies in the image is for ``project`` and :func:`in_image` to say."""
    lon, lat, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (lon, lat, h)))
    with np.errstate(invalid="ignore"):
        return np.isfinite(lon) & np.isfinite(lat) & (h >= EARTH_HEIGHTS[0]) & (h <= EARTH_HEIGHTS[1])


def check_on_failure(on_failure: str) -> str:
    if on_failure not in ON_FAILURE:
        raise ValueError(f"on_failure must be one of {ON_FAILURE}, not {on_failure!r}")
    return on_failure


def model_name(model) -> str:
    """A short label of a model for messages ("the RPC of img_01.tif", "the SAR model of ...")."""
    source = getattr(model, "source", "") or getattr(model, "name", "")
    kind = {"Rpc": "RPC", "SarGeometry": "SAR model", "SicdModel": "SICD model",
            "PushbroomCamera": "pushbroom model"}.get(
        type(model).__name__, type(model).__name__)
    return f"the {kind} ({source})" if source else f"the {kind}"


def in_image(model_or_size, col, row, margin: float = IMAGE_MARGIN) -> np.ndarray:
    """True where (col, row) lies in the image, widened by ``margin`` of its size on every side.

    ``model_or_size`` is a sensor model or a (width, height) tuple; an unknown size
    (None) counts every finite point as inside.
    """
    size = model_or_size if isinstance(model_or_size, (tuple, list)) or model_or_size is None \
        else model_or_size.image_size
    col, row = np.broadcast_arrays(np.asarray(col, np.float64), np.asarray(row, np.float64))
    finite = np.isfinite(col) & np.isfinite(row)
    if size is None:
        return finite
    w, h = float(size[0]), float(size[1])
    mc, mr = margin * w, margin * h
    with np.errstate(invalid="ignore"):
        return finite & (col >= -mc) & (col <= w + mc) & (row >= -mr) & (row <= h + mr)


def _in_heights(height_range, h) -> np.ndarray:
    lo, hi = height_range
    with np.errstate(invalid="ignore"):
        return (h >= lo - _HEIGHT_SLACK_M) & (h <= hi + _HEIGHT_SLACK_M)


def screen_pixels(model, col, row, h) -> np.ndarray:
    """:class:`Failure` codes (int8, flattened) of localisation requests before solving them."""
    col, row, h = (np.asarray(v, np.float64).ravel() for v in np.broadcast_arrays(col, row, h))
    codes = np.zeros(col.size, np.int8)
    codes[~_in_heights(model.height_range, h)] = Failure.OUTSIDE_HEIGHTS
    codes[~in_image(model, col, row)] = Failure.OUTSIDE_IMAGE
    codes[~(np.isfinite(col) & np.isfinite(row) & np.isfinite(h))] = Failure.NOT_A_NUMBER
    return codes


def settle_failures(model, codes, col, row, h, lon, lat, on_failure: str, detail=None):
    """Apply ``on_failure`` to a localisation's results (flattened arrays; ``codes`` from :func:`screen_pixels`
    and the solve).  Returns lon, lat with NaN at failed points, or raises for the first failure.

    Args:
        detail: optional (n,) array of numbers worth quoting for a failed solve (reprojection error, px).
    """
    bad = codes != Failure.OK
    lon = np.where(bad, np.nan, lon)
    lat = np.where(bad, np.nan, lat)
    if not bad.any() or on_failure == "nan":
        return lon, lat
    name = model_name(model)
    n_bad, n = int(bad.sum()), int(codes.size)
    # the most telling failure first: a NaN input, then the validity checks, then convergence
    for code in (Failure.NOT_A_NUMBER, Failure.OUTSIDE_IMAGE, Failure.OUTSIDE_HEIGHTS, Failure.OUTSIDE_GROUND,
                 Failure.NO_CONVERGENCE):
        idx = np.nonzero(codes == code)[0]
        if idx.size:
            i = int(idx[0])
            break
    where = f"col {col[i]:.3f}, row {row[i]:.3f}, h {h[i]:.2f} m"

    def count(verb_one: str, verb_many: str) -> str:
        return f"the point {verb_one}" if n == 1 else f"{n_bad} of {n} points {verb_many}"

    if code == Failure.NOT_A_NUMBER:
        raise InputError(f"Cannot localise with {name}: {count('has', 'have')} a pixel or height that is not a "
                         f"number (first: {where}).", "Give numeric pixel coordinates and heights.")
    if code == Failure.OUTSIDE_IMAGE:
        w, hh = model.image_size
        raise ValidityError(f"Cannot localise with {name}: {count('lies', 'lie')} outside the image of {w} x {hh} px "
                            f"(first: {where}).", "Give pixels inside the image.")
    if code == Failure.OUTSIDE_HEIGHTS:
        lo, hi = model.height_range
        raise ValidityError(f"Cannot localise with {name}: {count('has', 'have')} a height outside its validity, "
                            f"{lo:g}..{hi:g} m (first: {where}).", "Give heights inside that range.")
    if code == Failure.OUTSIDE_GROUND:
        raise ValidityError(f"Cannot localise with {name}: {count('lands', 'land')} outside its ground validity "
                            f"(first: {where}).", "The pixel does not belong to the area the model describes.")
    extra = f"; reprojection error {detail[i]:.3g} px" if detail is not None else ""
    what = "the point" if n == 1 else f"{n_bad} of {n} points"
    raise ConvergenceError(f"Localisation with {name} did not converge for {what} (first: {where}{extra}).",
                           "The point is probably far outside the model's validity.")


def check_height_range(model, h_min: float, h_max: float, role: str = "") -> None:
    """Raise ValidityError when [h_min, h_max] leaves the model's height range."""
    lo, hi = model.height_range
    if h_min < lo - _HEIGHT_SLACK_M or h_max > hi + _HEIGHT_SLACK_M:
        who = f"the {role} image's model" if role else model_name(model)
        raise ValidityError(
            f"Heights {h_min:g}..{h_max:g} m lie outside the validity of {who}, {lo:g}..{hi:g} m"
            f"{' (HEIGHT_OFF ± HEIGHT_SCALE)' if type(model).__name__ == 'Rpc' else ''}.",
            "Choose heights inside it, or fit a new RPC over the heights you need.",
        )


def common_height_range(a, b, names: tuple[str, str] = ("source", "target")) -> tuple[float, float]:
    """The heights (m) both models are valid for.

    Raises:
        NoOverlapError: the two height ranges do not overlap.
    """
    (a_lo, a_hi), (b_lo, b_hi) = a.height_range, b.height_range
    lo, hi = max(a_lo, b_lo), min(a_hi, b_hi)
    if not hi > lo:
        raise NoOverlapError(
            f"The {names[0]} ({a_lo:g}..{a_hi:g} m) and {names[1]} ({b_lo:g}..{b_hi:g} m) models have no height "
            "in common: they cannot belong to one scene.", "Check that the two images show the same area.")
    return float(lo), float(hi)


def footprint_overlap(source, target, h_min: float, h_max: float, n: int = 21) -> float:
    """The fraction of a grid of source pixels (n x n, at h_min, the mid height and h_max) whose ground point
    projects into the target image: 0 where the images do not overlap over those heights."""
    if source.image_size is None:
        raise InputError(f"The size of the image of {model_name(source)} is unknown.",
                         "Read the sensor model from its raster.")
    w, h = source.image_size
    cc, rr = np.meshgrid(np.linspace(0.0, w, n), np.linspace(0.0, h, n))
    seen = []
    for height in (h_min, 0.5 * (h_min + h_max), h_max):
        hh = np.full(cc.shape, float(height))
        lon, lat = source.localise(cc, rr, hh, on_failure="nan")
        ok = np.isfinite(lon) & np.isfinite(lat)
        inside = np.zeros(cc.shape, bool)
        if ok.any():
            tc, tr = target.project(lon[ok], lat[ok], hh[ok])
            inside[ok] = in_image(target, tc, tr, margin=0.0) & target.ground_valid(lon[ok], lat[ok], hh[ok])
        seen.append(inside)
    return float(np.mean(seen))


def domain_note(model, role: str) -> str:
    """A sentence for an error message where ``model`` is an RPC normalised over a box inside its raster that
    covers under half of it (an RPC fitted over a window of a larger image, attached to the whole image): the
    box, and how to make the raster that window.  "" for other models, where the box covers the raster, or where
    it lies outside (a crop's RPC keeps the full scene's offsets)."""
    box = getattr(model, "domain_box", None)
    size = getattr(model, "image_size", None)
    if box is None or size is None or type(model).__name__ != "Rpc":
        return ""
    c0, r0, c1, r1 = box()
    w, h = size
    inside = max(0.0, min(c1, w) - max(c0, 0.0)) * max(0.0, min(r1, h) - max(r0, 0.0))
    if w <= 0 or h <= 0 or inside >= 0.5 * w * h or inside < 0.9 * (c1 - c0) * (r1 - r0):
        return ""  # the box covers the raster, or lies (mostly) outside it: a crop's RPC, as Pleiades crops have
    return (f" The {role} image's RPC is normalised over columns {c0:.0f}..{c1:.0f}, rows {r0:.0f}..{r1:.0f} "
            f"(SAMP_OFF ± SAMP_SCALE, LINE_OFF ± LINE_SCALE) of its {w} x {h} px raster: if it holds only there, "
            "use a raster of that window with the RPC in the window's grid (sarstereo:sarrpc with WINDOW writes "
            "one).")


def require_overlap(source, target, h_min: float, h_max: float, names: tuple[str, str] = ("source", "target"),
                    ) -> float:
    """:func:`footprint_overlap`, raising NoOverlapError where it is zero (naming an RPC's box where it covers
    only part of its raster, see :func:`domain_note`)."""
    fraction = footprint_overlap(source, target, h_min, h_max)
    if fraction <= 0.0:
        notes = domain_note(source, names[0]) + domain_note(target, names[1])
        raise NoOverlapError(
            f"The {names[0]} and {names[1]} images do not overlap over the heights {h_min:g}..{h_max:g} m: no "
            f"pixel of the {names[0]} image, localised at those heights, projects into the {names[1]} image."
            + notes, "Check that the two images (and their RPCs) show the same area.")
    return fraction


def transfer(source, target, col, row, h):
    """Source pixels at heights h -> target pixels (the epipolar chain: localise, then project), arrays
    broadcast against each other; NaN where the source cannot localise or the ground point lies outside the
    target model's validity."""
    col, row, h = (np.asarray(v, np.float64) for v in np.broadcast_arrays(col, row, h))
    shape = h.shape
    col, row, h = col.ravel(), row.ravel(), h.ravel()  # scalars too (0-d arrays take no masked assignment)
    lon, lat = source.localise(col, row, h, on_failure="nan")
    lon, lat = np.asarray(lon, np.float64), np.asarray(lat, np.float64)
    ok = np.isfinite(lon) & np.isfinite(lat)
    if ok.any():
        ok[ok] = np.asarray(target.ground_valid(lon[ok], lat[ok], h[ok]), bool)
    tc = np.full(h.shape, np.nan)
    tr = np.full(h.shape, np.nan)
    if ok.any():
        tc[ok], tr[ok] = target.project(lon[ok], lat[ok], h[ok])
    return tc.reshape(shape), tr.reshape(shape)


def curve_tangent(source, target, col, row, h, dh: float = 1.0):
    """``(tc, tr, uc, ur)``: the target pixels of source pixels at heights h (:func:`transfer`) and the tangent of
    their epipolar curves there, target px per metre of height (central differences over +- ``dh``)."""
    tc, tr = transfer(source, target, col, row, h)
    h = np.asarray(h, np.float64)
    cp, rp = transfer(source, target, col, row, h + dh)
    cm, rm = transfer(source, target, col, row, h - dh)
    return tc, tr, (cp - cm) / (2 * dh), (rp - rm) / (2 * dh)


def localise_on_dem(model, col, row, dem, tol_m: float = 1e-3, max_iter: int = 60, on_failure: str = "raise"):
    """Intersect the lines of sight of (col, row) with a DEM; returns lon, lat, h.

    The highest crossing of the line of sight with the surface is taken (the
    surface the sensor sees).  ``dem`` offers ``height(lon, lat)`` (ellipsoidal
    metres, NaN outside) and ``height_range`` (min, max); see
    :class:`core.io.dem.Dem`.
    """
    col, row = np.broadcast_arrays(np.asarray(col, np.float64), np.asarray(row, np.float64))
    shape = col.shape
    c, r = col.ravel(), row.ravel()
    if c.size == 0:
        empty = np.empty(shape)
        return empty, empty.copy(), empty.copy()
    h_lo, h_hi = dem.height_range
    rpc_lo, rpc_hi = model.height_range  # the ray is only known over the RPC's heights
    h_lo, h_hi = max(float(h_lo) - 1.0, rpc_lo), min(float(h_hi) + 1.0, rpc_hi)
    if not h_hi > h_lo:
        raise ValidityError(
            f"The DEM's heights {dem.height_range[0]:.1f}..{dem.height_range[1]:.1f} m lie outside the "
            f"validity of {model_name(model)}, {rpc_lo:g}..{rpc_hi:g} m.",
            "Use the DEM of the image's area, with its vertical datum stated.")
    # Sample the ray densely enough that no DEM cell is skipped.
    lon_a, lat_a = model.localise(c, r, np.full(c.size, h_lo), on_failure="nan")
    lon_b, lat_b = model.localise(c, r, np.full(c.size, h_hi), on_failure="nan")
    shifts = np.hypot(lon_a - lon_b, lat_a - lat_b)
    shift_deg = float(np.nanmax(shifts)) if np.isfinite(shifts).any() else 0.0
    n_steps = int(np.clip(np.ceil(shift_deg / max(dem.cell_size_deg, 1e-9) * 2), 8, 2000))
    heights = np.linspace(h_hi, h_lo, n_steps + 1)
    prev_h = np.full(c.size, heights[0])
    prev_f = None
    lo = np.full(c.size, np.nan)
    hi = np.full(c.size, np.nan)
    for hk in heights:
        lon, lat = model.localise(c, r, np.full(c.size, hk), on_failure="nan")
        f = dem.height(lon, lat) - hk
        if prev_f is not None:
            cross = np.isnan(lo) & (prev_f < 0) & (f >= 0)
            lo[cross] = hk
            hi[cross] = prev_h[cross]
        prev_f = f
        prev_h = np.full(c.size, hk)
        if not np.isnan(lo).any():
            break
    # Bisection between the bracketing heights (lo: ray below the surface, hi: ray above it),
    # until the point lies on the surface to tol_m: |dem(lon, lat) - h| <= tol_m.  (Stopping on
    # the bracket width instead leaves points off the surface where the terrain is steep.)
    h_out = np.full(c.size, np.nan)
    lon_out = np.full(c.size, np.nan)
    lat_out = np.full(c.size, np.nan)
    todo = np.nonzero(~np.isnan(lo))[0]
    for _ in range(max_iter):
        if todo.size == 0:
            break
        mid = 0.5 * (lo[todo] + hi[todo])
        lon, lat = model.localise(c[todo], r[todo], mid, on_failure="nan")
        f = dem.height(lon, lat) - mid
        done = np.abs(f) <= tol_m
        h_out[todo[done]], lon_out[todo[done]], lat_out[todo[done]] = mid[done], lon[done], lat[done]
        above = f >= 0  # NaN (off the DEM) counts as "ray above the surface"
        lo[todo[above]] = mid[above]
        hi[todo[~above]] = mid[~above]
        todo = todo[~done]
    found = ~np.isnan(h_out)
    if not found.all() and on_failure == "raise":
        i = int(np.nonzero(~found)[0][0])
        raise ValidityError(
            f"The line of sight of {int((~found).sum())} pixel(s) (first: col {c[i]:.2f}, row {r[i]:.2f}) "
            f"does not meet the DEM to {tol_m:g} m.",
            "The DEM does not cover the image there (or has nodata); use a DEM that covers the whole scene.",
        )
    return lon_out.reshape(shape), lat_out.reshape(shape), h_out.reshape(shape)
