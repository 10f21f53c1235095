"""pyproj transformations of coordinate arrays, with the arrays' shape kept whatever their size.

``Transformer.transform`` first tries its path for single points, which calls ``float()`` on each input:
for an array of one element that succeeds, returns Python floats instead of arrays (shape ``()`` for an
input of shape ``(1,)``) and, with numpy >= 1.25, warns "Conversion of an array with ndim > 0 to a scalar
is deprecated" (pyproj 3.7 with numpy 2 on Debian 13); a later numpy that refuses the conversion sends the
same call down the array path.  :func:`transform_arrays` always takes the array path, so that a DEM lookup of
one point behaves as one of a million, on every numpy.
"""

from __future__ import annotations

import numpy as np

__all__ = ["transform_arrays"]


def transform_arrays(transformer, *coords) -> tuple[np.ndarray, ...]:
    """``transformer.transform(*coords)`` as float64 arrays of the inputs' broadcast shape."""
    arrays = [np.asarray(c, np.float64) for c in coords]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    # views where the shape is already the broadcast one (pyproj copies its inputs itself: inplace=False)
    flat = [(a if a.shape == shape else np.broadcast_to(a, shape)).ravel() for a in arrays]
    n = flat[0].size
    if n == 1:  # two copies of the point: pyproj's array path (the one point, not float())
        flat = [np.repeat(f, 2) for f in flat]
    out = transformer.transform(*flat)
    return tuple(np.asarray(o, np.float64)[:n].reshape(shape) for o in out)
