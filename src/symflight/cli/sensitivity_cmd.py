"""``symflight sensitivity DECK -c ... [--of short_period.zeta,...] [--wrt aero.Cm.q,...|all]
[--top N] [--json]``: exact derivatives of the trim and the modes w.r.t. deck numbers."""

from __future__ import annotations

import argparse
import math
import os

from symflight.cli.common import add_deck_arguments, add_output_arguments, load_and_trim, print_json
from symflight.errors import UsageError


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "sensitivity",
        help="exact sensitivities of the trim and the modes to deck numbers",
        description="Trim, linearize and label the modes, then give the exact derivatives of "
        "every mode's figures (wn, zeta, period, settling time, times to half/double) and of "
        "the trim's unknowns with respect to deck numbers: the implicit function theorem "
        "through the trim and the eigenvalue derivative w^H dA v / w^H v, from CasADi. A "
        "table ranked by the elasticity (p/y)·dy/dp, or with --json one object.",
    )
    add_deck_arguments(parser)
    parser.add_argument(
        "--of",
        metavar="NAMES",
        help="what to differentiate, e.g. short_period.zeta,phugoid.wn,trim.alpha "
        "(default: every mode figure and trim unknown)",
    )
    parser.add_argument(
        "--wrt", metavar="PATHS", default="all", help="deck paths, e.g. aero.Cm.q,mass.m or all"
    )
    parser.add_argument("--top", type=int, default=20, help="rows of the table (default 20)")
    add_output_arguments(parser)
    parser.set_defaults(func=run)


def _names(text: str | None, available: list[str], option: str) -> list[str] | None:
    from symflight.io.yamlio import suggest

    if text is None or text == "all":
        return None
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise UsageError(option, "expected one name or more, comma-separated (or all)")
    for name in names:
        if name not in available:
            raise UsageError(f"{option} {name}", f"unknown name; {suggest(name, available)}")
    return names


def run(args: argparse.Namespace) -> int:
    from symflight.analysis.linear import linearize
    from symflight.analysis.sensitivity import sensitivities

    if args.top < 1:
        raise UsageError(f"--top {args.top}", "expected a whole number >= 1")
    op, overrides = load_and_trim(args)
    lin = linearize(op)
    wrt = _names(args.wrt, list(op.model.param_names), "--wrt")
    sens = sensitivities(op, lin, wrt)
    available = [*sens.modes, *(f"trim.{k}" for k in sens.trim)]
    rows = sens.rows(_names(args.of, available, "--of"))
    if args.json:
        from symflight.analysis.modes import modes
        from symflight.io.records import linearization_record

        record = linearization_record(lin, modes(lin), args.deck, overrides)
        record["deck_resolved"] = os.path.abspath(args.deck)
        record["sensitivities"] = rows
        record["repeated"] = list(sens.repeated)
        print_json(record)
        return 0
    print(f"{op.model.deck.name}: exact sensitivities, ranked by |elasticity| (p/y)·dy/dp")
    print(f"  {'of':<30}{'wrt':<26}{'elasticity':>12}{'dy/dp':>14}  unit")
    for r in rows[: args.top]:
        e = r["elasticity"]
        shown = f"{e:>12.4g}" if math.isfinite(e) else f"{'-':>12}"
        print(f"  {r['of']:<30}{r['wrt']:<26}{shown}{r['value']:>14.5g}  {r['unit']}")
    if sens.repeated:
        print(f"  (repeated roots, no derivative of their own: {', '.join(sens.repeated)})")
    return 0
