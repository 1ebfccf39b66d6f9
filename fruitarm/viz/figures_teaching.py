"""Teaching diagrams the thesis shows as sketches, drawn from the model: ``fig_b_1(robot, q)``.

The book's own figures carry numbers that never reuse a thesis number ("Figure B-1"):

- :func:`fig_b_1` — the D-H frames of a robot (thesis Figure 3-3 for the Puma 560): one triad
  per frame 0..n at its ``fkine_all`` origin, ``x_i`` and ``z_i`` labelled, the non-zero ``a_i``
  and ``d_i`` marked on the link segments and every ``alpha_i`` listed;
- :func:`fig_b_2` — the vectors of the Newton-Euler recursion on two links (thesis Figures 2-8
  and 2-9): ``p*_i`` from origin ``i-1`` to origin ``i`` and ``r*_i`` from origin ``i`` to the
  centre of mass of link ``i``;
- :func:`fig_b_3` — the designer's geometry (thesis Figures 5-2, 5-5, 5-12): the tree frame, the
  arm on its pedestal in a pose, and its ``a``, ``b`` and ``d``.

Each function takes a robot and arrays and only draws them (frames from
:func:`fruitarm.kinematics.fkine_all`, link segments from :mod:`fruitarm.viz.skeleton`). Every
triad's three lines carry a ``gid`` ``"frame<i>-<x|y|z>"`` so that tests can read them back.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..kinematics import fkine_all
from . import style
from .axes3d import cube, set_limits, triad
from .skeleton import link_corners, link_frames, skeleton

__all__ = ["fig_b_1", "fig_b_2", "fig_b_3"]

_ARM = "0.35"


def _check_q(robot, q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.n,):
        raise ValueError(f"q must have shape ({robot.n},), got {q.shape}")
    return q


@style.styled
def fig_b_1(robot, q, length: float = 0.12) -> Figure:
    """Figure B-1 (after thesis Figure 3-3): the D-H frames 0..n of ``robot`` at ``q`` (n,) rad.

    A triad of ``length`` m per frame at the origins of :func:`~fruitarm.kinematics.fkine_all`
    (the last one includes the tool transform), the stick figure of the links, the non-zero
    ``a_i`` and ``d_i`` written beside their segments and the twists ``alpha_i`` in a list.
    """
    q = _check_q(robot, q)
    F = fkine_all(robot, q)  # (n+1, 4, 4)
    fig, (ax,) = style.figure(size=(6.8, 5.6), projection="3d")
    pts = skeleton(robot, q)
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color=_ARM, lw=2.5, alpha=0.6)
    for i, T in enumerate(F):
        triad(ax, T, i, length * (1 + 0.25 * (i % 3)))
    frames = link_frames(robot, q)
    corners = link_corners(robot)
    for j in range(robot.n):
        R, p = frames[j + 1, :3, :3], frames[j + 1, :3, 3]
        start, elbow, end = (R @ c + p for c in corners[j])
        if robot.d[j] != 0:
            ax.text(*(start + elbow) / 2, f"  $d_{{{j + 1}}}$={robot.d[j]:.4g}", fontsize=8)
        if robot.a[j] != 0:
            ax.text(*(elbow + end) / 2, f"  $a_{{{j + 1}}}$={robot.a[j]:.4g}", fontsize=8)
    twists = "\n".join(
        f"$\\alpha_{{{j + 1}}}$ = {np.degrees(robot.alpha[j]):+.0f}°" for j in range(robot.n)
    )
    ax.text2D(0.0, 1.0, twists, transform=ax.transAxes, va="top", fontsize=8)
    set_limits(ax, cube(pts, F[:, :3, 3], pad=length))
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.set_zlabel("Z (m)")
    ax.set_title(f"D-H frames of the {robot.name}")
    return fig


@style.styled
def fig_b_2(robot, q, links=(1, 2), length: float = 0.15) -> Figure:
    """Figure B-2 (after thesis Figures 2-8 and 2-9): ``p*_i`` and ``r*_i`` on two links.

    robot: a planar arm (joint axes along z) or any arm seen from above (x-y plane); q: (n,) rad;
    links: the two links (1-based) whose vectors are drawn. ``p*_i`` runs from the origin of
    frame ``i-1`` to that of frame ``i``; ``r*_i`` from the origin of frame ``i`` to the centre
    of mass of link ``i`` (``robot.com[i-1]`` in frame ``i``); the centres of mass are dots.
    """
    q = _check_q(robot, q)
    F = fkine_all(robot, q)
    fig, (ax,) = style.figure(size=(6.4, 4.4))
    o = F[:, :3, 3]
    ax.plot(o[:, 0], o[:, 1], "-", color=_ARM, lw=5, alpha=0.35, solid_capstyle="round")
    for i, T in enumerate(F):
        triad(ax, T, i, length, plane=(0, 1))
    arrow = {"arrowstyle": "-|>", "lw": 1.6, "shrinkA": 0, "shrinkB": 0}
    for i in links:
        if not 1 <= i <= robot.n:
            raise ValueError(f"links must be in 1..{robot.n}, got {i}")
        com = F[i, :3, :3] @ robot.com[i - 1] + o[i]
        ax.annotate("", o[i, :2], o[i - 1, :2], arrowprops={**arrow, "color": "black"})
        ax.text(*(o[i - 1, :2] + o[i, :2]) / 2, f"  $p^*_{{{i}}}$", va="bottom", fontsize=10)
        ax.annotate("", com[:2], o[i, :2], arrowprops={**arrow, "color": "#CC79A7"})
        ax.text(
            *(o[i, :2] + com[:2]) / 2,
            f"$r^*_{{{i}}}$  ",
            color="#CC79A7",
            ha="right",
            va="top",
            fontsize=10,
        )
        ax.plot(*com[:2], "o", color="#CC79A7", ms=6, gid=f"com{i}")
        ax.text(*com[:2], f"  $m_{{{i}}}$", color="#CC79A7", va="top", fontsize=9)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("$x_0$ (m)")
    ax.set_ylabel("$y_0$ (m)")
    ax.set_title("Vectors of the Newton-Euler recursion")
    return fig


@style.styled
def fig_b_3(robot, q, a: float, b: float, d: float, fruits, names=None) -> Figure:
    """Figure B-3 (after thesis Figures 5-2, 5-5 and 5-12): the designer's geometry, side view.

    robot: the designed arm in the tree frame (origin at the trunk on the ground, x towards the
    robot, z up); q: (3,) rad pose to draw; a, b, d: link length, base height and base distance
    (m); fruits: (K, 3) m in the tree frame; names: K labels (default 1..K).
    """
    q = _check_q(robot, q)
    fruits = np.asarray(fruits, dtype=float)
    if fruits.ndim != 2 or fruits.shape[1] != 3:
        raise ValueError(f"fruits must have shape (K, 3), got {fruits.shape}")
    names = [str(k + 1) for k in range(len(fruits))] if names is None else list(names)
    fig, (ax,) = style.figure(size=(6.4, 4.6))
    top = fruits[:, 2].max() + 0.3
    ax.axhline(0.0, color="0.3", lw=1.0)
    ax.plot([0, 0], [0, top], color="#8B5A2B", lw=3, label="trunk")
    ax.plot([d, d], [0, b], color="0.4", lw=5, solid_capstyle="butt", label="pedestal")
    pts = skeleton(robot, q)
    ax.plot(pts[:, 0], pts[:, 2], "-o", color="#E69F00", lw=2.5, ms=4, label="arm")
    ax.plot(fruits[:, 0], fruits[:, 2], "o", color="#D55E00", ms=7, label="fruits")
    for p, n in zip(fruits, names):
        ax.text(p[0], p[2], f"  {n}", fontsize=8, va="center")
    triad(ax, np.eye(4), 0, 0.3 * a, plane=(0, 2))  # the tree frame at the trunk
    both = {"arrowstyle": "<->", "lw": 0.9}
    ax.annotate("", (0, -0.12 * a), (d, -0.12 * a), arrowprops=both)
    ax.text(d / 2, -0.12 * a, "d", ha="center", va="top", fontsize=10)
    ax.annotate("", (d + 0.1 * a, 0), (d + 0.1 * a, b), arrowprops=both)
    ax.text(d + 0.13 * a, b / 2, "b", va="center", fontsize=10)
    elbow, tip = pts[4], pts[-1]  # end of link 2, tool point
    ax.text(*(pts[0, [0, 2]] + elbow[[0, 2]]) / 2, "  a", fontsize=10, color="#B06000")
    ax.text(*(elbow[[0, 2]] + tip[[0, 2]]) / 2, "  a", fontsize=10, color="#B06000")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x, towards the robot (m)")
    ax.set_ylabel("z, up (m)")
    ax.set_title(f"Designed arm: a = {a:.3f} m, b = {b:.3f} m, d = {d:.3f} m")
    ax.legend(loc="upper right")
    return fig
