#!/usr/bin/env python3
"""Fuzz the command line: generated decks, studies, golden files and command lines.

Every case must end with exit status 0, 1 or 2, within the time limit, without a
traceback, with one line on stderr for an error and nothing from CasADi (the properties
of ``tests/fuzzing.py``, which also generates the cases: the shipped decks and studies,
mutated by Hypothesis).  Unlike the test suite, which stops at the first failing case,
this runs every case and counts the failures; each is printed with its command line,
the start of its files and what went wrong.

Run: ``python scripts/fuzz.py [--cases 500] [--seed 0] [--kind KIND] [--slow]``, KIND one
of deck, study, check, argv and the newer surfaces six_dof, table (mutated F-16 tables),
set_table (``--set`` on table entries), sensitivity, design, simulate, report, study6
(6-DOF studies), terms (decks with declared controls and named terms), study_held
(studies over a held control).  ``--slow`` also runs the slow cases the test suite leaves out (F-16
reports away from its quickest condition, reports of mutated F-16 tables).  Prints
``fuzz: N cases, F failures`` last; exit status 1 if F > 0.  Linux/macOS (each case runs in
a forked process).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import fuzzing  # noqa: E402 - after the path above
from fuzzing import (  # noqa: E402
    Case,
    argv_case,
    cases,
    check_case,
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
from hypothesis import HealthCheck, Phase, given, seed, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

KINDS = {"deck": deck_case, "study": study_case, "check": check_case, "argv": argv_case}
#: the surfaces of issue 17: 6-DOF conditions, F-16 tables, --set on table entries,
#: sensitivity, design, simulate, report and 6-DOF studies
KINDS |= {
    "six_dof": six_dof_case,
    "table": table_case,
    "set_table": set_table_case,
    "sensitivity": sensitivity_case,
    "design": design_case,
    "simulate": simulate_case,
    "report": report_case,
    "study6": six_dof_study_case,
}
#: the surfaces of issue 18: declared (held) controls and named terms, on the command
#: line and in studies
KINDS |= {"terms": terms_case, "study_held": held_study_case}


def save(case: Case, folder: Path, found: list[str]) -> None:
    """A failing case as files: its inputs and ``argv.txt`` (``{dir}`` is the folder)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in case.files.items():
        (folder / name).write_bytes(data)
    argv = [a.replace("{dir}", str(folder)) for a in case.argv]
    (folder / "argv.txt").write_text(json.dumps(argv) + "\n# " + "; ".join(found) + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=500, help="how many cases (default 500)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--kind", choices=sorted(KINDS), help="only cases of this kind")
    parser.add_argument(
        "--time-limit", type=float, help="seconds a case may take (default: by kind, 20-60)"
    )
    parser.add_argument(
        "--slow", action="store_true", help="also the slow cases the test suite leaves out"
    )
    parser.add_argument(
        "--save", metavar="DIR", help="write each failing case's files and argv to DIR/fail-N/"
    )
    parser.add_argument("--quiet", action="store_true", help="print only the failures")
    args = parser.parse_args(argv)
    strategy = KINDS[args.kind]() if args.kind else st.one_of(cases(), terms_case(), terms_case())
    fuzzing.SKIP_SLOW = not args.slow
    warm_up((args.kind,) if args.kind else tuple(KINDS))
    ran: list[int] = [0]
    failures: list[tuple[Case, list[str], str]] = []
    codes: Counter = Counter()
    started = time.perf_counter()

    @seed(args.seed)
    @settings(
        max_examples=args.cases,
        deadline=None,
        database=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(strategy)
    def one(case: Case) -> None:
        outcome = run_case(case, args.time_limit)
        ran[0] += 1
        codes[f"{case.kind} {outcome.code if outcome.ended == 'exit' else outcome.ended}"] += 1
        found = problems(case, outcome, args.time_limit)
        if found:
            failures.append((case, found, outcome.stderr[-600:]))
            if args.save:
                save(case, Path(args.save) / f"fail-{ran[0]}", found)
            print(f"\nFAIL {ran[0]}: {'; '.join(found)}\n{case.show()}", flush=True)
            print(f"exit {outcome.code} in {outcome.seconds:.1f} s, stderr:", flush=True)
            print(f"{outcome.stderr[-600:]}\nstdout:\n{outcome.stdout[-400:]}", flush=True)
        elif not args.quiet and ran[0] % 50 == 0:
            elapsed = time.perf_counter() - started
            print(f"fuzz: {ran[0]} cases in {elapsed:.0f} s, {len(failures)} failures", flush=True)

    one()
    summary = Counter(problem.split(":")[0] for _, found, _ in failures for problem in found)
    if summary:
        print("\nfailures by kind of problem:")
        for problem, count in summary.most_common():
            print(f"  {count:>5}  {problem}")
    print(
        "cases by command and exit status: "
        + ", ".join(f"{k}: {n}" for k, n in sorted(codes.items()))
    )
    print(f"time: {time.perf_counter() - started:.0f} s")
    print(f"fuzz: {ran[0]} cases, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
