"""``sarstereo:attachrpc``: make a vendor RPC usable by GDAL and QGIS (VRT carrying the RPC)."""

from __future__ import annotations

from qgis.core import QgsProcessingException, QgsProcessingParameterFile, QgsProcessingParameterRasterLayer

from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.progress import check_cancelled
from ...core.rpc.io import KNOWN_FORMATS, read_rpc, write_rpc_raster
from ..layers import raster_parameter_source
from ..qgis_compat import FILE_BEHAVIOUR_FILE
from .base import SarStereoAlgorithm
from .params import VrtDestination


class AttachRpcAlgorithm(SarStereoAlgorithm):
    NAME = "attachrpc"
    GROUP_ID = "sensormodels"

    RASTER = "RASTER"
    RPC_FILE = "RPC_FILE"
    OUTPUT_RASTER = "OUTPUT_RASTER"

    def displayName(self):  # noqa: N802
        return self.tr("Attach RPC to raster")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Writes a VRT that wraps the Raster (RASTER, unchanged) and carries the RPC read from the RPC file "
            "(RPC_FILE) in GDAL's RPC metadata domain, so that GDAL, gdalwarp -rpc, QGIS and this plugin's "
            "algorithms use it. Known RPC formats: {formats}. With a .tif name for Raster with RPC "
            "(OUTPUT_RASTER) a GeoTIFF copy with the RPC tag is written instead of a VRT. GCPs of the raster are "
            "left out of the output, so that GDAL and QGIS use the RPC."
        ).format(formats=", ".join(KNOWN_FORMATS))

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterRasterLayer(self.RASTER, self.tr("Raster")))
        self.addParameter(QgsProcessingParameterFile(
            self.RPC_FILE, self.tr("RPC file (DIMAP XML, Maxar XML/RPB, _RPC.TXT, _rpc.txt, JSON, raster)"),
            behavior=FILE_BEHAVIOUR_FILE,
            fileFilter=self.tr("RPC files (*.xml *.XML *.RPB *.rpb *.txt *.TXT *.json *.tif);;All files (*)")))
        self.addParameter(VrtDestination(self.OUTPUT_RASTER, self.tr("Raster with RPC")))

    def compute(self, parameters, context, feedback, progress):
        raster = raster_parameter_source(self, parameters, self.RASTER, context)
        if raster is None:
            raise QgsProcessingException(self.invalidRasterError(parameters, self.RASTER))
        rpc_file = self.parameterAsFile(parameters, self.RPC_FILE, context)
        rpc = read_rpc(rpc_file)
        feedback.pushInfo(self.tr("RPC read: {}").format(rpc.source))
        out = self.parameterAsOutputLayer(parameters, self.OUTPUT_RASTER, context)
        refuse_overwrite([raster, rpc_file], [out])
        with OutputSet() as outs:
            write_rpc_raster(raster, rpc, outs.add(out))
            progress(1.0)
            check_cancelled(progress)  # the last moment a cancel is honoured
        return {self.OUTPUT_RASTER: out}
