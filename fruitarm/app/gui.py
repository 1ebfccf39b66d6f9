"""The Fruit Picking Arm Designer GUI of thesis Figure 5-4, rebuilt with ipywidgets.

Layout as in the thesis's MATLAB window: the five fruit inputs (x, y, z in m, tree frame of
Figure 5-5) and **Generate** at the top left, the outputs a, b, d beside them, a 3-D view of the
arm and the fruits, and below the **Inverse Kinematics** (joint angles) and **Inverse Dynamics**
(joint torques) plots of the pick cycle, each drawn when its button is pressed.

Usage in JupyterLab or the book's chapter-5 notebook::

    from fruitarm.app.gui import DesignerGUI
    DesignerGUI("peach")            # displays itself; or DesignerGUI().widget

Plots are PNG images (:class:`ipywidgets.Image`), so nothing depends on a matplotlib backend or a
running kernel: the module imports, builds and reacts (``gui.generate_button.click()``) in a plain
Python process, which is how the tests drive it. Bad input shows its one-line message in the
status line; the outputs are then cleared rather than left stale.
"""

from __future__ import annotations

import html
import io

import ipywidgets as w

from ..designer.design import Design, design_arm
from ..designer.fruits import FRUIT_NAMES, FruitSet, load_fruits
from ..viz import figures_designer as F

__all__ = ["DesignerGUI"]

_LABELS = {
    "highest": "1. Highest",
    "lowest": "2. Lowest",
    "left": "3. Left most",
    "right": "4. Right most",
    "front": "5. Front most",
}


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


class DesignerGUI:
    """The GUI's widgets and handlers. ``widget`` is the top-level box.

    Inputs: ``inputs[name][axis]`` (FloatText, m). Buttons: ``generate_button``, ``ik_button``,
    ``id_button``. Outputs: ``outputs["a" | "b" | "d"]`` (read-only FloatText, m), ``view3d``,
    ``ik_image``, ``id_image`` (Image, PNG), ``status`` (HTML). ``design`` is the last generated
    :class:`~fruitarm.designer.Design` (None before Generate or after bad input).
    """

    def __init__(self, fruits="peach"):
        start = load_fruits(fruits) if isinstance(fruits, str) else fruits
        self.design: Design | None = None
        self._cycle = None
        self.inputs = {
            n: {
                ax: w.FloatText(
                    description=ax,
                    step=0.001,
                    layout=w.Layout(width="120px"),
                    style={"description_width": "14px"},
                )
                for ax in "xyz"
            }
            for n in FRUIT_NAMES
        }
        if start is not None:
            self.set_fruits(start)
        self.generate_button = w.Button(description="Generate", button_style="success")
        self.ik_button = w.Button(description="Inverse Kinematics")
        self.id_button = w.Button(description="Inverse Dynamics")
        self.outputs = {
            k: w.FloatText(description=f"{k} (m)", disabled=True, layout=w.Layout(width="170px"))
            for k in ("a", "b", "d")
        }
        self.status = w.HTML()
        self.view3d = w.Image(format="png", layout=w.Layout(width="420px"))
        self.ik_image = w.Image(format="png", layout=w.Layout(width="480px"))
        self.id_image = w.Image(format="png", layout=w.Layout(width="480px"))
        self.generate_button.on_click(self.on_generate)
        self.ik_button.on_click(self.on_ik)
        self.id_button.on_click(self.on_id)
        self.widget = self._layout()

    # ------------------------------------------------------------------ layout
    def _layout(self) -> w.Widget:
        rows = [
            w.HBox([w.Label(_LABELS[n], layout=w.Layout(width="100px")), *self.inputs[n].values()])
            for n in FRUIT_NAMES
        ]
        panel = w.VBox(
            [
                w.HTML("<b>Fruit positions (m), tree frame: x towards the robot, z up</b>"),
                *rows,
                self.generate_button,
            ]
        )
        out = w.VBox(
            [
                w.HTML("<b>Fruit picking arm</b>"),
                *self.outputs.values(),
                w.HTML("a: link length, b: base height, d: base distance"),
                self.status,
            ]
        )
        top = w.HBox([panel, out, self.view3d])
        bottom = w.HBox(
            [w.VBox([self.ik_button, self.ik_image]), w.VBox([self.id_button, self.id_image])]
        )
        return w.VBox([top, bottom])

    def _ipython_display_(self):  # pragma: no cover - needs a frontend
        from IPython.display import display  # deferred: IPython only in a notebook

        display(self.widget)

    # ------------------------------------------------------------------ state
    def set_fruits(self, fruits: FruitSet) -> None:
        """Fill the 15 input boxes from a :class:`FruitSet` (m)."""
        for name, p in zip(FRUIT_NAMES, fruits):
            for ax, v in zip("xyz", p):
                self.inputs[name][ax].value = float(v)

    def fruits(self) -> dict[str, list[float]]:
        """The current inputs as ``{name: [x, y, z]}`` (m)."""
        return {n: [self.inputs[n][ax].value for ax in "xyz"] for n in FRUIT_NAMES}

    def _clear(self) -> None:
        self.design, self._cycle = None, None
        for box in self.outputs.values():
            box.value = 0.0
        for img in (self.view3d, self.ik_image, self.id_image):
            img.value = b""

    def _say(self, text: str, error: bool = False) -> None:
        color = "#b00020" if error else "#333"
        self.status.value = f"<span style='color:{color}'>{html.escape(text)}</span>"

    # ------------------------------------------------------------------ handlers
    def on_generate(self, _button=None) -> None:
        """Generate: size the arm, show a, b, d and the 3-D view; clear the old plots."""
        self._clear()
        try:
            design = design_arm(self.fruits())
        except ValueError as exc:
            self._say(str(exc), error=True)
            return
        self.design = design
        for k in ("a", "b", "d"):
            self.outputs[k].value = round(getattr(design, k), 3)
        self.view3d.value = _png(F.fig_arm_3d(design, design.reach.q))
        bad = design.unreachable()
        self._say("out of reach: " + ", ".join(bad) if bad else "arm generated", error=bool(bad))

    def _cycle_or_none(self):
        if self.design is None:
            self._say("press Generate first", error=True)
            return None
        if self._cycle is None:
            try:
                self._cycle = self.design.pick_cycle()
            except ValueError as exc:
                self._say(str(exc), error=True)
                return None
        return self._cycle

    def on_ik(self, _button=None) -> None:
        """Inverse Kinematics: joint angles of joints 1-3 over the pick cycle."""
        c = self._cycle_or_none()
        if c is not None:
            self.ik_image.value = _png(F.fig_pick_angles(c))

    def on_id(self, _button=None) -> None:
        """Inverse Dynamics: joint torques of joints 1-3 over the pick cycle."""
        c = self._cycle_or_none()
        if c is not None:
            self.id_image.value = _png(F.fig_pick_torques(c))
