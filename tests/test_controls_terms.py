"""Controls declared by the deck (held in a trim, inputs of B) and coefficients' named terms.

A deck's ``controls:`` may declare a control the model does not solve for (a flap): it is
held at its value, given per run as a flight condition (``-c flap=10deg``), and is a
column of B.  A coefficient's ``terms:`` are named terms, each a value or a table times
powers of the vocabulary's variables (a declared control, ``abs(elevator)``, ``CL_squared``,
``Mach``, ``H`` …), deck numbers like any other.
"""

from __future__ import annotations

import json
import math
import textwrap

import numpy as np
import pytest
from conftest import ROOT

import symflight as sf
from symflight.analysis.sensitivity import sensitivities
from symflight.cli import main
from symflight.errors import StudyError
from symflight.io.deck import load_deck_text
from symflight.io.deckwrite import edit_deck_text
from symflight.study import load_study
from symflight.study.compute import compute_points, context

BASE = (ROOT / "aircraft" / "a310.yaml").read_text()
CL_LINE = "  CL: {zero: 0, alpha: 4.982, q: -0.35, elevator: 0.435}"
CD_LINE = "  CD: {zero: 0.0175, k1: 0, k2: 0.06}"
CM_LINE = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}"
FLAP = math.radians(10)
CONDITION = {"V": 200.0, "H": 3000.0}


def deck_text(
    cl: str = "", cm: str = "", cd: str = "", controls: str = "flap: {min: 0 deg, max: 40 deg}"
) -> str:
    """The A310 deck with named terms added to C_L, C_m, C_D and controls declared."""
    text = BASE
    for line, terms in ((CL_LINE, cl), (CM_LINE, cm), (CD_LINE, cd)):
        assert line in text
        if terms:
            text = text.replace(line, f"{line[:-1]}, terms: {{{terms}}}}}")
    if controls:
        text = text.replace("controls:\n", f"controls:\n  {controls}\n")
    return text


FLAP_CL = "flap: {value: 0.9, times: {flap: 1}}"
FLAP_CM = (
    "flap: {value: -0.1, times: {flap: 1}}, elevator_abs: {value: 0.01, times: {abs(elevator): 1}}"
)
ABS_CM = "elevator_abs: {value: 0.01, times: {abs(elevator): 1}}"


@pytest.fixture(scope="module")
def decks(tmp_path_factory):
    """The flap deck, and the same deck with the flap's terms folded into the zeros at 10°
    (the |δe| term kept in both)."""
    tmp = tmp_path_factory.mktemp("flap")
    flap = tmp / "flap.yaml"
    flap.write_text(deck_text(FLAP_CL, FLAP_CM))
    shifted = tmp / "shifted.yaml"
    text = deck_text(cm=ABS_CM, controls="")
    text = text.replace("CL: {zero: 0,", f"CL: {{zero: {0.9 * FLAP!r},")
    text = text.replace("Cm: {zero: -0.025,", f"Cm: {{zero: {-0.025 - 0.1 * FLAP!r},")
    shifted.write_text(text)
    return flap, shifted


def _same_trim(a, b, tol=1e-10):
    for name in ("alpha", "V", "gamma", "q", "theta", "beta", "phi"):
        if name in a.states:
            assert a.states[name] == pytest.approx(b.states[name], abs=tol), name
    for name in b.controls:
        assert a.controls[name] == pytest.approx(b.controls[name], abs=tol), name


@pytest.mark.parametrize("model", ["longitudinal", "six_dof"])
def test_a_held_flap_trims_as_the_zeros_raised(decks, model):
    flap, shifted = decks
    m_flap = sf.build_model(sf.load_deck(flap), model)
    m_shift = sf.build_model(sf.load_deck(shifted), model)
    a = sf.trim(m_flap, **CONDITION, flap=FLAP)
    b = sf.trim(m_shift, **CONDITION)
    assert a.controls["flap"] == FLAP
    _same_trim(a, b)
    # the flap moved the trim (0.9·10° of lift: about 2° less angle of attack)
    plain = sf.trim(m_flap, **CONDITION)
    assert a.states["alpha"] < plain.states["alpha"] - math.radians(1.5)
    la, lb = sf.linearize(a), sf.linearize(b)
    assert la.input_names[-1] == "flap" and lb.input_names == la.input_names[:-1]
    assert np.allclose(la.A, lb.A, rtol=1e-9, atol=1e-10)
    ea = np.sort_complex(np.linalg.eigvals(la.A))
    eb = np.sort_complex(np.linalg.eigvals(lb.A))
    assert np.allclose(ea, eb, rtol=1e-9, atol=1e-10)


def _central(model, x, u, j, h=1e-6):
    up, down = u.copy(), u.copy()
    up[j] += h
    down[j] -= h
    return (model.xdot(x, up) - model.xdot(x, down)) / (2 * h)


@pytest.mark.parametrize("model", ["longitudinal", "six_dof"])
def test_the_flap_is_a_column_of_b_equal_to_df_dflap(decks, model):
    m = sf.build_model(sf.load_deck(decks[0]), model)
    op = sf.trim(m, **CONDITION, flap=FLAP)
    lin = sf.linearize(op, states=m.state_names)
    j = m.control_names.index("flap")
    column = lin.B[:, lin.input_names.index("flap")]
    expected = _central(m, op.x, op.u, j)
    assert np.allclose(column, expected, rtol=1e-6, atol=1e-8)
    # the flap's lift acts: V̇ (drag through the polar) and q̇ (C_m) both move
    assert abs(column[m.state_names.index("q")]) > 1e-3


def test_the_cli_takes_the_flap_as_a_condition(decks, capsys):
    flap, shifted = decks
    argv = ["-c", "V=200", "-c", "H=3000", "--json"]
    assert main(["trim", str(flap), *argv, "-c", "flap=10deg"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main(["trim", str(shifted), *argv]) == 0
    b = json.loads(capsys.readouterr().out)
    assert a["condition"]["flap"] == pytest.approx(FLAP, rel=1e-15)
    assert a["trim"]["controls"]["flap"] == pytest.approx(FLAP, rel=1e-15)
    for key in ("alpha", "V", "gamma"):
        assert a["trim"]["states"][key] == pytest.approx(b["trim"]["states"][key], abs=1e-10)
    for key in ("throttle", "elevator"):
        assert a["trim"]["controls"][key] == pytest.approx(b["trim"]["controls"][key], abs=1e-10)


def test_an_undeclared_control_is_a_one_line_error(decks, capsys):
    flap = decks[0]
    code = main(["trim", str(flap), "-c", "V=200", "-c", "H=3000", "-c", "slat=3deg"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1
    assert "unknown condition 'slat'" in err
    assert err.rstrip().endswith("(the declared controls: throttle, elevator, flap)")
    with pytest.raises(sf.UsageError, match=r"the declared controls: throttle, elevator, flap\)"):
        sf.trim(sf.build_model(sf.load_deck(flap)), **CONDITION, slat=0.05)


def test_a_flap_outside_its_range_is_refused(decks):
    with pytest.raises(sf.UsageError, match=r"expected a held control flap from 0 deg to 40 deg"):
        sf.trim(sf.build_model(sf.load_deck(decks[0])), **CONDITION, flap=math.radians(50))


def test_the_held_value_is_the_default_and_not_compiled_in(decks, tmp_path):
    flap, _ = decks
    path = tmp_path / "down.yaml"
    path.write_text(
        flap.read_text().replace(
            "flap: {min: 0 deg, max: 40 deg}", "flap: {min: 0 deg, max: 40 deg, value: 10 deg}"
        )
    )
    held = sf.build_model(sf.load_deck(path))
    given = sf.trim(sf.build_model(sf.load_deck(flap)), **CONDITION, flap=FLAP)
    default = sf.trim(held, **CONDITION)
    assert default.condition["flap"] == FLAP
    _same_trim(default, given, tol=0.0)
    assert held.compiled is sf.build_model(sf.load_deck(flap)).compiled  # same structure


def test_set_reaches_a_named_term(decks):
    flap, _ = decks
    m = sf.build_model(sf.load_deck(flap, {"aero.CL.terms.flap.value": 1.0}))
    assert m.param("aero.CL.terms.flap.value") == 1.0
    raised = sf.load_deck(
        decks[1], {"aero.CL.zero": 1.0 * FLAP}
    )  # (the C_m shift of the fixture's shifted deck stays)
    _same_trim(sf.trim(m, **CONDITION, flap=FLAP), sf.trim(sf.build_model(raised), **CONDITION))


STUDY_INPUTS = {
    "grid": "grid:\n  flap: [0 deg, 10 deg]\n",
    "cases": "cases:\n  - {flap: 0 deg}\n  - {flap: 10 deg}\n",
}


@pytest.mark.parametrize("where", list(STUDY_INPUTS))
def test_a_study_over_the_flap_is_two_single_points(decks, tmp_path, where):
    flap, _ = decks
    path = tmp_path / "s.yaml"
    path.write_text(
        f"aircraft: {flap}\n{STUDY_INPUTS[where]}"
        "condition: {V: 200 m/s, H: 3000 m}\noutputs: [trim]\n"
    )
    plan = load_study(path)
    assert "flap" in plan.condition_names
    cols = compute_points(context(plan), 0, plan.n_points)
    model = sf.build_model(sf.load_deck(flap))
    for k, value in enumerate((0.0, FLAP)):
        op = sf.trim(model, **CONDITION, flap=value)
        assert cols["flap"][k] == pytest.approx(value, rel=1e-15)
        for name in ("alpha", "throttle", "elevator"):
            got = cols[name][k]
            want = op.states[name] if name in op.states else op.controls[name]
            assert got == pytest.approx(want, abs=1e-12), name


def test_abs_takes_the_slope_from_above_at_zero(decks):
    """∂|δe|/∂δe at δe = 0 is +1 (documented in symflight.physics.variables)."""
    m = sf.build_model(sf.load_deck(decks[0]))
    op = sf.trim(m, **CONDITION)
    u = op.u.copy()
    u[m.control_names.index("elevator")] = 0.0
    out = m.output_values(op.x, u)
    assert out["Cm_elevator"] == pytest.approx(-1.46 + 0.01, rel=1e-14)
    _, B = m.jacobians(op.x, u, m.param_values)
    column = np.asarray(B)[:, m.control_names.index("elevator")]
    j, h = m.control_names.index("elevator"), 1e-7
    up = u.copy()
    up[j] = h
    forward = (m.xdot(op.x, up) - m.xdot(op.x, u)) / h  # the one-sided slope, from above
    assert np.allclose(column, forward, rtol=1e-5, atol=1e-9)
    below = u.copy()
    below[j] = -h
    backward = (m.xdot(op.x, u) - m.xdot(op.x, below)) / h
    iq = m.state_names.index("q")
    assert abs(column[iq] - backward[iq]) > 1e-4  # (the slope from below differs)


def test_cl_squared_in_drag_is_the_polar_term(tmp_path):
    path = tmp_path / "polar.yaml"
    text = deck_text(cd="polar: {value: 0.06, times: {CL_squared: 1}}", controls="")
    assert "k2: 0.06, terms" in text
    path.write_text(text.replace("k2: 0.06, terms", "k2: 0, terms"))
    a = sf.trim(sf.build_model(sf.load_deck(path)), **CONDITION)
    b = sf.trim(sf.build_model(sf.load_deck(ROOT / "aircraft" / "a310.yaml")), **CONDITION)
    _same_trim(a, b, tol=1e-13)
    assert a.outputs["CD"] == pytest.approx(b.outputs["CD"], rel=1e-14)


def test_mach_and_altitude_as_table_breakpoints_and_times(tmp_path):
    """A C_D table linear in Mach and a C_m table linear in H equal the value terms."""
    tables = tmp_path / "tables.yaml"
    tables.write_text(
        deck_text(
            cd="wave: {table: {breakpoints: {Mach: [0, 1]}, data: [0, 0.01]}}",
            cm="height: {table: {breakpoints: {H: [0, 10000]}, data: [0, 0.001]}, times: {Mach: 1}}",
            controls="",
        )
    )
    values = tmp_path / "values.yaml"
    values.write_text(
        deck_text(
            cd="wave: {value: 0.01, times: {Mach: 1}}",
            cm="height: {value: 1.0e-7, times: {H: 1, Mach: 1}}",
            controls="",
        )
    )
    mt, mv = (sf.build_model(sf.load_deck(p)) for p in (tables, values))
    assert "aero.CD.terms.wave.table.data[1]" in mt.param_names
    a, b = sf.trim(mt, **CONDITION), sf.trim(mv, **CONDITION)
    _same_trim(a, b, tol=1e-12)
    plain = sf.trim(sf.build_model(sf.load_deck(ROOT / "aircraft" / "a310.yaml")), **CONDITION)
    assert a.controls["throttle"] > plain.controls["throttle"] + 0.01  # the wave drag acts


BAD_TERMS = [
    (
        "unknown variable",
        {"cl": "x: {value: 0.1, times: {slat: 1}}"},
        "aero.CL.terms.x.times.slat: expected a variable of a term of CL: alpha, beta, "
        "elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, Mach, H, throttle, "
        "flap or abs(<variable>); found 'slat'",
    ),
    (
        "power 0",
        {"cl": "x: {value: 0.1, times: {flap: 0}}"},
        "aero.CL.terms.x.times.flap: expected a positive integer power (1 to 10), found 0",
    ),
    (
        "neither value nor table",
        {"cl": "x: {times: {flap: 1}}"},
        "aero.CL.terms.x: expected a value or a table, found neither",
    ),
    (
        "both value and table",
        {"cl": "x: {value: 1, table: {breakpoints: {alpha: [0, 1]}, data: [0, 1]}}"},
        "aero.CL.terms.x: expected a value or a table, found both",
    ),
    (
        "CL_squared in CL",
        {"cl": "x: {value: 0.1, times: {CL_squared: 1}}"},
        "aero.CL.terms.x.times.CL_squared: expected a variable of a term of CL, "
        "found 'CL_squared' (C_L² in C_L)",
    ),
    (
        "unknown key of a term",
        {"cm": "x: {valeu: 0.1}"},
        "aero.Cm.terms.x.valeu: unknown key; did you mean 'value'?",
    ),
    (
        "a held control's value outside its range",
        {"controls": "flap: {min: 0 deg, max: 40 deg, value: 50 deg}"},
        "controls.flap.value: expected a value from min 0 deg to max 40 deg, found 50 deg",
    ),
    (
        "a control's name close to a primary one",
        {"controls": "elevatr: {min: 0 deg, max: 40 deg}"},
        "controls.elevatr: unknown key; did you mean 'elevator'?",
    ),
    # found by the fuzzer (tests/fuzzing_terms.py): these names were accepted as held
    # controls (alpha: "no trim … needs alpha 3.16° (limit 1°)"; V: a warning "V = 200 is
    # past controls.V"; Mach: "-c: missing flight condition 'Mach'"; q, gamma, phi, n,
    # theta, CL_squared … silently)
    (
        "a control named as a state",
        {"controls": "V: {min: 0, max: 1}"},
        "controls.V: expected a control's name, found 'V', which the models use (a state)",
    ),
    (
        "a control named as a flight condition",
        {"controls": "Mach: {min: 0, max: 1}"},
        "controls.Mach: expected a control's name, found 'Mach', which the models use "
        "(a flight condition)",
    ),
    (
        "a control named as an output",
        {"controls": "rho: {min: 0, max: 1}"},
        "controls.rho: expected a control's name, found 'rho', which the models use (an output)",
    ),
    (
        "a control named as a variable",
        {"controls": "CL_squared: {min: 0, max: 1}"},
        "controls.CL_squared: expected a control's name, found 'CL_squared', which the "
        "models use (a variable of the aerodynamics)",
    ),
    (
        "a control named abs()",
        {"controls": "abs(flap): {min: 0, max: 1}"},
        "controls.abs(flap): expected a control's name (letters, digits and _, starting "
        "with a letter), found 'abs(flap)'",
    ),
    (
        "a control named with a leading _",
        {"controls": "__class__: {min: 0, max: 1}"},
        "controls.__class__: expected a control's name (letters, digits and _, starting "
        "with a letter), found '__class__'",
    ),
    (
        "a term's table on the throttle (the path lacked .table)",
        {"cl": "x: {table: {breakpoints: {throttle: [0, 1]}, data: [0, 0.1]}}"},
        "aero.CL.terms.x.table.breakpoints.throttle: expected a variable of an aerodynamic "
        "table: alpha, beta, elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, "
        "Mach, H; found 'throttle'",
    ),
    (
        "a table's unit for a fraction control in degrees",
        {
            "cd": "b: {table: {breakpoints: {speedbrake: [0, 100]}, units: {speedbrake: deg}, "
            "data: [0, 0.02]}}",
            "controls": "speedbrake: {min: 0 %, max: 100 %}",
        },
        "aero.CD.terms.b.table.units.speedbrake: expected a unit of a fraction (the declared "
        "control speedbrake is a fraction), found 'deg'",
    ),
    (
        "a table's unit for an angle control in percent",
        {"cl": "x: {table: {breakpoints: {flap: [0, 40]}, units: {flap: '%'}, data: [0, 1]}}"},
        "aero.CL.terms.x.table.units.flap: expected a unit of an angle (the declared "
        "control flap is an angle), found '%'",
    ),
]


@pytest.mark.parametrize(
    ("keys", "message"), [b[1:] for b in BAD_TERMS], ids=[b[0] for b in BAD_TERMS]
)
def test_bad_terms_are_one_line_errors_with_the_key_path(tmp_path, keys, message):
    path = tmp_path / "bad.yaml"
    path.write_text(deck_text(**keys))
    with pytest.raises(sf.DeckError) as info:
        sf.load_deck(path)
    text = str(info.value)
    assert "\n" not in text
    assert text.split(" ", 1)[1] == message
    assert text.startswith(f"{path}:")


def test_sensitivities_reach_a_named_term(decks):
    """d(trim α)/d(aero.CL.terms.flap.value) at flap = 10°, exact, against a central
    difference of two decks set by --set."""
    flap, _ = decks
    path, h = "aero.CL.terms.flap.value", 1e-5
    op = sf.trim(sf.build_model(sf.load_deck(flap)), **CONDITION, flap=FLAP)
    sens = sensitivities(op, wrt=[path])
    alpha = [
        sf.trim(sf.build_model(sf.load_deck(flap, {path: 0.9 + s})), **CONDITION, flap=FLAP)
        for s in (h, -h)
    ]
    central = (alpha[0].states["alpha"] - alpha[1].states["alpha"]) / (2 * h)
    assert sens.trim["alpha"][0] == pytest.approx(central, rel=1e-6)
    # about Δα = −ΔC_L/C_Lα (the re-trimmed elevator adds some 7 %)
    assert central == pytest.approx(-FLAP / 4.982, rel=0.15)


def test_deck_writing_reaches_terms_and_declared_controls():
    text = deck_text(FLAP_CL, FLAP_CM)
    out = edit_deck_text(text, {"aero.CL.terms.flap.value": 1.0, "controls.flap.max": 0.8})
    assert "terms: {flap: {value: 1, times: {flap: 1}}}" in out
    deck = load_deck_text(out)
    assert deck["aero.CL.terms.flap.value"] == 1.0
    assert deck["controls.flap.max"] == pytest.approx(0.8, rel=1e-15)
    assert deck["aero.Cm.terms.elevator_abs.value"] == 0.01


def test_a_declared_control_as_a_table_breakpoint(decks, tmp_path):
    """A C_L table linear in the flap (breakpoints in deg) trims as the value term."""
    path = tmp_path / "flap_table.yaml"
    slope = 0.9 * math.radians(40)
    table = f"breakpoints: {{flap: [0, 40]}}, units: {{flap: deg}}, data: [0, {slope!r}]"
    path.write_text(deck_text(f"flap: {{table: {{{table}}}}}", FLAP_CM))
    a = sf.trim(sf.build_model(sf.load_deck(path)), **CONDITION, flap=FLAP)
    b = sf.trim(sf.build_model(sf.load_deck(decks[0])), **CONDITION, flap=FLAP)
    _same_trim(a, b, tol=1e-12)
    bad = tmp_path / "bad.yaml"
    bad.write_text(deck_text(f"flap: {{table: {{{table.replace('flap', 'slat')}}}}}", FLAP_CM))
    with pytest.raises(
        sf.DeckError,
        match=r"aero.CL.terms.flap.table: unknown table variable "
        r"'slat'; expected one of: alpha, .*, throttle, flap$",
    ):
        sf.load_deck(bad)


def test_a_study_cannot_vary_a_held_value_as_a_deck_number(decks, tmp_path):
    """The held value is the default of the flap condition (vary ``flap:`` instead)."""
    path = tmp_path / "s.yaml"
    path.write_text(
        f"aircraft: {decks[0]}\n"
        + textwrap.dedent(
            """
            condition: {V: 200 m/s, H: 3000 m}
            samples: {num: 3, vary: {controls.flap.value: {dist: uniform, low: 0, high: 0.1}}}
            outputs: [trim]
            """
        ).lstrip()
    )
    with pytest.raises(StudyError) as info:
        load_study(path)
    assert "\n" not in str(info.value)
    assert str(info.value).endswith(
        "samples.vary.controls.flap.value: not a numeric value of the deck "
        f"{decks[0]} (unset, or a structural choice): it cannot vary"
    )


def test_a_fraction_control_held_in_percent(tmp_path, capsys):
    """A speedbrake declared as a fraction (0 … 100 %): ``-c speedbrake=50%`` adds half
    its drag term, as C_D0 raised by 0.01."""
    brake = tmp_path / "brake.yaml"
    brake.write_text(
        deck_text(
            cd="brake: {value: 0.02, times: {speedbrake: 1}}",
            controls="speedbrake: {min: 0 %, max: 100 %}",
        )
    )
    deck = sf.load_deck(brake)
    assert deck.held_controls == (("speedbrake", "fraction", 0.0, 1.0, 0.0),)
    raised = sf.load_deck(ROOT / "aircraft" / "a310.yaml", {"aero.CD.zero": 0.0175 + 0.01})
    a = sf.trim(sf.build_model(deck), **CONDITION, speedbrake="50 %")
    b = sf.trim(sf.build_model(raised), **CONDITION)
    assert a.controls["speedbrake"] == 0.5
    _same_trim(a, b, tol=1e-12)
    argv = ["trim", str(brake), "-c", "V=200", "-c", "H=3000", "-c", "speedbrake=150%"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "expected a held control speedbrake from 0 to 1" in err


def test_a_term_in_the_throttle_trims(tmp_path):
    """A term in the throttle (or |throttle|) is legal: the trim's first guess reads it
    (before: ``internal error: KeyError: 'throttle'``); a lift term of 0 in it trims as
    the plain deck."""
    plain = sf.trim(sf.build_model(sf.load_deck(ROOT / "aircraft" / "a310.yaml")), **CONDITION)
    for model in ("longitudinal", "six_dof"):
        for variable in ("throttle", "abs(throttle)"):
            path = tmp_path / "throttle.yaml"
            path.write_text(deck_text(f"x: {{value: 0, times: {{{variable}: 1}}}}", controls=""))
            op = sf.trim(sf.build_model(sf.load_deck(path), model), **CONDITION)
            assert op.controls["throttle"] == pytest.approx(plain.controls["throttle"], abs=1e-12)
            path.write_text(deck_text(f"x: {{value: 0.1, times: {{{variable}: 1}}}}", controls=""))
            op = sf.trim(sf.build_model(sf.load_deck(path), model), **CONDITION)
            # some 0.056 of C_L from the throttle: about 0.056/4.982 rad less alpha
            assert op.states["alpha"] < plain.states["alpha"] - 0.005


def test_a_fraction_control_as_a_table_breakpoint_in_percent(tmp_path, capsys):
    """A table on a declared fraction with ``units: {speedbrake: '%'}`` (before: refused,
    "expected an angle … found '0 %'") trims as the value term it is linear like; in a
    bare fraction (0 … 1) too.  A wrong-kind unit is refused (BAD_TERMS)."""
    controls = "speedbrake: {min: 0 %, max: 100 %}"
    decks = [
        "b: {value: 0.02, times: {speedbrake: 1}}",
        "b: {table: {breakpoints: {speedbrake: [0, 100]}, units: {speedbrake: '%'}, "
        "data: [0, 0.02]}}",
        "b: {table: {breakpoints: {speedbrake: [0, 1]}, data: [0, 0.02]}}",
    ]
    ops = []
    for i, terms in enumerate(decks):
        path = tmp_path / f"brake{i}.yaml"
        path.write_text(deck_text(cd=terms, controls=controls))
        ops.append(sf.trim(sf.build_model(sf.load_deck(path)), **CONDITION, speedbrake="50 %"))
    for op in ops[1:]:
        _same_trim(op, ops[0], tol=1e-12)
    argv = ["trim", str(tmp_path / "brake1.yaml"), "-c", "V=200", "-c", "H=3000"]
    assert main([*argv, "-c", "speedbrake=50 deg"]) == 2
    err = capsys.readouterr().err
    assert err == (
        "symflight: error: -c speedbrake=50 deg: expected a fraction (a number or e.g. "
        "'80 %'), found '50 deg' (an angle)\n"
    )


@pytest.mark.parametrize(
    ("path", "message"),
    [
        # before: "unknown key; expected one of: table, times, value" (times is one of them)
        (
            "aero.CL.terms.flap.times.flap",
            "expected a number of aero.CL.terms.flap: its value or its table's scale, "
            "found 'times.flap'",
        ),
        (
            "controls.flap.min.x",
            "expected a number of controls.flap: its min, max or value, found 'min.x'",
        ),
    ],
)
def test_set_below_a_named_term_or_control_is_one_line(decks, path, message):
    with pytest.raises(sf.DeckError) as info:
        sf.load_deck(decks[0], {path: 2})
    assert str(info.value) == f"--set {path}: {message}"


@pytest.mark.parametrize("coefficient", ["CX", "CZ", "CY"])
def test_cl_squared_is_refused_where_body_axes_make_cl_from_it(coefficient):
    """On body axes C_L is made from C_X and C_Z (C_Y before them): C_L² is refused
    there, as in C_L itself (the F-16)."""
    text = (ROOT / "aircraft" / "f16.yaml").read_text()
    block = f"\n  {coefficient}:\n"
    assert block in text
    terms = "    terms: {w: {value: 0.01, times: {CL_squared: 1}}}\n"
    with pytest.raises(sf.DeckError) as info:
        load_deck_text(text.replace(block, block + terms, 1))
    assert str(info.value).split(" ", 1)[1] == (
        f"aero.{coefficient}.terms.w.times.CL_squared: expected a variable of a term of "
        f"{coefficient}, found 'CL_squared' (body axes: C_L is made from it)"
    )
