"""Shared fixtures: the shipped decks and their trims."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

# compiled study Functions go to a cache of this test run (and its subprocesses), not ~/.cache
os.environ.setdefault("SYMFLIGHT_CACHE_DIR", tempfile.mkdtemp(prefix="symflight-test-cache-"))

ROOT = Path(__file__).resolve().parent.parent
AIRCRAFT = ROOT / "aircraft"

#: deck file -> conditions inside its envelope (SI)
CONDITIONS = {
    "a310.yaml": [{"V": 250.0, "H": 4000.0}, {"V": 200.0, "H": 0.0}, {"V": 230.0, "H": 9000.0}],
    "vant.yaml": [{"V": 33.0, "H": 30.0}, {"V": 28.0, "H": 500.0}, {"V": 30.0, "H": 0.0}],
    "mirage.yaml": [{"V": 200.0, "H": 3000.0}, {"V": 250.0, "H": 0.0}, {"V": 280.0, "H": 9000.0}],
}


@pytest.fixture(autouse=True)
def _in_repo_root(monkeypatch):
    """Tests run from the repository root (decks referenced as aircraft/x.yaml)."""
    monkeypatch.chdir(ROOT)
    yield


def deck_path(name: str) -> str:
    return os.path.join("aircraft", name)
