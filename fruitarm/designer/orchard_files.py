"""Orchard files: the formats of :mod:`.orchard` (the design search lives there).

Orchard files (:func:`read_orchard`, :func:`parse_orchard`): CSV with the header
``tree,fruit,x,y,z`` (``x[m]`` also accepted), one fruit per line, ``#`` comments; or YAML
``trees: {tree name: {highest: [x, y, z], ...}}`` (or a list of mappings with a ``name``), read
with the safe loader within :data:`YAML_LIMITS`. A regular file of at most :data:`MAX_BYTES`
bytes (CSV; :data:`YAML_BYTES` for YAML) and :data:`MAX_TREES` trees; every error names the
line and echoes values shortened.

Errors are :class:`OrchardError` with the field they concern (``orchard``); the message names
the line, the CLI and the app add their own words for the field.
"""

from __future__ import annotations

import csv
import math
import os
from array import array
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .. import io
from ..io import DataError, csv_cells, csv_lines, read_capped
from ..safeyaml import YamlLimits, parse_yaml
from ..textsafe import label, short, shorten
from .fruits import FRUIT_NAMES, FruitError, fruit_set, fruit_sets_valid

__all__ = [
    "FieldTooLong",
    "MAX_BYTES",
    "MAX_TREES",
    "Orchard",
    "OrchardError",
    "parse_orchard",
    "read_orchard",
    "YAML_BYTES",
    "YAML_LIMITS",
    "YAML_TREES",
]

#: Most trees in one orchard.
MAX_TREES = 100_000
#: Largest orchard CSV file (bytes) read: room for :data:`MAX_TREES` trees of five lines of up
#: to ~130 bytes (a 100,000-tree file with full-precision coordinates is ~35 MB, with 4 decimals
#: ~20 MB); read in about 2 s, its text held once in memory.
MAX_BYTES = 64 * 1024 * 1024
#: Largest orchard YAML file (bytes): its values (:data:`YAML_LIMITS`) bound it to ~2,200 trees
#: (~0.2 MB), so a larger file is not an orchard the pure-Python loader should walk through.
YAML_BYTES = 8 * 1024 * 1024
#: What an orchard YAML file may hold: :data:`YAML_BYTES`, 10,000 aliases, 60,000 values (a tree
#: is some 27: about 2,200 trees, read in about 2 s by the pure-Python safe loader; larger
#: orchards as CSV) and 10 levels of nesting (a tree's coordinate is 5 deep).
YAML_LIMITS = YamlLimits(max_bytes=YAML_BYTES, max_aliases=10_000, max_nodes=60_000, max_depth=10)
#: Trees a YAML orchard can hold within :data:`YAML_LIMITS` (a tree is about 27 values).
YAML_TREES = YAML_LIMITS.max_nodes // 27
_AX = ("x", "y", "z")


class OrchardError(ValueError):
    """A bad orchard file or option; ``field`` names it (``orchard``, the file, or ``cover``, the
    share of the trees); the message does not (the CLI says ``--orchard: ...``, the app
    ``orchard: ...``)."""

    def __init__(self, message: str, field: str = "orchard"):
        super().__init__(message)
        self.field = field


class FieldTooLong(OrchardError):
    """A CSV field over the csv module's limit (``csv.field_size_limit()``): not an orchard."""


class Orchard(NamedTuple):
    """T trees: ``names`` (T,), ``points`` (T, 5, 3) m in FRUIT_NAMES order, ``lines`` (T,)
    the file line where each tree starts."""

    names: tuple
    points: np.ndarray
    lines: tuple


def _check_trees(names, pts, lines, fruit_lines) -> Orchard:
    """The Orchard of checked trees; ``fruit_lines(i)``: ``{fruit: line}`` of tree i."""
    if not names:
        raise OrchardError("no trees in the file")
    if len(names) > MAX_TREES:
        raise OrchardError(f"{len(names)} trees, the limit is {MAX_TREES}")
    pts = np.asarray(pts, dtype=float).reshape(len(names), 5, 3)
    for i in np.flatnonzero(~fruit_sets_valid(pts)):  # fruit_set's rules for all trees at once
        try:
            fruit_set(dict(zip(FRUIT_NAMES, pts[i])))  # the rejected tree's own error
        except FruitError as exc:
            fruit = exc.field.split(".")[0]
            line = fruit_lines(i).get(fruit, lines[i])
            raise OrchardError(f"line {line}: tree {short(names[i], 80)}: {exc}") from None
    return Orchard(tuple(names), pts, tuple(lines))


def _plain(text: str) -> bool:
    """Whether csv would read every line of ``text`` as its commas split it: no quote, no NUL
    and no carriage return but at a line's end (the lines' length is checked apart)."""
    return '"' not in text and "\x00" not in text and text.count("\r") == text.count("\r\n")


def _cells(line: str, number: int) -> list[str]:
    """:func:`fruitarm.io.csv_cells`, a field over the limit as the orchard's
    :class:`FieldTooLong`."""
    try:
        return csv_cells(line, number)
    except io.FieldTooLong as exc:
        raise FieldTooLong(str(exc)) from None


def _numbers(cells: list[str], fruit: str, i: int) -> tuple[float, float, float]:
    """x, y, z (m) of a data line's cells; an error names the line, fruit and axis."""
    xyz = []
    for ax, c in zip(_AX, cells[2:]):
        try:
            v = float(c)
        except ValueError:
            raise OrchardError(f"line {i}: {fruit}.{ax}: {short(c)} is not a number") from None
        if not math.isfinite(v):
            raise OrchardError(f"line {i}: {fruit}.{ax}: must be finite, got {short(c, 40)}")
        xyz.append(v)
    return xyz[0], xyz[1], xyz[2]


def _parse_csv(text: str) -> Orchard:
    rows = csv_lines(text)
    head_line, head = next(rows, (0, ""))
    if not head_line:
        raise OrchardError("the CSV file is empty (need the header tree,fruit,x,y,z)")
    cols = [c.strip().lower().replace("[m]", "") for c in _cells(head, head_line)]
    if cols != ["tree", "fruit", "x", "y", "z"]:
        raise OrchardError(
            f"line {head_line}: expected the header tree,fruit,x,y,z, got {short(head.strip())}"
        )
    # flat lists of numbers, no container per fruit (millions of them made the collector crawl)
    index: dict[str, int] = {}  # tree -> its number, in the order of first appearance
    first = array("q")  # the line where each tree starts
    line_of = array("q")  # (tree, fruit) slot -> its line (0: not yet seen)
    slots, vals = array("q"), array("d")
    fruit_index = {f: k for k, f in enumerate(FRUIT_NAMES)}
    plain, limit = _plain(text), csv.field_size_limit()  # then split at commas: 10x faster
    for i, ln in rows:
        split = ln.split(",") if plain and len(ln) <= limit else _cells(ln, i)
        cells = [c.strip() for c in split]
        if len(cells) != 5:
            raise OrchardError(f"line {i}: {len(cells)} cells, expected 5 (tree,fruit,x,y,z)")
        tree, fruit = cells[0], cells[1]
        if not tree:
            raise OrchardError(f"line {i}: the tree name is empty")
        k = fruit_index.get(fruit)
        if k is None:
            raise OrchardError(
                f"line {i}: unknown fruit {short(fruit, 80)} (expected {', '.join(FRUIT_NAMES)})"
            )
        vals.extend(_numbers(cells, fruit, i))
        t = index.get(tree)
        if t is None:
            t = index[tree] = len(first)
            first.append(i)
            line_of.extend((0, 0, 0, 0, 0))
            if len(first) > MAX_TREES:
                raise OrchardError(f"more than {MAX_TREES} trees")
        slot = 5 * t + k
        if line_of[slot]:
            raise OrchardError(
                f"line {i}: tree {short(tree, 80)} has a second "
                f"{fruit} fruit (the first is on line {line_of[slot]})"
            )
        line_of[slot] = i
        slots.append(slot)
    names = list(index)
    seen = np.frombuffer(line_of, dtype=np.int64).reshape(-1, 5)
    for t in np.flatnonzero(~seen.all(axis=1))[:1]:  # the first tree that lacks a fruit
        missing = [n for n, ln in zip(FRUIT_NAMES, seen[t]) if not ln]
        raise OrchardError(
            f"line {first[t]}: tree {short(names[t], 80)} lacks the {', '.join(missing)} fruit"
        )
    pts = np.empty((5 * len(names), 3))
    pts[np.frombuffer(slots, dtype=np.int64)] = np.frombuffer(vals).reshape(-1, 3)
    return _check_trees(
        names, pts, first.tolist(), lambda t: dict(zip(FRUIT_NAMES, seen[t].tolist()))
    )


def _parse_yaml(text: str) -> Orchard:
    try:
        root, doc = parse_yaml(text, YAML_LIMITS)
    except DataError as exc:
        hint = (
            f" (a YAML orchard holds at most about {YAML_TREES:,} trees; a CSV file takes up to "
            f"{MAX_TREES:,})"
            if "values" in str(exc) or "nodes" in str(exc)
            else ""
        )
        raise OrchardError(f"{exc}{hint}") from None
    if not isinstance(doc, dict) or "trees" not in doc:
        raise OrchardError("the YAML file needs a top-level 'trees' key")
    node = next(v for k, v in root.value if k.value == "trees")
    trees = doc["trees"]
    if isinstance(trees, dict):
        items = [
            (label(k, 80), v, kn.start_mark.line + 1, vn)
            for (k, v), (kn, vn) in zip(trees.items(), node.value)
        ]
    elif isinstance(trees, list):
        items = [
            (
                label(v.get("name", f"tree {j + 1}"), 80)
                if isinstance(v, dict)
                else f"tree {j + 1}",
                v,
                vn.start_mark.line + 1,
                vn,
            )
            for j, (v, vn) in enumerate(zip(trees, node.value))
        ]
    else:
        raise OrchardError("'trees' must be a mapping or a list of trees")
    names, pts, lines, flines = [], [], [], []
    for name, fr, line, vn in items:
        if not isinstance(fr, dict):
            raise OrchardError(f"line {line}: tree {short(name, 80)} is not a mapping of fruits")
        fr = {k: v for k, v in fr.items() if k != "name"}
        fl = {k.value: k.start_mark.line + 1 for k, _ in vn.value} if hasattr(vn, "value") else {}
        try:
            f = fruit_set(fr)
        except FruitError as exc:
            raise OrchardError(
                f"line {fl.get(exc.field.split('.')[0], line)}: tree {short(name, 80)}: {exc}"
            ) from None
        names.append(name)
        pts.append(f.array())
        lines.append(line)
        flines.append(fl)
    return _check_trees(names, pts, lines, flines.__getitem__)


def parse_orchard(text: str, fmt: str = "csv") -> Orchard:
    """An :class:`Orchard` from a file's text; ``fmt`` ``"csv"`` or ``"yaml"``."""
    limit = YAML_BYTES if fmt in ("yaml", "yml") else MAX_BYTES
    nbytes = len(text) if text.isascii() else len(text.encode("utf-8"))  # no copy if ASCII
    if nbytes > limit:
        raise OrchardError(f"larger than the limit of {limit // 2**20} MiB")
    text = text.removeprefix("\ufeff")  # a UTF-8 byte-order mark (spreadsheet exports)
    if fmt == "csv":
        return _parse_csv(text)
    if fmt in ("yaml", "yml"):
        return _parse_yaml(text)
    raise OrchardError(f"unknown format {short(fmt, 40)} (csv or yaml)")


def read_orchard(path) -> Orchard:
    """Read an orchard file (``.csv``, ``.yaml`` / ``.yml``; a regular file of at most
    :data:`MAX_BYTES`; YAML within :data:`YAML_LIMITS`)."""
    path = Path(path)
    name = shorten(path, 200)
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in ("csv", "yaml", "yml"):
        raise OrchardError(f"{name}: expected a .csv or .yaml file")
    if not os.path.lexists(path):
        raise OrchardError(f"cannot read {name}: no such file")
    try:
        raw = read_capped(path, MAX_BYTES if fmt == "csv" else YAML_BYTES)
    except DataError as exc:
        raise OrchardError(f"{exc}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise OrchardError(f"{name} is not UTF-8 text") from None
    del raw  # a 100,000-tree file is ~35 MB: hold it once, as text
    return parse_orchard(text, fmt)
