"""The HTML report of a block adjustment: the paper's two tables, the per-point table, a residual picture."""

from __future__ import annotations

import numpy as np

from ..plots import HAVE_MATPLOTLIB, tie_point_residual_figure
from ..report import Report
from .block import AdjustmentResult

__all__ = ["adjustment_report"]


def adjustment_report(result: AdjustmentResult, title: str, subtitle: str = "", info: dict | None = None,
                      ref_name: str = "reference (SAR)", tgt_name: str = "target (optical)",
                      refit: dict | None = None) -> Report:
    """Build the report.

    Args:
        info: extra key/value lines (input files, heights, ...).
        refit: for a drift/affine correction, the check-grid statistics of the refitted RPC.
    """
    rep = Report(title, subtitle=subtitle or None)
    bias_c, bias_r = result.bias_at_centre()
    summary = dict(info or {})
    summary.update({
        "Correction model": result.correction.describe(),
        "Bias of the target model at the image centre (px, its projection minus the true position)":
            f"{bias_c:+.3f} (columns), {bias_r:+.3f} (rows)",
        "Tie points": f"{len(result.tie_points)} ({int(result.tie_points.enabled.sum())} enabled, "
                      f"{result.n_used} used, {result.n_rejected} rejected)",
        "Rejection threshold (px)": f"{result.threshold_px:.3f} (residual length)",
        "A-posteriori sigma (px)": result.sigma0_px,
        "Iterations": result.iterations,
        "Heights": ", ".join(f"{n} from {s}" for s, n in zip(*np.unique(result.height_sources, return_counts=True))),
    })
    if result.height_sigma is not None:
        moved = result.heights - result.height_prior
        summary["Heights estimated"] = (
            "; ".join(f"{src}: sigma {sg:g} m" for src, sg in sorted(
                {str(s_): float(g) for s_, g in zip(result.height_sources, result.height_sigma)
                 if np.isfinite(g)}.items()))
            + f"; moved by up to {np.nanmax(np.abs(moved)):.2f} m (median {np.nanmedian(np.abs(moved)):.2f} m)")
    if result.split is not None:
        sp = result.split
        summary["Bias across the epipolar curves (px; what the tie points alone determine)"] = \
            f"{sp['across_px']:+.3f} ± {sp['across_std_px']:.3f}"
        summary["Bias along the epipolar curves (px; rests on the points' heights)"] = \
            f"{sp['along_px']:+.3f} ± {sp['along_std_px']:.3f} ({sp['along_m']:+.2f} m of height; " \
            f"{sp['px_per_m']:.2f} px per metre of height error)"
    if refit is not None:
        summary["Refitted RPC: check grid max (px)"] = refit["max_px"]
    rep.add_key_values(summary, caption="Block adjustment")
    rows = [[name, value, std] for name, value, std in result.parameters_table()]
    rep.add_table(["coefficient", "value", "standard deviation"], rows,
                  caption="Coefficients of the correction dx = m0 + m1 x + m2 y, dy = n0 + n1 x + n2 y "
                          "(px; x, y: target column and row)")
    # the paper's table "Block adjustment results" (it gives metres; px here too)
    tgt_px, tgt_m = result.stats("target"), result.stats("target", metres=True)
    ref_px, ref_m = result.stats("reference"), result.stats("reference", metres=True)
    rows = [
        [tgt_name, bias_c, bias_r, tgt_px["std"], tgt_px["mad"], tgt_px["min"], tgt_px["max"], tgt_px["rms"],
         tgt_m["std"], tgt_m["mad"], tgt_m["min"], tgt_m["max"], result.n_used],
        [ref_name, 0.0, 0.0, ref_px["std"], ref_px["mad"], ref_px["min"], ref_px["max"], ref_px["rms"],
         ref_m["std"], ref_m["mad"], ref_m["min"], ref_m["max"], result.n_used],
    ]
    rep.add_table(["sensor", "bias col (px)", "bias row (px)", "STD (px)", "MAD (px)", "min (px)", "max (px)",
                   "RMS (px)", "STD (m)", "MAD (m)", "min (m)", "max (m)", "tie points"], rows,
                  caption="Block adjustment results (paper's table): residual lengths of the used tie points, in "
                          "each image (reference: target pixel -> ground with the corrected model -> reference)")
    if result.check is not None:
        c = result.check
        rows = []
        for which, label in (("before", "original"), ("after", "modified")):
            s_px, s_m = c.stats(which), c.stats(which, metres=True)
            rows.append([label, s_px["mean"], s_px["max"], s_px["rms"], s_m["mean"], s_m["max"], s_m["rms"],
                         s_px["n"]])
        rep.add_table(["target RPC", "mean (px)", "max (px)", "RMSE (px)", "mean (m)", "max (m)", "RMSE (m)",
                       "points"], rows,
                      caption="Residuals of the check points in the reference image (paper eq. BAverify: target "
                              "pixel -> ground at the known height -> reference), before and after")
    tp = result.tie_points
    point_rows = []
    for i in range(len(tp)):
        state = "rejected" if result.rejected[i] else ("used" if result.used[i] else "disabled")
        point_rows.append([str(tp.ids[i]), state, tp.ref_col[i], tp.ref_row[i], tp.tgt_col[i], tp.tgt_row[i],
                           result.heights[i], str(result.height_sources[i]), result.before_dcol[i],
                           result.before_drow[i], result.dcol[i], result.drow[i], result.norm[i]])
    rep.add_table(["id", "state", "ref col", "ref row", "tgt col", "tgt row", "h (m)", "h from", "before col (px)",
                   "before row (px)", "residual col (px)", "residual row (px)", "|residual| (px)"], point_rows,
                  caption="Tie points: observed target pixel minus the projection, before (the original model) and "
                          "after the adjustment")
    for note in result.notes:
        rep.add_paragraph(note, kind="note")
    if HAVE_MATPLOTLIB:
        tgt_size = result.corrected_model.image_size or (float(np.max(tp.tgt_col)), float(np.max(tp.tgt_row)))
        ref_size = result.ref_image_size or (float(np.max(tp.ref_col)), float(np.max(tp.ref_row)))
        sel = tp.enabled
        rep.add_png(tie_point_residual_figure(
            (tp.tgt_col[sel], tp.tgt_row[sel], result.dcol[sel], result.drow[sel], tgt_size),
            (tp.ref_col[sel], tp.ref_row[sel], result.ref_dcol[sel], result.ref_drow[sel], ref_size),
            result.rejected[sel], tp.ids[sel], tgt_name, ref_name),
            caption="Residual vectors of the tie points after the adjustment (exaggerated; red: rejected)")
    else:
        rep.add_paragraph("The residual picture needs matplotlib, which this Python lacks.", kind="note")
    return rep
