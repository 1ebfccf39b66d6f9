"""The joint torques of the recursive Newton-Euler equations in exact polynomial arithmetic.

- :func:`rne_link` — the link-frame recursion (eqs. 2-12 ... 2-31), the Toolbox's ``rne``;
- :func:`rne_base` — the base-frame recursion (eqs. 2-8 ... 2-11, 2-22 ... 2-28).

Both are the recursions of :mod:`.recursion` (written once) run on :class:`~.algebra.Algebra`
polynomials, so for any D-H table (numbers or symbols) they return exactly comparable results;
:func:`rne` wraps them into sympy expressions in ``q_j, qd_j, qdd_j``.
"""

from __future__ import annotations

import sympy as sp

from .algebra import Algebra
from .recursion import Link, Plain, base_frame, link_frame
from .table import as_table

__all__ = ["FRAMES", "links", "recursion", "rne", "rne_base", "rne_link"]

FRAMES = ("link", "base")


def links(alg: Algebra) -> list[Link]:
    """The table's links as ring elements (:class:`~.recursion.Link`): ``theta = q + offset``
    for revolute joints (``cos, sin`` expanded), ``d = q + offset`` for prismatic ones."""
    t, k = alg.table, alg.const
    out = []
    for j in range(t.n):
        ca, sa = alg.trig(t.alpha[j])
        if t.prismatic[j]:
            ct, st = alg.trig(t.theta[j])
            d = alg.q[j] + k(t.offset[j])
        else:
            co, so = alg.trig(t.offset[j])  # theta = q + offset
            ct = alg.reduce(alg.c[j] * co - alg.s[j] * so)
            st = alg.reduce(alg.s[j] * co + alg.c[j] * so)
            d = k(t.d[j])
        out.append(
            Link(
                ct,
                st,
                ca,
                sa,
                [k(t.a[j]), d * sa, d * ca],
                [k(x) for x in t.com[j]],
                [[k(x) for x in row] for row in t.link_inertia[j]],
                k(t.mass[j]),
                bool(t.prismatic[j]),
                k(t.armature[j]),
            )
        )
    return out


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
    """Joint torques (ring elements) by the link-frame recursion
    (:func:`~.recursion.link_frame`); ``qd, qdd`` numbers or ``None`` for the Algebra's rate
    variables. Motor inertia ``armature * qdd`` is added per joint."""
    qd, qdd, vd0 = _inputs(alg, qd, qdd, gravity)
    return link_frame(Plain(alg.zero, alg.reduce), links(alg), qd, qdd, vd0)


def rne_base(alg: Algebra, qd=None, qdd=None, gravity: bool = True) -> list:
    """Joint torques by the base-frame recursion (:func:`~.recursion.base_frame`); as
    :func:`rne_link` otherwise."""
    qd, qdd, vd0 = _inputs(alg, qd, qdd, gravity)
    return base_frame(Plain(alg.zero, alg.reduce), links(alg), qd, qdd, vd0, alg.one)


def recursion(frame: str):
    """:func:`rne_link` or :func:`rne_base` by name (``"link"`` or ``"base"``)."""
    if frame not in FRAMES:
        raise ValueError(f"frame must be one of {FRAMES}, got {frame!r}")
    return rne_link if frame == "link" else rne_base


def rne(robot, frame: str = "link", motor: bool = False, gravity: bool = True) -> sp.Matrix:
    """The joint torques ``tau(q, qd, qdd)`` of a D-H robot as an (n, 1) sympy Matrix in the
    symbols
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
