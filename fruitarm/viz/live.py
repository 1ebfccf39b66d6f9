"""Live meshcat for JupyterLab, bound to 127.0.0.1 only.

meshcat 0.3.2's own server binds its ZeroMQ socket to 127.0.0.1 but starts its web server with
tornado's default address, i.e. on every interface. :class:`LocalBridge` is the same bridge with
the
web server's ``listen`` pinned to 127.0.0.1; ``python -m fruitarm.viz.live`` runs it and prints
``zmq_url=...`` and ``web_url=...`` like meshcat's server. :func:`live_viewer` starts that process
and connects a Visualizer to it.
"""

from __future__ import annotations

import os
import select
import subprocess
import sys
import time
import warnings
from dataclasses import dataclass

import tornado.web

__all__ = ["HOST", "live_viewer", "LiveViewer", "LocalBridge", "main"]

with warnings.catch_warnings():  # meshcat imports pyzmq's deprecated zmq.eventloop.ioloop
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    from meshcat.servers import zmqserver

HOST = "127.0.0.1"


class _LocalApplication(tornado.web.Application):
    def listen(self, port, address=HOST, **kwargs):
        return super().listen(port, address=HOST, **kwargs)


class LocalBridge(zmqserver.ZMQWebSocketBridge):
    """meshcat's ZMQ/WebSocket bridge whose web server listens on 127.0.0.1 only."""

    def make_app(self):
        return _LocalApplication(
            [
                (
                    r"/static/(.*)",
                    zmqserver.StaticFileHandlerNoCache,
                    {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML},
                ),
                (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
            ]
        )


def main() -> None:
    """Run the bridge until interrupted."""
    bridge = LocalBridge(host=HOST)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


# ----------------------------------------------------------------------------- live viewer
@dataclass
class LiveViewer:
    """A running meshcat server on 127.0.0.1 and a Visualizer connected to it.

    ``vis`` is the Visualizer, ``web_url`` the page to open (``vis.jupyter_cell()`` shows it in
    JupyterLab), ``process`` the server process. Close it with :meth:`close` (or use ``with``).
    """

    vis: meshcat.Visualizer
    web_url: str
    zmq_url: str
    process: subprocess.Popen

    def close(self) -> None:
        """Stop the server process."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        for stream in (self.process.stdout, self.process.stderr):
            if stream is not None:
                stream.close()

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _read_urls(proc: subprocess.Popen, timeout: float) -> dict[str, str]:
    """Read the server's ``zmq_url=...`` and ``web_url=...`` lines within ``timeout`` s."""
    assert proc.stdout is not None and proc.stderr is not None  # started with PIPEs
    fd, buf = proc.stdout.fileno(), b""
    urls: dict[str, str] = {}
    deadline = time.monotonic() + timeout
    while len(urls) < 2:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            raise RuntimeError(f"meshcat server gave no URLs within {timeout} s")
        chunk = os.read(fd, 4096)
        if not chunk:
            err = proc.stderr.read().decode(errors="replace") if proc.poll() is not None else ""
            raise RuntimeError(
                f"meshcat server exited before giving its URLs: {err.strip()[-500:]}"
            )
        buf += chunk
        for line in buf.decode(errors="replace").splitlines():
            key, _, value = line.strip().partition("=")
            if key in ("zmq_url", "web_url"):
                urls[key] = value
    return urls


def live_viewer(timeout: float = 20.0) -> LiveViewer:
    """Start a meshcat server bound to 127.0.0.1 only (``python -m fruitarm.viz.live``)
    and connect a Visualizer to it. Raises RuntimeError if it is not up within ``timeout`` s."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "fruitarm.viz.live"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        start_new_session=True,
        bufsize=0,
    )
    try:
        urls = _read_urls(proc, timeout)
        vis = meshcat.Visualizer(zmq_url=urls["zmq_url"])
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    return LiveViewer(vis=vis, web_url=urls["web_url"], zmq_url=urls["zmq_url"], process=proc)


if __name__ == "__main__":
    main()
