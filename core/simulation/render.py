"""Render the SAR and optical images of a scene (forward projection of surface samples).

The DSM is turned into surface samples: one per DSM cell (horizontal and sloped
surfaces, normal from the DSM gradient) and vertical wall samples wherever
neighbouring cells differ in height.  Each sample is projected into the image
through a local polynomial approximation of the rigorous sensor model
(:class:`.localpoly.LocalPolynomial`, checked to about a thousandth of a pixel)
and splatted bilinearly:

* SAR: power ``sigma0(local incidence, material, albedo) * area``; shadow by a
  sweep along ground range within each azimuth line (a sample is hidden when a
  sample nearer the sensor lies above its line of sight); layover and
  foreshortening come from the projection itself; walls facing the sensor add a
  double-bounce return at their foot; multiplicative speckle (gamma, L looks)
  and a noise floor.  That is the ``"basic"`` radiometry.  The ``"vhr"`` one (:class:`SarRadiometry`) is
  closer to a VHR product (TerraSAR-X spotlight, Umbra, Capella): per-class texture (the backscatter of each
  sample is scaled by a unit-mean gamma variate of the class's order, so that distributed clutter is
  K-distributed, Oliver & Quegan 2004, ch. 11), coherent point scatterers on roofs (furniture: chimneys, vents,
  air conditioners) and on the facades facing the sensor (window corners, balconies), double-bounce lines at
  the wall-ground corners as coherent returns (Franceschetti et al. 2002; Auer et al. 2010), and a complex image
  formation: each look is circular Gaussian speckle plus the coherent scatterers, band-limited by a Hamming
  weighted spectrum (an oversampled impulse response with sidelobes, so that speckle is correlated between
  neighbouring pixels as in a real product), the looks' intensities averaged.  Layover brightening comes from
  the projection in both.
* Optical: z-buffer (the nearest surface wins), Lambertian shading from the sun
  with cast shadows (a z-buffer seen from the sun), a non-linear mapping of the
  shared albedo, sensor noise; 11-bit counts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..progress import Progress, check_cancelled, ensure_progress
from . import _kernels
from .localpoly import LocalPolynomial
from .scene import MATERIALS, Scene

__all__ = ["RADIOMETRIES", "SarRadiometry", "Samples", "impulse_response", "render_optical", "render_sar",
           "surface_samples"]


@dataclass
class Samples:
    """Surface samples (1-D arrays of equal length), coordinates in the scene's UTM frame."""

    e: np.ndarray
    n: np.ndarray
    h: np.ndarray
    normal: np.ndarray  # (3, k) unit normals, east/north/up components
    albedo: np.ndarray
    material: np.ndarray
    area: np.ndarray  # m^2
    wall: np.ndarray  # bool
    cell: np.ndarray  # index of the DSM cell (flattened) a sample belongs to; -1 for walls
    foot_h: np.ndarray  # walls: height of the wall's foot; others: h

    @property
    def size(self) -> int:
        return int(self.e.size)


def surface_samples(scene: Scene, wall_step_m: float = 0.5, min_step_m: float = 0.4) -> Samples:
    """Cell and wall samples of a scene's DSM (arrays allocated once, walls after the cells)."""
    dsm = scene.dsm
    res = scene.res
    rows, cols = dsm.shape
    n_cells = dsm.size
    # walls between east-west and north-south neighbours whose heights differ
    walls = []
    for axis in (1, 0):
        a = dsm[:, :-1] if axis == 1 else dsm[:-1, :]
        b = dsm[:, 1:] if axis == 1 else dsm[1:, :]
        diff = b - a
        ii, jj = np.nonzero(np.abs(diff) > min_step_m)
        low = np.minimum(a[ii, jj], b[ii, jj])
        high = np.maximum(a[ii, jj], b[ii, jj])
        counts = np.maximum(np.ceil((high - low) / wall_step_m).astype(np.int64), 1)
        walls.append((axis, ii, jj, diff[ii, jj] < 0, low, high, counts))
    n_walls = int(sum(int(w[-1].sum()) for w in walls))
    total = n_cells + n_walls
    out = Samples(e=np.empty(total), n=np.empty(total), h=np.empty(total), normal=np.empty((3, total), np.float32),
                  albedo=np.empty(total, np.float32), material=np.empty(total, np.uint8),
                  area=np.empty(total, np.float32), wall=np.zeros(total, bool), cell=np.full(total, -1, np.int64),
                  foot_h=np.empty(total))
    # cells: normals from the DSM gradient, ignoring steps (walls are separate samples)
    gy, gx = np.gradient(dsm, res)  # gy: d/d(row) (southwards), gx: d/d(col) (eastwards)
    step_x = np.abs(np.diff(dsm, axis=1)) > min_step_m
    step_y = np.abs(np.diff(dsm, axis=0)) > min_step_m
    gx[:, 1:][step_x] = 0.0
    gx[:, :-1][step_x] = 0.0
    gy[1:, :][step_y] = 0.0
    gy[:-1, :][step_y] = 0.0
    norm = np.sqrt(1.0 + gx * gx + gy * gy)
    c = slice(0, n_cells)
    out.normal[0, c] = (-gx / norm).ravel()
    out.normal[1, c] = (gy / norm).ravel()  # d/dnorth = -d/d(row)
    out.normal[2, c] = (1.0 / norm).ravel()
    ee = scene.x0 + (np.arange(cols) + 0.5) * res
    nn = scene.y0 - (np.arange(rows) + 0.5) * res
    out.e[c] = np.tile(ee, rows)
    out.n[c] = np.repeat(nn, cols)
    out.h[c] = dsm.ravel()
    out.foot_h[c] = out.h[c]
    out.albedo[c] = scene.albedo.ravel()
    out.material[c] = scene.material.ravel()
    out.area[c] = res * res
    out.cell[c] = np.arange(n_cells)
    start = n_cells
    alb, mat = scene.albedo.ravel(), scene.material.ravel()
    for axis, ii, jj, lower_after, low, high, counts in walls:
        k_total = int(counts.sum())
        if k_total == 0:
            continue
        w = slice(start, start + k_total)
        rep = np.repeat(np.arange(ii.size), counts)
        k = np.arange(k_total) - np.repeat(np.cumsum(counts) - counts, counts)
        dz = (high - low)[rep] / counts[rep]
        out.h[w] = low[rep] + (k + 0.5) * dz
        out.foot_h[w] = low[rep]
        out.area[w] = res * dz
        out.wall[w] = True
        lower = lower_after[rep]
        if axis == 1:  # on the boundary between column j and j + 1; normal towards the lower cell
            out.e[w] = scene.x0 + (jj[rep] + 1.0) * res
            out.n[w] = scene.y0 - (ii[rep] + 0.5) * res
            out.normal[0, w] = np.where(lower, 1.0, -1.0)
            out.normal[1, w] = 0.0
            high_cell = np.where(lower, ii[rep] * cols + jj[rep], ii[rep] * cols + jj[rep] + 1)
        else:  # between row i and i + 1 (row i + 1 is south)
            out.e[w] = scene.x0 + (jj[rep] + 0.5) * res
            out.n[w] = scene.y0 - (ii[rep] + 1.0) * res
            out.normal[0, w] = 0.0
            out.normal[1, w] = np.where(lower, -1.0, 1.0)
            high_cell = np.where(lower, ii[rep] * cols + jj[rep], (ii[rep] + 1) * cols + jj[rep])
        out.normal[2, w] = 0.0
        out.albedo[w] = alb[high_cell]
        out.material[w] = mat[high_cell]
        start += k_total
    return out


def _sensor_polynomial(model, scene: Scene, to_lonlat, extra=None, degree=3):
    """LocalPolynomial of (col, row[, extra...]) over the scene's box."""
    rows, cols = scene.shape
    bounds = (scene.x0, scene.x0 + cols * scene.res, scene.y0 - rows * scene.res, scene.y0,
              float(np.min(scene.dsm)) - 1.0, float(np.max(scene.dsm)) + 1.0)

    def func(e, n, h):
        lon, lat = to_lonlat(e, n)
        col, row = model.project(lon, lat, h)
        out = [col, row]
        if extra is not None:
            out += list(extra(lon, lat, h))
        return out

    return LocalPolynomial(func, bounds, degree=degree)


def _chunks(n, size=2_000_000):
    for start in range(0, n, size):
        yield slice(start, min(n, start + size))


@dataclass
class SarRender:
    """The rendered SAR image and what the renderer knows about every sample."""

    intensity: np.ndarray  # noise-free mean intensity (no speckle), float64
    amplitude: np.ndarray  # speckled amplitude, float32
    visible: np.ndarray  # per sample: not in shadow
    layover: np.ndarray  # per pixel: samples from different heights (> layover_m apart)
    col: np.ndarray
    row: np.ndarray
    model_error_px: float
    radiometry: str = "basic"
    point_scatterers: np.ndarray | None = None  # (k, 4): easting, northing, height, RCS of the coherent points


def _sar_backscatter(samples: Samples, look: np.ndarray) -> np.ndarray:
    """sigma0 of each sample for a unit vector ``look`` (east, north, up) pointing to the sensor."""
    cos_loc = np.clip(look @ samples.normal, 0.0, 1.0)
    tau = samples.albedo
    m = samples.material
    base = np.empty(samples.size)
    # a non-linear relation to the optical albedo: rough bright fields, dark roads, roofs inverted
    base[:] = 0.25 + 0.35 * (1.0 - tau) ** 2
    base[m == MATERIALS["road"]] = 0.03
    roof = (m == MATERIALS["roof"]) | (m == MATERIALS["gable"])
    base[roof] = 0.08 + 0.9 * (1.0 - tau[roof]) ** 3
    tree = m == MATERIALS["tree"]
    base[tree] = 0.45 + 0.1 * np.sin(37.0 * samples.e[tree] + 11.0 * samples.n[tree])
    sigma = base * cos_loc ** 1.2
    sigma[samples.wall] = 0.35 * cos_loc[samples.wall] ** 2
    return sigma


@dataclass(frozen=True)
class SarRadiometry:
    """How the SAR image's grey values are made (see the module's docstring); ``basic()`` and ``vhr()``.

    Texture orders are the shape of a unit-mean gamma variate per sample (``inf``: no texture); point scatterers
    have a log-normal radar cross section (median ``*_rcs_m2``, log-sigma ``rcs_log_sigma``) and a uniform phase.
    """

    name: str = "basic"
    texture_order: tuple = ()  # ((material name, order), ...); walls under "wall"
    furniture_per_m2: float = 0.0  # roof point scatterers per m^2 of visible roof
    furniture_rcs_m2: float = 0.0
    furniture_height_m: tuple = (0.3, 1.5)  # above the roof, uniform
    facade_scatterers_per_m2: float = 0.0  # per m^2 of facade facing the sensor
    facade_rcs_m2: float = 0.0
    rcs_log_sigma: float = 0.7
    coherent_double_bounce: bool = False
    oversampling: float = 1.0  # pixel spacing / resolution: the spectrum fills 1 / oversampling of the band
    hamming: float = 1.0  # generalised Hamming weighting of the spectrum a + (1 - a) cos: 0.54 Hamming; 1: none

    @classmethod
    def basic(cls) -> SarRadiometry:
        return cls()

    @classmethod
    def vhr(cls) -> SarRadiometry:
        return cls(name="vhr", texture_order=(("ground", 8.0), ("road", 30.0), ("roof", 2.5), ("gable", 3.0),
                                              ("tree", 1.2), ("wall", 1.5)),
                   furniture_per_m2=0.05, furniture_rcs_m2=3.0, facade_scatterers_per_m2=0.04, facade_rcs_m2=2.0,
                   coherent_double_bounce=True, oversampling=1.2, hamming=0.54)

    @property
    def complex_formation(self) -> bool:
        return self.oversampling > 1.0 or self.hamming < 1.0 or self.coherent_double_bounce


#: the radiometries of ``sarstereo:simulatescene`` (SAR_RADIOMETRY)
RADIOMETRIES = {"basic": SarRadiometry.basic, "vhr": SarRadiometry.vhr}


def impulse_response(shape: tuple[int, int], oversampling: float, hamming: float) -> np.ndarray:
    """The spectral weighting (complex128 FFT layout) of a SAR image of ``shape``: unit energy.

    Separable: each axis keeps the frequencies below ``0.5 / oversampling`` cycles per pixel, weighted by
    ``hamming + (1 - hamming) * cos(2 pi f / B)`` with ``B = 1 / oversampling`` (0.54: Hamming's window, 1: no
    weighting); scaled so that the
    mean of ``|W|^2`` over all frequencies is 1 (the impulse response has unit energy: a distributed
    scene's mean intensity is kept).
    """
    axes = []
    for n in shape:
        f = np.fft.fftfreq(n)
        band = 1.0 / oversampling
        w = np.where(np.abs(f) <= band / 2, hamming + (1.0 - hamming) * np.cos(2 * np.pi * f / band), 0.0)
        w /= np.sqrt(np.mean(w * w))
        axes.append(w)
    return np.outer(axes[0], axes[1]).astype(np.complex128)


def _texture(samples: Samples, radiometry: SarRadiometry, rng) -> np.ndarray:
    orders = dict(radiometry.texture_order)
    tex = np.ones(samples.size)
    for name, order in orders.items():
        if not np.isfinite(order):
            continue
        mask = samples.wall if name == "wall" else (samples.material == MATERIALS[name]) & ~samples.wall
        k = int(mask.sum())
        if k:
            tex[mask] = rng.gamma(shape=order, scale=1.0 / order, size=k)
    return tex


def _point_scatterers(samples: Samples, visible, look, radiometry: SarRadiometry, rng):
    """(e, n, h, rcs) of the roof and facade point scatterers (drawn per sample by its area)."""
    out = []
    roof = ((samples.material == MATERIALS["roof"]) | (samples.material == MATERIALS["gable"])) & ~samples.wall
    facing = samples.wall & (look @ samples.normal > 0)
    for mask, density, rcs, lift in ((roof & visible, radiometry.furniture_per_m2, radiometry.furniture_rcs_m2,
                                      radiometry.furniture_height_m),
                                     (facing & visible, radiometry.facade_scatterers_per_m2, radiometry.facade_rcs_m2,
                                      (0.0, 0.0))):
        if density <= 0 or not mask.any():
            continue
        idx = np.nonzero(mask)[0]
        keep = idx[rng.random(idx.size) < density * samples.area[idx]]
        h = samples.h[keep] + rng.uniform(lift[0], lift[1], keep.size)
        sigma = rcs * np.exp(radiometry.rcs_log_sigma * rng.standard_normal(keep.size))
        out.append((samples.e[keep], samples.n[keep], h, sigma))
    if not out:
        return (np.empty(0),) * 4
    return tuple(np.concatenate(a) for a in zip(*out))


def _complex_image(intensity, coherent, looks, radiometry: SarRadiometry, rng):
    """Mean intensity and the looks' averaged intensity of distributed ``intensity`` plus ``coherent`` amplitude.

    Each look: ``sqrt(intensity) g + coherent`` with ``g`` unit circular Gaussian (1 when ``looks`` <= 0),
    filtered by :func:`impulse_response` on an image padded by 16 pixels (no wrap-around).
    """
    pad = 16
    shape = (intensity.shape[0] + 2 * pad, intensity.shape[1] + 2 * pad)
    core = (slice(pad, pad + intensity.shape[0]), slice(pad, pad + intensity.shape[1]))
    w = impulse_response(shape, radiometry.oversampling, radiometry.hamming)
    big_i = np.zeros(shape)
    big_i[core] = intensity
    big_c = np.zeros(shape, np.complex128)
    big_c[core] = coherent
    h = np.fft.ifft2(w)
    kernel = np.fft.fft2(np.abs(h) ** 2)  # expected intensity of filtered speckle: |h|^2 convolved with intensity
    coherent_f = np.fft.ifft2(np.fft.fft2(big_c) * w)
    mean = np.real(np.fft.ifft2(np.fft.fft2(big_i) * kernel)) + np.abs(coherent_f) ** 2
    n_looks = max(int(round(looks)), 1) if looks and looks > 0 else 0
    if n_looks == 0:
        field = np.fft.ifft2(np.fft.fft2(np.sqrt(big_i) + big_c) * w)
        observed = np.abs(field) ** 2
    else:
        observed = np.zeros(shape)
        amp = np.sqrt(big_i / 2.0)
        for _ in range(n_looks):
            g = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
            observed += np.abs(np.fft.ifft2(np.fft.fft2(amp * g + big_c) * w)) ** 2
        observed /= n_looks
    return np.maximum(mean[core], 0.0), observed[core]


def render_sar(scene: Scene, samples: Samples, geometry, to_lonlat, looks: float = 1.0, seed: int = 0,
               double_bounce: float = 6.0, layover_m: float = 3.0, noise_floor: float = 0.004,
               radiometry: SarRadiometry | str = "basic", progress: Progress | None = None) -> SarRender:
    """Render the SAR image of ``scene`` in ``geometry`` (a SarGeometry).

    Args:
        to_lonlat: callable (easting, northing) -> (lon, lat) for the scene's CRS.
        looks: equivalent number of looks of the speckle (<= 0: no speckle).
        double_bounce: strength of the wall-ground double bounce relative to a wall's own return.
        radiometry: a :class:`SarRadiometry` or the name of one (``RADIOMETRIES``); ``"basic"`` renders as
            the simulator always has (the same images for the same seed); ``"vhr"`` rounds ``looks`` to whole
            looks (>= 1).
    """
    if isinstance(radiometry, str):
        if radiometry not in RADIOMETRIES:
            raise InputError(f"Unknown SAR radiometry {radiometry!r}.", f"Use one of {', '.join(RADIOMETRIES)}.")
        radiometry = RADIOMETRIES[radiometry]()
    progress = ensure_progress(progress)
    n_cols, n_rows = geometry.image_size
    rows, cols = scene.shape
    lon_c, lat_c = to_lonlat(*scene.centre_en)
    h_c = float(np.median(scene.terrain))
    # look vector (towards the sensor) at the scene centre, in east/north/up
    t_az, _ = geometry.geo2rdr(lon_c, lat_c, h_c)
    sat, _, _ = geometry.orbit.interpolate(np.atleast_1d(t_az))
    from ..geodesy import enu_basis, geodetic_to_ecef

    target = np.array(geodetic_to_ecef(lon_c, lat_c, h_c))
    los = sat[0] - target
    los /= np.linalg.norm(los)
    e_, n_, u_ = (np.asarray(v) for v in enu_basis(lon_c, lat_c))
    look = np.array([los @ e_, los @ n_, los @ u_])
    horizontal_away = -look[:2] / np.linalg.norm(look[:2])  # ground-range direction, away from the sensor
    tan_e = look[2] / np.linalg.norm(look[:2])  # tangent of the elevation angle of the sensor
    poly = _sensor_polynomial(geometry, scene, to_lonlat)
    progress(0.1)
    col = np.empty(samples.size)
    row = np.empty(samples.size)
    for sl in _chunks(samples.size):
        check_cancelled(progress)
        c, r = poly(samples.e[sl], samples.n[sl], samples.h[sl])
        col[sl], row[sl] = c, r
    progress(0.4)
    # shadow: within each azimuth line, sweep outwards in ground range
    d = (samples.e - scene.x0) * horizontal_away[0] + (samples.n - scene.y0) * horizontal_away[1]
    w = samples.h + d * tan_e  # constant along a line of sight
    az_bin = np.floor(row).astype(np.int64)
    d_span = float(np.ptp(d)) + 1.0
    order = np.argsort((az_bin - az_bin.min()).astype(np.float64) * d_span + (d - d.min()), kind="stable")
    w_sorted = w[order]
    bins_sorted = az_bin[order]
    big = 1e6
    key = bins_sorted.astype(np.float64) * big + w_sorted
    running = np.maximum.accumulate(key)
    prev = np.empty_like(running)
    prev[0] = -np.inf
    prev[1:] = running[:-1]
    same_bin = np.empty(order.size, bool)
    same_bin[0] = False
    same_bin[1:] = bins_sorted[1:] == bins_sorted[:-1]
    shadowed_sorted = same_bin & (prev - bins_sorted * big > w_sorted + 0.05)
    visible = np.ones(samples.size, bool)
    visible[order[shadowed_sorted]] = False
    progress(0.6)
    check_cancelled(progress)
    sigma = _sar_backscatter(samples, look) * samples.area * visible
    vhr_rng = np.random.default_rng([seed, 0x5A4])  # its own stream: the basic images stay as they were
    if radiometry.texture_order:
        sigma = sigma * _texture(samples, radiometry, vhr_rng)
    intensity = np.zeros((n_rows, n_cols))
    _kernels.splat_bilinear(col, row, sigma, intensity)
    coherent_re = np.zeros((n_rows, n_cols))
    coherent_im = np.zeros((n_rows, n_cols))

    def add_coherent(c, r, rcs):
        phase = vhr_rng.uniform(0.0, 2 * np.pi, rcs.size)
        amp = np.sqrt(rcs)
        _kernels.splat_bilinear(c, r, amp * np.cos(phase), coherent_re)
        _kernels.splat_bilinear(c, r, amp * np.sin(phase), coherent_im)

    # double bounce: walls facing the sensor return at the range of their foot
    facing = samples.wall & visible & (look @ samples.normal > 0)
    if facing.any():
        fe, fn, fh = samples.e[facing], samples.n[facing], samples.foot_h[facing]
        fc, fr = poly(fe, fn, fh)
        strength = double_bounce * 0.35 * (look @ samples.normal[:, facing]) * samples.area[facing]
        if radiometry.coherent_double_bounce:
            add_coherent(fc, fr, strength)
        else:
            _kernels.splat_bilinear(fc, fr, strength, intensity)
    pe, pn, ph, prcs = _point_scatterers(samples, visible, look, radiometry, vhr_rng)
    if prcs.size:
        pc, pr = poly(pe, pn, ph)
        add_coherent(pc, pr, prcs)
    progress(0.75)
    hmin = np.full((n_rows, n_cols), np.inf)
    hmax = np.full((n_rows, n_cols), -np.inf)
    vis = visible & ~samples.wall
    _kernels.minmax_per_pixel(col[vis], row[vis], samples.h[vis], hmin, hmax)
    layover = (hmax - hmin) > layover_m
    mean = float(np.mean(intensity[intensity > 0])) if np.any(intensity > 0) else 1.0
    intensity = intensity + noise_floor * mean
    rng = np.random.default_rng(seed)
    if radiometry.complex_formation:
        intensity, observed = _complex_image(intensity, coherent_re + 1j * coherent_im, looks, radiometry, rng)
        amplitude = np.sqrt(observed).astype(np.float32)
    else:
        intensity = intensity + coherent_re ** 2 + coherent_im ** 2
        if looks and looks > 0:
            speckle = rng.gamma(shape=looks, scale=1.0 / looks, size=intensity.shape)
        else:
            speckle = 1.0
        amplitude = np.sqrt(intensity * speckle).astype(np.float32)
    progress(1.0)
    return SarRender(intensity=intensity, amplitude=amplitude, visible=visible, layover=layover, col=col, row=row,
                     model_error_px=float(np.max(poly.max_error[:2])), radiometry=radiometry.name,
                     point_scatterers=np.column_stack([pe, pn, ph, prcs]))


@dataclass
class OpticalRender:
    image: np.ndarray  # uint16 counts
    radiance: np.ndarray  # noise-free, float
    visible: np.ndarray  # per sample: the nearest surface in its pixel
    holes: int
    model_error_px: float


def render_optical(scene: Scene, samples: Samples, camera, to_lonlat, sun_azimuth_deg: float = 150.0,
                   sun_elevation_deg: float = 55.0, seed: int = 0, depth_tol_m: float = 0.6,
                   noise_dn: float = 4.0, progress: Progress | None = None) -> OpticalRender:
    """Render the pushbroom image of ``scene`` with hidden surfaces removed and sun shading."""
    from ..geodesy import geodetic_to_ecef

    progress = ensure_progress(progress)
    n_cols, n_rows = camera.image_size

    def depth(lon, lat, h):
        col, row = camera.project(lon, lat, h)
        pos = camera.position(camera.line_time(row))
        xyz = np.stack(geodetic_to_ecef(lon, lat, h), -1)
        return [np.linalg.norm(xyz - pos, axis=-1)]

    poly = _sensor_polynomial(camera, scene, to_lonlat, extra=depth)
    progress(0.1)
    col = np.empty(samples.size)
    row = np.empty(samples.size)
    dist = np.empty(samples.size)
    for sl in _chunks(samples.size):
        check_cancelled(progress)
        c, r, z = poly(samples.e[sl], samples.n[sl], samples.h[sl])
        col[sl], row[sl], dist[sl] = c, r, z
    progress(0.4)
    zbuf = np.full((n_rows, n_cols), np.inf)
    _kernels.zbuffer_min(col, row, dist, zbuf)
    # sun: direction towards the sun (east, north, up) and a z-buffer seen from it
    az, el = np.radians(sun_azimuth_deg), np.radians(sun_elevation_deg)
    sun = np.array([np.cos(el) * np.sin(az), np.cos(el) * np.cos(az), np.sin(el)])
    a1 = np.cross(sun, [0.0, 0.0, 1.0])
    a1 /= np.linalg.norm(a1)
    a2 = np.cross(sun, a1)
    p = np.stack([samples.e - scene.x0, samples.n - scene.y0, samples.h])
    su, sv, sd = a1 @ p, a2 @ p, -(sun @ p)
    cell = scene.res * 0.7
    u0, v0 = su.min(), sv.min()
    gu, gv = (su - u0) / cell, (sv - v0) / cell
    sun_buf = np.full((int(gv.max()) + 2, int(gu.max()) + 2), np.inf)
    _kernels.zbuffer_min(gu, gv, sd, sun_buf)
    lit = sd <= sun_buf[np.floor(gv).astype(np.int64), np.floor(gu).astype(np.int64)] + 0.8
    progress(0.6)
    check_cancelled(progress)
    tau = samples.albedo
    m = samples.material
    reflect = 0.08 + 0.75 * tau ** 1.6
    reflect[m == MATERIALS["road"]] = 0.10 + 0.2 * tau[m == MATERIALS["road"]]
    reflect[m == MATERIALS["tree"]] = 0.07 + 0.1 * tau[m == MATERIALS["tree"]]
    shade = 0.18 + 0.82 * np.clip(sun @ samples.normal, 0.0, 1.0) * lit
    radiance_s = reflect * shade
    out_sum = np.zeros((n_rows, n_cols))
    out_w = np.zeros((n_rows, n_cols))
    visible = np.zeros(samples.size, np.uint8)
    _kernels.splat_visible(col, row, dist, radiance_s, zbuf, depth_tol_m, out_sum, out_w, visible)
    progress(0.8)
    with np.errstate(invalid="ignore", divide="ignore"):
        radiance = out_sum / out_w
    holes = ~(out_w > 1e-6)
    n_holes = int(holes.sum())
    if n_holes:
        import cv2

        filled = np.where(holes, 0.0, radiance).astype(np.float32)
        radiance = cv2.inpaint(filled, holes.astype(np.uint8), 3, cv2.INPAINT_TELEA).astype(np.float64)
    rng = np.random.default_rng(seed + 1)
    counts = radiance * 2200.0 + rng.normal(0.0, noise_dn, radiance.shape)
    image = np.clip(np.round(counts), 0, 2047).astype(np.uint16)
    progress(1.0)
    return OpticalRender(image=image, radiance=radiance, visible=visible.astype(bool), holes=n_holes,
                         model_error_px=float(np.max(poly.max_error[:2])))
