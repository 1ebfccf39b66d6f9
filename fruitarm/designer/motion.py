"""Rest-to-rest motions through joint waypoints, evaluated at any time (beyond the thesis).

A :class:`Motion` is a sequence of legs; leg ``k`` goes from waypoint ``k`` to ``k + 1`` in
``durations[k]`` s along the quintic of ``jtraj`` (zero velocity and acceleration at both ends,
:func:`fruitarm.trajectory.quintic`); a leg between equal waypoints is a pause. It is the
reference of the controllers (:mod:`fruitarm.control`) and the motion of a picking tour
(:mod:`.tour`): both need ``q, qd, qdd`` at times that are not the thesis's 36 samples.

Per leg of length ``D = q1 - q0`` and duration ``T``, with ``s = t / T``:
``q = q0 + D (10 s^3 - 15 s^4 + 6 s^5)``, peak ``|qd| = 15 |D| / (8 T)`` (at ``s = 1/2``),
peak ``|qdd| = 10 |D| / (sqrt(3) T^2)`` (at ``s = 1/2 -+ sqrt(3)/6``).

>>> import numpy as np
>>> m = Motion(np.array([[0.0], [1.0], [1.0]]), np.array([2.0, 1.0]))
>>> q, qd, qdd = m.sample(np.array([0.0, 1.0, 2.0, 2.5]))
>>> q.ravel().tolist(), qd.ravel().tolist()
([0.0, 0.5, 1.0, 1.0], [0.0, 0.9375, 0.0, 0.0])
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Peak speed and acceleration of the unit quintic over unit time: 15/8 and 10/sqrt(3).
PEAK_SPEED, PEAK_ACCEL = 15.0 / 8.0, 10.0 / np.sqrt(3.0)


class Motion(NamedTuple):
    """Waypoints (K+1, n) rad and leg durations (K,) s > 0; see the module docstring."""

    waypoints: np.ndarray
    durations: np.ndarray

    @property
    def knots(self) -> np.ndarray:
        """Start time of each leg and the end time (K+1,) s, from 0."""
        return np.concatenate([[0.0], np.cumsum(self.durations)])

    @property
    def duration(self) -> float:
        """Total time (s)."""
        return float(np.sum(self.durations))

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` at times t (M,) s, each (M, n); times outside ``[0, duration]``
        hold the first or last waypoint at rest."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        knots = self.knots
        k = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(self.durations) - 1)
        T = self.durations[k][:, None]
        s = np.clip((t - knots[k]) / self.durations[k], 0.0, 1.0)[:, None]
        q0, D = self.waypoints[k], self.waypoints[k + 1] - self.waypoints[k]
        p = s**3 * (10.0 + s * (-15.0 + 6.0 * s))
        dp = 30.0 * s**2 * (1.0 - s) ** 2
        ddp = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
        return q0 + D * p, D * dp / T, D * ddp / T**2

    def grid(self, rate: float) -> np.ndarray:
        """Times ``0, 1/rate, ...`` up to and including the end (s)."""
        n = int(np.ceil(self.duration * rate - 1e-9))
        return np.minimum(np.arange(n + 1) / rate, self.duration)


def motion(waypoints, durations) -> Motion:
    """A checked :class:`Motion`: waypoints (K+1, n) rad finite, durations (K,) s > 0."""
    W = np.atleast_2d(np.asarray(waypoints, dtype=float))
    d = np.atleast_1d(np.asarray(durations, dtype=float))
    if W.ndim != 2 or W.shape[0] < 2 or not np.all(np.isfinite(W)):
        raise ValueError(f"waypoints must be finite (K+1, n) with K >= 1, got shape {W.shape}")
    if d.shape != (W.shape[0] - 1,) or not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise ValueError(
            f"durations must be {W.shape[0] - 1} times > 0 s (one per leg), got {d.tolist()}"
        )
    return Motion(W, d)


def min_duration(dq, speed, accel) -> np.ndarray:
    """Shortest quintic leg time (s) for joint moves ``dq`` (..., n) rad within joint speed
    (n,) rad/s and acceleration (n,) rad/s^2 limits: ``max_j max(15|D|/(8v), sqrt(10|D|/(sqrt3
    a)))`` over the last axis."""
    D = np.abs(np.asarray(dq, dtype=float))
    return np.max(np.maximum(PEAK_SPEED * D / speed, np.sqrt(PEAK_ACCEL * D / accel)), axis=-1)


def mechanical_energy(t, tau, qd) -> float:
    """``integral of sum_j |tau_j qd_j| dt`` (J) by the trapezoid rule over samples t (M,) s,
    tau, qd (M, n): the work the motors put in or take out (none recovered)."""
    p = np.abs(np.asarray(tau) * np.asarray(qd)).sum(axis=1)
    return float(np.trapezoid(p, np.asarray(t)))


__all__ = ["PEAK_ACCEL", "PEAK_SPEED", "Motion", "mechanical_energy", "min_duration", "motion"]
