"""Sizing rule and fruit input of the Fruit Picking Arm Designer (thesis Ch. 5)."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from fruitarm.designer import (
    FRUIT_NAMES,
    REACH_FACTOR,
    READY_REACH,
    FruitError,
    design_arm,
    fruit_set,
    load_fruits,
    reach_angles,
    size_arm,
)
from fruitarm.models.results import thesis_results

RES = thesis_results()
CASES = ("peach", "citrus", "hedge")


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("out", ("a", "b", "d"))
def test_reported_arms(case, out):
    """Peach, citrus and hedge: a, b, d to the printed precision."""
    ref = RES[f"ch5.{case}.{out}"]
    got = getattr(size_arm(load_fruits(case)), out)
    assert abs(got - ref["value"]) <= ref["tolerance"], (case, out, got, ref["value"])


def test_reach_factor_is_the_pythagorean_relation():
    """(2a)^2 = R^2 + (a + a/sqrt2)^2, and it is not 0.96."""
    a, R = REACH_FACTOR, 1.0
    assert (2 * a) ** 2 == pytest.approx(R**2 + (a + READY_REACH * a) ** 2, rel=1e-15)
    assert READY_REACH == pytest.approx(1 / math.sqrt(2), rel=1e-15)
    assert abs(REACH_FACTOR - 0.96) > 3e-4


def test_rounded_constant_does_not_reproduce_peach_d():
    """0.96 in place of the exact factor misses the printed peach d; the exact one hits it."""
    f = load_fruits("peach")
    R = size_arm(f).radius
    ref = RES["ch5.peach.d"]
    d_096 = f.front[0] + READY_REACH * 0.96 * R
    assert abs(d_096 - ref["value"]) > ref["tolerance"]


@pytest.mark.parametrize("case", ("peach", "citrus"))
def test_text_rule_is_far_from_the_reported_arm(case):
    """The literal formula (2a)^2 = ((z1-z2)/2)^2 + d^2 gives a much shorter arm."""
    s_text = size_arm(load_fruits(case), rule="text")
    ref = RES[f"ch5.{case}.a"]["value"]
    assert s_text.a < 0.9 * ref
    assert (2 * s_text.a) ** 2 == pytest.approx(s_text.half_height**2 + s_text.d**2, rel=1e-12)
    assert s_text.b == size_arm(load_fruits(case)).b


def test_d_sits_the_ready_pose_on_the_front_fruit():
    """The ready-pose tip lies at the front fruit's depth (x in the tree frame)."""
    d = design_arm(load_fruits("peach"))
    tip = d.robot.fkine(d.qready)[:3, 3]
    assert tip[0] == pytest.approx(d.fruits.front[0], abs=1e-12)


# ------------------------------------------------------------------ reach guarantee (hypothesis)
@st.composite
def covered_fruits(draw):
    """Five fruits inside the region the rule guarantees: x in [x_front - a, x_front] and within
    R of the base's horizontal axis (y = 0, z = b)."""
    u = st.floats(0.0, 1.0)
    h, wl, wr = draw(st.floats(0.0, 2.5)), draw(st.floats(0.0, 2.5)), draw(st.floats(0.0, 2.5))
    R = max(h, wl, wr)
    assume(R > 0.05)
    zlow, xf = draw(st.floats(0.0, 1.5)), draw(st.floats(0.0, 3.0))
    b, a = zlow + h, REACH_FACTOR * R

    def depth():
        return xf - draw(u) * min(a, xf)

    def within(lo, hi, t):
        return lo + t * (hi - lo)

    side = math.sqrt(max(R**2 - h**2, 0.0))
    yl, yr = -wl, wr
    zl = math.sqrt(max(R**2 - wl**2, 0.0))
    zr = math.sqrt(max(R**2 - wr**2, 0.0))
    fr = {
        "highest": [depth(), within(max(yl, -side), min(yr, side), draw(u)), b + h],
        "lowest": [depth(), within(max(yl, -side), min(yr, side), draw(u)), b - h],
        "left": [depth(), yl, within(max(b - h, b - zl), min(b + h, b + zl), draw(u))],
        "right": [depth(), yr, within(max(b - h, b - zr), min(b + h, b + zr), draw(u))],
    }
    rad = draw(u) * R
    ang = draw(st.floats(0, 2 * math.pi))
    fr["front"] = [
        xf,
        min(max(rad * math.cos(ang), yl), yr),
        min(max(b + rad * math.sin(ang), b - h), b + h),
    ]
    return fr


@settings(max_examples=80, deadline=None)
@given(covered_fruits())
def test_designed_arm_reaches_all_five(fruits):
    d = design_arm(fruits)
    r = reach_angles(d.robot, d.points())
    assert r.reachable.all()
    assert np.allclose(d.robot.fkine(r.q)[:, :3, 3], d.points(), atol=1e-8)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.1, 3.0), st.floats(0.0, 2.0), st.floats(0.0, 2 * math.pi))
def test_guarantee_is_tight(R, xf, ang):
    """A point at depth x_front - a and R off-axis is at exactly 2a from the shoulder."""
    fr = {
        "highest": [xf, 0, 2 * R + 0.5],
        "lowest": [xf, 0, 0.5],
        "left": [xf, -R, R + 0.5],
        "right": [xf, R, R + 0.5],
        "front": [xf, 0, R + 0.5],
    }
    d = design_arm(fr)
    p = np.array([xf - d.a, R * math.cos(ang), d.b + R * math.sin(ang)])
    shoulder = d.robot.base[:3, 3]
    assert np.linalg.norm(p - shoulder) == pytest.approx(2 * d.a, rel=1e-12)
    assert not reach_angles(d.robot, p + np.array([-1e-3, 0, 0])).reachable[0]


# ------------------------------------------------------------------------------- bad input
GOOD = {
    "highest": [0.4, -0.1, 2.0],
    "lowest": [0.6, 0.0, 0.4],
    "left": [0.3, -1.6, 1.1],
    "right": [0.5, 1.7, 1.5],
    "front": [0.7, -0.4, 1.8],
}


def _with(name, value):
    fr = dict(GOOD)
    if value is None:
        del fr[name]
    else:
        fr[name] = value
    return fr


@pytest.mark.parametrize(
    "fruits, field, text",
    [
        (_with("front", None), "front", "front: fruit is missing"),
        (_with("lowest", [0.6, "abc", 0.4]), "lowest.y", "lowest.y: 'abc' is not a number"),
        (
            _with("left", [0.3, float("nan"), 1.1]),
            "left.y",
            "left.y: must be a finite number of metres, got nan",
        ),
        (
            _with("lowest", [0.6, 0.0, 2.5]),
            "lowest",
            "lowest fruit z=2.5 m is above the highest z=2 m",
        ),
        (
            _with("highest", [-0.2, -0.1, 2.0]),
            "highest.x",
            "highest fruit x=-0.2 m is behind the tree frame's origin",
        ),
        (_with("front", [0.7, -0.4]), "front", "front: expected 3 numbers (x, y, z) in m, got 2"),
        (_with("top", [0, 0, 1]), "top", "top: unknown fruit"),
        (
            _with("front", [0.45, -0.4, 1.8]),
            "front",
            "front fruit x=0.45 m is not the front-most: the lowest fruit has x=0.6 m",
        ),
        (
            _with("left", [0.3, 1.8, 1.1]),
            "left",
            "left fruit y=1.8 m is to the right of the right fruit y=1.7 m",
        ),
        (
            _with("lowest", [0.6, 0.0, -0.1]),
            "lowest.z",
            "lowest fruit z=-0.1 m is below the ground",
        ),
        ([1, 2, 3], "fruits", "fruits: expected a mapping"),
    ],
)
def test_bad_fruits(fruits, field, text):
    with pytest.raises(FruitError) as e:
        design_arm(fruits)
    assert str(e.value).startswith(text)
    assert e.value.field == field
    assert isinstance(e.value, ValueError)


def test_fruit_mapping_forms_agree():
    as_xyz = {k: dict(zip("xyz", v)) for k, v in GOOD.items()}
    as_str = {k: [str(c) for c in v] for k, v in GOOD.items()}
    ref = fruit_set(GOOD).array()
    assert np.array_equal(fruit_set(as_xyz).array(), ref)
    assert np.array_equal(fruit_set(as_str).array(), ref)
    assert list(fruit_set(GOOD).as_dict()) == list(FRUIT_NAMES)


def test_zero_span_is_rejected():
    flat = {k: [0.5, 0.0, 1.0] for k in FRUIT_NAMES}
    with pytest.raises(ValueError, match="span R = 0 m"):
        size_arm(flat)


@pytest.mark.parametrize("eps", [1e-300, 1e-200, 1e-6, 0.0099])
def test_a_spot_is_not_a_tree(eps):
    """Five fruits within less than MIN_SPAN of each other: one clear error naming the span and
    the limit, for both rules, and no numpy warning on the way (issue 12)."""
    tiny = {
        "highest": (0, 0, 1 + 2 * eps),
        "lowest": (0, 0, 1),
        "left": (0, -eps, 1 + eps),
        "right": (0, eps, 1 + eps),
        "front": (eps, 0, 1 + eps),
    }
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for rule in ("thesis", "text"):
            with pytest.raises(ValueError, match=r"below the 0\.01 m"):
                design_arm(tiny, rule=rule)


@pytest.mark.parametrize(
    "text, msg",
    [
        ("- 1\n- 2\n", "holds a list, not a mapping"),
        ("", "holds nothing, not a mapping"),
        ("a: [1\n", "not valid YAML"),
    ],
)
def test_bad_fruit_files(tmp_path, text, msg):
    p = tmp_path / "f.yaml"
    p.write_text(text)
    with pytest.raises(FruitError, match=msg) as e:
        load_fruits(p)
    assert e.value.field == "--fruits"
