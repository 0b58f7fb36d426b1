"""Unit parsing: values with units become SI and radians, once."""

from __future__ import annotations

import math

import pytest

from symflight.units import QuantityError, parse_quantity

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
