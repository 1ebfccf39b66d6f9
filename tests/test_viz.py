"""fruitarm.viz: figures draw exactly the arrays they are given, the style leaves no run-dependent
metadata, tables format the data, meshcat scenes are recorded without a server into a
self-contained page, and the live viewer listens on 127.0.0.1 only."""

from __future__ import annotations

import base64
import re

import numpy as np
import pytest
import umsgpack
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

import fruitarm as fa
from fruitarm.io import data_path, read_table
from fruitarm.viz import figures as F
from fruitarm.viz import meshcat as mc
from fruitarm.viz import skeleton as sk
from fruitarm.viz import style, tables

PUMA = fa.puma560()
RNG = np.random.default_rng(20140501)
N = 12
T = np.linspace(0.0, 1.96, N)
Q = RNG.uniform(-1.0, 1.0, (N, 6))


def _lines(ax):
    return [ln for ln in ax.get_lines()]


# ----------------------------------------------------------------------------- style
def test_figure_is_agg_and_unknown_to_pyplot():
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    fig, axes = style.figure(2, 3)
    assert isinstance(fig, Figure) and len(axes) == 6
    assert type(fig.canvas).__name__ == "FigureCanvasAgg"
    assert plt.get_fignums() == before
    with pytest.raises(ValueError, match="nrows"):
        style.figure(0, 1)


@pytest.mark.parametrize("suffix", ["png", "svg", "pdf"])
def test_saved_files_are_reproducible_and_carry_no_dates(tmp_path, suffix):
    a = style.save(F.fig_3_5(T, Q), tmp_path / f"a.{suffix}").read_bytes()
    b = style.save(F.fig_3_5(T, Q), tmp_path / f"b.{suffix}").read_bytes()
    assert a == b
    assert b"Matplotlib version" not in a and b"CreationDate" not in a and b"<dc:date>" not in a
    with pytest.raises(ValueError, match="must end in"):
        style.save(F.fig_3_5(T, Q), tmp_path / "x.jpg")


def test_styled_applies_the_project_rc_only_inside():
    import matplotlib

    before = dict(matplotlib.rcParams)
    fig = F.fig_3_5(T, Q)
    assert fig.axes[0].title.get_fontsize() == style.RC["axes.titlesize"]
    assert dict(matplotlib.rcParams) == before  # the caller's rc is untouched
    with matplotlib.rc_context({"axes.titlesize": 30.0}):
        assert F.fig_3_5(T, Q).axes[0].title.get_fontsize() == style.RC["axes.titlesize"]
        assert matplotlib.rcParams["axes.titlesize"] == 30.0


# ----------------------------------------------------------------------------- figures
@pytest.mark.parametrize("func", [F.fig_3_5, F.fig_3_9])
def test_joint_angle_figures_plot_degrees_of_joints_1_to_3(func):
    fig = func(T, Q)
    (ax,) = fig.axes
    lines = _lines(ax)
    assert [ln.get_label() for ln in lines] == ["Joint 1", "Joint 2", "Joint 3"]
    assert [ln.get_linestyle() for ln in lines] == ["-", "--", "-."]
    for j, ln in enumerate(lines):
        np.testing.assert_array_equal(ln.get_xdata(), T)
        np.testing.assert_allclose(ln.get_ydata(), np.degrees(Q[:, j]), rtol=1e-15)
    assert ax.get_xlabel() == "Time (s)" and ax.get_ylabel() == "Joint Angle (deg)"


def test_fig_3_9_shades_the_pause():
    ax = F.fig_3_9(T, Q, t_goal=(0.5, 1.5)).axes[0]
    spans = [p for p in ax.patches if p.get_label() == "pause at the goal"]
    assert len(spans) == 1
    x0, x1 = spans[0].get_x(), spans[0].get_x() + spans[0].get_width()
    assert (x0, x1) == (0.5, 1.5)


def test_fig_3_8_plots_x_y_z():
    p = RNG.normal(size=(N, 3))
    ax = F.fig_3_8(T, p).axes[0]
    assert [ln.get_label() for ln in _lines(ax)] == ["X", "Y", "Z"]
    for j, ln in enumerate(_lines(ax)):
        np.testing.assert_array_equal(ln.get_ydata(), p[:, j])
    assert ax.get_ylabel() == "Coordinate (m)"


@pytest.mark.parametrize("func", [F.fig_3_7, F.fig_3_10])
def test_trajectory_figures_draw_the_path_in_3d(func):
    p = RNG.normal(size=(N, 3))
    (ax,) = func(p).axes
    assert ax.name == "3d"
    x, y, z = _lines(ax)[0].get_data_3d()
    np.testing.assert_array_equal(np.column_stack([x, y, z]), p)
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("X (m)", "Y (m)", "Z (m)")


def test_fig_3_4_draws_both_poses():
    ready, zero = sk.skeleton(PUMA, fa.QREADY), sk.skeleton(PUMA, fa.QZERO)
    fig = F.fig_3_4(ready, zero)
    assert [ax.get_title() for ax in fig.axes] == ["Ready pose", "Zero pose"]
    for ax, pts in zip(fig.axes, (ready, zero)):
        np.testing.assert_array_equal(np.column_stack(_lines(ax)[0].get_data_3d()), pts)


def test_fig_3_6_draws_initial_final_and_every_fifth_pose():
    pts = sk.skeleton(PUMA, Q)  # (12, 14, 3)
    (ax,) = F.fig_3_6(pts, every=5).axes
    lines = _lines(ax)
    assert len(lines) == len(range(5, N - 1, 5)) + 3  # greys, initial, final, path
    labelled = {ln.get_label(): ln for ln in lines}
    np.testing.assert_array_equal(np.column_stack(labelled["initial pose"].get_data_3d()), pts[0])
    np.testing.assert_array_equal(np.column_stack(labelled["final pose"].get_data_3d()), pts[-1])
    np.testing.assert_array_equal(
        np.column_stack(labelled["end-effector path"].get_data_3d()), pts[:, -1]
    )
    with pytest.raises(ValueError, match="every"):
        F.fig_3_6(pts, every=0)


def test_fig_ikine_all_one_panel_per_solution():
    Q8 = fa.ikine_all(PUMA, PUMA.fkine(Q[0]))
    titles = [f"solution {i}" for i in range(8)]
    fig = F.fig_ikine_all(sk.skeleton(PUMA, Q8), titles, target=PUMA.fkine(Q[0])[:3, 3])
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in visible] == titles
    for ax, q in zip(visible, Q8):
        np.testing.assert_array_equal(
            np.column_stack(_lines(ax)[0].get_data_3d()), sk.skeleton(PUMA, q)
        )
    with pytest.raises(ValueError, match="titles"):
        F.fig_ikine_all(sk.skeleton(PUMA, Q8), titles[:3])


def test_fig_ikine_all_leaves_unreachable_branches_empty():
    pts = np.stack([sk.skeleton(PUMA, Q[0]), np.full((14, 3), np.nan)])
    fig = F.fig_ikine_all(pts, ["reachable", "unreachable"])
    assert len(_lines(fig.axes[0])) == 1 and len(_lines(fig.axes[1])) == 0
    assert not fig.axes[2].get_visible()


def test_fig_4_1_velocity_and_acceleration_of_six_joints():
    qd, qdd = RNG.normal(size=(N, 6)), RNG.normal(size=(N, 6))
    fig = F.fig_4_1(T, qd, qdd)
    assert len(fig.axes) == 2
    for ax, y in zip(fig.axes, (qd, qdd)):
        assert len(_lines(ax)) == 6
        for j, ln in enumerate(_lines(ax)):
            np.testing.assert_array_equal(ln.get_ydata(), y[:, j])
    assert fig.axes[0].get_ylabel() == "Angular velocity (rad/s)"


@pytest.mark.parametrize("func", [F.fig_4_2, F.fig_4_3])
def test_torque_figures(func):
    tau = RNG.normal(size=(N, 6))
    (ax,) = func(T, tau).axes
    assert len(_lines(ax)) == 6 and ax.get_ylabel() == "Torque (N m)"
    np.testing.assert_array_equal(_lines(ax)[1].get_ydata(), tau[:, 1])


def test_fig_4_4_total_against_gravity_for_joints_2_and_3():
    tau, tau_g = RNG.normal(size=(N, 6)), RNG.normal(size=(N, 6))
    fig = F.fig_4_4(T, tau, tau_g)
    assert [ax.get_title() for ax in fig.axes] == ["Joint 2", "Joint 3"]
    for ax, j in zip(fig.axes, (1, 2)):
        total, grav = _lines(ax)
        np.testing.assert_array_equal(total.get_ydata(), tau[:, j])
        np.testing.assert_array_equal(grav.get_ydata(), tau_g[:, j])


def test_fig_4_5_with_and_without_friction():
    d = np.linspace(0.5, 5, 7)
    a, b = RNG.uniform(1, 9, (7, 3)), RNG.uniform(1, 9, (7, 3))
    assert len(_lines(F.fig_4_5(d, a).axes[0])) == 3
    lines = _lines(F.fig_4_5(d, a, b).axes[0])
    assert len(lines) == 6
    np.testing.assert_array_equal(lines[0].get_xdata(), d)
    np.testing.assert_array_equal(lines[1].get_ydata(), b[:, 0])


def test_figures_reject_bad_shapes():
    with pytest.raises(ValueError, match="samples"):
        F.fig_3_5(T[:-1], Q)
    with pytest.raises(ValueError, match="p must be 2-D with 3 columns"):
        F.fig_3_7(Q)


# ----------------------------------------------------------------------------- skeleton
@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.1, 3.1), min_size=6, max_size=6))
def test_skeleton_passes_through_every_frame_origin_and_ends_at_fkine(q):
    pts = sk.skeleton(PUMA, q)
    frames = PUMA.fkine_all(q)
    np.testing.assert_allclose(pts[0::2][:7], frames[:, :3, 3], atol=1e-12)
    np.testing.assert_allclose(pts[-1], PUMA.fkine(q)[:3, 3], atol=1e-12)
    # the elbow of link j is d_j along z_{j-1} from the origin of frame j-1
    elbows = frames[:-1, :3, 3] + PUMA.d[:, None] * frames[:-1, :3, 2]
    np.testing.assert_allclose(pts[1:-1:2], elbows, atol=1e-12)


def test_skeleton_with_a_tool_ends_at_the_tool_point():
    tool = np.eye(4)
    tool[2, 3] = 0.1
    r = PUMA.replace(tool=tool)
    pts = sk.skeleton(r, fa.QREADY)
    np.testing.assert_allclose(pts[-1], r.fkine(fa.QREADY)[:3, 3], atol=1e-12)
    np.testing.assert_allclose(pts[-2], PUMA.fkine(fa.QREADY)[:3, 3], atol=1e-12)


def test_skeleton_rejects_prismatic_joints():
    r = fa.dh_robot(alpha=[0, 0], a=[1, 0], d=[0, 0], joint="RP")
    with pytest.raises(ValueError, match="revolute"):
        sk.link_corners(r)


# ----------------------------------------------------------------------------- tables
def test_dh_table_shows_table_3_1_from_data():
    dh = read_table(data_path("puma560", "dh.csv"))
    t = tables.dh_parameter_table(dh)
    assert t.caption.startswith("Table 3-1.")
    assert [r[1] for r in t.rows] == [("0" if a == 0 else f"{a:.6f}") for a in dh["alpha"]]
    assert (
        t.rows[1][3] == f"{dh['d'][1]:g}" and t.rows[0][1] == f"{dh['alpha'][0]:.6f}"
    )  # Table 3-1's print
    html = t._repr_html_()
    assert "<caption>Table 3-1. D-H parameters of Puma 560.</caption>" in html
    assert html.count("<tr>") == 7


def test_table_escapes_html_and_checks_widths():
    t = tables.Table("a < b & c", ("x",), (("<script>",),))
    assert "&lt;script&gt;" in t._repr_html_() and "a &lt; b &amp; c" in t._repr_html_()
    assert repr(t).splitlines()[0] == "a < b & c"
    with pytest.raises(ValueError, match="row 0 has 2 cells"):
        tables.Table("c", ("x",), (("1", "2"),))


def test_link_tables_list_every_link_value():
    links = read_table(data_path("puma560", "links.csv"))
    assert [r[1] for r in tables.mass_table(links).rows] == [f"{m:.6g}" for m in links["m"]]
    cog = tables.cog_table(links)
    assert len(cog.rows) == 18 and cog.rows[2] == ("1", "Z1", f"{links['rz'][0]:g}")
    inertia = tables.inertia_table(links)
    assert inertia.rows[10] == ("4", "Iyy4", f"{links['Iyy'][3]:.6g}")


def test_comparison_flags_numbers_outside_the_tolerance():
    t = tables.comparison_table("c", ["a", "b"], [1.00004, 2.0001], [1.0, 2.0], [5e-5, 5e-5])
    assert [r[-1] for r in t.rows] == ["yes", "NO"]
    assert t.rows[0][3] == "0.000040"
    with pytest.raises(ValueError, match="same length"):
        tables.comparison_table("c", ["a"], [1, 2], [1, 2], [0, 0])


def test_fmt_never_shows_negative_zero():
    assert tables.fmt(-1e-9) == "0.0000" and tables.fmt(-0.00006) == "-0.0001"


# ----------------------------------------------------------------------------- meshcat
_BLOB = re.compile(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)")


def _commands(html: str) -> list[dict]:
    return [umsgpack.unpackb(base64.b64decode(b)) for b in _BLOB.findall(html)]


def _scene():
    vis = mc.recorder()
    mc.add_robot(vis, PUMA, fa.QREADY)
    mc.animate(vis, PUMA, T, Q)
    mc.add_fruits(vis, [[0.5, 0.6, 0.3], [0.4, -0.2, 0.6]])
    mc.add_canopy(vis, [0.5, 0.5, 0.5], [0.8, 0.8, 0.6])
    mc.add_path(vis, PUMA.fkine(Q)[:, :3, 3])
    mc.set_camera(vis, [1.5, -1.5, 1.0], [0.2, 0.2, 0.2])
    return vis


def test_static_html_holds_the_scene_and_makes_no_network_request():
    html = mc.static_html(_scene())
    cmds = _commands(html)
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    for j in range(1, 7):
        assert f"/meshcat/robot/link{j}/joint" in objects
    assert {
        "/meshcat/fruits/fruit0",
        "/meshcat/fruits/fruit1",
        "/meshcat/canopy",
        "/meshcat/path",
    } <= objects
    transforms = {c["path"]: c["matrix"] for c in cmds if c["type"] == "set_transform"}
    F_ready = sk.link_frames(PUMA, fa.QREADY)
    np.testing.assert_allclose(
        np.reshape(transforms["/meshcat/robot/link3"], (4, 4)).T, F_ready[3], atol=1e-6
    )
    (anim,) = [c for c in cmds if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    assert set(clips) == {f"/meshcat/robot/link{j}" for j in range(7)}
    keys = clips["/meshcat/robot/link6"]["tracks"][0]["keys"]
    np.testing.assert_allclose([k["time"] for k in keys], T - T[0], atol=1e-6)
    assert anim["options"]["repetitions"] >= 1
    # self-contained: the viewer is inlined, nothing is fetched from a network
    assert "MeshCat.Viewer" in html and len(html) > 500_000
    assert not re.search(r'(src|href)\s*=\s*["\']?(https?:)?//', html)
    urls = set(re.findall(r"https?://[^\s\"'<>)]+", html))
    assert all(u.startswith("http://www.w3.org/") for u in urls), urls


def test_static_html_is_reproducible():
    assert mc.static_html(_scene()) == mc.static_html(_scene())


def test_recording_applies_delete_and_replacement_like_the_server():
    vis = mc.recorder()
    mc.add_fruits(vis, [[0, 0, 0], [1, 1, 1]])
    vis["fruits"]["fruit1"].delete()
    mc.add_fruits(vis, [[2, 2, 2]], name="more")
    paths = [c["path"] for c in _commands(mc.static_html(vis)) if c["type"] == "set_object"]
    assert paths == ["/meshcat/fruits/fruit0", "/meshcat/more/fruit0"]


def test_camera_shifts_the_scene_and_places_the_camera():
    vis = mc.recorder()
    mc.set_camera(vis, [1.0, 2.0, 3.0], [0.5, 0.5, 0.5])
    cmds = _commands(mc.static_html(vis))
    cam = [c for c in cmds if c["type"] == "set_property"][0]
    assert cam["path"] == "/Cameras/default/rotated/<object>" and cam["property"] == "position"
    np.testing.assert_allclose(cam["value"], [0.5, 2.5, -1.5])  # y-up frame: (x, z, -y)
    shifts = {
        c["path"]: np.reshape(c["matrix"], (4, 4)).T for c in cmds if c["type"] == "set_transform"
    }
    for path in ("/meshcat", "/Grid", "/Axes"):
        np.testing.assert_allclose(shifts[path][:3, 3], [-0.5, -0.5, -0.5])
    with pytest.raises(ValueError, match="distinct"):
        mc.set_camera(vis, [1, 1, 1], [1, 1, 1])


def test_bad_scene_input_is_rejected():
    vis = mc.recorder()
    mc.add_robot(vis, PUMA, fa.QZERO)
    with pytest.raises(ValueError, match="repetitions"):
        mc.animate(vis, PUMA, T, Q, repetitions=0)
    with pytest.raises(ValueError, match="t must have shape"):
        mc.animate(vis, PUMA, T[:-1], Q)
    with pytest.raises(ValueError, match="increasing"):
        mc.animate(vis, PUMA, T[::-1], Q)
    with pytest.raises(ValueError, match="one pose"):
        mc.add_robot(vis, PUMA, Q)
    with pytest.raises(ValueError, match="ground"):
        mc.add_robot(vis, PUMA, fa.QZERO, ground=0.5)
    with pytest.raises(ValueError, match="shape"):
        mc.add_canopy(vis, [0, 0, 0], [1, 1, 1], shape="cone")
    with pytest.raises(ValueError, match="points"):
        mc.add_fruits(vis, [[0, 0]])


def test_book_animation_writes_the_page_and_an_iframe(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path / "..")  # the page goes where the caller says
    out = mc.book_animation(_scene(), tmp_path / "pages", "demo", "Figure 0-0. A demo & more.")
    assert not (tmp_path / ".." / "_extra").exists()
    page = tmp_path / "pages" / "demo.html"
    assert page.read_text() == mc.static_html(_scene(), title="Figure 0-0. A demo & more.")
    assert 'src="../_animations/demo.html"' in out.data
    assert "<figcaption>Figure 0-0. A demo &amp; more.</figcaption>" in out.data
    with pytest.raises(ValueError, match="name"):
        mc.book_animation(_scene(), tmp_path, "../evil", "x")


def test_static_html_needs_a_recorder():
    class Window:
        pass

    import meshcat

    with pytest.raises(ValueError, match="recorder"):
        mc.static_html(meshcat.Visualizer(window=Window()))


def _listening(pid: int) -> list[str]:
    psutil = pytest.importorskip("psutil")
    proc = psutil.Process(pid)
    return sorted(
        {c.laddr.ip for c in proc.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN}
    )


def test_live_viewer_listens_on_localhost_only():
    try:
        live = mc.live_viewer(timeout=20)
    except RuntimeError as exc:
        pytest.skip(f"the meshcat server could not start here: {exc}")
    try:
        assert live.web_url.startswith("http://127.0.0.1:") and live.zmq_url.startswith(
            "tcp://127.0.0.1:"
        )
        assert _listening(live.process.pid) == ["127.0.0.1"]
        mc.add_robot(live.vis, PUMA, fa.QREADY)  # the server answers commands
    finally:
        live.close()
    assert live.process.poll() is not None
