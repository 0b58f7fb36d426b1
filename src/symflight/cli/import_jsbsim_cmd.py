"""``symflight import-jsbsim AIRCRAFT [--root DIR] --out DECK.yaml``."""

from __future__ import annotations

import argparse
import os
import shlex

from symflight.errors import DeckError, UsageError
from symflight.io.jsbsim import engines, fcs, mass
from symflight.io.jsbsim.importer import Parts, import_aircraft
from symflight.io.jsbsim.writer import deck_text

#: the importer's parts (``io/jsbsim``)
PARTS = Parts(mass=mass.mass_properties, engines=engines.engine_block, controls=fcs.control_map)


def default_root() -> str:
    """The data of the installed ``jsbsim`` package; a one-line error without it."""
    try:
        import jsbsim  # (optional: only to find its data)
    except ImportError:
        raise UsageError(
            "--root",
            "the jsbsim package is not installed: give the JSBSim root (the folder "
            "holding aircraft/, engine/, systems/) with --root DIR, or pip install jsbsim",
        ) from None
    return str(jsbsim.get_default_root_dir())


def run(args: argparse.Namespace) -> int:
    is_file = args.aircraft.endswith(".xml") or os.path.isfile(args.aircraft)
    root = args.root
    if root is None and not is_file:
        root = default_root()
    if root is not None and not os.path.isdir(os.path.join(root, "aircraft")) and not is_file:
        raise UsageError(
            "--root", f"expected a JSBSim root with an aircraft/ folder, found {root!r}"
        )
    words = [args.aircraft, *(["--root", args.root] if args.root else []), "--out", args.out]
    command = "symflight import-jsbsim " + " ".join(shlex.quote(w) for w in words)
    imported = import_aircraft(args.aircraft, root, PARTS, command)
    text = deck_text(imported.deck, imported.comments, imported.header)
    try:
        with open(args.out, "w", encoding="utf-8") as stream:
            stream.write(text)
    except OSError as exc:
        raise DeckError(
            args.out, "", f"cannot write file ({exc.__class__.__name__}: {exc})"
        ) from None
    if not args.quiet:
        for line in imported.summary:
            print(line)
        print(f"{imported.name}: wrote {args.out}")
    return 0
