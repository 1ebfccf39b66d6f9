"""Module constants read from the package's data on first access, not at import time.

``__getattr__ = lazy_constants(__name__, QREADY=qready)`` makes ``module.QREADY`` (and
``from module import QREADY``) call ``qready()`` when first used (PEP 562); the loaders are
cached functions, so every access returns the same read-only array.
"""

from __future__ import annotations

from collections.abc import Callable

__all__ = ["lazy_constants"]


def lazy_constants(module: str, **loaders: Callable[[], object]) -> Callable[[str], object]:
    """A module ``__getattr__`` that serves ``name`` as ``loaders[name]()``.

    >>> get = lazy_constants("demo", ANSWER=lambda: 42)
    >>> get("ANSWER")
    42
    >>> get("QUESTION")
    Traceback (most recent call last):
    ...
    AttributeError: module 'demo' has no attribute 'QUESTION'
    """

    def __getattr__(name: str):
        if name in loaders:
            return loaders[name]()
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return __getattr__
