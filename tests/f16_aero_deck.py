"""The shipped F-16 deck (``aircraft/f16.yaml``, written by ``scripts/make_f16_deck.py``) with
its CG where a test puts it."""

from __future__ import annotations

import subprocess
import sys

from conftest import AIRCRAFT, ROOT

import symflight as sf

DECK = AIRCRAFT / "f16.yaml"


def f16_model(xcg: float = 0.35) -> sf.Model:
    """The 6-DOF model of the F-16 deck with ``mass.xcg`` (fraction of c)."""
    return sf.build_model(sf.load_deck(DECK, {"mass.xcg": xcg}), "six_dof")


def deck_is_current() -> subprocess.CompletedProcess:
    """``make_f16_deck.py --check``: the shipped deck is what the data file gives."""
    script = ROOT / "scripts" / "make_f16_deck.py"
    return subprocess.run(
        [sys.executable, str(script), "--check"], capture_output=True, text=True, cwd=ROOT
    )
