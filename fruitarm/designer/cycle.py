"""The pick cycle of the designed arm (thesis Ch. 5, Figures 5-9 and 5-11).

Fruit after fruit: from the ready pose to the fruit, a pause for the end-effector, back to the
ready pose. As the thesis's Toolbox programs (Ch. 3 and 4) did it:

- **inverse kinematics** (the "Inverse Kinematics" plot): a straight line in Cartesian space,
  ``ctraj(T_ready, transl(p), length(t))`` with the constant-speed path of Toolbox releases 7/8
  (:func:`fruitarm.trajectory.ctraj` ``s="linear"``), solved by the numerical ``ikine``
  (:func:`fruitarm.ik.ikine`, position only: the arm has three joints) warm-started from the
  ready pose, sample by sample; the return leg likewise from the fruit;
- **inverse dynamics** (the "Inverse Dynamics" plot, Tables 5-1, 5-2): the joint-space quintic
  ``[q, qd, qdd] = jtraj(qready, qreach, t)`` to the ikine solution ``qreach`` and back,
  ``tau = rne(arm, q, qd, qdd)`` (:func:`fruitarm.dynamics.rne`: rigid links plus the motor
  inertia ``Jm G^2``; the arm has no friction); during the pause ``tau = gravload(qreach)``.

Time: each leg uses the thesis's ``t = [0:0.056:2]`` (36 samples, 1.96 s, ``data/thesis``); the
pause lasts ``round(1 s / 0.056 s)`` = 18 samples ("it pauses for a second", Ch. 3). One pick is
36 + 18 + 36 = 90 samples = 5.04 s ("each pick spends almost 5 seconds"), five picks 25.2 s.
The peak torque of a pick is that of its approach leg: the return leg is the same motion
reversed in time (same ``|tau|``) and the pause holds the approach's final, static torque.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..batch import RobotBatch, rne_batch_params
from ..dynamics import gravload, rne
from ..ik import IKError, ikine
from ..models import thesis_pause, thesis_time
from ..trajectory import ctraj, jtraj, transl
from .arm import qready3
from .reach import Reach, reach_angles

PHASES = ("approach", "pause", "return")


def _time(t) -> np.ndarray:
    t = thesis_time() if t is None else np.asarray(t, dtype=float)
    if (
        t.ndim != 1
        or t.size < 2
        or not np.all(np.isfinite(t))
        or np.any(np.diff(t) <= 0)
        or t[0] != 0
    ):
        raise ValueError(
            f"t must be a strictly increasing time vector from 0 s, got shape {t.shape}"
        )
    return t


def _ready(qready) -> np.ndarray:
    """``qready`` (n,) rad, default the designed arm's ready pose :func:`.arm.qready3`."""
    return qready3() if qready is None else np.asarray(qready, dtype=float)


def approach(qreach, t=None, qready=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic ``jtraj(qready, qreach, t)`` to F targets at once.

    qreach: (F, n) rad -> q, qd, qdd each (F, M, n) (rad, rad/s, rad/s^2), M = len(t).
    """
    t = _time(t)
    Q = np.atleast_2d(np.asarray(qreach, dtype=float))
    F, n = Q.shape
    q0 = np.broadcast_to(_ready(qready), (F, n))
    q, qd, qdd = jtraj(q0.ravel(), Q.ravel(), t)  # one call: F*n independent joints
    shape = (t.size, F, n)
    q, qd, qdd = (x.reshape(shape).transpose(1, 0, 2) for x in (q, qd, qdd))
    return q, qd, qdd


def approach_torques(robot, qreach, t=None, qready=None) -> np.ndarray:
    """Joint torques of the approach legs (F, M, n) N m; NaN rows for NaN targets."""
    Q = np.atleast_2d(np.asarray(qreach, dtype=float))
    ok = np.all(np.isfinite(Q), axis=1)
    t = _time(t)
    out = np.full((Q.shape[0], t.size, robot.n), np.nan)
    if np.any(ok):
        q, qd, qdd = approach(Q[ok], t, qready)
        k = q.shape[0] * q.shape[1]
        tau = rne(robot, q.reshape(k, -1), qd.reshape(k, -1), qdd.reshape(k, -1))
        out[ok] = tau.reshape(q.shape)
    return out


def _legs(Q, t, qready) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The approach legs to F targets Q (F, n) as one sample array each, time-major: q, qd, qdd
    (M F, n), sample ``m F + f`` at time ``t[m]`` of target f (jtraj's own layout, no copy)."""
    F, n = Q.shape
    q0 = np.broadcast_to(_ready(qready), (F, n))
    q, qd, qdd = jtraj(q0.ravel(), Q.ravel(), t)
    return q.reshape(-1, n), qd.reshape(-1, n), qdd.reshape(-1, n)


def peak_torques(robot, qreach, t=None, qready=None) -> np.ndarray:
    """Peak ``|tau|`` of picking each target, (F, n) N m (the thesis's ``max(abs(tau))``) over
    the approach legs of :func:`approach_torques`; NaN rows for NaN targets."""
    Q = np.atleast_2d(np.asarray(qreach, dtype=float))
    t = _time(t)
    out = np.full((Q.shape[0], robot.n), np.nan)
    ok = np.all(np.isfinite(Q), axis=1)
    if np.any(ok):
        tau = rne(robot, *_legs(Q[ok], t, qready))
        out[ok] = np.abs(tau.reshape(t.size, -1, robot.n)).max(axis=0)
    return out


def peak_torques_batch(batch: RobotBatch, qreach, t=None, qready=None, chunk: int = 256):
    """:func:`peak_torques` of N robots at once, robot i of ``batch`` (a
    :class:`~fruitarm.batch.RobotBatch`, e.g. :func:`.arm.scaled_arms`) picking target i:
    qreach (N, n) rad -> (N, n) N m (NaN rows for NaN targets). One batch RNE over robots per
    ``chunk`` targets (``chunk * len(t)`` samples: memory stays bounded for any N, and a chunk's
    arrays stay in the cache: 256 measured best of 32 ... 1024); equal to
    ``peak_torques(robot_i, qreach[i])`` up to the last bit of a sin/cos (~1e-16 relative).

    >>> from fruitarm.designer.arm import scaled_arm, scaled_arms
    >>> Q = np.array([[0.3, -0.2, 0.9], [-0.1, 0.4, 0.2]])
    >>> ref = [peak_torques(scaled_arm(a), q[None])[0] for a, q in zip((0.5, 1.2), Q)]
    >>> bool(np.allclose(peak_torques_batch(scaled_arms([0.5, 1.2]), Q), ref, rtol=1e-14))
    True
    """
    if not isinstance(batch, RobotBatch):
        raise TypeError(f"batch must be a RobotBatch, got {type(batch).__name__}")
    n, N = batch.body.shape[1], batch.N
    Q = np.atleast_2d(np.asarray(qreach, dtype=float))
    if Q.shape != (N, n):
        raise ValueError(f"qreach must have shape ({N}, {n}) for the batch, got {Q.shape}")
    if int(chunk) < 1:
        raise ValueError(f"chunk must be at least 1 target, got {chunk!r}")
    t = _time(t)
    M = t.size
    out = np.full((N, n), np.nan)
    ok = np.flatnonzero(np.all(np.isfinite(Q), axis=1))
    for s in range(0, ok.size, int(chunk)):
        k = ok[s : s + int(chunk)]
        robots = batch.take(np.tile(k, M))  # sample (m, i): time m of target k[i]
        tau = rne_batch_params(robots, *_legs(Q[k], t, qready))
        out[k] = np.abs(tau.reshape(M, k.size, n)).max(axis=0)
    return out


IK_METHODS = ("numeric", "closed")


def ik_path(robot, p, q0, t=None, ik: str = "numeric") -> np.ndarray:
    """Joint angles along ``ctraj(fkine(q0), transl(p), length(t))`` (linear, Toolbox 7/8),
    (M, n) rad: ``ik="numeric"`` the thesis's warm-started ``ikine``; ``"closed"`` the closed
    form of :func:`.reach.reach_angles` at each sample (the same branch the warm start converges
    to, ~20x faster; ValueError for an arm with offsets or a line leaving the workspace)."""
    if ik not in IK_METHODS:
        raise ValueError(f"ik must be one of {IK_METHODS}, got {ik!r}")
    t = _time(t)
    T = ctraj(robot.fkine(q0), transl(*np.asarray(p, dtype=float)), t.size, s="linear")
    if ik == "closed":
        r = reach_angles(robot, T[:, :3, 3])
        if not np.all(r.reachable):
            raise ValueError("the straight line leaves the workspace")
        return r.q
    return ikine(robot, T[:, :3, 3], q0=q0, position_only=True)


def solve_reach(robot, points, qready=None, t=None) -> Reach:
    """Joint angles at points (N, 3) m: closed form (:func:`.reach.reach_angles`) for the
    offset-free arm, else the end of the warm-started ``ikine`` path (NaN where it fails)."""
    P = np.atleast_2d(np.asarray(points, dtype=float))
    if P.ndim != 2 or P.shape[1] != 3 or not np.all(np.isfinite(P)):
        raise ValueError(
            f"points must be finite (N, 3) positions in m, got shape {np.shape(points)}"
        )
    try:
        return reach_angles(robot, P)
    except ValueError:  # an arm with offsets: no closed form, use ikine
        pass
    q = np.full((len(P), robot.n), np.nan)
    for i, p in enumerate(P):
        try:
            q[i] = ik_path(robot, p, _ready(qready), t)[-1]
        except IKError:  # this fruit is out of reach: a NaN row
            pass
    ok = np.all(np.isfinite(q), axis=1)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    with np.errstate(invalid="ignore"):
        inside = ok & np.all((q >= lo) & (q <= hi), axis=1)
    return Reach(q, ok, inside)


class PickCycle(NamedTuple):
    """One pick cycle over F fruits, K samples in all.

    t (K,) s; q, qd, qdd (K, n) rad, rad/s, rad/s^2 of the jtraj motion; tau (K, n) N m;
    q_ik (K, n) rad of ikine along the straight lines (the IK plot); fruit (K,) int index of the
    fruit being picked; phase (K,) int index into :data:`PHASES`; qreach (F, n) rad; names (F,).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    q_ik: np.ndarray
    fruit: np.ndarray
    phase: np.ndarray
    qreach: np.ndarray
    names: tuple

    def peak(self) -> np.ndarray:
        """Peak ``|tau|`` per fruit and joint (F, n) N m."""
        return np.array(
            [np.abs(self.tau[self.fruit == i]).max(axis=0) for i in range(len(self.names))]
        )


def _ik_legs(robot, p, p_ready, qready, t, ik):
    """The ik paths to the fruit and back, closed form first if asked (see :func:`pick_cycle`)."""
    if ik == "closed":
        try:
            go = ik_path(robot, p, qready, t, "closed")
            return go, ik_path(robot, p_ready, go[-1], t, "closed")
        except ValueError:
            pass
    elif ik not in IK_METHODS:
        raise ValueError(f"ik must be one of {IK_METHODS}, got {ik!r}")
    go = ik_path(robot, p, qready, t)
    return go, ik_path(robot, p_ready, go[-1], t)


def _leg(robot, q0, q1, t):
    """jtraj leg q0 -> q1 and its torques: (q, qd, qdd, tau), each (M, n)."""
    q, qd, qdd = jtraj(q0, q1, t)
    return q, qd, qdd, rne(robot, q, qd, qdd)


def pick_cycle(
    robot, points, names=None, *, t=None, pause=None, qready=None, ik: str = "numeric"
) -> PickCycle:
    """The Figure 5-9 sequence for fruits ``points`` (F, 3) m in the world frame (see module doc).

    ik: how the straight-line paths are solved (:func:`ik_path`); ``"closed"`` falls back to
    ``"numeric"`` where the closed form does not apply (an arm with offsets, a line leaving the
    workspace). Raises ValueError naming the fruit if the numerical ikine cannot reach it.
    """
    t = _time(t)
    P = np.atleast_2d(np.asarray(points, dtype=float))
    if P.size == 0:
        raise ValueError("no fruits to pick: points is empty")
    names = tuple(names) if names is not None else tuple(f"fruit {i + 1}" for i in range(len(P)))
    if len(names) != len(P):
        raise ValueError(f"names has {len(names)} entries for {len(P)} points")
    pause = thesis_pause() if pause is None else float(pause)
    if not (np.isfinite(pause) and pause >= 0):
        raise ValueError(f"pause must be a finite time >= 0 s, got {pause!r}")
    dt = float(t[1] - t[0])
    n_p = int(round(pause / dt))
    qready = _ready(qready)
    p_ready = robot.fkine(qready)[:3, 3]
    seg_t = np.concatenate([t, t[-1] + dt * np.arange(1, n_p + 1), t[-1] + dt * (n_p + 1) + t])
    period = seg_t[-1] + dt
    keys = ("t", "q", "qd", "qdd", "tau", "q_ik", "fruit", "phase")
    parts: dict[str, list] = {k: [] for k in keys}
    qreach = []
    for i, (p, name) in enumerate(zip(P, names)):
        try:
            ik_go, ik_back = _ik_legs(robot, p, p_ready, qready, t, ik)
        except ValueError as exc:
            raise ValueError(
                f"{name}: fruit at {p.round(3).tolist()} m cannot be reached ({exc})"
            ) from None
        qr = ik_go[-1]
        go, back = _leg(robot, qready, qr, t), _leg(robot, qr, qready, t)
        hold_q = np.tile(qr, (n_p, 1))
        hold = (hold_q, np.zeros_like(hold_q), np.zeros_like(hold_q), gravload(robot, hold_q))
        for k, j in zip(("q", "qd", "qdd", "tau"), range(4)):
            parts[k].append(np.concatenate([go[j], hold[j], back[j]]))
        parts["q_ik"].append(np.concatenate([ik_go, hold_q, ik_back]))
        parts["t"].append(i * period + seg_t)
        parts["fruit"].append(np.full(seg_t.size, i))
        parts["phase"].append(np.repeat([0, 1, 2], [t.size, n_p, t.size]))
        qreach.append(qr)
    cat = {k: np.concatenate(v) for k, v in parts.items()}
    return PickCycle(qreach=np.array(qreach), names=names, **cat)


__all__ = [
    "IK_METHODS",
    "PHASES",
    "PickCycle",
    "approach",
    "approach_torques",
    "ik_path",
    "peak_torques",
    "peak_torques_batch",
    "pick_cycle",
    "solve_reach",
]
