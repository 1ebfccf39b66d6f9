"""Three engines read the URDF fruitarm writes: Pinocchio, MuJoCo and PyBullet, for the tests and
the book's validation appendix (references to check against, never engines behind the API).

Each engine loads :func:`fruitarm.urdf.to_urdf` of a robot as it is written to a file and
answers two questions on a batch of states: the rigid-body inverse dynamics ``tau(q, qd, qdd)``
(N, n) N m and the pose of the ``tool`` frame (N, 4, 4). :func:`compare_engines` sets them
against fruitarm's ``rne`` and ``fkine``.

What each engine needs to answer the same question:

- **Pinocchio** (``pin.buildModelFromXML``): a ``continuous`` joint is ``(cos q, sin q)`` in its
  configuration; gravity is its default ``(0, 0, -9.81)``, set to ``robot.gravity``.
- **MuJoCo** (``MjModel.from_xml_string``; ``mj_inverse``, ``mj_kinematics``): the URDF's
  ``<mujoco><compiler fusestatic="false" balanceinertia="false" .../>`` keeps ``base_link`` and
  ``tool`` as bodies and the inertias exact; constraints (joint limits) are disabled, the joint
  damping and friction loss URDF's ``<dynamics>`` brings in are zeroed and the armature is 0
  (``armature=True``: the motor inertia ``Jm G^2`` of ``robot.armature``, which URDF cannot
  hold), so ``qfrc_inverse`` is the rigid (or rigid + rotor) inverse dynamics.
- **PyBullet** (``loadURDF(useFixedBase=True, flags=URDF_USE_INERTIA_FROM_FILE)`` in a
  ``DIRECT`` client; ``calculateInverseDynamics``, ``getLinkState(computeForwardKinematics=
  True)``): the wheel is built with ``BT_USE_DOUBLE_PRECISION`` (bullet3 ``setup.py``), so the
  server's multibody, its inverse dynamics and the link states it sends (``double
  m_linkState[7 * MAX_NUM_LINKS]``, ``SendActualStateSharedMemoryStorage`` in
  ``examples/SharedMemory/SharedMemoryCommands.h``) are double. But ``getLinkState``'s link
  *frame* (items 4 and 5, ``worldLinkFramePosition`` / ``Orientation``) is computed on the
  client, in ``b3GetLinkState`` (``examples/SharedMemory/PhysicsClientC_API.cpp``: ``wlf = com
  * inertial.inverse()``), with ``b3Transform`` of ``Bullet3Common``, whose ``b3Scalar`` is
  ``float`` unless ``B3_USE_DOUBLE_PRECISION`` (``src/Bullet3Common/b3Scalar.h``), which the
  wheel does not define: those numbers are exact ``float32`` (~1e-7 m). Items 0-3 (the
  centre-of-mass frame ``linkWorldPosition`` / ``Orientation`` and the local inertial frame)
  are passed through as doubles, so :meth:`PyBulletArm.tool_pose` composes the same product in
  float64 (numpy): the tool frame then agrees with ``fkine`` to ~1e-15 m.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from typing import Any, NamedTuple

import numpy as np

from .pinocchio import load_pinocchio
from .urdf import to_urdf

__all__ = [
    "Agreement",
    "compare_engines",
    "ENGINES",
    "load_mujoco",
    "load_pybullet",
    "mujoco_arm",
    "MujocoArm",
    "pinocchio_arm",
    "PinocchioArm",
    "pybullet_arm",
    "PyBulletArm",
    "random_states",
]

#: The engines :func:`compare_engines` knows.
ENGINES = ("pinocchio", "mujoco", "pybullet")


def load_mujoco():
    """The ``mujoco`` module, imported on first use (a heavy optional dependency)."""
    try:
        import mujoco  # deferred: heavy optional dependency, only for checks
    except ImportError as exc:  # pragma: no cover - mujoco is in requirements.txt
        raise ImportError("fruitarm.engines needs MuJoCo: pip install mujoco") from exc
    return mujoco


@contextlib.contextmanager
def _captured(fd: int):
    """What C code writes to file descriptor ``fd`` (1 or 2) inside the block, into the list
    yielded (one string, appended on exit) instead of the terminal or the notebook."""
    (sys.stdout if fd == 1 else sys.stderr).flush()
    out: list[str] = []
    saved = os.dup(fd)
    try:
        with tempfile.TemporaryFile() as sink:
            os.dup2(sink.fileno(), fd)
            try:
                yield out
            finally:
                os.dup2(saved, fd)
                sink.seek(0)
                out.append(sink.read().decode("utf-8", "replace"))
    finally:
        os.close(saved)


def load_pybullet():
    """The ``pybullet`` module, imported on first use (a heavy optional dependency), without the
    build-time banner its C code prints on import."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    try:
        with _captured(2):
            import pybullet  # deferred: heavy optional dependency, only for checks
    except ImportError as exc:  # pragma: no cover - pybullet is in requirements.txt
        raise ImportError("fruitarm.engines needs PyBullet: pip install pybullet") from exc
    return pybullet


def _pose(R, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _quat_pose(p, quat) -> np.ndarray:
    """The pose (4, 4) of position ``p`` (3,) and unit quaternion ``quat`` (x, y, z, w), in
    float64 (PyBullet's ``getMatrixFromQuaternion`` is float32)."""
    x, y, z, w = np.asarray(quat, dtype=float) / np.linalg.norm(quat)
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    return _pose(R, np.asarray(p, dtype=float))


# ------------------------------------------------------------------------------------ Pinocchio
class PinocchioArm(NamedTuple):
    """A Pinocchio model read from a URDF: ``model``, ``data``, the ``tool`` frame id."""

    model: Any
    data: Any
    tool: int

    def config(self, q) -> np.ndarray:
        """fruitarm's joint vector (n,) as Pinocchio's (nq,): continuous joints as (cos, sin)."""
        out = np.empty(self.model.nq)
        for jm in self.model.joints[1:]:
            if jm.nq == 2:
                out[jm.idx_q : jm.idx_q + 2] = np.cos(q[jm.idx_v]), np.sin(q[jm.idx_v])
            else:
                out[jm.idx_q] = q[jm.idx_v]
        return out

    def inverse(self, q, qd, qdd) -> np.ndarray:
        """``pin.rnea`` (N, n) N m."""
        pin = load_pinocchio()
        m, d = self.model, self.data
        return np.array(
            [pin.rnea(m, d, self.config(a), b, c).copy() for a, b, c in zip(q, qd, qdd)]
        )

    def tool_pose(self, q) -> np.ndarray:
        """World pose of frame ``tool`` (N, 4, 4)."""
        pin = load_pinocchio()
        out = np.empty((len(q), 4, 4))
        for i, qi in enumerate(q):
            pin.framesForwardKinematics(self.model, self.data, self.config(qi))
            out[i] = self.data.oMf[self.tool].homogeneous
        return out


def pinocchio_arm(xml: str, robot) -> PinocchioArm:
    """Pinocchio's model of the URDF ``xml``, gravity ``robot.gravity``."""

    model = load_pinocchio().buildModelFromXML(xml)
    model.gravity.linear = np.array(robot.gravity, dtype=float)
    return PinocchioArm(model, model.createData(), model.getFrameId("tool"))


# --------------------------------------------------------------------------------------- MuJoCo
class MujocoArm(NamedTuple):
    """A MuJoCo model read from a URDF: ``model``, ``data``, the ``tool`` body id."""

    model: Any
    data: Any
    tool: int

    def inverse(self, q, qd, qdd) -> np.ndarray:
        """``mj_inverse``'s ``qfrc_inverse`` (N, n) N m."""
        mj, m, d = load_mujoco(), self.model, self.data
        out = np.empty((len(q), m.nv))
        for i, (a, b, c) in enumerate(zip(q, qd, qdd)):
            d.qpos[:], d.qvel[:], d.qacc[:] = a, b, c
            mj.mj_inverse(m, d)
            out[i] = d.qfrc_inverse
        return out

    def tool_pose(self, q) -> np.ndarray:
        """World pose of body ``tool`` (N, 4, 4), ``mj_kinematics``."""
        mj, m, d = load_mujoco(), self.model, self.data
        out = np.empty((len(q), 4, 4))
        for i, a in enumerate(q):
            d.qpos[:] = a
            mj.mj_kinematics(m, d)
            out[i] = _pose(d.xmat[self.tool].reshape(3, 3), d.xpos[self.tool])
        return out


def mujoco_arm(xml: str, robot, armature: bool = False) -> MujocoArm:
    """MuJoCo's model of the URDF ``xml`` (see the module doc), gravity ``robot.gravity``;
    ``armature=True`` sets ``dof_armature`` to ``robot.armature`` (``Jm G^2``)."""
    mj = load_mujoco()
    m = mj.MjModel.from_xml_string(xml)
    if m.nv != robot.n or m.nq != robot.n:
        raise ValueError(f"MuJoCo read nq={m.nq}, nv={m.nv} from the URDF, robot.n={robot.n}")
    m.opt.gravity[:] = robot.gravity
    m.opt.disableflags |= int(mj.mjtDisableBit.mjDSBL_CONSTRAINT)  # no joint-limit forces
    m.dof_damping[:] = 0.0
    m.dof_frictionloss[:] = 0.0
    m.dof_armature[:] = robot.armature if armature else 0.0
    return MujocoArm(m, mj.MjData(m), mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, "tool"))


# ------------------------------------------------------------------------------------- PyBullet
class PyBulletArm(NamedTuple):
    """A body in its own PyBullet ``DIRECT`` client: ``client``, ``body``, the movable joint
    indices, the ``tool`` link index, and ``messages``: what PyBullet printed while loading the
    file ("" for a clean load; e.g. "Bad inertia tensor properties, setting inertia to zero").
    :meth:`close` disconnects."""

    client: int
    body: int
    joints: tuple
    tool: int
    messages: str = ""

    def inverse(self, q, qd, qdd) -> np.ndarray:
        """``calculateInverseDynamics`` (N, n) N m."""
        pb = load_pybullet()
        return np.array(
            [
                pb.calculateInverseDynamics(
                    self.body, list(a), list(b), list(c), physicsClientId=self.client
                )
                for a, b, c in zip(q, qd, qdd)
            ]
        )

    def _tool_states(self, q):
        """``getLinkState`` of link ``tool`` at each row of ``q`` (forward kinematics run)."""
        pb = load_pybullet()
        for a in q:
            for j, v in zip(self.joints, a):
                pb.resetJointState(self.body, j, float(v), physicsClientId=self.client)
            yield pb.getLinkState(
                self.body, self.tool, computeForwardKinematics=True, physicsClientId=self.client
            )

    def tool_pose(self, q) -> np.ndarray:
        """World pose of link ``tool`` (N, 4, 4), in double precision: the centre-of-mass
        frame and the local inertial frame ``getLinkState`` passes through as doubles,
        composed here (``com @ inv(inertial)``) rather than by PyBullet's client in float32
        (items 4 and 5; see the module doc)."""
        poses = [
            _quat_pose(s[0], s[1]) @ np.linalg.inv(_quat_pose(s[2], s[3]))
            for s in self._tool_states(q)
        ]
        return np.array(poses).reshape(-1, 4, 4)

    def tool_pose_float32(self, q) -> np.ndarray:
        """World pose of link ``tool`` (N, 4, 4) as ``getLinkState`` gives it (items 4 and 5,
        composed by PyBullet's client in float32; see the module doc)."""
        poses = [_quat_pose(s[4], s[5]) for s in self._tool_states(q)]
        return np.array(poses).reshape(-1, 4, 4)

    def close(self) -> None:
        load_pybullet().disconnect(physicsClientId=self.client)


def pybullet_arm(xml: str, robot) -> PyBulletArm:
    """PyBullet's body of the URDF ``xml`` (written to a temporary file: loadURDF reads files)
    in a new ``DIRECT`` client, gravity ``robot.gravity``. Call ``close()`` when done."""
    pb = load_pybullet()
    cid = pb.connect(pb.DIRECT)
    try:
        with tempfile.TemporaryDirectory(prefix="fruitarm-pybullet-") as tmp:
            path = os.path.join(tmp, "robot.urdf")
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(xml)
            with _captured(1) as said, _captured(2) as warned:
                body = pb.loadURDF(
                    path,
                    useFixedBase=True,
                    flags=pb.URDF_USE_INERTIA_FROM_FILE,
                    physicsClientId=cid,
                )
        pb.setGravity(*map(float, robot.gravity), physicsClientId=cid)
        info = [
            pb.getJointInfo(body, i, physicsClientId=cid)
            for i in range(pb.getNumJoints(body, physicsClientId=cid))
        ]
        joints = tuple(i[0] for i in info if i[2] != pb.JOINT_FIXED)
        tool = next(i[0] for i in info if i[12].decode() == "tool")
    except BaseException:
        pb.disconnect(physicsClientId=cid)
        raise
    if len(joints) != robot.n:
        pb.disconnect(physicsClientId=cid)
        raise ValueError(f"PyBullet read {len(joints)} movable joints, robot.n={robot.n}")
    return PyBulletArm(cid, body, joints, tool, "".join(said + warned))


# ------------------------------------------------------------------------------------ comparison
class Agreement(NamedTuple):
    """Max absolute differences of one engine from fruitarm on a batch of states: ``rne`` (N m)
    and ``fkine`` (m, every entry of the 4x4 pose) over ``states`` samples; ``messages``: what
    the engine printed while loading the URDF ("" for a clean load)."""

    engine: str
    rne: float
    fkine: float
    states: int
    messages: str = ""


def random_states(robot, n: int, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` random states (q, qd, qdd), (n, robot.n) each: q uniform within the joint limits
    (clipped to +-pi), qd and qdd standard normal (rad/s, rad/s^2 or m/s, m/s^2)."""
    lo = np.clip(robot.qlim[:, 0], -np.pi, np.pi)
    hi = np.clip(robot.qlim[:, 1], -np.pi, np.pi)
    q = rng.uniform(lo, hi, size=(n, robot.n))
    return q, rng.normal(size=(n, robot.n)), rng.normal(size=(n, robot.n))


def compare_engines(
    robot, q, qd, qdd, engines=ENGINES, allow_impossible: bool = False
) -> list[Agreement]:
    """Each engine on ``to_urdf(robot.nomotor())`` (rigid links: URDF holds no rotor inertia)
    against ``robot.nomotor().rne`` and ``robot.fkine`` on the states (N, n) each."""
    rigid = robot.nomotor()
    xml = to_urdf(rigid, allow_impossible=allow_impossible)
    tau, T = rigid.rne(q, qd, qdd), robot.fkine(q)
    out = []
    for name in engines:
        arm: Any
        if name == "pinocchio":
            arm = pinocchio_arm(xml, robot)
        elif name == "mujoco":
            arm = mujoco_arm(xml, robot)
        elif name == "pybullet":
            arm = pybullet_arm(xml, robot)
        else:
            raise ValueError(f"engines must be among {ENGINES}, got {name!r}")
        try:
            d_tau = float(np.abs(arm.inverse(q, qd, qdd) - tau).max())
            d_T = float(np.abs(arm.tool_pose(q) - T).max())
        finally:
            if name == "pybullet":
                arm.close()
        out.append(Agreement(name, d_tau, d_T, len(q), getattr(arm, "messages", "")))
    return out
