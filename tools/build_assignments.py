"""Build the assignments from the exercise pages: ``python tools/build_assignments.py [ch2 ...]``.

One source: each exercise, its solution and its tests are written once, in the book's exercise
page ``book/chN_exercises.ipynb``. This tool turns a page into an otter-grader master notebook
(``_build/assignments/_master/chN.ipynb``) and runs ``otter assign`` on it, which writes

- ``_build/assignments/chN/student/chN.ipynb``: what a student gets (the exercise text, a blank
  answer cell per exercise, the public tests checking the types and shapes of the answers);
- ``_build/assignments/chN/autograder/``: the solution notebook and the Gradescope-compatible
  ``chN-autograder_*.zip`` with the hidden tests and their points, copied to ``autograder.zip``
  (what ``make grade`` / tools/grade.py runs).

The form of an exercise page (the problem bank's form, tests/test_assignments.py checks it):

- code cells before the first exercise are the setup: they go to the student unchanged;
- an exercise is a sphinx-exercise ``{exercise}`` Markdown cell (``:label: ex-chN-slug``, first
  line of the body ``**★★ · coding**``), then its solution from ``{solution-start}`` to
  ``{solution-end}``: Markdown (the worked answer), one *answer* cell and one or more *test*
  cells;
- the answer cell opens with one line per answer, ``# answer NAME: KIND, what it is`` (continued
  on lines opening with ``#   ``), KIND one of
  ``float``, ``int``, ``bool``, ``str``, ``list``, ``sympy``, ``array(SHAPE)`` (e.g.
  ``array(3,)``): the student's blank cell asks for these names, and the public tests check
  their type (and shape);
- a test cell opens with ``# test (P points): what it checks`` (continued likewise), then
  asserts on the answer variables only (and on the setup's objects). Each is one hidden test
  of the question worth P points, so an exercise with several parts gives partial credit. In
  the book the test cells run against the reference answer: the solutions check themselves;
- an exercise without an answer cell (a design question) is graded by hand: its solution's
  Markdown (or its text) says ``Rubric (P points)`` and otter makes it a manual question; a code
  cell of its solution opening with ``# example`` is a worked example, not graded.
"""

from __future__ import annotations

import ast
import builtins
import json
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
OUT = ROOT / "_build" / "assignments"
CHAPTERS = ("ch2", "ch3", "ch4", "ch5", "ch6")

EXERCISE = re.compile(
    r"^```\{exercise\}\s*(?P<title>.*?)\n:label: (?P<label>ex-ch\d-[\w-]+)\n(?P<body>.*)```\s*$",
    re.DOTALL,
)
HEADER = re.compile(r"^\*\*(?P<stars>★{1,3}) · (?P<kind>[^*]+)\*\*")
KINDS = ("by hand", "derivation (sympy)", "coding", "design question")
ANSWER = re.compile(
    r"^# answer (?P<name>[A-Za-z_]\w*): (?P<kind>array\([^)]*\)|[^,]+), (?P<what>.+)$"
)
TEST = re.compile(r"^# test \((?P<points>\d+(?:\.\d+)?) points?\): (?P<what>.+)$")
RUBRIC = re.compile(r"Rubric \((?P<points>\d+) points\)")


@dataclass
class Exercise:
    label: str
    title: str
    body: str
    stars: int
    kind: str
    solution_md: list[str] = field(default_factory=list)
    answer: str = ""
    answers: list[tuple[str, str, str]] = field(default_factory=list)
    tests: list[tuple[float, str, str]] = field(default_factory=list)
    manual_points: int = 0

    @property
    def name(self) -> str:
        """The otter question name: the label's slug, ``ex-ch3-ne-out`` -> ``ne_out``."""
        return self.label.split("-", 2)[2].replace("-", "_")

    @property
    def points(self) -> float:
        return sum(p for p, _, _ in self.tests) if self.tests else self.manual_points


@dataclass
class Page:
    path: Path
    intro: list[nbformat.NotebookNode]
    setup: list[str]
    exercises: list[Exercise]
    between: dict[int, list[str]]  # Markdown between exercises, by the index of the next one


def _header(label: str, body: str) -> tuple[int, str]:
    m = HEADER.match(body.lstrip())
    if not m or m["kind"].strip() not in KINDS:
        raise ValueError(f"{label}: the body must open with **★★ · kind**, kind in {KINDS}")
    return len(m["stars"]), m["kind"].strip()


def parse_page(path: Path) -> Page:
    """The exercise page split into its setup, its exercises and the Markdown between them."""
    cells = nbformat.read(path, as_version=4).cells
    intro, setup, exercises, between, pending = [], [], [], {}, []
    current, inside = None, False
    for cell in cells:
        src = cell.source
        m = EXERCISE.match(src.strip()) if cell.cell_type == "markdown" else None
        if m:
            stars, kind = _header(m["label"], m["body"])
            body = HEADER.sub("", m["body"].lstrip(), count=1).strip()
            current = Exercise(m["label"], m["title"].strip(), body, stars, kind)
            if pending:
                between[len(exercises)] = pending
                pending = []
            exercises.append(current)
        elif cell.cell_type == "markdown" and src.lstrip().startswith("```{solution-start}"):
            inside = True
            rest = src.split("```", 2)[2].strip()
            if rest:
                current.solution_md.append(rest)
        elif cell.cell_type == "markdown" and src.lstrip().startswith("```{solution-end}"):
            inside = False
        elif inside and cell.cell_type == "markdown":
            current.solution_md.append(src)
        elif inside and cell.cell_type == "code":
            first = src.splitlines()[0] if src.strip() else ""
            if TEST.match(first):
                t, lines = TEST.match(first), src.split("\n")[1:]
                what = t["what"]
                while lines and lines[0].startswith("#   "):
                    what += " " + lines.pop(0)[1:].strip()
                current.tests.append((float(t["points"]), what, "\n".join(lines)))
            elif ANSWER.match(first):
                if current.answer:
                    raise ValueError(f"{current.label}: more than one answer cell")
                current.answer = src
                for line in src.splitlines():
                    a = ANSWER.match(line)
                    if a:
                        current.answers.append((a["name"], a["kind"].strip(), a["what"].strip()))
                    elif line.startswith("#   ") and current.answers:
                        n, k, w = current.answers[-1]
                        current.answers[-1] = (n, k, f"{w} {line[1:].strip()}")
                    else:
                        break
            elif first.startswith("# example"):
                current.solution_md.append(f"```python\n{src}\n```")
            else:
                raise ValueError(
                    f"{current.label}: a solution code cell opens with '# answer NAME: ...' or "
                    f"'# test (P points): ...', not {first!r}"
                )
        elif cell.cell_type == "code" and not exercises:
            setup.append(src)
        elif cell.cell_type == "markdown" and not exercises:
            intro.append(cell)
        elif cell.cell_type == "markdown":
            pending.append(src)
    check_names(setup, exercises)
    for ex in exercises:
        if ex.answer and not ex.tests:
            raise ValueError(f"{ex.label}: an answer cell without a test cell")
        if ex.tests and not ex.answer:
            raise ValueError(f"{ex.label}: test cells without an answer cell")
        if not ex.answer:
            r = RUBRIC.search("\n".join([ex.body, *ex.solution_md]))
            if not r:
                raise ValueError(f"{ex.label}: no answer cell and no 'Rubric (P points)'")
            ex.manual_points = int(r["points"])
    return Page(path, intro, setup, exercises, between)


def _stored(source: str) -> set[str]:
    tree = ast.parse(_python(source))
    names = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)
    }
    return names | {
        a.asname or a.name.split(".")[0]
        for n in ast.walk(tree)
        if isinstance(n, (ast.Import, ast.ImportFrom))
        for a in n.names
    }


def _python(source: str) -> str:
    return "\n".join(ln for ln in source.splitlines() if not ln.lstrip().startswith(("%", "!")))


def check_names(setup: list[str], exercises: list[Exercise]) -> None:
    """What makes a page gradable: each answer cell needs only the setup; each test reads only
    the setup and its exercise's answers; no later cell reassigns an answer (otter runs the
    tests after the whole notebook)."""
    known = set().union(*(_stored(s) for s in setup)) if setup else set()
    later: list[tuple[str, set[str]]] = []
    for ex in exercises:
        if not ex.answer:
            continue
        names = [n for n, _, _ in ex.answers]
        missing = set(_free_names(ex.answer)) - known
        if missing:
            raise ValueError(
                f"{ex.label}: the answer cell needs {sorted(missing)} beyond the setup"
            )
        if set(names) - _stored(ex.answer):
            raise ValueError(
                f"{ex.label}: the answer cell does not assign {set(names) - _stored(ex.answer)}"
            )
        for _, _, src in ex.tests:
            missing = set(_free_names(src)) - known - set(names)
            if missing:
                raise ValueError(f"{ex.label}: a test reads {sorted(missing)}, not an answer")
        later.append(
            (ex.label, _stored(ex.answer) | set().union(*(_stored(t) for _, _, t in ex.tests)))
        )
    for i, ex in enumerate(exercises):
        for name, _, _ in ex.answers:
            for label, stored in later:
                if label != ex.label and name in stored and _order(exercises, label) > i:
                    raise ValueError(f"{ex.label}: answer {name} is reassigned in {label}")
            if name in known:
                raise ValueError(f"{ex.label}: answer {name} shadows a name of the setup")


def _order(exercises: list[Exercise], label: str) -> int:
    return next(i for i, e in enumerate(exercises) if e.label == label)


def plain_markdown(text: str) -> str:
    """MyST roles to what a plain Jupyter notebook shows: ``{ref}`text <label>``` -> text."""
    text = re.sub(r"\{(?:ref|numref|doc)\}`([^`<]+?)\s*<[^>]+>`", r"\1", text)
    text = re.sub(r"\{(?:ref|numref|doc)\}`ex-(ch\d)-([^`]+)`", r"exercise \1-\2", text)
    text = re.sub(r"\{(?:ref|numref|doc)\}`([^`]+)`", r"\1", text)
    text = re.sub(r"\{cite(?:p|t)?\}`([^`]+)`", r"[\1]", text)
    text = re.sub(r"\{glue:text\}`([^`:]+)(:[^`]*)?`", r"\1", text)
    return text


def public_test(name: str, kind: str) -> str:
    """The shape-and-type check a student may run: nothing of the reference answer in it."""
    shape = re.fullmatch(r"array\((.*)\)", kind)
    if shape:
        dims = tuple(int(x) for x in shape[1].replace(" ", "").split(",") if x)
        return (
            f"assert np.shape({name}) == {dims!r}, 'the shape of {name} must be {dims}'\n"
            f"assert np.issubdtype(np.asarray({name}).dtype, np.number), '{name}: numbers'"
        )
    checks = {
        "float": f"isinstance({name}, numbers.Real) and not isinstance({name}, bool)",
        "int": f"isinstance({name}, numbers.Integral) and not isinstance({name}, bool)",
        "bool": f"isinstance({name}, (bool, np.bool_))",
        "str": f"isinstance({name}, str)",
        "list": f"isinstance({name}, (list, tuple))",
        "sympy": f"isinstance({name}, (sp.Basic, sp.MatrixBase))",
    }
    if kind not in checks:
        raise ValueError(f"answer {name}: unknown kind {kind!r}")
    return f"assert {checks[kind]}, '{name} must be a {kind}'"


def _free_names(source: str) -> list[str]:
    """Names a test reads but does not assign: the parameters of its otter test function."""
    stored, seen = _stored(source), []
    for n in ast.walk(ast.parse(_python(source))):
        free = isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load) and n.id not in stored
        if free and not hasattr(builtins, n.id) and n.id not in seen:
            seen.append(n.id)
    return seen


def otter_test(fname: str, source: str, extra: tuple[str, ...] = ()) -> str:
    """A test body as otter's exception-based test: ``def fname(names...): body`` and its call."""
    params = list(dict.fromkeys([*extra, *_free_names(source)]))
    body = "\n".join("    " + ln if ln.strip() else "" for ln in source.strip().splitlines())
    head = ", ".join(params)
    return f"def {fname}({head}):\n    import numbers\n{body}\n\n{fname}({head})"


def _raw(text: str):
    return nbformat.v4.new_raw_cell(text)


def _md(text: str):
    return nbformat.v4.new_markdown_cell(text)


def _code(text: str):
    return nbformat.v4.new_code_cell(text)


def _prompt(ex: Exercise) -> str:
    lines = ["# your answer here: compute these names from the objects of the setup cell"]
    lines += [f"{n} = ...  # {k}: {w}" for n, k, w in ex.answers]
    return "\n".join(lines)


def master_notebook(
    page: Page, chapter: str, where: Path = OUT / "_master"
) -> nbformat.NotebookNode:
    """The otter-assign master notebook of one exercise page."""
    config = {
        "name": chapter,
        "init_cell": True,
        "check_all_cell": False,
        "export_cell": False,
        "run_tests": True,
        "generate": {"pdf": False, "filtering": False, "zips": False},
        "tests": {"files": False, "ok_format": False},
        "requirements": str(where / "requirements.txt"),
        "overwrite_requirements": True,
    }
    cells = [_raw("# ASSIGNMENT CONFIG\n" + json.dumps(config, indent=1))]
    title = page.intro[0].source.splitlines()[0].lstrip("# ").strip() if page.intro else chapter
    graded = any(ex.answer for ex in page.exercises)
    how = (
        "Fill in each cell marked `# your answer here` (replace every `...`), run the notebook "
        "top to bottom, and run each `grader.check` cell: it checks the type and shape of your "
        "answers (the points come from hidden tests). Keep the names of the answers. Questions "
        "without such a cell are graded by hand. Submit this notebook."
        if graded
        else "Each project is graded by hand with its rubric: write the group's summary and the "
        "name of its notebook in the project's answer cell, and submit this notebook with it."
    )
    cells.append(_md(f"# {title}: assignment\n\n{how}"))
    if page.setup:
        cells.append(_md("The setup: the objects of the chapter that the exercises use."))
        cells += [_code(s) for s in page.setup]
    for i, ex in enumerate(page.exercises, 1):
        for md in page.between.get(i - 1, []):
            cells.append(_md(plain_markdown(md)))
        q = {"name": ex.name, "points": ex.points, "manual": not ex.answer}
        cells.append(_raw("# BEGIN QUESTION\n" + json.dumps(q)))
        stars = "★" * ex.stars
        cells.append(
            _md(
                f"**{'Exercise' if graded else 'Project'} {i}. {plain_markdown(ex.title)}** "
                f"({stars} · {ex.kind}; "
                f"{ex.points:g} points)\n\n{plain_markdown(ex.body)}"
            )
        )
        cells.append(_raw("# BEGIN SOLUTION"))
        if ex.answer:
            cells.append(
                _code(
                    '""" # BEGIN PROMPT\n'
                    + _prompt(ex)
                    + '\n"""  # END PROMPT\n# BEGIN SOLUTION NO PROMPT\n'
                    + ex.answer
                    + "\n# END SOLUTION"
                )
            )
        else:
            cells.append(_md("\n\n".join(plain_markdown(s) for s in ex.solution_md)))
        cells.append(_raw("# END SOLUTION"))
        if ex.answer:
            cells.append(_raw("# BEGIN TESTS"))
            for name, kind, _ in ex.answers:
                src = otter_test(
                    f"test_{ex.name}_{name}_type", public_test(name, kind), ("np", "sp")
                )
                cells.append(
                    _code('""" # BEGIN TEST CONFIG\npoints: 0\n""" # END TEST CONFIG\n' + src)
                )
            for j, (points, what, src) in enumerate(ex.tests, 1):
                fn = otter_test(f"test_{ex.name}_{j}", f"# {what}\n" + src)
                cells.append(
                    _code(
                        f'""" # BEGIN TEST CONFIG\nhidden: true\npoints: {points:g}\n'
                        f'failure_message: "{what}"\n""" # END TEST CONFIG\n' + fn
                    )
                )
            cells.append(_raw("# END TESTS"))
        cells.append(_raw("# END QUESTION"))
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata = nbformat.read(page.path, as_version=4).metadata
    return nb


def requirements() -> str:
    """The Gradescope image's requirements: the project's pins (fruitarm itself is installed
    from its wheel, see teachers.md)."""
    keep = ("numpy", "scipy", "sympy", "numba", "PyYAML", "matplotlib", "otter-grader")
    lines = (ROOT / "requirements.txt").read_text().splitlines()
    return "\n".join(ln.split("#")[0].strip() for ln in lines if ln.startswith(keep)) + "\n"


def build(chapter: str, page: Path | None = None, out: Path = OUT, check: bool = True) -> Path:
    """``out/chapter``: student/, autograder/ (with autograder.zip and questions.json). With
    ``check``, otter runs the hidden tests on the reference solution and fails unless it scores
    full marks."""
    parsed = parse_page(page or BOOK / f"{chapter}_exercises.ipynb")
    master_dir = out / "_master"
    master_dir.mkdir(parents=True, exist_ok=True)
    (master_dir / "requirements.txt").write_text(requirements())
    master = master_dir / f"{chapter}.ipynb"
    nbformat.write(master_notebook(parsed, chapter, master_dir), master)
    dest = out / chapter
    if dest.exists():
        shutil.rmtree(dest)
    otter = Path(sys.executable).parent / "otter"
    subprocess.run(
        [
            str(otter),
            "assign",
            "--no-pdfs",
            *([] if check else ["--no-run-tests"]),
            str(master),
            str(dest),
        ],
        check=True,
        cwd=master_dir,
        stdout=subprocess.DEVNULL,
        timeout=1800,
    )
    zips = sorted((dest / "autograder").glob(f"{chapter}-autograder_*.zip"))
    if zips:
        shutil.copy2(zips[-1], dest / "autograder" / "autograder.zip")
    summary = {
        "chapter": chapter,
        "questions": {
            ex.name: {"label": ex.label, "points": ex.points, "manual": not ex.answer}
            for ex in parsed.exercises
        },
    }
    (dest / "autograder" / "questions.json").write_text(json.dumps(summary, indent=1))
    return dest


if __name__ == "__main__":
    for ch in sys.argv[1:] or CHAPTERS:
        print(build(ch), flush=True)
