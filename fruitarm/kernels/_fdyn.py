"""Compiled right-hand side of the forward dynamics with stuck joints (stick-slip friction).

Imported only through :func:`fruitarm.kernels.jit`. See :mod:`fruitarm.stickslip` for the
hybrid integration that uses it.

>>> import numpy as np; from fruitarm import puma560, QREADY, kernels
>>> P, _, g = kernels.params(puma560().nofriction("all"))
>>> x, dx, r = np.concatenate([QREADY, np.zeros(6)]), np.empty(12), np.empty(6)
>>> stuck = np.array([1, 0, 0, 0, 0, 0]); sgn = np.zeros(6, dtype=np.int64)
>>> fdyn_rhs(P, x, np.zeros(6), g, stuck, sgn, dx, r), float(dx[6]), bool(dx[7] < 0)
(0, 0.0, True)
"""

from __future__ import annotations

import numpy as np

from ._dynamics import _jit, rne_core, trig
from ._mass import cholesky_solve, inertia_one
from .layout import TCM, TCP, VISC


@_jit
def fdyn_rhs(P, x, tau, g, stuck, sgn, dx, r):
    """State derivative ``dx = [qd; qdd]`` (2n,) of state ``x = [q; qd]`` (2n,) under ``tau`` (n,).

    Joint j with ``stuck[j] = 1`` is held (``qdd_j = 0``); ``r[j]`` receives the friction torque
    that holds it (N m, in the sense of ``friction``). A slipping joint's Coulomb torque is
    ``tc+`` for ``sgn[j] > 0``, ``tc-`` for ``sgn[j] < 0`` and follows the sign of qd for 0.
    Returns 0, -1 for a non-finite result, or ``-2 - j`` when the mass matrix is singular at j.
    """
    n = P.shape[0]
    q, qd = x[:n], x[n:]
    cs, ws, z = np.empty((n, 2)), np.empty((n, 9)), np.zeros(n)
    M, b = np.empty((n, n)), np.empty(n)
    trig(P, q, cs)
    rne_core(P, cs, q, qd, z, g[0], g[1], g[2], ws, b)
    for j in range(n):
        v = qd[j]
        if stuck[j]:
            c = 0.0
        elif sgn[j] > 0 or (sgn[j] == 0 and v > 0.0):
            c = P[j, TCP]
        elif sgn[j] < 0 or (sgn[j] == 0 and v < 0.0):
            c = P[j, TCM]
        else:
            c = 0.0
        b[j] = tau[j] - b[j] - P[j, VISC] * v - c
    inertia_one(P, cs, q, ws, M)
    free = np.empty(n, dtype=np.int64)
    m = 0
    for j in range(n):
        if not stuck[j]:
            free[m] = j
            m += 1
    Mf, bf = np.empty((m, m)), np.empty(m)
    for a in range(m):
        bf[a] = b[free[a]]
        for c2 in range(m):
            Mf[a, c2] = M[free[a], free[c2]]
    bad = cholesky_solve(Mf, bf, np.empty((m, m)), 1e-14) if m > 0 else -1
    if bad >= 0:
        return -2 - free[bad]
    for j in range(n):
        dx[j] = qd[j]
        dx[n + j] = 0.0
    for a in range(m):
        dx[n + free[a]] = bf[a]
    for j in range(n):
        if stuck[j]:
            s = b[j]
            for k in range(n):
                s -= M[j, k] * dx[n + k]
            r[j] = s
        else:
            r[j] = 0.0
    for v in dx:
        if not np.isfinite(v):
            return -1
    return 0
