"""Reading the project's data files (``data/``) with their units checked.

CSV files carry one header row whose columns are written ``name[unit]`` (a column without brackets
holds text or integers); lines starting with ``#`` are comments. Values are converted to SI
(degrees to radians) and the unit is checked against what the caller expects, so a file that gives
a length in mm where metres are expected fails loudly instead of silently scaling a robot.

YAML files are read with the safe loader only, within :data:`YAML_LIMITS` (size, aliases, nodes
and nesting, counted with aliases expanded); only regular files are read (:func:`read_capped`).
"""

from __future__ import annotations

import csv
import math
import os
import re
import stat
from importlib import resources
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

from .textsafe import shorten

#: The package's data folder, ``fruitarm/data`` (package data: it ships in the wheel; the
#: repository's top-level ``data`` is a symbolic link to it, where readers look for it).
DATA_DIR = Path(str(resources.files("fruitarm") / "data"))

# unit -> factor to SI, and the SI unit it becomes
_UNITS = {
    "rad": (1.0, "rad"),
    "deg": (math.pi / 180.0, "rad"),
    "m": (1.0, "m"),
    "mm": (1e-3, "m"),
    "kg": (1.0, "kg"),
    "kg*m^2": (1.0, "kg*m^2"),
    "1": (1.0, "1"),
    "N*m": (1.0, "N*m"),
    "N*m*s/rad": (1.0, "N*m*s/rad"),
    "s": (1.0, "s"),
}
_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[([^\]]+)\])?\s*$")


class DataError(ValueError):
    """A data file is missing, malformed, or has a unit other than the one expected."""


def data_path(*parts: str) -> Path:
    """Path of a file under ``data/``: ``data_path("puma560", "dh.csv")``."""
    return DATA_DIR.joinpath(*parts)


def _rows(path: Path) -> list[tuple[int, list[str]]]:
    """``(line number, cells)`` of every non-comment, non-blank line."""
    regular_file(path)
    with path.open(newline="") as fh:
        lines = [
            (i, ln)
            for i, ln in enumerate(fh, start=1)
            if ln.strip() and not ln.lstrip().startswith("#")
        ]
    return [(i, next(csv.reader([ln]))) for i, ln in lines]


def read_table(path: str | Path, units: dict[str, str] | None = None) -> dict[str, np.ndarray]:
    """Read a unit-annotated CSV file into ``{column name: array}``, values in SI.

    ``units`` maps column names to the SI unit the caller expects (``{"a": "m"}``); a column whose
    converted unit differs, or a missing column, raises :class:`DataError` naming file and column.
    Columns without a unit are returned as arrays of strings.

    >>> t = read_table(data_path("puma560", "dh.csv"), {"alpha": "rad", "a": "m"})
    >>> round(float(t["alpha"][0]), 6), float(t["a"][1])
    (1.570796, 0.4318)
    """
    path = Path(path)
    rows = _rows(path)
    if not rows:
        raise DataError(f"{path}: no header row")
    header, body = rows[0][1], rows[1:]
    for i, row in body:
        if len(row) != len(header):
            raise DataError(f"{path}: line {i} has {len(row)} cells, the header has {len(header)}")
    cols: dict[str, np.ndarray] = {}
    for j, raw in enumerate(header):
        m = _HEADER.match(raw)
        if not m:
            raise DataError(f"{path}: column header {raw!r} is not of the form name[unit]")
        name, unit = m.group(1), m.group(2)
        if name in cols:
            raise DataError(f"{path}: column {name!r} appears twice in the header")
        cells = [row[j].strip() for _, row in body]
        if unit is None:
            si_unit, values = None, np.array(cells, dtype=object)
        else:
            if unit not in _UNITS:
                raise DataError(f"{path}: column {name!r} has unknown unit {unit!r}")
            factor, si_unit = _UNITS[unit]
            try:
                values = np.array([float(c) for c in cells]) * factor
            except ValueError as exc:
                raise DataError(f"{path}: column {name!r}: {exc}") from None
            if not np.all(np.isfinite(values)):
                raise DataError(f"{path}: column {name!r} holds a non-finite value")
        if units and name in units and units[name] != si_unit:
            raise DataError(
                f"{path}: column {name!r} is "
                f"{'without a unit' if si_unit is None else 'in ' + si_unit}, expected {units[name]}"
            )
        cols[name] = values
    for name in units or {}:
        if name not in cols:
            raise DataError(f"{path}: missing column {name!r}")
    return cols


class YamlLimits(NamedTuple):
    """What a YAML file may hold: ``max_bytes`` of text, ``max_aliases`` alias uses,
    ``max_nodes`` nodes and ``max_depth`` levels of nesting, both counted with every alias
    expanded (a 632-byte file of nested aliases can expand to billions of nodes)."""

    max_bytes: int
    max_aliases: int
    max_nodes: int
    max_depth: int


#: Limits of the YAML files :func:`read_yaml` reads (a fruits file is some 300 bytes, 30 nodes
#: and 3 levels deep): 1 MiB, 100 aliases, 10,000 nodes, 20 levels.
YAML_LIMITS = YamlLimits(max_bytes=2**20, max_aliases=100, max_nodes=10_000, max_depth=20)


def regular_file(path: str | Path) -> os.stat_result:
    """``os.stat`` of ``path``, which must be an existing regular file (or a link to one).

    A directory, a device, a FIFO or a socket raises :class:`DataError` naming what it is (a
    FIFO is never opened: reading it would block).
    """
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise DataError(f"data file {shorten(path, 200)} does not exist") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL in the path
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise DataError(f"cannot read {shorten(path, 200)}: {shorten(why, 80)}") from None
    kind = _KINDS.get(stat.S_IFMT(st.st_mode))
    if kind is not None:
        raise DataError(f"{shorten(path, 200)} is {kind}, not a regular file")
    if not stat.S_ISREG(st.st_mode):
        raise DataError(f"{shorten(path, 200)} is not a regular file")
    return st


_KINDS = {
    stat.S_IFDIR: "a directory",
    stat.S_IFCHR: "a character device",
    stat.S_IFBLK: "a block device",
    stat.S_IFIFO: "a FIFO (named pipe)",
    stat.S_IFSOCK: "a socket",
}


def read_capped(path: str | Path, max_bytes: int) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them.

    Checks the file with :func:`regular_file` first, opens it non-blocking (a FIFO swapped in
    after the check does not block either), checks again on the open file, and reads at most
    ``max_bytes + 1`` bytes: a larger file raises :class:`DataError` naming the limit.
    """
    st = regular_file(path)
    name = shorten(path, 200)
    if st.st_size > max_bytes:
        raise DataError(f"{name} has {st.st_size} bytes, the limit is {max_bytes} bytes")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise DataError(f"cannot read {name}: {exc.strerror}") from None
    with os.fdopen(fd, "rb") as fh:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise DataError(f"{name} is not a regular file")
        try:
            raw = fh.read(max_bytes + 1)
        except OSError as exc:
            raise DataError(f"cannot read {name}: {exc.strerror}") from None
    if len(raw) > max_bytes:
        raise DataError(f"{name} has more than {max_bytes} bytes, the limit")
    return raw


class _LimitedLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that counts alias uses, nodes and nesting while composing, so a deep
    or huge document is refused as soon as it passes a limit (before any recursion limit)."""

    limits = YAML_LIMITS

    def __init__(self, stream):
        super().__init__(stream)
        self._aliases = self._nodes = self._depth = 0

    def compose_node(self, parent, index):
        lim = self.limits
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > lim.max_aliases:
                raise _TooBig(f"more than {lim.max_aliases} aliases, the limit")
            return super().compose_node(parent, index)
        self._nodes += 1
        if self._nodes > lim.max_nodes:
            raise _TooBig(f"more than {lim.max_nodes} values, the limit")
        self._depth += 1
        try:
            if self._depth > lim.max_depth:
                raise _TooBig(f"nested more than {lim.max_depth} levels deep, the limit")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


class _TooBig(Exception):
    """A YAML document beyond its :class:`YamlLimits`."""


def _events_within(text: str, lim: YamlLimits) -> None:
    """A first pass over the document's parse events (libyaml's fast parser where installed):
    refuse too many aliases, nodes or levels before the pure-Python loader composes anything."""
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    aliases = nodes = depth = 0
    for event in yaml.parse(text, Loader=loader):
        if isinstance(event, yaml.AliasEvent):
            aliases += 1
            if aliases > lim.max_aliases:
                raise _TooBig(f"more than {lim.max_aliases} aliases, the limit")
        elif isinstance(event, yaml.NodeEvent):
            nodes += 1
            if nodes > lim.max_nodes:
                raise _TooBig(f"more than {lim.max_nodes} values, the limit")
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth >= lim.max_depth:
                    raise _TooBig(f"nested more than {lim.max_depth} levels deep, the limit")
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


def _expanded(root, lim: YamlLimits) -> None:
    """Walk the composed node graph, each shared (aliased) node once, and check the document's
    size and depth with every alias expanded; an alias inside its own anchor is refused."""
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    busy: set[int] = set()

    def walk(node, level):
        key = id(node)
        if key in busy:
            raise _TooBig("an alias refers to the value that holds it")
        if key in size:
            if level + depth[key] - 1 > lim.max_depth:
                raise _TooBig(
                    f"nested more than {lim.max_depth} levels deep (aliases expanded), the limit"
                )
            return
        if level > lim.max_depth:
            raise _TooBig(
                f"nested more than {lim.max_depth} levels deep (aliases expanded), the limit"
            )
        if isinstance(node, yaml.MappingNode):
            kids = [n for pair in node.value for n in pair]
        elif isinstance(node, yaml.SequenceNode):
            kids = node.value
        else:
            kids = []
        busy.add(key)
        n, d = 1, 1
        for kid in kids:
            walk(kid, level + 1)
            n += size[id(kid)]
            d = max(d, depth[id(kid)] + 1)
            if n > lim.max_nodes:
                raise _TooBig(f"more than {lim.max_nodes} values (aliases expanded), the limit")
        busy.discard(key)
        size[key], depth[key] = n, d

    walk(root, 1)


def parse_yaml(text: str, limits: YamlLimits = YAML_LIMITS):
    """``(node, value)`` of a YAML document's text: the composed node (line numbers in its
    marks; ``None`` for an empty document) and the value ``yaml.safe_load`` gives, within
    ``limits`` (never the unsafe loader). Any problem raises :class:`DataError` in one line.

    >>> parse_yaml("a: [1, 2]")[1]
    {'a': [1, 2]}
    >>> parse_yaml("a: &x [1, 2]\\nb: [*x, *x, *x]", YAML_LIMITS._replace(max_nodes=8))
    Traceback (most recent call last):
    ...
    fruitarm.io.DataError: more than 8 values (aliases expanded), the limit
    """
    if len(text) > limits.max_bytes:
        raise DataError(f"{len(text)} characters, the limit is {limits.max_bytes} bytes")
    loader = None
    try:
        _events_within(text, limits)
        loader = type("Loader", (_LimitedLoader,), {"limits": limits})(text)
        node = loader.get_single_node()
        if node is None:
            return None, None
        _expanded(node, limits)
        return node, loader.construct_document(node)
    except _TooBig as exc:
        raise DataError(str(exc)) from None
    except yaml.YAMLError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        if "increasing flow level" in str(exc):  # libyaml's own nesting limit
            raise DataError(
                f"nested more than {limits.max_depth} levels deep, the limit"
            ) from None
        raise DataError(f"not valid YAML ({shorten(first, 160)})") from None
    except RecursionError:
        raise DataError("nested too deeply") from None
    except (ValueError, TypeError, OverflowError) as exc:  # e.g. a date 2024-13-45, a huge int
        raise DataError(f"a value cannot be read ({shorten(exc, 160)})") from None
    finally:
        if loader is not None:
            loader.dispose()


def read_yaml(path: str | Path, limits: YamlLimits = YAML_LIMITS) -> object:
    """Parse a YAML file with the safe loader, within ``limits`` (:data:`YAML_LIMITS`: size,
    aliases, nodes, nesting). A missing file, a directory, a device, a FIFO, a file too large,
    not UTF-8 or not valid YAML raises :class:`DataError`, one line naming the file."""
    raw = read_capped(path, limits.max_bytes)
    name = shorten(path, 200)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DataError(f"{name} is not UTF-8 text (byte {exc.start})") from None
    try:
        return parse_yaml(text, limits)[1]
    except DataError as exc:
        raise DataError(f"{name}: {exc}") from None


def thesis_results() -> dict[str, dict[str, object]]:
    """The numbers the thesis reports (``data/thesis/results.csv``), keyed by id.

    Each entry has ``value`` (float), ``unit``, ``tolerance`` (float) and ``source``.

    >>> r = thesis_results()
    >>> r["ch3.fk.p.y"]["value"], r["ch3.fk.p.y"]["tolerance"]
    (0.6, 5e-05)
    """
    path = data_path("thesis", "results.csv")
    rows = _rows(path)
    if not rows or rows[0][1] != ["id", "value", "unit", "tolerance", "source"]:
        raise DataError(f"{path}: the header must be id,value,unit,tolerance,source")
    out: dict[str, dict[str, object]] = {}
    for line, row in rows[1:]:
        if len(row) != 5:
            raise DataError(f"{path}: line {line} has {len(row)} cells, expected 5")
        rid, value, unit, tol, source = (c.strip() for c in row)
        if rid in out:
            raise DataError(f"{path}: line {line}: id {rid!r} appears twice")
        try:
            v, t = float(value), float(tol)
        except ValueError:
            raise DataError(
                f"{path}: line {line} ({rid}): value and tolerance must be numbers, "
                f"got {value!r}, {tol!r}"
            ) from None
        if not (np.isfinite(v) and np.isfinite(t) and t >= 0):
            raise DataError(
                f"{path}: line {line} ({rid}): value must be finite and tolerance >= 0, "
                f"got {value}, {tol}"
            )
        out[rid] = {"value": v, "unit": unit, "tolerance": t, "source": source}
    return out


def thesis_ids(prefix: str) -> tuple[str, ...]:
    """The ids ``prefix.<suffix>`` of ``results.csv``, ordered: numbered suffixes ``1..n`` by
    number, ``x, y, z`` in that order, any other suffixes in file order. The one ordering that
    :func:`thesis_vector` and :func:`fruitarm.thesis.reported` share.

    >>> thesis_ids("ch5.peach")
    ('ch5.peach.a', 'ch5.peach.b', 'ch5.peach.d')
    """
    keys = [k for k in thesis_results() if k.rsplit(".", 1)[0] == prefix]
    if not keys:
        raise DataError(f"results.csv has no entries {prefix}.*")
    suffixes = [k.rsplit(".", 1)[1] for k in keys]
    if all(x.isdigit() for x in suffixes):
        order = sorted(range(len(keys)), key=lambda i: int(suffixes[i]))
        expected = [str(i) for i in range(1, len(keys) + 1)]
    elif all(x in "xyz" for x in suffixes):
        order = sorted(range(len(keys)), key=lambda i: "xyz".find(suffixes[i]))
        expected = list("xyz"[: len(keys)])
    else:
        return tuple(keys)
    if [suffixes[i] for i in order] != expected:
        raise DataError(
            f"results.csv: entries {prefix}.* must be numbered 1..n or x, y, z, got {suffixes}"
        )
    return tuple(keys[i] for i in order)


def thesis_vector(prefix: str) -> np.ndarray:
    """The thesis values ``prefix.1, prefix.2, ...`` (or ``.x .y .z``) as one array.

    >>> thesis_vector("ch3.ik.p")
    array([ 0.414, -0.203,  0.597])
    """
    res = thesis_results()
    return np.array([res[k]["value"] for k in thesis_ids(prefix)])
