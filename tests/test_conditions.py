"""One flight-condition parser for the command line, the API, reports and studies."""

from __future__ import annotations

import math

import pytest

import symflight as sf
from symflight.analysis.conditions import ConditionError, parse_value, resolve
from symflight.physics.eom import get

SPEC = get("longitudinal")


@pytest.mark.parametrize(
    ("name", "value", "si"),
    [
        ("V", "486 kt", 486 * 1852 / 3600),
        ("V", 250, 250.0),
        ("H", "13000 ft", 13000 * 0.3048),
        ("gamma", "3 deg", math.radians(3)),
        ("gamma", -0.05, -0.05),
    ],
)
def test_values_in_si(name, value, si):
    assert parse_value(SPEC.condition(name), value) == pytest.approx(si, rel=1e-15)


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"V": -5, "H": 0}, "expected a positive airspeed V, found -5 m/s"),
        ({"V": "-5 kt", "H": 0}, "expected a positive airspeed V, found '-5 kt'"),
        ({"V": "nan", "H": 0}, "expected a finite number, found 'nan'"),
        (
            {"V": 250, "H": "4 kg"},
            "expected a length (a number in m or e.g. '13000 ft'), found '4 kg' (a mass)",
        ),
        ({"V": 250}, "missing flight condition 'H'"),
        ({"V": 250, "H": 0, "Hh": 1}, "unknown condition 'Hh'; did you mean 'H'?"),
    ],
)
def test_bad_conditions(values, message):
    with pytest.raises(ConditionError) as err:
        resolve(SPEC, values)
    assert err.value.message == message


def test_defaults_and_order():
    assert resolve(SPEC, {"H": "0 m", "V": 100}) == {"V": 100.0, "H": 0.0, "gamma": 0.0}


def test_every_entry_point_says_the_same(tmp_path, capsys):
    """The API, the report and the command line give the parser's message behind their prefix."""
    from symflight.cli import main
    from symflight.report import stability_report

    model = sf.build_model(sf.load_deck("aircraft/a310.yaml"))
    with pytest.raises(sf.UsageError) as api:
        sf.trim(model, V=-5, H=0)
    with pytest.raises(sf.UsageError) as report:
        stability_report("aircraft/a310.yaml", {"V": -5, "H": 0}, responses=False)
    assert (
        str(api.value)
        == str(report.value)
        == ("condition: expected a positive airspeed V, found -5 m/s")
    )
    assert main(["trim", "aircraft/a310.yaml", "-c", "V=-5", "-c", "H=0"]) == 2
    assert capsys.readouterr().err.strip() == (
        "symflight: error: -c V=-5: expected a positive airspeed V, found '-5'"
    )
