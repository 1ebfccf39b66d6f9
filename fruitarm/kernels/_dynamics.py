"""Compiled (numba) Newton-Euler kernels: the one implementation of the dynamics at every N.

Imported only through :func:`fruitarm.kernels.jit` (numba takes ~0.3 s to import). Every kernel
takes the packed parameter table ``P`` (n, NCOL) of :func:`fruitarm.kernels.params`, input rows
``(1 or N, n)`` (a single row broadcasts), writes into a preallocated output and returns a status:
``0`` ok; ``k > 0`` input argument ``k - 1`` holds a NaN/inf (checked for every sample before
anything is computed); ``-1`` the result overflowed; ``-2 - (i n + j)`` (accel) the mass matrix of
sample ``i`` is singular at joint ``j``. Each sample is computed by the same scalar code whether it
is alone or inside a batch, so a sample's result does not depend on N. The mass matrix and the
forward dynamics are in :mod:`._mass`, the per-call entry points of one sample in :mod:`._one`.

The recursion (:func:`rne_core`) is the Toolbox's ``rne_dh`` (Luh, Walker & Paul 1980; thesis
eqs. 2-12 ... 2-31), written with the thesis's symbols: for link ``j`` with
``R = {}^{j-1}R_j`` (eq. 2-16), ``p* = [a, d sin(alpha), d cos(alpha)]`` and ``r`` its centre of
mass in frame ``j``, the outward pass propagates ``w, wd, vd`` (2-12 ... 2-15, prismatic
2-18 ... 2-21) and forms ``F = m vhat`` (2-22, 2-23) and ``N = I wd + w x I w`` (2-24); the
inward pass accumulates ``f`` and ``n`` (2-29, 2-30) and projects on the joint axis (2-31). The
motor inertia and friction are added by :func:`fruitarm.dynamics.rne`.

>>> import numpy as np; from fruitarm import puma560, QREADY, kernels
>>> P, _, g = kernels.params(puma560())
>>> tau = np.empty((1, 6)); z = np.zeros((1, 6))
>>> rne(P, QREADY[None].copy(), z, z, g, False, tau), tau.round(3)[0, :3]
(0, array([ 0.   , 35.809,  1.28 ]))
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..friction import QD_REST
from .layout import ARM, CA, COM, INER, MASS, OFF, PRIS, SA, TCM, TCP, THETA, VISC, A, D

_jit = njit(cache=True, nogil=True, error_model="numpy")
_inline = njit(cache=True, nogil=True, error_model="numpy", inline="always")


@_jit
def finite_rows(x):
    """True when every element of the 2-D array ``x`` is finite."""
    for i in range(x.shape[0]):
        for j in range(x.shape[1]):
            if not math.isfinite(x[i, j]):
                return False
    return True


@_inline
def nonfinite(x):
    """How many elements of the C-contiguous array ``x`` are NaN or infinite (vectorisable)."""
    bad = 0
    flat = x.reshape(x.size)
    for t in range(flat.shape[0]):  # by index, not iterator: a unit stride, so vectors
        bad += not abs(flat[t]) <= 1.7976931348623157e308
    return bad


@_jit
def finite_out(x):
    """True when every element of the C-contiguous array ``x`` (any shape) is finite."""
    return nonfinite(x) == 0


@_jit
def _first_bad3(a, b, c):
    """1, 2 or 3: the first of three row arrays holding a NaN/inf; 0 when all are finite."""
    if not finite_rows(a):
        return 1
    if not finite_rows(b):
        return 2
    return 0 if finite_rows(c) else 3


@_inline
def trig(P, q, cs):
    """cos/sin of every joint angle of one sample ``q`` (n,) into ``cs`` (n, 2)."""
    for j in range(P.shape[0]):
        th = P[j, THETA] if P[j, PRIS] != 0.0 else q[j] + P[j, OFF]
        cs[j, 0] = math.cos(th)
        cs[j, 1] = math.sin(th)


@_inline
def rne_core(P, cs, q, qd, qdd, gx, gy, gz, ws, tau):
    """Rigid-link torques ``tau`` (n,) of one sample; ``(gx, gy, gz)`` the base acceleration.

    ``ws`` (n, 9) scratch: p* (eq. 2-13), F (2-23) and N (2-24) of each link.
    """
    n = P.shape[0]
    wx = wy = wz = 0.0
    ax = ay = az = 0.0
    vx, vy, vz = gx, gy, gz
    for j in range(n):
        ct, st, ca, sa = cs[j, 0], cs[j, 1], P[j, CA], P[j, SA]
        pris = P[j, PRIS] != 0.0
        d = q[j] + P[j, OFF] if pris else P[j, D]
        px, py, pz = P[j, A], d * sa, d * ca
        qdj, qddj = qd[j], qdd[j]
        if pris:  # eqs. 2-18 ... 2-21
            bx, by, bz = ax, ay, az
            wzz = wz
        else:  # eqs. 2-12 ... 2-15
            bx, by, bz = ax + wy * qdj, ay - wx * qdj, az + qddj
            wzz = wz + qdj
        # R^T applied to w, wd and vd (eq. 2-17)
        x = ct * wx + st * wy
        y = ct * wy - st * wx
        wx, wy, wz = x, ca * y + sa * wzz, ca * wzz - sa * y
        x = ct * bx + st * by
        y = ct * by - st * bx
        ax, ay, az = x, ca * y + sa * bz, ca * bz - sa * y
        x = ct * vx + st * vy
        y = ct * vy - st * vx
        vx, vy, vz = x, ca * y + sa * vz, ca * vz - sa * y
        if pris:  # qdd z + 2 w x (qd z), z = R^T z0
            vy += qddj * sa + 2.0 * (-wx * qdj * ca)
            vz += qddj * ca + 2.0 * (wx * qdj * sa)
            vx += 2.0 * (wy * qdj * ca - wz * qdj * sa)
        # + wd x p* + w x (w x p*)
        cx, cy, cz = wy * pz - wz * py, wz * px - wx * pz, wx * py - wy * px
        vx += ay * pz - az * py + wy * cz - wz * cy
        vy += az * px - ax * pz + wz * cx - wx * cz
        vz += ax * py - ay * px + wx * cy - wy * cx
        rx, ry, rz = P[j, COM], P[j, COM + 1], P[j, COM + 2]
        cx, cy, cz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
        hx = ay * rz - az * ry + wy * cz - wz * cy + vx  # eq. 2-22
        hy = az * rx - ax * rz + wz * cx - wx * cz + vy
        hz = ax * ry - ay * rx + wx * cy - wy * cx + vz
        m = P[j, MASS]
        I0, I1, I2, I3, I4, I5, I6, I7, I8 = (
            P[j, INER],
            P[j, INER + 1],
            P[j, INER + 2],
            P[j, INER + 3],
            P[j, INER + 4],
            P[j, INER + 5],
            P[j, INER + 6],
            P[j, INER + 7],
            P[j, INER + 8],
        )
        iwx = I0 * wx + I1 * wy + I2 * wz
        iwy = I3 * wx + I4 * wy + I5 * wz
        iwz = I6 * wx + I7 * wy + I8 * wz
        ws[j, 0], ws[j, 1], ws[j, 2] = px, py, pz
        ws[j, 3], ws[j, 4], ws[j, 5] = m * hx, m * hy, m * hz  # eq. 2-23
        ws[j, 6] = I0 * ax + I1 * ay + I2 * az + wy * iwz - wz * iwy  # eq. 2-24
        ws[j, 7] = I3 * ax + I4 * ay + I5 * az + wz * iwx - wx * iwz
        ws[j, 8] = I6 * ax + I7 * ay + I8 * az + wx * iwy - wy * iwx
    inward(P, cs, ws, tau)


@_inline
def wrench_in(ct, st, ca, sa, px, py, pz, fx, fy, fz, nx, ny, nz):
    """One inward step (eqs. 2-29, 2-30, no link wrench yet): the force ``f`` and moment ``n``
    that link j+1 exerts, from frame j+1 into frame j (``R_{j+1}`` by its joint's cos/sin ``ct,
    st`` and twist ``ca, sa``), the moment taken about ``o_j`` (``+ p* x f``, ``p*`` of link j).
    The one copy of this step: the scalar and the lane recursions (rne, CRBA) all call it."""
    y = ca * fy - sa * fz
    fx, fy, fz = ct * fx - st * y, st * fx + ct * y, sa * fy + ca * fz
    y = ca * ny - sa * nz
    nx, ny, nz = ct * nx - st * y, st * nx + ct * y, sa * ny + ca * nz
    nx += py * fz - pz * fy
    ny += pz * fx - px * fz
    nz += px * fy - py * fx
    return fx, fy, fz, nx, ny, nz


@_inline
def inward(P, cs, ws, tau):
    """The inward pass (eqs. 2-29 ... 2-31): joint torques ``tau`` (n,) from each link's ``p*``,
    ``F`` and ``N`` in ``ws`` (n, 9) (columns 0-2, 3-5, 6-8) and the joint cos/sin ``cs``."""
    n = P.shape[0]
    fx = fy = fz = 0.0
    nx = ny = nz = 0.0
    for j in range(n - 1, -1, -1):  # eqs. 2-29 ... 2-31
        px, py, pz = ws[j, 0], ws[j, 1], ws[j, 2]
        if j < n - 1:  # R_{j+1} f, R_{j+1} n
            ct, st, ca, sa = cs[j + 1, 0], cs[j + 1, 1], P[j + 1, CA], P[j + 1, SA]
            fx, fy, fz, nx, ny, nz = wrench_in(ct, st, ca, sa, px, py, pz, fx, fy, fz, nx, ny, nz)
        Fx, Fy, Fz = ws[j, 3], ws[j, 4], ws[j, 5]
        ux, uy, uz = px + P[j, COM], py + P[j, COM + 1], pz + P[j, COM + 2]
        nx += uy * Fz - uz * Fy + ws[j, 6]
        ny += uz * Fx - ux * Fz + ws[j, 7]
        nz += ux * Fy - uy * Fx + ws[j, 8]
        fx, fy, fz = fx + Fx, fy + Fy, fz + Fz
        if P[j, PRIS] != 0.0:
            tau[j] = P[j, SA] * fy + P[j, CA] * fz
        else:
            tau[j] = P[j, SA] * ny + P[j, CA] * nz


@_inline
def gravity_core(P, cs, q, gx, gy, gz, ws, tau):
    """Gravity torques ``tau`` (n,) of one sample: :func:`rne_core` at ``qd = qdd = 0``, the terms
    that are zero there left out (``w = wd = 0``: every link accelerates as its frame's origin,
    ``vd_j = R^T vd_{j-1}``, and ``N_j = 0``). ``ws`` (n, 9) scratch."""
    n = P.shape[0]
    vx, vy, vz = gx, gy, gz
    for j in range(n):
        ct, st, ca, sa = cs[j, 0], cs[j, 1], P[j, CA], P[j, SA]
        d = q[j] + P[j, OFF] if P[j, PRIS] != 0.0 else P[j, D]
        x = ct * vx + st * vy
        y = ct * vy - st * vx
        vx, vy, vz = x, ca * y + sa * vz, ca * vz - sa * y
        m = P[j, MASS]
        ws[j, 0], ws[j, 1], ws[j, 2] = P[j, A], d * sa, d * ca
        ws[j, 3], ws[j, 4], ws[j, 5] = m * vx, m * vy, m * vz
        ws[j, 6] = ws[j, 7] = ws[j, 8] = 0.0
    inward(P, cs, ws, tau)


@_jit
def gravload(P, q, g, out):
    """Gravity torques (N, n) for q (N, n): :func:`gravity_core` of every sample."""
    if not finite_rows(q):
        return 1
    n = P.shape[0]
    cs, ws = np.empty((n, 2)), np.empty((n, 9))
    for i in range(out.shape[0]):
        trig(P, q[i], cs)
        gravity_core(P, cs, q[i], g[0], g[1], g[2], ws, out[i])
    return 0 if finite_out(out) else -1


@_inline
def friction_one(P, qd, tau):
    """Add the motor terms' friction of one sample: ``visc qd + Tc(sign qd)`` (see params), no
    Coulomb term at rest, ``|qd| <= QD_REST`` (fruitarm.friction)."""
    for j in range(P.shape[0]):
        v = qd[j]
        tc = P[j, TCP] if v > QD_REST else (P[j, TCM] if v < -QD_REST else 0.0)
        tau[j] += P[j, VISC] * v + tc


@_jit
def friction(P, qd, out):
    """Joint friction torques for qd (N, n) -> out (N, n)."""
    if not finite_rows(qd):
        return 1
    for i in range(qd.shape[0]):
        out[i, :] = 0.0
        friction_one(P, qd[i], out[i])
    return 0


@_inline
def rne_sample(P, q, qd, qdd, g, motor, cs, ws, tau):
    """Torques ``tau`` (n,) of one sample: rigid RNE, plus ``armature qdd`` and friction when
    ``motor``; ``cs`` (n, 2), ``ws`` (n, 9) scratch."""
    trig(P, q, cs)
    rne_core(P, cs, q, qd, qdd, g[0], g[1], g[2], ws, tau)
    if motor:
        for j in range(P.shape[0]):
            tau[j] += P[j, ARM] * qdd[j]
        friction_one(P, qd, tau)


@_jit
def rne(P, q, qd, qdd, g, motor, out):
    """Torques (N, n): :func:`rne_sample` of every sample.

    ``g`` (3,) is the base acceleration (minus gravity, base frame).
    """
    bad = _first_bad3(q, qd, qdd)
    if bad:
        return bad
    n = P.shape[0]
    cs = np.empty((n, 2))
    ws = np.empty((n, 9))
    sq, sv, sa = q.shape[0] > 1, qd.shape[0] > 1, qdd.shape[0] > 1
    for i in range(out.shape[0]):
        rne_sample(
            P, q[i if sq else 0], qd[i if sv else 0], qdd[i if sa else 0], g, motor, cs, ws, out[i]
        )
    return 0 if finite_out(out) else -1


@_jit
def coriolis(P, q, qd, out):
    """Velocity matrix C (N, n, n): rne at unit rates e_i and e_i + e_j, as the Toolbox."""
    bad = 0 if finite_rows(q) else 1
    if bad or not finite_rows(qd):
        return bad or 2
    n = P.shape[0]
    K = n + n * (n - 1) // 2
    U = np.zeros((K, n))
    pairs = np.empty((K, 2), dtype=np.int64)
    k = 0
    for i in range(n):
        U[k, i] = 1.0
        pairs[k] = i, i
        k += 1
    for i in range(n):
        for j in range(i + 1, n):
            U[k, i] = U[k, j] = 1.0
            pairs[k] = i, j
            k += 1
    cs, ws, z = np.empty((n, 2)), np.empty((n, 9)), np.zeros(n)
    h = np.empty((K, n))
    sq, sv = q.shape[0] > 1, qd.shape[0] > 1
    for s in range(out.shape[0]):
        qi, v = q[s if sq else 0], qd[s if sv else 0]
        trig(P, qi, cs)
        for k in range(K):
            rne_core(P, cs, qi, U[k], z, 0.0, 0.0, 0.0, ws, h[k])
        C = out[s]
        for r in range(n):  # h(e_i): coefficient of qd_i^2
            for i in range(n):
                C[r, i] = h[i, r] * v[i]
        for k in range(n, K):
            i, j = pairs[k, 0], pairs[k, 1]
            for r in range(n):
                cij = h[k, r] - h[i, r] - h[j, r]  # coefficient of qd_i qd_j
                C[r, i] += 0.5 * cij * v[j]
                C[r, j] += 0.5 * cij * v[i]
    return 0 if finite_out(out) else -1
