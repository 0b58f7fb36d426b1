"""ruff over the whole tree (style is part of the test suite)."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest


def test_ruff_clean():
    ruff = shutil.which("ruff")
    if ruff is None:
        pytest.skip("ruff not installed (pip install -e '.[test]')")
    done = subprocess.run(
        [ruff, "check", "src", "tests", "scripts"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert sys.version_info >= (3, 11)
