"""Per-sample timing of our batch rne / fkine / ikine_all against a Python loop over Pinocchio.

    python benchmarks/dynamics.py

Everything is measured in this one run on this machine and printed as ratios; nothing is asserted.

rne runs as a compiled kernel (fruitarm.kernels) that allocates only its output; the rows are
still measured twice, "cold" (fresh process) and "warm" (after one 16 MB temporary, which raises
glibc's mmap/trim thresholds), to show that the allocator no longer matters. The full table of
issue 9 (N = 1, threads, fdyn, first-call and compile times, 10^6 samples) is kernels.py.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from timing import best_of, pin_loop, warm_allocator

import fruitarm as fa
from fruitarm.pinocchio import to_pinocchio


def rne_rows(robot, model, rng, label):
    for N in (1, 100, 10_000):
        q, qd, qdd = (rng.uniform(-np.pi, np.pi, (N, 6)) for _ in range(3))
        reps = 20 if N < 10_000 else 7
        ours = best_of(lambda: robot.rne(q, qd, qdd), reps) / N * 1e6
        ref = best_of(lambda: pin_loop(model, pin.rnea, q, qd, qdd), reps) / N * 1e6
        print(
            f"{'rne (batch) vs pin.rnea, ' + label:34s} {N:6d} {ours:15.2f} {ref:19.2f} "
            f"{ref / ours:9.2f}"
        )


def main():
    rng = np.random.default_rng(0)
    robot = fa.puma560().nofriction("all")
    model = to_pinocchio(robot)
    print(
        f"{'what':34s} {'N':>6s} {'ours us/sample':>15s} {'pin loop us/sample':>19s} "
        f"{'pin/ours':>9s}"
    )
    rne_rows(robot, model, rng, "cold")
    warm_allocator()
    rne_rows(robot, model, rng, "warm")
    N = 10_000
    q = rng.uniform(-np.pi, np.pi, (N, 6))
    data = model.createData()
    fid = model.getFrameId("tool")

    def pin_fk():
        for qi in q:
            pin.framesForwardKinematics(model, data, qi)
            _ = data.oMf[fid].homogeneous  # the (4, 4) pose, as fkine returns it

    ours = best_of(lambda: robot.fkine(q)) / N * 1e6
    ref = best_of(pin_fk) / N * 1e6
    print(
        f"{'fkine vs pin.framesForwardKin.':34s} {N:6d} {ours:15.2f} {ref:19.2f} {ref / ours:9.2f}"
    )
    try:
        from fruitarm.ik import ikine_all
    except ImportError:
        print("ikine_all: not available")
        return
    T = robot.fkine(q)
    t = best_of(lambda: ikine_all(robot, T))
    print(
        f"{'ikine_all (8 solutions)':34s} {N:6d} {t / N * 1e6:15.2f} {'-':>19s} {'-':>9s}"
        f"   total {t * 1e3:.1f} ms for 10,000 poses"
    )


if __name__ == "__main__":
    main()
