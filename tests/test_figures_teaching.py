"""The teaching diagrams of fruitarm.viz.figures_teaching read back: one triad per D-H frame at
the origin that fkine_all gives, the labels x_i, z_i, a_i, d_i, alpha_i, the p* and r* vectors
between the right points, and the designer's a, b, d."""

from __future__ import annotations

import numpy as np
import pytest

import fruitarm as fa
from fruitarm.kinematics import fkine_all
from fruitarm.models import QREADY, puma560
from fruitarm.viz import figures_teaching as ft


def _texts(fig):
    return [t.get_text() for ax in fig.axes for t in ax.texts]


def _triads(ax):
    """{frame index: {axis name: (start, end)}} from the gid'd lines."""
    out = {}
    for line in ax.get_lines():
        gid = line.get_gid() or ""
        if gid.startswith("frame"):
            i, name = gid[5:].split("-")
            data = line.get_data_3d() if hasattr(line, "get_data_3d") else line.get_data()
            out.setdefault(int(i), {})[name] = np.asarray(data, dtype=float)
    return out


@pytest.mark.parametrize("q", [QREADY, np.array([0.3, -0.5, 0.4, 0.2, 0.6, 0.1])])
def test_fig_b_1_has_a_triad_at_every_dh_origin(q):
    robot = puma560()
    fig = ft.fig_b_1(robot, q)
    triads = _triads(fig.axes[0])
    F = fkine_all(robot, q)
    assert sorted(triads) == list(range(robot.n + 1))
    for i, axes in triads.items():
        assert sorted(axes) == ["x", "y", "z"]
        for k, name in enumerate("xyz"):
            start, end = axes[name][:, 0], axes[name][:, 1]
            assert np.allclose(start, F[i, :3, 3], atol=1e-12)
            direction = (end - start) / np.linalg.norm(end - start)
            assert np.allclose(direction, F[i, :3, k], atol=1e-9)
    texts = _texts(fig)
    for i in range(robot.n + 1):
        assert f"$x_{{{i}}}$" in texts and f"$z_{{{i}}}$" in texts
    assert any(t.strip().startswith("$a_{2}$=0.4318") for t in texts)
    assert any(t.strip().startswith("$d_{4}$=0.4318") for t in texts)
    assert any("$\\alpha_{1}$ = +90°" in t for t in texts)


def test_fig_b_1_rejects_a_wrong_joint_vector():
    with pytest.raises(ValueError, match="q must have shape"):
        ft.fig_b_1(puma560(), np.zeros(3))


def test_fig_b_2_draws_pstar_and_rstar_between_the_right_points():
    arm = fa.dh_robot([0, 0], [1.0, 0.8], [0, 0], mass=[2, 1.5], com=[(-0.5, 0, 0), (-0.4, 0, 0)])
    q = np.array([0.5, 0.7])
    fig = ft.fig_b_2(arm, q)
    ax = fig.axes[0]
    F = fkine_all(arm, q)
    arrows = [(np.asarray(a.xy), np.asarray(a.xyann)) for a in ax.texts if hasattr(a, "xyann")]
    for i in (1, 2):
        com = F[i, :3, :3] @ arm.com[i - 1] + F[i, :3, 3]
        assert any(
            np.allclose(tip, F[i, :2, 3]) and np.allclose(tail, F[i - 1, :2, 3])
            for tip, tail in arrows
        )
        assert any(
            np.allclose(tip, com[:2]) and np.allclose(tail, F[i, :2, 3]) for tip, tail in arrows
        )
        dot = [ln for ln in ax.get_lines() if ln.get_gid() == f"com{i}"][0]
        assert np.allclose(np.ravel(dot.get_data()), com[:2])
    texts = _texts(fig)
    assert {"  $p^*_{1}$", "  $p^*_{2}$", "$r^*_{1}$  ", "$r^*_{2}$  "} <= set(texts)
    assert sorted(_triads(ax)) == [0, 1, 2]


def test_fig_b_3_marks_a_b_d_and_the_tree_frame():
    from fruitarm.designer import design_arm, load_fruits

    peach = design_arm(load_fruits("peach"))
    fig = ft.fig_b_3(
        peach.robot, peach.qready, peach.a, peach.b, peach.d, peach.points(), peach.names
    )
    ax = fig.axes[0]
    texts = [t.strip() for t in _texts(fig)]
    assert {"a", "b", "d", "$x_{0}$", "$z_{0}$"} <= set(texts)
    assert set(peach.names) <= set(texts)
    assert "a = 1.651 m, b = 1.184 m, d = 1.770 m" in ax.get_title()
    pedestal = [ln for ln in ax.get_lines() if ln.get_label() == "pedestal"][0]
    assert np.allclose(pedestal.get_data(), [[peach.d, peach.d], [0, peach.b]])


def test_dh_frames_scene_has_a_triad_at_every_dh_frame():
    import base64
    import re

    import umsgpack

    from fruitarm.viz import meshcat as mc
    from fruitarm.viz import scenes_teaching

    robot, q = puma560(), QREADY
    html = mc.static_html(scenes_teaching.dh_frames_scene(robot, q))
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    cmds = [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
    triads = {c["path"] for c in cmds if c["type"] == "set_object" and "/frames/" in c["path"]}
    assert triads == {f"/meshcat/frames/frame{i}" for i in range(robot.n + 1)}
    poses = {
        c["path"]: np.reshape(c["matrix"], (4, 4)).T for c in cmds if c["type"] == "set_transform"
    }
    F = fkine_all(robot, q)
    for i in range(robot.n + 1):
        assert np.allclose(poses[f"/meshcat/frames/frame{i}"], F[i], atol=1e-6)
    assert "/meshcat/robot/link6/joint" in {c["path"] for c in cmds if c["type"] == "set_object"}
    assert "set_animation" not in {c["type"] for c in cmds}


def test_fig_3_4_carries_a_triad_per_frame_and_joint_labels():
    """Figure 3-4 with frames: every D-H frame's triad at its fkine_all origin, J1 ... J6."""
    from fruitarm.kinematics import fkine_all
    from fruitarm.viz import figures, skeleton

    puma = fa.puma560()
    poses = (fa.QREADY, fa.QZERO)
    fig = figures.fig_3_4(
        *(skeleton.skeleton(puma, q) for q in poses), frames=[fkine_all(puma, q) for q in poses]
    )
    for ax, q in zip(fig.axes, poses):
        F = fkine_all(puma, q)
        x_lines = {ln.get_gid(): ln for ln in ax.lines if (ln.get_gid() or "").endswith("-x")}
        assert len(x_lines) == puma.n + 1
        for i in range(puma.n + 1):
            xs, ys, zs = x_lines[f"frame{i}-x"].get_data_3d()
            np.testing.assert_allclose([xs[0], ys[0], zs[0]], F[i, :3, 3], atol=1e-12)
        assert {t.get_text() for t in ax.texts} >= {f"J{j}" for j in range(1, puma.n + 1)}
    with pytest.raises(ValueError, match="frames"):
        figures.fig_3_4(
            skeleton.skeleton(puma, fa.QZERO),
            skeleton.skeleton(puma, fa.QZERO),
            frames=[fkine_all(puma, fa.QZERO)],
        )
