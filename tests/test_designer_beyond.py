"""Beyond the thesis: canopy coverage, torque map, motor sizing, pick-duration trade-off."""

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fruitarm.designer import (
    FRUIT_NAMES,
    design_arm,
    ellipsoid,
    hedge_strip,
    load_fruits,
    peak_torques,
    read_fruits_csv,
    sphere,
)
from fruitarm.designer.coverage import coverage
from fruitarm.designer.cycle import approach
from fruitarm.designer.motors import motor_sizing
from fruitarm.dynamics import gravload
from fruitarm.viz import figures_designer as F


@pytest.fixture(scope="module")
def citrus():
    return design_arm(load_fruits("citrus"))


def test_coverage_of_the_five_fruits(citrus):
    cov = coverage(citrus, citrus.points())
    assert cov.within_limits.all() and cov.fraction == 1.0
    assert np.allclose(cov.peak, citrus.max_torque_array(), rtol=1e-12)
    assert np.allclose(cov.lowest_elbow, citrus.lowest_elbow())


def test_coverage_counts_and_torques(citrus):
    P = sphere([0.3, 0.0, 1.75], 1.0, 2000, rng=3)
    cov = citrus.coverage(P, chunk=300)
    ok = cov.within_limits
    assert cov.fraction == pytest.approx(ok.mean()) and 0.3 < cov.fraction < 1.0
    far = np.linalg.norm(P - citrus.robot.base[:3, 3], axis=1) > 2 * citrus.a + 1e-9
    assert not ok[far].any() and np.isnan(cov.peak[~ok]).all()
    sub = np.flatnonzero(ok)[:50]
    assert np.allclose(cov.peak[sub], peak_torques(citrus.robot, cov.q[sub]), rtol=1e-12)
    assert np.allclose(cov.peak_over_canopy(), np.nanmax(cov.peak, axis=0))


def test_canopy_inside_the_rule_cylinder_is_covered():
    """The sizing rule's guarantee, over a whole hedge strip (depth a, |y|, |z-b| <= R/sqrt2)."""
    d = design_arm(load_fruits("hedge"))
    R = d.sizing.radius
    P = hedge_strip(
        d.fruits.front[0],
        d.a,
        2 * R / np.sqrt(2),
        2 * R / np.sqrt(2),
        3000,
        rng=4,
        z0=d.b - R / np.sqrt(2),
    )
    assert coverage(d, P).reachable.all()


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 200), st.integers(0, 10**6), st.booleans())
def test_ellipsoid_sampler(n, seed, surface):
    c, s = np.array([0.2, -0.1, 1.5]), np.array([0.5, 1.0, 0.8])
    P = ellipsoid(c, s, n, rng=seed, surface=surface)
    r = np.sum(((P - c) / s) ** 2, axis=1)
    assert P.shape == (n, 3)
    assert np.all(r <= 1 + 1e-12) and (not surface or np.allclose(r, 1))
    assert np.array_equal(P, ellipsoid(c, s, n, rng=np.random.default_rng(seed), surface=surface))


def test_hedge_strip_bounds():
    P = hedge_strip(1.0, 0.5, 2.0, 3.0, 500, rng=0, z0=0.2)
    assert np.all((P[:, 0] <= 1.0) & (P[:, 0] >= 0.5) & (np.abs(P[:, 1]) <= 1.0))
    assert np.all((P[:, 2] >= 0.2) & (P[:, 2] <= 3.2))
    with pytest.raises(ValueError, match="depth must be > 0 m"):
        hedge_strip(1.0, 0.0, 1.0, 1.0, 10)


def test_read_fruits_csv_converts_units(tmp_path):
    f = tmp_path / "fruit.csv"
    f.write_text("# measured\nx[mm],y[mm],z[mm]\n300,-100,1500\n450,200,2100\n")
    assert np.allclose(read_fruits_csv(f), [[0.3, -0.1, 1.5], [0.45, 0.2, 2.1]])


def test_torque_map_figure(citrus):
    cov = coverage(citrus, sphere([0.3, 0, 1.75], 1.0, 400, rng=1, surface=True))
    fig = F.fig_torque_map(cov)
    reached = fig.axes[0].collections[-1]
    assert np.allclose(reached.get_array(), cov.peak[cov.within_limits, 1])


def test_motor_sizing_of_a_sine_by_hand():
    """tau = A sin(w t), qd = B cos(w t) over whole periods: peak A, RMS A / sqrt 2, peak speed
    B, peak power A B / 2 (at w t = 45 deg), by hand."""
    t = np.linspace(0.0, 2.0, 800, endpoint=False)
    A, B, w = np.array([10.0, 20.0, 40.0]), np.array([1.0, 0.5, 2.0]), 2 * np.pi
    cyc = SimpleNamespace(tau=A * np.sin(w * t)[:, None], qd=B * np.cos(w * t)[:, None])
    m = motor_sizing(cyc, gear=[1.0, 2.0, 4.0])
    np.testing.assert_allclose(m.peak_torque, A, rtol=1e-4)
    np.testing.assert_allclose(m.rms_torque, A / np.sqrt(2), rtol=1e-12)
    np.testing.assert_allclose(m.peak_speed, B, rtol=1e-12)
    np.testing.assert_allclose(m.peak_power, A * B / 2, rtol=1e-4)
    np.testing.assert_allclose(m.motor_peak_torque, A / [1, 2, 4], rtol=1e-4)
    np.testing.assert_allclose(m.motor_peak_rpm, B * [1, 2, 4] * 60 / (2 * np.pi), rtol=1e-12)


def test_motor_sizing(citrus):
    c = citrus.pick_cycle()
    m = motor_sizing(c, robot=citrus.robot)
    # the pick cycle's peak is that of the approach legs, which the design computes on its own
    # path (jtraj legs only, no pause or return): the thesis's max(abs(tau)) per joint
    np.testing.assert_allclose(m.peak_torque, citrus.max_torque_array().max(axis=0), rtol=1e-12)
    assert np.all(m.rms_torque <= m.peak_torque) and np.all(
        m.peak_power <= m.peak_torque * m.peak_speed + 1e-9
    )
    assert np.allclose(m.gear, np.abs(citrus.robot.G))
    assert np.allclose(m.motor_peak_torque * m.gear, m.peak_torque)
    assert np.allclose(m.motor_peak_speed, m.peak_speed * m.gear)
    direct = motor_sizing(c, gear=1.0)
    assert np.allclose(direct.motor_peak_torque, m.peak_torque)
    assert "motor rpm" in m.table()
    with pytest.raises(ValueError, match="gear"):
        motor_sizing(c, gear=[1, 0, 2])


def test_duration_tradeoff(citrus):
    T0 = citrus.t[-1]
    tr = citrus.duration_tradeoff([0.8, T0, 4.0, 1e4])
    assert tr.peak.shape == (4, 5, 3) and tr.names == tuple(FRUIT_NAMES)
    assert np.allclose(tr.peak[1], citrus.max_torque_array(), rtol=1e-12)
    assert np.all(np.diff(tr.worst()[:3], axis=0) <= 1e-9) and np.all(
        tr.worst()[0] > tr.worst()[1]
    )
    q = approach(citrus.reach.q, citrus.t)[0]  # quasi-static limit
    static = np.abs(gravload(citrus.robot, q.reshape(-1, 3))).reshape(q.shape).max(axis=1)
    assert np.allclose(tr.peak[3], static, rtol=1e-5, atol=1e-6)
    with pytest.raises(ValueError, match="durations must be positive"):
        citrus.duration_tradeoff([1.0, -1.0])
