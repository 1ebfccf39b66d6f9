"""Compiled (numba) mass matrix and forward dynamics: the composite-rigid-body inertia and
Walker & Orin's method 1, on the packed table and statuses of :mod:`._dynamics`.

Imported only through :func:`fruitarm.kernels.jit`.

>>> import numpy as np; from fruitarm import puma560, QREADY, kernels
>>> P = kernels.params(puma560())[0]
>>> M = np.empty((1, 6, 6))
>>> inertia(P, QREADY[None].copy(), M), float(M[0, 5, 5].round(4))
(0, 0.1941)
"""

from __future__ import annotations

import math

import numpy as np

from ._dynamics import (
    _first_bad3,
    _inline,
    _jit,
    finite_out,
    finite_rows,
    friction_one,
    rne_core,
    trig,
    wrench_in,
)
from .layout import ARM, CA, COM, INER, MASS, OFF, PRIS, SA, A, D


@_inline
def body_in(ct, st, ca, sa, hx, hy, hz, J00, J01, J02, J11, J12, J22):
    """The composite body's first moment ``h`` and inertia ``J`` (upper triangle) from frame
    j+1 into frame j: ``R h``, ``R J R^T`` with ``R = R_{j+1}`` (its joint's cos/sin ``ct, st``,
    twist ``ca, sa``; ``R[2, 0] = 0``). The one copy: the scalar and the lane CRBA call it."""
    R00, R01, R02 = ct, -st * ca, st * sa
    R10, R11, R12 = st, ct * ca, -ct * sa
    R21, R22 = sa, ca
    hx, hy, hz = (
        R00 * hx + R01 * hy + R02 * hz,
        R10 * hx + R11 * hy + R12 * hz,
        R21 * hy + R22 * hz,
    )
    A00, A01, A02 = (
        R00 * J00 + R01 * J01 + R02 * J02,
        R00 * J01 + R01 * J11 + R02 * J12,
        R00 * J02 + R01 * J12 + R02 * J22,
    )
    A10, A11, A12 = (
        R10 * J00 + R11 * J01 + R12 * J02,
        R10 * J01 + R11 * J11 + R12 * J12,
        R10 * J02 + R11 * J12 + R12 * J22,
    )
    A21, A22 = R21 * J11 + R22 * J12, R21 * J12 + R22 * J22
    J00, J01, J02 = (
        A00 * R00 + A01 * R01 + A02 * R02,
        A00 * R10 + A01 * R11 + A02 * R12,
        A01 * R21 + A02 * R22,
    )
    J11, J12, J22 = (
        A10 * R10 + A11 * R11 + A12 * R12,
        A11 * R21 + A12 * R22,
        A21 * R21 + A22 * R22,
    )
    return hx, hy, hz, J00, J01, J02, J11, J12, J22


@_jit
def inertia_one(P, cs, q, ws, M):
    """``M(q)`` (n, n) of one sample by the composite-rigid-body algorithm, + armature.

    Walking from the last link in, the links ``j ... n-1`` are one rigid body (mass ``mc``, first
    moment ``h`` and inertia ``J`` about the origin of frame ``j-1``, in frame ``j``). A unit
    acceleration of joint j alone (no velocity, no gravity) needs the force and moment
    ``f = z x h, n = J z`` (revolute; prismatic ``f = mc z, n = h x z``) with ``z = [0, sa, ca]``
    the joint axis in frame j; carried inward as the RNE carries ``f, n`` (eqs. 2-29, 2-30) they
    give column j of ``M`` (rows ``i <= j``, eq. 2-31), equal to ``rne(q, 0, e_j)`` without
    gravity.
    ``cs`` holds the joint cos/sin (:func:`trig`), ``ws`` (n, 9) scratch.
    """
    n = P.shape[0]
    for j in range(n):
        d = q[j] + P[j, OFF] if P[j, PRIS] != 0.0 else P[j, D]
        ws[j, 0], ws[j, 1], ws[j, 2] = P[j, A], d * P[j, SA], d * P[j, CA]  # p* (eq. 2-13)
    mc = hx = hy = hz = 0.0
    J00 = J01 = J02 = J11 = J12 = J22 = 0.0
    for j in range(n - 1, -1, -1):
        if j < n - 1:  # the body j+1 ... into frame j: h = R h, J = R J R^T
            ct, st, ca, sa = cs[j + 1, 0], cs[j + 1, 1], P[j + 1, CA], P[j + 1, SA]
            hx, hy, hz, J00, J01, J02, J11, J12, J22 = body_in(
                ct, st, ca, sa, hx, hy, hz, J00, J01, J02, J11, J12, J22
            )
        tx, ty, tz = ws[j, 0], ws[j, 1], ws[j, 2]  # about o_{j-1}: x -> x + p*
        s = 2.0 * (hx * tx + hy * ty + hz * tz) + mc * (tx * tx + ty * ty + tz * tz)
        J00 += s - 2.0 * tx * hx - mc * tx * tx
        J11 += s - 2.0 * ty * hy - mc * ty * ty
        J22 += s - 2.0 * tz * hz - mc * tz * tz
        J01 -= tx * hy + hx * ty + mc * tx * ty
        J02 -= tx * hz + hx * tz + mc * tx * tz
        J12 -= ty * hz + hy * tz + mc * ty * tz
        hx, hy, hz = hx + mc * tx, hy + mc * ty, hz + mc * tz
        m = P[j, MASS]  # link j: centre of mass at p* + r
        ux, uy, uz = tx + P[j, COM], ty + P[j, COM + 1], tz + P[j, COM + 2]
        uu = ux * ux + uy * uy + uz * uz
        J00 += P[j, INER] + m * (uu - ux * ux)
        J11 += P[j, INER + 4] + m * (uu - uy * uy)
        J22 += P[j, INER + 8] + m * (uu - uz * uz)
        J01 += P[j, INER + 1] - m * ux * uy
        J02 += P[j, INER + 2] - m * ux * uz
        J12 += P[j, INER + 5] - m * uy * uz
        hx, hy, hz = hx + m * ux, hy + m * uy, hz + m * uz
        mc += m
        zy, zz = P[j, SA], P[j, CA]
        if P[j, PRIS] != 0.0:
            fx, fy, fz = 0.0, mc * zy, mc * zz
            nx, ny, nz = hy * zz - hz * zy, -hx * zz, hx * zy
            M[j, j] = zy * fy + zz * fz + P[j, ARM]
        else:
            fx, fy, fz = zy * hz - zz * hy, zz * hx, -zy * hx
            nx, ny, nz = J01 * zy + J02 * zz, J11 * zy + J12 * zz, J12 * zy + J22 * zz
            M[j, j] = zy * ny + zz * nz + P[j, ARM]
        for i in range(j - 1, -1, -1):  # inward, as in rne_core
            ct, st, ca, sa = cs[i + 1, 0], cs[i + 1, 1], P[i + 1, CA], P[i + 1, SA]
            px, py, pz = ws[i, 0], ws[i, 1], ws[i, 2]
            fx, fy, fz, nx, ny, nz = wrench_in(ct, st, ca, sa, px, py, pz, fx, fy, fz, nx, ny, nz)
            if P[i, PRIS] != 0.0:
                v = P[i, SA] * fy + P[i, CA] * fz
            else:
                v = P[i, SA] * ny + P[i, CA] * nz
            M[i, j] = v
            M[j, i] = v


@_jit
def inertia(P, q, out):
    """Joint-space inertia (N, n, n) for q (N, n)."""
    if not finite_rows(q):
        return 1
    n = P.shape[0]
    cs, ws = np.empty((n, 2)), np.empty((n, 9))
    for i in range(out.shape[0]):
        trig(P, q[i], cs)
        inertia_one(P, cs, q[i], ws, out[i])
    return 0 if finite_out(out) else -1


@_jit
def cholesky_solve(M, b, L, rel):
    """Solve ``M x = b`` in place (b becomes x) for SPD ``M`` (n, n); L (n, n) scratch.

    Returns -1, or the first joint whose pivot is not above ``rel`` times the largest diagonal
    element (M singular there)."""
    n = M.shape[0]
    scale = 0.0
    for r in range(n):
        scale = max(scale, abs(M[r, r]))
    tiny = rel * scale if scale > 0.0 else 1e-300
    for r in range(n):
        for c in range(r + 1):
            s = M[r, c]
            for k in range(c):
                s -= L[r, k] * L[c, k]
            if r == c:
                if not s > tiny:
                    return r
                L[r, r] = math.sqrt(s)
            else:
                L[r, c] = s / L[c, c]
    for r in range(n):
        s = b[r]
        for k in range(r):
            s -= L[r, k] * b[k]
        b[r] = s / L[r, r]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for k in range(r + 1, n):
            s -= L[k, r] * b[k]
        b[r] = s / L[r, r]
    return -1


@_jit
def accel_sample(P, q, qd, tau, g, cs, ws, z, M, L, qdd):
    """qdd (n,) of one sample; -1, or the joint where ``M`` is singular."""
    n = P.shape[0]
    trig(P, q, cs)
    rne_core(P, cs, q, qd, z, g[0], g[1], g[2], ws, qdd)
    friction_one(P, qd, qdd)
    for j in range(n):
        qdd[j] = tau[j] - qdd[j]
    inertia_one(P, cs, q, ws, M)
    return cholesky_solve(M, qdd, L, 1e-14)


@_jit
def accel(P, q, qd, tau, g, out):
    """Forward dynamics qdd (N, n) = M^-1 (tau - rne(q, qd, 0)) (Walker & Orin method 1)."""
    bad = _first_bad3(q, qd, tau)
    if bad:
        return bad
    n = P.shape[0]
    cs, ws, z = np.empty((n, 2)), np.empty((n, 9)), np.zeros(n)
    M, L = np.empty((n, n)), np.empty((n, n))
    sq, sv, st = q.shape[0] > 1, qd.shape[0] > 1, tau.shape[0] > 1
    for i in range(out.shape[0]):
        bad = accel_sample(
            P,
            q[i if sq else 0],
            qd[i if sv else 0],
            tau[i if st else 0],
            g,
            cs,
            ws,
            z,
            M,
            L,
            out[i],
        )
        if bad >= 0:
            return -2 - (i * n + bad)
    return 0 if finite_out(out) else -1
