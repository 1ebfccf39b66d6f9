"""The standard Denavit-Hartenberg serial-link model (thesis section "Manipulator Kinematics").

A :class:`Robot` is a frozen value: D-H parameters, joint limits, inertial parameters and motor
parameters of ``n`` links, stored as read-only arrays (one entry per link). Algorithms live in
:mod:`fruitarm.kinematics` and :mod:`fruitarm.dynamics`; the methods here only forward to them.
Variants are made with :meth:`Robot.replace` (``dataclasses.replace``), never by mutation.

Conventions (SI units, radians):

- link ``j`` transform (eq. 2-2): ``A_j = Rz(theta_j) Tz(d_j) Tx(a_j) Rx(alpha_j)`` with
  ``theta_j = q_j + offset_j`` (``d_j`` constant) for a revolute joint and ``d_j = q_j + offset_j``
  (``theta_j`` constant, field ``theta``) for a prismatic one, as the Toolbox's ``Link``;
- ``com[j]`` is the centre of mass in frame ``j``; ``link_inertia[j]`` the 3x3 inertia tensor about
  the
  centre of mass in frame ``j`` (input order ``[Ixx Iyy Izz Ixy Iyz Ixz]`` as in the Toolbox);
- motor data as the Robotics Toolbox stores it: rotor inertia ``Jm``, gear ratio ``G`` (signed),
  viscous ``B`` and Coulomb ``Tc = (Tc+, Tc-)`` friction, all referred to the motor;
- ``gravity`` is the gravitational acceleration in the world frame (the one ``base`` places the
  robot in), default ``(0, 0, -9.81)`` (the Toolbox's ``gravity = [0 0 9.81]`` describes the same
  field as an upward base acceleration).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from . import dynamics, friction, ik, inertial, kinematics
from .checks import homogeneous, reals

__all__ = ["dh_robot", "inertia_tensor", "Robot"]


def _ro(x, shape=None, name="array") -> np.ndarray:
    """A read-only float copy of ``x``; NotRealError for complex, string, object or bool input."""
    a = np.array(reals(x, name))
    if shape is not None and a.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
    a.setflags(write=False)
    return a


def inertia_tensor(six) -> np.ndarray:
    """3x3 symmetric tensor from the Toolbox 6-vector ``[Ixx Iyy Izz Ixy Iyz Ixz]``.

    >>> inertia_tensor([1, 2, 3, 0.1, 0.2, 0.3])
    array([[1. , 0.1, 0.3],
           [0.1, 2. , 0.2],
           [0.3, 0.2, 3. ]])
    """
    ixx, iyy, izz, ixy, iyz, ixz = np.asarray(six, dtype=float)
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


@dataclass(frozen=True, eq=False)
class Robot:
    """A serial robot in standard D-H form. Arrays have one entry (row) per link.

    Build one with :func:`dh_robot`; read a field as ``robot.a``; make a variant with
    ``robot.replace(mass=...)``. Fields are checked when the robot is made: real numbers of the
    right shape, finite (``qlim`` may be infinite), and ``base`` and ``tool`` rigid transforms
    (:func:`fruitarm.checks.homogeneous`: orthonormal rotation with det +1, last row
    ``[0 0 0 1]``, within ``ORTHO_TOL`` = 1e-6); the error names the field and the deviation.

    >>> dh_robot([0], [1.0], [0], base=np.diag([2.0, 2.0, 2.0, 1.0]))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: rotation of base is not orthonormal (...): max |R^T R - I| = 3 exceeds 1e-06 (...)
    """

    alpha: np.ndarray
    a: np.ndarray
    d: np.ndarray
    offset: np.ndarray
    theta: np.ndarray
    prismatic: np.ndarray
    qlim: np.ndarray
    mass: np.ndarray
    com: np.ndarray
    link_inertia: np.ndarray
    Jm: np.ndarray
    G: np.ndarray
    B: np.ndarray
    Tc: np.ndarray
    name: str = "robot"
    gravity: np.ndarray = field(default_factory=lambda: _ro([0.0, 0.0, -9.81]))
    base: np.ndarray = field(default_factory=lambda: _ro(np.eye(4)))
    tool: np.ndarray = field(default_factory=lambda: _ro(np.eye(4)))
    friction_model: str = "rtb9"

    def __post_init__(self):
        n = np.asarray(self.alpha).shape[0] if np.ndim(self.alpha) == 1 else -1
        if n < 1:
            raise ValueError("alpha must be a non-empty 1-D array of link twists")
        shapes = {
            "alpha": (n,),
            "a": (n,),
            "d": (n,),
            "offset": (n,),
            "theta": (n,),
            "qlim": (n, 2),
            "mass": (n,),
            "com": (n, 3),
            "link_inertia": (n, 3, 3),
            "Jm": (n,),
            "G": (n,),
            "B": (n,),
            "Tc": (n, 2),
            "gravity": (3,),
            "base": (4, 4),
            "tool": (4, 4),
        }
        for key, shape in shapes.items():
            arr = _ro(getattr(self, key), shape, key)
            if key != "qlim" and not np.all(np.isfinite(arr)):
                bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
                raise ValueError(f"{key} must be finite, got {arr[bad]} at index {bad}")
            object.__setattr__(self, key, arr)
        I = self.link_inertia  # the dynamics read its upper triangle
        skew = np.abs(I - I.transpose(0, 2, 1))
        bad = np.argwhere(skew > 1e-9 * np.maximum(1.0, np.abs(I).max(axis=(1, 2))[:, None, None]))
        if bad.size:
            j, r, c = (int(i) for i in bad[0])
            raise ValueError(
                f"link_inertia[{j}] must be symmetric, got [{r}, {c}] = "
                f"{I[j, r, c]:g} and [{c}, {r}] = {I[j, c, r]:g}"
            )
        for key in ("base", "tool"):  # rigid: a scaled base would scale gravity
            homogeneous(getattr(self, key), key)
        pr = np.array(self.prismatic, dtype=bool)
        if pr.shape != (n,):
            raise ValueError(f"prismatic must have shape ({n},), got {pr.shape}")
        pr.setflags(write=False)
        object.__setattr__(self, "prismatic", pr)
        if np.any(np.isnan(self.qlim)) or np.any(self.qlim[:, 0] > self.qlim[:, 1]):
            raise ValueError(
                f"qlim rows must be (min, max) with min <= max, got {self.qlim.tolist()}"
            )
        if np.any(self.mass < 0):
            raise ValueError(f"mass must be >= 0, got {self.mass.tolist()}")
        if self.friction_model not in friction.MODELS:
            raise ValueError(
                f"friction_model must be one of {tuple(friction.MODELS)}, "
                f"got {self.friction_model!r}"
            )

    # ------------------------------------------------------------------ values
    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.alpha.shape[0])

    def replace(self, **changes) -> Robot:
        """A copy with some fields changed (the original is untouched)."""
        return dataclasses.replace(self, **changes)

    def nofriction(self, which: str = "coulomb") -> Robot:
        """The Toolbox's ``nofriction``: by default only Coulomb friction is removed.

        ``nofriction(puma560)`` in the thesis (Toolbox 7/8 and later alike) sets ``Tc = 0`` and
        keeps
        the viscous friction ``B`` and the motor inertia ``Jm``; ``which="all"`` also zeroes ``B``,
        ``which="viscous"`` zeroes only ``B``.
        """
        if which == "coulomb":
            return self.replace(Tc=np.zeros((self.n, 2)), name=f"NF/{self.name}")
        if which == "viscous":
            return self.replace(B=np.zeros(self.n), name=f"NF/{self.name}")
        if which == "all":
            return self.replace(
                Tc=np.zeros((self.n, 2)), B=np.zeros(self.n), name=f"NF/{self.name}"
            )
        raise ValueError(f"which must be 'coulomb', 'viscous' or 'all', got {which!r}")

    def nomotor(self) -> Robot:
        """Rigid links only: no motor inertia and no friction (what Pinocchio models without
        armature)."""
        return self.replace(Jm=np.zeros(self.n), B=np.zeros(self.n), Tc=np.zeros((self.n, 2)))

    @property
    def armature(self) -> np.ndarray:
        """Motor inertia referred to the joint, ``Jm * G**2`` (n,) kg m^2."""
        return self.Jm * self.G**2

    def inertial_findings(self) -> list:
        """Which link fails which condition of a real rigid body (mass, symmetric, positive
        semi-definite, triangle inequality, pseudo-inertia, massless inertia), with the numbers:
        a list of :class:`fruitarm.inertial.Finding`, [] if every link is possible."""
        return inertial.robot_findings(self)

    @property
    def physically_possible(self) -> bool:
        """True if every link's mass, centre of mass and inertia could be a real rigid body."""
        return not self.inertial_findings()

    def check_physical(self) -> Robot:
        """This robot, or :class:`fruitarm.inertial.ImpossibleInertiaError` naming each failing
        link, condition and the violating numbers."""
        return inertial.check_robot(self)

    def __repr__(self) -> str:
        joints = "".join("P" if p else "R" for p in self.prismatic)
        return f"Robot({self.name!r}, n={self.n}, joints={joints})"

    # -------------------------------------------------------- thin algorithms
    def fkine(self, q):
        """End-effector pose ``(4, 4)`` or ``(N, 4, 4)``; see :func:`fruitarm.kinematics.fkine`."""
        return kinematics.fkine(self, q)

    def fkine_all(self, q):
        """Frames of base and every link ``(n+1, 4, 4)`` or ``(N, n+1, 4, 4)``."""
        return kinematics.fkine_all(self, q)

    def jacob0(self, q):
        """Geometric Jacobian in the base frame ``(6, n)`` or ``(N, 6, n)``."""
        return kinematics.jacob0(self, q)

    def ikine_all(self, T):
        """All analytic solutions of a Puma-geometry arm; see :func:`fruitarm.ik.ikine_all`."""
        return ik.ikine_all(self, T)

    def ikine(self, T, q0=None, **kw):
        """Numerical inverse kinematics; see :func:`fruitarm.ik.ikine`."""
        return ik.ikine(self, T, q0=q0, **kw)

    def rne(self, q, qd, qdd, gravity=None):
        """Inverse dynamics torques; see :func:`fruitarm.dynamics.rne`."""
        return dynamics.rne(self, q, qd, qdd, gravity=gravity)

    def gravload(self, q, gravity=None):
        """Gravity torques; see :func:`fruitarm.dynamics.gravload`."""
        return dynamics.gravload(self, q, gravity=gravity)

    def inertia(self, q):
        """Joint-space inertia ``M(q)``; see :func:`fruitarm.dynamics.inertia`."""
        return dynamics.inertia(self, q)

    def coriolis(self, q, qd):
        """Velocity-torque matrix ``C(q, qd)``; see :func:`fruitarm.dynamics.coriolis`."""
        return dynamics.coriolis(self, q, qd)

    def friction(self, qd):
        """Joint friction torques; see :func:`fruitarm.dynamics.friction`."""
        return dynamics.friction(self, qd)

    def accel(self, q, qd, tau):
        """Forward dynamics (Walker-Orin method 1); see :func:`fruitarm.dynamics.accel`."""
        return dynamics.accel(self, q, qd, tau)

    def fdyn(self, t, q0, qd0, torque=None, **kw):
        """Integrate forward dynamics; see :func:`fruitarm.dynamics.fdyn`."""
        return dynamics.fdyn(self, t, q0, qd0, torque=torque, **kw)


def dh_robot(
    alpha,
    a,
    d,
    offset=None,
    joint=None,
    *,
    theta=None,
    qlim=None,
    mass=None,
    com=None,
    inertia=None,
    Jm=None,
    G=None,
    B=None,
    Tc=None,
    name="robot",
    **kw,
) -> Robot:
    """Build a :class:`Robot` from per-link lists; anything not given is zero (no limits: +-inf).

    ``joint`` is a string or list of ``"R"``/``"P"``; ``theta`` is the constant joint angle of
    prismatic joints (ignored for revolute ones, as ``d`` is for prismatic ones); ``inertia`` may
    be (n, 6) Toolbox vectors
    ``[Ixx Iyy Izz Ixy Iyz Ixz]`` or (n, 3, 3) tensors; ``G`` defaults to 1 (no gearbox).

    >>> r = dh_robot(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], name="planar 2R")
    >>> r.n, r.fkine([0, 0])[:3, 3].tolist()
    (2, [2.0, 0.0, 0.0])
    """
    alpha = np.asarray(alpha, dtype=float)
    if alpha.ndim != 1 or alpha.size == 0:
        raise ValueError(f"alpha must be a non-empty list of link twists, got {alpha!r}")
    n = alpha.size
    joint = "R" * n if joint is None else joint
    if len(joint) != n or any(j not in ("R", "P") for j in joint):
        raise ValueError(f"joint must give 'R' or 'P' for each of the {n} links, got {joint!r}")
    inertia = np.zeros((n, 3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
    if inertia.shape == (n, 6):
        inertia = np.array([inertia_tensor(v) for v in inertia])
    qlim = np.tile([-np.inf, np.inf], (n, 1)) if qlim is None else qlim
    zeros = np.zeros(n)
    return Robot(
        alpha=alpha,
        a=a,
        d=d,
        offset=zeros if offset is None else offset,
        theta=zeros if theta is None else theta,
        prismatic=np.array([j == "P" for j in joint], dtype=bool),
        qlim=qlim,
        mass=zeros if mass is None else mass,
        com=np.zeros((n, 3)) if com is None else com,
        link_inertia=inertia,
        Jm=zeros if Jm is None else Jm,
        G=np.ones(n) if G is None else G,
        B=zeros if B is None else B,
        Tc=np.zeros((n, 2)) if Tc is None else Tc,
        name=name,
        **kw,
    )
