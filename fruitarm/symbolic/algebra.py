"""Exact polynomial arithmetic for the dynamics derivations.

Every quantity of the Newton-Euler recursion of a D-H robot is a polynomial in ``s_j = sin q_j``,
``c_j = cos q_j`` (revolute joints), ``q_j`` (prismatic joints), the rates ``qd_j, qdd_j`` and the
table's parameters. :class:`Algebra` holds that polynomial ring (sympy's sparse ``PolyRing`` over
the rationals, far faster than expression trees) and keeps every polynomial in the canonical form
modulo ``s_j^2 + c_j^2 = 1`` (no ``s_j`` above the first power). Constant angles (twists, offsets)
that are multiples of pi/2 give exact 0, +-1; any other constant angle gets its own pair
``cos, sin`` of ring variables with the same relation, its value substituted only at the end.
Two expressions are then equal exactly when their polynomials are, so the tests compare the two
Newton-Euler forms exactly.

Floats of the table enter as the decimal fractions they print as (:func:`~.table.rational`); when
the table held floats, results come back with ``Float`` coefficients, otherwise exact.
"""

from __future__ import annotations

import sympy as sp
from sympy.polys.domains import QQ
from sympy.polys.rings import PolyRing

from .kinematics import joint_symbols
from .table import SymbolicDH, entry, exact_trig, rational

__all__ = ["Algebra", "constant_angles", "parallel_runs"]


def _table_exprs(t: SymbolicDH) -> list:
    out = list(t.a) + list(t.d) + list(t.mass) + list(t.armature) + list(t.gravity)
    out += [v for row in t.com for v in row] + [
        v for T in t.link_inertia for row in T for v in row
    ]
    out += [t.offset[j] for j in range(t.n) if t.prismatic[j]]
    return [rational(e) for e in out]  # entries are sympy values (SymbolicDH checks them)


def constant_angles(t: SymbolicDH) -> list:
    """The table's constant angles that are not multiples of pi/2 (twists, revolute offsets,
    prismatic joint angles), without repeats, in table order."""
    out: list = []
    for j in range(t.n):
        for angle in (t.alpha[j], t.theta[j] if t.prismatic[j] else t.offset[j]):
            if exact_trig(angle)[0] not in (-1, 0, 1) and not any(angle == a for a in out):
                out.append(angle)
    return out


def _generators(exprs) -> list:
    """Non-numeric atoms (symbols, cos(alpha) ...) the parameters are polynomials in, sorted."""
    gens = set()
    for e in exprs:
        if not e.is_Rational:
            gens |= set(sp.Poly(e).gens)
    return sorted(gens, key=sp.default_sort_key)


class Algebra:
    """The polynomial ring of one D-H table; optionally with the rates ``qd_j, qdd_j`` as
    variables.

    ``alg.s[j], alg.c[j]`` are sin and cos of joint ``j``'s variable (revolute), ``alg.q[j]`` the
    variable itself (prismatic); ``alg.qd[j], alg.qdd[j]`` exist when ``rates=True``.
    """

    def __init__(self, table: SymbolicDH, rates: bool = False):
        self.table = table
        n = table.n
        q, qd, qdd = joint_symbols(n)
        self.exact = not any(e.atoms(sp.Float) for e in _flat(table))
        self.params = _generators(_table_exprs(table))
        self.angles = constant_angles(table)
        names, images = [], []
        for j in range(n):
            if table.prismatic[j]:
                names.append(f"_q{j}")
                images.append(q[j])
            else:
                names += [f"_s{j}", f"_c{j}"]
                images += [sp.sin(q[j]), sp.cos(q[j])]
        if rates:
            names += [f"_qd{j}" for j in range(n)] + [f"_qdd{j}" for j in range(n)]
            images += list(qd) + list(qdd)
        for k, angle in enumerate(self.angles):
            names += [f"_sa{k}", f"_ca{k}"]
            images += list(exact_trig(angle))[::-1]
        names += [f"_p{k}" for k in range(len(self.params))]
        images += self.params
        self.ring = PolyRing(names, QQ)
        self.images = images
        gens = dict(zip(names, self.ring.gens))
        self._psub = {p: sp.Symbol(f"_p{k}") for k, p in enumerate(self.params)}
        self.s = [None if table.prismatic[j] else gens[f"_s{j}"] for j in range(n)]
        self.c = [None if table.prismatic[j] else gens[f"_c{j}"] for j in range(n)]
        self.q = [gens[f"_q{j}"] if table.prismatic[j] else None for j in range(n)]
        self.qd = [gens[f"_qd{j}"] for j in range(n)] if rates else None
        self.qdd = [gens[f"_qdd{j}"] for j in range(n)] if rates else None
        index = {g: k for k, g in enumerate(self.ring.gens)}
        self._pairs = [(index[self.s[j]], self.c[j]) for j in range(n) if not table.prismatic[j]]
        self._angle_gens = [(gens[f"_ca{k}"], gens[f"_sa{k}"]) for k in range(len(self.angles))]
        self._pairs += [(index[s], c) for c, s in self._angle_gens]
        self.zero, self.one = self.ring.zero, self.ring.one
        self.runs = parallel_runs(table)
        self.sum_images = list(images)
        self._sum_subs = []
        for run in self.runs:
            for prev, j in zip(run, run[1:]):
                Q = sum(q[k] for k in run[: run.index(j) + 1])
                self.sum_images[index[self.s[j]]] = sp.sin(Q)
                self.sum_images[index[self.c[j]]] = sp.cos(Q)
                S, C, Sp, Cp = self.s[j], self.c[j], self.s[prev], self.c[prev]
                self._sum_subs += [(S, S * Cp - C * Sp), (C, C * Cp + S * Sp)]

    # ------------------------------------------------------------------ conversion
    def const(self, x) -> object:
        """A table entry (number or expression in the parameters) as a ring element."""
        e = rational(entry(x, "value"))  # numbers and sympy values only, never text
        if e.is_Rational:
            return self.ring(QQ(int(e.p), int(e.q)))
        return self.ring.from_expr(e.xreplace(self._psub))

    def trig(self, angle) -> tuple[object, object]:
        """``(cos, sin)`` of a constant angle of the table as ring elements."""
        c, s = exact_trig(angle)
        if c in (-1, 0, 1):
            return self.const(c), self.const(s)
        for a, gens in zip(self.angles, self._angle_gens):
            if a == angle:
                return gens
        raise ValueError(f"angle {angle} is not one of the table's constant angles")

    def numeric(self, p):
        """``p`` with the cos/sin of numeric constant angles replaced by (decimal) numbers."""
        subs = []
        for a, (c, s) in zip(self.angles, self._angle_gens):
            if a.is_number:
                cv, sv = (rational(sp.Float(float(x))) for x in exact_trig(a))
                subs += [(c, QQ(int(cv.p), int(cv.q))), (s, QQ(int(sv.p), int(sv.q)))]
        return p.subs(subs) if subs and p else p

    def reduce(self, p):
        """Canonical form: every ``s_j^2`` replaced by ``1 - c_j^2`` until no power above 1 is
        left."""
        for k, c in self._pairs:
            while True:
                high = {m: v for m, v in p.items() if m[k] >= 2}
                if not high:
                    break
                low = self.ring.from_dict({m: v for m, v in p.items() if m[k] < 2})
                h = self.ring.from_dict(
                    {m[:k] + (m[k] - 2,) + m[k + 1 :]: v for m, v in high.items()}
                )
                p = low + h - h * c * c
        return p

    def sums(self, p):
        """``p`` rewritten in the angle sums of parallel joints: for a run of revolute joints with
        twist 0 between them (Puma joints 2, 3), the ring variables ``s_j, c_j`` of the later
        joints
        come to mean ``sin, cos(q_first + ... + q_j)`` (``s_23, c_23``); still canonical."""
        return self.reduce(p.compose(self._sum_subs)) if self._sum_subs and p else p

    def shortest(self, p) -> tuple[object, bool]:
        """``(p, False)`` or ``(sums(p), True)``, whichever has fewer terms (ties: ``p``)."""
        ps = self.sums(p)
        return (ps, True) if len(ps) < len(p) else (p, False)

    def expr(self, p, sums: bool = False) -> sp.Expr:
        """The sympy expression of ring element ``p`` in ``sin(q_j), cos(q_j), q_j, qd_j ...``;
        ``sums=True`` reads ``p`` as a result of :meth:`sums` (variables ``sin(q2 + q3)`` ...)."""
        if not p:
            return sp.Integer(0)
        images = self.sum_images if sums else self.images
        terms = []
        for monom, coeff in sorted(p.items()):
            c = sp.Rational(int(coeff.numerator), int(coeff.denominator))
            c = c if self.exact else sp.Float(float(c))
            factors = [g**e for g, e in zip(images, monom) if e]
            terms.append(sp.Mul(c, *factors))
        return sp.Add(*terms)


def parallel_runs(table: SymbolicDH) -> list[list[int]]:
    """Runs (0-based, length >= 2) of consecutive revolute joints whose axes are parallel, i.e. the
    twist between them is exactly 0 (Puma 560: ``[[1, 2]]``, joints 2 and 3)."""
    runs, cur = [], [0]
    for j in range(1, table.n):
        if (
            not table.prismatic[j]
            and not table.prismatic[j - 1]
            and exact_trig(table.alpha[j - 1]) == (1, 0)
        ):
            cur.append(j)
        else:
            runs.append(cur)
            cur = [j]
    runs.append(cur)
    return [r for r in runs if len(r) > 1]


def _flat(t: SymbolicDH):
    yield from t.alpha + t.a + t.d + t.offset + t.theta + t.mass + t.armature + t.gravity
    for row in t.com:
        yield from row
    for T in t.link_inertia:
        for row in T:
            yield from row
