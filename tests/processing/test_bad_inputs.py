"""Every algorithm, fed the inputs users get wrong, stops with a clear message and touches nothing.

Each case builds its inputs in a fresh folder (copies of the fixtures: nothing shared is touched), hashes
them, runs the algorithm through ``processing.run`` and expects a ``QgsProcessingException`` whose message
names the problem and the fix (its fragments), is not a traceback nor the base class's "Unexpected error"
bug wrapper; the output folder must stay empty (no partial files either) and every input byte-for-byte as it
was.  A cancel at every progress report of each long algorithm is swept in tests/processing/test_cancel.py;
here a cancel at the 3rd report of sarrpc, sgmpointcloud and pointcloudaccuracy is one case each.
"""

from __future__ import annotations

import csv
import hashlib
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import processing
import pytest
from osgeo import gdal, osr
from qgis.core import QgsProcessingException, QgsProcessingFeedback

PLEIADES_WINDOW = "300,300,64,64"
H_MIN, H_MAX = 2280, 2360  # m: the Pleiades pair's terrain
SAR_H = (480, 660)  # m: the small simulated scene's heights
CANCELLED = "Cancelled: no output was written."
UNWRITABLE = ("blocker.txt is not a folder", "Choose an output path inside a folder")


class CancelAt(QgsProcessingFeedback):
    """Cancels at its k-th progress report (as in test_cancel.py)."""

    def __init__(self, k: int):
        super().__init__()
        self.k, self.reports = k, 0

    def setProgress(self, progress):
        self.reports += 1
        if self.reports == self.k:
            self.cancel()
        super().setProgress(progress)


@dataclass
class Ctx:
    """Where a case builds its inputs (``inp``, hashed) and points its outputs (``out``, must stay empty)."""

    tmp: Path
    scene: Path
    shared: Path

    @property
    def inp(self) -> Path:
        return self.tmp / "in"

    @property
    def out(self) -> Path:
        return self.tmp / "out"

    def copy(self, src: Path, name: str | None = None) -> Path:
        dst = self.inp / (name or Path(src).name)
        if Path(src).is_dir():
            shutil.copytree(src, dst)
        else:
            shutil.copyfile(src, dst)
        return dst

    def write(self, name: str, data: str | bytes) -> Path:
        path = self.inp / name
        if isinstance(data, str):
            data = data.encode("utf-8")
        path.write_bytes(data)
        return path

    def unwritable(self, name: str) -> str:
        """A path that can never be created, even by root: below a regular file."""
        blocker = self.inp / "blocker.txt"
        if not blocker.exists():
            blocker.write_text("a file, not a folder\n")
        return str(blocker / name)

    # -- inputs ---------------------------------------------------------------------------------
    def pleiades(self) -> tuple[Path, Path]:
        pair = self.shared / "s2p_pleiades_pair"
        return self.copy(pair / "img_01.tif"), self.copy(pair / "img_02.tif")

    def s1_annotation(self) -> Path:
        safe = next((self.shared / "s1_annotation").glob("S1A_S3_SLC*.SAFE"))
        return next((safe / "annotation").glob("*.xml"))

    def plain_raster(self, name="plain.tif", fill=None, nodata=None, size=(64, 48), dtype=gdal.GDT_Float32) -> Path:
        path = self.inp / name
        ds = gdal.GetDriverByName("GTiff").Create(str(path), size[0], size[1], 1, dtype)
        band = ds.GetRasterBand(1)
        if nodata is not None:
            band.SetNoDataValue(nodata)
        if fill is not None:
            band.Fill(fill)
        ds = None
        return path

    def sar_rpc(self):
        """The small scene's SAR image with its RPC (VRT + the TIFF it points to)."""
        self.copy(self.scene / "sar.tif")
        return self.copy(self.scene / "sar_rpc.vrt")

    def tie_points(self, rows, name="tp.csv") -> Path:
        path = self.inp / name
        with open(path, "w", newline="") as fh:
            csv.writer(fh).writerows([("id", "ref_col", "ref_row", "tgt_col", "tgt_row", "h")] + list(rows))
        return path

    def first_tie_point(self):
        with open(self.scene / "tiepoints.csv", newline="") as fh:
            row = next(csv.DictReader(fh))
        return [float(row[k]) for k in ("ref_col", "ref_row", "tgt_col", "tgt_row", "h")]

    def gcps(self, n, name="gcps.csv", line=False) -> Path:
        from sar_optical_stereo.core.rpc.io import read_rpc

        truth = read_rpc(self.shared / "s2p_pleiades_pair" / "img_01.tif")
        rng = np.random.default_rng(5)
        col = rng.uniform(0, 1024, n)
        row = col.copy() if line else rng.uniform(0, 1024, n)
        h = np.full(n, 2320.0) if line else rng.uniform(2250, 2380, n)
        lon, lat = truth.localise(col, row, h)
        path = self.inp / name
        with open(path, "w", newline="") as fh:
            csv.writer(fh).writerows([("lon", "lat", "h", "col", "row")] + list(zip(lon, lat, h, col, row)))
        return path

    def clouds(self, apart=False):
        """(cloud.las, ref.las, dem.tif) on a tilted plane in UTM 32N; ``apart``: the cloud 10 km away."""
        import laspy
        from pyproj import CRS

        def plane(x, y):
            return 500.0 + 0.1 * (x - 690000.0) + 0.05 * (y - 5335000.0)

        def las(path, x, y, z):
            header = laspy.LasHeader(point_format=6, version="1.4")
            header.scales, header.offsets = np.array([1e-4] * 3), np.array([690000.0, 5335000.0, 500.0])
            header.add_crs(CRS.from_epsg(32632))
            data = laspy.LasData(header)
            data.x, data.y, data.z = x, y, z
            data.write(str(path))
            return path

        gx, gy = np.meshgrid(690000.0 + np.arange(41.0) * 2, 5335000.0 + np.arange(41.0) * 2)
        ref = las(self.inp / "ref.las", gx.ravel(), gy.ravel(), plane(gx.ravel(), gy.ravel()))
        rng = np.random.default_rng(1)
        x, y = 690000.0 + rng.uniform(10, 70, 500), 5335000.0 + rng.uniform(10, 70, 500)
        if apart:
            x = x + 10000.0
        cloud = las(self.inp / "cloud.las", x, y, plane(x, y) + 0.5)
        dem = self.inp / "dem.tif"
        ds = gdal.GetDriverByName("GTiff").Create(str(dem), 91, 91, 1, gdal.GDT_Float64)
        ds.SetGeoTransform((690000.0 - 5.0, 1.0, 0.0, 5335000.0 + 85.0, 0.0, -1.0))
        srs = osr.SpatialReference()
        srs.ImportFromEPSG(32632)
        ds.SetProjection(srs.ExportToWkt())
        cx = 690000.0 - 5.0 + np.arange(91) + 0.5
        cy = 5335000.0 + 85.0 - np.arange(91) - 0.5
        ds.GetRasterBand(1).WriteArray(plane(cx[None, :], cy[:, None]))
        ds = None
        return cloud, ref, dem


def _moved(ctx: Ctx, src: Path, name: str, **shift) -> Path:
    from sar_optical_stereo.core.rpc.io import read_raster_rpc, write_rpc_vrt

    write_rpc_vrt(src, read_raster_rpc(src).copy(**shift), ctx.inp / name)
    return ctx.inp / name


BILLION_LAUGHS = (
    '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
    + "".join(f' <!ENTITY lol{i} "{("&lol" + (str(i - 1) if i > 1 else "") + ";") * 10}">\n' for i in range(1, 10))
    + "]>\n<product><adsHeader><missionId>&lol9;</missionId></adsHeader></product>\n"
)


def _external(url: str, root: str = "product") -> str:
    return (
        f'<?xml version="1.0"?>\n<!DOCTYPE {root} [<!ENTITY e SYSTEM "{url}">]>\n'
        f"<{root}><adsHeader><missionId>&e;</missionId></adsHeader></{root}>\n"
    )


def _rpc_xml_with_entity(ctx: Ctx, kind: str) -> Path:
    """The Pleiades DIMAP RPC with a DOCTYPE inserted after its XML declaration."""
    text = (ctx.shared / "rpc_files" / "rpc_PLEIADES.xml").read_text(encoding="utf-8")
    head, rest = text.split("\n", 1)
    if kind == "laughs":
        doctype = BILLION_LAUGHS.split("\n", 1)[1].split("]>")[0].replace("lolz", "Dimap_Document") + "]>"
        rest = rest.replace("<RESOURCE_ID>RPC00B</RESOURCE_ID>", "<RESOURCE_ID>&lol9;</RESOURCE_ID>")
    else:
        doctype = '<!DOCTYPE Dimap_Document [<!ENTITY e SYSTEM "file:///etc/passwd">]>'
        rest = rest.replace("<RESOURCE_ID>RPC00B</RESOURCE_ID>", "<RESOURCE_ID>&e;</RESOURCE_ID>")
    return ctx.write(f"rpc_{kind}.xml", f"{head}\n{doctype}\n{rest}")


# --- the algorithms' working parameter sets, on the case's copies ----------------------------------
def sarrpc(ctx: Ctx, metadata=None, raster="scene", **change):
    meta = metadata if metadata is not None else ctx.copy(ctx.scene / "sar.json")
    params = {
        "SAR_METADATA": str(meta),
        "HEIGHT_MIN": SAR_H[0],
        "HEIGHT_MAX": SAR_H[1],
        "OUTPUT_RPC": str(ctx.out / "s_RPC.TXT"),
        "OUTPUT_RASTER": str(ctx.out / "s.vrt"),
        "OUTPUT_REPORT": str(ctx.out / "s.html"),
    }
    if raster == "scene":
        params["SAR_RASTER"] = str(ctx.copy(ctx.scene / "sar.tif"))
    elif raster is None:
        params.pop("OUTPUT_RASTER")
    else:
        params["SAR_RASTER"] = str(raster)
    return {**params, **change}


def sarrpc_xml(ctx: Ctx, xml: str | bytes, **change):
    """sarrpc on a metadata XML file alone (no raster): heights of the Sentinel-1 scene."""
    meta = ctx.write("annotation.xml", xml)
    params = sarrpc(ctx, metadata=meta, raster=None, HEIGHT_MIN=0, HEIGHT_MAX=100)
    return {**params, **change}


def s1_without(ctx: Ctx, tag: str) -> bytes:
    data = ctx.s1_annotation().read_bytes()
    start, end = data.index(f"<{tag}>".encode()), data.index(f"</{tag}>".encode()) + len(tag) + 3
    return data[:start] + data[end:]


def attachrpc(ctx: Ctx, rpc_file: Path, raster=None, **change):
    raster = raster or ctx.plain_raster("image.tif", fill=7)
    return {"RASTER": str(raster), "RPC_FILE": str(rpc_file), "OUTPUT_RASTER": str(ctx.out / "a.vrt"), **change}


def blockadjustment(ctx: Ctx, target=None, tie_points=None, **change):
    ref = ctx.sar_rpc()
    tgt = target or ctx.copy(ctx.scene / "optical.tif")
    tps = tie_points or ctx.copy(ctx.scene / "tiepoints.csv")
    return {
        "REFERENCE_RASTER": str(ref),
        "TARGET_RASTER": str(tgt),
        "TIE_POINTS": str(tps),
        "MODEL": "affine",
        "OUTPUT_RASTER": str(ctx.out / "t.vrt"),
        "OUTPUT_RPC": str(ctx.out / "t_RPC.TXT"),
        "OUTPUT_RESIDUALS": str(ctx.out / "r.gpkg"),
        "OUTPUT_REPORT": str(ctx.out / "b.html"),
        **change,
    }


def epipolar(ctx: Ctx, source=None, target=None, **change):
    src = source or ctx.sar_rpc()
    tgt = target or ctx.copy(ctx.scene / "optical.tif")
    return {
        "SOURCE_RASTER": str(src),
        "TARGET_RASTER": str(tgt),
        "POINTS": str(ctx.copy(ctx.scene / "tiepoints.csv")),
        "HEIGHT_STEP": 10.0,
        "OUTPUT": str(ctx.out / "c.gpkg"),
        "OUTPUT_POINTS": str(ctx.out / "v.gpkg"),
        "OUTPUT_REPORT": str(ctx.out / "c.html"),
        **change,
    }


def despeckle(ctx: Ctx, raster=None, **change):
    src = raster or ctx.copy(ctx.scene / "sar.tif")
    return {"INPUT": str(src), "METHOD": "refined_lee", "OUTPUT": str(ctx.out / "d.tif"), **change}


def sgm(ctx: Ctx, target=None, **change):
    ref, tgt = ctx.pleiades()
    return {
        "REFERENCE_RASTER": str(ref),
        "TARGET_RASTER": str(target or tgt),
        "HEIGHT_MIN": H_MIN,
        "HEIGHT_MAX": H_MAX,
        "WINDOW": PLEIADES_WINDOW,
        "OUTPUT_LAS": str(ctx.out / "pc.las"),
        "OUTPUT_DSM": str(ctx.out / "dsm.tif"),
        "OUTPUT_HEIGHT": str(ctx.out / "h.tif"),
        "OUTPUT_POINTS": str(ctx.out / "p.gpkg"),
        **change,
    }


def accuracy(ctx: Ctx, apart=False, **change):
    cloud, ref, dem = ctx.clouds(apart)
    return {
        "POINT_CLOUD": str(cloud),
        "REFERENCE": str(ref),
        "DEM": str(dem),
        "DEM_DATUM": "ellipsoid",
        "OUTPUT_REPORT": str(ctx.out / "a.html"),
        "OUTPUT_TABLE": str(ctx.out / "a.csv"),
        "OUTPUT_POINTS": str(ctx.out / "p.gpkg"),
        **change,
    }


def outlierfilter(ctx: Ctx, apart=False, **change):
    cloud, _, dem = ctx.clouds(apart)
    return {
        "POINT_CLOUD": str(cloud),
        "DEM": str(dem),
        "DEM_DATUM": "ellipsoid",
        "OUTPUT": str(ctx.out / "clean.las"),
        **change,
    }


def _sgm_far(ctx: Ctx):
    params = sgm(ctx)
    md = dict(gdal.Open(params["TARGET_RASTER"]).GetMetadata("RPC"))
    md["LAT_OFF"] = str(float(md["LAT_OFF"]) + 0.5)
    far = ctx.inp / "far.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(far), 1024, 1024, 1, gdal.GDT_Byte)
    ds.SetMetadata(md, "RPC")
    ds = None
    return {**params, "TARGET_RASTER": str(far)}


def _sgm_nodata(ctx: Ctx):
    """A target of the right size and RPC whose pixels are all no-data."""
    params = sgm(ctx)
    src = gdal.Open(params["TARGET_RASTER"])
    empty = ctx.inp / "empty.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(empty), src.RasterXSize, src.RasterYSize, 1, gdal.GDT_Float32)
    ds.SetMetadata(src.GetMetadata("RPC"), "RPC")
    ds.GetRasterBand(1).SetNoDataValue(0)
    ds.GetRasterBand(1).Fill(0)
    ds = None
    return {**params, "TARGET_RASTER": str(empty)}


def _aoi_outside(ctx: Ctx):
    params = sgm(ctx)
    params.pop("WINDOW")
    return {**params, "AOI": "10.0,10.1,45.0,45.1 [EPSG:4326]"}


@dataclass
class Case:
    id: str
    alg: str
    build: Callable[[Ctx], dict]
    fragments: tuple[str, ...]
    cancel_at: int = 0
    xfail: str = ""


CASES = [
    # -- sarrpc: SAR metadata ------------------------------------------------------------------------------
    Case(
        "sarrpc-unknown-metadata-format",
        "sarrpc",
        lambda c: sarrpc(c, metadata=c.write("notes.txt", "hello"), raster=None),
        ("not SAR metadata this plugin knows", "Known formats", "Give the product's metadata"),
    ),
    Case(
        "sarrpc-s1-missing-element",
        "sarrpc",
        lambda c: sarrpc_xml(c, s1_without(c, "radarFrequency")),
        ("radarFrequency", "missing", "original"),
    ),
    Case(
        "sarrpc-truncated-xml",
        "sarrpc",
        lambda c: sarrpc_xml(c, c.s1_annotation().read_bytes()[:20000]),
        ("not well-formed XML", "truncated"),
    ),
    Case(
        "sarrpc-xml-billion-laughs",
        "sarrpc",
        lambda c: sarrpc_xml(c, BILLION_LAUGHS),
        ("DOCTYPE", "not parsed", "original metadata"),
    ),
    Case(
        "sarrpc-xml-external-entity-file",
        "sarrpc",
        lambda c: sarrpc_xml(c, _external("file:///etc/passwd")),
        ("DOCTYPE", "external entities are refused", "original metadata"),
    ),
    Case(
        "sarrpc-xml-external-entity-http",
        "sarrpc",
        lambda c: sarrpc_xml(c, _external("http://127.0.0.1:9/evil.dtd")),
        ("DOCTYPE", "external entities are refused", "original metadata"),
    ),
    Case(
        "sarrpc-json-missing-key",
        "sarrpc",
        lambda c: sarrpc(c, metadata=c.write("sar.json", _json_without(c, "wavelength"))),
        ("the key wavelength (or radar_frequency) is missing", "docs/generic_sar_json.md"),
    ),
    Case(
        "sarrpc-no-height-range",
        "sarrpc",
        lambda c: _pop(sarrpc(c), "HEIGHT_MIN", "HEIGHT_MAX"),
        ("HEIGHT_MIN and HEIGHT_MAX",),
    ),
    Case(
        "sarrpc-raster-of-another-size",
        "sarrpc",
        lambda c: sarrpc(c, raster=c.copy(c.scene / "optical.tif")),
        ("275 x 257 pixels but the metadata describes 187 x 253", "do not belong together"),
    ),
    Case("sarrpc-unwritable-output", "sarrpc", lambda c: sarrpc(c, OUTPUT_RPC=c.unwritable("s_RPC.TXT")), UNWRITABLE),
    Case("sarrpc-cancel", "sarrpc", sarrpc, (CANCELLED,), cancel_at=3),
    # -- attachrpc: RPC files ----------------------------------------------------------------------------
    Case(
        "attachrpc-unknown-rpc-format",
        "attachrpc",
        lambda c: attachrpc(c, c.write("rpc.dat", "GAIN 1.0\nOFFSET 2.0\n")),
        ("is not an RPC in a format we know", "Known formats", "Give the vendor's RPC file"),
    ),
    Case(
        "attachrpc-rpc-from-raster-without-rpc",
        "attachrpc",
        lambda c: attachrpc(c, c.plain_raster("norpc.tif")),
        ("carries no RPC", "sarstereo:attachrpc"),
    ),
    Case(
        "attachrpc-truncated-rpc-xml",
        "attachrpc",
        lambda c: attachrpc(c, c.write("cut.xml", (c.shared / "rpc_files" / "rpc_PLEIADES.xml").read_bytes()[:5000])),
        ("not well-formed XML", "truncated"),
    ),
    Case(
        "attachrpc-rpc-xml-billion-laughs",
        "attachrpc",
        lambda c: attachrpc(c, _rpc_xml_with_entity(c, "laughs")),
        ("DOCTYPE", "not parsed", "original"),
    ),
    Case(
        "attachrpc-rpc-xml-external-entity",
        "attachrpc",
        lambda c: attachrpc(c, _rpc_xml_with_entity(c, "file")),
        ("DOCTYPE", "external entities are refused", "original"),
    ),
    Case(
        "attachrpc-unwritable-output",
        "attachrpc",
        lambda c: attachrpc(c, c.copy(c.shared / "rpc_files" / "rpc_IKONOS.txt"), OUTPUT_RASTER=c.unwritable("a.vrt")),
        UNWRITABLE,
    ),
    # -- fitrpcgcp: too few / degenerate GCPs --------------------------------------------------------------
    Case(
        "fitrpcgcp-too-few-gcps",
        "fitrpcgcp",
        lambda c: {"GCPS": str(c.gcps(12)), "ORDER": "3", "OUTPUT_RPC": str(c.out / "g_RPC.TXT")},
        ("12 GCPs cannot determine an RPC of order 3", "choose a lower order"),
    ),
    Case(
        "fitrpcgcp-collinear-gcps",
        "fitrpcgcp",
        lambda c: {"GCPS": str(c.gcps(60, line=True)), "ORDER": "1", "OUTPUT_RPC": str(c.out / "g_RPC.TXT")},
        ("lie on a line", "Add control points off that line"),
    ),
    Case(
        "fitrpcgcp-unwritable-output",
        "fitrpcgcp",
        lambda c: {"GCPS": str(c.gcps(50)), "ORDER": "1", "OUTPUT_RPC": c.unwritable("g_RPC.TXT")},
        UNWRITABLE,
    ),
    # -- blockadjustment: tie points -----------------------------------------------------------------------
    Case(
        "blockadjustment-target-without-rpc",
        "blockadjustment",
        lambda c: blockadjustment(c, target=c.plain_raster()),
        ("plain.tif carries no RPC", "sarstereo:attachrpc"),
    ),
    Case(
        "blockadjustment-too-few-tie-points",
        "blockadjustment",
        lambda c: blockadjustment(c, tie_points=c.tie_points([[1, *c.first_tie_point()], [2, *c.first_tie_point()]])),
        ("2 tie point(s) cannot determine the affine correction", "at least 3", "Add tie points"),
    ),
    Case(
        "blockadjustment-collinear-tie-points",
        "blockadjustment",
        lambda c: blockadjustment(c, tie_points=c.tie_points([[i, *c.first_tie_point()] for i in range(5)])),
        ("lie on a line in the target image", "Add tie points off that line"),
    ),
    Case(
        "blockadjustment-tie-point-outside-image",
        "blockadjustment",
        lambda c: blockadjustment(c, tie_points=c.tie_points([[7, 5000, 10, 10, 10, 500]] * 4)),
        ("7 lie outside the reference image", "Check the tie points' pixel coordinates"),
    ),
    Case(
        "blockadjustment-unwritable-output",
        "blockadjustment",
        lambda c: blockadjustment(c, OUTPUT_RPC=c.unwritable("t_RPC.TXT")),
        UNWRITABLE,
    ),
    # -- epipolarcurves ------------------------------------------------------------------------------------
    Case(
        "epipolarcurves-source-without-rpc",
        "epipolarcurves",
        lambda c: epipolar(c, source=c.plain_raster()),
        ("plain.tif carries no RPC", "sarstereo:attachrpc"),
    ),
    Case(
        "epipolarcurves-heights-outside-validity",
        "epipolarcurves",
        lambda c: epipolar(c, HEIGHT_MIN=-3000, HEIGHT_MAX=9000),
        ("outside the validity of the source image's model", "Choose heights inside it"),
    ),
    Case(
        "epipolarcurves-images-do-not-overlap",
        "epipolarcurves",
        lambda c: epipolar(c, target=_moved(c, c.copy(c.scene / "optical.tif"), "far.vrt", lon_off=90.0)),
        ("the images do not overlap", "Check that the two images show the same area"),
    ),
    Case(
        "epipolarcurves-unwritable-report",
        "epipolarcurves",
        lambda c: epipolar(c, OUTPUT_REPORT=c.unwritable("c.html")),
        UNWRITABLE,
    ),
    # -- despeckle: images without data --------------------------------------------------------------------
    Case(
        "despeckle-nodata-only-image",
        "despeckle",
        lambda c: despeckle(c, raster=c.plain_raster("nodata.tif", fill=-9999, nodata=-9999)),
        ("has no valid pixel", "no-data (-9999)", "check its no-data value"),
    ),
    Case(
        "despeckle-nan-only-image",
        "despeckle",
        lambda c: despeckle(c, raster=c.plain_raster("nan.tif", fill=float("nan"))),
        ("has no valid pixel", "NaN", "check its no-data value"),
    ),
    Case("despeckle-unwritable-output", "despeckle", lambda c: despeckle(c, OUTPUT=c.unwritable("d.tif")), UNWRITABLE),
    # -- sgmpointcloud -------------------------------------------------------------------------------------
    Case(
        "sgmpointcloud-images-do-not-overlap",
        "sgmpointcloud",
        _sgm_far,
        ("the images do not overlap", "Check the window or area"),
    ),
    Case(
        "sgmpointcloud-heights-outside-validity",
        "sgmpointcloud",
        lambda c: sgm(c, HEIGHT_MIN=-3000, HEIGHT_MAX=9000),
        ("reaches beyond the reference RPC's validity", "Narrow HEIGHT_MIN/HEIGHT_MAX"),
    ),
    Case(
        "sgmpointcloud-disparity-over-memory-limit",
        "sgmpointcloud",
        lambda c: sgm(c, MEMORY_LIMIT_MB=50),
        ("does not fit the memory limit of 50 MB", "Raise MEMORY_LIMIT_MB"),
    ),
    Case(
        "sgmpointcloud-aoi-outside-image",
        "sgmpointcloud",
        _aoi_outside,
        ("area of interest", "lies outside the reference image", "Choose an extent inside"),
    ),
    Case(
        "sgmpointcloud-nodata-only-target",
        "sgmpointcloud",
        _sgm_nodata,
        ("target image has no valid pixel", "no-data", "check its no-data value"),
    ),
    Case(
        "sgmpointcloud-unwritable-output",
        "sgmpointcloud",
        lambda c: sgm(c, OUTPUT_LAS=c.unwritable("pc.las")),
        UNWRITABLE,
    ),
    Case("sgmpointcloud-cancel", "sgmpointcloud", sgm, (CANCELLED,), cancel_at=3),
    # -- pointcloudaccuracy / demoutlierfilter -------------------------------------------------------------
    Case(
        "pointcloudaccuracy-clouds-do-not-overlap",
        "pointcloudaccuracy",
        lambda c: accuracy(c, apart=True),
        ("The clouds do not overlap", "cover the same area"),
    ),
    Case(
        "pointcloudaccuracy-unwritable-table",
        "pointcloudaccuracy",
        lambda c: accuracy(c, OUTPUT_TABLE=c.unwritable("a.csv")),
        UNWRITABLE,
    ),
    Case("pointcloudaccuracy-cancel", "pointcloudaccuracy", accuracy, (CANCELLED,), cancel_at=3),
    Case(
        "demoutlierfilter-dem-does-not-cover-cloud",
        "demoutlierfilter",
        lambda c: outlierfilter(c, apart=True),
        ("covers none of the cloud", "do not overlap", "Give a DEM that covers"),
    ),
    Case(
        "demoutlierfilter-unwritable-output",
        "demoutlierfilter",
        lambda c: outlierfilter(c, OUTPUT=c.unwritable("clean.las")),
        UNWRITABLE,
    ),
    # -- simulatescene / checkinstallation -----------------------------------------------------------------
    Case(
        "simulatescene-unwritable-folder",
        "simulatescene",
        lambda c: {"PRESET": "small", "OUTPUT_FOLDER": c.unwritable("scene")},
        ("Cannot create the output folder", "Choose a folder you can write to"),
    ),
    Case(
        "simulatescene-geographic-dsm",
        "simulatescene",
        lambda c: {"PRESET": "small", "DSM": str(_geographic_dsm(c)), "OUTPUT_FOLDER": str(c.out / "scene")},
        ("must be in a projected CRS", "UTM"),
    ),
    Case(
        "checkinstallation-unwritable-report",
        "checkinstallation",
        lambda c: {"OUTPUT_REPORT": c.unwritable("check.html")},
        UNWRITABLE,
    ),
]


def _pop(params: dict, *keys) -> dict:
    for key in keys:
        params.pop(key)
    return params


def _json_without(ctx: Ctx, key: str) -> str:
    import json

    doc = json.loads((ctx.scene / "sar.json").read_text(encoding="utf-8"))

    def drop(node):
        if isinstance(node, dict):
            node.pop(key, None)
            for value in node.values():
                drop(value)
        elif isinstance(node, list):
            for value in node:
                drop(value)

    drop(doc)
    return json.dumps(doc)


def _geographic_dsm(ctx: Ctx) -> Path:
    path = ctx.plain_raster("dsm_wgs84.tif", fill=100.0)
    ds = gdal.Open(str(path), gdal.GA_Update)
    ds.SetGeoTransform((10.0, 1e-5, 0, 45.0, 0, -1e-5))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(4326)
    ds.SetProjection(srs.ExportToWkt())
    ds = None
    return path


def _hashes(folder: Path) -> dict:
    """SHA-256 of every input file; GDAL's ``*.aux.xml`` statistics sidecars are left out (QGIS writes them when it
    loads a raster as a layer: see test_cancel.py's _input_hashes)."""
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and not p.name.endswith(".aux.xml")
    }


def _param(case: Case):
    marks = [pytest.mark.xfail(reason=case.xfail, strict=True)] if case.xfail else []
    return pytest.param(case, id=case.id, marks=marks)


def test_there_are_at_least_30_cases_over_every_algorithm():
    assert len(CASES) >= 30 and len({c.id for c in CASES}) == len(CASES)
    assert {c.alg for c in CASES} == {
        "sarrpc",
        "fitrpcgcp",
        "attachrpc",
        "blockadjustment",
        "simulatescene",
        "epipolarcurves",
        "despeckle",
        "sgmpointcloud",
        "pointcloudaccuracy",
        "demoutlierfilter",
        "checkinstallation",
    }


@pytest.mark.parametrize("case", [_param(c) for c in CASES])
def test_bad_input(sarstereo_provider, small_scene_folder, shared_data, find_leftovers, tmp_path, case):
    ctx = Ctx(tmp_path, small_scene_folder, shared_data)
    ctx.inp.mkdir()
    ctx.out.mkdir()
    params = case.build(ctx)
    before = _hashes(ctx.inp)
    assert before, "the case has no input file to check"
    feedback = CancelAt(case.cancel_at) if case.cancel_at else QgsProcessingFeedback()
    with pytest.raises(QgsProcessingException) as err:
        processing.run(f"sarstereo:{case.alg}", params, feedback=feedback)
    message = str(err.value)
    for fragment in case.fragments:
        assert fragment in message, (fragment, message)
    assert "Traceback" not in message and "Unexpected error" not in message, message
    assert [p for p in ctx.out.rglob("*")] == [], "an output was written"
    assert find_leftovers(tmp_path) == []
    assert _hashes(ctx.inp) == before, "an input was changed"
