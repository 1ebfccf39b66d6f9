"""The Fruit Picking Arm Designer of thesis Ch. 5 (Figure 5-4) as a small local web app.

``python -m fruitarm app [--port P]`` serves one static page (:mod:`.designer_page`) and a few
JSON endpoints from a standard-library :class:`http.server.ThreadingHTTPServer` bound to
``127.0.0.1`` only (there is no option to bind elsewhere); in JupyterLab :func:`show` serves the
same page from the kernel and shows it in an iframe. The page sends the inputs as typed and
draws what comes back: a, b, d, the warnings, a 3-D stick view of the arm and the fruits, the
joint-angle and joint-torque plots of the pick cycle (SVG), the peak torques and the motor sizing.
Nothing on the page is fetched from anywhere but the server (a Content-Security-Policy says so).

Why not Voila or Panel: no new dependency, no kernel per visitor, one process that starts in a
second, a binding we control (127.0.0.1), an update that is one HTTP round trip of a few tens of
ms (the pick cycle uses the closed-form angles, ``pick_cycle(..., ik="closed")``), and a page
whose every element a test can read by id.

Endpoints (all answers JSON unless noted; a bad input is ``{"ok": false, "errors": {field:
message}}`` with status 200, a bad request 400/413, a bug 500 - the server keeps serving):

- ``GET /`` the page; ``GET /api/trees`` the bundled trees' fruits and the sizing rules;
- ``POST /api/design`` ``{"fruits": {name: [x, y, z]}, "rule"}`` -> the design
  (:func:`design_payload`);
- ``POST /api/fruits`` a fruits YAML file's text -> its five fruits (read by ``load_fruits``);
- ``POST /api/report`` / ``/api/urdf`` / ``/api/animation`` the same body as ``/api/design`` ->
  the HTML report, the URDF (``fruitarm.urdf``), the meshcat animation page (text);
- ``POST /api/orchard`` ``{"text", "format": "csv"|"yaml", "cover"}`` -> the orchard designs
  (:func:`fruitarm.designer.orchard.design_orchard`).

>>> p = design_payload(load_fruits("peach"))
>>> round(p["a"], 3), round(p["b"], 3), round(p["d"], 3), len(p["cycle"]["t"])
(1.651, 1.184, 1.77, 450)
"""

from __future__ import annotations

import json
import sys
import tempfile
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np

from .. import urdf
from ..designer import (
    FRUIT_NAMES,
    RULES,
    FruitError,
    bundled_trees,
    design_arm,
    load_fruits,
    motor_sizing,
)
from ..designer.cycle import pick_cycle
from ..designer.fruits import fruits_from_text
from ..designer.orchard import MAX_BYTES, design_orchard, parse_orchard
from ..textsafe import LINE_CHARS, shorten
from ..viz.skeleton import skeleton
from .designer_page import PAGE
from .html_report import write_report

__all__ = [
    "animation_html",
    "CSP",
    "design_payload",
    "fruits_from_yaml",
    "HOST",
    "make_server",
    "MAX_BODY",
    "MAX_YAML",
    "orchard_payload",
    "report_html",
    "serve",
    "show",
    "trees_payload",
    "urdf_text",
]

#: The only address the app listens on.
HOST = "127.0.0.1"
#: Largest request body (bytes) the server reads; orchard files may be this large.
MAX_BODY = MAX_BYTES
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
    d = design_arm(fruits, rule=rule)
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
    d = design_arm(fruits, rule=rule)
    with _RENDER, tempfile.TemporaryDirectory(prefix="fruitarm-app-") as tmp:
        write_report(d, Path(tmp) / "report")
        return (Path(tmp) / "report" / "report.html").read_text(encoding="utf-8")


def urdf_text(fruits, rule: str = "thesis") -> str:
    """The URDF of the designed arm (``fruitarm.urdf.to_urdf``, deferred: a separate module)."""
    return urdf.to_urdf(design_arm(fruits, rule=rule).robot, name="fruit_picking_arm")


def animation_html(fruits, rule: str = "thesis") -> str:
    """The pick cycle as a self-contained meshcat page (meshcat imported only here: heavy)."""
    from ..viz import meshcat as mc  # deferred: meshcat is heavy, only for the animation

    d = design_arm(fruits, rule=rule)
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


class _Handler(BaseHTTPRequestHandler):
    server_version = "fruitarm-designer"
    protocol_version = "HTTP/1.1"

    def log_message(self, fmt, *args):  # quiet unless the server is verbose
        if getattr(self.server, "verbose", False):
            super().log_message(fmt, *args)

    def _send(self, status: int, body, ctype: str = "application/json") -> None:
        data = (json.dumps(body) if ctype == "application/json" else body).encode("utf-8")
        self.send_response(status)
        self.send_header("Content-Type", f"{ctype}; charset=utf-8")
        self.send_header("Content-Length", str(len(data)))
        self.send_header("Content-Security-Policy", CSP)
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(data)

    def do_GET(self):
        path = self.path.split("?", 1)[0]
        if path in ("/", "/index.html"):
            self._send(200, PAGE, "text/html")
        elif path == "/api/trees":
            self._send(200, trees_payload())
        else:
            self._send(404, {"ok": False, "errors": {"path": f"no such page: {path}"}})

    def _body(self):
        try:
            n = int(self.headers.get("Content-Length", "0"))
        except ValueError:
            n = -1
        if n < 0 or n > MAX_BODY:
            self._send(
                413,
                {
                    "ok": False,
                    "errors": {
                        "input": f"request body of {n} bytes: the limit is {MAX_BODY} bytes"
                    },
                },
            )
            self.close_connection = True
            return None
        raw = self.rfile.read(n).decode("utf-8", errors="replace")
        if self.path.startswith("/api/fruits"):
            return raw
        try:
            body = json.loads(raw)
        except ValueError as exc:
            self._send(400, {"ok": False, "errors": {"input": f"not JSON: {exc}"}})
            return None
        if not isinstance(body, dict):
            self._send(400, {"ok": False, "errors": {"input": "expected a JSON object"}})
            return None
        return body

    def do_POST(self):
        path = self.path.split("?", 1)[0]
        routes = {
            "/api/design": (design_payload, None),
            "/api/report": (report_html, "text/html"),
            "/api/urdf": (urdf_text, "application/xml"),
            "/api/animation": (animation_html, "text/html"),
        }
        if path not in routes and path not in ("/api/fruits", "/api/orchard"):
            self._send(404, {"ok": False, "errors": {"path": f"no such endpoint: {path}"}})
            return
        body = self._body()
        if body is None:
            return
        try:
            if path == "/api/fruits":
                self._send(200, {"ok": True, "fruits": fruits_from_yaml(body)})
            elif path == "/api/orchard":
                self._send(
                    200,
                    {
                        "ok": True,
                        **orchard_payload(
                            str(body.get("text", "")),
                            str(body.get("format", "csv")),
                            body.get("cover", 0.9),
                        ),
                    },
                )
            else:
                func, ctype = routes[path]
                out = func(body.get("fruits"), str(body.get("rule", "thesis")))
                self._send(200, out) if ctype is None else self._send(200, out, ctype)
        except ImportError as exc:  # e.g. fruitarm.urdf not in this build
            self._send(501, {"ok": False, "errors": {"input": f"not available: {exc}"}})
        except ValueError as exc:
            self._send(200, _error(exc))
        except Exception as exc:  # a bug: report it, keep serving
            self._send(
                500,
                {"ok": False, "errors": {"input": f"internal error: {type(exc).__name__}: {exc}"}},
            )


def make_server(port: int = 0, verbose: bool = False) -> ThreadingHTTPServer:
    """The app's HTTP server on ``127.0.0.1:port`` (0: a free port; see ``server_address``)."""
    server = ThreadingHTTPServer((HOST, int(port)), _Handler)
    server.daemon_threads = True
    server.verbose = verbose  # type: ignore[attr-defined]  # read by _Handler.log_message
    return server


def show(port: int = 0, height: int = 1100):
    """In JupyterLab: start the app in a background thread of the kernel (127.0.0.1, a free port
    by default) and return an ``IFrame`` of it (its ``server`` attribute: ``.shutdown()``)."""
    from IPython.display import IFrame  # deferred: only a Jupyter kernel needs it

    server = make_server(port)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    frame = IFrame(f"http://{HOST}:{server.server_address[1]}/", width="100%", height=height)
    frame.server = server  # type: ignore[attr-defined]  # the caller may shut it down
    return frame


def serve(port: int = 8765, verbose: bool = False) -> int:
    """Run the app until Ctrl-C; prints its URL first (``python -m fruitarm app``)."""
    server = make_server(port, verbose)
    print(
        f"Fruit Picking Arm Designer: http://{HOST}:{server.server_address[1]}/ (Ctrl-C stops it)",
        flush=True,
    )
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(serve())
