"""Symbolic D-H tables: the input of every derivation in :mod:`fruitarm.symbolic`.

A :class:`SymbolicDH` is a frozen value like :class:`fruitarm.dh.Robot`, but its entries are
sympy numbers or sympy expressions in symbols the caller created (a link length ``L``, a mass
``m2`` ...). Build one with :func:`dh_table` (per-link lists, like :func:`fruitarm.dh.dh_robot`) or
from a numeric robot with :func:`from_robot`. Entries are checked: a wrong length or an entry that
is not a number or a sympy expression raises :class:`ValueError` naming the field and the index.
Nothing is ever parsed from text (no ``sympify`` of user input).

Twists (and offsets) that are within 1e-12 rad of a multiple of pi/2 are made exact, so that
``cos(alpha)`` is exactly 0 or +-1 and the expressions stay small (:func:`exact_trig`).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import sympy as sp

__all__ = [
    "as_table",
    "dh_table",
    "entry",
    "exact_trig",
    "from_robot",
    "rational",
    "SNAP",
    "SymbolicDH",
]

#: Tolerance (rad) under which a float angle is taken as the exact multiple of pi/2.
SNAP = 1e-12

_QUARTER = {
    0: (sp.Integer(1), sp.Integer(0)),
    1: (sp.Integer(0), sp.Integer(1)),
    2: (sp.Integer(-1), sp.Integer(0)),
    3: (sp.Integer(0), sp.Integer(-1)),
}


def entry(x, name: str) -> sp.Expr:
    """One table entry as a sympy value: ints exact, floats as ``sympy.Float`` (0.0 as exact 0),
    sympy expressions unchanged. Anything else (text, None, bool, arrays, nan, complex) raises.

    >>> entry(0.0, "a[1]"), entry(2, "m[1]"), entry(sp.Symbol("L"), "a[2]")
    (0, 2, L)
    >>> entry("0.43", "a[2]")
    Traceback (most recent call last):
    ValueError: a[2] must be a real number or a sympy expression, got '0.43' (str)
    """
    if isinstance(x, (bool, np.bool_)):
        raise ValueError(f"{name} must be a real number or a sympy expression, got {x!r} (bool)")
    if isinstance(x, sp.Basic):
        if not isinstance(x, sp.Expr) or isinstance(x, sp.MatrixBase):
            raise ValueError(f"{name} must be a scalar sympy expression, got {x!r}")
        if x.is_number and (x.is_finite is False or x.is_extended_real is False or x.has(sp.nan)):
            raise ValueError(f"{name} must be finite and real, got {x}")
        return x
    if isinstance(x, numbers.Integral):
        return sp.Integer(int(x))
    if isinstance(x, numbers.Real):
        v = float(x)
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite, got {v}")
        return sp.Integer(0) if v == 0.0 else sp.Float(v)
    raise ValueError(
        f"{name} must be a real number or a sympy expression, got {x!r} ({type(x).__name__})"
    )


def exact_trig(angle: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """``(cos, sin)`` of a constant angle; exact when within :data:`SNAP` of a multiple of pi/2.

    >>> exact_trig(sp.Float(math.pi / 2)), exact_trig(sp.Float(-math.pi / 2))
    ((0, 1), (0, -1))
    >>> exact_trig(sp.pi / 3)
    (1/2, sqrt(3)/2)
    """
    if angle.is_number and not angle.free_symbols:
        v = float(angle)
        k = round(v / (math.pi / 2))
        if abs(v - k * math.pi / 2) < SNAP:
            return _QUARTER[k % 4]
        if isinstance(angle, sp.Float):
            return sp.Float(math.cos(v)), sp.Float(math.sin(v))
    return sp.cos(angle), sp.sin(angle)


def rational(x: sp.Expr) -> sp.Expr:
    """``x`` with every ``Float`` replaced by the decimal fraction it prints as (0.4318 ->
    2159/5000),
    so that derivations run in exact arithmetic on the numbers the caller wrote."""
    floats = x.atoms(sp.Float)
    if not floats:
        return x
    return x.xreplace({f: sp.Rational(Fraction(repr(float(f)))) for f in floats})


def _vector(values, n: int, name: str, conv=entry) -> tuple:
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise ValueError(f"{name} must be a list of {n} entries, got {values!r}")
    if len(values) != n:
        raise ValueError(f"{name} must have {n} entries (one per link), got {len(values)}")
    return tuple(conv(v, f"{name}[{i + 1}]") for i, v in enumerate(values))


def _triple(v, name):
    return _vector(v, 3, name)


def _tensor(v, name):
    rows = _vector(v, 3, name, conv=_triple)
    for i in range(3):
        for j in range(i):
            if sp.expand(rows[i][j] - rows[j][i]) != 0:
                raise ValueError(
                    f"{name} must be symmetric, got {name}[{i + 1},{j + 1}] = "
                    f"{rows[i][j]} but {name}[{j + 1},{i + 1}] = {rows[j][i]}"
                )
    return rows


def _tensor6(v, name):
    if hasattr(v, "__len__") and len(v) == 6:  # Toolbox order [Ixx Iyy Izz Ixy Iyz Ixz]
        xx, yy, zz, xy, yz, xz = v
        v = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
    return _tensor(v, name)


@dataclass(frozen=True)
class SymbolicDH:
    """A standard D-H table with sympy entries; one entry per link (``n`` links).

    Fields as in :class:`fruitarm.dh.Robot`: ``alpha, a, d, offset`` (rad, m), ``theta`` (the
    constant joint angle of a prismatic joint, whose ``d = q + offset``), ``prismatic``,
    ``mass`` (kg), ``com`` (n x 3, m, in the link frame), ``link_inertia`` (n x 3 x 3 about the
    centre of mass, link frame), ``armature`` (motor inertia referred to the joint, Jm G^2) and
    ``gravity`` (gravitational acceleration in the base frame, default (0, 0, -9.81) m/s^2).
    Construct it through :func:`dh_table` or :func:`from_robot`; direct construction validates too.
    """

    alpha: Sequence[Any]
    a: Sequence[Any]
    d: Sequence[Any]
    offset: Sequence[Any]
    theta: Sequence[Any]
    prismatic: Sequence[Any]
    mass: Sequence[Any]
    com: Sequence[Any]
    link_inertia: Sequence[Any]
    armature: Sequence[Any]
    gravity: Sequence[Any] = field(default=(0, 0, sp.Float(-9.81)))
    name: str = "symbolic robot"

    def __post_init__(self):
        if (
            isinstance(self.alpha, (str, bytes))
            or not hasattr(self.alpha, "__len__")
            or len(self.alpha) == 0
        ):
            raise ValueError(f"alpha must be a non-empty list of link twists, got {self.alpha!r}")
        n = len(self.alpha)
        for key in ("alpha", "a", "d", "offset", "theta", "mass", "armature"):
            object.__setattr__(self, key, _vector(getattr(self, key), n, key))
        object.__setattr__(self, "com", _vector(self.com, n, "com", conv=_triple))
        object.__setattr__(
            self, "link_inertia", _vector(self.link_inertia, n, "link_inertia", conv=_tensor6)
        )
        object.__setattr__(self, "gravity", _vector(self.gravity, 3, "gravity"))
        pr = self.prismatic
        if isinstance(pr, (str, bytes)) or not hasattr(pr, "__len__") or len(pr) != n:
            raise ValueError(
                f"prismatic must give True/False for each of the {n} links, got {pr!r}"
            )
        if not all(isinstance(p, (bool, np.bool_)) for p in pr):
            raise ValueError(f"prismatic must hold booleans, got {pr!r}")
        object.__setattr__(self, "prismatic", tuple(bool(p) for p in pr))

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.alpha)

    @property
    def free_symbols(self) -> set:
        """The symbols the table's entries depend on (parameters, not joint variables)."""
        out = set()
        for key in ("alpha", "a", "d", "offset", "theta", "mass", "armature", "gravity"):
            for v in getattr(self, key):
                out |= v.free_symbols
        for row in self.com:
            for v in row:
                out |= v.free_symbols
        for tensor in self.link_inertia:
            for row in tensor:
                for v in row:
                    out |= v.free_symbols
        return out

    def nomotor(self) -> SymbolicDH:
        """The same table without motor inertia (rigid links only)."""
        return dataclasses.replace(self, armature=(0,) * self.n)


def dh_table(
    alpha,
    a,
    d,
    offset=None,
    joint=None,
    *,
    theta=None,
    mass=None,
    com=None,
    inertia=None,
    armature=None,
    gravity=None,
    name="symbolic robot",
) -> SymbolicDH:
    """A :class:`SymbolicDH` from per-link lists; anything not given is zero.

    ``joint`` is a string or list of ``"R"``/``"P"``; ``theta`` the constant angle of prismatic
    joints; ``inertia`` rows are 3x3 tensors or Toolbox
    6-vectors ``[Ixx Iyy Izz Ixy Iyz Ixz]``.

    >>> L = sp.Symbol("L")
    >>> t = dh_table([0, 0], [L, L], [0, 0])
    >>> t.n, t.a, t.prismatic
    (2, (L, L), (False, False))
    >>> dh_table([0, 0], [1.0], [0, 0])
    Traceback (most recent call last):
    ValueError: a must have 2 entries (one per link), got 1
    """
    if isinstance(alpha, (str, bytes)) or not hasattr(alpha, "__len__") or len(alpha) == 0:
        raise ValueError(f"alpha must be a non-empty list of link twists, got {alpha!r}")
    n = len(alpha)
    joint = "R" * n if joint is None else joint
    if len(joint) != n or any(j not in ("R", "P") for j in joint):
        raise ValueError(f"joint must give 'R' or 'P' for each of the {n} links, got {joint!r}")
    zeros = (0,) * n
    return SymbolicDH(
        alpha=alpha,
        a=a,
        d=d,
        offset=zeros if offset is None else offset,
        theta=zeros if theta is None else theta,
        prismatic=tuple(j == "P" for j in joint),
        mass=zeros if mass is None else mass,
        com=[(0, 0, 0)] * n if com is None else com,
        link_inertia=[[(0, 0, 0)] * 3] * n if inertia is None else inertia,
        armature=zeros if armature is None else armature,
        gravity=(0, 0, sp.Float(-9.81)) if gravity is None else gravity,
        name=name,
    )


def from_robot(robot, *, motor: bool = False, lengths: str = "numeric") -> SymbolicDH:
    """The symbolic table of a numeric :class:`fruitarm.dh.Robot`.

    motor: include the motor inertia ``Jm G^2`` (the Toolbox's ``rne`` does) as ``armature``.
    lengths: ``"numeric"`` keeps the lengths as numbers; ``"symbolic"`` replaces every non-zero
        ``a_j`` and ``d_j`` by the symbol ``a_j`` / ``d_j`` (for readable kinematics, as in Paul's
        T6).

    >>> from fruitarm import puma560
    >>> t = from_robot(puma560(), lengths="symbolic")
    >>> t.a[1], t.d[3], t.alpha[0]
    (a2, d4, 1.57079632679490)
    """
    if lengths not in ("numeric", "symbolic"):
        raise ValueError(f"lengths must be 'numeric' or 'symbolic', got {lengths!r}")
    n = robot.n

    def length(kind, j, value):
        if lengths == "symbolic" and value != 0.0:
            return sp.Symbol(f"{kind}{j + 1}")
        return value

    return SymbolicDH(
        alpha=[float(x) for x in robot.alpha],
        a=[length("a", j, float(x)) for j, x in enumerate(robot.a)],
        d=[length("d", j, float(x)) for j, x in enumerate(robot.d)],
        offset=[float(x) for x in robot.offset],
        theta=[float(x) for x in robot.theta],
        prismatic=tuple(bool(p) for p in robot.prismatic),
        mass=[float(x) for x in robot.mass],
        com=[[float(x) for x in row] for row in robot.com],
        link_inertia=[
            [[float(x) for x in row] for row in tensor] for tensor in robot.link_inertia
        ],
        armature=[float(x) for x in robot.armature] if motor else [0] * n,
        gravity=[float(x) for x in robot.base[:3, :3].T @ robot.gravity],  # into the base frame
        name=robot.name,
    )


def as_table(robot, motor: bool = False) -> SymbolicDH:
    """``robot`` if it is already a :class:`SymbolicDH`, else :func:`from_robot` of it."""
    if isinstance(robot, SymbolicDH):
        return robot if motor else robot.nomotor()
    if hasattr(robot, "link_inertia") and hasattr(robot, "armature"):
        return from_robot(robot, motor=motor)
    raise ValueError(
        f"robot must be a fruitarm.dh.Robot or a SymbolicDH, got {type(robot).__name__}"
    )
