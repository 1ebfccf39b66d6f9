"""The pick cycle of :mod:`.cycle` with the closed-form joint angles of :mod:`.reach` in place
of the numerical ``ikine`` along the straight lines: the same :class:`~.cycle.PickCycle` (the
reach module's docstring and ``tests/test_designer_cycle.py``: the warm-started ikine converges
to that solution), about 20 times faster - what the designer app needs to redraw in < 0.5 s.

For an arm with Puma offsets (no closed form) or a path leaving the workspace it falls back to
:func:`~.cycle.pick_cycle`.

>>> import numpy as np
>>> from fruitarm.designer import design_arm, load_fruits
>>> d = design_arm(load_fruits("citrus"))
>>> c0, c1 = d.pick_cycle(), pick_cycle_closed(d.robot, d.points(), d.names)
>>> bool(np.allclose(c0.q_ik, c1.q_ik, atol=1e-6) and np.allclose(c0.tau, c1.tau, atol=1e-5))
True
"""
from __future__ import annotations

import numpy as np

from ..dynamics import gravload, rne
from ..thesis import thesis_pause, thesis_time
from ..trajectory import ctraj, jtraj, transl
from .arm import QREADY3
from .cycle import PickCycle, pick_cycle
from .reach import reach_angles


def _line(robot, q0, p, n: int) -> np.ndarray:
    """Closed-form joint angles along ``ctraj(fkine(q0), transl(p), n)`` (n, 3) rad."""
    T = ctraj(robot.fkine(q0), transl(*np.asarray(p, dtype=float)), n, s="linear")
    r = reach_angles(robot, T[:, :3, 3])
    if not np.all(r.reachable):
        raise ValueError("the straight line leaves the workspace")
    return r.q


def pick_cycle_closed(robot, points, names=None, *, t=None, pause=None,
                      qready=QREADY3) -> PickCycle:
    """:func:`~.cycle.pick_cycle` (same arguments, same result) with closed-form ikine paths.

    points (F, 3) m world frame; t (M,) s one leg (default the thesis's); pause s.
    """
    t = thesis_time() if t is None else np.asarray(t, dtype=float)
    P = np.atleast_2d(np.asarray(points, dtype=float))
    names = tuple(names) if names is not None else tuple(f"fruit {i + 1}" for i in range(len(P)))
    pause = thesis_pause() if pause is None else float(pause)
    qready = np.asarray(qready, dtype=float)
    try:
        p_ready = robot.fkine(qready)[:3, 3]
        ik = [(go, _line(robot, go[-1], p_ready, t.size))
              for go in (_line(robot, qready, p, t.size) for p in P)]
    except ValueError:                  # offsets (no closed form) or an unreachable line
        return pick_cycle(robot, P, names, t=t, pause=pause, qready=qready)
    if len(names) != len(P) or not (np.isfinite(pause) and pause >= 0) or t.size < 2:
        return pick_cycle(robot, P, names, t=t, pause=pause, qready=qready)  # its errors
    dt = float(t[1] - t[0])
    n_p = int(round(pause / dt))
    seg_t = np.concatenate([t, t[-1] + dt * np.arange(1, n_p + 1), t[-1] + dt * (n_p + 1) + t])
    period = seg_t[-1] + dt
    F, M = len(P), t.size
    qr = np.array([go[-1] for go, _ in ik])
    q0 = np.broadcast_to(qready, qr.shape)
    go_q, go_qd, go_qdd = (x.reshape(M, F, 3).transpose(1, 0, 2)
                           for x in jtraj(q0.ravel(), qr.ravel(), t))
    tau_go = rne(robot, go_q.reshape(-1, 3), go_qd.reshape(-1, 3), go_qdd.reshape(-1, 3))
    tau_go = tau_go.reshape(F, M, 3)
    # the return leg is the approach reversed in time: q(T - t), -qd(T - t), qdd(T - t)
    back_q, back_qd, back_qdd = go_q[:, ::-1], -go_qd[:, ::-1], go_qdd[:, ::-1]
    tau_back = rne(robot, back_q.reshape(-1, 3), back_qd.reshape(-1, 3),
                   back_qdd.reshape(-1, 3)).reshape(F, M, 3)
    hold_tau = gravload(robot, qr)
    parts = {k: [] for k in ("t", "q", "qd", "qdd", "tau", "q_ik", "fruit", "phase")}
    for i in range(F):
        hold = np.tile(qr[i], (n_p, 1))
        zero = np.zeros_like(hold)
        parts["q"].append(np.concatenate([go_q[i], hold, back_q[i]]))
        parts["qd"].append(np.concatenate([go_qd[i], zero, back_qd[i]]))
        parts["qdd"].append(np.concatenate([go_qdd[i], zero, back_qdd[i]]))
        hold_t = np.tile(hold_tau[i], (n_p, 1))
        parts["tau"].append(np.concatenate([tau_go[i], hold_t, tau_back[i]]))
        parts["q_ik"].append(np.concatenate([ik[i][0], hold, ik[i][1]]))
        parts["t"].append(i * period + seg_t)
        parts["fruit"].append(np.full(seg_t.size, i))
        parts["phase"].append(np.repeat([0, 1, 2], [M, n_p, M]))
    cat = {k: np.concatenate(v) for k, v in parts.items()}
    return PickCycle(qreach=qr, names=names, **cat)
