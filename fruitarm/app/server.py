"""The designer app's web server: Starlette on uvicorn, on 127.0.0.1, guarded for a browser.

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

:class:`AppServer` binds its socket itself (so the port is known at once, also for port 0) and
runs uvicorn in the calling thread (``serve_forever``) until ``shutdown``; it refuses any
address but the loopback unless ``expose=True`` is passed explicitly.
"""

from __future__ import annotations

import asyncio
import ipaddress
import json
import re
import socket
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import anyio
import uvicorn
from starlette.requests import Request
from starlette.responses import JSONResponse
from uvicorn.protocols.http.h11_impl import H11Protocol

__all__ = [
    "allowed_hosts",
    "AppServer",
    "Guard",
    "HOST",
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

#: The address the app listens on unless told otherwise.
HOST = "127.0.0.1"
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


# ------------------------------------------------------------------------------- the server
def _protocol(header_seconds: float):
    """uvicorn's HTTP/1.1 protocol with a deadline for each request's head: a connection that
    sends nothing, or trickles its headers, is closed after ``header_seconds``."""

    class Protocol(H11Protocol):
        _head_timer = None

        def _arm(self):
            self._disarm()
            self._head_timer = self.loop.call_later(header_seconds, self._head_timeout)

        def _disarm(self):
            if self._head_timer is not None:
                self._head_timer.cancel()
                self._head_timer = None

        def _head_timeout(self):
            self._head_timer = None
            waiting = self.cycle is None or self.cycle.response_complete
            if waiting and not self.transport.is_closing():
                self.transport.close()

        def connection_made(self, transport):
            super().connection_made(transport)
            self._arm()

        def handle_events(self):
            super().handle_events()
            if self.cycle is not None and not self.cycle.response_complete:
                self._disarm()

        def on_response_complete(self):
            self._arm()
            super().on_response_complete()

        def connection_lost(self, exc):
            self._disarm()
            super().connection_lost(exc)

    return Protocol


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


class AppServer:
    """An ASGI ``app`` (built by ``make_app(server)``) served by uvicorn on ``host:port``.

    The socket is bound and listening when the object exists (``server_address``); the
    ``http.server``-like ``serve_forever`` / ``shutdown`` / ``server_close`` run and stop it.
    ``host`` must be a loopback address unless ``expose=True`` (then the host's own name is
    added to the Host allow-list). ``limits``: :class:`Limits`.
    """

    def __init__(
        self,
        make_app,
        port: int = 0,
        *,
        host: str = HOST,
        limits: Limits = LIMITS,
        verbose: bool = False,
        expose: bool = False,
    ):
        if not _is_loopback(host) and not expose:
            raise ValueError(
                f"host {host[:80]!r} is not a loopback address: the app serves only this "
                "machine (pass expose=True to serve other machines, knowingly)"
            )
        if not 0 <= int(port) <= 65535:
            raise ValueError(f"port {port} is not a port (0 ... 65535)")
        self.limits = limits
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_STREAM)
        try:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            sock.bind((host, int(port)))
            sock.listen(limits.backlog)
        except OSError:
            sock.close()
            raise
        self.socket = sock
        self.server_address = sock.getsockname()[:2]
        self.port = self.server_address[1]
        self.hosts = allowed_hosts(self.port, () if _is_loopback(host) else (host,))
        self.budget = _Budget(limits.inflight_bytes)
        self.pools = {
            "quick": (
                ThreadPoolExecutor(limits.quick_workers, thread_name_prefix="fruitarm-quick"),
                threading.BoundedSemaphore(limits.quick_workers + limits.quick_queue),
            ),
            "heavy": (
                ThreadPoolExecutor(limits.heavy_workers, thread_name_prefix="fruitarm-heavy"),
                threading.BoundedSemaphore(limits.heavy_workers + limits.heavy_queue),
            ),
        }
        app = make_app(self)
        app.state.server = self
        config = uvicorn.Config(
            app,
            http=_protocol(limits.header_seconds),
            lifespan="off",
            log_level="info" if verbose else "warning",
            access_log=verbose,
            timeout_keep_alive=limits.keep_alive,  # type: ignore[arg-type]  # s; a float works
            limit_concurrency=limits.connections,
            backlog=limits.backlog,
            h11_max_incomplete_event_size=16 * 1024,
            server_header=False,
            date_header=False,
        )
        self._uvicorn = uvicorn.Server(config)
        self._stopped = threading.Event()
        self._stopped.set()

    @property
    def url(self) -> str:
        """``http://127.0.0.1:PORT/``."""
        host = self.server_address[0]
        return f"http://{'[' + host + ']' if ':' in host else host}:{self.port}/"

    def serve_forever(self) -> None:
        """Serve until :meth:`shutdown` (or Ctrl-C in the main thread)."""
        self._stopped.clear()
        try:
            self._uvicorn.run(sockets=[self.socket])
        finally:
            self._stopped.set()

    def shutdown(self, timeout: float = 10.0) -> None:
        """Stop :meth:`serve_forever` (from another thread) and wait for it."""
        self._uvicorn.should_exit = True
        self._stopped.wait(timeout)

    def server_close(self) -> None:
        """Close the listening socket and the worker pools."""
        self.socket.close()
        for executor, _ in self.pools.values():
            executor.shutdown(wait=False, cancel_futures=True)
