"""``python -m fruitarm``: see :mod:`fruitarm.app.cli`. Never a traceback: an unexpected error
is one line on stderr (exit 1), a closed pipe (``| head``) ends quietly, Ctrl-C exits 130."""

import _thread
import os
import signal
import sys
import time

from .app.cli import PROG, main
from .textsafe import shorten

# Where the command stands, for the signal handler: a signal raises KeyboardInterrupt once.
ARMED, ENDING, DONE = "armed", "ending", "done"
_now = ARMED


def _terminated(signum, _frame):
    """SIGTERM (and Ctrl-C) ends the command cleanly: a report being written is undone.

    Once only. A second signal while that interrupt is handled is ignored: the command is
    already ending, and a second KeyboardInterrupt would stop its clean-up, or escape past
    ``run``'s handler, which Python reports by killing itself with SIGINT (exit -2). A signal
    that lands once the work is done ends the process as the signal's default does (-15 for
    SIGTERM)."""
    global _now
    if _now == ARMED:
        _now = ENDING
        raise KeyboardInterrupt
    if _now == DONE:
        signal.signal(signum, signal.SIG_DFL)
        os.kill(os.getpid(), signum)


def _interrupt_again(args) -> None:
    """``sys.unraisablehook``: an interrupt that lands in a finaliser (a weakref callback such as
    matplotlib's, a ``__del__``) is swallowed by Python, which prints a traceback and goes on.
    Deliver it again instead, as a SIGTERM (its handler is ours even where SIGINT is ignored), so
    the command still ends with 130 and one quiet exit; anything else goes to the default hook.
    The signal is sent a moment later from another thread: ``signal.raise_signal`` and
    ``os.kill`` would run the handler at once, inside this hook, where it is swallowed again (and
    so would ``Thread.start``, which waits). Should it land in a finaliser again, so does this."""
    global _now
    if isinstance(args.exc_value, KeyboardInterrupt):
        if _now != DONE:
            _now = ARMED  # the interrupt was lost: the next signal raises it again
            _thread.start_new_thread(_send_sigterm_soon, ())
        return
    sys.__unraisablehook__(args)


def _send_sigterm_soon() -> None:
    time.sleep(0.01)
    os.kill(os.getpid(), signal.SIGTERM)


def _install_handlers() -> None:
    """Ours for SIGTERM, and for SIGINT where Python's own handler has it (not where it is
    ignored, as under ``nohup``), so that every signal goes through the same once-only rule."""
    signal.signal(signal.SIGTERM, _terminated)
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _terminated)
    sys.unraisablehook = _interrupt_again


def run() -> int:
    """The command's exit status; a SIGTERM or Ctrl-C at any moment gives 130 (or, once the work
    is done, the signal's own status), never a traceback."""
    global _now
    try:
        _install_handlers()
        status = _status()
        _now = DONE
        return status
    except KeyboardInterrupt:
        _now = DONE
        return 130


def _status() -> int:
    try:
        status = main()
        sys.stdout.flush()
        return status
    except BrokenPipeError:  # the reader went away: stop without a message
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as exc:  # pragma: no cover - a bug; still no traceback
        print(shorten(f"{PROG}: internal error: {type(exc).__name__}: {exc}"), file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(run())
