"""Property-based tests: generated decks, studies, golden files and command lines, valid and
broken, each end with exit status 0, 1 or 2, in bounded time, without a traceback, with one
line on stderr for an error and nothing from CasADi (``tests/fuzzing.py`` generates the
cases and states the properties).

A bounded number of examples, derandomised so that every run checks the same cases (about
30 s in all, and some 45 s more for the newer surfaces: 6-DOF conditions, the F-16's tables,
``--set`` on table entries, sensitivity, design, simulate, report and 6-DOF studies);
``scripts/fuzz.py --cases N --seed S [--kind K]`` runs as many as wanted.  The generators
leave out the slow cases (``fuzzing.SKIP_SLOW``: F-16 reports away from its quickest
condition, reports of mutated F-16 tables); the inputs issue 17 listed are run one by one.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

pytest.importorskip("hypothesis")

from fuzzing import (  # noqa: E402
    Case,
    argv_case,
    check_case,
    clean_deck_case,
    deck_case,
    design_case,
    problems,
    report_case,
    run_case,
    sensitivity_case,
    set_table_case,
    simulate_case,
    six_dof_case,
    six_dof_study_case,
    study_case,
    table_case,
    warm_up,
)
from fuzzing_terms import held_study_case, terms_case  # noqa: E402
from hypothesis import HealthCheck, given, note, settings  # noqa: E402

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="each case runs in a fork")


def _settings(examples: int) -> settings:
    return settings(
        max_examples=examples,
        deadline=None,
        database=None,
        derandomize=True,
        suppress_health_check=list(HealthCheck),
    )


@pytest.fixture(scope="module", autouse=True)
def _warm():
    warm_up(("six_dof",))  # the forked cases inherit the compiled models (6-DOF, F-16 too)


def check(case: Case) -> None:
    note(case.show())
    outcome = run_case(case)
    note(f"exit {outcome.code} ({outcome.ended}, {outcome.seconds:.2f} s)\n{outcome.stderr}")
    assert problems(case, outcome) == []


@_settings(60)
@given(deck_case())
def test_decks_and_command_lines(case):
    check(case)


@_settings(15)
@given(clean_deck_case())
def test_valid_command_lines(case):
    """Valid command lines on the shipped decks: exit 0 (or 1: no trim), quietly."""
    check(case)


@_settings(25)
@given(study_case())
def test_studies(case):
    check(case)


@_settings(12)
@given(check_case())
def test_golden_files(case):
    check(case)


@_settings(10)
@given(argv_case())
def test_bad_command_lines(case):
    check(case)


@_settings(5)
@given(six_dof_case())
def test_six_dof_conditions(case):
    """Turns by rate, bank or load factor, sideslips, pull-ups, Mach/EAS/CAS."""
    check(case)


@_settings(6)
@given(table_case())
def test_f16_tables(case):
    """Mutated table data, breakpoints, ``times``, interpolation, ``data_unit``."""
    check(case)


@_settings(5)
@given(set_table_case())
def test_set_on_table_entries(case):
    check(case)


@_settings(4)
@given(sensitivity_case())
def test_sensitivity(case):
    check(case)


@_settings(4)
@given(design_case())
def test_design(case):
    check(case)


@_settings(4)
@given(simulate_case())
def test_simulate(case):
    check(case)


@_settings(3)
@given(report_case())
def test_report(case):
    check(case)


@_settings(3)
@given(six_dof_study_case())
def test_six_dof_studies(case):
    check(case)


def test_the_checks_catch_what_they_should():
    """The properties flag a traceback, several lines, CasADi's messages and a hang."""
    from fuzzing import Outcome

    case = Case("trim", ["trim", "x.yaml"])
    assert problems(case, Outcome(2, "", "symflight: error: x\n", 0.1, "exit")) == []
    assert problems(case, Outcome(2, "", "Traceback (most recent call last):\n  x\n", 0.1, "exit"))
    assert problems(case, Outcome(2, "", "symflight: error: a\nmore\n", 0.1, "exit"))
    assert problems(case, Outcome(0, "", "CasADi - 2026 WARNING(...)\n", 0.1, "exit"))
    assert problems(case, Outcome(None, "", "", 20.5, "timeout"))
    assert problems(case, Outcome(3, "", "symflight: error: x\n", 0.1, "exit"))
    assert problems(Case("trim", ["trim", "--json"]), Outcome(0, "{", "", 0.1, "exit"))
    cvodes = "[CVODES WARNING]  CVode\n  Internal t = 39.26 and h = 3.1e-15 are such that\n"
    assert problems(Case("report", ["report"]), Outcome(0, cvodes, "", 0.1, "exit"))
    assert problems(
        Case("trim", ["trim"]), Outcome(1, "This is Ipopt version 3.14", "a\n", 0.1, "exit")
    )
    assert problems(Case("report", ["report"]), Outcome(0, "", "", 59.0, "exit")) == []
    assert problems(Case("trim", ["trim"]), Outcome(0, "", "", 21.0, "exit"))
    design = Case("design", ["design", "--json"])

    def designed(after: float) -> str:
        free = {"path": "mass.m", "after": after, "low": 4e5, "high": 5e5}
        return json.dumps({"design": {"met": True, "free": [free]}})

    assert problems(design, Outcome(0, designed(1.2e5), "", 1.0, "exit"))  # issue 17's
    assert problems(design, Outcome(0, designed(4.5e5), "", 1.0, "exit")) == []
    assert problems(design, Outcome(0, designed(5e5 * (1 + 1e-12)), "", 1.0, "exit")) == []
    outcome = run_case(Case("argv", ["trim", "--help"]))
    assert outcome.code == 0 and "usage: symflight trim" in outcome.stdout


_F16_TRIM = "trim {dir}/deck.yaml -c V=502ft/s -c H=0".split()
_A310 = "aircraft/a310.yaml -c V=250 -c H=4000"
#: the inputs issue 17 listed, each once an internal error or a false answer: (kind, argv,
#: a table edit of the F-16 deck or None)
_ISSUE_17 = [
    *(
        ("table", _F16_TRIM, edit)
        for edit in [
            ("Cm", "q", "times", {"p_hat": 1}),
            ("CX", "q", "times", {"rudder": 1}),
            ("Cm", "q", "times", {"q_hat": -1}),
            ("Cm", "q", "times", {"q_hat": True}),
            ("Cn", "r", "times", {"throttle": 1}),
            ("Cm", "q", "data_unit", "lbf"),
        ]
    ),
    *(
        (kind, line.split(), None)
        for kind, line in [
            (
                "set_table",
                "linearize aircraft/f16.yaml -c V=502ft/s -c H=0 "
                "--set aero.Cn.tables.r.data[3]=1e300",
            ),
            (
                "simulate",
                f"simulate {_A310} --model six_dof --states longitudinal "
                "--perturb V=1 --duration 5 --out {dir}/s",
            ),
            ("simulate", f"simulate {_A310} --perturb q=1e6 --duration 5 --out {{dir}}/s"),
            (
                "design",
                f"design {_A310} --target short_period.zeta>=0.3 --free mass.m:400t:500t --json",
            ),
        ]
    ),
    (
        "design",
        f"design {_A310} --target short_period.zeta=0.5 --free aero.Cm.q --write".split() + [""],
        None,
    ),
]


@pytest.mark.parametrize(("kind", "argv", "edit"), _ISSUE_17)
def test_the_inputs_issue_17_listed_end_cleanly(kind, argv, edit):
    """The fuzz properties hold on every input issue 17 listed (they were skipped by the
    generators while being fixed): exit 0/1/2, one line, no traceback or CasADi output."""
    import yaml
    from fuzzing import TABLE_DECK

    files = {}
    if edit is not None:
        tree = yaml.safe_load(TABLE_DECK.read_text(encoding="utf-8"))
        coefficient, table, key, value = edit
        tree["aero"][coefficient]["tables"][table][key] = value
        files["deck.yaml"] = yaml.safe_dump(tree, sort_keys=False, width=1000).encode()
    root = Path(__file__).resolve().parents[1]
    argv = [str(root / a) if a.startswith("aircraft/") else a for a in argv]
    case = Case(kind, argv, files)
    outcome = run_case(case)
    assert problems(case, outcome) == [], (outcome.stdout[-2000:], outcome.stderr)
    assert "internal error" not in outcome.stderr


@_settings(15)
@given(terms_case())
def test_declared_controls_and_named_terms(case):
    """Decks with ``controls:`` entries and ``terms:`` (sensible or junk), ``-c`` of held
    controls, ``--set`` / ``--wrt`` / ``--free`` of named terms (issue 18)."""
    check(case)


@_settings(5)
@given(held_study_case())
def test_studies_over_a_held_control(case):
    check(case)
