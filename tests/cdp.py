"""A minimal headless-Chromium driver for the browser test: the Chrome DevTools Protocol over
``--remote-debugging-pipe`` (file descriptors 3 and 4), so the browser opens no port at all and
nothing beyond the standard library is needed.

The browser is started with no network beyond the local test server: host-name lookups are
mapped to nothing (``--host-resolver-rules``), background networking, component updates and sync
are off, and the profile is a fresh temporary folder. WebGL runs on SwiftShader.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import threading
import time

CHROMIUM = "/usr/bin/chromium"

FLAGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu-sandbox",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--disable-extensions",
    "--disable-domain-reliability",
    "--no-first-run",
    "--no-default-browser-check",
    "--metrics-recording-only",
    "--disable-dev-shm-usage",
    "--hide-scrollbars",
    "--mute-audio",
    "--remote-debugging-pipe",
]


_TRAMPOLINE = (
    "import os, sys; os.dup2(int(sys.argv[1]), 3); os.dup2(int(sys.argv[2]), 4); "
    "os.execv(sys.argv[3], sys.argv[3:])"
)


class Browser:
    """Headless Chromium driven over a pipe. Use as a context manager."""

    def __init__(self, exe: str = CHROMIUM, width: int = 1280, height: int = 900):
        self.width, self.height = width, height
        self.profile = tempfile.mkdtemp(prefix="fruitarm-chromium-")
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()
        argv = [
            exe,
            *FLAGS,
            f"--user-data-dir={self.profile}",
            f"--window-size={width},{height}",
            "about:blank",
        ]
        # a tiny trampoline moves the pipe ends to fds 3 and 4, then becomes chromium (execv)
        self.proc = subprocess.Popen(
            [sys.executable, "-c", _TRAMPOLINE, str(to_chrome_r), str(from_chrome_w), *argv],
            pass_fds=(to_chrome_r, from_chrome_w),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._next_id = 0
        self.events: list[dict] = []

    # ------------------------------------------------------------------ protocol
    def _read_message(self, timeout: float) -> dict | None:
        deadline = time.monotonic() + timeout
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._from_chrome], [], [], left)[0]:
                return None
            chunk = os.read(self._from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the debugging pipe (did it crash?)")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def send(
        self,
        method: str,
        params: dict | None = None,
        session: str | None = None,
        timeout: float = 30.0,
    ) -> dict:
        """Send a command and wait for its result (events seen meanwhile are kept)."""
        self._next_id += 1
        msg = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_chrome, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read_message(max(0.0, deadline - time.monotonic()))
            if reply is None:
                raise TimeoutError(f"no reply to {method} within {timeout} s")
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def pump(self, seconds: float) -> None:
        """Collect events for ``seconds``."""
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            msg = self._read_message(left)
            if msg is not None:
                self.events.append(msg)

    def wait_event(self, method: str, session: str, timeout: float = 30.0) -> dict:
        """Wait for the event ``method`` in ``session`` (also if it already arrived)."""
        deadline = time.monotonic() + timeout
        seen = 0
        while True:
            for ev in self.events[seen:]:
                if ev.get("method") == method and ev.get("sessionId") == session:
                    return ev
            seen = len(self.events)
            msg = self._read_message(max(0.0, deadline - time.monotonic()))
            if msg is None:
                raise TimeoutError(f"no {method} within {timeout} s")
            self.events.append(msg)

    # ------------------------------------------------------------------ pages
    def open(self, url: str, settle: float = 2.0, timeout: float = 60.0) -> Page:
        """Open ``url`` in a new tab, wait for the load event and ``settle`` s more."""
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})[
            "sessionId"
        ]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.send(f"{domain}.enable", session=session)
        self.send(
            "Emulation.setDeviceMetricsOverride",
            {"width": self.width, "height": self.height, "deviceScaleFactor": 1, "mobile": False},
            session=session,
        )
        start = len(self.events)
        self.send("Page.navigate", {"url": url}, session=session)
        self.wait_event("Page.loadEventFired", session, timeout=timeout)
        self.pump(settle)
        return Page(self, target, session, start)

    def close(self) -> None:
        try:
            if self.proc.poll() is None:
                try:
                    self.send("Browser.close", timeout=5)
                except (RuntimeError, TimeoutError, OSError):
                    pass
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
        finally:
            for fd in (self._to_chrome, self._from_chrome):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class Page:
    """One open tab: its events, JavaScript evaluation and screenshots."""

    def __init__(self, browser: Browser, target: str, session: str, start: int):
        self.browser, self.target, self.session, self._start = browser, target, session, start

    def events(self, method: str | None = None) -> list[dict]:
        """Events of this tab since navigation (only those named ``method`` if given)."""
        return [
            e
            for e in self.browser.events[self._start :]
            if e.get("sessionId") == self.session and method in (None, e.get("method"))
        ]

    def console_errors(self) -> list[str]:
        """Console errors, uncaught exceptions and error log entries (e.g. failed loads)."""
        out = []
        for e in self.events():
            m, p = e["method"], e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append(
                    "console: "
                    + " ".join(
                        str(a.get("value", a.get("description", ""))) for a in p.get("args", [])
                    )
                )
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append(
                    "exception: " + str(d.get("exception", {}).get("description", d.get("text")))
                )
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log: " + p["entry"].get("text", "") + " " + p["entry"].get("url", ""))
        return out

    def requests(self) -> list[str]:
        """URLs of every request the tab made (documents, scripts, images, fonts, fetches)."""
        return [e["params"]["request"]["url"] for e in self.events("Network.requestWillBeSent")]

    def failed_requests(self) -> list[str]:
        """Requests that failed or answered with an HTTP error status."""
        ids = {
            e["params"]["requestId"]: e["params"]["request"]["url"]
            for e in self.events("Network.requestWillBeSent")
        }
        out = [
            f"{ids.get(e['params']['requestId'], '?')}: {e['params'].get('errorText')}"
            for e in self.events("Network.loadingFailed")
        ]
        out += [
            f"{e['params']['response']['url']}: HTTP {e['params']['response']['status']}"
            for e in self.events("Network.responseReceived")
            if e["params"]["response"].get("status", 200) >= 400
        ]
        return out

    def evaluate(self, expression: str):
        """Value of a JavaScript expression (JSON-serialisable), awaiting promises."""
        res = self.browser.send(
            "Runtime.evaluate",
            {"expression": expression, "returnByValue": True, "awaitPromise": True},
            session=self.session,
        )
        if "exceptionDetails" in res:
            raise RuntimeError(f"JavaScript error: {res['exceptionDetails']}")
        return res["result"].get("value")

    def wait_for(self, expression: str, timeout: float = 15.0, poll: float = 0.25):
        """Poll a JavaScript expression until it is truthy; return its value (or the last falsy
        value after ``timeout`` s)."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.evaluate(expression)
            if value or time.monotonic() > deadline:
                return value
            self.browser.pump(poll)

    def _capture(self) -> bytes:
        data = self.browser.send(
            "Page.captureScreenshot", {"format": "png"}, session=self.session
        )["data"]
        return base64.b64decode(data)

    def _viewport(self, height: int) -> None:
        b = self.browser
        b.send(
            "Emulation.setDeviceMetricsOverride",
            {"width": b.width, "height": int(height), "deviceScaleFactor": 1, "mobile": False},
            session=self.session,
        )

    def screenshot(self, full_page: bool = False, chunk: int = 8000) -> bytes:
        """PNG bytes of the viewport, or of the whole page. A whole page is captured with the
        viewport stretched to at most ``chunk`` px (the software renderer wraps taller surfaces)
        and scrolled chunk by chunk; the pieces are stitched with Pillow."""
        if not full_page:
            return self._capture()
        from PIL import Image

        b = self.browser
        total = int(
            b.send("Page.getLayoutMetrics", session=self.session)["cssContentSize"]["height"]
        )
        view = min(max(total, b.height), chunk)
        self._viewport(view)
        pieces = []
        try:
            for top in range(0, max(total, 1), view):
                self.evaluate(f"window.scrollTo(0, {top})")
                b.pump(0.5)
                shown = int(self.evaluate("window.scrollY"))
                img = Image.open(io.BytesIO(self._capture()))
                pieces.append(
                    img.crop((0, top - shown, img.width, min(img.height, total - shown)))
                )
        finally:
            self.evaluate("window.scrollTo(0, 0)")
            self._viewport(b.height)
        out = Image.new("RGB", (pieces[0].width, sum(p.height for p in pieces)), "white")
        y = 0
        for piece in pieces:
            out.paste(piece, (0, y))
            y += piece.height
        buf = io.BytesIO()
        out.save(buf, format="PNG")
        return buf.getvalue()

    def close(self) -> None:
        self.browser.send("Target.closeTarget", {"targetId": self.target})


def stop(proc: subprocess.Popen, timeout: float = 10.0) -> None:
    """End a server process the tests started: terminate, then kill if it does not exit."""
    proc.terminate()
    try:
        proc.wait(timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@contextlib.contextmanager
def serving(server):
    """Run an ``http.server`` server in a daemon thread; yield its ``http://127.0.0.1:PORT``."""
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(5)
