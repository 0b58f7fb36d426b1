"""Engine-less decks: ``propulsion`` omitted (a glider, a JSBSim aircraft without engines).

No thrust: the dynamics equal those of the same deck with a power-law engine at zero
throttle (to rounding), the throttle's column of B is exactly zero, T, M_F, n_V and n_ρ
are 0.  The trims glide: γ is solved for instead of given (tan γ = −C_D/C_L exactly in
straight flight), in both models, also in turns; ``linearize`` and ``check --fd`` run; a
given γ is a one-line error (exit 2); a trim that solves for the throttle without a γ to
free (a plug-in's level-only trim) ends with one line (TrimError, exit 1).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml

import symflight as sf
from symflight import build_model, trim
from symflight.cli import main
from symflight.errors import DeckError, TrimError
from symflight.io.deck import load_deck_text
from symflight.physics.eom.longitudinal import MODEL, STEADY

GLIDER = {
    "name": "glider",
    "mass": {"m": "500 kg", "Iyy": "2000 kg m^2", "Ixx": "3000 kg m^2", "Izz": "4500 kg m^2"},
    "geometry": {"S": "12 m^2", "c": "1.0 m", "b": "15 m"},
    "aero": {
        "rates": {"length": "c", "factor": 2, "speed": "airspeed"},
        "CL": {"zero": 0.3, "alpha": 5.5, "elevator": 0.4},
        "CD": {"zero": 0.012, "k2": 0.02},
        "Cm": {"zero": 0.02, "alpha": -1.0, "q": -12, "elevator": -1.5},
        "CY": {"beta": -0.3},
        "Cl": {"beta": -0.1, "p": -0.5, "r": 0.1, "aileron": 0.2, "rudder": 0.01},
        "Cn": {"beta": 0.08, "p": -0.03, "r": -0.1, "aileron": -0.01, "rudder": -0.08},
    },
}
ENGINE = {"T_max": "5 kN", "V_0": "30 m/s", "n_V": 0, "n_rho": 1, "x_F": "1 m", "z_F": "0.3 m"}


def _deck(tree: dict):  # noqa: ANN202
    return load_deck_text(yaml.safe_dump(tree, sort_keys=False))


@pytest.mark.parametrize("eom", ["longitudinal", "six_dof"])
def test_no_thrust(eom: str) -> None:
    glider = build_model(_deck(GLIDER), eom)
    powered = build_model(_deck({**GLIDER, "propulsion": ENGINE}), eom)
    assert dict(glider.options)["engine"] == "none"
    rng = np.random.default_rng(19)
    for _ in range(5):
        x = {"V": rng.uniform(20, 40), "alpha": rng.uniform(-0.1, 0.2), "q": rng.normal(0, 0.1)}
        x["H"] = rng.uniform(0, 3000)
        x["gamma" if eom == "longitudinal" else "theta"] = rng.uniform(-0.1, 0.1)
        if eom == "six_dof":
            x.update(beta=rng.normal(0, 0.05), p=rng.normal(0, 0.1), r=rng.normal(0, 0.1))
        controls = {"elevator": rng.uniform(-0.1, 0.1), "throttle": rng.uniform(0, 1)}
        xs, us = glider.state_vector(x), glider.control_vector(controls)
        idle = powered.control_vector({**controls, "throttle": 0.0})
        np.testing.assert_allclose(
            glider.xdot(xs, us), powered.xdot(xs, idle), rtol=1e-14, atol=1e-14
        )
        out = glider.output_values(xs, us)
        assert out["T"] == out["M_F"] == out["n_V"] == out["n_rho"] == 0.0
        _, B = glider.fast_jacobians(xs, us, glider.param_values)
        assert np.all(B[:, list(glider.control_names).index("throttle")] == 0.0)
        assert np.any(B[:, list(glider.control_names).index("elevator")] != 0.0)


def test_glides() -> None:
    lon = trim(build_model(_deck(GLIDER)), V=30.0, H=1000.0)
    out = lon.outputs
    assert lon.converged and lon.controls["throttle"] == 0.0
    assert lon.states["gamma"] == pytest.approx(-math.atan(out["CD"] / out["CL"]), abs=1e-12)
    assert lon.states["gamma"] == pytest.approx(math.radians(-1.7771), abs=1e-5)
    six = build_model(_deck(GLIDER), "six_dof")
    level = trim(six, V=30.0, H=1000.0)
    for name in ("alpha", "theta"):
        assert level.states[name] == pytest.approx(
            (lon.states["alpha"] + (lon.states["gamma"] if name == "theta" else 0.0)), abs=1e-9
        )
    assert level.controls["elevator"] == pytest.approx(lon.controls["elevator"], abs=1e-9)
    turn = trim(six, V=30.0, H=1000.0, phi=math.radians(20))
    assert turn.converged and turn.outputs["ay"] == pytest.approx(0.0, abs=1e-12)
    assert turn.outputs["gamma"] < lon.states["gamma"] < 0.0  # a turn glides steeper


def test_commands_run_and_a_given_gamma_is_one_line(capsys, tmp_path) -> None:  # noqa: ANN001
    path = tmp_path / "glider.yaml"
    path.write_text(yaml.safe_dump(GLIDER, sort_keys=False))
    at = ["-c", "V=30", "-c", "H=1000"]
    assert main(["linearize", str(path), "--model", "six_dof", *at, "-c", "phi=20deg"]) == 0
    assert main(["check", str(path), *at, "--fd"]) == 0
    capsys.readouterr()
    assert main(["trim", str(path), *at, "-c", "gamma=0"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "unknown condition 'gamma'" in err, err


def test_a_trim_needing_thrust_is_one_line(capsys, tmp_path) -> None:  # noqa: ANN001
    """A plug-in's level-only trim (throttle solved, no γ to free) on an engine-less deck."""
    level = dataclasses.replace(
        STEADY,
        given=("V", "H"),
        assemble=lambda z, c, p: STEADY.assemble(z, {**c, "gamma": 0.0}, p),
    )
    sf.eom.register(dataclasses.replace(MODEL, name="level_only_19", trims=(level,)))
    try:
        model = build_model(_deck(GLIDER), "level_only_19")
        with pytest.raises(TrimError) as info:
            trim(model, V=30.0, H=1000.0)
        assert info.value.status == "no_propulsion"
        assert "the deck has no propulsion: the steady trim needs thrust" in str(info.value)
        path = tmp_path / "glider.yaml"
        path.write_text(yaml.safe_dump(GLIDER, sort_keys=False))
        argv = ["trim", str(path), "--model", "level_only_19", "-c", "V=30", "-c", "H=1000"]
        assert main(argv) == 1
        err = capsys.readouterr().err.strip()
        assert "\n" not in err and "the deck has no propulsion" in err, err
    finally:
        sf.eom.EOM.pop("level_only_19", None)


def test_a_propulsion_block_still_needs_its_engine() -> None:
    with pytest.raises(DeckError) as info:
        _deck({**GLIDER, "propulsion": {"alpha_F": "2 deg"}})
    assert "propulsion.T_max: missing required key" in str(info.value)
