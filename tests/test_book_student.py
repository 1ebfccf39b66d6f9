"""The student edition (``make book-student``, tools/build_student.py): the book that gives no
answer away. Built here from the committed notebook outputs (no execution), then every exercise
must be in its HTML and no solution may be: no solution admonition, no solution title, no line of
a solution's code, no number that a reference answer prints, anywhere in the HTML or the
downloadable notebooks; the exercise pages' downloads are the blank assignment notebooks.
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
import build_assignments  # noqa: E402
import build_student  # noqa: E402

STUDENT = ROOT / "_build" / "student" / "html"
CHAPTERS = sorted((ROOT / "book").glob("ch*.ipynb"))
LABEL = re.compile(r"^```\{exercise\}.*\n:label: (\S+)", re.MULTILINE)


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
        assert "# test (" not in nb and "# answer " not in nb, path.name


def test_full_edition_keeps_the_solutions():
    """The check above must not pass just because the chapters have no solutions."""
    for path in sorted((ROOT / "book").glob("ch[2-5]_exercises.ipynb")):
        labels, asserts = _exercises(path)
        assert len(labels) >= 5 and len(asserts) >= len(labels), path.name
    assert len(list((ROOT / "book").glob("ch[2-5]_exercises.ipynb"))) == 4


#: numbers of ~3 or more significant digits, as the answer cells print them
NUMBER = re.compile(r"(?<![\w.])-?\d+\.\d{2,}(?!\w)|(?<![\w.])-?\d{3,}(?:\.\d+)?(?![\w.])")
#: printed numbers of an answer that are the book's inputs, not the answer (and why)
GIVEN = {"ex-ch3-zero": {"0.4318"}}  # d4 of Table 3-1: p0 = (a2 + a3, -d2, d4)


def _answer_numbers():
    """{label: the numbers its reference answer prints} over every exercise page."""
    out = {}
    for path in sorted((ROOT / "book").glob("ch[2-6]_exercises.ipynb")):
        cells = nbformat.read(path, as_version=4).cells
        for ex in build_assignments.parse_page(path).exercises:
            if not ex.answer:
                continue
            cell = next(c for c in cells if c.cell_type == "code" and c.source == ex.answer)
            text = "".join(
                o.get("text", "") + "".join(o.get("data", {}).get("text/plain", ""))
                for o in cell.outputs
            )
            given = ex.body + ex.answer
            out[ex.label] = {
                n for n in NUMBER.findall(text) if n.lstrip("-") not in given
            } - GIVEN.get(ex.label, set())
    return out


def _student_texts(student):
    """Every page's visible text and every downloadable notebook of the student edition."""
    texts = {}
    for page in sorted(student.rglob("*.html")):
        html = page.read_text(encoding="utf-8", errors="replace")
        html = re.sub(r"<(script|style)\b.*?</\1>", "", html, flags=re.DOTALL)
        texts[str(page.relative_to(student))] = re.sub(r"<[^>]+>", " ", html)
    for nb in sorted((student / "_sources").rglob("*.ipynb")):
        texts[str(nb.relative_to(student))] = nb.read_text(encoding="utf-8")
    for nb in sorted((student / "_downloads").rglob("*.ipynb")):
        texts[str(nb.relative_to(student))] = nb.read_text(encoding="utf-8")
    return texts


def test_no_answer_is_given_away(student):
    answers = _answer_numbers()
    assert sum(len(v) for v in answers.values()) > 40  # the check has something to find
    texts = _student_texts(student)
    leaks = [
        (label, n, where)
        for label, nums in answers.items()
        for n in nums
        for where, text in texts.items()
        if re.search(r"(?<![\d.])" + re.escape(n) + r"(?!\d)", text)
    ]
    assert leaks == [], f"answers in the student edition: {leaks[:20]}"


def test_the_answers_the_issue_names_are_gone(student):
    """ch3's joint-limit flags, ch4's 2.3 kg m^2, ch6's speed-ups, the citrus a, b, d of the
    reproduction report, ch2's 2w2; and no word of collapsed solutions."""
    page = {p: (student / "book" / f"{p}.html").read_text(encoding="utf-8") for p in (
        "ch2_background", "ch3_kinematics", "ch4_dynamics", "ch6_summary", "reproduction_report",
        "teachers", "ch4_exercises")}  # fmt: skip
    assert "within the joint limits: [" not in page["ch3_kinematics"]
    assert "2.3</span> kg" not in page["ch4_dynamics"] and "approx 2.3" not in page["ch4_dynamics"]
    assert "2.325" not in page["ch4_dynamics"]
    assert "ex-ch5-speed" in page["ch6_summary"] and "1.79" not in page["ch6_summary"]
    assert "ch5.citrus.a" not in page["reproduction_report"]
    assert r"{}^2\omega_2 &amp;=" not in page["ch2_background"]
    assert r"{}^2\omega_2 &=" not in page["ch2_background"]
    for text in _student_texts(student).values():
        assert "solutions are collapsed" not in text.lower()
    assert (
        "sample exam" not in page["teachers"].lower() or "instructor edition" in page["teachers"]
    )
    assert "Download the assignment" in page["ch4_exercises"]


def test_downloads_are_the_blank_assignments(student):
    for ch in ("ch2", "ch3", "ch4", "ch5", "ch6"):
        nb = nbformat.read(student / "_sources" / "book" / f"{ch}_exercises.ipynb", as_version=4)
        text = "\n".join(c.source for c in nb.cells)
        assert "otter.Notebook" in text and "solution-start" not in text, ch
        if ch != "ch6":
            assert "# your answer here" in text and "= ..." in text, ch
        assert list((student / "_downloads").rglob(f"{ch}.ipynb")), ch
