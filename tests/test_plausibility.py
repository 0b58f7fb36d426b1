"""Plausibility and ranges (issue 9): impossible values are one-line errors naming the key,
for every way a value arrives (deck file, ``--set``, study grid, cases, samples); legal
but implausible values are one-line warnings that do not fail the run."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from conftest import AIRCRAFT, ROOT

import symflight as sf
from symflight.analysis.conditions import ConditionError, parse_value, resolve
from symflight.cli import main
from symflight.errors import DeckError, StudyError, UsageError
from symflight.io.deck import POSITIVE_PATHS, deck_warnings, leaf_valid
from symflight.io.plausibility import RELATIONS, implausible, implausible_change, violations
from symflight.physics.eom import get
from symflight.study import load_study

BASE = (AIRCRAFT / "a310.yaml").read_text()
SPEC = get("longitudinal")

# --------------------------------------------------------------------------- deck errors
BAD_DECKS = [
    # non-finite numbers, wherever they are
    ("b nan", ("b: 6.61 m", "b: .nan"), "17 geometry.b: expected a finite number, found nan"),
    (
        "Izz inf",
        ("Izz: 14.51e6 kg m^2", "Izz: .inf"),
        "11 mass.Izz: expected a finite number, found inf",
    ),
    (
        "n_V -inf",
        ("n_V: 0", "n_V: -.inf"),
        "33 propulsion.n_V: expected a finite number, found -inf",
    ),
    # non-positive mass, inertias, S, c, b, T_max (and the thrust model's references)
    ("m zero", ("m: 120000 kg", "m: 0"), "8 mass.m: expected a positive mass, found 0"),
    (
        "Ixx zero",
        ("Ixx: 5.55e6 kg m^2", "Ixx: 0"),
        "10 mass.Ixx: expected a positive moment of inertia, found 0",
    ),
    (
        "Izz negative",
        ("Izz: 14.51e6 kg m^2", "Izz: -1"),
        "11 mass.Izz: expected a positive moment of inertia, found -1",
    ),
    ("b zero", ("b: 6.61 m", "b: 0 m"), "17 geometry.b: expected a positive length, found '0 m'"),
    (
        "S negative",
        ("S: 260 m^2", "S: -260"),
        "15 geometry.S: expected a positive area, found -260",
    ),
    (
        "T_max negative",
        ("T_max: 240000 N", "T_max: -240 kN"),
        "30 propulsion.T_max: expected a positive force, found '-240 kN'",
    ),
    (
        "V_0 zero",
        ("V_0: 250 m/s", "V_0: 0"),
        "32 propulsion.V_0: expected a positive speed, found 0",
    ),
    (
        "rho_0 zero",
        ("rho_0: 1.225 kg/m^3", "rho_0: 0"),
        "31 propulsion.rho_0: expected a positive density, found 0",
    ),
    # the triangle inequality of the inertias (all three given), and Ixz^2 <= Ixx Izz
    (
        "Izz > Ixx + Iyy",
        ("Izz: 14.51e6 kg m^2", "Izz: 16e6 kg m^2"),
        "11 mass.Izz: expected Izz <= Ixx + Iyy (the triangle inequality of moments of "
        "inertia), found Izz 1.6e+07 > Ixx + Iyy 1.527e+07 kg m^2",
    ),
    (
        "Ixx > Iyy + Izz",
        ("Ixx: 5.55e6 kg m^2", "Ixx: 25e6 kg m^2"),
        "10 mass.Ixx: expected Ixx <= Iyy + Izz (the triangle inequality of moments of "
        "inertia), found Ixx 2.5e+07 > Iyy + Izz 2.423e+07 kg m^2",
    ),
    (
        "Iyy > Ixx + Izz",
        ("Iyy: 9.72e6 kg m^2", "Iyy: 1e300"),
        "9 mass.Iyy: expected Iyy <= Ixx + Izz (the triangle inequality of moments of "
        "inertia), found Iyy 1e+300 > Ixx + Izz 2.006e+07 kg m^2",
    ),
    (
        "Ixz too large",
        ("Ixz: -3.3e4 kg m^2", "Ixz: -9e6 kg m^2"),
        "12 mass.Ixz: expected Ixz^2 <= Ixx·Izz (the inertia tensor is positive "
        "semi-definite), found |Ixz| 9e+06 > sqrt(Ixx·Izz) 8.97388e+06 kg m^2",
    ),
    # min >= max, every range
    (
        "throttle min >= max",
        ("throttle: {min: 0, max: 1}", "throttle: {min: 0.5, max: 0.2}"),
        "40 controls.throttle: expected min < max, found min 0.5 >= max 0.2",
    ),
    (
        "elevator min = max",
        ("elevator: {min: -20 deg, max: 20 deg}", "elevator: {min: 5 deg, max: 5 deg}"),
        "41 controls.elevator: expected min < max, found min 5 deg >= max 5 deg",
    ),
    (
        "alpha min > max",
        ("alpha: {min: -10 deg, max: 20 deg}", "alpha: {min: 10 deg, max: -10 deg}"),
        "46 limits.alpha: expected min < max, found min 10 deg >= max -10 deg",
    ),
    # a throttle below 0 needs declared reverse thrust
    (
        "throttle min < 0",
        ("throttle: {min: 0, max: 1}", "throttle: {min: -0.4, max: 1}"),
        "40 controls.throttle.min: expected a throttle min >= 0 (or declare reverse thrust "
        "with propulsion.reverse: true), found -0.4",
    ),
    (
        "reverse not a flag",
        ("  z_F: 2 m\n", "  z_F: 2 m\n  reverse: maybe\n"),
        "38 propulsion.reverse: expected true or false, found 'maybe'",
    ),
    (
        "reverse a number",
        ("  z_F: 2 m\n", "  z_F: 2 m\n  reverse: 1\n"),
        "38 propulsion.reverse: expected true or false, found 1",
    ),
]


@pytest.mark.parametrize(("label", "edit", "message"), BAD_DECKS, ids=[c[0] for c in BAD_DECKS])
def test_impossible_deck_values_are_one_line_errors(tmp_path, label, edit, message):
    old, new = edit
    assert old in BASE, label
    path = tmp_path / "bad.yaml"
    path.write_text(BASE.replace(old, new, 1))
    with pytest.raises(DeckError) as info:
        sf.load_deck(path)
    assert str(info.value) == f"{path}:{message}"


BAD_SETS = [
    ({"geometry.b": "nan"}, "--set geometry.b: expected a finite number, found 'nan'"),
    ({"propulsion.T_max": 0}, "--set propulsion.T_max: expected a positive force, found 0"),
    ({"mass.Ixx": "-1"}, "--set mass.Ixx: expected a positive moment of inertia, found '-1'"),
    (
        {"mass.Izz": "2e7 kg m^2"},
        "--set mass.Izz: expected Izz <= Ixx + Iyy (the triangle inequality of moments of "
        "inertia), found Izz 2e+07 > Ixx + Iyy 1.527e+07 kg m^2",
    ),
    (  # the relation is Izz's, the value that broke it came from --set mass.Ixx
        {"mass.Ixx": "1e6 kg m^2"},
        "--set mass.Ixx: expected Izz <= Ixx + Iyy (the triangle inequality of moments of "
        "inertia), found Izz 1.451e+07 > Ixx + Iyy 1.072e+07 kg m^2",
    ),
    (
        {"controls.throttle.min": "-20%"},
        "--set controls.throttle.min: expected a throttle min >= 0 (or declare reverse "
        "thrust with propulsion.reverse: true), found -0.2",
    ),
    (
        {"limits.alpha.max": "-15 deg"},
        "--set limits.alpha: expected min < max, found min -10 deg >= max -15 deg",
    ),
    (
        {"propulsion.reverse": "yes"},
        "--set propulsion.reverse: expected true or false, found 'yes'",
    ),
]


@pytest.mark.parametrize(("overrides", "message"), BAD_SETS, ids=[str(o) for o, _ in BAD_SETS])
def test_impossible_overrides_name_the_set(overrides, message):
    with pytest.raises(DeckError) as info:
        sf.load_deck("aircraft/a310.yaml", overrides)
    assert str(info.value) == message


def test_reverse_thrust_allows_a_negative_throttle():
    deck = sf.load_deck(
        "aircraft/a310.yaml", {"propulsion.reverse": "true", "controls.throttle.min": -0.5}
    )
    assert deck["propulsion.reverse"] is True and deck["controls.throttle.min"] == -0.5
    assert sf.load_deck("aircraft/a310.yaml")["propulsion.reverse"] is False
    assert "propulsion.reverse" not in deck.numbers  # a structural flag, not a parameter
    # a descent that needs a negative throttle trims with reverse thrust, not without
    model = sf.build_model(deck)
    op = sf.trim(model, V=250, H=4000, gamma=math.radians(-10))
    assert op.controls["throttle"] == pytest.approx(-0.472, abs=1e-3)


def test_positive_paths_are_the_declared_ones():
    assert POSITIVE_PATHS == {
        "mass.m",
        "mass.Iyy",
        "mass.Ixx",
        "mass.Izz",
        "geometry.S",
        "geometry.c",
        "geometry.b",
        "propulsion.T_max",
        "propulsion.rho_0",
        "propulsion.V_0",
        "environment.gravity",
    }
    assert leaf_valid("mass.m", np.array([1.0, 0.0, -1.0, np.nan])).tolist() == [
        True,
        False,
        False,
        False,
    ]
    assert leaf_valid("aero.CL.alpha", np.array([-1.0, np.inf])).tolist() == [True, False]


def test_relations_vectorise_and_skip_unset_values():
    values = {
        "mass.Ixx": np.array([1.0, 1.0]),
        "mass.Iyy": 2.0,
        "mass.Izz": np.array([3.0, 3.5]),
        "mass.Ixz": None,
    }
    failed = {r.key: f.tolist() for r, f in violations(values)}
    assert failed == {"mass.Izz": [False, True]}  # a flat body (Izz = Ixx + Iyy) is legal
    assert [r.key for r in RELATIONS][:4] == ["mass.Iyy", "mass.Ixx", "mass.Izz", "mass.Ixz"]
    for name in ("a310", "mirage", "vant"):
        assert not list(violations(sf.load_deck(f"aircraft/{name}.yaml").values))


def test_inertias_are_checked_only_when_all_three_are_given(tmp_path):
    path = tmp_path / "two.yaml"
    path.write_text(
        BASE.replace("  Izz: 14.51e6 kg m^2\n", "").replace("  Ixz: -3.3e4 kg m^2\n", "")
    )
    deck = sf.load_deck(path, {"mass.Ixx": "1e9 kg m^2"})  # no Izz: no triangle to break
    assert deck["mass.Izz"] is None


# --------------------------------------------------------------------------- conditions
BAD_CONDITIONS = [
    (
        {"V": 250, "H": 0, "gamma": "3.2"},  # radians by mistake: 183 deg
        "expected a flight-path angle gamma with |gamma| < 90 deg, found '3.2' (183.3 deg)",
    ),
    (
        {"V": 250, "H": 0, "gamma": 3.2},
        "expected a flight-path angle gamma with |gamma| < 90 deg, found 3.2 rad (183.3 deg)",
    ),
    (
        {"V": 250, "H": 0, "gamma": "90 deg"},
        "expected a flight-path angle gamma with |gamma| < 90 deg, found '90 deg' (90 deg)",
    ),
    (
        {"V": 250, "H": 0, "gamma": "-90deg"},
        "expected a flight-path angle gamma with |gamma| < 90 deg, found '-90deg' (-90 deg)",
    ),
    (
        {"V": 250, "H": "-20000"},
        "expected an altitude H from -5000 m to 84852 m (the 1976 standard atmosphere, "
        "geopotential altitude), found '-20000'",
    ),
    (
        {"V": 250, "H": "-20000 ft"},
        "expected an altitude H from -5000 m to 84852 m (the 1976 standard atmosphere, "
        "geopotential altitude), found '-20000 ft' (-6096 m)",
    ),
    (
        {"V": 250, "H": 84853},
        "expected an altitude H from -5000 m to 84852 m (the 1976 standard atmosphere, "
        "geopotential altitude), found 84853 m",
    ),
    ({"V": 0, "H": 0}, "expected a positive airspeed V, found 0 m/s"),
    ({"V": "-1 kt", "H": 0}, "expected a positive airspeed V, found '-1 kt'"),
]


@pytest.mark.parametrize(
    ("values", "message"), BAD_CONDITIONS, ids=[str(v) for v, _ in BAD_CONDITIONS]
)
def test_conditions_outside_their_range(values, message):
    with pytest.raises(ConditionError) as err:
        resolve(SPEC, values)
    assert err.value.message == message


def test_condition_range_ends_and_the_geometric_altitude():
    gamma, H = SPEC.condition("gamma"), SPEC.condition("H")
    assert parse_value(gamma, "89.999 deg") == pytest.approx(math.radians(89.999))
    assert parse_value(H, -5000) == -5000.0 and parse_value(H, "84852 m") == 84852.0
    geometric = {"altitude": "geometric"}
    assert parse_value(H, "86 km", geometric) == 86000.0  # the standard's 86 km geometric
    assert parse_value(H, -5000, (("altitude", "geometric"),)) == -5000.0  # Model.options pairs
    with pytest.raises(ConditionError) as err:
        parse_value(H, 86001, geometric)
    assert err.value.message == (
        "expected an altitude H from -5000 m to 86000 m (the 1976 standard atmosphere, "
        "geometric altitude), found 86001 m"
    )


def test_deck_options_are_the_models():
    deck = sf.load_deck("aircraft/a310.yaml", {"atmosphere.altitude": "geometric"})
    assert dict(deck.options) == dict(sf.build_model(deck).options)
    assert dict(deck.options)["altitude"] == "geometric"


def test_every_entry_point_refuses_conditions_out_of_range(capsys):
    model = sf.build_model(sf.load_deck("aircraft/a310.yaml"))
    with pytest.raises(UsageError) as err:
        sf.trim(model, V=250, H=-20000)
    assert str(err.value).startswith("condition: expected an altitude H from -5000 m")
    assert main(["trim", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=0", "-c", "gamma=3.2"]) == 2
    err_text = capsys.readouterr().err
    assert err_text == (
        "symflight: error: -c gamma=3.2: expected a flight-path angle gamma with "
        "|gamma| < 90 deg, found '3.2' (183.3 deg)\n"
    )
    assert main(["trim", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=-20000"]) == 2
    assert capsys.readouterr().err == (
        "symflight: error: -c H=-20000: expected an altitude H from -5000 m to 84852 m "
        "(the 1976 standard atmosphere, geopotential altitude), found '-20000'\n"
    )


# --------------------------------------------------------------------------- studies
def study(tmp_path, body: str) -> str:
    path = tmp_path / "s.yaml"
    path.write_text(f"aircraft: {ROOT}/aircraft/a310.yaml\n" + textwrap.dedent(body).lstrip())
    return str(path)


BAD_STUDIES = [
    (  # the case: a normal draw of mass.m with rel 2 gives negative masses
        """
        grid: {V: [250 m/s], H: [0 m]}
        samples: {num: 100, seed: 1, vary: {mass.m: {dist: normal, rel: 2}}}
        """,
        "3 samples.vary.mass.m: 27 of 100 draws are invalid (the first, draw 3: expected a "
        "positive mass, found -192758.0); narrow or bound the distribution",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m]}
        samples: {num: 50, seed: 1, vary: {mass.Izz: {dist: normal, rel: 0.1}}}
        """,
        "3 samples.vary.mass.Izz: 13 of 50 draws are invalid (the first, draw 1: expected "
        "Izz <= Ixx + Iyy (the triangle inequality of moments of inertia), found Izz "
        "1.57022e+07 > Ixx + Iyy 1.527e+07 kg m^2); narrow or bound the distribution",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m]}
        samples: {num: 20, seed: 3, vary: {geometry.b: {dist: uniform, low: -1 m, high: 5 m}}}
        """,
        "3 samples.vary.geometry.b.low: expected a positive length, found '-1 m'",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m], mass.m: [120 t, -5 t]}
        """,
        "2 grid.mass.m[1]: expected a positive mass, found '-5 t'",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m], mass.Izz: [14e6, 2e7]}
        """,
        "2 grid.mass.Izz: expected Izz <= Ixx + Iyy (the triangle inequality of moments of "
        "inertia), found Izz 2e+07 > Ixx + Iyy 1.527e+07 kg m^2",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m], controls.throttle.min: [-0.5, 0]}
        """,
        "2 grid.controls.throttle.min: expected a throttle min >= 0 (or declare reverse "
        "thrust with propulsion.reverse: true), found -0.5",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m], mass.Ixx: [5e6, 6e6]}
        cases:
          - {mass.Iyy: 9.72e6}
          - {mass.Iyy: 8e6}
        """,
        "5 cases[1].mass.Iyy: expected Izz <= Ixx + Iyy (the triangle inequality of moments "
        "of inertia), found Izz 1.451e+07 > Ixx + Iyy 1.3e+07 kg m^2",
    ),
    (
        """
        set: {controls.throttle.min: -0.1}
        grid: {V: [250 m/s], H: [0 m]}
        """,
        "2 set.controls.throttle.min: expected a throttle min >= 0 (or declare reverse thrust "
        "with propulsion.reverse: true), found -0.1",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m, -20000 m]}
        """,
        "2 grid.H[1]: expected an altitude H from -5000 m to 84852 m (the 1976 standard "
        "atmosphere, geopotential altitude), found '-20000 m' (-20000 m)",
    ),
    (
        """
        grid: {V: [250 m/s], H: {from: 0 m, to: 90 km, num: 3}}
        """,
        "2 grid.H.to: expected an altitude H from -5000 m to 84852 m (the 1976 standard "
        "atmosphere, geopotential altitude), found '90 km' (90000 m)",
    ),
    (
        """
        grid: {V: [250 m/s], H: [0 m]}
        condition: {gamma: 3.2}
        """,
        "3 condition.gamma: expected a flight-path angle gamma with |gamma| < 90 deg, found "
        "3.2 rad (183.3 deg)",
    ),
    (
        """
        grid: {V: [250 m/s]}
        cases: [{H: 0 m}, {H: 0 m, gamma: 95 deg}]
        """,
        "3 cases[1].gamma: expected a flight-path angle gamma with |gamma| < 90 deg, found "
        "'95 deg' (95 deg)",
    ),
]


@pytest.mark.parametrize(("body", "message"), BAD_STUDIES, ids=range(len(BAD_STUDIES)))
def test_study_values_get_the_decks_checks(tmp_path, body, message):
    path = study(tmp_path, body)
    with pytest.raises(StudyError) as err:
        load_study(path)
    assert str(err.value) == f"{path}:{message}"


def test_valid_samples_and_steps_still_load(tmp_path):
    plan = load_study(
        study(
            tmp_path,
            """
            grid: {V: [250 m/s], H: {from: 0 m, to: 84852 m, step: 20000 m}}
            samples: {num: 200, seed: 7, vary: {mass.m: {dist: normal, rel: 0.05}}}
            """,
        )
    )
    assert plan.n_points == 5 * 200 and np.all(plan.samples > 0)


# --------------------------------------------------------------------------- warnings
WARNINGS = [
    (
        {"aero.CL.alpha": -4.982},
        "--set aero.CL.alpha: lift slope C_Lα = -4.982 /rad is not positive: lift falls as α "
        "grows (implausible; check the sign)",
    ),
    (
        {"aero.CD.k2": -0.06},
        "--set aero.CD.k2: induced-drag factor k2 = -0.06 is negative: drag falls as lift "
        "grows (implausible; check the sign)",
    ),
    (
        {"aero.CD.zero": -0.01},
        "--set aero.CD.zero: zero-lift drag C_D0 = -0.01 is negative (implausible; check the sign)",
    ),
    (
        {"aero.Cm.alpha": 0.2},
        "--set aero.Cm.alpha: C_mα = 0.2 /rad is not negative: the airplane is statically "
        "unstable in pitch (legal; check the sign)",
    ),
    (
        {"geometry.b": 5e-324},
        "--set geometry.b: 4.94066e-324 m is far outside anything that flies (0.01 m to 1000 m)",
    ),
    (
        {"mass.m": "2000 t"},
        "--set mass.m: 2e+06 kg is far outside anything that flies (0.01 kg to 1e+06 kg)",
    ),
    (  # the inertia in the file is fine, the mass is not: said once, for the mass
        {"mass.m": "0.001 kg"},
        "--set mass.m: 0.001 kg is far outside anything that flies (0.01 kg to 1e+06 kg)",
    ),
    (
        {"aero.Cm.q": -5e4},
        "--set aero.Cm.q: -50000 is far outside any airplane's coefficients (|x| > 100)",
    ),
    (  # the design of issue 17 ended here, "targets met", without a word
        {"aero.Cm.q": -931},
        "--set aero.Cm.q: -931 is far outside any airplane's coefficients (|x| > 100)",
    ),
    (
        {"aero.Cm.q": "+50"},
        "--set aero.Cm.q: pitch damping C_mq = 50 is positive: the pitch rate would feed "
        "itself (implausible; check the sign)",
    ),
    (
        {"aero.Cl.p": 0.5},
        "--set aero.Cl.p: roll damping C_lp = 0.5 is positive: the roll rate would feed "
        "itself (implausible; check the sign)",
    ),
    (
        {"aero.Cn.r": 0.3},
        "--set aero.Cn.r: yaw damping C_nr = 0.3 is positive: the yaw rate would feed "
        "itself (implausible; check the sign)",
    ),
    (  # the largest shipped value is 38.3 (the F-16's C_Zq table): 100 is no airplane's
        {"aero.CL.alpha": 150},
        "--set aero.CL.alpha: 150 is far outside any airplane's coefficients (|x| > 100)",
    ),
    (
        {"controls.elevator.max": 20},
        "--set controls.elevator.max: 20 rad (1146 deg) is beyond 90 deg (a bare number is "
        "radians: degrees written without 'deg'?)",
    ),
    (
        {"propulsion.T_max": "1e9 N"},
        "--set propulsion.T_max: 1e+09 N is far outside anything that flies (0.01 N to 1e+07 N)",
    ),
]


@pytest.mark.parametrize(("overrides", "line"), WARNINGS, ids=[str(o) for o, _ in WARNINGS])
def test_implausible_values_are_one_line_warnings(overrides, line):
    deck = sf.load_deck("aircraft/a310.yaml", overrides)  # legal: no error
    assert deck.warnings == deck_warnings(deck) == [line]


def test_warnings_from_the_file_name_its_line(tmp_path):
    path = tmp_path / "w.yaml"
    text = BASE.replace("alpha: 4.982", "alpha: -4.982").replace("  Izz: 14.51e6 kg m^2\n", "")
    path.write_text(text.replace("Iyy: 9.72e6 kg m^2", "Iyy: 1e300 kg m^2"))  # no Izz: legal
    deck = sf.load_deck(path)
    assert deck.warnings == [
        f"{path}:20 aero.CL.alpha: lift slope C_Lα = -4.982 /rad is not positive: lift falls "
        "as α grows (implausible; check the sign)",
        f"{path}:9 mass.Iyy: 1e+300 kg m^2 gives a radius of gyration sqrt(Iyy/m) = 2.89e+147 "
        "m, far outside anything that flies (0.01 m to 100 m)",
    ]
    assert all("\n" not in w for w in deck.warnings)


TABLE_WARNINGS = [
    (  # issue 17's case: no word before
        {"aero.Cn.tables.r.data[3]": 1e300},
        [
            "--set aero.Cn.tables.r.data[3]: yaw damping C_nr = 1e+300 is positive: the yaw "
            "rate would feed itself (implausible; check the sign)",
            "--set aero.Cn.tables.r.data[3]: 1e+300 is far outside any airplane's coefficients "
            "(|x| > 100)",
        ],
    ),
    (
        {"aero.Cm.tables.base.scale": -500},
        "--set aero.Cm.tables.base.scale: -500 is far outside any airplane's coefficients "
        "(|x| > 100)",
    ),
    (  # a damping table's entry (C_mq at α = 5°) of the wrong sign, like the number's
        {"aero.Cm.tables.q.data[3]": 2},
        "--set aero.Cm.tables.q.data[3]: pitch damping C_mq = 2 is positive: the pitch rate "
        "would feed itself (implausible; check the sign)",
    ),
    (  # a negative scale turns all twelve: one line, naming the scale
        {"aero.Cl.tables.p.scale": -1},
        "--set aero.Cl.tables.p.scale: 12 of its 12 entries, the largest: roll damping C_lp = "
        "0.443 is positive: the roll rate would feed itself (implausible; check the sign)",
    ),
    (
        {"aero.Cn.tables.r.data[3]": 1, "aero.Cn.tables.r.data[4]": 1.5},
        "--set aero.Cn.tables.r: 2 of its 12 entries, the largest: yaw damping C_nr = 1.5 is "
        "positive: the yaw rate would feed itself (implausible; check the sign)",
    ),
    (  # a table that is no damping derivative (C_l of r̂) may be positive: no warning
        {"aero.Cl.tables.r.data[3]": 0.9, "propulsion.turbine.maximum.data[5]": "1e9 N"},
        "--set propulsion.turbine.maximum.data[5]: 1e+09 N is far outside anything that "
        "flies (thrust up to 1e+07 N)",
    ),
    (
        {"propulsion.turbine.maximum.data[5]": "1e9 N"},
        "--set propulsion.turbine.maximum.data[5]: 1e+09 N is far outside anything that "
        "flies (thrust up to 1e+07 N)",
    ),
]


@pytest.mark.parametrize(
    ("overrides", "line"), TABLE_WARNINGS, ids=[str(o) for o, _ in TABLE_WARNINGS]
)
def test_a_table_entry_gets_the_same_checks(overrides, line):
    """``--set '<table>.data[k]=…'`` (the F-16's issue-17 case) warns like any number."""
    deck = sf.load_deck("aircraft/f16.yaml", overrides)
    assert deck.warnings == (line if isinstance(line, list) else [line])


def test_the_damping_tables_are_the_rate_terms_of_the_moments():
    from symflight.io.plausibility import damping_tables

    tables = [t for t, _ in sf.load_deck("aircraft/f16.yaml").tables]
    assert damping_tables(tables) == {
        "aero.Cm.tables.q": "aero.Cm.q",
        "aero.Cl.tables.p": "aero.Cl.p",
        "aero.Cn.tables.r": "aero.Cn.r",
    }


def test_a_table_entry_from_the_file_names_its_tables_line(tmp_path):
    text = (ROOT / "aircraft" / "f16.yaml").read_text()
    old = "data: [-8.8, -25.8, -28.9"
    assert text.count(old) == 1
    path = tmp_path / "f16.yaml"
    path.write_text(text.replace(old, "data: [-8800, -25.8, -28.9"))
    line = text[: text.index(old)].count("\n") + 1
    assert sf.load_deck(path).warnings == [
        f"{path}:{line} aero.CZ.tables.q.data[0]: -8800 is far outside any airplane's "
        "coefficients (|x| > 100)"
    ]


def test_a_non_finite_table_entry_is_refused():
    with pytest.raises(DeckError) as info:
        sf.load_deck("aircraft/f16.yaml", {"aero.Cn.tables.r.data[3]": "inf"})
    assert str(info.value) == (
        "--set aero.Cn.tables.r.data[3]: expected a finite number, found inf"
    )


def test_implausible_change_says_what_is_new_and_a_flipped_sign():
    """design's check of its freed numbers: the deck's own ranges, only what the change made
    implausible, and a derivative whose sign flipped."""
    values = sf.load_deck("aircraft/a310.yaml", {"aero.Cm.alpha": 0.1}).values
    assert implausible_change(values, {"aero.Cm.q": -8.0}) == []  # (C_mα >= 0 is the deck's)
    assert implausible_change(values, {"aero.Cm.q": -931.0}) == [
        ("aero.Cm.q", "-931 is far outside any airplane's coefficients (|x| > 100)")
    ]
    assert implausible_change(values, {"aero.Cm.q": 2.0}) == [
        (
            "aero.Cm.q",
            "pitch damping C_mq = 2 is positive: the pitch rate would feed itself "
            "(implausible; check the sign)",
        ),
        (
            "aero.Cm.q",
            "changed sign, -7.5 -> 2 (a derivative of the other sign is another airplane; "
            "check that this is what was meant)",
        ),
    ]
    assert implausible_change(values, {"aero.CL.q": 0.2}) == [
        (
            "aero.CL.q",
            "changed sign, -0.35 -> 0.2 (a derivative of the other sign is another airplane; "
            "check that this is what was meant)",
        )
    ]
    assert implausible_change(values, {"aero.CL.zero": -0.1}) == []  # (a C_L0, no derivative)
    big = implausible_change(values, {"mass.m": 2e6})  # a mass beyond An-225's
    assert big == [("mass.m", "2e+06 kg is far outside anything that flies (0.01 kg to 1e+06 kg)")]


def test_implausible_change_of_table_entries():
    """A table term times a variable is a derivative (its entries' signs are checked), a base
    table is a coefficient's value (a C_m of -0.005 may well become +0.005)."""
    deck = sf.load_deck("aircraft/f16.yaml")
    values, tables = {**deck.values, **deck.parameters}, [t for t, _ in deck.tables]
    base = "aero.Cm.tables.base.data[12]"
    assert values[base] == -0.009
    assert implausible_change(values, {base: -values[base]}, tables) == []
    entry = "aero.Cm.tables.q.data[3]"
    assert values[entry] == -5.26
    assert implausible_change(values, {entry: 1.0}, tables) == [
        (
            entry,
            "pitch damping C_mq = 1 is positive: the pitch rate would feed itself "
            "(implausible; check the sign)",
        ),
        (
            entry,
            "changed sign, -5.26 -> 1 (a derivative of the other sign is another airplane; "
            "check that this is what was meant)",
        ),
    ]
    rate = "aero.CY.tables.p.data[3]"  # C_Yp(α): a derivative, not a damping
    assert values[rate] == 0.11
    assert implausible_change(values, {rate: -0.2}, tables) == [
        (
            rate,
            "changed sign, 0.11 -> -0.2 (a derivative of the other sign is another airplane; "
            "check that this is what was meant)",
        )
    ]


def test_shipped_decks_have_no_warnings():
    for name in ("a310", "mirage", "vant", "f16"):
        deck = sf.load_deck(f"aircraft/{name}.yaml")
        assert deck.warnings == [] and implausible(deck.values) == []


def test_a_statically_unstable_airplane_still_trims():
    deck = sf.load_deck("aircraft/a310.yaml", {"aero.Cm.alpha": 0.05})
    assert len(deck.warnings) == 1
    op = sf.trim(sf.build_model(deck), V=250, H=4000)
    assert op.converged


# --------------------------------------------------------------------------- simulate
@pytest.fixture(scope="module")
def a310_trim():
    return sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml")), V=250, H=4000)


BAD_SIMULATIONS = [
    (
        {},
        {"throttle": 5.0},
        "--step throttle: the held throttle 580.3 % is outside controls.throttle (0 % to "
        "100 %): trim 80.35 % + step 500 %",
    ),
    (
        {},
        {"elevator": math.radians(-20)},
        "--step elevator: the held elevator -22.69 deg is outside controls.elevator (-20 deg "
        "to 20 deg): trim -2.688 deg + step -20 deg",
    ),
    (
        {"alpha": math.radians(19)},
        {},
        "--perturb alpha: the initial alpha 21.27 deg is outside limits.alpha (-10 deg to "
        "20 deg): trim 2.267 deg + perturbation 19 deg",
    ),
    (
        {"V": -250.0},
        {},
        "--perturb V: trim 250 m/s + perturbation -250 m/s: expected a positive airspeed V, "
        "found 0 m/s",
    ),
    (  # the perturbation's own range comes first
        {"V": -300.0},
        {},
        "--perturb V: expected a perturbation of V from -250 m/s to 250 m/s (the trim speed), "
        "found -300 m/s",
    ),
    (
        {"gamma": 2.0},
        {},
        "--perturb gamma: trim 0 deg + perturbation 114.6 deg: expected a flight-path angle "
        "gamma with |gamma| < 90 deg, found 2 rad (114.6 deg)",
    ),
    (
        {"H": -1e4},
        {},
        "--perturb H: trim 4000 m + perturbation -1e+04 m: expected an altitude H from -5000 "
        "m to 84852 m (the 1976 standard atmosphere, geopotential altitude), found -6000 m",
    ),
]


@pytest.mark.parametrize(
    ("perturb", "steps", "message"), BAD_SIMULATIONS, ids=range(len(BAD_SIMULATIONS))
)
def test_simulate_refuses_inputs_outside_the_decks_limits(a310_trim, perturb, steps, message):
    from symflight.analysis.simulate import simulate

    with pytest.raises(UsageError) as err:
        simulate(a310_trim, perturb, steps, duration=10.0)
    assert str(err.value) == message


def test_simulate_duration_is_bounded(a310_trim):
    from types import SimpleNamespace

    from symflight.analysis.simulate import MAX_DURATION, default_duration, simulate, time_grid

    assert MAX_DURATION == 1e5
    with pytest.raises(UsageError) as err:
        simulate(a310_trim, {"alpha": 0.01}, duration=1e9)
    assert str(err.value) == "--duration: expected at most 100000 s (27.8 h), found 1e+09 s"
    assert time_grid(1e5)[-1] == 1e5
    # a real root so slow that the rule's 3/|σ| would be 3e8 s
    slow = SimpleNamespace(
        oscillatory=False, period=None, eigenvalues=(-1e-8,), time_to_double=None
    )
    assert default_duration([slow]) == MAX_DURATION


def test_simulate_command_line_limits(tmp_path, capsys):
    base = ["simulate", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000", "--out", str(tmp_path)]
    assert main([*base, "--step", "throttle=500%"]) == 2
    assert capsys.readouterr().err == (
        "symflight: error: --step throttle=500%: the held throttle 580.3 % is outside "
        "controls.throttle (0 % to 100 %): trim 80.35 % + step 500 %\n"
    )
    assert main([*base, "--perturb", "alpha=1deg", "--duration", "1e9"]) == 2
    assert capsys.readouterr().err == (
        "symflight: error: --duration 1e9: expected at most 100000 s (27.8 h), found 1e+09 s\n"
    )
    # a response that leaves limits.alpha later in the run is cut there with a warning, not
    # an error
    args = [
        *base,
        "--step",
        "elevator=-2deg",
        "--duration",
        "20",
        "--set",
        "limits.alpha.max=3deg",
    ]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert err == (
        "symflight: warning: the response left the model's validity at t = 0.3822 s: "
        "alpha > 3 deg (limits.alpha); cut there\n"
    )


# --------------------------------------------------------------------------- check tolerances
@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        ("--rtol", "nan", "--rtol nan: expected a positive finite tolerance, found nan"),
        ("--rtol", "-1", "--rtol -1: expected a positive finite tolerance, found -1"),
        ("--rtol", "inf", "--rtol inf: expected a positive finite tolerance, found inf"),
        ("--rtol", "0", "--rtol 0: expected a positive finite tolerance, found 0"),
        (
            "--atol=",
            "-1e-9",
            "--atol -1e-09: expected a non-negative finite tolerance, found -1e-09",
        ),
    ],
)
def test_check_tolerances_must_be_positive_finite(capsys, option, value, message):
    given = [option + value] if option.endswith("=") else [option, value]
    fd = ["check", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000", "--fd", *given]
    assert main(fd) == 2
    assert capsys.readouterr().err == f"symflight: error: {message}\n"


def test_check_tolerance_api(a310_trim):
    from symflight.analysis.checks import check_tolerance, fd_check

    assert check_tolerance(1e-6, "rtol") == 1e-6 and check_tolerance(0, "atol", zero=True) == 0
    with pytest.raises(UsageError) as err:
        fd_check(sf.linearize(a310_trim), rtol=math.nan)  # nan used to pass every entry
    assert str(err.value) == "rtol nan: expected a positive finite tolerance, found nan"


def test_report_responses_stay_inside_the_limits():
    """The report's declared responses obey the same limits: near the α limit the 1° step
    of α(0) goes the other way, and so does an elevator step that would pass its stop."""
    from symflight.physics.eom.longitudinal import MODEL

    op = sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml")), V=67, H=0)
    lin = sf.linearize(op)
    sizes = {r.name: r.size(op, lin) for r in MODEL.responses}
    assert op.states["alpha"] == pytest.approx(math.radians(19.68), abs=1e-3)
    assert sizes["alpha"] == ({"alpha": -math.radians(1)}, {})
    deck = sf.load_deck("aircraft/a310.yaml", {"controls.elevator.min": "-2.7 deg"})
    op = sf.trim(sf.build_model(deck), V=250, H=4000)  # trim elevator -2.69 deg
    lin = sf.linearize(op)
    step = MODEL.responses[2].size(op, lin)[1]["elevator"]
    assert step > 0  # the nose-up (negative) step would pass -2.7 deg


def test_study_relations_in_blocks_give_the_same_answer(tmp_path, monkeypatch):
    """Relations over many combinations are evaluated in blocks; the answer is the same."""
    import symflight.study.schema as schema

    path = study(
        tmp_path,
        """
        grid: {V: [250 m/s], H: [0 m], mass.Ixx: [5e6, 6e6, 4e6, 4.5e6, 5.2e6]}
        samples: {num: 40, seed: 2, vary: {mass.Izz: {dist: normal, rel: 0.1}}}
        """,
    )
    messages = []
    for block in (schema._RELATION_BLOCK, 40, 7, 1):
        monkeypatch.setattr(schema, "_RELATION_BLOCK", block)
        with pytest.raises(StudyError) as err:
            load_study(path)
        messages.append(str(err.value))
    assert len(set(messages)) == 1
    assert " samples.vary.mass.Izz: " in messages[0] and " of 40 draws are invalid" in messages[0]
