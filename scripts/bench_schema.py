#!/usr/bin/env python3
"""Benchmark: the deck schema's start-up and validation cost, three ways side by side.

Each way validates the same deck (``aircraft/a310.yaml``) against the same schema —
every section, key, alias, default, unit-bearing field and the min < max check of the
ranges — generated from :class:`symflight.io.deck.DeckSpec` itself, so the three cannot
drift apart:

* ``symflight`` — ``symflight.io.schema``: the small declarative validator the decks and
  studies use (its cost: importing ``symflight.io.schema`` and ``symflight.io.deck``, which
  defines the classes);
* ``pydantic`` — the same schema as pydantic models (``extra="forbid"``, frozen,
  ``PlainValidator`` fields, ``model_validator``), what symflight used before;
* ``msgspec`` — the same schema as ``msgspec.Struct`` types (``forbid_unknown_fields``,
  frozen, the unit-bearing fields as custom types decoded by ``dec_hook``, the range check
  in ``__post_init__``), validated with ``msgspec.convert``.

Every way runs in a fresh interpreter (cold: nothing of the library imported yet); the
numbers are the medians over ``--repeat`` interpreters: the import of the library and
the building of the schema classes, the first validation (what a command pays) and a
warm validation (best of 200).  It also prints what each reports for a deck with two
errors (pydantic and symflight collect every error, so the one in the file's first line
can be reported; msgspec stops at the first in its own traversal order).

Run: ``python scripts/bench_schema.py [--repeat 7]`` (needs ``pip install msgspec pydantic``
for the two others; a way whose library is missing is skipped).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
DECK = ROOT / "aircraft" / "a310.yaml"
WAYS = ("symflight", "pydantic", "msgspec")


def _fields(model: Any) -> list[tuple[str, str, Any, Any, Any]]:
    """(name, key as in files, check function or plain type, nested schema or None,
    default) of a symflight schema class; default is ``...`` for a required key."""
    from symflight.io.schema import model_of

    out = []
    for name, info in model.model_fields.items():
        check = _leaf(info.annotation)
        default = ... if info.required else info.default
        out.append((name, info.alias or name, check, model_of(info.annotation), default))
    return out


def _leaf(annotation: Any) -> Any:
    """A leaf's (check function, the type it returns, optional) or its plain type."""
    import typing

    args = typing.get_args(annotation)
    optional = type(None) in args
    if optional and not hasattr(annotation, "__metadata__"):
        annotation = next(a for a in args if a is not type(None))
    funcs = [m.func for m in getattr(annotation, "__metadata__", ()) if hasattr(m, "func")]
    if not funcs:
        return annotation
    return funcs[0], getattr(annotation, "__origin__", object), optional


# --------------------------------------------------------------------------- pydantic
def build_pydantic(spec: Any) -> Any:
    from typing import Annotated, Optional

    from pydantic import BaseModel, ConfigDict, Field, PlainValidator, create_model
    from pydantic import model_validator as after

    built: dict[Any, Any] = {}

    class Base(BaseModel):
        model_config = ConfigDict(extra="forbid", frozen=True, protected_namespaces=())

    def make(model: Any) -> Any:
        if model in built:
            return built[model]
        fields = {}
        for name, key, check, sub, default in _fields(model):
            kind = make(sub) if sub is not None else check
            if isinstance(check, tuple):
                kind = Annotated[Any, PlainValidator(check[0])]
                kind = Optional[kind] if check[2] else kind  # noqa: UP045
            if sub is not None and default is None:
                kind = Optional[kind]  # noqa: UP045 - create_model takes the object
            elif sub is not None and default is not ...:
                default = kind.model_validate(default.model_dump(by_alias=True))
            fields[name] = (kind, Field(default, alias=key))
        validators = {}
        for i, check in enumerate(model._after):
            validators[f"v{i}"] = after(mode="after")(lambda self, c=check: c(self) or self)
        built[model] = create_model(
            model.__name__, __base__=Base, __validators__=validators, **fields
        )
        return built[model]

    return make(spec)


def validate_pydantic(schema: Any, tree: Any) -> Any:
    return schema.model_validate(tree)


# --------------------------------------------------------------------------- msgspec
def build_msgspec(spec: Any) -> Any:
    import msgspec

    hooks: dict[type, Any] = {}
    built: dict[Any, Any] = {}

    class Box:
        __slots__ = ("value",)

        def __init__(self, value: Any) -> None:
            self.value = value

    def dec_hook(kind: type, value: Any) -> Any:
        return kind(hooks[kind](value))

    def make(model: Any) -> Any:
        if model in built:
            return built[model]
        fields, rename = [], {}
        for name, key, check, sub, default in _fields(model):
            if sub is not None:
                kind = make(sub)
                if default is None:
                    kind = kind | None
                elif default is not ...:
                    default = msgspec.convert(
                        default.model_dump(by_alias=True), kind, dec_hook=dec_hook
                    )
            elif not isinstance(check, tuple):
                kind = check
            else:  # a custom type: dec_hook returns an instance of it
                func, returns, optional = check
                base = returns if returns in (float, str) else Box
                kind = type(f"{model.__name__}_{key}", (base,), {"__slots__": ()})
                hooks[kind] = func
                kind = kind | None if optional else kind
            fields.append((name, kind) if default is ... else (name, kind, default))
            if key != name:
                rename[name] = key
        namespace = {}
        if model._after:
            checks = model._after

            def __post_init__(self: Any) -> None:  # noqa: N807
                for check in checks:
                    check(self)

            namespace["__post_init__"] = __post_init__
        built[model] = msgspec.defstruct(
            model.__name__,
            fields,
            namespace=namespace,
            rename=rename or None,
            forbid_unknown_fields=True,
            frozen=True,
            kw_only=True,
        )
        return built[model]

    return make(spec), dec_hook


def validate_msgspec(schema: Any, tree: Any) -> Any:
    import msgspec

    struct, dec_hook = schema
    return msgspec.convert(tree, struct, dec_hook=dec_hook, strict=False)


# --------------------------------------------------------------------------- one way, cold
def one(way: str) -> dict[str, Any]:
    """Measure one way in this (fresh) interpreter."""
    import symflight.errors
    import symflight.io.plausibility
    import symflight.io.units
    import symflight.io.yamlio  # noqa: F401 - the dependencies every way shares
    import symflight.physics.eom

    tree = symflight.io.yamlio.load_yaml(str(DECK))
    t0 = time.perf_counter()
    import symflight.io.deck as deck

    if way == "symflight":
        schema, validate = deck.DeckSpec, validate_pydantic  # the same call
    else:
        t0 = time.perf_counter()  # symflight.io.deck only supplies the field table
        build = build_pydantic if way == "pydantic" else build_msgspec
        schema = build(deck.DeckSpec)
        validate = validate_pydantic if way == "pydantic" else validate_msgspec
    t1 = time.perf_counter()
    validate(schema, tree)
    t2 = time.perf_counter()
    warm = []
    for _ in range(200):
        t = time.perf_counter()
        validate(schema, tree)
        warm.append(time.perf_counter() - t)
    return {
        "import_build_ms": 1e3 * (t1 - t0),
        "first_ms": 1e3 * (t2 - t1),
        "warm_ms": 1e3 * min(warm),
        "two_errors": _two_errors(schema, validate, tree),
    }


def _two_errors(schema: Any, validate: Any, tree: Any) -> str:
    """What the way reports for a deck with errors at mass.m (line 4) and aero.CL.alpha."""
    import copy

    bad = copy.deepcopy(tree)
    bad["aero"]["CL"]["alpha"] = "steep"
    bad["mass"]["m"] = "heavy"
    try:
        validate(schema, bad)
    except Exception as exc:  # noqa: BLE001 - each library has its own error type
        errors = getattr(exc, "errors", None)
        if callable(errors):  # pydantic: every error, with its location
            return f"{len(errors())} errors, the first at {'.'.join(errors()[0]['loc'])}"
        if isinstance(errors, list):  # symflight: every error, with its location
            return f"{len(errors)} errors, the first at {'.'.join(errors[0][0])}"
        return f"one error: {str(exc)[:90]}"
    return "accepted"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--one", choices=WAYS, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one)))
        return
    print(f"{'deck schema':12}{'import+build':>14}{'1st validate':>14}{'warm':>10}   two errors")
    for way in WAYS:
        runs = []
        for _ in range(args.repeat):
            done = subprocess.run(
                [sys.executable, __file__, "--one", way], capture_output=True, text=True, cwd=ROOT
            )
            if done.returncode:
                print(f"{way:12}skipped: {done.stderr.strip().splitlines()[-1]}")
                break
            runs.append(json.loads(done.stdout))
        if not runs:
            continue
        med = {k: statistics.median(r[k] for r in runs) for k in runs[0] if k.endswith("_ms")}
        print(
            f"{way:12}{med['import_build_ms']:>12.1f}ms{med['first_ms']:>12.2f}ms"
            f"{med['warm_ms']:>8.3f}ms   {runs[0]['two_errors']}"
        )


if __name__ == "__main__":
    main()
