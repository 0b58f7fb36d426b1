"""``symflight trim DECK -c V=250 -c H=4000 [--set PATH=VALUE] [--json]``."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING

from symflight.cli.common import load_and_trim, print_json
from symflight.errors import format_condition
from symflight.io.records import trim_record

if TYPE_CHECKING:
    from symflight.analysis.trim import OperatingPoint
    from symflight.physics.eom.spec import Signal


_SOLVER = {"newton": "Newton", "ipopt": "IPOPT"}


def _line(signal: Signal, value: float, width: int = 10) -> str:
    shown, unit = signal.shown(value), signal.shown_unit
    digits = {"deg": ".4f", "deg/s": ".4f", "%": ".3f", "kN": ".4f"}.get(unit, ".6g")
    name = f"{signal.name:<{width}}"
    return f"  {name} {shown:>14{digits}} {'' if unit == '-' else unit}".rstrip()


def trim_table(op: OperatingPoint, deck_path: str) -> str:
    """The human trim table (in the units the model declares people read: deg, %)."""
    model, spec = op.model, op.model.spec
    lines = [
        f"{model.deck.name} ({deck_path}), {model.eom} model",
        f"trim at {format_condition(op.condition, spec.units()) or 'the given condition'}",
        "",
    ]
    out = op.outputs
    shown = [n for n in spec.trim_table if n in out]
    # (the names' column as wide as the longest: a deck's held controls may be long)
    width = max(10, *(len(s.name) for s in (*spec.states, *spec.controls)), *map(len, shown))
    lines += [_line(s, float(v), width) for s, v in zip(spec.states, op.x, strict=True)]
    lines += [_line(s, float(v), width) for s, v in zip(spec.controls, op.u, strict=True)]
    lines += ["", *(_line(spec.signal(n), out[n], width) for n in shown)]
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
        record = trim_record(op, args.deck, overrides)
        record.setdefault("deck_resolved", os.path.abspath(args.deck))
        print_json(record)
    else:
        print(trim_table(op, args.deck))
    return 0
