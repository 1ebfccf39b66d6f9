"""Physically possible inertial parameters (fruitarm.inertial): bodies built from point masses
are always possible (also flat ones), perturbed ones are caught with the link, the condition and
the number; the thesis's suspension scaling fails exactly outside 0.181 <= a <= 0.513 m, the
stretched-link model never."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fruitarm import dh_robot, puma560
from fruitarm.designer import PHYSICAL_INERTIA, design_arm, load_fruits, scaled_arm
from fruitarm.designer.massmodel import link_margins, suspension_threshold, torque_change
from fruitarm.inertial import (
    CONDITIONS,
    ImpossibleInertiaError,
    findings,
    inertia_from_second_moment,
    link_findings,
    pseudo_inertia,
    second_moment,
    triangle_margins,
)
from fruitarm.models.scaling import reference_lengths, suspension_limits
from fruitarm.se3 import rotx, roty, rotz

coord = st.floats(-2.0, 2.0, allow_nan=False)
point = st.tuples(coord, coord, coord)
weight = st.floats(0.0, 10.0)


def body(masses, points):
    """Mass (kg), centre of mass (3,) m and inertia about it (3, 3) kg m^2 of point masses."""
    m, p = np.asarray(masses, dtype=float), np.asarray(points, dtype=float)
    M = m.sum()
    c = (m[:, None] * p).sum(0) / M if M > 0 else np.zeros(3)
    r = p - c
    I = np.einsum("k,kij->ij", m, np.einsum("ki,ki->k", r, r)[:, None, None] * np.eye(3))
    I -= np.einsum("k,ki,kj->ij", m, r, r)
    return M, c, I


@st.composite
def bodies(draw, flat=None):
    """Point-mass bodies; ``flat`` 'plane' or 'line' puts every point on a plane or a line."""
    k = draw(st.integers(1, 8))
    pts = np.array(draw(st.lists(point, min_size=k, max_size=k)))
    if flat == "plane":
        pts[:, 2] = 0.0
    elif flat == "line":
        pts[:, 1:] = 0.0
    R = rotz(draw(coord)) @ roty(draw(coord)) @ rotx(draw(coord))
    return body(draw(st.lists(weight, min_size=k, max_size=k)), pts @ R.T + draw(point))


@given(st.one_of(bodies(), bodies("plane"), bodies("line")))
@settings(max_examples=300, deadline=None, derandomize=True)
def test_bodies_of_point_masses_are_possible(b):
    m, c, I = b
    assert link_findings(0, m, c, I) == []
    assert np.all(triangle_margins(I) >= -1e-9 * max(np.trace(I), 1e-300))
    if m > 0:  # J is the sum of m_k [p_k; 1][p_k; 1]^T: positive semi-definite
        assert np.linalg.eigvalsh(pseudo_inertia(m, c, I))[0] >= -1e-9 * np.trace(
            pseudo_inertia(m, c, I)
        )


@given(bodies(), st.floats(1e-6, 10.0))
@settings(max_examples=200, deadline=None, derandomize=True)
def test_a_heavier_largest_moment_breaks_the_triangle(b, excess):
    """Adding to the largest principal moment beyond the sum of the others is caught, with the
    excess as the finding's value; the pseudo-inertia test catches it too."""
    m, c, I = b
    w, V = np.linalg.eigh(I)
    scale = max(float(np.trace(I)), 1.0)
    bump = w[0] + w[1] - w[2] + excess * scale  # then w2' - (w0 + w1) = excess * scale
    bad = I + bump * np.outer(V[:, 2], V[:, 2])
    got = {f.condition: f for f in link_findings(3, max(m, 1.0), c, bad)}
    assert "triangle inequality" in got and "pseudo-inertia" in got
    f = got["triangle inequality"]
    assert f.link == 3 and f.message.startswith("link 4 (index 3): triangle inequality fails")
    assert f.value == pytest.approx(excess * scale, rel=1e-6, abs=1e-9 * scale)


@given(bodies(), st.floats(1e-6, 10.0))
@settings(max_examples=100, deadline=None, derandomize=True)
def test_negative_moment_and_mass_are_caught(b, amount):
    _, c, I = b
    w, V = np.linalg.eigh(I)
    neg = I - (w[0] + amount) * np.outer(V[:, 0], V[:, 0])  # smallest moment becomes -amount
    conds = [f.condition for f in link_findings(0, 1.0, c, neg)]
    assert "positive semi-definite" in conds
    f = [f for f in link_findings(0, -amount, c, I) if f.condition == "mass"]
    assert f and f[0].value == -amount and "mass = " in f[0].message


def test_each_condition_named_with_its_numbers():
    I = np.diag([0.1, 3.0, 1.0])
    f, g = findings([2.0], [[0, 0, 0]], [I])
    assert g.condition == "pseudo-inertia" and g.value < 0
    assert (f.link, f.condition) == (0, "triangle inequality")
    assert "Iyy - (Ixx + Izz) = 1.9 kg m^2" in f.message
    skew = np.array([[1.0, 0.5, 0], [0.0, 1.0, 0], [0, 0, 1.0]])
    assert next(g.condition for g in link_findings(1, 1.0, np.zeros(3), skew)) == "symmetric"
    massless = [g.condition for g in link_findings(2, 0.0, np.zeros(3), np.eye(3))]
    assert massless == ["massless inertia"]
    assert link_findings(2, 0.0, np.zeros(3), np.zeros((3, 3))) == []  # a frame: possible
    assert set(CONDITIONS) >= {"mass", "pseudo-inertia"}
    with pytest.raises(ValueError, match=r"mass, com, inertia must be \(n,\)"):
        findings([1.0], [[0, 0]], [np.eye(3)])


@given(st.lists(st.floats(-1.0, 1.0), min_size=9, max_size=9))
@settings(max_examples=100, deadline=None, derandomize=True)
def test_second_moment_and_inertia_are_inverse_maps(v):
    S = np.reshape(v, (3, 3))
    S = S + S.T
    np.testing.assert_allclose(second_moment(inertia_from_second_moment(S)), S, atol=1e-12)


def test_robot_names_the_failing_link():
    peach = design_arm(load_fruits("peach"))  # the thesis's suspension scaling
    assert not peach.robot.physically_possible
    (tri, pseudo) = peach.robot.inertial_findings()
    assert (tri.link, tri.condition, pseudo.condition) == (
        1,
        "triangle inequality",
        "pseudo-inertia",
    )
    assert tri.value == pytest.approx(21.0, abs=0.05)  # the Iyy - (Ixx + Izz) = 21.0
    with pytest.raises(ImpossibleInertiaError, match=r"link 2 \(index 1\): triangle inequality"):
        peach.robot.check_physical()
    thesis = puma560("thesis")
    assert thesis.physically_possible and thesis.check_physical() is thesis


def test_the_consensus_puma_is_not_a_real_body():
    """Corke & Armstrong-Helouvry's set (the Toolbox's mdl_puma560): link 1 has no mass but an
    inertia about its axis, link 3's moments break the triangle inequality."""
    got = [(f.link, f.condition) for f in puma560("consensus").inertial_findings()]
    assert got == [
        (0, "triangle inequality"),
        (0, "pseudo-inertia"),
        (0, "massless inertia"),
        (2, "triangle inequality"),
        (2, "pseudo-inertia"),
    ]
    tri = puma560("consensus").inertial_findings()[3]
    assert "Iyy - (Ixx + Izz) = 0.0075 kg m^2" in tri.message


# ------------------------------------------------------------ the thesis's scaling and the fix
def _analytic_limits():
    """The link-2 window of the suspension scaling written out: Ixx ∝ k (the long axis x2),
    Iyy and Izz ∝ k^3, so Iyy - (Ixx + Izz) = (Iyy0 - Izz0) k^3 - Ixx0 k changes sign at
    k^2 = Ixx0 / (Iyy0 - Izz0), and Ixx - (Iyy + Izz) at k^2 = Ixx0 / (Iyy0 + Izz0)."""
    p = puma560("thesis")
    ixx, iyy, izz = np.diag(p.link_inertia[1])
    a2 = reference_lengths(p)[1]
    return a2 * math.sqrt(ixx / (iyy + izz)), a2 * math.sqrt(ixx / (iyy - izz))


def test_suspension_threshold_is_0_513_m():
    lo, hi = _analytic_limits()
    assert round(hi, 3) == 0.513 and round(lo, 3) == 0.181
    lim = {(j, c): (a, b) for j, c, a, b in suspension_limits(puma560())}
    assert lim[(1, "Iyy - (Ixx + Izz)")] == pytest.approx((0.0, hi), rel=1e-12)
    assert lim[(1, "Ixx - (Iyy + Izz)")] == pytest.approx((lo, math.inf), rel=1e-12)
    assert lim[(2, "Izz - (Ixx + Iyy)")][0] == pytest.approx(0.0699, abs=5e-5)


@pytest.mark.parametrize("edge", [0, 1])
def test_suspension_arm_is_possible_exactly_inside_the_window(edge):
    a = _analytic_limits()[edge]
    up, down = a * (1 + 1e-6), a * (1 - 1e-6)
    inside, outside = (up, down) if edge == 0 else (down, up)
    assert scaled_arm(inside).physically_possible
    bad = scaled_arm(outside).inertial_findings()
    assert bad and all(f.link == 1 for f in bad)
    assert "triangle inequality" in {f.condition for f in bad}


def test_every_bundled_tree_is_past_the_threshold_and_stretch_fixes_it():
    for tree in ("peach", "citrus", "hedge"):
        thesis = design_arm(load_fruits(tree))
        assert thesis.a > _analytic_limits()[1] and not thesis.robot.physically_possible
        assert design_arm(load_fruits(tree), inertia=PHYSICAL_INERTIA).robot.physically_possible


@given(st.floats(0.01, 20.0), st.sampled_from(["none", "puma"]))
@settings(max_examples=100, deadline=None, derandomize=True)
def test_stretched_arm_is_possible_at_every_length(a, offsets):
    arm = scaled_arm(a, inertia="stretch", offsets=offsets)
    assert arm.inertial_findings() == []
    ref = scaled_arm(a, inertia="suspension", offsets=offsets)
    np.testing.assert_array_equal(arm.mass, ref.mass)
    np.testing.assert_array_equal(arm.com, ref.com)
    for j, ax in ((1, 0), (2, 2)):  # about the long axis both give I ∝ k
        assert arm.link_inertia[j][ax, ax] == pytest.approx(ref.link_inertia[j][ax, ax], rel=1e-12)
    np.testing.assert_array_equal(arm.link_inertia[0], ref.link_inertia[0])


def test_stretch_is_the_stretched_body():
    """Stretching point masses of a Puma-like body by k along x2 gives scaled_arm's tensor."""
    rng = np.random.default_rng(5)
    pts, w = rng.normal(size=(400, 3)) * [0.3, 0.1, 0.2], rng.uniform(0, 1, 400)
    m0, _, I0 = body(w, pts)
    p = puma560("thesis")
    k = 2.7
    m1, _, I1 = body(w * k, pts * [k, 1.0, 1.0])  # same density: mass ∝ k
    puma = p.replace(link_inertia=np.concatenate([p.link_inertia[:1], [I0], p.link_inertia[2:]]))
    arm = scaled_arm(k * reference_lengths(p)[1], inertia="stretch", puma=puma)
    assert m1 == pytest.approx(k * m0)
    np.testing.assert_allclose(arm.link_inertia[1], I1, rtol=1e-10, atol=1e-12)
    one = reference_lengths(p)[1]  # k = 1: the Puma's own links in both models
    np.testing.assert_allclose(
        scaled_arm(one, inertia="stretch").link_inertia, scaled_arm(one).link_inertia, atol=1e-15
    )


def test_dh_robot_rejects_nothing_new():
    """The checks are reported, not enforced, when a robot is made (the thesis's arm exists)."""
    r = dh_robot([0], [1.0], [0], mass=[1.0], inertia=[np.diag([0.1, 3.0, 1.0])])
    assert not r.physically_possible


# ------------------------------------------------------------ the torque change of the fix
@pytest.mark.parametrize("tree", ["peach", "citrus", "hedge"])
def test_possible_model_changes_joint_1_only(tree):
    """Same masses, centres of gravity and long-axis moments: the gravity-dominated joints 2 and
    3 move by under 1 %, joint 1 (which turns link 2 about its smaller across-axis moment, Iyy)
    is 5 ... 20 % lower."""
    c = torque_change(load_fruits(tree))
    np.testing.assert_array_equal(c.thesis, design_arm(load_fruits(tree)).max_torque_array())
    np.testing.assert_array_equal(
        c.possible, design_arm(load_fruits(tree), inertia=PHYSICAL_INERTIA).max_torque_array()
    )
    rel = c.relative
    assert np.nanmax(np.abs(rel[:, 1:])) < 0.01
    j1 = rel[:, 0][np.isfinite(rel[:, 0])]
    assert np.all((j1 < -0.05) & (j1 > -0.2))
    assert np.all(c.largest() == np.nanmax(np.abs(c.change), axis=0))


def test_no_change_at_the_pumas_own_length():
    a = reference_lengths(puma560())[1]
    fruits = {
        k: np.array(v) * a / design_arm(load_fruits("citrus")).a
        for k, v in load_fruits("citrus").as_dict().items()
    }
    c = torque_change(fruits)
    assert c.a == pytest.approx(a, rel=1e-12)
    np.testing.assert_allclose(c.possible, c.thesis, rtol=1e-12)


def test_link_margin_changes_sign_at_the_threshold():
    t = suspension_threshold()
    assert t == pytest.approx(_analytic_limits()[1], rel=1e-12)
    m = link_margins([t * 0.99, t * 1.01])
    assert m[0] > 0 > m[1]
    assert np.all(link_margins([0.2, 1.0, 3.0], inertia="stretch") > 0)
