"""``symflight trim DECK -c V=250 -c H=4000 [--set PATH=VALUE] [--json]``."""

from __future__ import annotations

import argparse
import math

from ..errors import format_condition
from ..records import trim_record
from ..trim import OperatingPoint
from .common import add_deck_arguments, add_output_arguments, fmt_value, load_and_trim, print_json


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("trim", help="find the equilibrium at a flight condition")
    add_deck_arguments(parser)
    add_output_arguments(parser)
    parser.set_defaults(func=run)


def trim_table(op: OperatingPoint, deck_path: str) -> str:
    """The human trim table (degrees, percent throttle)."""
    model = op.model
    lines = [
        f"{model.deck.name} ({deck_path}), {model.eom} model",
        f"trim at {format_condition(op.condition) or 'the given condition'}",
        "",
    ]
    for name, unit, value in zip(model.state_names, model.state_units, op.x, strict=True):
        text, shown = fmt_value(float(value), unit)
        lines.append(f"  {name:<10} {text:>14} {shown}")
    for name, unit, value in zip(model.control_names, model.control_units, op.u, strict=True):
        text, shown = fmt_value(float(value), unit)
        lines.append(f"  {name:<10} {text:>14} {shown}")
    out = op.outputs
    lines += [
        "",
        f"  {'theta':<10} {math.degrees(out['theta']):>14.4f} deg",
        f"  {'thrust':<10} {out['T'] / 1000:>14.4f} kN",
        f"  {'CL':<10} {out['CL']:>14.5f}",
        f"  {'CD':<10} {out['CD']:>14.5f}",
        f"  {'L/D':<10} {out['L_over_D']:>14.4f}",
        f"  {'qbar':<10} {out['qbar']:>14.2f} Pa",
        f"  {'Mach':<10} {out['Mach']:>14.4f}",
        f"  {'rho':<10} {out['rho']:>14.5f} kg/m^3",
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
