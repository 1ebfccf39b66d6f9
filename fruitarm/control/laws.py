"""Three control laws for the pick cycle (beyond the thesis: "the control systems will need
future efforts", Ch. 6), each a small value with one method ``torque``.

With the tracking error ``e = q_r - q``, ``ed = qd_r - qd`` and the natural frequency ``omega``
(rad/s, critically damped):

- :class:`ComputedTorque` (inverse dynamics): ``u = M(q) v + C qd + g(q) + B qd + Tc(qd_r)``
  with ``v = qdd_r + Kd ed + Kp e``, ``Kp = omega^2``, ``Kd = 2 omega`` (one ``rne`` of the
  model without Coulomb friction, plus the Coulomb torque of the *reference* velocity: fed
  back on the measured ``qd`` it would switch with the measurement's sign at rest and chatter
  against the plant's stick-slip). With the exact model the error obeys
  ``e'' + Kd e' + Kp e = 0`` and stays 0 from 0;
- :class:`PDGravity`: ``u = Kp e + Kd ed + g_model(q)`` with ``Kp = m omega^2``,
  ``Kd = 2 m omega`` per joint, ``m = M_jj(q_ready)`` (the diagonal of the joint inertia at the
  ready pose);
- :class:`MotorPID` (independent joint, motor side): each motor angle ``theta = G q`` is
  controlled alone as the rotor inertia ``J = Jm + M_jj,links(q_ready) / G^2`` with viscous
  friction ``B`` (the motor-side coefficient of the model's friction model,
  :func:`fruitarm.friction.motor_viscous`): ``u_m = Kp e_m + Ki int(e_m) + Kd ed_m`` with a
  triple pole at ``-omega``
  (``Kp = 3 J omega^2``, ``Ki = J omega^3``, ``Kd = 3 J omega - B``); the joint receives
  ``G u_m``. It knows nothing of gravity or coupling (the integral term learns the load).

``torque(q, qd, qr, qdr, qddr, z)`` takes one state (n,) or a batch (N, n) where the law
allows it; ``z`` is the PID's integral (same shape, updated by the simulator) and ignored by
the others. ``model`` is the controller's robot (the plant's, or a wrong one).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dh import Robot
from ..dynamics import friction, gravload, inertia, rne
from ..friction import motor_viscous

CONTROLLERS = ("computed-torque", "pd-gravity", "pid")


@dataclass(frozen=True, eq=False)
class ComputedTorque:
    """Computed-torque control with the model ``model`` (see the module docstring)."""

    model: Robot
    kp: np.ndarray
    kd: np.ndarray
    name: str = "computed-torque"
    memoryless: bool = True

    def __post_init__(self):  # the model split once: rigid + viscous, and Coulomb alone
        object.__setattr__(self, "rigid", self.model.nofriction("coulomb"))
        object.__setattr__(self, "coulomb", self.model.nofriction("viscous"))

    def torque(self, q, qd, qr, qdr, qddr, z=None):
        v = qddr + self.kd * (qdr - qd) + self.kp * (qr - q)
        return rne(self.rigid, q, qd, v) + friction(self.coulomb, qdr)


@dataclass(frozen=True, eq=False)
class PDGravity:
    """PD control plus the model's gravity torques (see the module docstring)."""

    model: Robot
    kp: np.ndarray
    kd: np.ndarray
    name: str = "pd-gravity"
    memoryless: bool = True

    def torque(self, q, qd, qr, qdr, qddr, z=None):
        return self.kp * (qr - q) + self.kd * (qdr - qd) + gravload(self.model, q)


@dataclass(frozen=True, eq=False)
class MotorPID:
    """Independent-joint PID on the motor side; gains at the joint: ``G^2`` times the motor's
    (the error ``e_m = G e`` in, the torque ``G u_m`` out)."""

    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    gear: np.ndarray
    name: str = "pid"
    memoryless: bool = False

    def torque(self, q, qd, qr, qdr, qddr, z):
        G = self.gear
        um = self.kp * G * (qr - q) + self.ki * G * z + self.kd * G * (qdr - qd)
        return G * um


def _diag(model, q) -> np.ndarray:
    return np.diagonal(inertia(model, q)).copy()


def controller(name: str, model: Robot, qready, omega: float = 20.0):
    """The law ``name`` (one of :data:`CONTROLLERS`) for ``model`` with natural frequency
    ``omega`` rad/s, its inertias taken at ``qready`` (n,) rad."""
    if name not in CONTROLLERS:
        raise ValueError(f"controller must be one of {', '.join(CONTROLLERS)}, got {name!r}")
    if not (np.isfinite(omega) and omega > 0):
        raise ValueError(f"omega must be a finite frequency > 0 rad/s, got {omega!r}")
    n = model.n
    if name == "computed-torque":
        return ComputedTorque(model, np.full(n, omega**2), np.full(n, 2.0 * omega))
    m = _diag(model, np.asarray(qready, dtype=float))
    if name == "pd-gravity":
        return PDGravity(model, m * omega**2, 2.0 * m * omega)
    G = np.where(model.G == 0, 1.0, model.G)
    J = model.Jm + _diag(model.nomotor(), np.asarray(qready, dtype=float)) / G**2
    B = motor_viscous(model)
    kd = np.maximum(3.0 * J * omega - B, 0.0)
    return MotorPID(3.0 * J * omega**2, J * omega**3, kd, G.copy())


__all__ = ["CONTROLLERS", "ComputedTorque", "MotorPID", "PDGravity", "controller"]
