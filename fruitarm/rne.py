"""Batch recursive Newton-Euler inverse dynamics in the link frames (thesis eqs. 2-12 ... 2-31).

This module holds the rigid-body recursion only; motor inertia and friction are added by
:func:`fruitarm.dynamics.rne`. Vectors are kept component-first, shape ``(3, N)``, so that each
step of the recursion is a handful of element-wise array operations over all ``N`` samples.

The recursion is the Toolbox's ``rne_dh`` (Luh, Walker & Paul 1980), written with the thesis's
symbols: for link ``j`` with ``R = {}^{j-1}R_j`` (eq. 2-16), ``p* = [a, d sin(alpha), d cos(alpha)]``
and ``r`` its centre of mass in frame ``j``, the outward pass propagates ``w, wd, vd`` (2-12 ... 2-15,
prismatic 2-18 ... 2-21) and forms ``F = m vhat`` (2-22, 2-23) and ``N = I wd + w x I w`` (2-24);
the inward pass accumulates ``f`` and ``n`` (2-29, 2-30) and projects on the joint axis (2-31).
"""
from __future__ import annotations

import numpy as np


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of component-first vectors (3, N) x (3, N)."""
    return np.stack((a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]))


class _Rot:
    """``R = {}^{j-1}R_j`` of eq. 2-16 for N samples, applied without forming 3x3 matrices."""

    __slots__ = ("ct", "st", "ca", "sa")

    def __init__(self, theta: np.ndarray, alpha: float):
        self.ct, self.st = np.cos(theta), np.sin(theta)
        self.ca, self.sa = np.cos(alpha), np.sin(alpha)

    def apply(self, v: np.ndarray) -> np.ndarray:
        """``R v``: a vector in frame j expressed in frame j-1."""
        ct, st, ca, sa = self.ct, self.st, self.ca, self.sa
        y = ca * v[1] - sa * v[2]
        return np.stack((ct * v[0] - st * y, st * v[0] + ct * y, sa * v[1] + ca * v[2]))

    def apply_t(self, v: np.ndarray) -> np.ndarray:
        """``R^T v`` (eq. 2-17): a vector in frame j-1 expressed in frame j."""
        ct, st, ca, sa = self.ct, self.st, self.ca, self.sa
        x = ct * v[0] + st * v[1]
        y = -st * v[0] + ct * v[1]
        return np.stack((x, ca * y + sa * v[2], -sa * y + ca * v[2]))


def rne_rigid(robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, base_accel: np.ndarray) -> np.ndarray:
    """Rigid-link joint torques for checked arrays q, qd, qdd (N, n) -> (N, n).

    ``base_accel`` (3,) is the linear acceleration given to the base, ``-gravity`` in the robot's
    base frame: the Toolbox's trick of introducing gravity as an upward acceleration of link 0.
    """
    N, n = q.shape
    zero = np.zeros((3, N))
    w, wd = zero, zero
    vd = np.broadcast_to(np.asarray(base_accel, float)[:, None], (3, N))
    rots, pstars, forces, moments = [], [], [], []
    for j in range(n):
        pris = bool(robot.prismatic[j])
        theta = np.full(N, robot.theta[j]) if pris else q[:, j] + robot.offset[j]
        d = q[:, j] + robot.offset[j] if pris else np.full(N, robot.d[j])
        R = _Rot(theta, robot.alpha[j])
        ps = np.stack((np.full(N, robot.a[j]), d * R.sa, d * R.ca))
        if pris:                                              # eqs. 2-18 ... 2-21
            w, wd = R.apply_t(w), R.apply_t(wd)
            zq = np.array([[0.0], [R.sa], [R.ca]])             # R^T z0
            vd = (R.apply_t(vd) + zq * qdd[:, j] + _cross(wd, ps)
                  + 2.0 * _cross(w, zq * qd[:, j]) + _cross(w, _cross(w, ps)))
        else:                                                 # eqs. 2-12 ... 2-15
            wz = np.stack((w[0], w[1], w[2] + qd[:, j]))
            wd = R.apply_t(np.stack((wd[0] + w[1] * qd[:, j], wd[1] - w[0] * qd[:, j], wd[2] + qdd[:, j])))
            w = R.apply_t(wz)
            vd = _cross(wd, ps) + _cross(w, _cross(w, ps)) + R.apply_t(vd)
        r = robot.com[j][:, None]
        vhat = _cross(wd, r) + _cross(w, _cross(w, r)) + vd  # eq. 2-22
        I = robot.link_inertia[j]
        forces.append(robot.mass[j] * vhat)                    # eq. 2-23
        moments.append(I @ wd + _cross(w, I @ w))               # eq. 2-24
        rots.append(R)
        pstars.append(ps)
    tau = np.empty((N, n))
    f = nn = zero
    for j in range(n - 1, -1, -1):                            # eqs. 2-29 ... 2-31
        if j < n - 1:
            nxt = rots[j + 1]
            fR = nxt.apply(f)
            nn = nxt.apply(nn) + _cross(pstars[j], fR)
        else:
            fR = zero
        nn = nn + _cross(pstars[j] + robot.com[j][:, None], forces[j]) + moments[j]
        f = fR + forces[j]
        axis = f if robot.prismatic[j] else nn                # projection on R^T z0 = [0, sa, ca]
        tau[:, j] = rots[j].sa * axis[1] + rots[j].ca * axis[2]
    return tau
