"""Pinocchio, MuJoCo and PyBullet read the URDF fruitarm writes with no error or warning, and
their inverse dynamics equal the rigid ``rne`` to 1e-9 N m and their tool frame ``fkine`` to
1e-9 m on 1,000 random states. PyBullet's ``getLinkState`` link frame (items 4, 5) is float32
(composed by its client in ``b3Transform``); the tool frame is taken from the double items 0-3
instead (:meth:`fruitarm.engines.PyBulletArm.tool_pose`), and the float32 one is tested as such."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fruitarm import dh_robot, puma560
from fruitarm.designer import PHYSICAL_INERTIA, design_arm, load_fruits
from fruitarm.engines import (
    compare_engines,
    load_pybullet,
    mujoco_arm,
    pybullet_arm,
    random_states,
)
from fruitarm.inertial import ImpossibleInertiaError, inertia_from_second_moment
from fruitarm.se3 import rotx, roty, rotz, rt2tr
from fruitarm.urdf import to_urdf

N = 1000
RNE_TOL = 1e-9
FKINE_TOL = 1e-9
#: What PyBullet's own float32 link frame (getLinkState items 4, 5) is good for: ~6e-8 of the
#: arm's size.
FLOAT32_FKINE_TOL = 1e-6

load_pybullet()  # its banner ("pybullet build time ...") is printed once, on import


def random_robot(seed: int):
    """A physically possible robot: prismatic and revolute joints, twists, offsets, a turned
    base and a tool; each link's inertial from a few point masses."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    mass = rng.uniform(0.2, 5.0, n)
    spread = np.einsum("nik,njk->nij", *(2 * [rng.normal(scale=0.1, size=(n, 3, 3))]))
    pose = lambda: rt2tr(  # noqa: E731
        rotz(rng.uniform(-3, 3)) @ roty(rng.uniform(-1.5, 1.5)) @ rotx(rng.uniform(-3, 3)),
        rng.uniform(-1, 1, 3),
    )
    joint = "".join(rng.choice(["R", "P"], n))
    joint = "P" + joint[1:] if "P" not in joint else joint
    return dh_robot(
        alpha=rng.choice([0.0, np.pi / 2, -np.pi / 2, 0.7], n),
        a=rng.uniform(-0.5, 0.5, n),
        d=rng.uniform(-0.5, 0.5, n),
        offset=rng.uniform(-1, 1, n),
        theta=rng.uniform(-1, 1, n),
        joint=joint,
        qlim=[[-1.0, 1.0] if j == "P" else [-np.pi, np.pi] for j in joint],
        mass=mass,
        com=rng.normal(scale=0.1, size=(n, 3)),
        inertia=mass[:, None, None] * inertia_from_second_moment(spread),
        base=pose(),
        tool=pose(),
        name=f"random {joint} seed {seed}",
    )


ROBOTS = {
    "puma thesis": puma560("thesis"),
    **{
        f"{tree} arm": design_arm(load_fruits(tree), inertia=PHYSICAL_INERTIA).robot
        for tree in ("peach", "citrus", "hedge")
    },
    **{f"random {s}": random_robot(s) for s in (1, 2, 3, 4)},
}


@pytest.fixture(scope="module")
def results():
    """Every robot against the three engines on 1,000 random states (computed once)."""
    rng = np.random.default_rng(2026)
    return {k: compare_engines(r, *random_states(r, N, rng)) for k, r in ROBOTS.items()}


@pytest.mark.parametrize("key", ROBOTS)
def test_three_engines_agree_with_rne_and_fkine(results, key):
    assert ROBOTS[key].physically_possible
    got = {a.engine: a for a in results[key]}
    assert set(got) == {"pinocchio", "mujoco", "pybullet"}
    for name, a in got.items():
        assert a.states == N and a.messages == ""
        assert a.rne < RNE_TOL, (name, a)
        assert a.fkine < FKINE_TOL, (name, a)


@pytest.mark.parametrize("key", ["puma thesis", "peach arm", "random 3"])
def test_loading_prints_no_warning(key, capfd):
    robot = ROBOTS[key]
    xml = to_urdf(robot.nomotor())
    capfd.readouterr()
    mj = mujoco_arm(xml, robot)
    pb = pybullet_arm(xml, robot)
    pb.close()
    out, err = capfd.readouterr()
    assert out == "" and err == "" and pb.messages == ""
    assert mj.model.nbody == robot.n + 3  # world, base_link, links, tool: nothing fused
    assert mj.model.nv == robot.n and len(pb.joints) == robot.n


def test_pybullet_link_frame_is_float32_and_its_com_frame_double():
    """Why the tool frame is composed from getLinkState's items 0-3: PyBullet's own link frame
    (items 4, 5, ``b3GetLinkState``'s ``wlf = com * inertial.inverse()`` in float ``b3Scalar``)
    holds exact float32 numbers and misses ``fkine`` by ~1e-7 m; the centre-of-mass frame it
    is composed from (items 0, 1: the server's double ``m_linkState``) does not, and the
    product in float64 meets ``fkine`` to round-off."""
    robot = ROBOTS["peach arm"]
    q = random_states(robot, 20, np.random.default_rng(3))[0]
    pb = pybullet_arm(to_urdf(robot.nomotor()), robot)
    try:
        T32, T = pb.tool_pose_float32(q), pb.tool_pose(q)
        s = load_pybullet().getLinkState(
            pb.body, pb.tool, computeForwardKinematics=True, physicsClientId=pb.client
        )
    finally:
        pb.close()
    assert np.all(T32[:, :3, 3] == T32[:, :3, 3].astype(np.float32))
    assert 1e-9 < np.abs(T32 - robot.fkine(q)).max() < FLOAT32_FKINE_TOL
    com = np.array(s[0])
    assert np.any(com != com.astype(np.float32))  # a double, not a float32
    assert np.abs(T - robot.fkine(q)).max() < 1e-12
    np.testing.assert_allclose(T, T32, atol=FLOAT32_FKINE_TOL)  # the same frame


def test_mujoco_armature_is_the_motor_inertia():
    """With ``dof_armature = Jm G^2`` MuJoCo's inverse dynamics are rne with the rotors."""
    robot = puma560("thesis")
    q, qd, qdd = random_states(robot, N, np.random.default_rng(4))
    mj = mujoco_arm(to_urdf(robot.nomotor()), robot, armature=True)
    ref = robot.nofriction("all").rne(q, qd, qdd)
    assert np.abs(mj.inverse(q, qd, qdd) - ref).max() < RNE_TOL
    assert np.abs(mj.inverse(q, qd, qdd) - robot.nomotor().rne(q, qd, qdd)).max() > 1.0


def test_gravity_is_the_robots():
    robot = ROBOTS["random 2"].replace(gravity=[1.0, -2.0, -9.0])
    (mj, pb, pin) = compare_engines(
        robot,
        *random_states(robot, 50, np.random.default_rng(5)),
        ("mujoco", "pybullet", "pinocchio"),
    )
    assert max(mj.rne, pb.rne, pin.rne) < RNE_TOL


def test_the_consensus_puma_cannot_be_simulated_faithfully():
    """Its link 1 has no mass but an inertia, link 3's moments break the triangle inequality
    (tests/test_inertial.py): the URDF writer refuses it; written anyway, MuJoCo refuses to
    load it and PyBullet zeroes both links' inertias (and says so) - only Pinocchio agrees."""
    robot = puma560("consensus")
    with pytest.raises(ImpossibleInertiaError, match="link 1"):
        to_urdf(robot)
    xml = to_urdf(robot.nomotor(), allow_impossible=True)
    with pytest.raises(ValueError, match="inertia must have positive eigenvalues"):
        mujoco_arm(xml, robot)
    states = random_states(robot, 100, np.random.default_rng(6))
    pin, pb = compare_engines(robot, *states, ("pinocchio", "pybullet"), allow_impossible=True)
    assert pin.rne < RNE_TOL and pb.rne > 0.1
    assert pb.messages.count("Bad inertia tensor properties, setting inertia to zero") >= 2
    assert "link1" in pb.messages and "link3" in pb.messages


def test_unknown_engine():
    robot = ROBOTS["random 1"]
    with pytest.raises(ValueError, match="engines must be among"):
        compare_engines(robot, *random_states(robot, 2, np.random.default_rng(0)), ("gazebo",))


@given(st.integers(10, 10_000))
@settings(max_examples=15, deadline=None, derandomize=True)
def test_random_robots_agree_in_mujoco_and_pybullet(seed):
    robot = random_robot(seed)
    states = random_states(robot, 20, np.random.default_rng(seed))
    for a in compare_engines(robot, *states, ("mujoco", "pybullet")):
        assert a.rne < RNE_TOL
        assert a.fkine < FKINE_TOL, a
