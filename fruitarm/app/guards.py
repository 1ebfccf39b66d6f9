"""The designer app's guards: what every request to its server on 127.0.0.1 must pass.

What a page the user visits elsewhere could otherwise do to a server on 127.0.0.1, and what
this module answers (every refusal is JSON ``{"ok": false, "errors": {"request": message}}``
with ``Connection: close``):

- **DNS rebinding** (``Host: evil.example`` resolving to 127.0.0.1): only the Host names
  ``127.0.0.1``, ``localhost`` and ``[::1]`` with the server's port are served (421 otherwise,
  400 without a Host);
- **cross-site requests** (a form or a ``text/plain`` fetch, which need no CORS pre-flight):
  a POST is served only with ``Content-Type: application/json`` and an ``Origin`` that is the
  app's own (403 otherwise; a browser sends ``Origin`` with every POST);
- **oversized or deep input**: a body over the endpoint's limit is refused from its
  ``Content-Length`` before it is read, a chunked one as soon as it passes the limit (413); all
  bodies being read at once share :attr:`Limits.inflight_bytes` (503 beyond); JSON nested
  deeper than :attr:`Limits.json_depth` is refused before it is parsed (400);
- **slow clients**: a connection must deliver its request head within
  :attr:`Limits.header_seconds` and its body within :attr:`Limits.body_seconds` (408), an idle
  keep-alive connection is closed after :attr:`Limits.keep_alive`; at most
  :attr:`Limits.connections` connections are served at once (503 beyond), the listen backlog is
  :attr:`Limits.backlog` (200 simultaneous clients connect without a reset);
- **expensive work**: the computations run on two small thread pools (quick: the design; heavy:
  report, animation, orchard), each with a bounded queue (503 when full) and a time limit per
  endpoint (503 when exceeded); work whose size predicts more than its limit is refused before
  it starts by the endpoint itself (e.g. an orchard's tree count);
- every answer carries ``X-Content-Type-Options: nosniff``, a Content-Security-Policy (only
  this server, no inline script), ``Referrer-Policy: no-referrer`` and ``Cache-Control:
  no-store``.

The server that applies them (binding, uvicorn, the thread pools) is :mod:`.server`.
"""

from __future__ import annotations

import asyncio
import json
import re
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING

import anyio
from starlette.requests import Request
from starlette.responses import JSONResponse

if TYPE_CHECKING:  # the server that applies the guards; it imports this module
    from .server import AppServer

__all__ = [
    "allowed_hosts",
    "Guard",
    "json_depth",
    "LIMITS",
    "Limits",
    "LOCAL_NAMES",
    "read_body",
    "read_json",
    "refusal",
    "Refused",
    "run",
]

#: Host names a request may address the server by (with its port).
LOCAL_NAMES = ("127.0.0.1", "localhost", "[::1]")


@dataclass(frozen=True)
class Limits:
    """The server's limits (bytes, seconds, counts)."""

    #: Largest body of a JSON request (a design: a few hundred bytes).
    body_bytes: int = 64 * 1024
    #: Largest body of an upload endpoint (an orchard file inside JSON).
    upload_bytes: int = 9 * 1024 * 1024
    #: All request bodies being read at the same time.
    inflight_bytes: int = 24 * 1024 * 1024
    #: Deepest nesting of a JSON body ({"fruits": {"highest": [x, y, z]}} is 3).
    json_depth: int = 8
    #: Time to deliver a request's head (line and headers) after connecting or after the
    #: previous answer.
    header_seconds: float = 10.0
    #: Time to deliver a request's body.
    body_seconds: float = 30.0
    #: An idle keep-alive connection is closed after this long.
    keep_alive: float = 5.0
    #: Connections served at once (503 beyond).
    connections: int = 4096
    #: Listen backlog (connections the kernel queues before the server accepts them).
    backlog: int = 2048
    #: Worker threads and queue lengths (jobs waiting) of the quick pool (a design: ~0.1 s)
    #: and the heavy one (report, animation, orchard: seconds).
    quick_workers: int = 4
    quick_queue: int = 256
    heavy_workers: int = 2
    heavy_queue: int = 4


LIMITS = Limits()


class Refused(Exception):
    """A request the server does not serve: ``status`` and one line of ``message``."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status


def refusal(status: int, message: str) -> JSONResponse:
    """The JSON answer to a refused request (the connection is closed after it)."""
    return JSONResponse(
        {"ok": False, "errors": {"request": message}},
        status_code=status,
        headers={"Connection": "close"},
    )


# ------------------------------------------------------------------------------- guards (ASGI)
def _headers(scope) -> dict[str, str]:
    """The request's headers, lower-case names; a repeated header keeps its first value."""
    out: dict[str, str] = {}
    for k, v in scope.get("headers", []):
        out.setdefault(k.decode("latin-1").lower(), v.decode("latin-1"))
    return out


def allowed_hosts(port: int, extra: tuple[str, ...] = ()) -> frozenset[str]:
    """The Host header values served: each local name (and ``extra``) with ``:port`` (and
    without it when the port is 80)."""
    names = LOCAL_NAMES + tuple(extra)
    hosts = {f"{n}:{port}" for n in names}
    if port == 80:
        hosts |= set(names)
    return frozenset(hosts)


class Guard:
    """ASGI middleware: the Host allow-list, POST's Origin and Content-Type, the security
    headers on every answer. ``port`` is read from ``server.port`` when the first request
    arrives (the socket is bound before the app runs)."""

    def __init__(self, app, server: AppServer, csp: str):
        self.app, self.server, self.csp = app, server, csp
        self.security = [
            (b"x-content-type-options", b"nosniff"),
            (b"content-security-policy", csp.encode()),
            (b"referrer-policy", b"no-referrer"),
            (b"cross-origin-resource-policy", b"same-origin"),
        ]

    def check(self, scope) -> None:
        """Raise :class:`Refused` for a request this server does not serve."""
        h = _headers(scope)
        host = h.get("host")
        if not host:
            raise Refused(400, "the request has no Host header")
        if host.lower() not in self.server.hosts:
            raise Refused(
                421,
                f"this server answers only to {', '.join(sorted(self.server.hosts))}, not to "
                f"Host {host[:80]!r}",
            )
        method = scope.get("method", "GET")
        if method in ("GET", "HEAD"):
            return
        if method != "POST":
            raise Refused(405, f"method {method[:20]} is not served (GET and POST only)")
        origin = h.get("origin")
        own = {f"http://{x}" for x in self.server.hosts}
        if origin is None or origin.lower() not in own:
            raise Refused(
                403,
                "a POST must come from the app's own page (Origin "
                f"{(origin or 'missing')[:80]!r} is not one of {', '.join(sorted(own))})",
            )
        site = h.get("sec-fetch-site")
        if site is not None and site not in ("same-origin", "none"):
            raise Refused(
                403, f"a POST must come from the app's own page (Sec-Fetch-Site {site[:20]})"
            )
        ctype = h.get("content-type", "").split(";")[0].strip().lower()
        if ctype != "application/json":
            raise Refused(
                403, f"a POST must be application/json, not {(ctype or 'untyped')[:60]!r}"
            )

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)

        async def secured(message):
            if message["type"] == "http.response.start":
                names = {k.lower() for k, _ in message.get("headers", [])}
                message = dict(message)
                message["headers"] = list(message.get("headers", [])) + [
                    kv for kv in self.security if kv[0] not in names
                ]
                if b"cache-control" not in names:
                    message["headers"].append((b"cache-control", b"no-store"))
            await send(message)

        try:
            self.check(scope)
        except Refused as exc:
            return await refusal(exc.status, str(exc))(scope, receive, secured)
        return await self.app(scope, receive, secured)


# ------------------------------------------------------------------------------- bodies, JSON
_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"', re.DOTALL)
_BRACKET = re.compile(rb"[\[\]{}]")


def json_depth(raw: bytes) -> int:
    """Deepest nesting of arrays and objects in a JSON text (strings skipped), without parsing
    it: linear in the number of brackets."""
    depth = deepest = 0
    for m in _BRACKET.finditer(_STRING.sub(b'""', raw)):
        if m.group() in (b"[", b"{"):
            depth += 1
            deepest = max(deepest, depth)
        else:
            depth -= 1
    return deepest


class _Budget:
    """Bytes of request bodies being read at once, shared by all requests."""

    def __init__(self, total: int):
        self.total, self.used, self.lock = total, 0, threading.Lock()

    def take(self, n: int) -> bool:
        with self.lock:
            if self.used + n > self.total:
                return False
            self.used += n
            return True

    def give(self, n: int) -> None:
        with self.lock:
            self.used -= n


async def read_body(request: Request, limit: int) -> bytes:
    """The request's body, at most ``limit`` bytes, delivered within the body time limit and
    within the shared in-flight budget; :class:`Refused` (413, 408, 503) otherwise."""
    server: AppServer = request.app.state.server
    lim = server.limits
    declared = request.headers.get("content-length")
    if declared is not None:
        try:
            n = int(declared)
        except ValueError:
            raise Refused(400, f"Content-Length {declared[:40]!r} is not a number") from None
        if n > limit:
            raise Refused(413, f"request body of {n} bytes: the limit is {limit} bytes")
    taken = 0
    chunks = []
    try:
        with anyio.fail_after(lim.body_seconds):
            async for chunk in request.stream():
                if taken + len(chunk) > limit:
                    raise Refused(413, f"request body over the limit of {limit} bytes")
                if not server.budget.take(len(chunk)):
                    raise Refused(503, "the server is reading too many requests at once")
                taken += len(chunk)
                chunks.append(chunk)
    except TimeoutError:
        raise Refused(
            408, f"the request body did not arrive within {lim.body_seconds:g} s"
        ) from None
    finally:
        server.budget.give(taken)
    return b"".join(chunks)


async def read_json(request: Request, limit: int | None = None) -> dict:
    """The body as a JSON object, within the size and depth limits (:class:`Refused` 400/413
    otherwise)."""
    lim = request.app.state.server.limits
    raw = await read_body(request, lim.body_bytes if limit is None else limit)
    depth = json_depth(raw)
    if depth > lim.json_depth:
        raise Refused(400, f"JSON nested {depth} deep: the limit is {lim.json_depth}")
    try:
        body = json.loads(raw)
    except (ValueError, RecursionError) as exc:
        raise Refused(400, f"the body is not JSON: {str(exc)[:120]}") from None
    if not isinstance(body, dict):
        raise Refused(400, "the body must be a JSON object")
    return body


async def run(request: Request, pool: str, seconds: float, func, *args):
    """``func(*args)`` on the server's ``pool`` (``"quick"`` or ``"heavy"``) within ``seconds``
    (503 when the queue is full or the time is up; the job, bounded by its endpoint's up-front
    checks, finishes in the background)."""
    server: AppServer = request.app.state.server
    executor, slots = server.pools[pool]
    if not slots.acquire(blocking=False):
        raise Refused(503, "the server is busy: try again in a moment")
    try:
        fut = executor.submit(func, *args)
    except BaseException:
        slots.release()
        raise
    fut.add_done_callback(lambda _: slots.release())
    try:
        return await asyncio.wait_for(asyncio.wrap_future(fut), seconds)
    except TimeoutError:
        raise Refused(
            503, f"the computation took longer than its limit of {seconds:g} s"
        ) from None
