"""The designer's three-joint arm with the link length L as a symbol (thesis chapter 5)."""

import numpy as np
import pytest
import sympy as sp

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.designer import scaled_arm
from symbolic_helpers import evaluate, states

PUMA = fa.puma560()
L = sy.length_symbol()
Q3 = sy.joint_symbols(3)


@pytest.fixture(scope="module")
def model():
    A, B, C, G = sy.designer_arm_dynamics()
    return A, B, C, G, sy.torque(A, B, C, G)


@pytest.mark.parametrize("length", [0.48, 0.8635, 1.44, 2.02])
def test_equals_the_numeric_scaled_arm(model, length):
    """At a numeric L the formulas are fruitarm.designer.scaled_arm's dynamics (no motors)."""
    robot = scaled_arm(length, motors=False)
    q, qd, qdd = states(3, 60, seed=31)
    tau = evaluate(model[4].subs(L, length), Q3[0] + Q3[1] + Q3[2], np.hstack([q, qd, qdd]))[
        :, :, 0
    ]
    np.testing.assert_allclose(tau, robot.rne(q, qd, qdd), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(
        evaluate(model[0].subs(L, length), Q3[0], q), robot.inertia(q), atol=1e-10
    )


@pytest.mark.parametrize(
    "kw", [dict(offsets="puma"), dict(inertia="cube"), dict(inertia="stretch"), dict(motor=True)]
)
def test_variants_equal_the_numeric_arm(kw):
    length = 1.2
    A, B, C, G = sy.designer_arm_dynamics(**kw)
    robot = scaled_arm(
        length,
        offsets=kw.get("offsets", "none"),
        inertia=kw.get("inertia", "suspension"),
        motors=kw.get("motor", False),
    ).nofriction("all")
    q = states(3, 40, seed=32)[0]
    np.testing.assert_allclose(evaluate(A.subs(L, length), Q3[0], q), robot.inertia(q), atol=1e-10)
    np.testing.assert_allclose(
        evaluate(G.subs(L, length), Q3[0], q)[:, :, 0], robot.gravload(q), atol=1e-10
    )


def _degrees(expr):
    e = sp.expand(expr)
    return set() if e == 0 else {m[0] for m in sp.Poly(e, L).monoms()}


def test_geometric_scaling_laws():
    """Mass and centre of gravity proportional to L and inertia to m L^2 (every axis): the whole
    arm is the Puma's scaled, so inertial torques go as L^3 and gravity torques as L^2."""
    A, B, C, G = sy.designer_arm_dynamics(inertia="cube")
    for M, degree in ((A[1:, 1:], 3), (B[1:, :], 3), (C[1:, :], 3), (G[1:, :], 2)):
        for e in M:
            assert _degrees(e) <= {degree}
    assert _degrees(A[1, 1]) == {3} and _degrees(G[1]) == {2}
    assert _degrees(A[0, 0]) == {0, 3}  # link 1 keeps the Puma's inertia


def test_suspension_inertia_adds_terms_linear_in_length():
    """About a link's own long axis (x2, z3) the suspension model gives I proportional to m, not
    m L^2: terms linear in L where joint 1 turns the links about their long axes; joints 2 and 3
    turn them across, so their rows stay L^3."""
    A, B, C, G = sy.designer_arm_dynamics()
    assert (
        _degrees(A[0, 0]) == {0, 1, 3}
        and _degrees(B[0, 0]) == {1, 3}
        and _degrees(C[1, 0]) == {1, 3}
    )
    assert _degrees(A[1, 1]) == {3} and _degrees(A[2, 2]) == {3} and _degrees(G[2]) == {2}


def test_table_states_the_assumptions_as_formulas():
    t = sy.designer_arm_table()
    L0 = PUMA.a[1]
    assert t.a == (0, L, 0) and t.d == (0, 0, 0)
    assert float(t.mass[1] / L) == pytest.approx(PUMA.mass[1] / L0, rel=1e-15)  # m = rho L
    assert float(t.mass[2] / L) == pytest.approx(PUMA.mass[2] / PUMA.d[3], rel=1e-15)
    assert float(t.com[2][2] / L) == pytest.approx(PUMA.com[2][2] / PUMA.d[3], rel=1e-15)
    assert float(t.link_inertia[1][1][1] / L**3) == pytest.approx(
        PUMA.link_inertia[1][1][1] / L0**3, rel=1e-15
    )
    assert float(t.link_inertia[1][0][0] / L) == pytest.approx(
        PUMA.link_inertia[1][0][0] / L0, rel=1e-15
    )
    assert t.com[1][2] == 0 and t.mass[0] == pytest.approx(PUMA.mass[0])


def test_bad_options():
    with pytest.raises(ValueError, match="offsets must be one of"):
        sy.designer_arm_table(offsets="scaled")
    with pytest.raises(ValueError, match="inertia must be one of"):
        sy.designer_arm_table(inertia="sphere")
