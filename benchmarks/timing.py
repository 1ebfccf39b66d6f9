"""Timing helpers shared by the benchmark scripts (``python benchmarks/NAME.py``)."""

from __future__ import annotations

import time

import numpy as np


def best(fn, repeat: int = 5):
    """Best wall time of ``repeat`` calls (s) and the last result."""
    out, times = None, []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def best_of(fn, repeat: int = 5) -> float:
    """Best wall time of ``repeat`` calls, s."""
    return best(fn, repeat)[0]


def best_interleaved(funs: dict, repeat: int, every: bool = False) -> dict:
    """Best wall time (s) of each function, calls interleaved so that load changes hit all alike;
    ``every``: the list of all ``repeat`` times of each instead."""
    out = {k: [] for k in funs}
    for _ in range(repeat):
        for k, f in funs.items():
            t0 = time.perf_counter()
            f()
            out[k].append(time.perf_counter() - t0)
    return out if every else {k: min(v) for k, v in out.items()}


def spread(times) -> str:
    """The spread of repeated timings: ``+x%``, the worst over the best."""
    return f"+{(max(times) / min(times) - 1) * 100:.0f}%"


_DATA: dict = {}


def pin_loop(model, fun, *arrays) -> None:
    """Call a Pinocchio algorithm ``fun(model, data, *row)`` for every sample (a Python loop).

    One ``Data`` per model, made on its first loop: creating it (~15 us) is not part of the
    per-sample time (it would add 0.15 us per sample at N = 100)."""
    data = _DATA.get(id(model), (None, None))[1]
    if data is None:
        data = model.createData()
        _DATA[id(model)] = (model, data)  # the model kept alive: ids stay unique
    for row in zip(*arrays):
        fun(model, data, *row)


def warm_allocator() -> None:
    """Allocate and free one 16 MB array: glibc then keeps freed memory for reuse (its dynamic
    mmap/trim thresholds rise), as in any numpy session that has made a large array."""
    big = np.ones(1 << 21)
    big[:] = 0.0
    del big
