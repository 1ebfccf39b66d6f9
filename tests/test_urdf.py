"""URDF export (fruitarm.urdf): Pinocchio's and yourdfpy's parsers read what to_urdf writes, and
the model they build has fruitarm's kinematics and rigid-body dynamics."""

import io
import logging
import os
import warnings
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm
from fruitarm import dh_robot, puma560
from fruitarm.designer import PHYSICAL_INERTIA, design_arm, load_fruits, scaled_arm
from fruitarm.inertial import ImpossibleInertiaError, inertia_from_second_moment
from fruitarm.se3 import rotx, roty, rotz, rt2tr
from fruitarm.urdf import UNBOUNDED, UNLIMITED, joint_friction, rpy, to_urdf, write_urdf

N_STATES = 1000
RNE_TOL = 1e-10
FKINE_TOL = 1e-12


def _mixed_robot():
    """Prismatic joints, theta and offsets, a turned base, a tool, one-sided and finite limits,
    symmetric friction, and the gimbal-lock joint origin Rx(pi/2) Rz(pi/2)."""
    rng = np.random.default_rng(7)
    base = rt2tr(rotz(0.7) @ roty(-0.4) @ rotx(1.1), [0.3, -0.2, 1.5])
    tool = rt2tr(rotx(0.2) @ roty(np.pi / 2), [0.01, 0.02, 0.15])
    A = rng.normal(size=(5, 3, 3))
    mass = np.array([3.0, 2.0, 1.5, 0.8, 0.3])
    spread = np.einsum("nij,nkj->nik", A, A) * 0.01  # second moment per kg: a real body
    inertia = mass[:, None, None] * inertia_from_second_moment(spread)
    return dh_robot(
        alpha=[np.pi / 2, 0.3, -np.pi / 2, np.pi / 2, 0.0],
        a=[0.1, 0.5, 0.0, 0.2, 0.05],
        d=[0.4, 0.0, 0.1, 0.0, 0.07],
        offset=[0.2, 0.1, np.pi / 2, -0.3, 0.05],
        theta=[0.0, 0.4, 0.0, 0.0, 0.0],
        joint="RPRRP",
        qlim=[[-2, 2], [0, 0.8], [-np.inf, 1.0], [-np.inf, np.inf], [-np.inf, np.inf]],
        mass=mass,
        com=rng.normal(scale=0.1, size=(5, 3)),
        inertia=inertia,
        Jm=[1e-4, 2e-4, 0, 3e-5, 1e-5],
        G=[50, -20, 30, -10, 5],
        B=[1e-3, 2e-3, 0, 1e-4, 0],
        Tc=[[0.1, -0.1], [0.2, -0.2], [0, 0], [0.01, -0.01], [0.0, 0.0]],
        base=base,
        tool=tool,
        name="mixed RPRRP",
        friction_model="rtb9",
    )


ROBOTS = {
    "puma thesis": puma560("thesis"),
    "puma consensus": puma560("consensus"),
    "designed a=0.3": scaled_arm(0.3, b=0.5, d=0.8),
    "designed a=1.2 puma offsets": scaled_arm(
        1.2, b=2.0, d=-1.0, offsets="puma", inertia=PHYSICAL_INERTIA
    ),
    "designed citrus": design_arm(load_fruits("citrus"), inertia=PHYSICAL_INERTIA).robot,
    "designed citrus, thesis scaling": design_arm(load_fruits("citrus")).robot,
    "mixed RPRRP": _mixed_robot(),
}
#: Not physically possible (tests/test_inertial.py says why): written with allow_impossible.
IMPOSSIBLE = {"puma consensus", "designed citrus, thesis scaling"}


def _urdf(key, **kw):
    return to_urdf(ROBOTS[key], allow_impossible=key in IMPOSSIBLE, **kw)


def _pin_q(model, q):
    """fruitarm's joint vector as Pinocchio's: a continuous joint is (cos q, sin q)."""
    out = np.empty((len(q), model.nq))
    for jm in model.joints[1:]:
        qi = q[:, jm.idx_v]
        if jm.nq == 2:
            out[:, jm.idx_q], out[:, jm.idx_q + 1] = np.cos(qi), np.sin(qi)
        else:
            out[:, jm.idx_q] = qi
    return out


def _states(robot, rng, n=N_STATES):
    lo, hi = np.clip(robot.qlim[:, 0], -np.pi, None), np.clip(robot.qlim[:, 1], None, np.pi)
    q = rng.uniform(lo, hi, size=(n, robot.n))
    return q, rng.normal(size=(n, robot.n)), rng.normal(size=(n, robot.n))


def _written_limits(lo, hi):
    return (-UNBOUNDED if np.isinf(lo) else lo), (UNBOUNDED if np.isinf(hi) else hi)


def _pin_tool(model, q):
    data, fid = model.createData(), model.getFrameId("tool")
    out = np.empty((len(q), 4, 4))
    for i, qi in enumerate(_pin_q(model, q)):
        pin.framesForwardKinematics(model, data, qi)
        out[i] = data.oMf[fid].homogeneous
    return out


def test_the_package_under_test_is_this_worktree():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    assert os.path.dirname(os.path.abspath(fruitarm.__file__)) == os.path.join(here, "fruitarm")


@pytest.mark.parametrize("key", ROBOTS)
def test_pinocchio_rnea_and_tool_frame_match_fruitarm(key):
    robot = ROBOTS[key]
    model = pin.buildModelFromXML(_urdf(key))
    assert model.nv == robot.n
    assert np.allclose(model.gravity.linear, robot.gravity)  # all use the default
    q, qd, qdd = _states(robot, np.random.default_rng(2014))
    data = model.createData()
    tau_pin = np.array([pin.rnea(model, data, *s).copy() for s in zip(_pin_q(model, q), qd, qdd)])
    tau = robot.nomotor().rne(q, qd, qdd)  # rigid links only
    assert np.abs(tau_pin - tau).max() < RNE_TOL
    assert np.abs(_pin_tool(model, q) - robot.fkine(q)).max() < FKINE_TOL


@pytest.mark.parametrize("key", ROBOTS)
def test_joint_limits_damping_and_friction_reach_pinocchio(key):
    robot = ROBOTS[key]
    model = pin.buildModelFromXML(_urdf(key, effort=np.arange(1.0, robot.n + 1)))
    damping, friction, _ = joint_friction(robot)
    assert np.allclose(model.damping, damping, rtol=1e-15, atol=0)
    assert np.allclose(model.friction, friction, rtol=1e-15, atol=0)
    assert np.array_equal(model.effortLimit, np.arange(1.0, robot.n + 1))
    assert np.all(model.velocityLimit == UNLIMITED)
    for j, jm in enumerate(model.joints[1:]):
        lo, hi = robot.qlim[j]
        if jm.nq == 1:
            assert (
                model.lowerPositionLimit[jm.idx_q],
                model.upperPositionLimit[jm.idx_q],
            ) == _written_limits(lo, hi)
        else:
            assert not robot.prismatic[j] and np.isinf(lo) and np.isinf(hi)


def test_written_friction_is_fruitarm_friction_where_urdf_can_hold_it():
    robot = ROBOTS["mixed RPRRP"]  # rtb9 and symmetric Coulomb: all representable
    damping, friction, notes = joint_friction(robot)
    assert notes == []
    qd = np.random.default_rng(3).normal(size=(200, robot.n))
    assert np.allclose(robot.friction(qd), damping * qd + friction * np.sign(qd), atol=1e-15)


def test_gravity_with_a_turned_base_is_the_world_frame_field():
    robot = ROBOTS["mixed RPRRP"].replace(gravity=[1.0, -2.0, -9.0])
    xml = to_urdf(robot)
    assert "g = (1.0 -2.0 -9.0) m/s^2" in xml
    model = pin.buildModelFromXML(xml)
    model.gravity.linear = robot.gravity  # URDF holds no gravity
    q, qd, qdd = _states(robot, np.random.default_rng(5), 50)
    data = model.createData()
    tau_pin = np.array([pin.rnea(model, data, *s).copy() for s in zip(_pin_q(model, q), qd, qdd)])
    assert np.abs(tau_pin - robot.nomotor().rne(q, qd, qdd)).max() < RNE_TOL


def _comment_of(xml):
    return xml[xml.index("<!--") : xml.index("-->")]


def test_comment_names_armature_and_unwritten_friction():
    puma = puma560("thesis")
    comment = _comment_of(to_urdf(puma))
    assert "armature" in comment and f"armature = {float(puma.armature[1])!r}" in comment
    assert "rtb8" in comment and "joint1: viscous term" in comment  # G < 0 in rtb8
    assert (
        "joint2: Coulomb 13.58469 for qd > 0, -7.654864999999999 for qd < 0 is asymmetric"
        in comment
    )
    assert "armature" not in _comment_of(to_urdf(puma.nomotor()))
    assert "Coulomb" not in _comment_of(to_urdf(puma.nomotor()))
    ET.fromstring(to_urdf(puma.replace(name="a--b")).encode())  # '--' never in a comment


@pytest.mark.parametrize(
    "change",
    [
        ("</robot>", '<link name="orphan"/></robot>'),  # logs a warning
        (' velocity="1000000.0"/>', "/>"),  # fails validate()
    ],
)
def test_the_yourdfpy_check_hears_a_warning(change, caplog):
    with pytest.raises(AssertionError):
        _read_yourdfpy(to_urdf(puma560()).replace(*change), caplog)


def _read_yourdfpy(xml, caplog):
    with warnings.catch_warnings(record=True) as caught, caplog.at_level(logging.DEBUG):
        warnings.simplefilter("always")
        urdf = yourdfpy.URDF.load(io.StringIO(xml))
        ok = urdf.validate()
    loud = [r for r in caplog.records if r.levelno >= logging.WARNING]
    assert ok and not urdf.errors and not caught and not loud, (caught, loud, urdf.errors)
    return urdf


@pytest.mark.parametrize("key", ROBOTS)
def test_yourdfpy_reads_it_without_warnings(key, caplog):
    robot = ROBOTS[key]
    urdf = _read_yourdfpy(_urdf(key, name=f'{key} <&> "é"'), caplog)
    names = [f"joint{j + 1}" for j in range(robot.n)]
    assert urdf.robot.name == f'{key} <&> "é"' and urdf.base_link == "world"
    assert urdf.actuated_joint_names == names
    assert urdf.joint_names == ["base_joint"] + names + ["tool_joint"]
    for j, name in enumerate(names):
        joint, (lo, hi) = urdf.joint_map[name], robot.qlim[j]
        want = (
            "prismatic"
            if robot.prismatic[j]
            else ("continuous" if np.isinf(lo) and np.isinf(hi) else "revolute")
        )
        assert joint.type == want and np.array_equal(joint.axis, [0, 0, 1])
        if want != "continuous":
            assert (joint.limit.lower, joint.limit.upper) == _written_limits(lo, hi)
    q = _states(robot, np.random.default_rng(11), 20)[0]
    for qi in q:
        urdf.update_cfg(qi)
        assert np.abs(urdf.get_transform("tool", "world") - robot.fkine(qi)).max() < FKINE_TOL


@pytest.mark.parametrize(
    "bad, error, match",
    [
        ("not a robot", TypeError, "robot must be a fruitarm.dh.Robot, got str"),
        (None, TypeError, "got NoneType"),
    ],
)
def test_bad_robot(bad, error, match):
    with pytest.raises(error, match=match):
        to_urdf(bad)


@pytest.mark.parametrize(
    "name, error, match",
    [
        (3, TypeError, "name must be a str, got int"),
        ("", ValueError, "non-empty"),
        ("   ", ValueError, "non-empty"),
        ("a\x00b", ValueError, "control or non-XML characters"),
        ("line\nbreak", ValueError, "control or non-XML characters"),
        ("\ud800", ValueError, "control or non-XML characters"),
    ],
)
def test_bad_name(name, error, match):
    with pytest.raises(error, match=match):
        to_urdf(puma560(), name=name)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"effort": 0.0}, "effort must be a finite value > 0"),
        ({"effort": [1.0, 2.0]}, "effort must be a finite value > 0 or 6 of them"),
        ({"velocity": np.inf}, "velocity must be"),
    ],
)
def test_bad_limits(kw, match):
    with pytest.raises(ValueError, match=match):
        to_urdf(puma560(), **kw)


def test_a_base_urdf_cannot_hold_is_refused():
    scaled = np.diag([2.0, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="rotation of base is not orthonormal"):
        to_urdf(puma560().replace(base=scaled))


def test_name_defaults_to_the_robots_and_is_escaped():
    root = ET.fromstring(to_urdf(puma560().replace(name='P & "Q" <R>')))
    assert root.tag == "robot" and root.get("name") == 'P & "Q" <R>'


def test_write_urdf_is_atomic_and_keeps_permissions(tmp_path):
    path = tmp_path / "arm.urdf"
    assert write_urdf(puma560(), path, name="p") == path
    assert path.read_text(encoding="utf-8") == to_urdf(puma560(), name="p")
    assert (path.stat().st_mode & 0o777) == 0o644
    os.chmod(path, 0o600)
    write_urdf(ROBOTS["mixed RPRRP"], str(path))
    assert (path.stat().st_mode & 0o777) == 0o600
    model = pin.buildModelFromUrdf(str(path))
    assert model.nv == 5
    with pytest.raises(TypeError):
        write_urdf("nope", path)  # fails before anything is written
    assert path.read_text(encoding="utf-8") == to_urdf(ROBOTS["mixed RPRRP"])
    with pytest.raises(FileNotFoundError, match="does not exist"):
        write_urdf(puma560(), tmp_path / "missing" / "arm.urdf")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.urdf"]  # no temp file left


angles = st.floats(-np.pi, np.pi)


@given(st.tuples(angles, angles, angles), st.sampled_from([0.0, np.pi / 2, -np.pi / 2]))
@settings(max_examples=300, deadline=None, derandomize=True)
def test_rpy_rebuilds_the_rotation_also_at_gimbal_lock(rpy_in, pitch_override):
    r, p, y = rpy_in
    for pitch in (p, pitch_override, pitch_override + 1e-9):
        R = rotz(y) @ roty(pitch) @ rotx(r)
        r2, p2, y2 = rpy(R)
        assert np.abs(rotz(y2) @ roty(p2) @ rotx(r2) - R).max() < 1e-15 * 8


@st.composite
def dh_robots(draw):
    n = draw(st.integers(1, 6))
    length = st.floats(-1.0, 1.0)
    joint = "".join(draw(st.lists(st.sampled_from("RP"), min_size=n, max_size=n)))
    vec = lambda s: draw(st.lists(s, min_size=n, max_size=n))  # noqa: E731
    twist = st.one_of(angles, st.sampled_from([0.0, np.pi / 2, -np.pi / 2, np.pi]))
    pose = lambda: rt2tr(  # noqa: E731
        rotz(draw(angles)) @ roty(draw(twist)) @ rotx(draw(angles)),
        [draw(length), draw(length), draw(length)],
    )
    A = np.reshape(draw(st.lists(length, min_size=9 * n, max_size=9 * n)), (n, 3, 3))
    mass = np.array(vec(st.floats(0.0, 5.0)))
    return dh_robot(
        alpha=vec(twist),
        a=vec(length),
        d=vec(length),
        offset=vec(twist),
        theta=vec(twist),
        joint=joint,
        base=pose(),
        tool=pose(),
        mass=mass,
        com=np.array([vec(length) for _ in range(3)]).T,
        inertia=mass[:, None, None] * inertia_from_second_moment(A @ A.transpose(0, 2, 1)),
    )


@given(dh_robots(), st.integers(0, 2**32 - 1))
@settings(max_examples=150, deadline=None, derandomize=True)
def test_tool_frame_is_fkine_for_random_dh_robots(robot, seed):
    model = pin.buildModelFromXML(to_urdf(robot))
    q, qd, qdd = _states(robot, np.random.default_rng(seed), 20)
    assert np.abs(_pin_tool(model, q) - robot.fkine(q)).max() < FKINE_TOL
    data = model.createData()
    tau_pin = np.array([pin.rnea(model, data, *s).copy() for s in zip(_pin_q(model, q), qd, qdd)])
    assert np.abs(tau_pin - robot.rne(q, qd, qdd)).max() < RNE_TOL


@pytest.mark.parametrize("a", [0.4, 1.651])
def test_urdf_placements_put_the_tool_where_fkine_does(a):
    """The arm read back from its URDF (Pinocchio's parser, as the book's scene draws it)."""
    from fruitarm.designer import scaled_arm
    from fruitarm.pinocchio import urdf_placements

    arm = scaled_arm(a, 1.2, 1.8, inertia=PHYSICAL_INERTIA)
    q = np.array([0.3, -0.7, 0.9])
    names, T = urdf_placements(to_urdf(arm), q)
    assert names[0] == "world" and names[-1] == "tool" and T.shape == (len(names), 4, 4)
    np.testing.assert_allclose(T[-1], arm.fkine(q), atol=1e-12)
    np.testing.assert_allclose(T[1], arm.base, atol=1e-12)
    with pytest.raises(ValueError, match="shape"):
        urdf_placements(to_urdf(arm), q[:2])


def test_chain_scene_draws_every_frame():
    from fruitarm.viz import meshcat as mc
    from fruitarm.viz import scenes

    T = np.tile(np.eye(4), (3, 1, 1))
    T[1, 0, 3], T[2, 0, 3] = 1.0, 1.0  # two distinct origins: one segment
    vis = mc.recorder()
    scenes.add_chain(vis, T)
    chain = vis.window.tree["meshcat"]["chain"]
    assert sorted(chain) == ["frame0", "frame1", "frame2", "segment0"]
    assert all(chain[f"frame{k}"]["triad"].object is not None for k in range(3))
    with pytest.raises(ValueError, match="placements"):
        scenes.add_chain(vis, T[:1])


@given(dh_robots(), st.integers(0, 2**32 - 1))
@settings(max_examples=100, deadline=None, derandomize=True)
def test_joint_placements_compose_to_fkine(robot, seed):
    """base origins[0] M_0(q_0) ... rests[n-1] tool = fkine(q): the split that URDF and the
    Pinocchio bridge share (fruitarm.kinematics.joint_placements)."""
    from fruitarm.kinematics import joint_placements
    from fruitarm.se3 import transl

    origins, rests = joint_placements(robot)
    q = np.random.default_rng(seed).uniform(-2, 2, robot.n)
    T = robot.base.copy()
    for j in range(robot.n):
        M = transl(0, 0, q[j]) if robot.prismatic[j] else rt2tr(rotz(q[j]), [0, 0, 0])
        T = T @ origins[j] @ M
    np.testing.assert_allclose(T @ rests[-1] @ robot.tool, robot.fkine(q), atol=1e-12)


def test_impossible_robot_is_refused_with_the_findings():
    arm = design_arm(load_fruits("peach")).robot  # the thesis's scaling, a = 1.651 m
    with pytest.raises(ImpossibleInertiaError, match="not physically possible") as err:
        to_urdf(arm)
    msg = str(err.value)
    assert "link 2 (index 1): triangle inequality fails: Iyy - (Ixx + Izz) = 21 kg m^2" in msg
    assert [f.condition for f in err.value.findings] == ["triangle inequality", "pseudo-inertia"]
    assert isinstance(err.value, ValueError)


def test_allow_impossible_writes_it_and_says_so():
    arm = design_arm(load_fruits("peach")).robot
    xml = to_urdf(arm, allow_impossible=True)
    comment = _comment_of(xml)
    assert "WARNING: physically impossible inertial parameters" in comment
    assert "link 2 (index 1): triangle inequality fails" in comment
    assert "WARNING" not in to_urdf(scaled_arm(1.651, inertia=PHYSICAL_INERTIA))
    model = pin.buildModelFromXML(xml)  # what it holds is the robot as given
    q, qd, qdd = _states(arm, np.random.default_rng(8), 50)
    data = model.createData()
    tau_pin = np.array([pin.rnea(model, data, *s).copy() for s in zip(_pin_q(model, q), qd, qdd)])
    assert np.abs(tau_pin - arm.nomotor().rne(q, qd, qdd)).max() < RNE_TOL


def test_frame_only_links_have_zero_mass_inertials():
    """No reader may fill in a default inertial (PyBullet: 1 kg) for base_link or tool."""
    robot = dh_robot([0, 0], [1.0, 1.0], [0, 0], mass=[0.0, 2.0], inertia=[np.zeros((3, 3))] * 2)
    root = ET.fromstring(to_urdf(robot))
    links = {link.get("name"): link for link in root.iter("link")}
    assert links["world"].find("inertial") is None  # the world is no body
    for name in ("base_link", "link1", "tool"):
        inertial = links[name].find("inertial")
        assert inertial is not None and float(inertial.find("mass").get("value")) == 0.0
        assert all(float(v) == 0.0 for v in inertial.find("inertia").attrib.values())
    assert float(links["link2"].find("inertial").find("mass").get("value")) == 2.0
