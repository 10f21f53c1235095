"""``sarstereo:sarrpc``: a terrain-independent RPC for a SAR image from its product metadata."""

from __future__ import annotations

from pathlib import Path

from qgis.core import (
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
)

from ...core.io.dem import Dem
from ...core.io.display import PIXEL_ORDER_KEY
from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.io.raster import raster_size
from ...core.progress import check_cancelled
from ...core.rpc.fit import (
    check_fit_accuracy,
    fit_rpc_to_model,
    height_range_warning,
    parse_window_text,
    scene_height_range,
    whole_pixel_window,
)
from ...core.rpc.io import write_rpc_raster, write_rpc_txt
from ...core.rpc.report import fit_report
from ...core.sar import read_sar_metadata
from ..layers import raster_parameter_source
from ..qgis_compat import FILE_BEHAVIOUR_FILE, NUMBER_DOUBLE, NUMBER_INTEGER
from .base import SarStereoAlgorithm
from .params import DATUMS, VrtDestination, advanced, enum_parameter, enum_value, optional_number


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
    MAX_CHECK_ERROR_PX = "MAX_CHECK_ERROR_PX"
    OUTPUT_RPC = "OUTPUT_RPC"
    OUTPUT_RASTER = "OUTPUT_RASTER"
    OUTPUT_REPORT = "OUTPUT_REPORT"
    RESULTS = ("CHECK_RMS_ROW_PX", "CHECK_RMS_COL_PX", "CHECK_MAX_PX", "FIT_RMS_ROW_PX", "FIT_RMS_COL_PX",
               "FIT_MAX_PX", "CHECK_RMS_ROW_M", "CHECK_RMS_COL_M", "HEIGHT_MIN_USED", "HEIGHT_MAX_USED",
               "WINDOW_COL_OFF", "WINDOW_ROW_OFF")

    def displayName(self):  # noqa: N802
        return self.tr("SAR RPC from product metadata")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Builds the rigorous range-Doppler model of a SAR image from its product metadata (orbit state "
            "vectors, azimuth times, range sampling) and fits a terrain-independent 3rd-order RPC to it: a "
            "grid of virtual control points (Fit grid size x Fit grid size image points at Height layers "
            "heights over the height range) is localised through the rigorous model, and the 78 RPC "
            "coefficients are estimated by least squares with Tikhonov regularisation (weight chosen by "
            "generalised cross-validation). The RPC is checked on a separate grid offset by half a cell, never "
            "used in the fit; the report gives RMS, STD and maximum of the row and column residuals in pixels "
            "and metres. An RPC whose check grid misses the rigorous model by more than Largest check-grid "
            "residual (MAX_CHECK_ERROR_PX, default 0.1 px) is not written: the error says why and which "
            "Image window fits.\n\n"
            "SAR product metadata (SAR_METADATA): Sentinel-1 SAFE (folder, manifest.safe or annotation XML; "
            "stripmap SLC and GRD), TerraSAR-X/TanDEM-X/PAZ level-1b XML, a SICD (versions 1.1-1.5: the NITF "
            "as Umbra, Capella and ICEYE deliver it, or the SICD XML beside its image; SICD Volume 3's projection), "
            "or the plugin's generic SAR JSON (written by the scene simulator). A SICD image's rows are range and "
            "its columns azimuth, as the file stores them; the RPC and the VRT keep that pixel grid.\n\n"
            "Heights are ellipsoidal metres: give Lowest height and Highest height (HEIGHT_MIN, HEIGHT_MAX), or "
            "a DEM whose heights under the image, plus Margin around the DEM's heights (DEM_MARGIN), set the "
            "range. Vertical datum of the DEM (DEM_DATUM): auto (what the file declares; a DEM that declares "
            "nothing is taken as EGM96, as SRTM), ellipsoid, egm96, egm2008 (the Copernicus DEM).\n\n"
            "Image window (WINDOW, col_off,row_off,width,height in pixels of the product; a fractional window is "
            "widened to whole pixels) fits part of the scene only, e.g. one polynomial set of an IW GRD. The "
            "window then becomes the image: every output is in the window's own pixel grid, whose pixel (0, 0) "
            "is the product's pixel (col_off, row_off). The RPC file has its LINE_OFF and SAMP_OFF moved by "
            "the window's offsets, and SAR image with the RPC (OUTPUT_RASTER) is a VRT of the window only "
            "(width x height pixels), its metadata recording the window (SARSTEREO_WINDOW) and the source "
            "raster (SARSTEREO_WINDOW_SOURCE); the block adjustment, epipolar curves, the point cloud and the "
            "plugin's tools take it as the image, and pixel coordinates read in it (tie points, residuals) are "
            "the window's. Results WINDOW_COL_OFF and WINDOW_ROW_OFF give the offsets (0 without a window). "
            "With the SAR image (SAR_RASTER: the measurement raster of the product, whose size must match the "
            "metadata), SAR image with the RPC (OUTPUT_RASTER) is a VRT of the image (or its window) carrying "
            "the RPC, which GDAL, gdalwarp -rpc and QGIS use directly (GCPs of the raster, such as a Sentinel-1 "
            "geolocation grid, are left out of the VRT so that the RPC is what GDAL and QGIS use)."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFile(
            self.SAR_METADATA, self.tr("SAR product metadata (SAFE folder or manifest.safe, annotation XML, "
                                       "TerraSAR-X XML, SICD NITF or XML, generic JSON)"),
            behavior=FILE_BEHAVIOUR_FILE, fileFilter=self.tr(
                "SAR metadata (manifest.safe *.xml *.XML *.json *.nitf *.ntf *.NTF);;All files (*)")))
        self.addParameter(advanced(QgsProcessingParameterString(
            self.POLARISATION, self.tr("Polarisation (Sentinel-1, e.g. VV)"), optional=True)))
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.SAR_RASTER, self.tr("SAR image (for the output VRT)"), optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MIN, self.tr("Lowest height (m, ellipsoidal)"),
            type=NUMBER_DOUBLE, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MAX, self.tr("Highest height (m, ellipsoidal)"),
            type=NUMBER_DOUBLE, optional=True))
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.DEM, self.tr("DEM setting the height range"), optional=True))
        self.addParameter(enum_parameter(self.DEM_DATUM, self.tr("Vertical datum of the DEM"), DATUMS, "auto"))
        self.addParameter(QgsProcessingParameterNumber(
            self.DEM_MARGIN, self.tr("Margin around the DEM's heights (m)"),
            type=NUMBER_DOUBLE, defaultValue=50.0, minValue=0.0))
        self.addParameter(QgsProcessingParameterString(
            self.WINDOW, self.tr("Image window col_off,row_off,width,height (px; empty: whole image)"),
            optional=True))
        self.addParameter(advanced(QgsProcessingParameterNumber(
            self.GRID_SIZE, self.tr("Fit grid size (points per image axis)"),
            type=NUMBER_INTEGER, defaultValue=20, minValue=4, maxValue=200)))
        self.addParameter(advanced(QgsProcessingParameterNumber(
            self.HEIGHT_LAYERS, self.tr("Height layers of the fit grid"),
            type=NUMBER_INTEGER, defaultValue=10, minValue=2, maxValue=100)))
        self.addParameter(advanced(QgsProcessingParameterNumber(
            self.MAX_CHECK_ERROR_PX, self.tr("Largest check-grid residual accepted (px)"),
            type=NUMBER_DOUBLE, defaultValue=0.1, minValue=0.0)))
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
            "WINDOW_COL_OFF": self.tr("Column of the product where the outputs' pixel grid starts (px)"),
            "WINDOW_ROW_OFF": self.tr("Row of the product where the outputs' pixel grid starts (px)"),
        }
        for key in self.RESULTS:
            self.addOutput(QgsProcessingOutputNumber(key, descriptions[key]))

    def _heights(self, parameters, context, feedback, geometry, window):
        """(h_min, h_max, text saying where they came from)."""
        dem_path = raster_parameter_source(self, parameters, self.DEM, context)
        if dem_path is not None:
            dem = Dem.open(dem_path, vertical_datum=enum_value(self, parameters, self.DEM_DATUM, context))
            if dem.datum_note:
                feedback.pushInfo(dem.datum_note)
            margin = self.parameterAsDouble(parameters, self.DEM_MARGIN, context)
            h_min, h_max, covered = scene_height_range(geometry, dem, window, margin)
            if covered < 0.999:
                feedback.pushWarning(self.tr("The DEM covers only {:.0f} % of the image footprint.").format(
                    100 * covered))
            return h_min, h_max, self.tr(
                "from the DEM {dem} ({datum}, converted to ellipsoidal) ± {m:g} m under the image; the DEM "
                "covers {pct:.0f} % of the footprint").format(dem=Path(dem_path).name, datum=dem.vertical_datum,
                                                              m=margin, pct=100 * covered)
        h_min = optional_number(self, parameters, self.HEIGHT_MIN, context)
        h_max = optional_number(self, parameters, self.HEIGHT_MAX, context)
        if h_min is None or h_max is None:
            raise QgsProcessingException(self.tr(
                "Give the height range: HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM."))
        return h_min, h_max, self.tr("heights given as HEIGHT_MIN/HEIGHT_MAX (ellipsoidal)")

    def compute(self, parameters, context, feedback, progress):
        meta_path = self.parameterAsFile(parameters, self.SAR_METADATA, context)
        if not meta_path:
            raise QgsProcessingException(self.tr("Give the SAR product metadata (SAR_METADATA)."))
        polarisation = self.parameterAsString(parameters, self.POLARISATION, context) or None
        geometry = read_sar_metadata(meta_path, polarisation=polarisation)
        feedback.pushInfo(self.tr("Rigorous model: {}").format(geometry.describe()))
        window = whole_pixel_window(parse_window_text(self.parameterAsString(parameters, self.WINDOW, context)),
                                    geometry.image_size)

        raster = raster_parameter_source(self, parameters, self.SAR_RASTER, context)
        if raster is not None:
            size = raster_size(raster)  # the file's own size: QGIS shows rasters with GCPs through a warped view
            if size != geometry.image_size:
                raise QgsProcessingException(self.tr(
                    "The SAR image {name} is {w} x {h} pixels but the metadata describes {mw} x {mh}: they do "
                    "not belong together.").format(name=Path(raster).name, w=size[0], h=size[1],
                                                   mw=geometry.image_size[0], mh=geometry.image_size[1]))

        h_min, h_max, datum_note = self._heights(parameters, context, feedback, geometry, window)
        feedback.pushInfo(self.tr("Height range {lo:.1f} .. {hi:.1f} m ({note})").format(
            lo=h_min, hi=h_max, note=datum_note))
        warning = height_range_warning(geometry, h_min, h_max)
        if warning:
            feedback.pushWarning(warning)

        rpc, result = fit_rpc_to_model(
            geometry, h_min, h_max,
            grid_size=self.parameterAsInt(parameters, self.GRID_SIZE, context),
            height_layers=self.parameterAsInt(parameters, self.HEIGHT_LAYERS, context),
            window=window, progress=progress)
        rpc.source = f"sarstereo:sarrpc from {Path(meta_path).name}"
        grid_note = self.tr("the product's")
        if window is not None:  # the window is the image: its pixel (0, 0) is the product's (col_off, row_off)
            rpc = rpc.in_window(window[0], window[1], window[2], window[3])
            rpc.source = f"sarstereo:sarrpc from {Path(meta_path).name}, window {','.join(map(str, window))}"
            grid_note = self.tr("the window's: its pixel (0, 0) is the product's pixel ({c}, {r}); {w} x {h} px"
                                ).format(c=window[0], r=window[1], w=window[2], h=window[3])
        feedback.pushInfo(self.tr("Pixel grid of the RPC and the VRT: {}").format(grid_note))
        for note in geometry.fit_notes(window):
            result.notes.append(note)
        check_fit_accuracy(result, self.parameterAsDouble(parameters, self.MAX_CHECK_ERROR_PX, context), geometry)

        outputs = {}
        rpc_path = self.parameterAsFileOutput(parameters, self.OUTPUT_RPC, context)
        raster_out = self.parameterAsOutputLayer(parameters, self.OUTPUT_RASTER, context)
        report_path = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        if raster_out and raster is None:
            feedback.pushWarning(self.tr("OUTPUT_RASTER needs SAR_RASTER; no raster was written."))
            raster_out = ""
        refuse_overwrite([meta_path, raster], [rpc_path, raster_out, report_path])
        with OutputSet() as outs:
            write_rpc_txt(rpc, outs.add(rpc_path))
            outputs[self.OUTPUT_RPC] = rpc_path
            if raster_out:
                metadata = {"SARSTEREO_RPC": rpc.source}
                if getattr(geometry, "pixel_order", None):  # a SICD: rows along range (the dock's copies swap axes)
                    metadata[PIXEL_ORDER_KEY] = geometry.pixel_order
                write_rpc_raster(raster, rpc, outs.add(raster_out), metadata=metadata, window=window)
                outputs[self.OUTPUT_RASTER] = raster_out
            if report_path:
                fit_report(result, rpc, self.tr("SAR RPC fit"), subtitle=str(meta_path), info={
                    "Sensor model": geometry.describe(), "Heights": datum_note,
                    "Pixel grid of the RPC": grid_note}).write(outs.add(report_path))
                outputs[self.OUTPUT_REPORT] = report_path
            check_cancelled(progress)  # the last moment a cancel is honoured: nothing is committed yet

        chk, fit = result.check.stats(), result.fit.stats()
        for key, value in (("CHECK_RMS_ROW_PX", chk["rms_row_px"]), ("CHECK_RMS_COL_PX", chk["rms_col_px"]),
                           ("CHECK_MAX_PX", chk["max_px"]), ("FIT_RMS_ROW_PX", fit["rms_row_px"]),
                           ("FIT_RMS_COL_PX", fit["rms_col_px"]), ("FIT_MAX_PX", fit["max_px"]),
                           ("CHECK_RMS_ROW_M", chk["rms_row_m"]), ("CHECK_RMS_COL_M", chk["rms_col_m"]),
                           ("HEIGHT_MIN_USED", float(h_min)), ("HEIGHT_MAX_USED", float(h_max)),
                           ("WINDOW_COL_OFF", window[0] if window else 0),
                           ("WINDOW_ROW_OFF", window[1] if window else 0)):
            outputs[key] = value
        for note in result.notes:
            feedback.pushWarning(note)
        feedback.pushInfo(self.tr("Check grid: RMS row {r:.3g} px, RMS column {c:.3g} px, max {m:.3g} px").format(
            r=chk["rms_row_px"], c=chk["rms_col_px"], m=chk["max_px"]))
        return outputs
