"""The whole assessment: an evaluated cloud against a reference cloud, optionally DEM-filtered."""

from __future__ import annotations

import os

import numpy as np

from ..errors import InputError, NoOverlapError
from ..progress import SubProgress, check_cancelled, ensure_progress
from ..vertical import DATUM_NAMES, check_datum, horizontal_crs
from .cloud import _crs_label, _same_crs, in_datum, is_projected_metres, reproject
from .dem_filter import dem_outlier_filter
from .distance import plane_distances
from .stats import accuracy_statistics
from .types import AccuracyResult, Cloud

__all__ = ["assess"]


def _bounds(c: Cloud) -> tuple[float, float, float, float] | None:
    ok = np.isfinite(c.x) & np.isfinite(c.y)
    if not ok.any():
        return None
    return float(c.x[ok].min()), float(c.x[ok].max()), float(c.y[ok].min()), float(c.y[ok].max())


#: the footprint radius is this many times the reference's typical horizontal point spacing
FOOTPRINT_SPACINGS = 5.0


def _plan_tree(reference: Cloud):
    """A k-d tree of the reference's finite points in plan view, and their centre (the tree's origin)."""
    from scipy.spatial import cKDTree

    ok = np.isfinite(reference.x) & np.isfinite(reference.y)
    xy = np.column_stack([reference.x[ok], reference.y[ok]])
    centre = xy.mean(axis=0)
    # unbalanced, uncompacted: 3x faster to build for millions of points, the queries as fast
    return cKDTree(xy - centre, balanced_tree=False, compact_nodes=False), centre


def reference_spacing(reference: Cloud, sample: int = 20_000, seed: int = 0, tree=None) -> float:
    """The reference's typical horizontal point spacing (m): the median distance from a sample of its points to
    their nearest other point in plan view."""
    tree, centre = tree or _plan_tree(reference)
    data = tree.data
    pick = np.random.default_rng(seed).choice(data.shape[0], min(sample, data.shape[0]), replace=False)
    d, _ = tree.query(data[pick], k=2, workers=-1)
    spacing = float(np.median(d[:, 1]))
    return spacing if spacing > 0 else 0.0


#: the occupancy grid of the footprint test holds at most this many cells (else the k-d tree answers)
_MAX_GRID_CELLS = 100_000_000


def _outside_footprint(cloud: Cloud, reference: Cloud, radius: float, tree=None) -> np.ndarray:
    """True where no reference point lies within ``radius`` of the point in plan view.

    An occupancy grid of cells ``radius / 2`` wide, dilated by two cells: a reference point within ``radius`` always
    lies in the 5 x 5 cells around the point's cell, so no point with a reference point that near is called
    outside; points whose nearest reference point is between 1 and 2.13 (3 cells in both axes) ``radius`` away may
    count as inside.
    (An exact k-d tree query of millions of points against millions costs ~10x more; it is the fallback for
    grids beyond :data:`_MAX_GRID_CELLS`.)"""
    from scipy.ndimage import binary_dilation

    ok = np.isfinite(reference.x) & np.isfinite(reference.y)
    rx, ry = reference.x[ok], reference.y[ok]
    cell = radius / 2.0
    x0, y0 = rx.min() - 3 * cell, ry.min() - 3 * cell
    nx = int((rx.max() - x0) // cell) + 4
    ny = int((ry.max() - y0) // cell) + 4
    fin = np.isfinite(cloud.x) & np.isfinite(cloud.y)
    if nx * ny <= _MAX_GRID_CELLS:
        occupied = np.zeros((ny, nx), bool)
        occupied[((ry - y0) // cell).astype(np.int64), ((rx - x0) // cell).astype(np.int64)] = True
        occupied = binary_dilation(occupied, np.ones((5, 5), bool))
        cx = np.floor((cloud.x - x0) / cell)
        cy = np.floor((cloud.y - y0) / cell)
        within = fin & (cx >= 0) & (cx < nx) & (cy >= 0) & (cy < ny)
        inside = np.zeros(len(cloud), bool)
        inside[within] = occupied[cy[within].astype(np.int64), cx[within].astype(np.int64)]
        return ~inside & fin
    tree, centre = tree or _plan_tree(reference)
    outside = np.zeros(len(cloud), bool)
    fin = np.flatnonzero(np.isfinite(cloud.x) & np.isfinite(cloud.y))
    for s in range(0, fin.size, 500_000):
        part = fin[s:s + 500_000]
        d, _ = tree.query(np.column_stack([cloud.x[part], cloud.y[part]]) - centre, k=1, workers=-1,
                          distance_upper_bound=radius)
        outside[part] = ~np.isfinite(d)
    return outside


def assess(cloud: Cloud, reference: Cloud, k: int = 6, max_distance: float | None = None, dem=None,
           dem_threshold: float = 5.0, progress=None, cloud_vertical: str | None = None,
           footprint_radius: float | str | None = "auto") -> AccuracyResult:
    """Assess ``cloud`` against ``reference`` (the paper's step 5).

    The cloud is reprojected to the reference's CRS where they differ (noted); the reference must be in a
    projected CRS in metres.  Statistics ``before`` cover every evaluated point; with a ``dem`` (a
    :class:`~..io.dem.Dem`, or a path opened with its vertical datum read from the file, else EGM96),
    points more than ``dem_threshold`` m off it are removed (``keep``), ``after`` covers those kept, and the
    removed points that were used before get reason 4 in ``distances.reason`` (their distances stay).

    Heights are compared in the reference's vertical datum (:attr:`Cloud.vertical_datum`: what its CRS declares,
    else ellipsoidal): the cloud's heights are converted into it through PROJ's geoid grids where the two differ
    (:func:`.cloud.in_datum`; noted).  ``cloud_vertical`` (``"ellipsoid"``, ``"egm96"``, ``"egm2008"``) states
    the cloud's datum instead of its own; None (default): the cloud's.

    Points outside the reference's area are left out (reason 5): those with no reference point within
    ``footprint_radius`` m in plan view ("auto": :data:`FOOTPRINT_SPACINGS` times the reference's typical
    spacing; None: keep every point, measured against the reference's edge where outside); points between 1 and
    2.13 radii from the nearest reference point may be kept (:func:`_outside_footprint`).

    Raises:
        InputError: a geographic (or non-metre) reference CRS.
        NoOverlapError: the clouds' extents do not overlap, or no point has k reference neighbours
            within ``max_distance``.
        InsufficientDataError: too few reference points, or no point left for the statistics.
    """
    progress = ensure_progress(progress)
    notes: list[str] = []
    if not is_projected_metres(reference.crs):
        raise InputError(f"The accuracy assessment needs a projected CRS in metres; the reference cloud is in "
                         f"{_crs_label(reference.crs)}.",
                         "Reproject the reference cloud to a projected CRS such as UTM (e.g. EPSG:32632).")
    if cloud_vertical is not None:  # the caller states the cloud's datum (overrides the cloud's own)
        cloud = Cloud(cloud.x, cloud.y, cloud.z, cloud.crs, cloud.attributes, cloud.source,
                      check_datum(cloud_vertical, "the evaluated cloud"))
    datum, from_datum = reference.vertical_datum, cloud.vertical_datum
    if from_datum != datum:
        before_z = cloud.z
        cloud = in_datum(cloud, datum)
        shift = cloud.z - before_z
        shift = float(np.nanmean(shift)) if np.isfinite(shift).any() else float("nan")
        notes.append(f"Heights compared in {DATUM_NAMES[datum]} (the reference's): the evaluated cloud's "
                     f"{DATUM_NAMES[from_datum]} were converted through PROJ's geoid grid ({shift:+.3f} m on "
                     "average).")
    else:
        notes.append(f"Heights compared in {DATUM_NAMES[datum]} (both clouds').")
    if not _same_crs(horizontal_crs(cloud.crs), horizontal_crs(reference.crs)):
        notes.append(f"The evaluated cloud was reprojected from {_crs_label(cloud.crs)} to the reference's CRS "
                     f"{_crs_label(reference.crs)} (horizontal only; heights unchanged).")
    cloud = reproject(cloud, reference.crs)
    cb, rb = _bounds(cloud), _bounds(reference)
    if cb is None or rb is None:
        which = "evaluated" if cb is None else "reference"
        raise InputError(f"The {which} cloud has no point with finite coordinates.")
    margin = 0.0 if max_distance is None else float(max_distance)
    if cb[0] > rb[1] + margin or cb[1] < rb[0] - margin or cb[2] > rb[3] + margin or cb[3] < rb[2] - margin:
        raise NoOverlapError(
            f"The clouds do not overlap: the evaluated cloud spans x {cb[0]:.1f}..{cb[1]:.1f}, y {cb[2]:.1f}.."
            f"{cb[3]:.1f}, the reference x {rb[0]:.1f}..{rb[1]:.1f}, y {rb[2]:.1f}..{rb[3]:.1f} "
            f"({_crs_label(reference.crs)}).", "Check that both clouds cover the same area and their CRSs.")
    outside = None
    if footprint_radius is not None:
        plan = _plan_tree(reference)
        if isinstance(footprint_radius, str):
            if footprint_radius != "auto":
                raise InputError(f"footprint_radius={footprint_radius!r}: give a radius in metres, 'auto' or None.")
            spacing = reference_spacing(reference, tree=plan)
            radius = max(FOOTPRINT_SPACINGS * spacing, 0.01)
            how = f"{FOOTPRINT_SPACINGS:g} x the reference's typical point spacing of {spacing:.2f} m"
        else:
            radius = float(footprint_radius)
            if not radius > 0:
                raise InputError(f"The footprint radius {footprint_radius} m is not positive.")
            how = "as given"
        outside = _outside_footprint(cloud, reference, radius, tree=plan)
        if outside.all():
            raise NoOverlapError(f"The clouds do not overlap: no evaluated point has a reference point within "
                                 f"{radius:.2f} m in plan view.",
                                 "Check that both clouds cover the same area and their CRSs.")
        if outside.any():
            notes.append(f"{int(outside.sum()):,} of {len(cloud):,} evaluated points lie outside the reference's "
                         f"area (no reference point within {radius:.2f} m in plan view, {how}) and are left out.")
    else:
        out_box = int((~((cloud.x >= rb[0]) & (cloud.x <= rb[1]) & (cloud.y >= rb[2]) & (cloud.y <= rb[3]))).sum())
        if out_box:
            notes.append(f"{out_box:,} evaluated point(s) lie outside the reference cloud's extent and are "
                         "measured against its edge.")
    check_cancelled(progress)
    distances = plane_distances(cloud.xyz, reference.xyz, k=k, max_distance=max_distance,
                                progress=SubProgress(progress, 0.0, 0.9))
    if outside is not None:
        hit = outside & (distances.reason != 3)
        distances.reason[hit] = 5
        for a in (distances.distance, distances.dx, distances.dy, distances.dz):
            a[hit] = np.nan
        distances.normal[hit] = np.nan
    usable = ~np.isin(distances.reason, (3, 5))
    if not usable.any() or np.all(distances.reason[usable] == 1):
        raise NoOverlapError(f"The clouds do not overlap: no evaluated point inside the reference's area has {k} "
                             f"reference points within {max_distance} m.",
                             "Check that both clouds cover the same area, or raise the maximum neighbour distance.")
    before = accuracy_statistics(distances)
    result = AccuracyResult(cloud=cloud, distances=distances, before=before, notes=notes)
    if dem is not None:
        if isinstance(dem, (str, os.PathLike)):
            from ..io.dem import Dem

            dem = Dem.open(dem)
        if getattr(dem, "datum_note", ""):
            notes.append(dem.datum_note)
        keep, info = dem_outlier_filter(cloud, dem, dem_threshold)
        notes.append(info["note"])
        result.keep = keep
        result.dem_threshold = float(dem_threshold)
        result.after = accuracy_statistics(distances, keep)
        distances.reason[(distances.reason == 0) & ~keep] = 4  # used before the filter, removed by it
    progress(1.0)
    return result
