import numpy as np

from sar_optical_stereo.core import _jit


@_jit.jit(parallel=True, cache=False)
def _row_sums(a, out):
    for i in _jit.prange(a.shape[0]):
        s = 0.0
        for j in range(a.shape[1]):
            s += a[i, j]
        out[i] = s


def test_kernel_matches_numpy_reference():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(8, 9))
    out = np.empty(8)
    _row_sums(a, out)
    np.testing.assert_allclose(out, a.sum(axis=1), rtol=0, atol=1e-12)  # exact up to rounding
    assert _jit.HAVE_NUMBA


def test_without_numba_kernels_run_as_python(run_python):
    code = (
        "import sys; sys.modules['numba'] = None\n"
        "import numpy as np\n"
        "from sar_optical_stereo.core import _jit\n"
        "assert not _jit.HAVE_NUMBA\n"
        "@_jit.jit(parallel=True)\n"
        "def f(a):\n"
        "    t = 0.0\n"
        "    for i in _jit.prange(a.shape[0]): t += a[i]\n"
        "    return t\n"
        "print(f(np.arange(5.0)))\n"
    )
    proc = run_python(code)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "10.0"


def test_cache_dir_follows_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("SARSTEREO_NUMBA_CACHE_DIR", str(tmp_path / "c"))
    assert _jit.cache_dir() == tmp_path / "c"
