"""The Fruit Picking Arm Designer of thesis chapter 5, on top of the core library.

Five fruit positions in (tree frame of Figure 5-5), an arm out: link length ``a``, base height
``b``, base distance ``d`` (:mod:`.sizing`), the scaled Puma arm (:mod:`.arm`), its pick cycle
with inverse kinematics and inverse dynamics (:mod:`.cycle`) and, beyond the thesis, canopy
coverage (:mod:`.coverage`), motor sizing (:mod:`.motors`), the pick-duration trade-off
(:mod:`.duration`) and orchards of many trees (:mod:`.orchard`).

>>> from fruitarm.designer import design_arm, load_fruits
>>> d = design_arm(load_fruits("citrus"))
>>> round(d.a, 3), round(d.b, 3), round(d.d, 3)
(0.869, 1.737, 1.298)
"""

from ..lazy import lazy_constants
from .arm import PHYSICAL_INERTIA, base_pose, qready3, scaled_arm  # noqa: F401
from .coverage import Coverage, ellipsoid, hedge_strip, read_fruits_csv, sphere  # noqa: F401
from .cycle import PickCycle, peak_torques, pick_cycle  # noqa: F401
from .design import Design, design_arm  # noqa: F401
from .duration import DurationTradeoff, duration_tradeoff  # noqa: F401
from .fruits import (
    FRUIT_NAMES,
    FruitError,
    FruitSet,
    bundled_trees,
    fruit_set,  # noqa: F401
    load_fruits,
)
from .motors import MotorSizing, motor_sizing  # noqa: F401
from .reach import Reach, reach_angles  # noqa: F401
from .sizing import RULES, Sizing, reach_factor, ready_reach, size_arm  # noqa: F401


# lazy constants, read from data/ on first access (nothing is read at import time)
__getattr__ = lazy_constants(
    __name__, QREADY3=qready3, READY_REACH=ready_reach, REACH_FACTOR=reach_factor
)
