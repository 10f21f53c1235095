"""The HTML report of epipolar curves: straightness of each, conjugacy of one (paper-style figures)."""

from __future__ import annotations

from ..plots import HAVE_MATPLOTLIB, epipolar_conjugacy_figure, epipolar_straightness_figure
from ..report import Report
from .curves import EpipolarCurves, conjugacy, straightness

__all__ = ["epipolar_report"]


def epipolar_report(source, target, curves: EpipolarCurves, ids, index: int, h_min: float, h_max: float,
                    h_step: float, title: str, subtitle: str = "") -> Report:
    """Tables for every curve and the paper's two figures for curve ``index``."""
    rep = Report(title, subtitle=subtitle or None)
    rows = []
    for i, ident in enumerate(ids):
        if curves.problems[i]:
            rows.append([str(ident), curves.src_col[i], curves.src_row[i], curves.problems[i], None, None, None,
                         None])
            continue
        st = straightness(curves.col[i], curves.row[i])
        rows.append([str(ident), curves.src_col[i], curves.src_row[i], "", st["length_px"], st["lin_rms_px"],
                     st["lin_max_px"], st["quad_max_px"]])
    rep.add_table(["point", "source col", "source row", "problem", "length (px)", "linear fit RMS (px)",
                   "linear fit max (px)", "quadratic fit max (px)"], rows,
                  caption=f"Straightness of the curves (heights {h_min:g}..{h_max:g} m every {h_step:g} m)")
    st = straightness(curves.col[index], curves.row[index])
    cj = conjugacy(source, target, float(curves.src_col[index]), float(curves.src_row[index]), h_min, h_max, h_step)
    rep.add_heading(f"Point {ids[index]}")
    rep.add_key_values({
        "curve length (px)": st["length_px"],
        "largest distance from the chord (px)": st["sagitta_px"],
        "linear fit: RMS / max residual (px)": f"{st['lin_rms_px']:.3g} / {st['lin_max_px']:.3g}",
        "quadratic fit: max residual (px)": st["quad_max_px"],
        "conjugacy: q1, q2 at heights (m)": f"{cj['h1']:g}, {cj['h2']:g}",
        "back curves' distance from the point (px)": ", ".join(f"{d:.2g}" for d in cj["distance_to_p_px"]),
        "back curves: largest difference across them (px)": cj["max_col_difference_px"],
        "back curves: largest difference of slopes": cj["max_slope_difference"],
    }, caption="Straightness and conjugacy (paper: curvature below one pixel; back curves within one pixel, "
               "slopes within 0.1 %)")
    if HAVE_MATPLOTLIB:
        rep.add_png(epipolar_straightness_figure(curves.heights, st["lin_residuals_px"], st["quad_residuals_px"]),
                    caption="Residuals of linear and quadratic fits to the curve, against height")
        rep.add_png(epipolar_conjugacy_figure(cj["along_px"], cj["col_difference_px"], cj["slope_difference"]),
                    caption="The curves back in the source image from q1 and q2: their difference and the "
                            "difference of their gradients")
    else:
        rep.add_paragraph("The figures need matplotlib, which this Python lacks.", kind="note")
    return rep
