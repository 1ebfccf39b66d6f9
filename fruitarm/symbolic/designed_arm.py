"""The designer's three-joint arm (thesis chapter 5) with its link length ``L`` as a symbol.

The first three links of the Puma 560, scaled to two equal links of length ``L`` (upper arm
``a2 = L``, forearm ``d4 = L`` along ``z3``), under the chapter's assumptions, written as formulas:

- mass proportional to length at the Puma's density: ``m_j = rho_j L`` (links 2, 3);
- centre of gravity proportional to length: ``r_j = (r_j,puma / L_puma) L``;
- inertia from Armstrong's suspension model (eq. 5-1), ``I ∝ M r^2``: ``(I_puma / L_puma^3) L^3``
  about axes across the link; about the link's own long axis (``x2``, ``z3``) the radius is the
  cross-section's, so ``I ∝ M ∝ L`` (``inertia="suspension"``) — or every axis ``∝ L^3``
  (``inertia="cube"``, the plain reading of "mass x length^2");
- link 1 (no D-H length) keeps the Puma's values; the Puma's offsets ``d2, a3`` and the lateral
  centre-of-gravity offset of link 2 are dropped (``offsets="none"``) or scaled (``"puma"``).

The rule is :func:`fruitarm.models.scaling.scaled_parameters`, the one that
:func:`fruitarm.designer.scaled_arm` applies to numbers; here it is applied to the symbol ``L``.
The forearm length ``d4 = L`` is the tool offset of link 3 and does not enter the dynamics except
through link 3's centre of gravity.
"""

from __future__ import annotations

import sympy as sp

from ..models import puma560
from ..models.scaling import INERTIA, OFFSETS, reference_lengths, scaled_parameters  # noqa: F401
from .explicit import armstrong_form
from .table import SymbolicDH, dh_table

__all__ = ["designer_arm_dynamics", "designer_arm_table", "length_symbol"]


def length_symbol() -> sp.Symbol:
    """The link length ``L`` (m), positive."""
    return sp.Symbol("L", positive=True)


def _scaled(value, power: int, L, L0) -> sp.Expr:
    """``value (L / L0)^power`` written as ``c L^power`` with a float ``c`` (0 stays exact)."""
    v = float(value)
    if v == 0.0:
        return sp.Integer(0)
    return sp.Float(v) if power == 0 else sp.Float(v / float(L0) ** power) * L**power


def designer_arm_table(
    L=None, *, offsets: str = "none", inertia: str = "suspension", motor: bool = False, puma=None
) -> SymbolicDH:
    """The symbolic D-H table of the designed arm with link length ``L`` (default the symbol
    ``L``).

    ``puma`` (default ``puma560("thesis")``) is the model scaled; ``motor=True`` keeps its joint
    1-3 motor inertia ``Jm G^2`` as armature. Numbers enter as the exact decimals of the data.

    >>> t = designer_arm_table()
    >>> t.a, t.mass[1], t.com[2]
    ((0, L, 0), 23.6220472440945*L, (0, 0, 0.500231588698472*L))
    """
    puma = puma560("thesis") if puma is None else puma
    L = length_symbol() if L is None else L
    L0 = reference_lengths(puma)  # the Puma's length behind each link's scale
    par = scaled_parameters(
        puma, lambda v, pw, j: _scaled(v, pw, L, L0[j]), L, offsets=offsets, inertia=inertia
    )
    return dh_table(
        alpha=[float(x) for x in puma.alpha[:3]],
        a=par["a"],
        d=par["d"],
        offset=[float(x) for x in puma.offset[:3]],
        mass=par["mass"],
        com=par["com"],
        inertia=par["inertia"],
        armature=[float(x) for x in puma.armature[:3]] if motor else None,
        gravity=[float(x) for x in puma.gravity],
        name="designed arm (symbolic L)",
    )


def designer_arm_dynamics(L=None, *, sums: bool = True, **kw):
    """Armstrong's ``(A, B, C, G)`` (eq. 2-7) of the designed arm in ``q1, q2, q3`` and ``L``.

    Keywords as :func:`designer_arm_table`. With ``offsets="none"`` and ``inertia="cube"`` every
    entry of ``A, B, C`` is ``L^3`` times a function of ``q`` and ``G`` is ``L^2`` times one (the
    arm is the Puma's scaled geometrically); the default ``"suspension"`` inertia adds terms
    linear in ``L``.

    >>> A, B, C, G = designer_arm_dynamics(inertia="cube")
    >>> L = length_symbol()
    >>> sp.Poly(sp.expand(A[1, 1]), L).monoms(), sp.Poly(G[1], L).monoms()
    ([(3,)], [(2,)])
    """
    return armstrong_form(designer_arm_table(L, **kw), motor=kw.get("motor", False), sums=sums)
