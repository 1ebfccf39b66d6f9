"""Symbolic D-H tables and kinematics (thesis eqs. 2-1 ... 2-3) against the numeric model."""

import math

import numpy as np
import pytest
import sympy as sp

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.models.results import thesis_results, thesis_vector
from fruitarm.symbolic.table import exact_trig
from symbolic_helpers import evaluate

PUMA = fa.puma560()
Q = sy.joint_symbols(6)[0]


@pytest.fixture(scope="module")
def T6():
    return sy.fkine(PUMA)


def test_t6_matches_numeric_fkine(T6):
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (300, 6))
    T = PUMA.base @ evaluate(T6, Q, q) @ PUMA.tool
    np.testing.assert_allclose(T, PUMA.fkine(q), atol=1e-12)


def test_t6_thesis_example_pose(T6):
    """The chapter-3 forward-kinematics example: fkine(qreach) puts the tool at (0.5, 0.6, 0.3)
    m."""
    res = thesis_results()
    q = thesis_vector("ch3.fk.qreach")
    p = evaluate(T6[:3, 3], Q, q)[0, :, 0]
    for k, axis in enumerate("xyz"):
        entry = res[f"ch3.fk.p.{axis}"]
        assert abs(p[k] - entry["value"]) <= entry["tolerance"]


def test_t6_readable_form():
    """With symbolic lengths T6 is Paul's closed form: joints 2, 3 enter only as q2 and q2 + q3,
    and the wrist position needs no joint 4-6 terms."""
    T = sy.fkine(sy.from_robot(PUMA, lengths="symbolic"))
    short = T.applyfunc(sy.abbreviate)
    names = {s.name for s in short.free_symbols}
    assert {"s_23", "c_23", "s_2", "c_2"} <= names
    assert not names & {"s_3", "c_3"}
    assert {s.name for s in short[:3, 3].free_symbols} == {
        "a2",
        "a3",
        "d2",
        "d4",
        "s_1",
        "c_1",
        "s_2",
        "c_2",
        "s_23",
        "c_23",
    }
    a2, a3, d2, d4 = sp.symbols("a2 a3 d2 d4")
    s2, c2, s23, c23 = sp.symbols("s_2 c_2 s_23 c_23")
    assert sp.expand(short[2, 3] - (a2 * s2 + a3 * s23 + d4 * c23)) == 0
    values = {
        sp.Symbol(k): float(v)
        for k, v in (("a2", PUMA.a[1]), ("a3", PUMA.a[2]), ("d2", PUMA.d[1]), ("d4", PUMA.d[3]))
    }
    q = np.random.default_rng(4).uniform(-np.pi, np.pi, (50, 6))
    np.testing.assert_allclose(evaluate(T.subs(values), Q, q), PUMA.fkine(q), atol=1e-12)


def test_simplified_equals_plain_product(T6):
    plain = sy.fkine(PUMA, simplify=False)
    q = np.random.default_rng(5).uniform(-np.pi, np.pi, (50, 6))
    np.testing.assert_allclose(evaluate(plain, Q, q), evaluate(T6, Q, q), atol=1e-12)
    assert sp.count_ops(T6) < sp.count_ops(plain)


def test_link_transform_is_eq_2_2_with_exact_twists():
    th, d, a = sp.symbols("theta d a")
    A = sy.link_transform(th, d, a, math.pi / 2)  # a float twist becomes exact
    assert A[2, 1] == 1 and A[2, 2] == 0 and A[0, 1] == 0
    R = A[:3, :3]
    assert sp.simplify(R.T * R - sp.eye(3)) == sp.zeros(3)
    al = sp.Symbol("alpha")
    G = sy.link_transform(th, d, a, al)
    assert G[0, 1] == -sp.sin(th) * sp.cos(al) and G[1, 3] == a * sp.sin(th) and G[2, 3] == d


@pytest.mark.parametrize(
    "angle, expected",
    [
        (0.0, (1, 0)),
        (math.pi / 2, (0, 1)),
        (-math.pi / 2, (0, -1)),
        (math.pi, (-1, 0)),
        (3 * math.pi / 2 + 1e-13, (0, -1)),
    ],
)
def test_exact_trig_snaps_multiples_of_quarter_turns(angle, expected):
    assert exact_trig(sp.Float(angle)) == expected


def test_exact_trig_keeps_other_angles():
    c, s = exact_trig(sp.Float(0.3))
    assert float(c) == pytest.approx(math.cos(0.3), abs=1e-15) and isinstance(c, sp.Float)
    assert exact_trig(sp.Float(math.pi / 2 + 1e-9))[0] != 0


def test_prismatic_and_offsets_match_numeric():
    """An R-P-R arm with joint offsets and a prismatic joint's constant angle, against dh_robot."""
    r = fa.dh_robot(
        alpha=[math.pi / 2, -math.pi / 2, 0.3],
        a=[0.1, 0.0, 0.25],
        d=[0.2, 0.0, 0.05],
        offset=[0.4, 0.15, -math.pi / 2],
        theta=[0.0, 0.7, 0.0],
        joint="RPR",
    )
    q = np.random.default_rng(6).uniform(-1, 1, (100, 3))
    T = sy.fkine(r)
    np.testing.assert_allclose(evaluate(T, sy.joint_symbols(3)[0], q), r.fkine(q), atol=1e-12)


@pytest.mark.parametrize(
    "kw, message",
    [
        (dict(alpha=[0, 0], a=[1.0], d=[0, 0]), "a must have 2 entries"),
        (dict(alpha=[0, 0], a=[1.0, "0.5"], d=[0, 0]), r"a\[2\] must be a real number"),
        (dict(alpha=[0, 0], a=[1.0, None], d=[0, 0]), r"a\[2\] must be a real number"),
        (dict(alpha=[0, 0], a=[1.0, 1.0], d=[0, float("nan")]), r"d\[2\] must be finite"),
        (dict(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], mass=[1.0, True]), r"mass\[2\]"),
        (dict(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], joint="RX"), "joint must give 'R' or 'P'"),
        (dict(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], com=[(0, 0, 0)]), "com must have 2 entries"),
        (
            dict(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], com=[(0, 0), (0, 0, 0)]),
            r"com\[1\] must have 3",
        ),
        (
            dict(
                alpha=[0, 0],
                a=[1.0, 1.0],
                d=[0, 0],
                inertia=[np.eye(3), [[1, 2, 0], [0, 1, 0], [0, 0, 1]]],
            ),
            r"inertia\[2\] must be symmetric",
        ),
        (dict(alpha=[0, 0], a=[1.0, sp.I], d=[0, 0]), r"a\[2\] must be finite and real"),
        (dict(alpha=[], a=[], d=[]), "alpha must be a non-empty list"),
        (
            dict(alpha=[0, 0], a=[1.0, 1.0], d=[0, 0], gravity=(0, -9.81)),
            "gravity must have 3 entries",
        ),
    ],
)
def test_bad_tables_raise_naming_the_field(kw, message):
    with pytest.raises(ValueError, match=message):
        sy.dh_table(**kw)


def test_bad_inputs_elsewhere():
    with pytest.raises(ValueError, match="prismatic must hold booleans"):
        sy.SymbolicDH(
            alpha=[0],
            a=[1],
            d=[0],
            offset=[0],
            theta=[0],
            prismatic=["R"],
            mass=[0],
            com=[(0, 0, 0)],
            link_inertia=[np.zeros((3, 3))],
            armature=[0],
        )
    with pytest.raises(ValueError, match="robot must be a fruitarm.dh.Robot or a SymbolicDH"):
        sy.fkine("puma560")
    with pytest.raises(ValueError, match="lengths must be"):
        sy.from_robot(PUMA, lengths="exact")
    with pytest.raises(ValueError, match="q must have 6 entries"):
        sy.link_transforms(PUMA, sp.symbols("x y"))


def test_from_robot_round_trip():
    t = sy.from_robot(PUMA, motor=True)
    assert t.n == 6 and t.prismatic == (False,) * 6
    np.testing.assert_allclose([float(x) for x in t.a], PUMA.a)
    np.testing.assert_allclose([float(x) for x in t.armature], PUMA.armature)
    np.testing.assert_allclose(np.array(t.link_inertia, dtype=float), PUMA.link_inertia)
    assert sy.from_robot(PUMA).armature == (0,) * 6
