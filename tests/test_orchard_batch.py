"""The orchard's batch paths (issue 21 item 4) against the per-tree loop they replace.

``per_tree_reference`` is the loop ``design_orchard`` ran before (one ``size_arm``,
``scaled_arm`` and ``peak_torques`` per tree), kept here as the reference; the batch functions
(``size_arms``, ``scaled_arms``, ``peak_torques_batch``, ``fruit_sets_valid`` and the CSV reader's
comma split) are each checked against their one-at-a-time counterpart, exactly where they do the
same arithmetic."""

import csv

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from fruitarm.batch import robots_batch
from fruitarm.designer import FRUIT_NAMES, design_arm, load_fruits
from fruitarm.designer import orchard as O
from fruitarm.designer import orchard_files as OF
from fruitarm.designer.arm import qready3, scaled_arm, scaled_arms
from fruitarm.designer.cycle import peak_torques, peak_torques_batch
from fruitarm.designer.fruits import FruitError, fruit_set, fruit_sets_valid
from fruitarm.designer.reach import reach_angles
from fruitarm.designer.sizing import MIN_SPAN, size_arm, size_arms
from fruitarm.io import csv_lines
from fruitarm.models import puma560, thesis_time

BASES = np.array([load_fruits(t).array() for t in ("peach", "citrus", "hedge")])


def per_tree_reference(orchard, rule="thesis"):
    """The per-tree loop of ``design_orchard`` before the batch paths: a, b, d (T,), own misses
    (T, 5) and own peak torques (T, 3)."""
    pts = orchard.points
    T = len(pts)
    a, b, d = np.empty(T), np.empty(T), np.empty(T)
    puma = puma560("thesis")
    for i, p in enumerate(pts):
        sz = size_arm(dict(zip(FRUIT_NAMES, p)), rule=rule)
        a[i], b[i], d[i] = sz.a, sz.b, sz.d
    unit = scaled_arm(1.0, puma=puma)
    local = (pts - np.stack([d, np.zeros(T), b], axis=1)[:, None, :]) / a[:, None, None]
    r = reach_angles(unit, local.reshape(-1, 3))
    miss = ~r.within_limits.reshape(T, 5)
    q = r.q.reshape(T, 5, 3)
    peak = np.full((T, 3), np.nan)
    t, ready = thesis_time(), qready3()
    for i in range(T):
        if not miss[i].all():
            robot = scaled_arm(a[i], b[i], d[i], puma=puma)
            ok = ~miss[i]
            peak[i] = peak_torques(robot, q[i][ok], t, ready).max(axis=0)
    return a, b, d, miss, peak


def assert_torques_close(x, ref, rtol=1e-12):
    """Equal to ``rtol`` of each row's largest torque (a torque near 0, joint 1's on the axis,
    is round-off of that size); NaN where ``ref`` is NaN."""
    assert np.array_equal(np.isnan(x), np.isnan(ref))
    scale = np.fmax.reduce(np.abs(ref), axis=-1, keepdims=True)  # NaN: a NaN row
    with np.errstate(invalid="ignore"):
        bad = np.abs(x - ref) > rtol * scale
    assert not bad.any(), (x[bad], ref[bad])


@st.composite
def orchards(draw, max_trees=12):
    """Random valid trees near the bundled ones (scaled and moved), some of them far off so that
    their own arm misses fruits; as an Orchard."""
    T = draw(st.integers(1, max_trees))
    base = BASES[draw(hnp.arrays(np.int64, T, elements=st.integers(0, 2)))]
    scale = draw(hnp.arrays(float, (T, 1, 1), elements=st.floats(0.3, 2.5)))
    move = draw(hnp.arrays(float, (T, 5, 3), elements=st.floats(-0.6, 0.6)))
    pts = base * scale + move
    pts[:, :, [0, 2]] = np.abs(pts[:, :, [0, 2]])
    pts = pts[fruit_sets_valid(pts)]
    assume(len(pts) > 0)
    n = len(pts)
    return O.Orchard(tuple(f"t{i}" for i in range(n)), pts, tuple(range(2, 2 + 5 * n, 5)))


@settings(max_examples=40, deadline=None)
@given(orchards(), st.sampled_from(("thesis", "text")), st.sampled_from((1, 2, 5, 1024)))
def test_per_tree_designs_equal_the_per_tree_loop(orchard, rule, chunk):
    a, b, d, miss, peak = per_tree_reference(orchard, rule)
    sa, sb, sd = O._sizes(orchard, rule)
    assert np.array_equal(sa, a) and np.array_equal(sb, b) and np.array_equal(sd, d)
    own_miss, own_peak = O._own_designs(orchard.points, sa, sb, sd, puma560("thesis"), chunk)
    assert np.array_equal(own_miss, miss)
    assert_torques_close(own_peak, peak)


def test_design_orchard_equals_the_loop_and_design_arm():
    """The whole result on a fixed orchard, and each tree's own arm against ``design_arm``."""
    rng = np.random.default_rng(3)
    pts = BASES[rng.integers(0, 3, 200)] * rng.uniform(0.5, 2.0, (200, 1, 1))
    pts = pts + rng.uniform(-0.3, 0.3, pts.shape)
    pts[:, :, [0, 2]] = np.abs(pts[:, :, [0, 2]])
    pts = pts[fruit_sets_valid(pts)]
    orchard = O.Orchard(tuple(map(str, range(len(pts)))), pts, tuple(range(len(pts))))
    r = O.design_orchard(orchard)
    a, b, d, miss, peak = per_tree_reference(orchard)
    assert np.array_equal(r.a, a) and np.array_equal(r.b, b) and np.array_equal(r.d, d)
    assert np.array_equal(r.own_misses, miss) and miss.any() and not miss.all()
    assert_torques_close(r.own_peak, peak)
    for i in range(0, len(pts), 23):
        ref = design_arm(dict(zip(FRUIT_NAMES, pts[i])))
        assert (ref.a, ref.b, ref.d) == (r.a[i], r.b[i], r.d[i])
        ok = ref.reach.within_limits
        assert np.array_equal(~ok, r.own_misses[i])
        if ok.any():
            want = np.max(ref.max_torque_array()[ok], axis=0)
            np.testing.assert_allclose(r.own_peak[i], want, rtol=1e-9, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(orchards(), st.sampled_from(("thesis", "text")))
def test_size_arms_is_size_arm_to_the_last_bit(orchard, rule):
    s = size_arms(orchard.points, rule)
    for i, p in enumerate(orchard.points):
        one = size_arm(dict(zip(FRUIT_NAMES, p)), rule)
        got = tuple(float(getattr(s, f)[i]) for f in ("a", "b", "d", "half_height", "half_width"))
        assert got == one[:5]


def test_size_arms_names_a_tree_too_small_to_size():
    pts = np.array([BASES[0], BASES[0] * 0 + [0.1, 0.0, 1.0]])  # the second is one spot
    with pytest.raises(ValueError, match=rf"tree 1: fruits span R = 0 m.*{MIN_SPAN}"):
        size_arms(pts)
    text = "tree,fruit,x,y,z\n" + "".join(
        f"{t},{f},{x},{y},{z}\n" for t, P in zip("AB", pts) for f, (x, y, z) in zip(FRUIT_NAMES, P)
    )
    with pytest.raises(O.OrchardError, match=r"line 7: tree 'B': fruits span"):
        O.design_orchard(O.parse_orchard(text))


@pytest.mark.parametrize("inertia", ("suspension", "cube", "stretch"))
@pytest.mark.parametrize("offsets", ("none", "puma"))
def test_scaled_arms_are_scaled_arm_to_the_last_bit(inertia, offsets):
    a = np.random.default_rng(1).uniform(0.05, 3.0, 300)
    got = scaled_arms(a, inertia=inertia, offsets=offsets)
    ref = robots_batch([scaled_arm(x, inertia=inertia, offsets=offsets) for x in a])
    assert np.array_equal(got.V, ref.V)


def test_scaled_arms_rejects_bad_lengths():
    for bad in ([], [1.0, -0.5], [np.nan], [[1.0]]):
        with pytest.raises(ValueError, match="a must be a non-empty"):
            scaled_arms(bad)


@settings(max_examples=20, deadline=None)
@given(
    hnp.arrays(float, st.integers(1, 40), elements=st.floats(0.05, 3.0)),
    st.integers(1, 7),
    st.integers(0, 2**32 - 1),
)
def test_peak_torques_batch_is_peak_torques_per_robot(a, chunk, seed):
    rng = np.random.default_rng(seed)
    Q = rng.uniform(-1.5, 1.5, (len(a), 3))
    Q[rng.random(len(a)) < 0.2] = np.nan  # no target: a NaN row
    got = peak_torques_batch(scaled_arms(a), Q, chunk=chunk)
    ref = np.array([peak_torques(scaled_arm(x), q[None])[0] for x, q in zip(a, Q)])
    assert_torques_close(got, ref, rtol=1e-13)


def test_peak_torques_batch_checks_its_input():
    arms = scaled_arms([0.5, 1.0])
    with pytest.raises(ValueError, match=r"qreach must have shape \(2, 3\)"):
        peak_torques_batch(arms, np.zeros((3, 3)))
    with pytest.raises(TypeError, match="RobotBatch"):
        peak_torques_batch(scaled_arm(0.5), np.zeros((1, 3)))


@settings(max_examples=200, deadline=None)
@given(
    hnp.arrays(
        float,
        (5, 3),
        elements=st.one_of(
            st.floats(-0.5, 3.0), st.sampled_from([0.0, 1.0, 1.0 + 1e-12, 50.0, 50.5])
        ),
    )
)
def test_fruit_sets_valid_is_fruit_set(p):
    try:
        fruit_set(dict(zip(FRUIT_NAMES, p)))
        ok = True
    except FruitError:
        ok = False
    assert fruit_sets_valid(p[None]).tolist() == [ok]


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.text("ab ,", max_size=4), st.sampled_from(FRUIT_NAMES), st.floats(0, 3), st.text()
        ),
        max_size=6,
    )
)
def test_the_comma_split_is_what_csv_reads(rows):
    """Quote-free lines are split at commas, others go through csv: the same cells either way."""
    for name, fruit, x, extra in rows:
        line = f"{name},{fruit},{x!r},{extra}"
        if OF._plain(line) and "\n" not in line:
            assert line.split(",") == next(csv.reader([line]))


def test_a_quoted_orchard_reads_as_the_plain_one():
    trees = {f"t{i}": dict(zip(FRUIT_NAMES, p.tolist())) for i, p in enumerate(BASES)}
    rows = [f"{t},{f},{x!r},{y!r},{z!r}" for t, fr in trees.items() for f, (x, y, z) in fr.items()]
    plain = O.parse_orchard("tree,fruit,x,y,z\n" + "\n".join(rows))
    quoted = O.parse_orchard(
        '"tree",fruit,x,y,z\r\n' + "\r\n".join(f'"{r}"'.replace(",", '","') for r in rows)
    )
    assert plain.names == quoted.names and np.array_equal(plain.points, quoted.points)


def test_cover_shrink_reports_the_quantile_of_its_scale():
    """Identical trees: the median arm reaches them all, so the cover arm is it shrunk by k and
    its quantile is k/2 (the module doc; it was the bisection's lower bracket times k, 0 until
    a step failed)."""
    pts = np.repeat(BASES[:1], 10, axis=0)
    orchard = O.Orchard(tuple(map(str, range(10))), pts, tuple(range(10)))
    r = O.design_orchard(orchard, cover=0.9)
    median = design_arm(O._quantile_fruits(pts, 0.5))
    k = r.cover.a / median.a
    assert 0 < k < 1 and r.cover.trees_reached.all()
    assert r.cover_quantile == pytest.approx(k / 2, rel=1e-12)
    assert r.to_dict()["cover"]["quantile"] == r.cover_quantile


def test_the_byte_limits_hold_their_trees(tmp_path):
    """MAX_BYTES holds MAX_TREES trees of long names and full-precision coordinates; a CSV over
    the YAML limit reads, a YAML file over it does not."""
    worst = -1.2345678901234567  # 19 characters
    tree = "".join(
        f"block-17-row-042-tree-{OF.MAX_TREES:07d},{f},{worst!r},{worst!r},{worst!r}\n"
        for f in FRUIT_NAMES
    )
    assert len("tree,fruit,x,y,z\n") + OF.MAX_TREES * len(tree) <= OF.MAX_BYTES
    one = "tree,fruit,x,y,z\n" + "".join(
        f"t,{f},{x!r},{y!r},{z!r}\n" for f, (x, y, z) in zip(FRUIT_NAMES, BASES[0].tolist())
    )
    big = tmp_path / "big.csv"
    big.write_text("#" * (OF.YAML_BYTES + 10) + "\n" + one)
    assert O.read_orchard(big).names == ("t",)
    yml = tmp_path / "big.yaml"
    yml.write_text("#" * (OF.YAML_BYTES + 10) + "\ntrees: {}\n")
    with pytest.raises(O.OrchardError, match="limit"):
        O.read_orchard(yml)
    with pytest.raises(O.OrchardError, match="limit of 8 MiB"):
        O.parse_orchard(yml.read_text(), "yaml")


@settings(max_examples=200, deadline=None)
@given(st.text(st.sampled_from("ab,# \n\r\u2028\x0c"), max_size=40))
def test_the_line_reader_numbers_lines_as_a_split_at_newlines(text):
    """fruitarm.io.csv_lines, the orchard's and the data files' line reader."""
    want = [
        (i, ln)
        for i, ln in enumerate((x.removesuffix("\r") for x in text.split("\n")), start=1)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    assert list(csv_lines(text)) == want
