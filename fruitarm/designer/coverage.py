"""Canopy coverage of a designed arm (beyond the thesis): which fruits of a whole canopy it reaches
within its joint limits, and the peak joint torques of picking each one (a torque map).

The thesis sizes the arm from five fruits and notes that it "can reach almost every fruit within
its designed workspace"; this module measures it. Canopies are sampled from simple models, or
read from a CSV of measured fruit positions (columns ``x[m], y[m], z[m]``, tree frame):

- :func:`sphere` / :func:`ellipsoid` — a tree crown, fruits uniform in the volume or on the
  surface (``surface=True``, where fruit tends to hang);
- :func:`hedge_strip` — a hedge, fruits uniform in a box of given depth, width and height.

:func:`coverage` is vectorised: closed-form joint angles for all fruits, then one batch of
quintic approach legs and one batch RNE (10,000 fruits in about half a second).
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..io import read_table
from ..kinematics import fkine_all
from .cycle import approach, approach_torques
from .reach import reach_angles

__all__ = ["Coverage", "coverage", "ellipsoid", "hedge_strip", "read_fruits_csv", "sphere"]


def _rng(rng):
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def _count(n) -> int:
    if int(n) != n or n < 1:
        raise ValueError(f"n must be a positive number of fruits, got {n!r}")
    return int(n)


def ellipsoid(center, semi_axes, n: int, rng=None, surface: bool = False) -> np.ndarray:
    """``n`` fruit positions (n, 3) m uniform in (or on) an ellipsoid.

    center (3,) m; semi_axes (3,) m > 0 along x, y, z; rng: a Generator or a seed. Surface
    points are uniform in direction (not in area) — a crown's fruit is not uniform either.
    """
    c, s = np.asarray(center, dtype=float), np.asarray(semi_axes, dtype=float)
    if c.shape != (3,) or s.shape != (3,) or np.any(~np.isfinite(s)) or np.any(s <= 0):
        raise ValueError(
            f"center and semi_axes must be (3,) with semi_axes > 0 m, got {c.tolist()}, "
            f"{s.tolist()}"
        )
    g = _rng(rng)
    n = _count(n)
    u = g.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    r = np.ones((n, 1)) if surface else g.random((n, 1)) ** (1.0 / 3.0)
    return c + u * r * s


def crown(points, margin: float = 0.25) -> tuple[np.ndarray, np.ndarray]:
    """Centre and full size (3,), (3,) m of an ellipsoidal crown around the trunk that holds
    ``points`` (K, 3) m: centred on the trunk (x = 0) and on the fruits' span in y and z."""
    P = np.atleast_2d(np.asarray(points, dtype=float))
    lo, hi = P.min(axis=0), P.max(axis=0)
    center = np.array([0.0, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2])
    size = np.array([2 * np.abs(P[:, 0]).max(), hi[1] - lo[1], hi[2] - lo[2]]) + 2 * margin
    return center, size


def crown_fruits(points, n: int, rng=None) -> np.ndarray:
    """``n`` fruits (n, 3) m uniform in the :func:`crown` around ``points`` (K, 3) m."""
    center, size = crown(points)
    return ellipsoid(center, size / 2, n, rng)


def sphere(center, radius: float, n: int, rng=None, surface: bool = False) -> np.ndarray:
    """``n`` fruit positions (n, 3) m uniform in (or on) a sphere of ``radius`` m."""
    return ellipsoid(center, [radius] * 3, n, rng, surface)


def hedge_strip(
    x: float, depth: float, width: float, height: float, n: int, rng=None, z0: float = 0.0
) -> np.ndarray:
    """``n`` fruits (n, 3) m uniform in a hedge box: ``x - depth <= X <= x`` (``x`` the face
    towards the robot), ``|Y| <= width / 2``, ``z0 <= Z <= z0 + height``."""
    for name, v in (("depth", depth), ("width", width), ("height", height)):
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be > 0 m, got {v!r}")
    g = _rng(rng)
    u = g.random((_count(n), 3))
    return np.column_stack([x - depth * u[:, 0], (u[:, 1] - 0.5) * width, z0 + height * u[:, 2]])


def read_fruits_csv(path) -> np.ndarray:
    """Measured fruit positions (N, 3) m from a CSV with header ``x[m],y[m],z[m]`` (any unit
    :func:`fruitarm.io.read_table` converts to m, e.g. mm)."""
    t = read_table(Path(path), {"x": "m", "y": "m", "z": "m"})
    return np.column_stack([t["x"], t["y"], t["z"]])


class Coverage(NamedTuple):
    """Result of :func:`coverage` for N fruits.

    points (N, 3) m; q (N, 3) rad (NaN out of reach); reachable, within_limits (N,) bool;
    peak (N, 3) N m peak ``|tau|`` of picking each fruit (NaN unless within limits);
    lowest_elbow (N,) m lowest elbow height during the approach (NaN unless within limits).
    """

    points: np.ndarray
    q: np.ndarray
    reachable: np.ndarray
    within_limits: np.ndarray
    peak: np.ndarray
    lowest_elbow: np.ndarray

    @property
    def fraction(self) -> float:
        """Fraction of the fruits reached within the joint limits."""
        return float(np.mean(self.within_limits))

    @property
    def fraction_clear(self) -> float:
        """Fraction reached within the joint limits with the elbow above the ground."""
        return float(
            np.mean(self.within_limits & (np.nan_to_num(self.lowest_elbow, nan=-1.0) >= 0))
        )

    def peak_over_canopy(self) -> np.ndarray:
        """Largest peak torque of each joint over the reached fruits (3,) N m."""
        return np.nanmax(self.peak, axis=0) if np.any(self.within_limits) else np.full(3, np.nan)


def coverage(design, points, chunk: int = 4096) -> Coverage:
    """Reach and peak torques of ``design``'s arm for every fruit in ``points`` (N, 3) m.

    design: a :class:`~fruitarm.designer.Design` (its robot, time vector and ready pose are
    used); chunk: fruits per RNE batch (memory: chunk x 36 samples).
    """
    P = np.atleast_2d(np.asarray(points, dtype=float))
    if P.ndim != 2 or P.shape[1] != 3 or not np.all(np.isfinite(P)):
        raise ValueError(
            f"points must be a finite (N, 3) array in m, got shape {np.shape(points)}"
        )
    r = reach_angles(design.robot, P)
    idx = np.flatnonzero(r.within_limits)
    peak = np.full((len(P), 3), np.nan)
    elbow = np.full(len(P), np.nan)
    for s in range(0, idx.size, int(chunk)):
        k = idx[s : s + int(chunk)]
        qk = r.q[k]
        peak[k] = np.abs(approach_torques(design.robot, qk, design.t, design.qready)).max(axis=1)
        q = approach(qk, design.t, design.qready)[0]
        z = fkine_all(design.robot, q.reshape(-1, 3))[:, 2, 2, 3]
        elbow[k] = z.reshape(q.shape[:2]).min(axis=1)
    return Coverage(P, r.q, r.reachable, r.within_limits, peak, elbow)
