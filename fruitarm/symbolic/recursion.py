"""The recursive Newton-Euler equations of thesis chapter 2, written once for every symbolic use.

One recursion per frame, generic over the arithmetic of its scalars:

- :func:`link_frame` — every vector in its own link's frame (eqs. 2-12 ... 2-21 outward, 2-22 ...
  2-24 at the centres of mass, 2-29 ... 2-31 inward), the form the Toolbox's ``rne`` uses: each
  vector carried to the next frame by ``{}^iR_{i-1} = ({}^{i-1}R_i)^T`` (2-16, 2-17);
- :func:`base_frame` — every vector in frame 0 (eqs. 2-8 ... 2-11, 2-22 ... 2-28).

The arithmetic is an object with ``zero``, ``add(x, y)``, ``sub(x, y)``, ``mul(x, y)``,
``sum(*xs)`` and ``tidy(x)`` (applied after each step). Three use it:
:mod:`.newton_euler` (exact polynomials, ``tidy`` = reduction modulo ``sin^2 + cos^2 = 1``),
:mod:`.steps`
(plain sympy, keeping every intermediate for the book) and :mod:`.straight` (a tape recording
straight-line code). :class:`Plain` is the arithmetic of objects with ``+ - *``.

Gravity enters as the Toolbox introduces it (thesis, boundary conditions): the base is given the
acceleration ``-g`` (``vd0``). For prismatic joints the standard Luh-Walker-Paul terms use
``z_{i-1}``, where eqs. 2-20 and 2-21 print ``{}^{i-1}z_i``; the torque of eq. 2-31 is
``n_i . ({}^iR_{i-1} z_0)``. Motor inertia adds ``armature_i qdd_i`` to ``tau_i``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

__all__ = [
    "base_frame",
    "cross",
    "dot",
    "Link",
    "link_frame",
    "matmul",
    "matvec",
    "Plain",
    "rotate",
    "rotate_back",
    "rotation",
    "scale",
    "transpose",
    "vadd",
]


class Plain:
    """Arithmetic of values with ``+ - *`` (sympy expressions, ring elements); ``tidy`` as
    given."""

    def __init__(self, zero, tidy: Callable = lambda x: x):
        self.zero, self.tidy = zero, tidy

    @staticmethod
    def add(x, y):
        return x + y

    @staticmethod
    def sub(x, y):
        return x - y

    @staticmethod
    def mul(x, y):
        return x * y

    @staticmethod
    def sum(*xs):
        out = xs[0]
        for x in xs[1:]:
            out = out + x
        return out


class Link(NamedTuple):
    """One link in the caller's arithmetic: ``ct, st`` cos and sin of ``theta`` (joint angle plus
    offset, or the constant angle of a prismatic joint), ``ca, sa`` of the twist ``alpha``,
    ``pstar`` the vector ``p*`` from origin ``i-1`` to origin ``i`` in frame ``i``
    (``[a, d sin alpha, d cos alpha]``, eq. 2-14), ``r`` the centre of mass in frame ``i``,
    ``inertia`` its 3x3 tensor there, ``m`` the mass, ``armature`` the motor inertia at the
    joint."""

    ct: object
    st: object
    ca: object
    sa: object
    pstar: list
    r: list
    inertia: list
    m: object
    prismatic: bool
    armature: object


def vadd(ar, *vs):
    """Component-wise sum of 3-vectors."""
    return [ar.sum(*(v[k] for v in vs)) for k in range(3)]


def scale(ar, a, v):
    return [ar.mul(a, x) for x in v]


def cross(ar, a, b):
    """``a x b``."""
    m = ar.mul
    return [
        ar.sub(m(a[1], b[2]), m(a[2], b[1])),
        ar.sub(m(a[2], b[0]), m(a[0], b[2])),
        ar.sub(m(a[0], b[1]), m(a[1], b[0])),
    ]


def dot(ar, a, b):
    return ar.sum(*(ar.mul(a[k], b[k]) for k in range(3)))


def matvec(ar, M, v):
    return [ar.sum(*(ar.mul(M[i][k], v[k]) for k in range(3))) for i in range(3)]


def matmul(ar, A, B):
    return [
        [ar.sum(*(ar.mul(A[i][k], B[k][j]) for k in range(3))) for j in range(3)] for i in range(3)
    ]


def transpose(M):
    return [[M[j][i] for j in range(3)] for i in range(3)]


def rotation(ar, L: Link) -> list:
    """``{i-1}R_i`` (eq. 2-16) as a 3x3 nested list."""
    m = ar.mul
    return [
        [L.ct, ar.sub(ar.zero, m(L.st, L.ca)), m(L.st, L.sa)],
        [L.st, m(L.ct, L.ca), ar.sub(ar.zero, m(L.ct, L.sa))],
        [ar.zero, L.sa, L.ca],
    ]


def rotate(ar, L: Link, v):
    """``{i-1}R_i v`` (eq. 2-16 applied without forming the matrix)."""
    m = ar.mul
    y = ar.sub(m(L.ca, v[1]), m(L.sa, v[2]))
    return [
        ar.sub(m(L.ct, v[0]), m(L.st, y)),
        ar.add(m(L.st, v[0]), m(L.ct, y)),
        ar.add(m(L.sa, v[1]), m(L.ca, v[2])),
    ]


def rotate_back(ar, L: Link, v):
    """``{i}R_{i-1} v`` (eq. 2-17)."""
    m = ar.mul
    x = ar.add(m(L.ct, v[0]), m(L.st, v[1]))
    y = ar.sub(m(L.ct, v[1]), m(L.st, v[0]))
    return [x, ar.add(m(L.ca, y), m(L.sa, v[2])), ar.sub(m(L.ca, v[2]), m(L.sa, y))]


def _tidy(ar, v):
    return [ar.tidy(x) for x in v]


def link_frame(ar, links, qd, qdd, vd0, record: Callable | None = None) -> list:
    """Joint torques by the link-frame recursion. links: :class:`Link` per joint; qd, qdd: the
    rates (caller's values); vd0: the base's acceleration ``-g``. ``record(i, name, vector)``,
    if given, receives every intermediate of link ``i``: ``pstar, r, w, wd, vd, rdd, F, N``
    outward, ``f, n`` inward (the joint axis is ``z = (0, 0, 1)`` of frame ``i-1``)."""
    Z, n = ar.zero, len(links)
    keep = record or (lambda *a: None)
    w, wd, vd = [Z, Z, Z], [Z, Z, Z], list(vd0)
    F, N = [], []
    for j, L in enumerate(links):
        if L.prismatic:  # eqs. 2-18 ... 2-21
            w, wd = rotate_back(ar, L, w), rotate_back(ar, L, wd)
            zq = [Z, L.sa, L.ca]  # {j}R_{j-1} z0
            vd = vadd(
                ar,
                rotate_back(ar, L, vd),
                scale(ar, qdd[j], zq),
                cross(ar, wd, L.pstar),
                scale(ar, ar.add(qd[j], qd[j]), cross(ar, w, zq)),
                cross(ar, w, cross(ar, w, L.pstar)),
            )
        else:  # eqs. 2-12 ... 2-15
            wd = rotate_back(
                ar,
                L,
                [
                    ar.add(wd[0], ar.mul(w[1], qd[j])),
                    ar.sub(wd[1], ar.mul(w[0], qd[j])),
                    ar.add(wd[2], qdd[j]),
                ],
            )
            w = rotate_back(ar, L, [w[0], w[1], ar.add(w[2], qd[j])])
            vd = vadd(
                ar,
                cross(ar, wd, L.pstar),
                cross(ar, w, cross(ar, w, L.pstar)),
                rotate_back(ar, L, vd),
            )
        w, wd, vd = _tidy(ar, w), _tidy(ar, wd), _tidy(ar, vd)
        rdd = vadd(ar, cross(ar, wd, L.r), cross(ar, w, cross(ar, w, L.r)), vd)  # eq. 2-22
        F.append(_tidy(ar, scale(ar, L.m, rdd)))  # eq. 2-23
        Iw = matvec(ar, L.inertia, w)
        N.append(_tidy(ar, vadd(ar, matvec(ar, L.inertia, wd), cross(ar, w, Iw))))  # eq. 2-24
        for name, v in (
            ("pstar", L.pstar),
            ("r", L.r),
            ("w", w),
            ("wd", wd),
            ("vd", vd),
            ("rdd", rdd),
            ("F", F[j]),
            ("N", N[j]),
        ):
            keep(j, name, v)
    tau = [None] * n
    f = nn = [Z, Z, Z]
    for j in range(n - 1, -1, -1):  # eqs. 2-29 ... 2-31
        L = links[j]
        if j < n - 1:
            nxt = links[j + 1]
            fR = rotate(ar, nxt, f)  # {i}R_{i+1} {i+1}f_{i+1}
            nn = vadd(ar, rotate(ar, nxt, nn), cross(ar, L.pstar, fR))
        else:
            fR = [Z, Z, Z]
        nn = _tidy(ar, vadd(ar, nn, cross(ar, vadd(ar, L.pstar, L.r), F[j]), N[j]))
        f = _tidy(ar, vadd(ar, fR, F[j]))
        keep(j, "f", f)
        keep(j, "n", nn)
        axis = f if L.prismatic else nn  # . ({j}R_{j-1} z0)
        tau[j] = ar.tidy(
            ar.sum(ar.mul(L.sa, axis[1]), ar.mul(L.ca, axis[2]), ar.mul(L.armature, qdd[j]))
        )
    return tau


def base_frame(ar, links, qd, qdd, vd0, one, record: Callable | None = None) -> list:
    """Joint torques by the base-frame recursion (eqs. 2-8 ... 2-11, 2-22 ... 2-28), every vector
    in frame 0; ``one`` is the arithmetic's 1; otherwise as :func:`link_frame` (``z`` is the
    joint axis ``z_{i-1}``, ``pstar`` and ``r`` are ``p*_i``, ``r*_i``, all in frame 0)."""
    Z, n = ar.zero, len(links)
    keep = record or (lambda *a: None)
    R0 = [[one, Z, Z], [Z, one, Z], [Z, Z, one]]
    w, wd, pdd = [Z, Z, Z], [Z, Z, Z], list(vd0)
    z, ps, rs, F, N = [], [], [], [], []
    for j, L in enumerate(links):
        zj = [R0[0][2], R0[1][2], R0[2][2]]  # z_{j-1} in frame 0
        R0 = [_tidy(ar, row) for row in matmul(ar, R0, rotation(ar, L))]  # 0R_j
        p = _tidy(ar, matvec(ar, R0, L.pstar))  # p*_j in frame 0
        r = _tidy(ar, matvec(ar, R0, L.r))  # r*_j in frame 0
        if L.prismatic:
            pdd = vadd(
                ar,
                pdd,
                scale(ar, qdd[j], zj),
                cross(ar, wd, p),
                scale(ar, ar.add(qd[j], qd[j]), cross(ar, w, zj)),
                cross(ar, w, cross(ar, w, p)),
            )
        else:
            wd = _tidy(
                ar, vadd(ar, wd, scale(ar, qdd[j], zj), scale(ar, qd[j], cross(ar, w, zj)))
            )  # eq. 2-9
            w = _tidy(ar, vadd(ar, w, scale(ar, qd[j], zj)))  # eq. 2-8
            pdd = vadd(ar, pdd, cross(ar, wd, p), cross(ar, w, cross(ar, w, p)))  # eq. 2-11
        pdd = _tidy(ar, pdd)
        rdd = _tidy(ar, vadd(ar, cross(ar, wd, r), cross(ar, w, cross(ar, w, r)), pdd))  # 2-22
        F.append(_tidy(ar, scale(ar, L.m, rdd)))  # eq. 2-23
        I0 = [_tidy(ar, row) for row in matmul(ar, matmul(ar, R0, L.inertia), transpose(R0))]
        N.append(_tidy(ar, vadd(ar, matvec(ar, I0, wd), cross(ar, w, matvec(ar, I0, w)))))
        z.append(zj)
        ps.append(p)
        rs.append(r)
        for name, v in (
            ("z", zj),
            ("pstar", p),
            ("r", r),
            ("w", w),
            ("wd", wd),
            ("vd", pdd),
            ("rdd", rdd),
            ("F", F[j]),
            ("N", N[j]),
        ):
            keep(j, name, v)
    tau = [None] * n
    f = nn = [Z, Z, Z]
    for j in range(n - 1, -1, -1):
        nn = _tidy(
            ar, vadd(ar, nn, N[j], cross(ar, vadd(ar, ps[j], rs[j]), F[j]), cross(ar, ps[j], f))
        )  # eq. 2-27
        f = _tidy(ar, vadd(ar, f, F[j]))  # eq. 2-26
        keep(j, "f", f)
        keep(j, "n", nn)
        axis = f if links[j].prismatic else nn  # eq. 2-28
        tau[j] = ar.tidy(ar.add(dot(ar, z[j], axis), ar.mul(links[j].armature, qdd[j])))
    return tau
