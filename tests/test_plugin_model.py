"""Adding a model is one file: the course's two-state short-period model as a plug-in.

The model below is declared and registered here alone; ``trim``, ``linearize``,
``modes``, the report (the sections that apply) and a study run on it without any
change to symflight.  States (q, α), control elevator, V and H given (level flight,
V held constant)::

    α̇ = q − (L − m g)/(m V),    q̇ = M_A / I_yy

with L and M_A from the deck's aerodynamic terms through symflight's force model
(α̇ effects neglected, as the course's 2×2 model does).  Its A is then exactly the
2×2 short-period approximation's with T = 0, which the tests check, and its trim
is lift = weight, moment = 0.
"""

from __future__ import annotations

import json
import math
import textwrap

import casadi as ca
import numpy as np
import pytest
from conftest import ROOT

import symflight as sf
from symflight.physics.atmosphere import G0, isa
from symflight.physics.eom import (
    ConditionVar,
    ModeFamily,
    ModelSpec,
    Response,
    Signal,
    TrimSpec,
    Unknown,
    register,
)
from symflight.physics.eom.approximations import short_period_terms
from symflight.physics.forces import aero_forces

NAME = "short_period_2dof"


def _equations(x, u, p, options, aero):
    q, alpha, H, V = x["q"], x["alpha"], x["H"], x["V"]
    rho = isa(H, options["altitude"]).density
    qbar = 0.5 * rho * V**2
    scale = p["geometry.c"] / (p["aero.rates.factor"] * p["aero.rates.speed"])
    variables = {
        "alpha": alpha,
        "elevator": u["elevator"],
        "q_hat": q * scale,
        "alphadot_hat": 0.0 * q,
    }
    forces = aero_forces(aero, p, variables, qbar)
    m = p["mass.m"]
    xdot = {
        "q": forces.M_A / p["mass.Iyy"],
        "alpha": q - (forces.L - m * G0) / (m * V),
        "V": 0.0 * q,
        "H": 0.0 * q,
    }
    CL_alpha = aero.derivatives(p, variables, [("CL", "alpha")])[("CL", "alpha")]
    outputs = {
        "rho": rho,
        "qbar": qbar,
        "CL": forces.coefficients["CL"],
        "Cm": forces.coefficients["Cm"],
        "n_alpha": qbar * p["geometry.S"] * CL_alpha / (m * G0),
    }
    return xdot, outputs


def _assemble(z, c, p):
    return {"alpha": z["alpha"], "V": c["V"], "H": c["H"]}, {"elevator": z["elevator"]}


def _residual(x, u, p, xdot):
    return ca.vertcat(
        xdot["alpha"], xdot["q"] * p["mass.Iyy"] / (p["mass.m"] * G0 * p["geometry.c"])
    )


def _alpha_step(op, lin):
    return {"alpha": math.radians(1.0)}, {}


MODEL = ModelSpec(
    name=NAME,
    title="short period (q, α), V held",
    states=(
        Signal("q", "rad/s", "pitch rate", "q", "pitch rate $q$", "deg/s"),
        Signal("alpha", "rad", "angle of attack", "α", r"angle of attack $\alpha$", "deg"),
        # V and H are held: states with zero derivative, given by the condition (the way
        # the condition reaches the equations; the report reads no state by name, and this
        # model declares no roles: ModelSpec.roles)
        Signal("V", "m/s", "true airspeed", "V", "true airspeed $V$"),
        Signal("H", "m", "altitude", "H", "altitude $H$"),
    ),
    controls=(Signal("elevator", "rad", "elevator", "δ_e", "elevator", "deg"),),
    outputs=(
        Signal("rho", "kg/m^3", "air density", "ρ"),
        Signal("qbar", "Pa", "dynamic pressure", "q̄"),
        Signal("CL", "-", "lift coefficient", "C_L"),
        Signal("Cm", "-", "pitching-moment coefficient", "C_m"),
        # (the input of its declared criterion short_period_frequency, by that name)
        Signal("n_alpha", "g/rad", "load factor per angle of attack", "n/α"),
    ),
    conditions=(
        ConditionVar("V", "speed", "airspeed", positive=True, symbol="V"),
        ConditionVar("H", "length", "altitude", symbol="H"),
    ),
    mode_families=(ModeFamily("short_period", "short period", ("q", "alpha"), 2),),
    default_states=("q", "alpha"),
    trims=(
        TrimSpec(
            name="level",
            title="level flight at constant speed",
            given=("V", "H"),
            unknowns=(
                Unknown("alpha", 0.05, (-1.0, 1.0), math.pi / 2),
                Unknown("elevator", 0.0, (-1.4, 1.4), math.pi / 2),
            ),
            assemble=_assemble,
            residual=_residual,
        ),
    ),
    equations=_equations,
    criteria=("short_period_damping", "short_period_frequency"),
    responses=(Response("alpha", "Initial angle-of-attack perturbation", _alpha_step),),
    trim_table=("V", "H", "alpha", "elevator", "CL", "n_alpha"),
)


@pytest.fixture(scope="module", autouse=True)
def plugin():
    register(MODEL)
    yield MODEL
    sf.eom.EOM.pop(NAME, None)


@pytest.fixture(scope="module")
def op(plugin):
    model = sf.build_model(sf.load_deck(ROOT / "aircraft" / "a310.yaml"), NAME)
    return sf.trim(model, V=250, H=4000)


def test_trim_is_lift_equals_weight(op):
    model = op.model
    assert model.state_names == ("q", "alpha", "V", "H") and op.trim == "level"
    assert op.residual <= 1e-12
    out = op.outputs
    weight = model.param("mass.m") * G0
    assert out["qbar"] * model.param("geometry.S") * out["CL"] == pytest.approx(weight, rel=1e-12)
    assert abs(out["Cm"]) < 1e-14
    assert set(op.to_dict()["controls"]) == {"elevator"}


def test_linear_model_is_the_two_by_two_approximation(op):
    """With T = 0 the plug-in's exact A and B are the course's 2×2 formulas."""
    lin = sf.linearize(op)
    p, out = op.model.param, op.outputs
    sp = short_period_terms(
        V=250.0,
        rho=out["rho"],
        T=0.0,
        m=p("mass.m"),
        Iyy=p("mass.Iyy"),
        S=p("geometry.S"),
        c=p("geometry.c"),
        rate_scale=p("geometry.c") / p("aero.rates.speed"),
        CL_alpha=p("aero.CL.alpha"),
        CL_q=p("aero.CL.q"),
        CL_elevator=p("aero.CL.elevator"),
        Cm_alpha=p("aero.Cm.alpha"),
        Cm_q=p("aero.Cm.q"),
        Cm_elevator=p("aero.Cm.elevator"),
    )
    assert lin.state_names == ("q", "alpha") and lin.input_names == ("elevator",)
    np.testing.assert_allclose(lin.A, sp["A"], rtol=1e-12)
    np.testing.assert_allclose(lin.B[:, 0], sp["B"], rtol=1e-12)
    modes = sf.modes(lin)
    assert [m.name for m in modes] == ["short_period"]
    assert modes[0].wn == pytest.approx(float(sp["wn"]), rel=1e-12)
    assert modes[0].zeta == pytest.approx(float(sp["zeta"]), rel=1e-12)


def test_bad_condition_names_the_plugins_vocabulary(op):
    with pytest.raises(sf.UsageError, match="unknown condition 'gamma'; expected one of"):
        sf.trim(op.model, V=250, H=0, gamma=0.1)


def test_report_runs_the_sections_that_apply(tmp_path, op):
    from symflight.report import build_report, write_report

    report = build_report("aircraft/a310.yaml", {"V": "250 m/s", "H": 4000}, model=NAME)
    data = report.data
    assert data["model"] == NAME
    assert [m["name"] for m in data["modes"]] == ["short_period"]
    fq = data["flying_qualities"]
    assert [v["criterion"] for v in fq["verdicts"]] == [
        "short_period_damping",
        "short_period_frequency",
    ]
    assert fq["worst_level"] in (1, 2, 3)
    assert data["approximations"] == {"rows": []}
    assert [s["name"] for s in data["simulations"]] == ["alpha"]
    paths = write_report(report, tmp_path, formats=("html", "json", "md"))
    text = (tmp_path / "report.md").read_text()
    assert "Analytic approximations" not in text and "Short period" in text
    assert "Angle of attack α" in text and "MIL-F-8785C" in text
    assert json.loads((tmp_path / "report.json").read_text())["model"] == NAME
    assert {"pole_map", "sp_chart", "response_alpha"} <= set(paths)


def test_study_runs_on_the_plugin(tmp_path, op):
    from symflight.study import load_study, run_study

    study = tmp_path / "sp.yaml"
    study.write_text(
        textwrap.dedent(f"""
        aircraft: {ROOT / "aircraft" / "a310.yaml"}
        model: {NAME}
        grid:
          V: {{from: 150 m/s, to: 300 m/s, num: 4}}
          H: [0 m, 6000 m]
        outputs: [trim, linear, modes, flying_qualities]
        table: csv
        plots:
          - {{y: short_period.zeta, x: V, series: H}}
    """)
    )
    summary = run_study(load_study(study), tmp_path / "out", workers=1, progress=False)
    import csv

    rows = list(csv.DictReader(open(tmp_path / "out" / "results.csv")))
    assert len(rows) == 8 and summary.converged == 8
    single = sf.linearize(sf.trim(op.model, V=float(rows[5]["V"]), H=float(rows[5]["H"])))
    assert float(rows[5]["A.alpha.q"]) == pytest.approx(single.A[1, 0], rel=1e-9)
    mode = sf.modes(single)[0]
    assert float(rows[5]["short_period.zeta"]) == pytest.approx(mode.zeta, rel=1e-9)
    assert {"alpha", "elevator", "needs.alpha", "fq.short_period_damping", "fq.level"} <= set(
        rows[0]
    )
    assert "throttle" not in rows[0] and "phugoid.wn" not in rows[0]
