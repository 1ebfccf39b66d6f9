"""``POST /api/tour`` of the designer app: the tour of the five fruits, as the library plans it."""

import json
import urllib.error
import urllib.request

import numpy as np
import pytest

from browser import serving
from fruitarm.app import designer_app as A
from fruitarm.designer import PHYSICAL_INERTIA, design_arm, load_fruits
from fruitarm.designer.tour import picking_tour


@pytest.fixture(scope="module")
def url():
    with serving(A.make_server(0)) as base:
        yield base


def post(url, body):
    data = json.dumps(body).encode()
    headers = {"Content-Type": "application/json", "Origin": url}
    req = urllib.request.Request(url + "/api/tour", data=data, method="POST", headers=headers)
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, json.loads(r.read().decode())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read().decode())


def test_tour_endpoint_is_the_librarys_tour(url):
    fr = load_fruits("citrus").as_dict()
    status, doc = post(url, {"fruits": fr})
    assert status == 200 and doc["ok"] is True
    lib = picking_tour(design_arm(fr, inertia=PHYSICAL_INERTIA))
    assert doc["tour"]["order"] == lib.order.tolist()
    assert doc["tour"]["total_time_s"] == pytest.approx(lib.total_time)
    assert doc["reach_and_return"]["total_time_s"] > doc["tour"]["total_time_s"]
    frames = np.array(doc["animation"]["frames"])
    assert frames.shape == (len(doc["animation"]["t"]), 8, 3)
    np.testing.assert_allclose(frames[0, -1], frames[-1, -1], atol=1e-4)  # back at ready


def test_tour_endpoint_bad_input_names_the_field(url):
    _, doc = post(url, {"fruits": {"highest": [0, 0, "x"]}})
    assert doc["ok"] is False and doc["errors"]
    _, doc = post(url, {"fruits": load_fruits("peach").as_dict(), "rule": "magic"})
    assert doc["ok"] is False
