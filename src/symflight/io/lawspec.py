"""The deck's ``control_laws:`` and a control's ``actuator`` and ``delay`` (part of the schema
of :mod:`symflight.io.deckspec`).

A control law feeds one signal (a state of the model, or one of its outputs) through linear
blocks in series to a control, added to the pilot's part::

    control_laws:
      yaw_damper:
        from: r
        blocks: [{washout: 1.0 s}, {gain: 1.5 s}]
        to: rudder

Every number is a deck parameter: ``control_laws.yaw_damper.blocks[1].gain`` (a block's
mapping value: ``….blocks[0].lag.tau``).  A surface actuator
(``controls.<name>.actuator: {tau, rate}`` or ``{wn, zeta}``) and a transport delay
(``controls.<name>.delay``) stand between the total command and the surface.  What the
compiled model depends on (names, signals, block kinds, Padé orders) is
:func:`law_structure`; the numbers :func:`law_numbers`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from symflight.io.schema import Field, FieldError, Quantity, SchemaError, Strict, model_validator
from symflight.io.units import DIMENSIONS, QuantityError, parse_quantity

__all__ = [
    "Actuator",
    "Block",
    "Law",
    "ControlLaws",
    "GainTable",
    "Scheduled",
    "BLOCK_KINDS",
    "LAW_PATH",
    "law_numbers",
    "law_leaf",
    "path_parts",
    "law_structure",
    "actuator_structure",
]

_TIME = Quantity("time", positive=True)
_RATE = Quantity("angular_rate", positive=True)


def _gain(value: Any) -> float:
    """A gain: a number, or one with a time unit (a rate fed back to an angle: ``1.5 s``)."""
    for dimension in ("dimensionless", "time"):
        try:
            number = parse_quantity(value, dimension)
        except QuantityError:
            continue
        if number == number and abs(number) != float("inf"):
            return number
    raise ValueError(
        f"expected a gain (a number, or a time such as 1.5 s for a rate fed back to an "
        f"angle), found {value!r}"
    )


def _order(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 6:
        raise ValueError(f"expected a Padé order from 1 to 6, found {value!r}")
    return int(value)


class Lag(Strict):
    """``lag: {tau, k}``: k/(τs + 1)."""

    tau: _TIME
    k: Any = 1.0

    @model_validator(mode="after")
    def _k(self) -> Lag:
        object.__setattr__(self, "__dict__", {**self.__dict__, "k": _field_gain(self.k, "k")})
        return self


class LeadLag(Strict):
    """``lead_lag: {lead, lag}``: (τ₁s + 1)/(τ₂s + 1)."""

    lead: _TIME
    lag: _TIME


class SecondOrder(Strict):
    """``second_order: {wn, zeta}`` (and a surface actuator's): ω²/(s² + 2ζωs + ω²)."""

    wn: _RATE
    zeta: Quantity("dimensionless", positive=True)


class FirstOrder(Strict):
    """``actuator: {tau}`` inside a law: 1/(τs + 1) on that law's path."""

    tau: _TIME


def _field_gain(value: Any, key: str) -> Any:
    if key == "gain" and isinstance(value, Mapping):  # a scheduled gain: {table: …}
        try:
            return Scheduled.model_validate(value)
        except SchemaError as exc:
            loc, message = exc.errors[0]
            raise FieldError((key, *loc), message) from None
    try:
        return _gain(value)
    except ValueError as exc:
        raise FieldError((key,), str(exc)) from None


def _breakpoint(value: Any) -> float:
    """A breakpoint: a number (SI), or a quantity of any dimension (``200 kt``)."""
    for dimension in DIMENSIONS:
        try:
            number = parse_quantity(value, dimension)
        except QuantityError:
            continue
        if number == number and abs(number) != float("inf"):
            return number
    raise ValueError(f"expected a finite number, found {value!r}")


class GainTable(Strict):
    """``table: {over, breakpoints, data}``: a gain scheduled over a state or an output
    (``Mach``, ``qbar``, ``V``), linear between the breakpoints and held beyond them."""

    over: str
    breakpoints: list[Any]
    data: list[Any]

    @model_validator(mode="after")
    def _numbers(self) -> GainTable:
        points, data = [], []
        for i, v in enumerate(self.breakpoints):
            try:
                points.append(_breakpoint(v))
            except ValueError as exc:
                raise FieldError(("breakpoints", i), str(exc)) from None
        for i, v in enumerate(self.data):
            try:
                data.append(_gain(v))
            except ValueError as exc:
                raise FieldError(("data", i), str(exc)) from None
        if len(points) < 2 or any(b <= a for a, b in zip(points, points[1:], strict=False)):
            raise FieldError(
                ("breakpoints",), f"expected 2 or more increasing values, found {points}"
            )
        if len(data) != len(points):
            raise FieldError(
                ("data",), f"expected {len(points)} gains (one per breakpoint), found {len(data)}"
            )
        object.__setattr__(self, "__dict__", {**self.__dict__, "breakpoints": points, "data": data})
        return self


class Scheduled(Strict):
    """``gain: {table: …}``: a scheduled gain (:class:`GainTable`)."""

    table: GainTable


#: the block kinds, in the order their messages list them
BLOCK_KINDS = (
    "gain",
    "lag",
    "lead_lag",
    "washout",
    "integrator",
    "second_order",
    "actuator",
    "delay",
)

#: the kinds whose value is one number (the others a mapping)
_SCALAR = {"gain", "washout", "integrator", "delay"}


class Block(Strict):
    """One block of a law: a mapping of exactly one kind (:data:`BLOCK_KINDS`) to its value,
    and for a ``delay`` its Padé ``order`` (default 2)."""

    gain: Any = None
    lag: Lag | None = None
    lead_lag: LeadLag | None = None
    washout: _TIME | None = None
    integrator: Any = None
    second_order: SecondOrder | None = None
    actuator: FirstOrder | None = None
    delay: _TIME | None = None
    order: Any = None

    @classmethod
    def _validate(cls, tree: Any, loc: tuple, errors: list) -> Any:
        if isinstance(tree, Mapping):
            kinds = [k for k in tree if k != "order"]
            if len(kinds) != 1 or kinds[0] not in BLOCK_KINDS:
                found = ", ".join(map(repr, kinds)) or "none"
                errors.append(
                    (loc, f"expected one block kind of {', '.join(BLOCK_KINDS)}, found {found}")
                )
                return None
            if "order" in tree and kinds[0] != "delay":
                errors.append(((*loc, "order"), "expected order only beside a delay"))
                return None
        return super()._validate(tree, loc, errors)

    @model_validator(mode="after")
    def _numbers(self) -> Block:
        values = dict(self.__dict__)
        for key in ("gain", "integrator"):
            if values[key] is not None:
                values[key] = _field_gain(values[key], key)
        if values["delay"] is not None:
            try:
                values["order"] = _order(2 if values["order"] is None else values["order"])
            except ValueError as exc:
                raise FieldError(("order",), str(exc)) from None
        object.__setattr__(self, "__dict__", values)
        return self

    @property
    def kind(self) -> str:
        """The block's kind (``washout``)."""
        return next(k for k in BLOCK_KINDS if self.__dict__[k] is not None)

    def model_dump(self, *, by_alias: bool = False) -> dict[str, Any]:
        """The block as written: its kind (and a delay's order)."""
        kind = self.kind
        value = self.__dict__[kind]
        out = {kind: value.model_dump() if isinstance(value, Strict) else value}
        if kind == "delay":
            out["order"] = self.order
        return out


class Law(Strict):
    """One control law: ``from`` (a state or an output), ``blocks`` in series, ``to`` (a
    control)."""

    source: str = Field(alias="from")
    blocks: list[Block]
    to: str

    @model_validator(mode="after")
    def _some(self) -> Law:
        if not self.blocks:
            raise FieldError(("blocks",), "expected at least one block, found none")
        return self


_NAME = re.compile(r"[A-Za-z]\w*")


class ControlLaws(Strict):
    """``control_laws``: laws by name (letters, digits and _), each a :class:`Law`."""

    @classmethod
    def _validate(cls, tree: Any, loc: tuple, errors: list) -> Any:
        if isinstance(tree, cls) or not isinstance(tree, Mapping):
            return super()._validate(tree, loc, errors)
        laws: dict[str, Any] = {}
        for key, raw in tree.items():
            if not isinstance(key, str) or _NAME.fullmatch(key) is None:
                errors.append(
                    ((*loc, key), f"expected a law's name (letters, digits and _), found {key!r}")
                )
                continue
            laws[key] = Law._validate(raw, (*loc, key), errors)
        instance = super()._validate({}, loc, errors)
        if instance is not None:
            object.__setattr__(instance, "__dict__", laws)
        return instance

    @property
    def laws(self) -> dict[str, Law]:
        """The laws by name, in the deck's order."""
        return dict(self.__dict__)

    def model_dump(self, *, by_alias: bool = False) -> dict[str, Any]:
        return {k: v.model_dump(by_alias=True) for k, v in self.__dict__.items()}


class Actuator(Strict):
    """``controls.<name>.actuator``: first order ``{tau, rate}`` (the rate limit acts in
    simulation only: at an equilibrium the surface does not move) or second order
    ``{wn, zeta}``."""

    tau: _TIME | None = None
    rate: _RATE | None = None
    wn: _RATE | None = None
    zeta: Quantity("dimensionless", positive=True) | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> Actuator:
        first, second = self.tau is not None, self.wn is not None and self.zeta is not None
        if first == second or (self.wn is None) != (self.zeta is None):
            raise ValueError(
                "expected {tau} or {tau, rate} (first order) or {wn, zeta} (second order), "
                f"found {sorted(k for k, v in self.__dict__.items() if v is not None)}"
            )
        return self

    @property
    def order(self) -> int:
        return 1 if self.tau is not None else 2

    def model_dump(self, *, by_alias: bool = False) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if v is not None}


#: a law's number as a deck path: ``control_laws.<law>.blocks[k].<kind>[.<key>]``
LAW_PATH = re.compile(
    r"control_laws\.[A-Za-z]\w*\.blocks\[\d+\]\.(?:"
    r"gain\.table\.(?:breakpoints|data)\[\d+\]|gain|washout|integrator|delay|lag\.(?:tau|k)|lead_lag\.(?:lead|lag)"
    r"|second_order\.(?:wn|zeta)|actuator\.tau)"
)


def _check(annotation: Any) -> Any:
    return annotation.__metadata__[0].func


#: a law number's last key -> its validator (value -> SI float)
_LEAVES = {
    "gain": _gain,
    "integrator": _gain,
    "k": _gain,
    "washout": _check(_TIME),
    "delay": _check(_TIME),
    "tau": _check(_TIME),
    "lead": _check(_TIME),
    "lag": _check(_TIME),
    "wn": _check(_RATE),
    "zeta": _check(Quantity("dimensionless", positive=True)),
    "data": _gain,
    "breakpoints": _breakpoint,
}


def law_leaf(path: str) -> Any:
    """The validator (value -> SI float) of a law's number (a :data:`LAW_PATH`), or None
    for any other path."""
    if LAW_PATH.fullmatch(path) is None:
        return None
    return _LEAVES[path.rsplit(".", 1)[1].split("[")[0]]


_INDEXED = re.compile(r"(?P<key>\w+)\[(?P<k>\d+)\]")


def path_parts(path: str) -> tuple[str | int, ...]:
    """The keys and list indices of a dotted deck path (``control_laws.yd.blocks[1].gain`` ->
    ``('control_laws', 'yd', 'blocks', 1, 'gain')``)."""
    out: list[str | int] = []
    for part in path.split("."):
        indexed = _INDEXED.fullmatch(part)
        out += [indexed["key"], int(indexed["k"])] if indexed else [part]
    return tuple(out)


def law_numbers(laws: ControlLaws | None) -> dict[str, float]:
    """``{deck path: value}`` of every number of the laws (SI), in the deck's order."""
    out: dict[str, float] = {}
    for name, law in (laws.laws if laws is not None else {}).items():
        for i, block in enumerate(law.blocks):
            at = f"control_laws.{name}.blocks[{i}].{block.kind}"
            value = block.__dict__[block.kind]
            if isinstance(value, Scheduled):
                for key in ("breakpoints", "data"):
                    values = getattr(value.table, key)
                    out.update({f"{at}.table.{key}[{k}]": float(v) for k, v in enumerate(values)})
            elif isinstance(value, Strict):
                out.update({f"{at}.{k}": float(v) for k, v in value.__dict__.items()})
            else:
                out[at] = float(value)
    return out


def law_structure(laws: ControlLaws | None) -> tuple[tuple[Any, ...], ...]:
    """What the compiled model depends on: ``(name, from, to, ((kind, order), …))`` per law
    (order: a delay's Padé order; a scheduled gain's ``(over, number of breakpoints)``;
    else 0)."""
    out = []
    for name, law in (laws.laws if laws is not None else {}).items():
        kinds = tuple((b.kind, _order_of(b)) for b in law.blocks)
        out.append((name, law.source, law.to, kinds))
    return tuple(out)


def _order_of(block: Block) -> Any:
    if block.kind == "delay":
        return block.order
    if isinstance(block.gain, Scheduled):
        return (block.gain.table.over, len(block.gain.table.breakpoints))
    return 0


def actuator_structure(controls: Mapping[str, Any]) -> tuple[tuple[str, int, bool, int], ...]:
    """``(control, actuator order (0: none), rate limited, delay's Padé order (0: none))`` of
    every control with an actuator or a delay."""
    out = []
    for name, c in controls.items():
        act, delay = getattr(c, "actuator", None), getattr(c, "delay", None)
        if act is None and delay is None:
            continue
        order = 0 if act is None else act.order
        limited = act is not None and act.rate is not None
        out.append((name, order, limited, 0 if delay is None else 2))
    return tuple(out)
