"""The few SE(3) helpers the trajectories need: elementary rotations, ``transl``, unit quaternions,
quaternion slerp, pose interpolation (``trinterp``) and differential motion (``tr2delta``).

Conventions: rotations are ``(3, 3)`` or ``(N, 3, 3)`` orthonormal matrices, poses ``(4, 4)`` or
``(N, 4, 4)`` homogeneous transforms (translation in metres), angles in radians, quaternions
``(4,)`` or ``(N, 4)`` **unit** quaternions ordered ``(w, x, y, z)`` (scalar first, as the Robotics
Toolbox's ``Quaternion``; Pinocchio/Eigen store ``(x, y, z, w)``). ``r2q`` returns the canonical
sign ``w >= 0``.

Inputs are checked by the one pose validator of :mod:`fruitarm.checks` (:func:`rotations`,
:func:`homogeneous`, re-exported here): a rotation whose ``max |R^T R - I|`` exceeds
:data:`ORTHO_TOL` or whose determinant is not positive, a transform whose last row is not
``[0 0 0 1]``, or complex / string / object input raises an error naming the argument.
"""

from __future__ import annotations

import numpy as np

from .checks import ORTHO_TOL, homogeneous, like, reals, rotations

__all__ = [
    "q2r",
    "r2q",
    "rotx",
    "roty",
    "rotz",
    "rt2tr",
    "slerp",
    "tr2delta",
    "tr2diff",
    "transl",
    "trinterp",
]


def _unit(q, name: str) -> tuple[np.ndarray, bool]:
    a = reals(q, name)
    single = a.ndim == 1
    if single:
        a = a[None]
    if a.ndim != 2 or a.shape[1] != 4:
        raise ValueError(f"{name} must have shape (4,) or (N, 4), got {np.shape(q)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    norm = np.linalg.norm(a, axis=1)
    if np.abs(norm - 1.0).max() > ORTHO_TOL:
        worst = norm[np.abs(norm - 1).argmax()]
        raise ValueError(
            f"{name} must be a unit quaternion: |q| = {worst:.6g}, "
            f"allowed deviation from 1 is {ORTHO_TOL:g}"
        )
    return a / norm[:, None], single


def _rot(axis: int, theta) -> np.ndarray:
    th = reals(theta, "theta")
    if not np.all(np.isfinite(th)):
        raise ValueError(f"theta must be finite, got {theta}")
    c, s = np.cos(th), np.sin(th)
    R = np.zeros(th.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def rotx(theta) -> np.ndarray:
    """Rotation about x by ``theta`` rad: scalar -> (3, 3), (N,) -> (N, 3, 3).

    >>> rotx(np.pi / 2).round(3)
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    return _rot(0, theta)


def roty(theta) -> np.ndarray:
    """Rotation about y by ``theta`` rad: scalar -> (3, 3), (N,) -> (N, 3, 3)."""
    return _rot(1, theta)


def rotz(theta) -> np.ndarray:
    """Rotation about z by ``theta`` rad: scalar -> (3, 3), (N,) -> (N, 3, 3)."""
    return _rot(2, theta)


def rt2tr(R, p) -> np.ndarray:
    """Pose from rotation (3, 3)/(N, 3, 3) and translation (3,)/(N, 3) m -> (4, 4)/(N, 4, 4)."""
    R, p = reals(R, "R"), reals(p, "p")
    shape = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def transl(x, y=None, z=None) -> np.ndarray:
    """Pure translation: ``transl(x, y, z)`` (m) -> (4, 4); ``transl(p)``, p (3,) -> (4, 4) or
    (N, 3) -> (N, 4, 4). As the Toolbox's ``transl`` (the thesis's ``T1 = transl(preach)``); to
    read
    the translation of a pose use ``T[..., :3, 3]``.

    >>> transl(0.414, -0.203, 0.597)[:3, 3]
    array([ 0.414, -0.203,  0.597])
    >>> transl([[1, 2, 3], [4, 5, 6]]).shape
    (2, 4, 4)
    """
    if y is None and z is None:
        p = reals(x, "p")
        if p.shape[-1:] != (3,) or p.ndim > 2:
            raise ValueError(f"p must have shape (3,) or (N, 3), got {p.shape}")
    elif y is None or z is None:
        raise ValueError("transl takes either p or all three of x, y, z")
    else:
        p = reals([x, y, z], "x, y, z")
        if p.shape != (3,):
            raise ValueError(
                f"x, y, z must be scalars, got shapes {np.shape(x)}, {np.shape(y)}, {np.shape(z)}"
            )
    if not np.all(np.isfinite(p)):
        raise ValueError(f"translation must be finite, got {p.tolist()}")
    return rt2tr(np.eye(3), p)


def r2q(R) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` with ``w >= 0`` of rotation R: (3, 3) -> (4,),
    (N, 3, 3) -> (N, 4).

    Shepperd's method: of ``4w^2, 4x^2, 4y^2, 4z^2`` (all linear in R) take the largest, so the
    square root and division are well conditioned for every rotation, including those by pi.

    >>> r2q(rotz(np.pi / 2)).round(4)
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    R, single = rotations(R)
    tr = np.trace(R, axis1=1, axis2=2)

    def r(i, j):
        return R[:, i, j]

    M = np.stack(
        [
            np.stack([1 + tr, r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)], -1),
            np.stack(
                [r(2, 1) - r(1, 2), 1 + 2 * r(0, 0) - tr, r(0, 1) + r(1, 0), r(0, 2) + r(2, 0)], -1
            ),
            np.stack(
                [r(0, 2) - r(2, 0), r(0, 1) + r(1, 0), 1 + 2 * r(1, 1) - tr, r(1, 2) + r(2, 1)], -1
            ),
            np.stack(
                [r(1, 0) - r(0, 1), r(0, 2) + r(2, 0), r(1, 2) + r(2, 1), 1 + 2 * r(2, 2) - tr], -1
            ),
        ],
        1,
    )  # M[i, j] = 4 q_i q_j
    k = np.argmax(np.diagonal(M, axis1=1, axis2=2), axis=1)
    rows = np.arange(len(R))
    q = M[rows, k] / (2.0 * np.sqrt(M[rows, k, k]))[:, None]
    q *= np.where(q[:, 0] < 0, -1.0, 1.0)[:, None]
    q /= np.linalg.norm(q, axis=1)[:, None]
    return like(q, single)


def q2r(q) -> np.ndarray:
    """Rotation matrix of unit quaternion ``(w, x, y, z)``: (4,) -> (3, 3), (N, 4) -> (N, 3, 3).

    >>> q2r([np.cos(0.5), np.sin(0.5), 0, 0]).round(6).tolist() == rotx(1.0).round(6).tolist()
    True
    """
    q, single = _unit(q, "q")
    w, x, y, z = q.T
    R = np.stack(
        [
            1 - 2 * (y * y + z * z),
            2 * (x * y - w * z),
            2 * (x * z + w * y),
            2 * (x * y + w * z),
            1 - 2 * (x * x + z * z),
            2 * (y * z - w * x),
            2 * (x * z - w * y),
            2 * (y * z + w * x),
            1 - 2 * (x * x + y * y),
        ],
        -1,
    ).reshape(-1, 3, 3)
    return like(R, single)


def _fraction(s, name: str = "s") -> tuple[np.ndarray, bool]:
    a = reals(s, name)
    single = a.ndim == 0
    a = np.atleast_1d(a)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a scalar or have shape (N,), got {np.shape(s)}")
    if not np.all(np.isfinite(a)) or a.min() < 0 or a.max() > 1:
        bad = a[~(np.isfinite(a) & (a >= 0) & (a <= 1))][0]
        raise ValueError(f"{name} must lie in [0, 1] (fraction of the path), got {bad}")
    return a, single


def slerp(q0, q1, s, shortest: bool = True) -> np.ndarray:
    """Spherical linear interpolation of unit quaternions (4,) at fractions s: scalar -> (4,),
    (N,) -> (N, 4). The rotation turns about one fixed axis at constant rate in ``s``.

    ``shortest=True`` flips ``q1`` when ``q0 . q1 < 0`` so the path is the geodesic (rotation angle
    <= pi). The MATLAB Toolbox's ``Quaternion.interp`` before release 10 does not flip (same result
    whenever the relative rotation is below pi, as in the thesis); ``shortest=False`` reproduces
    it.

    >>> q = slerp([1, 0, 0, 0], r2q(rotz(1.0)), [0, 0.5, 1])
    >>> (2 * np.arctan2(q[:, 3], q[:, 0])).round(6)
    array([0. , 0.5, 1. ])
    """
    if np.shape(q0) != (4,) or np.shape(q1) != (4,):
        raise ValueError(f"q0 and q1 must have shape (4,), got {np.shape(q0)} and {np.shape(q1)}")
    a, b = _unit(q0, "q0")[0][0], _unit(q1, "q1")[0][0]
    s, single = _fraction(s)
    if shortest and a @ b < 0:
        b = -b
    # half the angle between the 4-vectors, accurate for tiny and large angles
    theta = 2.0 * np.arctan2(np.linalg.norm(a - b), np.linalg.norm(a + b))
    den = np.sinc(theta / np.pi)  # sin(theta) / theta
    if den < 1e-12:
        raise ValueError("q1 = -q0 with shortest=False: the long path is a full turn, undefined")
    w0 = (1 - s) * np.sinc((1 - s) * theta / np.pi) / den
    w1 = s * np.sinc(s * theta / np.pi) / den
    q = w0[:, None] * a + w1[:, None] * b
    q /= np.linalg.norm(q, axis=1)[:, None]
    return like(q, single)


def trinterp(T0, T1, s, shortest: bool = True) -> np.ndarray:
    """Pose at fraction ``s`` of the way from T0 (4, 4) to T1 (4, 4): scalar s -> (4, 4),
    (N,) -> (N, 4, 4). Translation ``(1 - s) p0 + s p1`` (a straight line), rotation by
    :func:`slerp`, as the Toolbox's ``trinterp(T0, T1, s)``; ``s`` outside [0, 1] raises (the
    Toolbox's integer ``s`` = number of steps form is not taken: use
    :func:`fruitarm.trajectory.ctraj`).
    ``s = 0`` and ``s = 1`` return T0 and T1 bit for bit.

    >>> trinterp(np.eye(4), transl(1, 2, 3), 0.5)[:3, 3]
    array([0.5, 1. , 1.5])
    """
    if np.shape(T0) != (4, 4) or np.shape(T1) != (4, 4):
        raise ValueError(
            f"T0 and T1 must have shape (4, 4), got {np.shape(T0)} and {np.shape(T1)}"
        )
    A, B = homogeneous(T0, "T0")[0][0], homogeneous(T1, "T1")[0][0]
    s, single = _fraction(s)
    q = slerp(r2q(A[:3, :3]), r2q(B[:3, :3]), s, shortest)
    p = (1 - s)[:, None] * A[:3, 3] + s[:, None] * B[:3, 3]
    T = rt2tr(q2r(q), p)
    T[s == 0] = A
    T[s == 1] = B
    return like(T, single)


def _vex_asym(M: np.ndarray) -> np.ndarray:
    """``vex`` of the skew part ``(M - M^T) / 2`` of (N, 3, 3) -> (N, 3)."""
    return 0.5 * np.stack(
        [M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], -1
    )


def _pair(T0, T1):
    if T1 is None:
        T0, T1 = np.eye(4), T0
    A, s0 = homogeneous(T0, "T0")
    B, s1 = homogeneous(T1, "T1")
    if len(A) != len(B) and 1 not in (len(A), len(B)):
        raise ValueError(f"T0 and T1 hold {len(A)} and {len(B)} poses; need equal counts or one")
    return A, B, s0 and s1


def tr2delta(T0, T1=None) -> np.ndarray:
    """Differential motion ``[dp; dtheta]`` (6,) from pose T0 to T1, **in the T0 frame**, as the
    Toolbox's ``tr2delta`` (release 9): with ``D = T0^-1 T1``, ``dp`` (m) is D's translation and
    ``dtheta = vex(R_D - I)`` (rad), exact to first order in small motions. T0, T1: (4, 4) or
    (N, 4, 4) (either may be single) -> (6,) or (N, 6); ``tr2delta(T)`` is from the identity.

    >>> tr2delta(transl(1, 0, 0), transl(1, 0, 0) @ transl(0.01, 0, 0)).round(6)
    array([0.01, 0.  , 0.  , 0.  , 0.  , 0.  ])
    """
    A, B, single = _pair(T0, T1)
    Ri = A[:, :3, :3].transpose(0, 2, 1)
    dp = np.einsum("nij,nj->ni", Ri, B[:, :3, 3] - A[:, :3, 3])
    dth = _vex_asym(Ri @ B[:, :3, :3])
    return like(np.concatenate([dp, dth], axis=1), single)


def tr2diff(T0, T1=None) -> np.ndarray:
    """Differential motion ``[dp; dtheta]`` (6,) from T0 to T1 **in the base frame**, as the
    Toolbox's ``tr2diff`` (releases 7/8, used by their ``ikine``): ``dp = p1 - p0`` (m) and
    ``dtheta = 1/2 sum_i r0_i x r1_i`` over the columns of the rotations (rad). Shapes as
    :func:`tr2delta`.

    >>> float(tr2diff(np.eye(4), rt2tr(rotz(0.001), [0, 0, 0]))[5].round(9))
    0.001
    """
    A, B, single = _pair(T0, T1)
    dp = B[:, :3, 3] - A[:, :3, 3]
    dth = _vex_asym(B[:, :3, :3] @ A[:, :3, :3].transpose(0, 2, 1))
    return like(np.concatenate([dp, dth], axis=1), single)
