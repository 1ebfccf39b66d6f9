"""The designed arm's scaling rule (thesis Ch. 5, "Assumption" and eq. 5-1), written once.

The first three links of the Puma 560 become two equal links of length ``L``: link ``j`` is
scaled by its length ratio ``k_j = L / L0_j`` with ``L0 = (-, a2, d4)`` of the Puma (link 1 has no
D-H length and keeps its values, ``k_1 = 1``):

- mass ``∝ k`` (same density), centre of gravity ``∝ k``;
- inertia from Armstrong's suspension model ``I ∝ M r^2``: ``∝ k^3`` about axes across
  the link;
  about the link's own long axis (:data:`LONG_AXIS`: ``x2``, ``z3``) the radius is the
  cross-section's, so ``∝ k`` (``inertia="suspension"``, the thesis's), or ``∝ k^3`` too
  (``inertia="cube"``);
- or (beyond the thesis, ``inertia="stretch"``) the inertia of the Puma's link itself stretched
  by ``k`` along its long axis at the same density: the mass distribution's second moment
  ``Sigma = tr(I)/2 1 - I`` becomes ``k S Sigma S`` with ``S = diag(k on the long axis, 1, 1)``
  and ``I = tr(Sigma) 1 - Sigma``. About the long axis ``I ∝ k`` as in ``"suspension"``; across
  it only the along-the-link part of the spread grows as ``k^3``, the cross-section's part as
  ``k``. ``"suspension"`` scales both by ``k^3``, which breaks the triangle inequality
  ``I_a + I_b >= I_c`` of a real body once the arm is long enough
  (:func:`suspension_limits`: link 2 above ``a = 0.513 m``); a stretched body is a body, so
  ``"stretch"`` is physically possible at every length;
- the Puma's offsets ``d2, a3`` and link 2's lateral centre of gravity dropped
  (``offsets="none"``) or scaled with ``k_2`` (``offsets="puma"``).

:func:`scaled_parameters` applies the rule through a ``scale(value, power, j)`` the caller
supplies, so the numeric arm (:func:`fruitarm.designer.scaled_arm`, floats) and the symbolic one
(:func:`fruitarm.symbolic.designed_arm.designer_arm_table`, a sympy ``L``) share it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["INERTIA", "LONG_AXIS", "OFFSETS", "reference_lengths", "scaled_parameters"]

OFFSETS = ("none", "puma")
INERTIA = ("suspension", "cube", "stretch")
#: Index of each link's own long axis in its frame (link 1: none, link 2: x2, link 3: z3).
LONG_AXIS = (None, 0, 2)
#: Power of ``k`` per link for a quantity proportional to length (link 1 is not scaled).
_LINK_POWER = (0, 1, 1)


def reference_lengths(puma) -> tuple[float, float, float]:
    """``L0`` (m) behind each link's scale: ``(1, a2, d4)`` of the Puma (link 1 unscaled)."""
    if puma.n < 4:
        raise ValueError(f"puma must have at least 4 links (a2 and d4 are scaled), got n={puma.n}")
    return 1.0, float(puma.a[1]), float(puma.d[3])


def scaled_parameters(
    puma, scale: Callable, length, *, offsets: str = "none", inertia: str = "suspension"
) -> dict[str, list]:
    """The designed arm's D-H lengths and link inertials, from the Puma's by the rule above.

    puma: a :class:`fruitarm.dh.Robot` with at least 4 links (``a2``, ``d4`` give ``L0``).
    scale: ``scale(value, power, j)`` -> ``value k_j^power`` in the caller's arithmetic
    (``power`` 0 leaves a value as it is; ``scale(0.0, ...)`` is the caller's zero).
    length: the link length ``L`` (m, a float or a symbol): the upper arm's ``a2``.
    Returns ``{"a": [3], "d": [3], "mass": [3], "com": [3][3], "inertia": [3][3][3]}``.

    >>> from fruitarm.models import puma560
    >>> p = scaled_parameters(puma560(), lambda v, pw, j: v * 2.0 ** pw, 0.8636)
    >>> [round(float(m), 2) for m in p["mass"]], p["a"][1]
    ([4.43, 20.4, 9.6], 0.8636)
    """
    if offsets not in OFFSETS:
        raise ValueError(f"offsets must be one of {OFFSETS}, got {offsets!r}")
    if inertia not in INERTIA:
        raise ValueError(f"inertia must be one of {INERTIA}, got {inertia!r}")
    reference_lengths(puma)
    mass, com, inert = [], [], []
    for j in range(3):
        pw = _LINK_POWER[j]
        mass.append(scale(puma.mass[j], pw, j))
        r = [scale(x, pw, j) for x in puma.com[j]]
        if offsets == "none" and j == 1:
            r[2] = scale(0.0, pw, j)  # no lateral offset of link 2's CoG
        com.append(r)
        ax = LONG_AXIS[j]
        if inertia == "stretch" and ax is not None:
            I = _stretched(puma.link_inertia[j], scale, pw, j, ax)
        else:
            I = [[scale(x, 3 * pw, j) for x in row] for row in puma.link_inertia[j]]
        if inertia == "suspension" and ax is not None:  # about the long axis: I ∝ k
            I[ax][ax] = scale(puma.link_inertia[j][ax][ax], pw, j)
        inert.append(I)
    zero = scale(0.0, 0, 0)
    a = [zero, length, scale(puma.a[2], 1, 1) if offsets == "puma" else zero]
    d = [zero, scale(puma.d[1], 1, 1) if offsets == "puma" else zero, zero]
    return {"a": a, "d": d, "mass": mass, "com": com, "inertia": inert}


def _stretched(I0, scale: Callable, pw: int, j: int, ax: int) -> list[list]:
    """Inertia of link ``j`` stretched by ``k^pw`` along axis ``ax`` at the same density.

    ``Sigma0 = tr(I0)/2 1 - I0``; ``Sigma_ab = k^(pw (1 + [a = ax] + [b = ax])) Sigma0_ab``
    (the mass ``∝ k`` times ``S Sigma0 S``); ``I = tr(Sigma) 1 - Sigma``.
    """
    half = 0.5 * (float(I0[0][0]) + float(I0[1][1]) + float(I0[2][2]))
    sig = [
        [
            scale((half if a == b else 0.0) - float(I0[a][b]), pw * (1 + (a == ax) + (b == ax)), j)
            for b in range(3)
        ]
        for a in range(3)
    ]
    return [  # I_aa = Sigma_bb + Sigma_cc (no cancellation against Sigma_aa)
        [sum(sig[c][c] for c in range(3) if c != a) if a == b else -sig[a][b] for b in range(3)]
        for a in range(3)
    ]


def suspension_limits(puma) -> list[tuple[int, str, float, float]]:
    """Where the thesis's ``inertia="suspension"`` scaling stops being a real body.

    For each scaled link ``j`` (0-based: 1 the upper arm, 2 the forearm) and each principal
    moment ``I_c`` its triangle margin ``I_a + I_b - I_c`` is ``p k + q k^3`` (the long-axis
    moment ``∝ k``, the other two ``∝ k^3``; the Puma's tensors are diagonal). It changes sign
    at ``k* = sqrt(-p / q)``, i.e. at the link length ``L* = k* L0_j``. Returns
    ``(j, "Icc - (Iaa + Ibb)", L_min, L_max)`` per margin that is negative somewhere:
    the scaling is possible only for ``L_min <= a <= L_max`` (m; 0 or inf where open): for
    the thesis's Puma ``0.181 <= a <= 0.513`` m (link 2 both ways, link 3 above 0.070 m).

    >>> from fruitarm.models import puma560
    >>> [(j, c, round(lo, 4), round(hi, 4)) for j, c, lo, hi in suspension_limits(puma560())]
    ... # doctest: +NORMALIZE_WHITESPACE
    [(1, 'Ixx - (Iyy + Izz)', 0.1807, inf), (1, 'Iyy - (Ixx + Izz)', 0.0, 0.5134),
     (2, 'Izz - (Ixx + Iyy)', 0.0699, inf)]
    """
    L0 = reference_lengths(puma)
    out = []
    for j in (1, 2):
        I0 = [[float(x) for x in row] for row in puma.link_inertia[j]]
        if any(I0[a][b] != 0.0 for a in range(3) for b in range(3) if a != b):
            raise ValueError(f"link {j + 1}: suspension_limits needs a diagonal Puma tensor")
        ax = LONG_AXIS[j]
        power = [1 if c == ax else 3 for c in range(3)]
        for c in range(3):
            coef = {1: 0.0, 3: 0.0}  # margin I_a + I_b - I_c = coef[1] k + coef[3] k^3
            for a in range(3):
                coef[power[a]] += (-1.0 if a == c else 1.0) * I0[a][a]
            p, q = coef[1], coef[3]
            if p >= 0 and q >= 0:
                continue  # possible at every k
            if p <= 0 and q <= 0:
                lo, hi = math.inf, math.inf  # never possible
            else:
                kstar = math.sqrt(-p / q)
                lo, hi = (0.0, kstar * L0[j]) if q < 0 else (kstar * L0[j], math.inf)
            u, v = (f"I{'xyz'[i]}{'xyz'[i]}" for i in range(3) if i != c)
            out.append((j, f"I{'xyz'[c]}{'xyz'[c]} - ({u} + {v})", lo, hi))
    return out
