"""Batch recursive Newton-Euler inverse dynamics in the link frames (thesis eqs. 2-12 ... 2-31).

This module holds the rigid-body recursion only; motor inertia and friction are added by
:func:`fruitarm.dynamics.rne`. A 3-vector is a tuple of three components, each an array over the
``N`` samples or a plain number; the small helpers below skip every product with a constant zero,
so the many zero D-H lengths and centre-of-mass components of a real arm cost nothing, and each
step of the recursion is a handful of element-wise operations over all samples at once.

The recursion is the Toolbox's ``rne_dh`` (Luh, Walker & Paul 1980), written with the thesis's
symbols: for link ``j`` with ``R = {}^{j-1}R_j`` (eq. 2-16), ``p* = [a, d sin(alpha), d cos(alpha)]``
and ``r`` its centre of mass in frame ``j``, the outward pass propagates ``w, wd, vd`` (2-12 ... 2-15,
prismatic 2-18 ... 2-21) and forms ``F = m vhat`` (2-22, 2-23) and ``N = I wd + w x I w`` (2-24);
the inward pass accumulates ``f`` and ``n`` (2-29, 2-30) and projects on the joint axis (2-31).
"""
from __future__ import annotations

import math

import numpy as np

from .fastmath import sincos

_EPS = 1e-15


def _c(x: float) -> float:
    """A constant, with values within rounding of zero (cos(pi/2)) made exactly zero."""
    x = float(x)
    return 0.0 if abs(x) < _EPS else x


def _mul(x, y):
    if type(x) is float:
        if x == 0.0:
            return 0.0
        if type(y) is float:
            return x * y
        return y if x == 1.0 else (-y if x == -1.0 else x * y)
    if type(y) is float:
        if y == 0.0:
            return 0.0
        return x if y == 1.0 else (-x if y == -1.0 else x * y)
    return x * y


def _add(*terms):
    out = 0.0
    for t in terms:
        if type(t) is float and t == 0.0:
            continue
        out = t if (type(out) is float and out == 0.0) else out + t
    return out


def _sub(x, y):
    if type(y) is float and y == 0.0:
        return x
    if type(x) is float and x == 0.0:
        return -y
    return x - y


def _vadd(*vs):
    return tuple(_add(*(v[i] for v in vs)) for i in range(3))


def _vscale(s, v):
    return tuple(_mul(s, c) for c in v)


def _cross(a, b):
    return (_sub(_mul(a[1], b[2]), _mul(a[2], b[1])),
            _sub(_mul(a[2], b[0]), _mul(a[0], b[2])),
            _sub(_mul(a[0], b[1]), _mul(a[1], b[0])))


def _matvec(M: np.ndarray, v):
    return tuple(_add(*(_mul(_c(M[i, k]), v[k]) for k in range(3))) for i in range(3))


class _Rot:
    """``R = {}^{j-1}R_j`` of eq. 2-16 for N samples, applied without forming 3x3 matrices."""

    __slots__ = ("ct", "st", "ca", "sa")

    def __init__(self, theta, alpha: float):
        if isinstance(theta, np.ndarray):
            self.st, self.ct = sincos(theta)
        else:
            self.ct, self.st = _c(math.cos(theta)), _c(math.sin(theta))
        self.ca, self.sa = _c(np.cos(alpha)), _c(np.sin(alpha))

    def apply(self, v):
        """``R v``: a vector in frame j expressed in frame j-1."""
        y = _sub(_mul(self.ca, v[1]), _mul(self.sa, v[2]))
        return (_sub(_mul(self.ct, v[0]), _mul(self.st, y)), _add(_mul(self.st, v[0]), _mul(self.ct, y)),
                _add(_mul(self.sa, v[1]), _mul(self.ca, v[2])))

    def apply_t(self, v):
        """``R^T v`` (eq. 2-17): a vector in frame j-1 expressed in frame j."""
        x = _add(_mul(self.ct, v[0]), _mul(self.st, v[1]))
        y = _sub(_mul(self.ct, v[1]), _mul(self.st, v[0]))
        return (x, _add(_mul(self.ca, y), _mul(self.sa, v[2])), _sub(_mul(self.ca, v[2]), _mul(self.sa, y)))


def rne_rigid(robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, base_accel: np.ndarray) -> np.ndarray:
    """Rigid-link joint torques for checked arrays q, qd, qdd (N, n) -> (N, n).

    ``base_accel`` (3,) is the linear acceleration given to the base, ``-gravity`` in the robot's
    base frame: the Toolbox's trick of introducing gravity as an upward acceleration of link 0.
    """
    N, n = q.shape
    q, qd, qdd = (np.ascontiguousarray(np.asarray(x, dtype=float).T) for x in (q, qd, qdd))   # (n, N) rows
    if N == 1:                               # one sample: plain floats are ~10x faster than arrays
        q, qd, qdd = (x[:, 0].tolist() for x in (q, qd, qdd))
    w = wd = (0.0, 0.0, 0.0)
    vd = tuple(_c(g) for g in base_accel)
    rots, pstars, forces, moments = [], [], [], []
    for j in range(n):
        qdj, qddj = qd[j], qdd[j]
        if robot.prismatic[j]:                                # eqs. 2-18 ... 2-21
            R = _Rot(robot.theta[j], robot.alpha[j])
            d = q[j] + robot.offset[j]
            ps = (_c(robot.a[j]), _mul(R.sa, d), _mul(R.ca, d))
            w, wd = R.apply_t(w), R.apply_t(wd)
            zq = (0.0, R.sa, R.ca)                            # R^T z0
            vd = _vadd(R.apply_t(vd), _vscale(qddj, zq), _cross(wd, ps),
                       _vscale(2.0, _cross(w, _vscale(qdj, zq))), _cross(w, _cross(w, ps)))
        else:                                                 # eqs. 2-12 ... 2-15
            R = _Rot(q[j] + robot.offset[j] if robot.offset[j] else q[j], robot.alpha[j])
            d = _c(robot.d[j])
            ps = (_c(robot.a[j]), _c(d * R.sa), _c(d * R.ca))
            wd = R.apply_t((_add(wd[0], _mul(w[1], qdj)), _sub(wd[1], _mul(w[0], qdj)), _add(wd[2], qddj)))
            w = R.apply_t((w[0], w[1], _add(w[2], qdj)))
            vd = _vadd(_cross(wd, ps), _cross(w, _cross(w, ps)), R.apply_t(vd))
        r = tuple(_c(x) for x in robot.com[j])
        m = _c(robot.mass[j])
        vhat = _vadd(_cross(wd, r), _cross(w, _cross(w, r)), vd)   # eq. 2-22
        I = robot.link_inertia[j]
        forces.append(_vscale(m, vhat))                         # eq. 2-23
        moments.append(_vadd(_matvec(I, wd), _cross(w, _matvec(I, w))))   # eq. 2-24
        rots.append(R)
        pstars.append(ps)
    tau = np.zeros((n, N))
    f = nn = (0.0, 0.0, 0.0)
    for j in range(n - 1, -1, -1):                            # eqs. 2-29 ... 2-31
        if j < n - 1:
            fR = rots[j + 1].apply(f)
            nn = _vadd(rots[j + 1].apply(nn), _cross(pstars[j], fR))
        else:
            fR = (0.0, 0.0, 0.0)
        arm = _vadd(pstars[j], tuple(_c(x) for x in robot.com[j]))
        nn = _vadd(nn, _cross(arm, forces[j]), moments[j])
        f = _vadd(fR, forces[j])
        axis = f if robot.prismatic[j] else nn                # projection on R^T z0 = [0, sa, ca]
        tau[j] = _add(_mul(rots[j].sa, axis[1]), _mul(rots[j].ca, axis[2]))
    return tau.T
