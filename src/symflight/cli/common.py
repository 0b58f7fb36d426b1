"""Options and steps shared by the commands (deck, condition, overrides, output)."""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import sys
from collections.abc import Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from symflight.errors import UsageError

if TYPE_CHECKING:  # (the heavy stages load when a command runs, not to build --help)
    from symflight.analysis.trim import OperatingPoint
    from symflight.io.deck import Deck
    from symflight.physics.model import Model

__all__ = [
    "add_deck_arguments",
    "add_condition_arguments",
    "add_output_arguments",
    "parse_assignments",
    "parse_condition",
    "load_and_trim",
    "print_json",
    "print_warnings",
    "warn_validity",
]


def add_deck_arguments(parser: argparse.ArgumentParser, *, condition: bool = True) -> None:
    """DECK, ``-c NAME=VALUE``, ``--set PATH=VALUE``, ``--verbose``, ``--debug``."""
    parser.add_argument(
        "deck", metavar="DECK", help="aircraft deck (YAML), e.g. aircraft/a310.yaml"
    )
    add_condition_arguments(parser, condition=condition)
    add_model_argument(parser)
    add_common_flags(parser)


def add_model_argument(parser: argparse.ArgumentParser) -> None:
    """``--model NAME``: the model plug-in to run instead of the deck's ``model``."""
    parser.add_argument(
        "--model",
        metavar="NAME",
        default=None,
        help="model to run instead of the deck's: longitudinal or six_dof (the 6-DOF body "
        "model: turns with -c turn_rate=…, -c phi=… or -c n=…, sideslips with -c beta=…, "
        "pull-ups with -c pitch_rate=…)",
    )


def build(deck: Deck, args: argparse.Namespace) -> Model:
    """The deck's model, or the one ``--model`` names (one-line error if unknown)."""
    from symflight.physics import eom
    from symflight.physics.model import build_model

    name = getattr(args, "model", None)
    if name is not None and name not in eom.names():
        from symflight.io.yamlio import suggest

        raise UsageError(
            f"--model {name}", f"unknown model {name!r}; {suggest(name, list(eom.names()))}"
        )
    return build_model(deck, name)


def add_condition_arguments(
    parser: argparse.ArgumentParser, *, condition: bool = True, note: str = ""
) -> None:
    """``-c NAME=VALUE`` (unless ``condition`` is false) and ``--set PATH=VALUE``."""
    if condition:
        parser.add_argument(
            "-c",
            "--condition",
            dest="condition",
            action="append",
            default=[],
            metavar="NAME=VALUE",
            help="flight condition, e.g. -c V=250 -c H=13000ft -c gamma=3deg (SI if no unit); "
            "the speed as one of V, Mach, EAS, CAS" + note,
        )
    parser.add_argument(
        "--set",
        dest="set",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        help="override a deck value, e.g. --set aero.Cm.alphadot=0 --set mass.m=130t" + note,
    )


def add_common_flags(parser: argparse.ArgumentParser) -> None:
    """``--verbose`` (solver output) and ``--debug`` (tracebacks)."""
    parser.add_argument("--verbose", action="store_true", help="show IPOPT's own output")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """``--json``."""
    parser.add_argument("--json", action="store_true", help="print one JSON object (SI, radians)")


def parse_assignments(items: Sequence[str], option: str) -> dict[str, str]:
    """``["V=250", "H=4000"]`` -> ``{"V": "250", "H": "4000"}`` (one-line errors)."""
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name, value = name.strip(), value.strip()
        if not sep or not name or not value:
            raise UsageError(f"{option} {item}", "expected NAME=VALUE")
        if name in out:
            raise UsageError(f"{option} {item}", f"{name!r} given twice")
        out[name] = value
    return out


def parse_condition(model: Model, items: Sequence[str]) -> dict[str, float]:
    """Parse ``-c`` values with units for the model's condition names (SI out), resolved
    once for the trim they ask for (:class:`~symflight.analysis.trim.Condition`)."""
    from symflight.analysis.conditions import ConditionError
    from symflight.analysis.trim import resolve_for

    given = parse_assignments(items, "-c")
    try:
        return resolve_for(model, given)
    except ConditionError as exc:
        if exc.missing:
            raise UsageError("-c", f"{exc.message} (e.g. -c {exc.name}=...)") from None
        raise UsageError(f"-c {exc.name}={given[exc.name]}", exc.message) from None


def load(args: argparse.Namespace) -> tuple[Deck, dict[str, str]]:
    """The deck with ``--set`` overrides applied."""
    from symflight.io.deck import load_deck

    overrides = parse_assignments(args.set, "--set")
    deck = load_deck(args.deck, overrides)
    print_warnings(deck.warnings)  # implausible but legal values: say so, go on
    return deck, overrides


def load_and_trim(args: argparse.Namespace) -> tuple[OperatingPoint, dict[str, str]]:
    """Deck -> model -> trim for a command's arguments."""
    from symflight.analysis.trim import trim

    deck, overrides = load(args)
    model = build(deck, args)
    condition = parse_condition(model, args.condition)
    if not getattr(args, "verbose", False):
        op = trim(model, condition)
    else:
        options = {"ipopt.print_level": 5, "print_time": True, "show_eval_warnings": True}
        with _solver_output_to_stderr():  # stdout stays one JSON object / one table
            op = trim(model, condition, solver_options=options)
    warn_validity(op)
    return op, overrides


def warn_validity(op: OperatingPoint) -> None:
    """One ``symflight: warning:`` line per validity warning of the trim (stderr): outside a
    table's breakpoints, the turbine's Mach or altitude, the atmosphere, ``limits.*``, or
    on a breakpoint (:mod:`symflight.analysis.validity`)."""
    print_warnings(op.warnings)


def print_warnings(lines: Sequence[str]) -> None:
    """Each line as ``symflight: warning: LINE`` on stderr."""
    for line in lines:
        print(f"symflight: warning: {line}", file=sys.stderr)


@contextlib.contextmanager
def _solver_output_to_stderr() -> Iterator[None]:
    """Send what IPOPT prints (C-level stdout) to stderr for the duration of a solve."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # pragma: no cover - no file descriptors (embedded use)
        yield
        return
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def print_json(record: Mapping[str, Any]) -> None:
    """One JSON object on stdout (NaN/inf as null)."""
    import json

    json.dump(_clean(record), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def _clean(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value
