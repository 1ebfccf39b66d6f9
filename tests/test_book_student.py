"""The student edition (``make book-student``, tools/build_student.py): the same book with every
solution removed. Built here from the committed notebook outputs (no execution, a few seconds),
then every exercise of every chapter must be in its HTML and no solution may be: no solution
admonition, no solution title and no line of a solution's code.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import build_student  # noqa: E402

STUDENT = ROOT / "_build" / "student" / "html"
CHAPTERS = sorted((ROOT / "book").glob("ch*.ipynb"))
LABEL = re.compile(r"^```\{exercise\}.*\n:label: (\S+)", re.M)


def _exercises(path):
    """(labels of the exercises, distinctive code lines of the solutions) of one notebook."""
    nb = nbformat.read(path, as_version=4)
    labels = [m for c in nb.cells if c.cell_type == "markdown" for m in LABEL.findall(c.source)]
    lines, inside = [], False
    for c in nb.cells:
        if c.cell_type == "markdown" and c.source.lstrip().startswith("```{solution-start}"):
            inside = True
        elif c.cell_type == "markdown" and c.source.lstrip().startswith("```{solution-end}"):
            inside = False
        elif inside and c.cell_type == "code":
            lines += [
                ln.strip() for ln in c.source.splitlines() if ln.strip().startswith("assert ")
            ]
    return labels, lines


@pytest.fixture(scope="module")
def student():
    subprocess.run(
        [sys.executable, str(ROOT / "tools" / "build_student.py")],
        check=True,
        cwd=ROOT,
        timeout=900,
    )
    assert (STUDENT / "book" / "intro.html").is_file()
    return STUDENT


def test_strip_solutions_removes_gated_cells_only():
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_markdown_cell("```{exercise} E\n:label: ex-a\n\nDo it.\n```"),
            nbformat.v4.new_markdown_cell("```{solution-start} ex-a\n:class: dropdown\n```\nHow."),
            nbformat.v4.new_code_cell("assert 1 + 1 == 2"),
            nbformat.v4.new_markdown_cell("```{solution-end}\n```"),
            nbformat.v4.new_markdown_cell("Text after."),
        ]
    )
    assert build_student.strip_solutions(nb) == 3
    assert [c.source[:14] for c in nb.cells] == ["```{exercise} ", "Text after."]


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_student_page_has_every_exercise_and_no_solution(student, path):
    labels, asserts = _exercises(path)
    html = (student / "book" / (path.stem + ".html")).read_text(encoding="utf-8")
    for label in labels:
        assert f'id="{label}"' in html, f"exercise {label} missing from the student {path.stem}"
    assert html.count('class="exercise admonition"') == len(labels)
    assert 'class="solution' not in html and "Solution to" not in html
    text = re.sub(r"<[^>]+>", "", html).replace("&quot;", '"').replace("&#39;", "'")
    leaked = [ln for ln in asserts if ln in text]
    assert leaked == [], f"solution code in the student {path.stem}: {leaked}"


def test_student_downloads_hold_no_solution(student):
    for path in CHAPTERS:
        nb = (student / "_sources" / "book" / path.name).read_text(encoding="utf-8")
        assert "solution-start" not in nb and "solution-end" not in nb, path.name


def test_full_edition_keeps_the_solutions():
    """The check above must not pass just because the chapters have no solutions."""
    for path in sorted((ROOT / "book").glob("ch[2-5]_exercises.ipynb")):
        labels, asserts = _exercises(path)
        assert len(labels) >= 5 and len(asserts) >= len(labels), path.name
    assert len(list((ROOT / "book").glob("ch[2-5]_exercises.ipynb"))) == 4
