"""The designer app's server under attack and under load, on 127.0.0.1 only (issue 19).

The server runs in its own process (``python -m fruitarm app``'s ``make_server`` with short
time limits, so the slow-client tests end in seconds); its memory is read from
``/proc/PID/status``. Each test is bounded in requests and time and stops by itself. Every
attack here succeeded on the ``http.server`` app this replaces: a rebinding Host was served, a
cross-origin ``text/plain`` POST was processed, 200 simultaneous clients saw resets, a chunked
body was read as a second request, 1,000 deep JSON and a 200 KiB CSV field were answered 500
or not at all, 1,000 idle sockets left no thread for a real request.
"""

from __future__ import annotations

import http.client
import json
import os
import select
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from browser import stop
from fruitarm.app.payloads import app_design
from fruitarm.designer import FRUIT_NAMES, design_arm, load_fruits
from fruitarm.designer.manipulability import manipulability
from fruitarm.designer.tour import picking_tour

ROOT = Path(__file__).resolve().parent.parent
#: The limits the tests run the server with: short waits for slow clients.
SERVER = (
    "from fruitarm.app.designer_app import make_server\n"
    "from fruitarm.app.guards import Limits\n"
    "s = make_server(0, limits=Limits(header_seconds=2, body_seconds=3, keep_alive=2))\n"
    "print(s.url, flush=True)\n"
    "s.serve_forever()\n"
)
PEACH = load_fruits("peach").as_dict()


@pytest.fixture(scope="module")
def server():
    """``(host, port, pid)`` of a server process with the test limits."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen(
        [sys.executable, "-c", SERVER], cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True
    )
    try:
        ready = select.select([proc.stdout], [], [], 60)[0]
        line = proc.stdout.readline() if ready else ""
        assert line.startswith("http://127.0.0.1:"), f"no server: {line!r}"
        port = int(line.strip().rstrip("/").rsplit(":", 1)[1])
        # warm up: a fresh clone compiles the kernels here (minutes on a loaded machine)
        status, _, _ = request(port, "POST", "/api/design", {"fruits": PEACH}, timeout=600)
        assert status == 200
        yield "127.0.0.1", port, proc.pid
    finally:
        stop(proc)


def request(port, method, path, body=None, headers=None, host=None, timeout=60):
    """``(status, headers, body bytes)`` of one request on a new connection; a dict body is
    sent as JSON from the app's own Origin unless ``headers`` say otherwise."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    h = {"Host": host or f"127.0.0.1:{port}"}
    if isinstance(body, dict):
        body = json.dumps(body).encode()
        h |= {"Content-Type": "application/json", "Origin": f"http://127.0.0.1:{port}"}
    h |= headers or {}
    try:
        conn.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
        for k, v in h.items():
            if v is not None:
                conn.putheader(k, v)
        if body is not None:
            conn.putheader("Content-Length", str(len(body)))
        conn.endheaders(body)
        r = conn.getresponse()
        return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    finally:
        conn.close()


def rss(pid) -> tuple[int, int]:
    """``(current, peak)`` resident memory of a process, bytes (VmRSS, VmHWM)."""
    fields = dict(ln.split(":", 1) for ln in Path(f"/proc/{pid}/status").read_text().splitlines())
    return tuple(int(fields[k].split()[0]) * 1024 for k in ("VmRSS", "VmHWM"))


def raw(port, data: bytes, timeout=10.0) -> bytes:
    """Send raw bytes on a new connection; everything the server answers until it closes (or
    ``timeout`` of silence)."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(data)
        out = b""
        try:
            while chunk := s.recv(65536):
                out += chunk
        except (TimeoutError, ConnectionResetError):
            pass
        return out


def error(body: bytes) -> str:
    doc = json.loads(body)
    assert doc["ok"] is False
    return " ".join(doc["errors"].values())


def test_dns_rebinding_host_is_refused(server):
    _, port, _ = server
    for host in ("evil.example", f"evil.example:{port}", f"127.0.0.1:{port + 1}", "127.0.0.1"):
        status, _, body = request(port, "GET", "/api/trees", host=host)
        assert status == 421 and "answers only to" in error(body), host
    for host in (f"127.0.0.1:{port}", f"localhost:{port}", f"[::1]:{port}"):
        assert request(port, "GET", "/api/trees", host=host)[0] == 200, host
    assert raw(port, b"GET / HTTP/1.0\r\n\r\n").startswith(b"HTTP/1.1 400")  # no Host at all


@pytest.mark.parametrize(
    "ctype, origin, fetch_site",
    [
        ("text/plain", "http://evil.example", "cross-site"),  # the no-preflight attack
        ("text/plain", "own", "same-origin"),
        ("application/x-www-form-urlencoded", "own", None),
        ("application/json", "http://evil.example", "cross-site"),
        ("application/json", None, None),  # no Origin: not the app's page
        ("application/json", "http://localhost.evil.example", None),
        ("application/json", "own", "cross-site"),
    ],
)
def test_cross_origin_and_untyped_posts_are_refused(server, ctype, origin, fetch_site):
    _, port, _ = server
    body = json.dumps({"text": "tree,fruit,x,y,z\n", "format": "csv"}).encode()
    headers = {
        "Content-Type": ctype,
        "Origin": f"http://127.0.0.1:{port}" if origin == "own" else origin,
        "Sec-Fetch-Site": fetch_site,
    }
    status, h, answer = request(port, "POST", "/api/orchard", body, headers)
    assert status == 403 and "a POST must" in error(answer)
    assert h["x-content-type-options"] == "nosniff"


def test_own_origin_json_post_is_served_with_security_headers(server):
    _, port, _ = server
    for origin in (f"http://127.0.0.1:{port}", f"http://localhost:{port}"):
        status, h, body = request(
            port,
            "POST",
            "/api/design",
            json.dumps({"fruits": PEACH}).encode(),
            {"Content-Type": "application/json; charset=utf-8", "Origin": origin},
        )
        assert status == 200 and json.loads(body)["a"] == pytest.approx(design_arm(PEACH).a)
    assert h["x-content-type-options"] == "nosniff" and h["cache-control"] == "no-store"
    assert "default-src 'self'" in h["content-security-policy"]
    status, h, page = request(port, "GET", "/")
    assert status == 200 and b"Fruit Picking Arm Designer" in page
    assert "frame-ancestors" in h["content-security-policy"]


def test_oversized_bodies_are_refused_before_they_are_read(server):
    _, port, _ = server
    head = (
        "POST {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\n"
        "Content-Type: application/json\r\nContent-Length: {n}\r\n\r\n"
    )
    for path, n in (("/api/design", 65 * 1024), ("/api/orchard", 10 * 2**20)):
        t0 = time.monotonic()
        answer = raw(port, head.format(path=path, port=port, n=n).encode())  # no body sent
        assert answer.startswith(b"HTTP/1.1 413"), answer[:100]
        assert b"the limit is" in answer and time.monotonic() - t0 < 2.0
    # chunked: no length up front, refused once past the limit
    chunk = b"x" * 32768
    body = b"".join(b"%x\r\n%s\r\n" % (len(chunk), chunk) for _ in range(3)) + b"0\r\n\r\n"
    answer = raw(
        port,
        head.replace("Content-Length: {n}", "Transfer-Encoding: chunked")
        .format(path="/api/design", port=port)
        .encode()
        + body,
    )
    assert answer.startswith(b"HTTP/1.1 413") and b"over the limit" in answer


def test_deep_json_is_refused_and_the_server_goes_on(server):
    _, port, _ = server
    deep = b'{"fruits": ' + b"[" * 1000 + b"]" * 1000 + b"}"
    status, _, body = request(
        port,
        "POST",
        "/api/design",
        deep,
        {"Content-Type": "application/json", "Origin": f"http://127.0.0.1:{port}"},
    )
    assert status == 400 and "nested 1001 deep: the limit is 8" in error(body)
    brackets_in_text = json.dumps({"fruits": PEACH, "rule": "[[[[[[[[[[[[[["}).encode()
    status, _, body = request(
        port,
        "POST",
        "/api/design",
        brackets_in_text,
        {"Content-Type": "application/json", "Origin": f"http://127.0.0.1:{port}"},
    )
    assert status == 200 and "rule must be one of" in error(body)  # a string is not nesting
    assert request(port, "POST", "/api/design", {"fruits": PEACH})[0] == 200


def test_a_chunked_body_is_one_request(server):
    _, port, _ = server
    body = json.dumps({"fruits": PEACH}).encode()
    half = len(body) // 2
    chunked = b"%x\r\n%s\r\n%x\r\n%s\r\n0\r\n\r\n" % (
        half,
        body[:half],
        len(body) - half,
        body[half:],
    )
    msg = (
        f"POST /api/design HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
        f"Origin: http://127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
        "Transfer-Encoding: chunked\r\n\r\n"
    ).encode() + chunked
    msg += (
        f"GET /api/trees HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n".encode()
    )
    answer = raw(port, msg)
    assert answer.count(b"HTTP/1.1 ") == 2, answer[:300]  # the design, then the trees
    first, second = answer.split(b"HTTP/1.1 ")[1:]
    assert first.startswith(b"200") and b'"a":1.65065' in first
    assert second.startswith(b"200") and b'"trees"' in second


def test_huge_csv_field_is_a_message(server):
    _, port, _ = server
    text = "tree,fruit,x,y,z\n" + "t1,highest," + "1" * 200_000 + ",0,2\n"
    status, _, body = request(port, "POST", "/api/orchard", {"text": text, "format": "csv"})
    assert status == 400 and "line 2" in error(body) and "characters" in error(body)


def test_too_big_an_orchard_is_refused_up_front(server):
    _, port, _ = server
    from fruitarm.app.designer_app import ORCHARD_TREES

    trees = ORCHARD_TREES + 1
    rows = "".join(
        f"t{i},{n},{x},{y},{z}\n" for i in range(trees) for n, (x, y, z) in PEACH.items()
    )
    t0 = time.monotonic()
    status, _, body = request(
        port, "POST", "/api/orchard", {"text": "tree,fruit,x,y,z\n" + rows, "format": "csv"}
    )
    msg = error(body)
    assert status == 413 and f"orchard of {trees} trees" in msg and str(ORCHARD_TREES) in msg
    assert "command line" in msg and time.monotonic() - t0 < 5.0


def test_200_simultaneous_clients_are_all_answered(server):
    _, port, pid = server
    n = 200
    barrier = threading.Barrier(n, timeout=30)
    results: list = [None] * n

    design = json.dumps({"fruits": PEACH}).encode()
    post = (
        f"POST /api/design HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n"
        f"Origin: http://127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(design)}\r\n\r\n"
    ).encode() + design
    get = f"GET /api/trees HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"

    def client(i):
        try:
            barrier.wait()
            with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
                s.sendall(post if i % 4 == 0 else get.encode())
                out = b""
                while chunk := s.recv(65536):
                    out += chunk
            results[i] = out
        except OSError as exc:
            results[i] = exc

    threads = [threading.Thread(target=client, args=(i,)) for i in range(n)]
    t0 = time.monotonic()
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    elapsed = time.monotonic() - t0
    failed = [r for r in results if not isinstance(r, bytes)]
    assert failed == [], f"{len(failed)} of {n} failed: {failed[:3]}"
    ok = [r for r in results if r.startswith(b"HTTP/1.1 200") and b'"peach"' in r]
    designed = [r for r in results if r.startswith(b"HTTP/1.1 200") and b'"a":1.65065' in r]
    assert len(ok) == n - n // 4 and len(designed) == n // 4
    print(
        f"\n200 simultaneous clients (50 designs): {elapsed:.2f} s, 0 resets, "
        f"RSS {rss(pid)[0] / 2**20:.0f} MiB"
    )


def test_idle_sockets_do_not_block_a_request_and_are_closed(server):
    _, port, _ = server
    idle = []
    try:
        for i in range(1000):
            s = socket.create_connection(("127.0.0.1", port), timeout=10)
            if i % 2:  # half trickle a request head that never ends (slowloris)
                s.sendall(f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nX-a: ".encode())
            idle.append(s)
        t0 = time.monotonic()
        status, _, body = request(port, "POST", "/api/design", {"fruits": PEACH}, timeout=10)
        assert status == 200 and json.loads(body)["ok"] and time.monotonic() - t0 < 5.0
        deadline = time.monotonic() + 15  # header_seconds = 2: the server closes them all
        for s in idle:
            s.settimeout(max(deadline - time.monotonic(), 0.1))
            assert s.recv(100) == b""
    finally:
        for s in idle:
            s.close()


def test_slow_bodies_hold_bounded_memory(server):
    _, port, pid = server
    before = rss(pid)[0]
    head = (
        f"POST /api/orchard HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
        f"Origin: http://127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
        f"Content-Length: {8 * 2**20}\r\n\r\n"
    ).encode()
    socks, answers = [], []
    try:
        for _ in range(60):
            s = socket.create_connection(("127.0.0.1", port), timeout=15)
            s.sendall(head + b'{"text": "' + b"x" * (2**20 - 10))
            socks.append(s)
        grown = rss(pid)[0] - before
        deadline = time.monotonic() + 20  # body_seconds = 3: every answer comes by then
        for s in socks:  # 408 (too slow) or 503 (the in-flight budget is spent)
            s.settimeout(max(deadline - time.monotonic(), 0.1))
            out = b""
            try:
                while chunk := s.recv(65536):
                    out += chunk
            except (TimeoutError, ConnectionResetError):
                pass
            answers.append(out[:12])
    finally:
        for s in socks:
            s.close()
    assert set(answers) <= {b"HTTP/1.1 408", b"HTTP/1.1 503"}, set(answers)
    assert b"HTTP/1.1 503" in answers and b"HTTP/1.1 408" in answers
    assert grown < 100 * 2**20, f"60 slow 8 MiB bodies grew the server by {grown / 2**20:.0f} MiB"
    assert request(port, "POST", "/api/design", {"fruits": PEACH})[0] == 200


def test_peak_memory_after_the_attacks_is_bounded(server):
    """Runs last in this module: the peak (VmHWM) over every attack above and a full orchard."""
    _, port, pid = server
    from fruitarm.app.designer_app import ORCHARD_TREES

    rows = "".join(
        f"t{i},{n},{x},{y},{z}\n"
        for i in range(ORCHARD_TREES // 10)
        for n, (x, y, z) in PEACH.items()
    )
    status, _, body = request(
        port, "POST", "/api/orchard", {"text": "tree,fruit,x,y,z\n" + rows, "format": "csv"}
    )
    assert status == 200 and json.loads(body)["trees"] == ORCHARD_TREES // 10
    now, peak = rss(pid)
    print(f"\nserver memory after the attacks: {now / 2**20:.0f} MiB, peak {peak / 2**20:.0f} MiB")
    assert peak < 512 * 2**20
    assert set(FRUIT_NAMES) == set(PEACH)


def test_binds_only_the_loopback_unless_told_otherwise():
    from fruitarm.app.designer_app import make_server

    for host in ("0.0.0.0", "::", "192.168.1.10", "example.org"):
        with pytest.raises(ValueError, match="not a loopback address"):
            make_server(0, host=host)
    s = make_server(0)
    try:
        assert s.server_address[0] == "127.0.0.1" and s.url.startswith("http://127.0.0.1:")
    finally:
        s.server_close()


def test_the_app_command_serves_and_stops_on_ctrl_c():
    import signal

    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen(
        [sys.executable, "-m", "fruitarm", "app", "--port", "0"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        ready = select.select([proc.stdout], [], [], 60)[0]
        line = proc.stdout.readline() if ready else ""
        assert "http://127.0.0.1:" in line, line
        port = int(line.split("http://127.0.0.1:")[1].split("/")[0])
        assert request(port, "GET", "/api/trees")[0] == 200
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
        assert proc.returncode == 0 and "Traceback" not in err
    finally:
        if proc.poll() is None:
            stop(proc)


def test_the_page_is_static_files_under_a_strict_csp(server):
    _, port, _ = server
    status, h, page = request(port, "GET", "/")
    csp = h["content-security-policy"]
    assert status == 200 and "unsafe-inline" not in csp and "script-src 'self'" in csp
    assert b"<script>" not in page and b"<style>" not in page and b"style=" not in page
    names = (
        ("app.js", "text/javascript"),
        ("tour.js", "text/javascript"),
        ("app.css", "text/css"),
    )
    for name, kind in names:
        status, h, body = request(port, "GET", f"/static/{name}")
        assert status == 200 and h["content-type"].startswith(kind) and len(body) > 500
    for path in ("/static/index.htm", "/static/..%2Fdesigner_app.py", "/static/../server.py"):
        assert request(port, "GET", path)[0] == 404, path
    src = (ROOT / "fruitarm" / "app" / "designer_page.py").read_text()
    assert "<html" not in src and "<div" not in src and "function " not in src


# ------------------------------------------------------------------- the picking tour (issue 18)
def post_json(port, path, body):
    status, _, answer = request(port, "POST", path, body)
    return status, json.loads(answer)


def test_the_tour_belongs_to_the_posted_design(server):
    """``/api/tour`` plans the tour of the design ``/api/design`` answers for the same body
    (its a, b, d, IK and motor sizing), and it is the library's tour of that design."""
    _, port, _ = server
    citrus = load_fruits("citrus").as_dict()
    status, doc = post_json(port, "/api/tour", {"fruits": citrus})
    _, page = post_json(port, "/api/design", {"fruits": citrus})
    assert status == 200 and doc["ok"] is True and page["ok"] is True
    assert [doc["design"][k] for k in "abd"] == [page[k] for k in "abd"]
    assert doc["design"]["ik"] == page["cycle"]["ik"] == "closed"
    sizing = np.array(doc["sizing"]["peak_torque_nm"])
    np.testing.assert_allclose(sizing, page["motors"]["peak_torque"], atol=6e-4)  # rounded
    lib = picking_tour(app_design(citrus))
    assert doc["tour"]["order"] == lib.order.tolist()
    assert doc["names"] == [FRUIT_NAMES[i] for i in lib.order]
    assert doc["tour"]["total_time_s"] == pytest.approx(lib.total_time, rel=1e-12)
    assert doc["tour"]["energy_j"] == pytest.approx(lib.energy, rel=1e-12)
    rr = doc["reach_and_return"]
    assert rr["total_time_s"] == pytest.approx(lib.reach_and_return["total_time"], rel=1e-12)
    assert doc["tour"]["total_time_s"] < rr["total_time_s"]
    assert np.all(np.array(doc["tour"]["peak_torque_nm"]) <= sizing * (1 + 1e-9))
    m = manipulability(app_design(citrus).robot, lib.q).to_dict()
    assert doc["manipulability"]["inverse_condition"] == pytest.approx(m["inverse_condition"])
    # another rule, another design: the tour follows it
    _, text = post_json(port, "/api/tour", {"fruits": citrus, "rule": "text"})
    _, text_page = post_json(port, "/api/design", {"fruits": citrus, "rule": "text"})
    assert text["design"]["a"] == text_page["a"] != doc["design"]["a"]


def test_the_tour_animation_goes_fruit_to_fruit(server):
    """The frames start and end in the ready pose, sit on each fruit in the tour's order and
    never return to the ready pose in between (no leg of the five fruits goes via ready)."""
    _, port, _ = server
    _, doc = post_json(port, "/api/tour", {"fruits": PEACH})
    _, page = post_json(port, "/api/design", {"fruits": PEACH})
    a = doc["animation"]
    t, frames = np.array(a["t"]), np.array(a["frames"])
    assert frames.shape == (len(t), 8, 3) and len(t) > 100
    np.testing.assert_allclose(np.diff(t)[:-1], 0.1, rtol=1e-9)  # 10 frames a second
    assert 0 < t[-1] - t[-2] <= 0.1 and t[-1] == pytest.approx(doc["tour"]["total_time_s"])
    ready = np.array(page["scene"]["ready"])
    np.testing.assert_allclose(frames[0], ready, atol=2e-4)
    np.testing.assert_allclose(frames[-1], ready, atol=2e-4)
    tool, fruits = frames[:, -1], np.array(page["scene"]["fruits"])
    at = np.linalg.norm(tool[:, None] - fruits[None], axis=2) < 1e-3  # (K, 5)
    first = [int(np.argmax(at[:, i])) for i in doc["tour"]["order"]]
    assert all(at[:, i].any() for i in range(5)) and first == sorted(first)
    assert doc["tour"]["legs_via_ready"] == 0
    between = slice(first[0], first[-1])
    assert np.linalg.norm(frames[between] - ready, axis=(1, 2)).min() > 0.1


def test_tour_errors_are_answered_as_the_other_endpoints(server):
    _, port, _ = server
    bad = dict(PEACH, highest=[PEACH["highest"][0], PEACH["highest"][1], "x"])
    for path in ("/api/tour", "/api/design"):
        status, doc = post_json(port, path, {"fruits": bad})
        assert status == 200 and doc["ok"] is False and "highest" in " ".join(doc["errors"])
        status, doc = post_json(port, path, {"fruits": PEACH, "rule": "magic"})
        assert status == 200 and doc["ok"] is False
        assert "rule must be one of" in " ".join(doc["errors"].values())
    body = json.dumps({"fruits": PEACH}).encode()
    for path in ("/api/tour", "/api/tour-animation"):
        headers = {"Content-Type": "text/plain", "Origin": "http://evil.example"}
        status, _, answer = request(port, "POST", path, body, headers)
        assert status == 403 and "a POST must" in error(answer)
        deep = json.dumps({"fruits": [[[[[[[[[[0]]]]]]]]]]}).encode()
        own = {"Content-Type": "application/json", "Origin": f"http://127.0.0.1:{port}"}
        status, _, answer = request(port, "POST", path, deep, own)
        assert status == 400 and "nested" in error(answer)


def test_the_tour_animation_page_is_the_tour(server):
    """``/api/tour-animation``: a self-contained meshcat page of the same tour's frames."""
    _, port, _ = server
    status, h, page = request(port, "POST", "/api/tour-animation", {"fruits": PEACH})
    assert status == 200 and h["content-type"].startswith("text/html")
    assert b"Picking tour of the designed arm" in page and b"http://" not in page[:2000]
