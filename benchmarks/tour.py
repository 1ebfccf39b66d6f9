"""Timings of the picking tour (fruitarm.designer.tour).

Run: ``.venv/bin/python benchmarks/tour.py``.

Target of issue 18: a tour of 200 fruits under 2 s. Printed beside it, measured in the same run:
the tour's own torque work (the leg durations, ``legs``, of its 3N + 1 legs through the batch
RNE) and, as the reference, Pinocchio's RNEA over the same samples, one call per sample.
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin
from timing import best

from fruitarm.designer import PHYSICAL_INERTIA, design_arm, load_fruits
from fruitarm.designer.coverage import crown_fruits
from fruitarm.designer.tour import SAMPLES, cycle_limits, legs, picking_tour
from fruitarm.pinocchio import to_pinocchio


def main():
    for tree in ("peach", "citrus", "hedge"):
        d = design_arm(load_fruits(tree), inertia=PHYSICAL_INERTIA)
        lim = cycle_limits(d)
        for n in (200, 1000):
            P = crown_fruits(d.points(), n, np.random.default_rng(1))
            t_tour, tour = best(lambda: picking_tour(d, P, lim), repeat=3)
            rr = tour.reach_and_return["total_time"]
            print(
                f"{tree:<7} tour of {n:>5,} fruits ({len(tour.order):>4} reached) "
                f"{1e3 * t_tour:8.1f} ms"
                + ("   (target < 2000 ms)" if n == 200 else "")
                + f"; {tour.total_time:7.1f} s against {rr:7.1f} s reach-and-return"
            )
    d = design_arm(load_fruits("peach"), inertia=PHYSICAL_INERTIA)
    lim = cycle_limits(d)
    Q = picking_tour(d, crown_fruits(d.points(), 200, np.random.default_rng(1)), lim).q
    Q = Q[np.all(np.isfinite(Q), axis=1)]
    q0 = np.tile(d.qready, (len(Q), 1))
    t_legs, _ = best(lambda: legs(d.robot, q0, Q, lim), repeat=3)
    model, data = to_pinocchio(d.robot), None
    data = model.createData()
    S = len(Q) * SAMPLES
    qs = np.repeat(Q, SAMPLES, axis=0)
    t0 = time.perf_counter()
    for i in range(S):
        pin.rnea(model, data, qs[i], qs[i], qs[i])
        pin.computeGeneralizedGravity(model, data, qs[i])
    t_pin = time.perf_counter() - t0
    print(
        f"legs of {len(Q)} fruits ({S:,} samples: rne + gravload) {1e3 * t_legs:8.1f} ms; "
        f"Pinocchio rnea + gravity loop {1e3 * t_pin:8.1f} ms (ratio {t_pin / t_legs:.1f}x)"
    )


if __name__ == "__main__":
    main()
