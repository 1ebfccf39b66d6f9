"""Armstrong's explicit model (thesis eq. 2-7) extracted from the Newton-Euler torques:

    A(q) qdd + B(q) [qd qd] + C(q) [qd^2] + G(q) = tau

with ``[qd qd] = (qd1 qd2, qd1 qd3, ..., qd1 qdn, qd2 qd3, ..., qd_{n-1} qd_n)`` and
``[qd^2] = (qd1^2, ..., qdn^2)`` in the thesis's orderings (:func:`pairs`).

The torques are polynomial in ``qd`` (degree 2) and ``qdd`` (degree 1), so each matrix is one
recursion with special inputs (``method="special"``, the default and the fast way):

- ``G`` — ``qd = qdd = 0`` with gravity;
- column ``j`` of ``A`` — ``qdd = e_j``, ``qd = 0``, no gravity;
- column ``j`` of ``C`` — ``qd = e_j``, ``qdd = 0``, no gravity;
- column ``(j, k)`` of ``B`` — ``qd = e_j + e_k`` minus the two ``C`` columns.

``method="diff"`` derives the full ``tau(q, qd, qdd)`` once and differentiates it (slower; a
check).
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

from .algebra import Algebra
from .kinematics import joint_symbols
from .newton_euler import recursion
from .table import as_table

__all__ = [
    "Armstrong",
    "armstrong",
    "armstrong_form",
    "METHODS",
    "pairs",
    "torque",
    "velocity_products",
]

METHODS = ("special", "diff")


def pairs(n: int) -> list[tuple[int, int]]:
    """The thesis's ordering of ``[qd qd]`` as 0-based index pairs ``(j, k)``, ``j < k``.

    >>> pairs(4)
    [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    """
    return [(j, k) for j in range(n) for k in range(j + 1, n)]


def velocity_products(qd) -> tuple[sp.Matrix, sp.Matrix]:
    """The vectors ``[qd qd]`` (n(n-1)/2, 1) and ``[qd^2]`` (n, 1) of eq. 2-7 for symbols or
    numbers.

    >>> velocity_products(joint_symbols(3)[1])
    (Matrix([
    [qd1*qd2],
    [qd1*qd3],
    [qd2*qd3]]), Matrix([
    [qd1**2],
    [qd2**2],
    [qd3**2]]))
    """
    qd = list(qd)
    return (sp.Matrix([qd[j] * qd[k] for j, k in pairs(len(qd))]), sp.Matrix([x**2 for x in qd]))


class Armstrong(NamedTuple):
    """The four matrices of eq. 2-7 as ring polynomials (see :class:`~.algebra.Algebra`)."""

    alg: Algebra
    A: list  # n x n
    B: list  # n x n(n-1)/2
    C: list  # n x n
    G: list  # n

    def matrices(self, sums: bool = True) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
        """``(A, B, C, G)`` as sympy Matrices (``G`` is (n, 1)); with ``sums``, each entry in
        whichever of ``sin(q3)`` or ``sin(q2 + q3)`` (:meth:`~.algebra.Algebra.shortest`) is
        shorter."""
        n = self.alg.table.n

        def e(p):
            return self.alg.expr(*self.alg.shortest(p)) if sums else self.alg.expr(p)

        A = sp.Matrix(n, n, lambda i, j: e(self.A[i][j]))
        B = sp.Matrix(n, len(pairs(n)), lambda i, k: e(self.B[i][k]))
        C = sp.Matrix(n, n, lambda i, j: e(self.C[i][j]))
        return A, B, C, sp.Matrix([e(g) for g in self.G])


def _special(alg: Algebra, frame: str) -> Armstrong:
    n = alg.table.n
    run = recursion(frame)
    zero = [0] * n

    def unit(*idx):
        return [int(i in idx) for i in range(n)]

    G = run(alg, zero, zero, gravity=True)
    Acols = [run(alg, zero, unit(j), gravity=False) for j in range(n)]
    Ccols = [run(alg, unit(j), zero, gravity=False) for j in range(n)]
    Bcols = []
    for j, k in pairs(n):
        both = run(alg, unit(j, k), zero, gravity=False)
        Bcols.append([both[i] - Ccols[j][i] - Ccols[k][i] for i in range(n)])
    return Armstrong(alg, _rows(Acols, n), _rows(Bcols, n), _rows(Ccols, n), G)


def _rows(cols, n):
    return [[col[i] for col in cols] for i in range(n)]


def _diff(alg: Algebra, frame: str) -> Armstrong:
    n = alg.table.n
    tau = recursion(frame)(alg, gravity=True)
    rates = {g: 0 for g in alg.qd + alg.qdd}

    def at_rest(p):
        return p.subs(list(rates.items()))

    G = [at_rest(p) for p in tau]
    A = [[at_rest(p.diff(alg.qdd[j])) for j in range(n)] for p in tau]
    C = [
        [
            at_rest(p.diff(alg.qd[j]).diff(alg.qd[j])) * alg.const(sp.Rational(1, 2))
            for j in range(n)
        ]
        for p in tau
    ]
    B = [[at_rest(p.diff(alg.qd[j]).diff(alg.qd[k])) for j, k in pairs(n)] for p in tau]
    return Armstrong(alg, A, B, C, G)


def armstrong(
    robot, motor: bool = False, frame: str = "link", method: str = "special"
) -> Armstrong:
    """Eq. 2-7 of a robot as ring polynomials; see :func:`armstrong_form` for the arguments."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    table = as_table(robot, motor=motor)
    alg = Algebra(table, rates=method == "diff")
    return (_special if method == "special" else _diff)(alg, frame)


def armstrong_form(
    robot, motor: bool = False, frame: str = "link", method: str = "special", sums: bool = True
):
    """``(A, B, C, G)`` of eq. 2-7 as sympy matrices in the joint symbols ``q1 ... qn``.

    robot: a numeric :class:`fruitarm.dh.Robot` or a :class:`~.table.SymbolicDH`.
    motor: add the motor (armature) inertia ``Jm G^2`` to the diagonal of ``A``.
    frame: the Newton-Euler form used, ``"link"`` or ``"base"`` (identical results).
    method: ``"special"`` (recursions with unit inputs) or ``"diff"`` (differentiate tau).
    sums: write an entry in the angle sums of joints with parallel axes, ``sin(q2 + q3)``
        (Armstrong's ``s_23``), when that is shorter than in ``sin(q3)``; ``False``: always
        ``sin(q_j), cos(q_j)``. Both are exact and equal.

    ``A`` is (n, n) symmetric, ``B`` (n, n(n-1)/2) with columns in the order of :func:`pairs`,
    ``C`` (n, n), ``G`` (n, 1). Units: N m per rad/s^2, per (rad/s)^2, N m.

    >>> from fruitarm.symbolic.table import dh_table
    >>> L, m = sp.symbols("L m")
    >>> A, B, C, G = armstrong_form(dh_table([0, 0], [L, L], [0, 0], mass=[m, m],
    ...                                      gravity=(0, 0, 0)))
    >>> sp.factor(A[0, 1]), B.T, C[0, 1], C[1, 0]
    (L**2*m*(cos(q2) + 1), Matrix([[-2*L**2*m*sin(q2), 0]]), -L**2*m*sin(q2), L**2*m*sin(q2))
    """
    return armstrong(robot, motor=motor, frame=frame, method=method).matrices(sums=sums)


def torque(A, B, C, G, qd=None, qdd=None) -> sp.Matrix:
    """Eq. 2-7 assembled: ``A qdd + B [qd qd] + C [qd^2] + G`` (defaults: the rate symbols)."""
    n = A.shape[0]
    _, qds, qdds = joint_symbols(n)
    qd = qds if qd is None else qd
    qdd = qdds if qdd is None else qdd
    qq, q2 = velocity_products(qd)
    return A * sp.Matrix(qdd) + B * qq + C * q2 + G
