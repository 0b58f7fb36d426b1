"""The exact-Jacobian check: symbolic A, B against complex-step derivatives of an
independent numpy evaluation of the same equations (≤ 1e-10 relative)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import CONDITIONS, deck_path
from reference_model import complex_step_jacobians, xdot

import symflight as sf

CASES = [(name, cond) for name, conds in CONDITIONS.items() for cond in conds]
OVERRIDES = [{}, {"aero.CL.alphadot": 1.7, "aero.Cm.alphadot": -3.0}, {"aero.rates.factor": 2}]


def _scaled_error(exact: np.ndarray, ref: np.ndarray) -> float:
    """Max over entries of |exact − ref| / max(|ref|, 1e-12·max|row of [A B]|)."""
    return float(np.max(np.abs(exact - ref) / np.maximum(np.abs(ref), 1e-300)))


@pytest.mark.parametrize("overrides", OVERRIDES, ids=["deck", "CL_alphadot", "k=2"])
@pytest.mark.parametrize(("name", "condition"), CASES, ids=[f"{n}-{c}" for n, c in CASES])
def test_jacobians_match_complex_step(name, condition, overrides):
    deck = sf.load_deck(deck_path(name), overrides)
    model = sf.build_model(deck)
    op = sf.trim(model, condition)
    lin = sf.linearize(op, states=list(model.state_names))
    ref_A, ref_B = complex_step_jacobians(op.x, op.u, deck.numbers)
    # the reference dynamics themselves agree with the model's
    np.testing.assert_allclose(
        np.real(xdot(op.x, op.u, deck.numbers)), model.xdot(op.x, op.u), rtol=1e-12, atol=1e-13
    )
    # every entry to 1e-10 relative; entries that are zero in exact arithmetic (e.g. ∂V̇/∂H
    # at a trim with n_rho = 1, where thrust and drag changes cancel) to 1e-10 of their row
    for exact, ref in ((lin.A, ref_A), (lin.B, ref_B)):
        row = np.maximum(np.abs(np.hstack([ref_A, ref_B])).max(axis=1, keepdims=True), 1e-300)
        err = np.abs(exact - ref) / np.maximum(np.abs(ref), 1e-6 * row)
        assert err.max() <= 1e-10, (err.max(), exact, ref)


def test_alphadot_implicit_relation_solved_exactly():
    """With C_Lα̇ ≠ 0, α̇ satisfies its own implicit equation to rounding."""
    deck = sf.load_deck(deck_path("a310.yaml"), {"aero.CL.alphadot": 2.0})
    model = sf.build_model(deck)
    x = model.state_vector({"V": 230.0, "gamma": 0.02, "q": 0.05, "alpha": 0.06, "H": 3000.0})
    u = model.control_vector({"throttle": 0.7, "elevator": -0.03})
    f = model.xdot(x, u)
    out = model.output_values(x, u)
    m = deck["mass.m"]
    T, aF = out["T"], deck["propulsion.alpha_F"]
    # γ̇ = (L + T sin(α + α_F))/(mV) − g cos γ/V, with L built from the α̇ that results
    gdot = (out["L"] + T * np.sin(x[3] + aF)) / (m * x[0]) - 9.80665 * np.cos(x[1]) / x[0]
    assert f[1] == pytest.approx(gdot, rel=1e-13)
    assert f[3] == pytest.approx(x[2] - gdot, rel=1e-12)
    assert out["alphadot"] == pytest.approx(f[3], rel=1e-13)
    # and the term matters: without C_Lα̇ the rates differ
    f0 = sf.build_model(deck.with_overrides({"aero.CL.alphadot": 0})).xdot(x, u)
    assert abs(f0[1] - f[1]) > 1e-4 * abs(f[1])


def test_fd_check_agrees():
    op = sf.trim(sf.build_model(sf.load_deck(deck_path("vant.yaml"))), V=33, H=30)
    from symflight.analysis.checks import fd_check

    diffs, worst = fd_check(sf.linearize(op))
    assert diffs == []
    assert worst < 1e-7


def test_buffered_calls_give_the_functions_numbers_bit_for_bit():
    """model.Buffered (the single point's calls through CasADi's FunctionBuffer): the same
    numbers as a plain call, dense or sparse outputs, from several threads, after pickling;
    and the trim's unrolled start is the step Function called again and again."""
    import pickle
    from concurrent.futures import ThreadPoolExecutor

    from symflight.physics.model import Buffered

    model = sf.build_model(sf.load_deck(deck_path("a310.yaml")))
    problem = model.trim_problem()
    op = sf.trim(model, V=250, H=4000)
    c, p = [250.0, 4000.0, 0.0], model.param_values
    cases = [
        (problem.newton, (np.array([0.05, 0.6, -0.02]), c, p)),
        (model.jacobians, (op.x, op.u, p)),  # sparse outputs
    ]
    for fn, args in cases:
        want = [np.asarray(v) for v in fn(*args)]
        for fast in (Buffered(fn), pickle.loads(pickle.dumps(Buffered(fn)))):
            with ThreadPoolExecutor(4) as pool:
                runs = list(pool.map(lambda _, f=fast, a=args: f(*a), range(16)))
            for got in runs:
                for g, w in zip(got, want, strict=True):
                    assert np.array_equal(g.reshape(w.shape), w)
    lo, hi = model.bounds(problem.spec)
    g, S, X, U = problem.fast_start(c, p, lo, hi)
    z = np.clip(g, lo, hi)
    for k in range(len(S)):
        out, x, u = problem.fast_newton(z, c, p)
        assert np.array_equal(out, S[k]) and np.array_equal(x, X[k]) and np.array_equal(u, U[k])
        z = out[:-1]
    with pytest.raises(ValueError, match="SX Function"):
        Buffered(problem.newton.expand().wrap())
