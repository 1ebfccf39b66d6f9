"""Assignments and grading (tools/build_assignments.py, tools/grade.py; ``make assignments``,
``make grade``). The exercise pages follow the graded form; a small assignment built from a page
made here is graded, sandboxed, with submissions that are right, blank, wrong in one answer, that
loop forever, run out of memory, try to delete a file outside their folder, are truncated, empty
or missing: each gets its row within the time limit. Chapter 4's real assignment is built once
(``otter assign`` fails unless the reference solution scores full marks).
"""

from __future__ import annotations

import copy
import csv
import shutil
import sys
import time
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import build_assignments  # noqa: E402
import grade  # noqa: E402

PAGES = sorted((ROOT / "book").glob("ch[2-6]_exercises.ipynb"))
needs_bwrap = pytest.mark.skipif(shutil.which("bwrap") is None, reason="bwrap is not installed")


def _page(path: Path) -> Path:
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    cells = [
        md("# 9. Exercises\n\nA small page for the tests."),
        code("import numpy as np"),
        md(
            "```{exercise} A sum\n:label: ex-ch9-sum\n\n**★ · coding**\n\n"
            "Give `s`, 1 + ... + 10.\n```"
        ),
        md("```{solution-start} ex-ch9-sum\n:class: dropdown\n```\nGauss: 55."),
        code("# answer s: int, the sum of 1 to 10\ns = sum(range(1, 11))"),
        code("# test (1 point): the sum\nassert s == 55"),
        md("```{solution-end}\n```"),
        md(
            "```{exercise} A vector\n:label: ex-ch9-vec\n\n**★★ · coding**\n\n"
            "Give `v` = (1, 2, 3) and its norm `n`.\n```"
        ),
        md("```{solution-start} ex-ch9-vec\n:class: dropdown\n```\nThe norm is the root."),
        code(
            "# answer v: array(3,), the vector\n# answer n: float, its norm\n"
            "v = np.arange(1.0, 4.0)\nn = float(np.linalg.norm(v))"
        ),
        code("# test (1 point): the vector\nassert np.allclose(v, [1, 2, 3])"),
        code("# test (2 points): its norm\nassert abs(n - 14**0.5) < 1e-9"),
        md("```{solution-end}\n```"),
    ]
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nbformat.write(nb, path)
    return path


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("assign")
    out = tmp / "assignments"
    build_assignments.build("ch9", _page(tmp / "ch9_exercises.ipynb"), out)
    return out


def test_exercise_pages_follow_the_graded_form():
    assert [p.name[:3] for p in PAGES] == ["ch2", "ch3", "ch4", "ch5", "ch6"]
    for path in PAGES:
        page = build_assignments.parse_page(path)
        for ex in page.exercises:
            assert ex.label.startswith(f"ex-{path.name[:3]}-"), ex.label
            assert ex.points > 0, ex.label
        build_assignments.master_notebook(page, path.name[:3])
        if path.name[:3] != "ch6":
            stars = [ex.stars for ex in page.exercises]
            assert len(stars) >= 10 and stars.count(3) >= 3, (path.name, stars)
            assert {ex.kind for ex in page.exercises} >= {"by hand", "coding"}, path.name
        else:  # the projects: graded by hand with their rubrics
            assert all(not ex.answer and ex.manual_points == 20 for ex in page.exercises)


def test_form_errors_are_named():
    with pytest.raises(ValueError, match="unknown kind"):
        build_assignments.public_test("x", "matrix")


def test_small_assignment_layout(small):
    student = nbformat.read(small / "ch9" / "student" / "ch9.ipynb", as_version=4)
    text = "\n".join(c.source for c in student.cells)
    assert "s = ..." in text and "v = ..." in text and "# your answer here" in text
    assert "sum(range" not in text and "linalg.norm" not in text and "14**0.5" not in text
    assert 'grader.check("sum")' in text
    assert (small / "ch9" / "autograder" / "autograder.zip").is_file()
    qs = grade.questions("ch9", small)
    assert qs == {"sum": 1.0, "vec": 3.0}


@needs_bwrap
def test_grading_gives_every_submission_its_row(small, tmp_path):
    solution = nbformat.read(small / "ch9" / "autograder" / "ch9.ipynb", as_version=4)
    subs = tmp_path / "subs"
    subs.mkdir()
    sentinel = tmp_path / "sentinel.txt"
    sentinel.write_text("keep me")

    def variant(name, cell=None, replace=None):
        nb = copy.deepcopy(solution)
        for c in nb.cells:
            if replace and c.cell_type == "code":
                c.source = c.source.replace(*replace)
        if cell:
            nb.cells.insert(2, nbformat.v4.new_code_cell(cell))
        nbformat.write(nb, subs / f"{name}.ipynb")

    variant("ref")
    shutil.copy(small / "ch9" / "student" / "ch9.ipynb", subs / "blank.ipynb")
    variant("wrong", replace=("s = sum(range(1, 11))", "s = sum(range(1, 10))"))
    variant("loop", "while True:\n    pass")
    variant("memory", "hog = [bytearray(10**8) for _ in range(10**4)]")
    variant(
        "deleter",
        f"import os, shutil\nos.remove({str(sentinel)!r})\n"
        f"open({str(tmp_path / 'escaped.txt')!r}, 'w').write('x')",
    )
    text = (subs / "ref.ipynb").read_text()
    (subs / "truncated.ipynb").write_text(text[: len(text) // 2])
    (subs / "empty.ipynb").write_text("")
    roster = tmp_path / "roster.txt"
    roster.write_text("ref\nabsent\n")
    out = tmp_path / "out"
    start = time.monotonic()
    status = grade.main(
        [
            "ch9",
            str(subs),
            str(out),
            "--assignments",
            str(small),
            "--timeout",
            "60",
            "--memory",
            "1500",
            "--jobs",
            "3",
            "--roster",
            str(roster),
        ]
    )
    elapsed = time.monotonic() - start
    assert status == 0
    with open(out / "grades.csv") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    assert list(next(iter(rows.values()))) == ["student", "sum", "vec", "total"]
    total = {name: float(r["total"]) for name, r in rows.items()}
    assert total["ref"] == 4 and total["blank"] == 0
    assert rows["wrong"]["sum"] == "0" and rows["wrong"]["vec"] == "3"
    for name in ("loop", "truncated", "empty", "absent"):
        assert total[name] == 0, name
    assert total["memory"] == 4 and total["deleter"] == 4  # the failing cell only
    assert sentinel.read_text() == "keep me" and not (tmp_path / "escaped.txt").exists()
    feedback = {p.stem: p.read_text() for p in (out / "feedback").glob("*.md")}
    assert set(feedback) == set(rows)
    assert "timed out after 60 s" in feedback["loop"]
    assert "not valid JSON" in feedback["truncated"] and "empty file" in feedback["empty"]
    assert "no submission" in feedback["absent"]
    assert "not yet: the sum" in feedback["wrong"]
    assert elapsed < 6 * 60, f"{elapsed:.0f} s"  # 6 notebooks run, 3 at a time


def test_bad_arguments_exit_with_one_line(tmp_path, capsys):
    assert grade.main(["nosuch", str(tmp_path), str(tmp_path / "o")]) == 2
    assert grade.main(["ch9", str(tmp_path / "missing"), str(tmp_path / "o"),
                       "--assignments", str(tmp_path)]) == 2  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("grade: ") for line in err)
