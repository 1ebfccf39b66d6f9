"""Closed-form inverse kinematics of an arm of Puma geometry (thesis chapter 3, "Inverse Kinematics
for Puma 560"; Paul & Zhang 1986, as the Toolbox's ``ikine560``/``ikine6s`` solve it).

**Puma geometry** (standard D-H, six revolute joints), derived here for any link lengths:

========  =======  =====  =========================================================
link      alpha    a      d
========  =======  =====  =========================================================
1         +-90 deg 0      d1 (base height, any)
2         0        a2!=0  d2 \\  shoulder offset D = d2 + d3 (z1 and z2 are parallel):
3         +-90 deg a3     d3 /  the thesis puts it on link 2, the Toolbox model on link 3
4         +-90 deg 0      d4 (forearm length; a3 and d4 not both 0)
5         -alpha4  0      0       (spherical wrist: axes 4, 5, 6 meet in one point)
6         any      a6     d6 (tool length; link-6 constants are absorbed like a tool)
========  =======  =====  =========================================================

The signs of alpha1 and alpha3 may be chosen independently (the Puma has +90/-90), joint offsets
are allowed, and ``robot.base`` / ``robot.tool`` are undone first.

**Derivation.** With ``T' = Tz(-d1) base^-1 T tool^-1 (Tz(d6) Tx(a6) Rx(alpha6))^-1`` the wrist
centre is ``w = T'[:3, 3]``. In frame 1 the wrist centre is ``(Rz(theta2) (u, v), D)`` with
``u = a2 + a3 c3 + s_3 d4 s3``, ``v = a3 s3 - s_3 d4 c3`` (``s_j = sin alpha_j``), so

- shoulder: ``r sin(theta1 - phi) = s_1 D`` with ``(r, phi)`` the polar form of ``(wx, wy)``;
  ``X = cos(theta1) wx + sin(theta1) wy``, ``Y = s_1 wz`` are the wrist centre in the arm plane;
- elbow: ``a3 c3 + s_3 d4 s3 = (X^2 + Y^2 - a2^2 - a3^2 - d4^2) / (2 a2)``;
- ``theta2 = atan2(Y, X) - atan2(v, u)``;
- wrist: ``R3^T R' = Rz(theta4) Ry(-s_4 theta5) Rz(theta6)``, ZYZ Euler angles.

**Rows** of the result, ``row = 4*shoulder + 2*elbow + wrist``:

===  ========  =====  =======
row  shoulder  elbow  wrist
===  ========  =====  =======
0    left      up     noflip
1    left      up     flip
2    left      down   noflip
3    left      down   flip
4    right     up     noflip
5    right     up     flip
6    right     down   noflip
7    right     down   flip
===  ========  =====  =======

The labels are the Robotics Toolbox's letters ``l``/``r``, ``u``/``d``, ``n``/``f`` with the
Toolbox's meaning and its default ``"lun"`` (row 0 here). Checked against the source of the
MATLAB Toolbox's ``ikine6s`` (Puma case, releases 9-10; ``ikine560`` of releases 7-8 solves the
same Paul & Zhang equations; issue 12 found its ``'lun'`` to be ``left/up/noflip`` on 500 poses)
and of ``Puma560.ikine_a`` in Robotics Toolbox for Python (the ``config_validate`` releases; an
earlier one negated the elbow sign for ``'r'`` instead of ``'l'``, swapping its ``u`` and ``d``).
Each label is a geometric property of the solution's frames:

- right arm: seen from above, the wrist centre lies to the right of the trunk axis z0 for an
  observer at the shoulder facing the reach: ``z0 . (o x w) > 0`` with ``o = D z1`` the shoulder
  offset and ``w`` the wrist centre, both from the shoulder (``s_1 D X > 0`` in frame 1).
  With ``alpha1 = +90 deg`` and ``D > 0`` (the Puma 560) that is
  ``theta1 = phi + asin(s_1 D / r)`` (``X >= 0``, the Toolbox's ``'r'``); left is
  ``theta1 = phi + pi - asin(s_1 D / r)``. Without an offset (``D = 0``) right is ``X >= 0``, as
  the Toolbox's ``'r'`` formula with ``d3 = 0``;
- up: the elbow (origin of frame 2) lies above the line from the shoulder to the wrist centre,
  along +z0 of the base frame, for either arm;
- noflip: the ZYZ middle angle ``b`` of ``R3^T R'`` lies in ``[0, pi]`` (the Toolbox's
  ``tr2eul`` without ``'flip'``), i.e. joint 6's axis z5 leans along +x4 (``z5 . x4 >= 0``);
  ``theta5 = -s_4 b``, so ``theta5 <= 0`` on the Puma 560 (``alpha4 = +90 deg``);
  flip: ``(theta4 + pi, -theta5, theta6 + pi)``.

A row is all-NaN when its branch cannot reach the pose (wrist centre closer to the z0 axis than
the shoulder offset, or beyond / inside the elbow's reach): the only NaN this function returns.

**Singular wrist** (``sin theta5 = 0``, axes 4 and 6 aligned; tested as
``hypot(M02, M12) < SINGULAR``): ``theta4 = 0`` is chosen and ``theta6`` takes the whole rotation,
as the Toolbox's ``ikine6s`` (via ``tr2eul``) does; the flip rows then equal the noflip rows.
A singular shoulder (wrist centre on z0 and ``D = 0``) gives ``theta1 = 0`` (right) and ``pi``.

Angles are returned as joint coordinates ``q = theta - offset``, wrapped to ``(-pi, pi]``.
"""

from __future__ import annotations

import numpy as np

from .checks import homogeneous, like

__all__ = [
    "branch_index",
    "BRANCHES",
    "CHUNK",
    "ikine_all",
    "ikine_config",
    "puma_geometry",
    "SINGULAR",
    "wrap",
]

#: ``hypot(M02, M12)`` below which the wrist is treated as singular (``theta4 = 0``).
SINGULAR = 1e-12
_ANG = 1e-9  # rad, tolerance on the twist pattern
_LEN = 1e-12  # m, tolerance on lengths that must be zero
_EDGE = 1e-12  # relative slack on asin/acos arguments at the edge of the workspace
#: Branch labels of the eight rows, in order.
BRANCHES = tuple(
    f"{s}/{e}/{w}" for s in ("left", "right") for e in ("up", "down") for w in ("noflip", "flip")
)


def wrap(x) -> np.ndarray:
    """Angles wrapped to ``(-pi, pi]``.

    >>> wrap([np.pi, -np.pi, 3 * np.pi / 2]).round(4).tolist()
    [3.1416, 3.1416, -1.5708]
    """
    x = np.asarray(x, dtype=float)
    w = x - (2.0 * np.pi) * np.ceil((x - np.pi) * (0.5 / np.pi))  # (ceil is faster than mod)
    return np.where(w <= -np.pi, w + 2.0 * np.pi, np.where(w > np.pi, w - 2.0 * np.pi, w))


def puma_geometry(robot) -> dict[str, float]:
    """The parameters of a Puma-geometry robot, or ValueError naming what breaks the pattern.

    Returns ``s1, s3, s4`` (sines of alpha1, alpha3, alpha4), ``d1, D = d2 + d3, a2, a3, d4`` (m).

    >>> g = puma_geometry(__import__("fruitarm").puma560())
    >>> g["D"], g["a2"], g["s1"], g["s4"]
    (0.15005, 0.4318, 1.0, 1.0)
    """
    name = f"robot {robot.name!r} is not of Puma geometry"
    if robot.n != 6:
        raise ValueError(f"{name}: it has n={robot.n} joints, Puma geometry needs 6")
    if np.any(robot.prismatic):
        j = int(np.flatnonzero(robot.prismatic)[0]) + 1
        raise ValueError(f"{name}: joint {j} is prismatic, all six must be revolute")
    al, a, d = robot.alpha, robot.a, robot.d
    for j in (0, 2, 3):
        if abs(np.cos(al[j])) > _ANG:
            raise ValueError(
                f"{name}: alpha{j + 1} = {np.degrees(al[j]):.6g} deg, must be +-90 deg"
            )
    if abs(np.sin(al[1])) > _ANG or np.cos(al[1]) < 0:
        raise ValueError(
            f"{name}: alpha2 = {np.degrees(al[1]):.6g} deg, must be 0 (z1 parallel to z2)"
        )
    if abs(np.sin(al[4]) + np.sin(al[3])) > _ANG or abs(np.cos(al[4])) > _ANG:
        raise ValueError(
            f"{name}: alpha5 = {np.degrees(al[4]):.6g} deg, must be -alpha4 = "
            f"{-np.degrees(al[3]):.6g} deg (spherical wrist)"
        )
    for j, arr, what in ((0, a, "a"), (3, a, "a"), (4, a, "a"), (4, d, "d")):
        if abs(arr[j]) > _LEN:
            raise ValueError(
                f"{name}: {what}{j + 1} = {arr[j]:.6g} m, must be 0"
                + (" (no link-1 length)" if j == 0 else " (spherical wrist)")
            )
    if abs(a[1]) <= _LEN:
        raise ValueError(f"{name}: a2 = {a[1]:.6g} m, the upper arm must have a length")
    if np.hypot(a[2], d[3]) <= _LEN:
        raise ValueError(
            f"{name}: a3 = {a[2]:.6g} m and d4 = {d[3]:.6g} m, the forearm must have a length"
        )
    return {
        "s1": float(np.sign(np.sin(al[0]))),
        "s3": float(np.sign(np.sin(al[2]))),
        "s4": float(np.sign(np.sin(al[3]))),
        "d1": float(d[0]),
        "D": float(d[1] + d[2]),
        "a2": float(a[1]),
        "a3": float(a[2]),
        "d4": float(d[3]),
    }


def _wrist_rotation(g: dict, th1: np.ndarray, th23: np.ndarray, R: np.ndarray):
    """Rows of ``M = R3^T R' = Rx(-alpha3) Rz(-theta2-theta3) Rx(-alpha1) Rz(-theta1) R'``.

    th1 (N, 2), th23 (N, 2, 2), R (N, 3, 3) -> three rows, each (N, 2, 2, 3). The twists are
    +-90 deg, so ``Rx(-alpha)`` only swaps rows with a sign (no matrix products).
    """
    c1, s1 = np.cos(th1)[..., None], np.sin(th1)[..., None]
    R0, R1, R2 = R[:, None, 0], R[:, None, 1], R[:, None, 2]
    A0, A1 = c1 * R0 + s1 * R1, c1 * R1 - s1 * R0  # Rz(-theta1) R'
    B0, B1, B2 = A0, np.broadcast_to(g["s1"] * R2, A0.shape), -g["s1"] * A1  # Rx(-alpha1)
    c, s = np.cos(th23)[..., None], np.sin(th23)[..., None]
    B0, B1, B2 = B0[:, :, None], B1[:, :, None], B2[:, :, None]
    C0, C1 = c * B0 + s * B1, c * B1 - s * B0  # Rz(-theta23)
    return C0, np.broadcast_to(g["s3"] * B2, C0.shape), -g["s3"] * C1  # Rx(-alpha3)


def _asin_acos(x: np.ndarray, fn) -> np.ndarray:
    """``asin``/``acos`` with a little slack at +-1; NaN beyond it."""
    ok = np.abs(x) <= 1.0 + _EDGE
    with np.errstate(invalid="ignore"):
        return np.where(ok, fn(np.clip(x, -1.0, 1.0)), np.nan)


def _wrist_frame(robot, T: np.ndarray, d1: float) -> np.ndarray:
    """``T' = Tz(-d1) base^-1 T tool^-1 Tt^-1`` with ``Tt = Tz(d6) Tx(a6) Rx(alpha6)``,
    (N, 4, 4)."""
    ca, sa = np.cos(robot.alpha[5]), np.sin(robot.alpha[5])
    Tt = np.array(
        [[1, 0, 0, robot.a[5]], [0, ca, -sa, 0], [0, sa, ca, robot.d[5]], [0, 0, 0, 1.0]]
    )
    Tp = np.linalg.inv(robot.base) @ T @ np.linalg.inv(Tt @ robot.tool)
    Tp[:, 2, 3] -= d1
    return Tp


def _arm(g: dict, w: np.ndarray):
    """theta1 (N,2), theta2 and theta3 (N,2,2) from wrist centres ``w`` (N, 3)."""
    wx, wy, wz = w[:, 0], w[:, 1], w[:, 2]
    r = np.hypot(wx, wy)
    phi = np.arctan2(wy, wx)
    sD = g["s1"] * g["D"]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(r > 0, sD / r, np.where(abs(sD) <= _LEN, 0.0, np.inf))
    gam = _asin_acos(ratio, np.arcsin)
    th1 = np.stack([phi + gam, phi + np.pi - gam], axis=1)  # (N, 2) X >= 0, X <= 0
    X = np.cos(th1) * wx[:, None] + np.sin(th1) * wy[:, None]  # (N, 2)
    Y = np.broadcast_to((g["s1"] * wz)[:, None], X.shape)
    a2, a3, d4 = g["a2"], g["a3"], g["d4"]
    rho = np.hypot(a3, d4)
    K = (X**2 + Y**2 - a2**2 - a3**2 - d4**2) / (2.0 * a2)
    delta = _asin_acos(K / rho, np.arccos)  # (N, 2), in [0, pi]
    beta = np.arctan2(g["s3"] * d4, a3)
    up = g["s1"] * np.sign(a2) * np.array([1.0, -1.0])  # sign for X >= 0, X <= 0
    th3 = beta - np.stack([up * delta, -up * delta], axis=2)  # (N, 2, 2) up, down
    s3, c3 = np.sin(th3), np.cos(th3)
    u = a2 + a3 * c3 + g["s3"] * d4 * s3
    v = a3 * s3 - g["s3"] * d4 * c3
    th2 = np.arctan2(Y, X)[..., None] - np.arctan2(v, u)
    return th1, th2, th3


def _wrist(g: dict, M0, M1, M2):
    """theta4, theta5, theta6 (..., 2) noflip/flip from the rows of
    ``M = R3^T R' = Rz(t4) Ry(-s4 t5) Rz(t6)`` (ZYZ Euler angles, as the Toolbox's ``tr2eul``)."""
    m02, m12 = M0[..., 2, None], M1[..., 2, None]
    sing = np.hypot(m02, m12) < SINGULAR
    eps = np.array([-g["s4"], g["s4"]])  # sign of the ZYZ middle angle: theta5 >= 0, <= 0
    t4 = np.where(sing, 0.0, np.arctan2(eps * m12, eps * m02))
    c4, s4 = np.cos(t4), np.sin(t4)
    b = np.arctan2(c4 * m02 + s4 * m12, M2[..., 2, None])  # ZYZ middle angle
    t6 = np.arctan2(
        -s4 * M0[..., 0, None] + c4 * M1[..., 0, None],
        -s4 * M0[..., 1, None] + c4 * M1[..., 1, None],
    )
    return t4, -g["s4"] * b, t6


def _order(g: dict) -> tuple[list[int], list[int]]:
    """Which computed shoulder (``X >= 0``, ``X <= 0``) and wrist (``theta5 >= 0``, ``<= 0``)
    solutions are (left, right) and (noflip, flip), by the definitions of the module docstring."""
    shoulder = [1, 0] if g["s1"] * g["D"] > -_LEN else [0, 1]  # X >= 0 is right unless s1 D < 0
    wrist = [1, 0] if g["s4"] > 0 else [0, 1]  # noflip: s4 theta5 <= 0
    return shoulder, wrist


def ikine_all(robot, T) -> np.ndarray:
    """Every closed-form inverse-kinematics solution of a Puma-geometry robot.

    T: (4, 4) or (N, 4, 4) end-effector pose(s) in the world frame (including ``robot.base`` and
    ``robot.tool``) -> q: (8, 6) or (N, 8, 6) rad, joint coordinates wrapped to ``(-pi, pi]``, one
    row per branch in the order of :data:`BRANCHES` (see the module docstring); a row is all-NaN
    when that branch cannot reach the pose. Vectorised over N (no loop over poses).

    Raises ValueError if the robot is not of Puma geometry, naming the parameter that breaks it,
    or if ``T`` has the wrong shape, is not finite or is not a rigid transform
    (:func:`fruitarm.checks.homogeneous`); :class:`fruitarm.checks.NotRealError` for complex,
    string or object input.

    >>> from fruitarm import puma560, QREADY
    >>> from fruitarm.kinematics import fkine
    >>> r = puma560()
    >>> Q = ikine_all(r, fkine(r, QREADY))
    >>> BRANCHES[6], (Q[6].round(4) + 0.0).tolist()
    ('right/down/noflip', [0.0, -0.7854, 0.7854, 0.0, 0.0, 0.0])
    >>> bool(np.allclose(fkine(r, Q), fkine(r, QREADY)))
    True
    """
    g = puma_geometry(robot)
    T, single = homogeneous(T, "T")
    N = T.shape[0]
    if N <= CHUNK:
        return like(_solve_all(robot, g, T), single)
    out = np.empty((N, 8, 6))
    for k in range(0, N, CHUNK):  # bounded memory: ~3 kB of temporaries a pose
        out[k : k + CHUNK] = _solve_all(robot, g, T[k : k + CHUNK])
    return out


#: Poses solved at once by :func:`ikine_all` (its temporaries are ~7x the output per pose).
CHUNK = 16384


def _solve_all(robot, g, T) -> np.ndarray:
    """The (N, 8, 6) solutions of checked poses T (N, 4, 4)."""
    Tp = _wrist_frame(robot, T, g["d1"])
    th1, th2, th3 = _arm(g, Tp[:, :3, 3])
    t4, t5, t6 = _wrist(g, *_wrist_rotation(g, th1, th2 + th3, Tp[:, :3, :3]))
    N = T.shape[0]
    theta = np.empty((N, 2, 2, 2, 6))
    theta[..., 0] = th1[:, :, None, None]
    theta[..., 1] = th2[..., None]
    theta[..., 2] = th3[..., None]
    theta[..., 3], theta[..., 4], theta[..., 5] = t4, t5, t6
    shoulder, wrist = _order(g)
    theta = theta[:, shoulder][:, :, :, wrist]
    q = wrap(theta.reshape(N, 8, 6) - robot.offset)
    q[np.any(np.isnan(q), axis=-1)] = np.nan
    return q


_LETTERS = {
    "l": ("shoulder", 0),
    "r": ("shoulder", 1),
    "u": ("elbow", 0),
    "d": ("elbow", 1),
    "n": ("wrist", 0),
    "f": ("wrist", 1),
}


def branch_index(config: str) -> int:
    """Row of :func:`ikine_all` for a configuration: a label of :data:`BRANCHES`
    (``"left/down/noflip"``) or the Toolbox's letters with the Toolbox's meaning (``"ldn"``:
    ``l``/``r`` left/right arm, ``u``/``d`` elbow up/down, ``n``/``f`` wrist noflip/flip; see the
    module docstring). A missing letter takes the Toolbox's default of its pair, ``l``, ``u``,
    ``n`` (``ikine6s``/``ikine560`` and ``ikine_a`` default to ``"lun"``, row 0).

    >>> branch_index("left/down/noflip"), branch_index("ldn"), branch_index("rf"), branch_index("")
    (2, 2, 5, 0)
    """
    if not isinstance(config, str):
        raise ValueError(f"config must be a string, got {config!r}")
    if config in BRANCHES:
        return BRANCHES.index(config)
    choice = {"shoulder": 0, "elbow": 0, "wrist": 0}
    seen = set()
    for ch in config.lower():
        if ch not in _LETTERS or _LETTERS[ch][0] in seen:
            raise ValueError(
                f"unknown configuration {config!r}: use one of {', '.join(BRANCHES)} "
                "or letters from l|r, u|d, n|f (at most one of each pair)"
            )
        part, value = _LETTERS[ch]
        seen.add(part)
        choice[part] = value
    return 4 * choice["shoulder"] + 2 * choice["elbow"] + choice["wrist"]


def ikine_config(robot, T, config: str = "lun") -> np.ndarray:
    """The closed-form solution of one configuration (see :func:`branch_index`), e.g. the
    Toolbox's ``ikine6s(T, 'lun')`` / ``ikine_a(T, "lun")``.

    T: (4, 4) or (N, 4, 4) -> q: (6,) or (N, 6) rad. Raises ValueError naming the first pose that
    branch cannot reach and how many of the eight branches reach that pose (no silent NaN here).

    >>> from fruitarm import puma560, QREADY
    >>> from fruitarm.kinematics import fkine
    >>> r = puma560()
    >>> (ikine_config(r, fkine(r, QREADY), "rdn").round(4) + 0.0).tolist()
    [0.0, -0.7854, 0.7854, 0.0, 0.0, 0.0]
    """
    k = branch_index(config)
    Q = ikine_all(robot, T)
    Q3 = Q.reshape(-1, len(BRANCHES), Q.shape[-1])  # (N, 8, 6)
    bad = np.flatnonzero(np.isnan(Q3[:, k, 0]))
    if bad.size:
        i = int(bad[0])
        reach = int(np.count_nonzero(~np.isnan(Q3[i, :, 0])))
        where = "T" if Q.ndim == 2 else f"T[{i}]"
        raise ValueError(
            f"{where} is out of reach for configuration {config!r} = {BRANCHES[k]!r} "
            f"({reach} of {len(BRANCHES)} branches reach it)"
        )
    return Q[..., k, :]
