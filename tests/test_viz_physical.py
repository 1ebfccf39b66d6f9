"""Tables and figures of fruitarm.viz.physical draw what they are given, nothing else."""

import numpy as np
import pytest

from fruitarm.designer import load_fruits
from fruitarm.designer.massmodel import link_margins, suspension_threshold, torque_change
from fruitarm.engines import Agreement
from fruitarm.viz import physical


def test_engines_table_rows_and_floor():
    res = {
        "arm": [Agreement("mujoco", 3e-14, 2e-7, 1000), Agreement("pybullet", 2e-9, 5e-7, 1000)]
    }
    t = physical.engines_table(res, "cap", floor=1e-10)
    assert t.header == (
        "model",
        "states",
        "mujoco tau N m",
        "mujoco pose m",
        "pybullet tau N m",
        "pybullet pose m",
    )
    assert t.rows == (("arm", "1000", "< 1e-10", "2.0e-07", "2.0e-09", "5.0e-07"),)
    t = physical.engines_table(res, "cap", floor=1e-10, pose_floor={"pybullet": 1e-6})
    assert t.rows[0][-1] == "< 1e-06" and t.rows[0][3] == "2.0e-07"


def test_torque_change_table_shows_the_largest_change():
    c = torque_change(load_fruits("citrus"))
    t = physical.torque_change_table({"citrus": c}, "cap")
    assert len(t.rows) == 3
    for j, row in enumerate(t.rows):
        assert row[3] == f"{np.nanmax(c.thesis[:, j]):.1f}"
        assert row[5] == f"{c.largest()[j]:.2f}"
        assert row[6] == f"{100 * c.largest_relative()[j]:.1f}"


def test_margin_figure_draws_the_margins():
    a = np.linspace(0.2, 1.0, 9)
    m = {"thesis": link_margins(a), "possible": link_margins(a, inertia="stretch")}
    fig = physical.fig_triangle_margin(a, m, suspension_threshold(), {"citrus": 0.869})
    lines = fig.axes[0].lines
    np.testing.assert_array_equal(lines[0].get_ydata(), m["thesis"])
    np.testing.assert_array_equal(lines[1].get_ydata(), m["possible"])
    assert lines[3].get_xdata()[0] == pytest.approx(suspension_threshold())


def test_torque_change_figure_bars_are_the_relative_changes():
    c = torque_change(load_fruits("citrus"))
    fig = physical.fig_torque_change({"citrus": c})
    heights = np.array([b.get_height() for b in fig.axes[0].patches]).reshape(5, 3)
    np.testing.assert_allclose(heights, 100 * np.nan_to_num(c.relative), rtol=1e-12)
