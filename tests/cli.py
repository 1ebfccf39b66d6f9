"""Run the command line as a user does: ``python -m fruitarm ARGS`` in a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_cli(*args, cwd=None, timeout: float = 300) -> tuple[int, str, str]:
    """``(exit status, stdout, stderr)`` of ``python -m fruitarm ARGS`` (each arg ``str``-ed),
    with this checkout on ``PYTHONPATH``; ``timeout`` (s) only ends a hung run."""
    p = subprocess.run(
        [sys.executable, "-m", "fruitarm", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=timeout,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        check=False,
    )
    return p.returncode, p.stdout, p.stderr
