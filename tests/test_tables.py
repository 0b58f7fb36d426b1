"""Lookup-table terms: exact Jacobians (the cell's slope), symmetry, parameters, bad data."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.analysis.checks import fd_check
from symflight.errors import DeckError

BASE = (AIRCRAFT / "a310.yaml").read_text()
CM = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}\n"
ALPHAS = [-10, -5, 0, 5, 10, 15, 20]  # deg
ELEVATORS = [-20, -10, 0, 10, 20]  # deg


def _linear_cm_table() -> str:
    """C_m0 + C_mα α + C_mδe δe on a grid: bilinear interpolation reproduces it exactly."""
    rows = []
    for a in ALPHAS:
        row = [-0.025 - 1.246 * math.radians(a) - 1.46 * math.radians(e) for e in ELEVATORS]
        rows.append("[" + ", ".join(repr(v) for v in row) + "]")
    return (
        "  Cm:\n    q: -7.5\n    alphadot: -2.5\n    tables:\n      base:\n"
        f"        breakpoints: {{alpha: {ALPHAS}, elevator: {ELEVATORS}}}\n"
        "        units: {alpha: deg, elevator: deg}\n"
        f"        data: [{', '.join(rows)}]\n"
    )


def _deck(tmp_path, text, name="t.yaml", overrides=None):
    path = tmp_path / name
    path.write_text(text)
    return sf.load_deck(path, overrides)


@pytest.fixture
def tabled(tmp_path):
    assert CM in BASE
    return _deck(tmp_path, BASE.replace(CM, _linear_cm_table()))


@pytest.mark.parametrize("model", ["longitudinal", "six_dof"])
def test_a_table_of_a_linear_function_is_the_derivative_deck(tabled, model):
    """Same trim and A (to 1e-12): the table's Jacobian is the slope of its cell."""
    plain = sf.build_model(sf.load_deck(AIRCRAFT / "a310.yaml"), model)
    table = sf.build_model(tabled, model)
    for cond in ({"V": 250, "H": 4000}, {"V": 180, "H": 0}):
        a, b = sf.trim(plain, cond), sf.trim(table, cond)
        np.testing.assert_allclose(b.x, a.x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.u, a.u, rtol=0, atol=1e-12)
        A0, A1 = sf.linearize(a).A, sf.linearize(b).A
        np.testing.assert_allclose(A1, A0, rtol=1e-11, atol=1e-13)
        assert b.outputs["Cm_alpha"] == pytest.approx(-1.246, rel=1e-12)
        assert not fd_check(sf.linearize(b), rtol=1e-6)[0]


def test_scale_and_data_are_parameters(tabled):
    """``--set aero.Cm.tables.base.scale=…`` scales the table without recompiling."""
    model = sf.build_model(tabled)
    scaled = sf.build_model(tabled.with_overrides({"aero.Cm.tables.base.scale": 1.1}))
    assert scaled.compiled is model.compiled
    paths = [n for n in model.param_names if n.startswith("aero.Cm.tables.base.data[")]
    assert len(paths) == len(ALPHAS) * len(ELEVATORS)
    # CasADi's order: alpha (the first variable) fastest
    k = paths.index("aero.Cm.tables.base.data[1]")
    assert model.param_values[model.param_names.index(paths[k])] == pytest.approx(
        -0.025 - 1.246 * math.radians(ALPHAS[1]) - 1.46 * math.radians(ELEVATORS[0])
    )
    x, u = sf.trim(model, V=250, H=4000).x, sf.trim(model, V=250, H=4000).u
    cm0 = model.output_values(x, u)["Cm"]
    cm1 = scaled.output_values(x, u)["Cm"]
    cm_q = -7.5 * x[2] * model.param("geometry.c") / 250.0
    assert cm1 - cm_q == pytest.approx(1.1 * (cm0 - cm_q), rel=1e-12)


def _curved(tmp_path, symmetry: str):
    """A curved C_l(alpha, beta) given for beta >= 0, odd (or even) in beta."""
    alphas, betas = [0, 10, 20], [0, 5, 10, 20]
    data = [
        [0.0, -0.01 - 1e-4 * a * a, -0.025 - 2e-4 * a * a, -0.04 - 3e-4 * a * a] for a in alphas
    ]
    if symmetry == "even":
        data = [[0.01 + v for v in row] for row in data]
    text = BASE.replace(
        "  Cl: {beta: -1.3, p: -6.5, r: 1.45, aileron: -0.33, rudder: 0.25}\n",
        "  Cl:\n    p: -6.5\n    r: 1.45\n    aileron: -0.33\n    rudder: 0.25\n"
        "    tables:\n      beta:\n"
        f"        breakpoints: {{alpha: {alphas}, beta: {betas}}}\n"
        "        units: {alpha: deg, beta: deg}\n"
        f"        data: {data}\n"
        f"        symmetry: {{beta: {symmetry}}}\n",
    )
    return sf.build_model(_deck(tmp_path, text, f"{symmetry}.yaml"), "six_dof"), data, betas


def _cl(model, alpha, beta):
    x = np.array([250.0, alpha, beta, 0, 0, 0, 0, alpha, 0, 0, 0, 4000.0])
    return model.output_values(x, np.array([0.8, 0.0, 0.0, 0.0]))["Cl"], x


@pytest.mark.parametrize("symmetry", ["odd", "even"])
def test_symmetric_tables_and_their_derivative_at_zero(tmp_path, symmetry):
    model, data, betas = _curved(tmp_path, symmetry)
    b = math.radians(7.0)
    right, _ = _cl(model, math.radians(5), b)
    left, _ = _cl(model, math.radians(5), -b)
    assert left == pytest.approx(-right if symmetry == "odd" else right, rel=1e-12)
    # at beta = 0 the derivative is the one-sided slope of the first cell (not 0)
    cl_beta = _cl(model, math.radians(5), 0.0)[1]
    out = model.output_values(cl_beta, np.array([0.8, 0.0, 0.0, 0.0]))
    h = 1e-7
    up = (_cl(model, math.radians(5), h)[0] - _cl(model, math.radians(5), 0.0)[0]) / h
    assert out["Cl_beta"] == pytest.approx(up, rel=1e-6)
    assert out["Cl_beta"] != 0.0
    # by hand: at alpha = 5 deg the first cell's slope is the mean of its rows' slopes
    slope = 0.5 * (data[0][1] - data[0][0] + data[1][1] - data[1][0]) / math.radians(5)
    assert out["Cl_beta"] == pytest.approx(slope, rel=1e-12)


def test_on_a_breakpoint_the_cell_above_gives_the_slope(tmp_path):
    model, data, _ = _curved(tmp_path, "odd")
    alpha = math.radians(10)  # a breakpoint of alpha
    x = np.array([250.0, alpha, math.radians(3), 0, 0, 0, 0, alpha, 0, 0, 0, 4000.0])
    u = np.array([0.8, 0.0, 0.0, 0.0])
    A = np.asarray(model.jacobians(x, u, model.param_values)[0])
    h = 1e-7
    up = (model.xdot(x + h * np.eye(12)[1], u) - model.xdot(x, u))[3] / h  # ṗ against alpha
    down = (model.xdot(x, u) - model.xdot(x - h * np.eye(12)[1], u))[3] / h
    assert A[3, 1] == pytest.approx(up, rel=1e-5)
    assert abs(A[3, 1] - down) > 1e-3 * abs(down)  # (a kink: the cell below differs)


@pytest.mark.parametrize(
    ("table", "message"),
    [
        (
            "breakpoints: {alpha: [0, 10, 5]}\n        data: [1, 2, 3]",
            "aero.Cm.tables.t.breakpoints.alpha[2]: expected strictly increasing "
            "breakpoints, found 5 after 10",
        ),
        (
            "breakpoints: {alpha: [0, 10]}\n        data: [1, 2, 3]",
            "aero.Cm.tables.t.data: expected a list of 2 entries, found 3 entries",
        ),
        (
            "breakpoints: {alpha: [0, 10]}\n        data: [1, .nan]",
            "aero.Cm.tables.t.data[1]: expected a finite number, found nan",
        ),
        (
            "breakpoints: {alpha: [0, 10]}\n        units: {alpha: m}\n        data: [1, 2]",
            "aero.Cm.tables.t.units.alpha: expected an angle",
        ),
        (
            "breakpoints: {mach: [0, 1]}\n        data: [1, 2]",
            "aero.Cm.tables.t: unknown table variable 'mach'; expected one of: alpha, beta",
        ),
    ],
)
def test_bad_tables_are_one_line(tmp_path, table, message):
    text = BASE.replace(
        CM,
        "  Cm:\n    alpha: -1.246\n    q: -7.5\n    elevator: -1.46\n    tables:\n      t:\n"
        f"        {table}\n",
    )
    with pytest.raises(DeckError) as info:
        _deck(tmp_path, text, "bad.yaml")
    text = str(info.value)
    assert message in text and "\n" not in text


def test_a_point_on_a_breakpoint_is_named(tabled):
    """On an inner breakpoint: one line per variable (symflight.analysis.validity); the ends are not
    kinks; a point outside the breakpoints is named with the table's range."""
    from symflight.analysis.validity import validity

    check = validity(sf.build_model(tabled))

    def lines(alpha_deg, elevator_deg):
        values = {"alpha": np.radians([alpha_deg]), "elevator": np.radians([elevator_deg])}
        return [w.text for w in check.records(values, 1)]

    assert lines(5.0, -3.0) == [
        "alpha = 5 deg sits on a breakpoint of aero.Cm.tables.base: the Jacobian takes the "
        "slope of the cell above"
    ]
    assert lines(5.1, 0.5) == []
    # the ends are not kinks (linear extrapolation goes on with the end cell)
    assert lines(-10.0, 20.0) == []
    assert lines(-10.5, 0.5) == [
        "alpha = -10.5 deg is below the breakpoints of aero.Cm.tables.base (-10 … 20 deg): the "
        "tables are extrapolated",
        "alpha = -10.5 deg is past limits.alpha (-10 … 20 deg)",  # (the deck's, the same here)
    ]


def test_a_drag_table_in_mach_number(tmp_path):
    """C_D0(Mach) as a table: its value at the trim and exact Jacobians through a = a(H)."""
    text = BASE.replace(
        "  CD: {zero: 0.0175, k1: 0, k2: 0.06}\n",
        "  CD:\n    zero: 0.0\n    k2: 0.06\n    tables:\n      wave:\n"
        "        breakpoints: {Mach: [0.0, 0.6, 0.8, 0.9]}\n"
        "        data: [0.0175, 0.0175, 0.020, 0.030]\n",
    )
    deck = _deck(tmp_path, text, "mach.yaml")
    for name in ("longitudinal", "six_dof"):
        model = sf.build_model(deck, name)
        op = sf.trim(model, V=250, H=4000)
        out = op.outputs
        mach = out["Mach"]
        cd0 = np.interp(mach, [0.0, 0.6, 0.8, 0.9], [0.0175, 0.0175, 0.020, 0.030])
        assert out["CD"] == pytest.approx(cd0 + 0.06 * out["CL"] ** 2, rel=1e-12)
        assert not fd_check(sf.linearize(op), rtol=1e-6)[0]


def test_a_bspline_table(tmp_path):
    """``method: bspline`` (CasADi's cubic B-spline): a quadratic reproduced, smooth slopes."""
    machs = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    data = [0.0175 + 0.02 * m * m for m in machs]
    text = BASE.replace(
        "  CD: {zero: 0.0175, k1: 0, k2: 0.06}\n",
        "  CD:\n    zero: 0.0\n    k2: 0.06\n    tables:\n      wave:\n"
        f"        breakpoints: {{Mach: {machs}}}\n        data: {data}\n        method: bspline\n",
    )
    model = sf.build_model(_deck(tmp_path, text, "spline.yaml"))
    op = sf.trim(model, V=200, H=4000)
    out = op.outputs
    assert out["CD"] == pytest.approx(
        0.0175 + 0.02 * out["Mach"] ** 2 + 0.06 * out["CL"] ** 2, rel=1e-9
    )
    assert not fd_check(sf.linearize(op), rtol=1e-6)[0]


def test_a_study_sweeps_a_tables_scale(tmp_path, tabled):
    """A table's scale is a deck number: a study's grid varies it (no recompilation)."""
    import pyarrow.parquet as pq

    from symflight.study import load_study, run_study

    study = tmp_path / "s.yaml"
    study.write_text(
        f"aircraft: {tmp_path / 't.yaml'}\ngrid:\n  aero.Cm.tables.base.scale: [0.9, 1.0, 1.1]\n"
        "condition: {V: 250, H: 4000}\noutputs: [trim]\n"
    )
    run_study(load_study(study), tmp_path / "out", workers=1, progress=False, plots=False)
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pydict()
    for k, scale in enumerate(table["aero.Cm.tables.base.scale"]):
        deck = tabled.with_overrides({"aero.Cm.tables.base.scale": scale})
        op = sf.trim(sf.build_model(deck), V=250, H=4000)
        assert table["elevator"][k] == pytest.approx(op.controls["elevator"], rel=1e-9)
