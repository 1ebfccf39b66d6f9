"""Tables 5-1 and 5-2 regenerated and compared cell by cell with the thesis."""

import numpy as np
import pytest

from fruitarm.designer import design_arm, load_fruits, size_arm
from fruitarm.thesis.ch5 import (
    ABS_TORQUE,
    REL,
    compare_tables,
    documented_deviations,
    model_evidence,
    reproduce_table_5_1,
    reproduce_table_5_2,
    thesis_table_5_1,
    typical_trees,
)

CELLS = compare_tables()


@pytest.mark.parametrize("cell", CELLS, ids=[f"{c.table}:{c.row}:{c.column}" for c in CELLS])
def test_cell(cell):
    """Every cell within 3 % / 3 N m / the printed digit, or its documented tolerance."""
    assert cell.ok, cell


def test_documented_deviations_are_needed_and_exist():
    """Each listed cell is outside the default tolerance (no silent loosening, no stale rows)."""
    by_key = {(c.table, c.row, c.column): c for c in CELLS}
    doc = documented_deviations()
    assert doc
    for key, (tol, why) in doc.items():
        c = by_key[key]
        assert not c.default_ok, (key, c.deviation)
        assert abs(c.deviation) <= tol and len(why) > 20


def test_joint_2_and_3_target():
    """The issue's target: every joint-2/3 cell within 3 % or 3 N m, except the documented one."""
    bad = [
        c
        for c in CELLS
        if c.unit == "N*m"
        and not c.column.endswith("j1")
        and abs(c.deviation) > max(REL * abs(c.thesis), ABS_TORQUE)
    ]
    assert [(c.table, c.row, c.column) for c in bad] == [("5-1", 2, "side_j3")]


def test_hedge_is_row_5():
    """Table 5-2's top and bottom rows repeat row 5's highest/lowest cells, in the reproduction
    too."""
    t1, t2 = reproduce_table_5_1(), reproduce_table_5_2()
    hedge = size_arm(load_fruits("hedge"))
    assert (hedge.a, hedge.d) == pytest.approx((t1.a[4], t1.d[4]), abs=1e-12)
    i_top, i_bottom = np.argmax(t2.height), np.argmin(t2.height)
    assert np.allclose(t2.torque[i_top], t1.torque[4, 0, 1:], rtol=1e-12)
    assert np.allclose(t2.torque[i_bottom], t1.torque[4, 1, 1:], rtol=1e-12)


def test_typical_trees_reproduce_printed_a_and_d_via_the_rule():
    """The inferred trees go through the same design_arm a user calls."""
    p = thesis_table_5_1()
    for tree, a, d in zip(typical_trees(), p["a"], p["d"]):
        des = design_arm(tree)
        assert des.a == pytest.approx(a, abs=5e-3) and des.d == pytest.approx(d, abs=4e-3)


def test_side_fruit_symmetric():
    """Left and right side fruits of the typical tree give the same torques."""
    for tree in typical_trees()[:3]:
        m = design_arm(tree).max_torques()
        assert np.allclose(m["left"], m["right"], rtol=1e-9)


def test_chosen_model_is_the_best_supported():
    """Offsets, inertia scaling, motor inertia and timing: the chosen set fits best."""
    ev = model_evidence()
    best = ev.pop("chosen")
    assert best.outside == 0 and best.max_j1 < 1.0 and best.rms_j23 < 0.01
    for name, e in ev.items():
        assert e.rms_j23 > best.rms_j23 or e.max_j1 > best.max_j1, name
        assert e.rms_j23 > 1.5 * best.rms_j23 or e.max_j1 > 5 * best.max_j1, name


def test_compare_rules():
    """The book's rule table: the thesis rule hits the reported arms, the text's formula does
    not."""
    from fruitarm.thesis.ch5 import ASSUMPTIONS, compare_rules

    rows = compare_rules()
    assert len(rows) == 6 and len(ASSUMPTIONS) >= 8
    for r in rows:
        hit = abs(r.a - r.thesis_a) < 5e-3 and abs(r.d - r.thesis_d) < 5e-4
        assert hit == (r.rule == "thesis"), r
        assert r.b == pytest.approx(r.thesis_b, abs=5e-4 if r.case != "hedge" else 5e-2)
