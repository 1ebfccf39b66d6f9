"""Tables 5-1 and 5-2 regenerated, and the cell-by-cell comparison with the thesis.

**Inferred inputs** (the thesis prints no coordinates for them):

- the *typical trees* of Figure 5-12 (``data/designer/typical_tree.csv``): radius ``R`` and
  front-fruit depth ``x_front`` per row, from the printed ``a`` and ``d`` through the sizing rule
  (``R = a / 0.9597``, ``x_front = d - a/sqrt 2``), rounded to 0.1 m; the highest, lowest and
  side fruits on the trunk's plane ``x = 0`` at ``z = 2R, 0, R`` and ``y = 0, 0, -/+R`` (zero
  joint-1 torque for the highest and lowest fruit needs ``y = 0``; ``x = 0`` is what the
  joint-2/3 torques select: on the hedge, whose top and bottom rows repeat row 5's highest and
  lowest cells, the fruits 0.1 m nearer or farther put joint 2 up to 6 % and joint 3 up to 15 %
  off the printed values, against 0.2 % and 0.6 % at x = 0);
- the hedge of Table 5-2: the fruits at each height on the hedge plane of ``data/trees/hedge.yaml``
  (``x = 0, y = 0``);
- the trajectory timing: the thesis's ``t = [0:0.056:2]`` (1.96 s per leg), not 2 s (peak
  torques ~1 % lower) nor 2.1 s (~5 %); the ready pose: the thesis's ``qready``.

The arm model is :func:`fruitarm.designer.arm.scaled_arm`'s default. :func:`compare_tables` lists
every cell with the reproduced value, the thesis's, the deviation and the tolerance that applies:
3 % or 3 N m (the larger) for torques, half a unit of the last printed digit (5e-4 m) for a and
d, unless ``data/designer/deviations.csv`` documents the cell with a wider tolerance and the
evidence for it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..designer.arm import scaled_arm
from ..designer.cycle import peak_torques, solve_reach
from ..designer.fruits import FruitSet, load_fruits
from ..designer.sizing import Sizing, size_arm
from ..io import data_path, read_table
from ..models import thesis_time
from ..models.results import thesis_results

__all__ = [
    "ABS_TORQUE",
    "ASSUMPTIONS",
    "Cell",
    "cells_summary",
    "compare_rules",
    "compare_tables",
    "documented_deviations",
    "Evidence",
    "LENGTH",
    "model_evidence",
    "REL",
    "reproduce_table_5_1",
    "reproduce_table_5_2",
    "RuleRow",
    "T51_COLUMNS",
    "T51_FRUITS",
    "T52_COLUMNS",
    "Table51",
    "Table52",
    "thesis_table_5_1",
    "thesis_table_5_2",
    "tree_peaks",
    "typical_tree",
    "typical_trees",
    "variants",
]

#: Fruits of Table 5-1 (the side-most fruit is the worse of left and right) and joints.
T51_FRUITS = ("highest", "lowest", "side")
T51_COLUMNS = ("a", "d") + tuple(f"{f}_j{j}" for f in T51_FRUITS for j in (1, 2, 3))
T52_COLUMNS = ("j2", "j3")
#: Default tolerances: torques max(REL * |thesis|, ABS_TORQUE) N m; lengths LENGTH m.
REL, ABS_TORQUE, LENGTH = 0.03, 3.0, 5e-4
_NM = "N*m"


def typical_tree(radius: float, x_front: float) -> FruitSet:
    """The typical tree of Figure 5-12 as inferred (module doc): five fruits (m, tree frame)."""
    R, xf = float(radius), float(x_front)
    return FruitSet(
        highest=np.array([0.0, 0.0, 2 * R]),
        lowest=np.array([0.0, 0.0, 0.0]),
        left=np.array([0.0, -R, R]),
        right=np.array([0.0, R, R]),
        front=np.array([xf, 0.0, R]),
    )


def typical_trees() -> list[FruitSet]:
    """The ten typical trees of Table 5-1, from ``data/designer/typical_tree.csv``."""
    t = read_table(data_path("designer", "typical_tree.csv"), {"radius": "m", "x_front": "m"})
    return [typical_tree(R, xf) for R, xf in zip(t["radius"], t["x_front"])]


class Table51(NamedTuple):
    """Regenerated Table 5-1: ``a``, ``d`` (10,) m and ``torque`` (10, 3, 3) N m indexed
    [row, fruit (highest, lowest, side), joint]."""

    a: np.ndarray
    d: np.ndarray
    torque: np.ndarray

    def column(self, name: str) -> np.ndarray:
        """A column of the printed table by its CSV name (``a``, ``d``, ``side_j3`` ...)."""
        if name in ("a", "d"):
            return getattr(self, name)
        fruit, j = name.rsplit("_j", 1)
        return self.torque[:, T51_FRUITS.index(fruit), int(j) - 1]


class Table52(NamedTuple):
    """Regenerated Table 5-2: ``height`` (7,) m and ``torque`` (7, 2) N m of joints 2 and 3."""

    height: np.ndarray
    torque: np.ndarray

    def column(self, name: str) -> np.ndarray:
        return self.torque[:, T52_COLUMNS.index(name)]


def tree_peaks(fruits: FruitSet, t=None, **arm_kw) -> tuple[Sizing, np.ndarray]:
    """Sizing and peak torques (5, 3) N m of one tree's five fruits."""
    s = size_arm(fruits)
    robot = scaled_arm(s.a, s.b, s.d, **arm_kw)
    q = solve_reach(robot, fruits.array()).q
    return s, peak_torques(robot, q, thesis_time() if t is None else t)


def reproduce_table_5_1(t=None, trees=None, **arm_kw) -> Table51:
    """Regenerate Table 5-1 for the typical trees (default :func:`typical_trees`)."""
    trees = typical_trees() if trees is None else trees
    a, d, out = [], [], []
    for tree in trees:
        s, pk = tree_peaks(tree, t, **arm_kw)
        a.append(s.a)
        d.append(s.d)
        out.append(np.stack([pk[0], pk[1], np.fmax(pk[2], pk[3])]))
    return Table51(np.array(a), np.array(d), np.array(out))


def reproduce_table_5_2(heights=None, t=None, **arm_kw) -> Table52:
    """Regenerate Table 5-2: the hedge arm picking a fruit at each height of the hedge plane.

    heights: (H,) m, default the printed ones (``data/thesis/table_5_2.csv``).
    """
    hedge = load_fruits("hedge")
    if heights is None:
        heights = thesis_table_5_2()["height"]
    h = np.asarray(heights, dtype=float)
    s = size_arm(hedge)
    robot = scaled_arm(s.a, s.b, s.d, **arm_kw)
    pts = np.column_stack([np.full_like(h, hedge.highest[0]), np.zeros_like(h), h])
    pk = peak_torques(robot, solve_reach(robot, pts).q, thesis_time() if t is None else t)
    return Table52(h, pk[:, 1:])


def thesis_table_5_1() -> dict[str, np.ndarray]:
    """The printed Table 5-1 (``data/thesis/table_5_1.csv``), columns as :data:`T51_COLUMNS`."""
    units = {"a": "m", "d": "m", **{c: _NM for c in T51_COLUMNS[2:]}}
    return read_table(data_path("thesis", "table_5_1.csv"), units)


def thesis_table_5_2() -> dict[str, np.ndarray]:
    """The printed Table 5-2 (``data/thesis/table_5_2.csv``): height, j2, j3."""
    return read_table(data_path("thesis", "table_5_2.csv"), {"height": "m", "j2": _NM, "j3": _NM})


def documented_deviations() -> dict[tuple[str, int, str], tuple[float, str]]:
    """``{(table, row, column): (tolerance, reason)}`` from ``data/designer/deviations.csv``."""
    t = read_table(data_path("designer", "deviations.csv"))
    return {
        (str(tb), int(r), str(c)): (float(tol), str(why))
        for tb, r, c, tol, why in zip(
            t["table"], t["row"], t["column"], t["tolerance"], t["reason"]
        )
    }


class Cell(NamedTuple):
    """One compared cell: ``table`` ("5-1"/"5-2"), ``row`` (1-based), ``column`` (CSV name),
    ``reproduced``, ``thesis``, ``deviation`` (reproduced - thesis), ``relative`` (deviation /
    |thesis|, NaN for 0), ``unit``, ``tolerance``, ``ok`` (|deviation| <= tolerance),
    ``default_ok`` (within the default tolerance) and ``reason`` (the documented explanation,
    or "")."""

    table: str
    row: int
    column: str
    reproduced: float
    thesis: float
    deviation: float
    relative: float
    unit: str
    tolerance: float
    ok: bool
    default_ok: bool
    reason: str


def _cell(table, row, col, got, ref, unit, documented) -> Cell:
    dev = float(got - ref)
    rel = dev / abs(ref) if ref != 0 else float("nan")
    default = LENGTH if unit == "m" else max(REL * abs(ref), ABS_TORQUE)
    tol, why = documented.get((table, row, col), (default, ""))
    return Cell(
        table,
        row,
        col,
        float(got),
        float(ref),
        dev,
        rel,
        unit,
        tol,
        abs(dev) <= tol,
        abs(dev) <= default,
        why,
    )


def compare_tables(t=None, **arm_kw) -> list[Cell]:
    """Every cell of Tables 5-1 and 5-2: reproduced / thesis / deviation (see module doc)."""
    doc = documented_deviations()
    cells = []
    r1, p1 = reproduce_table_5_1(t, **arm_kw), thesis_table_5_1()
    for col in T51_COLUMNS:
        unit = "m" if col in ("a", "d") else _NM
        for i, (got, ref) in enumerate(zip(r1.column(col), p1[col])):
            cells.append(_cell("5-1", i + 1, col, got, ref, unit, doc))
    p2 = thesis_table_5_2()
    r2 = reproduce_table_5_2(p2["height"], t, **arm_kw)
    for col in T52_COLUMNS:
        for i, (got, ref) in enumerate(zip(r2.column(col), p2[col])):
            cells.append(_cell("5-2", i + 1, col, got, ref, _NM, doc))
    return cells


def cells_summary(cells: list[Cell]) -> dict[str, object]:
    """Counts and worst cells: ``n``, ``within_default``, ``documented``, ``failing`` and the
    largest relative torque deviation among cells within the default tolerance."""
    tq = [c for c in cells if c.unit == _NM and c.thesis != 0]
    return {
        "n": len(cells),
        "within_default": sum(c.default_ok for c in cells),
        "documented": [c for c in cells if c.reason],
        "failing": [c for c in cells if not c.ok],
        "max_rel_torque": max((abs(c.relative) for c in tq if c.default_ok), default=0.0),
    }


class Evidence(NamedTuple):
    """How well one model variant reproduces the tables (undocumented torque cells only):
    ``rms_j23`` RMS relative deviation of the joint-2/3 cells, ``max_j1`` largest |deviation| of
    a joint-1 cell (N m), ``outside`` number of torque cells outside the default tolerance."""

    rms_j23: float
    max_j1: float
    outside: int


def _evidence(cells: list[Cell]) -> Evidence:
    tq = [c for c in cells if c.unit == _NM and not c.reason]
    j1 = [c for c in tq if c.column.endswith("j1")]
    j23 = [c for c in tq if not c.column.endswith("j1")]
    rms = float(np.sqrt(np.mean([(c.deviation / abs(c.thesis)) ** 2 for c in j23])))
    return Evidence(rms, max(abs(c.deviation) for c in j1), sum(not c.default_ok for c in tq))


def variants() -> dict[str, dict]:
    """Alternative assumptions, as keyword arguments of :func:`compare_tables`: each differs from
    the reproduction's choice in one respect (offsets, inertia scaling, motor inertia, timing)."""
    t = thesis_time()
    return {
        "chosen": {},
        "Puma offsets kept (d2, a3, rz2)": {"offsets": "puma"},
        "inertia k^3 about every axis": {"inertia": "cube"},
        "no motor inertia": {"motors": False},
        "2 s per leg (36 samples)": {"t": np.linspace(0.0, 2.0, t.size)},
        "2.1 s per leg (36 samples)": {"t": np.linspace(0.0, 2.1, t.size)},
    }


def model_evidence() -> dict[str, Evidence]:
    """:class:`Evidence` for each of :func:`variants`: why the arm model and timing are chosen."""
    return {name: _evidence(compare_tables(**kw)) for name, kw in variants().items()}


class RuleRow(NamedTuple):
    """One tree under one sizing rule: reproduced ``a, b, d`` (m) and the thesis's (m)."""

    case: str
    rule: str
    a: float
    b: float
    d: float
    thesis_a: float
    thesis_b: float
    thesis_d: float


def compare_rules(cases=("peach", "citrus", "hedge")) -> list[RuleRow]:
    """Both sizing rules (the reproducing one and the text's literal formula) for the reported
    cases, next to the thesis's a, b, d (``data/thesis/results.csv``)."""
    res = thesis_results()
    rows = []
    for case in cases:
        f = load_fruits(case)
        ref = [res[f"ch5.{case}.{k}"]["value"] for k in ("a", "b", "d")]
        for rule in ("thesis", "text"):
            s = size_arm(f, rule=rule)
            rows.append(RuleRow(case, rule, s.a, s.b, s.d, *ref))
    return rows


#: What the reproduction had to infer, its value and the evidence (for the book's report; the
#: numbers behind "fits better" are :func:`model_evidence` and :func:`compare_tables`).
ASSUMPTIONS = (
    (
        "sizing constant",
        "a = R / sqrt(5/2 - sqrt 2) = 0.959683 R",
        "the fully extended arm 2a reaches R off-axis one link length deeper than the front "
        "fruit; "
        "every printed three-decimal a and d of peach, citrus, hedge and rows 5-10 follows, "
        "except row 9's d; the rounded 0.96 misses the peach's d and row 7's d",
    ),
    (
        "base distance",
        "d = x_front + a / sqrt 2",
        "the ready pose's horizontal reach; holds for every reported case",
    ),
    (
        "typical-tree fruits",
        "highest (0, 0, 2R), lowest (0, 0, 0), sides (0, -/+R, R), front (x_front, 0, R)",
        "zero joint-1 torque for highest and lowest needs y = 0; x = 0 is the depth the joint-2/3 "
        "torques select (module docstring)",
    ),
    (
        "typical-tree sizes",
        "R and x_front of data/designer/typical_tree.csv (0.1 m steps)",
        "R = a / 0.9597 and x_front = d - a / sqrt 2 of the printed rows, rounded",
    ),
    (
        "arm offsets",
        "none: no shoulder offset d2, no elbow offset a3, no lateral CoG of link 2",
        "joint 1 prints 0 for the highest and lowest fruit; the Puma's offsets make it "
        "carry torque",
    ),
    (
        "inertia scaling",
        "k^3 about the axes across each link, k about its own long axis",
        "the suspension model (eq. 5-1) with the cross-section kept; fits Table 5-1's "
        "joint-1 column, "
        "k^3 about every axis over-predicts it",
    ),
    (
        "motors",
        "the Puma's rotor inertia Jm G^2 kept, no friction",
        "without the rotor inertia the joint-2/3 cells fall systematically low",
    ),
    (
        "trajectory timing",
        "jtraj over the thesis's t = [0:0.056:2] (1.96 s per leg) from qready",
        "2 s or 2.1 s per leg fit worse (joint 1 most of all)",
    ),
    (
        "pick cycle",
        "approach 36 samples, pause round(1 s / 0.056 s) = 18 samples, return 36 samples",
        "'pauses for a second' (Ch. 3); 5.04 s per pick ('almost 5 seconds'), 25.2 s for five",
    ),
    (
        "hedge fruits",
        "on the hedge plane x = 0, y = 0, at the printed heights",
        "Table 5-2's top and bottom rows repeat Table 5-1 row 5's highest and lowest cells",
    ),
)
