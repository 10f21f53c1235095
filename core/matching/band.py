"""One level of the height sweep in per-pixel bands of hypotheses: costs sampled along the curves, SGM.

The sweep's hypotheses are heights shared by a tile's pixels (:class:`.sweep.Heights`); a pixel needs only
those its bounds allow (a DEM +- margin, the coarser level's heights +- ``range_margin``).  Here each pixel
holds its own band of consecutive hypotheses, ``low..high``, in a ragged volume (:class:`.sgm.Bands`: one run
of cells per pixel): the cost volume and the aggregated costs hold the sum of the bands' widths, not
rows x cols x n, and the work shrinks with them.

* **Costs** (:func:`._kernels.band_costs`): blocks of ``BLOCK`` x ``BLOCK`` grid pixels in parallel; for each
  hypothesis some pixel of a block holds, the target is sampled along each pixel's epipolar curve (the
  lattice of :class:`.sweep.SweepGeometry`, bilinear in the image, linear in height) over the block and the
  Census half-window around it; the Census codes of those samples against the reference's, and the MI
  table's cost of the sample's grey level, go to the pixels whose band holds that hypothesis: the costs a
  whole resampled slice would give them (``tests/core/test_band.py``: bit for bit).
* **Aggregation**: :func:`.sgm.aggregate_bands`: neighbours' path costs are compared at the same height,
  whatever their bands; outside a neighbour's band only the jump from its minimum (+ P2) reaches.
* **MI**: the table from the pixel pairs of a prior (the coarser level's heights) or, without one,
  ``mi_iterations`` rounds from a random field; the quantisers and the table may be given (the left-right
  check reuses the forward match's, transposed).

:func:`match_band` returns absolute hypothesis indices (of the whole range), as the engine's other entries.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._jit import PARALLEL_LOCK
from ..errors import InputError
from ..progress import SubProgress, check_cancelled, ensure_progress
from . import _kernels, sgm
from .costs import census, census_scale16, census_weighting, combine_costs
from .mi import Quantiser, joint_histogram, mi_table, random_correspondences
from .sgm import COST_MAX, DEFAULT_PENALTIES, SWEEP_COSTS, Bands, Workspace

__all__ = ["BLOCK", "BandMatch", "curve_positions", "curve_samples", "match_band"]

#: side of the blocks (grid pixels) whose target samples are taken together (with the Census halo)
BLOCK = 16


@dataclass
class BandMatch:
    """The result of :func:`match_band`."""

    hypothesis: np.ndarray  #: float32 (rows, cols), fractional hypothesis index of the whole range, NaN invalid
    best: np.ndarray  #: int32 (rows, cols), the winner's index of the whole range (-1 where invalid)
    cost: np.ndarray  #: uint16 (rows, cols), the winner's aggregated cost
    mean_width: float  #: hypotheses per pixel, on average
    widest: int  #: hypotheses of the widest band
    histogram: np.ndarray | None  #: the MI table's joint histogram (reference level x target level), or None
    quantisers: tuple | None  #: (reference, target) :class:`.mi.Quantiser` of MI, or None


def _lattice(geom):
    return (np.ascontiguousarray(geom.lattice[..., 0]), np.ascontiguousarray(geom.lattice[..., 1]),
            1.0 / float(geom._g), 1.0 / float(geom._m))


def _curve_points(geom, hypothesis, window=None):
    lat_c, lat_r, inv_g, inv_m = _lattice(geom)
    hyp = np.ascontiguousarray(hypothesis, np.float32)
    out_c = np.empty(hyp.shape)
    out_r = np.empty(hyp.shape)
    if window is None:
        image, frame, out_v = np.zeros((1, 1), np.float32), (0.0, 0.0, 1.0), np.empty((0, 0), np.float32)
    else:
        image = np.ascontiguousarray(window.data, np.float32)
        frame = (float(window.x0), float(window.y0), 1.0 / float(window.factor))
        out_v = np.empty(hyp.shape, np.float32)
    with PARALLEL_LOCK:
        _kernels.curve_points(lat_c, lat_r, inv_g, inv_m, hyp, image, *frame, out_c, out_r, out_v)
    return out_c, out_r, out_v


def curve_positions(geom, hypothesis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Target (col, row) (float64) of every grid pixel at its own fractional hypothesis (NaN where NaN)."""
    out_c, out_r, _ = _curve_points(geom, hypothesis)
    return out_c, out_r


def curve_samples(geom, window, hypothesis: np.ndarray) -> np.ndarray:
    """The window's grey values (float32) where every grid pixel's curve is at its own fractional hypothesis
    (NaN where it is NaN or the sample falls outside), sampled as the costs sample them."""
    return _curve_points(geom, hypothesis, window)[2]


def window_jacobian(geom, window) -> np.ndarray:
    """d(window col, row) / d(grid col, row) (2 x 2) at the middle hypothesis: the median of the lattice's
    differences (the curves' lattice is in level-0 target pixels, the window at its pyramid level)."""
    lat = geom.lattice[geom.lattice.shape[0] // 2]  # (n_i, n_j, 2)
    g = float(geom._g) * float(window.factor)
    jac = np.eye(2)
    if lat.shape[1] > 1:
        d = (lat[:, 1:] - lat[:, :-1]).reshape(-1, 2) / g
        d = d[np.isfinite(d).all(axis=1)]
        if len(d):
            jac[:, 0] = np.median(d, axis=0)
    if lat.shape[0] > 1:
        d = (lat[1:] - lat[:-1]).reshape(-1, 2) / g
        d = d[np.isfinite(d).all(axis=1)]
        if len(d):
            jac[:, 1] = np.median(d, axis=0)
    return jac


def _structure_costs(ref, ok, geom, window, data, frame, bands, gradients, params, ws, name, seen):
    """The structure costs of the bands (:func:`._kernels.band_descriptor_costs`)."""
    from .structure import descriptors

    rdesc, rvalid = descriptors(ref, gradients[0], params)
    tdesc, tvalid = descriptors(data, gradients[1], params, jacobian=window_jacobian(geom, window))
    tdesc[~tvalid] = np.nan
    lat_c, lat_r, inv_g, inv_m = _lattice(geom)
    out = ws.array(name, (bands.size,), np.uint8)
    with PARALLEL_LOCK:
        _kernels.band_descriptor_costs(rdesc, rvalid & ok, tdesc, *frame, lat_c, lat_r, inv_g, inv_m, bands.start,
                                       bands.width, bands.offset, COST_MAX, out, seen)
    return out


def match_band(reference: np.ndarray, geom, window, n: int, *, cost: str = "census", census_window=(7, 7),
               alpha: float = 0.5, paths: int = 16, p1: int | None = None, p2: int | None = None,
               p2_gamma: float | None = None, subpixel: bool | str = True, k_low=None, k_high=None,
               prior: np.ndarray | None = None, mi_iterations: int = 3, quantisers: tuple | None = None,
               histogram: np.ndarray | None = None, block: int = BLOCK, seed: int = 0,
               gradients: tuple[str, str] = ("ratio", "difference"), structure=None,
               progress=None) -> BandMatch:
    """Semi-global matching of a height sweep's grid in per-block bands (see the module).

    Args:
        reference: (rows, cols) the grid's grey values (NaN invalid).
        geom: the :class:`.sweep.SweepGeometry` of the grid and the n hypotheses.
        window: the :class:`.sweep.TargetWindow` the target is sampled from.
        n: hypotheses of the whole range.
        k_low, k_high: per-pixel bounds (inclusive, indices of the whole range), or None.
        prior: (rows, cols) hypothesis map (NaN unknown) the MI table is estimated from.
        quantisers: (reference, target) grey-level maps of MI (default: of the reference and the window).
        histogram: a joint histogram to take the MI table from (no estimation, one round).
        gradients: the structure descriptors' gradient of the reference and of the target ("ratio" for SAR,
            "difference" for optical, :mod:`.structure`); structure: their :class:`.structure.StructureParams`.
        cost, census_window, alpha, paths, p1, p2, p2_gamma, subpixel, mi_iterations: as
            :func:`.rectified.match_rectified`.
    """
    progress = ensure_progress(progress)
    if cost not in SWEEP_COSTS:
        raise InputError(f"Unknown cost {cost!r}.", f"Use one of {', '.join(SWEEP_COSTS)}.")
    ref = np.asarray(reference, np.float32)
    ok = np.isfinite(ref)
    if not ok.any():
        raise InputError("The reference holds no valid pixel to match.")
    dp1, dp2, dgamma = DEFAULT_PENALTIES[cost]
    p1 = dp1 if p1 is None else int(p1)
    p2 = dp2 if p2 is None else int(p2)
    p2_gamma = dgamma if p2_gamma is None else float(p2_gamma)
    sgm.check_penalties(p1, p2, p2_gamma)
    if mi_iterations < 1:
        raise InputError(f"mi_iterations = {mi_iterations}: use at least 1.")
    want_census = cost in ("census", "weighted")
    want_mi = cost in ("mi", "weighted", "structure+mi")
    want_structure = cost in ("structure", "structure+mi")
    shape = ref.shape
    low = np.zeros(shape, np.int64) if k_low is None else np.clip(np.asarray(k_low, np.int64), 0, n - 1)
    high = np.full(shape, n - 1, np.int64) if k_high is None else np.clip(np.asarray(k_high, np.int64), -1, n - 1)
    empty = high < low  # nothing to match: one hypothesis, invalid in the result
    bands = Bands.of(low, np.where(empty, low, high))
    ws = Workspace.get()
    lat_c, lat_r, inv_g, inv_m = _lattice(geom)
    data = np.ascontiguousarray(window.data, np.float32)
    frame = (float(window.x0), float(window.y0), 1.0 / float(window.factor))
    seen = np.zeros(shape, bool)
    empty_volume = np.empty(0, np.uint8)
    no_table = np.zeros((1, 1), np.uint8)
    no_levels = np.zeros((1, 1), np.int16)
    layout = (bands.start, bands.width, bands.offset, int(block))
    cen = None
    if want_census:
        wr, wc = census_window
        rc, rv, _ = census(ref, census_window)
        mask, extra, total_bits = census_weighting(census_window)
        cen = ws.array("cost_census" if want_mi else "cost", (bands.size,), np.uint8)
        with PARALLEL_LOCK:
            _kernels.band_costs(rc, rv, no_levels, data, *frame, lat_c, lat_r, inv_g, inv_m, *layout, wr // 2,
                                wc // 2, np.uint64(mask), int(extra), census_scale16(total_bits), 0.0, 1.0, 1,
                                no_table, COST_MAX, cen, empty_volume, seen)
    if want_structure:
        cen = _structure_costs(ref, ok, geom, window, data, frame, bands, gradients, structure, ws,
                               "cost_structure" if want_mi else "cost", seen)
    progress(0.2)
    check_cancelled(progress)
    qref = qtgt = ref_levels = None
    if want_mi:
        qref, qtgt = quantisers if quantisers is not None else (Quantiser.of(ref), Quantiser.of(data))
        ref_levels = np.ascontiguousarray(qref(ref), np.int16)
    if histogram is not None:
        rounds, pairs = 1, None
    elif want_mi:
        rounds = 1 if prior is not None else int(mi_iterations)
        pairs = prior if prior is not None else random_correspondences(shape, 0, n - 1, seed).astype(np.float32)
    else:
        rounds, pairs = 1, None
    result = None
    hist = histogram
    for it in range(rounds):
        sub = SubProgress(progress, 0.2 + 0.8 * it / rounds, min(1.0, 0.2 + 0.8 * (it + 1) / rounds))
        if want_mi:
            if histogram is None:
                hist = joint_histogram(ref_levels, qtgt(curve_samples(geom, window, pairs)), bins=qref.bins)
            table = mi_table(hist).cost
            volume = ws.array("cost", (bands.size,), np.uint8)
            with PARALLEL_LOCK:
                _kernels.band_costs(np.zeros((1, 1), np.uint64), ok, ref_levels, data, *frame, lat_c, lat_r, inv_g,
                                    inv_m, *layout, 0, 0, np.uint64(0), 0, 0, float(qtgt.low),
                                    float(qtgt.high - qtgt.low),
                                    int(qtgt.bins), np.ascontiguousarray(table), COST_MAX, empty_volume, volume,
                                    seen)
            if cen is not None:
                combine_costs(volume.reshape(-1, 1, 1), cen.reshape(-1, 1, 1), alpha, out=volume.reshape(-1, 1, 1))
        else:
            volume = cen
        sub(0.3)
        total = sgm.aggregate_bands(volume, bands, ref, paths=paths, p1=p1, p2=p2, p2_gamma=p2_gamma, workspace=ws,
                                    progress=SubProgress(sub, 0.3, 0.95))
        check_cancelled(progress)
        hyp, best = sgm.select_bands(total, bands, subpixel)
        winner = total[bands.start + (best - bands.offset)]
        invalid = ~ok | ~seen | empty
        hyp[invalid] = np.nan
        best[invalid] = -1
        result = BandMatch(hyp, best, winner.astype(np.uint16), float(bands.width.mean()), bands.widest, hist,
                           (qref, qtgt) if want_mi else None)
        pairs = hyp
        sub(1.0)
    progress(1.0)
    return result
