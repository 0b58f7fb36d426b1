"""``symflight check GOLDEN.json [--only A,B]`` and ``symflight check DECK -c ... --fd``."""

from __future__ import annotations

import argparse

from symflight.analysis.checks import (
    check_golden,
    check_tolerance,
    difference_table,
    fd_check,
    parse_sections,
)
from symflight.analysis.linear import linearize
from symflight.cli.common import (
    load_and_trim,
)
from symflight.errors import UsageError


def run(args: argparse.Namespace) -> int:
    if args.rtol is not None:
        check_tolerance(args.rtol, "--rtol")
    check_tolerance(args.atol, "--atol", zero=True)
    if args.fd and args.only is not None:
        raise UsageError("--only", "compares sections of a golden file; --fd checks A and B")
    if args.fd:
        args.deck = args.target
        op, _ = load_and_trim(args)
        lin = linearize(op, args.states, args.inputs)
        rtol = 1e-6 if args.rtol is None else args.rtol
        diffs, worst = fd_check(lin, rtol=rtol)
        n = lin.A.size + lin.B.size
        if diffs:
            print(difference_table(diffs, ("symbolic", "finite diff.")))
            print(
                f"FAIL: {len(diffs)} of {n} entries differ beyond rtol {rtol:g} "
                f"(worst scaled error {worst:.2e})"
            )
            return 1
        print(
            f"OK: {n} entries of A and B agree with finite differences "
            f"(worst scaled error {worst:.2e}, rtol {rtol:g})"
        )
        return 0
    if args.condition or args.set or args.states or args.inputs:
        raise UsageError(
            "check", "-c/--set/--states/--inputs go with --fd; a golden file carries its own"
        )
    only = None if args.only is None else parse_sections(args.only)
    rtol = 1e-9 if args.rtol is None else args.rtol
    result = check_golden(args.target, rtol=rtol, atol=args.atol, only=only)
    compared = ", ".join(f"{name} {n}" for name, n in result.counts.items())
    diffs, n = result.differences, result.compared
    if diffs:
        print(difference_table(diffs))
        print(
            f"FAIL: {len(diffs)} of {n} entries changed beyond rtol {rtol:g}, atol "
            f"{args.atol:g} ({compared})"
        )
        return 1
    print(f"OK: {n} entries match {args.target} within rtol {rtol:g} ({compared})")
    return 0
