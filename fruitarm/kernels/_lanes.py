"""The lanes of the batch kernels (:mod:`._soa`): blocks of :data:`B` samples as rows of ``B``
lanes, the per-sample parameter reads (:func:`pv`, :func:`robot_of`), the vectorisable
:func:`sincos`, the NaN counts and the moves between (N, n) rows and (n, B) blocks.

>>> import numpy as np
>>> x = np.linspace(-3, 3, B); s, c = np.empty(B), np.empty(B)
>>> sincos(x, s, c), bool(np.allclose(s, np.sin(x)) and np.allclose(c, np.cos(x)))
(0, True)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numba.extending import overload

from ._dynamics import nonfinite
from ._stack import stack, stack3
from .layout import ARM, CA, INER, OFF, PRIS, SA, TCM, TCP, THETA, VISC

__all__ = [
    "angles",
    "B",
    "BIG",
    "block",
    "first_bad",
    "lanes2",
    "lanes3",
    "NMAX",
    "nonfinite",
    "pv",
    "robot_of",
    "sincos",
    "store",
]

B = 16  # samples per block (lanes); 16 measured best of 8, 16, 32 (AVX2 and AVX-512)
NMAX = 16  # joints up to which a batch runs in lanes (the scratch, on the stack: ~0.1 MB)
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


@_inline
def lanes2(rows):
    """A (rows, B) float64 scratch array of the lanes: as :func:`lanes3`."""
    return stack(rows, B)


@_inline
def lanes3(rows, cols):
    """A (rows, cols, B) float64 scratch array of the lanes, uninitialised, on the stack of the
    kernel that calls it (:func:`._stack.stack`: call it once, outside any loop). On the stack
    because LLVM then knows it from every other array, so the lane loops vectorise."""
    return stack3(rows, cols, B)


def pv(V, j, c, i):  # pragma: no cover - replaced by the overload below inside numba
    """Column ``c`` of joint ``j`` for sample ``i``: ``V[j, c]`` (one robot, or a column every
    robot of a batch shares) or ``V[j, c, i]``."""
    raise NotImplementedError


@overload(pv, inline="always")
def _pv(V, j, c, i):
    if V.ndim == 2:
        return lambda V, j, c, i: V[j, c]
    # an unsigned sample index: no wrap-around test of a negative index, so a lane loop reads
    # V[j, c, i0 ... i0 + B) as one vector instead of gathering it lane by lane
    return lambda V, j, c, i: V[j, c, np.uint64(i)]


def robot_of(P, V, W, i, Pi):  # pragma: no cover - replaced by the overload below inside numba
    """The (n, NCOL) table of sample ``i`` as the lanes read it: ``P`` itself, or ``Pi`` filled
    from ``V[:, :, i]`` (the structure from ``P``; the inertia's upper triangle mirrored; the
    armature and friction from ``W``, which is ``P`` or ``V``)."""
    raise NotImplementedError


@overload(robot_of, inline="always")
def _robot_of(P, V, W, i, Pi):
    if V.ndim == 2:
        return lambda P, V, W, i, Pi: P
    own = W.ndim == 3

    def fill(P, V, W, i, Pi):
        for j in range(P.shape[0]):
            for c in range(P.shape[1]):
                Pi[j, c] = V[j, c, i]
            for c in (CA, SA, OFF, THETA, PRIS):
                Pi[j, c] = P[j, c]
            for c, u in ((INER + 3, INER + 1), (INER + 6, INER + 2), (INER + 7, INER + 5)):
                Pi[j, c] = Pi[j, u]
            if not own:
                for c in (ARM, VISC, TCP, TCM):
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
    ``sq``) into ``X`` (n, B), their sin and cos into the first n rows of ``S``, ``C``."""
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
    big = 0
    for j in range(n):
        big += sincos(X[j], S[j], C[j])
    if big:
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
def store(T, i0, out):
    """The block's ``T`` (n, B) into rows ``out[i0 ... i0 + B)``."""
    for j in range(T.shape[0]):
        for k in range(B):
            out[i0 + k, j] = T[j, k]
