"""What the designer app's endpoints compute (:mod:`.designer_app` serves it): the app's one
design of five fruits (:func:`app_design`) and, from it, the page's JSON (:func:`design_payload`),
the report, the URDF, the pick-cycle and tour animations, the tour's JSON; the bundled trees, a
fruits file's five fruits and an orchard's designs. Pure functions of their inputs: no server,
no request; a bad input raises ValueError (``FruitError`` / ``OrchardError`` with its ``field``).

>>> p = design_payload(load_fruits("peach"))
>>> round(p["a"], 3), round(p["b"], 3), round(p["d"], 3), len(p["cycle"]["t"])
(1.651, 1.184, 1.77, 450)
"""

from __future__ import annotations

import functools
import tempfile
import threading
from pathlib import Path

import numpy as np

from .. import urdf
from ..designer import (
    FRUIT_NAMES,
    PHYSICAL_INERTIA,
    RULES,
    FruitError,
    NoPickCycle,
    bundled_trees,
    design_arm,
    load_fruits,
    motor_sizing,
)
from ..designer.fruits import fruits_from_text
from ..designer.orchard import design_orchard, parse_orchard
from ..jsonable import finite_or_none
from ..viz.skeleton import skeleton
from .html_report import ReportError, animation_page, write_report
from .tour_api import tour_animation, tour_payload

__all__ = [
    "animation_html",
    "app_design",
    "design_payload",
    "fruits_from_yaml",
    "IK",
    "MAX_YAML",
    "orchard_payload",
    "report_html",
    "tour_html",
    "tour_json",
    "trees_payload",
    "urdf_text",
]

#: Largest fruits YAML (bytes) accepted by ``/api/fruits``.
MAX_YAML = 64 * 1024
_RENDER = threading.Lock()  # matplotlib's rc_context (used by the report) is global state


def _r(x, nd=4):
    """Rounded nested lists for JSON (NaN -> None)."""
    return finite_or_none(x, nd)


def _warnings(design) -> list[str]:
    return [
        f"unreachable fruit: {n} ({why})" for n, why in design.unreachable_reasons().items()
    ] + [f"elbow below ground: {w}" for w in design.elbow_warnings()]


#: How the app (and the command line) solve the pick cycle's straight lines: the closed form,
#: ~20x faster than the thesis's ikine and on the same branch (``Design.ik``).
IK = "closed"


def app_design(fruits, rule: str = "thesis"):
    """The design every view of the app shows (page, report, animation, URDF): one
    :func:`~fruitarm.designer.design_arm` with :data:`IK`, so one pick cycle."""
    if rule not in RULES:
        raise ValueError(f"rule must be one of {', '.join(RULES)}, got {rule!r}")
    return design_arm(fruits, rule=rule, inertia=PHYSICAL_INERTIA, ik=IK)


def design_payload(fruits, rule: str = "thesis") -> dict:
    """Everything the page shows for five fruits (m, tree frame) and a sizing rule.

    Returns ``{"ok", "a", "b", "d" (m), "warnings", "peaks" {fruit: (3,) N m}, "motors"
    {column: (3,)} or None, "cycle" {"t" (K,) s, "q" (K, 3) deg, "tau" (K, 3) N m, "names",
    "fruit" (K,), "ik"} or None, "no_cycle" (why there is none, or None), "scene" {"fruits"
    (5, 3), "ready" (8, 3), "poses" [(8, 3)], "base", "trunk"} m, "result" (the JSON
    download)}``: the design's one pick cycle (:func:`app_design`). Raises ValueError
    (``FruitError`` with its ``field``) for bad input.
    """
    d = app_design(fruits, rule)
    warnings = _warnings(d)
    cycle = motors = no_cycle = None
    try:
        cycle = d.pick_cycle()
        motors = motor_sizing(cycle, robot=d.robot)
    except NoPickCycle as exc:
        no_cycle = str(exc)
        warnings.append(no_cycle)
    pts = d.points()
    poses = [] if cycle is None else [skeleton(d.robot, q) for q in cycle.qreach]
    result = d.to_dict() | {
        "rule": rule,
        "fruits": d.fruits.as_dict(),
        "warnings": warnings,
        "lowest_elbow": dict(zip(FRUIT_NAMES, _r(d.lowest_elbow()))),
        "pick_cycle": {"fruits": list(d.cycle_fruits()) if cycle else [], "ik": d.ik},
    }
    out = {
        "ok": True,
        "a": d.a,
        "b": d.b,
        "d": d.d,
        "rule": rule,
        "warnings": warnings,
        "peaks": {n: _r(row, 1) for n, row in zip(FRUIT_NAMES, d.max_torque_array())},
        "scene": {
            "fruits": _r(pts),
            "names": list(FRUIT_NAMES),
            "ready": _r(skeleton(d.robot, d.qready)),
            "poses": [_r(p) for p in poses],
            "base": [d.d, 0.0, d.b],
            "trunk": float(max(pts[:, 2].max(), d.b)),
        },
        "cycle": None,
        "motors": None,
        "no_cycle": no_cycle,
    }
    if cycle is not None:
        out["cycle"] = {
            "t": _r(cycle.t, 3),
            "q": _r(np.degrees(cycle.q_ik), 2),
            "tau": _r(cycle.tau, 2),
            "names": list(cycle.names),
            "fruit": cycle.fruit.astype(int).tolist(),
            "ik": d.ik,
        }
        out["motors"] = {
            k: _r(getattr(motors, k), 3)
            for k in (
                "peak_torque",
                "rms_torque",
                "peak_speed",
                "peak_power",
                "gear",
                "motor_peak_torque",
                "motor_rms_torque",
                "motor_peak_rpm",
            )
        }
        result["motors"] = out["motors"]
    out["result"] = result
    return out


@functools.cache
def trees_payload() -> dict:
    """``{"trees": {name: {fruit: [x, y, z]}}, "rules": [...], "fruits": [...]}``."""
    return {
        "trees": {n: load_fruits(n).as_dict() for n in bundled_trees()},
        "rules": list(RULES),
        "fruits": list(FRUIT_NAMES),
    }


def fruits_from_yaml(text: str) -> dict:
    """The five fruits of a fruits YAML file's text (:func:`~fruitarm.designer.fruits_from_text`,
    safe_load within the YAML limits)."""
    if len(text.encode("utf-8")) > MAX_YAML:
        raise FruitError("upload", f"fruits file: larger than the limit of {MAX_YAML // 1024} KiB")
    return fruits_from_text(text).as_dict()


def report_html(fruits, rule: str = "thesis") -> str:
    """The designer's HTML report (the CLI's ``--report``) of the app's design, as one string;
    ValueError with the library's message when there is none to write (no pick cycle)."""
    d = app_design(fruits, rule)
    with _RENDER, tempfile.TemporaryDirectory(prefix="fruitarm-app-") as tmp:
        try:
            write_report(d, Path(tmp) / "report")
        except ReportError as exc:
            raise FruitError("report", str(exc)) from None
        return (Path(tmp) / "report" / "report.html").read_text(encoding="utf-8")


def urdf_text(fruits, rule: str = "thesis") -> str:
    """The URDF of the designed arm (``fruitarm.urdf.to_urdf``, deferred: a separate module)."""
    return urdf.to_urdf(app_design(fruits, rule).robot, name="fruit_picking_arm")


def animation_html(fruits, rule: str = "thesis") -> str:
    """The design's pick cycle as a self-contained meshcat page (the report's, framed on the
    arm and the fruits); ValueError (:class:`~fruitarm.designer.NoPickCycle`) when there is
    none, ImportError without meshcat."""
    d = app_design(fruits, rule)
    page = animation_page(d, d.pick_cycle())
    if page is None:  # pragma: no cover - meshcat is in requirements.txt
        raise ImportError("meshcat is not installed")
    return page


def tour_json(fruits, rule: str = "thesis") -> dict:
    """The picking tour of the app's design (:func:`.tour_api.tour_payload`)."""
    return tour_payload(app_design(fruits, rule))


def tour_html(fruits, rule: str = "thesis") -> str:
    """The app's design's picking tour as a meshcat page (:func:`.tour_api.tour_animation`)."""
    return tour_animation(app_design(fruits, rule))


def orchard_payload(text: str, fmt: str = "csv", cover: float = 0.9) -> dict:
    """The orchard designs of a CSV / YAML file's text as JSON (see :mod:`.orchard`)."""
    return design_orchard(parse_orchard(text, fmt=fmt), cover=cover).to_dict()
