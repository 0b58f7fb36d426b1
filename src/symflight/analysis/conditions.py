"""Flight conditions: one parser for the command line, the API, reports, studies and plots.

A model declares its condition vocabulary (:class:`~symflight.physics.eom.spec.ConditionVar`:
name, kind of unit, default, whether it must be positive, its valid range as
:class:`~symflight.physics.eom.spec.Bounds`).  :func:`parse_value` turns one value (a number
in SI, or text with a unit such as ``"13000 ft"``) into SI and checks it against the
range (|γ| < 90°; the altitude inside the atmosphere model, which depends on the
deck's ``atmosphere.altitude``, passed as ``options``); :func:`resolve` checks a
whole condition against the vocabulary of a trim (no unknown names, every required
one given, defaults filled in).  Both raise
:class:`ConditionError` with the bare message; each caller puts it behind its own
prefix (``-c H=abc: …``, ``study.yaml:4 grid.V[0]: …``).

Plain Python (no CasADi).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from symflight.io.units import QuantityError, parse_quantity
from symflight.io.yamlio import suggest
from symflight.physics.airspeed import SpeedError, true_airspeed
from symflight.physics.atmosphere import air_numeric
from symflight.physics.eom.spec import Bounds, ConditionVar, ModelSpec, TrimSpec

__all__ = [
    "ConditionError",
    "Options",
    "parse_value",
    "resolve",
    "check_name",
    "select_trim",
    "SPEED_ALIASES",
    "GLIDE_NOTE",
    "unknown_note",
]

#: speeds a condition may give instead of the true airspeed V (converted at the altitude)
SPEED_ALIASES = ("Mach", "EAS", "CAS")


class ConditionError(ValueError):
    """A bad condition value; ``name`` is the condition it concerns, ``missing`` if absent."""

    def __init__(self, name: str, message: str, *, missing: bool = False) -> None:
        super().__init__(message)
        self.name = name
        self.message = message
        self.missing = missing


#: the structural deck options a range may depend on: a mapping, or the (key, value)
#: pairs of :attr:`symflight.physics.model.Model.options`
Options = Mapping[str, Any] | Iterable[tuple[str, Any]] | None


def _found(value: Any, var: ConditionVar, number: float) -> str:
    if isinstance(value, str):
        return repr(value)
    return f"{number:g} {var.unit}" if var.unit != "-" else f"{number:g}"


def _shown(var: ConditionVar, number: float) -> str:
    """A value as people read it: angles in degrees, the rest in SI."""
    if var.unit == "rad":
        return f"{math.degrees(number):.4g} deg"
    return f"{number:g} {var.unit}" if var.unit != "-" else f"{number:g}"


def _found_in_range(value: Any, var: ConditionVar, number: float) -> str:
    """``'3.2' (183.3 deg)``: as given, and as read when that says more."""
    shown = _shown(var, number)
    if isinstance(value, str):
        try:
            bare = float(value) == number
        except ValueError:
            bare = False
        return repr(value) if bare and var.unit != "rad" else f"{value!r} ({shown})"
    if var.unit == "rad":
        return f"{number:g} rad ({shown})"
    return shown


def _expected(var: ConditionVar, bounds: Bounds) -> str:
    """``an altitude H from -5000 m to 84852 m (the 1976 standard atmosphere …)``."""
    if bounds.text:
        what = bounds.text
    else:
        lo = None if bounds.minimum is None else _shown(var, bounds.minimum)
        hi = None if bounds.maximum is None else _shown(var, bounds.maximum)
        if lo is not None and hi is not None:
            what = f"strictly between {lo} and {hi}" if bounds.exclusive else f"from {lo} to {hi}"
        elif lo is not None:
            what = f"{'>' if bounds.exclusive else '>='} {lo}"
        else:
            what = f"{'<' if bounds.exclusive else '<='} {hi}"
    article = "an" if var.label[:1].lower() in "aeiou" else "a"
    note = f" ({bounds.note})" if bounds.note else ""
    return f"{article} {var.label} {var.name} {what}{note}"


def parse_value(var: ConditionVar, value: Any, options: Options = None) -> float:
    """One condition value in SI (``"13000 ft"`` -> 3962.4; a bare number is SI).

    Parameters
    ----------
    var : ConditionVar
        The declaration of the value.
    value : float or str
        A number in SI, or text with a unit.
    options : mapping or pairs, optional
        The deck's structural options (``Model.options``: ``altitude`` geopotential or
        geometric) that its declared range may depend on; default the model's defaults.

    Raises
    ------
    ConditionError
        Not a quantity of the right kind, not finite, not positive where it must be, or
        outside its declared range (``expected a flight-path angle gamma with
        |gamma| < 90 deg, found '3.2' (183.3 deg)``).
    """
    try:
        number = parse_quantity(value, var.dimension)
    except QuantityError as exc:
        raise ConditionError(var.name, str(exc)) from None
    if not math.isfinite(number):
        raise ConditionError(var.name, f"expected a finite number, found {value!r}")
    if var.positive and number <= 0.0:
        found = _found(value, var, number)
        raise ConditionError(var.name, f"expected a positive {var.label} {var.name}, found {found}")
    bounds = var.bounds_for(dict(options or {}))
    if bounds is not None and not bounds.contains(number):
        found = _found_in_range(value, var, number)
        raise ConditionError(var.name, f"expected {_expected(var, bounds)}, found {found}")
    return number


#: why an engine-less deck's trims take no flight-path angle (they solve for it)
GLIDE_NOTE = "the deck has no propulsion: γ is solved for, the trims glide"


def unknown_note(name: str, options: Options = None) -> str:
    """Why a deck takes no condition ``name`` where that is the deck's (``" (the deck has
    no propulsion: …)"`` for an engine-less deck's ``gamma``), else ``""``."""
    if name == "gamma" and dict(options or {}).get("engine") == "none":
        return f" ({GLIDE_NOTE})"
    return ""


def check_name(
    spec: ModelSpec, name: str, allowed: Sequence[str] | None = None, options: Options = None
) -> ConditionVar:
    """The declared condition ``name`` (among ``allowed``, default all of the model's).

    ``options`` (``Model.options``) say why where that is the deck's: an engine-less
    deck's ``gamma`` (:data:`GLIDE_NOTE`)."""
    names = list(allowed) if allowed is not None else list(spec.condition_names)
    if name not in names:
        held = [n for n in spec.control_names if n in spec.condition_names]
        also = f" (the declared controls: {', '.join(spec.control_names)})" if held else ""
        also = unknown_note(name, options) or also
        raise ConditionError(name, f"unknown condition {name!r}; {suggest(name, names)}{also}")
    return spec.condition(name)


def _check_exclusive(spec: ModelSpec, names: Iterable[str]) -> None:
    given = list(names)
    for group in spec.exclusive:
        found = [n for n in given if n in group]
        if len(found) > 1:
            listed = ", ".join(group)
            raise ConditionError(
                found[1], f"expected at most one of {listed}, found {found[0]} and {found[1]}"
            )


def _trim_names(names: Iterable[str]) -> set[str]:
    """The given names as the trims see them (a Mach, EAS or CAS is a V)."""
    return {"V" if n in SPEED_ALIASES else n for n in names}


def select_trim(spec: ModelSpec, names: Iterable[str]) -> TrimSpec:
    """The trim of ``spec`` that a condition with these names asks for.

    Raises
    ------
    ConditionError
        Two names of one exclusive group (two speeds; ``phi`` and ``turn_rate``).
    """
    names = list(names)
    _check_exclusive(spec, names)
    return spec.trim_for(_trim_names(names))


def _true_airspeed(spec: ModelSpec, kind: str, value: Any, H: float, options: Options) -> float:
    """V (m/s) from a Mach number, EAS or CAS at altitude H (deck's atmosphere)."""
    number = parse_value(spec.condition(kind), value, options)
    atm = air_numeric(H, dict(options or {}))
    try:
        return true_airspeed(kind, number, atm.density, atm.pressure, atm.speed_of_sound)
    except SpeedError as exc:
        raise ConditionError(kind, str(exc)) from None


def _given(
    spec: ModelSpec, values: Mapping[str, Any], trim: TrimSpec, options: Options
) -> dict[str, Any]:
    """``values`` with a Mach, EAS or CAS replaced by the true airspeed ``V``."""
    aliases = [n for n in values if n in SPEED_ALIASES]
    if not aliases or "V" not in trim.given:
        return dict(values)
    out = {k: v for k, v in values.items() if k not in SPEED_ALIASES}
    var = spec.condition("H")
    H = parse_value(var, values["H"], options) if "H" in values else var.default
    if H is None:
        raise ConditionError("H", "missing flight condition 'H'", missing=True)
    out["V"] = _true_airspeed(spec, aliases[0], values[aliases[0]], H, options)
    return out


def resolve(
    spec: ModelSpec,
    values: Mapping[str, Any],
    trim: TrimSpec | None = None,
    options: Options = None,
) -> dict[str, float]:
    """A whole condition for a trim, in SI, in the trim's order, defaults filled in.

    Parameters
    ----------
    spec : ModelSpec
        The model whose vocabulary applies.
    values : mapping
        ``{name: value}``, values in SI or as text with units.
    trim : TrimSpec, optional
        The trim the condition is for (default: the one its names ask for,
        :func:`select_trim`).  A speed may be given as ``Mach``, ``EAS`` or ``CAS``
        instead of ``V`` (at most one of them): it is converted to the true airspeed at
        the condition's altitude.
    options : mapping or pairs, optional
        The deck's structural options (``Model.options``), for the ranges that depend
        on them (see :func:`parse_value`).

    Raises
    ------
    ConditionError
        An unknown name, a bad value, or a required value missing (``missing`` set).
    """
    _check_exclusive(spec, values)
    trim = trim or spec.trim_for(_trim_names(values))
    allowed = (*trim.given, *SPEED_ALIASES) if "V" in trim.given else trim.given
    allowed = [n for n in allowed if n in spec.condition_names]
    for name in values:
        check_name(spec, name, allowed, options)
    values = _given(spec, values, trim, options)
    out: dict[str, float] = {}
    for name in trim.given:
        var = spec.condition(name)
        if name in values:
            out[name] = parse_value(var, values[name], options)
        elif var.default is not None:
            out[name] = float(var.default)
        else:
            also = [a for a in SPEED_ALIASES if a in spec.condition_names] if name == "V" else []
            more = f" (or one of {', '.join(also)})" if also else ""
            raise ConditionError(name, f"missing flight condition {name!r}{more}", missing=True)
    return out
