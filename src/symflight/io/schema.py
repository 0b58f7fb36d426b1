"""Building blocks for explicit, strict file schemas (decks and studies).

A schema is a class deriving from :class:`Strict` whose annotated attributes are its
keys (unknown keys forbidden, values frozen).  This module validates a loaded YAML
tree against it and turns the first error into symflight's one-line message with file,
key path and line; it also supplies the field types that take units.

It is a small declarative validator of its own (some 20 times cheaper to import and
build than the pydantic models it replaced; ``scripts/bench_schema.py`` measures both
and msgspec): a field's annotation is compiled once, when its class is defined, into a
check function; validation walks the tree, collecting every error with its key path, so
that the one reported is the first in the file.  What a type accepts is what pydantic's
lax mode accepted (``int`` takes ``5``, ``5.0``, ``"5"``; ``str`` takes text only), but
booleans are not numbers (``int`` refuses ``true``, as a :func:`Quantity` does).
"""

from __future__ import annotations

import functools
import math
import re
import sys
import typing
from collections.abc import Callable, Mapping
from typing import Annotated, Any

from symflight.errors import DeckError, shown
from symflight.io.units import DIMENSIONS, QuantityError, parse_quantity
from symflight.io.yamlio import join_path, line_of, suggest

__all__ = [
    "Strict",
    "Field",
    "FieldError",
    "PlainValidator",
    "model_validator",
    "Quantity",
    "Choice",
    "validate_tree",
    "field_names",
    "leaf_paths",
    "model_of",
]

_REQUIRED: Any = object()


class FieldError(ValueError):
    """A model validator's error about one of its keys: ``at`` is the key path below it."""

    def __init__(self, at: tuple, message: str) -> None:
        super().__init__(message)
        self.at = tuple(at)


class PlainValidator:
    """Field metadata: ``func(value)`` validates and converts (raises ValueError)."""

    __slots__ = ("func",)

    def __init__(self, func: Callable[[Any], Any]) -> None:
        self.func = func


class FieldInfo:
    """One key of a schema: name, alias (as written in files), annotation, default."""

    __slots__ = ("name", "alias", "annotation", "metadata", "default", "check")

    def __init__(self, default: Any = _REQUIRED, *, alias: str | None = None) -> None:
        self.name = ""
        self.alias = alias
        self.annotation: Any = Any
        self.metadata: list[Any] = []
        self.default = default
        self.check: Callable[[Any, tuple, list], Any] | None = None

    @property
    def required(self) -> bool:
        return self.default is _REQUIRED

    def value_default(self) -> Any:
        default = self.default
        return default.copy() if isinstance(default, dict | list) else default


def Field(default: Any = _REQUIRED, *, alias: str | None = None) -> Any:  # noqa: N802
    """A field's default and alias (``Field("I", alias="class")``)."""
    return FieldInfo(default, alias=alias)


def model_validator(*, mode: str = "after") -> Callable[[Callable], Callable]:
    """Mark a method that checks the whole validated instance (raises ValueError)."""
    assert mode == "after"

    def mark(func: Callable) -> Callable:
        func.__schema_after__ = True  # type: ignore[attr-defined]
        return func

    return mark


# --------------------------------------------------------------------------- type checks
def _fail(errors: list, loc: tuple, message: str) -> Any:
    errors.append((loc, message))
    return None


def _check_any(value: Any, loc: tuple, errors: list) -> Any:
    return value


def _check_str(value: Any, loc: tuple, errors: list) -> Any:
    if isinstance(value, str):
        return value
    return _fail(errors, loc, f"expected a string, found {_found(value)}")


def _check_int(value: Any, loc: tuple, errors: list) -> Any:
    if isinstance(value, bool):  # (true is no number: as a Quantity refuses it)
        return _fail(errors, loc, f"expected a whole number, found {shown(value)}")
    if isinstance(value, int):
        return int(value)
    if isinstance(value, str):  # digits, then at most a ".000" (as pydantic took them)
        match = _INT_TEXT.fullmatch(value.strip())
        if match and match.group(0).isascii():
            return int(match.group(1))
    elif isinstance(value, float):
        if not math.isfinite(value):
            return _fail(errors, loc, f"input should be a finite number, found {_found(value)}")
        if abs(value) >= 2.0**63:
            return _fail(
                errors,
                loc,
                "unable to parse input string as an integer, exceeded maximum size, "
                f"found {_found(value)}",
            )
        if value.is_integer():
            return int(value)
    return _fail(errors, loc, f"expected a whole number, found {_found(value)}")


_INT_TEXT = re.compile(r"([+-]?\d+(?:_\d+)*)(?:\.0+)?")


def _check_bool(value: Any, loc: tuple, errors: list) -> Any:
    if isinstance(value, bool):
        return value
    return _fail(errors, loc, f"expected true or false, found {_found(value)}")


def _plain(func: Callable[[Any], Any]) -> Callable:
    def check(value: Any, loc: tuple, errors: list) -> Any:
        try:
            return func(value)
        except (QuantityError, ValueError) as exc:
            return _fail(errors, loc, str(exc))

    return check


def _optional(inner: Callable) -> Callable:
    def check(value: Any, loc: tuple, errors: list) -> Any:
        return None if value is None else inner(value, loc, errors)

    return check


def _list_of(inner: Callable) -> Callable:
    def check(value: Any, loc: tuple, errors: list) -> Any:
        if not isinstance(value, list | tuple):
            return _fail(errors, loc, f"expected a list, found {_found(value)}")
        return [inner(item, (*loc, i), errors) for i, item in enumerate(value)]

    return check


def _dict_of(inner: Callable) -> Callable:
    def check(value: Any, loc: tuple, errors: list) -> Any:
        if not isinstance(value, Mapping):
            return _fail(errors, loc, f"expected a mapping of keys, found {_found(value)}")
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                shown_key = int(key) if isinstance(key, bool) else key
                shown_key = "None" if key is None else shown_key
                _fail(errors, (*loc, shown_key, "[key]"), f"expected a string, found {_found(key)}")
            out[key] = inner(item, (*loc, key), errors)
        return out

    return check


def _model_check(model: type[Strict]) -> Callable:
    def check(value: Any, loc: tuple, errors: list) -> Any:
        return model._validate(value, loc, errors)

    return check


def _compile(annotation: Any) -> Callable:
    """The check function of a field annotation."""
    metadata = getattr(annotation, "__metadata__", ())
    for meta in metadata:
        if isinstance(meta, PlainValidator):
            return _plain(meta.func)
    if metadata:
        return _compile(annotation.__origin__)
    if annotation is Any:
        return _check_any
    if isinstance(annotation, type) and issubclass(annotation, Strict):
        return _model_check(annotation)
    simple = {str: _check_str, int: _check_int, bool: _check_bool}
    if annotation in simple:
        return simple[annotation]
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is list:
        return _list_of(_compile(args[0]))
    if origin is dict:
        return _dict_of(_compile(args[1]))
    if type(None) in args and len(args) == 2:
        return _optional(_compile(next(a for a in args if a is not type(None))))
    raise TypeError(f"schema field type {annotation!r} is not supported")


# --------------------------------------------------------------------------- the base class
class Strict:
    """Base of every schema: unknown keys are errors, instances are immutable.

    Subclasses declare their keys as annotated attributes; a default is a value or
    :func:`Field`; a method marked with :func:`model_validator` checks the whole
    instance.  ``Model.model_validate(tree)`` validates a mapping, ``Model(**keys)``
    too (the keys as written in files).
    """

    model_fields: typing.ClassVar[dict[str, FieldInfo]] = {}
    _by_key: typing.ClassVar[dict[str, FieldInfo]] = {}
    _after: typing.ClassVar[tuple[Callable, ...]] = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        frame = sys._getframe(1)  # where the class statement stands (names of a closure)
        names = {**vars(sys.modules[cls.__module__]), **frame.f_locals}
        fields: dict[str, FieldInfo] = {}
        for base in reversed(cls.__mro__[1:]):
            fields.update(getattr(base, "model_fields", {}))
        for name, text in cls.__dict__.get("__annotations__", {}).items():
            annotation = eval(text, names) if isinstance(text, str) else text  # noqa: S307
            if typing.get_origin(annotation) is typing.ClassVar:
                continue
            default = cls.__dict__.get(name, _REQUIRED)
            info = default if isinstance(default, FieldInfo) else FieldInfo(default)
            info.name, info.annotation = name, annotation
            info.metadata = list(getattr(annotation, "__metadata__", ()))
            info.check = _compile(annotation)
            fields[name] = info
            if name in cls.__dict__:
                delattr(cls, name)
        cls.model_fields = fields
        cls._by_key = {(f.alias or f.name): f for f in fields.values()}
        after: dict[str, Callable] = {}  # a base's validators too (a subclass may override)
        for klass in reversed(cls.__mro__):
            for key, f in vars(klass).items():
                if getattr(f, "__schema_after__", False):
                    after[key] = f
        cls._after = tuple(after.values())

    def __init__(self, **keys: Any) -> None:
        errors: list = []
        done = type(self)._validate(keys, (), errors)
        if errors:
            loc, message = errors[0]
            raise ValueError(f"{join_path(loc) or type(self).__name__}: {message}")
        object.__setattr__(self, "__dict__", done.__dict__)

    @classmethod
    def _validate(cls, tree: Any, loc: tuple, errors: list) -> Any:
        if isinstance(tree, cls):
            return tree
        if not isinstance(tree, Mapping):
            return _fail(errors, loc, f"expected a mapping of keys, found {_found(tree)}")
        before = len(errors)
        values = {}
        for name, info in cls.model_fields.items():
            key = info.alias or name
            if key in tree:
                values[name] = info.check(tree[key], (*loc, key), errors)  # type: ignore[misc]
            elif info.required:
                _fail(errors, (*loc, info.alias or name), "missing required key")
            else:
                values[name] = info.value_default()
        for key in tree:
            if key not in cls._by_key:
                message = f"unknown key; {suggest(str(key), field_names(cls))}"
                _fail(errors, (*loc, key), message)
        if len(errors) > before:
            return None
        instance = object.__new__(cls)
        object.__setattr__(instance, "__dict__", values)
        for after in cls._after:
            try:
                after(instance)
            except ValueError as exc:
                return _fail(errors, (*loc, *getattr(exc, "at", ())), str(exc))
        return instance

    @classmethod
    def model_validate(cls, tree: Any) -> Any:
        """Validate ``tree``; raise :class:`SchemaError` with every error found."""
        errors: list = []
        out = cls._validate(tree, (), errors)
        if errors:
            raise SchemaError(errors)
        return out

    def model_dump(self, *, by_alias: bool = False) -> dict[str, Any]:
        """The content as plain dicts and lists (keys as in files with ``by_alias``)."""
        fields = type(self).model_fields
        return {
            (fields[name].alias or name) if by_alias else name: _dump(value, by_alias)
            for name, value in self.__dict__.items()
        }

    def __setattr__(self, name: str, value: Any) -> None:
        raise TypeError(f"{type(self).__name__} is frozen: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise TypeError(f"{type(self).__name__} is frozen: cannot delete {name!r}")

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return self.__dict__ == other.__dict__

    def __hash__(self) -> int:
        return hash((type(self), *self.__dict__.values()))

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items())
        return f"{type(self).__name__}({inner})"

    def __reduce__(self) -> tuple:
        return (_rebuild, (type(self), self.__dict__))


def _rebuild(cls: type[Strict], values: dict[str, Any]) -> Strict:
    instance = object.__new__(cls)
    object.__setattr__(instance, "__dict__", dict(values))
    return instance


def _dump(value: Any, by_alias: bool) -> Any:
    if isinstance(value, Strict):
        return value.model_dump(by_alias=by_alias)
    if isinstance(value, list):
        return [_dump(v, by_alias) for v in value]
    if isinstance(value, dict):
        return {k: _dump(v, by_alias) for k, v in value.items()}
    return value


class SchemaError(ValueError):
    """Every error of one validation: ``errors`` is a list of (key path, message)."""

    def __init__(self, errors: list[tuple[tuple, str]]) -> None:
        super().__init__(f"{len(errors)} error(s); the first: {errors[0][1]}")
        self.errors = errors


# --------------------------------------------------------------------------- field types
@functools.cache
def Quantity(dimension: str = "dimensionless", *, positive: bool = False) -> Any:  # noqa: N802
    """A float field that accepts a bare SI number or ``"<number> <unit>"``.

    NaN and infinities are refused; with ``positive`` so are values <= 0.  (One type per
    dimension, built once: a schema declares dozens of fields of a few kinds.)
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
        import difflib  # (only for a message)

        listed = ", ".join(repr(c) for c in choices)
        hint = ""
        if isinstance(value, str) and difflib.get_close_matches(value, choices, n=1, cutoff=0.6):
            hint = " (" + suggest(value, list(choices)) + ")"
        raise ValueError(f"expected one of {listed}, found {shown(value)}{hint}")

    return Annotated[str, PlainValidator(check)]


def model_of(annotation: Any) -> type[Strict] | None:
    """The schema class inside a field annotation (``X``, ``X | None`` ...), or None."""
    if isinstance(annotation, type) and issubclass(annotation, Strict):
        return annotation
    for arg in typing.get_args(annotation):
        found = model_of(arg)
        if found is not None:
            return found
    return None


def field_names(model: type[Strict]) -> list[str]:
    """The key names of a schema, as written in files (aliases applied)."""
    return [info.alias or name for name, info in model.model_fields.items()]


def leaf_paths(model: type[Strict], prefix: str = "") -> list[str]:
    """Every dotted path to a leaf value of a schema."""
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


def _found(value: Any) -> str:
    if isinstance(value, bool):
        return str(value)
    return shown(value)


def validate_tree(
    model: type[Strict],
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
    model : a :class:`Strict` subclass
    tree : mapping
        As returned by :func:`symflight.io.yamlio.load_yaml` (keeps key lines).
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
    except SchemaError as exc:
        errors = sorted(exc.errors, key=lambda e: (line_of(tree, e[0]) or 0, len(e[0])))
        loc, message = errors[0]
        key = join_path(prefix + loc)
        for path, where in (overrides or {}).items():
            if key == path or key.startswith(path + ".") or path.startswith(key + "."):
                raise error(where, key, message) from None
        raise error(source, key, message, line_of(tree, loc)) from None
