"""Picking tours (fruitarm.designer.tour), IK branches and velocity kinematics over a canopy."""

import json

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cli import run_cli
from fruitarm.designer import PHYSICAL_INERTIA, design_arm, load_fruits
from fruitarm.designer.coverage import crown_fruits
from fruitarm.designer.manipulability import manipulability
from fruitarm.designer.reach import BRANCHES, reach_angles, reach_branches
from fruitarm.designer.tour import (
    SAMPLES,
    _nearest_neighbour,
    cycle_limits,
    legs,
    picking_tour,
    tour_length,
    two_opt,
)
from fruitarm.dynamics import rne

fast = settings(max_examples=15, deadline=None)
SAMPLE_S = np.linspace(0.0, 1.0, SAMPLES)  # the s of the samples a leg meets the torque limit on
TREES = ("peach", "citrus", "hedge")


@pytest.fixture(scope="module")
def designs():
    return {t: design_arm(load_fruits(t)) for t in TREES}


def _check_tour(design, points, tour):
    P = np.atleast_2d(points)
    # every reachable fruit once, the others named as unreached
    assert sorted(tour.order.tolist() + tour.unreached.tolist()) == list(range(len(P)))
    assert len(set(tour.order.tolist())) == len(tour.order)
    # every leg ends on its fruit: the pauses hold the fruits' joint angles
    W, D = tour.motion.waypoints, tour.motion.durations
    pauses = np.flatnonzero(np.isclose(D, design.pause) & np.all(W[1:] == W[:-1], axis=1))
    assert len(pauses) == len(tour.order)
    reached = design.robot.fkine(W[pauses])[:, :3, 3]
    np.testing.assert_allclose(reached, P[tour.order], atol=1e-9, rtol=0)
    np.testing.assert_allclose(W[0], design.qready) and np.testing.assert_allclose(
        W[-1], design.qready
    )
    # within the limits: speed and acceleration exactly; torque exactly on the legs' own
    # SAMPLES, and between them at most a little above (0.54 % the most seen: the hypothesis
    # case n=22, seed=2821364, citrus; 0.40 % in 400 other random crowns)
    lim = tour.limits
    K = tour.motion.knots[:-1]
    t = np.concatenate([k0 + np.linspace(0, d, 101) for k0, d in zip(K, D)])
    q, qd, qdd = tour.motion.sample(t)
    assert np.all(np.abs(qd) <= lim.speed * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= lim.accel * (1 + 1e-6))
    tau = rne(design.robot, q, qd, qdd)
    assert np.all(np.abs(tau) <= lim.torque * (1 + 1e-2))
    own = tour.motion.sample(np.concatenate([k0 + SAMPLE_S * d for k0, d in zip(K, D)]))
    assert np.all(np.abs(rne(design.robot, *own)) <= lim.torque * (1 + 1e-9))
    # never slower than reach-and-return, and its numbers add up
    rr = tour.reach_and_return
    assert tour.total_time <= rr["total_time"] + 1e-9
    assert tour.total_time == pytest.approx(tour.motion.duration)
    assert np.all(tour.peak_torque <= lim.torque * (1 + 1e-9))


@pytest.mark.parametrize("tree", TREES)
def test_tour_of_the_five_fruits(tree, designs):
    d = designs[tree]
    tour = picking_tour(d)
    _check_tour(d, d.points(), tour)
    assert len(tour.order) == 5 and tour.total_time < tour.reach_and_return["total_time"]


@given(n=st.integers(1, 25), seed=st.integers(0, 2**32 - 1), tree=st.sampled_from(TREES))
@example(n=22, seed=2821364, tree="citrus")  # the torque 0.54 % above its limit between samples
@fast
def test_tour_of_a_sampled_crown(n, seed, tree):
    d = design_arm(load_fruits(tree))
    P = crown_fruits(d.points(), n, seed)
    try:
        tour = picking_tour(d, P)
    except ValueError as exc:
        assert "no fruit" in str(exc)
        return
    _check_tour(d, P, tour)


def test_legs_are_the_shortest_within_the_limits(designs):
    d = designs["peach"]
    lim = cycle_limits(d)
    q0 = np.tile(d.qready, (5, 1))
    lg = legs(d.robot, q0, d.reach.q, lim)
    # the thesis's 1.96 s legs define the limits on their 36 samples: the shortest legs are no
    # longer (to the peak between two samples, 0.2 %), the worst fruit's leg is the thesis's
    assert np.all(lg.duration <= d.t[-1] * 1.002)
    assert lg.duration.max() == pytest.approx(d.t[-1], rel=2e-3)
    # 1 % faster breaks a limit on some sample
    from fruitarm.designer.motion import motion

    for k in range(5):
        T = 0.99 * lg.duration[k]
        m = motion([d.qready, d.reach.q[k]], [T])
        q, qd, qdd = m.sample(np.linspace(0, T, 41))
        over = (
            np.any(np.abs(qd) > lim.speed)
            or np.any(np.abs(qdd) > lim.accel)
            or np.any(np.abs(rne(d.robot, q, qd, qdd)) > lim.torque)
        )
        assert over


def test_two_opt_finds_the_circle():
    rng = np.random.default_rng(3)
    angle = rng.permutation(np.linspace(0, 2 * np.pi, 40, endpoint=False))
    xy = np.column_stack([np.cos(angle), np.sin(angle)])
    C = np.linalg.norm(xy[:, None] - xy[None], axis=2)
    nn = _nearest_neighbour(C)
    best = two_opt(C, rng.permutation(40))
    assert tour_length(C, best) == pytest.approx(40 * 2 * np.sin(np.pi / 40))
    assert tour_length(C, two_opt(C, nn)) <= tour_length(C, nn) + 1e-12
    assert sorted(best.tolist()) == list(range(40))


def test_branches_reach_the_point(designs):
    d = designs["citrus"]
    P = crown_fruits(d.points(), 300, 5)
    br = reach_branches(d.robot, P)
    assert br.q.shape == (len(BRANCHES), 300, 3)
    for b in range(len(BRANCHES)):
        ok = br.reachable[b]
        got = d.robot.fkine(br.q[b, ok])[:, :3, 3]
        np.testing.assert_allclose(got, P[ok], atol=1e-9, rtol=0)
    np.testing.assert_array_equal(br.q[0], reach_angles(d.robot, P).q)


def test_lowest_peach_keeps_a_branch_and_a_tour_visits_more_than_reach_alone(designs):
    d = designs["peach"]
    P = crown_fruits(d.points(), 200, 1)
    tour = picking_tour(d, P)
    assert len(tour.order) > 100 and set(np.unique(tour.branch)) <= {-1, 0, 1, 2, 3}


@given(seed=st.integers(0, 2**32 - 1), tree=st.sampled_from(TREES))
@fast
def test_manipulability_closed_form(seed, tree):
    d = design_arm(load_fruits(tree))
    q = reach_angles(d.robot, crown_fruits(d.points(), 50, seed)).q
    m = manipulability(d.robot, q)
    a, beta = d.a, q[:, 2] + np.pi / 2
    w = a * a * np.abs(np.sin(beta)) * np.abs(a * np.cos(q[:, 1]) + a * np.cos(q[:, 1] + beta))
    ok = np.isfinite(w)
    np.testing.assert_allclose(m.w[ok], w[ok], rtol=1e-9, atol=1e-12)
    assert np.all(np.isnan(m.w[~ok]))
    assert np.all(m.inverse_condition[ok] <= 1 + 1e-12) and np.all(m.sigma_min[ok] >= 0)


def test_manipulability_flags_a_stretched_arm(designs):
    d = designs["peach"]
    q = np.array([[0.0, 0.3, -np.pi / 2 + 1e-4], [0.0, -0.7, 0.7]])  # stretched; ready pose
    m = manipulability(d.robot, q)
    assert m.near_singular.tolist() == [True, False] and m.sigma_min[0] < 1e-3
    with pytest.raises(ValueError, match="threshold"):
        manipulability(d.robot, q, threshold=2.0)


def _cli(*args):
    return run_cli("design", *args)


def test_cli_tour_json(designs):
    rc, out, err = _cli("--fruits", "peach", "--tour", "--manipulability", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    lib = picking_tour(design_arm(load_fruits("peach"), inertia=PHYSICAL_INERTIA))  # the CLI's
    assert doc["tour"]["order"] == lib.order.tolist()
    assert doc["tour"]["total_time_s"] == pytest.approx(lib.total_time, rel=1e-12)
    for k in ("total_time_s", "energy_j"):
        assert doc["reach_and_return"][k] > doc["tour"][k] > 0
    assert len(doc["manipulability"]["yoshikawa"]) == 5
    rc, out, err = _cli("--fruits", "hedge", "--canopy", "30", "--tour", "--manipulability")
    assert rc == 0, err and "picking tour (" in out


@pytest.mark.parametrize(
    "args",
    [["--canopy", "0", "--tour"], ["--canopy", "10"], ["--canopy", "x", "--tour"]],
)
def test_cli_tour_bad_input(args):
    rc, out, err = _cli("--fruits", "peach", *args)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1 and "--canopy" in err


def test_a_canopy_out_of_reach_is_an_error_and_no_legs_are_none(designs):
    d = designs["citrus"]
    with pytest.raises(ValueError, match="no fruit"):
        picking_tour(d, [[10.0, 0.0, 1.0]])
    empty = legs(d.robot, np.zeros((0, 3)), np.zeros((0, 3)), cycle_limits(d))
    assert empty.duration.shape == (0,) and empty.peak.shape == (0, 3)
