"""The text of a generated dynamics module (filled in by
:func:`fruitarm.symbolic.codegen.module_source`)."""

__all__ = ["MODULE"]

MODULE = '''\
"""{title}

GENERATED FILE - do not edit. Regenerate with:

    python -m fruitarm.symbolic.generate

Source: {source}.
Link inertias only: no motor inertia, no friction.

Armstrong's model (thesis eq. 2-7), tau = A(q) qdd + B(q) [qd qd] + C(q) [qd^2] + G(q), with
[qd qd] = (qd1 qd2, qd1 qd3, ..., qd{nm1} qd{n}) (see PAIRS) and [qd^2] = (qd1^2, ..., qd{n}^2).
Every function takes q of shape ({n},) or (N, {n}) (rad) and returns arrays with a leading N axis
when given one. Expressions are in s_j = sin(q_j), c_j = cos(q_j) and, for joints with parallel
axes, s_23 = sin(q2 + q3) ... (see ANGLES). tau itself is the link-frame Newton-Euler recursion
(eqs. 2-12 ... 2-31) unrolled at generation time into straight-line code in s_j, c_j of TAU_ANGLES
(constant zeros and ones pruned, sub-expressions shared; see fruitarm.symbolic.straight): the same
torques with fewer operations than A qdd + B [qd qd] + C [qd^2] + G.

sympy.count_ops of the entries: {counts} (tau: arithmetic operations of _tau).
"""
import math

import numpy as np

from fruitarm.checks import joints
from fruitarm.fastmath import sincos

N_JOINTS = {n}
#: The thesis's ordering of [qd qd] as 0-based joint pairs.
PAIRS = {pairs}
GRAVITY = {gravity}
#: The angles the expressions use, as the 0-based joints summed: (1, 2) is q2 + q3.
ANGLES = {angles}
#: The angles _tau uses (one joint each).
TAU_ANGLES = {tau_angles}
#: Non-zero entries returned by _entries: A_i_j (i <= j), B_i_k (k indexes PAIRS), C_i_j, G_i.
NAMES = {names}


def _trig(q, single, angles=ANGLES):
    """sin and cos of angles for checked q (N, {n}): Python floats for one sample, else arrays."""
    if single:
        x = [float(v) for v in q[0]]
        return [f(sum(x[k] for k in idx)) for idx in angles for f in (math.sin, math.cos)]
    cols = np.ascontiguousarray(q.T)
    out = []
    for idx in angles:
        s, c = sincos(cols[idx[0]] if len(idx) == 1 else cols[list(idx)].sum(axis=0))
        out += [s, c]
    return out


def _entries({args}):
{entries_body}
    return {entry_tuple}


def _fill(values, which, shape, single, N):
    out = np.zeros((N,) + shape)
    for name, v in zip(NAMES, values):
        if name[0] == which:
            idx = tuple(int(i) for i in name[2:].split("_"))
            out[(slice(None),) + idx] = v
            if which == "A" and idx[0] != idx[1]:
                out[:, idx[1], idx[0]] = v
    return out[0] if single else out


def _matrix(q, which, shape):
    q, single = joints(q, N_JOINTS, "q")
    return _fill(_entries(*_trig(q, single)), which, shape, single, q.shape[0])


def A(q):
    """Joint-space inertia matrix A(q): ({n}, {n}) or (N, {n}, {n}), kg m^2 (symmetric)."""
    return _matrix(q, "A", ({n}, {n}))


def B(q):
    """Coriolis matrix B(q): ({n}, {npairs}) or (N, {n}, {npairs}), N m s^2; columns in the
    order of PAIRS."""
    return _matrix(q, "B", ({n}, {npairs}))


def C(q):
    """Centrifugal matrix C(q): ({n}, {n}) or (N, {n}, {n}), N m s^2; column j multiplies
    qd_j^2."""
    return _matrix(q, "C", ({n}, {n}))


def G(q):
    """Gravity torques G(q): ({n},) or (N, {n}), N m."""
    return _matrix(q, "G", ({n},))


def _tau({tau_args}):
    """The link-frame recursion for rates u = qd, w = qdd; dead temporaries reused in place."""
    {unpack}
{tau_body}
    return ({taus},)


def tau(q, qd, qdd):
    """Joint torques A qdd + B [qd qd] + C [qd^2] + G (by the recursion): ({n},) or (N, {n}), N m.

    q, qd, qdd: ({n},) or (N, {n}) each (rad, rad/s, rad/s^2); a single sample broadcasts.
    """
    q, s0 = joints(q, N_JOINTS, "q")
    qd, s1 = joints(qd, N_JOINTS, "qd")
    qdd, s2 = joints(qdd, N_JOINTS, "qdd")
    N = max(q.shape[0], qd.shape[0], qdd.shape[0])
    for name, a in (("q", q), ("qd", qd), ("qdd", qdd)):
        if a.shape[0] not in (1, N):
            raise ValueError(f"{{name}} has {{a.shape[0]}} samples, expected 1 or {{N}}")
    single = s0 and s1 and s2
    if single:
        u, w = [float(v) for v in qd[0]], [float(v) for v in qdd[0]]
        return np.array(_tau(*_trig(q, True, TAU_ANGLES), u, w))
    # the in-place sums need every input at full length
    q, qd, qdd = (np.broadcast_to(a, (N, N_JOINTS)) for a in (q, qd, qdd))
    u, w = list(np.ascontiguousarray(qd.T)), list(np.ascontiguousarray(qdd.T))
    out = np.empty((N, N_JOINTS))
    for j, t in enumerate(_tau(*_trig(q, False, TAU_ANGLES), u, w)):
        out[:, j] = t
    return out
'''
