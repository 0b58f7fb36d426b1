"""The 6-DOF model against the independent numpy reference (tests/reference_six_dof.py).

A and B are compared with complex-step derivatives of the reference, trims with its
scipy solves of the same equations, and the longitudinal block with the longitudinal
model.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference_six_dof as ref
from conftest import CONDITIONS, deck_path

import symflight as sf
from symflight.errors import UsageError

DECKS = {"a310.yaml": "a310", "vant.yaml": "vant", "mirage.yaml": "mirage"}
#: (reference trim kind, extra condition values): level, sideslip, the turns, a pull-up
MANEUVERS = [
    ("level", {}),
    ("sideslip", {"beta": 0.05}),
    ("turn", {"turn_rate": 0.05}),
    ("turn", {"phi": 0.5}),
    ("turn", {"n": 1.5}),
    ("turn", {"turn_rate": 0.05, "beta": 0.02}),
    ("turn", {"phi": 0.3, "beta": -0.02}),
    ("turn", {"n": 1.2, "beta": 0.01}),
    ("pullup", {"pitch_rate": 0.02}),
]
EXPECTED_TRIM = {
    (): "steady",
    ("beta",): "sideslip",
    ("turn_rate",): "turn",
    ("phi",): "bank",
    ("n",): "load",
    ("beta", "turn_rate"): "turn_beta",
    ("beta", "phi"): "bank_beta",
    ("beta", "n"): "load_beta",
    ("pitch_rate",): "pullup",
}


@pytest.fixture(scope="module")
def models():
    return {f: sf.build_model(sf.load_deck(deck_path(f)), "six_dof") for f in DECKS}


def _cases():
    for f in DECKS:
        for cond in CONDITIONS[f][:2]:
            for kind, extra in MANEUVERS:
                yield f, cond, kind, extra


@pytest.mark.parametrize(("deck", "cond", "kind", "extra"), list(_cases()))
def test_trim_and_jacobians_match_the_reference(models, deck, cond, kind, extra):
    """Trim to 1e-9 of the reference's scipy solve; A and B to 1e-10 of its complex step."""
    model = models[deck]
    op = sf.trim(model, {**cond, **extra})
    assert op.trim == EXPECTED_TRIM[tuple(sorted(extra))]
    assert op.residual <= 1e-12
    d = ref.DECKS[DECKS[deck]]
    x, u = ref.trim(kind, d, **cond, **extra)
    np.testing.assert_allclose(op.x, x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(op.u, u, rtol=0, atol=1e-9)
    A_ref, B_ref = ref.jacobians(op.x, op.u, d)
    lin = sf.linearize(op, states="all")
    assert lin.state_names == tuple(ref.STATES)
    for mine, theirs in ((lin.A, A_ref), (lin.B, B_ref)):
        scale = np.maximum(np.abs(theirs).max(axis=1, keepdims=True), 1e-300)
        assert np.max(np.abs(mine - theirs) / scale) <= 1e-10


@pytest.mark.parametrize("deck", list(DECKS))
def test_jacobians_off_trim_with_alphadot_lift_and_lateral_thrust(deck):
    """An arbitrary state (not a trim) with C_Lα̇ ≠ 0, k = 2, y_F and β_F ≠ 0."""
    over = {"aero.CL.alphadot": 1.3, "propulsion.y_F": 0.3, "propulsion.beta_F": 0.02}
    over["aero.rates.factor"] = 2
    model = sf.build_model(sf.load_deck(deck_path(deck), over), "six_dof")
    d = {**ref.DECKS[DECKS[deck]], **over}
    V = CONDITIONS[deck][0]["V"]
    x = np.array([V, 0.07, -0.04, 0.03, -0.02, 0.05, 0.4, 0.1, 0.3, 10.0, -5.0, 2000.0])
    u = np.array([0.6, -0.03, 0.02, -0.01])
    np.testing.assert_allclose(model.xdot(x, u), ref.xdot(x, u, d), rtol=1e-12, atol=1e-12)
    A, B = (np.asarray(m) for m in model.jacobians(x, u, model.param_values))
    A_ref, B_ref = ref.jacobians(x, u, d)
    for mine, theirs in ((A, A_ref), (B, B_ref)):
        scale = np.maximum(np.abs(theirs).max(axis=1, keepdims=True), 1e-300)
        assert np.max(np.abs(mine - theirs) / scale) <= 1e-10


LON = ("V", "alpha", "q", "theta", "H")
LAT = ("beta", "p", "r", "phi", "psi", "y")


@pytest.mark.parametrize("deck", list(DECKS))
@pytest.mark.parametrize("which", [0, 1, 2])
def test_wings_level_blocks_decouple_and_match_the_longitudinal_model(models, deck, which):
    """Exactly decoupled blocks; longitudinal eigenvalues = the longitudinal model's to 1e-9."""
    cond = {**CONDITIONS[deck][which], "gamma": (0.0, -0.02, -0.01)[which]}
    op = sf.trim(models[deck], cond)
    lin = sf.linearize(op, states="all")
    names = lin.state_names
    lon = [names.index(s) for s in (*LON, "x")]
    lat = [names.index(s) for s in LAT]
    assert np.all(lin.A[np.ix_(lon, lat)] == 0.0) and np.all(lin.A[np.ix_(lat, lon)] == 0.0)
    controls = lin.input_names
    lat_u = [controls.index(c) for c in ("aileron", "rudder")]
    lon_u = [controls.index(c) for c in ("throttle", "elevator")]
    assert np.all(lin.B[np.ix_(lon, lat_u)] == 0.0) and np.all(lin.B[np.ix_(lat, lon_u)] == 0.0)
    six = np.sort_complex(np.linalg.eigvals(lin.A[np.ix_(lon[:5], lon[:5])]))
    longitudinal = sf.build_model(sf.load_deck(deck_path(deck)))
    lin_lon = sf.linearize(sf.trim(longitudinal, cond))
    assert lin_lon.state_names == ("V", "gamma", "q", "alpha", "H")
    four = np.sort_complex(np.linalg.eigvals(lin_lon.A))
    np.testing.assert_allclose(six, four, rtol=1e-9, atol=1e-12)
    assert op.states["theta"] - op.states["alpha"] == pytest.approx(cond["gamma"], abs=1e-12)


@pytest.mark.parametrize("deck", list(DECKS))
def test_turn_kinematics(models, deck):
    """ψ̇ = Ω, a centred ball, and n cos φ close to 1 in a level ball-centred turn."""
    cond = CONDITIONS[deck][0]
    op = sf.trim(models[deck], {**cond, "phi": 0.5})
    out = op.outputs
    xdot = op.model.xdot(op.x, op.u)
    names = op.model.state_names
    assert xdot[names.index("psi")] == pytest.approx(out["turn_rate"], rel=1e-12)
    assert out["turn_rate"] > 0
    assert abs(out["ay"]) < 1e-9
    assert out["n"] * math.cos(0.5) == pytest.approx(1.0, abs=1.5e-2)
    # the coordinated-turn rate tan φ = VΩ/g holds to the same order
    assert out["turn_rate"] == pytest.approx(9.80665 * math.tan(0.5) / cond["V"], rel=2e-2)


def test_speeds_given_as_mach_eas_cas_give_the_same_trim(models):
    model = models["a310.yaml"]
    op = sf.trim(model, V=250, H=4000)
    out = op.outputs
    for kind in ("Mach", "EAS", "CAS"):
        again = sf.trim(model, {kind: out[kind], "H": 4000})
        assert again.states["V"] == pytest.approx(250.0, rel=1e-12), kind
    # EAS = V sqrt(rho/rho0); the CAS of a subsonic point lies between EAS and V
    assert out["EAS"] == pytest.approx(250 * math.sqrt(out["rho"] / 1.225), rel=1e-14)
    assert out["EAS"] < out["CAS"] < 250.0
    # the longitudinal model takes them too
    lon = sf.build_model(sf.load_deck(deck_path("a310.yaml")))
    assert sf.trim(lon, Mach=out["Mach"], H=4000).states["V"] == pytest.approx(250.0, rel=1e-12)


@pytest.mark.parametrize(
    ("condition", "message"),
    [
        (
            {"V": 250, "Mach": 0.7, "H": 0},
            "condition: expected at most one of V, Mach, EAS, CAS, found V and Mach",
        ),
        (
            {"V": 250, "H": 0, "phi": 0.3, "turn_rate": 0.1},
            "condition: expected at most one of turn_rate, phi, n, pitch_rate, "
            "found phi and turn_rate",
        ),
        (
            {"V": 250, "H": 0, "bank": 0.3},
            "condition: unknown condition 'bank'; expected one of: V, H, gamma, Mach, EAS, CAS",
        ),
        (
            {"H": 0, "phi": 0.3},
            "condition: missing flight condition 'V' (or one of Mach, EAS, CAS)",
        ),
        (
            {"V": 250, "H": 0, "n": 0.8},
            "condition: expected a load factor n > 1 (a turn's load factor), found 0.8",
        ),
        (
            {"CAS": "700 kt", "H": 0},
            "condition: expected a subsonic calibrated airspeed CAS, found 360.111 m/s (Mach "
            "1.06 at this altitude; the subsonic pitot formula does not apply above Mach 1: "
            "give V or Mach instead)",
        ),
    ],
)
def test_bad_conditions_are_one_line_usage_errors(models, condition, message):
    with pytest.raises(UsageError) as info:
        sf.trim(models["a310.yaml"], condition)
    assert str(info.value) == message


def test_a_deck_without_lateral_data_names_what_is_missing(tmp_path):
    text = open(deck_path("a310.yaml")).read()
    lines = [ln for ln in text.splitlines(True) if not ln.startswith(("  CY:", "  Cl:", "  Cn:"))]
    path = tmp_path / "lon.yaml"
    path.write_text("".join(lines))
    deck = sf.load_deck(path)
    sf.trim(sf.build_model(deck), V=250, H=0)  # the longitudinal model still runs
    with pytest.raises(sf.DeckError) as info:
        sf.build_model(deck, "six_dof")
    assert str(info.value) == (
        f"{path} aero.CY.beta: missing required key (the six_dof model needs it)"
    )


def test_engine_angular_momentum_enters_the_rotational_equations():
    """J ω̇ = M − ω × (J ω + h) with h = (h_x, 0, 0): the gyroscopic terms, by hand."""
    hx = 2.0e4
    spun = sf.build_model(sf.load_deck(deck_path("a310.yaml"), {"propulsion.h_x": hx}), "six_dof")
    plain = sf.build_model(sf.load_deck(deck_path("a310.yaml")), "six_dof")
    x = np.array([230.0, 0.05, 0.02, 0.1, -0.2, 0.3, 0.1, 0.05, 0.0, 0.0, 0.0, 3000.0])
    u = np.array([0.7, -0.02, 0.01, -0.01])
    d = spun.xdot(x, u) - plain.xdot(x, u)
    Ixx, Iyy, Izz, Ixz = (plain.param(f"mass.{k}") for k in ("Ixx", "Iyy", "Izz", "Ixz"))
    J = np.array([[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]])
    expected = np.linalg.solve(J, -np.cross(x[3:6], [hx, 0.0, 0.0]))
    np.testing.assert_allclose(d[3:6], expected, rtol=1e-10, atol=1e-15)
    assert np.all(d[:3] == 0) and np.all(d[6:] == 0)
