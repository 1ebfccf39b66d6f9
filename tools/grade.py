"""Grade the submissions of one assignment on the teacher's machine, offline and without Docker:
``python tools/grade.py ASSIGNMENT SUBMISSIONS OUT [--timeout 120] [--memory 3000] [--roster F]``
(``make grade ASSIGNMENT=ch4 SUBMISSIONS=DIR OUT=DIR2``).

SUBMISSIONS holds one notebook per student, ``<student>.ipynb``; a roster (one name a line) adds
the students who handed nothing in. OUT receives ``grades.csv`` (``student``, one column per
autograded question, ``total``) and ``feedback/<student>.md``.

A submission is someone else's code. Each one is graded by ``otter run`` with the assignment's
autograder zip (``make assignments``) in its own process and its own temporary folder, inside a
bubblewrap sandbox (``bwrap``): the whole filesystem read-only except that folder, no network
(a new network namespace holds only its loopback), its own PID namespace, killed with the
grader. The process has a memory limit (RLIMIT_AS) and a time limit (the whole sandbox is killed
when it runs over). A submission that is missing, is not a regular file, is not a notebook,
raises, loops forever or exhausts its memory still gets its row: 0 for what could not be graded,
and the reason in its feedback. Without bwrap the grader refuses to run (``--no-sandbox`` runs
with the limits only, for a machine where the teacher trusts the code).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
ASSIGNMENTS = ROOT / "_build" / "assignments"
MAX_BYTES = 20_000_000  # a notebook larger than this is not read
BWRAP = shutil.which("bwrap")


@dataclass
class Result:
    student: str
    scores: dict[str, float] = field(default_factory=dict)
    reason: str = ""  # why (part of) the submission could not be graded
    feedback: list[str] = field(default_factory=list)
    seconds: float = 0.0


def questions(assignment: str, where: Path = ASSIGNMENTS) -> dict[str, float]:
    """The autograded questions of an assignment and their points (manual ones are left out)."""
    path = where / assignment / "autograder" / "questions.json"
    if not path.is_file():
        raise SystemExit(f"grade: no assignment {assignment!r} built ({path}): make assignments")
    qs = json.loads(path.read_text())["questions"]
    return {name: q["points"] for name, q in qs.items() if not q["manual"]}


def read_submission(path: Path) -> tuple[bytes | None, str]:
    """The submission's bytes if it is a readable notebook, else None and why not."""
    try:
        st = path.lstat()
    except FileNotFoundError:
        return None, "no submission"
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISREG(st.st_mode):
        return None, "the submission is not a regular file"
    if st.st_size == 0:
        return None, "the submission is an empty file"
    if st.st_size > MAX_BYTES:
        return None, f"the submission is {st.st_size} bytes, more than {MAX_BYTES}"
    data = path.read_bytes()
    try:
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
    except (UnicodeDecodeError, ValueError, KeyError, AttributeError, TypeError) as e:
        return None, f"the submission is not a notebook (not valid JSON): {str(e)[:200]}"
    except nbformat.ValidationError as e:
        return None, f"the submission is not a notebook: {str(e)[:200]}"
    if not any(c.cell_type == "code" for c in nb.cells):
        return None, "the submission has no code cell"
    return data, ""


def limited(memory_mb: int, command: list[str]) -> list[str]:
    """``command`` under an address-space limit (RLIMIT_AS, inherited by all it starts)."""
    limit = memory_mb * 1024 * 1024
    return [shutil.which("prlimit") or "prlimit", f"--as={limit}", "--core=0", "--", *command]


def sandbox_command(work: Path, command: list[str]) -> list[str]:
    """``command`` inside bwrap: everything read-only but ``work``, no network, own PIDs."""
    return [
        BWRAP,
        "--ro-bind", "/", "/",
        "--dev", "/dev",
        "--proc", "/proc",
        "--bind", str(work), str(work),
        "--unshare-all",
        "--die-with-parent",
        "--new-session",
        "--chdir", str(work),
        "--",
        *command,
    ]  # fmt: skip


def _environment(work: Path, numba_cache: Path | None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k in ("PATH", "LANG", "LC_ALL", "TERM", "TZ")}
    home = work / "home"
    env.update(
        HOME=str(home),
        TMPDIR=str(work / "tmp"),
        JUPYTER_RUNTIME_DIR=str(work / "runtime"),
        IPYTHONDIR=str(home / ".ipython"),
        MPLCONFIGDIR=str(home / ".matplotlib"),
        MPLBACKEND="agg",
        OPENBLAS_NUM_THREADS="1",
        OMP_NUM_THREADS="1",
        NUMBA_NUM_THREADS="1",
        MALLOC_ARENA_MAX="2",
        PYTHONDONTWRITEBYTECODE="1",
    )
    if numba_cache is not None:
        env["NUMBA_CACHE_DIR"] = str(work / "numba")
    return env


def run_one(
    data: bytes,
    autograder: Path,
    timeout: float,
    memory_mb: int,
    sandbox: bool,
    numba_cache: Path | None,
) -> tuple[dict | None, str]:
    """``otter run`` on one submission in a fresh temporary folder: (results, reason)."""
    work = Path(tempfile.mkdtemp(prefix="fruitarm-grade-"))
    try:
        for d in ("home", "tmp", "runtime", "out"):
            (work / d).mkdir()
        if numba_cache is not None and numba_cache.is_dir():
            shutil.copytree(numba_cache, work / "numba")
        (work / "submission.ipynb").write_bytes(data)
        shutil.copy2(autograder, work / "autograder.zip")
        otter = str(Path(sys.executable).parent / "otter")
        command = [otter, "run", "--no-logo", "-a", "autograder.zip", "-o", "out"]
        command.append("submission.ipynb")
        if sandbox:
            command = sandbox_command(work, command)
        with open(work / "log.txt", "wb") as log:
            proc = subprocess.Popen(
                limited(memory_mb, command),
                cwd=work,
                env=_environment(work, numba_cache),
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
            try:
                proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                return None, f"timed out after {timeout:g} s (an endless loop?): nothing graded"
        results = work / "out" / "results.json"
        if results.is_file():
            return json.loads(results.read_text()), ""
        tail = (work / "log.txt").read_bytes()[-2000:].decode("utf-8", "replace")
        if "MemoryError" in tail or "Cannot allocate memory" in tail:
            why = f"ran out of its memory limit ({memory_mb} MB)"
        else:
            why = f"the grader stopped with status {proc.returncode}"
        return None, f"{why}: nothing graded\n\n```\n{tail.strip()[-800:]}\n```"
    finally:
        shutil.rmtree(work, ignore_errors=True)


def failure_messages(output: str) -> list[str]:
    """The failed tests' messages of an otter question output (not the hidden tests' code)."""
    msgs, last = [], {}
    for line in output.splitlines():
        m = re.match(r"\s*\S+ - (\d+) message: (.*)", line)
        if m:
            last[m[1]] = m[2]
        m = re.match(r"\s*\S+ - (\d+) result:", line)
        if m and m[1] in last:
            msgs.append(m[1])
        if "Test case failed" in line and msgs:
            msgs[-1] = "FAILED " + msgs[-1]
    return [last[m.split()[-1]] for m in msgs if m.startswith("FAILED")]


def grade_one(student: str, path: Path, args, qs: dict[str, float], cache: Path | None) -> Result:
    res = Result(student, {q: 0.0 for q in qs})
    start = time.monotonic()
    data, why = read_submission(path)
    if data is None:
        res.reason = why
    else:
        results, why = run_one(
            data, args.autograder, args.timeout, args.memory, not args.no_sandbox, cache
        )
        res.reason = why
        for test in (results or {}).get("tests", []):
            name = test.get("name")
            if name in qs:
                res.scores[name] = float(test.get("score") or 0.0)
                if res.scores[name] < qs[name]:
                    failed = failure_messages(test.get("output", ""))
                    res.feedback.append(
                        f"- **{name}**: {res.scores[name]:g} of {qs[name]:g} points"
                        + "".join(f"\n  - not yet: {m}" for m in failed)
                    )
                else:
                    res.feedback.append(f"- **{name}**: {qs[name]:g} of {qs[name]:g} points")
            elif name == "Public Tests":
                res.feedback.insert(0, "Public tests:\n\n```\n" + test.get("output", "") + "\n```")
    res.seconds = time.monotonic() - start
    return res


def write(out: Path, assignment: str, qs: dict[str, float], results: list[Result]) -> Path:
    (out / "feedback").mkdir(parents=True, exist_ok=True)
    with open(out / "grades.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["student", *qs, "total"])
        for r in results:
            w.writerow(
                [r.student, *(f"{r.scores[q]:g}" for q in qs), f"{sum(r.scores.values()):g}"]
            )
    for r in results:
        total, most = sum(r.scores.values()), sum(qs.values())
        text = [f"# {assignment}: feedback for {r.student}", "", f"Score: {total:g} of {most:g}."]
        if r.reason:
            text += ["", f"Could not be graded: {r.reason}"]
        text += ["", *r.feedback] if r.feedback else []
        (out / "feedback" / f"{r.student}.md").write_text("\n".join(text) + "\n")
    return out / "grades.csv"


def warm_numba_cache(args, cache: Path) -> None:
    """Compile the library's kernels once, from the trusted solution notebook, into ``cache``;
    each submission gets a copy (a sandboxed one cannot write the in-tree cache)."""
    solution = args.autograder.parent / f"{args.assignment}.ipynb"
    if cache.is_dir() or not solution.is_file() or "fruitarm" not in solution.read_text():
        return
    cache.mkdir(parents=True)
    work = Path(tempfile.mkdtemp(prefix="fruitarm-warm-"))
    try:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), MPLBACKEND="agg")
        otter = str(Path(sys.executable).parent / "otter")
        subprocess.run(
            [otter, "run", "--no-logo", "-a", str(args.autograder), "-o", str(work),
             str(solution)],
            env=env, cwd=work, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            timeout=1800, check=False,
        )  # fmt: skip
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("assignment")
    p.add_argument("submissions", type=Path)
    p.add_argument("out", type=Path)
    p.add_argument("--timeout", type=float, default=120.0, help="seconds per notebook")
    p.add_argument("--memory", type=int, default=3000, help="MB of address space per notebook")
    p.add_argument("--roster", type=Path, help="one student name a line (the missing ones too)")
    p.add_argument("--jobs", type=int, default=1, help="submissions graded at once")
    p.add_argument("--no-sandbox", action="store_true", help="limits only, no bwrap")
    p.add_argument(
        "--assignments", type=Path, default=ASSIGNMENTS, help="built by make assignments"
    )
    args = p.parse_args(argv)
    try:
        qs = questions(args.assignment, args.assignments)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    args.autograder = args.assignments / args.assignment / "autograder" / "autograder.zip"
    if not args.submissions.is_dir():
        print(f"grade: SUBMISSIONS={args.submissions} is not a folder", file=sys.stderr)
        return 2
    if not args.no_sandbox and BWRAP is None:
        print("grade: bwrap (Debian package bubblewrap) is missing: make grade installs it "
              "as root, "
              "or pass --no-sandbox", file=sys.stderr)  # fmt: skip
        return 2
    if args.timeout <= 0 or args.memory < 256:
        print(f"grade: TIMEOUT={args.timeout} must be > 0 and memory {args.memory} >= 256 MB",
              file=sys.stderr)  # fmt: skip
        return 2
    students = {p.name[: -len(".ipynb")]: p for p in args.submissions.glob("*.ipynb")}
    if args.roster:
        for name in args.roster.read_text().split():
            students.setdefault(name, args.submissions / f"{name}.ipynb")
    cache = args.assignments / args.assignment / "autograder" / ".numba-cache"
    warm_numba_cache(args, cache)
    start = time.monotonic()
    with ThreadPoolExecutor(max(1, args.jobs)) as pool:
        results = list(
            pool.map(lambda s: grade_one(s, students[s], args, qs, cache), sorted(students))
        )
    path = write(args.out, args.assignment, qs, results)
    print(f"{path}: {len(results)} submissions in {time.monotonic() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
