"""jtraj / lspb / ctraj as the Toolbox computes them, and the SE(3) helpers behind ctraj.

Independent references: a direct solve of the quintic boundary-value problem, finite differences,
closed-form geometry, and Pinocchio's quaternion, log3/log6 and SE3.Interpolate.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import fruitarm as fa
from fruitarm.models.results import thesis_results, thesis_vector
from fruitarm.se3 import (
    q2r,
    r2q,
    rotx,
    roty,
    rotz,
    rt2tr,
    slerp,
    tr2delta,
    tr2diff,
    transl,
    trinterp,
)
from fruitarm.trajectory import ctraj, jtraj, lspb, matlab_range, quintic

pin = pytest.importorskip("pinocchio")

fast = settings(max_examples=60, deadline=None)
small = st.floats(-3, 3)
vec = st.integers(1, 6).flatmap(lambda n: st.tuples(*[arrays(float, n, elements=small)] * 4))
duration = st.floats(0.1, 5.0)
samples = st.integers(2, 60)
rotvec = arrays(float, 3, elements=st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 1e-3)
angle = st.floats(0, np.pi)
position = arrays(float, 3, elements=st.floats(-2, 2))


def thesis_time():
    r = thesis_results()
    return matlab_range(0, r["ch3.t.step"]["value"], r["ch3.t.end"]["value"])


def rot(v, th):
    """Rotation by th about the direction of v, from Pinocchio (independent of fruitarm.se3)."""
    return pin.exp3(th * np.asarray(v) / np.linalg.norm(v))


def pose(v, th, p):
    return rt2tr(rot(v, th), p)


# ---------------------------------------------------------------- matlab_range and the thesis time


def test_thesis_time_vector_ends_before_stop():
    r = thesis_results()
    step, end = r["ch3.t.step"]["value"], r["ch3.t.end"]["value"]
    t = thesis_time()
    assert t[0] == 0
    np.testing.assert_allclose(np.diff(t), step, rtol=1e-12)
    assert t[-1] <= end < t[-1] + step  # the motion lasts t[-1] < end seconds
    assert t[-1] < end


@pytest.mark.parametrize(
    "args, expected",
    [
        ((0, 0.1, 0.3), [0, 0.1, 0.2, 0.3]),  # naive floor(0.3/0.1) + 1 gives 3 points
        ((1, -0.25, 0), [1, 0.75, 0.5, 0.25, 0]),
        ((0, 1, -1), []),
        ((2, 1, 2), [2]),
    ],
)
def test_matlab_range_known_results(args, expected):
    np.testing.assert_allclose(matlab_range(*args), expected, rtol=0, atol=1e-15)
    assert len(matlab_range(*args)) == len(expected)


@fast
@given(st.floats(-10, 10), st.floats(1e-3, 5), st.floats(0, 50))
def test_matlab_range_covers_interval(start, step, span):
    t = matlab_range(start, step, start + span)
    assert t[0] == start and t[-1] <= start + span + 1e-9 * step
    assert t[-1] + step > start + span - 1e-9 * step  # one more step would pass stop
    np.testing.assert_allclose(np.diff(t), step, rtol=1e-9, atol=1e-12)


# ---------------------------------------------------------------- jtraj


@fast
@given(vec, duration, samples)
def test_jtraj_boundary_conditions_time_vector(v, T, N):
    q0, q1, qd0, qd1 = v
    q, qd, qdd = jtraj(q0, q1, np.linspace(0, T, N), qd0, qd1)
    assert q.shape == qd.shape == qdd.shape == (N, len(q0))
    for got, want in [
        (q[0], q0),
        (q[-1], q1),
        (qd[0], qd0),
        (qd[-1], qd1),
        (qdd[0], 0),
        (qdd[-1], 0),
    ]:
        np.testing.assert_allclose(got, want, atol=1e-10 * (1 + T**-2))


@fast
@given(vec, samples)
def test_jtraj_boundary_conditions_steps(v, M):
    q0, q1, qd0, qd1 = v  # velocities per unit normalised time
    q, qd, qdd = jtraj(q0, q1, M, qd0, qd1)
    assert q.shape == (M, len(q0))
    np.testing.assert_allclose(
        np.stack([q[0], q[-1], qd[0], qd[-1], qdd[0], qdd[-1]]),
        np.stack([q0, q1, qd0, qd1, 0 * q0, 0 * q0]),
        atol=1e-11,
    )


def quintic_reference(q0, q1, qd0, qd1, T, t):
    """Solve the 6x6 boundary-value system for p(t) = sum c_k t^k on [0, T] (real time)."""

    def rows(x):
        k = np.arange(6.0)
        p = x**k
        d = np.r_[0, k[1:] * x ** k[:-1]]
        dd = np.r_[0, 0, k[2:] * (k[2:] - 1) * x ** k[:-2]]
        return p, d, dd

    p0, d0, dd0 = rows(0.0)
    p1, d1, dd1 = rows(T)
    A = np.stack([p0, d0, dd0, p1, d1, dd1])
    b = np.stack([q0, qd0, 0 * q0, q1, qd1, 0 * q0])
    c = np.linalg.solve(A, b)  # (6, n)
    k = np.arange(6)
    P = t[:, None] ** k
    D = np.where(k > 0, k * t[:, None] ** np.maximum(k - 1, 0), 0)
    DD = np.where(k > 1, k * (k - 1) * t[:, None] ** np.maximum(k - 2, 0), 0)
    return P @ c, D @ c, DD @ c


@fast
@given(vec, duration, st.lists(st.floats(0, 1), min_size=1, max_size=20))
def test_jtraj_equals_quintic_boundary_value_solve(v, T, frac):
    q0, q1, qd0, qd1 = v
    t = np.unique(np.r_[np.asarray(frac) * T, T])  # arbitrary samples, max(t) = T
    assume(len(t) >= 2)
    got = jtraj(q0, q1, t, qd0, qd1)
    want = quintic_reference(q0, q1, qd0, qd1, T, t)
    scale = (1 + np.abs(v).max()) * (1 + T**-2)
    for g, w in zip(got, want):
        np.testing.assert_allclose(g, w, atol=1e-9 * scale)


@fast
@given(vec, duration)
def test_jtraj_derivatives_are_finite_differences(v, T):
    q0, q1, qd0, qd1 = v
    h = 1e-5 * T
    mid = np.linspace(0.05, 0.95, 7) * T
    t = np.r_[np.sort(np.r_[mid - h, mid, mid + h]), T]  # max(t) stays T
    q, qd, qdd = jtraj(q0, q1, t, qd0, qd1)
    i = 3 * np.arange(7) + 1
    fd_qd = (q[i + 1] - q[i - 1]) / (2 * h)
    fd_qdd = (qd[i + 1] - qd[i - 1]) / (2 * h)
    scale = 1 + np.abs(v).max()
    np.testing.assert_allclose(qd[i], fd_qd, atol=1e-6 * scale * (1 + 1 / T), rtol=1e-7)
    np.testing.assert_allclose(qdd[i], fd_qdd, atol=1e-6 * scale * (1 + T**-2), rtol=1e-7)


def test_jtraj_rest_to_rest_peak_velocity_at_half_time():
    T = 2.0
    t = np.linspace(0, T, 201)
    q, qd, qdd = jtraj([0.0, 1.0], [2.0, -1.0], t)
    assert np.all(np.argmax(np.abs(qd), axis=0) == 100)
    np.testing.assert_allclose(qd[100], 15 / 8 * np.array([2.0, -2.0]) / T, rtol=1e-13)
    np.testing.assert_allclose(qdd[100], 0, atol=1e-12)


def test_jtraj_thesis_motion():
    """Ch. 3/4: jtraj(qready, qreach, t) starts and stops at rest and ends at qreach at t(36)."""
    qready, qreach, t = thesis_vector("ch3.qready"), thesis_vector("ch3.fk.qreach"), thesis_time()
    q, qd, qdd = jtraj(qready, qreach, t)
    np.testing.assert_allclose(q[0], qready, atol=1e-15)
    np.testing.assert_allclose(q[-1], qreach, atol=1e-14)
    np.testing.assert_allclose(np.stack([qd[0], qd[-1], qdd[0], qdd[-1]]), 0, atol=1e-13)
    # "The angular velocities increase from zero to the middle ... then decrease" (Figure 4-1)
    moving = np.abs(qreach - qready) > 0
    speed = np.abs(qd[:, moving])
    mid = len(t) // 2
    assert np.all(np.diff(speed[:mid], axis=0) > 0) and np.all(np.diff(speed[mid:], axis=0) < 0)
    # the time vector's max is the duration: the 6x6 solve over [0, t[-1]] agrees
    np.testing.assert_allclose(
        q, quintic_reference(qready, qreach, 0 * qready, 0 * qready, t[-1], t)[0], atol=1e-12
    )


def test_quintic_scalar_and_vector_shapes():
    s, sd, sdd = quintic(0.0, 1.0, 11)
    assert s.shape == sd.shape == sdd.shape == (11,)
    S, _, _ = quintic([0.0, 0.0], [1.0, 2.0], 11)
    np.testing.assert_allclose(S, np.stack([s, 2 * s], axis=1), atol=1e-15)


# ---------------------------------------------------------------- lspb

joint_pairs = st.integers(1, 4).flatmap(
    lambda n: st.tuples(*[arrays(float, n, elements=small)] * 2)
)


@fast
@given(joint_pairs, st.one_of(samples.map(int), duration.map(lambda T: np.linspace(0, T, 41))))
def test_lspb_boundary_values(p, t):
    q0, q1 = p
    q, qd, qdd = lspb(q0, q1, t)
    np.testing.assert_allclose(
        np.stack([q[0], q[-1], qd[0], qd[-1]]), np.stack([q0, q1, 0 * q0, 0 * q0]), atol=1e-12
    )


@fast
@given(st.floats(-3, 3), st.floats(-3, 3), duration, st.floats(0.01, 1.0))
def test_lspb_peak_velocity_is_V_and_profile_is_continuous(q0, q1, T, f):
    assume(abs(q1 - q0) > 1e-3)
    t = np.linspace(0, T, 2001)  # odd count: t = T/2 is sampled
    V = (1 + f) * abs(q1 - q0) / T  # between the feasible limits
    q, qd, qdd = lspb(q0, q1, t, V)
    np.testing.assert_allclose(np.abs(qd).max(), V, rtol=1e-12)
    assert np.all(np.sign(qd[1:-1]) == np.sign(q1 - q0))
    dt, a = t[1] - t[0], np.abs(qdd).max()
    assert np.abs(np.diff(q)).max() <= V * dt * (1 + 1e-9)  # q continuous
    assert np.abs(np.diff(qd)).max() <= a * dt * (1 + 1e-9)  # qd continuous
    fd = (q[2:] - q[:-2]) / (2 * dt)  # qd = dq/dt
    np.testing.assert_allclose(qd[1:-1], fd, atol=a * dt)
    np.testing.assert_allclose(q[-1], q1, atol=1e-12)


def test_lspb_default_velocity_and_blend_time():
    q, qd, qdd = lspb(1.0, 4.0, np.linspace(0, 3.0, 301))
    np.testing.assert_allclose(qd.max(), 1.5 * 3.0 / 3.0, rtol=1e-12)  # V = 1.5 (q1 - q0) / tf
    accel = qdd > 0  # tb = tf / 3 for the default V
    np.testing.assert_allclose(np.linspace(0, 3.0, 301)[accel].max(), 1.0, atol=0.01)


def test_lspb_per_joint_with_stationary_joint():
    q, qd, qdd = lspb([0.0, 1.0, -1.0], [1.0, 1.0, 1.0], 21, V=[0.075, 0.2, 0.15])
    np.testing.assert_array_equal(q[:, 1], 1.0)
    np.testing.assert_array_equal(qd[:, 1], 0.0)
    np.testing.assert_allclose(np.abs(qd).max(axis=0), [0.075, 0, 0.15], rtol=1e-12)
    single = lspb(-1.0, 1.0, 21, V=0.15)
    np.testing.assert_allclose(q[:, 2], single[0], atol=0)


@pytest.mark.parametrize(
    "V, ok", [(0.5, False), (0.5 + 1e-9, True), (1.0, True), (1.0 + 1e-6, False), (-0.75, True)]
)
def test_lspb_feasible_velocity_limits(V, ok):
    # q1 - q0 = 1 over tf = 2 s: need 0.5 < |V| <= 1.0
    if ok:
        q, qd, _ = lspb(0.0, 1.0, np.linspace(0, 2, 101), V)
        np.testing.assert_allclose(qd.max(), abs(V), rtol=1e-9)
        np.testing.assert_allclose(q[-1], 1.0, atol=1e-12)
    else:
        with pytest.raises(ValueError, match=r"V = .* infeasible.*need 0\.5 < \|V\| <= 1"):
            lspb(0.0, 1.0, np.linspace(0, 2, 101), V)


# ---------------------------------------------------------------- ctraj and trinterp


def angle_between(Ra, Rb):
    return np.linalg.norm(pin.log3(Ra.T @ Rb))


@fast
@given(
    rotvec,
    st.floats(0, 3.0),
    position,
    rotvec,
    position,
    samples.filter(lambda n: n >= 3),
    st.sampled_from(["lspb", "linear"]),
)
def test_ctraj_straight_line_geodesic_and_exact_ends(v0, th0, p0, v1, p1, N, mode):
    T0 = pose(v0, th0, p0)
    R1 = rot(v1, 1.0) @ T0[:3, :3]
    assume(angle_between(T0[:3, :3], R1) < 3.0)
    T1 = rt2tr(R1, p1)
    T = ctraj(T0, T1, N, s=mode)
    assert T.shape == (N, 4, 4)
    np.testing.assert_array_equal(T[0], T0)
    np.testing.assert_array_equal(T[-1], T1)
    s = lspb(0.0, 1.0, N)[0] if mode == "lspb" else np.arange(N) / (N - 1)
    d = p1 - p0
    rel = T[:, :3, 3] - p0
    np.testing.assert_allclose(np.cross(rel, d), 0, atol=1e-12)  # collinear
    np.testing.assert_allclose(rel, s[:, None] * d, atol=1e-12)  # at fraction s
    w = pin.log3(T0[:3, :3].T @ T1[:3, :3])
    for Ti, si in zip(T, s):  # one axis, angle ~ s
        np.testing.assert_allclose(pin.log3(T0[:3, :3].T @ Ti[:3, :3]), si * w, atol=1e-9)
        np.testing.assert_allclose(Ti[3], [0, 0, 0, 1])


def test_ctraj_linear_has_constant_spacing():
    T0, T1 = pose([1, 2, 3], 0.3, [0.1, 0.2, 0.3]), pose([0, 1, 0], 2.0, [0.5, -0.4, 0.9])
    T = ctraj(T0, T1, 9, s="linear")
    steps = np.linalg.norm(np.diff(T[:, :3, 3], axis=0), axis=1)
    turns = [angle_between(a[:3, :3], b[:3, :3]) for a, b in zip(T[:-1], T[1:])]
    np.testing.assert_allclose(steps, steps[0], rtol=1e-12)
    np.testing.assert_allclose(turns, angle_between(T0[:3, :3], T1[:3, :3]) / 8, rtol=1e-9)
    lsp = np.linalg.norm(np.diff(ctraj(T0, T1, 9)[:, :3, 3], axis=0), axis=1)
    assert lsp[0] < steps[0] < lsp[4]  # trapezoidal: slow start, faster middle


def test_ctraj_time_vector_and_explicit_s():
    T0, T1 = np.eye(4), pose([1, 0, 1], 1.0, [1, 2, 3])
    t = np.linspace(0, 1.96, 36)
    np.testing.assert_allclose(
        ctraj(T0, T1, t), ctraj(T0, T1, 36), atol=1e-14
    )  # lspb is time-scale free
    np.testing.assert_allclose(
        ctraj(T0, T1, t**2 / 1.96, s="linear")[:, :3, 3],
        (t**2 / 1.96**2)[:, None] * [1, 2, 3],
        atol=1e-14,
    )
    s = np.array([0.0, 0.2, 0.9, 1.0, 0.5])
    np.testing.assert_array_equal(ctraj(T0, T1, s=s), trinterp(T0, T1, s))
    np.testing.assert_array_equal(ctraj(T0, T1, 5, s=s), trinterp(T0, T1, s))
    np.testing.assert_array_equal(trinterp(T0, T1, 0.2), trinterp(T0, T1, s)[1])


def test_ctraj_thesis_reach_path():
    """Ch. 3: TR01 = ctraj(fkine(qready), transl(preach), length(t)) with the pre-9 linear s."""
    T0 = fa.puma560().fkine(thesis_vector("ch3.qready"))
    T1 = transl(thesis_vector("ch3.ik.p"))
    n = len(thesis_time())
    TR = ctraj(T0, T1, n, s="linear")
    np.testing.assert_array_equal(TR[-1], T1)
    np.testing.assert_array_equal(TR[-1][:3, 3], thesis_vector("ch3.ik.p"))
    spacing = np.linalg.norm(np.diff(TR[:, :3, 3], axis=0), axis=1)
    np.testing.assert_allclose(spacing, np.linalg.norm(T1[:3, 3] - T0[:3, 3]) / (n - 1), rtol=1e-9)


@fast
@given(rotvec, angle, position, rotvec, angle, position, st.floats(0, 1))
def test_trinterp_rotation_matches_pinocchio_se3_interpolate(v0, a0, p0, v1, a1, p1, s):
    T0, T1 = pose(v0, a0, p0), pose(v1, a1, p1)
    assume(angle_between(T0[:3, :3], T1[:3, :3]) < np.pi - 1e-3)
    M = pin.SE3.Interpolate(pin.SE3(T0), pin.SE3(T1), s)  # screw motion: same rotation path
    T = trinterp(T0, T1, s)
    np.testing.assert_allclose(T[:3, :3], M.rotation, atol=1e-9)
    Tp = trinterp(T0, rt2tr(T0[:3, :3], p1), s)  # pure translation: same straight line
    Mp = pin.SE3.Interpolate(pin.SE3(T0), pin.SE3(rt2tr(T0[:3, :3], p1)), s)
    np.testing.assert_allclose(Tp, Mp.homogeneous, atol=1e-12)


# ---------------------------------------------------------------- quaternions and rotations


@fast
@given(rotvec, angle)
def test_r2q_q2r_round_trip_and_pinocchio(v, th):
    R = rot(v, th)
    q = r2q(R)
    assert q[0] >= 0
    np.testing.assert_allclose(np.linalg.norm(q), 1, atol=1e-15)
    np.testing.assert_allclose(q2r(q), R, atol=1e-14)
    x, y, z, w = pin.Quaternion(R).coeffs()
    np.testing.assert_allclose(np.abs(q @ [w, x, y, z]), 1, atol=1e-12)  # same up to sign
    np.testing.assert_allclose(q2r(q), pin.Quaternion(*q).toRotationMatrix(), atol=1e-14)


@fast
@given(arrays(float, 4, elements=st.floats(-1, 1)).filter(lambda q: np.linalg.norm(q) > 0.1))
def test_q2r_r2q_round_trip_canonical_sign(q):
    q = q / np.linalg.norm(q)
    R = q2r(q)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(R), 1, atol=1e-14)
    back = r2q(R)
    assert back[0] >= 0
    np.testing.assert_allclose(abs(back @ q), 1, atol=1e-12)  # q and -q are one rotation
    if abs(q[0]) > 1e-9:  # canonical sign w > 0
        np.testing.assert_allclose(back, q * np.sign(q[0]), atol=1e-12)


@pytest.mark.parametrize(
    "R",
    [
        rotx(np.pi),
        roty(np.pi),
        rotz(np.pi),
        rot([1, 1, 0], np.pi),
        rot([1, -2, 3], np.pi - 1e-9),
        np.eye(3),
    ],
)
def test_r2q_robust_at_half_turns(R):
    np.testing.assert_allclose(q2r(r2q(R)), R, atol=1e-14)


def test_rotations_and_quaternions_vectorised():
    th = np.linspace(-3, 3, 7)
    for f, axis in [(rotx, [1, 0, 0]), (roty, [0, 1, 0]), (rotz, [0, 0, 1])]:
        np.testing.assert_allclose(
            f(th), [pin.exp3(a * np.array(axis, float)) for a in th], atol=1e-14
        )
        Q = r2q(f(th))
        np.testing.assert_allclose(Q, [r2q(f(a)) for a in th], atol=0)
        np.testing.assert_allclose(q2r(Q), f(th), atol=1e-14)


@fast
@given(rotvec, angle, rotvec, angle, st.floats(0, 1))
def test_slerp_matches_pinocchio(v0, a0, v1, a1, s):
    q0, q1 = r2q(rot(v0, a0)), r2q(rot(v1, a1))
    q = slerp(q0, q1, s)
    ref = pin.Quaternion(*q0).slerp(s, pin.Quaternion(*q1))
    np.testing.assert_allclose(q2r(q), ref.toRotationMatrix(), atol=1e-9)
    np.testing.assert_allclose(slerp(q0, q1, 0.0), q0, atol=1e-15)
    np.testing.assert_allclose(np.abs(slerp(q0, q1, 1.0) @ q1), 1, atol=1e-12)


def test_slerp_shortest_flag():
    q0, q1 = r2q(rotz(0.0)), -r2q(rotz(2.0))  # same rotation as +q1, opposite sign
    np.testing.assert_allclose(q2r(slerp(q0, q1, 0.5)), rotz(1.0), atol=1e-14)
    np.testing.assert_allclose(
        q2r(slerp(q0, q1, 0.5, shortest=False)), rotz(1.0 - np.pi), atol=1e-14
    )
    np.testing.assert_allclose(q2r(slerp(q0, q0, [0.3, 0.7])), np.stack([np.eye(3)] * 2), atol=0)


# ---------------------------------------------------------------- differential motion


@fast
@given(rotvec, angle, position, position, st.floats(-1, 1))
def test_tr2delta_exact_cases_and_pinocchio(v, th, p, d, a):
    T0 = pose(v, th, p)
    np.testing.assert_allclose(tr2delta(T0, T0 @ transl(d)), np.r_[d, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(
        tr2delta(T0, T0 @ rt2tr(rotx(a), [0, 0, 0])), [0, 0, 0, np.sin(a), 0, 0], atol=1e-14
    )
    np.testing.assert_allclose(tr2diff(T0, transl(d) @ T0), np.r_[d, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(
        tr2diff(T0, rt2tr(rotz(a), [0, 0, 0]) @ T0)[3:], [0, 0, np.sin(a)], atol=1e-14
    )
    # small motions agree with the exact logarithms to first order
    xi = 1e-5 * np.r_[d, d[::-1]]
    T1 = T0 @ pin.exp6(xi).homogeneous
    np.testing.assert_allclose(
        tr2delta(T0, T1), pin.log6(np.linalg.inv(T0) @ T1).vector, atol=1e-9
    )
    R0, R1 = T0[:3, :3], T1[:3, :3]
    cols = 0.5 * sum(np.cross(R0[:, i], R1[:, i]) for i in range(3))  # the Toolbox's formula
    np.testing.assert_allclose(tr2diff(T0, T1)[3:], cols, atol=1e-15)
    np.testing.assert_allclose(tr2diff(T0, T1)[3:], pin.log3(R1 @ R0.T), atol=1e-9)


def test_tr2delta_vectorised():
    T0 = pose([1, 2, 3], 0.4, [0.1, 0.2, 0.3])
    T1 = ctraj(T0, pose([3, 2, 1], 1.4, [1, 0, 0]), 5, s="linear")
    np.testing.assert_allclose(tr2delta(T0, T1), [tr2delta(T0, T) for T in T1], atol=1e-15)
    np.testing.assert_allclose(tr2diff(T1, T0), [tr2diff(T, T0) for T in T1], atol=1e-15)
    np.testing.assert_allclose(tr2delta(T1[2]), tr2delta(np.eye(4), T1[2]), atol=0)


# ---------------------------------------------------------------- bad input

BAD_R = np.diag([1.0, 1.0, 1.1])
BAD_T = rt2tr(BAD_R, [0, 0, 0])
Q6 = np.zeros(6)


@pytest.mark.parametrize(
    "call, match",
    [
        (
            lambda: jtraj(np.zeros((2, 2)), np.zeros((2, 2)), 5),
            r"q0 must be a scalar or a vector \(n,\)",
        ),
        (lambda: jtraj(0.0, 1.0, 5), "q0 and q1 must be vectors"),
        (lambda: jtraj(Q6, np.zeros(5), 5), "q0 and q1 must be vectors"),
        (lambda: jtraj(Q6, np.r_[Q6[:5], np.nan], 5), "q1 must be finite"),
        (lambda: jtraj(Q6, Q6, 5, qd0=np.zeros(3)), r"qd0 must have shape \(6,\)"),
        (lambda: jtraj(Q6, Q6, 5, qd1=np.r_[Q6[:5], np.inf]), "qd1 must be finite"),
        (lambda: jtraj(Q6, Q6, 1), "integer >= 2, got 1"),
        (lambda: jtraj(Q6, Q6, 2.5), "integer >= 2, got 2.5"),
        (lambda: jtraj(Q6, Q6, True), "number of steps or a time vector"),
        (lambda: jtraj(Q6, Q6, [1.0]), "at least 2 samples, got 1"),
        (lambda: jtraj(Q6, Q6, [0, 1, 1]), r"strictly increasing: t\[1\] = 1.0 s, t\[2\] = 1.0 s"),
        (lambda: jtraj(Q6, Q6, [0, 2, 1]), "strictly increasing"),
        (lambda: jtraj(Q6, Q6, [-1, 0, 1]), "starts at -1.0 s"),
        (lambda: jtraj(Q6, Q6, [0, np.inf]), "t must be finite"),
        (lambda: jtraj(Q6, Q6, np.zeros((2, 2))), r"got shape \(2, 2\)"),
        (lambda: lspb(0, 1, 11, V=0.01), "infeasible"),
        (lambda: lspb([0, 0], [1, 1, 1], 11), "shapes do not match"),
        (lambda: ctraj(np.eye(3), np.eye(4), 5), r"must have shape \(4, 4\)"),
        (lambda: ctraj(BAD_T, np.eye(4), 5), "rotation of T0 is not orthonormal.*exceeds 1e-06"),
        (lambda: ctraj(np.eye(4), np.diag([1, 1, 1, 2.0]), 5), r"T1 must have bottom row"),
        (lambda: ctraj(np.eye(4), np.eye(4), 5, s="cubic"), "s must be 'lspb', 'linear'"),
        (lambda: ctraj(np.eye(4), np.eye(4), s=[0, 1.5]), r"s must lie in \[0, 1\].*got 1.5"),
        (lambda: ctraj(np.eye(4), np.eye(4), 3, s=[0, 1]), "t gives 3 samples but s has 2"),
        (lambda: ctraj(np.eye(4), np.eye(4)), "t .* is needed"),
        (lambda: r2q(BAD_R), "R is not orthonormal"),
        (lambda: r2q(np.diag([1.0, 1.0, -1.0])), "reflection"),
        (lambda: q2r([1.0, 0.1, 0, 0]), "q must be a unit quaternion"),
        (lambda: slerp(np.zeros((2, 4)), [1, 0, 0, 0], 0.5), r"must have shape \(4,\)"),
        (lambda: slerp([1, 0, 0, 0], [-1, 0, 0, 0], 0.5, shortest=False), "full turn"),
        (lambda: trinterp(np.eye(4), np.eye(4), -0.1), r"s must lie in \[0, 1\]"),
        (lambda: matlab_range(0, 0, 1), "step must be non-zero"),
        (lambda: matlab_range(0, np.nan, 1), "step must be a finite real number"),
        (lambda: transl([1, 2]), r"p must have shape \(3,\)"),
        (lambda: transl(1, 2), "all three of x, y, z"),
        (lambda: tr2delta(np.stack([np.eye(4)] * 2), np.stack([np.eye(4)] * 3)), "2 and 3 poses"),
    ],
)
def test_bad_input_raises_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_jtraj_end_samples_are_exact_boundary_values():
    """No 1e-16 residue at the stop (it would switch the Toolbox's Coulomb friction on at rest)."""
    from fruitarm import QREADY
    from fruitarm.models.results import thesis_vector

    t = matlab_range(0, 0.056, 2)
    q1 = thesis_vector("ch3.fk.qreach")
    q, qd, qdd = jtraj(QREADY, q1, t)
    assert q[-1].tolist() == q1.tolist()
    assert qd[-1].tolist() == [0.0] * 6 and qdd[-1].tolist() == [0.0] * 6
    assert qd[0].tolist() == [0.0] * 6
    v1 = np.linspace(-1, 1, 6)
    _, qd, _ = jtraj(QREADY, q1, t, qd1=v1)
    assert qd[-1].tolist() == v1.tolist()
