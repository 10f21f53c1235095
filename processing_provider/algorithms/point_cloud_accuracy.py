"""``sarstereo:pointcloudaccuracy``: a point cloud against a reference cloud (LiDAR), the paper's step 5."""

from __future__ import annotations

from pathlib import Path

from qgis.core import (
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterCrs,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProviderRegistry,
)
from qgis.PyQt.QtCore import QCoreApplication

from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.progress import SubProgress, check_cancelled
from ..qgis_compat import FILE_BEHAVIOUR_FILE
from .base import SarStereoAlgorithm
from .params import DATUMS, advanced, enum_parameter, enum_value, open_dem, optional_number

#: the formats the cloud readers take (core.accuracy.cloud)
CLOUD_EXTENSIONS = ("las", "laz", "ply", "csv", "xyz", "txt", "gpkg")
STATS = ("MEAN_X", "MEAN_Y", "MEAN_Z", "STD_X", "STD_Y", "STD_Z", "RMSE_X", "RMSE_Y", "RMSE_Z", "Q25", "Q50", "Q75",
         "MEAN_DIST", "N_EVALUATED", "N_EXCLUDED")


def cloud_filter() -> str:
    """The file dialog's filter of point cloud files."""
    patterns = " ".join(f"*.{e}" for e in CLOUD_EXTENSIONS)
    return QCoreApplication.translate("SarStereoPointClouds", "Point clouds ({patterns});;All files (*.*)").format(
        patterns=patterns)


def cloud_parameter(name: str, description: str, help_text: str, optional: bool = False):
    param = QgsProcessingParameterFile(name, description, behavior=FILE_BEHAVIOUR_FILE,
                                       fileFilter=cloud_filter(), optional=optional)
    param.setHelp(help_text)
    return param


def cloud_source(algorithm, parameters, name: str, context) -> tuple[str, str | None]:
    """(path, layer name or None) of a point cloud parameter: a file, ``file.gpkg|layername=points`` or the id of a
    vector layer of the project (its file)."""
    value = parameters.get(name)
    text = value.strip() if isinstance(value, str) else ""
    project = context.project()
    layer = project.mapLayer(text) if project and text else None
    if layer is None and not isinstance(value, str) and value is not None:
        layer = algorithm.parameterAsVectorLayer(parameters, name, context)
    if layer is not None:
        text = layer.source()
    if not text:
        text = algorithm.parameterAsFile(parameters, name, context) or ""
    if "|" in text:
        parts = QgsProviderRegistry.instance().decodeUri("ogr", text)
        return parts.get("path") or text.split("|")[0], parts.get("layerName") or None
    return text, None


def crs_override(algorithm, parameters, name: str, context) -> str | None:
    """WKT2 of an optional CRS parameter, or None when it is empty."""
    if parameters.get(name) in (None, ""):
        return None
    crs = algorithm.parameterAsCrs(parameters, name, context)
    return crs.toWkt(crs.WKT2_2018) if crs.isValid() else None


def load_cloud(path: str, layer: str | None, crs: str | None, feedback, vertical_datum: str = "auto",
               role: str = ""):
    """Read a cloud; ``crs`` (the CRS parameter) applies to a cloud whose file declares none, a file's own CRS is
    kept; ``vertical_datum`` (auto: the file's, else ellipsoidal) as :func:`core.accuracy.cloud.read_cloud`.
    The reader's notes (the CRS, the vertical datum taken) go to the log, after ``role``."""
    from ...core.accuracy.cloud import read_cloud_with_notes

    cloud, notes = read_cloud_with_notes(path, None, layer, vertical_datum=vertical_datum, crs_default=crs)
    for note in notes:
        feedback.pushInfo(f"{role}: {note}" if role else note)
    return cloud


class PointCloudAccuracyAlgorithm(SarStereoAlgorithm):
    NAME = "pointcloudaccuracy"
    GROUP_ID = "accuracy"

    POINT_CLOUD = "POINT_CLOUD"
    REFERENCE = "REFERENCE"
    K_NEIGHBOURS = "K_NEIGHBOURS"
    MAX_NEIGHBOUR_DISTANCE = "MAX_NEIGHBOUR_DISTANCE"
    DEM = "DEM"
    DEM_DATUM = "DEM_DATUM"
    DEM_THRESHOLD = "DEM_THRESHOLD"
    CLOUD_VERTICAL_DATUM = "CLOUD_VERTICAL_DATUM"
    REFERENCE_VERTICAL_DATUM = "REFERENCE_VERTICAL_DATUM"
    CRS = "CRS"
    OUTPUT_REPORT = "OUTPUT_REPORT"
    OUTPUT_TABLE = "OUTPUT_TABLE"
    OUTPUT_POINTS = "OUTPUT_POINTS"
    N_REMOVED = "N_REMOVED"
    RESULTS = STATS + tuple(f"{k}_FILTERED" for k in STATS) + ("N_REMOVED",)

    def displayName(self):  # noqa: N802
        return self.tr("Point cloud accuracy (against a reference cloud)")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Step 5 of the paper: the accuracy of a reconstructed Point cloud (POINT_CLOUD, e.g. the LAS of "
            "sarstereo:sgmpointcloud) against a Reference point cloud (REFERENCE, e.g. airborne LiDAR such as the "
            "simulator's reference.las). Both are files: LAS/LAZ, PLY, CSV or XYZ/TXT (x, y, z columns) or a "
            "GeoPackage point layer (file.gpkg|layername=... picks a layer). For every point a plane is fitted "
            "to its K nearest reference points (K_NEIGHBOURS, at least 3, default 6 as in the paper); its "
            "perpendicular distance to that plane (m) is the error, split into X, Y and Z components. Points "
            "whose nearest reference points lie farther than the Largest neighbour distance "
            "(MAX_NEIGHBOUR_DISTANCE, m; empty = no limit; a 3-D distance, so it also drops points far above or "
            "below the reference, the worst errors) or whose neighbours are degenerate (collinear, coincident) are "
            "excluded and counted. Points outside the reference's area (no reference point within 5 times the "
            "reference's typical point spacing in plan view) are left out and counted. The cloud is taken into the "
            "reference's CRS; a cloud without a CRS (CSV, XYZ, PLY) takes the CRS given (CRS); projected CRSs in "
            "metres suit best.\n\n"
            "Vertical datums: heights are compared in the reference's datum. The Vertical datum of the cloud "
            "(CLOUD_VERTICAL_DATUM) and of the reference (REFERENCE_VERTICAL_DATUM) are auto, ellipsoid, egm96 or "
            "egm2008: auto takes what the file's CRS declares (a compound CRS such as EPSG:32632+5773 for EGM96 "
            "heights, a 3-D CRS for ellipsoidal heights), else WGS84 ellipsoidal heights (what "
            "sarstereo:sgmpointcloud writes), as the log says; a datum chosen overrides the file's (logged). Where "
            "the two differ the cloud's heights are converted through PROJ's geoid grid (egm2008 needs "
            "us_nga_egm08_25.tif in PROJ's data folder).\n\n"
            "DEM outlier removal as in the paper (SRTM, 5 m): with a DEM (DEM, its Vertical datum DEM_DATUM: "
            "auto, ellipsoid, egm96 or egm2008; both converted to ellipsoidal heights for the comparison), the "
            "statistics are also given for the points within the DEM threshold (DEM_THRESHOLD, m, default 5) of "
            "the DEM.\n\n"
            "Outputs: an HTML report (OUTPUT_REPORT) with the paper's two tables (mean, STD and RMSE of the X, "
            "Y, Z components; 25/50/75 % quantiles and mean of the absolute distance) next to the paper's "
            "Munich and Berlin figures, the exclusions, histograms of the distances before and after the DEM "
            "filter and a map of the points by distance (those closer than 1 m in green); the statistics as a "
            "CSV table (OUTPUT_TABLE, one row per set: all, dem_filtered); optionally the points with their "
            "distance (OUTPUT_POINTS: GeoPackage PointZ, CSV or LAS by its extension; fields distance, dx, dy, "
            "dz, reason: 0 used, 1 too few reference points in reach, 2 degenerate neighbourhood, 3 not finite, "
            "4 removed by the DEM filter, 5 outside the reference's area). Results: MEAN_X, MEAN_Y, MEAN_Z, "
            "STD_X, STD_Y, STD_Z, RMSE_X, "
            "RMSE_Y, RMSE_Z (m), Q25, Q50, Q75, MEAN_DIST (m, of the absolute distance), N_EVALUATED, "
            "N_EXCLUDED for all points; the same with _FILTERED after the DEM filter (NaN without a DEM), and "
            "N_REMOVED (points the DEM filter removed)."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        def helped(param, text):
            param.setHelp(text)
            return param

        num = QgsProcessingParameterNumber
        self.addParameter(cloud_parameter(
            self.POINT_CLOUD, self.tr("Point cloud to assess"),
            self.tr("The reconstructed cloud: LAS/LAZ, PLY, CSV or XYZ (x, y, z; m) or a GeoPackage point layer.")))
        self.addParameter(cloud_parameter(
            self.REFERENCE, self.tr("Reference point cloud (e.g. LiDAR)"),
            self.tr("The reference, e.g. airborne LiDAR (LAS/LAZ, PLY, CSV, XYZ or GeoPackage); its CRS is the "
                    "CRS of the comparison.")))
        self.addParameter(helped(num(
            self.K_NEIGHBOURS, self.tr("Reference points per plane (k)"), type=num.Integer, defaultValue=6,
            minValue=3),
            self.tr("How many nearest reference points the plane of each point is fitted to (at least 3; the "
                    "paper used 6).")))
        self.addParameter(advanced(helped(num(
            self.MAX_NEIGHBOUR_DISTANCE, self.tr("Largest neighbour distance (m)"), type=num.Double,
            optional=True, minValue=0.0),
            self.tr("Points whose k nearest reference points are not all within this 3-D distance (m) are "
                    "excluded (also points far above or below the reference); empty: no limit."))))
        self.addParameter(helped(enum_parameter(
            self.CLOUD_VERTICAL_DATUM, self.tr("Vertical datum of the point cloud"), DATUMS, "auto", optional=True),
            self.tr("auto: as the file's CRS declares (compound or 3-D), else ellipsoidal heights; ellipsoid, egm96 or "
                    "egm2008: the cloud's heights are of that datum.")))
        self.addParameter(helped(enum_parameter(
            self.REFERENCE_VERTICAL_DATUM, self.tr("Vertical datum of the reference"), DATUMS, "auto", optional=True),
            self.tr("auto: as the file's CRS declares (compound or 3-D), else ellipsoidal heights; ellipsoid, egm96 or "
                    "egm2008: the reference's heights are of that datum (LiDAR often comes in geoid heights).")))
        self.addParameter(helped(QgsProcessingParameterRasterLayer(
            self.DEM, self.tr("DEM for the outlier filter (e.g. SRTM)"), optional=True),
            self.tr("A DEM: points farther than the DEM threshold from it (in height) are removed for the second "
                    "set of statistics.")))
        self.addParameter(helped(enum_parameter(self.DEM_DATUM, self.tr("Vertical datum of the DEM"), DATUMS,
                                                "auto"),
                                 self.tr("auto: as the DEM declares (EGM96 where it declares none); ellipsoid, "
                                         "egm96 or egm2008: the DEM's heights are of that datum.")))
        self.addParameter(helped(num(
            self.DEM_THRESHOLD, self.tr("DEM threshold (m)"), type=num.Double, defaultValue=5.0, minValue=0.0),
            self.tr("Points whose height differs from the DEM (ellipsoidal) by more than this (m) are outliers "
                    "(the paper: 5 m from SRTM).")))
        self.addParameter(advanced(helped(QgsProcessingParameterCrs(
            self.CRS, self.tr("CRS of clouds that have none"), optional=True),
            self.tr("The CRS of a cloud whose file declares none (CSV, XYZ, PLY); a projected CRS in metres."))))
        self.addParameter(helped(QgsProcessingParameterFileDestination(
            self.OUTPUT_REPORT, self.tr("Accuracy report"), self.tr("HTML files (*.html)"), optional=True,
            createByDefault=True),
            self.tr("HTML report with the paper's tables, histograms and a map of the distances.")))
        self.addParameter(helped(QgsProcessingParameterFileDestination(
            self.OUTPUT_TABLE, self.tr("Accuracy statistics (CSV)"), self.tr("CSV files (*.csv)"), optional=True,
            createByDefault=True),
            self.tr("One row per set (all, dem_filtered), the columns named as the results (m; counts).")))
        self.addParameter(helped(QgsProcessingParameterFileDestination(
            self.OUTPUT_POINTS, self.tr("Points with their distance"),
            self.tr("GeoPackage (*.gpkg);;CSV files (*.csv);;LAS files (*.las)"), optional=True,
            createByDefault=False),
            self.tr("Every point of the cloud (in the reference's CRS) with distance, dx, dy, dz (m) and reason; "
                    "GeoPackage PointZ, CSV or LAS by the extension.")))
        descriptions = {
            "MEAN_X": self.tr("Mean of the X components (m)"), "MEAN_Y": self.tr("Mean of the Y components (m)"),
            "MEAN_Z": self.tr("Mean of the Z components (m)"), "STD_X": self.tr("STD of the X components (m)"),
            "STD_Y": self.tr("STD of the Y components (m)"), "STD_Z": self.tr("STD of the Z components (m)"),
            "RMSE_X": self.tr("RMSE of the X components (m)"), "RMSE_Y": self.tr("RMSE of the Y components (m)"),
            "RMSE_Z": self.tr("RMSE of the Z components (m)"),
            "Q25": self.tr("25 % quantile of the absolute distance (m)"),
            "Q50": self.tr("Median of the absolute distance (m)"),
            "Q75": self.tr("75 % quantile of the absolute distance (m)"),
            "MEAN_DIST": self.tr("Mean of the absolute distance (m)"),
            "N_EVALUATED": self.tr("Points evaluated"), "N_EXCLUDED": self.tr("Points excluded"),
        }
        for key in STATS:
            self.addOutput(QgsProcessingOutputNumber(key, descriptions[key]))
        for key in STATS:
            self.addOutput(QgsProcessingOutputNumber(
                f"{key}_FILTERED", self.tr("{what}, after the DEM filter").format(what=descriptions[key])))
        self.addOutput(QgsProcessingOutputNumber(self.N_REMOVED, self.tr("Points removed by the DEM filter")))

    def compute(self, parameters, context, feedback, progress):
        from ...core.accuracy.assess import assess
        from ...core.accuracy.report import accuracy_report, statistics_row, write_statistics_csv

        cloud_path, cloud_layer = cloud_source(self, parameters, self.POINT_CLOUD, context)
        ref_path, ref_layer = cloud_source(self, parameters, self.REFERENCE, context)
        if not cloud_path or not ref_path:
            raise QgsProcessingException(self.tr("Give both the point cloud and the reference point cloud."))
        crs = crs_override(self, parameters, self.CRS, context)
        report_out = self.parameterAsFileOutput(parameters, self.OUTPUT_REPORT, context)
        table_out = self.parameterAsFileOutput(parameters, self.OUTPUT_TABLE, context)
        points_out = self.parameterAsFileOutput(parameters, self.OUTPUT_POINTS, context)
        if points_out and Path(points_out).suffix.lower() not in (".gpkg", ".csv", ".las"):
            raise QgsProcessingException(self.tr(
                "OUTPUT_POINTS {path}: give a .gpkg, .csv or .las file.").format(path=points_out))
        dem, dem_path = open_dem(self, parameters, self.DEM, self.DEM_DATUM, context, feedback)
        refuse_overwrite([cloud_path, ref_path, dem_path], [report_out, table_out, points_out])

        cloud = load_cloud(cloud_path, cloud_layer, crs, feedback,
                           enum_value(self, parameters, self.CLOUD_VERTICAL_DATUM, context), self.tr("Point cloud"))
        progress(0.05)
        check_cancelled(progress)
        reference = load_cloud(ref_path, ref_layer, crs, feedback,
                               enum_value(self, parameters, self.REFERENCE_VERTICAL_DATUM, context),
                               self.tr("Reference"))
        progress(0.15)
        check_cancelled(progress)
        k = self.parameterAsInt(parameters, self.K_NEIGHBOURS, context)
        threshold = self.parameterAsDouble(parameters, self.DEM_THRESHOLD, context)
        result = assess(cloud, reference, k=k,
                        max_distance=optional_number(self, parameters, self.MAX_NEIGHBOUR_DISTANCE, context),
                        dem=dem, dem_threshold=threshold, progress=SubProgress(progress, 0.15, 0.85))
        for note in result.notes:
            feedback.pushWarning(note)

        outputs = {}
        with OutputSet() as outs:
            if report_out:
                info = {"Point cloud": cloud_path + (f" ({cloud_layer})" if cloud_layer else ""),
                        "Reference point cloud": ref_path + (f" ({ref_layer})" if ref_layer else ""),
                        "CRS of the comparison": result.cloud.crs.name,
                        "Heights compared in": self._datum_line(cloud, reference)}
                if dem is not None:
                    info["DEM"] = f"{dem.description}, threshold {threshold:g} m"
                accuracy_report(result, self.tr("Point cloud accuracy"), subtitle=f"{cloud_path} -> {ref_path}",
                                info=info, reference_name=Path(ref_path).name).write(outs.add(report_out))
                outputs[self.OUTPUT_REPORT] = report_out
            progress(0.9)
            if table_out:
                write_statistics_csv(outs.add(table_out), result)
                outputs[self.OUTPUT_TABLE] = table_out
            if points_out:
                from ...core.accuracy.cloud import write_cloud

                write_cloud(outs.add(points_out), self._with_distances(result))
                outputs[self.OUTPUT_POINTS] = points_out
            progress(1.0)
            check_cancelled(progress)  # the last moment a cancel is honoured

        before = statistics_row(result.before)
        after = statistics_row(result.after) if result.after is not None else None
        outputs.update(before)
        for key in STATS:
            outputs[f"{key}_FILTERED"] = after[key] if after is not None else float("nan")
        n_removed = int((~result.keep).sum()) if result.keep is not None else 0
        outputs[self.N_REMOVED] = n_removed
        feedback.pushInfo(self._summary(before, self.tr("all points")))
        if after is not None:
            feedback.pushInfo(self._summary(after, self.tr("after the DEM filter ({n} removed, |z - DEM| > {t:g} "
                                                           "m)").format(n=n_removed, t=threshold)))
        return outputs

    def _summary(self, row: dict, which: str) -> str:
        return self.tr(
            "{which}: {n} points evaluated, {x} excluded; mean X, Y, Z {mx:+.3f}, {my:+.3f}, {mz:+.3f} m; STD "
            "{sx:.3f}, {sy:.3f}, {sz:.3f} m; RMSE {rx:.3f}, {ry:.3f}, {rz:.3f} m; absolute distance: quantiles "
            "25/50/75 % {q25:.3f}, {q50:.3f}, {q75:.3f} m, mean {md:.3f} m.").format(
            which=which, n=row["N_EVALUATED"], x=row["N_EXCLUDED"], mx=row["MEAN_X"], my=row["MEAN_Y"],
            mz=row["MEAN_Z"], sx=row["STD_X"], sy=row["STD_Y"], sz=row["STD_Z"], rx=row["RMSE_X"], ry=row["RMSE_Y"],
            rz=row["RMSE_Z"], q25=row["Q25"], q50=row["Q50"], q75=row["Q75"], md=row["MEAN_DIST"])

    def _datum_line(self, cloud, reference) -> str:
        from ...core.vertical import DATUM_NAMES

        if cloud.vertical_datum == reference.vertical_datum:
            return self.tr("{datum} (both clouds)").format(datum=DATUM_NAMES[reference.vertical_datum])
        return self.tr("{datum} (the reference's); the point cloud's {other} converted").format(
            datum=DATUM_NAMES[reference.vertical_datum], other=DATUM_NAMES[cloud.vertical_datum])

    @staticmethod
    def _with_distances(result):
        """The assessed cloud with its per-point distance fields (mapping only: the values are the result's)."""
        from ...core.accuracy.types import Cloud

        d = result.distances
        attributes = dict(result.cloud.attributes)
        attributes.update({"distance": d.distance, "dx": d.dx, "dy": d.dy, "dz": d.dz, "reason": d.reason})
        c = result.cloud
        return Cloud(c.x, c.y, c.z, c.crs, attributes, c.source, c.vertical_datum)
