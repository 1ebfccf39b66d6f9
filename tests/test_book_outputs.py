"""Every output of the built book is what a reader should see: a picture where there is a
figure, never the text a Python object prints of itself.

Over every page of the full edition (``_build/html``, from ``make html``) and of the student
edition (``_build/student/html``, ``make book-student``), each built here from the committed
notebook outputs when missing:

- no output shows the ``repr`` of a figure or display object (``<Figure size 640x440 with 1
  Axes>``, ``<matplotlib.…>``, ``<IPython.core.display.HTML object>``, ``<… object at 0x…>``):
  that is what a notebook without an inline backend stores instead of the picture;
- no figure has a caption without an image (or an embedded page) above it;
- no output cell is empty.

The notebooks themselves are checked too (their committed outputs), so that the failure names the
cell: a code cell whose only output is such a ``text/plain`` repr is a figure that was not drawn.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from bs4 import BeautifulSoup

ROOT = Path(__file__).resolve().parent.parent
FULL = ROOT / "_build" / "html"
STUDENT = ROOT / "_build" / "student" / "html"
NOTEBOOKS = sorted((ROOT / "book").glob("*.ipynb"))

#: The text an object prints of itself when no richer representation was displayed.
REPR = re.compile(
    r"<(Figure size \d|matplotlib\.|IPython\.|ipywidgets\.|meshcat\.|mpl_toolkits\.|"
    r"[A-Za-z_][\w.]* object at 0x)"
)
#: What may carry a figure's picture.
PICTURE = ("img", "svg", "iframe", "canvas", "object", "video")


def _build(edition: Path) -> None:
    tool = "build_html.py" if edition == FULL else "build_student.py"
    subprocess.run([sys.executable, str(ROOT / "tools" / tool)], check=True, cwd=ROOT, timeout=900)


@pytest.fixture(scope="module", params=["full", "student"])
def edition(request) -> Path:
    """The built HTML of one edition (built from the committed outputs if missing)."""
    html = FULL if request.param == "full" else STUDENT
    if not (html / "book" / "intro.html").is_file():
        _build(html)
    return html


def _pages(html: Path) -> list[Path]:
    return sorted(p for p in (html / "book").glob("*.html"))


def defects(page_html: str) -> list[str]:
    """What a reader would see wrong in one built page: repr text in an output, a figure caption
    without a picture, an empty output cell."""
    soup = BeautifulSoup(page_html, "html.parser")
    found = []
    for out in soup.select("div.cell_output"):
        text = out.get_text(" ", strip=True)
        m = REPR.search(text)
        if m:
            found.append(f"object repr in an output: {text[m.start() : m.start() + 60]!r}")
        if not text and not out.find(PICTURE) and not out.find("table"):
            cell = out.find_parent("div", class_="cell")
            found.append(f"empty output cell: {(cell.get('id') if cell else None)!r}")
    for fig in soup.find_all("figure"):
        caption = fig.find("figcaption")
        if caption and not fig.find(PICTURE):
            found.append(f"figure without a picture: {caption.get_text(' ', strip=True)[:60]!r}")
    return found


def test_defects_are_found():
    """The check itself: each kind of defect in a page is reported."""
    page = (
        '<div class="cell"><div class="cell_output"><pre>&lt;Figure size 640x440 with 1 Axes&gt;'
        "</pre></div></div><figure><figcaption>Figure B-2.</figcaption></figure>"
        '<div class="cell" id="x"><div class="cell_output"> </div></div>'
        '<div class="cell_output"><img src="a.png"></div>'
        '<figure><img src="b.png"><figcaption>Figure 3-4.</figcaption></figure>'
    )
    found = defects(page)
    assert len(found) == 3, found
    assert "<Figure size 6" in found[0] and "'x'" in found[1] and "B-2" in found[2]
    assert defects("<p>Figure sizes: &lt;Figure size 640x440&gt; in prose is fine</p>") == []


def test_every_output_is_shown(edition):
    pages = _pages(edition)
    assert len(pages) >= 6, f"{edition}: only {len(pages)} pages"
    bad = {p.name: d for p in pages if (d := defects(p.read_text(encoding="utf-8")))}
    assert bad == {}, f"{edition.relative_to(ROOT)}: {bad}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_figure_is_stored_as_text(path):
    nb = nbformat.read(path, as_version=4)
    bad = []
    for k, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            plain = data.get("text/plain", "") if len(data) == 1 else ""
            if REPR.search(plain):
                bad.append((k, plain[:60]))
    assert bad == [], f"{path.name}: cells whose figure is stored only as its repr: {bad}"
