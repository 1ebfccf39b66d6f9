"""Our kinematics and dynamics against Pinocchio at >= 1,000 random states each, to 1e-9."""

import numpy as np
import pinocchio as pin
import pytest

import fruitarm as fa
from fruitarm import dynamics as dy
from fruitarm.pinocchio import fkine_pin, pin_batch, to_pinocchio

N = 1000
TOL = 1e-9


def _odd_robot():
    """A robot that exercises every D-H feature: prismatic joint, offsets, twists, base and
    tool."""
    base = np.eye(4)
    base[:3, :3] = pin.rpy.rpyToMatrix(0.2, -0.3, 0.5)
    base[:3, 3] = [0.1, -0.2, 0.3]
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.05, 0.1]
    return fa.dh_robot(
        alpha=[0.3, -1.0, 0.5, np.pi / 2],
        a=[0.2, 0.3, 0.1, 0.0],
        d=[0.1, 0.0, 0.2, 0.05],
        offset=[0.1, 0.2, -0.3, 0.4],
        joint="RPRR",
        theta=[0, 0.4, 0, 0],
        mass=[1.0, 2.0, 3.0, 0.5],
        com=[[0.1, 0, 0.2], [0, 0.1, 0.1], [0.05, 0.02, 0.1], [0.0, 0.0, 0.03]],
        inertia=[[0.1, 0.2, 0.3, 0.01, 0.02, 0.03]] * 4,
        Jm=[1e-3, 2e-3, 3e-3, 1e-4],
        G=[10, -20, 5, 30],
        base=base,
        tool=tool,
        name="odd",
    )


ROBOTS = {"thesis": fa.puma560(), "consensus": fa.puma560("consensus"), "odd": _odd_robot()}


@pytest.fixture(scope="module", params=list(ROBOTS))
def case(request):
    robot = ROBOTS[request.param]
    rng = np.random.default_rng(1234)
    n = robot.n
    state = dict(
        q=rng.uniform(-np.pi, np.pi, (N, n)),
        qd=rng.normal(0, 2, (N, n)),
        qdd=rng.normal(0, 5, (N, n)),
    )
    return robot, to_pinocchio(robot), to_pinocchio(robot, armature=False), state


def test_fkine(case):
    robot, model, _, s = case
    np.testing.assert_allclose(robot.fkine(s["q"]), fkine_pin(model, s["q"]), atol=TOL, rtol=0)


def test_rne_rigid_links(case):
    robot, _, rigid, s = case
    ours = robot.nomotor().rne(s["q"], s["qd"], s["qdd"])
    np.testing.assert_allclose(
        ours, pin_batch(pin.rnea, rigid, s["q"], s["qd"], s["qdd"]), atol=TOL, rtol=0
    )


def test_rne_with_armature(case):
    robot, model, _, s = case
    ours = robot.nofriction("all").rne(s["q"], s["qd"], s["qdd"])
    np.testing.assert_allclose(
        ours, pin_batch(pin.rnea, model, s["q"], s["qd"], s["qdd"]), atol=TOL, rtol=0
    )


def test_gravload(case):
    robot, model, _, s = case
    ref = pin_batch(pin.computeGeneralizedGravity, model, s["q"])
    np.testing.assert_allclose(robot.gravload(s["q"]), ref, atol=TOL, rtol=0)


def test_inertia(case):
    robot, model, _, s = case
    ref = pin_batch(pin.crba, model, s["q"])
    ref = np.triu(ref) + np.triu(ref, 1).transpose(0, 2, 1)  # crba fills the upper triangle
    np.testing.assert_allclose(robot.inertia(s["q"]), ref, atol=TOL, rtol=0)


def test_accel(case):
    robot, model, _, s = case
    tau = s["qdd"]  # any torques
    ref = pin_batch(pin.aba, model, s["q"], s["qd"], tau)
    np.testing.assert_allclose(
        robot.nofriction("all").accel(s["q"], s["qd"], tau), ref, atol=TOL, rtol=0
    )


def test_coriolis_times_qd_is_pinocchio_nonlinear_minus_gravity(case):
    robot, model, _, s = case
    nle = pin_batch(pin.nonLinearEffects, model, s["q"], s["qd"])
    g = pin_batch(pin.computeGeneralizedGravity, model, s["q"])
    Cqd = np.einsum("nij,nj->ni", robot.coriolis(s["q"], s["qd"]), s["qd"])
    np.testing.assert_allclose(Cqd, nle - g, atol=TOL, rtol=0)
    np.testing.assert_allclose(
        dy.velocity_torques(robot, s["q"], s["qd"]), nle - g, atol=TOL, rtol=0
    )


def test_jacob0(case):
    robot, model, _, s = case
    data = model.createData()
    fid = model.getFrameId("tool")
    for q in s["q"][:200]:
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(robot.jacob0(q), J, atol=TOL, rtol=0)
