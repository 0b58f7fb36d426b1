"""Property-based tests: generated decks, studies, golden files and command lines, valid and
broken, each end with exit status 0, 1 or 2, in bounded time, without a traceback, with one
line on stderr for an error and nothing from CasADi (``tests/fuzzing.py`` generates the
cases and states the properties).

A bounded number of examples, derandomised so that every run checks the same cases (about
30 s in all); ``scripts/fuzz.py --cases N --seed S`` runs as many as wanted.
"""

from __future__ import annotations

import os

import pytest

pytest.importorskip("hypothesis")

from fuzzing import (  # noqa: E402
    Case,
    argv_case,
    check_case,
    clean_deck_case,
    deck_case,
    problems,
    run_case,
    study_case,
    warm_up,
)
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
    warm_up()  # the forked cases inherit the compiled models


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
    outcome = run_case(Case("argv", ["trim", "--help"]))
    assert outcome.code == 0 and "usage: symflight trim" in outcome.stdout
