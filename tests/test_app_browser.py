"""The designer app in a real browser: Debian's headless Chromium driven by Playwright
(tests/browser.py) against ``python -m fruitarm app --port 0`` started in a subprocess on
127.0.0.1.

It types new coordinates into the page and checks that a, b, d equal ``design_arm`` of the new
fruits, that the torque plot changed, that invalid entries show their message beside the field
while the last good design stays, that uploads (fruits YAML, orchard CSV) and downloads work, with
no console error and no request leaving 127.0.0.1 (route interception blocks and records any).
The screenshots the book shows are taken by tests/test_app_pages.py. Skipped only if
``/usr/bin/chromium`` is missing.
"""

from __future__ import annotations

import json
import os
import select
import subprocess
import sys
import time
from pathlib import Path

import pytest

from browser import PLAYWRIGHT_TIMEOUT, Guard, chromium_or_skip, guarded_page, stop, wait_for
from fruitarm.designer import FRUIT_NAMES, design_arm, load_fruits
from fruitarm.designer.orchard import design_orchard, read_orchard
from fruitarm.io import data_path

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module", autouse=True)
def _chromium():
    chromium_or_skip()


@pytest.fixture(scope="module")
def app():
    """Base URL of ``python -m fruitarm app --port 0`` (its first line names the port)."""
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
        assert "http://127.0.0.1:" in line, f"the app did not start: {line!r} {proc.poll()}"
        yield line[line.index("http") :].split()[0]
    finally:
        stop(proc)


@pytest.fixture(scope="module")
def page(app, browser):
    """One 1280 px page for the module's tests (they build on each other's state), watched by
    its own :class:`browser.Guard` (``check_clean`` checks it)."""
    guard = Guard()
    with guarded_page(browser, guard) as p:
        p.guard = guard
        p.goto(app, timeout=PLAYWRIGHT_TIMEOUT)
        p.wait_for_timeout(500)
        first = wait_for(p, "document.body.dataset.state === 'ok'", timeout=300)  # a cold compile
        assert first, "no first design"
        yield p
        guard.check()


def type_into(page, field_id: str, text: str, state: str = "ok") -> None:
    """Select the field's text and type ``text`` (real key input events); wait for the answer."""
    seq = page.evaluate("Number(document.body.dataset.seq || 0)")
    page.evaluate(
        f"document.getElementById('{field_id}').focus(); "
        f"document.getElementById('{field_id}').select()"
    )
    keyboard = page.keyboard if hasattr(page, "keyboard") else page.page.keyboard  # page, frame
    keyboard.insert_text(text)  # an input event, as typing gives
    if state == "ok":
        assert wait_for(
            page,
            f"Number(document.body.dataset.seq) > {seq} && document.body.dataset.state === 'ok'",
            timeout=20,
        ), "no update"
    else:
        assert wait_for(page, f"document.body.dataset.state === '{state}'", timeout=20)


def shown(page) -> dict:
    return page.evaluate(
        "Object.fromEntries(['a','b','d'].map(k => [k, {text: "
        "document.getElementById('out-' + k).textContent, value: "
        "Number(document.getElementById('out-' + k).dataset.value)}]))"
    )


def page_fruits(page) -> dict:
    return {
        f: [float(page.evaluate(f"document.getElementById('in-{f}-{ax}').value")) for ax in "xyz"]
        for f in FRUIT_NAMES
    }


def check_abd(page, fruits) -> None:
    ref = design_arm(fruits)
    got = shown(page)
    for k in "abd":
        assert got[k]["value"] == pytest.approx(getattr(ref, k), abs=1e-12)
        assert got[k]["text"] == f"{getattr(ref, k):.3f}"


def check_clean(page, base: str) -> None:
    """No console error, failed request or request leaving 127.0.0.1 (``base``) so far."""
    assert page.guard.foreign == [], f"requests leaving 127.0.0.1: {page.guard.foreign}"
    page.guard.check()


def set_file(page, input_id: str, path: Path) -> None:
    page.set_input_files(f"#{input_id}", str(path))


def test_typing_a_coordinate_redesigns_the_arm(app, page):
    check_abd(page, load_fruits("peach").as_dict())
    torque = page.evaluate("document.getElementById('plot-torques').innerHTML")
    angles = page.evaluate("document.getElementById('plot-angles').innerHTML")
    t0 = time.monotonic()
    type_into(page, "in-front-x", "0.75")
    latency = time.monotonic() - t0
    fruits = page_fruits(page)
    assert fruits["front"][0] == 0.75
    check_abd(page, fruits)
    assert page.evaluate("document.getElementById('plot-torques').innerHTML") != torque
    assert page.evaluate("document.getElementById('plot-angles').innerHTML") != angles
    assert page.evaluate("document.querySelectorAll('#plot-torques path').length") == 3
    assert page.evaluate("document.querySelectorAll('#motors tr').length") == 4
    assert latency < 2.0  # with the 150 ms debounce and polling; benchmarks/app.py times it
    type_into(page, "in-highest-z", "2.4")
    check_abd(page, page_fruits(page))
    check_clean(page, app)


@pytest.mark.parametrize(
    "field, text, message",
    [
        ("in-lowest-z", "abc", "lowest.z: 'abc' is not a number"),
        ("in-lowest-z", "NaN", "lowest.z: must be a finite number"),
        ("in-lowest-z", "3", "lowest fruit z=3 m is above the highest"),
    ],
)
def test_invalid_entry_shows_its_message_and_keeps_the_design(app, page, field, text, message):
    type_into(page, "in-lowest-z", "0.356")
    before = shown(page)
    torque = page.evaluate("document.getElementById('plot-torques').innerHTML")
    type_into(page, field, text, state="invalid")
    assert message in page.evaluate("document.getElementById('err-lowest').textContent")
    assert page.evaluate(f"document.getElementById('{field}').classList.contains('bad')")
    assert shown(page) == before
    assert page.evaluate("document.getElementById('plot-torques').innerHTML") == torque
    type_into(page, field, "0.356")
    assert page.evaluate("document.getElementById('err-lowest').textContent") == ""
    check_clean(page, app)


def test_uploads_and_downloads(app, page):
    set_file(page, "upload", data_path("trees", "citrus.yaml"))
    assert wait_for(
        page,
        "document.getElementById('in-highest-z').value == '2.642' && "
        "document.body.dataset.state === 'ok'",
        timeout=20,
    )
    page.wait_for_timeout(1000)
    check_abd(page, load_fruits("citrus").as_dict())
    result = json.loads(page.evaluate("JSON.stringify(last.result)"))
    assert result["a"] == pytest.approx(design_arm(load_fruits("citrus")).a)
    report = page.evaluate(
        "post('/api/report', {fruits: last.result.fruits, rule: 'thesis'}).then(r => r.text())"
    )
    assert "<h1>Fruit picking arm</h1>" in report
    orchard = data_path("orchards", "sample.csv")
    set_file(page, "orchard", orchard)
    page.evaluate("document.getElementById('orchard-run').click()")
    got = wait_for(page, "document.getElementById('orchard-out').dataset.result", timeout=60)
    ref = design_orchard(read_orchard(orchard), cover=0.9)
    assert json.loads(got) == pytest.approx({"average": ref.average.a, "cover": ref.cover.a})
    check_clean(page, app)
