"""Symbolic dynamics: derivation time, operation counts, and the generated closed-form torques
against our batch rne and a Python loop over Pinocchio's rnea.

    python benchmarks/symbolic.py

Everything is measured in this one run on this machine; nothing is asserted. All three torque
codes compute the same physics: the thesis's Puma 560, link inertias only (no motor inertia, no
friction), gravity (0, 0, -9.81) m/s^2.
"""
from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.pinocchio import to_pinocchio
from fruitarm.symbolic import codegen, generate
from fruitarm.symbolic.generated import puma560 as gen
from timing import best_interleaved, pin_loop, warm_allocator


def timed(fun):
    t0 = time.perf_counter()
    out = fun()
    return out, time.perf_counter() - t0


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
    print(f"  total derivation (A, B, C, G as sympy matrices)             {t_poly + t_expr:8.2f} s"
          "   (target < 60 s)")
    counts = codegen.op_counts(arm)
    print("\nsympy.count_ops of the independent entries of A (upper triangle), B, C, G")
    print(f"  expanded in sin(q_j), cos(q_j)          {counts['expanded']:6d}")
    print(f"  expanded, angle sums s_23, c_23         {counts['form']:6d}")
    print(f"  nested (Horner)                         {counts['nested']:6d}")
    print(f"  after CSE                               {counts['cse']:6d}")
    print(f"  generated tau code: arithmetic operations (straight-line link-frame recursion)  {counts['tau']:6d}")

    model = to_pinocchio(rigid, armature=False)
    rng = np.random.default_rng(0)
    print("\nPer-sample inverse dynamics, us/sample (best of interleaved runs)")
    heads = ("generated", "rne batch", "pin loop", "rne/gen", "pin/gen")
    print(f"{'N':>7s} " + " ".join(f"{h:>10s}" for h in heads))
    for N, repeat in ((1, 2000), (10_000, 30), ("10,000 warm", 30)):
        if isinstance(N, str):          # the same after glibc keeps freed memory (see dynamics.py)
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
        best = best_interleaved({"gen": lambda: gen.tau(*args), "rne": lambda: rigid.rne(*args),
                                 "pin": lambda: pin_loop(model, pin.rnea, q, qd, qdd)}, repeat)
        us = {k: v / N * 1e6 for k, v in best.items()}
        print(f"{label:>7s} {us['gen']:10.2f} {us['rne']:10.2f} {us['pin']:10.2f} "
              f"{us['rne'] / us['gen']:10.2f} {us['pin'] / us['gen']:10.2f}   max |gen - rne| = {err:.1e} N m")
    print("ratios > 1: the generated closed form is faster")


if __name__ == "__main__":
    main()
