"""``--report DIR`` writes every file or none (issue 12): staged inside DIR (the same filesystem,
so a mount point works), moved file by file, and rolled back when a move fails part-way."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from cli import run_cli
from fruitarm.app import html_report as H
from fruitarm.designer import design_arm, load_fruits

NAMES = sorted([n for n, _ in H.PLOTS] + ["report.html"])
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def design():
    return design_arm(load_fruits("peach"))


def snapshot(d: Path) -> dict:
    """``{name: bytes or 'dir'}`` of everything in ``d``, hidden entries included."""
    return {p.name: ("dir" if p.is_dir() else p.read_bytes()) for p in d.iterdir()}


def failing_after(n: int, monkeypatch):
    """Make the move of the ``n + 1``-th file fail (the first ``n`` moves succeed)."""
    moves = []
    real = H._move

    def move(src, dst):
        if len(moves) == n:
            raise OSError(28, "No space left on device (injected)")
        moves.append(dst)
        real(src, dst)

    monkeypatch.setattr(H, "_move", move)
    return moves


def test_a_failure_after_the_first_file_restores_the_old_report(design, tmp_path, monkeypatch):
    d = tmp_path / "rep"
    d.mkdir()
    (d / "pick_cycle.png").write_bytes(b"old plot")  # the first file moved
    (d / "report.html").write_text("old page")
    (d / "notes.txt").write_text("mine")
    before = snapshot(d)
    moves = failing_after(1, monkeypatch)
    with pytest.raises(H.ReportError, match="injected") as exc:
        H.write_report(design, d)
    assert exc.value.status == 1 and len(moves) == 1
    assert snapshot(d) == before  # as it was: no hidden folder either


@pytest.mark.parametrize("after", [0, 1, 3])
def test_a_failure_into_a_new_directory_leaves_nothing(design, tmp_path, monkeypatch, after):
    failing_after(after, monkeypatch)
    with pytest.raises(H.ReportError):
        H.write_report(design, tmp_path / "new")
    assert list(tmp_path.iterdir()) == []


def test_any_exception_while_moving_rolls_back(design, tmp_path, monkeypatch):
    d = tmp_path / "rep"
    d.mkdir()
    (d / "arm_3d.png").write_bytes(b"old")
    before = snapshot(d)
    real, calls = H._move, []

    def move(src, dst):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(dst)
        real(src, dst)

    monkeypatch.setattr(H, "_move", move)
    with pytest.raises(KeyboardInterrupt):
        H.write_report(design, d)
    assert snapshot(d) == before


def test_a_second_report_replaces_the_first(design, tmp_path):
    d = tmp_path / "rep"
    H.write_report(design, d)
    (d / "report.html").write_text("stale")
    paths = H.write_report(design, d)
    assert sorted(p.name for p in paths) == NAMES == sorted(p.name for p in d.iterdir())
    assert (d / "report.html").read_text().startswith("<!DOCTYPE html>")


def test_a_directory_named_report_html_is_refused_and_nothing_changes(tmp_path):
    d = tmp_path / "rep"
    (d / "report.html").mkdir(parents=True)
    (d / "pick_cycle.png").write_bytes(b"old")
    before = snapshot(d)
    rc, out, err = run_cli("design", "--fruits", "peach", "--report", d)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "report.html exists and is not a file" in err
    assert snapshot(d) == before


def test_a_directory_named_report_html_stops_the_move_and_rolls_back(
    design, tmp_path, monkeypatch
):
    """Without the up-front check, the move into the directory fails after three PNGs: they are
    taken back."""
    d = tmp_path / "rep"
    (d / "report.html").mkdir(parents=True)
    before = snapshot(d)
    monkeypatch.setattr(H, "_check_target", lambda target: None)
    with pytest.raises(H.ReportError, match="cannot write the report"):
        H.write_report(design, d)
    assert snapshot(d) == before


def _can_mount() -> str | None:
    if not shutil.which("unshare") or not shutil.which("mount"):
        return "unshare or mount not installed"
    p = subprocess.run(
        ["unshare", "-m", "sh", "-c", "mount -t tmpfs none /mnt"], capture_output=True, text=True
    )
    return None if p.returncode == 0 else f"cannot mount a tmpfs: {p.stderr.strip()}"


def test_report_into_a_mount_point(tmp_path):
    """DIR is a tmpfs mounted in a private mount namespace: the report is written (the staging
    folder is inside DIR, so nothing crosses a filesystem)."""
    why = _can_mount()
    if why:
        pytest.skip(why)
    d = tmp_path / "mnt"
    d.mkdir()
    py = f"{sys.executable} -m fruitarm design --fruits peach --report {d}"
    script = (
        f"mount -t tmpfs none {d} && echo old > {d}/report.html && "
        f"PYTHONPATH={ROOT} {py} > /dev/null; echo rc=$?; "
        f"stat -f -c %T {d}; ls -A {d}; head -c 15 {d}/report.html"
    )
    p = subprocess.run(
        ["unshare", "-m", "sh", "-c", script], capture_output=True, text=True, timeout=300
    )
    lines = p.stdout.split()
    assert lines[:2] == ["rc=0", "tmpfs"], p.stdout + p.stderr
    assert lines[2:6] == NAMES and lines[6] == "<!DOCTYPE", p.stdout
    assert list(d.iterdir()) == []  # the mount lived in the namespace only


@pytest.mark.parametrize("when", ["render", "move"])
def test_an_interrupt_leaves_no_staging_folder(design, tmp_path, monkeypatch, when):
    """Ctrl-C while the PNGs are written or while they are moved: DIR ends as it was, with no
    hidden ``.fruitarm-report-*`` folder (and is removed when the report made it)."""
    old = tmp_path / "old"
    old.mkdir()
    (old / "report.html").write_text("old report")
    calls = []

    def interrupt(*args):
        calls.append(args)
        raise KeyboardInterrupt

    if when == "render":
        monkeypatch.setattr(H.style, "save", interrupt)
    else:
        failing = H._move

        def move(src, dst):
            if calls:
                interrupt()
            calls.append(dst)
            failing(src, dst)

        monkeypatch.setattr(H, "_move", move)
    for d in (old, tmp_path / "new"):
        before = snapshot(d) if d.exists() else None
        calls.clear()
        with pytest.raises(KeyboardInterrupt):
            H.write_report(design, d)
        assert calls
        assert (snapshot(d) if d.exists() else None) == before


def _report_process(d):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen(
        [sys.executable, "-m", "fruitarm", "design", "--fruits", "peach", "--report", str(d)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def _staging(d):
    return d.is_dir() and any(x.name.startswith(".fruitarm-report-") for x in d.iterdir())


def test_sigterm_while_the_plots_are_rendered_undoes_the_report(tmp_path):
    """A real process ended by SIGTERM as soon as its staging folder appears (the PNGs take a
    second or two to render after it): the command exits 130, quietly, and the folder it made
    is gone, staging folder and all."""
    import signal
    import time

    d = tmp_path / "r"
    p = _report_process(d)
    deadline = time.monotonic() + 120
    while not _staging(d):
        assert p.poll() is None, "the command ended before it staged the report"
        assert time.monotonic() < deadline
        time.sleep(0.005)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert "Traceback" not in err, err
    assert p.returncode == 130
    assert not d.exists()


def test_sigterm_at_any_moment_leaves_all_or_nothing(tmp_path):
    """SIGTERM after 0.3, 1.5 and 4 s (while Python starts, while the design is computed, near
    the end: the whole command takes ~4 s here): the folder holds the whole report or does not
    exist, never a part or a staging folder. A SIGTERM that lands after the report is in place
    (during the last lines, or once Python has reset its handlers to exit) may end the process
    with 130 or -15: the report then stays whole."""
    import signal
    import time

    for delay in (0.3, 1.5, 4.0):
        d = tmp_path / f"r{delay:g}"
        p = _report_process(d)
        time.sleep(delay)
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=120)
        assert "Traceback" not in err
        names = sorted(x.name for x in d.iterdir()) if d.exists() else None
        assert names in (None, NAMES), names
        assert p.returncode in (0, 130, -signal.SIGTERM), p.returncode
        if p.returncode == 0:
            assert names == NAMES


def _child(tmp_path, code):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    head = "import os, signal, sys, time, fruitarm.__main__ as m\n"
    return subprocess.run(
        [sys.executable, "-c", head + code],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        cwd=tmp_path,
    )


def test_an_interrupt_inside_a_finaliser_still_ends_the_command(tmp_path):
    """Python swallows an exception raised in a finaliser (how the SIGTERM of the test above once
    landed in a matplotlib weakref callback) and prints a traceback: the command delivers it again
    and ends with 130, quietly. Without the hook the child would print and sleep on."""
    code = (
        "class Finaliser:\n"
        "    def __del__(self):\n"
        "        raise KeyboardInterrupt\n"
        "def body():\n"
        "    Finaliser()\n"
        "    time.sleep(60)\n"
        "    return 0\n"
        "m.main = body\n"
        "sys.exit(m.run())\n"
    )
    p = _child(tmp_path, code)
    assert (p.returncode, p.stderr) == (130, "")


def test_a_sigterm_once_the_work_is_done_ends_as_sigterm_does(tmp_path):
    """The CI failure of session 10: a SIGTERM that lands after ``run`` has returned (the command
    is exiting) used to raise KeyboardInterrupt where nothing caught it, and Python killed
    itself with SIGINT (-2, and a traceback). It now ends the process as SIGTERM's default does."""
    code = (
        "m.main = lambda: 0\n"
        "status = m.run()\n"
        "os.kill(os.getpid(), signal.SIGTERM)\n"
        "time.sleep(30)\n"
        "sys.exit(status)\n"
    )
    p = _child(tmp_path, code)
    assert (p.returncode, p.stderr) == (-signal.SIGTERM, "")


@pytest.mark.parametrize("name", ["SIGTERM", "SIGINT"])
def test_a_second_signal_does_not_stop_the_clean_up(tmp_path, name):
    """A second SIGTERM (or Ctrl-C, SIGINT: the same rule) while the first one's
    KeyboardInterrupt is being handled (a report being undone) is ignored: the clean-up runs to
    its end and the command exits 130."""
    code = (
        "def body():\n"
        "    try:\n"
        f"        os.kill(os.getpid(), signal.{name})\n"
        "        time.sleep(30)\n"
        "    finally:\n"
        f"        os.kill(os.getpid(), signal.{name})\n"
        "        time.sleep(0.2)\n"
        "        open('cleaned', 'w').close()\n"
        "m.main = body\n"
        "sys.exit(m.run())\n"
    )
    p = _child(tmp_path, code)
    assert (p.returncode, p.stderr) == (130, "")
    assert (tmp_path / "cleaned").exists()
