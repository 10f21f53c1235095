"""Pictures of a point cloud run: the DSM (coloured heights over a hillshade, colour bar, scale bar) and an
oblique view of the points; optionally the error against a truth DSM."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..io.outputs import atomic_output

__all__ = ["hillshade", "point_cloud_figure"]


def hillshade(z: np.ndarray, resolution: float, azimuth_deg: float = 315.0, altitude_deg: float = 45.0) -> np.ndarray:
    """Lambertian hillshade (0..1) of a height grid (NaN stays NaN), light from ``azimuth_deg`` (clockwise from
    north) at ``altitude_deg``."""
    filled = np.where(np.isfinite(z), z, np.nanmedian(z) if np.isfinite(z).any() else 0.0)
    gy, gx = np.gradient(filled, resolution)
    slope = np.arctan(np.hypot(gx, gy))
    aspect = np.arctan2(-gx, gy)
    az, alt = math.radians(azimuth_deg), math.radians(altitude_deg)
    shade = np.sin(alt) * np.cos(slope) + np.cos(alt) * np.sin(slope) * np.cos(az - aspect)
    shade = np.clip(shade, 0.0, 1.0)
    shade[~np.isfinite(z)] = np.nan
    return shade


def _scale_bar(ax, width_m: float, resolution: float, cols: int, rows: int):
    nice = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000]
    length = max(v for v in nice if v <= max(width_m / 4, 1))
    px = length / resolution
    x0, y0 = cols * 0.05, rows * 0.94
    ax.plot([x0, x0 + px], [y0, y0], color="black", lw=4, solid_capstyle="butt")
    ax.plot([x0, x0 + px], [y0, y0], color="white", lw=2, solid_capstyle="butt")
    ax.text(x0 + px / 2, y0 - rows * 0.02, f"{length:g} m", ha="center", va="bottom", fontsize=9,
            bbox={"facecolor": "white", "alpha": 0.7, "edgecolor": "none", "pad": 1})


def point_cloud_figure(dsm_path: str | os.PathLike, out_path: str | os.PathLike, las_path=None, title: str = "",
                       truth_dsm=None, reference_image: np.ndarray | None = None, max_points: int = 60_000,
                       vmin: float | None = None, vmax: float | None = None) -> Path:
    """Write a PNG: [reference image,] the DSM, [the error against ``truth_dsm`` (a GeoTIFF on any grid in the
    same CRS, read with GDAL at the DSM's cells),] [an oblique view of the LAS points]."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from osgeo import gdal

    ds = gdal.Open(str(dsm_path))
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray().astype(np.float64)
    nodata = band.GetNoDataValue()
    if nodata is not None:
        z[z == nodata] = np.nan
    gt = ds.GetGeoTransform()
    res = abs(gt[1])
    rows, cols = z.shape
    lo = vmin if vmin is not None else float(np.nanpercentile(z, 1))
    hi = vmax if vmax is not None else float(np.nanpercentile(z, 99))
    panels = ["dsm"]
    if reference_image is not None:
        panels.insert(0, "reference")
    err = None
    if truth_dsm is not None:
        warped = gdal.Warp("", str(truth_dsm), format="MEM", outputBounds=(gt[0], gt[3] + rows * gt[5],
                                                                             gt[0] + cols * gt[1], gt[3]),
                           width=cols, height=rows, resampleAlg="bilinear", dstSRS=ds.GetProjection())
        t = warped.GetRasterBand(1).ReadAsArray().astype(np.float64)
        tnd = warped.GetRasterBand(1).GetNoDataValue()
        if tnd is not None:
            t[t == tnd] = np.nan
        err = z - t
        panels.append("error")
    if las_path is not None:
        panels.append("points")
    fig = plt.figure(figsize=(5.2 * len(panels), 5.4))
    for k, kind in enumerate(panels):
        if kind == "points":
            ax = fig.add_subplot(1, len(panels), k + 1, projection="3d")
            import laspy

            las = laspy.read(str(las_path))
            x, y, zz = np.asarray(las.x), np.asarray(las.y), np.asarray(las.z)
            if x.size > max_points:
                pick = np.random.default_rng(0).choice(x.size, max_points, replace=False)
                x, y, zz = x[pick], y[pick], zz[pick]
            ax.scatter(x - x.min(), y - y.min(), zz, c=np.clip(zz, lo, hi), cmap="terrain", s=0.3, linewidths=0,
                       vmin=lo, vmax=hi)
            ax.view_init(elev=35, azim=-60)
            ax.set_xlabel("E (m)")
            ax.set_ylabel("N (m)")
            ax.set_zlabel("h (m)")
            ax.set_title(f"LAS points ({las.header.point_count:,} in all; {x.size:,} shown)", fontsize=10)
            continue
        ax = fig.add_subplot(1, len(panels), k + 1)
        if kind == "reference":
            ref = np.asarray(reference_image, np.float64)
            a, b = np.nanpercentile(ref, [2, 98])
            ax.imshow(np.clip((ref - a) / max(b - a, 1e-9), 0, 1), cmap="gray", interpolation="nearest")
            ax.set_title("reference image (matched grid)", fontsize=10)
        elif kind == "dsm":
            shade = hillshade(z, res)
            ax.imshow(np.where(np.isfinite(shade), shade, 1.0), cmap="gray", vmin=0, vmax=1, interpolation="nearest")
            im = ax.imshow(z, cmap="terrain", vmin=lo, vmax=hi, alpha=0.65, interpolation="nearest")
            fig.colorbar(im, ax=ax, fraction=0.046, pad=0.03, label="height (m, ellipsoidal)")
            _scale_bar(ax, cols * res, res, cols, rows)
            filled = np.isfinite(z).mean()
            ax.set_title(f"DSM, {res:g} m cells, {100 * filled:.1f} % with points", fontsize=10)
        else:
            im = ax.imshow(err, cmap="RdBu_r", vmin=-5, vmax=5, interpolation="nearest")
            fig.colorbar(im, ax=ax, fraction=0.046, pad=0.03, label="DSM - truth (m)")
            e = np.abs(err[np.isfinite(err)])
            med = float(np.median(e)) if e.size else math.nan
            ax.set_title(f"error vs truth: median |dz| {med:.2f} m", fontsize=10)
            _scale_bar(ax, cols * res, res, cols, rows)
        ax.set_xticks([])
        ax.set_yticks([])
    if title:
        fig.suptitle(title, fontsize=12)
    fig.tight_layout()
    with atomic_output(out_path) as tmp:
        fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)
    return Path(out_path)
