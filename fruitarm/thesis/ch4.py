"""The thesis's chapter-4 example (inverse dynamics of the Puma 560 along a pick) as a pipeline,
with the chapter's analyses: gravity's share of the torque and the peak torque against the
duration of the motion (Figure 4-5).

Reproduced Toolbox behaviour: ``rne`` adds motor inertia ``Jm G^2`` and friction ``G (B qd + Tc)``
(releases 7/8); ``nofriction`` removes Coulomb friction only (viscous friction and motor inertia
stay); ``gravload`` is ``rne`` at rest.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..models import puma560, qready, thesis_time
from ..models.results import thesis_vector
from ..trajectory import jtraj
from .ch3 import reach_pose

__all__ = ["gravity_share", "id_example", "IDExample", "max_torque_vs_duration"]


class IDExample(NamedTuple):
    """``puma560InverD(preach)``: t (N,) s; qreach (6,) rad; q, qd, qdd (N, 6); tau (with motor
    friction), tau_nf (``nofriction``: Coulomb removed), tau_g (gravity load) (N, 6) N*m;
    taufmax, tau0fmax (3,) N*m: max |tau| of joints 1-3 with and without Coulomb friction."""

    t: np.ndarray
    qreach: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    tau_nf: np.ndarray
    tau_g: np.ndarray
    taufmax: np.ndarray
    tau0fmax: np.ndarray


def id_example(robot=None, preach=None, duration: float | None = None, qreach=None) -> IDExample:
    """The inverse-dynamics example ``puma560InverD([0.5, 0.6, 0.3])``:
    ``qreach = puma560InverK(preach)``, ``[q, qd, qdd] = jtraj(qready, qreach, t)``,
    ``tauf = rne(puma560, q, qd, qdd)``, ``tau0f = rne(nofriction(puma560), ...)``,
    ``taug = gravload(puma560, q)``.

    ``duration`` None uses the thesis's ``t = [0:0.056:2]`` (1.96 s); a duration D > 0 s uses 36
    samples over [0, D] (the same number as the thesis's vector). ``qreach`` skips the ikine step.

    >>> ex = id_example()
    >>> ex.qreach.round(4) + 0.0
    array([ 1.0694,  0.0637, -0.9054,  0.    ,  0.8417, -1.0694])
    """
    robot = puma560() if robot is None else robot
    preach = thesis_vector("ch4.id.p") if preach is None else np.asarray(preach, dtype=float)
    if duration is None:
        t = thesis_time()
    elif np.isfinite(duration) and duration > 0:
        t = np.linspace(0.0, float(duration), len(thesis_time()))
    else:
        raise ValueError(f"duration must be > 0 s, got {duration}")
    qreach = reach_pose(robot, preach) if qreach is None else np.asarray(qreach, dtype=float)
    q, qd, qdd = jtraj(qready(), qreach, t)
    tau = robot.rne(q, qd, qdd)
    tau_nf = robot.nofriction().rne(q, qd, qdd)
    tau_g = robot.gravload(q)
    return IDExample(
        t,
        qreach,
        q,
        qd,
        qdd,
        tau,
        tau_nf,
        tau_g,
        np.abs(tau[:, :3]).max(axis=0),
        np.abs(tau_nf[:, :3]).max(axis=0),
    )


def gravity_share(tau, tau_g) -> np.ndarray:
    """Share of the torque that gravity causes, per joint: ``sum |tau_g| / sum |tau|`` over the
    trajectory. tau, tau_g: (N, n) N*m -> (n,) (NaN for a joint with no torque).

    >>> gravity_share([[2.0, 0.0], [4.0, 0.0]], [[1.0, 0.0], [2.0, 0.0]])
    array([0.5, nan])
    """
    tau, tau_g = np.abs(np.asarray(tau, dtype=float)), np.abs(np.asarray(tau_g, dtype=float))
    if tau.shape != tau_g.shape or tau.ndim != 2:
        raise ValueError(f"tau and tau_g must both be (N, n), got {tau.shape} and {tau_g.shape}")
    total = tau.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, tau_g.sum(axis=0) / total, np.nan)


def max_torque_vs_duration(durations, robot=None, preach=None) -> tuple[np.ndarray, np.ndarray]:
    """Figure 4-5: max |tau| of joints 1-3 for the example pick done in each duration (s).

    durations: (M,) s -> (taufmax (M, 3), tau0fmax (M, 3)) N*m, with motor friction and with
    Coulomb friction removed. The reach pose is solved once.
    """
    d = np.asarray(durations, dtype=float)
    if d.ndim != 1 or d.size == 0 or not np.all(np.isfinite(d)) or np.any(d <= 0):
        raise ValueError(
            f"durations must be a non-empty (M,) array of times > 0 s, got {durations!r}"
        )
    robot = puma560() if robot is None else robot
    preach = thesis_vector("ch4.id.p") if preach is None else np.asarray(preach, dtype=float)
    qreach = reach_pose(robot, preach)
    runs = [id_example(robot, preach, float(D), qreach=qreach) for D in d]
    return np.array([r.taufmax for r in runs]), np.array([r.tau0fmax for r in runs])
