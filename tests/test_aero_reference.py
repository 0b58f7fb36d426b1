"""``aero.reference``: the point the moment data are about, from the CG in body axes; the
moments are moved to the CG exactly, M_cg = M_ref + r × F_aero.

Checked against a hand computation of r × F (the cross product and the wind-to-body
rotation written out here) at states with α, β and rates non-zero, in the 6-DOF and the
longitudinal models, through the state derivative (J ω̇ changes by exactly r × F); and
against ``aero.x_ref`` / ``mass.xcg``, which give the same transfer along x.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import ROOT

import symflight as sf
from symflight.analysis.aero_values import aero_point
from symflight.cli import main
from symflight.io.deck import load_deck_text

BASE = (ROOT / "aircraft" / "a310.yaml").read_text()
RATES = "  rates: {length: c, factor: 1, speed: 250 m/s}\n"
R = np.array([-1.17 * 0.3048, 0.3, -1.6])  # m: x forward, y right, z down
REFERENCE = "  reference: {x: -1.17 ft, y: 0.3 m, z: -1.6 m}\n"


def with_reference(text: str = BASE) -> str:
    assert RATES in text
    return text.replace(RATES, RATES + REFERENCE)


@pytest.fixture(scope="module")
def decks():
    return (
        load_deck_text(with_reference(), "ref.yaml"),
        load_deck_text(BASE, "a310.yaml"),
    )


def _cross(r: np.ndarray, f: np.ndarray) -> np.ndarray:
    """r × F, component by component."""
    return np.array(
        [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
    )


def _body_force(lift: float, drag: float, side: float, a: float, b: float) -> np.ndarray:
    """F_w = (−D, Y, −L) in body axes: C_bw = [[cα cβ, −cα sβ, −sα], [sβ, cβ, 0],
    [sα cβ, −sα sβ, cα]]."""
    ca_, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    fw = np.array([-drag, side, -lift])
    c = np.array([[ca_ * cb, -ca_ * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca_]])
    return c @ fw


STATES = [
    {"V": 230.0, "alpha": 0.09, "beta": 0.05, "p": 0.03, "q": -0.02, "r": 0.04, "H": 3000.0},
    {"V": 140.0, "alpha": -0.04, "beta": -0.11, "p": -0.1, "q": 0.05, "r": 0.0, "H": 500.0},
]
CONTROLS = {"throttle": 0.7, "elevator": -0.05, "aileron": 0.02, "rudder": -0.03}


@pytest.mark.parametrize("state", STATES)
def test_six_dof_moments_are_moved_by_r_cross_f(decks, state):
    ref, plain = (sf.build_model(d, "six_dof") for d in decks)
    about_ref = aero_point(plain, state, CONTROLS)  # the data's moments, about the point
    at_cg = aero_point(ref, state, CONTROLS)
    t = about_ref.terms
    qs = (
        0.5
        * plain.output_values(plain.state_vector(state), plain.control_vector(CONTROLS))["rho"]
        * state["V"] ** 2
        * 260.0
    )
    force = _body_force(
        qs * t["aero.CL"], qs * t["aero.CD"], qs * t["aero.CY"], state["alpha"], state["beta"]
    )
    np.testing.assert_allclose(about_ref.force, force, rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(at_cg.force, force, rtol=1e-13, atol=1e-9)
    want = about_ref.moment + _cross(R, force)
    np.testing.assert_allclose(at_cg.moment, want, rtol=1e-13, atol=1e-8 * qs)
    assert np.all(np.abs(_cross(R, force)) > 1e3)  # (not a vanishing transfer)
    # the rotational equations: J ω̇ changes by r × F exactly, the rest not at all
    x, u = ref.state_vector(state), ref.control_vector(CONTROLS)
    d = dict(zip(ref.state_names, ref.xdot(x, u) - plain.xdot(x, u), strict=True))
    m = decks[1].spec.mass
    J = np.array([[m.Ixx, 0.0, -m.Ixz], [0.0, m.Iyy, 0.0], [-m.Ixz, 0.0, m.Izz]])
    np.testing.assert_allclose(
        [d["p"], d["q"], d["r"]], np.linalg.solve(J, _cross(R, force)), rtol=1e-11
    )
    for name in ("V", "alpha", "beta", "phi", "theta", "psi", "H"):
        assert d[name] == 0.0, name


def test_the_longitudinal_pitching_moment_is_moved_by_r_cross_f(decks):
    ref, plain = (sf.build_model(d) for d in decks)
    state = {"V": 200.0, "gamma": 0.02, "q": 0.03, "alpha": 0.08, "H": 2000.0}
    controls = {"throttle": 0.6, "elevator": -0.04}
    x, u = ref.state_vector(state), ref.control_vector(controls)
    a, b = ref.output_values(x, u), plain.output_values(x, u)
    lift, drag, alpha = b["L"], b["D"], state["alpha"]
    fx = -drag * math.cos(alpha) + lift * math.sin(alpha)
    fz = -drag * math.sin(alpha) - lift * math.cos(alpha)
    want = b["M_A"] + R[2] * fx - R[0] * fz  # (r × F)_y = r_z F_x − r_x F_z
    assert a["M_A"] == pytest.approx(want, rel=1e-13)
    assert abs(a["M_A"] - b["M_A"]) > 1e5
    assert a["L"] == b["L"] and a["D"] == b["D"]


@pytest.mark.parametrize(("model", "condition"), [("longitudinal", {}), ("six_dof", {"phi": 0.4})])
def test_a_reference_along_x_is_x_ref_and_xcg(model, condition):
    """x_ref = 0.25 c, x_cg = 0.30 c: the data's point is r_x = (x_cg − x_ref)·c from the
    CG; the same trim (a turn in the 6-DOF model) as ``reference: {x: r_x}``."""
    xref = BASE.replace(RATES, RATES + "  x_ref: 0.25\n").replace(
        "  Iyy: 9.72e6 kg m^2\n", "  Iyy: 9.72e6 kg m^2\n  xcg: 0.30\n"
    )
    arm = (0.30 - 0.25) * 6.61
    point = BASE.replace(RATES, RATES + f"  reference: {{x: {arm!r} m}}\n")
    a, b = (
        sf.trim(
            sf.build_model(load_deck_text(text, "x.yaml"), model), V=200.0, H=3000.0, **condition
        )
        for text in (xref, point)
    )
    for name, value in a.states.items():
        assert b.states[name] == pytest.approx(value, rel=1e-12, abs=1e-15), name
    for name, value in a.controls.items():
        assert b.controls[name] == pytest.approx(value, rel=1e-12, abs=1e-15), name


def test_set_moves_the_reference(decks, capsys, tmp_path):
    path = tmp_path / "ref.yaml"
    path.write_text(with_reference())
    argv = ["trim", str(path), "-c", "V=200", "-c", "H=3000", "--json"]
    assert main([*argv, "--set", "aero.reference.x=0"]) == 0
    out = capsys.readouterr().out
    moved = with_reference().replace(REFERENCE, "  reference: {x: 0 m, y: 0.3 m, z: -1.6 m}\n")
    want = sf.trim(sf.build_model(load_deck_text(moved, "m.yaml")), V=200.0, H=3000.0)
    assert json.loads(out)["trim"]["states"]["alpha"] == pytest.approx(
        want.states["alpha"], rel=1e-12
    )


BAD = [
    (
        REFERENCE,
        REFERENCE + "  x_ref: 0.25\n",
        "aero.reference: expected either reference (from the CG) or x_ref (a fraction of c), found both",
    ),
    (
        REFERENCE,
        "  reference: {x: 3 kg}\n",
        "aero.reference.x: expected a length (a number in m or e.g. '13000 ft'), found '3 kg' (a mass)",
    ),
    (
        REFERENCE,
        "  reference: {x: 1 m, w: 2 m}\n",
        "aero.reference.w: unknown key; expected one of: x, y, z",
    ),
]


@pytest.mark.parametrize(("old", "new", "message"), BAD)
def test_bad_references_are_one_line(tmp_path, capsys, old, new, message):
    path = tmp_path / "bad.yaml"
    path.write_text(with_reference().replace(old, new))
    assert main(["trim", str(path), "-c", "V=200", "-c", "H=3000"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith(f"symflight: error: {path}:")
    assert err.split(" ", 3)[3] == message
