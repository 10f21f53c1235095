"""Vertical datums: which one a CRS declares, heights from one into another, the CRS that says it.

The plugin knows three: WGS84 ellipsoidal heights (``"ellipsoid"``, EPSG:4979's), EGM96 geoid heights
(``"egm96"``, EPSG:5773, SRTM's) and EGM2008 geoid heights (``"egm2008"``, EPSG:3855, the Copernicus DEM's).
Geoid heights ``H`` and ellipsoidal heights ``h`` differ by the geoid undulation ``N`` at the point:
``h = H + N``; PROJ interpolates ``N`` in its geoid grid (EPSG:4326+5773 or EPSG:4326+3855 -> EPSG:4979).
Where that grid is not installed, :class:`~.errors.DependencyError` names it: PROJ would otherwise apply a
zero "ballpark" shift without a word.

A CRS declares a datum by its vertical part: a compound CRS (horizontal + vertical, e.g. EPSG:32632+5773)
by its vertical CRS, a 3-D geographic or projected CRS (EPSG:4979, ``CRS("EPSG:32632").to_3d()``) by its
ellipsoidal height axis; a 2-D CRS declares none.
"""

from __future__ import annotations

import os
import warnings

import numpy as np
from pyproj import CRS, Transformer
from pyproj.crs import CompoundCRS
from pyproj.transformer import TransformerGroup

from .errors import DependencyError, InputError
from .transform import transform_arrays

__all__ = ["DATUM_NAMES", "VERTICAL_CRS", "VERTICAL_DATUMS", "check_datum", "convert_heights",
           "crs_with_datum", "declared_datum", "geoid_transformer", "horizontal_crs"]

#: vertical datums, and the compound CRS of geoid heights on WGS84 lon/lat (None: ellipsoidal)
VERTICAL_DATUMS = {"ellipsoid": None, "egm96": "EPSG:4326+5773", "egm2008": "EPSG:4326+3855"}
#: the vertical CRS of each geoid datum
VERTICAL_CRS = {"egm96": "EPSG:5773", "egm2008": "EPSG:3855"}
DATUM_NAMES = {"ellipsoid": "WGS84 ellipsoidal heights", "egm96": "EGM96 geoid heights",
               "egm2008": "EGM2008 geoid heights"}
_ELLIPSOIDAL = "EPSG:4979"


def check_datum(datum, what: str = "the heights", auto: bool = False) -> str:
    """``datum`` lower-cased and stripped, or InputError where it is none of :data:`VERTICAL_DATUMS`
    (``"auto"`` also allowed with ``auto``)."""
    value = str(datum).strip().lower()
    if value in VERTICAL_DATUMS or (auto and value == "auto"):
        return value
    allowed = (["auto"] if auto else []) + list(VERTICAL_DATUMS)
    raise InputError(f"Unknown vertical datum {datum!r} of {what}.", f"Use one of {', '.join(allowed)}.")


def horizontal_crs(crs: CRS) -> CRS:
    """The horizontal part of a CRS: the first component of a compound CRS, the 2-D form of a 3-D one."""
    crs = crs if isinstance(crs, CRS) else CRS.from_user_input(crs)
    if crs.is_compound:
        return crs.sub_crs_list[0]
    if len(crs.axis_info) == 3 and (crs.is_projected or crs.is_geographic):
        return _to_2d(crs)
    return crs


def _to_2d(crs: CRS) -> CRS:
    """pyproj's ``to_2d()`` (pyproj >= 3.6); on older pyproj the PROJJSON without the height axes."""
    if hasattr(crs, "to_2d"):
        return crs.to_2d()
    d = crs.to_json_dict()  # pragma: no cover - pyproj < 3.6 (Debian 12's 3.4)
    for part in (d, d.get("base_crs") or {}):
        cs = part.get("coordinate_system")
        if cs and len(cs.get("axis", [])) == 3:
            cs["axis"] = cs["axis"][:2]
        if part.get("type") == "GeographicCRS" and "id" in part:
            part.pop("id")  # EPSG:4979 is the 3-D one
    d.pop("id", None)
    two = CRS.from_json_dict(d)
    auth = two.to_authority(min_confidence=90)
    return CRS.from_authority(*auth) if auth else two


def declared_datum(crs: CRS, what: str = "the file") -> str | None:
    """The vertical datum a CRS declares: ``"egm96"`` / ``"egm2008"`` (a compound CRS with that geoid),
    ``"ellipsoid"`` (a 3-D geographic or projected CRS, its third axis the ellipsoidal height), or None where
    it declares none (a 2-D CRS).

    Raises:
        InputError: a compound CRS whose vertical datum is none of the three (e.g. NAVD88, DHHN2016).
    """
    crs = crs if isinstance(crs, CRS) else CRS.from_user_input(crs)
    if crs.is_compound:
        names = []
        for sub in crs.sub_crs_list[1:]:
            names.append(sub.name or "")
            if sub.datum is not None:
                names.append(sub.datum.name or "")
        vertical = " ".join(names).upper()
        for name, token in (("egm2008", "EGM2008"), ("egm96", "EGM96")):
            if token in vertical:
                return name
        raise InputError(f"{what[:1].upper()}{what[1:]} declares the vertical datum "
                         f"{vertical.title() or 'of its compound CRS'}, which the plugin does not convert.",
                         "Give heights in ellipsoidal, EGM96 or EGM2008 heights, or state which of these they are "
                         "(the vertical datum parameter).")
    if (crs.is_geographic or crs.is_projected) and len(crs.axis_info) == 3:
        return "ellipsoid"
    return None


def crs_with_datum(crs: CRS, datum: str) -> CRS:
    """The CRS that says what the heights are: the horizontal part of ``crs`` made 3-D (ellipsoidal height
    axis, pyproj's ``to_3d()``) for ``"ellipsoid"``, or compound with EGM96 height (EPSG:5773) / EGM2008 height
    (EPSG:3855)."""
    datum = check_datum(datum)
    horizontal = horizontal_crs(crs)
    if datum == "ellipsoid":
        return horizontal.to_3d()
    vertical = CRS.from_user_input(VERTICAL_CRS[datum])
    return CompoundCRS(f"{horizontal.name} + {vertical.name}", [horizontal, vertical])


def _missing_grid(group: TransformerGroup, datum: str, purpose: str) -> DependencyError:
    grids = []
    for op in group.unavailable_operations:
        grids += [g.short_name for g in op.grids if not g.available and g.short_name]
    grid = grids[0] if grids else "the geoid grid"
    folder = os.environ.get("PROJ_DATA") or os.environ.get("PROJ_LIB") or "PROJ's data folder"
    return DependencyError(
        f"The {datum.upper()} geoid grid {grid} is not installed, so {DATUM_NAMES[datum]} cannot be converted "
        f"{purpose} (PROJ would silently apply no correction).",
        f"Download {grid} from https://cdn.proj.org/{grid} into {folder} (or install PROJ's proj-data package), "
        "or give the heights' true vertical datum.")


def geoid_transformer(datum: str, to_ellipsoid: bool = True,
                      purpose: str = "to ellipsoidal heights") -> Transformer | None:
    """lon, lat, geoid height -> lon, lat, ellipsoidal height (``to_ellipsoid``; else the inverse), or None
    for ``"ellipsoid"``; :class:`~.errors.DependencyError` naming the grid where it is missing."""
    src = VERTICAL_DATUMS[check_datum(datum)]
    if src is None:
        return None
    a, b = (src, _ELLIPSOIDAL) if to_ellipsoid else (_ELLIPSOIDAL, src)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pyproj warns about the missing grid; we raise instead
        group = TransformerGroup(a, b, always_xy=True)
    if not group.best_available or not group.transformers:
        raise _missing_grid(group, datum, purpose)
    return group.transformers[0]


def convert_heights(lon, lat, z, from_datum: str, to_datum: str) -> np.ndarray:
    """Heights ``z`` (m) at WGS84 ``lon``, ``lat`` (degrees) in ``from_datum``, given in ``to_datum``.

    Through the ellipsoidal height: ``h = H_from + N_from``, ``H_to = h - N_to`` (PROJ's grids). The same
    datum: a float64 copy. Non-finite heights stay NaN.
    """
    from_datum, to_datum = check_datum(from_datum), check_datum(to_datum)
    z = np.array(z, np.float64, copy=True)
    if from_datum == to_datum:
        return z
    lon, lat = np.asarray(lon, np.float64), np.asarray(lat, np.float64)
    h = z
    up = geoid_transformer(from_datum, True, f"to {DATUM_NAMES[to_datum]}")
    if up is not None:
        _, _, h = transform_arrays(up, lon, lat, z)
    down = geoid_transformer(to_datum, False, f"from {DATUM_NAMES[from_datum]}")
    if down is not None:
        _, _, h = transform_arrays(down, lon, lat, h)
    h = np.asarray(h, np.float64)
    h[~np.isfinite(h)] = np.nan
    return h
