"""JSBSim ``<table>`` elements as deck tables (1 to 3 variables, clamped at their ends).

Plain Python.  A 1-D table's ``<tableData>`` is rows of (breakpoint, value); a 2-D one's
first line is the column breakpoints, then each row its breakpoint and its values (the
deck's ``data[i_row][j_column]``, breakpoints ``{row: …, column: …}``); a 3-D one is
several 2-D ``<tableData breakPoint="…">`` (``data[k_table][i_row][j_column]``).  The
``lookup`` attribute of ``<independentVar>`` (``row``/``axis1`` or none, ``column``/``axis2``,
``table``/``axis3``) says which variable is which, as JSBSim's ``FGTable`` reads it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable

__all__ = ["TableRefused", "parse_table", "table_variables"]

_AXES = {"": 0, "row": 0, "axis1": 0, "column": 1, "axis2": 1, "table": 2, "axis3": 2}

#: a breakpoint variable as the deck names it: (name, unit or None, factor: the JSBSim
#: property = factor × the deck variable)
Breakpoint = tuple[str, str | None, float]


class TableRefused(ValueError):
    """A table the importer cannot take: ``element`` and what was found."""

    def __init__(self, element: ET.Element, message: str) -> None:
        super().__init__(message)
        self.element = element
        self.message = message


def table_variables(table: ET.Element) -> list[tuple[int, ET.Element]]:
    """The ``<independentVar>`` elements of ``table`` with their axis (0 row, 1 column,
    2 table), in axis order."""
    found: dict[int, ET.Element] = {}
    for var in table.findall("independentVar"):
        lookup = (var.get("lookup") or "").strip()
        axis = _AXES.get(lookup)
        if axis is None and lookup.startswith("axis") and lookup[4:].isdigit():
            raise TableRefused(var, f"expected a table of 1 to 3 variables, found {lookup}")
        if axis is None:
            raise TableRefused(
                var, f"expected lookup row, column or table, found {var.get('lookup')!r}"
            )
        if axis in found:
            raise TableRefused(var, "expected one independentVar per lookup axis, found two")
        found[axis] = var
    if not found or sorted(found) != list(range(len(found))):
        n = len(table.findall("independentVar"))
        raise TableRefused(table, f"expected a table of 1 to 3 variables, found {n}")
    return sorted(found.items())


def _numbers(element: ET.Element) -> list[list[float]]:
    rows = []
    for line in (element.text or "").splitlines():
        if line.strip():
            try:
                rows.append([float(word) for word in line.split()])
            except ValueError:
                raise TableRefused(
                    element, f"expected numbers, found {line.strip()[:40]!r}"
                ) from None
    return rows


def _plane(element: ET.Element) -> tuple[list[float], list[float], list[list[float]]]:
    """(row breakpoints, column breakpoints, data[i][j]) of a 2-D ``<tableData>``."""
    rows = _numbers(element)
    if len(rows) < 2:
        raise TableRefused(element, "expected a 2-D table (column breakpoints, then rows)")
    columns = rows[0]
    if any(len(row) != len(columns) + 1 for row in rows[1:]):
        raise TableRefused(element, f"expected rows of {len(columns) + 1} numbers")
    return [row[0] for row in rows[1:]], columns, [row[1:] for row in rows[1:]]


def _grid(table: ET.Element, dims: int) -> tuple[list[list[float]], list]:
    datas = table.findall("tableData")
    if dims == 1:
        rows = _numbers(datas[0]) if len(datas) == 1 else []
        if not rows or any(len(row) != 2 for row in rows):
            raise TableRefused(table, "expected a 1-D table of (breakpoint, value) rows")
        return [[row[0] for row in rows]], [row[1] for row in rows]
    if dims == 2:
        if len(datas) != 1:
            raise TableRefused(table, f"expected one tableData, found {len(datas)}")
        rows, columns, data = _plane(datas[0])
        return [rows, columns], data
    planes = [_plane(d) for d in datas]
    try:
        breaks = [float(d.get("breakPoint", "")) for d in datas]
    except ValueError:
        raise TableRefused(table, "expected a breakPoint number on every tableData") from None
    if any(p[0] != planes[0][0] or p[1] != planes[0][1] for p in planes):
        raise TableRefused(table, "expected the same rows and columns in every tableData")
    return [breaks, planes[0][0], planes[0][1]], [p[2] for p in planes]


def parse_table(table: ET.Element, variable: Callable[[ET.Element], Breakpoint]) -> dict:
    """The deck table of the JSBSim ``<table>`` ``table``, ``clamp: true``.

    Parameters
    ----------
    table : Element
        The ``<table>``.
    variable : callable
        ``<independentVar>`` -> (deck variable, breakpoint unit or None, factor): a
        breakpoint x of the property is x / factor of the variable in that unit (factor 1
        where the unit says it all: ``aero/alpha-deg`` is alpha in deg).

    Raises
    ------
    TableRefused
        More than 3 variables, a variable twice, data of the wrong shape.
    """
    axes = table_variables(table)
    if len(axes) > 3:
        raise TableRefused(table, f"expected a table of 1 to 3 variables, found {len(axes)}")
    # (the deck's order: table, row, column; JSBSim's axes: row 0, column 1, table 2)
    order = {1: [0], 2: [0, 1], 3: [2, 0, 1]}[len(axes)]
    grids, data = _grid(table, len(axes))
    breakpoints: dict[str, list[float]] = {}
    units: dict[str, str] = {}
    for position, axis in enumerate(order):
        name, unit, factor = variable(axes[axis][1])
        if name in breakpoints:
            raise TableRefused(axes[axis][1], f"expected each variable once, found {name} twice")
        values = grids[position]
        breakpoints[name] = values if factor == 1.0 else [v / factor for v in values]
        if unit is not None:
            units[name] = unit
    out: dict = {"breakpoints": breakpoints}
    if units:
        out["units"] = units
    out["data"] = data
    out["clamp"] = True
    return out
