"""Fast local approximations of sensor models for rendering millions of samples.

Over a scene of a few kilometres a sensor model is a very smooth function of
the local (easting, northing, height) coordinates.  :class:`LocalPolynomial`
fits a full 3-D polynomial (degree 3 to 5) to any vector function on a grid
over the scene's box and evaluates it vectorised; the fit reports its maximum
error on an independent offset grid, so the renderer knows how exact it is
(the truth outputs never use it: they come from the rigorous models).
"""

from __future__ import annotations

from itertools import combinations_with_replacement

import numpy as np

__all__ = ["LocalPolynomial"]


def _exponents(degree: int) -> np.ndarray:
    exps = []
    for d in range(degree + 1):
        for combo in combinations_with_replacement(range(3), d):
            e = [0, 0, 0]
            for k in combo:
                e[k] += 1
            exps.append(e)
    return np.array(exps, dtype=np.int64)


class LocalPolynomial:
    """A polynomial approximation of ``func(e, n, h) -> (k, ...)`` on a box.

    Args:
        func: callable taking easting, northing, height arrays (m) and returning a
            sequence of k arrays of the same shape.
        bounds: (e_min, e_max, n_min, n_max, h_min, h_max), m.
        degree: polynomial degree (3..5).
        nodes: grid nodes per axis of the fit (the check grid is offset by half a cell).
    """

    def __init__(self, func, bounds, degree: int = 3, nodes: tuple[int, int, int] = (11, 11, 6)):
        e0, e1, n0, n1, h0, h1 = (float(b) for b in bounds)
        if h1 <= h0:
            h1 = h0 + 1.0
        self.centre = np.array([(e0 + e1) / 2, (n0 + n1) / 2, (h0 + h1) / 2])
        self.half = np.array([(e1 - e0) / 2, (n1 - n0) / 2, (h1 - h0) / 2])
        self.exps = _exponents(degree)

        def grid(offset):
            axes = []
            for (lo, hi), n in zip(((e0, e1), (n0, n1), (h0, h1)), nodes):
                t = np.linspace(lo, hi, n)
                axes.append(0.5 * (t[1:] + t[:-1]) if offset else t)
            return [a.ravel() for a in np.meshgrid(*axes, indexing="ij")]

        e, n, h = grid(False)
        values = np.stack([np.asarray(v, np.float64).ravel() for v in func(e, n, h)])
        design = self._design(e, n, h)
        self.coeffs, *_ = np.linalg.lstsq(design, values.T, rcond=None)
        ce, cn, ch = grid(True)
        check = np.stack([np.asarray(v, np.float64).ravel() for v in func(ce, cn, ch)])
        #: maximum absolute error of each output on the independent check grid
        self.max_error = np.max(np.abs(self._design(ce, cn, ch) @ self.coeffs - check.T), axis=0)

    def _design(self, e, n, h):
        x = (np.asarray(e, np.float64) - self.centre[0]) / self.half[0]
        y = (np.asarray(n, np.float64) - self.centre[1]) / self.half[1]
        z = (np.asarray(h, np.float64) - self.centre[2]) / self.half[2]
        powers = [np.stack([np.ones_like(v)] + [v ** k for k in range(1, int(self.exps.max()) + 1)])
                  for v in (x, y, z)]
        return np.stack([powers[0][a] * powers[1][b] * powers[2][c] for a, b, c in self.exps], axis=-1)

    def __call__(self, e, n, h):
        """The approximated outputs, an array (k, ...) of the inputs' shape."""
        from .._jit import PARALLEL_LOCK
        from ._kernels import eval_poly3d

        e, n, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (e, n, h)))
        x = np.ascontiguousarray((e.ravel() - self.centre[0]) / self.half[0])
        y = np.ascontiguousarray((n.ravel() - self.centre[1]) / self.half[1])
        z = np.ascontiguousarray((h.ravel() - self.centre[2]) / self.half[2])
        out = np.empty((self.coeffs.shape[1], x.size))
        with PARALLEL_LOCK:
            eval_poly3d(x, y, z, self.exps, np.ascontiguousarray(self.coeffs), out)
        return out.reshape((self.coeffs.shape[1],) + e.shape)

    def evaluate_numpy(self, e, n, h):
        """The same as calling the object, in plain numpy (the kernel's reference)."""
        e, n, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (e, n, h)))
        out = self._design(e.ravel(), n.ravel(), h.ravel()) @ self.coeffs
        return out.T.reshape((self.coeffs.shape[1],) + e.shape)
