"""The study output ``sensitivities``: batched columns equal to the single-point
:func:`symflight.analysis.sensitivity.sensitivities`, their units, NaN where a point did not trim,
and one-line errors for a bad ``sensitivities`` key."""

from __future__ import annotations

import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.analysis.sensitivity import sensitivities
from symflight.errors import StudyError
from symflight.study import load_study, run_study
from symflight.study.columns import column_units

A310 = f"""\
aircraft: {AIRCRAFT / "a310.yaml"}
grid:
  V: [100 m/s, 180 m/s, 250 m/s, 300 m/s]
  H: [0 m, 9000 m]
  mass.m: [100 t, 140 t]
condition: {{gamma: 0 deg}}
outputs: [trim, modes, sensitivities]
states: [V, gamma, q, alpha, H]
flying_qualities: {{class: III, category: B}}
sensitivities:
  of: [short_period.zeta, short_period.wn, trim.alpha, n_alpha, CAP, phugoid.period]
  wrt: [aero.Cm.q, mass.m, aero.CL.alpha, geometry.S]
plots:
  - {{y: "d(short_period.zeta)/d(aero.Cm.q)", x: V, series: H}}
"""

SIX_DOF = f"""\
aircraft: {AIRCRAFT / "mirage.yaml"}
model: six_dof
grid:
  V: [200 m/s, 250 m/s]
  phi: [0 deg, 30 deg]
condition: {{H: 3000 m}}
outputs: [trim, modes, sensitivities]
flying_qualities: {{class: IV, category: A}}
sensitivities:
  of: [dutch_roll.phi_beta, dutch_roll.zeta, roll.time_to_half, tau_R, trim.beta, CAP]
  wrt: [aero.Cn.r, mass.Ixx, aero.Cl.p, aero.Cm.q]
"""


def _run(tmp_path, text: str, plots: bool = False) -> tuple[dict, object]:
    path = tmp_path / "s.yaml"
    path.write_text(text)
    plan = load_study(path)
    run_study(plan, tmp_path / "out", workers=1, progress=False, plots=plots)
    return pq.read_table(tmp_path / "out" / "results.parquet"), plan


def _single(op, plan, of: str) -> np.ndarray:
    s = sensitivities(op, wrt=plan.sensitivity_wrt)
    if of.startswith("trim."):
        return s.trim[of[5:]]
    return s.modes[of] if of in s.modes else s.outputs[of]


def _check_points(table, plan, model_name, given, overrides) -> int:
    """Every trimmed point's columns against the single-point sensitivities (1e-9 rel)."""
    data = table.to_pydict()
    deck = sf.load_deck(plan.deck.source)
    checked = 0
    for k, status in enumerate(data["status"]):
        if status != "ok":
            continue
        changed = {p: data[p][k] for p in overrides}
        model = sf.build_model(deck.with_overrides(changed) if changed else deck, model_name)
        op = sf.trim(model, {n: data[n][k] for n in given})
        for of in plan.sensitivity_of:
            ref = _single(op, plan, of)
            for j, wrt in enumerate(plan.sensitivity_wrt):
                value = data[f"d({of})/d({wrt})"][k]
                assert value == pytest.approx(ref[j], rel=1e-9, abs=1e-300), (k, of, wrt)
        checked += 1
    return checked


def test_a310_grid_over_a_deck_value_equals_the_single_point(tmp_path):
    table, plan = _run(tmp_path, A310)
    # each point its own parameter vector: the mass is a grid axis
    assert _check_points(table, plan, None, ("V", "H", "gamma"), ("mass.m",)) >= 6
    data = table.to_pydict()
    failed = [k for k, s in enumerate(data["status"]) if s != "ok"]
    assert failed  # (too fast low down, too slow high up)
    for k in failed:
        for name in column_units(plan):
            if name.startswith("d("):
                assert data[name][k] is None or math.isnan(data[name][k])


def test_columns_carry_the_units_of_the_derivative(tmp_path):
    table, _ = _run(tmp_path, A310, plots=True)
    unit = {f.name: f.metadata[b"unit"].decode() for f in table.schema}
    assert unit["d(short_period.wn)/d(mass.m)"] == "rad/s/kg"
    assert unit["d(short_period.zeta)/d(geometry.S)"] == "1/m^2"
    assert unit["d(trim.alpha)/d(aero.Cm.q)"] == "rad"
    assert unit["d(CAP)/d(mass.m)"] == "1/(g s^2)/kg"
    assert unit["d(n_alpha)/d(aero.CL.alpha)"] == "g/rad"
    assert unit["d(phugoid.period)/d(aero.Cm.q)"] == "s"
    assert len([n for n in unit if n.startswith("d(")]) == 6 * 4
    assert list((tmp_path / "out").glob("d_short_period.zeta__d_aero.Cm.q_-vs-V-by-H.png"))


def test_six_dof_study_equals_the_single_point(tmp_path):
    table, plan = _run(tmp_path, SIX_DOF)
    assert _check_points(table, plan, "six_dof", ("V", "H", "phi"), ()) >= 3
    data = table.to_pydict()
    ok = [k for k, s in enumerate(data["status"]) if s == "ok"]
    # τ_R = 1/|λ_R| and time to half = ln 2/|λ_R|: their derivatives are in that ratio
    for k in ok:
        tau = data["d(tau_R)/d(aero.Cl.p)"][k]
        half = data["d(roll.time_to_half)/d(aero.Cl.p)"][k]
        assert half == pytest.approx(math.log(2.0) * tau, rel=1e-9)


def test_default_of_is_every_mode_wn_and_zeta_and_the_trim(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(
        A310.replace(
            "  of: [short_period.zeta, short_period.wn, trim.alpha, "
            "n_alpha, CAP, phugoid.period]\n",
            "",
        )
    )
    plan = load_study(path)
    assert plan.sensitivity_of == (
        "short_period.wn",
        "short_period.zeta",
        "phugoid.wn",
        "phugoid.zeta",
        "height.wn",
        "height.zeta",
        *(f"trim.{k}" for k in plan.unknowns),
    )
    assert plan.unknowns == ("alpha", "throttle", "elevator")


HEAD = f"aircraft: {AIRCRAFT / 'a310.yaml'}\ngrid: {{V: [200], H: [0]}}\n"
BAD = [
    (
        "outputs: [trim, sensitivities]",
        "s.yaml:3 outputs[1]: the output 'sensitivities' needs a key 'sensitivities: {of, wrt}'",
    ),
    (
        "sensitivities: {wrt: [mass.m]}",
        "s.yaml:3 sensitivities: given, but 'sensitivities' is not in outputs",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities: {of: [short_period.wn]}",
        "s.yaml:4 sensitivities.wrt: missing required key",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities:\n  wrt: [aero.Cm.qq]",
        "s.yaml:5 sensitivities.wrt[0]: unknown deck parameter 'aero.Cm.qq'; "
        "did you mean 'aero.Cm.q'?",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities:\n  wrt: [mass.m, mass.m]",
        "s.yaml:5 sensitivities.wrt[1]: expected each name once, found 'mass.m' twice",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities: {wrt: []}",
        "s.yaml:4 sensitivities.wrt: expected at least one name",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities: {wrt: [3]}",
        "s.yaml:4 sensitivities.wrt[0]: expected a name, found 3",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities:\n  wrt: [mass.xcg]",
        f"s.yaml:5 sensitivities.wrt[0]: not a numeric value of the deck {AIRCRAFT / 'a310.yaml'}"
        " (unset, or a structural choice)",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities:\n  of: [short_period.zta]\n"
        "  wrt: [mass.m]",
        "s.yaml:5 sensitivities.of[0]: unknown quantity 'short_period.zta'; "
        "did you mean 'short_period.zeta'?",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities:\n  of: [dutch_roll.wn]\n  wrt: [mass.m]",
        "s.yaml:5 sensitivities.of[0]: unknown quantity 'dutch_roll.wn'; "
        "expected one of: short_period.wn, short_period.zeta, short_period.period, …",
    ),
    (
        "outputs: [modes, sensitivities]\nsensitivities: {wrt: [mass.m], oof: [x]}",
        "s.yaml:4 sensitivities.oof: unknown key; did you mean 'of'?",
    ),
]


@pytest.mark.parametrize(("body", "message"), BAD)
def test_bad_sensitivities_are_one_line(tmp_path, body, message):
    path = tmp_path / "s.yaml"
    path.write_text(HEAD + body + "\n")
    with pytest.raises(StudyError) as info:
        load_study(path)
    text = str(info.value)
    assert "\n" not in text
    if message.endswith("…"):  # (the list of every name, cut here)
        assert text.startswith(f"{tmp_path}/{message[:-1]}")
    else:
        assert text == f"{tmp_path}/{message}"


def test_bad_study_exits_2(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(HEAD + "outputs: [trim, sensitivities]\n")
    from symflight.cli import main

    assert main(["study", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"symflight: error: {path}:3 outputs[1]: the output 'sensitivities' needs a key "
        "'sensitivities: {of, wrt}'"
    )


def test_the_shipped_sensitivity_study_runs(tmp_path):
    """aircraft/studies/a310_sensitivities.yaml: its columns equal the single point's."""
    from symflight.cli import main

    out = tmp_path / "s"
    assert main(["study", "aircraft/studies/a310_sensitivities.yaml", "--out", str(out)]) == 0
    table = pq.read_table(out / "results.parquet").to_pydict()
    k = table["V"].index(250.0) if 250.0 in table["V"] else 0
    row = {name: values[k] for name, values in table.items()}
    model = sf.build_model(sf.load_deck("aircraft/a310.yaml"))
    op = sf.trim(model, V=row["V"], H=row["H"])
    sens = sensitivities(op, wrt=["aero.Cm.q", "mass.Iyy"])
    got = row["d(short_period.zeta)/d(aero.Cm.q)"]
    assert got == pytest.approx(sens.modes["short_period.zeta"][0], rel=1e-9)
    assert row["d(CAP)/d(mass.Iyy)"] == pytest.approx(sens.modes["CAP"][1], rel=1e-9)
    assert len(list(out.glob("*.png"))) == 3
