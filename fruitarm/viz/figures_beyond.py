"""Figures and tables of the chapter "Beyond the thesis" (control, tours, velocity kinematics):
each draws results computed by :mod:`fruitarm.control` and :mod:`fruitarm.designer`, never
re-running a computation.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from . import style
from .tables import Table, fmt


def fig_tracking(results, limits=None) -> Figure:
    """Tracking error of each joint against time, one panel per controller (mrad).

    results: :class:`~fruitarm.control.ControlResult` s of the same reference.
    """
    fig, axes = style.figure(len(results), 1, size=(6.4, 1.9 * len(results) + 0.4))
    for ax, r in zip(axes, results):
        for j in range(r.q.shape[1]):
            ax.plot(
                r.t, 1e3 * r.error[:, j], color=style.COLORS[j], ls=style.LINESTYLES[j],
                label=f"joint {j + 1}",
            )  # fmt: skip
        sat = r.saturated.any(axis=1)
        if sat.any():
            lo, hi = ax.get_ylim()
            ax.fill_between(
                r.t[:-1], lo, hi, where=sat, color="0.85", step="post", label="saturated"
            )
            ax.set_ylim(lo, hi)
        ax.set_ylabel("error (mrad)")
        ax.set_title(f"{r.name}: max |e| = {1e3 * r.tracking_error_max.max():.2f} mrad")
    axes[-1].set_xlabel("time (s)")
    axes[0].legend(loc="upper right", ncol=4)
    return fig


def tracking_table(results, caption: str, labels=None) -> Table:
    """Max and RMS tracking error per joint (mrad), the share of saturated steps and the energy
    (J) of each run; ``labels`` name the rows (default the laws' names)."""
    n = results[0].q.shape[1]
    labels = [r.name for r in results] if labels is None else list(labels)
    header = (
        "controller",
        *(f"max |e{j + 1}| mrad" for j in range(n)),
        *(f"RMS e{j + 1} mrad" for j in range(n)),
        "saturated %",
        "energy J",
    )
    rows = tuple(
        (
            label,
            *(fmt(1e3 * v, 3) for v in r.tracking_error_max),
            *(fmt(1e3 * v, 3) for v in r.tracking_error_rms),
            f"{100 * r.saturated.any(axis=1).mean():.1f}",
            f"{r.energy:.0f}",
        )
        for label, r in zip(labels, results)
    )
    return Table(caption, header, rows)


def fig_robustness(rb) -> Figure:
    """Histogram over the draws of each joint's largest tracking error (mrad, log scale), the
    exact model's as a vertical line. rb: :class:`~fruitarm.control.robust.Robustness`."""
    e = 1e3 * rb.error_max
    n = e.shape[1]
    fig, axes = style.figure(1, n, size=(2.3 * n + 0.6, 2.8))
    lo, hi = np.log10(max(e.min(), 1e-6)), np.log10(e.max())
    bins = np.logspace(lo - 0.05, hi + 0.05, 30)
    for j, ax in enumerate(axes):
        ax.hist(e[:, j], bins=bins, color=style.COLORS[j], alpha=0.8)
        ax.axvline(1e3 * rb.exact["error_max"][j], color="black", ls="--", label="exact model")
        ax.set_xscale("log")
        ax.set_xlabel(f"max |e{j + 1}| (mrad)")
        ax.set_title(f"joint {j + 1}: median {np.median(e[:, j]):.2f}")
    axes[0].set_ylabel(f"draws (of {len(e)})")
    axes[0].legend(loc="upper left")
    return fig


def fig_tour(points, tour, design) -> Figure:
    """The tour seen from the robot (y, z of the tree frame): the fruits in visiting order joined
    by the tool's path, the ready pose's tool point, unreached fruits as grey crosses; beside
    it the total time and energy against reach-and-return."""
    P = np.atleast_2d(points)
    fig, (ax, bx) = style.figure(1, 2, size=(9.0, 3.8))
    q, _, _ = tour.motion.sample(np.linspace(0, tour.motion.duration, 4000))
    path = design.robot.fkine(q)[:, :3, 3]
    ax.plot(path[:, 1], path[:, 2], color="0.55", lw=0.8, label="tool path")
    o = tour.order
    sc = ax.scatter(P[o, 1], P[o, 2], c=np.arange(len(o)), cmap="viridis", s=14, zorder=3)
    fig.colorbar(sc, ax=ax, label="visiting order")
    if len(tour.unreached):
        u = tour.unreached
        ax.scatter(P[u, 1], P[u, 2], marker="x", color="0.6", s=10, lw=0.6, label="not reached")
    ready = design.robot.fkine(design.qready)[:3, 3]
    ax.plot(ready[1], ready[2], "k*", ms=9, label="ready pose")
    ax.set_xlabel("y (m), to the right seen from the robot")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="upper right", fontsize=7)
    rr = tour.reach_and_return
    x = np.arange(2)
    bx.bar(x - 0.2, [tour.total_time, rr["total_time"]], 0.4, color=style.COLORS[0], label="s")
    b2 = bx.twinx()
    b2.bar(x + 0.2, [tour.energy / 1e3, rr["energy"] / 1e3], 0.4, color=style.COLORS[1])
    b2.grid(False)
    bx.set_xticks(x, ["tour", "reach and\nreturn"])
    bx.set_ylabel("total time (s)", color=style.COLORS[0])
    b2.set_ylabel("energy (kJ)", color=style.COLORS[1])
    bx.set_title(f"{len(o)} fruits: {tour.total_time / rr['total_time']:.0%} of the time")
    return fig


def fig_manipulability_map(points, m, reached=None) -> Figure:
    """Velocity kinematics over a canopy seen from the robot (y, z): each reached fruit coloured
    by its inverse condition number ``s_min / s_max`` (0 singular, 1 isotropic), the fruits
    reached near a singularity circled, the others grey crosses; beside it their distribution.
    m: :class:`~fruitarm.designer.manipulability.Manipulability`."""
    P = np.atleast_2d(points)
    ok = np.isfinite(m.inverse_condition) if reached is None else np.asarray(reached)
    fig, (ax, bx) = style.figure(1, 2, size=(9.0, 3.8))
    if np.any(~ok):
        ax.scatter(P[~ok, 1], P[~ok, 2], marker="x", color="0.6", s=8, lw=0.6, label="not reached")
    sc = ax.scatter(
        P[ok, 1], P[ok, 2], c=m.inverse_condition[ok], cmap="magma", vmin=0, vmax=1, s=10
    )
    fig.colorbar(sc, ax=ax, label="inverse condition number")
    near = m.near_singular
    if near.any():
        ax.scatter(
            P[near, 1], P[near, 2], s=60, facecolors="none", edgecolors=style.COLORS[1],
            label=f"near a singularity (< {m.threshold:g})",
        )  # fmt: skip
    ax.set_xlabel("y (m), to the right seen from the robot")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="upper right", fontsize=7)
    bx.hist(m.inverse_condition[ok], bins=25, range=(0, 1), color=style.COLORS[0])
    bx.axvline(m.threshold, color=style.COLORS[1], ls="--")
    bx.set_xlabel("inverse condition number")
    bx.set_ylabel("fruits")
    bx.set_title(f"{int(near.sum())} of {int(ok.sum())} near a singularity")
    return fig


def tour_table(rows, caption: str) -> Table:
    """One row per tree: ``(name, fruits, tour s, reach-and-return s, tour J, r-a-r J)``."""
    header = ("tree", "fruits", "tour s", "reach and return s", "tour kJ", "reach and return kJ")
    body = tuple(
        (
            name,
            str(n),
            f"{t:.1f}",
            f"{rt:.1f}",
            f"{e / 1e3:.2f}",
            f"{re / 1e3:.2f}",
        )
        for name, n, t, rt, e, re in rows
    )
    return Table(caption, header, body)


__all__ = [
    "fig_manipulability_map",
    "fig_robustness",
    "fig_tour",
    "fig_tracking",
    "tour_table",
    "tracking_table",
]
