"""Build the student edition, the book that gives no answer away, into ``_build/student/html``:
``python tools/build_student.py`` (``make book-student``).

The sources are copied to ``_build/student/src`` and changed there, never in ``book/``:

- every solution is removed from the notebooks (the cells from a ``solution-start`` to its
  ``solution-end``, both included, and any ``{solution}`` cell); sphinx-exercise's
  ``hide_solutions: true`` drops any ``{solution}`` directive left in Markdown pages;
- every cell tagged ``remove-student`` is removed: an output that an exercise asks for (the
  chapters' authors tag it; tests/test_book_student.py finds any answer left);
- the prose that works out an answer (``PROSE``) and the glued values that are answers
  (``ANSWER_GLUE``) point to the exercise instead;
- the teacher page, with the sample exam and its solutions, becomes a stub (``TEACHER_STUB``);
- each exercise page offers the blank assignment notebook (``make assignments``; built without
  running the solutions when missing) as its download, and its download button gives it.

Like tools/build_html.py, it renders the committed outputs (``execute_notebooks: off``).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "_build" / "student"
COPIED = ("_config.yml", "_toc.yml", "references.bib", "_static")
REMOVE_TAG = "remove-student"
ASSIGNMENTS = ROOT / "_build" / "assignments"
#: glued values that answer an exercise: replaced by a pointer to it
ANSWER_GLUE = {"half_j1": "ex-ch5-speed", "half_j2": "ex-ch5-speed"}
#: sentences of the chapters that work out an exercise's answer, and what the student reads instead
PROSE = {
    "beyond_physical.ipynb": [
        ("the citrus's 0.869 m, ", "the citrus's (its arm is {ref}`ex-ch5-citrus`), ")
    ],
    "ch4_dynamics.ipynb": [
        (
            "For joint 2, for example,\n"
            "this is $200\\times10^{-6}\\cdot107.8^2 \\approx 2.3$ kg·m². ",
            "For joint 2 it is the subject of {ref}`ex-ch4-armature`. ",
        )
    ],
}
#: rows of a notebook's tables that hold an exercise's answer, by the id in the row
REMOVE_ROWS = {
    "reproduction_report.ipynb": ("ch5.citrus.",),
    "beyond_physical.ipynb": ("<td>citrus</td><td>0.869</td>", "citrus  0.869"),
}
TEACHER_STUB = """# For teachers

The teaching kit (the module plan, the assignments with their points, the rubrics, a sample
exam and how to grade) is in the instructor edition of this book.
"""
GLUE_ROLE = re.compile(r"\{glue(?::text)?\}`(?P<key>[^`:]+)(?::[^`]*)?`")


def strip_solutions(nb):
    """The notebook without its solution cells (in place); returns the number of cells removed."""
    keep, inside, removed = [], False, 0
    for cell in nb.cells:
        src = cell.source.lstrip() if cell.cell_type == "markdown" else ""
        starts = src.startswith(("```{solution-start}", ":::{solution-start}"))
        ends = src.startswith(("```{solution-end}", ":::{solution-end}"))
        single = src.startswith(("```{solution}", ":::{solution}"))
        if starts:
            inside = True
        if inside or single:
            removed += 1
        else:
            keep.append(cell)
        if ends:
            inside = False
    nb.cells = keep
    return removed


def remove_tagged(nb) -> int:
    """Drop the cells tagged ``remove-student`` (in place); returns how many."""
    before = len(nb.cells)
    nb.cells = [c for c in nb.cells if REMOVE_TAG not in c.get("metadata", {}).get("tags", [])]
    return before - len(nb.cells)


def hide_answers_in_prose(nb, name: str) -> None:
    """The prose of ``PROSE`` and the glued answers of ``ANSWER_GLUE`` point to the exercise."""
    for old, new in PROSE.get(name, []):
        hits = [c for c in nb.cells if c.cell_type == "markdown" and old in c.source]
        if len(hits) != 1:
            raise ValueError(f"{name}: the answer's sentence to hide is gone: {old!r}")
        hits[0].source = hits[0].source.replace(old, new)

    def pointer(m: re.Match) -> str:
        label = ANSWER_GLUE.get(m["key"])
        return f"(see {{ref}}`{label}`)" if label else m[0]

    for c in nb.cells:
        if c.cell_type == "markdown":
            c.source = GLUE_ROLE.sub(pointer, c.source)


def drop_answer_outputs(nb, name: str) -> None:
    """Drop the glued answers' stored values and the table rows of ``REMOVE_ROWS``."""
    ids = REMOVE_ROWS.get(name, ())
    for c in nb.cells:
        if c.cell_type != "code":
            continue
        c.outputs = [
            o
            for o in c.outputs
            if o.get("metadata", {}).get("scrapbook", {}).get("name") not in ANSWER_GLUE
        ]
        for o in c.outputs:
            data = o.get("data", {})
            for i in ids if "text/html" in data else ():
                row = r"<tr\b(?:(?!</tr>).)*" + re.escape(i) + r"(?:(?!</tr>).)*</tr>\s*"
                data["text/html"] = re.sub(row, "", "".join(data["text/html"]), flags=re.DOTALL)
            if ids and "text/plain" in data:
                lines = "".join(data["text/plain"]).splitlines()
                data["text/plain"] = "\n".join(ln for ln in lines if not any(i in ln for i in ids))


def assignment_notebooks(out: Path = ASSIGNMENTS) -> dict[str, Path]:
    """The blank student notebook of each chapter's assignment, built (unchecked) if missing."""
    sys.path.insert(0, str(ROOT / "tools"))
    import build_assignments

    found = {}
    for chapter in build_assignments.CHAPTERS:
        nb = out / chapter / "student" / f"{chapter}.ipynb"
        if not nb.is_file():
            build_assignments.build(chapter, out=out, check=False)
        found[chapter] = nb
    return found


def add_download(nb, chapter: str) -> None:
    nb.cells.insert(
        1,
        nbformat.v4.new_markdown_cell(
            f"Download the assignment: {{download}}`{chapter}.ipynb <assignments/{chapter}.ipynb>`"
            ", the exercises of this page with a blank cell for each answer and the tests that"
            " check their types and shapes (it runs with the `otter-grader` package)."
        ),
    )


def prepare(src: Path = OUT / "src") -> Path:
    if src.exists():
        shutil.rmtree(src)
    src.mkdir(parents=True)
    for name in COPIED:
        p = ROOT / name
        if p.is_dir():
            shutil.copytree(p, src / name)
        elif p.is_file():
            shutil.copy2(p, src / name)
    shutil.copytree(
        ROOT / "book", src / "book", ignore=shutil.ignore_patterns(".ipynb_checkpoints")
    )
    os.symlink(ROOT / ".venv", src / ".venv")
    blanks = assignment_notebooks()
    (src / "book" / "assignments").mkdir()
    for chapter, path in blanks.items():
        shutil.copy2(path, src / "book" / "assignments" / f"{chapter}.ipynb")
    for path in sorted((src / "book").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        strip_solutions(nb)
        remove_tagged(nb)
        hide_answers_in_prose(nb, path.name)
        drop_answer_outputs(nb, path.name)
        chapter = path.name[:3]
        if path.name == f"{chapter}_exercises.ipynb" and chapter in blanks:
            add_download(nb, chapter)
        nbformat.write(nb, path)
    (src / "book" / "teachers.md").write_text(TEACHER_STUB)
    config = yaml.safe_load((src / "_config.yml").read_text())
    config.setdefault("execute", {})["execute_notebooks"] = "off"
    config["title"] = config["title"] + " (student edition)"
    config["sphinx"]["config"]["hide_solutions"] = True
    config.setdefault("exclude_patterns", []).append("book/assignments")
    (src / "_config.yml").write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True))
    return src


def build() -> Path:
    src = prepare()
    jb = Path(sys.executable).parent / "jupyter-book"
    subprocess.run(
        [str(jb), "build", "--all", "-W", "-n", "--keep-going", str(src)],
        check=True,
        cwd=src,
        stdout=subprocess.DEVNULL,
        timeout=900,
    )
    html = OUT / "html"
    if html.exists():
        shutil.rmtree(html)
    shutil.move(str(src / "_build" / "html"), html)
    # the download button of an exercise page gives the blank assignment notebook
    for nb in (src / "book" / "assignments").glob("*.ipynb"):
        target = html / "_sources" / "book" / f"{nb.stem}_exercises.ipynb"
        if target.is_file():
            shutil.copy2(nb, target)
    return html


if __name__ == "__main__":
    print(build())
