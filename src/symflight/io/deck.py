"""Aircraft decks: one YAML file per aircraft, loaded safely and validated strictly.

Plain Python (no CasADi expressions).  The schema (:mod:`symflight.io.deckspec`, its
classes re-exported here) *is* the deck format; the README documents it with the A310
as the example.  Every numeric value is converted to SI units and radians at load,
once.  A deck holds no flight condition; the values a trim holds its declared controls
at (:attr:`Deck.held_controls`) are the defaults of flight conditions of their names.

Each field checks itself (a finite number; positive where declared with
:func:`Positive`); the conditions between values (inertia triangle inequalities,
min < max, reverse thrust) are :data:`symflight.io.plausibility.RELATIONS`, checked
after the schema for the file and for ``--set`` alike; legal but implausible values
are :attr:`Deck.warnings` (one line each, the run goes on).
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import os
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from symflight.errors import DeckError
from symflight.io.aerospec import function_order, named_terms
from symflight.io.deckspec import (
    AERO_TABLE_VARIABLES,
    AXES_FORCES,
    DECK_PATHS,
    POSITIVE_PATHS,
    STEADY_TURBINE_TABLES,
    TURBINE_TABLES,
    Aero,
    AileronRange,
    AlphaRange,
    BetaRange,
    Controls,
    DeckPaths,
    DeckSpec,
    ElevatorRange,
    FlyingQualities,
    HeldControl,
    Positive,
    RudderRange,
    Term,
    ThrottleRange,
    leaf_valid,
)
from symflight.io.lawspec import actuator_structure, law_numbers, law_structure
from symflight.io.plausibility import damping_tables, implausible, violations
from symflight.io.schema import validate_tree
from symflight.io.units import QuantityError, parse_quantity
from symflight.io.yamlio import line_of, load_yaml, parse_yaml, suggest
from symflight.physics.tables import DATA_ENTRY, TableData, entry_index, table_data
from symflight.physics.variables import term_factors

__all__ = [
    "Deck",
    "DeckSpec",
    "DeckPaths",
    "load_deck",
    "load_deck_text",
    "check_path",
    "deck_warnings",
    "leaf_valid",
    "Positive",
    "DECK_PATHS",
    "POSITIVE_PATHS",
    # (the schema's classes, from symflight.io.deckspec)
    "Aero",
    "Controls",
    "HeldControl",
    "Term",
    "FlyingQualities",
    "ThrottleRange",
    "ElevatorRange",
    "AileronRange",
    "RudderRange",
    "AlphaRange",
    "BetaRange",
    "AERO_TABLE_VARIABLES",
    "AXES_FORCES",
    "TURBINE_TABLES",
]


def _check_relations(spec: DeckSpec, tree: Any, source: str, where: Mapping[str, str]) -> None:
    """Raise the first failed :data:`~symflight.io.plausibility.RELATIONS` as a DeckError."""
    values = _flatten(spec.model_dump(by_alias=True))
    for relation, _ in violations(values):
        message = relation.message(values)
        named = [p for p in (relation.key, *relation.paths, *relation.flags) if p in where]
        if named:  # a value from --set (or a study's set) is involved: name it
            raise DeckError(where[named[0]], named[0], message)
        loc = tuple(relation.key.split("."))
        raise DeckError(source, relation.key, message, line_of(tree, loc) if tree else None)


def _validate(tree: Any, source: str, where: Mapping[str, str] | None = None) -> DeckSpec:
    """The schema, then the relations between values."""
    spec = validate_tree(DeckSpec, tree, source, overrides=where)
    _check_relations(spec, tree, source, where or {})
    return spec


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in tree.items():
        path = f"{prefix}.{key}" if prefix else key
        if isinstance(value, Mapping):
            out.update(_flatten(value, path))
        else:
            out[path] = value
    return out


def _term_table(coefficient: str, name: str, term: Term) -> tuple[TableData, tuple[float, ...]]:
    """A named term's table (``aero.<coefficient>.terms.<name>.table``), its ``times`` and
    the table's own as one product."""
    data, values = table_data(coefficient, "table", term.table, f"aero.{coefficient}.terms.{name}")
    times = dict(data.times)
    for variable, power in term_factors(term.times or {}):
        times[variable] = times.get(variable, 0) + power
    return dataclasses.replace(data, times=tuple(sorted(times.items()))), values


def table_dimension(prefix: str, name: str) -> str:
    """What a table's data are: a thrust (the turbine's, but its gearing) or a coefficient."""
    return "force" if prefix == "propulsion.turbine" and name != "gearing" else "dimensionless"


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
        """The numeric leaves ``{dotted path: float}`` that are set.

        A declared control's ``value`` is not among them: it is the default of its flight
        condition (:attr:`held_controls`), not a model parameter (its range is both: the
        condition's, and the limits a trim's validity checks read).
        """
        held = tuple(f"controls.{name}.value" for name in self.spec.controls.held)
        return {
            **{
                k: float(v)
                for k, v in self.values.items()
                if isinstance(v, float | int) and not isinstance(v, bool) and not k.startswith(held)
            },
            **law_numbers(self.spec.control_laws),  # (in lists: blocks[k])
        }

    @functools.cached_property
    def parameters(self) -> dict[str, float]:
        """:attr:`numbers`, then every table entry (``aero.Cm.tables.base.data[k]``, CasADi's
        order): the values a model's ``param_names`` name, in that order."""
        tables = {
            p: v for t, data in self.tables for p, v in zip(t.value_paths(), data, strict=True)
        }
        return {**self.numbers, **tables}

    @property
    def options(self) -> tuple[tuple[str, str], ...]:
        """The structural choices settled at load, as ``(key, value)`` pairs.

        ``altitude`` (geopotential or geometric), ``rate_length`` (c or b), ``rate_speed``
        (reference or airspeed): what a flight condition's range may depend on
        (:func:`symflight.analysis.conditions.resolve`), and what the compiled model is keyed on.
        """
        speed = self.spec.aero.rates.speed
        return (
            ("altitude", self.spec.atmosphere.altitude),
            ("atmosphere", self.spec.atmosphere.model),
            ("rate_length", self.spec.aero.rates.length),
            ("rate_speed", "airspeed" if speed == "airspeed" else "reference"),
            ("axes", self.spec.aero.axes),
            ("engine", self.spec.propulsion.engine),
            *((("tables", tuple(t for t, _ in self.tables)),) if self.tables else ()),
            *((("terms", self.terms),) if self.terms else ()),
            *((("functions", self.functions),) if self.functions else ()),
            *((("controls", self.held_controls),) if self.held_controls else ()),
            *((("laws", self.laws),) if self.laws else ()),
        )

    @functools.cached_property
    def laws(self) -> tuple[tuple[Any, ...], ...]:
        """The structure of the control laws and surface actuators (``control_laws``,
        ``controls.<name>.actuator``/``delay``), what the compiled model is keyed on:
        ``(laws, actuators)`` (:func:`symflight.io.lawspec.law_structure`,
        :func:`~symflight.io.lawspec.actuator_structure`), or () without any."""
        laws = law_structure(self.spec.control_laws)
        actuators = actuator_structure(self.spec.controls.__dict__)
        return (laws, actuators) if laws or actuators else ()

    @functools.cached_property
    def terms(self) -> tuple[tuple[str, str, tuple[tuple[str, int], ...]], ...]:
        """The named value terms ``(coefficient, name, factors)`` of the coefficients'
        ``terms:`` (a table term is one of :attr:`tables`), and the functions' (coefficient
        ``functions.<name>``)."""
        out = []
        for coefficient, name, term in named_terms(self.spec.aero):  # (functions' first)
            if term.value is not None:
                out.append((coefficient, name, term_factors(term.times or {})))
        return tuple(out)

    @functools.cached_property
    def functions(self) -> tuple[str, ...]:
        """The names of ``aero.functions`` in evaluation order (declaration order, each
        after the functions it uses)."""
        return function_order(self.spec.aero)

    @functools.cached_property
    def held_controls(self) -> tuple[tuple[str, str, float, float, float], ...]:
        """The declared controls beyond the primary ones, held in a trim: ``(name, kind,
        min, max, value)`` (SI).  Their values are a trim's condition defaults, never
        compiled in (:func:`symflight.physics.model.build_model` compiles the names)."""
        return tuple(
            (name, c.kind, c.min, c.max, c.value) for name, c in self.spec.controls.held.items()
        )

    @functools.cached_property
    def tables(self) -> tuple[tuple[TableData, tuple[float, ...]], ...]:
        """The aerodynamic table terms: their structure and data (CasADi's order)."""
        aero = self.spec.aero
        out = [
            _term_table(f"functions.{f}", name, term)
            for f, function in (aero.functions or {}).items()
            for name, term in function.terms.items()
            if term.table is not None
        ]
        for coefficient in ("CL", "CD", "CX", "CZ", "CY", "Cm", "Cl", "Cn"):
            block = getattr(aero, coefficient)
            for name, table in ((block.tables or {}) if block is not None else {}).items():
                out.append(table_data(coefficient, name, table))
            for name, term in ((block.terms or {}) if block is not None else {}).items():
                if term.table is not None:
                    out.append(_term_table(coefficient, name, term))
        turbine = self.spec.propulsion.turbine
        for name in TURBINE_TABLES if turbine is not None else ():
            dimension = table_dimension("propulsion.turbine", name)
            table = getattr(turbine, name)
            out.append(table_data("turbine", name, table, "propulsion.turbine", dimension))
        steady = self.spec.propulsion.steady_turbine
        for name in STEADY_TURBINE_TABLES if steady is not None else ():
            prefix = "propulsion.steady_turbine"
            out.append(table_data("steady_turbine", name, getattr(steady, name), prefix))
        return tuple(out)

    @functools.cached_property
    def warnings(self) -> list[str]:
        """Legal but implausible values, one line each (:func:`deck_warnings`)."""
        return deck_warnings(self)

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
        tables = {t.path for t, _ in self.tables}
        for path, value in overrides.items():
            entry = self._table_entry(path, value, source)
            if entry is not None:  # one value of a table's data
                keys, number = entry
                node = tree
                for key in keys[:-1]:
                    node = node[key]
                node[keys[-1]] = number
                merged[path] = value
                continue
            if not (path.endswith(".scale") and path.removesuffix(".scale") in tables):
                check_path(path, source)  # (a table's scale is a value too)
            node, last = _node_of(tree, path, source)
            node[last] = value
            merged[path] = value
        where = {p: source for p in overrides}
        spec = _validate(tree, self.source, where)
        return Deck(self.source, spec, merged, tree)

    def table_entry(self, path: str, source: str = "--set") -> tuple[tuple, TableData] | None:
        """Where ``<table>.data[k]`` stands in the file's tree (its keys and list indices,
        the first variable outermost) and its table; None for any other path.

        Raises
        ------
        DeckError
            ``expected a table entry data[0] to data[59], found data[60]``.
        """
        found = DATA_ENTRY.fullmatch(path)
        tables = {t.path: t for t, _ in self.tables} if found else {}
        table = tables.get(found.group("table")) if found else None
        if table is None:
            return None
        k = int(found.group("k"))
        if k >= table.size:
            where = f"data[0] to data[{table.size - 1}]"
            raise DeckError(source, path, f"expected a table entry {where}, found data[{k}]")
        shape = tuple(len(g) for g in table.grid)
        return (*table.path.split("."), "data", *entry_index(k, shape)), table

    def _table_entry(self, path: str, value: Any, source: str) -> tuple[tuple, float] | None:
        """``(keys into the tree, the number in the data's unit)`` of ``<table>.data[k]``
        (None for any other path); the value SI or with a unit."""
        entry = self.table_entry(path, source)
        if entry is None:
            return None
        keys, table = entry
        dimension = table_dimension(table.prefix, table.name)
        data_unit = self.values.get(f"{table.path}.data_unit")
        try:
            number = parse_quantity(value, dimension)
            if data_unit:
                number /= parse_quantity(f"1 {data_unit}", dimension)
        except QuantityError as exc:
            raise DeckError(source, path, str(exc)) from None
        return keys, number

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: name, source, overrides, values (SI)."""
        return {
            "name": self.name,
            "source": self.source,
            "set": dict(self.overrides),
            "values": self.values,
        }


_INDEXED = re.compile(r"(?P<key>\w+)\[(?P<k>\d+)\]")


def _node_of(tree: dict, path: str, source: str) -> tuple[Any, Any]:
    """The node of ``tree`` that holds ``path``'s value and its key there (sections made as
    needed; a list entry ``blocks[1]`` must exist)."""
    node: Any = tree
    parts = path.split(".")
    for part in parts[:-1]:
        indexed = _INDEXED.fullmatch(part)
        if indexed is not None:
            items = node.get(indexed["key"]) if isinstance(node, dict) else None
            k = int(indexed["k"])
            if not isinstance(items, list) or k >= len(items):
                size = len(items) if isinstance(items, list) else 0
                raise DeckError(source, path, f"expected one of {size} entries, found [{k}]")
            node = items[k]
            continue
        child = node.get(part)
        if not isinstance(child, dict):
            child = {}
            node[part] = child
        node = child
    last = _INDEXED.fullmatch(parts[-1])
    if last is not None:  # an entry of a list: a scheduled gain's data[k]
        items = node.get(last["key"]) if isinstance(node, dict) else None
        k = int(last["k"])
        if not isinstance(items, list) or k >= len(items):
            size = len(items) if isinstance(items, list) else 0
            raise DeckError(source, path, f"expected one of {size} entries, found [{k}]")
        return items, k
    return node, parts[-1]


#: a path below a named term or a declared control that is not one of its numbers
_NAMED_BELOW = re.compile(
    r"(?P<head>(?P<term>aero\.(?:C[A-Za-z]+|functions\.[A-Za-z]\w*)\.terms\.[A-Za-z_]\w*)"
    r"|controls\.(?!(?:throttle|elevator|aileron|rudder)\.)[A-Za-z_]\w*)\.(?P<rest>.+)"
)


def check_path(path: str, source: str) -> None:
    """Refuse a path that is not one of :data:`DECK_PATHS`, suggesting the closest key.

    Raises
    ------
    DeckError
        ``--set aero.Cm.alfa: unknown key; did you mean 'alpha'?``, ``... expected a path
        to a value, found a section`` and the like (``source`` names where it came from).
    """
    if path in DECK_PATHS:
        return
    named = _NAMED_BELOW.fullmatch(path)
    if named is not None:
        what = "its value or its table's scale" if named["term"] else "its min, max or value"
        raise DeckError(
            source,
            path,
            f"expected a number of {named['head']}: {what}, found {named['rest']!r}",
        )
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
    deck = _from_tree(load_yaml(source), source)
    overrides = dict(overrides or {})
    return deck.with_overrides(overrides) if overrides else deck


def load_deck_text(text: str, source: str = "<deck>") -> Deck:
    """Load and validate a deck from its YAML text (as :func:`load_deck` a file).

    Parameters
    ----------
    text : str
        The YAML document.
    source : str
        The name messages give it (and :attr:`Deck.source`).

    Raises
    ------
    DeckError
        As :func:`load_deck`.
    """
    return _from_tree(parse_yaml(text, source), source)


def _from_tree(tree: Any, source: str) -> Deck:
    return Deck(source, _validate(tree, source), {}, tree)


def deck_warnings(deck: Deck) -> list[str]:
    """Legal but implausible values of a deck, one line each, naming file, line and key.

    ``aircraft/x.yaml:21 aero.CL.alpha: lift slope C_Lα = -4.982 /rad is not positive: …``;
    a value that came from ``--set`` names ``--set`` instead of the file.  The checks are
    :func:`symflight.io.plausibility.implausible` (C_Lα <= 0, k2 < 0, C_D0 < 0, C_mα >= 0,
    C_mq, C_lp or C_nr > 0, magnitudes far outside anything that flies, table entries
    included, angles beyond 90°).  Empty for the
    shipped decks.  The command line prints them on stderr; they never fail a run.
    """
    out = []
    damping = damping_tables(t for t, _ in deck.tables)
    for path, message in implausible({**deck.values, **deck.parameters}, damping):
        if path in deck.overrides or any(o.startswith(f"{path}.data[") for o in deck.overrides):
            out.append(str(DeckError("--set", path, message)))  # (a table: entries set)
            continue
        entry = DATA_ENTRY.fullmatch(path)  # a table entry: the line of its table's data
        loc = (*entry.group("table").split("."), "data") if entry else tuple(path.split("."))
        line = line_of(deck.tree, loc) if deck.tree is not None else None
        out.append(str(DeckError(deck.source, path, message, line)))
    return out
