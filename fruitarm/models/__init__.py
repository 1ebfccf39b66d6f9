"""Robot models built from the package's data (never from literals): the thesis's Puma 560 and
its consensus set, the listings' time vector and pause, and the designed arm's scaling rule."""

from ..lazy import lazy_constants
from .listings import thesis_pause, thesis_time  # noqa: F401
from .puma560 import PARAMS, QZERO, puma560, qready  # noqa: F401
from .results import thesis_ids, thesis_results, thesis_vector  # noqa: F401
from .scaling import INERTIA, LONG_AXIS, OFFSETS, scaled_parameters  # noqa: F401


__getattr__ = lazy_constants(__name__, QREADY=qready)  # read from data/ on first access
