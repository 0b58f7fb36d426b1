"""The Stevens & Lewis F-16 as a whole deck — table aerodynamics, body axes, the CG, the
turbine with its power lag, h_x, g = 32.17 ft/s² — against the independent reference of
the book's subroutine F (tests/reference_f16.py) and the book's printed trims.

symflight flies it in the 1976 standard atmosphere, the book in its own simple model
(ρ₀ = 2.377e-3 slug/ft³, T = 519·(1 − 0.703e-5 h) °R): the two differ by about 4e-5 in
density at sea level and up to ~1e-3 at 10 000 ft, which bounds the tolerances below.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference_f16 as ref
from f16_aero_deck import f16_model

import symflight as sf

FT = ref.FT


@pytest.fixture(scope="module")
def f16():
    return {xcg: f16_model(xcg) for xcg in (0.30, 0.35, 0.38)}


#: Table 3.6-3 of the book (3rd ed.): throttle, elevator (deg), alpha (rad) at 502 ft/s, SL
PRINTED = {
    0.35: (0.1385, -0.7588, 0.03691),
    0.30: (0.1485, -1.931, 0.03936),
    0.38: (0.1325, -0.05590, 0.03544),
}


@pytest.mark.parametrize("xcg", sorted(PRINTED))
def test_the_nominal_level_trims_of_table_3_6_3(f16, xcg):
    op = sf.trim(f16[xcg], V=502 * FT, H=0)
    assert op.residual < 1e-12 and op.states["beta"] == pytest.approx(0.0, abs=1e-12)
    mine = (op.controls["throttle"], math.degrees(op.controls["elevator"]), op.states["alpha"])
    z, _, _ = ref.trim(502.0, 0.0, xcg)
    theirs = (z[0], z[1], z[2])  # the reference (the book's atmosphere): to the density's 4e-5
    np.testing.assert_allclose(mine, theirs, rtol=3e-4, atol=3e-5)
    for a, printed in zip(mine, PRINTED[xcg], strict=True):
        digits = 10 ** (math.floor(math.log10(abs(printed))) - 3)  # 4 printed significant digits
        assert abs(a - printed) <= max(1.5 * digits, 5e-5), (a, printed)  # (or the density's)
    # the power level is in equilibrium with the throttle (TGEAR: 64.94 δt below 0.77)
    assert op.states["power"] == pytest.approx(64.94 * op.controls["throttle"], rel=1e-12)


def test_longitudinal_eigenvalues_match_the_reference_jacobian(f16):
    """The relaxed-stability F-16 at x_cg = 0.35: a split, unstable short period, as the
    book's; every longitudinal root within 5e-4 of the reference's complex-step A."""
    op = sf.trim(f16[0.35], V=502 * FT, H=0)
    names = ("V", "alpha", "q", "theta", "H", "power")
    mine = np.sort_complex(np.linalg.eigvals(sf.linearize(op, states=list(names)).A))
    _, x, u = ref.trim(502.0, 0.0, 0.35)
    h = 1e-30
    A = np.zeros((13, 13))
    for k in range(13):
        xx = np.array(x, dtype=complex)
        xx[k] += 1j * h
        A[:, k] = np.imag(ref.xdot(xx, u, 0.35)) / h
    rows = [ref.STATES.index(n) for n in ("VT", "alpha", "Q", "theta", "alt", "POW")]
    theirs = np.sort_complex(np.linalg.eigvals(A[np.ix_(rows, rows)]))
    np.testing.assert_allclose(mine, theirs, rtol=5e-4, atol=5e-5)
    assert max(mine.real) > 0.1  # the unstable real root of the split short period


#: Table 3.5-2 as the book prints it: XD(1..13) (VT, alpha, beta, phi, theta, psi, P, Q, R,
#: north, east, altitude rates in ft/s, rad/s …, power %/s)
PRINTED_352 = [-75.23724, -0.8813491, -0.4759990, 2.505734, 0.3250820, 2.145926, 12.62679]
PRINTED_352 += [0.9649671, 0.5809759, 342.4439, -266.7707, 248.1241, -58.68999]


@pytest.mark.parametrize("atmosphere", ["stevens_lewis", "standard"])
def test_table_3_5_2_state_derivative(atmosphere):
    """The book's model check: ẋ at its test state (x_cg = 0.4) against the printed values.

    With the book's atmosphere (``atmosphere.model: stevens_lewis``) every row is within
    2.5e-7 of the print but the moment rows, 2e-4 (the book's code rounds its inertia
    constants C1…C9 to 3–4 digits: tests/test_reference_f16.py) and V̇, α̇, β̇, 5e-6 (its
    mass);
    with the 1976 standard, whose density at 10 000 ft is 1e-3 from the book's, within 2e-3.
    """
    overrides = {"mass.xcg": 0.4, "atmosphere.model": atmosphere}
    model = sf.build_model(sf.load_deck("aircraft/f16.yaml", overrides))
    vt, alt = 500.0, 10000.0
    x = [vt * FT, 0.5, -0.2, 0.7, -0.8, 0.9, -1.0, 1.0, -1.0, 1000 * FT, 900 * FT, alt * FT, 90.0]
    u = np.array([0.9, math.radians(20), math.radians(-15), math.radians(-20)])
    mine = model.xdot(np.array(x), u)
    book = ("VT", "alpha", "beta", "phi", "theta", "psi", "P", "Q", "R", "north", "east", "alt")
    ours = ("V", "alpha", "beta", "phi", "theta", "psi", "p", "q", "r", "x", "y", "H")
    printed = dict(zip(book + ("POW",), PRINTED_352, strict=True))
    for b, o in zip(book, ours, strict=True):
        value = mine[model.state_names.index(o)] / (FT if o in ("V", "x", "y", "H") else 1.0)
        # (VT: the mass, 636.94 slug here, 1/RM = 636.9427 in the code that printed it)
        close = {"P": 2e-4, "Q": 2e-4, "R": 2e-4, "VT": 5e-6, "alpha": 5e-6, "beta": 5e-6}
        close = close.get(b, 2.5e-7)
        tol = close if atmosphere == "stevens_lewis" else 2e-3
        assert value == pytest.approx(printed[b], rel=tol, abs=1e-6), b
    # (the printed −58.68999: the book's single-precision 217.38·0.9 − 117.38)
    assert mine[model.state_names.index("power")] == pytest.approx(printed["POW"], rel=5e-7)


def test_the_shipped_envelope_study(tmp_path):
    """aircraft/studies/f16_envelope.yaml runs; its points equal the single-point pipeline."""
    import pyarrow.parquet as pq

    from symflight.study import load_study, run_study

    plan = load_study("aircraft/studies/f16_envelope.yaml")
    assert plan.unknowns[-1] == "power" and plan.n_points == 125
    run_study(plan, tmp_path / "out", workers=1, progress=False, plots=False)
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pydict()
    model = sf.build_model(sf.load_deck("aircraft/f16.yaml"))
    ok = [k for k, s in enumerate(table["status"]) if s == "ok"]
    assert len(ok) >= 100
    for k in ok[::17]:
        op = sf.trim(model, V=table["V"][k], H=table["H"][k])
        assert table["power"][k] == pytest.approx(op.states["power"], rel=1e-8)
        assert table["throttle"][k] == pytest.approx(op.controls["throttle"], rel=1e-8)
        dr = {m.name: m for m in sf.modes(sf.linearize(op))}["dutch_roll"]
        assert table["dutch_roll.zeta"][k] == pytest.approx(dr.zeta, rel=1e-7)


@pytest.mark.parametrize("vt", [130.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0])
def test_the_level_trims_of_table_3_6_2(f16, vt):
    """Level flight at sea level from 130 to 800 ft/s (x_cg = 0.35) against the reference
    (which matches the book's printed Table 3.6-2): throttle to 1e-3, elevator to 0.02°, α to
    3e-4 rad (the two atmospheres), at 130 ft/s on the tables' extrapolated part (α 45.6°)."""
    z, _, _ = ref.trim(vt, 0.0, 0.35)
    op = sf.trim(f16[0.35], V=vt * FT, H=0)
    assert op.converged
    assert op.controls["throttle"] == pytest.approx(z[0], abs=1e-3)
    assert math.degrees(op.controls["elevator"]) == pytest.approx(z[1], abs=2e-2)
    assert op.states["alpha"] == pytest.approx(z[2], abs=3e-4)


@pytest.mark.parametrize("xcg", sorted(PRINTED))
def test_with_the_books_atmosphere_the_trims_are_the_references(xcg):
    """``atmosphere.model: stevens_lewis``: Table 3.6-3's trims to 1e-7 of the reference."""
    deck = sf.load_deck("aircraft/f16.yaml", {"mass.xcg": xcg, "atmosphere.model": "stevens_lewis"})
    op = sf.trim(sf.build_model(deck), V=502 * FT, H=0)
    z, _, _ = ref.trim(502.0, 0.0, xcg)
    mine = (op.controls["throttle"], math.degrees(op.controls["elevator"]), op.states["alpha"])
    np.testing.assert_allclose(mine, z[:3], rtol=1e-7, atol=1e-9)
