"""Batches over robots (issue 21): N samples, each with its own inertial parameters and,
optionally, its own D-H lengths, in one call at the batch kernels' speed -- for a Monte Carlo of
controllers (:mod:`fruitarm.control.robust`), parameter identification and design sweeps.

Build a :class:`RobotBatch` once (:func:`batch_params` from an (N, n, 10) parameter array,
:func:`robots_batch` from N :class:`~fruitarm.dh.Robot` of one structure), then evaluate
:func:`rne_batch_params`, :func:`gravload_batch_params`, :func:`inertia_batch_params` and
:func:`accel_batch_params`: sample i with robot i, the numbers of :mod:`fruitarm.dynamics` for
that robot (tested to 1e-14 against N separate robots).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import kernels
from .dynamics import _gravity
from .kernels import layout as lay

__all__ = [
    "accel_batch_params",
    "batch_params",
    "gravload_batch_params",
    "inertia_batch_params",
    "PARAM_NAMES",
    "rne_batch_params",
    "robot_params",
    "RobotBatch",
    "robots_batch",
]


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
    friction in ``V[:, :, i]`` (the inertia's upper triangle is read). ``own_motors``: whether
    the kernels read each sample's motor inertia and friction from ``V`` (:func:`robots_batch`
    of robots that differ in them) or the robot's (False: :func:`batch_params`, whose ``V``
    holds the robot's); the kernels then read 12 of the 19 columns per joint and sample, a
    third fewer bytes, which is what a batch over more robots than the caches hold costs."""

    robot: object
    V: np.ndarray
    own_motors: bool = False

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
    V = np.stack([kernels.params(r)[0] for r in robots], axis=-1)
    motors = V[:, lay.ARM : lay.TCM + 1]  # armature, viscous and Coulomb friction
    return RobotBatch(r0, V, own_motors=bool(np.any(motors != motors[:, :, :1])))


def _run_batch(batch, what, kernel, names, values, tail, shape):
    """``dynamics._run`` for a :class:`RobotBatch`: N of the batch; each thread's chunk of
    samples reads its robots in place (the kernel's ``base``)."""
    if not isinstance(batch, RobotBatch):
        raise TypeError(f"expected a RobotBatch (see batch_params), got {type(batch).__name__}")
    P, V = kernels.params(batch.robot)[0], batch.V
    n, N = P.shape[0], V.shape[2]
    W = V if batch.own_motors else P  # the motor inertia and friction: own or the robot's
    ins, M, _ = kernels.states(n, names, values)
    if M not in (1, N):
        raise ValueError(f"{names[0]} has {M} samples, the batch {N} robots")
    out = np.empty((N,) + shape)
    status = kernels.call(kernel, (P, V, W), ins, tail, out, based=True)
    if status:
        kernels.fail(status, what, n, names, ins, out, values)
    return out


def rne_batch_params(batch, q, qd, qdd, gravity=None) -> np.ndarray:
    """:func:`~fruitarm.dynamics.rne` of sample i with robot i of ``batch``
    (:func:`batch_params`): q, qd, qdd (N, n) or one (n,) row for all -> (N, n) N m."""
    P, _, g = kernels.params(batch.robot)
    g = g if gravity is None else _gravity(batch.robot, g, gravity)
    return _run_batch(
        batch, "rne", kernels.soa.rne, ("q", "qd", "qdd"), (q, qd, qdd), (g, True), (P.shape[0],)
    )


def gravload_batch_params(batch, q, gravity=None) -> np.ndarray:
    """:func:`~fruitarm.dynamics.gravload` of sample i with robot i of ``batch``: q (N, n) or
    (n,) -> (N, n) N m."""
    P, _, g = kernels.params(batch.robot)
    g = g if gravity is None else _gravity(batch.robot, g, gravity)
    return _run_batch(batch, "gravload", kernels.soa.gravload, ("q",), (q,), (g,), (P.shape[0],))


def inertia_batch_params(batch, q) -> np.ndarray:
    """:func:`~fruitarm.dynamics.inertia` of sample i with robot i of ``batch``: q (N, n) or
    (n,) -> (N, n, n) kg m^2."""
    n = batch.robot.n
    return _run_batch(batch, "inertia", kernels.soa.inertia, ("q",), (q,), (), (n, n))


def accel_batch_params(batch, q, qd, tau) -> np.ndarray:
    """:func:`~fruitarm.dynamics.accel` of sample i with robot i of ``batch``: q, qd, tau (N, n)
    or (n,) -> (N, n) rad/s^2."""
    g = kernels.params(batch.robot)[2]
    n = batch.robot.n
    return _run_batch(
        batch, "accel", kernels.soa.accel, ("q", "qd", "tau"), (q, qd, tau), (g,), (n,)
    )
