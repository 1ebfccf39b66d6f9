"""fruitarm.thesis: the chapter-3 and chapter-4 examples reproduce the numbers the thesis prints
(data/thesis/results.csv, to half a unit of the last printed digit) and are consistent with the
library functions they chain."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm as fa
from fruitarm import thesis
from fruitarm.dynamics import rne
from fruitarm.models.results import thesis_results

PUMA = fa.puma560()
RES = thesis_results()
FK = thesis.fk_example(PUMA)
IK = thesis.ik_example(PUMA)
ID = thesis.id_example(PUMA)


def _ids(prefix):
    return [k for k in RES if k.rsplit(".", 1)[0] == prefix]


def test_reported_reads_results_csv():
    rep = thesis.reported("ch3.ik.q")
    assert rep.ids == tuple(_ids("ch3.ik.q"))
    np.testing.assert_array_equal(rep.value, [RES[k]["value"] for k in rep.ids])
    np.testing.assert_array_equal(rep.tolerance, [RES[k]["tolerance"] for k in rep.ids])
    with pytest.raises(ValueError, match="matches no id"):
        thesis.reported("ch9.nothing")


def test_thesis_time_is_matlab_0_0056_2():
    # MATLAB's 0:0.056:2, by hand: 2 / 0.056 = 35.7, so 36 samples, 0, 0.056, ..., 1.96
    t = thesis.thesis_time()
    assert t.shape == (36,)
    np.testing.assert_allclose(t[[0, 1, 10, 25, 35]], [0.0, 0.056, 0.56, 1.4, 1.96], atol=1e-12)


@pytest.mark.parametrize("rid", _ids("ch3.fk.p"))
def test_fk_example_end_point(rid):
    i = "xyz".index(rid[-1])
    assert abs(FK.p[-1, i] - RES[rid]["value"]) <= RES[rid]["tolerance"]


def test_fk_example_chain():
    np.testing.assert_array_equal(FK.q[0], fa.QREADY)
    np.testing.assert_allclose(FK.q[-1], FK.qreach, atol=1e-12)
    np.testing.assert_allclose(FK.T, PUMA.fkine(FK.q), atol=0)
    np.testing.assert_array_equal(FK.p, FK.T[:, :3, 3])
    np.testing.assert_array_equal(FK.qreach, [RES[k]["value"] for k in _ids("ch3.fk.qreach")])


@pytest.mark.parametrize("rid", _ids("ch3.ik.q"))
def test_ik_example_reach_pose(rid):
    j = int(rid.rsplit(".", 1)[1]) - 1
    assert abs(IK.q_reach[-1, j] - RES[rid]["value"]) <= RES[rid]["tolerance"]


def test_ik_example_follows_the_straight_lines():
    np.testing.assert_allclose(PUMA.fkine(IK.q_reach), IK.path_reach, atol=1e-9)
    np.testing.assert_allclose(PUMA.fkine(IK.q_return), IK.path_return, atol=1e-9)
    np.testing.assert_allclose(IK.T1[:3, 3], [RES[k]["value"] for k in _ids("ch3.ik.p")])
    np.testing.assert_allclose(IK.T1[:3, :3], np.eye(3))  # transl(preach): no rotation
    p = IK.path_reach[:, :3, 3]  # constant speed: equal steps
    np.testing.assert_allclose(
        np.diff(p, axis=0), np.diff(p, axis=0)[:1].repeat(len(p) - 1, 0), atol=1e-12
    )


def test_ik_pick_cycle_reach_pause_return():
    n = len(IK.t)
    assert IK.t_cycle.shape == (2 * n,) and IK.q_cycle.shape == (2 * n, 6)
    assert np.all(np.diff(IK.t_cycle) > 0)
    assert IK.t_pause == pytest.approx((IK.t[-1], IK.t[-1] + 1.0))
    np.testing.assert_allclose(
        IK.q_cycle[n - 1], IK.q_cycle[n], atol=1e-6
    )  # same branch at the goal
    np.testing.assert_allclose(PUMA.fkine(IK.q_cycle[-1]), IK.T0, atol=1e-9)
    np.testing.assert_allclose(IK.p_cycle, PUMA.fkine(IK.q_cycle)[:, :3, 3], atol=1e-9)


def test_pick_cycle_checks_shapes():
    with pytest.raises(ValueError, match="q_reach and q_return"):
        thesis.reach_pause_return([0, 1], np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="pause"):
        thesis.reach_pause_return([0, 1], np.zeros((2, 3)), np.zeros((2, 3)), pause=-1)


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 20), st.floats(0, 5), st.integers(1, 4))
def test_pick_cycle_properties(n, pause, k):
    t = np.linspace(0, 1.5, n)
    a, b = np.arange(n * k).reshape(n, k), -np.arange(n * k).reshape(n, k)
    tc, qc = thesis.reach_pause_return(t, a, b, pause)
    np.testing.assert_array_equal(qc, np.vstack([a, b]))
    assert tc[n] - tc[n - 1] == pytest.approx(pause)
    np.testing.assert_allclose(tc[n:] - tc[n], t)


def test_all_eight_solutions_contain_the_thesis_branch():
    Q8 = fa.ikine_all(PUMA, IK.T1)
    i = thesis.matching_branch(Q8, IK.q_reach[-1])
    assert i >= 0
    np.testing.assert_allclose(PUMA.fkine(Q8), np.broadcast_to(IK.T1, (8, 4, 4)), atol=1e-9)


def test_matching_branch_wraps_angles():
    S = np.array([[0.0, 1.0], [np.pi - 1e-9, -1.0]])
    assert thesis.matching_branch(S, [-np.pi + 1e-9, -1.0]) == 1
    assert thesis.matching_branch(S, [0.5, 0.5]) == -1


@pytest.mark.parametrize("rid", _ids("ch3.fk.qreach"))
def test_id_example_reach_pose_is_the_fk_example_input(rid):
    """puma560InverD solves [0.5 0.6 0.3] by puma560InverK: the chapter-3 qreach (printed to 4
    decimals)."""
    j = int(rid.rsplit(".", 1)[1]) - 1
    assert abs(ID.qreach[j] - RES[rid]["value"]) <= 5e-5


def test_id_example_chain():
    np.testing.assert_array_equal(ID.t, thesis.thesis_time())
    q, qd, qdd = fa.jtraj(fa.QREADY, ID.qreach, ID.t)
    np.testing.assert_array_equal(ID.q, q)
    np.testing.assert_allclose(ID.tau, rne(PUMA, q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(ID.tau_nf, rne(PUMA.nofriction(), q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(
        ID.tau_g, rne(PUMA, q, 0 * q, 0 * q), atol=1e-9
    )  # gravload = rne at rest
    np.testing.assert_array_equal(ID.taufmax, np.abs(ID.tau[:, :3]).max(axis=0))
    np.testing.assert_array_equal(ID.tau0fmax, np.abs(ID.tau_nf[:, :3]).max(axis=0))
    # at rest (first sample, qd = 0 exactly) Coulomb friction is zero: all three torques agree
    np.testing.assert_allclose(ID.tau[0], ID.tau_g[0], atol=1e-9)
    np.testing.assert_allclose(ID.tau_nf[0], ID.tau_g[0], atol=1e-9)
    # at the stop jtraj's velocities are exactly zero, so the Toolbox's Coulomb model (no dead
    # band)
    # adds nothing: the friction torque drops back to the gravity load, as the thesis says (Fig.
    # 4-3)
    assert ID.qd[-1].tolist() == [0.0] * 6
    np.testing.assert_allclose(ID.tau_nf[-1], ID.tau_g[-1], atol=1e-9)
    np.testing.assert_allclose(ID.tau[-1], ID.tau_g[-1], atol=1e-9)
    # in motion, nofriction removes the Coulomb part only: the difference is G * Tc (per sign)
    moving = np.abs(ID.qd[:, :3]).min(axis=1) > 1e-6
    assert np.all(np.abs(ID.tau - ID.tau_nf)[moving][:, :3] > 0.1)


def test_id_example_duration_scales_time():
    a, b = (
        thesis.id_example(PUMA, duration=2.0, qreach=ID.qreach),
        thesis.id_example(PUMA, duration=4.0, qreach=ID.qreach),
    )
    assert a.t.shape == (36,) and a.t[-1] == 2.0
    np.testing.assert_allclose(a.q, b.q, atol=1e-12)
    np.testing.assert_allclose(2.0 * a.qd, 4.0 * b.qd, atol=1e-12)
    np.testing.assert_allclose(4.0 * a.qdd, 16.0 * b.qdd, atol=1e-12)
    with pytest.raises(ValueError, match="duration"):
        thesis.id_example(PUMA, duration=0.0)


def test_max_torque_vs_duration_repeats_the_example():
    d = np.array([0.5, 1.96, 5.0])
    fmax, nfmax = thesis.max_torque_vs_duration(d, PUMA)
    assert fmax.shape == nfmax.shape == (3, 3)
    one = thesis.id_example(PUMA, duration=1.96, qreach=ID.qreach)
    np.testing.assert_allclose(fmax[1], one.taufmax)
    np.testing.assert_allclose(nfmax[1], one.tau0fmax)
    assert np.all(fmax[0] > fmax[2])  # a fast pick needs more torque on every joint
    with pytest.raises(ValueError, match="durations"):
        thesis.max_torque_vs_duration([1.0, -1.0])


def test_gravity_share():
    s = thesis.gravity_share(ID.tau, ID.tau_g)
    assert s.shape == (6,) and 0.5 < s[1] < 1.0  # gravity dominates joint 2 (thesis, Figure 4-4)
    with pytest.raises(ValueError, match="tau and tau_g"):
        thesis.gravity_share(ID.tau, ID.tau_g[:, :3])


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 7), st.lists(st.floats(-3, 3), min_size=8, max_size=8))
def test_fit_degree_finds_the_polynomial_degree(deg, coef):
    t = np.linspace(0.0, 2.0, 36)
    c = np.array(coef[: deg + 1])
    c[0] = 1.0 + abs(c[0])  # a leading coefficient that matters
    y = np.polyval(c, t)
    assert thesis.fit_degree(t, y) == deg


def test_jtraj_of_the_examples_is_quintic():
    assert thesis.fit_degree(FK.t, FK.q) == 5
