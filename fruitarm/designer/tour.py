"""Picking tours: every reachable fruit of a canopy in one trip (beyond the thesis, Ch. 6:
"returning to initial pose is not necessary").

The thesis picks each fruit from the ready pose and returns to it (reach-and-return). A tour
starts and ends at the ready pose and goes from fruit to fruit:

1. **IK branch per fruit** (:func:`~.reach.reach_branches`): among the branches within the
   joint limits whose legs from and to the ready pose can meet the limits, one whose elbow is
   above the ground at the fruit if there is one, else any; of those, the one with the
   shortest legs from and to the ready pose;
2. **order**: a travelling-salesman tour over the speed- and acceleration-limited leg times
   (symmetric), by nearest neighbour from the ready pose then 2-opt (each pass vectorised);
3. **legs**: each a rest-to-rest quintic (:mod:`.motion`) whose duration is the shortest that
   keeps the joint speeds, accelerations and torques within the limits (:class:`Limits`, by
   default those of the chapter-5 cycle: peak speed and torque of the motor sizing, peak
   acceleration of the cycle). Along a quintic of duration ``T`` the torque is
   ``tau(s) = A(s) / T^2 + g(s)`` (``A``: inertial and velocity terms of the unit-time leg,
   ``g``: gravity; the designed arm has no friction), so the torque-limited ``T`` follows in
   closed form on the leg's samples (:data:`SAMPLES`; between them the torque can be a little
   above the limit: 0.54 % the most the tests have seen); a leg that is faster through the
   ready pose goes through it;
4. the pause at each fruit as in the pick cycle (``design.pause``).

**Reach-and-return** uses the same fruits and branches, each leg ready <-> fruit the thesis's
``design.t[-1]`` (1.96 s) or longer where the limits need it. Every tour leg is at most the
via-ready pair of reach-and-return legs, so the tour is never slower. Energy: the integral of
``sum_j |tau_j qd_j|`` (no recovery; :func:`.motion.mechanical_energy`), zero during pauses.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..dynamics import gravload, rne
from ..kinematics import fkine_all
from .motion import Motion, min_duration, motion
from .reach import reach_branches

#: Samples per leg (s = 0 ... 1) on which the torque limit is met exactly.
SAMPLES = 41
_S = np.linspace(0.0, 1.0, SAMPLES)
_P = _S**3 * (10.0 + _S * (-15.0 + 6.0 * _S))
_DP = 30.0 * _S**2 * (1.0 - _S) ** 2
_DDP = 60.0 * _S * (1.0 - _S) * (1.0 - 2.0 * _S)
_ZERO_G = np.zeros(3)


class Limits(NamedTuple):
    """Joint speed (n,) rad/s, acceleration (n,) rad/s^2 and torque (n,) N m limits."""

    speed: np.ndarray
    accel: np.ndarray
    torque: np.ndarray


def cycle_limits(design) -> Limits:
    """The limits the chapter-5 pick cycle of ``design`` reaches: the motor sizing's peak speed
    and torque per joint and the cycle's peak acceleration."""
    cycle = design.pick_cycle()
    s = design.motor_sizing()
    return Limits(s.peak_speed, np.abs(cycle.qdd).max(axis=0), s.peak_torque)


class Legs(NamedTuple):
    """Rest-to-rest legs q0 -> q1, (L, n) each: ``duration`` (L,) s (inf: the torque limit
    cannot be met, gravity alone exceeds it), ``energy`` (L,) J, ``peak`` (L, n) N m."""

    duration: np.ndarray
    energy: np.ndarray
    peak: np.ndarray


def legs(robot, q0, q1, limits: Limits) -> Legs:
    """Shortest durations of the legs ``q0 -> q1`` (L, n) within ``limits`` (see module doc)."""
    q0, q1 = np.atleast_2d(q0), np.atleast_2d(q1)
    L, n = q0.shape
    if L == 0:
        return Legs(np.zeros(0), np.zeros(0), np.zeros((0, n)))
    D = q1 - q0
    T_kin = min_duration(D, limits.speed, limits.accel)
    q = q0[:, None] + D[:, None] * _P[None, :, None]
    qd1 = D[:, None] * _DP[None, :, None]
    qdd1 = D[:, None] * _DDP[None, :, None]
    flat = (L * SAMPLES, n)
    rigid = robot.nofriction("all")
    A = rne(rigid, q.reshape(flat), qd1.reshape(flat), qdd1.reshape(flat), _ZERO_G)
    A, g = A.reshape(q.shape), gravload(rigid, q.reshape(flat)).reshape(q.shape)
    tmax = limits.torque
    # -tmax <= A x + g <= tmax at every sample, x = 1 / T^2 >= 0: an interval [lo, hi] of x
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(np.abs(A) > 1e-12, A, np.nan)
        b1, b2 = (tmax - g) / a, (-tmax - g) / a
        up = np.where(a > 0, b1, b2)  # A > 0: x <= (tmax - g) / A; A < 0: x <= (-tmax - g) / A
        dn = np.where(a > 0, b2, b1)
    still = np.isnan(a) & (np.abs(g) > tmax * (1 + 1e-12))  # no motion term, gravity too big
    hi = np.nanmin(np.where(np.isnan(a), np.inf, up).reshape(L, -1), axis=1)
    lo = np.nanmax(np.where(np.isnan(a), 0.0, dn).reshape(L, -1), axis=1)
    lo = np.maximum(lo, 0.0)
    with np.errstate(divide="ignore"):
        x = np.minimum(hi, np.where(T_kin > 0, 1.0 / T_kin**2, np.inf))
        feasible = (x >= lo * (1 - 1e-12)) & ~still.reshape(L, -1).any(axis=1) & (hi >= 0)
        T = np.where(feasible, 1.0 / np.sqrt(np.maximum(x, 1e-300)), np.inf)
    T = np.where(feasible & ~np.isfinite(x), 0.0, T)  # a leg of no motion
    ok = np.isfinite(T) & (T > 0)
    Ts = np.where(ok, T, 1.0)[:, None, None]
    tau = A / Ts**2 + g
    power = np.abs(tau * qd1 / Ts).sum(axis=2)  # (L, SAMPLES) W
    energy = np.where(ok, Ts[:, 0, 0] * np.trapezoid(power, _S, axis=1), 0.0)
    peak = np.abs(tau).max(axis=1)
    return Legs(np.where(T > 0, T, 0.0), np.where(np.isfinite(T), energy, np.inf), peak)


def choose_branches(design, points, limits: Limits):
    """Per fruit (N,) the chosen branch's joint angles (N, 3) (NaN: no branch within the joint
    and torque limits) and the branch index (N,) (-1: none); see the module docstring, step 1
    (the leg time is that of going from the ready pose and back, within every limit)."""
    robot, q0 = design.robot, np.asarray(design.qready, dtype=float)
    br = reach_branches(robot, points)
    B, N = br.within_limits.shape
    qz = np.nan_to_num(br.q.reshape(B * N, 3))
    elbow = fkine_all(robot, qz)[:, 2, 2, 3].reshape(B, N)
    ok = br.within_limits.ravel()
    cost = np.full(B * N, np.inf)
    if ok.any():
        Q = qz[ok]
        ready = np.tile(q0, (len(Q), 1))
        cost[ok] = legs(robot, ready, Q, limits).duration + legs(robot, Q, ready, limits).duration
    score = cost.reshape(B, N) + np.where(elbow >= 0, 0.0, 1e6)
    best = np.argmin(score, axis=0)
    has = np.isfinite(score[best, np.arange(N)])
    q = np.where(has[:, None], br.q[best, np.arange(N)], np.nan)
    return q, np.where(has, best, -1)


def _nearest_neighbour(C) -> np.ndarray:
    n = len(C)
    tour, free = [0], np.ones(n, dtype=bool)
    free[0] = False
    for _ in range(n - 1):
        row = np.where(free, C[tour[-1]], np.inf)
        k = int(np.argmin(row))
        tour.append(k)
        free[k] = False
    return np.array(tour)


def two_opt(C, tour, max_passes: int = 200) -> np.ndarray:
    """Improve a closed tour (node 0 first) over the symmetric cost matrix C by 2-opt moves
    until none shortens it (or ``max_passes``): each pass tries, for every edge, all others at
    once."""
    t = np.array(tour)
    n = len(t)
    for _ in range(max_passes):
        improved = False
        for i in range(1, n - 1):
            a, b = t[i - 1], t[i]
            c = t[i + 1 :]
            d = np.append(t[i + 2 :], t[0])
            delta = C[a, c] + C[b, d] - C[a, b] - C[c, d]
            j = int(np.argmin(delta))
            if delta[j] < -1e-12:
                t[i : i + 2 + j] = t[i : i + 2 + j][::-1].copy()
                improved = True
        if not improved:
            break
    return t


def tour_length(C, tour) -> float:
    """Cost of the closed tour over C."""
    t = np.asarray(tour)
    return float(C[t, np.roll(t, -1)].sum())


class Tour(NamedTuple):
    """A picking tour of a canopy.

    ``order`` (F,) indices into ``points`` of the fruits in visiting order; ``q`` (N, 3) rad the
    chosen branch at each point (NaN: not reached); ``branch`` (N,) int (-1: not reached);
    ``motion`` the whole tour (:class:`.motion.Motion`, pauses included); ``leg_time`` (F+1,) s
    and ``via_ready`` (F+1,) bool per leg; ``total_time``, ``energy`` (s, J), ``peak_torque``
    (n,) N m; ``reach_and_return``: the same three for the thesis's way (a dict);
    ``unreached`` indices of the points left out (no branch within the joint limits, or
    gravity alone beyond the torque limit there); ``limits``.
    """

    order: np.ndarray
    q: np.ndarray
    branch: np.ndarray
    motion: Motion
    leg_time: np.ndarray
    via_ready: np.ndarray
    total_time: float
    energy: float
    peak_torque: np.ndarray
    reach_and_return: dict
    unreached: np.ndarray
    limits: Limits

    def to_dict(self) -> dict:
        """``{"order", "total_time_s", "energy_j", "peak_torque_nm", "unreached",
        "legs_via_ready"}`` and ``reach_and_return`` beside it (plain numbers)."""
        rr = self.reach_and_return
        return {
            "tour": {
                "order": self.order.tolist(),
                "total_time_s": self.total_time,
                "energy_j": self.energy,
                "peak_torque_nm": self.peak_torque.tolist(),
                "unreached": self.unreached.tolist(),
                "legs_via_ready": int(self.via_ready.sum()),
            },
            "reach_and_return": {
                "total_time_s": rr["total_time"],
                "energy_j": rr["energy"],
                "peak_torque_nm": rr["peak_torque"].tolist(),
            },
        }


def picking_tour(design, points=None, limits: Limits | None = None) -> Tour:
    """The picking tour of ``design``'s arm through ``points`` (N, 3) m, tree frame (default the
    design's five fruits), within ``limits`` (default :func:`cycle_limits`)."""
    P = design.points() if points is None else np.atleast_2d(np.asarray(points, dtype=float))
    if P.ndim != 2 or P.shape[1] != 3 or len(P) == 0 or not np.all(np.isfinite(P)):
        raise ValueError(f"points must be a finite (N, 3) array in m, got shape {np.shape(P)}")
    lim = cycle_limits(design) if limits is None else limits
    robot, q0 = design.robot, np.asarray(design.qready, dtype=float)
    q, branch = choose_branches(design, P, lim)
    idx = np.flatnonzero(branch >= 0)
    F = len(idx)
    if F == 0:
        raise ValueError("no fruit is within reach, the joint limits and the torque limits")
    Q = q[idx]
    # the thesis's way, and the legs through the ready pose: ready -> fruit, fruit -> ready
    go = legs(robot, np.tile(q0, (F, 1)), Q, lim)
    back = legs(robot, Q, np.tile(q0, (F, 1)), lim)
    held = np.isfinite(go.duration) & np.isfinite(back.duration)
    idx, Q = idx[held], Q[held]
    go, back = (Legs(*(a[held] for a in x)) for x in (go, back))
    F = len(idx)
    if F == 0:
        raise ValueError("no fruit is within reach, the joint limits and the torque limits")
    unreached = np.setdiff1d(np.arange(len(P)), idx)
    q[unreached], branch[unreached] = np.nan, -1
    T0 = float(design.t[-1])
    rr_go, rr_back = np.maximum(go.duration, T0), np.maximum(back.duration, T0)
    rr = _reach_and_return(robot, q0, Q, rr_go, rr_back, design.pause, lim)
    # order over the speed/acceleration-limited times (node 0: the ready pose)
    nodes = np.vstack([q0, Q])
    C = min_duration(nodes[:, None] - nodes[None], lim.speed, lim.accel)
    t = two_opt(C, _nearest_neighbour(C))
    seq = np.append(t, 0)  # closed: ready ... ready
    direct = legs(robot, nodes[seq[:-1]], nodes[seq[1:]], lim)
    a, b = seq[:-1], seq[1:]
    via_time = np.where(a > 0, back.duration[a - 1], 0.0) + np.where(
        b > 0, go.duration[b - 1], 0.0
    )
    via = (direct.duration > via_time) & (a > 0) & (b > 0)
    W, D, energy, peak = [q0], [], 0.0, np.zeros(robot.n)
    for k in range(len(a)):
        if via[k]:
            W += [q0]
            D += [back.duration[a[k] - 1]]
            energy += back.energy[a[k] - 1] + go.energy[b[k] - 1]
            peak = np.maximum(peak, np.maximum(back.peak[a[k] - 1], go.peak[b[k] - 1]))
            W += [nodes[b[k]]]
            D += [go.duration[b[k] - 1]]
        else:
            W += [nodes[b[k]]]
            D += [direct.duration[k]]
            energy += direct.energy[k]
            peak = np.maximum(peak, direct.peak[k])
        if b[k] > 0:  # the pause at the fruit
            W += [nodes[b[k]]]
            D += [design.pause]
    leg_time = np.where(via, via_time, direct.duration)
    return Tour(
        order=idx[t[1:] - 1],
        q=q,
        branch=branch,
        motion=motion(np.array(W), np.maximum(np.array(D), 1e-9)),  # a repeated fruit: 0 s
        leg_time=leg_time,
        via_ready=via,
        total_time=float(np.sum(D)),
        energy=float(energy),
        peak_torque=peak,
        reach_and_return=rr,
        unreached=unreached,
        limits=lim,
    )


def _reach_and_return(robot, q0, Q, t_go, t_back, pause, lim) -> dict:
    """Total time, energy and peak torques of reach-and-return with legs of the given times."""
    F = len(Q)
    go = _fixed(robot, np.tile(q0, (F, 1)), Q, t_go)
    back = _fixed(robot, Q, np.tile(q0, (F, 1)), t_back)
    return {
        "total_time": float(t_go.sum() + t_back.sum() + F * pause),
        "energy": float(go[0].sum() + back[0].sum()),
        "peak_torque": np.maximum(go[1].max(axis=0), back[1].max(axis=0)),
    }


def _fixed(robot, q0, q1, T):
    """Energy (L,) J and peak |tau| (L, n) of quintic legs q0 -> q1 with durations T (L,) s."""
    D = q1 - q0
    L, n = D.shape
    Ts = T[:, None, None]
    q = q0[:, None] + D[:, None] * _P[None, :, None]
    qd = D[:, None] * _DP[None, :, None] / Ts
    qdd = D[:, None] * _DDP[None, :, None] / Ts**2
    flat = (L * SAMPLES, n)
    tau = rne(robot.nofriction("all"), q.reshape(flat), qd.reshape(flat), qdd.reshape(flat))
    tau = tau.reshape(q.shape)
    energy = T * np.trapezoid(np.abs(tau * qd).sum(axis=2), _S, axis=1)
    return energy, np.abs(tau).max(axis=1)


__all__ = [
    "SAMPLES",
    "Legs",
    "Limits",
    "Tour",
    "choose_branches",
    "cycle_limits",
    "legs",
    "picking_tour",
    "tour_length",
    "two_opt",
]
