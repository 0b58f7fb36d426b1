"""Deck loading and validation: every bad input gets one exact line."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.errors import DeckError, StudyError, TrimError, UsageError
from symflight.io.deck import DECK_PATHS

BASE = (AIRCRAFT / "a310.yaml").read_text()

BAD_DECKS = [
    (
        "syntax",
        ("  m: 120000 kg", "  m: [120000 kg"),
        "bad.yaml:9: YAML syntax error: while parsing a flow sequence expected ',' or ']', but got ':'",
    ),
    ("missing", ("  Iyy: 9.72e6 kg m^2\n", ""), "bad.yaml:7 mass.Iyy: missing required key"),
    (
        "unknown",
        ("alphadot: -2.5", "alfadot: -2.5"),
        "bad.yaml:23 aero.Cm.alfadot: unknown key; did you mean 'alphadot'?",
    ),
    (
        "type",
        ("alpha: -1.246", "alpha: abc"),
        "bad.yaml:23 aero.Cm.alpha: expected a number, found 'abc'",
    ),
    (
        "nan",
        ("alpha: -1.246", "alpha: .nan"),
        "bad.yaml:23 aero.Cm.alpha: expected a finite number, found nan",
    ),
    (
        "inf",
        ("T_max: 240000 N", "T_max: .inf"),
        "bad.yaml:30 propulsion.T_max: expected a finite number, found inf",
    ),
    (
        "negative mass",
        ("m: 120000 kg", "m: -120000 kg"),
        "bad.yaml:8 mass.m: expected a positive mass, found '-120000 kg'",
    ),
    (
        "zero inertia",
        ("Iyy: 9.72e6 kg m^2", "Iyy: 0"),
        "bad.yaml:9 mass.Iyy: expected a positive moment of inertia, found 0",
    ),
    ("zero S", ("S: 260 m^2", "S: 0"), "bad.yaml:15 geometry.S: expected a positive area, found 0"),
    (
        "negative c",
        ("c: 6.61 m", "c: -6.61 m"),
        "bad.yaml:16 geometry.c: expected a positive length, found '-6.61 m'",
    ),
    (
        "limits min>=max",
        ("elevator: {min: -20 deg, max: 20 deg}", "elevator: {min: 20 deg, max: -20 deg}"),
        "bad.yaml:41 controls.elevator: expected min < max, found min 20 deg >= max -20 deg",
    ),
    (
        "limits equal",
        ("throttle: {min: 0, max: 1}", "throttle: {min: 1, max: 1}"),
        "bad.yaml:40 controls.throttle: expected min < max, found min 1 >= max 1",
    ),
    (
        "python tag",
        ("name: Airbus A310", 'name: !!python/object/apply:os.system ["echo hi"]'),
        "bad.yaml:3: expected plain YAML data, found the tag "
        "'tag:yaml.org,2002:python/object/apply:os.system' (refused: YAML is loaded safely)",
    ),
    (
        "unknown unit",
        ("alpha_F: -2 deg", "alpha_F: -2 furlong"),
        "bad.yaml:35 propulsion.alpha_F: expected an angle (a number in rad or e.g. '-2 deg'), "
        "found unknown unit 'furlong' (known units: rad, deg, °)",
    ),
    (
        "wrong dimension",
        ("alpha_F: -2 deg", "alpha_F: -2 ft"),
        "bad.yaml:35 propulsion.alpha_F: expected an angle (a number in rad or e.g. '-2 deg'), "
        "found '-2 ft' (a length)",
    ),
    (
        "duplicate key",
        ("  n_V: 0\n", "  n_V: 0\n  n_V: 1\n"),
        "bad.yaml:34 propulsion.n_V: duplicate key (first given on line 33)",
    ),
    (
        "bool",
        ("n_rho: 1", "n_rho: yes"),
        "bad.yaml:34 propulsion.n_rho: expected a number, found true",
    ),
    (
        "section not mapping",
        (
            "limits:\n  alpha: {min: -10 deg, max: 20 deg}\n  beta: {min: -30 deg, max: 30 deg}",
            "limits: 5",
        ),
        "bad.yaml:45 limits: expected a mapping of keys, found 5",
    ),
    (
        "model",
        ("model: longitudinal", "model: sixdof"),
        "bad.yaml:5 model: expected one of 'longitudinal', 'six_dof', found 'sixdof' (did you "
        "mean 'six_dof'?)",
    ),
    (
        "class",
        ("class: III", "class: V"),
        "bad.yaml:49 flying_qualities.class: expected one of 'I', 'II-L', 'II-C', 'III', 'IV', "
        "found 'V' (did you mean 'IV'?)",
    ),
    (
        "rate speed",
        ("speed: 250 m/s", "speed: fast"),
        "bad.yaml:20 aero.rates.speed: expected a speed (e.g. '250 m/s') or 'airspeed', found 'fast'",
    ),
    (
        "term of an undeclared control",
        ("alphadot: -2.5,", "alphadot: -2.5, terms: {flap: {value: -0.1, times: {flap: 1}}},"),
        "bad.yaml:23 aero.Cm.terms.flap.times.flap: expected a variable of a term of Cm: alpha, "
        "beta, elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, Mach, H, throttle, "
        "CL_squared or abs(<variable>); found 'flap'",
    ),
    (
        "term power 0",
        ("alphadot: -2.5,", "alphadot: -2.5, terms: {a: {value: 1, times: {alpha: 0}}},"),
        "bad.yaml:23 aero.Cm.terms.a.times.alpha: expected a positive integer power (1 to 10), "
        "found 0",
    ),
    (
        "term without value or table",
        ("alphadot: -2.5,", "alphadot: -2.5, terms: {a: {times: {alpha: 2}}},"),
        "bad.yaml:23 aero.Cm.terms.a: expected a value or a table, found neither",
    ),
    (
        "term with a value and a table",
        (
            "alphadot: -2.5,",
            "alphadot: -2.5, terms: {a: {value: 1, table: {breakpoints: {alpha: [0, 1]}, "
            "data: [0, 1]}}},",
        ),
        "bad.yaml:23 aero.Cm.terms.a: expected a value or a table, found both",
    ),
    (
        "CL_squared in CL",
        ("elevator: 0.435}", "elevator: 0.435, terms: {s: {value: 1, times: {CL_squared: 1}}}}"),
        "bad.yaml:21 aero.CL.terms.s.times.CL_squared: expected a variable of a term of CL, found "
        "'CL_squared' (C_L² in C_L)",
    ),
    (
        "held control without a range",
        ("  rudder: {min: -25 deg, max: 25 deg}", "  flap: {value: 0 deg}"),
        "bad.yaml:43 controls.flap.min: missing required key",
    ),
]


@pytest.mark.parametrize(("label", "edit", "message"), BAD_DECKS, ids=[c[0] for c in BAD_DECKS])
def test_bad_deck_message(tmp_path, label, edit, message):
    old, new = edit
    assert old in BASE, label
    path = tmp_path / "bad.yaml"
    path.write_text(BASE.replace(old, new, 1))
    with pytest.raises(DeckError) as info:
        sf.load_deck(path)
    assert str(info.value) == f"{tmp_path}/{message}"
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "- 1\n- 2\n",
            "bad.yaml:1: expected a mapping of keys at the top level, found list [1, 2]",
        ),
        ("", "bad.yaml:1: expected a mapping of keys at the top level, found an empty file"),
        (
            BASE + "\nengines: 2\n",
            "bad.yaml:51 engines: unknown key; expected one of: name, description, model, mass, "
            "geometry, aero, propulsion, controls, limits, atmosphere, environment, flying_qualities",
        ),
    ],
)
def test_bad_file_shape(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(DeckError, match="^") as info:
        sf.load_deck(path)
    assert str(info.value) == f"{tmp_path}/{message}"


def test_missing_file():
    with pytest.raises(DeckError) as info:
        sf.load_deck("aircraft/nope.yaml")
    assert str(info.value) == "aircraft/nope.yaml: file not found"


def test_python_object_never_built(tmp_path):
    marker = tmp_path / "pwned"
    path = tmp_path / "bad.yaml"
    path.write_text(
        BASE.replace(
            "name: Airbus A310", f'name: !!python/object/apply:os.system ["touch {marker}"]'
        )
    )
    with pytest.raises(DeckError):
        sf.load_deck(path)
    assert not marker.exists()


BAD_OVERRIDES = [
    ({"aero.Cm.alfa": "1"}, "--set aero.Cm.alfa: unknown key; did you mean 'alpha'?"),
    ({"aero.Cm.alpha": "abc"}, "--set aero.Cm.alpha: expected a number, found 'abc'"),
    ({"mass.m": "-5"}, "--set mass.m: expected a positive mass, found '-5'"),
    (
        {"mass.m": "5 deg"},
        "--set mass.m: expected a mass (a number in kg or e.g. '120 t'), found '5 deg' (an angle)",
    ),
    (
        {"controls.elevator.min": "30deg"},
        "--set controls.elevator: expected min < max, found min 30 deg >= max 20 deg",
    ),
    ({"aero": "1"}, "--set aero: expected a path to a value, found a section"),
    ({"aerro.CL.alpha": "1"}, "--set aerro.CL.alpha: unknown key; did you mean 'aero'?"),
    (
        {"aero.CL.alpha.x": "1"},
        "--set aero.CL.alpha.x: expected a path to a value, found a key below the value 'aero.CL.alpha'",
    ),
    ({"propulsion.T_max": "nan"}, "--set propulsion.T_max: expected a finite number, found 'nan'"),
]


@pytest.mark.parametrize(("overrides", "message"), BAD_OVERRIDES)
def test_bad_override(overrides, message):
    with pytest.raises(DeckError) as info:
        sf.load_deck("aircraft/a310.yaml", overrides)
    assert str(info.value) == message


def test_overrides_with_units():
    deck = sf.load_deck(
        "aircraft/a310.yaml",
        {
            "mass.m": "130 t",
            "aero.Cm.alphadot": "0",
            "controls.elevator.max": "25 deg",
            "aero.CL.alphadot": 1.5,
        },
    )
    assert deck["mass.m"] == 130000.0
    assert deck["aero.Cm.alphadot"] == 0.0
    assert deck["controls.elevator.max"] == pytest.approx(math.radians(25), rel=1e-15)
    assert deck["aero.CL.alphadot"] == 1.5
    assert deck.overrides == {
        "mass.m": "130 t",
        "aero.Cm.alphadot": "0",
        "controls.elevator.max": "25 deg",
        "aero.CL.alphadot": 1.5,
    }


def test_values_in_si():
    deck = sf.load_deck("aircraft/a310.yaml")
    assert deck.name == "Airbus A310"
    assert deck["propulsion.alpha_F"] == pytest.approx(math.radians(-2), rel=1e-15)
    assert deck["controls.elevator.min"] == pytest.approx(-math.radians(20), rel=1e-15)
    assert deck["aero.CL.alphadot"] == 0.0  # course decks: no C_L_alphadot
    assert deck["aero.rates.speed"] == 250.0
    assert set(deck.numbers) <= set(DECK_PATHS)


@pytest.mark.parametrize("name", ["a310.yaml", "mirage.yaml", "vant.yaml"])
def test_every_course_deck_loads_trims_linearizes(name):
    """The course decks' longitudinal model (the F-16's is tests/test_f16.py)."""
    from conftest import CONDITIONS

    deck = sf.load_deck(AIRCRAFT / name)
    model = sf.build_model(deck)
    op = sf.trim(model, CONDITIONS[name][0])
    assert op.converged and op.residual <= 1e-9
    lin = sf.linearize(op)
    names = [m.name for m in sf.modes(lin)]
    assert names == ["short_period", "phugoid", "height"]


COURSE = {
    "a310.yaml": {
        "mass.m": 120000,
        "mass.Iyy": 9.72e6,
        "geometry.S": 260,
        "geometry.c": 6.61,
        "aero.rates.speed": 250,
        "aero.CD.zero": 0.0175,
        "aero.CD.k1": 0,
        "aero.CD.k2": 0.06,
        "aero.CL.zero": 0,
        "aero.CL.alpha": 4.982,
        "aero.CL.q": -0.35,
        "aero.CL.elevator": 0.435,
        "aero.Cm.zero": -0.025,
        "aero.Cm.alpha": -1.246,
        "aero.Cm.q": -7.5,
        "aero.Cm.alphadot": -2.5,
        "aero.Cm.elevator": -1.46,
        "propulsion.T_max": 240000,
        "propulsion.rho_0": 1.225,
        "propulsion.V_0": 250,
        "propulsion.n_V": 0,
        "propulsion.n_rho": 1,
        "propulsion.alpha_F": math.radians(-2),
        "propulsion.x_F": 0.5,
        "propulsion.z_F": 2,
        "mass.Ixx": 5.55e6,
        "mass.Izz": 14.51e6,
        "mass.Ixz": -3.3e4,
        "geometry.b": 6.61,
    },
    "vant.yaml": {
        "mass.m": 20,
        "mass.Iyy": 3.881,
        "geometry.S": 0.883,
        "geometry.c": 0.355,
        "aero.rates.speed": 33,
        "aero.CD.zero": 0.08,
        "aero.CD.k1": -0.0629,
        "aero.CD.k2": 0.0985,
        "aero.CL.zero": 0.3606,
        "aero.CL.alpha": 4.8677,
        "aero.CL.q": 3.14375,
        "aero.CL.elevator": 0.4424,
        "aero.Cm.zero": -0.0062,
        "aero.Cm.alpha": -0.9402,
        "aero.Cm.q": -8.5771,
        "aero.Cm.alphadot": -2.63405,
        "aero.Cm.elevator": -1.5521,
        "propulsion.T_max": 43.4145,
        "propulsion.rho_0": 1.225,
        "propulsion.V_0": 33,
        "propulsion.n_V": -1,
        "propulsion.n_rho": 0.75,
        "propulsion.alpha_F": 0,
        "propulsion.x_F": 0,
        "propulsion.z_F": 0,
        "mass.Ixx": 1.05,
        "mass.Izz": 4.512,
        "mass.Ixz": 0.1497,
        "geometry.b": 2.486,
    },
    "mirage.yaml": {
        "mass.m": 7400,
        "mass.Iyy": 5.4e4,
        "geometry.S": 36,
        "geometry.c": 5.25,
        "aero.rates.speed": 250,
        "aero.CD.zero": 0.015,
        "aero.CD.k1": 0,
        "aero.CD.k2": 0.4,
        "aero.CL.zero": 0,
        "aero.CL.alpha": 2.204,
        "aero.CL.q": 0,
        "aero.CL.elevator": 0.7,
        "aero.Cm.zero": 0,
        "aero.Cm.alpha": -0.17,
        "aero.Cm.q": -0.2,
        "aero.Cm.alphadot": -0.225,
        "aero.Cm.elevator": -0.45,
        "propulsion.T_max": 40000,
        "propulsion.rho_0": 1.225,
        "propulsion.V_0": 100,
        "propulsion.n_V": 0,
        "propulsion.n_rho": 1,
        "propulsion.alpha_F": 0,
        "propulsion.x_F": 0,
        "propulsion.z_F": 0,
        "mass.Ixx": 0.9e4,
        "mass.Izz": 6e4,
        "mass.Ixz": 1.8e3,
        "geometry.b": 5.25,
    },
}


@pytest.mark.parametrize("name", sorted(COURSE))
def test_course_values(name):
    deck = sf.load_deck(AIRCRAFT / name)
    for path, value in COURSE[name].items():
        assert deck[path] == pytest.approx(value, rel=1e-15, abs=0), path
    assert deck["aero.CL.alphadot"] == 0.0
    assert deck["aero.rates.factor"] == 1.0 and deck.spec.aero.rates.length == "c"


# ----------------------------------------------------------------------------- errors
ERRORS = [
    (
        DeckError("aircraft/a310.yaml", "aero.Cm.alpha", "expected a number, found 'abc'", 12),
        "aircraft/a310.yaml:12 aero.Cm.alpha: expected a number, found 'abc'",
    ),
    (DeckError("f.yaml", "", "file not found"), "f.yaml: file not found"),
    (
        StudyError("s.yaml", "grid.V.num", "expected a whole number, found 'x'", 7),
        "s.yaml:7 grid.V.num: expected a whole number, found 'x'",
    ),
    (
        UsageError("-c V=abc", "expected a speed, found 'abc'"),
        "-c V=abc: expected a speed, found 'abc'",
    ),
    (
        TrimError(
            {"V": 60.0, "H": 0.0, "gamma": 0.0},
            "needs throttle 1.84 (max 1)",
            "Infeasible",
            {"throttle": 1.84},
        ),
        "no trim at V=60 m/s, H=0 m: needs throttle 1.84 (max 1)",
    ),
    (
        TrimError(
            {"V": 60.0, "H": 1000.0, "gamma": math.radians(3)}, "needs alpha 31° (limit 20°)"
        ),
        "no trim at V=60 m/s, H=1000 m, gamma=3 deg: needs alpha 31° (limit 20°)",
    ),
]


@pytest.mark.parametrize(("error", "text"), ERRORS)
def test_error_str_and_pickle(error, text):
    assert str(error) == text
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == text
    assert back.__dict__ == error.__dict__


def test_error_family():
    assert issubclass(DeckError, ValueError) and issubclass(DeckError, sf.SymflightError)
    assert issubclass(StudyError, DeckError)
    assert issubclass(TrimError, sf.SymflightError)


def test_readme_example_deck_is_the_shipped_one():
    """The README explains the deck format with the A310 deck, verbatim."""
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    assert BASE.strip() in readme


def test_deck_pickles_for_batch_workers():
    deck = sf.load_deck("aircraft/a310.yaml", {"mass.m": "130 t"})
    back = pickle.loads(pickle.dumps(deck))
    assert back.numbers == deck.numbers and back.overrides == {"mass.m": "130 t"}
    assert back.with_overrides({"aero.Cm.q": -8})["aero.Cm.q"] == -8.0


def test_an_override_of_one_table_entry():
    """``--set <table>.data[k]=v``: the k-th value in CasADi's order (first variable fastest),
    SI or with a unit; a turbine thrust in the table's own data unit."""
    deck = sf.load_deck(AIRCRAFT / "f16.yaml")
    model = sf.build_model(deck)
    path = "aero.Cm.tables.base.data[40]"
    changed = sf.build_model(deck.with_overrides({path: 0.123}))
    assert changed.param(path) == 0.123
    others = [p for p in model.param_names if p != path]
    assert [changed.param(p) for p in others] == [model.param(p) for p in others]
    thrust = "propulsion.turbine.idle.data[5]"
    lbf = sf.build_model(deck.with_overrides({thrust: "5000 lbf"})).param(thrust)
    assert lbf == pytest.approx(5000 * 4.4482216152605, rel=1e-12)
    with pytest.raises(sf.DeckError) as err:
        deck.with_overrides({"aero.Cm.tables.base.data[60]": 1.0})
    assert str(err.value) == (
        "--set aero.Cm.tables.base.data[60]: expected a table entry data[0] to data[59], "
        "found data[60]"
    )


# ----------------------------------------------------------------------------- tables (issue 17)
CM_LINE = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}\n"
CM_TABLE = (
    "  Cm:\n    zero: -0.025\n    alpha: -1.246\n    q: -7.5\n    alphadot: -2.5\n"
    "    elevator: -1.46\n    tables:\n      t:\n        breakpoints: {alpha: [-1, 1]}\n"
    "        data: [0, 0]\n"
)
_VARIABLES = "alpha, beta, elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, Mach, H"

BAD_TABLES = [
    pytest.param(
        "times: {throttle: 1}",
        "bad.yaml:33 aero.Cm.tables.t.times.throttle: expected a variable of an aerodynamic "
        f"table: {_VARIABLES}; found 'throttle'",
        id="throttle-times",
    ),
    pytest.param(
        "breakpoints: {throttle: [0, 1]}",
        "bad.yaml:31 aero.Cm.tables.t.breakpoints.throttle: expected a variable of an "
        f"aerodynamic table: {_VARIABLES}; found 'throttle'",
        id="throttle-breakpoints",
    ),
    pytest.param(
        "times: {q_hat: -1}",
        "bad.yaml:33 aero.Cm.tables.t.times.q_hat: expected a positive integer power (1 to 10), "
        "found -1",
        id="negative-power",
    ),
    pytest.param(
        "times: {q_hat: 0}",
        "bad.yaml:33 aero.Cm.tables.t.times.q_hat: expected a positive integer power (1 to 10), "
        "found 0",
        id="zero-power",
    ),
    pytest.param(
        "times: {q_hat: 1000000}",
        "bad.yaml:33 aero.Cm.tables.t.times.q_hat: expected a positive integer power (1 to 10), "
        "found 1000000",
        id="huge-power",
    ),
    pytest.param(
        "times: {q_hat: true}",
        "bad.yaml:33 aero.Cm.tables.t.times.q_hat: expected a whole number, found true",
        id="boolean-power",
    ),
    pytest.param(
        "times: {q_hat: 1.5}",
        "bad.yaml:33 aero.Cm.tables.t.times.q_hat: expected a whole number, found 1.5",
        id="fractional-power",
    ),
    pytest.param(
        "data_unit: lbf",
        "bad.yaml:33 aero.Cm.tables.t.data_unit: expected a coefficient's unit (none, or per "
        "angle such as '/deg'), found 'lbf'",
        id="thrust-unit-on-a-coefficient",
    ),
    pytest.param(
        "data_unit: furlong",
        "bad.yaml:33 aero.Cm.tables.t.data_unit: expected a coefficient's unit (none, or per "
        "angle such as '/deg'), found 'furlong'",
        id="unknown-data-unit",
    ),
]


@pytest.mark.parametrize(("extra", "message"), BAD_TABLES)
def test_bad_table_terms_are_refused_at_load(tmp_path, extra, message):
    """Issue 17: these loaded and ended in ``internal error: KeyError`` (throttle),
    ``ZeroDivisionError`` or a NaN trim (powers), a power of 1 (true), or a message naming
    the key ``model`` (data_unit)."""
    assert CM_LINE in BASE
    table = CM_TABLE
    if extra.startswith("breakpoints"):
        table = table.replace("breakpoints: {alpha: [-1, 1]}", extra)
    else:
        table += f"        {extra}\n"
    path = tmp_path / "bad.yaml"
    path.write_text(BASE.replace(CM_LINE, table))
    with pytest.raises(DeckError) as info:
        sf.load_deck(path)
    assert str(info.value) == f"{tmp_path}/{message}"


def test_a_coefficient_table_in_per_degree_loads(tmp_path):
    """``data_unit: /deg`` is a coefficient's unit: the data are converted to per rad."""
    path = tmp_path / "ok.yaml"
    path.write_text(
        BASE.replace(CM_LINE, CM_TABLE.replace("[0, 0]", "[1, 2]") + "        data_unit: /deg\n")
    )
    ((table, data),) = sf.load_deck(path).tables
    assert data == pytest.approx((math.degrees(1.0), math.degrees(2.0)), rel=1e-15)


F16 = (AIRCRAFT / "f16.yaml").read_text()


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        pytest.param(
            "    idle:\n",
            "    idle:\n      times: {alpha: 1}\n",
            "propulsion.turbine.idle.times.alpha: expected a variable of a thrust table: "
            "Mach, H; found 'alpha'",
            id="thrust-times-alpha",
        ),
        pytest.param(
            "    gearing:\n",
            "    gearing:\n      times: {Mach: 1}\n",
            "propulsion.turbine.gearing.times.Mach: expected a variable of the gearing: "
            "throttle; found 'Mach'",
            id="gearing-times-mach",
        ),
        pytest.param(
            "    gearing:\n",
            "    gearing:\n      data_unit: lbf\n",
            "propulsion.turbine.gearing.data_unit: expected a coefficient's unit (none, or per "
            "angle such as '/deg'), found 'lbf'",
            id="gearing-unit",
        ),
    ],
)
def test_bad_turbine_tables_are_refused_at_load(tmp_path, old, new, message):
    assert F16.count(old) == 1
    path = tmp_path / "bad.yaml"
    path.write_text(F16.replace(old, new))
    with pytest.raises(DeckError) as info:
        sf.load_deck(path)
    text = str(info.value)
    assert text.startswith(f"{path}:") and text.endswith(f" {message}"), text
