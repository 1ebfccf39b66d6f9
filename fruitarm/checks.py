"""Argument checks shared by the algorithms: real numbers, shapes ``(n,)``/``(N, n)`` and
``(4, 4)``/``(N, 4, 4)``, finite values, rigid transforms, and errors that name the argument.

**Accepted element types**: float and integer arrays, lists and scalars. Rejected with
:class:`NotRealError` (a ``TypeError`` and a ``ValueError``, so callers catching either see it):
complex numbers (numpy would drop the imaginary part with only a warning), strings and bytes
(``"0.5"`` is not a number here: convert it first), Python objects (``None``, ``Decimal``, ragged
lists) and booleans (``True`` is a flag, not 1 rad or 1 s).

**The one pose validator** is :func:`rotations` / :func:`homogeneous` (re-exported by
:mod:`fruitarm.se3`): ``max |R^T R - I| <= ORTHO_TOL`` (orthonormal: no scale, no shear),
``det R > 0`` (no reflection) and, for a transform, last row ``[0 0 0 1]`` within ``ORTHO_TOL``.

:func:`joints` is on the hot path of every algorithm; a float64 array passes in about 1 us.
"""

from __future__ import annotations

import math

import numpy as np

from .textsafe import short

__all__ = [
    "homogeneous",
    "joints",
    "like",
    "NotRealError",
    "ORTHO_TOL",
    "poses",
    "reals",
    "rotations",
]

#: Largest accepted ``max |R^T R - I|`` of a rotation, deviation of a transform's last row from
#: ``[0 0 0 1]``, and ``| |q| - 1 |`` of a quaternion.
ORTHO_TOL = 1e-6
_F8 = np.dtype(np.float64)
_KINDS = {
    "c": "complex numbers",
    "U": "strings",
    "S": "bytes",
    "O": "Python objects",
    "b": "booleans",
    "V": "structured records",
    "M": "dates",
    "m": "time spans",
}


class NotRealError(TypeError, ValueError):
    """An argument holds something other than real numbers (complex, strings, bytes, objects or
    booleans); both a ``TypeError`` and a ``ValueError``."""


def reals(x, name: str = "x") -> np.ndarray:
    """``x`` as a float64 array, or :class:`NotRealError` naming ``name`` and what it held.

    >>> reals([1, 2.5], "t")
    array([1. , 2.5])
    >>> try:
    ...     reals([0.1 + 1j], "q")
    ... except TypeError as err:
    ...     print(err)
    q must hold real numbers, got complex numbers (dtype complex128), e.g. (0.1+1j)
    """
    if type(x) is np.ndarray and x.dtype is _F8:
        return x
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as err:  # ragged nesting
        raise NotRealError(
            f"{name} must be an array of real numbers, got {type(x).__name__} "
            f"that numpy cannot read as one ({err})"
        ) from None
    if a.dtype.kind not in "iuf":
        what = _KINDS.get(a.dtype.kind, "non-numbers")
        first = None if a.size == 0 else a.flat[0] if a.dtype.kind == "O" else a.flat[0].item()
        hint = " (convert them with float() first)" if a.dtype.kind in "US" else ""
        raise NotRealError(
            f"{name} must hold real numbers, got {what} (dtype {a.dtype}), "
            f"e.g. {short(first)}{hint}"
        )
    return a.astype(_F8, copy=False)


def _finite(a: np.ndarray, name: str) -> None:
    """ValueError naming the first non-finite entry of ``a`` (the slow path of the checks)."""
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        i = tuple(int(k) for k in bad[0])
        raise ValueError(f"{name} must be finite, got {a[i]} at index {i}")


def _all_finite(a: np.ndarray) -> bool:
    """Whether every entry is finite: a NaN or inf makes the sum (of squares) non-finite; only on
    overflow of the sum (entries beyond ~1e154, when numpy warns) are the entries looked at."""
    v = a.ravel()
    total = np.dot(v, v) if v.size <= 64 else np.add.reduce(v)  # (big dots start BLAS threads)
    return math.isfinite(total) or bool(np.isfinite(v).all())


def _samples(x, shape: tuple, name: str) -> tuple[np.ndarray, bool]:
    """``x`` as a float array ``(N, *shape)`` and whether it was a single sample of ``shape``;
    ValueError for another shape or a non-finite entry (named by its index in what was passed)."""
    a = x if type(x) is np.ndarray and x.dtype is _F8 else reals(x, name)
    single = a.ndim == len(shape)
    if single:
        a = a[None]
    if a.ndim != len(shape) + 1 or a.shape[1:] != shape:
        batch = "(N, " + ", ".join(str(k) for k in shape) + ")"
        raise ValueError(f"{name} must have shape {shape} or {batch}, got {np.shape(x)}")
    if not _all_finite(a):
        _finite(a[0] if single else a, name)
    return a, single


def joints(x, n: int, name: str = "q") -> tuple[np.ndarray, bool]:
    """``x`` as a float array ``(N, n)`` and whether it was a single ``(n,)`` vector.

    Raises :class:`NotRealError` for complex, string, bytes, object or bool input, ValueError for
    a wrong shape or a non-finite entry, each naming ``name``.

    >>> joints([0.1, 0.2], 2)[0].shape, joints([[0.1, 0.2]], 2)[1]
    ((1, 2), False)
    """
    return _samples(x, (n,), name)


def poses(T, name: str = "T") -> tuple[np.ndarray, bool]:
    """``T`` as a float array ``(N, 4, 4)`` and whether it was a single ``(4, 4)`` pose (shape,
    type and finiteness only; :func:`homogeneous` also checks that each pose is rigid)."""
    return _samples(T, (4, 4), name)


def _where(name: str, i: int, single: bool) -> str:
    return name if single else f"{name}[{i}]"


def _gram_terms(a, b, c, d, e, f, g, h, k):
    """Entries of ``R^T R - I`` (upper triangle) and ``det R`` from the nine entries of R (row by
    row); floats or arrays alike."""
    terms = (
        a * a + d * d + g * g - 1.0,
        b * b + e * e + h * h - 1.0,
        c * c + f * f + k * k - 1.0,
        a * b + d * e + g * h,
        a * c + d * f + g * k,
        b * c + e * f + h * k,
    )
    return terms, a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g)


def _gram_det(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``max |R^T R - I|`` and ``det R`` of R (N, 3, 3), each (N,); one matrix in plain floats."""
    if R.shape[0] == 1:
        terms, det = _gram_terms(*R.ravel().tolist())
        return np.array([max(map(abs, terms))]), np.array([det])
    terms, det = _gram_terms(*np.ascontiguousarray(R).reshape(-1, 9).T)
    return np.max(np.abs(terms), axis=0), det


def _check_rotations(R: np.ndarray, name: str, single: bool, tol: float, pose: bool) -> None:
    """ValueError unless every ``R[i]`` (N, 3, 3) is orthonormal with ``det R[i] > 0``; ``pose``:
    ``R`` is the rotation block of the transforms ``name``."""

    def who(i: int) -> tuple[str, str]:
        w = _where(name, i, single)
        return (f"rotation of {w}", f" ({w} is not a homogeneous transform)") if pose else (w, "")

    err, det = _gram_det(R)
    i = int(err.argmax())
    if err[i] > tol:
        subject, note = who(i)
        raise ValueError(
            f"{subject} is not orthonormal{note}: max |R^T R - I| = {err[i]:.3g} "
            f"exceeds {tol:g} (scaled or sheared)"
        )
    i = int(det.argmin())
    if det[i] <= 0:
        subject, note = who(i)
        raise ValueError(
            f"{subject} is a reflection, not a rotation{note}: det R = {det[i]:.6g}, must be +1"
        )


def rotations(R, name: str = "R", tol: float = ORTHO_TOL) -> tuple[np.ndarray, bool]:
    """``R`` as a checked float array ``(N, 3, 3)`` of proper rotations, and whether it was one
    ``(3, 3)``. ValueError names the argument, the sample, the deviation and the limit.

    >>> rotations(np.diag([1.0, -1.0, -1.0]))[0].shape
    (1, 3, 3)
    >>> rotations(np.diag([1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    ValueError: R is a reflection, not a rotation: det R = -1, must be +1
    """
    a, single = _samples(R, (3, 3), name)
    _check_rotations(a, name, single, tol, pose=False)
    return a, single


def homogeneous(T, name: str = "T", tol: float = ORTHO_TOL) -> tuple[np.ndarray, bool]:
    """``T`` as a checked ``(N, 4, 4)`` array of rigid transforms (rotation and translation, m),
    and whether it was a single ``(4, 4)``: :func:`rotations` on the upper-left block and a last
    row ``[0 0 0 1]``, each within ``tol``.

    >>> homogeneous(np.diag([2.0, 2.0, 2.0, 1.0]), "base")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: rotation of base is not orthonormal (...): max |R^T R - I| = 3 exceeds 1e-06 (...)
    """
    a, single = poses(T, name)
    if a.shape[0] == 1:  # (plain floats: faster)
        x, y, z, w = a[0, 3].tolist()
        i, dev = 0, [max(abs(x), abs(y), abs(z), abs(w - 1.0))]
    else:
        dev = np.abs(a[:, 3] - (0.0, 0.0, 0.0, 1.0)).max(axis=1)
        i = int(dev.argmax())
    if dev[i] > tol:
        raise ValueError(
            f"{_where(name, i, single)} must have bottom row [0 0 0 1] to be a "
            f"homogeneous transform, got {a[i, 3].tolist()} (deviation "
            f"{dev[i]:.3g} exceeds {tol:g})"
        )
    _check_rotations(a[:, :3, :3], name, single, tol, pose=True)
    return a, single


def like(out: np.ndarray, single: bool) -> np.ndarray:
    """Drop the leading axis again when the input was a single sample."""
    return out[0] if single else out
