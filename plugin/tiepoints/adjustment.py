"""The tie-point tool's block adjustment: its settings, the last result and what the table shows of it.

No Qt here: :class:`AdjustmentState` takes the tool's points and the pair's models, runs
``core.adjustment.adjust`` (heights: a point's own ``h``, else the DEM, else the constant height) and answers
the per-point questions of the table and the status line.  The controller owns one and redraws after it.
"""

from __future__ import annotations

import math

import numpy as np

from ...core.adjustment import TiePoints, adjust
from ...core.errors import SarStereoError

__all__ = ["AdjustmentState", "DEFAULT_MODEL"]

#: the correction the tool starts with
DEFAULT_MODEL = "shift"


class AdjustmentState:
    """The adjustment's inputs besides the points (model, DEM, constant height) and its last outcome."""

    def __init__(self, model: str = DEFAULT_MODEL):
        self.model = model
        self.dem = None
        self.dem_source = ""
        self.height: float | None = None
        self.result = None
        self.error = ""

    def run(self, points, source_rpc, target_rpc):
        """Adjust with these points (``store.TiePoint``); returns the corrected target model, or None (no points,
        or the adjustment refused: ``error`` says why)."""
        self.result = None
        self.error = ""
        if not points:
            return None
        tie_points = TiePoints(np.array([str(p.id) for p in points], dtype=object),
                               [p.ref_col for p in points], [p.ref_row for p in points],
                               [p.tgt_col for p in points], [p.tgt_row for p in points],
                               [p.h for p in points], [p.enabled for p in points])
        try:
            self.result = adjust(source_rpc, target_rpc, tie_points, model=self.model, dem=self.dem,
                                 height=self.height)
        except SarStereoError as err:
            self.error = str(err)
            return None
        return self.result.corrected_model

    def summary(self, n_points: int) -> dict:
        """What the table's summary shows: model, RMS (px), used, rejected ids, bias at the centre (px)."""
        r = self.result
        if r is None:
            return {"model": self.model, "error": self.error, "n": n_points}
        stats = r.stats()
        bias = r.bias_at_centre()
        sources = [str(s) for s in r.height_sources[r.tie_points.enabled]]
        return {"model": self.model, "error": "", "n": n_points, "rms_px": stats["rms"],
                "n_used": r.n_used, "rejected": [str(i) for i in r.tie_points.ids[r.rejected]],
                "bias_col_px": bias[0], "bias_row_px": bias[1], "sigma0_px": r.sigma0_px,
                "description": r.correction.describe(), "notes": list(r.notes),
                "heights": {key: sources.count(key) for key in ("tie point", "DEM", "constant")
                            if key in sources}}

    def height_used(self, point_id: int) -> tuple[float, str]:
        """(height, source) the adjustment took for a point: source "tie point" (its own h), "DEM" or
        "constant"; (NaN, "") without an adjustment."""
        k = self._index(point_id)
        if k is None:
            return math.nan, ""
        return float(self.result.heights[k]), str(self.result.height_sources[k])

    def residuals(self, point_id: int, enabled: bool | None) -> tuple[float, float, float, str]:
        """(res col, res row, length (px, target image), state) of a point (``enabled``: its flag, None: no such
        point); NaN without an adjustment."""
        k = self._index(point_id) if enabled is not None else None
        if k is None:
            return math.nan, math.nan, math.nan, "off" if enabled is False else ""
        r = self.result
        state = "rejected" if r.rejected[k] else ("used" if r.used[k] else "off")
        return float(r.dcol[k]), float(r.drow[k]), float(r.norm[k]), state

    def _index(self, point_id: int) -> int | None:
        if self.result is None:
            return None
        k = np.nonzero(self.result.tie_points.ids == str(point_id))[0]
        return int(k[0]) if k.size else None
