"""The page of the designer app (:mod:`.designer_app`): ``index.html``, ``app.css`` and
``app.js`` in ``fruitarm/app/static`` (package data, read with :mod:`importlib.resources`),
nothing loaded from elsewhere. Layout after thesis Figure 5-4: the five fruits (x, y, z) and the
rule at the top left, the outputs a, b, d and the warnings beside them, the 3-D view at the top
right, the Inverse Kinematics and Inverse Dynamics plots below, then the peak-torque and motor
tables, the downloads and the orchard mode.

Element ids the browser test reads: ``in-<fruit>-<x|y|z>``, ``err-<fruit>``, ``out-a``,
``out-b``, ``out-d`` (text: 3 decimals, ``data-value``: full precision), ``warnings``,
``status``, ``plot-angles``, ``plot-torques`` (SVG), ``view3d`` (canvas), ``motors``, ``peaks``;
the picking tour (``tour.js``): ``tour`` (``data-state`` ok / none), ``tour-order``,
``tour-totals``, ``tour-peaks``, ``tour-manip``, ``tour-play``, ``tour-time`` (the frame shown:
``view3d``'s ``data-tour-frame`` and ``data-tour-tool``).

>>> sorted(ASSETS)
['app.css', 'app.js', 'index.html', 'tour.js']
>>> b"static/app.js" in asset("index.html")
True
"""

from __future__ import annotations

import functools
from importlib import resources

__all__ = ["ASSETS", "asset"]

#: The page's files and their media types: the only names the server serves from ``static``.
ASSETS = {
    "index.html": "text/html; charset=utf-8",
    "app.css": "text/css; charset=utf-8",
    "app.js": "text/javascript; charset=utf-8",
    "tour.js": "text/javascript; charset=utf-8",
}


@functools.cache
def asset(name: str) -> bytes:
    """The bytes of one of :data:`ASSETS` (KeyError for any other name)."""
    ASSETS[name]  # only the listed names: no path from a request reaches the file system
    return resources.files(__package__).joinpath("static", name).read_bytes()
