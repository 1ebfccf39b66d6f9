"""Compiled numeric core: packing a robot for the numba kernels, lean argument checks, dispatch.

The kernels themselves are in :mod:`._dynamics`, :mod:`._mass`, :mod:`._kinematics`,
:mod:`._fdyn`, (one sample per call) :mod:`._one` and (batches, the samples across the vector
lanes) :mod:`._soa`; they are imported (and, with a warm on-disk cache, loaded; otherwise
compiled, a few minutes for all) on the first call of
:func:`jit`, because importing numba costs about 0.3 s, more than all of ``import fruitarm``.
numba's ``cache=True`` stores the machine code beside the modules (``__pycache__``).

Large batches are split into contiguous chunks, one per thread (``numba.get_num_threads()``,
set with ``NUMBA_NUM_THREADS`` or ``numba.set_num_threads``), run by a pool of threads kept for
the process (:func:`_pool`: starting a thread costs ~0.1 ms, a tenth of a 10,000-sample call);
the batch kernels release the GIL (the one-sample entry points of :mod:`._one` keep it: releasing
it costs more than they would run meanwhile) and allocate only their output and a few n-sized
scratch arrays, so memory stays at the output size.

>>> from fruitarm import puma560
>>> P, BT, g = params(puma560())
>>> P.shape, BT.shape, g.tolist()
((6, 24), (2, 4, 4), [0.0, 0.0, 9.81])
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..checks import joints
from . import layout

__all__ = [
    "call",
    "F64",
    "fail",
    "jit",
    "layout",
    "ND",
    "one_sample",
    "one_sample3",
    "PARALLEL_MIN",
    "params",
    "rows",
    "single",
    "states",
    "threads",
    "zeros",
]

_ZEROS: dict = {}
PARALLEL_MIN = 4096  # samples below which one thread does all (measured break-even)
ND, F64 = np.ndarray, np.dtype(float)


def one_sample(robot, q):
    """``params(robot)`` when ``q`` is one sample as a float64 (n,) ndarray, else None.

    A result says the caller may go straight to a per-call kernel of :mod:`._one`, whose entry
    points unbox their arguments unchecked: this test is what makes that safe (an ndarray, not a
    subclass; one dimension; the native float64 dtype, not a byte-swapped one). The entry point
    still checks the length and the finiteness. Anything else (a batch, a list, another dtype)
    takes the checked batch path. One call for both (the table and the test), because at
    N = 1 each Python call is ~5 % of the time. :func:`one_sample3` for three arrays."""
    got = robot.__dict__.get("_kernel_params")
    if got is None:
        got = params(robot)
    if type(q) is ND and q.ndim == 1 and q.dtype is F64:
        return got
    return None


def one_sample3(robot, q, qd, x):
    """:func:`one_sample` of three arrays (``q, qd`` and ``qdd`` or ``tau``), in one expression
    (a loop over :func:`single` costs more than the per-call kernel saves)."""
    got = robot.__dict__.get("_kernel_params")
    if got is None:
        got = params(robot)
    if (
        type(q) is type(qd) is type(x) is ND
        and q.ndim == qd.ndim == x.ndim == 1
        and q.dtype is qd.dtype is x.dtype is F64
    ):
        return got
    return None


def jit():
    """The kernel modules ``(dynamics, kinematics, fdyn)``, imported on first use.

    Deferred import: numba (~0.3 s) is loaded only when a kernel is first needed, so that
    ``import fruitarm`` stays fast. The modules are then also ``kernels.dyn``, ``kernels.kin``,
    ``kernels.fdyn``, ``kernels.mass`` (mass matrix, forward dynamics), ``kernels.one`` (the
    per-call entry points of one sample) and ``kernels.soa`` (the batch kernels across the vector
    lanes, used for every batch of rne, gravload, inertia and accel).
    """
    g = globals()
    if "dyn" not in g:
        from . import _dynamics, _fdyn, _kinematics, _mass, _one, _soa  # deferred: numba (~0.3 s)

        g.update(dyn=_dynamics, kin=_kinematics, fdyn=_fdyn, mass=_mass, one=_one, soa=_soa)
    return g["dyn"], g["kin"], g["fdyn"]


def __getattr__(name: str):
    """``kernels.dyn``, ``kin``, ``fdyn``, ``mass``, ``one``, ``soa``: the compiled modules,
    imported by the first access (then plain module attributes, a few tens of ns: the per-call
    path reads them)."""
    if name in ("dyn", "kin", "fdyn", "mass", "one", "soa"):
        jit()
        return globals()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def params(robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(P, BT, g)`` of a robot: the (n, NCOL) parameter table of :func:`.layout.pack`, base
    and tool (2, 4, 4), and the base acceleration standing for gravity,
    ``-R_base^T gravity`` (3,) m/s^2. Cached on the robot (a frozen value: ``replace`` makes a
    new one).

    Friction columns hold the joint-side ``visc, tc+, tc-`` of
    :func:`fruitarm.friction.coefficients`, with friction ``= visc qd + tc(sign qd)``.
    """
    got = robot.__dict__.get("_kernel_params")
    if got is not None:
        return got
    P = layout.pack(robot)
    BT = np.ascontiguousarray(np.stack([robot.base, robot.tool]), dtype=float)
    g = np.ascontiguousarray(0.0 - robot.base[:3, :3].T @ robot.gravity)
    out = (P, BT, g)  # writable (numba's one signature); no kernel writes them
    object.__setattr__(robot, "_kernel_params", out)  # robots are frozen: cached on the value
    return out


def rows(x, n: int, name: str) -> tuple[np.ndarray, bool]:
    """``x`` as C-contiguous float rows (N, n) and whether it was one (n,) vector.

    A float64 array skips the conversion; finiteness is checked by the kernel's first pass
    (:func:`fail` then raises :func:`fruitarm.checks.joints`'s error). Anything else goes through
    ``joints`` (same errors).
    """
    if type(x) is np.ndarray and x.dtype is F64 and x.flags.c_contiguous:
        if not x.flags.writeable:  # one compiled signature: writable arrays
            x = x.copy()
        if x.ndim == 1 and x.shape[0] == n:
            return x.reshape(1, n), True
        if x.ndim == 2 and x.shape[1] == n:
            return x, False
    a, single = joints(x, n, name)
    return np.array(a, order="C"), single


def zeros(n: int) -> np.ndarray:
    """A shared (1, n) zero row for kernel inputs (kernels never write their inputs)."""
    z = _ZEROS.get(n)
    if z is None:
        z = _ZEROS[n] = np.zeros((1, n))
    return z


def single(n: int, values: tuple) -> list | None:
    """The fast path of one sample: each value a writable, contiguous float64 (n,) array, as
    (1, n) views; None for anything else (then :func:`states` checks and converts)."""
    out = []
    for x in values:
        if type(x) is not np.ndarray or x.dtype is not F64 or x.shape != (n,):
            return None
        f = x.flags
        if not (f.c_contiguous and f.writeable):
            return None
        out.append(x.reshape(1, n))
    return out


def states(n: int, names: tuple, values: tuple) -> tuple[list, int, bool]:
    """Several joint arrays: rows, the batch size N (each has 1 or N samples), all single."""
    out, single, N = [], True, 1
    for name, v in zip(names, values):
        a, s = rows(v, n, name)
        out.append(a)
        single = single and s
        if a.shape[0] != 1:
            if N != 1 and a.shape[0] != N:
                raise ValueError(f"{name} has {a.shape[0]} samples, expected 1 or {N}")
            N = a.shape[0]
    for name, a in zip(names, out):  # the first one fixed N: name the others
        if a.shape[0] not in (1, N):
            raise ValueError(f"{name} has {a.shape[0]} samples, expected 1 or {N}")
    return out, N, single


def threads() -> int:
    """Threads used for a large batch: numba's setting (``NUMBA_NUM_THREADS``)."""
    import numba  # deferred: numba is heavy (already imported by the kernels)

    return numba.get_num_threads()


_POOL: dict = {}
_POOL_LOCK = threading.Lock()


def _pool(workers: int) -> ThreadPoolExecutor:
    """The process's pool of at least ``workers`` threads for :func:`call`'s chunks (the caller's
    thread runs the first chunk). A forked child forgets its parent's (:func:`_forget_pool`)."""
    with _POOL_LOCK:
        size, pool = _POOL.get("pool", (0, None))
        if pool is None or size < workers:
            if pool is not None:
                pool.shutdown(wait=False)
            pool = ThreadPoolExecutor(workers, thread_name_prefix="fruitarm-kernel")
            _POOL["pool"] = (workers, pool)
        return pool


def _forget_pool() -> None:
    """In a forked child: the parent's pool threads do not exist there, and its lock may have
    been held by one of them at the fork; start with neither."""
    global _POOL_LOCK
    _POOL.clear()
    _POOL_LOCK = threading.Lock()


os.register_at_fork(after_in_child=_forget_pool)


def call(kernel, head: tuple, ins: list, tail: tuple, out: np.ndarray, based: bool = False) -> int:
    """Run ``kernel(*head, *ins, *tail, out)``; large N in one chunk per thread.

    ``based``: the kernel takes, after ``head``, the index of its chunk's first sample (the lane
    kernels' ``base``: a batch over robots reads each chunk's robots in place). Returns the
    kernel's status; a singular-sample status is shifted to the batch's index."""
    N = out.shape[0]
    k = threads() if N >= PARALLEL_MIN else 1
    if k <= 1:
        return kernel(*head, *((0,) if based else ()), *ins, *tail, out)
    edges = np.linspace(0, N, k + 1).astype(int)
    if based:  # each chunk starts a block of a lane table (:func:`.layout.lanes`)
        edges[1:-1] -= edges[1:-1] % layout.BLOCK
    status = [0] * k

    def work(c):
        lo, hi = int(edges[c]), int(edges[c + 1])
        part = [a if a.shape[0] == 1 else a[lo:hi] for a in ins]
        status[c] = kernel(*head, *((lo,) if based else ()), *part, *tail, out[lo:hi])

    pool = _pool(k - 1)
    done = [pool.submit(work, c) for c in range(1, k)]
    work(0)
    for f in done:
        f.result()
    bad = [s for s in status if s > 0]
    if bad:
        return min(bad)
    for c, s in enumerate(status):
        if s <= -2:
            return s - int(edges[c]) * (out.shape[1] if out.ndim > 1 else 1)
        if s == -1:
            return -1
    return 0


def fail(
    status: int,
    what: str,
    n: int,
    names: tuple,
    ins: list,
    out: np.ndarray,
    given: tuple | None = None,
):
    """Raise the error a kernel's non-zero ``status`` stands for (see :mod:`._dynamics`).

    ``given``: the arrays as the caller passed them, so that a bad element of a single sample
    is named by its index in that sample, ``(j,)``."""
    if status > 0:
        name = names[status - 1]
        bad = ins[status - 1] if given is None else given[status - 1]
        joints(bad, n, name)  # raises "name must be finite ..."
        raise ValueError(f"{name} must be finite")  # pragma: no cover - joints raised
    if status == -1:
        flat = out.reshape(out.shape[0], -1)
        i = int(np.flatnonzero(~np.all(np.isfinite(flat), axis=1))[0])
        big = [
            (float(np.max(np.abs(a[i if a.shape[0] > 1 else 0]))), nm, a)
            for nm, a in zip(names, ins)
        ]
        mag, nm, a = max(big, key=lambda b: b[0])
        row = a[i if a.shape[0] > 1 else 0]
        j = int(np.argmax(np.abs(row)))
        raise ValueError(
            f"{what} overflowed to a non-finite result at sample {i}: "
            f"input {nm}[{j}] = {row[j]:g} is too large"
        )
    i, j = divmod(-2 - status, n)
    raise ValueError(
        f"{what}: the mass matrix is singular at sample {i}: joint {j + 1} moves no "
        f"mass or inertia (all links from {j + 1} on have zero mass and inertia "
        "about its axis, and Jm = 0)"
    )
