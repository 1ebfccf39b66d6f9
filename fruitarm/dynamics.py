"""Inverse and forward dynamics of a D-H robot, batch over N samples (thesis chapter 4).

``rne`` is the Toolbox's ``rne``: the rigid-link recursive Newton-Euler torques
(:mod:`fruitarm.rne`) plus, per joint, the motor (armature) inertia ``G^2 Jm qdd`` and the joint
friction of :func:`friction`. ``gravload``, ``inertia``, ``coriolis`` and ``accel`` are built on it
exactly as the Toolbox builds them; ``accel`` is Walker & Orin's method 1, as the thesis states.

Shapes: q, qd, qdd, tau are ``(n,)`` or ``(N, n)`` (rad, rad/s, rad/s^2, N m); results follow the
input (a single sample in, a single sample out).
"""
from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from .checks import joints, like
from .rne import rne_rigid


def _gravity(robot, gravity) -> np.ndarray:
    g = robot.gravity if gravity is None else np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity must be a finite 3-vector (m/s^2), got {gravity!r}")
    return robot.base[:3, :3].T @ g          # into the robot's base frame


def _states(robot, **arrays):
    """Check the named joint arrays; a single sample broadcasts against a batch."""
    names = tuple(arrays)
    out, singles = [], []
    for name, arr in arrays.items():
        a, single = joints(arr, robot.n, name)
        out.append(a)
        singles.append(single)
    N = max(a.shape[0] for a in out)
    for name, a in zip(names, out):
        if a.shape[0] not in (1, N):
            raise ValueError(f"{name} has {a.shape[0]} samples, expected 1 or {N}")
    return [np.broadcast_to(a, (N, robot.n)) for a in out], all(singles)


def friction(robot, qd) -> np.ndarray:
    """Joint friction torque that the motors must supply, ``(n,)`` or ``(N, n)`` N m.

    Two conventions, chosen by ``robot.friction_model`` (B, Tc are referred to the motor):

    - ``"rtb8"`` — Robotics Toolbox releases 7 and 8 (the ``link()``/``robot()`` era of the thesis):
      ``rne`` adds ``G * (B qd + Tc)`` with ``Tc = Tc+`` for ``qd > 0``, ``Tc-`` for ``qd < 0``.
      The viscous term is scaled by ``G``, not ``G^2``, and for a negative gear ratio (Puma joints 1
      and 3) the term has the sign of ``G``: reproduced as the thesis's Toolbox computed it.
    - ``"rtb9"`` — Toolbox 9 and later: ``|G| (|G| B qd + Tc)``, always opposing the motion.

    At ``qd = 0`` both are zero (no Coulomb term), so ``gravload`` and ``inertia`` are unaffected.

    >>> from fruitarm import puma560
    >>> friction(puma560(), [1, 0, 0, 0, 0, 0]).round(3)[:2]
    array([-24.824,   0.   ])
    """
    qd, single = joints(qd, robot.n, "qd")
    tc = np.where(qd > 0, robot.Tc[:, 0], np.where(qd < 0, robot.Tc[:, 1], 0.0))
    if robot.friction_model == "rtb8":
        tau = robot.G * (robot.B * qd + tc)
    else:
        g = np.abs(robot.G)
        tau = g * (g * robot.B * qd + tc)
    return like(tau, single)


def rne(robot, q, qd, qdd, gravity=None) -> np.ndarray:
    """Joint torques for motion (q, qd, qdd): the Toolbox's ``rne`` (q: (n,) or (N, n) -> tau).

    ``tau = rigid RNE (eqs. 2-12 ... 2-31) + G^2 Jm qdd + friction(qd)``. ``gravity`` overrides
    ``robot.gravity`` (acceleration vector, m/s^2, base frame; ``(0, 0, 0)`` for none). Remove the
    motor terms with ``robot.nomotor()`` or friction with ``robot.nofriction()``.

    >>> import numpy as np; from fruitarm import puma560, QREADY
    >>> rne(puma560(), QREADY, np.zeros(6), np.zeros(6)).round(3)[:3]
    array([ 0.   , 35.809,  1.28 ])
    """
    (q, qd, qdd), single = _states(robot, q=q, qd=qd, qdd=qdd)
    tau = rne_rigid(robot, q, qd, qdd, -_gravity(robot, gravity))
    tau += robot.armature * qdd
    if np.any(robot.B) or np.any(robot.Tc):
        tau += friction(robot, qd)
    return like(tau, single)


def gravload(robot, q, gravity=None) -> np.ndarray:
    """Gravity torques ``G(q) = rne(q, 0, 0)``: (n,) or (N, n) N m."""
    q, single = joints(q, robot.n)
    z = np.zeros_like(q)
    return like(rne_rigid(robot, q, z, z, -_gravity(robot, gravity)), single)


def inertia(robot, q) -> np.ndarray:
    """Joint-space inertia matrix ``M(q)`` (A(q) of eq. 2-7) including the armature ``G^2 Jm``.

    Column i is ``rne(q, 0, e_i)`` without gravity, as the Toolbox computes it; all N x n columns
    in one batch. q: (n,) -> (n, n); (N, n) -> (N, n, n).
    """
    q, single = joints(q, robot.n)
    N, n = q.shape
    qq = np.repeat(q, n, axis=0)
    E = np.tile(np.eye(n), (N, 1))
    M = rne_rigid(robot, qq, np.zeros_like(qq), E, np.zeros(3)).reshape(N, n, n).transpose(0, 2, 1)
    M = M + np.diag(robot.armature)
    M = 0.5 * (M + M.transpose(0, 2, 1))      # symmetric to rounding
    return like(M, single)


def velocity_torques(robot, q, qd) -> np.ndarray:
    """Coriolis and centrifugal torques ``rne(q, qd, 0)`` without gravity or friction (N, n)."""
    (q, qd), single = _states(robot, q=q, qd=qd)
    return like(rne_rigid(robot, q, qd, np.zeros_like(q), np.zeros(3)), single)


def coriolis(robot, q, qd) -> np.ndarray:
    """Velocity matrix ``C(q, qd)`` with ``C qd`` = Coriolis + centrifugal torques (n, n) / (N, n, n).

    Built as the Toolbox's ``coriolis``: from ``rne`` at unit velocities ``e_i`` and ``e_i + e_j``
    (friction ignored). ``C`` is not unique; this one is ``C_ij = sum_k c_ijk qd_k`` with the
    symmetric velocity-product coefficients split evenly, so ``C qd`` is exact.
    """
    (q, qd), single = _states(robot, q=q, qd=qd)
    N, n = q.shape
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    units = np.concatenate([np.eye(n)] + ([np.array([np.eye(n)[i] + np.eye(n)[j] for i, j in pairs])]
                                          if pairs else []))
    K = units.shape[0]
    h = rne_rigid(robot, np.repeat(q, K, axis=0), np.tile(units, (N, 1)), np.zeros((N * K, n)),
                  np.zeros(3)).reshape(N, K, n)
    sq = h[:, :n]                                         # h(e_i): coefficient of qd_i^2, (N, i, row)
    C = sq.transpose(0, 2, 1) * qd[:, None, :]
    for k, (i, j) in enumerate(pairs):
        cij = h[:, n + k] - sq[:, i] - sq[:, j]           # coefficient of qd_i qd_j, (N, row)
        C[:, :, i] += 0.5 * cij * qd[:, j:j + 1]
        C[:, :, j] += 0.5 * cij * qd[:, i:i + 1]
    return like(C, single)


def accel(robot, q, qd, tau) -> np.ndarray:
    """Forward dynamics ``qdd = M(q)^-1 (tau - rne(q, qd, 0))`` (Walker & Orin method 1).

    As in the Toolbox, ``M`` includes the armature and ``rne(q, qd, 0)`` gravity and friction.
    q, qd, tau: (n,) or (N, n) -> qdd of the same shape.
    """
    (q, qd, tau), single = _states(robot, q=q, qd=qd, tau=tau)
    h = rne(robot, q, qd, np.zeros_like(q))
    M = inertia(robot, q)
    return like(np.linalg.solve(M, (tau - h)[..., None])[..., 0], single)


def kinetic_energy(robot, q, qd) -> np.ndarray:
    """``0.5 qd^T M(q) qd`` (armature included), (N,) J or a float."""
    (q, qd), single = _states(robot, q=q, qd=qd)
    e = 0.5 * np.einsum("ni,nij,nj->n", qd, inertia(robot, q), qd)
    return e[0] if single else e


def potential_energy(robot, q, gravity=None) -> np.ndarray:
    """Gravitational potential energy ``-sum_j m_j g . c_j`` of the link centres of mass, (N,) J."""
    from .kinematics import fkine_all

    q, single = joints(q, robot.n)
    g = robot.gravity if gravity is None else np.asarray(gravity, float)
    F = fkine_all(robot.replace(tool=np.eye(4)), q)[:, 1:]          # (N, n, 4, 4)
    c = np.einsum("njab,jb->nja", F[..., :3, :3], robot.com) + F[..., :3, 3]
    e = -np.einsum("j,nja,a->n", robot.mass, c, g)
    return e[0] if single else e


class FdynResult(NamedTuple):
    """Forward-dynamics trajectory: times (M,) s, q (M, n) rad, qd (M, n) rad/s."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray


def fdyn(robot, t, q0, qd0, torque: Callable | None = None, *, rtol=1e-9, atol=1e-10,
         method="RK45", max_step=np.inf) -> FdynResult:
    """Integrate the forward dynamics (scipy ``solve_ivp``) under a torque law.

    t: the final time (s), or a time vector (M,) at which to report the state (starting at t[0]).
    torque: ``torque(t, q, qd) -> (n,)`` N m, or None for zero torque (free motion under gravity).
    Coulomb friction makes the right-hand side discontinuous at qd = 0; use
    ``robot.nofriction()`` for smooth integration, as the Toolbox's documentation advises.
    """
    from scipy.integrate import solve_ivp

    q0, _ = joints(q0, robot.n, "q0")
    qd0, _ = joints(qd0, robot.n, "qd0")
    tv = np.atleast_1d(np.asarray(t, dtype=float))
    if tv.size == 1:
        if not (np.isfinite(tv[0]) and tv[0] > 0):
            raise ValueError(f"t must be a positive final time, got {t!r}")
        span, t_eval = (0.0, float(tv[0])), None
    else:
        if not np.all(np.isfinite(tv)) or np.any(np.diff(tv) <= 0):
            raise ValueError("t must be a strictly increasing finite time vector")
        span, t_eval = (float(tv[0]), float(tv[-1])), tv
    n = robot.n

    def rhs(time, x):
        q, qd = x[:n], x[n:]
        tau = np.zeros(n) if torque is None else np.asarray(torque(time, q, qd), dtype=float)
        return np.concatenate([qd, accel(robot, q, qd, tau)])

    sol = solve_ivp(rhs, span, np.concatenate([q0[0], qd0[0]]), method=method, t_eval=t_eval,
                    rtol=rtol, atol=atol, max_step=max_step)
    if not sol.success:
        raise RuntimeError(f"fdyn: integration failed at t={sol.t[-1]:.6g} s: {sol.message}")
    return FdynResult(sol.t, sol.y[:n].T.copy(), sol.y[n:].T.copy())
