"""The recursive Newton-Euler equations in sympy, in both forms of thesis chapter 2.

- :func:`rne_link` — in the link frames (eqs. 2-12 ... 2-21 outward, 2-22 ... 2-24, 2-29 ... 2-31
  inward), the form the Toolbox's ``rne`` uses: each vector in its own link's frame, carried to
  the next by ``{}^iR_{i-1} = ({}^{i-1}R_i)^T`` (2-16, 2-17);
- :func:`rne_base` — in the base frame (eqs. 2-8 ... 2-11, 2-22 ... 2-28), with ``z_{i-1}``,
  ``p*_i``, ``r*_i`` and ``I_i`` first rotated into frame 0.

Both run on :class:`~.algebra.Algebra` polynomials, so for any D-H table (numbers or symbols) they
return exactly comparable results; :func:`rne` wraps them into sympy expressions in ``q_j, qd_j,
qdd_j``. Gravity enters as the Toolbox introduces it (thesis, boundary conditions): the base is
given the acceleration ``-g``. For prismatic joints the standard Luh-Walker-Paul terms are used
(``z_{i-1}``, where eqs. 2-20 and 2-21 print ``{}^{i-1}z_i``).
"""
from __future__ import annotations

import sympy as sp

from .algebra import Algebra
from .table import as_table

FRAMES = ("link", "base")


def _add(*vs):
    return [sum((v[k] for v in vs[1:]), vs[0][k]) for k in range(3)]


def _scale(a, v):
    return [a * x for x in v]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _mv(M, v):
    return [M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2] for i in range(3)]


def _mm(A, B):
    return [[A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3)]
            for i in range(3)]


def _tr(M):
    return [[M[j][i] for j in range(3)] for i in range(3)]


class _Link:
    """Constants and joint-dependent rotation of one link as ring elements."""

    def __init__(self, alg: Algebra, j: int):
        t, k = alg.table, alg.const
        self.ca, self.sa = alg.trig(t.alpha[j])
        if t.prismatic[j]:
            self.ct, self.st = alg.trig(t.theta[j])
            d = alg.q[j] + k(t.offset[j])
        else:
            co, so = alg.trig(t.offset[j])              # theta = q + offset
            self.ct = alg.reduce(alg.c[j] * co - alg.s[j] * so)
            self.st = alg.reduce(alg.s[j] * co + alg.c[j] * so)
            d = k(t.d[j])
        self.prismatic = t.prismatic[j]
        self.pstar = [k(t.a[j]), d * self.sa, d * self.ca]          # in frame j (thesis, 2-14)
        self.r = [k(x) for x in t.com[j]]
        self.inertia = [[k(x) for x in row] for row in t.inertia[j]]
        self.m = k(t.mass[j])
        self.R = [[self.ct, -self.st * self.ca, self.st * self.sa],   # {j-1}R_j, eq. 2-16
                  [self.st, self.ct * self.ca, -self.ct * self.sa],
                  [alg.zero, self.sa, self.ca]]

    def apply(self, v):
        """``{j-1}R_j v``."""
        y = self.ca * v[1] - self.sa * v[2]
        return [self.ct * v[0] - self.st * y, self.st * v[0] + self.ct * y, self.sa * v[1] + self.ca * v[2]]

    def apply_t(self, v):
        """``{j}R_{j-1} v`` (eq. 2-17)."""
        x = self.ct * v[0] + self.st * v[1]
        y = self.ct * v[1] - self.st * v[0]
        return [x, self.ca * y + self.sa * v[2], self.ca * v[2] - self.sa * y]


def _inputs(alg, qd, qdd, gravity):
    n, k = alg.table.n, alg.const
    qd = [k(x) for x in qd] if qd is not None else alg.qd
    qdd = [k(x) for x in qdd] if qdd is not None else alg.qdd
    if qd is None or qdd is None:
        raise ValueError("qd and qdd must be given unless the Algebra has rates=True")
    if len(qd) != n or len(qdd) != n:
        raise ValueError(f"qd and qdd must have {n} entries, got {len(qd)} and {len(qdd)}")
    grav = [k(-x) for x in alg.table.gravity] if gravity else [alg.zero] * 3
    return qd, qdd, grav


def rne_link(alg: Algebra, qd=None, qdd=None, gravity: bool = True) -> list:
    """Joint torques (ring elements) by the link-frame recursion; ``qd, qdd`` numbers or ``None``
    for the Algebra's rate variables. Motor inertia ``armature * qdd`` is added per joint."""
    t, red = alg.table, alg.reduce
    qd, qdd, vd = _inputs(alg, qd, qdd, gravity)
    links = [_Link(alg, j) for j in range(t.n)]
    Z = alg.zero
    w, wd = [Z, Z, Z], [Z, Z, Z]
    F, N = [], []
    for j, L in enumerate(links):
        if L.prismatic:                                             # eqs. 2-18 ... 2-21
            w, wd = L.apply_t(w), L.apply_t(wd)
            zq = [Z, L.sa, L.ca]                                    # {j}R_{j-1} z0
            vd = _add(L.apply_t(vd), _scale(qdd[j], zq), _cross(wd, L.pstar),
                      _scale(2 * qd[j], _cross(w, zq)), _cross(w, _cross(w, L.pstar)))
        else:                                                       # eqs. 2-12 ... 2-15
            wd = L.apply_t([wd[0] + w[1] * qd[j], wd[1] - w[0] * qd[j], wd[2] + qdd[j]])
            w = L.apply_t([w[0], w[1], w[2] + qd[j]])
            vd = _add(_cross(wd, L.pstar), _cross(w, _cross(w, L.pstar)), L.apply_t(vd))
        w, wd, vd = [red(x) for x in w], [red(x) for x in wd], [red(x) for x in vd]
        vhat = _add(_cross(wd, L.r), _cross(w, _cross(w, L.r)), vd)          # eq. 2-22
        F.append([red(L.m * x) for x in vhat])                               # eq. 2-23
        Iw = _mv(L.inertia, w)
        N.append([red(x) for x in _add(_mv(L.inertia, wd), _cross(w, Iw))])  # eq. 2-24
    tau = [None] * t.n
    f = nn = [Z, Z, Z]
    for j in range(t.n - 1, -1, -1):                                # eqs. 2-29 ... 2-31
        L = links[j]
        if j < t.n - 1:
            nxt = links[j + 1]
            fR = nxt.apply(f)
            nn = _add(nxt.apply(nn), _cross(L.pstar, fR))
        else:
            fR = [Z, Z, Z]
        nn = [red(x) for x in _add(nn, _cross(_add(L.pstar, L.r), F[j]), N[j])]
        f = [red(x) for x in _add(fR, F[j])]
        axis = f if L.prismatic else nn                             # . ({j}R_{j-1} z0)
        tau[j] = red(L.sa * axis[1] + L.ca * axis[2] + alg.const(t.armature[j]) * qdd[j])
    return tau


def rne_base(alg: Algebra, qd=None, qdd=None, gravity: bool = True) -> list:
    """Joint torques by the base-frame recursion (eqs. 2-8 ... 2-11, 2-22 ... 2-28); as
    :func:`rne_link` otherwise."""
    t, Z = alg.table, alg.zero
    qd, qdd, pdd = _inputs(alg, qd, qdd, gravity)

    def red(v):
        return [alg.reduce(x) for x in v]

    links = [_Link(alg, j) for j in range(t.n)]
    R0 = [[alg.one, Z, Z], [Z, alg.one, Z], [Z, Z, alg.one]]
    w, wd = [Z, Z, Z], [Z, Z, Z]
    z, ps, rs, F, N = [], [], [], [], []
    for j, L in enumerate(links):
        zj = [R0[0][2], R0[1][2], R0[2][2]]                         # z_{j-1} in frame 0
        R0 = [red(row) for row in _mm(R0, L.R)]                     # 0R_j
        p = red(_mv(R0, L.pstar))                                   # p*_j in frame 0
        r = red(_mv(R0, L.r))                                       # r*_j in frame 0
        if L.prismatic:
            pdd = _add(pdd, _scale(qdd[j], zj), _cross(wd, p), _scale(2 * qd[j], _cross(w, zj)),
                       _cross(w, _cross(w, p)))
        else:
            wd = red(_add(wd, _scale(qdd[j], zj), _scale(qd[j], _cross(w, zj))))   # eq. 2-9
            w = red(_add(w, _scale(qd[j], zj)))                                      # eq. 2-8
            pdd = _add(pdd, _cross(wd, p), _cross(w, _cross(w, p)))                  # eq. 2-11
        pdd = red(pdd)
        rdd = red(_add(_cross(wd, r), _cross(w, _cross(w, r)), pdd))                # eq. 2-22
        F.append(red(_scale(L.m, rdd)))                                             # eq. 2-23
        I0 = [red(row) for row in _mm(_mm(R0, L.inertia), _tr(R0))]
        N.append(red(_add(_mv(I0, wd), _cross(w, _mv(I0, w)))))                     # eq. 2-24
        z.append(zj)
        ps.append(p)
        rs.append(r)
    tau = [None] * t.n
    f = nn = [Z, Z, Z]
    for j in range(t.n - 1, -1, -1):
        nn = red(_add(nn, N[j], _cross(_add(ps[j], rs[j]), F[j]), _cross(ps[j], f)))  # eq. 2-27
        f = red(_add(f, F[j]))                                                        # eq. 2-26
        axis = f if links[j].prismatic else nn                                        # eq. 2-28
        tau[j] = alg.reduce(_dot(z[j], axis) + alg.const(t.armature[j]) * qdd[j])
    return tau


def recursion(frame: str):
    """:func:`rne_link` or :func:`rne_base` by name (``"link"`` or ``"base"``)."""
    if frame not in FRAMES:
        raise ValueError(f"frame must be one of {FRAMES}, got {frame!r}")
    return rne_link if frame == "link" else rne_base


def rne(robot, frame: str = "link", motor: bool = False, gravity: bool = True) -> sp.Matrix:
    """The joint torques ``tau(q, qd, qdd)`` of a D-H robot as an (n, 1) sympy Matrix in the symbols
    ``q1..qn, qd1..qdn, qdd1..qddn`` (:func:`~.kinematics.joint_symbols`).

    robot: a numeric :class:`fruitarm.dh.Robot` or a :class:`~.table.SymbolicDH`.
    frame: ``"link"`` (eqs. 2-12 ... 2-31) or ``"base"`` (eqs. 2-8 ... 2-28): equal results.
    motor: add the motor inertia ``Jm G^2 qdd`` (the Toolbox's ``rne`` does; friction never).

    >>> from fruitarm.symbolic.table import dh_table
    >>> m, L, g = sp.symbols("m L g")
    >>> pendulum = dh_table([0], [L], [0], mass=[m], com=[(0, 0, 0)], gravity=(0, -g, 0))
    >>> rne(pendulum)[0]
    L**2*m*qdd1 + L*g*m*cos(q1)
    """
    alg = Algebra(as_table(robot, motor=motor), rates=True)
    return sp.Matrix([alg.expr(p) for p in recursion(frame)(alg, gravity=gravity)])
