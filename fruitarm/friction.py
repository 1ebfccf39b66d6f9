"""Joint friction models: their names, their coefficients and the Coulomb band (numba-free).

Every model is written as ``tau_f = visc qd + tc(sign qd)`` at the joint, with ``tc = tc+`` for
``qd > QD_REST``, ``tc-`` for ``qd < -QD_REST`` and 0 at rest (|qd| <= QD_REST = 1e-12, the
round-off of a joint that does not move); a model is the function that turns a robot's
motor-side data (gear ratio ``G``, viscous ``B``, Coulomb ``Tc = (Tc+, Tc-)``) into the
joint-side ``(visc (n,), tc (n, 2))``. The compiled kernels, the stick-slip integrator
(:mod:`fruitarm.stickslip`, through :func:`band`) and the URDF writer (:mod:`fruitarm.urdf`)
read these coefficients, never the model's name.

- ``"rtb8"`` — Robotics Toolbox releases 7 and 8 (the ``link()``/``robot()`` era of the thesis):
  ``G (B qd + Tc)``; the viscous term is scaled by ``G``, not ``G^2``, and for a negative gear
  ratio (Puma joints 1 and 3) it has the sign of ``G``.
- ``"rtb9"`` — Toolbox 9 and later: ``|G| (|G| B qd + Tc)``, always opposing the motion.

Adding a model is one function ``(G, B, Tc) -> (visc, tc)`` registered in :data:`MODELS` (and
its tests); ``Robot(friction_model=...)`` accepts every name in :data:`MODELS`. A model also
says what viscous coefficient a controller on the motor side sees (:func:`motor_viscous`, per
unit motor speed): ``B`` for ``"rtb9"`` (its joint-side ``G^2 B`` referred through the gear),
``|B|`` for ``"rtb8"`` (the motor's own coefficient, the sign Toolbox 7/8 ties to ``G``
dropped: a damping estimate, not the joint-side ``G B``); a model that says nothing gets its
joint-side ``|visc| / G^2``.

>>> import numpy as np
>>> visc, tc = rtb9(np.array([-2.0]), np.array([0.5]), np.array([[0.1, -0.1]]))
>>> visc.tolist(), tc.tolist()
([2.0], [[0.2, -0.2]])
>>> band(np.array([[0.2, -0.1]]))
(array([-0.1]), array([0.2]))
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

__all__ = [
    "MODELS",
    "QD_REST",
    "Model",
    "band",
    "coefficients",
    "motor_viscous",
    "rtb8",
    "rtb9",
]

#: Joint speeds (rad/s, m/s) of at most this magnitude are rest for Coulomb friction: the speeds
#: that floating-point round-off leaves on a joint that does not move (the chapter-4 example's
#: joint 4: reach angle -1.4e-18 rad, speeds ~1e-19 rad/s along jtraj), which a model with no dead
#: band, like the Toolbox's, answers with the full Coulomb torque. 1e-12 is far above round-off
#: and far below any speed a motor resolves (a joint that does not move has no Coulomb step).
QD_REST = 1e-12


def rtb8(G: np.ndarray, B: np.ndarray, Tc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Toolbox 7/8: ``visc = G B``, ``tc = G Tc`` (the sign of G kept)."""
    return G * B, G[:, None] * Tc


def rtb9(G: np.ndarray, B: np.ndarray, Tc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Toolbox 9+: ``visc = G^2 B``, ``tc = |G| Tc``."""
    g = np.abs(G)
    return g * B * g, g[:, None] * Tc


class Model(NamedTuple):
    """A friction model: the coefficient function, a note for formats that cannot hold it
    (written into a URDF's comment when the robot has viscous friction) or ``""``, and the
    viscous coefficient at the motor ``(G, B) -> (n,)`` (:func:`motor_viscous`; None: the
    joint-side ``|visc|`` referred through the gear, ``|visc| / G^2``)."""

    coefficients: Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
    note: str = ""
    motor_viscous: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None


#: The friction models by name (``Robot.friction_model``).
MODELS: dict[str, Model] = {
    "rtb8": Model(
        rtb8,
        "friction_model 'rtb8' (Robotics Toolbox 7/8): the joint-side viscous term is G B qd "
        "(not G^2 B); damping below is G B where G > 0.",
        lambda G, B: np.abs(B),
    ),
    "rtb9": Model(rtb9, "", lambda G, B: B),
}


def coefficients(robot) -> tuple[np.ndarray, np.ndarray]:
    """The joint-side ``(visc (n,), tc (n, 2))`` of ``robot`` under its ``friction_model``."""
    visc, tc = MODELS[robot.friction_model].coefficients(robot.G, robot.B, robot.Tc)
    return np.asarray(visc, dtype=float), np.asarray(tc, dtype=float)


def motor_viscous(robot) -> np.ndarray:
    """The viscous coefficient (n,) N m s/rad a motor-side controller sees on each motor of
    ``robot`` under its ``friction_model`` (see the module docstring).

    >>> from fruitarm.models import puma560
    >>> bool(np.all(motor_viscous(puma560(friction_model="rtb9")) == puma560().B))
    True
    """
    own = MODELS[robot.friction_model].motor_viscous
    if own is not None:
        return np.asarray(own(robot.G, robot.B), dtype=float)
    visc, _ = coefficients(robot)
    G = np.where(robot.G == 0, 1.0, robot.G)  # no gear: the motor is the joint
    return np.abs(visc) / G**2


def band(tc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Coulomb band ``(lo, hi)`` (n,) of the ``tc`` (n, 2) coefficients: a joint at rest
    stays stuck while the torque that holds it is inside ``[lo, hi]``."""
    return np.minimum(tc[:, 0], tc[:, 1]), np.maximum(tc[:, 0], tc[:, 1])
