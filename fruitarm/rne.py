"""Recursive Newton-Euler inverse dynamics in the link frames (thesis eqs. 2-12 ... 2-31).

This module holds the rigid-body recursion only; motor inertia and friction are added by
:func:`fruitarm.dynamics.rne`. The recursion is the Toolbox's ``rne_dh`` (Luh, Walker & Paul
1980), written with the thesis's symbols: for link ``j`` with ``R = {}^{j-1}R_j`` (eq. 2-16),
``p* = [a, d sin(alpha), d cos(alpha)]`` and ``r`` its centre of mass in frame ``j``, the outward
pass propagates ``w, wd, vd`` (2-12 ... 2-15, prismatic 2-18 ... 2-21) and forms ``F = m vhat``
(2-22, 2-23) and ``N = I wd + w x I w`` (2-24); the inward pass accumulates ``f`` and ``n``
(2-29, 2-30) and projects on the joint axis (2-31).

The recursion runs compiled (numba): one scalar loop per sample for one sample
(:func:`fruitarm.kernels._dynamics.rne_core`), the same steps across the vector lanes for blocks
of samples in a batch (:mod:`fruitarm.kernels._soa`).
"""

from __future__ import annotations

import numpy as np

from . import kernels


def rne_rigid(
    robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, base_accel: np.ndarray
) -> np.ndarray:
    """Rigid-link joint torques for arrays q, qd, qdd (N, n) rad, rad/s, rad/s^2 -> (N, n) N m.

    ``base_accel`` (3,) m/s^2 is the linear acceleration given to the base, ``-gravity`` in the
    robot's base frame: the Toolbox's trick of introducing gravity as an upward acceleration of
    link 0.

    >>> import numpy as np; from fruitarm import puma560, QREADY
    >>> rne_rigid(puma560(), QREADY[None], np.zeros((1, 6)), np.zeros((1, 6)),
    ...           np.array([0, 0, 9.81])).round(3)[0, :3]
    array([ 0.   , 35.809,  1.28 ])
    """
    P = kernels.params(robot)[0]
    names = ("q", "qd", "qdd")
    ins, N, _ = kernels.states(robot.n, names, (q, qd, qdd))
    g = np.ascontiguousarray(base_accel, dtype=float)
    out = np.empty((N, robot.n))
    status = kernels.call(kernels.soa.rne, (P, P), ins, (g, False), out)
    if status:
        kernels.fail(status, "rne", robot.n, names, ins, out)
    return out
