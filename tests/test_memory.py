"""Batch functions allocate only their output: peak memory at 2e5 samples, in a fresh process.

tracemalloc sees numpy's allocations; the kernels' own scratch (numba) is a few n-sized arrays."""

import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
CODE = r"""
import json, sys, tracemalloc
import numpy as np
import fruitarm as fa
from fruitarm import dynamics as dy, kinematics as kin
name, N = sys.argv[1], int(sys.argv[2])
robot = fa.puma560()
calls = {"coriolis": lambda q, qd: dy.coriolis(robot, q, qd),
         "inertia": lambda q, qd: dy.inertia(robot, q),
         "accel": lambda q, qd: dy.accel(robot, q, qd, qd),
         "rne": lambda q, qd: dy.rne(robot, q, qd, qd),
         "fkine_all": lambda q, qd: kin.fkine_all(robot, q),
         "jacob0": lambda q, qd: kin.jacob0(robot, q),
         "gravload": lambda q, qd: dy.gravload(robot, q),
         "ikine_all": lambda T, _: fa.ikine_all(robot, T)}
q, qd = np.random.default_rng(0).uniform(-2, 2, (2, N, 6))
if name == "ikine_all":                      # poses in, the input is T (N, 4, 4)
    q = kin.fkine(robot, q)
calls[name](q[:10], qd[:10])                 # load the kernel before measuring
tracemalloc.start()                          # numpy's allocations are traced
out = calls[name](q, qd)
print(json.dumps({"peak": tracemalloc.get_traced_memory()[1], "out": out.nbytes}))
"""


@pytest.mark.parametrize(
    "name", ["coriolis", "inertia", "accel", "rne", "fkine_all", "jacob0", "gravload", "ikine_all"]
)
def test_peak_memory_is_the_output(name):
    N = 200_000
    res = subprocess.run(
        [sys.executable, "-c", CODE, name, str(N)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=True,
        timeout=120,
    )
    got = json.loads(res.stdout.strip().splitlines()[-1])
    # the output itself plus at most one input-sized temporary (a dtype conversion or a copy);
    # ikine_all works in chunks of CHUNK poses, each with temporaries of ~3 kB a pose
    chunk, inp = (16384 * 3200, 16) if name == "ikine_all" else (0, 6)
    assert got["peak"] <= got["out"] + N * inp * 8 + chunk + (1 << 20), got
