"""Symbolic dynamics: derivation time, operation counts, and the generated closed-form torques
against our batch rne and a Python loop over Pinocchio's rnea.

    python benchmarks/symbolic.py

Everything is measured in this one run on this machine; nothing is asserted. All three torque
codes compute the same physics: the thesis's Puma 560, link inertias only (no motor inertia, no
friction), gravity (0, 0, -9.81) m/s^2.
"""

from __future__ import annotations

import inspect
import math
import re
import time

import numba
import numpy as np
import pinocchio as pin
from timing import best_interleaved, pin_loop, warm_allocator

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.pinocchio import to_pinocchio
from fruitarm.symbolic import codegen, generate
from fruitarm.symbolic.generated import puma560 as gen


def timed(fun):
    t0 = time.perf_counter()
    out = fun()
    return out, time.perf_counter() - t0


def compiled_closed_form():
    """The generated straight-line ``_tau`` compiled by numba, as the kernels are, with a loop over
    samples: ``(Q, QD, QDD, out)`` (N, 6) each. Its ``del`` lines (they free numpy temporaries in
    the generated module's batch mode) are dropped: numba does not take ``del``."""
    src = "\n".join(
        line for line in inspect.getsource(gen._tau).splitlines() if not re.match(r"\s+del ", line)
    )
    ns = {}
    exec(src, ns)  # our own generated file, not user input
    tau = numba.njit(ns["_tau"])

    @numba.njit
    def batch(Q, QD, QDD, out):
        for i in range(Q.shape[0]):
            q, u, w = Q[i], QD[i], QDD[i]
            r = tau(
                math.sin(q[1]),
                math.cos(q[1]),
                math.sin(q[2]),
                math.cos(q[2]),
                math.sin(q[3]),
                math.cos(q[3]),
                math.sin(q[4]),
                math.cos(q[4]),
                (u[0], u[1], u[2], u[3], u[4], u[5]),
                (w[0], w[1], w[2], w[3], w[4], w[5]),
            )
            for j in range(6):
                out[i, j] = r[j]

    return batch


def compiled_rows(rigid, model, rng):
    """Per-sample time at N = 10,000 of the compiled closed form, the compiled recursion (the
    library's rne kernel) and the Pinocchio loop."""
    batch = compiled_closed_form()
    N = 10_000
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (N, 6)) for _ in range(3))
    out = np.empty((N, 6))
    t0 = time.perf_counter()
    batch(q, qd, qdd, out)
    compile_s = time.perf_counter() - t0
    err = np.abs(out - rigid.rne(q, qd, qdd)).max()
    numba.set_num_threads(1)
    best = best_interleaved(
        {
            "gen": lambda: batch(q, qd, qdd, out),
            "rne": lambda: rigid.rne(q, qd, qdd),
            "pin": lambda: pin_loop(model, pin.rnea, q, qd, qdd),
        },
        20,
    )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    us = {k: v / N * 1e6 for k, v in best.items()}
    print(
        f"\nCompiled the same way (numba, one thread), N = {N:,}, us/sample "
        f"(closed form compiled in {compile_s:.1f} s)"
    )
    print(f"  generated closed form (straight-line)    {us['gen']:8.3f}")
    print(
        f"  recursion kernel (fruitarm rne)          {us['rne']:8.3f}   "
        f"{us['rne'] / us['gen']:5.2f}x the closed form's time"
    )
    print(
        f"  Pinocchio rnea loop                      {us['pin']:8.3f}   "
        f"{us['pin'] / us['gen']:5.2f}x"
    )
    print(
        f"  max |closed form - rne| = {err:.1e} N m (the closed form is this Puma's only; the "
        "kernel takes any robot)"
    )


def main():
    robot = fa.puma560()
    rigid = robot.nomotor()
    arm, t_poly = timed(lambda: sy.armstrong(robot))
    _, t_expr = timed(lambda: arm.matrices())
    _, t_link = timed(lambda: sy.rne(robot, frame="link"))
    _, t_base = timed(lambda: sy.rne(robot, frame="base"))
    _, t_gen = timed(generate.source)
    print("Symbolic derivation of the 6-joint Puma 560 (one core)")
    print(f"  A, B, C, G by special-input recursions (exact polynomials)  {t_poly:8.2f} s")
    print(f"  ... converted to sympy matrices                             {t_expr:8.2f} s")
    print(f"  full tau(q, qd, qdd), link-frame recursion (2-12 ... 2-31)  {t_link:8.2f} s")
    print(f"  full tau(q, qd, qdd), base-frame recursion (2-8 ... 2-28)   {t_base:8.2f} s")
    print(f"  whole generated module (derive, nest, CSE, print)          {t_gen:8.2f} s")
    print(
        f"  total derivation (A, B, C, G as sympy matrices)             {t_poly + t_expr:8.2f} s"
        "   (target < 60 s)"
    )
    counts = codegen.op_counts(arm)
    print("\nsympy.count_ops of the independent entries of A (upper triangle), B, C, G")
    print(f"  expanded in sin(q_j), cos(q_j)          {counts['expanded']:6d}")
    print(f"  expanded, angle sums s_23, c_23         {counts['form']:6d}")
    print(f"  nested (Horner)                         {counts['nested']:6d}")
    print(f"  after CSE                               {counts['cse']:6d}")
    print(
        f"  generated tau code: arithmetic operations (straight-line link-frame recursion)  "
        f"{counts['tau']:6d}"
    )

    model = to_pinocchio(rigid, armature=False)
    rng = np.random.default_rng(0)
    print("\nPer-sample inverse dynamics, us/sample (best of interleaved runs)")
    heads = ("generated", "rne batch", "pin loop", "rne/gen", "pin/gen")
    print(f"{'N':>7s} " + " ".join(f"{h:>10s}" for h in heads))
    for N, repeat in ((1, 2000), (10_000, 30), ("10,000 warm", 30)):
        if isinstance(N, str):  # the same after glibc keeps freed memory (see dynamics.py)
            warm_allocator()
            label, N = N, 10_000
        else:
            label = f"{N:7d}"
        q, qd, qdd = (rng.uniform(-np.pi, np.pi, (N, 6)) for _ in range(3))
        if N == 1:
            args = (q[0], qd[0], qdd[0])
        else:
            args = (q, qd, qdd)
        err = np.abs(gen.tau(*args) - rigid.rne(*args)).max()
        best = best_interleaved(
            {
                "gen": lambda: gen.tau(*args),
                "rne": lambda: rigid.rne(*args),
                "pin": lambda: pin_loop(model, pin.rnea, q, qd, qdd),
            },
            repeat,
        )
        us = {k: v / N * 1e6 for k, v in best.items()}
        print(
            f"{label:>7s} {us['gen']:10.2f} {us['rne']:10.2f} {us['pin']:10.2f} "
            f"{us['rne'] / us['gen']:10.2f} {us['pin'] / us['gen']:10.2f}   max |gen - rne| "
            f"= {err:.1e} N m"
        )
    print("ratios > 1: the generated closed form is faster")
    compiled_rows(rigid, model, rng)


if __name__ == "__main__":
    main()
