"""The built book in a real browser: Debian's headless Chromium driven by Playwright (the
``page`` fixture of tests/browser.py), the book served from 127.0.0.1 by an in-process HTTP server.

Every page of ``_toc.yml`` must load with no console error, no failed or non-local request and no
broken image; no display equation and no code input may be wider than its box at 1280 px (no
horizontal scrolling; every page's rendered height goes to tests/artifacts/fit.log); the chapters
must show the captions with the thesis's figure and table numbers; the meshcat animation pages must
render a WebGL canvas that shows the robot. Screenshots of chapters 3
and 5 (when it exists) and of each animation go to tests/artifacts/ (gitignored).

If ``_build/html`` is missing, the book is built first with notebook execution off, so that it
renders the committed notebook outputs (nbval checks those outputs against fresh execution).
Chromium is installed by ``make browser``; without it the test fails, unless we are not root and
cannot install it, in which case it is skipped with that reason. Every request leaving 127.0.0.1
is blocked by route interception and fails the test, as does a console error.
"""

from __future__ import annotations

import io
import subprocess
import sys
import time
from pathlib import Path

import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from browser import chromium_or_skip, screenshot, serve, toc_pages

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
ARTIFACTS = Path(__file__).resolve().parent / "artifacts"

#: Captions each chapter page must show, with the thesis's numbers (chapters not listed here are
#: only checked for a clean load).
EXPECTED = {
    "book/ch3_kinematics": [
        "Table 3-1.",
        "Figure 3-4.",
        "Figure 3-5.",
        "Figure 3-6.",
        "Figure 3-7.",
        "Figure 3-8.",
        "Figure 3-9.",
        "Figure 3-10.",
    ],
    "book/ch4_dynamics": [
        "Table 4-1.",
        "Table 4-2.",
        "Table 4-3.",
        "Figure 4-1.",
        "Figure 4-2.",
        "Figure 4-3.",
        "Figure 4-4.",
        "Figure 4-5.",
    ],
    "book/ch5_designer": [
        "Table 5-1.",
        "Table 5-2.",
        "Figure 5-6.",
        "Figure 5-9.",
        "Figure 5-11.",
        "Figure 5-13.",
        "Figure 5-15.",
        "Figure B-10.",
    ],
}
#: Pages whose full-page screenshot is kept.
SCREENSHOTS = ("book/ch3_kinematics", "book/ch5_designer")

_CAPTIONS_JS = (
    "Array.from(document.querySelectorAll('figcaption, caption'))"
    ".map(e => e.textContent.replace(/\\s+/g, ' ').trim())"
)
_BROKEN_IMAGES_JS = (
    "Array.from(document.images).filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)"
)
#: Display equations and code (notebook inputs, Markdown code blocks; not printed outputs) wider
#: than their box, i.e. scrolling horizontally, and the rendered height of the page (px).
_OVERFLOW_JS = (
    '(() => { const sel = \'mjx-container[display="true"], div.math, '
    "div.cell_input pre, div.highlight pre';"
    " const bad = Array.from(document.querySelectorAll(sel))"
    ".filter(e => !e.closest('.cell_output') && e.scrollWidth > e.clientWidth + 1)"
    ".map(e => (e.closest('[id]') || {id: '?'}).id + ': ' + e.textContent.slice(0, 60));"
    " return {bad: bad, height: document.documentElement.scrollHeight}; })()"
)
#: Largest rendered height at 1280 px (px). Chapter 5 was 25,000 px before issue 10 put its
#: reproduction evidence into collapsed cells, 16,371 px before that evidence moved to the
#: reproduction report; the cap is half of the former height.
MAX_HEIGHT = {"book/ch5_designer": 15_000}  # issue 17: no page over 15,000 px
#: Rendered heights measured at 1280 px (px), written by the test for the report.
HEIGHTS: dict[str, int] = {}
_CANVAS_JS = (
    "(() => { const c = document.querySelector('canvas'); if (!c) return null;"
    " return {w: c.width, h: c.height,"
    " webgl: !!(c.getContext('webgl2') || c.getContext('webgl'))}; })()"
)


def _build_without_execution() -> None:
    """``tools/build_html.py``: the book from the committed outputs (``make test`` runs it
    first)."""
    subprocess.run(
        [sys.executable, str(ROOT / "tools" / "build_html.py")], check=True, cwd=ROOT, timeout=900
    )


def _wait(page, expression: str, timeout: float = 15.0):
    """Poll a JavaScript expression until it is truthy; its value (the last falsy one after
    ``timeout`` s)."""
    try:
        page.wait_for_function(expression, timeout=timeout * 1000, polling=250)
    except PlaywrightTimeout:
        pass
    return page.evaluate(expression)


def _open(page, url: str, settle: float = 2.0) -> None:
    """Load ``url``, wait for the network to go quiet and ``settle`` s more (MathJax, scripts)."""
    page.goto(url, wait_until="load", timeout=60_000)
    try:
        page.wait_for_load_state("networkidle", timeout=15_000)
    except PlaywrightTimeout:
        pass
    page.wait_for_timeout(settle * 1000)


@pytest.fixture(scope="module")
def site():
    """Base URL of the built book served on 127.0.0.1 (ephemeral port)."""
    chromium_or_skip(strict=True)
    if not (HTML / "index.html").is_file():
        if not (ROOT / ".venv" / "mathjax" / "extra" / "_mathjax" / "tex-chtml.js").is_file():
            pytest.fail(
                "the local MathJax copy is missing: run `make mathjax` (part of `make browser`)"
            )
        _build_without_execution()
    with serve(HTML) as base:
        yield base + "/"


def _check_clean(guard) -> None:
    """No console error, no failed or non-local request (route interception blocks and records
    every request leaving 127.0.0.1)."""
    assert guard.foreign == [], f"requests leaving the local server: {guard.foreign}"
    guard.check()


@pytest.mark.parametrize("page_name", toc_pages())
def test_page_loads_cleanly(site, page, guard, page_name):
    _open(page, site + page_name + ".html")
    _check_clean(guard)
    assert page.evaluate(_BROKEN_IMAGES_JS) == []
    assert page.evaluate("document.title")
    captions = page.evaluate(_CAPTIONS_JS)
    missing = [
        c for c in EXPECTED.get(page_name, []) if not any(x.startswith(c) for x in captions)
    ]
    assert missing == [], f"captions missing on {page_name}: {missing}; found {captions}"
    if page_name in EXPECTED:
        assert _wait(page, "document.querySelectorAll('mjx-container').length") > 0, (
            "MathJax did not render"
        )
    if page_name in EXPECTED or "ch" in page_name:
        _wait(page, "document.querySelectorAll('mjx-container').length || 1")
    fit = page.evaluate(_OVERFLOW_JS)
    HEIGHTS[page_name] = fit["height"]
    ARTIFACTS.mkdir(exist_ok=True)
    with open(ARTIFACTS / "fit.log", "a") as log:
        log.write(f"{page_name}\theight {fit['height']} px\toverflow {len(fit['bad'])}\n")
        log.writelines(f"    {b}\n" for b in fit["bad"])
    assert fit["bad"] == [], f"{page_name}: scrolls horizontally at 1280 px: {fit['bad']}"
    assert fit["height"] <= MAX_HEIGHT.get(page_name, 30_000), (
        f"{page_name}: {fit['height']} px tall"
    )
    if page_name in SCREENSHOTS:
        screenshot(page, ARTIFACTS / (Path(page_name).name + ".png"))
    _check_clean(guard)


def test_index_redirects_to_the_introduction(site, page, guard):
    _open(page, site + "index.html")
    _check_clean(guard)
    assert page.evaluate("location.pathname").endswith("/book/intro.html")


def _animations() -> list[str]:
    folder = ROOT / "book" / "_extra" / "_animations"
    return sorted(p.name for p in folder.glob("*.html"))


@pytest.mark.parametrize("name", _animations())
def test_animation_renders_webgl(site, page, guard, name):
    from PIL import Image

    _open(page, site + "_animations/" + name, settle=1.0)
    canvas = page.evaluate(_CANVAS_JS)
    assert canvas is not None and canvas["webgl"] and canvas["w"] > 100 and canvas["h"] > 100, (
        canvas
    )
    deadline = time.monotonic() + 20
    while True:  # the scene arrives by promises: wait until it is drawn
        png = page.screenshot()
        colours = Image.open(io.BytesIO(png)).convert("RGB").getcolors(1 << 24)
        # the links are orange (0xE69F00 under Lambert shading): red well above blue
        orange = sum(
            n for n, (r, g, b) in colours if r > 120 and r - b > 100 and 0.3 * r < g < 0.9 * r
        )
        if orange > 100 or time.monotonic() > deadline:
            break
        page.wait_for_timeout(500)
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / (Path(name).stem + ".png")).write_bytes(png)
    assert len(colours) > 200, "the canvas looks blank"
    assert orange > 100, f"no robot drawn: {orange} orange pixels"
    _check_clean(guard)
