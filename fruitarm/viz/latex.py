r"""Displayed equations for the book: sympy results typeset as LaTeX, with the thesis's equation
numbers, and a plain-text form that is what nbval compares.

:class:`Equations` shows in Jupyter and in the built book as one aligned block (MathJax), e.g.::

    Equations(("{}^{0}T_2", T, "2-3"), (r"\tau", tau, "2-7"))

Each row is ``(lhs, rhs, tag)``: ``lhs`` a LaTeX string, ``rhs`` a sympy expression or Matrix
(or a LaTeX string), ``tag`` the thesis's equation number or ``None``. ``digits`` rounds the
floating-point numbers of every ``rhs`` to that many significant digits, so stored outputs stay
short and deterministic.
"""
from __future__ import annotations

import re

import sympy as sp

_TEX_NAMES = re.compile(r"\\([A-Za-z]+)")


def _tex(x, digits: int | None) -> str:
    if isinstance(x, str):
        return x
    return sp.latex(_round(x, digits), mat_delim="[", mat_str="matrix")


def _round(x, digits: int | None):
    if digits is None or isinstance(x, str):
        return x
    x = sp.sympify(x)
    floats = x.atoms(sp.Float)
    return x.xreplace({f: sp.Float(f, digits) for f in floats}) if floats else x


def _plain_lhs(tex: str) -> str:
    """A rough plain-text form of a LaTeX left-hand side (``{}^{0}T_{2}`` -> ``0T2``)."""
    s = _TEX_NAMES.sub(lambda m: m.group(1), tex)
    return re.sub(r"[{}^_ ]", "", s)


class Equations:
    r"""Equations ``lhs = rhs (tag)``, one per row (see the module docstring).

    >>> q = sp.Symbol("q1")
    >>> e = Equations((r"\omega_1", sp.Matrix([0, 0, q]), "2-8"), digits=3)
    >>> print(repr(e))
    omega1 = [[0], [0], [q1]]   (2-8)
    >>> print(e._repr_latex_())
    $$\begin{aligned}\omega_1 &= \left[\begin{matrix}0\\0\\q_{1}\end{matrix}\right] && \text{(2-8)}\end{aligned}$$
    """

    def __init__(self, *rows, digits: int | None = None):
        if not rows:
            raise ValueError("Equations needs at least one (lhs, rhs, tag) row")
        for i, row in enumerate(rows):
            if not (isinstance(row, tuple) and len(row) == 3 and isinstance(row[0], str)):
                raise ValueError(f"row {i} must be a tuple (lhs LaTeX string, rhs, tag), got {row!r}")
        if digits is not None and (not isinstance(digits, int) or digits < 1):
            raise ValueError(f"digits must be a positive number of significant digits, got {digits!r}")
        self.rows = rows
        self.digits = digits

    def _repr_latex_(self) -> str:
        lines = []
        for lhs, rhs, tag in self.rows:
            line = f"{lhs} &= {_tex(rhs, self.digits)}"
            if tag:
                line += rf" && \text{{({tag})}}"
            lines.append(line)
        return r"$$\begin{aligned}" + r" \\ ".join(lines) + r"\end{aligned}$$"

    def __repr__(self) -> str:
        out = []
        for lhs, rhs, tag in self.rows:
            if isinstance(rhs, str):
                text = rhs
            else:
                r = _round(rhs, self.digits)
                text = sp.sstr(r.tolist() if isinstance(r, sp.MatrixBase) else r)
            out.append(f"{_plain_lhs(lhs)} = {text}" + (f"   ({tag})" if tag else ""))
        return "\n".join(out)
