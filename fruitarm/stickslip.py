"""Forward-dynamics integration that always ends: Coulomb friction as the discontinuity it is.

Coulomb friction switches sign at ``qd_j = 0``; an adaptive solver that steps across the switch
shrinks its step without bound (the Toolbox's advice is to remove it with ``nofriction``). Here
the motion is integrated in *phases* in which every friction torque is smooth:

- a slipping joint with Coulomb friction keeps the Coulomb torque of its direction
  (``tc+`` or ``tc-``, see :mod:`fruitarm.friction`); the phase ends with a
  ``solve_ivp`` event when its ``qd_j`` reaches 0;
- a stuck joint is held (``qd_j = qdd_j = 0``) and the friction torque ``r_j`` that holds it is
  computed from the constrained dynamics; the phase ends when ``r_j`` leaves the friction band
  ``[min(tc+, tc-), max(tc+, tc-)]``, and the joint breaks away in the direction of the excess.

At each phase start the stuck set is found by releasing, one at a time, the resting joint whose
holding torque exceeds its band most. A budget of phases (``max_events``) and of wall time
(``max_time``, s) turns an endless (Zeno) sequence or a stiff stall into a clear error.

>>> import numpy as np; from fruitarm import puma560, QREADY
>>> r = puma560(friction_model="rtb9")
>>> t, x = integrate(r, (0.0, 0.5), np.concatenate([QREADY, np.zeros(6)]), None, None,
...                  rtol=1e-9, atol=1e-10, method="RK45", max_step=np.inf, max_time=30.0,
...                  max_events=1000)
>>> float(t[-1]), float(x[-1, 6])          # joint 1 feels no gravity torque: it stays stuck
(0.5, 0.0)
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from . import friction, kernels
from .kernels import layout

__all__ = ["integrate", "Rhs"]


class _Budget(Exception):
    pass


class Rhs:
    """``[qd; qdd]`` of the state under ``torque`` with a given stuck set, compiled.

    ``stuck`` (n,) int 0/1, ``sgn`` (n,) int -1/0/+1: see :func:`fruitarm.kernels._fdyn.fdyn_rhs`.
    """

    def __init__(self, robot, torque, deadline: float):
        self.P, _, self.g = kernels.params(robot)
        self.n, self.torque, self.deadline = robot.n, torque, deadline
        self.kernel = kernels.fdyn.fdyn_rhs
        self.tau0 = np.zeros(self.n)
        self.stuck = np.zeros(self.n, dtype=np.int64)
        self.sgn = np.zeros(self.n, dtype=np.int64)
        self.r = np.zeros(self.n)
        self.calls = 0

    def tau(self, t, x):
        if self.torque is None:
            return self.tau0
        n = self.n
        tau = np.array(self.torque(t, x[:n], x[n:]), dtype=float).reshape(-1)
        if tau.shape != (n,) or not np.all(np.isfinite(tau)):
            raise ValueError(
                f"torque(t, q, qd) must return {n} finite values (N m), got {tau!r} at t={t:.6g} s"
            )
        return tau

    def __call__(self, t, x):
        self.calls += 1
        if self.calls % 256 == 0 and time.perf_counter() > self.deadline:
            raise _Budget(t)
        dx = np.empty(2 * self.n)
        x = np.ascontiguousarray(x, dtype=float)
        status = self.kernel(self.P, x, self.tau(t, x), self.g, self.stuck, self.sgn, dx, self.r)
        if status:
            self.fail(status, t, x)
        return dx

    def fail(self, status, t, x):
        if status == -1:
            i = int(np.argmax(np.abs(x)))
            raise RuntimeError(
                f"fdyn: the motion diverged (non-finite acceleration) at "
                f"t={t:.6g} s; largest state component x[{i}] = {x[i]:g}"
            )
        j = -2 - status
        raise ValueError(
            f"fdyn: the mass matrix is singular: joint {j + 1} moves no mass or "
            "inertia (all links from it on are massless and Jm = 0)"
        )

    def holding(self, t, x):
        """Holding torques r (n,) of the stuck joints at (t, x)."""
        self(t, x)
        return self.r.copy()


def _bands(P):
    return friction.band(P[:, [layout.TCP, layout.TCM]])


def _stuck_set(rhs: Rhs, t, x, coulomb, lo, hi, force):
    """Find the stuck set and slip directions at a phase start (joints at rest with friction)."""
    n = rhs.n
    qd = x[n:]
    rhs.stuck[:] = coulomb & (qd == 0.0)
    rhs.sgn[:] = np.sign(qd).astype(np.int64) * coulomb
    for j, s in force.items():  # joints that just broke away
        rhs.stuck[j], rhs.sgn[j] = 0, s
    while rhs.stuck.any():
        r = rhs.holding(t, x)
        over = np.where(rhs.stuck == 1, np.maximum(r - hi, lo - r), -np.inf)
        j = int(np.argmax(over))
        if over[j] <= 0.0:
            break
        rhs.stuck[j], rhs.sgn[j] = 0, (1 if r[j] > hi[j] else -1)


def integrate(
    robot, span, x0, torque, t_eval, *, rtol, atol, method, max_step, max_time, max_events
):
    """Hybrid stick-slip integration; returns (t (M,), x (M, 2n)). See the module docstring."""
    from scipy.integrate import solve_ivp  # deferred: scipy.integrate is slow to import

    deadline = time.perf_counter() + max_time
    rhs = Rhs(robot, torque, deadline)
    n = robot.n
    lo, hi = _bands(rhs.P)
    coulomb = ((lo != 0.0) | (hi != 0.0)).astype(np.int64)
    t, x, force = span[0], np.array(x0, dtype=float), {}
    ts, xs = [np.array([t])], [x[None]]
    for _ in range(max_events):
        if coulomb.any():
            _stuck_set(rhs, t, x, coulomb, lo, hi, force)
        events = _events(rhs, coulomb, lo, hi)
        te = None if t_eval is None else t_eval[(t_eval > t) & (t_eval <= span[1])]
        try:
            sol = solve_ivp(
                rhs,
                (t, span[1]),
                x,
                method=method,
                t_eval=te,
                rtol=rtol,
                atol=atol,
                max_step=max_step,
                events=events or None,
            )
        except _Budget as stop:
            raise RuntimeError(
                f"fdyn: wall-time budget max_time={max_time:g} s exceeded at "
                f"t={float(stop.args[0]):.6g} s of {span[1]:g} s ({rhs.calls} "
                "evaluations); raise max_time or loosen rtol/atol"
            ) from None
        # solve_ivp returns empty lists, not arrays, when a terminal event comes before the
        # first time of t_eval
        st = np.asarray(sol.t, dtype=float)
        sy = np.asarray(sol.y, dtype=float).reshape(x.size, st.size)
        if sol.status < 0:
            where = st[-1] if st.size else t
            raise RuntimeError(f"fdyn: integration failed at t={where:.6g} s: {sol.message}")
        keep = st > t
        ts.append(st[keep])
        xs.append(sy.T[keep])
        if sol.status == 0:
            break
        hit = [k for k, e in enumerate(sol.t_events) if e.size]
        k = hit[0]
        t, x = float(sol.t_events[k][0]), sol.y_events[k][0].copy()
        if t_eval is None:
            ts.append(np.array([t]))
            xs.append(x[None])
        kind, j = events[k].kind, events[k].joint
        force = {}
        if kind == "rest":
            x[n + j] = 0.0  # came to rest: maybe stick
        else:
            force = {j: 1 if kind == "hi" else -1}  # left the friction band: break away
    else:
        raise RuntimeError(
            f"fdyn: more than max_events={max_events} stick-slip events before "
            f"t={span[1]:g} s (stopped at t={t:.6g} s); raise max_events"
        )
    return np.concatenate(ts), np.concatenate(xs)


def _event(ev: Any, direction: float, kind: str, joint: int | np.integer) -> Any:
    """``ev`` as a terminal solve_ivp event in ``direction``, tagged with its kind and joint."""
    ev.terminal, ev.direction, ev.kind, ev.joint = True, direction, kind, joint
    return ev


def _events(rhs: Rhs, coulomb, lo, hi) -> list:
    """solve_ivp event functions of a phase: slipping joints reaching rest, stuck ones breaking."""
    n, out = rhs.n, []
    for j in np.flatnonzero(coulomb):
        if rhs.stuck[j]:
            for kind, bound, direction in (("hi", hi[j], 1.0), ("lo", lo[j], -1.0)):

                def ev(t, x, j=j, bound=bound):
                    return rhs.holding(t, x)[j] - bound

                out.append(_event(ev, direction, kind, j))
        else:
            s = float(rhs.sgn[j]) or 1.0

            def ev(t, x, j=j, s=s):
                return s * x[n + j]

            out.append(_event(ev, -1.0, "rest", j))
    return out
