"""The numbers the thesis reports, with the tolerance of their printed precision
(``data/thesis/results.csv``, read through :mod:`fruitarm.models.results`)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..io import DataError
from ..models.results import thesis_ids, thesis_results

__all__ = ["Reported", "reported"]


class Reported(NamedTuple):
    """Numbers the thesis reports: ids, values, tolerances (half a unit of the last printed
    digit) and units, from ``data/thesis/results.csv``."""

    ids: tuple
    value: np.ndarray
    tolerance: np.ndarray
    unit: tuple


def reported(prefix: str) -> Reported:
    """The thesis's values ``prefix.*`` with their tolerances.

    >>> reported("ch3.fk.p").value
    array([0.5, 0.6, 0.3])
    """
    res = thesis_results()
    try:
        ids = thesis_ids(prefix)
    except DataError:
        raise ValueError(f"prefix {prefix!r} matches no id in data/thesis/results.csv") from None
    return Reported(
        ids,
        np.array([res[k]["value"] for k in ids]),
        np.array([res[k]["tolerance"] for k in ids]),
        tuple(res[k]["unit"] for k in ids),
    )
