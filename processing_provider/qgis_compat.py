"""What QGIS 3.22 and 3.40 spell differently, spelled the way the running QGIS spells it.

Enum values:

QGIS 3.22 has these values as members of the classes that use them (``QgsProcessingParameterNumber.Double``,
whose scoped form is ``QgsProcessingParameterNumber.Type.Double``).  From QGIS 3.34-3.36 on they live in the
``Qgis`` namespace as fully scoped enums (``Qgis.ProcessingNumberParameterType.Double``) and the old names are
kept only as deprecated aliases, which QGIS 4 (Qt 6) is to drop.  No spelling is common to 3.22 and a
Qt 6 QGIS, so each value is looked up once, the new ``Qgis`` enum first, the 3.22 name where that does not
exist.  (The Qt enums and the ``Qgis`` enums that 3.22 already has are written fully scoped in the code.)

Fields: :func:`new_field` makes a ``QgsField`` from a ``QMetaType`` on QGIS >= 3.38 (the ``QVariant``
constructor is deprecated there and goes with Qt 6), from a ``QVariant`` type before.  Band of a grey
renderer: :func:`grey_band` (``inputBand()`` on 3.40, ``grayBand()``, deprecated there, on 3.22).
"""

from __future__ import annotations

from qgis.core import (
    Qgis,
    QgsCoordinateReferenceSystem,
    QgsField,
    QgsMapLayerProxyModel,
    QgsPalLayerSettings,
    QgsProcessing,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterNumber,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QMetaType, QVariant

__all__ = [
    "FIELD_NUMERIC", "FILE_BEHAVIOUR_FILE", "FLAG_ADVANCED", "FLAG_OPTIONAL", "LABEL_PLACEMENT_LINE",
    "LAYER_FILTER_RASTER", "NUMBER_DOUBLE", "NUMBER_INTEGER", "SOURCE_VECTOR", "SOURCE_VECTOR_LINE",
    "SOURCE_VECTOR_POINT", "WKB_LINESTRING", "WKB_NO_GEOMETRY", "WKB_POINT", "WKT_PREFERRED", "MOVED", "new_field",
    "grey_band",
]


def _value(new: str, old_owner, old: str):
    """``Qgis.<new>`` (``"Enum.Member"``) where this QGIS has it, else ``old_owner.<old>`` (QGIS 3.22)."""
    enum_name, member = new.split(".")
    enum = getattr(Qgis, enum_name, None)
    if enum is not None and hasattr(enum, member):
        return getattr(enum, member)
    return getattr(old_owner, old)


#: name -> (the Qgis enum and member of QGIS >= 3.36, the class and member name of QGIS 3.22)
MOVED = {
    "NUMBER_DOUBLE": ("ProcessingNumberParameterType.Double", QgsProcessingParameterNumber, "Double"),
    "NUMBER_INTEGER": ("ProcessingNumberParameterType.Integer", QgsProcessingParameterNumber, "Integer"),
    "SOURCE_VECTOR": ("ProcessingSourceType.Vector", QgsProcessing, "TypeVector"),
    "SOURCE_VECTOR_POINT": ("ProcessingSourceType.VectorPoint", QgsProcessing, "TypeVectorPoint"),
    "SOURCE_VECTOR_LINE": ("ProcessingSourceType.VectorLine", QgsProcessing, "TypeVectorLine"),
    "FLAG_ADVANCED": ("ProcessingParameterFlag.Advanced", QgsProcessingParameterDefinition, "FlagAdvanced"),
    "FLAG_OPTIONAL": ("ProcessingParameterFlag.Optional", QgsProcessingParameterDefinition, "FlagOptional"),
    "FILE_BEHAVIOUR_FILE": ("ProcessingFileParameterBehavior.File", QgsProcessingParameterFile, "File"),
    "FIELD_NUMERIC": ("ProcessingFieldParameterDataType.Numeric", QgsProcessingParameterField, "Numeric"),
    "LAYER_FILTER_RASTER": ("LayerFilter.RasterLayer", QgsMapLayerProxyModel, "RasterLayer"),
    "WKB_POINT": ("WkbType.Point", QgsWkbTypes, "Point"),
    "WKB_NO_GEOMETRY": ("WkbType.NoGeometry", QgsWkbTypes, "NoGeometry"),
    "WKB_LINESTRING": ("WkbType.LineString", QgsWkbTypes, "LineString"),
    "LABEL_PLACEMENT_LINE": ("LabelPlacement.Line", QgsPalLayerSettings, "Line"),
    "WKT_PREFERRED": ("CrsWktVariant.Preferred", QgsCoordinateReferenceSystem, "WKT_PREFERRED"),
}

NUMBER_DOUBLE = _value(*MOVED["NUMBER_DOUBLE"])
NUMBER_INTEGER = _value(*MOVED["NUMBER_INTEGER"])
SOURCE_VECTOR = _value(*MOVED["SOURCE_VECTOR"])
SOURCE_VECTOR_POINT = _value(*MOVED["SOURCE_VECTOR_POINT"])
SOURCE_VECTOR_LINE = _value(*MOVED["SOURCE_VECTOR_LINE"])
FLAG_ADVANCED = _value(*MOVED["FLAG_ADVANCED"])
FLAG_OPTIONAL = _value(*MOVED["FLAG_OPTIONAL"])
FILE_BEHAVIOUR_FILE = _value(*MOVED["FILE_BEHAVIOUR_FILE"])
FIELD_NUMERIC = _value(*MOVED["FIELD_NUMERIC"])
LAYER_FILTER_RASTER = _value(*MOVED["LAYER_FILTER_RASTER"])
WKB_POINT = _value(*MOVED["WKB_POINT"])
WKB_NO_GEOMETRY = _value(*MOVED["WKB_NO_GEOMETRY"])
WKB_LINESTRING = _value(*MOVED["WKB_LINESTRING"])
LABEL_PLACEMENT_LINE = _value(*MOVED["LABEL_PLACEMENT_LINE"])
WKT_PREFERRED = _value(*MOVED["WKT_PREFERRED"])

#: the field types the plugin writes, QVariant's (QGIS 3.22) and QMetaType's (QGIS >= 3.38)
_META_TYPES = {
    QVariant.Type.Double: QMetaType.Type.Double, QVariant.Type.Int: QMetaType.Type.Int,
    QVariant.Type.LongLong: QMetaType.Type.LongLong, QVariant.Type.Bool: QMetaType.Type.Bool,
    QVariant.Type.String: QMetaType.Type.QString,
}
_FIELDS_FROM_META_TYPE = Qgis.QGIS_VERSION_INT >= 33800


def new_field(name: str, kind) -> QgsField:
    """A field of the QVariant type ``kind`` (one of those in ``_META_TYPES``), made as this QGIS wants."""
    if _FIELDS_FROM_META_TYPE:
        return QgsField(name, _META_TYPES[kind])
    return QgsField(name, kind)


def grey_band(renderer) -> int:
    """The band a single-band grey renderer shows."""
    return renderer.inputBand() if hasattr(renderer, "inputBand") else renderer.grayBand()
