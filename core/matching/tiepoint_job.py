"""Automatic tie points of two rasters with RPCs: what ``sarstereo:tiepoints`` runs.

:func:`find_tie_points` reads the reference window (the whole image, a pixel window or the part covering a
lon/lat box), the target window the RPCs predict for it over the heights searched (plus a margin), chooses the
method (``auto``: :func:`.tiepoints.structure_tie_points` when either image is SAR, else
:func:`.tiepoints.feature_tie_points`) and returns the points with a summary; :func:`tie_point_report` draws
them on both images.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, NoOverlapError
from ..io.raster import RasterWindows
from ..progress import SubProgress, check_cancelled, ensure_progress
from ..rpc.fit import whole_pixel_window
from ..sensor import check_height_range, require_overlap, transfer
from .tiepoints import AutoTiePoints, feature_tie_points, given_tie_points, structure_tie_points
from .tiles import is_sar_image, open_rpc, window_from_lonlat

__all__ = ["METHODS", "TiePointJob", "find_tie_points", "tie_point_report"]

#: the methods of :func:`find_tie_points`
METHODS = ("auto", "features", "structure")
#: target pixels added around the predicted target window (the target RPC's bias, the matching window)
TARGET_MARGIN_PX = 64


@dataclass
class TiePointJob:
    """The result of :func:`find_tie_points`: the points and what was read and decided."""

    points: AutoTiePoints
    method: str
    method_note: str
    ref_window: tuple[int, int, int, int]
    tgt_window: tuple[int, int, int, int]
    h_min: float
    h_max: float
    ref_size: tuple[int, int]
    tgt_size: tuple[int, int]
    ref_quicklook: np.ndarray | None = None
    tgt_quicklook: np.ndarray | None = None
    notes: list = field(default_factory=list)
    #: whether each image is SAR (shown in dB in the report's picture)
    sar: tuple[bool, bool] = (False, False)


def _read(path: str, window, role: str) -> np.ndarray:
    """A window (col_off, row_off, width, height) as float32 amplitudes (:class:`core.io.raster.RasterWindows`)."""
    with RasterWindows(path, f"{role} raster") as windows:
        return windows.read(*window).astype(np.float32)


def _clip_window(c0, r0, c1, r1, size) -> tuple[int, int, int, int]:
    w, h = size
    c0, r0 = max(0, int(math.floor(c0))), max(0, int(math.floor(r0)))
    c1, r1 = min(w, int(math.ceil(c1))), min(h, int(math.ceil(r1)))
    return c0, r0, max(0, c1 - c0), max(0, r1 - r0)


def target_window(ref_model, tgt_model, ref_window, h_min: float, h_max: float, tgt_size,
                  margin_px: float = TARGET_MARGIN_PX, n: int = 11) -> tuple[int, int, int, int]:
    """The target window the RPCs predict for a reference window over [h_min, h_max], grown by ``margin_px``
    and clipped to the target image; NoOverlapError where it is empty."""
    c0, r0, w, h = ref_window
    t = np.linspace(0.0, 1.0, n)
    cols = np.concatenate([c0 + w * t, np.full(n, c0 + w), c0 + w * t, np.full(n, c0)])
    rows = np.concatenate([np.full(n, r0), r0 + h * t, np.full(n, r0 + h), r0 + h * t])
    tc, tr = [], []
    for height in (h_min, 0.5 * (h_min + h_max), h_max):
        c, r = transfer(ref_model, tgt_model, cols, rows, np.full(cols.size, height))
        tc.append(c)
        tr.append(r)
    tc, tr = np.concatenate(tc), np.concatenate(tr)
    if not np.isfinite(tc).any():
        raise NoOverlapError("The reference window cannot be carried into the target image at these heights.",
                             "Check that the images overlap and the height range (or DEM).")
    win = _clip_window(np.nanmin(tc) - margin_px, np.nanmin(tr) - margin_px, np.nanmax(tc) + margin_px,
                       np.nanmax(tr) + margin_px, tgt_size)
    if win[2] < 16 or win[3] < 16:
        raise NoOverlapError(f"The reference window {tuple(ref_window)} falls outside the target image over "
                             f"{h_min:g}..{h_max:g} m (predicted target window {win}).",
                             "Choose a window or area of interest both images show.")
    return win


def _quicklook(image: np.ndarray, max_side: int = 900) -> np.ndarray:
    f = max(1, int(math.ceil(max(image.shape) / max_side)))
    rows, cols = image.shape[0] // f * f, image.shape[1] // f * f
    if rows == 0 or cols == 0:
        return image
    return np.nanmean(image[:rows, :cols].reshape(rows // f, f, cols // f, f), axis=(1, 3)) if f > 1 else image


def find_tie_points(reference_path: str, target_path: str, *, h_min: float | None = None,
                    h_max: float | None = None, dem=None, dem_margin: float = 10.0, method: str = "auto",
                    points=None, ids=None, max_points: int = 200, ref_window=None, lonlat_box=None,
                    window_px: int = 121, margin_px: float = 8.0, keep_quicklooks: bool = True,
                    given=None, progress=None) -> TiePointJob:
    """Find tie points between two rasters with RPCs (see the module's text).

    Args:
        h_min, h_max: heights searched (m, ellipsoidal); with a DEM they may be left out (its range
            +- ``dem_margin``).
        dem: a :class:`core.io.dem.Dem`; the structure method searches +- ``dem_margin`` around it and takes
            its heights for the points.
        points, ids: reference pixels (n, 2) whose conjugates are wanted (the structure method; the features
            method cannot take given points and refuses them).
        ref_window: (col_off, row_off, width, height) in reference pixels; lonlat_box: (lon_min, lat_min,
            lon_max, lat_max) instead.
        window_px, margin_px: the structure method's matching window and across-curve search.
        given: tie points measured elsewhere (:class:`core.adjustment.block.TiePoints`): nothing is matched,
            they are checked and passed on (:func:`.tiepoints.given_tie_points`; method ``given``).
    """
    progress = ensure_progress(progress)
    if method not in METHODS:
        raise InputError(f"Unknown tie point method {method!r}.", f"Use one of {', '.join(METHODS)}.")
    ref_model, _, ref_size = open_rpc(reference_path, "reference")
    tgt_model, _, tgt_size = open_rpc(target_path, "target")
    lo = max(ref_model.height_range[0], tgt_model.height_range[0])
    hi = min(ref_model.height_range[1], tgt_model.height_range[1])
    if h_min is None or h_max is None:
        if dem is not None:
            d_lo, d_hi = dem.height_range
            h_min = max(lo, d_lo - dem_margin) if h_min is None else h_min
            h_max = min(hi, d_hi + dem_margin) if h_max is None else h_max
        else:
            h_min = lo if h_min is None else h_min
            h_max = hi if h_max is None else h_max
    h_min, h_max = float(h_min), float(h_max)
    if not h_max > h_min:
        raise InputError(f"The height range {h_min:g}..{h_max:g} m is empty.",
                         "Give HEIGHT_MIN < HEIGHT_MAX, or a DEM inside both RPCs' height ranges.")
    check_height_range(ref_model, h_min, h_max, "reference")
    check_height_range(tgt_model, h_min, h_max, "target")
    require_overlap(ref_model, tgt_model, h_min, h_max, names=("reference", "target"))
    sar = is_sar_image(reference_path), is_sar_image(target_path)
    if given is not None:
        found = given_tie_points(given, ref_model, tgt_model, h_min, h_max)
        win = _clip_window(found.ref_col.min() - 32, found.ref_row.min() - 32, found.ref_col.max() + 32,
                           found.ref_row.max() + 32, ref_size)
        twin = _clip_window(found.tgt_col.min() - 32, found.tgt_row.min() - 32, found.tgt_col.max() + 32,
                            found.tgt_row.max() + 32, tgt_size)
        job = TiePointJob(points=found, method="given", method_note="tie points given: checked, not matched",
                          ref_window=win, tgt_window=twin, h_min=h_min, h_max=h_max, ref_size=tuple(ref_size),
                          tgt_size=tuple(tgt_size), sar=tuple(bool(v) for v in sar))
        if keep_quicklooks:
            job.ref_quicklook = _quicklook(_read(reference_path, win, "reference"))
            job.tgt_quicklook = _quicklook(_read(target_path, twin, "target"))
        progress(1.0)
        return job
    if method == "auto":
        method = "structure" if any(sar) else "features"
        note = (f"METHOD auto: {method} ("
                + ("a SAR image in the pair" if any(sar) else "two optical images") + ")")
    else:
        note = f"METHOD {method}"
    if points is not None and method == "features":
        raise InputError("The features method chooses its own points; given POINTS need the structure method.",
                         "Set METHOD to structure (or auto with a SAR reference), or leave POINTS empty.")
    if lonlat_box is not None:
        window = window_from_lonlat(ref_model, *lonlat_box, h_min, h_max)
    elif ref_window is not None:
        window = whole_pixel_window(ref_window, ref_size)
    else:
        window = (0, 0, ref_size[0], ref_size[1])
    if points is not None:  # the window that holds the given points and their matching windows
        pts = np.asarray(points, np.float64).reshape(-1, 2)
        half = window_px // 2 + 4
        window = _clip_window(pts[:, 0].min() - half, pts[:, 1].min() - half, pts[:, 0].max() + half,
                              pts[:, 1].max() + half, ref_size)
    tgt_win = target_window(ref_model, tgt_model, window, h_min, h_max, tgt_size,
                            margin_px=TARGET_MARGIN_PX + (window_px if method == "structure" else 0))
    check_cancelled(progress)
    ref_img = _read(reference_path, window, "reference")
    tgt_img = _read(target_path, tgt_win, "target")
    progress(0.05)
    sub = SubProgress(progress, 0.05, 0.95)
    if method == "features":
        found = feature_tie_points(ref_img, tgt_img, ref_model, tgt_model, h_min, h_max, ref_offset=window[:2],
                                   tgt_offset=tgt_win[:2], max_points=max_points, progress=sub)
    else:
        found = structure_tie_points(ref_img, tgt_img, ref_model, tgt_model, h_min=h_min, h_max=h_max, dem=dem,
                                     dem_margin=dem_margin, points=points, ids=ids, ref_offset=window[:2],
                                     tgt_offset=tgt_win[:2], ref_size=ref_size, tgt_size=tgt_size,
                                     max_points=max_points, window=window_px, margin_px=margin_px, progress=sub)
    job = TiePointJob(points=found, method=method, method_note=note, ref_window=tuple(window),
                      tgt_window=tuple(tgt_win), h_min=h_min, h_max=h_max, ref_size=tuple(ref_size),
                      tgt_size=tuple(tgt_size), sar=tuple(bool(v) for v in sar))
    if keep_quicklooks:
        job.ref_quicklook, job.tgt_quicklook = _quicklook(ref_img), _quicklook(tgt_img)
    progress(1.0)
    return job


def tie_point_figure(job: TiePointJob, ref_name: str = "reference", tgt_name: str = "target") -> bytes:
    """Both windows side by side with the points (numbered), coloured by their across-curve offset."""
    from ..plots import figure, png_bytes

    pts = job.points
    fig, axes = figure(12.0, 6.0, ncols=2)
    axes = axes[0]
    across = pts.across_px
    fin = across[np.isfinite(across)]
    sigma = pts.summary.get("across_sigma_px", float("nan"))
    lim = abs(float(np.median(fin))) + 3.0 * (sigma if np.isfinite(sigma) else 0.0) if fin.size else 1.0
    lim = max(lim, 0.1)
    for ax, img, win, cols, rows, name, is_sar in (
            (axes[0], job.ref_quicklook, job.ref_window, pts.ref_col, pts.ref_row, ref_name, job.sar[0]),
            (axes[1], job.tgt_quicklook, job.tgt_window, pts.tgt_col, pts.tgt_row, tgt_name, job.sar[1])):
        c0, r0, w, h = win
        if img is not None:
            sar_like = is_sar and np.nanmin(img) >= 0
            shown = np.log10(np.maximum(img, 1e-6)) if sar_like else img
            lo, hi = np.nanpercentile(shown, (1, 99)) if np.isfinite(shown).any() else (0, 1)
            ax.imshow(shown, cmap="gray", vmin=lo, vmax=hi, extent=(c0, c0 + w, r0 + h, r0), interpolation="nearest")
        sc = ax.scatter(cols, rows, c=across, cmap="coolwarm", vmin=-lim, vmax=lim, s=28, edgecolors="k",
                        linewidths=0.5)
        ax.set_xlim(c0, c0 + w)
        ax.set_ylim(r0 + h, r0)
        ax.set_title(f"{name}: {len(pts)} tie points")
        ax.set_xlabel("column (px)")
        ax.set_ylabel("row (px)")
    cb = fig.colorbar(sc, ax=list(axes), shrink=0.8)
    cb.set_label("across-curve offset in the target (px)")
    return png_bytes(fig)


def tie_point_report(job: TiePointJob, title: str, subtitle: str = "", info: dict | None = None,
                     ref_name: str = "reference", tgt_name: str = "target"):
    """An HTML report (:class:`core.report.Report`): what was found, the counts of each step, the picture, the
    table."""
    from ..plots import HAVE_MATPLOTLIB
    from ..report import Report

    pts, s = job.points, job.points.summary
    rep = Report(title, subtitle=subtitle or None)
    kv = dict(info or {})
    model = s.get("across_model", {})
    kv.update({
        "Method": job.method_note,
        "Heights searched (m, ellipsoidal)": f"{job.h_min:.1f} .. {job.h_max:.1f}",
        "Reference window (col_off, row_off, width, height)": str(job.ref_window),
        "Target window read": str(job.tgt_window),
        "Tie points": len(pts),
        "Across-curve offset (px)": f"median {s.get('across_median_px', float('nan')):+.3f}, robust sigma "
                                    f"{s.get('across_sigma_px', float('nan')):.3f}; affine model "
                                    f"{model.get('c0', float('nan')):+.3f} {model.get('c_col', 0.0):+.3f} x "
                                    f"{model.get('c_row', 0.0):+.3f} y (x, y: reference position, centred, "
                                    f"over {model.get('scale', float('nan')):.0f} px)",
    })
    steps = [(k, s[k]) for k in ("features_reference", "features_target", "matches", "inside_height_range",
                                 "candidates", "matched", "distinct", "consistent", "points") if k in s]
    kv.update({f"Step: {k.replace('_', ' ')}": v for k, v in steps})
    if s.get("failures"):
        kv["Candidates without a match"] = ", ".join(f"{n} {why}" for why, n in s["failures"].items())
    if "heights_from" in s:
        kv["Point heights from"] = s["heights_from"]
    rep.add_key_values(kv, caption="Automatic tie points")
    if HAVE_MATPLOTLIB and job.ref_quicklook is not None:
        rep.add_png(tie_point_figure(job, ref_name, tgt_name),
                    caption="The tie points on both windows, coloured by their across-curve offset: a target RPC "
                            "bias shows as one colour everywhere; the spread is the matching's noise")
    rows = [[r["id"], r["ref_col"], r["ref_row"], r["tgt_col"], r["tgt_row"], r["h"], r["score"],
             r["distinctness"], float(pts.across_px[k])] for k, r in enumerate(pts.rows())]
    rep.add_table(["id", "ref col", "ref row", "tgt col", "tgt row", "h (m)", "score", "distinctness",
                   "across (px)"], rows, caption="Tie points (GDAL pixel convention, whole images)")
    return rep
