"""fruitarm.thesis.agreement: the appendix's agreement numbers are small for the right reference
and
large for a wrong one; the timing helpers measure what they claim."""

import time

import numpy as np
import pytest

import fruitarm as fa
from fruitarm.thesis import agreement as v


@pytest.mark.parametrize("params", ["thesis", "consensus"])
def test_agreement_with_pinocchio(params):
    out = v.pinocchio_agreement(fa.puma560(params), N=300, rng=11)
    assert list(out) == list(v.QUANTITIES)
    assert max(out.values()) < 1e-9, out


def test_agreement_detects_a_different_model():
    puma = fa.puma560()
    heavier = puma.replace(mass=puma.mass * 1.05)
    out = v.pinocchio_agreement(puma, N=50, rng=1, reference=heavier)
    assert out["fkine"] < 1e-12 and out["jacob0"] < 1e-12  # same kinematics
    for k in ("rne, rigid links", "rne, with motor inertia", "gravload", "inertia", "accel"):
        assert out[k] > 1e-3, k
    with pytest.raises(ValueError, match="reference must have 6 joints"):
        v.pinocchio_agreement(puma, N=5, reference=fa.dh_robot([0], [1.0], [0]))


def test_symbolic_closed_form_agrees_and_checks_its_robot():
    out = v.symbolic_agreement(N=300, rng=2)
    assert set(out) == {"tau", "A", "G"} and max(out.values()) < 1e-9
    puma = fa.puma560()
    other = v.symbolic_agreement(N=20, rng=2, robot=puma.replace(mass=puma.mass * 1.1))
    assert other["tau"] > 1e-3 and other["G"] > 1e-3


def test_random_states_are_seeded():
    a = v.random_states(3, 4, 9)
    b = v.random_states(3, 4, np.random.default_rng(9))
    assert all(np.array_equal(x, y) for x, y in zip(a, b)) and a[0].shape == (4, 3)
    assert np.all(np.abs(a[0]) <= np.pi)
    with pytest.raises(ValueError, match="N must be a positive"):
        v.random_states(3, 0)


def test_timing_helpers_measure_wall_time():
    """The best-of timer measures at least the time a call sleeps (a lower bound only: nothing
    asserts how fast anything is), and both tables time what they name."""
    assert v._best(lambda: time.sleep(0.02), 2) >= 0.02
    t = v.pinocchio_timing(fa.puma560(), N=20, rng=0, repeat=1)
    assert set(t) == {"fkine", "rne", "gravload", "inertia", "accel"}
    c = v.closed_form_timing(N=20, rng=0, repeat=1)
    assert set(c) == {"tau", "A"}
    with pytest.raises(ValueError, match="repeat must be"):
        v.pinocchio_timing(fa.puma560(), N=5, repeat=0)
