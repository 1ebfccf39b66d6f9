"""Code a student would copy, in every notebook of the book: no cell nests deeper than two levels
(loops, conditions, ``with``/``try`` blocks and comprehensions), and no string literal is cut
into a fragment of one or two words (the formatter's "a, " "b, " pieces): a long caption is split
at word boundaries into pieces of at least three words. ``make lint`` runs ruff over the same
cells."""

from __future__ import annotations

import ast
import io
import tokenize
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "book").glob("*.ipynb"))
BLOCKS = (
    ast.For,
    ast.AsyncFor,
    ast.While,
    ast.If,
    ast.With,
    ast.AsyncWith,
    ast.Try,
    ast.ListComp,
    ast.SetComp,
    ast.DictComp,
    ast.GeneratorExp,
)


def _python(src: str) -> str:
    return "\n".join(ln for ln in src.splitlines() if not ln.lstrip().startswith(("%", "!")))


def nesting(node: ast.AST, depth: int = 0) -> int:
    """The deepest nesting of blocks under ``node``."""
    return max(
        [depth]
        + [nesting(ch, depth + isinstance(ch, BLOCKS)) for ch in ast.iter_child_nodes(node)]
    )


def fragments(src: str) -> list[list[str]]:
    """The runs of adjacent string literals (implicit concatenations) of ``src``."""
    runs, run = [], []
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type == tokenize.STRING:
            run.append(tok.string)
        elif tok.type not in (tokenize.NL, tokenize.COMMENT):
            if len(run) > 1:
                runs.append(run)
            run = []
    return runs


def _short(piece: str) -> bool:
    body = piece[piece.index(piece[-1]) + 1 : -1]
    return len(body.split()) < 3


def test_the_checks_find_what_they_look_for():
    assert nesting(ast.parse("for a in b:\n    if a:\n        x = [c for c in a]")) == 3
    assert nesting(ast.parse("if a:\n    x = [c for c in a]")) == 2
    runs = fragments('f(\n    "one two three "\n    "the "\n    "end, four five.",\n)')
    assert runs == [['"one two three "', '"the "', '"end, four five."']]
    assert [_short(p) for p in runs[0][:-1]] == [False, True]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_cells_nest_at_most_two_levels(path):
    cells = [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
    deep = [
        (k, c.source[:60])
        for k, c in enumerate(cells)
        if nesting(ast.parse(_python(c.source))) > 2
    ]
    assert deep == [], f"{path.name}: cells nested deeper than two levels: {deep}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_string_is_split_mid_phrase(path):
    cells = [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
    bad = [
        piece
        for c in cells
        for run in fragments(_python(c.source))
        for piece in run[:-1]
        if _short(piece)
    ]
    assert bad == [], f"{path.name}: string fragments of one or two words: {bad}"
