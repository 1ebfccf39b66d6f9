"""The designer app's server (``fruitarm.app.designer_app``) without a browser: its JSON agrees
with ``design_arm``, bad input is a message naming the field, bad requests never stop it, and it
listens on 127.0.0.1 only."""

import json
import socket
import subprocess
import sys
import urllib.error
import urllib.request

import numpy as np
import pytest

from browser import serving
from fruitarm.app import designer_app as A
from fruitarm.designer import FRUIT_NAMES, PHYSICAL_INERTIA, design_arm, load_fruits
from fruitarm.io import data_path


@pytest.fixture(scope="module")
def url():
    with serving(A.make_server(0)) as base:
        yield base


def post(url, path, body):
    """POST ``body`` (JSON unless bytes) as the app's page does: JSON from its own Origin."""
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    headers = {"Content-Type": "application/json", "Origin": url}
    req = urllib.request.Request(url + path, data=data, method="POST", headers=headers)
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def test_bound_to_loopback_only():
    server = A.make_server(0)
    try:
        assert server.server_address[0] == "127.0.0.1"
    finally:
        server.server_close()


@pytest.mark.parametrize(
    "case, rule",
    [("peach", "thesis"), ("citrus", "thesis"), ("hedge", "thesis"), ("citrus", "text")],
)
def test_design_matches_design_arm(url, case, rule):
    fr = load_fruits(case).as_dict()
    fr["front"][0] += 0.05
    status, body = post(url, "/api/design", {"fruits": fr, "rule": rule})
    doc = json.loads(body)
    ref = design_arm(fr, rule=rule, inertia=PHYSICAL_INERTIA)  # the app's mass model
    assert status == 200 and doc["ok"]
    assert (doc["a"], doc["b"], doc["d"]) == pytest.approx((ref.a, ref.b, ref.d), abs=1e-12)
    cyc = ref.pick_cycle() if not ref.unreachable() else None
    if cyc is not None:
        np.testing.assert_allclose(doc["cycle"]["tau"], cyc.tau, atol=0.006)
        np.testing.assert_allclose(doc["cycle"]["q"], np.degrees(cyc.q_ik), atol=0.006)
        mot = ref.motor_sizing()
        np.testing.assert_allclose(doc["motors"]["peak_torque"], mot.peak_torque, atol=1e-3)
    peaks = ref.max_torque_array()
    for f, row in zip(FRUIT_NAMES, peaks):
        assert doc["peaks"][f] == [
            None if not np.isfinite(v) else pytest.approx(v, abs=0.06) for v in row
        ]
    assert doc["result"]["a"] == ref.a


def test_warnings_name_the_fruit(url):
    doc = json.loads(post(url, "/api/design", {"fruits": load_fruits("peach").as_dict()})[1])
    start = "elbow below ground: picking the lowest fruit"
    assert any(w.startswith(start) for w in doc["warnings"])
    fr = load_fruits("citrus").as_dict()
    fr["highest"] = [0.0, 0.69, 2.642]  # far up and to the side: off the sized span
    doc = json.loads(post(url, "/api/design", {"fruits": fr})[1])
    ref = design_arm(fr)
    assert [w for w in doc["warnings"] if w.startswith("unreachable")] == [
        w
        for w in doc["warnings"]
        if any(f"unreachable fruit: {n} " in w for n in ref.unreachable())
    ]
    assert bool(ref.unreachable()) == any(w.startswith("unreachable") for w in doc["warnings"])


@pytest.mark.parametrize(
    "field, value, msg",
    [
        ("lowest.z", "abc", "lowest.z: 'abc' is not a number"),
        ("lowest.z", "nan", "lowest.z: must be a finite number"),
        ("lowest.z", "", "is not a number"),
        ("lowest.z", "3", "lowest fruit z=3 m is above the highest z=2.012 m"),
    ],
)
def test_invalid_input_is_a_field_message(url, field, value, msg):
    fr = load_fruits("peach").as_dict()
    name, ax = field.split(".")
    fr[name]["xyz".index(ax)] = value
    status, body = post(url, "/api/design", {"fruits": fr})
    doc = json.loads(body)
    assert status == 200 and doc["ok"] is False
    ((key, text),) = doc["errors"].items()
    assert key.split(".")[0] == name and msg in text


def test_bad_requests_do_not_stop_the_server(url):
    assert post(url, "/api/design", b"not json")[0] == 400
    assert post(url, "/api/design", b"[1, 2]")[0] == 400
    assert post(url, "/api/nothing", {})[0] == 404
    assert json.loads(post(url, "/api/design", {"fruits": 5})[1])["ok"] is False
    assert json.loads(post(url, "/api/design", {"fruits": {}, "rule": "magic"})[1])["ok"] is False
    host, port = url.split("//")[1].split(":")
    with socket.create_connection((host, int(port))) as s:  # a lying Content-Length
        s.sendall(
            f"POST /api/design HTTP/1.1\r\nHost: {host}:{port}\r\nOrigin: {url}\r\n"
            "Content-Type: application/json\r\nContent-Length: 999999999\r\n\r\n".encode()
        )
        assert b"413" in s.recv(200)
    status, body = post(url, "/api/design", {"fruits": load_fruits("peach").as_dict()})
    assert status == 200 and json.loads(body)["ok"]


def test_fruits_upload_uses_safe_load(url):
    text = data_path("trees", "citrus.yaml").read_text()
    doc = json.loads(post(url, "/api/fruits", {"text": text})[1])
    assert doc == {"ok": True, "fruits": load_fruits("citrus").as_dict()}
    evil = "x: !!python/object/apply:os.system [id]"
    doc = json.loads(post(url, "/api/fruits", {"text": evil})[1])
    assert doc["ok"] is False and "constructor" in doc["errors"]["upload"]
    doc = json.loads(post(url, "/api/fruits", {"text": "a" * (A.MAX_YAML + 1)})[1])
    assert doc["ok"] is False and "limit" in doc["errors"]["upload"]


def test_report_and_orchard_endpoints(url):
    fr = load_fruits("citrus").as_dict()
    status, page = post(url, "/api/report", {"fruits": fr})
    assert status == 200 and "<h1>Fruit picking arm</h1>" in page
    assert f"a = {design_arm(fr).a:.3f} m" in page
    text = data_path("orchards", "sample.csv").read_text()
    doc = json.loads(post(url, "/api/orchard", {"text": text, "format": "csv", "cover": 0.9})[1])
    from fruitarm.designer.orchard import design_orchard, read_orchard

    ref = design_orchard(read_orchard(data_path("orchards", "sample.csv")), cover=0.9)
    assert doc["ok"] and doc["average"]["a"] == pytest.approx(ref.average.a)
    assert doc["cover"]["a"] == pytest.approx(ref.cover.a)
    bad = json.loads(post(url, "/api/orchard", {"text": "tree,fruit,x,y,z\nt,top,0,0,1\n"})[1])
    assert bad["ok"] is False and "line 2" in bad["errors"]["--orchard"]


def test_urdf_endpoint(url):
    status, body = post(url, "/api/urdf", {"fruits": load_fruits("peach").as_dict()})
    try:
        import fruitarm.urdf  # noqa: F401
    except ImportError:
        assert status == 501 and "not available" in body
        return
    assert status == 200 and "<robot" in body


def test_cli_app_port_error():
    p = subprocess.run(
        [sys.executable, "-m", "fruitarm", "app", "--port", "70000"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "--port" in p.stderr


def test_animation_endpoint_is_self_contained(url):
    status, page = post(url, "/api/animation", {"fruits": load_fruits("citrus").as_dict()})
    assert status == 200 and "MeshCat.Viewer" in page
    assert 'src="http' not in page and 'href="http' not in page


def test_show_serves_on_loopback_for_jupyter():
    frame = A.show()
    try:
        assert frame.src.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(frame.src, timeout=30) as r:
            assert "Fruit Picking Arm Designer" in r.read().decode()
    finally:
        frame.server.shutdown()
        frame.server.server_close()
