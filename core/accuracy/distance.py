"""Point-to-plane distances of an evaluated cloud to a reference cloud (the paper's step 5).

For every evaluated point ``p`` the ``k`` (default 6) nearest reference points are found (a k-d tree,
:class:`scipy.spatial.cKDTree`), the least-squares plane through them is fitted -- through their centroid
``c``, normal ``n`` the eigenvector of the smallest eigenvalue of their 3 x 3 covariance, oriented upwards
(``n_z >= 0``) -- and the signed perpendicular distance ``d = (p - c) . n`` is decomposed into its X, Y, Z
components ``d * n``.  Positive distances lie above (on the normal's side of) the reference surface.

Points are left out (NaN, with a reason code of :data:`~.types.EXCLUSION_REASONS`) where the k-th
neighbour is farther than ``max_distance`` (1), the neighbours span no plane (2: collinear or coincident,
second-smallest eigenvalue below ``1e-10`` times the largest) or a coordinate is not finite (3).

Work is done in chunks of 200,000 evaluated points (progress and cancel per chunk); coordinates are
shifted to the reference's centre first so that the plane fit keeps sub-micrometre precision in UTM
coordinates of millions of metres.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, InsufficientDataError
from ..progress import check_cancelled, ensure_progress
from .types import Distances

__all__ = ["DEGENERATE_RATIO", "fit_planes", "plane_distances"]

#: a neighbourhood whose second-smallest covariance eigenvalue is below this fraction of the largest is
#: a line (or a point): no plane
DEGENERATE_RATIO = 1e-10
CHUNK = 200_000


def _as_points(xyz, what: str) -> np.ndarray:
    a = np.asarray(xyz, np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise InputError(f"The {what} points must be an (n, 3) array of x, y, z; got shape {a.shape}.")
    return a


def fit_planes(neighbours: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least-squares planes through stacks of points.

    Args:
        neighbours: (m, k, 3) points.

    Returns:
        ``(centroid (m, 3), normal (m, 3) unit with n_z >= 0, eigenvalues (m, 3) ascending)``; the
        eigenvalues are those of the population covariance (m^2).
    """
    centroid = neighbours.mean(axis=1)
    d = neighbours - centroid[:, None, :]
    cov = (d.transpose(0, 2, 1) @ d) / neighbours.shape[1]
    w, v = np.linalg.eigh(cov)
    normal = np.ascontiguousarray(v[:, :, 0])
    # upwards; a vertical plane (n_z == 0) is turned towards +y, then +x, so the sign is deterministic
    key = np.where(normal[:, 2] != 0, normal[:, 2], np.where(normal[:, 1] != 0, normal[:, 1], normal[:, 0]))
    normal[key < 0] *= -1.0
    return centroid, normal, w


def plane_distances(query_xyz, reference_xyz, k: int = 6, max_distance: float | None = None,
                    progress=None, chunk: int = CHUNK) -> Distances:
    """Signed perpendicular distances of ``query_xyz`` to the planes through their ``k`` nearest
    neighbours in ``reference_xyz`` (both (n, 3), same CRS, metres).

    Args:
        k: neighbours per plane (>= 3; the paper uses 6).
        max_distance: leave out points whose k-th neighbour is farther (m; None: no limit).
        progress: :mod:`~..progress` protocol; cancel is checked per chunk.
        chunk: evaluated points per chunk.

    Raises:
        InputError: bad shapes, k < 3, max_distance <= 0.
        InsufficientDataError: fewer than k finite reference points.
    """
    progress = ensure_progress(progress)
    q = _as_points(query_xyz, "evaluated")
    ref = _as_points(reference_xyz, "reference")
    k = int(k)
    if k < 3:
        raise InputError(f"A plane needs at least 3 neighbours; k = {k} was asked for.", "Use k >= 3 (the paper: 6).")
    if max_distance is not None:
        max_distance = float(max_distance)
        if not max_distance > 0:
            raise InputError(f"The maximum neighbour distance must be positive; got {max_distance}.",
                             "Give a distance in metres, or none for no limit.")
    finite_ref = np.isfinite(ref).all(axis=1)
    n_ref = int(finite_ref.sum())
    if n_ref < k:
        raise InsufficientDataError(f"The reference cloud has {n_ref} usable point(s); a plane through k = {k} "
                                    "nearest neighbours needs at least k.",
                                    "Give a denser reference cloud or a smaller k.")
    from scipy.spatial import cKDTree

    origin = np.round(ref[finite_ref].mean(axis=0))
    ref_local = ref[finite_ref] - origin  # one copy, which the tree keeps as its data
    progress.log(f"Building the k-d tree of {n_ref:,} reference points")
    tree = cKDTree(ref_local, leafsize=16, balanced_tree=False, compact_nodes=False)
    check_cancelled(progress)
    progress(0.05)

    n = q.shape[0]
    distance = np.full(n, np.nan)
    normal = np.full((n, 3), np.nan)
    reason = np.zeros(n, np.uint8)
    finite_q = np.isfinite(q).all(axis=1)
    reason[~finite_q] = 3
    bound = np.inf if max_distance is None else float(np.nextafter(max_distance, np.inf))
    step = max(1, int(chunk))
    for start in range(0, n, step):
        check_cancelled(progress)
        stop = min(n, start + step)
        sel = np.nonzero(finite_q[start:stop])[0] + start
        if sel.size:
            p = q[sel] - origin
            dist, idx = tree.query(p, k=k, workers=-1, distance_upper_bound=bound)
            far = ~np.isfinite(dist[:, -1])
            if max_distance is not None:
                far |= dist[:, -1] > max_distance
            reason[sel[far]] = 1
            ok = ~far
            if ok.any():
                centroid, nrm, w = fit_planes(ref_local[idx[ok]])
                degenerate = ~(w[:, 1] > DEGENERATE_RATIO * w[:, 2])  # also all-zero (coincident points)
                d = np.einsum("mi,mi->m", p[ok] - centroid, nrm)
                good = sel[ok]
                reason[good[degenerate]] = 2
                keep = ~degenerate
                distance[good[keep]] = d[keep]
                normal[good[keep]] = nrm[keep]
        progress(0.05 + 0.95 * stop / n)
    not_finite = (reason == 0) & ~np.isfinite(distance)
    reason[not_finite] = 3
    distance[reason != 0] = np.nan
    normal[reason != 0] = np.nan
    comps = distance[:, None] * normal
    return Distances(distance=distance, dx=comps[:, 0].copy(), dy=comps[:, 1].copy(), dz=comps[:, 2].copy(),
                     normal=normal, reason=reason, k=k, max_distance=max_distance)
