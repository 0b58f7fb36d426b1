"""Flight conditions: one parser for the command line, the API, reports, studies and plots.

A model declares its condition vocabulary (:class:`~symflight.eom.spec.ConditionVar`:
name, kind of unit, default, whether it must be positive).  :func:`parse_value`
turns one value (a number in SI, or text with a unit such as ``"13000 ft"``) into
SI; :func:`resolve` checks a whole condition against the vocabulary of a trim (no
unknown names, every required one given, defaults filled in).  Both raise
:class:`ConditionError` with the bare message; each caller puts it behind its own
prefix (``-c H=abc: …``, ``study.yaml:4 grid.V[0]: …``).

Plain Python (no CasADi).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from .eom.spec import ConditionVar, ModelSpec, TrimSpec
from .units import QuantityError, parse_quantity
from .yamlio import suggest

__all__ = ["ConditionError", "parse_value", "resolve", "check_name"]


class ConditionError(ValueError):
    """A bad condition value; ``name`` is the condition it concerns, ``missing`` if absent."""

    def __init__(self, name: str, message: str, *, missing: bool = False) -> None:
        super().__init__(message)
        self.name = name
        self.message = message
        self.missing = missing


def _found(value: Any, var: ConditionVar, number: float) -> str:
    if isinstance(value, str):
        return repr(value)
    return f"{number:g} {var.unit}" if var.unit != "-" else f"{number:g}"


def parse_value(var: ConditionVar, value: Any) -> float:
    """One condition value in SI (``"13000 ft"`` -> 3962.4; a bare number is SI).

    Raises
    ------
    ConditionError
        Not a quantity of the right kind, not finite, or not positive where it must be.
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
    return number


def check_name(spec: ModelSpec, name: str, allowed: Sequence[str] | None = None) -> ConditionVar:
    """The declared condition ``name`` (among ``allowed``, default all of the model's)."""
    names = list(allowed) if allowed is not None else list(spec.condition_names)
    if name not in names:
        raise ConditionError(name, f"unknown condition {name!r}; {suggest(name, names)}")
    return spec.condition(name)


def resolve(
    spec: ModelSpec, values: Mapping[str, Any], trim: TrimSpec | None = None
) -> dict[str, float]:
    """A whole condition for a trim, in SI, in the trim's order, defaults filled in.

    Parameters
    ----------
    spec : ModelSpec
        The model whose vocabulary applies.
    values : mapping
        ``{name: value}``, values in SI or as text with units.
    trim : TrimSpec, optional
        The trim the condition is for (default: the model's first).

    Raises
    ------
    ConditionError
        An unknown name, a bad value, or a required value missing (``missing`` set).
    """
    trim = trim or spec.default_trim
    for name in values:
        check_name(spec, name, trim.given)
    out: dict[str, float] = {}
    for name in trim.given:
        var = spec.condition(name)
        if name in values:
            out[name] = parse_value(var, values[name])
        elif var.default is not None:
            out[name] = float(var.default)
        else:
            raise ConditionError(name, f"missing flight condition {name!r}", missing=True)
    return out
