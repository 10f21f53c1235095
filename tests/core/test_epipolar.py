"""Epipolar curves: analytic cases, the real Pleiades pair, the simulator's truth and the paper's rigorous model."""

import numpy as np
import pytest

from sar_optical_stereo.core.epipolar import compute_epipolar_curves, conjugacy, height_samples, straightness
from sar_optical_stereo.core.epipolar.rigorous import compare_with_curve, epif_coefficients, linearised_sar_geometry
from sar_optical_stereo.core.errors import InputError, ValidityError
from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model


def test_height_samples():
    np.testing.assert_allclose(height_samples(0, 100, 30), [0, 30, 60, 90, 100])
    np.testing.assert_allclose(height_samples(0, 90, 30), [0, 30, 60, 90])
    with pytest.raises(InputError, match="empty"):
        height_samples(10, 5, 1)
    with pytest.raises(InputError, match="positive"):
        height_samples(0, 10, 0)


def test_straightness_of_analytic_curves():
    u = np.linspace(-50.0, 50.0, 101)
    line = straightness(3.0 + 0.6 * u, 7.0 + 0.8 * u)
    assert line["lin_max_px"] < 1e-9 and line["sagitta_px"] < 1e-9  # px: a straight line
    assert line["length_px"] == pytest.approx(100.0, abs=1e-9)
    c = 1e-3  # a parabola v = c u^2 along a rotated axis
    col, row = 0.6 * u - 0.8 * c * u ** 2, 0.8 * u + 0.6 * c * u ** 2
    par = straightness(col, row)
    assert par["quad_max_px"] < 1e-9  # px: a parabola fits exactly
    assert par["sagitta_px"] == pytest.approx(c * 50.0 ** 2, rel=1e-9)  # px: chord at u = +-50
    # the best line through a sampled parabola leaves about 2/3 of the sagitta at the ends (continuous: exactly)
    assert par["lin_max_px"] == pytest.approx(2.0 / 3.0 * c * 50.0 ** 2, rel=0.03)  # measured -1.0 % (101 samples)


@pytest.fixture(scope="module")
def sim(small_simulation):
    return small_simulation  # seed 42


@pytest.fixture(scope="module")
def rpcs(sim):
    h = sim.scene.dsm
    sar_rpc, _ = fit_rpc_to_model(sim.sar, float(h.min()) - 30.0, float(h.max()) + 30.0)
    return sar_rpc, sim.optical_rpc_true


def test_rpc_curves_equal_rigorous_curves(sim, rpcs):
    sar_rpc, opt_rpc = rpcs
    lo, hi = sar_rpc.height_range
    c = compute_epipolar_curves(sim.sar, sim.camera, [60.5, 120.25], [100.5, 180.75], lo + 1, hi - 1, 5.0)
    r = compute_epipolar_curves(sar_rpc, opt_rpc, [60.5, 120.25], [100.5, 180.75], lo + 1, hi - 1, 5.0)
    # px: the RPC chain reproduces the sensors.  Both RPCs (the SAR one here, the optical one in the simulator)
    # are fits of near-exact models, exact up to round-off (see test_rpc_fit.py): measured 3.5e-9, 2.7e-9 in the
    # generic-processor pass (5.4e-8 and 9.5e-8 while GCV's weight followed round-off); 1e-6 px is physically
    # negligible
    assert np.max(np.hypot(c.col - r.col, c.row - r.row)) < 1e-6


def test_curve_meets_the_truth_conjugate_point(sim, rpcs):
    sar_rpc, opt_rpc = rpcs
    for p in sim.tie_points:
        c = compute_epipolar_curves(sar_rpc, opt_rpc, [p["sar_col"]], [p["sar_row"]], p["h"] - 10, p["h"] + 10, 10)
        # px at the truth height: as above, measured 1.5e-9, generic pass 9.3e-10 (5.2e-8, 8.6e-8 while GCV's
        # weight followed round-off); 1e-6 px is physically negligible
        assert np.hypot(c.col[0, 1] - p["opt_col"], c.row[0, 1] - p["opt_row"]) < 1e-6
        b = compute_epipolar_curves(sar_rpc, sim.optical_rpc_delivered, [p["sar_col"]], [p["sar_row"]],
                                    p["h"] - 10, p["h"] + 10, 10)
        # px: the bias, up to round-off (measured 3.4e-14; 1e-6 px is physically negligible)
        np.testing.assert_allclose([b.col[0, 1] - c.col[0, 1], b.row[0, 1] - c.row[0, 1]],
                                   [sim.params.bias_col_px, sim.params.bias_row_px], atol=1e-6)


def test_validity_and_outside_points_are_reported(sim, rpcs):
    sar_rpc, opt_rpc = rpcs
    with pytest.raises(ValidityError, match="validity of the source image's model"):
        compute_epipolar_curves(sar_rpc, opt_rpc, [10.5], [10.5], -500, 3000, 100)
    lo, hi = sar_rpc.height_range
    w, h = sim.sar.image_size
    c = compute_epipolar_curves(sar_rpc, opt_rpc, [10.5, w + 5.0], [10.5, 3.0], lo, hi, 10, source_size=(w, h))
    assert c.problems[0] == "" and "outside the source image" in c.problems[1]


def test_equation_epif_is_the_rigorous_model_with_linear_motion(sim, rpcs):
    """epif (paper) = pushbroom + range-Doppler chain when the SAR moves on a straight line."""
    sar_rpc, opt_rpc = rpcs
    lo, hi = sar_rpc.height_range
    h_ref = 0.5 * (lo + hi)
    p = sim.tie_points[0]
    model = epif_coefficients(sim.camera, sim.sar, p["opt_col"], p["opt_row"], h_ref=h_ref)
    linear = linearised_sar_geometry(sim.sar, model.t_ref)
    c_lin = compute_epipolar_curves(sim.camera, linear, [p["opt_col"]], [p["opt_row"]], lo, hi, 2.0)
    # px: derivation verified; the same geometry by two routes, to the solvers' tolerances: measured 1.4e-9
    # (2.4e-9 in the generic-processor pass); 1e-6 px is physically negligible
    assert compare_with_curve(model, c_lin.col[0], c_lin.row[0])["max_px"] < 1e-6
    # with the true (curved) orbit the linear-motion assumption costs a fraction of a pixel: the real velocity
    # turns at the orbit's angular rate, so the zero-Doppler plane the paper holds fixed rotates, and the
    # error grows linearly with the time (height) offset from the linearisation: halving the range halves it
    errors = []
    for half in (0.5 * (hi - lo), 0.25 * (hi - lo)):
        c = compute_epipolar_curves(opt_rpc, sar_rpc, [p["opt_col"]], [p["opt_row"]], h_ref - half, h_ref + half, 1.0)
        errors.append(compare_with_curve(model, c.col[0], c.row[0])["max_px"])
    assert errors[0] < 0.3  # px over the scene's height range; measured 0.130
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.1)  # measured 2.0001


def test_conjugacy_of_sar_optical_curves(sim, rpcs):
    """The paper's experiment: the curves back in the SAR image from q1, q2 both pass through p."""
    sar_rpc, opt_rpc = rpcs
    lo, hi = sar_rpc.height_range
    p = sim.tie_points[1]
    res = conjugacy(sar_rpc, opt_rpc, p["sar_col"], p["sar_row"], lo, hi, 2.0)
    # px: both back curves go through p, by construction, to the localisation tolerance: measured 3.5e-9 (4.0e-9
    # in the generic-processor pass, 4.2e-9 with other RPC weights); 1e-6 px is physically negligible
    assert max(res["distance_to_p_px"]) < 1e-6
    assert res["max_col_difference_px"] < 3e-4  # px; measured 9.8e-5 (paper: below one pixel)
    assert res["max_slope_difference"] < 1e-5  # measured 3.5e-6 (paper: below 0.1 %)
