"""Code generation for Armstrong's model: nesting, common-subexpression elimination and a
vectorised numpy module.

The entries of ``A`` (upper triangle), ``B``, ``C`` and ``G`` are written in nested (Horner) form
in ``s_j, c_j`` (``s_23, c_23`` for the later joints of a run with parallel axes) straight
from their polynomials, then ``sympy.cse`` finds the sub-expressions they
share. The emitted functions take ``q`` of shape ``(n,)`` (Python floats and ``math``, fast for
one sample) or ``(N, n)`` (one numpy operation per sub-expression over all N samples).
:func:`op_counts` reports ``sympy.count_ops`` before and after each step. The torque function
``tau`` is not assembled from these entries: it is the Newton-Euler recursion written out by
:mod:`.straight` (fewer operations than ``A qdd + B [qd qd] + C [qd^2] + G``).
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from . import straight
from .explicit import Armstrong, pairs
from .template import MODULE

__all__ = [
    "angle_joints",
    "code_symbols",
    "entries",
    "FORMS",
    "module_source",
    "nested",
    "op_counts",
    "optimise",
    "Optimised",
]


class _Printer(PythonCodePrinter):
    """Plain arithmetic; floats printed with ``repr`` so that they round-trip exactly."""

    def _print_Float(self, e):
        return repr(float(e))

    def _print_Rational(self, e):
        return repr(float(e))

    def _print_Integer(self, e):
        return str(int(e))

    def _print_Add(self, e, order=None):
        """Positive terms first (``b - a*c`` rather than ``-a*c + b``: no unary minus on
        arrays)."""
        terms = list(e.args)
        pos = [t for t in terms if not t.could_extract_minus_sign()]
        neg = [-t for t in terms if t.could_extract_minus_sign()]
        pos.sort(key=sp.default_sort_key)
        neg.sort(key=sp.default_sort_key)
        if not pos:
            return (
                "-(" + " + ".join(self._print(t) for t in neg) + ")"
                if len(neg) > 1
                else "-" + self.parenthesize(neg[0], 40)
            )
        out = " + ".join(self.parenthesize(t, 40) for t in pos)
        return out + "".join(" - " + self.parenthesize(t, 40) for t in neg)


FORMS = ("shortest", "sums", "plain")


def _label(joints) -> str:
    """``(1, 2)`` -> ``"23"`` (1-based digits; joined by ``_`` beyond joint 9)."""
    parts = [str(j + 1) for j in joints]
    return "".join(parts) if all(len(p) == 1 for p in parts) else "_".join(parts)


def angle_joints(alg, sums: bool) -> list[tuple[int, ...]]:
    """The joints summed in each joint's angle variable: ``(j,)``, or for a later joint of a run of
    parallel joints with ``sums`` the run up to it, ``(1, 2)``
    (see :meth:`~.algebra.Algebra.sums`)."""
    out: list[tuple[int, ...]] = [(j,) for j in range(alg.table.n)]
    if sums:
        for run in alg.runs:
            for k, j in enumerate(run[1:], start=2):
                out[j] = tuple(run[:k])
    return out


def code_symbols(alg, sums: bool = False) -> list[sp.Symbol]:
    """One symbol per joint ring variable: ``s1, c1, ..., s23, c23`` (revolute; ``s23`` with
    ``sums``), ``q1`` (prismatic)."""
    out = []
    for j, js in enumerate(angle_joints(alg, sums)):
        lab = _label(js)
        if alg.table.prismatic[j]:
            out.append(sp.Symbol(f"q{j + 1}"))
        else:
            out += [sp.Symbol(f"s{lab}"), sp.Symbol(f"c{lab}")]
    return out


def _coeff(alg, v):
    c = sp.Rational(int(v.numerator), int(v.denominator))
    return c if alg.exact else sp.Float(float(c))


def nested(alg, p, symbols, order=None) -> sp.Expr:
    """Ring polynomial ``p`` in Horner form as a sympy expression; the variables (``symbols``, one
    per ring variable) are taken in ``order`` (indices, default ring order)."""
    k_max = len(symbols)
    order = list(range(k_max)) if order is None else list(order)
    if any(any(m[k_max:]) for m in p.keys()):
        raise ValueError("nested() needs a polynomial in the joint variables only (numeric table)")

    def rec(terms, pos):
        if pos == len(order):
            return sp.Add(*[_coeff(alg, v) for v in terms.values()])
        k = order[pos]
        if all(m[k] == 0 for m in terms):
            return rec(terms, pos + 1)
        groups = {}
        for m, v in terms.items():
            groups.setdefault(m[k], {})[m] = v
        out = sp.Integer(0)
        for e in range(max(groups), -1, -1):
            out = out * symbols[k] + (rec(groups[e], pos + 1) if e in groups else 0)
        return out

    return rec(dict(p.items()), 0) if p else sp.Integer(0)


def entries(arm: Armstrong) -> list[tuple[str, object]]:
    """``(name, polynomial)`` of every independent entry: ``A_i_j`` (i <= j), ``B_i_k``, ``C_i_j``,
    ``G_i`` (0-based indices, ``k`` in the order of :func:`~.armstrong.pairs`)."""
    n = arm.alg.table.n
    out = [(f"A_{i}_{j}", arm.A[i][j]) for i in range(n) for j in range(i, n)]
    out += [(f"B_{i}_{k}", arm.B[i][k]) for i in range(n) for k in range(len(pairs(n)))]
    out += [(f"C_{i}_{j}", arm.C[i][j]) for i in range(n) for j in range(n)]
    return out + [(f"G_{i}", arm.G[i]) for i in range(n)]


def _count(exprs) -> int:
    return int(sum(sp.count_ops(e) for e in exprs))


class Optimised(NamedTuple):
    """The non-zero entries: names, nested expressions, their CSE (replacements, reduced),
    counts."""

    names: list
    nested: list
    repl: list
    red: list
    counts: dict


def optimise(arm: Armstrong, form: str = "sums", order=None) -> Optimised:
    """CSE of the nested non-zero entries (see :class:`Optimised`).

    form: each entry in ``sin(q3)`` (``"plain"``), in the angle sums ``sin(q2 + q3)`` of parallel
        joints (``"sums"``, default: the fewest operations for the Puma), or in whichever has
        fewer terms (``"shortest"``).
    ``counts`` gives ``sympy.count_ops`` of the entries expanded in ``sin(q_j), cos(q_j)``
    (``"expanded"``), expanded in the chosen form (``"form"``), nested (Horner, ``"nested"``)
    and after CSE (``"cse"``: replacements plus reduced expressions).
    """
    if form not in FORMS:
        raise ValueError(f"form must be one of {FORMS}, got {form!r}")
    alg = arm.alg
    syms = {False: code_symbols(alg, False), True: code_symbols(alg, True)}
    ent = []
    for name, p in entries(arm):
        if p:
            q, summed = (
                (p, False)
                if form == "plain"
                else (alg.sums(p), True)
                if form == "sums"
                else alg.shortest(p)
            )
            ent.append((name, q, summed))
    expanded = [alg.expr(p) for _, p in entries(arm) if p]
    chosen = [alg.expr(q, sums=summed) for _, q, summed in ent]
    nest = [nested(alg, alg.numeric(q), syms[summed], order) for _, q, summed in ent]
    repl, red = _inline_negations(
        *sp.cse(nest, symbols=sp.numbered_symbols("x"), order="canonical", optimizations="basic")
    )
    counts = {
        "expanded": _count(expanded),
        "form": _count(chosen),
        "nested": _count(nest),
        "cse": _count([v for _, v in repl]) + _count(red),
    }
    return Optimised([name for name, _, _ in ent], nest, repl, red, counts)


def _inline_negations(repl, red):
    """Keep every temporary positive: ``x = -y`` is dropped and ``x = -(expr)`` becomes
    ``x = expr``, the sign moving into the expressions that use ``x`` (where it is mostly a
    subtraction instead of a unary minus on an array)."""
    out, sub = [], {}
    for x, v in repl:
        v = v.xreplace(sub)
        if v.could_extract_minus_sign():
            if (-v).is_Symbol:
                sub[x] = v
                continue
            v, sub[x] = -v, -x
        out.append((x, v))
    return out, [e.xreplace(sub) for e in red]


def op_counts(arm: Armstrong, form: str = "sums") -> dict[str, int]:
    """``sympy.count_ops`` of all entries: expanded, in the chosen form, nested, after CSE (see
    :func:`optimise`); and ``"tau"``: the arithmetic operations of the generated torque code (the
    straight-line link-frame recursion of :mod:`.straight`)."""
    return {
        **optimise(arm, form).counts,
        "tau": straight.op_count(straight.tau_statements(arm.alg.table)[0]),
    }


def _with_dels(stmts, keep) -> list[str]:
    """Print ``(target, expr)`` statements, deleting each temporary after its last use so that
    numpy reuses the memory of dead arrays (much faster than keeping hundreds alive)."""
    printer = _Printer()
    last = {}
    for k, (_, e) in enumerate(stmts):
        for sym in e.free_symbols:
            last[sym.name] = k
    defined = {t for t, _ in stmts}
    lines = []
    for k, (t, e) in enumerate(stmts):
        lines.append(f"    {t} = {printer.doprint(e)}")
        dead = sorted(
            (v for v, kk in last.items() if kk == k and v in defined and v not in keep),
            key=lambda v: (v[0], len(v), v),
        )
        if dead:
            lines.append(f"    del {', '.join(dead)}")
    return lines


def module_source(arm: Armstrong, title: str, source: str, form: str = "sums") -> str:
    """The text of the generated module for ``arm`` (deterministic for the same input)."""
    alg = arm.alg
    n = alg.table.n
    if alg.params or any(alg.table.prismatic):
        raise ValueError(
            "code generation needs a numeric table of revolute joints; "
            f"free parameters: {alg.params}"
        )
    names, nest, repl, red, counts = optimise(arm, form)
    used = set().union(*(v.free_symbols for _, v in repl), *(e.free_symbols for e in red))
    angles = sorted(
        {
            js
            for summed in (False, True)
            for js, j in zip(angle_joints(alg, summed), range(n))
            if {sp.Symbol(f"s{_label(js)}"), sp.Symbol(f"c{_label(js)}")} & used
        }
    )
    args = [f"{f}{_label(js)}" for js in angles for f in "sc"]
    entry_stmts = [(x.name, v) for x, v in repl] + list(zip(names, red))
    tau_stmts, tau_joints = straight.tau_statements(alg.table)
    counts["tau"] = straight.op_count(tau_stmts)
    taus = [f"tau{i}" for i in range(n)]
    tau_args = [f"{f}{j + 1}" for j in tau_joints for f in "sc"]
    keep = set(names)
    grav = tuple(float(g) for g in alg.table.gravity)
    comma = "," if n == 1 else ""
    rates = "\n    ".join(", ".join(f"{v}{j}" for j in range(n)) + f"{comma} = {v}" for v in "uw")
    return MODULE.format(
        title=title,
        source=source,
        n=n,
        nm1=n - 1,
        npairs=len(pairs(n)),
        counts=", ".join(f"{k} {v}" for k, v in counts.items() if v is not None),
        pairs=repr(tuple(pairs(n))),
        gravity=repr(grav),
        angles=repr(tuple(angles)),
        tau_angles=repr(tuple((j,) for j in tau_joints)),
        names=_wrap_tuple(names),
        args=", ".join(args),
        tau_args=", ".join(tau_args + ["u", "w"]),
        entries_body="\n".join(_with_dels(entry_stmts, keep)) or "    pass",
        entry_tuple="(" + ", ".join(names) + ("," if len(names) == 1 else "") + ")",
        unpack=rates,
        tau_body="\n".join(straight.print_lines(tau_stmts, set(taus))),
        taus=", ".join(taus),
    )


def _wrap_tuple(names, width=96) -> str:
    lines, cur = [], "("
    for name in names:
        item = repr(name) + ", "
        if len(cur) + len(item) > width:
            lines.append(cur.rstrip())
            cur = "    "
        cur += item
    lines.append(cur.rstrip() + ")")
    return "\n".join(lines)
