"""Inverse and forward dynamics of a D-H robot, batch over N samples (thesis chapter 4).

``rne`` is the Toolbox's ``rne``: the rigid-link recursive Newton-Euler torques
(:func:`fruitarm.kernels._dynamics.rne_core`, eqs. 2-12 ... 2-31) plus, per joint, the motor
(armature) inertia ``G^2 Jm qdd`` and the joint
friction of :func:`friction`. ``gravload``, ``inertia``, ``coriolis`` and ``accel`` are built on it
exactly as the Toolbox builds them; ``accel`` is Walker & Orin's method 1, as the thesis states.

Shapes: q, qd, qdd, tau are ``(n,)`` or ``(N, n)`` (rad, rad/s, rad/s^2, N m); results follow the
input (a single sample in, a single sample out).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from . import kernels
from .checks import joints, reals
from .kernels import layout as lay
from .kinematics import fkine_all
from .stickslip import integrate

__all__ = [
    "PARAM_NAMES",
    "RobotBatch",
    "accel",
    "accel_batch_params",
    "batch_params",
    "coriolis",
    "fdyn",
    "FdynResult",
    "friction",
    "gravload",
    "gravload_batch_params",
    "inertia",
    "inertia_batch_params",
    "kinetic_energy",
    "potential_energy",
    "rne",
    "rne_batch_params",
    "robot_params",
    "robots_batch",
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
    P, _, g = kernels.params(robot)
    if gravity is not None:
        g = _gravity(robot, g, gravity)
    if kernels.is_one3(q, qd, qdd):
        out = np.empty(P.shape[0])
        if kernels.one.rne1(P, q, qd, qdd, g, True, out) == 0:
            return out  # else the checked path below explains
    return _run(
        P,
        "rne",
        kernels.soa.rne,
        (P, P, 0),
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
    P, _, g = kernels.params(robot)
    if gravity is not None:
        g = _gravity(robot, g, gravity)
    if kernels.is_one(q):
        out = np.empty(P.shape[0])
        if kernels.one.gravload1(P, q, g, out) == 0:
            return out
    return _run(P, "gravload", kernels.soa.gravload, (P, P, 0), ("q",), (q,), (g,), (P.shape[0],))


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
    P = kernels.params(robot)[0]
    n = P.shape[0]
    if kernels.is_one(q):
        out = np.empty((n, n))
        if kernels.one.inertia1(P, q, out) == 0:
            return out
    return _run(P, "inertia", kernels.soa.inertia, (P, P, 0), ("q",), (q,), (), (n, n))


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
        (P, P, 0),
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
    P, _, g = kernels.params(robot)
    if kernels.is_one3(q, qd, tau):
        out = np.empty(P.shape[0])
        if kernels.one.accel1(P, q, qd, tau, g, out) == 0:
            return out
    return _run(
        P,
        "accel",
        kernels.soa.accel,
        (P, P, 0),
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


# --- Batches over robots: every sample its own inertial parameters (and D-H lengths) ---------

#: The columns of one link's inertial parameters in :func:`batch_params`' (N, n, 10) form: mass
#: (kg), centre of mass in the link frame (m), inertia about the centre of mass in the link frame
#: (kg m^2) in the Toolbox's order.
PARAM_NAMES = ("m", "rx", "ry", "rz", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")


class RobotBatch(NamedTuple):
    """N robots of one structure, as the batch kernels read them (build with :func:`batch_params`
    or :func:`robots_batch`; then reuse it for every call).

    ``robot``: the structure (joint types, twists, offsets, theta, base, tool, gravity) and the
    table of every column not given per sample; ``V`` (n, NCOL, N): one table per sample
    (:mod:`fruitarm.kernels.layout`), sample i's lengths, masses, inertias, motor inertia and
    friction in ``V[:, :, i]``."""

    robot: object
    V: np.ndarray

    @property
    def N(self) -> int:
        return self.V.shape[2]


def _per_sample(x, shape: tuple, name: str) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim < 1 or a.shape[1:] != shape:
        raise ValueError(
            f"{name} must have shape (N, {', '.join(map(str, shape))}), got {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return a


def batch_params(robot, params, *, a=None, d=None) -> RobotBatch:
    """N variants of ``robot``: sample i has the inertial parameters ``params[i]`` (N, n, 10)
    (columns :data:`PARAM_NAMES`: mass, centre of mass, inertia about it, link frame) and,
    optionally, its own D-H lengths ``a[i]``, ``d[i]`` (N, n) m; motor inertia and friction are
    the robot's. For a Monte Carlo of controllers, identification and design sweeps: build once,
    evaluate with :func:`rne_batch_params` and the others at the batch kernels' speed.

    >>> import numpy as np; from fruitarm import puma560, QREADY
    >>> r = puma560(); p = np.tile(robot_params(r), (3, 1, 1)); p[1, :, 0] *= 1.2
    >>> tau = rne_batch_params(batch_params(r, p), QREADY, np.zeros(6), np.zeros(6))
    >>> bool(np.allclose(tau[1], 1.2 * r.gravload(QREADY)))
    True
    """
    n = robot.n
    p = _per_sample(params, (n, 10), "params")
    if np.any(p[:, :, 0] < 0):
        i, j = np.argwhere(p[:, :, 0] < 0)[0]
        raise ValueError(f"params[{i}, {j}, 0] (a mass) must be >= 0, got {p[i, j, 0]:g}")
    P = kernels.params(robot)[0]
    V = np.empty((n, P.shape[1], p.shape[0]))
    V[:] = P[:, :, None]
    V[:, lay.MASS] = p[:, :, 0].T
    V[:, lay.COM : lay.COM + 3] = p[:, :, 1:4].transpose(1, 2, 0)
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (p[:, :, k].T for k in range(4, 10))
    for c, v in enumerate((Ixx, Ixy, Ixz, Ixy, Iyy, Iyz, Ixz, Iyz, Izz)):
        V[:, lay.INER + c] = v
    for name, col, x in (("a", lay.A, a), ("d", lay.D, d)):
        if x is not None:
            x = _per_sample(x, (n,), name)
            if x.shape[0] != p.shape[0]:
                raise ValueError(f"{name} has {x.shape[0]} samples, params {p.shape[0]}")
            V[:, col] = x.T
    return RobotBatch(robot, V)


def robot_params(robot) -> np.ndarray:
    """The (n, 10) inertial parameters of ``robot`` in :func:`batch_params`' form."""
    I = robot.link_inertia
    return np.column_stack(
        [
            robot.mass,
            robot.com,
            I[:, 0, 0],
            I[:, 1, 1],
            I[:, 2, 2],
            I[:, 0, 1],
            I[:, 1, 2],
            I[:, 0, 2],
        ]
    )


def robots_batch(robots) -> RobotBatch:
    """The :class:`RobotBatch` of N robots of one structure (same joints, twists, offsets,
    theta and gravity in the base frame; lengths, masses, inertias, motors, friction and where
    the base stands free: the dynamics see only the base's rotation)."""
    robots = list(robots)
    if not robots:
        raise ValueError("robots_batch needs at least one robot")
    r0 = robots[0]
    P0 = kernels.params(r0)[0]
    shared = [lay.CA, lay.SA, lay.OFF, lay.THETA, lay.PRIS]
    for i, r in enumerate(robots):
        P = kernels.params(r)[0]
        same = P.shape == P0.shape and np.array_equal(P[:, shared], P0[:, shared])
        same = same and np.array_equal(kernels.params(r)[2], kernels.params(r0)[2])
        if not same:
            raise ValueError(
                f"robots[{i}] ({r.name!r}) differs from robots[0] in its joints, twists, offsets "
                "or gravity in its base frame: a batch holds robots of one structure"
            )
    return RobotBatch(r0, np.stack([kernels.params(r)[0] for r in robots], axis=-1))


def _run_batch(batch, what, kernel, names, values, tail, shape):
    """:func:`_run` for a :class:`RobotBatch`: N of the batch; each thread's chunk of samples
    reads its robots in place (the kernel's ``base``)."""
    if not isinstance(batch, RobotBatch):
        raise TypeError(f"expected a RobotBatch (see batch_params), got {type(batch).__name__}")
    P, V = kernels.params(batch.robot)[0], batch.V
    n, N = P.shape[0], V.shape[2]
    ins, M, _ = kernels.states(n, names, values)
    if M not in (1, N):
        raise ValueError(f"{names[0]} has {M} samples, the batch {N} robots")
    out = np.empty((N,) + shape)
    k = kernels.threads() if N >= kernels.PARALLEL_MIN else 1
    edges = np.linspace(0, N, k + 1).astype(int)
    status = [0] * k

    def work(c):
        lo, hi = edges[c], edges[c + 1]
        part = [a if a.shape[0] == 1 else a[lo:hi] for a in ins]
        status[c] = kernel(P, V, int(lo), *part, *tail, out[lo:hi])
        if status[c] <= -2:
            status[c] -= int(lo) * n

    pool = [threading.Thread(target=work, args=(c,)) for c in range(1, k)]
    for t in pool:
        t.start()
    work(0)
    for t in pool:
        t.join()
    bad = [s for s in status if s > 0] or [s for s in status if s != 0]
    if bad:
        kernels.fail(min(bad) if bad[0] > 0 else bad[0], what, n, names, ins, out, values)
    return out


def rne_batch_params(batch, q, qd, qdd, gravity=None) -> np.ndarray:
    """:func:`rne` of sample i with robot i of ``batch`` (:func:`batch_params`): q, qd, qdd
    (N, n) or one (n,) row for all -> (N, n) N m."""
    P, _, g = kernels.params(batch.robot)
    g = g if gravity is None else _gravity(batch.robot, g, gravity)
    return _run_batch(
        batch, "rne", kernels.soa.rne, ("q", "qd", "qdd"), (q, qd, qdd), (g, True), (P.shape[0],)
    )


def gravload_batch_params(batch, q, gravity=None) -> np.ndarray:
    """:func:`gravload` of sample i with robot i of ``batch``: q (N, n) or (n,) -> (N, n)."""
    P, _, g = kernels.params(batch.robot)
    g = g if gravity is None else _gravity(batch.robot, g, gravity)
    return _run_batch(batch, "gravload", kernels.soa.gravload, ("q",), (q,), (g,), (P.shape[0],))


def inertia_batch_params(batch, q) -> np.ndarray:
    """:func:`inertia` of sample i with robot i of ``batch``: q (N, n) or (n,) -> (N, n, n)."""
    n = batch.robot.n
    return _run_batch(batch, "inertia", kernels.soa.inertia, ("q",), (q,), (), (n, n))


def accel_batch_params(batch, q, qd, tau) -> np.ndarray:
    """:func:`accel` of sample i with robot i of ``batch``: q, qd, tau (N, n) or (n,) -> (N, n)."""
    g = kernels.params(batch.robot)[2]
    n = batch.robot.n
    return _run_batch(
        batch, "accel", kernels.soa.accel, ("q", "qd", "tau"), (q, qd, tau), (g,), (n,)
    )
