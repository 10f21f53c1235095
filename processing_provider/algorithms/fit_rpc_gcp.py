"""``sarstereo:fitrpcgcp``: a terrain-dependent RPC from ground control points."""

from __future__ import annotations

from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFileDestination,
)

from ...core.io.outputs import OutputSet
from ...core.progress import check_cancelled
from ...core.rpc.fit import fit_rpc_to_points
from ...core.rpc.io import write_rpc_txt
from ...core.rpc.report import fit_report
from ..qgis_compat import SOURCE_VECTOR
from .base import SarStereoAlgorithm
from .params import enum_parameter, enum_value, table_columns

ORDERS = ["1", "2", "3"]
REGULARISATIONS = ["gcv", "lcurve", "none"]
FIELDS = ["lon", "lat", "h", "col", "row"]


class FitRpcGcpAlgorithm(SarStereoAlgorithm):
    NAME = "fitrpcgcp"
    GROUP_ID = "sensormodels"

    GCPS = "GCPS"
    CHECK_POINTS = "CHECK_POINTS"
    ORDER = "ORDER"
    REGULARISATION = "REGULARISATION"
    OUTPUT_RPC = "OUTPUT_RPC"
    OUTPUT_REPORT = "OUTPUT_REPORT"
    RESULTS = ("CHECK_RMS_ROW_PX", "CHECK_RMS_COL_PX", "CHECK_MAX_PX", "FIT_RMS_ROW_PX", "FIT_RMS_COL_PX",
               "FIT_MAX_PX", "N_GCPS", "N_CHECK")

    def displayName(self):  # noqa: N802
        return self.tr("RPC from ground control points")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Fits an RPC to ground control points (the terrain-dependent approach, as OTB's "
            "GenerateRPCSensorModel): Ground control points (GCPS) is a table or layer with the fields lon, lat "
            "(degrees WGS84), h (m, ellipsoidal), col, row (pixels, GDAL convention: 0,0 is the top-left "
            "corner of the image). RPC order (ORDER): 1, 2 or 3; a 3rd-order RPC needs at least 39 points, "
            "2nd order 19, 1st order 7; with few points choose a lower order. The coefficients are estimated by "
            "least squares with Tikhonov regularisation; Regularisation weight (REGULARISATION): gcv "
            "(generalised cross-validation), lcurve (the L-curve) or none. With Independent check points "
            "(CHECK_POINTS, same fields) the result numbers are computed on those independent points; "
            "otherwise on the GCPs. The report gives RMS, STD and maximum of row and column residuals in "
            "pixels."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.GCPS, self.tr("Ground control points (fields lon, lat, h, col, row)"),
            [SOURCE_VECTOR]))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.CHECK_POINTS, self.tr("Independent check points (same fields)"),
            [SOURCE_VECTOR], optional=True))
        self.addParameter(enum_parameter(self.ORDER, self.tr("RPC order (1: 7 points or more, 2: 19, 3: 39)"),
                                         ORDERS, "3"))
        self.addParameter(enum_parameter(self.REGULARISATION, self.tr("Regularisation weight"), REGULARISATIONS,
                                         "gcv"))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_RPC, self.tr("RPC file (GDAL _RPC.TXT)"), self.tr("RPC text (*.txt *.TXT)")))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Fit report"), self.tr("HTML files (*.html)"), optional=True,
            createByDefault=True))
        descriptions = {
            "CHECK_RMS_ROW_PX": self.tr("Check points (or GCPs): RMS of row residuals (px)"),
            "CHECK_RMS_COL_PX": self.tr("Check points (or GCPs): RMS of column residuals (px)"),
            "CHECK_MAX_PX": self.tr("Check points (or GCPs): largest residual (px)"),
            "FIT_RMS_ROW_PX": self.tr("GCPs: RMS of row residuals (px)"),
            "FIT_RMS_COL_PX": self.tr("GCPs: RMS of column residuals (px)"),
            "FIT_MAX_PX": self.tr("GCPs: largest residual (px)"),
            "N_GCPS": self.tr("Number of GCPs"),
            "N_CHECK": self.tr("Number of check points"),
        }
        for key in self.RESULTS:
            self.addOutput(QgsProcessingOutputNumber(key, descriptions[key]))

    def compute(self, parameters, context, feedback, progress):
        gcps = table_columns(self.parameterAsSource(parameters, self.GCPS, context), FIELDS,
                             what=self.tr("GCP table"))
        check = None
        check_source = self.parameterAsSource(parameters, self.CHECK_POINTS, context)
        if check_source is not None:
            cols = table_columns(check_source, FIELDS, what=self.tr("check point table"))
            check = tuple(cols[f] for f in FIELDS)
        degree = int(enum_value(self, parameters, self.ORDER, context))
        method = enum_value(self, parameters, self.REGULARISATION, context)
        rpc, result = fit_rpc_to_points(*(gcps[f] for f in FIELDS), degree=degree, regularisation=method,
                                        check=check, progress=progress)
        rpc_path = self.parameterAsFileOutput(parameters, self.OUTPUT_RPC, context)
        report_path = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        outputs = {self.OUTPUT_RPC: rpc_path}
        with OutputSet() as outs:
            write_rpc_txt(rpc, outs.add(rpc_path))
            if report_path:
                fit_report(result, rpc, self.tr("RPC fit to control points")).write(outs.add(report_path))
                outputs[self.OUTPUT_REPORT] = report_path
            check_cancelled(progress)  # the last moment a cancel is honoured
        ref = result.check or result.fit
        stats, fit = ref.stats(), result.fit.stats()
        outputs.update({
            "CHECK_RMS_ROW_PX": stats["rms_row_px"], "CHECK_RMS_COL_PX": stats["rms_col_px"],
            "CHECK_MAX_PX": stats["max_px"], "FIT_RMS_ROW_PX": fit["rms_row_px"],
            "FIT_RMS_COL_PX": fit["rms_col_px"], "FIT_MAX_PX": fit["max_px"],
            "N_GCPS": result.fit.n, "N_CHECK": result.check.n if result.check else 0,
        })
        feedback.pushInfo(self.tr("RPC of order {d} fitted to {n} GCPs.").format(d=degree, n=result.fit.n))
        for note in result.notes:
            feedback.pushWarning(note)
        return outputs
