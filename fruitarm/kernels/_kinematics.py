"""Compiled (numba) forward kinematics, Jacobian and the numerical-ikine LM loop.

Imported only through :func:`fruitarm.kernels.jit`. ``P`` is the packed table of
:func:`fruitarm.kernels.params`, ``BT`` (2, 4, 4) the base and tool transforms. Statuses as in
:mod:`fruitarm.kernels._dynamics`. Link transform (eq. 2-2):
``A = [[ct, -st ca, st sa, a ct], [st, ct ca, -ct sa, a st], [0, sa, ca, d], [0, 0, 0, 1]]``.

>>> import numpy as np; from fruitarm import puma560, kernels
>>> P, BT, _ = kernels.params(puma560())
>>> T = np.empty((1, 4, 4))
>>> q = np.array([[1.0694, 0.0637, -0.9054, 0, 0.8417, -1.0694]])
>>> fkine(P, BT, q, T), T[0, :3, 3].round(4)
(0, array([0.5, 0.6, 0.3]))
"""

from __future__ import annotations

import math

import numpy as np

from ._dynamics import _jit, finite_out, finite_rows, trig
from ._mass import cholesky_solve
from .layout import CA, OFF, PRIS, SA, A, D


@_jit
def times_link(P, j, ct, st, q, T, out):
    """``out = T A_j`` (4, 4) for joint j with cos/sin ``ct, st`` of its angle."""
    ca, sa, a = P[j, CA], P[j, SA], P[j, A]
    d = q[j] + P[j, OFF] if P[j, PRIS] != 0.0 else P[j, D]
    for r in range(4):
        t0, t1, t2 = T[r, 0], T[r, 1], T[r, 2]
        out[r, 0] = t0 * ct + t1 * st
        out[r, 1] = -t0 * st * ca + t1 * ct * ca + t2 * sa
        out[r, 2] = t0 * st * sa - t1 * ct * sa + t2 * ca
        out[r, 3] = t0 * a * ct + t1 * a * st + t2 * d + T[r, 3]


@_jit
def matmul4(X, Y, out):
    """``out = X Y`` for 4x4 matrices (out must not alias X or Y)."""
    for r in range(4):
        for c in range(4):
            out[r, c] = (
                X[r, 0] * Y[0, c] + X[r, 1] * Y[1, c] + X[r, 2] * Y[2, c] + X[r, 3] * Y[3, c]
            )


@_jit
def frames_one(P, BT, q, cs, F):
    """Frames ``0T_j`` (n+1, 4, 4) of one sample: base, then each link, the last with the tool.

    Returns nothing; F[n] includes the tool, F[0 .. n-1] do not."""
    n = P.shape[0]
    trig(P, q, cs)
    F[0] = BT[0]
    for j in range(n - 1):
        times_link(P, j, cs[j, 0], cs[j, 1], q, F[j], F[j + 1])
    T = np.empty((4, 4))
    times_link(P, n - 1, cs[n - 1, 0], cs[n - 1, 1], q, F[n - 1], T)
    matmul4(T, BT[1], F[n])


@_jit
def fkine_all(P, BT, q, out):
    """Frames (N, n+1, 4, 4) for q (N, n)."""
    if not finite_rows(q):
        return 1
    cs = np.empty((P.shape[0], 2))
    for i in range(out.shape[0]):
        frames_one(P, BT, q[i], cs, out[i])
    return 0 if finite_out(out) else -1


@_jit
def fkine_one(P, BT, q, cs, T, U, out):
    """Tool pose ``out`` (4, 4) of one sample q (n,); cs (n, 2), T, U (4, 4) scratch."""
    trig(P, q, cs)
    T[:] = BT[0]
    for j in range(P.shape[0]):
        times_link(P, j, cs[j, 0], cs[j, 1], q, T, U)
        T[:] = U
    matmul4(T, BT[1], out)


@_jit
def fkine(P, BT, q, out):
    """Tool poses (N, 4, 4) for q (N, n)."""
    if not finite_rows(q):
        return 1
    cs = np.empty((P.shape[0], 2))
    T, U = np.empty((4, 4)), np.empty((4, 4))
    for i in range(out.shape[0]):
        fkine_one(P, BT, q[i], cs, T, U, out[i])
    return 0 if finite_out(out) else -1


@_jit
def jacobian_one(P, F, J):
    """Geometric Jacobian (6, n), rows ``[v; w]``, from the frames F (n+1, 4, 4) of a sample."""
    n = P.shape[0]
    ex, ey, ez = F[n, 0, 3], F[n, 1, 3], F[n, 2, 3]
    for j in range(n):
        zx, zy, zz = F[j, 0, 2], F[j, 1, 2], F[j, 2, 2]
        if P[j, PRIS] != 0.0:
            J[0, j], J[1, j], J[2, j] = zx, zy, zz
            J[3, j] = J[4, j] = J[5, j] = 0.0
        else:
            dx, dy, dz = ex - F[j, 0, 3], ey - F[j, 1, 3], ez - F[j, 2, 3]
            J[0, j], J[1, j], J[2, j] = zy * dz - zz * dy, zz * dx - zx * dz, zx * dy - zy * dx
            J[3, j], J[4, j], J[5, j] = zx, zy, zz


@_jit
def jacob0(P, BT, q, out):
    """Jacobians (N, 6, n) for q (N, n)."""
    if not finite_rows(q):
        return 1
    n = P.shape[0]
    cs, F = np.empty((n, 2)), np.empty((n + 1, 4, 4))
    for i in range(out.shape[0]):
        frames_one(P, BT, q[i], cs, F)
        jacobian_one(P, F, out[i])
    return 0 if finite_out(out) else -1


@_jit
def pose_jacobian(P, BT, q, T, J):
    """Tool pose T (4, 4) and Jacobian J (6, n) of one joint vector q (n,) in one pass."""
    n = P.shape[0]
    F = np.empty((n + 1, 4, 4))
    frames_one(P, BT, q, np.empty((n, 2)), F)
    T[:] = F[n]
    jacobian_one(P, F, J)


@_jit
def pose_error(Tt, T, W, e):
    """Masked pose error ``W [p* - p; log(R* R^T)]`` (6,) of one pose (see ik.pose_error)."""
    R = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            R[r, c] = Tt[r, 0] * T[c, 0] + Tt[r, 1] * T[c, 1] + Tt[r, 2] * T[c, 2]
    wx, wy, wz = 0.5 * (R[2, 1] - R[1, 2]), 0.5 * (R[0, 2] - R[2, 0]), 0.5 * (R[1, 0] - R[0, 1])
    s = math.sqrt(wx * wx + wy * wy + wz * wz)
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    theta = math.atan2(s, c)
    if c < -0.9:  # axis from (R + R^T)/2 - c I = (1 - c) a a^T
        best, k = -np.inf, 0
        for i in range(3):
            if R[i, i] - c > best:
                best, k = R[i, i] - c, i
        col = np.empty(3)
        for i in range(3):
            col[i] = 0.5 * (R[i, k] + R[k, i]) - (c if i == k else 0.0)
        nrm = math.sqrt(col[0] ** 2 + col[1] ** 2 + col[2] ** 2)
        sign = 1.0 if col[0] * wx + col[1] * wy + col[2] * wz >= 0.0 else -1.0
        rx, ry, rz = (
            sign * theta * col[0] / nrm,
            sign * theta * col[1] / nrm,
            sign * theta * col[2] / nrm,
        )
    else:
        f = theta / s if s > 1e-300 else 1.0
        rx, ry, rz = wx * f, wy * f, wz * f
    for i in range(3):
        e[i] = W[i] * (Tt[i, 3] - T[i, 3])
    e[3], e[4], e[5] = W[3] * rx, W[4] * ry, W[5] * rz


@_jit
def _norm(e):
    s = 0.0
    for v in e:
        s += v * v
    return math.sqrt(s)


@_jit
def ik_solve(P, BT, Tt, q, W, tol, ilimit, lam, lam_max, lo, hi, info):
    """Levenberg-Marquardt for one pose (see fruitarm.ik.ikine); q (n,) updated in place.

    info (3,) receives residual, damping, iterations; returns 1 converged, 0 not."""
    n = P.shape[0]
    T, J, Jn = np.empty((4, 4)), np.empty((6, n)), np.empty((6, n))
    e, en = np.empty(6), np.empty(6)
    qn, x = np.empty(n), np.empty(n)
    H, L = np.empty((n, n)), np.empty((n, n))
    pose_jacobian(P, BT, q, T, J)
    pose_error(Tt, T, W, e)
    E = _norm(e)
    it = 0
    while it < ilimit:
        if E <= tol:
            break
        for r in range(6):
            for c in range(n):
                J[r, c] *= W[r]
        stalled = False
        while True:  # damping up until a step helps
            for r in range(n):
                x[r] = 0.0
                for k in range(6):
                    x[r] += J[k, r] * e[k]
                for c in range(n):
                    s = 0.0
                    for k in range(6):
                        s += J[k, r] * J[k, c]
                    H[r, c] = s + (lam if r == c else 0.0)
            En = np.inf
            if cholesky_solve(H, x, L, 0.0) < 0:
                for r in range(n):
                    qn[r] = min(max(q[r] + x[r], lo[r]), hi[r])
                pose_jacobian(P, BT, qn, T, Jn)
                pose_error(Tt, T, W, en)
                En = _norm(en)
            if En < E:
                break
            lam *= 2.0
            if lam > lam_max:
                stalled = True
                break
        if stalled:
            break
        q[:] = qn
        e[:] = en
        J[:] = Jn
        E = En
        lam *= 0.5
        it += 1
    info[0], info[1], info[2] = E, lam, it
    return 1 if E <= tol else 0
