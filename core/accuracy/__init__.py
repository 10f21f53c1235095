"""Step 5 of the paper: point cloud accuracy against a reference cloud (LiDAR), DEM-based outlier removal."""

from .assess import assess
from .cloud import in_datum, read_cloud, read_cloud_with_notes, reproject, write_cloud
from .dem_filter import dem_outlier_filter, dem_outlier_mask
from .distance import plane_distances
from .stats import accuracy_statistics
from .types import EXCLUSION_REASONS, AccuracyResult, AccuracyStats, Cloud, Distances

__all__ = ["EXCLUSION_REASONS", "AccuracyResult", "AccuracyStats", "Cloud", "Distances", "accuracy_statistics",
           "assess", "dem_outlier_filter", "dem_outlier_mask", "in_datum", "plane_distances", "read_cloud",
           "read_cloud_with_notes", "reproject", "write_cloud"]
