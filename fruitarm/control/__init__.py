"""Control of the pick cycle (beyond the thesis, Ch. 6: "cooperation between fruit picking arms,
end-effectors, detecting sensors and the control systems will need future efforts").

Computing layer beside the designer (it imports the designer, never the reverse): control laws
(:mod:`.laws`), their discrete-time simulation on the designed arm with the library's forward
dynamics (:mod:`.closed_loop`) and the robustness to a wrong model (:mod:`.robust`).

>>> from fruitarm.control import CONTROLLERS
>>> CONTROLLERS
('computed-torque', 'pd-gravity', 'pid')
"""

from .closed_loop import (
    ControlResult,
    pick_reference,
    plant,
    run,
    simulate,
    torque_limits,
)
from .laws import CONTROLLERS, ComputedTorque, MotorPID, PDGravity, controller

__all__ = [
    "ComputedTorque",
    "controller",
    "CONTROLLERS",
    "ControlResult",
    "MotorPID",
    "PDGravity",
    "pick_reference",
    "plant",
    "run",
    "simulate",
    "torque_limits",
]
