"""``sarstereo:sgmpointcloud``: dense matching along the implicit epipolar curves, point cloud and DSM."""

from __future__ import annotations

import re
from pathlib import Path

from qgis.core import (
    QgsGraduatedSymbolRenderer,
    QgsMarkerSymbol,
    QgsPointCloudLayer,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingLayerPostProcessorInterface,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterCrs,
    QgsProcessingParameterExtent,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsProcessingParameterVectorDestination,
    QgsProviderRegistry,
    QgsRendererRange,
    QgsStyle,
    QgsVectorLayer,
)

from ...core.io.dem import Dem
from ...core.io.outputs import OutputSet, refuse_overwrite
from ...core.matching.sweep import SweepParams
from ...core.matching.tiles import DEFAULT_MEMORY_MB, is_sar_image, plan_sweep
from ...core.pointcloud.pipeline import PointCloudOutputs, sgm_point_cloud
from ...core.progress import SubProgress, check_cancelled
from ...core.rpc.io import pixel_grid_note
from ...core.vertical import DATUM_NAMES, VERTICAL_CRS, geoid_transformer
from ..layers import raster_parameter_source
from ..qgis_compat import SOURCE_VECTOR_POINT, WKT_PREFERRED
from .base import SarStereoAlgorithm
from .params import DATUMS, OUTPUT_DATUMS, advanced, enum_parameter, enum_value, optional_number, window_and_box

#: the matching costs ("auto": MI with a hierarchy for a pair with a SAR image, Census else; README)
COSTS = ["census", "mi", "weighted", "auto"]
PATHS = ["16", "8"]
SUBPIXEL = ["parabola", "equiangular", "none"]
#: whose pixels are matched (core.matching.tiles.GRID_IMAGES)
MATCH_GRIDS = ["auto", "reference", "target"]
#: the vertical datums the outputs may be written in


_KEEP: list = []


class PointStyle(QgsProcessingLayerPostProcessorInterface):
    """Graduated colours by the points' height (their Z) between two heights, markers of 0.6 px."""

    def __init__(self, z_lo: float, z_hi: float, classes: int = 10):
        super().__init__()
        self.z_lo, self.z_hi, self.classes = float(z_lo), float(z_hi), int(classes)

    def postProcessLayer(self, layer, context, feedback):  # noqa: N802
        if not isinstance(layer, QgsVectorLayer):
            return
        ramp = QgsStyle.defaultStyle().colorRamp("Spectral")
        step = (self.z_hi - self.z_lo) / self.classes if self.z_hi > self.z_lo else 1.0
        ranges = []
        for i in range(self.classes):
            lo = self.z_lo + i * step
            hi = lo + step
            if i == 0:
                lo = -1e9
            if i == self.classes - 1:
                hi = 1e9
            symbol = QgsMarkerSymbol.createSimple({"name": "square", "size": "0.6", "size_unit": "Pixel",
                                                   "outline_style": "no"})
            symbol.setColor(ramp.color(1.0 - i / max(self.classes - 1, 1)))
            label = f"{max(lo, self.z_lo - step):.0f} - {min(hi, self.z_hi + step):.0f} m"
            ranges.append(QgsRendererRange(lo, hi, symbol, label))
        layer.setRenderer(QgsGraduatedSymbolRenderer("z($geometry)", ranges))
        layer.triggerRepaint()


def has_pdal() -> bool:
    """True where this QGIS has the PDAL provider (point cloud layers from LAS files)."""
    return "pdal" in QgsProviderRegistry.instance().providerList()


class SgmPointCloudAlgorithm(SarStereoAlgorithm):
    NAME = "sgmpointcloud"
    GROUP_ID = "matching"
    REQUIRES = ("numba", "cv2", "laspy")

    REFERENCE_RASTER = "REFERENCE_RASTER"
    TARGET_RASTER = "TARGET_RASTER"
    HEIGHT_MIN = "HEIGHT_MIN"
    HEIGHT_MAX = "HEIGHT_MAX"
    DEM = "DEM"
    DEM_DATUM = "DEM_DATUM"
    DEM_MARGIN = "DEM_MARGIN"
    WINDOW = "WINDOW"
    AOI = "AOI"
    GRID_SPACING = "GRID_SPACING"
    COST = "COST"
    ALPHA = "ALPHA"
    CENSUS_WINDOW = "CENSUS_WINDOW"
    PATHS = "PATHS"
    LEVELS = "LEVELS"
    P1 = "P1"
    P2 = "P2"
    P2_GAMMA = "P2_GAMMA"
    LR_CHECK = "LR_CHECK"
    LR_THRESHOLD = "LR_THRESHOLD"
    SUBPIXEL = "SUBPIXEL"
    MIN_REGION_SIZE = "MIN_REGION_SIZE"
    MATCH_GRID = "MATCH_GRID"
    OUTPUT_CRS = "OUTPUT_CRS"
    OUTPUT_VERTICAL_DATUM = "OUTPUT_VERTICAL_DATUM"
    DSM_RESOLUTION = "DSM_RESOLUTION"
    DSM_FILL_HOLES = "DSM_FILL_HOLES"
    MEMORY_LIMIT_MB = "MEMORY_LIMIT_MB"
    DASK_SCHEDULER = "DASK_SCHEDULER"
    OUTPUT_LAS = "OUTPUT_LAS"
    OUTPUT_DSM = "OUTPUT_DSM"
    OUTPUT_HEIGHT = "OUTPUT_HEIGHT"
    OUTPUT_POINTS = "OUTPUT_POINTS"

    def displayName(self):  # noqa: N802
        return self.tr("SGM point cloud (dense matching along epipolar curves)")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Dense matching of a Reference image (REFERENCE_RASTER) against a Target image (TARGET_RASTER), both "
            "with RPCs (usually the SAR RPC VRT of sarstereo:sarrpc as the reference and the corrected optical VRT "
            "of sarstereo:blockadjustment as the target), without normal images: each reference pixel is matched "
            "over height hypotheses along its epipolar curve (the target position of every pixel and height comes "
            "from the RPC chain, interpolated to <= 0.02 px), one target pixel apart, by semi-global matching; "
            "the winning hypothesis is the pixel's height.\n\n"
            "Heights: Lowest and Highest height (HEIGHT_MIN, HEIGHT_MAX; m, WGS84 ellipsoidal) for every pixel, "
            "or a DEM (DEM, its Vertical datum DEM_DATUM: auto, ellipsoid, egm96 or egm2008) +- DEM margin "
            "(DEM_MARGIN, m, default 20 as in the paper) per pixel. Both must lie inside both RPCs' height "
            "validity. Where: the whole reference image, a Window (WINDOW: col_off,row_off,width,height in "
            "reference pixels) or an Area of interest (AOI, an extent in any CRS, mapped into the reference "
            "through its RPC). Grid spacing (GRID_SPACING, m; 0 = the reference's own pixels) matches on a "
            "coarser grid (the paper used 1 m); heights and points stay exact in the original geometry.\n\n"
            "Matching: Cost (COST): census (Census transform, Hamming distance; Census window CENSUS_WINDOW, px, "
            "3, 5 or 7, default 7: the codes have 64 bits), mi (hierarchical mutual information: for very "
            "different radiometry) or weighted "
            "(ALPHA x MI + (1 - ALPHA) x Census; ALPHA 0..1); Paths (PATHS: 16 or 8 aggregation directions); "
            "Hierarchy levels (LEVELS, 1 = none; each level halves the grid and narrows the next one's heights); "
            "Small and large penalty (P1, P2, on the cost scale 0..63, P2 at most 192; empty = the engine's "
            "defaults: census 30 and 120, mi and weighted 20 and 80); P2 adaptation (P2_GAMMA, default 0.3, "
            "a fraction of the reference's robust grey range): P2 is lowered across the reference's edges, "
            "P2 / (1 + |dI| / P2_GAMMA), never below P1 + 1, whether P2 is given or not; 0 keeps P2 constant; "
            "Left-right check (LR_CHECK) with its threshold (LR_THRESHOLD, in height steps; the log gives a "
            "step in metres, the same over the whole window, and its length in target pixels): the same sweep "
            "in the target's geometry must agree; Sub-pixel refinement (SUBPIXEL: "
            "parabola, equiangular or none); Minimum region size (MIN_REGION_SIZE, px; 0 = keep all) removes "
            "small islands of heights. For SAR-optical pairs use COST=mi with LEVELS=3, P1=30, P2=192 (on the sample "
            "scene: median height error 1.1 m, against 13 m with census, which suits optical pairs).\n\n"
            "Running: tiles with an overlap, each at most Memory limit (MEMORY_LIMIT_MB, MB, default 2048) "
            "by estimate; progress per tile, cancel between and inside tiles. With a Dask scheduler address "
            "(DASK_SCHEDULER, e.g. tcp://host:8786) the tiles run on that cluster (the workers need this plugin "
            "on their PYTHONPATH and dask/distributed installed); empty: in QGIS.\n\n"
            "Outputs: Point cloud (OUTPUT_LAS, LAS 1.4, or LAZ where the name ends in .laz, in the Output CRS, "
            "OUTPUT_CRS, default the scene's UTM zone; z in m in the Output vertical datum, OUTPUT_VERTICAL_DATUM: "
            "ellipsoid (default, WGS84 ellipsoidal heights; the LAS CRS is 3-D with an ellipsoidal height axis), "
            "egm96 or egm2008 (geoid heights through PROJ's grid; the LAS CRS is compound with EGM96 height "
            "EPSG:5773 or EGM2008 height EPSG:3855, egm2008 needs us_nga_egm08_25.tif in PROJ's data folder); "
            "intensity from the reference; extra dimensions cost and target_intensity), DSM (OUTPUT_DSM, GeoTIFF "
            "in the same vertical datum, which its metadata and, for geoid heights, its CRS say, median height per "
            "cell of DSM resolution "
            "DSM_RESOLUTION in CRS units, default the matching grid's ground spacing; no-data where no point "
            "falls; DSM_FILL_HOLES fills holes of at most that many cells, default 0), Height map (OUTPUT_HEIGHT, "
            "float32 GeoTIFF in the reference's geometry with its RPC, no-data where no height; always ellipsoidal "
            "heights, as the RPCs take them), and optionally Points (OUTPUT_POINTS, GeoPackage PointZ, z in the "
            "output vertical datum). The DSM is added to the map; the LAS opens as a point "
            "cloud layer where QGIS has a PDAL provider, otherwise the GeoPackage layer is added. Results: "
            "N_POINTS, VALID_FRACTION (of the reference pixels that have data), RANGE_END_FRACTION (of the "
            "heights in the outer 5 % of their pixel's range at either end: where it exceeds 1.25 x an even "
            "spread's 10 %, or the heights spread as evenly as noise while fewer than half of the pixels kept one, "
            "the range probably misses the terrain and a warning says so)."
        ) + "\n\n" + self.tr(
            "The outputs are written tile by tile as the tiles come: memory follows the tile, not the scene, and "
            "the LAS, under its temporary name (with .partial- in it) until the run ends, opens at any time as the "
            "cloud of the tiles done so far."
        ) + "\n\n" + self.tr(
            "Cost auto (the default): for a pair with a SAR image mi with LEVELS 3, P1 30 and P2 192 (where those "
            "are left empty), for other pairs census with LEVELS 1; the log says what it chose. On the sample scene "
            "(the optical image's pixels) that gave a median height error of 0.97 m, 51 % of the points within 1 m "
            "of the truth."
        ) + "\n\n" + self.tr(
            "Matched grid (MATCH_GRID): whose pixels are matched: auto (default: the optical image of a SAR-optical "
            "pair, else the reference), reference or target (the roles swap; WINDOW and AOI still choose the "
            "ground, the height map and VALID_FRACTION follow the matched image). On the sample scene, with mutual "
            "information, the optical image's pixels gave 2.65 x the points within 1 m of the truth at a lower "
            "median error (0.97 against 1.08 m)."
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        num = QgsProcessingParameterNumber
        self.addParameter(QgsProcessingParameterRasterLayer(self.REFERENCE_RASTER,
                                                            self.tr("Reference image (with RPC)")))
        self.addParameter(QgsProcessingParameterRasterLayer(self.TARGET_RASTER, self.tr("Target image (with RPC)")))
        self.addParameter(num(self.HEIGHT_MIN, self.tr("Lowest height (m, ellipsoidal)"), type=num.Double,
                              optional=True))
        self.addParameter(num(self.HEIGHT_MAX, self.tr("Highest height (m, ellipsoidal)"), type=num.Double,
                              optional=True))
        self.addParameter(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM (instead of the heights)"),
                                                            optional=True))
        self.addParameter(enum_parameter(self.DEM_DATUM, self.tr("Vertical datum of the DEM"), DATUMS, "auto"))
        self.addParameter(num(self.DEM_MARGIN, self.tr("DEM margin (+- m)"), type=num.Double, defaultValue=20.0,
                              minValue=0.0))
        self.addParameter(QgsProcessingParameterString(
            self.WINDOW, self.tr("Window (col_off,row_off,width,height in reference pixels)"), optional=True))
        self.addParameter(QgsProcessingParameterExtent(self.AOI, self.tr("Area of interest"), optional=True))
        self.addParameter(num(self.GRID_SPACING, self.tr("Grid spacing (m; 0 = the reference's pixels)"),
                              type=num.Double, defaultValue=0.0, minValue=0.0))
        self.addParameter(enum_parameter(self.MATCH_GRID, self.tr("Matched grid (whose pixels are matched)"),
                                         MATCH_GRIDS, "auto"))
        self.addParameter(enum_parameter(self.COST, self.tr("Matching cost"), COSTS, "auto"))
        self.addParameter(num(self.ALPHA, self.tr("Weight of MI in the weighted cost (0..1)"), type=num.Double,
                              defaultValue=0.5, minValue=0.0, maxValue=1.0))
        self.addParameter(num(self.CENSUS_WINDOW, self.tr("Census window (px: 3, 5 or 7)"), type=num.Integer,
                              defaultValue=7, minValue=3, maxValue=7))
        self.addParameter(enum_parameter(self.PATHS, self.tr("Aggregation paths"), PATHS, "16"))
        self.addParameter(num(self.LEVELS, self.tr("Hierarchy levels (1 = none; empty = as COST=auto chooses, else 1)"),
                              type=num.Integer, optional=True, minValue=1, maxValue=6))
        self.addParameter(advanced(num(self.P1, self.tr("Small penalty P1 (cost units 0..63; empty = default)"),
                                       type=num.Integer, optional=True, minValue=0, maxValue=192)))
        self.addParameter(advanced(num(self.P2, self.tr("Large penalty P2 (cost units 0..192; empty = default)"),
                                       type=num.Integer, optional=True, minValue=0, maxValue=192)))
        self.addParameter(advanced(num(
            self.P2_GAMMA, self.tr("P2 adaptation to the reference's gradient (0 = constant P2; empty = 0.3)"),
            type=num.Double, optional=True, minValue=0.0)))
        self.addParameter(QgsProcessingParameterBoolean(self.LR_CHECK, self.tr("Left-right check"),
                                                        defaultValue=True))
        self.addParameter(num(self.LR_THRESHOLD, self.tr("Left-right threshold (height steps)"), type=num.Double,
                              defaultValue=1.0, minValue=0.0))
        self.addParameter(enum_parameter(self.SUBPIXEL, self.tr("Sub-pixel refinement"), SUBPIXEL, "parabola"))
        self.addParameter(num(self.MIN_REGION_SIZE, self.tr("Minimum region size (px; 0 = keep all)"),
                              type=num.Integer, defaultValue=0, minValue=0))
        self.addParameter(QgsProcessingParameterCrs(self.OUTPUT_CRS, self.tr("Output CRS (empty = UTM zone)"),
                                                    optional=True))
        self.addParameter(enum_parameter(self.OUTPUT_VERTICAL_DATUM, self.tr("Output vertical datum (heights)"),
                                         OUTPUT_DATUMS, "ellipsoid", optional=True))
        self.addParameter(num(self.DSM_RESOLUTION, self.tr("DSM resolution (CRS units; empty = grid spacing)"),
                              type=num.Double, optional=True, minValue=0.0))
        self.addParameter(advanced(num(self.DSM_FILL_HOLES, self.tr("Fill DSM holes up to (cells; 0 = none)"),
                                       type=num.Integer, defaultValue=0, minValue=0)))
        self.addParameter(advanced(num(self.MEMORY_LIMIT_MB, self.tr("Memory limit per tile (MB)"),
                                       type=num.Double, defaultValue=float(DEFAULT_MEMORY_MB), minValue=1.0)))
        self.addParameter(advanced(QgsProcessingParameterString(
            self.DASK_SCHEDULER, self.tr("Dask scheduler address (empty = run in QGIS)"), optional=True)))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT_LAS, self.tr("Point cloud (LAS)"), self.tr("LAS files (*.las);;LAZ files (*.laz)"),
            optional=True,
            createByDefault=True))
        self.addParameter(QgsProcessingParameterRasterDestination(self.OUTPUT_DSM, self.tr("DSM"), optional=True,
                                                                  createByDefault=True))
        self.addParameter(QgsProcessingParameterRasterDestination(
            self.OUTPUT_HEIGHT, self.tr("Height map in reference geometry"), optional=True, createByDefault=True))
        self.addParameter(QgsProcessingParameterVectorDestination(
            self.OUTPUT_POINTS, self.tr("Points (GeoPackage PointZ)"), SOURCE_VECTOR_POINT,
            optional=True, createByDefault=False))
        self.addOutput(QgsProcessingOutputNumber("N_POINTS", self.tr("Number of points")))
        self.addOutput(QgsProcessingOutputNumber("VALID_FRACTION",
                                                 self.tr("Fraction of reference pixels with a height")))
        self.addOutput(QgsProcessingOutputNumber(
            "RANGE_END_FRACTION", self.tr("Fraction of the heights at the ends of their range (outer 5 % each)")))

    # -- mapping -----------------------------------------------------------------------------------------------
    def _heights(self, parameters, context, feedback):
        h_min = optional_number(self, parameters, self.HEIGHT_MIN, context)
        h_max = optional_number(self, parameters, self.HEIGHT_MAX, context)
        dem_path = raster_parameter_source(self, parameters, self.DEM, context)
        if dem_path is not None:
            if h_min is not None or h_max is not None:
                raise QgsProcessingException(self.tr(
                    "Give either a DEM (with DEM_MARGIN) or HEIGHT_MIN and HEIGHT_MAX, not both."))
            dem = Dem.open(dem_path, vertical_datum=enum_value(self, parameters, self.DEM_DATUM, context))
            if dem.datum_note:
                feedback.pushInfo(dem.datum_note)
            return None, None, dem
        if h_min is None or h_max is None:
            raise QgsProcessingException(self.tr(
                "No height range: give HEIGHT_MIN and HEIGHT_MAX (m, ellipsoidal), or a DEM with DEM_MARGIN."))
        return h_min, h_max, None

    def _params(self, parameters, context) -> SweepParams:
        n = self.parameterAsInt(parameters, self.CENSUS_WINDOW, context)
        if n % 2 == 0 or not 3 <= n <= 7:
            # n x n - 1 comparisons must fit the 64-bit codes: 7 x 7 (48) does, 9 x 9 (80) does not
            raise QgsProcessingException(self.tr(
                "CENSUS_WINDOW = {n}: the Census window is 3, 5 or 7 px (odd, and its n x n - 1 comparisons "
                "must fit 64 bits).").format(n=n))
        p1 = optional_number(self, parameters, self.P1, context)
        p2 = optional_number(self, parameters, self.P2, context)
        p2_gamma = optional_number(self, parameters, self.P2_GAMMA, context)
        levels = optional_number(self, parameters, self.LEVELS, context)
        sub = enum_value(self, parameters, self.SUBPIXEL, context)
        return SweepParams(
            cost=enum_value(self, parameters, self.COST, context), census_window=(n, n),
            alpha=self.parameterAsDouble(parameters, self.ALPHA, context),
            paths=int(enum_value(self, parameters, self.PATHS, context)),
            p1=None if p1 is None else int(p1), p2=None if p2 is None else int(p2),
            p2_gamma=None if p2_gamma is None else float(p2_gamma),
            lr_check=self.parameterAsBool(parameters, self.LR_CHECK, context),
            lr_threshold=self.parameterAsDouble(parameters, self.LR_THRESHOLD, context),
            subpixel={"parabola": True, "none": False}.get(sub, sub),
            levels=None if levels is None else int(levels),
            min_region_size=self.parameterAsInt(parameters, self.MIN_REGION_SIZE, context))

    def _crs(self, parameters, context):
        if parameters.get(self.OUTPUT_CRS) in (None, ""):
            return None
        crs = self.parameterAsCrs(parameters, self.OUTPUT_CRS, context)
        if not crs.isValid():
            return None
        if crs.isGeographic():
            raise QgsProcessingException(self.tr(
                "OUTPUT_CRS {crs} is geographic; the point cloud needs a projected CRS in metres (leave it empty "
                "for the scene's UTM zone).").format(crs=crs.authid()))
        return crs.authid() or crs.toWkt(WKT_PREFERRED)

    # -- running -----------------------------------------------------------------------------------------------
    def compute(self, parameters, context, feedback, progress):
        ref_path = raster_parameter_source(self, parameters, self.REFERENCE_RASTER, context)
        tgt_path = raster_parameter_source(self, parameters, self.TARGET_RASTER, context)
        if ref_path is None or tgt_path is None:
            raise QgsProcessingException(self.tr("Give both the reference and the target image."))
        for role, path in (("reference", ref_path), ("target", tgt_path)):
            note = pixel_grid_note(path, role)  # WINDOW and the height map are in a windowed image's own grid
            if note:
                feedback.pushInfo(note)
        h_min, h_max, dem = self._heights(parameters, context, feedback)
        window, box = window_and_box(self, parameters, context)
        params = self._params(parameters, context)
        crs = self._crs(parameters, context)
        datum = enum_value(self, parameters, self.OUTPUT_VERTICAL_DATUM, context)
        geoid_transformer(datum, False, "from ellipsoidal heights")  # a missing geoid grid: said before any work
        las_out = self.parameterAsFileOutput(parameters, self.OUTPUT_LAS, context)
        dsm_out = self.parameterAsOutputLayer(parameters, self.OUTPUT_DSM, context)
        height_out = self.parameterAsOutputLayer(parameters, self.OUTPUT_HEIGHT, context)
        points_out = self.parameterAsOutputLayer(parameters, self.OUTPUT_POINTS, context)
        for name, path, suffixes in ((self.OUTPUT_LAS, las_out, (".las", ".laz")),
                                     (self.OUTPUT_DSM, dsm_out, (".tif", ".tiff")),
                                     (self.OUTPUT_HEIGHT, height_out, (".tif", ".tiff")),
                                     (self.OUTPUT_POINTS, points_out, (".gpkg",))):
            if path and Path(path).suffix.lower() not in suffixes:
                raise QgsProcessingException(self.tr("{name} = {path}: give a {kind} file name.").format(
                    name=name, path=path, kind=" or ".join(suffixes)))
        if not any((las_out, dsm_out, height_out, points_out)):
            raise QgsProcessingException(self.tr("No output asked for: give OUTPUT_LAS, OUTPUT_DSM, OUTPUT_HEIGHT or "
                                                 "OUTPUT_POINTS."))
        pdal = has_pdal()
        auto_points = None
        # in the desktop (outputs are loaded on completion) a LAS that QGIS cannot show gets a GeoPackage twin
        loading = bool(context.layersToLoadOnCompletion())
        if las_out and not points_out and not pdal and loading:
            auto_points = str(Path(las_out).with_name(Path(las_out).stem + "_points.gpkg"))
        refuse_overwrite([ref_path, tgt_path], [las_out, dsm_out, height_out, points_out, auto_points])
        spacing = self.parameterAsDouble(parameters, self.GRID_SPACING, context)
        plan = plan_sweep(ref_path, tgt_path, h_min=h_min, h_max=h_max, dem=dem,
                          dem_margin=self.parameterAsDouble(parameters, self.DEM_MARGIN, context),
                          window=window, lonlat_box=box, grid_spacing_m=spacing or None, params=params,
                          memory_limit_mb=self.parameterAsDouble(parameters, self.MEMORY_LIMIT_MB, context),
                          grid_image=enum_value(self, parameters, self.MATCH_GRID, context))
        for note in plan.notes:
            feedback.pushInfo(note)
        feedback.pushInfo(self.tr(
            "Grid {w} x {h} (step {s:g} reference px) from ({c0:g}, {r0:g}); {n} heights {lo:.1f}..{hi:.1f} m every "
            "{dh:.3f} m; {t} tile(s) of at most {ts} px + {ov} px overlap, about {mb:.0f} MB each.").format(
            w=plan.grid.width, h=plan.grid.height, s=plan.grid.step, c0=plan.grid.col0, r0=plan.grid.row0,
            n=plan.heights.n, lo=plan.height_range.h_min, hi=plan.height_range.h_max, dh=plan.heights.step,
            t=plan.n_tiles, ts=plan.tile_size, ov=plan.overlap, mb=plan.memory_mb))
        if params.lr_check:
            feedback.pushInfo(self.tr(
                "Left-right check: LR_THRESHOLD {t:g} height step(s) = {m:.3f} m, the same everywhere in the "
                "window.").format(t=plan.params.lr_threshold, m=plan.params.lr_threshold * plan.heights.step))
        if params.cost == "census" and (is_sar_image(ref_path) or is_sar_image(tgt_path)):
            feedback.pushWarning(self.tr(
                "The pair holds a SAR image. Census compares SAR speckle with optical texture "
                "poorly: on the sample scene it gave a median height error of 13 m, mutual information (COST=mi "
                "LEVELS=3 P1=30 P2=192) 0.97 m. Consider those settings for SAR-optical pairs."))
        scheduler = self.parameterAsString(parameters, self.DASK_SCHEDULER, context).strip() or None
        feedback.pushInfo(self._datum_note(datum))
        dsm_res = optional_number(self, parameters, self.DSM_RESOLUTION, context)
        outputs = {}
        with OutputSet() as outs:
            targets = PointCloudOutputs(
                las=str(outs.add(las_out)) if las_out else None, dsm=str(outs.add(dsm_out)) if dsm_out else None,
                height=str(outs.add(height_out)) if height_out else None,
                points=str(outs.add(points_out or auto_points)) if (points_out or auto_points) else None)
            run = sgm_point_cloud(plan, targets, crs=crs, dsm_resolution=dsm_res or None,
                                  fill_holes=self.parameterAsInt(parameters, self.DSM_FILL_HOLES, context),
                                  scheduler=scheduler, progress=SubProgress(progress, 0.0, 1.0),
                                  vertical_datum=datum)
            check_cancelled(progress)  # the last moment a cancel is honoured
        for key, path in ((self.OUTPUT_LAS, las_out), (self.OUTPUT_DSM, dsm_out), (self.OUTPUT_HEIGHT, height_out),
                          (self.OUTPUT_POINTS, points_out)):
            if path:
                outputs[key] = path
        s = run.summary
        outputs["N_POINTS"] = int(s["count"])
        outputs["VALID_FRACTION"] = float(s["valid_fraction"])
        feedback.pushInfo(self.tr(
            "{n} points ({v:.1f} % of the reference pixels with data) in {crs}; heights {z1:.1f}..{z99:.1f} m "
            "(1..99 %, {datum}); matching {tm:.1f} s, in all {tt:.1f} s; geometry interpolation within {e:.4f} "
            "px.").format(
            n=s["count"], v=100 * s["valid_fraction"], crs=s["crs"], datum=DATUM_NAMES[s["vertical_datum"]],
            z1=s["z_quantiles"]["p1"],
            z99=s["z_quantiles"]["p99"], tm=s["match_seconds"], tt=s["total_seconds"], e=s["interpolation_error_px"]))
        if s["range_missed"]:
            span = (self.tr("the DEM +- DEM_MARGIN") if dem is not None else
                    self.tr("HEIGHT_MIN..HEIGHT_MAX = {lo:g}..{hi:g} m").format(lo=h_min, hi=h_max))
            feedback.pushWarning(self.tr(
                "The heights suggest that the range misses the terrain: {share:.1f} % of them lie in the outer 5 % "
                "of their pixel's height range at either end (an even spread would put {even:.1f} % there; with "
                "the terrain inside the range it is far less), and {valid:.1f} % of the pixels kept a height. "
                "These heights are probably wrong. Check {span}: widen it around the terrain (inside both RPCs' "
                "validity), or give a DEM in the right vertical datum.").format(
                share=100 * s["range_end_fraction"], even=100 * s["range_end_expected"],
                valid=100 * s["valid_fraction"], span=span))
        outputs["RANGE_END_FRACTION"] = float(s["range_end_fraction"])
        if dsm_out:
            feedback.pushInfo(self.tr("DSM: {res:g} m cells, {f:.1f} % of them with points.").format(
                res=s["dsm_resolution"], f=100 * s["dsm_filled_fraction"]))
        self._load_point_layers(context, las_out, auto_points, pdal)
        if auto_points:  # said once it is written (a run that fails writes none)
            feedback.pushInfo(self.tr(
                "This QGIS has no PDAL provider, so the LAS cannot be shown as a point cloud layer; the points are "
                "also written as a GeoPackage layer ({path}) and added to the map.").format(path=auto_points))
        if points_out and context.project() is not None and not context.willLoadLayerOnCompletion(points_out):
            # a Points file chosen by hand in the dialog (whose "open" box starts unticked for an output skipped
            # by default) is added to the map as the DSM is
            context.addLayerToLoadOnCompletion(points_out, QgsProcessingContext.LayerDetails(
                _layer_name(Path(points_out).stem, self.tr("points")), context.project(), self.OUTPUT_POINTS))
        z_lo, z_hi = s["z_quantiles"]["p1"], s["z_quantiles"]["p99"]
        self._style_points(context, auto_points, z_lo, z_hi)
        self._style_points(context, points_out, z_lo, z_hi)
        return outputs

    def _datum_note(self, datum: str) -> str:
        if datum == "ellipsoid":
            return self.tr("Heights of the point cloud, DSM and points: WGS84 ellipsoidal heights (the LAS CRS is "
                           "3-D, its third axis the ellipsoidal height).")
        return self.tr("Heights of the point cloud, DSM and points: {name}, converted from the ellipsoidal heights "
                       "through PROJ's geoid grid (their CRS is compound with {vertical}); the height map stays "
                       "ellipsoidal.").format(name=DATUM_NAMES[datum], vertical=VERTICAL_CRS[datum])

    def _style_points(self, context, path, z_lo, z_hi):
        """Points coloured by height in 10 classes, small markers without outline (a dense cloud stays
        readable), applied when the layer is loaded."""
        if path and context.willLoadLayerOnCompletion(path):
            processor = PointStyle(z_lo, z_hi)
            _KEEP.append(processor)  # QGIS keeps no Python reference to post-processors
            context.layerToLoadOnCompletionDetails(path).setPostProcessor(processor)

    def _load_point_layers(self, context, las_out, auto_points, pdal):
        """The LAS as a point cloud layer (PDAL), else the GeoPackage written for it, loaded on completion."""
        if context.project() is None:
            return
        if las_out and pdal:
            layer = QgsPointCloudLayer(las_out, Path(las_out).stem, "pdal")
            if layer.isValid():
                context.temporaryLayerStore().addMapLayer(layer)
                context.addLayerToLoadOnCompletion(layer.id(), QgsProcessingContext.LayerDetails(
                    _layer_name(Path(las_out).stem, self.tr("point cloud")), context.project(), self.OUTPUT_LAS))
        elif auto_points:
            context.addLayerToLoadOnCompletion(auto_points, QgsProcessingContext.LayerDetails(
                _layer_name(Path(auto_points).stem, self.tr("points")), context.project(), self.OUTPUT_LAS))


def _layer_name(stem: str, plain: str) -> str:
    """The name of a layer loaded on completion: the file's, unless QGIS named a temporary output after the
    parameter (``OUTPUT_LAS.las`` in a model's child, ``OUTPUT_LAS_points.gpkg``): then the plain word."""
    return plain if re.match(r"^OUTPUT_[A-Z_]+$", stem.removesuffix("_points")) else stem
