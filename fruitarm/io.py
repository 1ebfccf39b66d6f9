"""Reading the project's data files (``data/``) with their units checked.

CSV files carry one header row whose columns are written ``name[unit]`` (a column without brackets
holds text or integers); lines starting with ``#`` are comments. Values are converted to SI
(degrees to radians) and the unit is checked against what the caller expects, so a file that gives
a length in mm where metres are expected fails loudly instead of silently scaling a robot.

Only regular files are read (:func:`regular_file`, :func:`read_capped`); YAML files are read by
:mod:`fruitarm.safeyaml`, the numbers the thesis reports by :mod:`fruitarm.models.results`.
"""

from __future__ import annotations

import csv
import math
import os
import re
import stat
from collections.abc import Iterator
from importlib import resources
from pathlib import Path

import numpy as np

from .textsafe import shorten

__all__ = [
    "csv_cells",
    "csv_lines",
    "csv_rows",
    "DATA_DIR",
    "data_path",
    "DataError",
    "FieldTooLong",
    "read_capped",
    "read_rows",
    "read_table",
    "regular_file",
]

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


def csv_lines(text: str) -> Iterator[tuple[int, str]]:
    """``(number, line)`` of the lines of a CSV text that are neither blank nor ``#`` comments,
    one at a time (a list of them all, or a StringIO's 4 bytes a character, would double a large
    file in memory). Lines end at \\n or \\r\\n only: ``str.splitlines`` would also split at
    \\f, \\x1c, U+2028, ... and so number the lines differently from an editor.

    >>> list(csv_lines("# c\\na,b\\r\\n\\n 1,2"))
    [(2, 'a,b'), (4, ' 1,2')]
    """
    start, i = 0, 0
    while start <= len(text):
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        x, start, i = text[start:end], end + 1, i + 1
        ln = x.removesuffix("\r")
        if ln.strip() and not ln.lstrip().startswith("#"):
            yield i, ln


class FieldTooLong(DataError):
    """A CSV field over the csv module's limit (``csv.field_size_limit()``)."""


def csv_cells(line: str, number: int) -> list[str]:
    """The cells of one CSV line (quotes as csv reads them); a field over the csv module's limit
    is :class:`FieldTooLong` naming the line (not csv's own exception)."""
    try:
        return next(csv.reader([line]))
    except csv.Error as exc:
        raise FieldTooLong(
            f"line {number}: a field longer than {csv.field_size_limit()} characters "
            f"({shorten(exc, 80)})"
        ) from None


def csv_rows(text: str) -> list[tuple[int, list[str]]]:
    """``(line number, cells)`` of every non-comment (``#``), non-blank line of a CSV text
    (:func:`csv_lines`, :func:`csv_cells`).

    >>> csv_rows("# c\\na,b\\n\\n 1,\\"x, y\\"")
    [(2, ['a', 'b']), (4, [' 1', 'x, y'])]
    """
    return [(i, csv_cells(ln, i)) for i, ln in csv_lines(text)]


def read_rows(path: str | Path) -> list[tuple[int, list[str]]]:
    """:func:`csv_rows` of a regular file (:func:`regular_file` checks it first)."""
    regular_file(path)
    return csv_rows(Path(path).read_text(encoding="utf-8"))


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
    rows = read_rows(path)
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
                f"{'without a unit' if si_unit is None else 'in ' + si_unit}, expected "
                f"{units[name]}"
            )
        cols[name] = values
    for name in units or {}:
        if name not in cols:
            raise DataError(f"{path}: missing column {name!r}")
    return cols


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
