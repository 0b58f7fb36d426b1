"""``clamp: true`` on a table: each input clamped to [first, last] breakpoint before the
lookup, as JSBSim's tables do (no extrapolation), with exact slopes (0 outside).

The reference is numpy's ``np.interp``, which clamps at the ends too (an independent
implementation), and a bilinear interpolation written here for a 2-D table; the validity
check names no clamped table as extrapolated.
"""

from __future__ import annotations

import json
import math

import casadi as ca
import numpy as np
import pytest
from conftest import ROOT

import symflight as sf
from symflight.analysis.aero_values import aero_at
from symflight.cli import main
from symflight.io.deck import load_deck_text

BASE = (ROOT / "aircraft" / "a310.yaml").read_text()
CL_LINE = "  CL: {zero: 0, alpha: 4.982, q: -0.35, elevator: 0.435}"
CM_LINE = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}"

ALPHA_DEG = [-10.0, 0.0, 5.0, 12.0]
LIFT = [-0.9, 0.02, 0.45, 1.02]
BETA_DEG = [0.0, 2.0, 4.0]  # Cl(beta, elevator), odd in beta
ELEV_DEG = [-20.0, 0.0, 20.0]
ROLL = [[0.0, 0.001, 0.002], [-0.08, -0.079, -0.078], [-0.12, -0.118, -0.116]]


def deck_text(clamp: bool = True) -> str:
    flag = "true" if clamp else "false"
    lift = (
        f"  CL:\n    q: -0.35\n    elevator: 0.435\n    tables:\n      lift:\n"
        f"        breakpoints: {{alpha: {ALPHA_DEG}}}\n        units: {{alpha: deg}}\n"
        f"        data: {LIFT}\n        clamp: {flag}\n"
    )
    roll = (
        f"  Cl:\n    p: -6.5\n    r: 1.45\n    aileron: -0.33\n    rudder: 0.25\n    tables:\n      base:\n"
        f"        breakpoints: {{beta: {BETA_DEG}, elevator: {ELEV_DEG}}}\n"
        f"        units: {{beta: deg, elevator: deg}}\n        data: {ROLL}\n"
        f"        symmetry: {{beta: odd}}\n        clamp: {flag}\n"
    )
    text = BASE.replace(CL_LINE + "\n", lift)
    old = "  Cl: {beta: -1.3, p: -6.5, r: 1.45, aileron: -0.33, rudder: 0.25}\n"
    assert old in text and lift in text
    return text.replace(old, roll)


@pytest.fixture(scope="module")
def models():
    return {
        clamp: sf.build_model(load_deck_text(deck_text(clamp), "clamp.yaml"), "six_dof")
        for clamp in (True, False)
    }


def _bilinear(beta: float, elevator: float) -> float:
    """The 2-D table by hand: clamped inputs, bilinear in the cell, odd in beta."""
    sign = 1.0 if beta >= 0 else -1.0
    b = min(max(abs(math.degrees(beta)), BETA_DEG[0]), BETA_DEG[-1])
    e = min(max(math.degrees(elevator), ELEV_DEG[0]), ELEV_DEG[-1])
    i = min(int(np.searchsorted(BETA_DEG, b, side="right")) - 1, len(BETA_DEG) - 2)
    j = min(int(np.searchsorted(ELEV_DEG, e, side="right")) - 1, len(ELEV_DEG) - 2)
    tb = (b - BETA_DEG[i]) / (BETA_DEG[i + 1] - BETA_DEG[i])
    te = (e - ELEV_DEG[j]) / (ELEV_DEG[j + 1] - ELEV_DEG[j])
    f = ROLL
    value = (
        (1 - tb) * (1 - te) * f[i][j]
        + tb * (1 - te) * f[i + 1][j]
        + (1 - tb) * te * f[i][j + 1]
        + tb * te * f[i + 1][j + 1]
    )
    return sign * value


@pytest.mark.parametrize("alpha_deg", [-30.0, -10.0, -3.0, 0.0, 7.5, 12.0, 25.0, 80.0])
def test_a_clamped_table_holds_its_end_values(models, alpha_deg):
    alpha = math.radians(alpha_deg)
    got = aero_at(models[True], {"alpha": alpha}).terms["aero.CL.tables.lift"]
    want = np.interp(alpha_deg, ALPHA_DEG, LIFT)  # numpy clamps at the ends
    assert got == pytest.approx(want, rel=1e-14, abs=1e-15)
    unclamped = aero_at(models[False], {"alpha": alpha}).terms["aero.CL.tables.lift"]
    if ALPHA_DEG[0] <= alpha_deg <= ALPHA_DEG[-1]:
        assert unclamped == pytest.approx(got, rel=1e-14, abs=1e-15)
    else:  # linear extrapolation, as before
        assert abs(unclamped - got) > 0.05


@pytest.mark.parametrize(
    ("beta_deg", "elevator_deg"),
    [(3.0, -7.0), (-1.0, 12.0), (14.0, 0.0), (-14.0, -30.0), (25.0, 30.0), (0.0, 25.0)],
)
def test_a_clamped_symmetric_2d_table_against_a_hand_bilinear(models, beta_deg, elevator_deg):
    beta, elevator = math.radians(beta_deg), math.radians(elevator_deg)
    got = aero_at(models[True], {"beta": beta, "elevator": elevator}).terms["aero.Cl.tables.base"]
    assert got == pytest.approx(_bilinear(beta, elevator), rel=1e-13, abs=1e-16)


def _slope(model, alpha: float) -> float:
    """∂(the lift table)/∂α from the model's own expression (casadi.jacobian)."""
    aero = model.aero
    a = ca.SX.sym("alpha")
    p = dict(zip(model.param_names, map(float, model.param_values), strict=True))
    variables = {**{v: 0.0 for v in aero.variables}, "alpha": a}
    term = aero.term_values(p, variables)["aero.CL.tables.lift"]
    return float(ca.Function("d", [a], [ca.jacobian(term, a)])(alpha))


def test_the_slope_is_zero_outside_and_the_inner_cells_on_the_ends(models):
    model = models[True]
    rad = 180.0 / math.pi
    cells = np.diff(LIFT) / np.diff(ALPHA_DEG) * rad  # per rad
    assert _slope(model, math.radians(-11.0)) == 0.0
    assert _slope(model, math.radians(13.0)) == 0.0
    # on an end breakpoint the inner cell's slope (the clamp is strictly outside)
    assert _slope(model, math.radians(-10.0)) == pytest.approx(cells[0], rel=1e-12)
    assert _slope(model, math.radians(12.0)) == pytest.approx(cells[-1], rel=1e-12)
    # on an inner breakpoint the cell above, as for any table
    assert _slope(model, math.radians(5.0)) == pytest.approx(cells[2], rel=1e-12)
    assert _slope(models[False], math.radians(13.0)) == pytest.approx(cells[-1], rel=1e-12)


def test_a_clamped_table_is_not_extrapolated_in_the_warnings(tmp_path, capsys):
    """A steady sideslip of 5° lies beyond the 4° end of the rolling-moment table."""
    for clamp in (True, False):
        path = tmp_path / f"clamp_{clamp}.yaml"
        path.write_text(deck_text(clamp))
        argv = ["trim", str(path), "--model", "six_dof", "-c", "V=250", "-c", "H=4000"]
        assert main([*argv, "-c", "beta=5deg", "--json"]) == 0
        out = json.loads(capsys.readouterr().out)
        texts = out["warnings"]
        assert out["trim"]["states"]["beta"] == pytest.approx(math.radians(5.0), rel=1e-12)
        extrapolated = [t for t in texts if "aero.Cl.tables.base" in t and "extrapolated" in t]
        assert bool(extrapolated) is not clamp, texts


def test_a_point_on_a_clamped_end_is_on_a_breakpoint(models):
    from symflight.analysis.validity import validity

    model = models[True]
    values = {"alpha": np.array([math.radians(12.0), math.radians(6.0)])}
    records = validity(model).records(values, 2, kinds=("breakpoint", "table"))
    texts = [r.text for r in records]
    assert texts == [
        "alpha = 12 deg sits on a breakpoint of aero.CL.tables.lift: the Jacobian takes the "
        "slope of the cell above"
    ]


def test_clamp_must_be_true_or_false(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    text = deck_text(True)
    path.write_text(text.replace("clamp: true\n", "clamp: 1\n", 1))
    line = path.read_text().splitlines().index("        clamp: 1") + 1
    assert main(["trim", str(path), "-c", "V=250", "-c", "H=4000"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"symflight: error: {path}:{line} aero.CL.tables.lift.clamp: expected true or false, "
        "found 1"
    )


def test_a_clamped_3d_table_against_scipy_on_clipped_inputs():
    """A table of α, Mach and a held control, clamped, against scipy's trilinear
    ``RegularGridInterpolator`` at the inputs clipped by hand."""
    from scipy.interpolate import RegularGridInterpolator

    rng = np.random.default_rng(19)
    alpha, mach, flap = [-0.2, 0.0, 0.1, 0.3], [0.2, 0.6, 0.9], [0.0, 10.0, 40.0]
    data = rng.normal(size=(4, 3, 3)).round(4)
    table = (
        f"    tables:\n      cube:\n        breakpoints: {{alpha: {alpha}, Mach: {mach}, "
        f"flap: {flap}}}\n        units: {{flap: deg}}\n        data: {data.tolist()}\n"
        "        clamp: true\n"
    )
    cm = "  Cm:\n    zero: -0.025\n    alpha: -1.246\n    q: -7.5\n    elevator: -1.46\n"
    assert CM_LINE + "\n" in BASE
    text = BASE.replace(CM_LINE + "\n", cm + table)
    text = text.replace("controls:\n", "controls:\n  flap: {min: 0 deg, max: 50 deg}\n", 1)
    model = sf.build_model(load_deck_text(text, "cube.yaml"))
    grid = (np.array(alpha), np.array(mach), np.radians(flap))
    reference = RegularGridInterpolator(grid, data)
    for point in rng.uniform([-0.5, 0.0, -0.2], [0.6, 1.3, 1.0], size=(40, 3)):
        clipped = [min(max(x, g[0]), g[-1]) for x, g in zip(point, grid, strict=True)]
        variables = {"alpha": point[0], "Mach": point[1], "flap": point[2]}
        got = aero_at(model, variables).terms["aero.Cm.tables.cube"]
        assert got == pytest.approx(float(reference(clipped)[0]), rel=1e-12, abs=1e-14)
