"""Batches over robots (fruitarm.batch.batch_params and the *_batch_params functions): one
call, every sample its own inertial parameters and D-H lengths, equal to N separate Robots."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm as fa
from fruitarm import batch as bt
from fruitarm import kernels
from test_kernels import random_robot


def _variants(robot, N, rng, lengths):
    """N robots: masses, centres of mass and inertias +-20 %, and (``lengths``) a and d."""
    out = []
    for _ in range(N):
        f = rng.uniform(0.8, 1.2, (robot.n, 3))
        R = robot.link_inertia * rng.uniform(0.8, 1.2, (robot.n, 1, 1))
        kw = dict(mass=robot.mass * f[:, 0], com=robot.com * f[:, 1:2], link_inertia=R)
        if lengths:
            kw.update(a=robot.a * rng.uniform(0.8, 1.2, robot.n))
            kw.update(d=robot.d * rng.uniform(0.8, 1.2, robot.n))
        out.append(robot.replace(**kw))
    return out


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


@settings(max_examples=12, deadline=None)
@given(
    n=st.integers(1, 12),
    seed=st.integers(0, 2**32 - 1),
    N=st.integers(1, 40),
    lengths=st.booleans(),
)
def test_batch_over_robots_equals_separate_robots(n, seed, N, lengths):
    rng = np.random.default_rng(seed)
    robot = random_robot(n, seed)
    robots = _variants(robot, N, rng, lengths)
    q, qd, qdd = rng.uniform(-2, 2, (3, N, n))
    params = np.stack([bt.robot_params(r) for r in robots])
    a = np.stack([r.a for r in robots]) if lengths else None
    d = np.stack([r.d for r in robots]) if lengths else None
    for batch in (bt.batch_params(robot, params, a=a, d=d), bt.robots_batch(robots)):
        one = np.array([r.rne(q[i], qd[i], qdd[i]) for i, r in enumerate(robots)])
        assert _rel(bt.rne_batch_params(batch, q, qd, qdd), one) <= 1e-14
        one = np.array([r.gravload(q[i]) for i, r in enumerate(robots)])
        assert _rel(bt.gravload_batch_params(batch, q), one) <= 1e-14
        one = np.array([r.inertia(q[i]) for i, r in enumerate(robots)])
        assert _rel(bt.inertia_batch_params(batch, q), one) <= 1e-14
        one = np.array([r.accel(q[i], qd[i], qdd[i]) for i, r in enumerate(robots)])
        cond = max(np.linalg.cond(r.inertia(q[i])) for i, r in enumerate(robots))
        assert _rel(bt.accel_batch_params(batch, q, qd, qdd), one) <= 1e-14 * cond


def test_threaded_batch_over_robots_and_errors():
    robot = fa.puma560()
    rng = np.random.default_rng(1)
    N = kernels.PARALLEL_MIN + 21
    p = np.tile(bt.robot_params(robot), (N, 1, 1)) * rng.uniform(0.8, 1.2, (N, 6, 10))
    batch = bt.batch_params(robot, p)
    q = rng.uniform(-2, 2, (N, 6))
    tau = bt.rne_batch_params(batch, q, q, q)
    # every sample about the chunks' edge (N // 2, moved down to a block of the lane table)
    for i in [0, 17, *range(N // 2 - 40, N // 2 + 40, 3), N - 1]:
        ri = robot.replace(
            mass=p[i, :, 0],
            com=p[i, :, 1:4],
            link_inertia=bt.batch_params(robot, p[i : i + 1]).V[:, 11:20, 0].reshape(6, 3, 3),
        )
        assert _rel(tau[i], ri.rne(q[i], q[i], q[i])) <= 1e-14
    q[N - 5, 2] = np.nan
    with pytest.raises(ValueError, match=rf"q must be finite, got nan at index \({N - 5}, 2\)"):
        bt.gravload_batch_params(batch, q)
    with pytest.raises(ValueError, match=r"params must have shape \(N, 6, 10\)"):
        bt.batch_params(robot, p[:, :, :9])
    with pytest.raises(ValueError, match=r"params\[0, 1, 0\] \(a mass\) must be >= 0"):
        bad = p[:2].copy()
        bad[0, 1, 0] = -1.0
        bt.batch_params(robot, bad)
    with pytest.raises(ValueError, match="q has 3 samples, the batch"):
        bt.rne_batch_params(batch, q[:3], q[:3], q[:3])
    with pytest.raises(ValueError, match="one structure"):
        bt.robots_batch([robot, robot.replace(alpha=robot.alpha + 0.1)])
    tipped = np.eye(4)
    tipped[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # about x: gravity turns in the base
    with pytest.raises(ValueError, match="gravity in its base frame"):
        bt.robots_batch([robot, robot.replace(base=tipped)])
    moved = np.eye(4)
    moved[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # about the vertical, and moved
    moved[:3, 3] = [0.3, -0.2, 0.5]
    other = robot.replace(base=moved)
    tau = bt.rne_batch_params(bt.robots_batch([robot, other]), q[:2], q[:2], q[:2])
    assert _rel(tau[1], other.rne(q[1], q[1], q[1])) <= 1e-14


def test_a_singular_robot_in_the_second_chunk_is_named_by_its_sample():
    """A robot of the batch that moves no mass at joint 6 (no armature either): accel names its
    sample in the whole batch (the threads' chunk offsets added), not in its chunk."""
    robot = fa.puma560().nomotor()
    N = kernels.PARALLEL_MIN + 21
    p = np.tile(bt.robot_params(robot), (N, 1, 1))
    p[N - 3, 5, :] = 0.0  # link 6 of robot N - 3: no mass, no inertia
    q = np.random.default_rng(2).uniform(-2, 2, (N, 6))
    with pytest.raises(ValueError, match=rf"sample {N - 3}\b.*joint 6|joint 6.*sample {N - 3}\b"):
        bt.accel_batch_params(bt.batch_params(robot, p), q, q, q)


@settings(max_examples=10, deadline=None)
@given(n=st.integers(1, 8), seed=st.integers(0, 2**32 - 1), N=st.integers(1, 40))
def test_robots_of_their_own_motors_and_friction(n, seed, N):
    """robots_batch of robots whose armature, viscous and Coulomb friction differ reads them per
    sample (own_motors); robots that share them read the robot's (a third fewer bytes): both
    equal N separate robots. A batch that says it shares them uses the robot's."""
    rng = np.random.default_rng(seed)
    robot = random_robot(n, seed).replace(friction_model="rtb9")
    robots = _variants(robot, N, rng, True)
    robots = [
        r.replace(
            Jm=rng.uniform(1e-5, 1e-3, n),
            B=rng.uniform(0, 1e-3, n),
            Tc=np.c_[rng.uniform(0, 0.5, n), -rng.uniform(0, 0.5, n)],
        )
        for r in robots
    ]
    q, qd, qdd = rng.uniform(-2, 2, (3, N, n))
    qd[::3, 0] = 0.0  # at rest: no Coulomb term
    own = bt.robots_batch(robots)
    assert own.own_motors == (N > 1)
    alike = _variants(robot, N, rng, False)
    shared = bt.robots_batch(alike)
    assert not shared.own_motors
    assert not bt.batch_params(robot, bt.robot_params(robot)[None]).own_motors
    assert (own.lengths is not None) == (N > 1) and shared.lengths is None  # robots[0]'s: own
    same = bt.batch_params(robot, np.tile(bt.robot_params(robot), (N, 1, 1)), a=[robot.a] * N)
    assert same.lengths is None and same.motors is None  # a, d as the robot's: read from it
    longer = bt.batch_params(robot, np.tile(bt.robot_params(robot), (1, 1, 1)), a=[robot.a + 0.1])
    assert longer.lengths is not None  # one robot, its a not the robot's
    ref = robot.replace(a=robot.a + 0.1)
    assert (
        _rel(bt.rne_batch_params(longer, q[0], qd[0], qdd[0]), ref.rne(q[0], qd[0], qdd[0])[None])
        <= 1e-14
    )
    for batch, rs in ((own, robots), (shared, alike)):
        one = np.array([r.rne(q[i], qd[i], qdd[i]) for i, r in enumerate(rs)])
        assert _rel(bt.rne_batch_params(batch, q, qd, qdd), one) <= 1e-14
        one = np.array([r.inertia(q[i]) for i, r in enumerate(rs)])
        assert _rel(bt.inertia_batch_params(batch, q), one) <= 1e-14
        one = np.array([r.accel(q[i], qd[i], qdd[i]) for i, r in enumerate(rs)])
        cond = max(np.linalg.cond(r.inertia(q[i])) for i, r in enumerate(rs))
        assert _rel(bt.accel_batch_params(batch, q, qd, qdd), one) <= 1e-14 * cond
    if N > 1:  # told they share them, the kernels read robots[0]'s (the batch's robot)
        told = own._replace(motors=None)
        r0 = robots[0]
        ref = [r.replace(Jm=r0.Jm, B=r0.B, Tc=r0.Tc) for r in robots]
        one = np.array([r.rne(q[i], qd[i], qdd[i]) for i, r in enumerate(ref)])
        assert _rel(bt.rne_batch_params(told, q, qd, qdd), one) <= 1e-14


def test_take_picks_and_repeats_robots():
    """take(index): sample k of the new batch is robot index[k], the body and the motor tables
    alike; bad indices are named."""
    rng = np.random.default_rng(5)
    robot = random_robot(3, 5).replace(friction_model="rtb9")
    robots = [r.replace(Jm=rng.uniform(1e-5, 1e-3, 3)) for r in _variants(robot, 37, rng, True)]
    batch = bt.robots_batch(robots)
    assert batch.own_motors and batch.N == 37
    for idx in ([36, 0, 0, 17], list(range(36, -1, -1)) * 2, [-1], np.arange(37)):
        got = batch.take(np.asarray(idx))
        assert got.N == len(idx) and got.own_motors
        assert np.array_equal(got.V, batch.V[:, :, np.asarray(idx)])
        q = rng.uniform(-2, 2, (len(idx), 3))
        one = np.array([robots[i].rne(q[k], q[k], q[k]) for k, i in enumerate(idx)])
        assert _rel(bt.rne_batch_params(got, q, q, q), one) <= 1e-14
    shared = bt.batch_params(robot, np.tile(bt.robot_params(robot), (5, 1, 1)))
    assert shared.take([4, 1]).motors is None
    with pytest.raises(IndexError, match="robot index 37 is out of range for 37 robots"):
        batch.take([0, 37])
    with pytest.raises(ValueError, match="1-D array of robot indices"):
        batch.take([[0, 1]])
    with pytest.raises(ValueError, match="1-D array of robot indices"):
        batch.take([0.5])
    with pytest.raises(ValueError, match="at least one robot"):
        batch.take([])


def test_a_batch_without_products_of_inertia_holds_their_columns_as_zeros_it_does_not_read():
    """The Puma's inertias are diagonal, and so are a +-20 % Monte Carlo's: the body table holds
    the first DIAGONAL columns (336 B per robot, not 480), and the kernels read the products as
    0, bit for bit as from a table that holds them as zeros. One product anywhere: all columns."""
    lay = kernels.layout
    robot = fa.puma560()
    rng = np.random.default_rng(3)
    N = 53  # three blocks of 16 and five samples for the scalar code
    p = np.tile(bt.robot_params(robot), (N, 1, 1)) * rng.uniform(0.8, 1.2, (N, 6, 10))
    narrow = bt.batch_params(robot, p)
    assert narrow.body.shape == (4, 6, lay.DIAGONAL, lay.BLOCK)
    zeros = np.zeros((4, 6, len(lay.BODY) - lay.DIAGONAL, lay.BLOCK))
    wide = narrow._replace(body=np.ascontiguousarray(np.concatenate([narrow.body, zeros], 2)))
    q, qd, qdd = rng.uniform(-2, 2, (3, N, 6))
    for f, args in (
        (bt.rne_batch_params, (q, qd, qdd)),
        (bt.gravload_batch_params, (q,)),
        (bt.inertia_batch_params, (q,)),
        (bt.accel_batch_params, (q, qd, qdd)),
    ):
        got = f(narrow, *args)
        assert np.array_equal(got, f(wide, *args)), f.__name__
        assert np.array_equal(got[N - 1], f(narrow.take([N - 1]), *(x[N - 1 :] for x in args))[0])
    assert np.array_equal(narrow.V, wide.V)
    p[50, 2, 9] = 1e-3  # robot 50's Ixz of link 3
    full = bt.batch_params(robot, p)
    assert full.body.shape == (4, 6, len(lay.BODY), lay.BLOCK)
    iner = full.V[2, lay.INER : lay.INER + 9, 50].reshape(3, 3)
    assert iner[0, 2] == iner[2, 0] == 1e-3
    tensors = full.V[:, lay.INER : lay.INER + 9, 50].reshape(6, 3, 3)
    ri = robot.replace(mass=p[50, :, 0], com=p[50, :, 1:4], link_inertia=tensors)
    assert _rel(bt.rne_batch_params(full, q, qd, qdd)[50], ri.rne(q[50], qd[50], qdd[50])) <= 1e-14


def test_a_hand_built_batch_whose_tables_do_not_fit_is_refused():
    """The kernels read a batch's tables unchecked: a RobotBatch whose tables do not fit its
    robot and N is refused before any is read."""
    robot = fa.puma560()
    batch = bt.batch_params(robot, np.tile(bt.robot_params(robot), (20, 1, 1)))
    q = np.zeros(6)
    bad = {
        "N past the table": batch._replace(N=40),
        "no robots": batch._replace(N=0),
        "a joint short": batch._replace(body=batch.body[:, :5].copy()),
        "not float64": batch._replace(body=batch.body.astype(np.float32)),
        "not contiguous": batch._replace(body=np.asfortranarray(batch.body)),
        "a list": batch._replace(body=batch.body.tolist()),
        "motors short": batch._replace(motors=batch.body[:, :, :3].copy()),
        "lengths wide": batch._replace(lengths=batch.body[:, :, :4].copy()),
        "body of 8 columns": batch._replace(body=np.zeros(batch.body.shape[:2] + (8, 16))),
    }
    for b in bad.values():
        with pytest.raises(ValueError, match="RobotBatch holds at least one|lane table"):
            bt.rne_batch_params(b, q, q, q)
    with pytest.raises(TypeError, match="expected a RobotBatch"):
        bt.gravload_batch_params((robot, batch.body), q)
