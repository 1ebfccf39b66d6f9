"""Robot models built from the package's data (never from literals): the thesis's Puma 560 and
its consensus set, the listings' time vector and pause, and the designed arm's scaling rule."""

from ..lazy import lazy_constants as _lazy_constants
from .listings import thesis_pause, thesis_time
from .puma import PARAMS, QZERO, puma560, qready
from .results import thesis_ids, thesis_results, thesis_vector
from .scaling import INERTIA, LONG_AXIS, OFFSETS, scaled_parameters

__all__ = [
    "INERTIA",
    "LONG_AXIS",
    "OFFSETS",
    "PARAMS",
    "puma560",
    "QREADY",
    "qready",
    "QZERO",
    "scaled_parameters",
    "thesis_ids",
    "thesis_pause",
    "thesis_results",
    "thesis_time",
    "thesis_vector",
]


__getattr__ = _lazy_constants(__name__, QREADY=qready)  # read from data/ on first access
