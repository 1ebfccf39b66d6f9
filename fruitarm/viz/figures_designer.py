"""One function per figure of thesis chapter 5 (the Fruit Picking Arm Designer), and the designer's
own plots beyond the thesis: ``fig_5_9(result) -> Figure``.

Inputs are the designer's results (:class:`fruitarm.designer.Design`, its
:class:`~fruitarm.designer.PickCycle`, the regenerated tables of
:mod:`fruitarm.thesis.ch5`, coverage / duration results); the functions only draw
(rad -> deg is the only arithmetic, plus the poses drawn by Figure 5-6). Style: :mod:`.style`.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from . import style
from .axes3d import cube, set_limits
from .skeleton import skeleton

__all__ = [
    "fig_5_11",
    "fig_5_13",
    "fig_5_15",
    "fig_5_6",
    "fig_5_9",
    "fig_arm_3d",
    "fig_pick_angles",
    "fig_pick_torques",
    "fig_torque_map",
]

_FRUIT = "#E69F00"  # fruit markers (the thesis highlights the fruits in orange)
_ARM = style.POSE_COLORS["initial"]


def _cycle(result):
    return result.pick_cycle() if hasattr(result, "pick_cycle") else result


def _joint_lines(ax, t, y, ylabel, title, scale=1.0, names=None, fruit=None):
    for j in range(y.shape[1]):
        ax.plot(
            t,
            scale * y[:, j],
            linestyle=style.LINESTYLES[j],
            color=style.COLORS[j],
            label=f"Joint {j + 1}",
        )
    if fruit is not None and names is not None:
        for i, name in enumerate(names):
            ti = t[fruit == i]
            ax.axvspan(ti[0], ti[-1], color="0.5", alpha=0.06 if i % 2 else 0.0, lw=0)
            ax.text(
                (ti[0] + ti[-1]) / 2,
                1.0,
                name,
                transform=ax.get_xaxis_transform(),
                ha="center",
                va="bottom",
                fontsize=7,
            )
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, pad=14)
    ax.legend(loc="best")


@style.styled
def _pick_figure(result) -> Figure:
    c = _cycle(result)
    fig, (ax1, ax2) = style.figure(2, 1, size=(6.4, 6.6))  # stacked: full-size fonts
    _joint_lines(
        ax1,
        c.t,
        c.q_ik,
        "Joint angle (deg)",
        "Inverse Kinematics",
        np.degrees(1.0),
        c.names,
        c.fruit,
    )
    _joint_lines(ax2, c.t, c.tau, "Joint torque (N m)", "Inverse Dynamics", 1.0, c.names, c.fruit)
    return fig


@style.styled
def fig_pick_angles(result) -> Figure:
    """The GUI's "Inverse Kinematics" plot: joint angles (deg) of the pick cycle (one panel)."""
    c = _cycle(result)
    fig, (ax,) = style.figure(size=(5.6, 3.8))
    _joint_lines(
        ax,
        c.t,
        c.q_ik,
        "Joint angle (deg)",
        "Inverse Kinematics",
        np.degrees(1.0),
        c.names,
        c.fruit,
    )
    return fig


@style.styled
def fig_pick_torques(result) -> Figure:
    """The GUI's "Inverse Dynamics" plot: joint torques (N m) of the pick cycle (one panel)."""
    c = _cycle(result)
    fig, (ax,) = style.figure(size=(5.6, 3.8))
    _joint_lines(ax, c.t, c.tau, "Joint torque (N m)", "Inverse Dynamics", 1.0, c.names, c.fruit)
    return fig


def fig_5_9(result) -> Figure:
    """Figure 5-9: the peach tree's pick cycle, joint angles (IK) and torques (ID) of joints 1-3.

    result: a :class:`~fruitarm.designer.Design` or its :class:`~fruitarm.designer.PickCycle`.
    """
    return _pick_figure(result)


def fig_5_11(result) -> Figure:
    """Figure 5-11: the citrus tree's pick cycle (as :func:`fig_5_9`)."""
    return _pick_figure(result)


@style.styled
def fig_5_6(design, extended) -> Figure:
    """Figure 5-6: the fully extended arm reaching the top and bottom of the sized span.

    Side view (tree frame x-z plane): trunk, fruits (numbered 1-5 as in Figure 5-5), the base on
    its pedestal, the ready pose (its tip at the front fruit's depth), and the two fully extended
    poses that the sizing rule is built on: ``2a`` reaching ``R`` above and below the base at one
    link length deeper than the front fruit. ``extended``: those two poses (2, 3) rad, as
    :meth:`fruitarm.designer.Design.extended_poses` computes them.
    """
    r, s = design.robot, design.sizing
    R, xf = s.radius, float(design.fruits.front[0])
    fig, (ax,) = style.figure(size=(6.4, 4.6))
    pts = design.points()
    top = max(pts[:, 2].max(), design.b + R) + 0.3
    ax.axhline(0.0, color="0.3", lw=1.0)
    ax.plot([0, 0], [0, top], color="#8B5A2B", lw=3, label="trunk (x = 0)")
    ax.plot([design.d, design.d], [0, design.b], color="0.4", lw=4, solid_capstyle="butt")
    ready = skeleton(r, design.qready)
    ax.plot(ready[:, 0], ready[:, 2], "-o", color=_ARM, ms=3, lw=2, label="ready pose")
    depth = xf - design.a
    for sign, q in zip((1, -1), np.asarray(extended, dtype=float)):
        sk = skeleton(r, q)
        ax.plot(
            sk[:, 0],
            sk[:, 2],
            "--o",
            color="black",
            ms=3,
            lw=1.4,
            label="fully extended, 2a" if sign > 0 else None,
        )
    ax.axvline(xf, color="0.6", lw=0.8, ls=":")
    ax.axvline(depth, color="0.6", lw=0.8, ls=":")
    ax.annotate(
        "", (depth, design.b), (depth, design.b + R), arrowprops={"arrowstyle": "<->", "lw": 0.8}
    )
    ax.text(depth, design.b + R / 2, " R", va="center")
    ax.annotate(
        "",
        (depth, design.b - 0.1 * R),
        (design.d, design.b - 0.1 * R),
        arrowprops={"arrowstyle": "<->", "lw": 0.8},
    )
    ax.text((depth + design.d) / 2, design.b - 0.1 * R, "a + a/√2", ha="center", va="top")
    ax.scatter(pts[:, 0], pts[:, 2], s=40, color=_FRUIT, edgecolor="k", zorder=5, label="fruits")
    for k, p in enumerate(pts):
        ax.annotate(
            str(k + 1), (p[0], p[2]), xytext=(4, 4), textcoords="offset points", fontsize=8
        )
    ax.set_xlabel("x (m), towards the robot")
    ax.set_ylabel("z (m)")
    ax.set_title(
        f"Fully extended arm: a = {design.a:.3f} m, b = {design.b:.3f} m, d = {design.d:.3f} m"
    )
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="upper left", fontsize=7)
    return fig


def _thesis_markers(ax, x, y, color, label):
    ax.plot(x, y, "o", mfc="none", color=color, ms=5, label=label)


@style.styled
def fig_5_13(table, thesis=None) -> Figure:
    """Figure 5-13: the maximum torque of each joint (over the three fruits) against the arm
    length a. table: :class:`~fruitarm.thesis.ch5.Table51`; thesis: the printed table
    (:func:`~fruitarm.thesis.ch5.thesis_table_5_1`) drawn as open circles, optional.
    """
    fig, (ax,) = style.figure()
    order = np.argsort(table.a)
    peak = table.torque.max(axis=1)  # (rows, joints)
    for j in range(3):
        ax.plot(
            table.a[order],
            peak[order, j],
            linestyle=style.LINESTYLES[j],
            color=style.COLORS[j],
            label=f"Joint {j + 1}",
        )
        if thesis is not None:
            cols = [thesis[f"{f}_j{j + 1}"] for f in ("highest", "lowest", "side")]
            _thesis_markers(
                ax,
                thesis["a"],
                np.max(cols, axis=0),
                style.COLORS[j],
                "thesis (Table 5-1)" if j == 0 else None,
            )
    ax.set_xlabel("Arm length a (m)")
    ax.set_ylabel("Maximum joint torque (N m)")
    ax.set_title("Joint maximum torques for different arm cases")
    ax.legend(loc="upper left")
    return fig


@style.styled
def fig_5_15(table, thesis=None) -> Figure:
    """Figure 5-15: torques of joints 2 and 3 against the fruit height on the hedge.

    table: :class:`~fruitarm.thesis.ch5.Table52`; thesis: the printed Table 5-2
    (open circles), optional.
    """
    fig, (ax,) = style.figure()
    order = np.argsort(table.height)
    for k, j in enumerate((1, 2)):
        ax.plot(
            table.height[order],
            table.torque[order, k],
            linestyle=style.LINESTYLES[j],
            color=style.COLORS[j],
            label=f"Joint {j + 1}",
        )
        if thesis is not None:
            _thesis_markers(
                ax,
                thesis["height"],
                thesis[f"j{j + 1}"],
                style.COLORS[j],
                "thesis (Table 5-2)" if k == 0 else None,
            )
    ax.set_xlabel("Fruit height (m)")
    ax.set_ylabel("Maximum joint torque (N m)")
    ax.set_title("Joint torque variation for hedge harvesting")
    ax.legend(loc="best")
    return fig


@style.styled
def fig_arm_3d(design, q=None) -> Figure:
    """3-D view of the designed arm in the ready pose (blue) and, if given, the poses ``q``
    (K, 3) rad (grey; NaN rows skipped), with the fruits, the trunk and the base's pedestal."""
    r = design.robot
    fig, (ax,) = style.figure(size=(5.6, 4.8), projection="3d")
    pts = design.points()
    poses = [design.qready] + (
        [] if q is None else [qi for qi in np.atleast_2d(q) if np.all(np.isfinite(qi))]
    )
    sks = [skeleton(r, qi) for qi in poses]
    for i, sk in enumerate(sks):
        ax.plot(
            sk[:, 0],
            sk[:, 1],
            sk[:, 2],
            "-o",
            ms=2.5,
            lw=1.8,
            color=_ARM if i == 0 else "0.45",
            alpha=1.0 if i == 0 else 0.7,
        )
    ax.plot([design.d, design.d], [0, 0], [0, design.b], color="0.4", lw=4)
    ax.plot([0, 0], [0, 0], [0, max(pts[:, 2].max(), design.b)], color="#8B5A2B", lw=3)
    ax.scatter(
        pts[:, 0], pts[:, 1], pts[:, 2], s=40, color=_FRUIT, edgecolor="k", depthshade=False
    )
    for name, p in zip(design.names, pts):
        ax.text(p[0], p[1], p[2], f" {name}", fontsize=7)
    set_limits(ax, cube(pts, *sks, [[design.d, 0, 0], [0, 0, 0]]))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("Designed arm and fruits (tree frame)")
    return fig


@style.styled
def fig_torque_map(cov, joints=(1, 2)) -> Figure:
    """Torque map over a canopy (beyond the thesis): each fruit seen from the robot (y, z),
    coloured by the peak torque of picking it, one panel per joint (default joints 2 and 3);
    fruits out of reach or outside the joint limits are grey crosses.

    cov: :class:`~fruitarm.designer.coverage.Coverage`.
    """
    fig, axes = style.figure(1, len(joints), size=(4.4 * len(joints), 4.0))
    ok = cov.within_limits
    P = cov.points
    for ax, j in zip(axes, joints):
        if np.any(~ok):
            ax.scatter(
                P[~ok, 1], P[~ok, 2], s=6, marker="x", color="0.6", lw=0.6, label="not reached"
            )
        sc = ax.scatter(P[ok, 1], P[ok, 2], c=cov.peak[ok, j], s=6, cmap="viridis")
        fig.colorbar(sc, ax=ax, label=f"peak joint {j + 1} torque (N m)")
        ax.set_xlabel("y (m), to the right seen from the robot")
        ax.set_ylabel("z (m)")
        ax.set_title(f"Joint {j + 1}: {100 * cov.fraction:.1f} % of {len(P)} fruits reached")
        ax.set_aspect("equal", adjustable="datalim")
        if np.any(~ok):
            ax.legend(loc="upper right")
    return fig
