"""House rules of the book's notebooks (book/*.ipynb), checked statically: notebooks call the
library and show (no def/class/lambda), are committed executed, tag meshcat cells
``nbval-ignore-output``, caption every figure with the thesis's number, and are all in _toc.yml."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import nbformat
import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "book").glob("*.ipynb"))
#: the thesis's numbers ("Figure 3-5") or the book's own, which never reuse one ("Figure B-1")
CAPTION = re.compile(r"^(Figure|Table) ([2-6]|[A-Z])-\d+\b")


def _code_cells(path):
    return [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]


def _python(src: str) -> str:
    return "\n".join(line for line in src.splitlines() if not line.lstrip().startswith(("%", "!")))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_holds_no_logic_of_its_own(path):
    for cell in _code_cells(path):
        for node in ast.walk(ast.parse(_python(cell.source))):
            assert not isinstance(
                node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)
            ), f"{path.name}: define functions in the library, not in the notebook:\n{cell.source}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_committed_executed_in_order(path):
    cells = _code_cells(path)
    counts = [c.execution_count for c in cells]
    assert None not in counts, f"{path.name} has unexecuted cells"
    assert counts == sorted(counts) and len(set(counts)) == len(counts), (
        f"{path.name}: run top to bottom"
    )
    for c in cells:
        assert not [o for o in c.outputs if o.output_type == "error"], f"{path.name}: error output"
        assert "execution" not in c.metadata, f"{path.name}: stored execution timings (strip them)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_meshcat_cells_are_not_compared_by_nbval(path):
    for c in _code_cells(path):
        if re.search(r"\bmc\.(recorder|live_viewer|book_animation)\(", c.source):
            assert "nbval-ignore-output" in c.metadata.get("tags", []), (
                f"{path.name}: tag\n{c.source}"
            )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_figure_output_has_a_numbered_caption(path):
    for c in _code_cells(path):
        if any("image/png" in o.get("data", {}) for o in c.outputs):
            caption = c.metadata.get("mystnb", {}).get("figure", {}).get("caption", "")
            assert CAPTION.match(caption), (
                f"{path.name}: figure without a 'Figure N-M' caption:\n{c.source}"
            )


#: a numbered caption: "Figure 5-9. ..." or "Table 5-1. ..." (not "Figure 5-9, animated: ...")
NUMBERED = re.compile(r"^(Figure|Table) (([2-6]|[A-Z])-\d+)\.")
#: a table or figure caption inside a stored HTML output
HTML_CAPTION = re.compile(r"<(?:caption|figcaption)[^>]*>(.*?)</(?:caption|figcaption)>", re.S)


def _captions(path):
    """The captions of a notebook: figure cells', Markdown figures' and the HTML tables'."""
    for c in nbformat.read(path, as_version=4).cells:
        if c.cell_type == "markdown":
            yield from re.findall(
                r"^```\{figure\}[^\n]*\n(?::[^\n]*\n)*\n?([^\n]+)", c.source, re.M
            )
            continue
        yield c.metadata.get("mystnb", {}).get("figure", {}).get("caption", "")
        for o in c.outputs:
            for m in HTML_CAPTION.findall("".join(o.get("data", {}).get("text/html", ""))):
                yield re.sub(r"<[^>]+>", "", m).strip()


def test_every_number_is_the_caption_of_one_figure_or_table():
    """A thesis (or book) number names one table or figure of the book: the reproduction
    report's copies of Table 5-1 and the like are captioned without the number."""
    seen: dict[str, list[str]] = {}
    for path in NOTEBOOKS:
        for caption in _captions(path):
            m = NUMBERED.match(caption)
            if m:
                seen.setdefault(f"{m.group(1)} {m.group(2)}", []).append(path.name)
    twice = {k: v for k, v in seen.items() if len(v) > 1}
    assert twice == {}, f"numbers captioned more than once: {twice}"
    for number in (
        "Table 5-1",
        "Table 5-2",
        "Figure 5-6",
        "Figure 5-9",
        "Figure 5-11",
        "Figure 5-13",
        "Figure 5-15",
        "Figure B-10",
    ):
        assert seen.get(number) == ["ch5_designer.ipynb"], f"{number}: {seen.get(number)}"


def test_every_notebook_is_in_the_toc():
    toc = (ROOT / "_toc.yml").read_text()
    files = set(re.findall(r"file:\s*(\S+)", toc)) | {yaml.safe_load(toc)["root"]}
    for path in NOTEBOOKS:
        assert f"book/{path.stem}" in files, f"{path.name} is not in _toc.yml"
    for f in files:
        assert any((ROOT / f).with_suffix(s).is_file() for s in (".ipynb", ".md")), (
            f"_toc.yml lists missing {f}"
        )


def test_intro_chapter_map_names_every_page_of_the_toc():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    intro = (ROOT / "book" / "intro.md").read_text()
    chapter_map = intro[intro.index("## How the chapters map to the thesis") :]
    for entry in toc["chapters"]:
        page = Path(entry["file"])
        suffix = ".ipynb" if (ROOT / page).with_suffix(".ipynb").is_file() else ".md"
        assert f"]({page.name}{suffix})" in chapter_map, f"the intro's chapter map omits {page}"
    assert "will be added" not in intro


@pytest.mark.parametrize(
    "path",
    [p for p in NOTEBOOKS if re.match(r"ch[2-5]_", p.name) and "_exercises" not in p.name],
    ids=lambda p: p.name,
)
def test_chapter_teaches(path):
    """Learning goals at the top, a summary, and >= 10 exercises on the chapter's exercise page
    (book/chN_exercises.ipynb, listed right after it in _toc.yml), each with a solution that runs
    in the notebook and asserts its result (the graded form: tests/test_assignments.py)."""
    cells = nbformat.read(path, as_version=4).cells
    md = [c.source for c in cells if c.cell_type == "markdown"]
    assert any("Learning goals" in s for s in md[:3]), f"{path.name}: no learning goals at the top"
    # a chapter split into pages (ch2_background, ch2b_..., ch2c_...): the summary and the link to
    # the exercises close its last page
    for page in _continuations(path):
        md += [
            c.source for c in nbformat.read(page, as_version=4).cells if c.cell_type == "markdown"
        ]
    assert any(s.startswith("## Summary") for s in md), f"{path.name}: no summary"
    exercises = path.with_name(path.name[:4] + "exercises.ipynb")
    toc = [e["file"] for e in yaml.safe_load((ROOT / "_toc.yml").read_text())["chapters"]]
    assert toc[toc.index(f"book/{path.stem}") + 1] == f"book/{exercises.stem}", toc
    assert f"]({exercises.name})" in "\n".join(md), f"{path.name}: no link to {exercises.name}"
    cells = nbformat.read(exercises, as_version=4).cells
    md = [c.source for c in cells if c.cell_type == "markdown"]
    labels = [m for s in md for m in re.findall(r"^```\{exercise\}.*\n:label: (\S+)", s, re.M)]
    assert len(labels) >= 10, f"{path.name}: {len(labels)} exercises"
    for label in labels:
        i = next(
            i
            for i, c in enumerate(cells)
            if c.cell_type == "markdown" and c.source.startswith("```{solution-start} " + label)
        )
        ends = (j for j in range(i, len(cells)) if cells[j].source.startswith("```{solution-end}"))
        j = next(ends)
        code = [c.source for c in cells[i + 1 : j] if c.cell_type == "code"]
        assert code and any("assert " in s for s in code), f"{label}: no asserting solution"


def _continuations(path):
    """The further pages of a chapter split into pages: ``ch2b_*.ipynb``, ``ch2c_*.ipynb`` ..."""
    return sorted(path.parent.glob(f"{path.name[:3]}[b-z]_*.ipynb"))


def test_equations_of_chapter_2_are_labelled_once_and_linked():
    """Each thesis equation tag "(2-N)" (``\\tag{2-N}``; a ``\\text{(2-N)}`` typed into the
    maths counts too) is shown once in the book, in a Markdown display of chapter 2 right under
    its target ``(eq-2-N)=``; the prose of chapters 2 to 4 links every
    "eq. 2-N" that has a target with {ref} (a bare one names an equation the book does not "
    "show)."""
    tags: dict[str, int] = {}
    for path in NOTEBOOKS:
        for c in nbformat.read(path, as_version=4).cells:
            texts = (
                [c.source]
                if c.cell_type == "markdown"
                else ["".join(o.get("data", {}).get("text/latex", "")) for o in c.outputs]
            )
            for t in texts:
                for tag, typed in re.findall(r"\\tag\{(2-\d+)\}|\\text\{\((2-\d+)\)\}", t):
                    tags[tag or typed] = tags.get(tag or typed, 0) + 1
    pages = [ROOT / "book" / "ch2_background.ipynb"]
    pages += _continuations(pages[0])
    ch2 = "\n".join(
        c.source
        for page in pages
        for c in nbformat.read(page, as_version=4).cells
        if c.cell_type == "markdown"
    )
    labels = re.findall(r"^\(eq-(2-\d+)\)=\n\$\$.*\\tag\{\1\} \$\$$", ch2, re.M)
    assert len(labels) == len(set(labels)), "duplicate equation labels"
    assert {n for n, k in tags.items() if k > 1} == set(), f"tags shown more than once: {tags}"
    assert set(tags) == set(labels), f"tags without a label: {set(tags) - set(labels)}"
    assert {"2-2", "2-3", "2-5", "2-6"} <= set(labels)
    for path in [p for p in NOTEBOOKS if re.match(r"ch[2-4][b-z]?_", p.name)]:
        for c in nbformat.read(path, as_version=4).cells:
            if c.cell_type != "markdown":
                continue
            prose = re.sub(r"\{ref\}`[^`]*`|\$\$.*?\$\$|\$[^$]*\$", "", c.source, flags=re.S)
            bare = [n for n in re.findall(r"\b[Ee]qs?\.\s+(2-\d+)", prose) if n in labels]
            assert bare == [], f"{path.name}: eq. {bare} not linked:\n{c.source[:200]}"
