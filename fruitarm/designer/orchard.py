"""Orchard mode (thesis Ch. 5): one arm for the many trees of an orchard.

The thesis: "collect the five typical fruit positions from the trees in one orchard and then
enter their average coordinate values". :func:`design_orchard` gives, for the five fruits of each
of T trees (m, each in its own tree frame of Figure 5-5):

- **per tree**: the arm :func:`~fruitarm.designer.design_arm` designs for that tree alone;
- **average**: the thesis's design, ``design_arm`` of the mean of the trees' fruits (the mean
  keeps the names' meaning: the mean highest fruit is the highest of the means);
- **cover**: an arm that reaches every fruit of at least a share ``cover`` of the trees. It is
  ``design_arm`` of five *quantile fruits*: the orchard's ``q``-quantile of the highest fruits'
  z, of the right fruits' y and of the front fruits' x, and the ``(1 - q)``-quantile of the
  lowest fruits' z and the left fruits' y; ``q = 1`` is the envelope of all trees. The smallest
  ``q`` in ``[1/2, 1]`` whose arm reaches every fruit of ``cover`` of the trees (closed-form
  reach of every fruit) is found by bisection; if ``q = 1/2`` (the median tree) is more than
  enough, its link length is shrunk by bisection instead (``q`` reported as ``k/2`` for the
  scale ``k`` of ``a``; ``d`` follows the rule). If even the envelope misses too many trees
  (fruits off the sizing's guaranteed cylinder), its link length is grown in 5 % steps (``d``
  follows the rule's ``d = x_front + a/sqrt 2``).

Each design reports the trees and fruits it misses and its peak joint torques (N m) over the
fruits it reaches (:func:`~fruitarm.designer.coverage.coverage`).

Files: :mod:`.orchard_files` (:func:`read_orchard`, :func:`parse_orchard`, re-exported here).

>>> o = parse_orchard("tree,fruit,x,y,z\\n" + "".join(f"t1,{n},{x},{y},{z}\\n" for n, (x, y, z)
...                   in load_fruits("peach").as_dict().items()))
>>> r = design_orchard(o)
>>> round(r.average.a, 3), round(r.cover.a, 3), r.misses("average"), r.misses("cover")
(1.651, 0.973, [], [])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..jsonable import finite_or_none
from ..models import puma560, thesis_time
from ..textsafe import short
from .arm import qready3, scaled_arm, scaled_arms
from .cycle import peak_torques, peak_torques_batch
from .design import Design
from .fruits import FRUIT_NAMES, fruit_set, load_fruits  # noqa: F401 - doctest
from .orchard_files import (
    MAX_BYTES,
    MAX_TREES,
    YAML_BYTES,
    YAML_LIMITS,
    YAML_TREES,
    FieldTooLong,
    Orchard,
    OrchardError,
    parse_orchard,
    read_orchard,
)
from .reach import reach_angles
from .sizing import RULES, Sizing, base_distance, size_arm, size_arms

__all__ = [
    "design_orchard",
    "Evaluation",
    "FieldTooLong",
    "MAX_BYTES",
    "MAX_TREES",
    "Orchard",
    "OrchardDesign",
    "OrchardError",
    "parse_orchard",
    "read_orchard",
    "YAML_BYTES",
    "YAML_LIMITS",
    "YAML_TREES",
]


@dataclass(frozen=True, eq=False)
class Evaluation:
    """One design over all trees: ``reached`` (T, 5) bool (within the joint limits), ``peak``
    (T, 5, 3) N m (NaN where not reached)."""

    design: Design
    reached: np.ndarray
    peak: np.ndarray

    @property
    def a(self) -> float:
        return self.design.a

    @property
    def trees_reached(self) -> np.ndarray:
        """(T,) bool: every fruit of the tree reached."""
        return np.asarray(self.reached.all(axis=1))

    def peak_torque(self) -> np.ndarray:
        """Largest peak torque of each joint over the reached fruits (3,) N m."""
        if not self.reached.any():
            return np.full(3, np.nan)
        return np.nanmax(self.peak.reshape(-1, 3), axis=0)


#: Fruits handled at once (reach, pick cycles): the working memory is bounded by this, not by
#: the orchard's size (one pick-cycle batch of 1,024 fruits is ~40 MB).
CHUNK = 1024


def _evaluate(design: Design, pts: np.ndarray, chunk: int = CHUNK) -> Evaluation:
    """Reach (closed form, 16 chunks at once) and peak torques (one batch RNE per chunk) of
    every fruit."""
    P = pts.reshape(-1, 3)
    reached = np.zeros(len(P), dtype=bool)
    peak = np.full((len(P), 3), np.nan)
    for s in range(0, len(P), 16 * chunk):
        r = reach_angles(design.robot, P[s : s + 16 * chunk])
        reached[s : s + 16 * chunk] = r.within_limits
        k = np.flatnonzero(r.within_limits)
        for c in range(0, k.size, chunk):
            kc = k[c : c + chunk]
            peak[s + kc] = peak_torques(design.robot, r.q[kc], design.t, design.qready)
    return Evaluation(design, reached.reshape(-1, 5), peak.reshape(-1, 5, 3))


def _quantile_fruits(pts: np.ndarray, q: float) -> dict:
    """Five fruits whose sizing statistics are the orchard's ``q``-quantiles (q = 1: envelope).

    highest z and right y at ``q``, lowest z and left y at ``1 - q``, front x at ``q``; for
    ``q >= 1/2`` the names keep their meaning (each tree's highest is above its lowest, so the
    median highest is above the median lowest)."""
    zh, zl = np.quantile(pts[:, 0, 2], q), np.quantile(pts[:, 1, 2], 1.0 - q)
    yl, yr = np.quantile(pts[:, 2, 1], 1.0 - q), np.quantile(pts[:, 3, 1], q)
    xf = np.quantile(pts[:, 4, 0], q)
    ym, zm = (yl + yr) / 2, (zh + zl) / 2
    return {
        "highest": [0.0, ym, zh],
        "lowest": [0.0, ym, zl],
        "left": [0.0, yl, zm],
        "right": [0.0, yr, zm],
        "front": [xf, ym, zm],
    }


def _design(fruits, rule: str, puma) -> Design:
    """``design_arm(fruits, rule=rule)`` with the Puma read once (``puma``), not on every call."""
    s = size_arm(fruits, rule=rule)
    return Design(fruit_set(fruits), s, scaled_arm(s.a, s.b, s.d, puma=puma))


def _covers(robot, pts, need: float, chunk: int = 16 * CHUNK) -> bool:
    """Whether ``robot`` reaches every fruit of a share ``>= need`` of the trees (T, 5, 3)
    (closed form), trees in chunks; it stops once the chunks so far decide it (the share of the
    trees reached so far is enough, or the share not yet missed is too small)."""
    T, step = len(pts), max(1, chunk // 5)
    full = missed = 0
    for s in range(0, T, step):
        ok = reach_angles(robot, pts[s : s + step].reshape(-1, 3)).within_limits
        n = int(ok.reshape(-1, 5).all(1).sum())
        full, missed = full + n, missed + (min(T, s + step) - s - n)
        if full / T >= need:
            return True
        if (T - missed) / T < need:
            return False
    return full / T >= need


def _cover_design(pts: np.ndarray, cover: float, rule: str, puma) -> tuple[Design, float]:
    """The cover design and its quantile (see the module doc); > 1: grown past the envelope."""
    need = cover - 1e-12
    top = _design(_quantile_fruits(pts, 1.0), rule, puma)
    if not _covers(top.robot, pts, need):  # the envelope of all trees misses too many
        s0, xf = top.sizing, float(np.max(pts[:, 4, 0]))
        for k in range(1, 41):
            a = s0.a * 1.05**k
            s = Sizing(a, s0.b, base_distance(xf, a), s0.half_height, s0.half_width, "cover")
            top = Design(top.fruits, s, scaled_arm(a, s.b, s.d, puma=puma))
            if _covers(top.robot, pts, need):
                break
        return top, 1.0 + 0.05 * k
    lo, hi, best = 0.5, 1.0, (top, 1.0)
    low = _design(_quantile_fruits(pts, lo), rule, puma)
    if _covers(low.robot, pts, need):  # the median arm is enough: shrink it
        s0, xf = low.sizing, float(np.quantile(pts[:, 4, 0], lo))
        s_lo, s_hi, best = 0.0, 1.0, (low, lo)
        for _ in range(20):  # bisection on the scale k of a (s_lo < k <= s_hi), to 1e-6
            scale = (s_lo + s_hi) / 2
            a = s0.a * scale
            s = Sizing(a, s0.b, base_distance(xf, a), s0.half_height, s0.half_width, "cover")
            d = Design(low.fruits, s, scaled_arm(a, s.b, s.d, puma=puma))
            if _covers(d.robot, pts, need):
                s_hi, best = scale, (d, lo * scale)  # quantile k/2: lo is 1/2, the median
            else:
                s_lo = scale
        return best
    for _ in range(20):  # bisection on the quantile, to 1e-6
        mid = (lo + hi) / 2
        d = _design(_quantile_fruits(pts, mid), rule, puma)
        if _covers(d.robot, pts, need):
            hi, best = mid, (d, mid)
        else:
            lo = mid
    return best


def _missed(names, miss: np.ndarray) -> list[tuple[str, list[str]]]:
    """``[(tree, [fruit, ...])]`` of the trees with a fruit ``miss`` (T, 5) marks."""
    rows = np.flatnonzero(miss.any(axis=1))
    return [
        (names[i], [f for f, m in zip(FRUIT_NAMES, row) if m])
        for i, row in zip(rows.tolist(), miss[rows].tolist())
    ]


@dataclass(frozen=True, eq=False)
class OrchardDesign:
    """Result of :func:`design_orchard`: ``orchard``, per-tree ``a, b, d`` (T,) m, ``own_misses``
    (T, 5) bool and ``own_peak`` (T, 3) N m of each tree's own design; the ``average`` and
    ``cover`` :class:`Evaluation`; ``cover_share`` asked and ``cover_quantile`` used."""

    orchard: Orchard
    a: np.ndarray
    b: np.ndarray
    d: np.ndarray
    own_misses: np.ndarray
    own_peak: np.ndarray
    average: Evaluation
    cover: Evaluation
    cover_share: float
    cover_quantile: float

    def misses(self, which: str) -> list[tuple[str, list[str]]]:
        """``[(tree, [fruit, ...])]`` the ``"average"`` or ``"cover"`` design misses."""
        ev = getattr(self, which)
        return _missed(self.orchard.names, ~ev.reached)

    def to_dict(self) -> dict:
        """JSON-ready: per-tree designs and the two orchard designs with what they miss."""

        def num(v):
            return finite_or_none(np.ravel(v), 4)

        def ev(name):
            e = getattr(self, name)
            return {
                "a": e.design.a,
                "b": e.design.b,
                "d": e.design.d,
                "rule": e.design.sizing.rule,
                "trees_reached": int(e.trees_reached.sum()),
                "share": float(e.trees_reached.mean()),
                "peak_torque": num(e.peak_torque()),
                "misses": [{"tree": t, "fruits": f} for t, f in self.misses(name)],
            }

        per = [  # plain lists first: one conversion per array, not one per tree and value
            {
                "tree": n,
                "line": ln,
                "a": a,
                "b": b,
                "d": d,
                "misses": [f for f, m in zip(FRUIT_NAMES, miss) if m],
                "peak_torque": p,
            }
            for n, ln, a, b, d, miss, p in zip(
                self.orchard.names,
                self.orchard.lines,
                self.a.tolist(),
                self.b.tolist(),
                self.d.tolist(),
                self.own_misses.tolist(),
                finite_or_none(self.own_peak, 4),
            )
        ]
        return {
            "trees": len(self.orchard.names),
            "per_tree": per,
            "average": ev("average"),
            "cover": ev("cover") | {"cover": self.cover_share, "quantile": self.cover_quantile},
        }

    def summary(self, max_rows: int = 20) -> str:
        """A readable report (what ``python -m fruitarm design --orchard`` prints)."""
        n = len(self.orchard.names)
        out = [
            f"Orchard of {n} {'tree' if n == 1 else 'trees'}",
            f"  per-tree designs: a = {self.a.min():.3f} ... "
            f"{self.a.max():.3f} m, b = {self.b.min():.3f} ... {self.b.max():.3f} m, "
            f"d = {self.d.min():.3f} ... {self.d.max():.3f} m",
        ]
        bad = _missed(self.orchard.names, self.own_misses)
        out.append(f"  trees whose own design misses a fruit: {len(bad)}")
        for title, key in (
            ("average (thesis)", "average"),
            (f"cover {self.cover_share:g}", "cover"),
        ):
            e = getattr(self, key)
            tq = " ".join(f"{v:.1f}" for v in e.peak_torque())
            miss = self.misses(key)
            out.append(
                f"  {title:<17} a = {e.a:.3f} m, b = {e.design.b:.3f} m, d = "
                f"{e.design.d:.3f} m; reaches all fruits of "
                f"{int(e.trees_reached.sum())}/{n} trees; peak torques {tq} N m"
            )
            for t, f in miss[:max_rows]:
                out.append(f"      misses tree {t}: {', '.join(f)}")
            if len(miss) > max_rows:
                out.append(f"      ... and {len(miss) - max_rows} more trees")
        return "\n".join(out)


def _sizes(orchard: Orchard, rule: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each tree's ``a, b, d`` (T,) m: :func:`size_arm` of every tree at once (:func:`size_arms`,
    the same to the last bit); a tree it cannot size is an error naming the tree's line."""
    try:
        s = size_arms(orchard.points, rule)
    except ValueError:
        for name, line, p in zip(orchard.names, orchard.lines, orchard.points):
            try:
                size_arm(dict(zip(FRUIT_NAMES, p)), rule=rule)
            except ValueError as exc:
                raise OrchardError(f"line {line}: tree {short(name, 80)}: {exc}") from None
        raise
    return s.a, s.b, s.d


def _own_designs(pts, a, b, d, puma, chunk: int = 4 * CHUNK) -> tuple[np.ndarray, np.ndarray]:
    """Every tree's own arm over its own fruits: misses (T, 5) bool and peak torques (T, 3) N m
    (NaN: no fruit reached), trees in chunks of ``chunk`` fruits (bounded memory).

    Reach is scale-free: tree i's arm at p is the unit arm at ``(p - base_i) / a_i``. The pick
    cycles of all the trees' reached fruits are one batch over robots (:func:`scaled_arms`,
    :func:`peak_torques_batch`): every tree's arm differs only in its lengths and inertias."""
    T = len(pts)
    unit = scaled_arm(1.0, puma=puma)
    t, ready = thesis_time(), qready3()  # once, not read again for every tree
    miss, peak = np.zeros((T, 5), dtype=bool), np.full((T, 3), np.nan)
    step = max(1, chunk // 5)
    for s in range(0, T, step):
        c = slice(s, min(T, s + step))
        base = np.stack([d[c], np.zeros(len(d[c])), b[c]], axis=1)[:, None, :]
        r = reach_angles(unit, ((pts[c] - base) / a[c, None, None]).reshape(-1, 3))
        ok = r.within_limits
        miss[c] = ~ok.reshape(-1, 5)
        if not ok.any():
            continue
        k = np.flatnonzero(ok)
        arms = scaled_arms(a[c], puma=puma)
        arms = arms.take(k // 5)  # fruit k is picked by its tree's arm
        fruit = np.full((len(ok), 3), np.nan)
        fruit[k] = peak_torques_batch(arms, r.q[k], t, ready)
        peak[c] = np.fmax.reduce(fruit.reshape(-1, 5, 3), axis=1)  # NaN: none reached
    return miss, peak


def design_orchard(orchard: Orchard, cover: float = 0.9, rule: str = "thesis") -> OrchardDesign:
    """Per-tree, average and cover designs of an :class:`Orchard` (see the module doc).

    cover: share of the trees (0 < cover <= 1) whose every fruit the cover design reaches.
    """
    try:
        cover = float(cover)
    except (TypeError, ValueError):
        raise OrchardError(f"{short(cover, 40)} is not a number", "cover") from None
    if not (0.0 < cover <= 1.0):
        raise OrchardError(f"must be a share of the trees in (0, 1], got {cover:g}", "cover")
    if rule not in RULES:
        raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
    pts = orchard.points
    puma = puma560("thesis")
    a, b, d = _sizes(orchard, rule)
    miss, peak = _own_designs(pts, a, b, d, puma)
    mean = _design(dict(zip(FRUIT_NAMES, pts.mean(axis=0))), rule, puma)
    cov_design, quantile = _cover_design(pts, cover, rule, puma)
    return OrchardDesign(
        orchard,
        a,
        b,
        d,
        miss,
        peak,
        _evaluate(mean, pts),
        _evaluate(cov_design, pts),
        cover,
        quantile,
    )
