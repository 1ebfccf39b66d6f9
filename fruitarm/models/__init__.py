"""Robot models built from ``data/`` (never from literals)."""
from .puma560 import puma560, QREADY, QZERO  # noqa: F401
