"""The Fruit Picking Arm Designer of thesis chapter 5, on top of the core library.

Five fruit positions in (tree frame of Figure 5-5), an arm out: link length ``a``, base height
``b``, base distance ``d`` (:mod:`.sizing`), the scaled Puma arm (:mod:`.arm`), its pick cycle
with inverse kinematics and inverse dynamics (:mod:`.cycle`) and, beyond the thesis, canopy
coverage (:mod:`.coverage`), motor sizing (:mod:`.motors`), the pick-duration trade-off
(:mod:`.duration`), orchards of many trees (:mod:`.orchard`) and the physically possible mass
model against the thesis's (:mod:`.massmodel`).

>>> from fruitarm.designer import design_arm, load_fruits
>>> d = design_arm(load_fruits("citrus"))
>>> round(d.a, 3), round(d.b, 3), round(d.d, 3)
(0.869, 1.737, 1.298)
"""

from ..lazy import lazy_constants as _lazy_constants
from .arm import PHYSICAL_INERTIA, base_pose, qready3, scaled_arm
from .coverage import Coverage, ellipsoid, hedge_strip, read_fruits_csv, sphere
from .cycle import PickCycle, peak_torques, pick_cycle
from .design import Design, design_arm
from .duration import DurationTradeoff, duration_tradeoff
from .fruits import (
    FRUIT_NAMES,
    FruitError,
    FruitSet,
    bundled_trees,
    fruit_set,
    load_fruits,
)
from .motors import MotorSizing, motor_sizing
from .reach import Reach, reach_angles
from .sizing import RULES, Sizing, reach_factor, ready_reach, size_arm

__all__ = [
    "base_pose",
    "bundled_trees",
    "Coverage",
    "Design",
    "design_arm",
    "duration_tradeoff",
    "DurationTradeoff",
    "ellipsoid",
    "FRUIT_NAMES",
    "fruit_set",
    "FruitError",
    "FruitSet",
    "hedge_strip",
    "load_fruits",
    "motor_sizing",
    "MotorSizing",
    "peak_torques",
    "PHYSICAL_INERTIA",
    "pick_cycle",
    "PickCycle",
    "QREADY3",
    "qready3",
    "Reach",
    "reach_angles",
    "REACH_FACTOR",
    "reach_factor",
    "read_fruits_csv",
    "READY_REACH",
    "ready_reach",
    "RULES",
    "scaled_arm",
    "size_arm",
    "Sizing",
    "sphere",
]


# lazy constants, read from data/ on first access (nothing is read at import time)
__getattr__ = _lazy_constants(
    __name__, QREADY3=qready3, READY_REACH=ready_reach, REACH_FACTOR=reach_factor
)
