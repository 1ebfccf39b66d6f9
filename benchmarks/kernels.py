"""The compiled kernels against Pinocchio, measured in this run (issues 9 and 21; no asserts).

    PYTHONPATH=. python benchmarks/kernels.py [--no-big]

First issue 21's table: per sample at N = 10,000, rne, gravload, inertia (lower triangle filled)
and accel against Pinocchio's own C++ algorithms in a C++ loop over the same samples
(benchmarks/pin_cpp.py builds it with g++; skipped with a line saying so without g++), thread count
matched (1 vs 1, 2 vs 2), best of interleaved rounds with the spread (best-worst of the rounds,
each round itself a best of 3), results checked equal before timing; beside it the figures the
issue printed; then the general D-H rne against the Puma's generated closed form (target within
1.5x). Then rne and accel of N different robots in one call (fruitarm.batch) against N samples of
one robot, at 1,000, 10,000 and 100,000 robots, each beside the floor of such a stream on this
machine (arithmetic alone beside a stream of each robot's bytes, against it from L1). Then
per-call time at N = 1 (argument checks included) of rne, gravload, inertia, accel against pin.rnea
/ computeGeneralizedGravity / crba / aba called from Python, and what limits inertia there (calling
compiled code, the Python around the kernel, the kernel itself); per-sample rne at N = 100 and
10,000 against a Python loop over pin.rnea (one thread each); "fresh" is this process before
glibc's allocator has seen a large array, "warm" after (see dynamics.py). Then fdyn of a 2 s Puma
free fall against solve_ivp over pin.aba; importing fruitarm and the first call of every core
function in a fresh process with the on-disk cache warm (their sum beside the floor that numba and
scipy set alone: importing numba, numba's first call of one cached function, importing
solve_ivp), and with an empty cache (cold compile); last, time per sample and peak memory
(ru_maxrss of a fresh process) at 10^4 and 10^6 samples.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

import numba
import numpy as np
import pinocchio as pin
from pin_cpp import run as run_cpp
from scipy.integrate import solve_ivp
from symbolic import compiled_closed_form
from timing import best_interleaved, pin_loop, spread, warm_allocator

import fruitarm as fa
from fruitarm import batch as bt
from fruitarm import dynamics as dy
from fruitarm import kernels
from fruitarm.kernels._lanes import EVERY, _prefetch
from fruitarm.pinocchio import to_pinocchio

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIRST = r"""
import time, json
t0 = time.perf_counter()
import numpy as np, fruitarm as fa
from fruitarm import dynamics as dy, kinematics as kin
t1 = time.perf_counter()
r = fa.puma560(); q = np.array(fa.QREADY) + 0.1; z = np.zeros(6)
dy.rne(r, q, z, z); dy.gravload(r, q); dy.inertia(r, q); dy.coriolis(r, q, z)
dy.accel(r, q, z, z); dy.friction(r, z); kin.fkine(r, q); kin.fkine_all(r, q); kin.jacob0(r, q)
fa.ikine(r, kin.fkine(r, q), q0=q + 0.01)
r.fdyn(0.01, q, z)
t2 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "first": t2 - t1}))
"""
FLOOR_MODULE = """
from numba import njit


@njit(cache=True)
def one(x):
    return x[0] + 1.0
"""
FLOOR = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])
import numpy as np
t0 = time.perf_counter()
import numba
t1 = time.perf_counter()
import floor_module
floor_module.one(np.zeros(1))
t2 = time.perf_counter()
from scipy.integrate import solve_ivp
t3 = time.perf_counter()
print(json.dumps({"numba": t1 - t0, "init": t2 - t1, "scipy": t3 - t2, "all": t3 - t0}))
"""
BIG = r"""
import json, resource, sys, time
import numpy as np
import fruitarm as fa
from fruitarm import dynamics as dy, kinematics as kin, ikine as ik
name, N = sys.argv[1], int(sys.argv[2])
r = fa.puma560()
q, qd = np.random.default_rng(0).uniform(-2, 2, (2, N, 6))
f = {"rne": lambda q, qd: dy.rne(r, q, qd, qd), "gravload": lambda q, qd: dy.gravload(r, q),
     "coriolis": lambda q, qd: dy.coriolis(r, q, qd), "inertia": lambda q, qd: dy.inertia(r, q),
     "accel": lambda q, qd: dy.accel(r, q, qd, qd), "fkine": lambda q, qd: kin.fkine(r, q),
     "fkine_all": lambda q, qd: kin.fkine_all(r, q),
     "jacob0": lambda q, qd: kin.jacob0(r, q), "ikine_all": lambda T, _: fa.ikine_all(r, T)}[name]
if name == "ikine_all":
    q = kin.fkine(r, q)
f(q[:10], qd[:10])
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.perf_counter(); out = f(q, qd); t = time.perf_counter() - t
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"us": t / N * 1e6, "peak_mb": peak / 1024, "inputs_mb": before / 1024,
                  "out_mb": out.nbytes / 2**20}))
"""


def _repeat(f, loops):
    """``f`` called ``loops`` times in one timed call (per-call times below a microsecond)."""
    return lambda: [f() for _ in range(loops)]


def n1_rows(robot, model, q, label):
    data = model.createData()
    z = np.zeros(6)
    pairs = {
        "rne": (lambda: dy.rne(robot, q, z, z), lambda: pin.rnea(model, data, q, z, z)),
        "gravload": (
            lambda: dy.gravload(robot, q),
            lambda: pin.computeGeneralizedGravity(model, data, q),
        ),
        "inertia": (lambda: dy.inertia(robot, q), lambda: pin.crba(model, data, q)),
        "accel": (lambda: dy.accel(robot, q, z, z), lambda: pin.aba(model, data, q, z, z)),
    }
    for name, (ours, ref) in pairs.items():
        loops = 2000
        t = best_interleaved({"ours": _repeat(ours, loops), "ref": _repeat(ref, loops)}, 7)
        a, b = t["ours"] / loops * 1e6, t["ref"] / loops * 1e6
        print(f"{name + ' N=1 ' + label:28s} {a:10.2f} us {b:10.2f} us {a / b:8.2f}x of pin")


def n1_limits(robot, model, q):
    """What limits inertia at N = 1 (issue 21 asks): the call split into the cost of calling
    compiled code (a no-op of the same signature, called by its entry point as the per-call path
    calls inertia1: the arguments unboxed), the entry point itself (that call +
    checks + sin/cos + CRBA) and the Python around it (the robot's table, the one-sample test,
    the output array), beside pin.crba from Python."""
    from numba import njit, types

    dy.inertia(robot, q)  # the entry point is compiled (or loaded) on its first call
    one = kernels.one
    sig = one.DISPATCHERS["inertia1"].signatures[0]
    noop = njit([types.int64(*sig)])(lambda P, q, out: 0)
    noop = noop.overloads[noop.signatures[0]].entry_point  # called as inertia1 is
    P, out, data = kernels.params(robot)[0], np.empty((robot.n, robot.n)), model.createData()
    loops = 2000
    calls = {
        "call": lambda: dy.inertia(robot, q),
        "entry": lambda: one.inertia1(P, q, out),
        "dispatch": lambda: noop(P, q, out),
        "pin": lambda: pin.crba(model, data, q),
    }
    t = best_interleaved({k: _repeat(f, loops) for k, f in calls.items()}, 7)
    us = {k: v / loops * 1e6 for k, v in t.items()}
    print(
        f"{'inertia N=1, what limits it':28s} {us['call']:10.2f} us = Python around the kernel "
        f"{us['call'] - us['entry']:.2f} + calling compiled code {us['dispatch']:.2f} + checks, "
        f"sin/cos and CRBA {us['entry'] - us['dispatch']:.2f}; pin.crba {us['pin']:.2f} us"
    )


def batch_rows(robot, model, rng, label):
    numba.set_num_threads(1)  # the Python loop runs on one thread: so do we here
    for threads in (1,):
        for N in (100, 10_000):
            q, qd, qdd = (rng.uniform(-np.pi, np.pi, (N, 6)) for _ in range(3))
            t = best_interleaved(
                {
                    "ours": lambda: robot.rne(q, qd, qdd),
                    "ref": lambda: pin_loop(model, pin.rnea, q, qd, qdd),
                },
                20 if N < 10_000 else 5,
            )
            a, b = t["ours"] / N * 1e6, t["ref"] / N * 1e6
            print(
                f"{f'rne N={N} {threads}thr {label}':28s} {a:10.3f} us {b:10.3f} us "
                f"{b / a:8.2f}x faster per sample"
            )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)


def fdyn_row(robot, model):
    data = model.createData()
    z = np.zeros(6)
    x0 = np.concatenate([fa.QREADY, z])

    def ref():
        solve_ivp(
            lambda t, x: np.concatenate([x[6:], pin.aba(model, data, x[:6], x[6:], z)]),
            (0, 2.0),
            x0,
            rtol=1e-9,
            atol=1e-10,
        )

    t = best_interleaved({"ours": lambda: robot.fdyn(2.0, fa.QREADY, z), "ref": ref}, 5)
    print(
        f"{'fdyn 2 s free fall':28s} {t['ours'] * 1e3:10.2f} ms {t['ref'] * 1e3:10.2f} ms "
        f"{t['ours'] / t['ref']:8.2f}x of solve_ivp+aba"
    )
    for model_name in ("rtb8", "rtb9"):
        r = fa.puma560(friction_model=model_name)
        t0 = time.perf_counter()
        r.fdyn(2.0, fa.QREADY, z)
        print(
            f"{'fdyn 2 s default ' + model_name:28s} {(time.perf_counter() - t0) * 1e3:10.2f}"
            " ms (Coulomb friction, stick-slip)"
        )


def subprocess_json(code, *args, env=None):
    out = subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        check=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def first_call_rows():
    env = dict(os.environ, PYTHONPATH=ROOT)
    subprocess_json(FIRST, env=env)  # primes the cache (an edited source file invalidates it)
    warm = subprocess_json(FIRST, env=env)
    print(f"{'import fruitarm':28s} {warm['import'] * 1e3:10.1f} ms")
    print(
        f"{'first calls, warm cache':28s} {warm['first'] * 1e3:10.1f} ms "
        "(all core functions incl. ikine, fdyn)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "floor_module.py"), "w") as f:
            f.write(FLOOR_MODULE)
        subprocess_json(FLOOR, tmp)  # compiles and caches the one function
        floor = min((subprocess_json(FLOOR, tmp) for _ in range(3)), key=lambda d: d["all"])
    # the floor's parts fall in both phases (numba is imported with fruitarm): it is a part of
    # their sum, not of the first calls alone
    print(f"{'import + first calls':28s} {(warm['import'] + warm['first']) * 1e3:10.1f} ms")
    print(
        f"{'  of which third-party':28s} {floor['all'] * 1e3:10.1f} ms (import numba "
        f"{floor['numba'] * 1e3:.0f}, numba's first cached call {floor['init'] * 1e3:.0f} incl. "
        f"its scipy.linalg import, solve_ivp import {floor['scipy'] * 1e3:.0f}; no fruitarm)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        cold = subprocess_json(FIRST, env=dict(env, NUMBA_CACHE_DIR=tmp))
    print(f"{'first calls, cold compile':28s} {cold['first'] * 1e3:10.1f} ms")


def big_rows():
    env = dict(os.environ, PYTHONPATH=ROOT)
    for name in (
        "rne",
        "gravload",
        "coriolis",
        "inertia",
        "accel",
        "fkine",
        "fkine_all",
        "jacob0",
        "ikine_all",
    ):
        small = subprocess_json(BIG, name, "10000", env=env)
        big = subprocess_json(BIG, name, "1000000", env=env)
        print(
            f"{name:10s} {small['us']:9.3f} us/sample at 1e4 {big['us']:9.3f} at 1e6; "
            f"peak RSS 1e6 {big['peak_mb']:7.0f} MB (inputs+runtime {big['inputs_mb']:5.0f}"
            f" MB, output {big['out_mb']:5.0f} MB)"
        )


# The issue's table (ns per sample, one thread, its machine): fruitarm, Pinocchio C++, target.
ISSUE = {
    "rne": ("323", "693", 0.33),
    "gravload": ("178", "436", 0.25),
    "inertia": ("388", "341-590", 0.5),
    "accel": ("846", "1,301", 0.33),
}


def cpp_table(robot, rng, N=10_000, rounds=5):
    """Issue 21's table: fruitarm against the C++ Pinocchio loop, per sample at N, 1 and 2
    threads, best of ``rounds`` interleaved rounds (C++ run, then ours) with the spread."""
    q, qd, qdd, tau = rng.uniform(-np.pi, np.pi, (4, N, 6))
    ours = {
        "rne": lambda: dy.rne(robot, q, qd, qdd),
        "gravload": lambda: dy.gravload(robot, q),
        "inertia": lambda: dy.inertia(robot, q),
        "accel": lambda: dy.accel(robot, q, qd, tau),
    }
    cpp, mine = {}, {}
    for _ in range(rounds):
        t = run_cpp(robot, q, qd, qdd, tau, repeats=3)
        if t is None:
            return
        for name in ours:
            for k in (1, 2):
                cpp.setdefault(f"{name} {k}", []).append(min(t[f"{name} {k}"]))
        for k in (1, 2):
            numba.set_num_threads(k)
            got = best_interleaved(ours, 3, every=True)
            for name, times in got.items():
                mine.setdefault(f"{name} {k}", []).append(min(times) / N * 1e9)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    errs = ", ".join(f"{k} {v:.0e}" for k, v in t["errors"].items())
    print(
        f"Against Pinocchio {t['pinocchio']}'s C++ loop (Eigen {t['eigen']}, "
        "g++ -O3 -march=native, "
        f"OpenMP, one Data per thread), N = {N:,}, ns/sample, best of {rounds} rounds "
        f"(spread: best-worst round); checked first: max relative difference {errs}"
    )
    head = ("what", "thr", "fruitarm", "spread", "C++ pin", "spread", "ratio", "target", "issue")
    print(f"{head[0]:10s} {head[1]:>3s} " + " ".join(f"{h:>11s}" for h in head[2:]))
    for name, (was, pin_was, target) in ISSUE.items():
        for k in (1, 2):
            a, b = mine[f"{name} {k}"], cpp[f"{name} {k}"]
            ratio = min(a) / min(b)
            issue = f"{was}/{pin_was}" if k == 1 else ""
            print(
                f"{name:10s} {k:3d} {min(a):11.0f} {spread(a):>11s} {min(b):11.0f} "
                f"{spread(b):>11s} {ratio:10.2f}x {'<= ' + str(target):>11s} {issue:>11s}"
            )


def closed_form_row(rng, N=10_000):
    """The general D-H rne kernel against the Puma's generated closed form (benchmarks/symbolic:
    the same physics, link inertias only, compiled by numba too), one thread, N samples."""
    rigid = fa.puma560().nomotor().nofriction("all")
    q, qd, qdd = rng.uniform(-np.pi, np.pi, (3, N, 6))
    out = np.empty((N, 6))
    gen = compiled_closed_form()
    gen(q, qd, qdd, out)
    err = np.abs(out - dy.rne(rigid, q, qd, qdd)).max()
    numba.set_num_threads(1)
    t = best_interleaved(
        {"rne": lambda: dy.rne(rigid, q, qd, qdd), "gen": lambda: gen(q, qd, qdd, out)},
        15,
        every=True,
    )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    a, b = (min(t[k]) / N * 1e9 for k in ("rne", "gen"))
    print(
        f"{'rne (D-H) vs closed form':28s} {a:10.0f} ns {b:10.0f} ns {a / b:8.2f}x of the closed "
        f"form (target <= 1.5; spread {spread(t['rne'])}, {spread(t['gen'])}; "
        f"max difference {err:.0e} N m)"
    )


def batch_params_rows(robot, rng, sizes=(1_000, 10_000, 100_000)):
    """Per-sample time of N different robots in one call (masses etc. +-20 %) against N samples
    of one robot, one thread, best of 11 interleaved rounds (and the median of each round's own
    ratio, which a load that comes and goes moves less). Each robot's kernels read 7 columns per
    joint (mass, centre of mass, the inertia's diagonal: the Puma has no products of inertia;
    the lengths, motor inertia and friction are the robot's): 336 B for the Puma, one
    contiguous stream (the lane table, prefetched two blocks ahead, a joint's lines in pieces
    spread over the kernel's passes). At N = 1,000 the tables stay in the core's cache; at
    10,000 and more they stream from memory.

    Beside each, in the same rounds, the floor of that stream on this machine (:func:`_floor`):
    arithmetic alone, as long as one robot's, beside the same bytes per sample from memory with
    the prefetch spread evenly, against the same code with those bytes in L1. One robot reads no
    such bytes, so where the floor is above 1 no batch over robots can reach one robot's speed;
    a batch at the floor's ratio loses nothing to the way it reads its robots. The last line
    is numpy summing the table: the best one core reads it."""
    numba.set_num_threads(1)
    for N in sizes:
        p = bt.robot_params(robot) * rng.uniform(0.8, 1.2, (N, robot.n, 10))
        batch = bt.batch_params(robot, p)
        q, qd, qdd = rng.uniform(-np.pi, np.pi, (3, N, robot.n))
        T = batch.body  # the lane table: one contiguous stream
        read = T.shape[1] * T.shape[2] * 8  # the bytes per robot the kernels read
        x, out = rng.random(N), np.empty(N)
        pairs = {
            "rne": (
                lambda: dy.rne(robot, q, qd, qdd),
                lambda: bt.rne_batch_params(batch, q, qd, qdd),
            ),
            "accel": (
                lambda: dy.accel(robot, q, qd, qdd),
                lambda: bt.accel_batch_params(batch, q, qd, qdd),
            ),
        }
        for name, (one, many) in pairs.items():
            one(), many()  # compiled and the pages touched before the clock runs
            reps = _floor_reps(x, T, out, best_interleaved({"one": one}, 3)["one"])
            runs = {
                "one": one,
                "many": many,
                "floor": lambda: _floor(x, T, reps, out),
                "floor L1": lambda: _floor(x, T[:1], reps, out),
            }
            t = best_interleaved(runs, 11, every=True)
            a, b = (min(t[k]) / N * 1e9 for k in ("many", "one"))
            paired = float(np.median(np.divide(t["many"], t["one"])))  # each round's own ratio
            f = min(t["floor"]) / min(t["floor L1"])
            f_paired = float(np.median(np.divide(t["floor"], t["floor L1"])))
            print(
                f"{f'{name} {N:,} robots, 1thr':28s} {a:10.0f} ns {b:10.0f} ns {a / b:8.2f}x of "
                f"one robot (median of the rounds' own ratios {paired:.2f}x; spread "
                f"{spread(t['many'])}, {spread(t['one'])}); the floor {f:.2f}x (median "
                f"{f_paired:.2f}x): arithmetic as long beside the same {read} B "
                "per sample from memory"
            )
    t = best_interleaved({"sum": batch.body.sum}, 7)["sum"]
    rate = batch.body.nbytes / t
    print(
        f"{'reading the robots (memory)':28s} {read / rate * 1e9:10.0f} ns per robot's "
        f"{read} B read ({rate / 1e9:.1f} GB/s: numpy summing the lane table of {batch.N:,} "
        "robots)"
    )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)


@numba.njit(boundscheck=False, error_model="numpy")
def _floor(x, T, reps, out):
    """Arithmetic alone (``reps`` dependent multiply-adds per lane and column, none on ``T``)
    beside a stream of the lane table ``T`` (nb, n, K, 16), one block per 16 samples (block
    ``b % nb``: with one block, the same bytes from L1), each value read once, each column's two
    lines prefetched two blocks ahead (the kernels' ``_prefetch``) as the column comes up
    (spread evenly over the block's arithmetic, the best a kernel can do: a burst of 10 lines
    or more was slower on this VM)."""
    acc, s = np.empty(16), np.zeros(16)
    nb, n, K = T.shape[0], T.shape[1], T.shape[2]
    for b in range(x.shape[0] // 16):
        t = b % nb
        for k in range(16):
            acc[k] = x[b * 16 + k]
        for j in range(n):
            for c in range(K):
                if nb > 1:
                    _prefetch(T, b * 16, j, (c, K, EVERY))  # column c's 2 lines, 2 blocks on
                for _ in range(reps):
                    for k in range(16):
                        acc[k] = acc[k] * 0.9999999 + 1e-9
                for k in range(16):
                    s[k] += T[t, j, c, k]
        for k in range(16):
            out[b * 16 + k] = acc[k] + s[k]


def _floor_reps(x, T, out, one):
    """The ``reps`` of :func:`_floor` whose arithmetic (from L1) takes about ``one`` seconds."""
    _floor(x, T[:1], 1, out)
    t1 = best_interleaved({"1": lambda: _floor(x, T[:1], 1, out)}, 3)["1"]
    t4 = best_interleaved({"4": lambda: _floor(x, T[:1], 4, out)}, 3)["4"]
    per = max((t4 - t1) / 3, 1e-12)  # one more rep; the rest is the loop around it
    return max(1, round(1 + (one - t1) / per))


def main():
    rng = np.random.default_rng(0)
    robot = fa.puma560().nofriction("all")
    model = to_pinocchio(robot)
    q = np.array(fa.QREADY) + 0.1
    robot.rne(q, q, q)
    print(f"numba {numba.__version__}, {numba.config.NUMBA_NUM_THREADS} threads available")
    cpp_table(robot, rng)
    closed_form_row(rng)
    batch_params_rows(robot, rng)
    print(f"{'what':28s} {'fruitarm':>13s} {'pinocchio':>13s} {'ratio':>9s}")
    n1_rows(robot, model, q, "fresh")
    batch_rows(robot, model, rng, "fresh")
    warm_allocator()
    n1_rows(robot, model, q, "warm")
    n1_limits(robot, model, q)
    batch_rows(robot, model, rng, "warm")
    fdyn_row(robot, model)
    first_call_rows()
    if "--no-big" not in sys.argv:
        big_rows()


if __name__ == "__main__":
    main()
