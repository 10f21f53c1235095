"""Small PNG plots for the HTML reports (matplotlib, Agg backend, no display).

matplotlib ships with QGIS on Windows and macOS and with Debian's
python3-matplotlib; where it is missing, :data:`HAVE_MATPLOTLIB` is False and
the reports say that their pictures need it instead of failing.
"""

from __future__ import annotations

import io

import numpy as np

try:  # pragma: no cover - import guard
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    HAVE_MATPLOTLIB = True
except ImportError:  # pragma: no cover
    HAVE_MATPLOTLIB = False

__all__ = ["HAVE_MATPLOTLIB", "figure", "png_bytes", "rpc_residual_figure"]


def figure(width_in: float = 10.0, height_in: float = 4.0, ncols: int = 1, nrows: int = 1):
    """A matplotlib Figure (not attached to pyplot, so thread-safe) and its axes."""
    fig = Figure(figsize=(width_in, height_in), dpi=100, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes


def png_bytes(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def rpc_residual_figure(col, row, h, dcol, drow, title: str = "") -> bytes:
    """Residuals of an RPC on its check points: vectors in the image, histograms, per height.

    Args:
        col, row, h: the check points (px, px, m).
        dcol, drow: residuals (RPC minus reference), px.
    """
    col, row, h, dcol, drow = (np.asarray(v, np.float64).ravel() for v in (col, row, h, dcol, drow))
    fig, axes = figure(14.0, 4.4, ncols=3)
    ax = axes[0, 0]
    layers = np.unique(h)
    mid = layers[len(layers) // 2]
    sel = h == mid
    norm = np.hypot(dcol, drow)
    scale = float(np.max(norm[sel])) if np.any(sel) and np.max(norm[sel]) > 0 else 1.0
    q = ax.quiver(col[sel], row[sel], dcol[sel], -drow[sel], norm[sel], cmap="viridis",
                  angles="xy", scale_units="xy",
                  scale=scale / (0.08 * max(np.ptp(col[sel]), np.ptp(row[sel]), 1.0)))
    fig.colorbar(q, ax=ax, label="|residual| (px)")
    ax.set_xlabel("column (px)")
    ax.set_ylabel("row (px)")
    ax.invert_yaxis()
    ax.set_title(f"residual vectors at h = {mid:.0f} m (max {scale:.2e} px)")
    ax = axes[0, 1]
    bins = 40
    ax.hist(dcol, bins=bins, alpha=0.6, label="column")
    ax.hist(drow, bins=bins, alpha=0.6, label="row")
    ax.set_xlabel("residual (px)")
    ax.set_ylabel("check points")
    ax.legend()
    ax.set_title("distribution")
    ax = axes[0, 2]
    per_c = [np.max(np.abs(dcol[h == v])) for v in layers]
    per_r = [np.max(np.abs(drow[h == v])) for v in layers]
    ax.plot(layers, per_c, "o-", label="max |column|")
    ax.plot(layers, per_r, "s-", label="max |row|")
    ax.set_xlabel("height (m)")
    ax.set_ylabel("max |residual| (px)")
    ax.set_yscale("log")
    ax.legend()
    ax.set_title("by height layer")
    if title:
        fig.suptitle(title)
    return png_bytes(fig)


def epipolar_straightness_figure(heights, lin_residuals, quad_residuals, title: str = "") -> bytes:
    """Residuals (px) of linear and quadratic fits of an epipolar curve against height (the paper's figure)."""
    fig, axes = figure(7.0, 3.8)
    ax = axes[0, 0]
    ax.plot(heights, lin_residuals, "o-", ms=3, label="linear fit")
    ax.plot(heights, quad_residuals, "s-", ms=3, label="quadratic fit")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("height (m)")
    ax.set_ylabel("residual (px)")
    ax.legend()
    ax.set_title(title or "straightness of the epipolar curve")
    return png_bytes(fig)


def epipolar_conjugacy_figure(along_px, col_difference_px, slope_difference, title: str = "") -> bytes:
    """Difference of the two back-projected curves across their direction (px) and of their slopes."""
    fig, axes = figure(11.0, 3.8, ncols=2)
    axes[0, 0].plot(along_px, col_difference_px)
    axes[0, 0].set_xlabel("along the curve (px)")
    axes[0, 0].set_ylabel("difference across the curve (px)")
    axes[0, 0].set_title("difference of the two curves")
    axes[0, 1].plot(along_px, slope_difference)
    axes[0, 1].set_xlabel("along the curve (px)")
    axes[0, 1].set_ylabel("difference of slopes")
    axes[0, 1].set_title("difference of their gradients")
    if title:
        fig.suptitle(title)
    return png_bytes(fig)
