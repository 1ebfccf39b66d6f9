"""Argument checks shared by the algorithms: shapes ``(n,)``/``(N, n)`` and ``(4, 4)``/``(N, 4, 4)``,
finite values, and errors that name the argument."""
from __future__ import annotations

import numpy as np


def joints(x, n: int, name: str = "q") -> tuple[np.ndarray, bool]:
    """``x`` as a float array ``(N, n)`` and whether it was a single ``(n,)`` vector.

    >>> joints([0.1, 0.2], 2)[0].shape, joints([[0.1, 0.2]], 2)[1]
    ((1, 2), False)
    """
    a = np.asarray(x, dtype=float)
    single = a.ndim == 1
    if single:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != n:
        raise ValueError(f"{name} must have shape ({n},) or (N, {n}), got {np.shape(x)}")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise ValueError(f"{name} must be finite, got {a[tuple(bad)]} at index {tuple(int(i) for i in bad)}")
    return a, single


def poses(T, name: str = "T") -> tuple[np.ndarray, bool]:
    """``T`` as a float array ``(N, 4, 4)`` and whether it was a single ``(4, 4)`` pose."""
    a = np.asarray(T, dtype=float)
    single = a.ndim == 2
    if single:
        a = a[None]
    if a.ndim != 3 or a.shape[1:] != (4, 4):
        raise ValueError(f"{name} must have shape (4, 4) or (N, 4, 4), got {np.shape(T)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return a, single


def like(out: np.ndarray, single: bool) -> np.ndarray:
    """Drop the leading axis again when the input was a single sample."""
    return out[0] if single else out
