"""Modes: labels from eigenvector content, second-order figures, modal decomposition."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import CONDITIONS, deck_path
from scipy.linalg import expm

import symflight as sf
from symflight.analysis import modal
from symflight.analysis.linear import LinearModel
from symflight.analysis.modes import IMAG_TOL, second_order
from symflight.analysis.spectrum import eigen
from symflight.physics.eom import ModeFamily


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


def _reference_second_order(eigs):
    """The scalar figures as symflight computed them before the array implementation."""
    re = [e.real for e in eigs]
    slow = min(eigs, key=lambda e: abs(e.real))
    out = dict.fromkeys(modal.FIGURES)
    if len(eigs) == 2 and abs(eigs[0].imag) > 1e-9:
        wn = abs(eigs[0])
        out["wn"], out["zeta"] = wn, -eigs[0].real / wn
        out["period"] = 2.0 * math.pi / abs(eigs[0].imag)
    elif len(eigs) == 2:
        if re[0] * re[1] > 0:
            wn = math.sqrt(re[0] * re[1])
            out["wn"], out["zeta"] = wn, -(re[0] + re[1]) / (2.0 * wn)
    elif abs(re[0]) > 0.0:
        out["wn"], out["zeta"] = abs(re[0]), -math.copysign(1.0, re[0])
    if max(re) < 0:
        out["settling_time"] = 4.6 / -slow.real
        out["settling_time_5pct"] = math.log(20.0) / -slow.real  # (added with issue 9)
        out["settling_time_2pct"] = math.log(50.0) / -slow.real
        out["time_to_half"] = math.log(2.0) / -slow.real
    elif slow.real > 0 or max(re) > 0:
        out["time_to_double"] = math.log(2.0) / max(re)
    return out


def _roots(rng, n):
    """Single roots, real pairs and complex pairs of every sign, zeros included."""
    cases = []
    for _ in range(n):
        re, im = rng.normal(size=2) * 10.0 ** rng.uniform(-4, 2, size=2)
        kind = rng.integers(5)
        if kind == 0:
            cases.append([complex(re, im), complex(re, -im)])
        elif kind == 1:
            cases.append([complex(re), complex(im)])
        elif kind == 2:
            cases.append([complex(re)])
        elif kind == 3:
            cases.append([complex(rng.choice([0.0, re])), complex(rng.choice([0.0, im]))])
        else:
            cases.append([complex(re, 1e-10), complex(re, -1e-10)])
    return cases + [[0j], [0j, 0j], [1j, -1j], [-0.0 + 0j]]


def test_second_order_is_the_one_mode_case_of_mode_figures():
    cases = _roots(np.random.default_rng(4), 2000)
    e0 = np.array([c[0] for c in cases])
    e1 = np.array([c[-1] for c in cases])
    count = np.array([len(c) for c in cases])
    arrays = modal.mode_figures(e0, e1, count)
    for m, roots in enumerate(cases):
        scalar = second_order(roots)
        assert scalar == _reference_second_order(roots), roots  # (the same numbers as before)
        for key in modal.FIGURES:
            value = arrays[key][m]
            assert (scalar[key] is None and np.isnan(value)) or scalar[key] == value, (roots, key)
        assert arrays["stable"][m] == all(e.real < 0 for e in roots)
        assert arrays["oscillatory"][m] == any(abs(e.imag) > IMAG_TOL for e in roots)
    absent = modal.mode_figures(np.array([np.nan + 0j]), np.array([np.nan + 0j]), np.array([0]))
    assert all(np.isnan(absent[k][0]) for k in modal.FIGURES)
    assert not absent["stable"][0] and not absent["oscillatory"][0]
    with pytest.raises(ValueError, match="one or two roots"):
        second_order([-1 + 0j, -2 + 0j, -3 + 0j])


def _unit_lin(A, names):
    n = len(names)
    return LinearModel(A, np.zeros((n, 1)), names, ("u",), ("",) * n, ("",), None)


def test_one_labelling_for_one_point_and_for_a_stack():
    """label() on a stack gives, row by row, what it gives each matrix alone (N = 1), and
    modes() takes its families from it."""
    names = ("V", "gamma", "q", "alpha", "H", "x")
    fams = sf.eom.get("longitudinal").mode_families
    rng = np.random.default_rng(8)
    A = rng.normal(size=(200, 6, 6)) * rng.choice([0.01, 1, 10], size=(200, 1, 6))
    A[:20] = np.round(A[:20])  # repeated and defective roots: the step-by-step path
    lam, _, P = eigen(A)
    whole = modal.label(lam, P, names, fams)
    for k in range(len(A)):
        alone = modal.label(lam[k : k + 1], P[k : k + 1], names, fams)
        for a, b in zip(alone, whole, strict=True):
            assert np.array_equal(a[0], b[k], equal_nan=True)
        found = {m.name: m for m in sf.modes(_unit_lin(A[k], names), fams)}
        for fi, f in enumerate(fams):
            roots = whole.roots[k, fi, : whole.count[k, fi]]
            mode = found.get(f.name)
            assert (mode is None) == (len(roots) == 0)
            if mode is not None:
                assert mode.eigenvalues == tuple(complex(lam[k, i]) for i in roots)
        assert sum(n.startswith("mode_") for n in found) == whole.unlabelled[k]
        if k < 20:  # (exact ties between families are broken by their order)
            continue
        # the families in another order (fewest states first): the same modes
        again = {m.name: m for m in sf.modes(_unit_lin(A[k], names), fams[::-1])}
        assert {n: m.eigenvalues for n, m in again.items()} == {
            n: m.eigenvalues for n, m in found.items()
        }


def test_families_are_declared_objects():
    lin = _lin("a310.yaml", {"V": 250, "H": 4000})
    default = sf.modes(lin)
    fams = lin.operating_point.model.spec.mode_families
    assert all(isinstance(f, ModeFamily) for f in fams)
    assert [m.to_dict() for m in sf.modes(lin, list(fams))] == [m.to_dict() for m in default]
    # a family of its own: only the height mode is named, the rest are numbered
    only = sf.modes(lin, (ModeFamily("alt", "altitude", ("H",), 1),))
    assert [m.name for m in only] == ["mode_1", "mode_2", "alt"]
    with pytest.raises(ValueError, match="capacity 3"):
        sf.modes(lin, (ModeFamily("big", "big", ("V",), 3),))


def test_batch_modes_edge_shapes():
    names = ("V", "gamma", "q", "alpha", "H")
    fams = sf.eom.get("longitudinal").families_for(names)
    empty = modal.batch_modes(np.zeros((0, 5, 5)), names, fams)
    assert empty["eigenvalues"].shape == (0, 5) and empty["short_period.wn"].shape == (0,)
    A = np.random.default_rng(1).normal(size=(3, 5, 5))
    none = modal.batch_modes(A, names, ())
    assert list(none) == ["eigenvalues", "unlabelled"] and (none["unlabelled"] > 0).all()
    one = modal.batch_modes(np.array([[[-2.0]]]), ("H",), fams)
    assert one["height.e1"][0] == -2.0 and one["height.wn"][0] == 2.0
    assert one["short_period.count"][0] == 0 and np.isnan(one["short_period.e1"][0].real)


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


def test_settling_times_name_their_envelope():
    """4.6/(ζω_n) is the 1 % envelope (ln 100); the 5 % and 2 % ones are ln 20 and ln 50."""
    fig = second_order([complex(-0.5, 2.0), complex(-0.5, -2.0)])
    assert fig["settling_time"] == pytest.approx(4.6 / 0.5, rel=1e-15)
    assert fig["settling_time_5pct"] == pytest.approx(math.log(20) / 0.5, rel=1e-15)
    assert fig["settling_time_2pct"] == pytest.approx(math.log(50) / 0.5, rel=1e-15)
    assert math.log(100) == pytest.approx(4.6, abs=0.006)  # why 4.6 is the 1 % figure
    # the envelope e^(σt) really is at 5 % after ln 20/|σ|
    assert math.exp(-0.5 * fig["settling_time_5pct"]) == pytest.approx(0.05, rel=1e-14)
    unstable = second_order([complex(0.1, 1.0), complex(0.1, -1.0)])
    assert unstable["settling_time_5pct"] is None and unstable["settling_time_2pct"] is None


def test_mode_fields_in_the_order_modes_builds_them():
    """modes() builds Mode objects positionally: name, eigenvalues, the FIGURES, stable,
    oscillatory, participation, shape, ratios."""
    import dataclasses

    names = tuple(f.name for f in dataclasses.fields(sf.Mode))
    assert names == (
        "name",
        "eigenvalues",
        *modal.FIGURES,
        "stable",
        "oscillatory",
        "participation",
        "shape",
        "ratios",
    )


def test_a_pitch_divergence_is_the_short_period_not_the_phugoid():
    """Issue 17: C_mq = +50 made λ = 4.78 (q 87 %, V and γ 0.03 %) half of the 'phugoid'.

    A real root almost wholly made of a family's states competes with the oscillatory pairs
    for that family (modal.DOMINANT): the short period is the pitch divergence 4.78 and the
    slow root 0.111, the phugoid the 55 s oscillation."""
    lin = _lin("a310.yaml", {"V": 250.0, "H": 4000.0}, {"aero.Cm.q": 50.0})
    found = {m.name: m for m in sf.modes(lin)}
    assert list(found) == ["short_period", "phugoid", "height"]
    sp, ph = found["short_period"], found["phugoid"]
    assert sorted(e.real for e in sp.eigenvalues) == pytest.approx([0.1112691, 4.780576], rel=2e-5)
    assert sp.participation["q"] > 0.85 and not sp.stable
    assert ph.oscillatory and ph.period == pytest.approx(55.08, abs=0.01)
    assert ph.zeta == pytest.approx(0.8177, abs=1e-4)
    # no root faster than 1 1/s is called the phugoid
    assert max(abs(e) for e in ph.eigenvalues) < 0.2


def test_a_family_takes_no_root_its_states_barely_touch():
    """modal.MIN_SCORE: a root with 1 % of its participation in a family's states is left
    unlabelled even where that family has room."""
    fams = (ModeFamily("fast", "fast", ("a",), 1, kind="real"),)
    lam = np.array([[-3.0 + 0j, -1.0 + 0j]])
    P = np.array([[[0.99, 0.01], [0.01, 0.99]]])  # states a, b × roots
    got = modal.label(lam, P, ("a", "b"), fams)
    assert got.count.tolist() == [[1]] and got.roots[0, 0, 0] == 0
    P2 = np.array([[[0.01, 0.04], [0.99, 0.96]]])  # a holds 1 % and 4 %: neither is "fast"
    got = modal.label(lam, P2, ("a", "b"), fams)
    assert got.count.tolist() == [[0]] and got.unlabelled.tolist() == [2]
    assert modal.MIN_SCORE == 0.05 and modal.DOMINANT == 0.8
