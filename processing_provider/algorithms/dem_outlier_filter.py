"""``sarstereo:demoutlierfilter``: a point cloud without the points far off a DEM (the paper: 5 m from SRTM)."""

from __future__ import annotations

from pathlib import Path

from qgis.core import (
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterCrs,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)

from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.progress import check_cancelled
from ..qgis_compat import NUMBER_DOUBLE
from .base import SarStereoAlgorithm
from .params import DATUMS, advanced, enum_parameter, enum_value, open_dem
from .point_cloud_accuracy import cloud_parameter, cloud_source, crs_override, load_cloud

#: the formats OUTPUT may have (the first is the default)
OUTPUT_EXTENSIONS = (".las", ".laz", ".ply", ".csv", ".xyz", ".txt", ".gpkg")


class DemOutlierFilterAlgorithm(SarStereoAlgorithm):
    NAME = "demoutlierfilter"
    GROUP_ID = "accuracy"

    POINT_CLOUD = "POINT_CLOUD"
    DEM = "DEM"
    DEM_DATUM = "DEM_DATUM"
    THRESHOLD = "THRESHOLD"
    CLOUD_VERTICAL_DATUM = "CLOUD_VERTICAL_DATUM"
    CRS = "CRS"
    OUTPUT = "OUTPUT"
    N_IN = "N_IN"
    N_REMOVED = "N_REMOVED"

    def displayName(self):  # noqa: N802
        return self.tr("DEM outlier filter (point cloud)")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Removes the points of a Point cloud (POINT_CLOUD: LAS/LAZ, PLY, CSV or XYZ/TXT with x, y, z columns, "
            "or a GeoPackage point layer) whose height differs from a DEM (DEM, e.g. SRTM; its Vertical datum "
            "DEM_DATUM: auto, ellipsoid, egm96 or egm2008) by more than the Threshold (THRESHOLD, m, default 5 "
            "as in the paper). The cloud's Vertical datum (CLOUD_VERTICAL_DATUM: auto, ellipsoid, egm96 or "
            "egm2008; auto: what the file's CRS declares, compound or 3-D, else ellipsoidal heights as "
            "sarstereo:sgmpointcloud writes them; a datum chosen overrides the file's, logged) and the DEM's are "
            "both converted to ellipsoidal heights through PROJ's geoid grids, the DEM bilinear at each point. "
            "Points where the "
            "DEM has no height (outside it, no-data) are kept and counted in the log. A cloud without a CRS "
            "(CSV, XYZ, PLY) takes the CRS given (CRS).\n\n"
            "Output: the cleaned cloud (OUTPUT) in the input's CRS and heights with its attributes, in the format "
            "of its extension: .las (default; LAS 1.4, the input's coordinate scales where it is a LAS), .laz, .ply, "
            ".csv, .xyz, .txt or .gpkg. Results: N_IN (points read), N_REMOVED (points removed)."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        def helped(param, text):
            param.setHelp(text)
            return param

        self.addParameter(cloud_parameter(
            self.POINT_CLOUD, self.tr("Point cloud"),
            self.tr("The cloud to clean: LAS/LAZ, PLY, CSV or XYZ (x, y, z; m) or a GeoPackage point layer; "
                    "its heights' datum: CLOUD_VERTICAL_DATUM.")))
        self.addParameter(helped(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM (e.g. SRTM)")),
                                 self.tr("The DEM the points are compared with (heights in m).")))
        self.addParameter(helped(enum_parameter(self.DEM_DATUM, self.tr("Vertical datum of the DEM"), DATUMS,
                                                "auto"),
                                 self.tr("auto: as the DEM declares (EGM96 where it declares none); ellipsoid, "
                                         "egm96 or egm2008: the DEM's heights are of that datum.")))
        self.addParameter(helped(enum_parameter(
            self.CLOUD_VERTICAL_DATUM, self.tr("Vertical datum of the point cloud"), DATUMS, "auto", optional=True),
            self.tr("auto: as the file's CRS declares (compound or 3-D), else ellipsoidal heights; ellipsoid, egm96 or "
                    "egm2008: the cloud's heights are of that datum.")))
        self.addParameter(helped(QgsProcessingParameterNumber(
            self.THRESHOLD, self.tr("Threshold (m)"), type=NUMBER_DOUBLE, defaultValue=5.0,
            minValue=0.0),
            self.tr("Points whose height differs from the DEM by more than this (m) are removed (the paper: 5 m "
                    "from SRTM).")))
        self.addParameter(advanced(helped(QgsProcessingParameterCrs(
            self.CRS, self.tr("CRS of a cloud that has none"), optional=True),
            self.tr("The CRS of a cloud whose file declares none (CSV, XYZ, PLY)."))))
        self.addParameter(helped(QgsProcessingParameterFileDestination(
            self.OUTPUT, self.tr("Cleaned point cloud"),
            self.tr("LAS files (*.las);;LAZ files (*.laz);;PLY files (*.ply);;CSV files (*.csv);;XYZ files "
                    "(*.xyz *.txt);;GeoPackage (*.gpkg)")),
            self.tr("The points within the threshold, with their attributes, in the input's CRS; the format from "
                    "the extension.")))
        self.addOutput(QgsProcessingOutputNumber(self.N_IN, self.tr("Points read")))
        self.addOutput(QgsProcessingOutputNumber(self.N_REMOVED, self.tr("Points removed")))

    def compute(self, parameters, context, feedback, progress):
        from ...core.accuracy.cloud import write_cloud
        from ...core.accuracy.dem_filter import dem_outlier_filter

        path, layer = cloud_source(self, parameters, self.POINT_CLOUD, context)
        if not path:
            raise QgsProcessingException(self.tr("Give the point cloud."))
        out = self.parameterAsFileOutput(parameters, self.OUTPUT, context)
        if Path(out).suffix.lower() not in OUTPUT_EXTENSIONS:
            raise QgsProcessingException(self.tr("OUTPUT {path}: give a file ending in {extensions}.").format(
                path=out, extensions=", ".join(OUTPUT_EXTENSIONS)))
        dem, dem_path = open_dem(self, parameters, self.DEM, self.DEM_DATUM, context, feedback)
        if dem is None:
            raise QgsProcessingException(self.tr("Give the DEM."))
        refuse_overwrite([path, dem_path], [out])
        cloud = load_cloud(path, layer, crs_override(self, parameters, self.CRS, context), feedback,
                           enum_value(self, parameters, self.CLOUD_VERTICAL_DATUM, context), self.tr("Point cloud"))
        progress(0.3)
        check_cancelled(progress)
        keep, info = dem_outlier_filter(cloud, dem, self.parameterAsDouble(parameters, self.THRESHOLD, context))
        feedback.pushInfo(info["note"])
        progress(0.5)
        check_cancelled(progress)
        with OutputSet() as outs:
            write_cloud(outs.add(out), cloud.select(keep), template=path)
            progress(1.0)
            check_cancelled(progress)  # the last moment a cancel is honoured
        return {self.OUTPUT: out, self.N_IN: len(cloud), self.N_REMOVED: int(info["n_removed"])}
