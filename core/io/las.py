"""The plugin's one LAS writer: LAS 1.4 point clouds (laspy) written atomically, with their CRS as a WKT VLR;
LAZ (lazrs) where the name ends in .laz.

Used by :func:`core.pointcloud.export.write_las` (the matcher's clouds), :func:`core.accuracy.cloud.write_cloud`
(the accuracy tools' clouds) and the simulator (the LiDAR reference).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import DependencyError, InputError, OutputError
from .outputs import atomic_output

__all__ = ["LAS_EXTENSIONS", "LasStream", "write_las"]

#: ASPRS classification codes used here
GROUND, HIGH_VEGETATION, BUILDING = 2, 5, 6
LAS_EXTENSIONS = (".las", ".laz")
_RGB = ("red", "green", "blue")


def _laspy():
    try:
        import laspy
    except ImportError as err:  # pragma: no cover - the algorithms' canExecute says so first
        raise DependencyError("Writing LAS files needs the Python package laspy.",
                              'Install it with pip install "laspy[lazrs]".') from err
    return laspy


def write_las(path: str | os.PathLike, x, y, z, crs, classification=None, intensity=None,
              extra: Mapping[str, np.ndarray] | None = None, scale_m: float = 0.001,
              dimensions: Mapping[str, np.ndarray] | None = None, extra_dtype=np.float32,
              template: str | os.PathLike | None = None) -> Path:
    """Write points to a LAS 1.4 file, compressed (LAZ, lazrs) where ``path`` ends in ``.laz``, atomically.

    Point data format 6, or 7 where ``dimensions`` hold red, green and blue.  The CRS goes into the WKT VLR
    (LASF_Projection, record 2112; the global-encoding WKT bit set): give the CRS that says what the heights
    are (a 3-D or compound CRS, :func:`core.vertical.crs_with_datum`).  Every point is a single return (return
    number 1 of 1, as the LAS 1.4 specification wants for the only return of its pulse, which a matched height
    is) unless ``dimensions`` give ``return_number`` / ``number_of_returns``.

    Args:
        x, y, z: coordinates in ``crs`` (metres for projected CRSs); all finite.
        crs: a pyproj CRS or anything pyproj.CRS() takes (e.g. "EPSG:32632").
        classification, intensity: optional per-point arrays (ASPRS classes; 0 .. 65535).
        extra: extra dimensions (extra bytes of ``extra_dtype``), name -> per-point array.
        scale_m: coordinate resolution (m), unless ``template`` gives one.
        dimensions: standard LAS dimensions by laspy's names (``intensity``, ``gps_time``, ``red`` ...), each cast
            to the dimension's type.
        extra_dtype: the type of the extra dimensions (float32 default; float64 where values need it).
        template: a LAS/LAZ file whose coordinate scales are kept (e.g. the cloud's input).
    """
    laspy = _laspy()
    import pyproj

    x, y, z = (np.asarray(v, np.float64).ravel() for v in (x, y, z))
    n = x.size
    if y.size != n or z.size != n:
        raise InputError(f"x, y and z have {n}, {y.size} and {z.size} values.")
    finite = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
    if not finite.all():
        raise OutputError(f"{int((~finite).sum())} point(s) have non-finite coordinates; LAS cannot hold them.",
                          "Remove them first.")
    dims = dict(dimensions or {})
    if classification is not None:
        dims["classification"] = classification
    if intensity is not None:
        dims["intensity"] = intensity
    fmt = laspy.PointFormat(7 if all(c in dims for c in _RGB) else 6)
    standard = set(fmt.dimension_names)
    unknown = [k for k in dims if k not in standard]
    if unknown:
        raise InputError(f"{', '.join(map(repr, unknown))} are no dimensions of LAS point format {fmt.id}.",
                         "Give them as extra dimensions.")
    scales = np.array([scale_m, scale_m, scale_m], np.float64)
    if template is not None and Path(template).suffix.lower() in LAS_EXTENSIONS:
        with laspy.open(str(template)) as reader:
            scales = np.asarray(reader.header.scales, np.float64)
    header = laspy.LasHeader(point_format=fmt, version="1.4")
    header.scales = scales
    header.offsets = np.array([np.floor(v.min()) if n else 0.0 for v in (x, y, z)])
    header.add_crs(crs if isinstance(crs, pyproj.CRS) else pyproj.CRS(crs))
    extra = dict(extra or {})
    for name in extra:
        header.add_extra_dim(laspy.ExtraBytesParams(name=name, type=np.dtype(extra_dtype)))
    las = laspy.LasData(header)
    las.x, las.y, las.z = x, y, z
    las.return_number = np.ones(n, np.uint8)
    las.number_of_returns = np.ones(n, np.uint8)
    for name, values in dims.items():
        values = np.asarray(values).ravel()
        if values.size != n:
            raise InputError(f"The dimension {name!r} has {values.size} values for {n} points.")
        las[name] = values.astype(las[name].dtype)
    for name, values in extra.items():
        values = np.asarray(values).ravel()
        if values.size != n:
            raise InputError(f"The extra dimension {name!r} has {values.size} values for {n} points.")
        las[name] = values.astype(extra_dtype)
    compress = Path(path).suffix.lower() == ".laz"
    with atomic_output(path) as tmp:
        las.write(str(tmp), do_compress=compress)
    return Path(path)


class LasStream:
    """A LAS 1.4 file (point format 6, LAZ where the name ends in .laz) written in parts: made empty with its
    header, CRS and extra dimensions, then points appended part by part; after every part the file is a complete
    cloud of the points so far (header counts and bounds updated), which any reader opens.  Writes where it is
    told: the caller gives a temporary name (:class:`core.io.outputs.OutputSet`) and renames it when done.

    Args:
        path: the file to make (any existing file is replaced).
        crs: the CRS that says what the heights are (3-D or compound), pyproj CRS or what pyproj takes.
        offsets: the header's x, y, z offsets (m): near the points (1 mm integers reach +-2147 km from them).
        extra: names of float32 extra dimensions.
        scale_m: coordinate resolution (m).
    """

    def __init__(self, path: str | os.PathLike, crs, offsets, extra=(), scale_m: float = 0.001):
        laspy = _laspy()
        import pyproj

        self.path = str(path)
        self.extra = [str(e) for e in extra]
        header = laspy.LasHeader(point_format=laspy.PointFormat(6), version="1.4")
        header.scales = np.array([scale_m] * 3, np.float64)
        header.offsets = np.asarray(offsets, np.float64)
        header.add_crs(crs if isinstance(crs, pyproj.CRS) else pyproj.CRS(crs))
        for name in self.extra:
            header.add_extra_dim(laspy.ExtraBytesParams(name=name, type=np.dtype(np.float32)))
        self.header = header
        self.count = 0
        self._write(None)  # the file exists from the start (an empty cloud), its bounds set by the first part

    def _write(self, points) -> None:
        """A new file of ``points`` (None: none), or ``points`` appended to the file."""
        laspy = _laspy()
        try:
            if points is not None and self.count:
                with laspy.open(self.path, mode="a") as appender:
                    appender.append_points(points)
                return
            # the first part makes the file anew: an appender only widens the header's bounds, from an empty
            # file's zeros
            with laspy.open(self.path, mode="w", header=self.header,
                            do_compress=self.path.lower().endswith(".laz")) as writer:
                if points is not None:
                    writer.write_points(points)
        except OSError as err:
            raise OutputError(f"Cannot write the point cloud {self.path}: {err}.",
                              "Choose a folder you can write to, with room for the cloud.") from err

    def append(self, x, y, z, intensity=None, extra: Mapping[str, np.ndarray] | None = None) -> None:
        """Append points (x, y, z finite, in the file's CRS; intensity 0 .. 65535; the extra dimensions)."""
        laspy = _laspy()
        x, y, z = (np.asarray(v, np.float64).ravel() for v in (x, y, z))
        n = x.size
        if n == 0:
            return
        if not (np.isfinite(x) & np.isfinite(y) & np.isfinite(z)).all():
            raise OutputError("Some points have non-finite coordinates; LAS cannot hold them.", "Remove them first.")
        points = laspy.ScaleAwarePointRecord.zeros(n, header=self.header)
        points.x, points.y, points.z = x, y, z
        points.return_number = np.ones(n, np.uint8)
        points.number_of_returns = np.ones(n, np.uint8)
        if intensity is not None:
            points.intensity = np.asarray(intensity).ravel().astype(np.uint16)
        extra = dict(extra or {})
        for name in self.extra:
            values = np.asarray(extra.get(name, np.full(n, np.nan)), np.float32).ravel()
            if values.size != n:
                raise InputError(f"The extra dimension {name!r} has {values.size} values for {n} points.")
            points[name] = values
        self._write(points)
        self.count += n
