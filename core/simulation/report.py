"""Quicklook pictures and the geometry report of a simulated scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..report import Report

__all__ = ["geometry_report", "quicklook_plots", "write_quicklooks"]


def _limits(img: np.ndarray, lo_pct=1.0, hi_pct=99.0) -> tuple[float, float]:
    """The colour scale's ends: percentiles of the finite values."""
    valid = np.isfinite(img)
    lo, hi = np.percentile(img[valid], [lo_pct, hi_pct]) if valid.any() else (0.0, 1.0)
    return float(lo), float(max(hi, lo + 1e-12))


def _fit(img: np.ndarray, max_side: int = 900) -> np.ndarray:
    """A reduced copy for the picture (area average), at most ``max_side`` pixels a side."""
    import cv2

    scale = min(1.0, max_side / max(img.shape[:2]))
    if scale < 1.0:
        img = cv2.resize(img, (int(img.shape[1] * scale), int(img.shape[0] * scale)), interpolation=cv2.INTER_AREA)
    return img


def _marks(ax, points) -> None:
    """Tie points (full-resolution pixel coordinates): yellow crosses, blunders red, with their ids."""
    from matplotlib import patheffects

    outline = [patheffects.withStroke(linewidth=2.5, foreground="black")]
    for col, row, blunder, ident in points:
        colour = "red" if blunder else "yellow"
        ax.plot(col, row, "+", color=colour, ms=9, mew=2, path_effects=outline)
        ax.annotate(str(ident), (col, row), xytext=(4, 3), textcoords="offset points", color=colour, fontsize=8,
                    fontweight="bold", path_effects=outline)


def quicklook_plots(sim) -> dict:
    """matplotlib Figures of the SAR (dB), optical and DSM (colour relief with hillshade) pictures.

    Each is drawn in its image's pixel coordinates with a colour bar and a scale bar in metres.
    """
    from ..plots import image_plot

    p = sim.params
    tps = sim.tie_points
    sar_db = 20.0 * np.log10(np.maximum(sim.sar_amplitude.astype(np.float64), 1e-6))
    sar_fig, ax = image_plot(_fit(sar_db), sim.sar.image_size, cmap="gray", limits=_limits(sar_db, 2, 99.5),
                             name="amplitude", unit="dB", pixel_m=p.sar_pixel_m, scale_note="(slant range)",
                             title="SAR amplitude, slant range geometry")
    _marks(ax, [(t["sar_col"], t["sar_row"], t["blunder"], t["id"]) for t in tps])
    opt = sim.optical_render.image.astype(np.float64)
    opt_fig, ax = image_plot(_fit(opt), sim.camera.image_size, cmap="gray", limits=_limits(opt, 0.5, 99.5),
                             name="brightness", unit="DN, 11 bit", pixel_m=p.optical_gsd_m, scale_note="(GSD)",
                             title="Optical image")
    _marks(ax, [(t["measured_opt_col"], t["measured_opt_row"], t["blunder"], t["id"]) for t in tps])
    s = sim.scene
    gy, gx = np.gradient(s.dsm, s.res)
    shade = np.clip(0.5 + 0.5 * (-(gx - gy) / np.sqrt(2.0)) / np.sqrt(1 + gx ** 2 + gy ** 2), 0, 1)
    rows, cols = s.shape
    dsm_fig, ax = image_plot(_fit(s.dsm), (cols, rows), cmap="turbo", limits=_limits(s.dsm, 0.5, 99.8),
                             name="height", unit="m, ellipsoidal", pixel_m=s.res, shade=_fit(shade),
                             title="Truth DSM")
    from matplotlib.patches import Rectangle

    areas = [(sim.inner_en, "white", "imaged area")]
    if sim.lidar:
        areas.append((sim.lidar["bounds"], "magenta", "LiDAR reference area"))
    for (e0, e1, n0, n1), colour, label in areas:
        ax.add_patch(Rectangle(((e0 - s.x0) / s.res, (s.y0 - n1) / s.res), (e1 - e0) / s.res, (n1 - n0) / s.res,
                               fill=False, edgecolor=colour, lw=2, label=label))
    ax.legend(loc="upper right", fontsize=8, facecolor="0.3", labelcolor="white", framealpha=0.8)
    return {"sar_quicklook.png": sar_fig, "optical_quicklook.png": opt_fig, "dsm_quicklook.png": dsm_fig}


def write_quicklooks(sim, work: Path, paths: dict, folder) -> None:
    """Write the quicklook PNGs (they need matplotlib; without it there are none and the report says so)."""
    from ..io.outputs import atomic_output
    from ..plots import HAVE_MATPLOTLIB, png_bytes

    sim.quicklooks = {}
    if not HAVE_MATPLOTLIB:
        return
    for name, fig in quicklook_plots(sim).items():
        with atomic_output(work / name) as tmp:
            Path(tmp).write_bytes(png_bytes(fig))
        sim.quicklooks[name] = work / name
        paths[name] = Path(folder) / name


def geometry_report(sim) -> Report:
    f = sim.figures
    p = sim.params
    rep = Report("Simulated SAR-optical scene", subtitle=f"{sim.scene.description}; preset {p.preset}")
    rep.add_heading("Stereo geometry")
    rep.add_table(["figure", "value", "unit"], [
        ["intersection angle of the lines of sight", f["intersection_angle_deg"], "deg"],
        ["SAR parallax (image shift per metre of height)", f["sar_parallax_px_per_m"], "SAR px / m"],
        ["optical parallax (image shift per metre of height)", f["optical_parallax_px_per_m"], "optical px / m"],
        ["along the epipolar curve of a SAR pixel, in the optical image", f["epipolar_parallax_optical_px_per_m"],
         "optical px / m"],
        ["along the epipolar curve of an optical pixel, in the SAR image", f["epipolar_parallax_sar_px_per_m"],
         "SAR px / m"],
        ["height precision for a 0.5 px matching error (optical)", f["height_precision_m_for_0.5px_optical"], "m"],
        ["height precision for a 0.5 px matching error (SAR)", f["height_precision_m_for_0.5px_sar"], "m"],
        ["visible to both sensors (no SAR shadow or layover, not occluded)", 100 * f["joint_visibility_fraction"],
         "% of the area"],
        ["SAR shadow", 100 * f["sar_shadow_fraction"], "% of the area"],
        ["SAR layover", 100 * f["sar_layover_fraction"], "% of the area"],
        ["occluded in the optical image", 100 * f["optical_occluded_fraction"], "% of the area"],
    ], caption="What this geometry gives")
    rep.add_heading("Sensors")
    rep.add_table(["", "SAR", "optical"], [
        ["image size (cols x rows)", "{} x {}".format(*f["sar_image_size"]),
         "{} x {}".format(*f["optical_image_size"])],
        ["pixel spacing (m)", f"{p.sar_pixel_m:g} (slant range and azimuth)", f"{p.optical_gsd_m:g} (GSD)"],
        ["incidence at the scene centre (deg)", f["sar_incidence_deg"], f["optical_incidence_deg"]],
        ["azimuth of the sensor seen from the scene (deg)", f["sar_look_azimuth_deg"], f["optical_look_azimuth_deg"]],
        ["pass / look", f"{p.sar_pass}, {p.sar_look}-looking, heading {f['sar_heading_deg']:.1f} deg",
         f"off-nadir {p.optical_off_nadir_deg:g} deg"],
        ["radiometry", f"{p.sar_radiometry}, {p.sar_looks:g} look(s){', despeckled' if p.sar_despeckle else ''}",
         f"sun azimuth {p.sun_azimuth_deg:g}, elevation {p.sun_elevation_deg:g} deg"],
    ], caption="Sensor geometry (rigorous models: range-Doppler; pushbroom collinearity)")
    fit = sim.optical_fit.check.stats()
    rep.add_key_values({
        "optical RPC fit to the pushbroom model, check grid RMS col / row (px)":
            f"{fit['rms_col_px']:.2e} / {fit['rms_row_px']:.2e}",
        "bias injected into the delivered optical RPC, col / row (px)": f"{p.bias_col_px:+.2f} / {p.bias_row_px:+.2f}",
        "tie points (noise, blunders)": f"{len(sim.tie_points)} ({p.tie_point_noise_px:g} px, {p.n_blunders})",
        "LiDAR-like reference cloud": f"{sim.lidar['e'].size} points, "
                                      f"{p.lidar_density_m2:g} per m², 5 cm noise",
        "SRTM-like DEM": f"1 arc-second, EGM96 heights (geoid {sim.dem['undulation_m']:.2f} m above the ellipsoid)",
        "renderer's model approximation (px, max)": f["render_model_error_px"],
    }, caption="Truth")
    for name, caption in (("sar_quicklook.png", "SAR amplitude (dB), slant range geometry; tie points in yellow, "
                                                 "blunders in red"),
                          ("optical_quicklook.png", "Optical image; measured tie points"),
                          ("dsm_quicklook.png", "Truth DSM; white: imaged area, magenta: LiDAR reference area")):
        path = sim.quicklooks.get(name)
        if path is not None and Path(path).exists():
            rep.add_png(Path(path), caption=caption)
    if not sim.quicklooks:
        rep.add_paragraph("The quicklook pictures need matplotlib, which this Python lacks.", kind="note")
    rep.add_table(["step", "time (s)"], [[k, round(v, 2)] for k, v in sim.timings.items()], caption="Timings")
    return rep
