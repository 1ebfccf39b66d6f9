"""The setting the thesis's MATLAB listings share (chapters 3-5): the time vector of every motion
and the pause at the fruit, read from ``data/thesis/results.csv`` when called.

Reproduced Toolbox behaviour: ``t = [0:0.056:2]`` is MATLAB's colon range, 36 samples ending at
1.96 s (:func:`fruitarm.trajectory.matlab_range`), so every motion lasts 1.96 s.
"""

from __future__ import annotations

import numpy as np

from ..trajectory import matlab_range
from .results import thesis_results

__all__ = ["thesis_pause", "thesis_time"]


def thesis_time() -> np.ndarray:
    """The listings' time vector ``t = [0:0.056:2]``: (36,) s, 0 ... 1.96.

    >>> t = thesis_time()
    >>> t.shape, round(float(t[-1]), 12)
    ((36,), 1.96)
    """
    r = thesis_results()
    return matlab_range(0.0, r["ch3.t.step"]["value"], r["ch3.t.end"]["value"])


def thesis_pause() -> float:
    """The pause at the fruit (s): "it pauses for a second" (Ch. 3), from ``data/thesis``.

    >>> thesis_pause()
    1.0
    """
    return float(thesis_results()["ch3.ik.pause"]["value"])
