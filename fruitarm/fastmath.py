"""Element-wise helpers that numpy does slowly on this kind of machine.

numpy's float64 ``cos``/``sin`` fall back to a slow path for arguments beyond a few radians (about
20 ns an element here), while ``tan`` stays fast; the half-angle identities turn one ``tan`` into
both, accurate to a few ulp (checked against ``np.cos``/``np.sin`` in the tests).
"""

from __future__ import annotations

import numpy as np

__all__ = ["sincos"]


def sincos(x) -> tuple[np.ndarray, np.ndarray]:
    """``(sin x, cos x)`` via ``t = tan(x/2)``: ``sin = 2t/(1+t^2)``, ``cos = (1-t^2)/(1+t^2)``.

    >>> s, c = sincos(np.array([0.0, np.pi / 2, np.pi]))
    >>> np.allclose(s, [0, 1, 0]), np.allclose(c, [1, 0, -1])
    (True, True)
    """
    t = np.tan(0.5 * np.asarray(x, dtype=float))
    u = t * t
    den = 1.0 / (1.0 + u)
    return 2.0 * t * den, (1.0 - u) * den
