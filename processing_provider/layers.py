"""QGIS layers -> names GDAL opens: the one place the plugin turns a layer into a file.

Algorithms and the GUI never read image sizes or sensor metadata from a QGIS
layer: QGIS shows rasters with GCPs or an RPC through a warped view whose size
is not the image's.  They take the file behind the layer and read it with GDAL
in ``core``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsProcessingException,
    QgsProviderRegistry,
    QgsRasterLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QT_TRANSLATE_NOOP, QCoreApplication

from ..core.io.raster import is_gdal_connection

#: the messages, marked for pylupdate (it does not see through a wrapper's variable)
_MSG = {
    "provider": QT_TRANSLATE_NOOP("SarStereoLayers", "The layer {name} is read by the {provider} provider, not from "
                                                     "a file GDAL opens; save it as a GeoTIFF first."),
    "numbers": QT_TRANSLATE_NOOP("SarStereoLayers", "Point {id}: {c}/{r} are not numbers."),
    "geometry": QT_TRANSLATE_NOOP("SarStereoLayers", "Point {id} has no point geometry, and the {what} have no "
                                                     "pixel fields (they have {have})."),
    "none": QT_TRANSLATE_NOOP("SarStereoLayers", "none"),
    "empty": QT_TRANSLATE_NOOP("SarStereoLayers", "The {what} table is empty."),
    "fields": QT_TRANSLATE_NOOP("SarStereoLayers", "fields {c}/{r}"),
    "geometries": QT_TRANSLATE_NOOP("SarStereoLayers", "point geometries ({})"),
}


def _tr(key: str) -> str:
    return QCoreApplication.translate("SarStereoLayers", _MSG[key])


def gdal_source(layer) -> str:
    """The name GDAL opens for a raster layer: a path, a ``/vsi...`` path or ``GPKG:file:table``.

    QGIS's layer source may carry provider options (``|option:...``) that GDAL does not take as
    a name; the URI is decoded and rebuilt.  Open options are not kept (none of the formats the
    plugin reads needs one).

    Raises:
        QgsProcessingException: the layer is not read by GDAL (a web service, a database layer).
    """
    if layer.providerType() != "gdal":
        raise QgsProcessingException(_tr("provider").format(name=layer.name(), provider=layer.providerType()))
    source = layer.source()
    parts = QgsProviderRegistry.instance().decodeUri("gdal", source)
    path = parts.get("path") or source
    name = f"{parts.get('vsiPrefix') or ''}{path}{parts.get('vsiSuffix') or ''}"
    layer_name = parts.get("layerName")
    if layer_name:
        name = f"GPKG:{name}:{layer_name}"  # the GeoPackage raster table (the only layer name GDAL rasters have)
    return name


def raster_parameter_source(algorithm, parameters, name: str, context) -> str | None:
    """The GDAL name of a raster-layer parameter's value (a layer, a layer id or a file path), or None.

    A file path is taken as it is, without loading it as a QGIS layer: QGIS prints a GDAL error
    ("Unable to compute a transformation ...") whenever it loads a raster in pixel space, which is
    what a SAR image in its own geometry is, and the algorithms read the file with GDAL anyway.
    """
    value = parameters.get(name)
    if isinstance(value, str) and value and not (context.project() and context.project().mapLayer(value)):
        text = value.strip()
        if Path(text).is_file() or is_gdal_connection(text):
            return text
    layer = algorithm.parameterAsRasterLayer(parameters, name, context)
    if layer is None:
        return None
    return gdal_source(layer)


def raster_layer_source(layer: QgsRasterLayer) -> str:
    """:func:`gdal_source` for the GUI (same rules)."""
    return gdal_source(layer)


def points_as_pixels(source, mapping, context, pixel_fields=None, id_fields=("id",), what: str = "points",
                     hint: str = ""):
    """``(ids, cols, rows, how)`` of a table or point layer: the pixels of its fields ``pixel_fields`` (col, row
    names), or, where those are None, of its point geometries through ``mapping`` (a
    ``core.io.display.DisplayMapping``: the raster's display coordinates, transformed from the layer's CRS).
    ``ids``: the first of ``id_fields`` the table has, else the feature ids; ``how`` says which were read;
    ``hint`` ends the message for a feature without a point geometry."""
    fields = {f.name().lower(): f.name() for f in source.fields()}
    id_field = next((fields[n] for n in id_fields if n in fields), None)
    transform = None
    if pixel_fields is None and mapping.kind != "pixel" and mapping.crs and source.sourceCrs().isValid():
        transform = QgsCoordinateTransform(source.sourceCrs(), QgsCoordinateReferenceSystem(mapping.crs),
                                           context.transformContext())
    ids, cols, rows = [], [], []
    for feature in source.getFeatures():
        raw = feature[id_field] if id_field else None
        ident = str(raw) if raw not in (None, "") else str(feature.id())
        if pixel_fields is not None:
            try:
                cols.append(float(feature[pixel_fields[0]]))
                rows.append(float(feature[pixel_fields[1]]))
            except (TypeError, ValueError) as err:
                raise QgsProcessingException(_tr("numbers").format(
                    id=ident, c=pixel_fields[0], r=pixel_fields[1])) from err
        else:
            geom = feature.geometry()
            if geom.isNull() or geom.type() != QgsWkbTypes.GeometryType.PointGeometry:
                raise QgsProcessingException(
                    _tr("geometry").format(id=ident, what=what, have=", ".join(fields.values()) or _tr("none"))
                    + (f" {hint}" if hint else ""))
            pt = geom.asPoint() if not geom.isMultipart() else geom.asMultiPoint()[0]
            if transform is not None:
                pt = transform.transform(pt)
            c, r = mapping.to_pixel(pt.x(), pt.y())
            cols.append(float(c))
            rows.append(float(r))
        ids.append(ident)
    if not ids:
        raise QgsProcessingException(_tr("empty").format(what=what))
    how = (_tr("fields").format(c=pixel_fields[0], r=pixel_fields[1]) if pixel_fields
           else _tr("geometries").format(mapping.describe()))
    return ids, np.array(cols, np.float64), np.array(rows, np.float64), how
