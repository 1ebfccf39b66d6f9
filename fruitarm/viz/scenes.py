"""Recorded meshcat scenes of the designed arm (thesis chapter 5) for the book: the arm on its
pedestal, its forearm, the fruits, a trunk and a translucent canopy, animated along a pick cycle.

Built on :mod:`fruitarm.viz.meshcat` (links as cylinders from the D-H frames, joints and fruits as
spheres); the designed arm's forearm is its tool transform ``Tz(a)``, which
:func:`~fruitarm.viz.meshcat.add_robot` does not draw, so :func:`add_forearm` adds it. Everything
is in the tree frame of Figure 5-5 (x towards the robot, z up), in metres.
"""

from __future__ import annotations

import numpy as np

from ..designer.coverage import crown  # the canopy's shape lives there (re-exported)
from ..models import puma560
from . import meshcat as mc
from .meshcat import g  # meshcat.geometry, imported there with pyzmq's warning silenced

__all__ = ["add_chain", "add_forearm", "add_trunk", "crown", "pick_scene", "TRUNK"]

#: Colour of the trunk (0xRRGGBB).
TRUNK = 0x8B5A2B


def _along(p1) -> np.ndarray:
    """Pose of a meshcat cylinder (axis: local y, centred) spanning the origin -> ``p1``."""
    return mc._segment_transform(np.zeros(3), np.asarray(p1, dtype=float))


def add_forearm(vis, robot, name: str = "robot", radius: float = 0.03) -> None:
    """A cylinder from the last link's origin to its tool point (the designed arm's forearm),
    under ``{name}/link{n}/forearm`` so that it moves with the link."""
    p = robot.tool[:3, 3]
    if np.linalg.norm(p) < 1e-9:
        raise ValueError("robot.tool has no translation: there is no forearm to draw")
    node = vis[name][f"link{robot.n}"]["forearm"]
    node.set_object(g.Cylinder(float(np.linalg.norm(p)), radius), mc._material(mc.COLORS["link"]))
    node.set_transform(_along(p))


def add_trunk(vis, height: float, radius: float = 0.08, name: str = "trunk") -> None:
    """The tree's trunk: a cylinder on the tree frame's z axis from the ground to ``height`` m."""
    if not (np.isfinite(height) and height > 0):
        raise ValueError(f"height must be > 0 m, got {height!r}")
    vis[name].set_object(g.Cylinder(float(height), radius), mc._material(TRUNK))
    vis[name].set_transform(_along([0.0, 0.0, float(height)]))


def pick_scene(design, cycle, canopy: str = "crown", points=None, hedge=None, camera=None):
    """A recorder (:func:`fruitarm.viz.meshcat.recorder`) holding ``design``'s arm animated along
    ``cycle`` (a :class:`~fruitarm.designer.PickCycle`), the fruits ``points`` (default the
    design's five), a trunk and a canopy: ``"crown"`` (an ellipsoid around the fruits), ``"hedge"``
    (a box: ``hedge = (depth, width, height)`` m behind the plane x = 0) or ``"none"``.
    camera: ``(eye, target)`` (3,) m each; default looks at the arm and the tree from the side.
    """
    robot = design.robot
    P = design.points() if points is None else np.atleast_2d(np.asarray(points, dtype=float))
    radius = 0.03 * max(design.a / puma560().a[1], 1.0) ** 0.5  # thicker than the Puma's
    vis = mc.recorder()
    mc.add_robot(vis, robot, cycle.q[0], ground=0.0, radius=radius)
    add_forearm(vis, robot, radius=radius)
    mc.add_fruits(vis, P, radius=0.06)
    if canopy == "crown":
        center, size = crown(P)
        add_trunk(vis, max(center[2] - size[2] / 2, 0.3))
        mc.add_canopy(vis, center, size, shape="ellipsoid", opacity=0.18)
    elif canopy == "hedge":
        if hedge is None:
            raise ValueError("canopy='hedge' needs hedge=(depth, width, height) in m")
        depth, width, height = (float(x) for x in hedge)
        mc.add_canopy(
            vis, [-depth / 2, 0.0, height / 2], [depth, width, height], shape="box", opacity=0.18
        )
    elif canopy != "none":
        raise ValueError(f"canopy must be 'crown', 'hedge' or 'none', got {canopy!r}")
    mc.animate(vis, robot, cycle.t, cycle.q)
    if camera is None:
        mid = np.array([design.d / 2, 0.0, design.b * 0.8])
        span = max(design.d, 2 * design.a, 1.0)
        camera = (mid + np.array([0.45 * span, -0.95 * span, 0.3 * span]), mid)
    mc.set_camera(vis, eye=camera[0], target=camera[1])
    return vis


def add_chain(vis, placements, name: str = "chain", radius: float = 0.025) -> None:
    """A kinematic chain from computed frame poses (K, 4, 4) m (e.g. the links of a URDF as a
    parser places them, :func:`fruitarm.pinocchio.urdf_placements`): a sphere and a triad at
    each frame origin, a cylinder between consecutive distinct origins."""
    T = np.asarray(placements, dtype=float)
    if T.ndim != 3 or T.shape[1:] != (4, 4) or len(T) < 2 or not np.all(np.isfinite(T)):
        raise ValueError(f"placements must be finite (K, 4, 4) poses, K >= 2, got {T.shape}")
    root = vis[name]
    for k, Tk in enumerate(T):
        node = root[f"frame{k}"]
        node.set_object(g.Sphere(1.3 * radius), mc._material(mc.COLORS["joint"]))
        node.set_transform(Tk)
        node["triad"].set_object(g.triad(4 * radius))
    origins = T[:, :3, 3]
    for k in range(len(T) - 1):
        p0, p1 = origins[k], origins[k + 1]
        length = float(np.linalg.norm(p1 - p0))
        if length > 1e-9:
            seg = root[f"segment{k}"]
            seg.set_object(g.Cylinder(length, radius), mc._material(mc.COLORS["link"]))
            seg.set_transform(mc._segment_transform(p0, p1))
