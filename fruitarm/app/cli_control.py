"""``python -m fruitarm control``: a controller running the pick cycle of a tree's designed arm.

    python -m fruitarm control --fruits peach --controller computed-torque|pd-gravity|pid --json
    python -m fruitarm control --fruits citrus --controller pid --rate 500 --noise 1e-4 --seed 1
    python -m fruitarm control --fruits peach --controller computed-torque --robustness 1000

The plant, the reference and the laws are :mod:`fruitarm.control`'s. ``--json`` prints
:meth:`fruitarm.control.ControlResult.to_dict` (``tracking_error_max_rad`` one value per joint,
``energy_j``, ...) with the design's ``a, b, d``; ``--robustness N`` adds the summary of N
draws of a model off by up to ±20 % (one pick, :mod:`fruitarm.control.robust`).
Bad input: exit 2 and one line on stderr.
"""

from __future__ import annotations

import json

from ..control import CONTROLLERS, pick_reference, plant, run, torque_limits
from ..control.robust import robustness
from ..designer import PHYSICAL_INERTIA, design_arm, load_fruits
from ..designer.fruits import FRUIT_NAMES, bundled_trees
from ..models import INERTIA

__all__ = ["add_parser", "main"]


def add_parser(sub) -> None:
    """The ``control`` subcommand's options."""
    c = sub.add_parser(
        "control",
        help="simulate a controller over the pick cycle of a designed arm (beyond the thesis)",
        description="Design the arm for a tree, then simulate a discrete-time controller "
        "tracking its pick cycle on the arm with the Puma's motor friction.",
    )
    c.add_argument(
        "--fruits",
        required=True,
        metavar="FILE",
        help=f"YAML file of the five fruits, or a bundled tree: {', '.join(bundled_trees())}",
    )
    c.add_argument("--controller", required=True, choices=CONTROLLERS)
    c.add_argument(
        "--inertia",
        choices=INERTIA,
        default=PHYSICAL_INERTIA,
        help=f"mass model of the links (default: {PHYSICAL_INERTIA}, physically possible)",
    )
    c.add_argument("--rate", type=float, default=200.0, help="control rate in Hz (default 200)")
    c.add_argument(
        "--omega", type=float, default=20.0, help="closed-loop natural frequency, rad/s"
    )
    c.add_argument(
        "--margin",
        type=float,
        default=1.0,
        help="torque limits as a multiple of the chapter-5 motor sizing (default 1)",
    )
    c.add_argument("--noise", type=float, default=0.0, help="joint-angle sensor noise, rad (std)")
    c.add_argument("--seed", type=int, default=0, help="seed of the sensor noise and the draws")
    c.add_argument(
        "--pick",
        choices=FRUIT_NAMES,
        action="append",
        help="pick only this fruit (repeat for more; default all five)",
    )
    c.add_argument(
        "--robustness", type=int, metavar="N", help="also N draws of a model off by up to 20 %%"
    )
    c.add_argument("--json", action="store_true", help="print the result as JSON")


def _check(args) -> None:
    for name, v in (("--rate", args.rate), ("--omega", args.omega)):
        if not (0 < v < float("inf")):
            raise ValueError(f"{name}: {v} must be a finite number > 0")
    if not (0 < args.margin < float("inf")):
        raise ValueError(f"--margin: {args.margin} must be a finite factor > 0")
    if not (0 <= args.noise < 1):
        raise ValueError(f"--noise: {args.noise} rad must be in [0, 1)")
    if args.rate > 10_000:
        raise ValueError(f"--rate: {args.rate} Hz is above the limit of 10000 Hz")
    if args.robustness is not None and not 1 <= args.robustness <= 10_000:
        raise ValueError(f"--robustness: {args.robustness} draws must be in 1 ... 10000")


def main(args, error) -> int:
    """Run the ``control`` subcommand; ``error(message)`` prints one line on stderr."""
    try:
        _check(args)
        design = design_arm(load_fruits(args.fruits), inertia=args.inertia)
        picks = None if not args.pick else [FRUIT_NAMES.index(p) for p in args.pick]
        ref = pick_reference(design, picks)
        res = run(
            design,
            args.controller,
            rate=args.rate,
            margin=args.margin,
            omega=args.omega,
            reference=ref,
            noise=(args.noise, 0.0),
            rng=args.seed,
        )
        out = {"a": design.a, "b": design.b, "d": design.d, **res.to_dict()}
        out["torque_limits_nm"] = torque_limits(design, args.margin).tolist()
        if args.robustness:
            worst = int(max(range(5), key=lambda i: design.max_torque_array()[i, 1]))
            rb = robustness(
                plant(design),
                args.controller,
                pick_reference(design, [picks[0] if picks else worst], return_leg=False),
                design.qready,
                draws=args.robustness,
                limits=torque_limits(design, args.margin),
                omega=args.omega,
                rng=args.seed,
            )
            out["robustness"] = rb.summary()
    except ValueError as exc:
        error(f"fruitarm control: error: {exc}")
        return 2
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"{res.name} control of the {args.fruits} arm (a = {design.a:.3f} m), {args.rate:g} Hz")
    print(f"  {'joint':>5} {'max |e| rad':>12} {'RMS e rad':>10} {'peak N m':>9}")
    for j in range(len(res.tracking_error_max)):
        print(
            f"  {j + 1:>5} {res.tracking_error_max[j]:12.2e} {res.tracking_error_rms[j]:10.2e} "
            f"{res.peak_torque[j]:9.1f}"
        )
    print(f"  energy {res.energy:.1f} J over {out['duration_s']:.2f} s")
    if "robustness" in out:
        r = out["robustness"]
        print(f"  robustness ({r['draws']} models off by up to 20 %): worst max |e| rad")
        print("   ", ", ".join(f"{v:.2e}" for v in r["worst_error_max_rad"]))
    return 0
