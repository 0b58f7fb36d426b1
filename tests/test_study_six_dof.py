"""6-DOF studies: grids over turns, sideslips and speeds given as Mach/EAS/CAS, point by point
equal to the single-point pipeline (trim, modes, |φ/β|, Levels)."""

from __future__ import annotations

import math

import pyarrow.parquet as pq
import pytest
from conftest import AIRCRAFT

import symflight as sf
from symflight.criteria import point_values, point_verdicts
from symflight.errors import StudyError
from symflight.study import load_study, run_study

STUDY = """\
aircraft: {deck}
model: six_dof
grid:
{grid}
condition: {condition}
outputs: [trim, modes, approximations, flying_qualities]
flying_qualities: {{class: IV, category: A}}
"""


def _write(tmp_path, grid: str, condition: str, deck: str = "mirage.yaml"):
    path = tmp_path / "s.yaml"
    path.write_text(STUDY.format(deck=AIRCRAFT / deck, grid=grid, condition=condition))
    return path


def _run(tmp_path, grid: str, condition: str, deck: str = "mirage.yaml") -> dict:
    path = _write(tmp_path, grid, condition, deck)
    run_study(load_study(path), tmp_path / "out", workers=1, progress=False, plots=False)
    return pq.read_table(tmp_path / "out" / "results.parquet").to_pydict()


@pytest.mark.parametrize(
    ("grid", "condition", "given"),
    [
        ("  V: [200 m/s, 250 m/s]\n  phi: [0 deg, 20 deg, 40 deg]", "{H: 3000 m}", ("V", "phi")),
        ("  Mach: [0.6, 0.8]\n  n: [1.5, 2]", "{H: 5000 m, beta: 1 deg}", ("Mach", "n", "beta")),
        ("  CAS: [300 kt, 400 kt]\n  beta: [-2 deg, 3 deg]", "{H: 2000 m}", ("CAS", "beta")),
        ("  EAS: [150, 200]\n  pitch_rate: [1 deg/s, 3 deg/s]", "{H: 0 m}", ("EAS", "pitch_rate")),
    ],
)
def test_every_point_equals_the_single_point_pipeline(tmp_path, grid, condition, given):
    table = _run(tmp_path, grid, condition)
    model = sf.build_model(sf.load_deck(AIRCRAFT / "mirage.yaml"), "six_dof")
    ok = [k for k, s in enumerate(table["status"]) if s == "ok"]
    assert len(ok) >= 2
    for k in ok:
        cond = {n: table[n][k] for n in given}
        cond["H"] = table["H"][k]
        op = sf.trim(model, cond)
        assert table["V"][k] == pytest.approx(op.states["V"], rel=1e-12)
        for name in op.model.spec.trim_spec(op.trim).unknown_names:
            value = op.states.get(name, op.controls.get(name, op.outputs.get(name)))
            assert table[name][k] == pytest.approx(value, rel=1e-7, abs=1e-10), name
        modes = sf.modes(sf.linearize(op))
        by = {m.name: m for m in modes}
        dr = by["dutch_roll"]
        assert table["dutch_roll.wn"][k] == pytest.approx(dr.wn, rel=1e-8)
        assert table["dutch_roll.zeta"][k] == pytest.approx(dr.zeta, rel=1e-7)
        assert table["dutch_roll.phi_beta"][k] == pytest.approx(dr.phi_beta, rel=1e-7)
        verdicts = point_verdicts(model.spec.criteria, point_values(modes, op.outputs), "A", "IV")
        for v in verdicts:
            # (a Level column holds null where not assessed)
            assert table[f"fq.{v['criterion']}"][k] == v["level"], v["criterion"]


def test_a_cas_beyond_the_subsonic_formula_fails_that_point_only(tmp_path):
    table = _run(tmp_path, "  CAS: [300 kt, 700 kt]", "{H: 0 m}")
    assert table["status"][0] == "ok" and table["status"][1] != "ok"
    assert table["V"][1] is None or math.isnan(table["V"][1])  # (null in the table)
    assert table["CAS"][1] == pytest.approx(700 * 1852 / 3600)


@pytest.mark.parametrize(
    ("grid", "condition", "message"),
    [
        (
            "  V: [200, 250]\n  phi: [0.1, 0.2]",
            "{H: 0, turn_rate: 0.1}",
            "5 grid.phi: expected at most one of turn_rate, phi, n, pitch_rate, found "
            "turn_rate and phi",
        ),
        (
            "  V: [200, 250]\n  Mach: [0.5, 0.6]",
            "{H: 0}",
            "5 grid.Mach: expected at most one of V, Mach, EAS, CAS, found V and Mach",
        ),
        (
            "  V: [200, 250]\n  bank: [0.1, 0.2]",
            "{H: 0}",
            "5 grid.bank: unknown condition or deck path; expected one of: V, H, gamma, Mach, "
            "EAS, CAS, aero.CD.k1",
        ),
    ],
)
def test_bad_six_dof_studies_are_one_line(tmp_path, grid, condition, message):
    path = _write(tmp_path, grid, condition)
    with pytest.raises(StudyError) as info:
        load_study(path)
    assert str(info.value).startswith(f"{path}:{message}")
    assert "\n" not in str(info.value)


def test_the_longitudinal_model_has_no_bank_angle(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(
        f"aircraft: {AIRCRAFT / 'a310.yaml'}\ngrid:\n  V: [200, 250]\n  phi: [0.1, 0.2]\n"
        "condition: {H: 0}\n"
    )
    with pytest.raises(StudyError, match=r"grid\.phi: unknown condition or deck path"):
        load_study(path)
