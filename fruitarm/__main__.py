"""``python -m fruitarm``: see :mod:`fruitarm.app.cli`. Never a traceback: an unexpected error
is one line on stderr (exit 1), a closed pipe (``| head``) ends quietly, Ctrl-C exits 130."""

import os
import signal
import sys

from .app.cli import PROG, main
from .textsafe import shorten


def _terminated(_signum, _frame):
    """SIGTERM ends the command as Ctrl-C does: cleanly (a report being written is undone)."""
    raise KeyboardInterrupt


def run() -> int:
    signal.signal(signal.SIGTERM, _terminated)
    try:
        status = main()
        sys.stdout.flush()
        return status
    except BrokenPipeError:  # the reader went away: stop without a message
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        return 130
    except Exception as exc:  # pragma: no cover - a bug; still no traceback
        print(shorten(f"{PROG}: internal error: {type(exc).__name__}: {exc}"), file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(run())
