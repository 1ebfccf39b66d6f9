"""One place for the look of every thesis figure (matplotlib, no pyplot).

Figures are built as :class:`matplotlib.figure.Figure` objects with an Agg canvas attached
explicitly, so nothing here selects, switches or depends on a global backend: the code runs the
same in a headless test, a script or a Jupyter kernel (where ``%matplotlib inline`` displays a
returned Figure), and no figure is ever registered with pyplot's global figure manager.

Files written with :func:`save` carry no timestamp or software-version metadata (PNG, SVG and
PDF), and SVG element ids are salted with a fixed string, so the same figure gives the same bytes.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = [
    "COLORS",
    "DPI",
    "FIGSIZE",
    "figure",
    "LINESTYLES",
    "POSE_COLORS",
    "RC",
    "save",
    "styled",
]

#: Default figure size (inches) and resolution (dots per inch).
FIGSIZE = (6.4, 4.0)
DPI = 100

#: Line styles of the thesis's MATLAB listings: plot(t, q1, '-', t, q2, '--', t, q3, '-.').
LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 1)))
#: One colour per joint, used by every figure: six hues that stay apart in normal and
#: colour-blind vision (Okabe-Ito blue, vermillion, green, reddish purple; black; Tol's olive),
#: so that no two joints share a hue family (joints 1/6 and 2/5 used to be blue/sky blue and
#: vermillion/orange).
COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#000000", "#999933")
#: Colours of the thesis's Toolbox plot: initial pose blue, final pose black, in between grey.
POSE_COLORS = {"initial": "#0072B2", "final": "black", "between": "0.7"}

#: rcParams applied to every figure built here (via :func:`figure`).
RC: dict[Any, Any] = {
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "axes.grid": True,
    "grid.alpha": 0.4,
    "legend.fontsize": 8.0,
    "legend.frameon": False,
    "lines.linewidth": 1.4,
    "savefig.dpi": DPI,
    "svg.hashsalt": "fruitarm",
    "svg.fonttype": "path",
}

#: Metadata keys set to None remove matplotlib's defaults (software version, creation date).
_NO_METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "Creator": None, "Producer": None},
}


def styled(func):
    """Decorator: run a figure function with :data:`RC` active, so every artist it creates
    (labels, ticks, legends) takes the project style, whatever the caller's rcParams are."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with matplotlib.rc_context(RC):
            return func(*args, **kwargs)

    return wrapper


def figure(
    nrows: int = 1, ncols: int = 1, *, size=None, projection: str | None = None, **subplot_kw
) -> tuple[Figure, list]:
    """A new Figure in the project style and its axes as a flat list (row-major).

    ``size`` is (width, height) in inches (default :data:`FIGSIZE`); ``projection="3d"`` gives
    3-D axes. The Figure has an Agg canvas and constrained layout; it is not known to pyplot.

    >>> fig, axes = figure(1, 2)
    >>> len(axes), float(fig.get_dpi())
    (2, 100.0)
    """
    if nrows < 1 or ncols < 1:
        raise ValueError(f"nrows and ncols must be >= 1, got nrows={nrows}, ncols={ncols}")
    with matplotlib.rc_context(RC):
        fig = Figure(figsize=size or FIGSIZE, dpi=DPI, layout="constrained")
        FigureCanvasAgg(fig)
        kw = dict(subplot_kw)
        if projection is not None:
            kw["projection"] = projection
        axes = [fig.add_subplot(nrows, ncols, i + 1, **kw) for i in range(nrows * ncols)]
    return fig, axes


def save(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix: png, svg or pdf) without metadata
    that changes between runs. Returns the path.
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in _NO_METADATA:
        raise ValueError(f"path must end in one of {sorted(_NO_METADATA)}, got {path.name!r}")
    with matplotlib.rc_context(RC):
        fig.savefig(path, format=fmt, metadata=_NO_METADATA[fmt])
    return path
