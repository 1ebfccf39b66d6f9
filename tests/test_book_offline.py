"""The built book (``_build/html``, from ``make book``) loads nothing from a network: no
``<script>`` or ``<link>`` refers to an http(s) or protocol-relative URL, inline scripts name no
remote URL, and MathJax is served from the build itself. Skipped when the book is not built."""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
REMOTE = re.compile(r"^\s*(https?:)?//", re.I)
# namespace identifiers (not requests) that libraries write as URLs
NAMESPACES = ("http://www.w3.org/",)

pytestmark = pytest.mark.skipif(
    not (HTML / "index.html").is_file(), reason="_build/html is not built (run `make book`)"
)


class _Tags(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.refs: list[tuple[str, str, str]] = []
        self.inline: list[str] = []
        self._in_script = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in ("script", "link"):
            for key in ("src", "href"):
                if a.get(key):
                    self.refs.append((tag, key, a[key]))
        self._in_script = tag == "script" and not a.get("src")

    def handle_endtag(self, tag):
        if tag == "script":
            self._in_script = False

    def handle_data(self, data):
        if self._in_script:
            self.inline.append(data)


def _pages():
    """Every HTML page of the build (not the theme's Jinja templates copied into _static)."""
    return sorted(p for p in HTML.rglob("*.html") if "_static" not in p.relative_to(HTML).parts)


def _parse(path: Path) -> _Tags:
    p = _Tags()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def test_the_build_has_pages():
    names = {p.relative_to(HTML).as_posix() for p in _pages()}
    assert {"index.html", "book/intro.html"} <= names


@pytest.mark.parametrize(
    "page", _pages() if HTML.is_dir() else [], ids=lambda p: p.relative_to(HTML).as_posix()
)
def test_no_remote_scripts_or_styles(page):
    tags = _parse(page)
    remote = [(t, k, v) for t, k, v in tags.refs if REMOTE.match(v)]
    assert remote == [], f"{page.relative_to(HTML)} loads from a network: {remote}"
    urls = {u for body in tags.inline for u in re.findall(r"https?://[^\s\"'`<>)]+", body)}
    urls = {u for u in urls if not u.startswith(NAMESPACES)}
    assert urls == set(), f"{page.relative_to(HTML)} has remote URLs in inline scripts: {urls}"


def test_local_references_exist():
    missing = []
    for page in _pages():
        for tag, key, ref in _parse(page).refs:
            if (
                REMOTE.match(ref)
                or ref.startswith(("data:", "#", "mailto:"))
                or tag == "link"
                and key == "href"
                and ref.endswith(".html")
            ):
                continue
            target = (page.parent / ref.split("?")[0].split("#")[0]).resolve()
            if not target.exists():
                missing.append((page.relative_to(HTML).as_posix(), ref))
    assert missing == []


def test_mathjax_is_served_locally():
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    path = config["sphinx"]["config"]["mathjax_path"]
    assert "://" not in path
    assert (HTML / "_mathjax" / "tex-chtml.js").is_file()
    assert any((HTML / "_mathjax" / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    chapters = sorted((HTML / "book").glob("*.html"))
    pages_with_math = [p for p in chapters if 'class="math' in p.read_text(encoding="utf-8")]
    assert pages_with_math, "no chapter has math: the check would be empty"
    for page in pages_with_math:
        srcs = [v for t, k, v in _parse(page).refs if t == "script" and "tex-chtml.js" in v]
        assert srcs and all(not REMOTE.match(s) for s in srcs), page
    assert not list(HTML.glob("_static/**/tex-chtml.js")), "MathJax must stay out of _static"
