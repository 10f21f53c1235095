"""Semi-global matching on a cost volume: path aggregation, winner-take-all, subpixel, checks.

The engine works on any cost volume ``cost[row, col, k]`` (uint8, 0..COST_MAX) over hypotheses
k = 0..n-1 -- disparities of a rectified pair, or heights of a sweep along epipolar curves
(paper: "SGM for Dense Multi-Sensor Image Matching"; Hirschmueller 2008):

    L_r(p, k) = C(p, k) + min(L_r(p - r, k), L_r(p - r, k -/+ 1) + P1, min_i L_r(p - r, i) + P2)
                - min_i L_r(p - r, i)

summed over 8 paths (horizontal, vertical, diagonal) or 16 (plus the knight moves
(+-1, +-2), (+-2, +-1)).  P2 adapts to the reference image's gradient where ``p2_gamma`` > 0:
``P2' = max(P1 + 1, P2 / (1 + |I(p) - I(p - r)| / p2_gamma))``, with I on the image's robust grey
range (its 2nd..98th percentiles mapped to 0..1), so jumps of the hypothesis are cheaper across
edges.

Accumulators cannot overflow: each path cost lies in ``C(p, k) + 0..P2`` (the subtraction of the
previous minimum keeps it there), so path costs are uint8 for ``P2 <= MAX_P2 = 255 - COST_MAX``
(refused beyond; a P2 of three times the largest cost already forbids jumps wherever a
step will do) and the sum over 16 paths, at most 4080, is uint16.

Two cores: the paths split into a top-down pass (left, up-left, up, up-right and their knight
moves) and its mirror, run at once, each writing half of the rows first and adding into the
other half after one barrier (:func:`._kernels.aggregate_two_sweeps`): one aggregated volume,
no per-row synchronisation.  Work buffers are kept between calls of the same shape
(:class:`Workspace`), since fresh memory faults in ten times slower than reused memory.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from .._jit import PARALLEL_LOCK
from ..errors import InputError
from ..progress import check_cancelled, ensure_progress
from . import _kernels

__all__ = ["Bands", "COSTS", "COST_MAX", "DEFAULT_PENALTIES", "MAX_P2", "PATHS", "SWEEP_COSTS", "Workspace",
           "aggregate", "aggregate_bands", "lr_consistent", "select", "select_bands"]

#: costs are uint8 in 0..COST_MAX (Census: scaled bit counts; MI: scaled -mi)
COST_MAX = 63
#: the largest P2 with which path costs stay within 8 bits (COST_MAX + P2 <= 255)
MAX_P2 = 255 - COST_MAX
#: the matching costs
COSTS = ("census", "mi", "weighted")
#: the height sweep's costs: those and the structure descriptors (:mod:`.structure`), alone or weighted with MI
SWEEP_COSTS = COSTS + ("structure", "structure+mi")
#: (P1, P2, p2_gamma) that suit each cost on 0..COST_MAX: the best of a grid on the synthetic pairs (steps, city,
#: smooth; 240 x 320, disparities 0..48), see benchmarks/bench_sgm.py --tune
DEFAULT_PENALTIES = {"census": (30, 120, 0.3), "mi": (20, 80, 0.3), "weighted": (20, 80, 0.3),
                     "structure": (20, 80, 0.3), "structure+mi": (20, 80, 0.3)}
#: predecessors (dy, dx) of the top-down pass; the bottom-up pass uses the mirrored ones
PATHS = {
    8: ((0, -1), (-1, -1), (-1, 0), (-1, 1)),
    16: ((0, -1), (-1, -1), (-1, 0), (-1, 1), (-1, -2), (-2, -1), (-2, 1), (-1, 2)),
}

#: path cells per band of rows between two checks for cancel (about 50 ms of work)
BAND_CELLS = 60_000_000


class Workspace:
    """Buffers reused from call to call (per thread): the aggregated volume and the path-cost rows."""

    _local = threading.local()

    @classmethod
    def get(cls) -> Workspace:
        ws = getattr(cls._local, "ws", None)
        if ws is None:
            ws = cls._local.ws = Workspace()
        return ws

    def __init__(self):
        self._arrays: dict[str, np.ndarray] = {}

    def array(self, name: str, shape, dtype) -> np.ndarray:
        """An array of that shape and type, reused where the last one fits (contents undefined)."""
        shape = tuple(int(s) for s in shape)
        dtype = np.dtype(dtype)
        size = int(np.prod(shape)) * dtype.itemsize
        old = self._arrays.get(name)
        if old is None or old.nbytes < size:
            old = np.empty(size, np.uint8)
            self._arrays[name] = old
        return old[:size].view(dtype).reshape(shape)

    def release(self) -> None:
        self._arrays.clear()


@dataclass
class Penalties:
    p1: int
    p2: int
    p2_gamma: float


def check_penalties(p1, p2, p2_gamma: float = 0.0) -> Penalties:
    p1, p2 = int(p1), int(p2)
    if p1 < 0 or p2 < p1:
        raise InputError(f"SGM penalties P1 = {p1}, P2 = {p2}: need 0 <= P1 <= P2.")
    if p2 > MAX_P2:
        raise InputError(f"P2 = {p2} is too large: the path sums would overflow (P2 <= {MAX_P2}).")
    if not p2_gamma >= 0.0:
        raise InputError(f"The gradient scale of the adaptive P2 must be >= 0, not {p2_gamma}.")
    return Penalties(p1, p2, float(p2_gamma))


@dataclass(frozen=True)
class Bands:
    """The layout of a ragged volume: pixel (r, c) holds ``width[r, c]`` (>= 1) consecutive hypotheses of the
    whole range from ``offset[r, c]`` on, at ``start[r, c]`` of the flat volume (``size`` cells in all)."""

    start: np.ndarray  #: int64 (rows, cols)
    width: np.ndarray  #: int32 (rows, cols)
    offset: np.ndarray  #: int32 (rows, cols)

    @classmethod
    def of(cls, low: np.ndarray, high: np.ndarray) -> Bands:
        """Bands from per-pixel inclusive bounds (an empty range, high < low, gets one hypothesis at low)."""
        low = np.asarray(low, np.int64)
        width = np.maximum(np.asarray(high, np.int64) - low + 1, 1)
        start = np.concatenate([[0], np.cumsum(width.ravel())[:-1]]).reshape(width.shape)
        return cls(start.astype(np.int64), width.astype(np.int32), low.astype(np.int32))

    @property
    def size(self) -> int:
        return int(self.start.flat[-1] + self.width.flat[-1]) if self.start.size else 0

    @property
    def widest(self) -> int:
        return int(self.width.max()) if self.width.size else 0


def aggregate(cost: np.ndarray, guide: np.ndarray, paths: int = 16, p1: int = 7, p2: int = 100,
              p2_gamma: float = 0.0, workspace: Workspace | None = None, progress=None) -> np.ndarray:
    """Aggregated costs (uint16, the shape of ``cost``) along ``paths`` (8 or 16) paths.

    Args:
        cost: (rows, cols, n_hyp) uint8 in 0..COST_MAX.
        guide: (rows, cols) the reference image (any scale; only differences matter for the adaptive P2).
        p1, p2: penalties for a change of one hypothesis step, and for a larger jump.
        p2_gamma: scale of the adaptive P2, a fraction of the guide's robust grey range (0: P2 constant).
    Returns:
        a view of the workspace's buffer: valid until the next call with the same workspace.
    """
    cost = np.ascontiguousarray(cost, np.uint8)
    if cost.ndim != 3 or cost.shape[2] < 1:
        raise InputError(f"The cost volume must be (rows, cols, hypotheses), not {cost.shape}.")
    n_rows, n_cols, n_hyp = cost.shape
    ws = workspace or Workspace.get()
    start = ws.array("start", (n_rows, n_cols), np.int64)
    start[...] = (np.arange(n_rows * n_cols, dtype=np.int64) * n_hyp).reshape(n_rows, n_cols)
    width = ws.array("width", (n_rows, n_cols), np.int32)
    width[...] = n_hyp
    offset = ws.array("offset", (n_rows, n_cols), np.int32)
    offset[...] = 0
    total = _aggregate(cost.reshape(-1), start, width, offset, n_hyp, 1, guide, paths, p1, p2, p2_gamma, ws, progress)
    return total.reshape(n_rows, n_cols, n_hyp)


def aggregate_bands(cost: np.ndarray, bands: Bands, guide: np.ndarray, paths: int = 16, p1: int = 7, p2: int = 100,
                    p2_gamma: float = 0.0, workspace: Workspace | None = None, progress=None) -> np.ndarray:
    """:func:`aggregate` of a ragged volume (flat uint8, ``bands.size`` cells; see :class:`Bands`): each pixel's
    path costs are compared with its neighbours' at the same hypothesis of the whole range; outside a
    neighbour's band only the jump from its minimum (+ P2) reaches.  Returns the flat aggregated costs."""
    cost = np.ascontiguousarray(cost, np.uint8).reshape(-1)
    if cost.size != bands.size:
        raise InputError(f"The ragged volume holds {cost.size} costs, its bands {bands.size}.")
    if int(bands.width.min(initial=1)) < 1:
        raise InputError("Every pixel's band needs at least one hypothesis.")
    ws = workspace or Workspace.get()
    widest = bands.widest
    return _aggregate(cost, np.ascontiguousarray(bands.start, np.int64), np.ascontiguousarray(bands.width, np.int32),
                      np.ascontiguousarray(bands.offset, np.int32), widest, widest + 2, guide, paths, p1, p2, p2_gamma,
                      ws, progress)


def _aggregate(cost, start, width, offset, widest, pad, guide, paths, p1, p2, p2_gamma, ws, progress):
    progress = ensure_progress(progress)
    if paths not in PATHS:
        raise InputError(f"SGM aggregates along 8 or 16 paths, not {paths}.")
    penalties = check_penalties(p1, p2, p2_gamma)
    if int(cost.max(initial=0)) > COST_MAX:
        raise InputError(f"Costs must lie in 0..{COST_MAX}.")
    n_rows, n_cols = start.shape
    guide = np.ascontiguousarray(guide, np.float32)
    if guide.shape != (n_rows, n_cols):
        raise InputError(f"The guide image is {guide.shape}, the cost volume {(n_rows, n_cols)}.")
    guide = _relative_grey(guide)
    dirs = np.array(PATHS[paths], np.int64)
    total = ws.array("total", (cost.size,), np.uint16)
    lbuf = ws.array("lbuf", (2, dirs.shape[0], 3, n_cols, widest + 2 * pad), np.uint8)
    lbuf[...] = 255
    lmin = ws.array("lmin", (2, dirs.shape[0], 3, n_cols), np.uint8)
    lwidth = ws.array("lwidth", (2, dirs.shape[0], 3, n_cols), np.int32)
    lwidth[...] = 0
    pen = ws.array("pen", (2, dirs.shape[0], n_cols), np.uint8)
    dy, dx = dirs[:, 0].copy(), dirs[:, 1].copy()
    mean_width = max(1, cost.size // max(1, n_rows * n_cols))
    bands = list(_bands(n_rows, max(1, BAND_CELLS // max(1, n_cols * mean_width * dirs.shape[0]))))
    for i, (s0, e0, s1, e1, add) in enumerate(bands):
        check_cancelled(progress)
        with PARALLEL_LOCK:
            _kernels.aggregate_two_sweeps(cost, start, width, offset, guide, total, lbuf, lmin, lwidth, pen, int(pad),
                                          dy, dx, penalties.p1, penalties.p2, penalties.p2_gamma, s0, e0, s1, e1, add)
        progress((i + 1) / len(bands))
    return total


def _bands(n_rows: int, band: int):
    """(start0, stop0, start1, stop1, add) of the successive calls: pass 0 top-down, pass 1 bottom-up; first
    each pass stores its half of the rows, then adds into the other half."""
    half = n_rows // 2
    for add, (a0, b0), (a1, b1) in ((False, (0, half), (n_rows - 1, half - 1)),
                                     (True, (half, n_rows), (half - 1, -1))):
        count = max(-(-(b0 - a0) // band), -(-(a1 - b1) // band), 1)
        for i in range(count):
            yield (min(a0 + i * band, b0), min(a0 + (i + 1) * band, b0),
                   max(a1 - i * band, b1), max(a1 - (i + 1) * band, b1), add)


def _relative_grey(image: np.ndarray) -> np.ndarray:
    """The image on its robust grey range (2nd..98th percentile -> 0..1; invalid pixels 0), so that the
    adaptive P2's scale means the same for 8-bit optical and 32-bit SAR images."""
    finite = np.isfinite(image)
    values = image[finite]
    sample = values[:: max(1, values.size // 250_000)]  # every pixel of images up to 0.5 Mpx
    if sample.size == 0:
        return np.zeros(image.shape, np.float32)
    low, high = np.percentile(sample, (2, 98))
    span = float(high - low) if high > low else 1.0
    return np.where(finite, (image - low) / span, 0.0).astype(np.float32)


#: sub-pixel refinements of the winner: the kernel's method codes
SUBPIXEL = {"none": 0, "parabola": 1, "equiangular": 2}


def subpixel_method(subpixel) -> str:
    """The refinement a ``subpixel`` argument names: True -> "parabola", False -> "none", or the name itself."""
    if subpixel is True:
        return "parabola"
    if subpixel is False or subpixel is None:
        return "none"
    if subpixel not in SUBPIXEL:
        raise InputError(f"Unknown sub-pixel refinement {subpixel!r}.", f"Use one of {', '.join(SUBPIXEL)}.")
    return subpixel


def select(total: np.ndarray, subpixel=True) -> tuple[np.ndarray, np.ndarray]:
    """Winner-take-all and sub-pixel refinement over the aggregated costs: (float32 hypothesis index, int32 index).

    ``subpixel``: True or "parabola" (through the winner and its neighbours), "equiangular" (two lines of
    opposite slopes, which suits costs that grow like |d|: Census), False or "none".
    """
    n_rows, n_cols, _ = total.shape
    out = np.empty((n_rows, n_cols), np.float32)
    best = np.empty((n_rows, n_cols), np.int32)
    with PARALLEL_LOCK:
        _kernels.select_disparity(total, SUBPIXEL[subpixel_method(subpixel)], out, best)
    return out, best


def select_bands(total: np.ndarray, bands: Bands, subpixel=True) -> tuple[np.ndarray, np.ndarray]:
    """:func:`select` of a ragged volume: (float32 hypothesis index, int32 index) of the whole range."""
    n_rows, n_cols = bands.start.shape
    out = np.empty((n_rows, n_cols), np.float32)
    best = np.empty((n_rows, n_cols), np.int32)
    with PARALLEL_LOCK:
        _kernels.select_ragged(total, bands.start, bands.width, SUBPIXEL[subpixel_method(subpixel)], out, best)
    return (out + bands.offset).astype(np.float32), (best + bands.offset).astype(np.int32)


def lr_consistent(total: np.ndarray, hypothesis: np.ndarray, d_min: int, threshold: float) -> np.ndarray:
    """Left-right check of a rectified pair from one aggregated volume.

    The target's own choice at each of its pixels comes from the same aggregated costs read along the target's
    rows (Hirschmueller 2008, as OpenCV does).  A reference pixel whose (fractional) hypothesis is h keeps its
    match where the target pixel of floor(h) or that of ceil(h) chose a hypothesis within ``threshold`` steps of
    it: True there.
    """
    n_rows, n_cols, _ = total.shape
    right = np.empty((n_rows, n_cols), np.int32)
    work = np.empty((n_rows, n_cols), np.uint16)
    with PARALLEL_LOCK:
        _kernels.right_disparity(total, int(d_min), work, right)
    right = right[:, ::-1]
    cols = np.arange(n_cols)[None, :]
    rows = np.arange(n_rows)[:, None]
    ok = np.zeros((n_rows, n_cols), bool)
    for k in (np.floor(hypothesis), np.ceil(hypothesis)):
        k = k.astype(np.int64)
        xr = cols - (d_min + k)
        inside = (xr >= 0) & (xr < n_cols)
        rk = np.where(inside, right[rows, np.clip(xr, 0, n_cols - 1)], -1)
        ok |= inside & (rk >= 0) & (np.abs(rk - k) <= threshold)
    return ok
