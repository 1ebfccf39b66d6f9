"""The designed arm: the first three links of the Puma 560 scaled to two equal links of length
``a``
(thesis Ch. 5, "Assumption" and eq. 5-1), standing at ``(d, 0, b)`` in the tree frame.

Built from :func:`fruitarm.puma560` (the thesis's parameters), never from literals:

- **kinematics** — Puma links 1-3 (twists 90, 0, -90 deg); upper arm ``a2 = a``; the forearm is
  the Puma's ``d4``, carried here as the tool ``Tz(a)`` of link 3 (link 3's frame and centre of
  gravity are the Puma's: the forearm lies along ``z3``). The Puma's offsets are **not** kept
  (``offsets="none"``): no shoulder offset ``d2``, no elbow offset ``a3``, and no lateral
  centre-of-gravity offset of link 2 (``rz2``). Evidence: Table 5-1 prints a joint-1 torque of 0
  for the highest and lowest fruit (on the robot's axis y = 0); any lateral offset makes joint 1
  turn, or carry the reaction of the links swinging beside its axis (10^0 ... 10^2 N m, see
  ``offsets="puma"``). ``offsets="puma"`` keeps all three, scaled, for comparison;
- **mass** proportional to length at the same density: ``m_j = k_j m_j,puma`` with
  ``k = a / a2_puma`` for link 2 and ``a / d4_puma`` for link 3; link 1 has no D-H length
  (``a1 = d1 = 0``) and keeps the Puma's values;
- **centre of gravity** proportional to length: ``r_j = k_j r_j,puma``;
- **inertia** from Armstrong's suspension model (eq. 5-1) ``I = M g r^2 / (omega^2 l)`` with the
  wires ``l`` and frequency ``omega`` fixed: ``I ∝ M r^2``. About an axis across the link ``r``
  scales with the length, so ``I ∝ k^3``; about the link's own long axis (``x2`` for the upper
  arm, ``z3`` for the forearm) ``r`` is the cross-section's size, which the length does not
  change, so ``I ∝ k`` (``inertia="suspension"``, default; products of inertia, all zero for the
  Puma, scale as ``k^3``). Table 5-1's joint-1 column is
  reproduced to ~1 % with it; ``inertia="cube"`` (every axis ``k^3``) over-predicts joint 1 by up
  to 7 % (reproduction report). Beyond the thesis: ``"suspension"`` is not a real body above
  ``a = 0.513 m`` (link 2's ``Iyy > Ixx + Izz``,
  :func:`fruitarm.models.scaling.suspension_limits`),
  so the URDF writer refuses it there; ``inertia="stretch"`` (:data:`PHYSICAL_INERTIA`) is the
  Puma's link stretched along its length at the same density, the same masses and centres of
  gravity, ``I ∝ k`` about the long axis and a real body at every length. The designer's tools
  (the CLI, the app, the report and their URDF) use it by default; ``scaled_arm`` and
  ``design_arm`` keep the thesis's default, which the reproduction of Tables 5-1 and 5-2 uses;
- **motors** — the Puma's rotor inertia and gear ratio of joints 1-3 are kept (``Jm G^2`` at the
  joint: it lifts the small arms' joint-3 torques to the printed values); **no friction**
  (``B = Tc = 0``: "the motor internal frictions are not considered");
- **limits** — the Puma's joint limits of joints 1-3;
- **base** — ``transl(d, 0, b) Rz(pi)``: the robot stands on the tree frame's +x axis and faces
  the tree (its x axis points to -x of the tree frame).
"""

from __future__ import annotations

import functools

import numpy as np

from ..batch import RobotBatch, batch_params
from ..dh import Robot
from ..lazy import lazy_constants as _lazy_constants
from ..models import INERTIA, LONG_AXIS, OFFSETS, puma560, qready  # noqa: F401 (re-exported)
from ..models.scaling import reference_lengths, scaled_parameters

__all__ = ["base_pose", "QREADY3", "qready3", "scaled_arm", "scaled_arms"]


#: The physically possible mass model (:mod:`fruitarm.models.scaling`) the designer's tools use.
PHYSICAL_INERTIA = "stretch"


@functools.cache
def qready3() -> np.ndarray:
    """The ready pose of the designed arm: the thesis's qready, joints 1-3, (3,) rad (read-only;
    ``QREADY3`` is the same array as a lazy module attribute)."""
    q = np.array(qready()[:3])
    q.setflags(write=False)
    return q


__getattr__ = _lazy_constants(__name__, QREADY3=qready3)  # read from data/ on first access


def _rotz_pi() -> np.ndarray:
    return np.diag([-1.0, -1.0, 1.0, 1.0])


def base_pose(b: float, d: float) -> np.ndarray:
    """Base frame of the designed arm in the tree frame, ``transl(d, 0, b) Rz(pi)`` (4, 4).

    >>> base_pose(1.5, 2.0)[:3, 3].tolist(), float(base_pose(1.5, 2.0)[0, 0])
    ([2.0, 0.0, 1.5], -1.0)
    """
    T = _rotz_pi()
    T[:3, 3] = (d, 0.0, b)
    return T


def _check_length(name: str, value: float, positive: bool) -> float:
    v = float(value)
    if not np.isfinite(v) or (positive and v <= 0):
        need = "a finite length > 0 m" if positive else "a finite length in m"
        raise ValueError(f"{name} must be {need}, got {value!r}")
    return v


def scaled_arm(
    a: float,
    b: float = 0.0,
    d: float = 0.0,
    *,
    offsets: str = "none",
    inertia: str = "suspension",
    motors: bool = True,
    puma: Robot | None = None,
) -> Robot:
    """The designed 3-joint arm of link length ``a`` (m) with its base at ``(d, 0, b)`` (m).

    See the module docstring for every assumption. ``puma`` (default ``puma560("thesis")``) is
    the model scaled. Returns a :class:`~fruitarm.dh.Robot` (n = 3) whose ``fkine`` gives poses
    in the tree frame.

    >>> r = scaled_arm(0.4318)                      # k = 1: the Puma's own links 1-3
    >>> r.n, r.mass.tolist(), r.fkine(qready3())[:3, 3].round(4).tolist()
    (3, [4.43, 10.2, 4.8], [-0.3053, 0.0, 0.1265])
    """
    a = _check_length("a", a, positive=True)
    b, d = _check_length("b", b, False), _check_length("d", d, False)
    p = puma560("thesis") if puma is None else puma
    k = a / np.array(reference_lengths(p))
    k[0] = 1.0  # link 1: no length, kept as is
    par = scaled_parameters(
        p, lambda v, pw, j: v * k[j] ** pw, a, offsets=offsets, inertia=inertia
    )
    mass, com, I = (np.array(par[f], dtype=float) for f in ("mass", "com", "inertia"))
    alink, dlink = np.array(par["a"], dtype=float), np.array(par["d"], dtype=float)
    tool = np.eye(4)
    tool[2, 3] = a
    zeros = np.zeros(3)
    return Robot(
        alpha=p.alpha[:3],
        a=alink,
        d=dlink,
        offset=p.offset[:3],
        theta=zeros,
        prismatic=np.zeros(3, dtype=bool),
        qlim=p.qlim[:3],
        mass=mass,
        com=com,
        link_inertia=I,
        Jm=p.Jm[:3] if motors else zeros,
        G=p.G[:3] if motors else np.ones(3),
        B=zeros,
        Tc=np.zeros((3, 2)),
        name=f"designed arm a={a:.3f} m",
        base=base_pose(b, d),
        tool=tool,
        friction_model=p.friction_model,
    )


def _power(k: np.ndarray, pw: int) -> np.ndarray:
    """``k**pw`` element by element as :func:`scaled_arm` computes it for one ``k`` (the C
    library's ``pow``; numpy's vector power differs in the last bit now and then)."""
    if pw == 0:
        return np.ones_like(k)
    if pw == 1:
        return k
    return np.array([x**pw for x in k.tolist()])


def scaled_arms(
    a, *, offsets: str = "none", inertia: str = "suspension", motors: bool = True, puma=None
) -> RobotBatch:
    """The designed arms of T link lengths ``a`` (T,) m at once, as the batch over robots of
    :func:`fruitarm.batch.batch_params` (for :func:`fruitarm.batch.rne_batch_params` and
    the others): arm i has the lengths, masses, centres of gravity and inertias of
    ``scaled_arm(a[i], ...)`` to the last bit (the same arithmetic). The dynamics see the base's
    rotation only, the same for every base ``(d, 0, b)``; ``batch.robot`` is ``scaled_arm(1)``.

    >>> from fruitarm.batch import rne_batch_params
    >>> q, z = np.array([0.0, -0.5, 0.7]), np.zeros(3)
    >>> tau = rne_batch_params(scaled_arms([0.5, 1.2]), q, z, z)
    >>> bool(np.array_equal(tau[1], scaled_arm(1.2, 1.0, 2.0).rne(q, z, z)))
    True
    """
    a = np.asarray(a, dtype=float)
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a) & (a > 0)):
        raise ValueError(f"a must be a non-empty (T,) array of finite lengths > 0 m, got {a!r}")
    p = puma560("thesis") if puma is None else puma
    unit = scaled_arm(1.0, offsets=offsets, inertia=inertia, motors=motors, puma=p)
    k = a[:, None] / np.array(reference_lengths(p))
    k[:, 0] = 1.0  # link 1: no length, kept as is
    par = scaled_parameters(
        p, lambda v, pw, j: v * _power(k[:, j], pw), a, offsets=offsets, inertia=inertia
    )
    mass, com, I, alink, dlink = (
        np.moveaxis(np.array(par[f], dtype=float), -1, 0)
        for f in ("mass", "com", "inertia", "a", "d")
    )  # (T, 3), (T, 3, 3), (T, 3, 3, 3), (T, 3), (T, 3)
    params = np.concatenate(
        [mass[..., None], com, I[:, :, [0, 1, 2, 0, 1, 0], [0, 1, 2, 1, 2, 2]]], axis=2
    )  # PARAM_NAMES: m, r, Ixx Iyy Izz Ixy Iyz Ixz (the upper triangle, as the dynamics read)
    return batch_params(unit, params, a=alink, d=dlink)
