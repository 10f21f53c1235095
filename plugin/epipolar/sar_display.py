"""SAR images on the canvas: which layers are SAR images, and a percentile stretch of their amplitude.

QGIS shows a single-band raster stretched between its minimum and maximum, which
leaves speckled SAR amplitude nearly black.  The dock gives every SAR layer it
shows (and every display copy it makes of one) a linear stretch between the 2nd
and 98th percentile of the amplitude, computed by ``core.io.stretch`` from a
decimated GDAL read of the file.  Which layers are SAR images is
``core.io.stretch.sar_evidence``'s rule, applied to the file behind the layer and,
for a display copy, to the raster holding its sensor model.

Pixels of exactly 0 are no echo (SAR products fill the area outside the swath
with 0 without declaring it as no-data, and QGIS's warped view of an RPC raster
fills around the footprint with 0): on a SAR layer without a no-data value of its
own, 0 becomes a user no-data value, so those areas are transparent instead of
black (``core.io.stretch`` leaves them out of the percentiles for the same reason).

The stretch is set once per layer (the layer remembers it in the custom property
:data:`STRETCH_PROPERTY`, which a saved project keeps), so a style the user sets
afterwards stays.  Only QGIS's single-band grey renderer is replaced; a layer the
user has given another renderer (pseudocolour...) is left alone.
"""

from __future__ import annotations

from qgis.core import QgsContrastEnhancement, QgsRasterMinMaxOrigin, QgsRasterRange, QgsSingleBandGrayRenderer

from ...core.errors import SarStereoError
from ...core.io.stretch import AmplitudeStretch, amplitude_stretch, sar_evidence
from ...core.rpc.io import read_raster_rpc
from ...processing_provider.qgis_compat import grey_band
from .controller import SENSOR_PROPERTY, layer_source, sensor_path

#: layer custom property holding the stretch the dock set (its description)
STRETCH_PROPERTY = "sarstereo/sar_stretch"
#: the percentiles of the amplitude the stretch runs between, %
STRETCH_PERCENTS = (2.0, 98.0)
#: QGIS's complex data types (it does not draw their pixels)
_COMPLEX_TYPES = (8, 9, 10, 11)  # Qgis.CInt16, CInt32, CFloat32, CFloat64

_cache: dict[tuple, object] = {}


def _cached(kind: str, layer, compute):
    key = (kind, layer.id(), layer.source(), str(layer.customProperty(SENSOR_PROPERTY) or ""))
    if key not in _cache:
        _cache[key] = compute()
    return _cache[key]


def layer_sar_evidence(layer) -> str:
    """Why the raster layer is a SAR image ("" where it is not, or where GDAL cannot read it)."""
    def compute() -> str:
        try:
            names = [layer_source(layer)]
            sensor = sensor_path(layer)
        except SarStereoError:
            return ""
        if sensor not in names:
            names.append(sensor)
        for name in names:
            try:
                evidence = sar_evidence(name)
            except SarStereoError:
                continue
            if evidence:
                return evidence
        return ""
    return _cached("sar", layer, compute)


def is_sar_layer(layer) -> bool:
    return bool(layer_sar_evidence(layer))


def has_sensor_model(layer) -> bool:
    """True where the layer's raster (or a display copy's original) carries an RPC the tool can use."""
    def compute() -> bool:
        try:
            read_raster_rpc(sensor_path(layer))
        except SarStereoError:
            return False
        return True
    return _cached("model", layer, compute)


def is_complex_layer(layer) -> bool:
    provider = layer.dataProvider()
    return provider is not None and int(provider.dataType(1)) in _COMPLEX_TYPES


def apply_sar_stretch(layer, force: bool = False) -> AmplitudeStretch | None:
    """Give a SAR layer the 2-98 % amplitude stretch; returns it, or None where nothing was changed.

    Nothing changes for a layer that is not a SAR image, that was stretched before
    (unless ``force``), whose renderer is not QGIS's single-band grey one, whose pixels
    are complex (QGIS 3.22 does not draw them; display copies show their amplitude), or
    that has no valid pixel to compute percentiles from.
    """
    if layer is None or not layer.isValid() or not is_sar_layer(layer):
        return None
    if layer.customProperty(STRETCH_PROPERTY) and not force:
        return None
    renderer = layer.renderer()
    if renderer is None or renderer.type() != "singlebandgray" or is_complex_layer(layer):
        return None
    band = grey_band(renderer)
    try:
        stretch = amplitude_stretch(layer_source(layer), band=band, low_percent=STRETCH_PERCENTS[0],
                                    high_percent=STRETCH_PERCENTS[1])
    except SarStereoError:
        return None
    if not stretch.high > stretch.low:
        return None
    provider = layer.dataProvider()
    enhancement = QgsContrastEnhancement(provider.dataType(band))
    enhancement.setContrastEnhancementAlgorithm(QgsContrastEnhancement.ContrastEnhancementAlgorithm.StretchToMinimumMaximum)
    enhancement.setMinimumValue(stretch.low)
    enhancement.setMaximumValue(stretch.high)
    gray = QgsSingleBandGrayRenderer(provider, band)
    gray.setContrastEnhancement(enhancement)
    origin = QgsRasterMinMaxOrigin()
    origin.setLimits(QgsRasterMinMaxOrigin.Limits.None_)  # user-defined: QGIS keeps the values
    gray.setMinMaxOrigin(origin)
    gray.setOpacity(renderer.opacity())
    layer.setRenderer(gray)
    if not provider.sourceHasNoDataValue(band) and not provider.userNoDataValues(band):
        provider.setUserNoDataValue(band, [QgsRasterRange(0.0, 0.0)])  # no echo: transparent, not black
    layer.setCustomProperty(STRETCH_PROPERTY, stretch.describe())
    layer.triggerRepaint()
    return stretch
