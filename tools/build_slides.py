"""Build the lecture slides, one reveal.js deck per chapter, into ``_build/slides``:
``python tools/build_slides.py`` (``make slides`` builds them and serves them on 127.0.0.1).

A deck is made of the chapter notebook's cells tagged ``slide``, not a second copy of the
content: a Markdown cell becomes a slide (MyST roles and admonitions made plain), a code cell its
stored outputs (figures, tables, text) with the figure's caption. reveal.js comes from npm
(``make slides`` installs the pinned version into .venv/revealjs), MathJax is the book's local
copy: the decks load nothing from the network.
"""

from __future__ import annotations

import html
import re
import shutil
import sys
from pathlib import Path

import nbformat
from markdown_it import MarkdownIt

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
OUT = ROOT / "_build" / "slides"
REVEAL = ROOT / ".venv" / "revealjs" / "node_modules" / "reveal.js" / "dist"
MATHJAX = ROOT / ".venv" / "mathjax" / "extra" / "_mathjax"
TAG = "slide"
MATH = re.compile(r"\$\$.+?\$\$|\$[^$\n]+?\$", re.DOTALL)
ADMONITION = re.compile(r"```\{admonition\}\s*(.*?)\n(?::[^\n]*\n)*\n?(.*?)```", re.DOTALL)

sys.path.insert(0, str(ROOT / "tools"))
from build_assignments import plain_markdown  # noqa: E402

TEMPLATE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="reveal/reveal.css">
<link rel="stylesheet" href="reveal/theme/white.css">
<style>
.reveal img {{ max-height: 62vh; }}
.reveal table {{ font-size: 0.45em; }}
.reveal pre.out {{ font-size: 0.4em; box-shadow: none; }}
.reveal .caption {{ font-size: 0.45em; color: #555; }}
.reveal section {{ font-size: 0.8em; }}
.reveal .latex {{ font-size: 0.5em; }}
</style>
<script>window.MathJax = {{tex: {{inlineMath: [["$", "$"]], displayMath: [["$$", "$$"]]}},
  startup: {{typeset: false}}}};</script>
<script src="_mathjax/tex-chtml.js"></script>
</head><body>
<div class="reveal"><div class="slides">
{slides}
</div></div>
<script src="reveal/reveal.js"></script>
<script>
Reveal.initialize({{hash: true, slideNumber: true}}).then(function () {{
  if (window.MathJax && MathJax.typesetPromise) {{ MathJax.typesetPromise(); }}
}});
</script>
</body></html>
"""


def markdown_html(source: str) -> str:
    """A Markdown cell as slide HTML: math kept for MathJax, MyST made plain."""
    source = ADMONITION.sub(lambda m: f"### {m[1]}\n\n{m[2]}", source)
    source = re.sub(r"^\(([\w-]+)\)=\s*$", "", plain_markdown(source), flags=re.MULTILINE)
    maths: list[str] = []

    def keep(m: re.Match) -> str:
        maths.append(m[0])
        return f"MATH{len(maths) - 1}END"

    text = MarkdownIt("commonmark").enable("table").render(MATH.sub(keep, source))
    return re.sub(r"MATH(\d+)END", lambda m: html.escape(maths[int(m[1])], quote=False), text)


def output_html(cell) -> str:
    """A code cell's stored outputs (not its code) as slide HTML."""
    parts = []
    for o in cell.get("outputs", []):
        data = o.get("data", {})
        if "image/png" in data:
            png = "".join(data["image/png"]).replace("\n", "")
            parts.append(f'<img alt="figure" src="data:image/png;base64,{png}">')
        elif "text/html" in data:
            parts.append("".join(data["text/html"]))
        elif "text/latex" in data:
            latex = html.escape("".join(data["text/latex"]), quote=False)
            parts.append(f'<div class="latex">{latex}</div>')
        elif o.get("output_type") == "stream" or "text/plain" in data:
            text = o.get("text") or "".join(data.get("text/plain", ""))
            if text.strip() and not text.startswith("<Figure"):
                parts.append(f'<pre class="out">{html.escape(text)}</pre>')
    caption = cell.get("metadata", {}).get("mystnb", {}).get("figure", {}).get("caption")
    if caption:
        parts.append(f'<p class="caption">{html.escape(caption)}</p>')
    return "\n".join(parts)


def deck(path: Path) -> tuple[str, int] | None:
    """The HTML of a notebook's deck and its number of slides, or None if nothing is tagged."""
    cells = nbformat.read(path, as_version=4).cells
    tagged = [c for c in cells if TAG in c.get("metadata", {}).get("tags", [])]
    if not tagged:
        return None
    title = next(
        (c.source.splitlines()[0].lstrip("# ") for c in cells if c.source.startswith("# ")),
        path.stem,
    )
    slides = [
        f"<section><h2>{html.escape(title)}</h2><p>fruitarm, after Zhang (2014)</p></section>"
    ]
    for c in tagged:
        body = markdown_html(c.source) if c.cell_type == "markdown" else output_html(c)
        slides.append(f"<section>\n{body}\n</section>")
    return TEMPLATE.format(title=html.escape(title), slides="\n".join(slides)), len(slides)


def build(out: Path = OUT) -> dict[str, int]:
    if not (REVEAL / "reveal.js").is_file():
        raise SystemExit(f"build_slides: reveal.js is missing ({REVEAL}): run make slides")
    if out.exists():
        shutil.rmtree(out)
    (out / "reveal" / "theme").mkdir(parents=True)
    for name in ("reveal.css", "reveal.js"):
        shutil.copy2(REVEAL / name, out / "reveal" / name)
    shutil.copy2(REVEAL / "theme" / "white.css", out / "reveal" / "theme" / "white.css")
    shutil.copytree(REVEAL / "theme" / "fonts", out / "reveal" / "theme" / "fonts")
    shutil.copytree(MATHJAX, out / "_mathjax")
    decks = {}
    for path in sorted(BOOK.glob("ch*.ipynb")):
        made = deck(path)
        if made:
            (out / f"{path.stem}.html").write_text(made[0], encoding="utf-8")
            decks[path.stem] = made[1]
    items = "".join(f'<li><a href="{s}.html">{s}</a> ({n} slides)</li>' for s, n in decks.items())
    (out / "index.html").write_text(
        '<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" '
        f'href="data:,"><title>Slides</title></head><body><h1>Slides</h1><ul>{items}</ul>'
        "</body></html>",
        encoding="utf-8",
    )
    return decks


if __name__ == "__main__":
    for stem, n in build().items():
        print(f"{OUT / stem}.html: {n} slides")
