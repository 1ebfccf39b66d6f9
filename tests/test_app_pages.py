"""The designer page as a grower meets it, at 1280 px and on a 390 px phone (Playwright, the
fixtures of tests/browser.py: nothing leaves 127.0.0.1, a console error fails the test).

Against ``python -m fruitarm app --port 0``: the views never keep what no longer applies (no
pick cycle: no plots, no motor table; the tree selector, the outlined field, the downloads
while invalid, the orchard table), and on a phone the page fits its width, the number fields
bring up the decimal keyboard, one finger turns the 3-D view and two pinch it, the labels do not
overlap, the camera frames the scene, and the help explains every quantity. The screenshots the
book shows (chapter 5) are taken here, into tests/artifacts/ (app_screenshot.png, desktop;
app_phone.png, phone): a test writes nothing outside what it creates; ``make screenshots`` runs
these tests and copies the two into book/images/. Waits are written as functions
(``() => ...``): the page's CSP forbids the eval a plain string predicate would need.
"""

from __future__ import annotations

import json
import os
import select
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from browser import screenshot, stop
from fruitarm.designer import FRUIT_NAMES, load_fruits
from fruitarm.io import data_path

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def app():
    """Base URL of ``python -m fruitarm app --port 0``."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen(
        [sys.executable, "-m", "fruitarm", "app", "--port", "0"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        ready = select.select([proc.stdout], [], [], 60)[0]
        line = proc.stdout.readline() if ready else ""
        assert "http://127.0.0.1:" in line, f"the app did not start: {line!r}"
        yield line[line.index("http") :].split()[0]
    finally:
        stop(proc)


def open_app(page, url):
    page.goto(url)
    # the first design of a fresh clone compiles the kernels: minutes on a loaded machine
    page.wait_for_function("() => document.body.dataset.state === 'ok'", timeout=300_000)


def typed(page, field: str, text: str, state: str = "ok") -> None:
    """Replace a field's text by typing; wait for the server's answer."""
    seq = page.evaluate("Number(document.body.dataset.seq || 0)")
    page.fill(f"#{field}", text)
    page.wait_for_function(
        f"() => Number(document.body.dataset.seq) > {seq} && "
        f"document.body.dataset.state === '{state}'",
        timeout=30_000,
    )


def overlaps(boxes) -> list:
    return [
        (a, b)
        for i, a in enumerate(boxes)
        for b in boxes[i + 1 :]
        if a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]
    ]


def test_desktop_views_follow_the_inputs(page, app):
    open_app(page, app)
    assert page.input_value("#tree") == "peach"
    typed(page, "in-front-x", "0.75")
    assert page.input_value("#tree") == ""  # edited: no longer the peach tree
    typed(page, "in-front-x", "0.603")
    assert page.input_value("#tree") == "peach"
    status = page.inner_text("#status")
    assert "pick cycle over highest, lowest, left, right, front (closed-form IK)" in status
    # editing the highest z below the lowest: the field edited is outlined, not the lowest row
    typed(page, "in-highest-z", "0.1", state="invalid")
    assert page.evaluate("document.getElementById('in-highest-z').classList.contains('bad')")
    assert page.locator("input.bad").count() == 1
    assert "above the highest" in page.inner_text("#err-highest")
    page.click("#dl-json")  # no download of the last valid design while the inputs are invalid
    assert "the inputs are invalid" in page.inner_text("#err-download")
    typed(page, "in-highest-z", "2.012")
    assert page.locator("input.bad").count() == 0
    # no pick cycle: the plots and the motor table of the previous design go, and it says why
    page.evaluate(
        "render({...last, cycle: null, motors: null, no_cycle: 'no pick cycle: test reason',"
        " scene: {...last.scene, poses: []}})"
    )
    for plot in ("#plot-angles", "#plot-torques"):
        assert page.locator(f"{plot} path").count() == 0
        assert "no pick cycle: test reason" in page.text_content(plot)
    assert page.locator("#motors tr").count() == 0
    assert "no motor sizing: no pick cycle" in page.inner_text("#motors-none")
    typed(page, "in-front-x", "0.604")
    assert page.locator("#plot-torques path.joint1").count() == 1
    assert page.locator("#motors tr").count() == 4
    # an orchard error leaves no table of an earlier orchard
    page.set_input_files("#orchard", str(data_path("orchards", "sample.csv")))
    page.click("#orchard-run")
    page.wait_for_function(
        "() => document.getElementById('orchard-out').dataset.result", timeout=90_000
    )
    page.fill("#cover", "1.5")
    page.click("#orchard-run")
    page.wait_for_function(
        "() => document.getElementById('err-orchard').textContent.includes('cover: must be')",
        timeout=60_000,
    )
    assert page.locator("#orchard-out table").count() == 0
    assert "--cover" not in page.inner_text("#err-orchard")
    # the screenshot the book shows: the peach tree, its design, the sample orchard
    page.fill("#cover", "0.9")
    page.click("#orchard-run")
    page.wait_for_function(
        "() => document.getElementById('orchard-out').dataset.result", timeout=90_000
    )
    assert page.inner_text("#err-orchard") == ""
    page.select_option("#tree", "peach")
    page.wait_for_function(
        "() => document.body.dataset.state === 'ok' && "
        "document.getElementById('in-front-x').value == '0.603'"
    )
    page.wait_for_timeout(300)
    assert page.inner_text("#err-download") == ""  # cleared once the inputs were valid again
    boxes = json.loads(page.get_attribute("#view3d", "data-labels"))
    assert len(boxes) == 5 and overlaps(boxes) == []
    assert page.get_attribute("#view3d", "data-framed") == "true"
    shot = screenshot(page, "app_screenshot")
    assert shot.stat().st_size > 20_000


def touch(cdp, kind, points):
    cdp.send(
        "Input.dispatchTouchEvent",
        {"type": kind, "touchPoints": [{"x": x, "y": y, "id": i} for i, (x, y) in points]},
    )


def test_phone_layout_touch_and_help(phone_page, app):
    page = phone_page
    open_app(page, app)
    page.wait_for_function(TOUR_SHOWN, timeout=60_000)
    assert "width=device-width" in page.get_attribute("meta[name=viewport]", "content")
    # one column that fits 390 px: nothing wider than the screen, plots, view and tour included
    assert page.evaluate("document.documentElement.scrollWidth") <= 390
    boxes = ("#plot-angles", "#plot-torques", "#view3d", "#inputs", "#outputs", "#tour")
    for sel in boxes + ("#tour-play", "#tour-time", "#tour-totals", "#tour-manip"):
        box = page.locator(sel).bounding_box()
        assert box["x"] >= 0 and box["x"] + box["width"] <= 390, sel
    assert page.evaluate("parseFloat(getComputedStyle(document.body).fontSize)") >= 14
    modes = page.evaluate(
        "[...document.querySelectorAll('#fruits input, #cover')].map(i => i.inputMode)"
    )
    assert len(modes) == 16 and set(modes) == {"decimal"}
    # the 3-D view: one finger turns it, two fingers pinch it
    page.locator("#view3d").scroll_into_view_if_needed()
    box = page.locator("#view3d").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    view = json.loads(page.get_attribute("#view3d", "data-view"))
    cdp = page.context.new_cdp_session(page)
    touch(cdp, "touchStart", [(0, (cx, cy))])
    for k in range(1, 6):
        touch(cdp, "touchMove", [(0, (cx + 12 * k, cy + 4 * k))])
    touch(cdp, "touchEnd", [])
    turned = json.loads(page.get_attribute("#view3d", "data-view"))
    assert turned["yaw"] > view["yaw"] + 0.3 and turned["zoom"] == view["zoom"]
    touch(cdp, "touchStart", [(0, (cx - 20, cy)), (1, (cx + 20, cy))])
    for k in range(1, 6):
        touch(cdp, "touchMove", [(0, (cx - 20 - 8 * k, cy)), (1, (cx + 20 + 8 * k, cy))])
    touch(cdp, "touchEnd", [])
    pinched = json.loads(page.get_attribute("#view3d", "data-view"))
    assert pinched["zoom"] > 1.5 * turned["zoom"]
    page.evaluate("zoom = 1; yaw = -0.9; pitch = 0.35; draw3d()")
    assert page.get_attribute("#view3d", "data-framed") == "true"
    assert overlaps(json.loads(page.get_attribute("#view3d", "data-labels"))) == []
    # the help: every quantity the page shows, and how to measure the five fruits
    page.tap("#help summary")
    glossary = page.inner_text("#glossary")
    for term in ("a, b, d", "|G|", "Motor RMS", "D-H", "Peak torque", "Inverse Dynamics"):
        assert term in glossary, term
    assert page.locator("#guide li").count() == 5
    assert page.locator("#help").bounding_box()["width"] <= 390
    page.tap("#help summary")
    # typing on the phone redesigns the arm as on the desktop
    typed(page, "in-front-x", "0.65")
    assert page.locator("#plot-torques path").count() == 3
    typed(page, "in-front-x", str(load_fruits("peach").front[0]))
    page.evaluate("window.scrollTo(0, 0)")
    shot = screenshot(page, "app_phone")
    assert shot.stat().st_size > 20_000


TOUR_SHOWN = "() => document.getElementById('tour').dataset.state === 'ok'"
SCRUB = """() => {
  const s = document.getElementById('tour-time'), out = [];
  for (let k = 0; k <= Number(s.max); k++) {
    s.value = String(k); s.dispatchEvent(new Event('input'));
    out.push(JSON.parse(document.getElementById('view3d').dataset.tourTool));
  }
  return out;
}"""


def test_the_tour_section_shows_and_animates_the_tour(page, app):
    """The picking tour of the design on the page: the numbers ``/api/tour`` gives for the
    page's inputs, and the 3-D view's animation through the tour's own frames."""
    open_app(page, app)
    page.wait_for_function(TOUR_SHOWN, timeout=60_000)
    api = page.evaluate(
        "async () => await (await post('/api/tour', {fruits: last.result.fruits, "
        "rule: last.rule})).json()"
    )
    assert api["ok"] and api["design"]["a"] == float(page.get_attribute("#out-a", "data-value"))
    assert page.locator("#tour-order li").all_inner_texts() == api["names"]
    t, rr = api["tour"], api["reach_and_return"]
    rows = [r.split("\t") for r in page.inner_text("#tour-totals").splitlines()]
    assert rows[1][1:] == [f"{t['total_time_s']:.2f}", f"{t['energy_j']:.1f}"]
    assert rows[2][1:] == [f"{rr['total_time_s']:.2f}", f"{rr['energy_j']:.1f}"]
    peaks = [r.split("\t") for r in page.inner_text("#tour-peaks").splitlines()[1:]]
    for j, row in enumerate(peaks):
        assert row[1] == f"{t['peak_torque_nm'][j]:.1f}"
        assert row[3] == f"{api['sizing']['peak_torque_nm'][j]:.1f}"
    manip = [r.split("\t") for r in page.inner_text("#tour-manip").splitlines()[1:]]
    m = api["manipulability"]
    assert [r[3] for r in manip] == [f"{v:.3f}" for v in m["inverse_condition"]]
    assert [r[4] for r in manip] == ["yes" if v else "no" for v in m["near_singular"]]
    near = json.loads(page.get_attribute("#view3d", "data-near-singular"))
    assert near == [n for n, v in zip(FRUIT_NAMES, m["near_singular"]) if v]
    # a fruit reached near a singularity is named in the table and ringed in the 3-D view
    page.evaluate(
        "window.served = tour; tourRender({...tour, manipulability: {...tour.manipulability, "
        "near_singular: [false, true, false, false, false], near_singular_count: 1}})"
    )
    assert page.inner_text("#tour-manip").splitlines()[2].endswith("yes")
    assert json.loads(page.get_attribute("#view3d", "data-near-singular")) == ["lowest"]
    assert "1 fruit(s) near a singularity" in page.inner_text("#tour-status")
    page.evaluate("tourRender(window.served)")  # back to the server's tour
    assert json.loads(page.get_attribute("#view3d", "data-near-singular")) == near
    # the animation: every frame of the slider is the tour's frame, fruit to fruit in order
    frames = np.array(api["animation"]["frames"])
    tools = np.array(page.evaluate(SCRUB))
    np.testing.assert_allclose(tools, frames[:, -1], atol=1e-12)
    fruits = np.array(page.evaluate("last.scene.fruits"))
    at = np.linalg.norm(tools[:, None] - fruits[None], axis=2) < 1e-3
    first = [int(np.argmax(at[:, i])) for i in t["order"]]
    assert all(at[:, i].any() for i in range(5)) and first == sorted(first)
    assert page.get_attribute("#view3d", "data-framed") == "true"
    # playing it moves the arm along the tour in the 3-D view
    page.evaluate(
        "() => { const s = document.getElementById('tour-time'); s.value = '0';"
        " s.dispatchEvent(new Event('input')); }"
    )
    page.click("#tour-play")
    assert page.inner_text("#tour-play") == "Pause"
    page.wait_for_function(
        "() => Number(document.getElementById('view3d').dataset.tourFrame) >= 5",
        timeout=10_000,
    )
    page.click("#tour-play")
    assert page.inner_text("#tour-play") == "Play the tour"
    # another design: another tour, of that design
    typed(page, "in-front-x", "0.75")
    page.wait_for_function(
        f"() => document.getElementById('tour').dataset.state === 'ok' && "
        f"!document.getElementById('tour-status').textContent.includes("
        f"'{t['total_time_s']:.2f} s against')",
        timeout=60_000,
    )
    again = page.evaluate(
        "async () => await (await post('/api/tour', {fruits: last.result.fruits, "
        "rule: last.rule})).json()"
    )
    rows = [r.split("\t") for r in page.inner_text("#tour-totals").splitlines()]
    assert rows[1][1] == f"{again['tour']['total_time_s']:.2f}" != f"{t['total_time_s']:.2f}"
