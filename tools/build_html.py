"""Build ``_build/html`` from the committed notebook outputs, without executing them:
``python tools/build_html.py``.

``make test`` runs this before the tests of the built book (tests/test_book_offline.py,
tests/test_browser.py), so that they check the book as committed — nbval checks separately that
the committed outputs are what the notebooks compute. ``make book`` executes every notebook.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


def build_without_execution(root: Path = ROOT) -> None:
    """``jupyter-book build --all`` with ``execute_notebooks: off`` (a temporary config
    override)."""
    config = yaml.safe_load((root / "_config.yml").read_text())
    config.setdefault("execute", {})["execute_notebooks"] = "off"
    with tempfile.NamedTemporaryFile("w", suffix=".yml", delete=False) as fh:
        yaml.safe_dump(config, fh)
    try:
        jb = Path(sys.executable).parent / "jupyter-book"
        subprocess.run(
            [
                str(jb),
                "build",
                "--all",
                "-W",
                "-n",
                "--keep-going",
                str(root),
                "--config",
                fh.name,
            ],
            check=True,
            cwd=root,
            stdout=subprocess.DEVNULL,
            timeout=900,
        )
    finally:
        os.unlink(fh.name)


if __name__ == "__main__":
    build_without_execution()
