"""A model judges every registered criterion whose inputs it declares (no model edited).

``ModelSpec.criteria`` is an explicit restriction; None (the shipped models) means every
registered criterion that applies (:func:`symflight.criteria.model_criteria`): its mode
families with their figures, its outputs and roles, its responses.  A toy criterion on
the Dutch roll's |φ/β| and ω_nd, declared and registered in this file only, is judged by
the 6-DOF model (which has a Dutch roll) in :func:`~symflight.criteria.assess`, the
report (``symflight report … --format json``) and a study's ``fq.<name>`` column, and not
by the longitudinal model (which has none).
"""

from __future__ import annotations

import dataclasses
import json
import math
import textwrap

import numpy as np
import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.cli import main
from symflight.criteria import (
    CRITERIA,
    Criterion,
    Limit,
    applies,
    assess,
    criterion_inputs,
    input_summary,
    model_criteria,
    register,
    unregister,
)
from symflight.criteria.registry import parse_source
from symflight.physics.eom.spec import Response
from symflight.study import load_study
from symflight.study.compute import compute_points, context

NAME = "toy_dutch_roll_ratio"

#: what the two shipped models judged when each listed its criteria by hand
LONGITUDINAL = ("short_period_damping", "short_period_frequency", "phugoid_damping")
SIX_DOF = (*LONGITUDINAL, "dutch_roll", "roll_mode", "spiral_stability", "roll_spiral")

TOY = Criterion(
    name=NAME,
    paragraph="T.2",
    title="Toy Dutch-roll ratio",
    family="dutch_roll",
    inputs={"ratio": "dutch_roll.phi_beta", "omega": "dutch_roll.wn"},
    quantities={"ratio_toy": "rad/rad", "ratio_rate_toy": "rad/s"},
    compute=lambda x: {"ratio_toy": x["ratio"], "ratio_rate_toy": x["ratio"] * x["omega"]},
    positive=("omega",),
    columns={"ratio_rate_toy": "rad/s"},
    summary={"ratio_toy": "ratio_toy", "ratio_rate_toy": "ratio_rate_toy"},
)
_ROW = {"criterion": NAME, "quantity": "ratio_toy", "paragraph": "T.2", "source": "made up"}
ROWS = (
    Limit(**_ROW, level=1, minimum=None, maximum=1.0),
    Limit(**_ROW, level=2, minimum=None, maximum=2.0),
    Limit(**_ROW, level=3, minimum=None, maximum=4.0),
)


def expected_level(ratio: np.ndarray) -> np.ndarray:
    """The toy rows written out again: Level 1 |φ/β| ≤ 1, 2: ≤ 2, 3: ≤ 4, else 4."""
    return np.select([ratio <= 1.0, ratio <= 2.0, ratio <= 4.0], [1, 2, 3], 4)


@pytest.fixture
def toy():
    register(TOY, rows=ROWS)
    try:
        yield TOY
    finally:
        unregister(NAME)
    assert NAME not in CRITERIA


# ------------------------------------------------------------------ the rule
def test_the_shipped_models_judge_what_they_listed_in_the_same_order():
    for options in (None, {"engine": "turbine"}):
        assert sf.eom.get("longitudinal", options).criteria is None
        assert model_criteria(sf.eom.get("longitudinal", options)) == LONGITUDINAL
        assert model_criteria(sf.eom.get("six_dof", options)) == SIX_DOF


def test_an_explicit_restriction_is_used_as_given():
    base = sf.eom.get("six_dof")
    spec = dataclasses.replace(base, criteria=("dutch_roll", "short_period_damping"))
    assert model_criteria(spec) == ("dutch_roll", "short_period_damping")
    assert model_criteria(dataclasses.replace(base, criteria=())) == ()
    with pytest.raises(ValueError, match="unknown criterion 'nobody'"):
        model_criteria(dataclasses.replace(base, criteria=("nobody",)))


def test_an_input_applies_when_the_model_declares_it():
    lon, six = sf.eom.get("longitudinal"), sf.eom.get("six_dof")
    # a mode figure: the family declared, the figure a mode figure or one of its ratios
    assert applies("dutch_roll", six) and not applies("dutch_roll", lon)
    crit = dataclasses.replace(TOY, inputs={"x": "short_period.time_to_double"})
    assert applies(crit, lon) and applies(crit, six)
    for figure in ("phi_beta", "bandwidth"):  # (phugoid has no |φ/β|; no mode has a bandwidth)
        assert not applies(dataclasses.replace(TOY, inputs={"x": f"phugoid.{figure}"}), six)
    # an output: a role the model declares a signal for, else an output of that name
    assert applies("short_period_frequency", lon)
    no_n_alpha = dataclasses.replace(lon, roles={"airspeed": "V"})
    assert not applies("short_period_frequency", no_n_alpha)
    assert model_criteria(no_n_alpha) == ("short_period_damping", "phugoid_damping")
    on_cl = dataclasses.replace(TOY, inputs={"x": "CL"})
    assert applies(on_cl, lon)
    assert not applies(dataclasses.replace(TOY, inputs={"x": "no_such_output"}), lon)
    # a time response the model declares by name; no model declares a frequency response
    step = dataclasses.replace(TOY, inputs={"x": "time_response:pitch_step.dropback"})
    assert not applies(step, lon)
    with_step = dataclasses.replace(lon, responses=(Response("pitch_step", "Pitch", None),))
    assert applies(step, with_step)
    bandwidth = dataclasses.replace(TOY, inputs={"x": "frequency_response:theta.bandwidth"})
    assert not applies(bandwidth, with_step)
    # what excuses a criterion is no input: the roll mode applies without a roll-spiral
    assert "roll_spiral" not in {f.name for f in lon.mode_families}
    roll_only = dataclasses.replace(six, mode_families=six.mode_families[:5])
    assert [f.name for f in roll_only.mode_families][-1] == "roll"
    assert "roll_mode" in model_criteria(roll_only)
    assert "roll_spiral" not in model_criteria(roll_only)


def test_criterion_inputs_bind_a_criterion_to_its_sources():
    values = {"dutch_roll.phi_beta": 1.5, "n_alpha": 3.0}
    assert criterion_inputs(TOY, values) == {"ratio": 1.5, "omega": None}
    assert criterion_inputs(TOY, values, present=True) == {"ratio": 1.5}
    assert criterion_inputs(TOY, lambda s: s.upper()) == {
        "ratio": "DUTCH_ROLL.PHI_BETA",
        "omega": "DUTCH_ROLL.WN",
    }
    assert criterion_inputs("short_period_frequency", {"short_period.wn": 2.0, **values}) == {
        "omega_sp": 2.0,
        "n_alpha": 3.0,
    }


def test_the_input_summary_is_what_each_criterion_declares():
    values = {"short_period.zeta": 0.5, "short_period.wn": 3.0, "n_alpha": 20.0}
    got = input_summary(["short_period_damping", "short_period_frequency"], values)
    assert got == {"zeta_sp": 0.5, "omega_sp": 3.0, "n_alpha": 20.0, "CAP": 9.0 / 20.0}
    # a quantity only where the criterion can be assessed; an input as given
    got = input_summary(["short_period_frequency"], {**values, "n_alpha": 0.0})
    assert got == {"omega_sp": 3.0, "n_alpha": 0.0, "CAP": None}
    assert input_summary(["roll_mode"], {"roll.zeta": 1.0, "roll.wn": 4.0}) == {"tau_R": 0.25}
    assert input_summary(["roll_mode"], {}) == {"tau_R": None}
    with pytest.raises(ValueError, match="summary names 'nope', neither an input nor a"):
        dataclasses.replace(TOY, summary={"x": "nope"})


# ------------------------------------------------- a new criterion, judged everywhere
def test_a_registered_criterion_is_judged_by_the_models_that_provide_its_inputs(toy):
    assert model_criteria(sf.eom.get("six_dof")) == (*SIX_DOF, NAME)
    assert model_criteria(sf.eom.get("longitudinal")) == LONGITUDINAL  # (no Dutch roll)
    assert [parse_source(s).kind for s in TOY.inputs.values()] == ["mode", "mode"]
    ratio = np.array([0.5, 1.0, 1.0000001, 1.9, 3.9, 4.1, np.nan])
    omega = np.array([1.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0])
    got = assess([NAME], {"dutch_roll.phi_beta": ratio, "dutch_roll.wn": omega}, "A", "IV")
    want = np.where(np.isfinite(ratio), expected_level(np.nan_to_num(ratio)), 0)
    assert got[NAME].tolist() == want.tolist() == [1, 1, 2, 2, 3, 4, 0]
    assert np.array_equal(got["ratio_rate_toy"][:6], ratio[:6] * omega[:6])


def test_the_report_gives_its_verdict_with_no_model_edited(toy, tmp_path, capsys):
    out = tmp_path / "r"
    argv = ["report", str(AIRCRAFT / "a310.yaml"), "--model", "six_dof", "-c", "V=200"]
    rc = main([*argv, "-c", "H=3000", "-c", "phi=30deg", "--format", "json,md", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    data = json.loads((out / "report.json").read_text())
    fq = data["flying_qualities"]
    assert data["declaration"]["criteria"] == [*SIX_DOF, NAME]
    (dr,) = [m for m in data["modes"] if m["name"] == "dutch_roll"]
    ratio = dr["phi_beta"]
    # |φ/β| 1.571 at this trim (the golden report's): between the Level 1 and 2 maxima
    assert 1.5 < ratio < 2.0
    (v,) = [v for v in fq["verdicts"] if v["criterion"] == NAME]
    assert (v["level"], v["quantity"], v["paragraph"]) == (2, "ratio_toy", "T.2")
    assert v["value"] == pytest.approx(ratio, rel=1e-12)
    assert v["margin"] == pytest.approx(2.0 - ratio, rel=1e-9)
    assert fq["inputs"]["ratio_toy"] == pytest.approx(ratio, rel=1e-12)
    assert fq["inputs"]["ratio_rate_toy"] == pytest.approx(ratio * dr["wn"], rel=1e-12)
    assert fq["worst_level"] == max(x["level"] for x in fq["verdicts"] if x["level"])
    assert [r["criterion"] for r in fq["limits"]].count(NAME) == 3
    assert "T.2" in (out / "report.md").read_text()


def test_a_study_has_its_column_with_no_model_edited(toy, tmp_path):
    path = tmp_path / "s.yaml"
    body = f"""
        aircraft: {AIRCRAFT / "a310.yaml"}
        model: six_dof
        grid: {{V: [150, 200, 250], H: [0, 6000]}}
        cases:
          - {{name: turn, phi: 30 deg}}
        outputs: [trim, modes, flying_qualities]
        flying_qualities: {{class: III, category: B}}
        """
    path.write_text(textwrap.dedent(body).lstrip())
    plan = load_study(path)
    ctx = context(plan)
    cols = compute_points(ctx, 0, plan.n_points)
    assert ctx.units[f"fq.{NAME}"] == "Level" and ctx.units["fq.ratio_rate_toy"] == "rad/s"
    assert np.all(cols["status"] == "ok")
    ratio, wn = cols["dutch_roll.phi_beta"], cols["dutch_roll.wn"]
    assert cols[f"fq.{NAME}"].tolist() == expected_level(ratio).tolist()
    assert np.allclose(cols["fq.ratio_rate_toy"], ratio * wn, rtol=1e-15, atol=0)
    others = [cols[f"fq.{c}"] for c in SIX_DOF]
    assert cols["fq.level"].tolist() == np.maximum.reduce([*others, cols[f"fq.{NAME}"]]).tolist()
    assert not math.isnan(float(np.min(ratio)))


def test_an_unregistered_criterion_is_gone_again():
    assert NAME not in CRITERIA
    assert model_criteria(sf.eom.get("six_dof")) == SIX_DOF
