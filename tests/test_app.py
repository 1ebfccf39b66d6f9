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
from fruitarm.app import payloads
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
    doc = json.loads(post(url, "/api/fruits", {"text": "a" * (payloads.MAX_YAML + 1)})[1])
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
    assert bad["ok"] is False and bad["errors"]["orchard"].startswith("orchard: line 2")
    bad = json.loads(post(url, "/api/orchard", {"text": text, "cover": 1.5})[1])
    assert bad["errors"] == {"cover": "cover: must be a share of the trees in (0, 1], got 1.5"}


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


def _short_arm(fruits, rule="thesis", **kw):
    """A design whose arm is far too short for its fruits: no fruit within reach."""
    import dataclasses

    from fruitarm.designer import scaled_arm

    d = design_arm(fruits, rule=rule, **kw)
    return dataclasses.replace(d, robot=scaled_arm(0.05, d.b, d.d))


def test_no_reachable_fruit_every_endpoint_says_so(url, monkeypatch):
    monkeypatch.setattr(payloads, "app_design", _short_arm)
    fr = load_fruits("peach").as_dict()
    doc = json.loads(post(url, "/api/design", {"fruits": fr})[1])
    assert doc["ok"] and doc["cycle"] is None and doc["motors"] is None
    assert doc["no_cycle"].startswith("no pick cycle: the arm reaches none of the five fruits")
    assert doc["no_cycle"] in doc["warnings"] and doc["scene"]["poses"] == []
    assert doc["result"]["pick_cycle"]["fruits"] == [] and "motors" not in doc["result"]
    for path in ("/api/report", "/api/animation", "/api/tour", "/api/tour-animation"):
        status, body = post(url, path, {"fruits": fr})
        assert status == 200, path
        msg = " ".join(json.loads(body)["errors"].values())
        assert "no pick cycle: the arm reaches none" in msg and "concatenate" not in msg


def test_cli_report_with_no_reachable_fruit_is_the_library_message(tmp_path, monkeypatch, capsys):
    from fruitarm.app import cli

    monkeypatch.setattr(cli, "design_arm", _short_arm)
    rc = cli.main(["design", "--fruits", "peach", "--report", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") <= 2 and "no pick cycle: the arm reaches none" in err
    assert "concatenate" not in err and not (tmp_path / "r").exists()


def test_page_report_and_cli_show_one_pick_cycle(url, tmp_path):
    """The page's cycle, the report's and the CLI's are the design's one (same fruits, same
    IK): the report's IK plot is drawn from the same numbers the page plots."""
    fr = load_fruits("citrus").as_dict()
    doc = json.loads(post(url, "/api/design", {"fruits": fr})[1])
    d = payloads.app_design(fr)
    c = d.pick_cycle()
    assert doc["cycle"]["names"] == list(c.names) == list(d.cycle_fruits())
    assert doc["cycle"]["ik"] == d.ik == "closed"
    np.testing.assert_allclose(doc["cycle"]["q"], np.degrees(c.q_ik), atol=0.006)
    page = post(url, "/api/report", {"fruits": fr})[1]
    assert f"Pick cycle: {', '.join(c.names)} (closed-form inverse kinematics" in page
    from fruitarm.app import cli

    assert (
        cli._design(cli.build_parser().parse_args(["design", "--fruits", "citrus"])).ik == "closed"
    )


def test_the_animation_camera_frames_the_arm_and_fruits():
    """The animation's camera is outside the scene's box (not inside the base post) and sees
    every fruit, the base and the arm's poses within its 75 degree view."""
    from fruitarm.app.html_report import view_of
    from fruitarm.viz.skeleton import skeleton

    for tree in ("peach", "citrus", "hedge"):
        d = payloads.app_design(load_fruits(tree).as_dict())
        c = d.pick_cycle()
        pts = np.concatenate(
            [d.points(), [[d.d, 0, 0], [d.d, 0, d.b]]]
            + [skeleton(d.robot, q) for q in (d.qready, *c.qreach)]
        )
        eye, target = view_of(pts)
        assert np.any(eye < pts.min(axis=0)) or np.any(eye > pts.max(axis=0))
        ray = (pts - eye) / np.linalg.norm(pts - eye, axis=1)[:, None]
        look = (target - eye) / np.linalg.norm(target - eye)
        assert np.degrees(np.arccos(np.clip(ray @ look, -1, 1))).max() < 75 / 2, tree
