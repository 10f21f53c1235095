"""Which optional Python packages are importable, and how to install the rest.

numpy, scipy, GDAL and pyproj come with every QGIS.  numba, OpenCV and laspy
often do not; the plugin loads without them and the algorithms that need them
say so (``canExecute``) instead of failing with a traceback.

dask and distributed are optional for one feature only (running tiles on a Dask
cluster, ``DASK_SCHEDULER``): their entries carry ``only_for``, and
:func:`find_missing` leaves them out unless they are asked for by name, so the
plugin does not warn about them at load.  :mod:`.parallel` raises a
:class:`~.errors.DependencyError` with the pip command when a scheduler is
given without them.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from dataclasses import dataclass

__all__ = ["DEPENDENCIES", "Dependency", "externally_managed", "find_missing", "is_available", "pip_command",
           "qgis_python"]


@dataclass(frozen=True)
class Dependency:
    """An optional package: its import name, its pip requirement, what it is for.

    ``only_for`` names the one feature that needs it (empty: the plugin's algorithms
    in general); such a package is reported as optional, never as missing.
    """

    module: str
    requirement: str
    purpose: str
    only_for: str = ""
    #: the version the suite is run with (requirements*.txt pin the same): the install hint asks for it
    tested: str = ""

    @property
    def pinned(self) -> str:
        """The pip requirement with the tested version (``numba==0.68.1``)."""
        return f"{self.requirement}=={self.tested}" if self.tested else self.requirement


DEPENDENCIES: dict[str, Dependency] = {
    "numba": Dependency("numba", "numba", "fast compiled kernels (rendering, matching)", tested="0.68.1"),
    "cv2": Dependency("cv2", "opencv-python-headless", "image filtering and resampling", tested="4.11.0.86"),
    "laspy": Dependency("laspy", "laspy[lazrs]", "LAS/LAZ point clouds", tested="2.7.0"),
    "dask": Dependency("dask", "dask", "running tiles on a Dask cluster", only_for="DASK_SCHEDULER",
                       tested="2026.11.0"),
    "distributed": Dependency("distributed", "distributed", "running tiles on a Dask cluster",
                              only_for="DASK_SCHEDULER", tested="2026.11.0"),
}


def is_available(module: str) -> bool:
    """True when ``module`` can be imported (without importing it).

    A module set to ``None`` in ``sys.modules`` counts as missing, as it does
    for ``import``.
    """
    if module in sys.modules:
        return sys.modules[module] is not None
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def find_missing(modules: list[str] | tuple[str, ...] | None = None) -> list[Dependency]:
    """The dependencies among ``modules`` not importable.

    The default is every dependency the algorithms need in general, i.e. all but those
    with ``only_for`` (dask, distributed), which are checked where their feature is used.
    """
    names = [m for m, d in DEPENDENCIES.items() if not d.only_for] if modules is None else list(modules)
    unknown = [m for m in names if m not in DEPENDENCIES]
    if unknown:
        raise KeyError(f"unknown optional dependencies: {unknown}")
    return [DEPENDENCIES[m] for m in names if not is_available(m)]


def qgis_python() -> str:
    """The interpreter of QGIS's own Python (the one the plugin runs in), for the pip command.

    Not ``sys.executable``: inside QGIS that is the QGIS program, or whatever ``python3`` came first
    on PATH when QGIS started (a pyenv shim, a conda or virtual environment).  The interpreter that
    owns this Python's standard library sits in its base prefix: ``<prefix>/bin/python3.X`` on Linux
    and macOS (``/usr/bin/python3.11`` for Debian's QGIS), ``<prefix>\\python.exe`` on Windows.
    """
    version = f"{sys.version_info.major}.{sys.version_info.minor}"
    prefix = getattr(sys, "base_exec_prefix", None) or sys.exec_prefix
    candidates = [os.path.join(prefix, "python.exe")] if sys.platform.startswith("win") else [
        os.path.join(prefix, "bin", f"python{version}"), os.path.join(prefix, "bin", "python3")]
    for candidate in candidates:
        if os.path.exists(candidate):
            return candidate
    return "python3"


def externally_managed() -> bool:
    """True when the distribution marks this Python as managed by its package manager (PEP 668: an
    ``EXTERNALLY-MANAGED`` file beside the standard library; Debian 12 and 13, Ubuntu 23.04 on).  pip then
    refuses ``--user`` installs unless told ``--break-system-packages``."""
    stdlib = os.path.dirname(os.__file__)  # the base interpreter's, in a virtual environment too
    return os.path.isfile(os.path.join(stdlib, "EXTERNALLY-MANAGED"))


def pip_command(missing: list[Dependency], platform: str | None = None,
                managed: bool | None = None) -> str:
    """The command that installs ``missing`` into QGIS's Python.

    The packages at the versions the suite runs with, and numpy pinned to the installed version: numpy
    (like GDAL, scipy, matplotlib) is QGIS's own, and pip may only pick packages that fit it (an unpinned
    install could pull another numpy, which breaks GDAL's and QGIS's numpy-based modules).

    On Linux the packages go to the user's site-packages (``--user``: ``~/.local``, which QGIS's Python
    reads; nothing of the system changes).  Where the distribution marks its Python as externally managed
    (PEP 668, ``managed``; default: as this Python is), pip refuses that without
    ``--break-system-packages``: with ``--user`` and numpy pinned, the flag writes nothing outside
    ``~/.local`` (tried on Debian 12 and 13: numba, OpenCV and laspy installed, the system's numpy kept).
    """
    if not missing:
        return ""
    import numpy

    platform = platform or sys.platform
    reqs = " ".join(f'"{d.pinned}"' for d in missing)
    pin = f'"numpy=={numpy.__version__}"'
    if platform.startswith("win"):
        return f"python -m pip install {reqs} {pin}   (in the OSGeo4W Shell)"
    if managed is None:
        managed = externally_managed()
    flags = "--user --break-system-packages" if managed else "--user"
    return f'"{qgis_python()}" -m pip install {flags} {reqs} {pin}'
