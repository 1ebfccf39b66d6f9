"""The designed arm's two mass models side by side (beyond the thesis): where the thesis's
``inertia="suspension"`` scaling stops being a real body, and what the physically possible
``inertia="stretch"`` model (:data:`~fruitarm.designer.arm.PHYSICAL_INERTIA`) changes in the
peak torques of a tree's picks.

Both models give every link the same mass and centre of gravity (``∝ k``) and the same moment
about its own long axis (``∝ k``); they differ only across it, where ``"suspension"`` scales the
whole moment by ``k^3`` and ``"stretch"`` only the part from the spread along the link (the
cross-section's part ``∝ k``). See :mod:`fruitarm.models.scaling`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..inertial import triangle_margins
from ..models import puma560
from ..models.scaling import suspension_limits
from .arm import PHYSICAL_INERTIA, scaled_arm
from .design import design_arm

__all__ = ["link_margins", "suspension_threshold", "torque_change", "TorqueChange"]


def link_margins(a, inertia: str = "suspension", link: int = 1) -> np.ndarray:
    """The smallest triangle margin ``min_c (I_a + I_b - I_c)`` of link ``link`` (0-based;
    1 the upper arm) of the arm of link length ``a`` (M,) m -> (M,) kg m^2; negative where the
    link is no real body.

    >>> link_margins([0.4, 0.6]).round(3).tolist()        # the thesis's scaling: 0.513 m
    [0.214, -0.299]
    """
    a = np.atleast_1d(np.asarray(a, dtype=float))
    return np.array(
        [triangle_margins(scaled_arm(x, inertia=inertia).link_inertia[link]).min() for x in a]
    )


def suspension_threshold() -> float:
    """The link length (m) above which the thesis's scaling breaks link 2's triangle inequality
    ``Iyy <= Ixx + Izz``: ``a2 sqrt(Ixx / (Iyy - Izz))`` of the Puma's link 2, 0.5134 m.

    >>> round(suspension_threshold(), 4)
    0.5134
    """
    return next(hi for j, c, lo, hi in suspension_limits(puma560()) if c == "Iyy - (Ixx + Izz)")


class TorqueChange(NamedTuple):
    """Peak joint torques of a tree's five picks under both mass models, (5, 3) N m each
    (NaN: unreachable): ``thesis`` (``"suspension"``), ``possible`` (``"stretch"``), and the
    link length ``a`` (m)."""

    a: float
    thesis: np.ndarray
    possible: np.ndarray

    @property
    def change(self) -> np.ndarray:
        """``possible - thesis`` (5, 3) N m."""
        return self.possible - self.thesis

    @property
    def relative(self) -> np.ndarray:
        """``(possible - thesis) / thesis`` (5, 3); NaN where the thesis's peak is 0."""
        with np.errstate(invalid="ignore", divide="ignore"):
            r = self.change / self.thesis
        return np.where(self.thesis != 0, r, np.nan)

    def largest(self) -> np.ndarray:
        """Per joint (3,): the largest ``|change|`` over the five picks, N m."""
        return np.nanmax(np.abs(self.change), axis=0)

    def largest_relative(self) -> np.ndarray:
        """Per joint (3,): the largest ``|relative change|`` over the picks (NaN-free picks)."""
        return np.nanmax(np.abs(self.relative), axis=0)


def torque_change(fruits, **kw) -> TorqueChange:
    """Peak torques of the picks of ``fruits`` with the thesis's and the possible mass model.

    ``kw`` go to :func:`~fruitarm.designer.design.design_arm` (``rule``, ``t``, ...).

    >>> from fruitarm.designer import load_fruits
    >>> c = torque_change(load_fruits("citrus"))
    >>> (100 * c.largest_relative()).round(1).tolist()      # per cent, joints 1-3
    [10.8, 0.1, 0.2]
    """
    thesis = design_arm(fruits, inertia="suspension", **kw)
    possible = design_arm(fruits, inertia=PHYSICAL_INERTIA, **kw)
    return TorqueChange(thesis.a, thesis.max_torque_array(), possible.max_torque_array())
