"""Inverse kinematics (thesis chapter 3, "Inverse Kinematics for Puma 560").

- :func:`ikine` — numerical, any D-H arm: damped least squares (Levenberg-Marquardt with adaptive
  damping) on the pose error, warm-started along a trajectory as the Toolbox's ``ikine`` does;
  a mask / position-only mode for arms with fewer than six joints.
- :func:`ikine_all` — every closed-form solution of a Puma-geometry arm, see
  :mod:`fruitarm.ikine_analytic` (re-exported here).
- :func:`pose_error`, :func:`rotation_log`, :func:`within_limits` — the pieces they use.
"""

from __future__ import annotations

import numpy as np

from . import kernels
from .checks import homogeneous, joints, like, reals
from .ikine_analytic import BRANCHES, ikine_all, wrap  # noqa: F401

__all__ = ["IKError", "ikine", "ikine_all", "pose_error", "rotation_log", "within_limits"]

_LAM_MAX = 1e12  # damping beyond which the search has stalled
_LAM_MIN = 1e-8  # floor of the damping carried from one trajectory sample to the next


class IKError(ValueError):
    """The numerical inverse kinematics did not converge.

    Attributes: ``residual`` (norm of the masked pose error, m and rad mixed as in the error
    vector), ``index`` (sample of the trajectory, or None for a single pose), ``q`` (the last
    iterate, (n,) rad).
    """

    def __init__(self, message: str, residual: float, index: int | None, q: np.ndarray):
        super().__init__(message)
        self.residual, self.index, self.q = residual, index, q


def rotation_log(R) -> np.ndarray:
    """Rotation vector ``theta * axis`` of ``R`` (the SO(3) log map), ``(..., 3, 3) -> (..., 3)``.

    Exact for all angles in ``[0, pi]`` (at ``pi`` the axis comes from the symmetric part).

    >>> rotation_log(np.array([[0., -1, 0], [1, 0, 0], [0, 0, 1]])).round(6).tolist()
    [0.0, 0.0, 1.570796]
    """
    R = np.asarray(R, dtype=float)
    w = 0.5 * np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )
    s = np.linalg.norm(w, axis=-1)
    c = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    theta = np.arctan2(s, c)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(s > 1e-300, theta / s, 1.0)
    out = k[..., None] * w
    near_pi = c < -0.9
    if np.any(near_pi):  # axis from (R + R^T)/2 - c I = (1 - c) a a^T
        B = 0.5 * (R + np.swapaxes(R, -1, -2)) - c[..., None, None] * np.eye(3)
        j = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
        col = np.take_along_axis(B, j[..., None, None], axis=-1)[..., 0]
        with np.errstate(divide="ignore", invalid="ignore"):  # rows far from pi are not used
            a = col / np.linalg.norm(col, axis=-1, keepdims=True)
        a = np.where(np.sum(a * w, axis=-1, keepdims=True) < 0, -a, a)
        out = np.where(near_pi[..., None], theta[..., None] * a, out)
    return out


def pose_error(T_target, T) -> np.ndarray:
    """Pose error ``[p* - p; log(R* R^T)]`` in the base frame: (4, 4)/(N, 4, 4) -> (6,)/(N, 6).

    Translation in m, rotation vector in rad; the same ordering ``[v; w]`` as :func:`jacob0`, so
    a small joint step ``dq`` changes it by ``-J dq``. (The Toolbox's ``tr2diff`` uses
    ``0.5 (n x n* + o x o* + a x a*)`` for the rotation part, which equals ``log`` to first order.)
    """
    Tt, T = np.asarray(T_target, dtype=float), np.asarray(T, dtype=float)
    Rerr = Tt[..., :3, :3] @ np.swapaxes(T[..., :3, :3], -1, -2)
    return np.concatenate([Tt[..., :3, 3] - T[..., :3, 3], rotation_log(Rerr)], axis=-1)


def within_limits(robot, q) -> np.ndarray | bool:
    """Whether every joint of ``q`` lies in ``robot.qlim`` (inclusive): (n,) -> bool, (N, n) ->
    (N,).

    >>> from fruitarm import puma560, QREADY
    >>> from fruitarm.kinematics import fkine
    >>> within_limits(puma560(), QREADY), within_limits(puma560(), [3.0, 0, 0, 0, 0, 0])
    (True, False)
    """
    q, single = joints(q, robot.n)
    ok = np.all((q >= robot.qlim[:, 0]) & (q <= robot.qlim[:, 1]), axis=1)
    return bool(ok[0]) if single else ok


def _mask(mask, position_only: bool, n: int) -> np.ndarray:
    if position_only:
        if mask is not None:
            raise ValueError("give either mask or position_only=True, not both")
        return np.array([1.0, 1, 1, 0, 0, 0])
    if mask is None:
        if n < 6:
            raise ValueError(
                f"the robot has n={n} joints < 6 and cannot follow a full pose: pass "
                "position_only=True or a mask of the 6 task components [x y z rx ry rz]"
            )
        return np.ones(6)
    m = np.asarray(mask, dtype=float)
    if m.shape != (6,) or not np.all(np.isfinite(m)) or np.any(m < 0) or not np.any(m > 0):
        raise ValueError(
            f"mask must be 6 finite weights >= 0, not all 0, for [x y z rx ry rz]; got {mask!r}"
        )
    return m


def _targets(T, W: np.ndarray) -> tuple[np.ndarray, bool]:
    """Poses (N, 4, 4) from poses or, when only position is asked for, points (3,)/(N, 3)."""
    a = reals(T, "T")
    if a.ndim in (1, 2) and a.shape[-1] == 3:
        if np.any(W[3:] > 0):
            raise ValueError(
                f"T given as points {a.shape} needs position_only=True "
                "(or a mask without rotation components)"
            )
        single = a.ndim == 1
        P = a[None] if single else a
        if not np.all(np.isfinite(P)):
            i = int(np.flatnonzero(~np.all(np.isfinite(P), axis=1))[0])
            raise ValueError(f"T must be finite, got {P[i].tolist()} at sample {i}")
        out = np.broadcast_to(np.eye(4), (P.shape[0], 4, 4)).copy()
        out[:, :3, 3] = P
        return out, single
    if a.ndim not in (2, 3) or a.shape[-2:] != (4, 4):
        raise ValueError(
            f"T must have shape (4, 4) or (N, 4, 4) (or (3,)/(N, 3) points when "
            f"position_only=True), got {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a.reshape(-1, 4, 4)))[0]
        raise ValueError(
            f"T must be finite, got {a.reshape(-1, 4, 4)[tuple(bad)]} at sample {bad[0]}"
        )
    return homogeneous(a, "T")


def _pose_jacobian(robot, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``fkine(robot, q)`` (4, 4) and ``jacob0(robot, q)`` (6, n) of one joint vector (n,) rad in
    one pass: the per-iteration work of :func:`ikine`, compiled (tested against the batch
    functions)."""
    P, BT, _ = kernels.params(robot)
    T, J = np.empty((4, 4)), np.empty((6, robot.n))
    kernels.kin.pose_jacobian(P, BT, np.array(q, dtype=float), T, J)
    return T, J


def _error(Tt: np.ndarray, T: np.ndarray, W: np.ndarray) -> np.ndarray:
    """Masked :func:`pose_error` of one pose (4, 4), (4, 4), W (6,) -> (6,) m and rad (the
    compiled one :func:`ikine` iterates with)."""
    e = np.empty(6)
    f = np.array
    kernels.kin.pose_error(f(Tt, dtype=float), f(T, dtype=float), f(W, dtype=float), e)
    return e


def max_reach(robot) -> float:
    """Upper bound (m) of the distance from the base origin to the tool point: the sum of the
    links' constant offsets ``sqrt(a^2 + d^2)`` plus the tool's (prismatic strokes not counted)."""
    seg = np.hypot(robot.a, np.where(robot.prismatic, 0.0, robot.d))
    return float(seg.sum() + np.linalg.norm(robot.tool[:3, 3]))


def _reach_note(robot, Tt: np.ndarray) -> str:
    """Why ikine may have failed: the target's distance against :func:`max_reach`."""
    if np.any(robot.prismatic):
        return " (target out of reach?)"
    p = np.linalg.solve(robot.base, Tt[:, 3])[:3]
    dist, reach = float(np.linalg.norm(p)), max_reach(robot)
    if dist > reach:
        return (
            f": the target is {dist:.3f} m from the base, beyond the arm's reach of {reach:.3f} m"
        )
    return f" (the target is {dist:.3f} m from the base, within the arm's reach of {reach:.3f} m)"


def _solve(robot, Tt, q, W, tol, ilimit, lam, lo, hi):
    """LM iterations for one pose (compiled loop :func:`fruitarm.kernels._kinematics.ik_solve`);
    returns (q, residual, converged, damping, iterations)."""
    P, BT, _ = kernels.params(robot)
    q = np.array(q, dtype=float)
    info = np.empty(3)
    ok = kernels.kin.ik_solve(
        P,
        BT,
        np.array(Tt, dtype=float),
        q,
        W,
        float(tol),
        int(ilimit),
        float(lam),
        _LAM_MAX,
        lo,
        hi,
        info,
    )
    return q, float(info[0]), bool(ok), float(info[1]), int(info[2])


def ikine(
    robot,
    T,
    q0=None,
    *,
    mask=None,
    position_only: bool = False,
    tol: float = 1e-10,
    ilimit: int = 500,
    lam: float = 0.1,
    qlim: bool = False,
) -> np.ndarray:
    """Numerical inverse kinematics of any D-H robot by damped least squares.

    Each pose is solved by Levenberg-Marquardt on the masked pose error ``e`` of
    :func:`pose_error`: ``dq = (J^T J + lam I)^-1 J^T e`` with ``J = W jacob0(q)``; ``lam`` is
    halved after a step that lowers ``|e|`` and doubled (step rejected) otherwise, as the
    Toolbox's (release 9) ``ikine`` does; releases 7/8 of the thesis took full ``pinv(J)`` Newton
    steps, which reach the same solution from the same start when the path is followed smoothly
    (on the thesis's chapter-3 example they agree to 1e-8 rad from the second sample on; the first,
    at the singular wrist of ``qready``, shares ``theta4 + theta6`` out differently). Along a
    trajectory the damping reached at one sample (at least 1e-8) starts the next, so that
    warm-started samples take nearly Gauss-Newton steps; the first sample starts from ``lam``.

    T:
        (4, 4) or (N, 4, 4) target pose(s) in the world frame; with ``position_only`` also points
        (3,) or (N, 3) m. A trajectory is solved sample by sample, each started from the previous
        solution (warm start), the first from ``q0``.
    q0:
        (n,) initial joints (default zeros, as in the Toolbox), or (N, n): one start per sample
        (then no warm start).
    mask:
        6 weights >= 0 of the task components ``[x y z rx ry rz]`` (the Toolbox's ``m``);
        ``position_only=True`` is ``mask = [1 1 1 0 0 0]``. Needed for robots with n < 6.
    tol:
        convergence when ``|W e| <= tol`` (m / rad).
    ilimit, lam:
        iteration limit per pose and initial damping.
    qlim:
        if True, iterates are clipped to ``robot.qlim`` (projected LM); a target that needs a joint
        outside its limits then fails to converge.

    Returns q: (n,) or (N, n) rad, not wrapped (continuous along a trajectory).
    Raises :class:`IKError` (a ValueError) with the residual and sample index when a pose does not
    converge (e.g. out of reach), ValueError for bad shapes or non-finite input.

    >>> from fruitarm import puma560, QREADY
    >>> from fruitarm.kinematics import fkine
    >>> r = puma560()
    >>> q = ikine(r, fkine(r, QREADY), q0=[0.1, -0.6, 0.6, 0.1, 0.1, 0.1])
    >>> bool(np.allclose(fkine(r, q), fkine(r, QREADY), atol=1e-10))
    True
    """
    n = robot.n
    W = np.array(_mask(mask, position_only, n), dtype=float)  # writable: one kernel signature
    Tt, single = _targets(T, W)
    N = Tt.shape[0]
    if not (np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be > 0, got {tol!r}")
    if int(ilimit) != ilimit or ilimit < 1:
        raise ValueError(f"ilimit must be an integer >= 1, got {ilimit!r}")
    if not (np.isfinite(lam) and lam > 0):
        raise ValueError(f"lam must be > 0, got {lam!r}")
    Q0, q0_single = joints(np.zeros(n) if q0 is None else q0, n, "q0")
    if not q0_single and Q0.shape[0] != N:
        raise ValueError(f"q0 must have shape ({n},) or ({N}, {n}) to match T, got {Q0.shape}")
    lo, hi = (
        (robot.qlim[:, 0].copy(), robot.qlim[:, 1].copy())
        if qlim
        else (np.full(n, -np.inf), np.full(n, np.inf))
    )
    out = np.empty((N, n))
    q, damping = np.clip(Q0[0], lo, hi), float(lam)
    for i in range(N):
        start = q if q0_single else np.clip(Q0[i], lo, hi)
        if not q0_single:
            damping = float(lam)
        q, res, ok, damping, its = _solve(
            robot, Tt[i], start, W, tol, int(ilimit), damping, lo, hi
        )
        damping = max(damping, _LAM_MIN)
        if not ok:
            where = "" if single else f" at sample {i} of {N}"
            lim = " within the joint limits" if qlim else ""
            why = (
                "the damping grew without a better step"
                if its < ilimit
                else f"{int(ilimit)} iterations"
            )
            raise IKError(
                f"ikine did not converge{where}{lim}: residual |e| = {res:.3g} > tol = {tol:g} "
                f"after {why}{_reach_note(robot, Tt[i])}",
                res,
                None if single else i,
                q,
            )
        out[i] = q
    return like(out, single)
