"""Edge cases of the command line's inputs and outputs (issue 19, item 5): what spreadsheets
write (a byte-order mark), line breaks other than ``\\n`` / ``\\r\\n``, a CSV field past the csv
module's limit, terminal escapes in tree names, empty option values, ``--urdf`` onto a FIFO or
a directory (never replaced), a 250-character file name, and the YAML orchard's tree limit."""

from __future__ import annotations

import csv
import os
import stat

import pytest

from fruitarm.app import cli
from fruitarm.designer import load_fruits
from fruitarm.designer import orchard as O

PEACH = load_fruits("peach").as_dict()


def rows(tree="t1", fr=PEACH):
    return "".join(f"{tree},{n},{x},{y},{z}\n" for n, (x, y, z) in fr.items())


def run(argv, capsys):
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_a_byte_order_mark_is_accepted(tmp_path, capsys):
    f = tmp_path / "o.csv"
    f.write_bytes(b"\xef\xbb\xbf" + ("tree,fruit,x,y,z\r\n" + rows()).encode())
    rc, out, err = run(["design", "--orchard", f], capsys)
    assert rc == 0 and out.startswith("Orchard of 1 tree\n"), err


def test_lines_end_only_at_newlines():
    """``\\x0c``, ``\\x1c`` and U+2028 inside a line do not start a new one: the line numbers
    of the errors are an editor's."""
    text = "tree,fruit,x,y,z\n# a note\x1c with\u2028 odd breaks\x0c\n" + rows()
    text += "t2,highest,abc,0,2\n"
    with pytest.raises(O.OrchardError, match=r"line 8: highest.x: 'abc' is not a number"):
        O.parse_orchard(text)
    o = O.parse_orchard("tree,fruit,x,y,z\n" + rows("tree\x0cone"))
    assert o.names == ("tree\x0cone",)


def test_a_field_past_the_csv_limit_is_exit_2(tmp_path, capsys):
    f = tmp_path / "o.csv"
    f.write_text("tree,fruit,x,y,z\n" + "t," + "h" * (csv.field_size_limit() + 1) + ",0,0,1\n")
    rc, out, err = run(["design", "--orchard", f], capsys)
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert f"line 2: a field longer than {csv.field_size_limit()} characters" in err


def test_escapes_in_tree_names_never_reach_the_terminal(tmp_path, capsys):
    f = tmp_path / "o.csv"
    evil = "\x1b]0;owned\x07\x1b[31mred\x1b[2J"
    fr = dict(PEACH, highest=[0.374, -0.104, 6.0])  # far off: the tree is missed, its name printed
    f.write_text("tree,fruit,x,y,z\n" + rows(evil, fr) + rows("t2") + rows("t3"))
    rc, out, err = run(["design", "--orchard", f, "--cover", "0.5"], capsys)
    assert rc == 0, err
    assert "\x1b" not in out + err and "\x07" not in out + err
    assert "misses tree red" in out
    bad = tmp_path / "bad.csv"
    bad.write_text("tree,fruit,x,y,z\n" + f"{evil},top,0,0,1\n")
    rc, out, err = run(["design", "--orchard", bad], capsys)
    assert rc == 2 and "\x1b" not in err and "unknown fruit 'top'" in err


@pytest.mark.parametrize("option", ["--urdf", "--report", "--fruits", "--orchard", "--cover"])
def test_an_empty_option_value_is_an_error(option, capsys):
    argv = ["design", "--fruits", "peach", option, ""]
    if option in ("--fruits", "--orchard", "--cover"):
        argv = ["design", option, ""]
    rc, out, err = run(argv, capsys)
    assert rc == 2 and out == "" and f"{option}: the value is empty" in err


def test_urdf_onto_a_fifo_or_a_directory_refuses_and_keeps_it(tmp_path, capsys):
    fifo = tmp_path / "pipe.urdf"
    os.mkfifo(fifo)
    folder = tmp_path / "folder.urdf"
    folder.mkdir()
    for target, kind in ((fifo, "not a regular file"), (folder, "a directory")):
        rc, out, err = run(["design", "--fruits", "peach", "--urdf", target], capsys)
        assert rc == 2 and err.count("\n") == 1, err
        assert f"is {kind}" in err and "refusing to replace it" in err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and folder.is_dir()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.urdf", "pipe.urdf"]


def test_a_250_character_file_name_works(tmp_path, capsys):
    name = "a" * 245 + ".urdf"
    rc, out, err = run(["design", "--fruits", "peach", "--urdf", tmp_path / name], capsys)
    assert rc == 0, err
    assert [p.name for p in tmp_path.iterdir()] == [name]
    assert "<robot" in (tmp_path / name).read_text()


def test_a_yaml_orchard_over_its_limit_says_how_many_trees_and_csv(tmp_path, capsys):
    f = tmp_path / "o.yaml"
    tree = "".join(f"    {n}: [{x}, {y}, {z}]\n" for n, (x, y, z) in PEACH.items())
    f.write_text("trees:\n" + "".join(f"  t{i}:\n{tree}" for i in range(O.YAML_TREES + 50)))
    rc, out, err = run(["design", "--orchard", f], capsys)
    assert rc == 2 and f"at most about {O.YAML_TREES:,} trees" in err
    assert f"a CSV file takes up to {O.MAX_TREES:,}" in err
    ok = tmp_path / "ok.yaml"
    ok.write_text("trees:\n" + "".join(f"  t{i}:\n{tree}" for i in range(O.YAML_TREES)))
    assert len(O.read_orchard(ok).names) == O.YAML_TREES  # the limit it names is real
