"""Orchard mode (``fruitarm.designer.orchard``, ``python -m fruitarm design --orchard``), checked
against independent references: ``design_arm`` of the mean fruits, the thesis's numbers of the
bundled trees, forward kinematics of the reached fruits, and line-numbered file errors."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli import run_cli
from fruitarm.designer import FRUIT_NAMES, design_arm, load_fruits
from fruitarm.designer import orchard as O
from fruitarm.designer import orchard_files as OF
from fruitarm.designer.reach import reach_angles
from fruitarm.io import data_path
from fruitarm.kinematics import fkine
from fruitarm.models.results import thesis_results

RES = thesis_results()
SAMPLE = data_path("orchards", "sample.csv")


def csv_text(trees: dict) -> str:
    rows = ["tree,fruit,x,y,z"]
    for name, fr in trees.items():
        rows += [
            f"{name},{f},{p[0]!r},{p[1]!r},{p[2]!r}" for f, p in fr.items() if f in FRUIT_NAMES
        ]
    return "\n".join(rows) + "\n"


def perturbed(base, rng, n):
    """``n`` valid trees near ``base`` (a fruits dict): scaled and moved (m)."""
    out = {}
    while len(out) < n:
        p = np.array([base[f] for f in FRUIT_NAMES]) * rng.uniform(0.7, 1.3)
        p += rng.uniform(-0.15, 0.15, (5, 3))
        p[:, 0] = np.maximum(p[:, 0], 0.0)
        try:
            O.fruit_set(dict(zip(FRUIT_NAMES, p)))
        except ValueError:
            continue
        out[f"t{len(out)}"] = {f: p[i].tolist() for i, f in enumerate(FRUIT_NAMES)}
    return out


@pytest.fixture(scope="module")
def mixed():
    rng = np.random.default_rng(7)
    trees = perturbed(load_fruits("peach").as_dict(), rng, 30)
    trees |= {f"c{k}": v for k, v in perturbed(load_fruits("citrus").as_dict(), rng, 30).items()}
    return trees


@pytest.fixture(scope="module")
def mixed_result(mixed):
    return O.design_orchard(O.parse_orchard(csv_text(mixed)), cover=0.9)


def test_average_is_design_arm_of_the_mean_fruits(mixed, mixed_result):
    mean = {f: np.mean([t[f] for t in mixed.values()], axis=0) for f in FRUIT_NAMES}
    ref = design_arm(mean)
    for k in ("a", "b", "d"):
        assert getattr(mixed_result.average.design, k) == pytest.approx(getattr(ref, k), abs=1e-12)


@pytest.mark.parametrize("case", ("peach", "citrus", "hedge"))
def test_a_copied_bundled_tree_reproduces_the_thesis_arm(case, mixed):
    trees = dict(list(mixed.items())[:5]) | {"copy": load_fruits(case).as_dict()}
    r = O.design_orchard(O.parse_orchard(csv_text(trees)))
    i = r.orchard.names.index("copy")
    for k, v in (("a", r.a[i]), ("b", r.b[i]), ("d", r.d[i])):
        ref = RES[f"ch5.{case}.{k}"]
        assert abs(v - ref["value"]) <= ref["tolerance"]


def test_per_tree_designs_are_design_arm(mixed, mixed_result):
    for name in mixed_result.orchard.names[::7]:
        j = mixed_result.orchard.names.index(name)
        ref = design_arm(mixed[name])
        assert (mixed_result.a[j], mixed_result.b[j], mixed_result.d[j]) == pytest.approx(
            (ref.a, ref.b, ref.d), abs=1e-12
        )
        own = [f for f, m in zip(FRUIT_NAMES, mixed_result.own_misses[j]) if m]
        assert own == ref.unreachable()
        np.testing.assert_allclose(
            mixed_result.own_peak[j], np.nanmax(ref.max_torque_array(), axis=0), rtol=1e-9
        )


def _reached_by_fk(design, tree) -> list[bool]:
    """Independent check of reach: ikine-free, the closed form's angles put the tool on the fruit
    (forward kinematics) within the joint limits - else the fruit counts as missed."""
    out = []
    q = reach_angles(design.robot, np.array([tree[f] for f in FRUIT_NAMES])).q
    lo, hi = design.robot.qlim[:, 0], design.robot.qlim[:, 1]
    for qi, f in zip(q, FRUIT_NAMES):
        ok = bool(np.all(np.isfinite(qi)) and np.all(qi >= lo - 1e-9) and np.all(qi <= hi + 1e-9))
        ok = ok and np.allclose(fkine(design.robot, qi)[:3, 3], tree[f], atol=1e-9)
        out.append(ok)
    return out


@pytest.mark.parametrize("cover", (0.5, 0.9, 1.0))
def test_cover_design_misses_at_most_its_share(mixed, cover):
    r = O.design_orchard(O.parse_orchard(csv_text(mixed)), cover=cover)
    full = [all(_reached_by_fk(r.cover.design, t)) for t in mixed.values()]
    assert np.mean(full) >= cover - 1e-12
    missed = {t for t, _ in r.misses("cover")}
    assert missed == {n for n, ok in zip(mixed, full) if not ok}
    assert len(missed) <= (1 - cover) * len(mixed) + 1e-9


def test_cover_is_no_larger_than_the_envelope_and_reports_peaks(mixed_result):
    env = design_arm(O._quantile_fruits(mixed_result.orchard.points, 1.0))
    assert mixed_result.cover.a <= env.a + 1e-12
    peak = mixed_result.cover.peak_torque()
    ref = np.nanmax(np.abs(mixed_result.cover.peak).reshape(-1, 3), axis=0)
    assert np.all(np.isfinite(peak)) and np.allclose(peak, ref)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.3, 1.0))
def test_cover_property(seed, cover):
    trees = perturbed(load_fruits("peach").as_dict(), np.random.default_rng(seed), 12)
    r = O.design_orchard(O.parse_orchard(csv_text(trees)), cover=cover)
    assert r.cover.trees_reached.mean() >= cover - 1e-12


def test_yaml_and_csv_agree(mixed, tmp_path):
    import yaml

    sub = dict(list(mixed.items())[:6])
    (tmp_path / "o.yaml").write_text(yaml.safe_dump({"trees": sub}))
    (tmp_path / "o.csv").write_text(csv_text(sub))
    ry, rc = (O.design_orchard(O.read_orchard(tmp_path / f)) for f in ("o.yaml", "o.csv"))
    assert ry.orchard.names == rc.orchard.names
    np.testing.assert_allclose(ry.a, rc.a)
    assert ry.cover.a == pytest.approx(rc.cover.a)


BAD_CSV = [
    ("tree,fruit,x\n", 1, "header"),
    ("tree,fruit,x,y,z\nt,highest,0,0\n", 2, "4 cells"),
    ("tree,fruit,x,y,z\nt,top,0,0,1\n", 2, "unknown fruit 'top'"),
    ("tree,fruit,x,y,z\n# c\nt,highest,0,0,abc\n", 3, "highest.z: 'abc' is not a number"),
    ("tree,fruit,x,y,z\nt,highest,0,0,nan\n", 2, "must be finite"),
    ("tree,fruit,x,y,z\nt,highest,0,0,1\nt,highest,0,0,2\n", 3, "second highest fruit"),
    ("tree,fruit,x,y,z\nt,highest,0,0,1\n", 2, "lacks the lowest, left, right, front fruit"),
    (
        "tree,fruit,x,y,z\nt,highest,0,0,1\nt,lowest,0,0,2\nt,left,0,-1,1\nt,right,0,1,1\n"
        "t,front,1,0,1\n",
        3,
        "lowest fruit z=2 m is above the highest z=1 m",
    ),
]


@pytest.mark.parametrize("text, line, what", BAD_CSV)
def test_bad_csv_rows_name_their_line(text, line, what):
    with pytest.raises(O.OrchardError) as e:
        O.parse_orchard(text)
    assert f"line {line}" in str(e.value) and what in str(e.value)


def test_bad_yaml_names_its_line():
    peach = load_fruits("peach").as_dict()
    body = "".join(f"    {f}: {p}\n" for f, p in peach.items())
    text = "trees:\n  t1:\n" + body + "  t2:\n" + body.replace("2.012]", "x]")
    with pytest.raises(O.OrchardError, match=r"line 9: tree 't2'.*highest.z"):
        O.parse_orchard(text, "yaml")
    with pytest.raises(O.OrchardError, match="constructor"):
        O.parse_orchard("trees: !!python/object/apply:os.system [ls]\n", "yaml")


def test_size_limits(tmp_path, monkeypatch):
    monkeypatch.setattr(OF, "MAX_BYTES", 100)  # the limits live with the file formats
    big = tmp_path / "big.csv"
    big.write_text("tree,fruit,x,y,z\n" + "t,highest,0,0,1\n" * 20)
    with pytest.raises(O.OrchardError, match="limit"):
        O.read_orchard(big)
    monkeypatch.setattr(OF, "MAX_BYTES", 10**7)
    monkeypatch.setattr(OF, "MAX_TREES", 2)
    with pytest.raises(O.OrchardError, match="more than 2 trees"):
        O.parse_orchard(csv_text({f"t{i}": load_fruits("peach").as_dict() for i in range(4)}))


def test_cli_orchard_json():
    rc, out, err = run_cli("design", "--orchard", SAMPLE, "--cover", "0.9", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    ref = O.design_orchard(O.read_orchard(SAMPLE), cover=0.9)
    assert doc["trees"] == 24 and doc["average"]["a"] == pytest.approx(ref.average.a)
    assert doc["cover"]["share"] >= 0.9
    peach = design_arm(load_fruits("peach"))  # the sample's tree peach-0 is the thesis's
    assert doc["per_tree"][0]["a"] == pytest.approx(peach.a)


def test_cli_orchard_text():
    rc, out, err = run_cli("design", "--orchard", SAMPLE)
    assert rc == 0, err
    assert "Orchard of 24 trees" in out and "average (thesis)" in out and "cover 0.9" in out


@pytest.mark.parametrize(
    "args, msg",
    [
        (("--orchard", "nope.csv"), "--orchard: cannot read nope.csv"),
        (("--orchard", SAMPLE, "--cover", "1.5"), "--cover: must be a share"),
        (("--orchard", SAMPLE, "--cover", "abc"), "--cover: 'abc' is not a number"),
        (("--cover", "0.9", "--fruits", "peach"), "--cover needs --orchard"),
        (("--orchard", SAMPLE, "--fruits", "peach"), "cannot be combined with --fruits"),
    ],
)
def test_cli_orchard_errors_are_one_line(args, msg, tmp_path):
    rc, out, err = run_cli("design", *args)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and msg in err and "Traceback" not in err


@pytest.mark.parametrize("extra", (("--fruits", "peach"), ("--orchard", SAMPLE)))
def test_cli_urdf(extra, tmp_path):
    pytest.importorskip(
        "fruitarm.urdf", reason="fruitarm.urdf (the URDF export) is not merged yet"
    )
    path = tmp_path / "arm.urdf"
    rc, out, err = run_cli("design", *extra, "--urdf", path)
    assert rc == 0, err
    assert "<robot" in path.read_text()


def test_one_tree_is_a_tree_not_trees():
    one = "tree,fruit,x,y,z\n" + "".join(
        f"t1,{n},{x},{y},{z}\n" for n, (x, y, z) in load_fruits("peach").as_dict().items()
    )
    assert O.design_orchard(O.parse_orchard(one)).summary().startswith("Orchard of 1 tree\n")
