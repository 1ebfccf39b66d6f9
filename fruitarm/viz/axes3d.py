"""Small drawing helpers of the 3-D figures: equal-range axes around some points, a frame triad.

Every 3-D figure of :mod:`.figures`, :mod:`.figures_designer` and :mod:`.figures_teaching` uses
them, so a metre looks the same along x, y and z and a frame looks the same in every figure.
"""

from __future__ import annotations

import numpy as np

__all__ = ["AXIS_COLORS", "cube", "set_limits", "triad"]


def cube(*arrays, pad: float = 0.1) -> list[tuple[float, float]]:
    """Equal-range x, y, z limits (m) around every point of the given (..., 3) arrays, ``pad``
    m beyond the farthest.

    >>> cube([[0, 0, 0], [2, 1, 0]], pad=0.5)
    [(-0.5, 2.5), (-1.0, 2.0), (-1.5, 1.5)]
    """
    pts = np.concatenate([np.asarray(a, dtype=float).reshape(-1, 3) for a in arrays])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2 + pad
    return [(float(ci - r), float(ci + r)) for ci in c]


def set_limits(ax, lim=None) -> None:
    """Apply :func:`cube` limits (if given) to 3-D axes and make a metre equal along x, y, z."""
    if lim is not None:
        (x0, x1), (y0, y1), (z0, z1) = lim
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_zlim(z0, z1)
    ax.set_box_aspect((1, 1, 1))


#: Colours of a triad's x, y and z axes (red, green, blue as in every 3-D viewer).
AXIS_COLORS = {"x": "#D55E00", "y": "#009E73", "z": "#0072B2"}


def triad(ax, T, i: int, length: float, plane=None) -> None:
    """Frame ``i`` of pose ``T`` (4, 4) as three lines of ``length`` m (gids
    ``"frame<i>-<x|y|z>"``); labels x_i and z_i. ``plane``: the two coordinates (e.g. (0, 2)) of
    a 2-D axes, or None for 3-D axes."""
    o = T[:3, 3]
    keep = slice(None) if plane is None else list(plane)
    for k, name in enumerate("xyz"):
        (line,) = ax.plot(*np.c_[o, o + length * T[:3, k]][keep], color=AXIS_COLORS[name], lw=1.6)
        line.set_gid(f"frame{i}-{name}")
        if name in "xz":
            ax.text(
                *(o + 1.15 * length * T[:3, k])[keep],
                f"${name}_{{{i}}}$",
                color=AXIS_COLORS[name],
                fontsize=9,
                ha="center",
                va="center",
            )
