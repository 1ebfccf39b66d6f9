"""Forward kinematics and the Jacobian of a standard D-H robot (thesis eq. 2-1 ... 2-3).

All functions take ``q`` of shape ``(n,)`` or ``(N, n)``; ``fkine``, ``fkine_all`` and ``jacob0``
run as compiled kernels (:mod:`fruitarm.kernels._kinematics`), one scalar loop per sample.
"""

from __future__ import annotations

import numpy as np

from . import kernels

__all__ = ["fkine", "fkine_all", "jacob0", "joint_placements"]


def _rz_tz(theta: float, d: float) -> np.ndarray:
    """``Rz(theta) Tz(d)`` (4, 4)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, d], [0, 0, 0, 1.0]])


def _tz_tx_rx(d: float, a: float, alpha: float) -> np.ndarray:
    """``Tz(d) Tx(a) Rx(alpha)`` (4, 4)."""
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[1.0, 0.0, 0.0, a], [0.0, c, -s, 0.0], [0.0, s, c, d], [0, 0, 0, 1.0]])


def joint_placements(robot) -> tuple[np.ndarray, np.ndarray]:
    """The chain split as tree formats place it (URDF, Pinocchio): a joint is placed, then moves
    about its own z axis. ``(origins, rests)``, each (n, 4, 4):

    - ``rests[j]``, the constant part of ``A_j`` after joint ``j``'s motion: ``Tz(d) Tx(a)
      Rx(alpha)`` (revolute), ``Tx(a) Rx(alpha)`` (prismatic);
    - ``origins[j] = rests[j-1] Rz(offset)`` (revolute), ``rests[j-1] Rz(theta) Tz(offset)``
      (prismatic), ``rests[-1] = I``: joint ``j``'s placement in the frame before it (the
      robot's base frame for the first joint; ``robot.base`` not included).

    So ``fkine(q) = base origins[0] M_0(q_0) ... origins[n-1] M_{n-1}(q_{n-1}) rests[n-1] tool``
    with ``M_j`` the joint's rotation ``Rz(q_j)`` or translation ``Tz(q_j)``.

    >>> from fruitarm import dh_robot
    >>> origins, rests = joint_placements(dh_robot([0.0], [1.0], [0.5], offset=[0.1]))
    >>> origins[0][:2, 0].round(4).tolist(), rests[0][:3, 3].tolist()
    ([0.995, 0.0998], [1.0, 0.0, 0.5])
    """
    origins, rests, prev = np.empty((robot.n, 4, 4)), np.empty((robot.n, 4, 4)), np.eye(4)
    for j in range(robot.n):
        if robot.prismatic[j]:
            origins[j] = prev @ _rz_tz(robot.theta[j], robot.offset[j])
            rests[j] = _tz_tx_rx(0.0, robot.a[j], robot.alpha[j])
        else:
            origins[j] = prev @ _rz_tz(robot.offset[j], 0.0)
            rests[j] = _tz_tx_rx(robot.d[j], robot.a[j], robot.alpha[j])
        prev = rests[j]
    return origins, rests


def _run(robot, kernel, one, q, shape):
    """Run a kinematics kernel on q (n,) or (N, n) into a new (N, *shape) output; ``one`` is
    its per-call entry point for a float64 (n,) array (see
    :func:`fruitarm.kernels.one_sample`)."""
    got = kernels.one_sample(robot, q)
    P, BT, _ = got or kernels.params(robot)
    if got:
        out = np.empty(shape)
        if one(P, BT, q, out) == 0:
            return out  # else the checked path below explains
    ins, N, single = kernels.states(robot.n, ("q",), (q,))
    out = np.empty((N,) + shape)
    status = kernels.call(kernel, (P, BT), ins, (), out)
    if status:
        kernels.fail(status, kernel.__name__, robot.n, ("q",), ins, out, (q,))
    return out[0] if single else out


def fkine_all(robot, q) -> np.ndarray:
    """Frames ``0T_j`` of the base (j = 0, including ``robot.base``) and of every link (j = 1..n).

    The last frame includes ``robot.tool``. q: (n,) or (N, n) rad -> (n+1, 4, 4) or
    (N, n+1, 4, 4) (m for the translations).

    >>> from fruitarm import puma560, QZERO
    >>> fkine_all(puma560(), QZERO).shape
    (7, 4, 4)
    """
    return _run(robot, kernels.kin.fkine_all, kernels.one.fkine_all1, q, (robot.n + 1, 4, 4))


def fkine(robot, q) -> np.ndarray:
    """End-effector pose ``T_n = base A_1 ... A_n tool`` (eq. 2-3).

    q: (n,) rad -> (4, 4); (N, n) -> (N, 4, 4).

    >>> from fruitarm import puma560
    >>> fkine(puma560(), [1.0694, 0.0637, -0.9054, 0, 0.8417, -1.0694])[:3, 3].round(4)
    array([0.5, 0.6, 0.3])
    """
    return _run(robot, kernels.kin.fkine, kernels.one.fkine1, q, (4, 4))


def jacob0(robot, q) -> np.ndarray:
    """Geometric Jacobian in the base frame, rows ``[v; w]`` (linear over angular).

    ``v = J qd`` is the velocity of the tool point and ``w`` the angular velocity, in the base
    frame. q: (n,) rad -> (6, n) (m/rad over rad/rad); (N, n) -> (N, 6, n).

    >>> from fruitarm import puma560, QZERO
    >>> jacob0(puma560(), QZERO)[5].round(3)
    array([1., 0., 0., 1., 0., 1.])
    """
    return _run(robot, kernels.kin.jacob0, kernels.one.jacob01, q, (6, robot.n))
