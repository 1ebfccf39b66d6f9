"""Figure functions of chapter 5 draw what they are given."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from fruitarm.designer import design_arm, load_fruits
from fruitarm.thesis.ch5 import (
    reproduce_table_5_1,
    reproduce_table_5_2,
    thesis_table_5_1,
    thesis_table_5_2,
)
from fruitarm.viz import figures_designer as F
from fruitarm.viz import style


@pytest.fixture(scope="module")
def citrus():
    d = design_arm(load_fruits("citrus"))
    return d, d.pick_cycle()


@pytest.mark.parametrize("fig", (F.fig_5_9, F.fig_5_11))
def test_pick_figures_plot_the_cycle(citrus, fig):
    d, c = citrus
    f = fig(c)
    assert isinstance(f, Figure)
    ik, idyn = f.axes
    assert ik.get_title() == "Inverse Kinematics" and idyn.get_title() == "Inverse Dynamics"
    for j in range(3):
        assert np.allclose(ik.lines[j].get_ydata(), np.degrees(c.q_ik[:, j]))
        assert np.allclose(idyn.lines[j].get_xdata(), c.t)
        assert np.allclose(idyn.lines[j].get_ydata(), c.tau[:, j])
    with pytest.raises(TypeError, match="expected a PickCycle"):
        fig(d)  # the figures draw the cycle they are given and compute none


def test_fig_5_13_and_5_15_draw_tables():
    t1, t2 = reproduce_table_5_1(), reproduce_table_5_2()
    f = F.fig_5_13(t1, thesis_table_5_1())
    line = f.axes[0].lines[2]  # joint 2 (joint 1 and its thesis markers first)
    order = np.argsort(t1.a)
    assert np.allclose(line.get_ydata(), t1.torque.max(axis=1)[order, 1])
    f = F.fig_5_15(t2, thesis_table_5_2())
    assert np.allclose(f.axes[0].lines[0].get_ydata(), t2.torque[np.argsort(t2.height), 0])
    assert np.allclose(f.axes[0].lines[1].get_ydata(), thesis_table_5_2()["j2"])


def test_fig_5_6_extended_arm_has_length_2a():
    d = design_arm(load_fruits("hedge"))
    f = F.fig_5_6(d, d.extended_poses())
    ext = [ln for ln in f.axes[0].lines if ln.get_linestyle() == "--"]
    assert len(ext) == 2
    for ln in ext:
        x, z = ln.get_xdata(), ln.get_ydata()
        tip = np.array([x[-1], z[-1]])
        assert np.linalg.norm(tip - [d.d, d.b]) == pytest.approx(2 * d.a, rel=1e-9)


def test_fig_arm_3d_and_save(tmp_path):
    d = design_arm(load_fruits("peach"))
    f = F.fig_arm_3d(d, d.reach.q)
    assert len(f.axes) == 1 and f.axes[0].name == "3d"
    p = style.save(f, tmp_path / "arm.png")
    assert p.read_bytes()[:4] == b"\x89PNG"
