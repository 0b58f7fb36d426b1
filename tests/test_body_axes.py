"""Body-axis force coefficients (aero.axes: body) and the moment transfer to the CG."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.analysis.checks import fd_check
from symflight.errors import DeckError

BASE = (AIRCRAFT / "a310.yaml").read_text()
WIND = "  CL: {zero: 0, alpha: 4.982, q: -0.35, elevator: 0.435}\n  CD: {zero: 0.0175, k1: 0, k2: 0.06}\n"
BODY = (
    "  axes: body\n"
    "  CX: {zero: -0.02, alpha: 0.35, q: 0.1, elevator: -0.01}\n"
    "  CZ: {zero: -0.1, alpha: -4.9, q: -2.0, elevator: -0.43, alphadot: -1.0}\n"
)


def _deck(tmp_path, text: str, name: str = "body.yaml", overrides=None):
    path = tmp_path / name
    path.write_text(text)
    return sf.load_deck(path, overrides)


@pytest.fixture
def body(tmp_path):
    assert WIND in BASE
    return _deck(tmp_path, BASE.replace(WIND, BODY))


def test_body_coefficients_are_the_body_force_and_lift_drag_follow(body):
    """L, D, Y are the body force (q̄S·(C_X, C_Y, C_Z)) turned into wind axes, exactly."""
    model = sf.build_model(body, "six_dof")
    x = np.array([230.0, 0.08, 0.05, 0.02, -0.03, 0.04, 0.2, 0.1, 0.0, 0.0, 0.0, 3000.0])
    u = np.array([0.7, -0.02, 0.01, -0.02])
    y = model.output_values(x, u)
    a, b = x[1], x[2]
    qS = y["qbar"] * model.param("geometry.S")
    L, D, Y = y["L"], y["D"], y["Y"]
    wind = np.array([-D, Y, -L])
    C_bw = np.array(
        [
            [math.cos(a) * math.cos(b), -math.cos(a) * math.sin(b), -math.sin(a)],
            [math.sin(b), math.cos(b), 0.0],
            [math.sin(a) * math.cos(b), -math.sin(a) * math.sin(b), math.cos(a)],
        ]
    )
    body_force = C_bw @ wind
    # the body force from the deck's own numbers, written here again
    p = model.param
    adot = model.xdot(x, u)[1]
    scale_q = model.param("geometry.c") / (p("aero.rates.factor") * p("aero.rates.speed"))
    qhat, adhat = x[4] * scale_q, adot * scale_q
    cx = (
        p("aero.CX.zero")
        + p("aero.CX.alpha") * a
        + p("aero.CX.q") * qhat
        + p("aero.CX.elevator") * u[1]
    )
    cz = (
        p("aero.CZ.zero")
        + p("aero.CZ.alpha") * a
        + p("aero.CZ.q") * qhat
        + p("aero.CZ.elevator") * u[1]
        + p("aero.CZ.alphadot") * adhat
    )
    np.testing.assert_allclose(body_force[[0, 2]], qS * np.array([cx, cz]), rtol=1e-12)
    assert body_force[1] == pytest.approx(qS * y["CY"], rel=1e-12)


def test_body_axis_deck_longitudinal_and_six_dof_agree(body):
    """The longitudinal model (C_L, C_D derived from C_X, C_Z) and the 6-DOF model (the body
    force itself) give the same trim and longitudinal eigenvalues, to 1e-9."""
    lon = sf.build_model(body)
    six = sf.build_model(body, "six_dof")
    op_l = sf.trim(lon, V=230, H=3000)
    op_s = sf.trim(six, V=230, H=3000)
    assert op_s.states["alpha"] == pytest.approx(op_l.states["alpha"], abs=1e-12)
    assert op_s.controls["elevator"] == pytest.approx(op_l.controls["elevator"], abs=1e-12)
    names = ("V", "alpha", "q", "theta", "H")
    A6 = sf.linearize(op_s, states=list(names)).A
    eig6 = np.sort_complex(np.linalg.eigvals(A6))
    eig_l = np.sort_complex(np.linalg.eigvals(sf.linearize(op_l).A))
    np.testing.assert_allclose(eig6, eig_l, rtol=1e-9, atol=1e-12)
    for op in (op_l, op_s):
        diffs, worst = fd_check(sf.linearize(op), rtol=1e-6)
        assert not diffs, worst


def test_moments_move_to_the_cg_exactly(tmp_path):
    """Cm about the CG = Cm(x_ref) + C_Z·(x_ref − x_cg) (c-lengths aft); same for C_n with C_Y."""
    text = BASE.replace("  Iyy: 9.72e6 kg m^2\n", "  Iyy: 9.72e6 kg m^2\n  xcg: 0.30\n")
    text = text.replace("  rates: {", "  x_ref: 0.25\n  rates: {")
    moved = _deck(tmp_path, text, "moved.yaml")
    plain = sf.load_deck(AIRCRAFT / "a310.yaml")
    x = np.array([230.0, 0.08, 0.05, 0.02, -0.03, 0.04, 0.2, 0.1, 0.0, 0.0, 0.0, 3000.0])
    u = np.array([0.7, -0.02, 0.01, -0.02])
    m1, m0 = sf.build_model(moved, "six_dof"), sf.build_model(plain, "six_dof")
    y1, y0 = m1.output_values(x, u), m0.output_values(x, u)
    a, b = x[1], x[2]
    c, span = m1.param("geometry.c"), m1.param("geometry.b")
    qS = y0["qbar"] * m1.param("geometry.S")
    L, D, Y = y0["L"], y0["D"], y0["Y"]
    F_z = -D * math.sin(a) * math.cos(b) + Y * -math.sin(a) * math.sin(b) - L * math.cos(a)
    # the reference point 0.05 c ahead of the CG: r = (0.05 c, 0, 0), (r × F)_y = −r_x F_z,
    # i.e. C_m + C_Z·(x_ref − x_cg) as the book writes it
    dx = (0.30 - 0.25) * c
    assert y1["M_A"] == pytest.approx(y0["M_A"] - dx * F_z, rel=1e-12)
    assert y1["CY"] == y0["CY"]
    assert y0["N_A"] == pytest.approx(qS * span * y0["Cn"], rel=1e-12)
    F_y = -D * math.sin(b) + Y * math.cos(b)
    assert y1["N_A"] == pytest.approx(y0["N_A"] + dx * F_y, rel=1e-12)  # (r × F)_z = r_x F_y
    # the longitudinal model moves its pitching moment the same way (β = 0)
    lon1, lon0 = sf.build_model(moved), sf.build_model(plain)
    xl, ul = np.array([230.0, 0.0, -0.03, 0.08, 3000.0, 0.0]), np.array([0.7, -0.02])
    z1, z0 = lon1.output_values(xl, ul), lon0.output_values(xl, ul)
    Fz = -z0["D"] * math.sin(0.08) - z0["L"] * math.cos(0.08)
    assert z1["M_A"] == pytest.approx(z0["M_A"] - dx * Fz, rel=1e-12)
    # moving the CG aft makes the airplane less stable: C_mα rises by C_Lα·Δx/c (about)
    cm_a = [sf.linearize(sf.trim(m, V=230, H=3000)).A for m in (lon0, lon1)]
    q, alpha = 2, 3
    assert cm_a[1][q, alpha] > cm_a[0][q, alpha]


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            (WIND, "  axes: body\n  CZ: {alpha: -4.9}\n"),
            "aero: expected CX and CZ with axes: body (or axes: wind with CL and CD), found no CX",
        ),
        (
            (WIND, WIND + "  CX: {zero: -0.02}\n"),
            "aero: expected CL and CD with axes: wind, found CX too (a body-axis coefficient)",
        ),
        (
            (WIND, "  axes: stability\n" + WIND),
            "aero.axes: expected one of 'wind', 'body', found 'stability'",
        ),
    ],
)
def test_bad_axes_are_one_line(tmp_path, edit, message):
    with pytest.raises(DeckError) as info:
        _deck(tmp_path, BASE.replace(*edit), "bad.yaml")
    text = str(info.value)
    assert text.startswith(str(tmp_path / "bad.yaml") + ":") and text.endswith(message)
    assert "\n" not in text
