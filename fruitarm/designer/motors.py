"""Motor sizing for the designed arm (beyond the thesis, which stops at "the motor torque for joint
2
should be no less than 600 Nm").

Per joint, over a pick cycle (:class:`~fruitarm.designer.PickCycle`, pauses included):

- peak ``|tau|`` and RMS torque ``sqrt(mean(tau^2))`` (the thermal load) at the joint, N m;
- peak ``|qd|`` (rad/s) and peak mechanical power ``|tau qd|`` (W);
- the same at the motor through a gear ratio ``G`` (joint-to-motor speed ratio): torque
  ``tau / |G|``, speed ``|G| qd`` (also in rpm), the same power (ideal gearbox).

The joint torques already contain the rotor's share ``Jm G^2 qdd`` of the arm's model (the Puma's
motors, :func:`~fruitarm.designer.arm.scaled_arm`); choosing another ratio here rescales the
motor side only, it does not re-run the dynamics with another rotor.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["motor_sizing", "MotorSizing"]

_RPM = 60.0 / (2.0 * np.pi)


class MotorSizing(NamedTuple):
    """Per-joint ratings (3,) each: ``peak_torque``, ``rms_torque`` (N m), ``peak_speed``
    (rad/s), ``peak_power`` (W) at the joint; ``gear`` (|G|); ``motor_peak_torque``,
    ``motor_rms_torque`` (N m), ``motor_peak_speed`` (rad/s) at the motor."""

    peak_torque: np.ndarray
    rms_torque: np.ndarray
    peak_speed: np.ndarray
    peak_power: np.ndarray
    gear: np.ndarray
    motor_peak_torque: np.ndarray
    motor_rms_torque: np.ndarray
    motor_peak_speed: np.ndarray

    @property
    def motor_peak_rpm(self) -> np.ndarray:
        """Peak motor speed in revolutions per minute (3,)."""
        return self.motor_peak_speed * _RPM

    def table(self) -> str:
        """A plain-text table, one row per joint."""
        head = (
            f"{'joint':>5} {'peak N m':>9} {'RMS N m':>8} {'rad/s':>6} {'peak W':>7} {'|G|':>7} "
            f"{'motor peak N m':>14} {'motor RMS N m':>13} {'motor rpm':>9}"
        )
        rows = [head]
        for j in range(len(self.peak_torque)):
            rows.append(
                f"{j + 1:>5} {self.peak_torque[j]:9.1f} {self.rms_torque[j]:8.1f} "
                f"{self.peak_speed[j]:6.2f} {self.peak_power[j]:7.1f} {self.gear[j]:7.2f} "
                f"{self.motor_peak_torque[j]:14.3f} {self.motor_rms_torque[j]:13.3f} "
                f"{self.motor_peak_rpm[j]:9.0f}"
            )
        return "\n".join(rows)


def motor_sizing(cycle, gear=None, robot=None) -> MotorSizing:
    """Ratings of each joint over ``cycle`` (a :class:`~fruitarm.designer.PickCycle`).

    gear: (3,) joint-to-motor ratios (sign ignored), or a scalar for all joints; default the
    ratios of ``robot`` (the designed arm keeps the Puma's), else 1 (direct drive).
    """
    tau, qd = np.asarray(cycle.tau, dtype=float), np.asarray(cycle.qd, dtype=float)
    n = tau.shape[1]
    if gear is None:
        gear = np.ones(n) if robot is None else robot.G
    G = np.abs(np.broadcast_to(np.asarray(gear, dtype=float), (n,)))
    if not np.all(np.isfinite(G)) or np.any(G <= 0):
        raise ValueError(f"gear must be finite non-zero ratios, got {np.asarray(gear).tolist()}")
    peak = np.abs(tau).max(axis=0)
    rms = np.sqrt(np.mean(tau**2, axis=0))
    speed = np.abs(qd).max(axis=0)
    power = np.abs(tau * qd).max(axis=0)
    return MotorSizing(peak, rms, speed, power, G.copy(), peak / G, rms / G, speed * G)
