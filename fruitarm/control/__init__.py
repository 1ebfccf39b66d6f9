"""Control of the pick cycle (beyond the thesis, Ch. 6: "cooperation between fruit picking arms,
end-effectors, detecting sensors and the control systems will need future efforts").

Computing layer beside the designer (it imports the designer, never the reverse): control laws
(:mod:`.laws`), their discrete-time simulation on the designed arm with the library's forward
dynamics (:mod:`.simulate`) and the robustness to a wrong model (:mod:`.robust`).

>>> from fruitarm.control import CONTROLLERS
>>> CONTROLLERS
('computed-torque', 'pd-gravity', 'pid')
"""

from .laws import CONTROLLERS, ComputedTorque, MotorPID, PDGravity, controller  # noqa: F401
from .simulate import (  # noqa: F401
    ControlResult,
    pick_reference,
    plant,
    run,
    simulate,
    torque_limits,
)
