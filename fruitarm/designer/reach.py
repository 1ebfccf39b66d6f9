"""Closed-form joint angles of the designed arm reaching a point (vectorised over N points).

The designed arm without Puma offsets (:func:`fruitarm.designer.arm.scaled_arm` with
``offsets="none"``) is a vertical-axis joint carrying a planar two-link arm (upper arm ``a2``,
forearm ``L`` = the tool's ``z`` offset). In the base frame a point ``(x, y, z)`` is reached with

- ``q1 = atan2(y, x)`` (the arm plane turned towards the point; the branch of the ready pose),
- ``X = hypot(x, y)``, ``Y = z``; elbow bend ``beta = acos((X^2 + Y^2 - a2^2 - L^2) / (2 a2 L))``
  in ``[0, pi]`` (the forearm turned up from the upper arm, as in the ready pose, where
  ``beta = 3 pi / 4``);
- ``q2 = atan2(Y, X) - atan2(L sin beta, a2 + L cos beta)``, ``q3 = beta - pi/2`` (the Puma's
  zero pose has the forearm at right angles to the upper arm).

This is the solution that the Toolbox-style numerical ``ikine`` converges to when warm-started
from the ready pose along the straight line to the point (the line never crosses full extension,
since the distance to the shoulder is convex along a line); ``tests/test_designer_cycle.py``
checks the two agree. It lets Tables 5-1/5-2 and canopy maps run in milliseconds.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["Reach", "reach_angles", "to_base"]

_TOL = 1e-9


class Reach(NamedTuple):
    """``q`` (N, 3) rad (NaN where out of reach), ``reachable`` (N,) bool (within 2a),
    ``within_limits`` (N,) bool (reachable and inside ``robot.qlim``)."""

    q: np.ndarray
    reachable: np.ndarray
    within_limits: np.ndarray


def _geometry(robot) -> tuple[float, float]:
    ok = (
        robot.n == 3
        and not np.any(robot.prismatic)
        and np.allclose(np.abs(np.sin(robot.alpha)), [1, 0, 1], atol=1e-12)
        and np.allclose(np.cos(robot.alpha), [0, 1, 0], atol=1e-12)
        and np.allclose(robot.a[[0, 2]], 0)
        and np.allclose(robot.d, 0)
        and np.allclose(robot.offset, 0)
        and np.allclose(robot.tool[:3, :3], np.eye(3))
        and np.allclose(robot.tool[:2, 3], 0)
        and np.sign(np.sin(robot.alpha[0])) == 1
        and np.sign(np.sin(robot.alpha[2])) == -1
    )
    if not ok:
        raise ValueError(
            f"reach_angles needs the designed arm without offsets (scaled_arm(..., "
            f"offsets='none')), got {robot!r}"
        )
    return float(robot.a[1]), float(robot.tool[2, 3])


def to_base(robot, points) -> np.ndarray:
    """Points (N, 3) or (3,) m in the world (tree) frame -> the robot's base frame."""
    p = np.asarray(points, dtype=float)
    if p.shape[-1:] != (3,) or p.ndim > 2:
        raise ValueError(f"points must have shape (3,) or (N, 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points must be finite (m)")
    R, o = robot.base[:3, :3], robot.base[:3, 3]
    return (p - o) @ R


def reach_angles(robot, points) -> Reach:
    """Joint angles of the designed arm at points (N, 3) m in the world frame -> :class:`Reach`.

    >>> from fruitarm.designer.arm import scaled_arm, QREADY3
    >>> r = scaled_arm(1.0, b=1.0, d=2.0)
    >>> p = r.fkine(QREADY3)[:3, 3]
    >>> (reach_angles(r, p[None]).q.round(6) + 0.0).tolist()
    [[0.0, -0.785398, 0.785398]]
    """
    a2, L, x, y, z, X, reachable, beta = _triangle(robot, points)
    q1 = np.arctan2(y, x)
    q2 = np.arctan2(z, X) - np.arctan2(L * np.sin(beta), a2 + L * np.cos(beta))
    q3 = beta - np.pi / 2
    q = np.column_stack([q1, q2, q3])
    q[~reachable] = np.nan
    return Reach(q, reachable, reachable & _inside(robot, q))


def _triangle(robot, points):
    """The shoulder-elbow-wrist triangle of each point (N, 3) m (world frame): the links a2 and
    L, the point in the base frame ``x, y, z`` and its horizontal distance ``X``, whether the
    triangle closes (within :data:`_TOL`) and the elbow bend ``beta`` (0 ... pi)."""
    a2, L = _geometry(robot)
    pb = np.atleast_2d(to_base(robot, points))
    x, y, z = pb[:, 0], pb[:, 1], pb[:, 2]
    X = np.hypot(x, y)
    c = (X**2 + z**2 - a2**2 - L**2) / (2.0 * a2 * L)
    reachable = np.abs(c) <= 1.0 + _TOL
    return a2, L, x, y, z, X, reachable, np.arccos(np.clip(c, -1.0, 1.0))


def _inside(robot, q) -> np.ndarray:
    """(N,) bool: every joint angle of each row of ``q`` within the joint limits (NaN: not)."""
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    with np.errstate(invalid="ignore"):
        return np.all((q >= lo - _TOL) & (q <= hi + _TOL), axis=1)


#: The closed-form branches of :func:`reach_branches`: (shoulder, elbow) with the shoulder
#: facing the point (+1) or turned half a revolution and reaching back over the base (-1), the
#: elbow bend ``beta`` (+1, the ready pose's, :func:`reach_angles`) or ``-beta`` (-1).
BRANCHES = ((1, 1), (1, -1), (-1, 1), (-1, -1))


def reach_branches(robot, points) -> Reach:
    """All closed-form joint angles of the designed arm at points (N, 3) m (world frame), one per
    :data:`BRANCHES`: a :class:`Reach` whose arrays have a leading axis of 4 (branch), i.e.
    ``q`` (4, N, 3) rad; branch 0 is :func:`reach_angles`'. ``q1`` is wrapped into (-pi, pi].

    >>> from fruitarm.designer.arm import scaled_arm
    >>> r = scaled_arm(1.0, b=1.0, d=2.0)
    >>> p = np.array([[1.2, 0.3, 1.5]])
    >>> br = reach_branches(r, p)
    >>> bool(np.allclose([r.fkine(q[0])[:3, 3] for q in br.q], p))
    True
    """
    a2, L, x, y, z, X, reachable, beta0 = _triangle(robot, points)
    qs, oks, ins = [], [], []
    for shoulder, elbow in BRANCHES:
        beta = elbow * beta0
        q1 = np.arctan2(y, x) + (0.0 if shoulder > 0 else np.pi)
        q1 = np.where(q1 > np.pi, q1 - 2 * np.pi, q1)
        q2 = np.arctan2(z, shoulder * X) - np.arctan2(L * np.sin(beta), a2 + L * np.cos(beta))
        q2 = np.where(q2 <= -np.pi, q2 + 2 * np.pi, q2)
        q = np.column_stack([q1, q2, beta - np.pi / 2])
        q[~reachable] = np.nan
        qs.append(q)
        oks.append(reachable)
        ins.append(reachable & _inside(robot, q))
    return Reach(np.stack(qs), np.stack(oks), np.stack(ins))
