"""Figures and tables of physically possible arms and of the three engines (beyond the thesis):
they draw what :mod:`fruitarm.designer.massmodel` and :mod:`fruitarm.engines` computed.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..designer.fruits import FRUIT_NAMES
from . import style
from .tables import Table

__all__ = ["engines_table", "fig_torque_change", "fig_triangle_margin", "torque_change_table"]

_JOINTS = ("joint 1", "joint 2", "joint 3")


def _bounded(x: float, floor: float | None) -> str:
    return f"< {floor:g}" if floor is not None and x < floor else f"{x:.1e}"


def engines_table(
    results: dict, caption: str, floor: float | None = None, pose_floor: dict | None = None
) -> Table:
    """``{model: [Agreement, ...]}`` -> one row per model, two columns per engine: the largest
    |tau - rne| (N m) and |tool pose - fkine| (m). ``floor``: smaller values show as ``< floor``;
    ``pose_floor``: ``{engine: floor}`` of an engine's pose column instead (an engine with float32
    poses).
    """
    models = list(results)
    engines = [a.engine for a in results[models[0]]]
    header = ("model", "states", *(f"{e} {q}" for e in engines for q in ("tau N m", "pose m")))
    pose_floor = pose_floor or {}

    def cells(a):
        return _bounded(a.rne, floor), _bounded(a.fkine, pose_floor.get(a.engine, floor))

    rows = tuple(
        (m, str(results[m][0].states), *(c for a in results[m] for c in cells(a))) for m in models
    )
    return Table(caption, header, rows)


def torque_change_table(changes: dict, caption: str) -> Table:
    """``{tree: TorqueChange}`` -> per tree and joint the largest peak torque of the thesis's
    model, the possible model's, and the largest change over the five picks (N m and %)."""
    rows = []
    for tree, c in changes.items():
        thesis, possible = np.nanmax(c.thesis, axis=0), np.nanmax(c.possible, axis=0)
        for j in range(3):
            rows.append(
                (
                    tree,
                    f"{c.a:.3f}",
                    _JOINTS[j],
                    f"{thesis[j]:.1f}",
                    f"{possible[j]:.1f}",
                    f"{c.largest()[j]:.2f}",
                    f"{100 * c.largest_relative()[j]:.1f}",
                )
            )
    header = (
        "tree",
        "a (m)",
        "joint",
        "peak, thesis (N m)",
        "peak, possible (N m)",
        "largest change (N m)",
        "largest change (%)",
    )
    return Table(caption, header, tuple(rows))


def fig_triangle_margin(a, margins: dict, threshold: float, trees: dict | None = None) -> Figure:
    """Link 2's smallest triangle margin ``min(I_a + I_b - I_c)`` against the link length.

    a: (M,) m; margins: ``{label: (M,) kg m^2}`` (e.g. the thesis's and the possible model);
    threshold: the length where the thesis's margin crosses 0 (m); trees: ``{name: a}`` marked.
    """
    a = np.asarray(a, dtype=float)
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.subplots()
    for k, (label, m) in enumerate(margins.items()):
        ax.plot(a, m, linestyle=style.LINESTYLES[k], color=style.COLORS[k], label=label)
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.axvline(threshold, color="0.5", lw=0.8, linestyle=":")
    ax.annotate(
        f"a = {threshold:.3f} m",
        (threshold, 0.0),
        xytext=(8, 12),
        textcoords="offset points",
    )
    for name, x in (trees or {}).items():
        ax.plot([x], [0.0], "v", color="0.2", ms=5)
        ax.annotate(name, (x, 0.0), xytext=(0, -14), textcoords="offset points", ha="center")
    ax.set_yscale("symlog", linthresh=1e-2)
    ax.set_xlabel("Link length a (m)")
    ax.set_ylabel("min(I_a + I_b - I_c) of link 2 (kg m^2)")
    ax.set_title("Triangle inequality of the upper arm")
    ax.legend(loc="best")
    fig.tight_layout()
    return fig


def fig_torque_change(changes: dict) -> Figure:
    """Relative change of each pick's peak torque, possible model against the thesis's, per
    tree (one group of bars per tree and fruit, one bar per joint), in %."""
    fig = Figure(figsize=(7.0, 3.6))
    ax = fig.subplots()
    labels, x0 = [], 0
    for tree, c in changes.items():
        rel = 100 * np.nan_to_num(c.relative)
        for i in range(rel.shape[0]):
            for j in range(3):
                ax.bar(
                    x0 + 0.27 * (j - 1),
                    rel[i, j],
                    width=0.25,
                    color=style.COLORS[j],
                    label=_JOINTS[j] if x0 == 0 else None,
                )
            labels.append(f"{tree} {FRUIT_NAMES[i]}")
            x0 += 1
    ax.set_xticks(range(len(labels)), labels, rotation=60, fontsize=7)
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_ylabel("peak torque change (%)")
    ax.set_title("Possible mass model against the thesis's, per pick")
    ax.legend(loc="best")
    fig.tight_layout()
    return fig
