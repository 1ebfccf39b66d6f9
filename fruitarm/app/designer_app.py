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
  (:func:`.payloads.design_payload`);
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

What each endpoint computes is in :mod:`.payloads` (pure functions); this module is the web
app around them: routes, time limits, the orchard's size bound, the server.
"""

from __future__ import annotations

import re
import sys
import threading

from starlette.applications import Starlette
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from ..designer.orchard import FieldTooLong, OrchardError
from ..textsafe import LINE_CHARS, shorten
from .designer_page import ASSETS, asset
from .guards import LIMITS, Guard, Limits, Refused, read_json, refusal, run
from .payloads import (
    MAX_YAML,
    animation_html,
    design_payload,
    fruits_from_yaml,
    orchard_payload,
    report_html,
    tour_html,
    tour_json,
    trees_payload,
    urdf_text,
)
from .server import HOST, AppServer

__all__ = [
    "check_orchard_size",
    "CSP",
    "make_app",
    "make_server",
    "ORCHARD_SECONDS",
    "ORCHARD_TREES",
    "orchard_trees",
    "SECONDS",
    "SECONDS_PER_TREE",
    "serve",
    "show",
    "TooBig",
]

#: Nothing but this server: no inline script or style, no plug-ins, no form posts elsewhere;
#: images also from data: and blob: URLs (the downloads); framed only by local pages
#: (JupyterLab).
CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'none'; "
    "frame-ancestors 'self' http://127.0.0.1:* http://localhost:*"
)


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
