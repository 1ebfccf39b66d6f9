"""The library's layers point one way (README, "Layout"): every import of every module, at module
level or inside a function, goes to its own layer or one below; an import inside a function
defers a heavy optional dependency and says so; importing the package reads no file."""

from __future__ import annotations

import ast
import io
import subprocess
import sys
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "fruitarm"

#: Layer of each top-level part of the package (module or sub-package); higher imports lower.
CORE = (
    "checks",
    "se3",
    "dh",
    "kinematics",
    "ik",
    "ikine_analytic",
    "trajectory",
    "dynamics",
    "batch",
    "friction",
    "fastmath",
    "io",
    "textsafe",
    "jsonable",
    "pinocchio",
    "urdf",
    "inertial",
    "engines",
    "kernels",
    "stickslip",
    "lazy",
    "safeyaml",
)
LAYERS = {
    **{m: 0 for m in CORE},
    "models": 1,
    "designer": 2,
    "symbolic": 2,
    "control": 2,
    "thesis": 3,
    "viz": 4,
    "app": 5,
    "__main__": 5,
    "__init__": 1,
}
#: Parts of one layer that must not import each other.
SIBLINGS = {
    ("designer", "symbolic"),
    ("symbolic", "designer"),
    ("designer", "control"),  # control is built on the designer, never the reverse
    ("symbolic", "control"),
    ("control", "symbolic"),
}
#: What a function may import, deferred (heavy or optional), and why.
DEFERRABLE = {
    "pinocchio": "the reference, heavy and optional at run time",
    "meshcat": "heavy, only for 3-D scenes",
    "ipywidgets": "only in a notebook front end",
    "IPython": "only in a notebook",
    "numba": "compiled on first use",
    "mujoco": "an engine the tests compare with, heavy and optional at run time",
    "pybullet": "an engine the tests compare with, heavy and optional at run time",
    "fruitarm.kernels._": "the compiled kernels, which import numba",
    "scipy": "heavy, only for the integrator",
    "fruitarm.app.html_report": "imports matplotlib, only for --report",
    "fruitarm.viz.meshcat": "imports meshcat, only for the animation",
    "fruitarm.urdf": "only for --urdf",
    "fruitarm.app.designer_app": "the served app, only for the app command",
}


def _modules():
    """Every module of the package, the generated code included (it imports the core only)."""
    return sorted(PKG.rglob("*.py"))


def _part(path: Path) -> str:
    rel = path.relative_to(PKG).parts
    return rel[0].removesuffix(".py") if len(rel) > 1 or rel[0] != "__init__.py" else "__init__"


def _target(path: Path, node, root: Path = ROOT) -> str:
    """Absolute dotted name an import statement refers to."""
    if isinstance(node, ast.Import):
        return node.names[0].name
    if node.level == 0:
        return node.module or ""
    package = list(path.relative_to(root).with_suffix("").parts)[
        :-1
    ]  # a/b/c.py, a/b/__init__.py: a.b
    base = package[: len(package) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(path: Path, root: Path = ROOT):
    """``(target, line, inside a function)`` for every import of the module."""
    tree = ast.parse(path.read_text())
    out = []

    def walk(node, in_func):
        for child in ast.iter_child_nodes(node):
            f = in_func or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                targets = [_target(path, child, root)]
                if isinstance(child, ast.ImportFrom):  # from a import b: a.b
                    targets = [f"{targets[0]}.{a.name}" for a in child.names]
                out.extend((t, child.lineno, in_func) for t in targets)
            walk(child, f)

    walk(tree, False)
    return out


def _edges():
    for path in _modules():
        src = _part(path)
        for target, line, in_func in _imports(path):
            if target.startswith("fruitarm."):
                dst = target.split(".")[1]
                yield path, line, in_func, target, src, dst


def _thesis_words(path: Path) -> list[str]:
    """Where the code of a module (names, imports, attributes, strings that are not docstrings,
    comments) says ``thesis``; docstrings and ``#:`` attribute docs may cite the thesis."""
    text = path.read_text()
    tree = ast.parse(text)
    docs = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
        and node.body
        and isinstance(node.body[0], ast.Expr)
        and isinstance(node.body[0].value, ast.Constant)
    }
    found = []
    for node in ast.walk(tree):
        words: list[str] = []
        if isinstance(node, ast.Name):
            words = [node.id]
        elif isinstance(node, ast.Attribute):
            words = [node.attr]
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            words = [node.name]
        elif isinstance(node, ast.arg):
            words = [node.arg]
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            words = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            words = [] if id(node) in docs else [node.value]
        found += [f"line {node.lineno}: {w[:60]!r}" for w in words if "thesis" in w.lower()]
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        doc_comment = tok.string.startswith("#:")  # an attribute's documentation
        if tok.type == tokenize.COMMENT and not doc_comment and "thesis" in tok.string.lower():
            found.append(f"line {tok.start[0]}: {tok.string[:60]!r}")
    return found


def _core_modules():
    return [p for p in _modules() if LAYERS.get(_part(p)) == 0]


@pytest.mark.parametrize("path", _core_modules(), ids=lambda p: str(p.relative_to(PKG)))
def test_the_core_knows_no_thesis(path):
    """The core (layer 0) reads no thesis result and names no thesis: that is the models' and
    the thesis layer's business (README, "Layout")."""
    assert _thesis_words(path) == []


def test_the_thesis_check_can_fail(tmp_path):
    bad = tmp_path / "m.py"
    bad.write_text(
        '"""Eq. 2-3 of the thesis (a docstring may cite it)."""\n'
        "from fruitarm.models.results import thesis_vector  # the thesis's numbers\n"
        'X = "thesis"\n'
    )
    found = _thesis_words(bad)
    assert len(found) == 3 and all("line 1" not in f for f in found), found
    assert {p.name for p in _modules()} >= {"layout.py", "puma560.py", "__init__.py"}
    assert any("generated" in p.parts for p in _modules())


def test_every_part_has_a_layer():
    parts = {_part(p) for p in _modules()}
    assert parts <= set(LAYERS), f"parts without a layer: {parts - set(LAYERS)}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PKG)))
def test_imports_point_down(path):
    bad = []
    for p, line, _, target, src, dst in _edges():
        if p != path or dst not in LAYERS:
            continue
        if LAYERS[dst] > LAYERS[src] or (src, dst) in SIBLINGS:
            bad.append(
                f"{path.relative_to(ROOT)}:{line} ({src}, layer {LAYERS[src]}) imports "
                f"{target} ({dst}, layer {LAYERS[dst]})"
            )
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PKG)))
def test_function_level_imports_defer_a_heavy_dependency(path):
    lines = path.read_text().splitlines()
    bad = []
    for target, line, in_func in _imports(path):
        if not in_func:
            continue
        ok = any(
            target == d or target.startswith(d if d.endswith("_") else d + ".") for d in DEFERRABLE
        )
        text = lines[line - 1] + " " + (lines[line - 2] if line >= 2 else "")
        if not ok or "deferred" not in text:
            bad.append(
                f"{path.relative_to(ROOT)}:{line} imports {target} inside a function "
                + ("without a '# deferred: why' comment" if ok else "(not deferrable)")
            )
    assert not bad, "\n".join(bad)


def test_the_checker_sees_a_bad_edge(tmp_path):
    """The test can fail: a core module importing the designer is caught, and so is a plain
    function-level import."""
    core = tmp_path / "fruitarm" / "dh.py"
    core.parent.mkdir()
    core.write_text("from .designer import design_arm\n\ndef f():\n    import json\n")
    found = [(t, inside) for t, _, inside in _imports(core, tmp_path)]
    assert ("fruitarm.designer.design_arm", False) in found and ("json", True) in found
    init = tmp_path / "fruitarm" / "models" / "__init__.py"  # relative to a package
    init.parent.mkdir()
    init.write_text("from ..viz import figures\nfrom .puma560 import puma560\n")
    assert [t for t, _, _ in _imports(init, tmp_path)] == [
        "fruitarm.viz.figures",
        "fruitarm.models.puma560.puma560",
    ]


def test_import_reads_no_data_and_is_quick():
    code = (
        "import sys, time\n"
        "opened = []\n"
        "sys.addaudithook(lambda e, a: opened.append(str(a[0])) if e == 'open' else None)\n"
        "t = time.perf_counter()\n"
        "import fruitarm\n"
        "dt = time.perf_counter() - t\n"
        "data = [p for p in opened if '/data/' in p and not p.endswith('.py')]\n"
        "print(dt, data)\n"
        "assert not data, data\n"
        "import fruitarm.designer, fruitarm.thesis, fruitarm.app.cli\n"
        "data = [p for p in opened if '/data/' in p and not p.endswith('.py')]\n"
        "assert not data, data\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/")
    assert out.returncode == 0, out.stderr
    dt = float(out.stdout.split()[0])
    assert dt < 2.0, f"import fruitarm took {dt:.2f} s"  # 0.5 s target, margin for a busy CI
