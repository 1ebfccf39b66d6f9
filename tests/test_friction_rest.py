"""Coulomb friction is off at rest, and round-off is rest: the chapter-4 question.

The thesis says joint 4 "does not move" in its inverse-dynamics example (Figure 4-3); its reach
angle is 0 (printed ``0.0000``; the analytic solution is exactly 0), but the numerical ikine leaves
-1.4e-18 rad, so jtraj gives joint 4 speeds of ~1e-19 rad/s. A Coulomb model with no dead band
answered them with the full Coulomb torque (-1.29 N m in 34 of 36 samples). Speeds of at most
``QD_REST`` = 1e-12 rad/s are rest (fruitarm.dynamics.friction).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm as fa
from fruitarm import thesis
from fruitarm.friction import QD_REST

PUMA = fa.puma560()
ID = thesis.id_example(PUMA)


def test_joint_4_of_the_example_does_not_move_and_carries_no_coulomb_torque():
    assert abs(ID.qreach[3]) < 1e-15  # round-off of 0 (the analytic branch gives exactly 0)
    assert np.abs(ID.qd[:, 3]).max() < QD_REST
    np.testing.assert_array_equal((ID.tau - ID.tau_nf)[:, 3], 0.0)
    # the joints that move do carry it, from the first sample in motion to the last
    moving = np.abs(ID.qd[:, :3]) > QD_REST
    step = np.abs(ID.tau - ID.tau_nf)[:, :3]
    assert moving[1:-1].all() and np.all(step[moving] > 1.0) and np.all(step[~moving] == 0.0)


def test_joint_4_torque_is_its_gravity_and_inertia_only():
    # no friction step: with and without Coulomb friction joint 4's torques are the same samples
    np.testing.assert_allclose(ID.tau[:, 3], ID.tau_nf[:, 3], atol=0)
    assert np.abs(ID.tau[:, 3]).max() < 0.05


@pytest.mark.parametrize("model", ["rtb8", "rtb9"])
def test_round_off_speed_is_rest_and_a_slow_speed_is_motion(model):
    robot = fa.puma560(friction_model=model)
    tiny = np.full(6, 1e-18)
    np.testing.assert_allclose(robot.friction(tiny), robot.friction(np.zeros(6)) + 0.0, atol=1e-15)
    slow = np.full(6, 1e-9)  # slow, but motion: the full Coulomb step (viscous part ~1e-7 N m)
    G = robot.G if model == "rtb8" else np.abs(robot.G)
    np.testing.assert_allclose(robot.friction(slow), G * robot.Tc[:, 0], atol=1e-5)
    np.testing.assert_allclose(robot.friction(-slow), G * robot.Tc[:, 1], atol=1e-5)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3, allow_subnormal=True), min_size=6, max_size=6))
def test_friction_is_viscous_plus_coulomb_outside_the_rest_band(qd):
    qd = np.array(qd)
    G, B, Tc = PUMA.G, PUMA.B, PUMA.Tc
    tc = np.where(qd > QD_REST, Tc[:, 0], np.where(qd < -QD_REST, Tc[:, 1], 0.0))
    np.testing.assert_allclose(PUMA.friction(qd), G * (B * qd + tc), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("n", [1, 36, 5000])
def test_every_kernel_path_treats_round_off_as_rest(n):
    """One sample, a block and a threaded batch take different kernels: all have the band."""
    rng = np.random.default_rng(n)
    q = rng.uniform(-np.pi, np.pi, (n, 6))
    qd = rng.choice([-1e-18, 0.0, 1e-18], (n, 6))
    qdd = rng.normal(size=(n, 6))
    np.testing.assert_allclose(
        PUMA.rne(q, qd, qdd), PUMA.nofriction().rne(q, qd, qdd), rtol=0, atol=1e-9
    )
    moving = np.where(qd >= 0, 1e-6, -1e-6)
    step = PUMA.rne(q, moving, qdd) - PUMA.nofriction().rne(q, moving, qdd)
    assert np.all(np.abs(step) > 0.1)  # the smallest Coulomb torque: 0.3 N m (joint 6)
