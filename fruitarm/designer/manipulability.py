"""Velocity kinematics over a canopy (beyond the thesis): how well the arm can move its tool at
each fruit, and which fruits it reaches only near a singularity.

At the joint angles ``q`` that reach a fruit, the tool's velocity is ``v = J(q) qd`` with ``J``
the position rows of the geometric Jacobian (:func:`fruitarm.kinematics.jacob0`, 3 x 3 for the
designed arm). From its singular values ``s_1 >= s_2 >= s_3`` (m/rad):

- **manipulability** (Yoshikawa 1985) ``w = sqrt(det(J J^T)) = s_1 s_2 s_3`` (m^3/rad^3), the
  volume of the velocity ellipsoid of unit joint speeds;
- **distance to singularity** ``s_3``: the tool speed per unit joint speed in the worst
  direction (0 at a singularity), and the inverse condition number ``s_3 / s_1`` (1 isotropic,
  0 singular), which does not depend on the arm's size.

The designed arm (no offsets) is singular when the elbow is stretched or folded
(``sin beta = 0``) and when the tool point lies on joint 1's axis: ``|det J| = a L |sin beta|
|a cos q2 + L cos(q2 + beta)|`` (``beta = q3 + pi/2``; tested). A fruit is reached *near a
singularity* when its inverse condition number is below ``threshold`` (default 0.1).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..jsonable import finite_or_none
from ..kinematics import jacob0

#: Inverse condition number below which a fruit counts as reached near a singularity.
NEAR = 0.1


class Manipulability(NamedTuple):
    """Per point (N,): ``w`` m^3/rad^3, ``sigma_min`` m/rad, ``inverse_condition`` (NaN where
    ``q`` is NaN), ``near_singular`` bool; ``threshold``."""

    w: np.ndarray
    sigma_min: np.ndarray
    inverse_condition: np.ndarray
    near_singular: np.ndarray
    threshold: float

    def to_dict(self) -> dict:
        """Plain lists (None where not reached) and the count of near-singular points."""

        num = finite_or_none
        return {
            "yoshikawa": num(self.w),
            "sigma_min": num(self.sigma_min),
            "inverse_condition": num(self.inverse_condition),
            "near_singular": [bool(v) for v in self.near_singular],
            "threshold": self.threshold,
            "near_singular_count": int(self.near_singular.sum()),
        }


def manipulability(robot, q, threshold: float = NEAR) -> Manipulability:
    """Velocity-kinematics measures at joint angles q (N, n) rad (NaN rows: not reached)."""
    if not (np.isfinite(threshold) and 0 < threshold < 1):
        raise ValueError(f"threshold must be in (0, 1), got {threshold!r}")
    Q = np.atleast_2d(np.asarray(q, dtype=float))
    ok = np.all(np.isfinite(Q), axis=1)
    N = len(Q)
    w, smin, inv = (np.full(N, np.nan) for _ in range(3))
    if ok.any():
        J = jacob0(robot, Q[ok])[:, :3, :]
        s = np.linalg.svd(J, compute_uv=False)  # (M, 3) descending
        w[ok] = np.prod(s, axis=1)
        smin[ok] = s[:, -1]
        inv[ok] = s[:, -1] / s[:, 0]
    near = ok & (np.nan_to_num(inv, nan=1.0) < threshold)
    return Manipulability(w, smin, inv, near, float(threshold))


__all__ = ["NEAR", "Manipulability", "manipulability"]
