"""Building blocks for explicit, strict file schemas (decks and studies).

The schemas are pydantic models (unknown keys forbidden, values frozen); this
module supplies the field types that take units and the translation of pydantic's
errors into symflight's one-line messages with file, key path and line.
"""

from __future__ import annotations

import difflib
import math
import typing
from collections.abc import Mapping
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, PlainValidator, ValidationError

from .errors import DeckError, shown
from .units import DIMENSIONS, QuantityError, parse_quantity
from .yamlio import join_path, line_of, suggest

__all__ = [
    "Strict",
    "Quantity",
    "Choice",
    "validate_tree",
    "field_names",
    "leaf_paths",
    "model_of",
]


class Strict(BaseModel):
    """Base of every schema model: unknown keys are errors, results are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


def Quantity(dimension: str = "dimensionless", *, positive: bool = False) -> Any:  # noqa: N802
    """A float field that accepts a bare SI number or ``"<number> <unit>"``.

    NaN and infinities are refused; with ``positive`` so are values <= 0.
    """
    what = DIMENSIONS[dimension][0]

    def check(value: Any) -> float:
        number = parse_quantity(value, dimension)
        if not math.isfinite(number):
            raise ValueError(f"expected a finite number, found {shown(value)}")
        if positive and number <= 0.0:
            raise ValueError(f"expected a positive {what.split(' ', 1)[1]}, found {shown(value)}")
        return number

    return Annotated[float, PlainValidator(check)]


def Choice(*choices: str) -> Any:  # noqa: N802
    """A string field restricted to ``choices`` (message lists them)."""

    def check(value: Any) -> str:
        if isinstance(value, str) and value in choices:
            return value
        listed = ", ".join(repr(c) for c in choices)
        hint = ""
        if isinstance(value, str) and difflib.get_close_matches(value, choices, n=1, cutoff=0.6):
            hint = " (" + suggest(value, list(choices)) + ")"
        raise ValueError(f"expected one of {listed}, found {shown(value)}{hint}")

    return Annotated[str, PlainValidator(check)]


def model_of(annotation: Any) -> type[BaseModel] | None:
    """The schema model inside a field annotation (``X``, ``X | None`` ...), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = model_of(arg)
        if found is not None:
            return found
    return None


def field_names(model: type[BaseModel]) -> list[str]:
    """The key names of a schema model, as written in files (aliases applied)."""
    return [info.alias or name for name, info in model.model_fields.items()]


def _model_at(model: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    current: type[BaseModel] | None = model
    for part in loc:
        if current is None or isinstance(part, int):
            continue
        match = None
        for name, info in current.model_fields.items():
            if (info.alias or name) == part:
                match = info
        current = model_of(match.annotation) if match is not None else None
    return current


def leaf_paths(model: type[BaseModel], prefix: str = "") -> list[str]:
    """Every dotted path to a leaf value of a schema model."""
    out = []
    for name, info in model.model_fields.items():
        key = info.alias or name
        path = f"{prefix}.{key}" if prefix else key
        sub = model_of(info.annotation)
        if sub is None:
            out.append(path)
        else:
            out.extend(leaf_paths(sub, path))
    return out


def _message(error: Mapping[str, Any], model: type[BaseModel], loc: tuple[Any, ...]) -> str:
    kind = error["type"]
    found = error.get("input")
    if kind == "missing":
        return "missing required key"
    if kind == "extra_forbidden":
        parent = _model_at(model, loc[:-1])
        names = field_names(parent) if parent is not None else []
        return f"unknown key; {suggest(str(loc[-1]), names)}"
    if kind in {"model_type", "dict_type", "model_attributes_type"}:
        return f"expected a mapping of keys, found {_found(found)}"
    if kind in {"list_type", "tuple_type"}:
        return f"expected a list, found {_found(found)}"
    if kind == "value_error":
        ctx_error = error.get("ctx", {}).get("error")
        if isinstance(ctx_error, QuantityError | ValueError):
            return str(ctx_error)
    if kind in {"string_type"}:
        return f"expected a string, found {_found(found)}"
    if kind in {"int_type", "int_parsing", "int_from_float"}:
        return f"expected a whole number, found {_found(found)}"
    if kind in {"bool_type", "bool_parsing"}:
        return f"expected true or false, found {_found(found)}"
    msg = error.get("msg", kind)
    return f"{msg[0].lower()}{msg[1:]}, found {_found(found)}"


def _found(value: Any) -> str:
    if isinstance(value, bool):
        return str(value)
    return shown(value)


def validate_tree(
    model: type[BaseModel],
    tree: Mapping[str, Any],
    source: str,
    *,
    error: type[DeckError] = DeckError,
    overrides: Mapping[str, str] | None = None,
    prefix: tuple[str, ...] = (),
) -> Any:
    """Validate a loaded YAML tree against ``model``; raise the first error as one line.

    Parameters
    ----------
    model : pydantic model class
    tree : mapping
        As returned by :func:`symflight.yamlio.load_yaml` (keeps key lines).
    source : str
        The file name for messages.
    error : type
        :class:`DeckError` or a subclass.
    overrides : mapping, optional
        ``{dotted path: source}`` of values that came from elsewhere (``--set``);
        an error at such a path names that source instead of the file.
    prefix : tuple
        Key path of ``tree`` inside its file (for sub-documents).
    """
    try:
        return model.model_validate(tree)
    except ValidationError as exc:
        errors = sorted(
            exc.errors(),
            key=lambda e: (line_of(tree, tuple(e["loc"])) or 0, len(e["loc"])),
        )
        first = errors[0]
        loc = tuple(first["loc"])
        key = join_path(prefix + loc)
        message = _message(first, model, loc)
        for path, where in (overrides or {}).items():
            if key == path or key.startswith(path + ".") or path.startswith(key + "."):
                raise error(where, key, message) from None
        raise error(source, key, message, line_of(tree, loc)) from None
