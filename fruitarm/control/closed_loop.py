"""Discrete-time control of the pick cycle, simulated with the library's forward dynamics.

The **plant** is the designed arm with the Puma's motor friction of joints 1-3
(:func:`plant`: viscous ``B`` and Coulomb ``Tc`` at the motor, opposing the motion,
``friction_model="rtb9"``), integrated by :func:`fruitarm.dynamics.fdyn` (stick-slip Coulomb
friction, :mod:`fruitarm.stickslip`). The **reference** is the pick cycle of a tree as one
continuous motion (:func:`pick_reference`). The **controller** (:mod:`.laws`) runs at ``rate``
Hz: at ``t_k = k / rate`` it reads the state (plus seeded Gaussian sensor noise if asked),
computes the torque, clips it to the motor limits (:func:`torque_limits`) and holds it until
``t_{k+1}`` (zero-order hold); the plant is integrated over each interval under that constant
torque. The PID's integral stops on a saturated joint (anti-windup by clamping). ``rate=None``
evaluates a memoryless law continuously inside the integrator (the limit
of an infinite rate: computed-torque control with the exact model then tracks to the
integrator's tolerance).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..designer.motion import Motion, motion
from ..dh import Robot
from ..dynamics import fdyn
from ..models import puma560
from .laws import controller


def plant(design) -> Robot:
    """The controlled arm: ``design.robot`` with the Puma's motor friction of joints 1-3 (B,
    Tc referred to the motor) opposing the motion (``friction_model="rtb9"``)."""
    p = puma560()
    r = design.robot
    return r.replace(
        B=p.B[: r.n], Tc=p.Tc[: r.n], friction_model="rtb9", name=f"{r.name} + Puma friction"
    )


def pick_reference(design, fruits=None, return_leg: bool = True) -> Motion:
    """The pick cycle of ``design`` as a :class:`Motion`: for each fruit (indices into
    ``design.names``, default all reachable ones) the approach leg of ``design.t[-1]`` s from the
    ready pose, the pause (``design.pause`` s), the return leg (``return_leg=False``: one fruit's
    approach and pause only)."""
    ok = np.flatnonzero(design.reach.within_limits) if fruits is None else np.asarray(fruits)
    if ok.size == 0:
        raise ValueError("no fruit to pick: none is within reach and the joint limits")
    q0, T = np.asarray(design.qready, dtype=float), float(design.t[-1])
    W, D = [q0], []
    for i in ok:
        qr = design.reach.q[int(i)]
        if not np.all(np.isfinite(qr)):
            raise ValueError(f"fruit {design.names[int(i)]} is out of reach")
        W += [qr, qr, q0]
        D += [T, design.pause, T]
    if not return_leg:
        if ok.size != 1:
            raise ValueError(f"return_leg=False needs one fruit, got {ok.size}")
        W, D = W[:3], D[:2]
    return motion(np.array(W), np.array(D))


def torque_limits(design, margin: float = 1.0) -> np.ndarray:
    """Joint torque limits (n,) N m: ``margin`` times the peak motor torque of the chapter-5
    motor sizing (:func:`fruitarm.designer.motors.motor_sizing`), referred to the joint."""
    if not (np.isfinite(margin) and margin > 0):
        raise ValueError(f"margin must be a finite factor > 0, got {margin!r}")
    s = design.motor_sizing()
    return margin * s.motor_peak_torque * s.gear


class ControlResult(NamedTuple):
    """A simulated run: ``t`` (K+1,) s control instants; ``q, qd`` (K+1, n) the plant's state;
    ``q_ref`` (K+1, n) the reference; ``u`` (K, n) N m the held torques (after saturation);
    ``saturated`` (K, n) bool; ``name`` of the law."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_ref: np.ndarray
    u: np.ndarray
    saturated: np.ndarray
    name: str

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``q_ref - q`` (K+1, n) rad."""
        return self.q_ref - self.q

    @property
    def tracking_error_max(self) -> np.ndarray:
        """Largest ``|e|`` per joint (n,) rad."""
        return np.abs(self.error).max(axis=0)

    @property
    def tracking_error_rms(self) -> np.ndarray:
        """RMS of ``e`` per joint over the control instants (n,) rad."""
        return np.sqrt(np.mean(self.error**2, axis=0))

    @property
    def peak_torque(self) -> np.ndarray:
        """Peak ``|u|`` per joint (n,) N m."""
        return np.abs(self.u).max(axis=0)

    @property
    def energy(self) -> float:
        """``sum_k sum_j |u_kj (q_j(t_k+1) - q_j(t_k))|`` (J): the work of each held torque over
        its interval, in or out (none recovered)."""
        return float(np.abs(self.u * np.diff(self.q, axis=0)).sum())

    def to_dict(self) -> dict:
        """The numbers of the run as plain floats (rad, N m, J)."""
        return {
            "controller": self.name,
            "duration_s": float(self.t[-1] - self.t[0]),
            "steps": len(self.u),
            "tracking_error_max_rad": self.tracking_error_max.tolist(),
            "tracking_error_rms_rad": self.tracking_error_rms.tolist(),
            "peak_torque_nm": self.peak_torque.tolist(),
            "saturated_fraction": float(self.saturated.any(axis=1).mean()),
            "energy_j": self.energy,
        }


def _held(u):
    """The torque law of one interval: ``u`` whatever the time and state (zero-order hold)."""
    return lambda _t, _q, _qd: u


def _noise(rng, sigma, shape):
    return rng.normal(0.0, sigma, shape) if sigma else 0.0


def simulate(
    robot,
    law,
    reference: Motion,
    rate: float | None = 200.0,
    limits=None,
    noise: tuple[float, float] = (0.0, 0.0),
    rng=None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
) -> ControlResult:
    """Run ``law`` (:mod:`.laws`) on the plant ``robot`` along ``reference`` (see module doc).

    rate: control rate (Hz), or None for continuous control (memoryless laws only);
    limits: (n,) N m torque saturation, None for none; noise: standard deviations
    ``(sigma_q rad, sigma_qd rad/s)`` of the Gaussian measurement noise, drawn from ``rng`` (a
    Generator or a seed). Starts on the reference at rest.
    """
    n = robot.n
    lim = np.full(n, np.inf) if limits is None else np.asarray(limits, dtype=float)
    if lim.shape != (n,) or np.any(~(lim > 0)):
        raise ValueError(f"limits must be {n} torques > 0 N m, got {np.asarray(limits).tolist()}")
    sq, sqd = (float(v) for v in noise)
    if not (np.isfinite(sq) and np.isfinite(sqd) and sq >= 0 and sqd >= 0):
        raise ValueError(f"noise must be two standard deviations >= 0, got {noise!r}")
    g = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    q0 = reference.waypoints[0]
    if rate is None:
        return _continuous(robot, law, reference, lim, rtol, atol)
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"rate must be a control rate > 0 Hz (or None), got {rate!r}")
    t = reference.grid(float(rate))
    qr, qdr, qddr = reference.sample(t)
    K = len(t) - 1
    q, qd = np.empty((K + 1, n)), np.empty((K + 1, n))
    u, sat = np.empty((K, n)), np.zeros((K, n), dtype=bool)
    q[0], qd[0], z = q0, 0.0, np.zeros(n)
    for k in range(K):
        qm = q[k] + _noise(g, sq, n)
        qdm = qd[k] + _noise(g, sqd, n)
        raw = law.torque(qm, qdm, qr[k], qdr[k], qddr[k], z)
        u[k] = np.clip(raw, -lim, lim)
        sat[k] = np.abs(raw) > lim
        res = fdyn(robot, t[k : k + 2], q[k], qd[k], _held(u[k]), rtol=rtol, atol=atol)
        q[k + 1], qd[k + 1] = res.q[-1], res.qd[-1]
        # the PID's integral of the error, frozen on a saturated joint (anti-windup)
        z = z + np.where(sat[k], 0.0, (qr[k] - qm) * (t[k + 1] - t[k]))
    return ControlResult(t, q, qd, qr, u, sat, law.name)


def _continuous(robot, law, reference, lim, rtol, atol) -> ControlResult:
    """The law inside the integrator's right-hand side; reported at 1 kHz."""
    if not law.memoryless:
        raise ValueError(f"rate=None (continuous control) needs a memoryless law, not {law.name}")
    t = reference.grid(1000.0)

    def torque(tt, q, qd):
        r = reference.sample(np.array([tt]))
        return np.clip(law.torque(q, qd, r[0][0], r[1][0], r[2][0]), -lim, lim)

    q0 = reference.waypoints[0]
    res = fdyn(robot, t, q0, np.zeros(robot.n), torque, rtol=rtol, atol=atol, max_time=600.0)
    qr, qdr, qddr = reference.sample(t)
    raw = np.array(
        [law.torque(a, b, c, d, e) for a, b, c, d, e in zip(res.q, res.qd, qr, qdr, qddr)]
    )
    u = np.clip(raw, -lim, lim)[:-1]
    return ControlResult(t, res.q, res.qd, qr, u, (np.abs(raw) > lim)[:-1], law.name)


def run(design, name: str, rate=200.0, margin: float = 1.0, omega: float = 20.0, **kw):
    """Control ``design``'s pick cycle with the law ``name`` on :func:`plant`, its exact model,
    saturated at :func:`torque_limits` (``margin``); ``kw`` to :func:`simulate`."""
    robot = plant(design)
    law = controller(name, robot, design.qready, omega)
    limits = kw.pop("limits", torque_limits(design, margin))
    return simulate(robot, law, kw.pop("reference", pick_reference(design)), rate, limits, **kw)


__all__ = ["ControlResult", "pick_reference", "plant", "run", "simulate", "torque_limits"]
