"""Bounded text for error messages: user values and messages echoed in one short line.

Every error that echoes something the user gave (a value read from a file, a key, a path, a
parser's message) goes through :func:`short` (a value, ``repr``-like) or :func:`shorten` (a
text), so a 100 MB string, a 200,000-key mapping or a structure of aliases expanding to billions
of elements is echoed in at most a few hundred characters, in time and memory that do not grow
with the value.

>>> short("a" * 1000, 30)
"'aaaaaaaaaaaa...aaaaaaaaaaaaa'"
>>> short({i: [i] * 100 for i in range(10 ** 5)})
'{0: [0, 0, 0, 0, 0, 0, ...], 1: [1, 1, 1, 1, 1, 1, ...], 2: [2, 2, 2, 2, 2, 2, ...], ...}'
>>> shorten("line one\\nline two" + "x" * 500, 40)
'line one line two ... xxxxxxxxxxxxxxxxxx'
"""

from __future__ import annotations

import reprlib

__all__ = ["label", "LINE_CHARS", "short", "shorten", "VALUE_CHARS"]

#: Longest echo of one value (characters).
VALUE_CHARS = 200
#: Longest error line the command line prints (characters).
LINE_CHARS = 400


class _Repr(reprlib.Repr):
    """``reprlib`` with the few types it would otherwise ``repr`` in full made bounded."""

    def __init__(self, limit: int):
        super().__init__()
        self.maxlevel, self.maxdict, self.maxlist, self.maxtuple = 3, 3, 6, 6
        self.maxset = self.maxfrozenset = self.maxdeque = self.maxarray = 6
        self.maxstring = self.maxother = self.maxlong = max(limit, 12)

    def repr_int(self, x, level):
        if x.bit_length() > 3 * self.maxlong:  # repr of a huge int is slow, or refused
            return f"<int of {x.bit_length()} bits>"
        return super().repr_int(x, level)

    def repr_bytes(self, x, level):
        s = repr(x[: self.maxstring])
        return s if len(x) <= self.maxstring else s[:-1] + "...'"

    repr_bytearray = repr_bytes

    def repr_instance(self, x, level):
        try:
            s = repr(x)
        except Exception:  # a repr that fails: name the type
            return f"<{type(x).__name__}>"
        return s if len(s) <= self.maxother else s[: self.maxother - 3] + "..."


def _cut(text: str, limit: int) -> str:
    """``text`` in at most ``limit`` characters: head `` ... `` tail when too long."""
    if len(text) <= limit:
        return text
    head = max((limit - 5) // 2, 1)
    return text[:head] + " ... " + text[len(text) - max(limit - 5 - head, 0) :]


def short(value, limit: int = VALUE_CHARS) -> str:
    """A ``repr`` of ``value`` in at most ``limit`` characters, on one line.

    Nested containers show their first few items and levels (``reprlib``); the cost does not
    grow with the size of ``value``. Never raises.
    """
    try:
        s = _Repr(limit).repr(value)
    except Exception:  # pragma: no cover - defensive
        s = f"<{type(value).__name__}>"
    return shorten(s, limit)


def label(key, limit: int = 60) -> str:
    """A mapping key as text: a string as it is (shortened), anything else as :func:`short`."""
    return shorten(key, limit) if isinstance(key, str) else short(key, limit)


def shorten(text: object, limit: int = LINE_CHARS) -> str:
    """``str(text)`` on one line (line breaks and other control characters become spaces) and in at
    most ``limit`` characters (the middle cut out)."""
    text = _cut(str(text), limit + 64)  # bound the work before cleaning
    text = "".join(c if c.isprintable() else " " for c in text)
    return _cut(text, limit)
