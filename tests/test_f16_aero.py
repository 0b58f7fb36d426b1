"""The F-16's aerodynamics in the deck format against the book's build-up (the reference).

Body-axis tables, odd-in-β rolling and yawing moments, damping tables times the rates with
k = 2, V* = airspeed, and the moment transfer from x_ref = 0.35 c to the CG: the totals
C_X … C_n equal subroutine F's CXT … CNT (tests/reference_f16.py) to 1e-9, in the tables
and beyond their ends.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference_f16 as ref
from f16_aero_deck import deck_is_current, f16_model

FT = ref.FT
#: (VT ft/s, alpha deg, beta deg, p, q, r rad/s, elevator, aileron, rudder deg, xcg)
POINTS = [
    (500.0, 8.0, 3.0, 0.1, -0.05, 0.2, -3.0, 5.0, -4.0, 0.35),
    (500.0, 28.6, -11.5, 0.7, -0.8, 0.9, 20.0, -15.0, -20.0, 0.40),  # Table 3.5-2's angles
    (350.0, 41.0, 22.0, -0.3, 0.4, -0.2, -20.0, 18.0, 25.0, 0.30),
    (700.0, -7.0, -2.0, 0.0, 0.1, 0.0, 10.0, 0.0, 0.0, 0.38),
    (300.0, 50.0, 33.0, 0.2, 0.0, 0.1, -26.0, 21.0, 29.0, 0.35),  # beyond α, β and δe ends
]


def _model(tmp_path, xcg):
    return f16_model(xcg)


def test_the_shipped_deck_is_what_the_data_file_gives():
    run = deck_is_current()
    assert run.returncode == 0, run.stdout + run.stderr


def _ours(model, point) -> np.ndarray:
    vt, a, b, p, q, r, el, ail, rdr, _ = point
    x = [vt * FT, math.radians(a), math.radians(b), p, q, r, 0.0, 0.1, 0.0, 0, 0, 3000.0, 50.0]
    x = np.array(x)  # (the last: the engine's power level, %)
    u = np.array([0.5, math.radians(el), math.radians(ail), math.radians(rdr)])
    y = model.output_values(x, u)
    qS = y["qbar"] * model.param("geometry.S")
    c, span = model.param("geometry.c"), model.param("geometry.b")
    al, be = x[1], x[2]
    # C_L = C_X sα − C_Z cα; C_D = −(C_X cα cβ + C_Y sβ + C_Z sα cβ): solve for C_X, C_Z
    M = np.array(
        [[math.sin(al), -math.cos(al)], [math.cos(al) * math.cos(be), math.sin(al) * math.cos(be)]]
    )
    rhs = np.array([y["CL"], -y["CD"] - y["CY"] * math.sin(be)])
    cx, cz = np.linalg.solve(M, rhs)
    return np.array([cx, y["CY"], cz, y["Cl"], y["M_A"] / (qS * c), y["N_A"] / (qS * span)])


@pytest.mark.parametrize("point", POINTS)
def test_coefficients_equal_subroutine_f(tmp_path, point):
    model = _model(tmp_path, point[-1])
    vt, a, b, p, q, r, el, ail, rdr, xcg = point
    theirs = np.array(ref.coefficients(vt, a, b, p, q, r, (0.5, el, ail, rdr), xcg))
    ours = _ours(model, point)
    np.testing.assert_allclose(ours, theirs, rtol=2e-7, atol=2e-9)


def test_exact_jacobians_of_the_tables_against_complex_step(tmp_path):
    """∂(C_l, C_m, C_n)/∂(α, β) from CasADi (the interpolants' slopes) = complex step of the
    book's build-up, inside the cells."""
    import casadi as ca

    point = POINTS[0]
    vt, a, b, p, q, r, el, ail, rdr, xcg = point
    model = _model(tmp_path, xcg)
    X, U = ca.SX.sym("x", len(model.state_names)), ca.SX.sym("u", 4)
    y = model.outputs(X, U, model.param_values)
    names = model.output_names
    rows = [names.index(n) for n in ("Cl", "M_A", "N_A", "qbar")]
    jac = ca.Function("j", [X, U], [ca.jacobian(y[rows], X[1:3]), y[rows]])
    x = [vt * FT, math.radians(a), math.radians(b), p, q, r, 0.0, 0.1, 0.0, 0, 0, 3000.0, 50.0]
    u = [0.5, math.radians(el), math.radians(ail), math.radians(rdr)]
    J, values = (np.asarray(v) for v in jac(x, u))
    qS = float(values[3, 0]) * model.param("geometry.S")
    scale = np.array([1.0, qS * model.param("geometry.c"), qS * model.param("geometry.b")])
    ours = J[:3] / scale[:, None]  # (∂qbar/∂α = ∂qbar/∂β = 0)
    h = 1e-30
    for j, which in enumerate(("alpha", "beta")):
        args = [complex(a), complex(b)]
        args[j] += 1j * h * 180 / math.pi  # a radian's complex step, in degrees
        c = ref.coefficients(vt, args[0], args[1], p, q, r, (0.5, el, ail, rdr), xcg)
        theirs = np.array([c[3].imag, c[4].imag, c[5].imag]) / h
        np.testing.assert_allclose(ours[:, j], theirs, rtol=1e-9, atol=1e-12, err_msg=which)
