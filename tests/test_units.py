"""Unit parsing: values with units become SI and radians, once."""

from __future__ import annotations

import json
import math
from fractions import Fraction

import pytest

from symflight.io.units import STANDARD_GRAVITY, QuantityError, parse_quantity

GOOD = [
    ("-2 deg", "angle", math.radians(-2)),
    ("-2deg", "angle", math.radians(-2)),
    ("3°", "angle", math.radians(3)),
    ("0.1", "angle", 0.1),
    (0.1, "angle", 0.1),
    (7, "length", 7.0),
    ("13000 ft", "length", 3962.4),
    ("13000ft", "length", 3962.4),
    ("2 km", "length", 2000.0),
    ("486 kt", "speed", 486 * 1852 / 3600),
    ("900 km/h", "speed", 250.0),
    ("1000 ft/min", "speed", 5.08),
    ("250 m/s", "speed", 250.0),
    ("120 t", "mass", 120000.0),
    ("1 lb", "mass", 0.45359237),
    ("240 kN", "force", 240000.0),
    ("1 lbf", "force", 4.4482216152605),
    ("260 m^2", "area", 260.0),
    ("1 ft^2", "area", 0.09290304),
    ("9.72e6 kg m^2", "inertia", 9.72e6),
    ("1.225 kg/m^3", "density", 1.225),
    ("80 %", "fraction", 0.8),
    ("80%", "dimensionless", 0.8),
    ("0.087 /deg", "dimensionless", 0.087 * 180 / math.pi),
    ("5 deg/s", "angular_rate", math.radians(5)),
    ("1e-3", "dimensionless", 1e-3),
    (".5", "dimensionless", 0.5),
    ("+4.", "dimensionless", 4.0),
]


@pytest.mark.parametrize(("text", "dimension", "expected"), GOOD)
def test_parse(text, dimension, expected):
    assert parse_quantity(text, dimension) == pytest.approx(expected, rel=1e-14)


BAD = [
    ("abc", "dimensionless", "expected a number, found 'abc'"),
    ("", "dimensionless", "expected a number, found ''"),
    (
        "1 2",
        "length",
        "expected a length (a number in m or e.g. '13000 ft'), found unknown unit '2' "
        "(known units: m, km, cm, mm, ft, in, nmi)",
    ),
    (
        "13000 furlong",
        "length",
        "expected a length (a number in m or e.g. '13000 ft'), found unknown "
        "unit 'furlong' (known units: m, km, cm, mm, ft, in, nmi)",
    ),
    (
        "3 ft",
        "angle",
        "expected an angle (a number in rad or e.g. '-2 deg'), found '3 ft' (a length)",
    ),
    (True, "dimensionless", "expected a number, found true"),
    (None, "speed", "expected a speed (a number in m/s or e.g. '486 kt'), found nothing"),
    ([1], "dimensionless", "expected a number, found a list"),
]


@pytest.mark.parametrize(("value", "dimension", "message"), BAD)
def test_bad(value, dimension, message):
    with pytest.raises(QuantityError) as info:
        parse_quantity(value, dimension)
    assert str(info.value) == message


def test_nan_and_inf_pass_through_for_callers_to_refuse():
    assert math.isnan(parse_quantity("nan"))
    assert parse_quantity("-inf") == -math.inf


# --------------------------------------------------------------------------- US customary
#: exact definitions (1959): 1 ft = 0.3048 m, 1 lb = 0.45359237 kg; g_n = 9.80665 m/s²
FT, LB, GN = Fraction("0.3048"), Fraction("0.45359237"), Fraction("9.80665")
LBF = LB * GN  # 4.4482216152605 N exactly
SLUG = LBF / FT  # lbf·s²/ft

US_CUSTOMARY = [
    ("1 ft", "length", FT),
    ("1 nmi", "length", Fraction(1852)),
    ("1 ft/s", "speed", FT),
    ("1 kt", "speed", Fraction(1852, 3600)),
    ("1 deg/s", "angular_rate", None),  # π/180, not a fraction
    ("1 lb", "mass", LB),
    ("1 slug", "mass", SLUG),
    ("1 lbf", "force", LBF),
    ("1 ft/s^2", "acceleration", FT),
    ("1 ft/s2", "acceleration", FT),
    ("1 ft/s²", "acceleration", FT),
    ("1 m/s^2", "acceleration", Fraction(1)),
    ("1 m/s²", "acceleration", Fraction(1)),
    ("1 ft^2", "area", FT**2),
    ("1 ft²", "area", FT**2),
    ("1 slug/ft^3", "density", SLUG / FT**3),
    ("1 slug/ft³", "density", SLUG / FT**3),
    ("1 slug ft^2", "inertia", SLUG * FT**2),
    ("1 slug*ft^2", "inertia", SLUG * FT**2),
    ("1 slug·ft²", "inertia", SLUG * FT**2),
    ("1 slug·ft^2", "inertia", SLUG * FT**2),
    ("1 kg·m²", "inertia", Fraction(1)),
]


@pytest.mark.parametrize(("text", "dimension", "exact"), US_CUSTOMARY, ids=lambda v: str(v))
def test_us_customary_factor_is_the_float_nearest_the_exact_value(text, dimension, exact):
    value = parse_quantity(text, dimension)
    if exact is None:
        assert value == math.pi / 180.0
    else:
        assert value == float(exact)  # bit for bit: the correctly rounded factor


def test_us_customary_exact_values():
    assert parse_quantity("1 lbf", "force") == 4.4482216152605
    assert parse_quantity("1 slug", "mass") == 14.593902937206364
    assert parse_quantity("1 lbf", "force") == 0.45359237 * STANDARD_GRAVITY  # lb at g_n
    assert parse_quantity("32.17 ft/s^2", "acceleration") == 32.17 * 0.3048
    assert parse_quantity("9.80665 m/s^2", "acceleration") == STANDARD_GRAVITY == 9.80665
    assert parse_quantity("1 slug ft^2", "inertia") == 1.3558179483314003
    assert parse_quantity("1 slug/ft^3", "density") == 515.3788183931962
    assert parse_quantity("1 ft²", "area") == 0.09290304
    assert parse_quantity("486 kt", "speed") == 486 * 1852 / 3600
    assert parse_quantity("1 kt", "speed") == 1852 / 3600


def test_us_customary_wrong_dimensions_are_refused_in_one_line():
    with pytest.raises(QuantityError) as info:
        parse_quantity("5000 lb", "force")  # lb is the pound mass: a thrust needs lbf
    assert str(info.value) == (
        "expected a force (a number in N or e.g. '240 kN'), found '5000 lb' "
        "(a mass; a pound-force is 'lbf')"
    )
    with pytest.raises(QuantityError) as info:
        parse_quantity("3 m", "acceleration")
    assert str(info.value) == (
        "expected an acceleration (a number in m/s^2 or e.g. '32.17 ft/s^2'), found '3 m' "
        "(a length)"
    )
    with pytest.raises(QuantityError) as info:
        parse_quantity("1 lbf", "mass")
    assert str(info.value) == (
        "expected a mass (a number in kg or e.g. '120 t'), found '1 lbf' (a force)"
    )
    with pytest.raises(QuantityError) as info:
        parse_quantity("1 g", "acceleration")  # gram or g? neither: not a unit here
    assert str(info.value) == (
        "expected an acceleration (a number in m/s^2 or e.g. '32.17 ft/s^2'), found unknown "
        "unit 'g' (known units: m/s^2, m/s2, m/s², ft/s^2, ft/s2, ft/s²)"
    )


def test_us_customary_units_in_a_deck_set_and_conditions(tmp_path, capsys):
    """The same units in a deck file, in --set and in -c."""
    from conftest import AIRCRAFT

    import symflight as sf
    from symflight.cli import main

    text = (AIRCRAFT / "vant.yaml").read_text()
    deck = sf.load_deck(AIRCRAFT / "vant.yaml")
    m, iyy, s = deck["mass.m"], deck["mass.Iyy"], deck["geometry.S"]
    us = sf.load_deck(
        AIRCRAFT / "vant.yaml",
        {
            "mass.m": f"{m / float(SLUG)!r} slug",
            "mass.Iyy": f"{iyy / float(SLUG * FT**2)!r} slug·ft²",
            "geometry.S": f"{s / float(FT**2)!r} ft^2",
            "propulsion.T_max": f"{deck['propulsion.T_max'] / float(LBF)!r} lbf",
            "propulsion.rho_0": f"{deck['propulsion.rho_0'] / float(SLUG / FT**3)!r} slug/ft^3",
        },
    )
    for path in ("mass.m", "mass.Iyy", "geometry.S", "propulsion.T_max", "propulsion.rho_0"):
        assert us[path] == pytest.approx(deck[path], rel=1e-15), path
    path = tmp_path / "us.yaml"
    path.write_text(text + "\nenvironment: {gravity: 32.17 ft/s^2}\n", encoding="utf-8")
    assert sf.load_deck(path)["environment.gravity"] == 32.17 * 0.3048
    argv = ["trim", str(path), "-c", "V=64kt", "-c", "H=1000ft", "--json"]
    assert main([*argv, "--set", "mass.m=1.5slug", "--set", "mass.Iyy=3 slug*ft^2"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["condition"]["V"] == 64 * 1852 / 3600 and record["condition"]["H"] == 304.8
    same = sf.load_deck(path, {"mass.m": 1.5 * float(SLUG), "mass.Iyy": 3 * float(SLUG * FT**2)})
    op = sf.trim(sf.build_model(same), V=64 * 1852 / 3600, H=304.8)
    assert record["trim"]["states"]["alpha"] == pytest.approx(op.states["alpha"], rel=1e-12)
