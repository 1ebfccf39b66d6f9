"""The built book as a reader gets it, in Chromium (the Playwright fixtures of tests/browser.py):
every page of ``_toc.yml`` at 1280 px ends (at most ``MAX_HEIGHT`` px tall), shows one search box
and display maths at least the size of the body text; at 390 px (a phone) no page scrolls
sideways: what is wider than the column (a long equation, a wide table) scrolls in its own box.

The book is ``_build/html`` from the committed notebook outputs (``make html``; built here when
missing). Each page's height at 1280 px and width at 390 px go to tests/artifacts/book_sizes.log.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from browser import ARTIFACTS, serve, toc_pages

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
#: The tallest a page may be at 1280 px (px): a page that ends.
MAX_HEIGHT = 15_000
SIZES = ARTIFACTS / "book_sizes.log"

#: Waits for MathJax (if the page loads it) to finish typesetting.
_MATHJAX = (
    "() => window.MathJax && MathJax.startup && MathJax.startup.promise"
    " ? MathJax.startup.promise.then(() => true) : true"
)
_SIZES = """() => {
  const d = document.documentElement;
  const visible = e => e.offsetParent !== null && e.getBoundingClientRect().width > 0;
  const search = Array.from(document.querySelectorAll(
    '.search-button-field, .search-button, input[type=search]')).filter(visible).length;
  const p = document.querySelector('article.bd-article p');
  const maths = Array.from(document.querySelectorAll('mjx-container[display="true"]'));
  const small = maths.map(m => parseFloat(getComputedStyle(m).fontSize))
    .filter(s => p && s < parseFloat(getComputedStyle(p).fontSize) - 0.01);
  return {height: d.scrollHeight, width: d.scrollWidth, client: d.clientWidth, search: search,
          body: p ? parseFloat(getComputedStyle(p).fontSize) : null, small: small.length,
          maths: maths.length};
}"""


@pytest.fixture(scope="module")
def book():
    """Base URL of ``_build/html`` served on 127.0.0.1."""
    if not (HTML / "book" / "intro.html").is_file():
        subprocess.run(
            [sys.executable, str(ROOT / "tools" / "build_html.py")],
            check=True,
            cwd=ROOT,
            timeout=900,
        )
    with serve(HTML) as base:
        yield base + "/"


def _open(page, url: str) -> dict:
    page.goto(url)
    page.wait_for_function(_MATHJAX, timeout=30_000)
    return page.evaluate(_SIZES)


def _log(name: str, line: str) -> None:
    ARTIFACTS.mkdir(exist_ok=True)
    with open(SIZES, "a") as fh:
        fh.write(f"{name}\t{line}\n")


@pytest.mark.parametrize("name", toc_pages())
def test_page_ends_with_one_search_box_and_readable_maths(page, book, name):
    s = _open(page, book + name + ".html")
    _log(name, f"1280 px: height {s['height']} px")
    assert s["height"] <= MAX_HEIGHT, f"{name}: {s['height']} px tall"
    assert s["search"] == 1, f"{name}: {s['search']} search boxes at 1280 px"
    assert s["small"] == 0, (
        f"{name}: {s['small']} of {s['maths']} display equations smaller than the text"
    )


@pytest.mark.parametrize("name", toc_pages())
def test_page_does_not_scroll_sideways_on_a_phone(phone_page, book, name):
    s = _open(phone_page, book + name + ".html")
    _log(name, f"390 px: width {s['width']} px (viewport {s['client']} px)")
    assert s["width"] <= s["client"], f"{name}: {s['width']} px wide at 390 px"
    assert s["search"] == 1, f"{name}: {s['search']} search boxes at 390 px"
