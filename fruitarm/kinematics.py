"""Forward kinematics and the Jacobian of a standard D-H robot (thesis eq. 2-1 ... 2-3).

All functions take ``q`` of shape ``(n,)`` or ``(N, n)`` and are vectorised over ``N``.
"""
from __future__ import annotations

import numpy as np

from .checks import joints, like
from .fastmath import sincos


def link_transforms(robot, q: np.ndarray) -> np.ndarray:
    """Link transforms ``A_j`` of eq. 2-2 for checked ``q`` (N, n) -> (N, n, 4, 4)."""
    theta = np.where(robot.prismatic, robot.theta, q + robot.offset)
    d = np.where(robot.prismatic, q + robot.offset, robot.d)
    st, ct = sincos(theta)
    ca, sa = np.cos(robot.alpha), np.sin(robot.alpha)
    A = np.zeros(q.shape + (4, 4))
    A[..., 0, 0] = ct
    A[..., 0, 1] = -st * ca
    A[..., 0, 2] = st * sa
    A[..., 0, 3] = robot.a * ct
    A[..., 1, 0] = st
    A[..., 1, 1] = ct * ca
    A[..., 1, 2] = -ct * sa
    A[..., 1, 3] = robot.a * st
    A[..., 2, 1] = sa
    A[..., 2, 2] = ca
    A[..., 2, 3] = d
    A[..., 3, 3] = 1.0
    return A


def fkine_all(robot, q) -> np.ndarray:
    """Frames ``0T_j`` of the base (j = 0, including ``robot.base``) and of every link (j = 1..n).

    The last frame includes ``robot.tool``. q: (n,) or (N, n) -> (n+1, 4, 4) or (N, n+1, 4, 4).
    """
    q, single = joints(q, robot.n)
    A = link_transforms(robot, q)
    out = np.empty((q.shape[0], robot.n + 1, 4, 4))
    out[:, 0] = robot.base
    for j in range(robot.n):
        out[:, j + 1] = out[:, j] @ A[:, j]
    out[:, -1] = out[:, -1] @ robot.tool
    return like(out, single)


def fkine(robot, q) -> np.ndarray:
    """End-effector pose ``T_n = base A_1 ... A_n tool`` (eq. 2-3).

    q: (n,) rad -> (4, 4); (N, n) -> (N, 4, 4).

    >>> from fruitarm import puma560
    >>> fkine(puma560(), [1.0694, 0.0637, -0.9054, 0, 0.8417, -1.0694])[:3, 3].round(4)
    array([0.5, 0.6, 0.3])
    """
    q, single = joints(q, robot.n)
    A = link_transforms(robot, q)
    T = np.broadcast_to(robot.base, (q.shape[0], 4, 4))
    for j in range(robot.n):
        T = T @ A[:, j]
    return like(T @ robot.tool, single)


def jacob0(robot, q) -> np.ndarray:
    """Geometric Jacobian in the base frame, rows ``[v; w]`` (linear over angular).

    ``v = J qd`` is the velocity of the tool point and ``w`` the angular velocity, in the base
    frame. q: (n,) -> (6, n); (N, n) -> (N, 6, n).
    """
    q, single = joints(q, robot.n)
    F = fkine_all(robot, q)                     # (N, n+1, 4, 4)
    z = F[:, :-1, :3, 2]                        # joint axes z_{j-1}, (N, n, 3)
    o = F[:, :-1, :3, 3]                        # origins o_{j-1}
    pe = F[:, -1, :3, 3][:, None, :]
    rev = ~robot.prismatic
    Jv = np.where(rev[None, :, None], np.cross(z, pe - o), z)
    Jw = np.where(rev[None, :, None], z, 0.0)
    J = np.concatenate([Jv, Jw], axis=2).transpose(0, 2, 1)
    return like(J, single)
