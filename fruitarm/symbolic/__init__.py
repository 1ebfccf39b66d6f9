"""Symbolic derivations of thesis chapter 2, in sympy: the D-H transform, the recursive
Newton-Euler equations in both frames and Armstrong's explicit model, with code generation.

- :mod:`.table` — :class:`SymbolicDH` (numbers or sympy expressions), :func:`dh_table`,
  :func:`from_robot`; twists near multiples of pi/2 made exact;
- :mod:`.kinematics` — :func:`link_transform` (eq. 2-2), :func:`fkine` (2-1, 2-3) in readable
  closed form, :func:`abbreviate` (``s_1, c_23`` ...);
- :mod:`.newton_euler` — :func:`rne` by the base-frame (2-8 ... 2-11, 2-22 ... 2-28) or
  link-frame (2-12 ... 2-21, 2-29 ... 2-31) recursion, exact polynomial arithmetic
  (:mod:`.algebra`);
- :mod:`.explicit` — :func:`armstrong_form` ``(A, B, C, G)`` of eq. 2-7 in the thesis's
  orderings of ``[qd qd]`` and ``[qd^2]`` (:func:`pairs`);
- :mod:`.codegen`, :mod:`.generate` — Horner nesting, CSE and the generated numpy module
  :mod:`fruitarm.symbolic.generated.puma560` (``python -m fruitarm.symbolic.generate``);
- :mod:`.designed_arm` — the chapter-5 arm with its link length ``L`` as a symbol.

>>> from fruitarm import puma560
>>> A, B, C, G = armstrong_form(puma560())
>>> A.shape, B.shape, C.shape, G.shape, A.free_symbols == set(joint_symbols(6)[0][1:5])
((6, 6), (6, 15), (6, 6), (6, 1), True)
"""

from .codegen import op_counts
from .designed_arm import designer_arm_dynamics, designer_arm_table, length_symbol
from .explicit import Armstrong, armstrong, armstrong_form, pairs, torque, velocity_products
from .kinematics import abbreviate, fkine, joint_symbols, link_transform, link_transforms
from .newton_euler import rne
from .table import SymbolicDH, dh_table, from_robot

__all__ = [
    "abbreviate",
    "Armstrong",
    "armstrong",
    "armstrong_form",
    "designer_arm_dynamics",
    "designer_arm_table",
    "dh_table",
    "fkine",
    "from_robot",
    "joint_symbols",
    "length_symbol",
    "link_transform",
    "link_transforms",
    "op_counts",
    "pairs",
    "rne",
    "SymbolicDH",
    "torque",
    "velocity_products",
]
