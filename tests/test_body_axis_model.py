"""A third model, declared here alone: the 6-DOF rigid body in body-axis velocities.

States ``u, v, w, p, q, r, phi, theta, psi, x, y, H`` (no V, α or β state, no Ḣ state,
no ``n_alpha`` output); controls ``throttle, elevator, aileron, rudder``::

    u̇ = r v − q w + X/m − g sin θ
    v̇ = p w − r u + Y/m + g sin φ cos θ
    ẇ = q u − p v + Z/m + g cos φ cos θ
    J ω̇ = M − ω × (J ω + h),  (φ̇, θ̇, ψ̇) the 3-2-1 Euler rates,  (ẋ, ẏ, −Ḣ) = C_nb (u, v, w)

with the forces and moments of symflight's force model (:func:`body_forces`, the engine
on its thrust line) at V = |(u, v, w)|, α = atan2(w, u), β = asin(v/V), and the α̇ of the
α̂̇ terms solved exactly as the ``six_dof`` model does (α̇ = (u ẇ − w u̇)/(u² + w²) is
affine in α̂̇).  It is the ``six_dof`` model's physics in other coordinates, so at the
same trim its eigenvalues are the same.  It declares its airspeed, an output, as the
``airspeed`` role (``ModelSpec.roles``) and no load factor per α: the report leaves CAP
out with one line, and runs the sections that apply.  Nothing in symflight is
changed for it.
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
import textwrap

import casadi as ca
import numpy as np
import pytest
from conftest import ROOT

import symflight as sf
from symflight.physics.atmosphere import air
from symflight.physics.eom import (
    ModeFamily,
    ModelSpec,
    Response,
    Signal,
    TrimSpec,
    register,
)
from symflight.physics.eom.six_dof import MODEL as SIX_DOF
from symflight.physics.forces import body_forces
from symflight.physics.propulsion import engine_thrust, thrust_line

NAME = "body_axis_6dof"
DECK = ROOT / "aircraft" / "a310.yaml"
CONDITION = {"V": 200.0, "H": 3000.0}

STATES = (
    Signal("u", "m/s", "body-x velocity", "u", "body-x velocity $u$"),
    Signal("v", "m/s", "body-y velocity", "v", "body-y velocity $v$"),
    Signal("w", "m/s", "body-z velocity", "w", "body-z velocity $w$"),
    Signal("p", "rad/s", "roll rate", "p", "roll rate $p$", "deg/s"),
    Signal("q", "rad/s", "pitch rate", "q", "pitch rate $q$", "deg/s"),
    Signal("r", "rad/s", "yaw rate", "r", "yaw rate $r$", "deg/s"),
    Signal("phi", "rad", "bank angle", "φ", r"bank angle $\phi$", "deg"),
    Signal("theta", "rad", "pitch attitude", "θ", r"pitch attitude $\theta$", "deg"),
    Signal("psi", "rad", "heading", "ψ", r"heading $\psi$", "deg"),
    Signal("x", "m", "north position", "x", "north $x$"),
    Signal("y", "m", "east position", "y", "east $y$"),
    Signal("H", "m", "altitude", "H", "altitude $H$"),
)
OUTPUTS = (
    Signal("V", "m/s", "true airspeed", "V", "true airspeed $V$"),
    Signal("alpha", "rad", "angle of attack", "α", r"angle of attack $\alpha$", "deg"),
    Signal("beta", "rad", "sideslip angle", "β", r"sideslip $\beta$", "deg"),
    Signal("rho", "kg/m^3", "air density", "ρ"),
    Signal("qbar", "Pa", "dynamic pressure", "q̄"),
    Signal("CL", "-", "lift coefficient", "C_L"),
    Signal("CD", "-", "drag coefficient", "C_D"),
    Signal("Cm", "-", "pitching-moment coefficient", "C_m"),
    Signal("T", "N", "thrust", "T", "thrust $T$", "kN"),
    Signal("gamma", "rad", "flight-path angle", "γ", r"flight-path angle $\gamma$", "deg"),
)


def _rotation(omega, p, moment):
    """ω̇ from J ω̇ = M − ω × (J ω + h), J with I_xz, h = (h_x, 0, 0)."""
    Ixx, Iyy, Izz = p["mass.Ixx"], p["mass.Iyy"], p["mass.Izz"]
    Ixz = p.get("mass.Ixz", 0.0)
    J = ca.vertcat(ca.horzcat(Ixx, 0, -Ixz), ca.horzcat(0, Iyy, 0), ca.horzcat(-Ixz, 0, Izz))
    h = ca.vertcat(p.get("propulsion.h_x", 0.0), 0, 0)
    rhs = moment - ca.cross(omega, ca.mtimes(J, omega) + h)
    det = Ixx * Izz - Ixz**2
    return ca.vertcat(
        (Izz * rhs[0] + Ixz * rhs[2]) / det, rhs[1] / Iyy, (Ixz * rhs[0] + Ixx * rhs[2]) / det
    )


def _kinematics(x):
    """Euler-angle (3-2-1) rates and the position rates (ẋ, ẏ, Ḣ)."""
    u, v, w, q, r = x["u"], x["v"], x["w"], x["q"], x["r"]
    sphi, cphi, sth, cth = (
        ca.sin(x["phi"]),
        ca.cos(x["phi"]),
        ca.sin(x["theta"]),
        ca.cos(x["theta"]),
    )
    spsi, cpsi = ca.sin(x["psi"]), ca.cos(x["psi"])
    vertical = q * sphi + r * cphi
    return {
        "phi": x["p"] + sth / cth * vertical,
        "theta": q * cphi - r * sphi,
        "psi": vertical / cth,
        "x": u * cth * cpsi
        + v * (sphi * sth * cpsi - cphi * spsi)
        + w * (cphi * sth * cpsi + sphi * spsi),
        "y": u * cth * spsi
        + v * (sphi * sth * spsi + cphi * cpsi)
        + w * (cphi * sth * spsi - sphi * cpsi),
        "H": u * sth - v * sphi * cth - w * cphi * cth,
    }


def _accelerations(x, u, p, env, adh):
    """(u̇, v̇, ẇ) and ω̇ at a trial α̂̇, and the aerodynamic forces."""
    variables = {
        "alpha": env["alpha"],
        "beta": env["beta"],
        "elevator": u["elevator"],
        "aileron": u["aileron"],
        "rudder": u["rudder"],
        "q_hat": x["q"] * env["scale"],
        "p_hat": x["p"] * env["lateral"],
        "r_hat": x["r"] * env["lateral"],
        "alphadot_hat": adh,
        "Mach": env["V"] / env["atm"].speed_of_sound,
        "H": x["H"],
    }
    aero = body_forces(env["aero"], p, variables, env["qbar"])
    force = aero.force + env["thrust"][0]
    moment = aero.moment + env["thrust"][1]
    m, g = p["mass.m"], p["environment.gravity"]
    sphi, cphi, sth, cth = (
        ca.sin(x["phi"]),
        ca.cos(x["phi"]),
        ca.sin(x["theta"]),
        ca.cos(x["theta"]),
    )
    uu, vv, ww, pp, qq, rr = (x[k] for k in ("u", "v", "w", "p", "q", "r"))
    body = ca.vertcat(
        rr * vv - qq * ww + force[0] / m - g * sth,
        pp * ww - rr * uu + force[1] / m + g * sphi * cth,
        qq * uu - pp * vv + force[2] / m + g * cphi * cth,
    )
    return body, _rotation(ca.vertcat(pp, qq, rr), p, moment), aero


def _equations(x, u, p, options, aero):
    uu, vv, ww = x["u"], x["v"], x["w"]
    V = ca.sqrt(uu**2 + vv**2 + ww**2)
    atm = air(x["H"], options)
    v_star = V if options["rate_speed"] == "airspeed" else p["aero.rates.speed"]
    length = p["geometry.c"] if options["rate_length"] == "c" else p["geometry.b"]
    env = {
        "V": V,
        "alpha": ca.atan2(ww, uu),
        "beta": ca.asin(vv / V),
        "atm": atm,
        "aero": aero,
        "qbar": 0.5 * atm.density * V**2,
        "scale": length / (p["aero.rates.factor"] * v_star),
        "lateral": p["geometry.b"] / (p["aero.rates.factor"] * v_star),
    }
    T = engine_thrust(p, {**x, "V": V}, u, atm, aero).T
    env["thrust"] = thrust_line(p, T)
    # α̇ = (u ẇ − w u̇)/(u² + w²) is affine in α̂̇ = α̇ ℓ/(kV*): its fixed point, exactly
    adh = ca.SX.sym("alphadot_hat")
    body, _, _ = _accelerations(x, u, p, env, adh)
    alpha_dot = (uu * body[2] - ww * body[0]) / (uu**2 + ww**2)
    A = ca.substitute(alpha_dot, adh, 0)
    B = ca.substitute(ca.jacobian(alpha_dot, adh), adh, 0)
    body, omega_dot, forces = _accelerations(
        x, u, p, env, A / (1 - B * env["scale"]) * env["scale"]
    )
    rates = _kinematics(x)
    xdot = {
        "u": body[0],
        "v": body[1],
        "w": body[2],
        "p": omega_dot[0],
        "q": omega_dot[1],
        "r": omega_dot[2],
        **rates,
    }
    outputs = {
        "V": V,
        "alpha": env["alpha"],
        "beta": env["beta"],
        "rho": atm.density,
        "qbar": env["qbar"],
        "CL": forces.coefficients["CL"],
        "CD": forces.coefficients["CD"],
        "Cm": forces.coefficients["Cm"],
        "T": T,
        "gamma": ca.asin(rates["H"] / V),
    }
    return xdot, outputs


def _assemble(z, c, p):
    """The six_dof steady trim's unknowns (α, β, θ, controls) as body velocities."""
    V, alpha, beta = c["V"], z["alpha"], z["beta"]
    x = {
        "u": V * ca.cos(alpha) * ca.cos(beta),
        "v": V * ca.sin(beta),
        "w": V * ca.sin(alpha) * ca.cos(beta),
        "theta": z["theta"],
        "H": c["H"],
    }
    return x, {k: z[k] for k in ("throttle", "elevator", "aileron", "rudder")}


def _residual(x, u, p, xdot):
    g = p["environment.gravity"]
    weight = p["mass.m"] * g
    return ca.vertcat(
        xdot["u"] / g,
        xdot["v"] / g,
        xdot["w"] / g,
        xdot["p"] * p["mass.Ixx"] / (weight * p["geometry.b"]),
        xdot["q"] * p["mass.Iyy"] / (weight * p["geometry.c"]),
        xdot["r"] * p["mass.Izz"] / (weight * p["geometry.b"]),
    )


def _flight_path(y, c):
    return y["gamma"] - c["gamma"]


def _w_step(op, lin):
    """An initial Δw of 1 % of the airspeed (≈ 0.57° of α)."""
    if "w" not in lin.state_names:
        return None
    return {"w": 0.01 * op.outputs["V"]}, {}


_STEADY = SIX_DOF.trim_spec("steady")
_LATERAL = ("v", "p", "r", "phi")
MODEL = ModelSpec(
    name=NAME,
    title="6-DOF rigid body in body-axis velocities (u, v, w, p, q, r, φ, θ, ψ, x, y, H)",
    states=STATES,
    controls=SIX_DOF.controls,
    outputs=OUTPUTS,
    conditions=tuple(SIX_DOF.condition(n) for n in ("V", "H", "gamma")),
    mode_families=(
        ModeFamily("short_period", "short period", ("q", "w"), 2, "short-period"),
        ModeFamily("phugoid", "phugoid", ("u", "theta"), 2),
        ModeFamily("height", "height mode", ("H",), 1, "height-mode"),
        ModeFamily("dutch_roll", "Dutch roll", ("v", "r"), 2, "Dutch-roll", "oscillatory"),
        ModeFamily("roll", "roll subsidence", ("p",), 1, "roll-mode", "real"),
        ModeFamily("spiral", "spiral", ("phi", "r"), 1, "spiral-mode", "real"),
        ModeFamily("heading", "heading", ("psi",), 1, "heading"),
        ModeFamily("range", "range", ("x", "y"), 2, "range"),
    ),
    default_states=tuple(s.name for s in STATES),
    state_presets={
        "longitudinal": ("u", "w", "q", "theta", "H"),
        "lateral": _LATERAL,
        "all": tuple(s.name for s in STATES),
    },
    trims=(
        TrimSpec(
            name="steady",
            title="steady straight flight, wings level",
            given=("V", "H", "gamma"),
            unknowns=_STEADY.unknowns,
            assemble=_assemble,
            residual=_residual,
            guess=_STEADY.guess,
            constraints=_flight_path,
            required=("V", "H"),
        ),
    ),
    equations=_equations,
    requires=SIX_DOF.requires,
    # the short-period frequency needs n/α, which this model does not declare
    criteria=("short_period_damping", "short_period_frequency", "phugoid_damping"),
    responses=(
        Response("w", "Initial body-z velocity perturbation", _w_step, ("u", "w", "q", "theta")),
    ),
    trim_table=("V", "H", "alpha", "beta", "theta", "throttle", "elevator", "CL", "T"),
    response_states=("u", "w", "q", "theta"),
    roles={"airspeed": "V"},  # (an output; no n_alpha: CAP is not assessed)
)


@pytest.fixture(scope="module", autouse=True)
def plugin():
    register(MODEL)
    yield MODEL
    sf.eom.EOM.pop(NAME, None)


@pytest.fixture(scope="module")
def pair(plugin):
    deck = sf.load_deck(DECK)
    body = sf.trim(sf.build_model(deck, NAME), CONDITION)
    six = sf.trim(sf.build_model(deck, "six_dof"), CONDITION)
    return body, six


def test_trim_is_the_six_dof_trim(pair):
    body, six = pair
    assert body.converged and body.residual <= 1e-10
    assert body.model.state_names == tuple(s.name for s in STATES)
    for name in ("throttle", "elevator", "aileron", "rudder"):
        assert body.controls[name] == pytest.approx(six.controls[name], abs=1e-9)
    assert body.outputs["alpha"] == pytest.approx(six.states["alpha"], abs=1e-10)
    assert body.outputs["V"] == pytest.approx(200.0, rel=1e-12)
    assert body.states["u"] == pytest.approx(
        200.0 * math.cos(six.states["alpha"]) * math.cos(six.states["beta"]), rel=1e-9
    )
    assert body.states["theta"] == pytest.approx(six.states["theta"], abs=1e-10)


def test_eigenvalues_equal_the_six_dof_models(pair):
    """A change of coordinates (V, α, β) ↔ (u, v, w) is a similarity: the same spectrum.

    ψ, x, y are pure integrators in both models (zero columns of A): their zero roots are
    exact zeros; the sorted spectra (by real part, then imaginary) agree to 1e-9.
    """
    body, six = pair
    lam_b = np.linalg.eigvals(sf.linearize(body).A)
    lam_s = np.linalg.eigvals(sf.linearize(six).A)
    assert len(lam_b) == len(lam_s) == 12
    key = lambda z: (round(z.real, 6), z.imag)  # noqa: E731  (ties of Re broken by Im)
    for a, b in zip(sorted(lam_b, key=key), sorted(lam_s, key=key), strict=True):
        assert abs(a - b) <= 1e-9 * max(1.0, abs(b)), (a, b)
    zeros = [z for z in lam_b if abs(z) < 1e-12]
    assert len(zeros) == 3  # ψ, x, y


def test_modes_are_labelled_and_match(pair):
    body, six = pair
    mb = {m.name: m for m in sf.modes(sf.linearize(body))}
    ms = {m.name: m for m in sf.modes(sf.linearize(six))}
    for name in ("short_period", "phugoid", "dutch_roll"):
        assert mb[name].wn == pytest.approx(ms[name].wn, rel=1e-9)
        assert mb[name].zeta == pytest.approx(ms[name].zeta, rel=1e-9, abs=1e-12)


#: ``symflight`` with this model registered (a plug-in is registered by the code that runs)
CLI = f"""
import sys
sys.path.insert(0, {str(ROOT / "tests")!r})
import test_body_axis_model as t
from symflight.physics.eom import register
from symflight.cli import main
register(t.MODEL)
sys.exit(main(sys.argv[1:]))
"""


def _symflight(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", CLI, *args], capture_output=True, text=True, cwd=ROOT, timeout=900
    )


def test_report_runs_the_sections_that_apply(tmp_path):
    """``symflight report`` on the model: exit 0, CAP left out with one line, PNGs written."""
    run = _symflight(
        "report", str(DECK), "-c", "V=200", "-c", "H=3000", "--model", NAME, "--out", str(tmp_path)
    )
    assert run.returncode == 0, run.stderr
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["model"] == NAME
    fq = data["flying_qualities"]
    assert [v["criterion"] for v in fq["verdicts"]] == ["short_period_damping", "phugoid_damping"]
    assert any(
        "CAP not assessed: the model declares no n_alpha output" in w for w in fq["warnings"]
    )
    assert data["approximations"] == {"rows": []}
    text = (tmp_path / "report.md").read_text()
    assert "CAP not assessed: the model declares no n_alpha output" in text
    assert "True airspeed V" in text and "Analytic approximations" not in text
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert {"pole_map.png", "response_w.png", "phasor_short_period.png"} <= set(pngs), pngs
    assert "sp_chart.png" not in pngs  # (the CAP chart needs n/α)


def test_study_runs_on_the_model(tmp_path, pair):
    """``symflight study`` over a 2 × 2 grid: every point trims; the table is the single point's."""
    study = tmp_path / "body.yaml"
    study.write_text(
        textwrap.dedent(f"""
        aircraft: {DECK}
        model: {NAME}
        grid:
          V: [180 m/s, 200 m/s]
          H: [0 m, 3000 m]
        outputs: [trim, linear, modes, flying_qualities]
        table: csv
    """)
    )
    run = _symflight("study", str(study), "--out", str(tmp_path / "out"), "--workers", "1")
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader(open(tmp_path / "out" / "results.csv")))
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows), rows
    (row,) = [r for r in rows if float(r["V"]) == 200.0 and float(r["H"]) == 3000.0]
    body, _ = pair
    single = sf.modes(sf.linearize(body))
    sp = next(m for m in single if m.name == "short_period")
    assert float(row["short_period.zeta"]) == pytest.approx(sp.zeta, rel=1e-9)
    assert float(row["alpha"]) == pytest.approx(body.outputs["alpha"], rel=1e-9)
    A = sf.linearize(body).A
    names = body.model.state_names
    assert float(row["A.w.q"]) == pytest.approx(A[names.index("w"), names.index("q")], rel=1e-9)
    assert row["fq.short_period_damping"] == "1" and "n_alpha" not in row
    assert row["fq.short_period_frequency"] == ""  # (no n/α: not assessed)


def test_roles_are_declared_words_only():
    """A role outside spec.ROLES is refused when the model is declared; the shipped models
    declare their airspeed and n/α, this one its airspeed output only."""
    from dataclasses import replace

    from symflight.physics.eom.spec import ROLES

    with pytest.raises(ValueError, match=r"unknown role\(s\) \['speed'\]"):
        replace(MODEL, roles={"speed": "V"})
    assert set(ROLES) == {"airspeed", "n_alpha"}
    assert SIX_DOF.role("airspeed") == "V" and SIX_DOF.role("n_alpha") == "n_alpha"
    assert MODEL.role("airspeed") == "V" and MODEL.role("n_alpha") is None


def test_mode_shapes_without_a_declared_airspeed(pair):
    """Without the airspeed role the speeds stay in m/s: the same shape, u and w scaled by
    V (200 m/s) against the angles, and labels that say so."""
    from symflight.report.shapes import mode_shape_scaled

    body, _ = pair
    lin = sf.linearize(body)
    sp = next(m for m in sf.modes(lin) if m.name == "short_period")
    args = (sp, lin.state_names, lin.state_units)
    by_v = mode_shape_scaled(*args, 200.0, {"u": "u", "w": "w"})["components"]
    raw = mode_shape_scaled(*args, None, {"u": "u", "w": "w"})["components"]
    assert by_v["w"]["label"] == "Δw/V_E" and raw["w"]["label"] == "Δw"
    ratio = (raw["w"]["magnitude"] / raw["theta"]["magnitude"]) / (
        by_v["w"]["magnitude"] / by_v["theta"]["magnitude"]
    )
    assert ratio == pytest.approx(200.0, rel=1e-12)
    assert raw["q"]["phase_deg"] - raw["theta"]["phase_deg"] == pytest.approx(
        by_v["q"]["phase_deg"] - by_v["theta"]["phase_deg"], abs=1e-9
    )


def test_report_with_an_unlabelled_mode(plugin):
    """A declaration that leaves a root unlabelled (a spiral family of φ and ψ takes the
    heading's zero root; the spiral is ``mode_1``): the report still builds, the mode is in
    its tables and has no sensitivity rows (the sensitivities are of labelled modes)."""
    from dataclasses import replace

    from symflight.report import build_report

    families = tuple(
        replace(f, states=("phi", "psi")) if f.name == "spiral" else f for f in MODEL.mode_families
    )
    register(replace(MODEL, name=f"{NAME}_relabelled", mode_families=families))
    try:
        data = build_report(DECK, CONDITION, model=f"{NAME}_relabelled", responses=False).data
    finally:
        sf.eom.EOM.pop(f"{NAME}_relabelled", None)
    names = [m["name"] for m in data["modes"]]
    assert "mode_1" in names and "short_period" in names
    moved = [m["mode"] for m in data["sensitivities"]["modes"]]
    assert "mode_1" not in moved and "short_period" in moved
