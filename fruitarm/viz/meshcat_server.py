"""The meshcat server bound to 127.0.0.1 only: ``python -m fruitarm.viz.meshcat_server``.

meshcat 0.3.2's own server binds its ZeroMQ socket to 127.0.0.1 but starts its web server with
tornado's default address, i.e. on every interface. This module runs the same bridge with the web
server's ``listen`` pinned to 127.0.0.1. It prints ``zmq_url=...`` and ``web_url=...`` like
meshcat's server; :func:`fruitarm.viz.meshcat.live_viewer` starts and stops it.
"""
from __future__ import annotations

import warnings

import tornado.web

with warnings.catch_warnings():   # meshcat imports pyzmq's deprecated zmq.eventloop.ioloop
    warnings.simplefilter("ignore", DeprecationWarning)
    from meshcat.servers import zmqserver

HOST = "127.0.0.1"


class _LocalApplication(tornado.web.Application):
    def listen(self, port, address=HOST, **kwargs):  # noqa: D102 - tornado's signature
        return super().listen(port, address=HOST, **kwargs)


class LocalBridge(zmqserver.ZMQWebSocketBridge):
    """meshcat's ZMQ/WebSocket bridge whose web server listens on 127.0.0.1 only."""

    def make_app(self):
        return _LocalApplication([
            (r"/static/(.*)", zmqserver.StaticFileHandlerNoCache,
             {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML}),
            (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
        ])


def main() -> None:
    """Run the bridge until interrupted."""
    bridge = LocalBridge(host=HOST)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
