"""Compiled (numba) batch kernels that use the vector units across samples.

The scalar kernels of :mod:`._dynamics` and :mod:`._mass` run one sample after another, each
through the whole recursion: nothing for the SIMD lanes to share. Here the samples are taken in
blocks of :data:`B` (structure of arrays: every quantity of the recursion is a row of ``B``
lanes, one per sample) and every step of the recursion is a loop over the lanes, innermost and
free of branches that depend on the sample, which LLVM turns into vector instructions (AVX2 /
AVX-512 where the machine has them). The joint angles' sin/cos come from :func:`sincos`, a
vectorisable polynomial (fdlibm's kernels after a two-term reduction by pi/2, within 1 ulp of the
C library; angles above :data:`BIG` rad go to ``math.sin``/``math.cos``). No fused multiply-add
is asked for: each lane does the IEEE operations of the scalar code in the same order, so a
sample's result differs from the scalar kernel's only through the last bit of a sin/cos
(~1e-16 relative; the tests hold it to 1e-14). The last ``N mod B`` samples of a call (all of
them when ``N < B``, so one sample is the scalar code bit for bit) run the scalar code.

Parameters: ``P`` the (n, NCOL) table of :func:`fruitarm.kernels.params`; ``V`` either the same
``P`` (every sample the same robot) or an (n, NCOL, N) table, one robot per sample (the batches
over robots of :mod:`fruitarm.batch`), from which the columns a robot's lengths, masses,
inertias, motor inertia and friction are read per sample (:func:`pv`); the joint types, twists,
offsets and theta always come from ``P``; ``base`` is the index in ``V`` of the call's first
sample (a thread's chunk of a batch reads its robots in place), 0 for one robot. In the block
functions ``i0`` is the index in ``V`` of the block's first sample. Statuses as in
:mod:`._dynamics`.

Imported only through :func:`fruitarm.kernels.jit`.

>>> import numpy as np; from fruitarm import puma560, QREADY, kernels
>>> P, _, g = kernels.params(puma560())
>>> q = np.tile(QREADY, (B, 1)); z = np.zeros_like(q); tau = np.empty_like(q)
>>> rne(P, P, 0, q, z, z, g, False, tau), tau.round(3)[-1, :3]
(0, array([ 0.   , 35.809,  1.28 ]))
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numba.extending import overload

from ..friction import QD_REST
from ._dynamics import gravity_core, rne_sample, trig
from ._mass import accel_sample, inertia_one
from .layout import ARM, CA, COM, INER, MASS, OFF, PRIS, SA, TCM, TCP, THETA, VISC, A, D

B = 16  # samples per block (lanes); 16 measured best of 8, 16, 32 (AVX2 and AVX-512)
BIG = 1e5  # |angle| (rad) above which sin/cos are the C library's (the reduction's range)
_jit = njit(cache=True, nogil=True, error_model="numpy")
_inline = njit(cache=True, nogil=True, error_model="numpy", inline="always")

# fdlibm (k_sin.c, k_cos.c, e_rem_pio2.c): 2/pi, pi/2 = P1 (33 bits) + P1T, and the minimax
# polynomials of sin and cos on [-pi/4, pi/4].
INVPIO2 = 6.36619772367581382433e-01
P1, P1T = 1.57079632673412561417e00, 6.07710050650619224932e-11
S1, S2, S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
S4, S5, S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
C1, C2, C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
C4, C5, C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


def pv(V, j, c, i):  # pragma: no cover - replaced by the overload below inside numba
    """Column ``c`` of joint ``j`` for sample ``i``: ``V[j, c]`` (one robot) or ``V[j, c, i]``."""
    raise NotImplementedError


@overload(pv, inline="always")
def _pv(V, j, c, i):
    if V.ndim == 2:
        return lambda V, j, c, i: V[j, c]
    return lambda V, j, c, i: V[j, c, i]


def robot_of(P, V, i, Pi):  # pragma: no cover - replaced by the overload below inside numba
    """The (n, NCOL) table of sample ``i``: ``P`` itself, or ``Pi`` filled from ``V[:, :, i]``."""
    raise NotImplementedError


@overload(robot_of, inline="always")
def _robot_of(P, V, i, Pi):
    if V.ndim == 2:
        return lambda P, V, i, Pi: P

    def fill(P, V, i, Pi):
        for j in range(P.shape[0]):
            for c in range(P.shape[1]):
                Pi[j, c] = V[j, c, i]
            for c in (CA, SA, OFF, THETA, PRIS):
                Pi[j, c] = P[j, c]
        return Pi

    return fill


@_inline
def sincos(x, s, c):
    """``s, c = sin(x), cos(x)`` elementwise for the 1-D arrays; vectorisable (no branch, no
    call). Returns how many ``|x|`` exceed :data:`BIG` (those entries are then to be redone)."""
    big = 0
    for t in range(x.shape[0]):
        v = x[t]
        fn = math.floor(v * INVPIO2 + 0.5)  # the nearest multiple of pi/2
        r = (v - fn * P1) - fn * P1T  # v - fn P1 is exact (Sterbenz) for |fn| < 2^20
        z = r * r
        sr = r + (z * r) * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))))
        hz = 0.5 * z
        w = 1.0 - hz
        poly = z * (z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))))
        cr = w + (((1.0 - w) - hz) + poly)
        quad = np.int64(fn) & 3
        odd = quad & 1
        a = cr if odd else sr
        b = sr if odd else cr
        s[t] = (1.0 - (quad & 2)) * a  # sin: s, c, -s, -c by quadrant
        c[t] = (1.0 - ((quad + 1) & 2)) * b  # cos: c, -s, -c, s
        big += abs(v) > BIG
    return big


@_inline
def nonfinite(x):
    """How many elements of the C-contiguous array ``x`` are NaN or infinite (vectorisable)."""
    bad = 0
    for v in x.reshape(x.size):
        bad += not abs(v) <= 1.7976931348623157e308
    return bad


@_inline
def first_bad(a, b, c):
    """1, 2 or 3: the first of three arrays holding a NaN/inf; 0 when all are finite."""
    if nonfinite(a):
        return 1
    if nonfinite(b):
        return 2
    return 3 if nonfinite(c) else 0


@_inline
def angles(P, q, i0, sq, X, S, C):
    """Joint angles of the block's samples ``i0 ...`` (rows ``q[i0 + k]``, or row 0 when not
    ``sq``) into ``X`` (n, B), their sin and cos into ``S``, ``C``."""
    n = P.shape[0]
    for j in range(n):
        off, th = P[j, OFF], P[j, THETA]
        if P[j, PRIS] != 0.0:
            for k in range(B):
                X[j, k] = th
        elif sq:
            for k in range(B):
                X[j, k] = q[i0 + k, j] + off
        else:
            for k in range(B):
                X[j, k] = q[0, j] + off
    if sincos(X.reshape(n * B), S.reshape(n * B), C.reshape(n * B)):
        for j in range(n):
            for k in range(B):
                if abs(X[j, k]) > BIG:
                    S[j, k], C[j, k] = math.sin(X[j, k]), math.cos(X[j, k])


@_inline
def block(x, i0, sx, Y):
    """Rows ``x[i0 ... i0 + B)`` (or row 0 for all when not ``sx``) transposed into ``Y``
    (n, B)."""
    n = Y.shape[0]
    for j in range(n):
        if sx:
            for k in range(B):
                Y[j, k] = x[i0 + k, j]
        else:
            for k in range(B):
                Y[j, k] = x[0, j]


@_inline
def outward(P, V, i0, Q, S, C, QD, QDD, gx, gy, gz, st, ws):
    """The outward pass of :func:`fruitarm.kernels._dynamics.rne_core` for a block: each link's
    p*, F and N into ``ws`` (n, 9, B); ``st`` (9, B) scratch (w, wd, vd of the lanes)."""
    n = P.shape[0]
    for k in range(B):
        for r in range(6):
            st[r, k] = 0.0
        st[6, k], st[7, k], st[8, k] = gx, gy, gz
    for j in range(n):
        ca, sa, off = P[j, CA], P[j, SA], P[j, OFF]
        pris = P[j, PRIS] != 0.0
        for k in range(B):
            i = i0 + k
            wx, wy, wz = st[0, k], st[1, k], st[2, k]
            ax, ay, az = st[3, k], st[4, k], st[5, k]
            vx, vy, vz = st[6, k], st[7, k], st[8, k]
            ct, stj = C[j, k], S[j, k]
            d = Q[j, k] + off if pris else pv(V, j, D, i)
            px, py, pz = pv(V, j, A, i), d * sa, d * ca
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
            rx, ry, rz = pv(V, j, COM, i), pv(V, j, COM + 1, i), pv(V, j, COM + 2, i)
            cx, cy, cz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
            hx = ay * rz - az * ry + wy * cz - wz * cy + vx
            hy = az * rx - ax * rz + wz * cx - wx * cz + vy
            hz = ax * ry - ay * rx + wx * cy - wy * cx + vz
            m = pv(V, j, MASS, i)
            I0, I1, I2 = pv(V, j, INER, i), pv(V, j, INER + 1, i), pv(V, j, INER + 2, i)
            I3, I4, I5 = pv(V, j, INER + 3, i), pv(V, j, INER + 4, i), pv(V, j, INER + 5, i)
            I6, I7, I8 = pv(V, j, INER + 6, i), pv(V, j, INER + 7, i), pv(V, j, INER + 8, i)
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
def inward(P, V, i0, S, C, ws, st, T):
    """The inward pass (:func:`fruitarm.kernels._dynamics.inward`) for a block: joint torques
    into ``T`` (n, B); ``st`` (6, B) scratch (f, n of the lanes)."""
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
        for k in range(B):
            i = i0 + k
            fx, fy, fz = st[0, k], st[1, k], st[2, k]
            nx, ny, nz = st[3, k], st[4, k], st[5, k]
            px, py, pz = ws[j, 0, k], ws[j, 1, k], ws[j, 2, k]
            if not last:
                ct, stj = C[j + 1, k], S[j + 1, k]
                y = ca1 * fy - sa1 * fz
                fx, fy, fz = ct * fx - stj * y, stj * fx + ct * y, sa1 * fy + ca1 * fz
                y = ca1 * ny - sa1 * nz
                nx, ny, nz = ct * nx - stj * y, stj * nx + ct * y, sa1 * ny + ca1 * nz
                nx += py * fz - pz * fy
                ny += pz * fx - px * fz
                nz += px * fy - py * fx
            Fx, Fy, Fz = ws[j, 3, k], ws[j, 4, k], ws[j, 5, k]
            ux, uy = px + pv(V, j, COM, i), py + pv(V, j, COM + 1, i)
            uz = pz + pv(V, j, COM + 2, i)
            nx += uy * Fz - uz * Fy + ws[j, 6, k]
            ny += uz * Fx - ux * Fz + ws[j, 7, k]
            nz += ux * Fy - uy * Fx + ws[j, 8, k]
            fx, fy, fz = fx + Fx, fy + Fy, fz + Fz
            st[0, k], st[1, k], st[2, k] = fx, fy, fz
            st[3, k], st[4, k], st[5, k] = nx, ny, nz
            T[j, k] = saj * fy + caj * fz if pris else saj * ny + caj * nz


@_inline
def motor_terms(P, V, i0, QD, QDD, T):
    """Add ``armature qdd`` and the friction ``visc qd + Tc(sign qd)`` to the block's ``T``
    (Coulomb 0 at rest, ``|qd| <= QD_REST``, as the scalar kernel's ``friction``)."""
    for j in range(P.shape[0]):
        for k in range(B):
            i = i0 + k
            v = QD[j, k]
            tc = pv(V, j, TCP, i) if v > QD_REST else (pv(V, j, TCM, i) if v < -QD_REST else 0.0)
            T[j, k] += pv(V, j, ARM, i) * QDD[j, k]
            T[j, k] += pv(V, j, VISC, i) * v + tc


@_inline
def store(T, i0, out):
    """The block's ``T`` (n, B) into rows ``out[i0 ... i0 + B)``."""
    for j in range(T.shape[0]):
        for k in range(B):
            out[i0 + k, j] = T[j, k]


@_jit
def rne(P, V, base, q, qd, qdd, g, motor, out):
    """Torques (N, n) as :func:`fruitarm.kernels._dynamics.rne`, blocks of samples across the
    vector lanes; ``V`` the per-sample table or ``P`` (see the module)."""
    bad = first_bad(q, qd, qdd)
    if bad:
        return bad
    n, N = P.shape[0], out.shape[0]
    sq, sv, sa = q.shape[0] > 1, qd.shape[0] > 1, qdd.shape[0] > 1
    X, S, C = np.empty((n, B)), np.empty((n, B)), np.empty((n, B))
    QD, QDD, T = np.empty((n, B)), np.empty((n, B)), np.empty((n, B))
    st, ws = np.empty((9, B)), np.empty((n, 9, B))
    for b in range(N // B):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)  # the joint variables (a prismatic joint's d = q + offset)
        block(qd, i0, sv, QD)
        block(qdd, i0, sa, QDD)
        outward(P, V, base + i0, X, S, C, QD, QDD, g[0], g[1], g[2], st, ws)
        inward(P, V, base + i0, S, C, ws, st, T)
        if motor:
            motor_terms(P, V, base + i0, QD, QDD, T)
        store(T, i0, out)
    cs, w1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.empty(P.shape)
    for i in range(N - N % B, N):  # the rest: the scalar code
        Ps = robot_of(P, V, base + i, Pi)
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
def gravity_block(P, V, i0, Q, S, C, gx, gy, gz, st, ws):
    """The outward pass of :func:`fruitarm.kernels._dynamics.gravity_core` for a block."""
    n = P.shape[0]
    for k in range(B):
        st[6, k], st[7, k], st[8, k] = gx, gy, gz
    for j in range(n):
        ca, sa, off = P[j, CA], P[j, SA], P[j, OFF]
        pris = P[j, PRIS] != 0.0
        for k in range(B):
            i = i0 + k
            vx, vy, vz = st[6, k], st[7, k], st[8, k]
            ct, stj = C[j, k], S[j, k]
            d = Q[j, k] + off if pris else pv(V, j, D, i)
            x = ct * vx + stj * vy
            y = ct * vy - stj * vx
            vx, vy, vz = x, ca * y + sa * vz, ca * vz - sa * y
            m = pv(V, j, MASS, i)
            ws[j, 0, k], ws[j, 1, k], ws[j, 2, k] = pv(V, j, A, i), d * sa, d * ca
            ws[j, 3, k], ws[j, 4, k], ws[j, 5, k] = m * vx, m * vy, m * vz
            ws[j, 6, k] = ws[j, 7, k] = ws[j, 8, k] = 0.0
            st[6, k], st[7, k], st[8, k] = vx, vy, vz


@_jit
def gravload(P, V, base, q, g, out):
    """Gravity torques (N, n) as :func:`fruitarm.kernels._dynamics.gravload`, by blocks."""
    if nonfinite(q):
        return 1
    n, N = P.shape[0], out.shape[0]
    sq = q.shape[0] > 1
    X, S, C, T = np.empty((n, B)), np.empty((n, B)), np.empty((n, B)), np.empty((n, B))
    st, ws = np.empty((9, B)), np.empty((n, 9, B))
    for b in range(N // B):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)
        gravity_block(P, V, base + i0, X, S, C, g[0], g[1], g[2], st, ws)
        inward(P, V, base + i0, S, C, ws, st, T)
        store(T, i0, out)
    cs, w1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.empty(P.shape)
    for i in range(N - N % B, N):
        Ps = robot_of(P, V, base + i, Pi)
        qi = q[i if sq else 0]
        trig(Ps, qi, cs)
        gravity_core(Ps, cs, qi, g[0], g[1], g[2], w1, out[i])
    return -1 if nonfinite(out) else 0


@_inline
def inertia_block(P, V, i0, Q, S, C, ws, st, M):
    """``M(q)`` (n, n, B) of a block, upper triangle (rows <= columns): :func:`fruitarm.kernels.
    _mass.inertia_one` lane by lane; ``ws`` (n, 9, B) and ``st`` (16, B) scratch (the composite
    body: mass, h, J; then f, n)."""
    n = P.shape[0]
    for j in range(n):
        pris = P[j, PRIS] != 0.0
        off, sa, ca = P[j, OFF], P[j, SA], P[j, CA]
        for k in range(B):
            d = Q[j, k] + off if pris else pv(V, j, D, i0 + k)
            ws[j, 0, k], ws[j, 1, k], ws[j, 2, k] = pv(V, j, A, i0 + k), d * sa, d * ca
    for k in range(B):
        for r in range(10):
            st[r, k] = 0.0
    for j in range(n - 1, -1, -1):
        last = j == n - 1
        ca1 = P[j + 1, CA] if not last else 1.0
        sa1 = P[j + 1, SA] if not last else 0.0
        zy, zz = P[j, SA], P[j, CA]
        pris = P[j, PRIS] != 0.0
        for k in range(B):
            i = i0 + k
            mc, hx, hy, hz = st[0, k], st[1, k], st[2, k], st[3, k]
            J00, J01, J02 = st[4, k], st[5, k], st[6, k]
            J11, J12, J22 = st[7, k], st[8, k], st[9, k]
            if not last:
                ct, stj = C[j + 1, k], S[j + 1, k]
                R00, R01, R02 = ct, -stj * ca1, stj * sa1
                R10, R11, R12 = stj, ct * ca1, -ct * sa1
                R21, R22 = sa1, ca1
                hx, hy, hz = (
                    R00 * hx + R01 * hy + R02 * hz,
                    R10 * hx + R11 * hy + R12 * hz,
                    R21 * hy + R22 * hz,
                )
                A00 = R00 * J00 + R01 * J01 + R02 * J02
                A01 = R00 * J01 + R01 * J11 + R02 * J12
                A02 = R00 * J02 + R01 * J12 + R02 * J22
                A10 = R10 * J00 + R11 * J01 + R12 * J02
                A11 = R10 * J01 + R11 * J11 + R12 * J12
                A12 = R10 * J02 + R11 * J12 + R12 * J22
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
            tx, ty, tz = ws[j, 0, k], ws[j, 1, k], ws[j, 2, k]
            s = 2.0 * (hx * tx + hy * ty + hz * tz) + mc * (tx * tx + ty * ty + tz * tz)
            J00 += s - 2.0 * tx * hx - mc * tx * tx
            J11 += s - 2.0 * ty * hy - mc * ty * ty
            J22 += s - 2.0 * tz * hz - mc * tz * tz
            J01 -= tx * hy + hx * ty + mc * tx * ty
            J02 -= tx * hz + hx * tz + mc * tx * tz
            J12 -= ty * hz + hy * tz + mc * ty * tz
            hx, hy, hz = hx + mc * tx, hy + mc * ty, hz + mc * tz
            m = pv(V, j, MASS, i)
            ux, uy = tx + pv(V, j, COM, i), ty + pv(V, j, COM + 1, i)
            uz = tz + pv(V, j, COM + 2, i)
            uu = ux * ux + uy * uy + uz * uz
            J00 += pv(V, j, INER, i) + m * (uu - ux * ux)
            J11 += pv(V, j, INER + 4, i) + m * (uu - uy * uy)
            J22 += pv(V, j, INER + 8, i) + m * (uu - uz * uz)
            J01 += pv(V, j, INER + 1, i) - m * ux * uy
            J02 += pv(V, j, INER + 2, i) - m * ux * uz
            J12 += pv(V, j, INER + 5, i) - m * uy * uz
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
            M[j, j, k] = v + pv(V, j, ARM, i)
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
                y = ca * fy - sa * fz
                fx, fy, fz = ct * fx - stj * y, stj * fx + ct * y, sa * fy + ca * fz
                y = ca * ny - sa * nz
                nx, ny, nz = ct * nx - stj * y, stj * nx + ct * y, sa * ny + ca * nz
                px, py, pz = ws[r, 0, k], ws[r, 1, k], ws[r, 2, k]
                nx += py * fz - pz * fy
                ny += pz * fx - px * fz
                nz += px * fy - py * fx
                v = zyr * fy + zzr * fz if prisr else zyr * ny + zzr * nz
                M[r, j, k] = v  # the upper triangle only (one store: the lanes vectorise)
                st[10, k], st[11, k], st[12, k] = fx, fy, fz
                st[13, k], st[14, k], st[15, k] = nx, ny, nz


@_jit
def inertia(P, V, base, q, out):
    """Joint-space inertia (N, n, n) as :func:`fruitarm.kernels._mass.inertia`, by blocks."""
    if nonfinite(q):
        return 1
    n, N = P.shape[0], out.shape[0]
    sq = q.shape[0] > 1
    X, S, C = np.empty((n, B)), np.empty((n, B)), np.empty((n, B))
    st, ws, M = np.empty((16, B)), np.empty((n, 9, B)), np.empty((n, n, B))
    for b in range(N // B):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)
        inertia_block(P, V, base + i0, X, S, C, ws, st, M)
        for r in range(n):
            for c in range(n):
                rr, cc = min(r, c), max(r, c)
                for k in range(B):
                    out[i0 + k, r, c] = M[rr, cc, k]
    cs, w1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.empty(P.shape)
    for i in range(N - N % B, N):
        Ps = robot_of(P, V, base + i, Pi)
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
def accel(P, V, base, q, qd, tau, g, out):
    """Forward dynamics (N, n) as :func:`fruitarm.kernels._mass.accel`, by blocks; a block with
    a singular mass matrix is redone by the scalar code, which names the sample and joint."""
    bad = first_bad(q, qd, tau)
    if bad:
        return bad
    n, N = P.shape[0], out.shape[0]
    sq, sv, st_ = q.shape[0] > 1, qd.shape[0] > 1, tau.shape[0] > 1
    X, S, C = np.empty((n, B)), np.empty((n, B)), np.empty((n, B))
    QD, Z, T, U = np.empty((n, B)), np.zeros((n, B)), np.empty((n, B)), np.empty((n, B))
    st, ws = np.empty((16, B)), np.empty((n, 9, B))
    M, L, Ld = np.empty((n, n, B)), np.empty((n, n, B)), np.empty((n, B))
    acc, scale = np.empty(B), np.empty(B)
    cs, w1, z1, Pi = np.empty((n, 2)), np.empty((n, 9)), np.zeros(n), np.empty(P.shape)
    M1, L1 = np.empty((n, n)), np.empty((n, n))
    for b in range(N // B):
        i0 = b * B
        angles(P, q, i0, sq, X, S, C)
        block(q, i0, sq, X)
        block(qd, i0, sv, QD)
        block(tau, i0, st_, U)
        outward(P, V, base + i0, X, S, C, QD, Z, g[0], g[1], g[2], st, ws)
        inward(P, V, base + i0, S, C, ws, st, T)
        motor_terms(P, V, base + i0, QD, Z, T)
        for j in range(n):
            for k in range(B):
                T[j, k] = U[j, k] - T[j, k]
        inertia_block(P, V, base + i0, X, S, C, ws, st, M)
        if cholesky_block(M, T, L, Ld, acc, 1e-14, scale) == 0:
            store(T, i0, out)
            continue
        for i in range(i0, i0 + B):  # a pivot too small: the scalar code decides and names it
            Ps = robot_of(P, V, base + i, Pi)
            j = accel_sample(
                Ps, q[i if sq else 0], qd[i if sv else 0], tau[i if st_ else 0], g,
                cs, w1, z1, M1, L1, out[i],
            )  # fmt: skip
            if j >= 0:
                return -2 - (i * n + j)
    for i in range(N - N % B, N):
        Ps = robot_of(P, V, base + i, Pi)
        j = accel_sample(
            Ps, q[i if sq else 0], qd[i if sv else 0], tau[i if st_ else 0], g,
            cs, w1, z1, M1, L1, out[i],
        )  # fmt: skip
        if j >= 0:
            return -2 - (i * n + j)
    return -1 if nonfinite(out) else 0
