"""What plan_sweep chooses for a pair: the structure costs' gradients, whose pixels are matched (grid_image) and
the settings of the cost "auto", from whether an image is SAR (core.matching.tiles.is_sar_image)."""

from __future__ import annotations

import numpy as np
import pytest

from sar_optical_stereo.core.errors import InputError


def test_the_plan_takes_the_gradients_from_the_images(small_scene_folder):
    from sar_optical_stereo.core.matching.sweep import SweepParams
    from sar_optical_stereo.core.matching.tiles import is_sar_image, plan_sweep
    from sar_optical_stereo.core.sar import read_sar_metadata

    sar, opt = str(small_scene_folder / "sar_rpc.vrt"), str(small_scene_folder / "optical_true.vrt")
    assert is_sar_image(sar) and not is_sar_image(opt)
    assert is_sar_image(opt, read_sar_metadata(str(small_scene_folder / "sar.json")))
    for ref, tgt, want in ((sar, opt, ("ratio", "difference")), (opt, sar, ("difference", "ratio"))):
        plan = plan_sweep(ref, tgt, h_min=550.0, h_max=600.0, params=SweepParams(cost="structure"))
        assert plan.jobs[0].params.gradients == want
    plan = plan_sweep(sar, opt, h_min=550.0, h_max=600.0, params=SweepParams(gradients=("difference", "difference")))
    assert plan.jobs[0].params.gradients == ("difference", "difference")  # given: kept


def test_the_plan_matches_on_the_optical_grid_of_a_sar_optical_pair(small_scene_folder):
    from sar_optical_stereo.core.matching.tiles import open_rpc, plan_sweep

    sar, opt = str(small_scene_folder / "sar_rpc.vrt"), str(small_scene_folder / "optical_true.vrt")
    plain = plan_sweep(sar, opt, h_min=550.0, h_max=600.0)
    assert plain.jobs[0].reference_path == sar
    for how in ("target", "auto"):
        plan = plan_sweep(sar, opt, h_min=550.0, h_max=600.0, grid_image=how)
        assert plan.jobs[0].reference_path == opt and plan.jobs[0].target_path == sar
        assert "matched on the pixels of" in plan.notes[0]
        assert plan.jobs[0].params.gradients == ("difference", "ratio")  # the optical image is the grid now
    # a SAR window: the optical grid covers its ground (its centre at mid-range inside the grid, its corners
    # within the window's relief displacement of the grid)
    window = (40, 60, 80, 90)
    plan = plan_sweep(sar, opt, h_min=550.0, h_max=600.0, window=window, grid_image="auto")
    smodel, _, _ = open_rpc(sar, "reference")
    omodel, _, _ = open_rpc(opt, "target")
    lon, lat = smodel.localise(np.array([80.0]), np.array([105.0]), np.array([575.0]))
    c, r = omodel.project(lon, lat, np.array([575.0]))
    g = plan.grid
    assert g.col0 <= c[0] <= g.col0 + g.width * g.step and g.row0 <= r[0] <= g.row0 + g.height * g.step
    # the optical grid spans the window's ground: 80 x 90 SAR px of ~1.7 m (ground range) x 1 m, 1 m optical px,
    # the lon/lat box of that rotated footprint, widened by the relief displacement over 50 m: measured 4.5 x
    assert 1.5 < (g.width * g.height) / (80 * 90) < 9.0
    with pytest.raises(InputError, match="grid image"):
        plan_sweep(sar, opt, h_min=550.0, h_max=600.0, grid_image="sar")


def test_the_cost_auto_chooses_by_the_pair(small_scene_folder):
    from sar_optical_stereo.core.matching.sweep import SweepParams
    from sar_optical_stereo.core.matching.tiles import AUTO_SETTINGS, plan_sweep, resolve_auto

    sar, opt = str(small_scene_folder / "sar_rpc.vrt"), str(small_scene_folder / "optical_true.vrt")
    open_params = SweepParams(cost="auto", levels=None, lr_threshold=None)
    plan = plan_sweep(sar, opt, h_min=550.0, h_max=600.0, params=open_params)
    p = plan.jobs[0].params
    assert (p.cost, p.levels, p.p1, p.p2, p.lr_threshold) == ("mi", 3, 30, 192, 1.0) == tuple(
        AUTO_SETTINGS["sar"][k] for k in ("cost", "levels", "p1", "p2", "lr_threshold"))
    assert plan.notes[0].startswith("COST=auto, a pair with a SAR image: cost mi")
    # what the caller gave stays
    plan = plan_sweep(sar, opt, h_min=550.0, h_max=600.0, params=SweepParams(cost="auto", levels=2, p1=10))
    p = plan.jobs[0].params
    assert (p.cost, p.levels, p.p1, p.p2) == ("mi", 2, 10, 192)
    # an optical pair: Census on one level, the engine's penalties
    p, note = resolve_auto(open_params, sar_pair=False)
    assert (p.cost, p.levels, p.p1, p.lr_threshold) == ("census", 1, None, 1.0) and note.startswith("COST=auto, an")
    # no "auto": open levels and threshold take 1
    plan = plan_sweep(sar, opt, h_min=550.0, h_max=600.0, params=SweepParams(cost="mi", levels=None,
                                                                            lr_threshold=None))
    p = plan.jobs[0].params
    assert (p.cost, p.levels, p.lr_threshold) == ("mi", 1, 1.0) and not any("COST=auto" in n for n in plan.notes)
