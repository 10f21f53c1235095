"""Parameter helpers shared by the algorithms (mapping only, no numerics)."""

from __future__ import annotations

import numpy as np
from qgis.core import (
    QgsProcessingException,
    QgsProcessingParameterEnum,
    QgsProcessingParameterRasterDestination,
)
from qgis.PyQt.QtCore import QT_TRANSLATE_NOOP, QCoreApplication

from ...core.vertical import VERTICAL_DATUMS
from ..qgis_compat import FLAG_ADVANCED, FLAG_OPTIONAL

#: the vertical datums a DEM, cloud or reference parameter offers ("auto": what the file declares), in this order
DATUMS = ["auto", *VERTICAL_DATUMS]
#: the vertical datums an output's heights can be given in
OUTPUT_DATUMS = list(VERTICAL_DATUMS)

_CTX = "SarStereoParameters"
_MSG = {
    "unreadable": QT_TRANSLATE_NOOP("SarStereoParameters", "The {what} could not be read."),
    "fields": QT_TRANSLATE_NOOP("SarStereoParameters",
                                "The {what} lacks the field(s) {missing}; it has {have}. Name the columns {need}."),
    "number": QT_TRANSLATE_NOOP("SarStereoParameters", "Row {row} of the {what}: {field} = {value!r} is not a number."),
    "empty": QT_TRANSLATE_NOOP("SarStereoParameters", "The {what} is empty."),
    "missing": QT_TRANSLATE_NOOP("SarStereoParameters", "Row {row} of the {what} has no value in field {field}."),
    "flag": QT_TRANSLATE_NOOP("SarStereoParameters",
                              "Row {row} of the {what}: {field} = {value!r} is neither yes/no, true/false nor 1/0."),
    "aoi": QT_TRANSLATE_NOOP("SarStereoParameters", "The area of interest (AOI) is empty."),
    "window": QT_TRANSLATE_NOOP("SarStereoParameters",
                                "WINDOW = {w!r} is not col_off,row_off,width,height "
                                "(four numbers in reference pixels)."),
}
_TRUE = {"1", "true", "yes", "y", "t", "on"}
_FALSE = {"0", "false", "no", "n", "f", "off"}


def _message(key: str) -> str:
    return QCoreApplication.translate(_CTX, _MSG[key])


class VrtDestination(QgsProcessingParameterRasterDestination):
    """A raster output that defaults to a VRT (a light wrapper that references its source).

    Any other extension (e.g. .tif) gets a full GeoTIFF copy instead.
    """

    def defaultFileExtension(self):  # noqa: N802
        return "vrt"

    def clone(self):
        copy = VrtDestination(self.name(), self.description(), self.defaultValue(),
                              bool(self.flags() & FLAG_OPTIONAL),
                              self.createByDefault())
        copy.setFlags(self.flags())
        copy.setHelp(self.help())
        return copy


def enum_parameter(name: str, description: str, options, default: str, optional: bool = False,
                   advanced: bool = False) -> QgsProcessingParameterEnum:
    """An enum parameter whose values are its option names (``PRESET=small`` in qgis_process, batch and models).

    ``options`` are untranslated names (what a user types); the help string says what each means.
    """
    param = QgsProcessingParameterEnum(name, description, options=list(options), allowMultiple=False,
                                       defaultValue=default, optional=optional, usesStaticStrings=True)
    if advanced:
        param.setFlags(param.flags() | FLAG_ADVANCED)
    return param


def enum_value(algorithm, parameters, name: str, context) -> str:
    """The option name chosen for an enum parameter made by :func:`enum_parameter`."""
    return algorithm.parameterAsEnumString(parameters, name, context)


def optional_number(algorithm, parameters, name: str, context) -> float | None:
    """A number parameter's value, or None when it was left empty."""
    if parameters.get(name) in (None, ""):
        return None
    return algorithm.parameterAsDouble(parameters, name, context)


def open_dem(algorithm, parameters, name: str, datum_name: str, context, feedback):
    """The optional DEM parameter as a :class:`core.io.dem.Dem` (its datum note logged), or None."""
    from ...core.io.dem import Dem
    from ..layers import raster_parameter_source

    path = raster_parameter_source(algorithm, parameters, name, context)
    if path is None:
        return None, None
    dem = Dem.open(path, vertical_datum=enum_value(algorithm, parameters, datum_name, context))
    if dem.datum_note:
        feedback.pushInfo(dem.datum_note)
    return dem, path


def window_and_box(algorithm, parameters, context, window: str = "WINDOW", aoi: str = "AOI"):
    """``(window, box)``: the pixel window (col_off, row_off, width, height as floats) of a string parameter, and
    the lon/lat box (lon_min, lat_min, lon_max, lat_max) of an extent parameter; None for each left empty."""
    from qgis.core import QgsCoordinateReferenceSystem

    text = algorithm.parameterAsString(parameters, window, context).strip()
    box = None
    if parameters.get(aoi) not in (None, ""):
        extent = algorithm.parameterAsExtent(parameters, aoi, context, QgsCoordinateReferenceSystem("EPSG:4326"))
        if extent.isNull() or extent.isEmpty():
            raise QgsProcessingException(_message("aoi"))
        box = (extent.xMinimum(), extent.yMinimum(), extent.xMaximum(), extent.yMaximum())
    if not text:
        return None, box
    parts = [p for p in text.replace(";", ",").replace(" ", ",").split(",") if p]
    try:
        if len(parts) != 4:
            raise ValueError
        return tuple(float(p) for p in parts), box
    except ValueError:
        raise QgsProcessingException(_message("window").format(w=text)) from None


def advanced(param):
    """Mark a parameter as advanced (shown under 'Advanced parameters' in the dialog); returns it."""
    param.setFlags(param.flags() | FLAG_ADVANCED)
    return param


def table_columns(source, required: list[str], optional: list[str] = (), what: str = "table"):
    """Read numeric columns of a feature source (table, CSV, layer) into numpy arrays.

    Field names match case-insensitively.  Missing required fields, non-numeric
    cells and empty tables raise QgsProcessingException naming the problem.

    Returns:
        dict name -> float64 array (optional fields only when present), plus
        ``"_fid"``: the feature ids (for messages).
    """
    if source is None:
        raise QgsProcessingException(_message("unreadable").format(what=what))
    fields = {f.name().lower(): f.name() for f in source.fields()}
    missing = [name for name in required if name.lower() not in fields]
    if missing:
        message = _message("fields")
        raise QgsProcessingException(message.format(
            what=what, missing=", ".join(missing), have=", ".join(fields.values()) or "none",
            need=", ".join(required)))
    names = list(required) + [n for n in optional if n.lower() in fields]
    values = {n: [] for n in names}
    fids = []
    for feature in source.getFeatures():
        fids.append(feature.id())
        for name in names:
            raw = feature[fields[name.lower()]]
            try:
                value = float(raw) if raw not in (None, "") else np.nan
            except (TypeError, ValueError) as err:
                message = _message("number")
                raise QgsProcessingException(message.format(row=len(fids), what=what, field=name, value=raw)) \
                    from err
            values[name].append(value)
    if not fids:
        raise QgsProcessingException(_message("empty").format(what=what))
    out = {n: np.asarray(v, np.float64) for n, v in values.items()}
    for name in required:
        bad = ~np.isfinite(out[name])
        if bad.any():
            message = _message("missing")
            raise QgsProcessingException(message.format(row=int(np.nonzero(bad)[0][0]) + 1, what=what, field=name))
    out["_fid"] = np.asarray(fids)
    return out


def tie_point_table(source, what: str = "tie point table", require_h: bool = False):
    """Tie points from a table or layer with fields ref_col, ref_row, tgt_col, tgt_row (px, GDAL convention) and
    optionally id, enabled (yes/no, 1/0; empty: yes) and h (m, ellipsoidal; empty: unknown).

    Returns a :class:`core.adjustment.TiePoints`; missing fields and non-numbers are named.
    """
    from ...core.adjustment import TiePoints

    required = ["ref_col", "ref_row", "tgt_col", "tgt_row"] + (["h"] if require_h else [])
    cols = table_columns(source, required, optional=[] if require_h else ["h"], what=what)
    fields = {f.name().lower(): f.name() for f in source.fields()}
    ids, enabled = [], []
    for n, feature in enumerate(source.getFeatures(), 1):
        ids.append(str(feature[fields["id"]]) if "id" in fields and feature[fields["id"]] not in (None, "")
                   else str(feature.id()))
        if "enabled" in fields:
            raw = feature[fields["enabled"]]
            text = "" if raw is None else str(raw).strip().lower()
            if text in ("", "null") or text in _TRUE:
                enabled.append(True)
            elif text in _FALSE:
                enabled.append(False)
            else:
                raise QgsProcessingException(_message("flag").format(row=n, what=what, field="enabled", value=raw))
        else:
            enabled.append(True)
    return TiePoints(np.array(ids, dtype=object), cols["ref_col"], cols["ref_row"], cols["tgt_col"], cols["tgt_row"],
                     cols.get("h"), np.array(enabled, bool))
