"""The five fruit positions the Fruit Picking Arm Designer takes (thesis Ch. 5, Figures 5-4, 5-5).

Positions are ``(x, y, z)`` in metres in the **tree frame** of Figure 5-5: origin at the trunk on
the ground, ``x`` towards the robot base, ``z`` up (so ``y`` is to the right as seen from the
robot). The five fruits are the highest, the lowest, the left-most, the right-most and the
front-most (the one nearest the robot). :func:`fruit_set` checks a mapping of those names and
returns a :class:`FruitSet`; every problem raises :class:`FruitError` (a ``ValueError``) whose
message starts with the field, e.g. ``lowest fruit z=2.5 m is above the highest z=2.0 m``.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from itertools import islice
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..io import DataError, data_path
from ..safeyaml import parse_yaml, read_yaml
from ..textsafe import label, short, shorten

__all__ = [
    "bundled_trees",
    "FRUIT_NAMES",
    "fruit_set",
    "FruitError",
    "fruits_from_text",
    "FruitSet",
    "fruit_sets_valid",
    "load_fruits",
    "MAX_COORDINATE",
    "TEXT_KEYS",
]

#: The five fruits, in the thesis's order (Figure 5-5 numbers them 1 ... 5).
FRUIT_NAMES = ("highest", "lowest", "left", "right", "front")
#: Keys a fruit file may carry besides the five fruits (text only).
TEXT_KEYS = ("name", "source", "notes")
_AXES = "xyz"


class FruitError(ValueError):
    """Bad fruit input. ``field`` names the fruit (and axis) or the file at fault."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


class FruitSet(NamedTuple):
    """Five checked fruit positions, each a ``(3,)`` array (m, tree frame)."""

    highest: np.ndarray
    lowest: np.ndarray
    left: np.ndarray
    right: np.ndarray
    front: np.ndarray

    def array(self) -> np.ndarray:
        """The five positions as one ``(5, 3)`` array in :data:`FRUIT_NAMES` order."""
        return np.stack(self)

    def as_dict(self) -> dict[str, list[float]]:
        """``{name: [x, y, z]}`` of plain floats (for JSON and YAML)."""
        return {k: [float(v) for v in p] for k, p in zip(FRUIT_NAMES, self)}


def _number(value, field: str) -> float:
    if isinstance(value, bool) or value is None:
        raise FruitError(field, f"{field}: {short(value)} is not a number")
    if isinstance(value, numbers.Real):
        try:
            x = float(value)
        except OverflowError:  # an int beyond float range
            x = math.inf
    elif isinstance(value, str):
        try:
            x = float(value.strip())
        except ValueError:
            raise FruitError(field, f"{field}: {short(value)} is not a number") from None
    else:
        raise FruitError(field, f"{field}: {short(value)} is not a number")
    if not math.isfinite(x):
        raise FruitError(field, f"{field}: must be a finite number of metres, got {x}")
    return x


def _position(value, name: str) -> np.ndarray:
    if isinstance(value, Mapping):
        if len(value) != 3 or set(value) != set(_AXES):
            keys = sorted(label(k, 20) for k in islice(value, 20))
            more = f" and {len(value) - 20} more" if len(value) > 20 else ""
            raise FruitError(name, f"{name}: expected keys x, y, z, got {short(keys)}{more}")
        value = [value[k] for k in _AXES]
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise FruitError(name, f"{name}: expected 3 numbers (x, y, z) in m, got {short(value)}")
    if len(value) != 3:
        raise FruitError(name, f"{name}: expected 3 numbers (x, y, z) in m, got {len(value)}")
    return np.array([_number(v, f"{name}.{ax}") for v, ax in zip(value, _AXES)])


def _extreme(pos: dict[str, np.ndarray], name: str, axis: int, sign: int, what: str) -> None:
    """Check that fruit ``name`` is the extreme one along ``axis`` (sign +1: largest)."""
    mine = pos[name][axis]
    for other, p in pos.items():
        if sign * (p[axis] - mine) > 1e-12:
            ax = _AXES[axis]
            raise FruitError(
                name,
                f"{name} fruit {ax}={mine:g} m is not the {what}: the {other} "
                f"fruit has {ax}={p[axis]:g} m",
            )


#: Largest fruit coordinate (m) the designer accepts.
MAX_COORDINATE = 50.0


def fruit_set(fruits) -> FruitSet:
    """Check a mapping ``{name: (x, y, z)}`` of the five fruits and return a :class:`FruitSet`.

    Values may be sequences of 3 numbers (or numeric strings) or mappings with keys x, y, z; a
    :class:`FruitSet` is accepted as is. Rules (each broken rule raises :class:`FruitError`):

    - exactly the five names of :data:`FRUIT_NAMES` (plus the text keys name/source/notes);
    - finite numbers (m), each at most :data:`MAX_COORDINATE` in size (the chapter's scaling of
      the Puma's inertias "is only valid for limited link length"; a tree is not 50 m tall);
    - every fruit on the robot's side of the trunk, ``x >= 0`` (the sizing rule puts the base on
      +x in front of the front-most fruit: a fruit behind the tree frame's origin is out of its
      scope) and above the ground, ``z >= 0``;
    - the names mean what they say: ``highest`` has the largest z of the five, ``lowest`` the
      smallest, ``left`` the smallest y, ``right`` the largest y, ``front`` the largest x.

    >>> f = fruit_set({"highest": [0, 0, 3], "lowest": [0, 0, 0], "left": [0, -1.5, 1.5],
    ...                "right": [0, 1.5, 1.5], "front": [1, 0, 1.5]})
    >>> f.front.tolist()
    [1.0, 0.0, 1.5]
    >>> fruit_set({"highest": [0, 0, 2.0], "lowest": [0, 0, 2.5], "left": [0, -1, 2.2],
    ...            "right": [0, 1, 2.2], "front": [1, 0, 2.2]})
    Traceback (most recent call last):
    ...
    fruitarm.designer.fruits.FruitError: lowest fruit z=2.5 m is above the highest z=2 m
    """
    if isinstance(fruits, FruitSet):
        return fruits
    if not isinstance(fruits, Mapping):
        raise FruitError(
            "fruits",
            f"fruits: expected a mapping of {', '.join(FRUIT_NAMES)} to "
            f"(x, y, z), got {type(fruits).__name__}",
        )
    for key in fruits:
        if key not in FRUIT_NAMES and key not in TEXT_KEYS:
            raise FruitError(
                label(key), f"{label(key)}: unknown fruit (expected {', '.join(FRUIT_NAMES)})"
            )
    for name in FRUIT_NAMES:
        if name not in fruits:
            raise FruitError(name, f"{name}: fruit is missing (need {', '.join(FRUIT_NAMES)})")
    pos = {name: _position(fruits[name], name) for name in FRUIT_NAMES}
    for name, p in pos.items():
        for ax, v in zip("xyz", p):
            if abs(v) > MAX_COORDINATE:
                raise FruitError(
                    f"{name}.{ax}",
                    f"{name}.{ax}: {v:g} m is beyond the designer's "
                    f"range of +-{MAX_COORDINATE:g} m",
                )
        if p[0] < 0:
            raise FruitError(
                f"{name}.x",
                f"{name} fruit x={p[0]:g} m is behind the tree frame's "
                "origin: the designer needs x >= 0 (the robot's side)",
            )
        if p[2] < 0:
            raise FruitError(
                f"{name}.z", f"{name} fruit z={p[2]:g} m is below the ground (z >= 0)"
            )
    hi, lo = pos["highest"][2], pos["lowest"][2]
    if lo > hi:
        raise FruitError("lowest", f"lowest fruit z={lo:g} m is above the highest z={hi:g} m")
    if pos["left"][1] > pos["right"][1]:
        raise FruitError(
            "left",
            f"left fruit y={pos['left'][1]:g} m is to the right of the right "
            f"fruit y={pos['right'][1]:g} m",
        )
    _extreme(pos, "highest", 2, +1, "highest")
    _extreme(pos, "lowest", 2, -1, "lowest")
    _extreme(pos, "left", 1, -1, "left-most")
    _extreme(pos, "right", 1, +1, "right-most")
    _extreme(pos, "front", 0, +1, "front-most")
    return FruitSet(**pos)


def fruit_sets_valid(points) -> np.ndarray:
    """Which of T trees' five fruits :func:`fruit_set` accepts, at once: points (T, 5, 3) m in
    :data:`FRUIT_NAMES` order -> (T,) bool (the same rules and comparisons; call
    :func:`fruit_set` on a rejected tree for its error).

    >>> p = np.array([load_fruits("peach").array(), load_fruits("citrus").array()])
    >>> p[1, 4, 0] = -1.0  # citrus's front fruit behind the trunk
    >>> fruit_sets_valid(p).tolist()
    [True, False]
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 3 or p.shape[1:] != (5, 3):
        raise ValueError(f"points must have shape (T, 5, 3), got {p.shape}")
    with np.errstate(invalid="ignore"):
        ok = np.all(np.isfinite(p) & (np.abs(p) <= MAX_COORDINATE), axis=(1, 2))
        ok &= np.all((p[:, :, 0] >= 0) & (p[:, :, 2] >= 0), axis=1)
        ok &= p[:, 1, 2] <= p[:, 0, 2]  # lowest below highest
        ok &= p[:, 2, 1] <= p[:, 3, 1]  # left of right
        for j, axis, sign in ((0, 2, 1), (1, 2, -1), (2, 1, -1), (3, 1, 1), (4, 0, 1)):
            mine = p[:, j, axis][:, None]
            ok &= np.all(~(sign * (p[:, :, axis] - mine) > 1e-12), axis=1)  # as _extreme
    return ok


def bundled_trees() -> tuple[str, ...]:
    """Names of the fruit files shipped in ``data/trees/`` (``peach``, ``citrus``, ``hedge``)."""
    return tuple(sorted(p.stem for p in data_path("trees").glob("*.yaml")))


def load_fruits(path_or_name: str | Path) -> FruitSet:
    """Read a fruit file (YAML mapping of the five names to ``[x, y, z]``) and check it.

    ``path_or_name`` is a path, or the name of a bundled tree (see :func:`bundled_trees`).
    Problems with the file raise :class:`FruitError` with ``field = "--fruits"``, one line: it
    must be a regular file (not a directory, device or FIFO) within
    :data:`fruitarm.safeyaml.YAML_LIMITS` (at most 1 MiB, 100 aliases, 10,000 values and 20 levels
    of
    nesting with the aliases expanded).

    >>> load_fruits("peach").highest.tolist()
    [0.374, -0.104, 2.012]
    """
    path = Path(path_or_name)
    if not path.suffix and str(path_or_name) in bundled_trees():
        path = data_path("trees", f"{path_or_name}.yaml")
    try:
        doc = read_yaml(path)
    except DataError as exc:
        raise FruitError("--fruits", f"--fruits: {exc}") from None
    except OSError as exc:  # pragma: no cover - read_yaml wraps these
        raise FruitError(
            "--fruits", f"--fruits: cannot read {shorten(path, 200)}: {exc.strerror}"
        ) from None
    return _from_document(doc, "--fruits", f"--fruits: {shorten(path, 200)}")


def fruits_from_text(
    text: str, field: str = "upload", name: str = "the uploaded file"
) -> FruitSet:
    """:func:`load_fruits` for the text of a fruit file (an upload), within the same
    :data:`fruitarm.safeyaml.YAML_LIMITS`; problems raise :class:`FruitError` with ``field``.

    >>> text = data_path("trees", "citrus.yaml").read_text()
    >>> fruits_from_text(text).front.tolist() == load_fruits("citrus").front.tolist()
    True
    """
    try:
        doc = parse_yaml(text)[1]
    except DataError as exc:
        raise FruitError(field, f"{name}: {exc}") from None
    return _from_document(doc, field, name)


def _from_document(doc, field: str, name: str) -> FruitSet:
    if not isinstance(doc, Mapping):
        kind = "nothing" if doc is None else f"a {type(doc).__name__}"
        raise FruitError(
            field, f"{name} holds {kind}, not a mapping of {', '.join(FRUIT_NAMES)} to [x, y, z]"
        )
    return fruit_set(doc)
