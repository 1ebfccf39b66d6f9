"""Symbolic forward kinematics: the D-H link transform (eq. 2-2) and their product (eqs. 2-1, 2-3).

The product is formed from the tip towards the base without expanding, so an entry of ``T_n``
keeps the nested shape of the hand derivation (``c1 (c23 (c4 c5 c6 - s4 s6) - s23 s5 c6) - ...``);
consecutive revolute joints with parallel axes (twist 0) are merged first and simplified with
``trigsimp``, which turns ``c2 c3 - s2 s3`` into ``cos(q2 + q3)``. :func:`abbreviate` then writes
the result in the usual short-hand ``s_i, c_i, s_23, c_23``.
"""

from __future__ import annotations

import sympy as sp

# dh_table: used by the doctests
from .table import SymbolicDH, as_table, dh_table, entry, exact_trig  # noqa: F401

__all__ = ["abbreviate", "fkine", "joint_symbols", "link_transform", "link_transforms"]


def joint_symbols(n: int) -> tuple[tuple, tuple, tuple]:
    """The symbols ``(q1..qn), (qd1..qdn), (qdd1..qddn)`` used by every steps.

    >>> joint_symbols(2)
    ((q1, q2), (qd1, qd2), (qdd1, qdd2))
    """
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    q, qd, qdd = (tuple(sp.Symbol(f"{p}{i}") for i in range(1, n + 1)) for p in ("q", "qd", "qdd"))
    return q, qd, qdd


def link_transform(theta, d, a, alpha) -> sp.Matrix:
    """The D-H link transform ``A = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` of eq. 2-2, as a 4x4 Matrix.

    Twists within 1e-12 rad of a multiple of pi/2 give exact 0 / +-1.

    >>> th = sp.Symbol("theta")
    >>> link_transform(th, 0, sp.Symbol("a"), sp.pi / 2)
    Matrix([
    [cos(theta), 0,  sin(theta), a*cos(theta)],
    [sin(theta), 0, -cos(theta), a*sin(theta)],
    [         0, 1,           0,            0],
    [         0, 0,           0,            1]])
    """
    theta, d, a = entry(theta, "theta"), entry(d, "d"), entry(a, "a")
    ca, sa = exact_trig(entry(alpha, "alpha"))
    ct, st = sp.cos(theta), sp.sin(theta)
    return sp.Matrix(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


def _joint_trig(table: SymbolicDH, j: int, q) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(theta, cos theta, sin theta) of joint ``j``; ``theta = q_j + offset_j`` for a revolute
    joint."""
    if table.prismatic[j]:
        c, s = exact_trig(table.theta[j])
        return table.theta[j], c, s
    off = table.offset[j]
    co, so = exact_trig(off)
    if so == 0 and co in (1, -1):
        return q[j] + off, co * sp.cos(q[j]), co * sp.sin(q[j])
    if co == 0 and so in (1, -1):  # theta = q +- pi/2
        return q[j] + off, -so * sp.sin(q[j]), so * sp.cos(q[j])
    return q[j] + off, sp.cos(q[j] + off), sp.sin(q[j] + off)


def link_transforms(robot, q=None) -> list[sp.Matrix]:
    """The link transforms ``A_1 ... A_n`` of a D-H table (or numeric robot) in the joint symbols.

    ``q`` defaults to :func:`joint_symbols` ``q1 ... qn``. As in :class:`fruitarm.dh.Robot`, a
    revolute joint has ``theta = q + offset``, a prismatic one ``d = q + offset`` (angle
    ``theta``).
    """
    t = as_table(robot)
    q = joint_symbols(t.n)[0] if q is None else tuple(q)
    if len(q) != t.n:
        raise ValueError(f"q must have {t.n} entries, got {len(q)}")
    out = []
    for j in range(t.n):
        ca, sa = exact_trig(t.alpha[j])
        _, ct, st = _joint_trig(t, j, q)
        d = q[j] + t.offset[j] if t.prismatic[j] else t.d[j]
        a = t.a[j]
        out.append(
            sp.Matrix(
                [
                    [ct, -st * ca, st * sa, a * ct],
                    [st, ct * ca, -ct * sa, a * st],
                    [0, sa, ca, d],
                    [0, 0, 0, 1],
                ]
            )
        )
    return out


def _simplify_entries(M: sp.Matrix) -> sp.Matrix:
    return M.applyfunc(lambda e: sp.trigsimp(sp.expand(e)) if e.has(sp.sin, sp.cos) else e)


def fkine(robot, q=None, simplify: bool = True) -> sp.Matrix:
    """The end-effector transform ``T_n = A_1 A_2 ... A_n`` (eq. 2-3) of the link frames (no base
    or tool transform), in closed form.

    simplify: merge consecutive parallel revolute joints (twist 0) with ``trigsimp`` and multiply
        from the tip without expanding (readable nested form); ``False`` gives the plain product.

    >>> L = sp.Symbol("L")
    >>> fkine(dh_table([0, 0], [L, L], [0, 0]))[:2, 3].T
    Matrix([[L*(cos(q1) + cos(q1 + q2)), L*(sin(q1) + sin(q1 + q2))]])
    """
    t = as_table(robot)
    As = link_transforms(t, q)
    if not simplify:
        T = sp.eye(4)
        for A in As:
            T = T * A
        return T
    groups, j = [], 0
    while j < t.n:  # runs of revolute joints joined by twist 0
        G, k = As[j], j
        while (
            k + 1 < t.n
            and not t.prismatic[k]
            and not t.prismatic[k + 1]
            and exact_trig(t.alpha[k]) == (1, 0)
        ):
            k += 1
            G = G * As[k]
        groups.append(_simplify_entries(G) if k > j else G)
        j = k + 1
    T = groups[-1]
    for G in reversed(groups[:-1]):
        T = G * T
    return T.applyfunc(lambda e: sp.factor_terms(e) if e.is_Add else e)


def abbreviate(expr, n: int | None = None):
    """Write ``sin(q_i)``, ``cos(q_i)``, ``sin(q_i + q_j)`` ... as the symbols ``s_i, c_i, s_ij``.

    >>> q1, q2, q3 = joint_symbols(3)[0]
    >>> abbreviate(sp.sin(q1) * sp.cos(q2 + q3) + sp.cos(q1))
    c_1 + c_23*s_1
    """

    def index(arg):
        terms = sp.Add.make_args(arg)
        idx = []
        for term in terms:
            if not (term.is_Symbol and term.name.startswith("q") and term.name[1:].isdigit()):
                return None
            idx.append(term.name[1:])
        return "".join(sorted(idx, key=int))

    reps = {}
    for f in expr.atoms(sp.sin, sp.cos):
        i = index(f.args[0])
        if i is not None:
            reps[f] = sp.Symbol(("s_" if f.func is sp.sin else "c_") + i)
    return expr.xreplace(reps)
