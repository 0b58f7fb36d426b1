"""The aerodynamics stage: coefficients as named terms, derivatives taken from the expressions."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import pytest
from conftest import CONDITIONS, deck_path

import symflight as sf
from symflight.physics.aero import build_aerodynamics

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


# ------------------------------------------------------------------ lateral variables
CM = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}\n"


def _with_cm_table(tmp_path, table: str):
    base = Path(deck_path("a310.yaml")).read_text()
    assert CM in base
    block = (
        "  Cm:\n    zero: -0.025\n    alpha: -1.246\n    q: -7.5\n    alphadot: -2.5\n"
        f"    elevator: -1.46\n    tables:\n      t:\n{table}"
    )
    path = tmp_path / "t.yaml"
    path.write_text(base.replace(CM, block))
    return sf.load_deck(path)


@pytest.mark.parametrize(
    "table",
    [
        "        breakpoints: {alpha: [-1, 1]}\n        data: [-0.1, -0.1]\n"
        "        times: {aileron: 1}\n",
        "        breakpoints: {r_hat: [-1, 1]}\n        data: [-0.1, 0.1]\n",
        "        breakpoints: {alpha: [-1, 1], beta: [0, 1]}\n        data: [[0, -0.1], [0, -0.1]]\n"
        "        symmetry: {beta: even}\n",
    ],
    ids=["times-aileron", "of-r_hat", "of-beta"],
)
def test_a_pitching_moment_of_lateral_variables_reads_them_as_zero_in_symmetric_flight(
    tmp_path, table
):
    """A C_m term in δa, r̂ or β (issue 17: internal KeyError in the longitudinal estimate,
    the 6-DOF trim's guess) is 0 in symmetric flight: the longitudinal and the 6-DOF trims
    are the plain deck's (to 1e-12)."""
    deck = _with_cm_table(tmp_path, table)
    plain = sf.load_deck(deck_path("a310.yaml"))
    for model in ("longitudinal", "six_dof"):
        a = sf.trim(sf.build_model(plain, model), {"V": 250.0, "H": 4000.0})
        b = sf.trim(sf.build_model(deck, model), {"V": 250.0, "H": 4000.0})
        assert b.x == pytest.approx(a.x, abs=1e-12) and b.u == pytest.approx(a.u, abs=1e-12)


def test_the_six_dof_model_reads_a_pitching_moment_in_aileron(tmp_path):
    """C_m += -0.1·δa: ∂q̇/∂δa = q̄ S c (-0.1)/I_yy more than the plain deck's (the other
    terms of q̇ — (I_zz − I_xx) p r, I_xz (r² − p²) — are 0 and flat at the trim)."""
    table = "        breakpoints: {alpha: [-1, 1]}\n        data: [-0.1, -0.1]\n"
    deck = _with_cm_table(tmp_path, table + "        times: {aileron: 1}\n")
    plain = sf.load_deck(deck_path("a310.yaml"))
    lins = [
        sf.linearize(sf.trim(sf.build_model(d, "six_dof"), {"V": 250.0, "H": 4000.0}))
        for d in (plain, deck)
    ]
    q, da = lins[0].state_names.index("q"), lins[0].input_names.index("aileron")
    qbar = lins[0].operating_point.outputs["qbar"]
    expected = qbar * 260.0 * 6.61 * -0.1 / 9.72e6
    assert lins[1].B[q, da] - lins[0].B[q, da] == pytest.approx(expected, rel=1e-12)
