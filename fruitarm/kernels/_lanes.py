"""The lanes of the batch kernels (:mod:`._soa`): blocks of :data:`B` samples as rows of ``B``
lanes, the per-sample parameter reads (:func:`pv`, :func:`robot_of`, :func:`ahead`), the
vectorisable :func:`sincos`, the NaN counts and the moves between (N, n) rows and (n, B)
blocks.

>>> import numpy as np
>>> x = np.linspace(-3, 3, B); s, c = np.empty(B), np.empty(B)
>>> sincos(x, s, c), bool(np.allclose(s, np.sin(x)) and np.allclose(c, np.cos(x)))
(0, True)
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit
from numba.core import cgutils, types
from numba.core.errors import TypingError
from numba.extending import intrinsic, overload

from ._dynamics import nonfinite
from ._stack import stack, stack3
from .layout import BLOCK, BODY, COM, DIAGONAL, LANE, LENGTHS, MIRROR, MOTOR, OFF, PRIS, THETA

__all__ = [
    "ahead",
    "ALL",
    "angles",
    "B",
    "BIG",
    "block",
    "first_bad",
    "GRAVITY_HALVES",
    "HALVES",
    "lanes2",
    "lanes3",
    "NMAX",
    "NONE",
    "nonfinite",
    "pv",
    "robot_of",
    "sincos",
    "span",
    "store",
    "THIRDS",
]

B = BLOCK  # samples per block (lanes)
NMAX = 16  # joints up to which a batch runs in lanes (the scratch, on the stack: ~0.1 MB)
LINE = 8  # float64 per 64-byte cache line: one prefetch each
AHEAD = 2  # blocks ahead that :func:`ahead` prefetches (1 and 2 alike; 4: 1.55x at 100,000)
EVERY = 1 << 20  # no cap on a piece's lines (:func:`span`)
ALL = (0, 1, EVERY)  # every line of a joint's columns (:func:`ahead`)
NONE = (0, 1, 0)  # no line

#: A joint's body lines (:data:`.layout.BODY`: 20, or 14 in a table of :data:`.layout.DIAGONAL`
#: columns) in the pieces the passes of a kernel prefetch (:func:`span`): rne's outward and
#: inward passes; accel's outward, inward and mass-matrix passes; gravload's two passes, which
#: read the mass and centre of mass only (the first 8 lines).
HALVES = tuple((i, 2, EVERY) for i in range(2))
THIRDS = tuple((i, 3, EVERY) for i in range(3))
GRAVITY_HALVES = tuple((i, 2, (BODY.index(COM + 2) + 1) * BLOCK // LINE) for i in range(2))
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


def pv(V, j, c, i0, k):  # pragma: no cover - replaced by the overload below inside numba
    """Column ``c`` of joint ``j`` for lane ``k`` of the block that holds sample ``i0``:
    ``V[j, c]`` (one robot, or a column every robot of a batch shares)
    or, in a lane table (:func:`.layout.lanes`), ``V[i0 // B, j, LANE[c], k]``."""
    raise NotImplementedError


@overload(pv, inline="always")
def _pv(V, j, c, i0, k):
    if V.ndim == 2:
        return lambda V, j, c, i0, k: V[j, c]

    _c_contiguous(V)
    # the block's robots are one piece of memory, lane k's at k: a lane loop reads them as one
    # vector, and a batch reads its robots as one stream
    return lambda V, j, c, i0, k: _read(V, i0, j, LANE[c], k, LANE[c] < DIAGONAL)


def _c_contiguous(V):
    """TypingError unless the lane table's type is C-contiguous: :func:`_read` and
    :func:`_prefetch` work its addresses out from its shape alone."""
    if V.layout != "C":
        raise TypingError(f"a lane table must be C-contiguous, got {V}")


def _at(builder, ary, b, j, column):
    """LLVM IR of the flat index of block ``b``, joint ``j``, column ``column``, lane 0 of the
    C-contiguous lane table ``ary`` (nb, n, K, B)."""
    nj, K = cgutils.unpack_tuple(builder, ary.shape, 4)[1:3]
    row = builder.add(builder.mul(builder.add(builder.mul(b, nj), j), K), column)
    return builder.mul(row, ir.Constant(row.type, B))


@intrinsic
def _read(_typingctx, V, i0, j, lane, k, always):
    """``V[i0 // B, j, lane, k]`` of a C-contiguous lane table, or 0.0 for a column past a
    table of :data:`.layout.DIAGONAL` columns (the products of inertia; ``always``: a column
    every table holds). One intrinsic, straight-line code to numba: a branch there made numba
    hold a reference to ``V`` in every block (see :func:`_prefetch`); in LLVM it is a select,
    folded away for the columns every table holds."""

    def codegen(context, builder, signature, args):
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        i0, j, lane, k, always = args[1:]
        K = cgutils.unpack_tuple(builder, ary.shape, 4)[2]
        i64 = ir.IntType(64)
        held = builder.icmp_signed("<", lane, K)
        has = builder.or_(builder.icmp_signed("!=", always, i64(0)), held)
        lane = builder.select(held, lane, builder.sub(K, i64(1)))  # a column the table holds
        at = builder.add(_at(builder, ary, builder.sdiv(i0, i64(B)), j, lane), k)
        value = builder.load(builder.gep(ary.data, [at]))
        return builder.select(has, value, ir.Constant(ir.DoubleType(), 0.0))

    sig = types.float64(V, types.int64, types.int64, types.int64, types.int64, types.int64)
    return sig, codegen


def _lines(builder, lines, top):
    """LLVM IR of ``(lo, hi)``: piece ``lines = (i, k, cap)`` of a joint's ``top`` lines, piece
    i of k consecutive pieces of its first ``min(cap, top)`` lines (:func:`span`)."""
    i, k, cap = (builder.extract_value(lines, t) for t in range(3))
    m = builder.select(builder.icmp_signed("<", cap, top), cap, top)
    one = ir.Constant(m.type, 1)
    return builder.sdiv(builder.mul(i, m), k), builder.sdiv(builder.mul(builder.add(i, one), m), k)


_LINES = types.UniTuple(types.int64, 3)


@intrinsic
def _span(_typingctx, lines, top):
    """:func:`span` as one intrinsic (straight-line code to numba: see :func:`_prefetch`)."""

    def codegen(context, builder, signature, args):
        lo, hi = _lines(builder, args[0], args[1])
        return context.make_tuple(builder, signature.return_type, [lo, hi])

    return types.UniTuple(types.int64, 2)(_LINES, types.int64), codegen


@_inline
def span(lines, top):
    """The ``(lo, hi)`` lines of piece ``lines = (i, k, cap)`` of a joint's ``top`` lines: piece
    i of k consecutive pieces of its first ``min(cap, top)`` lines (what :func:`ahead`
    prefetches: the same IR)."""
    return _span(lines, top)


@intrinsic
def _prefetch(_typingctx, V, i0, j, lines):
    """Prefetch (for reading, into every cache level) the piece ``lines`` (:func:`span`; lines
    of :data:`LINE` float64) of joint ``j``'s columns in the lane table ``V``'s block
    :data:`AHEAD` after the one at sample ``i0`` (nothing past its last block). One intrinsic,
    the piece's arithmetic and the loop included, because numba code that loops or branches
    around an array holds a reference to it: the atomic reference counts that cost in every
    block made rne over 1,000 robots 1.11-1.13x of one robot's time, 1.04-1.07x without
    (100,000 robots: 1.09-1.14x, 1.06-1.09x; 3 interleaved runs each)."""

    def codegen(context, builder, signature, args):
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        i0, j = args[1], args[2]
        nb, _, K = cgutils.unpack_tuple(builder, ary.shape, 4)[:3]
        i64 = ir.IntType(64)
        b = builder.add(builder.sdiv(i0, i64(B)), i64(AHEAD))
        lo, hi = _lines(builder, args[3], builder.sdiv(builder.mul(K, i64(B)), i64(LINE)))
        hi = builder.select(builder.icmp_signed("<", b, nb), hi, lo)  # past the end: none
        start = _at(builder, ary, b, j, i64(0))
        i8p, i32 = ir.IntType(8).as_pointer(), ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0")
        with cgutils.for_range_slice(builder, lo, hi, i64(1), inc=True) as (line, _):
            at = builder.add(start, builder.mul(line, i64(LINE)))
            ptr = builder.bitcast(builder.gep(ary.data, [at]), i8p)
            builder.call(fn, [ptr, i32(0), i32(3), i32(1)])
        return context.get_dummy_value()

    return types.void(V, types.int64, types.int64, _LINES), codegen


def ahead(V, i0, j, lines):  # pragma: no cover - replaced by the overload below inside numba
    """Prefetch the piece ``lines`` (:func:`span`; lines of :data:`LINE` float64) of joint
    ``j``'s columns in the lane table's block :data:`AHEAD` blocks after the one at ``i0``
    (nothing for a table ``P``). The hardware's own prefetch does not keep a lane table's
    stream ahead of the arithmetic: 10,000 Puma robots' rne took 1.24-1.55x one robot's time
    per sample without this, 1.09-1.18x with it (same runs, issue 21). A joint's lines are
    prefetched in pieces (for rne half in the outward pass, half in the inward one): 100,000
    robots' rne took 1.40-1.50x one robot's time with all of a joint's 20 lines at once,
    1.26-1.28x in two pieces (3 interleaved runs each). Our reading: a burst of 20 misses is
    more than the core keeps in flight (its line fill buffers), so the burst's tail waits.
    The pieces are fractions of the table's own lines, so a table of :data:`.layout.DIAGONAL`
    columns (14 lines a joint) is cut as evenly as a full one (20). For a lane table this is
    :func:`_prefetch`, one intrinsic."""
    raise NotImplementedError


@overload(ahead, inline="always")
def _ahead(V, i0, j, lines):
    if V.ndim == 2:
        return lambda V, i0, j, lines: None
    _c_contiguous(V)
    return lambda V, i0, j, lines: _prefetch(V, i0, j, lines)


def robot_of(P, V, L, W, i, Pi):  # pragma: no cover - replaced by the overload below in numba
    """The (n, NCOL) table of sample ``i`` as the lanes read it: ``P`` itself, or ``Pi`` filled
    from the lane tables ``V`` (:data:`.layout.BODY`), ``L`` (:data:`.layout.LENGTHS`) and ``W``
    (:data:`.layout.MOTOR`), each ``P`` when the robots share those columns, the rest from ``P``
    (the inertia's lower triangle mirrored)."""
    raise NotImplementedError


@overload(robot_of, inline="always")
def _robot_of(P, V, L, W, i, Pi):
    if V.ndim == 2:
        return lambda P, V, L, W, i, Pi: P

    def fill(P, V, L, W, i, Pi):  # pv: the lanes' own reads (P's columns for a table P)
        k = i % B
        for j in range(P.shape[0]):
            for c in range(P.shape[1]):
                Pi[j, c] = P[j, c]
            for c in BODY:
                Pi[j, c] = pv(V, j, c, i, k)
            for c, u in MIRROR:
                Pi[j, c] = Pi[j, u]
            for c in LENGTHS:
                Pi[j, c] = pv(L, j, c, i, k)
            for c in MOTOR:
                Pi[j, c] = pv(W, j, c, i, k)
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
