import math
from pathlib import Path

import numpy as np

from sar_optical_stereo.core import _jit


@_jit.jit(parallel=True, cache=False)
def _row_sums(a, out):
    for i in _jit.prange(a.shape[0]):
        s = 0.0
        for j in range(a.shape[1]):
            s += a[i, j]
        out[i] = s


def test_kernel_matches_an_exactly_rounded_reference():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(8, 9))
    out = np.empty(8)
    _row_sums(a, out)
    # math.fsum rounds the exact sum once (u |s|, u = 2**-53); a running sum of n terms in any order is within
    # (n - 1) u sum|a| of the exact one (Higham, recursive summation): 7.5e-15 for these rows.  Measured 8.9e-16
    u = 2.0**-53
    exact = np.array([math.fsum(r) for r in a])
    bound = (a.shape[1] - 1) * u * np.abs(a).sum(axis=1) + u * np.abs(exact)
    assert np.all(np.abs(out - exact) <= bound)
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


def test_parallel_kernels_can_be_called_from_several_threads():
    """Processing runs algorithms in worker threads; the wrappers serialise parallel kernels."""
    import threading

    from sar_optical_stereo.core.simulation.localpoly import LocalPolynomial

    poly = LocalPolynomial(lambda e, n, h: [e + 2 * n - h], (0, 10, 0, 10, 0, 10), degree=3)
    rng = np.random.default_rng(0)
    e = rng.uniform(0, 10, 200_000)
    results, errors = [], []

    def work():
        try:
            results.append(poly(e, e, e)[0])
        except Exception as err:  # pragma: no cover - the failure case
            errors.append(err)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 4
    alone = poly(e, e, e)[0]
    for r in results:
        np.testing.assert_array_equal(r, alone)  # the same kernel on the same points: bit for bit
    # e + 2e - e, values up to 20, from a fitted polynomial that holds the linear map exactly: round-off of the fit
    # and the evaluation only, measured 1.4e-14 (both passes); 1e-9 (px, for the simulator's maps) is negligible
    np.testing.assert_allclose(alone, 2 * e, rtol=0, atol=1e-9)


def test_the_cache_survives_a_new_link_to_the_plugin(tmp_path, run_python):
    """QGIS profiles and the test suite reach the plugin through links that change; the compiled kernels must
    still come from the cache (the SGM kernels take 7-11 s to compile)."""
    import subprocess
    import sys

    repo = Path(__file__).resolve().parents[2]
    code = (
        "import numpy as np\n"
        "from sar_optical_stereo.core.matching import _kernels\n"
        "from sar_optical_stereo.core import _jit\n"
        "v = np.zeros((2, 2, 3), np.uint8); lo = np.zeros((2, 2), np.int32)\n"
        "_kernels.restrict_range(v, lo, lo, 63)\n"
        "st = _kernels.restrict_range.stats\n"
        "print(_jit.REALPATH_CACHE, sum(st.cache_hits.values()), sum(st.cache_misses.values()))\n"
    )
    results = []
    for name in ("first", "second"):
        root = tmp_path / name
        root.mkdir()
        (root / "sar_optical_stereo").symlink_to(repo, target_is_directory=True)
        env = {"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin", "HOME": str(tmp_path),
               "SARSTEREO_NUMBA_CACHE_DIR": str(tmp_path / "cache")}
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
        assert proc.returncode == 0, proc.stderr
        results.append(proc.stdout.split())
    assert results[0] == ["True", "0", "1"]  # compiled, through the first link
    assert results[1] == ["True", "1", "0"]  # loaded from the cache, through another link
