"""The generated closed-form Puma 560 module: equal to the symbolic expressions and to the numeric
dynamics, in sync with its generator, vectorised as documented."""

import importlib.util
import math
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

import fruitarm as fa
from fruitarm import symbolic as sy
from fruitarm.symbolic import codegen, generate, straight
from fruitarm.symbolic.generated import puma560 as gen
from fruitarm.symbolic.table import as_table
from symbolic_helpers import evaluate, states

PUMA = fa.puma560()
RIGID = PUMA.nomotor()
Q, QD, QDD = sy.joint_symbols(6)


@pytest.fixture(scope="module")
def matrices():
    return sy.armstrong_form(PUMA)


@pytest.fixture(scope="module")
def batch():
    return states(6, 300, seed=21)


def test_generated_equals_numeric_rne(batch):
    q, qd, qdd = batch
    np.testing.assert_allclose(gen.tau(q, qd, qdd), RIGID.rne(q, qd, qdd), rtol=0, atol=1e-9)
    np.testing.assert_allclose(gen.A(q), RIGID.inertia(q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(gen.G(q), RIGID.gravload(q), rtol=0, atol=1e-9)
    A = gen.A(q)
    np.testing.assert_array_equal(A, A.transpose(0, 2, 1))


def test_generated_matrices_reassemble_tau(batch):
    q, qd, qdd = batch
    qq = np.stack([qd[:, j] * qd[:, k] for j, k in gen.PAIRS], axis=1)
    tau = (
        np.einsum("nij,nj->ni", gen.A(q), qdd)
        + np.einsum("nik,nk->ni", gen.B(q), qq)
        + np.einsum("nij,nj->ni", gen.C(q), qd**2)
        + gen.G(q)
    )
    np.testing.assert_allclose(tau, gen.tau(q, qd, qdd), rtol=0, atol=1e-10)


def test_generated_equals_symbolic_expressions(matrices, batch):
    q = batch[0][:200]
    for name, M in zip("ABCG", matrices):
        want = evaluate(M, Q, q)
        got = getattr(gen, name)(q)
        np.testing.assert_allclose(
            got, want[:, :, 0] if name == "G" else want, rtol=0, atol=1e-11, err_msg=name
        )


def test_single_sample_and_broadcasting(batch):
    q, qd, qdd = (x[:5] for x in batch)
    for name, shape in (("A", (6, 6)), ("B", (6, 15)), ("C", (6, 6)), ("G", (6,))):
        f = getattr(gen, name)
        assert f(q[0]).shape == shape and f(q).shape == (5,) + shape
        np.testing.assert_allclose(f(q[0]), f(q)[0], rtol=0, atol=1e-13)
    assert gen.tau(q[0], qd[0], qdd[0]).shape == (6,)
    np.testing.assert_allclose(
        gen.tau(q[0], qd, qdd), gen.tau(np.tile(q[0], (5, 1)), qd, qdd), atol=1e-13
    )
    np.testing.assert_allclose(
        gen.tau(q, qd[0], qdd[:1]),
        RIGID.rne(q, np.tile(qd[0], (5, 1)), np.tile(qdd[0], (5, 1))),
        atol=1e-9,
    )
    np.testing.assert_allclose(
        gen.tau(q[0], qd[0], qdd[0]), RIGID.rne(q[0], qd[0], qdd[0]), atol=1e-9
    )


@pytest.mark.parametrize(
    "args, message",
    [
        ((np.zeros(5), np.zeros(6), np.zeros(6)), r"q must have shape \(6,\)"),
        (
            (np.zeros(6), np.zeros((2, 6)), np.zeros((3, 6))),
            "qdd has 3 samples, expected 1 or 3|qd has 2",
        ),
        ((np.full(6, np.nan), np.zeros(6), np.zeros(6)), "q must be finite"),
    ],
)
def test_generated_rejects_bad_input(args, message):
    with pytest.raises(ValueError, match=message):
        gen.tau(*args)


def test_regeneration_reproduces_the_committed_file():
    """`python -m fruitarm.symbolic.generate` writes exactly the committed file (a few seconds)."""
    assert generate.source() == generate.TARGET.read_text()


def test_generate_check_command():
    out = subprocess.run(
        [sys.executable, "-m", "fruitarm.symbolic.generate", "--check"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "up to date" in out.stdout


def test_operation_counts_fall_at_each_step():
    counts = codegen.op_counts(sy.armstrong(PUMA))
    assert counts["cse"] < counts["nested"] < counts["form"] < counts["expanded"]
    header = generate.TARGET.read_text().split('"""')[1]
    assert f"cse {counts['cse']}" in header and f"expanded {counts['expanded']}" in header
    assert f"tau {counts['tau']}" in header


def test_straight_line_tau_drops_what_the_torques_do_not_need():
    """Joint 1 (vertical axis) and the symmetric wrist link 6 need no sine or cosine; a wrist
    link that is not symmetric keeps its angle, and the code still equals rne."""
    assert gen.TAU_ANGLES == ((1,), (2,), (3,), (4,))
    assert straight.symmetric_last(as_table(RIGID))
    I = RIGID.link_inertia.copy()
    I[5, 0, 0] *= 2.0
    lop = RIGID.replace(link_inertia=I)
    stmts, joints = straight.tau_statements(as_table(lop))
    assert not straight.symmetric_last(as_table(lop)) and joints == [1, 2, 3, 4, 5]
    ns = {}
    exec(
        "def f("
        + ", ".join(f"{x}{j + 1}" for j in joints for x in "sc")
        + ", u, w):\n"
        + "    u0, u1, u2, u3, u4, u5 = u\n    w0, w1, w2, w3, w4, w5 = w\n"
        + "\n".join(straight.print_lines(stmts, {f"tau{j}" for j in range(6)}))
        + "\n    return [tau0, tau1, tau2, tau3, tau4, tau5]\n",
        ns,
    )
    q, qd, qdd = states(6, 50, seed=24)
    trig = [f(q[:, j]) for j in joints for f in (np.sin, np.cos)]
    got = np.stack(ns["f"](*trig, list(qd.T.copy()), list(qdd.T.copy())), axis=1)
    np.testing.assert_allclose(got, lop.rne(q, qd, qdd), rtol=0, atol=1e-9)
    assert straight.op_count(stmts) < codegen.op_counts(sy.armstrong(PUMA))["cse"]


def _load(path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_codegen_for_a_general_arm(tmp_path):
    """Any numeric revolute D-H arm: twists off quarter turns, offsets, two parallel joints."""
    r = fa.dh_robot(
        alpha=[0.3, 0.0, -math.pi / 2, 1.1],
        a=[0.1, 0.5, 0.2, 0.05],
        d=[0.3, 0.02, 0.0, 0.1],
        offset=[0.2, -0.4, math.pi / 2, 0.0],
        mass=[3.0, 2.0, 1.5, 0.5],
        com=[(0.01, 0.02, -0.05), (-0.2, 0.0, 0.03), (0.0, 0.05, 0.1), (0.0, 0.0, 0.02)],
        inertia=[
            [0.1, 0.2, 0.15, 0.01, -0.02, 0.005],
            [0.05, 0.3, 0.3, 0, 0, 0.01],
            [0.02, 0.02, 0.01, 0.001, 0, 0],
            [0.001, 0.001, 0.002, 0, 0, 0],
        ],
        gravity=[0.5, -1.0, -9.7],
    )
    path = tmp_path / "arm4.py"
    path.write_text(codegen.module_source(sy.armstrong(r), title="test arm", source="test"))
    mod = _load(path)
    q, qd, qdd = states(4, 200, seed=22)
    np.testing.assert_allclose(mod.tau(q, qd, qdd), r.rne(q, qd, qdd), rtol=0, atol=1e-9)
    np.testing.assert_allclose(mod.A(q), r.inertia(q), rtol=0, atol=1e-9)
    assert mod.ANGLES[:3] == ((0,), (1,), (1, 2))  # joints 2 and 3 are parallel (alpha2 = 0)


def test_codegen_for_a_constant_inertia_arm(tmp_path):
    """One joint about the vertical: constant A, no gravity torque, no angle used at all."""
    r = fa.dh_robot(alpha=[0.0], a=[0.5], d=[0.0], mass=[2.0], inertia=[[0, 0, 0.1, 0, 0, 0]])
    path = tmp_path / "arm1.py"
    path.write_text(codegen.module_source(sy.armstrong(r), title="one joint", source="test"))
    mod = _load(path)
    assert mod.ANGLES == () and mod.A([0.3]).tolist() == [[2.0 * 0.25 + 0.1]]
    q, qd, qdd = states(1, 10, seed=23)
    np.testing.assert_allclose(mod.tau(q, qd, qdd), r.rne(q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(mod.G(q), 0.0)


def test_codegen_needs_a_numeric_revolute_table():
    L = sp.Symbol("L")
    with pytest.raises(ValueError, match="numeric table of revolute joints"):
        codegen.module_source(
            sy.armstrong(sy.dh_table([0, 0], [L, L], [0, 0], mass=[1, 1])), "t", "s"
        )
    with pytest.raises(ValueError, match="form must be one of"):
        codegen.optimise(sy.armstrong(PUMA), form="fourier")
