"""Controls a deck declares beyond its model's own: held in a trim, inputs of B (any model).

A deck may declare any control by name under ``controls:`` (a flap: ``min``, ``max``,
``value``).  The model's trims solve for the controls the model needs (throttle and
elevator; and aileron and rudder for the 6-DOF model); every other declared control is
*held*: :func:`with_controls` derives from any model's declaration the variant with one
more control per held one (so that it is a column of the linear model's B), one more
flight condition of the same name (``-c flap=20deg``; its default the deck's ``value``,
its range the deck's ``min`` … ``max``), and trims that take it as given.  Its kind
says how it is read and shown: an ``angle`` (rad, in degrees), a ``fraction`` (in %) or a
``number`` (as it is: ``h_b_mac=0.5``).  The
equations of motion pass every control to the aerodynamic terms by name.

The held values are condition values, not compiled structure: the compiled model is
keyed on the names and kinds only (:func:`structural`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from symflight.physics.eom.spec import (
    Bounds,
    ConditionVar,
    ModelSpec,
    Signal,
    TrimSpec,
    variant_of,
)

__all__ = ["with_controls", "structural", "Held"]

#: a held control as :attr:`symflight.io.deck.Deck.held_controls` gives it: ``(name, kind)``
#: or ``(name, kind, min, max, value)`` (SI)
Held = tuple[Any, ...]


def structural(held: tuple[Held, ...]) -> tuple[Held, ...]:
    """The names and kinds of held controls (what the compiled model depends on)."""
    return tuple((h[0], h[1]) for h in held)


class _HeldAero:
    """The aerodynamics with the held controls' values among the variables (a trim's
    estimate evaluates the coefficients at them)."""

    def __init__(self, aero: Any, values: Mapping[str, Any]) -> None:
        self._aero, self._values = aero, dict(values)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._aero, name)

    def coefficients(self, p: Any, variables: Mapping[str, Any], names: Any = None) -> Any:
        return self._aero.coefficients(p, {**self._values, **variables}, names)

    def derivatives(self, p: Any, variables: Mapping[str, Any], wanted: Any) -> Any:
        return self._aero.derivatives(p, {**self._values, **variables}, wanted)


def _trim(trim: TrimSpec, names: tuple[str, ...]) -> TrimSpec:
    def assemble(z: Any, c: Any, p: Any) -> tuple[dict, dict]:
        x, u = trim.assemble(z, c, p)
        return x, {**u, **{n: c[n] for n in names}}

    guess = None
    if trim.guess is not None:

        def guess(c: Any, p: Any, options: Any, aero: Any) -> dict:
            return trim.guess(c, p, options, _HeldAero(aero, {n: c[n] for n in names}))

    return dataclasses.replace(trim, given=(*trim.given, *names), assemble=assemble, guess=guess)


#: a held control's kind -> (SI unit, the unit people read it in, the dimension a condition
#: value is read in): an angle in deg, a fraction in %, a number as it is
_KINDS = {
    "angle": ("rad", "deg", "angle"),
    "fraction": ("-", "%", "fraction"),
    "number": ("-", "-", "dimensionless"),
}


def _signal(name: str, kind: str) -> Signal:
    unit, display, _ = _KINDS.get(kind, _KINDS["fraction"])
    return Signal(name, unit, f"{name} (held control)", name, name, display)


def _condition(entry: Held) -> ConditionVar:
    name, kind = entry[0], entry[1]
    bounds = Bounds(entry[2], entry[3]) if len(entry) >= 5 else None
    default = float(entry[4]) if len(entry) >= 5 else 0.0
    dimension = _KINDS.get(kind, _KINDS["fraction"])[2]
    return ConditionVar(name, dimension, "held control", default, bounds=bounds)


def with_controls(spec: ModelSpec, held: tuple[Held, ...]) -> ModelSpec:
    """``spec`` with the held controls: controls, conditions and trims (made once per
    model declaration and held controls: :func:`~symflight.physics.eom.spec.variant_of`)."""
    held = tuple(held)
    return variant_of(spec, ("controls", held), lambda: _variant(spec, held))


def _variant(spec: ModelSpec, held: tuple[Held, ...]) -> ModelSpec:
    names = tuple(h[0] for h in held)
    return dataclasses.replace(
        spec,
        controls=(*spec.controls, *(_signal(h[0], h[1]) for h in held)),
        conditions=(*spec.conditions, *(_condition(h) for h in held)),
        trims=tuple(_trim(t, names) for t in spec.trims),
        trim_table=(*spec.trim_table, *names) if spec.trim_table else (),
    )
