"""Write LAS 1.4 point clouds (laspy) atomically, with their CRS; LAZ where the name ends in .laz."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import DependencyError
from .outputs import atomic_output

__all__ = ["write_las"]

#: ASPRS classification codes used here
GROUND, HIGH_VEGETATION, BUILDING = 2, 5, 6


def write_las(path: str | os.PathLike, x, y, z, crs, classification=None, intensity=None,
              extra: dict[str, np.ndarray] | None = None, scale_m: float = 0.001) -> Path:
    """Write points to a LAS 1.4 file (point format 6) with the CRS as WKT, compressed (LAZ, lazrs) where
    ``path`` ends in ``.laz``.  Every point is a single return: return number 1 of 1, as the LAS 1.4
    specification wants for a point that is the only one of its pulse (a matched height is one).

    Args:
        x, y, z: coordinates in ``crs`` (metres for projected CRSs).
        crs: a pyproj CRS or anything pyproj.CRS() takes (e.g. "EPSG:32632").
        classification, intensity: optional per-point arrays.
        extra: optional extra dimensions (float32), name -> array.
        scale_m: coordinate resolution (m).
    """
    try:
        import laspy
    except ImportError as err:  # pragma: no cover - the algorithm's canExecute says so first
        raise DependencyError("Writing LAS files needs the Python package laspy.",
                              'Install it with pip install "laspy[lazrs]".') from err
    import pyproj

    x, y, z = (np.asarray(v, np.float64) for v in (x, y, z))
    header = laspy.LasHeader(point_format=6, version="1.4")
    header.scales = np.array([scale_m, scale_m, scale_m])
    header.offsets = np.array([np.floor(x.min()) if x.size else 0.0, np.floor(y.min()) if y.size else 0.0,
                               np.floor(z.min()) if z.size else 0.0])
    header.add_crs(pyproj.CRS(crs))
    for name in (extra or {}):
        header.add_extra_dim(laspy.ExtraBytesParams(name=name, type=np.float32))
    las = laspy.LasData(header)
    las.x, las.y, las.z = x, y, z
    las.return_number = np.ones(x.size, np.uint8)
    las.number_of_returns = np.ones(x.size, np.uint8)
    if classification is not None:
        las.classification = np.asarray(classification, np.uint8)
    if intensity is not None:
        las.intensity = np.asarray(intensity, np.uint16)
    for name, values in (extra or {}).items():
        las[name] = np.asarray(values, np.float32)
    compress = Path(path).suffix.lower() == ".laz"
    with atomic_output(path) as tmp:
        las.write(str(tmp), do_compress=compress)
    return Path(path)
