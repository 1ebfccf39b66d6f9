"""``design_arm``: five fruits in, the designed arm and its pick performance out (thesis Ch. 5).

>>> from fruitarm.designer import design_arm, load_fruits
>>> d = design_arm(load_fruits("peach"))
>>> round(d.a, 3), round(d.b, 3), round(d.d, 3)
(1.651, 1.184, 1.77)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from ..dh import Robot
from ..jsonable import finite_or_none
from ..kinematics import fkine_all
from ..models import thesis_pause, thesis_time
from .arm import qready3, scaled_arm
from .coverage import coverage
from .cycle import IK_METHODS, PickCycle, approach, peak_torques, pick_cycle, solve_reach
from .duration import duration_tradeoff
from .fruits import FRUIT_NAMES, FruitSet, fruit_set
from .motors import motor_sizing
from .reach import Reach, reach_angles
from .sizing import Sizing, size_arm

__all__ = ["Design", "design_arm"]


class NoPickCycle(ValueError):
    """The design has no pick cycle (no fruit within reach); the message says why."""


@dataclass(frozen=True, eq=False)
class Design:
    """A designed arm: the fruits, the sizing, the scaled robot and the motion's timing.

    Attributes: ``fruits`` (:class:`FruitSet`, m, tree frame), ``sizing`` (:class:`Sizing`),
    ``robot`` (3-joint :class:`~fruitarm.dh.Robot` in the tree frame), ``t`` (M,) s time vector of
    one leg, ``pause`` s at each fruit, ``qready`` (3,) rad, ``ik`` how the pick cycle's
    straight-line paths are solved (:data:`~.cycle.IK_METHODS`: ``"numeric"``, the thesis's
    ikine, or ``"closed"``, the closed form the app and the command line use).

    The design has one pick cycle (:meth:`pick_cycle`: the fruits :meth:`cycle_fruits` within
    reach, solved with ``ik``); every view of it (the app's page, the report, the animation,
    the figures) draws that one and computes none of its own.
    """

    fruits: FruitSet
    sizing: Sizing
    robot: Robot
    t: np.ndarray = field(default_factory=thesis_time)
    pause: float = field(default_factory=thesis_pause)
    qready: np.ndarray = field(default_factory=lambda: qready3().copy())
    ik: str = "numeric"

    @property
    def a(self) -> float:
        """Link length a (m), both links."""
        return self.sizing.a

    @property
    def b(self) -> float:
        """Base height b (m)."""
        return self.sizing.b

    @property
    def d(self) -> float:
        """Base distance d (m) from the trunk along x."""
        return self.sizing.d

    @property
    def names(self) -> tuple[str, ...]:
        return FRUIT_NAMES

    def points(self) -> np.ndarray:
        """The five fruit positions (5, 3) m, tree frame, in :data:`FRUIT_NAMES` order."""
        return self.fruits.array()

    @cached_property
    def reach(self) -> Reach:
        """Joint angles at the five fruits (closed form, or ikine for an arm with offsets)."""
        return solve_reach(self.robot, self.points(), self.qready, self.t)

    def unreachable(self) -> list[str]:
        """Names of the fruits the arm cannot reach (out of reach or outside its joint limits)."""
        return [n for n, ok in zip(FRUIT_NAMES, self.reach.within_limits) if not ok]

    def unreachable_reasons(self) -> dict[str, str]:
        """``{fruit: why}`` for each fruit of :meth:`unreachable`: its distance from the
        shoulder beyond the arm's reach ``2a``, or within the reach but outside the joint limits.
        """
        shoulder = self.robot.base[:3, 3]
        reach = float(self.robot.a[1] + np.linalg.norm(self.robot.tool[:3, 3]))
        out = {}
        for name, p, ok in zip(FRUIT_NAMES, self.points(), self.reach.within_limits):
            if not ok:
                dist = float(np.linalg.norm(p - shoulder))
                out[name] = (
                    f"{dist:.2f} m from the shoulder, beyond its reach of {reach:.2f} m"
                    if dist > reach
                    else f"within {reach:.2f} m, outside the joint limits"
                )
        return out

    def elbow_warnings(self) -> list[str]:
        """One line per fruit whose pick takes the elbow below the ground
        (:meth:`lowest_elbow`)."""
        return [
            f"picking the {n} fruit takes the elbow {-z:.2f} m below the ground"
            for n, z in zip(FRUIT_NAMES, self.lowest_elbow())
            if z < 0
        ]

    @cached_property
    def _peaks(self) -> np.ndarray:
        return peak_torques(self.robot, self.reach.q, self.t, self.qready)

    def max_torque_array(self) -> np.ndarray:
        """Peak joint torques of picking each fruit (5, 3) N m (NaN rows: unreachable)."""
        return self._peaks.copy()

    def max_torques(self) -> dict[str, np.ndarray]:
        """``{fruit name: (3,) peak |tau| of joints 1-3 in N m}`` over that fruit's pick."""
        return {n: row.copy() for n, row in zip(FRUIT_NAMES, self._peaks)}

    def cycle_fruits(self) -> tuple[str, ...]:
        """Names of the fruits the pick cycle visits: those within reach and the joint limits,
        in :data:`FRUIT_NAMES` order."""
        return tuple(n for n, ok in zip(FRUIT_NAMES, self.reach.within_limits) if ok)

    @cached_property
    def _cycle(self) -> PickCycle | NoPickCycle:
        ok = self.reach.within_limits
        if not np.any(ok):
            why = "; ".join(f"{n}: {w}" for n, w in self.unreachable_reasons().items())
            return NoPickCycle(f"no pick cycle: the arm reaches none of the five fruits ({why})")
        try:
            return pick_cycle(
                self.robot,
                self.points()[ok],
                self.cycle_fruits(),
                t=self.t,
                pause=self.pause,
                qready=self.qready,
                ik=self.ik,
            )
        except ValueError as exc:  # the numerical ikine misses a fruit the closed form reaches
            return NoPickCycle(f"no pick cycle: {exc}")

    def pick_cycle(self) -> PickCycle:
        """The design's pick cycle (Figure 5-9: ikine along straight lines, jtraj, rne; see
        :mod:`.cycle`) over :meth:`cycle_fruits`, computed once. Raises :class:`NoPickCycle`
        (a ValueError saying why) when there is none: no fruit within reach."""
        c = self._cycle
        if isinstance(c, NoPickCycle):
            raise NoPickCycle(str(c))
        return c

    def lowest_elbow(self) -> np.ndarray:
        """Lowest height of the elbow (m, tree frame z) during each fruit's pick (5,).

        Beyond the thesis: a negative value means the arm as sized would dig its elbow into
        the ground (e.g. the peach's lowest fruit); NaN for an unreachable fruit.
        """
        q = approach(self.reach.q[self.reach.reachable], self.t, self.qready)[0]
        z = fkine_all(self.robot, q.reshape(-1, 3))[:, 2, 2, 3].reshape(q.shape[:2]).min(axis=1)
        out = np.full(5, np.nan)
        out[self.reach.reachable] = z
        return out

    def extended_poses(self) -> np.ndarray:
        """The two fully extended poses the sizing rule is built on (Figure 5-6), (2, 3) rad:
        ``2a`` reaching ``R`` above and below the base, one link length deeper than the front
        fruit (``x = x_front - a``); first the upper, then the lower."""
        depth = float(self.fruits.front[0]) - self.a
        R = self.sizing.radius
        targets = np.array([[depth, 0.0, self.b + R], [depth, 0.0, self.b - R]])
        return reach_angles(self.robot, targets).q

    def coverage(self, points, **kw):
        """Reach and peak torques over a canopy (N, 3) m; see :func:`.coverage.coverage`."""
        return coverage(self, points, **kw)

    def motor_sizing(self, gear=None):
        """Per-joint motor ratings over the pick cycle; see :func:`.motors.motor_sizing`."""
        return motor_sizing(self.pick_cycle(), gear=gear, robot=self.robot)

    def duration_tradeoff(self, durations):
        """Peak torques against the leg duration; see :func:`.duration.duration_tradeoff`."""
        return duration_tradeoff(self, durations)

    def to_dict(self) -> dict:
        """``{"a", "b", "d", "max_torque": {fruit: [t1, t2, t3]}}`` (m, N m; None if
        unreachable)."""

        num = finite_or_none
        return {
            "a": self.a,
            "b": self.b,
            "d": self.d,
            "max_torque": {n: [num(v) for v in row] for n, row in zip(FRUIT_NAMES, self._peaks)},
        }

    def summary(self) -> str:
        """A readable multi-line summary (what the GUI's output panel shows, and more)."""
        lines = [
            f"Fruit picking arm ({self.sizing.rule} rule)",
            f"  arm length     a = {self.a:.3f} m",
            f"  base height    b = {self.b:.3f} m",
            f"  base distance  d = {self.d:.3f} m",
            "  peak joint torques of each pick (N m):",
            f"    {'fruit':<8} {'x':>7} {'y':>7} {'z':>7}   {'joint 1':>8} {'joint 2':>8} "
            f"{'joint 3':>8}",
        ]
        for n, p, row in zip(FRUIT_NAMES, self.points(), self._peaks):
            tq = " ".join(f"{v:8.1f}" if np.isfinite(v) else f"{'-':>8}" for v in row)
            lines.append(f"    {n:<8} {p[0]:7.3f} {p[1]:7.3f} {p[2]:7.3f}   {tq}")
        bad = self.unreachable()
        if bad:
            lines.append(f"  warning: out of reach: {', '.join(bad)}")
        lines += [f"  warning: {w}" for w in self.elbow_warnings()]
        return "\n".join(lines)


def design_arm(
    fruits,
    *,
    rule: str = "thesis",
    offsets: str = "none",
    inertia: str = "suspension",
    motors: bool = True,
    t=None,
    pause: float | None = None,
    ik: str = "numeric",
) -> Design:
    """Design the arm for five fruits (thesis Ch. 5, "Generate").

    fruits: mapping ``{highest, lowest, left, right, front: (x, y, z)}`` m in the tree frame, or a
    :class:`FruitSet`. rule: sizing rule (:func:`~fruitarm.designer.sizing.size_arm`); offsets,
    inertia, motors: arm model (:func:`~fruitarm.designer.arm.scaled_arm`); t: time vector of one
    leg (default the thesis's, 36 samples, 1.96 s); pause: s at each fruit (default 1 s); ik: how
    the pick cycle solves its straight lines (``"numeric"``, the thesis's ikine, or
    ``"closed"``).
    Raises :class:`~fruitarm.designer.fruits.FruitError` (ValueError) for bad fruits.
    """
    f = fruit_set(fruits)
    s = size_arm(f, rule=rule)
    robot = scaled_arm(s.a, s.b, s.d, offsets=offsets, inertia=inertia, motors=motors)
    kw: dict[str, Any] = {}
    if t is not None:
        kw["t"] = np.asarray(t, dtype=float)
    if pause is not None:
        kw["pause"] = float(pause)
    if ik not in IK_METHODS:
        raise ValueError(f"ik must be one of {', '.join(IK_METHODS)}, got {ik!r}")
    return Design(fruits=f, sizing=s, robot=robot, ik=ik, **kw)
