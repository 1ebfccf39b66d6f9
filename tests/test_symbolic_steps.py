"""fruitarm.symbolic.steps: the step-by-step Newton-Euler recursions of thesis chapter 2 against
the
exact-arithmetic fruitarm.symbolic.rne and the numeric rne, in both frames."""

import numpy as np
import pytest
import sympy as sp

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.symbolic import steps as dv
from fruitarm.symbolic.table import dh_table


def _numeric(expr_matrix, symbols, values):
    f = sp.lambdify(symbols, expr_matrix, "numpy")
    return np.array([np.asarray(f(*row), dtype=float).ravel() for row in values])


def _rp_robot():
    """Revolute-prismatic-revolute arm with odd twists, offsets and inertias (exercises 2-18 ...
    2-21)."""
    return fa.dh_robot(
        alpha=[0.3, -1.0, np.pi / 2],
        a=[0.2, 0.3, 0.1],
        d=[0.1, 0.0, 0.2],
        offset=[0.1, 0.2, -0.3],
        joint="RPR",
        theta=[0, 0.4, 0],
        mass=[1.0, 2.0, 3.0],
        com=[[0.1, 0, 0.2], [0, 0.1, 0.1], [0.05, 0.02, 0.1]],
        inertia=[[0.1, 0.2, 0.3, 0.01, 0.02, 0.03]] * 3,
        name="rpr",
    )


@pytest.fixture(scope="module")
def planar():
    arm = dv.planar_arm(2)
    return arm, dv.link_frame(arm), dv.base_frame(arm)


def test_planar_two_link_frames_agree_exactly(planar):
    _, link, base = planar
    assert link.tau == base.tau  # canonical forms: identical expressions
    q1, q2 = sy.joint_symbols(2)[0]
    g, l2, m2 = sp.symbols("g l2 m2", positive=True)
    assert link.tau[1].coeff(g) == l2 * m2 * sp.cos(q1 + q2)  # the gravity term of joint 2


def test_planar_matches_symbolic_rne_and_armstrong(planar):
    arm, link, _ = planar
    rng = np.random.default_rng(7)
    q, qd, qdd = sy.joint_symbols(2)
    params = sorted(arm.free_symbols, key=str)
    symbols = list(q) + list(qd) + list(qdd) + params
    values = rng.uniform(0.2, 2.0, (50, len(symbols)))
    A, B, C, G = sy.armstrong_form(arm)
    ours = _numeric(link.tau, symbols, values)
    np.testing.assert_allclose(
        ours, _numeric(sy.rne(arm), symbols, values), rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(
        ours, _numeric(sy.torque(A, B, C, G), symbols, values), rtol=1e-12, atol=1e-12
    )


def test_planar_intermediates(planar):
    arm, link, base = planar
    q, qd, qdd = sy.joint_symbols(2)
    assert list(link.w[1]) == [0, 0, qd[0] + qd[1]] == list(base.w[1])  # eqs. 2-8, 2-12
    assert list(link.wd[1]) == [0, 0, qdd[0] + qdd[1]]
    # the base-frame vectors are the link-frame ones rotated by 0R_2 (planar: Rz(q1 + q2))
    c, s = sp.cos(q[0] + q[1]), sp.sin(q[0] + q[1])
    R02 = sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    simp = dv._Simplifier(arm)  # sin^2 + cos^2 = 1 reduction of the module under test
    for key in ("vd", "F", "f", "n"):
        diff = (R02 * getattr(link, key)[1] - getattr(base, key)[1]).applyfunc(simp)
        assert diff == sp.zeros(3, 1), key


@pytest.mark.parametrize("frame", ["link", "base"])
def test_numeric_robot_with_prismatic_joint_matches_rne(frame):
    robot = _rp_robot()
    steps = (dv.link_frame if frame == "link" else dv.base_frame)(robot, simplify=False)
    q, qd, qdd = sy.joint_symbols(3)
    rng = np.random.default_rng(3)
    Q, QD, QDD = rng.uniform(-2, 2, (3, 40, 3))
    ours = _numeric(steps.tau, list(q) + list(qd) + list(qdd), np.hstack([Q, QD, QDD]))
    np.testing.assert_allclose(ours, robot.nomotor().rne(Q, QD, QDD), atol=1e-9, rtol=0)


def test_puma_first_links_and_armature():
    puma = fa.puma560()
    table = sy.from_robot(puma, motor=True)
    three = dh_table(
        table.alpha[:3],
        table.a[:3],
        table.d[:3],
        mass=table.mass[:3],
        com=table.com[:3],
        inertia=table.link_inertia[:3],
        armature=table.armature[:3],
        gravity=table.gravity,
    )
    steps = dv.link_frame(three)
    q, qd, qdd = sy.joint_symbols(3)
    rng = np.random.default_rng(5)
    X = rng.uniform(-2, 2, (30, 9))
    ref = _numeric(sy.rne(three, motor=True), list(q) + list(qd) + list(qdd), X)
    np.testing.assert_allclose(
        _numeric(steps.tau, list(q) + list(qd) + list(qdd), X), ref, atol=1e-9, rtol=0
    )
    # the armature term is there: without it the torques differ by armature * qdd
    rigid = _numeric(sy.rne(three, motor=False), list(q) + list(qd) + list(qdd), X)
    assert np.abs(ref - rigid).max() > 0.1


def test_bad_input():
    with pytest.raises(ValueError, match="n must be a positive"):
        dv.planar_arm(0)
    with pytest.raises(ValueError, match="gravity must be"):
        dv.planar_arm(2, gravity="z")
