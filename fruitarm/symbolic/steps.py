r"""The recursive Newton-Euler equations of thesis chapter 2, step by step, in plain sympy.

:func:`fruitarm.symbolic.rne` computes the joint torques fast, in exact polynomial arithmetic, and
returns only the torques. This module runs the same two recursions (:mod:`.recursion`, written
once) on plain sympy expressions and keeps every intermediate quantity, so the book can print
each equation of the chapter for a small arm (one link after the other) and the tests can check
the two results against each other.
It is meant for arms of two or three links; for the Puma use :mod:`fruitarm.symbolic`.

- :func:`link_frame` — every vector in its own link's frame (thesis eqs. 2-12 ... 2-21 outward,
  2-22 ... 2-24 at the centres of mass, 2-29 ... 2-31 inward), as the Robotics Toolbox's ``rne``;
- :func:`base_frame` — every vector in the base frame (eqs. 2-8 ... 2-11, 2-22 ... 2-28).

Gravity enters as the thesis's boundary condition: the base accelerates by ``-gravity`` (upwards
by ``g`` for ``gravity = (0, 0, -g)``), ``omega_0 = omegadot_0 = 0``. For a prismatic joint the
standard Luh-Walker-Paul terms use ``z_{i-1}``, where eqs. 2-20 and 2-21 print ``{}^{i-1}z_i``; the
torque of eq. 2-31 is ``n_i . ({}^iR_{i-1} z_0)`` (the thesis prints
``{}^iR_{i+1}\,{}^{i-1}z_{i-1}``).
Motor inertia (``armature``) adds ``armature_i qdd_i`` to ``tau_i``.

>>> import sympy as sp
>>> from fruitarm.symbolic import dh_table
>>> m, L, g = sp.symbols("m L g", positive=True)
>>> pendulum = dh_table([0], [L], [0], mass=[m], gravity=(0, -g, 0))
>>> link_frame(pendulum).tau[0]
L**2*m*qdd1 + L*g*m*cos(q1)
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

from . import recursion as rec
from .kinematics import joint_symbols, link_transforms
from .table import SymbolicDH, as_table, dh_table, exact_trig

__all__ = ["base_frame", "link_frame", "planar_arm", "Steps"]

_Z0 = sp.Matrix([0, 0, 1])


class Steps(NamedTuple):
    """The quantities of one recursion, one entry per link ``i = 1 ... n`` (3x1 Matrices).

    ``frame`` is ``"link"`` (each vector in frame ``i``) or ``"base"`` (in frame 0). ``z`` is the
    joint axis ``z_{i-1}`` (in frame ``i-1`` for ``"link"``, i.e. ``(0, 0, 1)``), ``pstar`` the
    vector ``p*_i`` from origin ``i-1`` to origin ``i``, ``r`` the vector ``r*_i`` from origin
    ``i``
    to the centre of mass; ``w, wd`` angular velocity and acceleration, ``vd`` the linear
    acceleration of origin ``i`` (``pdd_i``), ``rdd`` that of the centre of mass, ``F, N`` the
    total force and moment on the link (eqs. 2-23, 2-24), ``f, n`` the force and moment exerted on
    link ``i`` by link ``i-1`` and ``tau`` the (n, 1) joint torques (eq. 2-28 / 2-31).
    """

    frame: str
    z: list
    pstar: list
    r: list
    w: list
    wd: list
    vd: list
    rdd: list
    F: list
    N: list
    f: list
    n: list
    tau: sp.Matrix


class _Simplifier:
    """Cheap exact simplification for one table (sympy's ``trigsimp`` takes seconds per quantity).

    An expression is expanded into a polynomial in ``s_j = sin q_j``, ``c_j = cos q_j`` (revolute
    joints), the rates and the parameters, reduced modulo ``s_j^2 + c_j^2 = 1`` (no ``s_j`` above
    the first power). Then each group of terms that share the same rates and parameters, e.g.
    ``g l2 m2 (c1 c2 - s1 s2)``, is written in the angle sums of parallel joints (``cos(q1 + q2)``)
    when that has fewer terms.
    """

    def __init__(self, table: SymbolicDH):
        q = joint_symbols(table.n)[0]
        rev = [j for j in range(table.n) if not table.prismatic[j]]
        S = {j: sp.Dummy(f"s{j + 1}") for j in rev}
        C = {j: sp.Dummy(f"c{j + 1}") for j in rev}
        self.to_poly = {**{sp.sin(q[j]): S[j] for j in rev}, **{sp.cos(q[j]): C[j] for j in rev}}
        self.plain = (
            [(S[j], C[j]) for j in rev],
            {**{S[j]: sp.sin(q[j]) for j in rev}, **{C[j]: sp.cos(q[j]) for j in rev}},
        )
        # angle sums: within a run of parallel revolute joints, joint j's variables come to mean
        # sin, cos(q_first + ... + q_j), written through the previous joint's sum
        subs, back, pairs, angle, prev = {}, {}, [], {}, None
        for j in rev:
            Sj, Cj = sp.Dummy(f"s{j + 1}_sum"), sp.Dummy(f"c{j + 1}_sum")
            if prev == j - 1 and exact_trig(table.alpha[prev]) == (1, 0):
                angle[j] = angle[prev] + q[j]
                Sp, Cp = pairs[-1]
                subs[S[j]], subs[C[j]] = Sj * Cp - Cj * Sp, Cj * Cp + Sj * Sp
            else:
                angle[j] = q[j]
                subs[S[j]], subs[C[j]] = Sj, Cj
            pairs.append((Sj, Cj))
            back[Sj], back[Cj] = sp.sin(angle[j]), sp.cos(angle[j])
            prev = j
        self.sums = (subs, pairs, back)
        self.trig = set(S.values()) | set(C.values())

    @staticmethod
    def _reduce(expr, pairs) -> dict:
        """``{monomial: coefficient}`` of ``expr`` over ``(s, c, ...)`` of ``pairs`` with every
        ``s^k`` (k >= 2) replaced by ``s^(k mod 2) (1 - c^2)^(k // 2)``; coefficients are
        expressions in the other symbols."""
        gens = [g for pair in pairs for g in pair]
        out: dict = {}
        for mono, coeff in sp.Poly(expr, *gens).as_dict().items():
            terms = {mono: coeff}
            for k in range(len(pairs)):
                i_s, i_c = 2 * k, 2 * k + 1
                nxt: dict = {}
                for m, c in terms.items():
                    half, rest = divmod(m[i_s], 2)
                    for r in range(half + 1):  # (1 - c^2)^half = sum binom (-1)^r c^(2r)
                        ml = list(m)
                        ml[i_s], ml[i_c] = rest, m[i_c] + 2 * r
                        mm = tuple(ml)
                        nxt[mm] = nxt.get(mm, 0) + c * sp.binomial(half, r) * (-1) ** r
                terms = nxt
            for m, c in terms.items():
                out[m] = out.get(m, 0) + c
        return {m: c for m, c in out.items() if c != 0}

    @staticmethod
    def _expr(terms: dict, pairs) -> sp.Expr:
        gens = [g for pair in pairs for g in pair]
        return sp.Add(*[c * sp.Mul(*[g**e for g, e in zip(gens, m)]) for m, c in terms.items()])

    def __call__(self, e):
        if any(f.args[0].is_Add for f in sp.sympify(e, strict=True).atoms(sp.sin, sp.cos)):
            e = sp.expand_trig(e)  # sin(q1 + q2) -> products of sin q_j, cos q_j
        e = sp.expand(e).xreplace(self.to_poly)
        pairs, back = self.plain
        if not pairs or not (e.free_symbols & self.trig):
            return e.xreplace(back)
        # group the reduced terms by their non-trig factor (rates and parameters)
        groups: dict = {}
        for m, c in self._reduce(e, pairs).items():
            for factor, k in sp.expand(c).as_coefficients_dict().items():
                groups.setdefault(factor, {})
                groups[factor][m] = groups[factor].get(m, 0) + k
        subs, spairs, sback = self.sums
        out = []
        for factor, trig in groups.items():
            trig = {m: k for m, k in trig.items() if k != 0}
            if not trig:
                continue
            plain = self._expr(trig, pairs)
            summed = self._reduce(sp.expand(plain.xreplace(subs)), spairs)
            if len(summed) < len(trig):
                out.append(factor * self._expr(summed, spairs).xreplace(sback))
            else:
                out.append(factor * plain.xreplace(back))
        return sp.expand(sp.Add(*out))


def _setup(robot):
    """The table, its rates, and its links as plain sympy values (:class:`~.recursion.Link`):
    ``cos, sin theta`` read off the link transforms of eq. 2-2, ``p* = [a, d sin alpha,
    d cos alpha]`` in frame ``i``."""
    t: SymbolicDH = (
        as_table(robot, motor=True) if isinstance(robot, SymbolicDH) else as_table(robot)
    )
    q, qd, qdd = joint_symbols(t.n)
    links = []
    for j, A in enumerate(link_transforms(t, q)):
        ct, st, ca, sa = A[0, 0], A[1, 0], A[2, 2], A[2, 1]
        d = A[2, 3]  # d (revolute) or q + offset (prismatic)
        links.append(
            rec.Link(
                ct,
                st,
                ca,
                sa,
                [t.a[j], d * sa, d * ca],
                list(t.com[j]),
                [list(row) for row in t.link_inertia[j]],
                t.mass[j],
                bool(t.prismatic[j]),
                t.armature[j],
            )
        )
    g0 = [-x for x in t.gravity]  # boundary condition: base accelerates by -g
    return t, (qd, qdd), links, g0


def link_frame(robot, simplify: bool = True) -> Steps:
    """The link-frame recursion (eqs. 2-12 ... 2-24, 2-29 ... 2-31) with all intermediates.

    robot: a :class:`~fruitarm.symbolic.table.SymbolicDH` (its ``armature`` is used) or a numeric
    :class:`fruitarm.dh.Robot` (rigid links only). simplify: reduce every intermediate modulo
    ``sin^2 + cos^2 = 1`` and write it in angle sums where shorter (readable; fine for two or three
    links); ``False`` leaves the raw products.
    """
    t, (qd, qdd), links, g0 = _setup(robot)
    keep = _Keeper(t, simplify)
    tau = rec.link_frame(rec.Plain(sp.Integer(0)), links, qd, qdd, g0, keep.record)
    keep.out["z"] = [_Z0] * t.n
    return keep.steps("link", tau)


def base_frame(robot, simplify: bool = True) -> Steps:
    """The base-frame recursion (eqs. 2-8 ... 2-11, 2-22 ... 2-28) with all intermediates, every
    vector in frame 0; arguments as :func:`link_frame`."""
    t, (qd, qdd), links, g0 = _setup(robot)
    keep = _Keeper(t, simplify)
    tau = rec.base_frame(rec.Plain(sp.Integer(0)), links, qd, qdd, g0, sp.Integer(1), keep.record)
    return keep.steps("base", tau)


class _Keeper:
    """Collects the (simplified) quantities of a recursion; the recursion itself runs on the raw
    products, so that every stored quantity is simplified from polynomials in sin, cos q_j."""

    KEYS = ("z", "pstar", "r", "w", "wd", "vd", "rdd", "F", "N", "f", "n")

    def __init__(self, table, simplify: bool):
        self.simp = _Simplifier(table) if simplify else None
        self.out = {k: [None] * table.n for k in self.KEYS}

    def tidy(self, v):
        return v if self.simp is None else v.applyfunc(self.simp)

    def record(self, j: int, name: str, vector) -> None:
        self.out[name][j] = self.tidy(sp.Matrix(vector))

    def steps(self, frame, tau) -> Steps:
        # one argument per KEYS field, which mypy cannot count through the generator
        fields = (self.out[k] for k in self.KEYS)
        return Steps(frame, *fields, self.tidy(sp.Matrix(tau)))  # type: ignore[call-arg]


def planar_arm(n: int = 2, gravity: str = "y"):
    """A planar arm of ``n`` revolute links in symbols, the textbook example of eq. 2-7.

    Link ``i`` has length ``L_i`` (D-H ``a_i``, twist 0), mass ``m_i`` with its centre of mass
    ``l_i`` before the joint-``i+1`` end of the link (``r*_i = (l_i - L_i, 0, 0)`` in frame ``i``),
    and moment of inertia ``I_i`` about the axis ``z`` through the centre of mass. ``gravity``:
    ``"y"`` (the arm moves in a vertical plane, gravity ``(0, -g, 0)``) or ``"none"``.
    Returns the :class:`~fruitarm.symbolic.table.SymbolicDH`.

    >>> planar_arm(2).a
    (L1, L2)
    """
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"n must be a positive number of links, got {n!r}")
    if gravity not in ("y", "none"):
        raise ValueError(f"gravity must be 'y' or 'none', got {gravity!r}")
    L = sp.symbols(f"L1:{n + 1}", positive=True)
    lc = sp.symbols(f"l1:{n + 1}", positive=True)
    m = sp.symbols(f"m1:{n + 1}", positive=True)
    Izz = sp.symbols(f"I1:{n + 1}", positive=True)
    g = sp.Symbol("g", positive=True)
    return dh_table(
        [0] * n,
        list(L),
        [0] * n,
        mass=list(m),
        com=[(lc[i] - L[i], 0, 0) for i in range(n)],
        inertia=[[(0, 0, 0), (0, 0, 0), (0, 0, Izz[i])] for i in range(n)],
        gravity=(0, -g, 0) if gravity == "y" else (0, 0, 0),
        name=f"planar {n}-link arm",
    )
