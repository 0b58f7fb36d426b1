"""Lookup-table terms of a deck's aerodynamic coefficients (plain Python: the schema).

A coefficient block (``aero.Cm`` …) may hold, besides its derivatives, ``tables``:
named terms, each a table of one to three variables times optional constants and
powers of variables::

    aero:
      Cm:
        tables:
          base:
            breakpoints: {alpha: [-10, 0, 10, 20], elevator: [-24, 0, 24]}
            units: {alpha: deg, elevator: deg}
            data: [[...3 values...], ...4 rows...]   # data[i_alpha][j_elevator]
            times: {q_hat: 1}        # optional: Π variable^power (C_mq(α)·q̂)
            scale: 1.0               # optional constant (``--set aero.Cm.tables.base.scale=1.1``)
            symmetry: {beta: odd}    # optional: given for beta >= 0, odd or even in it
            method: linear           # or bspline (CasADi's cubic B-spline)
            clamp: true              # optional (default false): no extrapolation

The variables are those of the vocabulary (:mod:`symflight.physics.variables`: α, β, the
rates, the primary controls, Mach, H, and ``abs(<variable>)`` of any of them, its
breakpoints in the variable's unit), and the controls the deck declares (angles, or bare
numbers in SI; a name that is neither is refused once the deck's controls are known,
by :class:`symflight.io.deckspec.DeckSpec`).  A named term of a coefficient's ``terms:`` may
hold such a table too (``aero.CL.terms.<name>.table``, its ``times`` multiplied in).

The values are checked here (breakpoints strictly increasing and in the variable's
units, data of the breakpoints' shape and finite, symmetry on a variable given from
0); :class:`TableData` is the converted form the model reads: SI breakpoints and the
data flattened in CasADi's order (the first variable fastest), which become parameters
of the compiled Functions (``aero.Cm.tables.base.data[k]``), so a study or a new deck
of the same shape reuses them.  Linear interpolation extrapolates linearly beyond the
ends (what the book's Fortran does); at a breakpoint the cell above is used (its
slope is the Jacobian's).  ``clamp: true`` clamps each input to [first, last]
breakpoint before the lookup instead, as JSBSim's tables do: the end values hold
outside, with slope 0 there (exactly: a branch, not ``fmin``/``fmax``); on the end
breakpoints themselves the slope is the inner cell's.  JSBSim takes the cell to the left
on an inner breakpoint, symflight the cell above: the value is the same, only the
one-sided slope differs.  Where a point leaves a table's breakpoints or sits on one is
said by :mod:`symflight.analysis.validity`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from symflight.io.schema import Choice, FieldError, Quantity, Strict, model_validator
from symflight.io.units import QuantityError, parse_quantity
from symflight.physics.variables import TABLE_VARIABLES, abs_of, dimension_of

#: a table's data entry as a deck path: ``aero.Cm.tables.base.data[7]``
DATA_ENTRY = re.compile(r"(?P<table>.+)\.data\[(?P<k>\d+)\]")

__all__ = [
    "Table",
    "TableData",
    "TABLE_VARIABLES",
    "table_data",
    "entry_index",
]


def _declared_dimension(unit: str | None) -> str:
    """The dimension of a control the deck declares, as far as a table can tell: a
    fraction where its unit is one (``%``), else an angle (``DeckSpec`` checks the unit
    against the declared kind)."""
    if unit is not None:
        try:
            parse_quantity(f"1 {unit}", "fraction")
        except QuantityError:
            return "angle"
        return "fraction"
    return "angle"


def _breakpoints(name: str, values: Any, unit: str | None) -> tuple[float, ...]:
    dimension = dimension_of(name) or _declared_dimension(unit)
    if not isinstance(values, list) or len(values) < 2:
        raise FieldError(("breakpoints", name), "expected a list of at least 2 breakpoints")
    out = []
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, int | float | str):
            raise FieldError(("breakpoints", name, i), f"expected a number, found {v!r}")
        text = f"{v} {unit}" if unit else v
        try:
            x = parse_quantity(text, dimension)
        except QuantityError as exc:
            where = ("units", name) if unit else ("breakpoints", name, i)
            raise FieldError(where, str(exc)) from None
        if not math.isfinite(x):
            raise FieldError(("breakpoints", name, i), f"expected a finite number, found {v!r}")
        if out and not x > out[-1]:
            raise FieldError(
                ("breakpoints", name, i),
                f"expected strictly increasing breakpoints, found {v!r} after {values[i - 1]!r}",
            )
        out.append(x)
    return tuple(out)


def _data(data: Any, shape: tuple[int, ...], at: tuple = ()) -> list[float]:
    """The nested lists as a flat list in row-major order (first index slowest)."""
    if not shape:
        if isinstance(data, bool) or not isinstance(data, int | float):
            raise FieldError(("data", *at), f"expected a number, found {data!r}")
        if not math.isfinite(data):
            raise FieldError(("data", *at), f"expected a finite number, found {data!r}")
        return [float(data)]
    if not isinstance(data, list) or len(data) != shape[0]:
        found = f"{len(data)} entries" if isinstance(data, list) else repr(data)[:40]
        raise FieldError(("data", *at), f"expected a list of {shape[0]} entries, found {found}")
    out: list[float] = []
    for i, row in enumerate(data):
        out += _data(row, shape[1:], (*at, i))
    return out


class Table(Strict):
    """One table term of a coefficient (see the module text)."""

    breakpoints: dict[str, Any]
    units: dict[str, str] | None = None
    data: Any
    times: dict[str, int] | None = None
    scale: Quantity("dimensionless") = 1.0
    symmetry: dict[str, str] | None = None
    method: Choice("linear", "bspline") = "linear"
    data_unit: str | None = None  # (the data's unit, where they have one: a thrust in lbf)
    clamp: bool = False  # inputs clamped to the breakpoints' ends (JSBSim's tables)

    @model_validator(mode="after")
    def _check(self) -> Table:
        names = list(self.breakpoints)
        if not 1 <= len(names) <= 3:
            raise FieldError(("breakpoints",), f"expected 1 to 3 variables, found {len(names)}")
        for name in [*names, *(self.times or {}), *(self.units or {}), *(self.symmetry or {})]:
            if dimension_of(name) is None and not (abs_of(name) or name).isidentifier():
                listed = ", ".join(TABLE_VARIABLES)
                raise FieldError((), f"unknown table variable {name!r}; expected one of: {listed}")
        grid, _ = _converted(self)
        for name, kind in (self.symmetry or {}).items():
            if kind not in ("odd", "even"):
                raise FieldError(("symmetry", name), f"expected odd or even, found {kind!r}")
            if name not in names or grid[names.index(name)][0] < 0.0:
                raise FieldError(
                    ("symmetry", name),
                    f"expected a variable of the table given from 0 up, found {name!r}",
                )
        if self.method == "bspline" and min(len(g) for g in grid) < 4:
            raise FieldError(
                ("method",), "expected at least 4 breakpoints per variable for bspline"
            )
        return self


def _converted(table: Table) -> tuple[tuple[tuple[float, ...], ...], list[float]]:
    """SI breakpoints per variable and the data flat, first index slowest (checked)."""
    units = table.units or {}
    grid = tuple(_breakpoints(n, table.breakpoints[n], units.get(n)) for n in table.breakpoints)
    return grid, _data(table.data, tuple(len(g) for g in grid))


@dataclass(frozen=True)
class TableData:
    """A validated table as the model reads it (hashable: part of the compiled structure).

    ``variables`` and ``grid`` (SI breakpoints) per variable; ``path`` its deck path
    (``aero.Cm.tables.base``); ``values`` the data in CasADi's order (first variable
    fastest); ``times`` ``((variable, power), …)``; ``symmetry`` ``((variable, kind), …)``.
    """

    coefficient: str
    name: str
    variables: tuple[str, ...]
    grid: tuple[tuple[float, ...], ...]
    method: str
    times: tuple[tuple[str, int], ...]
    symmetry: tuple[tuple[str, str], ...]
    prefix: str = ""  # where it stands in the deck (default ``aero.<coefficient>.tables``)
    clamp: bool = False  # each input clamped to [first, last] breakpoint (no extrapolation)

    @property
    def path(self) -> str:
        return f"{self.prefix or f'aero.{self.coefficient}.tables'}.{self.name}"

    @property
    def size(self) -> int:
        return math.prod(len(g) for g in self.grid)

    def value_paths(self) -> tuple[str, ...]:
        """The parameter names of its data, in CasADi's order."""
        return tuple(f"{self.path}.data[{k}]" for k in range(self.size))


def table_data(
    coefficient: str,
    name: str,
    table: Table,
    prefix: str = "",
    dimension: str = "dimensionless",
) -> tuple[TableData, tuple[float, ...]]:
    """The structure of a validated table and its data in CasADi's (column-major) order.

    ``dimension``: what the data are (``force`` for a thrust table: ``data_unit`` converts
    them to SI); ``prefix``: the table's deck section when not an aerodynamic term.
    """
    grid, flat = _converted(table)
    if table.data_unit:
        factor = parse_quantity(f"1 {table.data_unit}", dimension)
        flat = [v * factor for v in flat]
    shape = [len(g) for g in grid]
    # row-major (first index slowest) to column-major (first index fastest)
    strides = [math.prod(shape[i + 1 :]) for i in range(len(shape))]
    order = [
        sum(i * s for i, s in zip(entry_index(k, shape), strides, strict=True))
        for k in range(len(flat))
    ]
    values = tuple(flat[j] for j in order)
    data = TableData(
        coefficient,
        name,
        tuple(table.breakpoints),
        grid,
        table.method,
        tuple(sorted((table.times or {}).items())),
        tuple(sorted((table.symmetry or {}).items())),
        prefix,
        table.clamp,
    )
    return data, values


def entry_index(k: int, shape: Any) -> tuple[int, ...]:
    """Where the k-th value in CasADi's order (first variable fastest) stands in the file's
    nested ``data`` lists: ``data[i][j]...`` (first variable outermost).

    Examples
    --------
    >>> entry_index(4, (3, 2))
    (1, 1)
    """
    idx, rest = [], k
    for n in shape:
        idx.append(rest % n)
        rest //= n
    return tuple(idx)
