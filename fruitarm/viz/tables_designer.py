"""Tables of the book's chapter 5 (the Fruit Picking Arm Designer), without pandas: each builder
takes the designer's results and returns a :class:`fruitarm.viz.tables.Table` (HTML with its
caption in Jupyter and the book, aligned plain text for nbval). Cells are formatted here, once.
"""

from __future__ import annotations

import numpy as np

from .tables import Table, fmt

__all__ = [
    "assumptions_table",
    "coverage_table",
    "design_table",
    "deviation_table_5_1",
    "documented_table",
    "evidence_table",
    "maxima_table",
    "motor_sizing_table",
    "printed_table_5_1",
    "rules_table",
    "table_5_1",
    "table_5_2",
]

_T51_FRUITS = ("highest", "lowest", "side")
_T51_HEAD = tuple(f"{f.capitalize()} J{j}" for f in _T51_FRUITS for j in (1, 2, 3))


def _torque(x, digits: int = 1) -> str:
    return "-" if not np.isfinite(x) else fmt(x, digits)


def design_table(design, caption: str) -> Table:
    """The five fruits (m, tree frame), the peak torque of picking each (N m) and the lowest
    elbow height during its pick (m; negative: below the ground)."""
    rows = []
    for name, p, tq, z in zip(
        design.names, design.points(), design.max_torque_array(), design.lowest_elbow()
    ):
        rows.append((name, *(fmt(v, 3) for v in p), *(_torque(v) for v in tq), _torque(z, 2)))
    return Table(
        caption,
        (
            "fruit",
            "x (m)",
            "y (m)",
            "z (m)",
            "joint 1 (N m)",
            "joint 2 (N m)",
            "joint 3 (N m)",
            "lowest elbow z (m)",
        ),
        tuple(rows),
    )


def rules_table(rows, caption: str) -> Table:
    """a, b, d (m) of each case under each sizing rule
    (:func:`fruitarm.thesis.ch5.compare_rules`) next to the thesis's."""
    out = tuple(
        (
            r.case,
            r.rule,
            fmt(r.a, 3),
            fmt(r.b, 3),
            fmt(r.d, 3),
            fmt(r.thesis_a, 3),
            fmt(r.thesis_b, 3),
            fmt(r.thesis_d, 3),
        )
        for r in rows
    )
    return Table(
        caption,
        ("case", "rule", "a (m)", "b (m)", "d (m)", "thesis a", "thesis b", "thesis d"),
        out,
    )


def assumptions_table(assumptions, caption: str) -> Table:
    """What the reproduction infers: (topic, choice, evidence) triples
    (:data:`fruitarm.thesis.ch5.ASSUMPTIONS`)."""
    return Table(
        caption,
        ("assumption", "choice", "evidence"),
        tuple(tuple(map(str, a)) for a in assumptions),
    )


def evidence_table(evidence: dict, caption: str) -> Table:
    """How each model variant reproduces the tables
    (:func:`fruitarm.thesis.ch5.model_evidence`)."""
    rows = tuple(
        (name, f"{100 * e.rms_j23:.1f}", fmt(e.max_j1, 1), str(e.outside))
        for name, e in evidence.items()
    )
    return Table(
        caption,
        (
            "model",
            "RMS deviation, joints 2-3 (%)",
            "max |deviation|, joint 1 (N m)",
            "torque cells outside 3 % / 3 N m",
        ),
        rows,
    )


def table_5_1(t51, caption: str) -> Table:
    """Table 5-1 as regenerated (:class:`~fruitarm.thesis.ch5.Table51`): a, d (m),
    peak torques (N m, one decimal) per fruit and joint."""
    rows = tuple(
        (fmt(a, 3), fmt(d, 3), *(_torque(x) for x in T.ravel()))
        for a, d, T in zip(t51.a, t51.d, t51.torque)
    )
    return Table(caption, ("a (m)", "d (m)", *_T51_HEAD), rows)


def printed_table_5_1(printed: dict, caption: str) -> Table:
    """Table 5-1 as printed (``data/thesis/table_5_1.csv``, torques in whole N m)."""
    cols = [f"{f}_j{j}" for f in _T51_FRUITS for j in (1, 2, 3)]
    rows = tuple(
        (fmt(a, 3), fmt(d, 3), *(fmt(printed[c][i], 0) for c in cols))
        for i, (a, d) in enumerate(zip(printed["a"], printed["d"]))
    )
    return Table(caption, ("a (m)", "d (m)", *_T51_HEAD), rows)


def _deviation(c) -> str:
    if c.unit == "m":
        s = f"{1000 * c.deviation:+.1f} mm"
    elif c.thesis == 0:
        s = f"{c.deviation:+.1f} N m"
    else:
        s = f"{100 * c.relative:+.1f} %"
    return s.replace("+0.0", "0.0").replace("-0.0 ", "0.0 ") + (" *" if c.reason else "")


def deviation_table_5_1(cells, caption: str) -> Table:
    """Table 5-1, reproduced - thesis, cell by cell: mm for a and d, % for torques (N m where
    the thesis prints 0); ``*`` marks the cells documented in ``data/designer/deviations.csv``."""
    by = {(c.row, c.column): c for c in cells if c.table == "5-1"}
    cols = ["a", "d"] + [f"{f}_j{j}" for f in _T51_FRUITS for j in (1, 2, 3)]
    n = max(r for r, _ in by)
    rows = tuple((str(i), *(_deviation(by[(i, c)]) for c in cols)) for i in range(1, n + 1))
    return Table(caption, ("row", "a", "d", *_T51_HEAD), rows)


def table_5_2(t52, printed: dict, cells, caption: str) -> Table:
    """Table 5-2 reproduced next to the printed one: per fruit height (m) the peak torques of
    joints 2 and 3 (N m), the thesis's values and the relative deviation."""
    by = {(c.row, c.column): c for c in cells if c.table == "5-2"}
    rows = []
    for i, h in enumerate(t52.height):
        cells_i = []
        for k, col in enumerate(("j2", "j3")):
            c = by[(i + 1, col)]
            cells_i += [fmt(t52.torque[i, k], 1), fmt(printed[col][i], 0), _deviation(c)]
        rows.append((fmt(h, 1), *cells_i))
    return Table(
        caption,
        (
            "height (m)",
            "J2 reproduced",
            "J2 thesis",
            "J2 deviation",
            "J3 reproduced",
            "J3 thesis",
            "J3 deviation",
        ),
        tuple(rows),
    )


def motor_sizing_table(ms, caption: str) -> Table:
    """Motor sizing per joint (:class:`~fruitarm.designer.motors.MotorSizing`): joint side and
    motor side through the gear ratio."""
    rows = tuple(
        (
            f"Joint {j + 1}",
            fmt(ms.peak_torque[j], 1),
            fmt(ms.rms_torque[j], 1),
            fmt(ms.peak_speed[j], 2),
            fmt(ms.peak_power[j], 0),
            fmt(ms.gear[j], 2),
            fmt(ms.motor_peak_torque[j], 2),
            fmt(ms.motor_rms_torque[j], 2),
            fmt(ms.motor_peak_rpm[j], 0),
        )
        for j in range(len(ms.peak_torque))
    )
    return Table(
        caption,
        (
            "",
            "peak (N m)",
            "RMS (N m)",
            "peak speed (rad/s)",
            "peak power (W)",
            "|G|",
            "motor peak (N m)",
            "motor RMS (N m)",
            "motor speed (rpm)",
        ),
        rows,
    )


def coverage_table(named: dict, caption: str) -> Table:
    """Canopy coverage: ``{canopy name: Coverage}`` -> fruits, % reached within the joint
    limits, % reached with the elbow above ground, peak torque of each joint over the canopy."""
    rows = []
    for name, cov in named.items():
        peak = cov.peak_over_canopy()
        rows.append(
            (
                name,
                str(len(cov.points)),
                f"{100 * cov.fraction:.1f}",
                f"{100 * cov.fraction_clear:.1f}",
                *(_torque(p, 0) for p in peak),
            )
        )
    return Table(
        caption,
        (
            "canopy",
            "fruits",
            "reached (%)",
            "reached, elbow above ground (%)",
            "peak J1 (N m)",
            "peak J2 (N m)",
            "peak J3 (N m)",
        ),
        tuple(rows),
    )


def documented_table(cells, caption: str) -> Table:
    """The cells outside the default tolerance with their documented reason
    (``data/designer/deviations.csv``): table, row, column, reproduced, thesis, reason."""
    rows = []
    for c in cells:
        if c.reason:
            d = 3 if c.unit == "m" else 1
            rows.append(
                (
                    c.table,
                    str(c.row),
                    c.column,
                    fmt(c.reproduced, d + 1),
                    fmt(c.thesis, d),
                    f"{c.tolerance:g}",
                    c.reason,
                )
            )
    return Table(
        caption,
        ("table", "row", "column", "reproduced", "thesis", "documented tolerance", "reason"),
        tuple(rows),
    )


def maxima_table(t51, printed: dict, caption: str) -> Table:
    """For each arm of Table 5-1, the fruit whose pick needs the largest torque of each joint,
    reproduced and printed (the thesis sets these cells in italics); joint-1 ties at 0 excluded."""
    rows = []
    for i, a in enumerate(printed["a"]):
        cells = [fmt(a, 3)]
        for j in range(3):
            ours = _T51_FRUITS[int(np.argmax(t51.torque[i, :, j]))]
            theirs = _T51_FRUITS[
                int(np.argmax([printed[f"{f}_j{j + 1}"][i] for f in _T51_FRUITS]))
            ]
            cells += [ours, theirs]
        rows.append(tuple(cells))
    return Table(
        caption,
        (
            "a (m)",
            "J1 reproduced",
            "J1 thesis",
            "J2 reproduced",
            "J2 thesis",
            "J3 reproduced",
            "J3 thesis",
        ),
        tuple(rows),
    )
