"""Point clouds from height maps: points in a projected CRS, LAS and GeoPackage files, gridded DSMs."""

from .export import (
    DSM_NODATA,
    Dsm,
    PointSet,
    point_cloud_summary,
    points_from_heights,
    rasterise_dsm,
    stretch_to_uint16,
    utm_crs,
    write_dsm,
    write_height_map,
    write_las,
    write_points_gpkg,
)

__all__ = [
    "DSM_NODATA",
    "Dsm",
    "PointSet",
    "point_cloud_summary",
    "points_from_heights",
    "rasterise_dsm",
    "stretch_to_uint16",
    "utm_crs",
    "write_dsm",
    "write_height_map",
    "write_las",
    "write_points_gpkg",
]
