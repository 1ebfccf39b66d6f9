"""Trajectories as the thesis made them with the MATLAB Robotics Toolbox (Ch. 3 and 4):
``jtraj`` (joint space, quintic), ``lspb`` (trapezoidal velocity) and ``ctraj`` (straight line in
Cartesian space), plus ``matlab_range`` for the thesis's time vector ``t = [0:0.056:2]``.

Time argument ``t`` everywhere, as in the Toolbox: either a **number of steps** ``M`` (an integer
>= 2) or a **time vector** (N,) in seconds, strictly increasing and starting at or after 0. The
Toolbox's motions run from time 0 to ``max(t)``; a time vector that starts later samples the later
part only.

The thesis's ``t = [0:0.056:2]`` has 36 samples and ends at 1.96 s (35 * 0.056), so its motions
last 1.96 s, not the 2 s the text says; ``q(36, :)`` is the last sample:

>>> from fruitarm.models.results import thesis_results
>>> r = thesis_results()
>>> t = matlab_range(0, r["ch3.t.step"]["value"], r["ch3.t.end"]["value"])
>>> len(t), round(float(t[-1]), 12)
(36, 1.96)
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .checks import reals
from .se3 import homogeneous, transl, trinterp

__all__ = ["matlab_range", "quintic", "jtraj", "lspb", "ctraj", "transl"]


def matlab_range(start: float, step: float, stop: float) -> np.ndarray:
    """MATLAB's colon operator ``start:step:stop`` -> (M,) array.

    ``M = floor((stop - start) / step + 1e-10) + 1`` (the tolerance keeps ``0:0.1:0.3`` at four
    points despite rounding); the first half of the points is counted up from ``start`` and the
    second half down from the last point ``start + (M - 1) step``, as MATLAB does, so the last
    point has no accumulated error. An empty range (step pointing away from stop) gives (0,).

    >>> matlab_range(0, 0.1, 0.3)
    array([0. , 0.1, 0.2, 0.3])
    >>> matlab_range(0, 0.056, 2)[-3:]
    array([1.848, 1.904, 1.96 ])
    """
    vals = {"start": start, "step": step, "stop": stop}
    for name, v in vals.items():
        if not isinstance(v, numbers.Real) or not math.isfinite(v):
            raise ValueError(f"{name} must be a finite real number, got {v!r}")
    if step == 0:
        raise ValueError("step must be non-zero, got 0")
    m = math.floor((stop - start) / step + 1e-10) + 1
    if m <= 0:
        return np.zeros(0)
    k = np.arange(m)
    last = start + (m - 1) * step
    return np.where(k < (m + 1) // 2, start + k * step, last - (m - 1 - k) * step)


def _timebase(t, name: str = "t") -> tuple[np.ndarray, float, bool]:
    """``(times, tf, steps)``: sample times (N,) (``0 .. M-1`` for M steps), their end ``tf``
    (``max(t)`` or ``M - 1``) and whether ``t`` was a number of steps."""
    if isinstance(t, (bool, np.bool_)):
        raise ValueError(f"{name} must be a number of steps or a time vector, got {t!r}")
    a = reals(t, name)
    if a.ndim == 0:
        if not math.isfinite(a) or a != math.floor(a) or a < 2:
            raise ValueError(f"{name} as a number of steps must be an integer >= 2, got {t!r}")
        m = int(a)
        return np.arange(m, dtype=float), float(m - 1), True
    if a.ndim != 1:
        raise ValueError(
            f"{name} must be a number of steps or a time vector (N,), got shape {a.shape}"
        )
    if len(a) < 2:
        raise ValueError(f"{name} as a time vector needs at least 2 samples, got {len(a)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {a[~np.isfinite(a)][0]}")
    if np.any(np.diff(a) <= 0):
        i = int(np.argmax(np.diff(a) <= 0))
        raise ValueError(
            f"{name} must be strictly increasing: {name}[{i}] = {a[i]} s, "
            f"{name}[{i + 1}] = {a[i + 1]} s"
        )
    if a[0] < 0:
        raise ValueError(f"{name} starts at {a[0]} s, before the motion's start at 0 s")
    return a, float(a[-1]), False


def _values(x, name: str) -> np.ndarray:
    a = reals(x, name)
    if a.ndim > 1:
        raise ValueError(f"{name} must be a scalar or a vector (n,), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(
            f"{name} must be finite, got {np.atleast_1d(a)[~np.isfinite(np.atleast_1d(a))][0]}"
        )
    return a


def _broadcast(names: dict) -> list[np.ndarray]:
    try:
        return list(np.broadcast_arrays(*names.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in names.items())
        raise ValueError(f"shapes do not match: {shapes}") from None


def quintic(s0, s1, t, sd0=0.0, sd1=0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic from ``s0`` to ``s1`` with end velocities ``sd0, sd1`` and zero end accelerations,
    exactly as the Toolbox's ``jtraj`` computes it -> ``(s, sd, sdd)``.

    s0, s1, sd0, sd1: scalars or (n,) vectors (broadcast) -> each output (N,) or (N, n).
    With ``t`` = M steps, ``tscal = 1`` and ``tau = (0..M-1)/(M-1)``: velocities are then per unit
    of normalised time (per whole motion), not per second. With a time vector, ``tscal = max(t)``,
    ``tau = t / tscal`` and velocities are per second. With ``D = s1 - s0``::

        A = 6 D - 3 (sd1 + sd0) tscal        B = -15 D + (8 sd0 + 7 sd1) tscal
        C = 10 D - (6 sd0 + 4 sd1) tscal     E = sd0 tscal,  F = s0
        s = A tau^5 + B tau^4 + C tau^3 + E tau + F,  sd = ds/dtau / tscal,  sdd = d2s/dtau2 /
        tscal^2

    At ``tau = 1`` the outputs are set to the end conditions exactly (``s1, sd1, 0``): evaluating
    the polynomial there leaves residues of ~1e-16 rad/s, and the Toolbox's friction model (no dead
    band) would read them as motion and add the full Coulomb torque at rest; the thesis describes
    the friction torque dropping back at the stop (Ch. 4, Figure 4-3).

    >>> s, sd, sdd = quintic(0, 1, 5)
    >>> s * 1024
    array([   0.,  106.,  512.,  918., 1024.])
    >>> sd[[0, 2, 4]], sdd[[0, 4]]
    (array([0.   , 1.875, 0.   ]), array([0., 0.]))
    """
    times, tf, steps = _timebase(t)
    tscal = 1.0 if steps else tf
    tau = times / tf
    v = {k: _values(x, k) for k, x in dict(s0=s0, s1=s1, sd0=sd0, sd1=sd1).items()}
    q0, q1, v0, v1 = _broadcast(v)
    D = q1 - q0
    A = 6 * D - 3 * (v1 + v0) * tscal
    B = -15 * D + (8 * v0 + 7 * v1) * tscal
    C = 10 * D - (6 * v0 + 4 * v1) * tscal
    E = v0 * tscal
    x = tau.reshape((-1,) + (1,) * q0.ndim)
    # s = (((A x + B) x + C) x x + E) x + q0, sd = (((5A x + 4B) x + 3C) x x + E) / tscal,
    # sdd = ((20A x + 12B) x + 6C) x / tscal^2: the same operations in the same order, in place
    # (no temporary of the outputs' size per operation: 2x faster for many joints)
    s = A * x
    s += B
    s *= x
    s += C
    s *= x
    s *= x
    s += E
    s *= x
    s += q0
    sd = (5 * A) * x
    sd += 4 * B
    sd *= x
    sd += 3 * C
    sd *= x
    sd *= x
    sd += E
    sd /= tscal
    sdd = (20 * A) * x
    sdd += 12 * B
    sdd *= x
    sdd += 6 * C
    sdd *= x
    sdd /= tscal**2
    end = tau == 1.0  # the polynomial meets the end conditions exactly; floating point leaves
    s[end], sd[end], sdd[end] = (
        q1,
        v1,
        0.0,
    )  # ~1e-16 residues that would switch Coulomb friction on
    return s, sd, sdd


def jtraj(q0, q1, t, qd0=None, qd1=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint-space trajectory ``(q, qd, qdd)``, each (N, n), rad, rad/s, rad/s^2 (per second only
    for a time vector ``t``; for ``t`` = M steps, per unit normalised time, see :func:`quintic`).

    q0, q1: (n,) start and end joint angles; qd0, qd1: (n,) end velocities (default 0); the end
    accelerations are always 0. Reproduces the MATLAB Robotics Toolbox's ``jtraj`` exactly. Its
    docstring (releases 7 and 8, which the thesis used) and the thesis (Ch. 3 and 4) call it a
    "7th order polynomial"; the Toolbox's code, and so this function, is a **5th order**
    (quintic) polynomial, see :func:`quintic`.

    Thesis, Ch. 4: ``[q, qd, qdd] = jtraj(qready, qreach, t)`` with ``t = [0:0.056:2]``:

    >>> from fruitarm import QREADY
    >>> t = matlab_range(0, 0.056, 2)
    >>> q, qd, qdd = jtraj(QREADY, [1.0694, 0.0637, -0.9054, 0, 0.8417, -1.0694], t)
    >>> q.shape, q[-1].round(4), float(abs(qd[0]).max())
    ((36, 6), array([ 1.0694,  0.0637, -0.9054,  0.    ,  0.8417, -1.0694]), 0.0)
    """
    a0, a1 = _values(q0, "q0"), _values(q1, "q1")
    if a0.ndim != 1 or a1.shape != a0.shape:
        raise ValueError(
            f"q0 and q1 must be vectors (n,) of equal length, got {np.shape(q0)} "
            f"and {np.shape(q1)}"
        )
    n = len(a0)
    vel = []
    for name, v in (("qd0", qd0), ("qd1", qd1)):
        v = np.zeros(n) if v is None else _values(v, name)
        if v.shape != (n,):
            raise ValueError(f"{name} must have shape ({n},) like q0, got {v.shape}")
        vel.append(v)
    return quintic(a0, a1, t, *vel)


def lspb(q0, q1, t, V=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear segment with parabolic blends (trapezoidal velocity) from q0 to q1 -> ``(q, qd,
    qdd)``.

    As the Toolbox's ``lspb``: constant acceleration ``a`` for ``0 <= t <= tb``, constant velocity
    ``V`` up to ``tf - tb``, constant deceleration to ``tf``, where ``tf = max(t)`` for a time
    vector (s) and ``tf = M - 1`` for ``t`` = M steps (then times are step indices 0..M-1 and V is
    per step, as in the Toolbox). ``V`` defaults to ``1.5 (q1 - q0) / tf``; its sign is taken from
    ``q1 - q0``; ``tb = (q0 - q1 + V tf) / V``, ``a = V / tb``. A feasible V satisfies
    ``|q1 - q0| / tf < |V| <= 2 |q1 - q0| / tf`` (the upper limit is a triangular profile).

    q0, q1: scalars or (n,) per joint (V scalar or (n,)) -> outputs (N,) or (N, n). A joint with
    ``q0 == q1`` stays put whatever V (the Toolbox would reject a non-zero V there).

    >>> q, qd, qdd = lspb(0, 1, 7)
    >>> q
    array([0.    , 0.0625, 0.25  , 0.5   , 0.75  , 0.9375, 1.    ])
    >>> qd
    array([0.   , 0.125, 0.25 , 0.25 , 0.25 , 0.125, 0.   ])
    """
    times, tf, steps = _timebase(t)
    args = {"q0": _values(q0, "q0"), "q1": _values(q1, "q1")}
    if V is not None:
        args["V"] = _values(V, "V")
    b = _broadcast(args)
    a0, a1 = b[0], b[1]
    D = a1 - a0
    moving = D != 0
    if V is None:
        v = 1.5 * D / tf
    else:
        v = np.abs(b[2]) * np.sign(D)
        lo, hi = np.abs(D) / tf, 2 * np.abs(D) / tf
        bad = moving & ((np.abs(v) <= lo) | (np.abs(v) > hi * (1 + 1e-12)))
        if np.any(bad):
            i = np.unravel_index(np.argmax(bad), bad.shape)
            unit = "per step" if steps else "per s"
            raise ValueError(
                f"V = {float(np.abs(b[2])[i]):.6g} is infeasible for q0 = {float(a0[i]):.6g}, "
                f"q1 = {float(a1[i]):.6g}, tf = {tf:g}: need {float(lo[i]):.6g} < |V| <= "
                f"{float(hi[i]):.6g} ({unit})"
            )
    v = np.where(moving, v, 1.0)  # placeholder speed for stationary joints
    tb = (a0 - a1 + v * tf) / v
    acc = v / tb
    x = times.reshape((-1,) + (1,) * a0.ndim)
    first, last = x <= tb, x > tf - tb
    q = np.where(
        first,
        a0 + acc / 2 * x**2,
        np.where(last, a1 - acc / 2 * (tf - x) ** 2, (a1 + a0 - v * tf) / 2 + v * x),
    )
    qd = np.where(first, acc * x, np.where(last, acc * (tf - x), v))
    qdd = np.where(first, acc, np.where(last, -acc, 0.0))
    q = np.where(moving, q, a0)
    qd = np.where(moving, qd, 0.0)
    qdd = np.where(moving, qdd, 0.0)
    return q, qd, qdd


def ctraj(T0, T1, t=None, s="lspb") -> np.ndarray:
    """Cartesian trajectory (N, 4, 4) from pose T0 (4, 4) to T1 (4, 4) along a straight line.

    The pose at path parameter ``s_i`` in [0, 1] is :func:`fruitarm.se3.trinterp`: translation
    ``(1 - s_i) p0 + s_i p1`` (m), rotation by unit-quaternion slerp (geodesic). How s runs in
    time:

    - ``s="lspb"`` (default): the trapezoidal ``s = lspb(0, 1, t)`` of Toolbox release 9 and later
      (smooth start and stop);
    - ``s="linear"``: constant speed, ``s_i = (i - 1) / (N - 1)`` for N steps (``t / max(t)`` for
      a time vector), as Toolbox releases before 9 — those with the ``link()``/``robot()``
      calls the thesis lists — so ``ctraj(T0, T1, 36, s="linear")`` reproduces the thesis's
      ``ctraj(T0, T1, length(t))``;
    - an array (N,) of fractions: used as given (the Toolbox's ``ctraj(T0, T1, s)`` with a vector);
      ``t`` may then be omitted.

    ``t`` is a number of steps or a time vector, as for :func:`jtraj`.

    >>> T = ctraj(np.eye(4), transl(0.414, -0.203, 0.597), 5, s="linear")
    >>> T.shape, T[2, :3, 3]
    ((5, 4, 4), array([ 0.207 , -0.1015,  0.2985]))
    """
    if np.shape(T0) != (4, 4) or np.shape(T1) != (4, 4):
        raise ValueError(
            f"T0 and T1 must have shape (4, 4), got {np.shape(T0)} and {np.shape(T1)}"
        )
    homogeneous(T0, "T0")
    homogeneous(T1, "T1")
    if isinstance(s, str):
        if t is None:
            raise ValueError(f"t (number of steps or time vector) is needed with s={s!r}")
        if s == "lspb":
            frac = lspb(0.0, 1.0, t)[0]
        elif s == "linear":
            times, tf, _ = _timebase(t)
            frac = times / tf
        else:
            raise ValueError(
                f"s must be 'lspb', 'linear' or an array of path fractions, got {s!r}"
            )
    else:
        frac = reals(s, "s")
        if frac.ndim != 1 or len(frac) < 1:
            raise ValueError(f"s as an array must have shape (N,), got {frac.shape}")
        if t is not None and len(_timebase(t)[0]) != len(frac):
            raise ValueError(f"t gives {len(_timebase(t)[0])} samples but s has {len(frac)}")
    return trinterp(T0, T1, frac)
