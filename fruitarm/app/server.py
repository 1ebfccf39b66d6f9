"""The designer app's web server: Starlette on uvicorn, on 127.0.0.1, guarded for a browser.

What a page the user visits elsewhere could otherwise do to a server on 127.0.0.1 and how each
request is checked (Host allow-list, JSON from the app's own Origin only, size, depth, time and
connection limits, bounded worker pools) is :mod:`.guards`; this module binds the socket and
runs uvicorn with those limits.

:class:`AppServer` binds its socket itself (so the port is known at once, also for port 0) and
runs uvicorn in the calling thread (``serve_forever``) until ``shutdown``; it refuses any
address but the loopback unless ``expose=True`` is passed explicitly.
"""

from __future__ import annotations

import ipaddress
import socket
import threading
from concurrent.futures import ThreadPoolExecutor

import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

from .guards import LIMITS, Limits, _Budget, allowed_hosts

__all__ = ["AppServer", "HOST"]

#: The address the app listens on unless told otherwise.
HOST = "127.0.0.1"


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
