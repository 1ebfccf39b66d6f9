"""A recorded meshcat scene of a robot's D-H frames, for the book page a reader can turn around
(the 3-D companion of Figure B-1, after thesis Figure 3-3).

Built on :mod:`fruitarm.viz.meshcat`: the robot as :func:`~fruitarm.viz.meshcat.add_robot` draws
it, and under ``frames/frame<i>`` one triad (red x, green y, blue z) per D-H frame 0..n at the
pose that :func:`fruitarm.kinematics.fkine_all` gives. Static: no animation.
"""

from __future__ import annotations

import numpy as np

from ..kinematics import fkine_all
from . import meshcat as mc
from .meshcat import g  # meshcat.geometry, imported there with pyzmq's warning silenced

__all__ = ["dh_frames_scene"]


def dh_frames_scene(robot, q, scale: float = 0.12, vis=None):
    """Record ``robot`` at ``q`` (n,) rad with a triad of ``scale`` m per D-H frame 0..n.

    vis: a :func:`~fruitarm.viz.meshcat.recorder` (default: a new one). Returns ``vis``; write
    it with :func:`~fruitarm.viz.meshcat.book_animation` or
    :func:`~fruitarm.viz.meshcat.write_page`.
    """
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.n,):
        raise ValueError(f"q must have shape ({robot.n},), got {q.shape}")
    if scale <= 0:
        raise ValueError(f"scale must be > 0 m, got {scale}")
    vis = mc.recorder() if vis is None else vis
    mc.add_robot(vis, robot, q, radius=0.015)
    for i, T in enumerate(fkine_all(robot, q)):
        node = vis["frames"][f"frame{i}"]
        node.set_object(g.triad(scale * (1 + 0.25 * (i % 3))))
        node.set_transform(T)
    reach = float(np.abs(fkine_all(robot, q)[:, :3, 3]).max()) + 0.3
    mc.set_camera(vis, eye=(reach, -reach, 0.8 * reach), target=(0.2, 0.0, 0.2))
    return vis
