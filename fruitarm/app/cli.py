"""``python -m fruitarm``: the command line.

Subcommand ``design`` — the Fruit Picking Arm Designer of thesis Ch. 5::

    python -m fruitarm design --highest X Y Z --lowest X Y Z --left X Y Z --right X Y Z --front X Y
    Z
    python -m fruitarm design --fruits peach            # or a YAML file: name: [x, y, z] per fruit
    python -m fruitarm design --fruits tree.yaml --json
    python -m fruitarm design --fruits tree.yaml --report out/
    python -m fruitarm design --fruits peach --urdf arm.urdf
    python -m fruitarm design --fruits peach --inertia suspension   # the thesis's mass model
    python -m fruitarm design --orchard data/orchards/sample.csv --cover 0.9 [--json]

Subcommand ``control`` — a controller over the pick cycle (beyond the thesis,
:mod:`fruitarm.app.cli_control`)::

    python -m fruitarm control --fruits peach --controller computed-torque|pd-gravity|pid --json

Subcommand ``app`` — the designer in the browser, served on 127.0.0.1 only::

    python -m fruitarm app [--port 8765]

Positions in m in the tree frame (origin at the trunk on the ground, x towards the robot, z up).
``--fruits`` takes a YAML file or a bundled tree (peach, citrus, hedge); single fruits given as
options replace the file's. Output: a readable summary; ``--json`` prints
``{"a", "b", "d", "max_torque": {fruit: [t1, t2, t3]}}`` (m, N m); ``--report DIR`` writes the
plots as PNG and a self-contained ``report.html`` into DIR. The links' mass model is
``--inertia stretch`` (:data:`~fruitarm.designer.PHYSICAL_INERTIA`, physically possible) unless
``--inertia suspension`` asks for the thesis's scaling (which reproduces its tables; its URDF
is refused above a = 0.513 m unless ``--allow-impossible``).

Exit status: 0 on success, 2 for bad input (one line on stderr naming the field and the problem,
at most 400 characters with every echoed value shortened; no traceback, no output files), 1 if
the report cannot be written. Input files must be regular files (a directory, device or FIFO is
named as such) within the readers' documented limits (``fruitarm.safeyaml.YAML_LIMITS`` for
``--fruits``, ``fruitarm.designer.orchard.MAX_BYTES`` and ``YAML_LIMITS`` for ``--orchard``).
"""

from __future__ import annotations

import argparse
import json
import sys

from ..designer import PHYSICAL_INERTIA, design_arm, scaled_arm
from ..designer.fruits import FRUIT_NAMES, bundled_trees, fruit_set, load_fruits
from ..designer.orchard import OrchardError, design_orchard, read_orchard
from ..designer.sizing import RULES
from ..inertial import ImpossibleInertiaError
from ..models import INERTIA
from ..textsafe import LINE_CHARS, printable, shorten
from ..urdf import write_urdf
from . import cli_control, cli_tour

__all__ = ["build_parser", "main", "PROG"]

PROG = "fruitarm"


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2) instead of usage + message."""

    def error(self, message):
        self.exit(2, shorten(f"{self.prog}: error: {message}", LINE_CHARS) + "\n")


def _error(message: str) -> None:
    """One line on stderr, at most :data:`~fruitarm.textsafe.LINE_CHARS` characters."""
    print(shorten(message, LINE_CHARS), file=sys.stderr)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m fruitarm``."""
    p = _Parser(
        prog=PROG,
        description="Executable companion to Zhang (2014), "
        "Kinematics and Dynamics of Fruit Picking Robotic Manipulator.",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    d = sub.add_parser(
        "design",
        help="design a fruit picking arm for five fruits (thesis Ch. 5)",
        description="Design a fruit picking arm (link length a, base height b, "
        "base distance d) for five fruits given in the tree frame (m), and report "
        "the peak joint torques of picking them.",
    )
    for name in FRUIT_NAMES:
        d.add_argument(f"--{name}", nargs=3, metavar=("X", "Y", "Z"), help=f"{name} fruit (m)")
    d.add_argument(
        "--fruits",
        metavar="FILE",
        help=f"YAML file of the five fruits, or a bundled tree: {', '.join(bundled_trees())}",
    )
    d.add_argument("--rule", choices=RULES, default="thesis", help="sizing rule (default: thesis)")
    d.add_argument(
        "--inertia",
        choices=INERTIA,
        default=PHYSICAL_INERTIA,
        help=f"mass model of the links (default: {PHYSICAL_INERTIA}, physically possible at "
        "every length; suspension: the thesis's scaling, which reproduces Tables 5-1 and 5-2 "
        "but is no real body above a = 0.513 m)",
    )
    d.add_argument("--json", action="store_true", help="print the result as JSON")
    d.add_argument("--report", metavar="DIR", help="write PNG plots and report.html into DIR")
    _add_app_options(sub, d)
    cli_tour.add_options(d)
    cli_control.add_parser(sub)
    return p


def _fruits(args) -> dict:
    given = {n: getattr(args, n) for n in FRUIT_NAMES if getattr(args, n) is not None}
    base = load_fruits(args.fruits).as_dict() if args.fruits else {}
    base.update(given)
    return base


def _reasons(design) -> str:
    """``"left (2.31 m from the shoulder, beyond its reach of 1.74 m), ..."``."""
    return ", ".join(f"{n} ({why})" for n, why in design.unreachable_reasons().items())


def _design(args):
    fr = fruit_set(_fruits(args))
    # the app's design: one pick cycle (closed-form IK)
    return design_arm(fr, rule=args.rule, inertia=args.inertia, ik="closed")


def main(argv=None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_usage(sys.stderr)
        return 2
    if args.command == "app":
        return _run_app(args)
    if args.command == "control":
        return cli_control.main(args, _error)
    for opt in ("fruits", "report", "urdf", "orchard", "cover"):
        if getattr(args, opt, None) == "":
            _error(f"{PROG} design: error: --{opt}: the value is empty")
            return 2
    if args.orchard is not None or args.cover is not None:
        return _run_orchard(args)
    try:
        design = _design(args)
        extra = cli_tour.extend(design, args) if cli_tour.wanted(args) else {}
    except ValueError as exc:  # FruitError, the sizing rule's and the options' errors
        _error(f"{PROG} design: error: {exc}")
        return 2
    bad = design.unreachable()
    if bad:
        _error(f"{PROG} design: warning: the arm cannot reach {_reasons(design)}")
    if args.report:
        # deferred: the report writer imports matplotlib, too slow to load for every command
        from .html_report import ReportError, write_report

        try:
            write_report(design, args.report)
        except ReportError as exc:
            _error(f"{PROG} design: error: --report: {exc}")
            return exc.status
    if args.urdf and (status := _write_urdf(design.robot, args)):
        return status
    if args.json:
        print(json.dumps({**design.to_dict(), **extra}, indent=2))
    else:
        print(printable("\n".join([design.summary(), *cli_tour.text(extra)])))
        if args.report:
            print(printable(f"report written to {args.report}"))
    return 0


# ----------------------------------------------------------------------------- app and orchard
def _add_app_options(sub, design_parser) -> None:
    """The ``app`` subcommand; the ``--orchard``, ``--cover``, ``--urdf`` options of ``design``."""
    a = sub.add_parser(
        "app",
        help="start the designer in the browser (127.0.0.1 only)",
        description="Serve the Fruit Picking Arm Designer on "
        "http://127.0.0.1:PORT/ (never on other interfaces); Ctrl-C stops it.",
    )
    a.add_argument("--port", type=int, default=8765, help="port (default 8765; 0: any free port)")
    a.add_argument("--verbose", action="store_true", help="log every request on stderr")
    design_parser.add_argument(
        "--orchard",
        metavar="FILE",
        help="CSV (tree,fruit,x,y,z) or YAML "
        "of many trees' five fruits: per-tree, average and cover designs",
    )
    design_parser.add_argument(
        "--cover",
        metavar="F",
        help="with --orchard: share of the trees "
        "whose every fruit the cover design reaches (default 0.9)",
    )
    design_parser.add_argument(
        "--urdf",
        metavar="FILE",
        help="write the designed arm as URDF (with --orchard: the cover design)",
    )
    design_parser.add_argument(
        "--allow-impossible",
        action="store_true",
        help="with --urdf: write a physically impossible arm (e.g. --inertia suspension "
        "above a = 0.513 m) instead of refusing it; the file says so",
    )


def _run_app(args) -> int:
    from .designer_app import serve  # deferred: the server's page and http modules

    if not 0 <= args.port <= 65535:
        _error(f"{PROG} app: error: --port: {args.port} is not a port (0 ... 65535)")
        return 2
    try:
        return serve(args.port, verbose=args.verbose)
    except OSError as exc:
        _error(f"{PROG} app: error: --port {args.port}: {exc.strerror}")
        return 2


def _write_urdf(robot, args) -> int:
    """Write ``robot``'s URDF to ``args.urdf``; the exit status: 0, 1 (cannot or may not write)
    or 2 (a refused target: a directory, FIFO or device is never replaced), one line on
    stderr."""
    path = args.urdf
    try:
        write_urdf(robot, path, name="fruit_picking_arm", allow_impossible=args.allow_impossible)
    except ImpossibleInertiaError as exc:
        _error(
            f"{PROG} design: error: --urdf: {exc} (use --inertia {PHYSICAL_INERTIA}, "
            "or --allow-impossible to write it anyway)"
        )
        return 1
    except OSError as exc:
        _error(f"{PROG} design: error: --urdf: cannot write {shorten(path, 200)}: {exc.strerror}")
        return 1
    except ValueError as exc:  # e.g. a name or path the writer refuses
        _error(f"{PROG} design: error: --urdf: {exc}")
        return 2
    return 0


def _run_orchard(args) -> int:
    if args.orchard is None:
        _error(f"{PROG} design: error: --cover needs --orchard FILE")
        return 2
    given = [f"--{n}" for n in FRUIT_NAMES if getattr(args, n) is not None]
    if args.fruits or given or args.report:
        other = ", ".join(
            (["--fruits"] if args.fruits else []) + given + (["--report"] if args.report else [])
        )
        _error(f"{PROG} design: error: --orchard cannot be combined with {other}")
        return 2
    try:
        result = design_orchard(
            read_orchard(args.orchard),
            cover=0.9 if args.cover is None else args.cover,
            rule=args.rule,
        )
    except ValueError as exc:  # OrchardError: its field names the option, the message the line
        named = f"--{exc.field}: {exc}" if isinstance(exc, OrchardError) else str(exc)
        _error(f"{PROG} design: error: {named}")
        return 2
    if args.urdf:
        cover = result.cover.design  # the same arm in the mass model asked for
        arm = scaled_arm(cover.a, cover.b, cover.d, inertia=args.inertia)
        if status := _write_urdf(arm, args):
            return status
    print(json.dumps(result.to_dict(), indent=2) if args.json else printable(result.summary()))
    return 0
