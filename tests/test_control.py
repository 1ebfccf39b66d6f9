"""fruitarm.control: the laws, their discrete-time simulation, robustness, the CLI."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli import run_cli
from fruitarm.control import (
    CONTROLLERS,
    controller,
    pick_reference,
    plant,
    run,
    simulate,
    torque_limits,
)
from fruitarm.control.robust import perturbed_models, robustness, simulate_batch
from fruitarm.designer import design_arm, load_fruits
from fruitarm.dynamics import rne

fast = settings(max_examples=25, deadline=None)


@pytest.fixture(scope="module")
def peach():
    return design_arm(load_fruits("peach"))


@pytest.fixture(scope="module")
def one_pick(peach):
    """The approach to the front peach and the pause (2.96 s)."""
    return pick_reference(peach, [4], return_leg=False)


def test_plant_is_the_arm_with_the_pumas_motor_friction(peach):
    r = plant(peach)
    assert r.friction_model == "rtb9" and np.all(r.Tc[:, 0] > 0) and np.all(r.B > 0)
    np.testing.assert_array_equal(r.mass, peach.robot.mass)
    # friction opposes the motion on every joint, also those with a negative gear ratio
    assert np.all(r.friction(np.ones(3)) > 0) and np.all(r.friction(-np.ones(3)) < 0)


def test_reference_is_the_pick_cycle(peach):
    ref = pick_reference(peach)
    assert ref.duration == pytest.approx(5 * (2 * peach.t[-1] + peach.pause))
    q, qd, _ = ref.sample(ref.knots)
    np.testing.assert_allclose(qd, 0, atol=1e-12)  # at rest at every waypoint
    np.testing.assert_allclose(q[1], peach.reach.q[0], atol=1e-12)
    # the legs are the thesis's jtraj: the same torques as the chapter-5 cycle
    tq, _, tqdd = ref.sample(peach.t)
    from fruitarm.designer.cycle import approach

    aq, _, aqdd = approach(peach.reach.q[:1], peach.t, peach.qready)
    np.testing.assert_allclose(tq, aq[0], atol=1e-12)
    np.testing.assert_allclose(tqdd, aqdd[0], atol=1e-10)


def test_computed_torque_with_the_exact_model_tracks_to_the_integrators_tolerance(one_pick, peach):
    robot = plant(peach)
    law = controller("computed-torque", robot, peach.qready)
    res = simulate(robot, law, one_pick, rate=None, rtol=1e-10, atol=1e-12)
    assert res.tracking_error_max.max() < 1e-7
    # the control torque is the inverse dynamics of the reference (with friction)
    q, qd, qdd = one_pick.sample(res.t[:-1])
    moving = np.abs(qd).min(axis=1) > 1e-3  # away from the friction's switch at rest
    np.testing.assert_allclose(res.u[moving], rne(robot, q, qd, qdd)[moving], atol=1e-3)


def test_zero_order_hold_error_falls_with_the_rate(one_pick, peach):
    e = [
        run(
            peach, "computed-torque", rate=r, reference=one_pick, limits=None
        ).tracking_error_max.max()
        for r in (50.0, 200.0)
    ]
    assert e[1] < e[0] / 2.5 and e[1] < 1e-3


@pytest.mark.parametrize("name", CONTROLLERS)
def test_each_law_tracks_and_respects_the_limits(name, one_pick, peach):
    lim = torque_limits(peach)
    res = run(peach, name, rate=100.0, reference=one_pick)
    assert np.all(np.abs(res.u) <= lim + 1e-9)
    assert res.tracking_error_max.max() < 0.01
    assert res.tracking_error_rms.max() <= res.tracking_error_max.max()
    assert 0 < res.energy < 1e4
    d = res.to_dict()
    assert len(d["tracking_error_max_rad"]) == 3 and d["controller"] == name


def test_saturation_is_applied_and_reported(one_pick, peach):
    lim = np.array([20.0, 300.0, 10.0])
    res = run(peach, "pd-gravity", rate=50.0, reference=one_pick, limits=lim)
    assert np.all(np.abs(res.u) <= lim) and res.saturated.any()
    assert res.to_dict()["saturated_fraction"] > 0


def test_sensor_noise_is_seeded(one_pick, peach):
    a, b, c = (
        run(peach, "pid", rate=50.0, reference=one_pick, noise=(1e-4, 0.0), rng=s)
        for s in (1, 1, 2)
    )
    np.testing.assert_array_equal(a.q, b.q)
    assert not np.array_equal(a.q, c.q)


@given(spread=st.floats(0.0, 0.5), seed=st.integers(0, 2**32 - 1))
@fast
def test_perturbed_models_stay_within_the_spread(spread, seed):
    robot = plant(design_arm(load_fruits("citrus")))
    (m,) = perturbed_models(robot, 1, spread, seed)
    for got, ref in (
        (m.mass, robot.mass),
        (m.com, robot.com),
        (m.link_inertia, robot.link_inertia),
    ):
        assert np.all(np.abs(got - ref) <= spread * np.abs(ref) + 1e-15)
    np.testing.assert_array_equal(m.link_inertia, m.link_inertia.transpose(0, 2, 1))
    np.testing.assert_array_equal(m.Jm, robot.Jm)


def test_batch_simulation_agrees_with_the_stick_slip_simulation(one_pick, peach):
    robot = plant(peach)
    law = controller("computed-torque", robot, peach.qready)
    emax = simulate_batch(robot, law, [robot, robot], one_pick, rate=100.0)[0]
    ref = run(peach, "computed-torque", rate=100.0, reference=one_pick, limits=None)
    np.testing.assert_array_equal(emax[0], emax[1])
    np.testing.assert_allclose(emax[0], ref.tracking_error_max, atol=2e-4)


def test_robustness_grows_with_the_model_error(one_pick, peach):
    robot = plant(peach)
    none = robustness(robot, "computed-torque", one_pick, peach.qready, draws=3, spread=0.0)
    np.testing.assert_allclose(none.error_max, np.tile(none.exact["error_max"], (3, 1)))
    rb = robustness(robot, "computed-torque", one_pick, peach.qready, draws=20, rng=7)
    s = rb.summary()
    assert s["draws"] == 20 and s["spread"] == 0.2
    assert np.all(np.array(s["worst_error_max_rad"]) > rb.exact["error_max"])
    with pytest.raises(ValueError, match="model-based"):
        robustness(robot, "pid", one_pick, peach.qready, draws=2)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"rate": 0.0}, "rate must be"),
        ({"limits": [1.0, -1.0, 1.0]}, "limits must be"),
        ({"noise": (-1.0, 0.0)}, "noise must be"),
    ],
)
def test_bad_input_is_named(kw, match, one_pick, peach):
    robot = plant(peach)
    law = controller("pd-gravity", robot, peach.qready)
    with pytest.raises(ValueError, match=match):
        simulate(robot, law, one_pick, **kw)


def test_bad_law_and_continuous_pid_are_refused(one_pick, peach):
    robot = plant(peach)
    with pytest.raises(ValueError, match="controller must be one of"):
        controller("lqr", robot, peach.qready)
    with pytest.raises(ValueError, match="omega"):
        controller("pid", robot, peach.qready, omega=-1.0)
    with pytest.raises(ValueError, match="memoryless"):
        simulate(robot, controller("pid", robot, peach.qready), one_pick, rate=None)


def _cli(*args):
    return run_cli("control", *args)


@pytest.mark.parametrize("name", CONTROLLERS)
def test_cli_json(name):
    rc, out, err = _cli(
        "--fruits", "peach", "--controller", name, "--pick", "front", "--rate", "50", "--json"
    )
    assert rc == 0, err
    doc = json.loads(out)
    assert len(doc["tracking_error_max_rad"]) == 3 and doc["energy_j"] > 0
    assert doc["controller"] == name and doc["a"] == pytest.approx(1.651, abs=5e-4)


def test_cli_text_and_robustness():
    rc, out, err = _cli(
        "--fruits",
        "citrus",
        "--controller",
        "computed-torque",
        "--pick",
        "left",
        "--rate",
        "50",
        "--robustness",
        "5",
    )
    assert rc == 0, err
    assert "max |e| rad" in out and "robustness (5 models" in out


@pytest.mark.parametrize(
    "args, word",
    [
        (["--controller", "lqr"], "--controller"),
        (["--controller", "pid", "--rate", "nan"], "--rate"),
        (["--controller", "pid", "--rate", "1e9"], "--rate"),
        (["--controller", "pid", "--margin", "0"], "--margin"),
        (["--controller", "pid", "--noise", "-1"], "--noise"),
        (["--controller", "pid", "--robustness", "0"], "--robustness"),
        (["--controller", "pid", "--fruits", "no-such-tree"], "no-such-tree"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(args, word):
    full = ["--fruits", "peach", *args] if "--fruits" not in args else args
    rc, out, err = _cli(*full)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1 and word in err


def test_fdyn_on_a_short_interval_where_a_joint_comes_to_rest(peach):
    """A stick-slip event before the first reported time (solve_ivp then returns lists)."""
    robot = plant(peach)
    q0 = peach.qready.copy()
    u = robot.gravload(q0)
    res = robot.fdyn(np.array([0.0, 0.01]), q0, np.array([1e-3, 0.0, 0.0]), lambda t, q, qd: u)
    assert res.t.tolist() == [0.0, 0.01] and res.qd[-1, 0] == 0.0  # joint 1 stopped and stuck


def test_the_pids_motor_damping_is_the_friction_models(peach, monkeypatch):
    """MotorPID takes the motor-side viscous coefficient from fruitarm.friction (the module that
    owns the friction models), not from a test of the model's name: a model registered there
    (half the Toolbox-9 friction) changes the PID's damping gain by its own coefficient."""
    from fruitarm import friction

    def halved(G, B, Tc):
        visc, tc = friction.rtb9(G, B, Tc)
        return visc / 2, tc / 2

    monkeypatch.setitem(friction.MODELS, "half", friction.Model(halved))
    robot = plant(peach)
    np.testing.assert_array_equal(friction.motor_viscous(robot), robot.B)
    half = robot.replace(friction_model="half")
    np.testing.assert_allclose(friction.motor_viscous(half), robot.B / 2, rtol=1e-12)
    full, halfd = (controller("pid", r, peach.qready) for r in (robot, half))
    expected = np.maximum(full.kd + robot.B - robot.B / 2, 0.0)  # kd = 3 J omega - B
    np.testing.assert_allclose(halfd.kd, expected, rtol=1e-12)
    np.testing.assert_array_equal(halfd.kp, full.kp)
