"""The pick-duration trade-off for the designed arm (beyond Ch. 5: the thesis's Figure 4-5,
"Maximum
joint torques for different fruit picking duration", made for the Puma 560, here for the arm the
designer sized): the peak torque of each joint against the time of one leg of the pick.

For a leg of duration ``T`` the quintic of ``jtraj`` is sampled at the thesis's 36 points over
``[0, T]`` (the thesis's own leg is ``T = 1.96 s``). Velocities scale as ``1/T`` and accelerations
as ``1/T^2``, so the peak torque falls from the dynamic to the static (gravity) torque as ``T``
grows: ``tau(T) -> gravload`` for ``T -> infinity``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .cycle import peak_torques

__all__ = ["duration_tradeoff", "DurationTradeoff"]


class DurationTradeoff(NamedTuple):
    """``durations`` (M,) s per leg; ``peak`` (M, F, 3) N m per duration, fruit and joint;
    ``names`` (F,) fruit names."""

    durations: np.ndarray
    peak: np.ndarray
    names: tuple

    def worst(self) -> np.ndarray:
        """Peak torque of each joint over all fruits (M, 3) N m."""
        return np.nanmax(self.peak, axis=1)


def duration_tradeoff(design, durations, samples: int | None = None) -> DurationTradeoff:
    """Peak joint torques of picking ``design``'s five fruits for each leg duration (s).

    samples: points per leg (default the thesis's, ``len(design.t)`` = 36).
    """
    d = np.atleast_1d(np.asarray(durations, dtype=float))
    if d.ndim != 1 or d.size == 0 or not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise ValueError(
            f"durations must be positive times in s, got {np.asarray(durations).tolist()}"
        )
    m = len(design.t) if samples is None else int(samples)
    if m < 3:
        raise ValueError(f"samples must be >= 3, got {samples!r}")
    q = design.reach.q
    peak = np.stack(
        [peak_torques(design.robot, q, np.linspace(0.0, T, m), design.qready) for T in d]
    )
    return DurationTradeoff(d, peak, tuple(design.names))
