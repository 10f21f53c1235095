"""What the tie-point tool draws of its points: one mark per point and image (its state, its residual's tip).

:func:`point_marks` turns the points and the adjustment's result into the marks of
:class:`.canvas_items.TiePointsItem`, given the functions that carry pixels onto each canvas; it draws nothing
itself, so it can be checked without a map canvas.
"""

from __future__ import annotations

import math

from qgis.core import QgsPointXY

from ..epipolar.map_tool import Role
from .canvas_items import PointMark

__all__ = ["point_marks"]


def point_marks(points, result, to_canvas, selected=None) -> dict:
    """``{Role.SOURCE: [PointMark...], Role.TARGET: [...]}``.

    Args:
        points: the tool's points (``store.TiePoint``).
        result: the adjustment's result (``core.adjustment.AdjustmentResult``) or None.
        to_canvas: ``to_canvas(role, cols, rows) -> (xs, ys)``: pixels of that role's image to its canvas
            (NaN where it cannot).
        selected: the selected point's id (its mark is ringed).

    A point's state: ``off`` (switched off), ``unadjusted`` (no result), else ``used`` or ``rejected``; a used or
    rejected point's tip is where its residual (not exaggerated) moves it, the canvas item exaggerates it.
    """
    marks = {Role.SOURCE: [], Role.TARGET: []}
    if not points:
        return marks
    r = result
    k_of = {str(i): k for k, i in enumerate(r.tie_points.ids)} if r is not None else {}
    at = [k_of.get(str(p.id)) for p in points]
    ref_x, ref_y = to_canvas(Role.SOURCE, [p.ref_col for p in points], [p.ref_row for p in points])
    tgt_x, tgt_y = to_canvas(Role.TARGET, [p.tgt_col for p in points], [p.tgt_row for p in points])
    tips = {Role.SOURCE: (None, None), Role.TARGET: (None, None)}
    if r is not None:
        tips[Role.TARGET] = to_canvas(Role.TARGET, [p.tgt_col + r.dcol[j] for p, j in zip(points, at)],
                                      [p.tgt_row + r.drow[j] for p, j in zip(points, at)])
        tips[Role.SOURCE] = to_canvas(Role.SOURCE, [p.ref_col + r.ref_dcol[j] for p, j in zip(points, at)],
                                      [p.ref_row + r.ref_drow[j] for p, j in zip(points, at)])
    for k, (p, j) in enumerate(zip(points, at)):
        state = "off" if not p.enabled else "unadjusted"
        length = {Role.SOURCE: math.nan, Role.TARGET: math.nan}
        if r is not None:
            state = "rejected" if r.rejected[j] else ("used" if r.used[j] else "off")
            length = {Role.TARGET: float(r.norm[j]), Role.SOURCE: float(math.hypot(r.ref_dcol[j], r.ref_drow[j]))}
        for role, (xs, ys) in ((Role.SOURCE, (ref_x, ref_y)), (Role.TARGET, (tgt_x, tgt_y))):
            if not (math.isfinite(xs[k]) and math.isfinite(ys[k])):
                continue
            tip = None
            tx, ty = tips[role]
            if state in ("used", "rejected") and tx is not None and math.isfinite(tx[k]) and math.isfinite(ty[k]):
                tip = QgsPointXY(float(tx[k]), float(ty[k]))
            marks[role].append(PointMark(QgsPointXY(float(xs[k]), float(ys[k])), str(p.id), state, tip,
                                         length[role], selected=p.id == selected))
    return marks
