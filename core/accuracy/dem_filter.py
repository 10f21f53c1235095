"""DEM-based outlier removal (the paper: points more than 5 m off the SRTM DEM are removed).

Each point's x, y is transformed to WGS84 lon/lat (pyproj, ``always_xy``), the DEM's ellipsoidal height
there is taken (:meth:`~..io.dem.Dem.height`: bilinear, geoid heights of SRTM/Copernicus converted), and a
point whose ``|z - h_DEM|`` exceeds the threshold is removed.

Vertical datum: the cloud's z is taken in its :attr:`~.types.Cloud.vertical_datum` (what its CRS declares,
else WGS84 ellipsoidal height, what the plugin's point clouds hold) unless ``cloud_vertical`` states it; EGM96
or EGM2008 geoid heights are converted to ellipsoidal heights alike (PROJ's geoid grids).

Points where the DEM has no height (outside it, or nodata) cannot be judged: they are *kept* and counted
(``n_outside_dem``) -- silently removing them would shrink the assessment to the DEM's extent unnoticed.
"""

from __future__ import annotations

import numpy as np
import pyproj

from ..errors import InputError, NoOverlapError
from ..io.dem import Dem
from ..transform import transform_arrays
from ..vertical import DATUM_NAMES, check_datum, convert_heights, horizontal_crs
from .types import Cloud

__all__ = ["dem_outlier_filter", "dem_outlier_mask"]


def dem_outlier_filter(cloud: Cloud, dem: Dem, threshold: float = 5.0,
                       cloud_vertical: str | None = None) -> tuple[np.ndarray, dict]:
    """Which points lie within ``threshold`` metres (vertically) of the DEM.

    Args:
        cloud: the points (any CRS pyproj transforms to WGS84).
        dem: the DEM (:class:`~..io.dem.Dem`, e.g. ``Dem.open("srtm.tif")``).
        threshold: the largest accepted ``|z - h_DEM|`` (m; the paper: 5).
        cloud_vertical: the datum of the cloud's z: ``"ellipsoid"``, ``"egm96"``, ``"egm2008"``; None
            (default): the cloud's own (:attr:`~.types.Cloud.vertical_datum`).

    Returns:
        ``(keep, info)``: keep is (n,) bool (True: kept); info holds ``n_in`` (points with a DEM height),
        ``n_removed``, ``n_outside_dem`` (kept, not judged), ``threshold``, ``dem`` (its description),
        ``cloud_vertical`` and ``note`` (one line for the log).
    """
    threshold = float(threshold)
    if not threshold > 0:
        raise InputError(f"The DEM outlier threshold must be positive; got {threshold} m.",
                         "Give a height difference in metres (the paper: 5).")
    datum = cloud.vertical_datum if cloud_vertical is None else check_datum(cloud_vertical, "the point cloud")
    n = len(cloud)
    keep = np.ones(n, bool)
    if n:
        to_ll = pyproj.Transformer.from_crs(horizontal_crs(cloud.crs), "EPSG:4326", always_xy=True)
        lon, lat = transform_arrays(to_ll, cloud.x, cloud.y)
        h_dem = dem.height(lon, lat)
        z = convert_heights(lon, lat, cloud.z, datum, "ellipsoid")
        judged = np.isfinite(h_dem) & np.isfinite(z)
        if not judged.any():  # the wrong DEM (or CRS): filtering nothing would pass the cloud on unchecked
            raise NoOverlapError(f"The {dem.description} covers none of the cloud's {n:,} point(s): the cloud and "
                                 "the DEM do not overlap.",
                                 "Give a DEM that covers the cloud's area, or check the cloud's CRS (CRS parameter).")
        removed = np.zeros(n, bool)
        removed[judged] = np.abs(z[judged] - h_dem[judged]) > threshold
        keep = ~removed
    else:
        judged = np.zeros(0, bool)
        removed = np.zeros(0, bool)
    info = {"n_in": int(judged.sum()), "n_removed": int(removed.sum()), "n_outside_dem": int(n - judged.sum()),
            "threshold": threshold, "dem": dem.description, "cloud_vertical": datum}
    outside = (f"; {info['n_outside_dem']:,} point(s) without a DEM height were kept unjudged"
               if info["n_outside_dem"] else "")
    conv = "" if datum == "ellipsoid" else ", converted to ellipsoidal heights"
    info["note"] = (f"DEM filter ({dem.description}; the cloud's heights taken as {DATUM_NAMES[datum]}{conv}): "
                    f"{info['n_removed']:,} of {info['n_in']:,} point(s) more than {threshold:g} m off the DEM "
                    f"removed{outside}.")
    return keep, info


def dem_outlier_mask(cloud: Cloud, dem: Dem, threshold: float = 5.0, cloud_vertical: str = "ellipsoid") -> np.ndarray:
    """The keep mask of :func:`dem_outlier_filter` alone."""
    return dem_outlier_filter(cloud, dem, threshold, cloud_vertical)[0]
