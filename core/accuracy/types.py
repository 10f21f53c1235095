"""What the accuracy assessment passes around: point clouds, per-point distances, the paper's statistics.

Kept apart from the computations (:mod:`.cloud`, :mod:`.distance`, :mod:`.dem_filter`) so that readers,
metrics, reports and the Processing algorithms share one vocabulary.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pyproj

__all__ = ["AccuracyResult", "AccuracyStats", "Cloud", "Distances", "EXCLUSION_REASONS"]

#: why a point is left out of the statistics (codes of :attr:`Distances.reason`)
EXCLUSION_REASONS = {
    0: "used",
    1: "fewer than k reference points in reach (nearest neighbours beyond the maximum distance)",
    2: "degenerate neighbourhood (collinear or coincident reference points: no plane)",
    3: "not a finite coordinate",
    4: "removed by the DEM outlier filter",
    5: "outside the reference's area (no reference point within the footprint radius horizontally)",
}


@dataclass
class Cloud:
    """Points in one CRS: x, y (CRS units), z (m, in :attr:`vertical_datum`), optional per-point attributes,
    where they came from.

    ``vertical_datum`` is ``"ellipsoid"`` (WGS84 ellipsoidal heights), ``"egm96"`` or ``"egm2008"`` (geoid
    heights); None (the default) takes the datum ``crs`` declares (:func:`core.vertical.declared_datum`: a
    compound or 3-D CRS), else ellipsoidal heights (what the plugin's clouds hold)."""

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    crs: pyproj.CRS
    attributes: dict[str, np.ndarray] = field(default_factory=dict)
    source: str = ""
    vertical_datum: str | None = None

    def __post_init__(self):
        from ..vertical import check_datum, declared_datum

        self.x = np.asarray(self.x, np.float64).ravel()
        self.y = np.asarray(self.y, np.float64).ravel()
        self.z = np.asarray(self.z, np.float64).ravel()
        if not (self.x.size == self.y.size == self.z.size):
            raise ValueError("x, y and z of a cloud must have the same length")
        self.crs = pyproj.CRS.from_user_input(self.crs)
        if self.vertical_datum is None:
            self.vertical_datum = declared_datum(self.crs, f"the cloud {self.source}".strip()) or "ellipsoid"
        else:
            self.vertical_datum = check_datum(self.vertical_datum, f"the cloud {self.source}".strip())

    def __len__(self) -> int:
        return int(self.x.size)

    @property
    def xyz(self) -> np.ndarray:
        return np.column_stack([self.x, self.y, self.z])

    def select(self, which) -> Cloud:
        return Cloud(self.x[which], self.y[which], self.z[which], self.crs,
                     {k: np.asarray(v)[which] for k, v in self.attributes.items()}, self.source,
                     self.vertical_datum)


@dataclass
class Distances:
    """Per evaluated point: the signed perpendicular distance to the plane through its k nearest reference
    points (m, positive on the side the plane's upward normal points to) and its X, Y, Z components
    (``distance * normal``), the normal, and why a point is excluded (:data:`EXCLUSION_REASONS`; 0 = used).
    Excluded points carry NaN."""

    distance: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    dz: np.ndarray
    normal: np.ndarray  # (n, 3)
    reason: np.ndarray  # (n,) uint8
    k: int
    max_distance: float | None

    @property
    def used(self) -> np.ndarray:
        return self.reason == 0


@dataclass
class AccuracyStats:
    """The paper's figures for one set of points (Table "Accuracy assessment of reconstructed point clouds":
    mean, STD, RMSE of the signed X, Y, Z components; histograms: 25/50/75 % quantiles and mean of the absolute
    distance), all in metres; counts."""

    n_evaluated: int  # points the figures are computed over (reason 0, kept by the DEM filter)
    n_excluded: int  # points left out (n_evaluated + n_excluded = all points), by reason in excluded_by_reason
    mean: tuple[float, float, float]
    std: tuple[float, float, float]
    rmse: tuple[float, float, float]
    q25: float
    q50: float
    q75: float
    mean_distance: float
    excluded_by_reason: dict[int, int] = field(default_factory=dict)


@dataclass
class AccuracyResult:
    """An assessment: the evaluated cloud (in the reference's CRS), the distances, the statistics of all
    evaluated points and, with a DEM filter, of the points it kept (``keep``)."""

    cloud: Cloud
    distances: Distances
    before: AccuracyStats
    after: AccuracyStats | None = None
    keep: np.ndarray | None = None  # (n,) bool: kept by the DEM filter (None: no filter)
    dem_threshold: float | None = None
    notes: list[str] = field(default_factory=list)
