"""Robot models built from the package's data (never from literals): the thesis's Puma 560 and
its consensus set, the listings' time vector and pause, and the designed arm's scaling rule."""
from .listings import thesis_pause, thesis_time  # noqa: F401
from .puma560 import PARAMS, QZERO, puma560, qready  # noqa: F401
from .scaling import INERTIA, LONG_AXIS, OFFSETS, scaled_parameters  # noqa: F401


def __getattr__(name: str):
    if name == "QREADY":            # a lazy constant: read from data/ on first access
        return qready()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
