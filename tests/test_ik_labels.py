"""The closed-form IK branch labels mean what the Robotics Toolbox's letters mean (issue 12).

The expected branch of every solution is derived here from its own frames (``fkine_all``), never
from the solver's labels:

- right arm: the wrist centre ``w`` lies to the right of the trunk axis z0 for an observer at the
  shoulder facing the reach, ``z0 . (o x w) > 0`` with ``o`` the shoulder offset (the part of ``w``
  along the shoulder axis z1), both measured from the shoulder (origin of frame 1);
- elbow up: the elbow (origin of frame 2) lies on the +z0 side of the line from the shoulder to
  the wrist centre, in the arm's plane (normal z1);
- noflip: joint 6's axis z5 leans along +x4 (``z5 . x4 >= 0``, the Toolbox's ``tr2eul`` middle
  angle in ``[0, pi]``).

The Toolbox's ``ikine6s``/``ikine560`` (MATLAB) and ``ikine_a`` (Python) use these letters with
this meaning: ``'r'`` is ``theta1 = atan2(py, px) + asin(d3 / r)``, which at ``qz`` gives
``theta1 = 0`` with the wrist centre at ``y0 = -D``, right of the trunk facing +x0.
"""

from __future__ import annotations

import numpy as np
import pytest

from fruitarm import QREADY, dh_robot, ikine_all, puma560
from fruitarm.ikine_analytic import BRANCHES, branch_index, ikine_config
from fruitarm.kinematics import fkine, fkine_all

PUMAS = {p: puma560(p) for p in ("thesis", "consensus")}
AMBIGUOUS = 1e-9  # m or m^2: below this a geometric sign is not read


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def geometric_labels(robot, Q) -> np.ndarray:
    """Label ``"shoulder/elbow/wrist"`` of each solution in ``Q`` (..., 6) from its frames, with
    ``"?"`` for a part whose geometric sign is within :data:`AMBIGUOUS` of zero (singular)."""
    Q = np.asarray(Q, dtype=float)
    F = fkine_all(robot, Q.reshape(-1, robot.n)).reshape(Q.shape[:-1] + (robot.n + 1, 4, 4))
    F = np.linalg.inv(robot.base) @ F  # (..., 7, 4, 4), base frame
    o1, z1, x1 = F[..., 1, :3, 3], F[..., 1, :3, 2], F[..., 1, :3, 0]
    w = F[..., 4, :3, 3] - o1  # wrist centre from the shoulder
    e = F[..., 2, :3, 3] - o1  # elbow from the shoulder
    z0 = np.array([0.0, 0.0, 1.0])
    offset = _dot(w, z1)[..., None] * z1
    side = _dot(np.cross(offset, w), z0)
    no_offset = np.abs(_dot(w, z1)) < 1e-12  # D = 0: right is x1 >= 0
    right = np.where(no_offset, _dot(w, x1) >= 0, side > 0)
    sure_side = no_offset | (np.abs(side) > AMBIGUOUS)
    ws, es = w - _dot(w, z1)[..., None] * z1, e - _dot(e, z1)[..., None] * z1  # in the arm plane
    u = ws / np.linalg.norm(ws, axis=-1, keepdims=True)
    height = _dot(es - _dot(es, u)[..., None] * u, z0)  # elbow above the line
    lean = _dot(F[..., 5, :3, 2], F[..., 4, :3, 0])  # z5 . x4
    out = np.empty(np.shape(Q)[:-1], dtype=object)
    for i in np.ndindex(out.shape):
        s = ("right" if right[i] else "left") if sure_side[i] else "?"
        el = ("up" if height[i] > 0 else "down") if abs(height[i]) > AMBIGUOUS else "?"
        wr = ("noflip" if lean[i] >= 0 else "flip") if abs(lean[i]) > AMBIGUOUS else "?"
        out[i] = f"{s}/{el}/{wr}"
    return out


def agrees(label: str, branch: str) -> bool:
    return all(a in ("?", b) for a, b in zip(label.split("/"), branch.split("/")))


def random_poses(robot, n: int, seed: int) -> np.ndarray:
    """Poses (n, 4, 4) reached by random joint vectors, so reachable by construction."""
    rng = np.random.default_rng(seed)
    return fkine(robot, rng.uniform(-np.pi, np.pi, (n, 6)))


@pytest.mark.parametrize("params", PUMAS)
def test_every_branch_label_matches_the_geometry(params):
    robot = PUMAS[params]
    T = random_poses(robot, 500, seed=12)
    Q = ikine_all(robot, T)  # (500, 8, 6)
    assert not np.isnan(Q).any()
    assert np.allclose(fkine(robot, Q.reshape(-1, 6)).reshape(-1, 8, 4, 4), T[:, None], atol=1e-9)
    labels = geometric_labels(robot, Q)
    for k, branch in enumerate(BRANCHES):
        wrong = [i for i in range(len(T)) if not agrees(labels[i, k], branch)]
        assert not wrong, f"row {k} {branch!r}: pose {wrong[0]} is {labels[wrong[0], k]!r}"
        read = sum("?" not in labels[i, k] for i in range(len(T)))
        assert read >= 490, f"row {k}: only {read} of 500 labels were read from the geometry"


@pytest.mark.parametrize("params", PUMAS)
def test_toolbox_letters_select_the_geometric_branch(params):
    robot = PUMAS[params]
    T = random_poses(robot, 200, seed=7)
    for s in "lr":
        for e in "ud":
            for w in "nf":
                q = ikine_config(robot, T, s + e + w)  # (200, 6)
                want = "/".join(
                    (
                        dict(l="left", r="right")[s],
                        dict(u="up", d="down")[e],
                        dict(n="noflip", f="flip")[w],
                    )
                )
                got = geometric_labels(robot, q)
                assert all(agrees(g, want) for g in got), (s + e + w, set(got))


def test_default_configuration_is_the_toolboxs_lun():
    assert branch_index("") == branch_index("lun") == BRANCHES.index("left/up/noflip") == 0
    assert branch_index("r") == BRANCHES.index("right/up/noflip")
    assert branch_index("f") == BRANCHES.index("left/up/flip")
    assert branch_index("RDF") == branch_index("right/down/flip") == 7


def test_zero_pose_is_the_right_arm():
    """At qz the Puma's shoulder offset D puts the wrist centre at y0 = -D, right of the trunk when
    facing +x0: the Toolbox's 'r' formula gives theta1 = atan2(-D, x) + asin(D / r) = 0."""
    robot = PUMAS["thesis"]
    q = ikine_config(robot, fkine(robot, np.zeros(6)), "r")
    assert abs(q[0]) < 1e-12
    assert abs(ikine_config(robot, fkine(robot, np.zeros(6)), "l")[0]) > 1.0


def test_thesis_reach_pose_is_right_down_flip():
    """The thesis's q(36) (chapter 3, from ikine started at qready): theta5 = +0.04 rad > 0, so
    on the Puma 560 (alpha4 = +90 deg) it is flipped, and the arm is the right one."""
    robot = PUMAS["thesis"]
    q36 = np.array([-0.1244, 0.3955, -0.4354, 0.0, 0.0399, 0.1244])
    assert geometric_labels(robot, q36) == "right/down/flip"
    assert geometric_labels(robot, QREADY) == "right/down/?"  # singular wrist at qready


def test_no_shoulder_offset_right_is_the_wrist_on_plus_x1():
    r = dh_robot(
        alpha=[np.pi / 2, 0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0],
        a=[0, 0.43, 0.02, 0, 0, 0],
        d=[0.6, 0, 0, 0.43, 0, 0.05],
        name="no offset",
    )
    q = np.array([0.4, 0.3, -0.2, 0.5, 0.6, 0.1])
    Q = ikine_all(r, fkine(r, q))
    labels = geometric_labels(r, Q)
    assert all(agrees(lab, b) for lab, b in zip(labels, BRANCHES)), labels.tolist()


# ------------------------------------------------------------- per-pose error of ikine_config
def test_out_of_reach_error_counts_the_branches_of_that_pose():
    robot = PUMAS["thesis"]
    ok = fkine(robot, [0.3, -0.6, 0.9, 0.4, 0.7, -0.2])
    far = ok.copy()
    far[:3, 3] *= 10.0
    with pytest.raises(ValueError) as err:
        ikine_config(robot, np.stack([ok, ok, far, ok]), "rdf")
    msg = str(err.value)
    assert "T[2]" in msg and "'rdf'" in msg and "right/down/flip" in msg
    assert "(0 of 8 branches reach it)" in msg
    with pytest.raises(ValueError, match=r"^T is out of reach .*\(0 of 8 branches"):
        ikine_config(robot, far, "lun")
    assert ikine_config(robot, np.stack([ok, ok]), "lun").shape == (2, 6)


def test_error_count_is_per_pose_when_only_some_branches_reach():
    """On Puma geometry both arms see the same ``X^2``, so a pose is reached by all 8 branches or
    by none: the count in the message is of the failing pose (0), not of all poses together
    (40)."""
    robot = PUMAS["consensus"]
    T = random_poses(robot, 5, seed=3)
    far = T[0].copy()
    far[:3, 3] *= 20.0
    batch = np.concatenate([T, far[None]])
    counts = np.count_nonzero(~np.isnan(ikine_all(robot, batch)[..., 0]), axis=1)
    assert counts.tolist() == [8, 8, 8, 8, 8, 0]
    with pytest.raises(ValueError, match=r"T\[5\] .*\(0 of 8 branches reach it\)"):
        ikine_config(robot, batch, "ldn")
