"""``sarstereo:sarrpc``: a terrain-independent RPC for a SAR image from its product metadata."""

from __future__ import annotations

from pathlib import Path

from qgis.core import (
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
)

from ...core.io.dem import Dem
from ...core.rpc.fit import fit_rpc_to_model, parse_window_text, scene_height_range
from ...core.rpc.io import write_rpc_raster, write_rpc_txt
from ...core.rpc.report import fit_report
from ...core.sar import read_sar_metadata
from .base import SarStereoAlgorithm
from .params import VrtDestination

DATUMS = ["ellipsoid", "egm96", "egm2008"]


class SarRpcAlgorithm(SarStereoAlgorithm):
    NAME = "sarrpc"
    GROUP_ID = "sensormodels"

    SAR_METADATA = "SAR_METADATA"
    POLARISATION = "POLARISATION"
    SAR_RASTER = "SAR_RASTER"
    HEIGHT_MIN = "HEIGHT_MIN"
    HEIGHT_MAX = "HEIGHT_MAX"
    DEM = "DEM"
    DEM_DATUM = "DEM_DATUM"
    DEM_MARGIN = "DEM_MARGIN"
    WINDOW = "WINDOW"
    GRID_SIZE = "GRID_SIZE"
    HEIGHT_LAYERS = "HEIGHT_LAYERS"
    OUTPUT_RPC = "OUTPUT_RPC"
    OUTPUT_RASTER = "OUTPUT_RASTER"
    OUTPUT_REPORT = "OUTPUT_REPORT"
    RESULTS = ("CHECK_RMS_ROW_PX", "CHECK_RMS_COL_PX", "CHECK_MAX_PX", "FIT_RMS_ROW_PX", "FIT_RMS_COL_PX",
               "FIT_MAX_PX", "CHECK_RMS_ROW_M", "CHECK_RMS_COL_M", "HEIGHT_MIN_USED", "HEIGHT_MAX_USED")

    def displayName(self):  # noqa: N802
        return self.tr("SAR RPC from product metadata")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Builds the rigorous range-Doppler model of a SAR image from its product metadata (orbit state "
            "vectors, azimuth times, range sampling) and fits a terrain-independent 3rd-order RPC to it: a "
            "grid of virtual control points (GRID_SIZE x GRID_SIZE image points at HEIGHT_LAYERS heights "
            "over the height range) is localised through the rigorous model, and the 78 RPC coefficients "
            "are estimated by least squares with Tikhonov regularisation (weight chosen by generalised "
            "cross-validation). The RPC is checked on a separate grid offset by half a cell, never used in "
            "the fit; the report gives RMS, STD and maximum of the row and column residuals in pixels and "
            "metres. Supported metadata: Sentinel-1 SAFE (folder, manifest.safe or annotation XML; "
            "stripmap SLC and GRD), TerraSAR-X/TanDEM-X/PAZ level-1b XML, and the plugin's generic SAR "
            "JSON (written by the scene simulator). Heights are ellipsoidal metres: give HEIGHT_MIN and "
            "HEIGHT_MAX, or a DEM whose heights (plus DEM_MARGIN) set the range. WINDOW "
            "(col_off,row_off,width,height in pixels) fits part of the scene only; the RPC keeps the full "
            "image's pixel coordinates. With SAR_RASTER, OUTPUT_RASTER is a VRT of the image carrying the "
            "RPC, which GDAL, gdalwarp -rpc and QGIS use directly."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFile(
            self.SAR_METADATA, self.tr("SAR product metadata (SAFE folder or manifest.safe, annotation XML, "
                                       "TerraSAR-X XML, generic JSON)"),
            behavior=QgsProcessingParameterFile.File, fileFilter=self.tr(
                "SAR metadata (manifest.safe *.xml *.XML *.json);;All files (*)")))
        param = QgsProcessingParameterString(self.POLARISATION, self.tr("Polarisation (Sentinel-1, e.g. VV)"),
                                             optional=True)
        param.setFlags(param.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
        self.addParameter(param)
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.SAR_RASTER, self.tr("SAR image (optional, for the output VRT)"), optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MIN, self.tr("Lowest height (m, ellipsoidal)"),
            type=QgsProcessingParameterNumber.Double, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MAX, self.tr("Highest height (m, ellipsoidal)"),
            type=QgsProcessingParameterNumber.Double, optional=True))
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.DEM, self.tr("DEM setting the height range (optional)"), optional=True))
        self.addParameter(QgsProcessingParameterEnum(
            self.DEM_DATUM, self.tr("Vertical datum of the DEM"), options=[
                self.tr("ellipsoid (WGS84)"), self.tr("EGM96 geoid (SRTM)"), self.tr("EGM2008 geoid (Copernicus DEM)")],
            defaultValue=0))
        self.addParameter(QgsProcessingParameterNumber(
            self.DEM_MARGIN, self.tr("Margin around the DEM's heights (m)"),
            type=QgsProcessingParameterNumber.Double, defaultValue=50.0, minValue=0.0))
        self.addParameter(QgsProcessingParameterString(
            self.WINDOW, self.tr("Image window col_off,row_off,width,height (px; empty: whole image)"),
            optional=True))
        param = QgsProcessingParameterNumber(self.GRID_SIZE, self.tr("Fit grid size (points per image axis)"),
                                             type=QgsProcessingParameterNumber.Integer, defaultValue=20,
                                             minValue=4, maxValue=200)
        param.setFlags(param.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
        self.addParameter(param)
        param = QgsProcessingParameterNumber(self.HEIGHT_LAYERS, self.tr("Height layers of the fit grid"),
                                             type=QgsProcessingParameterNumber.Integer, defaultValue=10,
                                             minValue=2, maxValue=100)
        param.setFlags(param.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
        self.addParameter(param)
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_RPC, self.tr("RPC file (GDAL _RPC.TXT)"), self.tr("RPC text (*.txt *.TXT)")))
        self.addParameter(VrtDestination(
            self.OUTPUT_RASTER, self.tr("SAR image with the RPC (VRT)"), optional=True, createByDefault=False))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Fit report"), self.tr("HTML files (*.html)"), optional=True,
            createByDefault=True))
        descriptions = {
            "CHECK_RMS_ROW_PX": self.tr("Check grid: RMS of row residuals (px)"),
            "CHECK_RMS_COL_PX": self.tr("Check grid: RMS of column residuals (px)"),
            "CHECK_MAX_PX": self.tr("Check grid: largest residual (px)"),
            "FIT_RMS_ROW_PX": self.tr("Fit grid: RMS of row residuals (px)"),
            "FIT_RMS_COL_PX": self.tr("Fit grid: RMS of column residuals (px)"),
            "FIT_MAX_PX": self.tr("Fit grid: largest residual (px)"),
            "CHECK_RMS_ROW_M": self.tr("Check grid: RMS of row residuals (m)"),
            "CHECK_RMS_COL_M": self.tr("Check grid: RMS of column residuals (m)"),
            "HEIGHT_MIN_USED": self.tr("Lowest height fitted (m)"),
            "HEIGHT_MAX_USED": self.tr("Highest height fitted (m)"),
        }
        for key in self.RESULTS:
            self.addOutput(QgsProcessingOutputNumber(key, descriptions[key]))

    def compute(self, parameters, context, feedback, progress):
        meta_path = self.parameterAsFile(parameters, self.SAR_METADATA, context)
        if not meta_path:
            raise QgsProcessingException(self.tr("Give the SAR product metadata (SAR_METADATA)."))
        polarisation = self.parameterAsString(parameters, self.POLARISATION, context) or None
        geometry = read_sar_metadata(meta_path, polarisation=polarisation)
        feedback.pushInfo(self.tr("Rigorous model: {}").format(geometry.describe()))
        window = parse_window_text(self.parameterAsString(parameters, self.WINDOW, context))

        raster = self.parameterAsRasterLayer(parameters, self.SAR_RASTER, context)
        if raster is not None:
            n_cols, n_rows = geometry.image_size
            if (raster.width(), raster.height()) != (n_cols, n_rows):
                raise QgsProcessingException(self.tr(
                    "The SAR image is {w} x {h} pixels but the metadata describes {mw} x {mh}: they do not "
                    "belong together.").format(w=raster.width(), h=raster.height(), mw=n_cols, mh=n_rows))

        h_min = parameters.get(self.HEIGHT_MIN)
        h_max = parameters.get(self.HEIGHT_MAX)
        dem_layer = self.parameterAsRasterLayer(parameters, self.DEM, context)
        datum_note = self.tr("heights given as HEIGHT_MIN/HEIGHT_MAX (ellipsoidal)")
        if dem_layer is not None:
            datum = DATUMS[self.parameterAsEnum(parameters, self.DEM_DATUM, context)]
            dem = Dem.open(dem_layer.source(), vertical_datum=datum)
            margin = self.parameterAsDouble(parameters, self.DEM_MARGIN, context)
            h_min, h_max, covered = scene_height_range(geometry, dem, window, margin)
            datum_note = self.tr("from the DEM {dem} ({datum}, converted to ellipsoidal) ± {m:g} m; the DEM "
                                 "covers {pct:.0f} % of the footprint").format(
                dem=Path(dem_layer.source()).name, datum=datum, m=margin, pct=100 * covered)
            if covered < 0.999:
                feedback.pushWarning(self.tr("The DEM covers only {:.0f} % of the image footprint.").format(
                    100 * covered))
        elif h_min is None or h_max is None:
            raise QgsProcessingException(self.tr(
                "Give the height range: HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM."))
        else:
            h_min = self.parameterAsDouble(parameters, self.HEIGHT_MIN, context)
            h_max = self.parameterAsDouble(parameters, self.HEIGHT_MAX, context)
        feedback.pushInfo(self.tr("Height range {lo:.1f} .. {hi:.1f} m ({note})").format(
            lo=h_min, hi=h_max, note=datum_note))

        rpc, result = fit_rpc_to_model(
            geometry, h_min, h_max,
            grid_size=self.parameterAsInt(parameters, self.GRID_SIZE, context),
            height_layers=self.parameterAsInt(parameters, self.HEIGHT_LAYERS, context),
            window=window, progress=progress)
        rpc.source = f"sarstereo:sarrpc from {Path(meta_path).name}"
        for note in geometry.fit_notes(window):
            result.notes.append(note)
            feedback.pushWarning(note)

        outputs = {}
        rpc_path = self.parameterAsFileOutput(parameters, self.OUTPUT_RPC, context)
        write_rpc_txt(rpc, rpc_path)
        outputs[self.OUTPUT_RPC] = rpc_path
        raster_out = self.parameterAsOutputLayer(parameters, self.OUTPUT_RASTER, context)
        if raster_out:
            if raster is None:
                feedback.pushWarning(self.tr("OUTPUT_RASTER needs SAR_RASTER; no raster was written."))
            else:
                write_rpc_raster(raster.source(), rpc, raster_out)
                outputs[self.OUTPUT_RASTER] = raster_out
        report_path = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        if report_path:
            fit_report(result, rpc, self.tr("SAR RPC fit"), subtitle=str(meta_path), info={
                "Sensor model": geometry.describe(), "Heights": datum_note}).write(report_path)
            outputs[self.OUTPUT_REPORT] = report_path

        chk, fit = result.check.stats(), result.fit.stats()
        for key, value in (("CHECK_RMS_ROW_PX", chk["rms_row_px"]), ("CHECK_RMS_COL_PX", chk["rms_col_px"]),
                           ("CHECK_MAX_PX", chk["max_px"]), ("FIT_RMS_ROW_PX", fit["rms_row_px"]),
                           ("FIT_RMS_COL_PX", fit["rms_col_px"]), ("FIT_MAX_PX", fit["max_px"]),
                           ("CHECK_RMS_ROW_M", chk["rms_row_m"]), ("CHECK_RMS_COL_M", chk["rms_col_m"]),
                           ("HEIGHT_MIN_USED", float(h_min)), ("HEIGHT_MAX_USED", float(h_max))):
            outputs[key] = value
        feedback.pushInfo(self.tr("Check grid: RMS row {r:.3g} px, RMS column {c:.3g} px, max {m:.3g} px").format(
            r=chk["rms_row_px"], c=chk["rms_col_px"], m=chk["max_px"]))
        return outputs
