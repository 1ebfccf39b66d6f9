"""Stick-figure geometry of a D-H robot, for drawing it (matplotlib and meshcat alike).

Link ``j`` of a standard D-H robot runs from the origin of frame ``j-1`` along ``z_{j-1}`` by
``d_j`` (the "offset" segment) and then along ``x_j`` by ``a_j`` (the "length" segment) to the
origin of frame ``j`` - the way the Robotics Toolbox's ``plot`` draws a robot. For a revolute joint
both segments are fixed in frame ``j``: with ``z_{j-1} = (0, sin alpha_j, cos alpha_j)`` in frame
``j``, the three corner points are ``-a_j x - d_j z_{j-1}``, ``-a_j x`` and the origin.
"""

from __future__ import annotations

import numpy as np

from ..checks import joints, like
from ..kinematics import fkine_all

__all__ = ["link_corners", "link_frames", "skeleton"]


def link_corners(robot) -> np.ndarray:
    """Corner points of every link in its own frame: (n, 3, 3) m, ``[link][start, elbow, end]``.

    Only revolute joints are supported (a prismatic joint changes ``d`` with ``q``).

    >>> from fruitarm import puma560
    >>> link_corners(puma560())[1].round(5).tolist()
    [[-0.4318, 0.0, -0.15005], [-0.4318, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    if np.any(robot.prismatic):
        raise ValueError(
            f"robot must have revolute joints only, got prismatic={robot.prismatic.tolist()}"
        )
    sa, ca = np.sin(robot.alpha), np.cos(robot.alpha)
    z_prev = np.column_stack([np.zeros(robot.n), sa, ca])  # z_{j-1} seen from frame j
    elbow = np.column_stack([-robot.a, np.zeros(robot.n), np.zeros(robot.n)])
    start = elbow - robot.d[:, None] * z_prev
    return np.stack([start, elbow, np.zeros((robot.n, 3))], axis=1)


def link_frames(robot, q) -> np.ndarray:
    """World frames of the base and of links 1..n *without* the tool transform.

    q: (n,) or (N, n) rad -> (n+1, 4, 4) or (N, n+1, 4, 4).
    """
    qa, single = joints(q, robot.n)
    F = fkine_all(robot, qa).copy()
    F[:, -1] = F[:, -1] @ np.linalg.inv(robot.tool)
    return like(F, single)


def skeleton(robot, q) -> np.ndarray:
    """Polyline through the base, every link's elbow and end, and the tool point.

    q: (n,) or (N, n) rad -> (2n+2, 3) or (N, 2n+2, 3) m, in the world (base) frame: the base
    origin, then (elbow, end) of links 1..n, then the tool point (equal to the last end point when
    ``robot.tool`` is the identity).

    >>> from fruitarm import puma560, QZERO
    >>> skeleton(puma560(), QZERO)[[0, 4, -1]].round(5).tolist()
    [[0.0, 0.0, 0.0], [0.4318, -0.15005, 0.0], [0.4521, -0.15005, 0.4318]]
    """
    qa, single = joints(q, robot.n)
    F = link_frames(robot, qa)  # (N, n+1, 4, 4)
    corners = link_corners(robot)[:, 1:, :]  # (n, 2, 3): elbow, end
    R, p = F[:, 1:, :3, :3], F[:, 1:, :3, 3]  # (N, n, 3, 3), (N, n, 3)
    pts = np.einsum("knij,nmj->knmi", R, corners) + p[:, :, None, :]
    tool = (F[:, -1] @ robot.tool)[:, :3, 3]
    out = np.concatenate(
        [F[:, 0, None, :3, 3], pts.reshape(qa.shape[0], -1, 3), tool[:, None]], axis=1
    )
    return like(out, single)
