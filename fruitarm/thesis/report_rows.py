"""The reproduction report: every number the thesis reports (chapters 3 to 5), the value this
library computes, the deviation and a status, built from ``data/`` and the library only.

Rows come from three sources:

- every id of ``data/thesis/results.csv`` (the chapter-3 examples, the time vector and ready pose
  of the listings, the designed arms of chapter 5, what the text reads off Figure 5-9). Rows with
  tolerance 0 are the listings' *inputs*: the row shows the value the library uses;
- the chapter-4 reach pose, ``puma560InverK([0.5 0.6 0.3])``, against the chapter-3 joint vector
  whose forward kinematics gives that point (printed to 4 decimals);
- every cell of Tables 5-1 and 5-2 (:func:`fruitarm.thesis.ch5.compare_tables`).

Status (:data:`STATUSES`): ``reproduced`` when ``|deviation| <= tolerance`` (the tolerance of
``results.csv``, half a unit of the last printed digit, or the designer's default tolerance for
table cells: 3 % or 3 N m, 5e-4 m); ``differs: explained`` when the cell is outside that tolerance
but inside the wider one that ``data/designer/deviations.csv`` documents, with its reason;
``differs: unexplained`` otherwise (none, as tested); ``input`` for a given of the listings;
``not computed`` for an id of ``results.csv`` this module has no computation for (none, as tested).
"""

from __future__ import annotations

import csv

import numpy as np

from ..designer import design_arm, load_fruits, qready3
from ..io import data_path
from ..models import puma560, qready, thesis_pause, thesis_time
from ..models.results import thesis_results
from . import ch5
from .ch3 import fk_example, ik_example, reach_pose
from .params import reported

__all__ = [
    "COLUMNS",
    "computed_values",
    "counts",
    "counts_by_group",
    "half_unit",
    "INFERRED",
    "printed_values",
    "reach_pose_rows",
    "reproduction_rows",
    "results_rows",
    "STATUSES",
    "table_rows",
]

STATUSES = ("reproduced", "differs: explained", "differs: unexplained", "input", "not computed")
#: Columns of a row (the keys of every dict :func:`reproduction_rows` returns).
COLUMNS = (
    "id",
    "group",
    "quantity",
    "unit",
    "thesis",
    "printed",
    "computed",
    "deviation",
    "tolerance",
    "status",
    "explanation",
    "source",
)

_GROUPS = {
    "ch3.fk": "Ch. 3 forward kinematics",
    "ch3.ik": "Ch. 3 inverse kinematics",
    "ch3.t": "Ch. 3-4 listings",
    "ch3.qready": "Ch. 3-4 listings",
    "ch4.id": "Ch. 4 inverse dynamics",
    "ch5": "Ch. 5 designer",
}
#: Why a reproduced arm size of Table 5-1 is a check of the sizing rule, not of free inputs.
INFERRED = (
    "the typical tree's R and x_front are inferred from this row's printed a and d, "
    "rounded to 0.1 m (data/designer/typical_tree.csv): the cell checks the sizing "
    "rule's constant on round inputs, not independent inputs"
)
_T51_FRUIT = {"highest": "highest fruit", "lowest": "lowest fruit", "side": "side-most fruit"}


def printed_values() -> dict[str, str]:
    """The values of ``results.csv`` as printed there (text), keyed by id: the number of decimals
    the thesis printed is the precision of its number."""
    with data_path("thesis", "results.csv").open(newline="") as fh:
        rows = list(csv.reader(ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")))
    return {r[0].strip(): r[1].strip() for r in rows[1:]}


def half_unit(printed: str) -> float:
    """Half a unit of the last printed digit: ``half_unit("1.0694") == 5e-05``.

    >>> half_unit("1.0694"), half_unit("600"), half_unit("-0.0000")
    (5e-05, 0.5, 5e-05)
    """
    text = printed.strip().lstrip("+-")
    decimals = len(text.split(".", 1)[1]) if "." in text else 0
    return 0.5 * 10.0**-decimals


def _group(rid: str) -> str:
    for prefix, name in _GROUPS.items():
        if rid.startswith(prefix):
            return name
    return rid.split(".", 1)[0]


def computed_values() -> dict[str, tuple[float, str]]:
    """``{results.csv id: (value computed or used by the library, note)}`` in the csv's units."""
    out: dict[str, tuple[float, str]] = {}
    fk, ik = fk_example(), ik_example()
    t, QREADY, QREADY3 = thesis_time(), qready(), qready3()
    for j in range(6):
        out[f"ch3.fk.qreach.{j + 1}"] = (fk.qreach[j], "input of puma560ForwK")
        out[f"ch3.ik.q.{j + 1}"] = (
            ik.q_reach[-1, j],
            "q(36) of ikine along ctraj (Toolbox 7/8: constant speed)",
        )
        out[f"ch3.qready.{j + 1}"] = (QREADY[j], "the ready pose of the listings")
    for k, ax in enumerate("xyz"):
        out[f"ch3.fk.p.{ax}"] = (fk.p[-1, k], "T(1:3, 4, 36) of fkine(jtraj(qready, qreach, t))")
        out[f"ch3.ik.p.{ax}"] = (ik.T1[k, 3], "goal of puma560InverK")
        out[f"ch4.id.p.{ax}"] = (reported("ch4.id.p").value[k], "goal of puma560InverD")
    out["ch3.t.step"] = (t[1] - t[0], f"t = [0:0.056:2] has {t.size} samples")
    out["ch3.t.end"] = (
        reported("ch3.t").value[1],
        f"upper bound of the vector; its last sample is {t[-1]:.2f} s, so each motion lasts "
        f"{t[-1]:.2f} s",
    )
    out["ch3.ik.pause"] = (thesis_pause(), "pause at the fruit in the pick cycle")
    for case in ("peach", "citrus", "hedge"):
        d = design_arm(load_fruits(case))
        for key in ("a", "b", "d"):
            out[f"ch5.{case}.{key}"] = (
                getattr(d, key),
                f"design_arm(load_fruits({case!r})).{key}",
            )
        if case == "peach":
            c = d.pick_cycle()
            peak = np.abs(c.tau).max(axis=0)
            for j in range(3):
                out[f"ch5.peach.taumax.{j + 1}"] = (
                    peak[j],
                    "max |tau| over the five-fruit pick cycle",
                )
            turn = np.degrees(np.abs(c.qreach - QREADY3))
            side = [d.names.index("left"), d.names.index("right")]
            out["ch5.peach.q1.side"] = (
                turn[side, 0].max(),
                "largest joint-1 turn from the ready pose, left or right fruit",
            )
    return {k: (float(v), note) for k, (v, note) in out.items()}


def _status(dev: float, tol: float, explained: bool) -> str:
    if abs(dev) <= tol:
        return "reproduced"
    return "differs: explained" if explained else "differs: unexplained"


def results_rows() -> list[dict]:
    """One row per id of ``data/thesis/results.csv``, in file order."""
    res, printed, comp = thesis_results(), printed_values(), computed_values()
    rows = []
    for rid, r in res.items():
        base = {
            "id": rid,
            "group": _group(rid),
            "quantity": r["source"],
            "unit": r["unit"],
            "thesis": r["value"],
            "printed": printed[rid],
            "tolerance": r["tolerance"],
            "source": "data/thesis/results.csv",
        }
        if rid not in comp:
            rows.append(
                {
                    **base,
                    "computed": float("nan"),
                    "deviation": float("nan"),
                    "status": "not computed",
                    "explanation": "",
                }
            )
            continue
        value, note = comp[rid]
        dev = value - r["value"]
        status = "input" if r["tolerance"] == 0 else _status(dev, r["tolerance"], False)
        rows.append(
            {**base, "computed": value, "deviation": dev, "status": status, "explanation": note}
        )
    return rows


def reach_pose_rows() -> list[dict]:
    """The chapter-4 reach pose ``puma560InverK([0.5 0.6 0.3])`` against the chapter-3 ``qreach``
    (whose forward kinematics the thesis prints as that point), to the 4 printed decimals."""
    q = reach_pose(puma560(), reported("ch4.id.p").value)
    ref, printed = reported("ch3.fk.qreach"), printed_values()
    rows = []
    for j, (rid, value) in enumerate(zip(ref.ids, ref.value)):
        tol = half_unit(printed[rid])
        dev = float(q[j] - value)
        rows.append(
            {
                "id": f"ch4.id.qreach.{j + 1}",
                "group": "Ch. 4 inverse dynamics",
                "quantity": f"joint {j + 1} of the reach pose puma560InverK([0.5 0.6 0.3]) "
                "vs the Ch. 3 qreach",
                "unit": "rad",
                "thesis": float(value),
                "printed": printed[rid],
                "computed": float(q[j]),
                "deviation": dev,
                "tolerance": tol,
                "status": _status(dev, tol, False),
                "explanation": "ikine along ctraj from the ready pose (the listing's "
                "puma560InverK)",
                "source": "data/thesis/results.csv (ch3.fk.qreach)",
            }
        )
    return rows


def _cell_quantity(c, a_printed) -> str:
    if c.table == "5-2":
        return f"Table 5-2, fruit height row {c.row}: joint {c.column[1]} torque"
    if c.column in ("a", "d"):
        return f"Table 5-1 row {c.row}: {'arm length a' if c.column == 'a' else 'base distance d'}"
    fruit, j = c.column.rsplit("_j", 1)
    return f"Table 5-1 row {c.row} (a = {a_printed:.3f} m): {_T51_FRUIT[fruit]}, joint {j} torque"


def table_rows(cells=None) -> list[dict]:
    """One row per cell of Tables 5-1 and 5-2 (default:
    :func:`fruitarm.thesis.ch5.compare_tables`)."""
    cells = ch5.compare_tables() if cells is None else cells
    a_printed = ch5.thesis_table_5_1()["a"]
    unit_name = {"m": "m", "N*m": "N*m"}
    rows = []
    for c in cells:
        default = ch5.LENGTH if c.unit == "m" else max(ch5.REL * abs(c.thesis), ch5.ABS_TORQUE)
        explained = bool(c.reason) and c.ok
        status = _status(c.deviation, default, explained)
        rows.append(
            {
                "id": f"T{c.table}.r{c.row}.{c.column}",
                "group": f"Table {c.table}",
                "quantity": _cell_quantity(c, a_printed[c.row - 1] if c.table == "5-1" else 0.0),
                "unit": unit_name[c.unit],
                "thesis": c.thesis,
                "printed": f"{c.thesis:.3f}" if c.unit == "m" else f"{c.thesis:.0f}",
                "computed": c.reproduced,
                "deviation": c.deviation,
                "tolerance": default,
                "status": status,
                "explanation": (
                    f"{c.reason} (documented tolerance {c.tolerance:g} {c.unit})"
                    if status == "differs: explained"
                    else INFERRED
                    if c.table == "5-1" and c.column in ("a", "d")
                    else ""
                ),
                "source": f"data/thesis/table_{c.table.replace('-', '_')}.csv",
            }
        )
    return rows


def reproduction_rows() -> list[dict]:
    """Every row of the report (:data:`COLUMNS`): results.csv, the reach pose, Tables 5-1 and
    5-2."""
    return [{k: r[k] for k in COLUMNS} for r in results_rows() + reach_pose_rows() + table_rows()]


def counts(rows) -> dict[str, int]:
    """Number of rows per status (every status of :data:`STATUSES`, zeros included)."""
    out = {s: 0 for s in STATUSES}
    for r in rows:
        out[r["status"]] += 1
    return out


def counts_by_group(rows) -> dict[str, dict[str, int]]:
    """:func:`counts` per group, groups in the order they first appear."""
    groups: dict[str, list] = {}
    for r in rows:
        groups.setdefault(r["group"], []).append(r)
    return {g: counts(rs) for g, rs in groups.items()}
