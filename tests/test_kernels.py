"""The compiled kernels: any robot of 1 ... 12 joints against Pinocchio, one sample equals that
sample inside a batch, empty batches, and the errors for bad input."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm as fa
from fruitarm import dynamics as dy
from fruitarm import kernels
from fruitarm import kinematics as kin
from fruitarm.pinocchio import fkine_pin, pin_batch, to_pinocchio

PUMA = fa.puma560()


def _transform(rng, scale=0.3):
    T = np.eye(4)
    T[:3, :3] = pin.rpy.rpyToMatrix(*rng.uniform(-np.pi, np.pi, 3))
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def random_robot(n: int, seed: int, joint: str | None = None):
    """A robot of n joints with every D-H feature drawn at random (frictionless, with motors)."""
    rng = np.random.default_rng(seed)
    joint = joint or "".join(rng.choice(["R", "P"], n, p=[0.7, 0.3]))
    inertia = []
    for _ in range(n):
        R = pin.rpy.rpyToMatrix(*rng.uniform(-np.pi, np.pi, 3))
        inertia.append(R @ np.diag(rng.uniform(0.05, 0.1, 3)) @ R.T)
    return fa.dh_robot(
        alpha=rng.uniform(-np.pi, np.pi, n),
        a=rng.uniform(-0.5, 0.5, n),
        d=rng.uniform(-0.5, 0.5, n),
        offset=rng.uniform(-1, 1, n),
        joint=joint,
        theta=rng.uniform(-np.pi, np.pi, n),
        mass=rng.uniform(0.5, 5, n),
        com=rng.uniform(-0.2, 0.2, (n, 3)),
        inertia=np.array(inertia),
        Jm=rng.uniform(0, 1e-3, n),
        G=rng.uniform(-50, 50, n),
        base=_transform(rng),
        tool=_transform(rng),
        name=f"random {joint}",
    )


def _close(ours, ref, rtol=1e-9):
    scale = max(1.0, float(np.max(np.abs(ref)))) if np.size(ref) else 1.0
    np.testing.assert_allclose(ours, ref, atol=rtol * scale, rtol=0)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 12), seed=st.integers(0, 2**32 - 1))
def test_any_robot_agrees_with_pinocchio(n, seed):
    robot = random_robot(n, seed)
    model, rigid = to_pinocchio(robot), to_pinocchio(robot, armature=False)
    rng = np.random.default_rng(seed + 1)
    q, qd, qdd = rng.uniform(-1, 1, (3, 5, n))
    _close(robot.nomotor().rne(q, qd, qdd), pin_batch(pin.rnea, rigid, q, qd, qdd))
    _close(robot.rne(q, qd, qdd), pin_batch(pin.rnea, model, q, qd, qdd))
    _close(robot.gravload(q), pin_batch(pin.computeGeneralizedGravity, model, q))
    M = pin_batch(pin.crba, model, q)
    _close(robot.inertia(q), np.triu(M) + np.triu(M, 1).transpose(0, 2, 1))
    _close(robot.accel(q, qd, qdd), pin_batch(pin.aba, model, q, qd, qdd), rtol=1e-7)
    nle = pin_batch(pin.nonLinearEffects, model, q, qd) - pin_batch(
        pin.computeGeneralizedGravity, model, q
    )
    _close(np.einsum("nij,nj->ni", robot.coriolis(q, qd), qd), nle)
    _close(robot.fkine(q), fkine_pin(model, q))
    data, fid = model.createData(), model.getFrameId("tool")
    J = np.array(
        [pin.computeFrameJacobian(model, data, qi, fid, pin.LOCAL_WORLD_ALIGNED) for qi in q]
    )
    _close(robot.jacob0(q), J.reshape(5, 6, n))
    F = robot.fkine_all(q)
    assert F.shape == (5, n + 1, 4, 4)
    np.testing.assert_array_equal(F[:, 0], np.broadcast_to(robot.base, (5, 4, 4)))
    _close(F[:, -1], robot.fkine(q), rtol=1e-15)


def _all_functions(robot):
    return {
        "rne": lambda q, qd: dy.rne(robot, q, qd, 0.5 * qd),
        "gravload": lambda q, qd: dy.gravload(robot, q),
        "inertia": lambda q, qd: dy.inertia(robot, q),
        "coriolis": lambda q, qd: dy.coriolis(robot, q, qd),
        "velocity_torques": lambda q, qd: dy.velocity_torques(robot, q, qd),
        "accel": lambda q, qd: dy.accel(robot, q, qd, 3 * qd),
        "friction": lambda q, qd: dy.friction(robot, qd),
        "fkine": lambda q, qd: kin.fkine(robot, q),
        "fkine_all": lambda q, qd: kin.fkine_all(robot, q),
        "jacob0": lambda q, qd: kin.jacob0(robot, q),
    }


@pytest.mark.parametrize("name", list(_all_functions(PUMA)))
@pytest.mark.parametrize("N", [7, kernels.PARALLEL_MIN + 5])
def test_one_sample_equals_that_sample_in_a_batch(name, N):
    """Bit for bit where a batch runs the scalar code (fewer samples than a block of the vector
    kernels, and every batch of the others), else to 1e-14: a block's sin/cos may differ from the
    C library's in the last bit (fruitarm.kernels._soa)."""
    f = _all_functions(PUMA)[name]
    rng = np.random.default_rng(7)
    q, qd = rng.uniform(-2, 2, (2, N, 6))
    batch = f(q, qd)
    vector = name in ("rne", "gravload", "inertia", "velocity_torques", "accel")
    for i in (0, 3, N - 1):
        if N < kernels.soa.B or not vector:
            np.testing.assert_array_equal(f(q[i], qd[i]), batch[i])
        else:
            one = f(q[i], qd[i])
            np.testing.assert_allclose(batch[i], one, rtol=0, atol=1e-14 * np.abs(one).max())


@pytest.mark.parametrize("name", list(_all_functions(PUMA)))
def test_empty_batch_gives_an_empty_result(name):
    f = _all_functions(PUMA)[name]
    out = f(np.zeros((0, 6)), np.zeros((0, 6)))
    assert out.shape == (0,) + f(np.zeros((1, 6)), np.zeros((1, 6))).shape[1:]


@pytest.mark.parametrize("name", list(_all_functions(PUMA)))
def test_nan_and_inf_name_the_argument_and_sample(name):
    f = _all_functions(PUMA)[name]
    q, qd = np.zeros((4, 6)), np.zeros((4, 6))
    arg = "qd" if name == "friction" else "q"
    bad = (q, qd.copy()) if arg == "qd" else (q.copy(), qd)
    bad[1 if arg == "qd" else 0][2, 3] = np.nan
    with pytest.raises(ValueError, match=rf"{arg} must be finite, got nan at index \(2, 3\)"):
        f(*bad)


def test_shapes_and_dtypes_are_checked_before_the_kernel():
    with pytest.raises(ValueError, match=r"q must have shape \(6,\) or \(N, 6\), got \(5,\)"):
        PUMA.rne(np.zeros(5), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="qdd has 2 samples, expected 1 or 3"):
        PUMA.rne(np.zeros((3, 6)), np.zeros(6), np.zeros((2, 6)))
    with pytest.raises(ValueError):
        PUMA.fkine(["a"] * 6)
    # other dtypes and layouts are converted, not rejected
    q = np.arange(12, dtype=np.float32).reshape(2, 6)[:, ::-1]
    np.testing.assert_array_equal(PUMA.gravload(q), PUMA.gravload(np.array(q, dtype=float)))
    np.testing.assert_array_equal(PUMA.gravload([0, 1, 2, 3, 4, 5]), PUMA.gravload(np.arange(6.0)))


def test_read_only_input_is_accepted():
    q = np.array(fa.QREADY)
    q.setflags(write=False)
    np.testing.assert_array_equal(PUMA.gravload(q), PUMA.gravload(q.copy()))


@pytest.mark.parametrize("fun", ["rne", "accel"])
def test_overflow_is_an_error_naming_the_input(fun):
    q, qd = np.zeros(6), np.full(6, 1e200)
    call = {
        "rne": lambda: PUMA.rne(q, qd, np.zeros(6)),
        "accel": lambda: PUMA.accel(q, qd, np.zeros(6)),
        "coriolis": lambda: PUMA.coriolis(q, qd),
    }[fun]
    with pytest.raises(ValueError, match=r"overflowed .* input qd\[0\] = 1e\+200 is too large"):
        call()


def test_massless_robot_accel_names_the_joint():
    robot = random_robot(3, 11, joint="RRR").replace(
        mass=[1.0, 2.0, 0.0],
        link_inertia=np.zeros((3, 3, 3)) + np.stack([np.eye(3), np.eye(3), np.zeros((3, 3))]),
        Jm=np.zeros(3),
    )
    with pytest.raises(ValueError, match="singular at sample 0: joint 3 moves no mass"):
        robot.accel(np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="singular at sample 0: joint 3"):
        robot.accel(np.zeros((4, 3)), np.zeros(3), np.zeros(3))


def test_friction_models_in_the_kernel():
    qd = np.array([0.5, -0.5, 0.5, 0.0, -1.0, 1.0])
    for model in ("rtb8", "rtb9"):
        robot = fa.puma560(friction_model=model)
        z = np.zeros(6)
        tau = robot.rne(fa.QREADY, qd, z) - robot.nofriction("all").rne(fa.QREADY, qd, z)
        np.testing.assert_allclose(tau, robot.friction(qd), rtol=1e-12, atol=1e-12)


def test_import_does_not_load_numba():
    import pathlib
    import subprocess
    import sys

    code = "import sys, fruitarm; print('numba' in sys.modules)"
    root = pathlib.Path(__file__).resolve().parents[1]
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=root, check=True
    ).stdout.strip()
    assert out == "False"


def test_per_call_kernels_compile_on_their_first_call():
    """A first fkine compiles (or loads) fkine1 only, not the dynamics' entry points; after its
    first call an entry point is the compiled overload's own (unchecked) entry point, and numba's
    dispatcher is kept in DISPATCHERS."""
    import pathlib
    import subprocess
    import sys

    code = (
        "import numpy as np, fruitarm as fa; from fruitarm import kernels; "
        "r = fa.puma560(); r.fkine(np.zeros(6)); k = d = kernels.one; "
        "a = (type(k.fkine1).__name__, type(d.rne1).__name__); r.rne(*np.zeros((3, 6))); "
        "print(*a, type(d.rne1).__name__, type(d.gravload1).__name__, "
        "*sorted(d.DISPATCHERS), type(d.DISPATCHERS['rne1']).__name__)"
    )
    root = pathlib.Path(__file__).resolve().parents[1]
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=root, check=True
    ).stdout.split()
    entry = "builtin_function_or_method"
    assert out == [entry, "_Entry", entry, "_Entry", "fkine1", "rne1", "CPUDispatcher"]


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 12), seed=st.integers(0, 2**32 - 1))
def test_inertia_is_the_toolboxs_columns_of_rne(n, seed):
    """The composite-rigid-body kernel equals the Toolbox's definition, column i = rne(q, 0, e_i)
    without gravity (armature included), for any robot, prismatic joints, base and tool too."""
    robot = random_robot(n, seed).nofriction("all")
    q = np.random.default_rng(seed).uniform(-2, 2, n)
    E = np.eye(n)
    columns = dy.rne(robot, np.broadcast_to(q, (n, n)), np.zeros(n), E, gravity=np.zeros(3)).T
    M = robot.inertia(q)
    _close(M, columns, rtol=1e-13)
    np.testing.assert_array_equal(M, M.T)


FAST = {
    "rne": lambda r, q: dy.rne(r, q, q, q),
    "gravload": lambda r, q: dy.gravload(r, q),
    "inertia": lambda r, q: dy.inertia(r, q),
    "accel": lambda r, q: dy.accel(r, q, q, q),
}


@pytest.mark.parametrize("name", list(FAST))
def test_one_sample_path_converts_or_explains_what_it_cannot_take(name):
    """The per-call kernels take only writable contiguous float64 (n,) arrays; everything else
    goes through the checked path, with the same numbers or the same error."""
    f = FAST[name]
    q = np.linspace(-1, 1, 6)
    ref = f(PUMA, q)
    ro = q.copy()
    ro.setflags(write=False)
    strided = np.repeat(q, 2)[::2]
    for other in (ro, strided, list(q), q.reshape(1, 6)[0]):
        np.testing.assert_array_equal(f(PUMA, other), ref)
    np.testing.assert_allclose(
        f(PUMA, q.astype(np.float32)), f(PUMA, q.astype(np.float32).astype(float)), rtol=0
    )
    for wrong in (np.zeros(5), np.zeros(7)):
        with pytest.raises(
            ValueError,
            match=rf"must have shape \(6,\) or \(N, 6\), got "
            rf"\({wrong.size},\)",
        ):
            f(PUMA, wrong)
    bad = q.copy()
    bad[2] = np.inf
    with pytest.raises(ValueError, match=r"q must be finite, got inf at index \(2,\)"):
        f(PUMA, bad)
    with pytest.raises(ValueError, match="must have shape"):
        f(PUMA, np.zeros(0))


def test_one_sample_accel_of_a_massless_joint_names_it():
    r = fa.dh_robot(alpha=[0.0, 0.0], a=[1.0, 1.0], d=[0.0, 0.0], mass=[1.0, 0.0])
    with pytest.raises(ValueError, match="singular at sample 0: joint 2 moves no mass"):
        r.accel(np.zeros(2), np.zeros(2), np.zeros(2))


def test_link_inertia_must_be_symmetric():
    I = np.eye(3)
    I[0, 1] = 0.2
    with pytest.raises(
        ValueError,
        match=r"link_inertia\[0\] must be symmetric, got \[0, 1\] = "
        r"0.2 and \[1, 0\] = 0",
    ):
        fa.dh_robot(alpha=[0.0], a=[1.0], d=[0.0], inertia=[I])
    I[0, 1] = 1e-17  # rounding of R D R^T: accepted
    fa.dh_robot(alpha=[0.0], a=[1.0], d=[0.0], inertia=[I])


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 12), seed=st.integers(0, 2**32 - 1))
def test_gravload_is_rne_at_rest(n, seed):
    """The gravity kernel (the recursion without the terms that vanish at rest) gives the torques
    of rne(q, 0, 0), alone and in a batch."""
    robot = random_robot(n, seed)
    q = np.random.default_rng(seed).uniform(-2, 2, (4, n))
    z = np.zeros((4, n))
    ref = dy.rne(robot, q, z, z)
    _close(robot.gravload(q), ref, rtol=1e-14)
    _close(robot.gravload(q[1]), ref[1], rtol=1e-14)
    g = np.array([1.0, -2.0, 3.0])
    _close(robot.gravload(q, gravity=g), dy.rne(robot, q, z, z, gravity=g), rtol=1e-14)


@pytest.mark.parametrize("name", ["fkine", "fkine_all", "jacob0"])
def test_one_sample_kinematics_converts_or_explains(name):
    f = _all_functions(PUMA)[name]
    q = np.linspace(-1, 1, 6)
    ref = f(q, None)
    ro = q.copy()
    ro.setflags(write=False)
    for other in (ro, np.repeat(q, 2)[::2], list(q)):
        np.testing.assert_array_equal(f(other, None), ref)
    with pytest.raises(ValueError, match=r"q must have shape \(6,\) or \(N, 6\), got \(7,\)"):
        f(np.zeros(7), None)
    q[4] = np.nan
    with pytest.raises(ValueError, match=r"q must be finite, got nan at index \(4,\)"):
        f(q, None)


class _Sub(np.ndarray):
    """An ndarray subclass: not what an unchecked entry point may be given."""


def _unusual_float64(q):
    """q as float64 arrays the per-call entry points must not unbox as they are (a subclass, a
    byte-swapped dtype, 0 or 2 dimensions), or may (misaligned memory, a negative stride)."""
    buf = bytearray(q.size * 8 + 1)
    misaligned = np.frombuffer(buf, dtype=float, offset=1, count=q.size)
    misaligned[:] = q
    assert not misaligned.flags.aligned
    return {
        "subclass": q.view(_Sub),
        "byte-swapped": q.astype(">f8"),
        "misaligned": misaligned,
        "reversed": q[::-1].copy()[::-1],
        "one row": q.reshape(1, -1),
    }


@pytest.mark.parametrize("name", [*FAST, "fkine", "fkine_all", "jacob0"])
def test_the_unchecked_entry_points_get_only_what_they_can_unbox(name):
    """After its first call a per-call entry point unboxes its arrays unchecked (~0.2 us of a
    ~1 us call): :func:`fruitarm.kernels.one_sample` lets only native float64 ndarrays of one
    dimension through. Every other float64 array, alone or beside ordinary ones, gives the
    numbers of the ordinary array (the one-row batch a one-row batch)."""
    f = {**FAST, "fkine": kin.fkine, "fkine_all": kin.fkine_all, "jacob0": kin.jacob0}[name]
    mixed = {  # the unusual array in one place, ordinary ones in the others
        "rne": lambda r, q, x: dy.rne(r, q, x, q),
        "accel": lambda r, q, x: dy.accel(r, x, q, q),
    }.get(name)
    q = np.linspace(-1, 1, 6)
    f(PUMA, q)  # the entry point is now unchecked
    ref = f(PUMA, q)
    for label, other in _unusual_float64(q).items():
        got = f(PUMA, other)
        want = ref[None] if label == "one row" else ref
        assert type(got) is np.ndarray and got.dtype == np.float64, label
        np.testing.assert_array_equal(got, want, err_msg=label)
        if mixed is not None and label != "one row":
            np.testing.assert_array_equal(mixed(PUMA, q, other), mixed(PUMA, q, q), label)
    with pytest.raises(ValueError, match="must have shape"):
        f(PUMA, np.array(0.5))


def test_gravity_is_given_in_the_world_frame():
    """robot.gravity is in the frame robot.base places the robot in: a base turned 90 deg about x
    sees gravity along its own -y axis."""
    base = np.eye(4)
    base[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
    turned = PUMA.replace(base=base)
    q = np.linspace(-1, 1, 6)
    g_base = base[:3, :3].T @ PUMA.gravity
    np.testing.assert_allclose(g_base, [0, -9.81, 0], atol=1e-15)
    np.testing.assert_allclose(turned.gravload(q), PUMA.gravload(q, gravity=g_base), atol=1e-12)
    np.testing.assert_allclose(turned.gravload(q, gravity=[0, 0, -9.81]), turned.gravload(q))


def _threaded_rne_in_child(conn):
    r = fa.puma560()
    q = np.linspace(-2, 2, 6 * (kernels.PARALLEL_MIN + 3)).reshape(-1, 6)
    conn.send(dy.rne(r, q, q, q))


def test_a_forked_child_runs_threaded_batches_after_its_parent():
    """The chunks of a large batch run on a pool of threads kept for the process; a child forked
    after the parent made it (multiprocessing's default on Linux) has none of those threads and
    must make its own, not wait forever on the parent's."""
    import multiprocessing

    r = fa.puma560()
    q = np.linspace(-2, 2, 6 * (kernels.PARALLEL_MIN + 3)).reshape(-1, 6)
    want = dy.rne(r, q, q, q)  # makes the pool here (2 threads on the CI machine)
    ctx = multiprocessing.get_context("fork")
    a, b = ctx.Pipe()
    p = ctx.Process(target=_threaded_rne_in_child, args=(b,))
    p.start()
    got = a.recv() if a.poll(120) else None
    p.join(30)
    if p.is_alive():
        p.kill()
    assert got is not None and p.exitcode == 0
    assert np.array_equal(got, want)
