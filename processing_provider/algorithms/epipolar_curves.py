"""``sarstereo:epipolarcurves``: epipolar curves of source pixels in a target image, as layers."""

from __future__ import annotations

import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsFeature,
    QgsFeatureSink,
    QgsField,
    QgsFields,
    QgsGeometry,
    QgsLineString,
    QgsPoint,
    QgsPointXY,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QVariant

from ...core.epipolar import compute_epipolar_curves, straightness
from ...core.epipolar.report import epipolar_report
from ...core.io.display import DisplayMapping, sensor_raster
from ...core.rpc.io import read_raster_rpc
from .base import SarStereoAlgorithm


def _crs(mapping: DisplayMapping) -> QgsCoordinateReferenceSystem:
    if not mapping.crs:
        return QgsCoordinateReferenceSystem()
    return QgsCoordinateReferenceSystem(mapping.crs)


class EpipolarCurvesAlgorithm(SarStereoAlgorithm):
    NAME = "epipolarcurves"
    GROUP_ID = "stereo"

    SOURCE_RASTER = "SOURCE_RASTER"
    TARGET_RASTER = "TARGET_RASTER"
    POINTS = "POINTS"
    HEIGHT_MIN = "HEIGHT_MIN"
    HEIGHT_MAX = "HEIGHT_MAX"
    HEIGHT_STEP = "HEIGHT_STEP"
    OUTPUT = "OUTPUT"
    OUTPUT_POINTS = "OUTPUT_POINTS"
    OUTPUT_REPORT = "OUTPUT_REPORT"

    def displayName(self):  # noqa: N802
        return self.tr("Epipolar curves")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Epipolar curves of pixels of a source image in a target image (any rasters with an RPC: a file, "
            "a VRT from sarstereo:sarrpc or sarstereo:attachrpc, a layer): each pixel is localised with the "
            "source RPC at the heights HEIGHT_MIN, HEIGHT_MIN + HEIGHT_STEP, ..., HEIGHT_MAX (m, ellipsoidal; "
            "default: the heights both RPCs are valid for) and projected with the target RPC. POINTS is a "
            "table or layer: with fields col and row (source pixels, GDAL convention: 0,0 is the image's "
            "top-left corner) those are used; otherwise the point geometries, in the source raster's display "
            "coordinates as QGIS shows it (EPSG:4326 for a raster shown through its RPC, pixel space x = col, "
            "y = -row for a raster without georeferencing). OUTPUT holds one line per point in the target "
            "raster's display coordinates, vertices in height order, with the straightness of the curve "
            "(RMS and maximum residual of a straight-line fit, maximum residual of a parabola fit, length, in "
            "target pixels); OUTPUT_POINTS every vertex with its height and target pixel. Points outside the "
            "source image are reported and skipped."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterRasterLayer(self.SOURCE_RASTER, self.tr("Source image (with RPC)")))
        self.addParameter(QgsProcessingParameterRasterLayer(self.TARGET_RASTER, self.tr("Target image (with RPC)")))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.POINTS, self.tr("Source points (fields col, row; or point geometries)"),
            [QgsProcessing.TypeVector]))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MIN, self.tr("Lowest height (m, ellipsoidal; empty: from the RPCs)"),
            type=QgsProcessingParameterNumber.Double, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MAX, self.tr("Highest height (m, ellipsoidal; empty: from the RPCs)"),
            type=QgsProcessingParameterNumber.Double, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_STEP, self.tr("Height step (m)"), type=QgsProcessingParameterNumber.Double,
            defaultValue=10.0, minValue=0.001))
        self.addParameter(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Epipolar curves"), QgsProcessing.TypeVectorLine))
        self.addParameter(QgsProcessingParameterFeatureSink(
            self.OUTPUT_POINTS, self.tr("Epipolar curve vertices"), QgsProcessing.TypeVectorPoint, optional=True,
            createByDefault=True))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Straightness and conjugacy report"), self.tr("HTML files (*.html)"),
            optional=True, createByDefault=False))
        self.addOutput(QgsProcessingOutputNumber("N_CURVES", self.tr("Number of curves")))
        self.addOutput(QgsProcessingOutputNumber("N_SKIPPED", self.tr("Points skipped")))

    def _source_pixels(self, source, layer_crs, mapping, context, feedback):
        fields = {f.name().lower(): f.name() for f in source.fields()}
        id_field = fields.get("id") or fields.get("src_id")
        ids, cols, rows = [], [], []
        transform = None
        use_fields = "col" in fields and "row" in fields
        if not use_fields and mapping.kind != "pixel":
            transform = QgsCoordinateTransform(source.sourceCrs(), layer_crs, context.transformContext())
        for feature in source.getFeatures():
            ident = feature[id_field] if id_field else feature.id()
            if use_fields:
                try:
                    cols.append(float(feature[fields["col"]]))
                    rows.append(float(feature[fields["row"]]))
                except (TypeError, ValueError) as err:
                    raise QgsProcessingException(self.tr(
                        "Point {id}: col/row are not numbers.").format(id=ident)) from err
            else:
                geom = feature.geometry()
                if geom.isNull() or geom.type() != QgsWkbTypes.PointGeometry:
                    raise QgsProcessingException(self.tr(
                        "Point {id} has neither col/row fields nor a point geometry.").format(id=ident))
                pt = geom.asPoint() if not geom.isMultipart() else geom.asMultiPoint()[0]
                if transform is not None and layer_crs.isValid() and source.sourceCrs().isValid():
                    pt = transform.transform(pt)
                c, r = mapping.to_pixel(pt.x(), pt.y())
                cols.append(float(c))
                rows.append(float(r))
            ids.append(ident)
        if not ids:
            raise QgsProcessingException(self.tr("The points table is empty."))
        how = self.tr("fields col/row") if use_fields else self.tr("point geometries ({})").format(
            mapping.describe())
        feedback.pushInfo(self.tr("{n} source point(s) read from {how}.").format(n=len(ids), how=how))
        return ids, np.array(cols), np.array(rows)

    def compute(self, parameters, context, feedback, progress):
        src_layer = self.parameterAsRasterLayer(parameters, self.SOURCE_RASTER, context)
        tgt_layer = self.parameterAsRasterLayer(parameters, self.TARGET_RASTER, context)
        if src_layer is None or tgt_layer is None:
            raise QgsProcessingException(self.tr("Give both the source and the target image."))
        src_rpc = read_raster_rpc(sensor_raster(src_layer.source()))  # a pixel-space display copy works too
        tgt_rpc = read_raster_rpc(sensor_raster(tgt_layer.source()))
        src_map = DisplayMapping.for_raster(src_layer.source())
        tgt_map = DisplayMapping.for_raster(tgt_layer.source())
        lo = max(src_rpc.height_range[0], tgt_rpc.height_range[0])
        hi = min(src_rpc.height_range[1], tgt_rpc.height_range[1])
        h_min = self.parameterAsDouble(parameters, self.HEIGHT_MIN, context) \
            if parameters.get(self.HEIGHT_MIN) not in (None, "") else lo
        h_max = self.parameterAsDouble(parameters, self.HEIGHT_MAX, context) \
            if parameters.get(self.HEIGHT_MAX) not in (None, "") else hi
        h_step = self.parameterAsDouble(parameters, self.HEIGHT_STEP, context)
        if hi <= lo:
            raise QgsProcessingException(self.tr(
                "The RPCs have no height in common (source {a:.0f}..{b:.0f} m, target {c:.0f}..{d:.0f} m): "
                "they cannot belong to one scene.").format(a=src_rpc.height_range[0], b=src_rpc.height_range[1],
                                                           c=tgt_rpc.height_range[0], d=tgt_rpc.height_range[1]))
        source = self.parameterAsSource(parameters, self.POINTS, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.POINTS))
        ids, cols, rows = self._source_pixels(source, src_layer.crs(), src_map, context, feedback)
        progress(0.2)
        curves = compute_epipolar_curves(src_rpc, tgt_rpc, cols, rows, h_min, h_max, h_step,
                                         source_size=(src_map.width, src_map.height))
        progress(0.6)
        fields = QgsFields()
        for name, kind in (("src_id", QVariant.String), ("src_col", QVariant.Double), ("src_row", QVariant.Double),
                           ("h_min", QVariant.Double), ("h_max", QVariant.Double), ("h_step", QVariant.Double),
                           ("lin_rms_px", QVariant.Double), ("lin_max_px", QVariant.Double),
                           ("quad_max_px", QVariant.Double), ("length_px", QVariant.Double)):
            fields.append(QgsField(name, kind))
        crs = _crs(tgt_map)
        sink, dest = self.parameterAsSink(parameters, self.OUTPUT, context, fields, QgsWkbTypes.LineString, crs)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))
        pfields = QgsFields()
        for name, kind in (("src_id", QVariant.String), ("src_col", QVariant.Double), ("src_row", QVariant.Double),
                           ("h", QVariant.Double), ("col", QVariant.Double), ("row", QVariant.Double)):
            pfields.append(QgsField(name, kind))
        psink, pdest = self.parameterAsSink(parameters, self.OUTPUT_POINTS, context, pfields, QgsWkbTypes.Point, crs)
        skipped = 0
        for i, ident in enumerate(ids):
            if progress.cancelled():
                break
            if curves.problems[i]:
                skipped += 1
                feedback.pushWarning(self.tr("Point {id} skipped: {why}.").format(id=ident, why=curves.problems[i]))
                continue
            x, y = tgt_map.to_display(curves.col[i], curves.row[i])
            st = straightness(curves.col[i], curves.row[i])
            feature = QgsFeature(fields)
            feature.setGeometry(QgsGeometry(QgsLineString([QgsPoint(float(a), float(b)) for a, b in zip(x, y)])))
            feature.setAttributes([str(ident), float(cols[i]), float(rows[i]), float(h_min), float(h_max),
                                   float(h_step), st["lin_rms_px"], st["lin_max_px"], st["quad_max_px"],
                                   st["length_px"]])
            sink.addFeature(feature, QgsFeatureSink.FastInsert)
            if psink is not None:
                for k, h in enumerate(curves.heights):
                    pf = QgsFeature(pfields)
                    pf.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(float(x[k]), float(y[k]))))
                    pf.setAttributes([str(ident), float(cols[i]), float(rows[i]), float(h), float(curves.col[i, k]),
                                      float(curves.row[i, k])])
                    psink.addFeature(pf, QgsFeatureSink.FastInsert)
            progress(0.6 + 0.4 * (i + 1) / len(ids))
        feedback.pushInfo(self.tr("Heights {lo:g}..{hi:g} m every {st:g} m; the target is {how}.").format(
            lo=h_min, hi=h_max, st=h_step, how=tgt_map.describe()))
        results = {self.OUTPUT: dest, "N_CURVES": len(ids) - skipped, "N_SKIPPED": skipped}
        report_path = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        if report_path:
            first = next((i for i in range(len(ids)) if not curves.problems[i]), None)
            if first is None:
                raise QgsProcessingException(self.tr("No point has a curve, so there is nothing to report."))
            epipolar_report(src_rpc, tgt_rpc, curves, ids, first, h_min, h_max, h_step,
                            title=self.tr("Epipolar curves: straightness and conjugacy"),
                            subtitle=f"{src_layer.name()} -> {tgt_layer.name()}").write(report_path)
            results[self.OUTPUT_REPORT] = report_path
        if psink is not None:
            results[self.OUTPUT_POINTS] = pdest
        return results
