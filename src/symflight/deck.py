"""Aircraft decks: one YAML file per aircraft, loaded safely and validated strictly.

Plain Python (no CasADi).  The schema below *is* the deck format; the README
documents it with the A310 as the example.  Every numeric value is converted to
SI units and radians here, once.  A deck holds no flight condition.
"""

from __future__ import annotations

import copy
import functools
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Annotated, Any

from pydantic import Field, PlainValidator, model_validator

from .errors import DeckError
from .schema import Choice, Quantity, Strict, leaf_paths, validate_tree
from .units import parse_quantity
from .yamlio import load_yaml, suggest

__all__ = ["Deck", "DeckSpec", "load_deck", "DECK_PATHS"]

Number = Quantity("dimensionless")
Derivative = Quantity("dimensionless")  # per radian; "0.087 /deg" is accepted too


# --------------------------------------------------------------------------- mass, geometry
class Mass(Strict):
    """``mass``: mass and inertia (body axes; Ixx, Izz, Ixz for the 6-DOF model)."""

    m: Quantity("mass", positive=True)
    Iyy: Quantity("inertia", positive=True)
    Ixx: Quantity("inertia", positive=True) | None = None
    Izz: Quantity("inertia", positive=True) | None = None
    Ixz: Quantity("inertia") | None = None


class Geometry(Strict):
    """``geometry``: reference area, mean aerodynamic chord, span."""

    S: Quantity("area", positive=True)
    c: Quantity("length", positive=True)
    b: Quantity("length", positive=True) | None = None


# --------------------------------------------------------------------------- aerodynamics
def _rate_speed(value: Any) -> float | str:
    if value == "airspeed":
        return "airspeed"
    try:
        speed = parse_quantity(value, "speed")
    except ValueError:
        raise ValueError(
            f"expected a speed (e.g. '250 m/s') or 'airspeed', found {value!r}"
        ) from None
    if not (math.isfinite(speed) and speed > 0.0):
        raise ValueError(f"expected a positive speed or 'airspeed', found {value!r}")
    return speed


def _rate_factor(value: Any) -> float:
    if isinstance(value, bool) or value not in (1, 2, "1", "2"):
        raise ValueError(f"expected 1 or 2, found {value!r}")
    return float(value)


class Rates(Strict):
    """``aero.rates``: how rates are made non-dimensional, q̂ = q·ℓ/(k·V*).

    ``length`` ℓ is ``c`` (default) or ``b``; ``factor`` k is 1 or 2; ``speed`` V* is a
    constant reference speed (the course decks: V_ref) or ``airspeed`` (the current V).
    """

    length: Choice("c", "b") = "c"
    factor: Annotated[float, PlainValidator(_rate_factor)] = 1.0
    speed: Annotated[float | str, PlainValidator(_rate_speed)]


class CL(Strict):
    """``aero.CL``: C_L = zero + alpha·α + elevator·δp + q·q̂ + alphadot·α̂̇."""

    zero: Number = 0.0
    alpha: Derivative
    elevator: Derivative = 0.0
    q: Derivative = 0.0
    alphadot: Derivative = 0.0


class CD(Strict):
    """``aero.CD``: the polar C_D = zero + k1·C_L + k2·C_L²."""

    zero: Number
    k1: Number = 0.0
    k2: Number = 0.0


class Cm(Strict):
    """``aero.Cm``: C_m = zero + alpha·α + elevator·δp + q·q̂ + alphadot·α̂̇."""

    zero: Number = 0.0
    alpha: Derivative
    elevator: Derivative
    q: Derivative
    alphadot: Derivative = 0.0


class Aero(Strict):
    """``aero``: coefficient derivatives by coefficient, then by variable."""

    rates: Rates
    CL: CL
    CD: CD
    Cm: Cm


# --------------------------------------------------------------------------- propulsion
class Propulsion(Strict):
    """``propulsion``: T = throttle·T_max·(ρ/rho_0)^n_rho·(V/V_0)^n_V, inclined alpha_F."""

    T_max: Quantity("force", positive=True)
    rho_0: Quantity("density", positive=True) = 1.225
    V_0: Quantity("speed", positive=True)
    n_V: Number
    n_rho: Number
    alpha_F: Quantity("angle") = 0.0
    x_F: Quantity("length") = 0.0
    z_F: Quantity("length") = 0.0


# --------------------------------------------------------------------------- limits
def _range(name: str, dimension: str, lo: float, hi: float, doc: str) -> type[Strict]:
    class Range(Strict):
        min: Quantity(dimension) = lo
        max: Quantity(dimension) = hi

        @model_validator(mode="after")
        def _ordered(self) -> Range:
            if not self.min < self.max:
                unit = " deg" if dimension == "angle" else ""
                scale = 180.0 / math.pi if dimension == "angle" else 1.0
                raise ValueError(
                    f"expected min < max, found min {self.min * scale:.6g}{unit}"
                    f" >= max {self.max * scale:.6g}{unit}"
                )
            return self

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


class Controls(Strict):
    """``controls``: control limits (throttle 0…1 and elevator ±20° by default)."""

    throttle: ThrottleRange = ThrottleRange()
    elevator: ElevatorRange = ElevatorRange()


class Limits(Strict):
    """``limits``: the range of angle of attack the trim may use (−10°…20° by default)."""

    alpha: AlphaRange = AlphaRange()


class Atmosphere(Strict):
    """``atmosphere``: the ISA 1976; altitude H taken as geopotential (default) or geometric."""

    altitude: Choice("geopotential", "geometric") = "geopotential"


class FlyingQualities(Strict):
    """``flying_qualities``: MIL-F-8785C airplane class and flight-phase category defaults."""

    airplane_class: Choice("I", "II-L", "II-C", "III", "IV") = Field("I", alias="class")
    category: Choice("A", "B", "C") = "B"


def _model_name(value: Any) -> str:
    """A registered model plug-in (:func:`symflight.eom.register`)."""
    from .eom import names

    return Choice(*names()).__metadata__[0].func(value)


class DeckSpec(Strict):
    """The whole deck, top level."""

    name: str
    description: str = ""
    model: Annotated[str, PlainValidator(_model_name)] = "longitudinal"
    mass: Mass
    geometry: Geometry
    aero: Aero
    propulsion: Propulsion
    controls: Controls = Controls()
    limits: Limits = Limits()
    atmosphere: Atmosphere = Atmosphere()
    flying_qualities: FlyingQualities = FlyingQualities()


#: every valid dotted key path of a deck
DECK_PATHS: tuple[str, ...] = tuple(leaf_paths(DeckSpec))


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in tree.items():
        path = f"{prefix}.{key}" if prefix else key
        if isinstance(value, Mapping):
            out.update(_flatten(value, path))
        else:
            out[path] = value
    return out


@dataclass(frozen=True)
class Deck:
    """A validated aircraft deck (values in SI units and radians).

    Attributes
    ----------
    source : str
        The file path as given by the user.
    spec : DeckSpec
        The validated, immutable content.
    overrides : dict
        ``{path: value as given}`` applied on top of the file (``--set``).
    """

    source: str
    spec: DeckSpec
    overrides: dict[str, Any] = field(default_factory=dict)
    _tree: Any = field(default=None, repr=False, compare=False)

    @property
    def name(self) -> str:
        """The aircraft's name (``name`` key)."""
        return self.spec.name

    @property
    def tree(self) -> Any:
        """The YAML tree it was validated from (with key lines), or None."""
        return self._tree

    @functools.cached_property
    def values(self) -> dict[str, Any]:
        """Every leaf as ``{dotted path: value}`` (floats in SI; None where absent)."""
        return _flatten(self.spec.model_dump(by_alias=True))

    @functools.cached_property
    def numbers(self) -> dict[str, float]:
        """The numeric leaves ``{dotted path: float}`` that are set."""
        return {
            k: float(v)
            for k, v in self.values.items()
            if isinstance(v, float | int) and not isinstance(v, bool)
        }

    def __getitem__(self, path: str) -> Any:
        values = self.values
        if path not in values:
            raise KeyError(path)
        return values[path]

    def with_overrides(self, overrides: Mapping[str, Any], source: str = "--set") -> Deck:
        """A new deck with ``{dotted path: value}`` replaced (values may carry units).

        Raises
        ------
        DeckError
            ``--set aero.Cm.alfa: unknown key; did you mean 'alpha'?`` and the like.
        """
        if not overrides:
            return self
        tree = (
            copy.deepcopy(self._tree)
            if self._tree is not None
            else self.spec.model_dump(by_alias=True)
        )
        merged = dict(self.overrides)
        for path, value in overrides.items():
            _check_path(path, source)
            node = tree
            parts = path.split(".")
            for part in parts[:-1]:
                child = node.get(part)
                if not isinstance(child, dict):
                    child = {}
                    node[part] = child
                node = child
            node[parts[-1]] = value
            merged[path] = value
        where = {p: source for p in overrides}
        spec = validate_tree(DeckSpec, tree, self.source, overrides=where)
        return Deck(self.source, spec, merged, tree)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: name, source, overrides, values (SI)."""
        return {
            "name": self.name,
            "source": self.source,
            "set": dict(self.overrides),
            "values": self.values,
        }


def _check_path(path: str, source: str) -> None:
    """Refuse an override path that is not a deck value, suggesting the closest key."""
    if path in DECK_PATHS:
        return
    parts = path.split(".")
    for depth, part in enumerate(parts):
        prefix = parts[:depth]
        children = sorted(
            {
                p.split(".")[depth]
                for p in DECK_PATHS
                if p.split(".")[:depth] == prefix and len(p.split(".")) > depth
            }
        )
        if part not in children:
            raise DeckError(source, path, f"unknown key; {suggest(part, children)}")
        here = ".".join(parts[: depth + 1])
        if here in DECK_PATHS and depth + 1 < len(parts):
            raise DeckError(
                source, path, f"expected a path to a value, found a key below the value {here!r}"
            )
    raise DeckError(source, path, "expected a path to a value, found a section")


def load_deck(
    path: str | os.PathLike[str], overrides: Mapping[str, Any] | Iterable[tuple[str, Any]] = ()
) -> Deck:
    """Load and validate an aircraft deck.

    Parameters
    ----------
    path : path-like
        The YAML file (its name appears in messages as given).
    overrides : mapping or iterable of (path, value), optional
        Values to replace, e.g. ``{"aero.Cm.alphadot": 0, "mass.m": "130 t"}``.

    Returns
    -------
    Deck

    Raises
    ------
    DeckError
        A one-line message with file, line, key path, what was expected and found.

    Examples
    --------
    >>> deck = load_deck("aircraft/a310.yaml", {"aero.Cm.alphadot": 0})
    >>> deck["mass.m"]
    120000.0
    """
    source = os.fspath(path)
    tree = load_yaml(source)
    spec = validate_tree(DeckSpec, tree, source)
    deck = Deck(source, spec, {}, tree)
    overrides = dict(overrides)
    return deck.with_overrides(overrides) if overrides else deck
