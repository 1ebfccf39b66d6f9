"""Timings of the Fruit Picking Arm Designer (thesis Ch. 5). Run: ``.venv/bin/python
benchmarks/designer.py``.

Targets of issue 4: Tables 5-1 and 5-2 together under 1 s; a canopy of 10,000 fruits under 10 s.
The canopy's dynamics (10,000 approach legs x 36 samples in one batch RNE) is also timed against
Pinocchio's RNEA on the same samples, one call per sample, as the project's reference.
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin
from timing import best

from fruitarm.designer import design_arm, load_fruits
from fruitarm.designer.coverage import coverage, ellipsoid
from fruitarm.designer.cycle import approach
from fruitarm.pinocchio import to_pinocchio
from fruitarm.thesis.ch5 import compare_tables, reproduce_table_5_1, reproduce_table_5_2


def main():
    t_tables, _ = best(lambda: (reproduce_table_5_1(), reproduce_table_5_2()))
    t_cmp, _ = best(compare_tables)
    print(f"Tables 5-1 + 5-2 regenerated      {1e3 * t_tables:8.1f} ms   (target < 1000 ms)")
    print(f"  with the cell-by-cell compare_tables {1e3 * t_cmp:8.1f} ms")

    peach = load_fruits("peach")
    t_design, d = best(lambda: design_arm(peach))
    t_cycle, _ = best(lambda: d.pick_cycle(), repeat=3)
    print(f"design_arm (peach)                {1e3 * t_design:8.1f} ms")
    print(f"pick cycle (10 ikine paths, rne)  {1e3 * t_cycle:8.1f} ms")

    f = d.points()
    P = ellipsoid(
        (f.max(0) + f.min(0)) / 2, np.maximum((f.max(0) - f.min(0)) / 2, 0.05), 10_000, rng=0
    )
    t_cov, cov = best(lambda: coverage(d, P), repeat=3)
    print(
        f"canopy coverage, 10,000 fruits    {1e3 * t_cov:8.1f} ms   (target < 10000 ms), "
        f"{100 * cov.fraction:.1f} % reached"
    )

    q, qd, qdd = (x.reshape(-1, 3) for x in approach(cov.q[cov.within_limits], d.t))
    t_rne, _ = best(lambda: d.robot.rne(q, qd, qdd), repeat=3)
    model = to_pinocchio(d.robot)
    data = model.createData()
    m = min(len(q), 50_000)
    t0 = time.perf_counter()
    for i in range(m):
        pin.rnea(model, data, q[i], qd[i], qdd[i])
    t_pin = (time.perf_counter() - t0) * len(q) / m
    print(
        f"  batch rne of {len(q):,} samples      {1e3 * t_rne:8.1f} ms; Pinocchio rnea loop "
        f"{1e3 * t_pin:8.1f} ms (ratio {t_pin / t_rne:.1f}x)"
    )


if __name__ == "__main__":
    main()
