"""Parts of the ``aero`` schema: the moment reference point (:class:`Reference`) and the
named functions (``aero.functions``) as the schema checks them (plain Python, duck-typed on
:mod:`symflight.io.deckspec`'s ``Aero``, ``Term`` and ``Table``).

A function is a named dimensionless sum of terms, evaluated before the coefficients; its
name is then a variable of any term after it (``times``) and may be a table's breakpoint
variable.  Here: which names a function may take (:func:`function_name_error`), every
named term of the coefficients and the functions (:func:`named_terms`), and the
evaluation order (:func:`function_order`: the declaration order, a function moved after
those it uses; a cycle is a one-line error naming the key path of the use that closes it).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from symflight.io.schema import FieldError, Quantity, Strict
from symflight.physics.variables import (
    CL_SQUARED,
    POLYNOMIAL_TERMS,
    TABLE_VARIABLES,
    abs_of,
    variable_error,
)

__all__ = [
    "Reference",
    "function_name_error",
    "function_units",
    "named_terms",
    "uses_of",
    "function_order",
    "check_functions",
    "check_term_variables",
]


class Reference(Strict):
    """``aero.reference``: the point the moment data are about, from the CG, body axes
    (x forward, y right, z down; lengths): M_cg = M_ref + r × F_aero."""

    x: Quantity("length") = 0.0
    y: Quantity("length") = 0.0
    z: Quantity("length") = 0.0


def function_units(table: Any, functions: Iterable[str], at: tuple) -> None:
    """Refuse a unit for a function (or ``abs`` of one) among a table's breakpoints: a
    function is dimensionless."""
    for name, unit in (table.units or {}).items():
        if (abs_of(name) or name) in functions and unit not in ("", "-", "1"):
            raise FieldError(
                (*at, "units", name),
                f"expected no unit (the function {abs_of(name) or name} is dimensionless), "
                f"found {unit!r}",
            )


#: the coefficient names (a function may not take one)
_COEFFICIENT_NAMES = tuple(POLYNOMIAL_TERMS)


def function_name_error(name: Any, held: Iterable[str]) -> str | None:
    """Why ``name`` cannot name a function of ``aero.functions`` (None if it can)."""
    if not isinstance(name, str) or not name.isidentifier() or not name[0].isalpha():
        return (
            "expected a function's name (letters, digits and _, starting with a letter), "
            f"found {name!r}"
        )
    taken = {
        **dict.fromkeys((*TABLE_VARIABLES, CL_SQUARED), "a variable of the aerodynamics"),
        **dict.fromkeys(_COEFFICIENT_NAMES, "a coefficient"),
        **dict.fromkeys(held, "a declared control"),
    }
    if name in taken:
        return f"expected a function's name, found {name!r}, which is {taken[name]}"
    return None


def named_terms(aero: Any) -> list[tuple[str, str, Any]]:
    """``(coefficient, name, term)`` of every named term: the coefficients' ``terms:`` and
    the functions' (coefficient ``functions.<name>``)."""
    out = [
        (f"functions.{f}", name, term)
        for f, function in (aero.functions or {}).items()
        for name, term in function.terms.items()
    ]
    for coefficient in POLYNOMIAL_TERMS:
        block = getattr(aero, coefficient)
        out += [(coefficient, n, t) for n, t in ((block.terms or {}) if block else {}).items()]
    return out


def uses_of(term: Any, names: Any) -> list[tuple[tuple[str, ...], str]]:
    """``(key path below the term, function)`` of the functions a term reads."""
    out = [(("times", v), abs_of(v) or v) for v in term.times or {}]
    if term.table is not None:
        table = term.table
        for key in ("breakpoints", "times"):
            out += [(("table", key, v), abs_of(v) or v) for v in getattr(table, key) or {}]
    return [(at, f) for at, f in out if f in names]


def function_order(aero: Any) -> tuple[str, ...]:
    """The functions of ``aero.functions`` in evaluation order: the declaration order, a
    function moved after those it uses (a stable topological order).

    Raises
    ------
    FieldError
        A function that uses itself through others (a cycle), at the use that closes it.
    """
    functions = aero.functions or {}
    uses = {
        name: [
            (("terms", t, *at), f)
            for t, term in fn.terms.items()
            for at, f in uses_of(term, functions)
        ]
        for name, fn in functions.items()
    }
    order: list[str] = []

    def visit(name: str, path: tuple[str, ...]) -> None:
        if name in order:
            return
        for at, used in uses[name]:
            if used in path or used == name:
                before = path[path.index(used) :] if used in path else ()
                chain = " -> ".join((*before, name, used))
                raise FieldError(
                    ("aero", "functions", name, *at),
                    f"expected functions that do not use themselves, found a cycle: {chain}",
                )
            visit(used, (*path, name))
        order.append(name)

    for name in functions:
        visit(name, ())
    return tuple(order)


def check_functions(aero: Any, held: Iterable[str]) -> None:
    """Refuse a function's name that is not an identifier or is a variable's, a
    coefficient's or a declared control's, and functions that use each other in a cycle.

    Raises
    ------
    FieldError
        At ``aero.functions.<name>`` (or the use that closes a cycle).
    """
    held = tuple(held)
    for name in aero.functions or {}:
        why = function_name_error(name, held)
        if why is not None:
            raise FieldError(("aero", "functions", name), why)
    function_order(aero)


def check_term_variables(aero: Any, held: Iterable[str]) -> None:
    """Refuse a named term's ``times`` variable that is not the vocabulary's, a declared
    control's or a function's; ``CL_squared`` only where C_L is known before (never in a
    function: the functions come first).

    Raises
    ------
    FieldError
        At ``aero.<coefficient or functions.<f>>.terms.<name>.times.<variable>``.
    """
    extra = (*held, *(aero.functions or {}))
    before_lift = ("CL", "CX", "CZ", "CY") if aero.axes == "body" else ("CL",)
    for coefficient, name, term in named_terms(aero):
        function = coefficient.startswith("functions.")
        what = f"the function {coefficient[10:]}" if function else f"a term of {coefficient}"
        squared = not function and coefficient not in before_lift
        reason = "the functions are evaluated before the coefficients" if function else None
        for variable in term.times or {}:
            why = variable_error(variable, extra, squared, what, reason)
            if why is not None:
                at = ("aero", *coefficient.split("."), "terms", name, "times", variable)
                raise FieldError(at, why)
