"""(Re)write the shipped imported decks ``aircraft/jsbsim/<name>.yaml`` from JSBSim's data.

The eight acceptance aircraft of the importer (:data:`AIRCRAFT`) are imported through the
importer's API (``symflight.io.jsbsim.importer.import_aircraft`` with the command's parts,
written by ``symflight.io.jsbsim.writer.deck_text``), from the data of the installed
``jsbsim`` package (or ``--root DIR``).  Each deck's header records the command
``symflight import-jsbsim <name> --out aircraft/jsbsim/<name>.yaml``, and the source as a
path inside the JSBSim root (``aircraft/737/737.xml``): no temporary or machine paths, no
dates, so the files are the same on every machine and are what that command, run from
the repository root, writes byte for byte (``tests/test_jsbsim_decks.py`` checks both).

The decks were made from JSBSim 1.3.3's data (:data:`JSBSIM_VERSION`); another version's
data may differ, so another installed version is refused unless ``--any-version``.

Usage::

    python scripts/import_jsbsim_decks.py            # rewrite aircraft/jsbsim/*.yaml
    python scripts/import_jsbsim_decks.py --check    # exit 1 if a shipped deck is stale
    python scripts/import_jsbsim_decks.py 737 f16    # only these

After a rewrite that changes the numbers, the golden files of the imported decks
(``tests/golden/*_jsbsim_*.json``) are regenerated on purpose with
``tests/golden/regenerate.py`` (read its docstring first).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from symflight.cli.import_jsbsim_cmd import PARTS
from symflight.errors import DeckError
from symflight.io.jsbsim.importer import import_aircraft
from symflight.io.jsbsim.writer import deck_text

ROOT = Path(__file__).resolve().parent.parent
#: where the shipped decks live, relative to the repository root
FOLDER = "aircraft/jsbsim"
#: the acceptance aircraft of issue 19: airliners (FL300 M0.78) and fighters (10 000 ft 400 KCAS)
AIRCRAFT = ("737", "A320", "B747", "MD11", "787-8", "global5000", "f16", "F4N")
#: the jsbsim package whose data the shipped decks were made from
JSBSIM_VERSION = "1.3.3"


def command(name: str) -> str:
    """The command recorded in the deck's header (run from the repository root)."""
    return f"symflight import-jsbsim {name} --out {FOLDER}/{name}.yaml"


def deck_for(name: str, root: str) -> str:
    """The text of the imported deck of JSBSim aircraft ``name`` from the root ``root``.

    Parameters
    ----------
    name : str
        The aircraft's folder name under ``<root>/aircraft``.
    root : str
        The JSBSim root (``aircraft/``, ``engine/``, ``systems/``).

    Returns
    -------
    str
        The deck, as ``symflight import-jsbsim`` writes it.
    """
    imported = import_aircraft(name, root, PARTS, command(name))
    return deck_text(imported.deck, imported.comments, imported.header)


def _jsbsim_root(any_version: bool) -> str:
    try:
        import jsbsim
    except ImportError:
        raise SystemExit("jsbsim is not installed: pip install jsbsim, or --root DIR") from None
    if jsbsim.__version__ != JSBSIM_VERSION and not any_version:
        raise SystemExit(
            f"jsbsim {jsbsim.__version__} is installed; the shipped decks are made from "
            f"{JSBSIM_VERSION}'s data (pip install jsbsim=={JSBSIM_VERSION}, or --any-version)"
        )
    return str(jsbsim.get_default_root_dir())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("aircraft", nargs="*", default=list(AIRCRAFT), help="default: all eight")
    parser.add_argument("--root", help="JSBSim root (default: the installed jsbsim's data)")
    parser.add_argument("--out", type=Path, default=ROOT / FOLDER, help=f"default: {FOLDER}")
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    parser.add_argument(
        "--any-version", action="store_true", help=f"accept a jsbsim other than {JSBSIM_VERSION}"
    )
    args = parser.parse_args(argv)
    root = args.root or _jsbsim_root(args.any_version)
    stale = []
    for name in args.aircraft:
        try:
            text = deck_for(name, root)
        except DeckError as exc:
            print(f"{name}: {exc}", file=sys.stderr)
            return 2
        path = args.out / f"{name}.yaml"
        old = path.read_text(encoding="utf-8") if path.is_file() else None
        if args.check:
            print(f"{name}: {'up to date' if old == text else 'STALE'} ({path.name})")
        elif old != text:
            args.out.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            print(f"{name}: wrote {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")
        else:
            print(f"{name}: unchanged")
        stale += [name] if old != text else []
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
