"""RPC fitting against known truths: an RPC refitted to itself, noisy GCPs, windows, bad input."""

import numpy as np
import pytest

from sar_optical_stereo.core.errors import InputError, InsufficientDataError
from sar_optical_stereo.core.rpc.fit import fit_rpc_to_model, fit_rpc_to_points, min_points
from sar_optical_stereo.core.rpc.model import Rpc


@pytest.fixture(scope="module")
def truth(shared_data):
    from osgeo import gdal

    ds = gdal.Open(str(shared_data / "s2p_pleiades_pair" / "img_01.tif"))
    return Rpc.from_gdal_metadata(ds.GetMetadata("RPC"), source="img_01.tif")


class _AsModel:
    """An RPC posing as the rigorous model of a 1024 x 1024 image."""

    image_size = (1024, 1024)

    def __init__(self, rpc):
        self.project = rpc.project
        self.localise = rpc.localise


def _random_ground(rpc, n, h_range, rng, size=(1024, 1024)):
    col = rng.uniform(0, size[0], n)
    row = rng.uniform(0, size[1], n)
    h = rng.uniform(*h_range, n)
    lon, lat = rpc.localise(col, row, h)
    return lon, lat, h, col, row


# An RPC is exactly representable by an RPC: what is left is round-off, which no bound taken from one
# processor's figure covers (the design matrix's condition number is 5e12, so a cond x eps derivation says
# nothing useful).  Measured 8.6e-10 / 8.6e-10 / 9.2e-10 px (gcv / lcurve / none, check grid), 9.0e-10 on
# independent points, the same in the generic-processor pass; 1e-6 px (0.5 um on the ground) is physically
# negligible.  GCV used to pick its weight from the round-off of b.b - beta.beta (+-1 ulp of b.b, either
# sign): 3.3e-8 px here, 2.34e-7 px on an AMD EPYC, up to 3.8e-6 px in the worst case; fit.py now takes the
# residual vector's own norm, and GCV keeps the smallest weight on exact data on every processor.
@pytest.mark.parametrize("method", ["gcv", "lcurve", "none"])
def test_refit_of_an_rpc_reproduces_it(truth, method):
    tol_px = 1e-6
    rpc, rep = fit_rpc_to_model(_AsModel(truth), 2200.0, 2400.0, regularisation=method)
    stats = rep.check.stats()
    assert stats["max_px"] < tol_px  # px on the check grid (see above)
    assert rep.fit.n == 20 * 20 * 10 and rep.check.n == 19 * 19 * 9
    lon, lat, h, col, row = _random_ground(truth, 3000, (2200.0, 2400.0), np.random.default_rng(3))
    pc, pr = rpc.project(lon, lat, h)
    assert np.max(np.hypot(pc - col, pr - row)) < tol_px  # px, independent points (see above)
    # m: the rms in metres follows from the px figure (the pixels are ~0.5 m, and rms <= max); measured 2.1e-10
    assert 0 < stats["rms_col_m"] < tol_px * 1.0
    assert rpc.height_range == pytest.approx((2200.0, 2400.0), abs=1e-12)  # m: 2300 -/+ 100, exact; measured 0


def test_window_keeps_full_image_pixel_coordinates(truth):
    window = (100, 200, 300, 400)
    rpc, rep = fit_rpc_to_model(_AsModel(truth), 2250.0, 2350.0, window=window, grid_size=10, height_layers=5)
    assert rep.window == (100.0, 200.0, 300.0, 400.0)
    rng = np.random.default_rng(5)
    col = rng.uniform(100, 400, 500)
    row = rng.uniform(200, 600, 500)
    h = rng.uniform(2250, 2350, 500)
    lon, lat = truth.localise(col, row, h)
    pc, pr = rpc.project(lon, lat, h)
    # px, in the full image's frame; exact up to round-off (see above): measured 9.0e-10 in both passes (9.6e-8
    # before GCV's residual was computed directly); 1e-6 px is physically negligible
    assert np.max(np.hypot(pc - col, pr - row)) < 1e-6
    # normalised on the window: its centre (250, 400) in the RPC's pixel-centre convention, half its size
    assert (rpc.samp_off, rpc.line_off, rpc.samp_scale, rpc.line_scale) == (249.5, 399.5, 150.0, 200.0)


def test_strong_regularisation_costs_accuracy(truth):
    _, free = fit_rpc_to_model(_AsModel(truth), 2200.0, 2400.0, grid_size=8, height_layers=4, regularisation="none")
    _, heavy = fit_rpc_to_model(_AsModel(truth), 2200.0, 2400.0, grid_size=8, height_layers=4, regularisation=1e-2)
    assert free.check.stats()["max_px"] < 1e-6  # px: round-off, physically negligible (see above); measured 8.6e-10
    # px; measured 93 on the check grid and 101 on the fit grid: a weight of 1e-2 no longer fits the model
    assert heavy.check.stats()["max_px"] > 30 and heavy.fit.stats()["max_px"] > 30


def test_gcp_fit_with_noise_reaches_the_noise_level(truth):
    rng = np.random.default_rng(11)
    lon, lat, h, col, row = _random_ground(truth, 200, (2250.0, 2380.0), rng)
    sigma = 0.3  # px
    noisy_col = col + rng.normal(0, sigma, col.size)
    noisy_row = row + rng.normal(0, sigma, row.size)
    chk = _random_ground(truth, 300, (2260.0, 2370.0), rng)
    rpc, rep = fit_rpc_to_points(lon, lat, h, noisy_col, noisy_row, degree=1, check=chk)
    fit_rms = rep.fit.stats()["rms_col_px"]
    # px: the residual is the noise less 7 of 200 degrees of freedom, sigma * sqrt(193 / 200) = 0.295 px; measured
    # 0.316; the rms of 200 samples scatters by sigma / sqrt(2 * 200) = 0.015 px: 4 of those allowed
    assert fit_rms == pytest.approx(sigma * np.sqrt(193 / 200), abs=0.06)
    # against the noise-free truth the 1st order model is far better than the noise: what remains is the
    # noise propagated into 7 coefficients, about sigma * sqrt(7 / 200) = 0.056 px (measured 0.034, 0.046)
    assert rep.check.stats()["rms_col_px"] < 0.1
    assert rep.check.stats()["rms_row_px"] < 0.1


def test_gcp_fit_order_3_is_exact_on_noise_free_points(truth):
    rng = np.random.default_rng(2)
    pts = _random_ground(truth, 120, (2230.0, 2390.0), rng)
    chk = _random_ground(truth, 200, (2240.0, 2380.0), rng)
    rpc, rep = fit_rpc_to_points(*pts, degree=3, regularisation="gcv", check=chk)
    # px on independent points: exact up to round-off (see above): measured 3.2e-9 in both passes (1.4e-6 before
    # GCV's residual was computed directly); 1e-6 px is physically negligible
    assert rep.check.stats()["max_px"] < 1e-6


def test_too_few_gcps_is_a_clear_error(truth):
    pts = _random_ground(truth, 30, (2250.0, 2350.0), np.random.default_rng(0))
    assert min_points(3) == 39 and min_points(2) == 19 and min_points(1) == 7
    with pytest.raises(InsufficientDataError, match="30 GCPs cannot determine an RPC of order 3: it needs at least 39"):
        fit_rpc_to_points(*pts, degree=3)
    rpc, rep = fit_rpc_to_points(*pts, degree=2)
    assert rep.fit.n == 30


def test_bad_requests(truth):
    model = _AsModel(truth)
    with pytest.raises(InputError, match="empty"):
        fit_rpc_to_model(model, 2400.0, 2200.0)
    with pytest.raises(InputError, match="leaves the image"):
        fit_rpc_to_model(model, 2200.0, 2400.0, window=(900, 0, 300, 100))
    with pytest.raises(InputError, match="order must be 1, 2 or 3"):
        fit_rpc_to_model(model, 2200.0, 2400.0, degree=4)
    with pytest.raises(InputError, match="Unknown regularisation"):
        fit_rpc_to_model(model, 2200.0, 2400.0, grid_size=5, height_layers=3, regularisation="magic")
