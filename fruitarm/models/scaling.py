"""The designed arm's scaling rule (thesis Ch. 5, "Assumption" and eq. 5-1), written once.

The first three links of the Puma 560 become two equal links of length ``L``: link ``j`` is
scaled by its length ratio ``k_j = L / L0_j`` with ``L0 = (-, a2, d4)`` of the Puma (link 1 has no
D-H length and keeps its values, ``k_1 = 1``):

- mass ``∝ k`` (same density), centre of gravity ``∝ k``;
- inertia from Armstrong's suspension model ``I ∝ M r^2``: ``∝ k^3`` about axes across the link;
  about the link's own long axis (:data:`LONG_AXIS`: ``x2``, ``z3``) the radius is the
  cross-section's, so ``∝ k`` (``inertia="suspension"``), or ``∝ k^3`` too (``inertia="cube"``);
- the Puma's offsets ``d2, a3`` and link 2's lateral centre of gravity dropped
  (``offsets="none"``) or scaled with ``k_2`` (``offsets="puma"``).

:func:`scaled_parameters` applies the rule through a ``scale(value, power, j)`` the caller
supplies, so the numeric arm (:func:`fruitarm.designer.scaled_arm`, floats) and the symbolic one
(:func:`fruitarm.symbolic.designed_arm.designer_arm_table`, a sympy ``L``) share it.
"""

from __future__ import annotations

from collections.abc import Callable

__all__ = ["INERTIA", "LONG_AXIS", "OFFSETS", "reference_lengths", "scaled_parameters"]

OFFSETS = ("none", "puma")
INERTIA = ("suspension", "cube")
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
        I = [[scale(x, 3 * pw, j) for x in row] for row in puma.link_inertia[j]]
        ax = LONG_AXIS[j]
        if inertia == "suspension" and ax is not None:  # about the long axis: I ∝ k
            I[ax][ax] = scale(puma.link_inertia[j][ax][ax], pw, j)
        inert.append(I)
    zero = scale(0.0, 0, 0)
    a = [zero, length, scale(puma.a[2], 1, 1) if offsets == "puma" else zero]
    d = [zero, scale(puma.d[1], 1, 1) if offsets == "puma" else zero, zero]
    return {"a": a, "d": d, "mass": mass, "com": com, "inertia": inert}
