"""``symflight trim DECK -c V=250 -c H=4000 [--set PATH=VALUE] [--json]``."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING

from symflight.cli.common import add_deck_arguments, add_output_arguments, load_and_trim, print_json
from symflight.errors import format_condition

if TYPE_CHECKING:
    from symflight.analysis.trim import OperatingPoint
    from symflight.physics.eom.spec import Signal


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "trim",
        help="find the equilibrium at a flight condition",
        description="Find the steady flight (trim) of the aircraft of DECK at the flight "
        "condition given by -c (speed V, altitude H, flight-path angle gamma; units allowed): "
        "the states, the controls and the outputs (C_L, thrust, L/D, Mach ...), within the "
        "deck's control and angle-of-attack limits. Prints a table or, with --json, one object "
        "in SI units and radians. Exit status 1 with the reason if no trim exists (e.g. "
        "'needs throttle 1.28 (max 1)'), 2 for a bad deck or option.",
    )
    add_deck_arguments(parser)
    add_output_arguments(parser)
    parser.set_defaults(func=run)


_SOLVER = {"newton": "Newton", "ipopt": "IPOPT"}


def _line(signal: Signal, value: float) -> str:
    shown, unit = signal.shown(value), signal.shown_unit
    digits = {"deg": ".4f", "deg/s": ".4f", "%": ".3f", "kN": ".4f"}.get(unit, ".6g")
    return f"  {signal.name:<10} {shown:>14{digits}} {'' if unit == '-' else unit}".rstrip()


def trim_table(op: OperatingPoint, deck_path: str) -> str:
    """The human trim table (in the units the model declares people read: deg, %)."""
    model, spec = op.model, op.model.spec
    lines = [
        f"{model.deck.name} ({deck_path}), {model.eom} model",
        f"trim at {format_condition(op.condition) or 'the given condition'}",
        "",
    ]
    lines += [_line(s, float(v)) for s, v in zip(spec.states, op.x, strict=True)]
    lines += [_line(s, float(v)) for s, v in zip(spec.controls, op.u, strict=True)]
    out = op.outputs
    shown = [n for n in spec.trim_table if n in out]
    lines += ["", *(_line(spec.signal(n), out[n]) for n in shown)]
    lines += [
        "",
        f"residual {op.residual:.2e} ({'converged' if op.converged else 'NOT converged'}; "
        f"{_SOLVER[op.method]} {op.status}, {op.iterations} iterations, "
        f"{op.solve_time * 1000:.1f} ms)",
    ]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    op, overrides = load_and_trim(args)
    if args.json:
        from symflight.io.records import trim_record

        record = trim_record(op, args.deck, overrides)
        record.setdefault("deck_resolved", os.path.abspath(args.deck))
        print_json(record)
    else:
        print(trim_table(op, args.deck))
    return 0
