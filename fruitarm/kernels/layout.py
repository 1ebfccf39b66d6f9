"""The packed parameter table ``P`` (n, NCOL) the compiled kernels read: one row per link, its
columns named here once (numba-free: the kernels, :mod:`fruitarm.stickslip` and the tests import
the same names).

Each field is ``(name, width)`` in :data:`FIELDS`; its first column is the module constant of
the same name (``MASS``, ``COM`` ...), so kernels read ``P[j, MASS]`` or ``P[j, COM + 1]``,
never a literal column number. Friction is packed as the joint-side coefficients of
:func:`fruitarm.friction.coefficients`: ``VISC`` and the Coulomb torques ``TCP`` (for
``qd > 0``) and ``TCM`` (``qd < 0``).

>>> from fruitarm import puma560
>>> P = pack(puma560())
>>> P.shape == (6, NCOL), NCOL, COLUMNS["INER"]
(True, 24, slice(11, 20, None))
>>> float(P[1, MASS]), float(P[0, TCP]), float(P[0, TCM])
(10.2, -24.7313845, 27.2358285)
"""

from __future__ import annotations

import numpy as np

from .. import friction

__all__ = [
    "ARM",
    "COLUMNS",
    "COM",
    "CA",
    "D",
    "DIAGONAL",
    "FIELDS",
    "INER",
    "BLOCK",
    "BODY",
    "LANE",
    "LENGTHS",
    "lanes",
    "unlanes",
    "MIRROR",
    "MOTOR",
    "MASS",
    "NCOL",
    "OFF",
    "PRIS",
    "SA",
    "TCM",
    "TCP",
    "THETA",
    "VISC",
    "A",
    "pack",
    "upper",
]

#: The fields of a row, in order: (name, number of columns).
FIELDS: tuple[tuple[str, int], ...] = (
    ("CA", 1),  # cos(alpha), rounding-level values made exactly 0
    ("SA", 1),  # sin(alpha)
    ("A", 1),  # link length a (m)
    ("D", 1),  # link offset d (m; constant part at a prismatic joint)
    ("OFF", 1),  # joint offset (rad or m)
    ("THETA", 1),  # constant theta of a prismatic joint (rad)
    ("PRIS", 1),  # 1.0 for a prismatic joint
    ("MASS", 1),  # link mass (kg)
    ("COM", 3),  # centre of mass in the link frame (m)
    ("INER", 9),  # inertia about the centre of mass, row-major 3x3 (kg m^2)
    ("ARM", 1),  # armature G^2 Jm (kg m^2)
    ("VISC", 1),  # joint-side viscous coefficient (N m s/rad)
    ("TCP", 1),  # joint-side Coulomb torque for qd > 0 (N m)
    ("TCM", 1),  # joint-side Coulomb torque for qd < 0 (N m)
)


def _columns() -> dict[str, slice]:
    out, c = {}, 0
    for name, width in FIELDS:
        out[name] = slice(c, c + width)
        c += width
    return out


#: Each field's columns as a slice of a row.
COLUMNS: dict[str, slice] = _columns()
NCOL: int = sum(width for _, width in FIELDS)
# the first column of each field, as the kernels index it (numba reads these as constants)
CA = COLUMNS["CA"].start
SA = COLUMNS["SA"].start
A = COLUMNS["A"].start
D = COLUMNS["D"].start
OFF = COLUMNS["OFF"].start
THETA = COLUMNS["THETA"].start
PRIS = COLUMNS["PRIS"].start
MASS = COLUMNS["MASS"].start
COM = COLUMNS["COM"].start
INER = COLUMNS["INER"].start
ARM = COLUMNS["ARM"].start
VISC = COLUMNS["VISC"].start
TCP = COLUMNS["TCP"].start
TCM = COLUMNS["TCM"].start


#: Samples per block of the batch kernels' lanes (:mod:`fruitarm.kernels._soa`) and of a lane
#: table (:func:`lanes`); 16 measured best of 8, 16, 32 (AVX2 and AVX-512).
BLOCK: int = 16
#: The inertia's lower triangle as the mirror of its upper one: (column, the column it copies).
MIRROR: tuple[tuple[int, int], ...] = (
    (INER + 3, INER + 1),
    (INER + 6, INER + 2),
    (INER + 7, INER + 5),
)
#: The columns a batch over robots holds per robot (:func:`lanes`), in the order of their lane
#: tables: the mass, the centre of mass and the inertia's upper triangle (:data:`BODY`: its
#: diagonal first, its products Ixy, Ixz, Iyz last); the lengths (:data:`LENGTHS`) and the
#: armature and friction (:data:`MOTOR`) in tables of their own, held only for robots that
#: differ in them (robots that share them read the robot's).
BODY: tuple[int, ...] = (MASS, COM, COM + 1, COM + 2) + tuple(INER + e for e in (0, 4, 8, 1, 2, 5))
#: How many of :data:`BODY`'s columns a body table holds when every robot's products of inertia
#: are zero (the Puma's, the designer's arms'): the mass, the centre of mass and the inertia's
#: diagonal, 336 B per robot of six joints, not 480; the kernels read the products as 0.
DIAGONAL: int = BODY.index(INER + 8) + 1
LENGTHS: tuple[int, ...] = (A, D)
MOTOR: tuple[int, ...] = (ARM, VISC, TCP, TCM)


def _lane_of() -> tuple[int, ...]:
    out = [-1] * NCOL
    for cols in (BODY, LENGTHS, MOTOR):
        for k, c in enumerate(cols):
            out[c] = k
    return tuple(out)


#: ``LANE[c]``: where column ``c`` of a robot's row sits in its lane table (:data:`BODY`,
#: :data:`LENGTHS` or :data:`MOTOR`), -1 for the columns every robot of a batch shares.
LANE: tuple[int, ...] = _lane_of()


def lanes(X: np.ndarray, width: int) -> np.ndarray:
    """The (nb, n, K, width) lane table of N robots' (N, n, K) columns ``X``: block b, joint j,
    column k, lane l holds ``X[b * width + l, j, k]``; the last block is padded with the last
    robot (its lanes' results are never kept). A block of ``width`` robots is one contiguous
    piece of memory, so the kernels read a batch's robots as one stream.

    >>> X = np.arange(3 * 2 * 4.0).reshape(3, 2, 4)
    >>> T = lanes(X, 2); T.shape, bool(T[1, 1, 3, 0] == X[2, 1, 3]), bool(T[1, 0, 0, 1] == 16)
    ((2, 2, 4, 2), True, True)
    >>> bool(np.array_equal(unlanes(T, 3), X))
    True
    """
    N = X.shape[0]
    nb = -(-N // width)
    pad = np.concatenate([X, np.repeat(X[-1:], nb * width - N, axis=0)])
    return np.ascontiguousarray(pad.reshape((nb, width) + X.shape[1:]).transpose(0, 2, 3, 1))


def unlanes(T: np.ndarray, N: int) -> np.ndarray:
    """The (N, n, K) columns of the first N robots of the lane table ``T`` (:func:`lanes`)."""
    nb, n, K, width = T.shape
    return T.transpose(0, 3, 1, 2).reshape(nb * width, n, K)[:N]


def _eps0(x: np.ndarray) -> np.ndarray:
    """Constants within rounding of zero (cos(pi/2) = 6e-17) made exactly zero."""
    return np.where(np.abs(x) < 1e-15, 0.0, x)


def upper(I: np.ndarray) -> np.ndarray:
    """The (..., 3, 3) inertia tensors with their lower triangle the mirror of the upper one.

    The dynamics read the upper triangle (a :class:`~fruitarm.dh.Robot` accepts a tensor
    symmetric to 1e-9 relative), so the table holds exactly that symmetric tensor: the kernels
    that read all nine entries and the lanes, which read six, agree bit for bit.

    >>> I = np.array([[2.0, 0.1, 0.0], [0.1 + 1e-12, 3.0, 0.0], [0.0, 0.0, 4.0]])
    >>> bool(upper(I)[1, 0] == 0.1)
    True
    """
    iu = np.triu(I)
    return iu + np.swapaxes(np.triu(I, 1), -1, -2)


def pack(robot) -> np.ndarray:
    """The (n, NCOL) table of ``robot`` (a new writable float64 array)."""
    n = robot.n
    visc, tc = friction.coefficients(robot)
    values = {
        "CA": _eps0(np.cos(robot.alpha)),
        "SA": _eps0(np.sin(robot.alpha)),
        "A": robot.a,
        "D": robot.d,
        "OFF": robot.offset,
        "THETA": robot.theta,
        "PRIS": robot.prismatic,
        "MASS": robot.mass,
        "COM": robot.com,
        "INER": upper(robot.link_inertia).reshape(n, 9),
        "ARM": robot.armature,
        "VISC": visc,
        "TCP": tc[:, 0],
        "TCM": tc[:, 1],
    }
    P = np.zeros((n, NCOL))
    for name, cols in COLUMNS.items():
        P[:, cols] = np.reshape(values[name], (n, cols.stop - cols.start))
    return P
