"""Input hardening (issue 12): rigid base and tool, real-number joint and pose arrays, one pose
validator (:func:`fruitarm.checks.homogeneous`) used by the model, se3 and the inverse
kinematics."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fruitarm import QREADY, dh_robot, ikine, ikine_all, puma560
from fruitarm.checks import ORTHO_TOL, NotRealError, homogeneous, joints, poses, reals, rotations
from fruitarm.dynamics import gravload, inertia, rne
from fruitarm.ik import within_limits
from fruitarm.kinematics import fkine, fkine_all, jacob0
from fruitarm.se3 import r2q, rotx, rt2tr, transl, trinterp
from fruitarm.trajectory import ctraj, jtraj

PUMA = puma560()
Q6 = np.array([0.1, -0.4, 0.6, 0.2, 0.5, -0.3])

SHEAR = np.eye(4)
SHEAR[0, 1] = 0.2
NON_RIGID = {
    "scale": (
        np.diag([2.0, 2.0, 2.0, 1.0]),
        r"not orthonormal .*max \|R\^T R - I\| = 3 exceeds 1e-06",
    ),
    "shear": (SHEAR, r"not orthonormal .*= 0\.2 exceeds 1e-06"),
    "reflection": (np.diag([1.0, 1.0, -1.0, 1.0]), r"reflection.*det R = -1, must be \+1"),
    "last row scale": (
        np.diag([1.0, 1.0, 1.0, 2.0]),
        r"bottom row \[0 0 0 1\].*\[0\.0, 0\.0, 0\.0, 2\.0\]"
        r".*deviation 1 exceeds 1e-06",
    ),
    "projective row": (
        np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0.1, 0, 0, 1]]),
        r"bottom row .*deviation 0\.1 exceeds 1e-06",
    ),
}


# ------------------------------------------------------------------------- rigid base and tool
@pytest.mark.parametrize("field", ["base", "tool"])
@pytest.mark.parametrize("kind", NON_RIGID)
def test_robot_rejects_a_non_rigid_base_or_tool(field, kind):
    T, match = NON_RIGID[kind]
    with pytest.raises(ValueError, match=match) as err:
        PUMA.replace(**{field: T})
    assert str(err.value).startswith((f"rotation of {field} ", f"{field} "))  # names the field
    with pytest.raises(ValueError, match=match):
        dh_robot(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], **{field: T})


def test_scaled_base_no_longer_doubles_gravity():
    """The issue's example: a base of diag(2, 2, 2, 1) used to scale the gravity torques."""
    with pytest.raises(ValueError, match="rotation of base is not orthonormal"):
        PUMA.replace(base=np.diag([2.0, 2.0, 2.0, 1.0]))
    turned = PUMA.replace(base=rt2tr(rotx(0.0), [0.3, 0.0, 0.0]))  # a shift changes nothing
    np.testing.assert_allclose(gravload(turned, Q6), gravload(PUMA, Q6), atol=1e-12)


def test_nearly_rigid_base_within_the_tolerance_is_accepted():
    T = np.eye(4)
    T[0, 0] = 1.0 + 0.4 * ORTHO_TOL
    assert PUMA.replace(base=T).base[0, 0] == T[0, 0]
    T[0, 0] = 1.0 + 2.0 * ORTHO_TOL
    with pytest.raises(ValueError, match="base"):
        PUMA.replace(base=T)


unit = st.floats(-1.0, 1.0, allow_nan=False)
quaternion = st.tuples(unit, unit, unit, unit).filter(lambda q: np.linalg.norm(q) > 0.1)
point = st.tuples(*[st.floats(-10.0, 10.0, allow_nan=False)] * 3)


def rigid(q, p) -> np.ndarray:
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    return rt2tr(R, p)


@settings(max_examples=200, deadline=None)
@given(q=quaternion, p=point, q2=quaternion, p2=point)
def test_any_rigid_transform_is_accepted(q, p, q2, p2):
    T, T2 = rigid(q, p), rigid(q2, p2)
    r = PUMA.replace(base=T, tool=T2)
    np.testing.assert_array_equal(r.base, T)
    assert homogeneous(T, "T")[0].shape == (1, 4, 4)
    assert homogeneous(np.stack([T, T2]), "T")[0].shape == (2, 4, 4)
    assert rotations(T[:3, :3])[1]
    Tq = fkine(r, Q6)
    assert np.allclose(fkine(r, ikine_all(r, Tq)), Tq, atol=1e-8)  # base and tool undone


def test_pose_validator_is_the_one_used_everywhere():
    import fruitarm.ikine_analytic as ia
    import fruitarm.se3 as se3

    assert se3.homogeneous is homogeneous and se3.rotations is rotations
    assert not hasattr(ia, "check_rotations")
    bad = np.diag([1.0, 1.0, -1.0, 1.0])
    for call in (
        lambda: ikine_all(PUMA, bad),
        lambda: ikine(PUMA, bad),
        lambda: trinterp(np.eye(4), bad, 0.5),
        lambda: ctraj(bad, np.eye(4), 3),
        lambda: PUMA.replace(tool=bad),
    ):
        with pytest.raises(ValueError, match=r"reflection, not a rotation .*det R = -1"):
            call()


def test_batch_pose_errors_name_the_sample():
    T = np.stack([np.eye(4), np.eye(4), np.diag([1.0, 3.0, 1.0, 1.0])])
    with pytest.raises(ValueError, match=r"rotation of T\[2\] is not orthonormal \(T\[2\] is not"):
        ikine_all(PUMA, T)
    with pytest.raises(ValueError, match=r"^R\[1\] is a reflection"):
        r2q(np.stack([np.eye(3), -np.eye(3)]))


# ------------------------------------------------------------------ real numbers in q and T
NOT_REAL = {
    "complex": (Q6 + 1e-3j, "complex numbers"),
    "strings": ([str(v) for v in Q6], r"strings .*convert them with float\(\) first"),
    "bytes": (np.array([str(v).encode() for v in Q6]), "bytes"),
    "objects": ([None] * 6, "Python objects"),
    "object array": (np.array(list(Q6), dtype=object), "Python objects"),
    "bools": (np.ones(6, dtype=bool), "booleans"),
    "ragged": ([[0.1] * 6, [0.2] * 5], "cannot read as one"),
}
CALLS = {
    "fkine": (lambda q: fkine(PUMA, q), "q"),
    "fkine_all": (lambda q: fkine_all(PUMA, q), "q"),
    "jacob0": (lambda q: jacob0(PUMA, q), "q"),
    "rne q": (lambda q: rne(PUMA, q, np.zeros(6), np.zeros(6)), "q"),
    "rne qd": (lambda q: rne(PUMA, Q6, q, np.zeros(6)), "qd"),
    "rne qdd": (lambda q: rne(PUMA, Q6, np.zeros(6), q), "qdd"),
    "gravload": (lambda q: gravload(PUMA, q), "q"),
    "inertia": (lambda q: inertia(PUMA, q), "q"),
    "ikine q0": (lambda q: ikine(PUMA, fkine(PUMA, QREADY), q0=q), "q0"),
    "within_limits": (lambda q: within_limits(PUMA, q), "q"),
    "method": (lambda q: PUMA.fkine(q), "q"),
}


@pytest.mark.parametrize("kind", NOT_REAL)
@pytest.mark.parametrize("call", CALLS)
def test_joint_arrays_must_be_real_numbers(call, kind):
    x, what = NOT_REAL[kind]
    fn, name = CALLS[call]
    if kind == "ragged":
        x = [list(Q6), list(Q6[:5])]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning on the way
        with pytest.raises(NotRealError, match=rf"^{name} must .*{what}"):
            fn(x)


@pytest.mark.parametrize("kind", ["complex", "strings", "objects"])
def test_poses_must_be_real_numbers(kind):
    T = {
        "complex": np.eye(4) + 0j,
        "strings": np.eye(4).astype(str),
        "objects": np.eye(4).astype(object),
    }[kind]
    for fn, name in (
        (lambda: ikine_all(PUMA, T), "T"),
        (lambda: ikine(PUMA, T), "T"),
        (lambda: ctraj(T, np.eye(4), 3), "T0"),
        (lambda: PUMA.replace(tool=T), "tool"),
        (lambda: trinterp(np.eye(4), T, 0.5), "T1"),
    ):
        with pytest.raises(NotRealError, match=rf"^{name} must hold real numbers"):
            fn()


def test_not_real_error_is_a_type_and_a_value_error():
    assert issubclass(NotRealError, TypeError) and issubclass(NotRealError, ValueError)
    with pytest.raises(ValueError):
        joints([1j] * 6, 6)


def test_real_inputs_of_every_numeric_type_are_accepted():
    for q in (
        np.zeros(6, dtype=int),
        np.zeros(6, dtype=np.float32),
        [0] * 6,
        Q6.tolist(),
        np.zeros(6, dtype=">f8"),
        np.asfortranarray(np.zeros((3, 6))),
        np.zeros((10, 12))[:, ::2],
    ):
        a, _ = joints(q, 6)
        assert a.dtype == np.float64
        assert np.allclose(fkine(PUMA, q), fkine(PUMA, np.asarray(q, dtype=float)))
    assert poses(np.eye(4, dtype=int))[0].dtype == np.float64
    assert reals(3, "t").shape == ()


def test_non_finite_entries_are_named_after_the_fast_check():
    q = Q6.copy()
    q[4] = np.nan
    with pytest.raises(ValueError, match=r"qd must be finite, got nan at index \(4,\)"):
        rne(PUMA, Q6, q, np.zeros(6))
    big = np.full(6, 1e200)  # squares overflow, entries finite
    with np.errstate(over="ignore"):  # (numpy notes the overflow)
        assert joints(big, 6)[0].shape == (1, 6)
    T = np.stack([np.eye(4), np.eye(4)])
    T[1, 0, 3] = np.inf
    with pytest.raises(ValueError, match=r"T must be finite, got inf at index \(1, 0, 3\)"):
        poses(T)


def test_transl_and_rotations_reject_complex():
    with pytest.raises(NotRealError, match="^theta must hold real numbers"):
        rotx(1j)
    with pytest.raises(NotRealError, match="^p must hold real numbers"):
        transl([1j, 0, 0])


# -------------------------------------------- trajectory inputs: q0, q1 and t
@pytest.mark.parametrize(
    "args", [(Q6 + 1e-3j, Q6, 5), (Q6, Q6, "5"), (Q6, Q6, ["0", "1"]), (Q6.astype(object), Q6, 5)]
)
def test_jtraj_rejects_non_real_input(args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(NotRealError):
            jtraj(*args)


@pytest.mark.parametrize("t", ["2", ["0", "1"], 1 + 1j, np.array([0.0, 1.0], dtype=object)])
def test_fdyn_times_must_be_real_numbers(t):
    with pytest.raises(NotRealError, match="t must"):
        puma560().nofriction().fdyn(t, QREADY, np.zeros(6))
