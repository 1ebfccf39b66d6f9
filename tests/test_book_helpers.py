"""The helpers the book's chapters 2, 5, 6, the reproduction report and the validation appendix
call: equations, tables, designer scenes and the review data."""

import numpy as np
import pytest
import sympy as sp

from fruitarm.designer import design_arm, load_fruits
from fruitarm.designer.motors import motor_sizing
from fruitarm.io import data_path, read_table
from fruitarm.models.results import thesis_results
from fruitarm.thesis import ch5 as rp
from fruitarm.thesis import report_rows
from fruitarm.viz import meshcat as mc
from fruitarm.viz import scenes
from fruitarm.viz import tables_designer as td
from fruitarm.viz import tables_report as tr
from fruitarm.viz.latex import Equations


@pytest.fixture(scope="module")
def peach():
    d = design_arm(load_fruits("peach"))
    return d, d.pick_cycle()


# ----------------------------------------------------------------------------- review data
def test_harvesting_manipulators_data():
    t = read_table(data_path("thesis", "harvesting_manipulators.csv"), {"dof": "1"})
    names = list(t["manipulator"])
    assert names[:5] == [
        "MAGALI",
        "Harrell citrus robot",
        "Sivaraman citrus manipulator",
        "Kubota orange harvester",
        "Okayama tomato harvester",
    ]
    for joints, dof, src in zip(t["joints"], t["dof"], t["source"]):
        assert src.startswith(("Ch. 2:", "Ch. 3:"))
        if "R" in joints and "(" not in joints:  # "2 R + 1 P": the counts add up to the DOF
            assert sum(int(p.split()[0]) for p in joints.split("+")) == dof, joints
        else:
            assert joints.startswith(str(int(dof))), joints
    table = tr.harvesting_table(t, "Review of harvesting manipulators (thesis chapter 2).")
    assert len(table.rows) == len(names) and table.rows[4][4] == "7"


# ----------------------------------------------------------------------------- equations
def test_equations_latex_and_text():
    q = sp.Symbol("q1")
    e = Equations((r"\tau_1", 0.123456789 * sp.cos(q), "2-7"), ("x", r"\alpha", None), digits=3)
    assert (
        e._repr_latex_()
        == r"$$\begin{aligned}\tau_1 &= 0.123 \cos{\left(q_{1} \right)} && \text{(2-7)} \\ "
        r"x &= \alpha\end{aligned}$$"
    )
    assert repr(e) == "tau1 = 0.123*cos(q1)   (2-7)\nx = \\alpha"
    with pytest.raises(ValueError, match="at least one"):
        Equations()
    with pytest.raises(ValueError, match="row 0 must be a tuple"):
        Equations(("x", 1))
    with pytest.raises(ValueError, match="digits must be"):
        Equations(("x", 1, None), digits=0)
    with pytest.raises(ValueError, match="split must be"):
        Equations(("x", 1, None), split="rows")
    with pytest.raises(ValueError, match="wrap must be"):
        Equations(("x", 1, None), wrap=0)


def test_equations_collect_split_wrap():
    x, y, qd1, qdd2 = sp.symbols("x y qd1 qdd2")
    e = Equations(
        (r"\tau", sp.Matrix([x * qdd2 + y * qdd2 + qd1**2 * x, 2 * qd1]), "2-7"),
        collect=[qdd2, qd1**2],
        split="joints",
        wrap=1,
    )
    assert repr(e) == "(tau)1 = qd1**2*x + qdd2*(x + y)   (2-7)\n(tau)2 = 2*qd1"
    tex = e._repr_latex_()
    assert (
        r"\left(\tau\right)_1 &= \dot{q}_{1}^{2} x && \text{(2-7)} \\ &\quad + \ddot{q}_{2} "
        r"\left(x + y\right)" in tex
    )
    v = Equations(("v", sp.Matrix([x, 0, y]), None), split="xyz")
    assert [r[0] for r in v.rows] == [
        r"\left(v\right)_x",
        r"\left(v\right)_y",
        r"\left(v\right)_z",
    ]
    f = Equations(("G", 224.86 * x + 0.5 * x * y, None), collect=[x])
    assert repr(f) == "G = x*(0.5*y + 224.86)"


# ----------------------------------------------------------------------------- tables
def test_designer_tables(peach):
    d, c = peach
    t = td.design_table(d, "Peach.")
    assert [r[0] for r in t.rows] == list(d.names)
    assert t.rows[1][5] == f"{d.max_torque_array()[1, 1]:.1f}"
    assert float(t.rows[1][-1]) < 0  # the lowest peach: elbow below ground
    m = td.motor_sizing_table(motor_sizing(c, robot=d.robot), "Motors.")
    assert m.rows[1][1] == f"{np.abs(c.tau[:, 1]).max():.1f}"
    rules = td.rules_table(rp.compare_rules(), "Rules.")
    assert [r[:2] for r in rules.rows[:2]] == [("peach", "thesis"), ("peach", "text")]
    peach_a = f"{thesis_results()['ch5.peach.a']['value']:.3f}"  # printed 1.651
    assert rules.rows[0][2] == rules.rows[0][5] == peach_a


def test_table_5_1_and_5_2_builders():
    cells = rp.compare_tables()
    t51, p51 = rp.reproduce_table_5_1(), rp.thesis_table_5_1()
    ours, theirs = td.table_5_1(t51, "Table 5-1."), td.printed_table_5_1(p51, "Table 5-1 printed.")
    assert len(ours.rows) == len(theirs.rows) == 10 and len(ours.header) == 11
    assert (
        theirs.rows[1][-1] == f"{p51['side_j3'][1]:.0f}"
        and ours.rows[1][-1] == f"{t51.torque[1, 2, 2]:.1f}"
    )
    dev = td.deviation_table_5_1(cells, "Deviations.")
    starred = sum(cell.endswith("*") for row in dev.rows for cell in row)
    assert starred == len(rp.documented_deviations())
    assert dev.rows[1][-1].startswith("+12.6 %")
    t52 = td.table_5_2(rp.reproduce_table_5_2(), rp.thesis_table_5_2(), cells, "Table 5-2.")
    assert [r[0] for r in t52.rows] == ["3.0", "2.5", "2.0", "1.5", "1.0", "0.5", "0.0"]
    assert t52.rows[0][2] == f"{rp.thesis_table_5_2()['j2'][0]:.0f}"


def test_report_tables():
    rows = report_rows.reproduction_rows()
    t = tr.reproduction_table(rows, "Reproduction report.")
    assert len(t.rows) == len(rows) and len(t.header) == 7
    fk = next(r for r in t.rows if r[0] == "ch3.fk.p.x")
    assert (
        fk[1].endswith("[m]")
        and fk[2] == report_rows.printed_values()["ch3.fk.p.x"]
        and fk[6] == "reproduced"
    )
    assert fk[3] == "0.49999"  # ours, one digit more than printed
    ready = next(r for r in t.rows if r[0] == "ch3.qready.2")
    assert ready[2] == "-0.785398" and ready[5] == "given" and ready[6] == "input"
    noted = tr.reproduction_table(rows, "Reproduction report.", notes=True)
    side = next(r for r in noted.rows if r[0] == "T5-1.r2.side_j3")
    assert side[6] == "differs: explained" and "one-digit slip" in side[7]
    diff = tr.differences_table(rows, "Differences.")
    assert len(diff.rows) == report_rows.counts(rows)["differs: explained"]
    assert (
        diff.rows[-1][:3] == ("T5-1.r2.side_j3", "235", "264.6")
        and "one-digit slip" in diff.rows[-1][5]
    )
    c = tr.counts_table(report_rows.counts_by_group(rows), "Counts.")
    assert c.rows[-1][0] == "all" and c.rows[-1][-1] == str(len(rows))
    a = tr.agreement_table({"thesis": {"fkine": 1.23e-16}}, "Agreement.", units={"fkine": "m"})
    assert a.rows == (("fkine", "m", "1.2e-16"),)
    b = tr.agreement_table({"x": {"fkine": 1.23e-16, "rne": 3e-3}}, "Agreement.", floor=1e-12)
    assert b.rows == (("fkine", "< 1e-12"), ("rne", "3.0e-03"))
    tm = tr.timing_table({"rne": (0.001, 0.004)}, "Timing.")
    assert tm.rows == (("rne", "1.00", "4.00", "4.0"),)


# ----------------------------------------------------------------------------- scenes
def test_pick_scene_records_arm_forearm_fruits_canopy(peach):
    d, c = peach
    vis = scenes.pick_scene(d, c)
    html = mc.static_html(vis, title="peach")
    assert html.count("data:application/octet-binary") > 20
    tree = vis.window.tree
    assert "forearm" in tree["meshcat"]["robot"]["link3"]
    assert {"fruits", "canopy", "trunk"} <= set(tree["meshcat"])
    assert set(tree["meshcat"]["fruits"]) == {f"fruit{k}" for k in range(5)}


def test_pick_scene_hedge_and_errors(peach):
    d, c = peach
    vis = scenes.pick_scene(d, c, canopy="hedge", hedge=(0.6, 3.0, 3.0))
    assert "canopy" in vis.window.tree["meshcat"] and "trunk" not in vis.window.tree["meshcat"]
    with pytest.raises(ValueError, match="needs hedge="):
        scenes.pick_scene(d, c, canopy="hedge")
    with pytest.raises(ValueError, match="canopy must be"):
        scenes.pick_scene(d, c, canopy="sphere")
    with pytest.raises(ValueError, match="height must be"):
        scenes.add_trunk(mc.recorder(), 0.0)


def test_crown_holds_the_fruits():
    P = load_fruits("citrus").array()
    center, size = scenes.crown(P)
    assert center[0] == 0.0
    assert np.all(np.abs(P - center) <= size / 2)


def test_documented_and_maxima_tables():
    cells = rp.compare_tables()
    doc = td.documented_table(cells, "Documented.")
    assert len(doc.rows) == len(rp.documented_deviations())
    assert ("5-1", "2", "side_j3") == doc.rows[-1][:3] and doc.rows[-1][4] == "235.0"
    t51, printed = rp.reproduce_table_5_1(), rp.thesis_table_5_1()
    m = td.maxima_table(t51, printed, "Maxima.")
    assert all(r[1] == r[2] == "side" and r[5] == r[6] == "lowest" for r in m.rows)
    assert [r[3] for r in m.rows] == [r[4] for r in m.rows]  # joint 2: reproduced = printed
    assert m.rows[0][3] == "highest" and m.rows[-1][3] == "side"
