"""Straight-line torque code from the link-frame Newton-Euler recursion (thesis eqs. 2-12 ...
2-31).

:func:`tau_statements` walks the recursion of :func:`~.recursion.link_frame` once, at generation
time, on a small tape instead of on numbers: every value is ``k * x``, a float ``k`` times a
named temporary ``x`` (or a plain constant), so that

- products and sums with the constant zeros and ones of the D-H table vanish, and the
  multiplications by constants (masses, lengths, inertias, ``cos(alpha)``) are carried as the
  factor ``k`` and cost nothing until two terms of different factors are added;
- every operation is looked up in a cache before it is recorded (common sub-expressions are
  shared, commutative operands sorted), and only what the torques need is kept.

The last link's rotation is dropped when the link is symmetric about its joint axis (no twist,
no length, centre of mass on the axis, ``Ixx = Iyy``, no products of inertia): the torques do not
depend on that joint's angle then (cross products are equivariant under the rotation), so its
sine and cosine are never computed. The statements are ``(target, op, a, b)`` with ``op`` one of
``+ - *`` or ``=`` (copy); :func:`print_lines` prints them with in-place operators where the
first operand is a dead temporary of our own, and ``del`` after each temporary's last use.
"""

from __future__ import annotations

from .recursion import Link, link_frame
from .table import exact_trig

__all__ = ["op_count", "print_lines", "symmetric_last", "Tape", "tau_statements"]

_ZERO = (0.0, None)


class Tape:
    """Recorder of ``+ - *`` on values ``(k, name)`` (``name`` None: the constant ``k``)."""

    def __init__(self):
        self.stmts, self.cache, self._n = [], {}, 0

    def _node(self, op, a, b):
        if op in "+*" and (not isinstance(b, str) or (isinstance(a, str) and b < a)):
            a, b = (a, b) if not isinstance(b, str) else (b, a)
        key = (op, a, b)
        if key not in self.cache:
            name = f"t{self._n}"
            self._n += 1
            self.stmts.append((name, op, a, b))
            self.cache[key] = name
        return self.cache[key]

    def mul(self, x, y):
        (kx, nx), (ky, ny) = x, y
        if kx == 0.0 or ky == 0.0:
            return _ZERO
        if nx is None or ny is None:
            return (kx * ky, nx if ny is None else ny)
        return (kx * ky, self._node("*", nx, ny))

    def add(self, x, y):
        (kx, nx), (ky, ny) = x, y
        if kx == 0.0:
            return y
        if ky == 0.0:
            return x
        if nx is None and ny is None:
            return (kx + ky, None)
        if nx is None or ny is None:  # k x + c = k (x + c/k)
            (k, n), c = (x, ky) if ny is None else (y, kx)
            return (k, self._node("+", n, c / k))
        if abs(ky) == 1.0 and abs(kx) != 1.0:  # keep the factor of the unit term
            x, y, (kx, nx), (ky, ny) = y, x, y, x
        r = ky / kx
        if r == 1.0:
            return (kx, self._node("+", nx, ny))
        if r == -1.0:
            return (kx, self._node("-", nx, ny))
        return (kx, self._node("+", nx, self._node("*", ny, r)))

    def sum(self, *terms):
        """Terms of equal factor (up to sign) are added first, then the groups."""
        merged = {}
        for k, n in terms:  # k1 x + k2 x = (k1 + k2) x
            merged[n] = merged.get(n, 0.0) + k
        terms = [(k, n) for n, k in merged.items() if k != 0.0]
        groups = {}
        for t in terms:
            groups.setdefault(abs(t[0]) if t[1] is not None else None, []).append(t)
        out = _ZERO
        for key in sorted(groups, key=lambda g: (g is None, -len(groups[g]))):
            part = _ZERO
            for t in groups[key]:
                part = self.add(part, t)
            out = self.add(out, part)
        return out

    def neg(self, x):
        return (-x[0], x[1])

    def sub(self, x, y):
        return self.add(x, self.neg(y))

    def value(self, x, target):
        """Record ``target = x`` (materialising the factor) and return the statement index."""
        k, n = x
        if n is None:
            self.stmts.append((target, "=", k, None))
        elif k == 1.0:
            self.stmts.append((target, "=", n, None))
        elif k == -1.0:
            self.stmts.append((target, "-", 0.0, n))
        else:
            self.stmts.append((target, "*", n, k))


class _TapeArith:
    """The arithmetic of :mod:`.recursion` on tape values (``tidy`` does nothing)."""

    def __init__(self, tape: Tape):
        self.zero = _ZERO
        self.add, self.sub, self.mul, self.sum = tape.add, tape.sub, tape.mul, tape.sum

    @staticmethod
    def tidy(x):
        return x


def _c(x):
    return (float(x), None)


def symmetric_last(t) -> bool:
    """Whether the last link is revolute and symmetric about its joint axis (see module doc)."""
    j = t.n - 1
    I = [[float(x) for x in row] for row in t.link_inertia[j]]
    return (
        not t.prismatic[j]
        and exact_trig(t.alpha[j]) == (1, 0)
        and float(t.a[j]) == 0.0
        and float(t.com[j][0]) == 0.0
        and float(t.com[j][1]) == 0.0
        and I[0][0] == I[1][1]
        and I[0][1] == I[0][2] == I[1][2] == I[1][0] == I[2][0] == I[2][1] == 0.0
    )


def _links(tp: Tape, t) -> list[Link]:
    """The table's links on the tape: ``c{j+1}, s{j+1}`` the inputs cos, sin ``q_j``, the
    offset folded in; constants as ``(k, None)``."""
    skip = t.n - 1 if symmetric_last(t) else None
    out = []
    for j in range(t.n):
        co, so = (_c(x) for x in exact_trig(t.offset[j]))
        c, s = ((1.0, None), _ZERO) if j == skip else ((1.0, f"c{j + 1}"), (1.0, f"s{j + 1}"))
        ca, sa = (_c(x) for x in exact_trig(t.alpha[j]))
        d = _c(t.d[j])
        out.append(
            Link(
                tp.sub(tp.mul(c, co), tp.mul(s, so)),
                tp.add(tp.mul(s, co), tp.mul(c, so)),
                ca,
                sa,
                [_c(t.a[j]), tp.mul(d, sa), tp.mul(d, ca)],
                [_c(x) for x in t.com[j]],
                [[_c(x) for x in row] for row in t.link_inertia[j]],
                _c(t.mass[j]),
                False,
                _c(t.armature[j]),
            )
        )
    return out


def tau_statements(table):
    """``(statements, joints)``: the straight-line torques ``tau0 ... tau{n-1}`` (plus the table's
    armature ``* qdd``) of a numeric revolute table, recorded from the link-frame recursion of
    :func:`~.recursion.link_frame` (inputs ``s{j+1}, c{j+1}`` = sin, cos of ``q_j`` for ``j`` in
    ``joints``, ``u{j}, w{j}`` = ``qd_j, qdd_j``; 0-based ``j``), gravity as the base
    acceleration ``-g``."""
    t, tp = table, Tape()
    if any(t.prismatic):
        raise ValueError("tau_statements needs a revolute-only table")
    n = t.n
    qd, qdd = [(1.0, f"u{j}") for j in range(n)], [(1.0, f"w{j}") for j in range(n)]
    tau = link_frame(_TapeArith(tp), _links(tp, t), qd, qdd, [_c(-g) for g in t.gravity])
    for j in range(n):
        tp.value(tau[j], f"tau{j}")
    stmts = _live(tp.stmts, {f"tau{j}" for j in range(n)})
    used = {x for st in stmts for x in st[2:] if isinstance(x, str)}
    joints = [j for j in range(n) if f"s{j + 1}" in used or f"c{j + 1}" in used]
    return stmts, joints


def _live(stmts, outputs):
    """The statements the outputs need, in order."""
    need, out = set(outputs), []
    for st in reversed(stmts):
        if st[0] in need:
            out.append(st)
            need |= {x for x in st[2:] if isinstance(x, str)}
    return out[::-1]


def op_count(stmts) -> int:
    """Arithmetic operations of the statements (copies are free)."""
    return sum(st[1] != "=" for st in stmts)


def print_lines(stmts, outputs, indent="    ") -> list[str]:
    """The statements as Python lines: ``a op= b`` when ``a`` (or, for ``+ *``, ``b``) is a
    temporary this code made and this is its last use; ``del`` after each temporary's last use."""
    last = {}
    for k, st in enumerate(stmts):
        for x in st[2:]:
            if isinstance(x, str):
                last[x] = k
    temps = {st[0]: st[1] != "=" for st in stmts}  # name -> holds an array of its own
    store: dict = {}
    lines: list = []

    def dead(x, k):
        return isinstance(x, str) and temps.get(x) and last[x] == k and x not in outputs

    for k, (tgt, op, a, b) in enumerate(stmts):
        if op in "+*" and not dead(a, k) and dead(b, k):
            a, b = b, a
        sa, sb = (store.get(x, x) if isinstance(x, str) else repr(float(x)) for x in (a, b))
        if op == "=":
            line = f"{tgt} = {sa}"
        elif op == "-" and a == 0.0:
            line = f"{tgt} = -{sb}"
        elif dead(a, k) and tgt not in outputs:
            line = f"{sa} {op}= {sb}"
            store[tgt] = sa
        else:
            line = f"{tgt} = {sa} {op} {sb}"
        lines.append(indent + line)
        mine = store.get(tgt, tgt)
        gone = sorted(
            {store.get(x, x) for x in (a, b) if isinstance(x, str) and x in temps and last[x] == k}
            - {mine},
            key=lambda v: (len(v), v),
        )
        if gone:
            lines.append(indent + "del " + ", ".join(gone))
    return lines
