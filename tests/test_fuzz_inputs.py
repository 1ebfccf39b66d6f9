"""Hostile input files for ``--fruits`` and ``--orchard`` (issue 12): exit 0 or 2, never 1; at
most one stderr line of at most 500 characters; a few seconds and a few hundred MB at most; no
output file written on failure. Named cases run the CLI in a subprocess whose time and peak memory
are measured; hypothesis feeds random YAML structures, text and bytes to the CLI in-process."""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fruitarm.app.cli import main
from fruitarm.designer.fruits import FRUIT_NAMES, TEXT_KEYS, FruitError, fruit_set, load_fruits
from fruitarm.io import DataError
from fruitarm.safeyaml import YAML_LIMITS, read_yaml

LINE = 500  # longest stderr line (characters)
SECONDS = 30.0  # a hang guard (a bomb runs for minutes), not a speed figure: CI may be loaded
RSS_MB = 500  # largest peak resident memory of one CLI process


def laughs(levels: int = 9, key: str = "notes") -> str:
    """Nested aliases under ``key`` (a key the fruits reader passes through): 9**levels items."""
    out = [f"{key}:", "  l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, levels):
        out.append(f"  l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]")
    return "\n".join(out) + "\n"


#: The child: ``python -m fruitarm`` that writes its own peak resident memory (``VmHWM``, counted
#: from its exec, unlike ``ru_maxrss``, which a child forked from a large test process inherits)
#: to the file named by its first argument when it exits.
_CHILD = (
    "import atexit, runpy, sys\n"
    "path = sys.argv.pop(1)\n"
    "def peak():\n"
    "    with open('/proc/self/status') as f, open(path, 'w') as o:\n"
    "        o.write(next(ln for ln in f if ln.startswith('VmHWM')))\n"
    "atexit.register(peak)\n"
    "runpy.run_module('fruitarm', run_name='__main__', alter_sys=True)\n"
)


def run_measured(args, cwd, timeout=60.0):
    """``python -m fruitarm ARGS`` in a subprocess: ``(status, stdout, stderr, seconds, peak MB)``
    (the peak resident memory of that one process, from its ``/proc/self/status``)."""
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parent.parent))
    with (
        tempfile.TemporaryFile() as out,
        tempfile.TemporaryFile() as err,
        tempfile.TemporaryDirectory() as tmp,
    ):
        hwm = Path(tmp) / "hwm"
        t0 = time.monotonic()
        p = subprocess.Popen(
            [sys.executable, "-c", _CHILD, str(hwm), *map(str, args)],
            stdout=out,
            stderr=err,
            cwd=cwd,
            env=env,
        )
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        seconds = time.monotonic() - t0
        out.seek(0)
        err.seek(0)
        peak = float(hwm.read_text().split()[1]) / 1024 if hwm.is_file() else float("inf")
        return (
            p.returncode,
            out.read().decode(),
            err.read().decode(errors="replace"),
            seconds,
            peak,
        )


def run_inproc(argv):
    """``fruitarm.app.cli.main(argv)`` with stdout and stderr captured: ``(status, out, err)``."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse
            rc = exc.code
    return rc, out.getvalue(), err.getvalue()


def check_one_line(rc, err):
    assert rc in (0, 2), (rc, err[:LINE])
    lines = err.splitlines()
    assert len(lines) <= 1 and all(len(ln) <= LINE for ln in lines), err[: 2 * LINE]
    assert "Traceback" not in err and "internal error" not in err
    if rc == 2:
        assert len(lines) == 1


def _fifo(d: Path) -> Path:
    os.mkfifo(d / "fifo.yaml")
    return d / "fifo.yaml"


def _dir(d: Path) -> Path:
    (d / "dir.yaml").mkdir()
    return d / "dir.yaml"


def _file(name, text):
    def make(d: Path) -> Path:
        p = d / name
        p.write_bytes(text if isinstance(text, bytes) else text.encode())
        return p

    return make


#: name -> (make the input in a folder, what the one stderr line says)
CASES = {
    "billion laughs": (_file("lol.yaml", laughs()), "values (aliases expanded)"),
    "laughs ten deep": (_file("lol10.yaml", laughs(10)), "values (aliases expanded)"),
    "10 MB string": (_file("big.yaml", "highest: " + "a" * (10 * 2**20)), "the limit"),
    "200,000-key mapping": (
        _file("keys.yaml", "highest: {" + ", ".join(f"k{i}: 0" for i in range(200_000)) + "}\n"),
        "the limit",
    ),
    "100,000 nested [": (_file("deep.yaml", "[" * 100_000), "levels deep"),
    "self alias": (_file("self.yaml", "highest: &a [*a, 1, 2]\n"), "refers to the value"),
    "directory": (_dir, "is a directory"),
    "FIFO": (_fifo, "is a FIFO"),
    "/dev/zero": (lambda d: Path("/dev/zero"), "is a character device"),
    "random bytes": (_file("bytes.yaml", bytes(range(256)) * 4), "not UTF-8"),
}


@pytest.mark.parametrize("option", ["--fruits", "--orchard"])
@pytest.mark.parametrize("case", list(CASES))
def test_hostile_file_in_a_subprocess(case, option, tmp_path):
    make, needle = CASES[case]
    src = tmp_path / "in"
    src.mkdir()
    path = make(src)
    if option == "--orchard" and path.suffix != ".yaml" and case != "/dev/zero":
        pytest.skip("the orchard reader's case is the same")
    if option == "--orchard" and case == "/dev/zero":
        path = src / "zero.yaml"
        path.symlink_to("/dev/zero")  # the reader wants a .csv or .yaml name
    extra = ["--report", tmp_path / "out"] if option == "--fruits" else []
    rc, out, err, seconds, rss = run_measured(
        ["design", option, path, "--json", "--urdf", tmp_path / "arm.urdf", *extra], tmp_path
    )
    check_one_line(rc, err)
    assert rc == 2 and out == ""
    assert option in err and needle in err, err
    assert seconds < SECONDS and rss < RSS_MB, (seconds, rss)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in"]  # nothing written


def test_a_good_file_in_a_subprocess_is_measured_too(tmp_path):
    """The measuring helper sees a normal run: exit 0, one JSON document, well within bounds."""
    f = tmp_path / "tree.yaml"
    f.write_text(yaml.safe_dump(load_fruits("peach").as_dict()) + laughs(3))
    rc, out, err, seconds, rss = run_measured(["design", "--fruits", f, "--json"], tmp_path)
    assert rc == 0 and err == "" and '"a"' in out
    assert seconds < SECONDS and rss < RSS_MB


@pytest.mark.parametrize(
    "value",
    [
        "a" * (10 * 2**20),
        {f"k{i}": 0 for i in range(200_000)},
        [[[[1] * 10] * 10] * 10] * 10,
        10**5000,
        b"\0" * 2**20,
    ],
    ids=["10 MB string", "200,000 keys", "nested lists", "huge int", "bytes"],
)
def test_values_are_echoed_shortened(value):
    fr = load_fruits("peach").as_dict()
    fr["highest"] = value
    t0 = time.monotonic()
    with pytest.raises(FruitError) as exc:
        fruit_set(fr)
    assert len(str(exc.value)) < 300 and "\n" not in str(exc.value)
    assert str(exc.value).startswith("highest")
    fr = load_fruits("peach").as_dict()
    fr["lowest"] = [0, value, 0] if not isinstance(value, dict) else value
    with pytest.raises(FruitError) as exc:
        fruit_set(fr)
    assert len(str(exc.value)) < 300 and time.monotonic() - t0 < SECONDS


def test_long_keys_and_paths_are_shortened(tmp_path):
    with pytest.raises(FruitError) as exc:
        fruit_set({"x" * 10**6: 1})
    assert len(str(exc.value)) < 200 and len(exc.value.field) < 100
    rc, _, err = run_inproc(["design", "--fruits", tmp_path / ("d" * 250) / ("n" * 250)])
    check_one_line(rc, err)
    assert "does not exist" in err


def test_the_limits_hold_exactly(tmp_path):
    """A fruits file of exactly ``max_bytes`` is read; one byte more is refused; a file of
    ``max_aliases`` aliases is read, one more is refused."""
    good = yaml.safe_dump(load_fruits("peach").as_dict())
    f = tmp_path / "t.yaml"
    f.write_text(good + "#" * (YAML_LIMITS.max_bytes - len(good)))
    assert read_yaml(f)["highest"] == load_fruits("peach").as_dict()["highest"]
    f.write_text(good + "#" * (YAML_LIMITS.max_bytes - len(good) + 1))
    with pytest.raises(DataError, match="the limit is 1048576 bytes"):
        read_yaml(f)
    n = YAML_LIMITS.max_aliases
    f.write_text(good + "notes: &n x\nsource: [" + ", ".join(["*n"] * n) + "]\n")
    assert len(read_yaml(f)["source"]) == n
    f.write_text(good + "notes: &n x\nsource: [" + ", ".join(["*n"] * (n + 1)) + "]\n")
    with pytest.raises(DataError, match=f"more than {n} aliases"):
        read_yaml(f)


# ----------------------------------------------------------------------------- hypothesis
_SCALARS = (
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats(allow_nan=True)
    | st.text(max_size=30)
    | st.sampled_from(["1e400", "nan", "-0", "0x10", "1_000"])
)
_KEYS = st.sampled_from(FRUIT_NAMES + TEXT_KEYS + ("x", "y", "z")) | st.text(max_size=10)
_TREES = st.recursive(
    _SCALARS,
    lambda kids: st.lists(kids, max_size=6) | st.dictionaries(_KEYS, kids, max_size=7),
    max_leaves=40,
)
_COORD = st.floats(-60, 60) | st.integers(-3, 60) | st.sampled_from(["1.5", "abc", None, "inf"])
_FRUITS = st.fixed_dictionaries(
    {
        n: st.lists(_COORD, min_size=2, max_size=4)
        | st.fixed_dictionaries({"x": _COORD, "y": _COORD, "z": _COORD})
        for n in FRUIT_NAMES
    }
)
#: FRUITARM_FUZZ_EXAMPLES=5000 for a longer, random (not derandomized) run.
_LONG = int(os.environ.get("FRUITARM_FUZZ_EXAMPLES", "0"))
_SETTINGS = settings(
    max_examples=_LONG or 200,
    deadline=None,
    derandomize=not _LONG,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
_SHORT = settings(_SETTINGS, max_examples=_LONG or 60)


def _check_cli_on(data: bytes, name: str = "tree.yaml"):
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        (d / name).write_bytes(data)
        out = d / "out"
        out.mkdir()
        t0 = time.monotonic()
        rc, stdout, err = run_inproc(
            ["design", "--fruits", d / name, "--json", "--urdf", out / "arm.urdf"]
        )
        assert time.monotonic() - t0 < SECONDS
        check_one_line(rc, err)
        if rc == 2:
            assert stdout == "" and list(out.iterdir()) == []
        else:
            assert stdout.startswith("{") and (out / "arm.urdf").is_file()
        return rc


@_SETTINGS
@given(_TREES)
def test_random_yaml_structures(doc):
    _check_cli_on(yaml.safe_dump(doc).encode())


@_SETTINGS
@given(_FRUITS, st.dictionaries(st.sampled_from(TEXT_KEYS), _TREES, max_size=3))
def test_random_fruit_files(fruits, text):
    _check_cli_on(yaml.safe_dump({**fruits, **text}).encode())


@_SETTINGS
@given(st.sampled_from(FRUIT_NAMES), st.integers(0, 2), _COORD | st.floats(0, 3))
def test_one_coordinate_changed(name, axis, value):
    """Near-valid files: many designs succeed (exit 0, JSON and the URDF written)."""
    fr = load_fruits("peach").as_dict()
    fr[name][axis] = value
    _check_cli_on(yaml.safe_dump(fr).encode())


@_SETTINGS
@given(st.text(max_size=300))
def test_random_text(text):
    _check_cli_on(text.encode("utf-8", errors="surrogatepass"))


@_SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes(data):
    _check_cli_on(data)


@_SHORT
@given(
    st.lists(
        st.sampled_from(
            [
                "[",
                "{",
                "&a ",
                "*a",
                "- ",
                "a: ",
                ", ",
                "]",
                "}",
                "\n",
                "  ",
                "!!binary ",
                "!!set ",
                "? ",
                "'",
                '"',
                "2024-13-45",
                "1" * 5000,
                "%YAML 1.1\n",
                "---\n",
                "!!python/object:os.system ",
            ]
        ),
        max_size=60,
    )
)
def test_random_yaml_tokens(tokens):
    _check_cli_on("".join(tokens).encode())


@_SHORT
@given(st.text(max_size=200))
def test_random_orchard_csv(text):
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "o.csv"
        f.write_text("tree,fruit,x,y,z\n" + text, encoding="utf-8", errors="surrogatepass")
        rc, _, err = run_inproc(["design", "--orchard", f, "--json"])
        check_one_line(rc, err)
