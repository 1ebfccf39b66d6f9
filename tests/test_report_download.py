"""The reproduction report keeps a short summary on its page and offers its full table of every
number as a CSV download (book/_extra/downloads/, copied to the built book's root): the committed
file is the table the library computes, and the page links it."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from fruitarm.thesis import report_rows
from fruitarm.viz import tables_report

ROOT = Path(__file__).resolve().parent.parent
CSV = ROOT / "book" / "_extra" / "downloads" / "reproduction_report.csv"
DIFFERENCES = CSV.with_name("reproduction_differences.csv")
REPORT = ROOT / "book" / "reproduction_report.ipynb"


def test_the_download_is_every_number_with_its_note():
    table = tables_report.reproduction_table(report_rows.reproduction_rows(), "x", notes=True)
    with open(CSV, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == table.header and "explanation" in rows[0]
    assert [tuple(r) for r in rows[1:]] == list(table.rows)
    assert len(rows) - 1 == len(report_rows.reproduction_rows()) > 150


def test_the_rows_that_differ_are_a_download_too():
    rows = report_rows.reproduction_rows()
    table = tables_report.differences_table(rows, "x")
    with open(DIFFERENCES, newline="", encoding="utf-8") as fh:
        got = [tuple(r) for r in csv.reader(fh)]
    assert got == [table.header, *table.rows]
    assert len(got) - 1 == report_rows.counts(rows)["differs: explained"] > 0


def test_the_report_links_the_download_and_shows_no_long_table():
    nb = json.loads(REPORT.read_text())
    md = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    assert 'href="../downloads/reproduction_report.csv"' in md
    assert 'href="../downloads/reproduction_differences.csv"' in md
    longest = 0
    for c in nb["cells"]:
        for o in c.get("outputs", []):
            longest = max(longest, "".join(o.get("data", {}).get("text/html", "")).count("<tr>"))
    assert longest < 40, f"a table of {longest} rows on the report's page"
