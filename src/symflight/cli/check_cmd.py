"""``symflight check GOLDEN.json [--only A,B]`` and ``symflight check DECK -c ... --fd``."""

from __future__ import annotations

import argparse

from symflight.cli.common import (
    add_common_flags,
    add_condition_arguments,
    add_model_argument,
    load_and_trim,
)
from symflight.errors import UsageError


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "check",
        help="CI checks: golden file unchanged; A, B agree with finite differences",
        description=(
            "symflight check GOLDEN.json [--only SECTIONS] [--rtol 1e-9]: re-run a saved "
            "'trim --json', 'linearize --json' or report.json and list every entry that "
            "changed or is no longer produced (exit 1): the trim, outputs, A, B, eigenvalues, "
            "every mode's name and figures and, of a report, its Levels and margins, trim summary, "
            "approximations and sensitivities (not its notes or time responses). "
            "symflight check DECK -c ... --fd: compare the symbolic Jacobians with a "
            "Richardson-extrapolated central difference (exit 1 beyond --rtol)."
        ),
    )
    parser.add_argument("target", metavar="GOLDEN.json|DECK")
    add_condition_arguments(parser, note=" (with --fd)")
    add_model_argument(parser)
    parser.add_argument("--states", metavar="NAMES", help="states (with --fd)")
    parser.add_argument("--inputs", metavar="NAMES", help="inputs (with --fd)")
    parser.add_argument(
        "--only",
        metavar="SECTIONS",
        help="compare only these sections of the golden file, e.g. 'A,B,eigenvalues' "
        "(of: trim, outputs, A, B, eigenvalues, modes, levels, report)",
    )
    parser.add_argument("--fd", action="store_true", help="finite-difference cross-check of A, B")
    parser.add_argument(
        "--rtol",
        type=float,
        default=None,
        help="relative tolerance, a positive finite number (default 1e-9 golden, 1e-6 with --fd)",
    )
    parser.add_argument(
        "--atol",
        type=float,
        default=1e-12,
        help="absolute tolerance of the golden check, >= 0 (default 1e-12)",
    )
    add_common_flags(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from symflight.analysis.checks import (
        check_golden,
        check_tolerance,
        difference_table,
        fd_check,
        parse_sections,
    )
    from symflight.analysis.linear import linearize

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
