"""Options and steps shared by the commands (deck, condition, overrides, output)."""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import sys
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from symflight.analysis.conditions import ConditionError
from symflight.analysis.trim import OperatingPoint, resolve_for, trim
from symflight.errors import UsageError
from symflight.io.deck import Deck, load_deck
from symflight.io.yamlio import suggest
from symflight.physics import eom
from symflight.physics.model import Model, build_model

__all__ = [
    "parse_assignments",
    "parse_condition",
    "load_and_trim",
    "print_json",
    "print_warnings",
    "warn_validity",
]


def build(deck: Deck, args: argparse.Namespace) -> Model:
    """The deck's model, or the one ``--model`` names (one-line error if unknown); with
    ``--open-loop`` the bare airframe (no control laws, actuators or delays)."""

    name = getattr(args, "model", None)
    if name is not None and name not in eom.names():
        raise UsageError(
            f"--model {name}", f"unknown model {name!r}; {suggest(name, list(eom.names()))}"
        )
    return build_model(deck, name, laws=not getattr(args, "open_loop", False))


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

    given = parse_assignments(items, "-c")
    try:
        return resolve_for(model, given)
    except ConditionError as exc:
        if exc.missing:
            raise UsageError("-c", f"{exc.message} (e.g. -c {exc.name}=...)") from None
        raise UsageError(f"-c {exc.name}={given[exc.name]}", exc.message) from None


def load(args: argparse.Namespace) -> tuple[Deck, dict[str, str]]:
    """The deck with ``--set`` overrides applied."""

    overrides = parse_assignments(args.set, "--set")
    deck = load_deck(args.deck, overrides)
    print_warnings(deck.warnings)  # implausible but legal values: say so, go on
    return deck, overrides


def load_and_trim(args: argparse.Namespace) -> tuple[OperatingPoint, dict[str, str]]:
    """Deck -> model -> trim for a command's arguments."""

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
