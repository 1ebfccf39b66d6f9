"""fruitarm.thesis.report_rows: the reproduction report lists every reported number exactly once,
with a
status that follows from its deviation and tolerance."""

import math
from collections import Counter

import pytest

from fruitarm.io import data_path, read_table
from fruitarm.models.results import thesis_results
from fruitarm.thesis import ch5 as rp
from fruitarm.thesis import report_rows


@pytest.fixture(scope="module")
def rows():
    return report_rows.reproduction_rows()


def test_every_results_id_exactly_once(rows):
    ids = [r["id"] for r in rows if r["source"] == "data/thesis/results.csv"]
    assert ids == list(thesis_results())  # all of them, in file order, once each
    assert not set(report_rows.computed_values()) - set(thesis_results()), (
        "computations for unknown ids"
    )


def test_every_table_cell_exactly_once(rows):
    want = [f"T5-1.r{i}.{c}" for c in rp.T51_COLUMNS for i in range(1, 11)]
    want += [f"T5-2.r{i}.{c}" for c in rp.T52_COLUMNS for i in range(1, 8)]
    got = [r["id"] for r in rows if r["group"].startswith("Table")]
    assert sorted(got) == sorted(want) and len(got) == len(set(got)) == 124
    assert len({r["id"] for r in rows}) == len(rows)  # no id twice in the whole report


def test_rows_have_the_columns(rows):
    for r in rows:
        assert tuple(r) == report_rows.COLUMNS
        assert r["status"] in report_rows.STATUSES


def test_status_follows_deviation_and_tolerance(rows):
    documented = rp.documented_deviations()
    for r in rows:
        dev, tol, s = r["deviation"], r["tolerance"], r["status"]
        if s == "reproduced":
            assert abs(dev) <= tol, r["id"]
        elif s == "differs: explained":
            table, rest = r["id"][1:].split(".r")
            row, col = rest.split(".", 1)
            doc_tol, reason = documented[(table, int(row), col)]
            assert tol < abs(dev) <= doc_tol and reason in r["explanation"], r["id"]
        elif s == "input":
            assert tol == 0 and dev == 0, r["id"]  # the value the library uses is the printed one
        else:
            pytest.fail(f"{r['id']}: status {s}")


def test_counts(rows):
    c = report_rows.counts(rows)
    res = thesis_results()
    assert sum(c.values()) == len(rows) == len(res) + 6 + 124
    assert c["input"] == sum(v["tolerance"] == 0 for v in res.values())
    assert c["differs: explained"] == len(
        read_table(data_path("designer", "deviations.csv"))["row"]
    )
    assert c["differs: unexplained"] == c["not computed"] == 0
    assert c["reproduced"] == len(rows) - c["input"] - c["differs: explained"]
    by = report_rows.counts_by_group(rows)
    assert {g: sum(v.values()) for g, v in by.items()} == Counter(r["group"] for r in rows)


def test_a_cell_outside_tolerance_without_reason_is_unexplained():
    good = rp.compare_tables()[0]
    bad = good._replace(reproduced=good.thesis + 1.0, deviation=1.0, ok=False, default_ok=False)
    worse = good._replace(
        table="5-1",
        column="side_j3",
        unit="N*m",
        thesis=100.0,
        reproduced=120.0,
        deviation=20.0,
        relative=0.2,
        tolerance=3.0,
        ok=False,
        default_ok=False,
    )
    assert [r["status"] for r in report_rows.table_rows([bad, worse])] == [
        "differs: unexplained"
    ] * 2


def test_reach_pose_rows_use_the_printed_precision():
    rows = report_rows.reach_pose_rows()
    assert [r["tolerance"] for r in rows] == [5e-5] * 6
    assert all(r["status"] == "reproduced" for r in rows)
    assert all(not math.isnan(r["computed"]) for r in rows)


@pytest.mark.parametrize(
    "text, half", [("1.0694", 5e-5), ("600", 0.5), ("-0.0000", 5e-5), ("2.018", 5e-4)]
)
def test_half_unit(text, half):
    assert report_rows.half_unit(text) == pytest.approx(half, rel=1e-12)


def test_inferred_arm_sizes_say_so(rows):
    """Table 5-1's a and d cells come from inputs inferred from them: the report must say so."""
    sizes = [
        r for r in rows if r["group"] == "Table 5-1" and r["id"].rsplit(".", 1)[1] in ("a", "d")
    ]
    assert len(sizes) == 20
    for r in sizes:
        assert (report_rows.INFERRED in r["explanation"]) == (r["status"] == "reproduced"), r["id"]
