"""Equations of motion: one pluggable piece per model kind.

Each module exposes ``STATES`` and ``CONTROLS`` (name, unit, description),
``CONDITION`` (the flight-condition names a trim takes), ``TRIM_UNKNOWNS``,
``equations(x, u, p, options)`` returning ``(xdot, outputs)`` as dicts of CasADi
expressions, ``trim_residual(x, u, p, xdot)`` (the scaled equilibrium
equations), ``MODE_FAMILIES`` (which states mark which mode) and, optionally,
``trim_guess(condition, p, options)`` (a starting point for the trim).
``longitudinal`` now; a 6-DOF body model plugs in beside it, fed by the same aero,
propulsion and atmosphere parts.
"""

from __future__ import annotations

from types import ModuleType

from . import longitudinal

__all__ = ["EOM", "get"]

EOM: dict[str, ModuleType] = {"longitudinal": longitudinal}


def get(name: str) -> ModuleType:
    """The equations-of-motion module called ``name``."""
    try:
        return EOM[name]
    except KeyError:
        raise ValueError(f"unknown model {name!r}; expected one of {sorted(EOM)}") from None
