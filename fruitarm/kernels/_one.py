"""Compiled (numba) entry points for one sample: the per-call path of :mod:`fruitarm.dynamics`
and :mod:`fruitarm.kinematics`, over the same per-sample functions as the batch kernels of
:mod:`._dynamics`, :mod:`._mass` and :mod:`._kinematics` (so the same numbers).

Imported only through :func:`fruitarm.kernels.jit`.
"""

from __future__ import annotations

import math
import sys

import numpy as np
from numba import njit, types

from ._dynamics import _jit, finite_out, gravity_core, rne_sample, trig
from ._kinematics import fkine_one, frames_one, jacobian_one
from ._mass import accel_sample, inertia_one
from ._stack import stack

# One sample, (n,) arrays in and out: the entry points of the per-call path. Their signatures
# are fixed (each compiled or loaded on its first call): inputs are float64 (n,) arrays of
# any layout, read-only or not, outputs new C arrays. The caller checks that the inputs are float64
# (n,) ndarrays before calling (after the first call an entry point unboxes them unchecked: see
# _Entry) and otherwise takes the checked batch path (same code per sample, so the same numbers).
# Status: 0 ok, SHAPE when an array has not n entries (nothing is read then), else not 0.
SHAPE = -1000
_IN = types.Array(types.float64, 1, "A", readonly=True)
_OUT, _P, _OUT2 = (types.Array(types.float64, k, "C") for k in (1, 2, 2))


# The compiled dispatcher of every entry point called so far, by name (its signature, its
# overload: what the benchmark and the tests inspect).
DISPATCHERS: dict = {}


class _Entry:
    """A per-call entry point: compiled with its one signature (or loaded from the on-disk cache)
    on its first call, so a first ``fkine`` does not wait for the compilation of ``rne1``.

    The first call goes through numba's dispatcher (which types the arguments). The function
    then replaces this placeholder in its module by the compiled overload's own entry point
    (``overloads[signature].entry_point``, the wrapper numba's dispatcher calls once it has
    typed the arguments). That skips the typing and the overload look-up, ~0.15-0.25 us of a
    ~1 us call, and it is unchecked: it unboxes whatever it is given as the signature's types.
    So every caller checks first that the joint arrays are float64 ndarrays of one dimension
    (:func:`fruitarm.kernels.one_sample`), and passes the parameter tables of
    :func:`fruitarm.kernels.params` and a new output of its own, as the per-call paths of
    :mod:`fruitarm.dynamics` and :mod:`fruitarm.kinematics` do. The dispatcher stays in
    :data:`DISPATCHERS`."""

    def __init__(self, f, signature):
        self.f, self.signature = f, signature
        self.__doc__, self.__name__ = f.__doc__, f.__name__

    def __call__(self, *args):
        # Not nogil: releasing and taking back the GIL costs ~0.09 us, an eighth of a one-sample
        # call, and nothing of a sub-microsecond call would run meanwhile.
        compiled = njit([self.signature], cache=True, error_model="numpy")(self.f)
        DISPATCHERS[self.f.__name__] = compiled
        entry = compiled.overloads[compiled.signatures[0]].entry_point
        sys.modules[self.f.__module__].__dict__[self.f.__name__] = entry
        return compiled(*args)


def _entry(*args):
    """Decorator: the function as an :class:`_Entry` of signature ``int64(*args)``."""
    return lambda f: _Entry(f, types.int64(*args))


@_jit
def finite1(x):
    """True when every element of the 1-D array ``x`` is finite."""
    for i in range(x.shape[0]):
        if not math.isfinite(x[i]):
            return False
    return True


@_entry(_P, _IN, _IN, _IN, _IN, types.boolean, _OUT)
def rne1(P, q, qd, qdd, g, motor, out):
    """:func:`rne` of one sample: q, qd, qdd, out (n,)."""
    n = P.shape[0]
    if q.size != n or qd.size != n or qdd.size != n or out.size != n or g.size != 3:
        return SHAPE
    if not (finite1(q) and finite1(qd) and finite1(qdd)):
        return 1
    cs, ws = stack(n, 2), stack(n, 9)  # the stack: LLVM knows them from P, q and out
    rne_sample(P, q, qd, qdd, g, motor, cs, ws, out)
    return 0 if finite1(out) else -1


@_entry(_P, _IN, _IN, _OUT)
def gravload1(P, q, g, out):
    """:func:`gravity_core` of one sample: q, out (n,)."""
    n = P.shape[0]
    if q.size != n or out.size != n or g.size != 3:
        return SHAPE
    if not finite1(q):
        return 1
    cs, ws = stack(n, 2), stack(n, 9)
    trig(P, q, cs)
    gravity_core(P, cs, q, g[0], g[1], g[2], ws, out)
    return 0 if finite1(out) else -1


@_entry(_P, _IN, _OUT2)
def inertia1(P, q, out):
    """:func:`inertia_one` of one sample: q (n,), out (n, n)."""
    n = P.shape[0]
    if q.size != n or out.shape[0] != n or out.shape[1] != n:
        return SHAPE
    if not finite1(q):
        return 1
    cs, ws = stack(n, 2), stack(n, 9)
    trig(P, q, cs)
    inertia_one(P, cs, q, ws, out)
    return 0 if finite_out(out) else -1


@_entry(_P, _IN, _IN, _IN, _IN, _OUT)
def accel1(P, q, qd, tau, g, out):
    """:func:`accel_sample` of one sample: q, qd, tau, out (n,)."""
    n = P.shape[0]
    if q.size != n or qd.size != n or tau.size != n or out.size != n or g.size != 3:
        return SHAPE
    if not (finite1(q) and finite1(qd) and finite1(tau)):
        return 1
    cs, ws, z = stack(n, 2), stack(n, 9), np.zeros(n)
    bad = accel_sample(P, q, qd, tau, g, cs, ws, z, stack(n, n), stack(n, n), out)
    if bad >= 0:
        return -2 - bad
    return 0 if finite1(out) else -1


# Kinematics: q a float64 (n,) array of any layout, a new C output; status 0, SHAPE when q has not
# n entries, 1 for a NaN/inf, -1 for overflow.
_BT = types.Array(types.float64, 3, "C")
_OUT3 = types.Array(types.float64, 3, "C")


@_entry(_P, _BT, _IN, _OUT2)
def fkine1(P, BT, q, out):
    """:func:`fkine_one` of one sample: q (n,), out (4, 4)."""
    n = P.shape[0]
    if q.size != n:
        return SHAPE
    if not finite1(q):
        return 1
    fkine_one(P, BT, q, np.empty((n, 2)), np.empty((4, 4)), np.empty((4, 4)), out)
    return 0 if finite_out(out) else -1


@_entry(_P, _BT, _IN, _OUT3)
def fkine_all1(P, BT, q, out):
    """:func:`frames_one` of one sample: q (n,), out (n+1, 4, 4)."""
    n = P.shape[0]
    if q.size != n or out.shape[0] != n + 1:
        return SHAPE
    if not finite1(q):
        return 1
    frames_one(P, BT, q, np.empty((n, 2)), out)
    return 0 if finite_out(out) else -1


@_entry(_P, _BT, _IN, _OUT2)
def jacob01(P, BT, q, out):
    """:func:`jacobian_one` of one sample: q (n,), out (6, n)."""
    n = P.shape[0]
    if q.size != n or out.shape[1] != n:
        return SHAPE
    if not finite1(q):
        return 1
    F = np.empty((n + 1, 4, 4))
    frames_one(P, BT, q, np.empty((n, 2)), F)
    jacobian_one(P, F, out)
    return 0 if finite_out(out) else -1
