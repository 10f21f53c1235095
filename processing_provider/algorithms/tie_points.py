"""``sarstereo:tiepoints``: automatic tie points between two images with RPCs (the table blockadjustment reads)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterExtent,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
)
from qgis.PyQt.QtCore import QVariant

from ...core.io.display import DisplayMapping, sensor_raster
from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.matching.tiepoint_job import METHODS, find_tie_points, tie_point_report
from ...core.progress import SubProgress, check_cancelled
from ...core.rpc.io import pixel_grid_note
from ..layers import points_as_pixels, raster_parameter_source
from ..qgis_compat import NUMBER_DOUBLE, SOURCE_VECTOR, SOURCE_VECTOR_POINT, WKB_NO_GEOMETRY, new_field
from .base import SarStereoAlgorithm
from .params import (
    DATUMS,
    advanced,
    enum_parameter,
    enum_value,
    open_dem,
    optional_number,
    tie_point_table,
    window_and_box,
)

#: fields of OUTPUT, in order (the first nine are the table sarstereo:blockadjustment reads)
OUTPUT_FIELDS = (("id", QVariant.Type.String), ("ref_col", QVariant.Type.Double), ("ref_row", QVariant.Type.Double),
                 ("tgt_col", QVariant.Type.Double), ("tgt_row", QVariant.Type.Double), ("h", QVariant.Type.Double),
                 ("score", QVariant.Type.Double), ("distinctness", QVariant.Type.Double),
                 ("method", QVariant.Type.String), ("enabled", QVariant.Type.Bool),
                 ("across_px", QVariant.Type.Double), ("h_matched", QVariant.Type.Double))


def _value(v):
    """A number for a Double field; None (an empty cell, NULL) for NaN."""
    v = float(v)
    return v if np.isfinite(v) else None


class TiePointsAlgorithm(SarStereoAlgorithm):
    NAME = "tiepoints"
    GROUP_ID = "sensormodels"

    REFERENCE_RASTER = "REFERENCE_RASTER"
    TARGET_RASTER = "TARGET_RASTER"
    HEIGHT_MIN = "HEIGHT_MIN"
    HEIGHT_MAX = "HEIGHT_MAX"
    DEM = "DEM"
    DEM_DATUM = "DEM_DATUM"
    DEM_MARGIN = "DEM_MARGIN"
    POINTS = "POINTS"
    TIE_POINTS = "TIE_POINTS"
    METHOD = "METHOD"
    MAX_POINTS = "MAX_POINTS"
    WINDOW = "WINDOW"
    AOI = "AOI"
    MATCH_WINDOW = "MATCH_WINDOW"
    MARGIN_PX = "MARGIN_PX"
    OUTPUT = "OUTPUT"
    OUTPUT_REPORT = "OUTPUT_REPORT"

    def displayName(self):  # noqa: N802
        return self.tr("Automatic tie points")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Finds tie points between a Reference image (REFERENCE_RASTER, usually the SAR image with the RPC of "
            "sarstereo:sarrpc) and a Target image (TARGET_RASTER, the optical image whose RPC "
            "sarstereo:blockadjustment corrects), both with RPCs, and writes the table blockadjustment reads "
            "(id, ref_col, ref_row, tgt_col, tgt_row, h, score, distinctness, method, plus across_px and "
            "h_matched), as CSV or GeoPackage.\n\n"
            "Method (METHOD): features (SIFT features of both images, Lowe's ratio test and mutual matches, "
            "for two optical images), structure (for a SAR image: a window of Matching window px, MATCH_WINDOW, "
            "around each reference point mapped into the target at one height and searched along its "
            "epipolar curve, the height sweep, and Margin px, MARGIN_PX, across it, scored by oriented "
            "gradients), or auto (structure when either image is SAR, else features). Every match is then "
            "checked against the RPCs: its height is where it meets the reference pixel's epipolar curve, its "
            "across-curve offset must agree with a robust affine model of all the offsets (a target RPC bias "
            "moves every match across the curves by about the same amount).\n\n"
            "Heights searched: Lowest and Highest height (HEIGHT_MIN, HEIGHT_MAX; m, ellipsoidal), or a DEM "
            "(DEM; its Vertical datum, DEM_DATUM: auto, ellipsoid, egm96 or egm2008) whose heights +- DEM margin "
            "(DEM_MARGIN, m) are searched; with a DEM the "
            "structure method leaves h empty (its windows match the ground at the DEM's height: give "
            "blockadjustment the same DEM), else h is the height where the point meets the curve. Reference "
            "points (POINTS, optional: a table with ref_col, "
            "ref_row or col, row, and id, or a point layer in the reference's display coordinates): the "
            "conjugates of these pixels are wanted (structure method); without it the algorithm chooses up to "
            "Maximum points (MAX_POINTS) itself, spread over a grid, where the reference shows strong "
            "two-dimensional structure (corners, line crossings). Window (WINDOW: col_off,row_off,width,height "
            "in reference pixels) or Area of interest (AOI) limit the search; the target window the RPCs "
            "predict is read.\n\n"
            "The report (OUTPUT_REPORT) counts each step, gives the across-curve offset (median and robust "
            "sigma: the part of a bias the points alone determine) and draws the points on both images. "
            "Results: N_POINTS, ACROSS_MEDIAN_PX, ACROSS_SIGMA_PX.\n\n"
            "Tie points already measured (TIE_POINTS, the blockadjustment table): nothing is matched; the points "
            "are checked against the RPCs (across_px, h_matched, the report) and written out unchanged (their "
            "h and enabled flags as given), so a model can take a user's table where there is one and find the "
            "points where there is none."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        num = QgsProcessingParameterNumber
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.REFERENCE_RASTER, self.tr("Reference image (with RPC; usually the SAR image)")))
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.TARGET_RASTER, self.tr("Target image (with RPC; the one to be corrected)")))
        self.addParameter(num(self.HEIGHT_MIN, self.tr("Lowest height (m, ellipsoidal; or a DEM)"),
                              type=NUMBER_DOUBLE, optional=True))
        self.addParameter(num(self.HEIGHT_MAX, self.tr("Highest height (m, ellipsoidal; or a DEM)"),
                              type=NUMBER_DOUBLE, optional=True))
        self.addParameter(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM"), optional=True))
        self.addParameter(enum_parameter(self.DEM_DATUM, self.tr("Vertical datum of the DEM"), DATUMS, "auto"))
        self.addParameter(num(self.DEM_MARGIN, self.tr("DEM margin (m, searched on either side of the DEM)"),
                              type=NUMBER_DOUBLE, defaultValue=10.0, minValue=0.0))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.POINTS, self.tr("Reference points whose conjugates are wanted"),
            [SOURCE_VECTOR_POINT, SOURCE_VECTOR], optional=True))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.TIE_POINTS, self.tr(
                "Tie points already measured (checked and passed on, nothing matched)"),
            [SOURCE_VECTOR_POINT, SOURCE_VECTOR], optional=True))
        self.addParameter(enum_parameter(self.METHOD, self.tr("Method"), METHODS, "auto"))
        self.addParameter(num(self.MAX_POINTS, self.tr("Maximum points"), type=num.Integer, defaultValue=200,
                              minValue=1))
        self.addParameter(QgsProcessingParameterString(
            self.WINDOW, self.tr("Window (col_off,row_off,width,height in reference pixels)"), optional=True))
        self.addParameter(QgsProcessingParameterExtent(self.AOI, self.tr("Area of interest"), optional=True))
        self.addParameter(advanced(num(self.MATCH_WINDOW, self.tr("Matching window (px, structure method)"),
                                       type=num.Integer, defaultValue=121, minValue=9)))
        self.addParameter(advanced(num(self.MARGIN_PX, self.tr("Margin across the curves (target px, structure "
                                                                "method)"),
                                       type=NUMBER_DOUBLE, defaultValue=8.0, minValue=0.0)))
        self.addParameter(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Tie points"), SOURCE_VECTOR))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Tie point report"), self.tr("HTML files (*.html)"), optional=True,
            createByDefault=True))
        self.addOutput(QgsProcessingOutputNumber("N_POINTS", self.tr("Number of tie points")))
        self.addOutput(QgsProcessingOutputNumber("ACROSS_MEDIAN_PX",
                                                 self.tr("Median across-curve offset in the target (px)")))
        self.addOutput(QgsProcessingOutputNumber("ACROSS_SIGMA_PX",
                                                 self.tr("Robust sigma of the across-curve offsets (px)")))

    # -- mapping -----------------------------------------------------------------------------------------------
    def _heights(self, parameters, context, feedback):
        h_min = optional_number(self, parameters, self.HEIGHT_MIN, context)
        h_max = optional_number(self, parameters, self.HEIGHT_MAX, context)
        dem, _ = open_dem(self, parameters, self.DEM, self.DEM_DATUM, context, feedback)
        if dem is None and (h_min is None) != (h_max is None):
            raise QgsProcessingException(self.tr("Give both HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM."))
        return h_min, h_max, dem

    def _points(self, parameters, context, ref_path, feedback):
        source = self.parameterAsSource(parameters, self.POINTS, context)
        if source is None:
            return None, None
        fields = {f.name().lower(): f.name() for f in source.fields()}
        pixel = next(((fields[c], fields[r]) for c, r in (("ref_col", "ref_row"), ("col", "row"))
                      if c in fields and r in fields), None)
        ids, cols, rows, how = points_as_pixels(source, DisplayMapping.for_raster(ref_path), context, pixel,
                                                what=self.tr("reference points (POINTS)"))
        feedback.pushInfo(self.tr("{n} reference point(s) read from {how}.").format(n=len(ids), how=how))
        return np.column_stack([cols, rows]), np.array(ids, dtype=object)

    def compute(self, parameters, context, feedback, progress):
        ref_path = raster_parameter_source(self, parameters, self.REFERENCE_RASTER, context)
        tgt_path = raster_parameter_source(self, parameters, self.TARGET_RASTER, context)
        if ref_path is None or tgt_path is None:
            raise QgsProcessingException(self.tr("Give both the reference and the target image."))
        ref_path, tgt_path = sensor_raster(ref_path), sensor_raster(tgt_path)
        for role, path in (("reference", ref_path), ("target", tgt_path)):
            note = pixel_grid_note(path, role)
            if note:
                feedback.pushInfo(note)
        h_min, h_max, dem = self._heights(parameters, context, feedback)
        window, box = window_and_box(self, parameters, context)
        points, ids = self._points(parameters, context, ref_path, feedback)
        given_source = self.parameterAsSource(parameters, self.TIE_POINTS, context)
        given = tie_point_table(given_source, what=self.tr("tie point table")) if given_source is not None else None
        if given is not None and points is not None:
            raise QgsProcessingException(self.tr(
                "Give either reference points to match (POINTS) or tie points already measured (TIE_POINTS), "
                "not both."))
        report_out = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        refuse_overwrite([ref_path, tgt_path], [report_out])
        job = find_tie_points(
            ref_path, tgt_path, h_min=h_min, h_max=h_max, dem=dem,
            dem_margin=self.parameterAsDouble(parameters, self.DEM_MARGIN, context),
            method=enum_value(self, parameters, self.METHOD, context), points=points, ids=ids,
            max_points=self.parameterAsInt(parameters, self.MAX_POINTS, context), ref_window=window,
            lonlat_box=box, window_px=self.parameterAsInt(parameters, self.MATCH_WINDOW, context),
            margin_px=self.parameterAsDouble(parameters, self.MARGIN_PX, context),
            keep_quicklooks=bool(report_out), given=given, progress=SubProgress(progress, 0.0, 0.9))
        pts, s = job.points, job.points.summary
        feedback.pushInfo(job.method_note)
        outputs = {}
        with OutputSet() as outs:
            if report_out:
                tie_point_report(job, self.tr("Automatic tie points"), subtitle=f"{ref_path} -> {tgt_path}",
                                 info={"Reference": ref_path, "Target": tgt_path},
                                 ref_name=self.tr("reference ({})").format(Path(ref_path).stem),
                                 tgt_name=self.tr("target ({})").format(Path(tgt_path).stem)).write(
                    outs.add(report_out))
                outputs[self.OUTPUT_REPORT] = report_out
            progress(0.95)
            check_cancelled(progress)  # the last moment a cancel is honoured
        fields = QgsFields()
        for name, kind in OUTPUT_FIELDS:
            fields.append(new_field(name, kind))
        sink, dest = self.parameterAsSink(parameters, self.OUTPUT, context, fields, WKB_NO_GEOMETRY)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))
        h_matched = s.get("h_matched", pts.h)
        for k, row in enumerate(pts.rows()):
            feature = QgsFeature(fields)
            feature.setAttributes([row["id"], row["ref_col"], row["ref_row"], row["tgt_col"], row["tgt_row"],
                                   _value(row["h"]), _value(row["score"]), _value(row["distinctness"]),
                                   row["method"], row["enabled"], _value(pts.across_px[k]), _value(h_matched[k])])
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        outputs[self.OUTPUT] = dest
        outputs.update({"N_POINTS": len(pts), "ACROSS_MEDIAN_PX": float(s.get("across_median_px", float("nan"))),
                        "ACROSS_SIGMA_PX": float(s.get("across_sigma_px", float("nan")))})
        feedback.pushInfo(self.tr(
            "{n} tie points ({method}); across-curve offset in the target: median {m:+.3f} px, robust sigma "
            "{sg:.3f} px.").format(n=len(pts), method=job.method, m=outputs["ACROSS_MEDIAN_PX"],
                                   sg=outputs["ACROSS_SIGMA_PX"]))
        progress(1.0)
        return outputs
