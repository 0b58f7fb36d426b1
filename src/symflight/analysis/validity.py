"""Validity warnings: where a point leaves the data and the models the deck's numbers hold for.

One vectorised check over N points (a trim, a study's chunk, a response's samples):

* ``table``: a table variable outside an aerodynamic table's breakpoints (the table is
  extrapolated linearly beyond its ends; a ``clamp: true`` table is not: it holds its end
  values there, as JSBSim's, and is not named);
* ``engine``: the Mach number, altitude or throttle outside a turbine table's
  breakpoints (``propulsion.turbine``: the thrust is extrapolated);
* ``atmosphere``: the altitude below or above the atmosphere model's range;
* ``limit``: α, β or a control past the deck's ``limits.*`` / ``controls.*``;
* ``breakpoint``: the point on an inner breakpoint of a table (there the Jacobian is the
  slope of the cell above; a perturbation below sees the other cell), or on an end
  breakpoint of a clamped table (where its slope drops to 0).

A table of a function of ``aero.functions`` (its breakpoint variable) is not checked (the
function's value is not among a point's values); a factor that is a function counts as
non-zero.

A table multiplied by a variable that is 0 at the point (an aileron table at zero
aileron, a damping table at zero rate) is not named: its extrapolation or kink changes
neither the value nor the slope; nor is a turbine table the power level does not read
(idle from 50 %, maximum below).  One line per kind, variable and side, naming every
table concerned (``aero.Cl.tables.{base,r}``), the range and the value with units — in
the deck's units where its tables give them (ft for the F-16's altitude, beside SI).

:func:`validity` gives a model's :class:`Validity` (cached): :meth:`Validity.mask` is the
``(N, checks)`` boolean array (what a study counts: its ``warnings`` column and the bits
of ``warnings.kinds``), :meth:`Validity.records` the :class:`ValidityWarning` records of
the points; :func:`point_warnings` those of one operating point.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from symflight.io.units import parse_quantity
from symflight.physics.atmosphere import altitude_range
from symflight.physics.tables import TABLE_VARIABLES, TableData
from symflight.physics.variables import abs_of

__all__ = [
    "KINDS",
    "Check",
    "ValidityWarning",
    "Validity",
    "validity",
    "point_values",
    "point_warnings",
    "kind_bits",
]

#: the kinds of warning, in the order they are listed
KINDS = ("table", "engine", "atmosphere", "limit", "breakpoint")

#: the power level (percent) from which the turbine reads military-maximum (below:
#: idle-military), as :func:`symflight.physics.propulsion.turbine_thrust`
_SWITCH = 50.0
#: a point "on" a breakpoint: within this fraction of the table's smallest cell
_ON = 1e-9
#: past a limit by more than this fraction of its range (a trim may sit on a bound)
_PAST = 1e-6
#: the coefficients of the lateral motion (not evaluated by a longitudinal model)
_LATERAL = ("CY", "Cl", "Cn")


@dataclass(frozen=True)
class Check:
    """One thing a point may violate: a kind, a variable and a side.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    variable : str
        The variable checked (``alpha``, ``Mach``, ``H`` …).
    side : str
        ``below``, ``above`` or (a breakpoint) ``on``.
    tables : tuple of TableData
        The tables of a ``table``, ``engine`` or ``breakpoint`` check.
    path : str
        The deck path of a ``limit`` (``limits.alpha``) or ``atmosphere``.
    """

    kind: str
    variable: str
    side: str
    tables: tuple[TableData, ...] = ()
    path: str = ""


@dataclass(frozen=True)
class ValidityWarning:
    """One warning: what, where, the range and the value (SI), and its line of text.

    Attributes
    ----------
    kind, variable, side : str
        As :class:`Check`.
    value : float
        The variable's value (SI; the extreme one over several points).
    low, high : float
        The range left (SI; of the first table named) or the breakpoint sat on.
    unit : str
        The unit the text shows the value in (the deck's where its tables give one).
    paths : tuple of str
        The deck paths concerned (tables, ``limits.alpha``, ``atmosphere``).
    text : str
        The line as printed (after ``symflight: warning: ``).
    """

    kind: str
    variable: str
    side: str
    value: float
    low: float
    high: float
    unit: str
    paths: tuple[str, ...]
    text: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (SI values)."""
        return {
            "kind": self.kind,
            "variable": self.variable,
            "side": self.side,
            "value": self.value,
            "range": [self.low, self.high],
            "unit": self.unit,
            "paths": list(self.paths),
            "text": self.text,
        }


# --------------------------------------------------------------------------- tables
def _span(table: TableData, j: int) -> tuple[float, float]:
    """The range of variable ``j`` a table holds data for (a symmetric one: both signs)."""
    grid, name = table.grid[j], table.variables[j]
    if dict(table.symmetry).get(name):
        return -grid[-1], grid[-1]
    return grid[0], grid[-1]


def _inner(table: TableData, j: int) -> np.ndarray:
    """The inner breakpoints of variable ``j`` (the kinks; mirrored for a symmetric one),
    and the ends of a clamped table (kinks too)."""
    grid, name = table.grid[j], table.variables[j]
    inner = list(grid) if table.clamp else list(grid[1:-1])
    kind = dict(table.symmetry).get(name)
    if kind:
        inner = [-g for g in reversed(inner)] + ([0.0] if kind == "even" else []) + inner
    return np.array(inner, dtype=float)


def _width(table: TableData, j: int) -> float:
    grid = table.grid[j]
    return min(b - a for a, b in zip(grid, grid[1:], strict=False))


def _used(
    table: TableData, values: Mapping[str, np.ndarray], n: int, functions: Sequence[str] = ()
) -> np.ndarray:
    """Where a table term counts: its variables known, no factor 0 (a function's: unknown,
    taken as non-zero), the power level's."""
    factors = [v for v, _ in table.times if (abs_of(v) or v) not in functions]
    if any(v not in values for v in table.variables) or any(v not in values for v in factors):
        return np.zeros(n, dtype=bool)
    used = np.ones(n, dtype=bool)
    for v in factors:
        used &= values[v] != 0.0
    power = values.get("power")
    if table.prefix == "propulsion.turbine" and power is not None:
        if table.name == "idle":
            used &= power < _SWITCH
        elif table.name == "maximum":
            used &= power >= _SWITCH
    return used


def _on(x: np.ndarray, inner: np.ndarray, tol: float) -> np.ndarray:
    """Where ``x`` is within ``tol`` of one of the sorted ``inner`` breakpoints."""
    k = np.searchsorted(inner, x)
    below = inner[np.maximum(k - 1, 0)]
    above = inner[np.minimum(k, inner.size - 1)]
    return (np.abs(x - below) <= tol) | (np.abs(x - above) <= tol)


def _group(paths: Sequence[str]) -> str:
    """``aero.Cl.tables.base, aero.Cl.tables.r`` -> ``aero.Cl.tables.{base,r}``."""
    out: list[tuple[str, list[str]]] = []
    for path in paths:
        head, _, name = path.rpartition(".")
        if out and out[-1][0] == head:
            out[-1][1].append(name)
        else:
            out.append((head, [name]))
    return ", ".join(
        f"{head}.{names[0]}" if len(names) == 1 else f"{head}.{{{','.join(names)}}}"
        for head, names in out
    )


# --------------------------------------------------------------------------- units
@dataclass(frozen=True)
class _Unit:
    """How a variable is shown: its unit, the SI per unit, and the SI unit beside it."""

    name: str
    factor: float
    si: str  # "" when the shown unit is SI (or an angle in degrees)

    def show(self, value: float, digits: int = 6) -> str:
        text = f"{value / self.factor:.{digits}g}"
        return f"{text} {self.name}" if self.name and self.name != "-" else text

    def span(self, low: float, high: float) -> str:
        """``-10 … 45 deg`` (and ``, 0 … 15240 m`` beside a non-SI unit)."""
        text = f"{low / self.factor:.6g} … {self.show(high)}"
        return f"{text}, {low:.6g} … {high:.6g} {self.si}" if self.si else text


_ANGLE = _Unit("deg", math.pi / 180.0, "")
_SI_UNITS = {"length": "m", "dimensionless": "", "fraction": ""}


def _deck_units(deck: Any) -> dict[str, str]:
    """The unit the deck's tables give each variable in (the first table that gives one)."""
    units: dict[str, str] = {}
    aero = deck.spec.aero
    blocks = [getattr(aero, c, None) for c in ("CL", "CD", "CX", "CZ", "CY", "Cm", "Cl", "Cn")]
    tables = [t for b in blocks if b is not None for t in (b.tables or {}).values()]
    turbine = deck.spec.propulsion.turbine
    if turbine is not None:
        tables += [turbine.idle, turbine.military, turbine.maximum]
    steady = deck.spec.propulsion.steady_turbine
    tables += [steady.idle, steady.military] if steady is not None else []
    for table in tables:
        for name, unit in (table.units or {}).items():
            units.setdefault(name, unit)
    return units


def _unit(variable: str, given: Mapping[str, str]) -> _Unit:
    dimension = TABLE_VARIABLES.get(variable, "dimensionless")
    if dimension == "angle":
        return _ANGLE
    if variable in given:
        unit = given[variable]
        factor = parse_quantity(f"1 {unit}", dimension)
        si = _SI_UNITS.get(dimension, "")
        return _Unit(unit, factor, si if si and factor != 1.0 else "")
    if dimension == "fraction":
        return _Unit("%", 0.01, "")
    return _Unit(_SI_UNITS.get(dimension, ""), 1.0, "")


# --------------------------------------------------------------------------- the checks
def _distinct(value: float, bound: float, unit: _Unit) -> str:
    """The value with enough digits not to read as the bound (4 at least)."""
    for digits in range(4, 12):
        if unit.show(value, digits) != unit.show(bound, digits):
            return unit.show(value, digits)
    return unit.show(value, 12)


class Validity:
    """The validity checks of one model (see the module text); build with :func:`validity`.

    Attributes
    ----------
    checks : tuple of Check
        What :meth:`mask` tests, in its column order (the bits of ``warnings.kinds``).
    """

    def __init__(self, model: Any) -> None:
        self.model = model
        spec = model.spec
        lateral = "p" in model.state_names
        tables = [t for t, _ in model.deck.tables if lateral or t.coefficient not in _LATERAL]
        self._units = _deck_units(model.deck)
        self._functions = tuple(getattr(model.deck, "functions", ()))
        checks: list[Check] = []
        extrapolated = [t for t in tables if not t.clamp]  # (a clamped table is not)
        for kind, group in (
            ("table", [t for t in extrapolated if not t.prefix.startswith("propulsion.")]),
            ("engine", [t for t in extrapolated if t.prefix.startswith("propulsion.")]),
        ):
            for variable in dict.fromkeys(v for t in group for v in t.variables):
                having = tuple(t for t in group if variable in t.variables)
                checks += [Check(kind, variable, side, having) for side in ("below", "above")]
        self._atmosphere = _atmosphere_words(dict(model.options))
        checks += [Check("atmosphere", "H", s, (), "atmosphere") for s in ("below", "above")]
        limited = [n for n in ("alpha", "beta") if n in model.state_names]
        for name in (*limited, *model.control_names):
            path = spec.bounds_paths(name)[0].rpartition(".")[0]
            checks += [Check("limit", name, side, (), path) for side in ("below", "above")]
        for variable in dict.fromkeys(v for t in tables for v in t.variables):
            having = tuple(
                t
                for t in tables
                if variable in t.variables and _inner(t, t.variables.index(variable)).size
            )
            if having:
                checks.append(Check("breakpoint", variable, "on", having))
        self.checks = tuple(checks)
        if len(self.checks) > 63:  # pragma: no cover - at most 56 with every table variable
            raise ValueError(f"{len(self.checks)} validity checks: more than an int64's bits")

    def describe(self, k: int) -> str:
        """Check ``k`` in words, without a value (a study summary's line).

        Examples: ``alpha above the aerodynamic tables' breakpoints (-10 … 45 deg)``,
        ``H on a breakpoint of propulsion.turbine.{idle,military,maximum}``.
        """
        check = self.checks[k]
        unit = _unit(check.variable, self._units)
        if check.side == "on":
            return f"{check.variable} on a breakpoint of {_group([t.path for t in check.tables])}"
        if check.tables:
            spans = dict.fromkeys(_span(t, t.variables.index(check.variable)) for t in check.tables)
            where = "; ".join(unit.span(lo, hi) for lo, hi in spans)
            what = "engine" if check.kind == "engine" else "aerodynamic"
            return f"{check.variable} {check.side} the {what} tables' breakpoints ({where})"
        lo, hi = (float(np.min(b)) for b in self._bounds(check, {}))
        if check.kind == "atmosphere":
            return f"H {check.side} the range of {self._atmosphere} {unit.span(lo, hi)})"
        return f"{check.variable} {check.side} {check.path} ({unit.span(lo, hi)})"

    # ------------------------------------------------------------------ evaluation
    def _bounds(self, check: Check, values: Mapping[str, Any]) -> tuple[Any, Any]:
        """The (low, high) of a limit or the atmosphere (arrays where a study varies them)."""
        if check.kind == "atmosphere":
            return altitude_range(dict(self.model.options).get("altitude", "geopotential"))
        lo, hi = f"{check.path}.min", f"{check.path}.max"
        return (
            values[lo] if lo in values else self.model.param(lo),
            values[hi] if hi in values else self.model.param(hi),
        )

    def _table_hits(
        self, check: Check, values: Mapping[str, Any], n: int, memo: dict | None = None
    ) -> list[np.ndarray]:
        """Per table of a table/engine/breakpoint check, where it fires (N booleans).

        ``memo`` (one per evaluation) keeps what tables share: the tests of a grid (most
        tables of a deck have the same α breakpoints) and whether a table counts.
        """
        memo = {} if memo is None else memo
        x = np.asarray(values.get(check.variable, np.zeros(n)), dtype=float)
        hits = []
        for table in check.tables:
            j = table.variables.index(check.variable)
            if check.side == "on":
                inner = _inner(table, j)
                key: tuple = (check.variable, tuple(inner), _ON * _width(table, j))
                if key not in memo:
                    memo[key] = _on(x, inner, key[2])
            else:
                key = (check.variable, check.side, _span(table, j))
                if key not in memo:
                    lo, hi = key[2]
                    memo[key] = x < lo if check.side == "below" else x > hi
            used = memo.get(id(table))
            if used is None:
                used = memo[id(table)] = _used(table, values, n, self._functions)
            hits.append(memo[key] & used)
        return hits

    def _fires(self, check: Check, values: Mapping[str, Any], n: int, memo: dict) -> np.ndarray:
        if check.tables:
            fire = np.zeros(n, dtype=bool)
            for hit in self._table_hits(check, values, n, memo):
                fire |= hit
            return fire
        if check.variable not in values:
            return np.zeros(n, dtype=bool)
        x = np.asarray(values[check.variable], dtype=float)
        lo, hi = self._bounds(check, values)
        slack = _PAST * (np.asarray(hi) - np.asarray(lo)) if check.kind == "limit" else 0.0
        return x < lo - slack if check.side == "below" else x > hi + slack

    def mask(self, values: Mapping[str, Any], n: int, kinds: Sequence[str] = KINDS) -> np.ndarray:
        """``(n, len(checks))`` booleans: which check each point fails (``kinds`` only).

        ``values``: arrays of N by name (:func:`point_values`; the study's states,
        controls, outputs and parameters).
        """
        out = np.zeros((n, len(self.checks)), dtype=bool)
        memo: dict = {}
        for k, check in enumerate(self.checks):
            if check.kind in kinds:
                out[:, k] = self._fires(check, values, n, memo)
        return out

    def records(
        self,
        values: Mapping[str, Any],
        n: int,
        kinds: Sequence[str] = KINDS,
    ) -> list[ValidityWarning]:
        """One :class:`ValidityWarning` per check any of the ``n`` points fails.

        Over several points (a response), the value is the extreme one and the tables
        named those that any point leaves.
        """
        fails = self.mask(values, n, kinds)
        out = []
        for k in np.flatnonzero(np.logical_or.reduce(fails, axis=0)):
            out.append(self._record(self.checks[k], values, fails[:, k], n))
        order = {kind: i for i, kind in enumerate(KINDS)}
        return sorted(out, key=lambda w: order[w.kind])

    def _record(
        self, check: Check, values: Mapping[str, Any], rows: np.ndarray, n: int
    ) -> ValidityWarning:
        x = np.asarray(values.get(check.variable, np.zeros(n)), dtype=float)[rows]
        value = float(x.min() if check.side == "below" else x.max())
        unit = _unit(check.variable, self._units)
        if check.tables:
            hits = self._table_hits(check, values, n)
            named = [t for t, hit in zip(check.tables, hits, strict=True) if hit[rows].any()]
            return self._table_record(check, value, unit, named)
        lo, hi = (float(np.min(b)) for b in self._bounds(check, values))
        bound = lo if check.side == "below" else hi
        shown = _distinct(value, bound, unit)
        if unit.si:
            shown += f" ({value:.6g} {unit.si})"
        where = unit.span(lo, hi)
        if check.kind == "atmosphere":
            text = (
                f"{check.variable} = {shown} is {check.side} the range of {self._atmosphere} "
                f"{where}): its formulas are extrapolated"
            )
            paths: tuple[str, ...] = ("atmosphere",)
        else:
            text = f"{check.variable} = {shown} is past {check.path} ({where})"
            paths = (check.path,)
        return ValidityWarning(
            check.kind, check.variable, check.side, value, lo, hi, unit.name, paths, text
        )

    def _table_record(
        self, check: Check, value: float, unit: _Unit, named: list[TableData]
    ) -> ValidityWarning:
        j = [t.variables.index(check.variable) for t in named]
        spans = [_span(t, i) for t, i in zip(named, j, strict=True)]
        paths = tuple(t.path for t in named)
        if check.side == "on":
            shown = unit.show(value)
            if unit.si:
                shown += f" ({value:.6g} {unit.si})"
            text = (
                f"{check.variable} = {shown} sits on a breakpoint of {_group(paths)}: "
                "the Jacobian takes the slope of the cell above"
            )
            lo = hi = value
        else:
            lo, hi = spans[0]
            bound = lo if check.side == "below" else hi
            shown = _distinct(value, bound, unit)
            if unit.si:
                shown += f" ({value:.6g} {unit.si})"
            ranges = _ranges(paths, spans, unit)
            what = "the engine's thrust is" if check.kind == "engine" else "the tables are"
            text = (
                f"{check.variable} = {shown} is {check.side} the breakpoints of {ranges}: "
                f"{what} extrapolated"
            )
        return ValidityWarning(
            check.kind, check.variable, check.side, value, lo, hi, unit.name, paths, text
        )


def _ranges(paths: Sequence[str], spans: Sequence[tuple[float, float]], unit: _Unit) -> str:
    """``aero.CX.tables.base, aero.Cm.tables.base (-10 … 45 deg)``, by distinct range."""
    groups: dict[tuple[float, float], list[str]] = {}
    for path, span in zip(paths, spans, strict=True):
        groups.setdefault(span, []).append(path)
    parts = []
    for (lo, hi), names in groups.items():
        parts.append(f"{_group(names)} ({unit.span(lo, hi)})")
    return "; ".join(parts)


def _atmosphere_words(options: Mapping[str, str]) -> str:
    """``the 1976 standard atmosphere (geopotential altitude`` (the range and ``)`` follow)."""
    altitude = options.get("altitude", "geopotential")
    if options.get("atmosphere", "standard") == "stevens_lewis":
        return f"Stevens & Lewis's atmosphere ({altitude} altitude"
    if options.get("atmosphere") == "jsbsim":
        return f"JSBSim's standard atmosphere ({altitude} altitude"
    return f"the 1976 standard atmosphere ({altitude} altitude"


_CACHE: weakref.WeakKeyDictionary[Any, Validity] = weakref.WeakKeyDictionary()


def validity(model: Any) -> Validity:
    """The (cached) :class:`Validity` of a model."""
    found = _CACHE.get(model)
    if found is None:
        found = _CACHE[model] = Validity(model)
    return found


# --------------------------------------------------------------------------- points
def point_values(
    model: Any,
    states: Mapping[str, Any],
    controls: Mapping[str, Any],
    outputs: Mapping[str, Any],
) -> dict[str, Any]:
    """The table variables (and states, controls, outputs) by name, as the model reads them.

    q̂ = q·ℓ/(kV*), p̂ and r̂ with b/(kV*), α̂̇ = α̇·ℓ/(kV*) from the outputs
    ``rate_scale``, ``rate_scale_lateral`` and ``alphadot``; a longitudinal model reads
    its tables at β = 0.  Arrays of N (or floats) in, the same out.
    """
    values: dict[str, Any] = {**outputs, **states, **controls}
    scale = outputs.get("rate_scale")
    if scale is not None:
        if "q" in states:
            values["q_hat"] = states["q"] * scale
        if "alphadot" in outputs:
            values["alphadot_hat"] = outputs["alphadot"] * scale
    lateral = outputs.get("rate_scale_lateral")
    if lateral is not None:
        for rate in ("p", "r"):
            if rate in states:
                values[f"{rate}_hat"] = states[rate] * lateral
    if "beta" not in values:
        values["beta"] = 0.0 * np.asarray(states.get("alpha", 0.0))
    return values


def point_warnings(op: Any) -> list[ValidityWarning]:
    """The validity warnings of an :class:`~symflight.OperatingPoint` (one per line)."""
    model = op.model
    one = {
        k: np.array([v]) for k, v in point_values(model, op.states, op.controls, op.outputs).items()
    }
    return validity(model).records(one, 1)


def kind_bits(checks: Sequence[Check], mask: np.ndarray) -> np.ndarray:
    """The ``warnings.kinds`` column: bit k set where check k fails (int64 per point)."""
    bits = np.zeros(len(mask), dtype=np.int64)
    for k in range(len(checks)):
        bits |= mask[:, k].astype(np.int64) << k
    return bits
