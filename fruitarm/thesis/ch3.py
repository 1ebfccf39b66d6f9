"""The thesis's chapter-3 examples (forward and inverse kinematics of the Puma 560) as pipelines:
each runs the same sequence of Toolbox calls as the thesis's MATLAB listing and returns the arrays
(a NamedTuple), so the book's notebooks, the tests and the reproduction report compute them one
way only.

Every input comes from ``data/thesis/results.csv`` (the time vector, ``qready``, the example
points and joint angles). Reproduced Toolbox behaviour (releases 7/8, which the listings use):

- ``t = [0:0.056:2]`` has 36 samples and ends at 1.96 s, so every motion lasts 1.96 s;
- ``jtraj`` is the Toolbox's quintic (the thesis calls it "7th order"), zero boundary velocities;
- ``ctraj(T0, T1, n)`` interpolates at constant speed (``s="linear"``);
- ``ikine`` starts from ``q = 0`` and warm-starts along the path.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..ik import ikine
from ..models import puma560, qready, thesis_pause, thesis_time
from ..models.results import thesis_vector
from ..trajectory import ctraj, jtraj, transl

__all__ = [
    "fit_degree",
    "fk_example",
    "FKExample",
    "ik_example",
    "IKExample",
    "matching_branch",
    "reach_pause_return",
    "reach_pose",
]


class FKExample(NamedTuple):
    """``puma560ForwK(qreach)``: t (N,) s; q, qd, qdd (N, 6) rad, rad/s, rad/s^2; T (N, 4, 4);
    p (N, 3) m the end-effector path; qready, qreach (6,) rad."""

    t: np.ndarray
    qready: np.ndarray
    qreach: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    T: np.ndarray
    p: np.ndarray


def fk_example(robot=None, qreach=None) -> FKExample:
    """The forward-kinematics example: ``q = jtraj(qready, qreach, t); T = fkine(puma560, q)``.

    ``qreach`` defaults to the thesis's ``[1.0694 0.0637 -0.9054 0 0.8417 -1.0694]``; the thesis
    reports ``preach = T(:, 4, 36) = [0.5 0.6 0.3]``.

    >>> ex = fk_example()
    >>> ex.p[-1].round(4)
    array([0.5, 0.6, 0.3])
    """
    robot = puma560() if robot is None else robot
    qreach = thesis_vector("ch3.fk.qreach") if qreach is None else np.asarray(qreach, dtype=float)
    t = thesis_time()
    q, qd, qdd = jtraj(qready(), qreach, t)
    T = robot.fkine(q)
    return FKExample(t, np.array(qready()), qreach, q, qd, qdd, T, T[:, :3, 3])


class IKExample(NamedTuple):
    """``puma560InverK(preach)``: t (N,) s; T0, T1 (4, 4) ready and goal poses; path_reach,
    path_return (N, 4, 4); q_reach, q_return (N, 6) rad; t_cycle, q_cycle the pick cycle (reach,
    pause, return), p_cycle (2N, 3) m its end-effector path and t_pause (start, end) s of the
    pause at the goal."""

    t: np.ndarray
    T0: np.ndarray
    T1: np.ndarray
    path_reach: np.ndarray
    path_return: np.ndarray
    q_reach: np.ndarray
    q_return: np.ndarray
    t_cycle: np.ndarray
    q_cycle: np.ndarray
    p_cycle: np.ndarray
    t_pause: tuple


def reach_pause_return(t, q_reach, q_return, pause: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Reach, pause, return as one joint trajectory: the reach samples at ``t`` (N,) s, then the
    return samples at ``t[-1] + pause + t``; the arm holds the goal pose for ``pause`` s between.

    q_reach, q_return: (N, n) rad -> (t_cycle (2N,) s, q_cycle (2N, n) rad).

    >>> tc, qc = reach_pause_return([0.0, 1.0], [[0.0], [1.0]], [[1.0], [0.0]], pause=1.0)
    >>> tc.tolist(), qc.ravel().tolist()
    ([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 1.0, 0.0])
    """
    t = np.asarray(t, dtype=float)
    qa, qb = np.asarray(q_reach, dtype=float), np.asarray(q_return, dtype=float)
    if qa.shape != qb.shape or qa.ndim != 2 or qa.shape[0] != t.shape[0]:
        raise ValueError(
            f"q_reach and q_return must both be (N, n) with N = len(t) = {t.shape[0]}, "
            f"got {qa.shape} and {qb.shape}"
        )
    if not (np.isfinite(pause) and pause >= 0):
        raise ValueError(f"pause must be >= 0 s, got {pause}")
    return np.concatenate([t, t[-1] + pause + t - t[0]]), np.concatenate([qa, qb])


def _reach_path(robot, preach, n: int):
    """``T0 = fkine(qready)``, ``T1 = transl(preach)``, ``ctraj(T0, T1, n)`` (constant speed, as
    Toolbox 7/8) and its warm-started ikine: the reach half of ``puma560InverK``."""
    T0, T1 = robot.fkine(qready()), transl(*np.asarray(preach, dtype=float))
    path = ctraj(T0, T1, n, s="linear")
    return T0, T1, path, ikine(robot, path)


def ik_example(robot=None, preach=None, pause: float | None = None) -> IKExample:
    """The inverse-kinematics example, as ``puma560InverK``: ``T0 = fkine(qready)``,
    ``T1 = transl(preach)``, ``TR01 = ctraj(T0, T1, length(t))``, ``TR10 = ctraj(T1, T0, ...)``,
    ``q = ikine(puma560, TR01)``, ``qq = ikine(puma560, TR10)``; the thesis reports ``q(36, :)``.

    ``preach`` defaults to the thesis's [0.414, -0.203, 0.597] m. The pick cycle pauses ``pause``
    s at the goal (default :func:`thesis_pause`), as the thesis's text describes (Figure 3-9).

    >>> ex = ik_example()
    >>> ex.q_reach[-1].round(4) + 0.0
    array([-0.1244,  0.3955, -0.4354,  0.    ,  0.0399,  0.1244])
    """
    robot = puma560() if robot is None else robot
    preach = thesis_vector("ch3.ik.p") if preach is None else np.asarray(preach, dtype=float)
    t = thesis_time()
    T0, T1, path_reach, q_reach = _reach_path(robot, preach, len(t))
    path_return = ctraj(T1, T0, len(t), s="linear")
    q_return = ikine(robot, path_return)
    pause = thesis_pause() if pause is None else pause
    t_cycle, q_cycle = reach_pause_return(t, q_reach, q_return, pause)
    p_cycle = np.concatenate([path_reach[:, :3, 3], path_return[:, :3, 3]])
    t_pause = (float(t_cycle[len(t) - 1]), float(t_cycle[len(t)]))
    return IKExample(
        t, T0, T1, path_reach, path_return, q_reach, q_return, t_cycle, q_cycle, p_cycle, t_pause
    )


def matching_branch(solutions, q, atol: float = 1e-6) -> int:
    """Row of ``solutions`` (S, n) rad (e.g. :func:`fruitarm.ikine_all`) equal to ``q`` (n,) rad
    up to multiples of 2 pi; -1 if none matches within ``atol`` rad.

    >>> matching_branch([[0.0, 1.0], [0.5, -3.0]], [0.5, 2 * np.pi - 3.0])
    1
    """
    S, q = np.asarray(solutions, dtype=float), np.asarray(q, dtype=float)
    d = np.abs(np.angle(np.exp(1j * (S - q))))
    ok = np.all(d <= atol, axis=1)
    return int(np.argmax(ok)) if ok.any() else -1


def fit_degree(t, y, max_degree: int = 9, rtol: float = 1e-9) -> int:
    """Lowest polynomial degree that fits every column of ``y`` (N,) or (N, k) against ``t`` (N,)
    to ``rtol`` of the column's range: 5 for the Toolbox's ``jtraj`` (a quintic).

    >>> t = np.linspace(0, 1, 20)
    >>> fit_degree(t, 3 * t**5 - t**2)
    5
    """
    t = np.asarray(t, dtype=float)
    Y = np.asarray(y, dtype=float).reshape(len(t), -1)
    scale = np.maximum(np.maximum(np.ptp(Y, axis=0), np.abs(Y).max(axis=0)), 1e-300)
    x = (t - t.mean()) / max(np.ptp(t), 1e-300)
    for deg in range(min(max_degree, len(t) - 1) + 1):
        V = np.vander(x, deg + 1)
        res = Y - V @ np.linalg.lstsq(V, Y, rcond=None)[0]
        if np.all(np.abs(res).max(axis=0) <= rtol * scale):
            return deg
    raise ValueError(f"y is not a polynomial of degree <= {max_degree} in t (rtol={rtol})")


def reach_pose(robot, preach) -> np.ndarray:
    """``qreach = puma560InverK(preach)``: the last ikine solution along the straight line from
    the ready pose to ``transl(preach)`` (36 steps, whatever the later motion's duration). (6,)
    rad.
    """
    return _reach_path(robot, preach, len(thesis_time()))[3][-1]
