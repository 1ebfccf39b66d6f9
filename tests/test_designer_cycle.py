"""Scaled arm, closed-form reach and the pick cycle of the designed arm (thesis Ch. 5)."""

import json

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fruitarm import puma560
from fruitarm.designer import (
    FRUIT_NAMES,
    QREADY3,
    bundled_trees,
    design_arm,
    load_fruits,
    peak_torques,
    reach_angles,
    scaled_arm,
)
from fruitarm.designer.arm import LONG_AXIS
from fruitarm.designer.cycle import approach_torques, ik_path, pick_cycle
from fruitarm.dynamics import gravload
from fruitarm.models import thesis_pause, thesis_time
from fruitarm.pinocchio import fkine_pin, pin_batch, to_pinocchio

PUMA = puma560()


# ---------------------------------------------------------------------------------- scaled arm
@settings(max_examples=50, deadline=None)
@given(st.floats(0.2, 3.0))
def test_scaling_laws(a):
    """Mass and CoG proportional to length, inertia k^3 across and k along each link."""
    r, k = scaled_arm(a), a / PUMA.a[1]
    assert r.mass[0] == PUMA.mass[0]
    assert np.allclose(r.mass[1:], PUMA.mass[1:3] * k, rtol=1e-12)
    assert np.allclose(r.com[2], PUMA.com[2] * k, rtol=1e-12)
    assert np.allclose(r.com[1, :2], PUMA.com[1, :2] * k, rtol=1e-12) and r.com[1, 2] == 0
    for j in (1, 2):
        for ax in range(3):
            want = PUMA.link_inertia[j, ax, ax] * (k if ax == LONG_AXIS[j] else k**3)
            assert r.link_inertia[j, ax, ax] == pytest.approx(want, rel=1e-12)
    assert np.allclose(r.armature, PUMA.armature[:3]) and not np.any(r.B) and not np.any(r.Tc)


def test_unit_scale_is_the_puma_forearm_geometry():
    """a = 0.4318 m: the Puma's links 1-3 without offsets, forearm d4 as the tool."""
    r = scaled_arm(PUMA.a[1])
    q = np.array([[0.3, -0.5, 0.7], [1.0, 0.2, -0.4]])
    p6 = PUMA.replace(d=[0, 0, 0, PUMA.d[3], 0, 0], a=[0, PUMA.a[1], 0, 0, 0, 0])
    q6 = np.column_stack([q, np.zeros((2, 3))])
    want = p6.fkine(q6)[:, :3, 3] * [-1, -1, 1]  # the designed base faces -x
    assert np.allclose(r.fkine(q)[:, :3, 3], want, atol=1e-12)


@pytest.mark.parametrize("offsets, zero", [("none", True), ("puma", False)])
def test_joint1_torque_on_the_axis(offsets, zero):
    """A fruit straight ahead (y = 0): joint 1 carries no torque only without Puma offsets."""
    from fruitarm.models.results import thesis_results

    res = thesis_results()
    r = scaled_arm(*(res[f"ch5.hedge.{k}"]["value"] for k in "abd"), offsets=offsets)
    d = design_arm(load_fruits("hedge"), offsets=offsets)
    tau = approach_torques(r, d.reach.q[[0]])[0]
    assert (np.abs(tau[:, 0]).max() < 1e-9) == zero


def test_pinocchio_agrees_with_the_designed_arm():
    """rne of the designed arm (base, tool, armature) against Pinocchio's RNEA and FK."""
    d = design_arm(load_fruits("peach"))
    rng = np.random.default_rng(5)
    q, qd, qdd = (rng.uniform(-1.5, 1.5, (40, 3)) for _ in range(3))
    model = to_pinocchio(d.robot)
    assert np.allclose(fkine_pin(model, q), d.robot.fkine(q), atol=1e-12)
    ref = pin_batch(pin.rnea, model, q, qd, qdd)
    assert np.allclose(d.robot.rne(q, qd, qdd), ref, rtol=1e-10, atol=1e-9)


# ------------------------------------------------------------------------------------ reach
@pytest.mark.parametrize("tree", bundled_trees())
def test_closed_form_reach_is_where_ikine_goes(tree):
    """Warm-started numerical ikine along the ctraj line ends on the closed-form solution."""
    d = design_arm(load_fruits(tree))
    for p, q in zip(d.points(), d.reach.q):
        q_ik = ik_path(d.robot, p, QREADY3)[-1]
        assert np.allclose(q_ik, q, atol=1e-9)
        assert np.allclose(d.robot.fkine(q)[:3, 3], p, atol=1e-10)


@settings(max_examples=60, deadline=None)
@given(st.floats(1e-3, 1.0), st.floats(-np.pi, np.pi), st.floats(-np.pi / 2, np.pi / 2))
def test_reach_angles_invert_fkine(s, az, el):
    # s >= 1e-3: a target at the shoulder itself folds the elbow flat, a singular pose where the
    # elbow's acos keeps only half the digits (hypothesis found s = 1e-8 off by 6e-9 m)
    r = scaled_arm(1.2, 1.4, 2.0)
    p = r.base[:3, 3] + 2.4 * s * np.array(
        [np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)]
    )
    res = reach_angles(r, p)
    assert res.reachable[0]
    assert np.allclose(r.fkine(res.q[0])[:3, 3], p, atol=1e-9)
    assert -np.pi / 2 - 1e-12 <= res.q[0, 2] <= np.pi / 2 + 1e-12  # the ready pose's elbow


def test_out_of_reach_is_nan():
    r = scaled_arm(1.0, 1.0, 2.0)
    res = reach_angles(r, [[2.0 - 2.01, 0.0, 1.0], [1.0, 0.0, 1.0]])
    assert res.reachable.tolist() == [False, True] and np.isnan(res.q[0]).all()


# ------------------------------------------------------------------------------- pick cycle
@pytest.fixture(scope="module")
def peach():
    d = design_arm(load_fruits("peach"))
    return d, d.pick_cycle()


def test_cycle_timing(peach):
    """36 + round(pause/dt) + 36 samples per fruit at the thesis's step: about 5 s per pick."""
    d, c = peach
    t = thesis_time()
    dt = t[1] - t[0]
    per = 2 * t.size + round(thesis_pause() / dt)
    assert len(c.t) == 5 * per and np.all(np.diff(c.t) > 0)
    assert np.allclose(np.diff(c.t), dt)
    assert np.bincount(c.fruit).tolist() == [per] * 5
    assert 4.5 < per * dt < 5.5


def test_cycle_poses(peach):
    """Each pick leaves from and returns to the ready pose and holds at the fruit."""
    d, c = peach
    for i, p in enumerate(d.points()):
        seg = c.fruit == i
        q, qik, ph = c.q[seg], c.q_ik[seg], c.phase[seg]
        assert np.allclose(q[0], QREADY3) and np.allclose(q[-1], QREADY3, atol=1e-12)
        assert np.allclose(qik[-1], QREADY3, atol=1e-8)
        assert np.allclose(d.robot.fkine(q[ph == 1])[:, :3, 3], p, atol=1e-9)
        assert np.allclose(c.tau[seg][ph == 1], gravload(d.robot, q[ph == 1]), atol=1e-9)
        assert np.allclose(c.qd[seg][ph == 1], 0)


def test_cycle_ik_follows_straight_lines(peach):
    d, c = peach
    seg = (c.fruit == 2) & (c.phase == 0)
    P = d.robot.fkine(c.q_ik[seg])[:, :3, 3]
    p0, p1 = P[0], d.fruits.left
    s = np.linspace(0, 1, len(P))[:, None]
    assert np.allclose(P, p0 + s * (p1 - p0), atol=1e-9)


def test_cycle_peaks_equal_table_peaks(peach):
    """The peak over a whole pick is the approach leg's (return = reversed, pause = static)."""
    d, c = peach
    assert np.allclose(c.peak(), d.max_torque_array(), rtol=1e-9)
    assert np.allclose(c.peak(), peak_torques(d.robot, c.qreach), rtol=1e-9)


def test_design_outputs_are_json(peach):
    d, _ = peach
    doc = json.loads(json.dumps(d.to_dict()))
    assert list(doc["max_torque"]) == list(FRUIT_NAMES)
    assert doc["max_torque"]["right"] == pytest.approx(list(d.max_torques()["right"]))
    from fruitarm.models.results import thesis_results

    assert f"a = {thesis_results()['ch5.peach.a']['value']:.3f} m" in d.summary()


def test_unreachable_fruit_is_reported():
    """A highest fruit far to the side lies off the rule's reach cylinder."""
    fr = {
        "highest": [0.0, 1.5, 3.0],
        "lowest": [0.0, 0.0, 0.0],
        "left": [0.0, -1.5, 1.5],
        "right": [0.0, 1.5, 1.5],
        "front": [1.0, 0.0, 1.5],
    }
    d = design_arm(fr)
    assert d.unreachable() == ["highest"]
    assert np.isnan(d.max_torques()["highest"]).all()
    assert d.to_dict()["max_torque"]["highest"] == [None, None, None]
    with pytest.raises(ValueError, match="highest: fruit at"):
        d.pick_cycle()


def test_lowest_elbow():
    """Beyond the thesis: the peach arm's elbow goes below ground for the lowest fruit."""
    from fruitarm.kinematics import fkine_all

    d = design_arm(load_fruits("peach"))
    low = d.lowest_elbow()
    elbow_end = fkine_all(d.robot, d.reach.q)[:, 2, 2, 3]
    elbow_ready = fkine_all(d.robot, QREADY3)[2, 2, 3]
    assert np.all(low <= elbow_end + 1e-12) and np.all(low <= elbow_ready + 1e-12)
    assert low[FRUIT_NAMES.index("lowest")] < 0 < low[FRUIT_NAMES.index("highest")]
    assert "below the ground" in d.summary()


def test_peach_narrative(peach):
    """What the text reads off Figure 5-9 (data/thesis/results.csv, ch5.peach.*)."""
    from fruitarm.models.results import thesis_results

    res = thesis_results()
    d, c = peach
    peak = np.abs(c.tau).max(axis=0)
    for j in range(3):
        ref = res[f"ch5.peach.taumax.{j + 1}"]
        assert abs(peak[j] - ref["value"]) <= ref["tolerance"], (j, peak[j])
    turn = np.degrees(np.abs(c.qreach - QREADY3))  # (fruit, joint) rotation from ready
    side = [FRUIT_NAMES.index("left"), FRUIT_NAMES.index("right")]
    axis = [FRUIT_NAMES.index("highest"), FRUIT_NAMES.index("lowest")]
    ref = res["ch5.peach.q1.side"]
    assert abs(turn[side, 0].max() - ref["value"]) <= ref["tolerance"]
    assert turn[axis, 0].max() < 0.25 * turn[side, 0].min()  # "joint 1 does not rotate much"
    others = [i for i in range(5) if i not in axis]
    assert turn[axis, 1].min() > turn[others, 1].max()  # joint 2: highest and lowest
    others = [i for i in range(5) if i not in side]
    assert turn[side, 2].min() > turn[others, 2].max()  # joint 3: left and right


def test_solve_reach_rejects_bad_points():
    from fruitarm.designer.cycle import solve_reach

    r = scaled_arm(1.2, 1.4, 2.0)
    for bad in ([[np.nan, 0.0, 1.0]], np.zeros((2, 4))):
        with pytest.raises(ValueError, match=r"points must be finite \(N, 3\)"):
            solve_reach(r, bad)


@pytest.mark.parametrize("case", ["citrus", "peach"])
def test_closed_form_pick_cycle_equals_the_numerical_one(case):
    """``ik="closed"`` (the designer app's fast path) gives the thesis's warm-started ikine
    result: the warm start converges to the closed-form branch."""
    d = design_arm(load_fruits(case))
    ok = d.reach.within_limits
    pts, names = d.points()[ok], [n for n, k in zip(d.names, ok) if k]
    c0 = pick_cycle(d.robot, pts, names)
    c1 = pick_cycle(d.robot, pts, names, ik="closed")
    np.testing.assert_allclose(c1.q_ik, c0.q_ik, atol=1e-6)
    np.testing.assert_allclose(c1.tau, c0.tau, atol=1e-5)
    with pytest.raises(ValueError, match="ik must be"):
        pick_cycle(d.robot, pts, names, ik="magic")
