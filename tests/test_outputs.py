"""Declared outputs of the linear model (issue 20, item 1): exact C and D.

The outputs ``nz``, ``nz_pilot``, ``ay_pilot``, ``gamma_dot`` (each model's
``linear_outputs``), every output of the trim and every state.  Checked here against
what the test computes itself:

* C and D against central differences of the outputs' values (step 1e-7 of each
  variable's scale; truncation ~h²·y''' and rounding ~1e-16·|y|/h, so agreement to 1e-6
  of the row's largest entry is a real check: a wrong Jacobian is off by O(1));
* the body specific force from the state derivative, f = v̇_b + ω × v_b − g_b (v_b from
  V, α, β; its rate by the chain rule from V̇, α̇, β̇), at an arbitrary state: ``nz`` and
  the existing ``ay`` are its −z/g and y components;
* the pilot's station by hand: a_p = a_cg + ω̇ × r + ω × (ω × r), with ω̇ the rows p, q,
  r of ẋ, written out component by component;
* trims: the load factor in level flight (nz = cos θ: the body −z specific force of
  1 g tilted by the pitch attitude; 1 is the load factor normal to the path), in a
  ball-centred level turn (nz = cos α·√(1 + (VΩ/g)²) exactly: the specific force is
  perpendicular to the velocity and has no body-y part), in a pull-up (q̇ = 0:
  nz_pilot − nz = q²·z_p/g, the x_p term vanishes);
* gamma_dot against the derivative of γ = asin(Ḣ/V) along ẋ;
* the JSON, ``--mat`` and ``to_control()`` shapes and names; bad ``--outputs`` and bad
  ``geometry.pilot`` as one-line errors; without ``--outputs`` the record is unchanged.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import CONDITIONS, deck_path

import symflight as sf
from symflight.cli import main
from symflight.errors import DeckError, UsageError
from symflight.io.deck import load_deck_text
from symflight.io.matfile import read_mat

G0 = 9.80665
PILOT = {"x": 4.5, "y": 0.4, "z": -1.2}  # m: forward, right, above the CG


def pilot_deck(name: str):
    """A shipped deck with the pilot's station added (as a deck would write it)."""
    text = open(deck_path(name), encoding="utf-8").read()
    station = "  pilot: {x: 4.5 m, y: 40 cm, z: -1.2 m}\n"
    assert text.count("geometry:\n") == 1
    return load_deck_text(text.replace("geometry:\n", "geometry:\n" + station), f"{name}-pilot")


@pytest.fixture(scope="module")
def six_dof():
    return {d: sf.build_model(pilot_deck(d), "six_dof") for d in CONDITIONS}


@pytest.fixture(scope="module")
def longitudinal():
    return {d: sf.build_model(pilot_deck(d)) for d in CONDITIONS}


def _values(model, names, x, u):
    return np.asarray(model.output_matrices(names)(x, u, model.param_values)[0]).ravel()


def _central(model, names, x, u):
    """∂y/∂x and ∂y/∂u by central differences (step 1e-7 of each variable's scale)."""
    cols = []
    for vec, which in ((x, 0), (u, 1)):
        for i in range(len(vec)):
            h = 1e-7 * max(1.0, abs(vec[i]))
            plus, minus = [x.copy(), u.copy()], [x.copy(), u.copy()]
            plus[which][i] += h
            minus[which][i] -= h
            cols.append((_values(model, names, *plus) - _values(model, names, *minus)) / (2 * h))
    J = np.array(cols).T
    return J[:, : len(x)], J[:, len(x) :]


def _assert_rows_close(mine, theirs, rtol):
    scale = np.maximum(np.abs(theirs).max(axis=1, keepdims=True), 1e-8)
    assert np.max(np.abs(mine - theirs) / scale) <= rtol


SIX_DOF_OUTPUTS = (
    "nz",
    "nz_pilot",
    "ay_pilot",
    "gamma_dot",
    "ay",
    "gamma",
    "qbar",
    "Mach",
    "EAS",
    "n",
    "beta",
    "r",
)
LONGITUDINAL_OUTPUTS = ("nz", "nz_pilot", "gamma_dot", "gamma", "qbar", "Mach", "EAS", "q")


@pytest.mark.parametrize("deck", list(CONDITIONS))
def test_C_and_D_are_the_derivatives_of_the_outputs_six_dof(six_dof, deck):
    model = six_dof[deck]
    op = sf.trim(model, **CONDITIONS[deck][0], phi=math.radians(30))
    lin = sf.linearize(op, outputs=SIX_DOF_OUTPUTS)
    C, D = _central(model, SIX_DOF_OUTPUTS, op.x, op.u)
    _assert_rows_close(lin.C, C, 1e-6)
    _assert_rows_close(lin.D, D, 1e-6)
    assert lin.C.shape == (len(SIX_DOF_OUTPUTS), 12) and lin.D.shape == (len(SIX_DOF_OUTPUTS), 4)
    # a state as an output of itself: a row of the identity, no feedthrough
    assert lin.C[-1].tolist() == [float(n == "r") for n in lin.state_names]
    assert not lin.D[-1].any()
    assert lin.y0[-1] == op.states["r"]


def test_C_and_D_off_trim_with_alphadot_lift_six_dof():
    """An arbitrary state, C_Lα̇ ≠ 0 (α̇ solved from the forces: nz and γ̇ read it)."""
    deck = pilot_deck("mirage.yaml").with_overrides({"aero.CL.alphadot": 1.3})
    model = sf.build_model(deck, "six_dof")
    x = np.array([210.0, 0.09, 0.03, 0.1, 0.15, -0.05, 0.5, 0.2, 0.3, 0.0, 0.0, 3000.0])
    u = np.array([0.7, -0.04, 0.01, 0.02])
    names = SIX_DOF_OUTPUTS
    _, C_exact, D_exact = model.output_matrices(names)(x, u, model.param_values)
    C, D = _central(model, names, x, u)
    _assert_rows_close(np.asarray(C_exact), C, 1e-6)
    _assert_rows_close(np.asarray(D_exact), D, 1e-6)
    assert abs(np.asarray(D_exact)[0, 1]) > 0.1  # nz reads the elevator


@pytest.mark.parametrize("deck", list(CONDITIONS))
def test_C_and_D_are_the_derivatives_of_the_outputs_longitudinal(longitudinal, deck):
    model = longitudinal[deck]
    # off trim, with α̇ lift: the outputs' α̇ terms enter C and D
    x = np.array([CONDITIONS[deck][0]["V"], 0.05, 0.04, 0.08, 1500.0, 0.0])
    u = np.array([0.6, -0.05])
    names = LONGITUDINAL_OUTPUTS
    y, C_exact, D_exact = model.output_matrices(names)(x, u, model.param_values)
    C, D = _central(model, names, x, u)
    _assert_rows_close(np.asarray(C_exact), C, 1e-6)
    _assert_rows_close(np.asarray(D_exact), D, 1e-6)


def _body_specific_force(model, x, u):
    """f = v̇_b + ω × v_b − g_b of the 6-DOF model, from ẋ (the test's own kinematics)."""
    V, a, b, p, q, r, phi, th = x[:8]
    Vd, ad, bd = model.xdot(x, u)[:3]
    ca_, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    vb = np.array([V * ca_ * cb, V * sb, V * sa * cb])
    vb_dot = np.array(
        [
            Vd * ca_ * cb - V * sa * cb * ad - V * ca_ * sb * bd,
            Vd * sb + V * cb * bd,
            Vd * sa * cb + V * ca_ * cb * ad - V * sa * sb * bd,
        ]
    )
    g = model.param("environment.gravity")
    g_b = g * np.array([-math.sin(th), math.sin(phi) * math.cos(th), math.cos(phi) * math.cos(th)])
    return vb_dot + np.cross([p, q, r], vb) - g_b


@pytest.mark.parametrize("deck", list(CONDITIONS))
def test_nz_ay_and_the_pilot_station_at_an_arbitrary_state(six_dof, deck):
    model = six_dof[deck]
    V = CONDITIONS[deck][0]["V"]
    x = np.array([V, 0.07, -0.04, 0.3, -0.2, 0.25, 0.4, 0.1, 0.3, 10.0, -5.0, 2000.0])
    u = np.array([0.6, -0.03, 0.02, -0.01])
    nz, ay, nzp, ayp = _values(model, ("nz", "ay", "nz_pilot", "ay_pilot"), x, u)
    f = _body_specific_force(model, x, u)
    g = model.param("environment.gravity")
    assert ay == pytest.approx(f[1], rel=1e-12, abs=1e-12 * g)
    assert nz == pytest.approx(-f[2] / g, rel=1e-12)
    # the pilot's station, by hand: ω̇ × r + ω × (ω × r), component by component
    p, q, r = x[3:6]
    pd, qd, rd = model.xdot(x, u)[3:6]
    X, Y, Z = PILOT["x"], PILOT["y"], PILOT["z"]
    dot, w2 = p * X + q * Y + r * Z, p * p + q * q + r * r
    ay_hand = f[1] + (rd * X - pd * Z) + (q * dot - Y * w2)
    fz_hand = f[2] + (pd * Y - qd * X) + (r * dot - Z * w2)
    assert abs(ayp - ay) > 0.05  # the rotational terms are not small here
    assert ayp == pytest.approx(ay_hand, rel=1e-12)
    assert nzp == pytest.approx(-fz_hand / g, rel=1e-12)


def test_longitudinal_nz_and_nz_pilot_at_an_arbitrary_state(longitudinal):
    model = longitudinal["a310.yaml"]
    x = np.array([230.0, 0.05, 0.06, 0.08, 1500.0, 0.0])
    u = np.array([0.6, -0.05])
    nz, nzp, gd = _values(model, ("nz", "nz_pilot", "gamma_dot"), x, u)
    xd = model.xdot(x, u)
    out = model.output_values(x, u)
    # the longitudinal model's own force balance: γ̇ = (L + T sin(α + α_F))/(mV) − g cos γ/V,
    # so the specific force normal to the path is V γ̇ + g cos γ, along it V̇ + g sin γ; nz is
    # their body −z component
    V, gamma, alpha = x[0], x[1], x[3]
    normal, along = V * xd[1] + G0 * math.cos(gamma), xd[0] + G0 * math.sin(gamma)
    assert nz == pytest.approx((normal * math.cos(alpha) - along * math.sin(alpha)) / G0, rel=1e-12)
    qd = xd[2]
    assert nzp == pytest.approx(nz + (qd * PILOT["x"] + x[2] ** 2 * PILOT["z"]) / G0, rel=1e-12)
    assert gd == xd[1] and out["alphadot"] == pytest.approx(x[2] - gd, rel=1e-14)


@pytest.mark.parametrize("deck", list(CONDITIONS))
def test_load_factor_in_level_flight(six_dof, longitudinal, deck):
    cond = CONDITIONS[deck][0]
    op6 = sf.trim(six_dof[deck], **cond)
    lin6 = sf.linearize(op6, outputs="nz,n")
    assert lin6.y0[0] == pytest.approx(math.cos(op6.states["theta"]), rel=1e-12)
    assert lin6.y0[0] == lin6.y0[1]  # the 6-DOF's n is the same body −Z/(mg)
    op = sf.trim(longitudinal[deck], **cond)
    nz = sf.linearize(op, outputs=["nz"]).y0[0]
    assert nz == pytest.approx(math.cos(op.outputs["theta"]), rel=1e-12)
    # (1 is the load factor normal to the flight path; in body axes it is tilted by θ)
    assert 0.99 < nz < 1.0


@pytest.mark.parametrize("deck", list(CONDITIONS))
def test_load_factor_in_a_ball_centred_level_turn(six_dof, deck):
    cond = CONDITIONS[deck][0]
    op = sf.trim(six_dof[deck], **cond, phi=math.radians(40))
    lin = sf.linearize(op, outputs="nz,ay,nz_pilot")
    nz, ay, nzp = lin.y0
    V, alpha, omega = op.states["V"], op.states["alpha"], op.outputs["turn_rate"]
    assert ay == pytest.approx(0.0, abs=1e-9)  # ball centred
    exact = math.cos(alpha) * math.sqrt(1 + (V * omega / G0) ** 2)
    assert nz == pytest.approx(exact, rel=1e-12)
    # against 1/cos φ: the difference is the α tilt (about 1 - cos α)
    assert abs(nz * math.cos(op.states["phi"]) - 1) < 2 * (1 - math.cos(alpha)) + 1e-3
    # steady turn: ω̇ = 0, ω × (ω × r) only
    p, q, r = (op.states[k] for k in "pqr")
    X, Y, Z = PILOT["x"], PILOT["y"], PILOT["z"]
    fz_pilot = -nz * G0 + r * (p * X + q * Y + r * Z) - Z * (p * p + q * q + r * r)
    assert nzp == pytest.approx(-fz_pilot / G0, rel=1e-12)


def test_nz_pilot_in_a_pull_up(six_dof):
    """q̇ = 0 and q ≠ 0: the pilot ahead of the CG reads what the CG reads plus q²·z_p/g
    (above the CG, z_p < 0: nearer the centre of the loop, less); x_p does not enter."""
    model = six_dof["a310.yaml"]
    op = sf.trim(model, V=200.0, H=3000.0, pitch_rate=math.radians(2))
    lin = sf.linearize(op, outputs="nz,nz_pilot,ay_pilot,q")
    nz, nzp, ayp, q = lin.y0
    assert q == pytest.approx(math.radians(2), rel=1e-12)
    assert abs(model.xdot(op.x, op.u)[4]) < 1e-12  # q̇ = 0
    assert nzp - nz == pytest.approx(q**2 * PILOT["z"] / G0, rel=1e-9)
    assert nzp < nz  # the sign: z_p < 0 (above) reads less
    assert ayp == pytest.approx(0.0, abs=1e-9)
    # the point mass's pull-up: (V q + g cos γ)/g normal to the path, cos α of it in body z
    V, alpha, gamma = op.states["V"], op.states["alpha"], op.outputs["gamma"]
    assert nz == pytest.approx(
        (V * q + G0 * math.cos(gamma)) * math.cos(alpha) / G0, rel=2e-2
    )  # (α tilts the path normal; the thrust's x-part makes the rest)


def _gamma(x):
    """γ = asin(Ḣ/V), Ḣ = u sin θ − v sin φ cos θ − w cos φ cos θ (the test's own)."""
    V, a, b, _, _, _, phi, th = x[:8]
    u, v, w = V * math.cos(a) * math.cos(b), V * math.sin(b), V * math.sin(a) * math.cos(b)
    hdot = u * math.sin(th) - v * math.sin(phi) * math.cos(th) - w * math.cos(phi) * math.cos(th)
    return math.asin(hdot / V)


def test_gamma_dot_is_the_rate_of_gamma_along_the_state_derivative(six_dof):
    model = six_dof["mirage.yaml"]
    x = np.array([210.0, 0.09, 0.03, 0.1, 0.15, -0.05, 0.5, 0.2, 0.0, 0.0, 0.0, 3000.0])
    u = np.array([0.7, -0.04, 0.01, 0.02])
    gamma, gamma_dot = _values(model, ("gamma", "gamma_dot"), x, u)
    assert gamma == pytest.approx(_gamma(x), rel=1e-13)
    xd, h = model.xdot(x, u), 1e-6
    numeric = (_gamma(x + h * xd) - _gamma(x - h * xd)) / (2 * h)
    assert abs(gamma_dot) > 0.01  # (not zero: a real rate)
    assert gamma_dot == pytest.approx(numeric, rel=1e-8)


def test_state_space_objects_carry_the_outputs(six_dof):
    control = pytest.importorskip("control")
    op = sf.trim(six_dof["a310.yaml"], V=250.0, H=4000.0)
    plain = sf.linearize(op, states="lateral")
    sys0 = plain.to_control()
    assert sys0.output_labels == list(plain.state_names) and np.array_equal(sys0.C, np.eye(4))
    assert plain.C.shape == (0, 4) and plain.D.shape == (0, 4) and plain.output_names == ()
    lin = sf.linearize(op, states="lateral", inputs="aileron,rudder", outputs="ay_pilot,r,beta")
    sys = lin.to_control()
    assert isinstance(sys, control.StateSpace)
    assert sys.output_labels == ["ay_pilot", "r", "beta"]
    assert sys.input_labels == ["aileron", "rudder"] and sys.state_labels == list(lin.state_names)
    np.testing.assert_array_equal(sys.C, lin.C)
    np.testing.assert_array_equal(sys.D, lin.D)
    assert lin.C.shape == (3, 4) and lin.D.shape == (3, 2)
    assert lin.output_units == ("m/s^2", "rad/s", "rad")
    # (full C restricted to the kept columns)
    _, C_full, D_full = six_dof["a310.yaml"].output_matrices(("ay_pilot",))(
        op.x, op.u, op.model.param_values
    )
    cols = [op.model.state_names.index(n) for n in lin.state_names]
    np.testing.assert_array_equal(lin.C[0], np.asarray(C_full)[0, cols])
    assert lin.D[0].tolist() == np.asarray(D_full)[0, [2, 3]].tolist()
    ss = lin.to_scipy()
    np.testing.assert_array_equal(ss.C, lin.C)
    np.testing.assert_array_equal(ss.D, lin.D)
    assert plain.to_scipy().C.shape == (4, 4)


def _cli(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_and_mat_with_outputs(capsys, tmp_path):
    base = ["linearize", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000", "--json"]
    code, plain, _ = _cli(capsys, *base)
    assert code == 0
    plain = json.loads(plain)
    assert isinstance(plain["outputs"], dict) and "C" not in plain and "trim_outputs" not in plain
    mat = tmp_path / "lin"
    code, text, _ = _cli(capsys, *base, "--outputs", "nz,q,gamma_dot,qbar", "--mat", str(mat))
    assert code == 0
    rec = json.loads(text)
    assert rec["outputs"] == ["nz", "q", "gamma_dot", "qbar"]
    assert rec["output_units"] == ["-", "rad/s", "rad/s", "Pa"]
    assert np.shape(rec["C"]) == (4, 5) and np.shape(rec["D"]) == (4, 2)
    assert rec["trim_outputs"] == plain["outputs"]  # the trim's outputs, kept
    for key in ("A", "B", "states", "inputs", "eigenvalues", "modes"):
        assert rec[key] == plain[key]
    assert rec["trim"]["states"] == plain["trim"]["states"]
    assert rec["C"][1] == [0.0, 0.0, 1.0, 0.0, 0.0] and rec["y0"][3] == plain["outputs"]["qbar"]
    back = read_mat(str(mat) + ".mat")
    assert back["output_names"] == rec["outputs"] and back["output_units"] == rec["output_units"]
    np.testing.assert_array_equal(back["C"], np.array(rec["C"]))
    np.testing.assert_array_equal(back["D"], np.array(rec["D"]))
    np.testing.assert_array_equal(back["y0"], np.array(rec["y0"]))
    # the text output shows them too
    code, text, _ = _cli(capsys, *base[:-1], "--outputs", "nz")
    assert code == 0 and "outputs: nz [-] = 0.999217" in text and "\nC " in text


BAD_OUTPUTS = [
    ("nzz", "--outputs: unknown output 'nzz'; expected some of: V, gamma, q, alpha, H, x, rho"),
    ("nz,,q", "--outputs: expected a comma-separated list of names, found 'nz,,q'"),
    ("q,q", "--outputs: expected each name once, found 'q' twice"),
    ("ay_pilot", "--outputs: unknown output 'ay_pilot'"),  # (no lateral axis: longitudinal)
    (
        "nz_pilot",
        "aircraft/a310.yaml geometry.pilot: missing: nz_pilot is read at the pilot's station",
    ),
]


@pytest.mark.parametrize(("names", "message"), BAD_OUTPUTS)
def test_bad_outputs_are_one_line_errors(capsys, names, message):
    argv = ["linearize", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000", "--outputs", names]
    code, _, err = _cli(capsys, *argv)
    assert code == 2
    assert err.startswith("symflight: error: " + message)
    assert err.count("\n") == 1 and "Traceback" not in err


def test_unknown_output_lists_every_choice():
    op = sf.trim(sf.build_model(sf.load_deck(deck_path("a310.yaml")), "six_dof"), V=250, H=4000)
    with pytest.raises(UsageError) as info:
        sf.linearize(op, outputs=["nz", "nope"])
    listed = str(info.value).split("expected some of: ")[1].split(", ")
    assert listed == [s.name for s in op.model.spec.linear_output_choices]
    assert {"nz", "nz_pilot", "ay_pilot", "gamma_dot", "ay", "beta"} <= set(listed)


@pytest.mark.parametrize(
    ("station", "message"),
    [
        ("{x: 3 m}", "geometry.pilot.z: missing required key"),
        ("{x: 3 kg, z: 0}", "geometry.pilot.x: expected a length"),
        ("{x: 3 m, z: 0, w: 1}", "geometry.pilot.w: unknown key; expected one of: x, y, z"),
        ("4 m", "geometry.pilot: expected a mapping of keys, found '4 m'"),
    ],
)
def test_bad_pilot_station_is_a_one_line_deck_error(station, message):
    text = open(deck_path("a310.yaml"), encoding="utf-8").read()
    bad = text.replace("geometry:\n", f"geometry:\n  pilot: {station}\n")
    with pytest.raises(DeckError) as info:
        load_deck_text(bad, "bad.yaml")
    assert message in str(info.value) and "\n" not in str(info.value)


def test_pilot_station_is_a_parameter_in_si():
    deck = pilot_deck("a310.yaml")
    assert deck["geometry.pilot.y"] == pytest.approx(0.4)
    moved = deck.with_overrides({"geometry.pilot.x": "10 ft"})
    model = sf.build_model(moved, "six_dof")
    assert model.param("geometry.pilot.x") == pytest.approx(3.048)
