"""``sarstereo:despeckle``: speckle-filtered SAR amplitude in the image's own geometry, RPC kept."""

from __future__ import annotations

import math

from qgis.core import (
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterRasterLayer,
)

from ...core.io.outputs import refuse_overwrite
from ...core.sar.speckle import ENL_BLOCK, METHODS, despeckle_raster
from ..layers import raster_parameter_source
from ..qgis_compat import FLAG_OPTIONAL, NUMBER_DOUBLE, NUMBER_INTEGER
from .base import SarStereoAlgorithm
from .params import advanced, enum_parameter, enum_value


class GeoTiffDestination(QgsProcessingParameterRasterDestination):
    """A raster output written as GeoTIFF only (the dialog offers .tif)."""

    def defaultFileExtension(self):  # noqa: N802
        return "tif"

    def supportedOutputRasterLayerExtensions(self):  # noqa: N802
        return ["tif"]

    def clone(self):
        copy = GeoTiffDestination(self.name(), self.description(), self.defaultValue(),
                                  bool(self.flags() & FLAG_OPTIONAL),
                                  self.createByDefault())
        copy.setFlags(self.flags())
        copy.setHelp(self.help())
        return copy


class DespeckleAlgorithm(SarStereoAlgorithm):
    NAME = "despeckle"
    GROUP_ID = "utilities"

    INPUT = "INPUT"
    BAND = "BAND"
    METHOD = "METHOD"
    WINDOW = "WINDOW"
    LOOKS = "LOOKS"
    STRENGTH = "STRENGTH"
    OUTPUT = "OUTPUT"
    ENL_BEFORE = "ENL_BEFORE"
    ENL_AFTER = "ENL_AFTER"

    def displayName(self):  # noqa: N802
        return self.tr("Despeckle SAR image")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Filters the speckle of a SAR amplitude image (INPUT: linear amplitude, e.g. the VRT of "
            "sarstereo:sarrpc, a GRD measurement or the modulus of an SLC; not dB, not complex pixels) and writes "
            "the filtered amplitude as a float32 GeoTIFF (OUTPUT) of the same size and geometry: its RPC (in the "
            "GeoTIFF's .tif.aux.xml sidecar, exact to the last digit: keep the two files together), GCPs or "
            "geotransform and metadata, so that every algorithm takes it like the input.\n\n"
            "Band (BAND, default 1). Filter (METHOD): refined_lee (default; Lee 1981: the window is split into "
            "3 x 3 sub-windows, their gradients give the edge direction and the filter averages only in the "
            "half-window on the centre's side, so edges and lines stay sharp), lee (Lee 1980: the local-"
            "statistics MMSE filter in the square window; smooths more, blurs edges) or nlmeans (non-local "
            "means on the log amplitude, needs OpenCV). Window (WINDOW, px, odd, >= 3, default 7): the side of "
            "the Lee filters' window; for nlmeans the patch size (the search window is 3 times as large). "
            "Equivalent number of looks (LOOKS, default 1): of the input intensity (1 for single-look data, "
            "about 4.4 for Sentinel-1 IW GRD); it sets the speckle level the Lee filters remove (coefficient of "
            "variation 1 / sqrt(LOOKS)) and the log-mean correction of nlmeans. Strength (STRENGTH, nlmeans "
            "only, default 1): the filter's strength in units of the speckle level of LOOKS looks; larger "
            "smooths more.\n\n"
            "Results: the equivalent number of looks (ENL = mean^2 / variance of the intensity) before and after "
            "(ENL_BEFORE, ENL_AFTER) on the most homogeneous {block} x {block} px block of the input (the one of "
            "the lowest coefficient of variation); NaN where no block is fully valid. No-data pixels are left "
            "out of the filters and stay no-data."
        ).format(block=ENL_BLOCK)

    def initAlgorithm(self, config=None):  # noqa: N802
        def helped(param, text):
            param.setHelp(text)
            return param

        self.addParameter(helped(QgsProcessingParameterRasterLayer(
            self.INPUT, self.tr("SAR amplitude image (linear amplitude)")),
            self.tr("The SAR image to filter: linear amplitude (not dB, not complex), in its own geometry.")))
        # a number, not a band parameter: that one loads the image as a QGIS layer to check the value, and a SAR
        # image in its own geometry is then warped through its RPC (GDAL and PROJ errors in the log)
        self.addParameter(helped(QgsProcessingParameterNumber(
            self.BAND, self.tr("Band number"), type=NUMBER_INTEGER, defaultValue=1,
            minValue=1),
            self.tr("The band of the image to filter (1 = the first).")))
        self.addParameter(helped(enum_parameter(
            self.METHOD, self.tr("Filter (refined_lee, lee, nlmeans)"), METHODS, METHODS[0]),
            self.tr("refined_lee: edge-aligned Lee (keeps edges); lee: Lee's square-window MMSE filter; "
                    "nlmeans: non-local means on the log amplitude (OpenCV).")))
        self.addParameter(helped(QgsProcessingParameterNumber(
            self.WINDOW, self.tr("Window (px, odd)"), type=NUMBER_INTEGER,
            defaultValue=7, minValue=3),
            self.tr("Side of the square filter window in pixels, odd and at least 3 (7: Lee's refined filter); "
                    "for nlmeans the patch size.")))
        self.addParameter(helped(QgsProcessingParameterNumber(
            self.LOOKS, self.tr("Equivalent number of looks of the input"), type=NUMBER_DOUBLE,
            defaultValue=1.0, minValue=0.0),
            self.tr("Equivalent number of looks of the input intensity (dimensionless, > 0): 1 for single-look "
                    "data; sets the speckle level the filter removes.")))
        self.addParameter(advanced(helped(QgsProcessingParameterNumber(
            self.STRENGTH, self.tr("Strength (nlmeans; 1 = the speckle level)"),
            type=NUMBER_DOUBLE, defaultValue=1.0, minValue=0.0),
            self.tr("nlmeans only: the filter strength in units of the speckle level of the given looks "
                    "(dimensionless, > 0); larger smooths more."))))
        self.addParameter(helped(GeoTiffDestination(self.OUTPUT, self.tr("Despeckled amplitude (GeoTIFF)")),
                                 self.tr("The filtered amplitude, float32 GeoTIFF with the input's size, RPC "
                                         "(in the .tif.aux.xml sidecar), GCPs or geotransform.")))
        self.addOutput(QgsProcessingOutputNumber(
            self.ENL_BEFORE, self.tr("ENL of the input on its most homogeneous block")))
        self.addOutput(QgsProcessingOutputNumber(
            self.ENL_AFTER, self.tr("ENL of the output on the same block")))

    def compute(self, parameters, context, feedback, progress):
        source = raster_parameter_source(self, parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidRasterError(parameters, self.INPUT))
        out = self.parameterAsOutputLayer(parameters, self.OUTPUT, context)
        refuse_overwrite([source], [out])
        method = enum_value(self, parameters, self.METHOD, context)
        result = despeckle_raster(
            source, out, band=self.parameterAsInt(parameters, self.BAND, context), method=method,
            window=self.parameterAsInt(parameters, self.WINDOW, context),
            looks=self.parameterAsDouble(parameters, self.LOOKS, context),
            strength=self.parameterAsDouble(parameters, self.STRENGTH, context), progress=progress)
        if result.enl_block is None:
            feedback.pushWarning(self.tr("No fully valid {block} x {block} px block: ENL not measured.").format(
                block=ENL_BLOCK))
        else:
            col, row, width, height = result.enl_block
            feedback.pushInfo(self.tr(
                "{method}, window {window} px, {looks:g} look(s): ENL {before:.2f} -> {after:.2f} on the block "
                "of columns {c0}..{c1}, rows {r0}..{r1}.").format(
                method=method, window=result.window, looks=result.looks, before=result.enl_before,
                after=result.enl_after, c0=col, c1=col + width, r0=row, r1=row + height))
        if not result.rpc_copied:
            feedback.pushInfo(self.tr("The input has no RPC; the output keeps its {}.").format(
                {"gcps": self.tr("GCPs"), "geotransform": self.tr("geotransform")}.get(
                    result.georeferencing, self.tr("pixel geometry"))))
        return {self.OUTPUT: out,
                self.ENL_BEFORE: result.enl_before if math.isfinite(result.enl_before) else float("nan"),
                self.ENL_AFTER: result.enl_after if math.isfinite(result.enl_after) else float("nan")}
