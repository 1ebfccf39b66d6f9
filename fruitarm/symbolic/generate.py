"""Regenerate the committed closed-form dynamics: ``python -m fruitarm.symbolic.generate``.

Writes ``fruitarm/symbolic/generated/puma560.py`` (Armstrong's model of the thesis's Puma 560,
link inertias only) deterministically; ``--check`` only compares and exits 1 when the file is
out of date. The tests run :func:`source` and compare it with the committed file byte for byte.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..models import puma560
from .codegen import module_source
from .explicit import armstrong

__all__ = ["main", "source", "TARGET"]

#: Where the generated module lives.
TARGET = Path(__file__).resolve().parent / "generated" / "puma560.py"


def source() -> str:
    """The text of ``generated/puma560.py`` as the generator makes it now."""
    arm = armstrong(puma560("thesis").nomotor(), motor=False)
    return module_source(
        arm,
        title="Closed-form dynamics of the thesis's Puma 560 (Armstrong's form, eq. 2-7).",
        source='fruitarm.puma560(params="thesis") (data/puma560/), gravity (0, 0, -9.81) m/s^2',
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m fruitarm.symbolic.generate", description=__doc__.split("\n")[0]
    )
    ap.add_argument(
        "--check", action="store_true", help="only check that the committed file is current"
    )
    args = ap.parse_args(argv)
    text = source()
    current = TARGET.read_text() if TARGET.is_file() else None
    if args.check:
        ok = current == text
        print(f"{TARGET}: {'up to date' if ok else 'OUT OF DATE'}")
        return 0 if ok else 1
    if current != text:
        TARGET.write_text(text)
        print(f"wrote {TARGET} ({len(text.splitlines())} lines)")
    else:
        print(f"{TARGET}: unchanged")
    return 0


if __name__ == "__main__":
    sys.exit(main())
