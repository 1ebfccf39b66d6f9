"""URDF export of a standard D-H :class:`~fruitarm.dh.Robot` (issue 11, part 3).

:func:`to_urdf` writes a URDF document (a string), :func:`write_urdf` a file. The tree is

``world`` -(fixed ``base_joint`` = ``robot.base``)-> ``base_link`` (D-H frame 0)
-(``joint1``)-> ``link1`` -> ... -(``joint{n}``)-> ``link{n}`` -(fixed ``tool_joint``)-> ``tool``.

URDF moves a child by ``origin * motion(q)`` (a fixed placement, then the motion along the
joint's axis), whereas D-H link ``j`` moves first: ``A_j = Rz(theta_j) Tz(d_j) Tx(a_j)
Rx(alpha_j)``. So the URDF link ``link{j}`` is D-H frame ``j-1`` moved by joint ``j``, not D-H
frame ``j``:

- revolute: ``joint{j}`` origin ``= R_{j-1} Rz(offset_j)``, axis ``z``, ``rest_j = Tz(d_j)
  Tx(a_j) Rx(alpha_j)``;
- prismatic: origin ``= R_{j-1} Rz(theta_j) Tz(offset_j)``, axis ``z``, ``rest_j = Tx(a_j)
  Rx(alpha_j)``;

with ``R_0 = I`` and ``R_j = rest_j``: D-H frame ``j`` is ``link{j} * rest_j``. Link ``j``'s
inertial origin is ``rest_j * com_j`` turned as D-H frame ``j``, so its tensor is
``link_inertia[j]`` exactly as stored (a tensor with products of inertia is written in its
principal axes instead: the origin turned by its eigenvectors, the tensor diagonal, so no
reader has to diagonalise it; PyBullet's own Jacobi iteration would cost ~1e-11 of the
torques); ``tool_joint`` is ``rest_n * robot.tool``, which makes the
``tool`` frame's pose ``robot.fkine(q)`` (the same construction as :mod:`fruitarm.pinocchio`).

Physically impossible inertial parameters (:mod:`fruitarm.inertial`: a negative principal
moment, a broken triangle inequality ...) are refused, naming the link, the condition and the
numbers; ``allow_impossible=True`` writes them anyway and says so in the file's comment. Links
that carry only a frame (``base_link``, ``tool``, a massless link) get a zero-mass
``<inertial>``: a reader that fills in a missing one (PyBullet: 1 kg, unit inertia) would
otherwise add mass the robot has not.

The document carries MuJoCo's ``<mujoco><compiler .../></mujoco>`` extension
(:data:`MUJOCO_COMPILER`; Pinocchio, yourdfpy and PyBullet skip it) so MuJoCo keeps ``base_link``
and ``tool`` as bodies and the inertias as written.

What URDF cannot hold is named in an XML comment at the top of the document: gravity (URDF has
none; Pinocchio's default ``(0, 0, -9.81)`` m/s^2 in the world frame is fruitarm's default
``robot.gravity``), motor inertia ``Jm G^2`` (armature), and any friction that is not a
joint-side viscous damping ``damping * qd`` plus a symmetric Coulomb ``friction * sign(qd)``
opposing the motion (see :func:`fruitarm.dynamics.friction`): an asymmetric Coulomb pair, and
the ``"rtb8"`` terms of a negative gear ratio, which aid the motion. What does match is written
as ``<dynamics damping=... friction=...>`` (N m s/rad and N m, or N s/m and N at a prismatic
joint).

Limits: a revolute joint with ``qlim = (-inf, inf)`` is ``continuous`` (Pinocchio then uses a
``(cos, sin)`` pair for that joint in ``q``); any other infinite bound is written as
``+-UNBOUNDED``. fruitarm has no torque or speed limits; URDF requires them, so ``effort`` and
``velocity`` default to :data:`UNLIMITED` (named in the comment).
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .dh import Robot
from .friction import MODELS as FRICTION_MODELS
from .friction import coefficients as friction_coefficients
from .inertial import ImpossibleInertiaError
from .kinematics import joint_placements
from .se3 import homogeneous

__all__ = ["joint_friction", "rpy", "to_urdf", "UNBOUNDED", "UNLIMITED", "write_urdf"]

#: MuJoCo's URDF extension (other readers skip it): keep every link a body (``base_link`` and
#: ``tool`` would be fused into their parents) and the inertias as written (no rebalancing).
MUJOCO_COMPILER = (
    '<mujoco><compiler fusestatic="false" balanceinertia="false" inertiafromgeom="false"'
    ' discardvisual="true"/></mujoco>'
)
#: Written for ``effort`` (N m or N) and ``velocity`` (rad/s or m/s) when none is given.
UNLIMITED = 1e6
#: Written for an infinite joint bound that ``continuous`` cannot express (rad or m).
UNBOUNDED = 1e6
#: Characters XML 1.0 cannot hold, and control characters a name should not hold.
_BAD_CHARS = re.compile("[\x00-\x1f\x7f\ud800-\udfff\ufffe\uffff]")


def _f(x) -> str:
    """Shortest round-trip text of a float, without ``-0.0``."""
    return repr(float(x) + 0.0)


def _vec(v) -> str:
    return " ".join(_f(x) for x in v)


def rpy(R) -> np.ndarray:
    """URDF roll-pitch-yaw of a rotation, ``R = Rz(yaw) Ry(pitch) Rx(roll)``: (3, 3) -> (3,) rad.

    Exact to rounding also at and near ``pitch = +-pi/2`` (gimbal lock): yaw is taken from the
    first column, then roll from what remains, so the product reproduces ``R``.

    >>> from fruitarm.se3 import rotx, roty, rotz
    >>> rpy(rotz(0.5) @ roty(0.2) @ rotx(0.3)).round(12).tolist()
    [0.3, 0.2, 0.5]
    """
    R = np.asarray(R, dtype=float)
    cp = np.hypot(R[0, 0], R[1, 0])
    pitch = np.arctan2(-R[2, 0], cp)
    yaw = np.arctan2(R[1, 0], R[0, 0]) if cp > 1e-300 else 0.0
    cy, sy, c, s = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    Rzy = np.array([[cy * c, -sy, cy * s], [sy * c, cy, sy * s], [-s, 0.0, c]])
    M = Rzy.T @ R  # Rx(roll), up to rounding
    roll = np.arctan2(M[2, 1] - M[1, 2], M[1, 1] + M[2, 2])
    return np.array([roll, pitch, yaw])


def _origin(T: np.ndarray) -> str:
    return f'<origin xyz="{_vec(T[:3, 3])}" rpy="{_vec(rpy(T[:3, :3]))}"/>'


def _check_name(name) -> str:
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, got {type(name).__name__} {name!r}")
    bad = _BAD_CHARS.search(name)
    if bad:
        raise ValueError(
            f"name must not hold control or non-XML characters, got {bad.group()!r} "
            f"at index {bad.start()} of {name!r}"
        )
    if not name.strip():
        raise ValueError(f"name must be a non-empty robot name, got {name!r}")
    return name


def _per_joint(value, n: int, what: str) -> np.ndarray:
    v = (
        np.broadcast_to(np.asarray(value, dtype=float), (n,))
        if np.ndim(value) == 0
        else np.asarray(value, dtype=float)
    )
    if v.shape != (n,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ValueError(f"{what} must be a finite value > 0 or {n} of them, got {value!r}")
    return v


def joint_friction(robot: Robot) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """The joint-side ``damping`` and ``friction`` URDF can hold, and notes on what it cannot.

    ``damping`` (n,) N m s/rad (N s/m): ``tau = damping * qd`` opposing the motion;
    ``friction`` (n,) N m (N): a symmetric Coulomb ``friction * sign(qd)``. Where
    :func:`fruitarm.dynamics.friction` is not of that form the entry is 0 and a note says why.

    >>> from fruitarm import dh_robot
    >>> r = dh_robot([0], [1], [0], B=[0.01], Tc=[[0.2, -0.2]], G=[-10.0])
    >>> damping, friction, notes = joint_friction(r)
    >>> damping.round(12).tolist(), friction.round(12).tolist(), notes
    ([1.0], [2.0], [])
    """
    k_visc, k_coul = friction_coefficients(robot)
    damping, friction, notes = np.zeros(robot.n), np.zeros(robot.n), []
    for j in range(robot.n):
        joint = f"joint{j + 1}"
        if k_visc[j] >= 0:
            damping[j] = k_visc[j]
        else:
            notes.append(
                f"{joint}: viscous term {_f(k_visc[j])} * qd aids the motion "
                f"(friction_model {robot.friction_model!r}, G = {_f(robot.G[j])})"
            )
        up, down = k_coul[j]
        if up >= 0 and np.isclose(down, -up, rtol=1e-12, atol=0.0):
            friction[j] = up
        elif up != 0 or down != 0:
            kind = "is asymmetric" if up >= 0 >= down else "aids the motion"
            notes.append(
                f"{joint}: Coulomb {_f(up)} for qd > 0, {_f(down)} for qd < 0 {kind} "
                f"(friction_model {robot.friction_model!r}, G = {_f(robot.G[j])})"
            )
    return damping, friction, notes


def _comment(robot: Robot, notes: list[str], effort, velocity, impossible=()) -> list[str]:
    lines = [
        "Written by fruitarm.urdf from a standard D-H model; frame 'tool' is fkine(q).",
    ]
    if impossible:
        lines.append(
            "WARNING: physically impossible inertial parameters, written on request "
            "(allow_impossible=True); simulators may refuse or alter them:"
        )
        lines += [f"  {f.message}" for f in impossible]
    lines += [
        "link{j} is D-H frame j-1 moved by joint j; D-H frame j = link{j} Tz(d) Tx(a) "
        "Rx(alpha) (Tx(a) Rx(alpha) at a prismatic joint).",
        f"Not held by URDF: gravity, the world-frame acceleration g = ({_vec(robot.gravity)})"
        " m/s^2 (Pinocchio's default is 0 0 -9.81).",
    ]
    if np.any(robot.Jm != 0):
        lines.append(
            "Not held by URDF: armature (motor rotor inertia at the joint, Jm G^2, "
            "kg m^2; kg at a prismatic joint):"
        )
        lines += [
            f"  joint{j + 1}: Jm = {_f(robot.Jm[j])} G = {_f(robot.G[j])} "
            f"armature = {_f(robot.armature[j])}"
            for j in range(robot.n)
        ]
    note = FRICTION_MODELS[robot.friction_model].note
    if note and np.any(robot.B != 0):
        lines.append(note)
    if notes:
        lines.append("Not held by URDF (friction):")
        lines += [f"  {note}" for note in notes]
    if np.any(effort == UNLIMITED) or np.any(velocity == UNLIMITED):
        lines.append(f"effort/velocity {_f(UNLIMITED)} means no limit (fruitarm models none).")
    if np.any(np.isinf(robot.qlim)):
        lines.append(
            f"An infinite joint limit is 'continuous' (revolute, both bounds) or "
            f"+-{_f(UNBOUNDED)}."
        )
    text = "\n       ".join(line.replace("--", "- -") for line in lines)
    return [f"  <!-- {text} -->"]


def _joint(
    robot: Robot,
    j: int,
    origin: np.ndarray,
    parent: str,
    effort: float,
    velocity: float,
    damping: float,
    friction: float,
) -> list[str]:
    lo, hi = robot.qlim[j]
    if robot.prismatic[j]:
        kind = "prismatic"
    else:
        kind = "continuous" if np.isneginf(lo) and np.isposinf(hi) else "revolute"
    limit = f'effort="{_f(effort)}" velocity="{_f(velocity)}"'
    if kind != "continuous":
        lo, hi = (-UNBOUNDED if np.isinf(lo) else lo), (UNBOUNDED if np.isinf(hi) else hi)
        limit = f'lower="{_f(lo)}" upper="{_f(hi)}" ' + limit
    out = [
        f'  <joint name="joint{j + 1}" type="{kind}">',
        f'    <parent link="{parent}"/>',
        f'    <child link="link{j + 1}"/>',
        f"    {_origin(origin)}",
        '    <axis xyz="0 0 1"/>',
        f"    <limit {limit}/>",
    ]
    if damping or friction:
        out.append(f'    <dynamics damping="{_f(damping)}" friction="{_f(friction)}"/>')
    return out + ["  </joint>"]


_ZERO_INERTIAL = [
    "    <inertial>",
    '      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>',
    '      <mass value="0.0"/>',
    '      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>',
    "    </inertial>",
]


def _link(name: str, robot: Robot | None = None, j: int = 0, rest=None) -> list[str]:
    """A ``<link>``: the world has no inertial; a frame-only link (``base_link``, ``tool``, a
    massless link) a zero-mass one, so no reader gives it a default mass (PyBullet: 1 kg)."""
    if name == "world":
        return [f'  <link name="{name}"/>']
    if robot is None or (robot.mass[j] == 0 and not np.any(robot.link_inertia[j])):
        return [f'  <link name="{name}">', *_ZERO_INERTIAL, "  </link>"]
    T = rest.copy()
    T[:3, 3] = rest[:3, :3] @ robot.com[j] + rest[:3, 3]
    I = robot.link_inertia[j]
    if np.any(I != np.diag(np.diag(I))):  # a full tensor: written in its principal axes
        w, V = np.linalg.eigh(I)
        V[:, 0] *= np.sign(np.linalg.det(V))  # a rotation
        T[:3, :3] = rest[:3, :3] @ V
        I = np.diag(w)
    inertia = " ".join(
        f'i{k}="{_f(I[a, b])}"'
        for k, (a, b) in {
            "xx": (0, 0),
            "xy": (0, 1),
            "xz": (0, 2),
            "yy": (1, 1),
            "yz": (1, 2),
            "zz": (2, 2),
        }.items()
    )
    return [
        f'  <link name="{name}">',
        "    <inertial>",
        f"      {_origin(T)}",
        f'      <mass value="{_f(robot.mass[j])}"/>',
        f"      <inertia {inertia}/>",
        "    </inertial>",
        "  </link>",
    ]


def to_urdf(
    robot: Robot,
    name: str | None = None,
    *,
    effort=UNLIMITED,
    velocity=UNLIMITED,
    allow_impossible: bool = False,
) -> str:
    """The URDF document of a D-H robot (a ``str``); see the module docstring for the mapping.

    Parameters
    ----------
    robot : Robot
        Any standard D-H robot (revolute and prismatic joints, base and tool transforms).
    name : str, optional
        The ``<robot name=...>``, XML-escaped; default ``robot.name``.
    effort, velocity : float or (n,) array, optional
        Joint limits URDF requires (N m or N; rad/s or m/s), > 0; default :data:`UNLIMITED`.
    allow_impossible : bool, optional
        A robot whose links are not physically possible (:meth:`Robot.inertial_findings`) is
        refused with :class:`~fruitarm.inertial.ImpossibleInertiaError` (a ``ValueError``
        naming each link, condition and number) unless this is True; then it is written and
        the file's comment says so and lists the findings.

    Returns
    -------
    str
        The URDF; frame ``tool`` placed at ``robot.fkine(q)``; links ``link1 ... link{n}``.

    Examples
    --------
    >>> from fruitarm import puma560
    >>> xml = to_urdf(puma560(), name="puma <thesis>")
    >>> xml.splitlines()[1], xml.count('type="continuous"'), "armature" in xml
    ('<robot name="puma &lt;thesis&gt;">', 3, True)
    """
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a fruitarm.dh.Robot, got {type(robot).__name__}")
    name = _check_name(robot.name if name is None else name)
    for key in ("base", "tool"):
        homogeneous(getattr(robot, key), f"robot.{key}")
    effort = _per_joint(effort, robot.n, "effort")
    velocity = _per_joint(velocity, robot.n, "velocity")
    impossible = robot.inertial_findings()
    if impossible and not allow_impossible:
        raise ImpossibleInertiaError(impossible, f"robot {robot.name!r}")
    damping, friction, notes = joint_friction(robot)
    out = ['<?xml version="1.0"?>', f"<robot name={quoteattr(name)}>"]
    out += _comment(robot, notes, effort, velocity, impossible)
    out += [f"  {MUJOCO_COMPILER}"]
    out += _link("world") + _link("base_link")
    out += [
        '  <joint name="base_joint" type="fixed">',
        '    <parent link="world"/>',
        '    <child link="base_link"/>',
        f"    {_origin(robot.base)}",
        "  </joint>",
    ]
    parent = "base_link"
    origins, rests = joint_placements(robot)
    for j in range(robot.n):
        out += _joint(
            robot, j, origins[j], parent, effort[j], velocity[j], damping[j], friction[j]
        )
        out += _link(f"link{j + 1}", robot, j, rests[j])
        parent = f"link{j + 1}"
    out += [
        '  <joint name="tool_joint" type="fixed">',
        f'    <parent link="{parent}"/>',
        '    <child link="tool"/>',
        f"    {_origin(rests[-1] @ robot.tool)}",
        "  </joint>",
    ]
    out += _link("tool") + ["</robot>", ""]
    return "\n".join(out)


def write_urdf(robot: Robot, path, name: str | None = None, **kw) -> Path:
    """Write :func:`to_urdf` to ``path`` atomically (a temporary file beside it, then rename).

    A reader never sees a half-written file; an existing file keeps its permissions, a new one
    gets ``rw-r--r--``. ``kw`` (``effort``, ``velocity``, ``allow_impossible``) go to
    :func:`to_urdf`. Returns the path.

    >>> import tempfile, pathlib; from fruitarm import puma560
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = write_urdf(puma560(), pathlib.Path(tmp) / "puma.urdf")
    ...     p.name, p.read_text().count("<joint ")
    ('puma.urdf', 8)
    """
    text = to_urdf(robot, name, **kw)  # errors before anything is written
    path = Path(os.fspath(path))
    folder = path.parent
    if not folder.is_dir():
        raise FileNotFoundError(f"path {str(path)!r}: folder {str(folder)!r} does not exist")
    mode = path.stat().st_mode & 0o7777 if path.exists() else 0o644
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
