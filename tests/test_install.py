"""The package installs: a wheel built from the repository, installed (not editable) into a fresh
virtual environment, imports from another folder, builds the Puma from its packaged data and
runs the designer's command line — nothing depends on the repository's layout."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fruitarm.app.designer_page import ASSETS

ROOT = Path(__file__).resolve().parent.parent


def _run(*cmd, cwd, env=None):
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, f"{cmd}: {out.stdout}\n{out.stderr}"
    return out.stdout


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    dist = tmp_path_factory.mktemp("dist")
    _run(
        sys.executable,
        "-m",
        "pip",
        "wheel",
        "--no-deps",
        "--no-build-isolation",
        "-q",
        "-w",
        str(dist),
        str(ROOT),
        cwd=dist,
    )
    (whl,) = dist.glob("fruitarm-*.whl")
    return whl


def test_wheel_holds_the_data_and_no_repository_files(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    for f in (
        "fruitarm/data/thesis/results.csv",
        "fruitarm/data/puma560/dh.csv",
        "fruitarm/data/puma560/consensus/links.csv",
        "fruitarm/data/trees/peach.yaml",
        "fruitarm/py.typed",
        "fruitarm/symbolic/generated/puma560.py",
        *(f"fruitarm/app/static/{name}" for name in ASSETS),  # every file the page loads
    ):
        assert f in names, f
    assert not [n for n in names if n.startswith(("tests/", "book/", "data/", "benchmarks/"))]


def test_installed_wheel_works_from_another_folder(wheel, tmp_path):
    venv = tmp_path / "venv"
    _run(sys.executable, "-m", "venv", str(venv), cwd=tmp_path)
    py = venv / "bin" / "python"
    site = Path(
        _run(
            str(py), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))", cwd=tmp_path
        ).strip()
    )
    # the fresh environment borrows the test environment's dependencies (numpy, scipy, ...) as
    # a plain path entry, so the repository's editable install there is not active: fruitarm
    # itself comes from the wheel only
    deps = [p for p in sys.path if p.endswith("site-packages")]
    (site / "borrowed_dependencies.pth").write_text("\n".join(deps) + "\n")
    _run(
        str(py), "-m", "pip", "install", "-q", "--no-deps", "--no-index", str(wheel), cwd=tmp_path
    )
    away = tmp_path / "elsewhere"
    away.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    # an editable install of the repository in the parent environment must not be what runs
    code = (
        "import fruitarm, pathlib; p = pathlib.Path(fruitarm.__file__).resolve(); "
        f"assert {str(ROOT)!r} not in str(p), p; r = fruitarm.puma560(); "
        "print(r.n, fruitarm.QREADY.round(4).tolist())"
    )
    out = _run(str(py), "-I", "-c", code, cwd=away, env=env)
    assert out.split()[0] == "6"
    out = _run(
        str(py), "-I", "-m", "fruitarm", "design", "--fruits", "peach", "--json", cwd=away, env=env
    )
    d = json.loads(out)
    from fruitarm.models.results import thesis_results

    ref = thesis_results()
    for k in ("a", "b", "d"):
        assert abs(d[k] - ref[f"ch5.peach.{k}"]["value"]) <= ref[f"ch5.peach.{k}"]["tolerance"]
    assert list(away.iterdir()) == []  # nothing written where it ran
