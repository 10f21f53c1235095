"""QGIS enum values that moved between QGIS 3.22 and 3.40, spelled the way the running QGIS spells them.

QGIS 3.22 has these values as members of the classes that use them (``QgsProcessingParameterNumber.Double``,
whose scoped form is ``QgsProcessingParameterNumber.Type.Double``).  From QGIS 3.34-3.36 on they live in the
``Qgis`` namespace as fully scoped enums (``Qgis.ProcessingNumberParameterType.Double``) and the old names are
kept only as deprecated aliases, which QGIS 4 (Qt 6) is to drop.  No spelling is common to 3.22 and a
Qt 6 QGIS, so each value is looked up once, the new ``Qgis`` enum first, the 3.22 name where that does not
exist.  (The Qt enums and the ``Qgis`` enums that 3.22 already has are written fully scoped in the code.)
"""

from __future__ import annotations

from qgis.core import (
    Qgis,
    QgsCoordinateReferenceSystem,
    QgsMapLayerProxyModel,
    QgsPalLayerSettings,
    QgsProcessing,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterNumber,
    QgsWkbTypes,
)

__all__ = [
    "FIELD_NUMERIC", "FILE_BEHAVIOUR_FILE", "FLAG_ADVANCED", "FLAG_OPTIONAL", "LABEL_PLACEMENT_LINE",
    "LAYER_FILTER_RASTER", "NUMBER_DOUBLE", "NUMBER_INTEGER", "SOURCE_VECTOR", "SOURCE_VECTOR_LINE",
    "SOURCE_VECTOR_POINT", "WKB_LINESTRING", "WKB_NO_GEOMETRY", "WKB_POINT", "WKT_PREFERRED", "MOVED",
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
