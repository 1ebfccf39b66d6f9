"""Build the student edition, the book without solutions, into ``_build/student/html``:
``python tools/build_student.py``.

The sources are copied to ``_build/student/src`` with every solution removed from the notebooks
(the cells from a ``solution-start`` to its ``solution-end``, both included, and any
``{solution}`` cell), so that neither the HTML nor the downloadable notebooks hold a solution.
sphinx-exercise's ``hide_solutions: true`` drops any ``{solution}`` directive left in Markdown
pages. Like tools/build_html.py, it renders the committed outputs (``execute_notebooks: off``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "_build" / "student"
COPIED = ("_config.yml", "_toc.yml", "references.bib", "_static")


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
    for path in sorted((src / "book").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        strip_solutions(nb)
        nbformat.write(nb, path)
    config = yaml.safe_load((src / "_config.yml").read_text())
    config.setdefault("execute", {})["execute_notebooks"] = "off"
    config["title"] = config["title"] + " (student edition)"
    config["sphinx"]["config"]["hide_solutions"] = True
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
    return html


if __name__ == "__main__":
    print(build())
