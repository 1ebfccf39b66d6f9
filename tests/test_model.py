"""The D-H model, the thesis's Puma 560 built from data/, and the data reader's checks."""

import numpy as np
import pytest

import fruitarm as fa
from fruitarm.io import DataError, read_table
from fruitarm.models.results import thesis_results, thesis_vector
from fruitarm.safeyaml import read_yaml


def test_fkine_thesis_example_reaches_printed_point():
    """Chapter 3: fkine([1.0694 0.0637 -0.9054 0 0.8417 -1.0694]) = [0.5 0.6 0.3]."""
    q = thesis_vector("ch3.fk.qreach")
    p = fa.puma560().fkine(q)[:3, 3]
    res = thesis_results()
    for axis, value in zip("xyz", p):
        ref = res[f"ch3.fk.p.{axis}"]
        assert abs(value - ref["value"]) <= ref["tolerance"], (axis, value, ref)


def test_puma_parameters_come_from_the_listing():
    """The model holds the data files' numbers, in SI units, in the listing's places."""
    r = fa.puma560()
    dh = read_table(fa.io.data_path("puma560", "dh.csv"))
    for key in ("a", "d", "alpha"):
        np.testing.assert_array_equal(getattr(r, key), dh[key])
    np.testing.assert_allclose(r.alpha, np.pi / 2 * np.array([1, 0, -1, 1, -1, 0]), atol=1e-15)
    assert r.d[1] > 0 and r.d[2] == 0, "the thesis puts the shoulder offset on link 2"
    lim = read_table(fa.io.data_path("puma560", "joint_limits.csv"))
    np.testing.assert_array_equal(r.qlim[:3], np.column_stack([lim["qmin"], lim["qmax"]]))
    assert np.all(np.isinf(r.qlim[3:]))
    links = read_table(fa.io.data_path("puma560", "links.csv"))
    np.testing.assert_array_equal(r.mass, links["m"])
    np.testing.assert_array_equal(r.com[:, 2], links["rz"])
    np.testing.assert_array_equal(r.link_inertia[:, 1, 1], links["Iyy"])
    diff = read_table(fa.io.data_path("puma560", "text_vs_code.csv"))
    text = fa.puma560("thesis-text")
    got = {
        "Iyy[kg*m^2]": (r.link_inertia[3, 1, 1], text.link_inertia[3, 1, 1]),
        "rz[m]": (r.com[5, 2], text.com[5, 2]),
    }
    for link, col, t, c in zip(diff["link"], diff["column"], diff["text"], diff["code"]):
        assert got[col] == (float(c), float(t)), (link, col)
    mot = read_table(fa.io.data_path("puma560", "motors.csv"))
    np.testing.assert_array_equal(r.G, mot["G"])
    np.testing.assert_array_equal(r.Tc, np.column_stack([mot["Tc_pos"], mot["Tc_neg"]]))
    assert r.G[0] < 0 < r.G[1], "signed gear ratios as the listing has them"


def test_thesis_results_file_is_checked(tmp_path, monkeypatch):
    import fruitarm.io as fio
    import fruitarm.models.results as fres

    def results(text):
        folder = tmp_path / "thesis"
        folder.mkdir(exist_ok=True)
        (folder / "results.csv").write_text("id,value,unit,tolerance,source\n" + text)
        monkeypatch.setattr(fio, "DATA_DIR", tmp_path)
        return fres.thesis_results

    with pytest.raises(DataError, match="line 2 has 3 cells"):
        results("a.1,1,m\n")()
    with pytest.raises(DataError, match="id 'a.1' appears twice"):
        results("a.1,1,m,0,s\na.1,2,m,0,s\n")()
    with pytest.raises(DataError, match="tolerance >= 0"):
        results("a.1,1,m,-1,s\n")()
    with pytest.raises(DataError, match="must be numbers"):
        results("a.1,one,m,0,s\n")()
    results("v.2,2,m,0,s\nv.1,1,m,0,s\np.z,3,m,0,s\np.x,1,m,0,s\np.y,2,m,0,s\n")
    assert fres.thesis_vector("v").tolist() == [1.0, 2.0]
    assert fres.thesis_vector("p").tolist() == [1.0, 2.0, 3.0]
    results("w.1,1,m,0,s\nw.3,3,m,0,s\n")
    with pytest.raises(DataError, match="numbered 1..n"):
        fres.thesis_vector("w")


def test_consensus_model_same_end_effector_other_dynamics():
    rng = np.random.default_rng(2)
    q = rng.uniform(-np.pi, np.pi, (50, 6))
    thesis, cons = fa.puma560(), fa.puma560("consensus")
    np.testing.assert_allclose(thesis.fkine(q), cons.fkine(q), atol=1e-12)
    assert np.abs(thesis.gravload(q) - cons.gravload(q)).max() > 1.0


def test_robot_is_frozen_and_replace_copies():
    r = fa.puma560()
    with pytest.raises(AttributeError):  # dataclasses.FrozenInstanceError
        r.a = np.zeros(6)
    with pytest.raises(ValueError):
        r.a[0] = 1.0
    r2 = r.replace(mass=np.ones(6))
    assert r.mass[0] == 4.43 and r2.mass[0] == 1.0


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(alpha=[], a=[], d=[]), "alpha"),
        (dict(alpha=[0, 0], a=[1.0], d=[0, 0]), r"a must have shape \(2,\)"),
        (dict(alpha=[0], a=[np.nan], d=[0]), "a must be finite"),
        (dict(alpha=[0], a=[1], d=[0], joint="X"), "joint"),
        (dict(alpha=[0], a=[1], d=[0], mass=[-1.0]), "mass"),
        (dict(alpha=[0], a=[1], d=[0], qlim=[[1.0, -1.0]]), "qlim"),
        (dict(alpha=[0], a=[1], d=[0], friction_model="rtb5"), "friction_model"),
    ],
)
def test_bad_robot_definitions(kw, match):
    with pytest.raises(ValueError, match=match):
        fa.dh_robot(**kw)


def test_fkine_shapes_and_errors():
    r = fa.puma560()
    assert r.fkine(np.zeros(6)).shape == (4, 4)
    assert r.fkine(np.zeros((3, 6))).shape == (3, 4, 4)
    assert r.fkine_all(np.zeros((3, 6))).shape == (3, 7, 4, 4)
    assert r.jacob0(np.zeros(6)).shape == (6, 6)
    with pytest.raises(ValueError, match=r"q must have shape \(6,\) or \(N, 6\)"):
        r.fkine(np.zeros(5))
    with pytest.raises(ValueError, match="q must be finite"):
        r.fkine([0, 0, np.nan, 0, 0, 0])


def test_jacobian_matches_finite_differences():
    r = fa.puma560()
    q = np.array([0.3, -0.5, 0.7, 0.2, -0.4, 0.9])
    J = r.jacob0(q)
    h = 1e-7
    for i, e in enumerate(np.eye(6)):
        dT = (r.fkine(q + h * e) - r.fkine(q - h * e)) / (2 * h)
        np.testing.assert_allclose(J[:3, i], dT[:3, 3], atol=1e-7)
        W = dT[:3, :3] @ r.fkine(q)[:3, :3].T
        np.testing.assert_allclose(J[3:, i], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-7)


def test_data_reader_checks_units_and_shape(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("link,a[mm]\n1,431.8\n")
    assert read_table(f, {"a": "m"})["a"][0] == pytest.approx(0.4318)
    f.write_text("link,a[kg]\n1,1\n")
    with pytest.raises(DataError, match="column 'a' is in kg, expected m"):
        read_table(f, {"a": "m"})
    f.write_text("link,a[m]\n1,1,2\n")
    with pytest.raises(DataError, match="line 2 has 3 cells"):
        read_table(f)
    f.write_text("link,a[m]\n1,abc\n")
    with pytest.raises(DataError, match="column 'a'"):
        read_table(f)
    f.write_text("link,a[furlong]\n1,1\n")
    with pytest.raises(DataError, match="unknown unit"):
        read_table(f)
    with pytest.raises(DataError, match="missing column .zz."):
        read_table(fa.io.data_path("puma560", "dh.csv"), {"d": "m", "zz": "m"})
    with pytest.raises(DataError, match="does not exist"):
        read_table(tmp_path / "none.csv")
    f.write_text("# comment\nlink,a[m],a[m]\n1,1,2\n")
    with pytest.raises(DataError, match="'a' appears twice"):
        read_table(f)
    f.write_text("# comment\n\nlink,a[m]\n1,1\n2\n")
    with pytest.raises(DataError, match="line 5 has 1 cells"):
        read_table(f)
    f.write_text("link,a\n1,x\n")
    with pytest.raises(DataError, match="'a' is without a unit, expected m"):
        read_table(f, {"a": "m"})
    y = tmp_path / "x.yaml"
    y.write_text("a: [1, 2\n")
    with pytest.raises(DataError, match="not valid YAML"):
        read_yaml(y)
    y.write_text("!!python/object/apply:os.system ['true']\n")
    with pytest.raises(DataError):
        read_yaml(y)
