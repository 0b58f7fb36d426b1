"""The aerodynamics stage: coefficients as named terms, derivatives taken from the expressions."""

from __future__ import annotations

import casadi as ca
import pytest
from conftest import CONDITIONS, deck_path

import symflight as sf
from symflight.aero import build_aerodynamics

DERIVATIVE_PATHS = {
    "CL_alpha": "aero.CL.alpha",
    "CL_q": "aero.CL.q",
    "CL_alphadot": "aero.CL.alphadot",
    "CL_elevator": "aero.CL.elevator",
    "Cm_alpha": "aero.Cm.alpha",
    "Cm_q": "aero.Cm.q",
    "Cm_alphadot": "aero.Cm.alphadot",
    "Cm_elevator": "aero.Cm.elevator",
    "n_V": "propulsion.n_V",
    "n_rho": "propulsion.n_rho",
    "alpha_F": "propulsion.alpha_F",
}


def test_terms_are_the_deck_keys():
    deck = sf.load_deck(deck_path("a310.yaml"))
    aero = build_aerodynamics(deck.numbers)
    assert aero.names == ("CL", "CD", "Cm", "CY", "Cl", "Cn")
    paths = [t.path for c, terms in aero.terms for t in terms if c in ("CL", "CD", "Cm")]
    assert paths == [
        "aero.CL.zero",
        "aero.CL.alpha",
        "aero.CL.elevator",
        "aero.CL.q",
        "aero.CL.alphadot",
        "aero.CD.zero",
        "aero.CD.k1",
        "aero.CD.k2",
        "aero.Cm.zero",
        "aero.Cm.alpha",
        "aero.Cm.elevator",
        "aero.Cm.q",
        "aero.Cm.alphadot",
    ]
    lateral = [t.path for c, terms in aero.terms for t in terms if c == "Cn"]
    assert lateral == [f"aero.Cn.{k}" for k in ("zero", "beta", "p", "r", "aileron", "rudder")]
    assert aero.variables == (
        *("alpha", "elevator", "q_hat", "alphadot_hat"),
        *("beta", "p_hat", "r_hat", "aileron", "rudder"),
    )
    # a deck without lateral data has the longitudinal coefficients only
    bare = [n for n in deck.numbers if not n.startswith(("aero.CY", "aero.Cl", "aero.Cn"))]
    assert build_aerodynamics(bare).names == ("CL", "CD", "Cm")


def test_coefficients_and_an_exact_derivative_of_the_polar():
    """C_D = C_D0 + k1 C_L + k2 C_L²: ∂C_D/∂α = (k1 + 2 k2 C_L) C_Lα, from the expressions."""
    deck = sf.load_deck(deck_path("a310.yaml"), {"aero.CD.k1": 0.01, "aero.CL.zero": 0.1})
    aero = build_aerodynamics(deck.numbers)
    p = deck.numbers
    v = {"alpha": 0.05, "elevator": -0.02, "q_hat": 0.001, "alphadot_hat": 0.002}
    c = {k: float(ca.evalf(e)) for k, e in aero.coefficients(p, v, ("CD", "Cm")).items()}
    assert set(c) == {"CL", "CD", "Cm"}  # C_D's polar needs C_L: evaluated with it
    cl = 0.1 + 4.982 * 0.05 + 0.435 * -0.02 - 0.35 * 0.001 + 0.0 * 0.002
    assert c["CL"] == pytest.approx(cl, rel=1e-15)
    assert c["CD"] == pytest.approx(0.0175 + 0.01 * cl + 0.06 * cl**2, rel=1e-15)
    d = aero.derivatives(p, v, [("CD", "alpha"), ("Cm", "q_hat")])
    assert float(ca.evalf(d[("CD", "alpha")])) == pytest.approx(
        (0.01 + 0.12 * cl) * 4.982, rel=1e-15
    )
    assert float(ca.evalf(d[("Cm", "q_hat")])) == -7.5
    lat = {"beta": 0.1, "p_hat": 0.01, "r_hat": -0.02, "aileron": 0.03, "rudder": -0.04}
    cn = float(ca.evalf(aero.coefficients(p, {**v, **lat}, ("Cn",))["Cn"]))
    assert cn == pytest.approx(
        1.75 * 0.1 - 0.75 * 0.01 - 3.75 * -0.02 - 0.125 * 0.03 - 1 * -0.04, rel=1e-15
    )


@pytest.mark.parametrize("name", sorted(CONDITIONS))
def test_derivative_outputs_equal_the_linear_decks_values(name):
    """For derivative decks the outputs taken by casadi.jacobian are the deck's numbers."""
    model = sf.build_model(sf.load_deck(deck_path(name)))
    op = sf.trim(model, CONDITIONS[name][0])
    out = op.outputs
    for output, path in DERIVATIVE_PATHS.items():
        assert out[output] == pytest.approx(model.param(path), rel=1e-14, abs=1e-15), output
    W = model.param("mass.m") * 9.80665
    assert out["n_alpha"] == pytest.approx(
        out["qbar"] * model.param("geometry.S") * model.param("aero.CL.alpha") / W, rel=1e-14
    )
