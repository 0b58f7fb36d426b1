"""Trim: residuals, golden values, limits and the one-line reasons."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import AIRCRAFT, CONDITIONS, deck_path
from reference_model import xdot

import symflight as sf
from symflight.errors import TrimError, UsageError


@pytest.fixture(scope="module")
def a310():
    return sf.build_model(sf.load_deck("aircraft/a310.yaml"))


CASES = [(name, cond) for name, conds in CONDITIONS.items() for cond in conds]


@pytest.mark.parametrize(("name", "condition"), CASES)
def test_trim_is_an_equilibrium(name, condition):
    deck = sf.load_deck(deck_path(name))
    op = sf.trim(sf.build_model(deck), condition)
    assert op.converged and op.status == "Solve_Succeeded"
    assert op.residual <= 1e-9
    # the independent numpy equations vanish there too
    f = np.real(xdot(op.x, op.u, deck.numbers))
    assert np.abs(f[:4]).max() <= 1e-9
    assert op.states["q"] == 0.0 and op.states["V"] == condition["V"]


# golden values: A310 at 250 m/s, 4000 m (geopotential), course deck
def test_a310_golden(a310):
    op = sf.trim(a310, V=250, H=4000)
    assert math.degrees(op.states["alpha"]) == pytest.approx(2.2671712, rel=1e-6)
    assert op.controls["throttle"] == pytest.approx(0.80347304, rel=1e-6)
    assert math.degrees(op.controls["elevator"]) == pytest.approx(-2.6880497, rel=1e-6)
    out = op.outputs
    assert out["rho"] == pytest.approx(0.8191289, rel=1e-6)
    assert out["CL"] == pytest.approx(0.1767276, rel=1e-6)
    assert out["Mach"] == pytest.approx(0.7702292, rel=1e-6)
    # lift balances weight less the thrust component at trim
    W = 120000 * 9.80665
    T, a = out["T"], op.states["alpha"] + math.radians(-2)
    assert out["L"] + T * math.sin(a) == pytest.approx(W, rel=1e-12)
    assert T * math.cos(a) == pytest.approx(out["D"], rel=1e-12)


def test_climb_and_geometric_altitude(a310):
    climb = sf.trim(a310, V=200, H=3000, gamma=math.radians(3))
    level = sf.trim(a310, V=200, H=3000)
    assert climb.controls["throttle"] > level.controls["throttle"] + 0.05
    assert climb.residual <= 1e-9
    geo = sf.trim(
        sf.build_model(sf.load_deck("aircraft/a310.yaml", {"atmosphere.altitude": "geometric"})),
        V=200,
        H=3000,
    )
    # geometric 3000 m is geopotential 2998.585 m: denser by -rho_H * 1.415 m
    dh = 3000.0 - 3000.0 * 6356766.0 / (6356766.0 + 3000.0)
    assert geo.outputs["rho"] / level.outputs["rho"] - 1 == pytest.approx(
        -level.outputs["rho_H"] * dh, rel=1e-3
    )


@pytest.mark.parametrize(
    ("overrides", "condition", "message"),
    [
        ({}, {"V": 60, "H": 0}, "no trim at V=60 m/s, H=0 m: needs alpha 24.1° (limit 20°)"),
        ({}, {"V": 330, "H": 0}, "no trim at V=330 m/s, H=0 m: needs throttle 1.28 (max 1)"),
        (
            {},
            {"V": 240, "H": 10000},
            "no trim at V=240 m/s, H=10000 m: needs throttle 1.0003 (max 1)",
        ),
        (
            {"controls.elevator.max": "5 deg", "controls.elevator.min": "-5 deg"},
            {"V": 120, "H": 0},
            "no trim at V=120 m/s, H=0 m: needs elevator -6.05° (min -5°)",
        ),
        (
            {},
            {"V": 250, "H": 4000, "gamma": math.radians(-10)},
            "no trim at V=250 m/s, H=4000 m, gamma=-10 deg: needs throttle -0.472 (min 0)",
        ),
    ],
)
def test_no_trim_reason(overrides, condition, message):
    model = sf.build_model(sf.load_deck("aircraft/a310.yaml", overrides))
    with pytest.raises(TrimError) as info:
        sf.trim(model, condition)
    assert str(info.value) == message
    assert info.value.needs  # what an unconstrained trim would need, in SI


def test_bad_condition(a310):
    with pytest.raises(UsageError, match="missing flight condition 'H'"):
        sf.trim(a310, V=250)
    with pytest.raises(UsageError, match="expected a positive airspeed V, found -5 m/s"):
        sf.trim(a310, V=-5, H=0)
    with pytest.raises(UsageError, match="unknown condition 'Vel'"):
        sf.trim(a310, Vel=5, H=0)


def test_operating_point_is_immutable_and_warm_startable(a310):
    op = sf.trim(a310, V=250, H=4000)
    with pytest.raises(AttributeError):
        op.residual = 0.0
    again = sf.trim(a310, V=251, H=4000, initial=op)
    assert again.iterations <= op.iterations
    assert again.to_dict()["converged"] is True
    assert "Airbus A310" in str(op) and "residual" in str(op)


def test_solver_options_merged(a310):
    op = sf.trim(a310, V=250, H=4000, solver_options={"ipopt.max_iter": 50})
    assert op.converged
    with pytest.raises(TrimError):
        sf.trim(a310, V=250, H=4000, solver_options={"ipopt.max_iter": 0})


@pytest.mark.parametrize(("name", "condition"), CASES)
def test_trim_guess_is_close(name, condition):
    """The equations of motion's starting point is within a few 1e-3 of the trim."""
    model = sf.build_model(sf.load_deck(deck_path(name)))
    op = sf.trim(model, condition)
    problem = model.trim_problem()
    cond = [op.condition[n] for n in problem.condition_names]
    guess = np.asarray(problem.guess(cond, model.param_values)).ravel()
    exact = np.array([op.states["alpha"], op.controls["throttle"], op.controls["elevator"]])
    assert np.abs(guess - exact).max() < 5e-3
    assert op.iterations <= 3


@pytest.mark.parametrize(("name", "condition"), CASES)
def test_newton_first_equals_ipopt(name, condition):
    """The default trim (Newton's method on the compiled step) is IPOPT's to 1e-12."""
    model = sf.build_model(sf.load_deck(deck_path(name)))
    newton = sf.trim(model, condition)
    ipopt = sf.trim(model, condition, method="ipopt")
    assert newton.method == "newton" and ipopt.method == "ipopt"
    assert newton.status == ipopt.status == "Solve_Succeeded"
    np.testing.assert_allclose(newton.x, ipopt.x, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(newton.u, ipopt.u, rtol=1e-12, atol=1e-14)
    assert newton.residual <= 1e-13 and newton.iterations <= 4
    lin_n, lin_i = sf.linearize(newton), sf.linearize(ipopt)
    np.testing.assert_allclose(lin_n.A, lin_i.A, rtol=1e-9, atol=1e-15)


def test_newton_outside_the_limits_falls_back_to_ipopt_with_the_same_reason(a310):
    with pytest.raises(TrimError) as auto:
        sf.trim(a310, V=330, H=0)
    with pytest.raises(TrimError) as ipopt:
        sf.trim(a310, V=330, H=0, method="ipopt")
    assert (
        str(auto.value)
        == str(ipopt.value)
        == ("no trim at V=330 m/s, H=0 m: needs throttle 1.28 (max 1)")
    )
    with pytest.raises(UsageError, match="expected one of auto, ipopt, found 'fsolve'"):
        sf.trim(a310, V=250, H=0, method="fsolve")


def test_the_trim_carries_its_validity_warnings():
    """``OperatingPoint.validity`` (records) and ``warnings`` (their lines): what the JSON
    record's ``"warnings"`` holds; none at the A310's normal point."""
    from symflight.io.records import trim_record

    f16 = sf.build_model(sf.load_deck(AIRCRAFT / "f16.yaml"))
    op = sf.trim(f16, V=2000 * 0.3048, H=30000 * 0.3048)
    assert [w.kind for w in op.validity] == ["engine", "breakpoint"]
    assert [(w.variable, w.side) for w in op.validity] == [("Mach", "above"), ("H", "on")]
    assert op.validity[0].value == pytest.approx(op.outputs["Mach"], rel=1e-15)
    assert op.validity[0].value == pytest.approx(2.01073, abs=1e-5)
    assert op.validity[1].paths == ("propulsion.turbine.military", "propulsion.turbine.maximum")
    assert op.warnings == [w.text for w in op.validity]
    assert trim_record(op, "f16.yaml", {})["warnings"] == op.warnings
    a310 = sf.trim(sf.build_model(sf.load_deck(AIRCRAFT / "a310.yaml")), V=250, H=4000)
    assert a310.validity == () and trim_record(a310, "a310.yaml", {})["warnings"] == []
