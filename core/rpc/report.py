"""The HTML report of an RPC fit (paper-style table, residual plots)."""

from __future__ import annotations

from ..plots import HAVE_MATPLOTLIB, rpc_residual_figure
from ..report import Report
from .fit import FitReport
from .model import Rpc

__all__ = ["fit_report"]


def fit_report(result: FitReport, rpc: Rpc, title: str, subtitle: str = "",
               info: dict[str, object] | None = None) -> Report:
    """Build the report of an RPC fit.

    Args:
        result: the fit's :class:`FitReport`.
        rpc: the fitted RPC (its offsets and scales are listed).
        info: extra key/value lines (input files, sensor, datum of the heights...).
    """
    rep = Report(title, subtitle=subtitle or None)
    summary = dict(info or {})
    summary.update({
        "RPC order": f"{result.degree} ({result.n_unknowns} coefficients)",
        "Height range (m, ellipsoidal)": f"{result.h_min:.2f} .. {result.h_max:.2f}",
        "Regularisation": result.regularisation,
        "Regularisation weight, column (relative)": result.weight_col,
        "Regularisation weight, row (relative)": result.weight_row,
        "Reweighting iterations": result.iterations,
        "Fit time (s)": round(result.seconds, 3),
    })
    if result.grid_size is not None:
        summary["Fit grid"] = (f"{result.grid_size} x {result.grid_size} image points x "
                               f"{result.height_layers} height layers")
        summary["Check grid"] = (f"{result.grid_size - 1} x {result.grid_size - 1} x {result.height_layers - 1}, "
                                 "offset by half a cell and half a layer")
    if result.window is not None:
        summary["Image window (col_off, row_off, width, height)"] = ", ".join(f"{v:g}" for v in result.window)
    rep.add_key_values(summary, caption="Fit")
    rep.add_table(FitReport.TABLE_HEADERS, result.table_rows(),
                  caption="Residuals of the RPC against the reference (RPC minus reference)")
    for note in result.notes:
        rep.add_paragraph(note, kind="note")
    chk = result.check or result.fit
    if chk.col is not None:
        if HAVE_MATPLOTLIB:
            rep.add_png(rpc_residual_figure(chk.col, chk.row, chk.h, chk.dcol_px, chk.drow_px),
                        caption=f"Residuals on the {chk.name}")
        else:
            rep.add_paragraph("The residual plots need matplotlib, which this Python lacks.", kind="note")
    rep.add_key_values({k: v for k, v in rpc.to_gdal_metadata().items() if "COEFF" not in k},
                       caption="RPC normalisation (GDAL RPC domain)")
    return rep
