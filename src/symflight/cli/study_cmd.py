"""``symflight study STUDY.yaml [--out DIR] [--workers N] [--resume] [--scheduler ADDRESS]``."""

from __future__ import annotations

import argparse
import sys

from symflight.errors import UsageError

#: set when a study has returned with every file written and closed: the ``symflight``
#: program may then end the process at once (:func:`symflight.cli.console`)
ENDED = False


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "study",
        help="batch trim + linearization + modes + Levels over a YAML study",
        description="Run a study file: every point's trim, exact A and B, modes, "
        "approximations and MIL-F-8785C Levels into one table, plus plots and a summary.",
        epilog="environment: studies of 5000 points or more compile their CasADi Functions "
        "to C once (with $CC, else cc) and keep them in $SYMFLIGHT_CACHE_DIR (default "
        "~/.cache/symflight); SYMFLIGHT_NATIVE=off keeps CasADi's virtual machine "
        "(the same numbers, about 3x slower).",
    )
    parser.add_argument("study", metavar="STUDY.yaml", help="the study file")
    parser.add_argument(
        "--out", metavar="DIR", help="output folder (default: the study file's name, here)"
    )
    parser.add_argument(
        "--workers",
        metavar="N",
        type=int,
        default=None,
        help="local processes (default: one per idle core for studies of 20 000 points "
        "or more, else 1)",
    )
    parser.add_argument(
        "--resume",
        action="store_true",
        help="keep the finished chunks of an interrupted run, compute the rest",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the chunks on a Dask distributed scheduler (tcp://host:8786)",
    )
    parser.add_argument(
        "--verbose", action="store_true", help="show CasADi's and IPOPT's own messages"
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from symflight.study.limits import load_checked_study
    from symflight.study.runner import run_study

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers {args.workers}", "expected a whole number >= 1")
    if args.scheduler is not None and args.workers is not None:
        raise UsageError("--workers", "not with --scheduler (the cluster has its own workers)")
    if args.scheduler is not None:
        from symflight.study.dask_backend import check_address

        check_address(args.scheduler)
    from symflight.analysis.native import enabled

    enabled()  # a bad SYMFLIGHT_NATIVE ends here, before any work
    plan = load_checked_study(args.study)
    summary = run_study(
        plan,
        args.out,
        workers=args.workers,
        resume=args.resume,
        scheduler=args.scheduler,
        stream=sys.stderr,
    )
    print(summary.text())
    global ENDED
    ENDED = True
    return 1 if summary.missing_chunks else 0
