"""Self-checks of the independent 6-DOF reference (tests/reference_six_dof.py): none of them
uses the package, so that the package's 6-DOF model can be checked against it."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference_model as lon
import reference_six_dof as ref
from conftest import CONDITIONS
from scipy.optimize import least_squares

G = ref.G
CASES = [(f.removesuffix(".yaml"), c) for f, conds in CONDITIONS.items() for c in conds]
IDS = [f"{n}-V{c['V']:g}-H{c['H']:g}" for n, c in CASES]
LON_X = [ref.STATES.index(s) for s in ("V", "alpha", "q", "theta", "x", "H")]
LAT_X = [ref.STATES.index(s) for s in ("beta", "p", "r", "phi", "psi", "y")]
LON_U, LAT_U = [0, 1], [2, 3]


def _turn_rate(x, f):
    return f[ref.STATES.index("psi")]


def _lon_trim(d, V, H, gamma=0.0):
    """(alpha, throttle, elevator) of the longitudinal reference's level/climbing trim."""

    def res(z):
        f = lon.xdot([V, gamma, 0.0, z[0], H, 0.0], [z[1], z[2]], d)
        return [f[0] / G, f[1] * V / G, f[2] * d["mass.Iyy"] / (d["mass.m"] * G * d["geometry.c"])]

    sol = least_squares(res, [0.05, 0.5, -0.05], method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.abs(res(sol.x)).max() <= 1e-14
    return sol.x


def test_decks_carry_the_yaml_numbers_and_the_lateral_table():
    for name, d in ref.DECKS.items():
        yaml_numbers = ref.load_yaml_numbers(ref.AIRCRAFT / f"{name}.yaml")
        # the yaml's lateral mass/geometry entries are those of the lateral table
        assert all(d[k] == v for k, v in yaml_numbers.items()), name
        assert len([k for k in d if k.startswith(("aero.CY", "aero.Cl.", "aero.Cn"))]) == 15
    assert ref.DECKS["a310"]["propulsion.alpha_F"] == pytest.approx(math.radians(-2), rel=1e-15)
    assert ref.DECKS["vant"]["aero.Cl.aileron"] == -0.167


@pytest.mark.parametrize(("name", "cond"), CASES, ids=IDS)
def test_level_trim_decouples(name, cond):
    """At a level trim A and B have zero longitudinal/lateral cross blocks."""
    d = ref.DECKS[name]
    x, u = ref.trim("level", d, **cond)
    A, B = ref.jacobians(x, u, d)
    assert np.abs(A[np.ix_(LON_X, LAT_X)]).max() <= 1e-12
    assert np.abs(A[np.ix_(LAT_X, LON_X)]).max() <= 1e-12
    assert np.abs(B[np.ix_(LON_X, LAT_U)]).max() <= 1e-12
    assert np.abs(B[np.ix_(LAT_X, LON_U)]).max() <= 1e-12
    # and the lateral blocks are alive
    assert np.abs(A[np.ix_(LAT_X, LAT_X)]).max() > 1e-3
    assert np.abs(B[np.ix_(LAT_X, LAT_U)]).max() > 1e-3


@pytest.mark.parametrize("gamma", [0.0, 0.04])
@pytest.mark.parametrize(("name", "cond"), CASES, ids=IDS)
def test_level_trim_equals_longitudinal_reference(name, cond, gamma):
    d = ref.DECKS[name]
    x, u = ref.trim("level", d, **cond, gamma=gamma)
    alpha, throttle, elevator = _lon_trim(d, cond["V"], cond["H"], gamma)
    assert abs(x[1] - alpha) <= 1e-9
    assert abs(u[0] - throttle) <= 1e-9
    assert abs(u[1] - elevator) <= 1e-9
    assert abs(x[7] - (alpha + gamma)) <= 1e-9
    assert np.abs(ref.xdot(x, u, d)[:8]).max() <= 1e-12


@pytest.mark.parametrize("overrides", [{}, {"aero.CL.alphadot": 1.7}, {"aero.rates.factor": 2}])
@pytest.mark.parametrize("name", sorted(ref.DECKS))
def test_symmetric_motion_is_the_longitudinal_model(name, overrides):
    """Off trim with β = p = r = φ = 0: V̇, α̇, q̇, ẋ, Ḣ and γ̇ = θ̇ − α̇ of the longitudinal
    reference (states V, γ, q, α, H, x)."""
    d = ref.DECKS[name] | overrides
    V, alpha, q, theta, H = 0.9 * d["propulsion.V_0"], 0.07, 0.04, 0.11, 2500.0
    x = [V, alpha, 0.0, 0.0, q, 0.0, 0.0, theta, 0.3, 10.0, 20.0, H]
    u = [0.6, -0.02, 0.01, 0.02]
    f = ref.xdot(x, u, d)
    g = lon.xdot([V, theta - alpha, q, alpha, H, 10.0], u[:2], d)
    np.testing.assert_allclose(f[[0, 1, 4, 11]], g[[0, 3, 2, 4]], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(f[7] - f[1], g[1], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(np.hypot(f[9], f[10]), g[5], rtol=1e-12)


def test_alphadot_is_the_fixed_point():
    """With C_Lα̇ ≠ 0 the α̇ used in the aerodynamics is the α̇ that results."""
    d = ref.DECKS["a310"] | {"aero.CL.alphadot": 2.0}
    x = [230.0, 0.06, 0.03, 0.02, 0.05, -0.03, 0.2, 0.08, 0.1, 0.0, 0.0, 3000.0]
    u = [0.7, -0.03, 0.01, -0.02]
    f = ref.xdot(x, u, d)
    again = ref._evaluate(np.array(x), np.array(u), d, f[1])
    assert again["alphadot"] == pytest.approx(f[1], rel=1e-13)
    assert ref.outputs(x, u, d)["alphadot"] == f[1]
    # and the term matters
    f0 = ref.xdot(x, u, d | {"aero.CL.alphadot": 0.0})
    assert abs(f0[1] - f[1]) > 1e-3 * abs(f[1])


@pytest.mark.parametrize("given", [{"phi": 0.5}, {"turn_rate": 0.05}, {"n": 1.5}])
@pytest.mark.parametrize(("name", "cond"), CASES, ids=IDS)
def test_level_ball_centred_turn(name, cond, given):
    d = ref.DECKS[name]
    if name == "vant" and "turn_rate" in given:
        given = {"turn_rate": 0.3}
    x, u = ref.trim("turn", d, **cond, **given)
    f, out = ref.xdot(x, u, d), ref.outputs(x, u, d)
    V, phi, theta = x[0], x[6], x[7]
    Om = f[8]
    assert np.abs(f[:8]).max() <= 1e-12 and abs(f[11]) <= 1e-9
    assert abs(out["ay"]) <= 1e-12
    for key, value in given.items():
        got = {"phi": phi, "turn_rate": Om, "n": out["n"]}[key]
        assert got == pytest.approx(value, rel=1e-12)
    # ψ̇ = Ω with the rates p = −Ω sin θ, q = Ω sin φ cos θ, r = Ω cos φ cos θ
    assert x[5] == pytest.approx(Om * math.cos(phi) * math.cos(theta), rel=1e-13)
    assert x[3] == pytest.approx(-Om * math.sin(theta), rel=1e-12, abs=1e-15)
    # n ≈ 1/cos φ: seen 1e-5 .. 1.2e-2 below it over these cases (largest: A310 230 m/s 9000 m,
    # φ ≈ 50°, θ ≈ 4.5°), since the specific force is not along body z; exactly,
    # n cos φ cos θ + (a_x/g) sin θ = 1 (no vertical acceleration), a_x² + a_z² = g² + (ΩV)²
    assert out["n"] * math.cos(phi) == pytest.approx(1.0, abs=1.5e-2)
    assert out["n"] * math.cos(phi) < 1.0
    exact = out["n"] * math.cos(phi) * math.cos(theta) + out["ax"] / G * math.sin(theta)
    assert exact == pytest.approx(1.0, rel=1e-12)
    assert math.hypot(out["ax"], out["n"] * G) == pytest.approx(math.hypot(G, Om * V), rel=1e-12)


@pytest.mark.parametrize("name", sorted(ref.DECKS))
def test_other_trims_are_equilibria(name):
    d = ref.DECKS[name]
    V, H = d["propulsion.V_0"] * 0.9, 1000.0
    x, u = ref.trim("sideslip", d, V=V, H=H, beta=0.03, gamma=0.02)
    f, out = ref.xdot(x, u, d), ref.outputs(x, u, d)
    assert np.abs(f[:9]).max() <= 1e-12 and x[2] == 0.03
    assert out["gamma_sin"] == pytest.approx(math.sin(0.02), rel=1e-12)
    assert abs(x[6]) > 1e-3 and abs(u[3]) > 1e-4  # banked, with rudder
    x, u = ref.trim("pullup", d, V=V, H=H, pitch_rate=0.05, gamma=0.02)
    f, out = ref.xdot(x, u, d), ref.outputs(x, u, d)
    assert np.abs(f[:6]).max() <= 1e-12 and x[4] == 0.05 and f[7] == 0.05
    assert out["gamma_sin"] == pytest.approx(math.sin(0.02), rel=1e-12)
    # normal specific force V q + g cos γ, seen along the body z axis
    n = math.cos(x[1]) * (0.05 * V / G + math.cos(0.02)) - math.sin(x[1]) * math.sin(0.02)
    assert out["n"] == pytest.approx(n, rel=1e-12)
    x, u = ref.trim("turn", d, V=V, H=H, gamma=0.03, phi=0.4, beta=0.01)
    f, out = ref.xdot(x, u, d), ref.outputs(x, u, d)
    assert np.abs(f[:8]).max() <= 1e-12 and x[2] == 0.01 and x[6] == 0.4
    assert out["gamma_sin"] == pytest.approx(math.sin(0.03), rel=1e-12)


def _central_jacobian(x, u, d):
    """Central differences, relative steps."""
    z0 = np.concatenate([x, u]).astype(float)
    cols = []
    for j in range(len(z0)):
        h = 1e-6 * max(abs(z0[j]), 1.0 if j not in (0, 11) else 100.0)
        zp, zm = z0.copy(), z0.copy()
        zp[j] += h
        zm[j] -= h
        fp, fm = ref.xdot(zp[:12], zp[12:], d), ref.xdot(zm[:12], zm[12:], d)
        cols.append((fp - fm) / (2 * h))
    J = np.array(cols).T
    return J[:, :12], J[:, 12:]


@pytest.mark.parametrize("name", sorted(ref.DECKS))
def test_complex_step_matches_central_differences(name):
    d = ref.DECKS[name] | {"aero.CL.alphadot": 1.3, "propulsion.y_F": 0.3}
    V = d["propulsion.V_0"]
    x_turn, u_turn = ref.trim("turn", d, V=V, H=2000.0, phi=0.6)
    points = [(x_turn, u_turn)]
    points.append(
        ([V, 0.08, 0.05, 0.1, 0.05, -0.04, 0.3, 0.1, 0.2, 0, 0, 12000.0], [0.7, -0.05, 0.02, 0.03])
    )
    for x, u in points:
        A, B = ref.jacobians(x, u, d)
        Ac, Bc = _central_jacobian(np.asarray(x, float), np.asarray(u, float), d)
        row = np.abs(np.hstack([A, B])).max(axis=1, keepdims=True)
        err = np.abs(np.hstack([A, B]) - np.hstack([Ac, Bc])) / row
        assert err.max() <= 1e-6, err.max()


@pytest.mark.parametrize("name", sorted(ref.DECKS))
def test_symmetric_level_trim_has_no_lateral_trim(name):
    for ixz in (0.0, ref.DECKS[name]["mass.Ixz"]):
        d = ref.DECKS[name] | {"mass.Ixz": ixz}
        x, u = ref.trim("level", d, V=d["propulsion.V_0"], H=1500.0)
        assert np.abs([x[2], x[3], x[5], x[6], u[2], u[3]]).max() <= 1e-12
    # an engine off the plane of symmetry needs rudder and sideslip/aileron
    d = ref.DECKS[name] | {"propulsion.y_F": 1.0}
    x, u = ref.trim("level", d, V=d["propulsion.V_0"], H=1500.0)
    assert abs(u[3]) > 1e-5


def test_missing_keys_default_to_zero_and_required_raise():
    d = {k: v for k, v in ref.DECKS["mirage"].items() if not k.startswith("aero.CY")}
    x = [200.0, 0.05, 0.02, 0, 0, 0, 0, 0.05, 0, 0, 0, 1000.0]
    assert ref.outputs(x, [0.5, 0, 0, 0], d)["CY"] == 0.0
    with pytest.raises(KeyError):
        ref.xdot(x, [0.5, 0, 0, 0], {k: v for k, v in d.items() if k != "geometry.b"})


@pytest.mark.parametrize(
    ("kind", "condition"),
    [
        ("glide", {"V": 200, "H": 0}),
        ("level", {"V": 200}),
        ("level", {"V": 200, "H": 0, "phi": 0.1}),
        ("turn", {"V": 200, "H": 0}),
        ("turn", {"V": 200, "H": 0, "phi": 0.3, "n": 1.2}),
        ("pullup", {"V": 200, "H": 0}),
    ],
)
def test_bad_trim_conditions(kind, condition):
    with pytest.raises((TypeError, ValueError)):
        ref.trim(kind, ref.DECKS["a310"], **condition)


def test_speed_equation_in_wind_axes():
    """Off trim, in 3-D: V̇ = (T·v̂ − D)/m − g Ḣ/V (gravity along the velocity)."""
    d = ref.DECKS["a310"] | {"aero.CL.alphadot": 1.1, "propulsion.beta_F": 0.02}
    x = [230.0, 0.06, 0.04, 0.03, 0.05, -0.02, 0.4, 0.15, 1.0, 0.0, 0.0, 6000.0]
    u = [0.8, -0.04, 0.02, -0.03]
    f, out = ref.xdot(x, u, d), ref.outputs(x, u, d)
    al, be, aF, bF = x[1], x[2], d["propulsion.alpha_F"], d["propulsion.beta_F"]
    v_hat = np.array([math.cos(al) * math.cos(be), math.sin(be), math.sin(al) * math.cos(be)])
    e_T = np.array([math.cos(aF) * math.cos(bF), math.sin(bF), -math.sin(aF) * math.cos(bF)])
    T_par = out["thrust"] * e_T @ v_hat
    Vdot = (T_par - out["D"]) / d["mass.m"] - G * out["gamma_sin"]
    assert f[0] == pytest.approx(Vdot, rel=1e-12)
    assert out["gamma_sin"] == pytest.approx(f[11] / x[0], rel=1e-15)


def test_left_turn_mirrors_right_turn():
    d = ref.DECKS["mirage"]
    xr, ur = ref.trim("turn", d, V=200.0, H=3000.0, turn_rate=0.05)
    xl, ul = ref.trim("turn", d, V=200.0, H=3000.0, turn_rate=-0.05)
    flip = np.array([1, 1, -1, -1, 1, -1, -1, 1, -1, 1, -1, 1])
    np.testing.assert_allclose(xl, flip * xr, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(ul, [1, 1, -1, -1] * ur, rtol=1e-10, atol=1e-14)


def test_yaml_units_outside_the_table_are_refused(tmp_path):
    deck = tmp_path / "deck.yaml"
    deck.write_text("mass: {m: 12 slug}\n", encoding="utf-8")
    with pytest.raises(ValueError, match="slug"):
        ref.load_yaml_numbers(deck)
