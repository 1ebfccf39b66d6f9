"""One function per thesis figure of chapters 3 and 4: ``fig_3_5(t, q) -> Figure``.

Each function takes computed arrays (from :mod:`fruitarm.thesis` or the library) and only draws
them: unit conversion for display (rad -> deg) is the only arithmetic. Axis labels, legends and
line styles follow the thesis's MATLAB listings (``'-'``, ``'--'``, ``'-.'`` for joints 1, 2, 3).
The style lives in :mod:`fruitarm.viz.style`; the thesis's number goes into the caption the book
gives each figure, not into the image.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from . import style
from .axes3d import cube, set_limits, triad

__all__ = [
    "fig_3_10",
    "fig_3_4",
    "fig_3_5",
    "fig_3_6",
    "fig_3_7",
    "fig_3_8",
    "fig_3_9",
    "fig_4_1",
    "fig_4_2",
    "fig_4_3",
    "fig_4_4",
    "fig_4_5",
    "fig_ikine_all",
]

_JOINTS3 = (0, 1, 2)
_JOINTS6 = (0, 1, 2, 3, 4, 5)


def _check(name: str, x, ndim: int, cols: int | None = None) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim != ndim or (cols is not None and a.shape[-1] != cols):
        want = f"{ndim}-D" + (f" with {cols} columns" if cols is not None else "")
        raise ValueError(f"{name} must be {want}, got shape {a.shape}")
    return a


def _series(ax, t, y, joints, ylabel: str, title: str, scale: float = 1.0, labels=None) -> None:
    """Series ``y[:, j]`` against time, one line style and colour per column (label "Joint j")."""
    t = _check("t", t, 1)
    y = _check("y", y, 2)
    if y.shape[0] != t.shape[0]:
        raise ValueError(f"time has {t.shape[0]} samples but the series has {y.shape[0]}")
    for k, j in enumerate(joints):
        ax.plot(
            t,
            scale * y[:, j],
            linestyle=style.LINESTYLES[j],
            color=style.COLORS[j],
            label=f"Joint {j + 1}" if labels is None else labels[k],
        )
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best")


def _stick(ax, pts, color, lw: float = 1.6, alpha: float = 1.0, label=None) -> None:
    """One robot pose as a polyline of (K, 3) skeleton points (see fruitarm.viz.skeleton)."""
    ax.plot(
        pts[:, 0], pts[:, 1], pts[:, 2], "-o", color=color, lw=lw, ms=2.5, alpha=alpha, label=label
    )


def _axes3d(ax, title: str, lim=None) -> None:
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.set_zlabel("Z (m)")
    ax.set_title(title)
    set_limits(ax, lim)


# ----------------------------------------------------------------------------- chapter 3
@style.styled
def fig_3_4(ready, zero, frames=None, length: float = 0.1) -> Figure:
    """Figure 3-4: the Puma 560 in the ready pose and the zero pose.

    ready, zero: (K, 3) m skeleton points (:func:`fruitarm.viz.skeleton.skeleton`). frames:
    optional pair of (n+1, 4, 4) D-H frames of the two poses
    (:func:`fruitarm.kinematics.fkine_all`): a triad of ``length`` m on each (``x_i``, ``z_i``
    labelled), the joints labelled J1 ... Jn at the origins of frames 0 ... n-1, the base marked.
    """
    ready, zero = _check("ready", ready, 2, 3), _check("zero", zero, 2, 3)
    if frames is not None:
        frames = [_check("frames", f, 3) for f in frames]
        if len(frames) != 2 or any(f.shape[1:] != (4, 4) for f in frames):
            raise ValueError("frames must be two (n+1, 4, 4) arrays: the ready and zero poses")
    fig, axes = style.figure(1, 2, size=(7.5, 3.8), projection="3d")
    lim = cube(ready, zero)
    for k, (ax, pts, title) in enumerate(zip(axes, (ready, zero), ("Ready pose", "Zero pose"))):
        _stick(ax, pts, style.POSE_COLORS["initial"])
        if frames is not None:
            F = frames[k]
            ax.scatter(*F[0, :3, 3], marker="s", s=40, color="0.3", label="base")
            for i, T in enumerate(F):
                triad(ax, T, i, length)
                if i < len(F) - 1:
                    ax.text(
                        *(T[:3, 3] - 0.06 * T[:3, 2]),
                        f"J{i + 1}",
                        fontsize=7,
                        ha="right",
                        va="top",
                    )
        _axes3d(ax, title, lim)
    return fig


@style.styled
def fig_3_5(t, q) -> Figure:
    """Figure 3-5: joint angles of joints 1-3 (deg) against time, forward-kinematics example.

    t: (N,) s; q: (N, n) rad.
    """
    fig, (ax,) = style.figure()
    _series(ax, t, q, _JOINTS3, "Joint Angle (deg)", "Joint Angle Variation", scale=180 / np.pi)
    return fig


@style.styled
def fig_3_6(points, every: int = 5) -> Figure:
    """Figure 3-6 (static snapshot): the Puma moving from the ready pose, as the Toolbox's
    ``plot(puma560, q, 'noerase')`` leaves it: initial pose blue, final pose black, every
    ``every``-th pose in between grey.

    points: (N, K, 3) m skeletons along the trajectory.
    """
    pts = _check("points", points, 3, 3)
    if every < 1:
        raise ValueError(f"every must be >= 1, got {every}")
    fig, (ax,) = style.figure(size=(5.5, 5.0), projection="3d")
    for i in range(every, pts.shape[0] - 1, every):
        _stick(ax, pts[i], style.POSE_COLORS["between"], lw=1.0)
    _stick(ax, pts[0], style.POSE_COLORS["initial"], label="initial pose")
    _stick(ax, pts[-1], style.POSE_COLORS["final"], label="final pose")
    tip = pts[:, -1]
    ax.plot(
        tip[:, 0],
        tip[:, 1],
        tip[:, 2],
        ":",
        color=style.COLORS[1],
        lw=1.2,
        label="end-effector path",
    )
    _axes3d(ax, "Puma 560 Forward Kinematics", cube(pts))
    ax.legend(loc="upper left")
    return fig


def _trajectory3d(p, title: str, start_end: bool = True) -> Figure:
    p = _check("p", p, 2, 3)
    fig, (ax,) = style.figure(size=(5.5, 5.0), projection="3d")
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color=style.COLORS[0], label="end-effector")
    if start_end:
        ax.scatter(*p[0], color=style.POSE_COLORS["initial"], marker="o", label="start")
        ax.scatter(*p[-1], color=style.COLORS[1], marker="s", label="end")
        ax.legend(loc="upper left")
    _axes3d(ax, title, cube(p, pad=0.05))
    return fig


@style.styled
def fig_3_7(p) -> Figure:
    """Figure 3-7: the end-effector's 3-D path, forward-kinematics example. p: (N, 3) m."""
    return _trajectory3d(p, "End-effector 3D trajectory")


@style.styled
def fig_3_8(t, p) -> Figure:
    """Figure 3-8: end-effector X, Y, Z (m) against time. t: (N,) s; p: (N, 3) m."""
    fig, (ax,) = style.figure()
    _series(ax, t, p, (0, 1, 2), "Coordinate (m)", "End-effector Position", labels="XYZ")
    return fig


@style.styled
def fig_3_9(t, q, t_goal=None) -> Figure:
    """Figure 3-9: joint angles of joints 1-3 (deg) for the pick cycle of the inverse-kinematics
    example: reach, pause at the goal, return. t: (N,) s; q: (N, n) rad; ``t_goal`` (start, end)
    s of the pause, shaded.
    """
    fig, (ax,) = style.figure()
    _series(ax, t, q, _JOINTS3, "Joint Angle (deg)", "Joint Angle Variation", scale=180 / np.pi)
    if t_goal is not None:
        ax.axvspan(*t_goal, color="0.9", zorder=0, label="pause at the goal")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))  # beside the curves, not on them
    return fig


@style.styled
def fig_3_10(p) -> Figure:
    """Figure 3-10: the end-effector's straight-line path, inverse-kinematics example. p: (N, 3)
    m."""
    return _trajectory3d(p, "End-effector 3D trajectory")


@style.styled
def fig_ikine_all(points, titles, target=None) -> Figure:
    """All analytic inverse-kinematics solutions of one pose, side by side (the thesis shows one).

    points: (S, K, 3) m skeletons, one per solution (NaN rows: unreachable branch, left empty);
    titles: S labels; target: (3,) m, marked in every panel.
    """
    pts = _check("points", points, 3, 3)
    if len(titles) != pts.shape[0]:
        raise ValueError(f"titles must have {pts.shape[0]} labels, got {len(titles)}")
    ncols = 4
    nrows = -(-pts.shape[0] // ncols)
    fig, axes = style.figure(nrows, ncols, size=(10.0, 2.9 * nrows), projection="3d")
    finite = pts[np.all(np.isfinite(pts), axis=(1, 2))]
    extra = [] if target is None else [np.asarray(target, dtype=float)]
    lim = cube(finite if len(finite) else np.zeros((1, 3)), *extra)
    for ax, sol, title in zip(axes, pts, titles):
        if np.all(np.isfinite(sol)):
            _stick(ax, sol, style.POSE_COLORS["initial"], lw=1.4)
        if target is not None:
            ax.scatter(*np.asarray(target, dtype=float), color=style.COLORS[1], s=18)
        _axes3d(ax, title, lim)
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.label.set_size(7)
            axis.labelpad = -8
    for ax in axes[pts.shape[0] :]:
        ax.set_visible(False)
    return fig


# ----------------------------------------------------------------------------- chapter 4
@style.styled
def fig_4_1(t, qd, qdd, joints=_JOINTS6) -> Figure:
    """Figure 4-1: joint angular velocity (rad/s) and acceleration (rad/s^2) against time.

    t: (N,) s; qd, qdd: (N, n).
    """
    fig, axes = style.figure(2, 1, size=(6.4, 6.0))
    _series(axes[0], t, qd, joints, "Angular velocity (rad/s)", "Joint angular velocity")
    _series(
        axes[1], t, qdd, joints, "Angular acceleration (rad/s$^2$)", "Joint angular acceleration"
    )
    return fig


@style.styled
def fig_4_2(t, tau, joints=_JOINTS6) -> Figure:
    """Figure 4-2: joint torques (N m) of the model without motor friction. t: (N,) s; tau: (N,
    n)."""
    fig, (ax,) = style.figure()
    _series(ax, t, tau, joints, "Torque (N m)", "Joint torque, no motor friction")
    return fig


@style.styled
def fig_4_3(t, tau, joints=_JOINTS6) -> Figure:
    """Figure 4-3: joint torques (N m) of the model with motor friction. t: (N,) s; tau: (N, n)."""
    fig, (ax,) = style.figure()
    _series(ax, t, tau, joints, "Torque (N m)", "Joint torque, with motor friction")
    return fig


@style.styled
def fig_4_4(t, tau, tau_g, joints=(1, 2)) -> Figure:
    """Figure 4-4: total torque against gravity-load torque for joints 2 and 3 (N m).

    t: (N,) s; tau, tau_g: (N, n) N m (total, gravity only).
    """
    tau, tau_g = _check("tau", tau, 2), _check("tau_g", tau_g, 2)
    fig, axes = style.figure(1, len(joints), size=(7.5, 3.6))
    for ax, j in zip(axes, joints):
        ax.plot(t, tau[:, j], "-", color=style.COLORS[j], label="total load")
        ax.plot(t, tau_g[:, j], "--", color="0.3", label="gravity load")
        ax.fill_between(
            t, tau_g[:, j], tau[:, j], color=style.COLORS[j], alpha=0.15, label="motion share"
        )
        ax.set_xlabel("Time (s)")
        ax.set_ylabel("Torque (N m)")
        ax.set_title(f"Joint {j + 1}")
        ax.legend(loc="best")
    return fig


@style.styled
def fig_4_5(durations, taumax, taumax_nofriction=None, joints=_JOINTS3) -> Figure:
    """Figure 4-5: maximum |torque| of joints 1-3 (N m) against the picking duration (s).

    durations: (M,) s; taumax: (M, 3) N m with motor friction; taumax_nofriction: (M, 3) N m
    with Coulomb friction removed (dashed), optional.
    """
    d = _check("durations", durations, 1)
    fig, (ax,) = style.figure()
    for j in joints:
        ax.plot(
            d, np.asarray(taumax)[:, j], "-o", ms=3, color=style.COLORS[j], label=f"Joint {j + 1}"
        )
        if taumax_nofriction is not None:
            ax.plot(
                d,
                np.asarray(taumax_nofriction)[:, j],
                "--",
                color=style.COLORS[j],
                label=f"Joint {j + 1}, no Coulomb friction",
            )
    ax.set_xlabel("Picking duration (s)")
    ax.set_ylabel("Maximum |torque| (N m)")
    ax.set_title("Maximum joint torque against picking duration")
    ax.legend(loc="best", ncol=2)
    return fig
