"""Modes: labels from eigenvector content, second-order figures, modal decomposition."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import CONDITIONS, deck_path
from scipy.linalg import expm

import symflight as sf
from symflight.modes import second_order


def _lin(name, condition, overrides=None, states=None):
    op = sf.trim(sf.build_model(sf.load_deck(deck_path(name), overrides or {})), condition)
    return sf.linearize(op, states=states)


CASES = [(name, cond) for name, conds in CONDITIONS.items() for cond in conds]


@pytest.mark.parametrize(("name", "condition"), CASES)
def test_labels_and_figures(name, condition):
    lin = _lin(name, condition)
    found = {m.name: m for m in sf.modes(lin)}
    assert list(found) == ["short_period", "phugoid", "height"]
    sp, ph, h = found["short_period"], found["phugoid"], found["height"]
    assert sp.oscillatory and ph.oscillatory and not h.oscillatory
    # short period is made of q and alpha, phugoid of V and gamma, height of H
    assert sp.participation["q"] + sp.participation["alpha"] > 0.8
    assert ph.participation["V"] + ph.participation["gamma"] > 0.5
    assert h.participation["H"] > 0.5
    for m in (sp, ph):
        lam = m.eigenvalues[0]
        assert lam.imag > 0 and m.eigenvalues[1] == lam.conjugate()
        assert m.wn == pytest.approx(abs(lam), rel=1e-14)
        assert m.zeta == pytest.approx(-lam.real / abs(lam), rel=1e-14)
        assert m.period == pytest.approx(2 * math.pi / (m.wn * math.sqrt(1 - m.zeta**2)), rel=1e-12)
        assert m.settling_time == pytest.approx(4.6 / (m.zeta * m.wn), rel=1e-12)
        assert m.time_to_half == pytest.approx(math.log(2) / (m.zeta * m.wn), rel=1e-12)
    assert sum(sp.participation.values()) == pytest.approx(1.0, rel=1e-12)
    # every eigenvalue of A is in exactly one mode
    eigs = sorted(np.linalg.eigvals(lin.A), key=lambda e: (e.real, e.imag))
    ours = sorted(
        (e for m in found.values() for e in m.eigenvalues), key=lambda e: (e.real, e.imag)
    )
    np.testing.assert_allclose(ours, eigs, rtol=1e-12)


def test_a310_golden_modes():
    found = {m.name: m for m in sf.modes(_lin("a310.yaml", {"V": 250, "H": 4000}))}
    assert found["short_period"].wn == pytest.approx(2.578309, rel=1e-6)
    assert found["short_period"].zeta == pytest.approx(0.4475041, rel=1e-6)
    assert found["phugoid"].period == pytest.approx(112.45, rel=1e-4)
    assert found["height"].eigenvalues[0].real == pytest.approx(-0.00235019, rel=1e-5)


def test_state_order_and_subset():
    lin = _lin("a310.yaml", {"V": 250, "H": 4000}, states="V,gamma,q,H,alpha")
    assert lin.state_names == ("V", "gamma", "q", "H", "alpha")
    ref = _lin("a310.yaml", {"V": 250, "H": 4000})
    perm = [ref.state_names.index(n) for n in lin.state_names]
    np.testing.assert_array_equal(lin.A, ref.A[np.ix_(perm, perm)])
    assert [m.name for m in sf.modes(lin)] == ["short_period", "phugoid", "height"]
    four = _lin("a310.yaml", {"V": 250, "H": 4000}, states=["V", "gamma", "q", "alpha"])
    assert [m.name for m in sf.modes(four)] == ["short_period", "phugoid"]
    six = _lin("a310.yaml", {"V": 250, "H": 4000}, states=["V", "gamma", "q", "alpha", "H", "x"])
    found = {m.name: m for m in sf.modes(six)}
    assert found["range"].eigenvalues == (0j,) and found["range"].wn is None


def test_overdamped_and_unstable_short_period_still_labelled():
    # a very large pitch damping splits the short period into two real roots
    lin = _lin("mirage.yaml", {"V": 200, "H": 3000}, {"aero.Cm.q": -40, "aero.Cm.alphadot": -10})
    sp = next(m for m in sf.modes(lin) if m.name == "short_period")
    assert not sp.oscillatory and len(sp.eigenvalues) == 2
    assert sp.zeta > 1 and sp.stable
    # a positive C_m_alpha (CG behind the neutral point) diverges
    lin = _lin("a310.yaml", {"V": 250, "H": 4000}, {"aero.Cm.alpha": 0.3})
    sp = next(m for m in sf.modes(lin) if m.name == "short_period")
    assert not sp.stable and sp.time_to_double is not None and sp.settling_time is None


def test_statically_unstable_third_oscillatory_mode():
    """C_m_alpha > 0: the short period is a fast subsidence plus a divergence, and the
    phugoid and height mode merge into one oscillation — still called the phugoid."""
    lin = _lin("a310.yaml", {"V": 250, "H": 4000}, {"aero.Cm.alpha": 0.2})
    found = {m.name: m for m in sf.modes(lin)}
    assert list(found) == ["short_period", "phugoid", "height"]
    sp, ph = found["short_period"], found["phugoid"]
    assert not sp.oscillatory and len(sp.eigenvalues) == 2
    assert sorted(e.real for e in sp.eigenvalues) == pytest.approx([-2.2676, 0.11952], rel=1e-4)
    assert not sp.stable and sp.wn is None and sp.time_to_double == pytest.approx(5.799, rel=1e-3)
    assert ph.oscillatory and ph.stable and ph.period == pytest.approx(50.83, rel=1e-3)


def test_second_order_real_root():
    fig = second_order([-0.5 + 0j])
    assert fig["wn"] == 0.5 and fig["zeta"] == 1.0 and fig["period"] is None
    assert fig["time_to_half"] == pytest.approx(math.log(2) / 0.5)
    fig = second_order([0.2 + 0j])
    assert fig["zeta"] == -1.0 and fig["time_to_double"] == pytest.approx(math.log(2) / 0.2)


def test_modal_decomposition_reproduces_free_response():
    lin = _lin("a310.yaml", {"V": 250, "H": 4000})
    x0 = {"alpha": math.radians(2), "V": 3.0}
    t = np.linspace(0, 300, 61)
    resp = sf.modal_response(lin, x0, t)
    vec = np.array([x0.get(n, 0.0) for n in lin.state_names])
    exact = np.array([expm(lin.A * ti) @ vec for ti in t])
    np.testing.assert_allclose(resp.total, exact, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(sum(resp.by_mode.values()), resp.total, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(resp.total[0], vec, atol=1e-12)
    assert set(resp.by_mode) == {"short_period", "phugoid", "height"}


def test_state_space_conversions():
    lin = _lin("vant.yaml", {"V": 33, "H": 30})
    ss = lin.to_scipy()
    np.testing.assert_array_equal(ss.A, lin.A)
    control = pytest.importorskip("control")
    sys = lin.to_control()
    assert isinstance(sys, control.StateSpace)
    assert list(sys.state_labels) == list(lin.state_names)
    assert list(sys.input_labels) == ["throttle", "elevator"]
    np.testing.assert_allclose(
        np.sort_complex(sys.poles()), np.sort_complex(lin.eigenvalues()), rtol=1e-10
    )
