"""Numbers for JSON: the one NaN -> None conversion of the CLI, the app and the designers'
``to_dict`` methods (JSON has no NaN; a fruit out of reach has no torque).

>>> finite_or_none(float("nan")), finite_or_none(2.0)
(None, 2.0)
>>> finite_or_none([[1.23456, float("inf")], [0.5, -2]], digits=3)
[[1.235, None], [0.5, -2.0]]
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["finite_or_none"]


def finite_or_none(x, digits: int | None = None):
    """``x`` (a number or an array of any shape) as a float or nested lists of floats, each
    non-finite value (NaN, inf) as None, rounded to ``digits`` decimals (Python's ``round``)
    when given."""
    a = np.asarray(x, dtype=float)
    if a.ndim == 0:
        v = float(a)
        if not math.isfinite(v):
            return None
        return v if digits is None else round(v, digits)
    return [finite_or_none(v, digits) for v in a]
