"""The built book as a reader gets it, in Chromium (the Playwright fixtures of tests/browser.py):
every page of ``_toc.yml`` at 1280 px ends (at most ``MAX_HEIGHT`` px tall), shows one search box
and display maths at least the size of the body text; at 390 px (a phone) no page scrolls
sideways: what is wider than the column (a long equation, a wide table) scrolls in its own box,
and every tagged display equation keeps its tag ("(2-13)") in view, at the right of the equation at
1280 px and 390 px alike.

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

#: Every display equation MathJax typeset whose TeX carries a tag (``\tag{2-13}``, or the tag
#: typed as text, ``\qquad \text{(2-13)}``): the tag drawn in it (its ``mjx-mtext``, whose
#: characters are the code points of the ``mjx-cXX`` classes), the part of the tag that can be
#: seen without scrolling (its box cut by every scrolling ancestor and the viewport), and the
#: right edge (of what is in view) and the vertical extent of the equation's other glyphs.
_TAGS = r"""() => {
  const text = e => Array.from(e.querySelectorAll('mjx-c')).map(c => {
    const m = c.className.match(/mjx-c([0-9A-F]+)/);
    return m ? String.fromCodePoint(parseInt(m[1], 16)) : ''; }).join('');
  const tex = /\\tag\{([^}]*)\}|\\text\{\((\d+-\d+)\)\}/;
  const seen = e => {  // the horizontal extent of e in view: cut by the viewport and scroll boxes
    const r = e.getBoundingClientRect(), view = document.documentElement.clientWidth;
    let left = Math.max(r.left, 0), right = Math.min(r.right, view);
    for (let a = e.parentElement; a && a !== document.body; a = a.parentElement) {
      if (getComputedStyle(a).overflowX !== 'visible') {
        const c = a.getBoundingClientRect();
        left = Math.max(left, c.left); right = Math.min(right, c.right);
      }
    }
    return [left, right];
  };
  const out = [];
  if (!(window.MathJax && MathJax.startup && MathJax.startup.document)) return out;  // no maths
  for (const item of MathJax.startup.document.math) {
    const m = item.display && tex.exec(item.math);
    if (!m) continue;
    const tag = '(' + (m[1] || m[2]) + ')';
    const root = item.typesetRoot;
    const drawn = root ? Array.from(root.querySelectorAll('mjx-mtext'))
      .filter(t => text(t) === tag) : [];
    const e = {tag: tag, drawn: drawn.length};
    if (drawn.length === 1) {
      const t = drawn[0], r = t.getBoundingClientRect();
      const [left, right] = seen(t);
      const glyphs = Array.from(root.querySelectorAll('mjx-c')).filter(c => !t.contains(c))
        .map(c => [c.getBoundingClientRect(), seen(c)]).filter(([g, v]) => v[1] > v[0]);
      Object.assign(e, {left: r.left, right: r.right, width: r.width, seen: right - left,
        middle: (r.top + r.bottom) / 2, em: parseFloat(getComputedStyle(t).fontSize),
        body: Math.max(...glyphs.map(([g, v]) => v[1])),
        top: Math.min(...glyphs.map(([g, v]) => g.top)),
        bottom: Math.max(...glyphs.map(([g, v]) => g.bottom))});
    }
    out.push(e);
  }
  return out;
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


def _tags(page, url: str) -> tuple[dict, list[dict]]:
    s = _open(page, url)
    return s, page.evaluate(_TAGS)


def _check_tags(name: str, tags: list[dict]) -> None:
    for t in tags:
        where = f"{name}: equation {t['tag']}"
        # drawn 0 times: a MathJax error, e.g. a \\ in the maths makes Sphinx wrap it in split,
        # which allows no \tag (write rows of cases with \cr)
        assert t["drawn"] == 1, f"{where}: tag drawn {t['drawn']} times"
        assert t["seen"] >= t["width"] - 0.5, (
            f"{where}: tag at {t['left']:.0f}-{t['right']:.0f} px, {t['seen']:.0f} of "
            f"{t['width']:.0f} px in view without scrolling"
        )
        assert t["left"] >= t["body"] + 0.5 * t["em"], (
            f"{where}: tag at {t['left']:.0f} px, not right of the equation in view "
            f"(ends {t['body']:.0f})"
        )
        assert t["top"] <= t["middle"] <= t["bottom"], f"{where}: tag not level with the equation"


@pytest.mark.parametrize("name", toc_pages())
def test_equation_tags_right_of_their_equations(page, book, name):
    s, tags = _tags(page, book + name + ".html")
    _log(name, "1280 px tags: " + " ".join(f"{t['tag']} {t.get('left', 0):.0f}" for t in tags))
    _check_tags(name, tags)


@pytest.mark.parametrize("name", toc_pages())
def test_equation_tags_in_view_on_a_phone(phone_page, book, name):
    s, tags = _tags(phone_page, book + name + ".html")
    _log(name, "390 px tags: " + " ".join(f"{t['tag']} {t.get('left', 0):.0f}" for t in tags))
    _check_tags(name, tags)
    assert s["width"] <= s["client"], f"{name}: {s['width']} px wide at 390 px"
