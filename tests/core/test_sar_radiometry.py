"""The simulator's "vhr" SAR radiometry: the impulse response, correlated speckle, texture, point scatterers.

Truths: Parseval's theorem and the band limit of the spectral weighting; circular Gaussian speckle stays
circular Gaussian through a linear filter, so a homogeneous area keeps ENL = looks and the intensity correlation
of neighbours is |rho|^2 with rho the normalised autocorrelation of the impulse response (Oliver & Quegan 2004,
ch. 4); a unit-mean gamma texture of order nu has variance 1 / nu; the scene's materials and walls say where
point scatterers may be.
"""

from __future__ import annotations

import numpy as np
import pytest

from sar_optical_stereo.core.errors import InputError
from sar_optical_stereo.core.simulation.render import (
    MATERIALS,
    SarRadiometry,
    _complex_image,
    _texture,
    impulse_response,
    render_sar,
    surface_samples,
)
from sar_optical_stereo.core.simulation.simulate import SimulationParameters, simulate


@pytest.fixture(scope="module")
def small():
    return simulate(SimulationParameters(preset="small", seed=5))


def test_impulse_response_unit_energy_band_limited():
    w = impulse_response((96, 130), oversampling=1.2, hamming=0.54)
    # round-off: the weights are scaled by 1 / sqrt(mean(w^2)) of each axis (a few ulps each) and the mean of
    # 12480 products of values ~1 is summed pairwise (error <= log2(n) eps ~ 2e-15, any order or FMA): 1e-12
    assert np.mean(np.abs(w) ** 2) == pytest.approx(1.0, abs=1e-12)
    f_rows, f_cols = np.meshgrid(np.fft.fftfreq(96), np.fft.fftfreq(130), indexing="ij")
    outside = (np.abs(f_rows) > 0.5 / 1.2) | (np.abs(f_cols) > 0.5 / 1.2)
    assert outside.any() and np.all(w[outside] == 0)
    h = np.fft.ifft2(w)
    # Parseval through an FFT: its round-off is ~ eps log2(n) relative to the norm (Higham 2002, ch. 24), about
    # 2e-15 here for any radix order or SIMD width; 1e-12 leaves a factor 500
    assert np.sum(np.abs(h) ** 2) == pytest.approx(1.0, abs=1e-12)
    # an even, real spectrum gives a real impulse response; the imaginary parts are that same round-off
    # (~ eps log2(n) max|W| / sqrt(n) ~ 1e-17 per element, measured 0): 1e-12
    assert np.max(np.abs(h.imag)) < 1e-12
    # the response between the pixels (the spectrum zero-padded 16 times): the textbook figures of a band of
    # width B = 1 / oversampling cycles per pixel (Harris 1978; Cumming & Wong 2005, ch. 2): 3 dB width
    # 0.886 / B, peak sidelobe -13.26 dB unweighted; 1.30 / B and -42.7 dB with Hamming 0.54.  Tolerances: the
    # 1/16 px sampling of the fine response (0.03 px) and 0.5 dB for the discrete band edge of 512 bins.
    for hamming, width, pslr in ((1.0, 0.886, -13.26), (0.54, 1.30, -42.7)):
        profile = _fine_response(impulse_response((1, 512), oversampling=1.2, hamming=hamming)[0], 16)
        power = profile / profile.max()
        half_width = np.nonzero(power < 0.5)[0][0]  # first fine sample below half power, from the peak
        assert (2 * half_width - 1) / 16 == pytest.approx(width * 1.2, abs=0.07)
        first_null = np.nonzero(np.diff(power) > 0)[0][0]
        assert 10 * np.log10(power[first_null:].max()) == pytest.approx(pslr, abs=0.6)


def _fine_response(w1: np.ndarray, factor: int) -> np.ndarray:
    """|h|^2 of a 1-D spectrum ``w1`` (FFT layout) on a grid ``factor`` times finer, centred, one side."""
    n = w1.size
    big = np.zeros(n * factor, np.complex128)
    half = n // 2
    big[:half] = w1[:half]
    big[-half:] = w1[-half:]
    h = np.fft.ifft(big)
    return np.abs(h[: n * factor // 2]) ** 2


def test_point_scatterer_energy_and_peak():
    radiometry = SarRadiometry.vhr()
    coherent = np.zeros((64, 80), np.complex128)
    coherent[30, 41] = np.sqrt(7.0) * np.exp(0.3j)
    mean, observed = _complex_image(np.zeros((64, 80)), coherent, 0, radiometry, np.random.default_rng(0))
    # a point scatterer does not speckle: its image is |h|^2 times its RCS, energy 7 (Parseval) less the
    # sidelobes' energy beyond the image (the point is 22-38 px from its edges: measured 7.1e-5 of it)
    assert observed.sum() == pytest.approx(7.0, rel=3e-4)
    # no speckle and no distributed part: both are |ifft(fft(c) W)|^2 of the same arrays (the distributed term of
    # the mean is the FFT of zeros, exactly 0), equal up to the order of one addition of 0; rtol 1e-9 and atol
    # 1e-15 (the far sidelobes are ~1e-6 of the peak's 7, so atol only matters for exact zeros)
    np.testing.assert_allclose(observed, mean, rtol=1e-9, atol=1e-15)
    w = impulse_response((96, 112), radiometry.oversampling, radiometry.hamming)  # the padded shape
    assert observed[30, 41] == pytest.approx(7.0 * np.mean(w).real ** 2, rel=1e-9)  # h[0] = mean of W
    assert np.unravel_index(np.argmax(observed), observed.shape) == (30, 41)


@pytest.mark.parametrize("looks", [1, 4])
def test_filtered_speckle_keeps_looks_and_correlates_as_the_response(looks):
    radiometry = SarRadiometry.vhr()
    shape = (256, 256)
    level = 0.8
    mean, observed = _complex_image(np.full(shape, level), np.zeros(shape, np.complex128), looks, radiometry,
                                    np.random.default_rng(11 + looks))
    inner = (slice(24, -24), slice(24, -24))  # away from the padded edges, where the filter sees zeros
    # the response's energy beyond 24 px is what the padded edge takes away: measured 5.3e-5 of it
    assert np.allclose(mean[inner], level, rtol=2e-4)
    x = observed[inner]
    # sampling error: the pixels are correlated over about 2 x 2 pixels (response width 1.2 x 1.3 px), so
    # 208^2 / 4 independent samples: the mean has relative sigma 1 / sqrt(L n) = 0.0096 (L = 1); 4 sigma
    n_eff = x.size / 4
    assert x.mean() == pytest.approx(level, rel=4 / np.sqrt(looks * n_eff))
    # ENL: a variance estimate of gamma(L) intensities has relative sigma sqrt((2 + 6 / L) / n); 4 sigma
    assert x.mean() ** 2 / x.var() == pytest.approx(looks, rel=4 * np.sqrt((2 + 6 / looks) / n_eff))
    # the correlation of neighbouring intensities: |rho|^2, rho = the response's autocorrelation at one pixel
    h = np.fft.ifft2(impulse_response((shape[0] + 32, shape[1] + 32), radiometry.oversampling,
                                      radiometry.hamming)).real
    rho_col = np.sum(h * np.roll(h, 1, axis=1)) / np.sum(h * h)
    z = (x - x.mean()) / x.std()
    measured = np.mean(z[:, 1:] * z[:, :-1])
    # sigma of a correlation estimate ~ 1 / sqrt(n_eff) (0.019); the analytic |rho|^2 is 0.52
    assert measured == pytest.approx(rho_col ** 2, abs=4 / np.sqrt(n_eff))
    assert rho_col ** 2 > 0.2  # the speckle is correlated (the basic radiometry's is white)


def test_texture_per_class(small):
    samples = surface_samples(small.scene)
    radiometry = SarRadiometry.vhr()
    tex = _texture(samples, radiometry, np.random.default_rng(2))
    orders = dict(radiometry.texture_order)
    for name, order in orders.items():
        mask = samples.wall if name == "wall" else (samples.material == MATERIALS[name]) & ~samples.wall
        n = int(mask.sum())
        if n < 2000:
            continue
        t = tex[mask]
        # unit-mean gamma of order nu: mean 1 (sigma 1 / sqrt(nu n)), variance 1 / nu (relative sigma
        # sqrt((2 + 6 / nu) / n)); 5 sigma
        assert t.mean() == pytest.approx(1.0, abs=5 / np.sqrt(order * n)), name
        assert t.var() == pytest.approx(1.0 / order, rel=5 * np.sqrt((2 + 6 / order) / n)), name
    assert np.all(tex[~samples.wall & (samples.material == 99)] == 1.0)


def test_point_scatterers_on_roofs_and_facing_facades(small):
    samples = surface_samples(small.scene)
    render = render_sar(small.scene, samples, small.sar, small.to_lonlat, looks=1, seed=4, radiometry="vhr")
    pts = render.point_scatterers
    assert render.radiometry == "vhr" and pts.shape[0] > 50
    scene = small.scene
    j = np.floor((pts[:, 0] - scene.x0) / scene.res).astype(int)
    i = np.floor((scene.y0 - pts[:, 1]) / scene.res).astype(int)
    on_grid = (i >= 0) & (j >= 0) & (i < scene.shape[0]) & (j < scene.shape[1])
    assert on_grid.all()
    roof = np.isin(scene.material[i, j], [MATERIALS["roof"], MATERIALS["gable"]])
    # walls lie on cell boundaries: a facade scatterer sits on a boundary (east or north edge) of its cell
    fe = (pts[:, 0] - scene.x0) / scene.res
    fn = (scene.y0 - pts[:, 1]) / scene.res
    on_boundary = (np.abs(fe - np.round(fe)) < 1e-9) | (np.abs(fn - np.round(fn)) < 1e-9)
    assert np.all(roof | on_boundary)
    furniture = roof & ~on_boundary
    lift = pts[furniture, 2] - scene.dsm[i[furniture], j[furniture]]
    assert lift.min() >= 0.3 - 1e-9 and lift.max() <= 1.5 + 1e-9  # furniture_height_m; gables: 0.3..1.5 over the cell
    # the same seed, the same image; the basic radiometry draws no point scatterer
    again = render_sar(small.scene, samples, small.sar, small.to_lonlat, looks=1, seed=4, radiometry="vhr")
    np.testing.assert_array_equal(again.amplitude, render.amplitude)
    basic = render_sar(small.scene, samples, small.sar, small.to_lonlat, looks=1, seed=4)
    assert basic.point_scatterers.shape[0] == 0 and basic.radiometry == "basic"


def test_basic_radiometry_is_the_simulators_own(small):
    """The simulation's SAR image is the basic rendering, and an unknown radiometry is refused with the choices."""
    samples = surface_samples(small.scene)
    basic = render_sar(small.scene, samples, small.sar, small.to_lonlat, looks=small.params.sar_looks,
                       seed=small.params.seed, radiometry=SarRadiometry.basic())
    np.testing.assert_array_equal(basic.amplitude, small.sar_render.amplitude)
    with pytest.raises(InputError, match="basic, vhr"):
        render_sar(small.scene, samples, small.sar, small.to_lonlat, radiometry="tsx")
    with pytest.raises(InputError, match="basic, vhr"):
        SimulationParameters(sar_radiometry="tsx").validate()
