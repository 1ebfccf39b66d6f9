"""The whole book as one PDF, offline: ``python tools/build_pdf.py [out.pdf]`` (``make pdf``).

1. ``jupyter-book build --builder singlehtml`` from the committed notebook outputs (no execution,
   like tools/build_html.py) into ``_build/singlehtml``: every page of ``_toc.yml`` in order on
   one HTML page, with the HTML's captions, equation tags and exercise numbers. Not with ``-W``:
   sphinx-exercise cannot resolve a reference to an exercise of another page in a single-page
   build (the teachers' page's exercise links print as their text); ``make book`` checks them;
2. that page served on 127.0.0.1 and printed by the headless system Chromium (Playwright's
   ``page.pdf``) once MathJax has typeset every equation and every image has loaded;
3. the PDF written to ``_build/pdf/fruitarm.pdf`` and copied into the HTML build's downloads
   (``_build/html/_downloads/fruitarm.pdf``, linked from the front page) when that exists.

Chromium, not LaTeX: the PDF is the HTML the reader sees (MathJax's maths, the outputs' tables
and figures), with no TeX Live to install. Prints the page count and the build time.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
SINGLE = ROOT / "_build" / "singlehtml"
OUT = ROOT / "_build" / "pdf" / "fruitarm.pdf"
DOWNLOAD = ROOT / "_build" / "html" / "_downloads" / "fruitarm.pdf"
CHROMIUM = "/usr/bin/chromium"

sys.path.insert(0, str(ROOT / "tests"))
from browser import FLAGS, serve  # noqa: E402 (the tests' flags: nothing leaves 127.0.0.1)

#: Resolves once MathJax (if loaded) has typeset the page and every image has loaded.
_READY = """() => {
  const images = Array.from(document.images).filter(i => !i.complete)
    .map(i => new Promise(r => { i.onload = i.onerror = r; }));
  const maths = window.MathJax && MathJax.startup ? MathJax.startup.promise : Promise.resolve();
  return Promise.all([maths, ...images]).then(() => true);
}"""
_FOOTER = (
    '<div style="font-size: 8px; width: 100%; text-align: center; color: #555;">'
    '<span class="pageNumber"></span> / <span class="totalPages"></span></div>'
)


def build_singlehtml(root: Path = ROOT) -> Path:
    """The one-page HTML build of the book from the committed outputs -> its index.html."""
    config = yaml.safe_load((root / "_config.yml").read_text())
    config.setdefault("execute", {})["execute_notebooks"] = "off"
    config["sphinx"]["config"]["extensions"].append("singlehtml_handlers")  # tools/, on the path
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(root / "tools"), os.environ.get("PYTHONPATH", "")]),
    }
    with tempfile.NamedTemporaryFile("w", suffix=".yml", delete=False, dir=root) as fh:
        yaml.safe_dump(config, fh)
    try:
        jb = Path(sys.executable).parent / "jupyter-book"
        subprocess.run(
            [str(jb), "build", "--builder", "singlehtml", "--keep-going", str(root)]
            + ["--config", fh.name],
            check=True,
            cwd=root,
            env=env,
            stdout=subprocess.DEVNULL,
            timeout=900,
        )
    finally:
        os.unlink(fh.name)
    # the page is written as the root document (book/intro.html) with its links relative to the
    # build's root (_static/, _images/, _mathjax/): it is read from there
    root_doc = yaml.safe_load((root / "_toc.yml").read_text())["root"]
    index = SINGLE / "index.html"
    shutil.copy2((SINGLE / root_doc).with_suffix(".html"), index)
    return index


def print_pdf(html: Path, out: Path) -> None:
    """Print ``html`` (served with its folder on 127.0.0.1) to ``out`` with headless Chromium."""
    from playwright.sync_api import sync_playwright

    out.parent.mkdir(parents=True, exist_ok=True)
    with serve(html.parent) as base, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            page.route(
                "**/*",
                lambda r: r.continue_() if r.request.url.startswith(base) else r.abort(),
            )
            page.goto(f"{base}/{html.name}", wait_until="load", timeout=120_000)
            page.wait_for_function(_READY, timeout=300_000, polling=500)
            page.emulate_media(media="print")
            page.pdf(
                path=str(out),
                format="A4",
                print_background=True,
                margin={"top": "15mm", "bottom": "15mm", "left": "12mm", "right": "12mm"},
                display_header_footer=True,
                header_template="<div></div>",
                footer_template=_FOOTER,
            )
        finally:
            browser.close()


def page_count(pdf: Path) -> int:
    """Pages of ``pdf`` (poppler's pdfinfo)."""
    info = subprocess.run(["pdfinfo", str(pdf)], check=True, capture_output=True, text=True)
    return int(next(ln.split()[-1] for ln in info.stdout.splitlines() if ln.startswith("Pages:")))


def build(out: Path = OUT) -> Path:
    print_pdf(build_singlehtml(), out)
    if DOWNLOAD.parent.parent.is_dir():
        DOWNLOAD.parent.mkdir(exist_ok=True)
        shutil.copy2(out, DOWNLOAD)
    return out


if __name__ == "__main__":
    start = time.monotonic()
    pdf = build(Path(sys.argv[1]) if len(sys.argv) > 1 else OUT)
    pages = page_count(pdf) if shutil.which("pdfinfo") else "?"
    print(f"{pdf}: {pages} pages, built in {time.monotonic() - start:.0f} s")
