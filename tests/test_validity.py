"""Validity warnings (symflight.analysis.validity): exact lines for the F-16 and A310, a study's count."""

from __future__ import annotations

import json
import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.analysis.validity import KINDS, kind_bits, point_values, validity
from symflight.cli import main

F16 = str(AIRCRAFT / "f16.yaml")

MACH_2 = (
    "Mach = 2.011 is above the breakpoints of propulsion.turbine.{military,maximum} (0 … 1): "
    "the engine's thrust is extrapolated"
)
ON_30000_FT = (
    "H = 30000 ft (9144 m) sits on a breakpoint of propulsion.turbine.{military,maximum}: "
    "the Jacobian takes the slope of the cell above"
)
ALPHA_45 = (
    "alpha = 45.59 deg is above the breakpoints of aero.CX.tables.base, aero.CZ.tables.base, "
    "aero.Cm.tables.base, aero.Cl.tables.base, aero.Cn.tables.base (-10 … 45 deg): the tables "
    "are extrapolated"
)


@pytest.fixture(scope="module")
def f16():
    return sf.build_model(sf.load_deck(F16))


def _warned(capsys, argv):
    """(the JSON's warnings, the stderr warning lines) of one command."""
    assert main([*argv, "--json"]) == 0
    out, err = capsys.readouterr()
    lines = [e.removeprefix("symflight: warning: ") for e in err.splitlines()]
    return json.loads(out)["warnings"], lines


def test_mach_2_is_beyond_the_turbine_tables(capsys):
    """Mach 2.01 past the engine tables' Mach <= 1; 30 000 ft on their breakpoint, in ft
    beside m, one line for the tables the power level reads (military-maximum at 55.7 %)."""
    argv = ["trim", F16, "-c", "V=2000ft/s", "-c", "H=30000ft"]
    warnings, printed = _warned(capsys, argv)
    assert warnings == printed == [MACH_2, ON_30000_FT]
    # the same in the text output and in linearize's record
    assert main(argv) == 0
    printed = capsys.readouterr().err.splitlines()
    assert printed == [f"symflight: warning: {w}" for w in (MACH_2, ON_30000_FT)]
    warnings, _ = _warned(capsys, ["linearize", *argv[1:]])
    assert warnings == [MACH_2, ON_30000_FT]


def test_alpha_45_6_is_beyond_the_45_deg_edge(capsys, f16):
    warnings, printed = _warned(capsys, ["trim", F16, "-c", "V=130ft/s", "-c", "H=0"])
    assert warnings == printed == [ALPHA_45]
    op = sf.trim(f16, V=130 * 0.3048, H=0.0)
    (w,) = op.validity
    assert (w.kind, w.variable, w.side, w.unit) == ("table", "alpha", "above", "deg")
    assert math.degrees(w.value) == pytest.approx(45.5947, abs=1e-4)
    assert (math.degrees(w.low), math.degrees(w.high)) == pytest.approx((-10.0, 45.0), abs=1e-12)
    # the tables times a rate, a sideslip or a surface that is 0 here are not named
    assert w.paths == tuple(f"aero.{c}.tables.base" for c in ("CX", "CZ", "Cm", "Cl", "Cn"))
    assert sf.linearize(op).warnings == [ALPHA_45]


def test_a_breakpoint_shared_by_three_tables_is_one_line(f16):
    """H = 30 000 ft sits on a breakpoint of idle, military and maximum: one line naming
    the three (the power level unknown: every table counts)."""
    check = validity(f16)
    values = {"H": np.array([9144.0, 9000.0]), "Mach": np.array([0.5, 0.5])}
    lines = [w.text for w in check.records(values, 2)]
    assert lines == [
        "H = 30000 ft (9144 m) sits on a breakpoint of "
        "propulsion.turbine.{idle,military,maximum}: the Jacobian takes the slope of the cell "
        "above"
    ]
    # below 50 % power the turbine reads idle-military, from 50 % military-maximum
    low = check.records({**values, "power": np.array([30.0, 30.0])}, 2)
    assert low[0].paths == ("propulsion.turbine.idle", "propulsion.turbine.military")


def test_the_a310_at_its_normal_point_has_none(capsys):
    warnings, printed = _warned(
        capsys, ["linearize", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000"]
    )
    assert warnings == printed == []
    from symflight.report import stability_report

    report = stability_report("aircraft/a310.yaml", {"V": 250, "H": 4000}, responses=False)
    assert report["warnings"] == []


def test_limits_and_atmosphere_over_a_response():
    """N points (a response's samples): one line per kind and side, the extreme value."""
    model = sf.build_model(sf.load_deck("aircraft/a310.yaml"))
    op = sf.trim(model, V=250, H=4000)
    n = 3
    states = {k: np.full(n, v) for k, v in op.states.items()}
    controls = {k: np.full(n, v) for k, v in op.controls.items()}
    states["alpha"] = np.radians([2.0, 25.0, -12.0])
    states["H"] = np.array([4000.0, -5200.0, -6000.0])
    controls["elevator"] = np.radians([0.0, 0.0, 20.5])
    outputs = {k: np.full(n, v) for k, v in op.outputs.items()}
    check = validity(model)
    values = point_values(model, states, controls, outputs)
    lines = [w.text for w in check.records(values, n)]
    assert lines == [
        "H = -6000 m is below the range of the 1976 standard atmosphere (geopotential "
        "altitude -5000 … 84852 m): its formulas are extrapolated",
        "alpha = -12 deg is past limits.alpha (-10 … 20 deg)",
        "alpha = 25 deg is past limits.alpha (-10 … 20 deg)",
        "elevator = 20.5 deg is past controls.elevator (-20 … 20 deg)",
    ]
    mask = check.mask(values, n)
    assert mask.sum(axis=1).tolist() == [0, 2, 3]
    bits = kind_bits(check.checks, mask)
    assert [[k for k in range(len(check.checks)) if b >> k & 1] for b in bits.tolist()] == [
        np.flatnonzero(row).tolist() for row in mask
    ]
    assert {c.kind for c in check.checks} <= set(KINDS)
    # a bound the trim sits on is not "past" it (IPOPT may be 1e-8 outside)
    on = dict(values, elevator=np.full(n, math.radians(20.0) * (1 + 1e-8)))
    assert not check.mask(on, n)[:, [c.variable == "elevator" for c in check.checks]].any()


F16_STUDY = """\
aircraft: {deck}
name: f16_warnings
grid:
  V: [130 ft/s, 500 ft/s, 2000 ft/s]
  H: [0 ft, 30000 ft]
outputs: [trim]
"""


def test_a_study_counts_the_warnings_of_each_point(tmp_path, capsys, f16):
    """The ``warnings`` column is the single point's number of lines (the N = 1 case), and
    the summary lists each kind with its count."""
    path = tmp_path / "s.yaml"
    path.write_text(F16_STUDY.format(deck=F16))
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    table = pq.read_table(out / "results.parquet").to_pydict()
    # (130 ft/s: α = 45.6° at sea level, no trim at 30 000 ft; 2000 ft/s: Mach 1.79 and 2.01)
    assert table["status"] == ["ok", "failed", "ok", "ok", "ok", "ok"]
    assert table["warnings"] == [1, 0, 0, 1, 1, 2]
    for k in range(6):
        V, H, status = table["V"][k], table["H"][k], table["status"][k]
        if status != "ok":
            assert table["warnings"][k] == 0
            continue
        op = sf.trim(f16, V=V, H=H)
        assert table["warnings"][k] == len(op.warnings), (V, H)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["warnings"] == {
        "alpha above the aerodynamic tables' breakpoints (-10 … 45 deg)": 1,
        "Mach above the engine tables' breakpoints (0 … 1)": 2,
        "H on a breakpoint of propulsion.turbine.{idle,military,maximum}": 2,
    }
    # the bits of warnings.kinds are the checks each point fails
    check = validity(f16)
    kinds = table["warnings.kinds"]
    assert [bin(b).count("1") for b in kinds] == table["warnings"]
    alpha = next(
        k
        for k, c in enumerate(check.checks)
        if c.kind == "table" and c.side == "above" and c.variable == "alpha"
    )
    assert [b >> alpha & 1 for b in kinds] == [1, 0, 0, 0, 0, 0]
    assert summary["warned"] == sum(1 for w in table["warnings"] if w)
    assert "  warnings  " in printed
    for line, count in summary["warnings"].items():
        assert f"{count:>11}  {line}" in printed


def test_the_report_data_holds_the_trim_warnings():
    """The report's one ``warnings`` list starts with the trim's validity lines."""
    from symflight.report import stability_report

    cond = {"V": "2000 ft/s", "H": "30000 ft"}
    data = stability_report(F16, cond, responses=False)
    assert data["warnings"][:2] == [MACH_2, ON_30000_FT]
