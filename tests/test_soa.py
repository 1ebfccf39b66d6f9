"""The batch kernels across the vector lanes (fruitarm.kernels._soa): the same numbers as the
scalar kernels (1e-14) and Pinocchio for random robots of 1 ... 16 joints, prismatic joints,
bases, tools and both friction models; blocks and the scalar rest in one call; robots of more
than NMAX joints (the scalar code, bit for bit); the vectorised sin/cos; the errors of a bad
sample inside a block."""

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm as fa
from fruitarm import kernels
from fruitarm.kernels import layout as lay
from fruitarm.pinocchio import pin_batch, to_pinocchio
from test_kernels import random_robot

soa, dyn, mass = kernels.soa, kernels.dyn, kernels.mass
B = soa.B


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b))))) if b.size else 0.0


def _with_friction(robot, rng, model):
    n = robot.n
    return robot.replace(
        B=rng.uniform(0, 1e-3, n), Tc=np.c_[rng.uniform(0, 0.5, n), -rng.uniform(0, 0.5, n)]
    ).replace(friction_model=model)


def _states(rng, N, n):
    q, qd, qdd = rng.uniform(-2, 2, (3, N, n))
    qd[::5, 0] = 0.0  # Coulomb friction's zero-velocity case inside blocks too
    return q, qd, qdd


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(1, soa.NMAX),
    seed=st.integers(0, 2**32 - 1),
    N=st.integers(1, 3 * B + 5),
    model=st.sampled_from(["rtb8", "rtb9"]),
)
def test_blocks_equal_the_scalar_kernels(n, seed, N, model):
    rng = np.random.default_rng(seed)
    robot = _with_friction(random_robot(n, seed), rng, model)
    P, _, g = kernels.params(robot)
    q, qd, qdd = _states(rng, N, n)
    a, b = np.empty((N, n)), np.empty((N, n))
    for motor in (False, True):
        assert soa.rne(P, P, P, P, 0, q, qd, qdd, g, motor, a) == 0
        assert dyn.rne(P, q, qd, qdd, g, motor, b) == 0
        assert _rel(a, b) <= 1e-14
        tail = N - N % B  # the samples after the last whole block: the scalar code itself
        np.testing.assert_array_equal(a[tail:], b[tail:])
    assert soa.gravload(P, P, P, P, 0, q, g, a) == 0 and dyn.gravload(P, q, g, b) == 0
    assert _rel(a, b) <= 1e-14
    Ma, Mb = np.empty((N, n, n)), np.empty((N, n, n))
    assert soa.inertia(P, P, P, P, 0, q, Ma) == 0 and mass.inertia(P, q, Mb) == 0
    assert _rel(Ma, Mb) <= 1e-14
    np.testing.assert_array_equal(Ma, Ma.transpose(0, 2, 1))
    assert soa.accel(P, P, P, P, 0, q, qd, qdd, g, a) == 0 and mass.accel(P, q, qd, qdd, g, b) == 0
    # M^-1 amplifies the sin/cos's last bit by M's condition number (up to ~1e3 here)
    assert _rel(a, b) <= 1e-14 * np.linalg.cond(Mb).max()


@pytest.mark.parametrize("n", [soa.NMAX + 1, soa.NMAX + 3])
def test_robots_of_more_than_nmax_joints_run_the_scalar_code(n):
    """Past NMAX joints the lanes' stack scratch would grow past ~0.1 MB: every sample, blocks
    included, is the scalar kernel's, bit for bit, for one robot and for a batch of robots."""
    rng = np.random.default_rng(n)
    robot = _with_friction(random_robot(n, n), rng, "rtb9")
    P, _, g = kernels.params(robot)
    N = 2 * B + 3
    q, qd, qdd = _states(rng, N, n)
    a, b = np.empty((N, n)), np.empty((N, n))
    X = np.repeat(P[None], N, axis=0)  # a batch over robots, every robot the same
    V, L, M = (
        kernels.layout.lanes(X[:, :, list(c)], B) for c in (lay.BODY, lay.LENGTHS, lay.MOTOR)
    )
    # L, W: the lengths and the armature and friction, own or shared
    for VV, LL, W in ((P, P, P), (V, L, M), (V, P, P), (V, L, P), (V, P, M)):
        assert soa.rne(P, VV, LL, W, 0, q, qd, qdd, g, True, a) == 0
        assert dyn.rne(P, q, qd, qdd, g, True, b) == 0
        np.testing.assert_array_equal(a, b)
        assert soa.gravload(P, VV, LL, W, 0, q, g, a) == 0 and dyn.gravload(P, q, g, b) == 0
        np.testing.assert_array_equal(a, b)
        Ma, Mb = np.empty((N, n, n)), np.empty((N, n, n))
        assert soa.inertia(P, VV, LL, W, 0, q, Ma) == 0 and mass.inertia(P, q, Mb) == 0
        np.testing.assert_array_equal(Ma, Mb)
        assert soa.accel(P, VV, LL, W, 0, q, qd, qdd, g, a) == 0
        assert mass.accel(P, q, qd, qdd, g, b) == 0
        np.testing.assert_array_equal(a, b)


@settings(max_examples=10, deadline=None)
@given(n=st.integers(1, 12), seed=st.integers(0, 2**32 - 1))
def test_blocks_agree_with_pinocchio(n, seed):
    robot = random_robot(n, seed)
    model = to_pinocchio(robot)
    rng = np.random.default_rng(seed + 1)
    N = 2 * B + 3
    q, qd, qdd = rng.uniform(-1, 1, (3, N, n))
    assert _rel(robot.rne(q, qd, qdd), pin_batch(pin.rnea, model, q, qd, qdd)) < 1e-9
    assert _rel(robot.gravload(q), pin_batch(pin.computeGeneralizedGravity, model, q)) < 1e-9
    M = pin_batch(pin.crba, model, q)
    assert _rel(robot.inertia(q), np.triu(M) + np.triu(M, 1).transpose(0, 2, 1)) < 1e-9
    assert _rel(robot.accel(q, qd, qdd), pin_batch(pin.aba, model, q, qd, qdd)) < 1e-7


@settings(max_examples=50, deadline=None)
@given(
    st.lists(
        st.floats(-2e5, 2e5, allow_nan=False) | st.sampled_from([0.0, -0.0, math.pi / 2]),
        min_size=1,
        max_size=40,
    )
)
def test_vector_sincos_is_the_c_library_to_an_ulp(xs):
    x = np.array(xs)
    s, c = np.empty_like(x), np.empty_like(x)
    soa.sincos(x, s, c)  # the vectorised loop, before the caller's redo of |x| > BIG
    small = np.abs(x) <= soa.BIG
    np.testing.assert_allclose(s[small], np.sin(x[small]), rtol=0, atol=2.3e-16)
    np.testing.assert_allclose(c[small], np.cos(x[small]), rtol=0, atol=2.3e-16)
    assert soa.sincos(x, s, c) == int(np.sum(~small))


def test_sincos_at_multiples_of_half_pi_and_large_angles():
    k = np.arange(-5000, 5001)
    x = np.concatenate([k * (np.pi / 2), k * (np.pi / 2) + 1e-9, np.linspace(-7, 7, 2001)])
    s, c = np.empty_like(x), np.empty_like(x)
    assert soa.sincos(x, s, c) == 0
    assert np.max(np.abs(s - np.sin(x))) <= 2.3e-16 and np.max(np.abs(c - np.cos(x))) <= 2.3e-16
    robot = fa.puma560()  # angles beyond BIG: the C library's sin/cos, lane by lane
    q = np.random.default_rng(3).uniform(-2, 2, (B, 6))
    q[5, 2] = 3e7
    assert _rel(robot.gravload(q), np.array([robot.gravload(r) for r in q])) <= 1e-14


def test_bad_sample_inside_a_block_is_named():
    robot = fa.puma560()
    q = np.zeros((3 * B, 6))
    q[B + 2, 4] = np.inf
    with pytest.raises(ValueError, match=rf"q must be finite, got inf at index \({B + 2}, 4\)"):
        robot.rne(q, np.zeros(6), np.zeros(6))
    qd = np.zeros((2 * B, 6))
    qd[B + 1] = 1e200
    with pytest.raises(ValueError, match=r"overflowed .* at sample 17: input qd\[0\] = 1e\+200"):
        robot.rne(np.zeros((2 * B, 6)), qd, np.zeros(6))


def test_singular_mass_matrix_inside_a_block_names_the_sample():
    robot = random_robot(3, 11, joint="RRR").replace(
        mass=[1.0, 2.0, 0.0],
        link_inertia=np.zeros((3, 3, 3)) + np.stack([np.eye(3), np.eye(3), np.zeros((3, 3))]),
        Jm=np.zeros(3),
    )
    with pytest.raises(ValueError, match="singular at sample 0: joint 3 moves no mass"):
        robot.accel(np.zeros((2 * B, 3)), np.zeros(3), np.zeros(3))


def test_the_table_holds_the_inertias_upper_triangle_so_lanes_and_scalar_code_agree():
    """A Robot accepts an inertia symmetric to 1e-9; the dynamics read its upper triangle. The
    table mirrors it, so the lanes (six entries read) and the scalar kernels (nine) agree bit
    for bit on the samples the scalar code runs, and to 1e-14 on the blocks."""
    robot = random_robot(4, 7)
    I = robot.link_inertia.copy()
    I[:, 1, 0] += 1e-10 * np.abs(I).max()
    skewed = robot.replace(link_inertia=I)
    P = kernels.params(skewed)[0]
    J = P[:, kernels.layout.INER : kernels.layout.INER + 9].reshape(-1, 3, 3)
    np.testing.assert_array_equal(J, J.transpose(0, 2, 1))
    np.testing.assert_array_equal(np.triu(J), np.triu(I))
    rng = np.random.default_rng(3)
    N = 2 * B + 5
    q, qd, qdd = _states(rng, N, 4)
    g = kernels.params(skewed)[2]
    a, b = np.empty((N, 4)), np.empty((N, 4))
    assert soa.rne(P, P, P, P, 0, q, qd, qdd, g, True, a) == 0
    assert dyn.rne(P, q, qd, qdd, g, True, b) == 0
    assert _rel(a, b) <= 1e-14
    np.testing.assert_array_equal(a[2 * B :], b[2 * B :])


def _covered(pieces):
    """The lines that prefetch pieces ``(lo, hi)`` cover, in the order they cover them."""
    return [line for lo, hi in pieces for line in range(lo, hi)]


@settings(max_examples=50, deadline=None)
@given(top=st.integers(0, 200), k=st.integers(1, 8), cap=st.integers(0, 300))
def test_prefetch_pieces_cover_a_joints_lines_once_in_order(top, k, cap):
    from fruitarm.kernels import _lanes

    got = [_lanes.span((i, k, cap), top) for i in range(k)]
    assert _covered(got) == list(range(min(cap, top)))


def test_the_passes_of_each_kernel_prefetch_every_line_they_read():
    """rne's two passes and accel's three prefetch all the lines of a joint's body columns (20,
    or 14 in a table without the products of inertia), gravload's two the lines of the mass and
    centre of mass (the first four columns)."""
    from fruitarm.kernels import _lanes

    for K in (len(lay.BODY), lay.DIAGONAL):
        top = K * B // _lanes.LINE
        for pieces in (_lanes.HALVES, _lanes.THIRDS):
            assert _covered([_lanes.span(p, top) for p in pieces]) == list(range(top))
        gravity = [_lanes.span(p, top) for p in _lanes.GRAVITY_HALVES]
        assert _covered(gravity) == list(range(4 * B // _lanes.LINE))
    assert _lanes.span(_lanes.NONE, 20) == (0, 0) and _lanes.span(_lanes.ALL, 20) == (0, 20)
    assert lay.BODY[:4] == (lay.MASS, lay.COM, lay.COM + 1, lay.COM + 2)
    assert lay.BODY[lay.DIAGONAL :] == (lay.INER + 1, lay.INER + 2, lay.INER + 5)


def test_a_lane_table_that_is_not_c_contiguous_is_refused_when_compiling():
    """The lane reads and the prefetch work a table's addresses out from its shape alone, so a
    kernel is not compiled for a lane table of any other layout."""
    from numba.core.errors import TypingError

    robot = fa.puma560()
    P, _, g = kernels.params(robot)
    N = 2 * B
    V = np.asfortranarray(lay.lanes(np.repeat(P[None][:, :, list(lay.BODY)], N, axis=0), B))
    q = np.zeros((N, 6))
    with pytest.raises(TypingError, match="a lane table must be C-contiguous"):
        kernels.soa.rne(P, V, P, P, 0, q, q, q, g, True, np.empty((N, 6)))
