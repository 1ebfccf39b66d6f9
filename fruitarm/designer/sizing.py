r"""The sizing rule of the Fruit Picking Arm Designer (thesis Ch. 5, Figures 5-5 and 5-6): five
fruit
positions in, link length ``a``, base height ``b`` and base distance ``d`` out.

**What the text says.** ``b = (z1 - z2)/2 + z2`` (the base at mid-height of the highest and the
lowest fruit), and "if we assume the highest fruit is reached when the arm is fully extended, the
relationship could be ``(2a)^2 = ((z1 - z2)/2)^2 + d^2``". Read literally (with the only other
relation the outputs obey, below) that gives neither the peach nor the citrus arm.

**What every reported case obeys** (peach, citrus, the ten rows of Table 5-1, the hedge):

1. ``d - x_front = a / sqrt(2)``: the base stands so that the tip of the **ready pose**
   ``qready = [0, -pi/4, pi/4]`` (upper arm 45 deg down, forearm vertical) is just at the depth of
   the front-most fruit: its horizontal reach is ``r a`` with ``r = cos(pi/4) = 1/sqrt(2)``;
2. ``a = c R`` with ``R = max((z_high - z_low)/2, |y_left|, |y_right|)`` and one constant ``c``.

**The geometric relation behind c.** The extreme fruits (top, bottom, sides) are taken one link
length ``a`` deeper into the canopy than the front fruit, i.e. at horizontal distance
``r a + a`` from the base, and ``R`` off the base's horizontal axis; the fully extended arm
(``2a``)
reaches them:

.. math:: (2a)^2 = R^2 + (a + r a)^2 \quad\Longrightarrow\quad
          c = \frac{a}{R} = \frac{1}{\sqrt{4 - (1 + r)^2}} = \frac{1}{\sqrt{5/2 - \sqrt 2}}
          = 0.959683\ldots

This is the text's Pythagorean relation with ``d`` read as the horizontal distance from the base
to the extreme fruits (``d_text = (1 + 1/sqrt 2) a``) and with the largest of the three half-spans
in place of ``(z1 - z2)/2``. The constant is not 0.96: with 0.96 the peach base distance would
print 1.771 and row 7 of Table 5-1 1.347 instead of 1.770 and 1.346; with ``c`` above all printed
three-decimal values reproduce (see ``tests/test_designer_sizing.py``).
Equivalently ``R^2 = a^2 + (a - r a)^2``.

**Reach guarantee.** Every fruit with ``x_front - a <= x <= x_front`` and
``sqrt(y^2 + (z - b)^2) <= R`` is within ``2a`` of the shoulder (and at least ``r a`` away in x):
the designed arm reaches it. Fruits off that cylinder (e.g. a highest fruit also far to the side)
are not guaranteed; :meth:`fruitarm.designer.Design.unreachable` lists them.

``rule="text"`` is the literal reading kept as an alternative: ``(2a)^2 = ((z1 - z2)/2)^2 + d^2``
solved together with relation 1, ``d = x_front + a / sqrt 2``.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

from ..lazy import lazy_constants as _lazy_constants
from ..models import qready
from .fruits import FruitSet, fruit_set

__all__ = [
    "base_distance",
    "MIN_SPAN",
    "REACH_FACTOR",
    "reach_factor",
    "READY_REACH",
    "ready_reach",
    "RULES",
    "size_arm",
    "size_arms",
    "Sizing",
    "Sizings",
]

RULES = ("thesis", "text")
#: The smallest span (m) an arm is sized for: five fruits closer together than this are one spot
#: (typed twice, or a unit slip), not a tree; the thesis's trees span 1 ... 3 m.
MIN_SPAN = 0.01


def ready_reach(q=None) -> float:
    """Horizontal reach of the ready pose per unit link length, ``cos q2 - sin(q2 + q3)``.

    For the thesis's ``qready = [0, -pi/4, pi/4]`` (forearm vertical) it is ``1/sqrt(2)``.

    >>> round(ready_reach(), 6)
    0.707107
    """
    q = qready() if q is None else q
    q2, q3 = float(q[1]), float(q[2])
    return math.cos(q2) - math.sin(q2 + q3)


@functools.cache
def reach_factor() -> float:
    """``a / R`` of the sizing rule: ``1 / sqrt(4 - (1 + r)^2)`` = 0.959683 with ``r`` the
    ready pose's horizontal reach :func:`ready_reach` (``1/sqrt 2``).

    >>> round(reach_factor(), 6)
    0.959683
    """
    return 1.0 / math.sqrt(4.0 - (1.0 + ready_reach()) ** 2)


# lazy constants, read from data/ on first access: READY_REACH = (d - x_front) / a, the
# ready pose's horizontal reach; REACH_FACTOR = a / R of the sizing rule
__getattr__ = _lazy_constants(__name__, READY_REACH=ready_reach, REACH_FACTOR=reach_factor)


class Sizing(NamedTuple):
    """Output of the sizing rule (m): link length ``a``, base height ``b``, base distance ``d``,
    and the half-spans it used: ``half_height = (z_high - z_low)/2``, ``half_width =
    max(|y_left|, |y_right|)``; ``rule`` names the rule."""

    a: float
    b: float
    d: float
    half_height: float
    half_width: float
    rule: str

    @property
    def radius(self) -> float:
        """``R = max(half_height, half_width)`` (m), the span the arm is sized for."""
        return max(self.half_height, self.half_width)


def base_distance(x_front: float, a: float) -> float:
    """``d = x_front + a r`` (m): the base distance that puts the ready pose's tip at the front
    fruit's depth, ``r`` the ready pose's horizontal reach (:func:`ready_reach`).

    >>> round(base_distance(1.0, 1.44), 3)
    2.018
    """
    return x_front + ready_reach() * a


def size_arm(fruits, rule: str = "thesis") -> Sizing:
    """Link length a, base height b and base distance d (m) for five fruits (see module doc).

    fruits: mapping of :data:`~fruitarm.designer.fruits.FRUIT_NAMES` to (x, y, z) m, or a
    :class:`~fruitarm.designer.fruits.FruitSet`. rule: ``"thesis"`` (reproduces every reported
    arm) or ``"text"`` (the literal formula of the text).

    >>> s = size_arm({"highest": [0, 0, 3], "lowest": [0, 0, 0], "left": [0, -1.5, 1.5],
    ...               "right": [0, 1.5, 1.5], "front": [1, 0, 1.5]})
    >>> round(s.a, 3), round(s.b, 3), round(s.d, 3)
    (1.44, 1.5, 2.018)
    """
    if rule not in RULES:
        raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
    f: FruitSet = fruit_set(fruits)
    z1, z2 = float(f.highest[2]), float(f.lowest[2])
    half_h = (z1 - z2) / 2.0
    half_w = max(abs(float(f.left[1])), abs(float(f.right[1])))
    b = half_h + z2
    xf = float(f.front[0])
    r = ready_reach()
    if rule == "thesis":
        R = max(half_h, half_w)
        if not R >= MIN_SPAN:
            raise ValueError(
                f"fruits span R = {R:.3g} m ((z_high - z_low)/2 = {half_h:.3g} m, "
                f"largest |y| of left and right = {half_w:.3g} m): below the "
                f"{MIN_SPAN} m an arm is sized for; are they one spot, or in mm?"
            )
        a = reach_factor() * R
    else:
        if not max(half_h, xf) >= MIN_SPAN:
            raise ValueError(
                f"fruits span (z_high - z_low)/2 = {half_h:.3g} m and the front "
                f"fruit is at x = {xf:.3g} m: below the {MIN_SPAN} m the text's "
                "formula (2a)^2 = ((z1 - z2)/2)^2 + d^2 sizes an arm for"
            )
        # (4 - r^2) a^2 - 2 r xf a - (half_h^2 + xf^2) = 0, positive root
        A, B, C = 4.0 - r * r, -2.0 * r * xf, -(half_h**2 + xf**2)
        a = (-B + math.sqrt(B * B - 4.0 * A * C)) / (2.0 * A)
    return Sizing(
        a=a, b=b, d=base_distance(xf, a), half_height=half_h, half_width=half_w, rule=rule
    )


class Sizings(NamedTuple):
    """:class:`Sizing` of T trees at once (:func:`size_arms`): each field a (T,) array (m)."""

    a: np.ndarray
    b: np.ndarray
    d: np.ndarray
    half_height: np.ndarray
    half_width: np.ndarray
    rule: str


def _squares(x: np.ndarray) -> np.ndarray:
    """``x**2`` as :func:`size_arm` computes it, Python's float power (the C library's ``pow``,
    which differs from ``x * x`` in the last bit now and then): the batch agrees exactly."""
    return np.array([v**2 for v in x.tolist()])


def size_arms(points, rule: str = "thesis") -> Sizings:
    """:func:`size_arm` of T trees at once: points (T, 5, 3) m, each tree's five fruits in
    :data:`~fruitarm.designer.fruits.FRUIT_NAMES` order, already checked
    (:func:`~fruitarm.designer.fruits.fruit_set`, e.g. an orchard's) -> :class:`Sizings`, equal
    to :func:`size_arm` tree by tree to the last bit (the same operations in the same order).
    A tree below :data:`MIN_SPAN` raises :func:`size_arm`'s ValueError, prefixed ``tree i:``.

    >>> from fruitarm.designer.fruits import load_fruits
    >>> s = size_arms(np.array([load_fruits("peach").array(), load_fruits("citrus").array()]))
    >>> s.a.round(3).tolist(), s.d.round(3).tolist()
    ([1.651, 0.869], [1.77, 1.298])
    """
    if rule not in RULES:
        raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
    p = np.asarray(points, dtype=float)
    if p.ndim != 3 or p.shape[1:] != (5, 3) or not np.all(np.isfinite(p)):
        raise ValueError(f"points must be finite (T, 5, 3) fruit positions in m, got {p.shape}")
    z1, z2 = p[:, 0, 2], p[:, 1, 2]
    half_h = (z1 - z2) / 2.0
    half_w = np.maximum(np.abs(p[:, 2, 1]), np.abs(p[:, 3, 1]))
    b = half_h + z2
    xf = p[:, 4, 0]
    r = ready_reach()
    if rule == "thesis":
        small = ~(np.maximum(half_h, half_w) >= MIN_SPAN)
    else:
        small = ~(np.maximum(half_h, xf) >= MIN_SPAN)
    if small.any():
        i = int(np.argmax(small))
        try:
            size_arm(dict(zip(("highest", "lowest", "left", "right", "front"), p[i])), rule)
        except ValueError as exc:
            raise ValueError(f"tree {i}: {exc}") from None
    if rule == "thesis":
        a = reach_factor() * np.maximum(half_h, half_w)
    else:
        A, B, C = 4.0 - r * r, -2.0 * r * xf, -(_squares(half_h) + _squares(xf))
        a = (-B + np.sqrt(B * B - 4.0 * A * C)) / (2.0 * A)
    return Sizings(a=a, b=b, d=xf + r * a, half_height=half_h, half_width=half_w, rule=rule)
