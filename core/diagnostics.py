"""Check the installation: versions of the libraries and a working self-test each.

Used by ``sarstereo:checkinstallation`` and by ``make demo``; a user who sends
its report with a bug shows exactly what their QGIS Python has.
"""

from __future__ import annotations

import os
import platform
import sys
import tempfile
import time
from dataclasses import dataclass, field

import numpy as np

from . import _jit
from .dependencies import DEPENDENCIES, find_missing, pip_command
from .progress import Progress, check_cancelled, ensure_progress
from .report import Report

__all__ = ["Check", "InstallationReport", "check_installation", "installation_report"]


@dataclass
class Check:
    """One line of the installation check."""

    name: str
    ok: bool
    version: str
    detail: str
    seconds: float = 0.0


@dataclass
class InstallationReport:
    checks: list[Check] = field(default_factory=list)
    #: the command that installs the missing packages the algorithms need ("" when none is missing)
    pip: str = ""
    #: the command that installs the missing packages of optional features (dask, distributed)
    optional_pip: str = ""

    @property
    def failed(self) -> list[Check]:
        return [c for c in self.checks if not c.ok]


def _timed(name, func) -> Check:
    start = time.perf_counter()
    try:
        version, detail = func()
        ok = True
    except Exception as err:  # a failed check is a result, not a crash
        version, detail, ok = "", f"{type(err).__name__}: {err}", False
    return Check(name, ok, version, detail, time.perf_counter() - start)


def _check_numpy():
    a = np.arange(12.0).reshape(3, 4)
    if not np.allclose(a @ a.T, np.einsum("ij,kj->ik", a, a)):
        raise RuntimeError("numpy matrix product disagrees with einsum")
    major = int(np.__version__.split(".")[0])
    note = "" if major < 2 else " (numpy 2 with a QGIS built for numpy 1 breaks GDAL's arrays)"
    return np.__version__, "matrix product verified" + note


def _check_scipy():
    import scipy
    from scipy import linalg

    m = np.array([[4.0, 1.0], [1.0, 3.0]])
    x = linalg.solve(m, np.array([1.0, 2.0]))
    if not np.allclose(m @ x, [1.0, 2.0]):
        raise RuntimeError("scipy.linalg.solve gave a wrong answer")
    return scipy.__version__, "linear solve verified"


def _check_gdal():
    from osgeo import gdal

    gdal.UseExceptions()
    for driver in ("GTiff", "VRT", "MEM", "PNG"):
        if gdal.GetDriverByName(driver) is None:
            raise RuntimeError(f"GDAL driver {driver} is missing")
    # A tiny raster with an affine-like RPC: sample = 50 + 50*lon_n, line = 50 - 50*lat_n.
    ds = gdal.GetDriverByName("MEM").Create("", 100, 100, 1, gdal.GDT_Byte)
    num = ["0"] * 20
    rpc = {
        "LINE_OFF": "50", "SAMP_OFF": "50", "LAT_OFF": "45", "LONG_OFF": "7",
        "HEIGHT_OFF": "0", "LINE_SCALE": "50", "SAMP_SCALE": "50", "LAT_SCALE": "0.01",
        "LONG_SCALE": "0.01", "HEIGHT_SCALE": "100",
        "LINE_NUM_COEFF": " ".join(["0", "0", "-1"] + num[3:]),
        "LINE_DEN_COEFF": " ".join(["1"] + num[1:]),
        "SAMP_NUM_COEFF": " ".join(["0", "1"] + num[2:]),
        "SAMP_DEN_COEFF": " ".join(["1"] + num[1:]),
    }
    ds.SetMetadata(rpc, "RPC")
    tr = gdal.Transformer(ds, None, ["METHOD=RPC"])
    ok, (col, row, _) = tr.TransformPoint(1, 7.005, 44.995, 0.0)  # ground -> pixel
    # GDAL pixel coordinates are corner based: the RPC's sample 75 is column 75.5.
    if not ok or abs(col - 75.5) > 1e-6 or abs(row - 75.5) > 1e-6:
        raise RuntimeError(f"GDAL RPC transformer gave ({col}, {row}), expected (75.5, 75.5)")
    return gdal.__version__, "drivers GTiff/VRT/MEM/PNG; RPC transformer verified"


def _check_proj():
    import pyproj

    tr = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32632", always_xy=True)
    x, y = tr.transform(9.0, 48.0)  # central meridian of zone 32: easting is 500 km
    if abs(x - 500000.0) > 1e-3:
        raise RuntimeError(f"UTM easting on the central meridian is {x}, expected 500000")
    return f"{pyproj.__version__} (PROJ {pyproj.proj_version_str})", "UTM transform verified"


@_jit.jit(cache=False)
def _numba_probe(a):
    total = 0.0
    for i in range(a.shape[0]):
        total += a[i] * a[i]
    return total


def _check_numba():
    if not _jit.HAVE_NUMBA:
        raise RuntimeError("not installed")
    import numba

    a = np.linspace(0.0, 1.0, 1001)
    if abs(_numba_probe(a) - float(a @ a)) > 1e-9:
        raise RuntimeError("a compiled kernel disagrees with numpy")
    cache = _jit.cache_dir()
    writable = cache.is_dir() and os.access(cache, os.W_OK)
    state = "writable" if writable else "NOT writable"
    return numba.__version__, f"kernel compiled and verified; cache {cache} ({state})"


def _check_cv2():
    import cv2

    img = np.zeros((32, 32), np.float32)
    img[16, 16] = 1.0
    out = cv2.GaussianBlur(img, (5, 5), 1.0)
    if abs(float(out.sum()) - 1.0) > 1e-4:
        raise RuntimeError("Gaussian blur does not preserve the sum")
    return cv2.__version__, "filtering verified"


def _check_laspy():
    import laspy

    path = os.path.join(tempfile.mkdtemp(prefix="sarstereo-check-"), "probe.las")
    try:
        las = laspy.LasData(laspy.LasHeader(point_format=6, version="1.4"))
        las.x = np.array([1.0, 2.0])
        las.y = np.array([3.0, 4.0])
        las.z = np.array([5.0, 6.0])
        las.write(path)
        back = laspy.read(path)
        if not np.allclose(back.z, [5.0, 6.0]):
            raise RuntimeError("LAS round trip changed the heights")
    finally:
        if os.path.exists(path):
            os.remove(path)
        os.rmdir(os.path.dirname(path))
    return laspy.__version__, "LAS 1.4 write/read verified"


_CHECKS = [
    ("numpy", _check_numpy),
    ("scipy", _check_scipy),
    ("GDAL", _check_gdal),
    ("pyproj / PROJ", _check_proj),
    ("numba", _check_numba),
    ("OpenCV (cv2)", _check_cv2),
    ("laspy", _check_laspy),
]


def check_installation(progress: Progress | None = None) -> InstallationReport:
    """Run every check; returns the results (a failing check does not raise)."""
    progress = ensure_progress(progress)
    result = InstallationReport()
    for i, (name, func) in enumerate(_CHECKS):
        check_cancelled(progress)
        check = _timed(name, func)
        result.checks.append(check)
        progress.log(f"{name}: {'ok' if check.ok else 'FAILED'} {check.version} {check.detail}".strip())
        progress((i + 1) / len(_CHECKS))
    result.pip = pip_command(find_missing())
    result.optional_pip = pip_command(_missing_optional())
    return result


def _missing_optional():
    """The missing packages that only one feature needs (``Dependency.only_for``: dask, distributed)."""
    return find_missing([m for m, d in DEPENDENCIES.items() if d.only_for])


def installation_report(result: InstallationReport, extra: dict[str, str] | None = None) -> Report:
    """The HTML report of an installation check."""
    rep = Report("SAR-Optical Stereo: installation check",
                 subtitle=f"Python {platform.python_version()} on {platform.platform()}")
    info = {"Python executable": sys.executable}
    info.update(extra or {})
    rep.add_key_values(info, caption="Environment")
    rep.add_table(
        ["component", "status", "version", "self-test", "time (ms)"],
        [[c.name, "ok" if c.ok else "FAILED", c.version, c.detail, f"{1e3 * c.seconds:.1f}"]
         for c in result.checks],
        caption="Components",
    )
    missing = find_missing()
    if missing:
        rep.add_paragraph(
            "Missing packages: " + ", ".join(d.requirement for d in missing)
            + ". Algorithms that need them are disabled. Install them with: " + result.pip,
            kind="error",
        )
    optional = _missing_optional()
    if optional:
        features = ", ".join(sorted({d.only_for for d in optional}))
        rep.add_paragraph(
            "Not installed, optional: " + ", ".join(d.requirement for d in optional)
            + f", needed only for {features}. Install them with: " + pip_command(optional),
            kind="note",
        )
    rep.add_table(
        ["package", "used for", "needed", "installed"],
        [[d.requirement, d.purpose, f"optional, only for {d.only_for}" if d.only_for else "by its algorithms",
          d not in missing and d not in optional] for d in DEPENDENCIES.values()],
        caption="Optional packages",
    )
    return rep
