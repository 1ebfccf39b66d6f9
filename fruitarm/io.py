"""Reading the project's data files (``data/``) with their units checked.

CSV files carry one header row whose columns are written ``name[unit]`` (a column without brackets
holds text or integers); lines starting with ``#`` are comments. Values are converted to SI
(degrees to radians) and the unit is checked against what the caller expects, so a file that gives
a length in mm where metres are expected fails loudly instead of silently scaling a robot.

YAML files are read with ``yaml.safe_load`` only.
"""
from __future__ import annotations

import csv
import math
import re
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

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
    if not path.is_file():
        raise DataError(f"data file {path} does not exist")
    with path.open(newline="") as fh:
        lines = [(i, ln) for i, ln in enumerate(fh, start=1)
                 if ln.strip() and not ln.lstrip().startswith("#")]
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
            raise DataError(f"{path}: column {name!r} is "
                            f"{'without a unit' if si_unit is None else 'in ' + si_unit}, expected {units[name]}")
        cols[name] = values
    for name in units or {}:
        if name not in cols:
            raise DataError(f"{path}: missing column {name!r}")
    return cols


def read_yaml(path: str | Path) -> object:
    """Parse a YAML file with ``yaml.safe_load`` (never the unsafe loader)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(f"data file {path} does not exist")
    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise DataError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None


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
            raise DataError(f"{path}: line {line} ({rid}): value and tolerance must be numbers, "
                            f"got {value!r}, {tol!r}") from None
        if not (np.isfinite(v) and np.isfinite(t) and t >= 0):
            raise DataError(f"{path}: line {line} ({rid}): value must be finite and tolerance >= 0, "
                            f"got {value}, {tol}")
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
        expected = list("xyz"[:len(keys)])
    else:
        return tuple(keys)
    if [suffixes[i] for i in order] != expected:
        raise DataError(f"results.csv: entries {prefix}.* must be numbered 1..n or x, y, z, "
                        f"got {suffixes}")
    return tuple(keys[i] for i in order)


def thesis_vector(prefix: str) -> np.ndarray:
    """The thesis values ``prefix.1, prefix.2, ...`` (or ``.x .y .z``) as one array.

    >>> thesis_vector("ch3.ik.p")
    array([ 0.414, -0.203,  0.597])
    """
    res = thesis_results()
    return np.array([res[k]["value"] for k in thesis_ids(prefix)])
