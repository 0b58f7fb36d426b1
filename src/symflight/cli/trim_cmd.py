"""``symflight trim DECK -c V=250 -c H=4000 [--set PATH=VALUE] [--json]``."""

from __future__ import annotations

import argparse

from ..eom.spec import Signal
from ..errors import format_condition
from ..records import trim_record
from ..trim import OperatingPoint
from .common import add_deck_arguments, add_output_arguments, load_and_trim, print_json


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("trim", help="find the equilibrium at a flight condition")
    add_deck_arguments(parser)
    add_output_arguments(parser)
    parser.set_defaults(func=run)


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
        f"IPOPT {op.status}, {op.iterations} iterations, {op.solve_time * 1000:.1f} ms)",
    ]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    op, overrides = load_and_trim(args)
    if args.json:
        print_json(trim_record(op, args.deck, overrides))
    else:
        print(trim_table(op, args.deck))
    return 0
