"""The designer's report: PNG plots and one self-contained HTML page (``--report DIR`` of the CLI).

Everything is computed and rendered into a hidden folder inside ``DIR`` first (the same
filesystem, also when ``DIR`` is a mount point) and moved into place only when complete; a
failure while moving undoes the moves: ``DIR`` gets every file of the report or ends as it
was. The page embeds the PNGs as base64 and, where :mod:`fruitarm.viz.meshcat` is available,
the pick cycle as a meshcat animation (a recorded scene in an ``iframe srcdoc``: no server,
plays offline).
"""

from __future__ import annotations

import base64
import contextlib
import html
import os
import shutil
import signal
import tempfile
import threading
from pathlib import Path

import numpy as np

from ..designer.fruits import FRUIT_NAMES
from ..textsafe import shorten
from ..viz import figures_designer as F
from ..viz import style
from ..viz.skeleton import skeleton

__all__ = ["animation_page", "motion_page", "page", "PLOTS", "ReportError", "write_report"]

#: The PNG files of a report, in page order, with their captions.
PLOTS = (
    (
        "pick_cycle.png",
        "Pick cycle: joint angles (inverse kinematics) and torques (inverse "
        "dynamics), cf. thesis Figure 5-9",
    ),
    (
        "extended_arm.png",
        "The sizing rule: fully extended arm reaching the sized span, cf. Figure 5-6",
    ),
    ("arm_3d.png", "The designed arm, its pose at each fruit and the fruits"),
)


_IK_WORDS = {"closed": "closed-form", "numeric": "numerical (ikine)"}


class ReportError(Exception):
    """The report cannot be written; ``status`` is the CLI exit status (2: bad DIR, 1: I/O)."""

    def __init__(self, message: str, status: int = 1):
        super().__init__(message)
        self.status = status


def _figures(design, cycle) -> dict:
    return {
        "pick_cycle.png": F.fig_5_9(cycle),
        "extended_arm.png": F.fig_5_6(design, design.extended_poses()),
        "arm_3d.png": F.fig_arm_3d(design, cycle.qreach),
    }


def animation_page(design, cycle) -> str | None:
    """The pick cycle ``cycle`` of ``design`` as a self-contained meshcat page (None without
    meshcat), the camera framing the arm, its poses at the fruits and the fruits (not inside
    the base's post); the report embeds it, the app's ``/api/animation`` serves it."""
    return motion_page(design, cycle.t, cycle.q, cycle.qreach, "Pick cycle of the designed arm")


def motion_page(design, t, q, poses, title: str) -> str | None:
    """``design``'s arm moving along ``q`` (N, 3) rad at times ``t`` (N,) s as a self-contained
    meshcat page (None without meshcat), the camera framing the fruits, the base and the arm in
    its ready pose and in ``poses`` (P, 3) rad (those at the fruits)."""
    try:
        from ..viz import meshcat as mc  # deferred: meshcat is heavy, only for the animation
    except ImportError:  # pragma: no cover - optional helper
        return None
    vis = mc.recorder()
    mc.add_robot(vis, design.robot, q[0], ground=0.0)
    mc.add_fruits(vis, design.points())
    mc.animate(vis, design.robot, t, q)
    pts = [design.points(), [[design.d, 0.0, 0.0], [0.0, 0.0, 0.0]]]
    pts += [skeleton(design.robot, p) for p in (design.qready, *poses)]
    eye, target = view_of(np.concatenate(pts))
    mc.set_camera(vis, eye=eye, target=target)
    return mc.static_html(vis, title=title)


def view_of(points, direction=(1.0, -1.1, 0.6)) -> tuple[np.ndarray, np.ndarray]:
    """A camera ``(eye, target)`` (m) that sees every one of ``points`` (N, 3): the target at the
    centre of their bounding box, the eye along ``direction`` far enough for a 75 degree view.

    >>> eye, target = view_of([[0, 0, 0], [2, 0, 2]])
    >>> target.tolist(), bool(np.linalg.norm(eye - target) > 2.0)
    ([1.0, 0.0, 1.0], True)
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = p.min(axis=0), p.max(axis=0)
    target = (lo + hi) / 2
    radius = max(float(np.linalg.norm(hi - lo)) / 2, 0.1)
    u = np.asarray(direction, dtype=float)
    return target + u / np.linalg.norm(u) * (1.1 * radius / np.tan(np.radians(75) / 2)), target


def _table(design) -> str:
    rows = []
    for n, p, tq in zip(FRUIT_NAMES, design.points(), design.max_torque_array()):
        cells = "".join(f"<td>{v:.3f}</td>" for v in p)
        cells += "".join(f"<td>{v:.1f}</td>" if np.isfinite(v) else "<td>-</td>" for v in tq)
        rows.append(f"<tr><th>{n}</th>{cells}</tr>")
    head = (
        "<tr><th>fruit</th><th>x (m)</th><th>y (m)</th><th>z (m)</th><th>joint 1 (N m)</th>"
        "<th>joint 2 (N m)</th><th>joint 3 (N m)</th></tr>"
    )
    return f"<table>{head}{''.join(rows)}</table>"


def page(design, pngs: dict[str, bytes], animation: str | None) -> str:
    """The report's HTML (one string, images inlined)."""
    s = design.sizing
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Fruit picking arm</title>",
        "<style>body{font-family:sans-serif;max-width:1040px;margin:auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px "
        "8px;text-align:right}img{max-width:100%}</style>",
        "</head><body><h1>Fruit picking arm</h1>",
        f"<p>Sizing rule <b>{html.escape(s.rule)}</b> (Zhang 2014, Ch. 5): arm length "
        f"<b>a = {design.a:.3f} m</b>, base height <b>b = {design.b:.3f} m</b>, base distance "
        f"<b>d = {design.d:.3f} m</b>.</p>",
        f"<p>Pick cycle: {html.escape(', '.join(design.cycle_fruits()))} "
        f"({_IK_WORDS.get(design.ik, html.escape(design.ik))} inverse kinematics along the "
        "straight lines).</p>",
        "<h2>Fruits and peak joint torques</h2>",
        _table(design),
        "<pre>" + html.escape(design.summary()) + "</pre>",
    ]
    for name, caption in PLOTS:
        data = base64.b64encode(pngs[name]).decode("ascii")
        parts.append(
            f"<figure><img alt='{html.escape(caption)}' "
            f"src='data:image/png;base64,{data}'>"
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    if animation is not None:
        parts.append(
            "<h2>Animation</h2><iframe title='pick cycle' width='100%' height='520' "
            f'srcdoc="{html.escape(animation, quote=True)}"></iframe>'
        )
    parts.append("</body></html>")
    return "\n".join(parts)


def _move(src: Path, dst: Path) -> None:
    """Move one staged file into place (atomic: same filesystem). A seam for the tests."""
    os.replace(src, dst)


def _keep_old(dst: Path, backup: Path) -> None:
    """Keep a copy of the file ``dst`` is now as ``backup``: a hard link (``dst`` stays in place
    until the new file replaces it atomically), a copy where links are not possible."""
    try:
        os.link(dst, backup, follow_symlinks=False)
    except OSError:
        shutil.copy2(dst, backup, follow_symlinks=False)


def _commit(stage: Path, target: Path, names: list[str]) -> None:
    """Move ``stage/name`` to ``target/name`` for every name; on any failure undo the moves
    done (the old files restored, new ones removed) and raise: all files or none."""
    backup = stage / ".old"
    backup.mkdir()
    done: list[tuple[str, bool]] = []
    try:
        for n in names:
            dst = target / n
            had = os.path.lexists(dst)
            if had:
                _keep_old(dst, backup / n)
            done.append((n, had))
            _move(stage / n, dst)
    except BaseException:
        for n, had in reversed(done):
            dst = target / n
            try:
                if had:
                    os.replace(backup / n, dst)
                elif os.path.lexists(dst) and not (stage / n).exists():
                    os.unlink(dst)
            except OSError:  # pragma: no cover - best effort
                pass
        raise


def _check_target(target: Path) -> None:
    """``target`` is a directory, or can be made one; none of the report's names in it is
    anything but a file (a directory ``report.html`` would stop the move half-way)."""
    if target.exists() and not target.is_dir():
        raise ReportError(f"{shorten(target, 200)} exists and is not a directory", status=2)
    parent = target.parent if str(target.parent) else Path(".")
    if not target.exists() and not parent.is_dir():
        raise ReportError(f"parent directory {shorten(parent, 200)} does not exist", status=2)
    for n in [n for n, _ in PLOTS] + ["report.html"]:
        p = target / n
        if os.path.lexists(p) and not (p.is_symlink() or p.is_file()):
            raise ReportError(f"{shorten(p, 200)} exists and is not a file", status=2)


def write_report(design, directory) -> list[Path]:
    """Write the PNGs of :data:`PLOTS` and ``report.html`` into ``directory`` (created if needed).

    All or nothing: everything is rendered into a hidden folder inside ``directory`` (the same
    filesystem, so a mount point works), then each file is moved into place; a failure at any
    step restores the files it replaced, removes the new ones and the hidden folder (and
    ``directory`` if it made it), so ``directory`` ends as it was. Returns the written paths.
    Raises :class:`ReportError` (nothing written) on failure.
    """
    target = Path(directory)
    _check_target(target)
    try:
        cycle = design.pick_cycle()  # the design's one cycle: the page and the CLI show it too
    except ValueError as exc:  # NoPickCycle: no fruit within reach, the library says why
        raise ReportError(str(exc), status=2) from None
    figs = _figures(design, cycle)
    animation = animation_page(design, cycle)
    made = not target.exists()
    stage = None
    names = [n for n, _ in PLOTS] + ["report.html"]
    try:
        try:
            with _held_interrupts():  # no Ctrl-C between making the folder and knowing it
                if made:
                    target.mkdir()
                stage = Path(tempfile.mkdtemp(prefix=".fruitarm-report-", dir=target))
        except OSError as exc:
            raise ReportError(f"cannot write in {shorten(target, 200)}: {exc.strerror}") from None
        pngs = {}
        for name, fig in figs.items():
            style.save(fig, stage / name)
            pngs[name] = (stage / name).read_bytes()
        (stage / "report.html").write_text(page(design, pngs, animation), encoding="utf-8")
        _commit(stage, target, names)
    except BaseException as exc:  # Ctrl-C too: DIR ends as it was, no staging folder left
        with _held_interrupts():
            if stage is not None:
                shutil.rmtree(stage, ignore_errors=True)
            if made:
                _rmdir(target)
        if isinstance(exc, OSError):
            raise ReportError(f"cannot write the report: {shorten(exc, 200)}") from None
        raise
    with _held_interrupts():
        shutil.rmtree(stage, ignore_errors=True)
    return [target / n for n in names]


@contextlib.contextmanager
def _held_interrupts():
    """Hold Ctrl-C (SIGINT) and SIGTERM back while a staging folder is removed: a second
    interrupt cannot leave half of it behind; it is delivered when the block ends."""
    main = threading.current_thread() is threading.main_thread()
    if not (main and hasattr(signal, "pthread_sigmask")):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _rmdir(path: Path) -> None:
    """Remove the directory ``path`` made for the report, if it is empty."""
    try:
        os.rmdir(path)
    except OSError:  # pragma: no cover - someone wrote in it
        pass
