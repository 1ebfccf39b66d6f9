"""Closed-form dynamics of the thesis's Puma 560 (Armstrong's form, eq. 2-7).

GENERATED FILE - do not edit. Regenerate with:

    python -m fruitarm.symbolic.generate

Source: fruitarm.puma560(params="thesis") (data/puma560/), gravity (0, 0, -9.81) m/s^2.
Link inertias only: no motor inertia, no friction.

Armstrong's model (thesis eq. 2-7), tau = A(q) qdd + B(q) [qd qd] + C(q) [qd^2] + G(q), with
[qd qd] = (qd1 qd2, qd1 qd3, ..., qd5 qd6) (see PAIRS) and [qd^2] = (qd1^2, ..., qd6^2).
Every function takes q of shape (6,) or (N, 6) (rad) and returns arrays with a leading N axis
when given one. Expressions are in s_j = sin(q_j), c_j = cos(q_j) and, for joints with parallel
axes, s_23 = sin(q2 + q3) ... (see ANGLES).

sympy.count_ops of the entries: expanded 7306, form 3661, nested 1441, cse 455, tau 637 (tau: arithmetic operations of _tau).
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


def _trig(q, single):
    """sin and cos of ANGLES for checked q (N, 6): Python floats for one sample, else arrays."""
    if single:
        x = [float(v) for v in q[0]]
        return [f(sum(x[k] for k in idx)) for idx in ANGLES for f in (math.sin, math.cos)]
    cols = np.ascontiguousarray(q.T)
    out = []
    for idx in ANGLES:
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
    """Coriolis matrix B(q): (6, 15) or (N, 6, 15), N m s^2; columns in the order of PAIRS."""
    return _matrix(q, "B", (6, 15))


def C(q):
    """Centrifugal matrix C(q): (6, 6) or (N, 6, 6), N m s^2; column j multiplies qd_j^2."""
    return _matrix(q, "C", (6, 6))


def G(q):
    """Gravity torques G(q): (6,) or (N, 6), N m."""
    return _matrix(q, "G", (6,))


def _tau(s2, c2, s23, c23, s4, c4, s5, c5, u, w):
    """A w + B [u u] + C [u^2] + G, the entries multiplied in as soon as they are computed."""
    u0, u1, u2, u3, u4, u5 = u
    w0, w1, w2, w3, w4, w5 = w
    u0_0 = u0**2
    u0_1 = u0*u1
    u0_2 = u0*u2
    u0_3 = u0*u3
    u0_4 = u0*u4
    u0_5 = u0*u5
    u1_1 = u1**2
    u1_2 = u1*u2
    u1_3 = u1*u3
    u1_4 = u1*u4
    u1_5 = u1*u5
    u2_2 = u2**2
    u2_3 = u2*u3
    u2_4 = u2*u4
    u2_5 = u2*u5
    u3_3 = u3**2
    u3_4 = u3*u4
    u3_5 = u3*u5
    u4_4 = u4**2
    u4_5 = u4*u5
    tau1 = 48.83058954*c2
    tau3 = 1.3e-05*c5*w5 + 0.00061*c5*s5*u3_4 + 0.012753*s23*s4*s5
    tau4 = 0.000666*w4 + 1.3e-05*s5*u3_5
    tau5 = 1.3e-05*w5 + 1.3e-05*c5*w3 - 1.3e-05*s5*u3_4
    x0 = 1.3e-05*u3_5
    del u3_5
    x1 = s23*s5
    x2 = s4*x1
    tau0 = x0*x2
    tau3 -= 1.3e-05*u0_5*x2
    tau5 += 1.3e-05*u0_3*x2
    del x2
    x3 = c23*s5
    tau4 -= 0.012753*x3
    x4 = c5*s23
    x5 = c4*x4
    tau4 -= 0.012753*x5
    x6 = x3 + x5
    del x5
    tau4 += 1.3e-05*u0_5*x6
    tau5 -= 1.3e-05*u0_4*x6
    x7 = 1.3e-05*u4_5
    del u4_5
    tau0 -= x6*x7
    tau3 -= s5*x7
    x8 = c23*c5
    x9 = c4*x1
    x10 = x8 - x9
    tau5 += 1.3e-05*w0*x10
    x11 = 1.3e-05*w5
    tau0 += x10*x11
    x12 = u1_5 + u2_5
    del u1_5, u2_5
    x13 = x4 + c4*x3
    del x4
    tau5 -= 1.3e-05*x13*(u0_1 + u0_2)
    x14 = 1.3e-05*x13
    tau0 -= x12*x14
    x15 = 0.00056134*c2
    x16 = s4*x15
    x17 = 0.000195065*c4
    x18 = 2.639e-05*s4 + x17
    x19 = 0.000305*c5
    x20 = 0.00056134 + x19
    x21 = s5*u3_3
    tau0 += x21*(x16 + c23*x18 - s23*s4*x20)
    tau4 -= x19*x21
    del x21
    x22 = u1_3 + u2_3
    del u1_3, u2_3
    x23 = 0.00039013*s4
    x24 = s5*x23
    x25 = c5**2
    x26 = 0.00061*x25
    x27 = x25 - 1
    x28 = c4**2
    x29 = x27*x28
    tau0 -= s23*x22*(0.003471 + x24 + 0.00061*x29 - x26)
    x30 = 0.00056134*s5
    x31 = s4*x30
    x32 = 0.000195065*c5
    tau0 += u4_4*(c2*x31 + s23*(x32 - x31) + x18*x3)
    x33 = u1_4 + u2_4
    del u1_4, u2_4
    x34 = 0.00061*s5
    x35 = 0.00039013*s5
    x36 = x26 - 0.000971
    del x26
    tau4 += s4*x22*x36
    x37 = s4*x36
    tau0 += x33*(c4*c5*s23*(0.00039013 + s4*x34) - c23*(x37 - x35))
    tau3 -= x33*x37
    del x37
    x38 = 0.00112268*c5
    x39 = 0.00061*c5
    x40 = 0.00112268 + x39
    x41 = 0.000361 + c5*x40
    x42 = c4*s23
    tau0 += u3_4*(x41*x42 + x8*(x23 + x34 - 5.278e-05*c4) - c2*c4*x38)
    del x23
    x43 = 0.00056134*c5
    x44 = c2*s4
    x45 = 0.000195065*s5
    x46 = 0.000666 + x43
    x47 = x18*x8 + x43*x44 - s23*(x45 + s4*x46)
    del x18
    tau0 -= w4*x47
    tau4 -= w0*x47
    del x47
    x48 = c4*x30
    x49 = 2.639e-05*s5
    x50 = 0.000305*x25 - 0.003166
    del x25
    tau3 -= w3*x50
    x51 = c2*x48 + c23*(x50 + c4*x49 - s4*x45) - x20*x9
    del x9, x45, x50
    tau0 -= w3*x51
    tau3 -= w0*x51
    del x51
    x52 = 0.00039013*c5
    x53 = s5*x40
    del x40
    x54 = s4*x53
    x55 = 5.278e-05*s5
    x56 = c4*x27
    x57 = 0.00061*x56
    x58 = x55 + x57
    x59 = s4*x58
    tau0 += u1_2*(c23*(0.00039013*c4*s5 - 0.0391717529 - x59) + s23*(0.5294466234 + x52 + x54))
    tau2 = x22*x59
    tau3 -= u1_2*x59
    x60 = s5*x20
    x61 = s4*x60
    tau2 -= w3*x61
    tau3 -= w2*x61
    x62 = 0.2647233117 + x32 + x61
    del x61
    x63 = s5*x17
    del x17
    x64 = 0.000305*x56
    del x56
    x65 = x49 + x64
    x66 = s4*x65
    tau3 -= u2_2*x66
    x67 = 0.01958587645 + x66 - x63
    x68 = c23*x67 - s23*x62
    tau0 -= u2_2*x68
    x69 = c23*x62 + s23*x67
    del x62, x67
    tau0 -= w2*x69
    tau2 -= w0*x69
    x70 = 0.8041241417 + x31
    del x31
    tau0 += u1_1*(-(x68 + c2*x70))
    del x68
    x71 = x69 + s2*x70
    del x69, x70
    tau0 -= w1*x71
    tau1 -= w0*x71
    del x71
    x72 = 0.00112268*s5
    x73 = c23*x72
    tau1 += s4*x22*(x58 + c2*x73 + s2*s23*x72)
    x74 = c23*s23
    x75 = c23**2
    tau0 += u0_3*(c4*x35 + x44*x73 + x59*x75 - s4*x57 - x54*x74)
    del x35, x44, x54, x59, x73
    tau3 += u0_0*(0.000305*c4*s4*x27 + c23*s23*s4*s5*x20 - x63 - x16*x3 - x66*x75)
    del x16, x27, x63, x66
    x76 = s5*x28
    del x28
    x77 = c4*x8 - x1
    del x8
    x78 = c2*x77
    x79 = 0.00112268*x78
    x80 = 0.00122*c5
    x81 = c4*x34 - 5.278e-05
    del x34
    x82 = c4*c5
    x83 = x81*x82
    tau0 -= u0_4*(x72 + x79 + x39*x76 - s4*x52 - x74*(x55 + c4*(c5*(0.00112268 + x80) - 0.00061)) - x75*(x53 + x83))
    del x52
    tau1 -= x33*(x53 + x79 + 0.00112268*s2*x6 - x83)
    del x79
    x84 = c4*x53
    x85 = c4*s5
    tau5 += 1.3e-05*x22*x85
    del x22
    x86 = x75*(0.1432558008 + 0.00010556*c5 - x85*(0.00224536 + x80))
    del x80
    x87 = 1.5235924824 + x38
    x88 = c4*x72
    del x72
    x89 = x88 - 0.1127248444
    x90 = c23*x87 - s23*x89
    x91 = c2*x90
    x92 = 1.708795085 + c4*(0.00010556*s5 + x57) + c5*(0.00224536 + x39)
    del x57
    tau0 += u0_2*(0.0716279004 + 5.278e-05*c5 + c23*s23*x92 - x84 - x86 - x91)
    x93 = 0.0716279004 + 5.278e-05*c5 - x84
    x94 = 2.9718918012*c2
    x95 = c23*x89 + s23*x87
    del x87, x89
    tau0 += u0_1*(x93 + s2*(x95 - 5.9437836024*c2) + x74*x92 - x86 - x91)
    del x86, x92
    tau1 -= u1_2*(x91 + s2*x95)
    del x91
    x96 = c5*(0.00112268 + x19)
    x97 = c4*(x55 + x64)
    del x55, x64
    x98 = 0.8543975425 + x96 + x97
    tau0 += w0*(2.149471492775 + x24 + 0.000305*x29 + x38 - c2*(x95 - x94) - x74*x93 - x75*x98)
    del x24, x29
    x99 = 2.639e-05*c5
    x100 = 0.7617962412 + x43
    del x43
    x101 = x48 - 0.0563624222
    x102 = c23*x100 - s23*x101
    x103 = c23*x101 + s23*x100
    del x100, x101
    x104 = x74*x98
    del x98
    tau1 += u0_0*(c2*x102 + x75*x93 + c4*s5*x20 - 0.0358139502 - x104 - x99 - s2*(x103 - x94))
    del x94
    x105 = x96 - x97
    del x96, x97
    tau1 += w1*(4.0234498211 + x105 + s2*x90 - c2*x95)
    del x90, x95
    x106 = 0.8795580199 + x105
    del x105
    tau2 += w2*x106
    x107 = x106 + s2*x102 - c2*x103
    del x106
    tau1 += w2*x107
    tau2 += w1*x107
    del x107
    x108 = s2*x88
    del x88
    x109 = c23*x84
    del x84
    x110 = c4*x58 - 0.002861
    del x58
    x111 = x109 + s23*x110
    tau1 -= u0_3*(x108 + x111)
    tau2 -= u0_3*x111
    del x111
    x112 = c2*x102
    del x102
    x113 = x112 + s2*x103
    del x103
    tau1 -= u2_2*x113
    tau2 += u1_1*x113
    del x113
    x114 = 0.00056134*s2
    tau3 -= s4*u1_1*(x65 + x1*x114 + x15*x3)
    del x1, x65
    x115 = x48 + x99
    del x48
    tau1 -= u4_4*(x115 + x10*x15 + x114*x13)
    del x10, x13
    tau2 -= u4_4*x115
    del u4_4, x115
    x116 = c4*x46
    del x46
    x117 = x116 + x114*x77 - x49 - x15*x6
    del x77
    tau1 += w4*x117
    tau4 += w1*x117
    del x117
    x118 = s2*x38
    del x38
    x119 = c23*x41 - c5*s23*x81
    del x81
    tau4 += s4*u0_2*x119
    x120 = x118 + x119
    tau4 += s4*u0_1*x120
    x121 = s4*u0_4
    tau1 -= x120*x121
    del x120
    tau2 -= x119*x121
    del x119, x121
    x122 = s4*u3_4
    del u3_4
    tau1 += x122*(0.00112268*c2*c5*s23 - x41 - c23*x118)
    del x118
    tau2 -= x122*x41
    del x41, x122
    x123 = x20 + c23*x114 - s23*x15
    del x15, x20
    tau1 -= u3_3*x123*x85
    x124 = s4*s5
    tau5 += 1.3e-05*x124*(w1 + w2)
    x125 = x123*x124
    del x123
    tau1 -= w3*x125
    tau3 -= w1*x125
    del x125
    x126 = c5*s4
    tau5 += 1.3e-05*x126*x33
    x127 = u0_5*x14 + x0*x85 + x11*x124 + x126*x7 - c23*(0.012753*x85 - 1.28048949) - s23*(17.30713554 + 0.012753*c5)
    del u0_5, x0, x7, x11, x14, x124
    tau1 += x127
    tau2 += x127
    del x127
    x128 = c4*x60
    tau2 += u0_0*(x112 + x128 + x75*x93 - 0.0358139502 - x104 - x99) - u3_3*x128
    del u3_3, x93, x99, x104, x112, x128
    x129 = x116 - x49
    del x116
    tau2 += w4*x129
    tau4 += w2*x129
    del x129
    x130 = x53 - x83
    del x53, x83
    tau2 -= x130*x33
    del x33
    tau4 += u1_2*x130
    del u1_2, x130
    x131 = 1.3e-05*x12
    del x12
    tau3 -= x131*x85
    tau4 -= x126*x131
    del x126, x131
    x132 = x3*x39 + x36*x42
    del x3, x36, x42
    tau3 += u0_4*x132
    del u0_4
    tau4 -= u0_3*x132
    del u0_3, x132
    x133 = x109 + s23*x110
    del x109, x110
    tau3 += u0_1*(x108 + x133) + u0_2*x133
    del u0_1, u0_2, x108, x133
    x134 = x82*(0.000305*x85 - 2.639e-05)
    del x82, x85
    tau4 -= u2_2*(x134 - x60)
    del u2_2
    x135 = 0.00056134*x78
    del x78
    tau4 += u0_0*(x135 + x30 + x19*x76 - s4*x32 - x74*(x49 + c4*(c5*(0.00056134 + x39) - 0.000305)) - x75*(x134 + x60)) + u1_1*(x135 + x60 + x114*x6 - x134)
    del u0_0, u1_1, x6, x19, x30, x32, x39, x49, x60, x74, x75, x76, x114, x134, x135
    return (tau0, tau1, tau2, tau3, tau4, tau5,)


def tau(q, qd, qdd):
    """Joint torques A qdd + B [qd qd] + C [qd^2] + G: (6,) or (N, 6), N m.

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
        return np.array(_tau(*_trig(q, True), u, w))
    q, qd, qdd = (np.broadcast_to(a, (N, N_JOINTS)) for a in (q, qd, qdd))   # in-place sums need it
    u, w = list(np.ascontiguousarray(qd.T)), list(np.ascontiguousarray(qdd.T))
    out = np.empty((N, N_JOINTS))
    for j, t in enumerate(_tau(*_trig(q, False), u, w)):
        out[:, j] = t
    return out
