"""fdyn always ends (stick-slip Coulomb friction, budgets), conserves energy, rejects batches."""

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

import fruitarm as fa
from fruitarm import dynamics as dy
from fruitarm.pinocchio import to_pinocchio


@pytest.mark.parametrize("model", ["rtb8", "rtb9"])
def test_default_puma_two_seconds_from_rest_ends(model):
    """Today's default model (Coulomb friction): 2 s from QREADY at zero torque finishes."""
    robot = fa.puma560(friction_model=model)
    res = robot.fdyn(2.0, fa.QREADY, np.zeros(6), max_time=30.0)
    assert res.t[-1] == 2.0 and np.all(np.isfinite(res.q)) and np.all(np.isfinite(res.qd))
    assert np.ptp(res.q[:, 1]) > 0.1, "the shoulder falls"


def test_sticking_joints_stay_put_and_sliding_ones_come_to_rest():
    """rtb9 friction always opposes motion: joints whose holding torque is inside the band
    (no gravity torque at QREADY on joints 1, 4, 6) never move."""
    robot = fa.puma560(friction_model="rtb9")
    res = robot.fdyn(np.linspace(0, 1.0, 11), fa.QREADY, np.zeros(6))
    np.testing.assert_array_equal(
        res.q[:, [0, 3, 5]], np.broadcast_to(fa.QREADY[[0, 3, 5]], (11, 3))
    )
    np.testing.assert_array_equal(res.qd[:, [0, 3, 5]], 0.0)


def test_stick_slip_on_a_pendulum_matches_the_friction_band():
    """One revolute link under gravity with Coulomb friction: released where gravity exceeds
    friction it swings; it ends stuck where the gravity torque is inside the band."""
    robot = fa.dh_robot(
        alpha=[0.0],
        a=[1.0],
        d=[0.0],
        mass=[1.0],
        com=[[-0.5, 0, 0]],
        Tc=[[2.0, -2.0]],
        gravity=[0.0, -9.81, 0.0],
        friction_model="rtb9",
    )
    res = robot.fdyn(5.0, [0.0], [0.0])
    assert res.qd[-1, 0] == 0.0
    g_end = robot.gravload(res.q[-1])[0]
    assert abs(g_end) <= 2.0 + 1e-9
    assert res.q[:, 0].min() < -0.5, "it swung"


def test_energy_is_conserved_without_friction():
    robot = fa.puma560().nofriction("all")
    res = robot.fdyn(np.linspace(0, 2.0, 201), fa.QREADY, np.zeros(6))
    E = dy.kinetic_energy(robot, res.q, res.qd) + dy.potential_energy(robot, res.q)
    assert np.ptp(dy.potential_energy(robot, res.q)) > 1.0, "the robot must move"
    assert np.max(np.abs(E - E[0])) / abs(E[0]) < 1e-6


def test_free_fall_matches_solve_ivp_over_pinocchio_aba():
    robot = fa.puma560().nofriction("all")
    model = to_pinocchio(robot)
    data = model.createData()

    def rhs(t, x):
        return np.concatenate([x[6:], pin.aba(model, data, x[:6], x[6:], np.zeros(6))])

    t = np.linspace(0, 2.0, 21)
    ref = solve_ivp(
        rhs, (0, 2.0), np.concatenate([fa.QREADY, np.zeros(6)]), t_eval=t, rtol=1e-9, atol=1e-10
    )
    ours = robot.fdyn(t, fa.QREADY, np.zeros(6))
    np.testing.assert_allclose(ours.q, ref.y[:6].T, atol=1e-6)


def test_batch_initial_state_is_an_error():
    with pytest.raises(ValueError, match=r"q0 must be one joint vector of shape \(6,\)"):
        fa.puma560().fdyn(0.1, np.zeros((3, 6)), np.zeros(6))
    with pytest.raises(ValueError, match=r"qd0 must be one joint vector"):
        fa.puma560().fdyn(0.1, np.zeros(6), np.zeros((1, 6)))


def test_budgets_raise_clear_errors():
    robot = fa.puma560()
    with pytest.raises(RuntimeError, match="max_events=1 stick-slip events"):
        robot.fdyn(2.0, fa.QREADY, np.zeros(6), max_events=1)
    with pytest.raises(RuntimeError, match="wall-time budget max_time=1e-06 s exceeded at t="):
        robot.nofriction("all").fdyn(
            2.0, fa.QREADY, np.zeros(6), rtol=1e-12, atol=1e-13, max_time=1e-6
        )


def test_bad_torque_law_is_named():
    with pytest.raises(ValueError, match="torque"):
        fa.puma560().fdyn(0.1, fa.QREADY, np.zeros(6), torque=lambda t, q, qd: np.zeros(3))
