"""Lateral-directional modes, their figures, Levels, approximations and responses (6-DOF)."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import CONDITIONS, ROOT, deck_path

import symflight as sf
from symflight.analysis.modal import batch_modes
from symflight.analysis.simulate import simulate
from symflight.errors import UsageError
from symflight.physics.eom.approximations import approximations
from symflight.report.data import stability_report

DECKS = ("a310.yaml", "vant.yaml", "mirage.yaml")
ALL = {"short_period", "phugoid", "height", "dutch_roll", "roll", "spiral", "heading", "range"}


def _model(deck: str, overrides: dict | None = None) -> sf.Model:
    return sf.build_model(sf.load_deck(deck_path(deck), overrides), "six_dof")


def _modes(op: sf.OperatingPoint) -> dict[str, sf.Mode]:
    return {m.name: m for m in sf.modes(sf.linearize(op))}


@pytest.mark.parametrize("deck", DECKS)
@pytest.mark.parametrize("extra", [{}, {"phi": 0.5}, {"beta": 0.03}])
def test_every_mode_is_labelled_level_turning_and_sideslipping(deck, extra):
    op = sf.trim(_model(deck), {**CONDITIONS[deck][0], **extra})
    modes = _modes(op)
    assert set(modes) == ALL
    assert modes["dutch_roll"].oscillatory and not modes["roll"].oscillatory
    assert modes["range"].eigenvalues == (0j, 0j) and modes["heading"].eigenvalues == (0j,)
    assert abs(modes["roll"].eigenvalues[0]) > abs(modes["spiral"].eigenvalues[0])


@pytest.mark.parametrize("deck", DECKS)
def test_phi_beta_is_the_eigenvector_ratio_and_studies_give_the_same(deck):
    op = sf.trim(_model(deck), {**CONDITIONS[deck][0], "phi": 0.3})
    lin = sf.linearize(op)
    dr = _modes(op)["dutch_roll"]
    lam, V = np.linalg.eig(lin.A)
    v = V[:, np.argmin(np.abs(lam - dr.eigenvalues[0]))]
    names = list(lin.state_names)
    expected = abs(v[names.index("phi")] / v[names.index("beta")])
    assert dr.phi_beta == pytest.approx(expected, rel=1e-10)
    assert dr.to_dict()["phi_beta"] == dr.phi_beta
    batch = batch_modes(lin.A[None], lin.state_names, op.model.spec.mode_families)
    assert batch["dutch_roll.phi_beta"][0] == pytest.approx(dr.phi_beta, rel=1e-12)
    for figure in ("wn", "zeta", "time_to_half"):
        for family in ("dutch_roll", "roll", "spiral"):
            exact = getattr(_modes(op)[family], figure)
            got = batch[f"{family}.{figure}"][0]
            if exact is None:  # (the Mirage's spiral diverges: no time to half)
                assert np.isnan(got)
            else:
                assert got == pytest.approx(exact, rel=1e-12)


def test_roll_and_spiral_merge_into_the_coupled_roll_spiral():
    """Little roll damping (C_lp = -0.05): one oscillation of p and φ, judged by 3.3.1.4."""
    model = _model("a310.yaml", {"aero.Cl.p": -0.05})
    op = sf.trim(model, V=150, H=0)
    modes = _modes(op)
    assert "roll_spiral" in modes and not {"roll", "spiral"} & set(modes)
    rs = modes["roll_spiral"]
    assert rs.oscillatory and rs.participation["p"] + rs.participation["phi"] > 0.5
    report = stability_report(
        deck_path("a310.yaml"),
        {"V": 150, "H": 0},
        model="six_dof",
        overrides={"aero.Cl.p": -0.05},
        responses=False,
    )
    verdicts = {v["criterion"]: v for v in report["flying_qualities"]["verdicts"]}
    zw = rs.zeta * rs.wn
    assert verdicts["roll_spiral"]["value"] == pytest.approx(zw, rel=1e-12)
    assert verdicts["roll_spiral"]["level"] == (
        1 if zw >= 0.5 else 2 if zw >= 0.3 else 3 if zw >= 0.15 else 4
    )
    assert verdicts["roll_mode"]["level"] is None  # no separate roll root


def test_lateral_approximations_are_the_closed_forms():
    """Dutch roll 2×2, L_p and the spiral's −E/D from the deck's numbers, written here again."""
    model = _model("a310.yaml")
    op = sf.trim(model, V=250, H=4000)
    la = approximations(op)["lateral"]
    p, out = model.param, op.outputs
    qS, b, V = out["qbar"] * p("geometry.S"), p("geometry.b"), 250.0
    s = b / (p("aero.rates.factor") * p("aero.rates.speed"))
    L = {
        k: qS * b * p(f"aero.Cl.{k}") * (s if k != "beta" else 1) / p("mass.Ixx")
        for k in ("beta", "p", "r")
    }
    N = {
        k: qS * b * p(f"aero.Cn.{k}") * (s if k != "beta" else 1) / p("mass.Izz")
        for k in ("beta", "p", "r")
    }
    Yb = qS * p("aero.CY.beta") / p("mass.m")
    assert la["roll"] == pytest.approx(L["p"], rel=1e-12)
    wn2 = (Yb / V) * N["r"] + N["beta"] * (1 - qS * p("aero.CY.r") * s / p("mass.m") / V)
    assert la["wn"] == pytest.approx(math.sqrt(wn2), rel=1e-12)
    g = 9.80665
    spiral = (
        (g / V)
        * (L["beta"] * N["r"] - L["r"] * N["beta"])
        / (L["p"] * N["beta"] - L["beta"] * N["p"] + g * L["beta"] / V)
    )
    assert la["spiral"] == pytest.approx(spiral, rel=1e-12)
    modes = _modes(op)
    # and they are approximations: within 10 % (Dutch roll ω_n, roll) of the exact modes here
    assert la["wn"] == pytest.approx(modes["dutch_roll"].wn, rel=0.1)
    assert la["roll"] == pytest.approx(modes["roll"].eigenvalues[0].real, rel=0.1)


def test_aileron_pulse_linear_and_nonlinear_agree_and_release():
    model = _model("a310.yaml")
    op = sf.trim(model, V=250, H=4000)
    lin = sf.linearize(op, states="lateral")
    assert lin.state_names == ("beta", "p", "r", "phi")
    sim = simulate(op, lin=lin, duration=20.0, pulses={"aileron": (math.radians(1), 1.0)})
    u = sim.controls_at(np.array([0.0, 0.999, 1.0, 5.0]))[:, lin.input_names.index("aileron")]
    assert list(u) == [math.radians(1), math.radians(1), 0.0, 0.0]
    assert max(sim.relative_difference().values()) < 1e-3
    phi = sim.deviation("phi")
    assert phi[-1] < -math.radians(1)  # C_lδa < 0: positive aileron rolls left and stays
    with pytest.raises(UsageError, match="outlasts the run"):
        simulate(op, lin=lin, duration=1.0, pulses={"aileron": (0.01, 2.0)})
    with pytest.raises(UsageError, match="positive pulse width"):
        simulate(op, lin=lin, duration=5.0, pulses={"aileron": (0.01, 0.0)})


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "symflight", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_command_line_six_dof_turn():
    run = _cli(
        "linearize",
        "aircraft/a310.yaml",
        "--model",
        "six_dof",
        "-c",
        "V=250",
        "-c",
        "H=4000",
        "-c",
        "phi=30deg",
        "--json",
    )
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    assert record["states"][:3] == ["V", "alpha", "beta"] and len(record["states"]) == 12
    assert record["trim"]["states"]["phi"] == pytest.approx(math.radians(30), rel=1e-12)
    names = {m["name"] for m in record["modes"]}
    assert ALL <= names


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ("--model", "sixdof"),
            "symflight: error: --model sixdof: unknown model 'sixdof'; did you mean 'six_dof'?",
        ),
        (
            ("--model", "six_dof", "-c", "Mach=0.7"),
            "symflight: error: -c Mach=0.7: expected at most one of V, Mach, EAS, CAS, found V and Mach",
        ),
        (
            ("--model", "six_dof", "-c", "phi=10deg", "-c", "n=1.2"),
            "symflight: error: -c n=1.2: expected at most one of turn_rate, phi, n, pitch_rate, found phi and n",
        ),
        (
            ("--model", "six_dof", "-c", "bank=10deg"),
            "symflight: error: -c bank=10deg: unknown condition 'bank'; expected one of: V, H, gamma, Mach, EAS, CAS",
        ),
    ],
)
def test_bad_six_dof_command_lines_are_one_line_and_exit_2(args, message):
    run = _cli("trim", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000", *args)
    assert run.returncode == 2
    assert run.stderr.strip() == message


# ------------------------------------------------------------------ non-finite A (issue 17)
def test_a_non_finite_linear_model_is_a_one_line_error_not_an_internal_one():
    """A table entry or derivative of 1e300 makes A infinite: exit 2, one line naming it."""
    for args in (
        ("aircraft/f16.yaml", "-c", "V=502ft/s", "-c", "H=0", "--set", "aero.Cn.tables.r.data[3]=1e300"),
        ("aircraft/a310.yaml", "--model", "six_dof", "-c", "V=250", "-c", "H=4000", "--set", "aero.Cn.r=1e300"),
    ):  # fmt: skip
        run = _cli("linearize", *args)
        assert run.returncode == 2, run.stderr
        errors = [line for line in run.stderr.splitlines() if "error" in line]
        assert len(errors) == 1 and "internal" not in errors[0], run.stderr
        assert "the linear model is not finite (A[" in errors[0]
        assert "= inf" in errors[0] and "modes cannot be computed" in errors[0]


def test_modes_of_a_non_finite_a_raise_and_a_study_keeps_the_other_points():
    from symflight.analysis.spectrum import ModesNotComputable

    op = sf.trim(
        sf.build_model(sf.load_deck(ROOT / "aircraft" / "a310.yaml"), model="six_dof"),
        V=250.0,
        H=4000.0,
    )
    lin = sf.linearize(op)
    bad = dataclasses.replace(lin, A=np.where(np.arange(144).reshape(12, 12) == 62, np.inf, lin.A))
    with pytest.raises(ModesNotComputable, match=r"A\[r, beta\] = inf"):
        sf.modes(bad)
    families = op.model.spec.mode_families
    stack = np.stack([lin.A, bad.A, lin.A])
    alpha = np.full(3, op.states["alpha"])
    got = batch_modes(stack, lin.state_names, families, {"alpha": alpha})
    one = {m.name: m for m in sf.modes(lin)}
    for k in (0, 2):
        assert got["dutch_roll.wn"][k] == pytest.approx(one["dutch_roll"].wn, rel=1e-12)
        assert got["roll.e1"][k] == pytest.approx(one["roll"].eigenvalues[0], rel=1e-12)
    assert np.isnan(got["dutch_roll.wn"][1]) and np.isnan(got["roll.e1"][1])
    assert got["unlabelled"].tolist() == [0, 12, 0]
    assert np.isnan(got["eigenvalues"][1]).all()
