"""``sarstereo:blockadjustment``: the optical RPC corrected to the SAR image with tie points."""

from __future__ import annotations

from pathlib import Path

from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)
from qgis.PyQt.QtCore import QVariant

from ...core.adjustment import MODELS, adjust, corrected_rpc
from ...core.adjustment.report import adjustment_report
from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.progress import SubProgress, check_cancelled
from ...core.rpc.io import pixel_grid_note, read_raster_rpc, write_rpc_raster, write_rpc_txt
from ..layers import raster_parameter_source
from ..qgis_compat import NUMBER_DOUBLE, SOURCE_VECTOR, SOURCE_VECTOR_POINT, WKB_NO_GEOMETRY, new_field
from .base import SarStereoAlgorithm
from .params import (
    DATUMS,
    VrtDestination,
    advanced,
    enum_parameter,
    enum_value,
    open_dem,
    optional_number,
    tie_point_table,
)

#: fields of OUTPUT_RESIDUALS, in order
RESIDUAL_FIELDS = (("id", QVariant.Type.String), ("enabled", QVariant.Type.Bool), ("used", QVariant.Type.Bool),
                   ("rejected", QVariant.Type.Bool), ("ref_col", QVariant.Type.Double),
                   ("ref_row", QVariant.Type.Double),
                   ("tgt_col", QVariant.Type.Double), ("tgt_row", QVariant.Type.Double), ("h", QVariant.Type.Double),
                   ("h_source", QVariant.Type.String), ("before_col_px", QVariant.Type.Double),
                   ("before_row_px", QVariant.Type.Double), ("res_col_px", QVariant.Type.Double),
                   ("res_row_px", QVariant.Type.Double), ("res_px", QVariant.Type.Double),
                   ("res_m", QVariant.Type.Double),
                   ("ref_res_col_px", QVariant.Type.Double), ("ref_res_row_px", QVariant.Type.Double),
                   ("h_prior", QVariant.Type.Double), ("std_res", QVariant.Type.Double))


class BlockAdjustmentAlgorithm(SarStereoAlgorithm):
    NAME = "blockadjustment"
    GROUP_ID = "sensormodels"

    REFERENCE_RASTER = "REFERENCE_RASTER"
    TARGET_RASTER = "TARGET_RASTER"
    TIE_POINTS = "TIE_POINTS"
    HEIGHT = "HEIGHT"
    DEM = "DEM"
    DEM_DATUM = "DEM_DATUM"
    MODEL = "MODEL"
    OUTLIER_THRESHOLD_PX = "OUTLIER_THRESHOLD_PX"
    OUTLIER_SIGMAS = "OUTLIER_SIGMAS"
    CHECK_POINTS = "CHECK_POINTS"
    TIE_POINT_H_SIGMA = "TIE_POINT_H_SIGMA"
    DEM_SIGMA = "DEM_SIGMA"
    HEIGHT_SIGMA = "HEIGHT_SIGMA"
    OUTPUT_RASTER = "OUTPUT_RASTER"
    OUTPUT_RPC = "OUTPUT_RPC"
    OUTPUT_RESIDUALS = "OUTPUT_RESIDUALS"
    OUTPUT_REPORT = "OUTPUT_REPORT"
    RESULTS = ("BIAS_COL_PX", "BIAS_ROW_PX", "BIAS_ACROSS_PX", "BIAS_ALONG_PX", "RMS_PX", "SIGMA0_PX", "N_USED",
               "N_REJECTED", "CHECK_RMSE_BEFORE_PX",
               "CHECK_RMSE_AFTER_PX", "REFIT_MAX_PX")

    def displayName(self):  # noqa: N802
        return self.tr("Block adjustment (RPC bias correction)")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Corrects the RPC of a Target image (TARGET_RASTER, usually the optical image) to a Reference image "
            "(REFERENCE_RASTER, usually the SAR image with the RPC of sarstereo:sarrpc, whose geolocation is the "
            "accurate one and stays fixed) with Tie points (TIE_POINTS): a table or layer with the fields "
            "ref_col, ref_row, tgt_col, tgt_row (pixels, GDAL convention: 0,0 is the top-left corner) and "
            "optionally id, enabled (yes/no) and h (m, ellipsoidal); the simulator's tiepoints.csv loads as it "
            "is. Each tie point is localised in the reference at its height (its own h, else the DEM under it, "
            "else the constant Height, HEIGHT; Vertical datum of the DEM, DEM_DATUM: auto, ellipsoid, egm96 or "
            "egm2008) and projected with the target RPC; the difference to the target pixel is modelled by the "
            "Correction model (MODEL): shift (2 coefficients), shift_drift (a shift and a drift with the image "
            "row, 4) or affine (6) (Grodecki & Dial; the paper's equation BA), estimated by "
            "iterative least squares. Tie points whose residual exceeds Outlier sigmas (OUTLIER_SIGMAS, default "
            "3) times a robust sigma, but at least the Outlier threshold (OUTLIER_THRESHOLD_PX, px), are rejected "
            "one at a time and the adjustment repeated until the set is stable. Heights matter: along the "
            "epipolar curve a bias and a height error look alike (on the sample scene 1 m of height is 1.84 optical "
            "px), so give each point its height (e.g. from LiDAR), or use ground-level points with a DEM.\n\n"
            "Outputs: Target image with the corrected RPC (OUTPUT_RASTER, a VRT), the corrected RPC "
            "(OUTPUT_RPC, GDAL _RPC.TXT; a shift is folded exactly into the offsets, a drift or affine "
            "correction refitted to <= 0.001 px), Tie point residuals (OUTPUT_RESIDUALS, a table with each "
            "point's residuals and a rejected flag) and an HTML report with the paper's two tables and a "
            "residual picture. With Check points (CHECK_POINTS, same fields, h required) the residuals of those "
            "independent points in the reference image are reported before and after (the paper's "
            "verification with LiDAR heights). Results: the target RPC's bias at the image centre (BIAS_COL_PX, "
            "BIAS_ROW_PX: its projection minus the true position, px), the RMS of the residuals (RMS_PX), the "
            "a-posteriori sigma, the points used and rejected; the bias at the points' centre split across the "
            "epipolar curves (BIAS_ACROSS_PX: what tie points alone determine) and along them (BIAS_ALONG_PX: "
            "it rests on the heights; the report gives it in metres of height).\n\n"
            "Heights as unknowns (advanced): give the accuracy of the tie points' own h (TIE_POINT_H_SIGMA), of "
            "the DEM (DEM_SIGMA) and of the constant height (HEIGHT_SIGMA), in m, and each point's height is "
            "estimated with the bias, tied to its starting height with that accuracy against 1 px in the images "
            "(Grodecki & Dial with ground points); a source left empty stays fixed. The bias along the curves then "
            "follows the accurate heights: on the sample scene 5 points with LiDAR heights (0.3 m) and 35 with DEM "
            "heights (20 m) give the injected bias to 0.02 px, where holding the DEM heights fixed is 22 px off. "
            "Rejection uses standardised residuals (the leverage of each point taken out)."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.REFERENCE_RASTER, self.tr("Reference image (with RPC; stays fixed)")))
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.TARGET_RASTER, self.tr("Target image (with the RPC to correct)")))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.TIE_POINTS, self.tr("Tie points (fields ref_col, ref_row, tgt_col, tgt_row; id, enabled, h)"),
            [SOURCE_VECTOR_POINT, SOURCE_VECTOR]))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT, self.tr("Height of points without h or DEM (m, ellipsoidal)"),
            type=NUMBER_DOUBLE, optional=True))
        self.addParameter(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM for points without h"),
                                                            optional=True))
        self.addParameter(enum_parameter(self.DEM_DATUM, self.tr("Vertical datum of the DEM"), DATUMS, "auto"))
        self.addParameter(enum_parameter(self.MODEL, self.tr("Correction model"), list(MODELS), "shift"))
        self.addParameter(QgsProcessingParameterNumber(
            self.OUTLIER_THRESHOLD_PX, self.tr("Outlier threshold, at least (px)"),
            type=NUMBER_DOUBLE, defaultValue=1.0, minValue=0.0))
        self.addParameter(advanced(QgsProcessingParameterNumber(
            self.OUTLIER_SIGMAS, self.tr("Outlier sigmas (threshold = this x a robust sigma)"),
            type=NUMBER_DOUBLE, defaultValue=3.0, minValue=0.0)))
        for name, label in ((self.TIE_POINT_H_SIGMA, self.tr("Accuracy of the tie points' own h (m; empty: fixed)")),
                            (self.DEM_SIGMA, self.tr("Accuracy of the DEM heights (m; empty: fixed)")),
                            (self.HEIGHT_SIGMA, self.tr("Accuracy of the constant height (m; empty: fixed)"))):
            self.addParameter(advanced(QgsProcessingParameterNumber(name, label, type=NUMBER_DOUBLE, optional=True,
                                                                    minValue=0.0)))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.CHECK_POINTS, self.tr("Check points (same fields, h required)"),
            [SOURCE_VECTOR_POINT, SOURCE_VECTOR], optional=True))
        self.addParameter(VrtDestination(self.OUTPUT_RASTER, self.tr("Target image with the corrected RPC (VRT)"),
                                         optional=True, createByDefault=True))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_RPC, self.tr("Corrected RPC (GDAL _RPC.TXT)"), self.tr("RPC text (*.txt *.TXT)"),
            optional=True, createByDefault=True))
        self.addParameter(QgsProcessingParameterFeatureSink(
            self.OUTPUT_RESIDUALS, self.tr("Tie point residuals"), SOURCE_VECTOR, optional=True,
            createByDefault=True))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Block adjustment report"), self.tr("HTML files (*.html)"), optional=True,
            createByDefault=True))
        descriptions = {
            "BIAS_COL_PX": self.tr("Bias of the target RPC at the image centre, columns (px)"),
            "BIAS_ROW_PX": self.tr("Bias of the target RPC at the image centre, rows (px)"),
            "BIAS_ACROSS_PX": self.tr("Bias across the epipolar curves at the points' centre (px; from the tie "
                                      "points alone)"),
            "BIAS_ALONG_PX": self.tr("Bias along the epipolar curves at the points' centre (px; rests on the "
                                     "heights)"),
            "RMS_PX": self.tr("RMS of the residuals of the used tie points (px)"),
            "SIGMA0_PX": self.tr("A-posteriori sigma (px)"),
            "N_USED": self.tr("Tie points used"),
            "N_REJECTED": self.tr("Tie points rejected"),
            "CHECK_RMSE_BEFORE_PX": self.tr("Check points: RMSE in the reference before (px)"),
            "CHECK_RMSE_AFTER_PX": self.tr("Check points: RMSE in the reference after (px)"),
            "REFIT_MAX_PX": self.tr("Refitted RPC: largest check-grid residual (px; 0 for a shift)"),
        }
        for key in self.RESULTS:
            self.addOutput(QgsProcessingOutputNumber(key, descriptions[key]))

    def compute(self, parameters, context, feedback, progress):
        ref_path = raster_parameter_source(self, parameters, self.REFERENCE_RASTER, context)
        tgt_path = raster_parameter_source(self, parameters, self.TARGET_RASTER, context)
        if ref_path is None or tgt_path is None:
            raise QgsProcessingException(self.tr("Give both the reference and the target image."))
        ref_rpc = read_raster_rpc(ref_path)
        tgt_rpc = read_raster_rpc(tgt_path)
        tie_points = tie_point_table(self.parameterAsSource(parameters, self.TIE_POINTS, context),
                                     what=self.tr("tie point table"))
        check_source = self.parameterAsSource(parameters, self.CHECK_POINTS, context)
        check = tie_point_table(check_source, what=self.tr("check point table"), require_h=True) \
            if check_source is not None else None
        dem, _ = open_dem(self, parameters, self.DEM, self.DEM_DATUM, context, feedback)
        model = enum_value(self, parameters, self.MODEL, context)
        result = adjust(ref_rpc, tgt_rpc, tie_points, model=model, dem=dem,
                        height=optional_number(self, parameters, self.HEIGHT, context),
                        sigmas=self.parameterAsDouble(parameters, self.OUTLIER_SIGMAS, context),
                        floor_px=self.parameterAsDouble(parameters, self.OUTLIER_THRESHOLD_PX, context),
                        check=check, height_sigma=self._height_sigmas(parameters, context),
                        progress=SubProgress(progress, 0.0, 0.5))
        rpc, refit = corrected_rpc(tgt_rpc, result.correction, progress=SubProgress(progress, 0.5, 0.9))
        refit_stats = refit.check.stats() if refit is not None else None
        for note in result.notes:
            feedback.pushWarning(note)

        raster_out = self.parameterAsOutputLayer(parameters, self.OUTPUT_RASTER, context)
        rpc_out = self.parameterAsFileOutput(parameters, self.OUTPUT_RPC, context)
        report_out = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        refuse_overwrite([ref_path, tgt_path], [raster_out, rpc_out, report_out])
        info = {"Reference": ref_path, "Target": tgt_path}
        for role, path in (("reference", ref_path), ("target", tgt_path)):
            note = pixel_grid_note(path, role)
            if note:  # a window of another raster (sarrpc WINDOW): tie points and residuals are in its own grid
                feedback.pushInfo(note)
                info[f"Pixel grid ({role})"] = note
        outputs = {}
        with OutputSet() as outs:
            if raster_out:
                write_rpc_raster(tgt_path, rpc, outs.add(raster_out))
                outputs[self.OUTPUT_RASTER] = raster_out
            if rpc_out:
                write_rpc_txt(rpc, outs.add(rpc_out))
                outputs[self.OUTPUT_RPC] = rpc_out
            if report_out:
                adjustment_report(result, self.tr("Block adjustment"), subtitle=f"{ref_path} -> {tgt_path}",
                                  info=info, refit=refit_stats,
                                  ref_name=self.tr("reference ({})").format(Path(ref_path).stem),
                                  tgt_name=self.tr("target ({})").format(Path(tgt_path).stem)).write(
                    outs.add(report_out))
                outputs[self.OUTPUT_REPORT] = report_out
            progress(1.0)
            check_cancelled(progress)  # the last moment a cancel is honoured
        outputs.update(self._residuals(parameters, context, result))
        bias_c, bias_r = result.bias_at_centre()
        stats = result.stats()
        outputs.update({
            "BIAS_COL_PX": bias_c, "BIAS_ROW_PX": bias_r,
            "BIAS_ACROSS_PX": result.split["across_px"] if result.split else float("nan"),
            "BIAS_ALONG_PX": result.split["along_px"] if result.split else float("nan"), "RMS_PX": stats["rms"],
            "SIGMA0_PX": result.sigma0_px,
            "N_USED": result.n_used, "N_REJECTED": result.n_rejected,
            "CHECK_RMSE_BEFORE_PX": result.check.stats("before")["rms"] if result.check else float("nan"),
            "CHECK_RMSE_AFTER_PX": result.check.stats("after")["rms"] if result.check else float("nan"),
            "REFIT_MAX_PX": refit_stats["max_px"] if refit_stats else 0.0,
        })
        feedback.pushInfo(self.tr(
            "{model}: bias of the target RPC {c:+.3f}, {r:+.3f} px (columns, rows) at the image centre; "
            "{used} tie points used, {rej} rejected ({ids}); RMS {rms:.3f} px, sigma0 {s0:.3f} px.").format(
            model=result.correction.describe(), c=bias_c, r=bias_r, used=result.n_used, rej=result.n_rejected,
            ids=", ".join(result.tie_points.ids[result.rejected]) or self.tr("none"), rms=stats["rms"],
            s0=result.sigma0_px))
        if result.split is not None:
            feedback.pushInfo(self.tr(
                "At the points' centre: {a:+.3f} px across the epipolar curves (what the tie points alone "
                "determine), {b:+.3f} px along them ({m:+.2f} m of height: this part rests on the points' heights, "
                "{r:.2f} px per metre).").format(a=result.split["across_px"], b=result.split["along_px"],
                                                 m=result.split["along_m"], r=result.split["px_per_m"]))
        if result.check is not None:
            feedback.pushInfo(self.tr("Check points in the reference image: RMSE {b:.3f} px before, {a:.3f} px "
                                      "after.").format(b=outputs["CHECK_RMSE_BEFORE_PX"],
                                                       a=outputs["CHECK_RMSE_AFTER_PX"]))
        return outputs

    def _height_sigmas(self, parameters, context):
        """The heights' accuracies by source, or None (every height fixed, the default)."""
        sig = {"tie point": optional_number(self, parameters, self.TIE_POINT_H_SIGMA, context),
               "DEM": optional_number(self, parameters, self.DEM_SIGMA, context),
               "constant": optional_number(self, parameters, self.HEIGHT_SIGMA, context)}
        for value in sig.values():
            if value is not None and not value > 0:
                raise QgsProcessingException(self.tr(
                    "A height accuracy of {v} m: give a positive number of metres, or leave it empty to hold those "
                    "heights fixed.").format(v=value))
        return sig if any(v is not None for v in sig.values()) else None

    def _residuals(self, parameters, context, result) -> dict:
        fields = QgsFields()
        for name, kind in RESIDUAL_FIELDS:
            fields.append(new_field(name, kind))
        sink, dest = self.parameterAsSink(parameters, self.OUTPUT_RESIDUALS, context, fields, WKB_NO_GEOMETRY)
        if sink is None:
            return {}
        tp = result.tie_points
        for i in range(len(tp)):
            feature = QgsFeature(fields)
            feature.setAttributes([
                str(tp.ids[i]), bool(tp.enabled[i]), bool(result.used[i]), bool(result.rejected[i]),
                float(tp.ref_col[i]), float(tp.ref_row[i]), float(tp.tgt_col[i]), float(tp.tgt_row[i]),
                float(result.heights[i]), str(result.height_sources[i]), float(result.before_dcol[i]),
                float(result.before_drow[i]), float(result.dcol[i]), float(result.drow[i]), float(result.norm[i]),
                float(result.norm[i] * result.tgt_m_per_px[i]), float(result.ref_dcol[i]), float(result.ref_drow[i]),
                float(result.height_prior[i]), float(result.standardised[i])])
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        return {self.OUTPUT_RESIDUALS: dest}
