"""Latency of the epipolar tool per mouse move, against core alone for the same curves (same run).

A QgsApplication (offscreen) shows the sample scene's SAR (RPC VRT) on one map
canvas and the optical image (true RPC) on a second one, as the dock does.  200
synthetic mouse moves go through the map tool (so through the controller: canvas
-> layer CRS -> pixel -> core curve -> display -> canvas, rubber band, ticks and
labels) and the canvases repaint after each; the time per move is printed as
median and 95th percentile, then the core-only time of the same curves
(DisplayMapping + compute_epipolar_curves), for both display cases (QGIS's
RPC-warped view and pixel-space display copies).  The last line is
``latency_ms_median=<ms>`` for the RPC-warped case (the slower one).

The default simulator preset (about 1000 x 1700 px images) is simulated once into
build/bench-epipolar/ and reused; ``--preset small`` is quicker.
Run: make bench, or .venv/bin/python benchmarks/bench_epipolar_tool.py [--preset small]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
_link = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
(_link / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
sys.path.insert(0, str(_link))
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("PROJ_DATA", "/usr/share/proj")

BUDGET_MS = 30.0
MOVES = 200


def make_scene(preset: str) -> Path:
    """The simulated scene with its SAR RPC VRT (made once, then reused)."""
    from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model
    from sar_optical_stereo.core.rpc.io import write_rpc_vrt
    from sar_optical_stereo.core.sar import read_sar_metadata
    from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate, write_simulation

    folder = REPO / "build" / "bench-epipolar" / preset
    if (folder / "sar_rpc.vrt").exists() and (folder / "truth.json").exists():
        return folder
    print(f"simulating the {preset} scene into {folder} (once)...", flush=True)
    sim = simulate(SimulationParameters(preset=preset))
    write_simulation(sim, folder)
    sar = read_sar_metadata(folder / "sar.json")
    rpc, _ = fit_rpc_to_model(sar, float(sim.scene.dsm.min()) - 20, float(sim.scene.dsm.max()) + 20)
    write_rpc_vrt(folder / "sar.tif", rpc, folder / "sar_rpc.vrt")
    return folder


def stats(times_s) -> tuple[float, float]:
    ms = np.asarray(times_s) * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 95))


def run_case(app, name, source, target, source_sensor, target_sensor, heights, pixel_path):
    """Time MOVES moves through the tool (with repaint) and the same curves in core alone."""
    from qgis.core import QgsCoordinateReferenceSystem, QgsPointXY
    from qgis.gui import QgsMapCanvas, QgsMapMouseEvent
    from qgis.PyQt.QtCore import QEvent, QPoint, Qt

    from sar_optical_stereo.core.epipolar import compute_epipolar_curves
    from sar_optical_stereo.core.io.display import DisplayMapping
    from sar_optical_stereo.core.rpc.io import read_raster_rpc
    from sar_optical_stereo.plugin.epipolar.controller import EpipolarController
    from sar_optical_stereo.plugin.epipolar.map_tool import EpipolarMapTool, Role

    canvases = []
    for layer in (source, target):
        canvas = QgsMapCanvas()
        canvas.resize(800, 700)
        canvas.setDestinationCrs(layer.crs() if layer.crs().isValid() else QgsCoordinateReferenceSystem())
        canvas.setLayers([layer])
        canvas.setExtent(layer.extent())
        canvas.show()
        canvas.refresh()
        canvases.append(canvas)
    for canvas in canvases:
        canvas.waitWhileRendering()
    app.processEvents()
    controller = EpipolarController(*canvases)
    assert controller.set_layers(source, target)
    assert controller.set_heights(*heights)
    tool = EpipolarMapTool(canvases[0], Role.SOURCE)
    tool.hovered.connect(lambda p: controller.preview(p, Role.SOURCE))
    canvases[0].setMapTool(tool)

    # a path over the source image's interior: pixels -> display points (core's mapping)
    display = DisplayMapping.for_raster(pixel_path)
    t = np.linspace(0.0, 1.0, MOVES)
    cols = display.width * (0.15 + 0.7 * t)
    rows = display.height * (0.5 + 0.3 * np.sin(6.0 * np.pi * t))
    xs, ys = display.to_display(cols, rows)
    points = [QgsPointXY(float(x), float(y)) for x, y in zip(xs, ys)]
    for p in points[:5]:  # warm-up (first calls import and allocate)
        controller.preview(p)
    tool_times, vertex_counts = [], []
    for i, p in enumerate(points):
        event = QgsMapMouseEvent(canvases[0], QEvent.Type.MouseMove, QPoint(10 + i % 700, 300), Qt.MouseButton.NoButton)
        event.mapPoint = lambda p=p: p
        start = time.perf_counter()
        tool.canvasMoveEvent(event)
        app.processEvents()  # the canvases repaint the rubber band, ticks and labels
        tool_times.append(time.perf_counter() - start)
        vertex_counts.append(controller.live_band().numberOfVertices())
    drawn = sum(1 for n in vertex_counts if n > 1)

    src_display = DisplayMapping.for_raster(pixel_path)
    tgt_display = DisplayMapping.for_raster(target.source())
    src_rpc, tgt_rpc = read_raster_rpc(source_sensor), read_raster_rpc(target_sensor)
    core_times = []
    for p in points:
        start = time.perf_counter()
        col, row = src_display.to_pixel(p.x(), p.y())
        curves = compute_epipolar_curves(src_rpc, tgt_rpc, [col], [row], *heights,
                                         source_size=(src_display.width, src_display.height))
        tgt_display.to_display(curves.col[0], curves.row[0])
        core_times.append(time.perf_counter() - start)

    tool_med, tool_p95 = stats(tool_times)
    core_med, core_p95 = stats(core_times)
    print(f"{name}: tool per move (incl. repaint): median {tool_med:.2f} ms, p95 {tool_p95:.2f} ms, "
          f"max {max(tool_times) * 1e3:.2f} ms ({MOVES} moves, {drawn} curves drawn, "
          f"{max(vertex_counts)} vertices)")
    print(f"{name}: core only per curve:           median {core_med:.2f} ms, p95 {core_p95:.2f} ms")
    controller.cleanup()
    canvases[0].unsetMapTool(tool)
    for canvas in canvases:
        canvas.hide()
        canvas.setLayers([])
    return tool_med, tool_p95


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="default", choices=["default", "small"])
    args = parser.parse_args(argv)

    from qgis.core import QgsApplication, QgsRasterLayer

    app = QgsApplication([], True)
    app.initQgis()
    try:
        folder = make_scene(args.preset)
    except MemoryError:
        print("the default scene does not fit in memory here; using the small one")
        args.preset = "small"
        folder = make_scene("small")

    from sar_optical_stereo.core.io.display import write_pixel_space_vrt
    from sar_optical_stereo.core.rpc.io import read_raster_rpc
    from sar_optical_stereo.plugin.epipolar.controller import SENSOR_PROPERTY

    sar, optical = folder / "sar_rpc.vrt", folder / "optical_true.vrt"
    truth = json.loads((folder / "truth.json").read_text())
    lo = max(read_raster_rpc(sar).height_range[0], read_raster_rpc(optical).height_range[0])
    hi = min(read_raster_rpc(sar).height_range[1], read_raster_rpc(optical).height_range[1])
    heights = (float(np.ceil(lo)), float(np.floor(hi)), 1.0)
    n_heights = int((heights[1] - heights[0]) / heights[2]) + 1
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if Path("/proc/cpuinfo").exists() else platform.processor()
    print(f"machine: {os.cpu_count()} cores, {cpu}")
    print(f"scene: {args.preset} preset, SAR {truth['sar']['image_size'][0]} x {truth['sar']['image_size'][1]} px, "
          f"optical {truth['optical']['image_size'][0]} x {truth['optical']['image_size'][1]} px, heights "
          f"{heights[0]:g}..{heights[1]:g} m every {heights[2]:g} m ({n_heights} vertices per curve)")

    source = QgsRasterLayer(str(sar), "sar")
    target = QgsRasterLayer(str(optical), "optical")
    rpc_med, rpc_p95 = run_case(app, "RPC-warped display", source, target, sar, optical, heights, sar)

    copies = folder / "display-copies"
    copies.mkdir(exist_ok=True)
    sar_px = write_pixel_space_vrt(sar, copies / "sar_pixelspace.vrt")
    opt_px = write_pixel_space_vrt(optical, copies / "optical_pixelspace.vrt")
    source_px = QgsRasterLayer(str(sar_px), "sar (pixel space)")
    target_px = QgsRasterLayer(str(opt_px), "optical (pixel space)")
    source_px.setCustomProperty(SENSOR_PROPERTY, str(sar))  # as the dock's "Display copies" button does
    target_px.setCustomProperty(SENSOR_PROPERTY, str(optical))
    run_case(app, "pixel-space display", source_px, target_px, sar, optical, heights, sar_px)

    print(f"budget {BUDGET_MS:g} ms per move: {'met' if rpc_p95 <= BUDGET_MS else 'MISSED'} "
          f"(p95 {rpc_p95:.2f} ms)")
    print(f"latency_ms_median={rpc_med:.3f}")
    del source, target, source_px, target_px
    return 0


if __name__ == "__main__":
    sys.exit(main())
