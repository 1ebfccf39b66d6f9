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

These are the assumptions of :func:`fruitarm.designer.scaled_arm` (which builds the numeric arm);
this module does not import it. The forearm length ``d4 = L`` is the tool offset of link 3 and
does not enter the dynamics except through link 3's centre of gravity.
"""
from __future__ import annotations

import sympy as sp

from .armstrong import armstrong_form
from .table import SymbolicDH, dh_table

OFFSETS = ("none", "puma")
INERTIA = ("suspension", "cube")
#: Index of each link's own long axis in its frame (link 1: none, link 2: x2, link 3: z3).
LONG_AXIS = (None, 0, 2)


def length_symbol() -> sp.Symbol:
    """The link length ``L`` (m), positive."""
    return sp.Symbol("L", positive=True)


def _scaled(value, power: int, L, L0) -> sp.Expr:
    """``value (L / L0)^power`` written as ``c L^power`` with a float ``c`` (0 stays exact)."""
    v = float(value)
    if v == 0.0:
        return sp.Integer(0)
    return sp.Float(v) if power == 0 else sp.Float(v / float(L0) ** power) * L ** power


def designer_arm_table(L=None, *, offsets: str = "none", inertia: str = "suspension",
                       motor: bool = False, puma=None) -> SymbolicDH:
    """The symbolic D-H table of the designed arm with link length ``L`` (default the symbol ``L``).

    ``puma`` (default ``puma560("thesis")``) is the model scaled; ``motor=True`` keeps its joint
    1-3 motor inertia ``Jm G^2`` as armature. Numbers enter as the exact decimals of the data.

    >>> t = designer_arm_table()
    >>> t.a, t.mass[1], t.com[2]
    ((0, L, 0), 23.6220472440945*L, (0, 0, 0.500231588698472*L))
    """
    if offsets not in OFFSETS:
        raise ValueError(f"offsets must be one of {OFFSETS}, got {offsets!r}")
    if inertia not in INERTIA:
        raise ValueError(f"inertia must be one of {INERTIA}, got {inertia!r}")
    if puma is None:
        from ..models import puma560
        puma = puma560("thesis")
    if puma.n < 4:
        raise ValueError(f"puma must have at least 4 links (a2 and d4 are scaled), got n={puma.n}")
    L = length_symbol() if L is None else L
    L0 = (1.0, puma.a[1], puma.d[3])                 # the Puma's length behind each link's scale
    scale = [0, 1, 1]                                # link 1 has no D-H length: kept as is
    mass, com, inert = [], [], []
    for j in range(3):
        p = scale[j]
        mass.append(_scaled(puma.mass[j], p, L, L0[j]))
        r = [_scaled(x, p, L, L0[j]) for x in puma.com[j]]
        if offsets == "none" and j == 1:
            r[2] = sp.Integer(0)                        # no lateral offset of link 2's CoG
        com.append(r)
        I = [[_scaled(x, 3 * p, L, L0[j]) for x in row] for row in puma.link_inertia[j]]
        ax = LONG_AXIS[j]
        if inertia == "suspension" and ax is not None:
            I[ax][ax] = _scaled(puma.link_inertia[j][ax][ax], p, L, L0[j])
        inert.append(I)
    a = [0, L, _scaled(puma.a[2], 1, L, L0[1]) if offsets == "puma" else 0]
    d = [0, _scaled(puma.d[1], 1, L, L0[1]) if offsets == "puma" else 0, 0]
    return dh_table(
        alpha=[float(x) for x in puma.alpha[:3]], a=a, d=d, offset=[float(x) for x in puma.offset[:3]],
        mass=mass, com=com, inertia=inert,
        armature=[float(x) for x in puma.armature[:3]] if motor else None,
        gravity=[float(x) for x in puma.gravity], name="designed arm (symbolic L)",
    )


def designer_arm_dynamics(L=None, *, sums: bool = True, **kw):
    """Armstrong's ``(A, B, C, G)`` (eq. 2-7) of the designed arm in ``q1, q2, q3`` and ``L``.

    Keywords as :func:`designer_arm_table`. With ``offsets="none"`` and ``inertia="cube"`` every
    entry of ``A, B, C`` is ``L^3`` times a function of ``q`` and ``G`` is ``L^2`` times one (the
    arm is the Puma's scaled geometrically); the default ``"suspension"`` inertia adds terms
    linear in ``L``.

    >>> A, B, C, G = designer_arm_dynamics(inertia="cube")
    >>> sp.Poly(sp.expand(A[1, 1]), length_symbol()).monoms(), sp.Poly(G[1], length_symbol()).monoms()
    ([(3,)], [(2,)])
    """
    return armstrong_form(designer_arm_table(L, **kw), motor=kw.get("motor", False), sums=sums)
