"""A target image with exactly known heights: the reference's own texture draped on a known surface.

:func:`drape_target` renders what the target sensor (its real RPC) would see if the ground were a given
surface (a :class:`core.io.dem.Dem`, ellipsoidal) textured with the reference image: every target pixel's
line of sight meets the surface (``localise_on_dem``), the ground point is projected into the reference
(its real RPC) and the reference is sampled there (bicubic).  Matching the reference against that target
must then give, at every reference pixel, the height where the reference's line of sight meets the same
surface: a truth for the height sweep with real RPCs and real texture, independent of the matcher.

The line-of-sight intersections are computed exactly on a lattice every ``lattice`` target pixels and
interpolated bilinearly in between; the interpolation error (reference pixels) is measured against the
exact chain on random pixels and returned.  Occlusions are not modelled: use a surface smooth enough that
the target sees all of it (slopes well below the target's incidence complement).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from osgeo import gdal

from ..errors import InputError, NoOverlapError

__all__ = ["DrapedTarget", "drape_target"]

gdal.UseExceptions()


@dataclass
class DrapedTarget:
    """The rendered target: its file, its window in the real target image, the lattice's interpolation error."""

    path: Path
    window: tuple[int, int, int, int]  # (col_off, row_off, width, height) in the full target image
    interpolation_error_px: float


def _sight_on_surface(target, reference, cols, rows, dem):
    lon, lat, h = target.localise_on_dem(cols, rows, dem, on_failure="nan")
    ok = np.isfinite(lon) & np.isfinite(lat) & np.isfinite(h)
    rc = np.full(cols.shape, np.nan)
    rr = np.full(cols.shape, np.nan)
    if ok.any():
        rc[ok], rr[ok] = reference.project(lon[ok], lat[ok], h[ok])
    return rc, rr


def drape_target(reference_path: str, target_rpc_md: dict, target_size: tuple[int, int], dem, window,
                 out_path: str, lattice: int = 4, margin: int = 24, n_check: int = 300, seed: int = 0) -> DrapedTarget:
    """Render the target window that sees the reference window on the surface ``dem`` (see the module).

    Args:
        reference_path: raster with an RPC (its band 1 is the texture).
        target_rpc_md: the target's RPC (GDAL's RPC metadata) and ``target_size`` (cols, rows) its image.
        dem: the surface (:class:`core.io.dem.Dem`, ellipsoidal heights).
        window: (col_off, row_off, width, height) of the reference to cover.
        out_path: the float32 GeoTIFF to write (the target's RPC shifted to the rendered window; NaN where the
            line of sight leaves the surface or the reference).
    """
    import cv2

    from ..rpc.model import Rpc

    ds = gdal.Open(str(reference_path))
    reference = Rpc.from_gdal_metadata(ds.GetMetadata("RPC"))
    target = Rpc.from_gdal_metadata(target_rpc_md)
    c0, r0, w, h = (int(v) for v in window)
    lo, hi = dem.height_range
    cc = np.array([c0, c0 + w, c0, c0 + w], float)
    rr = np.array([r0, r0, r0 + h, r0 + h], float)
    tcs, trs = [], []
    for height in (lo, hi):
        lon, lat = reference.localise(cc, rr, np.full(4, height))
        tc, tr = target.project(lon, lat, np.full(4, height))
        tcs.append(tc)
        trs.append(tr)
    tcs, trs = np.concatenate(tcs), np.concatenate(trs)
    tw, th = target_size
    x0 = max(0, int(math.floor(tcs.min())) - margin)
    y0 = max(0, int(math.floor(trs.min())) - margin)
    x1 = min(int(tw), int(math.ceil(tcs.max())) + margin)
    y1 = min(int(th), int(math.ceil(trs.max())) + margin)
    if x1 <= x0 or y1 <= y0:
        raise NoOverlapError("The reference window does not project into the target image.")
    cols, rows = x1 - x0, y1 - y0
    g = max(1, int(lattice))
    nj, ni = -(-cols // g) + 1, -(-rows // g) + 1
    jj, ii = np.meshgrid(np.arange(nj) * g, np.arange(ni) * g)
    # lattice node (i, j) at the centre of crop pixel (i g, j g): full-image coordinates + 0.5
    rc, rr_ = _sight_on_surface(target, reference, (x0 + jj + 0.5).ravel(), (y0 + ii + 0.5).ravel(), dem)
    rc, rr_ = rc.reshape(ni, nj), rr_.reshape(ni, nj)
    # bilinear interpolation of the lattice onto every crop pixel
    v = np.arange(rows) / g
    u = np.arange(cols) / g
    a = np.minimum(v.astype(int), ni - 2)[:, None]
    b = np.minimum(u.astype(int), nj - 2)[None, :]
    t = (v[:, None] - a)
    s = (u[None, :] - b)

    def interp(n):
        return ((1 - t) * ((1 - s) * n[a, b] + s * n[a, b + 1]) + t * ((1 - s) * n[a + 1, b] + s * n[a + 1, b + 1]))

    map_c, map_r = interp(rc), interp(rr_)
    rng = np.random.default_rng(seed)
    pj = rng.integers(0, cols, n_check)
    pi = rng.integers(0, rows, n_check)
    ec, er = _sight_on_surface(target, reference, x0 + pj + 0.5, y0 + pi + 0.5, dem)
    miss = np.hypot(map_c[pi, pj] - ec, map_r[pi, pj] - er)
    error = float(np.nanmax(miss)) if np.isfinite(miss).any() else math.nan
    texture = ds.GetRasterBand(1).ReadAsArray().astype(np.float32)
    if texture.ndim != 2:
        raise InputError(f"{reference_path} band 1 is not an image.")
    img = cv2.remap(texture, (map_c - 0.5).astype(np.float32), (map_r - 0.5).astype(np.float32), cv2.INTER_CUBIC,
                    borderMode=cv2.BORDER_CONSTANT, borderValue=float("nan"))
    img[~(np.isfinite(map_c) & np.isfinite(map_r))] = np.nan
    crop = target.copy(samp_off=target.samp_off - x0, line_off=target.line_off - y0, image_size=(cols, rows))
    out = gdal.GetDriverByName("GTiff").Create(str(out_path), cols, rows, 1, gdal.GDT_Float32)
    out.SetMetadata(crop.to_gdal_metadata(), "RPC")
    band = out.GetRasterBand(1)
    band.SetNoDataValue(float("nan"))
    band.WriteArray(img)
    out = None
    return DrapedTarget(Path(out_path), (x0, y0, cols, rows), error)
