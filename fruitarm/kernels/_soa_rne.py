"""The Newton-Euler recursion across the lanes: :func:`rne` and :func:`gravload` of a batch (see
:mod:`._soa`; the scalar recursion they follow lane by lane is :mod:`._dynamics`).

Imported only through :func:`fruitarm.kernels.jit`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..friction import QD_REST
from ._dynamics import gravity_core, rne_sample, trig, wrench_in
from ._lanes import (
    ALL,
    GRAVITY_HALVES,
    HALVES,
    NMAX,
    B,
    ahead,
    angles,
    block,
    first_bad,
    lanes2,
    lanes3,
    nonfinite,
    pv,
    robot_of,
    store,
)
from .layout import ARM, CA, COM, INER, MASS, OFF, PRIS, SA, TCM, TCP, VISC, A, D

__all__ = ["blocks", "gravload", "gravity_block", "inward", "outward", "rne", "scratch"]

_jit = njit(cache=True, nogil=True, error_model="numpy")
_inline = njit(cache=True, nogil=True, error_model="numpy", inline="always")


@_inline
def blocks(n, N):
    """``(nb, m)``: how many blocks of :data:`B` samples of an n-joint robot run in lanes (the
    rest, ``N - nb B``, by the scalar code: none for n > :data:`NMAX`), and the joint count
    their scratch is sized for."""
    return (N // B, n) if n <= NMAX else (0, 1)


@_inline
def scratch(m):
    """``X, S, C`` of a block of an m-joint robot: the joint variables (m, B) and their sin and
    cos (m + 1, B), whose row m, (0, 1), stands for the rotation after the last link."""
    X, S, C = lanes2(m), lanes2(m + 1), lanes2(m + 1)
    for k in range(B):
        S[m, k], C[m, k] = 0.0, 1.0
    return X, S, C


@_inline
def outward(P, V, L, i0, Q, S, C, QD, QDD, gx, gy, gz, st, ws, lines):
    """The outward pass of :func:`fruitarm.kernels._dynamics.rne_core` for a block: each link's
    p*, F and N into ``ws`` (n, 9, B); ``st`` (9, B) scratch (w, wd, vd of the lanes); ``lines``
    the lines of each joint's body columns it prefetches (:func:`._lanes.ahead`)."""
    n = P.shape[0]
    for k in range(B):
        for r in range(6):
            st[r, k] = 0.0
        st[6, k], st[7, k], st[8, k] = gx, gy, gz
    for j in range(n):
        ca, sa, off = P[j, CA], P[j, SA], P[j, OFF]
        pris = P[j, PRIS] != 0.0
        ahead(V, i0, j, lines)
        ahead(L, i0, j, ALL)
        for k in range(B):
            wx, wy, wz = st[0, k], st[1, k], st[2, k]
            ax, ay, az = st[3, k], st[4, k], st[5, k]
            vx, vy, vz = st[6, k], st[7, k], st[8, k]
            ct, stj = C[j, k], S[j, k]
            dq, dd = Q[j, k] + off, pv(L, j, D, i0, k)  # both read: a select, not a branch
            d = dq if pris else dd
            px, py, pz = pv(L, j, A, i0, k), d * sa, d * ca
            qdj, qddj = QD[j, k], QDD[j, k]
            if pris:
                bx, by, bz = ax, ay, az
                wzz = wz
            else:
                bx, by, bz = ax + wy * qdj, ay - wx * qdj, az + qddj
                wzz = wz + qdj
            x = ct * wx + stj * wy
            y = ct * wy - stj * wx
            wx, wy, wz = x, ca * y + sa * wzz, ca * wzz - sa * y
            x = ct * bx + stj * by
            y = ct * by - stj * bx
            ax, ay, az = x, ca * y + sa * bz, ca * bz - sa * y
            x = ct * vx + stj * vy
            y = ct * vy - stj * vx
            vx, vy, vz = x, ca * y + sa * vz, ca * vz - sa * y
            if pris:
                vy += qddj * sa + 2.0 * (-wx * qdj * ca)
                vz += qddj * ca + 2.0 * (wx * qdj * sa)
                vx += 2.0 * (wy * qdj * ca - wz * qdj * sa)
            cx, cy, cz = wy * pz - wz * py, wz * px - wx * pz, wx * py - wy * px
            vx += ay * pz - az * py + wy * cz - wz * cy
            vy += az * px - ax * pz + wz * cx - wx * cz
            vz += ax * py - ay * px + wx * cy - wy * cx
            rx, ry, rz = pv(V, j, COM, i0, k), pv(V, j, COM + 1, i0, k), pv(V, j, COM + 2, i0, k)
            cx, cy, cz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
            hx = ay * rz - az * ry + wy * cz - wz * cy + vx
            hy = az * rx - ax * rz + wz * cx - wx * cz + vy
            hz = ax * ry - ay * rx + wx * cy - wy * cx + vz
            m = pv(V, j, MASS, i0, k)
            I0, I1, I2 = (
                pv(V, j, INER, i0, k),
                pv(V, j, INER + 1, i0, k),
                pv(V, j, INER + 2, i0, k),
            )
            I3, I4, I5 = (
                I1,
                pv(V, j, INER + 4, i0, k),
                pv(V, j, INER + 5, i0, k),
            )  # the upper triangle
            I6, I7, I8 = I2, I5, pv(V, j, INER + 8, i0, k)
            iwx = I0 * wx + I1 * wy + I2 * wz
            iwy = I3 * wx + I4 * wy + I5 * wz
            iwz = I6 * wx + I7 * wy + I8 * wz
            ws[j, 0, k], ws[j, 1, k], ws[j, 2, k] = px, py, pz
            ws[j, 3, k], ws[j, 4, k], ws[j, 5, k] = m * hx, m * hy, m * hz
            ws[j, 6, k] = I0 * ax + I1 * ay + I2 * az + wy * iwz - wz * iwy
            ws[j, 7, k] = I3 * ax + I4 * ay + I5 * az + wz * iwx - wx * iwz
            ws[j, 8, k] = I6 * ax + I7 * ay + I8 * az + wx * iwy - wy * iwx
            st[0, k], st[1, k], st[2, k] = wx, wy, wz
            st[3, k], st[4, k], st[5, k] = ax, ay, az
            st[6, k], st[7, k], st[8, k] = vx, vy, vz


@_inline
def inward(P, V, W, i0, S, C, ws, st, T, QD, QDD, motor, lines):
    """The inward pass (:func:`fruitarm.kernels._dynamics.inward`) for a block: joint torques
    into ``T`` (n, B); ``st`` (6, B) scratch (f, n of the lanes); ``S``, ``C`` (n + 1, B) with
    row n (0, 1) (see :func:`scratch`).

    With ``motor`` each torque gets ``armature QDD`` and the friction ``visc QD + Tc(sign QD)``
    (Coulomb 0 at rest, ``|qd| <= QD_REST``), added as the scalar ``rne_sample`` and
    ``friction_one`` add them. They are in this loop, not one of their own: a loop that small is
    unrolled over its 16 lanes first and then runs a joint at a time. ``lines``: as
    :func:`outward`'s."""
    n = P.shape[0]
    for k in range(B):
        for r in range(6):
            st[r, k] = 0.0
    for j in range(n - 1, -1, -1):
        last = j == n - 1
        ca1 = P[j + 1, CA] if not last else 1.0
        sa1 = P[j + 1, SA] if not last else 0.0
        pris = P[j, PRIS] != 0.0
        saj, caj = P[j, SA], P[j, CA]
        ahead(V, i0, j, lines)
        ahead(W, i0, j, ALL)
        for k in range(B):
            fx, fy, fz = st[0, k], st[1, k], st[2, k]
            nx, ny, nz = st[3, k], st[4, k], st[5, k]
            px, py, pz = ws[j, 0, k], ws[j, 1, k], ws[j, 2, k]
            # link j+1's f, n into frame j; at the last link f = n = 0 and row n of S, C is
            # (0, 1), so the step adds exact zeros there: no branch in the lane loop
            ct, stj = C[j + 1, k], S[j + 1, k]
            fx, fy, fz, nx, ny, nz = wrench_in(
                ct, stj, ca1, sa1, px, py, pz, fx, fy, fz, nx, ny, nz
            )
            Fx, Fy, Fz = ws[j, 3, k], ws[j, 4, k], ws[j, 5, k]
            ux, uy = px + pv(V, j, COM, i0, k), py + pv(V, j, COM + 1, i0, k)
            uz = pz + pv(V, j, COM + 2, i0, k)
            nx += uy * Fz - uz * Fy + ws[j, 6, k]
            ny += uz * Fx - ux * Fz + ws[j, 7, k]
            nz += ux * Fy - uy * Fx + ws[j, 8, k]
            fx, fy, fz = fx + Fx, fy + Fy, fz + Fz
            st[0, k], st[1, k], st[2, k] = fx, fy, fz
            st[3, k], st[4, k], st[5, k] = nx, ny, nz
            t = saj * fy + caj * fz if pris else saj * ny + caj * nz
            v, tp, tm = QD[j, k], pv(W, j, TCP, i0, k), pv(W, j, TCM, i0, k)  # all read: selects
            tc = tp if v > QD_REST else (tm if v < -QD_REST else 0.0)
            u = t + pv(W, j, ARM, i0, k) * QDD[j, k]
            u = u + (pv(W, j, VISC, i0, k) * v + tc)
            T[j, k] = u if motor else t


@_jit
def rne(P, V, L, W, base, q, qd, qdd, g, motor, out):
    """Torques (N, n) as :func:`fruitarm.kernels._dynamics.rne`, blocks of samples across the
    vector lanes; ``V`` the per-sample table or ``P`` (see the module)."""
    bad = first_bad(q, qd, qdd)
    if bad:
        return bad
    n, N = P.shape[0], out.shape[0]
    sq, sv, sa = q.shape[0] > 1, qd.shape[0] > 1, qdd.shape[0] > 1
    nb, m = blocks(n, N)
    X, S, C = scratch(m)
    QD, QDD, T = lanes2(m), lanes2(m), lanes2(m)
    st, ws = lanes2(9), lanes3(m, 9)
    for b in range(nb):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)  # the joint variables (a prismatic joint's d = q + offset)
        block(qd, i0, sv, QD)
        block(qdd, i0, sa, QDD)
        outward(P, V, L, base + i0, X, S, C, QD, QDD, g[0], g[1], g[2], st, ws, HALVES[0])
        inward(P, V, W, base + i0, S, C, ws, st, T, QD, QDD, motor, HALVES[1])
        store(T, i0, out)
    cs, w1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.empty(P.shape)
    for i in range(nb * B, N):  # the rest: the scalar code
        Ps = robot_of(P, V, L, W, base + i, Pi)
        rne_sample(
            Ps,
            q[i if sq else 0],
            qd[i if sv else 0],
            qdd[i if sa else 0],
            g,
            motor,
            cs,
            w1,
            out[i],
        )
    return -1 if nonfinite(out) else 0


@_inline
def gravity_block(P, V, L, i0, Q, S, C, gx, gy, gz, st, ws, lines):
    """The outward pass of :func:`fruitarm.kernels._dynamics.gravity_core` for a block; ``lines``
    as :func:`outward`'s."""
    n = P.shape[0]
    for k in range(B):
        st[6, k], st[7, k], st[8, k] = gx, gy, gz
    for j in range(n):
        ca, sa, off = P[j, CA], P[j, SA], P[j, OFF]
        pris = P[j, PRIS] != 0.0
        ahead(V, i0, j, lines)
        ahead(L, i0, j, ALL)
        for k in range(B):
            vx, vy, vz = st[6, k], st[7, k], st[8, k]
            ct, stj = C[j, k], S[j, k]
            dq, dd = Q[j, k] + off, pv(L, j, D, i0, k)  # both read: a select, not a branch
            d = dq if pris else dd
            x = ct * vx + stj * vy
            y = ct * vy - stj * vx
            vx, vy, vz = x, ca * y + sa * vz, ca * vz - sa * y
            m = pv(V, j, MASS, i0, k)
            ws[j, 0, k], ws[j, 1, k], ws[j, 2, k] = pv(L, j, A, i0, k), d * sa, d * ca
            ws[j, 3, k], ws[j, 4, k], ws[j, 5, k] = m * vx, m * vy, m * vz
            ws[j, 6, k] = ws[j, 7, k] = ws[j, 8, k] = 0.0
            st[6, k], st[7, k], st[8, k] = vx, vy, vz


@_jit
def gravload(P, V, L, W, base, q, g, out):
    """Gravity torques (N, n) as :func:`fruitarm.kernels._dynamics.gravload`, by blocks."""
    if nonfinite(q):
        return 1
    n, N = P.shape[0], out.shape[0]
    sq = q.shape[0] > 1
    nb, m = blocks(n, N)
    X, S, C = scratch(m)
    T, st, ws = lanes2(m), lanes2(9), lanes3(m, 9)
    for b in range(nb):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)
        gravity_block(P, V, L, base + i0, X, S, C, g[0], g[1], g[2], st, ws, GRAVITY_HALVES[0])
        # no motor terms: P's
        inward(P, V, P, base + i0, S, C, ws, st, T, X, X, False, GRAVITY_HALVES[1])
        store(T, i0, out)
    cs, w1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.empty(P.shape)
    for i in range(nb * B, N):
        Ps = robot_of(P, V, L, W, base + i, Pi)
        qi = q[i if sq else 0]
        trig(Ps, qi, cs)
        gravity_core(Ps, cs, qi, g[0], g[1], g[2], w1, out[i])
    return -1 if nonfinite(out) else 0
