"""The whole-book PDF (``make pdf``, tools/build_pdf.py): one single-page HTML build printed by the
headless system Chromium. Built once here (about 40 s), then read with poppler's ``pdftotext``,
``pdfimages`` and ``pdfinfo`` (``make pdf`` installs Debian's poppler-utils when missing):

- every page of ``_toc.yml`` is in it, in order, by its title;
- no raw TeX is left (MathJax typeset every equation before printing);
- it embeds at least as many images as the book has figures, and the captions keep the HTML's
  numbers ("Figure 3-5.", "Table 5-1.");
- the front page links it (``_downloads/fruitarm.pdf`` of the HTML build).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import build_pdf  # noqa: E402

from browser import chromium_or_skip, toc_pages  # noqa: E402

POPPLER = ("pdftotext", "pdfimages", "pdfinfo")


def _toc_files() -> list[Path]:
    """The source file (.ipynb or .md) of every page of the book, in order."""
    out = []
    for f in toc_pages():
        p = ROOT / f
        out.append(next(p.with_suffix(s) for s in (".ipynb", ".md") if p.with_suffix(s).exists()))
    return out


def _title(path: Path) -> str:
    """The page's first heading (its title in the book)."""
    if path.suffix == ".ipynb":
        text = "\n".join(
            "".join(c["source"])
            for c in json.loads(path.read_text())["cells"]
            if c["cell_type"] == "markdown"
        )
    else:
        text = path.read_text()
    return re.search(r"^# (.+)$", text, re.MULTILINE).group(1).strip()


def _figures(path: Path) -> int:
    """Figures of a page: notebook cells captioned as figures, Markdown figure directives."""
    if path.suffix == ".md":
        return len(re.findall(r"^[`:]{3,}\{figure\}", path.read_text(), re.MULTILINE))
    nb = json.loads(path.read_text())
    cells = [c for c in nb["cells"] if "figure" in c.get("metadata", {}).get("mystnb", {})]
    md = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    return len(cells) + len(re.findall(r"^[`:]{3,}\{figure\}", md, re.MULTILINE))


@pytest.fixture(scope="module")
def pdf(tmp_path_factory) -> Path:
    chromium_or_skip(strict=True)
    missing = [t for t in POPPLER if not shutil.which(t)]
    if missing:
        pytest.skip(f"poppler-utils missing ({missing}): `make pdf` installs it when run as root")
    # In its own process: Playwright's sync API refuses to run inside the asyncio loop that
    # pytest-playwright's fixtures leave running in this one (when other browser tests ran first).
    out = tmp_path_factory.mktemp("pdf") / "fruitarm.pdf"
    tool = Path(build_pdf.__file__)
    subprocess.run([sys.executable, str(tool), str(out)], check=True, cwd=tool.parent.parent)
    return out


@pytest.fixture(scope="module")
def text(pdf) -> str:
    out = subprocess.run(["pdftotext", str(pdf), "-"], check=True, capture_output=True)
    # Sphinx prints typographic quotes (smartquotes): compare with the sources' ASCII ones
    text = out.stdout.decode().replace("\u2019", "'").replace("\u2018", "'")
    return re.sub(r"\s+", " ", text)


def _opening(path: Path) -> str:
    """The page's title and the first plain words after it, as pdftotext prints them."""
    title = _title(path)
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text())["cells"]
        text = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    else:
        text = path.read_text()
    after = text.split("# " + title, 1)[1].strip().split("\n\n")[0]
    words = re.match(r"[\w ,.'-]*", " ".join(after.split())).group(0).split()[:4]
    return " ".join([title, *words])


def test_every_page_of_the_book_is_in_the_pdf_in_order(pdf, text):
    files = _toc_files()
    # the root page's title is the book's (the PDF's first line), not a heading of its own
    openings = [_opening(files[0]).removeprefix(_title(files[0])).strip()]
    openings += [_opening(p) for p in files[1:]]
    assert len(openings) >= 10
    at = 0
    for o in openings:
        found = text.find(o, at)
        assert found >= 0, f"{o!r} is not in the PDF after position {at}"
        at = found + len(o)
    assert build_pdf.page_count(pdf) > 50


def test_no_raw_tex_is_left(text):
    raw = [s for s in (r"\frac", r"\begin", "$$", r"\(", r"\[", r"\mathrm") if s in text]
    assert raw == [], f"raw TeX in the PDF: {raw}"


def test_figures_are_embedded_and_numbered_as_in_the_html(pdf, text):
    listing = subprocess.run(
        ["pdfimages", "-list", str(pdf)], check=True, capture_output=True, text=True
    ).stdout.splitlines()[2:]
    figures = sum(_figures(p) for p in _toc_files())
    assert figures >= 25
    assert len(listing) >= figures, f"{len(listing)} images for {figures} figures"
    for caption in ("Figure 3-5.", "Figure 4-3.", "Figure B-2.", "Table 3-1.", "Table 5-1."):
        assert caption in text, caption


def test_the_front_page_links_the_pdf():
    intro = (ROOT / "book" / "intro.md").read_text()
    assert "../_downloads/fruitarm.pdf" in intro
    assert build_pdf.DOWNLOAD.relative_to(ROOT / "_build" / "html").as_posix() == (
        "_downloads/fruitarm.pdf"
    )
