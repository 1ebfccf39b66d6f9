"""Closed-form dynamics of the thesis's Puma 560 (Armstrong's form, eq. 2-7).

GENERATED FILE - do not edit. Regenerate with:

    python -m fruitarm.symbolic.generate

Source: fruitarm.puma560(params="thesis") (data/puma560/), gravity (0, 0, -9.81) m/s^2.
Link inertias only: no motor inertia, no friction.

Armstrong's model (thesis eq. 2-7), tau = A(q) qdd + B(q) [qd qd] + C(q) [qd^2] + G(q), with
[qd qd] = (qd1 qd2, qd1 qd3, ..., qd5 qd6) (see PAIRS) and [qd^2] = (qd1^2, ..., qd6^2).
Every function takes q of shape (6,) or (N, 6) (rad) and returns arrays with a leading N axis
when given one. Expressions are in s_j = sin(q_j), c_j = cos(q_j) and, for joints with parallel
axes, s_23 = sin(q2 + q3) ... (see ANGLES). tau itself is the link-frame Newton-Euler recursion
(eqs. 2-12 ... 2-31) unrolled at generation time into straight-line code in s_j, c_j of TAU_ANGLES
(constant zeros and ones pruned, sub-expressions shared; see fruitarm.symbolic.straight): the same
torques with fewer operations than A qdd + B [qd qd] + C [qd^2] + G.

sympy.count_ops of the entries: expanded 7306, form 3661, nested 1441, cse 455, tau 377 (tau: arithmetic operations of _tau).
"""
import math

import numpy as np

from fruitarm.checks import joints
from fruitarm.fastmath import sincos

N_JOINTS = 6
#: The thesis's ordering of [qd qd] as 0-based joint pairs.
PAIRS = ((0, 1), (0, 2), (0, 3), (0, 4), (0, 5), (1, 2), (1, 3), (1, 4), (1, 5), (2, 3), (2, 4), (2, 5), (3, 4), (3, 5), (4, 5))
GRAVITY = (0.0, 0.0, -9.81)
#: The angles the expressions use, as the 0-based joints summed: (1, 2) is q2 + q3.
ANGLES = ((1,), (1, 2), (3,), (4,))
#: The angles _tau uses (one joint each).
TAU_ANGLES = ((1,), (2,), (3,), (4,))
#: Non-zero entries returned by _entries: A_i_j (i <= j), B_i_k (k indexes PAIRS), C_i_j, G_i.
NAMES = ('A_0_0', 'A_0_1', 'A_0_2', 'A_0_3', 'A_0_4', 'A_0_5', 'A_1_1', 'A_1_2', 'A_1_3', 'A_1_4',
    'A_1_5', 'A_2_2', 'A_2_3', 'A_2_4', 'A_2_5', 'A_3_3', 'A_3_5', 'A_4_4', 'A_5_5', 'B_0_0',
    'B_0_1', 'B_0_2', 'B_0_3', 'B_0_5', 'B_0_6', 'B_0_7', 'B_0_8', 'B_0_9', 'B_0_10', 'B_0_11',
    'B_0_12', 'B_0_13', 'B_0_14', 'B_1_2', 'B_1_3', 'B_1_4', 'B_1_5', 'B_1_6', 'B_1_7',
    'B_1_9', 'B_1_10', 'B_1_12', 'B_1_13', 'B_1_14', 'B_2_2', 'B_2_3', 'B_2_4', 'B_2_6',
    'B_2_7', 'B_2_9', 'B_2_10', 'B_2_12', 'B_2_13', 'B_2_14', 'B_3_0', 'B_3_1', 'B_3_3',
    'B_3_4', 'B_3_5', 'B_3_7', 'B_3_8', 'B_3_10', 'B_3_11', 'B_3_12', 'B_3_14', 'B_4_0',
    'B_4_1', 'B_4_2', 'B_4_4', 'B_4_5', 'B_4_6', 'B_4_8', 'B_4_9', 'B_4_11', 'B_4_13', 'B_5_0',
    'B_5_1', 'B_5_2', 'B_5_3', 'B_5_6', 'B_5_7', 'B_5_9', 'B_5_10', 'B_5_12', 'C_0_1', 'C_0_2',
    'C_0_3', 'C_0_4', 'C_1_0', 'C_1_2', 'C_1_3', 'C_1_4', 'C_2_0', 'C_2_1', 'C_2_3', 'C_2_4',
    'C_3_0', 'C_3_1', 'C_3_2', 'C_4_0', 'C_4_1', 'C_4_2', 'C_4_3', 'G_1', 'G_2', 'G_3', 'G_4',)


def _trig(q, single, angles=ANGLES):
    """sin and cos of angles for checked q (N, 6): Python floats for one sample, else arrays."""
    if single:
        x = [float(v) for v in q[0]]
        return [f(sum(x[k] for k in idx)) for idx in angles for f in (math.sin, math.cos)]
    cols = np.ascontiguousarray(q.T)
    out = []
    for idx in angles:
        s, c = sincos(cols[idx[0]] if len(idx) == 1 else cols[list(idx)].sum(axis=0))
        out += [s, c]
    return out


def _entries(s2, c2, s23, c23, s4, c4, s5, c5):
    x0 = 0.00112268*c5
    x1 = 0.00039013*s5
    x2 = s4*x1
    x3 = c4**2
    x4 = c5**2
    x5 = x4 - 1
    x6 = 0.000305*x5
    x7 = 0.00061*c5
    x8 = 0.00112268 + x7
    x9 = s5*x8
    x10 = c4*x9
    x11 = 0.0716279004 + 5.278e-05*c5 - x10
    x12 = c23*s23
    x13 = 2.9718918012*c2
    x14 = 1.5235924824 + x0
    x15 = 0.00112268*s5
    x16 = c4*x15
    x17 = x16 - 0.1127248444
    x18 = c23*x17 + s23*x14
    x19 = c23**2
    x20 = 0.000305*c5
    x21 = c5*(0.00112268 + x20)
    x22 = 5.278e-05*s5
    x23 = c4*x6
    x24 = c4*(x22 + x23)
    x25 = 0.8543975425 + x21 + x24
    x26 = 0.00056134*s5
    x27 = s4*x26
    x28 = 0.8041241417 + x27
    x29 = 0.000195065*c5
    x30 = 0.00056134 + x20
    x31 = s5*x30
    x32 = s4*x31
    x33 = 0.2647233117 + x29 + x32
    x34 = 0.000195065*s5
    x35 = c4*x34
    x36 = 2.639e-05*s5
    x37 = x23 + x36
    del x23
    x38 = s4*x37
    x39 = 0.01958587645 + x38 - x35
    x40 = c23*x33 + s23*x39
    x41 = c4*x26
    x42 = 0.000305*x4 - 0.003166
    x43 = 0.00056134*c5
    x44 = 0.000195065*c4 + 2.639e-05*s4
    x45 = c23*c5
    x46 = 0.000666 + x43
    x47 = s23*s5
    x48 = c4*x47 - x45
    x49 = c23*x14 - s23*x17
    del x14, x17
    x50 = x21 - x24
    del x21, x24
    x51 = 0.7617962412 + x43
    x52 = x41 - 0.0563624222
    x53 = c23*x51 - s23*x52
    x54 = c23*x52 + s23*x51
    del x51, x52
    x55 = 0.8795580199 + x50
    x56 = 0.00056134*s2
    x57 = s5*(0.00056134*c2*s23 - x30 - c23*x56)
    x58 = c23*s5
    x59 = c5*s23
    x60 = x58 + c4*x59
    x61 = 0.00056134*c2
    x62 = c4*x45 - x47
    x63 = 1.3e-05*s5
    x64 = s4*x63
    x65 = 1.3e-05*c5
    x66 = c2*x49
    x67 = 0.00122*c5
    x68 = c4*s5
    x69 = x19*(0.1432558008 + 0.00010556*c5 - x68*(0.00224536 + x67))
    x70 = 0.00061*x5
    x71 = c4*x70
    x72 = 1.708795085 + c4*(0.00010556*s5 + x71) + c5*(0.00224536 + x7)
    x73 = 0.00112268*c2
    x74 = x58*x73
    x75 = s4*x47
    x76 = x22 + x71
    x77 = s4*x76
    x78 = s5*x7
    x79 = x62*x73
    del x73
    x80 = 0.00061*s5
    x81 = c4*x80 - 5.278e-05
    x82 = c4*c5
    x83 = x81*x82
    x84 = 0.00061*x4
    del x4
    x85 = s23*(0.003471 + x2 + x3*x70 - x84)
    del x70
    x86 = x84 - 0.000971
    del x84
    x87 = s4*x86
    x88 = c23*(x87 - x1) - c4*c5*s23*(0.00039013 + s4*x80)
    x89 = c4*x58
    x90 = x59 + x89
    del x59
    x91 = 1.3e-05*x90
    x93 = 0.000361 + c5*x8
    x94 = c4*s23
    x95 = 1.3e-05*x75
    x96 = 1.3e-05*x60
    x98 = s2*x16
    del x16
    x99 = x8*x89
    del x89
    x100 = c4*x76 - 0.002861
    x101 = x99 + s23*x100
    x102 = s2*x0
    x103 = c23*x93 - c5*s23*x81
    del x81
    x104 = x102 + x103
    x105 = 0.00112268*s2
    x106 = s4*(x74 + x76 + x105*x47)
    del x76
    x107 = x79 + x9 + x105*x60 - x83
    del x105
    x108 = c4*x63
    x109 = s4*x65
    x110 = x83 - x9
    x111 = x99 + s23*x100
    del x99, x100
    x112 = x58*x7 + x86*x94
    del x86
    x117 = c23*x39 - s23*x33
    del x33, x39
    x118 = s4*x61
    x119 = 2.639e-05*c5
    x120 = c4*x31
    x122 = x12*x25
    x123 = c2*x53
    x124 = x123 + s2*x54
    x125 = x119 + x41
    x126 = s5*x20
    del x20
    x127 = x61*x62
    x128 = x82*(0.000305*x68 - 2.639e-05)
    del x82
    x129 = c23*(0.012753*x68 - 1.28048949) + s23*(17.30713554 + 0.012753*c5)
    del x68
    A_0_0 = 2.149471492775 + x0 + x2 + x3*x6 - c2*(x18 - x13) - x11*x12 - x19*x25
    del x2, x6, x25
    A_0_1 = -(x40 + s2*x28)
    A_0_2 = -x40
    del x40
    A_0_3 = c4*s23*s5*x30 - c2*x41 - c23*(x42 + c4*x36 - s4*x34)
    del x41
    A_0_4 = s23*(x34 + s4*x46) - x44*x45 - c2*s4*x43
    del x34, x43
    A_0_5 = -1.3e-05*x48
    A_1_1 = 4.0234498211 + x50 + s2*x49 - c2*x18
    del x49, x50
    A_1_2 = x55 + s2*x53 - c2*x54
    A_1_3 = s4*x57
    A_1_4 = c4*x46 + 0.00056134*s2*x62 - x36 - x60*x61
    del x62
    A_1_5 = x64
    A_2_2 = x55
    del x55
    A_2_3 = -x32
    del x32
    A_2_4 = c4*x46 - x36
    del x46
    A_2_5 = x64
    del x64
    A_3_3 = -x42
    del x42
    A_3_5 = x65
    del x65
    A_4_4 = 0.000666
    A_5_5 = 1.3e-05
    B_0_0 = x11 + s2*(x18 - 5.9437836024*c2) + x12*x72 - x66 - x69
    B_0_1 = 0.0716279004 + 5.278e-05*c5 + c23*s23*x72 - x10 - x66 - x69
    del x10, x69, x72
    B_0_2 = c4*x1 + s4*x74 + x19*x77 - s4*x71 - c23*x75*x8
    del x1, x8, x71, x74
    B_0_3 = 0.00039013*c5*s4 + x19*(x83 + x9) + c23*s23*(x22 + c4*(c5*(0.00112268 + x67) - 0.00061)) - x15 - x79 - x3*x78
    del x15, x22, x67, x79, x83
    B_0_5 = c23*(0.00039013*c4*s5 - 0.0391717529 - x77) + s23*(0.5294466234 + 0.00039013*c5 + s4*x9)
    del x9
    B_0_6 = -x85
    B_0_7 = -x88
    B_0_8 = -x91
    B_0_9 = -x85
    del x85
    B_0_10 = -x88
    del x88
    B_0_11 = -x91
    B_0_12 = x45*(0.00039013*s4 + x80 - 5.278e-05*c4) + x93*x94 - c2*c4*x0
    del x0, x45, x80, x94
    B_0_13 = x95
    B_0_14 = -x96
    B_1_2 = -(x101 + x98)
    B_1_3 = -s4*x104
    B_1_4 = x91
    B_1_5 = -(x66 + s2*x18)
    del x18, x66
    B_1_6 = x106
    B_1_7 = -x107
    B_1_9 = x106
    del x106
    B_1_10 = -x107
    del x107
    B_1_12 = s4*(0.00112268*c2*c5*s23 - x93 - c23*x102)
    del x102
    B_1_13 = x108
    B_1_14 = x109
    B_2_2 = -x101
    del x101
    B_2_3 = -s4*x103
    B_2_4 = x91
    B_2_6 = x77
    B_2_7 = x110
    B_2_9 = x77
    B_2_10 = x110
    B_2_12 = -s4*x93
    del x93
    B_2_13 = x108
    B_2_14 = x109
    B_3_0 = x111 + x98
    del x98
    B_3_1 = x111
    del x111
    B_3_3 = x112
    B_3_4 = -x95
    B_3_5 = -x77
    del x77
    B_3_7 = -x87
    B_3_8 = -x108
    B_3_10 = -x87
    B_3_11 = -x108
    B_3_12 = x78
    del x78
    B_3_14 = -x63
    B_4_0 = s4*x104
    del x104
    B_4_1 = s4*x103
    del x103
    B_4_2 = -x112
    del x112
    B_4_4 = x96
    B_4_5 = -x110
    del x110
    B_4_6 = x87
    B_4_8 = -x109
    B_4_9 = x87
    del x87
    B_4_11 = -x109
    B_4_13 = x63
    B_5_0 = -x91
    B_5_1 = -x91
    del x91
    B_5_2 = x95
    del x95
    B_5_3 = -x96
    del x96
    B_5_6 = x108
    B_5_7 = x109
    B_5_9 = x108
    del x108
    B_5_10 = x109
    del x109
    B_5_12 = -x63
    del x63
    C_0_1 = -(x117 + c2*x28)
    del x28
    C_0_2 = -x117
    del x117
    C_0_3 = s5*(x118 + c23*x44 - s23*s4*x30)
    C_0_4 = c2*x27 + s23*(x29 - x27) + x44*x58
    del x27, x44
    C_1_0 = x120 + c2*x53 + x11*x19 - 0.0358139502 - x119 - x122 - s2*(x54 - x13)
    del x13, x53, x54
    C_1_2 = -x124
    C_1_3 = c4*x57
    del x57
    C_1_4 = x48*x61 - x125 - x56*x90
    del x48, x90
    C_2_0 = x120 + x123 + x11*x19 - 0.0358139502 - x119 - x122
    del x11, x119, x122, x123
    C_2_1 = x124
    del x124
    C_2_3 = -x120
    del x120
    C_2_4 = -x125
    del x125
    C_3_0 = 0.000305*c4*s4*x5 + c23*s23*s4*s5*x30 - x35 - x118*x58 - x19*x38
    del x5, x35, x118
    C_3_1 = -s4*(x37 + x47*x56 + x58*x61)
    del x37, x47, x58, x61
    C_3_2 = -x38
    del x38
    C_4_0 = x127 + x26 + x126*x3 - s4*x29 - x12*(x36 + c4*(c5*(0.00056134 + x7) - 0.000305)) - x19*(x128 + x31)
    del x3, x7, x12, x19, x26, x29, x36
    C_4_1 = x127 + x31 + x56*x60 - x128
    del x31, x56, x127
    C_4_2 = s5*x30 - x128
    del x30, x128
    C_4_3 = -x126
    del x126
    G_1 = 48.83058954*c2 - x129
    G_2 = -x129
    del x129
    G_3 = 0.012753*x75
    del x75
    G_4 = -0.012753*x60
    del x60
    return (A_0_0, A_0_1, A_0_2, A_0_3, A_0_4, A_0_5, A_1_1, A_1_2, A_1_3, A_1_4, A_1_5, A_2_2, A_2_3, A_2_4, A_2_5, A_3_3, A_3_5, A_4_4, A_5_5, B_0_0, B_0_1, B_0_2, B_0_3, B_0_5, B_0_6, B_0_7, B_0_8, B_0_9, B_0_10, B_0_11, B_0_12, B_0_13, B_0_14, B_1_2, B_1_3, B_1_4, B_1_5, B_1_6, B_1_7, B_1_9, B_1_10, B_1_12, B_1_13, B_1_14, B_2_2, B_2_3, B_2_4, B_2_6, B_2_7, B_2_9, B_2_10, B_2_12, B_2_13, B_2_14, B_3_0, B_3_1, B_3_3, B_3_4, B_3_5, B_3_7, B_3_8, B_3_10, B_3_11, B_3_12, B_3_14, B_4_0, B_4_1, B_4_2, B_4_4, B_4_5, B_4_6, B_4_8, B_4_9, B_4_11, B_4_13, B_5_0, B_5_1, B_5_2, B_5_3, B_5_6, B_5_7, B_5_9, B_5_10, B_5_12, C_0_1, C_0_2, C_0_3, C_0_4, C_1_0, C_1_2, C_1_3, C_1_4, C_2_0, C_2_1, C_2_3, C_2_4, C_3_0, C_3_1, C_3_2, C_4_0, C_4_1, C_4_2, C_4_3, G_1, G_2, G_3, G_4)


def _fill(values, which, shape, single, N):
    out = np.zeros((N,) + shape)
    for name, v in zip(NAMES, values):
        if name[0] == which:
            idx = tuple(int(i) for i in name[2:].split("_"))
            out[(slice(None),) + idx] = v
            if which == "A" and idx[0] != idx[1]:
                out[:, idx[1], idx[0]] = v
    return out[0] if single else out


def _matrix(q, which, shape):
    q, single = joints(q, N_JOINTS, "q")
    return _fill(_entries(*_trig(q, single)), which, shape, single, q.shape[0])


def A(q):
    """Joint-space inertia matrix A(q): (6, 6) or (N, 6, 6), kg m^2 (symmetric)."""
    return _matrix(q, "A", (6, 6))


def B(q):
    """Coriolis matrix B(q): (6, 15) or (N, 6, 15), N m s^2; columns in the
    order of PAIRS."""
    return _matrix(q, "B", (6, 15))


def C(q):
    """Centrifugal matrix C(q): (6, 6) or (N, 6, 6), N m s^2; column j multiplies
    qd_j^2."""
    return _matrix(q, "C", (6, 6))


def G(q):
    """Gravity torques G(q): (6,) or (N, 6), N m."""
    return _matrix(q, "G", (6,))


def _tau(s2, c2, s3, c3, s4, c4, s5, c5, u, w):
    """The link-frame recursion for rates u = qd, w = qdd; dead temporaries reused in place."""
    u0, u1, u2, u3, u4, u5 = u
    w0, w1, w2, w3, w4, w5 = w
    t1 = u0 * u1
    t2 = c2 * t1
    t3 = s2 * w0
    t2 += t3
    del t3
    t5 = c2 * w0
    t1 *= s2
    t5 -= t1
    del t1
    t8 = s2 * u0
    t9 = c2 * u0
    t10 = t2 * -0.3474988420565076
    t10 += w1
    t12 = t8 * -0.3474988420565076
    t12 += u1
    t14 = t9 * t9
    t15 = t12 * u1
    t15 += t14
    t17 = t9 * u1
    t18 = t8 * t9
    t19 = t18 * 2.8777074308563817
    t19 += t17
    t12 *= t8
    t22 = t14 * -0.3474988420565076
    t12 += t22
    del t22
    t15 *= -2.8777074308563817
    t15 += t5
    t26 = s2 * 65.37820726424526
    t15 += t26
    del t26
    t19 *= 0.3474988420565076
    t10 += t19
    del t19
    t30 = c2 * 22.71885132005558
    t10 += t30
    del t30
    t32 = t5 - t12
    del t12
    t33 = t2 * 0.12037037037037036
    t33 += w1
    t35 = t8 * 0.12037037037037036
    t35 += u1
    t37 = t35 * u1
    t37 += t14
    t39 = t18 * -8.307692307692308
    t39 += t17
    t35 *= t8
    t14 *= 0.12037037037037036
    t35 += t14
    del t14
    t37 *= 8.307692307692308
    t37 += t5
    t46 = t15 * 5.771153846153846
    t37 += t46
    del t46
    t39 *= -0.12037037037037036
    t33 += t39
    del t39
    t50 = t10 * -1.9990740740740742
    t33 += t50
    del t50
    t52 = t5 - t35
    del t35
    t53 = t32 * -1.9990740740740742
    t52 += t53
    del t53
    t55 = t17 * -1.2829931972789115
    t17 += t55
    del t55
    t57 = t8 * u1
    t58 = t57 * -2.5
    t57 += t58
    del t58
    t60 = t18 * -0.3117709437963945
    t18 += t60
    del t60
    t17 *= 2.5
    t17 += t2
    t57 *= 0.3117709437963945
    t57 += t5
    t18 *= 1.2829931972789115
    t18 += w1
    t68 = t9 * u2
    t2 += t68
    del t68
    t70 = t8 * u2
    t5 -= t70
    del t70
    t72 = w1 + w2
    t73 = c3 * t2
    t74 = s3 * t5
    t73 += t74
    del t74
    t5 *= c3
    t2 *= s3
    t5 -= t2
    del t2
    t79 = u1 + u2
    t80 = c3 * t8
    t81 = s3 * t9
    t80 += t81
    del t81
    t9 *= c3
    t8 *= s3
    t9 -= t8
    del t8
    t86 = t79 * t79
    t87 = t9 * t9
    t87 += t86
    t89 = t79 * t80
    t90 = t80 * t9
    t91 = c3 * t15
    t92 = s3 * t10
    t92 *= 2.8777074308563817
    t91 += t92
    del t92
    t10 *= c3
    t15 *= s3
    t15 *= -0.3474988420565076
    t10 += t15
    del t15
    t91 *= -7.391625615763547
    t87 += t91
    del t91
    t101 = t5 - t89
    t32 *= 21.270935960591135
    t101 += t32
    del t32
    t104 = t72 + t90
    t10 *= 21.270935960591135
    t104 += t10
    del t10
    t107 = t79 * t9
    t108 = t80 * t80
    t108 += t86
    del t86
    t110 = t72 - t90
    t111 = t87 * 0.09398148148148147
    t110 += t111
    del t111
    t113 = t107 + t73
    t114 = t101 * -0.09398148148148147
    t113 += t114
    del t114
    t116 = t104 * -0.09398148148148147
    t108 += t116
    del t116
    t118 = t107 * -19.058823529411764
    t107 += t118
    del t118
    t120 = t90 * -0.05246913580246914
    t120 += t90
    del t90
    t89 -= t89
    t107 *= -0.05246913580246914
    t107 += t73
    t125 = t72 - t120
    del t120
    t89 *= -19.058823529411764
    t89 += t5
    t128 = t79 * u3
    t73 -= t128
    del t128
    t130 = t80 * u3
    t130 += t72
    del t72
    t5 += w3
    t133 = c4 * t73
    t134 = s4 * t130
    t133 -= t134
    del t134
    t130 *= c4
    t73 *= s4
    t130 += t73
    del t73
    t9 += u3
    t140 = c4 * t80
    t141 = s4 * t79
    t140 -= t141
    del t141
    t79 *= c4
    t80 *= s4
    t79 += t80
    del t80
    t146 = t9 * t140
    t147 = t79 * t79
    t148 = t140 * t140
    t147 += t148
    del t148
    t150 = t9 * t79
    t151 = c4 * t87
    t152 = s4 * t101
    t151 -= t152
    del t152
    t101 *= c4
    t87 *= s4
    t101 += t87
    del t87
    t157 = t130 - t146
    t151 *= 0.047012505789717454
    t151 += t157
    t104 *= -0.047012505789717454
    t104 += t147
    t162 = t133 + t150
    t101 *= -0.047012505789717454
    t101 += t162
    t165 = t151 * 21.59
    t157 += t165
    del t165
    t167 = t104 * 21.59
    t147 += t167
    del t167
    t169 = t101 * 21.59
    t162 += t169
    del t169
    t171 = t150 * -0.6527415143603134
    t150 += t171
    del t171
    t173 = t140 * t79
    t173 -= t173
    t175 = t146 * -1.532
    t146 += t175
    del t175
    t150 += t133
    t173 *= 1.532
    t173 += t5
    t146 *= 0.6527415143603134
    t146 += t130
    t182 = t9 * u4
    t133 += t182
    del t182
    t184 = t140 * u4
    t5 -= t184
    del t184
    t130 += w4
    t187 = c5 * t133
    t188 = s5 * t5
    t187 += t188
    del t188
    t5 *= c5
    t133 *= s5
    t5 -= t133
    del t133
    t79 += u4
    t194 = c5 * t140
    t195 = s5 * t9
    t194 += t195
    del t195
    t9 *= c5
    t140 *= s5
    t9 -= t140
    del t140
    t200 = c5 * t151
    t201 = s5 * t104
    t200 += t201
    del t201
    t104 *= c5
    t151 *= s5
    t104 -= t151
    del t151
    t206 = t79 * t9
    t207 = t206 * -0.6206896551724138
    t206 += t207
    del t207
    t209 = t194 * t9
    t210 = t209 * -1.6111111111111112
    t209 += t210
    del t210
    t212 = t79 * t194
    t212 -= t212
    t206 *= -1.6111111111111112
    t206 += t187
    t216 = t130 - t209
    del t209
    t217 = t212 * -0.6206896551724138
    t217 += t5
    t219 = t79 * u5
    t187 -= t219
    del t219
    t221 = t194 * u5
    t130 += t221
    del t221
    t5 += w5
    t9 += u5
    t225 = t194 * t9
    t9 *= t79
    t194 *= t194
    t79 *= t79
    t194 += t79
    del t79
    t230 = t130 - t225
    t231 = t200 * 43.18
    t230 += t231
    del t231
    t233 = t187 + t9
    t234 = t101 * 43.18
    t233 += t234
    del t234
    t236 = t104 * 43.18
    t194 += t236
    del t236
    t238 = t9 * -33.61538461538462
    t9 += t238
    del t238
    t240 = t225 * -0.02974828375286041
    t225 += t240
    del t240
    t9 *= -0.02974828375286041
    t187 += t9
    del t9
    t130 -= t225
    del t225
    t212 *= -33.61538461538462
    t5 += t212
    del t212
    t187 *= 33.615384615384606
    t187 += t233
    t130 *= 33.615384615384606
    t130 += t230
    t206 *= 16.615384615384613
    t187 += t206
    del t206
    t216 *= 16.615384615384613
    t130 += t216
    del t216
    t217 *= 26.76923076923077
    t217 += t5
    t200 *= 106.28923076923077
    t230 += t200
    del t200
    t101 *= 106.28923076923077
    t233 += t101
    del t101
    t104 *= 106.28923076923077
    t194 += t104
    del t104
    t263 = c5 * t230
    t264 = s5 * t194
    t263 -= t264
    del t264
    t230 *= s5
    t194 *= c5
    t230 += t194
    del t194
    t269 = c5 * t187
    t270 = s5 * t217
    t270 *= -0.9999999999999998
    t269 += t270
    del t270
    t187 *= s5
    t217 *= c5
    t217 *= 0.9999999999999998
    t187 += t217
    del t217
    t277 = t233 * 43.18
    t269 += t277
    del t277
    t279 = t263 * 43.18
    t279 += t130
    t281 = t162 * 820.1907692307691
    t269 += t281
    del t281
    t150 *= 294.6153846153846
    t269 += t150
    del t150
    t173 *= 192.30769230769226
    t187 += t173
    del t173
    t287 = t157 * 820.1907692307691
    t279 += t287
    del t287
    t146 *= 294.6153846153846
    t279 += t146
    del t146
    t157 *= 18.15384615384615
    t263 += t157
    del t157
    t147 *= 18.15384615384615
    t230 += t147
    del t147
    t162 *= 18.15384615384615
    t233 += t162
    del t162
    t297 = c4 * t263
    t298 = s4 * t233
    t297 -= t298
    del t298
    t263 *= s4
    t233 *= c4
    t263 += t233
    del t233
    t303 = c4 * t269
    t304 = s4 * t279
    t303 += t304
    del t304
    t269 *= s4
    t279 *= c4
    t269 -= t279
    del t279
    t309 = t230 * 2.0299999999999994
    t269 += t309
    del t309
    t311 = t263 * -2.0299999999999994
    t311 += t187
    t313 = t108 * -0.09398148148148147
    t313 += t110
    t315 = t113 * 17226.830769230764
    t303 += t315
    del t315
    t107 *= 24923.07692307692
    t303 += t107
    del t107
    t313 *= -17226.830769230764
    t269 += t313
    del t313
    t125 *= -24923.07692307692
    t269 += t125
    del t125
    t323 = t113 * -1619.0030769230764
    t311 += t323
    del t323
    t89 *= 1307.6923076923076
    t311 += t89
    del t89
    t110 *= 797.5384615384614
    t297 += t110
    del t110
    t113 *= 797.5384615384614
    t263 += t113
    del t113
    t108 *= 797.5384615384614
    t230 += t108
    del t108
    t333 = c3 * t297
    t334 = s3 * t230
    t333 -= t334
    del t334
    t297 *= s3
    t230 *= c3
    t297 += t230
    del t230
    t339 = c3 * t303
    t340 = s3 * t311
    t339 -= t340
    del t340
    t303 *= s3
    t311 *= c3
    t303 += t311
    del t311
    t263 *= 2.8777074308563817
    t333 += t263
    del t263
    t347 = t297 * 15.004999999999999
    t339 += t347
    del t347
    t333 *= -15.004999999999999
    t303 += t333
    del t333
    t297 *= 43.18
    t297 += t269
    t52 *= -10.18347060494178
    t52 += t37
    del t37
    t355 = t33 * 29836.4123076923
    t339 += t355
    del t355
    t17 *= 45230.76923076922
    t339 += t17
    del t17
    t52 *= 3591.4199999999987
    t303 += t52
    del t52
    t57 *= 145076.92307692303
    t303 += t57
    del t57
    t33 *= 36573.119999999995
    t297 += t33
    del t33
    t18 *= -113076.92307692305
    t297 += t18
    del t18
    t339 *= s2
    t303 *= c2
    t339 += t303
    del t303
    t386 = w0 * 17180.923076923074
    t339 += t386
    del t386
    tau0 = t339 * 1.3000000000000003e-05
    del t339
    tau1 = t297 * -1.3000000000000003e-05
    del t297
    tau2 = t269 * -1.3000000000000003e-05
    del t269
    tau3 = t187 * 1.3000000000000003e-05
    del t187
    tau4 = t130 * 1.3000000000000003e-05
    del t130
    tau5 = t5 * 1.3e-05
    del t5
    return (tau0, tau1, tau2, tau3, tau4, tau5,)


def tau(q, qd, qdd):
    """Joint torques A qdd + B [qd qd] + C [qd^2] + G (by the recursion): (6,) or (N, 6), N m.

    q, qd, qdd: (6,) or (N, 6) each (rad, rad/s, rad/s^2); a single sample broadcasts.
    """
    q, s0 = joints(q, N_JOINTS, "q")
    qd, s1 = joints(qd, N_JOINTS, "qd")
    qdd, s2 = joints(qdd, N_JOINTS, "qdd")
    N = max(q.shape[0], qd.shape[0], qdd.shape[0])
    for name, a in (("q", q), ("qd", qd), ("qdd", qdd)):
        if a.shape[0] not in (1, N):
            raise ValueError(f"{name} has {a.shape[0]} samples, expected 1 or {N}")
    single = s0 and s1 and s2
    if single:
        u, w = [float(v) for v in qd[0]], [float(v) for v in qdd[0]]
        return np.array(_tau(*_trig(q, True, TAU_ANGLES), u, w))
    # the in-place sums need every input at full length
    q, qd, qdd = (np.broadcast_to(a, (N, N_JOINTS)) for a in (q, qd, qdd))
    u, w = list(np.ascontiguousarray(qd.T)), list(np.ascontiguousarray(qdd.T))
    out = np.empty((N, N_JOINTS))
    for j, t in enumerate(_tau(*_trig(q, False, TAU_ANGLES), u, w)):
        out[:, j] = t
    return out
