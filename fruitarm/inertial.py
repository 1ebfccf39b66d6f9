"""Physically possible inertial parameters: which link of a robot could be a real rigid body.

A rigid body of density ``rho(x) >= 0`` has mass ``m = int rho dV >= 0``, centre of mass ``c``
and second moment about it ``Sigma = int rho (x - c)(x - c)^T dV`` (symmetric, positive
semi-definite); its inertia tensor about the centre of mass is ``I = tr(Sigma) 1 - Sigma``. So
the parameters ``(m, c, I)`` of a link can be a real body only if

1. ``mass``: ``m >= 0``;
2. ``symmetric``: ``I = I^T``;
3. ``positive semi-definite``: every principal moment ``I_k >= 0``;
4. ``triangle inequality``: ``I_a + I_b >= I_c`` for the principal moments (``Sigma >= 0``;
   it implies 3); equality is a flat body (a lamina or a rod);
5. ``pseudo-inertia``: the pseudo-inertia matrix about the link frame's origin
   ``J = [[Sigma_o, m c], [m c^T, m]]``, ``Sigma_o = Sigma + m c c^T``, positive semi-definite
   (Wensing, Kim & Slotine 2018, "Linear matrix inequalities for physically consistent inertial
   parameter identification"); for ``m > 0`` it is equivalent to 4, and it also says that a
   body of zero mass has no inertia (``m = 0`` forces ``Sigma_o = 0``);
6. ``massless inertia``: that last consequence of 5 named on its own (``m = 0`` but ``I != 0``).

Each test is made with a relative tolerance :data:`RTOL` of the tensor's size (its trace, or
``tr J`` for 5), so rounding of a flat body built from point masses is not reported.
:func:`findings` lists every failure with the link, the condition and the numbers;
:meth:`fruitarm.dh.Robot.inertial_findings`, ``Robot.physically_possible`` and
``Robot.check_physical`` forward to it. A :class:`~fruitarm.dh.Robot` already refuses a negative
mass and an asymmetric tensor when it is made; the functions here also take raw arrays.

>>> import numpy as np
>>> rod = np.diag([0.0, 1.0, 1.0])                  # a thin rod along x: possible (flat)
>>> findings([2.0], [[0, 0, 0]], [rod])
[]
>>> print(findings([2.0], [[0, 0, 0]], [np.diag([0.1, 3.0, 1.0])])[0].message)
... # doctest: +NORMALIZE_WHITESPACE
link 1 (index 0): triangle inequality fails: Iyy - (Ixx + Izz) = 1.9 kg m^2 > 0
(principal moments 0.1, 1, 3 kg m^2)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    "check_robot",
    "CONDITIONS",
    "Finding",
    "findings",
    "ImpossibleInertiaError",
    "inertia_from_second_moment",
    "link_findings",
    "pseudo_inertia",
    "robot_findings",
    "RTOL",
    "second_moment",
    "triangle_margins",
]

#: Relative tolerance of every test, of the tensor's trace (``tr J`` for the pseudo-inertia).
RTOL = 1e-9
#: The conditions :func:`findings` tests, in the order it reports them.
CONDITIONS = (
    "mass",
    "symmetric",
    "positive semi-definite",
    "triangle inequality",
    "pseudo-inertia",
    "massless inertia",
)
_AXES = "xyz"


class Finding(NamedTuple):
    """One failed condition: ``link`` (0-based index into the robot's arrays; URDF
    ``link{link + 1}``), ``condition`` (one of :data:`CONDITIONS`), ``value`` (the violating
    number: the negative mass or eigenvalue, the asymmetry, or the triangle excess, kg or
    kg m^2) and a readable ``message``."""

    link: int
    condition: str
    value: float
    message: str


class ImpossibleInertiaError(ValueError):
    """A robot whose inertial parameters no rigid body has; ``findings`` lists why."""

    def __init__(self, findings: list[Finding], what: str = "robot"):
        self.findings = list(findings)
        lines = "; ".join(f.message for f in self.findings)
        super().__init__(f"{what} is not physically possible: {lines}")


def _g(x: float) -> str:
    return f"{float(x):.3g}"


def second_moment(inertia) -> np.ndarray:
    """``Sigma = tr(I)/2 1 - I``: the mass distribution's second moment about the centre of
    mass from its inertia tensor, (3, 3) or (n, 3, 3) kg m^2 (and back: ``I = tr(Sigma) 1 -
    Sigma``, the same map's inverse).

    >>> second_moment(np.diag([0.0, 1.0, 1.0])).tolist()   # a rod along x: all spread in x
    [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    inertia = np.asarray(inertia, dtype=float)
    tr = np.trace(inertia, axis1=-2, axis2=-1)[..., None, None]
    return 0.5 * tr * np.eye(3) - inertia


def inertia_from_second_moment(sigma) -> np.ndarray:
    """``I = tr(Sigma) 1 - Sigma`` (3, 3) or (n, 3, 3) kg m^2: the inverse of
    :func:`second_moment`.

    >>> inertia_from_second_moment(np.diag([1.0, 0.0, 0.0])).tolist()
    [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    sigma = np.asarray(sigma, dtype=float)
    return np.trace(sigma, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) - sigma


def pseudo_inertia(mass, com, inertia) -> np.ndarray:
    """The pseudo-inertia matrix about the link frame's origin, (4, 4) in kg m^2 / kg m / kg:
    ``[[Sigma + m c c^T, m c], [m c^T, m]]`` (``Sigma`` from :func:`second_moment`).

    >>> pseudo_inertia(2.0, [0.5, 0, 0], np.zeros((3, 3)))[0].tolist()   # a point mass
    [0.5, 0.0, 0.0, 1.0]
    """
    m, c = float(mass), np.asarray(com, dtype=float)
    J = np.empty((4, 4))
    J[:3, :3] = second_moment(inertia) + m * np.outer(c, c)
    J[:3, 3] = J[3, :3] = m * c
    J[3, 3] = m
    return J


def triangle_margins(inertia) -> np.ndarray:
    """``I_a + I_b - I_c`` for each principal moment ``I_c`` (ascending order of ``I_c``), (3,)
    kg m^2: twice the principal second moments; all >= 0 for a real body.

    >>> triangle_margins(np.diag([1.0, 2.0, 3.0])).tolist()
    [4.0, 2.0, 0.0]
    """
    lam = np.linalg.eigvalsh(np.asarray(inertia, dtype=float))
    return lam.sum() - 2.0 * lam


def _is_diagonal(I: np.ndarray, tol: float) -> bool:
    return bool(np.all(np.abs(I - np.diag(np.diag(I))) <= tol))


def _triangle_message(I: np.ndarray, lam: np.ndarray, tol: float) -> tuple[float, str]:
    excess = float(lam[-1] - lam[0] - lam[1])
    moments = ", ".join(_g(v) for v in lam)
    if _is_diagonal(I, tol):
        c = int(np.argmax(np.diag(I)))
        a, b = (k for k in range(3) if k != c)
        ax = [f"I{_AXES[k]}{_AXES[k]}" for k in (a, b, c)]
        text = f"{ax[2]} - ({ax[0]} + {ax[1]}) = {_g(excess)} kg m^2 > 0"
    else:
        text = f"I3 - (I1 + I2) = {_g(excess)} kg m^2 > 0"
    return excess, f"{text} (principal moments {moments} kg m^2)"


def link_findings(j: int, mass, com, inertia, rtol: float = RTOL) -> list[Finding]:
    """Every condition of the module doc that link ``j`` fails, [] if it is possible.

    mass: kg; com: (3,) m in the link frame; inertia: (3, 3) kg m^2 about the centre of mass.
    """
    m, I = float(mass), np.asarray(inertia, dtype=float)
    if I.shape != (3, 3) or np.shape(com) != (3,):
        raise ValueError(f"link {j + 1}: inertia must be (3, 3) and com (3,), got {I.shape}")
    where = f"link {j + 1} (index {j})"
    out: list[Finding] = []

    def fail(cond, value, text):
        out.append(Finding(j, cond, float(value), f"{where}: {cond} fails: {text}"))

    if m < 0:
        fail("mass", m, f"mass = {_g(m)} kg < 0")
    scale = float(np.abs(np.trace(I))) + float(np.abs(I).max())
    tol = rtol * scale
    skew = float(np.abs(I - I.T).max())
    if skew > tol:
        r, c = np.unravel_index(int(np.argmax(np.abs(I - I.T))), (3, 3))
        fail("symmetric", skew, f"[{r}, {c}] = {_g(I[r, c])} but [{c}, {r}] = {_g(I[c, r])}")
    I = 0.5 * (I + I.T)
    lam = np.linalg.eigvalsh(I)
    if lam[0] < -tol:
        fail(
            "positive semi-definite",
            lam[0],
            f"smallest principal moment {_g(lam[0])} kg m^2 < 0 "
            f"(principal moments {', '.join(_g(v) for v in lam)} kg m^2)",
        )
    if lam[-1] - lam[0] - lam[1] > tol:
        excess, text = _triangle_message(I, lam, tol)
        fail("triangle inequality", excess, text)
    # J's signs of eigenvalues are those of A^-1 J A^-T (Sylvester), A = [[1, c], [0, 1]] the
    # move to the centre of mass: tested there, so a far centre of mass hides no deficit
    J = pseudo_inertia(max(m, 0.0), com, I)
    A_inv = np.eye(4)
    A_inv[:3, 3] = -np.asarray(com, dtype=float)
    Jc = A_inv @ J @ A_inv.T
    lj = float(np.linalg.eigvalsh(0.5 * (Jc + Jc.T))[0])
    if lj < -rtol * (abs(float(np.trace(Jc))) + float(np.abs(Jc).max())):
        fail(
            "pseudo-inertia",
            lj,
            f"smallest eigenvalue of J {_g(lj)} < 0 (J moved to the centre of mass)",
        )
    if m == 0 and scale > 0:
        fail("massless inertia", scale, f"mass = 0 but inertia {_g(np.abs(I).max())} kg m^2 != 0")
    return out


def findings(mass, com, inertia, rtol: float = RTOL) -> list[Finding]:
    """Every failed condition of every link, link by link: mass (n,) kg, com (n, 3) m,
    inertia (n, 3, 3) kg m^2 about the centre of mass; [] for a physically possible set."""
    mass, com, inertia = (np.asarray(x, dtype=float) for x in (mass, com, inertia))
    n = mass.shape[0] if mass.ndim == 1 else -1
    if n < 0 or com.shape != (n, 3) or inertia.shape != (n, 3, 3):
        raise ValueError(
            f"mass, com, inertia must be (n,), (n, 3), (n, 3, 3), got "
            f"{mass.shape}, {com.shape}, {inertia.shape}"
        )
    return [f for j in range(n) for f in link_findings(j, mass[j], com[j], inertia[j], rtol)]


def robot_findings(robot) -> list[Finding]:
    """:func:`findings` of a :class:`~fruitarm.dh.Robot`'s links."""
    return findings(robot.mass, robot.com, robot.link_inertia)


def check_robot(robot):
    """``robot`` itself if every link is physically possible, else :class:`ImpossibleInertiaError`
    naming each link, condition and the violating numbers."""
    bad = robot_findings(robot)
    if bad:
        raise ImpossibleInertiaError(bad, f"robot {robot.name!r}")
    return robot
