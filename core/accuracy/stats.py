"""The paper's accuracy figures from per-point distances.

Per axis (the signed X, Y, Z components of the perpendicular distances): mean, standard deviation and
RMSE; of the absolute perpendicular distance: the 25, 50 and 75 % quantiles (linear interpolation between
order statistics, numpy's default) and the mean.  The paper does not say which standard deviation it
reports; this is the *population* one (``ddof=0``), so that ``RMSE^2 = mean^2 + STD^2`` holds exactly --
for the hundreds of thousands of points of a cloud the difference to the sample STD is below 1e-5 relative.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, InsufficientDataError
from .types import AccuracyStats, Distances

__all__ = ["accuracy_statistics"]


def accuracy_statistics(distances: Distances, mask=None) -> AccuracyStats:
    """Statistics over the used points of ``distances`` (reason 0) that ``mask`` keeps.

    Args:
        distances: from :func:`~.distance.plane_distances`.
        mask: optional (n,) bool, True = keep (e.g. the DEM filter's keep mask); used points it drops are
            counted under reason 4 ("removed by the DEM outlier filter").

    Returns:
        :class:`~.types.AccuracyStats`: ``n_evaluated`` is the number of points the figures are computed
        over (used and kept), ``n_excluded`` the number left out, by reason in ``excluded_by_reason`` (a
        point's own reason comes first; ``n_evaluated + n_excluded`` is the number of points).

    Raises:
        InsufficientDataError: no point is left to compute statistics on.
    """
    reason = np.asarray(distances.reason).astype(np.uint8, copy=True)
    n = reason.size
    if mask is not None:
        mask = np.asarray(mask, bool).ravel()
        if mask.size != n:
            raise InputError(f"The keep mask has {mask.size} entries for {n} points.")
        reason[(reason == 0) & ~mask] = 4
    used = reason == 0
    n_used = int(used.sum())
    counts = {int(r): int(c) for r, c in zip(*np.unique(reason[~used], return_counts=True))}
    if n_used == 0:
        detail = ", ".join(f"{c} {'removed by the DEM filter' if r == 4 else f'reason {r}'}"
                           for r, c in sorted(counts.items()))
        raise InsufficientDataError(f"No point is left for the accuracy statistics ({n} evaluated"
                                    f"{': ' + detail if detail else ''}).",
                                    "Check that the clouds overlap, raise the maximum neighbour distance or the "
                                    "DEM threshold.")
    comps = [np.asarray(c, np.float64)[used] for c in (distances.dx, distances.dy, distances.dz)]
    mean = tuple(float(c.mean()) for c in comps)
    std = tuple(float(c.std(ddof=0)) for c in comps)
    rmse = tuple(float(np.sqrt(np.mean(c * c))) for c in comps)
    a = np.abs(np.asarray(distances.distance, np.float64)[used])
    q25, q50, q75 = (float(v) for v in np.quantile(a, [0.25, 0.5, 0.75]))
    return AccuracyStats(n_evaluated=n_used, n_excluded=n - n_used, mean=mean, std=std, rmse=rmse, q25=q25, q50=q50,
                         q75=q75, mean_distance=float(a.mean()), excluded_by_reason=counts)
