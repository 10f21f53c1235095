"""Quicklook pictures and the geometry report of a simulated scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..report import Report

__all__ = ["geometry_report", "quicklook_arrays", "write_quicklooks"]


def _stretch(img: np.ndarray, lo_pct=1.0, hi_pct=99.0) -> np.ndarray:
    valid = np.isfinite(img)
    lo, hi = np.percentile(img[valid], [lo_pct, hi_pct]) if valid.any() else (0.0, 1.0)
    out = np.clip((img - lo) / max(hi - lo, 1e-12), 0.0, 1.0)
    out[~valid] = 0.0
    return (out * 255).astype(np.uint8)


def _fit(img: np.ndarray, max_side: int = 900):
    import cv2

    scale = min(1.0, max_side / max(img.shape[:2]))
    if scale < 1.0:
        img = cv2.resize(img, (int(img.shape[1] * scale), int(img.shape[0] * scale)), interpolation=cv2.INTER_AREA)
    return img, scale


def _marks(img_gray: np.ndarray, points, scale: float, labels=True) -> np.ndarray:
    import cv2

    rgb = cv2.cvtColor(img_gray, cv2.COLOR_GRAY2BGR)
    for col, row, blunder, ident in points:
        x, y = int(round((col) * scale)), int(round((row) * scale))
        colour = (0, 0, 255) if blunder else (0, 230, 255)
        cv2.drawMarker(rgb, (x, y), colour, cv2.MARKER_CROSS, 11, 2)
        if labels:
            cv2.putText(rgb, str(ident), (x + 5, y - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, colour, 1, cv2.LINE_AA)
    return rgb


def quicklook_arrays(sim) -> dict[str, np.ndarray]:
    """BGR uint8 pictures: SAR (dB), optical, DSM (colour relief with hillshade)."""
    import cv2

    amp = sim.sar_amplitude.astype(np.float64)
    sar_db = 20.0 * np.log10(np.maximum(amp, 1e-6))
    sar8, s_scale = _fit(_stretch(sar_db, 2, 99.5))
    opt8, o_scale = _fit(_stretch(sim.optical_render.image.astype(np.float64), 0.5, 99.5))
    tps = sim.tie_points
    sar_pic = _marks(sar8, [(p["sar_col"], p["sar_row"], p["blunder"], p["id"]) for p in tps], s_scale)
    opt_pic = _marks(opt8, [(p["measured_opt_col"], p["measured_opt_row"], p["blunder"], p["id"]) for p in tps],
                     o_scale)
    dsm = sim.scene.dsm
    gy, gx = np.gradient(dsm, sim.scene.res)
    shade = np.clip(0.5 + 0.5 * (-(gx - gy) / np.sqrt(2.0)) / np.sqrt(1 + gx ** 2 + gy ** 2), 0, 1)
    rel = _stretch(dsm - np.median(sim.scene.terrain), 0.5, 99.8)
    colour = cv2.applyColorMap(rel, cv2.COLORMAP_TURBO).astype(np.float64)
    dsm_pic = np.clip(colour * (0.55 + 0.45 * shade[..., None]), 0, 255).astype(np.uint8)
    # the imaged area and the LiDAR area, drawn on the reduced picture
    dsm_pic, d_scale = _fit(dsm_pic)
    s = sim.scene

    def px(e, n):
        return int(round((e - s.x0) / s.res * d_scale)), int(round((s.y0 - n) / s.res * d_scale))

    e0, e1, n0, n1 = sim.inner_en
    cv2.rectangle(dsm_pic, px(e0, n1), px(e1, n0), (255, 255, 255), 2)
    if sim.lidar:
        le0, le1, ln0, ln1 = sim.lidar["bounds"]
        cv2.rectangle(dsm_pic, px(le0, ln1), px(le1, ln0), (255, 0, 255), 2)
    return {"sar_quicklook.png": sar_pic, "optical_quicklook.png": opt_pic, "dsm_quicklook.png": dsm_pic}


def write_quicklooks(sim, work: Path, paths: dict, folder) -> None:
    import cv2

    from ..io.outputs import atomic_output

    sim.quicklooks = {}
    for name, pic in quicklook_arrays(sim).items():
        with atomic_output(work / name) as tmp:
            ok, data = cv2.imencode(".png", pic)
            Path(tmp).write_bytes(data.tobytes())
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
        ["radiometry", f"{p.sar_looks:g} look(s){', despeckled' if p.sar_despeckle else ''}",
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
    rep.add_table(["step", "time (s)"], [[k, round(v, 2)] for k, v in sim.timings.items()], caption="Timings")
    return rep
