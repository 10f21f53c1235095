"""Rigorous SAR sensor geometry: orbits, the range-Doppler model and product readers.

The sensor model verbs (vectorised over numpy arrays of any broadcastable shape)::

    geometry = read_sar_metadata(path)              # Sentinel-1, TerraSAR-X, generic JSON
    col, row = geometry.project(lon, lat, h)        # GDAL pixel convention
    lon, lat = geometry.localise(col, row, h)
"""

from .generic import read_generic_json, write_generic_json
from .geometry import DopplerCentroid, GroundRangeConversion, SarGeometry
from .orbit import Orbit, format_utc, parse_utc
from .readers import KNOWN_FORMATS, read_sar_metadata
from .sentinel1 import GeolocationGrid, read_sentinel1, read_sentinel1_product
from .terrasarx import read_terrasarx

__all__ = [
    "KNOWN_FORMATS",
    "DopplerCentroid",
    "GeolocationGrid",
    "GroundRangeConversion",
    "Orbit",
    "SarGeometry",
    "format_utc",
    "parse_utc",
    "read_generic_json",
    "read_sar_metadata",
    "read_sentinel1",
    "read_sentinel1_product",
    "read_terrasarx",
    "write_generic_json",
]
