"""Inverse and forward dynamics of a D-H robot, batch over N samples (thesis chapter 4).

``rne`` is the Toolbox's ``rne``: the rigid-link recursive Newton-Euler torques
(:func:`fruitarm.kernels._dynamics.rne_core`, eqs. 2-12 ... 2-31) plus, per joint, the motor
(armature) inertia ``G^2 Jm qdd`` and the joint
friction of :func:`friction`. ``gravload``, ``inertia``, ``coriolis`` and ``accel`` are built on it
exactly as the Toolbox builds them; ``accel`` is Walker & Orin's method 1, as the thesis states.

Shapes: q, qd, qdd, tau are ``(n,)`` or ``(N, n)`` (rad, rad/s, rad/s^2, N m); results follow the
input (a single sample in, a single sample out). Batches over robots (every sample its own
inertial parameters): :mod:`fruitarm.batch`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from . import kernels
from .checks import joints, reals
from .kinematics import fkine_all
from .stickslip import integrate

__all__ = [
    "accel",
    "coriolis",
    "fdyn",
    "FdynResult",
    "friction",
    "gravload",
    "inertia",
    "kinetic_energy",
    "potential_energy",
    "rne",
    "velocity_torques",
]


def _gravity(robot, g0, gravity) -> np.ndarray:
    """The base acceleration standing for ``gravity`` (m/s^2, world frame; None: the robot's,
    ``g0``)."""
    if gravity is None:
        return g0
    g = np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity must be a finite 3-vector (m/s^2), got {gravity!r}")
    return np.array(-(robot.base[:3, :3].T @ g))  # into the robot's base frame


def _run(P, what, kernel, head, names, values, tail, shape):
    """Check the joint arrays, run ``kernel`` into a new (N, *shape) output, raise its errors."""
    n = P.shape[0]
    ins = kernels.single(n, values)
    if ins is not None:  # one sample: a few us of Python around the kernel
        out = np.empty((1,) + shape)
        if kernel(*head, *ins, *tail, out) == 0:
            return out[0]  # else: the checked path below raises the error
    ins, N, single = kernels.states(n, names, values)
    out = np.empty((N,) + shape)
    status = kernels.call(kernel, head, ins, tail, out)
    if status:
        kernels.fail(status, what, n, names, ins, out, values)
    return out[0] if single else out


def friction(robot, qd) -> np.ndarray:
    """Joint friction torque that the motors must supply, ``(n,)`` or ``(N, n)`` N m.

    The model is ``robot.friction_model``, one of :data:`fruitarm.friction.MODELS` (B, Tc are
    referred to the motor); the two of the Toolbox:

    - ``"rtb8"`` — Robotics Toolbox releases 7 and 8 (the ``link()``/``robot()`` era of the
      thesis):
      ``rne`` adds ``G * (B qd + Tc)`` with ``Tc = Tc+`` for ``qd > 0``, ``Tc-`` for ``qd < 0``.
      The viscous term is scaled by ``G``, not ``G^2``, and for a negative gear ratio (Puma joints
      1
      and 3) the term has the sign of ``G``: reproduced as the thesis's Toolbox computed it.
    - ``"rtb9"`` — Toolbox 9 and later: ``|G| (|G| B qd + Tc)``, always opposing the motion.

    At rest both are zero (no Coulomb term), so ``gravload`` and ``inertia`` are unaffected. A
    joint is at rest for ``|qd| <= 1e-12`` rad/s (:data:`fruitarm.friction.QD_REST`): a smaller
    speed is the round-off of a joint that does not move, which the Toolbox (no dead band) would
    answer with the full Coulomb torque (the chapter-4 example's joint 4).

    >>> from fruitarm import puma560
    >>> friction(puma560(), [1, 0, 0, 0, 0, 0]).round(3)[:2]
    array([-24.824,   0.   ])
    """
    P = kernels.params(robot)[0]
    return _run(P, "friction", kernels.dyn.friction, (P,), ("qd",), (qd,), (), (robot.n,))


def rne(robot, q, qd, qdd, gravity=None) -> np.ndarray:
    """Joint torques for motion (q, qd, qdd): the Toolbox's ``rne`` (q: (n,) or (N, n) -> tau).

    ``tau = rigid RNE (eqs. 2-12 ... 2-31) + G^2 Jm qdd + friction(qd)``. ``gravity`` overrides
    ``robot.gravity`` (acceleration vector, m/s^2, world frame: the one ``robot.base`` places
    the robot in; ``(0, 0, 0)`` for none). Remove the
    motor terms with ``robot.nomotor()`` or friction with ``robot.nofriction()``. A result that
    overflows (e.g. ``qd = 1e200``) is an error naming the input.

    >>> import numpy as np; from fruitarm import puma560, QREADY
    >>> rne(puma560(), QREADY, np.zeros(6), np.zeros(6)).round(3)[:3]
    array([ 0.   , 35.809,  1.28 ])
    """
    one = kernels.one_sample3(robot, q, qd, qdd)
    P, _, g = one or kernels.params(robot)
    if gravity is not None:
        g = _gravity(robot, g, gravity)
    if one:
        out = np.empty(P.shape[0])
        if kernels.one.rne1(P, q, qd, qdd, g, True, out) == 0:
            return out  # else the checked path below explains
    return _run(
        P,
        "rne",
        kernels.soa.rne,
        (P, P, P, P, 0),
        ("q", "qd", "qdd"),
        (q, qd, qdd),
        (g, True),
        (P.shape[0],),
    )


def gravload(robot, q, gravity=None) -> np.ndarray:
    """Gravity torques ``G(q) = rne(q, 0, 0)``: q (n,) or (N, n) rad -> (n,) or (N, n) N m.

    Computed by the Newton-Euler recursion with the terms that vanish at rest left out
    (:func:`fruitarm.kernels._dynamics.gravity_core`): the same torques, in 2/3 of the time.

    >>> from fruitarm import puma560, QREADY
    >>> gravload(puma560(), QREADY).round(3)[:3]
    array([ 0.   , 35.809,  1.28 ])
    """
    one = kernels.one_sample(robot, q)
    P, _, g = one or kernels.params(robot)
    if gravity is not None:
        g = _gravity(robot, g, gravity)
    if one:
        out = np.empty(P.shape[0])
        if kernels.one.gravload1(P, q, g, out) == 0:
            return out
    return _run(
        P, "gravload", kernels.soa.gravload, (P, P, P, P, 0), ("q",), (q,), (g,), (P.shape[0],)
    )


def inertia(robot, q) -> np.ndarray:
    """Joint-space inertia matrix ``M(q)`` (A(q) of eq. 2-7) including the armature ``G^2 Jm``.

    The Toolbox builds column i as ``rne(q, 0, e_i)`` without gravity (n Newton-Euler passes);
    here the composite-rigid-body algorithm gives the same matrix (to rounding, ~1e-16 relative)
    in about the work of one pass (:func:`fruitarm.kernels._mass.inertia_one`).
    q: (n,) rad -> (n, n) kg m^2; (N, n) -> (N, n, n).

    >>> from fruitarm import puma560, QREADY
    >>> float(inertia(puma560(), QREADY)[5, 5].round(4))
    0.1941
    """
    one = kernels.one_sample(robot, q)
    P = (one or kernels.params(robot))[0]
    n = P.shape[0]
    if one:
        out = np.empty((n, n))
        if kernels.one.inertia1(P, q, out) == 0:
            return out
    return _run(P, "inertia", kernels.soa.inertia, (P, P, P, P, 0), ("q",), (q,), (), (n, n))


def velocity_torques(robot, q, qd) -> np.ndarray:
    """Coriolis and centrifugal torques ``rne(q, qd, 0)`` without gravity or friction (N, n) N m.

    >>> from fruitarm import puma560, QZERO
    >>> velocity_torques(puma560(), QZERO, [0, 1, 0, 0, 0, 0]).round(3)[[0, 2]]
    array([-0.824,  0.762])
    """
    P = kernels.params(robot)[0]
    z, g = kernels.zeros(robot.n), np.zeros(3)
    return _run(
        P,
        "velocity_torques",
        kernels.soa.rne,
        (P, P, P, P, 0),
        ("q", "qd"),
        (q, qd),
        (z, g, False),
        (robot.n,),
    )


def coriolis(robot, q, qd) -> np.ndarray:
    """Velocity matrix ``C(q, qd)``: ``C qd`` = Coriolis + centrifugal torques, (n, n) / (N, n, n).

    Built as the Toolbox's ``coriolis``: from ``rne`` at unit velocities ``e_i`` and ``e_i + e_j``
    (friction ignored). ``C`` is not unique; this one is ``C_ij = sum_k c_ijk qd_k`` with the
    symmetric velocity-product coefficients split evenly, so ``C qd`` is exact.
    q rad, qd rad/s -> N m s.

    >>> import numpy as np; from fruitarm import puma560, QZERO
    >>> qd = np.array([0, 1.0, 0, 0, 0, 0])
    >>> (coriolis(puma560(), QZERO, qd) @ qd).round(3)[[0, 2]]
    array([-0.824,  0.762])
    """
    P = kernels.params(robot)[0]
    return _run(
        P, "coriolis", kernels.dyn.coriolis, (P,), ("q", "qd"), (q, qd), (), (robot.n, robot.n)
    )


def accel(robot, q, qd, tau) -> np.ndarray:
    """Forward dynamics ``qdd = M(q)^-1 (tau - rne(q, qd, 0))`` (Walker & Orin method 1).

    As in the Toolbox, ``M`` includes the armature and ``rne(q, qd, 0)`` gravity and friction;
    ``M`` is solved by Cholesky. q, qd, tau: (n,) or (N, n) rad, rad/s, N m -> qdd rad/s^2 of
    the same shape. A joint that moves no mass (singular ``M``) is an error naming it.

    >>> import numpy as np; from fruitarm import puma560, QREADY
    >>> r = puma560()
    >>> bool(np.allclose(accel(r, QREADY, np.zeros(6), r.gravload(QREADY)), 0))
    True
    """
    one = kernels.one_sample3(robot, q, qd, tau)
    P, _, g = one or kernels.params(robot)
    if one:
        out = np.empty(P.shape[0])
        if kernels.one.accel1(P, q, qd, tau, g, out) == 0:
            return out
    return _run(
        P,
        "accel",
        kernels.soa.accel,
        (P, P, P, P, 0),
        ("q", "qd", "tau"),
        (q, qd, tau),
        (g,),
        (P.shape[0],),
    )


def kinetic_energy(robot, q, qd) -> np.ndarray:
    """``0.5 qd^T M(q) qd`` (armature included), (N,) J or a float."""
    (q, qd), N, single = kernels.states(robot.n, ("q", "qd"), (q, qd))
    q, qd = np.broadcast_to(q, (N, robot.n)), np.broadcast_to(qd, (N, robot.n))
    e = 0.5 * np.einsum("ni,nij,nj->n", qd, inertia(robot, q), qd)
    return e[0] if single else e


def potential_energy(robot, q, gravity=None) -> np.ndarray:
    """Gravitational potential energy ``-sum_j m_j g . c_j`` of the link centres of mass (N,) J."""

    q, single = joints(q, robot.n)
    g = robot.gravity if gravity is None else np.asarray(gravity, float)
    F = fkine_all(robot.replace(tool=np.eye(4)), q)[:, 1:]  # (N, n, 4, 4)
    c = np.einsum("njab,jb->nja", F[..., :3, :3], robot.com) + F[..., :3, 3]
    e = -np.einsum("j,nja,a->n", robot.mass, c, g)
    return e[0] if single else e


class FdynResult(NamedTuple):
    """Forward-dynamics trajectory: times (M,) s, q (M, n) rad, qd (M, n) rad/s."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray


def fdyn(
    robot,
    t,
    q0,
    qd0,
    torque: Callable | None = None,
    *,
    rtol=1e-9,
    atol=1e-10,
    method="RK45",
    max_step=np.inf,
    max_time=60.0,
    max_events=100_000,
) -> FdynResult:
    """Integrate the forward dynamics (scipy ``solve_ivp``) under a torque law.

    t: the final time (s), or a time vector (M,) at which to report the state (starting at t[0]).
    q0, qd0: one initial state (n,) rad, rad/s (a batch (N, n) is an error).
    torque: ``torque(t, q, qd) -> (n,)`` N m, or None for zero torque (free motion under gravity).

    Coulomb friction makes the right-hand side discontinuous at ``qd_j = 0``; it is integrated as
    stick-slip (:mod:`fruitarm.stickslip`): phases of smooth motion separated by ``solve_ivp``
    events where a joint comes to rest (and sticks while its holding torque stays inside the
    friction band) or breaks away. ``max_time`` (wall-clock s) and ``max_events`` bound the work:
    exceeding either raises RuntimeError saying where the integration stopped. Without Coulomb
    friction this is a single smooth ``solve_ivp`` run. The right-hand side is one compiled call.

    >>> from fruitarm import puma560, QREADY
    >>> res = fdyn(puma560(), 0.05, QREADY, np.zeros(6))
    >>> res.q.shape[1], bool(res.t[-1] == 0.05)
    (6, True)
    """

    n = robot.n
    q0, s0 = joints(q0, n, "q0")
    qd0, s1 = joints(qd0, n, "qd0")
    for name, a, single in (("q0", q0, s0), ("qd0", qd0, s1)):
        if not single:
            raise ValueError(
                f"{name} must be one joint vector of shape ({n},), got {a.shape}: "
                "fdyn integrates a single trajectory"
            )
    tv = np.atleast_1d(reals(t, "t"))
    if tv.size == 1:
        if not (np.isfinite(tv[0]) and tv[0] > 0):
            raise ValueError(f"t must be a positive final time, got {t!r}")
        span, t_eval = (0.0, float(tv[0])), None
    else:
        if not np.all(np.isfinite(tv)) or np.any(np.diff(tv) <= 0):
            raise ValueError("t must be a strictly increasing finite time vector")
        span, t_eval = (float(tv[0]), float(tv[-1])), tv
    if not (max_time > 0 and int(max_events) >= 1):
        raise ValueError(
            f"max_time must be > 0 s and max_events >= 1, got {max_time!r}, {max_events!r}"
        )
    ts, xs = integrate(
        robot,
        span,
        np.concatenate([q0[0], qd0[0]]),
        torque,
        t_eval,
        rtol=rtol,
        atol=atol,
        method=method,
        max_step=max_step,
        max_time=float(max_time),
        max_events=int(max_events),
    )
    return FdynResult(ts, xs[:, :n].copy(), xs[:, n:].copy())
