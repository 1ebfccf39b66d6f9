"""Pinocchio's own C++ loop as the reference of the batch kernels (issue 21's anchor).

Builds ``benchmarks/cpp/pin_loop.cpp`` with g++ against the ``pin`` wheel's headers and the
cmeel Eigen headers (header-only, ``-O3 -march=native``, OpenMP) into ``benchmarks/cpp/build/``
(rebuilt when the source is newer), writes the model (built as
:func:`fruitarm.pinocchio.to_pinocchio` builds it) and the samples, runs it, checks its rnea,
computeGeneralizedGravity, crba (lower triangle filled) and aba against fruitarm to ~1e-12
before any time is used, and returns its per-sample times (ns) of every repeat, for 1 and 2
threads. ``None`` (and a line saying why) where g++ or the headers are missing.

    python benchmarks/pin_cpp.py [--build]   # builds, checks and prints the C++ loop's times
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile

import numpy as np

from fruitarm.kinematics import joint_placements

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.join(HERE, "cpp", "pin_loop.cpp")
EXE = os.path.join(HERE, "cpp", "build", "pin_loop")
# Pinocchio's exported compile definitions (its CMake config): a joint variant of 25 types.
DEFINES = (
    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
    "-DNDEBUG",
)
FLAGS = ("-std=c++17", "-O3", "-march=native", "-fopenmp")
TOL = 1e-12  # relative to the largest magnitude of each result


def prefix() -> str:
    """The cmeel prefix of the venv's wheels (pin's and Eigen's headers)."""
    return os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix")


def compile_command() -> list[str]:
    inc = os.path.join(prefix(), "include")
    return [
        "g++",
        *FLAGS,
        *DEFINES,
        f"-I{inc}",
        f"-I{os.path.join(inc, 'eigen3')}",
        SRC,
        "-o",
        EXE,
    ]


def build() -> str | None:
    """Build the program if needed; the path of the executable, or None (a line says why)."""
    if shutil.which("g++") is None:
        print("C++ Pinocchio loop: skipped (no g++ on this machine)")
        return None
    inc = os.path.join(prefix(), "include")
    for need in ("pinocchio/algorithm/rnea.hpp", "eigen3/Eigen/Core"):
        if not os.path.exists(os.path.join(inc, need)):
            print(f"C++ Pinocchio loop: skipped ({need} is not in {inc}; pip install the pins)")
            return None
    if os.path.exists(EXE) and os.path.getmtime(EXE) >= os.path.getmtime(SRC):
        return EXE
    os.makedirs(os.path.dirname(EXE), exist_ok=True)
    print("C++ Pinocchio loop: building (g++ " + " ".join(FLAGS) + "; a few minutes) ...")
    sys.stdout.flush()
    run = subprocess.run(compile_command(), capture_output=True, text=True)
    if run.returncode:
        print("C++ Pinocchio loop: skipped, the build failed:\n" + run.stderr[-2000:])
        return None
    return EXE


def _pose(T: np.ndarray) -> str:
    return " ".join(f"{v:.17g}" for v in [*T[:3, :3].ravel(), *T[:3, 3]])


def model_text(robot) -> str:
    """The model file of ``pin_loop`` for ``robot``: joints placed and loaded as in
    :func:`fruitarm.pinocchio.to_pinocchio` (motor inertia as armature)."""
    origins, rests = joint_placements(robot)
    origins[0] = robot.base @ origins[0]
    lines = [str(robot.n)]
    for j in range(robot.n):
        vals = [robot.mass[j], *robot.com[j], *robot.link_inertia[j].ravel(), robot.armature[j]]
        lines.append(
            f"{'P' if robot.prismatic[j] else 'R'} {_pose(origins[j])} {_pose(rests[j])} "
            + " ".join(f"{v:.17g}" for v in vals)
        )
    lines.append(" ".join(f"{v:.17g}" for v in robot.gravity))
    return "\n".join(lines) + "\n"


def _check(name: str, ref: np.ndarray, ours: np.ndarray) -> float:
    err = float(np.max(np.abs(ref - ours)) / max(1.0, float(np.max(np.abs(ours)))))
    if not err <= TOL:
        raise RuntimeError(f"C++ {name} differs from fruitarm by {err:.1e} (relative) > {TOL}")
    return err


def run(robot, q, qd, qdd, tau, repeats: int = 7) -> dict | None:
    """Per-sample times (ns) of the C++ loop, ``{"rne 1": [...], ..., "accel 2": [...]}`` (every
    repeat), after checking its results against fruitarm (``robot`` without friction: Pinocchio
    has none); ``"errors"`` the relative differences. None when it cannot be built."""
    from fruitarm import dynamics as dy

    exe = build()
    if exe is None:
        return None
    N, n = q.shape
    with tempfile.TemporaryDirectory() as tmp:
        mpath, spath, rpath = (os.path.join(tmp, f) for f in ("model", "samples", "results"))
        with open(mpath, "w") as f:
            f.write(model_text(robot))
        with open(spath, "wb") as f:
            f.write(np.array([N, n], dtype=np.int64).tobytes())
            for a in (q, qd, qdd, tau):
                f.write(np.ascontiguousarray(a, dtype=float).tobytes())
        out = subprocess.run(
            [exe, mpath, spath, rpath, str(repeats)], capture_output=True, text=True, check=True
        ).stdout
        res = np.fromfile(rpath)
    k = N * n
    tau_c, g_c = res[:k].reshape(N, n), res[k : 2 * k].reshape(N, n)
    M_c, a_c = res[2 * k : 2 * k + k * n].reshape(N, n, n), res[2 * k + k * n :].reshape(N, n)
    errors = {
        "rne": _check("rnea", tau_c, dy.rne(robot, q, qd, qdd)),
        "gravload": _check("computeGeneralizedGravity", g_c, dy.gravload(robot, q)),
        "inertia": _check("crba", M_c, dy.inertia(robot, q)),
        "accel": _check("aba", a_c, dy.accel(robot, q, qd, tau)),
    }
    times = json.loads(out.strip().splitlines()[-1])
    times["errors"] = errors
    return times


def main():
    import fruitarm as fa

    if "--build" in sys.argv:  # make benchmarks: build (or say why not) before the timing runs
        build()
        return
    robot = fa.puma560().nofriction("all")
    rng = np.random.default_rng(0)
    q, qd, qdd, tau = rng.uniform(-np.pi, np.pi, (4, 10_000, 6))
    t = run(robot, q, qd, qdd, tau)
    if t is not None:
        print(json.dumps({k: (min(v) if isinstance(v, list) else v) for k, v in t.items()}))


if __name__ == "__main__":
    main()
