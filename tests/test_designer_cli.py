"""``python -m fruitarm design``: outputs, exit codes, one-line errors, no partial files."""

import base64
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from cli import run_cli
from fruitarm.designer import FRUIT_NAMES, PHYSICAL_INERTIA, design_arm, load_fruits
from fruitarm.io import data_path
from fruitarm.models.results import thesis_results

RES = thesis_results()


def fruit_args(fruits):
    out = []
    for name in FRUIT_NAMES:
        out += [f"--{name}", *[repr(float(v)) for v in fruits[name]]]
    return out


@pytest.mark.parametrize(
    "case, inertia",
    [("peach", None), ("citrus", None), ("hedge", None), ("peach", "suspension")],
)
def test_json_of_the_bundled_trees(case, inertia):
    """By default the physically possible mass model; ``--inertia suspension`` the thesis's
    (``design_arm``'s default, which reproduces the thesis's tables)."""
    extra = [] if inertia is None else ["--inertia", inertia]
    rc, out, err = run_cli("design", "--fruits", case, "--json", *extra)
    assert rc == 0, err
    doc = json.loads(out)
    assert set(doc) == {"a", "b", "d", "max_torque"}
    for k in ("a", "b", "d"):
        ref = RES[f"ch5.{case}.{k}"]
        assert abs(doc[k] - ref["value"]) <= ref["tolerance"]
    kw = {} if inertia is not None else {"inertia": PHYSICAL_INERTIA}
    lib = design_arm(load_fruits(case), **kw).max_torques()
    assert list(doc["max_torque"]) == list(FRUIT_NAMES)
    for name in FRUIT_NAMES:
        assert doc["max_torque"][name] == pytest.approx(list(lib[name]), rel=1e-12)


def test_five_options_equal_the_file():
    fr = load_fruits("peach").as_dict()
    rc, out, err = run_cli("design", *fruit_args(fr), "--json")
    assert rc == 0, err
    rc2, out2, _ = run_cli("design", "--fruits", data_path("trees", "peach.yaml"), "--json")
    assert rc2 == 0 and json.loads(out) == json.loads(out2)


def test_option_overrides_file_fruit():
    rc, out, _ = run_cli("design", "--fruits", "hedge", "--highest", "0", "0", "3.4", "--json")
    assert rc == 0
    assert json.loads(out)["b"] == pytest.approx(1.7)


def test_readable_summary():
    rc, out, err = run_cli("design", "--fruits", "citrus")
    assert rc == 0 and err == ""
    ref = RES["ch5.citrus.a"]["value"]
    assert f"a = {ref:.3f} m" in out
    assert all(name in out for name in FRUIT_NAMES)


GOOD = load_fruits("peach").as_dict()


def _args_with(name, values):
    fr = dict(GOOD)
    fr[name] = values
    args = []
    for n in FRUIT_NAMES:
        if fr[n] is not None:
            args += [f"--{n}", *map(str, fr[n])]
    return args


@pytest.mark.parametrize(
    "args, field, needle",
    [
        (_args_with("front", None), "front", "fruit is missing"),
        (_args_with("lowest", [0.589, "abc", 0.356]), "lowest.y", "'abc' is not a number"),
        (_args_with("left", [0.298, "nan", 1.123]), "left.y", "must be a finite number"),
        (_args_with("lowest", [0.589, 0.018, 2.5]), "lowest", "is above the highest"),
        (_args_with("front", [-0.2, -0.419, 1.812]), "front", "behind the tree frame's origin"),
        (["design", "--highest", "1", "2"], "--highest", "expected 3 arguments"),
        (["design", "--fruits", "peach", "--bogus"], "--bogus", "unrecognized arguments"),
    ],
)
def test_bad_input_one_line(tmp_path, args, field, needle):
    args = args if args[0] == "design" else ["design", *args]
    out_dir = tmp_path / "report"
    rc, out, err = run_cli(*args, "--report", out_dir)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert field in lines[0] and needle in lines[0]
    assert "Traceback" not in err and out == ""
    assert not out_dir.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "text, needle",
    [
        ("- [1, 2, 3]\n", "not a mapping"),
        ("highest: [0, 0\n", "not valid YAML"),
        ("{}\n", "highest: fruit is missing"),
    ],
)
def test_bad_yaml(tmp_path, text, needle):
    f = tmp_path / "tree.yaml"
    f.write_text(text)
    rc, out, err = run_cli("design", "--fruits", f, "--report", tmp_path / "out")
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1 and needle in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tree.yaml"]


def test_missing_file(tmp_path):
    rc, _, err = run_cli("design", "--fruits", tmp_path / "none.yaml")
    assert rc == 2 and "--fruits" in err and "does not exist" in err


def test_report(tmp_path):
    out_dir = tmp_path / "rep"
    rc, out, err = run_cli("design", "--fruits", "citrus", "--report", out_dir)
    assert rc == 0, err
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == ["arm_3d.png", "extended_arm.png", "pick_cycle.png", "report.html"]
    page = (out_dir / "report.html").read_text()
    imgs = re.findall(r"<img [^>]*src='data:image/png;base64,([A-Za-z0-9+/=]+)'", page)
    assert len(imgs) == 3
    for b64 in imgs:
        assert base64.b64decode(b64)[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out_dir / "pick_cycle.png").read_bytes() == base64.b64decode(imgs[0])
    assert "src=" in page and "http://" not in page.split("<iframe")[0]
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]  # no temporary folder left


def test_report_into_a_file_is_refused(tmp_path):
    f = tmp_path / "taken"
    f.write_text("x")
    rc, out, err = run_cli("design", "--fruits", "peach", "--report", f)
    assert rc == 2 and "is not a directory" in err and out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]


def test_no_command():
    rc, out, err = run_cli()
    assert rc == 2 and len(err.strip().splitlines()) == 1


def test_cli_main_in_process(capsys):
    from fruitarm.app.cli import main

    assert main(["design", "--fruits", "hedge", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert np.isclose(doc["d"], RES["ch5.hedge.d"]["value"], atol=RES["ch5.hedge.d"]["tolerance"])


def test_report_with_an_unreachable_fruit(tmp_path):
    """The report is still written; the pick cycle covers the reachable fruits; a warning line."""
    fr = {
        "highest": [0.0, 1.5, 3.0],
        "lowest": [0.0, 0.0, 0.0],
        "left": [0.0, -1.5, 1.5],
        "right": [0.0, 1.5, 1.5],
        "front": [1.0, 0.0, 1.5],
    }
    rc, out, err = run_cli("design", *fruit_args(fr), "--report", tmp_path / "r", "--json")
    assert rc == 0
    assert "warning" in err and "highest" in err and len(err.strip().splitlines()) == 1
    d = design_arm(fr)
    dist = np.linalg.norm(np.array(fr["highest"]) - d.robot.base[:3, 3])
    assert f"highest ({dist:.2f} m from the shoulder, beyond its reach of {2 * d.a:.2f} m)" in err
    assert json.loads(out)["max_torque"]["highest"] == [None, None, None]
    assert (tmp_path / "r" / "report.html").is_file()


def test_closed_pipe_ends_quietly():
    """``python -m fruitarm design ... | head -1``: no BrokenPipeError traceback."""
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "fruitarm",
            "design",
            "--fruits",
            str(data_path("trees", "peach.yaml")),
            "--json",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.close()  # the reader goes away before the output comes
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert "Traceback" not in err and proc.returncode == 0


@pytest.mark.parametrize("value", ["1e4", "1e120", "-60"])
def test_coordinates_beyond_the_designers_range(value, tmp_path):
    from fruitarm.designer.fruits import MAX_COORDINATE

    args = [
        "--highest",
        "0",
        "0",
        value,
        "--lowest",
        "0",
        "0",
        "0",
        "--left",
        "0",
        "-1",
        "1",
        "--right",
        "0",
        "1",
        "1",
        "--front",
        "0.5",
        "0",
        "1",
    ]
    if value.startswith("-"):
        args[1:4] = ["0", value, "3"]  # a y of -60 m
    rc, out, err = run_cli("design", *args, "--report", tmp_path / "r")
    assert rc == 2 and out == "" and not (tmp_path / "r").exists()
    assert err.count("\n") == 1 and f"+-{MAX_COORDINATE:g} m" in err and "highest." in err


def test_urdf_of_the_thesis_scaling_is_refused_unless_allowed(tmp_path):
    path = tmp_path / "arm.urdf"
    args = ("--fruits", "peach", "--inertia", "suspension", "--urdf", path)
    rc, out, err = run_cli("design", *args)
    assert rc == 1 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "--urdf: robot 'designed arm a=1.651 m' is not physically possible: link 2" in err
    assert "--allow-impossible" in err and not path.exists()
    rc, _, err = run_cli(
        "design", "--fruits", "peach", "--inertia", "suspension", "--urdf", path,
        "--allow-impossible",
    )  # fmt: skip
    assert rc == 0, err
    assert "WARNING: physically impossible inertial parameters" in path.read_text()
    rc, _, err = run_cli("design", "--fruits", "peach", "--urdf", path)  # the default: possible
    assert rc == 0 and err == "" and "WARNING" not in path.read_text()
