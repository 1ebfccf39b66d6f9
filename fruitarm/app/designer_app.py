"""The Fruit Picking Arm Designer of thesis Ch. 5 (Figure 5-4) as a small local web app.

``python -m fruitarm app [--port P]`` serves one page (:mod:`.designer_page`) and a few JSON
endpoints with Starlette on uvicorn (:mod:`.server`: bound to ``127.0.0.1``, a Host allow-list,
POSTs only as JSON from the page's own Origin, size, depth, time and connection limits); in
JupyterLab :func:`show` serves the same page from a thread of the kernel and shows it in an
iframe. The page sends the inputs as typed and draws what comes back: a, b, d, the warnings, a
3-D stick view of the arm and the fruits, the joint-angle and joint-torque plots of the pick
cycle (SVG), the peak torques and the motor sizing. Nothing on the page is fetched from anywhere
but the server (a Content-Security-Policy says so).

Why not Voila or Panel: no kernel per visitor, one process that starts in a second, a binding
we control (127.0.0.1), an update that is one HTTP round trip of a few tens of ms (the pick
cycle uses the closed-form angles, ``pick_cycle(..., ik="closed")``), and a page whose every
element a test can read by id.

The arm's links use the physically possible mass model
(:data:`~fruitarm.designer.PHYSICAL_INERTIA`, ``inertia="stretch"``), as the CLI does by default;
its URDF is then one every simulator accepts.

Endpoints (all answers JSON unless noted; a bad input is ``{"ok": false, "errors": {field:
message}}`` with status 200; a refused request 400/403/408/413/421/503 with ``{"request":
message}``; a bug 500 - the server keeps serving):

- ``GET /`` the page; ``GET /api/trees`` the bundled trees' fruits and the sizing rules;
- ``POST /api/design`` ``{"fruits": {name: [x, y, z]}, "rule"}`` -> the design
  (:func:`design_payload`);
- ``POST /api/fruits`` ``{"text"}`` a fruits YAML file's text -> its five fruits;
- ``POST /api/report`` / ``/api/urdf`` / ``/api/animation`` the same body as ``/api/design`` ->
  the HTML report, the URDF (``fruitarm.urdf``), the meshcat animation page (text);
- ``POST /api/orchard`` ``{"text", "format": "csv"|"yaml", "cover"}`` -> the orchard designs
  (:func:`fruitarm.designer.orchard.design_orchard`), at most :data:`ORCHARD_TREES` trees
  (413 beyond, before the work starts);
- ``POST /api/tour`` / ``/api/tour-animation`` the same body as ``/api/design`` -> the picking
  tour of the same design (:mod:`.tour_api`: order, time and energy against reach-and-return,
  peak torques against the motor sizing, the velocity kinematics at each fruit, the skeleton's
  frames the page animates) / the tour as a meshcat page (text).

>>> p = design_payload(load_fruits("peach"))
>>> round(p["a"], 3), round(p["b"], 3), round(p["d"], 3), len(p["cycle"]["t"])
(1.651, 1.184, 1.77, 450)
"""

from __future__ import annotations

import functools
import re
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np
from starlette.applications import Starlette
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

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
from ..designer.orchard import FieldTooLong, OrchardError, design_orchard, parse_orchard
from ..jsonable import finite_or_none
from ..textsafe import LINE_CHARS, shorten
from ..viz.skeleton import skeleton
from .designer_page import ASSETS, asset
from .html_report import ReportError, animation_page, write_report
from .server import HOST, LIMITS, AppServer, Guard, Limits, Refused, read_json, refusal, run
from .tour_api import tour_animation, tour_payload

__all__ = [
    "animation_html",
    "check_orchard_size",
    "CSP",
    "design_payload",
    "fruits_from_yaml",
    "make_app",
    "make_server",
    "MAX_YAML",
    "orchard_payload",
    "ORCHARD_SECONDS",
    "ORCHARD_TREES",
    "orchard_trees",
    "report_html",
    "SECONDS",
    "SECONDS_PER_TREE",
    "serve",
    "show",
    "TooBig",
    "tour_html",
    "tour_json",
    "trees_payload",
    "urdf_text",
]

#: Largest fruits YAML (bytes) accepted by ``/api/fruits``.
MAX_YAML = 64 * 1024
#: Nothing but this server: no inline script or style, no plug-ins, no form posts elsewhere;
#: images also from data: and blob: URLs (the downloads); framed only by local pages
#: (JupyterLab).
CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'none'; "
    "frame-ancestors 'self' http://127.0.0.1:* http://localhost:*"
)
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


def _error(exc: Exception) -> dict:
    """A bad upload or request as JSON: the field and one bounded line (values shortened),
    worded for the page: ``cover: ...``, not the command line's ``--cover: ...``."""
    named = getattr(exc, "field", None)
    field = shorten(named or "input", 100).removeprefix("--")
    text = shorten(f"{field}: {exc}" if isinstance(exc, OrchardError) else str(exc), LINE_CHARS)
    text = re.sub(r"^--([a-z]+): ", r"\1: ", text)
    return {"ok": False, "errors": {field: text}}


# ----------------------------------------------------------------------------- the web app
#: Time limits (s) of the endpoints. The design is tens of ms and the report a few seconds, but
#: the first request after a fresh install compiles the numba kernels (about a minute on two
#: busy cores); their inputs are of fixed size, so the limits only end a stuck job. The orchard,
#: which scales with its trees, is bounded before it starts (:data:`ORCHARD_TREES`).
SECONDS = {"design": 300.0, "fruits": 30.0, "report": 300.0, "urdf": 120.0, "animation": 300.0}
#: Estimated cost of an orchard in the app (s per tree, measured ~3 ms on 2 busy cores) and
#: its time limit; an orchard with more trees than the limit allows is refused before it is
#: read in full (the CLI has no such limit: ``python -m fruitarm design --orchard``).
SECONDS_PER_TREE = 0.004
ORCHARD_SECONDS = 30.0
ORCHARD_TREES = int(ORCHARD_SECONDS / SECONDS_PER_TREE)  # the job's time limit: 4x (a cold cache)
_ROW = re.compile(r"^[ \t]*[^#\s]", re.MULTILINE)


class TooBig(ValueError):
    """Work larger than the app's limits (answered 413); ``field`` names the input."""

    def __init__(self, message: str, field: str = "orchard"):
        super().__init__(message)
        self.field = field


def orchard_trees(text: str, fmt: str) -> int | None:
    """The number of trees a CSV orchard's text holds if it is valid (its data lines / 5),
    counted without parsing it; None for YAML (its own limits bound it)."""
    if fmt != "csv":
        return None
    return max(len(_ROW.findall(text)) - 1, 0) // 5


def check_orchard_size(text: str, fmt: str) -> None:
    """:class:`TooBig` for an orchard whose estimated cost exceeds :data:`ORCHARD_SECONDS`."""
    trees = orchard_trees(text, fmt)
    if trees is not None and trees > ORCHARD_TREES:
        raise TooBig(
            f"an orchard of {trees} trees would take about {trees * SECONDS_PER_TREE:.0f} s: "
            f"the app designs at most {ORCHARD_TREES} trees ({ORCHARD_SECONDS:g} s); "
            "the command line takes more (python -m fruitarm design --orchard FILE)"
        )


def _page(request):
    return Response(asset("index.html"), media_type=ASSETS["index.html"])


def _static(request):
    name = request.path_params["name"]
    if name not in ASSETS or name == "index.html":
        return JSONResponse(
            {"ok": False, "errors": {"path": f"no such file: {name[:100]}"}}, status_code=404
        )
    return Response(asset(name), media_type=ASSETS[name])


def _trees(request):
    return JSONResponse(trees_payload())


def _design_endpoint(func, pool: str, seconds: float, media: str | None):
    async def endpoint(request):
        body = await read_json(request)
        try:
            out = await run(
                request, pool, seconds, func, body.get("fruits"), str(body.get("rule", "thesis"))
            )
        except ValueError as exc:
            return JSONResponse(_error(exc))
        return JSONResponse(out) if media is None else Response(out, media_type=media)

    return endpoint


async def _fruits(request):
    body = await read_json(request, 2 * MAX_YAML + 1024)  # a YAML file inside JSON
    try:
        fruits = await run(
            request, "quick", SECONDS["fruits"], fruits_from_yaml, str(body.get("text", ""))
        )
    except ValueError as exc:
        return JSONResponse(_error(exc))
    return JSONResponse({"ok": True, "fruits": fruits})


async def _orchard(request):
    body = await read_json(request, request.app.state.server.limits.upload_bytes)
    text, fmt = str(body.get("text", "")), str(body.get("format", "csv"))
    try:
        check_orchard_size(text, fmt)
        out = await run(
            request,
            "heavy",
            4 * ORCHARD_SECONDS,
            orchard_payload,
            text,
            fmt,
            body.get("cover", 0.9),
        )
    except TooBig as exc:
        return JSONResponse(_error(exc), status_code=413)
    except FieldTooLong as exc:  # not a file of fruit positions at all
        return JSONResponse(_error(exc), status_code=400)
    except ValueError as exc:
        return JSONResponse(_error(exc))
    return JSONResponse({"ok": True, **out})


async def _refused(request, exc):
    return refusal(exc.status, str(exc))


async def _not_found(request, exc):
    return JSONResponse(
        {"ok": False, "errors": {"path": f"no such page: {request.url.path[:100]}"}},
        status_code=404,
    )


async def _not_allowed(request, exc):
    return refusal(405, f"{request.method[:10]} is not served at {request.url.path[:100]}")


async def _internal(request, exc):  # a bug: report it, keep serving
    return JSONResponse(
        {"ok": False, "errors": {"input": f"internal error: {type(exc).__name__}"}},
        status_code=500,
    )


def make_app(server) -> Starlette:
    """The Starlette application of the designer (its routes), guarded by :class:`Guard`."""
    routes = [
        Route("/", _page, methods=["GET", "HEAD"]),
        Route("/index.html", _page, methods=["GET", "HEAD"]),
        Route("/static/{name}", _static, methods=["GET", "HEAD"]),
        Route("/api/trees", _trees, methods=["GET"]),
        Route(
            "/api/design",
            _design_endpoint(design_payload, "quick", SECONDS["design"], None),
            methods=["POST"],
        ),
        Route("/api/fruits", _fruits, methods=["POST"]),
        Route(
            "/api/report",
            _design_endpoint(report_html, "heavy", SECONDS["report"], "text/html"),
            methods=["POST"],
        ),
        Route(
            "/api/urdf",
            _design_endpoint(urdf_text, "heavy", SECONDS["urdf"], "application/xml"),
            methods=["POST"],
        ),
        Route(
            "/api/animation",
            _design_endpoint(animation_html, "heavy", SECONDS["animation"], "text/html"),
            methods=["POST"],
        ),
        Route("/api/orchard", _orchard, methods=["POST"]),
        Route(
            "/api/tour",
            _design_endpoint(tour_json, "quick", SECONDS["design"], None),
            methods=["POST"],
        ),
        Route(
            "/api/tour-animation",
            _design_endpoint(tour_html, "heavy", SECONDS["animation"], "text/html"),
            methods=["POST"],
        ),
    ]
    handlers = {Refused: _refused, 404: _not_found, 405: _not_allowed, Exception: _internal}
    app = Starlette(routes=routes, exception_handlers=handlers)
    app.add_middleware(Guard, server=server, csp=CSP)
    return app


def make_server(
    port: int = 0,
    verbose: bool = False,
    *,
    limits: Limits = LIMITS,
    host: str = HOST,
    expose: bool = False,
) -> AppServer:
    """The app's server on ``host:port`` (127.0.0.1 and a free port by default; see
    ``server_address``), bound and listening; run it with ``serve_forever``."""
    return AppServer(make_app, port, host=host, limits=limits, verbose=verbose, expose=expose)


def show(port: int = 0, height: int = 1100):
    """In JupyterLab: start the app in a background thread of the kernel (127.0.0.1, a free port
    by default) and return an ``IFrame`` of it (its ``server`` attribute: ``.shutdown()``)."""
    from IPython.display import IFrame  # deferred: only a Jupyter kernel needs it

    server = make_server(port)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    frame = IFrame(server.url, width="100%", height=height)
    frame.server = server  # type: ignore[attr-defined]  # the caller may shut it down
    return frame


def serve(port: int = 8765, verbose: bool = False, host: str = HOST, expose: bool = False) -> int:
    """Run the app until Ctrl-C; prints its URL first (``python -m fruitarm app``)."""
    server = make_server(port, verbose, host=host, expose=expose)
    print(f"Fruit Picking Arm Designer: {server.url} (Ctrl-C stops it)", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(serve())
