"""The picking tour of the designer app's design (beyond the thesis,
:mod:`fruitarm.designer.tour`): ``POST /api/tour`` and the tour's meshcat animation.

The app's one design (:func:`.payloads.app_design`, the page's a, b, d and pick cycle) is
passed in, so the tour belongs to the design on the page: its limits are that design's motor
sizing and pick cycle (:func:`~fruitarm.designer.tour.cycle_limits`). :func:`tour_payload`
answers ``{"ok", "design" {"a", "b", "d", "ik"}, "tour" {"order", "total_time_s", "energy_j",
"peak_torque_nm", ...}, "reach_and_return" {...}, "names" (the fruits in visiting order),
"sizing" {"peak_torque_nm", "peak_speed_rad_s", "peak_accel_rad_s2"} (the limits the legs keep),
"manipulability" {...} (at the five fruits, None where not reached), "animation" {"t" (K,) s,
"frames" (K, 8, 3) m, the arm's skeleton, "knots" the leg start and end times s}}``;
:func:`tour_animation` is the same tour as a meshcat page (``POST /api/tour-animation``).
"""

from __future__ import annotations

import numpy as np

from ..designer import FRUIT_NAMES
from ..designer.manipulability import manipulability
from ..designer.tour import Tour, picking_tour
from ..viz.skeleton import skeleton
from .html_report import motion_page

__all__ = ["FPS", "tour_animation", "tour_frames", "tour_payload"]

#: Frames per second of the animation's skeletons.
FPS = 10.0


def tour_frames(design, tour: Tour) -> tuple[np.ndarray, np.ndarray]:
    """Times (K,) s at :data:`FPS` over the whole tour and the joint angles there (K, 3) rad."""
    t = tour.motion.grid(FPS)
    return t, tour.motion.sample(t)[0]


def tour_payload(design) -> dict:
    """The tour of ``design``'s arm through its five fruits (see the module docstring); raises
    ValueError (the library's message) when there is none."""
    tour = picking_tour(design)
    t, q = tour_frames(design, tour)
    lim = tour.limits
    return {
        "ok": True,
        "design": {"a": design.a, "b": design.b, "d": design.d, "ik": design.ik},
        **tour.to_dict(),
        "names": [FRUIT_NAMES[i] for i in tour.order],
        "sizing": {
            "peak_torque_nm": lim.torque.tolist(),
            "peak_speed_rad_s": lim.speed.tolist(),
            "peak_accel_rad_s2": lim.accel.tolist(),
        },
        "manipulability": manipulability(design.robot, tour.q).to_dict(),
        "animation": {
            "t": t.tolist(),
            "frames": np.round(skeleton(design.robot, q), 4).tolist(),
            "knots": np.round(tour.motion.knots, 3).tolist(),
        },
    }


def tour_animation(design) -> str:
    """The tour of ``design`` (the frames of :func:`tour_frames`) as a self-contained meshcat
    page; ValueError when there is no tour, ImportError without meshcat."""
    tour = picking_tour(design)
    t, q = tour_frames(design, tour)
    page = motion_page(design, t, q, tour.q[tour.order], "Picking tour of the designed arm")
    if page is None:  # pragma: no cover - meshcat is in requirements.txt
        raise ImportError("meshcat is not installed")
    return page
