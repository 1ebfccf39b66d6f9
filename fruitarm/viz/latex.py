r"""Displayed equations for the book: sympy results typeset as LaTeX, with the thesis's equation
numbers, and a plain-text form that is what nbval compares.

:class:`Equations` shows in Jupyter and in the built book as one aligned block (MathJax), e.g.::

    Equations(("{}^{0}T_2", T, "2-3"), (r"\tau", tau, "2-7"))

Each row is ``(lhs, rhs, tag)``: ``lhs`` a LaTeX string, ``rhs`` a sympy expression or Matrix
(or a LaTeX string), ``tag`` the thesis's equation number or ``None``. Options, for every row:

- ``digits`` rounds the floating-point numbers to that many significant digits, so stored
  outputs stay short and deterministic;
- ``collect`` (symbols such as the joint rates) groups the terms of each entry by them, each
  coefficient factored: ``(I_2 + l_2^2 m_2) \ddot q_2`` rather than ``I_2 \ddot q_2 + l_2^2 m_2
  \ddot q_2``;
- ``split`` writes a column vector as one row per component: ``"xyz"`` for a vector in space,
  ``(v)_x = ...``, ``"joints"`` for one entry per joint, ``(G)_1 = ...``;
- ``wrap`` breaks a sum after that many terms onto continuation lines, so long entries fit the
  page.
"""

from __future__ import annotations

import re
from typing import Any

import sympy as sp

__all__ = ["Equations"]

_TEX_NAMES = re.compile(r"\\([A-Za-z]+)")
_AXES = "xyz"


def _round(x, digits: int | None):
    if digits is None or isinstance(x, str):
        return x
    x = sp.sympify(x, strict=True)  # numbers and expressions only, never text
    floats = x.atoms(sp.Float)
    return x.xreplace({f: sp.Float(f, digits) for f in floats}) if floats else x


def _collect(x, syms):
    if not syms or isinstance(x, str):
        return x

    def one(e):
        e = sp.expand(e)
        # factor exact coefficients; floating-point ones stay as they are (factor would pull out
        # a float and leave 1.0 inside)
        return sp.collect(e, list(syms), func=None if e.atoms(sp.Float) else sp.factor)

    return x.applyfunc(one) if isinstance(x, sp.MatrixBase) else one(x)


_RATE = re.compile(r"^(qdd|qd)(\d+)$")


def _latex(x) -> str:
    """LaTeX of a sympy value; the rate symbols ``qd1``, ``qdd1`` print as dotted ``q_1``."""
    names = {}
    for sym in getattr(x, "free_symbols", ()):
        m = _RATE.match(sym.name)
        if m:
            names[sym] = rf"\{'ddot' if m.group(1) == 'qdd' else 'dot'}{{q}}_{{{m.group(2)}}}"
    return sp.latex(x, mat_delim="[", mat_str="matrix", symbol_names=names)


def _wrapped(x, wrap: int | None) -> list[str]:
    """LaTeX of ``x`` as lines of at most ``wrap`` terms (a sum), else one line."""
    if isinstance(x, str):
        return [x]
    if wrap is None or not isinstance(x, sp.Add) or len(x.args) <= wrap:
        return [_latex(x)]
    signed = []
    for t in x.as_ordered_terms():
        tex = _latex(t)
        signed.append(("-", tex[1:].lstrip()) if tex.startswith("-") else ("+", tex))
    lines = []
    for start in range(0, len(signed), wrap):
        pieces = []
        for j, (sign, body) in enumerate(signed[start : start + wrap]):
            if start == 0 and j == 0:
                pieces.append(body if sign == "+" else f"-{body}")
            else:
                pieces.append(f"{sign} {body}")
        lines.append(" ".join(pieces))
    return lines


def _plain_lhs(tex: str) -> str:
    """A rough plain-text form of a LaTeX left-hand side (``{}^{0}T_{2}`` -> ``0T2``)."""
    s = _TEX_NAMES.sub(lambda m: m.group(1), tex)
    return re.sub(r"[{}^_ ]|left|right", "", s)


class Equations:
    r"""Equations ``lhs = rhs (tag)``, one per row (see the module docstring).

    >>> q = sp.Symbol("q1")
    >>> e = Equations((r"\omega_1", sp.Matrix([0, 0, q]), "2-8"), digits=3)
    >>> print(repr(e))
    omega1 = [[0], [0], [q1]]   (2-8)
    >>> print(e._repr_latex_())  # doctest: +NORMALIZE_WHITESPACE
    $$\begin{aligned}\omega_1 &= \left[\begin{matrix}0\\0\\q_{1}\end{matrix}\right] &&
    \text{(2-8)}\end{aligned}$$
    """

    def __init__(
        self,
        *rows,
        digits: int | None = None,
        collect=None,
        split: str | None = None,
        wrap: int | None = None,
    ):
        if not rows:
            raise ValueError("Equations needs at least one (lhs, rhs, tag) row")
        for i, row in enumerate(rows):
            if not (isinstance(row, tuple) and len(row) == 3 and isinstance(row[0], str)):
                raise ValueError(
                    f"row {i} must be a tuple (lhs LaTeX string, rhs, tag), got {row!r}"
                )
        if digits is not None and (not isinstance(digits, int) or digits < 1):
            raise ValueError(
                f"digits must be a positive number of significant digits, got {digits!r}"
            )
        if wrap is not None and (not isinstance(wrap, int) or wrap < 1):
            raise ValueError(f"wrap must be a positive number of terms per line, got {wrap!r}")
        if split not in (None, "xyz", "joints"):
            raise ValueError(f"split must be None, 'xyz' or 'joints', got {split!r}")
        self.digits, self.wrap = digits, wrap
        out: list[tuple[str, Any, Any]] = []
        for lhs, rhs, tag in rows:
            rhs = _collect(_round(rhs, digits), collect)
            if (
                split
                and isinstance(rhs, sp.MatrixBase)
                and rhs.shape[1] == 1
                and (split == "joints" or rhs.shape[0] == 3)
            ):
                for k in range(rhs.shape[0]):
                    sub = _AXES[k] if split == "xyz" else str(k + 1)
                    out.append((rf"\left({lhs}\right)_{sub}", rhs[k], tag if k == 0 else None))
            else:
                out.append((lhs, rhs, tag))
        self.rows = tuple(out)

    def _repr_latex_(self) -> str:
        lines = []
        for lhs, rhs, tag in self.rows:
            parts = _wrapped(rhs, self.wrap)
            first = f"{lhs} &= {parts[0]}" + (rf" && \text{{({tag})}}" if tag else "")
            lines.append(first)
            lines += [rf"&\quad {p}" for p in parts[1:]]
        return r"$$\begin{aligned}" + r" \\ ".join(lines) + r"\end{aligned}$$"

    def __repr__(self) -> str:
        out = []
        for lhs, rhs, tag in self.rows:
            if isinstance(rhs, str):
                text = rhs
            else:
                text = sp.sstr(rhs.tolist() if isinstance(rhs, sp.MatrixBase) else rhs)
            out.append(f"{_plain_lhs(lhs)} = {text}" + (f"   ({tag})" if tag else ""))
        return "\n".join(out)
