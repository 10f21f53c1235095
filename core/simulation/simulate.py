"""The SAR-optical scene simulator: a DSM, both images through rigorous models, and all truth.

:func:`simulate` renders a scene in memory (:class:`Simulation`);
:func:`write_simulation` writes the sample-scene folder the issue specifies:
``sar.tif``, ``sar.json``, ``sar_sicd.xml`` and ``sar_sicd.tif`` (the same as a RGZERO SICD, transposed:
its rows are range; its tie points ``tiepoints_sicd.csv``), ``sar_rpc.vrt`` (``sar.tif`` with its RPC fitted to the
rigorous SAR model, as ``sarstereo:sarrpc`` writes it), ``optical.tif`` (biased RPC), ``optical_true.vrt``,
``truth_dsm.tif``, ``visibility.tif`` (which sensor sees each DSM cell), ``dem.tif``, ``reference.las``,
``tiepoints.csv``, ``truth.json``, ``report.html`` and quicklook PNGs.  All pixel coordinates are
GDAL's; heights are WGS84 ellipsoidal except ``dem.tif``, which holds EGM96
geoid heights like SRTM (its metadata says so).
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..progress import Progress, SubProgress, check_cancelled, ensure_progress
from ..rpc.fit import FitReport, fit_rpc_to_model
from ..rpc.model import Rpc
from ..transform import transform_arrays
from .render import RADIOMETRIES, OpticalRender, SarRender, render_optical, render_sar, surface_samples
from .scene import MATERIALS, Scene, generate_scene, scene_from_dsm
from .sensors import build_pushbroom, build_sar_geometry

__all__ = ["PRESETS", "Simulation", "SimulationParameters", "simulate", "write_simulation"]

#: scene presets: the imaged area (m), the DSM margin around it (m), DSM cell (m), tie points, LiDAR area (m)
#: the ``source`` of the simulated SAR image's RPC (``SARSTEREO_RPC`` of ``sar_rpc.vrt``)
SAR_RPC_SOURCE = "sarstereo:sarrpc fit to the simulated SAR geometry (sar.json)"

PRESETS = {
    "default": {"width_m": 1000.0, "height_m": 1500.0, "margin_m": 110.0, "res_m": 0.5, "n_tie_points": 40,
                "lidar_m": 300.0},
    "small": {"width_m": 200.0, "height_m": 200.0, "margin_m": 70.0, "res_m": 0.5, "n_tie_points": 16,
              "lidar_m": 120.0},
    # the scale test bed of the matching (benchmarks/bench_scale.py): 4 km x 4 km on a 1 m DSM
    "large": {"width_m": 4000.0, "height_m": 4000.0, "margin_m": 150.0, "res_m": 1.0, "n_tie_points": 60,
              "lidar_m": 400.0},
}


@dataclass
class SimulationParameters:
    """What the user chooses (the parameters of ``sarstereo:simulatescene``)."""

    preset: str = "default"
    seed: int = 42
    dsm_path: str | None = None
    centre_lon: float = 11.5700
    centre_lat: float = 48.1400
    sar_pass: str = "descending"
    sar_look: str = "right"
    sar_incidence_deg: float = 35.0
    sar_pixel_m: float = 1.0
    sar_looks: float = 1.0
    sar_despeckle: bool = False
    sar_radiometry: str = "basic"  # RADIOMETRIES: "basic" (as always) or "vhr" (texture, point scatterers, PSF)
    optical_off_nadir_deg: float = 20.0
    optical_azimuth_deg: float = 100.0
    optical_gsd_m: float = 1.0
    bias_col_px: float = 3.2
    bias_row_px: float = -2.1
    tie_point_noise_px: float = 0.3
    n_blunders: int = 2
    n_tie_points: int | None = None
    sun_azimuth_deg: float = 150.0
    sun_elevation_deg: float = 55.0
    lidar_density_m2: float = 6.0

    def validate(self) -> None:
        if self.preset not in PRESETS:
            raise InputError(f"Unknown preset {self.preset!r}.", f"Use one of {', '.join(PRESETS)}.")
        if self.sar_pixel_m <= 0.05 or self.optical_gsd_m <= 0.05:
            raise InputError("Pixel spacings must be larger than 0.05 m.")
        if self.sar_looks < 0:
            raise InputError("The number of looks must be positive (0: no speckle).")
        if self.sar_radiometry not in RADIOMETRIES:
            raise InputError(f"Unknown SAR radiometry {self.sar_radiometry!r}.",
                             f"Use one of {', '.join(RADIOMETRIES)}.")
        if self.n_blunders < 0 or self.tie_point_noise_px < 0:
            raise InputError("Tie point noise and the number of blunders cannot be negative.")


@dataclass
class Simulation:
    """Everything a simulation produced (in memory)."""

    params: SimulationParameters
    scene: Scene
    inner_en: tuple[float, float, float, float]  # e_min, e_max, n_min, n_max of the imaged area
    sar: object  # SarGeometry
    camera: object  # PushbroomCamera
    sar_render: SarRender
    optical_render: OpticalRender
    sar_amplitude: np.ndarray
    optical_rpc_true: Rpc
    optical_rpc_delivered: Rpc
    optical_fit: FitReport
    sar_rpc: Rpc | None = None  # the SAR image's RPC, fitted to the rigorous SAR model (sar_rpc.vrt)
    sar_fit: FitReport | None = None
    tie_points: list[dict] = field(default_factory=list)
    lidar: dict = field(default_factory=dict)
    dem: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    quicklooks: dict = field(default_factory=dict)  # name -> path of the quicklook PNGs once written
    #: uint8 per DSM cell, the ``VISIBILITY_*`` flags (``visibility.tif``), or None
    visibility: np.ndarray | None = None

    def to_lonlat(self, e, n):
        return _transformers(self.scene.epsg)[0].transform(e, n)

    def to_en(self, lon, lat):
        return _transformers(self.scene.epsg)[1].transform(lon, lat)


_LOCAL = threading.local()  # pyproj transformers are not to be shared between threads


def _transformers(epsg: int):
    cache = getattr(_LOCAL, "transformers", None)
    if cache is None:
        cache = _LOCAL.transformers = {}
    if epsg not in cache:
        import pyproj

        cache[epsg] = (pyproj.Transformer.from_crs(f"EPSG:{epsg}", "EPSG:4326", always_xy=True),
                       pyproj.Transformer.from_crs("EPSG:4326", f"EPSG:{epsg}", always_xy=True))
    return cache[epsg]


def _load_user_dsm(path: str, seed: int) -> Scene:
    from ..io.raster import read_raster

    arr, gt, wkt = read_raster(path)
    if gt is None or gt[2] != 0 or gt[4] != 0:
        raise InputError(f"The DSM {path} must be a north-up raster with a geotransform.")
    import pyproj

    crs = pyproj.CRS(wkt) if wkt else None
    if crs is None or not crs.is_projected or crs.to_epsg() is None:
        raise InputError(f"The DSM {path} must be in a projected CRS with an EPSG code (e.g. UTM), in metres.")
    arr = np.asarray(arr, np.float64)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"The DSM {path} has no-data cells; fill them first.")
    return scene_from_dsm(arr, gt, crs.to_epsg(), seed)


def simulate(params: SimulationParameters, progress: Progress | None = None) -> Simulation:
    """Render a scene; see the module's documentation."""
    params.validate()
    progress = ensure_progress(progress)
    preset = PRESETS[params.preset]
    timings = {}
    t0 = time.perf_counter()
    base_h = 560.0
    if params.dsm_path:
        scene = _load_user_dsm(params.dsm_path, params.seed)
        margin = min(preset["margin_m"], 0.2 * min(scene.shape) * scene.res)
        rows, cols = scene.shape
        inner = (scene.x0 + margin, scene.x0 + cols * scene.res - margin,
                 scene.y0 - rows * scene.res + margin, scene.y0 - margin)
        to_lonlat = _transformers(scene.epsg)[0].transform
        h_nominal = (float(scene.dsm.min()), float(scene.dsm.max()))
        sar, camera = _sensors(params, to_lonlat, inner, h_nominal, float(np.median(scene.dsm)))
    else:
        epsg = _utm_epsg(params.centre_lon, params.centre_lat)
        to_ll, to_en = _transformers(epsg)
        to_lonlat = to_ll.transform
        ce, cn = to_en.transform(params.centre_lon, params.centre_lat)
        inner = (ce - preset["width_m"] / 2, ce + preset["width_m"] / 2,
                 cn - preset["height_m"] / 2, cn + preset["height_m"] / 2)
        h_nominal = (base_h - 70.0, base_h + 80.0)  # the generator's terrain and tallest buildings
        sar, camera = _sensors(params, to_lonlat, inner, h_nominal, base_h)
        # the DSM covers both images' footprints at every height, plus a margin
        extent = _footprint_extent([sar, camera], to_en.transform, h_nominal, pad_m=preset["margin_m"] / 3)
        extent = (min(extent[0], inner[0] - preset["margin_m"]), max(extent[1], inner[1] + preset["margin_m"]),
                  min(extent[2], inner[2] - preset["margin_m"]), max(extent[3], inner[3] + preset["margin_m"]))
        centre_lon, centre_lat = to_lonlat(0.5 * (extent[0] + extent[1]), 0.5 * (extent[2] + extent[3]))
        width, height = extent[1] - extent[0], extent[3] - extent[2]
        scene = generate_scene(width, height, preset["res_m"], seed=params.seed,
                               centre_lonlat=(centre_lon, centre_lat), base_height_m=base_h,
                               city_size_m=(0.95 * preset["width_m"], 0.95 * preset["height_m"]))
        if scene.epsg != epsg:
            raise InputError("The scene straddles two UTM zones; move its centre a little.")
    timings["scene and sensors"] = time.perf_counter() - t0
    progress(0.05)
    check_cancelled(progress)
    inner_mask = _inner_mask(scene, inner)
    h_lo, h_hi = float(scene.dsm[inner_mask].min()), float(scene.dsm[inner_mask].max())
    if not params.dsm_path:  # the images cover the imaged area at the heights the scene really has
        sar, camera = _sensors(params, to_lonlat, inner, (h_lo, h_hi), base_h)
    t = time.perf_counter()
    samples = surface_samples(scene)
    timings["samples"] = time.perf_counter() - t
    t = time.perf_counter()
    sar_render = render_sar(scene, samples, sar, to_lonlat, looks=params.sar_looks, seed=params.seed,
                            radiometry=params.sar_radiometry,
                            progress=SubProgress(progress, 0.1, 0.4))
    timings["sar rendering"] = time.perf_counter() - t
    amplitude = sar_render.amplitude
    if params.sar_despeckle:
        from ..sar.speckle import despeckle_nlmeans

        amplitude = despeckle_nlmeans(amplitude, looks=max(params.sar_looks, 1.0))
    t = time.perf_counter()
    optical_render = render_optical(scene, samples, camera, to_lonlat, sun_azimuth_deg=params.sun_azimuth_deg,
                                    sun_elevation_deg=params.sun_elevation_deg, seed=params.seed,
                                    progress=SubProgress(progress, 0.4, 0.7))
    timings["optical rendering"] = time.perf_counter() - t
    check_cancelled(progress)
    # the vendor-like optical RPC, fitted to the rigorous camera, and the delivered (biased) one
    t = time.perf_counter()
    rpc_true, fit = fit_rpc_to_model(camera, h_lo - 50.0, h_hi + 50.0, progress=SubProgress(progress, 0.7, 0.75))
    rpc_true.source = "simulated pushbroom camera (true RPC)"
    rpc_delivered = rpc_true.copy(samp_off=rpc_true.samp_off + params.bias_col_px,
                                  line_off=rpc_true.line_off + params.bias_row_px,
                                  source=f"simulated pushbroom camera (delivered RPC, bias {params.bias_col_px:+.2f}, "
                                         f"{params.bias_row_px:+.2f} px)")
    timings["optical RPC fit"] = time.perf_counter() - t
    # the SAR image's RPC, fitted to the rigorous SAR model over the same heights, as sarstereo:sarrpc fits it
    t = time.perf_counter()
    sar_rpc, sar_fit = fit_rpc_to_model(sar, h_lo - 50.0, h_hi + 50.0, progress=SubProgress(progress, 0.75, 0.78))
    sar_rpc.source = SAR_RPC_SOURCE
    timings["SAR RPC fit"] = time.perf_counter() - t
    sim = Simulation(params=params, scene=scene, inner_en=inner, sar=sar, camera=camera, sar_render=sar_render,
                     optical_render=optical_render, sar_amplitude=amplitude, optical_rpc_true=rpc_true,
                     optical_rpc_delivered=rpc_delivered, optical_fit=fit, sar_rpc=sar_rpc, sar_fit=sar_fit,
                     timings=timings)
    t = time.perf_counter()
    sim.tie_points = _tie_points(sim, samples)
    timings["tie points"] = time.perf_counter() - t
    progress(0.8)
    t = time.perf_counter()
    sim.lidar = _lidar(sim)
    sim.dem = _srtm_like(sim)
    timings["reference cloud and DEM"] = time.perf_counter() - t
    progress(0.9)
    sim.visibility = visibility_flags(sim, samples)
    sim.figures = geometry_figures(sim, samples)
    timings["total"] = time.perf_counter() - t0
    progress(1.0)
    return sim


def _utm_epsg(lon: float, lat: float) -> int:
    zone = int((lon + 180.0) // 6.0) + 1
    return (32600 if lat >= 0 else 32700) + zone


def _sensors(params: SimulationParameters, to_lonlat, inner, h_range, h_centre):
    """Both rigorous sensors, covering the imaged area at the heights h_range."""
    ce, cn = 0.5 * (inner[0] + inner[1]), 0.5 * (inner[2] + inner[3])
    lon0, lat0 = (float(v) for v in to_lonlat(ce, cn))
    e_c = np.array([inner[0], inner[1], inner[1], inner[0]] * 2)
    n_c = np.array([inner[3], inner[3], inner[2], inner[2]] * 2)
    lon_c, lat_c = to_lonlat(e_c, n_c)
    bounds = (np.asarray(lon_c), np.asarray(lat_c), np.r_[np.full(4, h_range[0]), np.full(4, h_range[1])])
    sar = build_sar_geometry((lon0, lat0, h_centre), bounds, passage=params.sar_pass, look_side=params.sar_look,
                             incidence_deg=params.sar_incidence_deg, pixel_m=params.sar_pixel_m, margin_px=8)
    camera = build_pushbroom((lon0, lat0, h_centre), bounds, off_nadir_deg=params.optical_off_nadir_deg,
                             azimuth_deg=params.optical_azimuth_deg, gsd_m=params.optical_gsd_m, margin_px=8)
    return sar, camera


def _footprint_extent(models, to_en, h_range, pad_m):
    """Easting/northing box of the models' image footprints at the heights h_range."""
    es, ns = [], []
    for model in models:
        w, h = model.image_size
        cols = np.array([0, w / 2, w, w, w, w / 2, 0, 0], float)
        rows = np.array([0, 0, 0, h / 2, h, h, h, h / 2], float)
        for height in h_range:
            lon, lat = model.localise(cols, rows, np.full(cols.shape, float(height)))
            e, n = to_en(lon, lat)
            es.append(np.asarray(e))
            ns.append(np.asarray(n))
    es, ns = np.concatenate(es), np.concatenate(ns)
    return es.min() - pad_m, es.max() + pad_m, ns.min() - pad_m, ns.max() + pad_m


def _inner_mask(scene: Scene, inner) -> np.ndarray:
    ee, nn = scene.cell_centres()
    return (ee >= inner[0]) & (ee <= inner[1]) & (nn >= inner[2]) & (nn <= inner[3])


# -- truth ---------------------------------------------------------------------------------
def _tie_points(sim: Simulation, samples) -> list[dict]:
    """Roof corners of flat-roofed buildings seen by both sensors, with noise and blunders."""
    params, scene = sim.params, sim.scene
    rng = np.random.default_rng(params.seed + 7)
    rows, cols = scene.shape
    cand = []
    for b in scene.buildings:
        if b.gable:
            continue
        centre = b.corners_en.mean(axis=0)
        for corner in b.corners_en:
            inset = corner + (centre - corner) / np.linalg.norm(centre - corner) * 1.2 * scene.res
            j = int(np.floor((inset[0] - scene.x0) / scene.res))
            i = int(np.floor((scene.y0 - inset[1]) / scene.res))
            if not (0 <= i < rows and 0 <= j < cols):
                continue
            cell = i * cols + j
            if abs(scene.dsm[i, j] - b.roof_m) > 0.01:
                continue
            if not (sim.sar_render.visible[cell] and sim.optical_render.visible[cell]):
                continue
            if not (sim.inner_en[0] < corner[0] < sim.inner_en[1] and sim.inner_en[2] < corner[1] < sim.inner_en[3]):
                continue
            cand.append((corner[0], corner[1], b.roof_m))
    if not cand:
        return []
    cand = np.array(cand)
    lon, lat = sim.to_lonlat(cand[:, 0], cand[:, 1])
    lon, lat, h = np.asarray(lon), np.asarray(lat), cand[:, 2]
    sc, sr = sim.sar.project(lon, lat, h)
    oc, orow = sim.camera.project(lon, lat, h)
    w_s, h_s = sim.sar.image_size
    w_o, h_o = sim.camera.image_size
    edge = 12
    ok = (sc > edge) & (sc < w_s - edge) & (sr > edge) & (sr < h_s - edge) & (oc > edge) & (oc < w_o - edge) \
        & (orow > edge) & (orow < h_o - edge)
    idx = np.nonzero(ok)[0]
    n_want = params.n_tie_points or PRESETS[params.preset]["n_tie_points"]
    # farthest-point selection: well spread over the scene
    chosen = []
    if idx.size:
        chosen.append(int(idx[rng.integers(idx.size)]))
        dist = np.hypot(cand[idx, 0] - cand[chosen[0], 0], cand[idx, 1] - cand[chosen[0], 1])
        while len(chosen) < min(n_want, idx.size):
            k = int(idx[np.argmax(dist)])
            chosen.append(k)
            dist = np.minimum(dist, np.hypot(cand[idx, 0] - cand[k, 0], cand[idx, 1] - cand[k, 1]))
    blunders = set(rng.choice(len(chosen), size=min(params.n_blunders, len(chosen)), replace=False).tolist()) \
        if chosen else set()
    points = []
    for n_, k in enumerate(chosen):
        noise = rng.normal(0.0, params.tie_point_noise_px, 2)
        blunder = n_ in blunders
        offset = np.zeros(2)
        if blunder:
            angle = rng.uniform(0, 2 * math.pi)
            offset = rng.uniform(8.0, 20.0) * np.array([math.cos(angle), math.sin(angle)])
        points.append({
            "id": n_ + 1, "lon": float(lon[k]), "lat": float(lat[k]), "h": float(h[k]),
            "sar_col": float(sc[k]), "sar_row": float(sr[k]), "opt_col": float(oc[k]), "opt_row": float(orow[k]),
            "blunder": bool(blunder),
            "measured_opt_col": float(oc[k] + noise[0] + offset[0]),
            "measured_opt_row": float(orow[k] + noise[1] + offset[1]),
        })
    return points


def _lidar(sim: Simulation) -> dict:
    """A LiDAR-like reference cloud over the centre of the imaged area (~6 points per m^2)."""
    scene, params = sim.scene, sim.params
    size = PRESETS[params.preset]["lidar_m"]
    ce, cn = 0.5 * (sim.inner_en[0] + sim.inner_en[1]), 0.5 * (sim.inner_en[2] + sim.inner_en[3])
    half_e = min(size / 2, 0.5 * (sim.inner_en[1] - sim.inner_en[0]))
    half_n = min(size / 2, 0.5 * (sim.inner_en[3] - sim.inner_en[2]))
    n = int(params.lidar_density_m2 * 4 * half_e * half_n)
    rng = np.random.default_rng(params.seed + 11)
    e = rng.uniform(ce - half_e, ce + half_e, n)
    nn = rng.uniform(cn - half_n, cn + half_n, n)
    z = scene.height_at(e, nn) + rng.normal(0.0, 0.05, n)
    j = np.floor((e - scene.x0) / scene.res).astype(np.int64)
    i = np.floor((scene.y0 - nn) / scene.res).astype(np.int64)
    mat = scene.material[i, j]
    cls = np.full(n, 2, np.uint8)
    cls[(mat == MATERIALS["roof"]) | (mat == MATERIALS["gable"])] = 6
    cls[mat == MATERIALS["tree"]] = 5
    return {"e": e, "n": nn, "z": z, "classification": cls,
            "bounds": (ce - half_e, ce + half_e, cn - half_n, cn + half_n)}


def _srtm_like(sim: Simulation) -> dict:
    """A 1 arc-second (~30 m) DEM: the DSM smoothed, with metre-level noise, in EGM96 heights."""
    from scipy.ndimage import gaussian_filter, map_coordinates

    scene = sim.scene
    rows, cols = scene.shape
    e_corners = np.array([scene.x0, scene.x0 + cols * scene.res])
    n_corners = np.array([scene.y0 - rows * scene.res, scene.y0])
    lon_b, lat_b = sim.to_lonlat(np.repeat(e_corners, 2), np.tile(n_corners, 2))
    step = 1.0 / 3600.0
    lon0 = math.floor(min(lon_b) / step) * step
    lat1 = math.ceil(max(lat_b) / step) * step
    nx = int(math.ceil((max(lon_b) - lon0) / step)) + 1
    ny = int(math.ceil((lat1 - min(lat_b)) / step)) + 1
    lon_g = lon0 + (np.arange(nx) + 0.5) * step
    lat_g = lat1 - (np.arange(ny) + 0.5) * step
    glon, glat = np.meshgrid(lon_g, lat_g)
    ge, gn = sim.to_en(glon, glat)
    # radar DEMs see part of the buildings: the mean surface over ~30 m, then smoothed
    smooth = gaussian_filter(0.6 * scene.dsm + 0.4 * scene.terrain, sigma=30.0 / scene.res / 2.0, mode="nearest")
    ci = (scene.y0 - np.asarray(gn)) / scene.res - 0.5
    cj = (np.asarray(ge) - scene.x0) / scene.res - 0.5
    h_ell = map_coordinates(smooth, [ci, cj], order=1, mode="nearest")
    rng = np.random.default_rng(sim.params.seed + 13)
    noise = gaussian_filter(rng.normal(0.0, 1.0, h_ell.shape), 1.0)
    noise *= 2.0 / (noise.std() or 1.0)
    h_ell = h_ell + noise
    import pyproj

    geoid = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4326+5773", always_xy=True)
    _, _, h_geoid = transform_arrays(geoid, glon, glat, h_ell)
    undulation = float(np.mean(h_ell - h_geoid))
    if not np.all(np.isfinite(h_geoid)) or abs(undulation) < 1e-6:
        raise InputError("PROJ could not convert ellipsoidal heights to EGM96 (grid egm96_15.gtx missing?).")
    return {"height": np.asarray(h_geoid, np.float32), "geotransform": (lon0, step, 0.0, lat1, 0.0, -step),
            "undulation_m": undulation, "noise_m": 2.0}


# -- geometry figures ----------------------------------------------------------------------
def _los(point_ecef, sensor_ecef):
    v = sensor_ecef - point_ecef
    return v / np.linalg.norm(v)


#: ``visibility.tif`` flags of a DSM cell: seen by the SAR (not in its shadow), seen by the optical camera (the
#: nearest surface in its pixel), in the SAR's layover (its pixel mixes heights), a roof (>= ``ROOF_MIN_M`` above
#: the terrain), inside the imaged area
VISIBILITY_SAR, VISIBILITY_OPTICAL, VISIBILITY_LAYOVER, VISIBILITY_ROOF, VISIBILITY_INNER = 1, 2, 4, 8, 16
ROOF_MIN_M = 3.0


def visibility_flags(sim: Simulation, samples) -> np.ndarray:
    """The ``VISIBILITY_*`` flags (uint8) of every DSM cell, from the renderers' visibility of its (non-wall)
    surface samples."""
    scene = sim.scene
    cells = ~samples.wall
    idx = samples.cell[cells]
    flags = np.zeros(scene.dsm.size, np.uint8)
    flags[idx[sim.sar_render.visible[cells].astype(bool)]] |= VISIBILITY_SAR
    flags[idx[sim.optical_render.visible[cells].astype(bool)]] |= VISIBILITY_OPTICAL
    n_cols, n_rows = sim.sar.image_size
    pc = np.clip(np.floor(sim.sar_render.col[cells]).astype(np.int64), 0, n_cols - 1)
    pr = np.clip(np.floor(sim.sar_render.row[cells]).astype(np.int64), 0, n_rows - 1)
    flags[idx[sim.sar_render.layover[pr, pc].astype(bool)]] |= VISIBILITY_LAYOVER
    flags = flags.reshape(scene.dsm.shape)
    flags[(scene.dsm - scene.terrain) >= ROOF_MIN_M] |= VISIBILITY_ROOF
    flags[_inner_mask(scene, sim.inner_en)] |= VISIBILITY_INNER
    return flags


def geometry_figures(sim: Simulation, samples=None) -> dict:
    """The figures of the geometry report (angles in degrees, parallaxes in px per m)."""
    from ..geodesy import enu_basis, geodetic_to_ecef

    ce, cn = 0.5 * (sim.inner_en[0] + sim.inner_en[1]), 0.5 * (sim.inner_en[2] + sim.inner_en[3])
    lon, lat = (float(v) for v in sim.to_lonlat(ce, cn))
    h = float(np.median(sim.scene.terrain))
    p = np.array(geodetic_to_ecef(lon, lat, h))
    t_az, _ = sim.sar.geo2rdr(lon, lat, h)
    sar_pos, _, _ = sim.sar.orbit.interpolate(np.atleast_1d(t_az))
    _, row = sim.camera.project(lon, lat, h)
    opt_pos = sim.camera.position(sim.camera.line_time(row))
    los_s, los_o = _los(p, sar_pos[0]), _los(p, np.asarray(opt_pos))
    east, north, up = (np.asarray(v) for v in enu_basis(lon, lat))

    def az_inc(v):
        return (math.degrees(math.atan2(v @ east, v @ north)) % 360.0,
                math.degrees(math.acos(np.clip(v @ up, -1.0, 1.0))))

    sar_az, sar_inc = az_inc(los_s)
    opt_az, opt_inc = az_inc(los_o)
    intersection = math.degrees(math.acos(np.clip(los_s @ los_o, -1.0, 1.0)))
    c0, r0 = sim.sar.project(lon, lat, h)
    c1, r1 = sim.sar.project(lon, lat, h + 1.0)
    sar_par = float(np.hypot(c1 - c0, r1 - r0))
    o0 = np.array(sim.camera.project(lon, lat, h))
    o1 = np.array(sim.camera.project(lon, lat, h + 1.0))
    opt_par = float(np.hypot(*(o1 - o0)))
    # along the epipolar curves: fix a pixel in one image, move the height, watch the other image
    lo_a, la_a = sim.sar.localise(c0, r0, h)
    lo_b, la_b = sim.sar.localise(c0, r0, h + 1.0)
    e_opt = float(np.hypot(*(np.array(sim.camera.project(lo_b, la_b, h + 1.0))
                             - np.array(sim.camera.project(lo_a, la_a, h)))))
    lo_a, la_a = sim.camera.localise(o0[0], o0[1], h)
    lo_b, la_b = sim.camera.localise(o0[0], o0[1], h + 1.0)
    e_sar = float(np.hypot(*(np.array(sim.sar.project(lo_b, la_b, h + 1.0))
                             - np.array(sim.sar.project(lo_a, la_a, h)))))
    figures = {
        "sar_incidence_deg": sar_inc, "sar_look_azimuth_deg": sar_az,
        "optical_incidence_deg": opt_inc, "optical_look_azimuth_deg": opt_az,
        "optical_off_nadir_deg": float(sim.params.optical_off_nadir_deg),
        "sar_heading_deg": sim.sar.heading_deg(),
        "intersection_angle_deg": intersection,
        "sar_parallax_px_per_m": sar_par, "optical_parallax_px_per_m": opt_par,
        "epipolar_parallax_optical_px_per_m": e_opt, "epipolar_parallax_sar_px_per_m": e_sar,
        "height_precision_m_for_0.5px_optical": 0.5 / e_opt if e_opt > 0 else math.inf,
        "height_precision_m_for_0.5px_sar": 0.5 / e_sar if e_sar > 0 else math.inf,
        "sar_image_size": list(sim.sar.image_size), "optical_image_size": list(sim.camera.image_size),
        "optical_rpc_check_max_px": sim.optical_fit.check.stats()["max_px"],
        "optical_holes_px": sim.optical_render.holes,
        "render_model_error_px": max(sim.sar_render.model_error_px, sim.optical_render.model_error_px),
    }
    flags = sim.visibility if sim.visibility is not None else (
        visibility_flags(sim, samples) if samples is not None else None)
    if flags is not None:
        flags = flags.ravel()
        inner = (flags & VISIBILITY_INNER) > 0
        sar_vis = (flags & VISIBILITY_SAR) > 0
        opt_vis = (flags & VISIBILITY_OPTICAL) > 0
        lay = (flags & VISIBILITY_LAYOVER) > 0
        joint = sar_vis & ~lay & opt_vis
        figures.update({
            "sar_shadow_fraction": float(1.0 - sar_vis[inner].mean()),
            "sar_layover_fraction": float(lay[inner].mean()),
            "optical_occluded_fraction": float(1.0 - opt_vis[inner].mean()),
            "joint_visibility_fraction": float(joint[inner].mean()),
        })
    return figures


# -- writing -------------------------------------------------------------------------------
def write_simulation(sim: Simulation, folder, progress: Progress | None = None) -> dict[str, Path]:
    """Write the sample-scene folder (atomically: all files appear at the end, or none)."""
    from ..io.las import write_las
    from ..io.outputs import atomic_folder
    from ..io.raster import write_geotiff
    from ..rpc.io import write_rpc_vrt
    from ..sar.generic import write_generic_json
    from ..sar.sicd_writer import write_sicd
    from . import report as sim_report

    progress = ensure_progress(progress)
    scene = sim.scene
    t = time.perf_counter()
    paths = {}
    with atomic_folder(folder) as work:
        def out(name):
            paths[name] = Path(folder) / name
            return work / name

        write_geotiff(out("sar.tif"), sim.sar_amplitude.astype(np.float32), nodata=None,
                      metadata={"SARSTEREO_CONTENT": "simulated SAR amplitude, slant range image geometry",
                                "SARSTEREO_METADATA": "sar.json"})
        write_generic_json(sim.sar, out("sar.json"))
        # the same image and geometry as a SICD (RGZERO): rows are range, columns azimuth (sar.tif transposed)
        sim.figures["sicd"] = write_sicd(sim.sar, sim.sar_amplitude, out("sar_sicd.xml"), out("sar_sicd.tif"),
                                         scp_height=float(np.median(scene.dsm)))
        if sim.sar_rpc is not None:  # the SAR image with its RPC, ready for GDAL, QGIS and the plugin's dock
            write_rpc_vrt(out("sar.tif"), sim.sar_rpc, out("sar_rpc.vrt"),
                          metadata={"SARSTEREO_RPC": sim.sar_rpc.source})
        progress(0.2)
        check_cancelled(progress)
        write_geotiff(out("optical.tif"), sim.optical_render.image, rpc=sim.optical_rpc_delivered,
                      metadata={"SARSTEREO_CONTENT": "simulated panchromatic pushbroom image, 11-bit counts",
                                "SARSTEREO_RPC": "delivered RPC with injected bias"})
        write_rpc_vrt(out("optical.tif"), sim.optical_rpc_true, out("optical_true.vrt"))
        write_geotiff(out("truth_dsm.tif"), scene.dsm.astype(np.float32), geotransform=scene.geotransform,
                      crs=f"EPSG:{scene.epsg}", metadata={"VERTICAL_DATUM": "WGS84 ellipsoid"})
        if sim.visibility is not None:
            write_geotiff(out("visibility.tif"), sim.visibility, geotransform=scene.geotransform,
                          crs=f"EPSG:{scene.epsg}", nodata=None,
                          metadata={"SARSTEREO_CONTENT": "visibility flags of the truth DSM's cells: 1 seen by "
                                    "the SAR, 2 seen by the optical camera, 4 SAR layover, 8 roof (3 m or more "
                                    "above the terrain), 16 inside the imaged area"})
        write_geotiff(out("dem.tif"), sim.dem["height"], geotransform=sim.dem["geotransform"],
                      crs="EPSG:4326+5773", nodata=-9999.0,
                      metadata={"VERTICAL_DATUM": "EGM96 geoid (as SRTM)",
                                "SARSTEREO_CONTENT": "SRTM-like DEM: 1 arc-second, smoothed, 2 m noise"})
        progress(0.4)
        lid = sim.lidar
        write_las(out("reference.las"), lid["e"], lid["n"], lid["z"], f"EPSG:{scene.epsg}",
                  classification=lid["classification"])
        progress(0.6)
        _write_tiepoints_csv(sim, out("tiepoints.csv"))
        _write_tiepoints_csv(sim, out("tiepoints_sicd.csv"), sicd=True)
        truth = truth_document(sim)
        out("truth.json").write_text(json.dumps(truth, indent=1), encoding="utf-8")
        sim_report.write_quicklooks(sim, work, paths, folder)
        check_cancelled(progress)
        sim_report.geometry_report(sim).write(out("report.html"))
        progress(1.0)
        check_cancelled(progress)  # the last moment a cancel is honoured: the folder is not filled yet
    sim.timings["writing"] = time.perf_counter() - t
    return paths


def _write_tiepoints_csv(sim: Simulation, path: Path, sicd: bool = False) -> None:
    """The measured tie points; ``sicd``: their SAR pixels in sar_sicd.tif's grid (sar.tif's transposed)."""
    lines = ["id,ref_col,ref_row,tgt_col,tgt_row,h,lon,lat"]
    for p in sim.tie_points:
        ref_col, ref_row = (p["sar_row"], p["sar_col"]) if sicd else (p["sar_col"], p["sar_row"])
        lines.append(f"{p['id']},{ref_col:.4f},{ref_row:.4f},{p['measured_opt_col']:.4f},"
                     f"{p['measured_opt_row']:.4f},{p['h']:.3f},{p['lon']:.9f},{p['lat']:.9f}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def truth_document(sim: Simulation) -> dict:
    """The content of truth.json."""
    params = asdict(sim.params)
    cam = sim.camera
    return {
        "format": "sarstereo-simulation-truth", "version": 1,
        "parameters": params, "seed": sim.params.seed,
        "scene": {"epsg": sim.scene.epsg, "geotransform": list(sim.scene.geotransform),
                  "shape": list(sim.scene.shape), "imaged_area_en": list(sim.inner_en),
                  "description": sim.scene.description, "n_buildings": len(sim.scene.buildings),
                  "heights": "WGS84 ellipsoidal (truth_dsm.tif); dem.tif holds EGM96 geoid heights"},
        "bias": {"col_px": sim.params.bias_col_px, "row_px": sim.params.bias_row_px,
                 "meaning": "delivered optical RPC projection minus true projection, pixels"},
        "sar": {"metadata": "sar.json", "image_size": list(sim.sar.image_size), "look_side": sim.sar.look_side,
                "sicd": {"metadata": "sar_sicd.xml", "raster": "sar_sicd.tif", "grid": "RGZERO",
                         "tie_points": "tiepoints_sicd.csv",
                         "pixels": "sar.tif transposed: SICD rows are range samples, columns azimuth lines, so "
                                   "GDAL (col, row) of sar_sicd.tif is (row, col) of sar.tif"},
                "pass": sim.params.sar_pass, "pixel_m": sim.params.sar_pixel_m, "looks": sim.params.sar_looks,
                "despeckled": sim.params.sar_despeckle, "radiometry": sim.params.sar_radiometry,
                "point_scatterers": int(sim.sar_render.point_scatterers.shape[0])},
        "optical": {
            "image_size": list(cam.image_size), "gsd_m": sim.params.optical_gsd_m,
            "off_nadir_deg": sim.params.optical_off_nadir_deg, "azimuth_deg": sim.params.optical_azimuth_deg,
            "camera": {"position_coeffs": cam.position_coeffs.tolist(), "pointing": cam.pointing.tolist(),
                       "attitude_coeffs": cam.attitude_coeffs.tolist(), "t0_s": cam.t0_s,
                       "line_interval_s": cam.line_interval_s, "focal_px": cam.focal_px,
                       "col_centre": cam.col_centre, "epoch": cam.epoch},
            "true_rpc": sim.optical_rpc_true.to_gdal_metadata(),
            "rpc_fit_check_rms_px": [sim.optical_fit.check.stats()["rms_col_px"],
                                     sim.optical_fit.check.stats()["rms_row_px"]],
        },
        "sun": {"azimuth_deg": sim.params.sun_azimuth_deg, "elevation_deg": sim.params.sun_elevation_deg},
        "geometry": sim.figures,
        "tie_points": [{k: p[k] for k in ("id", "lon", "lat", "h", "sar_col", "sar_row", "opt_col", "opt_row",
                                          "blunder")} for p in sim.tie_points],
        "reference_cloud": {"file": "reference.las", "points": int(sim.lidar["e"].size),
                            "bounds_en": list(sim.lidar["bounds"]), "noise_m": 0.05},
        "dem": {"file": "dem.tif", "vertical_datum": "EGM96", "geoid_undulation_m": sim.dem["undulation_m"],
                "noise_m": sim.dem["noise_m"]},
        "timings_s": sim.timings,
    }


def camera_from_truth(doc: dict):
    """Rebuild the rigorous pushbroom camera from truth.json (for tests and the epipolar check)."""
    from .pushbroom import PushbroomCamera

    c = doc["optical"]["camera"]
    w, h = doc["optical"]["image_size"]
    return PushbroomCamera(position_coeffs=np.array(c["position_coeffs"]), pointing=np.array(c["pointing"]),
                           attitude_coeffs=np.array(c["attitude_coeffs"]), t0_s=c["t0_s"],
                           line_interval_s=c["line_interval_s"], focal_px=c["focal_px"], col_centre=c["col_centre"],
                           n_cols=w, n_rows=h, epoch=c["epoch"])
