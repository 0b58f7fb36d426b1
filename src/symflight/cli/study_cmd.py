"""``symflight study STUDY.yaml [--out DIR] [--workers N] [--resume] [--scheduler ADDRESS]``."""

from __future__ import annotations

import argparse
import sys

from symflight.analysis.native import enabled
from symflight.errors import UsageError
from symflight.study.dask_backend import check_address
from symflight.study.runner import run_study
from symflight.study.schema import load_study

#: set when a study has returned with every file written and closed: the ``symflight``
#: program may then end the process at once (:func:`symflight.cli.console`)
ENDED = False


def run(args: argparse.Namespace) -> int:
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers {args.workers}", "expected a whole number >= 1")
    if args.scheduler is not None and args.workers is not None:
        raise UsageError("--workers", "not with --scheduler (the cluster has its own workers)")
    if args.scheduler is not None:
        check_address(args.scheduler)
    enabled()  # a bad SYMFLIGHT_NATIVE ends here, before any work
    plan = load_study(args.study)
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
