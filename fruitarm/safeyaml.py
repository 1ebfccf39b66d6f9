"""The hardened YAML reader: the safe loader only, within :data:`YAML_LIMITS` (size, aliases,
nodes and nesting, counted with aliases expanded), regular files only
(:func:`fruitarm.io.read_capped`); every problem is a one-line :class:`fruitarm.io.DataError`.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import yaml

from .io import DataError, read_capped
from .textsafe import shorten

__all__ = ["YAML_LIMITS", "YamlLimits", "parse_yaml", "read_yaml"]


class YamlLimits(NamedTuple):
    """What a YAML file may hold: ``max_bytes`` of text, ``max_aliases`` alias uses,
    ``max_nodes`` nodes and ``max_depth`` levels of nesting, both counted with every alias
    expanded (a 632-byte file of nested aliases can expand to billions of nodes)."""

    max_bytes: int
    max_aliases: int
    max_nodes: int
    max_depth: int


#: Limits of the YAML files :func:`read_yaml` reads (a fruits file is some 300 bytes, 30 nodes
#: and 3 levels deep): 1 MiB, 100 aliases, 10,000 nodes, 20 levels.
YAML_LIMITS = YamlLimits(max_bytes=2**20, max_aliases=100, max_nodes=10_000, max_depth=20)


class _LimitedLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that counts alias uses, nodes and nesting while composing, so a deep
    or huge document is refused as soon as it passes a limit (before any recursion limit)."""

    limits = YAML_LIMITS

    def __init__(self, stream):
        super().__init__(stream)
        self._aliases = self._nodes = self._depth = 0

    def compose_node(self, parent, index):
        lim = self.limits
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > lim.max_aliases:
                raise _TooBig(f"more than {lim.max_aliases} aliases, the limit")
            return super().compose_node(parent, index)
        self._nodes += 1
        if self._nodes > lim.max_nodes:
            raise _TooBig(f"more than {lim.max_nodes} values, the limit")
        self._depth += 1
        try:
            if self._depth > lim.max_depth:
                raise _TooBig(f"nested more than {lim.max_depth} levels deep, the limit")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


class _TooBig(Exception):
    """A YAML document beyond its :class:`YamlLimits`."""


def _events_within(text: str, lim: YamlLimits) -> None:
    """A first pass over the document's parse events (libyaml's fast parser where installed):
    refuse too many aliases, nodes or levels before the pure-Python loader composes anything."""
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    aliases = nodes = depth = 0
    for event in yaml.parse(text, Loader=loader):
        if isinstance(event, yaml.AliasEvent):
            aliases += 1
            if aliases > lim.max_aliases:
                raise _TooBig(f"more than {lim.max_aliases} aliases, the limit")
        elif isinstance(event, yaml.NodeEvent):
            nodes += 1
            if nodes > lim.max_nodes:
                raise _TooBig(f"more than {lim.max_nodes} values, the limit")
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth >= lim.max_depth:
                    raise _TooBig(f"nested more than {lim.max_depth} levels deep, the limit")
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


def _expanded(root, lim: YamlLimits) -> None:
    """Walk the composed node graph, each shared (aliased) node once, and check the document's
    size and depth with every alias expanded; an alias inside its own anchor is refused."""
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    busy: set[int] = set()

    def walk(node, level):
        key = id(node)
        if key in busy:
            raise _TooBig("an alias refers to the value that holds it")
        if key in size:
            if level + depth[key] - 1 > lim.max_depth:
                raise _TooBig(
                    f"nested more than {lim.max_depth} levels deep (aliases expanded), the limit"
                )
            return
        if level > lim.max_depth:
            raise _TooBig(
                f"nested more than {lim.max_depth} levels deep (aliases expanded), the limit"
            )
        if isinstance(node, yaml.MappingNode):
            kids = [n for pair in node.value for n in pair]
        elif isinstance(node, yaml.SequenceNode):
            kids = node.value
        else:
            kids = []
        busy.add(key)
        n, d = 1, 1
        for kid in kids:
            walk(kid, level + 1)
            n += size[id(kid)]
            d = max(d, depth[id(kid)] + 1)
            if n > lim.max_nodes:
                raise _TooBig(f"more than {lim.max_nodes} values (aliases expanded), the limit")
        busy.discard(key)
        size[key], depth[key] = n, d

    walk(root, 1)


def parse_yaml(text: str, limits: YamlLimits = YAML_LIMITS):
    """``(node, value)`` of a YAML document's text: the composed node (line numbers in its
    marks; ``None`` for an empty document) and the value ``yaml.safe_load`` gives, within
    ``limits`` (never the unsafe loader). Any problem raises :class:`DataError` in one line.

    >>> parse_yaml("a: [1, 2]")[1]
    {'a': [1, 2]}
    >>> parse_yaml("a: &x [1, 2]\\nb: [*x, *x, *x]", YAML_LIMITS._replace(max_nodes=8))
    Traceback (most recent call last):
    ...
    fruitarm.io.DataError: more than 8 values (aliases expanded), the limit
    """
    if len(text) > limits.max_bytes:
        raise DataError(f"{len(text)} characters, the limit is {limits.max_bytes} bytes")
    loader = None
    try:
        _events_within(text, limits)
        loader = type("Loader", (_LimitedLoader,), {"limits": limits})(text)
        node = loader.get_single_node()
        if node is None:
            return None, None
        _expanded(node, limits)
        return node, loader.construct_document(node)
    except _TooBig as exc:
        raise DataError(str(exc)) from None
    except yaml.YAMLError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        if "increasing flow level" in str(exc):  # libyaml's own nesting limit
            raise DataError(
                f"nested more than {limits.max_depth} levels deep, the limit"
            ) from None
        raise DataError(f"not valid YAML ({shorten(first, 160)})") from None
    except RecursionError:
        raise DataError("nested too deeply") from None
    except (ValueError, TypeError, OverflowError) as exc:  # e.g. a date 2024-13-45, a huge int
        raise DataError(f"a value cannot be read ({shorten(exc, 160)})") from None
    finally:
        if loader is not None:
            loader.dispose()


def read_yaml(path: str | Path, limits: YamlLimits = YAML_LIMITS) -> object:
    """Parse a YAML file with the safe loader, within ``limits`` (:data:`YAML_LIMITS`: size,
    aliases, nodes, nesting). A missing file, a directory, a device, a FIFO, a file too large,
    not UTF-8 or not valid YAML raises :class:`DataError`, one line naming the file."""
    raw = read_capped(path, limits.max_bytes)
    name = shorten(path, 200)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DataError(f"{name} is not UTF-8 text (byte {exc.start})") from None
    try:
        return parse_yaml(text, limits)[1]
    except DataError as exc:
        raise DataError(f"{name}: {exc}") from None
