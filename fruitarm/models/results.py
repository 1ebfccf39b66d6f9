"""The numbers the thesis reports, read from ``data/thesis/results.csv`` when called: each id
with its value, unit, tolerance and source, and the vectors of numbered or x, y, z ids."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..io import DataError, data_path, read_rows

__all__ = ["thesis_ids", "thesis_results", "thesis_vector"]


def thesis_results() -> dict[str, dict[str, Any]]:
    """The numbers the thesis reports (``data/thesis/results.csv``), keyed by id.

    Each entry has ``value`` (float), ``unit``, ``tolerance`` (float) and ``source``.

    >>> r = thesis_results()
    >>> r["ch3.fk.p.y"]["value"], r["ch3.fk.p.y"]["tolerance"]
    (0.6, 5e-05)
    """
    path = data_path("thesis", "results.csv")
    rows = read_rows(path)
    if not rows or rows[0][1] != ["id", "value", "unit", "tolerance", "source"]:
        raise DataError(f"{path}: the header must be id,value,unit,tolerance,source")
    out: dict[str, dict[str, Any]] = {}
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
