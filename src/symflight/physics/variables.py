"""The vocabulary of aerodynamic variables, declared once (plain Python: no CasADi).

What a coefficient's term may be a function of, and the kind of unit each takes:
the flow angles α, β; the non-dimensional rates p̂, q̂, r̂, α̂̇; the Mach number and
the altitude H; every control (the four the models know, :data:`PRIMARY_CONTROLS`,
and any other a deck declares under ``controls:``, held at its value in a trim);
``abs(<variable>)`` of any of them; and ``CL_squared``, the square of the total lift
coefficient (for drag terms; refused in C_L itself).  The deck schema (tables'
breakpoints and ``times``, the ``terms:`` of a coefficient), the aerodynamics
(:mod:`symflight.physics.aero`) and the equations of motion read it from here.

``abs(v)`` is taken as ``v`` for v >= 0 and ``-v`` below: at v = 0 its slope is the
one from above, +1 (CasADi's ``fabs`` differentiates to 0 there), as a table's
odd or even symmetry takes the branch v >= 0 and a breakpoint the cell above.

:data:`POLYNOMIAL_TERMS` is the shorthand of the deck keys: ``aero.Cm.alphadot`` is the
term C_mα̇·α̂̇, ``aero.CD.k2`` the term k2·C_L²; :data:`REQUIRED_KEYS` are the keys a
coefficient block must give unless it has tables or terms.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

__all__ = [
    "TABLE_VARIABLES",
    "PRIMARY_CONTROLS",
    "CL_SQUARED",
    "POLYNOMIAL_TERMS",
    "REQUIRED_KEYS",
    "LATERAL_VARIABLES",
    "MAX_POWER",
    "Factors",
    "abs_of",
    "dimension_of",
    "variable_error",
    "term_factors",
]

Factors = tuple[tuple[str, int], ...]

#: the controls the models know (the trims solve for those their model has); any other
#: control a deck declares is held at its value
PRIMARY_CONTROLS: dict[str, str] = {
    "throttle": "fraction",
    "elevator": "angle",
    "aileron": "angle",
    "rudder": "angle",
}

#: the variables of the flow and the flight, and the primary controls, with the kind of
#: unit each takes (what a table may be a function of)
TABLE_VARIABLES: dict[str, str] = {
    "alpha": "angle",
    "beta": "angle",
    "elevator": "angle",
    "aileron": "angle",
    "rudder": "angle",
    "q_hat": "dimensionless",
    "p_hat": "dimensionless",
    "r_hat": "dimensionless",
    "alphadot_hat": "dimensionless",
    "Mach": "dimensionless",
    "H": "length",
    "throttle": "fraction",
}

#: the square of the total lift coefficient, as a variable of a term (drag polars)
CL_SQUARED = "CL_squared"

#: the largest power of a variable in a term's or a table's ``times``
MAX_POWER = 10

#: the variables of the asymmetric motion: 0 in symmetric flight, which is what a term in
#: them reads where a longitudinal model or estimate does not pass them
LATERAL_VARIABLES = ("beta", "p_hat", "r_hat", "aileron", "rudder")

#: the longitudinal derivatives: deck key -> the variable its constant multiplies
_DERIVATIVES: dict[str, Factors] = {
    "zero": (),
    "alpha": (("alpha", 1),),
    "elevator": (("elevator", 1),),
    "q": (("q_hat", 1),),
    "alphadot": (("alphadot_hat", 1),),
}

#: the lateral-directional derivatives (p̂ = p·b/(kV*), r̂ = r·b/(kV*))
_LATERAL: dict[str, Factors] = {
    "zero": (),
    "beta": (("beta", 1),),
    "p": (("p_hat", 1),),
    "r": (("r_hat", 1),),
    "aileron": (("aileron", 1),),
    "rudder": (("rudder", 1),),
}

#: coefficient -> deck key -> the variables (with powers) its constant multiplies
POLYNOMIAL_TERMS: dict[str, dict[str, Factors]] = {
    "CL": _DERIVATIVES,
    "CD": {"zero": (), "k1": (("CL", 1),), "k2": (("CL", 2),)},
    "Cm": _DERIVATIVES,
    "CY": _LATERAL,
    "Cl": _LATERAL,
    "Cn": _LATERAL,
    "CX": _DERIVATIVES,
    "CZ": _DERIVATIVES,
}

#: the deck keys a coefficient block must give unless it has tables or terms
REQUIRED_KEYS: dict[str, tuple[str, ...]] = {
    "CL": ("alpha",),
    "CD": ("zero",),
    "Cm": ("alpha", "elevator", "q"),
    "CY": ("beta",),
    "Cl": ("beta", "p", "r"),
    "Cn": ("beta", "p", "r"),
    "CX": (),
    "CZ": ("alpha",),
}

_ABS = re.compile(r"abs\((?P<inner>[A-Za-z_][A-Za-z0-9_]*)\)")


def abs_of(name: str) -> str | None:
    """The variable inside ``abs(<variable>)``, or None for any other name."""
    found = _ABS.fullmatch(name)
    return found.group("inner") if found else None


def dimension_of(name: str, controls: Mapping[str, str] | None = None) -> str | None:
    """The kind of unit of a variable (``abs(v)`` that of v), None if it is not one.

    ``controls``: the deck's declared controls beyond the primary ones (name -> kind).
    """
    known = {**TABLE_VARIABLES, **(controls or {})}
    return known.get(abs_of(name) or name)


def variable_error(
    name: str,
    controls: Iterable[str] = (),
    squared: bool = True,
    what: str = "a term",
    reason: str | None = None,
) -> str | None:
    """Why ``name`` is not a variable ``what`` may use, or None if it is one.

    ``controls``: the names the deck adds (its declared controls, its functions);
    ``squared``: whether ``CL_squared`` is allowed (not in the lift itself), ``reason``
    why not where it is not.
    """
    extra = tuple(controls)
    if name == CL_SQUARED:
        why = reason or ("C_L² in C_L" if what.endswith("CL") else "body axes: C_L is made from it")
        return None if squared else f"expected a variable of {what}, found {name!r} ({why})"
    inner = abs_of(name) or name
    if inner in TABLE_VARIABLES or inner in extra:
        return None
    listed = ", ".join((*TABLE_VARIABLES, *extra, *((CL_SQUARED,) if squared else ())))
    return f"expected a variable of {what}: {listed} or abs(<variable>); found {name!r}"


def term_factors(times: Mapping[str, int] | Iterable[tuple[str, int]]) -> Factors:
    """``times`` as the factors of a term: ``CL_squared^n`` is the coefficient C_L to 2n."""
    items = times.items() if isinstance(times, Mapping) else times
    return tuple(("CL", 2 * p) if v == CL_SQUARED else (v, int(p)) for v, p in items)
