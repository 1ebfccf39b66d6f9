"""Execute book notebooks in place, reproducibly: ``python tools/run_notebooks.py [book/X.ipynb
...]``.

Runs each notebook from ``book/`` with nbclient (no timing metadata recorded) and strips every
cell's ``execution`` metadata, so that re-running an unchanged notebook rewrites it byte for byte
(tests/test_notebooks.py checks the result is committed executed). Without arguments: every
notebook listed under book/.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

BOOK = Path(__file__).resolve().parent.parent / "book"


def run(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    NotebookClient(
        nb,
        timeout=600,
        kernel_name="python3",
        record_timing=False,
        resources={"metadata": {"path": str(BOOK)}},
    ).execute()
    for cell in nb.cells:
        cell.get("metadata", {}).pop("execution", None)
    nbformat.write(nb, path)


if __name__ == "__main__":
    paths = [Path(p) for p in sys.argv[1:]] or sorted(BOOK.glob("*.ipynb"))
    for p in paths:
        print(f"executing {p}", flush=True)
        run(p.resolve())
