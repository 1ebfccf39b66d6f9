"""fruitarm.designer.motion: rest-to-rest quintic legs at any time."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fruitarm.designer.motion import mechanical_energy, min_duration, motion
from fruitarm.trajectory import jtraj

fast = settings(max_examples=40, deadline=None)
angles = arrays(float, (4, 3), elements=st.floats(-3, 3))
times = arrays(float, (3,), elements=st.floats(0.1, 5))


@given(W=angles, D=times)
@fast
def test_legs_start_and_end_at_rest_on_their_waypoints(W, D):
    m = motion(W, D)
    q, qd, qdd = m.sample(m.knots)
    np.testing.assert_allclose(q, W, atol=1e-12)
    np.testing.assert_allclose(qd, 0, atol=1e-12)
    np.testing.assert_allclose(qdd, 0, atol=1e-9)


@given(W=angles, D=times)
@fast
def test_velocity_and_acceleration_are_the_derivatives(W, D):
    m = motion(W, D)
    t = np.linspace(0, m.duration, 4001)
    q, qd, _ = m.sample(t)
    h = t[1] - t[0]
    # a central difference is off by at most h^2/6 max|jerk|; a quintic rest-to-rest leg of
    # amplitude dq and duration T has |jerk| <= 60 |dq| / T^3 (a 0.1 s leg of 1 rad: 0.02 rad/s)
    jerk = 60 * np.abs(np.diff(W, axis=0)).max() / D.min() ** 3
    np.testing.assert_allclose(
        np.gradient(q, h, axis=0)[1:-1], qd[1:-1], atol=1.01 * h**2 / 6 * jerk + 1e-9
    )
    assert np.all(np.abs(qd) <= 15 / 8 * np.abs(np.diff(W, axis=0)).max() / D.min() + 1e-9)


def test_a_leg_is_jtraj():
    q0, q1 = np.array([0.0, -0.7, 0.7]), np.array([1.0, 0.2, -0.4])
    t = np.linspace(0, 1.96, 36)
    ref = jtraj(q0, q1, t)
    got = motion([q0, q1], [1.96]).sample(t)
    for a, b in zip(got, ref):
        np.testing.assert_allclose(a, b, atol=1e-12)


@given(dq=arrays(float, (3,), elements=st.floats(-3, 3)))
@fast
def test_min_duration_meets_the_speed_and_acceleration_limits(dq):
    v, a = np.array([1.0, 0.8, 1.5]), np.array([2.0, 1.0, 3.0])
    T = float(min_duration(dq, v, a))
    if T == 0:
        assert np.all(dq == 0)
        return
    _, qd, qdd = motion([np.zeros(3), dq], [T]).sample(np.linspace(0, T, 2001))
    assert np.all(np.abs(qd).max(axis=0) <= v * (1 + 1e-9))
    assert np.all(np.abs(qdd).max(axis=0) <= a * (1 + 1e-6))
    assert np.any(np.abs(qd).max(axis=0) >= v * 0.999) or np.any(
        np.abs(qdd).max(axis=0) >= a * 0.99
    )


def test_energy_of_a_constant_power():
    t = np.linspace(0, 2, 11)
    assert mechanical_energy(t, np.full((11, 2), 3.0), np.full((11, 2), -0.5)) == pytest.approx(6)


@pytest.mark.parametrize(
    "W, D, match",
    [
        ([[0.0]], [], "waypoints"),
        ([[0.0], [1.0]], [0.0], "durations"),
        ([[0.0], [np.nan]], [1.0], "waypoints"),
    ],
)
def test_bad_motion_is_named(W, D, match):
    with pytest.raises(ValueError, match=match):
        motion(W, D)
