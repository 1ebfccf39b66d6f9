"""``POST /api/tour`` of the designer app: the picking tour of the five fruits (beyond the thesis,
:mod:`fruitarm.designer.tour`) with the velocity kinematics at each fruit, and the arm's
skeleton along the tour for the page to animate.

Body ``{"fruits": {name: [x, y, z]}, "rule": "thesis"}`` as for ``/api/design``; the answer is
``{"ok", "tour" {"order", "total_time_s", "energy_j", ...}, "reach_and_return" {...},
"names" (the fruits in visiting order), "manipulability" {...}, "animation" {"t" (K,) s,
"frames" (K, 8, 3) m}}``.
"""

from __future__ import annotations

import numpy as np

from ..designer import FRUIT_NAMES, PHYSICAL_INERTIA, RULES, design_arm
from ..designer.manipulability import manipulability
from ..designer.tour import picking_tour
from ..viz.skeleton import skeleton

__all__ = ["FPS", "tour_payload"]

#: Frames per second of the animation's skeletons.
FPS = 10.0


def tour_payload(fruits, rule: str = "thesis") -> dict:
    """The tour of the designed arm through its five fruits (see the module docstring)."""
    if rule not in RULES:
        raise ValueError(f"rule must be one of {', '.join(RULES)}, got {rule!r}")
    d = design_arm(fruits, rule=rule, inertia=PHYSICAL_INERTIA)
    tour = picking_tour(d)
    t = tour.motion.grid(FPS)
    frames = skeleton(d.robot, tour.motion.sample(t)[0])
    return {
        "ok": True,
        **tour.to_dict(),
        "names": [FRUIT_NAMES[i] for i in tour.order],
        "manipulability": manipulability(d.robot, tour.q).to_dict(),
        "animation": {"t": np.round(t, 3).tolist(), "frames": np.round(frames, 4).tolist()},
    }
