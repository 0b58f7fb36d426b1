"""The deck's ``controls:`` and the ranges of ``limits:`` (part of the schema of
:mod:`symflight.io.deckspec`): the primary controls' limits and any other control a deck
declares by name (:class:`HeldControl`), held at its value in a trim."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from symflight.io.lawspec import Actuator
from symflight.io.plausibility import order_message
from symflight.io.schema import Choice, FieldError, Quantity, Strict, model_validator
from symflight.io.units import QuantityError, parse_quantity
from symflight.io.yamlio import suggest
from symflight.physics.eom import get as eom_get
from symflight.physics.eom import names as eom_names
from symflight.physics.variables import CL_SQUARED, PRIMARY_CONTROLS, TABLE_VARIABLES

__all__ = [
    "HeldControl",
    "HeldFraction",
    "HeldNumber",
    "KIND_DIMENSIONS",
    "Controls",
    "ThrottleRange",
    "ElevatorRange",
    "AlphaRange",
    "AileronRange",
    "RudderRange",
    "BetaRange",
]


# --------------------------------------------------------------------------- limits
def _range(name: str, dimension: str, lo: float, hi: float, doc: str) -> type[Strict]:
    class Range(Strict):
        min: Quantity(dimension) = lo
        max: Quantity(dimension) = hi
        actuator: Actuator | None = None  # (a surface actuator: symflight.io.lawspec)
        delay: Quantity("time", positive=True) | None = None

        @model_validator(mode="after")
        def _ordered(self) -> Range:
            if not self.min < self.max:  # also a RELATION, for the values of a study
                raise ValueError(order_message(self.min, self.max, dimension))
            return self

        def model_dump(self, *, by_alias: bool = False) -> dict:
            """The limits, and the actuator and delay where declared (as in files)."""
            out = super().model_dump(by_alias=by_alias)
            return {k: v for k, v in out.items() if v is not None or k in ("min", "max")}

    Range.__doc__ = doc
    Range.__name__ = Range.__qualname__ = name  # the module attribute, so that decks pickle
    return Range


ThrottleRange = _range("ThrottleRange", "fraction", 0.0, 1.0, "throttle limits (fraction, 0...1)")
ElevatorRange = _range(
    "ElevatorRange", "angle", -math.radians(20), math.radians(20), "elevator limits (rad)"
)
AlphaRange = _range(
    "AlphaRange", "angle", -math.radians(10), math.radians(20), "alpha trim range (rad)"
)
AileronRange = _range(
    "AileronRange", "angle", -math.radians(20), math.radians(20), "aileron limits (rad)"
)
RudderRange = _range(
    "RudderRange", "angle", -math.radians(25), math.radians(25), "rudder limits (rad)"
)
BetaRange = _range(
    "BetaRange", "angle", -math.radians(30), math.radians(30), "sideslip trim range (rad)"
)


#: a declared control's ``kind`` -> the dimension its values are read in
#: (:data:`symflight.io.units.DIMENSIONS`)
KIND_DIMENSIONS = {"angle": "angle", "fraction": "fraction", "number": "dimensionless"}

_KIND = Choice(*KIND_DIMENSIONS)


class HeldControl(Strict):
    """A control a deck declares beyond the primary ones (a flap …): its range and the
    value a trim holds it at (a flight condition of its own name overrides it).

    ``kind``: ``angle`` (rad; the default where a value is written with an angle unit),
    ``fraction`` (shown in %; the default where every value is a bare number or a
    percentage) or ``number`` (a plain number, shown as one: a ground-effect height
    ratio; only where the deck says ``kind: number``).
    """

    min: Quantity("angle")
    max: Quantity("angle")
    value: Quantity("angle") = 0.0
    kind: _KIND = "angle"

    @model_validator(mode="after")
    def _ordered(self) -> HeldControl:
        dimension = KIND_DIMENSIONS[self.kind]
        if not self.min < self.max:
            raise ValueError(order_message(self.min, self.max, dimension))
        if not self.min <= self.value <= self.max:
            shown = (
                (lambda v: f"{math.degrees(v):g} deg") if self.kind == "angle" else "{:g}".format
            )
            raise FieldError(
                ("value",),
                f"expected a value from min {shown(self.min)} to max {shown(self.max)}, "
                f"found {shown(self.value)}",
            )
        return self


class HeldFraction(HeldControl):
    """A declared control whose range is a fraction (``{min: 0, max: 1}``, ``50 %``)."""

    min: Quantity("fraction")
    max: Quantity("fraction")
    value: Quantity("fraction") = 0.0
    kind: _KIND = "fraction"


class HeldNumber(HeldControl):
    """A declared control of ``kind: number``: a plain number (``{min: 0, max: 100, value:
    10, kind: number}``), read, written and shown as one (not in %)."""

    min: Quantity("dimensionless")
    max: Quantity("dimensionless")
    value: Quantity("dimensionless") = 0.0
    kind: _KIND = "number"


#: a declared control's class by its ``kind`` (an unknown kind: HeldControl's, which names
#: the kinds)
_HELD = {"fraction": HeldFraction, "number": HeldNumber}


def _control_kind(raw: Mapping[str, Any]) -> str:
    """``fraction`` if every number of a declared control reads as one, else ``angle``."""
    for key in ("min", "max", "value"):
        if key in raw:
            try:
                parse_quantity(raw[key], "fraction")
            except (QuantityError, TypeError):
                return "angle"
    return "fraction"


def _taken_names() -> dict[str, str]:
    """The names a declared control may not take, with what each already is: the
    variables of the aerodynamics, and the states, flight conditions and outputs of every
    registered model."""
    taken = dict.fromkeys((*TABLE_VARIABLES, CL_SQUARED), "a variable of the aerodynamics")
    for model in eom_names():
        spec = eom_get(model)
        for what, signals in (("an output", spec.outputs), ("a flight condition", spec.conditions)):
            taken.update(dict.fromkeys((s.name for s in signals), what))
        taken.update(dict.fromkeys((s.name for s in spec.states), "a state"))
    return taken


def _control_name_error(key: Any) -> str | None:
    """Why ``key`` cannot name a declared control (None if it can)."""
    if not isinstance(key, str) or not key.isidentifier() or key.startswith("_"):
        return (
            "expected a control's name (letters, digits and _, starting with a letter), "
            f"found {key!r}"
        )
    close = suggest(key, list(PRIMARY_CONTROLS))
    if "did you mean" in close:
        return f"unknown key; {close}"
    what = _taken_names().get(key)
    if what is not None:
        return f"expected a control's name, found {key!r}, which the models use ({what})"
    return None


class Controls(Strict):
    """``controls``: control limits (by default throttle 0…1, elevator and aileron ±20°,
    rudder ±25°), and any other control by name (:class:`HeldControl`: ``min``, ``max``,
    ``value``, ``kind``), held at its value in a trim and an input of the linear model's B.
    Its kind is ``angle`` where a number is written with an angle unit, else ``fraction``,
    unless the deck says (``kind: number`` only so: :class:`HeldNumber`)."""

    throttle: ThrottleRange = ThrottleRange()
    elevator: ElevatorRange = ElevatorRange()
    aileron: AileronRange = AileronRange()
    rudder: RudderRange = RudderRange()

    @classmethod
    def _validate(cls, tree: Any, loc: tuple, errors: list) -> Any:
        if isinstance(tree, cls) or not isinstance(tree, Mapping):
            return super()._validate(tree, loc, errors)
        primary = {k: v for k, v in tree.items() if k in PRIMARY_CONTROLS}
        held: dict[str, Any] = {}
        for key, raw in tree.items():
            if key in PRIMARY_CONTROLS:
                continue
            why = _control_name_error(key)
            if why is not None:
                errors.append(((*loc, key), why))
                continue
            if isinstance(raw, Mapping) and "kind" not in raw:
                raw = {**raw, "kind": _control_kind(raw)}
            kind = raw.get("kind") if isinstance(raw, Mapping) else None
            model = _HELD.get(kind, HeldControl) if isinstance(kind, str) else HeldControl
            held[key] = model._validate(raw, (*loc, key), errors)
        instance = super()._validate(primary, loc, errors)
        if instance is not None:
            object.__setattr__(instance, "__dict__", {**instance.__dict__, **held})
        return instance

    @property
    def held(self) -> dict[str, HeldControl]:
        """The declared controls beyond the primary ones, by name."""
        return {k: v for k, v in self.__dict__.items() if k not in PRIMARY_CONTROLS}

    def model_dump(self, *, by_alias: bool = False) -> dict[str, Any]:
        """The primary controls' limits, then the declared ones (as in files)."""
        return {k: v.model_dump(by_alias=by_alias) for k, v in self.__dict__.items()}
