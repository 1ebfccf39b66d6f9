"""Symbolic Newton-Euler (both forms of chapter 2) and Armstrong's model (eq. 2-7) against the
numeric dynamics, Pinocchio-checked elsewhere, and against textbook closed forms."""

import math

import numpy as np
import pytest
import sympy as sp

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.symbolic.algebra import Algebra
from fruitarm.symbolic.newton_euler import rne_base, rne_link
from symbolic_helpers import evaluate, states

PUMA = fa.puma560()
RIGID = PUMA.nomotor()
Q, QD, QDD = sy.joint_symbols(6)


@pytest.fixture(scope="module")
def arm():
    """The Puma's model as polynomials (one derivation, < 1 s) and as sympy matrices."""
    a = sy.armstrong(PUMA)
    return a, a.matrices()


def test_torque_matches_numeric_rne(arm):
    A, B, C, G = arm[1]
    q, qd, qdd = states(6, 250, seed=11)
    tau = evaluate(sy.torque(A, B, C, G), Q + QD + QDD, np.hstack([q, qd, qdd]))[:, :, 0]
    np.testing.assert_allclose(tau, RIGID.rne(q, qd, qdd), rtol=0, atol=1e-9)


def test_a_is_the_inertia_matrix_and_g_the_gravity_load(arm):
    A, _, _, G = arm[1]
    q = states(6, 250, seed=12)[0]
    np.testing.assert_allclose(evaluate(A, Q, q), RIGID.inertia(q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(evaluate(G, Q, q)[:, :, 0], RIGID.gravload(q), rtol=0, atol=1e-9)


def test_a_is_exactly_symmetric(arm):
    poly = arm[0]
    assert all(poly.A[i][j] == poly.A[j][i] for i in range(6) for j in range(6))
    assert (arm[1][0] - arm[1][0].T).is_zero_matrix


def test_b_and_c_columns_follow_the_thesis_ordering(arm):
    """Column k of B multiplies qd_j qd_l for (j, l) = pairs(6)[k]; column j of C multiplies
    qd_j^2.
    Checked with the numeric rne: velocity torques at qd = e_j + e_l minus those at e_j and e_l."""
    _, B, C, _ = arm[1]
    q = states(6, 20, seed=13)[0]
    Bn, Cn = evaluate(B, Q, q), evaluate(C, Q, q)
    e, z = np.eye(6), np.zeros((20, 6))

    def h(v):
        return RIGID.rne(q, np.tile(v, (20, 1)), z, gravity=np.zeros(3))

    for j in range(6):
        np.testing.assert_allclose(Cn[:, :, j], h(e[j]), atol=1e-10)
    for k, (j, l) in enumerate(sy.pairs(6)):
        np.testing.assert_allclose(Bn[:, :, k], h(e[j] + e[l]) - h(e[j]) - h(e[l]), atol=1e-10)


def test_pairs_is_the_thesis_ordering():
    """[qd qd] = [qd1 qd2, qd1 qd3, ..., qd1 qdn, qd2 qd3, qd2 qd4, ..., qd_{n-1} qd_n]."""
    assert sy.pairs(6)[:5] == [(0, 1), (0, 2), (0, 3), (0, 4), (0, 5)]
    assert sy.pairs(6)[5:7] == [(1, 2), (1, 3)] and sy.pairs(6)[-1] == (4, 5)
    assert len(sy.pairs(6)) == 6 * 5 // 2
    qq, q2 = sy.velocity_products(QD)
    assert qq[0] == QD[0] * QD[1] and qq[-1] == QD[4] * QD[5] and q2[2] == QD[2] ** 2


def test_motor_inertia_goes_on_the_diagonal(arm):
    Am = sy.armstrong_form(PUMA, motor=True)[0]
    diff = (Am - arm[1][0]).applyfunc(sp.nsimplify)
    assert diff == sp.diag(*[sp.nsimplify(float(x)) for x in PUMA.armature]) or np.allclose(
        np.array(diff, dtype=float), np.diag(PUMA.armature), rtol=1e-14, atol=0
    )
    q = states(6, 50, seed=14)[0]
    np.testing.assert_allclose(evaluate(Am, Q, q), PUMA.inertia(q), rtol=0, atol=1e-9)


def test_link_and_base_frame_forms_give_the_same_torques():
    """Eqs. 2-8 ... 2-28 (base frame) and 2-12 ... 2-31 (link frames): identical polynomials for
    the
    full tau(q, qd, qdd) of the Puma, compared exactly in the canonical form."""
    alg = Algebra(sy.from_robot(PUMA), rates=True)
    link, base = rne_link(alg), rne_base(alg)
    assert all(a == b for a, b in zip(link, base))
    assert sum(len(p) for p in link) > 1000  # a real, large comparison


def test_full_symbolic_rne_equals_armstrong_form(arm):
    tau = sy.rne(PUMA)
    assert (sp.expand(tau - sy.torque(*sy.armstrong_form(PUMA, sums=False)))).is_zero_matrix


def test_differentiation_gives_the_same_matrices(arm):
    d = sy.armstrong(PUMA, method="diff", frame="base").matrices(sums=False)
    s = arm[0].matrices(sums=False)
    assert all(x == y for x, y in zip(d, s))  # canonical forms: structurally equal


def _rpr():
    """An R-P-R arm with symbolic lengths and masses and a prismatic middle joint."""
    L1, L3, m1, m2, m3, g = sp.symbols("L1 L3 m1 m2 m3 g", positive=True)
    I3 = sp.Symbol("I3")
    return sy.dh_table(
        alpha=[math.pi / 2, -math.pi / 2, 0.0],
        a=[0, 0, L3],
        d=[L1, 0, 0],
        theta=[0, 0.3, 0],
        offset=[0, 0.1, 0],
        joint="RPR",
        mass=[m1, m2, m3],
        com=[(0, -L1 / 2, 0), (0, 0, sp.Rational(-1, 5)), (-L3 / 2, 0, 0)],
        inertia=[
            [(0, 0, 0)] * 3,
            [[sp.Rational(1, 100), 0, 0], [0, sp.Rational(1, 100), 0], [0, 0, 0]],
            [[0, 0, 0], [0, I3, 0], [0, 0, I3]],
        ],
        gravity=(0, 0, -g),
    ), (L1, L3, m1, m2, m3, g, I3)


def test_symbolic_prismatic_arm_both_forms_and_numeric():
    table, (L1, L3, m1, m2, m3, g, I3) = _rpr()
    alg = Algebra(table, rates=True)
    assert all(a == b for a, b in zip(rne_link(alg), rne_base(alg)))
    values = {L1: 0.4, L3: 0.3, m1: 2.0, m2: 1.5, m3: 1.2, g: 9.81, I3: 0.02}
    robot = fa.dh_robot(
        alpha=[math.pi / 2, -math.pi / 2, 0.0],
        a=[0, 0, 0.3],
        d=[0.4, 0, 0],
        theta=[0, 0.3, 0],
        offset=[0, 0.1, 0],
        joint="RPR",
        mass=[2.0, 1.5, 1.2],
        com=[(0, -0.2, 0), (0, 0, -0.2), (-0.15, 0, 0)],
        inertia=[np.zeros(3 * 2), [0.01, 0.01, 0, 0, 0, 0], [0, 0.02, 0.02, 0, 0, 0]],
    )
    tau = sy.rne(table).subs(values)
    q, qd, qdd = states(3, 100, seed=15)
    q3 = sy.joint_symbols(3)
    got = evaluate(tau, q3[0] + q3[1] + q3[2], np.hstack([q, qd, qdd]))[:, :, 0]
    np.testing.assert_allclose(got, robot.rne(q, qd, qdd), atol=1e-9)


def test_planar_two_link_textbook_closed_form():
    """Point masses at the link ends (Spong, Hutchinson & Vidyasagar, ch. 7): exact symbolic
    match."""
    m1, m2, L1, L2, g = sp.symbols("m1 m2 L1 L2 g", positive=True)
    t = sy.dh_table([0, 0], [L1, L2], [0, 0], mass=[m1, m2], gravity=(0, -g, 0))
    A, B, C, G = sy.armstrong_form(t, sums=False)
    q1, q2 = sy.joint_symbols(2)[0]
    c2, s2 = sp.cos(q2), sp.sin(q2)
    a12 = m2 * (L2**2 + L1 * L2 * c2)
    expected_A = sp.Matrix(
        [[m1 * L1**2 + m2 * (L1**2 + L2**2 + 2 * L1 * L2 * c2), a12], [a12, m2 * L2**2]]
    )
    h = m2 * L1 * L2 * s2
    assert sp.expand(A - expected_A).is_zero_matrix
    assert sp.expand(B - sp.Matrix([[-2 * h], [0]])).is_zero_matrix
    assert sp.expand(C - sp.Matrix([[0, -h], [h, 0]])).is_zero_matrix
    expected_G = sp.Matrix(
        [
            (m1 + m2) * g * L1 * sp.cos(q1) + m2 * g * L2 * sp.cos(q1 + q2),
            m2 * g * L2 * sp.cos(q1 + q2),
        ]
    )
    assert sp.expand(sp.expand_trig(G - expected_G)).is_zero_matrix


def test_sums_form_is_equal_and_uses_q2_plus_q3(arm):
    A, B, C, G = arm[1]
    plain = sy.armstrong_form(PUMA, sums=False)
    assert G.has(sp.sin(Q[1] + Q[2])) and not plain[3].has(sp.sin(Q[1] + Q[2]))
    q = states(6, 30, seed=16)[0]
    for x, y in zip((A, B, C, G), plain):
        np.testing.assert_allclose(evaluate(x, Q, q), evaluate(y, Q, q), atol=1e-12)


def test_bad_arguments():
    with pytest.raises(ValueError, match="frame must be one of"):
        sy.armstrong_form(PUMA, frame="world")
    with pytest.raises(ValueError, match="method must be one of"):
        sy.armstrong_form(PUMA, method="lagrange")
    with pytest.raises(ValueError, match="robot must be"):
        sy.armstrong_form({"a": [1]})
