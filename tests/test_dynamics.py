"""Properties of the dynamics and the Toolbox's motor-inertia / friction behaviour."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import fruitarm as fa
from fruitarm import dynamics as dy

PUMA = fa.puma560()
angles = arrays(float, 6, elements=st.floats(-np.pi, np.pi))
rates = arrays(float, 6, elements=st.floats(-3, 3))
fast = settings(max_examples=60, deadline=None)


@fast
@given(angles)
def test_inertia_symmetric_positive_definite(q):
    M = PUMA.inertia(q)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M).min() > 0


@fast
@given(angles, rates, arrays(float, 6, elements=st.floats(-50, 50)))
def test_rne_inverts_accel(q, qd, tau):
    qdd = PUMA.accel(q, qd, tau)
    np.testing.assert_allclose(PUMA.rne(q, qd, qdd), tau, atol=1e-8)


@fast
@given(angles)
def test_gravload_is_rne_at_rest(q):
    z = np.zeros(6)
    np.testing.assert_allclose(PUMA.gravload(q), PUMA.rne(q, z, z), atol=1e-12)


@fast
@given(angles, rates, rates)
def test_rne_decomposes(q, qd, qdd):
    """rne = M qdd + C qd + G + friction (eq. 2-7 plus the motor terms)."""
    tau = PUMA.rne(q, qd, qdd)
    parts = (
        PUMA.inertia(q) @ qdd + PUMA.coriolis(q, qd) @ qd + PUMA.gravload(q) + PUMA.friction(qd)
    )
    np.testing.assert_allclose(tau, parts, atol=1e-9)


def test_armature_is_jm_g_squared():
    q = fa.QREADY
    qdd = np.eye(6)[1]
    z = np.zeros(6)
    diff = PUMA.nofriction("all").rne(q, z, qdd, gravity=z[:3]) - PUMA.nomotor().rne(
        q, z, qdd, gravity=z[:3]
    )
    np.testing.assert_allclose(diff, PUMA.Jm * PUMA.G**2 * qdd, rtol=1e-12)
    assert (
        PUMA.armature[1] == pytest.approx(PUMA.Jm[1] * PUMA.G[1] ** 2) and PUMA.armature[1] > 2.3
    )


def test_friction_models_toolbox_conventions():
    qd = np.array([0.5, -0.5, 0.5, 0.0, -1.0, 1.0])
    rtb8 = fa.puma560(friction_model="rtb8")
    rtb9 = fa.puma560(friction_model="rtb9")
    G, B, Tc = PUMA.G, PUMA.B, PUMA.Tc
    tc = np.where(qd > 0, Tc[:, 0], np.where(qd < 0, Tc[:, 1], 0))
    np.testing.assert_allclose(rtb8.friction(qd), G * (B * qd + tc))
    np.testing.assert_allclose(rtb9.friction(qd), np.abs(G) * (np.abs(G) * B * qd + tc))
    # by hand, joint 1 at +1 rad/s (G1 = -62.6111, B1 = 1.48e-3, Tc1+ = 0.395 in
    # data/puma560/motors.csv):
    # rtb8: -62.6111 * (1.48e-3 + 0.395) = -24.824049; rtb9: 62.6111 * (62.6111 * 1.48e-3 + 0.395)
    # = 30.533206
    one = np.eye(6)[0]
    assert rtb8.friction(one)[0] == pytest.approx(-24.824049, abs=1e-6)
    assert rtb9.friction(one)[0] == pytest.approx(30.533206, abs=1e-6)
    # rtb9 friction always opposes the motion (the motor must supply it)
    assert np.all(rtb9.friction(qd) * qd >= 0)
    assert rtb8.friction(np.zeros(6)).tolist() == [0.0] * 6


def test_nofriction_removes_coulomb_only_by_default():
    nf = PUMA.nofriction()
    assert np.all(nf.Tc == 0) and np.array_equal(nf.B, PUMA.B) and np.array_equal(nf.Jm, PUMA.Jm)
    assert np.all(PUMA.nofriction("all").B == 0)
    assert np.all(PUMA.nofriction("viscous").B == 0) and np.array_equal(
        PUMA.nofriction("viscous").Tc, PUMA.Tc
    )
    with pytest.raises(ValueError, match="which"):
        PUMA.nofriction("some")
    assert PUMA.Tc.any(), "the original is untouched"


def test_batch_equals_loop():
    rng = np.random.default_rng(5)
    q, qd, qdd = (rng.normal(size=(7, 6)) for _ in range(3))
    batch = PUMA.rne(q, qd, qdd)
    for i in range(7):
        np.testing.assert_allclose(batch[i], PUMA.rne(q[i], qd[i], qdd[i]), atol=1e-12)
    assert PUMA.rne(q[0], qd[0], qdd[0]).shape == (6,)
    assert PUMA.inertia(q).shape == (7, 6, 6)
    assert PUMA.coriolis(q, qd).shape == (7, 6, 6)


def test_single_state_broadcasts_against_batch():
    rng = np.random.default_rng(6)
    q = rng.normal(size=(4, 6))
    out = PUMA.rne(q, np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(out, PUMA.gravload(q), atol=1e-12)


def test_energy_balance_along_fdyn():
    """For the frictionless robot d/dt(T + V) = qd . tau: integrate the power and compare."""
    robot = fa.puma560().nofriction("all")
    t = np.linspace(0, 0.5, 501)

    def law(time, q, qd):
        return np.array([2.0, -3.0 * np.sin(5 * time), 1.0, 0.1, -0.1, 0.05]) - 2.0 * qd

    res = robot.fdyn(t, fa.QREADY, np.zeros(6), torque=law, rtol=1e-11, atol=1e-12)
    E = dy.kinetic_energy(robot, res.q, res.qd) + dy.potential_energy(robot, res.q)
    power = np.array([law(ti, qi, qdi) @ qdi for ti, qi, qdi in zip(res.t, res.q, res.qd)])
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(res.t))])
    assert np.ptp(E) > 1.0, "the test must move the robot"
    np.testing.assert_allclose(E - E[0], work, atol=2e-4)


def test_free_motion_conserves_energy():
    robot = fa.puma560().nomotor()
    res = robot.fdyn(np.linspace(0, 0.4, 41), fa.QREADY, np.zeros(6), rtol=1e-11, atol=1e-12)
    E = dy.kinetic_energy(robot, res.q, res.qd) + dy.potential_energy(robot, res.q)
    assert np.ptp(dy.potential_energy(robot, res.q)) > 1.0
    np.testing.assert_allclose(E, E[0], atol=1e-6)


def test_potential_energy_gradient_is_gravload():
    q = np.array([0.3, -0.4, 0.5, 0.1, 0.7, -0.2])
    h = 1e-6
    grad = np.array(
        [
            (dy.potential_energy(PUMA, q + h * e) - dy.potential_energy(PUMA, q - h * e)) / (2 * h)
            for e in np.eye(6)
        ]
    )
    np.testing.assert_allclose(grad, PUMA.gravload(q), atol=1e-6)


@pytest.mark.parametrize(
    "bad, match",
    [
        (dict(q=np.zeros(5)), r"q must have shape \(6,\)"),
        (dict(qd=np.full(6, np.nan)), "qd must be finite"),
        (dict(qdd=np.array([0, 0, np.inf, 0, 0, 0])), "qdd must be finite"),
        (dict(q=np.zeros((3, 6)), qd=np.zeros((2, 6))), "qd has 2 samples"),
    ],
)
def test_bad_input_names_the_argument(bad, match):
    args = dict(q=np.zeros(6), qd=np.zeros(6), qdd=np.zeros(6)) | bad
    with pytest.raises(ValueError, match=match):
        PUMA.rne(**args)


def test_accel_names_tau():
    with pytest.raises(ValueError, match="tau must be finite"):
        PUMA.accel(np.zeros(6), np.zeros(6), [np.nan] * 6)
    with pytest.raises(ValueError, match=r"tau must have shape \(6,\)"):
        PUMA.accel(np.zeros(6), np.zeros(6), np.zeros(4))


def test_bad_gravity_and_fdyn_time():
    with pytest.raises(ValueError, match="gravity"):
        PUMA.rne(np.zeros(6), np.zeros(6), np.zeros(6), gravity=[0, 0])
    with pytest.raises(ValueError, match="t must"):
        PUMA.fdyn(-1.0, np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="t must"):
        PUMA.fdyn([0.0, 0.2, 0.1], np.zeros(6), np.zeros(6))
