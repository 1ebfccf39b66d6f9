"""Orchards at batch speed (issue 21 item 4). Run: ``.venv/bin/python benchmarks/orchard.py``.

Targets: 10,000 trees designed from a CSV file in < 3 s, 100,000 in < 30 s, memory bounded.
For 1,000 / 10,000 / 100,000 random trees (``benchmarks/app.py``'s ``random_orchard``) written
as CSV, each size in a fresh process (so that its peak RSS, ``VmHWM``, is its own): reading the
file (``read_orchard``) plus ``design_orchard`` after a warm-up (the numba cache loaded), and
``python -m fruitarm design --orchard FILE --json`` end to end (import, cache, read, design,
JSON), wall and CPU time (on a loaded machine the CPU time is the steadier figure). The
reference measured in the same run: ``design_arm`` and its peak torques tree by tree (the
per-tree loop the batch replaces), on 1,000 trees.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from app import random_orchard

from fruitarm.designer import FRUIT_NAMES, design_arm

SIZES = (1_000, 10_000, 100_000)
TARGET = {10_000: 3.0, 100_000: 30.0}  # s, issue 21 item 4

#: Run in the fresh process: warm up on 5 trees, then time read + design + JSON of the file.
CHILD = """
import json, sys, time
from fruitarm.designer.orchard import design_orchard, read_orchard
path, small = sys.argv[1], sys.argv[2]
design_orchard(read_orchard(small))
c0, t0 = time.process_time(), time.perf_counter(); o = read_orchard(path)
t1 = time.perf_counter(); r = design_orchard(o, cover=0.9)
c2, t2 = time.process_time(), time.perf_counter()
hwm = lambda: next(int(x.split()[1]) for x in open("/proc/self/status") if "VmHWM" in x) / 1024
design_mb = hwm()
text = json.dumps(r.to_dict())
t3 = time.perf_counter()
print(json.dumps({"read": t1 - t0, "design": t2 - t1, "json": t3 - t2, "cpu": c2 - c0,
                  "hwm": design_mb, "json_mb": hwm(), "cover_a": r.cover.design.a}))
"""
#: ``python -m fruitarm ARGS`` that writes its peak RSS (VmHWM, MB) to the file ``argv[1]`` at
#: exit (the ``ru_maxrss`` of a child counts the parent's pages it was forked with).
CLI = """
import atexit, runpy, sys
out = sys.argv.pop(1)
def peak():
    hwm = next(int(x.split()[1]) for x in open("/proc/self/status") if "VmHWM" in x)
    open(out, "w").write(str(hwm / 1024))
atexit.register(peak)
sys.argv[0] = "fruitarm"
runpy.run_module("fruitarm", run_name="__main__", alter_sys=True)
"""


def write_csv(path: Path, orchard) -> None:
    rows = ["tree,fruit,x,y,z"]
    for name, pts in zip(orchard.names, orchard.points.tolist()):
        rows += [f"{name},{f},{x!r},{y!r},{z!r}" for f, (x, y, z) in zip(FRUIT_NAMES, pts)]
    path.write_text("\n".join(rows) + "\n")


def run(args: list[str], out: Path) -> tuple[float, float]:
    """Wall time (s) and CPU time (s, all threads) of ``args`` in a fresh process, stdout to
    ``out``."""
    with open(out, "w") as f, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        p = subprocess.Popen(args, stdout=f, stderr=err)
        _, status, usage = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        if os.waitstatus_to_exitcode(status):
            err.seek(0)
            sys.exit(f"{' '.join(args[:4])} ... failed: {err.read().decode()[-500:]}")
    return wall, usage.ru_utime + usage.ru_stime


def per_tree_reference(orchard) -> float:
    """Seconds for ``design_arm`` and its peak torques, tree by tree."""
    t0 = time.perf_counter()
    for pts in orchard.points:
        d = design_arm(dict(zip(FRUIT_NAMES, pts)))
        d.max_torque_array()
    return time.perf_counter() - t0


def main():
    rng = np.random.default_rng(0)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        small = tmp / "small.csv"
        write_csv(small, random_orchard(5, rng))
        orchards = {n: random_orchard(n, rng) for n in SIZES}
        ref = per_tree_reference(orchards[1_000])
        print(f"reference: design_arm + peak torques tree by tree, 1,000 trees  {ref:6.2f} s")
        print(
            f"{'trees':>8} {'read s':>7} {'design s':>9} {'total s':>8} {'CPU s':>6} "
            f"{'peak MB':>8} {'json s':>7} {'+json MB':>8} {'CLI s':>6} {'CPU s':>6} "
            f"{'CLI MB':>7}  target"
        )
        for n in SIZES:
            path = tmp / f"orchard{n}.csv"
            write_csv(path, orchards.pop(n))
            out = tmp / "out.json"
            run([sys.executable, "-c", CHILD, str(path), str(small)], out)
            t = json.loads(out.read_text())
            peak = tmp / "peak.txt"
            cli, cli_cpu = run(
                [sys.executable, "-c", CLI, str(peak), "design", "--orchard", str(path), "--json"],
                tmp / "cli.json",
            )
            cli_mb = float(peak.read_text())
            doc = json.loads((tmp / "cli.json").read_text())
            assert doc["trees"] == n and doc["cover"]["a"] == t["cover_a"]
            total = t["read"] + t["design"]
            goal = TARGET.get(n)
            verdict = (
                f"< {goal:g} s: {'met' if total < goal else 'MISSED'} ({total / goal:.2f}x)"
                if goal
                else f"{ref / total:.1f}x the per-tree loop"
            )
            print(
                f"{n:>8,} {t['read']:7.2f} {t['design']:9.2f} {total:8.2f} {t['cpu']:6.2f} "
                f"{t['hwm']:8.0f} {t['json']:7.2f} {t['json_mb']:8.0f} {cli:6.2f} {cli_cpu:6.2f} "
                f"{cli_mb:7.0f}  {verdict}"
            )
    print(
        f"load average {os.getloadavg()[0]:.2f} (total = read + design, wall; CPU: of all "
        "threads, read + design in the fresh process, everything for the CLI; peak MB: VmHWM "
        "after the design, +json: with its JSON built too)"
    )


if __name__ == "__main__":
    main()
