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
# the table column of each of PARAM_NAMES: the inertia's Ixx, Iyy, Izz, Ixy, Iyz, Ixz are its
# upper triangle's entries 0, 4, 8, 1, 5, 2 (row-major)
_INER_ENTRIES = (0, 4, 8, 1, 5, 2)
_PARAM_COLUMNS = (lay.MASS, lay.COM, lay.COM + 1, lay.COM + 2) + tuple(
    lay.INER + k for k in _INER_ENTRIES
)


class RobotBatch(NamedTuple):
    """N robots of one structure, as the batch kernels read them (build with :func:`batch_params`
    or :func:`robots_batch`; then reuse it for every call; :meth:`take` picks or repeats robots).

    ``robot``: the structure (joint types, twists, offsets, theta, base, tool, gravity) and every
    column not held per robot. ``body`` (nb, n, 10, B): each robot's mass, centre of mass and
    the inertia's upper triangle (columns :data:`fruitarm.kernels.layout.BODY`) as a lane table
    (:func:`fruitarm.kernels.layout.lanes`: B = 16 robots per contiguous block, so a call streams
    them from memory as one sequence, prefetched two blocks ahead); (nb, n, 7, B), the first
    :data:`~fruitarm.kernels.layout.DIAGONAL` columns, when no robot has a product of inertia
    (the kernels read them as 0: 336 B per Puma robot, not 480). ``lengths`` (nb, n, 2, B):
    each robot's D-H a and d (:data:`~fruitarm.kernels.layout.LENGTHS`), ``motors`` (nb, n, 4,
    B): its armature and friction (:data:`~fruitarm.kernels.layout.MOTOR`); each None when the
    robots share the robot's (:func:`batch_params` without ``a``, ``d``: 10 or 7 columns per
    joint and robot read, 336 B for the Puma). ``N``: the number of robots. :attr:`V` gives the
    (n, NCOL, N) tables back."""

    robot: object
    body: np.ndarray
    lengths: np.ndarray | None
    motors: np.ndarray | None
    N: int

    @property
    def own_motors(self) -> bool:
        """Whether the robots have their own motor inertia and friction (``motors``)."""
        return self.motors is not None

    @property
    def V(self) -> np.ndarray:
        """The (n, NCOL, N) tables of the robots, ``V[:, :, i]`` robot i's
        :func:`fruitarm.kernels.params` table (a new array)."""
        V = np.repeat(kernels.params(self.robot)[0][None], self.N, axis=0)
        body, K = list(lay.BODY), self.body.shape[2]
        V[:, :, body[:K]] = lay.unlanes(self.body, self.N)
        V[:, :, body[K:]] = 0.0  # a table of DIAGONAL columns: no products of inertia
        for cols, T in ((lay.LENGTHS, self.lengths), (lay.MOTOR, self.motors)):
            if T is not None:
                V[:, :, list(cols)] = lay.unlanes(T, self.N)
        for c, u in lay.MIRROR:
            V[:, :, c] = V[:, :, u]
        return V.transpose(1, 2, 0)

    def take(self, index) -> RobotBatch:
        """The batch of robots ``index`` (a 1-D array of robot indices, in any order, repeats
        allowed): sample k of the new batch is robot ``index[k]`` of this one.

        >>> from fruitarm import puma560
        >>> r = puma560(); p = np.tile(robot_params(r), (3, 1, 1)); p[:, 1, 0] = [1.0, 2.0, 3.0]
        >>> batch_params(r, p).take([2, 2, 0]).V[1, kernels.layout.MASS].tolist()
        [3.0, 3.0, 1.0]
        """
        k = np.asarray(index)
        if k.ndim != 1 or (k.size and k.dtype.kind not in "iu"):
            raise ValueError(f"index must be a 1-D array of robot indices, got shape {k.shape}")
        if k.size == 0:
            raise ValueError("index must pick at least one robot")
        bad = (k < -self.N) | (k >= self.N)
        if bad.any():
            raise IndexError(f"robot index {k[bad][0]} is out of range for {self.N} robots")
        k = k % self.N

        def pick(T):
            return (
                None if T is None else lay.lanes(T[k // lay.BLOCK, :, :, k % lay.BLOCK], lay.BLOCK)
            )

        return RobotBatch(
            self.robot, pick(self.body), pick(self.lengths), pick(self.motors), int(k.size)
        )


def _tables(robot, V) -> RobotBatch:
    """The :class:`RobotBatch` of ``robot`` and N robots' (N, n, NCOL) tables ``V``; the lengths
    and the motors held only when a robot's differ from ``robot``'s (which the kernels then
    read). The body table holds only the first :data:`~fruitarm.kernels.layout.DIAGONAL`
    columns when every product of inertia is zero."""
    P = kernels.params(robot)[0]

    def own(cols):
        X = V[:, :, list(cols)]
        return lay.lanes(X, lay.BLOCK) if np.any(X != P[:, list(cols)]) else None

    cols = list(lay.BODY)
    if not np.any(V[:, :, cols[lay.DIAGONAL :]]):
        cols = cols[: lay.DIAGONAL]
    body = lay.lanes(V[:, :, cols], lay.BLOCK)
    return RobotBatch(robot, body, own(lay.LENGTHS), own(lay.MOTOR), V.shape[0])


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
    V = np.repeat(P[None], p.shape[0], axis=0)
    for k, c in enumerate(_PARAM_COLUMNS):
        V[:, :, c] = p[:, :, k]
    for name, col, x in (("a", lay.A, a), ("d", lay.D, d)):
        if x is not None:
            x = _per_sample(x, (n,), name)
            if x.shape[0] != p.shape[0]:
                raise ValueError(f"{name} has {x.shape[0]} samples, params {p.shape[0]}")
            V[:, :, col] = x
    return _tables(robot, V)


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
    V = np.stack([kernels.params(r)[0] for r in robots])
    return _tables(r0, V)


def _robot(batch):
    """The robot of a :class:`RobotBatch` (TypeError for anything else)."""
    if not isinstance(batch, RobotBatch):
        raise TypeError(f"expected a RobotBatch (see batch_params), got {type(batch).__name__}")
    return batch.robot


#: The widths each lane table of a batch may have: the body all of :data:`~fruitarm.kernels.
#: layout.BODY` or, without products of inertia, its first DIAGONAL columns.
_WIDTHS = (
    ("body", (len(lay.BODY), lay.DIAGONAL)),
    ("lengths", (len(lay.LENGTHS),)),
    ("motors", (len(lay.MOTOR),)),
)
_F64 = np.dtype(np.float64)


def _check(batch, P) -> tuple[int, int]:
    """``(n, N)`` of a :class:`RobotBatch` whose tables the kernels can read (they read them
    unchecked); ValueError naming what does not fit. Lean: it runs on every call (~0.7 us)."""
    n, N = P.shape[0], batch.N
    if not isinstance(N, (int, np.integer)) or N < 1:
        raise ValueError(f"a RobotBatch holds at least one robot, got N = {N!r}")
    nb = -(-int(N) // lay.BLOCK)
    for name, widths in _WIDTHS:
        T = getattr(batch, name)
        if T is None and name != "body":
            continue
        ok = isinstance(T, np.ndarray) and T.dtype == _F64 and T.flags.c_contiguous
        ok = ok and T.ndim == 4 and T.shape[:2] == (nb, n) and T.shape[3] == lay.BLOCK
        if ok and T.shape[2] in widths:
            continue
        got = T.shape if isinstance(T, np.ndarray) else type(T).__name__
        want = " or ".join(str((nb, n, K, lay.BLOCK)) for K in widths)
        raise ValueError(
            f"batch.{name} must be a C-contiguous float64 lane table of shape {want} "
            f"for {N} robots of {n} joints, got {got} (build it with batch_params)"
        )
    return n, int(N)


def _run_batch(batch, what, kernel, names, values, tail, shape):
    """``dynamics._run`` for a :class:`RobotBatch`: N of the batch; each thread's chunk of
    samples reads its robots in place (the kernel's ``base``)."""
    P = kernels.params(_robot(batch))[0]
    n, N = _check(batch, P)
    L = P if batch.lengths is None else batch.lengths  # None: the robot's
    W = P if batch.motors is None else batch.motors
    ins, M, _ = kernels.states(n, names, values)
    if M not in (1, N):
        raise ValueError(f"{names[0]} has {M} samples, the batch {N} robots")
    out = np.empty((N,) + shape)
    status = kernels.call(kernel, (P, batch.body, L, W), ins, tail, out, based=True)
    if status:
        kernels.fail(status, what, n, names, ins, out, values)
    return out


def rne_batch_params(batch, q, qd, qdd, gravity=None) -> np.ndarray:
    """:func:`~fruitarm.dynamics.rne` of sample i with robot i of ``batch``
    (:func:`batch_params`): q, qd, qdd (N, n) or one (n,) row for all -> (N, n) N m."""
    P, _, g = kernels.params(_robot(batch))
    g = g if gravity is None else _gravity(batch.robot, g, gravity)
    return _run_batch(
        batch, "rne", kernels.soa.rne, ("q", "qd", "qdd"), (q, qd, qdd), (g, True), (P.shape[0],)
    )


def gravload_batch_params(batch, q, gravity=None) -> np.ndarray:
    """:func:`~fruitarm.dynamics.gravload` of sample i with robot i of ``batch``: q (N, n) or
    (n,) -> (N, n) N m."""
    P, _, g = kernels.params(_robot(batch))
    g = g if gravity is None else _gravity(batch.robot, g, gravity)
    return _run_batch(batch, "gravload", kernels.soa.gravload, ("q",), (q,), (g,), (P.shape[0],))


def inertia_batch_params(batch, q) -> np.ndarray:
    """:func:`~fruitarm.dynamics.inertia` of sample i with robot i of ``batch``: q (N, n) or
    (n,) -> (N, n, n) kg m^2."""
    n = _robot(batch).n
    return _run_batch(batch, "inertia", kernels.soa.inertia, ("q",), (q,), (), (n, n))


def accel_batch_params(batch, q, qd, tau) -> np.ndarray:
    """:func:`~fruitarm.dynamics.accel` of sample i with robot i of ``batch``: q, qd, tau (N, n)
    or (n,) -> (N, n) rad/s^2."""
    g = kernels.params(_robot(batch))[2]
    n = _robot(batch).n
    return _run_batch(
        batch, "accel", kernels.soa.accel, ("q", "qd", "tau"), (q, qd, tau), (g,), (n,)
    )
