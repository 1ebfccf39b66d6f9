"""``python -m fruitarm``: see :mod:`fruitarm.app.cli`. Never a traceback: an unexpected error
is one line on stderr (exit 1), a closed pipe (``| head``) ends quietly, Ctrl-C exits 130."""

import _thread
import os
import signal
import sys
import time

from .app.cli import PROG, main
from .textsafe import shorten


def _terminated(_signum, _frame):
    """SIGTERM ends the command as Ctrl-C does: cleanly (a report being written is undone)."""
    raise KeyboardInterrupt


def _interrupt_again(args) -> None:
    """``sys.unraisablehook``: an interrupt that lands in a finaliser (a weakref callback such as
    matplotlib's, a ``__del__``) is swallowed by Python, which prints a traceback and goes on.
    Deliver it again instead, as a SIGTERM (its handler is ours even where SIGINT is ignored), so
    the command still ends with 130 and one quiet exit; anything else goes to the default hook.
    The signal is sent a moment later from another thread: ``signal.raise_signal`` and
    ``os.kill`` would run the handler at once, inside this hook, where it is swallowed again (and
    so would ``Thread.start``, which waits). Should it land in a finaliser again, so does this."""
    if isinstance(args.exc_value, KeyboardInterrupt):
        _thread.start_new_thread(_send_sigterm_soon, ())
        return
    sys.__unraisablehook__(args)


def _send_sigterm_soon() -> None:
    time.sleep(0.01)
    os.kill(os.getpid(), signal.SIGTERM)


def _install_handlers() -> None:
    signal.signal(signal.SIGTERM, _terminated)
    sys.unraisablehook = _interrupt_again


def run() -> int:
    _install_handlers()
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
