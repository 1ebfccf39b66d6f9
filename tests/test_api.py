"""The package's face: every public module declares ``__all__`` (names that exist), no
submodule is hidden behind a package attribute of the same name, and the README's "Public API"
lists each package's ``__all__``."""

from __future__ import annotations

import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import fruitarm

ROOT = Path(__file__).resolve().parent.parent
#: Heavy or optional imports a module needs (skip it where they are missing).
OPTIONAL = ("meshcat", "ipywidgets", "pinocchio", "tornado", "IPython")


def _public_modules() -> list[str]:
    out = ["fruitarm"]
    for info in pkgutil.walk_packages(fruitarm.__path__, "fruitarm."):
        parts = info.name.split(".")
        if any(p.startswith("_") for p in parts[1:]) or "generated" in parts:
            continue
        out.append(info.name)
    return sorted(out)


def _import(name: str):
    try:
        return importlib.import_module(name)
    except ImportError as exc:  # pragma: no cover - an optional dependency is missing
        if exc.name and exc.name.split(".")[0] in OPTIONAL:
            pytest.skip(f"{name} needs {exc.name}")
        raise


@pytest.mark.parametrize("name", _public_modules())
def test_every_public_module_declares_all(name):
    module = _import(name)
    names = getattr(module, "__all__", None)
    assert isinstance(names, list), f"{name} has no __all__"
    assert names or hasattr(module, "__path__"), f"{name}.__all__ is empty"  # a package may
    assert len(set(names)) == len(names), f"{name}.__all__ repeats a name"
    missing = [n for n in names if not hasattr(module, n)]
    assert missing == [], f"{name}.__all__ names what it does not have: {missing}"


@pytest.mark.parametrize("name", [n for n in _public_modules() if n.count(".") <= 1])
def test_no_submodule_is_shadowed(name):
    """``import fruitarm.x as m`` gives the module x: no package attribute rebinds the name."""
    package = _import(name)
    if not hasattr(package, "__path__"):
        return
    for info in pkgutil.iter_modules(package.__path__):
        sub = _import(f"{name}.{info.name}")
        assert getattr(package, info.name) is sub, f"{name}.{info.name} is not the module"


def test_ikine_is_the_function_and_ik_the_module():
    import fruitarm.ik as ik

    assert fruitarm.ikine is ik.ikine and callable(fruitarm.ikine)
    assert not hasattr(fruitarm, "lazy_constants")


def _readme_api() -> dict[str, set[str]]:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Public API", 1)[1].split("\n## ", 1)[0]
    out: dict[str, set[str]] = {}
    for item in re.split(r"\n- ", "\n" + section)[1:]:
        head, _, rest = item.partition(":")
        out[head.strip().strip("`")] = set(re.findall(r"`([^`]+)`", rest))
    return out


def test_readme_lists_the_public_api():
    listed = _readme_api()
    assert set(listed) >= {"fruitarm", "fruitarm.designer", "fruitarm.symbolic"}
    for name, names in listed.items():
        assert names == set(_import(name).__all__), f"README's {name} differs from __all__"


def test_the_readme_check_can_fail(monkeypatch):
    monkeypatch.setattr(fruitarm, "__all__", [*fruitarm.__all__, "not_there"])
    with pytest.raises(AssertionError, match="README's fruitarm differs"):
        test_readme_lists_the_public_api()
