"""``python -m symflight`` — the command line."""

from symflight.cli import console

console()
