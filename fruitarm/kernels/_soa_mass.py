"""The mass matrix and forward dynamics across the lanes: :func:`inertia` (the composite-rigid-
body algorithm) and :func:`accel` (bias torques by :mod:`._soa_rne`, then Cholesky) of a batch
(see :mod:`._soa`; the scalar code they follow lane by lane is :mod:`._mass`).

Imported only through :func:`fruitarm.kernels.jit`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._dynamics import trig, wrench_in
from ._lanes import (
    ALL,
    HALVES,
    NONE,
    THIRDS,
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
from ._mass import accel_sample, body_in, inertia_one
from ._soa_rne import blocks, inward, outward, scratch
from .layout import ARM, CA, COM, INER, MASS, OFF, PRIS, SA, A, D

__all__ = ["accel", "cholesky_block", "inertia", "inertia_block"]

_jit = njit(cache=True, nogil=True, error_model="numpy")
_inline = njit(cache=True, nogil=True, error_model="numpy", inline="always")


@_inline
def inertia_block(P, V, L, W, i0, Q, S, C, ws, st, M, first, then):
    """``M(q)`` (n, n, B) of a block, upper triangle (rows <= columns): :func:`fruitarm.kernels.
    _mass.inertia_one` lane by lane; ``ws`` (n, 9, B) and ``st`` (16, B) scratch (the composite
    body: mass, h, J; then f, n); ``S``, ``C`` (n + 1, B) as :func:`._soa_rne.scratch` makes
    them. ``first``, ``then``: the lines of each joint's body columns its first (outward) and
    second (inward) loops prefetch (:func:`._lanes.ahead`)."""
    n = P.shape[0]
    for j in range(n):
        pris = P[j, PRIS] != 0.0
        off, sa, ca = P[j, OFF], P[j, SA], P[j, CA]
        ahead(V, i0, j, first)
        ahead(L, i0, j, ALL)
        for k in range(B):
            dq, dd = Q[j, k] + off, pv(L, j, D, i0, k)  # both read: a select, not a branch
            d = dq if pris else dd
            ws[j, 0, k], ws[j, 1, k], ws[j, 2, k] = pv(L, j, A, i0, k), d * sa, d * ca
    for k in range(B):
        for r in range(10):
            st[r, k] = 0.0
    for j in range(n - 1, -1, -1):
        last = j == n - 1
        ca1 = P[j + 1, CA] if not last else 1.0
        sa1 = P[j + 1, SA] if not last else 0.0
        zy, zz = P[j, SA], P[j, CA]
        ahead(V, i0, j, then)
        ahead(W, i0, j, ALL)
        pris = P[j, PRIS] != 0.0
        for k in range(B):
            mc, hx, hy, hz = st[0, k], st[1, k], st[2, k], st[3, k]
            J00, J01, J02 = st[4, k], st[5, k], st[6, k]
            J11, J12, J22 = st[7, k], st[8, k], st[9, k]
            # the body j+1 ... into frame j; at the last link it is empty (zeros) and row n
            # of S, C is (0, 1): exact zeros, no branch in the lane loop
            ct, stj = C[j + 1, k], S[j + 1, k]
            hx, hy, hz, J00, J01, J02, J11, J12, J22 = body_in(
                ct, stj, ca1, sa1, hx, hy, hz, J00, J01, J02, J11, J12, J22
            )
            tx, ty, tz = ws[j, 0, k], ws[j, 1, k], ws[j, 2, k]
            s = 2.0 * (hx * tx + hy * ty + hz * tz) + mc * (tx * tx + ty * ty + tz * tz)
            J00 += s - 2.0 * tx * hx - mc * tx * tx
            J11 += s - 2.0 * ty * hy - mc * ty * ty
            J22 += s - 2.0 * tz * hz - mc * tz * tz
            J01 -= tx * hy + hx * ty + mc * tx * ty
            J02 -= tx * hz + hx * tz + mc * tx * tz
            J12 -= ty * hz + hy * tz + mc * ty * tz
            hx, hy, hz = hx + mc * tx, hy + mc * ty, hz + mc * tz
            m = pv(V, j, MASS, i0, k)
            ux, uy = tx + pv(V, j, COM, i0, k), ty + pv(V, j, COM + 1, i0, k)
            uz = tz + pv(V, j, COM + 2, i0, k)
            uu = ux * ux + uy * uy + uz * uz
            J00 += pv(V, j, INER, i0, k) + m * (uu - ux * ux)
            J11 += pv(V, j, INER + 4, i0, k) + m * (uu - uy * uy)
            J22 += pv(V, j, INER + 8, i0, k) + m * (uu - uz * uz)
            J01 += pv(V, j, INER + 1, i0, k) - m * ux * uy
            J02 += pv(V, j, INER + 2, i0, k) - m * ux * uz
            J12 += pv(V, j, INER + 5, i0, k) - m * uy * uz
            hx, hy, hz = hx + m * ux, hy + m * uy, hz + m * uz
            mc += m
            if pris:
                fx, fy, fz = 0.0, mc * zy, mc * zz
                nx, ny, nz = hy * zz - hz * zy, -hx * zz, hx * zy
                v = zy * fy + zz * fz
            else:
                fx, fy, fz = zy * hz - zz * hy, zz * hx, -zy * hx
                nx, ny, nz = J01 * zy + J02 * zz, J11 * zy + J12 * zz, J12 * zy + J22 * zz
                v = zy * ny + zz * nz
            M[j, j, k] = v + pv(W, j, ARM, i0, k)
            st[0, k], st[1, k], st[2, k], st[3, k] = mc, hx, hy, hz
            st[4, k], st[5, k], st[6, k] = J00, J01, J02
            st[7, k], st[8, k], st[9, k] = J11, J12, J22
            st[10, k], st[11, k], st[12, k] = fx, fy, fz
            st[13, k], st[14, k], st[15, k] = nx, ny, nz
        for r in range(j - 1, -1, -1):  # inward, as in rne_core
            ca, sa = P[r + 1, CA], P[r + 1, SA]
            prisr = P[r, PRIS] != 0.0
            zyr, zzr = P[r, SA], P[r, CA]
            for k in range(B):
                fx, fy, fz = st[10, k], st[11, k], st[12, k]
                nx, ny, nz = st[13, k], st[14, k], st[15, k]
                ct, stj = C[r + 1, k], S[r + 1, k]
                px, py, pz = ws[r, 0, k], ws[r, 1, k], ws[r, 2, k]
                fx, fy, fz, nx, ny, nz = wrench_in(
                    ct, stj, ca, sa, px, py, pz, fx, fy, fz, nx, ny, nz
                )
                v = zyr * fy + zzr * fz if prisr else zyr * ny + zzr * nz
                M[r, j, k] = v  # the upper triangle only (one store: the lanes vectorise)
                st[10, k], st[11, k], st[12, k] = fx, fy, fz
                st[13, k], st[14, k], st[15, k] = nx, ny, nz


@_jit
def inertia(P, V, L, W, base, q, out):
    """Joint-space inertia (N, n, n) as :func:`fruitarm.kernels._mass.inertia`, by blocks."""
    if nonfinite(q):
        return 1
    n, N = P.shape[0], out.shape[0]
    sq = q.shape[0] > 1
    nb, m = blocks(n, N)
    X, S, C = scratch(m)
    st, ws, M = lanes2(16), lanes3(m, 9), lanes3(m, m)
    for b in range(nb):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)
        inertia_block(P, V, L, W, base + i0, X, S, C, ws, st, M, HALVES[0], HALVES[1])
        for r in range(n):
            for c in range(n):
                rr, cc = min(r, c), max(r, c)
                for k in range(B):
                    out[i0 + k, r, c] = M[rr, cc, k]
    cs, w1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.empty(P.shape)
    for i in range(nb * B, N):
        Ps = robot_of(P, V, L, W, base + i, Pi)
        qi = q[i if sq else 0]
        trig(Ps, qi, cs)
        inertia_one(Ps, cs, qi, w1, out[i])
    return -1 if nonfinite(out) else 0


@_inline
def cholesky_block(M, T, L, Ld, acc, rel, scale):
    """Solve ``M x = T`` lane by lane (T becomes x) as :func:`fruitarm.kernels._mass.
    cholesky_solve`, from the upper triangle of ``M`` (n, n, B); ``L`` (n, n, B), ``Ld`` (n, B)
    (its diagonal), ``acc`` and ``scale`` (B,) scratch: every lane loop writes one array and reads
    others, so that it vectorises. Returns how many pivots were not above ``rel`` times their
    lane's largest diagonal element (0: every lane solved)."""
    n = M.shape[0]
    for k in range(B):
        scale[k] = 0.0
    for r in range(n):
        for k in range(B):
            scale[k] = max(scale[k], abs(M[r, r, k]))
    for k in range(B):
        scale[k] = rel * scale[k] if scale[k] > 0.0 else 1e-300
    bad = 0
    for r in range(n):
        for c in range(r + 1):
            for k in range(B):
                acc[k] = M[c, r, k]
            for m in range(c):
                for k in range(B):
                    acc[k] -= L[r, m, k] * L[c, m, k]
            if r == c:
                for k in range(B):
                    ok = acc[k] > scale[k]
                    bad += not ok
                    Ld[r, k] = math.sqrt(acc[k] if ok else 1.0)
                for k in range(B):
                    L[r, r, k] = Ld[r, k]
            else:
                for k in range(B):
                    L[r, c, k] = acc[k] / Ld[c, k]
    for r in range(n):
        for k in range(B):
            acc[k] = T[r, k]
        for m in range(r):
            for k in range(B):
                acc[k] -= L[r, m, k] * T[m, k]
        for k in range(B):
            T[r, k] = acc[k] / Ld[r, k]
    for r in range(n - 1, -1, -1):
        for k in range(B):
            acc[k] = T[r, k]
        for m in range(r + 1, n):
            for k in range(B):
                acc[k] -= L[m, r, k] * T[m, k]
        for k in range(B):
            T[r, k] = acc[k] / Ld[r, k]
    return bad


@_jit
def accel(P, V, L, W, base, q, qd, tau, g, out):
    """Forward dynamics (N, n) as :func:`fruitarm.kernels._mass.accel`, by blocks; a block with
    a singular mass matrix is redone by the scalar code, which names the sample and joint."""
    bad = first_bad(q, qd, tau)
    if bad:
        return bad
    n, N = P.shape[0], out.shape[0]
    sq, sv, st_ = q.shape[0] > 1, qd.shape[0] > 1, tau.shape[0] > 1
    nb, m = blocks(n, N)
    X, S, C = scratch(m)
    QD, Z, T, U = lanes2(m), lanes2(m), lanes2(m), lanes2(m)
    for j in range(m):
        for k in range(B):
            Z[j, k] = 0.0
    st, ws = lanes2(16), lanes3(m, 9)
    M, Lc, Ld, w = lanes3(m, m), lanes3(m, m), lanes2(m), lanes2(2)
    acc, scale = w[0], w[1]
    one = (  # cs, w1, z1, M1, L1, Pi of the scalar code
        np.empty((n, 2)), np.empty((n, 9)), np.zeros(n),
        np.empty((n, n)), np.empty((n, n)), np.empty(P.shape),
    )  # fmt: skip
    for b in range(nb):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)
        block(qd, i0, sv, QD)
        block(tau, i0, st_, U)
        outward(P, V, L, base + i0, X, S, C, QD, Z, g[0], g[1], g[2], st, ws, THIRDS[0])
        inward(P, V, W, base + i0, S, C, ws, st, T, QD, Z, True, THIRDS[1])  # Z: no armature
        for j in range(n):
            for k in range(B):
                T[j, k] = U[j, k] - T[j, k]
        inertia_block(P, V, L, W, base + i0, X, S, C, ws, st, M, NONE, THIRDS[2])
        if cholesky_block(M, T, Lc, Ld, acc, 1e-14, scale) == 0:
            store(T, i0, out)
            continue
        # a pivot too small: the scalar code decides and names it
        bad = scalar_accel(P, V, L, W, base, i0, i0 + B, q, qd, tau, g, one, out)
        if bad:
            return bad
    bad = scalar_accel(P, V, L, W, base, nb * B, N, q, qd, tau, g, one, out)
    if bad:
        return bad
    return -1 if nonfinite(out) else 0


@_inline
def scalar_accel(P, V, L, W, base, lo, hi, q, qd, tau, g, scratch, out):
    """Samples ``lo ... hi`` of a batch by the scalar code (:func:`._mass.accel_sample`; a
    block with a singular mass matrix and the last ``N mod B``): 0, or the status naming the
    first sample and joint that moves no mass. ``scratch``: its (cs, w1, z1, M1, L1, Pi)."""
    cs, w1, z1, M1, L1, Pi = scratch
    n = P.shape[0]
    sq, sv, st_ = q.shape[0] > 1, qd.shape[0] > 1, tau.shape[0] > 1
    for i in range(lo, hi):
        Ps = robot_of(P, V, L, W, base + i, Pi)
        j = accel_sample(
            Ps, q[i if sq else 0], qd[i if sv else 0], tau[i if st_ else 0], g,
            cs, w1, z1, M1, L1, out[i],
        )  # fmt: skip
        if j >= 0:
            return -2 - (i * n + j)
    return 0
