"""The ipywidgets GUI of Figure 5-4 builds without a kernel and reacts to its buttons."""

import ipywidgets as w
import pytest

from fruitarm.app.gui import DesignerGUI
from fruitarm.designer import FRUIT_NAMES, design_arm, load_fruits
from fruitarm.models.results import thesis_results

RES = thesis_results()
PNG = b"\x89PNG\r\n\x1a\n"


def test_builds_with_the_peach():
    gui = DesignerGUI()
    assert isinstance(gui.widget, w.VBox)
    assert gui.fruits() == load_fruits("peach").as_dict()
    assert gui.design is None and gui.outputs["a"].value == 0


def test_generate_updates_the_outputs():
    gui = DesignerGUI("citrus")
    gui.generate_button.click()
    for k in ("a", "b", "d"):
        ref = RES[f"ch5.citrus.{k}"]
        assert abs(gui.outputs[k].value - ref["value"]) <= ref["tolerance"]
    assert bytes(gui.view3d.value).startswith(PNG)
    assert bytes(gui.ik_image.value) == b"" and bytes(gui.id_image.value) == b""
    gui.ik_button.click()
    gui.id_button.click()
    assert bytes(gui.ik_image.value).startswith(PNG) and bytes(gui.id_image.value).startswith(PNG)


def test_editing_an_input_and_regenerating():
    gui = DesignerGUI("hedge")
    gui.on_generate()
    a0 = gui.outputs["a"].value
    gui.inputs["highest"]["z"].value = 3.6
    gui.generate_button.click()
    fr = load_fruits("hedge").as_dict()
    fr["highest"][2] = 3.6
    assert gui.outputs["a"].value == pytest.approx(round(design_arm(fr).a, 3))
    assert gui.outputs["a"].value > a0
    assert gui.outputs["b"].value == pytest.approx(1.8)


def test_bad_input_shows_the_message_and_clears():
    gui = DesignerGUI("peach")
    gui.on_generate()
    gui.on_ik()
    gui.inputs["lowest"]["z"].value = 2.5
    gui.generate_button.click()
    assert "lowest fruit z=2.5 m is above the highest" in gui.status.value
    assert gui.design is None and gui.outputs["a"].value == 0 and bytes(gui.ik_image.value) == b""
    gui.ik_button.click()
    assert "press Generate first" in gui.status.value


def test_all_inputs_present():
    gui = DesignerGUI(None)
    assert set(gui.inputs) == set(FRUIT_NAMES)
    assert all(set(v) == set("xyz") for v in gui.inputs.values())
