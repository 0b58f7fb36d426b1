"""``python -m symflight`` — the command line."""

from .cli import console

console()
