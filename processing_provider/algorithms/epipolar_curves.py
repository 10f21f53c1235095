"""``sarstereo:epipolarcurves``: epipolar curves of source pixels in a target image, as layers."""

from __future__ import annotations

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsGeometry,
    QgsLineString,
    QgsPoint,
    QgsPointXY,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)
from qgis.PyQt.QtCore import QVariant

from ...core.epipolar import compute_epipolar_curves, straightness
from ...core.epipolar.report import epipolar_report
from ...core.io.display import DisplayMapping, sensor_raster
from ...core.io.outputs import OutputSet
from ...core.progress import check_cancelled
from ...core.rpc.io import pixel_grid_note, read_raster_rpc
from ...core.sensor import common_height_range
from ..layers import points_as_pixels, raster_parameter_source
from ..qgis_compat import (
    FIELD_NUMERIC,
    NUMBER_DOUBLE,
    SOURCE_VECTOR,
    SOURCE_VECTOR_LINE,
    SOURCE_VECTOR_POINT,
    WKB_LINESTRING,
    WKB_POINT,
    new_field,
)
from .base import SarStereoAlgorithm
from .params import optional_number

#: (col, row) field names tried, in order, when COL_FIELD/ROW_FIELD are not given
DEFAULT_FIELDS = (("col", "row"), ("ref_col", "ref_row"))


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
    COL_FIELD = "COL_FIELD"
    ROW_FIELD = "ROW_FIELD"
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
            "Epipolar curves of pixels of a Source image in a Target image (SOURCE_RASTER, TARGET_RASTER: any "
            "rasters with an RPC: a file, a VRT from sarstereo:sarrpc or sarstereo:attachrpc, a layer; rasters "
            "that also carry GCPs work too): each pixel is localised with the source RPC at the heights Lowest "
            "height, Lowest height + Height step, ..., Highest height (HEIGHT_MIN, HEIGHT_STEP, HEIGHT_MAX; m, "
            "ellipsoidal; default: the heights both RPCs are valid for; heights outside an RPC's "
            "HEIGHT_OFF ± HEIGHT_SCALE are refused) and projected with the target RPC.\n\n"
            "Source points (POINTS) is a point layer or a table (a CSV such as the simulator's tiepoints.csv). "
            "With the Column field and Row field (COL_FIELD, ROW_FIELD; default: fields col and row, else "
            "ref_col and ref_row) the source pixels are read from the attributes (GDAL convention: 0,0 is the "
            "image's top-left corner); without such fields, from the point geometries, in the source raster's "
            "display coordinates as QGIS shows it (EPSG:4326 for a raster shown through its RPC, pixel space "
            "x = col, y = -row for a raster without georeferencing).\n\n"
            "Epipolar curves (OUTPUT) holds one line per point in the target raster's display coordinates, "
            "vertices in height order, with the straightness of the curve (RMS and maximum residual of a "
            "straight-line fit, maximum residual of a parabola fit, length, in target pixels) and the number "
            "of its vertices outside the target image; Epipolar curve vertices (OUTPUT_POINTS) every vertex "
            "with its height, target pixel and whether it lies in the target image. Points outside the source "
            "image, and curves that lie wholly outside the target image, are reported and skipped; when no "
            "curve reaches the target image the images do not overlap over those heights and the algorithm "
            "stops with that message."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterRasterLayer(self.SOURCE_RASTER, self.tr("Source image (with RPC)")))
        self.addParameter(QgsProcessingParameterRasterLayer(self.TARGET_RASTER, self.tr("Target image (with RPC)")))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.POINTS, self.tr("Source points (point layer, or table with pixel fields)"),
            [SOURCE_VECTOR_POINT, SOURCE_VECTOR]))
        self.addParameter(QgsProcessingParameterField(
            self.COL_FIELD, self.tr("Column field (source pixels)"), parentLayerParameterName=self.POINTS,
            type=FIELD_NUMERIC, optional=True))
        self.addParameter(QgsProcessingParameterField(
            self.ROW_FIELD, self.tr("Row field (source pixels)"), parentLayerParameterName=self.POINTS,
            type=FIELD_NUMERIC, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MIN, self.tr("Lowest height (m, ellipsoidal; empty: from the RPCs)"),
            type=NUMBER_DOUBLE, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_MAX, self.tr("Highest height (m, ellipsoidal; empty: from the RPCs)"),
            type=NUMBER_DOUBLE, optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            self.HEIGHT_STEP, self.tr("Height step (m)"), type=NUMBER_DOUBLE,
            defaultValue=10.0, minValue=0.001))
        self.addParameter(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Epipolar curves"), SOURCE_VECTOR_LINE))
        self.addParameter(QgsProcessingParameterFeatureSink(
            self.OUTPUT_POINTS, self.tr("Epipolar curve vertices"), SOURCE_VECTOR_POINT, optional=True,
            createByDefault=True))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Straightness and conjugacy report"), self.tr("HTML files (*.html)"),
            optional=True, createByDefault=False))
        self.addOutput(QgsProcessingOutputNumber("N_CURVES", self.tr("Number of curves")))
        self.addOutput(QgsProcessingOutputNumber("N_SKIPPED", self.tr("Points skipped")))

    # -- the points ---------------------------------------------------------------------
    def _pixel_fields(self, source, parameters, context):
        """(col field, row field) to read, or None to read point geometries."""
        fields = {f.name().lower(): f.name() for f in source.fields()}
        col = self.parameterAsString(parameters, self.COL_FIELD, context)
        row = self.parameterAsString(parameters, self.ROW_FIELD, context)
        if col or row:
            missing = [n for n in (col, row) if not n or n.lower() not in fields]
            if missing or not (col and row):
                raise QgsProcessingException(self.tr(
                    "Give both the column and the row field; the points have the fields {have}.").format(
                    have=", ".join(fields.values()) or self.tr("none")))
            return fields[col.lower()], fields[row.lower()]
        for c, r in DEFAULT_FIELDS:
            if c in fields and r in fields:
                return fields[c], fields[r]
        return None

    def _source_pixels(self, source, parameters, mapping, context, feedback):
        pixel_fields = self._pixel_fields(source, parameters, context)
        ids, cols, rows, how = points_as_pixels(
            source, mapping, context, pixel_fields, id_fields=("id", "src_id"), what=self.tr("points"),
            hint=self.tr("Name pixel fields col/row or ref_col/ref_row, or choose the Column field and Row field "
                         "(COL_FIELD, ROW_FIELD)."))
        feedback.pushInfo(self.tr("{n} source point(s) read from {how}.").format(n=len(ids), how=how))
        return ids, cols, rows

    # -- running -----------------------------------------------------------------------------
    def compute(self, parameters, context, feedback, progress):
        src_path = raster_parameter_source(self, parameters, self.SOURCE_RASTER, context)
        tgt_path = raster_parameter_source(self, parameters, self.TARGET_RASTER, context)
        if src_path is None or tgt_path is None:
            raise QgsProcessingException(self.tr("Give both the source and the target image."))
        src_rpc = read_raster_rpc(sensor_raster(src_path))  # a pixel-space display copy works too
        tgt_rpc = read_raster_rpc(sensor_raster(tgt_path))
        for role, path in (("source", src_path), ("target", tgt_path)):
            note = pixel_grid_note(sensor_raster(path), role)  # src_col/src_row, col/row: a window's own grid
            if note:
                feedback.pushInfo(note)
        src_map = DisplayMapping.for_raster(src_path)
        tgt_map = DisplayMapping.for_raster(tgt_path)
        lo, hi = common_height_range(src_rpc, tgt_rpc)
        h_min = optional_number(self, parameters, self.HEIGHT_MIN, context)
        h_max = optional_number(self, parameters, self.HEIGHT_MAX, context)
        h_min = lo if h_min is None else h_min
        h_max = hi if h_max is None else h_max
        h_step = self.parameterAsDouble(parameters, self.HEIGHT_STEP, context)
        source = self.parameterAsSource(parameters, self.POINTS, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.POINTS))
        ids, cols, rows = self._source_pixels(source, parameters, src_map, context, feedback)
        progress(0.2)
        curves = compute_epipolar_curves(src_rpc, tgt_rpc, cols, rows, h_min, h_max, h_step,
                                         source_size=(src_map.width, src_map.height),
                                         target_size=(tgt_map.width, tgt_map.height))
        curves.require_overlap()
        progress(0.5)

        # everything is computed before anything is written, so a cancel up to here leaves nothing behind
        lines, vertices, skipped = [], [], 0
        for i, ident in enumerate(ids):
            check_cancelled(progress)
            if curves.problems[i]:
                skipped += 1
                feedback.pushWarning(self.tr("Point {id} skipped: {why}.").format(id=ident, why=curves.problems[i]))
                continue
            x, y = tgt_map.to_display(curves.col[i], curves.row[i])
            st = straightness(curves.col[i], curves.row[i])
            lines.append((ident, i, x, y, st, int(curves.n_outside[i])))
            for k, h in enumerate(curves.heights):
                vertices.append((ident, i, k, float(h), float(x[k]), float(y[k])))
            progress(0.5 + 0.3 * (i + 1) / len(ids))
        if skipped:
            feedback.pushWarning(self.tr("{n} of {m} point(s) have no curve in the target image.").format(
                n=skipped, m=len(ids)))
        report_path = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        results = {"N_CURVES": len(lines), "N_SKIPPED": skipped}
        with OutputSet() as outs:
            if report_path:
                first = next(i for i in range(len(ids)) if not curves.problems[i])
                epipolar_report(src_rpc, tgt_rpc, curves, ids, first, h_min, h_max, h_step,
                                title=self.tr("Epipolar curves: straightness and conjugacy"),
                                subtitle=f"{src_path} -> {tgt_path}").write(outs.add(report_path))
                results[self.OUTPUT_REPORT] = report_path
            progress(0.9)
            check_cancelled(progress)  # the last moment a cancel is honoured
        results.update(self._write_layers(parameters, context, tgt_map, curves, cols, rows, h_min, h_max, h_step,
                                          lines, vertices))
        feedback.pushInfo(self.tr("Heights {lo:g}..{hi:g} m every {st:g} m; the target is {how}.").format(
            lo=h_min, hi=h_max, st=h_step, how=tgt_map.describe()))
        return results

    def _write_layers(self, parameters, context, tgt_map, curves, cols, rows, h_min, h_max, h_step, lines,
                      vertices) -> dict:
        """Create the sinks and write every feature (not interrupted: the sinks are either absent or whole)."""
        fields = QgsFields()
        for name, kind in (("src_id", QVariant.Type.String), ("src_col", QVariant.Type.Double),
                           ("src_row", QVariant.Type.Double), ("h_min", QVariant.Type.Double),
                           ("h_max", QVariant.Type.Double), ("h_step", QVariant.Type.Double),
                           ("lin_rms_px", QVariant.Type.Double), ("lin_max_px", QVariant.Type.Double),
                           ("quad_max_px", QVariant.Type.Double), ("length_px", QVariant.Type.Double),
                           ("n_outside", QVariant.Type.Int)):
            fields.append(new_field(name, kind))
        crs = _crs(tgt_map)
        sink, dest = self.parameterAsSink(parameters, self.OUTPUT, context, fields, WKB_LINESTRING, crs)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, self.OUTPUT))
        for ident, i, x, y, st, n_out in lines:
            feature = QgsFeature(fields)
            feature.setGeometry(QgsGeometry(QgsLineString([QgsPoint(float(a), float(b)) for a, b in zip(x, y)])))
            feature.setAttributes([str(ident), float(cols[i]), float(rows[i]), float(h_min), float(h_max),
                                   float(h_step), st["lin_rms_px"], st["lin_max_px"], st["quad_max_px"],
                                   st["length_px"], n_out])
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
        results = {self.OUTPUT: dest}
        pfields = QgsFields()
        for name, kind in (("src_id", QVariant.Type.String), ("src_col", QVariant.Type.Double),
                           ("src_row", QVariant.Type.Double),
                           ("h", QVariant.Type.Double), ("col", QVariant.Type.Double), ("row", QVariant.Type.Double),
                           ("inside", QVariant.Type.Bool)):
            pfields.append(new_field(name, kind))
        psink, pdest = self.parameterAsSink(parameters, self.OUTPUT_POINTS, context, pfields, WKB_POINT, crs)
        if psink is not None:
            for ident, i, k, h, x, y in vertices:
                pf = QgsFeature(pfields)
                pf.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(x, y)))
                pf.setAttributes([str(ident), float(cols[i]), float(rows[i]), h, float(curves.col[i, k]),
                                  float(curves.row[i, k]), bool(curves.inside[i, k])])
                psink.addFeature(pf, QgsFeatureSink.Flag.FastInsert)
            results[self.OUTPUT_POINTS] = pdest
        return results
