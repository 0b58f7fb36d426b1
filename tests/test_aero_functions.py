"""Named functions (``aero.functions``): dimensionless sums of terms evaluated before the
coefficients, each a variable of the terms after it (``times``, table breakpoints).

Checked against hand computations (numpy's ``np.interp`` for the clamped tables), against
the same deck with the functions' values folded into the coefficients' numbers (the trims
agree to rounding), through ``--set`` and the sensitivities, and a table of exact one-line
messages for bad functions through ``symflight trim``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import ROOT

import symflight as sf
from symflight.analysis.aero_values import aero_point, term_values
from symflight.analysis.sensitivity import sensitivities
from symflight.cli import main
from symflight.io.deck import load_deck_text

BASE = (ROOT / "aircraft" / "a310.yaml").read_text()
CL_LINE = "  CL: {zero: 0, alpha: 4.982, q: -0.35, elevator: 0.435}\n"
CD_LINE = "  CD: {zero: 0.0175, k1: 0, k2: 0.06}\n"

H_B = [0.0, 0.5, 1.0]
K_CL = [1.2, 1.05, 1.0]
K_CM = [0.8, 0.9, 1.0]  # a table of the function kCDge (dimensionless breakpoints)

FUNCTIONS = f"""\
  functions:
    kCLge:
      terms:
        ge: {{table: {{breakpoints: {{h_b_mac: {H_B}}}, data: {K_CL}, clamp: true}}}}
    kCDge:
      terms:
        base: {{value: 0.5}}
        ge: {{value: 0.5, times: {{kCLge: 1}}}}
"""
CL_BLOCK = """\
  CL:
    zero: 0
    q: -0.35
    elevator: 0.435
    terms:
      lift: {value: 4.982, times: {alpha: 1, kCLge: 1}}
"""
CD_BLOCK = """\
  CD:
    zero: 0.0175
    terms:
      polar: {value: 0.06, times: {CL_squared: 1, kCDge: 1}}
"""
CM_TERMS = (
    f"    terms:\n      ge: {{table: {{breakpoints: {{kCDge: {[0.9, 1.0, 1.1]}}}, "
    f"data: {K_CM}, clamp: true}}, times: {{alpha: 1}}}}\n"
)
CM_LINE = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}\n"
CM_BLOCK = (
    "  Cm:\n    zero: -0.025\n    alpha: -1.246\n    q: -7.5\n    alphadot: -2.5\n"
    "    elevator: -1.46\n" + CM_TERMS
)
HELD = "  h_b_mac: {min: 0, max: 100, value: 10}\n"


def deck_text(cm: bool = True) -> str:
    """The A310 with ground-effect functions of a held height (kCLge, kCDge = (1 + kCLge)/2)
    in C_L, C_D's polar and (a table of kCDge) C_m."""
    text = BASE.replace(CL_LINE, FUNCTIONS + CL_BLOCK).replace(CD_LINE, CD_BLOCK)
    if cm:
        text = text.replace(CM_LINE, CM_BLOCK)
    text = text.replace(
        "  rudder: {min: -25 deg, max: 25 deg}\n", "  rudder: {min: -25 deg, max: 25 deg}\n" + HELD
    )
    assert HELD in text and FUNCTIONS in text
    return text


def folded_text(h: float, cm: bool = True, k_cl: float | None = None) -> str:
    """The plain A310 with the functions' values at height h (or k_CL) folded into the
    numbers."""
    k_cl = float(np.interp(h, H_B, K_CL)) if k_cl is None else k_cl
    k_cd = 0.5 + 0.5 * k_cl
    k_cm = float(np.interp(k_cd, [0.9, 1.0, 1.1], K_CM))
    text = BASE.replace(
        CL_LINE, f"  CL: {{zero: 0, alpha: {4.982 * k_cl!r}, q: -0.35, elevator: 0.435}}\n"
    )
    text = text.replace(CD_LINE, f"  CD: {{zero: 0.0175, k1: 0, k2: {0.06 * k_cd!r}}}\n")
    return text.replace("alpha: -1.246,", f"alpha: {-1.246 + k_cm!r},") if cm else text


@pytest.fixture(scope="module")
def deck():
    return load_deck_text(deck_text(), "ge.yaml")


@pytest.mark.parametrize("h", [0.0, 0.2, 0.75, 1.0, 3.0])
def test_the_functions_and_terms_against_a_hand_computation(deck, h):
    model = sf.build_model(deck, "six_dof")
    state = {"V": 230.0, "alpha": 0.07, "beta": 0.03, "q": 0.02, "H": 3000.0}
    controls = {"elevator": -0.04, "throttle": 0.6, "h_b_mac": h}
    terms = term_values(model, state, controls)
    k_cl = float(np.interp(h, H_B, K_CL))  # clamped beyond 1
    k_cd = 0.5 + 0.5 * k_cl
    assert terms["aero.functions.kCLge"] == pytest.approx(k_cl, rel=1e-15)
    assert terms["aero.functions.kCLge.terms.ge"] == pytest.approx(k_cl, rel=1e-15)
    assert terms["aero.functions.kCDge.terms.base"] == 0.5
    assert terms["aero.functions.kCDge.terms.ge"] == pytest.approx(0.5 * k_cl, rel=1e-15)
    assert terms["aero.functions.kCDge"] == pytest.approx(k_cd, rel=1e-15)
    assert terms["aero.CL.terms.lift"] == pytest.approx(4.982 * 0.07 * k_cl, rel=1e-14)
    cl = terms["aero.CL"]
    outputs = model.output_values(model.state_vector(state), model.control_vector(controls))
    q_hat = 0.02 * 6.61 / 250.0  # the A310's q̂ = q·c/V_ref
    assert cl == pytest.approx(
        4.982 * 0.07 * k_cl - 0.35 * q_hat - 0.04 * 0.435, rel=1e-13
    )  # (C_Lα̇ = 0)
    assert cl == pytest.approx(outputs["CL"], rel=1e-14)
    assert terms["aero.CD.terms.polar"] == pytest.approx(0.06 * cl**2 * k_cd, rel=1e-13)
    k_cm = float(np.interp(k_cd, [0.9, 1.0, 1.1], K_CM))  # a table of a function
    assert terms["aero.Cm.terms.ge"] == pytest.approx(k_cm * 0.07, rel=1e-14)
    assert terms["aero.Cm"] == pytest.approx(outputs["Cm"], rel=1e-14)


@pytest.mark.parametrize(
    ("h", "model_name"), [(0.3, "longitudinal"), (0.3, "six_dof"), (10.0, "six_dof")]
)
def test_a_deck_with_functions_trims_as_the_folded_deck(deck, h, model_name):
    ge = sf.trim(sf.build_model(deck, model_name), V=120.0, H=500.0, h_b_mac=h)
    plain = sf.trim(
        sf.build_model(load_deck_text(folded_text(h), "f.yaml"), model_name), V=120.0, H=500.0
    )
    for name, value in plain.states.items():
        assert ge.states[name] == pytest.approx(value, rel=1e-11, abs=1e-14), name
    for name, value in plain.controls.items():
        assert ge.controls[name] == pytest.approx(value, rel=1e-11, abs=1e-14), name


def test_set_reaches_a_function_s_numbers(tmp_path, capsys):
    """``--set`` a function's table scale and entry: the trim is the folded deck's with the
    function's value so changed (k_CL(0.2) = 1.14; scaled by 1.1; with data[1] = 1.155:
    1.2 − 0.4·0.045 = 1.182)."""
    path = tmp_path / "ge.yaml"
    path.write_text(deck_text(cm=False))
    argv = ["trim", str(path), "-c", "V=120", "-c", "H=500", "-c", "h_b_mac=20%", "--json"]
    cases = {
        "": 1.14,
        "aero.functions.kCLge.terms.ge.table.scale=1.1": 1.14 * 1.1,
        "aero.functions.kCLge.terms.ge.table.data[1]=1.155": 1.182,
    }
    for setting, k_cl in cases.items():
        assert main([*argv, *(("--set", setting) if setting else ())]) == 0
        alpha = json.loads(capsys.readouterr().out)["trim"]["states"]["alpha"]
        folded = load_deck_text(folded_text(0.2, cm=False, k_cl=k_cl), "folded.yaml")
        want = sf.trim(sf.build_model(folded), V=120.0, H=500.0).states["alpha"]
        assert alpha == pytest.approx(want, rel=1e-10), setting


def test_sensitivities_reach_a_function_s_numbers(deck):
    """Exact d(trim α)/dp for a function's value and table scale, against central
    differences of decks with the value set."""
    op = sf.trim(sf.build_model(deck), V=120.0, H=500.0, h_b_mac=0.2)
    paths = ["aero.functions.kCDge.terms.base.value", "aero.functions.kCLge.terms.ge.table.scale"]
    found = sensitivities(op, wrt=paths)
    step = 1e-6
    for k, path in enumerate(paths):
        value = op.model.param(path)
        alpha = [
            sf.trim(
                sf.build_model(deck.with_overrides({path: value + s * step})),
                V=120.0,
                H=500.0,
                h_b_mac=0.2,
            ).states["alpha"]
            for s in (1, -1)
        ]
        central = (alpha[0] - alpha[1]) / (2 * step)
        assert found.trim["alpha"][k] == pytest.approx(central, rel=1e-6), path
        assert abs(central) > 1e-4


BAD = [
    (
        "    kCLge:\n",
        "    alpha:\n",
        "aero.functions.alpha: expected a function's name, found 'alpha', which is a variable of the aerodynamics",
    ),
    (
        "    kCLge:\n",
        "    h_b_mac:\n",
        "aero.functions.h_b_mac: expected a function's name, found 'h_b_mac', which is a declared control",
    ),
    (
        "    kCLge:\n",
        "    CL:\n",
        "aero.functions.CL: expected a function's name, found 'CL', which is a coefficient",
    ),
    (
        "    kCLge:\n",
        "    k_2:\n    kCLge:\n",
        "aero.functions.k_2: expected a mapping of keys, found nothing",
    ),
    (
        "    kCLge:\n",
        "    2k: {terms: {a: {value: 1}}}\n    kCLge:\n",
        "aero.functions.2k: expected a function's name (letters, digits and _, starting with a letter), found '2k'",
    ),
    (
        "clamp: true}}\n",
        "clamp: true}, times: {kCDge: 1}}\n",
        "aero.functions.kCDge.terms.ge.times.kCLge: expected functions that do not use themselves, found a cycle: kCLge -> kCDge -> kCLge",
    ),
    (
        "ge: {value: 0.5, times: {kCLge: 1}}",
        "ge: {value: 0.5, times: {kCDge: 1}}",
        "aero.functions.kCDge.terms.ge.times.kCDge: expected functions that do not use themselves, found a cycle: kCDge -> kCDge",
    ),
    (
        "ge: {value: 0.5, times: {kCLge: 1}}",
        "ge: {value: 0.5, times: {CL_squared: 1}}",
        "aero.functions.kCDge.terms.ge.times.CL_squared: expected a variable of the function kCDge, found 'CL_squared' (the functions are evaluated before the coefficients)",
    ),
    (
        "ge: {value: 0.5, times: {kCLge: 1}}",
        "ge: {value: 0.5, times: {kCLge: 0}}",
        "aero.functions.kCDge.terms.ge.times.kCLge: expected a positive integer power (1 to 10), found 0",
    ),
    (
        "        base: {value: 0.5}\n        ge: {value: 0.5, times: {kCLge: 1}}\n",
        "        {}\n",
        "aero.functions.kCDge.terms: expected at least one term, found none",
    ),
    (
        "data: [0.8, 0.9, 1.0], clamp: true}",
        "units: {kCDge: deg}, data: [0.8, 0.9, 1.0], clamp: true}",
        "aero.Cm.terms.ge.table.units.kCDge: expected no unit (the function kCDge is dimensionless), found 'deg'",
    ),
    (
        "lift: {value: 4.982, times: {alpha: 1, kCLge: 1}}",
        "lift: {value: 4.982, times: {alpha: 1, kXge: 1}}",
        "aero.CL.terms.lift.times.kXge: expected a variable of a term of CL: alpha, beta, elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, Mach, H, throttle, h_b_mac, kCLge, kCDge or abs(<variable>); found 'kXge'",
    ),
    (
        "breakpoints: {kCDge:",
        "breakpoints: {kXge:",
        "aero.Cm.terms.ge.table: unknown table variable 'kXge'; expected one of: alpha, beta, elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, Mach, H, throttle, h_b_mac, kCLge, kCDge",
    ),
]


@pytest.mark.parametrize(
    ("old", "new", "message"),
    BAD,
    ids=[m.split(":")[0] + str(i) for i, (_, _, m) in enumerate(BAD)],
)
def test_bad_functions_are_one_line(tmp_path, capsys, old, new, message):
    text = deck_text()
    assert old in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(old, new, 1))
    assert main(["trim", str(path), "-c", "V=120", "-c", "H=500"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert err.startswith(f"symflight: error: {path}:")
    assert err.split(" ", 3)[3] == message


def test_a_set_below_a_function_s_term_names_its_numbers(tmp_path, capsys):
    path = tmp_path / "ge.yaml"
    path.write_text(deck_text())
    argv = ["trim", str(path), "-c", "V=120", "-c", "H=500"]
    assert main([*argv, "--set", "aero.functions.kCLge.terms.ge.foo=1"]) == 2
    assert capsys.readouterr().err.strip() == (
        "symflight: error: --set aero.functions.kCLge.terms.ge.foo: expected a number of "
        "aero.functions.kCLge.terms.ge: its value or its table's scale, found 'foo'"
    )


def test_the_loads_are_the_model_s_forces(deck):
    """aero_point's body force and moment are the model's L, D, Y, M_A, N_A."""
    model = sf.build_model(deck, "six_dof")
    state = {"V": 200.0, "alpha": 0.05, "beta": -0.02, "p": 0.01, "r": -0.02, "H": 2000.0}
    controls = {"elevator": -0.02, "aileron": 0.01, "h_b_mac": 0.4}
    found = aero_point(model, state, controls)
    out = model.output_values(model.state_vector(state), model.control_vector(controls))
    a, b = 0.05, -0.02
    lift, drag, side = out["L"], out["D"], out["Y"]
    x = -drag * math.cos(a) * math.cos(b) - side * math.cos(a) * math.sin(b) + lift * math.sin(a)
    y = -drag * math.sin(b) + side * math.cos(b)
    z = -drag * math.sin(a) * math.cos(b) - side * math.sin(a) * math.sin(b) - lift * math.cos(a)
    np.testing.assert_allclose(found.force, [x, y, z], rtol=1e-13)
    assert found.moment[1] == pytest.approx(out["M_A"], rel=1e-13)
    assert found.moment[2] == pytest.approx(out["N_A"], rel=1e-13)
    assert found.terms["aero.Cl"] * out["qbar"] * 260 * 6.61 == pytest.approx(
        found.moment[0], rel=1e-13
    )


def test_validity_reads_a_function_factor_as_non_zero():
    """A table times a function is checked (the function's value is not a point value: it
    counts as non-zero); a table of a function is not (its breakpoint variable unknown)."""
    from symflight.analysis.validity import validity

    lin = (
        "    tables:\n      lin: {breakpoints: {alpha: [-0.1, 0.0, 0.1]}, "
        "data: [-0.1, 0.0, 0.1], times: {kCLge: 1}}\n"
    )
    text = deck_text().replace(
        "    elevator: 0.435\n    terms:\n", "    elevator: 0.435\n" + lin + "    terms:\n"
    )
    model = sf.build_model(load_deck_text(text, "lin.yaml"))
    values = {"alpha": np.array([0.0]), "h_b_mac": np.array([10.0])}
    texts = [r.text for r in validity(model).records(values, 1)]
    assert texts == [
        "alpha = 0 deg sits on a breakpoint of aero.CL.tables.lin: the Jacobian takes the "
        "slope of the cell above"
    ]


def test_aero_variables_lists_what_the_terms_read(deck):
    from symflight.analysis.aero_values import aero_variables

    names = aero_variables(sf.build_model(deck, "six_dof"))
    assert names[:2] == ("alpha", "beta")
    assert set(names) == {
        "alpha",
        "beta",
        "h_b_mac",
        "elevator",
        "q_hat",
        "alphadot_hat",
        "p_hat",
        "r_hat",
        "aileron",
        "rudder",
    }  # (the functions and CL_squared are computed, not read)
