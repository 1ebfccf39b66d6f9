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
  (413 beyond, before the work starts).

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
from starlette.responses import HTMLResponse, JSONResponse, Response
from starlette.routing import Route

from .. import urdf
from ..designer import (
    FRUIT_NAMES,
    PHYSICAL_INERTIA,
    RULES,
    FruitError,
    bundled_trees,
    design_arm,
    load_fruits,
    motor_sizing,
)
from ..designer.cycle import pick_cycle
from ..designer.fruits import fruits_from_text
from ..designer.orchard import design_orchard, parse_orchard
from ..textsafe import LINE_CHARS, shorten
from ..viz.skeleton import skeleton
from .designer_page import PAGE
from .html_report import write_report
from .server import HOST, LIMITS, AppServer, Guard, Limits, Refused, read_json, refusal, run
from .tour_api import tour_payload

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
    "trees_payload",
    "urdf_text",
]

#: Largest fruits YAML (bytes) accepted by ``/api/fruits``.
MAX_YAML = 64 * 1024
#: Nothing but this server, inline code and data/blob URLs; framed only by local pages
#: (JupyterLab).
CSP = (
    "default-src 'self' 'unsafe-inline' data: blob:; "
    "frame-ancestors 'self' http://127.0.0.1:* http://localhost:*"
)
_RENDER = threading.Lock()  # matplotlib's rc_context (used by the report) is global state


def _r(x, nd=4):
    """Rounded nested lists for JSON (NaN -> None)."""
    a = np.round(np.asarray(x, dtype=float), nd)
    return (
        [None if not np.isfinite(v) else float(v) for v in a]
        if a.ndim == 1
        else [_r(row, nd) for row in a]
    )


def _warnings(design) -> list[str]:
    return [
        f"unreachable fruit: {n} ({why})" for n, why in design.unreachable_reasons().items()
    ] + [f"elbow below ground: {w}" for w in design.elbow_warnings()]


def design_payload(fruits, rule: str = "thesis") -> dict:
    """Everything the page shows for five fruits (m, tree frame) and a sizing rule.

    Returns ``{"ok", "a", "b", "d" (m), "warnings", "peaks" {fruit: (3,) N m}, "motors"
    {column: (3,)}, "cycle" {"t" (K,) s, "q" (K, 3) deg, "tau" (K, 3) N m, "names", "fruit" (K,)},
    "scene" {"fruits" (5, 3), "ready" (8, 3), "poses" [(8, 3)], "base", "trunk"} m, "result"
    (the JSON download)}``. Raises ValueError (``FruitError`` with its ``field``) for bad input.
    """
    if rule not in RULES:
        raise ValueError(f"rule must be one of {', '.join(RULES)}, got {rule!r}")
    d = design_arm(fruits, rule=rule, inertia=PHYSICAL_INERTIA)
    warnings = _warnings(d)
    ok = d.reach.within_limits
    cycle = motors = None
    if np.any(ok):
        try:
            cycle = pick_cycle(
                d.robot,
                d.points()[ok],
                np.array(FRUIT_NAMES)[ok].tolist(),
                t=d.t,
                pause=d.pause,
                qready=d.qready,
                ik="closed",
            )
            motors = motor_sizing(cycle, robot=d.robot)
        except ValueError as exc:  # the numerical ikine path fails for a fruit
            warnings.append(f"pick cycle: {exc}")
    pts = d.points()
    poses = [skeleton(d.robot, q) for q in d.reach.q[ok]]
    result = d.to_dict() | {
        "rule": rule,
        "fruits": d.fruits.as_dict(),
        "warnings": warnings,
        "lowest_elbow": dict(zip(FRUIT_NAMES, _r(d.lowest_elbow()))),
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
    }
    if cycle is not None:
        out["cycle"] = {
            "t": _r(cycle.t, 3),
            "q": _r(np.degrees(cycle.q_ik), 2),
            "tau": _r(cycle.tau, 2),
            "names": list(cycle.names),
            "fruit": cycle.fruit.astype(int).tolist(),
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
    """The designer's HTML report (the CLI's ``--report``) of a design, as one string."""
    d = design_arm(fruits, rule=rule, inertia=PHYSICAL_INERTIA)
    with _RENDER, tempfile.TemporaryDirectory(prefix="fruitarm-app-") as tmp:
        write_report(d, Path(tmp) / "report")
        return (Path(tmp) / "report" / "report.html").read_text(encoding="utf-8")


def urdf_text(fruits, rule: str = "thesis") -> str:
    """The URDF of the designed arm (``fruitarm.urdf.to_urdf``, deferred: a separate module)."""
    return urdf.to_urdf(
        design_arm(fruits, rule=rule, inertia=PHYSICAL_INERTIA).robot, name="fruit_picking_arm"
    )


def animation_html(fruits, rule: str = "thesis") -> str:
    """The pick cycle as a self-contained meshcat page (meshcat imported only here: heavy)."""
    from ..viz import meshcat as mc  # deferred: meshcat is heavy, only for the animation

    d = design_arm(fruits, rule=rule, inertia=PHYSICAL_INERTIA)
    ok = d.reach.within_limits
    c = pick_cycle(
        d.robot,
        d.points()[ok],
        np.array(FRUIT_NAMES)[ok].tolist(),
        t=d.t,
        pause=d.pause,
        qready=d.qready,
        ik="closed",
    )
    vis = mc.recorder()
    mc.add_robot(vis, d.robot, c.q[0], ground=0.0)
    mc.add_fruits(vis, d.points())
    mc.animate(vis, d.robot, c.t, c.q)
    return mc.static_html(vis, title="Pick cycle of the designed arm")


def orchard_payload(text: str, fmt: str = "csv", cover: float = 0.9) -> dict:
    """The orchard designs of a CSV / YAML file's text as JSON (see :mod:`.orchard`)."""
    return design_orchard(parse_orchard(text, fmt=fmt), cover=cover).to_dict()


def _error(exc: Exception) -> dict:
    """A bad upload or request as JSON: the field and one bounded line (values shortened)."""
    field = shorten(getattr(exc, "field", None) or "input", 100)
    return {"ok": False, "errors": {field: shorten(str(exc), LINE_CHARS)}}


# ----------------------------------------------------------------------------- the web app
#: Time limits (s) of the endpoints: the design is tens of ms, the report renders three
#: figures and an animation, the orchard scales with its trees (see :data:`ORCHARD_TREES`).
SECONDS = {"design": 60.0, "fruits": 10.0, "report": 60.0, "urdf": 20.0, "animation": 60.0}
#: Estimated cost of an orchard in the app (s per tree, measured ~3 ms on 2 busy cores) and
#: its time limit; an orchard with more trees than the limit allows is refused before it is
#: read in full (the CLI has no such limit: ``python -m fruitarm design --orchard``).
SECONDS_PER_TREE = 0.004
ORCHARD_SECONDS = 30.0
ORCHARD_TREES = int(ORCHARD_SECONDS / SECONDS_PER_TREE)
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
    return HTMLResponse(PAGE, headers={"Cache-Control": "no-store"})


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
            request, "heavy", ORCHARD_SECONDS, orchard_payload, text, fmt, body.get("cover", 0.9)
        )
    except TooBig as exc:
        return JSONResponse(_error(exc), status_code=413)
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
            _design_endpoint(tour_payload, "quick", SECONDS["design"], None),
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
