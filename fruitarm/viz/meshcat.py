"""3-D scenes and animations of D-H robots with meshcat: links as cylinders from the D-H frames,
joints as spheres, fruits as spheres, a simple canopy; a joint trajectory as a meshcat animation.

Two kinds of viewer, both plain :class:`meshcat.Visualizer` objects passed to every function (no
global viewer):

- :func:`recorder` - no server and no socket at all: its window records the commands into a scene
  tree, and :func:`static_html` turns the tree into one self-contained HTML page (three.js and the
  scene inlined, about 0.9 MB) that plays offline. This is what the book embeds.
- :func:`live_viewer` (from :mod:`fruitarm.viz.live`) - the meshcat server for live use in
  JupyterLab, with both its ZeroMQ socket and its web server bound to 127.0.0.1 only (the stock
  ``meshcat.Visualizer()`` serves on all interfaces; never start it that way).

Recorded pages are reproducible: meshcat's random object ids are replaced by ids numbered in the
order objects are created, and floats are rounded to 1e-6 (m, rad), so the same scene gives the
same bytes. Coordinates are the robot's base frame (z up), in metres.
"""

from __future__ import annotations

import base64
import html
import re
import warnings
from pathlib import Path

import numpy as np
import umsgpack

with warnings.catch_warnings():  # meshcat imports pyzmq's deprecated zmq.eventloop.ioloop
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    import meshcat.geometry as g
    from meshcat.animation import Animation
    from meshcat.servers.tree import SceneTree, find_node, walk

from ..checks import joints
from .live import LiveViewer, live_viewer  # noqa: F401  (re-exported: the live viewer)
from .skeleton import link_corners, link_frames

__all__ = [
    "add_canopy",
    "add_fruits",
    "add_path",
    "add_robot",
    "animate",
    "book_animation",
    "BOOK_PAGES",
    "BOOK_PAGES_URL",
    "COLORS",
    "recorder",
    "RecordingWindow",
    "set_camera",
    "set_pose",
    "static_html",
    "write_page",
]

#: Colours (0xRRGGBB) of the scene elements.
COLORS = {
    "link": 0xE69F00,
    "joint": 0x404040,
    "tool": 0x0072B2,
    "fruit": 0xFF7F0E,
    "canopy": 0x2E8B57,
    "path": 0xD55E00,
    "pedestal": 0x808080,
}

_UUID = re.compile(r"^[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}$")
_VIEWER_JS = Path(meshcat.__file__).resolve().parent / "viewer" / "dist" / "main.min.js"


# ----------------------------------------------------------------------------- recording
class RecordingWindow:
    """A meshcat window that keeps the commands in a scene tree instead of sending them.

    It applies commands exactly as meshcat's server does (``set_object`` replaces a node's object
    and clears its properties, ``delete`` removes a subtree, the last animation wins), so
    :meth:`get_scene` yields what the server's ``static_html`` would.
    """

    def __init__(self):
        self.tree = SceneTree()
        self._ids: dict[str, str] = {}

    def _canonical(self, x):
        if isinstance(x, dict):
            return {k: self._canonical(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [self._canonical(v) for v in x]
        if isinstance(x, (bool, np.bool_)):
            return bool(x)
        if isinstance(x, (int, np.integer)):
            return int(x)
        if isinstance(x, (float, np.floating)):
            return round(float(x), 6) + 0.0
        if isinstance(x, str) and _UUID.match(x):
            return self._ids.setdefault(x, f"00000000-0000-4000-8000-{len(self._ids):012d}")
        return x

    def send(self, command) -> None:
        data = self._canonical(command.lower())
        blob = umsgpack.packb(data)
        kind = data["type"]
        path = [p for p in data["path"].split("/") if p]
        if kind == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = SceneTree()
            return
        node = find_node(self.tree, path)
        if kind == "set_object":
            node.object, node.properties = blob, []
        elif kind == "set_transform":
            node.transform = blob
        elif kind == "set_property":
            node.properties.append(blob)
        elif kind == "set_animation":
            node.animation = blob
        else:
            raise ValueError(f"command type {kind!r} cannot be recorded")

    def blobs(self) -> list[bytes]:
        """The recorded commands in replay order (objects, properties, transforms, animations)."""
        out = []
        for node in walk(self.tree):
            out += [node.object] if node.object is not None else []
            out += node.properties
            out += [node.transform] if node.transform is not None else []
            out += [node.animation] if node.animation is not None else []
        return out

    def get_scene(self, title: str = "fruitarm") -> str:
        """The recorded scene as one self-contained HTML page (no external requests)."""
        commands = "".join(
            'fetch("data:application/octet-binary;base64,%s").then(r => r.arrayBuffer())'
            ".then(b => viewer.handle_command_bytearray(new Uint8Array(b)));\n"
            % base64.b64encode(b).decode("ascii")
            for b in self.blobs()
        )
        return _PAGE.format(
            title=html.escape(title), js=_VIEWER_JS.read_text(encoding="utf-8"), commands=commands
        )

    def close(self) -> None:
        """Nothing to close (for symmetry with meshcat's window)."""


_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title><link rel="icon" href="data:,">
<style>body {{margin: 0;}} #meshcat-pane {{width: 100vw; height: 100vh; overflow: hidden;}}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
{commands}</script>
</body>
</html>
"""


def recorder() -> meshcat.Visualizer:
    """A meshcat Visualizer that only records (no server, no network); see :func:`static_html`."""
    return meshcat.Visualizer(window=RecordingWindow())


def static_html(vis: meshcat.Visualizer, title: str = "fruitarm") -> str:
    """The scene recorded by ``vis`` (from :func:`recorder`) as a self-contained HTML page."""
    if not isinstance(vis.window, RecordingWindow):
        raise ValueError(
            f"vis must come from recorder(), got a viewer with window {type(vis.window).__name__}"
        )
    return vis.window.get_scene(title=title)


def write_page(vis: meshcat.Visualizer, path: str | Path, title: str = "fruitarm") -> Path:
    """Write :func:`static_html` of ``vis`` to ``path`` (folders created). Returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(static_html(vis, title=title), encoding="utf-8")
    return path


#: Where the book's notebooks (run from ``book/``) have :func:`book_animation` write pages;
#: ``_config.yml`` copies ``book/_extra`` to the root of ``_build/html`` (``html_extra_path``).
BOOK_PAGES = Path("_extra") / "_animations"
#: The same folder seen from a chapter page ``_build/html/book/<chapter>.html``.
BOOK_PAGES_URL = "../_animations"


def book_animation(vis, folder: str | Path, name: str, caption: str, height: int = 480):
    """Write the recorded scene as the page ``{folder}/{name}.html`` and return an IPython HTML
    figure that shows it in an iframe (``../_animations/{name}.html``) with ``caption`` below.

    The book's notebooks pass ``folder=BOOK_PAGES`` (``_extra/_animations`` of ``book/``), which
    the book build copies to ``_build/html/_animations/``, where the iframe finds it from a
    chapter page. In JupyterLab the iframe cannot reach that URL: use :func:`live_viewer` there.
    """
    if not re.fullmatch(r"[A-Za-z0-9_-]+", name):
        raise ValueError(f"name must be letters, digits, '_' or '-', got {name!r}")
    from IPython.display import HTML  # deferred: IPython only in a notebook

    write_page(vis, Path(folder) / f"{name}.html", title=caption)
    cap = html.escape(caption, quote=True)
    return HTML(
        f'<figure class="fruitarm-animation">\n<iframe src="{BOOK_PAGES_URL}/{name}.html" '
        f'title="{cap}" width="100%" height="{int(height)}" style="border: 1px solid #ccc">'
        f"</iframe>\n<figcaption>{cap}</figcaption>\n</figure>"
    )


# ----------------------------------------------------------------------------- geometry
def _segment_transform(p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """Pose of a meshcat cylinder (axis = local y, centred) that spans p0 -> p1."""
    v = p1 - p0
    u = v / np.linalg.norm(v)
    y = np.array([0.0, 1.0, 0.0])
    c = float(y @ u)
    if c < -1 + 1e-12:
        R = np.diag([1.0, -1.0, -1.0])
    else:
        k = np.cross(y, u)
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        R = np.eye(3) + K + K @ K / (1 + c)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, (p0 + p1) / 2
    return T


def _material(color: int, opacity: float = 1.0):
    return g.MeshLambertMaterial(color=color, opacity=opacity)


def add_robot(
    vis,
    robot,
    q,
    name: str = "robot",
    radius: float = 0.03,
    ground: float | None = None,
    color: int = COLORS["link"],
) -> None:
    """Draw ``robot`` at pose ``q`` (n,) rad under ``vis[name]``.

    Each link ``j`` is a node ``{name}/link{j}`` placed at frame ``j`` and holding its two D-H
    segments (cylinders of ``radius`` m) and a sphere for joint ``j``; ``{name}/link0`` is the
    base frame. ``ground`` (world z in m) adds a pedestal from the base down to the ground.
    """
    qa, single = joints(q, robot.n)
    if not single:
        raise ValueError(f"q must be one pose of shape ({robot.n},), got {np.shape(q)}")
    if radius <= 0:
        raise ValueError(f"radius must be > 0 m, got {radius}")
    corners = link_corners(robot)
    root = vis[name]
    base = root["link0"]
    base["joint"].set_object(g.Sphere(1.4 * radius), _material(COLORS["joint"]))
    if ground is not None:
        h = float(robot.base[2, 3] - ground)
        if h <= 0:
            raise ValueError(f"ground z={ground} m must be below the base z={robot.base[2, 3]} m")
        ped = base["pedestal"]
        ped.set_object(g.Cylinder(h, 2.0 * radius), _material(COLORS["pedestal"]))
        ped.set_transform(_segment_transform(np.array([0, 0, -h]), np.zeros(3)))
    for j in range(robot.n):
        node = root[f"link{j + 1}"]
        node["joint"].set_object(g.Sphere(1.3 * radius), _material(COLORS["joint"]))
        node["joint"].set_transform(_translation(corners[j, 0]))
        for k, (p0, p1) in enumerate(
            ((corners[j, 0], corners[j, 1]), (corners[j, 1], corners[j, 2]))
        ):
            length = float(np.linalg.norm(p1 - p0))
            if length > 1e-9:
                seg = node[f"segment{k}"]
                seg.set_object(g.Cylinder(length, radius), _material(color))
                seg.set_transform(_segment_transform(p0, p1))
    tool = root[f"link{robot.n}"]["tool"]
    tool.set_object(g.triad(4 * radius))
    tool.set_transform(robot.tool)
    tool["tip"].set_object(g.Sphere(0.8 * radius), _material(COLORS["tool"]))
    set_pose(vis, robot, qa[0], name=name)


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def set_pose(vis, robot, q, name: str = "robot") -> None:
    """Move the robot drawn by :func:`add_robot` to pose ``q`` (n,) rad."""
    F = link_frames(robot, q)
    if F.ndim != 3:
        raise ValueError(f"q must be one pose of shape ({robot.n},), got {np.shape(q)}")
    for j in range(robot.n + 1):
        vis[name][f"link{j}"].set_transform(F[j])


def animate(
    vis, robot, t, q, name: str = "robot", repetitions: int = 1000, play: bool = True
) -> None:
    """Animate the robot drawn by :func:`add_robot` along the joint trajectory ``q`` (N, n) rad at
    times ``t`` (N,) s (increasing). meshcat plays nothing with ``repetitions=0``.
    """
    t = np.asarray(t, dtype=float)
    qa, _ = joints(q, robot.n)
    if t.ndim != 1 or t.shape[0] != qa.shape[0]:
        raise ValueError(f"t must have shape ({qa.shape[0]},) to match q, got {t.shape}")
    if t.shape[0] < 2 or np.any(np.diff(t) <= 0):
        raise ValueError("t must hold at least two strictly increasing times (s)")
    if repetitions < 1:
        raise ValueError(f"repetitions must be >= 1 (0 plays nothing), got {repetitions}")
    F = link_frames(robot, qa)
    anim = Animation(default_framerate=1)  # frame numbers are seconds
    for i, ti in enumerate(t - t[0]):
        with anim.at_frame(vis, float(ti)) as frame:
            for j in range(robot.n + 1):
                frame[name][f"link{j}"].set_transform(F[i, j])
    vis.set_animation(anim, play=play, repetitions=int(repetitions))


def add_fruits(
    vis, points, name: str = "fruits", radius: float = 0.04, color: int = COLORS["fruit"]
) -> None:
    """Fruits as spheres of ``radius`` m at ``points`` (K, 3) m: nodes ``{name}/fruit{k}``."""
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise ValueError(f"points must be a finite (K, 3) array, got shape {np.shape(points)}")
    for k, p in enumerate(pts):
        node = vis[name][f"fruit{k}"]
        node.set_object(g.Sphere(radius), _material(color))
        node.set_transform(_translation(p))


def add_canopy(
    vis,
    center,
    size,
    shape: str = "ellipsoid",
    name: str = "canopy",
    color: int = COLORS["canopy"],
    opacity: float = 0.3,
) -> None:
    """A translucent canopy: an ellipsoid (tree crown) or a box (hedge) centred at ``center``
    (3,) m with full extents ``size`` (3,) m along x, y, z."""
    c, s = np.asarray(center, dtype=float), np.asarray(size, dtype=float)
    if c.shape != (3,) or s.shape != (3,) or np.any(s <= 0):
        raise ValueError(
            f"center and size must be (3,) with size > 0 m, got {c.tolist()}, {s.tolist()}"
        )
    if shape == "ellipsoid":
        geom = g.Ellipsoid(s / 2)
    elif shape == "box":
        geom = g.Box(s)
    else:
        raise ValueError(f"shape must be 'ellipsoid' or 'box', got {shape!r}")
    vis[name].set_object(geom, _material(color, opacity))
    vis[name].set_transform(_translation(c))


def add_path(vis, points, name: str = "path", color: int = COLORS["path"]) -> None:
    """A polyline through ``points`` (K, 3) m, e.g. the end-effector trajectory."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 2:
        raise ValueError(f"points must have shape (K>=2, 3), got {pts.shape}")
    vis[name].set_object(
        g.Line(
            g.PointsGeometry(pts.T.astype(np.float32)),
            g.LineBasicMaterial(color=color, linewidth=2),
        )
    )


def set_camera(vis, eye, target=(0.0, 0.0, 0.0)) -> None:
    """Look from ``eye`` (3,) m at ``target`` (3,) m (world coordinates).

    meshcat 0.3.2 has no camera helper and its orbit controls always turn about the origin, so
    the scene root ``/meshcat``, the world axes and the grid are shifted by ``-target`` and the
    camera object (in meshcat's y-up "rotated"
    frame) is placed at ``eye - target``.
    """
    e, c = np.asarray(eye, dtype=float), np.asarray(target, dtype=float)
    if e.shape != (3,) or c.shape != (3,) or np.allclose(e, c):
        raise ValueError(
            f"eye and target must be distinct (3,) points, got {e.tolist()}, {c.tolist()}"
        )
    shift = _translation(-c)
    for path in ("/meshcat", "/Axes", "/Grid"):
        vis[path].set_transform(shift)
    x, y, z = e - c
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(x), float(z), float(-y)]
    )
