"""``sarstereo:simulatescene``: a SAR-optical scene with every truth known."""

from __future__ import annotations

from qgis.core import (
    QgsProcessingContext,
    QgsProcessingOutputFile,
    QgsProcessingOutputNumber,
    QgsProcessingOutputRasterLayer,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingUtils,
)

from ...core.progress import SubProgress
from ...core.simulation.render import RADIOMETRIES
from ...core.simulation.simulate import PRESETS, SimulationParameters, simulate, write_simulation
from ..layers import raster_parameter_source
from ..qgis_compat import FLAG_ADVANCED, NUMBER_DOUBLE, NUMBER_INTEGER
from .base import SarStereoAlgorithm
from .params import enum_parameter, enum_value

PASSES = ["descending", "ascending"]
LOOKS = ["right", "left"]


class SimulateSceneAlgorithm(SarStereoAlgorithm):
    NAME = "simulatescene"
    GROUP_ID = "simulation"
    REQUIRES = ("numba", "cv2", "laspy")

    PRESET = "PRESET"
    SEED = "SEED"
    DSM = "DSM"
    SAR_PASS = "SAR_PASS"
    SAR_LOOK = "SAR_LOOK"
    SAR_INCIDENCE_DEG = "SAR_INCIDENCE_DEG"
    SAR_PIXEL_M = "SAR_PIXEL_M"
    SAR_LOOKS = "SAR_LOOKS"
    SAR_DESPECKLE = "SAR_DESPECKLE"
    SAR_RADIOMETRY = "SAR_RADIOMETRY"
    OPTICAL_OFF_NADIR_DEG = "OPTICAL_OFF_NADIR_DEG"
    OPTICAL_AZIMUTH_DEG = "OPTICAL_AZIMUTH_DEG"
    OPTICAL_GSD_M = "OPTICAL_GSD_M"
    BIAS_COL_PX = "BIAS_COL_PX"
    BIAS_ROW_PX = "BIAS_ROW_PX"
    TIE_POINT_NOISE_PX = "TIE_POINT_NOISE_PX"
    N_BLUNDERS = "N_BLUNDERS"
    OUTPUT_FOLDER = "OUTPUT_FOLDER"

    FILES = {
        "SAR_IMAGE": "sar.tif", "SAR_METADATA": "sar.json", "SAR_IMAGE_RPC": "sar_rpc.vrt",
        "OPTICAL_IMAGE": "optical.tif",
        "OPTICAL_TRUE": "optical_true.vrt", "TRUTH_DSM": "truth_dsm.tif", "DEM": "dem.tif",
        "REFERENCE_CLOUD": "reference.las", "TIE_POINTS": "tiepoints.csv", "TRUTH": "truth.json",
        "REPORT": "report.html",
    }
    #: the outputs loaded into the project when the algorithm runs from its dialog (a folder output is not loaded
    #: by itself): the pair the epipolar and tie-point dock takes at once, and the DEM it takes the heights from
    LOADED = (("SAR_IMAGE_RPC", "sar_rpc"), ("OPTICAL_IMAGE", "optical"), ("DEM", "dem"))
    NUMBERS = {
        "INTERSECTION_ANGLE_DEG": "intersection_angle_deg",
        "SAR_PARALLAX_PX_PER_M": "sar_parallax_px_per_m",
        "OPTICAL_PARALLAX_PX_PER_M": "optical_parallax_px_per_m",
        "EPIPOLAR_PARALLAX_OPTICAL_PX_PER_M": "epipolar_parallax_optical_px_per_m",
        "HEIGHT_PRECISION_M": "height_precision_m_for_0.5px_optical",
        "JOINT_VISIBILITY": "joint_visibility_fraction",
    }

    def displayName(self):  # noqa: N802
        return self.tr("Simulate SAR-optical scene")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Renders a SAR image and an optical image of one digital surface model through rigorous sensor "
            "models, with every truth known: a city DSM (terrain, streets, flat and gable-roofed buildings "
            "of 5-60 m, trees; deterministic for the Random seed, SEED) or Your own DSM (DSM: a projected "
            "raster in metres).\n\n"
            "Scene size (PRESET): default (1000 m x 1500 m: SAR about 820 x 1690 px, optical about "
            "1370 x 1700 px, 40 tie points; about 40 s), small (200 m x 200 m: about 190 x 250 and "
            "275 x 260 px, 16 tie points; a few seconds) or large (4 km x 4 km on a 1 m DSM: SAR about "
            "2830 x 4750 px, optical about 4880 x 4800 px, 60 tie points; about 1.5 min and 14 GB of memory: the "
            "scale test bed of the matching).\n\n"
            "The SAR image is in slant-range geometry from a ~514 km sun-synchronous orbit: SAR orbit pass "
            "(SAR_PASS: descending or ascending), SAR look side (SAR_LOOK: right or left), incidence angle and "
            "pixel spacing as chosen; layover, foreshortening, shadow, double bounce, speckle with SAR "
            "equivalent number of looks (SAR_LOOKS). SAR radiometry (SAR_RADIOMETRY): basic (speckle on a "
            "mean backscatter per material) or vhr, closer to a VHR product (per-class texture, coherent point "
            "scatterers on roofs and facades, coherent double-bounce lines, a Hamming-weighted impulse response "
            "with correlated speckle; whole looks). Its metadata is written in the plugin's generic SAR "
            "JSON (sar.json), and sar_rpc.vrt is the SAR image with an RPC fitted to that model, as SAR RPC from "
            "product metadata (sarstereo:sarrpc) writes it. The optical pushbroom image (off-nadir angle, "
            "azimuth of the satellite seen from the scene, "
            "GSD as chosen; hidden surfaces removed, sun shading and cast shadows) has a vendor-like RPC fitted "
            "to the rigorous camera, into which the Bias injected into the optical RPC (BIAS_COL_PX, "
            "BIAS_ROW_PX, pixels) is added (optical_true.vrt carries the unbiased RPC).\n\n"
            "Truth outputs: the DSM, tie points on roof corners (Tie point noise, TIE_POINT_NOISE_PX, on the "
            "optical coordinates; Tie point blunders, N_BLUNDERS, gross errors flagged only in truth.json), a "
            "LiDAR-like LAS cloud (~6 points per m²), an SRTM-like 30 m DEM (EGM96 heights), and a geometry "
            "report: intersection angle, parallax per metre of height, expected height precision, fraction of "
            "the scene both sensors see. Planning a real acquisition? Set the angles of the offered images and "
            "read the report.\n\n"
            "Run from its dialog, it adds sar_rpc.vrt, optical.tif and dem.tif to the project: the epipolar and "
            "tie-point dock takes the pair and the DEM at once."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(enum_parameter(
            self.PRESET, self.tr("Scene size (default: 1000 m x 1500 m; small: 200 m x 200 m; large: 4 km x 4 km)"),
            list(PRESETS), "default"))
        self.addParameter(QgsProcessingParameterNumber(
            self.SEED, self.tr("Random seed"), type=NUMBER_INTEGER, defaultValue=42, minValue=0))
        self.addParameter(QgsProcessingParameterRasterLayer(
            self.DSM, self.tr("Your own DSM instead (projected CRS, metres)"), optional=True))
        self.addParameter(enum_parameter(self.SAR_PASS, self.tr("SAR orbit pass"), PASSES, "descending"))
        self.addParameter(enum_parameter(self.SAR_LOOK, self.tr("SAR look side"), LOOKS, "right"))
        self.addParameter(QgsProcessingParameterNumber(
            self.SAR_INCIDENCE_DEG, self.tr("SAR incidence angle at the scene centre (degrees)"),
            type=NUMBER_DOUBLE, defaultValue=35.0, minValue=10.0, maxValue=70.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.SAR_PIXEL_M, self.tr("SAR pixel spacing, slant range and azimuth (m)"),
            type=NUMBER_DOUBLE, defaultValue=1.0, minValue=0.2, maxValue=20.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.SAR_LOOKS, self.tr("SAR equivalent number of looks (0: no speckle)"),
            type=NUMBER_DOUBLE, defaultValue=1.0, minValue=0.0, maxValue=100.0))
        self.addParameter(enum_parameter(self.SAR_RADIOMETRY, self.tr("SAR radiometry"), list(RADIOMETRIES),
                                         "basic"))
        param = QgsProcessingParameterBoolean(self.SAR_DESPECKLE, self.tr("Despeckle the SAR image (non-local means)"),
                                              defaultValue=False)
        param.setFlags(param.flags() | FLAG_ADVANCED)
        self.addParameter(param)
        self.addParameter(QgsProcessingParameterNumber(
            self.OPTICAL_OFF_NADIR_DEG, self.tr("Optical off-nadir angle (degrees)"),
            type=NUMBER_DOUBLE, defaultValue=20.0, minValue=0.0, maxValue=45.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.OPTICAL_AZIMUTH_DEG,
            self.tr("Azimuth of the optical satellite seen from the scene (degrees from north)"),
            type=NUMBER_DOUBLE, defaultValue=100.0, minValue=0.0, maxValue=360.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.OPTICAL_GSD_M, self.tr("Optical ground sample distance (m)"),
            type=NUMBER_DOUBLE, defaultValue=1.0, minValue=0.2, maxValue=10.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.BIAS_COL_PX, self.tr("Bias injected into the optical RPC, columns (px)"),
            type=NUMBER_DOUBLE, defaultValue=3.2))
        self.addParameter(QgsProcessingParameterNumber(
            self.BIAS_ROW_PX, self.tr("Bias injected into the optical RPC, rows (px)"),
            type=NUMBER_DOUBLE, defaultValue=-2.1))
        self.addParameter(QgsProcessingParameterNumber(
            self.TIE_POINT_NOISE_PX, self.tr("Tie point noise, standard deviation (optical px)"),
            type=NUMBER_DOUBLE, defaultValue=0.3, minValue=0.0))
        self.addParameter(QgsProcessingParameterNumber(
            self.N_BLUNDERS, self.tr("Tie point blunders"), type=NUMBER_INTEGER,
            defaultValue=2, minValue=0))
        self.addParameter(QgsProcessingParameterFolderDestination(self.OUTPUT_FOLDER, self.tr("Output folder")))
        descriptions = {
            "SAR_IMAGE": self.tr("SAR image (amplitude, slant range geometry)"),
            "SAR_METADATA": self.tr("SAR metadata (generic JSON)"),
            "SAR_IMAGE_RPC": self.tr("SAR image with its RPC (VRT)"),
            "OPTICAL_IMAGE": self.tr("Optical image with the delivered (biased) RPC"),
            "OPTICAL_TRUE": self.tr("Optical image with the true RPC (VRT)"),
            "TRUTH_DSM": self.tr("Truth DSM"), "DEM": self.tr("SRTM-like DEM (EGM96 heights)"),
            "REFERENCE_CLOUD": self.tr("LiDAR-like reference cloud (LAS)"),
            "TIE_POINTS": self.tr("Tie points (CSV)"), "TRUTH": self.tr("Truth (JSON)"),
            "REPORT": self.tr("Geometry report (HTML)"),
        }
        for key in self.FILES:
            if key in ("SAR_IMAGE", "SAR_IMAGE_RPC", "OPTICAL_IMAGE", "OPTICAL_TRUE", "TRUTH_DSM", "DEM"):
                self.addOutput(QgsProcessingOutputRasterLayer(key, descriptions[key]))
            else:
                self.addOutput(QgsProcessingOutputFile(key, descriptions[key]))
        numbers = {
            "INTERSECTION_ANGLE_DEG": self.tr("Intersection angle of the lines of sight (degrees)"),
            "SAR_PARALLAX_PX_PER_M": self.tr("SAR parallax (px per m of height)"),
            "OPTICAL_PARALLAX_PX_PER_M": self.tr("Optical parallax (px per m of height)"),
            "EPIPOLAR_PARALLAX_OPTICAL_PX_PER_M": self.tr("Optical px per m along a SAR pixel's epipolar curve"),
            "HEIGHT_PRECISION_M": self.tr("Height precision for 0.5 px matching error (m)"),
            "JOINT_VISIBILITY": self.tr("Fraction of the scene both sensors see"),
            "N_TIE_POINTS": self.tr("Number of tie points"),
        }
        for key, text in numbers.items():
            self.addOutput(QgsProcessingOutputNumber(key, text))

    def compute(self, parameters, context, feedback, progress):
        params = SimulationParameters(
            preset=enum_value(self, parameters, self.PRESET, context),
            seed=self.parameterAsInt(parameters, self.SEED, context),
            dsm_path=raster_parameter_source(self, parameters, self.DSM, context),
            sar_pass=enum_value(self, parameters, self.SAR_PASS, context),
            sar_look=enum_value(self, parameters, self.SAR_LOOK, context),
            sar_incidence_deg=self.parameterAsDouble(parameters, self.SAR_INCIDENCE_DEG, context),
            sar_pixel_m=self.parameterAsDouble(parameters, self.SAR_PIXEL_M, context),
            sar_looks=self.parameterAsDouble(parameters, self.SAR_LOOKS, context),
            sar_despeckle=self.parameterAsBool(parameters, self.SAR_DESPECKLE, context),
            sar_radiometry=enum_value(self, parameters, self.SAR_RADIOMETRY, context),
            optical_off_nadir_deg=self.parameterAsDouble(parameters, self.OPTICAL_OFF_NADIR_DEG, context),
            optical_azimuth_deg=self.parameterAsDouble(parameters, self.OPTICAL_AZIMUTH_DEG, context),
            optical_gsd_m=self.parameterAsDouble(parameters, self.OPTICAL_GSD_M, context),
            bias_col_px=self.parameterAsDouble(parameters, self.BIAS_COL_PX, context),
            bias_row_px=self.parameterAsDouble(parameters, self.BIAS_ROW_PX, context),
            tie_point_noise_px=self.parameterAsDouble(parameters, self.TIE_POINT_NOISE_PX, context),
            n_blunders=self.parameterAsInt(parameters, self.N_BLUNDERS, context),
        )
        folder = self.parameterAsFileOutput(parameters, self.OUTPUT_FOLDER, context)  # resolves TEMPORARY_OUTPUT
        sim = simulate(params, SubProgress(progress, 0.0, 0.85))
        paths = write_simulation(sim, folder, SubProgress(progress, 0.85, 1.0))
        f = sim.figures
        feedback.pushInfo(self.tr(
            "SAR {sw} x {sh} px, optical {ow} x {oh} px; intersection angle {ang:.1f} deg; parallax {sp:.3f} SAR "
            "px/m, {op:.3f} optical px/m; height precision {hp:.2f} m for 0.5 px; both sensors see {jv:.0f} % "
            "of the scene; {n} tie points; {t:.1f} s").format(
            sw=f["sar_image_size"][0], sh=f["sar_image_size"][1], ow=f["optical_image_size"][0],
            oh=f["optical_image_size"][1], ang=f["intersection_angle_deg"], sp=f["sar_parallax_px_per_m"],
            op=f["optical_parallax_px_per_m"], hp=f["height_precision_m_for_0.5px_optical"],
            jv=100 * f["joint_visibility_fraction"], n=len(sim.tie_points), t=sim.timings["total"]))
        results = {self.OUTPUT_FOLDER: folder, "N_TIE_POINTS": len(sim.tie_points)}
        for key, name in self.FILES.items():
            results[key] = str(paths[name])
        for key, name in self.NUMBERS.items():
            results[key] = float(f[name])
        project = context.project()
        if project is not None:  # the dialog (and runAndLoadResults) loads these; processing.run and qgis_process not
            for key, name in self.LOADED:
                context.addLayerToLoadOnCompletion(results[key], QgsProcessingContext.LayerDetails(
                    name, project, key, QgsProcessingUtils.LayerHint.Raster))
        return results
