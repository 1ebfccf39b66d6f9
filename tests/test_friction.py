"""The friction models (fruitarm.friction) and the packed parameter layout (kernels.layout):
what the kernels, the stick-slip integrator and the URDF writer read, written once."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fruitarm as fa
from fruitarm import friction, kernels
from fruitarm.kernels import layout

floats = st.floats(-5.0, 5.0, allow_nan=False)


def _robot(G, B, tcp, tcm, model):
    return fa.dh_robot([0.3], [0.5], [0.1], G=[G], B=[B], Tc=[[tcp, tcm]], friction_model=model)


@settings(max_examples=40, deadline=None)
@given(
    G=floats.filter(lambda g: abs(g) > 1e-3),
    B=st.floats(0, 1),
    tcp=st.floats(0, 1),
    tcm=st.floats(-1, 0),
    qd=floats,
    model=st.sampled_from(sorted(friction.MODELS)),
)
def test_kernel_friction_is_visc_qd_plus_coulomb(G, B, tcp, tcm, qd, model):
    """For every model the compiled friction is ``visc qd + tc(sign qd)`` of its coefficients
    (no Coulomb term within ``QD_REST`` of rest)."""
    robot = _robot(G, B, tcp, tcm, model)
    visc, tc = friction.coefficients(robot)
    rest = friction.QD_REST  # speeds this small are rest for the Coulomb term
    want = visc[0] * qd + (tc[0, 0] if qd > rest else tc[0, 1] if qd < -rest else 0.0)
    assert robot.friction([qd])[0] == pytest.approx(want, rel=1e-12, abs=1e-12)


def test_the_toolbox_models_by_hand():
    G, B, Tc = np.array([-2.0, 3.0]), np.array([0.5, 0.1]), np.array([[0.2, -0.1], [0.3, -0.3]])
    visc, tc = friction.rtb8(G, B, Tc)
    assert visc.tolist() == [-1.0, pytest.approx(0.3)]
    assert tc.tolist() == [[-0.4, 0.2], [pytest.approx(0.9), pytest.approx(-0.9)]]
    visc, tc = friction.rtb9(G, B, Tc)
    assert visc.tolist() == [2.0, pytest.approx(0.9)]
    assert tc.tolist() == [[0.4, -0.2], [pytest.approx(0.9), pytest.approx(-0.9)]]


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(floats, floats), min_size=1, max_size=6))
def test_band_is_ordered_and_holds_both_coulomb_torques(pairs):
    tc = np.array(pairs)
    lo, hi = friction.band(tc)
    assert np.all(lo <= hi)
    assert np.all((lo == tc.min(axis=1)) & (hi == tc.max(axis=1)))


def test_a_new_model_is_one_function(monkeypatch):
    """Registering a model in MODELS is all the kernels, stick-slip and URDF need."""

    def halved(G, B, Tc):
        visc, tc = friction.rtb9(G, B, Tc)
        return visc / 2, tc / 2

    monkeypatch.setitem(friction.MODELS, "half", friction.Model(halved))
    robot = fa.puma560(friction_model="rtb9")
    half = robot.replace(friction_model="half")
    qd = np.linspace(-1, 1, 6)
    np.testing.assert_allclose(half.friction(qd), robot.friction(qd) / 2, rtol=1e-12)
    P = kernels.params(half)[0]
    np.testing.assert_allclose(P[:, layout.VISC], kernels.params(robot)[0][:, layout.VISC] / 2)
    with pytest.raises(ValueError, match="friction_model must be one of"):
        robot.replace(friction_model="nope")


def test_layout_fields_tile_the_row():
    cols = list(layout.COLUMNS.values())
    assert cols[0].start == 0 and cols[-1].stop == layout.NCOL
    assert all(a.stop == b.start for a, b in zip(cols, cols[1:]))
    for name, cols_ in layout.COLUMNS.items():
        assert getattr(layout, name) == cols_.start


@pytest.mark.parametrize("model", sorted(friction.MODELS))
def test_pack_holds_the_robot(model):
    robot = fa.puma560(friction_model=model)
    P = layout.pack(robot)
    C = layout.COLUMNS
    np.testing.assert_array_equal(P[:, C["A"]][:, 0], robot.a)
    np.testing.assert_array_equal(P[:, C["MASS"]][:, 0], robot.mass)
    np.testing.assert_array_equal(P[:, C["COM"]], robot.com)
    np.testing.assert_array_equal(P[:, C["INER"]].reshape(-1, 3, 3), robot.link_inertia)
    np.testing.assert_array_equal(P[:, C["ARM"]][:, 0], robot.armature)
    visc, tc = friction.coefficients(robot)
    np.testing.assert_array_equal(P[:, layout.VISC], visc)
    np.testing.assert_array_equal(P[:, [layout.TCP, layout.TCM]], tc)
