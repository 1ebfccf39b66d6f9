"""Bridge to Pinocchio, the trusted reference our numbers are checked against (never an engine
behind the API).

:func:`to_pinocchio` builds a ``pin.Model`` directly from the D-H and inertial parameters (no
URDF):
joint j is a revolute (``RZ``) or prismatic (``PZ``) joint about ``z_{j-1}``, placed at D-H frame
j-1 turned by the joint offset; the constant rest of the D-H transform, ``Tz(d) Tx(a) Rx(alpha)``
(``Tx(a) Rx(alpha)`` for a prismatic joint), carries link j's inertia and the next joint. The
motor inertia ``G^2 Jm`` goes into ``model.armature``, which Pinocchio's ``rnea``, ``crba`` and
``aba`` apply; Pinocchio models no joint friction, so friction is compared separately.
"""

from __future__ import annotations

import numpy as np

from .kinematics import joint_placements

__all__ = ["fkine_pin", "load_pinocchio", "pin_batch", "to_pinocchio", "urdf_placements"]


def load_pinocchio():
    """The ``pinocchio`` module, imported on first use (a heavy optional dependency)."""
    try:
        import pinocchio as pin  # deferred: heavy optional dependency, only for checks
    except ImportError as exc:  # pragma: no cover - pin is in requirements.txt
        raise ImportError("fruitarm.pinocchio needs Pinocchio: pip install pin") from exc
    return pin


def to_pinocchio(robot, armature: bool = True):
    """A ``pin.Model`` of ``robot``; frame ``"tool"`` is the end effector (tool transform
    included).

    ``armature=False`` leaves ``model.armature`` zero (rigid links only).
    """
    pin = load_pinocchio()
    model = pin.Model()
    model.name = robot.name
    origins, rests = joint_placements(robot)
    origins[0] = robot.base @ origins[0]
    parent = 0
    for j in range(robot.n):
        jm = pin.JointModelPZ() if robot.prismatic[j] else pin.JointModelRZ()
        placement, rest = pin.SE3(origins[j]), pin.SE3(rests[j])
        lo, hi = robot.qlim[j]
        jid = model.addJoint(
            parent,
            jm,
            placement,
            f"joint{j + 1}",
            np.array([1e6]),
            np.array([1e6]),
            np.array([lo]),
            np.array([hi]),
        )
        inertia = pin.Inertia(
            float(robot.mass[j]), robot.com[j].copy(), robot.link_inertia[j].copy()
        )
        model.appendBodyToJoint(jid, rest.act(inertia), pin.SE3.Identity())
        model.addFrame(pin.Frame(f"link{j + 1}", jid, 0, rest, pin.FrameType.OP_FRAME))
        parent = jid
    model.addFrame(
        pin.Frame("tool", parent, 0, pin.SE3(rests[-1] @ robot.tool), pin.FrameType.OP_FRAME)
    )
    model.gravity.linear = robot.gravity.copy()  # world frame, where the base is placed
    if armature:
        model.armature = robot.armature.copy()
    return model


def pin_batch(fun, model, *arrays) -> np.ndarray:
    """Apply a Pinocchio algorithm ``fun(model, data, *row)`` sample by sample (a Python loop).

    Used by the tests and the benchmarks as the reference; arrays are (N, n).
    """
    data = model.createData()
    return np.array([np.array(fun(model, data, *row)).copy() for row in zip(*arrays)])


def fkine_pin(model, q: np.ndarray) -> np.ndarray:
    """Tool pose from Pinocchio for q (N, n) -> (N, 4, 4)."""
    pin = load_pinocchio()
    data = model.createData()
    fid = model.getFrameId("tool")
    out = np.empty((len(q), 4, 4))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(model, data, qi)
        out[i] = data.oMf[fid].homogeneous
    return out


def urdf_placements(urdf_xml: str, q) -> tuple[list[str], np.ndarray]:
    """Read a URDF with Pinocchio's parser and place its links at joint angles ``q`` (n,) rad:
    ``(names, T)``, the body frames in the file's order and their world poses (K, 4, 4) m.

    A ``continuous`` joint (two configuration entries in Pinocchio, cos and sin) takes its angle
    from ``q`` like the others. This is the arm as any simulator reading the file sees it.

    >>> from fruitarm import puma560, qready
    >>> from fruitarm.urdf import to_urdf
    >>> names, T = urdf_placements(to_urdf(puma560()), qready())
    >>> names[-1], bool(np.allclose(T[-1], puma560().fkine(qready()), atol=1e-12))
    ('tool', True)
    """
    pin = load_pinocchio()
    model = pin.buildModelFromXML(urdf_xml)
    q = np.asarray(q, dtype=float)
    if q.shape != (model.nv,):
        raise ValueError(f"q must have shape ({model.nv},) for this URDF, got {q.shape}")
    qp = np.zeros(model.nq)
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq == 2:  # continuous: (cos, sin) of the angle
            qp[jm.idx_q : jm.idx_q + 2] = np.cos(q[jm.idx_v]), np.sin(q[jm.idx_v])
        else:
            qp[jm.idx_q] = q[jm.idx_v]
    data = model.createData()
    pin.framesForwardKinematics(model, data, qp)
    ids = [i for i, f in enumerate(model.frames) if f.type == pin.FrameType.BODY]
    return ([model.frames[i].name for i in ids], np.array([data.oMf[i].homogeneous for i in ids]))
