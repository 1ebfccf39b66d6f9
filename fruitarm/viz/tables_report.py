"""Tables of the book's review, reproduction report and validation appendix, without pandas: each
builder returns a :class:`fruitarm.viz.tables.Table` (HTML with its caption, aligned plain text
for nbval). Numbers are rounded here, once, so stored outputs are deterministic.
"""

from __future__ import annotations

import math

from ..thesis.report_rows import STATUSES
from .tables import Table, fmt

__all__ = [
    "agreement_table",
    "counts_table",
    "differences_table",
    "harvesting_table",
    "reproduction_table",
    "timing_table",
]


def harvesting_table(t: dict, caption: str) -> Table:
    """The reviewed harvesting manipulators, from
    ``read_table(data/thesis/harvesting_manipulators.csv)``."""
    rows = tuple(
        (m, dev, crop, j, str(int(dof)), act, fig)
        for m, dev, crop, j, dof, act, fig in zip(
            t["manipulator"],
            t["developer"],
            t["crop"],
            t["joints"],
            t["dof"],
            t["actuation"],
            t["figure"],
        )
    )
    return Table(
        caption,
        ("manipulator", "developed by", "crop", "joints", "DOF", "actuation", "thesis figure"),
        rows,
    )


def _digits(printed: str) -> int:
    text = printed.strip().lstrip("+-")
    return len(text.split(".", 1)[1]) if "." in text else 0


def _shown(r) -> tuple[str, str]:
    """(ours, deviation) of a report row, ours to one more digit than printed (1 to 6 decimals)."""
    shown = min(max(_digits(r["printed"]) + 1, 1), 6)
    computed = "-" if math.isnan(r["computed"]) else fmt(r["computed"], shown)
    dev = "-" if math.isnan(r["deviation"]) else fmt(r["deviation"], shown + 1)
    return computed, dev


def _printed(r) -> str:
    """The thesis's value as printed, cut to six decimals (``-0.7853981633974483`` of qready)."""
    return r["printed"] if _digits(r["printed"]) <= 6 else fmt(r["thesis"], 6)


def reproduction_table(rows, caption: str, notes: bool = False) -> Table:
    """One line per reported number (:func:`fruitarm.thesis.report_rows.reproduction_rows`): the
    quantity and its unit, the thesis's value as printed, ours to one more digit than printed (at
    least one decimal, at most six), the deviation, the tolerance and the status; ``notes`` adds
    the
    explanation of every row (long: the documented evidence, and for the arm sizes of Table 5-1
    that their inputs were inferred from them)."""
    out = []
    for r in rows:
        computed, dev = _shown(r)
        tol = "given" if r["status"] == "input" else f"{r['tolerance']:g}"
        line = (
            r["id"],
            f"{r['quantity']} [{r['unit']}]",
            _printed(r),
            computed,
            dev,
            tol,
            r["status"],
        )
        out.append(line + ((r["explanation"],) if notes else ()))
    head = ("id", "quantity [unit]", "thesis", "this book", "deviation", "tolerance", "status")
    return Table(caption, head + (("explanation",) if notes else ()), tuple(out))


def differences_table(rows, caption: str) -> Table:
    """The rows that differ from the thesis, each with its documented explanation."""
    out = []
    for r in rows:
        if r["status"].startswith("differs"):
            computed, dev = _shown(r)
            out.append(
                (r["id"], r["printed"], computed, dev, f"{r['tolerance']:g}", r["explanation"])
            )
    return Table(
        caption, ("id", "thesis", "this book", "deviation", "tolerance", "explanation"), tuple(out)
    )


def counts_table(by_group: dict, caption: str, statuses=None) -> Table:
    """Rows per status for each group (:func:`fruitarm.thesis.report_rows.counts_by_group`) and
    in total."""

    statuses = STATUSES if statuses is None else statuses
    total = {s: sum(c[s] for c in by_group.values()) for s in statuses}
    rows = [
        (g, *(str(c[s]) for s in statuses), str(sum(c[s] for s in statuses)))
        for g, c in by_group.items()
    ]
    rows.append(("all", *(str(total[s]) for s in statuses), str(sum(total.values()))))
    return Table(caption, ("group", *statuses, "rows"), tuple(rows))


def _bounded(x: float, floor: float | None) -> str:
    return f"< {floor:g}" if floor is not None and x < floor else f"{x:.1e}"


def agreement_table(
    results: dict, caption: str, units: dict | None = None, floor: float | None = None
) -> Table:
    """Max |difference| per quantity (rows) and model (columns): ``{model: {quantity: float}}``.

    floor: values below it show as ``< floor`` (round-off differs between machines; the exact
    values belong in an output that nbval ignores)."""
    models = list(results)
    quantities = list(results[models[0]])
    rows = tuple(
        (q, *([units[q]] if units else []), *(_bounded(results[m][q], floor) for m in models))
        for q in quantities
    )
    return Table(caption, ("quantity", *(["unit"] if units else []), *models), rows)


def timing_table(timing: dict, caption: str, names=("fruitarm", "Pinocchio loop")) -> Table:
    """``{name: (ours s, reference s)}`` -> ms each and the ratio reference / ours."""
    rows = tuple(
        (k, f"{1e3 * a:.2f}", f"{1e3 * b:.2f}", f"{b / a:.1f}") for k, (a, b) in timing.items()
    )
    return Table(
        caption,
        ("", f"{names[0]} (ms)", f"{names[1]} (ms)", f"ratio {names[1]} / {names[0]}"),
        rows,
    )
