"""The designer's report: PNG plots and one self-contained HTML page (``--report DIR`` of the CLI).

Everything is computed and rendered into a temporary folder beside ``DIR`` first and moved into
place only when complete, so an error leaves no partial output. The page embeds the PNGs as
base64 and, where :mod:`fruitarm.viz.meshcat` is available, the pick cycle as a meshcat animation
(a recorded scene in an ``iframe srcdoc``: no server, plays offline).
"""
from __future__ import annotations

import base64
import html
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..designer.cycle import pick_cycle
from ..designer.fruits import FRUIT_NAMES
from ..viz import figures_designer as F
from ..viz import style

#: The PNG files of a report, in page order, with their captions.
PLOTS = (
    ("pick_cycle.png", "Pick cycle: joint angles (inverse kinematics) and torques (inverse dynamics), cf. thesis Figure 5-9"),
    ("extended_arm.png", "The sizing rule: fully extended arm reaching the sized span, cf. Figure 5-6"),
    ("arm_3d.png", "The designed arm, its pose at each fruit and the fruits"),
)


class ReportError(Exception):
    """The report cannot be written; ``status`` is the CLI exit status (2: bad DIR, 1: I/O)."""

    def __init__(self, message: str, status: int = 1):
        super().__init__(message)
        self.status = status


def _figures(design, cycle) -> dict:
    return {"pick_cycle.png": F.fig_5_9(cycle),
            "extended_arm.png": F.fig_5_6(design, design.extended_poses()),
            "arm_3d.png": F.fig_arm_3d(design, design.reach.q)}


def _animation(design, cycle) -> str | None:
    try:
        from ..viz import meshcat as mc     # deferred: meshcat is heavy, only for the animation
    except ImportError:                                   # pragma: no cover - optional helper
        return None
    vis = mc.recorder()
    mc.add_robot(vis, design.robot, cycle.q[0], ground=0.0)
    mc.add_fruits(vis, design.points())
    mc.animate(vis, design.robot, cycle.t, cycle.q)
    return mc.static_html(vis, title="Pick cycle of the designed arm")


def _table(design) -> str:
    rows = []
    for n, p, tq in zip(FRUIT_NAMES, design.points(), design.max_torque_array()):
        cells = "".join(f"<td>{v:.3f}</td>" for v in p)
        cells += "".join(f"<td>{v:.1f}</td>" if np.isfinite(v) else "<td>-</td>" for v in tq)
        rows.append(f"<tr><th>{n}</th>{cells}</tr>")
    head = ("<tr><th>fruit</th><th>x (m)</th><th>y (m)</th><th>z (m)</th><th>joint 1 (N m)</th>"
            "<th>joint 2 (N m)</th><th>joint 3 (N m)</th></tr>")
    return f"<table>{head}{''.join(rows)}</table>"


def page(design, pngs: dict[str, bytes], animation: str | None) -> str:
    """The report's HTML (one string, images inlined)."""
    s = design.sizing
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Fruit picking arm</title>",
        "<style>body{font-family:sans-serif;max-width:1040px;margin:auto}table{border-collapse:collapse}"
        "td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}img{max-width:100%}</style>",
        "</head><body><h1>Fruit picking arm</h1>",
        f"<p>Sizing rule <b>{html.escape(s.rule)}</b> (Zhang 2014, Ch. 5): arm length "
        f"<b>a = {design.a:.3f} m</b>, base height <b>b = {design.b:.3f} m</b>, base distance "
        f"<b>d = {design.d:.3f} m</b>.</p>",
        "<h2>Fruits and peak joint torques</h2>", _table(design),
        "<pre>" + html.escape(design.summary()) + "</pre>",
    ]
    for name, caption in PLOTS:
        data = base64.b64encode(pngs[name]).decode("ascii")
        parts.append(f"<figure><img alt='{html.escape(caption)}' src='data:image/png;base64,{data}'>"
                     f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    if animation is not None:
        parts.append("<h2>Animation</h2><iframe title='pick cycle' width='100%' height='520' "
                     f"srcdoc=\"{html.escape(animation, quote=True)}\"></iframe>")
    parts.append("</body></html>")
    return "\n".join(parts)


def write_report(design, directory) -> list[Path]:
    """Write the PNGs of :data:`PLOTS` and ``report.html`` into ``directory`` (created if needed).

    Returns the written paths. Raises :class:`ReportError` (nothing written) on failure.
    """
    target = Path(directory)
    if target.exists() and not target.is_dir():
        raise ReportError(f"{target} exists and is not a directory", status=2)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise ReportError(f"parent directory {parent} does not exist", status=2)
    ok = design.reach.reachable
    try:
        cycle = pick_cycle(design.robot, design.points()[ok], np.array(FRUIT_NAMES)[ok].tolist(),
                           t=design.t, pause=design.pause, qready=design.qready)
    except ValueError as exc:                       # e.g. a fruit the pick cycle cannot reach
        raise ReportError(str(exc), status=2) from None
    figs = _figures(design, cycle)
    animation = _animation(design, cycle)
    try:
        tmp = Path(tempfile.mkdtemp(prefix=".fruitarm-report-", dir=parent))
    except OSError as exc:
        raise ReportError(f"cannot write in {parent}: {exc.strerror}") from None
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)                     # mkdtemp makes it private (0700)
        pngs = {}
        for name, fig in figs.items():
            style.save(fig, tmp / name)
            pngs[name] = (tmp / name).read_bytes()
        (tmp / "report.html").write_text(page(design, pngs, animation), encoding="utf-8")
        names = [n for n, _ in PLOTS] + ["report.html"]
        if not target.exists():
            os.rename(tmp, target)
        else:
            for n in names:
                os.replace(tmp / n, target / n)
        return [target / n for n in names]
    except OSError as exc:
        raise ReportError(f"cannot write the report: {exc}") from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
