"""Robustness of the model-based laws to a wrong model: many draws, one batch simulation.

Each draw gives the controller a model whose every inertial parameter of every link (mass,
the three centre-of-mass coordinates, the six inertia-tensor entries) is the plant's times
``1 + u``, ``u`` uniform in ``[-spread, spread]`` (default ±20 %); the motor data (``Jm``,
``G``, friction) stay exact. All draws run at once: the plant's state is a batch (N, n),
advanced by a fixed-step classical Runge-Kutta (``substeps`` per control interval, the held
torque constant) of the library's forward dynamics :func:`fruitarm.dynamics.accel` called on
the whole batch. Coulomb friction enters as ``Tc sign(qd)`` at each stage (no stick-slip
phases: near rest it chatters within ``dt Tc / M``; :func:`simulate_batch` with the exact
model is checked against the stick-slip simulation of :func:`.closed_loop.simulate` in the tests).
The controllers' model torques are one call of the batch kernels over robots
(:func:`fruitarm.batch.rne_batch_params`: draw i's state with draw i's model).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..batch import gravload_batch_params, rne_batch_params, robots_batch
from ..designer.motion import Motion
from ..dynamics import accel, friction
from .laws import controller


def perturbed_models(robot, draws: int, spread: float = 0.2, rng=None) -> list:
    """``draws`` copies of ``robot`` with each inertial parameter scaled by ``1 + u``,
    ``u ~ U(-spread, spread)`` independently (see the module docstring); symmetric tensors stay
    symmetric (the off-diagonal pair shares one draw)."""
    if int(draws) != draws or draws < 1:
        raise ValueError(f"draws must be a positive number, got {draws!r}")
    if not (np.isfinite(spread) and 0 <= spread < 1):
        raise ValueError(f"spread must be in [0, 1), got {spread!r}")
    g = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    n = robot.n
    iu = np.triu_indices(3)
    out = []
    for _ in range(int(draws)):
        u = g.uniform(-spread, spread, (n, 10))
        tri = np.zeros((n, 3, 3))
        tri[:, iu[0], iu[1]] = 1.0 + u[:, 4:]
        f = np.triu(tri) + np.triu(tri, 1).transpose(0, 2, 1)
        out.append(
            robot.replace(
                mass=robot.mass * (1.0 + u[:, 0]),
                com=robot.com * (1.0 + u[:, 1:4]),
                link_inertia=robot.link_inertia * f,
            )
        )
    return out


#: The laws that use a model, whose robustness to a wrong one :func:`robustness` measures.
MODEL_BASED = ("computed-torque", "pd-gravity")


def _model_torques(law, batch, q, qd, qr, qdr, qddr) -> np.ndarray:
    """The torque (N, n) of a :data:`MODEL_BASED` law for draw i with model i of ``batch`` at
    state ``q[i], qd[i]``."""
    if law.name == "computed-torque":  # models without Coulomb friction (see simulate_batch)
        v = qddr + law.kd * (qdr - qd) + law.kp * (qr - q)
        return rne_batch_params(batch, q, qd, v) + friction(law.coulomb, qdr)
    return gravload_batch_params(batch, q) + law.kp * (qr - q) + law.kd * (qdr - qd)


class Robustness(NamedTuple):
    """``error_max`` (N, n) rad largest tracking error of each draw per joint; ``error_rms``
    (N, n) rad; ``peak_torque`` (N, n) N m; ``exact`` the same three for the exact model,
    (n,) each, as a dict; ``name`` of the law; ``spread``."""

    error_max: np.ndarray
    error_rms: np.ndarray
    peak_torque: np.ndarray
    exact: dict
    name: str
    spread: float

    def summary(self) -> dict:
        """Median, 95th percentile and maximum over the draws of each joint's largest error
        (rad), and the same for the exact model."""
        e = self.error_max
        return {
            "controller": self.name,
            "draws": len(e),
            "spread": self.spread,
            "exact_error_max_rad": self.exact["error_max"].tolist(),
            "median_error_max_rad": np.median(e, axis=0).tolist(),
            "p95_error_max_rad": np.percentile(e, 95, axis=0).tolist(),
            "worst_error_max_rad": e.max(axis=0).tolist(),
        }


def simulate_batch(robot, law, models, reference: Motion, rate=100.0, limits=None, substeps=2):
    """Run the model-based ``law`` with each of ``models`` (its controller's robot) on the plant
    ``robot`` along ``reference``, all at once -> (error_max, error_rms, peak_torque), (N, n)."""
    N, n = len(models), robot.n
    if law.name == "computed-torque":  # its Coulomb term is the exact one of the reference
        models = [m.nofriction("coulomb") for m in models]
    if law.name not in MODEL_BASED:
        raise ValueError(
            f"robustness needs a model-based law ({', '.join(MODEL_BASED)}), not {law.name}"
        )
    batch = robots_batch(models)
    lim = np.full(n, np.inf) if limits is None else np.asarray(limits, dtype=float)
    t = reference.grid(float(rate))
    qr, qdr, qddr = reference.sample(t)
    q = np.tile(reference.waypoints[0], (N, 1))
    qd = np.zeros((N, n))
    emax, esq, peak = np.zeros((N, n)), np.zeros((N, n)), np.zeros((N, n))
    for k in range(len(t) - 1):
        u = np.clip(_model_torques(law, batch, q, qd, qr[k], qdr[k], qddr[k]), -lim, lim)
        peak = np.maximum(peak, np.abs(u))
        h = (t[k + 1] - t[k]) / substeps
        for _ in range(substeps):
            q, qd = _rk4(robot, q, qd, u, h)
        e = np.abs(qr[k + 1] - q)
        emax, esq = np.maximum(emax, e), esq + e**2
    return emax, np.sqrt(esq / (len(t) - 1)), peak


def _rk4(robot, q, qd, u, h):
    k1v, k1a = qd, accel(robot, q, qd, u)
    k2v = qd + 0.5 * h * k1a
    k2a = accel(robot, q + 0.5 * h * k1v, k2v, u)
    k3v = qd + 0.5 * h * k2a
    k3a = accel(robot, q + 0.5 * h * k2v, k3v, u)
    k4v = qd + h * k3a
    k4a = accel(robot, q + h * k3v, k4v, u)
    return (
        q + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v),
        qd + h / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a),
    )


def robustness(
    robot,
    name: str,
    reference: Motion,
    qready,
    draws: int = 1000,
    spread: float = 0.2,
    rate: float = 100.0,
    limits=None,
    omega: float = 20.0,
    rng=None,
) -> Robustness:
    """The law ``name`` with ``draws`` wrong models (:func:`perturbed_models`) on the plant
    ``robot`` along ``reference``: a :class:`Robustness` (first row: the exact model)."""
    models = [robot] + perturbed_models(robot, draws, spread, rng)
    law = controller(name, robot, qready, omega)
    emax, erms, peak = simulate_batch(robot, law, models, reference, rate, limits)
    exact = {"error_max": emax[0], "error_rms": erms[0], "peak_torque": peak[0]}
    return Robustness(emax[1:], erms[1:], peak[1:], exact, name, float(spread))


__all__ = ["Robustness", "perturbed_models", "robustness", "simulate_batch"]
