"""``python -m symflight`` — the command line."""

from .cli import main

raise SystemExit(main())
