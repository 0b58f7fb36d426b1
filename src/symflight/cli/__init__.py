"""The ``symflight`` command line: a thin layer over the Python API.

Every user error ends with one line on stderr and exit status 2 (1 for a trim that
does not exist or a check that finds a difference); ``--debug`` shows tracebacks.
CasADi's and IPOPT's own messages are not shown unless ``--verbose``
(:mod:`symflight.cli.quiet`).  An exception that is none of symflight's errors is a bug;
it too ends with one line (``symflight: internal error: …``) and exit status 2.
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
from collections.abc import Sequence

from symflight import __version__
from symflight.cli import parsers
from symflight.cli.quiet import quiet
from symflight.errors import SymflightError, TrimError, one_line

__all__ = ["main", "console", "build_parser", "COMMANDS"]

#: each command's parser, in the order of ``--help``: ``f(subparsers)`` adds it and sets
#: its ``func`` (every command's work is imported when the command runs:
#: :mod:`symflight.cli.parsers`)
COMMANDS = [
    parsers.trim,
    parsers.linearize,
    parsers.check,
    parsers.report,
    parsers.simulate,
    parsers.study,
    parsers.sensitivity,
    parsers.design,
    parsers.import_jsbsim,
    parsers.freq,
    parsers.loops,
]


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2, no usage dump)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        message = one_line(message, 300)  # an argument may hold a newline or control characters
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of all commands."""
    parser = Parser(
        prog="symflight",
        description="Aircraft trim, exact linearization and dynamic-stability analysis.",
    )
    parser.add_argument("--version", action="version", version=f"symflight {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for register in COMMANDS:
        register(sub)
    return parser


#: the one-point commands.  Python's cyclic garbage collector is off while one runs (its
#: start-up, importing numpy and CasADi and building the model, allocates much and frees
#: little: the collections cost about 5 % of a cold ``linearize``); on again after.  And
#: the process ends after one without the interpreter's teardown (:func:`console`: they
#: print, and write their charts through files they close; freeing the model's CasADi
#: expressions and the modules takes 55-60 ms of a cold F-16 ``loops`` or ``linearize``,
#: a tenth, and does nothing they need)
QUICK_COMMANDS = frozenset({"trim", "linearize", "check", "loops", "freq"})


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    enabled = gc.isenabled()
    if argv[:1] and argv[0] in QUICK_COMMANDS:
        gc.disable()
    try:
        return _main(argv)
    finally:
        if enabled:
            gc.enable()


def _main(argv: list[str]) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    debug = getattr(args, "debug", False)
    try:
        with quiet(not getattr(args, "verbose", False)):
            return int(args.func(args) or 0)
    except TrimError as exc:
        if debug:
            raise
        print(f"symflight: {exc}", file=sys.stderr)
        return 1
    except SymflightError as exc:
        if debug:
            raise
        print(f"symflight: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("symflight: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # pragma: no cover - e.g. piped into head
        return 0
    except (MemoryError, RecursionError) as exc:
        if debug:
            raise
        print(
            f"symflight: error: out of {'memory' if isinstance(exc, MemoryError) else 'stack'} "
            "(an input larger or more deeply nested than symflight can take; --debug shows "
            "where)",
            file=sys.stderr,
        )
        return 2
    except Exception as exc:  # noqa: BLE001 - a bug: still one line, not a traceback
        if debug:
            raise
        print(
            f"symflight: internal error: {type(exc).__name__}: {one_line(str(exc), 200)} "
            "(a bug; --debug shows the traceback)",
            file=sys.stderr,
        )
        return 2


def _end(status: int) -> None:
    """``os._exit(status)`` once stdout and stderr are flushed (a closed pipe: still ends)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # pragma: no cover - e.g. piped into head
            pass
    os._exit(status)


def console() -> None:
    """The ``symflight`` program (and ``python -m symflight``): :func:`main`, then the
    process ends with its exit status.

    After a study that returned (:data:`symflight.cli.study_cmd.ENDED`: its files closed,
    synced and renamed, its folder lock released, its worker processes and Dask client
    gone) and after the commands of :data:`QUICK_COMMANDS` the process ends with
    ``os._exit`` once stdout and stderr are flushed: the interpreter's teardown of the
    CasADi, numpy and pyarrow objects (about 0.1 s of a 10 000-point study's 0.5 s, 55 ms of
    a cold F-16 ``linearize``) does nothing they need.
    """
    status = main()
    study = sys.modules.get(f"{__name__}.study_cmd")
    ended = study is not None and getattr(study, "ENDED", False)
    if ended or (sys.argv[1:2] and sys.argv[1] in QUICK_COMMANDS):
        _end(status)
    raise SystemExit(status)
