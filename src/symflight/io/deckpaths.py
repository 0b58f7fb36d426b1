"""Deck paths as values: the validator of one deck leaf and the SI unit it is in, read from
the deck schema itself (:class:`symflight.io.deck.DeckSpec`).

>>> deck_unit("mass.m"), deck_unit("geometry.S"), deck_unit("aero.Cm.q")
('kg', 'm^2', '-')
"""

from __future__ import annotations

import typing
from typing import Any

from symflight.io.deck import Controls, DeckSpec, HeldControl
from symflight.io.lawspec import law_leaf
from symflight.io.schema import Strict, model_of
from symflight.io.units import DIMENSIONS, UNITS, QuantityError, parse_quantity

__all__ = ["deck_leaf", "deck_unit"]


def deck_leaf(path: str) -> Any:
    """The validator of one deck leaf (value -> SI float), from the deck schema itself."""
    law = law_leaf(path)  # (a control law's number: in a list, blocks[k])
    if law is not None:
        return law
    model: Any = DeckSpec
    info = None
    keyed = False  # the part after a mapping field is its key (a table's name)
    for part in path.split("."):
        if keyed:
            keyed = False
            continue
        fields = {(f.alias or n): f for n, f in model.model_fields.items()}
        if part not in fields and model is Controls:  # a control the deck declares
            model = HeldControl
            continue
        info = fields[part]
        model = model_of(info.annotation)
        keyed = _is_mapping(info.annotation)
    assert info is not None
    for meta in _metadata(info):
        func = getattr(meta, "func", None)
        if func is not None:
            return func
    if isinstance(model, type) and issubclass(model, Strict):  # pragma: no cover
        raise ValueError(f"{path} is a section")
    return lambda v: parse_quantity(v, "dimensionless")


def _is_mapping(annotation: Any) -> bool:
    """``dict[str, X]`` (or ``dict[str, X] | None``)."""
    if typing.get_origin(annotation) is dict:
        return True
    return any(typing.get_origin(a) is dict for a in typing.get_args(annotation))


def _metadata(info: Any) -> list[Any]:
    found = list(info.metadata)

    def walk(annotation: Any) -> None:
        found.extend(getattr(annotation, "__metadata__", ()))
        for arg in typing.get_args(annotation):
            walk(arg)

    walk(info.annotation)
    return found


_PROBE = (
    "length",
    "mass",
    "angle",
    "speed",
    "angular_rate",
    "acceleration",
    "force",
    "area",
    "density",
    "inertia",
    "time",
)


def deck_unit(path: str) -> str:
    """The SI unit of a deck path's value (``kg`` for ``mass.m``; ``-`` if dimensionless)."""
    return _unit_of(deck_leaf(path))


def _unit_of(check: Any) -> str:
    """The SI unit a deck leaf is expressed in (probing its validator with SI units)."""
    for dimension in _PROBE:
        unit = DIMENSIONS[dimension][2]
        if unit not in UNITS:
            continue
        try:
            check(f"1 {unit}")
        except (ValueError, QuantityError):
            continue
        return unit
    return "-"
