"""The ``design`` options beyond the thesis: ``--tour`` (a picking tour instead of
reach-and-return, :mod:`fruitarm.designer.tour`), ``--manipulability`` (velocity kinematics at
each fruit, :mod:`fruitarm.designer.manipulability`) and ``--canopy N`` (both over N fruits
sampled in the crown around the five, ``--seed``)::

    python -m fruitarm design --fruits peach --tour --json
    python -m fruitarm design --fruits citrus --canopy 200 --tour --manipulability --json

With ``--json`` the design's dictionary gains ``tour`` (``order``, ``total_time_s``,
``energy_j``, ...) and ``reach_and_return`` (``total_time_s``, ``energy_j``, ...), and
``manipulability`` (per fruit: ``yoshikawa``, ``sigma_min``, ``inverse_condition``,
``near_singular``). The order indexes the five fruits (``FRUIT_NAMES``) or the canopy's points
(``canopy.points``).
"""

from __future__ import annotations

import numpy as np

from ..designer.coverage import crown_fruits
from ..designer.fruits import FRUIT_NAMES
from ..designer.manipulability import manipulability
from ..designer.tour import choose_branches, cycle_limits, picking_tour

__all__ = ["add_options", "extend", "MAX_CANOPY", "text", "wanted"]

MAX_CANOPY = 5000


def add_options(d) -> None:
    """Add the options to the ``design`` parser ``d``."""
    d.add_argument("--tour", action="store_true", help="a picking tour of all fruits")
    d.add_argument(
        "--manipulability", action="store_true", help="velocity kinematics at each fruit"
    )
    d.add_argument("--canopy", type=int, metavar="N", help="N fruits sampled in the crown")
    d.add_argument("--seed", type=int, default=0, help="seed of --canopy (default 0)")


def wanted(args) -> bool:
    return bool(args.tour or args.manipulability or args.canopy is not None)


def extend(design, args) -> dict:
    """The extra results as a dict (raises ValueError for bad options)."""
    if args.canopy is not None and not 1 <= args.canopy <= MAX_CANOPY:
        raise ValueError(f"--canopy: {args.canopy} fruits must be in 1 ... {MAX_CANOPY}")
    if args.canopy is not None and not (args.tour or args.manipulability):
        raise ValueError("--canopy needs --tour or --manipulability")
    out: dict = {}
    points = design.points()
    if args.canopy is not None:
        points = crown_fruits(points, args.canopy, np.random.default_rng(args.seed))
        out["canopy"] = {"seed": args.seed, "points": points.round(6).tolist()}
    if args.tour:
        out.update(picking_tour(design, points).to_dict())
    if args.manipulability:
        q, _ = choose_branches(design, points, cycle_limits(design))
        out["manipulability"] = manipulability(design.robot, q).to_dict()
    return out


def text(extra: dict) -> list[str]:
    """Readable lines for the summary."""
    lines = []
    names = "canopy point" if "canopy" in extra else "fruit"
    if "tour" in extra:
        t, rr = extra["tour"], extra["reach_and_return"]
        order = t["order"] if "canopy" in extra else [FRUIT_NAMES[i] for i in t["order"]]
        shown = ", ".join(map(str, order[:12])) + (" ..." if len(order) > 12 else "")
        lines += [
            f"  picking tour ({len(order)} {names}s): {shown}",
            f"    tour              {t['total_time_s']:8.2f} s {t['energy_j']:9.1f} J",
            f"    reach-and-return  {rr['total_time_s']:8.2f} s {rr['energy_j']:9.1f} J",
        ]
    if "manipulability" in extra:
        m = extra["manipulability"]
        lines.append(
            f"  near a singularity (inverse condition < {m['threshold']}): "
            f"{m['near_singular_count']} {names}(s)"
        )
    return lines
