"""Write the shipped graphical model ``processing_provider/models/sar_optical_stereo.model3``.

The model is built here in Python (so that it is reproducible and reviewable) and saved with
``QgsProcessingModelAlgorithm.toFile``; run ``python tools/make_model.py`` after changing it and commit both
files.  The chain:

    sarstereo:sarrpc -> sarstereo:tiepoints -> sarstereo:blockadjustment -> sarstereo:sgmpointcloud
        -> sarstereo:pointcloudaccuracy   (only when a reference cloud is given)
        -> sarstereo:demoutlierfilter     (only when a DEM is given)

The two optional steps hang off ``native:condition`` ("Conditional branch") children: QGIS skips a child whose
branch condition is false, so leaving the reference cloud or the DEM empty leaves those steps out instead of
failing the model.

Tie points: ``sarstereo:tiepoints`` always runs.  With the model's TIE_POINTS it checks them and passes them on
unchanged (its own TIE_POINTS input); without, it finds them (structure method on the SAR-optical pair, heights
from the DEM where one is given).  A QGIS model cannot join two branches (a child that depends on a skipped
child is skipped too), so the choice is made inside the algorithm, not by a conditional branch.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MODEL_PATH = REPO / "processing_provider" / "models" / "sar_optical_stereo.model3"
MODEL_NAME = "sar_optical_stereo"
MODEL_GROUP = "Workflows"
DATUMS = ["auto", "ellipsoid", "egm96", "egm2008"]
COSTS = ["census", "mi", "weighted", "auto"]
OUTPUT_DATUMS = ["ellipsoid", "egm96", "egm2008"]

#: the expressions of the two conditional branches
HAS_REFERENCE = "coalesce(@REFERENCE_CLOUD, '') <> ''"
HAS_DEM = "@DEM IS NOT NULL"
#: the height range goes to sarrpc and sgmpointcloud as given; the DEM only where no range is given (the
#: algorithms take one or the other), while the accuracy and filter steps always get the DEM
NO_RANGE = "@HEIGHT_MIN IS NULL OR @HEIGHT_MAX IS NULL"


#: the model's inputs in the order its dialog shows them: the images first, the heights lowest first
PARAMETER_ORDER = ["SAR_RASTER", "SAR_METADATA", "OPTICAL_RASTER", "TIE_POINTS", "HEIGHT_MIN", "HEIGHT_MAX", "DEM",
                   "DEM_DATUM", "REFERENCE_CLOUD", "REFERENCE_VERTICAL_DATUM", "WINDOW", "OUTPUT_VERTICAL_DATUM",
                   "COST", "LEVELS", "P1", "P2", "DEM_THRESHOLD"]


def build_model():
    from qgis.core import (
        QgsApplication,
        QgsProcessingModelAlgorithm,
        QgsProcessingModelChildAlgorithm,
        QgsProcessingModelChildDependency,
        QgsProcessingModelChildParameterSource,
        QgsProcessingModelOutput,
        QgsProcessingModelParameter,
        QgsProcessingParameterEnum,
        QgsProcessingParameterFeatureSource,
        QgsProcessingParameterFile,
        QgsProcessingParameterNumber,
        QgsProcessingParameterRasterLayer,
        QgsProcessingParameterString,
    )
    from qgis.PyQt.QtCore import QPointF

    from sar_optical_stereo.processing_provider.qgis_compat import FLAG_ADVANCED, SOURCE_VECTOR

    Src = QgsProcessingModelChildParameterSource  # noqa: N806
    num = QgsProcessingParameterNumber
    model = QgsProcessingModelAlgorithm(MODEL_NAME, MODEL_GROUP, "sarstereo")
    model.setHelpContent({
        "ALG_DESC": "SAR-optical stereo from the files a user has: the SAR RPC is fitted to the rigorous SAR "
                    "model, tie points are found (or the given ones checked), the optical RPC is corrected with "
                    "them (block adjustment), SGM matches "
                    "the pair (on the optical image's pixels) into a point cloud, DSM and height map; with a "
                    "reference cloud (LiDAR) the cloud's accuracy is measured, with a DEM its outliers are removed.",
        "ALG_CREATOR": "SAR-Optical Stereo plugin (tools/make_model.py)",
        "HEIGHT_MIN": "Lowest height of the scene (m, ellipsoidal); with HEIGHT_MAX it sets the RPC fit range "
                      "and the matching range.  Leave both empty to take the range from the DEM.",
        "HEIGHT_MAX": "Highest height of the scene (m, ellipsoidal).",
        "DEM": "Optional DEM (e.g. SRTM): the height range when HEIGHT_MIN/HEIGHT_MAX are empty, the heights of "
               "the automatic tie points (and of given ones without h), and the reference of the DEM outlier "
               "filter (the filter step runs only with a DEM).",
        "TIE_POINTS": "Optional tie point table (sarstereo:tiepoints or the tie-point dock writes one; the "
                      "simulator's tiepoints.csv loads as it is).  Empty: sarstereo:tiepoints finds them.",
        "REFERENCE_CLOUD": "Optional reference point cloud (LiDAR; LAS, LAZ, PLY, CSV, XYZ, GeoPackage): the "
                           "accuracy step runs only with one.",
        "WINDOW": "Optional window of the SAR image whose ground is matched (col_off,row_off,width,height in SAR "
                  "pixels; the optical image's pixels over it are matched).",
        "COST": "Matching cost; auto (the default) is mutual information (mi) for a SAR-optical pair, as "
                "sarstereo:sgmpointcloud chooses (README).",
        "REFERENCE_VERTICAL_DATUM": "Heights of the reference cloud: auto (as its CRS declares, else ellipsoidal), "
                                    "ellipsoid, egm96 or egm2008 (LiDAR often comes in geoid heights).",
        "OUTPUT_VERTICAL_DATUM": "Heights of the point cloud, DSM and filtered cloud: ellipsoid (WGS84), egm96 "
                                 "or egm2008 (through PROJ's geoid grid; the files' CRSs say which).",
    })

    def add_param(param, x, y, help_text=None):
        if help_text:
            param.setHelp(help_text)
        component = QgsProcessingModelParameter(param.name())
        component.setPosition(QPointF(x, y))
        model.addModelParameter(param, component)

    def advanced(param):
        param.setFlags(param.flags() | FLAG_ADVANCED)
        return param

    add_param(QgsProcessingParameterFile("SAR_METADATA", "SAR product metadata (SAFE, annotation XML, JSON)"),
              120, 60)
    add_param(QgsProcessingParameterRasterLayer("SAR_RASTER", "SAR image"), 120, 120)
    add_param(QgsProcessingParameterRasterLayer("OPTICAL_RASTER", "Optical image (with RPC)"), 120, 180)
    add_param(QgsProcessingParameterFeatureSource(
        "TIE_POINTS", "Tie points (ref_col, ref_row = SAR; tgt_col, tgt_row = optical; id, enabled, h; "
        "empty: found automatically)", [SOURCE_VECTOR], optional=True), 120, 240)
    add_param(num("HEIGHT_MIN", "Lowest height (m, ellipsoidal)", type=num.Double, optional=True), 120, 300)
    add_param(num("HEIGHT_MAX", "Highest height (m, ellipsoidal)", type=num.Double, optional=True), 120, 360)
    add_param(QgsProcessingParameterRasterLayer("DEM", "DEM (height range, outlier filter)", optional=True),
              120, 420)
    add_param(QgsProcessingParameterEnum("DEM_DATUM", "Vertical datum of the DEM", options=DATUMS,
                                         defaultValue="auto", usesStaticStrings=True), 120, 480)
    add_param(QgsProcessingParameterFile("REFERENCE_CLOUD", "Reference point cloud (LiDAR)", optional=True,
                                         fileFilter="Point clouds (*.las *.laz *.ply *.csv *.xyz *.txt *.gpkg)"
                                                    ";;All files (*.*)"), 120, 540)
    add_param(QgsProcessingParameterEnum("REFERENCE_VERTICAL_DATUM", "Vertical datum of the reference cloud",
                                         options=DATUMS, defaultValue="auto", usesStaticStrings=True), 320, 540)
    add_param(QgsProcessingParameterEnum("OUTPUT_VERTICAL_DATUM", "Vertical datum of the outputs' heights",
                                         options=OUTPUT_DATUMS, defaultValue="ellipsoid", usesStaticStrings=True),
              320, 600)
    add_param(QgsProcessingParameterString("WINDOW", "SAR window to match (col_off,row_off,width,height; "
                                                     "empty: whole image)", optional=True), 120, 600)
    add_param(advanced(QgsProcessingParameterEnum("COST", "Matching cost", options=COSTS, defaultValue="auto",
                                                  usesStaticStrings=True)), 120, 660)
    add_param(advanced(num("LEVELS", "Hierarchy levels", type=num.Integer, defaultValue=3, minValue=1,
                           maxValue=6)), 120, 720)
    add_param(advanced(num("P1", "Small penalty P1", type=num.Integer, defaultValue=30, minValue=0,
                           maxValue=192)), 120, 780)
    add_param(advanced(num("P2", "Large penalty P2", type=num.Integer, defaultValue=192, minValue=0,
                           maxValue=192)), 120, 840)
    add_param(advanced(num("DEM_THRESHOLD", "DEM outlier threshold (m)", type=num.Double, defaultValue=5.0,
                           minValue=0.0)), 120, 900)

    def child(child_id, alg_id, description, x, y, sources, outputs, dependencies=()):
        c = QgsProcessingModelChildAlgorithm(alg_id)
        c.setChildId(child_id)
        c.setDescription(description)
        c.setPosition(QPointF(x, y))
        for name, source in sources.items():
            c.addParameterSources(name, [source])
        # the other inputs at the algorithm's defaults, written into the model as the Graphical Modeler does
        alg = QgsApplication.processingRegistry().algorithmById(alg_id)
        if alg is None:
            raise RuntimeError(f"{alg_id} is not registered")
        for param in alg.parameterDefinitions():
            if param.name() not in sources and not param.isDestination() and param.defaultValue() is not None:
                c.addParameterSources(param.name(), [Src.fromStaticValue(param.defaultValue())])
        model_outputs = {}
        for i, (name, (child_output, description)) in enumerate(outputs.items()):
            out = QgsProcessingModelOutput(name, description)
            out.setChildId(child_id)
            out.setChildOutputName(child_output)
            out.setDefaultValue("TEMPORARY_OUTPUT")  # every output written, to a temporary file unless named
            out.setPosition(QPointF(x + 230, y - 40 + 30 * i))
            model_outputs[name] = out
        c.setModelOutputs(model_outputs)
        c.setDependencies([QgsProcessingModelChildDependency(*d) for d in dependencies])
        model.addChildAlgorithm(c)
        return c

    def branch(child_id, description, name, expression, x, y):
        c = QgsProcessingModelChildAlgorithm("native:condition")
        c.setChildId(child_id)
        c.setDescription(description)
        c.setPosition(QPointF(x, y))
        c.setConfiguration({"conditions": [{"name": name, "expression": expression}]})
        model.addChildAlgorithm(c)

    p = Src.fromModelParameter
    dem_if_no_range = Src.fromExpression(f"if({NO_RANGE}, @DEM, NULL)")
    child("sarrpc", "sarstereo:sarrpc", "SAR RPC", 480, 120, {
        "SAR_METADATA": p("SAR_METADATA"), "SAR_RASTER": p("SAR_RASTER"),
        "HEIGHT_MIN": p("HEIGHT_MIN"), "HEIGHT_MAX": p("HEIGHT_MAX"),
        "DEM": dem_if_no_range, "DEM_DATUM": p("DEM_DATUM"),
    }, {"sar_rpc": ("OUTPUT_RPC", "SAR RPC (_RPC.TXT)"),
        "sar_with_rpc": ("OUTPUT_RASTER", "SAR image with the RPC (VRT)"),
        "rpc_report": ("OUTPUT_REPORT", "SAR RPC fit report")})
    child("tiepoints", "sarstereo:tiepoints", "Tie points (given or automatic)", 480, 210, {
        "REFERENCE_RASTER": Src.fromChildOutput("sarrpc", "OUTPUT_RASTER"),
        "TARGET_RASTER": p("OPTICAL_RASTER"), "TIE_POINTS": p("TIE_POINTS"),
        "HEIGHT_MIN": p("HEIGHT_MIN"), "HEIGHT_MAX": p("HEIGHT_MAX"), "DEM": p("DEM"), "DEM_DATUM": p("DEM_DATUM"),
    }, {"tie_points": ("OUTPUT", "Tie points (table)"),
        "tie_point_report": ("OUTPUT_REPORT", "Tie point report")})
    child("blockadjustment", "sarstereo:blockadjustment", "Block adjustment", 480, 300, {
        "REFERENCE_RASTER": Src.fromChildOutput("sarrpc", "OUTPUT_RASTER"),
        "TARGET_RASTER": p("OPTICAL_RASTER"), "TIE_POINTS": Src.fromChildOutput("tiepoints", "OUTPUT"),
        "DEM": p("DEM"), "DEM_DATUM": p("DEM_DATUM"),
        "MODEL": Src.fromStaticValue("shift"),
    }, {"corrected_optical": ("OUTPUT_RASTER", "Optical image with the corrected RPC (VRT)"),
        "corrected_rpc": ("OUTPUT_RPC", "Corrected optical RPC (_RPC.TXT)"),
        "adjustment_report": ("OUTPUT_REPORT", "Block adjustment report")})
    child("sgm", "sarstereo:sgmpointcloud", "SGM point cloud", 480, 480, {
        "REFERENCE_RASTER": Src.fromChildOutput("sarrpc", "OUTPUT_RASTER"),
        "TARGET_RASTER": Src.fromChildOutput("blockadjustment", "OUTPUT_RASTER"),
        "HEIGHT_MIN": p("HEIGHT_MIN"), "HEIGHT_MAX": p("HEIGHT_MAX"),
        "DEM": dem_if_no_range, "DEM_DATUM": p("DEM_DATUM"), "WINDOW": p("WINDOW"),
        # expressions with the defaults: a model input left out (qgis_process, processing.run) reaches a child as
        # "not set" in QGIS 3.22, which would then take its own default (census), not the model's
        "COST": Src.fromExpression("coalesce(@COST, 'auto')"), "LEVELS": Src.fromExpression("coalesce(@LEVELS, 3)"),
        "P1": Src.fromExpression("coalesce(@P1, 30)"), "P2": Src.fromExpression("coalesce(@P2, 192)"),
        "OUTPUT_VERTICAL_DATUM": Src.fromExpression("coalesce(@OUTPUT_VERTICAL_DATUM, 'ellipsoid')"),
    }, {"point_cloud": ("OUTPUT_LAS", "Point cloud (LAS)"), "dsm": ("OUTPUT_DSM", "DSM"),
        "height_map": ("OUTPUT_HEIGHT", "Height map in the optical image's geometry")})
    branch("if_reference", "Reference cloud given?", "has_reference", HAS_REFERENCE, 480, 640)
    branch("if_dem", "DEM given?", "has_dem", HAS_DEM, 480, 820)
    child("accuracy", "sarstereo:pointcloudaccuracy", "Point cloud accuracy", 760, 700, {
        "POINT_CLOUD": Src.fromChildOutput("sgm", "OUTPUT_LAS"), "REFERENCE": p("REFERENCE_CLOUD"),
        "DEM": p("DEM"), "DEM_DATUM": p("DEM_DATUM"),
        "DEM_THRESHOLD": Src.fromExpression("coalesce(@DEM_THRESHOLD, 5)"),
        "REFERENCE_VERTICAL_DATUM": Src.fromExpression("coalesce(@REFERENCE_VERTICAL_DATUM, 'auto')"),
    }, {"accuracy_report": ("OUTPUT_REPORT", "Accuracy report"),
        "accuracy_table": ("OUTPUT_TABLE", "Accuracy statistics (CSV)")},
        dependencies=[("if_reference", "has_reference")])
    child("demfilter", "sarstereo:demoutlierfilter", "DEM outlier filter", 760, 880, {
        "POINT_CLOUD": Src.fromChildOutput("sgm", "OUTPUT_LAS"), "DEM": p("DEM"), "DEM_DATUM": p("DEM_DATUM"),
        "THRESHOLD": Src.fromExpression("coalesce(@DEM_THRESHOLD, 5)"),
    }, {"filtered_cloud": ("OUTPUT", "Point cloud without the DEM outliers")},
        dependencies=[("if_dem", "has_dem")])
    # the dialog's order (without it QGIS lists a model's inputs by name: DEM first, HEIGHT_MAX before HEIGHT_MIN)
    model.setParameterOrder(PARAMETER_ORDER)
    return model


def register_providers():
    """QGIS's native provider (native:condition) and ours (imported as the plugin, through a link)."""

    from qgis.core import QgsApplication

    sys.path.insert(0, "/usr/share/qgis/python/plugins")
    from processing.core.Processing import Processing

    Processing.initialize()
    sys.path.insert(0, str(REPO / "tools"))
    from plugin_link import put_plugin_on_path

    link_root = put_plugin_on_path("sarstereo-model-")
    from sar_optical_stereo.processing_provider.provider import SarStereoProvider

    registry = QgsApplication.processingRegistry()
    if registry.providerById("sarstereo") is None:
        provider = SarStereoProvider(models_dir=link_root / "no-models")
        registry.addProvider(provider)
        _KEEP.append(provider)


_KEEP: list = []


def keep_output_names(path: Path) -> None:
    """Drop the ``internal_version`` element that QGIS 3.40 writes (Version2): with it, QGIS names the model's
    output parameters "point_cloud" instead of "sgm:point_cloud"; without it -- as QGIS 3.22 writes the file --
    every QGIS keeps the "child:output" names that the README, tools/demo.py and users' scripts use."""
    import re

    text = path.read_text(encoding="utf-8")
    kept = re.sub(r'\n[ \t]*<Option [^>]*name="internal_version"[^>]*/>', "", text)
    if kept != text:
        path.write_text(kept, encoding="utf-8")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=MODEL_PATH)
    args = parser.parse_args(argv)
    from qgis.core import QgsApplication

    app = QgsApplication([], False)
    app.initQgis()
    register_providers()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    ok = build_model().toFile(str(args.output))
    if ok:
        keep_output_names(args.output)
    print(f"wrote {args.output}" if ok else f"could not write {args.output}")
    app.exitQgis()
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
