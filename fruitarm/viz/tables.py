"""Tables for the book without pandas: a :class:`Table` shows as an HTML table with its caption
in Jupyter and the built book, and as aligned plain text elsewhere (which is also what nbval
compares). Builders render the thesis's tables from ``data/`` and compare our numbers with the
thesis's.

Cells are formatted once, when the table is built, so stored outputs are deterministic.
"""

from __future__ import annotations

import csv
import html
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = [
    "cog_table",
    "comparison_table",
    "dh_parameter_table",
    "fmt",
    "inertia_table",
    "mass_table",
    "matrix",
    "motor_table",
    "num",
    "Table",
    "text_vs_code_table",
]


@dataclass(frozen=True)
class Table:
    """A caption, a header row and body rows of strings."""

    caption: str
    header: tuple
    rows: tuple

    def __post_init__(self):
        width = len(self.header)
        for i, row in enumerate(self.rows):
            if len(row) != width:
                raise ValueError(f"row {i} has {len(row)} cells, the header has {width}")

    def _repr_html_(self) -> str:
        esc = html.escape
        head = "".join(f"<th>{esc(h)}</th>" for h in self.header)
        body = "".join(
            "<tr>" + "".join(f"<td>{esc(c)}</td>" for c in row) + "</tr>\n" for row in self.rows
        )
        return (
            f'<table class="fruitarm-table">\n<caption>{esc(self.caption)}</caption>\n'
            f"<thead><tr>{head}</tr></thead>\n<tbody>\n{body}</tbody>\n</table>"
        )

    def __repr__(self) -> str:
        cells = [self.header, *self.rows]
        widths = [max(len(r[j]) for r in cells) for j in range(len(self.header))]
        lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in cells]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return self.caption + "\n" + "\n".join(lines)


def write_csv(table: Table, path) -> Path:
    r"""Write ``table`` as CSV (its header, then its rows; the caption is the book's, not the
    file's) to ``path``, creating its folder; returns the path. The book offers a long table
    as such a download next to its summary (the reproduction report's every number).

    >>> import tempfile, os
    >>> t = Table("T.", ("a", "b"), (("1", "x, y"),))
    >>> p = write_csv(t, os.path.join(tempfile.mkdtemp(), "t.csv"))
    >>> p.read_text()
    'a,b\n1,"x, y"\n'
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(table.header)
        writer.writerows(table.rows)
    return path


def fmt(x, digits: int = 4) -> str:
    """A number rounded to ``digits`` decimals, with -0 shown as 0.

    >>> fmt(-0.00001), fmt(1.5707963, 6), fmt(float("nan"))
    ('0.0000', '1.570796', 'NaN')
    """
    x = float(x)
    if np.isnan(x):
        return "NaN"
    s = f"{x:.{digits}f}"
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def num(x) -> str:
    """A data value as the thesis prints it: shortest form (``0.0002``, ``3.83e-03``).

    >>> num(4.43), num(0.000216), num(0.0)
    ('4.43', '0.000216', '0')
    """
    return f"{float(x):.6g}"


# ----------------------------------------------------------------------------- data tables
def dh_parameter_table(dh: dict, caption: str = "Table 3-1. D-H parameters of Puma 560.") -> Table:
    """Table 3-1 from ``read_table(data/puma560/dh.csv)`` (alpha in rad to 6 decimals)."""
    rows = tuple(
        (
            f"Link {int(i)}",
            fmt(al, 6) if al else "0",
            num(a),
            num(d),
            f"Variable θ{int(i)}",
            "Revolute" if j.strip() == "R" else "Prismatic",
        )
        for i, al, a, d, j in zip(dh["link"], dh["alpha"], dh["a"], dh["d"], dh["joint"])
    )
    return Table(
        caption,
        (
            "Link No.",
            "Link Twist α (rad)",
            "Link Length a (m)",
            "Link Offset d (m)",
            "Joint Angle θ (rad)",
            "Joint Type",
        ),
        rows,
    )


def mass_table(links: dict, caption: str = "Table 4-1. Link mass of Puma 560.") -> Table:
    """Table 4-1 from ``read_table(data/puma560/links.csv)``."""
    return Table(
        caption,
        ("Link Index", "Mass (kg)"),
        tuple((str(int(i)), num(m)) for i, m in zip(links["link"], links["m"])),
    )


def cog_table(links: dict, caption: str = "Table 4-2. Center of gravity of Puma 560.") -> Table:
    """Table 4-2: centre of gravity of each link in its own frame (m)."""
    rows = tuple(
        (str(int(i)), f"{axis}{int(i)}", num(links[col][k]))
        for k, i in enumerate(links["link"])
        for axis, col in zip("XYZ", ("rx", "ry", "rz"))
    )
    return Table(caption, ("Link Frame", "Direction", "Coordinate Value (m)"), rows)


def inertia_table(links: dict, caption: str = "Table 4-3. Moments of inertia about COG.") -> Table:
    """Table 4-3: principal moments of inertia about the centre of gravity (kg m^2)."""
    rows = tuple(
        (str(int(i)), f"{col}{int(i)}", num(links[col][k]))
        for k, i in enumerate(links["link"])
        for col in ("Ixx", "Iyy", "Izz")
    )
    return Table(caption, ("Link Index", "Moments of Inertia", "Value (kg·m²)"), rows)


def motor_table(motors: dict, caption: str) -> Table:
    """Motor data from ``read_table(data/puma560/motors.csv)``: Jm, G, B, Tc+ and Tc-."""
    cols = ("Jm", "G", "B", "Tc_pos", "Tc_neg")
    rows = tuple(
        (str(int(i)), *(num(motors[c][k]) for c in cols)) for k, i in enumerate(motors["link"])
    )
    return Table(
        caption, ("Link", "Jm (kg·m²)", "G", "B (N·m·s/rad)", "Tc+ (N·m)", "Tc- (N·m)"), rows
    )


def text_vs_code_table(diff: dict, caption: str) -> Table:
    """The cells where the thesis's tables and its chapter-4 listing disagree."""
    rows = tuple(
        (str(link), col, text, code, table)
        for link, col, text, code, table in zip(
            diff["link"], diff["column"], diff["text"], diff["code"], diff["table"]
        )
    )
    return Table(
        caption, ("Link", "Column", "Table (text)", "Listing (code, used)", "Where"), rows
    )


# ----------------------------------------------------------------------------- comparisons
def comparison_table(caption: str, labels, ours, thesis, tolerance, digits: int = 4) -> Table:
    """Our numbers next to the thesis's: label, thesis, ours, |difference|, tolerance, agrees.

    "agrees" is ``|ours - thesis| <= tolerance`` (the tolerance of ``data/thesis/results.csv``:
    half a unit of the thesis's last printed digit). Values are shown with ``digits`` decimals.
    """
    ours, thesis, tol = (np.asarray(x, dtype=float).ravel() for x in (ours, thesis, tolerance))
    if not (len(labels) == ours.size == thesis.size == tol.size):
        raise ValueError(
            f"labels, ours, thesis and tolerance must have the same length, got "
            f"{len(labels)}, {ours.size}, {thesis.size}, {tol.size}"
        )
    diff = np.abs(ours - thesis)
    rows = tuple(
        (
            str(lab),
            fmt(th, digits),
            fmt(o, digits),
            fmt(d, digits + 2),
            f"{tl:g}",
            "yes" if d <= tl else "NO",
        )
        for lab, th, o, d, tl in zip(labels, thesis, ours, diff, tol)
    )
    return Table(caption, ("", "thesis", "fruitarm", "|difference|", "tolerance", "agrees"), rows)


def matrix(caption: str, row_labels, col_labels, values, digits: int = 4) -> Table:
    """A labelled numeric matrix, e.g. the eight IK solutions (rows) by joint (columns)."""
    v = np.asarray(values, dtype=float)
    if v.shape != (len(row_labels), len(col_labels)):
        raise ValueError(
            f"values must have shape ({len(row_labels)}, {len(col_labels)}), got {v.shape}"
        )
    rows = tuple((str(r), *(fmt(x, digits) for x in row)) for r, row in zip(row_labels, v))
    return Table(caption, ("", *map(str, col_labels)), rows)
