"""The HTML report of a point cloud accuracy assessment: the paper's two tables (with its Munich and Berlin rows
for comparison), the exclusions, histograms of the distances and a map of the points by their distance."""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from ..plots import HAVE_MATPLOTLIB, colorbar, figure, png_bytes
from ..report import Report
from .types import EXCLUSION_REASONS, AccuracyResult, AccuracyStats

__all__ = ["PAPER_ACCURACY", "PAPER_QUANTILES", "STATISTICS_COLUMNS", "accuracy_report", "distance_histogram_figure",
           "distance_map_figure", "statistics_row", "write_statistics_csv"]

#: the paper's Table "Accuracy assessment of reconstructed point clouds with respect to LiDAR reference"
#: (tab.accuracyPC; TerraSAR-X / WorldView-2, LiDAR of 6 and 6.5 points/m², k = 6): mean, STD, RMSE by X, Y, Z (m)
PAPER_ACCURACY = {
    "Munich": {"mean": (-0.003, 0.025, 0.080), "std": (1.285, 1.350, 2.652), "rmse": (1.285, 1.351, 2.653)},
    "Berlin": {"mean": (0.000, -0.041, 0.273), "std": (1.566, 1.692, 3.091), "rmse": (1.566, 1.693, 3.103)},
}
#: the paper's Table "Accuracy assessment of point clouds after SRTM-based outlier removal" (tab.accuracy_filteredPC):
#: 25/50/75 % quantiles and mean of the Euclidean distance (m) of the original and the filtered (|z - SRTM| > 5 m
#: removed) clouds, and of SRTM itself (italic in the paper)
PAPER_QUANTILES = {
    "Munich": {"original": (0.77, 1.89, 3.58, 2.44), "filtered": (0.67, 1.56, 3.04, 2.12),
               "SRTM": (0.73, 1.64, 3.25, 2.21)},
    "Berlin": {"original": (0.89, 2.01, 3.67, 2.75), "filtered": (0.79, 1.76, 3.22, 2.35),
               "SRTM": (0.86, 1.93, 3.63, 2.65)},
}
#: the paper's "high-accuracy" points: distance below this (m)
GOOD_DISTANCE_M = 1.0
#: at most this many points are drawn on the map (a random, reproducible subsample)
MAP_POINTS = 200_000


#: the statistics of one set of points by name (the Processing algorithm's result names)
STATISTICS_COLUMNS = ("MEAN_X", "MEAN_Y", "MEAN_Z", "STD_X", "STD_Y", "STD_Z", "RMSE_X", "RMSE_Y", "RMSE_Z", "Q25",
                      "Q50", "Q75", "MEAN_DIST", "N_EVALUATED", "N_EXCLUDED")


def statistics_row(s: AccuracyStats) -> dict:
    """The statistics of one set by the names of :data:`STATISTICS_COLUMNS` (m; counts as int)."""
    values = (*s.mean, *s.std, *s.rmse, s.q25, s.q50, s.q75, s.mean_distance)
    row = {name: float(v) for name, v in zip(STATISTICS_COLUMNS, values)}
    row["N_EVALUATED"], row["N_EXCLUDED"] = int(s.n_evaluated), int(s.n_excluded)
    return row


def write_statistics_csv(path: str | os.PathLike, result: AccuracyResult) -> Path:
    """A CSV of the statistics: one row per set (``all``; ``dem_filtered`` with a DEM filter), the columns
    ``set``, :data:`STATISTICS_COLUMNS` and ``EXCLUDED_<code>`` per exclusion reason (:data:`EXCLUSION_REASONS`)."""
    codes = [c for c in EXCLUSION_REASONS if c != 0]
    header = ["set", *STATISTICS_COLUMNS, *(f"EXCLUDED_{c}" for c in codes)]
    sets = [("all", result.before)] + ([("dem_filtered", result.after)] if result.after is not None else [])
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        for name, s in sets:
            row = statistics_row(s)
            writer.writerow([name, *(repr(float(row[c])) if isinstance(row[c], float) else row[c]
                                     for c in STATISTICS_COLUMNS),
                             *(int(s.excluded_by_reason.get(c, 0)) for c in codes)])
    return Path(path)


def _axes_row(label: str, s: AccuracyStats) -> list:
    return [label, *s.mean, *s.std, *s.rmse, s.n_evaluated]


def _quantile_row(label: str, s: AccuracyStats) -> list:
    return [label, s.q25, s.q50, s.q75, s.mean_distance, s.n_evaluated, s.n_excluded]


def accuracy_report(result: AccuracyResult, title: str, subtitle: str = "", info: dict | None = None,
                    reference_name: str = "", paper_rows: bool = True) -> Report:
    """Build the report.

    Args:
        result: the assessment (:func:`core.accuracy.assess.assess`).
        info: extra key/value lines (input files, DEM, CRS, ...), shown first.
        reference_name: the reference's name (e.g. ``"reference.las"``), for the captions.
        paper_rows: add the paper's Munich and Berlin rows to the two tables for comparison.
    """
    rep = Report(title, subtitle=subtitle or None)
    d = result.distances
    before, after = result.before, result.after
    n_points = len(result.cloud)
    ref = f"the reference {reference_name}" if reference_name else "the reference"
    removed = int(np.count_nonzero(~np.asarray(result.keep, bool))) if result.keep is not None else None
    summary = dict(info or {})
    summary.update({
        "Points of the cloud": n_points,
        "Neighbours per plane (k)": d.k,
        "Largest neighbour distance (m)": "none" if d.max_distance is None else f"{d.max_distance:g}",
        "Points evaluated (used in the statistics)": before.n_evaluated,
        "Points excluded": before.n_excluded,
    })
    if result.dem_threshold is not None and removed is not None:
        summary["DEM outlier filter"] = (f"|z - DEM| > {result.dem_threshold:g} m: {removed} points removed, "
                                         f"{after.n_evaluated if after is not None else 0} evaluated after it")
    rep.add_key_values(summary, caption="Point cloud accuracy assessment")
    rep.add_paragraph(
        f"Each point's distance is measured perpendicular to the plane fitted to its k = {d.k} nearest points of "
        f"{ref} (the paper's method, after Mitra 2004) and split into its X, Y and Z components (distance times "
        "the plane's unit normal); signed: positive above the plane. The first table gives the mean, standard "
        "deviation and RMSE of those components, the second the quantiles and the mean of the absolute "
        "(Euclidean) distance, as the paper's two tables do.")

    rows = [_axes_row("this cloud: all evaluated points", before)]
    if after is not None:
        rows.append(_axes_row(f"this cloud: after DEM-based outlier removal (|z - DEM| > "
                              f"{result.dem_threshold:g} m, {removed} points removed)", after))
    if paper_rows:
        for area, v in PAPER_ACCURACY.items():
            rows.append([f"paper: {area} (TerraSAR-X / WorldView-2)", *v["mean"], *v["std"], *v["rmse"], None])
    rep.add_table(["point cloud", "mean X (m)", "mean Y (m)", "mean Z (m)", "STD X (m)", "STD Y (m)", "STD Z (m)",
                   "RMSE X (m)", "RMSE Y (m)", "RMSE Z (m)", "points"], rows,
                  caption=f"Accuracy assessment of reconstructed point clouds with respect to {ref} (the paper's "
                          "table; its Munich and Berlin rows, against LiDAR, for comparison)", decimals=3)

    rows = [_quantile_row("this cloud: original", before)]
    if after is not None:
        rows.append(_quantile_row(f"this cloud: filtered (|z - DEM| > {result.dem_threshold:g} m removed)", after))
    if paper_rows:
        for area, sets in PAPER_QUANTILES.items():
            for name, (q25, q50, q75, mean) in sets.items():
                label = "SRTM itself" if name == "SRTM" else name
                rows.append([f"paper: {area}, {label}", q25, q50, q75, mean, None, None])
    rep.add_table(["point cloud", "25 %-quantile (m)", "50 %-quantile (m)", "75 %-quantile (m)", "mean (m)",
                   "points evaluated", "points excluded"], rows,
                  caption="Absolute distance to the reference planes: quantiles and mean (the paper's table after "
                          "SRTM-based outlier removal, Munich and Berlin for comparison)", decimals=2)

    rows = []
    for code, reason in EXCLUSION_REASONS.items():
        if code == 0:
            row = [reason, before.n_evaluated]
            if after is not None:
                row.append(after.n_evaluated)
        else:
            row = [reason, int(before.excluded_by_reason.get(code, 0))]
            if after is not None:
                row.append(int(after.excluded_by_reason.get(code, 0)))
        rows.append(row)
    rep.add_table(["points", "all", "after the DEM filter"] if after is not None else ["points", "all"], rows,
                  caption="Points used and excluded, by reason")
    for note in result.notes:
        rep.add_paragraph(note, kind="note")

    if not HAVE_MATPLOTLIB:
        rep.add_paragraph("The pictures need matplotlib, which this Python lacks.", kind="note")
        return rep
    used_before = d.used if result.keep is None else (d.reason == 0) | (d.reason == 4)
    sets = [("all evaluated points" if after is None else "before outlier removal",
             np.abs(d.distance[used_before & np.isfinite(d.distance)]), before)]
    if after is not None:
        sets.append(("after outlier removal", np.abs(d.distance[d.used & np.isfinite(d.distance)]), after))
    rep.add_png(distance_histogram_figure(sets),
                caption="Euclidean distances between the points and the reference planes (as the paper's figures "
                        "of Munich and Berlin): 25, 50, 75 % quantiles and the mean marked")
    final = d.used & np.isfinite(d.distance)
    if np.any(final):
        rep.add_png(distance_map_figure(result.cloud.x[final], result.cloud.y[final], np.abs(d.distance[final]),
                                        geographic=result.cloud.crs.is_geographic),
                    caption=f"Plan view of the points {'kept by the DEM filter ' if after is not None else ''}"
                            f"coloured by their distance to the reference (left) and the points closer than "
                            f"{GOOD_DISTANCE_M:g} m (right, green; the others grey), as the paper's map of the "
                            f"points of sub-pixel accuracy"
                            + (f"; a random {MAP_POINTS:,} of the {int(final.sum()):,} points drawn"
                               if final.sum() > MAP_POINTS else ""))
    return rep


def distance_histogram_figure(sets) -> bytes:
    """Histograms of absolute distances (m), one panel per ``(label, values, stats)``, on a common x-range (up to 4
    times the 75 % quantile of the first set, at most its 99.5 % quantile; larger values in the last bin), with the
    25/50/75 % quantiles and the mean marked."""
    first = np.asarray(sets[0][1], np.float64)
    # the bulk, not the tail: up to 4 x the 75 % quantile (at most the 99.5 % one); the rest in the last bin
    top = min(float(np.quantile(first, 0.995)), 4.0 * sets[0][2].q75) if first.size else 1.0
    top = top if math.isfinite(top) and top > 0 else 1.0
    fig, axes = figure(5.5 * len(sets), 4.0, ncols=len(sets))
    bins = np.linspace(0.0, top, 61)
    for ax, (label, values, s) in zip(axes[0], sets):
        values = np.asarray(values, np.float64)
        _, _, bars = ax.hist(np.clip(values, 0.0, top), bins=bins, color="0.55")
        for value, name, style in ((s.q25, "25 %", ":"), (s.q50, "50 %", "-"), (s.q75, "75 %", "--"),
                                   (s.mean_distance, "mean", "-.")):
            if math.isfinite(value):
                ax.axvline(value, color="C3" if name == "mean" else "C0", linestyle=style, linewidth=1.4,
                           label=f"{name}: {value:.2f} m")
        beyond = int(np.count_nonzero(values > top))
        ax.set_xlim(0.0, top)
        ax.set_xlabel("absolute distance to the reference plane (m)")
        if beyond:
            bars[-1].set_color("0.25")
            ax.text(0.98, 0.62, f"{beyond:,} beyond {top:.2f} m\n(in the last bin)", transform=ax.transAxes,
                    ha="right", va="top", fontsize=8, color="0.3")
        ax.set_ylabel("points")
        ax.set_title(f"{label} ({values.size:,} points)")
        ax.legend(fontsize=8, loc="upper right")
    return png_bytes(fig)


def _nice(target: float) -> float:
    power = 10.0 ** math.floor(math.log10(target))
    return max(m for m in (1.0, 2.0, 5.0) if m * power <= target) * power


def distance_map_figure(x, y, distance, geographic: bool = False, good_m: float = GOOD_DISTANCE_M,
                        max_points: int = MAP_POINTS) -> bytes:
    """Plan view of points (left: coloured by their absolute distance, m; right: those below ``good_m`` in green over
    the others in grey), in metres from the lower-left corner, with a scale bar."""
    from matplotlib.figure import Figure
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    x, y, distance = (np.asarray(v, np.float64) for v in (x, y, distance))
    if x.size > max_points:
        pick = np.sort(np.random.default_rng(0).choice(x.size, max_points, replace=False))
        x, y, distance = x[pick], y[pick], distance[pick]
    x0, y0 = float(x.min()), float(y.min())
    if geographic:  # degrees -> local metres (equirectangular about the centre; a picture, not a measurement)
        lat0 = math.radians(float(np.mean(y)))
        ex, ny = (x - x0) * 111_320.0 * math.cos(lat0), (y - y0) * 110_574.0
    else:
        ex, ny = x - x0, y - y0
    width, height = max(float(ex.max()), 1e-6), max(float(ny.max()), 1e-6)
    aspect = height / width
    panel_w = 5.0
    panel_h = panel_w * aspect
    if panel_h > 6.5 or panel_h < 2.5:  # keep the picture's aspect: shrink the other side
        panel_h = float(np.clip(panel_h, 2.5, 6.5))
        panel_w = panel_h / aspect
    # fixed axes of the data's aspect (in inches): the colour bar is exactly as tall as the map
    left, cbar_gap, cbar_w, cbar_label, gap, right, bottom, top = 0.75, 0.12, 0.18, 0.75, 0.75, 0.2, 0.6, 0.4
    fig_w = left + panel_w + cbar_gap + cbar_w + cbar_label + gap + panel_w + right
    fig_h = bottom + panel_h + top
    fig = Figure(figsize=(fig_w, fig_h), dpi=100)
    ax1 = fig.add_axes((left / fig_w, bottom / fig_h, panel_w / fig_w, panel_h / fig_h))
    cax = fig.add_axes(((left + panel_w + cbar_gap) / fig_w, bottom / fig_h, cbar_w / fig_w, panel_h / fig_h))
    ax2 = fig.add_axes(((fig_w - right - panel_w) / fig_w, bottom / fig_h, panel_w / fig_w, panel_h / fig_h))
    size = float(np.clip(40_000.0 / max(x.size, 1), 0.05, 4.0))
    top_d = float(np.quantile(distance, 0.95)) if distance.size else 1.0
    top_d = top_d if top_d > 0 else 1.0
    order = np.argsort(distance)  # the largest on top
    sc = ax1.scatter(ex[order], ny[order], c=distance[order], s=size, cmap="viridis", vmin=0.0, vmax=top_d,
                     linewidths=0, rasterized=True)
    colorbar(fig, sc, ax1, "absolute distance", "m", cax=cax)
    ax1.set_title("distance to the reference (colours up to the 95 % quantile)", fontsize=10)
    good = distance < good_m
    ax2.scatter(ex[~good], ny[~good], s=size, color="0.75", linewidths=0, rasterized=True,
                label=f">= {good_m:g} m ({np.count_nonzero(~good):,})")
    ax2.scatter(ex[good], ny[good], s=size, color="tab:green", linewidths=0, rasterized=True,
                label=f"< {good_m:g} m ({np.count_nonzero(good):,}, {100.0 * good.mean():.1f} %)")
    ax2.set_title(f"points closer than {good_m:g} m to the reference", fontsize=10)
    ax2.legend(loc="upper right", fontsize=8, markerscale=float(np.clip(4.0 / math.sqrt(size), 1.0, 20.0)),
               framealpha=0.9)
    origin = f"{x0:.6f}, {y0:.6f}" if geographic else f"{x0:.1f}, {y0:.1f}"
    length = _nice(0.2 * width)
    for ax in (ax1, ax2):
        ax.set_xlim(-0.02 * width, 1.02 * width)
        ax.set_ylim(-0.02 * height, 1.02 * height)
        ax.set_xlabel(f"east (m, from {origin})" if ax is ax1 else "east (m)")
        ax.set_ylabel("north (m)")
        bar = AnchoredSizeBar(ax.transData, length, f"{length:g} m", "lower left", pad=0.4, borderpad=0.6, sep=3,
                              size_vertical=0.008 * height, color="black", frameon=True)
        bar.patch.set_alpha(0.8)
        ax.add_artist(bar)
    return png_bytes(fig)
