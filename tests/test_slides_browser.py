"""The lecture slides (``make slides``, tools/build_slides.py), in Chromium: each deck, built from
the cells tagged ``slide`` in its chapter notebook, opens with all its slides, typesets its math
with the local MathJax, and logs no console error and loads nothing from the network (the
``page`` fixture of tests/browser.py fails the test otherwise)."""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import build_slides  # noqa: E402

from browser import serve  # noqa: E402

DECKS = [
    p.stem
    for p in sorted((ROOT / "book").glob("ch*.ipynb"))
    if any("slide" in c.metadata.get("tags", []) for c in nbformat.read(p, as_version=4).cells)
]


@pytest.fixture(scope="module")
def slides(tmp_path_factory):
    if not (build_slides.REVEAL / "reveal.js").is_file():
        pytest.skip("reveal.js is not installed (make slides or make test installs it)")
    out = tmp_path_factory.mktemp("slides")
    decks = build_slides.build(out)
    with serve(out) as base:
        yield base, decks


def test_every_lecture_chapter_has_a_deck():
    chapters = ["ch2_background", "ch3_kinematics", "ch4_dynamics", "ch5_designer"]
    assert set(chapters + ["ch6_summary"]) <= set(DECKS), DECKS


@pytest.mark.parametrize("stem", DECKS)
def test_deck_opens_with_its_slides(page, slides, stem):
    base, decks = slides
    tagged = [
        c
        for c in nbformat.read(ROOT / "book" / f"{stem}.ipynb", as_version=4).cells
        if "slide" in c.metadata.get("tags", [])
    ]
    assert decks[stem] == len(tagged) + 1  # a title slide and one per tagged cell
    page.goto(f"{base}/{stem}.html")
    page.wait_for_function("window.Reveal && Reveal.isReady()")
    assert page.evaluate("Reveal.getTotalSlides()") == decks[stem]
    assert (
        page.evaluate("document.querySelectorAll('.reveal .slides > section').length")
        == (decks[stem])
    )
    if any("$" in c.source or "text/latex" in str(c.get("outputs")) for c in tagged):
        page.wait_for_function("document.querySelectorAll('mjx-container').length > 0")
    page.evaluate("Reveal.slide(1)")
    assert page.evaluate("Reveal.getIndices().h") == 1
