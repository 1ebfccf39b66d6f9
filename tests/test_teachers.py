"""The teacher page (book/teachers.md) says only what is true of the book: every section a week
asks to read exists in its page, the assignments' points and the problem bank's counts are the
exercise pages', every chapter has its learning goals, and the sample exam's numbers hold."""

from __future__ import annotations

import math
import re
import sys
from collections import Counter
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import build_assignments  # noqa: E402

PAGE = (ROOT / "book" / "teachers.md").read_text()
LINK = re.compile(r"\]\((\w+)\.(ipynb|md)\)((?::\s*(?:\*[^*]+\*(?:,\s*)?)+)?)")


def _section(name: str) -> str:
    return PAGE[PAGE.index(f"## {name}") :].split("\n## ", 1)[0]


def _headings(stem: str) -> set[str]:
    path = ROOT / "book" / f"{stem}.ipynb"
    if not path.is_file():
        text = (ROOT / "book" / f"{stem}.md").read_text()
        return {ln.lstrip("#").strip() for ln in text.splitlines() if ln.startswith("#")}
    cells = nbformat.read(path, as_version=4).cells
    return {
        ln.lstrip("#").strip()
        for c in cells
        if c.cell_type == "markdown"
        for ln in c.source.splitlines()
        if re.match(r"^#{1,3} ", ln)
    }


def _weeks():
    rows = [r for r in _section("The module, week by week").splitlines() if re.match(r"\| \d ", r)]
    assert len(rows) in (5, 6), rows
    return rows


@pytest.mark.parametrize("row", _weeks(), ids=lambda r: "week " + r.split("|")[1].strip())
def test_each_week_reads_sections_that_exist(row):
    cells = [c.strip() for c in row.split("|")[1:-1]]
    links = LINK.findall(cells[2])
    assert links, cells[2]
    for stem, _, sections in links:
        for name in re.findall(r"\*([^*]+)\*", sections):
            assert name in _headings(stem), f"{stem} has no section {name!r}"


def _bank():
    pages = {}
    for ch in ("ch2", "ch3", "ch4", "ch5", "ch6"):
        page = build_assignments.parse_page(ROOT / "book" / f"{ch}_exercises.ipynb")
        pages[ch] = page.exercises
    return pages


def test_points_and_counts_are_the_exercise_pages():
    bank = _bank()
    weeks = "\n".join(_weeks())
    for ch in ("ch2", "ch3", "ch4"):
        points = sum(ex.points for ex in bank[ch])
        assert f"`{ch}` ({points:g})" in weeks, ch
    auto = sum(ex.points for ex in bank["ch5"] if ex.answer)
    manual = sum(ex.points for ex in bank["ch5"] if not ex.answer)
    assert f"`ch5` ({auto:g} autograded + {manual:g} by hand)" in weeks
    assert all(ex.points == 20 for ex in bank["ch6"]) and "`ch6` (20 by hand)" in weeks
    table = _section("The problem bank")
    for ch, exercises in bank.items():
        stars = Counter(ex.stars for ex in exercises)
        row = next(r for r in table.splitlines() if f"]({ch}_exercises.ipynb)" in r)
        cells = [c.strip() for c in row.split("|")[1:-1]]
        assert [int(c) for c in cells[1:4]] == [stars[1], stars[2], stars[3]], ch
        if ch != "ch6":
            assert float(cells[4]) == sum(ex.points for ex in exercises), ch
            assert len(exercises) in (10, 11)  # "10 or 11 exercises"


def test_every_chapter_has_its_learning_goals():
    assert "Learning goals" in (ROOT / "book" / "intro.md").read_text()
    for stem in (
        "ch2_background",
        "ch3_kinematics",
        "ch4_dynamics",
        "ch5_designer",
        "ch6_summary",
    ):
        cells = nbformat.read(ROOT / "book" / f"{stem}.ipynb", as_version=4).cells
        md = [c.source for c in cells if c.cell_type == "markdown"]
        assert any("Learning goals" in s for s in md[:3]), stem


def test_the_graduate_problems_named_are_graduate():
    stars = {ex.label: ex.stars for exs in _bank().values() for ex in exs}
    named = re.findall(r"\{ref\}`(ex-[\w-]+)`", _section("The problem bank"))
    assert named and all(stars[label] == 3 for label in named), named


def test_sample_exam_answers():
    import sympy as sp

    import fruitarm as fa
    from fruitarm import symbolic as sy

    exam = _section("A sample exam (two hours)")
    tau2 = 1.5 * 9.81 * 0.4 * math.cos(math.radians(30))
    assert f"{tau2:.2f}" in exam
    puma = fa.puma560()
    assert abs(200e-6 * 53.7063**2 - puma.armature[2]) < 1e-4
    assert f"{puma.armature[2]:.3f}" in exam and "-53.7063" in exam
    G = sy.designer_arm_dynamics()[3]
    L = sy.length_symbol()
    pose = {s: 0.3 for s in G[1].free_symbols if s != L} | {L: 1.7}
    ratio = G[1].subs(L, 1.2 * L).subs(pose) / G[1].subs(pose)
    assert abs(float(ratio) - 1.44) < 1e-9 and "1.44" in exam
    A1 = sy.link_transform(sp.Symbol("theta"), 0, 0, sp.pi / 2)
    assert A1[:3, 2].subs(sp.Symbol("theta"), 0) == sp.Matrix([0, -1, 0])
